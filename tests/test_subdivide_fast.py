"""The faster subdivision gives the very packing of the plain code (issue 6).

Stage 1's subdivision (:func:`nonobtuse.packing.pack._subdivide`) has three
shortcuts, each checked here against the plain code it replaces, bit for bit:

* :func:`.subdivide._triangulate` runs its qhull calls in two threads: the
  triangles are those of one call after the other, whatever the split;
* :func:`.subdivide.split_polygon` works on Python floats and finds each
  tangency point's direction once: its pieces are those of the former code
  (kept below as :func:`split_polygon_reference`), coordinate for coordinate;
* a level's checks read the regions' sides from the side table
  (:func:`.pack._level_checks`): the same admissibility as :func:`.pack._admissible`,
  and stage 2 (:func:`.assemble.triangulate_sides_many` with ``quads``) the
  same results as from the :class:`.Side` objects.

End to end, the packing of the shortcuts is the packing of the plain code
(disks, regions, constructions) and its mesh passes the exact verifier.
"""

from __future__ import annotations

import importlib
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import shapes

import nonobtuse
from nonobtuse.packing.arcpolygon import Side, SideArrays, cw_angle, split_side
from nonobtuse.packing.subdivide import tangency_point

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import common  # noqa: E402  (the benchmarks' generators)

# the modules (the package's attributes of these names are functions)
sub = importlib.import_module("nonobtuse.packing.subdivide")
packmod = importlib.import_module("nonobtuse.packing.pack")
assemble_module = importlib.import_module("nonobtuse.triangulation.assemble")

SHAPES = {
    "star": lambda: shapes.star(3, 60),
    "comb": shapes.comb,
    "spiral": shapes.spiral,
    "five_holes": shapes.five_holes,
    "point_holes": shapes.point_holes,
    "offset_1e6": shapes.offset_1e6,
    "integer_orthogonal": shapes.integer_orthogonal,
    "simple_400": lambda: common.simple_polygon(400, 0),
    "holes_300": lambda: common.holes_polygon(300, 1),
}


def split_polygon_reference(sides, arr, disk_index, disk, touch, first=0):
    """:func:`.subdivide.split_polygon` as it was (numpy scalars, cw_angle per arc)."""
    x = (disk[0], disk[1])
    r = disk[2]
    touch = sorted(int(j) for j in touch)
    points = [tangency_point(arr, first + j, x, r) for j in touch]
    halves = []
    for j, t in zip(touch, points, strict=True):
        centre = tuple(arr.centre[first + j]) if arr.is_arc[first + j] else None
        halves.append(split_side(sides[j], t, centre))
    k = len(touch)
    pieces = []
    for q in range(k):
        a, b = touch[q], touch[(q + 1) % k]
        ta, tb = points[q], points[(q + 1) % k]
        body = [halves[q][1]]
        body += sides[a + 1 : b] if a < b else sides[a + 1 :] + sides[:b]
        body.append(halves[(q + 1) % k][0])
        body.append(Side(disk_index, -1, tb, ta, cw_angle(x, tb, ta) or 2 * math.pi))
        pieces.append(body)
    return pieces, points


def hexes(values):
    """Floats as their exact hex strings (equal values of float and numpy float alike)."""
    return tuple(float(v).hex() for v in values)


def side_bits(s: Side):
    return (s.disk, s.edge, hexes(s.start), hexes(s.end), float(s.sweep).hex())


def packing_bits(p):
    """Everything a packing holds that later stages read, as comparable bits."""
    regions = [(tuple(side_bits(s) for s in r.sides), r.vertex, r.id) for r in p.regions]
    cons = {k: repr(v) for k, v in p.constructions.items()}
    return p.disks.tobytes(), tuple(p.disk_kinds), regions, cons, p.extra_splits


@pytest.fixture(scope="module", params=sorted(SHAPES))
def region(request):
    return SHAPES[request.param]()


@pytest.fixture(scope="module")
def packing(region):
    with np.errstate(all="ignore"):
        return nonobtuse.pack(region)


# -- split_polygon ------------------------------------------------------------


def test_split_polygon_is_the_reference(region, monkeypatch):
    """Every single-disk split of a packing: the reference's pieces and points, bit for bit."""
    seen = []
    fast = packmod.split_polygon

    def spy(sides, arr, disk_index, disk, touch, first=0):
        got = fast(sides, arr, disk_index, disk, touch, first)
        want = split_polygon_reference(sides, arr, disk_index, disk, touch, first)
        assert [[side_bits(s) for s in p] for p in got[0]] == [
            [side_bits(s) for s in p] for p in want[0]
        ]
        assert [hexes(t) for t in got[1]] == [hexes(t) for t in want[1]]
        seen.append(len(touch))
        return got

    monkeypatch.setattr(packmod, "split_polygon", spy)
    with np.errstate(all="ignore"):
        nonobtuse.pack(region)
    assert seen


# -- the level's checks from the side table ----------------------------------


def odd_regions(packing):
    """Regions the checks must turn down or accept: five sides, a disk or an edge twice
    (at every pair of places), a full circle, arcs just below and just above the limit."""
    arcs = [s for r in packing.regions for s in r.sides if s.disk is not None]
    lines = [s for r in packing.regions for s in r.sides if s.disk is None]
    a, b = arcs[0], arcs[1]
    full = Side(a.disk, -1, a.start, a.start, 2 * math.pi)
    # the limit is 2 pi - 1e-9: just below, and just above it
    nearly = Side(a.disk, -1, a.start, a.end, 2 * math.pi - 2e-9)
    almost = Side(a.disk, -1, a.start, a.end, 2 * math.pi - 5e-10)
    out = [[a, b, a], [full], [b, nearly], [b, almost], [arcs[2], b, almost]]
    out += [[a, b, arcs[2], arcs[3], arcs[4]], [a, b, arcs[2], a], [a, b, b, arcs[2]]]
    if lines:
        e = lines[0]
        out += [[e, b, e, a], [b, e, a, arcs[2]], [e, a, e]]
    return out


def test_level_checks_are_admissible(packing):
    """_level_checks on a table of sides: _admissible's answer for each region, and the
    four-sided admissible ones' sides as the Side objects say."""
    regions = [list(r.sides) for r in packing.regions if not r.holds_vertex]
    regions += odd_regions(packing)
    sides = [s for r in regions for s in r]
    table = SideArrays(sides, packing.disks, packing.edge_normal)
    # rows in another order than the table's, as the levels' are
    rows = np.arange(len(sides))[::-1].copy()
    sizes = [len(r) for r in regions]
    order = []
    at = len(sides)
    for r in regions:
        at -= len(r)
        order.append(list(range(at, at + len(r))))
    table = table.take(rows)
    flat = np.concatenate([np.asarray(o[::-1]) for o in order]).astype(np.int64)
    admissible, four, (lines, index, starts) = packmod._level_checks(table, flat, sizes)
    want = [packmod._admissible(r) for r in regions]
    assert admissible.tolist() == want
    assert four.tolist() == [w and len(r) == 4 for w, r in zip(want, regions, strict=True)]
    assert not all(want) and any(want)
    quads = [r for r, f in zip(regions, four, strict=True) if f]
    assert lines.tolist() == [[s.disk is None for s in r] for r in quads]
    assert index.tolist() == [[s.edge if s.disk is None else s.disk for s in r] for r in quads]
    assert [hexes(p.ravel()) for p in starts] == [
        hexes([c for s in r for c in s.start]) for r in quads
    ]


@pytest.mark.parametrize("batch_min", [1, 24])
def test_stage2_from_the_table_is_stage2_from_the_sides(region, monkeypatch, batch_min):
    """Every level's stage 2 with ``quads`` (read from the table): the quads are the Side
    objects' values, and the results those of the Side objects' own path."""
    monkeypatch.setattr(assemble_module, "BATCH_MIN", batch_min)
    levels = []
    plain = packmod._stage2
    # the regions left to the scalar code: as few with quads as without
    scalar = assemble_module.triangulate_sides
    left = [0]

    def count(*args):
        left[0] += 1
        return scalar(*args)

    monkeypatch.setattr(assemble_module, "triangulate_sides", count)

    def spy(b, regions, quads=None):
        left[0] = 0
        got = plain(b, regions, quads)
        fast_left = left[0]
        if quads is not None:
            lines, index, starts = quads
            assert lines.tolist() == [[s.disk is None for s in r] for r in regions]
            assert index.tolist() == [
                [s.edge if s.disk is None else s.disk for s in r] for r in regions
            ]
            assert starts.shape == (len(regions), 4, 2)
            assert [hexes(p.ravel()) for p in starts] == [
                hexes([c for s in r for c in s.start]) for r in regions
            ]
            left[0] = 0
            want = plain(b, regions)
            assert [repr(g) for g in got] == [repr(w) for w in want]
            assert fast_left == left[0]
            levels.append(len(regions))
        return got

    monkeypatch.setattr(packmod, "_stage2", spy)
    with np.errstate(all="ignore"):
        nonobtuse.pack(region)
    assert sum(levels) > 0


# -- qhull in two threads ------------------------------------------------------


def captured_rounds(region, monkeypatch):
    """The inputs of every _triangulate call while packing ``region``."""
    calls = []
    plain = sub._triangulate

    def spy(pts, cuts):
        calls.append((pts.copy(), np.array(cuts)))
        return plain(pts, cuts)

    monkeypatch.setattr(sub, "_triangulate", spy)
    with np.errstate(all="ignore"):
        nonobtuse.pack(region)
    monkeypatch.setattr(sub, "_triangulate", plain)
    return calls


def test_threaded_qhull_is_one_call_after_the_other(region, monkeypatch):
    """_triangulate split in two runs (at its own point and at others) gives the serial
    triangles, samples and origins."""
    calls = captured_rounds(region, monkeypatch)
    monkeypatch.setattr(sub, "_cores", lambda: 2)
    monkeypatch.setattr(sub, "THREADS", True)
    split = 0
    for pts, cuts in calls:
        n = len(cuts) - 1
        monkeypatch.setattr(sub, "_split_point", lambda npts: None)
        want = sub._triangulate(pts, cuts)
        for at in sorted({1, n // 3, n // 2, n - 1} & set(range(1, n))):
            monkeypatch.setattr(sub, "_split_point", lambda npts, at=at: at)
            got = sub._triangulate(pts, cuts)
            for g, w in zip(got, want, strict=True):
                assert g.dtype == w.dtype and np.array_equal(g, w)
            split += 1
    assert split or all(len(c) == 2 for _, c in calls)


def balanced(npts, at):
    """Whether the runs ``:at`` and ``at:`` differ in cost by at most one polygon's."""
    cost = np.asarray(npts) + sub.THREAD_CALL_COST
    return abs(int(cost[:at].sum()) - int(cost[at:].sum())) <= int(cost.max())


def test_split_point():
    """Two runs only with two cores and enough work in each, about equal in cost."""
    many = np.full(400, 50)
    assert sub._split_point(many, cores=2) == 200
    assert sub._split_point(many, cores=1) is None
    assert sub._split_point(np.full(10, 50), cores=2) is None
    assert sub._split_point(np.array([10**6]), cores=2) is None
    rng = np.random.default_rng(0)
    for npts in (
        rng.integers(20, 80, 3000),
        np.concatenate(([10**5], np.full(3000, 40))),
        np.concatenate((np.full(3000, 40), [10**5])),
        np.array([10**5, 10**5]),
    ):
        at = sub._split_point(npts, cores=2)
        assert at is not None and 1 <= at < len(npts) and balanced(npts, at)
        cost = np.cumsum(npts + sub.THREAD_CALL_COST)
        assert min(cost[at - 1], cost[-1] - cost[at - 1]) >= sub.THREAD_MIN_COST
    # a huge polygon and a little work: not worth a thread
    assert sub._split_point(np.array([10**5, 50]), cores=2) is None


# -- end to end ------------------------------------------------------------------


def test_packing_is_the_plain_codes(region, packing, monkeypatch):
    """The shortcuts' packing is the plain code's, and its mesh is verified."""
    plain_stage2 = packmod._stage2
    monkeypatch.setattr(packmod, "split_polygon", split_polygon_reference)
    monkeypatch.setattr(packmod, "_stage2", lambda b, regions, quads=None: plain_stage2(b, regions))
    monkeypatch.setattr(sub, "THREADS", False)
    with np.errstate(all="ignore"):
        plain = nonobtuse.pack(region)
    assert packing_bits(plain) == packing_bits(packing)
    monkeypatch.undo()
    with np.errstate(all="ignore"):
        mesh = nonobtuse.triangulate(region)
    assert nonobtuse.verify(region, mesh.points, mesh.triangles)


def test_the_collector_is_left_as_it_was(monkeypatch):
    """_subdivide turns the cyclic collector off while it runs, and back on only if it was."""
    import gc

    states = []
    levels = packmod._subdivide_levels

    def spy(*args):
        states.append(gc.isenabled())
        return levels(*args)

    monkeypatch.setattr(packmod, "_subdivide_levels", spy)
    assert gc.isenabled()
    nonobtuse.pack(shapes.comb())
    assert gc.isenabled()
    gc.disable()
    try:
        nonobtuse.pack(shapes.comb())
        assert not gc.isenabled()
    finally:
        gc.enable()
    assert states == [False, False]
