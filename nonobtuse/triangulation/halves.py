"""Collapse of a big mesh in two halves, one per core, then along their seam.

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

import numpy as np

from .. import forked
from . import collapse as col

#: meshes with fewer triangles than this are collapsed whole: stage 2's mesh of a
#: 10^4-vertex polygon has about 320 000, and small ones gain little (a second of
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
        band = near[tris].any(axis=1)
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
