"""Collapse of a big mesh in two halves, one per core, then along their seam.

:func:`nonobtuse.triangulate` cuts a big packing's regions in two before
stage 2 (:func:`assemble_and_collapse_in_halves`), so that each half is
assembled and collapsed in its own process; :func:`collapse_in_halves` cuts
a mesh already assembled.  Both join the halves and run the seam's rounds
the same way (:func:`_seam_rounds`).

:mod:`.collapse` costs about 30 microseconds per triangle of the mesh that
stage 2 assembles (about 32 triangles per input vertex), in one thread: its
work holds the GIL (two threads ran at 0.93-1.00 of one's wall time).  Its
moves are local, though: each replaces the triangles of a small polygon by
others with the same boundary.  So a big mesh is cut in two halves of equal
triangle counts (by their centroids along the longer side of the bounding
box), each half is collapsed on its own with the points of the seam (those
that both halves use) protected, one of them in a forked process, and then
the joined mesh's rounds start from the seam's points, which may now move
too (:func:`~.collapse.collapse_rounds` with those as the dirty points), on
the band of triangles around the seam (:func:`_seam_rounds`).

The halves' meshes are conforming (every move keeps its polygon's boundary,
and the seam's points, the only ones on the halves' cut edges, stay), so the
joined one is too.  The output is the same whether the halves run in two
processes or one after the other (:func:`nonobtuse.forked.beside`: no fork
on the platform, one core, a failed child), and so the same on every
machine: the cut depends only on the mesh.  It differs from one collapse
of the whole mesh, which takes other moves near the seam first, by little:
on the mesh of ``benchmarks/common.simple_polygon(10000, 0)``, 56 304
triangles against 56 296, in 0.68 of the wall time (6.6 s); at 10^5
(measured on the packing of before the subdivision's halves) 574 942
against 575 016, in 0.55 of the wall time (52 s against 94 s).  On small
meshes the seam is a larger part: 0.71 to 1.12 of the whole's count on
the tests' shapes.
"""

from __future__ import annotations

from itertools import chain
from operator import attrgetter

import numpy as np

from .. import forked
from ..collector import cycle_free
from . import collapse as col
from . import simplify as simp

#: meshes with fewer triangles than this (packings whose mesh will have fewer, by
#: :func:`cut_regions`' estimate) are assembled and collapsed whole: stage 2's mesh of
#: a 10^4-vertex polygon has about 320 000, and small ones gain little (a second of
#: collapse) and lose more to the seam
SPLIT_MIN = 200_000
#: the seam's rounds run on the triangles this many rings around its points (simple
#: 10^4: 13 rounds; a round's moves reach two rings from their points)
SEAM_RINGS = 12


def collapse_in_halves(points, triangles, kinds, protected):
    """:func:`~.collapse.collapse` of a big mesh, two halves at a time (see the module docstring).

    Same parameters and returns: the kept points in their order, the new
    points after them (the first half's, the second's, then the seam's).
    """
    pts, tris, labels, fixed = col.mesh_arrays(points, triangles, kinds, protected)
    if len(tris) < max(SPLIT_MIN, 4):
        return col.collapse(pts, tris, labels, fixed)
    halves = _halves(pts, tris)
    seam = _seam(tris, halves, len(pts))
    done = _run_both(lambda h: _half_problem(pts, tris, labels, fixed, seam, halves == h))
    merged_pts, merged_tris, merged_labels, merged_fixed, seam_at = _join(pts, fixed, seam, done)
    free = seam_at & ~merged_fixed
    return _seam_rounds(merged_pts, merged_tris, merged_labels, merged_fixed, free)


#: stage 2's triangles per region, estimated before it runs (on simple_polygon 10^5:
#: 3.03 a corner region, 4.47 a three-sided one, 9.97 a four-sided one)
CORNER_TRIANGLES, THREE_SIDED_TRIANGLES, FOUR_SIDED_TRIANGLES = 3.0, 4.5, 10.0


def cut_regions(packing):
    """The halves of :func:`assemble_and_collapse_in_halves` for ``packing``: (half of
    each region, seam points), or None when its mesh will be too small to cut
    (fewer than :data:`SPLIT_MIN` triangles, estimated)."""
    table = _RegionTable(packing)
    triangles = _region_triangles(table)
    if triangles.sum() < max(SPLIT_MIN, 4):
        return None
    return _cut(packing, table, triangles)


def _cut(packing, table, triangles):
    """(half of each region, seam points) of ``packing``: its regions' ``table`` and
    their estimated ``triangles``."""
    half = _region_halves(packing, table, triangles)
    return half, _seam_points(packing, table, half)


def assemble_and_collapse_in_halves(packing, n_given, cut=None):
    """Stage 2 and :func:`~.collapse.collapse` of a big packing, two halves at a time.

    The regions are cut in two halves of about equal triangle counts, by
    where their first vertex lies along the longer side of P's box
    (:func:`_region_halves`); each half is assembled
    (:func:`.assemble.assemble` of its regions alone) and collapsed on its own,
    the first in a forked child, and the joined mesh's rounds start from the
    seam as :func:`collapse_in_halves`' do.  The points the halves share are
    the first ``n_given`` (P's vertices and the point holes: assembly numbers
    them first, and they are protected) and some of the centres and tangency
    points of the disks with regions in both halves: every radius borders two
    augmented regions, and stage 2 puts no point on a radius
    (:func:`_seam_points`).  Those are protected in the halves and matched by
    their coordinates in the join, which are the same doubles in both (the
    packing's).

    So the assembly, 3.3 s at simple_polygon(10^5), runs in the halves too,
    and the parent never holds the whole assembled mesh.  Returns (points,
    triangles, kinds, extra disks) as :func:`.assemble.assemble` then
    :func:`~.collapse.collapse` would, the extra disks in region order, and
    the assembled mesh's numbers of points and triangles; the same whether
    the child runs or not.  ``cut``: :func:`cut_regions`' answer (made here
    when None; cut even when small).
    """
    if cut is None:
        table = _RegionTable(packing)
        cut = _cut(packing, table, _region_triangles(table))
    half, seam = cut
    parts = forked.beside(
        lambda: _solve_regions(packing, np.flatnonzero(half == 0), seam, n_given),
        lambda: _solve_regions(packing, np.flatnonzero(half == 1), seam, n_given),
    )[:2]
    pts, tris, labels, fixed, dirty, shared = _join_regions(parts, n_given)
    owners = np.concatenate([p[5] for p in parts])
    extra = np.concatenate([p[4] for p in parts])[np.argsort(owners, kind="stable")]
    sizes = (sum(p[6][0] for p in parts) - shared, sum(p[6][1] for p in parts))
    return (*_seam_rounds(pts, tris, labels, fixed, dirty), extra, sizes)


class _RegionTable:
    """The packing's regions' sides in one list, with their counts and disks as arrays."""

    def __init__(self, packing):
        regions = packing.regions
        of = list(map(attrgetter("sides"), regions))
        self.sizes = np.fromiter(map(len, of), np.int64, len(regions))
        self.sides = list(chain.from_iterable(of))
        # (a generator over the sides is the quickest numpy read of a field that may be None)
        self.disk = np.fromiter(
            (-1 if s[0] is None else s[0] for s in self.sides), np.int64, len(self.sides)
        )
        self.corner = np.fromiter(map(attrgetter("vertex"), regions), np.int64, len(regions)) >= 0
        self.first = np.cumsum(self.sizes) - self.sizes


def _region_triangles(table):
    """(R,) stage 2's triangles in each region, estimated from its kind."""
    out = np.where(table.sizes == 3, THREE_SIDED_TRIANGLES, FOUR_SIDED_TRIANGLES)
    out[table.corner] = CORNER_TRIANGLES
    return out


def _region_halves(packing, table, triangles):
    """0 or 1 for each region: where its first vertex is along the longer side of P's box,
    cut where the regions' estimated ``triangles`` are half done."""
    verts = np.asarray(packing.vertices, dtype=np.float64)
    axis = int(np.ptp(verts[:, 1]) > np.ptp(verts[:, 0]))
    sides = table.sides
    key = np.fromiter((sides[j][2][axis] for j in table.first.tolist()), np.float64)
    order = np.argsort(key, kind="stable")
    done = np.cumsum(triangles[order])
    cut = int(np.searchsorted(done, 0.5 * done[-1]))
    half = np.zeros(len(key), np.int8)
    half[order[cut:]] = 1
    return half


def _seam_points(packing, table, half):
    """(S, 2) points that regions of both halves may have: the centres of the disks
    with arcs in both, and the ends of those arcs.

    The radius from a disk's centre to a tangency point borders the two
    augmented regions that meet there, and both have an arc of that disk
    ending there; a point of P's boundary that two regions share is a
    tangency point too.  (An arc's ends may be in one half only: protected
    all the same, they are free again in the seam's rounds.)
    """
    disk = table.disk
    on = np.flatnonzero(disk >= 0)
    seen = np.zeros((len(packing.disks), 2), bool)
    seen[disk[on], np.repeat(half, table.sizes)[on]] = True
    both = seen.all(axis=1)
    arcs = on[both[disk[on]]].tolist()
    sides = table.sides
    ends = [sides[j][2] for j in arcs] + [sides[j][3] for j in arcs]  # (start, end)
    centres = np.asarray(packing.disks, dtype=np.float64).reshape(-1, 3)[both, :2]
    return np.concatenate([np.array(ends, dtype=np.float64).reshape(-1, 2), centres])


def _keys(xy):
    """Each point's coordinates as one complex number (equal points, equal keys)."""
    xy = np.ascontiguousarray(xy, dtype=np.float64) + 0.0  # -0.0 is 0.0
    return xy.view(np.complex128).reshape(-1)


def _solve_regions(packing, regions, seam, n_given):
    """One half: its regions assembled and collapsed, the given and ``seam`` points protected.

    Returns (points, triangles, kinds, seam mask of the points, extra disks, their
    regions, the assembled mesh's numbers of points and triangles).
    """
    from .assemble import assembled_with_owners

    with cycle_free():
        pts, tris, kinds, extra, owners = assembled_with_owners(packing, regions=regions)
    fixed = np.zeros(len(pts), bool)
    fixed[:n_given] = True
    mine = np.isin(_keys(pts), _keys(seam))
    out_p, out_t, out_k, _, origin = col.collapse_rounds(pts, tris, kinds, fixed | mine)
    seam_out = mine[np.maximum(origin, 0)] & (origin >= 0)
    return out_p, out_t, out_k, seam_out, extra, owners, (len(pts), len(tris))


def _join_regions(parts, n_given):
    """One mesh of the two halves of :func:`assemble_and_collapse_in_halves`.

    The first half's points, then the second's that it does not have (its
    first ``n_given`` and the seam points equal to one of the first's are the
    first's).  Returns (points, triangles, kinds, protected: the first
    ``n_given``, the seam's points that are not, the number of points both have).
    """
    (pa, ta, ka, sa, *_), (pb, tb, kb, sb, *_) = parts
    index = np.full(len(pb), -1, dtype=np.int64)
    index[:n_given] = np.arange(n_given)
    a_seam, b_seam = np.flatnonzero(sa), np.flatnonzero(sb)
    keys = _keys(pa[a_seam])
    order = np.argsort(keys)
    wanted = _keys(pb[b_seam])
    at = np.minimum(np.searchsorted(keys[order], wanted), max(len(keys) - 1, 0))
    same = keys[order][at] == wanted if len(keys) else np.zeros(len(wanted), bool)
    index[b_seam[same]] = a_seam[order[at[same]]]
    new = index < 0
    index[new] = len(pa) + np.arange(int(new.sum()))
    pts = np.concatenate([pa, pb[new]])
    fixed = np.zeros(len(pts), bool)
    fixed[:n_given] = True
    dirty = np.zeros(len(pts), bool)
    dirty[a_seam] = True
    dirty[index[b_seam]] = True
    dirty &= ~fixed
    tris = np.concatenate([ta, index[tb]])
    return pts, tris, np.concatenate([ka, kb]), fixed, dirty, n_given + int(same.sum())


def _seam_rounds(pts, tris, labels, fixed, dirty):
    """The rounds from the seam's Steiner points (``dirty``), on the band of triangles
    within :data:`SEAM_RINGS` rings of them.

    Each round's bookkeeping is linear in the mesh it is given, and the seam's
    rounds move few points (simple 10^4: 13 rounds, a few hundred points
    each): on the whole joined mesh they took 0.4 s there and 2.9 s at 10^5.
    The band's outer points stay (as the seam's did for the halves).
    """
    if not dirty.any():
        return pts, tris, labels
    near = dirty.copy()
    band = np.zeros(len(tris), bool)
    for _ in range(SEAM_RINGS):
        band = simp.with_corner_in(near, tris)
        near[tris[band].ravel()] = True
    rest = ~band
    edge = _seam(tris, band.astype(np.int8), len(pts))
    p, t, k, f, where = _half_problem(pts, tris, labels, fixed, edge, band)
    solved = _solve((p, t, k, f, where), dirty[where])
    outside = _unchanged(pts, tris, labels, rest)
    merged = _join(pts, fixed, edge, [solved, outside])
    return merged[0], merged[1], merged[2]


def _unchanged(pts, tris, labels, mine):
    """The triangles ``mine`` as :func:`_solve` returns a part (none of them moved)."""
    none = np.zeros(len(pts), bool)
    p, t, k, _, where = _half_problem(pts, tris, labels, none, none, mine)
    return p, t, k, where


def _halves(pts, tris):
    """0 or 1 for each triangle: its centroid's side of the median along the box's long side."""
    span = pts.max(axis=0) - pts.min(axis=0)
    axis = int(span[1] > span[0])
    key = pts[tris[:, 0], axis] + pts[tris[:, 1], axis] + pts[tris[:, 2], axis]
    order = np.argsort(key, kind="stable")
    half = np.zeros(len(tris), np.int8)
    half[order[len(tris) // 2 :]] = 1
    return half


def _seam(tris, halves, n):
    """The points that triangles of both halves use."""
    used = [np.zeros(n, bool), np.zeros(n, bool)]
    for h in (0, 1):
        used[h][tris[halves == h].ravel()] = True
    return used[0] & used[1]


def _half_problem(pts, tris, labels, fixed, seam, mine):
    """One half's mesh, on its own points (in their order), the seam's protected."""
    sub = tris[mine]
    used = np.zeros(len(pts), bool)
    used[sub.ravel()] = True
    index = np.cumsum(used) - 1
    return pts[used], index[sub], labels[mine], (fixed | seam)[used], np.flatnonzero(used)


def _solve(problem, dirty=None):
    """A half collapsed: (points, triangles, kinds, global index or -1).

    (The kinds, an object array of a few distinct strings, pickle in
    milliseconds: pickle writes each string once.)
    """
    p, t, k, f, where = problem
    out_p, out_t, out_k, _, origin = col.collapse_rounds(p, t, k, f, dirty)
    glob = np.where(origin >= 0, where[np.maximum(origin, 0)], -1)
    return out_p, out_t, out_k, glob


def _run_both(problem):
    """Both halves solved, the first in a forked child when that can help.

    ``problem(h)`` makes half h's problem where it is solved: this process
    does not hold the child's (a tenth of a GB at 10^5 vertices).
    """
    first, second, _ = forked.beside(lambda: _solve(problem(0)), lambda: _solve(problem(1)))
    return [first, second]


def _join(pts, fixed, seam, done):
    """One mesh of the two collapsed halves.

    Its points: the original points either half kept, in their order (the
    seam's are in both), then the first half's new points, then the
    second's.  Returns (points, triangles, kinds, protected, seam mask).
    """
    n = len(pts)
    kept = np.zeros(n, bool)
    for _, _, _, glob in done:
        kept[glob[glob >= 0]] = True
    index = np.full(n, -1)
    index[kept] = np.arange(int(kept.sum()))
    blocks_p, blocks_t, blocks_k = [pts[kept]], [], []
    start = int(kept.sum())
    for out_p, out_t, out_k, glob in done:
        new = glob < 0
        local = np.where(new, start + np.cumsum(new) - 1, index[np.maximum(glob, 0)])
        blocks_p.append(out_p[new])
        blocks_t.append(local[out_t])
        blocks_k.append(out_k)
        start += int(new.sum())
    merged_pts = np.concatenate(blocks_p)
    protected = np.zeros(len(merged_pts), bool)
    protected[: len(blocks_p[0])] = fixed[kept]
    seam_at = np.zeros(len(merged_pts), bool)
    seam_at[index[seam]] = True
    return (
        merged_pts,
        np.concatenate(blocks_t),
        np.concatenate(blocks_k),
        protected,
        seam_at,
    )
