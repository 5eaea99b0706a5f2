"""Steiner-point removal (nonobtuse.triangulation.simplify): what goes, what stays.

The module's fast paths (stars solved in batches with numpy, exact shortcuts
before the angles) must decide exactly as the plain dynamic programme does;
the plain programme and sweep are written out here as the reference.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes

import nonobtuse
from nonobtuse.triangulation import simplify as simp
from nonobtuse.triangulation.common import HALF_PI, max_angle, orient, rounding_slack

# --------------------------------------------------------------------------
# The plain programme and sweep (the reference)
# --------------------------------------------------------------------------


def plain_triangulation(corners):
    """First feasible nonobtuse triangulation by diagonals, or None (the plain O(d^3) DP)."""
    d = len(corners)

    def crosses(p, q, r, s):
        return orient(p, q, r) * orient(p, q, s) < 0 and orient(r, s, p) * orient(r, s, q) < 0

    def allowed(i, k, j):
        t = (corners[i], corners[k], corners[j])
        if not orient(*t) > 0 or max_angle(t) > HALF_PI + min(rounding_slack(t), simp.SLACK_CAP):
            return False
        a, b, c = t
        for q, p in enumerate(corners):
            inside = orient(a, b, p) >= 0 and orient(b, c, p) >= 0 and orient(c, a, p) >= 0
            if q not in (i, k, j) and inside:
                return False
        edges = [(corners[e], corners[(e + 1) % d]) for e in range(d)]
        return not any(crosses(x, y, e, f) for x, y in ((a, b), (b, c), (c, a)) for e, f in edges)

    memo = {}

    def solve(i, j):
        if j == i + 1:
            return []
        if (i, j) not in memo:
            memo[i, j] = None
            for k in range(i + 1, j):
                if not allowed(i, k, j):
                    continue
                left = solve(i, k)
                right = None if left is None else solve(k, j)
                if right is not None:
                    memo[i, j] = left + right + [(i, k, j)]
                    break
        return memo[i, j]

    return solve(0, d - 1)


def plain_sweep(points, triangles, kinds, protected):
    """One sweep, point by point, over Python sets of triangles (as the module first did)."""
    pts = [tuple(p) for p in np.asarray(points, float).tolist()]
    tris = [tuple(t) for t in np.asarray(triangles).tolist()]
    labels, alive = list(kinds), [True] * len(tris)
    around = [set() for _ in pts]
    for k, t in enumerate(tris):
        for v in t:
            around[v].add(k)
    for v in range(len(pts)):
        star = around[v]
        if protected[v] or not star or len(star) > simp.MAX_STAR:
            continue
        link = {}
        for k in star:
            a, b, c = tris[k]
            x, y = (b, c) if a == v else (c, a) if b == v else (a, b)
            link[x] = y
        # only a link that is one cycle (v inside): a point on the boundary stays
        if len(link) != len(star) or set(link) - set(link.values()):
            continue
        order = [next(iter(link))]
        while len(order) <= len(link):
            order.append(link[order[-1]])
        if order.pop() != order[0] or len(set(order)) != len(order) or len(order) < 3:
            continue
        found = plain_triangulation([pts[u] for u in order])
        if found is None:
            continue
        for k in star:
            alive[k] = False
            for u in tris[k]:
                if u != v:
                    around[u].discard(k)
        around[v] = set()
        for i, k, j in found:
            tris.append((order[i], order[k], order[j]))
            labels.append(simp.SIMPLIFIED)
            alive.append(True)
            for u in tris[-1]:
                around[u].add(len(tris) - 1)
    keep = [k for k, a in enumerate(alive) if a]
    used = np.zeros(len(pts), bool)
    for k in keep:
        used[list(tris[k])] = True
    used |= protected
    index = np.cumsum(used) - 1
    kept = np.array([tris[k] for k in keep], dtype=np.int64).reshape(-1, 3)
    return np.asarray(points, float)[used], index[kept], [labels[k] for k in keep], used


def plain_simplify(points, triangles, kinds, protected, passes=2):
    protected = np.asarray(protected, bool)
    for _ in range(passes):
        before = len(triangles)
        points, triangles, kinds, keep = plain_sweep(points, triangles, kinds, protected)
        protected = protected[keep]
        if len(triangles) == before:
            break
    # the boundary pass is simplify's own (one code path), then one more sweep
    before = len(triangles)
    points, triangles, kinds, keep, _ = simp._boundary_sweep(points, triangles, kinds, protected)
    protected = protected[keep]
    if len(triangles) < before:
        points, triangles, kinds, keep = plain_sweep(points, triangles, kinds, protected)
    return points, triangles, list(kinds)


def plain_link(v, around, tris, protected):
    """The link of v as a counter-clockwise cycle of points, or None (v protected, on the
    boundary, next to a degenerate triangle, or with a star of the wrong size)."""
    star = around[v]
    if protected[v] or not 3 <= len(star) <= simp.MAX_STAR:
        return None
    if any(len(set(tris[k])) < 3 for k in star):
        return None
    nxt = {}
    for k in star:
        a, b, c = tris[k]
        x, y = (b, c) if a == v else (c, a) if b == v else (a, b)
        nxt[x] = y
    if len(nxt) != len(star):
        return None
    order = [next(iter(nxt))]
    while len(order) < len(star) and order[-1] in nxt:
        order.append(nxt[order[-1]])
    if len(order) != len(star) or nxt.get(order[-1]) != order[0] or len(set(order)) != len(order):
        return None
    return order


def plain_pair_sweep(points, triangles, kinds, protected, dirty):
    """One round of pairs, pair by pair over Python lists (the reference of _pair_sweep).

    Every edge uv, u < v, of two points inside with an end dirty: the polygon of the
    union of their stars (u's link from after v round to before it, then v's link
    between the two common neighbours), solved by the plain programme; the pairs
    that can go are taken in the order of (u, v) unless a triangle of theirs has gone.
    """
    pts = [tuple(p) for p in np.asarray(points, float).tolist()]
    tris = [tuple(t) for t in np.asarray(triangles).tolist()]
    around = [[] for _ in pts]
    for k, t in enumerate(tris):
        for v in t:
            around[v].append(k)
    links = [plain_link(v, around, tris, protected) for v in range(len(pts))]
    found = []
    for u, lu in enumerate(links):
        for v in lu or ():
            lv = links[v]
            if v < u or lv is None or not (dirty[u] or dirty[v]):
                continue
            j, i = lu.index(v), lv.index(u)
            du, dv = len(lu), len(lv)
            if lu[(j + 1) % du] != lv[(i - 1) % dv] or lu[(j - 1) % du] != lv[(i + 1) % dv]:
                continue  # the links do not meet at the apexes of the triangles on uv
            polygon = [lu[(j + 1 + s) % du] for s in range(du - 1)]
            polygon += [lv[(i + 2 + s) % dv] for s in range(dv - 3)]
            if not 3 <= len(polygon) <= simp.MAX_PAIR or len(set(polygon)) != len(polygon):
                continue
            solved = plain_triangulation([pts[w] for w in polygon])
            if solved is not None:
                found.append((u, v, [tuple(polygon[c] for c in t) for t in solved]))
    alive = [True] * len(tris)
    new = []
    for u, v, triangulation in sorted(found, key=lambda f: f[:2]):
        star = around[u] + around[v]
        if all(alive[k] for k in star):
            for k in star:
                alive[k] = False
            new += triangulation
    keep = [k for k, a in enumerate(alive) if a]
    kept = [tris[k] for k in keep] + new
    labels = [kinds[k] for k in keep] + [simp.SIMPLIFIED] * len(new)
    used = np.zeros(len(pts), bool)
    used[[u for t in kept for u in t]] = True
    used |= protected
    touched = np.zeros(len(pts), bool)
    touched[[u for t in new for u in t]] = True
    index = np.cumsum(used) - 1
    kept = np.array(kept, dtype=np.int64).reshape(-1, 3)
    return np.asarray(points, float)[used], index[kept], labels, used, touched[used]


# --------------------------------------------------------------------------
# Meshes and stars
# --------------------------------------------------------------------------


def simplify(points, triangles, protected, passes=2):
    kinds = np.array(["given"] * len(triangles), dtype=object)
    return simp.simplify(
        np.asarray(points, float), np.asarray(triangles, np.int64), kinds, protected, passes=passes
    )


def grid_mesh(rng, n, m, centre_share=0.3):
    """Unit cells of an n x m grid, each cut by a random diagonal or fanned from its centre."""
    pts = [(float(i), float(j)) for j in range(m + 1) for i in range(n + 1)]
    tris = []
    for i in range(n):
        for j in range(m):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = b + n + 1, a + n + 1
            r = rng.uniform()
            if r < centre_share:
                pts.append((i + 0.5, j + 0.5))
                e = len(pts) - 1
                tris += [(a, b, e), (b, c, e), (c, d, e), (d, a, e)]
            elif r < (1 + centre_share) / 2:
                tris += [(a, b, c), (a, c, d)]
            else:
                tris += [(a, b, d), (b, c, d)]
    return np.array(pts), np.array(tris, dtype=np.int64)


def renumbered(rng, points, triangles, scale=1.0, offset=0.0):
    """The same mesh with its points and triangles in random order, moved and scaled."""
    perm = rng.permutation(len(points))
    inverse = np.argsort(perm)
    return points[perm] * scale + offset, inverse[triangles][rng.permutation(len(triangles))]


def random_star(rng, d, kind):
    """Corners of a star-shaped polygon around the origin, counter-clockwise."""
    if kind == "circle":  # on a circle: many right angles up to rounding (Thales)
        theta = np.sort(rng.uniform(0, 2 * np.pi, d))
    else:
        theta = 2 * np.pi * (np.arange(d) + rng.uniform(-0.4, 0.4, d)) / d
    r = 1.0 if kind == "circle" else rng.uniform(0.3, 1.0, d)
    pts = np.c_[r * np.cos(theta), r * np.sin(theta)]
    if kind == "grid":  # a lattice polygon: exact right angles, collinear corners
        pts = np.round(pts * 3)
        _, first = np.unique(pts, axis=0, return_index=True)
        pts = pts[np.sort(first)]
    return pts * rng.choice([1.0, 1e-5, 1e4]) + rng.choice([0.0, 1e6])


# --------------------------------------------------------------------------
# Tests
# --------------------------------------------------------------------------


def test_centre_of_a_square_goes():
    # four right isosceles triangles around the centre: the square's two halves do
    pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]
    tris = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]
    points, triangles, kinds = simplify(pts, tris, [True] * 4 + [False])
    assert np.array_equal(points, np.array(pts[:4]))
    assert len(triangles) == 2 and list(kinds) == [simp.SIMPLIFIED] * 2
    cert = nonobtuse.verify(nonobtuse.Region(pts[:4]), points, triangles)
    assert cert.valid and cert.obtuse_count == 0, cert.summary()


def test_centre_of_a_regular_hexagon_stays():
    # every triangle of the hexagon's own corners has an angle of 120 degrees
    angles = np.arange(6) * np.pi / 3
    pts = np.vstack([np.c_[np.cos(angles), np.sin(angles)], [[0.0, 0.0]]])
    tris = [(i, (i + 1) % 6, 6) for i in range(6)]
    points, triangles, kinds = simplify(pts, tris, [True] * 6 + [False])
    assert np.array_equal(points, pts) and np.array_equal(triangles, tris)
    assert list(kinds) == ["given"] * 6


def test_no_simplified_sliver_beyond_the_slack_cap(monkeypatch):
    # without the point the star is one long right triangle (legs 1 and 1e-7)
    # whose angle at b is 90 degrees + 1e-8: inside stage 2's rounding slack
    # for such a triangle (3.6e-8) but a choice here, not a construction
    a, b, c = (-1.0, 0.0), (0.0, 0.0), (1e-15, 1e-7)
    assert max_angle((a, b, c)) - HALF_PI == pytest.approx(1e-8, rel=1e-6)
    pts = [a, b, c, (-0.4, 0.4e-7)]
    tris = [(0, 1, 3), (1, 2, 3), (2, 0, 3)]
    thin = nonobtuse.Region([a, b, c])
    points, triangles, _ = simplify(pts, tris, [True] * 3 + [False])
    assert len(points) == 4 and np.array_equal(triangles, tris)
    assert nonobtuse.verify(thin, points, triangles).valid
    # with stage 2's slack the point would go
    monkeypatch.setattr(simp, "SLACK_CAP", np.inf)
    points, triangles, _ = simplify(pts, tris, [True] * 3 + [False])
    assert len(points) == 3 and len(triangles) == 1
    cert = nonobtuse.verify(thin, points, triangles)
    assert cert.valid and cert.max_angle - HALF_PI > 1e-11


def test_point_on_the_boundary_goes_when_its_fan_allows():
    # a point on the bottom side of a square, fanned: its link is a path, and the
    # square without it is two right triangles
    pts = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.0)]
    tris = [(4, 1, 2), (4, 2, 3), (4, 3, 0)]
    points, triangles, _ = simplify(pts, tris, [True] * 4 + [False])
    assert len(points) == 4 and len(triangles) == 2
    square = nonobtuse.Region(pts[:4])
    assert nonobtuse.verify(square, points, triangles).ok(0.0)


def test_point_on_the_boundary_stays_when_needed():
    # the foot of the apex of an obtuse isosceles triangle: without it the
    # triangle's apex angle is 127 degrees
    pts = [(0.0, 0.0), (2.0, 0.0), (1.0, 0.5), (1.0, 0.0)]
    tris = [(0, 3, 2), (3, 1, 2)]
    points, triangles, _ = simplify(pts, tris, [True] * 3 + [False])
    assert len(points) == 4 and np.array_equal(triangles, tris)


def test_grid_keeps_a_nonobtuse_triangulation_of_the_square():
    rng = np.random.default_rng(3)
    pts, tris = grid_mesh(rng, 6, 6)
    protected = np.zeros(len(pts), bool)
    protected[[0, 6, 48, 42]] = True  # the square's corners
    points, triangles, kinds = simplify(pts, tris, protected)
    assert len(points) < len(pts) and len(triangles) < len(tris)
    assert simp.SIMPLIFIED in set(kinds)
    square = nonobtuse.Region([(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)])
    cert = nonobtuse.verify(square, points, triangles)
    assert cert.valid and cert.obtuse_count == 0, cert.summary()
    # the square's corners stay, and some points on its sides go
    kept = {tuple(p) for p in points.tolist()}
    assert all(tuple(pts[i]) in kept for i in (0, 6, 48, 42))
    on_side = (pts[:, 0] % 6 == 0) | (pts[:, 1] % 6 == 0)
    assert not all(tuple(p) in kept for p in pts[on_side].tolist())


@pytest.mark.parametrize("few", [0, simp._FEW])  # stars in batches, or one by one
@pytest.mark.parametrize("seed", range(6))
def test_sweep_matches_the_plain_sweep(seed, few, monkeypatch):
    monkeypatch.setattr(simp, "_FEW", few)
    rng = np.random.default_rng(seed)
    pts, tris = grid_mesh(rng, int(rng.integers(3, 8)), int(rng.integers(3, 8)))
    pts, tris = renumbered(rng, pts, tris, rng.choice([1.0, 1e-4]), rng.choice([0.0, 1e6]))
    protected = rng.uniform(size=len(pts)) < 0.2
    kinds = np.array([f"k{t % 3}" for t in range(len(tris))], dtype=object)
    passes = int(rng.integers(1, 4))
    got = simp.simplify(pts, tris, kinds, protected, passes=passes, pairs=False)
    want = plain_simplify(pts, tris, kinds, protected, passes=passes)
    assert len(want[0]) < len(pts)  # some points go
    assert got[0].tobytes() == want[0].tobytes()
    assert got[1].dtype == np.int64 and np.array_equal(got[1], want[1])
    assert list(got[2]) == want[2]


def test_star_solvers_match_the_plain_programme():
    rng = np.random.default_rng(7)
    stars = {}
    for n in range(600):
        kind = ("circle", "jitter", "grid")[n % 3]
        corners = random_star(rng, int(rng.integers(3, simp.MAX_STAR + 2)), kind)
        if len(corners) >= 3:
            stars.setdefault(len(corners), []).append(corners)
    triangulable = 0
    for d, group in stars.items():
        want = [plain_triangulation([tuple(c) for c in corners.tolist()]) for corners in group]
        triangulable += sum(w is not None for w in want)
        for corners, w in zip(group, want, strict=True):
            assert simp._triangulate_star(corners.tolist()) == w
        found, triangles = simp._solve_stars(np.array(group))
        got = [None] * len(group)
        for s, t in zip(found.tolist(), triangles.tolist(), strict=True):
            got[s] = [tuple(x) for x in t]
        assert got == want, d
    assert triangulable > 20  # the stars are not all hopeless


def two_points_in_a_quadrilateral(outer, u, v):
    """A quadrilateral ABCD (protected) with two points u, v inside on an edge uv.

    u's link is A, B, v, D and v's is B, C, D, u: the union of their stars is ABCD.
    """
    pts = np.array([*outer, u, v], dtype=float)
    tris = [(0, 1, 4), (1, 5, 4), (1, 2, 5), (2, 3, 5), (3, 4, 5), (3, 0, 4)]
    return pts, tris, [True] * 4 + [False] * 2


def test_a_pair_goes_where_neither_point_goes_alone():
    # u's star ABvD has no nonobtuse triangulation (v sees AB and BD obtusely), nor
    # has v's (by symmetry about the centre); their union is the square: two halves
    square = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]
    pts, tris, protected = two_points_in_a_quadrilateral(square, (0.8, 1.1), (1.2, 0.9))
    assert plain_triangulation([tuple(pts[i]) for i in (0, 1, 5, 3)]) is None
    assert plain_triangulation([tuple(pts[i]) for i in (1, 2, 3, 4)]) is None
    alone = simplify(pts, tris, protected, passes=3)
    points, triangles, kinds = simp.simplify(
        pts, np.array(tris), np.array(["given"] * 6, dtype=object), protected, pairs=False
    )
    assert len(points) == 6 and len(triangles) == 6  # one by one, both stay
    points, triangles, kinds = alone
    assert np.array_equal(points, pts[:4])
    assert len(triangles) == 2 and list(kinds) == [simp.SIMPLIFIED] * 2
    cert = nonobtuse.verify(nonobtuse.Region(square), points, triangles)
    assert cert.valid and cert.ok(0.0), cert.summary()


def test_a_pair_stays_when_its_union_has_no_nonobtuse_triangulation():
    # a trapezoid with obtuse angles at A and B: either diagonal leaves one whole
    trapezoid = [(1.0, 0.0), (3.0, 0.0), (4.0, 1.5), (0.0, 1.5)]
    pts, tris, protected = two_points_in_a_quadrilateral(trapezoid, (1.6, 0.8), (2.4, 0.7))
    assert plain_triangulation(trapezoid) is None
    points, triangles, kinds = simplify(pts, tris, protected)
    assert np.array_equal(points, pts) and np.array_equal(triangles, tris)
    assert list(kinds) == ["given"] * 6


@pytest.mark.parametrize("few", [0, simp._FEW])  # polygons in batches, or one by one
@pytest.mark.parametrize("seed", range(6))
def test_pair_sweep_matches_the_plain_pair_sweep(seed, few, monkeypatch):
    monkeypatch.setattr(simp, "_FEW", few)
    rng = np.random.default_rng(seed)
    pts, tris = grid_mesh(rng, int(rng.integers(4, 9)), int(rng.integers(4, 9)), 0.5)
    pts, tris = renumbered(rng, pts, tris, rng.choice([1.0, 1e-4]), rng.choice([0.0, 1e6]))
    protected = rng.uniform(size=len(pts)) < 0.1
    kinds = np.array([f"k{t % 3}" for t in range(len(tris))], dtype=object)
    gone = 0
    for dirty in (np.ones(len(pts), bool), rng.uniform(size=len(pts)) < 0.3):
        got = simp._pair_sweep(pts, tris, kinds, protected, dirty)
        want = plain_pair_sweep(pts, tris, kinds, protected, dirty)
        gone += len(pts) - len(want[0])
        assert got[0].tobytes() == want[0].tobytes()
        assert got[1].dtype == np.int64 and np.array_equal(got[1], want[1])
        assert list(got[2]) == want[2]
        assert np.array_equal(got[3], want[3]) and np.array_equal(got[4], want[4])
    assert gone > 0  # some pairs go


@pytest.mark.parametrize("seed", range(4))
def test_boundary_sweep_in_batches_matches_one_by_one(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    pts, tris = grid_mesh(rng, 8, 8)
    pts, tris = renumbered(rng, pts, tris, rng.choice([1.0, 1e-4]), rng.choice([0.0, 1e6]))
    protected = rng.uniform(size=len(pts)) < 0.1
    kinds = np.array(["given"] * len(tris), dtype=object)
    monkeypatch.setattr(simp, "_FEW", 0)
    batched = simp._boundary_sweep(pts, tris, kinds, protected)
    everything = simp._boundary_sweep(pts, tris, kinds, protected, np.ones(len(pts), bool))
    monkeypatch.setattr(simp, "_FEW", 10**9)
    one_by_one = simp._boundary_sweep(pts, tris, kinds, protected)
    assert len(one_by_one[0]) < len(pts)  # some points go
    for got in (batched, everything):
        assert got[0].tobytes() == one_by_one[0].tobytes()
        assert np.array_equal(got[1], one_by_one[1]) and list(got[2]) == list(one_by_one[2])
        assert np.array_equal(got[4], one_by_one[4])


@pytest.mark.parametrize("shape", list(shapes.MESH_PASS_SHAPES))
def test_pairs_keep_meshes_nonobtuse_and_remove_more(shape):
    region = shapes.MESH_PASS_SHAPES[shape]()
    mesh = nonobtuse.triangulate(region, simplify=False)
    protected = np.zeros(mesh.n_points, bool)
    protected[: region.n_vertices + len(region.points)] = True
    given = (mesh.points, mesh.triangles, mesh.kinds, protected)
    alone = simp.simplify(*given, pairs=False)
    points, triangles, kinds = simp.simplify(*given)
    again = simp.simplify(*given)
    assert points.tobytes() == again[0].tobytes() and np.array_equal(triangles, again[1])
    assert len(triangles) < len(alone[1]) and len(kinds) == len(triangles)
    # the input vertices and point holes stay, first and in order
    assert np.array_equal(points[: protected.sum()], mesh.points[protected])
    cert = nonobtuse.verify(region, points, triangles)
    # far from the origin rounding alone causes more (as in test_triangulate.angle_bound)
    p = points[triangles]
    shortest = min(np.hypot(*(p[:, i] - p[:, (i + 1) % 3]).T).min() for i in range(3))
    tol = max(1e-10, 64 * np.spacing(np.abs(points).max()) / shortest)
    assert cert.valid and cert.ok(tol), cert.summary()
