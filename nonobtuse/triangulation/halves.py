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
too (:func:`~.collapse.collapse_rounds` with those as the dirty points).

The halves' meshes are conforming (every move keeps its polygon's boundary,
and the seam's points, the only ones on the halves' cut edges, stay), so the
joined one is too.  The output is the same whether the halves run in two
processes or one after the other (no fork on the platform, one core, a
failed child), and so the same on every machine: the cut depends only on the
mesh.  It differs from one collapse of the whole mesh, which takes other
moves near the seam first (on ``simple_polygon(10000, 0)``: +0.1 % triangles).
"""

from __future__ import annotations

import os
import pickle
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import collapse as col

#: meshes with fewer triangles than this are collapsed whole (a fork and the
#: joining cost about as much as half of the collapse of 40 000 triangles)
SPLIT_MIN = 200_000
#: run the first half in a forked process when two cores are usable
PROCESSES = True


def collapse_in_halves(points, triangles, kinds, protected):
    """:func:`~.collapse.collapse` of a big mesh, two halves at a time (see the module docstring).

    Same parameters and returns: the kept points in their order, the new
    points after them (the first half's, the second's, then the seam's).
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    tris = np.asarray(triangles).astype(np.int64, copy=False).reshape(-1, 3)
    labels = np.asarray(kinds, dtype=object)
    fixed = np.asarray(protected, bool)
    if len(tris) < max(SPLIT_MIN, 4):
        return col.collapse(pts, tris, labels, fixed)
    halves = _halves(pts, tris)
    seam = _seam(tris, halves, len(pts))
    jobs = [_half_problem(pts, tris, labels, fixed, seam, halves == h) for h in (0, 1)]
    done = _run_both(jobs)
    merged_pts, merged_tris, merged_labels, merged_fixed, seam_at = _join(pts, fixed, seam, done)
    out = col.collapse_rounds(
        merged_pts, merged_tris, merged_labels, merged_fixed, seam_at & ~merged_fixed
    )
    return out[0], out[1], out[2]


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


def _solve(problem):
    """A half collapsed: (points, triangles, kind codes, kind names, global index or -1)."""
    p, t, k, f, where = problem
    out_p, out_t, out_k, _, origin = col.collapse_rounds(p, t, k, f)
    names, codes = np.unique(out_k.astype(str), return_inverse=True)
    glob = np.where(origin >= 0, where[np.maximum(origin, 0)], -1)
    return out_p, out_t, codes.astype(np.int32), names, glob


def _run_both(jobs):
    """Both halves solved: the first in a forked child when that can help, else here."""
    child = _start(jobs[0]) if PROCESSES and _two_cores() and _can_fork() else None
    try:
        second = _solve(jobs[1])
    except BaseException:
        if child is not None:  # it would wait for a reader for ever
            _stop(child)
        raise
    first = _finish(child) if child is not None else None
    if first is None:
        # no child, or it failed (killed, out of memory): the same work here
        first = _solve(jobs[0])
    return [first, second]


def _two_cores():
    try:
        return len(os.sched_getaffinity(0)) >= 2
    except AttributeError:  # not on Linux
        return (os.cpu_count() or 1) >= 2


def _can_fork():
    # a fork copies only the calling thread: with other Python threads alive (a
    # Jupyter kernel's) a lock one of them holds would stay locked in the child
    return hasattr(os, "fork") and threading.active_count() == 1


@dataclass
class _Child:
    pid: int
    result: Any  # the read end of the pipe
    exitcode: int | None = None


def _start(job):
    """Fork a child that solves ``job`` and pickles the answer into a pipe.

    ``os.fork`` rather than :mod:`multiprocessing`, whose daemonic processes (a
    benchmark's, a pool's) may not have children.
    """
    read, write = os.pipe()
    try:
        pid = os.fork()
    except OSError:
        os.close(read)
        os.close(write)
        return None
    if pid == 0:  # the child: answer, and leave without the parent's clean-up
        code = 1
        try:
            os.close(read)
            with os.fdopen(write, "wb") as out:
                _child(job, out)
            code = 0
        finally:
            os._exit(code)
    os.close(write)
    return _Child(pid, os.fdopen(read, "rb"))


def _child(job, out):
    try:
        answer = ("ok", _solve(job))
    except BaseException as exc:  # reported to the parent, which redoes the work
        answer = ("failed", repr(exc))
    pickle.dump(answer, out, protocol=pickle.HIGHEST_PROTOCOL)


def _finish(child):
    """The child's answer, or None when it failed or died."""
    try:
        status, result = pickle.load(child.result)
    except (EOFError, OSError, pickle.UnpicklingError):
        status, result = "failed", None
    finally:
        child.result.close()
        _, code = os.waitpid(child.pid, 0)
        child.exitcode = os.waitstatus_to_exitcode(code)
    return result if status == "ok" else None


def _stop(child):
    import signal

    os.kill(child.pid, signal.SIGKILL)
    child.result.close()
    os.waitpid(child.pid, 0)


def _join(pts, fixed, seam, done):
    """One mesh of the two collapsed halves.

    Its points: the original points either half kept, in their order (the
    seam's are in both), then the first half's new points, then the
    second's.  Returns (points, triangles, kinds, protected, seam mask).
    """
    n = len(pts)
    kept = np.zeros(n, bool)
    for _, _, _, _, glob in done:
        kept[glob[glob >= 0]] = True
    index = np.full(n, -1)
    index[kept] = np.arange(int(kept.sum()))
    blocks_p, blocks_t, blocks_k = [pts[kept]], [], []
    start = int(kept.sum())
    for out_p, out_t, codes, names, glob in done:
        new = glob < 0
        local = np.where(new, start + np.cumsum(new) - 1, index[np.maximum(glob, 0)])
        blocks_p.append(out_p[new])
        blocks_t.append(local[out_t])
        blocks_k.append(names.astype(object)[codes])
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
