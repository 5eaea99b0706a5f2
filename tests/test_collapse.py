"""Pairs of Steiner points collapsed into one (nonobtuse.triangulation.collapse).

Every mesh made here goes through the exact verifier; the search for the new
point is checked on polygons whose fans have exactly one place for it.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from hypothesis import HealthCheck, given, settings

import nonobtuse
from nonobtuse.triangulation import collapse as col
from nonobtuse.triangulation import simplify as simp
from nonobtuse.triangulation.common import HALF_PI, max_angle


def given_kinds(triangles):
    return np.array(["given"] * len(triangles), dtype=object)


def angle_bound(points, triangles):
    """As test_triangulate.angle_bound: what rounding alone can cause."""
    p = points[triangles]
    shortest = min(np.hypot(*(p[:, i] - p[:, (i + 1) % 3]).T).min() for i in range(3))
    return max(1e-10, 64 * np.spacing(np.abs(points).max()) / shortest)


def check_mesh(region, before, after, protected):
    """The properties every collapse keeps, on the mesh ``before`` and its result ``after``."""
    (p0, _, _), (points, triangles, kinds) = before, after
    cert = nonobtuse.verify(region, points, triangles)
    assert cert.valid, cert.summary()
    assert cert.ok(angle_bound(points, triangles)), cert.summary()
    assert len(kinds) == len(triangles) and triangles.dtype == np.int64
    # the protected points stay, first and in order
    k = int(np.sum(protected))
    assert np.array_equal(points[:k], p0[protected])
    # a point on P's boundary never moves: the boundary's points were there before
    old = {tuple(p) for p in p0.tolist()}
    on_boundary = simp._on_boundary(triangles, len(points))
    assert all(tuple(p) in old for p in points[on_boundary].tolist())
    # a new triangle is nonobtuse up to the capped slack (and the ulps of the angle)
    for t in triangles[np.asarray(kinds) == simp.SIMPLIFIED].tolist():
        corners = tuple(tuple(points[i]) for i in t)
        assert max_angle(corners) <= HALF_PI + simp.SLACK_CAP + 1e-15
    return cert


def hexagon_pair():
    """A regular hexagon (protected) with two points u, v inside on an edge uv.

    Every triangle of the hexagon's corners has an angle of 120 degrees or
    more, so the pair cannot go, and the points are placed so that neither can
    alone (their stars are obtuse: the pass needs no nonobtuse input); one
    point at the centre fans the hexagon into six equilateral triangles.
    """
    angles = np.arange(6) * np.pi / 3
    corners = np.c_[np.cos(angles), np.sin(angles)]
    pts = np.vstack([corners, [(-0.4, 0.4), (0.4, -0.4)]])
    u, v = 6, 7
    tris = [(v, 5, 0), (v, 0, 1), (v, 1, u), (u, 1, 2), (u, 2, 3), (u, 3, 4), (u, 4, v), (v, 4, 5)]
    return pts, np.array(tris, dtype=np.int64), np.arange(8) < 6


def test_two_points_in_a_regular_hexagon_become_one():
    pts, tris, protected = hexagon_pair()
    region = nonobtuse.Region(pts[:6])
    assert nonobtuse.verify(region, pts, tris).valid
    alone = simp.simplify(pts, tris, given_kinds(tris), protected)
    assert len(alone[1]) == 8  # simplify keeps both
    assert simp._triangulate_star([tuple(pts[i]) for i in range(6)]) is None
    points, triangles, kinds = col.collapse(pts, tris, given_kinds(tris), protected)
    assert len(points) == 7 and len(triangles) == 6
    assert list(kinds) == [simp.SIMPLIFIED] * 6
    centre = points[6]
    assert np.hypot(*centre) < 0.3  # where a fan of six nonobtuse triangles is possible
    cert = check_mesh(region, (pts, tris, None), (points, triangles, kinds), protected)
    assert cert.obtuse_count == 0


def test_a_mesh_without_steiner_points_stays():
    pts = np.array([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
    tris = np.array([(0, 1, 2), (0, 2, 3)])
    points, triangles, kinds = col.collapse(pts, tris, given_kinds(tris), np.ones(4, bool))
    assert np.array_equal(points, pts) and np.array_equal(triangles, tris)
    assert list(kinds) == ["given"] * 2


def test_a_pair_in_a_trapezoid_stays():
    # four fan triangles need four right angles at w, on all four Thales circles,
    # which a trapezoid does not have in common; and no diagonal does it either
    trapezoid = [(1.0, 0.0), (3.0, 0.0), (4.0, 1.5), (0.0, 1.5)]
    pts = np.array([*trapezoid, (1.6, 0.8), (2.4, 0.7)])
    tris = np.array([(0, 1, 4), (1, 5, 4), (1, 2, 5), (2, 3, 5), (3, 4, 5), (3, 0, 4)])
    protected = np.arange(6) < 4
    points, triangles, kinds = col.collapse(pts, tris, given_kinds(tris), protected)
    assert np.array_equal(points, pts) and np.array_equal(triangles, tris)
    assert list(kinds) == ["given"] * 6


def centres_of(polygon):
    """:func:`collapse._centres` of one polygon, seeded at its corners' mean."""
    xy = np.asarray(polygon, dtype=float)
    corners = np.arange(len(xy))[None, :]
    count = np.array([len(xy)])
    xe, ye = col._wrapped(xy, corners, count)
    mean = xy.mean(axis=0)
    wx, wy, score = col._centres(xe, ye, count, np.array([[mean[0]]]), np.array([[mean[1]]]))
    ok = score >= 0
    ok[ok] = col._fan_ok(xe[ok], ye[ok], count[ok], wx[ok], wy[ok])
    return float(wx[0]), float(wy[0]), bool(ok[0])


def test_a_straight_corner_pins_the_new_point_to_its_perpendicular(monkeypatch):
    # the fan of the unit square with a corner at (0.3, 0) has right angles there:
    # w lies on x = 0.3 (with 0 < y <= 0.1), and nowhere else
    polygon = [(0.0, 0.0), (0.3, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    wx, wy, ok = centres_of(polygon)
    assert ok and wx == 0.3 and 0.0 < wy <= 0.1
    # a search in the plane does not find that line
    monkeypatch.setattr(col, "TIGHT", -1.0)
    assert not centres_of(polygon)[2]


def test_two_straight_corners_give_the_crossing_of_their_perpendiculars():
    polygon = [(0.0, 0.0), (0.3, 0.0), (1.0, 0.0), (1.0, 0.08), (1.0, 1.0), (0.0, 1.0)]
    wx, wy, ok = centres_of(polygon)
    assert ok and (wx, wy) == (0.3, 0.08)


def test_no_new_point_where_the_perpendiculars_meet_outside():
    # an obtuse triangle with its sides' midpoints as corners: w would have to lie on
    # the three perpendicular bisectors, at the circumcentre, which is outside
    a, b, c = np.array([0.0, 0.0]), np.array([2.0, 0.0]), np.array([1.0, 0.25])
    polygon = [a, (a + b) / 2, b, (b + c) / 2, c, (c + a) / 2]
    assert not centres_of(polygon)[2]
    # an acute one has its circumcentre inside, and the fan from it is nonobtuse
    c = np.array([1.0, 1.2])
    wx, wy, ok = centres_of([a, (a + b) / 2, b, (b + c) / 2, c, (c + a) / 2])
    assert ok and wx == 1.0 and np.isclose(np.hypot(wx, wy), np.hypot(wx - c[0], wy - c[1]))


def assembled_of(region):
    """The mesh of ``region`` as stage 2 assembles it, which triangulate passes to collapse."""
    mesh = nonobtuse.triangulate(region, simplify=False)
    protected = np.zeros(mesh.n_points, bool)
    protected[: region.n_vertices + len(region.points)] = True
    return (mesh.points, mesh.triangles, mesh.kinds), protected


def mesh_of(region):
    """The simplified mesh of ``region`` (collapse takes any nonobtuse mesh)."""
    (points, triangles, kinds), protected = assembled_of(region)
    points, triangles, kinds = simp.simplify(points, triangles, kinds, protected)
    return (points, triangles, kinds), np.arange(len(points)) < protected.sum()


@pytest.mark.parametrize("source", ["assembled", "simplified"])
@pytest.mark.parametrize("shape", list(shapes.MESH_PASS_SHAPES))
def test_collapse_keeps_meshes_valid_and_removes_many_triangles(shape, source):
    region = shapes.MESH_PASS_SHAPES[shape]()
    given, protected = (assembled_of if source == "assembled" else mesh_of)(region)
    after = col.collapse(*given, protected)
    check_mesh(region, given, after, protected)
    # a third of the triangles go, at least (about half of simplify's on these shapes)
    assert len(after[1]) < 2 / 3 * len(given[1])
    # same input, same output
    again = col.collapse(*given, protected)
    assert after[0].tobytes() == again[0].tobytes()
    assert np.array_equal(after[1], again[1]) and list(after[2]) == list(again[2])


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(shapes.regions(max_outer=12, max_holes=2))
def test_collapse_on_random_regions(region):
    given, protected = mesh_of(region)
    after = col.collapse(*given, protected)
    check_mesh(region, given, after, protected)
    assert len(after[1]) <= len(given[1])


def test_triangulate_collapses_the_assembled_mesh():
    region = shapes.five_holes()
    mesh = nonobtuse.triangulate(region)
    assert mesh.verify().ok()
    given, protected = assembled_of(region)
    points, triangles, kinds = col.collapse(*given, protected)
    assert mesh.points.tobytes() == points.tobytes()
    assert np.array_equal(mesh.triangles, triangles) and list(mesh.kinds) == list(kinds)
    assert mesh.assembled is not None and len(mesh.assembled[1]) > 2 * mesh.n_triangles


def test_nothing_moves_after_the_last_round():
    # the rounds after the first look only at the points whose stars changed;
    # a round over every point of the result finds nothing either, and neither
    # does simplify
    given, protected = mesh_of(shapes.five_holes())
    points, triangles, kinds = col.collapse(*given, protected)
    fixed = np.arange(len(points)) < protected.sum()
    again = col._collapse_round(points, triangles, kinds, fixed, np.ones(len(points), bool))
    assert again[-1] == 0 and np.array_equal(again[1], triangles)
    assert len(simp.simplify(points, triangles, kinds, fixed)[1]) == len(triangles)


def hexagon_with_a_point_on_a_side():
    """A regular hexagon (protected), a point b on its bottom side and one, v, inside."""
    angles = np.arange(6) * np.pi / 3
    corners = np.c_[np.cos(angles), np.sin(angles)]
    pts = np.vstack([corners, [(0.1, corners[4, 1]), (0.3, -0.5)]])
    b, v = 6, 7
    tris = [(4, b, v), (b, 5, v), (5, 0, v), (0, 1, v), (1, 2, v), (2, 3, v), (3, 4, v)]
    return pts, np.array(tris, dtype=np.int64), np.arange(8) < 6


def test_a_point_on_the_boundary_goes_and_its_neighbour_moves():
    pts, tris, protected = hexagon_with_a_point_on_a_side()
    region = nonobtuse.Region(pts[:6])
    assert nonobtuse.verify(region, pts, tris).valid
    assert len(simp.simplify(pts, tris, given_kinds(tris), protected)[1]) == 7  # both stay
    points, triangles, kinds = col.collapse(pts, tris, given_kinds(tris), protected)
    # b is gone, v has moved to where the hexagon's fan is nonobtuse (its centre)
    assert len(points) == 7 and len(triangles) == 6
    assert np.hypot(*points[6]) < 0.3
    cert = check_mesh(region, (pts, tris, None), (points, triangles, kinds), protected)
    assert cert.obtuse_count == 0


def test_a_point_on_the_boundary_and_one_inside_go_together():
    # the square's bottom side holds b; without b and v the square is two halves
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    pts = np.array([*square, (0.3, 0.0), (0.5, 0.3)])
    b, v = 4, 5
    tris = np.array([(0, b, v), (b, 1, v), (1, 2, v), (2, 3, v), (3, 0, v)])
    protected = np.arange(6) < 4
    n = len(pts)
    by_point, first = simp._corner_index(tris, n)
    boundary = simp._on_boundary(tris, n)
    deg, link = col._links(tris, by_point, first, ~protected & ~boundary)
    fans = [col._fans(pts, tris, by_point, first, np.array([b]), 2)]
    assert np.array_equal(fans[0][1], [[1, v, 0]])  # b's fan, counter-clockwise
    ((bs, vs, corners, removal, moved),) = col._boundary_pairs(deg, link, fans, np.ones(n, bool))
    assert (bs.tolist(), vs.tolist(), corners.tolist(), removal, moved) == (
        [b],
        [v],
        [[1, 2, 3, 0]],
        3,
        1,
    )
    points, triangles, kinds = col.collapse(pts, tris, given_kinds(tris), protected)
    assert np.array_equal(points, pts[:4]) and len(triangles) == 2
    region = nonobtuse.Region(square)
    assert check_mesh(region, (pts, tris, None), (points, triangles, kinds), protected).ok(0.0)


def turns_and_convexity(polygon):
    xy = np.asarray(polygon, dtype=float)
    count = np.array([len(xy)])
    xe, ye = col._wrapped(xy, np.arange(len(xy))[None, :], count)
    (sine, cosine), *_ = col._turns(xe, ye, count)
    return sine[0], cosine[0], bool(col._convex(xe, ye, count)[0])


def test_turns_and_convexity():
    # a square with a corner on a side: turns of 90 degrees, and a straight one
    sine, cosine, convex = turns_and_convexity([(0, 0), (0.3, 0), (1, 0), (1, 1), (0, 1)])
    assert np.allclose(sine, [1, 0, 1, 1, 1], atol=1e-15) and cosine[1] == 1.0 and convex
    # an L: one corner turns right
    assert not turns_and_convexity([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])[2]
    # a needle pointing in (a turn of almost -180 degrees) is no convex corner either
    assert not turns_and_convexity([(0, 0), (2, 0), (1, 1e-13), (2, 1), (0, 1)])[2]
