"""The corner stage computed as arrays is bit-identical to the scalar constructions.

Stage 1 compares coordinates exactly (a tangency point is shared by the regions
on its two sides), so the vectorised helpers of :mod:`nonobtuse.packing.corners`
must round exactly as the scalar code they replaced: each is checked here
against that scalar code, bit for bit, and the two greedy passes
(:func:`~nonobtuse.packing.corners.tighten_edges`,
:func:`~nonobtuse.packing.corners.shared_corner_disks`) against their
one-edge-at-a-time references.  Every mesh made here goes through the exact
verifier.
"""

from __future__ import annotations

import concurrent.futures as cf
import importlib
import math

import numpy as np
import pytest
import shapely
from shapes import SHAPES

import nonobtuse
from nonobtuse.geometry.constructions import point_on_segment
from nonobtuse.packing import corners as cn
from nonobtuse.packing import subdivide as sd
from nonobtuse.packing.arcpolygon import cw_angle

common = importlib.import_module("common")  # benchmarks/common.py, on the path through shapes

TWO_PI = 2.0 * math.pi


def bits(a):
    return np.asarray(a, float).view(np.uint64)


# -- the helpers, against the scalar code ------------------------------------


def test_points_on_edges_is_point_on_segment_bit_for_bit():
    rng = np.random.default_rng(0)
    m = 4000
    a = rng.uniform(-50, 50, (m, 2))
    b = a + rng.normal(0, 3, (m, 2))
    b[: m // 4, 0] = a[: m // 4, 0]  # vertical edges
    b[m // 4 : m // 2, 1] = a[m // 4 : m // 2, 1]  # horizontal edges
    # points near either end: the projection starts from the nearer one
    p = a + rng.uniform(-0.2, 1.2, m)[:, None] * (b - a) + rng.normal(0, 0.1, (m, 2))
    got = cn.points_on_edges(a, b, p)
    want = np.array([point_on_segment(a[k], b[k], p[k]) for k in range(m)])
    assert np.array_equal(bits(got), bits(want))


def scalar_sweep(o, s, e, expected):
    """The disambiguated clockwise sweep of the scalar corner construction."""
    x = cw_angle(o, s, e)
    if x - expected > math.pi:
        x -= TWO_PI
    elif expected - x > math.pi:
        x += TWO_PI
    return min(max(x, 0.0), TWO_PI)


def test_sweeps_are_the_scalar_sweeps_bit_for_bit():
    rng = np.random.default_rng(1)
    m = 4000
    o = rng.uniform(-10, 10, (m, 2))
    s = o + rng.normal(0, 1, (m, 2))
    e = o + rng.normal(0, 1, (m, 2))
    e[:50] = s[:50]  # a zero sweep, taken as 0 or 2 pi as expected says
    expected = rng.uniform(0, TWO_PI, m)
    got = cn.clockwise_sweeps(cn.directions(o, s), cn.directions(o, e), expected)
    want = [scalar_sweep(o[k], s[k], e[k], expected[k]) for k in range(m)]
    assert np.array_equal(bits(got), bits(want))


def test_roots_are_the_scalar_roots_bit_for_bit():
    rng = np.random.default_rng(2)
    m = 6000
    a, b, c = rng.normal(0, 1, (3, m))
    a[:500] *= 1e-16  # the linear case
    b[500:700] = 0.0
    c[700:900] = -np.abs(c[700:900])  # one root of each sign
    got = cn.smallest_positive_roots(a, b, c)
    for k in range(m):
        want = cn._smallest_positive_root(a[k], b[k], c[k])
        if want is None:
            assert np.isnan(got[k]), k
        else:
            assert bits(got[k]) == bits(want), k
    assert np.isfinite(got).sum() > m // 4 and np.isnan(got).sum() > m // 10


def test_polish_is_the_scalar_polish_bit_for_bit():
    rng = np.random.default_rng(3)
    m = 3000
    v = rng.uniform(-5, 5, (m, 2))
    a = rng.normal(0, 1, (m, 2))
    a /= np.hypot(*a.T)[:, None] / rng.uniform(1.0, 4.0, m)[:, None]  # |a| > 1, as centre offsets
    c = rng.uniform(-5, 5, (m, 2))
    rho = rng.uniform(0.01, 1.0, m)
    # start near the touching radius, off by far more than rounding
    w = v - c
    r = cn.smallest_positive_roots(
        np.einsum("ij,ij->i", a, a) - 1.0,
        np.einsum("ij,ij->i", a, w) - rho,
        np.einsum("ij,ij->i", w, w) - rho * rho,
    ) * rng.uniform(0.999, 1.001, m)
    r[:20] = np.nan
    got = cn.polish_touching_many(r, v, a, c, rho)
    for k in range(m):
        want = None if np.isnan(r[k]) else cn._polish_touching(r[k], v[k], a[k], c[k], rho[k])
        if want is None:
            assert np.isnan(got[k]), k
        else:
            assert bits(got[k]) == bits(want), k


def pair_set(pairs):
    return set(zip(pairs[0].tolist(), pairs[1].tolist(), strict=True))


@pytest.mark.parametrize(("n", "per_tile"), [(400, 16), (4000, 256)])
def test_tiled_tree_finds_the_strtree_pairs(n, per_tile):
    """On a comb (long and thin: many tiles, and its bar in the tree of long geometries)."""
    region = common.comb(n, 0)
    verts = np.asarray(region.outer, float)
    ends = np.roll(verts, -1, axis=0)
    segs = shapely.linestrings(np.stack((verts, ends), axis=1))
    pts = shapely.points(verts)
    rng = np.random.default_rng(n)
    dist = rng.uniform(0.0, 1.5, len(verts))
    boxes = shapely.box(*(verts - dist[:, None]).T, *(verts + dist[:, None]).T)
    tiled = cn.TiledTree(segs, per_tile)
    assert len(tiled.tiles) > 1 and tiled.big is not None
    for tree, geoms, queries, kw in [
        (tiled, segs, pts, {"predicate": "dwithin", "distance": dist}),
        (cn.TiledTree(pts, per_tile), pts, pts, {"predicate": "dwithin", "distance": dist}),
        (cn.TiledTree(boxes, per_tile), boxes, boxes, {}),
        (cn.TiledTree(pts, per_tile), pts, boxes, {"predicate": "intersects"}),
    ]:
        want = pair_set(shapely.STRtree(geoms).query(queries, **kw))
        got = tree.query(queries, **kw)
        assert len(got[0]) == len(want) and pair_set(got) == want
        assert len(want) > len(queries)  # the queries do find something
    one = boxes[len(boxes) // 2]
    want = shapely.STRtree(pts).query(one, predicate="intersects")
    got = cn.TiledTree(pts, per_tile).query_one(one, predicate="intersects")
    assert sorted(got.tolist()) == sorted(want.tolist()) and len(want)


def test_tiled_tree_is_one_strtree_on_a_compact_input():
    region = common.star_polygon(3000, 0)
    pts = shapely.points(np.asarray(region.outer, float))
    tree = cn.TiledTree(pts)
    assert len(tree.tiles) == 1
    got = tree.query(pts, predicate="dwithin", distance=0.01)
    want = shapely.STRtree(pts).query(pts, predicate="dwithin", distance=0.01)
    assert np.array_equal(got, want)  # same order too


@pytest.mark.parametrize("kw", [{"predicate": "dwithin", "distance": 0.01}, {}])
def test_a_big_bulk_query_in_two_threads_is_one_query(kw, monkeypatch):
    region = common.star_polygon(3000, 0)
    pts = shapely.points(np.asarray(region.outer, float))
    if "distance" in kw:
        kw = {**kw, "distance": np.linspace(0.005, 0.02, len(pts))}
    queries = pts if kw else shapely.buffer(pts, 0.01)
    tree = shapely.STRtree(pts)
    want = tree.query(queries, **kw)
    monkeypatch.setattr(cn, "THREAD_MIN_QUERIES", 100)
    monkeypatch.setattr(sd, "_cores", lambda: 2)
    threads = []

    class Counting(cf.ThreadPoolExecutor):
        def submit(self, *a, **k):
            threads.append(1)
            return super().submit(*a, **k)

    monkeypatch.setattr(cf, "ThreadPoolExecutor", Counting)
    got = cn._bulk_query(tree, queries, kw.get("predicate"), kw.get("distance"))
    assert threads == [1]
    assert np.array_equal(np.stack(got), want) and want.shape[1] > len(queries)


# -- the greedy passes, against their one-edge-at-a-time references ----------


def reference_tighten(verts, fam, radii, largest, next_v, prev_v, points=None):
    """tighten_edges as it was written edge by edge (its code before the arrays)."""
    radii = radii.copy()
    n = len(verts)
    others = verts if points is None or len(points) == 0 else np.vstack((verts, points))
    tree = shapely.STRtree(shapely.points(others))
    g_in = np.hypot(*fam.g_in.T)
    g_out = np.hypot(*fam.g_out.T)

    def direction(i, out):
        return fam.a2[i] if fam.kind[i] == cn.REFLEX and out else fam.a1[i]

    def centre(i, out, r):
        return verts[i] + r * direction(i, out)

    locked = np.zeros(n, bool)
    touching = np.zeros(n, bool)
    for a in range(n):
        b = next_v[a]
        if a == b or locked[a] and locked[b]:
            continue
        if locked[a]:
            fixed, free = a, b
        elif locked[b]:
            fixed, free = b, a
        else:
            fixed, free = (b, a) if radii[a] <= radii[b] else (a, b)
        cf = centre(fixed, fixed == a, radii[fixed])
        af = direction(free, free == a)
        w = verts[free] - cf
        r = cn._smallest_positive_root(
            af @ af - 1.0, af @ w - radii[fixed], w @ w - radii[fixed] ** 2
        )
        if r is not None:
            r = cn._polish_touching(r, verts[free], af, cf, radii[fixed])
        if r is None or r > largest[free] or r < radii[free]:
            continue
        if free == a:
            j, c_i, c_j = prev_v[a], centre(a, False, r), centre(prev_v[a], True, radii[prev_v[a]])
        else:
            j, c_i, c_j = next_v[b], centre(b, True, r), centre(next_v[b], False, radii[next_v[b]])
        if not math.dist(c_i, c_j) >= (r + radii[j]) * (1 + 1e-6):
            continue
        p, q = prev_v[free], next_v[free]
        ok_in = r * g_in[free] + radii[p] * g_out[p] < (1 - 1e-9) * fam.len_in[free]
        ok_out = r * g_out[free] + radii[q] * g_in[q] < (1 - 1e-9) * fam.len_out[free]
        if not (ok_in and ok_out):
            continue
        ra = r if free == a else radii[a]
        rb = r if free == b else radii[b]
        quad = shapely.Polygon([centre(a, True, ra), verts[a], verts[b], centre(b, False, rb)])
        if not quad.is_valid:
            continue
        if not all(h in (a, b) for h in tree.query(quad, predicate="intersects").tolist()):
            continue
        radii[free] = r
        locked[a] = locked[b] = True
        touching[a] = True
    return radii, touching


def reference_shared(verts, fam, radii, touching, next_v, prev_v, points=None):
    """shared_corner_disks' greedy as it was written candidate by candidate."""
    n = len(verts)
    radii = radii.copy()
    shared = np.zeros(n)
    j_of, p_of = np.asarray(next_v), np.asarray(prev_v)
    # the candidates are shared with the code under test; the greedy is not
    idx, big_r = cn.shared_candidates(fam, touching, j_of, p_of)
    if not len(idx):
        return radii, shared
    centres = verts[idx] + big_r[idx, None] * fam.a1[idx]
    rr = big_r[idx]
    slack = 1e-6
    segs = shapely.linestrings(np.stack((verts, verts[j_of]), axis=1))
    ci, ei = shapely.STRtree(segs).query(
        shapely.points(centres), predicate="dwithin", distance=rr * (1 + slack)
    )
    own = (ei == p_of[idx[ci]]) | (ei == idx[ci]) | (ei == j_of[idx[ci]])
    ok = np.ones(len(idx), bool)
    ok[ci[~own]] = False
    if points is not None and len(points):
        pi, _ = shapely.STRtree(shapely.points(points)).query(
            shapely.points(centres), predicate="dwithin", distance=rr * (1 + slack)
        )
        ok[pi] = False
    disk_c, disk_r, owner = cn.corner_disks_arrays(verts, fam, radii)
    dtree = shapely.STRtree(cn.disk_boxes(disk_c, disk_r))
    cboxes = cn.disk_boxes(centres, rr * (1 + slack))
    qa, qb = shapely.STRtree(cboxes).query(cboxes, predicate="intersects")
    meets: dict[int, list[int]] = {}
    for x, y in zip(qa.tolist(), qb.tolist(), strict=True):
        if x != y:
            meets.setdefault(x, []).append(y)
    taken = np.zeros(len(idx), bool)
    used = np.zeros(n, bool)
    for q in np.nonzero(ok)[0].tolist():
        i = int(idx[q])
        j = int(j_of[i])
        if used[i] or used[j]:
            continue
        c, r = centres[q], float(rr[q])
        if any(
            taken[y] and math.dist(c, centres[y]) < (r + rr[y]) * (1 + slack)
            for y in meets.get(q, ())
        ):
            continue
        reach = r * (1 + slack)
        near = dtree.query(shapely.box(c[0] - reach, c[1] - reach, c[0] + reach, c[1] + reach))
        shrink: dict[int, float] = {}
        fine = True
        for k in near.tolist():
            w = int(owner[k])
            if w in (i, j) or math.dist(c, disk_c[k]) - (r + disk_r[k]) >= slack * r:
                continue
            if w == p_of[i] and (fam.kind[w] != cn.REFLEX or k >= n):
                locked = touching[p_of[w]]
            elif w == j_of[j] and k < n:
                locked = touching[w]
            else:
                locked = True
            a = (disk_c[k] - verts[w]) / disk_r[k]
            wv = verts[w] - c
            root = cn._smallest_positive_root(a @ a - 1.0, a @ wv - r, wv @ wv - r * r)
            if locked or root is None:
                fine = False
                break
            shrink[w] = min(shrink.get(w, math.inf), 0.8 * root)
        if not fine:
            continue
        for w, rho in shrink.items():
            radii[w] = min(radii[w], rho)
        shared[i] = r
        used[i] = used[j] = True
        taken[q] = True
    return radii, shared


def _stage_inputs(region):
    """The corner families and radii that _corners hands to the greedy passes."""
    pack = importlib.import_module("nonobtuse.packing.pack")
    b = pack._Builder(nonobtuse.region.as_region(region), None, True)
    verts = b.verts
    fam = cn.CornerFamilies(verts, verts[b.prev_v], verts[b.next_v])
    points = np.asarray(b.region.points, float).reshape(-1, 2)
    vertex_edges = np.column_stack((b.prev_v, np.arange(len(verts))))
    radii, largest = cn.corner_radii(verts, fam, b.edge_start, b.edge_end, vertex_edges, points)
    radii = cn.shrink_overlaps(verts, fam, radii)
    return b, fam, points, radii, largest


CASES = [
    (fam, n, seed)
    for fam in ("simple", "star", "comb", "holes")
    for n, seed in [(600, 0), (2000, 1)]
]


@pytest.mark.parametrize(("family", "n", "seed"), CASES)
def test_greedy_passes_match_their_references(family, n, seed):
    region = common.FAMILIES[family](n, seed)
    b, fam, points, radii, largest = _stage_inputs(region)
    args = (b.verts, fam, radii, largest, b.next_v, b.prev_v, points)
    got_r, got_t = cn.tighten_edges(*args)
    want_r, want_t = reference_tighten(*args)
    assert np.array_equal(bits(got_r), bits(want_r)) and np.array_equal(got_t, want_t)
    # the greedy does lock vertices, so its one-by-one part is exercised too
    assert 0 < got_t.sum() < len(got_t)
    radii = cn.shrink_overlaps(b.verts, fam, got_r, got_t, b.next_v)
    args = (b.verts, fam, radii, got_t, b.next_v, b.prev_v, points)
    got_r, got_s = cn.shared_corner_disks(*args)
    want_r, want_s = reference_shared(*args)
    assert np.array_equal(bits(got_r), bits(want_r))
    assert np.array_equal(bits(got_s), bits(want_s))


@pytest.mark.parametrize("name", ["comb", "star_seed0", "square", "regular_200gon"])
def test_greedy_passes_match_on_named_shapes(name):
    region = SHAPES[name]()
    b, fam, points, radii, largest = _stage_inputs(region)
    args = (b.verts, fam, radii, largest, b.next_v, b.prev_v, points)
    got, want = cn.tighten_edges(*args), reference_tighten(*args)
    assert np.array_equal(bits(got[0]), bits(want[0])) and np.array_equal(got[1], want[1])


@pytest.mark.parametrize("family", ["comb", "holes"])
def test_meshes_of_tiled_corner_stages_verify(family):
    """A comb long enough for tiled trees, and holes: valid meshes, nonobtuse to rounding."""
    region = common.FAMILIES[family](1200, 0)
    if family == "comb":
        verts = np.asarray(region.outer, float)
        assert len(cn.TiledTree(shapely.points(verts)).tiles) > 1
    mesh = nonobtuse.triangulate(region)
    cert = nonobtuse.verify(region, mesh.points, mesh.triangles)
    assert cert.valid, cert.summary()
    # right angles may come out obtuse by rounding only (the bound of test_triangulate)
    p = mesh.points[mesh.triangles]
    shortest = min(np.hypot(*(p[:, i] - p[:, (i + 1) % 3]).T).min() for i in range(3))
    tol = max(1e-10, 64 * np.spacing(np.abs(mesh.points).max()) / shortest)
    assert cert.ok(angle_tol=tol), cert.summary()
