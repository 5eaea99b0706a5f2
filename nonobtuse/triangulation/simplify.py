"""Past the paper on size: remove Steiner points whose star can do without them.

The constructions of Section 4 add Steiner points region by region (pole
points, kite centres, chord midpoints, tangency points on straight sides, and
the disk centres themselves).  After assembly many of them are no longer
needed: the star of such a point v (the triangles around it) is a polygon
that can be triangulated with nonobtuse triangles using its own vertices
only.  Replacing the star then removes v and two triangles (one for a point
on P's boundary, whose star is a fan against the edge), and the mesh stays
conforming because the star's boundary is untouched.

Which triangulation of the star: any one of its polygon's triangulations has
the same number of triangles, so a search for a feasible one suffices: the
classic O(d^3) dynamic programme over diagonals, where a triangle is allowed
when it is counter-clockwise, nonobtuse (up to rounding of the corners,
:func:`~.common.rounding_slack`), contains no other vertex of the star and
crosses none of its edges.  Input vertices and point holes are never removed.
Stars larger than :data:`MAX_STAR` are left alone.  Cost: O(N d^3) for N
points of star size d.
"""

from __future__ import annotations

import numpy as np

from .common import HALF_PI, max_angle, orient, rounding_slack

MAX_STAR = 12
SIMPLIFIED = "simplified"


def _crosses(p, q, r, s):
    """Whether segments pq and rs cross at a point interior to both."""
    d1, d2 = orient(p, q, r), orient(p, q, s)
    d3, d4 = orient(r, s, p), orient(r, s, q)
    return d1 * d2 < 0 and d3 * d4 < 0


def _triangulate_star(corners):
    """A nonobtuse triangulation of the polygon ``corners`` (CCW) by diagonals, or None."""
    d = len(corners)
    edges = [(corners[i], corners[(i + 1) % d]) for i in range(d)]

    def allowed(i, k, j):
        a, b, c = corners[i], corners[k], corners[j]
        t = (a, b, c)
        if not orient(a, b, c) > 0 or max_angle(t) > HALF_PI + rounding_slack(t):
            return False
        for q in range(d):
            if q != i and q != k and q != j:
                p = corners[q]
                if orient(a, b, p) >= 0 and orient(b, c, p) >= 0 and orient(c, a, p) >= 0:
                    return False
        for x, y in ((a, b), (b, c), (c, a)):
            for e0, e1 in edges:
                if _crosses(x, y, e0, e1):
                    return False
        return True

    memo: dict[tuple[int, int], list | None] = {}

    def solve(i, j):
        if j == i + 1:
            return []
        key = (i, j)
        if key not in memo:
            memo[key] = None
            for k in range(i + 1, j):
                if allowed(i, k, j):
                    left = solve(i, k)
                    if left is None:
                        continue
                    right = solve(k, j)
                    if right is None:
                        continue
                    memo[key] = left + right + [(i, k, j)]
                    break
        return memo[key]

    return solve(0, d - 1)


def simplify(points, triangles, kinds, protected, *, passes=2):
    """Remove Steiner points whose stars retriangulate without them.

    Repeats the sweep over the points (a removal changes its neighbours' stars)
    up to ``passes`` times, or until a sweep removes nothing.

    Parameters
    ----------
    points : (N, 2) array; triangles : (M, 3) CCW; kinds : (M,) labels.
    protected : (N,) bool, points that must stay (input vertices, point holes).

    Returns
    -------
    points, triangles, kinds
        The simplified mesh; kept points keep their order (so input vertices
        stay first), new triangles are labelled :data:`SIMPLIFIED`.
    """
    protected = np.asarray(protected, bool)
    for _ in range(passes):
        before = len(triangles)
        points, triangles, kinds, keep = _sweep(points, triangles, kinds, protected)
        protected = protected[keep]
        if len(triangles) == before:
            break
    return points, triangles, kinds


def _sweep(points, triangles, kinds, protected):
    """One pass of :func:`simplify`; also returns the mask of kept points."""
    pts = [(float(x), float(y)) for x, y in points]
    tris = [tuple(int(v) for v in t) for t in triangles]
    labels = list(kinds)
    alive = [True] * len(tris)
    around: list[set[int]] = [set() for _ in pts]
    for k, t in enumerate(tris):
        for v in t:
            around[v].add(k)
    for v in range(len(pts)):
        star = around[v]
        if protected[v] or not star or len(star) > MAX_STAR:
            continue
        # the star's link: directed edges opposite v, chained into a cycle (v
        # inside) or a path (v on the boundary: the path runs between its two
        # boundary neighbours)
        link: dict[int, int] = {}
        for k in star:
            a, b, c = tris[k]
            x, y = (b, c) if a == v else (c, a) if b == v else (a, b)
            link[x] = y
        if len(link) != len(star):
            continue
        heads = set(link) - set(link.values())
        if len(heads) > 1:
            continue
        start = heads.pop() if heads else next(iter(link))
        order = [start]
        while order[-1] in link and len(order) <= len(link):
            order.append(link[order[-1]])
        if not heads:
            if order[-1] != start or len(order) != len(link) + 1:
                continue
            order.pop()
        elif len(order) != len(link) + 1:
            continue
        if len(set(order)) != len(order) or len(order) < 3:
            continue
        corners = [pts[u] for u in order]
        if heads:
            # v must lie on the straight boundary between its two neighbours
            a, b = corners[0], corners[-1]
            span = (b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2
            if abs(orient(b, a, pts[v])) > 1e-12 * span:
                continue
        found = _triangulate_star(corners)
        if found is None:
            continue
        for k in star:
            alive[k] = False
            for u in tris[k]:
                if u != v:
                    around[u].discard(k)
        around[v] = set()
        for i, k, j in found:
            t = (order[i], order[k], order[j])
            tris.append(t)
            labels.append(SIMPLIFIED)
            alive.append(True)
            for u in t:
                around[u].add(len(tris) - 1)
    keep = [k for k, a in enumerate(alive) if a]
    used = np.zeros(len(pts), bool)
    for k in keep:
        used[list(tris[k])] = True
    used |= protected
    new_index = np.cumsum(used) - 1
    out_tris = new_index[np.array([tris[k] for k in keep], dtype=np.int64).reshape(-1, 3)]
    return (
        np.asarray(points, dtype=np.float64)[used],
        out_tris.astype(np.int64),
        np.array([labels[k] for k in keep], dtype=object),
        used,
    )
