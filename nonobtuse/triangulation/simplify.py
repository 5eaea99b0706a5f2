"""Past the paper on size: remove Steiner points whose star can do without them.

The constructions of Section 4 add Steiner points region by region (pole
points, kite centres, chord midpoints, tangency points on straight sides, and
the disk centres themselves).  After assembly many of them are no longer
needed: the star of such a point v (the triangles around it) is a polygon
that can be triangulated with nonobtuse triangles using its own vertices
only.  Replacing the star then removes v and two triangles, and the mesh
stays conforming because the star's boundary is untouched.

Which triangulation of the star: any one of its polygon's triangulations has
the same number of triangles, so a search for a feasible one suffices: the
classic O(d^3) dynamic programme over diagonals, where a triangle is allowed
when it is counter-clockwise, nonobtuse (up to rounding of the corners,
:func:`~.common.rounding_slack`, capped at :data:`SLACK_CAP`), contains no
other vertex of the star and crosses none of its edges.  Input vertices and
point holes are never removed.  Stars larger than :data:`MAX_STAR` are left
alone.  Cost: O(N d^3) for N points of star size d.

Points on P's boundary, whose star is a fan against the edge (its link is a
path, not a cycle), are skipped by the sweep (see :func:`_solve_current`)
and removed by a pass of their own, :func:`_boundary_sweep`, each with one
triangle; then one more sweep inside.

Pairs.  Many points that cannot go alone can go together with a neighbour
(most often a disk centre with the centre of a four-sided region next to
it): the union of the stars of two adjacent points u and v inside is a
polygon too, and when it has a nonobtuse triangulation by the same programme
both go, and four triangles with them (:func:`_pair_sweep`).  The pairs are
tried after the single points, in rounds until none goes, each followed by
the boundary and a sweep again (:data:`PAIR_PASSES` times at most).  A round
solves all its pairs at once as the sweep does its stars; only the pairs
whose joint star has changed are tried again, and the later passes of every
kind visit only the points whose stars have changed since they were last
looked at (the others would fail as they did).  Cost: about a third more
than the single points alone on large meshes.

How it runs fast, with the very same result.  A sweep visits the points in
order, and a removal changes only its neighbours' stars.  So the stars of the
mesh as a sweep finds it are solved all at once with numpy (links chained,
stars of one size together, :func:`_solve_stars`), and the sweep takes those
answers for the points whose star no removal has touched; the few touched
stars are solved one by one (:func:`_triangulate_polygon`).  Both evaluate
the same floating-point expressions as the plain programme, on the same
doubles, and use only exact shortcuts: cheap necessary conditions first (a
triangulation of a polygon has two ears at corners not side by side, so a
star without two nonobtuse ears has none), and angle tests decided without
``atan2`` only where the margin dwarfs any rounding.  Either gives the same
triangles in the same order as the plain programme.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache

import numpy as np

from .common import HALF_PI, max_angle, rounding_slack

MAX_STAR = 12
#: joint stars of pairs with more corners than this are left alone
MAX_PAIR = 12
#: rounds of pairs, each followed by single points, at most (a third gains little)
PAIR_PASSES = 2
SIMPLIFIED = "simplified"
#: a new triangle's largest angle may exceed pi/2 by at most this much.  Stage
#: 2's slack grows as |x| eps / (shortest edge): right for its constructions,
#: whose right angles are right up to the rounding of their corners, but a
#: triangle made here is a choice, not a construction, and a sliver with a
#: 1e-7 edge next to 1e-3 ones would get 5e-8 rad; a point whose star needs
#: one stays (the verifier then finds no simplified angle above 90 degrees +
#: SLACK_CAP, up to the few ulps of computing the angle)
SLACK_CAP = 1e-11

#: entries of the per-star tables (d**3 a star) that one chunk of stars may hold
_CHUNK = 1 << 20
#: fewer stars of one size than this are solved one by one (numpy's fixed costs)
_FEW = 32


def _obtuse(ax, ay, bx, by, cx, cy):
    """Whether triangle abc is obtuse beyond rounding (:func:`_slack`).

    That is ``max_angle(t) > HALF_PI + _slack(t)``, decided without the
    angles where that is safe: when the three dot products of
    :func:`~.common.angle_at` are positive no angle exceeds pi/2 (``atan2`` of
    a positive ``x`` is at most pi/2, and the slack is at least 1e-12); when
    one is negative with ``-dot > 2e-3 |cross|`` (angle_at's own operands: that
    angle exceeds pi/2 + 2e-3, ``atan2`` errs by an ulp) and no side is shorter
    than 1e-10 of the largest coordinate (the slack is below 4e-5), it is
    obtuse.  Only the other triangles need :func:`~.common.max_angle`.
    """
    abx, aby, bcx, bcy, cax, cay = bx - ax, by - ay, cx - bx, cy - by, ax - cx, ay - cy
    dot_a = (cx - ax) * abx + (cy - ay) * aby
    dot_b = (ax - bx) * bcx + (ay - by) * bcy
    dot_c = (bx - cx) * cax + (by - cy) * cay
    if dot_a > 0 and dot_b > 0 and dot_c > 0:
        return False
    if dot_a < 0:
        dot, cross = dot_a, (cx - ax) * aby - (cy - ay) * abx
    elif dot_b < 0:
        dot, cross = dot_b, (ax - bx) * bcy - (ay - by) * bcx
    else:
        dot, cross = dot_c, (bx - cx) * cay - (by - cy) * cax
    if -dot > 2e-3 * abs(cross):
        size = max(abs(ax), abs(ay), abs(bx), abs(by), abs(cx), abs(cy))
        shortest = min(abx * abx + aby * aby, bcx * bcx + bcy * bcy, cax * cax + cay * cay)
        if size * size < 1e20 * shortest:
            return True
    t = ((ax, ay), (bx, by), (cx, cy))
    return max_angle(t) > HALF_PI + _slack(t)


def _slack(t):
    """:func:`~.common.rounding_slack` capped at :data:`SLACK_CAP`."""
    return min(rounding_slack(t), SLACK_CAP)


def _triangulate_star(corners):
    """A nonobtuse triangulation of the polygon ``corners`` (CCW) by diagonals, or None.

    A list of triangles ``(i, k, j)``, ``i < k < j``, of corner indices.  The
    dynamic programme over diagonals: for the diagonal (i, j) the first apex k
    whose triangle is allowed and whose two sides can be triangulated is
    taken, and (i, j) lists the triangles of (i, k), then of (k, j), then
    (i, k, j).  A triangle is allowed when it is counter-clockwise
    (:func:`~.common.orient` positive), not obtuse beyond rounding
    (:func:`_obtuse`), holds no other corner in the closed triangle and none
    of its sides crosses an edge of the polygon (both ends of each strictly on
    either side of the other).
    """
    return _triangulate_polygon([float(c[0]) for c in corners], [float(c[1]) for c in corners])


def _triangulate_polygon(xs, ys):
    """:func:`_triangulate_star` of the polygon with corners ``(xs[i], ys[i])``.

    Corner lists of Python floats; the orientations are common.orient's
    formula written out.  Cost: O(d) for most stars (the ear test), O(d^4)
    at worst.
    """
    d = len(xs)
    if d > 3:
        tips = _tips(xs, ys)
        if not _apart(tips, d):
            return None
    nxt = [(q + 1) % d for q in range(d)]
    crossing: dict[tuple[int, int], bool] = {}
    shapes: dict[tuple[int, int, int], bool] = {}
    memo: dict[tuple[int, int], list | None] = {}

    def crosses(x, y):
        # whether the segment from corner x to corner y crosses an edge of the polygon;
        # an edge at x or y never does (one of its turns is exactly 0)
        key = (x, y)
        hit = crossing.get(key)
        if hit is None:
            px, py, qx, qy = xs[x], ys[x], xs[y], ys[y]
            ux, uy = qx - px, qy - py
            hit = False
            for e in range(d):
                f = nxt[e]
                if e == x or e == y or f == x or f == y:
                    continue
                rx, ry, sx, sy = xs[e], ys[e], xs[f], ys[f]
                if (ux * (ry - py) - uy * (rx - px)) * (ux * (sy - py) - uy * (sx - px)) < 0:
                    vx, vy = sx - rx, sy - ry
                    if (vx * (py - ry) - vy * (px - rx)) * (vx * (qy - ry) - vy * (qx - rx)) < 0:
                        hit = True
                        break
            crossing[key] = hit
        return hit

    def shapely(i, k, j):
        # counter-clockwise and not obtuse
        key = (i, k, j)
        good = shapes.get(key)
        if good is None:
            ax, ay, bx, by, cx, cy = xs[i], ys[i], xs[k], ys[k], xs[j], ys[j]
            good = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) > 0 and not _obtuse(
                ax, ay, bx, by, cx, cy
            )
            shapes[key] = good
        return good

    def allowed(i, k, j):
        if not shapely(i, k, j):
            return False
        ax, ay, bx, by, cx, cy = xs[i], ys[i], xs[k], ys[k], xs[j], ys[j]
        for q in range(d):
            if q != i and q != k and q != j:
                px, py = xs[q], ys[q]
                if (
                    (bx - ax) * (py - ay) - (by - ay) * (px - ax) >= 0
                    and (cx - bx) * (py - by) - (cy - by) * (px - bx) >= 0
                    and (ax - cx) * (py - cy) - (ay - cy) * (px - cx) >= 0
                ):
                    return False
        return not (crosses(i, k) or crosses(k, j) or crosses(j, i))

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

    if d > 3:
        ears = _gon(d).ears
        if not _apart([e for e in tips if shapely(*ears[e])], d):
            return None
    return solve(0, d - 1)


def _tips(xs, ys):
    """The corners whose angle is not clearly obtuse: the tips that an ear may have.

    As :func:`_obtuse` at the tip of the ear (e - 1, e, e + 1), whose
    angle_at has the vectors to the previous and the next corner; the side
    opposite an obtuse angle is the longest, so the shortest is one of those.
    """
    size = max(max(map(abs, xs)), max(map(abs, ys)))
    size *= size
    tips = []
    for e in range(len(xs)):
        f = e + 1 if e + 1 < len(xs) else 0
        ux, uy, vx, vy = xs[e - 1] - xs[e], ys[e - 1] - ys[e], xs[f] - xs[e], ys[f] - ys[e]
        if not (
            -(ux * vx + uy * vy) > 2e-3 * abs(ux * vy - uy * vx)
            and size < 1e20 * min(ux * ux + uy * uy, vx * vx + vy * vy)
        ):
            tips.append(e)
    return tips


def _apart(corners, d):
    """Whether two of the ascending ``corners`` of a d-gon, d > 3, are not side by side.

    A triangulation of a d-gon, d > 3, has two ears (the leaves of its tree of
    triangles) that share no side, so at corners not side by side; of any
    three corners two are not side by side.
    """
    n = len(corners)
    return n > 2 or (n == 2 and (corners[1] - corners[0]) % d not in (1, d - 1))


@dataclass(frozen=True)
class _Gon:
    """Index tables of a d-gon for the vectorised programme (:func:`_gon`).

    ``tri`` (T, 3) lists the triangles ``i < k < j``; ``others`` (T, d - 3) the
    corners off each; ``ears[e]`` the corners of the ear at corner e, ascending,
    and ``ear_rows`` its row in ``tri``; ``apart[e, f]`` whether corners e and f
    are not side by side; ``steps`` per diagonal length the diagonals (i, j),
    their apexes k and the rows of the triangles (i, k, j).
    """

    tri: np.ndarray
    others: np.ndarray
    ears: list[tuple[int, int, int]]
    ear_rows: np.ndarray
    apart: np.ndarray
    steps: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]


@cache
def _gon(d):
    """The :class:`_Gon` tables of a d-gon."""
    tri = np.array(list(itertools.combinations(range(d), 3)), dtype=np.intp).reshape(-1, 3)
    others = np.array(
        [[q for q in range(d) if q not in t] for t in tri.tolist()], dtype=np.intp
    ).reshape(len(tri), d - 3)
    row = np.zeros((d, d, d), dtype=np.intp)
    row[tri[:, 0], tri[:, 1], tri[:, 2]] = np.arange(len(tri))
    ears = [tuple(sorted(((e - 1) % d, e, (e + 1) % d))) for e in range(d)]
    e = np.arange(d)
    gap = (e[:, None] - e[None, :]) % d
    steps = []
    for length in range(2, d):
        i = np.arange(d - length)[:, None]
        k = i + np.arange(1, length)[None, :]
        steps.append((i[:, 0], k, i[:, 0] + length, row[i, k, i + length]))
    return _Gon(tri, others, ears, row[tuple(np.array(ears).T)], (gap > 1) & (gap < d - 1), steps)


def _solve_stars(corners):
    """:func:`_triangulate_star` for many polygons of the same size at once.

    ``corners`` is (S, d, 2).  Returns ``found``, the (F,) indices of the
    polygons that have a triangulation, and ``triangles`` (F, d - 2, 3), theirs,
    as :func:`_triangulate_star` finds and lists them.  Every test is the same
    floating-point expression as there, evaluated by numpy on the same
    doubles, so it takes the same decisions (see :func:`_shapely` for the
    angles).

    Most stars cannot go, so the cheap necessary conditions come first: two
    ears at corners not side by side that are counter-clockwise and not
    obtuse (:func:`_apart`), then the programme run with these two tests only;
    the corners inside triangles and the crossings, from a table of d**3
    orientations a star, are looked at only for the stars that pass.  Chunks
    of stars bound the memory.
    """
    n_stars, d = corners.shape[0], corners.shape[1]
    chunk = max(1, _CHUNK // d**3)
    if n_stars > chunk:
        starts = range(0, n_stars, chunk)
        parts = [_solve_stars(corners[s : s + chunk]) for s in starts]
        return (
            np.concatenate([found + s for (found, _), s in zip(parts, starts, strict=True)]),
            np.concatenate([triangles for _, triangles in parts]),
        )
    gon = _gon(d)
    x, y = corners[:, :, 0], corners[:, :, 1]
    live = np.arange(n_stars)
    if d > 3:
        good = _shapely(x, y, gon.tri[gon.ear_rows])
        live = live[(good[:, :, None] & good[:, None, :] & gon.apart).any(axis=(1, 2))]
    if len(live):
        ok = _shapely(x[live], y[live], gon.tri)
        feasible, _ = _programme(ok, d)
        live, ok = live[feasible], ok[feasible]
    if not len(live):
        return live, np.zeros((0, d - 2, 3), dtype=np.intp)
    ok &= _clear_of_star(corners[live])
    feasible, apex = _programme(ok, d)
    return live[feasible], _unfold(apex[feasible], d)


def _programme(allowed, d):
    """The dynamic programme over diagonals, for many stars at once.

    ``allowed`` (S, T) per triangle of ``_gon(d).tri``.  The diagonal (i, j)
    is feasible when some apex k has an allowed triangle (i, k, j) and
    feasible sides; ``apex[i, j]`` is the first such k.  Returns whether
    (0, d - 1) is feasible (S,), and ``apex`` (S, d, d).
    """
    n_stars = len(allowed)
    feasible = np.zeros((n_stars, d, d), dtype=bool)
    apex = np.zeros((n_stars, d, d), dtype=np.intp)
    idx = np.arange(d - 1)
    feasible[:, idx, idx + 1] = True
    for i, k, j, row in _gon(d).steps:
        cand = allowed[:, row] & feasible[:, i[:, None], k] & feasible[:, k, j[:, None]]
        feasible[:, i, j] = cand.any(axis=2)
        apex[:, i, j] = cand.argmax(axis=2) + i + 1
    return feasible[:, 0, d - 1], apex


def _unfold(apex, d):
    """(S, d - 2, 3) the triangles (i, k, j) of each star, listed as :func:`_triangulate_star` does.

    That order is the post-order of the tree of diagonals: (i, j) lists the
    triangles of (i, k), then of (k, j), then (i, k, j), k = ``apex[i, j]``.
    Walked for all stars at once with a stack each: every tree has d - 2
    inner diagonals (visited twice) and d - 1 sides (once), 3 d - 5 steps.
    A few stars are walked one by one (numpy's fixed costs).
    """
    n_stars = len(apex)
    if n_stars < _FEW:
        out = np.empty((n_stars, d - 2, 3), dtype=np.intp)
        for s, table in enumerate(apex.tolist()):
            out[s] = _walk(table, 0, d - 1)
        return out
    rows = np.arange(n_stars)
    lo = np.zeros((n_stars, 2 * d), dtype=np.intp)
    hi = np.zeros((n_stars, 2 * d), dtype=np.intp)
    seen = np.zeros((n_stars, 2 * d), dtype=bool)  # expanded already: list it when popped
    hi[:, 0] = d - 1
    top = np.zeros(n_stars, dtype=np.intp)
    out = np.empty((n_stars, d - 2, 3), dtype=np.intp)
    count = np.zeros(n_stars, dtype=np.intp)
    for _ in range(3 * d - 5):
        i, j, emit = lo[rows, top], hi[rows, top], seen[rows, top]
        k = apex[rows, i, j]
        r = np.flatnonzero(emit)
        out[r, count[r]] = np.stack([i[r], k[r], j[r]], axis=1)
        count[r] += 1
        top -= 1
        # a diagonal met first: push it back, then (k, j), then (i, k) on top
        r = np.flatnonzero(~emit & (j > i + 1))
        t = top[r]
        lo[r, t + 1], hi[r, t + 1], seen[r, t + 1] = i[r], j[r], True
        lo[r, t + 2], hi[r, t + 2], seen[r, t + 2] = k[r], j[r], False
        lo[r, t + 3], hi[r, t + 3], seen[r, t + 3] = i[r], k[r], False
        top[r] += 3
    return out


def _walk(apex, i, j):
    """The triangles of the diagonal (i, j) by the table ``apex`` (lists), as :func:`_unfold`."""
    if j == i + 1:
        return []
    k = apex[i][j]
    return _walk(apex, i, k) + _walk(apex, k, j) + [(i, k, j)]


def _two_tips(corners):
    """(S,) whether polygons (S, d, 2) have two :func:`_tips` not side by side, with numpy."""
    x, y = corners[:, :, 0], corners[:, :, 1]
    ux, uy = np.roll(x, 1, axis=1) - x, np.roll(y, 1, axis=1) - y  # to the previous corner
    vx, vy = np.roll(x, -1, axis=1) - x, np.roll(y, -1, axis=1) - y  # to the next
    size = np.maximum(np.abs(x).max(axis=1), np.abs(y).max(axis=1))[:, None]
    blunt = (-(ux * vx + uy * vy) > 2e-3 * np.abs(ux * vy - uy * vx)) & (
        size * size < 1e20 * np.minimum(ux * ux + uy * uy, vx * vx + vy * vy)
    )
    tips = ~blunt
    return (tips[:, :, None] & tips[:, None, :] & _gon(corners.shape[1]).apart).any(axis=(1, 2))


def _clear_of_star(corners):
    """(S, T) whether each triangle holds no other corner and crosses no edge of its star.

    The tests of :func:`_triangulate_star` from one table of orientations,
    ``turn[s, a, b, c]`` = common.orient(a, b, c) with its formula.
    """
    n_stars, d = corners.shape[0], corners.shape[1]
    gon = _gon(d)
    i, k, j = gon.tri[:, 0], gon.tri[:, 1], gon.tri[:, 2]
    x, y = corners[:, :, 0], corners[:, :, 1]
    dx = x[:, None, :] - x[:, :, None]  # dx[s, a, b] = x_b - x_a
    dy = y[:, None, :] - y[:, :, None]
    turn = dx[:, :, :, None] * dy[:, :, None, :]
    turn -= dy[:, :, :, None] * dx[:, :, None, :]
    ok = np.ones((n_stars, len(gon.tri)), dtype=bool)
    if d > 3:
        left = turn >= 0
        ii, kk, jj, q = i[:, None], k[:, None], j[:, None], gon.others
        ok &= ~(left[:, ii, kk, q] & left[:, kk, jj, q] & left[:, jj, ii, q]).any(axis=2)
    # a side pq crosses the edge ef when e and f lie strictly on either side of pq
    # (rare in a star: never when it is convex) and p and q on either side of ef
    split = np.empty(turn.shape, dtype=bool)
    np.less(turn[..., :-1] * turn[..., 1:], 0, out=split[..., :-1])
    np.less(turn[..., -1] * turn[..., 0], 0, out=split[..., -1])
    s, p, q, e = np.nonzero(split)
    if len(s):
        f = (e + 1) % d
        hit = turn[s, e, f, p] * turn[s, e, f, q] < 0
        cross = np.zeros((n_stars, d, d), dtype=bool)
        cross[s[hit], p[hit], q[hit]] = True
        ok &= ~(cross[:, i, k] | cross[:, k, j] | cross[:, j, i])
    return ok


def _shapely(x, y, tri):
    """(L, T) whether triangles ``tri`` (T, 3) of polygons x, y (L, d) are CCW and not obtuse.

    The test ``shapely`` of :func:`_triangulate_polygon`: common.orient
    positive, and not :func:`_obtuse`.  The dot products and crosses are those
    of :func:`~.common.angle_at` bit for bit (``c - a`` is exactly
    ``-(a - c)``), so the clear cases are decided alike (the polygon's largest
    coordinate bounds the triangle's).  Of the others (near-right triangles)
    numpy's ``arctan2`` and square roots, which may differ from ``math``'s in
    the last bits, settle those whose largest angle is far (1e-13 and more,
    against errors near 1e-15) from the threshold; the rest go to
    :func:`~.common.max_angle` and :func:`~.common.rounding_slack`.
    """
    i, k, j = tri[:, 0], tri[:, 1], tri[:, 2]
    ax, ay, bx, by, cx, cy = x[:, i], y[:, i], x[:, k], y[:, k], x[:, j], y[:, j]
    abx, aby, bcx, bcy, cax, cay = bx - ax, by - ay, cx - bx, cy - by, ax - cx, ay - cy
    ok = abx * (cy - ay) - aby * (cx - ax) > 0
    # minus the dot products at a, b and c, and the crosses there up to sign
    minus = [cax * abx + cay * aby, abx * bcx + aby * bcy, bcx * cax + bcy * cay]
    cross = [np.abs(cax * aby - cay * abx), np.abs(abx * bcy - aby * bcx)]
    cross.append(np.abs(bcx * cay - bcy * cax))
    rest = ok & ~((minus[0] < 0) & (minus[1] < 0) & (minus[2] < 0))
    size = np.maximum(np.abs(x).max(axis=1), np.abs(y).max(axis=1))[:, None]
    shortest = np.minimum(
        np.minimum(abx * abx + aby * aby, bcx * bcx + bcy * bcy), cax * cax + cay * cay
    )
    blunt = (
        (minus[0] > 2e-3 * cross[0]) | (minus[1] > 2e-3 * cross[1]) | (minus[2] > 2e-3 * cross[2])
    ) & (size * size < 1e20 * shortest)
    ok &= ~(rest & blunt)
    s, t = np.nonzero(rest & ~blunt)
    if not len(s):
        return ok
    largest = np.max([np.arctan2(c[s, t], -m[s, t]) for m, c in zip(minus, cross, strict=True)], 0)
    corners = np.stack([v[s, t] for v in (ax, ay, bx, by, cx, cy)], axis=1)
    size = np.abs(corners).max(axis=1)
    slack = 1e-12 + 16 * 2.220446049250313e-16 * size / np.maximum(np.sqrt(shortest[s, t]), 1e-300)
    slack = np.minimum(slack, SLACK_CAP)
    margin = 1e-13 * (1.0 + slack)
    bad = largest > HALF_PI + slack + margin
    ok[s[bad], t[bad]] = False
    near = np.flatnonzero(~bad & ~(largest < HALF_PI + slack - margin))
    for m, (pax, pay, pbx, pby, pcx, pcy) in zip(
        near.tolist(), corners[near].tolist(), strict=True
    ):
        abc = ((pax, pay), (pbx, pby), (pcx, pcy))
        ok[s[m], t[m]] = not max_angle(abc) > HALF_PI + _slack(abc)
    return ok


def _corner_index(tri_array, n):
    """The corners of triangles ``tri_array`` by point: (by_point, first).

    ``by_point[first[v]:first[v + 1]]`` are the flat corner indices (3 k + i)
    at point v, ascending, so ``// 3`` gives its triangles in order.
    """
    flat = tri_array.ravel()
    by_point = np.argsort(flat, kind="stable")
    first = np.zeros(n + 1, dtype=np.intp)
    np.cumsum(np.bincount(flat, minlength=n), out=first[1:])
    return by_point, first


def _in_degenerate(tri_array, n):
    """Which of the n points are a corner of a triangle with a repeated corner."""
    degenerate = (
        (tri_array[:, 0] == tri_array[:, 1])
        | (tri_array[:, 1] == tri_array[:, 2])
        | (tri_array[:, 2] == tri_array[:, 0])
    )
    flagged = np.zeros(n, bool)
    flagged[tri_array[degenerate].ravel()] = True
    return flagged


def simplify(points, triangles, kinds, protected, *, passes=2, pairs=True):
    """Remove Steiner points whose stars retriangulate without them.

    Repeats the sweep over the points (a removal changes its neighbours' stars)
    up to ``passes`` times, or until a sweep removes nothing; then the points
    on P's boundary (:func:`_boundary_sweep`) and one more sweep.  With
    ``pairs``, then rounds of pairs of adjacent points inside
    (:func:`_pair_sweep`) until none goes, followed by the boundary and a
    sweep again, up to :data:`PAIR_PASSES` times or until the pairs find
    nothing.  ``pairs=False`` gives the meshes of the single points alone.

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
    mesh = [points, triangles, kinds, np.asarray(protected, bool)]
    # per kind of pass, the points whose stars have changed since its last
    # pass began: the others it would find as it left them
    fresh = {name: np.ones(len(points), bool) for name in ("sweep", "boundary", "pairs")}

    def run(name, sweep, restrict=True):
        # one pass of ``sweep``; the number of triangles it removed
        pts, tris, labels, kept_fixed = mesh
        only = fresh[name] if restrict else None
        pts, new, labels, keep, touched = sweep(pts, tris, labels, kept_fixed, only)
        mesh[:] = pts, new, labels, kept_fixed[keep]
        for key, mask in fresh.items():
            fresh[key] = mask[keep] | touched
        fresh[name] = touched
        return len(tris) - len(new)

    for _ in range(passes):
        if not run("sweep", _sweep, restrict=False):
            break
    # then the points on P's boundary, and once more inside (their
    # neighbours' stars have changed)
    if run("boundary", _boundary_sweep, restrict=False):
        run("sweep", _sweep, restrict=False)
    for _ in range(PAIR_PASSES if pairs else 0):
        # pairs until none goes (each round tries the pairs with a changed
        # star), then the points their new triangles free, one by one
        gone = 0
        while removed := run("pairs", _pair_sweep):
            gone += removed
        if not gone:
            break
        run("boundary", _boundary_sweep)
        run("sweep", _sweep)
    return tuple(mesh[:3])


def _sweep(points, triangles, kinds, protected, only=None):
    """One pass of :func:`simplify`; also returns the masks of kept and touched points.

    Visits the points in order; the star of a point is solved from the answers
    of :func:`_initial_answers` while no removal has touched it, else from its
    current triangles (kept as a set, built the way the plain sweep builds it,
    since the set's order picks the star's first corner).  Only the points a
    removal touched are visited besides those whose star can go.  Triangles
    and points are kept in flat lists of numbers (few objects for the
    garbage collector to walk).  With ``only`` (a mask of points), the others
    are visited only when a removal touches them (for stars that an earlier
    sweep has kept as they are).
    """
    xy = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(xy)
    tri_array = np.asarray(triangles).astype(np.int64, copy=False).reshape(-1, 3)
    m = len(tri_array)
    corner = tri_array.ravel().tolist()  # triangle k: corner[3 k], corner[3 k + 1], corner[3 k + 2]
    labels = list(kinds)
    alive = [True] * m
    # the stars of the mesh as given: triangle indices around each point, ascending
    by_point, first = _corner_index(tri_array, n)
    around0 = (by_point // 3).tolist()
    bounds = first.tolist()
    px, py = xy[:, 0].tolist(), xy[:, 1].tolist()
    skipped = protected if only is None else protected | ~only
    answers, scalar = _initial_answers(xy, tri_array, skipped, by_point, first)
    kept_fixed = protected.tolist()
    # the current stars of the points still to visit that a removal touched: the
    # sets of the plain sweep, built and changed as it does (their order decides)
    changed: dict[int, set[int]] = {}
    pending = sorted(set(answers) | scalar)
    last = -1
    while pending:
        v = heapq.heappop(pending)
        if v == last:
            continue
        last = v
        star = changed.pop(v, None)
        if star is not None or v in scalar:
            if star is None:
                star = set(around0[bounds[v] : bounds[v + 1]])
            new = _solve_current(v, star, corner, px, py)
            if new is None:
                continue
            killed: Iterable[int] = star
        else:
            new = answers[v]
            killed = around0[bounds[v] : bounds[v + 1]]
        for k in killed:
            alive[k] = False
            for c in range(3 * k, 3 * k + 3):
                u = corner[c]
                if u > v and not kept_fixed[u]:
                    s = changed.get(u)
                    if s is None:
                        s = changed[u] = set(around0[bounds[u] : bounds[u + 1]])
                        heapq.heappush(pending, u)
                    s.discard(k)
        # the new triangles, three corners each
        k = len(alive)
        count = len(new) // 3
        corner.extend(new)
        labels.extend([SIMPLIFIED] * count)
        alive.extend([True] * count)
        for c, u in enumerate(new):
            if u > v and not kept_fixed[u]:
                changed[u].add(k + c // 3)
    if len(alive) > m:
        tri_array = np.concatenate(
            [tri_array, np.array(corner[3 * m :], dtype=np.int64).reshape(-1, 3)]
        )
    return _compacted(xy, tri_array, labels, alive, protected, m)


def _compacted(points, triangles, labels, alive, protected, m):
    """The mesh of the ``alive`` triangles, without the points that no triangle uses.

    ``triangles`` (M', 3) the mesh's m triangles followed by the new ones,
    ``labels`` their kinds, ``alive`` (M',) which stay.  Returns (points,
    triangles, kinds, kept-points mask, touched): the kept points keep their
    order, the triangles too (so the new ones come last), and ``touched``
    marks the kept points whose star has changed (the corners of new
    triangles).
    """
    keep = np.flatnonzero(np.asarray(alive, dtype=bool))
    kept = triangles[keep]
    used = np.zeros(len(points), bool)
    used[kept.ravel()] = True
    used |= protected
    touched = np.zeros(len(points), bool)
    touched[kept[keep >= m].ravel()] = True
    new_index = np.cumsum(used) - 1
    return (
        points[used],
        new_index[kept].astype(np.int64),
        np.array([labels[k] for k in keep.tolist()], dtype=object),
        used,
        touched[used],
    )


def _solve_current(v, star, corner, px, py):
    """The new triangles for the star of ``v`` from its current triangles, or None.

    The plain sweep's step: the star's link (the directed edges opposite v,
    taken in the set's order) must chain into one cycle, which starts at the
    first edge's tail; then :func:`_triangulate_star`.
    """
    if not star or len(star) > MAX_STAR:
        return None
    link: dict[int, int] = {}
    for k in star:
        # the edge opposite v: (b, c), (c, a) or (a, b)
        a, b = corner[3 * k], corner[3 * k + 1]
        if a == v:
            link[b] = corner[3 * k + 2]
        elif b == v:
            link[corner[3 * k + 2]] = a
        else:
            link[a] = b
    # Only a point inside goes: a point on P's boundary has a link that is a
    # path (a head that no edge enters), and the sweep has always kept those
    # (its test for a path popped the head and then found no head), so the
    # meshes stay as they were.  With as many edges as triangles, no head
    # means that the edges' ends are their tails.
    if len(link) != len(star) or link.keys() != set(link.values()):
        return None
    start = next(iter(link))
    order = [start]
    while len(order) <= len(link):
        order.append(link[order[-1]])
    if order.pop() != start or len(set(order)) != len(order) or len(order) < 3:
        return None
    found = _triangulate_polygon([px[u] for u in order], [py[u] for u in order])
    if found is None:
        return None
    return tuple(order[c] for t in found for c in t)


def _initial_answers(xy, tri_array, skipped, by_point, first):
    """The plain sweep's answer for every star of the mesh as given, but the ``skipped`` points'.

    Returns ``answers`` (point -> the corners of its new triangles, three by
    three, for the points whose star can go) and ``scalar``, the points left
    to :func:`_solve_current`: those whose star holds a triangle with a
    repeated corner, and those of star sizes with fewer than :data:`_FEW`
    stars.  The links are chained with numpy, stars of one size together:
    link edges x -> y in ascending triangle order, the cycle starting at the x
    of the triangle that the plain sweep's set of triangles yields first.
    """
    n = len(xy)
    counts = np.diff(first)
    flagged = _in_degenerate(tri_array, n)
    # (a repeated corner counts twice in counts, once in the plain sweep's set)
    scalar = set(np.flatnonzero(flagged & ~skipped).tolist())
    candidate = ~skipped & ~flagged & (counts >= 3) & (counts <= MAX_STAR)
    tri_of = by_point // 3
    corner_of = by_point % 3
    answers: dict[int, tuple[int, ...]] = {}
    for d in range(3, MAX_STAR + 1):
        vs = np.flatnonzero(candidate & (counts == d))
        if len(vs) < _FEW:
            scalar.update(vs.tolist())
            continue
        slots = first[vs][:, None] + np.arange(d)[None, :]
        tk = tri_of[slots]
        good, slot, order = _link_cycles(tri_array, tk, corner_of[slots])
        # most stars lack two ears to cut, whichever corner they start at
        if d > 3:
            good[good] = _two_tips(xy[order[good]])
        vs, tk, slot, order = vs[good], tk[good], slot[good], order[good]
        if not len(vs):
            continue
        # start where the plain sweep starts: at the triangle its set yields first
        # (CPython's order; rows in chunks, few lists alive for the garbage collector)
        lead = np.empty(len(tk), dtype=np.int64)
        for c in range(0, len(tk), 1024):
            lead[c : c + 1024] = [next(iter(set(row))) for row in tk[c : c + 1024].tolist()]
        shift = (np.take_along_axis(tk, slot, axis=1) == lead[:, None]).argmax(axis=1)
        order = np.take_along_axis(order, (shift[:, None] + np.arange(d)) % d, axis=1)
        found, triangles = _solve_stars(xy[order])
        new = np.take_along_axis(order[found], triangles.reshape(len(found), 3 * (d - 2)), axis=1)
        for v, corners in zip(vs[found].tolist(), new.tolist(), strict=True):
            answers[v] = tuple(corners)
    return answers, scalar


def _link_cycles(tri_array, tk, pos):
    """The links of stars of d triangles each, chained into cycles, with numpy.

    ``tk`` (S, d) the triangles of each star (ascending), ``pos`` (S, d) the
    star's centre's place in each.  Returns ``good`` (S,), whether the link is
    one cycle through d distinct corners (the centre lies inside P and its star
    is a disk), ``slot`` (S, d), the link edges in cycle order from slot 0, and
    ``order`` (S, d), their tails: the link counter-clockwise around the
    centre.  Rows that are not ``good`` hold garbage.
    """
    d = tk.shape[1]
    # the link edge x -> y of triangle (centre, x, y)
    x = tri_array[tk, (pos + 1) % 3]
    y = tri_array[tk, (pos + 2) % 3]
    srt = np.sort(x, axis=1)
    good = (srt[:, 1:] != srt[:, :-1]).all(axis=1)  # as many link edges as triangles
    # next_slot[s, a]: the slot whose x is y[s, a]; every x must be some y (no head)
    meets = y[:, :, None] == x[:, None, :]
    good &= meets.any(axis=1).all(axis=1)
    next_slot = meets.argmax(axis=2)
    # walk the link from slot 0: one cycle through all d corners (back at the
    # start after d steps, none twice), whichever corner it starts at
    rows = np.arange(len(tk))
    slot = np.zeros((len(tk), d), dtype=np.intp)
    for step in range(1, d):
        slot[:, step] = next_slot[rows, slot[:, step - 1]]
    order = np.take_along_axis(x, slot, axis=1)
    srt = np.sort(order, axis=1)
    good &= (y[rows, slot[:, -1]] == order[:, 0]) & (srt[:, 1:] != srt[:, :-1]).all(axis=1)
    return good, slot, order


def _pair_sweep(points, triangles, kinds, protected, dirty=None):
    """Remove pairs of adjacent Steiner points inside P whose joint star can do without them.

    The joint star of the edge uv is the union of the stars of u and v: a
    polygon of deg(u) + deg(v) - 4 corners (the two links joined at the apexes
    p and q of the triangles on uv) holding u and v, with deg(u) + deg(v) - 2
    triangles.  When the polygon has a nonobtuse triangulation by diagonals
    (the programme of the single stars, :func:`_solve_stars`, on the same
    test), u and v go and so do four triangles; the polygon's boundary stays,
    so the mesh stays conforming.  Only pairs with an end in ``dirty`` are
    tried (the others have been tried on the same polygon already), and only
    polygons of at most :data:`MAX_PAIR` corners and no corner twice (a third
    common neighbour of u and v).

    All pairs are solved at once, polygons of one size together; then the
    pairs that can go are taken in the order of (u, v), each unless an earlier
    one has replaced a triangle of its joint star.  Returns (points,
    triangles, kinds, kept-points mask, dirty mask of the kept points: the
    corners of the replaced polygons, whose stars have changed).
    """
    xy = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(xy)
    tri_array = np.asarray(triangles).astype(np.int64, copy=False).reshape(-1, 3)
    candidate = ~np.asarray(protected, bool)
    rows = np.arange(len(tri_array))
    if dirty is None:
        dirty = np.ones(n, bool)
    elif not dirty.all():
        # a pair is tried when an end is dirty: only the stars of the dirty
        # points and of their neighbours are needed, the triangles around those
        near = np.zeros(n, bool)
        near[tri_array[dirty[tri_array].any(axis=1)].ravel()] = True
        candidate &= near
        rows = np.flatnonzero(candidate[tri_array].any(axis=1))
    sub = tri_array[rows]
    by_point, first = _corner_index(sub, n)
    # the pairs that can go, with the corners of their new triangles
    found_pairs: list[tuple[int, int]] = []
    new_corners: list[tuple[int, ...]] = []
    for u, v, corners in _pair_polygons(sub, by_point, first, candidate, dirty):
        found, new = _solve_polygons(xy, corners)
        found_pairs.extend(zip(u[found].tolist(), v[found].tolist(), strict=True))
        new_corners.extend(new)
    order = sorted(range(len(found_pairs)), key=found_pairs.__getitem__)
    tri_of = rows[by_point // 3].tolist()
    bounds = first.tolist()
    alive = np.ones(len(tri_array), dtype=bool)
    added: list[int] = []
    for f in order:
        a, b = found_pairs[f]
        star = tri_of[bounds[a] : bounds[a + 1]] + tri_of[bounds[b] : bounds[b + 1]]
        if not alive[star].all():
            continue  # an earlier pair has changed the joint star
        alive[star] = False
        added.extend(new_corners[f])
    m = len(tri_array)
    count = len(added) // 3
    tri_array = np.concatenate([tri_array, np.array(added, dtype=np.int64).reshape(-1, 3)])
    labels = list(kinds) + [SIMPLIFIED] * count
    alive = np.concatenate([alive, np.ones(count, dtype=bool)])
    return _compacted(xy, tri_array, labels, alive, protected, m)


def _pair_polygons(tri_array, by_point, first, candidate, dirty):
    """The joint stars' polygons of the pairs :func:`_pair_sweep` tries.

    Pairs of ``candidate`` points, whose triangles are all in ``tri_array``
    (``by_point`` and ``first`` index them by corner), one of them ``dirty``.

    A list, per polygon size d ascending, of the pairs' ends ``u``, ``v``
    (P,) and their polygons' corners (P, d).  The polygon of uv, u < v, is
    u's link from q (after v) round to p (before v), then v's link from after
    p to before q: counter-clockwise, as the links are.
    """
    n = len(first) - 1
    counts = np.diff(first)
    flagged = _in_degenerate(tri_array, n)
    candidate = candidate & ~flagged & (counts >= 3) & (counts <= MAX_STAR)
    # the links of the candidates, counter-clockwise, padded with -1; deg 0 when not a cycle
    deg = np.zeros(n, dtype=np.intp)
    link = np.full((n, MAX_STAR), -1, dtype=np.intp)
    tri_of, corner_of = by_point // 3, by_point % 3
    for d in range(3, MAX_STAR + 1):
        vs = np.flatnonzero(candidate & (counts == d))
        if len(vs):
            slots = first[vs][:, None] + np.arange(d)[None, :]
            good, _, order = _link_cycles(tri_array, tri_of[slots], corner_of[slots])
            link[vs[good], :d] = order[good]
            deg[vs[good]] = d
    # the pairs: edges uv, u < v, of two candidates, at least one dirty
    u, t = np.nonzero(link >= 0)
    v = link[u, t]
    use = (v > u) & (deg[v] > 0) & (dirty[u] | dirty[v])
    u, t, v = u[use], t[use], v[use]
    du, dv = deg[u], deg[v]
    size = du + dv - 4
    use = (size >= 3) & (size <= MAX_PAIR)
    u, t, v, du, dv, size = u[use], t[use], v[use], du[use], dv[use], size[use]
    i = (link[v] == u[:, None]).argmax(axis=1)  # u's place in v's link
    # the two links meet at p and q, the apexes of the triangles on uv (so in
    # any mesh of counter-clockwise triangles whose edges have two sides)
    q, p = link[u, (t + 1) % du], link[u, (t - 1) % du]
    use = (link[v, (i + 1) % dv] == p) & (link[v, (i - 1) % dv] == q)
    u, t, v, i, du, dv, size = u[use], t[use], v[use], i[use], du[use], dv[use], size[use]
    groups = []
    for d in range(3, MAX_PAIR + 1):
        sel = np.flatnonzero(size == d)
        if not len(sel):
            continue
        s = np.arange(d)[None, :]
        a, b, ta, ib = u[sel, None], v[sel, None], t[sel, None], i[sel, None]
        da, db = du[sel, None], dv[sel, None]
        corners = np.where(
            s < da - 1, link[a, (ta + 1 + s) % da], link[b, (ib + 2 + s - (da - 1)) % db]
        )
        # a corner twice: u and v have a third common neighbour, the union is no disk
        srt = np.sort(corners, axis=1)
        simple = (srt[:, 1:] != srt[:, :-1]).all(axis=1)
        groups.append((u[sel][simple], v[sel][simple], corners[simple]))
    return groups


def _solve_polygons(xy, corners):
    """Which polygons (P, d) of point indices have a nonobtuse triangulation, and its triangles.

    Returns the indices of those that do and, for each, the point indices of
    its triangles three by three: :func:`_solve_stars` for many polygons,
    :func:`_triangulate_polygon` one by one for fewer than :data:`_FEW` (the
    same answers).
    """
    d = corners.shape[1]
    if d > 3:
        live = np.flatnonzero(_two_tips(xy[corners]))
    else:
        live = np.arange(len(corners))
    if len(live) < _FEW:
        found, new = [], []
        for p, row in zip(live.tolist(), corners[live].tolist(), strict=True):
            tris = _triangulate_polygon(xy[row, 0].tolist(), xy[row, 1].tolist())
            if tris is not None:
                found.append(p)
                new.append(tuple(row[c] for t in tris for c in t))
        return np.array(found, dtype=np.intp), new
    found, triangles = _solve_stars(xy[corners[live]])
    rows = corners[live[found]]
    new = np.take_along_axis(rows, triangles.reshape(len(found), 3 * (d - 2)), axis=1)
    return live[found], [tuple(r) for r in new.tolist()]


def _boundary_sweep(points, triangles, kinds, protected, only=None):
    """Remove Steiner points on P's boundary whose fan retriangulates without them.

    Such a point v lies inside an input edge (input vertices are protected),
    and so do its two neighbours a and b along the boundary; its star is a
    fan whose link is a path from a to b.  The polygon of that path, closed
    by the boundary segment from b to a, is triangulated by
    :func:`_triangulate_star`; the mesh loses v and one triangle, and the
    boundary keeps tiling the input edge.  Returns (points, triangles, kinds,
    kept-points mask, touched mask of the kept points).

    With ``only`` (a mask of points), the others are skipped unless a removal
    touches them: when the others' fans are those an earlier sweep failed on,
    the result is the same as without.
    """
    pts = np.asarray(points, dtype=np.float64)
    tri_array = np.asarray(triangles).astype(np.int64, copy=False).reshape(-1, 3)
    m = len(tri_array)
    tris = tri_array.tolist()
    labels = list(kinds)
    alive = [True] * len(tris)
    # Only points on a boundary edge (one no other triangle has reversed) can
    # have a fan, and a removal makes no new one: the others are skipped.
    fans = _on_boundary(tri_array, len(pts)) & ~np.asarray(protected, bool)
    around: list[list[int]] = [[] for _ in range(len(pts))]
    for k in np.flatnonzero(fans[tri_array].any(axis=1)).tolist():
        for v in tris[k]:
            around[v].append(k)
    pending = np.flatnonzero(fans if only is None else fans & only).tolist()  # a heap
    answers = _fan_answers(pts, tri_array, pending)
    queued = np.zeros(len(pts), bool)
    queued[pending] = True
    can_fan, queued_list = fans.tolist(), queued.tolist()
    changed = [False] * len(pts)  # whose fan a removal has changed
    px, py = pts[:, 0].tolist(), pts[:, 1].tolist()
    while pending:
        v = heapq.heappop(pending)
        if not changed[v] and v in answers:
            new = answers[v]
            if new is None:
                continue
            star = around[v]
        else:
            star = [k for k in around[v] if alive[k]]
            new = _solve_fan(v, star, tris, px, py)
            if new is None:
                continue
        for k in star:
            alive[k] = False
        for c in range(0, len(new), 3):
            t = new[c : c + 3]
            tris.append(t)
            labels.append(SIMPLIFIED)
            alive.append(True)
            for u in t:
                around[u].append(len(tris) - 1)
                changed[u] = True
                if u > v and can_fan[u] and not queued_list[u]:
                    queued_list[u] = True
                    heapq.heappush(pending, u)
    tri_array = np.concatenate([tri_array, np.array(tris[m:], dtype=np.int64).reshape(-1, 3)])
    return _compacted(pts, tri_array, labels, alive, np.asarray(protected, bool), m)


def _solve_fan(v, star, tris, px, py):
    """The new triangles for the fan ``star`` of ``v`` on P's boundary, or None.

    The link must be one path (a single head, d + 1 distinct corners for d
    triangles) whose ends a and b hold v between them on a line; then
    :func:`_triangulate_polygon` of the path.  The corners of the new
    triangles, three by three.
    """
    if not star or len(star) >= MAX_STAR:
        return None
    link: dict[int, int] = {}
    for k in star:
        a, b, c = tris[k]
        x, y = (b, c) if a == v else (c, a) if b == v else (a, b)
        link[x] = y
    if len(link) != len(star):
        return None
    heads = set(link) - set(link.values())
    if len(heads) != 1:
        return None  # inside the region (a cycle), or not a manifold star
    order = [heads.pop()]
    while order[-1] in link and len(order) <= len(link):
        order.append(link[order[-1]])
    if len(order) != len(link) + 1 or len(set(order)) != len(order):
        return None
    a, b = order[0], order[-1]
    abx, aby = px[b] - px[a], py[b] - py[a]
    span = abx * abx + aby * aby
    # a sanity check only: v lies on the input edge between a and b by
    # construction (a point off it would be a corner, an input vertex)
    wx, wy = px[v] - px[a], py[v] - py[a]
    if abs(abx * wy - aby * wx) > 1e-12 * span or not 0 < abx * wx + aby * wy < span:
        return None
    found = _triangulate_polygon([px[u] for u in order], [py[u] for u in order])
    if found is None:
        return None
    return tuple(order[c] for t in found for c in t)


def _fan_answers(xy, tri_array, visit):
    """:func:`_solve_fan` for the fans of the points ``visit`` in the mesh as given.

    Point -> the corners of its new triangles or None, for fans of two
    triangles or more, of the sizes with :data:`_FEW` fans or more (the
    others are left out, for :func:`_solve_fan`).  The links are chained into
    paths with numpy, fans of one size together, and the polygons solved with
    :func:`_solve_stars`: the same tests on the same doubles as one by one.
    """
    n = len(xy)
    todo = np.zeros(n, bool)
    todo[visit] = True
    todo &= ~_in_degenerate(tri_array, n)
    rows = np.flatnonzero(todo[tri_array].any(axis=1))
    sub = tri_array[rows]
    by_point, first = _corner_index(sub, n)
    counts = np.diff(first)
    answers: dict[int, tuple[int, ...] | None] = {}
    for d in range(2, MAX_STAR):
        vs = np.flatnonzero(todo & (counts == d))
        if len(vs) < _FEW:
            continue
        slots = first[vs][:, None] + np.arange(d)[None, :]
        tk, pos = by_point[slots] // 3, by_point[slots] % 3
        x = sub[tk, (pos + 1) % 3]
        y = sub[tk, (pos + 2) % 3]
        srt = np.sort(x, axis=1)
        good = (srt[:, 1:] != srt[:, :-1]).all(axis=1)  # as many link edges as triangles
        meets = y[:, :, None] == x[:, None, :]  # meets[s, a, b]: edge a leads to edge b
        heads = ~meets.any(axis=1)
        good &= heads.sum(axis=1) == 1
        # the path from the head: d edges, then an end that starts none
        row = np.arange(len(vs))
        slot = np.zeros((len(vs), d), dtype=np.intp)
        slot[:, 0] = heads.argmax(axis=1)
        next_slot = meets.argmax(axis=2)
        for step in range(1, d):
            good &= meets[row, slot[:, step - 1]].any(axis=1)
            slot[:, step] = next_slot[row, slot[:, step - 1]]
        order = np.concatenate(
            [np.take_along_axis(x, slot, axis=1), y[row, slot[:, -1]][:, None]], axis=1
        )
        srt = np.sort(order, axis=1)
        good &= (srt[:, 1:] != srt[:, :-1]).all(axis=1)
        # the sanity check of _solve_fan: v between a and b on a line
        a, b = xy[order[:, 0]], xy[order[:, -1]]
        abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
        wx, wy = xy[vs, 0] - a[:, 0], xy[vs, 1] - a[:, 1]
        span = abx * abx + aby * aby
        along = abx * wx + aby * wy
        good &= ~(np.abs(abx * wy - aby * wx) > 1e-12 * span) & (0 < along) & (along < span)
        vs, order = vs[good], order[good]
        answers.update(dict.fromkeys(vs.tolist()))
        found, triangles = _solve_stars(xy[order])
        new = np.take_along_axis(order[found], triangles.reshape(len(found), 3 * (d - 1)), axis=1)
        for v, corners in zip(vs[found].tolist(), new.tolist(), strict=True):
            answers[v] = tuple(corners)
    return answers


def _on_boundary(tri_array, n):
    """(n,) whether each point is an end of a boundary edge of the mesh.

    A boundary edge is a directed edge of a triangle that no triangle has the
    other way round.
    """
    tails = tri_array.ravel()
    heads = tri_array[:, [1, 2, 0]].ravel()
    edges = np.sort(tails * n + heads)
    back = heads * n + tails
    lone = edges[np.minimum(np.searchsorted(edges, back), len(edges) - 1)] != back
    out = np.zeros(n, bool)
    out[tails[lone]] = True
    out[heads[lone]] = True
    return out
