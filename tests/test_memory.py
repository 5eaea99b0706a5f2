"""Stage 2's batched results are compact arrays of the scalar constructions' very doubles (issue 6).

Stage 1's subdivision triangulates the four-sided regions in numpy batches
(:func:`.four_sided.triangulate_four_groups`) and keeps the results in
:attr:`.Packing.constructions` for the assembly.  They are kept as read-only
float64 arrays (T, 3, 2), slices of one array per batch and construction, no
longer as tuples of Python floats (at 10^5 vertices some 0.8 GB of small
objects).  Checked here:

* every kept array holds, value for value and bit for bit, the triangles the
  scalar construction gives (in the tuple form the batch gave before, whose
  conversion is kept below as the reference);
* the arrays are compact: their buffers hold exactly the kept triangles (no
  padding slot, no losing candidate kept alive by a slice);
* :func:`.assemble.assemble` takes arrays, tuples and any mix of them, with the
  very same mesh as the region-by-region dict merge; every mesh goes through
  :func:`nonobtuse.verify`;
* :func:`.assemble.first_seen`, which frees its arrays early and sorts in
  place, still numbers points as a dict would, also when hashes collide in
  one coordinate only and across the blocks of its collision test.
"""

from __future__ import annotations

import dataclasses
from itertools import chain

import numpy as np
import pytest
import shapes
from test_stage2_fast import assemble_reference

import common  # isort: skip  (benchmarks/, put on the path by shapes)
import nonobtuse
from nonobtuse.triangulation.assemble import (
    _clashes,
    _CornerRows,
    _representatives,
    assemble,
    first_seen,
    triangulate_region,
)

SHAPES = {
    "simple": lambda: common.simple_polygon(300, 0),
    "holes": lambda: common.holes_polygon(300, 1),
    "comb": lambda: common.comb(300, 0),
    "star": lambda: common.star_polygon(300, 1),
    "spiral": shapes.spiral,
}


def tuple_form(tris):
    """The triangles as the batch gave them before issue 6 (its very conversion, kept).

    A list of triangles, each a tuple of three pairs of Python floats.
    """
    flat = np.asarray(tris).reshape(-1).tolist()
    it = iter(flat)
    corners = iter(list(zip(it, it, strict=True)))
    return list(zip(corners, corners, corners, strict=True))


pattern = shapes.bit_pattern


@pytest.fixture(scope="module", params=sorted(SHAPES))
def packing(request):
    return nonobtuse.pack(SHAPES[request.param]())


def batched(packing):
    """The kept results whose triangles are arrays: {region: result}."""
    return {q: r for q, r in packing.constructions.items() if isinstance(r[0], np.ndarray)}


def test_kept_arrays_are_the_scalar_triangles(packing):
    kept = batched(packing)
    # most four-sided regions go through the batches (BATCH_MIN of a pattern);
    # centring disks too (every shape here has some)
    assert len(kept) >= 0.5 * len(packing.constructions)
    assert "four-sided centring disk" in {name for _, name, _ in kept.values()}
    for q, (tris, name, extra) in kept.items():
        want = triangulate_region(packing, packing.regions[q])
        assert (name, extra) == want[1:]
        assert tris.dtype == np.float64 and tris.shape == (len(want[0]), 3, 2)
        assert not tris.flags.writeable
        assert tuple_form(tris) == want[0]
        assert pattern(tris) == pattern(want[0])
    # the other kept results are the scalar constructions' own lists of tuples
    for q, res in packing.constructions.items():
        if q not in kept:
            assert type(res[0]) is list and type(res[0][0][0][0]) is float


def test_kept_arrays_are_compact(packing):
    """The buffers behind the arrays hold the kept triangles and nothing else."""
    kept = batched(packing)
    bases = {}
    for tris, _, _ in kept.values():
        base = tris if tris.base is None else tris.base
        assert base.base is None and base.flags.c_contiguous
        bases[id(base)] = base
    triangles = sum(len(tris) for tris, _, _ in kept.values())
    assert sum(b.nbytes for b in bases.values()) == 6 * 8 * triangles
    # one buffer a batch and construction (and one a centring disk region), not one a region
    plain = [r for r in kept.values() if r[1] != "four-sided centring disk"]
    assert len(bases) < 0.2 * len(plain) + sum(len(r[2]) for r in kept.values())


def mixes(packing):
    """Packings whose kept results are tuples, arrays, or both, region by region."""
    kept = packing.constructions
    as_tuples = {
        q: (tuple_form(t) if isinstance(t, np.ndarray) else t, n, e)
        for q, (t, n, e) in kept.items()
    }
    as_arrays = {}
    for q, region in enumerate(packing.regions):
        tris, name, extra = kept.get(q) or triangulate_region(packing, region)
        as_arrays[q] = (np.array(tris, dtype=np.float64).reshape(-1, 3, 2), name, extra)
    every_other = {q: (as_arrays if q % 2 else as_tuples)[q] for q in kept}
    # runs of tuples between arrays: every third region of all an array
    thirds = {q: res for q, res in as_arrays.items() if q % 3 == 1}
    return {
        "kept": kept,
        "tuples": as_tuples,
        "arrays": as_arrays,
        "every other": every_other,
        "thirds": thirds,
        "none": {},
    }


def test_assembly_of_mixed_results(packing):
    want = assemble(packing)
    points, triangles, kinds, _ = assemble_reference(packing)
    assert want[0].tobytes() == points.tobytes()
    assert want[1].tobytes() == triangles.tobytes() and list(want[2]) == kinds
    cert = nonobtuse.verify(packing.region, want[0], want[1])
    assert cert.valid, cert
    for name, constructions in mixes(packing).items():
        mixed = dataclasses.replace(packing, constructions=constructions)
        got = assemble(mixed)
        assert got[0].tobytes() == want[0].tobytes(), name
        assert got[1].tobytes() == want[1].tobytes(), name
        assert list(got[2]) == list(want[2]) and got[3].tobytes() == want[3].tobytes(), name


def corner_rows(given, blocks):
    rows = _CornerRows(given)
    for tris in blocks:
        rows.add(tris)
    return rows.rows()


def test_corner_rows_is_the_chained_floats():
    """Blocks of arrays and runs of tuples, in order: the old one-pass ``np.fromiter``."""
    rng = np.random.default_rng(3)
    blocks = []
    for k in range(40):
        t = rng.normal(size=(int(rng.integers(1, 6)), 3, 2))
        t[0, 0, 0] = -0.0 if k % 5 == 0 else t[0, 0, 0]
        blocks.append(t if rng.random() < 0.5 else tuple_form(t))
    # a run of several lists, and lists first and last
    for k in (0, 7, 8, 9, 39):
        blocks[k] = tuple_form(blocks[k])
    given = rng.normal(size=(4, 2))
    got = corner_rows(given, blocks)
    # the reference: every corner as Python floats in one pass (the assembly before issue 6)
    total = sum(len(t) for t in blocks)
    flat = chain.from_iterable(chain.from_iterable(chain.from_iterable(map(tuple_form, blocks))))
    want = np.concatenate((given, np.fromiter(flat, np.float64, 6 * total).reshape(-1, 2)))
    assert got.shape == want.shape and pattern(got) == pattern(want)
    assert np.signbit(got[len(given)]).any()
    assert pattern(corner_rows(given, [])) == pattern(given)
    # lists only (one buffer), arrays only (blocks)
    lists = [t for t in blocks if isinstance(t, list)]
    arrays = [t for t in blocks if isinstance(t, np.ndarray)]
    for some in (lists, arrays):
        rows = np.concatenate([given, *(np.array(t).reshape(-1, 2) for t in some)])
        assert pattern(corner_rows(given, some)) == pattern(rows)


def test_the_mesh_is_verified(packing):
    mesh = nonobtuse.triangulate(packing.region)
    for points, triangles in ((mesh.points, mesh.triangles), mesh.assembled[:2]):
        cert = nonobtuse.verify(packing.region, points, triangles)
        assert cert.valid, cert
    assert np.array_equal(mesh.assembled[0], assemble(packing)[0])


def dict_representatives(xy):
    """The first row of every row's point, by a dict of coordinates."""
    seen: dict = {}
    return np.array(
        [seen.setdefault((x + 0.0, y + 0.0), i) for i, (x, y) in enumerate(xy.tolist())]
    )


def test_representatives_when_only_x_hashes():
    """Hash = x's pattern: rows of one x and other y's share a group and must be split."""
    rng = np.random.default_rng(11)
    xy = rng.integers(0, 20, (3000, 2)).astype(float)
    xy[::9] *= -1.0  # -0.0 is 0.0
    bits = (xy + 0.0).view(np.uint64)
    rep = _representatives(bits[:, 0], bits[:, 1], bits[:, 0].copy())
    assert np.array_equal(rep, dict_representatives(xy))
    first, ids = first_seen(xy)
    assert np.array_equal(xy[first][ids], xy + 0.0)


@pytest.mark.parametrize("block", [1, 7, 1000, 1 << 20])
def test_clashes_by_blocks(block):
    rng = np.random.default_rng(12)
    bx, by = rng.integers(0, 4, (2, 5000)).astype(np.uint64)
    rep = rng.integers(0, 5000, 5000)
    want = (bx != bx[rep]) | (by != by[rep])
    assert np.array_equal(_clashes(bx, by, rep, block), want)
    assert want.any() and not want.all()
