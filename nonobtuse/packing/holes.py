"""Stage 1b: connecting holes to the outer boundary (paper Section 3).

We follow the paper's own implementation: take the hole (a polygonal hole with
its corner disks, or the disk of a point hole) whose leftmost point is
leftmost, and grow the disk tangent at that point to the vertical line through
it, towards the left, until it first touches a side of the part already
connected (the outer boundary, its disks, the holes joined before and their
bridge disks).  Because the growing disk stays left of the vertical line and
every hole not yet joined lies right of it, the first touch is always on the
connected part, so each bridge disk joins one new hole and the remainder
region stays one arc polygon whose boundary gets the bridge's two arcs.

Why this and not Eppstein's MST method: it needs no permitted overlaps (every
four-sided region keeps tangent sides) and it is a plain first-hit query; the
query scans the connected polygon's sides with numpy, O(m) per hole.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConstructionError
from .arcpolygon import Side, SideArrays, cw_angle, split_side


def leftmost_point(sides, arr: SideArrays):
    """(index of side, point, inward normal) at the leftmost point of a closed ring."""
    best: tuple = (math.inf, None, None, None)
    for j, s in enumerate(sides):
        if s.disk is not None:
            o = arr.centre[j]
            rho = arr.radius[j]
            p = (o[0] - rho, o[1])
            if arr.in_arc(np.array([j]), np.array([p]))[0]:
                cand = (p[0], j, p, (-1.0, 0.0))
            else:
                continue
        else:
            a, b = s.start, s.end
            if a[0] == b[0]:
                p = (a[0], 0.5 * (a[1] + b[1]))
                cand = (p[0], j, p, tuple(arr.normal[j]))
            else:
                continue
        if cand[0] < best[0]:
            best = cand
    if best[1] is None:
        # the leftmost point is a tangency point: step a little into a side
        j = int(np.argmin(np.minimum(arr.start[:, 0], arr.end[:, 0])))
        p = tuple(arr.point_at(np.array([j]), np.array([0.5]))[0])
        if arr.is_arc[j]:
            o = arr.centre[j]
            n = np.subtract(p, o) / arr.radius[j]
        else:
            n = arr.normal[j]
        return j, p, (float(n[0]), float(n[1]))
    return best[1], best[2], best[3]


def first_hit(arr: SideArrays, p, n, active=None):
    """First side touched by the disk tangent at p with inward normal n as it grows.

    ``active`` (optional mask) leaves out sides no longer in the polygon.
    Returns (side index, radius, touching point).
    """
    px, py = p
    nx, ny = n
    m = len(arr)
    r = np.full(m, np.inf)
    seg = ~arr.is_arc
    u = arr.normal
    with np.errstate(divide="ignore", invalid="ignore"):
        s0 = (px - arr.start[:, 0]) * u[:, 0] + (py - arr.start[:, 1]) * u[:, 1]
        den = 1.0 - (nx * u[:, 0] + ny * u[:, 1])
        rl = np.where(seg & (s0 > 0) & (den > 1e-15), s0 / den, np.inf)
        wx, wy = px - arr.centre[:, 0], py - arr.centre[:, 1]
        rho = arr.radius
        num = wx * wx + wy * wy - rho * rho
        den2 = 2.0 * (rho - (nx * wx + ny * wy))
        rc = np.where(arr.is_arc & (num > 0) & (den2 > 0), num / den2, np.inf)
    r = np.where(seg, rl, rc)
    fin = np.isfinite(r)
    r = np.where(fin, r, 0.0)  # placeholders: inf sides are dropped below
    cx = px + r * nx
    cy = py + r * ny
    # touching points, and whether they lie within the side
    tx = np.where(seg, cx - r * u[:, 0], 0.0)
    ty = np.where(seg, cy - r * u[:, 1], 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        dc = np.hypot(cx - arr.centre[:, 0], cy - arr.centre[:, 1])
        tx = np.where(seg, tx, arr.centre[:, 0] + rho * (cx - arr.centre[:, 0]) / dc)
        ty = np.where(seg, ty, arr.centre[:, 1] + rho * (cy - arr.centre[:, 1]) / dc)
    ok = np.zeros(m, bool)
    idx = np.nonzero(fin & seg)[0]
    if len(idx):
        ab = arr.end[idx] - arr.start[idx]
        s = (
            (tx[idx] - arr.start[idx, 0]) * ab[:, 0] + (ty[idx] - arr.start[idx, 1]) * ab[:, 1]
        ) / (ab[:, 0] ** 2 + ab[:, 1] ** 2)
        ok[idx] = (s >= 0) & (s <= 1)
    idx = np.nonzero(fin & arr.is_arc)[0]
    if len(idx):
        ok[idx] = arr.in_arc(idx, np.column_stack((tx[idx], ty[idx])))
    r = np.where(ok & fin, r, np.inf)
    if active is not None:
        r = np.where(active, r, np.inf)
    # a touch at a vertex of the polygon (both sides' ends) would be degenerate
    q = (
        np.vstack((arr.start, arr.end))
        if active is None
        else np.vstack((arr.start[active], arr.end[active]))
    )
    dq = q - np.array(p)
    proj = dq[:, 0] * nx + dq[:, 1] * ny
    with np.errstate(divide="ignore", invalid="ignore"):
        rv = np.where(proj > 0, (dq[:, 0] ** 2 + dq[:, 1] ** 2) / (2 * proj), np.inf)
    j = int(np.argmin(r))
    if not np.isfinite(r[j]):
        raise ConstructionError(f"bridge disk from {p} touches nothing")
    if rv.min() < r[j] * (1 - 1e-9):
        raise ConstructionError(f"bridge disk from {p} touches a vertex of the packing first")
    return j, float(r[j]), (float(tx[j]), float(ty[j]))


def _empty(s: Side):
    if s.disk is None:
        return s.start == s.end
    return s.sweep <= 0.0


class SidePool:
    """The polygon being joined, as a linked cycle of sides over growing arrays.

    Splicing a hole in replaces one side by a chain of new ones; the column
    arrays of :class:`SideArrays` only ever grow (a replaced side is marked
    inactive), so each bridge costs O(new sides) Python work plus the O(m)
    numpy first-hit query, instead of rebuilding the polygon's arrays.
    """

    FIELDS = ("is_arc", "start", "end", "centre", "radius", "normal", "angle0", "sweep", "obj")

    def __init__(self, sides, disks, edge_normal):
        self.disks, self.edge_normal = disks, edge_normal
        self.sides: list[Side] = []
        self.nxt: list[int] = []
        self.prv: list[int] = []
        self.size = 0
        self.buf = {}
        self._append(sides)
        n = len(sides)
        self.nxt = [(i + 1) % n for i in range(n)]
        self.prv = [(i - 1) % n for i in range(n)]

    def _append(self, sides):
        """Add sides to the pool (unlinked); returns their indices."""
        new = SideArrays(sides, self.disks, self.edge_normal)
        k = len(sides)
        if not self.buf:
            cap = max(16, 2 * k)
            self.buf = {
                f: np.zeros((cap,) + getattr(new, f).shape[1:], getattr(new, f).dtype)
                for f in self.FIELDS
            }
            self.buf["active"] = np.zeros(cap, bool)
        cap = len(self.buf["active"])
        if self.size + k > cap:
            grow = max(cap, self.size + k)
            for f, a in self.buf.items():
                self.buf[f] = np.concatenate((a, np.zeros((grow,) + a.shape[1:], a.dtype)))
        for f in self.FIELDS:
            self.buf[f][self.size : self.size + k] = getattr(new, f)
        self.buf["active"][self.size : self.size + k] = True
        first = self.size
        self.size += k
        self.sides.extend(sides)
        self.nxt.extend([-1] * k)
        self.prv.extend([-1] * k)
        return list(range(first, first + k))

    def arrays(self):
        """A :class:`SideArrays` view of every side ever added (see ``active``)."""
        view = object.__new__(SideArrays)
        for f in self.FIELDS:
            setattr(view, f, self.buf[f][: self.size])
        return view

    @property
    def active(self):
        return self.buf["active"][: self.size]

    def replace(self, j, chain):
        """Put the sides of ``chain`` (in order) where side j was."""
        chain = [s for s in chain if not _empty(s)]
        before, after = self.prv[j], self.nxt[j]
        self.buf["active"][j] = False
        ids = self._append(chain)
        links = [before] + ids + [after]
        for a, b in zip(links, links[1:], strict=False):
            self.nxt[a] = b
            self.prv[b] = a

    def ordered(self):
        """The sides in order around the polygon."""
        start = int(np.flatnonzero(self.active)[0])
        out = [self.sides[start]]
        j = self.nxt[start]
        while j != start:
            out.append(self.sides[j])
            j = self.nxt[j]
        return out


def bridge_chain(side_j, t, ring, k, p, disk_index, centre, conn_centre, ring_centre):
    """The sides replacing ``side_j`` when a bridge disk joins ``ring`` at p to it at t."""
    before_t, after_t = split_side(side_j, t, conn_centre)
    rk = ring[k]
    if rk.disk is not None and rk.start == rk.end and rk.sweep >= 2 * math.pi - 1e-12:
        # a full circle (point hole disk): restart it at p
        around = [Side(rk.disk, -1, p, p, 2 * math.pi)]
    else:
        before_p, after_p = split_side(rk, p, ring_centre)
        around = [after_p] + ring[k + 1 :] + ring[:k] + [before_p]
    a1 = cw_angle(centre, t, p)
    arc_in = Side(disk_index, -1, t, p, a1)
    arc_out = Side(disk_index, -1, p, t, 2 * math.pi - a1)
    return [before_t, arc_in] + around + [arc_out, after_t]
