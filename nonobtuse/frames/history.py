"""The algorithm step by step: every intermediate state of a triangulation.

:func:`steps` runs :func:`nonobtuse.triangulate` with a recorder and returns a
:class:`History`; ``history[i]`` is the frozen :class:`State` after event
``i``: the disks placed so far, the open remainder regions (paper Section 3),
the mesh so far (Section 4) and running counters.

How states are rebuilt
----------------------
Nothing is copied per step.  Disks, mesh points and triangles only ever grow,
and they grow in the order of the final arrays (the final points are the input
vertices and point holes followed by the ``new_points`` of every
``RegionTriangulated`` event, in event order), so the state after event ``i``
holds *prefixes* of the final arrays: read-only views, found from per-event
counts.  A remainder region lives from its ``RegionCreated`` event until its
``RegionClosed`` (split by a disk) or ``RegionTriangulated`` event, so the
open regions after event ``i`` are one vectorised comparison of the lifetimes.
The counters are cumulative sums over the events.  Memory is a few integers
per event on top of the events and the final mesh, and every ``history[i]`` is
built in O(R) numpy work plus O(open regions) Python work, R the number of
regions ever created, whichever order the states are asked for.  (Checkpoints
of the open-region set every few hundred events, the obvious alternative,
would cost O(n) each and so O(n * events / 256) in all.)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ConstructionError
from .events import (
    DiskPlaced,
    Event,
    ListRecorder,
    MeshSimplified,
    RegionClassified,
    RegionClosed,
    RegionCreated,
    RegionTriangulated,
    StageStarted,
)

STAGES = ("corners", "holes", "subdivision", "triangulation", "simplification")
DISK_KINDS = ("corner", "reflex", "point", "bridge", "split", "centring")
#: the cases of Section 4, in the order of the paper (RegionClassified.case)
CASES = (
    "corner",
    "three-sided straight",
    "three-sided arcs",
    "four-sided centred",
    "four-sided reflex",
    "four-sided uncentred",
)
#: the pseudo-case of an open region that a later disk splits (stage 1)
TO_SPLIT = "to split"


class TimingRecorder(ListRecorder):
    """A :class:`ListRecorder` that also notes when each event arrived.

    ``times[i]`` is ``time.perf_counter()`` at event ``i``; ``started`` is
    the time the recorder was made and ``stop()`` marks the end.  An optional
    ``callback(event)`` is called on every event (a progress bar, say).  With
    ``stages_only`` the stages send only their marks (see
    :func:`~nonobtuse.frames.events.detailed`): :meth:`stage_times` at no cost
    in time or memory, but no :class:`History` to rebuild.
    """

    def __init__(self, callback=None, *, stages_only=False):
        super().__init__()
        self.stages_only = bool(stages_only)
        self.times: list[float] = []
        self.started = time.perf_counter()
        self.stopped: float | None = None
        self._callback = callback

    def emit(self, event: Event) -> None:
        self.times.append(time.perf_counter())
        self.events.append(event)
        if self._callback is not None:
            self._callback(event)

    def stop(self) -> None:
        self.stopped = time.perf_counter()

    def stage_times(self) -> dict[str, float]:
        """Seconds spent in each stage (summed over the components of a MultiPolygon)."""
        end = self.stopped if self.stopped is not None else time.perf_counter()
        out: dict[str, float] = {}
        marks = [
            (t, e.stage)
            for t, e in zip(self.times, self.events, strict=True)
            if isinstance(e, StageStarted)
        ]
        for k, (t, stage) in enumerate(marks):
            # a component's triangulation stage ends where the next component's corners start
            t_next = marks[k + 1][0] if k + 1 < len(marks) else end
            out[stage] = out.get(stage, 0.0) + (t_next - t)
        return out


@dataclass(frozen=True, eq=False)
class State:
    """The algorithm's state after one event (see :class:`History`).

    Attributes
    ----------
    index : the event's number (0-based; ``len(history) - 1`` for the last).
    event : the event just applied.
    stage : the stage it belongs to ('corners', 'holes', 'subdivision',
        'triangulation').
    disks : (K, 3) x, y, r of the disks placed so far, packing disks and
        centring disks C* in the order they were placed.
    disk_kinds : (K,) str, 'corner', 'reflex', 'point', 'bridge', 'split' or
        'centring'.
    regions : dict id -> :class:`~nonobtuse.packing.pack.RemainderRegion` of the
        open remainder regions (created, neither split nor triangulated yet).
    cases : dict id -> case of every open region: its case of Section 4 if it
        is a final remainder region (known in hindsight, from its later
        ``RegionClassified`` event), else ``'to split'``.
    points : (N, 2) mesh points so far (input vertices and point holes first).
    triangles : (M, 3) triangles so far, indices into ``points``.
    kinds : (M,) the construction that made each triangle.
    counters : dict with 'disks' (dict kind -> count), 'regions' (dict case ->
        regions classified so far), 'open_regions', 'points', 'triangles' and
        'max_angle' (largest angle so far in radians; nan before any triangle).
    region : the input region (a list of regions for a MultiPolygon).
    focus_disk : index of the disk this event placed, or -1.
    focus_region : the region this event created, closed, classified or
        triangulated (a RemainderRegion), or None.
    focus_triangles : slice of ``triangles`` this event added (empty if none).
    """

    index: int
    event: Event
    stage: str
    disks: np.ndarray
    disk_kinds: np.ndarray
    regions: dict[int, Any]
    cases: dict[int, str]
    points: np.ndarray
    triangles: np.ndarray
    kinds: np.ndarray
    counters: dict[str, Any]
    region: Any = field(repr=False)
    focus_disk: int
    focus_region: Any
    focus_triangles: slice

    def __eq__(self, other):
        if not isinstance(other, State):
            return NotImplemented
        return (
            self.index == other.index
            and self.event == other.event
            and self.stage == other.stage
            and np.array_equal(self.disks, other.disks)
            and np.array_equal(self.disk_kinds, other.disk_kinds)
            and self.regions == other.regions
            and self.cases == other.cases
            and np.array_equal(self.points, other.points)
            and np.array_equal(self.triangles, other.triangles)
            and np.array_equal(self.kinds, other.kinds)
            and _same_counters(self.counters, other.counters)
            and self.focus_disk == other.focus_disk
            and self.focus_region == other.focus_region
            and self.focus_triangles == other.focus_triangles
        )

    __hash__ = None  # type: ignore[assignment]

    def describe(self) -> str:
        """One line naming the event, for titles and logs."""
        e = self.event
        if isinstance(e, StageStarted):
            return f"stage {e.stage!r} starts"
        if isinstance(e, DiskPlaced):
            return f"{e.kind} disk {e.index} placed"
        if isinstance(e, RegionCreated):
            return f"region {self.focus_region.id} created ({len(e.sides)} sides)"
        if isinstance(e, RegionClosed):
            return f"region {self.focus_region.id} split"
        if isinstance(e, RegionClassified):
            return f"region {self.focus_region.id}: {e.case}"
        if isinstance(e, RegionTriangulated):
            n = self.focus_triangles.stop - self.focus_triangles.start
            return f"region {self.focus_region.id}: {n} triangles ({e.construction})"
        return type(e).__name__


def _same_counters(a, b):
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, float) and math.isnan(x):
            if not (isinstance(y, float) and math.isnan(y)):
                return False
        elif x != y:
            return False
    return True


class History:
    """Every intermediate state of one run of :func:`nonobtuse.triangulate`.

    ``len(history)`` events; ``history[i]`` (negative ``i`` too, or a slice)
    is the :class:`State` after event ``i``; iterating yields the states in
    order.  The last state's ``points`` and ``triangles`` are the very arrays
    of ``history.triangulation``.

    Parameters
    ----------
    triangulation : the final :class:`~nonobtuse.Triangulation`.
    events : the events of that run, in order.
    times : optional ``time.perf_counter()`` of each event (stage timings).

    Raises
    ------
    ConstructionError
        If the events do not reproduce the triangulation's arrays exactly.
    """

    def __init__(self, triangulation, events, times=None, stage_times=None):
        self.triangulation = triangulation
        self.events: tuple[Event, ...] = tuple(events)
        self.times = None if times is None else np.asarray(times, dtype=float)
        self.stage_times: dict[str, float] = dict(stage_times or {})
        self._build()

    # -- construction ------------------------------------------------------
    def _build(self):
        tri = self.triangulation
        events = self.events
        n_events = len(events)
        packings = tri.packing if isinstance(tri.packing, list) else [tri.packing]
        regions = tri.region if isinstance(tri.region, list) else [tri.region]
        base = [
            len(p.vertices) + len(np.asarray(r.points).reshape(-1, 2))
            for p, r in zip(packings, regions, strict=True)
        ]

        n_disks = np.zeros(n_events, np.int64)
        n_points = np.zeros(n_events, np.int64)
        n_tris = np.zeros(n_events, np.int64)
        stage_of = np.zeros(n_events, np.int8)
        kind_code = {k: j for j, k in enumerate(DISK_KINDS)}
        case_code = {c: j for j, c in enumerate(CASES)}
        disk_events = np.zeros((n_events, len(DISK_KINDS)), np.int32)
        case_events = np.zeros((n_events, len(CASES)), np.int32)
        focus_disk = np.full(n_events, -1, np.int64)
        focus_region = np.full(n_events, -1, np.int64)

        disks: list[tuple[float, float, float]] = []
        disk_kinds: list[str] = []
        new_points: list[tuple[float, float]] = []
        tri_blocks: list[np.ndarray] = []
        region_list: list[Any] = []  # global id -> RemainderRegion
        created: list[int] = []
        closed: list[int] = []
        case_of: list[str] = []
        self.stage_starts: dict[str, int] = {}

        from ..packing.pack import RemainderRegion

        comp = -1
        point_off = disk_off = id_off = 0
        comp_points = 0  # points of finished components
        comp_new: list[int] = []  # new points of each component
        ids_by_index: dict[int, int] = {}
        stage = 0
        n_p = n_t = 0
        # the events build the mesh as stage 2 assembled it; a final
        # MeshSimplified event switches to the simplified mesh
        pre_points, pre_tris, pre_kinds = (
            tri.assembled if tri.assembled is not None else (tri.points, tri.triangles, tri.kinds)
        )
        self._pre = (pre_points, pre_tris, pre_kinds)
        self._simplified_at = n_events
        for i, e in enumerate(events):
            if isinstance(e, MeshSimplified):
                self._simplified_at = i  # the last one: states from it on are final
            if isinstance(e, StageStarted):
                if e.stage == "corners":
                    # a new component of a MultiPolygon (or the only one)
                    comp += 1
                    if comp >= len(packings):
                        raise ConstructionError("more components in the events than in the mesh")
                    point_off = comp_points
                    disk_off = len(disks)
                    id_off = len(region_list)
                    ids_by_index = {}
                    comp_new.append(0)
                    n_p = point_off + base[comp]
                    comp_points = n_p
                stage = STAGES.index(e.stage)
                self.stage_starts.setdefault(e.stage, i)
            elif isinstance(e, DiskPlaced):
                if e.index + disk_off != len(disks):
                    raise ConstructionError(f"event {i}: disk {e.index} placed out of order")
                disks.append(tuple(e.disk))
                disk_kinds.append(e.kind)
                disk_events[i, kind_code[e.kind]] = 1
                focus_disk[i] = len(disks) - 1
            elif isinstance(e, RegionCreated):
                gid = e.id + id_off
                if gid != len(region_list):
                    raise ConstructionError(f"event {i}: region {e.id} created out of order")
                sides = e.sides if disk_off == 0 else tuple(_shift(s, disk_off) for s in e.sides)
                region_list.append(RemainderRegion(sides, e.vertex, gid))
                created.append(i)
                closed.append(n_events)
                case_of.append(TO_SPLIT)
                focus_region[i] = gid
            elif isinstance(e, RegionClosed):
                gid = e.id + id_off
                closed[gid] = i
                focus_region[i] = gid
            elif isinstance(e, RegionClassified):
                gid = e.id + id_off
                ids_by_index[e.region] = gid
                case_of[gid] = e.case
                case_events[i, case_code.get(e.case, 0)] = 1
                focus_region[i] = gid
            elif isinstance(e, RegionTriangulated):
                gid = ids_by_index[e.region]
                closed[gid] = i
                focus_region[i] = gid
                new_points.extend(e.new_points)
                comp_new[comp] += len(e.new_points)
                n_p += len(e.new_points)
                comp_points = n_p
                if e.triangles:
                    tri_blocks.append(np.asarray(e.triangles, np.int64).reshape(-1, 3) + point_off)
                    n_t += len(e.triangles)
            n_disks[i] = len(disks)
            n_points[i] = n_p
            n_tris[i] = n_t
            stage_of[i] = stage

        # the events must reproduce the final arrays exactly
        ok_pts = n_p == len(pre_points)
        if ok_pts and new_points:
            mask = np.ones(len(pre_points), bool)
            offs = 0
            for b, extra in zip(base, comp_new, strict=False):
                mask[offs : offs + b] = False
                offs += b + extra
            ok_pts = np.array_equal(np.asarray(new_points, float), pre_points[mask])
        triangles = np.vstack(tri_blocks) if tri_blocks else np.zeros((0, 3), np.int64)
        if not ok_pts or not np.array_equal(triangles, pre_tris):
            raise ConstructionError("the recorded events do not reproduce the triangulation")

        self.disks = np.asarray(disks, float).reshape(-1, 3)
        self.disks.flags.writeable = False
        self.disk_kinds = np.asarray(disk_kinds, dtype=object)
        self.disk_kinds.flags.writeable = False
        self._regions = region_list
        self._created = np.asarray(created, np.int64)
        self._closed = np.asarray(closed, np.int64)
        self._case_of = case_of
        self._n_disks = n_disks
        self._n_points = n_points
        self._n_tris = n_tris
        self._stage_of = stage_of
        self._disk_counts = np.cumsum(disk_events, axis=0)
        self._case_counts = np.cumsum(case_events, axis=0)
        self._focus_disk = focus_disk
        self._focus_region = focus_region
        if len(pre_tris):
            from ..mesh import triangle_angles

            self._max_angle = np.maximum.accumulate(
                triangle_angles(pre_points, pre_tris).max(axis=1)
            )
        else:
            self._max_angle = np.zeros(0)

    # -- access ------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.events)

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        n = len(self)
        i = int(i)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError(f"event {i} out of range: the history has {n} events")
        tri = self.triangulation
        k, npts, m = int(self._n_disks[i]), int(self._n_points[i]), int(self._n_tris[i])
        final = i >= self._simplified_at
        mesh_points, mesh_tris, mesh_kinds = (
            (tri.points, tri.triangles, tri.kinds) if final else self._pre
        )
        if final:
            npts, m = tri.n_points, tri.n_triangles
        live = np.flatnonzero((self._created <= i) & (self._closed > i))
        regions = {int(g): self._regions[g] for g in live}
        cases = {int(g): self._case_of[g] for g in live}
        m_prev = 0 if final else int(self._n_tris[i - 1]) if i > 0 else 0
        counters = {
            "disks": _nonzero(DISK_KINDS, self._disk_counts[i]),
            "regions": _nonzero(CASES, self._case_counts[i]),
            "open_regions": len(regions),
            "points": npts,
            "triangles": m,
            "max_angle": (
                tri.max_angle() if final else float(self._max_angle[m - 1]) if m else math.nan
            ),
        }
        fr = int(self._focus_region[i])
        return State(
            index=i,
            event=self.events[i],
            stage=STAGES[int(self._stage_of[i])],
            disks=self.disks[:k],
            disk_kinds=self.disk_kinds[:k],
            regions=regions,
            cases=cases,
            points=_prefix(mesh_points, npts),
            triangles=_prefix(mesh_tris, m),
            kinds=_prefix(mesh_kinds, m),
            counters=counters,
            region=tri.region,
            focus_disk=int(self._focus_disk[i]),
            focus_region=self._regions[fr] if fr >= 0 else None,
            focus_triangles=slice(m_prev, m),
        )

    # -- helpers -------------------------------------------------------------
    @property
    def region(self):
        """The input region (a list for a MultiPolygon)."""
        return self.triangulation.region

    @property
    def n_regions(self) -> int:
        """Number of remainder regions ever created (ids 0 .. n_regions - 1)."""
        return len(self._regions)

    def region_case(self, rid: int) -> str:
        """Case of Section 4 of region ``rid`` (its creation number), or 'to split'."""
        return self._case_of[rid]

    def thin(self, max_frames: int) -> list[int]:
        """At most ``max_frames`` event indices, evenly spread, first and last included."""
        n = len(self)
        if n == 0 or max_frames <= 0:
            return []
        if max_frames >= n:
            return list(range(n))
        if max_frames == 1:
            return [n - 1]
        return sorted({int(round(x)) for x in np.linspace(0, n - 1, max_frames)})

    def __repr__(self) -> str:
        return (
            f"History({len(self)} events, {len(self.disks)} disks, "
            f"{len(self._regions)} regions, {self.triangulation.n_triangles} triangles)"
        )


def _nonzero(names, counts) -> dict[str, int]:
    return {k: int(c) for k, c in zip(names, counts, strict=True) if c}


def _prefix(a: np.ndarray, n: int) -> np.ndarray:
    # the whole array is returned as itself, so the last state holds the final arrays
    return a if n == len(a) else a[:n]


def _shift(side, offset):
    return side if side.disk is None else side._replace(disk=side.disk + offset)


def steps(region, **kwargs) -> History:
    """Run :func:`nonobtuse.triangulate` and keep every intermediate state.

    Parameters
    ----------
    region : anything :func:`nonobtuse.triangulate` accepts.
    **kwargs : passed on to :func:`nonobtuse.triangulate` (``points=``);
        ``recorder`` may not be given.

    Returns
    -------
    History
        ``history[-1].triangles is history.triangulation.triangles``.

    Examples
    --------
    >>> import nonobtuse
    >>> h = nonobtuse.steps([(0, 0), (2, 0), (2, 1), (0, 1)])
    >>> h[0].stage, h[-1].stage
    ('corners', 'triangulation')
    >>> h[-1].counters["triangles"] == h.triangulation.n_triangles
    True
    """
    from ..api import triangulate

    if "recorder" in kwargs:
        raise TypeError("steps() records the events itself; do not pass a recorder")
    rec = TimingRecorder()
    tri = triangulate(region, recorder=rec, **kwargs)
    rec.stop()
    return History(tri, rec.events, rec.times, rec.stage_times())


__all__ = ["CASES", "DISK_KINDS", "History", "STAGES", "State", "TimingRecorder", "steps"]
