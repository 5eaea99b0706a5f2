"""Arc polygons: the remainder regions of the disk packing (paper Section 3).

An arc polygon is a cyclic list of :class:`Side` objects, traversed with the
region on the left.  A side is a straight piece of an edge of P or an arc of a
packed disk; the region lies outside every disk, so arcs are traversed
clockwise around their disk.  Consecutive sides meet at a tangency point (the
region has a zero angle there), except at the corners of P inside corner
regions.

The vectorised helpers here (side arrays, distances, samples) are what the
stage 1 searches are built on; they cost O(m) numpy work for m sides.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely

TWO_PI = 2.0 * math.pi


class Side(NamedTuple):
    """One side of an arc polygon.

    Attributes
    ----------
    disk : index of the disk whose arc this is, or None for a straight side.
    edge : index of P's edge a straight side lies on (-1 for arcs).
    start, end : the polygon's vertices at the two ends, in traversal order.
    sweep : for an arc, the clockwise angle from ``start`` to ``end`` around
        the disk centre, in (0, 2 pi]; a full circle has start == end.

    A named tuple (immutable, compared and hashed by value): the packing of a
    10^5-vertex polygon makes some three million of them, and a tuple is
    built in under half a frozen dataclass's time, and pickled faster.
    """

    disk: int | None
    edge: int
    start: tuple[float, float]
    end: tuple[float, float]
    sweep: float = 0.0

    @property
    def is_arc(self) -> bool:
        return self.disk is not None


def cw_angle(o, p, q):
    """Clockwise angle in [0, 2 pi) from the direction o->p to the direction o->q."""
    a = math.atan2(p[1] - o[1], p[0] - o[0])
    b = math.atan2(q[1] - o[1], q[0] - o[0])
    d = (a - b) % TWO_PI
    return d


class SideArrays:
    """Column arrays of a list of sides, for vectorised queries.

    ``is_arc`` (m,), ``start``/``end`` (m, 2), ``centre`` (m, 2) and ``radius``
    (m,) of arcs, ``normal`` (m, 2) inward unit normal of straight sides,
    ``angle0`` (m,) start angle of arcs, ``sweep`` (m,).
    """

    __slots__ = ("is_arc", "start", "end", "centre", "radius", "normal", "angle0", "sweep", "obj")

    def __init__(self, sides, disks, edge_normals):
        m = len(sides)
        # one pass over the sides into one float table (disk and edge indices are
        # exact in float64), then column copies
        rows = np.array(
            [(*s.start, *s.end, s.sweep, -1 if s.disk is None else s.disk, s.edge) for s in sides],
            dtype=float,
        ).reshape(m, 7)
        self.start = rows[:, 0:2].copy()
        self.end = rows[:, 2:4].copy()
        self.sweep = rows[:, 4].copy()
        dk = rows[:, 5].astype(np.int64)
        ek = rows[:, 6].astype(np.int64)
        arc = self.is_arc = dk >= 0
        self.obj = np.where(arc, dk, -1 - ek)
        self.centre = np.zeros((m, 2))
        self.radius = np.zeros(m)
        self.normal = np.zeros((m, 2))
        if arc.any():
            d = disks[dk[arc]]
            self.centre[arc] = d[:, :2]
            self.radius[arc] = d[:, 2]
        if not arc.all():
            self.normal[~arc] = edge_normals[ek[~arc]]
        rel = self.start - self.centre
        self.angle0 = np.where(arc, np.arctan2(rel[:, 1], rel[:, 0]), 0.0)

    def take(self, idx):
        """The arrays of the sides ``idx`` (in that order), gathered from these rows."""
        out = object.__new__(SideArrays)
        for f in SideArrays.__slots__:
            setattr(out, f, getattr(self, f)[idx])
        return out

    @staticmethod
    def concat(parts):
        """The arrays of the sides of ``parts`` one after the other."""
        out = object.__new__(SideArrays)
        for f in SideArrays.__slots__:
            setattr(out, f, np.concatenate([getattr(p, f) for p in parts]))
        return out

    def __len__(self):
        return len(self.is_arc)

    def lengths(self):
        seg = np.hypot(*(self.end - self.start).T)
        return np.where(self.is_arc, self.radius * self.sweep, seg)

    def in_arc(self, idx, points, slack=0.0):
        """Whether each point's direction from the arc centre lies within the arc."""
        c = self.centre[idx]
        ang = np.arctan2(points[:, 1] - c[:, 1], points[:, 0] - c[:, 0])
        off = (self.angle0[idx] - ang) % TWO_PI
        sw = self.sweep[idx]
        return (off <= sw + slack) | (off >= TWO_PI - slack)

    def distances(self, x):
        """Distance from point ``x`` to every side (as a curve; negative inside an arc's disk)."""
        return SideDistances(self)(x)

    def point_at(self, idx, frac):
        """Points at fractions ``frac`` along sides ``idx`` (by length)."""
        idx = np.asarray(idx)
        frac = np.asarray(frac, dtype=float)
        pts = self.start[idx] + frac[:, None] * (self.end[idx] - self.start[idx])
        arc = self.is_arc[idx]
        if arc.any():
            j = idx[arc]
            ang = self.angle0[j] - frac[arc] * self.sweep[j]
            pts[arc] = self.centre[j] + self.radius[j][:, None] * np.column_stack(
                (np.cos(ang), np.sin(ang))
            )
        return pts


class SideDistances:
    """Distances from points to the sides of a :class:`SideArrays`.

    The per-side terms (segment directions and squared lengths) are computed
    once, for queries of many points: ``SideDistances(arr)(x)`` equals
    ``arr.distances(x)``, and :meth:`pairs` measures point i to side
    ``rows[i]`` for many pairs in one go.
    """

    __slots__ = ("arr", "ab", "ab2")

    def __init__(self, arr: SideArrays):
        self.arr = arr
        self.ab = arr.end - arr.start
        self.ab2 = np.maximum(np.einsum("ij,ij->i", self.ab, self.ab), 1e-300)

    def __call__(self, x):
        m = len(self.arr)
        return self.pairs(np.broadcast_to(np.asarray(x, dtype=float), (m, 2)), np.arange(m))

    def pairs(self, x, rows):
        """Distance from each point ``x[i]`` to side ``rows[i]`` (as a curve; negative
        inside an arc's disk)."""
        arr = self.arr
        out = np.empty(len(rows))
        arc = arr.is_arc[rows]
        seg = np.nonzero(~arc)[0]
        if len(seg):
            r = rows[seg]
            ax, ab = x[seg] - arr.start[r], self.ab[r]
            t = np.minimum(np.maximum(np.einsum("ij,ij->i", ax, ab) / self.ab2[r], 0.0), 1.0)
            p = ax - t[:, None] * ab
            out[seg] = np.hypot(p[:, 0], p[:, 1])
        arc = np.nonzero(arc)[0]
        if len(arc):
            r, xa = rows[arc], x[arc]
            c = arr.centre[r]
            dx, dy = xa[:, 0] - c[:, 0], xa[:, 1] - c[:, 1]
            # the point's direction lies within the arc: the nearest point is on it
            off = (arr.angle0[r] - np.arctan2(dy, dx)) % TWO_PI
            inside = (off <= arr.sweep[r]) | (off >= TWO_PI)
            ds, de = xa - arr.start[r], xa - arr.end[r]
            ends = np.minimum(np.hypot(ds[:, 0], ds[:, 1]), np.hypot(de[:, 0], de[:, 1]))
            out[arc] = np.where(inside, np.hypot(dx, dy) - arr.radius[r], ends)
        return out


def split_side(side: Side, t, centre=None):
    """Cut a side at a point ``t`` on it; returns the pieces before and after."""
    t = (float(t[0]), float(t[1]))
    if side.disk is None:
        return (Side(None, side.edge, side.start, t), Side(None, side.edge, t, side.end))
    a = cw_angle(centre, side.start, t)
    if a > side.sweep:  # t a hair before start: rounding
        a = 0.0 if a > 0.5 * (side.sweep + TWO_PI) else side.sweep
    return (
        Side(side.disk, -1, side.start, t, a),
        Side(side.disk, -1, t, side.end, side.sweep - a),
    )


def arc_polygon_area(sides, disks):
    """Area enclosed by an arc polygon (Green's theorem on segments and arcs).

    Computed about the polygon's first vertex, so that regions far from the
    origin lose no digits to cancellation.
    """
    x0, y0 = sides[0].start
    total = 0.0
    for s in sides:
        ax, ay = s.start[0] - x0, s.start[1] - y0
        if s.disk is None:
            bx, by = s.end[0] - x0, s.end[1] - y0
            total += ax * by - bx * ay
        else:
            cx, cy, r = disks[s.disk]
            ox, oy = cx - x0, cy - y0
            a0 = math.atan2(s.start[1] - cy, s.start[0] - cx)
            a1 = a0 - s.sweep
            # integral of x dy - y dx along the circle from a0 to a1 (clockwise)
            total += (
                ox * (r * math.sin(a1) - r * math.sin(a0))
                - oy * (r * math.cos(a1) - r * math.cos(a0))
                + r * r * (a1 - a0)
            )
    return 0.5 * total


def disk_boxes(centres, radii):
    """The bounding squares of disks (centres (k, 2), radii (k,)), as shapely boxes."""
    x, y = centres[:, 0], centres[:, 1]
    return shapely.box(x - radii, y - radii, x + radii, y + radii)
