"""The batched stage 2 of the four-sided regions gives the scalar constructions' very results.

:func:`four_sided.triangulate_four_groups` (used by stage 1's subdivision
through :func:`assemble.triangulate_sides_many`) must give, for every region
it answers, exactly what :func:`four_sided.triangulate_four_sided` gives: the
same construction, the same extra disk and the same triangles, coordinate for
coordinate as doubles.  Checked

* on every four-sided final region of packings of several shapes (four arcs,
  one or two straight sides, centring disks), also moved far from the origin
  and scaled (other roundings, slivers);
* piece by piece: the vectorised shortcuts of ``nonobtuse_at``, ``good``,
  ``has_sliver`` and ``point_on_segment`` against the scalar functions on
  random, near-right and near-limit inputs;
* on the packings themselves: every kept construction is what assembly would
  compute region by region, and the meshes pass the exact verifier.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
import shapes
from test_stage2_fast import near_right, triangle_cases

import nonobtuse
from nonobtuse.geometry.constructions import point_on_segment
from nonobtuse.triangulation import four_sided as fs
from nonobtuse.triangulation.assemble import (
    side_objects,
    tangency_points,
    triangulate_region,
    triangulate_sides_many,
)
from nonobtuse.triangulation.common import good, has_sliver, nonobtuse_at

# the module (the package's attribute ``assemble`` is the function)
assemble_module = importlib.import_module("nonobtuse.triangulation.assemble")

SHAPES = {
    "star": lambda: shapes.star(3, 60),
    "comb": shapes.comb,
    "five_holes": shapes.five_holes,
    "spiral": shapes.spiral,
    "offset_1e6": shapes.offset_1e6,
    "integer_orthogonal": shapes.integer_orthogonal,
}


def bits(result):
    """A result as comparable bits: construction, extra disks, every coordinate's pattern.

    The batched constructions give a region's triangles as a read-only float64
    array (T, 3, 2), the scalar ones as a list of triangles of pairs of Python
    floats: the form is checked, then the triangles compared by the bit
    patterns of their doubles, in order (so -0.0 is not 0.0).
    """
    tris, name, extra = result
    if tris is None:
        return None, name, extra
    if isinstance(tris, np.ndarray):
        assert tris.dtype == np.float64 and tris.shape[1:] == (3, 2)
        assert not tris.flags.writeable
    else:
        assert type(tris) is list
        assert {(type(t), type(t[0]), type(t[0][0])) for t in tris} == {(tuple, tuple, float)}
    xy = np.array(tris, dtype=np.float64).reshape(-1, 3, 2)
    return name, tuple(extra), xy.shape, xy.view(np.uint64).tobytes()


def four_sided_regions(packing):
    """The final four-sided regions (none holds a vertex of P)."""
    return [r for r in packing.regions if r.n_sides == 4 and not r.holds_vertex]


def moved_disks(packing, move):
    disks = packing.disks.copy()
    disks[:, :2] = move(disks[:, :2])
    disks[:, 2] *= getattr(move, "scale", 1.0)
    return disks


def scalar(packing, sides, move=lambda xy: xy):
    """triangulate_four_sided on one region, its coordinates moved by ``move``."""
    disks = moved_disks(packing, move)
    start, end = move(packing.edge_start.copy()), move(packing.edge_end.copy())
    objs = side_objects(sides, disks, packing.edge_normal)
    ts = [tuple(p) for p in move(np.array(tangency_points(sides))).tolist()]

    def on_edge(e, p):
        return point_on_segment(start[e], end[e], p)

    return fs.triangulate_four_sided(objs, ts, on_edge, on_edge)


def batch(packing, regions, move=lambda xy: xy):
    """triangulate_four_groups on many regions (grouped by straight sides), in order."""
    disks = moved_disks(packing, move)
    start, end = move(packing.edge_start.copy()), move(packing.edge_end.copy())
    groups: dict = {}
    for q, region in enumerate(regions):
        groups.setdefault(tuple(s.disk is None for s in region.sides), []).append(q)
    made = []
    for lines, members in groups.items():
        sides = [regions[q].sides for q in members]
        disk = np.array([[s.disk or 0 for s in ss] for ss in sides])
        edge = np.array([[max(s.edge, 0) for s in ss] for ss in sides])
        ts = move(np.array([[s.start for s in ss] for ss in sides]).reshape(-1, 2)).reshape(
            -1, 4, 2
        )
        made.append((lines, disks[disk, :2], disks[disk, 2], ts, start[edge], end[edge]))
    out: list = [None] * len(regions)
    for members, res in zip(groups.values(), fs.triangulate_four_groups(made), strict=True):
        for q, r in zip(members, res, strict=True):
            out[q] = r
    return out


@pytest.fixture(scope="module", params=sorted(SHAPES))
def packing(request):
    return nonobtuse.pack(SHAPES[request.param]())


class Move:
    """Coordinates times ``scale`` plus ``offset``; radii times ``scale``."""

    def __init__(self, scale=1.0, offset=(0.0, 0.0)):
        self.scale, self.offset = scale, np.array(offset)

    def __call__(self, xy):
        return xy * self.scale + self.offset


MOVES = {
    "as is": Move(),
    "far": Move(1.0, (1.0e6, -3.0e5)),
    "tiny": Move(1e-5),
    "large": Move(3.7e4, (-1.0e3, 2.0e3)),
}


@pytest.fixture(params=["batches of any size", "small batches one by one"])
def batch_min(request, monkeypatch):
    """Every group through the batch (even of one region), or the default threshold."""
    if request.param == "batches of any size":
        monkeypatch.setattr(fs, "BATCH_MIN", 1)
        monkeypatch.setattr(assemble_module, "BATCH_MIN", 1)
    return fs.BATCH_MIN


@pytest.mark.parametrize("move", sorted(MOVES))
def test_batch_is_the_scalar_construction(packing, move, batch_min):
    regions = four_sided_regions(packing)
    got = batch(packing, regions, MOVES[move])
    answered = 0
    for region, res in zip(regions, got, strict=True):
        want = scalar(packing, region.sides, MOVES[move])
        if res is None:
            # left to the scalar code where nothing applies (no coordinate is huge here)
            assert want[0] is None
            continue
        answered += 1
        assert isinstance(res[0], np.ndarray)
        assert bits(res) == bits(want)
        assert res[0].tolist() == [[list(p) for p in t] for t in want[0]]
        assert res[1:] == want[1:]
    # moved, tangencies hold up to rounding, and a few regions may find nothing
    assert answered == len(regions) if move == "as is" else answered >= 0.9 * len(regions)


def test_the_cases_are_covered():
    """The shapes reach every branch: four arcs, straight sides, both fans, kites, C*."""
    patterns, names = set(), set()
    for make in SHAPES.values():
        packing = nonobtuse.pack(make())
        for region in four_sided_regions(packing):
            lines = sum(s.disk is None for s in region.sides)
            res = scalar(packing, region.sides)
            patterns.add(lines)
            names.add((lines, res[1], len(res[0]) if res[0] else 0))
    assert patterns >= {0, 1, 2}
    kinds = {name for _, name, _ in names}
    assert kinds >= {"four-sided power fan", "four-sided kites", "four-sided centring disk"}
    # fans of 10 and 12 (with q) among the four-arc regions; kites split three ways
    assert {(0, "four-sided power fan", 10), (0, "four-sided power fan", 12)} & names
    assert len({n for lines, name, n in names if name == "four-sided kites"}) >= 3


def test_packing_keeps_the_regions_own_triangulations(packing):
    """Every construction kept by stage 1 is the one assembly would make for that region."""
    kept = packing.constructions
    four = [q for q, r in enumerate(packing.regions) if r.n_sides == 4 and not r.holds_vertex]
    assert set(four) <= set(kept)
    for q in four:
        assert bits(kept[q]) == bits(triangulate_region(packing, packing.regions[q]))
    mesh = nonobtuse.triangulate(packing.region, simplify=False)
    assert nonobtuse.verify(packing.region, mesh.points, mesh.triangles)


def test_triangulate_sides_many_in_order(packing, batch_min):
    """The batch of a level: the regions' results in order, three-sided ones included."""
    regions = [r for r in packing.regions if not r.holds_vertex]
    got = triangulate_sides_many(
        [r.sides for r in regions],
        packing.disks,
        packing.edge_start,
        packing.edge_end,
        packing.edge_normal,
    )
    for region, res in zip(regions, got, strict=True):
        assert bits(res) == bits(triangulate_region(packing, region))


def test_huge_or_not_finite_rows_are_left_to_the_scalar_code():
    packing = nonobtuse.pack(shapes.star(3, 60))
    regions = [r for r in four_sided_regions(packing) if all(s.disk is not None for s in r.sides)]
    sides = [r.sides for r in regions[:6]]
    disk = np.array([[s.disk for s in ss] for ss in sides])
    centres = packing.disks[disk, :2].copy()
    radii = packing.disks[disk, 2].copy()
    ts = np.array([[s.start for s in ss] for ss in sides])
    centres[1, 2] = (1e80, 0.0)
    radii[2, 0] = math.nan
    ts[3, 1] = (math.inf, 0.0)
    zero = np.zeros_like(ts)
    out = fs.triangulate_four_many((False,) * 4, centres, radii, ts, zero, zero)
    assert [r is None for r in out] == [False, True, True, True, False, False]
    for q in (0, 4, 5):
        assert bits(out[q]) == bits(scalar(packing, sides[q]))


# -- the vectorised pieces against the scalar functions --------------------------


def arrays(triangles):
    return np.array(triangles, dtype=np.float64).reshape(-1, 3, 2)


def test_nonobtuse_at_many_is_nonobtuse_at():
    cases = arrays(triangle_cases(4))
    where = np.ones(len(cases), dtype=bool)
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        a, b, c = cases[:, i], cases[:, j], cases[:, k]
        got = fs._nonobtuse_at_many(a, b, c, where)
        want = [nonobtuse_at(*abc) for abc in zip(a.tolist(), b.tolist(), c.tolist(), strict=True)]
        assert got.tolist() == want
    assert not fs._nonobtuse_at_many(a, b, c, ~where).any()


def test_good_many_is_good():
    rng = np.random.default_rng(5)
    cases = triangle_cases(5)
    # rows of 1 to 5 triangles, with a mask of which a row has
    rows = [[cases[i] for i in rng.integers(0, len(cases), 5)] for _ in range(4000)]
    valid = rng.random((len(rows), 5)) < 0.8
    tris = np.array(rows, dtype=np.float64)
    got = fs._good_many(tris, np.ones(len(rows), dtype=bool), valid)
    want = [
        good([t for t, v in zip(row, keep, strict=True) if v])
        for row, keep in zip(rows, valid, strict=True)
    ]
    assert got.tolist() == want
    # the near-right ones, one per row: both answers, and the slow branch taken
    right = near_right(rng, 5000)
    got = fs._good_many(arrays(right)[:, None], np.ones(len(right), dtype=bool))
    assert got.tolist() == [good([t]) for t in right]
    assert set(got.tolist()) == {True, False}


def test_has_sliver_many_is_has_sliver():
    rng = np.random.default_rng(6)
    tris = [t for t in near_right(rng, 20000) if good([t])]
    slack = [fs._slack_many(arrays([t]))[0] for t in tris]
    for limit in (1e-11, 1e-9):
        # limits at some triangles' own slacks: the band around the limit is reached
        for lim in (limit, *rng.choice(slack, 20)):
            picks = [[tris[i] for i in rng.integers(0, len(tris), 6)] for _ in range(500)]
            got = fs._has_sliver_many(
                arrays(picks).reshape(-1, 6, 3, 2), np.ones(500, bool), None, lim
            )
            assert got.tolist() == [has_sliver(p, lim) for p in picks]


def test_on_edge_many_is_point_on_segment():
    rng = np.random.default_rng(8)
    m = 3000
    a = rng.uniform(-10, 10, (m, 2))
    b = rng.uniform(-10, 10, (m, 2))
    b[::5, 0] = a[::5, 0]  # upright edges
    b[1::5, 1] = a[1::5, 1]  # flat edges
    p = a + rng.uniform(-0.5, 1.5, (m, 1)) * (b - a) + rng.normal(0, 1e-3, (m, 2))
    got = fs._on_edge_many(a, b, p)
    want = np.array(
        [point_on_segment(*(tuple(x) for x in abp)) for abp in zip(a, b, p, strict=True)]
    )
    assert got.view(np.uint64).tobytes() == want.view(np.uint64).tobytes()
