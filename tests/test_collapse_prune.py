"""The collapse searches skipped as hopeless (nonobtuse.triangulation.collapse._linear_empty).

A fan triangle (w, a, b) on edge ab of the joint polygon Q is nonobtuse only
if w lies in the strip over ab and left of it; where those half-planes
(relaxed by a margin) have no common point, the search for w cannot succeed
and is skipped.  Checked here: the skip never drops a problem that the search
solves (on the problems of real meshes, the search run on all of them), the
collapse pass gives the same bits with and without it, and the test is exact
enough: on random convex polygons it agrees with a linear programme wherever
that one is clear, and it rejects hand-built polygons with no room.  Every
mesh made here goes through the exact verifier.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from scipy.optimize import linprog
from shapes import assembled

import nonobtuse
from nonobtuse.triangulation import collapse as col


def angle_bound(points, triangles):
    """As test_collapse.angle_bound: what rounding alone can cause."""
    p = points[triangles]
    shortest = min(np.hypot(*(p[:, i] - p[:, (i + 1) % 3]).T).min() for i in range(3))
    return max(1e-10, 64 * np.spacing(np.abs(points).max()) / shortest)


def verified(region, points, triangles):
    """Whether the exact verifier finds the mesh valid and nonobtuse up to rounding."""
    cert = nonobtuse.verify(region, points, triangles)
    return cert.valid and cert.ok(angle_bound(points, triangles))


def problems_of(mesh, monkeypatch):
    """Collapse the mesh with every search run; the searches' inputs, and the mesh verified."""
    reg, pts, tris, kinds, protected = mesh
    calls = []
    centres = col._centres

    def recording(*args):
        calls.append(tuple(np.array(a) for a in args))
        return centres(*args)

    with monkeypatch.context() as m:
        m.setattr(col, "_PRUNE", False)
        m.setattr(col, "_centres", recording)
        out = col.collapse(pts, tris, kinds, protected)
    assert verified(reg, out[0], out[1])
    return calls, out


def polygon(corners):
    """One convex polygon's (xe, ye, count) as the search takes them (:func:`col._wrapped`)."""
    xy = np.asarray(corners, float)
    count = np.array([len(xy)])
    return (*col._wrapped(xy, np.arange(len(xy))[None, :], count), count)


def search(xe, ye, count, monkeypatch):
    """The search's score on every problem (none skipped)."""
    mean_x, mean_y = col._mean(xe, count), col._mean(ye, count)
    seeds_x, seeds_y = np.repeat(mean_x[:, None], 4, 1), np.repeat(mean_y[:, None], 4, 1)
    with monkeypatch.context() as m:
        m.setattr(col, "_PRUNE", False)
        return col._centres(xe, ye, count, seeds_x, seeds_y)[2]


@pytest.mark.parametrize(
    "shape", [shapes.five_holes, shapes.offset_1e6, shapes.comb, lambda: shapes.star(3, 40)]
)
def test_no_problem_that_the_search_solves_is_skipped(shape, monkeypatch):
    calls, _ = problems_of(assembled(shape()), monkeypatch)
    skipped = solved = total = 0
    for xe, ye, count, seeds_x, seeds_y in calls:
        hopeless = col._hopeless(xe, ye, count)
        with monkeypatch.context() as m:
            m.setattr(col, "_PRUNE", False)
            wx, wy, score = col._centres(xe, ye, count, seeds_x, seeds_y)
        found = score >= 0
        found[found] = col._fan_ok(xe[found], ye[found], count[found], wx[found], wy[found])
        # a skipped problem's search never reaches a nonobtuse fan (not even before the test)
        assert not (hopeless & (score >= 0)).any()
        assert not (hopeless & found).any()
        # with the skip: the same answers on the others, none on the skipped ones
        px, py, ps = col._centres(xe, ye, count, seeds_x, seeds_y)
        keep = ~hopeless
        assert np.array_equal(px[keep], wx[keep]) and np.array_equal(py[keep], wy[keep])
        assert np.array_equal(ps[keep], score[keep]) and np.all(ps[hopeless] == -np.inf)
        skipped += int(hopeless.sum())
        solved += int(found.sum())
        total += len(xe)
    # the skip does something: a good share of the searches
    assert solved > 0 and skipped > total // 5


@pytest.mark.parametrize("shape", [shapes.five_holes, shapes.offset_1e6, shapes.grid_holes])
def test_collapse_is_bit_identical_with_the_skip(shape, monkeypatch):
    mesh = assembled(shape())
    reg, pts, tris, kinds, protected = mesh
    _, want = problems_of(mesh, monkeypatch)
    got = col.collapse(pts, tris, kinds, protected)
    assert got[0].tobytes() == want[0].tobytes()
    assert np.array_equal(got[1], want[1]) and list(got[2]) == list(want[2])
    assert verified(reg, got[0], got[1])


#: a triangle's corners cut unevenly (0.1 along one side, 0.3 along the other): the strips over
#: the three short cuts run along lines that miss each other by far more than their widths
PINWHEEL = [(0.05, 0.087), (0.3, 0.0), (9.9, 0.0), (9.85, 0.26), (5.05, 8.573), (4.85, 8.4)]


def test_rejects_a_polygon_with_no_room(monkeypatch):
    xe, ye, count = polygon(PINWHEEL)
    assert col._hopeless(xe, ye, count).tolist() == [True]
    assert search(xe, ye, count, monkeypatch)[0] < 0
    # scaled down and moved far away: the same answer
    xe, ye, count = polygon(np.array(PINWHEEL) * 1e-3 + 1e6)
    assert col._hopeless(xe, ye, count).tolist() == [True]


def test_rejects_a_bisector_with_no_room(monkeypatch):
    # tight corner (5, 0): w = (5, t), t > 0, but the strip over (10, 1) (8, 2) needs t <= -4
    xe, ye, count = polygon([(0, 0), (5, 0), (10, 0), (10, 1), (8, 2)])
    assert col._hopeless(xe, ye, count).tolist() == [True]
    assert search(xe, ye, count, monkeypatch)[0] < 0


def test_keeps_polygons_with_room(monkeypatch):
    # a square (its centre is a nonobtuse fan), a rectangle with a straight corner (the line
    # x = 5 crosses every strip; only the angle at w fails), a kite
    for corners, solvable in [
        ([(0, 0), (1, 0), (1, 1), (0, 1)], True),
        ([(0, 0), (5, 0), (10, 0), (10, 1), (0, 1)], False),
        ([(0, 0), (2, -1), (4, 0), (2, 3)], True),
    ]:
        xe, ye, count = polygon(corners)
        assert col._hopeless(xe, ye, count).tolist() == [False]
        assert bool(search(xe, ye, count, monkeypatch)[0] >= 0) == solvable


def room(corners):
    """The largest s such that some w lies s inside the strip over every edge (LP).

    The test without a tight corner looks at the strips alone (left of the
    edges is left out: it hardly ever matters).
    """
    xy = np.asarray(corners, float)
    a, b = xy, np.roll(xy, -1, axis=0)
    u = (b - a) / np.linalg.norm(b - a, axis=1)[:, None]
    normals = np.concatenate([u, -u])
    consts = np.concatenate([-(u * a).sum(1), (u * b).sum(1)])
    # n . w + c >= s  <=>  -n . w + s <= c; maximise s (at most 1)
    res = linprog(
        [0, 0, -1],
        A_ub=np.concatenate([-normals, np.ones((len(normals), 1))], axis=1),
        b_ub=consts,
        bounds=[(None, None), (None, None), (None, 1)],
        method="highs",
    )
    assert res.status == 0
    return res.x[2]


@pytest.mark.parametrize("seed", range(4))
def test_agrees_with_a_linear_programme(seed):
    # random convex polygons, stretched (thin ones have no room), of 4 to 12 corners
    rng = np.random.default_rng(seed)
    agree = clear = rejected = 0
    for _ in range(150):
        d = int(rng.integers(4, 13))
        angles = np.sort(rng.uniform(0, 2 * np.pi, d))
        xy = np.stack([np.cos(angles), np.sin(angles)], 1) * [1.0, rng.uniform(0.02, 1)]
        turn = rng.uniform(0, 2 * np.pi)
        rotation = np.array([[np.cos(turn), np.sin(turn)], [-np.sin(turn), np.cos(turn)]])
        xy = xy @ rotation * rng.uniform(1e-3, 1e3) + rng.normal(size=2) * 1e3
        xe, ye, count = polygon(xy)
        (sine, cosine), *_ = col._turns(xe, ye, count)
        if not col._convex(xe, ye, count)[0] or (sine[0, :d] < col.TIGHT).any():
            continue
        s = room(xy) / np.ptp(xy, axis=0).max()
        hopeless = bool(col._hopeless(xe, ye, count)[0])
        # never rejected with room; with a clear lack of it, rejected
        assert not (hopeless and s > -col.PRUNE_MARGIN)
        if abs(s) > 1e-6:
            clear += 1
            agree += hopeless == (s < 0)
        rejected += hopeless
    assert agree == clear and rejected > 10 and clear - rejected > 10
