"""Stage 1c: recursive subdivision of arc polygons by disks (paper Lemma 1).

While an arc polygon has five or more sides we add a disk tangent to three of
its sides, not all consecutive: such a disk is centred at a vertex of the
polygon's generalised Voronoi diagram (Fig. 3) and splits the polygon into
three smaller ones, so an m-sided polygon needs at most m - 4 disks.

Finding the disk ("sampled Voronoi, exact finish"): every side is sampled,
more densely where a non-adjacent side comes close; the Delaunay triangles of
the samples whose corners come from three distinct sides approximate the
vertices of the generalised Voronoi diagram.  For each such triple we solve the
Apollonius problem exactly (Newton from the circumcentre) and validate the disk
against every side (tangent within each side's extent, overlapping none).
Candidates are tried in order of balance (the largest of the three pieces as
small as possible, as a centroid of the Voronoi tree would give), so the
recursion stays shallow.  A disk that touches more than three sides (symmetric
inputs: the disk inscribed in a regular polygon touches every edge) splits the
polygon into as many pieces, one per gap between consecutive tangencies.

The search runs on many polygons at once (:func:`find_split_disks`: the
regions of one level of the recursion): the samples, circumcircles, rankings
and distance checks of all of them are a few numpy operations on one table of
sides, and only the Delaunay triangulation and the Newton solve run per
polygon.  Each polygon's disk is the one it would get alone.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from ..errors import ConstructionError
from ..geometry.constructions import CIRCLE, LINE, apollonius
from .arcpolygon import Side, SideArrays, SideDistances, cw_angle, split_side

#: relative tolerance for a tangency (a disk touching a fourth side)
TANGENT_TOL = 1e-9
#: a tangency point must lie this far (relative) inside its side
EXTENT_MARGIN = 1e-9
MAX_REFINE = 10
EPS = 2.220446049250313e-16
MAX_CANDIDATES = 64


def _rings(offsets):
    """Polygon, previous row and next row of every row of polygons ``offsets[q]:offsets[q+1]``."""
    sizes = np.diff(offsets)
    poly = np.repeat(np.arange(len(sizes)), sizes)
    idx = np.arange(offsets[-1])
    first, last = offsets[:-1][poly], offsets[1:][poly] - 1
    return poly, np.where(idx == first, last, idx - 1), np.where(idx == last, first, idx + 1)


def _samples(arr: SideArrays, counts, lengths, poly, prev, nxt):
    """Samples of every side: ``counts`` evenly spaced, plus a geometric grading.

    Where a side meets a much shorter neighbour (rows ``prev`` and ``nxt``),
    the neighbour's features are small, so extra samples at distances L/2,
    L/4, ... from that end reach down to the neighbour's size (a tiny disk next
    to a huge one needs them: a radius ratio of 1e6 costs 20 samples, not a
    million).  ``lengths`` are the sides' lengths, ``poly`` the polygon of each
    row.  Returns (points, row of each point): each polygon's points together,
    its even samples first, then the grading at the sides' starts, then at
    their ends.
    """
    m = len(arr)
    lab = np.repeat(np.arange(m), counts)
    starts = np.cumsum(counts) - counts
    j = np.arange(len(lab)) - np.repeat(starts, counts)
    frac = (j + 0.5) / np.repeat(counts, counts)
    spacing = lengths / counts
    labs, fracs, blocks = [lab], [frac], [np.zeros(len(lab), np.int64)]
    for end, nb in ((0, lengths[prev]), (1, lengths[nxt])):
        ratio = spacing / np.maximum(nb, 1e-300)
        need = np.nonzero(ratio > 1.0)[0]
        if not len(need):
            continue
        # side i gets `levels` samples at 0.5 / counts[i] * 2^-k of its length, k = 1..levels
        levels = np.minimum(np.ceil(np.log2(ratio[need])).astype(np.int64) + 2, 60)
        group = np.repeat(np.arange(len(need)), levels)
        k = np.arange(1, len(group) + 1) - np.repeat(np.cumsum(levels) - levels, levels)
        f = (0.5 / counts[need])[group] * 0.5**k
        labs.append(need[group])
        fracs.append(f if end == 0 else 1.0 - f)
        blocks.append(np.full(len(group), end + 1))
    if len(labs) > 1:
        lab = np.concatenate(labs)
        frac = np.concatenate(fracs)
        if poly[-1] > 0:
            order = np.argsort(poly[lab] * 3 + np.concatenate(blocks), kind="stable")
            lab, frac = lab[order], frac[order]
    return arr.point_at(lab, frac), lab


def _initial_counts(arr: SideArrays):
    """Few samples to start with (refinement adds more where sides come close)."""
    arcs = np.ceil(arr.sweep / (math.pi / 4)).astype(int)
    return np.where(arr.is_arc, np.maximum(arcs, 3), 3)


def _refine(m, counts, pts, lab, lengths):
    """Double the samples of sides whose spacing exceeds the gap to a non-adjacent side.

    For one polygon of m sides: ``lab`` are the sides (0..m-1) of the samples ``pts``.
    """
    k = min(12, len(pts))
    dd, ii = cKDTree(pts).query(pts, k=k)
    other = lab[ii]
    sep = (other - lab[:, None]) % m
    far = (sep > 1) & (sep < m - 1)
    gap = np.where(far, dd, np.inf).min(axis=1)
    spacing = (lengths / counts)[lab]
    bad = spacing > 0.5 * gap
    flag = np.zeros(m, bool)
    flag[lab[bad]] = True
    if not flag.any():
        flag[:] = True
    new = np.where(flag, counts * 2, counts)
    return np.minimum(new, 1 << 14)


def _circumcircles(p):
    a, b, c = p[:, 0], p[:, 1], p[:, 2]
    bx, by = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    cx, cy = c[:, 0] - a[:, 0], c[:, 1] - a[:, 1]
    d = 2.0 * (bx * cy - by * cx)
    with np.errstate(divide="ignore", invalid="ignore"):
        ux = (cy * (bx * bx + by * by) - by * (cx * cx + cy * cy)) / d
        uy = (bx * (cx * cx + cy * cy) - cx * (bx * bx + by * by)) / d
    return np.column_stack((a[:, 0] + ux, a[:, 1] + uy)), np.hypot(ux, uy)


def piece_sizes(idx, m):
    """Number of sides of each piece when a disk touches sides ``idx`` (sorted)."""
    k = len(idx)
    return [((idx[(q + 1) % k] - idx[q]) % m or m) + 2 for q in range(k)]


def _side_equations(arr: SideArrays, j):
    # plain floats: the Newton loop runs in Python, where numpy scalars are slow
    if arr.is_arc[j]:
        c = arr.centre[j]
        return CIRCLE, (float(c[0]), float(c[1])), (float(arr.radius[j]), 0.0)
    a, u = arr.start[j], arr.normal[j]
    return LINE, (float(a[0]), float(a[1])), (float(u[0]), float(u[1]))


def tangency_point(arr: SideArrays, j, x, r):
    """Where the disk (x, r) touches side j."""
    if arr.is_arc[j]:
        o = arr.centre[j]
        d = math.hypot(x[0] - o[0], x[1] - o[1])
        rho = arr.radius[j]
        return (o[0] + rho * (x[0] - o[0]) / d, o[1] + rho * (x[1] - o[1]) / d)
    u = arr.normal[j]
    s = (x[0] - arr.start[j][0]) * u[0] + (x[1] - arr.start[j][1]) * u[1]
    return (x[0] - s * u[0], x[1] - s * u[1])


def _within(arr: SideArrays, j, t):
    if arr.is_arc[j]:
        o = arr.centre[j]
        off = (arr.angle0[j] - math.atan2(t[1] - o[1], t[0] - o[0])) % (2 * math.pi)
        sw = arr.sweep[j]
        return EXTENT_MARGIN * sw < off < sw * (1 - EXTENT_MARGIN)
    a, b = arr.start[j], arr.end[j]
    ab = b - a
    s = ((t[0] - a[0]) * ab[0] + (t[1] - a[1]) * ab[1]) / (ab @ ab)
    return EXTENT_MARGIN < s < 1 - EXTENT_MARGIN


def validate_disk(arr: SideArrays, triple, disk):
    """Tangent sides (sorted) of a candidate disk, or None if it is not valid.

    Valid means: tangent to the sides of ``triple`` within their extents, and
    at distance >= r from every other side, up to :data:`TANGENT_TOL`; sides
    at distance r (within the tolerance) are extra tangencies, also required to
    touch within their extents.
    """
    return _validate(arr, 0, triple, disk, SideDistances(arr)(disk[:2]))


def _validate(arr: SideArrays, first, triple, disk, d):
    """:func:`validate_disk` for the polygon of rows ``first``.. of ``arr`` (``triple``
    and the result count from ``first``), given the distances ``d`` from the disk's
    centre to its sides."""
    x = disk[:2]
    r = disk[2]
    for j in triple:
        if not _within(arr, first + j, tangency_point(arr, first + j, x, r)):
            return None
    d[list(triple)] = r
    # far from the origin, rounding of the coordinates themselves dominates
    slack = r * TANGENT_TOL + 64 * EPS * (abs(x[0]) + abs(x[1]))
    if (d < r - slack).any():
        return None
    touch = np.nonzero(d <= r + slack)[0]
    for j in touch:
        if j not in triple and not _within(arr, first + j, tangency_point(arr, first + j, x, r)):
            return None
    # one disk cannot touch the same object twice
    objs = arr.obj[first + touch].tolist()
    if len(set(objs)) != len(objs):
        return None
    return touch


def _candidates(local, origins, tri, lab, poly, offsets, allow, prefer):
    """Candidate triples of sides from the Delaunay triangles of the samples, best first.

    One candidate per triple of distinct sides (the largest circumcircle among
    the triangles whose corners lie on those sides), ranked within each polygon
    as :func:`find_split_disk` says.  ``local``: the samples, each polygon's
    about its ``origins`` row; ``tri``: the triangles (rows of ``local``);
    ``lab``: the side (row of the table) of each sample; ``poly``: the polygon
    of each side.  Returns (polygon, triple of sides counted from the
    polygon's first, centre, radius) per candidate, at most
    :data:`MAX_CANDIDATES` per polygon, each polygon's in rank order.
    """
    tl = lab[tri]
    ok = (tl[:, 0] != tl[:, 1]) & (tl[:, 1] != tl[:, 2]) & (tl[:, 0] != tl[:, 2])
    tri, tl = tri[ok], np.sort(tl[ok], axis=1)
    centres, radii = _circumcircles(local[tri])
    fin = np.isfinite(radii)
    if not fin.all():
        tl, centres, radii = tl[fin], centres[fin], radii[fin]
    # one candidate per triple of sides: the largest circle (rows are grouped
    # by polygon, so this sort groups the candidates by polygon too)
    order = np.lexsort((-radii, tl[:, 2], tl[:, 1], tl[:, 0]))
    tl = tl[order]
    first = np.ones(len(tl), bool)
    first[1:] = np.any(tl[1:] != tl[:-1], axis=1)
    order = order[first]
    tl, centres, radii = tl[first], centres[order], radii[order]
    tp = poly[tl[:, 0]]
    m = np.diff(offsets)[tp]
    tl = tl - offsets[:-1][tp][:, None]
    t0, t1, t2 = tl[:, 0], tl[:, 1], tl[:, 2]
    s0, s1, s2 = (t1 - t0) + 2, (t2 - t1) + 2, m - t2 + t0 + 2
    worst = np.maximum(np.maximum(s0, s1), s2)
    keep = (worst < m) | allow[tp]
    if not keep.all():
        tl, centres, radii, worst, tp, m = (a[keep] for a in (tl, centres, radii, worst, tp, m))
        s0, s1, s2 = s0[keep], s1[keep], s2[keep]
    # Every split of an m-sided polygon into 3- and 4-sided pieces ends with
    # m - 3 four-sided regions whatever the choices, and with 2D + 4 - m
    # three-sided ones for D disks: so the fewest disks and triangles come from
    # splits that cut off no three-sided piece and many four-sided ones ...
    n3 = (s0 == 3).astype(np.int64) + (s1 == 3) + (s2 == 3)
    n4 = (s0 == 4).astype(np.int64) + (s1 == 4) + (s2 == 4)
    # ... but only among splits balanced enough to keep the depth O(log m)
    lopsided = worst > np.maximum(0.75 * m, 8)
    # with ``prefer``, the triples of that side and its two neighbours first
    # instead (and the balance does not count)
    pref = prefer[tp]
    wanted = np.sort(np.stack(((pref - 1) % m, pref, (pref + 1) % m), axis=1), axis=1)
    hit = (pref >= 0) & (m >= 3) & np.all(tl == wanted, axis=1)
    free = pref < 0
    rank = np.lexsort((-radii, worst * free, -n4 * free, n3 * free, lopsided & free, ~hit, tp))
    tp = tp[rank]
    start = np.ones(len(tp), bool)
    start[1:] = tp[1:] != tp[:-1]
    group = np.cumsum(start) - 1
    pos = np.arange(len(tp)) - np.nonzero(start)[0][group]
    top = pos < MAX_CANDIDATES
    rank, tp = rank[top], tp[top]
    centres = centres[rank] + origins[tp]
    return tp.tolist(), tl[rank].tolist(), centres.tolist(), radii[rank].tolist()


def find_split_disks(arr: SideArrays, offsets, allow_consecutive, prefer):
    """:func:`find_split_disk` for several arc polygons at once.

    Polygon q is rows ``offsets[q]:offsets[q+1]`` of ``arr``;
    ``allow_consecutive`` (bools) and ``prefer`` (side indices or None) are
    per polygon.  Returns per polygon ``((x, y, r), touched sides)``, or None
    where no disk is found after refining the samples :data:`MAX_REFINE`
    times.  Each polygon gets the disk it would get alone (the same
    candidates, tried in the same order).  Cost: a Delaunay triangulation and
    a few Newton solves per polygon, and a fixed number of numpy operations on
    all of them together per refinement.
    """
    offsets = np.asarray(offsets, dtype=np.int64)
    results: list = [None] * (len(offsets) - 1)
    todo = np.arange(len(offsets) - 1)
    allow = np.asarray(allow_consecutive, dtype=bool)
    pref = np.array([-1 if p is None else p for p in prefer], dtype=np.int64)
    counts = _initial_counts(arr)
    lengths = arr.lengths()
    for attempt in range(MAX_REFINE):
        poly, prev, nxt = _rings(offsets)
        pts, lab = _samples(arr, counts, lengths, poly, prev, nxt)
        cuts = np.concatenate(([0], np.cumsum(np.bincount(poly[lab], minlength=len(todo)))))
        locals_, origins, tris = [], [], []
        for q in range(len(todo)):
            # Delaunay in local coordinates: far from the origin qhull loses digits
            p = pts[cuts[q] : cuts[q + 1]]
            origins.append(p.mean(axis=0))
            locals_.append(p - origins[-1])
            tri = Delaunay(locals_[-1], qhull_options="Qbb Qc Qz Q12").simplices
            tris.append(tri + cuts[q])
        local = np.concatenate(locals_)
        found = _candidates(
            local, np.array(origins), np.concatenate(tris), lab, poly, offsets, allow, pref
        )
        done = _try_candidates(arr, offsets, allow, found)
        for q, res in done.items():
            results[todo[q]] = res
        left = [q for q in range(len(todo)) if q not in done]
        if not left or attempt + 1 == MAX_REFINE:
            break
        # a polygon whose candidates all failed tries again with finer samples
        rows, new_counts = [], []
        for q in left:
            a, z = offsets[q], offsets[q + 1]
            mine = slice(cuts[q], cuts[q + 1])
            rows.append(np.arange(a, z))
            new_counts.append(_refine(z - a, counts[a:z], local[mine], lab[mine] - a, lengths[a:z]))
        rows_all = np.concatenate(rows)
        arr, counts, lengths = arr.take(rows_all), np.concatenate(new_counts), lengths[rows_all]
        offsets = np.concatenate(([0], np.cumsum([len(r) for r in rows])))
        todo, allow, pref = todo[left], allow[left], pref[left]
    return results


def _try_candidates(arr, offsets, allow, found):
    """Solve and validate each polygon's candidates in order; the first valid one wins.

    Round k tries the k-th candidate of every polygon not decided yet, with
    the distances to the sides computed for all of them together.  Returns
    {polygon: (disk, touched sides)}.
    """
    poly, triples, centres, radii = found
    # each polygon's candidates, in rank order
    mine: dict[int, list[int]] = {}
    for c, q in enumerate(poly):
        mine.setdefault(q, []).append(c)
    done: dict[int, tuple] = {}
    dist = None
    pending = list(mine)
    k = 0
    while pending:
        trial = []
        for q in pending:
            c = mine[q][k]
            eqs = [_side_equations(arr, offsets[q] + j) for j in triples[c]]
            sol = apollonius(
                [e[0] for e in eqs],
                [e[1] for e in eqs],
                [e[2] for e in eqs],
                (centres[c][0], centres[c][1], radii[c]),
            )
            if sol is not None:
                trial.append((q, c, sol))
        if trial:
            if dist is None:
                dist = SideDistances(arr)
            # the distances from every trial disk's centre to its polygon's sides
            first = offsets[[q for q, _, _ in trial]]
            sizes = offsets[[q + 1 for q, _, _ in trial]] - first
            at = np.concatenate(([0], np.cumsum(sizes)))
            rows = np.arange(at[-1]) - np.repeat(at[:-1] - first, sizes)
            xs = np.repeat(np.array([sol[:2] for _, _, sol in trial]), sizes, axis=0)
            d = dist.pairs(xs, rows)
            for i, (q, c, sol) in enumerate(trial):
                touch = _validate(arr, first[i], triples[c], np.array(sol), d[at[i] : at[i + 1]])
                if touch is None:
                    continue
                if not allow[q] and max(piece_sizes(touch.tolist(), sizes[i])) >= sizes[i]:
                    continue
                done[q] = (sol, touch)
        k += 1
        pending = [q for q in pending if q not in done and k < len(mine[q])]
    return done


def find_split_disk(arr: SideArrays, *, allow_consecutive=False, prefer=None):
    """A valid disk tangent to three (or more) sides of an arc polygon.

    ``prefer``: a side index; candidates tangent to it and both its neighbours
    are tried first (used to cut an awkward side out of a four-sided region).
    Returns ``(x, y, r), touched_sides``.  Raises ConstructionError if none is
    found after refining the samples :data:`MAX_REFINE` times.
    """
    m = len(arr)
    (res,) = find_split_disks(arr, [0, m], [allow_consecutive], [prefer])
    if res is None:
        raise ConstructionError(no_disk_message(m))
    return res


def no_disk_message(m):
    """The error when no split disk is found in a polygon of m sides."""
    return f"no disk tangent to three sides found in an arc polygon of {m} sides"


def split_polygon(sides, arr: SideArrays, disk_index, disk, touch, first=0):
    """The pieces of an arc polygon cut by a disk touching sides ``touch``.

    Each piece runs from one tangency point to the next along the polygon and
    closes with the arc of the new disk between them (clockwise around it).
    The polygon's arrays are rows ``first``.. of ``arr``.  Returns (pieces,
    tangency points).
    """
    x = (disk[0], disk[1])
    r = disk[2]
    touch = sorted(int(j) for j in touch)
    points = [tangency_point(arr, first + j, x, r) for j in touch]
    halves = []
    for j, t in zip(touch, points, strict=True):
        centre = tuple(arr.centre[first + j]) if arr.is_arc[first + j] else None
        halves.append(split_side(sides[j], t, centre))
    k = len(touch)
    pieces = []
    for q in range(k):
        a, b = touch[q], touch[(q + 1) % k]
        ta, tb = points[q], points[(q + 1) % k]
        body = [halves[q][1]]
        body += sides[a + 1 : b] if a < b else sides[a + 1 :] + sides[:b]
        body.append(halves[(q + 1) % k][0])
        body.append(Side(disk_index, -1, tb, ta, cw_angle(x, tb, ta) or 2 * math.pi))
        pieces.append(body)
    return pieces, points


def piece_rows(pieces, first, m, touch, new):
    """Where the sides of each piece of :func:`split_polygon` are, for :func:`gather_rows`.

    The polygon's sides are rows ``first``.. of a table, and the pieces' new
    sides follow: row ``new + 3 q`` holds the first side of piece q, the next
    two its last two (the cut side and the arc).  Only those sides need arrays
    built; the others keep their rows.  Returns per piece (row of its first
    new side, first row of the polygon, m, first side kept, number kept).
    """
    touch = sorted(int(j) for j in touch)
    return [(new + 3 * q, first, m, a + 1, len(pieces[q]) - 3) for q, a in enumerate(touch)]


def gather_rows(specs):
    """The table rows of the pieces described by :func:`piece_rows`, one after the other."""
    new, first, m, a, kept = (np.array(c, dtype=np.int64) for c in zip(*specs, strict=True))
    sizes = kept + 3
    starts = np.cumsum(sizes) - sizes
    out = np.empty(int(sizes.sum()), np.int64)
    out[starts] = new
    out[starts + kept + 1] = new + 1
    out[starts + kept + 2] = new + 2
    g = np.repeat(np.arange(len(specs)), kept)
    k = np.arange(len(g)) - np.repeat(np.cumsum(kept) - kept, kept)
    out[starts[g] + 1 + k] = first[g] + (a[g] + k) % m[g]
    return out
