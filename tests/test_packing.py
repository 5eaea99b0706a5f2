"""Stage 1 (paper Section 3): the disk packing's invariants on every named shape."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from shapes import SHAPES, regions

import nonobtuse
from nonobtuse.packing.arcpolygon import SideArrays

REL = 1e-12


def _scale(region):
    xmin, ymin, xmax, ymax = region.bounds
    return max(xmax - xmin, ymax - ymin)


def _boundary_distance(points, region):
    """Distance from each point to the boundary of P (exact enough: shapely in float)."""
    import shapely

    poly = region.to_shapely()
    return shapely.distance(poly.boundary, shapely.points(points))


def check_packing(region):
    p = nonobtuse.pack(region)
    scale = _scale(region)
    tol = REL * scale + 64 * 2.2e-16 * np.abs(region.outer).max()
    touch_tol = 8 * 2.2e-16 * (np.abs(region.outer).max() + scale)
    disks = p.disks
    assert disks.shape[1] == 3 and np.all(disks[:, 2] > 0)
    # every disk lies inside P
    d = _boundary_distance(disks[:, :2], region)
    assert np.all(d >= disks[:, 2] - tol), "a disk crosses the boundary of P"
    assert np.all(region.to_shapely().covers(__import__("shapely").points(disks[:, :2])))
    # no two disks overlap (the hole connection here records no overlaps)
    assert p.overlaps.shape == (0, 2)
    from scipy.spatial import cKDTree

    tree = cKDTree(disks[:, :2])
    pairs = tree.query_pairs(2 * disks[:, 2].max())
    for i, j in pairs:
        gap = math.dist(disks[i, :2], disks[j, :2]) - disks[i, 2] - disks[j, 2]
        assert gap >= -tol, f"disks {i} and {j} overlap by {-gap}"
    area_regions = 0.0
    for k, reg in enumerate(p.regions):
        sides = reg.sides
        assert 3 <= len(sides) <= 4, "every remainder region has three or four sides"
        for s, t in zip(sides, sides[1:] + sides[:1], strict=True):
            assert s.end == t.start, "consecutive sides share their end points"
        arr = SideArrays(list(sides), disks, p.edge_normal)
        # every tangency the sides claim holds: the end points lie on each side's circle or line
        for j, s in enumerate(sides):
            for q in (s.start, s.end):
                if s.disk is None:
                    a = p.edge_start[s.edge]
                    off = abs((q[0] - a[0]) * arr.normal[j][0] + (q[1] - a[1]) * arr.normal[j][1])
                else:
                    off = abs(math.dist(q, disks[s.disk, :2]) - disks[s.disk, 2])
                assert off <= tol, f"region {k} side {j}: end point off its side by {off}"
        # disks meeting at a tangency point touch to rounding (a gap of 1e-12 of
        # their radii already bends the right angles there beyond stage 2's slack)
        for s, t in zip(sides, sides[1:] + sides[:1], strict=True):
            if s.disk is not None and t.disk is not None and s.disk != t.disk:
                gap = math.dist(disks[s.disk, :2], disks[t.disk, :2])
                gap -= disks[s.disk, 2] + disks[t.disk, 2]
                assert abs(gap) <= touch_tol, f"region {k}: disks {s.disk}, {t.disk} miss by {gap}"
        area_regions += p.region_area(k)
    total = area_regions + float(np.sum(np.pi * disks[:, 2] ** 2))
    assert total == pytest.approx(region.area, rel=1e-9), "disk and region areas add up to P"
    return p


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_named_shapes_pack(name):
    region = SHAPES[name]()
    p = check_packing(region)
    counts = p.counts()
    n = region.n_vertices
    reflex_disks = counts.get("disks_reflex", 0)
    # one disk per convex or straight corner, two per reflex corner, one per point
    # hole, and one for both convex corners of an edge whose corners share a disk
    assert counts.get("disks_corner", 0) + reflex_disks // 2 + p.shared_edges == n
    assert reflex_disks % 2 == 0
    assert counts.get("disks_point", 0) == len(region.points)
    # one bridge per hole and per point hole whose disk does not touch the polygon
    bridges = len(region.holes) + len(region.points) - p.touching_points
    assert counts.get("disks_bridge", 0) == bridges
    # Lemma 1: the m-sided arc polygon A needs at most m - 4 split disks, plus one
    # for each awkward four-sided region split again for stage 2
    assert counts.get("disks_split", 0) <= max(p.big_sides - 4, 0) + p.extra_splits
    # A has 2n + r sides (one arc per corner, two per reflex corner, one straight
    # side per edge), and four more per bridge (its two arcs, the side it touches
    # cut in two, and the hole side at its foot cut in two or the point hole's circle)
    r = reflex_disks // 2
    # (an edge whose two corner disks touch has no straight side in A)
    # (a point hole joined by touching adds its circle and cuts one side: two)
    # (a disk shared by the two corners of an edge takes that edge's straight
    # side and one arc out of A: two)
    sides = 2 * n + r + 4 * bridges + 2 * p.touching_points - p.touching_edges
    sides -= 2 * p.shared_edges
    assert p.big_sides == sides
    assert p.extra_splits <= 0.1 * len(p.regions)


def test_packing_is_deterministic():
    region = SHAPES["five_holes"]()
    a, b = nonobtuse.pack(region), nonobtuse.pack(region)
    assert np.array_equal(a.disks, b.disks)
    assert [r.sides for r in a.regions] == [r.sides for r in b.regions]


def test_pack_does_not_mutate_input():
    outer = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 2.0], [0.0, 2.0]])
    before = outer.copy()
    nonobtuse.pack(outer)
    assert np.array_equal(outer, before)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(regions())
def test_random_regions_pack(region):
    check_packing(region)


def test_split_falls_back_to_consecutive_sides():
    """A five-sided polygon from a 10^5-vertex run, two of whose arcs sweep more
    than pi: the sampled search finds only disks on three consecutive sides there,
    and the packing then uses one of those (see pack._subdivide)."""
    from nonobtuse.packing.subdivide import find_split_disk, validate_disk

    arr = object.__new__(SideArrays)
    arr.is_arc = np.array([False, True, True, False, True])
    arr.start = np.array(
        [
            [67.36425036343155, 33.61435347942507],
            [66.50392321915423, 33.04023479017285],
            [66.58173106425359, 32.90642309650944],
            [66.65401642970524, 32.75775510834437],
            [67.59722968953294, 33.20204919090784],
        ]
    )
    arr.end = np.roll(arr.start, -1, axis=0)
    arr.centre = np.array(
        [
            [0.0, 0.0],
            [66.54696544006246, 32.97573525080832],
            [66.61879168092351, 32.83253542036952],
            [0.0, 0.0],
            [67.4960484853399, 33.41685163187119],
        ]
    )
    arr.radius = np.array([0.0, 0.07754239717051646, 0.08266122424276925, 0.0, 0.2374399391967681])
    arr.normal = np.array(
        [
            [0.5550798334694993, -0.8317970777031336],
            [0, 0],
            [0, 0],
            [-0.4261338868908041, 0.9046601076887029],
            [0, 0],
        ]
    )
    arr.angle0 = np.array([0.0, 2.1592552669560625, 2.035707526843136, 0.0, -1.1305814262098557])
    arr.sweep = np.array([0.0, 3.265140393702856, 3.166288953052968, 0.0, 2.993348614013641])
    arr.obj = np.array([-19549, 167986, 29577, -19543, 186159])
    disk, touch = find_split_disk(arr, allow_consecutive=True)
    assert disk[2] > 0
    assert list(validate_disk(arr, tuple(touch[:3]), np.array(disk))) == list(touch)


def _shared_disks(p):
    """(disk, the three edges it is tangent to) for every disk shared by two corners."""
    out = []
    for k in np.nonzero(p.disk_kinds == "corner")[0]:
        x, y, r = p.disks[k]
        on = []
        for e in range(len(p.edge_start)):
            a = p.edge_start[e]
            gap = (x - a[0]) * p.edge_normal[e][0] + (y - a[1]) * p.edge_normal[e][1] - r
            if abs(gap) <= 1e-12 * r:
                on.append(e)
        if len(on) == 3:
            out.append((k, on))
    return out


def test_short_edges_share_one_corner_disk():
    """A 4 x 1 rectangle: each short edge's two corners share the disk tangent to
    it and to both long edges, so A keeps only two arcs and two straight sides."""
    region = nonobtuse.Region([(0, 0), (4, 0), (4, 1), (0, 1)])
    p = check_packing(region)
    assert p.shared_edges == 2
    shared = _shared_disks(p)
    assert len(shared) == 2
    assert all(p.disks[k, 2] == pytest.approx(0.5, rel=1e-15) for k, _ in shared)
    assert p.big_sides == 2 * 4 - 2 * 2
    # each corner keeps a corner region of its own, cut into two right triangles
    corners = [g for g in p.regions if g.holds_vertex]
    assert len(corners) == 4 and all(len(g.sides) == 3 for g in corners)
    tri = nonobtuse.triangulate(region, simplify=False)
    assert tri.verify().ok(1e-12)
    assert np.count_nonzero(tri.kinds == "corner") == 8


def test_triangle_shares_its_incircle():
    """In a triangle the disk tangent to three edges is the incircle; the third
    corner's disk shrinks towards its vertex to make room."""
    region = nonobtuse.Region([(0, 0), (5, 0), (1, 3)])
    p = check_packing(region)
    assert p.shared_edges == 1
    ((k, edges),) = _shared_disks(p)
    assert sorted(edges) == [0, 1, 2]
    assert nonobtuse.triangulate(region).verify().ok(1e-10)


def test_point_hole_keeps_an_edge_from_sharing():
    """A point hole inside the would-be shared disk of the right-hand edge."""
    region = nonobtuse.Region([(0, 0), (4, 0), (4, 1), (0, 1)], points=[(3.5, 0.5)])
    p = check_packing(region)
    assert p.shared_edges == 1
    # only the left-hand edge (3) shares, its disk tangent to edges 2, 3 and 0
    assert [sorted(e) for _, e in _shared_disks(p)] == [[0, 2, 3]]
    assert nonobtuse.triangulate(region).verify().ok(1e-10)


@pytest.mark.parametrize("grid", [False, True])
def test_point_holes_join_each_other_by_tangency(grid):
    """Point holes hang off the boundary and off each other by tangencies: a bridge
    only where none can join (a cluster whose every point has a neighbour nearer
    than the joined polygon).  Random points and a grid (equal distances: ties)."""
    rng = np.random.default_rng(3)
    if grid:
        g = np.linspace(0.1, 0.9, 12)
        pts = np.array([(x, y) for x in g for y in g])
    else:
        pts = rng.uniform(0.02, 0.98, (150, 2))
    region = nonobtuse.Region([(0, 0), (1, 0), (1, 1), (0, 1)], points=pts)
    p = check_packing(region)
    counts = p.counts()
    assert counts.get("disks_bridge", 0) == len(pts) - p.touching_points
    assert p.touching_points >= 0.6 * len(pts)
    assert nonobtuse.triangulate(region).verify().ok(1e-10)


def test_tightened_corner_disks_touch_to_rounding():
    # corner disks grown to touch come from a quadratic whose coefficients
    # cancel: unpolished, disks here missed each other by 1e-12 of their radii
    # and a three-arc region failed its nonobtuse check
    a = np.linspace(0, 2 * np.pi, 700, endpoint=False)
    r = 10 + 1.5 * np.sin(7 * a) + 0.8 * np.cos(13 * a + 0.3)
    ring = np.round(np.column_stack([r * np.cos(a), r * np.sin(a)]), 3)
    p = check_packing(nonobtuse.Region(ring))
    assert p.touching_edges > 50


def _big_polygon(name):
    """The joined arc polygon A of a named shape (before any split disk) and its arrays."""
    from nonobtuse.frames.events import ListRecorder, RegionCreated, StageStarted

    rec = ListRecorder()
    p = nonobtuse.pack(SHAPES[name](), recorder=rec)
    start = rec.events.index(StageStarted("subdivision"))
    sides = [e for e in rec.events[:start] if isinstance(e, RegionCreated)][-1].sides
    return p, list(sides), SideArrays(list(sides), p.disks, p.edge_normal)


def test_split_polygon_many_with_one_disk_is_split_polygon():
    from nonobtuse.packing.subdivide import find_split_disk, split_polygon, split_polygon_many

    p, sides, arr = _big_polygon("spiral")
    disk, touch = find_split_disk(arr)
    k = len(p.disks)
    one, _ = split_polygon(sides, arr, k, disk, touch)
    many, kept = split_polygon_many(sides, arr, [(k, disk, touch)])
    assert many == one
    for piece, rows in zip(many, kept, strict=True):
        assert [s for s, j in zip(piece, rows, strict=True) if j >= 0] == [
            sides[j] for j in rows if j >= 0
        ]


@pytest.mark.parametrize("name", ["spiral", "comb", "grid_holes"])
def test_many_disks_in_one_round(name):
    """A big polygon gets several disjoint disks at once (subdivide._many_disks); the
    pieces are the faces of its boundary and the disks, and each disk is a Lemma 1
    split: tangent to three sides, not all consecutive, of the piece it lies in."""
    from nonobtuse.packing.arcpolygon import arc_polygon_area
    from nonobtuse.packing.subdivide import find_split_disks, piece_sizes, split_polygon_many

    p, sides, arr = _big_polygon(name)
    m = len(sides)
    (found,) = find_split_disks(arr, [0, m], [False], [None], many=True)
    assert len(found) > 1
    k = len(p.disks)
    placed = [(k + q, disk, touch) for q, (disk, touch) in enumerate(found)]
    disks = np.vstack([p.disks, [d for _, d, _ in placed]])
    for _, _, touch in placed:
        assert len(touch) >= 3 and max(piece_sizes(touch.tolist(), m)) < m
    # pairwise disjoint (every pair, not only neighbours in the list)
    for q, (_, a, _) in enumerate(placed):
        for _, b, _ in placed[q + 1 :]:
            assert math.dist(a[:2], b[:2]) > a[2] + b[2]
    pieces, _ = split_polygon_many(sides, arr, placed)
    assert len(pieces) == 1 + sum(len(t) - 1 for _, _, t in placed)
    assert sum(len(q) for q in pieces) == m + sum(2 * len(t) for _, _, t in placed)
    for piece in pieces:
        for s, t in zip(piece, piece[1:] + piece[:1], strict=True):
            assert s.end == t.start
        # no piece has two arcs of one disk: each disk lies in one piece of the others
        own = [s.disk for s in piece if s.disk is not None and s.disk >= k]
        assert len(own) == len(set(own))
    area = sum(arc_polygon_area(q, disks) for q in pieces)
    area += sum(math.pi * d[2] ** 2 for _, d, _ in placed)
    assert area == pytest.approx(arc_polygon_area(sides, disks), rel=1e-9)


@pytest.mark.parametrize("name", ["spiral", "comb", "grid_holes"])
def test_many_disks_chunks_do_not_change_the_greedy(name, monkeypatch):
    """_many_disks validates its candidates a chunk at a time and skips those already
    blocked: the disks taken are those of validating all of them first."""
    from nonobtuse.packing import subdivide

    _, sides, arr = _big_polygon(name)
    m = len(sides)
    (whole,) = subdivide.find_split_disks(arr, [0, m], [False], [None], many=True)
    monkeypatch.setattr(subdivide, "MANY_CHUNK", 7)
    (chunked,) = subdivide.find_split_disks(arr, [0, m], [False], [None], many=True)
    assert len(chunked) == len(whole) > 1
    for (a, s), (b, t) in zip(chunked, whole, strict=True):
        assert a == b and s.tolist() == t.tolist()
