"""Shared pieces of the benchmarks: region generators, measuring, isolation, tables.

Region generators
-----------------
Every generator is a function of ``(n, seed)`` (or ``(k, seed)``) that returns a
valid :class:`nonobtuse.Region`, the same one for the same arguments on every
machine (numpy's ``default_rng``), in ``O(n log n)`` time up to ``n = 10**5``:

* :func:`star_polygon`: star-shaped about the origin; a smooth random radius with
  per-vertex noise of the size of the angular step, so the shape looks alike at
  every ``n`` (no spikes that sharpen as ``n`` grows);
* :func:`simple_polygon`: a random simple polygon that is not star-shaped, grown
  triangle by triangle from a Delaunay triangulation of random points (a random
  tree of triangles, so the polygon winds through the whole point set);
* :func:`comb`: a bar with random teeth, ``n / 4`` teeth and as many reflex
  corners;
* :func:`square_with_holes`: a square with ``k`` small random star-shaped holes,
  one per cell of a grid, so they never overlap; :func:`holes_polygon` picks
  ``k`` for a total of ``n`` vertices.

Measuring
---------
:func:`measure` times a call with ``time.perf_counter`` and reports the growth
of the process's peak resident set (``ru_maxrss``) and, optionally, the
``tracemalloc`` peak (which slows Python code down, so it is off by default).
:func:`run_isolated` runs a call in a forked child process with a hard time
limit, so a case that hangs or crashes is reported, never waited for, and every
case's peak memory is its own.

Tables
------
:func:`format_table` prints rows (dicts) as a plain-text table that is also a
markdown table; :class:`Column` says which key, header and format.
"""

from __future__ import annotations

import argparse
import csv
import math
import multiprocessing
import os
import resource
import sys
import time
import traceback
import tracemalloc
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from nonobtuse import Region

# --------------------------------------------------------------------------
# The shared directory and the CG:SHOP 2025 instances
# --------------------------------------------------------------------------

#: the categories of CG:SHOP 2025 that are polygonal regions in our sense (75 instances)
CGSHOP_CATEGORIES = ("ortho", "simple-polygon", "point-set")


def shared_dir() -> Path:
    """The ``shared`` directory that holds ``benchmarks/cgshop2025``.

    ``$NONOBTUSE_SHARED`` if set; else ``<repo>/../shared`` (the layout of the
    work tree and of CI, where a fresh clone has a copy of ``shared/`` beside
    it), else the first ``shared`` found walking up from this file.
    """
    env = os.environ.get("NONOBTUSE_SHARED")
    here = Path(__file__).resolve()
    if env:
        candidates = [Path(env)]
    else:
        candidates = [here.parents[1].parent / "shared"]
        candidates += [p / "shared" for p in here.parents if p / "shared" not in candidates]
    for c in candidates:
        if (c / "benchmarks" / "cgshop2025" / "instances").is_dir():
            return c
    raise FileNotFoundError(
        "no shared/benchmarks/cgshop2025/instances found (looked in "
        + ", ".join(str(c) for c in candidates)
        + "); set NONOBTUSE_SHARED to the directory that holds benchmarks/"
    )


def cgshop_category(uid: str) -> str:
    """The category of an instance uid: ``simple-polygon_100_cb23308c`` -> ``simple-polygon``."""
    return uid.rsplit("_", 2)[0]


@dataclass(frozen=True)
class Instance:
    """A CG:SHOP 2025 instance file and its best known solution."""

    uid: str
    category: str
    path: Path
    n_points: int
    best_triangles: int | None
    best_steiner: int | None


def cgshop_instances(categories: Sequence[str] = CGSHOP_CATEGORIES) -> list[Instance]:
    """The instances of ``categories``, sorted by category, size and uid."""
    root = shared_dir() / "benchmarks" / "cgshop2025"
    best: dict[str, dict[str, str]] = {}
    best_file = root / "best_known.csv"
    if best_file.is_file():
        with best_file.open(newline="") as f:
            best = {row["instance_uid"]: row for row in csv.DictReader(f)}
    out = []
    for path in sorted((root / "instances").glob("*.instance.json")):
        uid = path.name.split(".")[0]
        cat = cgshop_category(uid)
        if cat not in categories:
            continue
        row = best.get(uid, {})
        out.append(
            Instance(
                uid,
                cat,
                path,
                int(row.get("n_points") or uid.rsplit("_", 2)[1]),
                int(row["winner_triangles"]) if row.get("winner_triangles") else None,
                int(row["winner_steiner"]) if row.get("winner_steiner") else None,
            )
        )
    if not out:
        raise FileNotFoundError(f"no CG:SHOP instances of categories {categories} in {root}")
    out.sort(key=lambda i: (categories.index(i.category), i.n_points, i.uid))
    return out


# --------------------------------------------------------------------------
# Region generators
# --------------------------------------------------------------------------


def star_ring(
    rng: np.random.Generator,
    n: int,
    centre: Sequence[float] = (0.0, 0.0),
    radius: float = 1.0,
    roughness: float = 2.0,
    modes: int = 6,
) -> np.ndarray:
    """A random ring of ``n`` vertices, star-shaped about ``centre``, counter-clockwise.

    Vertex ``k`` sits at angle ``2 pi (k + u_k) / n`` with ``|u_k| <= 0.4``, so
    the angles increase and consecutive ones differ by less than ``pi``: the
    ring is simple and ``centre`` sees all of it.  The radius is ``radius``
    times a random Fourier series of ``modes`` low modes (between 0.5 and 1.5
    for 6 modes) times ``1 + roughness * (2 pi / n) * v_k``, ``|v_k| <= 1``:
    the edges' slopes against the circle stay bounded whatever ``n``.
    """
    k = np.arange(n)
    theta = 2.0 * np.pi * (k + 0.4 * rng.uniform(-1.0, 1.0, n)) / n
    amp = rng.uniform(0.0, 0.2, modes) / np.arange(1, modes + 1)
    phase = rng.uniform(0.0, 2.0 * np.pi, modes)
    j = np.arange(1, modes + 1)
    smooth = 1.0 + np.cos(np.outer(theta, j) + phase) @ amp
    noise = 1.0 + roughness * (2.0 * np.pi / max(n, 8)) * rng.uniform(-1.0, 1.0, n)
    r = radius * smooth * noise
    return np.asarray(centre, dtype=float) + np.c_[r * np.cos(theta), r * np.sin(theta)]


def star_polygon(n: int, seed: int = 0) -> Region:
    """A random star-shaped polygon with ``n`` vertices (see :func:`star_ring`)."""
    return Region(star_ring(np.random.default_rng(seed), n))


def simple_polygon(n: int, seed: int = 0) -> Region:
    """A random simple polygon with ``n`` vertices that is (almost surely) not star-shaped.

    Grown from one triangle of the Delaunay triangulation of random points in a
    square: repeatedly a random triangle across a boundary edge whose third
    vertex is not yet used is glued on.  Such a triangle meets the polygon only
    along that edge (triangles of a triangulation meet in shared edges and
    vertices, and its third vertex is new), so the boundary stays one simple
    cycle through every used point; no vertex is ever enclosed, since the
    triangle that would close the fan around it has no new vertex.  Expected
    ``O(n)`` after the ``O(n log n)`` Delaunay triangulation.  Coordinates are
    scaled so that the points have about unit spacing.
    """
    if n < 3:
        raise ValueError("a polygon needs at least 3 vertices")
    rng = np.random.default_rng(seed)
    m = int(1.15 * n) + 16
    while True:
        pts = rng.uniform(0.0, math.sqrt(m), (m, 2))
        ring = _grow_polygon(pts, n, rng)
        if ring is not None:
            return Region(pts[ring])
        m *= 2  # the growth got stuck early (rare): more room


def _grow_polygon(pts: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray | None:
    """Vertex indices (counter-clockwise) of a polygon of ``n`` vertices grown in ``pts``."""
    from scipy.spatial import Delaunay

    tri = Delaunay(pts)
    simp = tri.simplices.copy()
    a, b, c = (pts[simp[:, i]] for i in range(3))
    cw = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) < 0
    simp[cw] = simp[cw][:, [0, 2, 1]]
    nbr = tri.neighbors.copy()  # nbr[t, i] lies across the edge opposite vertex i
    nbr[cw] = nbr[cw][:, [0, 2, 1]]
    inside = np.zeros(len(simp), bool)
    used = np.zeros(len(pts), bool)
    start = int(rng.integers(len(simp)))
    inside[start] = True
    used[simp[start]] = True
    count = 3
    frontier = [int(t) for t in nbr[start] if t >= 0]
    while count < n and frontier:
        k = int(rng.integers(len(frontier)))
        frontier[k], frontier[-1] = frontier[-1], frontier[k]
        t = frontier.pop()
        if inside[t]:
            continue
        free = np.flatnonzero(~used[simp[t]])
        if len(free) != 1 or nbr[t, free[0]] < 0 or not inside[nbr[t, free[0]]]:
            continue  # no new vertex, or it touches the polygon at two separate vertices
        i = int(free[0])
        inside[t] = True
        used[simp[t, i]] = True
        count += 1
        frontier += [int(s) for j, s in enumerate(nbr[t]) if j != i and s >= 0 and not inside[s]]
    if count < n:
        return None
    # boundary edges of the glued triangles, directed as in their (ccw) triangles
    succ = {}
    for t in np.flatnonzero(inside):
        for i in range(3):
            s = nbr[t, i]
            if s < 0 or not inside[s]:
                succ[int(simp[t, (i + 1) % 3])] = int(simp[t, (i + 2) % 3])
    first = next(iter(succ))
    ring = [first]
    v = succ[first]
    while v != first:
        ring.append(v)
        v = succ[v]
    if len(ring) != n:  # cannot happen for a tree of triangles; guard the claim
        raise AssertionError(f"grown polygon has {len(ring)} boundary vertices, expected {n}")
    return np.array(ring)


def comb(n: int, seed: int = 0) -> Region:
    """A comb with ``n // 4`` random teeth (widths, gaps and depths) on a bar; ``n`` vertices.

    ``n mod 4`` extra vertices (180-degree corners) sit on the bar's bottom edge.
    """
    rng = np.random.default_rng(seed)
    teeth = max(2, n // 4)
    width = rng.uniform(0.5, 1.5, teeth)
    gap = rng.uniform(0.5, 1.5, teeth - 1)
    depth = rng.uniform(2.0, 8.0, teeth)
    left = np.concatenate([[0.0], np.cumsum(width[:-1] + gap)])
    right = left + width
    total = float(right[-1])
    extra = max(0, n - 4 * teeth)
    ring = [(0.0, 0.0)] + [(total * (j + 1) / (extra + 1), 0.0) for j in range(extra)]
    ring.append((total, 0.0))
    for k in range(teeth - 1, -1, -1):
        ring += [(right[k], 1.0 + depth[k]), (left[k], 1.0 + depth[k])]
        if k > 0:
            ring += [(left[k], 1.0), (right[k - 1], 1.0)]
    return Region(np.array(ring))


def square_with_holes(
    k: int,
    seed: int = 0,
    *,
    counts: Sequence[int] | None = None,
    vertex_range: tuple[int, int] = (3, 8),
) -> Region:
    """A square with ``k`` small random star-shaped holes that never overlap.

    The square is a ``g`` by ``g`` grid of unit cells (``g**2 >= 1.4 k``); each
    hole sits in its own random cell, inside a disk at least 0.05 from the cell's
    border.  Hole ``j`` has ``counts[j]`` vertices, or a random number in the
    inclusive ``vertex_range`` when ``counts`` is None.
    """
    rng = np.random.default_rng(seed)
    if counts is None:
        counts = rng.integers(vertex_range[0], vertex_range[1] + 1, k)
    elif len(counts) != k:
        raise ValueError(f"{len(counts)} hole sizes for {k} holes")
    g = max(1, math.ceil(math.sqrt(1.4 * k)))
    cells = rng.choice(g * g, size=k, replace=False)
    rho = rng.uniform(0.15, 0.4, k)
    slack = 0.45 - rho
    centres = np.c_[cells % g, cells // g] + 0.5 + slack[:, None] * rng.uniform(-1, 1, (k, 2))
    holes = []
    for m, c, r in zip(counts, centres, rho, strict=True):
        ring = star_ring(rng, int(m), roughness=0.5, modes=2)
        holes.append(c + ring * (r / np.hypot(ring[:, 0], ring[:, 1]).max()))  # inside disk (c, r)
    outer = [(0.0, 0.0), (float(g), 0.0), (float(g), float(g)), (0.0, float(g))]
    return Region(outer, holes)


def holes_polygon(n: int, seed: int = 0) -> Region:
    """A square with holes of 3 to 8 vertices, ``n`` vertices in all (``n >= 7``)."""
    rng = np.random.default_rng(seed)
    sizes: list[int] = []
    left = n - 4
    while left > 0:
        m = int(rng.integers(3, 9))
        if left - m < 3:
            m = left if left <= 8 else left - 3
        sizes.append(m)
        left -= m
    return square_with_holes(len(sizes), seed, counts=sizes)


#: family name -> generator of a region with about ``n`` vertices from a seed
FAMILIES: dict[str, Callable[[int, int], Region]] = {
    "star": star_polygon,
    "simple": simple_polygon,
    "comb": comb,
    "holes": holes_polygon,
}


def region_size(region: Region) -> int:
    """``n`` of the paper: vertices of every ring plus point holes."""
    return int(region.n_vertices + len(region.points))


def triangle_input(region: Region) -> dict[str, np.ndarray]:
    """The region as input to Shewchuk's Triangle: vertices, segments, a point in each hole."""
    import shapely

    rings = [np.asarray(region.outer, float)] + [np.asarray(h, float) for h in region.holes]
    segments, start = [], 0
    for r in rings:
        idx = np.arange(len(r)) + start
        segments.append(np.c_[idx, np.roll(idx, -1)])
        start += len(r)
    out = {
        "vertices": np.vstack(rings + [np.asarray(region.points, float).reshape(-1, 2)]),
        "segments": np.vstack(segments).astype(np.int32),
    }
    if len(region.holes):
        polys = [shapely.Polygon(h) for h in region.holes]
        out["holes"] = shapely.get_coordinates(shapely.point_on_surface(polys))
    return out


def obtuse_triangles(points: np.ndarray, triangles: np.ndarray) -> int:
    """Exact number of triangles with an obtuse angle (filtered-exact dot product signs)."""
    from nonobtuse.geometry.exact import dot_sign

    p = points[triangles]
    obtuse = np.zeros(len(triangles), bool)
    for k in range(3):
        obtuse |= np.asarray(dot_sign(p[:, (k + 1) % 3], p[:, k], p[:, (k + 2) % 3])) < 0
    return int(obtuse.sum())


# --------------------------------------------------------------------------
# Measuring
# --------------------------------------------------------------------------


def maxrss_mib(who: int = resource.RUSAGE_SELF) -> float:
    """Peak resident set of this process so far, in MiB (``ru_maxrss``); with
    ``who=RUSAGE_CHILDREN``, that of its largest finished child."""
    peak = resource.getrusage(who).ru_maxrss
    return peak / 2**20 if sys.platform == "darwin" else peak / 2**10  # bytes vs KiB


@dataclass(frozen=True)
class Measured:
    """What :func:`measure` saw: the value, seconds, and peak memory in MiB."""

    value: Any
    seconds: float
    rss_mib: float  # growth of ru_maxrss during the call (0 if below an earlier peak)
    traced_mib: float  # tracemalloc peak during the call, or nan when not traced


def measure(fn: Callable[..., Any], *args: Any, trace: bool = False, **kwargs: Any) -> Measured:
    """Call ``fn(*args, **kwargs)``; time it and note its peak memory.

    With ``trace`` the ``tracemalloc`` peak is recorded too (numpy reports its
    buffers to tracemalloc), at the price of slower Python code.
    """
    rss0 = maxrss_mib()
    if trace:
        tracemalloc.start()
        tracemalloc.reset_peak()
    t0 = time.perf_counter()
    try:
        value = fn(*args, **kwargs)
        seconds = time.perf_counter() - t0
        traced = tracemalloc.get_traced_memory()[1] / 2**20 if trace else math.nan
    finally:
        if trace:
            tracemalloc.stop()
    return Measured(value, seconds, maxrss_mib() - rss0, traced)


@dataclass(frozen=True)
class Outcome:
    """Result of :func:`run_isolated`: status 'ok', 'timeout', 'error' or 'crashed'."""

    status: str
    value: Any = None
    error: str = ""
    seconds: float = 0.0


def _child(conn, fn, args):
    try:
        conn.send(("ok", fn(*args)))
    except BaseException:  # report everything; the parent decides
        conn.send(("error", traceback.format_exc()))
    finally:
        conn.close()


def run_isolated(fn: Callable[..., Any], *args: Any, timeout: float | None = None) -> Outcome:
    """Run ``fn(*args)`` in a forked child process, killed after ``timeout`` seconds.

    ``fn`` and ``args`` reach the child by ``fork`` (no pickling); the return
    value comes back pickled.  Where ``fork`` is unavailable the call runs in
    this process, without a time limit.
    """
    t0 = time.perf_counter()
    if "fork" not in multiprocessing.get_all_start_methods():
        try:
            return Outcome("ok", fn(*args), seconds=time.perf_counter() - t0)
        except Exception:
            return Outcome("error", error=traceback.format_exc(), seconds=time.perf_counter() - t0)
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, fn, args), daemon=True)
    sys.stdout.flush()
    sys.stderr.flush()
    proc.start()
    send.close()
    try:
        if not recv.poll(timeout):
            proc.kill()
            return Outcome("timeout", error=f"over {timeout:g} s", seconds=time.perf_counter() - t0)
        try:
            status, payload = recv.recv()
        except EOFError:
            proc.join()
            return Outcome(
                "crashed",
                error=f"child exited with code {proc.exitcode}",
                seconds=time.perf_counter() - t0,
            )
    finally:
        proc.join()
        recv.close()
    seconds = time.perf_counter() - t0
    if status == "ok":
        return Outcome("ok", payload, seconds=seconds)
    return Outcome("error", error=payload, seconds=seconds)


def run_case(
    row: dict[str, Any],
    region: Region,
    case: Callable[[Region], dict[str, Any]],
    timeout: float | None,
) -> dict[str, Any]:
    """``row`` updated with ``case(region)``, run by :func:`run_isolated`, and a status.

    ``status`` is 'ok', 'timeout', 'error' or 'crashed'; ``valid`` is None
    unless the case ran, and ``error`` holds the last line of what went wrong.
    A line of progress goes to stderr (the whole traceback for an error).
    """
    label = row.get("label", row.get("family", ""))
    out = run_isolated(case, region, timeout=timeout)
    if out.status == "ok":
        row.update(out.value)
        row["status"] = "ok"
        progress(f"{label} n={row.get('n')}: {out.seconds:.2f} s, valid={row.get('valid')}")
    else:
        row.update(status=out.status, valid=None, error=out.error.strip().splitlines()[-1])
        progress(f"{label} n={row.get('n')}: {out.status} after {out.seconds:.1f} s")
        if out.status != "timeout":
            progress(out.error)
    return row


def run_series(
    family: str,
    sizes: Sequence[int],
    build: Callable[[int], Region],
    case: Callable[[Region], dict[str, Any]],
    *,
    timeout: float | None,
    size_key: str = "n",
) -> list[dict[str, Any]]:
    """Run ``case`` on ``build(size)`` for growing sizes, each in its own child process.

    The region is built here (its construction, with exact validation, is
    timed as ``region_s``) and reaches the child by ``fork``.  A case that runs
    out of ``timeout`` is killed; the larger sizes of the family are then
    skipped, with a line saying so.  Every row has ``family``, ``n_target``
    (the requested size), ``n``, ``holes``, ``status`` (as :func:`run_case`, or
    'skipped') and ``valid``, plus what ``case`` returned.  A skipped row
    holds the size under ``size_key`` ('n', or 'holes' for a count of holes).
    """
    rows: list[dict[str, Any]] = []
    skipping = False
    for size in sizes:
        if skipping:
            progress(f"{family} {size}: skipped (a smaller case ran out of {timeout:g} s)")
            skipped = {"family": family, "n_target": size, size_key: size}
            rows.append(skipped | {"status": "skipped", "valid": None})
            continue
        t0 = time.perf_counter()
        region = build(size)
        row: dict[str, Any] = {
            "family": family,
            "label": f"{family} {size}",
            "n_target": size,
            "n": region_size(region),
            "holes": len(region.holes),
            "region_s": time.perf_counter() - t0,
        }
        rows.append(run_case(row, region, case, timeout))
        skipping = row["status"] == "timeout"
    return rows


#: angle excess (radians) above which an obtuse angle is more than rounding
EXCESS_TOL = 1e-10


#: the stages of the paper, in order (a recorder may report more, e.g. a later clean-up)
STAGES = ("corners", "holes", "subdivision", "triangulation")


def triangulate_case(region: Region, trace: bool = False) -> dict[str, Any]:
    """Triangulate and verify ``region``: sizes, quality, stage times and memory.

    Stage times come from a :class:`~nonobtuse.frames.history.TimingRecorder`
    that takes only the stage marks (``stages_only``: the run builds no event
    stream, so time and memory are those of a plain ``triangulate``):
    ``<stage>_s`` for every stage it reports ('corners', 'holes',
    'subdivision', 'triangulation', which includes merging the regions'
    triangles into one mesh, and any later one), their names in ``stages``.
    ``rss_mib`` is the growth of the peak resident set during triangulate and
    verify; ``helper_rss_mib`` the peak resident set of the process that
    collapses half of a big mesh (:mod:`nonobtuse.triangulation.halves`; it
    counts the pages it shares with this one, 0 when none ran);
    ``traced_mib`` (only with ``trace``) the tracemalloc peak of a
    second, traced run.
    """
    import nonobtuse
    from nonobtuse.frames.history import TimingRecorder

    rec = TimingRecorder(stages_only=True)

    def run():
        mesh = nonobtuse.triangulate(region, recorder=rec)
        rec.stop()
        return mesh

    rss0, helper0 = maxrss_mib(), maxrss_mib(resource.RUSAGE_CHILDREN)
    m = measure(run)
    mesh = m.value
    stages = rec.stage_times()
    v = measure(mesh.verify)
    cert = v.value
    n = region_size(region)
    excess = int(np.sum(mesh.angles().max(axis=1) > np.pi / 2 + EXCESS_TOL))
    helper = maxrss_mib(resource.RUSAGE_CHILDREN)
    row = {
        "seconds": m.seconds,
        **{f"{stage}_s": stages.get(stage, 0.0) for stage in STAGES},
        **{f"{stage}_s": t for stage, t in stages.items()},
        "stages": list(stages),
        "verify_s": v.seconds,
        "rss_mib": maxrss_mib() - rss0,
        "helper_rss_mib": helper if helper > helper0 else 0.0,
        "points": mesh.n_points,
        "triangles": mesh.n_triangles,
        "triangles_per_vertex": mesh.n_triangles / n,
        "steiner_per_vertex": (mesh.n_points - n) / n,
        "disks": int(len(mesh.packing.disks) + len(mesh.centring_disks)),
        "valid": bool(cert.valid),
        "ok": bool(cert.ok(EXCESS_TOL)),
        "max_angle_excess": float(cert.max_angle_excess),
        "obtuse": int(cert.obtuse_count),
        "obtuse_share": cert.obtuse_count / max(mesh.n_triangles, 1),
        # obtuse beyond rounding: the largest angle exceeds a right angle by over EXCESS_TOL
        "excess_count": excess,
        "excess_share": excess / max(mesh.n_triangles, 1),
        "problems": "; ".join(cert.problems),
    }
    if trace:
        row["traced_mib"] = measure(nonobtuse.triangulate, region, trace=True).traced_mib
    return row


def profile(fn: Callable[[], Any], top: int = 25, tool: str = "cprofile") -> str:
    """Profile ``fn()``; the report as text.

    ``tool='cprofile'``: the ``top`` entries by cumulative and by own time.
    ``tool='pyinstrument'``: pyinstrument's call tree (a sampling profiler, far
    less overhead; ``pip install pyinstrument``, it is no dependency).
    """
    if tool == "pyinstrument":
        from pyinstrument import Profiler

        prof = Profiler()
        prof.start()
        try:
            fn()
        finally:
            prof.stop()
        return prof.output_text(unicode=False, color=False)
    import cProfile
    import io
    import pstats

    cprof = cProfile.Profile()
    cprof.runcall(fn)
    out = io.StringIO()
    stats = pstats.Stats(cprof, stream=out).strip_dirs()
    stats.sort_stats("cumulative").print_stats(top)
    stats.sort_stats("tottime").print_stats(top)
    return out.getvalue()


# --------------------------------------------------------------------------
# Tables
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Column:
    """A table column: the row key, its header, and a format spec or function."""

    key: str
    header: str
    fmt: str | Callable[[Any], str] = ""


def _cell(value: Any, fmt: str | Callable[[Any], str]) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if callable(fmt):
        return fmt(value)
    if isinstance(value, bool):
        return "yes" if value else "NO"
    return format(value, fmt)


def _numeric(value: Any) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


def format_table(rows: Iterable[dict[str, Any]], columns: Sequence[Column]) -> str:
    """Rows as an aligned plain-text table that is also a markdown table.

    Numbers are right-aligned, everything else left-aligned; a missing value or
    nan prints as ``-``.
    """
    rows = list(rows)
    cells = [[_cell(r.get(c.key), c.fmt) for c in columns] for r in rows]
    right = [any(_numeric(r.get(c.key)) for r in rows) for c in columns]
    widths = [
        max([len(c.header)] + [len(line[j]) for line in cells]) for j, c in enumerate(columns)
    ]

    def line(items):
        out = []
        for j, s in enumerate(items):
            out.append(s.rjust(widths[j]) if right[j] else s.ljust(widths[j]))
        return "| " + " | ".join(out) + " |"

    # markdown alignment markers: ---: right, :--- left
    marks = [
        ("-" * (w + 1) + ":") if r else (":" + "-" * (w + 1))
        for w, r in zip(widths, right, strict=True)
    ]
    rule = "|" + "|".join(marks) + "|"
    return "\n".join([line([c.header for c in columns]), rule] + [line(c) for c in cells])


def print_table(
    rows: Iterable[dict[str, Any]], columns: Sequence[Column], title: str | None = None
) -> None:
    """Print ``title`` (if any), the table (or ``(no rows)``) and a blank line."""
    rows = list(rows)
    if title:
        print(f"\n{title}\n")
    print(format_table(rows, columns) if rows else "(no rows)")
    print(flush=True)


def print_failures(rows: Iterable[dict[str, Any]]) -> None:
    """A line for every row that did not run, is invalid, or whose Triangle run failed."""
    for r in rows:
        label = r.get("label") or f"{r.get('family')} {r.get('n_target')}"
        if r.get("status") != "ok" or not r.get("valid"):
            why = r.get("error") or r.get("problems") or ""
            print(f"FAILED {label}: {r.get('status')} {why}".rstrip())
        if r.get("triangle_error"):
            print(f"TRIANGLE FAILED {label}: {r['triangle_error']}")


def growth_rows(
    rows: Sequence[dict[str, Any]], key: str = "seconds", group: str = "family"
) -> list[dict[str, Any]]:
    """``key(10 n) / key(n)`` for every group and every n whose tenfold is in ``rows``.

    Uses the requested sizes (``n_target``) to pair rows, the measured ``n`` to
    show them; only rows with status 'ok' take part.
    """
    ok = [r for r in rows if r.get("status") == "ok" and r.get(key) is not None]
    by = {(r[group], r["n_target"]): r for r in ok}
    out = []
    for (g, n), r in by.items():
        big = by.get((g, 10 * n))
        if big is not None and r[key] > 0:
            out.append(
                {
                    group: g,
                    "n": r["n"],
                    "n_big": big["n"],
                    "ratio": big[key] / r[key],
                    # an n log n algorithm gives about 10 (1 + log 10 / log n)
                    "exponent": math.log(big[key] / r[key]) / math.log(big["n"] / r["n"]),
                }
            )
    return out


GROWTH_COLUMNS = [
    Column("family", "family"),
    Column("n", "n", "d"),
    Column("n_big", "n at 10x size", "d"),
    Column("ratio", "time(10n)/time(n)", ".2f"),
    Column("exponent", "exponent", ".2f"),
]


def progress(msg: str) -> None:
    """One line of progress on stderr (the tables go to stdout)."""
    print(msg, file=sys.stderr, flush=True)


def base_parser(description: str, *, timeout: float) -> argparse.ArgumentParser:
    """The options every benchmark takes: --quick, --max-n, --timeout, --seed."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--quick", action="store_true", help="small sizes only (a few seconds)")
    p.add_argument("--max-n", type=int, default=None, help="largest n (vertices) to run")
    p.add_argument(
        "--timeout",
        type=float,
        default=timeout,
        help=f"seconds per case before it is killed and larger sizes skipped (default {timeout:g})",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the random regions")
    p.add_argument(
        "--tracemalloc",
        action="store_true",
        help="also record the tracemalloc peak (slows the run down)",
    )
    return p
