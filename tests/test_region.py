"""Tests of the input model: conversion, orientation, exact validation."""

import copy
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from shapes import SHAPES, random_polygon_with_holes, regions

from nonobtuse.errors import InvalidRegionError
from nonobtuse.region import Region, _orient, as_region, regions_from_shapely


def signed_area(ring):
    x, y = ring[:, 0] - ring[0, 0], ring[:, 1] - ring[0, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


def square(x0=0.0, y0=0.0, side=1.0):
    return [(x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side)]


OUTER = square(0, 0, 10)


# --------------------------------------------------------------------------
# Fixture shapes
# --------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_every_shape_constructs(name):
    region = SHAPES[name]()
    assert signed_area(region.outer) > 0
    for hole in region.holes:
        assert signed_area(hole) < 0
    poly = region.to_shapely()
    assert poly.is_valid
    assert region.area == pytest.approx(poly.area, rel=1e-12)
    assert region.n_vertices == sum(len(r) for r in region.rings)
    for arr in (region.outer, region.points, *region.holes):
        assert arr.dtype == np.float64
        assert not arr.flags.writeable
        assert arr.ndim == 2 and arr.shape[1] == 2
    # rebuilding from the stored arrays is the identity
    again = Region(region.outer, region.holes, points=region.points)
    np.testing.assert_array_equal(again.outer, region.outer)
    for h1, h2 in zip(again.holes, region.holes, strict=True):
        np.testing.assert_array_equal(h1, h2)


def test_shape_features():
    assert SHAPES["collinear_square"]().n_vertices == 44
    assert len(SHAPES["grid_holes"]().holes) == 100
    assert len(SHAPES["five_holes"]().holes) == 5
    assert len(SHAPES["point_holes"]().points) == 3
    xmin, ymin, xmax, ymax = SHAPES["thin_rectangle"]().bounds
    assert (xmax - xmin) / (ymax - ymin) == 1000
    # the spikes have tip angles of 1e-3 radians
    ring = SHAPES["spikes"]().outer
    prev, nxt = np.roll(ring, 1, axis=0) - ring, np.roll(ring, -1, axis=0) - ring
    cos = (
        np.einsum("ij,ij->i", prev, nxt)
        / np.linalg.norm(prev, axis=1)
        / np.linalg.norm(nxt, axis=1)
    )
    angles = np.arccos(np.clip(cos, -1, 1))
    assert np.sum(np.isclose(angles, 1e-3, rtol=1e-6)) == 4


def test_random_polygon_with_holes_is_deterministic():
    a = random_polygon_with_holes(np.random.default_rng(5), 10, 3, 4)
    b = random_polygon_with_holes(np.random.default_rng(5), 10, 3, 4)
    np.testing.assert_array_equal(a.outer, b.outer)
    np.testing.assert_array_equal(a.points, b.points)
    assert len(a.holes) == 3 and len(a.points) == 4


@settings(max_examples=60, deadline=None)
@given(regions())
def test_random_regions_are_valid(region):
    assert region.n_vertices <= 40
    assert region.to_shapely().is_valid
    assert (
        shapely.contains_xy(region.to_shapely(), *region.points.T).all()
        if len(region.points)
        else True
    )
    # reversing every ring gives back the same normalised rings
    flipped = Region(region.outer[::-1], [h[::-1] for h in region.holes], points=region.points)
    np.testing.assert_array_equal(flipped.outer, region.outer)
    for h1, h2 in zip(flipped.holes, region.holes, strict=True):
        np.testing.assert_array_equal(h1, h2)
    # scaling by a power of two is exact, so validity is unchanged
    Region(
        region.outer * 2.0**-30,
        [h * 2.0**40 * 2.0**-70 for h in region.holes],
        points=region.points * 2.0**-30,
    )


@settings(max_examples=40, deadline=None)
@given(regions(max_holes=2))
def test_moving_a_point_hole_onto_the_boundary_is_rejected(region):
    points = np.concatenate([region.points, region.outer[:1]])
    with pytest.raises(InvalidRegionError, match="on the boundary"):
        Region(region.outer, region.holes, points=points)
    if region.holes:
        with pytest.raises(InvalidRegionError, match="touches the outer ring"):
            hole = np.concatenate([region.holes[0], region.outer[:1]])
            Region(region.outer, [hole])


# --------------------------------------------------------------------------
# Conversion
# --------------------------------------------------------------------------


def test_orientation_is_normalised():
    cw_outer = square(0, 0, 10)[::-1]
    ccw_hole = square(4, 4, 2)
    region = Region(cw_outer, [ccw_hole])
    assert signed_area(region.outer) > 0
    assert signed_area(region.holes[0]) < 0
    assert region.area == pytest.approx(96.0)
    region = Region(square(0, 0, 10), [square(4, 4, 2)[::-1]])
    assert signed_area(region.outer) > 0 and signed_area(region.holes[0]) < 0
    # a counter-clockwise input is kept as is
    np.testing.assert_array_equal(region.outer, np.array(square(0, 0, 10), dtype=float))


def test_input_is_never_mutated_or_aliased():
    outer = np.array(square(0, 0, 10) + [(0.0, 0.0)])[::-1]  # closed, clockwise, a view
    hole = np.array(square(4, 4, 2), dtype=float)  # counter-clockwise
    points = np.array([[1.0, 1.0], [-0.0, 5.0], [8.0, 8.0]])
    points[1, 0] = 2.0
    saved = [outer.copy(), hole.copy(), points.copy()]
    region = Region(outer, [hole], points=points)
    for before, after in zip(saved, (outer, hole, points), strict=True):
        np.testing.assert_array_equal(before, after)
    for mine in (outer, hole, points):
        for theirs in (region.outer, region.holes[0], region.points):
            assert not np.shares_memory(mine, theirs)
    outer[0, 0] = 99.0  # the caller's later changes do not reach the region
    assert region.outer.max() == 10.0

    lists = [
        list(map(list, square(0, 0, 10)))[::-1],
        [list(map(list, square(4, 4, 2)))],
        [[1.0, 1.0]],
    ]
    saved = copy.deepcopy(lists)
    Region(lists[0], lists[1], points=lists[2])
    assert lists == saved

    with pytest.raises(ValueError):
        region.outer[0, 0] = 1.0


def test_duplicates_dropped_collinear_kept():
    ring = [(0, 0), (0, 0), (1, 0), (2, 0), (2, 0), (2, 0), (2, 1), (0, 1), (0, 0), (0, 0)]
    region = Region(ring)
    assert region.outer.tolist() == [[0, 0], [1, 0], [2, 0], [2, 1], [0, 1]]
    # -0.0 and 0.0 are the same point
    region = Region([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-0.0, -0.0)])
    assert region.n_vertices == 3
    # collinear vertices stay, on the outer ring and on holes
    region = Region(
        [(0, 0), (1, 0), (2, 0), (3, 0), (3, 3), (0, 3)],
        [[(1, 1), (1.5, 1), (2, 1), (2, 2), (1, 2)]],
    )
    assert region.n_vertices == 11


def test_accessors():
    region = Region(OUTER, [square(2, 2, 1), square(6, 6, 2)], points=[(5, 1)])
    assert region.rings[0] is region.outer
    assert len(region.rings) == 3
    assert region.n_vertices == 12
    assert region.area == pytest.approx(100 - 1 - 4)
    assert region.bounds == (0.0, 0.0, 10.0, 10.0)
    assert repr(region) == "Region(12 vertices, 2 holes, 1 point holes)"
    starts, ends, ring_index, vertex_index = region.edges()
    assert starts.shape == ends.shape == (12, 2)
    assert ring_index.tolist() == [0] * 4 + [1] * 4 + [2] * 4
    assert vertex_index.tolist() == [0, 1, 2, 3] * 3
    np.testing.assert_array_equal(starts[4:8], region.holes[0])
    np.testing.assert_array_equal(ends[:4], np.roll(region.outer, -1, axis=0))
    # the region lies to the left of every edge: check at edge midpoints
    d = ends - starts
    probe = (starts + ends) / 2 + 1e-6 * np.c_[-d[:, 1], d[:, 0]]
    assert shapely.contains_xy(region.to_shapely(), probe[:, 0], probe[:, 1]).all()
    poly = region.to_shapely()
    assert isinstance(poly, shapely.Polygon) and len(poly.interiors) == 2


def test_shapely_round_trip_and_as_region():
    poly = shapely.Polygon(OUTER, [square(4, 4, 2)])
    region = Region.from_shapely(poly, points=[(1, 1)])
    assert region.n_vertices == 8 and len(region.points) == 1
    assert region.to_shapely().equals(poly)
    assert as_region(region) is region
    more = as_region(region, points=[(9, 9)])
    assert len(more.points) == 2 and len(region.points) == 1
    assert as_region(poly).n_vertices == 8
    assert as_region(OUTER, points=[(5, 5)]).points.tolist() == [[5, 5]]
    with pytest.raises(InvalidRegionError, match="regions_from_shapely"):
        as_region(shapely.MultiPolygon([poly]))
    with pytest.raises(InvalidRegionError, match="regions_from_shapely"):
        Region.from_shapely(shapely.MultiPolygon([poly]))
    with pytest.raises(InvalidRegionError, match="LineString"):
        Region.from_shapely(shapely.LineString([(0, 0), (1, 1)]))
    with pytest.raises(InvalidRegionError, match="Point"):
        as_region(shapely.Point(0, 0))
    with pytest.raises(InvalidRegionError, match="empty"):
        Region.from_shapely(shapely.Polygon())
    # z coordinates are dropped
    assert Region.from_shapely(shapely.Polygon([(0, 0, 1), (1, 0, 1), (0, 1, 1)])).n_vertices == 3


def test_regions_from_shapely_multipolygon():
    a = shapely.Polygon(square(0, 0, 4), [square(1, 1, 1)])
    b = shapely.Polygon(square(10, 0, 4))
    c = shapely.Polygon(square(1.2, 1.2, 0.5))  # an island inside a's hole
    parts = regions_from_shapely(
        shapely.MultiPolygon([a, b, c]), points=[(11, 1), (3, 3), (1.4, 1.4), (12, 2)]
    )
    assert [len(r.holes) for r in parts] == [1, 0, 0]
    assert parts[0].points.tolist() == [[3, 3]]
    assert parts[1].points.tolist() == [[11, 1], [12, 2]]
    assert parts[2].points.tolist() == [[1.4, 1.4]]
    assert len(regions_from_shapely(a)) == 1
    with pytest.raises(InvalidRegionError, match="point hole 0 .* outside the region"):
        regions_from_shapely(shapely.MultiPolygon([a, b]), points=[(1.5, 1.5)])
    with pytest.raises(InvalidRegionError, match="point hole 1 .* on the boundary"):
        regions_from_shapely(shapely.MultiPolygon([a, b]), points=[(3, 3), (14, 2)])
    with pytest.raises(InvalidRegionError, match="component 1 lies inside component 0"):
        regions_from_shapely(shapely.MultiPolygon([a, shapely.Polygon(square(2.5, 2.5, 1))]))
    with pytest.raises(InvalidRegionError, match="component 1 .*(crosses|touches) component 0"):
        regions_from_shapely(shapely.MultiPolygon([a, shapely.Polygon(square(3, 3, 2))]))
    with pytest.raises(InvalidRegionError, match="GeometryCollection"):
        regions_from_shapely(shapely.GeometryCollection([a]))


def test_large_ring_validates():
    n = 100_000
    rng = np.random.default_rng(0)
    theta = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = 1.0 + 0.3 * np.sin(7 * theta) + rng.uniform(0.0, 1e-3, n)
    ring = np.c_[r * np.cos(theta), r * np.sin(theta)]
    t = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    holes = [
        np.c_[x + 0.01 * np.cos(t), y + 0.01 * np.sin(t)]
        for x in np.linspace(-0.5, 0.5, 32)
        for y in np.linspace(-0.5, 0.5, 32)
    ][:1000]
    region = Region(ring, holes)
    assert region.n_vertices == n + 6000
    # one bad hole among them is still found
    holes[-1] = holes[-1] + np.array([2.0, 0.0])
    with pytest.raises(InvalidRegionError, match="hole 999 .*outside the outer ring"):
        Region(ring, holes)


# --------------------------------------------------------------------------
# Invalid inputs
# --------------------------------------------------------------------------

BAD = {
    # conversion
    "nan": (
        dict(outer=[(0, 0), (math.nan, 1), (2, 2)]),
        ["ring 0 (outer) vertex 1: non-finite coordinate"],
    ),
    "inf in hole": (
        dict(outer=OUTER, holes=[[(1, 1), (2, 1), (math.inf, 2)]]),
        ["hole 0 (ring 1) vertex 2: non-finite coordinate"],
    ),
    "three columns": (
        dict(outer=[(0, 0, 0), (1, 0, 0), (0, 1, 0)]),
        ["ring 0 (outer)", "expected an (n, 2) array", "(3, 3)"],
    ),
    "flat": (dict(outer=[0, 0, 1, 0, 0, 1]), ["ring 0 (outer)", "expected an (n, 2)"]),
    "ragged": (dict(outer=[(0, 0), (1,), (0, 1)]), ["ring 0 (outer)", "cannot read"]),
    "not numbers": (dict(outer=[("a", 0), (1, 0), (0, 1)]), ["ring 0 (outer)", "cannot read"]),
    "one hole as array": (
        dict(outer=OUTER, holes=np.array(square(2, 2, 1))),
        ["holes", "sequence of rings"],
    ),
    "two vertices": (
        dict(outer=[(0, 0), (1, 1), (0, 0)]),
        ["ring 0 (outer) has fewer than 3 distinct vertices"],
    ),
    "back and forth": (
        dict(outer=[(0, 0), (1, 1), (0, 0), (1, 1)]),
        ["ring 0 (outer) has fewer than 3 distinct vertices"],
    ),
    "empty": (dict(outer=[]), ["ring 0 (outer) has fewer than 3 distinct vertices"]),
    "hole of two": (
        dict(outer=OUTER, holes=[square(1, 1, 1), [(5, 5), (6, 6)]]),
        ["hole 1 (ring 2) has fewer than 3 distinct vertices"],
    ),
    "zero area": (dict(outer=[(0, 0), (1, 1), (2, 2)]), ["ring 0 (outer) has zero area"]),
    "zero-area hole": (
        dict(outer=OUTER, holes=[[(1, 1), (2, 2), (3, 3), (2, 2)]]),
        ["hole 0 (ring 1) has zero area"],
    ),
    # rings that are not simple
    "bow tie": (
        dict(outer=[(0, 0), (3, 0), (0, 1), (1, 1)]),
        ["ring 0 (outer) edges 1 and 3 intersect at (0.75, 0.75)", "not simple", "cross"],
    ),
    "vertex on edge": (
        dict(outer=[(0, 0), (4, 0), (4, 4), (2, 0), (0, 4)]),
        [
            "ring 0 (outer) edges 0 and 2 intersect at (2.0, 0.0)",
            "vertex touches a non-adjacent edge",
        ],
    ),
    "vertex on vertex": (
        dict(outer=[(0, 0), (2, 0), (1, 1), (2, 2), (0, 2), (1, 1)]),
        ["ring 0 (outer) edges", "intersect at (1.0, 1.0)", "not simple"],
    ),
    "collinear overlap": (
        dict(outer=[(0, 0), (4, 0), (4, -1), (6, -1), (6, 0), (2, 0), (2, 1), (0, 1)]),
        ["ring 0 (outer) edges 0 and 4 intersect", "collinear edges overlap"],
    ),
    "spike": (
        dict(outer=[(0, 0), (4, 0), (4, 4), (2, 4), (2, 6), (2, 4), (0, 4)]),
        ["ring 0 (outer) vertex 4: edges 3 and 4 fold back", "360-degree spike"],
    ),
    "short spike": (
        dict(outer=[(0, 0), (4, 0), (4, 4), (2, 4), (2, 6), (2, 5), (0, 4)]),
        ["vertex 4: edges 3 and 4 fold back", "spike"],
    ),
    "spike in hole": (
        dict(outer=OUTER, holes=[[(2, 2), (4, 2), (5, 2), (4, 2), (3, 3)]]),
        ["hole 0 (ring 1) vertex 2", "spike"],
    ),
    "hole crossing itself": (
        dict(outer=OUTER, holes=[square(7, 7, 1), [(1, 1), (4, 1), (1, 2), (2, 2)]]),
        ["hole 1 (ring 2) edges 1 and 3 intersect", "not simple"],
    ),
    # holes against the outer ring and each other
    "hole crosses outer": (
        dict(outer=OUTER, holes=[[(8, 8), (12, 8), (9, 9)]]),
        ["hole 0 (ring 1) crosses the outer ring at (10.0, 8.0"],
    ),
    "hole touches outer vertex": (
        dict(outer=OUTER, holes=[[(10, 10), (8, 9), (9, 8)]]),
        ["hole 0 (ring 1) touches the outer ring at (10.0, 10.0)"],
    ),
    "hole touches outer edge": (
        dict(outer=OUTER, holes=[[(5, 0), (6, 1), (4, 1)]]),
        ["hole 0 (ring 1) touches the outer ring at (5.0, 0.0)"],
    ),
    "hole on outer edge": (
        dict(outer=OUTER, holes=[[(2, 0), (3, 0), (3, 1), (2, 1)]]),
        ["hole 0 (ring 1) touches the outer ring"],
    ),
    "hole equals outer": (
        dict(outer=OUTER, holes=[OUTER]),
        ["hole 0 (ring 1) touches the outer ring"],
    ),
    "hole outside": (
        dict(outer=OUTER, holes=[square(1, 1, 1), square(20, 20, 1)]),
        ["hole 1 (ring 2) lies outside the outer ring"],
    ),
    "hole around outer": (
        dict(outer=OUTER, holes=[square(-1, -1, 12)]),
        ["hole 0 (ring 1) lies outside the outer ring"],
    ),
    "hole in hole": (
        dict(outer=OUTER, holes=[square(1, 1, 5), square(2, 2, 1)]),
        ["hole 1 (ring 2) lies inside hole 0 (ring 1)"],
    ),
    "hole around hole": (
        dict(outer=OUTER, holes=[square(2, 2, 1), square(1, 1, 5)]),
        ["hole 0 (ring 1) lies inside hole 1 (ring 2)"],
    ),
    "holes cross": (
        dict(outer=OUTER, holes=[square(1, 1, 2), square(2, 2, 2)]),
        ["hole 1 (ring 2) crosses hole 0 (ring 1) at"],
    ),
    "holes touch": (
        dict(outer=OUTER, holes=[square(1, 1, 2), square(3, 3, 2)]),
        ["hole 1 (ring 2) touches hole 0 (ring 1) at (3.0, 3.0)"],
    ),
    "holes share an edge": (
        dict(outer=OUTER, holes=[square(1, 1, 2), square(3, 1, 2)]),
        ["hole 1 (ring 2) touches hole 0 (ring 1)"],
    ),
    # point holes
    "point nan": (
        dict(outer=OUTER, points=[(1, 1), (math.nan, 2)]),
        ["point hole 1: non-finite coordinate"],
    ),
    "point shape": (dict(outer=OUTER, points=[(1, 1, 1)]), ["point holes", "(k, 2)"]),
    "single point not wrapped": (dict(outer=OUTER, points=(1, 1)), ["point holes", "(k, 2)"]),
    "point outside": (
        dict(outer=OUTER, points=[(1, 1), (11, 5)]),
        ["point hole 1 at (11.0, 5.0) lies outside the region"],
    ),
    "point far left": (dict(outer=OUTER, points=[(-5, 5)]), ["point hole 0", "outside the region"]),
    "point on edge": (
        dict(outer=OUTER, points=[(1, 1), (10, 5)]),
        ["point hole 1 at (10.0, 5.0) lies on the boundary", "on ring 0 (outer) edge 1"],
    ),
    "point on vertex": (
        dict(outer=OUTER, points=[(10, 10)]),
        ["point hole 0", "on the boundary", "ring 0 (outer) vertex 2"],
    ),
    "point on hole edge": (
        dict(outer=OUTER, holes=[square(4, 4, 2)], points=[(5, 4)]),
        ["point hole 0", "on the boundary", "hole 0 (ring 1) edge"],
    ),
    "point on hole vertex": (
        dict(outer=OUTER, holes=[square(4, 4, 2)], points=[(6, 6)]),
        ["point hole 0", "on the boundary", "hole 0 (ring 1) vertex"],
    ),
    "point in hole": (
        dict(outer=OUTER, holes=[square(1, 1, 1), square(4, 4, 2)], points=[(8, 8), (5, 5)]),
        ["point hole 1 at (5.0, 5.0) lies inside hole 1 (ring 2)"],
    ),
    "points coincide": (
        dict(outer=OUTER, points=[(1, 1), (2, 2), (1, 1)]),
        ["point hole 2 coincides with point hole 0"],
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_invalid_input_is_reported(case):
    kwargs, substrings = BAD[case]
    with pytest.raises(InvalidRegionError) as info:
        Region(**kwargs)
    message = str(info.value)
    for s in substrings:
        assert s in message, f"{s!r} not in {message!r}"
    assert isinstance(info.value, ValueError)


def test_vertex_indices_refer_to_the_input():
    # duplicates do not shift the indices and a clockwise ring is not renumbered:
    # edge k runs from input vertex k to the next distinct vertex
    ring = [(0, 0), (0, 0), (0, 4), (0, 4), (2, 0), (4, 4), (4, 0)]  # vertex 4 on edge 6
    with pytest.raises(InvalidRegionError) as info:
        Region(ring)
    assert "ring 0 (outer) edges 2 and 6 intersect at (2.0, 0.0)" in str(info.value)
    with pytest.raises(InvalidRegionError, match="vertex 5: non-finite"):
        Region([(0, 0), (0, 0), (0, 4), (0, 4), (2, 0), (math.inf, 4), (4, 0)])


# --------------------------------------------------------------------------
# Exactness: decisions are made on the exact doubles, without tolerance
# --------------------------------------------------------------------------


def test_one_ulp_from_an_edge():
    outer = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]  # interior: y < x
    below = math.nextafter(5.0, 0.0)
    Region(outer, [[(5.0, below), (6.0, 3.0), (7.0, 3.0)]])  # one ulp inside: valid
    with pytest.raises(InvalidRegionError, match="touches the outer ring"):
        Region(outer, [[(5.0, 5.0), (6.0, 3.0), (7.0, 3.0)]])
    Region(outer, points=[(5.0, below)])
    with pytest.raises(InvalidRegionError, match="on the boundary"):
        Region(outer, points=[(5.0, 5.0)])
    with pytest.raises(InvalidRegionError, match="outside the region"):
        Region(outer, points=[(5.0, math.nextafter(5.0, 10.0))])


def test_inexact_diagonal():
    # 0.1 * 3 is not 0.3 in binary: (0.3, 0.1) is off the line y = x / 3 by an ulp-sized amount
    outer = [(0.0, 0.0), (3.0, 1.0), (0.0, 1.0)]  # interior above y = x / 3
    p = (0.3, 0.1)
    sign = _orient(*(np.array([v]) for v in (0.0, 0.0, 3.0, 1.0, *p)))[0]
    from fractions import Fraction

    exact = Fraction(p[1]) * 3 - Fraction(p[0])
    assert sign == (exact > 0) - (exact < 0) != 0
    if sign > 0:
        Region(outer, points=[p])
    else:
        with pytest.raises(InvalidRegionError, match="outside the region"):
            Region(outer, points=[p])


def test_huge_and_tiny_coordinates():
    big = 2.0**60
    outer = [(0.0, 0.0), (big, 0.0), (big, big)]
    # (2**59, 2**59 - 128) is one ulp below the hypotenuse (ulp(2**59) = 128)
    Region(outer, points=[(2.0**59, 2.0**59 - 128)])
    with pytest.raises(InvalidRegionError, match="on the boundary"):
        Region(outer, points=[(2.0**59, 2.0**59)])
    tiny = 2.0**-1000
    outer = [(0.0, 0.0), (tiny, 0.0), (tiny, tiny)]
    Region(outer, points=[(tiny / 2, math.nextafter(tiny / 2, 0.0))])
    with pytest.raises(InvalidRegionError, match="on the boundary"):
        Region(outer, points=[(tiny / 2, tiny / 2)])
    with pytest.raises(InvalidRegionError, match="zero area"):
        Region([(0.0, 0.0), (tiny, tiny), (2 * tiny, 2 * tiny)])
    # offset far from the origin: collinear vertices stay legal, a spike is caught
    off = 1e15
    Region([(off, off), (off + 1, off), (off + 2, off), (off + 2, off + 1)])
    with pytest.raises(InvalidRegionError, match="spike"):
        Region([(off, off), (off + 2, off), (off + 1, off), (off + 1, off + 1)])


def test_orient_matches_fractions_on_random_degenerate_triples():
    from fractions import Fraction

    rng = np.random.default_rng(3)
    a = rng.uniform(-1, 1, (2000, 2)) * 10.0 ** rng.integers(-8, 9, (2000, 1))
    b = rng.uniform(-1, 1, (2000, 2)) * 10.0 ** rng.integers(-8, 9, (2000, 1))
    t = rng.uniform(-2, 2, 2000)
    c = a + t[:, None] * (b - a)  # nearly collinear after rounding
    c[::3] = a[::3] + (b[::3] - a[::3]) * 0.5
    c[1::7] = np.round(c[1::7])
    got = _orient(a[:, 0], a[:, 1], b[:, 0], b[:, 1], c[:, 0], c[:, 1])
    for k in range(len(a)):
        ax, ay, bx, by, cx, cy = map(Fraction, (*a[k], *b[k], *c[k]))
        det = (ax - cx) * (by - cy) - (ay - cy) * (bx - cx)
        assert got[k] == (det > 0) - (det < 0)


def test_orient_certifies_integer_collinear_triples():
    rng = np.random.default_rng(4)
    a = rng.integers(-(10**6), 10**6, (1000, 2)).astype(float)
    step = np.array([3.0, 7.0])
    b = a + rng.integers(-5, 6, (1000, 1)) * step
    c = a + rng.integers(-5, 6, (1000, 1)) * step
    c[::2, 0] += 1.0
    got = _orient(a[:, 0], a[:, 1], b[:, 0], b[:, 1], c[:, 0], c[:, 1])
    d1, d2 = b - a, c - a
    want = np.sign(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])  # exact: small integers
    np.testing.assert_array_equal(got, want)
