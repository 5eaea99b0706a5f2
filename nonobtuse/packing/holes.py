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
four-sided region keeps tangent sides) and it is a plain first-hit query.
The queries (first hit of a bridge disk, nearest sides of a point hole) look
only at the sides in a uniform grid of buckets around the query
(:class:`SideIndex`), with the same answers as a scan of every side, so h holes
cost about O(h) queries of O(1) sides each rather than O(h * m).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConstructionError
from .arcpolygon import TWO_PI, Side, SideArrays, cw_angle, split_side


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
    Returns (side index, radius, touching point).  This scans every side, O(m);
    :meth:`SideIndex.first_hit` answers the same query from a grid of buckets.
    """
    r, tx, ty = _hit_radii(arr, p, n)
    if active is not None:
        r = np.where(active, r, np.inf)
    q = (
        np.vstack((arr.start, arr.end))
        if active is None
        else np.vstack((arr.start[active], arr.end[active]))
    )
    return _nearest_hit(r, tx, ty, _vertex_radii(q, p, n), p)


def _hit_radii(arr: SideArrays, p, n):
    """Radius at which the disk tangent at p (inward normal n) touches each side, and where.

    The radius is inf for a side the growing disk never touches within its extent.
    """
    px, py = p
    nx, ny = n
    m = len(arr)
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
    return np.where(ok & fin, r, np.inf), tx, ty


def _vertex_radii(q, p, n):
    """Radius at which the disk tangent at p (inward normal n) reaches each point of q."""
    nx, ny = n
    dq = q - np.array(p)
    proj = dq[:, 0] * nx + dq[:, 1] * ny
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(proj > 0, (dq[:, 0] ** 2 + dq[:, 1] ** 2) / (2 * proj), np.inf)


def _nearest_hit(r, tx, ty, rv, p):
    """The least radius of ``r`` (lowest index on ties), checked against the vertex radii."""
    j = int(np.argmin(r)) if len(r) else -1
    if j < 0 or not np.isfinite(r[j]):
        raise ConstructionError(f"bridge disk from {p} touches nothing")
    # a touch at a vertex of the polygon (both sides' ends) would be degenerate
    if rv.min() < r[j] * (1 - 1e-9):
        raise ConstructionError(f"bridge disk from {p} touches a vertex of the packing first")
    return j, float(r[j]), (float(tx[j]), float(ty[j]))


#: the extreme points of a circle in the axis directions, as (angle, dx, dy):
#: an arc that passes one reaches out to it
_EXTREMES = (
    (0.0, 1.0, 0.0),
    (0.5 * math.pi, 0.0, 1.0),
    (math.pi, -1.0, 0.0),
    (1.5 * math.pi, 0.0, -1.0),
)


def side_boxes(arr: SideArrays, rows) -> list[tuple[float, float, float, float]]:
    """Bounding boxes (x0, y0, x1, y1) of sides ``rows``: a segment's, or an arc's own.

    An arc's box holds its ends and each extreme point of its circle that it
    passes (with slack in the angle, so that an extreme at an end is kept
    whatever the rounding).  Plain floats: sides come a few at a time.
    """
    rows = np.asarray(rows, dtype=np.int64)
    cols = zip(
        arr.start[rows].tolist(),
        arr.end[rows].tolist(),
        arr.is_arc[rows].tolist(),
        arr.centre[rows].tolist(),
        arr.radius[rows].tolist(),
        arr.angle0[rows].tolist(),
        arr.sweep[rows].tolist(),
        strict=True,
    )
    out = []
    for (sx, sy), (ex, ey), arc, (cx, cy), rho, a0, sweep in cols:
        x0, x1 = min(sx, ex), max(sx, ex)
        y0, y1 = min(sy, ey), max(sy, ey)
        if arc:
            for theta, ux, uy in _EXTREMES:
                off = (a0 - theta) % TWO_PI
                if off <= sweep + 1e-9 or off >= TWO_PI - 1e-9:
                    px, py = cx + rho * ux, cy + rho * uy
                    x0, x1 = min(x0, px), max(x1, px)
                    y0, y1 = min(y0, py), max(y1, py)
        out.append((x0, y0, x1, y1))
    return out


class _Buckets:
    """A uniform grid of buckets holding ids of boxes, for box queries.

    A box goes into every cell it meets or, spread over more than
    :attr:`SPREAD` cells, into a list that every query looks at.
    :meth:`query` returns exactly the live boxes that meet the query box,
    ascending, whether it gathers them from the cells or (a query over more
    cells than it would pay to visit) scans every box.
    """

    SPREAD = 256

    def __init__(self, cell: float):
        self.h = cell
        self.cells: dict[tuple[int, int], set[int]] = {}
        self.span: dict[int, tuple[int, int, int, int] | None] = {}
        self.spread: set[int] = set()
        self.box: dict[int, tuple[float, float, float, float]] = {}
        # the same boxes as arrays, for scans
        self.boxes = np.zeros((64, 4))
        self.alive = np.zeros(64, bool)
        self.size = 0
        self.lo = [math.inf, math.inf]
        self.hi = [-math.inf, -math.inf]

    def _span(self, box):
        h = self.h
        return (
            math.floor(box[0] / h),
            math.floor(box[1] / h),
            math.floor(box[2] / h),
            math.floor(box[3] / h),
        )

    def add(self, ids, boxes):
        """Add boxes (x0, y0, x1, y1) under ids not in use."""
        if not ids:
            return
        top = max(ids) + 1
        if top > len(self.alive):
            grow = max(top, 2 * len(self.alive)) - len(self.alive)
            self.boxes = np.vstack((self.boxes, np.zeros((grow, 4))))
            self.alive = np.concatenate((self.alive, np.zeros(grow, bool)))
        self.size = max(self.size, top)
        self.boxes[ids] = boxes
        self.alive[ids] = True
        lo, hi = self.lo, self.hi
        self.lo = [min(lo[0], min(b[0] for b in boxes)), min(lo[1], min(b[1] for b in boxes))]
        self.hi = [max(hi[0], max(b[2] for b in boxes)), max(hi[1], max(b[3] for b in boxes))]
        cells, h = self.cells, self.h
        for i, box in zip(ids, boxes, strict=True):
            self.box[i] = box
            x0, y0 = math.floor(box[0] / h), math.floor(box[1] / h)
            x1, y1 = math.floor(box[2] / h), math.floor(box[3] / h)
            span = (x0, y0, x1, y1)
            if (x1 - x0 + 1) * (y1 - y0 + 1) > self.SPREAD:
                self.span[i] = None
                self.spread.add(i)
                continue
            self.span[i] = span
            for ix in range(x0, x1 + 1):
                for iy in range(y0, y1 + 1):
                    cell = cells.get((ix, iy))
                    if cell is None:
                        cells[(ix, iy)] = {i}
                    else:
                        cell.add(i)

    def remove(self, ids):
        for i in ids:
            del self.box[i]
            self.alive[i] = False
            span = self.span.pop(i)
            if span is None:
                self.spread.discard(i)
                continue
            x0, y0, x1, y1 = span
            for ix in range(x0, x1 + 1):
                for iy in range(y0, y1 + 1):
                    self.cells[(ix, iy)].discard(i)

    def covers(self, box) -> bool:
        """Whether ``box`` holds every box ever added."""
        lo, hi = self.lo, self.hi
        return box[0] <= lo[0] and box[1] <= lo[1] and box[2] >= hi[0] and box[3] >= hi[1]

    def around(self, box) -> set[int]:
        """Ids of the boxes in the cells ``box`` meets (a superset of those meeting it)."""
        x0, y0, x1, y1 = self._span(box)
        found = set(self.spread)
        cells = self.cells
        for ix in range(x0, x1 + 1):
            for iy in range(y0, y1 + 1):
                cell = cells.get((ix, iy))
                if cell:
                    found.update(cell)
        return found

    def query(self, box) -> np.ndarray:
        """Ids (ascending) of the live boxes that meet ``box`` (boxes closed)."""
        qx0, qy0, qx1, qy1 = box
        x0, y0, x1, y1 = self._span(box)
        if (x1 - x0 + 1) * (y1 - y0 + 1) > max(64, len(self.box) // 8) or self.covers(box):
            b = self.boxes[: self.size]
            meet = (b[:, 0] <= qx1) & (b[:, 2] >= qx0) & (b[:, 1] <= qy1) & (b[:, 3] >= qy0)
            return np.flatnonzero(meet & self.alive[: self.size])
        boxes = self.box
        ids = [
            i
            for i in self.around(box)
            if boxes[i][0] <= qx1
            and boxes[i][2] >= qx0
            and boxes[i][1] <= qy1
            and boxes[i][3] >= qy0
        ]
        ids.sort()
        return np.array(ids, dtype=np.int64)


class SideIndex:
    """Sides of a changing set of rows of a :class:`SideArrays`, bucketed for local queries.

    The queries give exactly what a scan of every side gives (the same
    formulas on the same rows, ties to the lowest row), looking only at the
    sides whose box meets a box around the query, grown until the answer is
    known to be the global one; so h holes cost about O(h) instead of
    O(h * m).  Boxes carry a slack of ``margin`` for the rounding of touching
    points and distances.  A side's distance bounds the distance to its box
    except inside an arc's disk, where the distance is negative: for a point
    in (or at the rim of) the disk of an indexed arc the queries scan all sides.
    """

    def __init__(self, cell: float, margin: float):
        self.cell, self.margin = cell, margin
        self.sides = _Buckets(cell)
        # the disks of the arcs, bucketed once a distance query asks
        self.disks: _Buckets | None = None
        self.disk_row: dict[int, int] = {}  # disk index -> its id in `disks`
        self.disk_circle: list[tuple[float, float, float]] = []

    def add(self, arr: SideArrays, rows):
        """Index the sides ``rows`` of ``arr`` (and the disks of their arcs)."""
        rows = [int(j) for j in rows]
        if not rows:
            return
        m = self.margin
        boxes = [(x0 - m, y0 - m, x1 + m, y1 + m) for x0, y0, x1, y1 in side_boxes(arr, rows)]
        self.sides.add(rows, boxes)
        if self.disks is not None:
            self._add_disks(arr, rows)

    def _add_disks(self, arr: SideArrays, rows):
        if self.disks is None:
            self.disks = _Buckets(self.cell)
        m = self.margin
        arcs = [j for j, a in zip(rows, arr.is_arc[rows].tolist(), strict=True) if a]
        ids, circles = [], []
        for j, k in zip(arcs, arr.obj[arcs].tolist(), strict=True):
            if k not in self.disk_row:
                self.disk_row[k] = len(self.disk_circle)
                cx, cy = arr.centre[j].tolist()
                rho = float(arr.radius[j])
                ids.append(len(self.disk_circle))
                self.disk_circle.append((cx, cy, rho))
                circles.append((cx - rho - m, cy - rho - m, cx + rho + m, cy + rho + m))
        self.disks.add(ids, circles)

    def remove(self, rows):
        """Forget the sides ``rows`` (replaced, or of a hole joined)."""
        self.sides.remove([int(j) for j in rows])

    # -- queries ----------------------------------------------------------
    def first_hit(self, arr: SideArrays, p, n, active):
        """:func:`first_hit` of the indexed sides.

        A side the disk of radius R touches first touches it at a point of the
        disk, within the side's box: so the sides whose box meets the disk's
        hold every side with radius <= R.  R doubles until one of them is
        touched at all, and then is the least radius found: one more query.
        """
        px, py = p
        nx, ny = n
        big = self.cell
        while True:
            cx, cy = px + big * nx, py + big * ny
            box = (
                cx - big - self.margin,
                cy - big - self.margin,
                cx + big + self.margin,
                cy + big + self.margin,
            )
            rows = self.sides.query(box)
            sub = arr.take(rows)
            r, tx, ty = _hit_radii(sub, p, n)
            r = np.where(active[rows], r, np.inf)
            least = r.min() if len(r) else np.inf
            if least <= big or self.sides.covers(box):
                break
            # a side found is touched at its radius: the next box holds the answer
            big = float(least) if np.isfinite(least) else 2.0 * big
        act = active[rows]
        # the polygon's vertices within the disk are among these sides' ends
        q = np.vstack((sub.start[act], sub.end[act]))
        j, rad, t = _nearest_hit(r, tx, ty, _vertex_radii(q, p, n), p)
        return int(rows[j]), rad, t

    def _inside_disk(self, arr: SideArrays, x) -> bool:
        """Whether x lies in (or at the rim of) the disk of an indexed arc."""
        if self.disks is None:
            self._add_disks(arr, sorted(self.sides.box))
        disks = self.disks
        assert disks is not None
        m = self.margin
        x0, x1 = float(x[0]), float(x[1])
        for k in disks.around((x0 - m, x1 - m, x0 + m, x1 + m)):
            cx, cy, rho = self.disk_circle[k]
            if math.hypot(x0 - cx, x1 - cy) - rho <= m:
                return True
        return False

    def near(self, arr: SideArrays, x, reach, active):
        """(rows, distances): among them every active side within ``reach`` of x.

        The distances are ``arr.distances(x)`` of those rows (inf where not
        active); the rows ascend.  All rows when x is in an arc's disk.
        """
        if self._inside_disk(arr, x):
            return self._all(arr, x, active)
        return self._near(arr, x, reach, active)

    def _all(self, arr: SideArrays, x, active):
        return np.arange(len(arr)), np.where(active, arr.distances(x), np.inf)

    def _near(self, arr: SideArrays, x, reach, active):
        m = reach + self.margin
        rows = self.sides.query((x[0] - m, x[1] - m, x[0] + m, x[1] + m))
        if not len(rows):
            return rows, np.zeros(0)
        return rows, np.where(active[rows], arr.take(rows).distances(x), np.inf)

    def nearest(self, arr: SideArrays, x, active):
        """(rows, distances, reach) as :meth:`near`, with a reach that holds the nearest side.

        The reach starts at two cells and doubles until the box meets a side,
        whose distance is then the reach of a last query.
        """
        if self._inside_disk(arr, x):
            rows, d = self._all(arr, x, active)
            return rows, d, math.inf
        reach = 2.0 * self.cell
        while True:
            m = reach + self.margin
            box = (x[0] - m, x[1] - m, x[0] + m, x[1] + m)
            rows = self.sides.query(box)
            least = np.inf
            if len(rows):
                d = np.where(active[rows], arr.take(rows).distances(x), np.inf)
                least = d.min()
                if least <= reach:
                    return rows, d, reach
            else:
                d = np.zeros(0)
            if self.sides.covers(box):
                # every side: the least distance is the nearest, whatever the reach
                return rows, d, reach
            # a side found bounds the nearest distance: the next box holds it
            reach = float(least) if np.isfinite(least) else 2.0 * reach


def _empty(s: Side):
    if s.disk is None:
        return s.start == s.end
    return s.sweep <= 0.0


class SidePool:
    """The polygon being joined, as a linked cycle of sides over growing arrays.

    Splicing a hole in replaces one side by a chain of new ones; the column
    arrays of :class:`SideArrays` only ever grow (a replaced side is marked
    inactive), so each bridge costs O(new sides) Python work, instead of
    rebuilding the polygon's arrays.  With an ``index`` (a :class:`SideIndex`
    kept up to date with the active sides) the first-hit and distance queries
    look at the sides near the query only; without one they scan every side.
    """

    FIELDS = ("is_arc", "start", "end", "centre", "radius", "normal", "angle0", "sweep", "obj")

    def __init__(self, sides, disks, edge_normal, index: SideIndex | None = None):
        self.disks, self.edge_normal = disks, edge_normal
        self.index = index
        self.sides: list[Side] = []
        self.nxt: list[int] = []
        self.prv: list[int] = []
        self.size = 0
        self.buf: dict[str, np.ndarray] = {}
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
        if self.index is not None:
            self.index.add(self.arrays(), np.arange(first, first + k))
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
        if self.index is not None:
            self.index.remove([j])
        ids = self._append(chain)
        links = [before] + ids + [after]
        for a, b in zip(links, links[1:], strict=False):
            self.nxt[a] = b
            self.prv[b] = a

    # -- queries (the index's answers equal the full scans') -----------------
    def first_hit(self, p, n):
        """:func:`first_hit` over the active sides."""
        if self.index is None:
            return first_hit(self.arrays(), p, n, self.active)
        return self.index.first_hit(self.arrays(), p, n, self.active)

    def near(self, x, reach):
        """(rows, ``distances(x)`` of them): every active side within ``reach`` among them."""
        arr = self.arrays()
        if self.index is None:
            return np.arange(self.size), np.where(self.active, arr.distances(x), np.inf)
        return self.index.near(arr, x, reach, self.active)

    def nearest(self, x):
        """(rows, distances, reach) as :meth:`near`, the nearest active side among them."""
        if self.index is None:
            rows, d = self.near(x, np.inf)
            return rows, d, np.inf
        return self.index.nearest(self.arrays(), x, self.active)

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
