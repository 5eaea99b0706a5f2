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

A small polygon (:data:`TRIPLES_MAX` sides at most, most of the polygons of
the later levels) skips the samples: every triple of its sides has at most
two disks tangent to them in the region's way, found in closed form
(:func:`~nonobtuse.geometry.constructions.apollonius_roots`) and polished
by Newton, and the valid one that ranks first is taken (:func:`_enumerated`).
Its Delaunay triangulation cost more than all of that (qhull takes some 6
microseconds a sample, and a five-sided polygon has about 20 samples).

The search runs on many polygons at once (:func:`find_split_disks`: the
regions of one level of the recursion): the samples, circumcircles, rankings,
Newton solves and distance checks of all of them are a few numpy operations on
one table of sides, and only the Delaunay triangulation runs per polygon.
Each polygon's disk is the one it would get alone.

A big polygon's Delaunay triangulation holds far more valid disks than the one
it needs: it gets many disjoint ones in one round (:func:`_many_disks`,
:func:`split_polygon_many`), so that the recursion is a few levels deep instead
of O(log m) levels that each sample and triangulate every side again.
"""

from __future__ import annotations

import math
from itertools import chain

import numpy as np
import shapely
from scipy.spatial import ConvexHull, Delaunay, QhullError, cKDTree

from ..errors import ConstructionError
from ..geometry.constructions import apollonius_many, apollonius_roots
from .arcpolygon import (
    TWO_PI,
    Side,
    SideArrays,
    SideDistances,
    cw_angle,
    disk_boxes,
    split_side,
)

#: relative tolerance for a tangency (a disk touching a fourth side)
TANGENT_TOL = 1e-9
#: a tangency point must lie this far (relative) inside its side
EXTENT_MARGIN = 1e-9
MAX_REFINE = 10
EPS = 2.220446049250313e-16
MAX_CANDIDATES = 64
#: relative size of the noise on the samples (see :func:`_samples`)
JITTER = 1e-6
#: polygons of at least this many sides get several disks per round (:func:`_many_disks`)
MANY_MIN = 32
#: ... each of whose pieces alone has at least this many sides
MANY_GAP = 4
#: ... clear of each other by this share of their radii
MANY_MARGIN = 0.05
#: ... at most one per this many sides
MANY_SHARE = 10
#: ... validated this many at a time (see :func:`_many_disks`)
MANY_CHUNK = 512
#: :func:`_triangulate` may run qhull in a second thread (see :func:`_split_point`)
THREADS = True
#: :func:`_triangulate` uses a second thread for at least this much work per thread
#: (in samples; a polygon costs :data:`THREAD_CALL_COST` more) ...
THREAD_MIN_COST = 4000
#: ... counting this many samples' worth of fixed cost per qhull call
THREAD_CALL_COST = 40
#: a polygon with this many samples or more is triangulated in two halves at once
#: (:func:`_delaunay_halves`; simple_polygon(10^5)'s first round has 0.87 million)
HALVES_MIN_SAMPLES = 200_000
#: polygons of at most this many sides get the best of every triple of sides' disks
#: (:func:`_enumerated`) instead of the sampled Voronoi vertices' (a 5-sided one has 10
#: triples and some 20 samples, and qhull's 6 microseconds a sample are most of its cost)
TRIPLES_MAX = 8
#: ... so many polygons' triples at a time (bounds the temporaries)
TRIPLES_CHUNK = 2048
#: qhull's options: scaled, coplanar points kept, a point at infinity against cocircular ones
QHULL = "Qbb Qc Qz Q12"
#: rounds of :func:`_from_halves`'s triangulation of the samples near the cut, at most
SEAM_ROUNDS = 8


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
    their ends; every point a hair (:data:`JITTER`) off its side.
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
    pts = arr.point_at(lab, frac)
    # Samples on a line or a circle are degenerate input for qhull, which then
    # takes twice as long: a tiny fixed noise (a share of each sample's
    # distance to its side's nearer end, so graded samples stay apart) puts
    # them in general position; the Newton solve does not care.
    room = np.minimum(frac, 1.0 - frac) * lengths[lab]
    noise = np.random.default_rng(0).uniform(-1.0, 1.0, pts.shape)
    return pts + (JITTER * room)[:, None] * noise, lab


def _triangulate(pts, cuts):
    """Delaunay triangles of each polygon's samples (rows ``cuts[q]:cuts[q+1]`` of ``pts``).

    One qhull call per polygon, in local coordinates (far from the origin
    qhull loses digits).  (One call for many small polygons, each in a cell
    of a grid, is no faster: qhull's cost per point grows with the input.)
    scipy runs qhull without the GIL, so a round of many polygons is split in
    two runs of consecutive polygons of about equal cost, the second one in a
    thread (:func:`_split_point`); the triangles are the same, in polygon
    order, whatever the split.  (Measured on simple_polygon 10^4's rounds,
    2 cores shared with other work: wall 0.6-0.75 of one thread's at loads
    of 2 and 6-8, 1.0 (median of 12, 0.75-1.25) at a load of 5; the same CPU.)
    Returns (local samples, origin of each polygon, triangles as rows of ``pts``).
    """
    npts = np.diff(cuts)
    origins = np.add.reduceat(pts, cuts[:-1], axis=0) / npts[:, None]
    local = pts - np.repeat(origins, npts, axis=0)
    half = _split_point(npts) if THREADS else None
    if half is None:
        tris = _delaunay_run(local, cuts, 0, len(npts))
    else:
        from concurrent.futures import ThreadPoolExecutor

        # a pool per call (a thread start is a few tens of microseconds): one made
        # at import would not survive a fork
        with ThreadPoolExecutor(max_workers=1) as pool:
            later = pool.submit(_delaunay_run, local, cuts, half, len(npts))
            tris = _delaunay_run(local, cuts, 0, half)
            tris += later.result()
    return local, origins, np.concatenate(tris)


def _delaunay_run(local, cuts, lo, hi):
    """Triangles (as rows of ``local``) of the polygons ``lo:hi`` of :func:`_triangulate`."""
    out = []
    for q in range(lo, hi):
        pts = local[cuts[q] : cuts[q + 1]]
        if len(pts) >= HALVES_MIN_SAMPLES:
            tri = _delaunay_halves(pts)
        else:
            tri = Delaunay(pts, qhull_options=QHULL).simplices
        out.append(tri + cuts[q])
    return out


def _delaunay_halves(pts):
    """The Delaunay triangles of many samples, from two halves triangulated at once.

    The samples are cut at the median along the longer side of their box.
    A triangle of one half's triangulation whose circumcircle stays on its
    side of the cut has no sample of the other half inside either: it is
    one of the whole's.  The others are replaced by the triangles, crossing
    the cut, of the triangulation of their corners, which grow by any sample
    found inside one of those circles (:data:`SEAM_ROUNDS` times at most);
    if the result does not tile the samples' hull, qhull triangulates the
    whole.  On random points that gives exactly qhull's triangles of the
    whole; on a polygon's samples (many of them nearly cocircular, on arcs)
    it differs only where four samples are cocircular to within about 1e-6
    of the radius, in which of two diagonals is taken, and either pair of
    triples approximates the same vertex of the Voronoi diagram.  qhull
    releases the GIL: with two cores the halves run in two threads (1.3
    million samples: 8.3 s against 12.1 s).
    """
    span = pts.max(axis=0) - pts.min(axis=0)
    axis = int(span[1] > span[0])
    x = pts[:, axis]
    cut = np.partition(x, len(x) // 2)[len(x) // 2]
    halves = [np.flatnonzero(x < cut), np.flatnonzero(x >= cut)]
    try:
        return _from_halves(pts, axis, cut, halves)
    except QhullError:  # a half, or the corners near the cut, too degenerate for qhull
        return Delaunay(pts, qhull_options=QHULL).simplices


def _from_halves(pts, axis, cut, halves):
    """:func:`_delaunay_halves`'s triangles, the samples cut at ``cut`` into ``halves``."""

    def half(h):
        d = Delaunay(pts[halves[h]], qhull_options=QHULL)
        return halves[h][d.simplices], halves[h][np.unique(d.convex_hull)]

    if THREADS and _cores() >= 2:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=1) as pool:
            later = pool.submit(half, 1)
            got = [half(0), later.result()]
    else:
        got = [half(0), half(1)]
    tris = [t for t, _ in got]
    hull = np.concatenate([v for _, v in got])
    kept, corners = [], []
    for h, t in enumerate(tris):
        centre, r = _circumcircles(pts[t])
        reach = centre[:, axis] + r >= cut if h == 0 else centre[:, axis] - r <= cut
        crossing = reach | ~np.isfinite(r)
        kept.append(t[~crossing])
        corners.append(t[crossing].reshape(-1))
    near = np.zeros(len(pts), bool)
    near[np.concatenate(corners)] = True
    tree = None
    for _ in range(SEAM_ROUNDS):
        at = np.flatnonzero(near)
        if len(at) < 3:
            seam = np.zeros((0, 3), dtype=np.int64)
            break
        seam = at[Delaunay(pts[at], qhull_options=QHULL).simplices]
        centre, r = _circumcircles(pts[seam])
        lo, hi = centre[:, axis] - r, centre[:, axis] + r
        crossing = ((lo <= cut) & (hi >= cut)) | ~np.isfinite(r)
        seam, centre, r = seam[crossing], centre[crossing], r[crossing]
        # a sample of neither half's crossing triangles may lie in a circle of the
        # seam's: it joins the seam's corners, and they are triangulated again
        if tree is None:
            tree = cKDTree(pts)
        fine = np.isfinite(r)
        gap, nearest = tree.query(centre[fine], k=1)
        inside = nearest[(gap < r[fine] * (1 - 1e-9)) & ~near[nearest]]
        if not len(inside):
            break
        near[inside] = True
    out = np.concatenate(kept + [seam])
    # the triangles (none twice: a kept one's circle stays on its side, a seam
    # one's crosses) must tile the samples' hull, else qhull on the whole
    if not _tiles_hull(pts, out, hull):
        return Delaunay(pts, qhull_options=QHULL).simplices
    return out


def _tiles_hull(pts, tris, corners):
    """Whether ``tris`` have the area of the convex hull of ``pts[corners]``."""
    p = pts[tris]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum() / 2
    hull = ConvexHull(pts[corners]).volume  # in the plane, the area
    return bool(abs(area - hull) <= 1e-9 * hull)


def _split_point(npts, cores=None):
    """Where :func:`_triangulate` splits its polygons (sample counts ``npts``) in two
    runs, or None to run them all in this thread.

    Only with two cores (``cores``, by default those this process may use) and
    at least :data:`THREAD_MIN_COST` of work in each run; a polygon costs
    about :data:`THREAD_CALL_COST` samples' worth of fixed overhead (qhull's
    set-up) plus its samples.
    """
    if (_cores() if cores is None else cores) < 2 or len(npts) < 2:
        return None
    cost = np.cumsum(np.asarray(npts, dtype=np.int64) + THREAD_CALL_COST)
    # the first polygon that takes the first run to half the cost closes it
    half = int(np.searchsorted(cost, 0.5 * cost[-1])) + 1
    half = min(max(half, 1), len(npts) - 1)
    if min(cost[half - 1], cost[-1] - cost[half - 1]) < THREAD_MIN_COST:
        return None
    return half


def _cores():
    """CPU cores this process may run on."""
    import os

    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _initial_counts(arr: SideArrays):
    """Few samples to start with (refinement adds more where sides come close).

    Three a side; an arc of more than three quarter turns, four.  (One a
    side per eighth turn, which this replaced, found no better disks:
    simple_polygon 10^4 ended with 56 560 triangles against 56 053, the four
    pinned cases 0 to 8 % larger, and its 10^5 first level had 1.24 million
    even samples instead of 0.79 million.)
    """
    arcs = np.ceil(arr.sweep / (math.pi / 2)).astype(int)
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


def _touch_on_arc(x0, x1, o, rho):
    """:func:`tangency_point` on an arc of centre ``o`` and radius ``rho``, on Python floats
    (the same operations in the same order: the same doubles; numpy scalars are slow)."""
    d = math.hypot(x0 - o[0], x1 - o[1])
    return (o[0] + rho * (x0 - o[0]) / d, o[1] + rho * (x1 - o[1]) / d)


def _touch_on_line(x0, x1, u, a):
    """:func:`tangency_point` on a line through ``a`` with unit normal ``u``, on Python floats."""
    s = (x0 - a[0]) * u[0] + (x1 - a[1]) * u[1]
    return (x0 - s * u[0], x1 - s * u[1])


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
    of each side.  Returns a :class:`_Found`: every candidate, each polygon's
    in rank order.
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
    keep = _balanced(tl, m, allow[tp])
    if not keep.all():
        tl, centres, radii, tp, m = (a[keep] for a in (tl, centres, radii, tp, m))
    rank, smallest = _ranking(tl, tp, m, prefer[tp], radii)
    tp = tp[rank]
    start = np.ones(len(tp), bool)
    start[1:] = tp[1:] != tp[:-1]
    group = np.cumsum(start) - 1
    pos = np.arange(len(tp)) - np.nonzero(start)[0][group]
    return _Found(tp, tl[rank], centres[rank] + origins[tp], radii[rank], pos, smallest[rank])


def _pieces(tl, m):
    """The sizes of the three pieces that a disk on sides ``tl`` (sorted, (K, 3)) cuts off."""
    t0, t1, t2 = tl[:, 0], tl[:, 1], tl[:, 2]
    return (t1 - t0) + 2, (t2 - t1) + 2, m - t2 + t0 + 2


def _balanced(tl, m, allow):
    """(K,) the triples whose pieces are all smaller than the polygon (not three
    consecutive sides), or any triple where ``allow``."""
    s0, s1, s2 = _pieces(tl, m)
    return (np.maximum(np.maximum(s0, s1), s2) < m) | allow


def _ranking(tl, tp, m, prefer, radii):
    """The order in which the candidate triples ``tl`` of polygons ``tp`` are tried, and
    the smallest piece of each.

    By polygon, then as :func:`find_split_disk` says (with ``prefer``, the
    triple of that side and its neighbours first), the larger disk (``radii``)
    first among equals.
    """
    s0, s1, s2 = _pieces(tl, m)
    worst = np.maximum(np.maximum(s0, s1), s2)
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
    wanted = np.sort(np.stack(((prefer - 1) % m, prefer, (prefer + 1) % m), axis=1), axis=1)
    hit = (prefer >= 0) & (m >= 3) & np.all(tl == wanted, axis=1)
    free = prefer < 0
    rank = np.lexsort((-radii, worst * free, -n4 * free, n3 * free, lopsided & free, ~hit, tp))
    return rank, np.minimum(np.minimum(s0, s1), s2)


class _Found:
    """Candidates of :func:`_candidates`: polygon ``poly``, triple of sides ``triple``
    (counted from the polygon's first), approximate centre and radius, position
    ``pos`` in the polygon's ranking and ``smallest`` piece the triple cuts off."""

    __slots__ = ("poly", "triple", "centre", "radius", "pos", "smallest")

    def __init__(self, poly, triple, centre, radius, pos, smallest):
        self.poly, self.triple, self.centre, self.radius = poly, triple, centre, radius
        self.pos, self.smallest = pos, smallest

    def take(self, idx):
        return _Found(*(getattr(self, f)[idx] for f in _Found.__slots__))

    def __len__(self):
        return len(self.poly)


def _solve(arr: SideArrays, offsets, found: _Found):
    """Newton (:func:`.apollonius_many`) for every candidate; returns (disks, converged)."""
    arc, a, b = _tangency_problems(arr, offsets[found.poly][:, None] + found.triple)
    guess = np.column_stack((found.centre, found.radius))
    return apollonius_many(arc, a, b, guess)


def _tangency_problems(arr: SideArrays, rows):
    """The sides ``rows`` (K, 3) as :func:`.apollonius_many` takes them: (is_circle, a, b)."""
    arc = arr.is_arc[rows]
    a = np.where(arc[:, :, None], arr.centre[rows], arr.start[rows])
    rad = np.stack((arr.radius[rows], np.zeros(rows.shape)), axis=2)
    b = np.where(arc[:, :, None], rad, arr.normal[rows])
    return arc, a, b


def _tangency_points(arr: SideArrays, rows, x, r):
    """:func:`tangency_point` of disk (x[i], r[i]) on side ``rows[i]``, for many i."""
    o = arr.centre[rows]
    v = x - o
    d = np.hypot(v[:, 0], v[:, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        on_arc = o + arr.radius[rows][:, None] * v / d[:, None]
    u = arr.normal[rows]
    s = np.einsum("ij,ij->i", x - arr.start[rows], u)
    on_line = x - s[:, None] * u
    return np.where(arr.is_arc[rows][:, None], on_arc, on_line)


def _within_many(arr: SideArrays, rows, t):
    """:func:`_within` for many (side, point) pairs."""
    o = arr.centre[rows]
    off = (arr.angle0[rows] - np.arctan2(t[:, 1] - o[:, 1], t[:, 0] - o[:, 0])) % (2 * math.pi)
    sw = arr.sweep[rows]
    in_arc = (EXTENT_MARGIN * sw < off) & (off < sw * (1 - EXTENT_MARGIN))
    a = arr.start[rows]
    ab = arr.end[rows] - a
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.einsum("ij,ij->i", t - a, ab) / np.einsum("ij,ij->i", ab, ab)
    on_seg = (EXTENT_MARGIN < s) & (s < 1 - EXTENT_MARGIN)
    return np.where(arr.is_arc[rows], in_arc, on_seg)


def _check_disks(arr: SideArrays, dist, first, rows, disks, pc, pr, touched=True):
    """:func:`validate_disk` for many disks at once.

    Disk i (row ``disks[i]``) is tangent to sides ``rows[i]`` (three rows of
    ``arr``) of the polygon whose first row is ``first[i]``; pairs
    ``(pc[k], pr[k])`` are the disks and the other sides of their polygons to
    measure (every side within reach of the disk must be among them).
    Returns (valid, touched) where ``touched[i]`` lists the sides the valid
    disk i touches, sorted, counted from its polygon's first row (with
    ``touched`` False, only valid).
    """
    x, r = disks[:, :2], disks[:, 2]
    k = len(disks)
    flat = rows.ravel()
    c3 = np.repeat(np.arange(k), 3)
    t = _tangency_points(arr, flat, x[c3], r[c3])
    ok = _within_many(arr, flat, t).reshape(k, 3).all(axis=1)
    # the three sides of the triple are tangent by construction: not measured
    other = (pr != rows[pc, 0]) & (pr != rows[pc, 1]) & (pr != rows[pc, 2])
    pc, pr = pc[other], pr[other]
    d = dist.pairs(x[pc], pr)
    # far from the origin, rounding of the coordinates themselves dominates
    slack = r * TANGENT_TOL + 64 * EPS * (np.abs(x[:, 0]) + np.abs(x[:, 1]))
    ok[pc[d < (r - slack)[pc]]] = False
    near = d <= (r + slack)[pc]
    ec, er = pc[near], pr[near]
    if len(ec):
        t = _tangency_points(arr, er, x[ec], r[ec])
        ok[ec[~_within_many(arr, er, t)]] = False
    # one disk cannot touch the same object twice
    tc = np.concatenate((c3, ec))
    trow = np.concatenate((flat, er))
    obj = arr.obj[trow]
    order = np.lexsort((obj, tc))
    same = (tc[order][1:] == tc[order][:-1]) & (obj[order][1:] == obj[order][:-1])
    ok[tc[order][1:][same]] = False
    if not touched:
        return ok
    order = np.lexsort((trow, tc))
    tc, trow = tc[order], trow[order] - first[tc[order]]
    cuts = np.searchsorted(tc, np.arange(k + 1))
    touched = [trow[cuts[i] : cuts[i + 1]] if ok[i] else None for i in range(k)]
    return ok, touched


def _side_boxes(arr: SideArrays):
    """Bounding boxes (xmin, ymin, xmax, ymax) of the sides, exact for arcs."""
    lo = np.minimum(arr.start, arr.end)
    hi = np.maximum(arr.start, arr.end)
    arc = np.nonzero(arr.is_arc)[0]
    if len(arc):
        c, rho = arr.centre[arc], arr.radius[arc]
        for q, (ux, uy) in enumerate(((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))):
            # the arc runs clockwise from angle0 through sweep: does it pass angle q pi / 2?
            off = (arr.angle0[arc] - q * 0.5 * math.pi) % (2 * math.pi)
            has = (off <= arr.sweep[arc]) | (arr.sweep[arc] >= 2 * math.pi)
            p = c + rho[:, None] * np.array([ux, uy])
            lo[arc] = np.where(has[:, None], np.minimum(lo[arc], p), lo[arc])
            hi[arc] = np.where(has[:, None], np.maximum(hi[arc], p), hi[arc])
    return lo, hi


def _inside_box(disks, lo, hi):
    """Mask of the disks that lie in the box of all sides' boxes ``lo``, ``hi``.

    A valid disk lies inside its polygon (on the region's side of each side it
    touches, crossing none), so inside the polygon's bounding box; the margin
    (a millionth of the box) covers the tangency tolerance.
    """
    lo, hi = lo.min(axis=0), hi.max(axis=0)
    pad = 1e-6 * float((hi - lo).max())
    x, r = disks[:, :2], disks[:, 2:]
    return np.all((x - r >= lo - pad) & (x + r <= hi + pad), axis=1)


def _side_tree(lo, hi):
    """STRtree of side boxes ``lo``, ``hi`` (:func:`_side_boxes`), each a hair larger
    to cover its own rounding."""
    size = np.abs(lo).max(axis=1) + np.abs(hi).max(axis=1)
    lo, hi = lo - 1e-12 * size[:, None], hi + 1e-12 * size[:, None]
    return shapely.STRtree(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]))


def _near_pairs(tree, a, disks, pad):
    """(disk, side row) pairs with the side within ``pad[i]`` beyond disk i's radius.

    The sides are rows ``a:`` whose boxes ``tree`` holds (:func:`_side_tree`);
    a box query so that a big polygon's disks are measured against the few
    sides near each, not all of them.
    """
    reach = disks[:, 2] + pad
    q = disk_boxes(disks[:, :2], reach)
    pc, pr = tree.query(q, predicate="intersects")
    return pc, pr + a


def find_split_disks(arr: SideArrays, offsets, allow_consecutive, prefer, *, many=False):
    """:func:`find_split_disk` for several arc polygons at once.

    Polygon q is rows ``offsets[q]:offsets[q+1]`` of ``arr``;
    ``allow_consecutive`` (bools) and ``prefer`` (side indices or None) are
    per polygon.  Returns per polygon ``((x, y, r), touched sides)``, or None
    where no disk is found after refining the samples :data:`MAX_REFINE`
    times.  Each polygon gets the disk it would get alone (the same
    candidates, tried in the same order).  Cost: a Delaunay triangulation per
    polygon, and a fixed number of numpy operations on all of them together
    per refinement and per candidate tried; the polygons of at most
    :data:`TRIPLES_MAX` sides take their disks from all triples of their sides
    instead (:func:`_enumerated`), and only those left without one go on to
    the samples.

    With ``many``, a polygon of at least :data:`MANY_MIN` sides gets a list
    of disjoint disks (:func:`_many_disks`), the first one the disk it would
    get alone; the others get a list of one.
    """
    offsets = np.asarray(offsets, dtype=np.int64)
    results: list = [None] * (len(offsets) - 1)
    todo = np.arange(len(offsets) - 1)
    allow = np.asarray(allow_consecutive, dtype=bool)
    pref = np.array([-1 if p is None else p for p in prefer], dtype=np.int64)
    small = np.flatnonzero(np.diff(offsets) <= TRIPLES_MAX)
    if len(small):
        got = _enumerated(arr, offsets, small, allow[small], pref[small])
        for q, res in got.items():
            results[q] = [res] if many else res
        # the rest (and any small one without a valid disk) from samples
        rest = np.array([q for q in todo.tolist() if results[q] is None], dtype=np.int64)
        if not len(rest):
            return results
        if len(rest) < len(todo):
            rows, offsets = _polygon_rows(offsets, rest)
            arr = arr.take(rows)
            todo, allow, pref = rest, allow[rest], pref[rest]
    counts = _initial_counts(arr)
    lengths = arr.lengths()
    for attempt in range(MAX_REFINE):
        poly, prev, nxt = _rings(offsets)
        pts, lab = _samples(arr, counts, lengths, poly, prev, nxt)
        cuts = np.concatenate(([0], np.cumsum(np.bincount(poly[lab], minlength=len(todo)))))
        local, origins, tri = _triangulate(pts, cuts)
        found = _candidates(local, origins, tri, lab, poly, offsets, allow, pref)
        sizes = np.diff(offsets)
        big = (sizes >= MANY_MIN) & ~allow & (pref < 0) if many else np.zeros(len(todo), bool)
        dist = SideDistances(arr)
        alone = ~big[found.poly] & (found.pos < MAX_CANDIDATES)
        done = _try_candidates(arr, dist, offsets, allow, found.take(alone))
        for q in np.nonzero(big)[0].tolist():
            res = _many_disks(arr, dist, offsets, q, found.take(found.poly == q))
            if res is not None:
                done[q] = res
        for q, res in done.items():
            results[todo[q]] = [res] if many and not big[q] else res
        left = [q for q in range(len(todo)) if q not in done]
        if not left or attempt + 1 == MAX_REFINE:
            break
        # a polygon whose candidates all failed tries again with finer samples
        new_counts = []
        for q in left:
            a, z = offsets[q], offsets[q + 1]
            mine = slice(cuts[q], cuts[q + 1])
            new_counts.append(_refine(z - a, counts[a:z], local[mine], lab[mine] - a, lengths[a:z]))
        rows_all, offsets = _polygon_rows(offsets, np.array(left, dtype=np.int64))
        arr, counts, lengths = arr.take(rows_all), np.concatenate(new_counts), lengths[rows_all]
        todo, allow, pref = todo[left], allow[left], pref[left]
    return results


def _polygon_rows(offsets, polys):
    """The rows of polygons ``polys`` (in that order) and their offsets among those rows."""
    sizes = np.diff(offsets)[polys]
    shift = offsets[polys] - np.cumsum(sizes) + sizes
    return np.repeat(shift, sizes) + np.arange(sizes.sum()), np.concatenate(([0], np.cumsum(sizes)))


def _enumerated(arr: SideArrays, offsets, polys, allow, prefer):
    """The split disks of small polygons, from every triple of their sides.

    For each polygon ``polys[i]`` (rows ``offsets[q]:offsets[q + 1]`` of
    ``arr``, at most :data:`TRIPLES_MAX` of them): every triple of its sides
    that :func:`_balanced` admits, both disks tangent to them in the
    region's way (:func:`~nonobtuse.geometry.constructions.apollonius_roots`,
    polished by Newton), validated as the sampled candidates are; the first
    valid one in :func:`_ranking`'s order wins.  A valid disk is an empty
    disk tangent to three sides, a vertex of the polygon's Voronoi diagram:
    the sampled search's candidates are among these, so it finds no disk
    this does not (it may miss one that samples too sparse hide).  Returns
    {polygon: (disk, touched sides)}; polygons without a valid disk are left out.
    """
    done: dict[int, tuple] = {}
    dist = SideDistances(arr)
    sizes = np.diff(offsets)
    side_lo, side_hi = _side_boxes(arr)
    starts = offsets[:-1][sizes > 0]
    box_lo = np.full((len(sizes), 2), np.inf)
    box_hi = np.full((len(sizes), 2), -np.inf)
    box_lo[sizes > 0] = np.minimum.reduceat(side_lo, starts, axis=0)
    box_hi[sizes > 0] = np.maximum.reduceat(side_hi, starts, axis=0)
    for start in range(0, len(polys), TRIPLES_CHUNK):
        part = slice(start, start + TRIPLES_CHUNK)
        qs, al, pf = polys[part], allow[part], prefer[part]
        tl_parts, tp_parts = [], []
        for m in np.unique(sizes[qs]).tolist():
            mine = np.flatnonzero(sizes[qs] == m)
            t = _triples(m)
            tl_parts.append(np.tile(t, (len(mine), 1)))
            tp_parts.append(np.repeat(mine, len(t)))
        tl, tp = np.concatenate(tl_parts), np.concatenate(tp_parts)
        m = sizes[qs][tp]
        keep = _balanced(tl, m, al[tp])
        tl, tp, m = tl[keep], tp[keep], m[keep]
        first = offsets[qs][tp]
        rows = first[:, None] + tl
        arc, a, b = _tangency_problems(arr, rows)
        roots, real = apollonius_roots(arc, a, b)
        # both roots of each triple, in the polygon's box (a valid disk lies inside
        # the polygon), polished
        cand, j = np.nonzero(real)
        guess = roots[cand, j]
        lo, hi = box_lo[qs[tp[cand]]], box_hi[qs[tp[cand]]]
        pad = 1e-6 * (hi - lo).max(axis=1, keepdims=True)
        inside = np.all((guess[:, :2] - guess[:, 2:] >= lo - pad), axis=1) & np.all(
            guess[:, :2] + guess[:, 2:] <= hi + pad, axis=1
        )
        cand, guess = cand[inside], guess[inside]
        disks, conv = apollonius_many(arc[cand], a[cand], b[cand], guess)
        cand, disks = cand[conv], disks[conv]
        # tangent within the three sides first (most are not), then every side
        flat = rows[cand].ravel()
        c3 = np.repeat(np.arange(len(cand)), 3)
        t = _tangency_points(arr, flat, disks[c3, :2], disks[c3, 2])
        within = _within_many(arr, flat, t).reshape(-1, 3).all(axis=1)
        cand, disks = cand[within], disks[within]
        if not len(cand):
            continue
        ok = _check_all(arr, dist, first[cand], m[cand], rows[cand], disks)
        good = np.flatnonzero(ok)
        if not len(good):
            continue
        c = cand[good]
        rank, _ = _ranking(tl[c], tp[c], m[c], pf[tp[c]], disks[good, 2])
        win = rank[np.concatenate(([True], tp[c][rank][1:] != tp[c][rank][:-1]))]
        w, cw = good[win], c[win]
        _, touched = _check_all(arr, dist, first[cw], m[cw], rows[cw], disks[w], touched=True)
        for i, q in enumerate(qs[tp[cw]].tolist()):
            done[q] = (tuple(disks[w[i]].tolist()), touched[i])
    return done


def _check_all(arr: SideArrays, dist, first, m, rows, disks, touched=False):
    """:func:`_check_disks` of each disk against every side of its polygon (``m`` sides
    from row ``first``)."""
    at = np.concatenate(([0], np.cumsum(m)))
    pc = np.repeat(np.arange(len(m)), m)
    pr = np.arange(at[-1]) - np.repeat(at[:-1] - first, m)
    return _check_disks(arr, dist, first, rows, disks, pc, pr, touched)


_TRIPLES: dict[int, np.ndarray] = {}


def _triples(m):
    """(C(m, 3), 3) every triple i < j < k of m sides."""
    t = _TRIPLES.get(m)
    if t is None:
        i, j, k = np.meshgrid(np.arange(m), np.arange(m), np.arange(m), indexing="ij")
        sel = (i < j) & (j < k)
        t = _TRIPLES[m] = np.stack((i[sel], j[sel], k[sel]), axis=1)
    return t


def _try_candidates(arr, dist, offsets, allow, found: _Found):
    """Solve and validate each polygon's candidates in order; the first valid one wins.

    Round k tries the k-th candidate of every polygon not decided yet, all of
    them together (one vectorised Newton solve and validation; ``dist``: the
    :class:`SideDistances` of ``arr``).  Returns {polygon: (disk, touched sides)}.
    """
    done: dict[int, tuple] = {}
    if not len(found):
        return done
    sizes = np.diff(offsets)
    k = 0
    trial = found.take(found.pos == 0)
    while len(trial):
        disks, conv = _solve(arr, offsets, trial)
        trial, disks = trial.take(conv), disks[conv]
        if len(trial):
            first = offsets[trial.poly]
            n = sizes[trial.poly]
            ok, touched = _check_all(
                arr, dist, first, n, first[:, None] + trial.triple, disks, touched=True
            )
            for i in np.nonzero(ok)[0].tolist():
                q = int(trial.poly[i])
                m = int(n[i])
                touch = touched[i]
                if not allow[q] and max(piece_sizes(touch.tolist(), m)) >= m:
                    continue
                done[q] = (tuple(disks[i].tolist()), touch)
        k += 1
        pick = found.pos == k
        if done:
            pick &= ~np.isin(found.poly, list(done))
        trial = found.take(pick)
    return done


def _many_disks(arr: SideArrays, dist, offsets, q, found: _Found):
    """Several disjoint split disks for one big polygon (one round of Lemma 1, many times).

    The Delaunay triangulation of a big polygon's samples gives far more valid
    disks than the one :func:`_try_candidates` picks.  The first disk is that
    one; then, in rank order, every other valid disk whose pieces alone would
    all have at least :data:`MANY_GAP` sides and that stays clear (by
    :data:`MANY_MARGIN` of the radii) of the disks taken so far, up to one per
    :data:`MANY_SHARE` sides.  Disjoint disks inside the polygon do not cross,
    so adding them one after the other gives the same pieces in any order, and
    each one is tangent, in the piece it lies in, to the three sides it touches
    here, not all consecutive (a gap of the disk holds at least one side of the
    polygon or an arc of a disk taken before): Lemma 1's count of at most
    m - 4 disks holds.  Returns a list of (disk, touched sides), or None if no
    candidate is valid.
    """
    a, z = int(offsets[q]), int(offsets[q + 1])
    m = z - a
    pool = found.take((found.pos < MAX_CANDIDATES) | (found.smallest >= MANY_GAP))
    disks, conv = _solve(arr, offsets, pool)
    lo, hi = _side_boxes(arr.take(np.arange(a, z)))
    # Newton's far-off solutions (huge disks on nearly parallel sides) are not
    # valid; dropped first, as their boxes would meet every side's in the query
    keep = conv & _inside_box(disks, lo, hi)
    pool, disks = pool.take(keep), disks[keep]
    if not len(pool):
        return None
    tree = _side_tree(lo, hi)
    limit = max(1, m // MANY_SHARE)
    # The candidates are taken greedily in rank order, each unless it comes
    # close to one taken before; they are validated a chunk at a time, and
    # only those not already blocked (many valid disks are near copies of one
    # another: the big ones near a star's centre, each within reach of
    # thousands of sides, are blocked by the first of them)
    taken: list[int] = []
    out: list[tuple] = []
    grown = disks[:, 2] * (1 + MANY_MARGIN)
    for start in range(0, len(pool), MANY_CHUNK):
        idx = np.arange(start, min(start + MANY_CHUNK, len(pool)))
        if taken:
            # a fit's pieces are pieces of its triple's, or smaller
            idx = idx[pool.smallest[idx] >= MANY_GAP]
            idx = idx[~_close_to(disks, grown, idx, np.array(taken))]
            if not len(idx):
                continue
        sub = disks[idx]
        slack = sub[:, 2] * TANGENT_TOL + 64 * EPS * np.abs(sub[:, :2]).sum(axis=1)
        pc, pr = _near_pairs(tree, a, sub, 2 * slack)
        first = np.full(len(idx), a)
        ok, touched = _check_disks(arr, dist, first, a + pool.triple[idx], sub, pc, pr)
        # pairs of this chunk's disks closer than the margin
        i, j = _close_pairs(disks[idx, :2], grown[idx])
        cuts = np.searchsorted(i, np.arange(len(idx) + 1))
        blocked = np.zeros(len(idx), bool)
        for c in np.nonzero(ok)[0].tolist():
            if blocked[c]:
                continue
            pieces = piece_sizes(touched[c].tolist(), m)
            if not taken:
                # the disk the polygon would get alone: the first valid one of its ranking
                if pool.pos[idx[c]] >= MAX_CANDIDATES:
                    return None
                if max(pieces) >= m:
                    continue
            elif min(pieces) < MANY_GAP:
                continue
            taken.append(int(idx[c]))
            out.append((tuple(sub[c].tolist()), touched[c]))
            if len(out) > 1 and len(out) >= limit:
                return out
            blocked[j[cuts[c] : cuts[c + 1]]] = True
    return out or None


def _close_pairs(x, r):
    """Pairs (i, j), i != j, of disks (x[i], r[i]) that overlap, sorted by i
    (box query, then exact)."""
    boxes = disk_boxes(x, r)
    i, j = shapely.STRtree(boxes).query(boxes, predicate="intersects")
    close = (i != j) & (np.hypot(*(x[i] - x[j]).T) < r[i] + r[j])
    i, j = i[close], j[close]
    order = np.argsort(i, kind="stable")
    return i[order], j[order]


def _close_to(disks, grown, idx, taken):
    """Mask of the disks ``idx`` that overlap one of the disks ``taken``, each grown to
    radius ``grown``."""
    x, r = disks[taken, :2], grown[taken]
    tree = shapely.STRtree(disk_boxes(x, r))
    y, s = disks[idx, :2], grown[idx]
    i, j = tree.query(disk_boxes(y, s))
    close = np.hypot(*(y[i] - x[j]).T) < s[i] + r[j]
    out = np.zeros(len(idx), bool)
    out[i[close]] = True
    return out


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
    tangency points).  The numbers are those of :func:`tangency_point`,
    :func:`.split_side` and :func:`.cw_angle`, as Python floats; each
    tangency point's direction from the disk's centre is found once, for the
    arcs on both sides of it.  Cost: O(m) list work, a few microseconds per
    tangency.
    """
    # the points lie on the touched sides: the radius is not needed
    x0, x1 = disk[0], disk[1]
    touch = sorted(int(j) for j in touch)
    k = len(touch)
    points: list[tuple[float, float]] = []
    centres: list[tuple[float, float] | None] = []
    for j in touch:
        # tangency_point, the same operations in the same order, on Python floats
        # (``item``: numpy scalars are slow)
        row = first + j
        if arr.is_arc.item(row):
            o = (arr.centre.item(row, 0), arr.centre.item(row, 1))
            points.append(_touch_on_arc(x0, x1, o, arr.radius.item(row)))
            centres.append(o)
        else:
            u = (arr.normal.item(row, 0), arr.normal.item(row, 1))
            a = (arr.start.item(row, 0), arr.start.item(row, 1))
            points.append(_touch_on_line(x0, x1, u, a))
            centres.append(None)
    halves = [split_side(sides[j], points[q], centres[q]) for q, j in enumerate(touch)]
    # cw_angle(x, tb, ta) is the difference of the two points' directions from x
    angles = [math.atan2(t[1] - x1, t[0] - x0) for t in points]
    pieces = []
    for q in range(k):
        a, b = touch[q], touch[(q + 1) % k]
        ta, tb = points[q], points[(q + 1) % k]
        body = [halves[q][1]]
        body += sides[a + 1 : b] if a < b else sides[a + 1 :] + sides[:b]
        body.append(halves[(q + 1) % k][0])
        sweep = (angles[(q + 1) % k] - angles[q]) % TWO_PI
        body.append(Side(disk_index, -1, tb, ta, sweep or TWO_PI))
        pieces.append(body)
    return pieces, points


def split_polygon_many(sides, arr: SideArrays, placed, first=0):
    """The pieces of an arc polygon cut by several disjoint disks.

    ``placed``: (disk index, (x, y, r), touched sides) per disk.  The pieces
    are the faces of the polygon's boundary and the disks: from a tangency
    point along the boundary to the next tangency point (of disk E), then
    clockwise along E's arc back to E's tangency point before that one, and
    along the boundary again, until the walk closes.  With one disk these are
    the pieces of :func:`split_polygon`.  Returns (pieces, kept) where
    ``kept[q][i]`` is the polygon's side that side i of piece q is (the rows
    ``first``.. of ``arr`` hold the polygon's arrays), or -1 for a new side
    (a cut side or an arc).  The pieces are ordered by their first tangency
    point along the boundary.
    """
    m = len(sides)
    # the polygon's rows as Python floats, read once
    rows_of = slice(first, first + m)
    is_arc = arr.is_arc[rows_of].tolist()
    centre = [tuple(c) for c in arr.centre[rows_of].tolist()]
    radius, normal = arr.radius[rows_of].tolist(), arr.normal[rows_of].tolist()
    start, end = arr.start[rows_of].tolist(), arr.end[rows_of].tolist()
    # every tangency point: (side, position along it, disk, point)
    events = []
    for p, (_, disk, touch) in enumerate(placed):
        x0, x1 = disk[0], disk[1]
        for j in touch:
            j = int(j)
            if is_arc[j]:
                t = _touch_on_arc(x0, x1, centre[j], radius[j])
                at = cw_angle(centre[j], sides[j].start, t)
            else:
                (a0, a1), (b0, b1) = start[j], end[j]
                t = _touch_on_line(x0, x1, normal[j], start[j])
                at = float((t[0] - a0) * (b0 - a0) + (t[1] - a1) * (b1 - a1))
            events.append((j, at, p, t))
    events.sort(key=lambda e: (e[0], e[1]))
    n = len(events)
    # each disk's tangency points in boundary order: the one before each
    before = [0] * n
    last: dict[int, int] = {}
    for e in range(n):
        p = events[e][2]
        if p in last:
            before[e] = last[p]
        last[p] = e
    # ... and before a disk's first one, its last
    firsts: dict[int, int] = {}
    for e in range(n):
        firsts.setdefault(events[e][2], e)
    for p, e in firsts.items():
        before[e] = last[p]
    pieces, kept = [], []
    seen = [False] * n
    for e0 in range(n):
        if seen[e0]:
            continue
        body: list[Side] = []
        rows: list[int] = []
        e = e0
        while not seen[e]:
            seen[e] = True
            f = (e + 1) % n
            j, _, _, t = events[e]
            k, _, p, u = events[f]
            centre_j = centre[j] if is_arc[j] else None
            tail = split_side(sides[j], t, centre_j)[1]
            if j == k and f != 0:
                # two tangency points on one side: the piece of it between them
                body.append(split_side(tail, u, centre_j)[0])
                rows.append(-1)
            else:
                centre_k = centre[k] if is_arc[k] else None
                body.append(tail)
                between = range(j + 1, k) if j < k else [*range(j + 1, m), *range(k)]
                body += [sides[i] for i in between]
                rows.append(-1)
                rows += between
                body.append(split_side(sides[k], u, centre_k)[0])
                rows.append(-1)
            g = before[f]
            v = events[g][3]
            index, disk, _ = placed[p]
            x = (disk[0], disk[1])
            body.append(Side(index, -1, u, v, cw_angle(x, u, v) or 2 * math.pi))
            rows.append(-1)
            e = g
        pieces.append(body)
        kept.append(rows)
    return pieces, kept


def piece_rows_many(kept, first, new):
    """Table rows of the pieces of :func:`split_polygon_many`, for :func:`gather_rows`.

    The polygon's sides are rows ``first``.. of a table; the pieces' new sides
    follow from row ``new`` on, piece after piece in order.  Returns one array
    of rows per piece.
    """
    sizes = [len(rows) for rows in kept]
    r = np.fromiter(chain.from_iterable(kept), np.int64, sum(sizes))
    fresh = r < 0
    r[~fresh] += first
    # the new sides numbered in order, piece after piece
    r[fresh] = new + np.arange(np.count_nonzero(fresh))
    return np.split(r, np.cumsum(sizes[:-1])) if kept else []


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
    """The table rows of the pieces described by :func:`piece_rows` (tuples) or
    :func:`piece_rows_many` (arrays), one after the other."""
    arrays = [i for i, sp in enumerate(specs) if isinstance(sp, np.ndarray)]
    if not arrays:
        return _gather_tuples(specs)
    tuples = [i for i, sp in enumerate(specs) if not isinstance(sp, np.ndarray)]
    sizes = np.array([len(sp) if isinstance(sp, np.ndarray) else sp[4] + 3 for sp in specs])
    starts = np.cumsum(sizes) - sizes
    out = np.empty(int(sizes.sum()), np.int64)
    if tuples:
        is_tuple = np.ones(len(specs), bool)
        is_tuple[arrays] = False
        out[np.repeat(is_tuple, sizes)] = _gather_tuples([specs[i] for i in tuples])
    for i in arrays:
        out[starts[i] : starts[i] + sizes[i]] = specs[i]
    return out


def _gather_tuples(specs):
    """:func:`gather_rows` of tuple specs only (vectorised)."""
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
