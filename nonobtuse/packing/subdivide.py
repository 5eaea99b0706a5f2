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
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from ..errors import ConstructionError
from ..geometry.constructions import CIRCLE, LINE, apollonius
from .arcpolygon import Side, SideArrays, cw_angle, split_side

#: relative tolerance for a tangency (a disk touching a fourth side)
TANGENT_TOL = 1e-9
#: a tangency point must lie this far (relative) inside its side
EXTENT_MARGIN = 1e-9
MAX_REFINE = 10
EPS = 2.220446049250313e-16
MAX_CANDIDATES = 64


def _samples(arr: SideArrays, counts):
    """Samples of every side: ``counts`` evenly spaced, plus a geometric grading.

    Where a side meets a much shorter neighbour, the neighbour's features are
    small, so extra samples at distances L/2, L/4, ... from that end reach down
    to the neighbour's size (a tiny disk next to a huge one needs them: a
    radius ratio of 1e6 costs 20 samples, not a million).
    """
    m = len(arr)
    lab = np.repeat(np.arange(m), counts)
    starts = np.cumsum(counts) - counts
    j = np.arange(len(lab)) - np.repeat(starts, counts)
    frac = (j + 0.5) / np.repeat(counts, counts)
    lengths = arr.lengths()
    spacing = lengths / counts
    extra_lab, extra_frac = [], []
    for end, nb in ((0, np.roll(lengths, 1)), (1, np.roll(lengths, -1))):
        ratio = spacing / np.maximum(nb, 1e-300)
        need = np.nonzero(ratio > 1.0)[0]
        for i in need:
            levels = min(int(np.ceil(np.log2(ratio[i]))) + 2, 60)
            f = 0.5 / counts[i] * 0.5 ** np.arange(1, levels + 1)
            extra_lab.append(np.full(levels, i))
            extra_frac.append(f if end == 0 else 1.0 - f)
    if extra_lab:
        lab = np.concatenate([lab] + extra_lab)
        frac = np.concatenate([frac] + extra_frac)
    return arr.point_at(lab, frac), lab


def _initial_counts(arr: SideArrays):
    """Few samples to start with (refinement adds more where sides come close)."""
    arcs = np.ceil(arr.sweep / (math.pi / 4)).astype(int)
    return np.where(arr.is_arc, np.maximum(arcs, 3), 3)


def _refine(arr, counts, pts, lab):
    """Double the samples of sides whose spacing exceeds the gap to a non-adjacent side."""
    m = len(arr)
    k = min(12, len(pts))
    dd, ii = cKDTree(pts).query(pts, k=k)
    other = lab[ii]
    sep = (other - lab[:, None]) % m
    far = (sep > 1) & (sep < m - 1)
    gap = np.where(far, dd, np.inf).min(axis=1)
    spacing = (arr.lengths() / counts)[lab]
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
    x = disk[:2]
    r = disk[2]
    for j in triple:
        if not _within(arr, j, tangency_point(arr, j, x, r)):
            return None
    d = arr.distances(x)
    d[list(triple)] = r
    # far from the origin, rounding of the coordinates themselves dominates
    slack = r * TANGENT_TOL + 64 * EPS * (abs(x[0]) + abs(x[1]))
    if np.any(d < r - slack):
        return None
    touch = np.nonzero(d <= r + slack)[0]
    for j in touch:
        if j not in triple and not _within(arr, j, tangency_point(arr, j, x, r)):
            return None
    # one disk cannot touch the same object twice
    objs = arr.obj[touch]
    if len(np.unique(objs)) != len(objs):
        return None
    return touch


def find_split_disk(arr: SideArrays, *, allow_consecutive=False, prefer=None):
    """A valid disk tangent to three (or more) sides of an arc polygon.

    ``prefer``: a side index; candidates tangent to it and both its neighbours
    are tried first (used to cut an awkward side out of a four-sided region).
    Returns ``(x, y, r), touched_sides``.  Raises ConstructionError if none is
    found after refining the samples :data:`MAX_REFINE` times.
    """
    m = len(arr)
    counts = _initial_counts(arr)
    for _ in range(MAX_REFINE):
        # a triple that failed from a coarse guess is retried from a finer one
        tried = set()
        pts, lab = _samples(arr, counts)
        # Delaunay in local coordinates: far from the origin qhull loses digits
        origin = pts.mean(axis=0)
        local = pts - origin
        tri = Delaunay(local, qhull_options="Qbb Qc Qz Q12").simplices
        tl = lab[tri]
        ok = (tl[:, 0] != tl[:, 1]) & (tl[:, 1] != tl[:, 2]) & (tl[:, 0] != tl[:, 2])
        tri, tl = tri[ok], np.sort(tl[ok], axis=1)
        if len(tri):
            centres, radii = _circumcircles(local[tri])
            centres = centres + origin
            fin = np.isfinite(radii)
            tri, tl, centres, radii = tri[fin], tl[fin], centres[fin], radii[fin]
            # one candidate per triple of sides: the largest circle
            order = np.lexsort((-radii, tl[:, 2], tl[:, 1], tl[:, 0]))
            tl, centres, radii = tl[order], centres[order], radii[order]
            first = np.ones(len(tl), bool)
            first[1:] = np.any(tl[1:] != tl[:-1], axis=1)
            tl, centres, radii = tl[first], centres[first], radii[first]
            sizes = np.stack(
                ((tl[:, 1] - tl[:, 0]) + 2, (tl[:, 2] - tl[:, 1]) + 2, m - tl[:, 2] + tl[:, 0] + 2),
                axis=1,
            )
            worst = sizes.max(axis=1)
            if not allow_consecutive:
                keep = worst < m
                tl, centres, radii, worst, sizes = (
                    tl[keep],
                    centres[keep],
                    radii[keep],
                    worst[keep],
                    sizes[keep],
                )
            if prefer is None:
                # Every split of an m-sided polygon into 3- and 4-sided pieces ends
                # with m - 3 four-sided regions whatever the choices, and with
                # 2D + 4 - m three-sided ones for D disks: so the fewest disks and
                # triangles come from splits that cut off no three-sided piece and
                # many four-sided ones.
                n3 = (sizes == 3).sum(axis=1)
                n4 = (sizes == 4).sum(axis=1)
                # ... but only among splits balanced enough to keep the depth O(log m)
                lopsided = worst > max(0.75 * m, 8)
                rank = np.lexsort((-radii, worst, -n4, n3, lopsided))
            else:
                around = {(prefer - 1) % m, prefer, (prefer + 1) % m}
                hit = np.array([set(t) == around for t in tl.tolist()], dtype=bool)
                rank = np.lexsort((-radii, ~hit))
            n_tried = 0
            for q in rank:
                key = tuple(tl[q])
                if key in tried:
                    continue
                tried.add(key)
                n_tried += 1
                if n_tried > MAX_CANDIDATES:
                    break
                eqs = [_side_equations(arr, j) for j in key]
                sol = apollonius(
                    [e[0] for e in eqs],
                    [e[1] for e in eqs],
                    [e[2] for e in eqs],
                    (float(centres[q][0]), float(centres[q][1]), float(radii[q])),
                )
                if sol is None:
                    continue
                touch = validate_disk(arr, key, np.array(sol))
                if touch is None:
                    continue
                if not allow_consecutive and max(piece_sizes(list(touch), m)) >= m:
                    continue
                return sol, touch
        counts = _refine(arr, counts, local, lab)
    raise ConstructionError(f"no disk tangent to three sides found in an arc polygon of {m} sides")


def split_polygon(sides, arr: SideArrays, disk_index, disk, touch):
    """The pieces of an arc polygon cut by a disk touching sides ``touch``.

    Each piece runs from one tangency point to the next along the polygon and
    closes with the arc of the new disk between them (clockwise around it).
    Returns (pieces, tangency points).
    """
    m = len(sides)
    x = (disk[0], disk[1])
    r = disk[2]
    touch = sorted(int(j) for j in touch)
    points = [tangency_point(arr, j, x, r) for j in touch]
    halves = []
    for j, t in zip(touch, points, strict=True):
        centre = tuple(arr.centre[j]) if arr.is_arc[j] else None
        halves.append(split_side(sides[j], t, centre))
    k = len(touch)
    pieces = []
    for q in range(k):
        a, b = touch[q], touch[(q + 1) % k]
        ta, tb = points[q], points[(q + 1) % k]
        body = [halves[q][1]]
        j = (a + 1) % m
        while j != b:
            body.append(sides[j])
            j = (j + 1) % m
        body.append(halves[(q + 1) % k][0])
        body.append(Side(disk_index, -1, tb, ta, cw_angle(x, tb, ta) or 2 * math.pi))
        pieces.append(body)
    return pieces, points
