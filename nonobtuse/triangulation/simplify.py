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
#: rows (stars, polygons) that one block of numpy work takes: its arrays stay
#: in the processor's cache (the work on a million rows at once is 2-3 times
#: slower, memory-bound)
_BLOCK = 1 << 14


#: a reduction over a last axis at most this long runs column by column (:func:`_across`)
_NARROW = 16


def _across(ufunc, a):
    """``ufunc.reduce(a, axis=-1)`` for an exact ``ufunc`` (or, and, maximum, minimum).

    Column by column where the last axis is short: numpy reduces a short
    contiguous axis one row at a time, 3 to 5 times slower than the same
    operations over columns.  The values are the same (each step is exact;
    a maximum or minimum of +0 and -0 may come out with either sign, so the
    floating-point ones are only used where the sign of a zero decides
    nothing: on absolute values, and on the search's scores).
    """
    w = a.shape[-1]
    if w < 2 or w > _NARROW or a.size < 48 * w * w:
        # (and on few rows, where a call's fixed cost dominates: about 50 w rows)
        return ufunc.reduce(a, axis=-1)
    out = ufunc(a[..., 0], a[..., 1])
    for j in range(2, w):
        ufunc(out, a[..., j], out=out)
    return out


def _count(marked):
    """``marked.sum(axis=-1)`` of a boolean array, column by column (as :func:`_across`)."""
    w = marked.shape[-1]
    if w > _NARROW or marked.size < 48 * w * w:
        return marked.sum(axis=-1)
    out = np.zeros(marked.shape[:-1], dtype=np.intp)
    for j in range(w):
        out += marked[..., j]
    return out


def _coords(xy, index):
    """``xy[index]``, the rows of the (N, 2) coordinates: with ``np.take``, several times faster."""
    return xy.take(index, axis=0)


def _largest(x, y):
    """(S,) the largest absolute coordinate of each row of x, y (S, d)."""
    return np.maximum(_across(np.maximum, np.abs(x)), _across(np.maximum, np.abs(y)))


def _by_blocks(fn, *arrays):
    """``fn(*arrays)`` on blocks of :data:`_BLOCK` rows, joined; each row's result is its own."""
    n = len(arrays[0])
    if n <= _BLOCK:
        return fn(*arrays)
    parts = [fn(*(a[s : s + _BLOCK] for a in arrays)) for s in range(0, n, _BLOCK)]
    if isinstance(parts[0], tuple):
        return tuple(np.concatenate(p) for p in zip(*parts, strict=True))
    return np.concatenate(parts)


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
    formula written out.  Cheap necessary conditions first, each an exact
    consequence of the programme's own test, so they only spare it the
    polygons it would reject: two tips and two ears not side by side
    (:func:`_apart`), and for every side of the polygon an apex that makes
    it a counter-clockwise triangle that is not obtuse (each side is a side
    of one triangle of any triangulation).  Cost: O(d) for most stars, O(d^4)
    at worst.
    """
    d = len(xs)
    if d > 3:
        tips = _tips(xs, ys)
        if not _apart(tips, d):
            return None
    shapes: dict[tuple[int, int, int], bool] = {}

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

    if d > 3:
        ears = _gon(d).ears
        if not _apart([e for e in tips if shapely(*ears[e])], d):
            return None
        for side in _gon(d).sides:
            if not any(shapely(*t) for t in side):
                return None
    nxt = [(q + 1) % d for q in range(d)]
    crossing: dict[tuple[int, int], bool] = {}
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
    and ``ear_rows`` its row in ``tri``; ``steps`` per diagonal length the diagonals (i, j),
    their apexes k and the rows of the triangles (i, k, j); ``sides`` per side
    (e, e + 1) of the polygon its triangles with the other corners, each ascending;
    ``step_corners`` per step the corners i, k, j of its triangles, flat (rows of
    ``steps``' (diagonals, apexes) tables one after the other).
    """

    tri: np.ndarray
    others: np.ndarray
    ears: list[tuple[int, int, int]]
    ear_rows: np.ndarray
    steps: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
    sides: list[list[tuple[int, ...]]]
    step_corners: list[tuple[np.ndarray, np.ndarray, np.ndarray]]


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
    steps = []
    for length in range(2, d):
        i = np.arange(d - length)[:, None]
        k = i + np.arange(1, length)[None, :]
        steps.append((i[:, 0], k, i[:, 0] + length, row[i, k, i + length]))
    sides = [
        [tuple(sorted((e, (e + 1) % d, k))) for k in range(d) if (k - e) % d > 1] for e in range(d)
    ]
    ear_rows = row[tuple(np.array(ears).T)]
    step_corners = [tuple(tri[r.reshape(-1), c] for c in range(3)) for _, _, _, r in steps]
    return _Gon(tri, others, ears, ear_rows, steps, sides, step_corners)


def _solve_stars(corners, ears=True):
    """:func:`_triangulate_star` for many polygons of the same size at once.

    ``corners`` is (S, d, 2).  Returns ``found``, the (F,) indices of the
    polygons that have a triangulation, and ``triangles`` (F, d - 2, 3), theirs,
    as :func:`_triangulate_star` finds and lists them.  Every test is the same
    floating-point expression as there, evaluated by numpy on the same
    doubles, so it takes the same decisions (see :func:`_shapely` for the
    angles).

    Most stars cannot go, so the cheap necessary conditions come first: two
    ears at corners not side by side that are counter-clockwise and not
    obtuse (:func:`_apart`), then the programme run with these two tests only
    (:func:`_feasible`); the corners inside triangles and the crossings, from
    a table of d**3 orientations a star, are looked at only for the stars
    that pass.  Chunks of stars bound the memory.  ``ears=False`` leaves the
    ears out, for polygons that have two tips not side by side already
    (:func:`_two_tips`): on those the test of the ears keeps 80 to 100 %, and
    costs more than :func:`_feasible` spends on the few it drops (which
    :func:`_feasible` rejects too: the ears of a triangulation it finds pass).
    """
    n_stars, d = corners.shape[0], corners.shape[1]
    chunk = max(1, _CHUNK // d**3)
    if n_stars > chunk:
        starts = range(0, n_stars, chunk)
        parts = [_solve_stars(corners[s : s + chunk], ears) for s in starts]
        return (
            np.concatenate([found + s for (found, _), s in zip(parts, starts, strict=True)]),
            np.concatenate([triangles for _, triangles in parts]),
        )
    gon = _gon(d)
    x, y = corners[:, :, 0], corners[:, :, 1]
    live = np.arange(n_stars)
    if d > 3 and ears:
        live = live[_two_apart(_shapely(x, y, gon.tri[gon.ear_rows]))]
    if len(live):
        live = live[_feasible(x.take(live, axis=0), y.take(live, axis=0))]
    if not len(live):
        return live, np.zeros((0, d - 2, 3), dtype=np.intp)
    x, y = x.take(live, axis=0), y.take(live, axis=0)
    ok = _shapely(x, y, gon.tri) & _clear_of_star(corners.take(live, axis=0))
    feasible, apex = _programme(ok, d)
    return live[feasible], _unfold(apex[feasible], d)


def _feasible(x, y):
    """(S,) whether the programme with the test :func:`_shapely` alone finds a triangulation.

    Polygons x, y (S, d).  The programme by diagonals, shortest first, asks
    for the test of the triangle (i, k, j) only where (i, k) and (k, j) are
    feasible: of a polygon that has no triangulation (most) few triangles
    are looked at.
    """
    n_stars, d = x.shape
    gon = _gon(d)
    size = _largest(x, y)
    # the tables flat ((S, d * d), corners (S * d)), read and written with np.take and
    # flat indices: the same entries as feasible[:, i, j], x[s, t], several times faster
    feasible = np.zeros((n_stars, d * d), dtype=bool)
    idx = np.arange(d - 1)
    feasible[:, idx * d + idx + 1] = True
    xf, yf = x.ravel(), y.ravel()
    for (i, k, j, _), corners in zip(gon.steps, gon.step_corners, strict=True):
        cand = feasible.take(i[:, None] * d + k, axis=1)
        cand &= feasible.take(k * d + j[:, None], axis=1)
        flat = cand.reshape(-1)
        at = np.flatnonzero(flat)
        if len(at):
            m = cand.shape[1] * cand.shape[2]
            s = at // m
            rest = at - s * m
            ti, tk, tj = (s * d + c.take(rest) for c in corners)
            flat[at] = _shapely_of(
                xf.take(ti),
                yf.take(ti),
                xf.take(tk),
                yf.take(tk),
                xf.take(tj),
                yf.take(tj),
                size.take(s),
            )
        feasible[:, i * d + j] = _across(np.logical_or, cand)
    return feasible[:, d - 1]


def _programme(allowed, d):
    """The dynamic programme over diagonals, for many stars at once.

    ``allowed`` (S, T) per triangle of ``_gon(d).tri``.  The diagonal (i, j)
    is feasible when some apex k has an allowed triangle (i, k, j) and
    feasible sides; ``apex[i, j]`` is the first such k.  Returns whether
    (0, d - 1) is feasible (S,), and ``apex`` (S, d, d).
    """
    n_stars = len(allowed)
    # flat tables, as in _feasible
    feasible = np.zeros((n_stars, d * d), dtype=bool)
    apex = np.zeros((n_stars, d * d), dtype=np.intp)
    idx = np.arange(d - 1)
    feasible[:, idx * d + idx + 1] = True
    for i, k, j, row in _gon(d).steps:
        cand = allowed.take(row, axis=1)
        cand &= feasible.take(i[:, None] * d + k, axis=1)
        cand &= feasible.take(k * d + j[:, None], axis=1)
        feasible[:, i * d + j] = _across(np.logical_or, cand)
        apex[:, i * d + j] = cand.argmax(axis=2) + i + 1
    return feasible[:, d - 1], apex.reshape(n_stars, d, d)


def _unfold(apex, d):
    """(S, d - 2, 3) the triangles (i, k, j) of each star, listed as :func:`_triangulate_star` does.

    That order is the post-order of the tree of diagonals: (i, j) lists the
    triangles of (i, k), then of (k, j), then (i, k, j), k = ``apex[i, j]``.
    So the triangles of (i, j) (j - i - 1 of them, (i, k, j) the last) come
    right after those whose largest corner is i or less (the others are in
    the subtree of (i, j), an ancestor, or right of j): (i, k, j) is at
    place j - i - 2 + #{tree triangles (a, b, c): c <= i}.  The tree's
    diagonals are found from (0, d - 1) down, longest first, all stars at
    once; then every triangle goes to its place.  A few stars are walked one
    by one (:func:`_walk`, numpy's fixed costs).
    """
    n_stars = len(apex)
    if n_stars < _FEW:
        out = np.empty((n_stars, d - 2, 3), dtype=np.intp)
        for s, table in enumerate(apex.tolist()):
            out[s] = _walk(table, 0, d - 1)
        return out
    tree = np.zeros((n_stars, d, d), dtype=bool)
    tree[:, 0, d - 1] = True
    for length in range(d - 1, 2, -1):
        i = np.arange(d - length)
        j = i + length
        s, c = np.nonzero(tree[:, i, j])
        ii, jj = i[c], j[c]
        kk = apex[s, ii, jj]
        tree[s, ii, kk] = True
        tree[s, kk, jj] = True
    # the diagonals with a triangle (j - i >= 2): the sides (j = i + 1) have none
    idx = np.arange(d)
    tree &= (idx[None, :] - idx[:, None] >= 2)[None, :, :]
    before = np.cumsum(tree.sum(axis=1), axis=1)  # [s, x]: tree triangles with c <= x
    s, ii, jj = np.nonzero(tree)
    kk = apex[s, ii, jj]
    out = np.empty((n_stars, d - 2, 3), dtype=np.intp)
    out[s, jj - ii - 2 + before[s, ii]] = np.stack([ii, kk, jj], axis=1)
    return out


def _walk(apex, i, j):
    """The triangles of the diagonal (i, j) by the table ``apex`` (lists), as :func:`_unfold`."""
    if j == i + 1:
        return []
    k = apex[i][j]
    return _walk(apex, i, k) + _walk(apex, k, j) + [(i, k, j)]


def _two_tips(corners):
    """(S,) whether polygons (S, d, 2) have two :func:`_tips` not side by side, with numpy."""
    return _by_blocks(_two_tips_block, corners)


def _two_tips_block(corners):
    """:func:`_two_tips` of a block, from each edge computed once.

    At corner e the vector to the next corner is the edge e (x[e + 1] - x[e])
    and the one to the previous is minus the edge e - 1, exactly (IEEE
    subtraction is antisymmetric), so :func:`_tips`'s minus dot product,
    absolute cross and squared lengths are those of the edges e - 1 and e,
    bit for bit.
    """
    x, y = corners[:, :, 0], corners[:, :, 1]
    ex = np.diff(x, axis=1, append=x[:, :1])  # the edges e -> e + 1
    ey = np.diff(y, axis=1, append=y[:, :1])
    px = np.concatenate([ex[:, -1:], ex[:, :-1]], axis=1)  # the edges e - 1 -> e
    py = np.concatenate([ey[:, -1:], ey[:, :-1]], axis=1)
    size = _largest(x, y)[:, None]
    dot = px * ex
    dot += py * ey
    cross = px * ey
    cross -= py * ex
    np.abs(cross, out=cross)
    cross *= 2e-3
    blunt = dot > cross
    length = ex * ex
    length += ey * ey
    shortest = np.minimum(length, np.concatenate([length[:, -1:], length[:, :-1]], axis=1))
    shortest *= 1e20
    blunt &= size * size < shortest
    return _two_apart(~blunt)


def _two_apart(marked):
    """(S,) whether rows (S, d) of a d-gon's corners, d > 3, mark two not side by side.

    :func:`_apart` with numpy: three marks, or two at least two sides apart.
    """
    d = marked.shape[1]
    count = _count(marked)
    gap = d - 1 - marked[:, ::-1].argmax(axis=1) - marked.argmax(axis=1)  # last one - first one
    return (count > 2) | ((count == 2) & (gap != 1) & (gap != d - 1))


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
        ok &= ~_across(np.logical_or, left[:, ii, kk, q] & left[:, kk, jj, q] & left[:, jj, ii, q])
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
    positive, and not :func:`_obtuse` (:func:`_shapely_of`).
    """
    i, k, j = tri[:, 0], tri[:, 1], tri[:, 2]
    size = _largest(x, y)[:, None]
    x, y = np.ascontiguousarray(x), np.ascontiguousarray(y)
    columns = [t.take(c, axis=1) for c in (i, k, j) for t in (x, y)]
    return _shapely_of(*columns, size)


def _shapely_of(ax, ay, bx, by, cx, cy, size):
    """Whether the triangles abc (arrays of a shape) are CCW and not obtuse, with numpy.

    ``size`` is the largest coordinate of each triangle's polygon.  The dot
    products and crosses are those of :func:`~.common.angle_at` bit for bit
    (``c - a`` is exactly ``-(a - c)``), so the clear cases are decided alike
    (the polygon's largest coordinate bounds the triangle's).  Of the others
    (near-right triangles) numpy's ``arctan2`` and square roots, which may
    differ from ``math``'s in the last bits, settle those whose largest angle
    is far (1e-13 and more, against errors near 1e-15) from the threshold;
    the rest go to :func:`~.common.max_angle` and
    :func:`~.common.rounding_slack`.  Each triangle's answer is its own, so
    any selection of triangles gets the same answers.
    """
    abx, aby, bcx, bcy, cax, cay = bx - ax, by - ay, cx - bx, cy - by, ax - cx, ay - cy
    # the orientation abx (cy - ay) - aby (cx - ax) is, exactly (cy - ay = -cay: IEEE
    # subtraction is antisymmetric), aby cax - abx cay, which is also the cross at a
    orient = aby * cax
    orient -= abx * cay
    ok = orient > 0
    # minus the dot products at a, b and c, and the crosses there up to sign
    minus = [cax * abx, abx * bcx, bcx * cax]
    minus[0] += cay * aby
    minus[1] += aby * bcy
    minus[2] += bcy * cay
    cross = [np.abs(orient, out=orient), abx * bcy, bcx * cay]
    cross[1] -= aby * bcx
    cross[2] -= bcy * cax
    np.abs(cross[1], out=cross[1])
    np.abs(cross[2], out=cross[2])
    rest = minus[0] < 0
    rest &= minus[1] < 0
    rest &= minus[2] < 0
    np.logical_not(rest, out=rest)
    rest &= ok
    ab, bc, ca = abx * abx, bcx * bcx, cax * cax
    ab += aby * aby
    bc += bcy * bcy
    ca += cay * cay
    shortest = np.minimum(ab, bc, out=ab)
    np.minimum(shortest, ca, out=shortest)
    blunt = np.zeros(rest.shape, dtype=bool)
    for m, c in zip(minus, cross, strict=True):
        blunt |= m > 2e-3 * c
    blunt &= size * size < 1e20 * shortest
    ok &= ~(rest & blunt)
    at = np.nonzero(rest & ~blunt)
    if not len(at[0]):
        return ok
    largest = np.max([np.arctan2(c[at], -m[at]) for m, c in zip(minus, cross, strict=True)], 0)
    corners = np.stack([v[at] for v in (ax, ay, bx, by, cx, cy)], axis=1)
    size = np.abs(corners).max(axis=1)
    slack = 1e-12 + 16 * 2.220446049250313e-16 * size / np.maximum(np.sqrt(shortest[at]), 1e-300)
    slack = np.minimum(slack, SLACK_CAP)
    margin = 1e-13 * (1.0 + slack)
    bad = largest > HALF_PI + slack + margin
    ok[tuple(a[bad] for a in at)] = False
    near = np.flatnonzero(~bad & ~(largest < HALF_PI + slack - margin))
    for m, (pax, pay, pbx, pby, pcx, pcy) in zip(
        near.tolist(), corners[near].tolist(), strict=True
    ):
        abc = ((pax, pay), (pbx, pby), (pcx, pcy))
        ok[tuple(a[m] for a in at)] = not max_angle(abc) > HALF_PI + _slack(abc)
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

    The passes share one :class:`_Mesh` (arrays, compacted only where the
    sweep needs the plain numbering), so a pass costs what it visits.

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
    mesh = _Mesh(points, triangles, kinds, protected)
    # per kind of pass, the points whose stars have changed since its last
    # pass began: the others it would find as it left them
    fresh = {name: np.ones(mesh.n, bool) for name in ("sweep", "boundary", "pairs")}

    def run(name, sweep, restrict=True):
        # one pass of ``sweep``; the number of triangles it removed
        before = mesh.n_alive
        touched = sweep(mesh, fresh[name] if restrict else None)
        for key, mask in fresh.items():
            fresh[key] = mask | touched
        fresh[name] = touched
        return before - mesh.n_alive

    for _ in range(passes):
        if not run("sweep", _sweep_pass, restrict=False):
            break
    # then the points on P's boundary, and once more inside (their
    # neighbours' stars have changed)
    if run("boundary", _boundary_pass, restrict=False):
        run("sweep", _sweep_pass, restrict=False)
    for _ in range(PAIR_PASSES if pairs else 0):
        # pairs until none goes (each round tries the pairs with a changed
        # star), then the points their new triangles free, one by one
        gone = 0
        while removed := run("pairs", _pair_pass):
            gone += removed
        if not gone:
            break
        run("boundary", _boundary_pass)
        run("sweep", _sweep_pass)
    return mesh.compacted()[:3]


# --------------------------------------------------------------------------
# The mesh between passes
# --------------------------------------------------------------------------


class _Mesh:
    """The mesh that the passes of :func:`simplify` share, in numpy arrays.

    Triangles are rows of ``tri`` (rows from ``size`` on are room to grow):
    a pass marks the ones it replaces dead in ``alive`` and appends the new
    ones, labelled by integer codes (``codes``, ``names``).  Points keep
    their indices to the end and triangles their order, so dropping the dead
    rows gives the numbering of a mesh compacted after every pass.  Only the
    sweep depends on that numbering (its sets of triangle indices, built the
    plain sweep's way, pick where a star's link starts), so the mesh is
    compacted before a sweep and at the end, and the other passes cost what
    they visit, not the size of the mesh.

    A point's triangles are found through the corner index
    (:func:`_corner_index`) of the rows below ``base``, built when the mesh
    is compacted, and the one of the rows appended since, built when asked
    for after an append; dead rows are filtered out.  The mesh also keeps
    which points are on a boundary edge (computed once, then for the points
    whose stars change) and what the sweeps found about the stars that
    stay as they are (:class:`_Verdicts`).
    """

    def __init__(self, points, triangles, kinds, protected):
        self.xy = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
        self.n = len(self.xy)
        self.fixed = np.array(protected, dtype=bool).reshape(self.n)
        self.tri = np.asarray(triangles).astype(np.int64).reshape(-1, 3)
        self.size = len(self.tri)
        self.alive = np.ones(self.size, dtype=bool)
        self.n_alive = self.size
        self.codes, self.names = _kind_codes(kinds, self.size)
        self.simplified = self.names.index(SIMPLIFIED)
        self.base = self.size
        self.by_point, self.first = _corner_index(self.tri, self.n)
        self._recent: tuple[int, np.ndarray, np.ndarray] | None = None
        self.verdicts = _Verdicts(self.n)
        self._boundary: np.ndarray | None = None
        self._stale = np.zeros(0, dtype=bool)  # whose boundary flag is out of date
        # the coordinates and protection as Python lists, for the passes'
        # scalar code (the points never change)
        self.px, self.py = self.xy[:, 0].tolist(), self.xy[:, 1].tolist()
        self.fixed_list = self.fixed.tolist()

    def compact(self):
        """Drop the dead rows (the others keep their order) and index the corners anew.

        (A sort of the corners by point: they come nearly sorted, which the
        stable sort's runs make cheaper than merging the two indexes.)
        """
        if self.base == self.size and self.n_alive == self.size:
            return
        keep = np.flatnonzero(self.alive[: self.size])
        self.tri, self.codes = self.tri[keep], self.codes[keep]
        self.size = self.base = self.n_alive = len(keep)
        self.alive = np.ones(self.size, dtype=bool)
        self.by_point, self.first = _corner_index(self.tri, self.n)
        self._recent = None

    def replace(self, killed, added, removed):
        """End a pass: kill the rows ``killed``, append ``added`` (corners, three by three).

        ``killed`` may hold rows appended now (numbered from ``size`` on, in
        order), ``removed`` are the points that have lost all their
        triangles.  Returns the touched points (N,): the corners of the new
        triangles that stay, the points whose stars have changed.
        """
        start, count = self.size, len(added) // 3
        if start + count > len(self.tri):
            room = max(start + count, len(self.tri) + len(self.tri) // 2)
            self.tri = np.resize(self.tri, (room, 3))
            self.alive = np.resize(self.alive, room)
            self.codes = np.resize(self.codes, room)
        self.tri[start : start + count] = np.array(added, dtype=np.int64).reshape(-1, 3)
        self.alive[start : start + count] = True
        self.codes[start : start + count] = self.simplified
        self.size += count
        killed = _distinct(np.asarray(killed, dtype=np.intp))
        self.n_alive += count - int(self.alive[killed].sum())
        self.alive[killed] = False
        rows = start + np.flatnonzero(self.alive[start : self.size])
        touched = np.zeros(self.n, dtype=bool)
        touched[self.tri[rows].ravel()] = True
        self.verdicts.forget(touched)
        if self._boundary is not None:
            self._boundary[np.asarray(removed, dtype=np.intp)] = False
            self._stale |= touched
        return touched

    def _recent_index(self):
        # the corner index of the rows appended since the last compaction
        if self._recent is None or self._recent[0] != self.size:
            by_point, first = _corner_index(self.tri[self.base : self.size], self.n)
            self._recent = (self.size, by_point, first)
        return self._recent[1], self._recent[2]

    def stars(self, points):
        """The alive triangles around ``points`` (ascending): (owner, row) pairs by owner, row.

        A triangle with a repeated corner is listed twice there, as in
        :func:`_corner_index`.
        """
        parts = [(self.by_point, self.first, 0)]
        if self.size > self.base:
            parts.append((*self._recent_index(), self.base))
        owners, rows = [], []
        for by_point, first, offset in parts:
            lo = first[points]
            count = first[points + 1] - lo
            ends = np.cumsum(count)
            slots = np.arange(ends[-1] if len(ends) else 0) + np.repeat(lo - ends + count, count)
            rows.append(by_point[slots] // 3 + offset)
            owners.append(np.repeat(points, count))
        owner, row = np.concatenate(owners), np.concatenate(rows)
        if len(parts) > 1:
            # the appended rows come after the others of the same owner
            order = np.argsort(owner, kind="stable")
            owner, row = owner[order], row[order]
        keep = self.alive[row]
        return owner[keep], row[keep]

    def star_of(self, u):
        """The alive triangles around point ``u``, ascending, and their corners (two lists)."""
        ks = self.by_point[self.first[u] : self.first[u + 1]] // 3
        if self.size > self.base:
            by_point, first = self._recent_index()
            ks = np.concatenate([ks, by_point[first[u] : first[u + 1]] // 3 + self.base])
        if self.n_alive < self.size:
            ks = ks[self.alive[ks]]
        return ks.tolist(), self.tri[ks].tolist()

    def boundary(self):
        """(N,) whether each point not protected is an end of a boundary edge.

        :func:`_on_boundary` of the stars of the points whose stars have
        changed since last asked (all, the first time; an edge's reverse is
        in a triangle at its ends), but those known to be inside
        (:class:`_Verdicts`).
        """
        if self._boundary is None:
            self._boundary = np.zeros(self.n, dtype=bool)
            self._stale = np.ones(self.n, dtype=bool)
        if self._stale.any():
            unknown = self._stale & ~self.fixed & ~self.verdicts.inside
            self._boundary[self._stale & ~unknown] = False
            changed = np.flatnonzero(unknown)
            rows = _distinct(self.stars(changed)[1])
            self._boundary[changed] = _on_boundary(self.tri[rows], self.n)[changed]
            self._stale[:] = False
        return self._boundary

    def compacted(self):
        """(points, triangles, kinds, kept-points mask): the mesh without its unused points.

        The points that no triangle uses and that are not protected go; the
        others keep their order, and the triangles theirs.
        """
        self.compact()
        tri = self.tri[: self.size]
        used = np.zeros(self.n, dtype=bool)
        used[tri.ravel()] = True
        used |= self.fixed
        index = np.cumsum(used) - 1
        labels = np.empty(len(self.names), dtype=object)
        labels[:] = self.names
        return self.xy[used], index[tri].astype(np.int64), labels[self.codes[: self.size]], used


class _Verdicts:
    """What the sweeps found about stars that stay as they are, so that a sweep skips them.

    ``hopeless[v]``: v's star has no answer, from whichever corner its link
    starts: its link is no cycle, or it lacks two tips not side by side
    (:func:`_two_tips` sees the corners alike from any start).
    ``tried[v]``: the corner at which the link started when the star was
    found to have no answer (-1: none such); the same polygon from the same
    corner has none again.  ``inside[v]``: v's link is a cycle through
    distinct corners, so each edge at v has a triangle on either side and v
    is on no boundary edge.  All hold until v's star changes (:meth:`forget`).
    """

    def __init__(self, n):
        self.hopeless = np.zeros(n, dtype=bool)
        self.tried = np.full(n, -1, dtype=np.int64)
        self.inside = np.zeros(n, dtype=bool)

    def forget(self, changed):
        """Forget the verdicts on the stars of the points ``changed`` (a mask or indices)."""
        self.hopeless[changed] = False
        self.tried[changed] = -1
        self.inside[changed] = False


def _kind_codes(kinds, m):
    """Integer codes (m,) of the labels ``kinds``, and the labels by code.

    Equal labels get one code (and the first of them stands for all); the
    last label is :data:`SIMPLIFIED`, added unless there.  The labels come in
    runs (one construction makes many triangles in a row), so only the first
    of each run is looked up.
    """
    names: list = []
    index: dict = {}
    codes = np.zeros(m, dtype=np.int32)
    if m:
        seq = kinds if hasattr(kinds, "__getitem__") else list(kinds)
        labels = np.empty(m, dtype=object)
        labels[:] = list(seq)
        starts = np.flatnonzero(np.concatenate([[True], labels[1:] != labels[:-1]]))
        heads = []
        for i in starts.tolist():
            label = seq[i]
            code = index.get(label)
            if code is None:
                code = index[label] = len(names)
                names.append(label)
            heads.append(code)
        codes = np.repeat(np.array(heads, dtype=np.int32), np.diff(np.append(starts, m)))
    if SIMPLIFIED not in index:
        names.append(SIMPLIFIED)
    return codes, names


def _distinct(a):
    """The distinct values of the integer array ``a``, ascending."""
    a = np.sort(a)
    return a[np.concatenate([[True], a[1:] != a[:-1]])] if len(a) else a


class _Stars:
    """Python lists of the triangles around points of a :class:`_Mesh`, as it stands.

    ``star(u)`` lists the alive triangles around u, ascending (one with a
    repeated corner twice, as :func:`_corner_index` does), and ``corners[k]``
    holds the corners of triangle k; both are read from the mesh's arrays
    when first asked for, or for many points at once by :meth:`fetch` (numpy's
    costs a call dwarf those of a star).  A pass adds its new triangles to
    ``corners``.
    """

    def __init__(self, mesh):
        self.mesh = mesh
        self.lists: dict[int, list[int]] = {}
        self.corners: dict[int, list[int] | tuple[int, ...]] = {}

    def fetch(self, points):
        """Read the stars of ``points`` (ascending, distinct) at once."""
        owner, row = self.mesh.stars(points)
        rows = row.tolist()
        start = 0
        ends = np.searchsorted(owner, points, side="right").tolist()
        for p, end in zip(points.tolist(), ends, strict=True):
            self.lists[p] = rows[start:end]
            start = end
        ks = _distinct(row)
        abc = self.mesh.tri[ks]
        columns = abc[:, 0].tolist(), abc[:, 1].tolist(), abc[:, 2].tolist()
        self.corners.update(zip(ks.tolist(), zip(*columns, strict=True), strict=True))
        return owner, row

    def star(self, u):
        """The triangles around ``u``, ascending (a list)."""
        star = self.lists.get(u)
        if star is None:
            star, rows = self.mesh.star_of(u)
            self.corners.update(zip(star, rows, strict=True))
            self.lists[u] = star
        return star


_MISSING = object()


class _Expected:
    """Answers of :func:`_triangulate_polygon` found ahead, in batches, for polygons a pass expects.

    The sweeps solve a star that a removal has touched when they reach it,
    one at a time; most of those stars can be foreseen (:func:`_stars_after`)
    and are solved here at once, with :func:`_solve_stars`, which answers as
    the programme does.  A polygon is a tuple of point indices.  A star's
    link is kept from its smallest corner, with the answer from every corner
    (where it starts depends on the numbers of triangles still to be made),
    or None when it has two tips nowhere (:func:`_two_tips`, which sees the
    corners alike from any start); a fan's link is a path, kept as it is.
    The answers stay numpy arrays until asked for.  A polygon asked for that
    was not foreseen is ``_MISSING``.

    ``at`` holds the foreseen star of each point (its polygon as a list, its
    answer, the number of removals foreseen to touch it) and ``removed`` the
    removals foreseen: a pass that sees a point touched by just those finds
    its star as foreseen, and its answer here without reading its link.
    """

    def __init__(self, removed=()):
        # cycle -> None, or (answer rows (S, d) by start, triangles (F, d - 2, 3), s)
        self.cycles: dict[tuple[int, ...], tuple | None] = {}
        # path -> None, or (triangles (F, d - 2, 3), f)
        self.paths: dict[tuple[int, ...], tuple | None] = {}
        self.at: dict[int, tuple] = {}
        self.removed = set(removed)

    def cycle(self, order):
        """The answer for the polygon ``order`` (a list), a star's link, or ``_MISSING``."""
        d = len(order)
        low = order.index(min(order))
        entry = self.cycles.get(tuple(order[low:] + order[:low]), _MISSING)
        if entry is None or entry is _MISSING:
            return entry
        rows, triangles, s = entry
        f = rows[s, (d - low) % d]
        return None if f < 0 else triangles[f].tolist()

    def path(self, order):
        """The answer for the polygon ``order`` (a list), a fan's link, or ``_MISSING``."""
        entry = self.paths.get(tuple(order), _MISSING)
        if entry is None or entry is _MISSING:
            return entry
        triangles, f = entry
        return triangles[f].tolist()

    def star_at(self, foreseen, v, star, corners):
        """:func:`_solve_current` of v's star, the set ``star``, as ``foreseen`` (``at[v]``).

        The link is the foreseen cycle; it starts at the edge of the triangle
        that the set yields first.
        """
        cycle, entry = foreseen[0], foreseen[1]
        if entry is None:
            return None
        a, b, c = corners[next(iter(star))]
        r = cycle.index(b if a == v else c if b == v else a)
        rows, triangles, s = entry
        f = rows[s, r]
        if f < 0:
            return None
        d = len(cycle)
        return tuple(cycle[(r + q) % d] for t in triangles[f].tolist() for q in t)

    def fan_at(self, foreseen):
        """:func:`_solve_fan` of a fan as ``foreseen`` (``at[v]``)."""
        path, entry = foreseen[0], foreseen[1]
        if entry is None:
            return None
        triangles, f = entry
        return tuple(path[q] for t in triangles[f].tolist() for q in t)

    def none_at(self, points, counts):
        """Foresee no answer for the stars of ``points``, touched by ``counts`` removals."""
        for p, count in zip(points.tolist(), counts.tolist(), strict=True):
            self.at[p] = (None, None, count)

    def add_cycles(self, xy, cycles, points, counts):
        """Solve the links ``cycles`` (S, d) of the stars of ``points`` from each of their corners.

        ``counts`` (S,): the removals foreseen to touch each point.
        """
        d = cycles.shape[1]
        # from the smallest corner, so that each is kept once
        low = cycles.argmin(axis=1)
        cycles = np.take_along_axis(cycles, (low[:, None] + np.arange(d)) % d, axis=1)
        entries: list[tuple | None] = [None] * len(cycles)
        live = np.ones(len(cycles), dtype=bool)
        if d > 3:
            live = _by_blocks(lambda c: _two_tips_block(xy[c]), cycles)
        alive = cycles[live]
        starts = alive[:, (np.arange(d)[:, None] + np.arange(d)[None, :]) % d]
        found, triangles = _solve_stars(xy[starts.reshape(-1, d)])
        rows = np.full(len(alive) * d, -1, dtype=np.intp)
        rows[found] = np.arange(len(found))
        rows = rows.reshape(-1, d)
        some = (rows >= 0).any(axis=1).tolist()
        for s, (i, hit) in enumerate(zip(np.flatnonzero(live).tolist(), some, strict=True)):
            if hit:
                entries[i] = (rows, triangles, s)
        lists = cycles.tolist()
        for key, entry in zip(map(tuple, lists), entries, strict=True):
            self.cycles[key] = entry
        for p, key, entry, count in zip(
            points.tolist(), lists, entries, counts.tolist(), strict=True
        ):
            self.at[p] = (key, entry, count)

    def add_paths(self, xy, paths, points, counts):
        """Solve the links ``paths`` (S, d) of the fans of ``points``, as :meth:`add_cycles`.

        The answer is None where :func:`_solve_fan`'s check that the point lies
        between the ends of its path fails.
        """
        a, b, w = xy[paths[:, 0]], xy[paths[:, -1]], xy[points]
        abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
        wx, wy = w[:, 0] - a[:, 0], w[:, 1] - a[:, 1]
        span = abx * abx + aby * aby
        along = abx * wx + aby * wy
        sane = ~(np.abs(abx * wy - aby * wx) > 1e-12 * span) & (0 < along) & (along < span)
        keys = list(map(tuple, paths.tolist()))
        self.paths.update(dict.fromkeys(keys))
        found, triangles = _solve_stars(xy[paths])
        for f, s in enumerate(found.tolist()):
            self.paths[keys[s]] = (triangles, f)
        for p, key, ok, count in zip(
            points.tolist(), keys, sane.tolist(), counts.tolist(), strict=True
        ):
            self.at[p] = (list(key), self.paths[key] if ok else None, count)


def _stars_after(mesh, removed, news, reach):
    """The stars that the removals of the points ``removed`` leave to the points they touch.

    Removal i replaces the star of ``removed[i]`` by the triangles ``news[i]``
    (corners, three by three) and touches the corners u of those that are
    greater than it and ``reach`` (N,): for each of those, its triangles in
    the mesh as it stands but the ones at a removed point smaller than u,
    and the new ones at u.  Returns, per number d of triangles, the points
    (S,), the edges x -> y (S, d) opposite them (their links, in no
    particular order) and how many removals touch each (S,).
    """
    counts = [len(t) // 3 for t in news]
    made = np.fromiter(itertools.chain.from_iterable(news), dtype=np.int64)
    made = made.reshape(-1, 3)
    maker = np.repeat(np.asarray(removed, dtype=np.int64), counts)
    gone = np.zeros(mesh.n, dtype=bool)
    gone[removed] = True
    # the new triangles at the points they touch
    at = made.ravel()
    place = np.tile(np.arange(3), len(made))
    by = np.repeat(maker, 3)
    pick = (at > by) & reach[at]
    nu, nt, nplace = at[pick], np.repeat(np.arange(len(made)), 3)[pick], place[pick]
    nx, ny = made[nt, (nplace + 1) % 3], made[nt, (nplace + 2) % 3]
    if not len(nu):
        return []
    # the removals that touch each point
    touches = _distinct(nu * mesh.n + by[pick]) // mesh.n
    ends = np.flatnonzero(np.append(touches[1:] != touches[:-1], True))
    toucher_counts = np.diff(np.concatenate([[-1], ends]))
    touched = touches[ends]
    # and their triangles that stay
    ou, rows = mesh.stars(touched)
    corners = mesh.tri[rows]
    oplace = (corners == ou[:, None]).argmax(axis=1)
    r = np.arange(len(rows))
    ox, oy = corners[r, (oplace + 1) % 3], corners[r, (oplace + 2) % 3]
    stay = ~((gone[ox] & (ox < ou)) | (gone[oy] & (oy < ou)))
    u = np.concatenate([ou[stay], nu])
    x = np.concatenate([ox[stay], nx])
    y = np.concatenate([oy[stay], ny])
    by = np.argsort(u, kind="stable")
    u, x, y = u[by], x[by], y[by]
    firsts = np.flatnonzero(np.concatenate([[True], u[1:] != u[:-1]]))
    sizes = np.diff(np.append(firsts, len(u)))
    groups = []
    for d in range(1, sizes.max() + 1):
        sel = firsts[sizes == d]
        if len(sel):
            slots = sel[:, None] + np.arange(d)[None, :]
            points = u[sel]
            count = toucher_counts[np.searchsorted(touched, points)]
            groups.append((points, x[slots], y[slots], count))
    return groups


# --------------------------------------------------------------------------
# The passes
# --------------------------------------------------------------------------


def _sweep(points, triangles, kinds, protected, only=None):
    """:func:`_sweep_pass` on a mesh given as arrays.

    Returns (points, triangles, kinds, kept-points mask, touched mask of the
    kept points), as do :func:`_boundary_sweep` and :func:`_pair_sweep`.
    """
    return _one_pass(_sweep_pass, points, triangles, kinds, protected, only)


def _boundary_sweep(points, triangles, kinds, protected, only=None):
    """:func:`_boundary_pass` on a mesh given as arrays (as :func:`_sweep`)."""
    return _one_pass(_boundary_pass, points, triangles, kinds, protected, only)


def _pair_sweep(points, triangles, kinds, protected, dirty=None):
    """:func:`_pair_pass` on a mesh given as arrays (as :func:`_sweep`)."""
    return _one_pass(_pair_pass, points, triangles, kinds, protected, dirty)


def _one_pass(sweep, points, triangles, kinds, protected, only):
    mesh = _Mesh(points, triangles, kinds, protected)
    touched = sweep(mesh, None if only is None else np.asarray(only, bool))
    out = mesh.compacted()
    return (*out, touched[out[3]])


def _sweep_pass(mesh, only=None):
    """One sweep of :func:`simplify` over the single points inside; the touched points (N,).

    Visits the points in order; the star of a point is solved from the answers
    of :func:`_initial_answers` while no removal has touched it, else from its
    current triangles (kept as a set, built the way the plain sweep builds it,
    since the set's order picks the star's first corner).  Only the points a
    removal touched are visited besides those whose star can go.  The stars
    of the mesh as it was, and their triangles' corners, are read from its
    arrays when first visited.  With ``only`` (a mask of points), the others
    are visited only when a removal touches them (for stars that an earlier
    sweep has kept as they are).
    """
    # the sets' order depends on the triangles' numbers: those of the
    # compacted mesh, the new ones numbered on in the order they are made
    mesh.compact()
    m = mesh.size
    tri, by_point, first = mesh.tri[:m], mesh.by_point, mesh.first
    skipped = mesh.fixed if only is None else mesh.fixed | ~only
    answers, scalar = _initial_answers(mesh.xy, tri, skipped, by_point, first, mesh.verdicts)
    px, py, kept_fixed = mesh.px, mesh.py, mesh.fixed_list
    # the stars of the points to visit, and of their neighbours that a removal
    # would touch, read at once (the mesh as given: the sweep's around0)
    pending = sorted(set(answers) | scalar)
    stars = _Stars(mesh)
    owner, row = stars.fetch(np.array(pending, dtype=np.intp))
    near = tri[row]
    extra = np.zeros(mesh.n, dtype=bool)
    extra[near[(near > owner[:, None]) & ~mesh.fixed[near]]] = True
    extra[pending] = False
    stars.fetch(np.flatnonzero(extra))
    around0, corners = stars.star, stars.corners
    expected = _expect_sweep(mesh, answers, around0, corners)
    # the current stars of the points still to visit that a removal touched: the
    # sets of the plain sweep, built and changed as it does (their order decides)
    changed: dict[int, set[int]] = {}
    killed_all: list[int] = []
    added: list[int] = []
    removed: list[int] = []
    # a star touched by just the removals foreseen is as foreseen: count those
    # (hits) and note the points touched by others (missed)
    foreseen, predicted = expected.at.get, expected.removed
    hits: dict[int, int] = {}
    missed: set[int] = set()
    toucher: dict[int, int] = {}
    heappop, heappush, touched = heapq.heappop, heapq.heappush, changed.get
    last = -1
    while pending:
        v = heappop(pending)
        if v == last:
            continue
        last = v
        star = changed.pop(v, None)
        if star is not None or v in scalar:
            guess = None if star is None else foreseen(v)
            if guess is not None and v not in missed and hits.get(v) == guess[2]:
                new = expected.star_at(guess, v, star, corners)
            else:
                if star is None:
                    star = set(around0(v))
                new = _solve_current(v, star, corners, px, py, expected)
            if new is None:
                continue
            killed: Iterable[int] = star
            good = False
        else:
            new = answers[v]
            killed = around0(v)
            good = v in predicted
        removed.append(v)
        killed_all.extend(killed)
        for k in killed:
            for u in corners[k]:
                if u > v and not kept_fixed[u]:
                    s = touched(u)
                    if s is None:
                        s = changed[u] = set(around0(u))
                        heappush(pending, u)
                    s.discard(k)
                    if toucher.get(u) != v:
                        toucher[u] = v
                        if good:
                            hits[u] = hits.get(u, 0) + 1
                        else:
                            missed.add(u)
        # the new triangles, three corners each
        k = m + len(added) // 3
        added.extend(new)
        for c in range(0, len(new), 3):
            t = corners[k] = new[c : c + 3]
            for u in t:
                if u > v and not kept_fixed[u]:
                    changed[u].add(k)
            k += 1
    return mesh.replace(killed_all, added, removed)


def _expect_sweep(mesh, answers, around0, corners):
    """The :class:`_Expected` answers for the stars that a sweep will solve one by one.

    The sweep takes the ``answers`` of the stars that no removal has touched;
    were every star a removal touches to stay, the points that go would be
    those with an answer that no smaller one that goes touches (a pass in
    order, on lists), and the touched stars those of :func:`_stars_after`:
    so are most of them.
    """
    kept_fixed = mesh.fixed_list
    blocked: set[int] = set()
    removed = []
    for v in sorted(answers):
        if v not in blocked:
            removed.append(v)
            for k in around0(v):
                for u in corners[k]:
                    if u > v and not kept_fixed[u]:
                        blocked.add(u)
    expected = _Expected(removed)
    for points, x, y, count in _stars_after(
        mesh, removed, [answers[v] for v in removed], ~mesh.fixed
    ):
        good = np.zeros(len(points), dtype=bool)
        if 3 <= x.shape[1] <= MAX_STAR:
            good, _, order = _chain_cycles(x, y)
            expected.add_cycles(mesh.xy, order[good], points[good], count[good])
        # the others have no answer: no cycle, or too few or many triangles
        expected.none_at(points[~good], count[~good])
    return expected


def _solve_current(v, star, corners, px, py, expected=None):
    """The new triangles for the star of ``v`` from its current triangles, or None.

    The plain sweep's step: the star's link (the directed edges opposite v,
    taken in the set's order) must chain into one cycle, which starts at the
    first edge's tail; then :func:`_triangulate_star`, unless ``expected``
    (:class:`_Expected`) has the answer.  ``corners`` maps a triangle to its
    three corners.
    """
    if not star or len(star) > MAX_STAR:
        return None
    link: dict[int, int] = {}
    for k in star:
        # the edge opposite v: (b, c), (c, a) or (a, b)
        a, b, c = corners[k]
        if a == v:
            link[b] = c
        elif b == v:
            link[c] = a
        else:
            link[a] = b
    # Only a point inside goes: a point on P's boundary has a link that is a
    # path (a head that no edge enters), and the sweep has always kept those
    # (its test for a path popped the head and then found no head), so the
    # meshes stay as they were.  With as many edges as triangles, no head
    # means that the edges' ends are their tails.
    d = len(star)
    if len(link) != d or link.keys() != set(link.values()):
        return None
    # the edges' ends are their tails: each corner is on one cycle, which must
    # go through all d (the plain sweep walked d steps and found none twice)
    start = x = next(iter(link))
    order = []
    for _ in range(d):
        order.append(x)
        x = link[x]
        if x == start:
            break
    if len(order) != d or d < 3:
        return None
    found = _MISSING if expected is None else expected.cycle(order)
    if found is _MISSING:
        found = _triangulate_polygon([px[u] for u in order], [py[u] for u in order])
    if found is None:
        return None
    return tuple(order[c] for t in found for c in t)


def _initial_answers(xy, tri_array, skipped, by_point, first, verdicts=None):
    """The plain sweep's answer for every star of the mesh as given, but the ``skipped`` points'.

    Returns ``answers`` (point -> the corners of its new triangles, three by
    three, for the points whose star can go) and ``scalar``, the points left
    to :func:`_solve_current`: those whose star holds a triangle with a
    repeated corner, and those of star sizes with fewer than :data:`_FEW`
    stars.  The links are chained with numpy, stars of one size together:
    link edges x -> y in ascending triangle order, the cycle starting at the x
    of the triangle that the plain sweep's set of triangles yields first.

    With ``verdicts`` (:class:`_Verdicts`), the stars known to have no answer
    are left out, and those found so here are noted.
    """
    n = len(xy)
    counts = np.diff(first)
    flagged = _in_degenerate(tri_array, n)
    # (a repeated corner counts twice in counts, once in the plain sweep's set)
    scalar = set(np.flatnonzero(flagged & ~skipped).tolist())
    candidate = ~skipped & ~flagged & (counts >= 3) & (counts <= MAX_STAR)
    if verdicts is not None:
        candidate &= ~verdicts.hopeless
    everyone = np.flatnonzero(candidate)
    sizes = counts[everyone]
    tri_of = by_point // 3
    corner_of = by_point % 3
    answers: dict[int, tuple[int, ...]] = {}
    for d in range(3, MAX_STAR + 1):
        vs = everyone[sizes == d]
        slots = first[vs][:, None] + np.arange(d)[None, :]
        tk = tri_of[slots]
        if verdicts is not None:
            # the same polygon from the same corner as when it was found to have
            # none (the link starts at the tail of the lead's edge opposite v)
            known = np.flatnonzero(verdicts.tried[vs] >= 0)
            lead = tri_array[_leads(tk[known])]
            at = (lead == vs[known, None]).argmax(axis=1)
            start = lead[np.arange(len(known)), (at + 1) % 3]
            again = np.zeros(len(vs), dtype=bool)
            again[known] = start == verdicts.tried[vs[known]]
            vs, slots, tk = vs[~again], slots[~again], tk[~again]
        if len(vs) < _FEW:
            scalar.update(vs.tolist())
            continue
        good, slot, order = _link_cycles(tri_array, tk, corner_of[slots])
        if verdicts is not None:
            verdicts.inside[vs[good]] = True
        # most stars lack two ears to cut, whichever corner they start at
        if d > 3:
            good[good] = _by_blocks(lambda c: _two_tips_block(xy[c]), order[good])
        if verdicts is not None:
            verdicts.hopeless[vs[~good]] = True
        vs, tk, slot, order = vs[good], tk[good], slot[good], order[good]
        if not len(vs):
            continue
        # start where the plain sweep starts: at the triangle its set yields first
        shift = (np.take_along_axis(tk, slot, axis=1) == _leads(tk)[:, None]).argmax(axis=1)
        order = np.take_along_axis(order, (shift[:, None] + np.arange(d)) % d, axis=1)
        found, triangles = _solve_stars(xy[order])
        if verdicts is not None:
            none = np.ones(len(vs), dtype=bool)
            none[found] = False
            verdicts.tried[vs[none]] = order[none, 0]
        new = np.take_along_axis(order[found], triangles.reshape(len(found), 3 * (d - 2)), axis=1)
        for v, corners in zip(vs[found].tolist(), new.tolist(), strict=True):
            answers[v] = tuple(corners)
    return answers, scalar


def _leads(tk):
    """(S,) the triangle that the plain sweep's set of the triangles ``tk[s]`` yields first.

    CPython's order of a set of small integers built from them in ascending
    order; rows in chunks, few lists alive for the garbage collector.
    """
    lead = np.empty(len(tk), dtype=np.int64)
    for c in range(0, len(tk), 1024):
        lead[c : c + 1024] = [next(iter(set(row))) for row in tk[c : c + 1024].tolist()]
    return lead


def _link_cycles(tri_array, tk, pos):
    """The links of stars of d triangles each, chained into cycles, with numpy.

    ``tk`` (S, d) the triangles of each star (ascending), ``pos`` (S, d) the
    star's centre's place in each.  Returns ``good`` (S,), whether the link is
    one cycle through d distinct corners (the centre lies inside P and its star
    is a disk), ``slot`` (S, d), the link edges in cycle order from slot 0, and
    ``order`` (S, d), their tails: the link counter-clockwise around the
    centre.  Rows that are not ``good`` hold garbage.
    """
    # the link edge x -> y of triangle (centre, x, y) (read flat, with np.take)
    flat = np.ascontiguousarray(tri_array).reshape(-1)
    return _by_blocks(
        lambda t, p: _chain_cycles(flat.take(3 * t + (p + 1) % 3), flat.take(3 * t + (p + 2) % 3)),
        tk,
        pos,
    )


def _chain_cycles(x, y):
    """:func:`_link_cycles` of the link edges ``x -> y`` (S, d) of stars, in any order."""
    d = x.shape[1]
    srt = np.sort(x, axis=1)
    good = _across(np.logical_and, srt[:, 1:] != srt[:, :-1])  # as many link edges as triangles
    # next_slot[s, a]: the slot whose x is y[s, a]; every x must be some y (no head)
    meets = y[:, :, None] == x[:, None, :]
    good &= _across(np.logical_and, meets.any(axis=1))
    next_slot = meets.argmax(axis=2)
    # walk the link from slot 0: one cycle through all d corners (back at the
    # start after d steps, none twice), whichever corner it starts at
    flat, base = next_slot.reshape(-1), np.arange(len(x)) * d
    slot = np.zeros((len(x), d), dtype=np.intp)
    for step in range(1, d):
        slot[:, step] = flat.take(base + slot[:, step - 1])
    order = np.take_along_axis(x, slot, axis=1)
    # Where the xs are distinct and each is some y, next_slot is a permutation, and
    # the walk goes through d distinct slots (so corners) and back to slot 0 (y of
    # the last is x of the first) exactly when it meets slot 0 again at step d and
    # not before: the same as comparing y and x and sorting the corners
    good &= (flat.take(base + slot[:, -1]) == 0) & _across(np.logical_and, slot[:, 1:] != 0)
    return good, slot, order


def _chain_paths(x, y):
    """The links ``x -> y`` (S, d) of fans, in any order, chained into paths, with numpy.

    Returns ``good`` (S,), whether the link is one path through d + 1 distinct
    corners (one head, no edge twice), and ``order`` (S, d + 1), the path from
    its head: as :func:`_solve_fan` walks it.  Rows that are not ``good`` hold
    garbage.
    """
    d = x.shape[1]
    srt = np.sort(x, axis=1)
    good = (srt[:, 1:] != srt[:, :-1]).all(axis=1)  # as many link edges as triangles
    meets = y[:, :, None] == x[:, None, :]  # meets[s, a, b]: edge a leads to edge b
    heads = ~meets.any(axis=1)
    good &= heads.sum(axis=1) == 1
    # the path from the head: d edges, then an end that starts none
    row = np.arange(len(x))
    slot = np.zeros((len(x), d), dtype=np.intp)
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
    return good, order


def _pair_pass(mesh, dirty=None):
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
    one has replaced a triangle of its joint star.  Returns the touched points
    (N,): the corners of the replaced polygons, whose stars have changed.
    Nothing here depends on the triangles' numbers, only on their order.
    """
    n = mesh.n
    candidate = ~mesh.fixed
    if dirty is None:
        dirty = np.ones(n, bool)
    if dirty.all():
        rows = np.flatnonzero(mesh.alive[: mesh.size])
    else:
        # a pair is tried when an end is dirty: only the stars of the dirty
        # points and of their neighbours are needed, the triangles around those
        near = np.zeros(n, bool)
        near[mesh.tri[mesh.stars(np.flatnonzero(dirty))[1]].ravel()] = True
        candidate &= near
        rows = _distinct(mesh.stars(np.flatnonzero(candidate))[1])
    sub = mesh.tri[rows]
    by_point, first = _corner_index(sub, n)
    # the pairs that can go, with the corners of their new triangles
    found_pairs: list[tuple[int, int]] = []
    new_corners: list[tuple[int, ...]] = []
    for u, v, corners in _pair_polygons(sub, by_point, first, candidate, dirty, mesh.verdicts):
        found, new = _solve_polygons(mesh.xy, corners)
        found_pairs.extend(zip(u[found].tolist(), v[found].tolist(), strict=True))
        new_corners.extend(new)
    order = sorted(range(len(found_pairs)), key=found_pairs.__getitem__)
    tri_of = (by_point // 3).tolist()
    ends = np.array([found_pairs[f] for f in order], dtype=np.intp).reshape(-1, 2)
    bounds = np.stack([first[ends], first[ends + 1]], axis=2).tolist()
    alive = np.ones(len(sub), dtype=bool)
    added: list[int] = []
    removed: list[int] = []
    for f, ((a0, a1), (b0, b1)) in zip(order, bounds, strict=True):
        star = tri_of[a0:a1] + tri_of[b0:b1]
        if not alive[star].all():
            continue  # an earlier pair has changed the joint star
        alive[star] = False
        added.extend(new_corners[f])
        removed.extend(found_pairs[f])
    return mesh.replace(rows[~alive], added, removed)


def _pair_polygons(tri_array, by_point, first, candidate, dirty, verdicts=None):
    """The joint stars' polygons of the pairs :func:`_pair_pass` tries.

    Pairs of ``candidate`` points, whose triangles are all in ``tri_array``
    (``by_point`` and ``first`` index them by corner), one of them ``dirty``.

    A list, per block of candidates u and polygon size d, of the pairs' ends
    ``u``, ``v`` (P,) and their polygons' corners (P, d).  The polygon of uv, u < v, is
    u's link from q (after v) round to p (before v), then v's link from after
    p to before q: counter-clockwise, as the links are.  The links are held
    for the candidates only (``at`` numbers them), not for every point; the
    candidates found inside are noted in ``verdicts`` (:class:`_Verdicts`).
    """
    n = len(first) - 1
    counts = np.diff(first)
    flagged = _in_degenerate(tri_array, n)
    cands = np.flatnonzero(candidate & ~flagged & (counts >= 3) & (counts <= MAX_STAR))
    at = np.full(n, -1, dtype=np.intp)
    at[cands] = np.arange(len(cands))
    sizes = counts[cands]
    # the links of the candidates, counter-clockwise, padded with -1; deg 0 when not a cycle
    deg = np.zeros(len(cands) + 1, dtype=np.intp)  # deg[-1]: not a candidate
    link = np.full((len(cands), MAX_STAR), -1, dtype=np.intp)
    tri_of, corner_of = by_point // 3, by_point % 3
    for d in range(3, MAX_STAR + 1):
        ws = np.flatnonzero(sizes == d)
        if len(ws):
            slots = first[cands[ws]][:, None] + np.arange(d)[None, :]
            good, _, order = _link_cycles(tri_array, tri_of[slots], corner_of[slots])
            link[ws[good], :d] = order[good]
            deg[ws[good]] = d
            if verdicts is not None:
                verdicts.inside[cands[ws[good]]] = True
    # the pairs, by blocks of candidates u
    groups = []
    for start in range(0, len(cands), _BLOCK):
        a, t = np.nonzero(link[start : start + _BLOCK] >= 0)
        groups += _pairs_at(a + start, t, cands, at, link, deg, dirty)
    return groups


def _pairs_at(a, t, cands, at, link, deg, dirty):
    """The groups of :func:`_pair_polygons` of the edges from candidates a, t-th in their links."""
    # the pairs: edges uv, u < v, of two candidates, at least one dirty (the rows
    # kept by indices and np.take, the links read flat: several times faster than
    # masks and pairs of index arrays)
    link = np.ascontiguousarray(link)
    width = link.shape[1]
    flat = link.ravel()
    u = cands.take(a)
    v = flat.take(a * width + t)
    b = at.take(v)
    use = np.flatnonzero((v > u) & (deg.take(b) > 0) & (dirty.take(u) | dirty.take(v)))
    a, b, u, t, v = (x.take(use) for x in (a, b, u, t, v))
    du, dv = deg.take(a), deg.take(b)
    size = du + dv - 4
    use = np.flatnonzero((size >= 3) & (size <= MAX_PAIR))
    a, b, u, t, v, du, dv, size = (x.take(use) for x in (a, b, u, t, v, du, dv, size))
    i = (link.take(b, axis=0) == u[:, None]).argmax(axis=1)  # u's place in v's link
    # the two links meet at p and q, the apexes of the triangles on uv (so in
    # any mesh of counter-clockwise triangles whose edges have two sides)
    q, p = flat.take(a * width + (t + 1) % du), flat.take(a * width + (t - 1) % du)
    use = (flat.take(b * width + (i + 1) % dv) == p) & (flat.take(b * width + (i - 1) % dv) == q)
    use = np.flatnonzero(use)
    a, b, u, t, v, i, du, dv, size = (x.take(use) for x in (a, b, u, t, v, i, du, dv, size))
    groups = []
    for d in range(3, MAX_PAIR + 1):
        sel = np.flatnonzero(size == d)
        if not len(sel):
            continue
        s = np.arange(d)[None, :]
        la, lb, ta, ib = (
            x.take(sel)[:, None] * w for x, w in ((a, width), (b, width), (t, 1), (i, 1))
        )
        da, db = du.take(sel)[:, None], dv.take(sel)[:, None]
        corners = np.where(
            s < da - 1,
            flat.take(la + (ta + 1 + s) % da),
            flat.take(lb + (ib + 2 + s - (da - 1)) % db),
        )
        # a corner twice: u and v have a third common neighbour, the union is no disk
        srt = np.sort(corners, axis=1)
        simple = np.flatnonzero(_across(np.logical_and, srt[:, 1:] != srt[:, :-1]))
        groups.append(
            (u.take(sel).take(simple), v.take(sel).take(simple), corners.take(simple, axis=0))
        )
    return groups


def _solve_polygons(xy, corners, as_array=False):
    """Which polygons (P, d) of point indices have a nonobtuse triangulation, and its triangles.

    Returns the indices of those that do and, for each, the point indices of
    its triangles three by three: :func:`_solve_stars` for many polygons,
    :func:`_triangulate_polygon` one by one for fewer than :data:`_FEW` (the
    same answers).  With ``as_array``, the corners of the triangles come as one
    array (F, 3 (d - 2)) instead of tuples.
    """
    d = corners.shape[1]
    if d > 3:
        live = np.flatnonzero(_by_blocks(lambda c: _two_tips_block(_coords(xy, c)), corners))
    else:
        live = np.arange(len(corners))
    if len(live) < _FEW:
        found, new = [], []
        for p, row in zip(live.tolist(), corners[live].tolist(), strict=True):
            tris = _triangulate_polygon(xy[row, 0].tolist(), xy[row, 1].tolist())
            if tris is not None:
                found.append(p)
                new.append(tuple(row[c] for t in tris for c in t))
        if as_array:
            return np.array(found, dtype=np.intp), np.array(new, dtype=np.intp).reshape(
                -1, 3 * (d - 2)
            )
        return np.array(found, dtype=np.intp), new
    # (their two tips are known: the test of the ears would keep nearly all)
    found, triangles = _solve_stars(_coords(xy, corners.take(live, axis=0)), ears=False)
    rows = corners[live[found]]
    new = np.take_along_axis(rows, triangles.reshape(len(found), 3 * (d - 2)), axis=1)
    return live[found], new if as_array else [tuple(r) for r in new.tolist()]


def _boundary_pass(mesh, only=None):
    """Remove Steiner points on P's boundary whose fan retriangulates without them.

    Such a point v lies inside an input edge (input vertices are protected),
    and so do its two neighbours a and b along the boundary; its star is a
    fan whose link is a path from a to b.  The polygon of that path, closed
    by the boundary segment from b to a, is triangulated by
    :func:`_triangulate_star`; the mesh loses v and one triangle, and the
    boundary keeps tiling the input edge.  Returns the touched points (N,).

    With ``only`` (a mask of points), the others are skipped unless a removal
    touches them: when the others' fans are those an earlier sweep failed on,
    the result is the same as without.  The fans are read from the mesh's
    arrays when first visited; nothing depends on the triangles' numbers.
    """
    # Only points on a boundary edge (one no other triangle has reversed) can
    # have a fan, and a removal makes no new one: the others are skipped.
    fans = mesh.boundary() & ~mesh.fixed
    visit = np.flatnonzero(fans if only is None else fans & only)
    answers = _fan_answers(mesh.xy, mesh.tri[_distinct(mesh.stars(visit)[1])], visit)
    px, py = mesh.px, mesh.py
    # the fans that may go, and their neighbours on the boundary (a removal
    # touches those), read at once; the others' answers say that they stay
    stars = _Stars(mesh)
    ask = np.array([answers.get(v, ()) is not None for v in visit.tolist()], dtype=bool)
    owner, row = stars.fetch(visit[ask])
    near = mesh.tri[row]
    extra = np.zeros(mesh.n, dtype=bool)
    extra[near[(near > owner[:, None]) & fans[near]]] = True
    extra[visit[ask]] = False
    stars.fetch(np.flatnonzero(extra))
    corners = stars.corners
    expected = _expect_boundary(mesh, visit, answers, fans)
    around_new: dict[int, list[int]] = {}  # point -> its triangles made here
    dead: set[int] = set()
    changed: set[int] = set()  # whose fan a removal has changed
    # the fans whose answer says that they stay are visited only when touched
    pending = visit[ask].tolist()  # a heap
    queued = set(pending)
    added: list[int] = []
    removed: list[int] = []
    k = mesh.size  # the next new triangle's row
    # as in the sweep: the fans touched by just the removals foreseen
    foreseen, predicted = expected.at.get, expected.removed
    hits: dict[int, int] = {}
    missed: set[int] = set()
    toucher: dict[int, int] = {}
    while pending:
        v = heapq.heappop(pending)
        if v not in changed and v in answers:
            new = answers[v]
            if new is None:
                continue
            star = stars.star(v)
            good = v in predicted
        else:
            guess = foreseen(v)
            if guess is not None and v not in missed and hits.get(v) == guess[2]:
                new = expected.fan_at(guess)
                if new is None:
                    continue
                star = [t for t in stars.star(v) + around_new.get(v, []) if t not in dead]
            else:
                star = [t for t in stars.star(v) + around_new.get(v, []) if t not in dead]
                new = _solve_fan(v, star, corners, px, py, expected)
                if new is None:
                    continue
            good = False
        dead.update(star)
        removed.append(v)
        for c in range(0, len(new), 3):
            t = new[c : c + 3]
            corners[k] = t
            for u in t:
                around_new.setdefault(u, []).append(k)
                changed.add(u)
                if u > v:
                    if fans[u] and u not in queued:
                        queued.add(u)
                        heapq.heappush(pending, u)
                    if toucher.get(u) != v:
                        toucher[u] = v
                        if good:
                            hits[u] = hits.get(u, 0) + 1
                        else:
                            missed.add(u)
            k += 1
        added.extend(new)
    return mesh.replace(list(dead), added, removed)


def _expect_boundary(mesh, visit, answers, fans):
    """The :class:`_Expected` answers for the fans that a boundary pass will solve one by one.

    As :func:`_expect_sweep`: the fans with an answer that no smaller one
    that goes touches would go, were every fan they touch to stay.
    """
    blocked: set[int] = set()
    removed = []
    for v in visit.tolist():
        new = answers.get(v)
        if new is not None and v not in blocked:
            removed.append(v)
            blocked.update(u for u in new if u > v)
    expected = _Expected(removed)
    for points, x, y, count in _stars_after(mesh, removed, [answers[v] for v in removed], fans):
        if x.shape[1] == 1:
            continue  # (a fan of one triangle is left to _solve_fan)
        good = np.zeros(len(points), dtype=bool)
        if x.shape[1] < MAX_STAR:
            good, order = _chain_paths(x, y)
            expected.add_paths(mesh.xy, order[good], points[good], count[good])
        # the others have no answer: no path, or too many triangles
        expected.none_at(points[~good], count[~good])
    return expected


def _solve_fan(v, star, tris, px, py, expected=None):
    """The new triangles for the fan ``star`` of ``v`` on P's boundary, or None.

    The link must be one path (a single head, d + 1 distinct corners for d
    triangles) whose ends a and b hold v between them on a line; then
    :func:`_triangulate_polygon` of the path, unless ``expected``
    (:class:`_Expected`) has the answer.  The corners of the new triangles,
    three by three.
    """
    if not star or len(star) >= MAX_STAR:
        return None
    link: dict[int, int] = {}
    for k in star:
        a, b, c = tris[k]
        x, y = (b, c) if a == v else (c, a) if b == v else (a, b)
        link[x] = y
    d = len(star)
    if len(link) != d:
        return None
    heads = link.keys() - link.values()
    if len(heads) != 1:
        return None  # inside the region (a cycle), or not a manifold star
    x = heads.pop()
    order = [x]
    for _ in range(d):
        x = link.get(x)
        if x is None:
            break
        order.append(x)
    if len(order) != d + 1 or len(set(order)) != d + 1:
        return None
    a, b = order[0], order[-1]
    abx, aby = px[b] - px[a], py[b] - py[a]
    span = abx * abx + aby * aby
    # a sanity check only: v lies on the input edge between a and b by
    # construction (a point off it would be a corner, an input vertex)
    wx, wy = px[v] - px[a], py[v] - py[a]
    if abs(abx * wy - aby * wx) > 1e-12 * span or not 0 < abx * wx + aby * wy < span:
        return None
    found = _MISSING if expected is None else expected.path(order)
    if found is _MISSING:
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
    rows = np.flatnonzero(with_corner_in(todo, tri_array))
    sub = tri_array[rows]
    by_point, first = _corner_index(sub, n)
    counts = np.diff(first)
    answers: dict[int, tuple[int, ...] | None] = {}
    everyone = np.flatnonzero(todo)
    sizes = counts[everyone]
    for d in range(2, MAX_STAR):
        vs = everyone[sizes == d]
        if len(vs) < _FEW:
            continue
        slots = first[vs][:, None] + np.arange(d)[None, :]
        tk, pos = by_point[slots] // 3, by_point[slots] % 3
        good, order = _chain_paths(sub[tk, (pos + 1) % 3], sub[tk, (pos + 2) % 3])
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


def with_corner_in(mask, triangles):
    """(M,) whether a corner of each triangle is in the points' ``mask``.

    Column by column: ``mask[triangles].any(axis=1)`` takes four times as long
    (1.6 million triangles: 34 against 7 ms).
    """
    return mask[triangles[:, 0]] | mask[triangles[:, 1]] | mask[triangles[:, 2]]


def _on_boundary(tri_array, n):
    """(n,) whether each point is an end of a boundary edge of the mesh.

    A boundary edge is a directed edge of a triangle that no triangle has the
    other way round.  One sort of the edges by their ends without direction,
    the direction in the lowest bit: an edge has its reverse where its group
    starts with one direction and ends with the other (an edge from a point
    to itself is its own reverse).  (A sort and a search of the reverses
    took three times as long on 4.8 million edges.)
    """
    out = np.zeros(n, bool)
    if not len(tri_array):
        return out
    tails = tri_array.ravel()
    heads = tri_array[:, [1, 2, 0]].ravel()
    key = np.minimum(tails, heads) * n
    key += np.maximum(tails, heads)
    key <<= 1
    key |= tails > heads
    key.sort()
    pair = key >> 1
    start = np.ones(len(key), bool)
    np.not_equal(pair[1:], pair[:-1], out=start[1:])
    first = np.flatnonzero(start)
    last = np.append(first[1:], len(key)) - 1
    reversed_too = ((key[first] & 1) == 0) & ((key[last] & 1) == 1)
    lone = pair[np.repeat(~reversed_too, last - first + 1)]
    lone = lone[lone // n != lone % n]
    out[lone // n] = True
    out[lone % n] = True
    return out
