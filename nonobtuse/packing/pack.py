"""Stage 1: pack the region with disks until every gap has at most four sides.

``pack(region)`` runs the three steps of the paper's Section 3 in order:
corner disks (:mod:`.corners`), hole connection (:mod:`.holes`) and recursive
subdivision (:mod:`.subdivide`), and returns a frozen :class:`Packing`.
"""

from __future__ import annotations

import heapq
import math
import os
from dataclasses import dataclass, field
from itertools import chain, repeat
from typing import Any

import numpy as np

from ..collector import cycle_free
from ..errors import ConstructionError
from ..frames.events import DiskPlaced, RegionClosed, RegionCreated, StageStarted, detailed
from ..geometry.constructions import point_on_segment
from .arcpolygon import Side, SideArrays, arc_polygon_area, split_side
from .corners import (
    CONVEX,
    REFLEX,
    STRAIGHT,
    CornerFamilies,
    clockwise_sweeps,
    corner_radii,
    directions,
    point_hole_radii,
    points_on_edges,
    shared_corner_disks,
    shrink_overlaps,
    tighten_edges,
)
from .holes import SideIndex, SidePool, bridge_chain, leftmost_point
from .subdivide import (
    _within,
    find_split_disk,
    find_split_disks,
    gather_rows,
    no_disk_message,
    piece_rows,
    piece_rows_many,
    piece_sizes,
    split_polygon,
    split_polygon_many,
    tangency_point,
)

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class RemainderRegion:
    """A gap of the packing: an arc polygon of at most four sides.

    ``sides`` in order around it (region on the left); ``vertex`` is the index
    of the vertex of P it holds (a corner region), or -1.
    """

    sides: tuple[Side, ...]
    vertex: int = -1
    id: int = -1

    @property
    def holds_vertex(self) -> bool:
        return self.vertex >= 0

    @property
    def n_sides(self) -> int:
        return len(self.sides)


@dataclass(frozen=True, eq=False)
class Packing:
    """Result of stage 1.

    Attributes
    ----------
    region : the input region.
    disks : (K, 3) float64 array of x, y, r.
    disk_kinds : (K,) array of str: 'corner', 'reflex', 'point', 'bridge', 'split'.
    overlaps : (0, 2) int array; hole connection here permits no overlaps.
    regions : the remainder regions, corner regions first.
    vertices : (n, 2) every vertex of P (outer ring, then holes, in ring order).
    edge_start, edge_end, edge_normal : (n, 2) the edges of P (edge i leaves
        vertex i) and their unit normals pointing into P.
    """

    region: Any
    disks: np.ndarray
    disk_kinds: np.ndarray
    overlaps: np.ndarray
    regions: tuple[RemainderRegion, ...]
    vertices: np.ndarray
    edge_start: np.ndarray
    edge_end: np.ndarray
    edge_normal: np.ndarray
    #: stage 2 results already computed while checking regions (region index ->
    #: (triangles, construction, extra disks)); assembly reuses them.  The
    #: batched four-sided regions' triangles are read-only float64 arrays
    #: (T, 3, 2) (:func:`.four_sided.triangulate_four_many`), the others lists
    #: of triangles of pairs of floats; the same doubles either way
    constructions: dict = field(default_factory=dict, repr=False)
    #: number of sides of the arc polygon A once the holes are joined
    big_sides: int = 0
    #: split disks added to four-sided regions no stage 2 construction takes
    extra_splits: int = 0
    #: edges of P whose two corner disks touch (each a small three-sided region)
    touching_edges: int = 0
    #: point holes whose disk touches the joined polygon (no bridge disk)
    touching_points: int = 0
    #: edges whose two corners share one disk tangent to three edges
    shared_edges: int = 0

    def augmented(self, i: int) -> np.ndarray:
        """The augmented region R+ of region i: R with the sectors of its arcs.

        A polygon (vertices in counter-clockwise order) whose vertices are the
        region's vertices (tangency points, and the vertex of P in a corner
        region) and the centres of its arcs' disks.
        """
        out = []
        for s in self.regions[i].sides:
            out.append(s.start)
            if s.disk is not None:
                out.append(tuple(self.disks[s.disk, :2]))
        return np.array(out)

    def region_area(self, i: int) -> float:
        """Area of remainder region i, computed from its arcs and segments."""
        return arc_polygon_area(self.regions[i].sides, self.disks)

    def counts(self) -> dict[str, int]:
        """Disks by kind and regions by number of sides."""
        out: dict[str, int] = {}
        for k in self.disk_kinds:
            out[f"disks_{k}"] = out.get(f"disks_{k}", 0) + 1
        for r in self.regions:
            key = "regions_corner" if r.holds_vertex else f"regions_{r.n_sides}_sided"
            out[key] = out.get(key, 0) + 1
        out["disks"] = len(self.disks)
        out["regions"] = len(self.regions)
        return out


class _Builder:
    """Mutable state while packing: disks, edges, rings."""

    def __init__(self, region, recorder, tighten=True):
        self.region = region
        self.tighten = tighten
        self.rec = recorder
        rings = [np.asarray(region.outer, float)] + [np.asarray(h, float) for h in region.holes]
        self.ring_of = np.concatenate([np.full(len(r), k) for k, r in enumerate(rings)])
        self.verts = np.vstack(rings)
        offs = np.cumsum([0] + [len(r) for r in rings])
        self.ring_slices = [(int(offs[k]), int(offs[k + 1])) for k in range(len(rings))]
        n = len(self.verts)
        idx = np.arange(n)
        nxt = idx + 1
        prv = idx - 1
        for a, b in self.ring_slices:
            nxt[b - 1] = a
            prv[a] = b - 1
        self.next_v, self.prev_v = nxt, prv
        self.edge_start = self.verts
        self.edge_end = self.verts[nxt]
        d = self.edge_end - self.edge_start
        d = d / np.hypot(*d.T)[:, None]
        self.edge_normal = np.column_stack((-d[:, 1], d[:, 0]))
        self.next_id = 0
        self.extra_splits = 0
        self.shared_edges = 0
        self.shared_info: dict[int, tuple] = {}
        self.disks: list[tuple[float, float, float]] = []
        self.kinds: list[str] = []
        # a growing buffer: disk_array is a view of its first len(disks) rows
        self._buffer = np.zeros((64, 3))

    def open_region(self, sides, vertex=-1):
        """Number a new remainder region and report it."""
        k = self.next_id
        self.next_id += 1
        if self.rec is not None:
            self.rec.emit(RegionCreated(k, tuple(sides), vertex))
        return k

    def close_region(self, k):
        if self.rec is not None:
            self.rec.emit(RegionClosed(k))

    # -- disks -----------------------------------------------------------
    def add_disk(self, x, y, r, kind, touches=(), pieces=()):
        self.disks.append((float(x), float(y), float(r)))
        self.kinds.append(kind)
        k = len(self.disks) - 1
        self._reserve(k + 1)
        self._buffer[k] = self.disks[-1]
        if self.rec is not None:
            self.rec.emit(DiskPlaced(k, kind, self.disks[-1], tuple(touches), tuple(pieces)))
        return k

    def add_disks(self, disks, kinds):
        """:meth:`add_disk` of many disks at once (a child's, numbered after this one's)."""
        if self.rec is not None:  # their events, one by one
            for (x, y, r), kind in zip(disks, kinds, strict=True):
                self.add_disk(x, y, r, kind)
            return
        disks = [(float(x), float(y), float(r)) for x, y, r in disks]
        k = len(self.disks)
        self.disks += disks
        self.kinds += list(kinds)
        self._reserve(len(self.disks))
        if disks:
            self._buffer[k : len(self.disks)] = disks

    def _reserve(self, count):
        """Room for ``count`` disks in the buffer (doubled as often as needed)."""
        size = len(self._buffer)
        while size < count:
            size *= 2
        if size > len(self._buffer):
            grown = np.zeros((size, 3))
            grown[: len(self._buffer)] = self._buffer
            self._buffer = grown

    @property
    def disk_array(self):
        return self._buffer[: len(self.disks)]

    def arrays(self, sides):
        return SideArrays(sides, self.disk_array, self.edge_normal)

    def edge_point(self, e, p):
        """A point on edge e near p (exact on axis-parallel edges)."""
        return point_on_segment(self.edge_start[e], self.edge_end[e], p)

    def centre(self, side):
        return tuple(self.disk_array[side.disk, :2]) if side.disk is not None else None


#: code of a vertex in :func:`_corners` beyond the corner kinds: the first and
#: the second vertex of an edge whose two corners share one disk
_SHARED, _ABSORBED = 3, 4


def _corners(b: _Builder):
    """Corner disks; returns (big-region rings, corner regions, edge regions).

    The radii come from :mod:`.corners`.  The disks, tangency points and arc
    sweeps of all vertices are then computed as arrays, with the same floating
    point operations as the scalar constructions (``point_on_segment``,
    ``cw_angle``: see :func:`.corners.points_on_edges`), so that the packing is
    bit-identical to one built vertex by vertex; only the Side objects are made
    one at a time.  Per vertex: a convex corner has one disk tangent to both
    edges, a reflex corner two disks touching on the bisector, a 180-degree
    corner one disk tangent at the vertex (no corner region), and the two
    convex corners of a short edge may share one disk (paper Section 3, Fig. 2;
    :func:`.corners.shared_corner_disks`).
    """
    verts = b.verts
    fam = CornerFamilies(verts, verts[b.prev_v], verts[b.next_v])
    vertex_edges = np.column_stack((b.prev_v, np.arange(len(verts))))
    points = np.asarray(b.region.points, float).reshape(-1, 2)
    radii, largest = corner_radii(verts, fam, b.edge_start, b.edge_end, vertex_edges, points)
    radii = shrink_overlaps(verts, fam, radii)
    touching = np.zeros(len(verts), bool)
    if b.tighten:
        radii, touching = tighten_edges(verts, fam, radii, largest, b.next_v, b.prev_v, points)
        radii = shrink_overlaps(verts, fam, radii, touching, b.next_v)
        touching = _still_touching(verts, fam, radii, touching, b.next_v)
    shared = np.zeros(len(verts))
    if b.tighten:
        radii, shared = shared_corner_disks(verts, fam, radii, touching, b.next_v, b.prev_v, points)
    b.shared_edges = int(np.count_nonzero(shared))
    absorbed = np.zeros(len(verts), bool)
    absorbed[b.next_v[shared > 0]] = True
    if not np.all((radii > 0) | absorbed):
        bad = int(np.argmin(np.where(absorbed, np.inf, radii)))
        raise ConstructionError(f"corner disk at vertex {bad} has no room")
    prev_v, next_v = b.prev_v, b.next_v
    sh = shared > 0
    code = np.where(sh, _SHARED, np.where(absorbed, _ABSORBED, fam.kind))
    # the radius of each vertex's first disk: the shared disk at the first
    # vertex of a shared edge
    r1 = np.where(sh, shared, radii)
    c1 = verts + r1[:, None] * fam.a1
    c2 = verts + radii[:, None] * fam.a2
    first = _place_corner_disks(b, code, c1, c2, r1, radii)
    # tangency points on the incoming and the outgoing edge (for a shared disk
    # the one on the shared edge), on the bisector of a reflex corner, and on
    # the far edge of a shared disk
    p_in = points_on_edges(b.edge_start[prev_v], b.edge_end[prev_v], verts + r1[:, None] * fam.g_in)
    p_out = points_on_edges(b.edge_start, b.edge_end, verts + r1[:, None] * fam.g_out)
    p_mid = verts + radii[:, None] * fam.g_mid
    p_far = points_on_edges(
        b.edge_start[next_v],
        b.edge_end[next_v],
        verts[next_v] + shared[:, None] * fam.g_out[next_v],
    )
    straight = code == STRAIGHT
    t_in_xy = np.where(straight[:, None], verts, p_in)
    t_out_xy = np.where(straight[:, None], verts, np.where(sh[:, None], p_far, p_out))
    ab = np.nonzero(absorbed)[0]
    t_in_xy[ab] = p_out[prev_v[ab]]
    t_out_xy[ab] = p_far[prev_v[ab]]
    sweeps = _corner_sweeps(code, fam, prev_v, next_v, c1, c2, p_in, p_out, p_mid, p_far)
    s_idx = np.nonzero(sh)[0]
    # what the shared disk leaves to the edge's second vertex
    centres = _pairs(c1[s_idx])
    info = zip(
        first[s_idx].tolist(), centres, _pairs(p_out[s_idx]), _pairs(p_far[s_idx]), strict=True
    )
    b.shared_info.update(zip(next_v[s_idx].tolist(), info, strict=True))
    vl = _pairs(verts)
    t_in = _pairs(t_in_xy)
    t_out = _pairs(t_out_xy)
    tm = _pairs(p_mid)
    tk = _pairs(p_out)  # a shared disk's point on the shared edge
    around_1, around_2, region_1, region_2 = (s.tolist() for s in sweeps)
    around: list[list[Side]] = []
    corner_regions: list[tuple[int, tuple[Side, ...]]] = []
    sides: tuple[Side, ...]
    rows = zip(code.tolist(), first.tolist(), prev_v.tolist(), strict=True)
    for i, (c, k, e_in) in enumerate(rows):
        v = vl[i]
        if c == STRAIGHT:
            around.append([Side(k, -1, v, v, TWO_PI)])
            continue
        ti, to = t_in[i], t_out[i]
        if c == CONVEX:
            around.append([Side(k, -1, ti, to, around_1[i])])
            sides = (
                Side(None, i, v, to),
                Side(k, -1, to, ti, region_1[i]),
                Side(None, e_in, ti, v),
            )
        elif c == REFLEX:
            t = tm[i]
            around.append([Side(k, -1, ti, t, around_1[i]), Side(k + 1, -1, t, to, around_2[i])])
            sides = (
                Side(None, i, v, to),
                Side(k + 1, -1, to, t, region_2[i]),
                Side(k, -1, t, ti, region_1[i]),
                Side(None, e_in, ti, v),
            )
        elif c == _SHARED:
            # the first vertex of the edge gets the corner region on its start
            around.append([Side(k, -1, ti, to, around_1[i])])
            t = tk[i]
            sides = (Side(None, i, v, t), Side(k, -1, t, ti, region_1[i]), Side(None, e_in, ti, v))
        else:
            # the second vertex has no disk and no arc in A, only the region on the edge's end
            around.append([])
            sides = (
                Side(None, i, v, to),
                Side(k, -1, to, ti, region_1[i]),
                Side(None, e_in, ti, v),
            )
        corner_regions.append((i, sides))
    edge_regions = _touching_edge_regions(
        b, touching, code, first, t_in_xy, t_out_xy, around, t_in, t_out
    )
    rings = []
    open_edge = (~touching & ~sh).tolist()
    nxt = next_v.tolist()
    for a, z in b.ring_slices:
        ring: list[Side] = []
        for i in range(a, z):
            ring.extend(around[i])
            if open_edge[i]:
                ring.append(Side(None, i, t_out[i], t_in[nxt[i]]))
        rings.append(ring)
    return rings, corner_regions, edge_regions


def _pairs(xy) -> list[tuple[float, float]]:
    """The rows of an (m, 2) array as tuples of Python floats."""
    return list(zip(xy[:, 0].tolist(), xy[:, 1].tolist(), strict=True))


def _place_corner_disks(b: _Builder, code, c1, c2, r1, radii):
    """Add the corner disks of all vertices to ``b`` in vertex order; returns each one's first.

    The same disks, kinds, buffer and events as ``b.add_disk`` one by one: one
    disk per vertex (centre ``c1``, radius ``r1``), a second at a reflex corner
    (``c2``, ``radii``), none at the second vertex of a shared disk (its first
    entry is that of the shared disk).
    """
    has = code != _ABSORBED
    two = code == REFLEX
    count = has.astype(np.int64) + two
    base = len(b.disks)
    first = base + np.cumsum(count) - count
    rows = np.empty((int(count.sum()), 3))
    rows[first[has] - base, :2] = c1[has]
    rows[first[has] - base, 2] = r1[has]
    rows[first[two] - base + 1, :2] = c2[two]
    rows[first[two] - base + 1, 2] = radii[two]
    reflex_row = np.zeros(len(rows), bool)
    reflex_row[first[two] - base] = True
    reflex_row[first[two] - base + 1] = True
    kinds = np.where(reflex_row, "reflex", "corner").tolist()
    disks: list[tuple[float, float, float]] = [(x, y, r) for x, y, r in rows.tolist()]
    b.disks.extend(disks)
    b.kinds.extend(kinds)
    while len(b._buffer) < len(b.disks):
        b._buffer = np.vstack((b._buffer, np.zeros_like(b._buffer)))
    b._buffer[base : len(b.disks)] = rows
    absorbed = np.nonzero(code == _ABSORBED)[0]
    first[absorbed] = first[b.prev_v[absorbed]]
    if b.rec is not None:
        k = base
        for i, c in enumerate(code.tolist()):
            e_in, j = int(b.prev_v[i]), int(b.next_v[i])
            if c == CONVEX:
                touches: list[tuple[str, ...]] = [(f"edge {e_in}", f"edge {i}")]
            elif c == STRAIGHT:
                touches = [(f"vertex {i}",)]
            elif c == _SHARED:
                touches = [(f"edge {e_in}", f"edge {i}", f"edge {j}")]
            elif c == REFLEX:
                bisector = f"bisector at vertex {i}"
                touches = [(f"edge {e_in}", bisector), (f"edge {i}", bisector)]
            else:
                touches = []
            for t in touches:
                b.rec.emit(DiskPlaced(k, kinds[k - base], disks[k - base], t, ()))
                k += 1
    return first


def _corner_sweeps(code, fam, prev_v, next_v, c1, c2, p_in, p_out, p_mid, p_far):
    """Sweeps of the corner disks' arcs: (A's first arc, A's second arc, region's arc at
    the first disk, region's arc at the second disk) per vertex (0 where there is none).

    Each sweep is ``pack._sweep`` of the scalar construction, disambiguated by
    the angle the arc should have: pi plus the interior angle (plus half of it
    for the two arcs of a reflex corner) in A, pi minus it in the corner region;
    a shared disk's arc in A turns by the sum of the two corners' angles.
    """
    n = len(code)
    out = np.zeros((4, n))
    th = fam.theta
    q = np.nonzero((code == CONVEX) | (code == _SHARED))[0]
    a_in = directions(c1[q], p_in[q])
    a_out = directions(c1[q], p_out[q])
    cv = code[q] == CONVEX
    x = q[cv]
    out[0, x] = clockwise_sweeps(a_in[cv], a_out[cv], math.pi + th[x])
    out[2, q] = clockwise_sweeps(a_out, a_in, math.pi - th[q])
    x = q[~cv]
    a_far = directions(c1[x], p_far[x])
    out[0, x] = clockwise_sweeps(a_in[~cv], a_far, th[x] + th[next_v[x]])
    # the second vertex of a shared disk: from the far tangency point back to the middle one
    y = np.nonzero(code == _ABSORBED)[0]
    sx = np.empty(n, np.int64)
    sx[x] = np.arange(len(x))
    g = sx[prev_v[y]]
    out[2, y] = clockwise_sweeps(a_far[g], a_out[~cv][g], math.pi - th[y])
    x = np.nonzero(code == REFLEX)[0]
    half = 0.5 * th[x]
    a_in = directions(c1[x], p_in[x])
    a_mid1 = directions(c1[x], p_mid[x])
    a_mid2 = directions(c2[x], p_mid[x])
    a_out = directions(c2[x], p_out[x])
    out[0, x] = clockwise_sweeps(a_in, a_mid1, math.pi + half)
    out[1, x] = clockwise_sweeps(a_mid2, a_out, math.pi + half)
    out[2, x] = clockwise_sweeps(a_mid1, a_in, math.pi - half)
    out[3, x] = clockwise_sweeps(a_out, a_mid2, math.pi - half)
    return out


def _touching_edge_regions(
    b: _Builder, touching, code, first, t_in_xy, t_out_xy, around, t_in, t_out
):
    """The small three-sided regions between the touching disks at the ends of an edge.

    Where the disks at both ends of an edge touch, the straight side between
    them becomes a region of its own and the two disks' arcs in A end at their
    tangency point.  Tangency points and cuts are computed as arrays; the arcs
    are shortened edge by edge in index order, since a disk whose arc is cut
    at both ends (a convex corner touching both neighbours) is cut twice.
    """
    ti = np.nonzero(touching)[0]
    if not len(ti):
        return []
    tj = b.next_v[ti]
    # the last disk of the edge's first vertex, the first disk of its second
    di = first[ti] + (code[ti] == REFLEX)
    dj = first[tj]
    disks = b.disk_array
    o_i, r_i = disks[di, :2], disks[di, 2]
    o_j, r_j = disks[dj, :2], disks[dj, 2]
    s = (r_i / (r_i + r_j))[:, None]
    tau = o_i + s * (o_j - o_i)  # tangency_point_circles, row by row
    cut_i = np.remainder(directions(o_i, tau) - directions(o_i, t_out_xy[ti]), TWO_PI).tolist()
    cut_j = np.remainder(directions(o_j, t_in_xy[tj]) - directions(o_j, tau), TWO_PI).tolist()
    # rows of numpy floats, as the scalar tangency_point_circles gave them
    taus = list(zip(tau[:, 0], tau[:, 1], strict=True))
    out = []
    for q, (i, j) in enumerate(zip(ti.tolist(), tj.tolist(), strict=True)):
        t = taus[q]
        d_i = around[i][-1]
        around[i][-1] = Side(d_i.disk, d_i.edge, d_i.start, t, d_i.sweep - cut_i[q])
        d_j = around[j][0]
        around[j][0] = Side(d_j.disk, d_j.edge, t, d_j.end, d_j.sweep - cut_j[q])
        out.append(
            (
                Side(None, i, t_out[i], t_in[j]),
                Side(d_j.disk, -1, t_in[j], t, cut_j[q]),
                Side(d_i.disk, -1, t, t_out[i], cut_i[q]),
            )
        )
    return out


def _still_touching(verts, fam, radii, touching, next_v):
    """Which flagged edges still have their two disks tangent (to rounding)."""
    out = touching.copy()
    a = np.nonzero(touching)[0]
    bv = next_v[a]
    ca = verts[a] + radii[a, None] * np.where(
        (fam.kind[a] == REFLEX)[:, None], fam.a2[a], fam.a1[a]
    )
    cb = verts[bv] + radii[bv, None] * fam.a1[bv]
    # math.dist as the scalar test had it (np.hypot may differ in the last bit)
    dist = np.fromiter(map(math.dist, ca.tolist(), cb.tolist()), float, len(a))
    gap = dist - radii[a] - radii[bv]
    out[a] = np.abs(gap) <= 1e-12 * (radii[a] + radii[bv])
    return out


def _point_holes(b: _Builder):
    """Point holes and the radius of the disk each would get with a bridge."""
    pts = np.asarray(b.region.points, float).reshape(-1, 2)
    if len(pts) == 0:
        return pts, np.zeros(0), np.zeros(0)
    d = b.disk_array
    radii, to_boundary = point_hole_radii(pts, b.edge_start, b.edge_end, d[:, :2], d[:, 2])
    for q, r in enumerate(radii):
        if not r > 0:
            raise ConstructionError(f"point hole {q} has no room for a disk")
    return pts, radii, to_boundary


def _connect(b: _Builder, outer, holes, points, point_radii, to_boundary):
    """Join every hole and point hole to the outer ring (module holes).

    Point holes join by tangency wherever they can, nearest first: a point
    hole's disk grows until it touches the joined polygon (the outer ring, the
    holes and point holes joined so far, their disks), when no hole or point
    hole not joined yet is in the way.  That costs the remainder region two
    sides and no bridge disk, against four sides and a bridge, and a point
    hole joined this way lets its neighbours join by touching it, so whole
    clusters of point holes hang off the boundary by tangencies.  When no point
    hole can join, the leftmost item not joined yet (a hole, or a point hole
    at its bridge-sized radius) is joined by the paper's bridge disk: every
    item not joined lies right of its leftmost point, so the bridge only
    touches the joined part.  Returns (the joined polygon, the ids of the
    point holes' rings, the number joined by tangency).
    """
    if not holes and not len(points):
        # nothing to join: no side index (0.25 s per 10^4 sides) is needed
        return list(outer), [], 0
    starts = []
    for h in holes:
        arr = b.arrays(h)
        j, p, n = leftmost_point(h, arr)
        starts.append((p[0], j, p, n))
    cell, margin = _index_cell(b, outer, holes, points)
    pool = SidePool(outer, b.disk_array, b.edge_normal, SideIndex(cell, margin))

    def join(ring, k, p, n):
        j, r, t = pool.first_hit(p, n)
        side = pool.sides[j]
        c = (p[0] + r * n[0], p[1] + r * n[1])
        if side.disk is None:
            t = b.edge_point(side.edge, t)
        kd = b.add_disk(c[0], c[1], r, "bridge", (f"hole side at {p}", f"side at {t}"))
        pool.disks = b.disk_array
        pool.replace(j, bridge_chain(side, t, ring, k, p, kd, c, b.centre(side), b.centre(ring[k])))

    pending_holes = sorted(range(len(holes)), key=lambda q: (starts[q][0], starts[q][2][1]))
    hole_sides = [s for h in holes for s in h]
    hole_arr = b.arrays(hole_sides) if hole_sides else None
    hole_of = np.concatenate([np.full(len(h), q) for q, h in enumerate(holes)] or [np.zeros(0)])
    hole_open = np.ones(len(holes), bool)
    # the sides of the holes not joined yet, bucketed as the pool's are (once a
    # point hole asks)
    hole_index: SideIndex | None = None
    hole_first = np.concatenate(([0], np.cumsum([len(h) for h in holes], dtype=np.int64)))
    side_open = np.ones(len(hole_sides), bool)
    pending = np.ones(len(points), bool)
    tree = None
    if len(points) > 1:
        from scipy.spatial import cKDTree

        tree = cKDTree(points)
    ids, tangent = [], 0

    def blocking_hole(x, r):
        """A hole not joined yet within reach of the disk (x, r), or None."""
        nonlocal hole_index
        if hole_arr is None or not hole_open.any():
            return None
        if hole_index is None:
            hole_index = SideIndex(cell, margin)
            hole_index.add(hole_arr, np.flatnonzero(side_open))
        rows, d = hole_index.near(hole_arr, x, r * (1 + 1e-6), side_open)
        if not len(d):
            return None
        j = int(np.argmin(d))
        return int(hole_of[rows[j]]) if d[j] <= r * (1 + 1e-6) else None

    def close_hole(h):
        hole_open[h] = False
        rows = np.arange(hole_first[h], hole_first[h + 1])
        side_open[rows] = False
        if hole_index is not None:
            hole_index.remove(rows.tolist())

    # point holes are tried nearest first (a heap keyed by an upper bound on
    # their distance to the joined polygon, lowered as disks join near them),
    # so the joined polygon grows inwards from the boundary like a front; one
    # that cannot join yet waits for what is in its way: a point hole not
    # joined yet, a hole, or (a tie or a touching point off its side) the
    # next bridge; it is tried again when that joins
    waiting: dict[int, set[int]] = {}
    hole_waiting: dict[int, set[int]] = {}
    geometry_waiting: set[int] = set()
    key = np.asarray(to_boundary, dtype=float).copy()
    heap = [(float(key[q]), q) for q in range(len(points))]
    heapq.heapify(heap)
    queued = set(range(len(points)))

    def requeue(items):
        for u in sorted(items):
            if pending[u] and u not in queued:
                heapq.heappush(heap, (float(key[u]), u))
                queued.add(u)

    def near_disk(c, r):
        """Lower the keys of the point holes near a new disk (c, r) of the joined polygon."""
        if tree is None:
            return
        for u in tree.query_ball_point(c, 3.0 * r):
            if pending[u]:
                d = math.hypot(points[u][0] - c[0], points[u][1] - c[1]) - r
                if d < key[u]:
                    key[u] = d
                    heapq.heappush(heap, (float(d), u))
                    queued.add(u)

    def try_tangent(q):
        x = (float(points[q][0]), float(points[q][1]))
        reach, blockers = _touching_radius(pool, x, q, points, pending, tree)
        if reach is None:
            if blockers:
                # the nearest one: it is most likely the last one in the way
                waiting.setdefault(blockers[0], set()).add(q)
            else:
                geometry_waiting.add(q)
            return False
        h = blocking_hole(x, reach[0])
        if h is not None:
            hole_waiting.setdefault(h, set()).add(q)
            return False
        r, j, t = reach
        k = b.add_disk(x[0], x[1], r, "point", (f"point hole {q}", f"touches side at {t}"))
        ids.append(b.open_region([Side(k, -1, t, t, TWO_PI)]))
        side = pool.sides[j]
        before, after = split_side(side, t, b.centre(side))
        pool.disks = b.disk_array
        pool.replace(j, [before, Side(k, -1, t, t, TWO_PI), after])
        point_radii[q] = r
        pending[q] = False
        requeue(waiting.pop(q, ()))
        near_disk(x, r)
        return True

    def bridge_radius(q):
        # half the distance to the joined polygon, if below the point hole's radius:
        # only the sides within twice that radius matter
        cap = float(point_radii[q])
        _, d = pool.near(points[q], 2.0 * cap)
        return min(cap, 0.5 * float(d.min())) if len(d) else cap

    by_x = sorted(range(len(points)), key=lambda q: (points[q][0], points[q][1]))
    first = 0
    while True:
        # tangency joins; a join frees the point holes waiting for it
        while heap:
            d, q = heapq.heappop(heap)
            if not pending[q] or d > key[q]:
                continue
            queued.discard(q)
            if try_tangent(q):
                tangent += 1
        while first < len(by_x) and not pending[by_x[first]]:
            first += 1
        if first == len(by_x) and not pending_holes:
            break
        # bridge the leftmost item not joined yet: the hole, or the point hole
        # of least x at its bridge-sized radius (every other point hole lies
        # right of that point, so outside the half-plane holding the bridge)
        q = by_x[first] if first < len(by_x) else -1
        r = bridge_radius(q) if q >= 0 else 0.0
        h = pending_holes[0] if pending_holes else -1
        if h >= 0 and (
            q < 0 or (starts[h][0], starts[h][2][1]) <= (points[q][0] - r, points[q][1])
        ):
            pending_holes.pop(0)
            close_hole(h)
            _, k, p, n = starts[h]
            join(holes[h], k, p, n)
            requeue(hole_waiting.pop(h, ()))
        else:
            x, y = float(points[q][0]), float(points[q][1])
            if not r > 0:
                raise ConstructionError(f"point hole {q} has no room for a disk")
            point_radii[q] = r
            pending[q] = False
            k = b.add_disk(x, y, r, "point", (f"point hole {q}",))
            p = (x - r, y)
            ring = [Side(k, -1, p, p, TWO_PI)]
            ids.append(b.open_region(ring))
            pool.disks = b.disk_array
            join(ring, 0, p, (-1.0, 0.0))
            requeue(waiting.pop(q, ()))
            near_disk((x, y), r)
        requeue(geometry_waiting)
        geometry_waiting.clear()
    return pool.ordered(), ids, tangent


#: a point hole's disk touching the joined polygon leaves this share of the
#: distance to every point hole not joined yet as room for that one's disk
POINT_ROOM = 0.1


def _touching_radius(pool, x, q, points, pending, tree):
    """Radius at which point hole q's disk touches the joined polygon, if that is safe.

    Safe: its nearest side is nearer than the next one by a margin (a single
    tangency), the touching point lies inside the side, and every point hole
    not joined yet keeps :data:`POINT_ROOM` of its distance to q free.  (The
    caller checks the holes not joined yet.)  Returns ((radius, side, point),
    ()) or (None, the nearest point hole not joined yet in the way, if any).
    The sides come from the pool's index: those near x only.
    """
    rows, d, reach = pool.nearest(x)
    if not len(d):
        return None, ()
    k = int(np.argmin(d))
    j = int(rows[k])
    r = float(d[k])
    if not (0 < r < np.inf):
        return None, ()
    if tree is not None:
        u = _nearest_blocker(tree, points, pending, x, q, r / (1 - POINT_ROOM))
        if u is not None:
            return None, (u,)
    # a second side about as near: not a single tangency
    tie = r * (1 + 1e-6)
    if tie > reach:
        rows, d = pool.near(x, tie)
    if np.count_nonzero(d <= tie) > 1:
        return None, ()
    arr = pool.arrays()
    t = tangency_point(arr, j, x, r)
    if not _within(arr, j, t):
        return None, ()
    return (r, j, t), ()


def _nearest_blocker(tree, points, pending, x, q, reach):
    """The point hole not joined yet, other than q, nearest to x within ``reach``, or None.

    The one of least ``math.dist`` (lowest index on ties) among the pending
    points of ``tree.query_ball_point(x, reach)``, found from the tree's k
    nearest (k growing) instead of every point of the ball: the ball of a
    point hole far from the joined polygon holds many.  A nearest one at the
    rim of the ball (to rounding) is settled by the ball query itself.
    """
    n = tree.n
    bound = reach * (1 + 1e-9)
    k = 8
    while True:
        k = min(k, n)
        dist, idx = tree.query(x, k=k, distance_upper_bound=bound)
        pairs = zip(np.atleast_1d(dist).tolist(), np.atleast_1d(idx).tolist(), strict=True)
        found = [(d, u) for d, u in pairs if u < n]
        more = len(found) == k < n  # points within the bound may be left out
        live = [d for d, u in found if u != q and pending[u]]
        if live:
            close = min(live) * (1 + 1e-10)
            if not more or found[-1][0] > close:
                cand = sorted(u for d, u in found if d <= close and u != q and pending[u])
                u = min(cand, key=lambda u: math.dist(points[u], x))
                if math.dist(points[u], x) < reach * (1 - 1e-9):
                    return u
                break
        elif not more:
            return None
        if k == n:
            break
        k *= 4
    near = [u for u in tree.query_ball_point(x, reach) if pending[u] and u != q]
    return min(sorted(near), key=lambda u: math.dist(points[u], x)) if near else None


#: bucket cells are this many times the mean spacing of the sides (the cost
#: hardly depends on it between 1 and 3)
CELL_FACTOR = 2.0


def _index_cell(b: _Builder, outer, holes, points):
    """Cell size and slack of the buckets that index the joined polygon's sides.

    About as many cells as the polygon will have sides once every hole is
    joined (each hole brings its sides and a bridge's four, each point hole
    two to four), over the region's bounding box; the slack covers rounding
    at the coordinates' scale.
    """
    lo, hi = b.verts.min(axis=0), b.verts.max(axis=0)
    ext = hi - lo
    n_sides = len(outer) + sum(len(h) + 4 for h in holes) + 4 * len(points)
    cell = CELL_FACTOR * math.sqrt(float(ext[0] * ext[1]) / max(n_sides, 1))
    scale = float(np.abs(b.verts).max() + ext.max())
    return max(cell, 1e-12 * scale), 1e-9 * scale


def _admissible(sides):
    if len(sides) > 4:
        return False
    objs = [(s.disk, s.edge) for s in sides]
    if len(set(objs)) != len(objs):
        return False
    return all(s.disk is None or s.sweep < TWO_PI - 1e-9 for s in sides)


def _stage2(b: _Builder, regions, quads=None):
    """Stage 2's triangulation of final regions, all at once (triangles None where none applies).

    The results are kept for the assembly (:attr:`Packing.constructions`); the
    four-sided regions are triangulated together, in numpy batches, with the
    very results of the region-by-region constructions
    (:func:`.assemble.triangulate_sides_many`; ``quads``: their sides' arrays,
    see there).
    """
    from ..triangulation.assemble import triangulate_sides_many

    return triangulate_sides_many(
        regions, b.disk_array, b.edge_start, b.edge_end, b.edge_normal, quads
    )


def _level_checks(table: SideArrays, rows, sizes):
    """:func:`_admissible` of a level's regions, and their sides' arrays for :func:`_stage2`.

    Region i's sides are rows ``rows[at[i]:at[i] + sizes[i]]`` of ``table``
    (``at`` the running sum of ``sizes``), whose values are the :class:`Side`
    objects' own: a side's object is its disk or its edge (an arc's edge is
    always -1, a straight side's disk None), as ``table.obj`` says.  Returns
    (admissible, four) masks and the ``quads`` of the admissible four-sided
    regions, in order.
    """
    sizes = np.asarray(sizes, dtype=np.int64)
    small = sizes <= 4
    # the regions of at most four sides, their rows padded to four with their last
    at = (np.cumsum(sizes) - sizes)[small]
    k = np.arange(4)
    grid = at[:, None] + np.minimum(k, sizes[small][:, None] - 1)
    real = k < sizes[small][:, None]
    r = rows[grid]
    obj = table.obj[r]
    arc = table.is_arc[r]
    ok = np.all(~real | ~arc | (table.sweep[r] < TWO_PI - 1e-9), axis=1)
    for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        ok &= ~(real[:, j] & (obj[:, i] == obj[:, j]))
    admissible = np.zeros(len(sizes), bool)
    admissible[small] = ok
    four = admissible & (sizes == 4)
    sel = four[small]
    quads = (~arc[sel], np.where(arc[sel], obj[sel], -1 - obj[sel]), table.start[r[sel]])
    return admissible, four, quads


def _awkward_side(sides):
    """The side a further split should be centred on: a straight side, else a reflex arc."""
    for j, s in enumerate(sides):
        if s.disk is None:
            return j
    return max(range(len(sides)), key=lambda j: sides[j].sweep)


def _subdivide(b: _Builder, big, big_id):
    """Split arc polygons until each has at most four sides (Lemma 1).

    Breadth first: every region of one level is checked (stage 2 on the
    four-sided ones, all at once: :func:`_stage2`), the split disks of those
    to split are searched for together (:func:`.subdivide.find_split_disks`),
    and then the regions are split in queue order, so that disks and regions
    are numbered as if one at a time.  A piece's side arrays are its parent's
    rows plus three new ones.  A big polygon gets several disjoint disks in one round
    (:func:`.subdivide._many_disks`), which keeps the recursion a few levels
    deep: its disks are placed (numbered in rank order), then the polygon is
    closed and its pieces, the faces of its boundary and the disks, created.

    A level of :data:`HALVES_MIN_SIDES` sides or more is cut in two halves,
    each subdivided to the end, the second in a forked child when two cores
    are usable (:func:`_in_halves`).

    A four-sided region that none of the stage 2 constructions can take (a
    straight or reflex side in an uncentred configuration, rare) is split once
    more by the disk tangent to that side and its two neighbours; the two
    three-sided pieces always triangulate and the four-sided one is retried.
    """
    # The levels make millions of small objects (sides, pieces, rows) and no
    # reference cycles: the cyclic collector's full passes over all of them cost
    # a tenth of the time (simple_polygon 10^4) and free nothing.
    with cycle_free():
        return _subdivide_levels(b, big, big_id)


#: a level's regions with this many sides in all or more are split in two halves
#: (:func:`_in_halves`), the second one subdivided in a forked process when two
#: cores are usable; 10^4-vertex polygons reach it after their first level
HALVES_MIN_SIDES = 20_000


#: the second half's share of a halved level's sides: a little less than half, for
#: the child that subdivides it then packs its regions into arrays and pickles them
#: (1.5 s at simple 10^5, where the halves take some 14.5 s each), while this
#: process waits
SECOND_SHARE = 0.47


class _Guard:
    """The subdivision's bound on splits (against a loop that would not end)."""

    def __init__(self, limit):
        self.count, self.limit = 0, limit

    def tick(self):
        self.count += 1
        if self.count > self.limit:
            raise ConstructionError("subdivision does not terminate")


def _subdivide_levels(b: _Builder, big, big_id):
    """:func:`_subdivide`'s levels, one after the other; a big level's regions in halves."""
    b.extra_splits = 0
    guard = _Guard(100 * (len(b.verts) + len(b.region.points) + 10))
    # the queue holds (sides, where their arrays are in `table`, region id);
    # one level of the recursion is the queue's contents at a time
    return _to_the_end(b, [(big, None, big_id)], None, guard, halve=True)


def _to_the_end(b: _Builder, queue, table, guard, halve=False):
    """The final regions of ``queue``'s regions, level after level; with ``halve``,
    from the first level of :data:`HALVES_MIN_SIDES` sides on in halves (:func:`_in_halves`)."""
    final: list[tuple[tuple[Side, ...], int, Any]] = []
    while queue:
        if halve and len(queue) > 1 and sum(len(s) for s, _, _ in queue) >= HALVES_MIN_SIDES:
            return final + _in_halves(b, queue, table, guard)
        queue, table = _level(b, queue, table, final, guard)
    return final


def _in_halves(b: _Builder, queue, table, guard):
    """The final regions of ``queue``'s, subdivided in two halves, the first then the second.

    The halves are the queue's regions before and after a cut of its
    sides (the second with :data:`SECOND_SHARE` of them); each is subdivided
    to the end on its own (a region's disks are those it gets alone), so the
    second can run in a forked child beside the first
    (:func:`nonobtuse.forked.beside`, not with a recorder: the events are
    this process's), its disks and regions numbered from where the first
    half's end.  The same packing either way.
    """
    from .. import forked

    sizes = np.cumsum([len(sides) for sides, _, _ in queue])
    cut = np.searchsorted(sizes, sizes[-1] * (1 - SECOND_SHARE))
    cut = min(max(int(cut) + 1, 1), len(queue) - 1)
    first, second = queue[:cut], queue[cut:]
    disks0, regions0 = len(b.disks), b.next_id
    # each half may split as often as the whole still could
    theirs = _Guard(guard.limit)
    theirs.count = guard.count

    parent = os.getpid()

    def there():
        extra0 = b.extra_splits
        out = _to_the_end(b, second, table, theirs)
        if os.getpid() != parent:  # the answer crosses a pipe: sides as arrays
            out = _packed(out)
        return (
            out,
            b.disks[disks0:],
            b.kinds[disks0:],
            b.next_id - regions0,
            b.extra_splits - extra0,
        )

    def here():
        return _to_the_end(b, first, table, guard)

    if b.rec is not None:
        mine = here()
        return mine + there()[0]
    got, mine, redone = forked.beside(there, here)
    if redone:  # numbered after the first half's already
        return mine + got[0]
    out, disks, kinds, regions, extra = got
    return mine + _renumbered(b, out, disks, kinds, regions, extra, disks0, regions0)


def _renumbered(b: _Builder, out, disks, kinds, regions, extra, disks0, regions0):
    """A child's final regions (disks from ``disks0``, regions from ``regions0``) and
    its disks, numbered after this process's."""
    shift_d, shift_r = len(b.disks) - disks0, b.next_id - regions0
    b.add_disks(disks, kinds)
    b.next_id += regions
    b.extra_splits += extra
    counts, rids, packed_dones, disk, edge, start, end, sweep = out
    dones = _unpacked_dones(*packed_dones)
    which = np.where(disk >= disks0, disk + shift_d, disk).astype(object)
    which[disk < 0] = None
    rids = np.where(rids >= regions0, rids + shift_r, rids).tolist()
    # (tuple.__new__ straight from the columns: a sixth less than calling Side)
    starts, ends = (zip(*a.T.tolist(), strict=True) for a in (start, end))
    columns = (which.tolist(), edge.tolist(), starts, ends)
    sides = list(map(tuple.__new__, repeat(Side), zip(*columns, sweep.tolist(), strict=True)))
    at = np.concatenate(([0], np.cumsum(counts))).tolist()
    return [(tuple(sides[at[i] : at[i + 1]]), rids[i], dones[i]) for i in range(len(counts))]


def _packed(out):
    """:func:`_in_halves`'s final regions as arrays (a Side takes 6 us to pickle and load)."""
    sides = list(chain.from_iterable(region for region, _, _ in out))
    n = len(sides)
    # the sides' fields as columns (zip), read by np.fromiter: np.array of a list
    # of pairs takes several times longer
    disk, edge, start, end, sweep = zip(*sides, strict=True) if n else ((),) * 5
    return (
        np.array([len(region) for region, _, _ in out], dtype=np.int64),
        np.array([rid for _, rid, _ in out], dtype=np.int64),
        _packed_dones([done for _, _, done in out]),
        np.fromiter((-1 if d is None else d for d in disk), np.int64, n),
        np.fromiter(edge, np.int64, n),
        np.fromiter(chain.from_iterable(start), np.float64, 2 * n).reshape(-1, 2),
        np.fromiter(chain.from_iterable(end), np.float64, 2 * n).reshape(-1, 2),
        np.fromiter(sweep, np.float64, n),
    )


def _packed_dones(dones):
    """Stage 2's results of :func:`_packed`'s regions, their triangle arrays as one
    (a small array pickles in 12 us)."""
    flat = [
        i
        for i, d in enumerate(dones)
        if d is not None and isinstance(d[0], np.ndarray) and d[0].dtype == np.float64
    ]
    arrays = [dones[i][0] for i in flat]
    rest = list(dones)
    for i in flat:
        rest[i] = (None, *dones[i][1:])
    whole = np.concatenate(arrays) if arrays else np.zeros((0, 3, 2))
    return flat, [len(a) for a in arrays], whole, rest


def _unpacked_dones(flat, sizes, whole, rest):
    """:func:`_packed_dones` undone: read-only views of one array, as stage 2 keeps them."""
    whole.flags.writeable = False
    out = list(rest)
    at = 0
    for i, k in zip(flat, sizes, strict=True):
        out[i] = (whole[at : at + k], *rest[i][1:])
        at += k
    return out


def _level(b: _Builder, level, table, final, guard):
    """One level of :func:`_subdivide`: the final regions of ``level`` go to ``final``;
    returns the next level's queue and table."""
    queue: list[tuple[Any, Any, int]] = []
    done: dict[int, Any] = {}
    jobs, prefer = [], []
    level_sizes = [len(sides) for sides, _, _ in level]
    if table is None:
        admissible = [_admissible(sides) for sides, _, _ in level]
        checked = [i for i, m in enumerate(level_sizes) if admissible[i] and m == 4]
        quads = None
    else:
        # the level's sides are rows of `table`: the checks read them there
        level_rows = gather_rows([spec for _, spec, _ in level])
        adm, four, quads = _level_checks(table, level_rows, level_sizes)
        admissible = adm.tolist()
        checked = np.nonzero(four)[0].tolist()
    # stage 2 on the level's four-sided regions together (no disk is added
    # before the level's checks are done)
    regions = [level[i][0] for i in checked]
    results = dict(zip(checked, _stage2(b, regions, quads), strict=True))
    for i, (sides, _, _) in enumerate(level):
        p = None
        if admissible[i]:
            tris = results.get(i)
            if tris is None or tris[0] is not None:
                done[i] = tris
                continue
            p = _awkward_side(sides)
            b.extra_splits += 1
        jobs.append(i)
        prefer.append(p)
    if not jobs:
        final.extend((tuple(sides), rid, done[i]) for i, (sides, _, rid) in enumerate(level))
        return queue, table
    if table is None:  # the first level: one polygon
        arr = b.arrays(level[0][0])
    else:
        pick = np.zeros(len(level), bool)
        pick[jobs] = True
        arr = table.take(level_rows[np.repeat(pick, level_sizes)])
    sizes = [level_sizes[i] for i in jobs]
    offsets = np.concatenate(([0], np.cumsum(sizes, dtype=np.int64)))
    found = find_split_disks(arr, offsets, [m <= 4 for m in sizes], prefer, many=True)
    new_sides: list[Side] = []
    job = {i: q for q, i in enumerate(jobs)}
    for i, (sides, _, rid) in enumerate(level):
        if i in done:
            final.append((tuple(sides), rid, done[i]))
            continue
        guard.tick()
        q = job[i]
        first, m = int(offsets[q]), sizes[q]
        res = found[q]
        if res is None:
            if m <= 4:
                raise ConstructionError(no_disk_message(m))
            # No disk on three non-consecutive sides was found (a polygon whose
            # arcs sweep more than pi can hide it from the samples): a disk on
            # three consecutive sides still cuts off two three-sided regions and
            # leaves a smaller polygon; the loop guard bounds the retries.
            alone = arr.take(np.arange(first, first + m))
            res = [find_split_disk(alone, allow_consecutive=True)]
        if len(res) > 1:
            at = len(arr) + len(new_sides)
            new_sides += _split_many(b, sides, arr, first, rid, res, queue, at)
            continue
        disk, touch = res[0]
        k = len(b.disks)
        pieces, _ = split_polygon(sides, arr, k, disk, touch, first)
        # the event's labels only when someone listens
        touches = tuple(_describe(sides[j]) for j in touch) if b.rec is not None else ()
        counts = piece_sizes(sorted(int(j) for j in touch), m) if b.rec is not None else ()
        b.add_disk(disk[0], disk[1], disk[2], "split", touches, tuple(counts))
        b.close_region(rid)
        rows = piece_rows(pieces, first, m, touch, len(arr) + len(new_sides))
        for piece, r in zip(pieces, rows, strict=True):
            new_sides += (piece[0], piece[-2], piece[-1])
            queue.append((piece, r, b.open_region(piece)))
    if new_sides:
        table = SideArrays.concat((arr, b.arrays(new_sides)))
    return queue, table


def _split_many(b: _Builder, sides, arr, first, rid, found, queue, new):
    """Split region ``rid`` by several disjoint disks at once (see :func:`.split_polygon_many`).

    The disks are numbered in the order found, the pieces in boundary order;
    the region's arrays are rows ``first``.. of ``arr``, and the pieces' new
    sides, returned, will be rows ``new``.. of the next level's table.
    """
    k = len(b.disks)
    placed = [(k + p, disk, touch) for p, (disk, touch) in enumerate(found)]
    pieces, kept = split_polygon_many(sides, arr, placed, first)
    if b.rec is not None:
        # each disk's pieces: those with an arc of it
        around: dict[int, list[int]] = {}
        for piece in pieces:
            for s in piece:
                if s.disk is not None and s.disk >= k:
                    around.setdefault(s.disk, []).append(len(piece))
    for index, disk, touch in placed:
        touches = tuple(_describe(sides[j]) for j in touch) if b.rec is not None else ()
        counts = tuple(around[index]) if b.rec is not None else ()
        b.add_disk(disk[0], disk[1], disk[2], "split", touches, counts)
    b.close_region(rid)
    out: list[Side] = []
    for piece, rows, spec in zip(pieces, kept, piece_rows_many(kept, first, new), strict=True):
        out += [s for s, j in zip(piece, rows, strict=True) if j < 0]
        queue.append((piece, spec, b.open_region(piece)))
    return out


def _describe(s: Side):
    return f"disk {s.disk}" if s.disk is not None else f"edge {s.edge}"


def pack(region, *, recorder=None, tighten=True) -> Packing:
    """Stage 1 of the algorithm: pack ``region`` with disks (paper Section 3).

    Parameters
    ----------
    region : a :class:`nonobtuse.Region` (or anything :func:`nonobtuse.region.as_region`
        accepts: a shapely Polygon, a coordinate sequence).
    recorder : optional object with ``emit(event)``; receives the events of
        :mod:`nonobtuse.frames.events` in algorithm order.

    Returns
    -------
    Packing
        Disks and remainder regions; every region has three or four sides and
        the disks do not overlap.  Cost: near-linear for the corner and hole
        steps; the subdivision is O(m log m) per split of an m-sided polygon.
    """
    from ..region import as_region

    region = as_region(region)
    # the builder emits the detail events, only to a recorder that wants them
    b = _Builder(region, detailed(recorder), tighten)
    if recorder is not None:
        recorder.emit(StageStarted("corners"))
    rings, corner_regions, edge_regions = _corners(b)
    corner_ids = [b.open_region(sides, v) for v, sides in corner_regions]
    edge_ids = [b.open_region(sides) for sides in edge_regions]
    points, point_radii, to_boundary = _point_holes(b)
    ring_ids = [b.open_region(r) for r in rings]
    if recorder is not None:
        recorder.emit(StageStarted("holes"))
    big, point_ids, tangent_points = _connect(
        b, rings[0], rings[1:], points, point_radii, to_boundary
    )
    ring_ids += point_ids
    if len(ring_ids) > 1:
        for k in ring_ids:
            b.close_region(k)
        big_id = b.open_region(big)
    else:
        big_id = ring_ids[0]
    if recorder is not None:
        recorder.emit(StageStarted("subdivision"))
    final = _subdivide(b, big, big_id)
    regions = [
        RemainderRegion(s, v, k) for (v, s), k in zip(corner_regions, corner_ids, strict=True)
    ]
    regions += [RemainderRegion(s, -1, k) for s, k in zip(edge_regions, edge_ids, strict=True)]
    constructions = {}
    for s, k, done in final:
        if done is not None:
            constructions[len(regions)] = done
        regions.append(RemainderRegion(s, -1, k))
    return Packing(
        region=region,
        disks=b.disk_array.copy(),
        disk_kinds=np.array(b.kinds, dtype=object),
        overlaps=np.zeros((0, 2), dtype=np.int64),
        regions=tuple(regions),
        vertices=b.verts.copy(),
        edge_start=b.edge_start.copy(),
        edge_end=b.edge_end.copy(),
        edge_normal=b.edge_normal.copy(),
        constructions=constructions,
        big_sides=len(big),
        extra_splits=b.extra_splits,
        touching_edges=len(edge_regions),
        touching_points=tangent_points,
        shared_edges=b.shared_edges,
    )
