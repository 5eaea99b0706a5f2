"""Past simplification: Steiner points removed in batches, and pairs collapsed into one.

:mod:`.simplify` removes a Steiner point when the polygon of its star (or of
the joint star of two points inside) has a nonobtuse triangulation by
diagonals.  This pass makes the same removals, adds collapses, and runs all
of them in rounds, with numpy over every candidate of a round at once
(:func:`_collapse_round`).  :func:`nonobtuse.triangulate` runs it on the
mesh as stage 2 assembled it, without simplify first: on the CG:SHOP
instances that ends smaller (median 6.75 triangles per vertex against 7.30
after simplify) and takes 18 % less CPU.

* Collapses.  Two adjacent points u and v inside P are replaced by one new
  point w inside their joint polygon Q (the union of their stars,
  :func:`~.simplify._pair_polygons`) whose fan (w, q_i, q_i+1) over Q's d
  corners is nonobtuse: the pair's d + 2 triangles become d.  Where one of
  them lies on P's boundary it goes and the other moves (one triangle
  fewer; a point on the boundary never moves, :func:`_boundary_pairs`).
* Removals, as simplify's, of single points inside (two triangles) and on
  the boundary (one), of pairs inside (four), and of a point on the
  boundary with one inside (three); a pair's only where its joint polygon
  has at most :data:`MAX_PAIR_REMOVAL` corners.

A round takes the moves by what they save, removals before collapses, then
in the order of their points, each unless an earlier one has replaced a
triangle of its polygon; every move replaces the triangles of a polygon by
others with the same boundary, so the mesh stays conforming.  That greedy
pass runs in numpy sweeps (:func:`_first_fit`), and a collapse's new point is
searched for only when the pass reaches the pair (or after a few sweeps):
about half of the pairs lose a triangle to an earlier move first and need
no search.  The next round looks only at the points whose stars have changed
(the others would fail as they did), until none moves.  Collapses free many
neighbours, which let more pairs collapse: on the CG:SHOP instances the
median falls from about 20.6 to about 6.75 triangles per input vertex.

Where w may go.  A fan triangle (w, a, b) on the edge ab of Q is nonobtuse
when w lies in the strip over ab (the angles at a and b, linear conditions),
left of ab, and outside the disk with diameter ab (the angle at w).  So Q
must be convex (every corner's angle is split into two of at most pi/2) and
have four corners at least (the angles at w add up to 2 pi).  The search
maximises the fan's *score*, the smallest cosine of its 3 d angles, until it
is >= 0 (:func:`_centres`):

* no tight corner: a pattern search in the plane from the best of four seeds
  (u, v, their midpoint, the corners' mean);
* a tight corner c (its angle within :data:`TIGHT` of pi, mostly a straight
  angle: a tangency point on a side of P or of a disk) leaves w no room off
  its bisector, where both angles at c are half of c's: w = q_c + t b_c, and
  the search is along t;
* two tight corners or more: the crossing of the first two bisectors (for
  tangency points of one disk, its centre).

Before any search, the linear conditions alone (:func:`_linear_empty`): where
the strips over the edges (and, on a bisector, the sides of Q) have no common
point even when widened by :data:`PRUNE_MARGIN`, certified by a Farkas
combination, the search cannot succeed and is skipped, which changes no bit
of the output.  That is about 47 % of the searches (67 000 of 142 000 on
``simple_polygon(10000, 0)``: two thirds of the searches on a bisector, 37 %
of those in the plane), and saves 11 % of the pass's CPU time.

The new point's coordinates are whatever doubles the search gives; what
decides is :func:`~.simplify._shapely`, simplify's own test of its triangles
(nonobtuse up to rounding, the slack capped at :data:`~.simplify.SLACK_CAP`),
on the very doubles of the mesh, and a bound on slivers (:data:`MIN_SINE`).
The search's decisions use + - * / and square roots only, so they are the
same on every CPU (numpy's ``arctan2`` may differ in the last bit between
SIMD kinds).

Cost: per round O(candidates * d**3) for the removals' programme (simplify's
batches) and O(pairs * d * STEPS) for the search, on the stars that changed,
rounds shrinking by about a fifth each.  On the mesh that stage 2 assembles
for ``benchmarks/common.simple_polygon(10000, 0)`` (320 000 triangles) about
15 CPU seconds before the skip, 12.7 after, 10.1 once the numpy kernels read
their tables flat with ``np.take`` (a row or pair-of-indices gather is 3 to 7
times slower), reduce short axes column by column (:func:`~.simplify._across`)
and leave out tests already made (the ears after two tips): a third in the
search (more than half of it still on the pairs that find no point: those
that fail on the angles at w), a third in the removals' programme, the rest
bookkeeping.  No repeated work across rounds is left to save: of the 2.4
million polygons the removals solve there, 0.2 % have been solved before
(same corners, same coordinates), and solving the removals a gain at a time,
each only where no move taken before has replaced a triangle of its polygon,
leaves out 14 % of them, no more than the extra calls' fixed costs.
Memory: the big per-round tables (the pairs' polygons, their coordinates,
the search's (rows, K, D) temporaries) are built by blocks of rows, and only
for the pairs that may still collapse.
"""

from __future__ import annotations

import numpy as np

from . import simplify as simp

#: rounds at most (they stop when nothing moves: about 25 on a 10^4-vertex polygon)
ROUNDS = 200
#: a corner whose turn has a smaller sine (its angle within 1e-3 of pi) pins w to its bisector
TIGHT = 1e-3
#: steps of the pattern search for a new point
STEPS = 24
#: the search for w stops at this score (the cosine of the fan's largest angle): any
#: nonobtuse fan will do (a margin of 0.15, 8.6 degrees, costs a third more time, for as many)
GOOD = 0.0
#: after step k >= 4 of the search, a problem whose score is below -HOPELESS / k is given
#: up (on the CG:SHOP instances that loses none of the problems that succeed)
HOPELESS = 0.8
#: every angle of a new fan triangle has a sine of this much at least (no slivers)
MIN_SINE = 1e-6
#: pairs whose joint polygon has more corners than this are not solved for a removal
#: (they may still collapse): on the mesh of simple_polygon(10^4) the removals' programme
#: finds a triangulation for 0.2 % of the 506 000 such polygons of 9 to 12 corners,
#: which a pass without them makes up for almost wholly (56 129 triangles against 56 066)
#: in 11 % less time (6.3 s against 7.1)
MAX_PAIR_REMOVAL = 8
#: polygon sizes whose searches run together (less padding)
BUCKETS = ((4, 6), (7, 8), (9, 10), (11, 10**9))


def collapse(points, triangles, kinds, protected):
    """Remove and collapse Steiner points, in rounds until none moves.

    Parameters
    ----------
    points : (N, 2) array; triangles : (M, 3) CCW; kinds : (M,) labels.
    protected : (N,) bool, points that must stay where they are (input
        vertices, point holes).

    Returns
    -------
    points, triangles, kinds
        The kept points keep their order (the protected ones all stay, so
        input vertices stay first), the new points come after them; new
        triangles are labelled :data:`~.simplify.SIMPLIFIED`.
    """
    pts, tris, labels, _, _ = collapse_rounds(*mesh_arrays(points, triangles, kinds, protected))
    return pts, tris, labels


def mesh_arrays(points, triangles, kinds, protected):
    """:func:`collapse`'s arguments as the arrays its rounds take (no copy when they are)."""
    return (
        np.asarray(points, dtype=np.float64).reshape(-1, 2),
        np.asarray(triangles).astype(np.int64, copy=False).reshape(-1, 3),
        np.asarray(kinds, dtype=object),
        np.asarray(protected, bool),
    )


def collapse_rounds(pts, tris, labels, fixed, dirty=None):
    """:func:`collapse`'s rounds, starting from the moves with a ``dirty`` point (all if None).

    Returns (points, triangles, kinds, protected mask, origin): ``origin``
    is each kept point's index in ``pts``, -1 for a new point.
    """
    dirty = np.ones(len(pts), bool) if dirty is None else np.asarray(dirty, bool)
    origin = np.arange(len(pts))
    # the points on P's boundary: only removals change them (a new point lies inside)
    edge = simp._on_boundary(tris, len(pts))
    for _ in range(ROUNDS):
        if not dirty.any():
            break
        pts, tris, labels, keep, dirty, moved = _collapse_round(
            pts, tris, labels, fixed, dirty, edge
        )
        grow = np.zeros(len(keep) - len(fixed), bool)
        fixed = np.concatenate([fixed, grow])[keep]
        edge = np.concatenate([edge, grow])[keep]
        origin = np.concatenate([origin, np.full(len(grow), -1)])[keep]
        if not moved:
            break
    return pts, tris, labels, fixed, origin


def _collapse_round(points, triangles, kinds, protected, dirty, boundary=None):
    """One round: every move of a point or pair with a ``dirty`` point, the best first.

    The moves and the triangles they save (see the module docstring): removals
    of a point inside (2) or on the boundary (1), of a pair inside (4) or of
    one on the boundary and one inside (3), by :func:`~.simplify._solve_polygons`;
    collapses of a pair inside (2) or of one on the boundary and one inside
    (1), by :func:`_centres`.  The removals that save 2 or more come first,
    and the pairs they touch need no search.  Returns (points, triangles,
    kinds, kept-points mask, touched mask of the kept points: the corners of
    the new triangles, the number of new triangles: 0 when nothing moved);
    the new points come last.  ``boundary`` marks the points on P's boundary
    (found from the mesh when None).
    """
    xy, tri_array, n = points, triangles, len(points)
    if boundary is None:
        boundary = simp._on_boundary(tri_array, n)
    candidate = ~protected
    rows = np.arange(len(tri_array))
    if not dirty.all():
        # the moves with a dirty point: the stars of those and of their neighbours
        near = np.zeros(n, bool)
        near[tri_array[simp.with_corner_in(dirty, tri_array)].ravel()] = True
        candidate &= near
        rows = np.flatnonzero(simp.with_corner_in(candidate, tri_array))
    sub = tri_array[rows]
    by_point, first = simp._corner_index(sub, n)
    counts = np.diff(first)
    flagged = simp._in_degenerate(sub, n)
    deg, link = _links(sub, by_point, first, candidate & ~flagged & ~boundary)
    fans = []
    # (the points of each size picked from one index of them: a mask of all n points
    # per size costs more than the round's work once few points are dirty)
    on_edge = np.flatnonzero(candidate & ~flagged & boundary)
    for d in range(2, simp.MAX_STAR):
        points = on_edge[counts[on_edge] == d]
        if len(points):
            fans.append(_fans(xy, sub, by_point, first, points, d))
    # the polygons of the removals: (u, v or -1, corners (P, d), triangles saved)
    polygons = []
    inside = np.flatnonzero((deg > 0) & dirty)
    for d in range(3, simp.MAX_STAR + 1):
        vs = inside[deg[inside] == d]
        polygons.append((vs, np.full(len(vs), -1), link.of(vs)[:, :d], 2))
    for points, path in fans:
        sel = dirty[points]
        polygons.append((points[sel], np.full(sel.sum(), -1), path[sel], 1))
    pairs = [(u, v, c, 4, 2) for u, v, c in _pair_polygons(deg, link, dirty)]
    pairs += _boundary_pairs(deg, link, fans, dirty)
    polygons += [(u, v, c, g) for u, v, c, g, _ in pairs if c.shape[1] <= MAX_PAIR_REMOVAL]
    # one batch per size (few polygons are solved one by one, in Python)
    by_size: dict[int, list] = {}
    for u, v, corners, gain in polygons:
        if len(u):
            by_size.setdefault(corners.shape[1], []).append((u, v, corners, np.full(len(u), gain)))
    # the removals that are possible: gains, ends, and their new triangles
    r_gain, r_u, r_v, r_new = [], [], [], []
    for _, parts in sorted(by_size.items()):
        u, v, corners, gain = (np.concatenate([g[k] for g in parts]) for k in range(4))
        found, new = simp._solve_polygons(xy, corners, as_array=True)
        r_gain.append(gain[found])
        r_u.append(u[found])
        r_v.append(v[found])
        r_new.append(new)
    del polygons, by_size
    r_gain, r_u, r_v = (
        np.concatenate(t) if t else np.zeros(0, dtype=np.intp) for t in (r_gain, r_u, r_v)
    )
    # the moves go by (-gain, kind (0 removal, 1 collapse), u, v): no two alike
    order = np.lexsort((r_v, r_u, -r_gain))
    r_gain, r_u, r_v = r_gain[order], r_u[order], r_v[order]
    tri_of = rows[by_point // 3]
    alive = np.ones(len(tri_array), dtype=bool)
    # the new triangles of the removals, flat (3 (d - 2) corners each, in found order)
    r_flat = np.concatenate([t.reshape(-1) for t in r_new] or [np.zeros(0, np.int64)])
    r_len = np.concatenate([np.full(len(t), t.shape[1]) for t in r_new] or [np.zeros(0, np.intp)])
    r_start = np.cumsum(r_len) - r_len
    del r_new
    # the removals that save more than a collapse can, first
    split = int(np.searchsorted(-r_gain, -1))
    taken = order[_first_fit(r_u[:split], r_v[:split], first, tri_of, alive)]
    dead = np.zeros(n, bool)
    dead[tri_array[~alive].ravel()] = True
    # a fan needs four corners at least and a convex polygon
    u, v, corners, count, gain = _padded([(u, v, c, g) for u, v, c, _, g in pairs], dead)
    del pairs
    use, xe, ye = _convex_rows(xy, corners, count)
    u, v, corners, count, gain = (t[use] for t in (u, v, corners, count, gain))
    seeds_x = np.stack([xy[u, 0], xy[v, 0], 0.5 * (xy[u, 0] + xy[v, 0]), _mean(xe, count)], 1)
    seeds_y = np.stack([xy[u, 1], xy[v, 1], 0.5 * (xy[u, 1] + xy[v, 1]), _mean(ye, count)], 1)
    wx, wy = np.zeros(len(u)), np.zeros(len(u))

    def search(problems):
        # new points for the collapses of these pairs: whether their fans pass
        got = _centres(*(t[problems] for t in (xe, ye, count, seeds_x, seeds_y)))
        wx[problems], wy[problems], score = got
        hit = np.flatnonzero(score >= 0)
        p = problems[hit]
        hit = hit[_fan_ok(xe[p], ye[p], count[p], wx[p], wy[p])]
        found = np.zeros(len(problems), bool)
        found[hit] = True
        return found

    # the other removals and the collapses, whose searches the greedy pass asks for
    m_gain = np.concatenate([r_gain[split:], gain])
    m_kind = np.repeat([0, 1], [len(r_gain) - split, len(gain)])
    m_u, m_v = np.concatenate([r_u[split:], u]), np.concatenate([r_v[split:], v])
    what = np.concatenate([order[split:], np.arange(len(gain))])  # removal or problem
    rest = np.lexsort((m_v, m_u, m_kind, -m_gain))
    m_kind, what = m_kind[rest], what[rest]
    won = _first_fit(
        m_u[rest],
        m_v[rest],
        first,
        tri_of,
        alive,
        known=m_kind == 0,
        resolve=lambda moves: search(what[moves]),
    )
    fans_taken = what[won[m_kind[won] == 1]].tolist()
    taken = np.concatenate([taken, what[won[m_kind[won] == 0]]])
    # their corners, in the order they were taken
    lens = r_len[taken]
    ends = np.cumsum(lens)
    added = r_flat[
        np.repeat(r_start[taken] - ends + lens, lens) + np.arange(ends[-1] if len(ends) else 0)
    ]
    fans_of = np.array(fans_taken, dtype=np.intp)
    # the fans (q_i-1, q_i, w) of the collapses, w = n, n + 1, ... in their order
    ring, size = corners[fans_of], count[fans_of]
    i = np.arange(ring.shape[1])[None, :]
    prev = np.take_along_axis(ring, np.where(i == 0, size[:, None] - 1, i - 1), axis=1)
    centre = np.broadcast_to(n + np.arange(len(fans_of))[:, None], ring.shape)
    real = i < size[:, None]
    new = np.stack([prev[real], ring[real], centre[real]], axis=1)
    added_tris = np.concatenate([added.astype(np.int64).reshape(-1, 3), new])
    m, k = len(tri_array), len(added_tris)
    xy = np.concatenate([xy, np.stack([wx[fans_of], wy[fans_of]], axis=1)])
    fixed = np.concatenate([protected, np.zeros(len(fans_of), bool)])
    tri_array = np.concatenate([tri_array, added_tris])
    labels = np.concatenate([kinds, np.full(k, simp.SIMPLIFIED, dtype=object)])
    alive = np.concatenate([alive, np.ones(k, dtype=bool)])
    return (*_compacted(xy, tri_array, labels, alive, fixed, m), k)


#: fewer open moves than this are decided one by one, in Python (numpy's fixed costs)
_FEW_MOVES = 2000
#: the searches of the collapses that the greedy pass reaches run in this many batches at
#: most, the rest in one (each batch pays numpy's fixed costs of the search)
_SEARCH_SWEEPS = 3
#: fewer searches than this left run in one batch
_FEW_SEARCHES = 2000


def _first_fit(a, b, first, tri_of, alive, known=None, resolve=None):
    """The moves that a greedy pass in their order takes, and their triangles marked dead.

    Move k replaces the star of point ``a[k]`` and, when ``b[k] >= 0``, that of
    ``b[k]`` (``tri_of[first[p]:first[p + 1]]`` are the rows of p's triangles);
    it is taken unless a triangle of its polygon is no longer ``alive``
    (updated in place): replaced by an earlier move that was taken.  Returns
    the indices of the taken moves, ascending.

    A move whose ``known`` is False is possible only if ``resolve(moves)``
    says so (an array of bools for an ascending array of such moves): the
    search for a collapse's new point.  It is asked only for the moves that
    the pass reaches, or that are left after a few sweeps: those that an
    earlier move takes a triangle from need no search.

    Decided in sweeps with numpy: an open move none of whose triangles is
    in an earlier open move is reached by the one-by-one pass too (every
    earlier move that could block it has been turned down), and the open
    moves that share a triangle with a taken one are turned down; the last
    few open moves are taken one by one.  The same moves as the plain loop
    in order, whatever the sweeps (each move's answer is its own).
    """
    m = len(a)
    if not m:
        return np.zeros(0, dtype=np.intp)
    ok = np.ones(m, bool) if known is None else known.copy()
    unknown = ~ok
    # the entries (move, triangle) of every polygon, by move
    ends = np.concatenate([a, b[b >= 0]])
    owner = np.concatenate([np.arange(m), np.flatnonzero(b >= 0)])
    lens = first[ends + 1] - first[ends]
    step = np.repeat(first[ends] - (np.cumsum(lens) - lens), lens)
    order = np.argsort(np.repeat(owner, lens), kind="stable")
    ent_tri = tri_of[(np.arange(len(step)) + step)[order]]
    ent_move = np.repeat(owner, lens)[order]
    open_ = np.ones(m, bool)
    open_[ent_move[~alive[ent_tri]]] = False
    won = []
    lowest = np.full(len(alive), m, dtype=np.intp)
    sweeps = 0
    while True:
        keep = open_[ent_move]
        ent_tri, ent_move = ent_tri[keep], ent_move[keep]
        waiting = np.flatnonzero(open_ & unknown)
        few = len(ent_move) < _FEW_MOVES * 8
        if len(waiting) and (few or sweeps >= _SEARCH_SWEEPS or len(waiting) < _FEW_SEARCHES):
            # the rest of the searches at once (before the moves are taken one by one)
            ok[waiting] = resolve(waiting)
            unknown[waiting] = False
            open_[waiting[~ok[waiting]]] = False
            continue
        if few:
            break
        # the first open move of each triangle
        np.minimum.at(lowest, ent_tri, ent_move)
        blocked = np.zeros(m, bool)
        blocked[ent_move[lowest[ent_tri] != ent_move]] = True
        lowest[ent_tri] = m
        first_open = open_ & ~blocked
        ask = np.flatnonzero(first_open & unknown)
        if len(ask):
            sweeps += 1
            ok[ask] = resolve(ask)
            unknown[ask] = False
            open_[ask[~ok[ask]]] = False
        win = first_open & ok
        alive[ent_tri[win[ent_move]]] = False
        won.append(np.flatnonzero(win))
        open_ &= ~win
        open_[ent_move[~alive[ent_tri]]] = False
    # the rest one by one, in order (every answer is known), on Python lists: the
    # moves left are open, so all their triangles are alive but those taken here
    tail = []
    if len(ent_move):
        cut = (np.flatnonzero(np.diff(ent_move)) + 1).tolist()
        tris = ent_tri.tolist()
        gone: set[int] = set()
        for k, lo, hi in zip(
            ent_move[[0, *cut]].tolist(), [0, *cut], [*cut, len(tris)], strict=True
        ):
            mine = tris[lo:hi]
            if gone.isdisjoint(mine):
                gone.update(mine)
                tail.append(k)
        alive[np.fromiter(gone, dtype=np.intp, count=len(gone))] = False
    won.append(np.array(tail, dtype=np.intp))
    return np.sort(np.concatenate(won))


def _padded(groups, dead):
    """The pairs' polygons that may collapse, in one table, corners padded with -1.

    ``groups`` lists (u, v, corners (P, d), gain) per polygon size; the pairs
    with a ``dead`` end (a removal has replaced a triangle of theirs) and the
    polygons of fewer than four corners (no fan) are left out.  Returns u, v
    (P,), corners (P, D), their counts (P,) and the gains (P,); D is the widest
    polygon's size, whether or not it is left out (the seeds' sums depend on it).
    """
    groups = [g for g in groups if len(g[0])]
    if not groups:
        e = np.zeros(0, dtype=np.intp)
        return e, e, np.zeros((0, 4), dtype=np.intp), e, e
    width = max(g[2].shape[1] for g in groups)
    groups = [
        tuple(t[sel] for t in g[:3]) + (g[3],)
        for g in groups
        if g[2].shape[1] >= 4
        for sel in [~dead[g[0]] & ~dead[g[1]]]
    ]
    if not groups:
        e = np.zeros(0, dtype=np.intp)
        return e, e, np.zeros((0, width), dtype=np.intp), e, e
    u = np.concatenate([g[0] for g in groups])
    v = np.concatenate([g[1] for g in groups])
    corners = np.full((len(u), width), -1, dtype=np.intp)
    start = 0
    for g in groups:
        corners[start : start + len(g[0]), : g[2].shape[1]] = g[2]
        start += len(g[0])
    count = np.concatenate([np.full(len(g[0]), g[2].shape[1], dtype=np.intp) for g in groups])
    gain = np.concatenate([np.full(len(g[0]), g[3], dtype=np.intp) for g in groups])
    return u, v, corners, count, gain


def _links(tri_array, by_point, first, candidate):
    """The links of the ``candidate`` points inside, as :func:`~.simplify._pair_polygons` has them.

    Returns deg (n,), 0 where the link is no cycle, and the links
    (:class:`_Links`: a point's row counter-clockwise, padded with -1).
    """
    counts = np.diff(first)
    # (the points of each size picked from one index of the candidates: masks of
    # all n points per size, and a table of n rows, cost more than the round's work
    # once few points are dirty)
    vs_all = np.flatnonzero(candidate & (counts >= 3) & (counts <= simp.MAX_STAR))
    deg = np.zeros(len(counts), dtype=np.intp)
    links = _Links(vs_all, len(counts))
    tri_of, corner_of = by_point // 3, by_point % 3
    sizes = counts[vs_all]
    for d in range(3, simp.MAX_STAR + 1):
        at = np.flatnonzero(sizes == d)
        if len(at):
            vs = vs_all[at]
            slots = first[vs][:, None] + np.arange(d)[None, :]
            good, _, order = simp._link_cycles(tri_array, tri_of[slots], corner_of[slots])
            links.table[at[good], :d] = order[good]
            deg[vs[good]] = d
    return deg, links


class _Links:
    """The links of some points: ``table`` has a row per point of ``points`` (in their
    order) and a last row of -1 for every other point; ``row`` (n,) says which."""

    def __init__(self, points, n):
        self.table = np.full((len(points) + 1, simp.MAX_STAR), -1, dtype=np.intp)
        self.row = np.full(n, len(points), dtype=np.intp)
        self.row[points] = np.arange(len(points))

    def of(self, points):
        """(P, MAX_STAR) the links of ``points``."""
        return self.table.take(self.row.take(points), axis=0)


def _pair_polygons(deg, link, dirty):
    """:func:`~.simplify._pair_polygons` from the links that :func:`_links` has found.

    The same pairs (the candidates whose link is a cycle, ``deg`` > 0), in
    other groups; the round's decisions do not depend on the pairs' order.
    """
    cands = np.flatnonzero(deg > 0)
    at = np.full(len(deg), -1, dtype=np.intp)
    at[cands] = np.arange(len(cands))
    degrees = np.append(deg[cands], 0)  # [-1]: not a candidate
    links = link.of(cands)
    groups = []
    for start in range(0, len(cands), simp._BLOCK):
        a, t = np.nonzero(links[start : start + simp._BLOCK] >= 0)
        groups += simp._pairs_at(a + start, t, cands, at, links, degrees, dirty)
    return groups


def _fans(xy, tri_array, by_point, first, points, d):
    """The fans of d triangles of ``points`` on P's boundary: (points, paths (F, d + 1)).

    A fan's link is a path from a to b, counter-clockwise around its point,
    which lies on the segment ab (the checks of :func:`~.simplify._solve_fan`).
    """
    slots = first[points][:, None] + np.arange(d)[None, :]
    tk, pos = by_point[slots] // 3, by_point[slots] % 3
    flat = np.ascontiguousarray(tri_array).reshape(-1)  # (read with np.take)
    x = flat.take(3 * tk + (pos + 1) % 3)
    y = flat.take(3 * tk + (pos + 2) % 3)
    good, path = simp._chain_paths(x, y)
    a, b = simp._coords(xy, path[:, 0]), simp._coords(xy, path[:, -1])
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    wx, wy = xy[points, 0] - a[:, 0], xy[points, 1] - a[:, 1]
    span = abx * abx + aby * aby
    along = abx * wx + aby * wy
    good &= ~(np.abs(abx * wy - aby * wx) > 1e-12 * span) & (0 < along) & (along < span)
    return points[good], path[good]


def _boundary_pairs(deg, link, fans, dirty):
    """Joint polygons of a point b on P's boundary and a neighbour v inside.

    b's fan is the path p_0 .. p_d (``fans``: (points, paths) per size, from
    :func:`_fans`), v = p_j for some 0 < j < d, and v's link (``deg``,
    ``link``: :func:`_links`) runs p_j+1, b, p_j-1, l_1, .., l_m: the union of
    their stars is the polygon p_0 .. p_j-1, l_1 .. l_m, p_j+1 .. p_d, closed
    by the boundary segment p_d p_0 where b was.  Both may go (three triangles
    fewer), or b go and v move (one fewer).  Pairs with a ``dirty`` point, of
    at most :data:`~.simplify.MAX_PAIR` corners and none twice.  A list per
    size of (b, v, corners, 3, 1): the gains of a removal and of a collapse.
    """
    by_size: dict[int, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {}
    table = link.table
    flat, width = table.reshape(-1), table.shape[1]  # (read with np.take)
    for points, path in fans:
        d = path.shape[1] - 1
        for j in range(1, d):
            v = path[:, j]
            dv = deg[v]
            rv = link.row.take(v)
            ok = (dv > 0) & (dirty[points] | dirty[v])
            i = (table.take(rv, axis=0) == points[:, None]).argmax(axis=1)  # b's place in v's link
            safe = np.maximum(dv, 1)
            ok &= flat.take(rv * width + (i + 1) % safe) == path[:, j - 1]
            ok &= flat.take(rv * width + (i - 1) % safe) == path[:, j + 1]
            for e in np.unique(dv[ok]).tolist():
                if d + e - 3 > simp.MAX_PAIR:
                    continue
                sel = np.flatnonzero(ok & (dv == e))
                inner = table[rv[sel, None], (i[sel, None] + 2 + np.arange(e - 3)[None, :]) % e]
                corners = np.concatenate([path[sel, :j], inner, path[sel, j + 1 :]], axis=1)
                # a corner twice: b and v have a third common neighbour, no disk
                srt = np.sort(corners, axis=1)
                simple = (srt[:, 1:] != srt[:, :-1]).all(axis=1)
                by_size.setdefault(corners.shape[1], []).append(
                    (points[sel[simple]], v[sel[simple]], corners[simple])
                )
    return [
        (*(np.concatenate([g[k] for g in parts]) for k in range(3)), 3, 1)
        for _, parts in sorted(by_size.items())
    ]


def _wrapped(xy, corners, count):
    """(P, D + 1) the corners' coordinates, q_0 again after the last (and in the padding).

    So edge j runs from column j to column j + 1: a real edge for j < count,
    a point (q_0 to q_0) after.
    """
    j = np.arange(corners.shape[1] + 1)[None, :]
    cols = np.where(j < count[:, None], j, 0)
    ext = np.concatenate([corners, corners[:, :1]], axis=1)
    idx = np.take_along_axis(ext, cols, axis=1)
    return xy[:, 0].take(idx), xy[:, 1].take(idx)


def _convex_rows(xy, corners, count):
    """The convex polygons: their rows, and their corners' coordinates (:func:`_wrapped`).

    By blocks of rows, so that only the convex polygons' coordinates are held.
    """
    rows, xs, ys = [], [], []
    for s in range(0, len(corners), simp._BLOCK):
        xe, ye = _wrapped(xy, corners[s : s + simp._BLOCK], count[s : s + simp._BLOCK])
        ok = np.flatnonzero(_convex(xe, ye, count[s : s + simp._BLOCK]))
        rows.append(ok + s)
        xs.append(xe.take(ok, axis=0))
        ys.append(ye.take(ok, axis=0))
    if not rows:
        e = np.zeros((0, corners.shape[1] + 1))
        return np.zeros(0, dtype=np.intp), e, e
    return np.concatenate(rows), np.concatenate(xs), np.concatenate(ys)


def _mean(xe, count):
    """(P,) the mean of the real corners."""
    j = np.arange(xe.shape[1])[None, :]
    return np.where(j < count[:, None], xe, 0.0).sum(axis=1) / count


def _turns(xe, ye, count):
    """The corners' turns (from edge c - 1 to edge c) as sines and cosines, and the edges.

    Returns (sine, cosine) (P, D), +inf at padding; the edges (ex, ey, length)
    and the previous edges (px, py, length) (P, D); the previous edge's index
    (P, D).  Only + - * / and square roots, so the same bits on every CPU
    (numpy's ``arctan2`` may differ in the last place between SIMD kinds).
    """
    ex, ey = np.diff(xe, axis=1), np.diff(ye, axis=1)
    elen = np.sqrt(ex * ex + ey * ey)
    d = ex.shape[1]
    j = np.arange(d)[None, :]
    prev = np.minimum(np.where(j == 0, count[:, None] - 1, j - 1), d - 1)
    px, py = np.take_along_axis(ex, prev, axis=1), np.take_along_axis(ey, prev, axis=1)
    plen = np.take_along_axis(elen, prev, axis=1)
    real = j < count[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        sine = np.where(real, (px * ey - py * ex) / (plen * elen), np.inf)
        cosine = np.where(real, (px * ex + py * ey) / (plen * elen), np.inf)
    return (sine, cosine), (ex, ey, elen), (px, py, plen), prev


def _convex(xe, ye, count):
    """(P,) whether no corner turns right (beyond 1e-12, the rounding of a straight angle)."""
    (sine, cosine), *_ = _turns(xe, ye, count)
    return simp._across(np.logical_and, (sine >= -1e-12) & ((sine > 1e-12) | (cosine > 0)))


def _fan_score(xe, ye, ex, ey, elen, real, wx, wy, skip_a=None, skip_b=None):
    """(S, K) the smallest cosine of the angles of the fans from candidates w.

    ``xe``, ``ye`` (S, D + 1) the polygons' corners (:func:`_wrapped`),
    ``ex``, ``ey``, ``elen`` (S, D) their edges and lengths, ``real`` (S, D)
    which edges are, ``wx``, ``wy`` (S, K) the candidates.  The fan is
    nonobtuse where the score is >= 0; -inf where a triangle is not
    counter-clockwise (the cosines alone do not see which side w is on).
    ``skip_a`` / ``skip_b`` (S, D) leave out the angles at the start / end of
    edges (those that the caller keeps fixed).  The hot loop of the search:
    few operations, in place.
    """
    ex, ey, elen = ex[:, None, :], ey[:, None, :], elen[:, None, :]
    ax = wx[:, :, None] - xe[:, None, :]  # w - q_j
    ay = wy[:, :, None] - ye[:, None, :]
    rr = ax * ax
    rr += ay * ay
    r = np.sqrt(rr)
    ra, rb, rra = r[:, :, :-1], r[:, :, 1:], rr[:, :, :-1]
    ax, ay = ax[:, :, :-1], ay[:, :, :-1]
    dot = ex * ax  # (b - a) . (w - a)
    dot += ey * ay
    cross = ex * ay
    cross -= ey * ax
    with np.errstate(divide="ignore", invalid="ignore"):
        # the cosines at a, at b and at w
        at_a = dot / (elen * ra)
        at_b = elen * elen - dot
        at_b /= elen * rb
        at_w = rra - dot
        at_w /= ra * rb
    if skip_a is not None:
        np.copyto(at_a, np.inf, where=skip_a[:, None, :])
        np.copyto(at_b, np.inf, where=skip_b[:, None, :])
    np.minimum(at_a, at_b, out=at_a)
    np.minimum(at_a, at_w, out=at_a)
    # (w on a corner or a padding edge gives 0 / 0, and a cross of 0)
    np.copyto(at_a, -np.inf, where=~(cross > 0))
    np.copyto(at_a, np.inf, where=~real[:, None, :])
    # (the sign of a zero score decides nothing: >= 0, and ties go to the first)
    return simp._across(np.minimum, at_a)


def _slivers(xe, ye, count, wx, wy):
    """(S,) whether a triangle of the fan from w has an angle whose sine is below MIN_SINE."""
    ex, ey = np.diff(xe, axis=1), np.diff(ye, axis=1)
    elen = np.sqrt(ex * ex + ey * ey)
    ax, ay = wx[:, None] - xe, wy[:, None] - ye
    r = np.sqrt(ax * ax + ay * ay)
    ra, rb = r[:, :-1], r[:, 1:]
    cross = ex * ay[:, :-1] - ey * ax[:, :-1]
    thin = cross <= MIN_SINE * np.maximum(elen * np.maximum(ra, rb), ra * rb)
    return (thin & (np.arange(ex.shape[1])[None, :] < count[:, None])).any(axis=1)


#: candidates (problems times directions) that one block of the search scores
_SEARCH_CELLS = 1 << 12


def _rows_of(arrays, rows):
    """The ``rows`` of each of ``arrays`` (``np.take``: several times faster than ``a[rows]``)."""
    return [t.take(rows, axis=0) for t in arrays]


def _blocked(evaluate, rows, cand):
    """``evaluate(rows, cand)`` by blocks of :data:`_SEARCH_CELLS` candidates, joined.

    Each row's score is its own; the blocks bound the memory of the score's
    (rows, K, D) temporaries.
    """
    size = max(1, _SEARCH_CELLS // max(1, cand.shape[1]))
    if len(rows) <= size:
        return evaluate(rows, cand)
    return np.concatenate(
        [evaluate(rows[s : s + size], cand[s : s + size]) for s in range(0, len(rows), size)]
    )


def _maximise(evaluate, start, h, directions, good):
    """Pattern search for many problems at once: the best of ``pos + h * directions``.

    ``evaluate(rows, candidates)`` scores (A, K, dim) candidates of the
    problems ``rows``; ``start`` (S, dim), ``h`` (S,) the first step, halved
    after a step that finds nothing better.  A problem stops once its score
    reaches ``good``.  Returns (positions, scores).
    """
    pos = start.copy()
    best = _blocked(evaluate, np.arange(len(pos)), pos[:, None, :])[:, 0]
    h = h.copy()
    active = np.flatnonzero(best < good)
    for step in range(1, STEPS + 1):
        if not len(active):
            break
        # (rows read with np.take: several times faster than pos[active])
        cand = pos.take(active, axis=0)[:, None, :] + h.take(active)[:, None, None] * directions
        m = _blocked(evaluate, active, cand)
        k = m.argmax(axis=1)
        got = m.ravel().take(np.arange(len(active)) * m.shape[1] + k)
        better = got > best.take(active)
        up = active[better]
        pos[up] = cand[better, k[better]]
        best[up] = got[better]
        h[active[~better]] *= 0.5
        score = best.take(active)
        # a problem far from a nonobtuse fan after a few steps hardly ever gets there
        lost = (score < -HOPELESS / step) & (step >= 4)
        active = active[(score < good) & ~lost]
    return pos, best


#: the directions of the search in the plane, and on a line
_PLANE = np.array([(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)], float)
_LINE = np.array([(1.0,), (-1.0,)])


def _centres(xe, ye, count, seeds_x, seeds_y):
    """:func:`_centres_of` in buckets of polygons of similar sizes (less padding)."""
    wx, wy = np.zeros(len(xe)), np.zeros(len(xe))
    score = np.full(len(xe), -np.inf)
    # (buckets only pay off for many polygons: numpy's fixed costs)
    for lo, hi in BUCKETS if len(xe) > 1000 else ((0, 10**9),):
        sel = np.flatnonzero((count >= lo) & (count <= hi))
        if len(sel):
            w = min(hi, xe.shape[1] - 1)
            wx[sel], wy[sel], score[sel] = simp._by_blocks(
                _centres_of,
                xe[sel, : w + 1],
                ye[sel, : w + 1],
                count[sel],
                seeds_x[sel],
                seeds_y[sel],
            )
    return wx, wy, score


def _centres_of(xe, ye, count, seeds_x, seeds_y):
    """New points w for convex polygons (S, D + 1) (:func:`_wrapped`): (wx, wy, score).

    The score is :func:`_fan_score`'s (>= 0: a nonobtuse fan, up to the final
    test); -inf where no point was found.  See the module docstring for the
    three cases: no tight corner (in the plane from the best seed), one (on
    its bisector), two or more (the bisectors' crossing).
    """
    s = len(xe)
    (sine, cosine), (ex, ey, elen), (px, py, plen), prev = _turns(xe, ye, count)
    real = np.isfinite(sine)
    tight = real & (sine < TIGHT) & (cosine > 0)
    n_tight = tight.sum(axis=1)
    wx, wy = np.zeros(s), np.zeros(s)
    score = np.full(s, -np.inf)
    size = np.maximum(xe.max(axis=1) - xe.min(axis=1), ye.max(axis=1) - ye.min(axis=1))
    bx, by = _bisectors(ex, ey, elen, px, py, plen)
    # the problems whose linear conditions alone leave w no room need no search
    hopeless = np.zeros(s, bool)
    if _PRUNE:
        hopeless = _hopeless_of(xe, ye, tight, (ex, ey, elen), prev, (bx, by))
    free = np.flatnonzero((n_tight == 0) & ~hopeless)
    if len(free):
        a = (xe[free], ye[free], ex[free], ey[free], elen[free], real[free])

        def plane(rows, cand):
            return _fan_score(*_rows_of(a, rows), cand[:, :, 0], cand[:, :, 1])

        sx, sy = seeds_x[free], seeds_y[free]
        k = _blocked(plane, np.arange(len(free)), np.stack([sx, sy], axis=2)).argmax(axis=1)
        rows = np.arange(len(free))
        start = np.stack([sx[rows, k], sy[rows, k]], axis=1)
        pos, best = _maximise(plane, start, 0.25 * size[free], _PLANE, GOOD)
        wx[free], wy[free], score[free] = pos[:, 0], pos[:, 1], best
    line = np.flatnonzero((n_tight == 1) & ~hopeless)
    if len(line):
        rows = np.arange(len(line))
        c = tight[line].argmax(axis=1)
        qx, qy, dx, dy = xe[line, c], ye[line, c], bx[line, c], by[line, c]
        # both angles at c stay half of c's on its bisector: left out of the score
        skip_a = np.zeros(tight[line].shape, bool)
        skip_a[rows, c] = True
        skip_b = np.zeros_like(skip_a)
        skip_b[rows, prev[line, c]] = True
        a = (xe[line], ye[line], ex[line], ey[line], elen[line], real[line])

        def along(rows, cand):
            cx = qx[rows, None] + cand[:, :, 0] * dx[rows, None]
            cy = qy[rows, None] + cand[:, :, 0] * dy[rows, None]
            return _fan_score(*_rows_of(a, rows), cx, cy, *_rows_of((skip_a, skip_b), rows))

        t0 = size[line][:, None] * (np.arange(8) + 0.5)[None, :] / 8
        k = _blocked(along, rows, t0[:, :, None]).argmax(axis=1)
        pos, best = _maximise(along, t0[rows, k][:, None], size[line] / 16, _LINE, GOOD)
        wx[line], wy[line], score[line] = qx + pos[:, 0] * dx, qy + pos[:, 0] * dy, best
    cross = np.flatnonzero(n_tight >= 2)
    if len(cross):
        order = np.argsort(~tight[cross], axis=1, kind="stable")
        c1, c2 = order[:, 0], order[:, 1]
        q1x, q1y, q2x, q2y = xe[cross, c1], ye[cross, c1], xe[cross, c2], ye[cross, c2]
        d1x, d1y, d2x, d2y = bx[cross, c1], by[cross, c1], bx[cross, c2], by[cross, c2]
        # q1 + t1 d1 = q2 + t2 d2, by Cramer's rule
        det = d2x * d1y - d1x * d2y
        rx, ry = q2x - q1x, q2y - q1y
        apart = np.abs(det) > 1e-9
        det = np.where(apart, det, 1.0)
        t1 = (d2x * ry - d2y * rx) / det
        t2 = (d1x * ry - d1y * rx) / det
        ok = apart & (t1 > 0) & (t2 > 0)
        wx[cross] = np.where(ok, q1x + t1 * d1x, 0.0)
        wy[cross] = np.where(ok, q1y + t1 * d1y, 0.0)
        score[cross] = np.where(ok, 0.0, -np.inf)
    return wx, wy, score


#: skip the searches that :func:`_linear_empty` shows cannot succeed (off: every one runs)
_PRUNE = True
#: the linear conditions are relaxed by this much, relative to the polygon's size, before a
#: search is skipped: far more than the rounding of the search's scores
PRUNE_MARGIN = 1e-9
#: and by this much relative to the coordinates' magnitude (their rounding when w - q is formed)
_PRUNE_ROUNDING = 1e-12
#: a certificate's constant must be below this, times its weights, to count (its own rounding)
_PRUNE_EPS = 1e-12
#: a bound on |w - o| (and |t|) in the units of :func:`_linear_empty`: w lies in Q, whose
#: corners are within 0.71 of the bounding box's centre o
_REACH = 2.0
#: rows of the elimination's (rows, D, D) tables at a time
_PRUNE_BLOCK = 512


def _linear_empty(xe, ye, tight, edges, prev, bisectors):
    """(S,) whether no w meets the linear conditions of a nonobtuse fan: the search would fail.

    A fan triangle (w, a, b) on edge ab of Q has angles <= pi/2 at a and b and
    is counter-clockwise only if w lies in the strip over ab and left of it:
    three half-planes per edge (those of the angles at a tight corner c, which
    :func:`_fan_score` leaves out, are left out here too).  Every candidate
    that the search scores >= 0 meets them up to rounding, so where even their
    relaxation by :data:`PRUNE_MARGIN` is empty the search cannot succeed, and
    skipping it changes nothing.  Leaving some out only relaxes them further.

    * One tight corner: w = q_c + t b_c, the three rows per edge an interval
      in t.
    * No tight corner: the strips alone (the rows left of the edges add almost
      nothing: on the problems of ``simple_polygon(10000, 0)`` 38 of 34 400,
      for 60 % more time), by Fourier-Motzkin: y eliminated from the pairs of
      a lower and an upper bound on y (of a strip's two rows, one is each),
      then an interval in x.

    Either way an empty interval is only believed through its certificate
    (Farkas): a nonnegative combination of the relaxed rows whose w terms
    cancel and whose constant is negative (:func:`_empty_interval`), sound
    whatever the rounding of the search for it.  ``xe``, ``ye`` (S, D + 1) as
    :func:`_wrapped`, ``tight`` (S, D), ``edges`` (ex, ey, length), ``prev``
    and ``bisectors`` (bx, by) (S, D) as :func:`_centres_of` has them; rows
    with two tight corners or more are not asked about (False).  Cost O(D) per
    problem with a tight corner, O(D**2) without.
    """
    s, d = tight.shape
    out = np.zeros(s, bool)
    if not s:
        return out
    ex, ey, elen = edges
    real = elen > 0  # (the padding's edges have none)
    # positions relative to the bounding box's centre, in units of its size
    lo_x, hi_x = xe.min(axis=1), xe.max(axis=1)
    lo_y, hi_y = ye.min(axis=1), ye.max(axis=1)
    size = np.maximum(np.maximum(hi_x - lo_x, hi_y - lo_y), 1e-300)
    ox, oy = 0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y)
    big = np.maximum(np.abs(xe).max(axis=1), np.abs(ye).max(axis=1))
    delta = (PRUNE_MARGIN + _PRUNE_ROUNDING * big / size)[:, None]
    x = (xe - ox[:, None]) / size[:, None]
    y = (ye - oy[:, None]) / size[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        ux, uy = np.where(real, ex / elen, 0.0), np.where(real, ey / elen, 0.0)
    ax, ay = x[:, :-1], y[:, :-1]
    # the relaxed rows n . w + c >= 0 (unit normals; 0, 1 where there is none): the angle
    # at a (n = u), the angle at b (n = -u)
    c_a = np.where(real, delta - (ux * ax + uy * ay), 1.0)
    c_b = np.where(real, delta + ux * x[:, 1:] + uy * y[:, 1:], 1.0)
    n_tight = tight.sum(axis=1)
    rows = np.flatnonzero(n_tight == 1)
    if len(rows):
        ct = tight[rows].argmax(axis=1)
        at = np.arange(len(rows))
        # w = q + t b (normalised): alpha t + gamma >= 0, without the angles at c
        qx, qy = x[rows, ct, None], y[rows, ct, None]
        dx, dy = bisectors[0][rows, ct, None], bisectors[1][rows, ct, None]
        vx, vy = ux[rows], uy[rows]
        along = vx * dx + vy * dy  # u . b
        at_q = vx * qx + vy * qy  # u . q
        across = vx * dy - vy * dx  # (-uy, ux) . b
        c_left = np.where(real[rows], delta[rows] + vy * ax[rows] - vx * ay[rows], 1.0)
        alpha = np.concatenate([along, -along, across], axis=1)
        gamma = np.concatenate(
            [at_q + c_a[rows], c_b[rows] - at_q, vx * qy - vy * qx + c_left], axis=1
        )
        for col, k in ((ct, 0), (prev[rows, ct], 1)):
            alpha[at, k * d + col] = 0.0
            gamma[at, k * d + col] = 1.0
        out[rows] = _empty_interval(alpha, gamma)
    free = np.flatnonzero(n_tight == 0)
    if len(free):
        # of a strip's two rows, the lower bound on y (ny >= 0): (lx, ly, lc); the upper
        # one is (-lx, -ly, kc)
        up = uy[free] >= 0
        lx = np.where(up, ux[free], -ux[free])
        ly = np.abs(uy[free])
        lc = np.where(up, c_a[free], c_b[free])
        kc = np.where(up, c_b[free], c_a[free])
        for st in range(0, len(free), _PRUNE_BLOCK):
            b = slice(st, st + _PRUNE_BLOCK)
            out[free[b]] = _empty_strips(lx[b], ly[b], lc[b], kc[b])
    return out


def _empty_strips(lx, ly, lc, kc):
    """(S,) whether the strips lx x + ly y + lc >= 0 >= lx x + ly y - kc have no common point.

    Fourier-Motzkin on y (ly >= 0): the lower bound of strip i and the upper
    bound of strip k give ly_k row_i + ly_i row_k, free of y exactly (the
    multipliers' products cancel), with weights of at most 1 each; these pairs
    (S, D, D) are every row that the elimination keeps (a strip with ly = 0
    comes back times the other's ly).  Then :func:`_empty_interval` in x.
    """
    s = len(lx)
    wi, wk = ly[:, None, :], ly[:, :, None]  # ly_k for row i, ly_i for row k
    alpha = wi * lx[:, :, None]
    alpha -= wk * lx[:, None, :]
    gamma = wi * lc[:, :, None]
    gamma += wk * kc[:, None, :]
    return _empty_interval(alpha.reshape(s, -1), gamma.reshape(s, -1), weight=2.0)


def _empty_interval(alpha, gamma, weight=1.0):
    """(S,) whether the rows alpha x + gamma >= 0 (S, K) have no common x, certified.

    The largest lower bound m and the smallest upper bound n are found in
    floating point, then believed only if -alpha_n row_m + alpha_m row_n,
    whose x terms cancel exactly, has a constant below -:data:`_PRUNE_EPS`
    times its weights (each row's at most ``weight`` of the relaxed first
    rows); a single row whose constant is below that and its x term's reach
    (:data:`_REACH`) is a certificate too.
    """
    eps = _PRUNE_EPS * weight
    single = (gamma + np.abs(alpha) * _REACH < -eps).any(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = -gamma / alpha
    rows = np.arange(len(alpha))
    m = np.where(alpha > 0, bound, -np.inf).argmax(axis=1)
    n = np.where(alpha < 0, bound, np.inf).argmin(axis=1)
    am, an = alpha[rows, m], alpha[rows, n]
    both = (am > 0) & (an < 0)
    lhs = -an * gamma[rows, m] + am * gamma[rows, n]
    return single | (both & (lhs < eps * (an - am)))


def _bisectors(ex, ey, elen, px, py, plen):
    """(bx, by) (P, D) the unit inward bisector at every corner.

    The left normal of the sum of the unit edges in and out (the difference of
    the unit vectors to the next and the previous corner), well defined at a
    straight angle too.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        nx = ex / elen + px / plen
        ny = ey / elen + py / plen
        blen = np.sqrt(nx * nx + ny * ny)
        return -ny / blen, nx / blen


def _hopeless_of(xe, ye, tight, edges, prev, bisectors):
    """(S,) :func:`_linear_empty` on the rows with at most one tight corner, False elsewhere."""
    out = np.zeros(len(xe), bool)
    few = np.flatnonzero(tight.sum(axis=1) <= 1)
    if len(few):
        out[few] = _linear_empty(
            xe[few],
            ye[few],
            tight[few],
            tuple(t[few] for t in edges),
            prev[few],
            tuple(t[few] for t in bisectors),
        )
    return out


def _hopeless(xe, ye, count):
    """(S,) the convex polygons (:func:`_wrapped`) whose search :func:`_centres_of` skips.

    As it decides (its turns, tight corners and bisectors), whatever :data:`_PRUNE`.
    """
    (sine, cosine), (ex, ey, elen), (px, py, plen), prev = _turns(xe, ye, count)
    tight = np.isfinite(sine) & (sine < TIGHT) & (cosine > 0)
    bx, by = _bisectors(ex, ey, elen, px, py, plen)
    return _hopeless_of(xe, ye, tight, (ex, ey, elen), prev, (bx, by))


def _fan_ok(xe, ye, count, wx, wy):
    """(S,) whether the fans from w pass simplify's test of its triangles, and have no sliver.

    :func:`~.simplify._shapely` (counter-clockwise, not obtuse beyond the
    capped rounding slack) on the fan's triangles, polygons of one size together.
    """
    ok = np.zeros(len(xe), bool)
    for d in np.unique(count).tolist():
        sel = np.flatnonzero(count == d)
        fx = np.concatenate([xe[sel, :d], wx[sel, None]], axis=1)
        fy = np.concatenate([ye[sel, :d], wy[sel, None]], axis=1)
        fan = np.array([(i, (i + 1) % d, d) for i in range(d)], dtype=np.intp)
        ok[sel] = simp._shapely(fx, fy, fan).all(axis=1)
    return ok & ~_slivers(xe, ye, count, wx, wy)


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
    # (take: a fancy index of rows is several times slower)
    kept = triangles.take(keep, axis=0)
    used = np.zeros(len(points), bool)
    used[kept.ravel()] = True
    used |= protected
    touched = np.zeros(len(points), bool)
    touched[kept[keep >= m].ravel()] = True
    new_index = np.cumsum(used, dtype=np.int64)
    new_index -= 1
    return (
        points[used],
        new_index.take(kept),
        labels.take(keep),
        used,
        touched[used],
    )
