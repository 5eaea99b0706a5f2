"""The input model: a polygonal region with holes and point holes.

Section 3 of Bern, Mitchell and Ruppert takes as input a region ``P`` of the
plane "bounded by a set of disjoint simple polygons with a total of n
vertices".  A :class:`Region` stores such a ``P`` with one connected interior:

* ``outer``, the outer boundary, a simple polygon listed counter-clockwise;
* ``holes``, simple polygons strictly inside ``outer``, pairwise disjoint and
  not nested, each listed clockwise (so the region lies to the left of every
  edge);
* ``points``, *point holes*: isolated interior points that must become vertices
  of the triangulation.  The paper handles a point hole "by centering a small
  disk on the hole"; the packing stage does exactly that.

Rings are stored *open* (the first vertex is not repeated).  On construction a
repeated closing vertex and consecutive duplicate vertices are dropped, but
collinear vertices are kept: a corner of 180 degrees is still a vertex of ``P``
and must be a vertex of the mesh.

Validation is exact.  Coordinates are float64 and every topological decision
(orientation of three points, whether two edges meet, whether a point lies
inside a ring) is made on the exact values of the doubles: a floating-point
filter decides the easy cases, error-free transformations certify most of the
rest, and Python's :class:`fractions.Fraction` decides what is left.  There is
no tolerance anywhere: two edges that meet in one bit are reported.  Candidate
pairs of edges come from a bounding-box query of a :class:`shapely.STRtree`,
which is exact (envelopes are minima and maxima of the coordinates), so the
cost is ``O(n log n + k)`` for ``k`` pairs of edges with overlapping bounding
boxes: a few seconds for a ring of ``10**5`` vertices and a thousand holes.
Pathological rings whose long edges have heavily overlapping boxes (a star
with ``10**5`` radial spikes, say) make ``k`` nearly quadratic.

Messages of :class:`~nonobtuse.errors.InvalidRegionError` name rings as
``ring 0 (outer)`` and ``hole j (ring j+1)``; vertex indices are those of the
caller's input, and edge ``k`` is the edge that starts at input vertex ``k``.

Examples
--------
>>> r = Region([(0, 0), (0, 1), (1, 1), (1, 0), (0, 0)])   # closed and clockwise
>>> r
Region(4 vertices, 0 holes, 0 point holes)
>>> r.outer.tolist()                                       # open, counter-clockwise
[[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
>>> r.area
1.0
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, NoReturn

import numpy as np
import shapely

from nonobtuse.errors import InvalidRegionError

__all__ = ["Region", "as_region", "regions_from_shapely"]

# --------------------------------------------------------------------------
# Exact predicates on doubles (private: the input model must not depend on
# the rest of the package).
# --------------------------------------------------------------------------

_EPS = 2.0**-53
# Shewchuk's ccwerrboundA is (3 + 16 eps) eps; 4 eps leaves room for the
# absolute error of a subnormal product, which the guard below keeps tiny.
_CCW_BOUND = 4.0 * _EPS
_TINY = 2.0**-900  # below this a product may have lost bits to underflow
_HUGE = 2.0**995  # above this Dekker's split may overflow
_SPLITTER = 134217729.0  # 2**27 + 1
_CHUNK = 1 << 20  # pairs decided per batch, to bound memory


def _two_sum_err(a: np.ndarray, b: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Rounding error of ``s = fl(a + b)`` (Knuth's TwoSum), exact without overflow."""
    bv = s - a
    av = s - bv
    return (a - av) + (b - bv)


def _two_prod_err(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Rounding error of ``p = fl(a * b)`` (Dekker's TwoProduct).

    Exact when ``_TINY <= |p|`` and ``|a|, |b| < _HUGE`` (see ``_exactly_representable``).
    """
    c = _SPLITTER * a
    ahi = c - (c - a)
    alo = a - ahi
    c = _SPLITTER * b
    bhi = c - (c - b)
    blo = b - bhi
    return ((ahi * bhi - p) + ahi * blo + alo * bhi) + alo * blo


def _exactly_representable(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Where the error term of ``p = a * b`` computed by Dekker's method can be trusted."""
    mag = np.abs(p)
    zero_factor = (a == 0) | (b == 0)
    return zero_factor | ((mag >= _TINY) & (np.abs(a) < _HUGE) & (np.abs(b) < _HUGE))


def _orient_fraction(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> int:
    """Exact sign of the orientation determinant with rational arithmetic."""
    fax, fay, fcx, fcy = Fraction(ax), Fraction(ay), Fraction(cx), Fraction(cy)
    det = (fax - fcx) * (Fraction(by) - fcy) - (fay - fcy) * (Fraction(bx) - fcx)
    return (det > 0) - (det < 0)


def _orient(
    ax: np.ndarray,
    ay: np.ndarray,
    bx: np.ndarray,
    by: np.ndarray,
    cx: np.ndarray,
    cy: np.ndarray,
) -> np.ndarray:
    """Exact sign of ``orient(a, b, c)``: +1 if ``a, b, c`` turn left, -1 right, 0 collinear.

    A filtered-exact predicate: Shewchuk's static filter decides most triples;
    for the rest an error-free transformation checks whether the floating-point
    determinant happens to be exact (it is for small integers, the collinear
    vertices of real inputs); only what remains goes to ``Fraction``.

    Returns an ``int8`` array of the broadcast shape of the arguments.
    """
    with np.errstate(all="ignore"):
        acx = ax - cx
        bcy = by - cy
        acy = ay - cy
        bcx = bx - cx
        left = acx * bcy
        right = acy * bcx
        det = left - right
        detsum = np.abs(left) + np.abs(right)
        sign = np.sign(det).astype(np.int8)
        sure = (np.abs(det) > _CCW_BOUND * detsum) & (detsum >= _TINY) & np.isfinite(detsum)
        unsure = np.flatnonzero(~sure)
        if unsure.size == 0:
            return sign
        # Second stage: is every operation of the determinant exact?
        args = np.broadcast_arrays(ax, ay, bx, by, cx, cy)
        uax, uay, ubx, uby, ucx, ucy = (np.ravel(a)[unsure] for a in args)
        uacx, ubcy, uacy, ubcx = (
            np.ravel(np.broadcast_to(a, sign.shape))[unsure] for a in (acx, bcy, acy, bcx)
        )
        ul = uacx * ubcy
        ur = uacy * ubcx
        udet = ul - ur
        exact = (
            (_two_sum_err(uax, -ucx, uacx) == 0)
            & (_two_sum_err(uby, -ucy, ubcy) == 0)
            & (_two_sum_err(uay, -ucy, uacy) == 0)
            & (_two_sum_err(ubx, -ucx, ubcx) == 0)
            & _exactly_representable(ul, uacx, ubcy)
            & _exactly_representable(ur, uacy, ubcx)
            & (_two_prod_err(uacx, ubcy, ul) == 0)
            & (_two_prod_err(uacy, ubcx, ur) == 0)
            & (_two_sum_err(ul, -ur, udet) == 0)
            & np.isfinite(udet)
        )
    flat = sign.reshape(-1)
    flat[unsure[exact]] = np.sign(udet[exact]).astype(np.int8)
    for k in np.flatnonzero(~exact):
        flat[unsure[k]] = _orient_fraction(
            float(uax[k]), float(uay[k]), float(ubx[k]), float(uby[k]), float(ucx[k]), float(ucy[k])
        )
    return sign


def _exact_ints(values: np.ndarray) -> list[int]:
    """Integers ``N`` with ``values == N * 2**s`` for one common (unreturned) ``s``."""
    mant, expo = np.frexp(values)
    ints = (mant * 2.0**53).astype(np.int64)  # exact: |mant| < 1
    shifts = expo.astype(np.int64) - 53
    nonzero = ints != 0
    base = int(shifts[nonzero].min()) if nonzero.any() else 0
    shifts = np.where(nonzero, shifts - base, 0)
    return [int(i) << int(s) for i, s in zip(ints.tolist(), shifts.tolist(), strict=True)]


def _area_sign(ring: np.ndarray) -> int:
    """Exact sign of the signed area of an open ring (+1 counter-clockwise)."""
    x, y = ring[:, 0], ring[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    with np.errstate(all="ignore"):
        t1, t2 = x * yn, xn * y
        s = float(t1.sum() - t2.sum())
        mag = float(np.abs(t1).sum() + np.abs(t2).sum())
    # Products and a recursive sum of 2n terms err by at most (2n + 1) eps sum|t|.
    if np.isfinite(mag) and mag >= _TINY and abs(s) > (2 * len(x) + 8) * _EPS * mag:
        return 1 if s > 0 else -1
    ints = _exact_ints(ring.reshape(-1))
    xs, ys = ints[0::2], ints[1::2]
    xs_next, ys_next = xs[1:] + xs[:1], ys[1:] + ys[:1]
    total = sum(map(int.__mul__, xs, ys_next)) - sum(map(int.__mul__, xs_next, ys))
    return (total > 0) - (total < 0)


def _area_float(ring: np.ndarray) -> float:
    """Signed area of an open ring (shoelace about the first vertex, to limit cancellation)."""
    d = ring - ring[0]
    x, y = d[:, 0], d[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# --------------------------------------------------------------------------
# Conversion of the caller's data.
# --------------------------------------------------------------------------


def _ring_name(r: int) -> str:
    return "ring 0 (outer)" if r == 0 else f"hole {r - 1} (ring {r})"


def _fmt(x: float, y: float) -> str:
    return f"({float(x)!r}, {float(y)!r})"


def _as_float_array(obj: Any, what: str) -> np.ndarray:
    """A fresh float64 array of ``obj`` (never a view of the caller's data)."""
    if obj is None:
        raise InvalidRegionError(f"{what}: expected coordinates, got None")
    try:
        return np.array(obj, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InvalidRegionError(f"{what}: cannot read coordinates ({err})") from None


def _clean_ring(obj: Any, r: int, name: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Convert ring ``r`` and drop duplicates; return the coordinates and their input indices."""
    name = _ring_name(r) if name is None else name
    arr = _coordinate_rows(obj, name, "an (n, 2) array of vertex coordinates", f"{name} vertex")
    if arr.size == 0:
        raise InvalidRegionError(f"{name} has fewer than 3 distinct vertices (it is empty)")
    keep = np.ones(len(arr), dtype=bool)
    keep[1:] = np.any(arr[1:] != arr[:-1], axis=1)
    index = np.flatnonzero(keep)
    if len(index) > 1 and np.array_equal(arr[index[-1]], arr[0]):
        index = index[:-1]  # the closing vertex
    coords = arr[index]
    if len(coords) < 3 or not _has_three_distinct(coords):
        raise InvalidRegionError(f"{name} has fewer than 3 distinct vertices")
    return coords, index


def _has_three_distinct(coords: np.ndarray) -> bool:
    """Whether ``coords`` holds at least three distinct points, in linear time."""
    differs = np.flatnonzero(np.any(coords != coords[0], axis=1))
    if differs.size == 0:
        return False
    second = coords[differs[0]]
    return bool(np.any(np.any(coords != coords[0], axis=1) & np.any(coords != second, axis=1)))


def _clean_points(obj: Any) -> np.ndarray:
    """Convert the point holes to a fresh ``(k, 2)`` float64 array."""
    if obj is None:
        return np.empty((0, 2))
    arr = _coordinate_rows(obj, "point holes", "a (k, 2) array of coordinates", "point hole")
    return arr if arr.size else np.empty((0, 2))


def _coordinate_rows(obj: Any, name: str, expected: str, row: str) -> np.ndarray:
    """A fresh float64 array of finite (x, y) rows (or an empty array), -0.0 made 0.0.

    ``name`` and ``expected`` describe the whole array in errors, ``row`` each
    of its rows ("point hole" gives "point hole 3: non-finite coordinate ...").
    """
    arr = _as_float_array(obj, name)
    if arr.size == 0:
        return arr
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InvalidRegionError(f"{name}: expected {expected}, got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr).all(axis=1))
    if bad.size:
        k = int(bad[0])
        raise InvalidRegionError(f"{row} {k}: non-finite coordinate {_fmt(arr[k, 0], arr[k, 1])}")
    arr += 0.0  # -0.0 becomes 0.0, so equal points have equal bits
    return arr


# --------------------------------------------------------------------------
# Exact topology of a set of rings.
# --------------------------------------------------------------------------


class _Edges:
    """All edges of a list of open rings, with an STRtree of their bounding boxes."""

    def __init__(self, rings: Sequence[np.ndarray]):
        sizes = np.array([len(r) for r in rings], dtype=np.int64)
        self.offsets = np.concatenate([[0], np.cumsum(sizes)])
        self.sizes = sizes
        self.start = np.concatenate(rings) if rings else np.empty((0, 2))
        self.end = np.concatenate([np.roll(r, -1, axis=0) for r in rings]) if rings else self.start
        self.ring = np.repeat(np.arange(len(rings)), sizes)
        self.local = np.arange(len(self.ring)) - self.offsets[self.ring]
        self.geoms = shapely.linestrings(np.stack([self.start, self.end], axis=1))
        self.tree = shapely.STRtree(self.geoms)
        lo = np.minimum(self.start, self.end)
        hi = np.maximum(self.start, self.end)
        self.lo, self.hi = lo, hi
        self.xmin = float(lo[:, 0].min())
        self.xmax = float(hi[:, 0].max())

    def bad_pairs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The first batch of edge pairs that meet illegally, or None.

        Returns ``(i, j, kind)`` with ``i < j`` global edge indices, ``kind`` 0 for a
        fold-back of adjacent edges (a 360-degree spike), 1 for a proper
        crossing, 2 for a touching and 3 for a collinear overlap.  Batches come
        in increasing order of ``i``, so the first bad pair overall is in it.
        """
        n = len(self.ring)
        step = max(1, _CHUNK // 8)
        for lo in range(0, n, step):
            hi = min(n, lo + step)
            qi, qj = self.tree.query(self.geoms[lo:hi])
            qi = qi + lo
            keep = qi < qj
            result = self._decide(qi[keep], qj[keep])
            if result is not None:
                return result
        return None

    def _decide(self, i: np.ndarray, j: np.ndarray):
        if i.size == 0:
            return None
        ri, rj = self.ring[i], self.ring[j]
        li, lj = self.local[i], self.local[j]
        size = self.sizes[ri]
        same = ri == rj
        consecutive = same & (lj == li + 1)
        wrap = same & (li == 0) & (lj == size - 1)
        adjacent = consecutive | wrap
        a, b, c, d = self.start[i], self.end[i], self.start[j], self.end[j]

        # Adjacent edges share a vertex v; they are bad only if they fold back
        # along one line (u and w on the same side of v).
        ai = np.flatnonzero(adjacent)
        bad_adj = np.zeros(len(i), dtype=bool)
        if ai.size:
            cons = consecutive[ai]
            u = np.where(cons[:, None], a[ai], b[ai])
            v = np.where(cons[:, None], b[ai], a[ai])
            w = np.where(cons[:, None], d[ai], c[ai])
            o = _orient(u[:, 0], u[:, 1], v[:, 0], v[:, 1], w[:, 0], w[:, 1])
            use_x = u[:, 0] != v[:, 0]
            su = np.where(use_x, np.sign(u[:, 0] - v[:, 0]), np.sign(u[:, 1] - v[:, 1]))
            sw = np.where(use_x, np.sign(w[:, 0] - v[:, 0]), np.sign(w[:, 1] - v[:, 1]))
            bad_adj[ai] = (o == 0) & (su == sw)

        ni = np.flatnonzero(~adjacent)
        kind = np.full(len(i), -1, dtype=np.int8)
        kind[bad_adj] = 0
        if ni.size:
            pa, pb, pc, pd = a[ni], b[ni], c[ni], d[ni]
            o1 = _orient(pa[:, 0], pa[:, 1], pb[:, 0], pb[:, 1], pc[:, 0], pc[:, 1])
            o2 = _orient(pa[:, 0], pa[:, 1], pb[:, 0], pb[:, 1], pd[:, 0], pd[:, 1])
            o3 = _orient(pc[:, 0], pc[:, 1], pd[:, 0], pd[:, 1], pa[:, 0], pa[:, 1])
            o4 = _orient(pc[:, 0], pc[:, 1], pd[:, 0], pd[:, 1], pb[:, 0], pb[:, 1])
            collinear = (o1 == 0) & (o2 == 0)
            box = np.all(
                (self.lo[i[ni]] <= self.hi[j[ni]]) & (self.lo[j[ni]] <= self.hi[i[ni]]), axis=1
            )
            meet = (o1 * o2 <= 0) & (o3 * o4 <= 0) & (~collinear | box)
            proper = (o1 * o2 < 0) & (o3 * o4 < 0)
            k = np.where(collinear, 3, np.where(proper, 1, 2)).astype(np.int8)
            kind[ni[meet]] = k[meet]
        bad = np.flatnonzero(kind >= 0)
        if bad.size == 0:
            return None
        return i[bad], j[bad], kind[bad]

    def meeting_point(self, i: int, j: int, kind: int) -> tuple[float, float]:
        """A point (for messages only) where edges ``i`` and ``j`` meet."""
        a, b, c, d = self.start[i], self.end[i], self.start[j], self.end[j]
        if kind == 1:
            r, s = b - a, d - c
            t = ((c[0] - a[0]) * s[1] - (c[1] - a[1]) * s[0]) / (r[0] * s[1] - r[1] * s[0])
            p = a + t * r
            return float(p[0]), float(p[1])
        for p, (q0, q1) in ((c, (a, b)), (d, (a, b)), (a, (c, d)), (b, (c, d))):
            o = _orient(
                np.array([q0[0]]),
                np.array([q0[1]]),
                np.array([q1[0]]),
                np.array([q1[1]]),
                np.array([p[0]]),
                np.array([p[1]]),
            )[0]
            lo, hi = np.minimum(q0, q1), np.maximum(q0, q1)
            if o == 0 and np.all(lo <= p) and np.all(p <= hi):
                return float(p[0]), float(p[1])
        return float(a[0]), float(a[1])  # pragma: no cover (kind says they meet)

    def locate(
        self, pts: np.ndarray, owner: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact position of points with respect to the rings.

        Casts a horizontal ray from each point towards the nearer side of the
        bounding box and counts the edges it crosses (half-open rule on y),
        skipping the edges of ring ``owner[q]`` (-1 for none).

        Returns ``(boundary, q, ring)``: ``boundary[q]`` is the global index of
        an edge that point ``q`` lies on (-1 if none), and the pairs ``(q[k],
        ring[k])`` list the rings that contain each point (odd crossing count).
        """
        nq = len(pts)
        boundary = np.full(nq, -1, dtype=np.int64)
        inside_q: list[np.ndarray] = []
        inside_r: list[np.ndarray] = []
        if nq == 0:
            return boundary, np.empty(0, np.int64), np.empty(0, np.int64)
        px, py = pts[:, 0], pts[:, 1]
        rightward = (self.xmax - px) <= (px - self.xmin)
        far = np.where(rightward, self.xmax, self.xmin)
        rays = shapely.linestrings(np.stack([pts, np.stack([far, py], axis=1)], axis=1))
        nring = len(self.sizes)
        step = 256
        for lo in range(0, nq, step):
            q, e = self.tree.query(rays[lo : lo + step])
            q = q + lo
            keep = self.ring[e] != owner[q]
            q, e = q[keep], e[keep]
            a, b = self.start[e], self.end[e]
            x, y = px[q], py[q]
            o = _orient(a[:, 0], a[:, 1], b[:, 0], b[:, 1], x, y)
            on = (
                (o == 0)
                & (self.lo[e, 0] <= x)
                & (x <= self.hi[e, 0])
                & (self.lo[e, 1] <= y)
                & (y <= self.hi[e, 1])
            )
            if on.any():
                # the first edge (in ring order) each such point lies on
                hit_q, hit_e = q[on], e[on]
                order = np.lexsort((hit_e, hit_q))
                hit_q, hit_e = hit_q[order], hit_e[order]
                first = np.concatenate([[True], hit_q[1:] != hit_q[:-1]])
                boundary[hit_q[first]] = hit_e[first]
            up = (a[:, 1] <= y) & (b[:, 1] > y)
            down = (b[:, 1] <= y) & (a[:, 1] > y)
            right = rightward[q]
            cross = np.where(
                right, (up & (o > 0)) | (down & (o < 0)), (up & (o < 0)) | (down & (o > 0))
            )
            keys = q[cross] * nring + self.ring[e[cross]]
            uniq, counts = np.unique(keys, return_counts=True)
            odd = uniq[counts % 2 == 1]
            inside_q.append(odd // nring)
            inside_r.append(odd % nring)
        return boundary, np.concatenate(inside_q), np.concatenate(inside_r)


def _raise_bad_pair(
    edges: _Edges,
    rings: Sequence[np.ndarray],
    index: Sequence[np.ndarray],
    bad: tuple[np.ndarray, np.ndarray, np.ndarray],
    name: Callable[[int], str] = _ring_name,
    outer_first: bool = True,
) -> NoReturn:
    """Raise the :class:`InvalidRegionError` describing the first bad pair of edges.

    ``name(r)`` names ring ``r``; with ``outer_first`` ring 0 is the outer ring.
    """
    # a fold-back is the clearest report of a spike, which also touches elsewhere
    order = np.lexsort((bad[1], bad[0], bad[2] != 0))
    i, j, kind = (int(v[order[0]]) for v in bad)
    ri, rj = int(edges.ring[i]), int(edges.ring[j])
    ei = int(index[ri][edges.local[i]])
    ej = int(index[rj][edges.local[j]])
    if kind == 0:
        li, lj = int(edges.local[i]), int(edges.local[j])
        shared = lj if lj == li + 1 else li
        v = int(index[ri][shared])
        x, y = rings[ri][shared]
        raise InvalidRegionError(
            f"{name(ri)} vertex {v}: edges {ei} and {ej} fold back on themselves "
            f"at {_fmt(x, y)} (a 360-degree spike): the ring is not simple"
        )
    at = _fmt(*edges.meeting_point(i, j, kind))
    if ri == rj:
        how = {
            1: "the edges cross",
            2: "a vertex touches a non-adjacent edge",
            3: "collinear edges overlap",
        }[kind]
        raise InvalidRegionError(
            f"{name(ri)} edges {ei} and {ej} intersect at {at}: the ring is not simple ({how})"
        )
    verb = "crosses" if kind == 1 else "touches"
    if ri == 0 and outer_first:
        raise InvalidRegionError(
            f"{name(rj)} {verb} the outer ring at {at} (hole edge {ej}, outer edge {ei})"
        )
    raise InvalidRegionError(f"{name(rj)} {verb} {name(ri)} at {at} (edges {ej} and {ei})")


def _validate(rings: list[np.ndarray], index: list[np.ndarray], points: np.ndarray) -> None:
    """Raise :class:`InvalidRegionError` unless the rings and points form a valid region.

    The rings are open, free of consecutive duplicates and have at least three
    distinct vertices; ``index[r]`` maps ring ``r``'s vertices to input indices.
    """
    edges = _Edges(rings)

    bad = edges.bad_pairs()
    if bad is not None:
        _raise_bad_pair(edges, rings, index, bad)

    # The rings are now pairwise disjoint simple curves: one vertex of each
    # hole decides whether it is inside the outer ring or inside another hole.
    nh = len(rings) - 1
    if nh:
        reps = np.array([r[0] for r in rings[1:]])
        owner = np.arange(1, nh + 1)
        _, q, ring = edges.locate(reps, owner)
        inside = np.zeros((nh,), dtype=bool)
        inside[q[ring == 0]] = True
        outside = np.flatnonzero(~inside)
        if outside.size:
            h = int(outside[0])
            raise InvalidRegionError(f"{_ring_name(h + 1)} lies outside the outer ring")
        nested = np.flatnonzero(ring > 0)
        if nested.size:
            first = nested[np.lexsort((ring[nested], q[nested]))[0]]
            raise InvalidRegionError(
                f"{_ring_name(int(q[first]) + 1)} lies inside {_ring_name(int(ring[first]))}"
            )

    if len(points):
        _, first_index, inverse = np.unique(points, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.reshape(-1)
        dup = np.flatnonzero(first_index[inverse] != np.arange(len(points)))
        if dup.size:
            k = int(dup[0])
            raise InvalidRegionError(
                f"point hole {k} coincides with point hole {int(first_index[inverse[k]])} "
                f"at {_fmt(*points[k])}"
            )
        boundary, q, ring = edges.locate(points, np.full(len(points), -1))
        on = np.flatnonzero(boundary >= 0)
        if on.size:
            k = int(on[0])
            e = int(boundary[k])
            r = int(edges.ring[e])
            loc = int(edges.local[e])
            p = points[k]
            nxt = (loc + 1) % len(rings[r])
            if np.array_equal(p, rings[r][loc]):
                where = f"at {_ring_name(r)} vertex {int(index[r][loc])}"
            elif np.array_equal(p, rings[r][nxt]):
                where = f"at {_ring_name(r)} vertex {int(index[r][nxt])}"
            else:
                where = f"on {_ring_name(r)} edge {int(index[r][loc])}"
            raise InvalidRegionError(f"point hole {k} at {_fmt(*p)} lies on the boundary ({where})")
        inside = np.zeros(len(points), dtype=bool)
        inside[q[ring == 0]] = True
        outside = np.flatnonzero(~inside)
        if outside.size:
            k = int(outside[0])
            raise InvalidRegionError(
                f"point hole {k} at {_fmt(*points[k])} lies outside the region"
            )
        in_hole = np.flatnonzero(ring > 0)
        if in_hole.size:
            first = in_hole[np.lexsort((ring[in_hole], q[in_hole]))[0]]
            k = int(q[first])
            raise InvalidRegionError(
                f"point hole {k} at {_fmt(*points[k])} lies inside "
                f"{_ring_name(int(ring[first]))}, outside the region"
            )


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    arr.flags.writeable = False
    return arr


# --------------------------------------------------------------------------
# The region.
# --------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Region:
    """A polygonal region ``P`` with holes and point holes (paper, Section 3).

    Parameters
    ----------
    outer : array_like, shape (n, 2)
        Vertices of the outer boundary, in either orientation, closed or not.
    holes : sequence of array_like, shape (m, 2)
        Vertices of each hole boundary, in either orientation, closed or not.
    points : array_like, shape (k, 2)
        Point holes: isolated interior points that must become mesh vertices.

    Attributes
    ----------
    outer : ndarray, shape (n, 2)
        The outer ring, counter-clockwise, open, read-only float64.
    holes : tuple of ndarray, shape (m, 2)
        The hole rings, clockwise, open, read-only float64.
    points : ndarray, shape (k, 2)
        The point holes, read-only float64.

    Raises
    ------
    InvalidRegionError
        If the input is not a valid region; the message names the problem and
        where (ring, vertex, edge or point index of the input).

    Notes
    -----
    The input is copied, never aliased or modified.  A repeated closing vertex
    and consecutive duplicate vertices are dropped; collinear vertices (corners
    of 180 degrees) are kept.  Validation is exact (see the module docstring)
    and rejects: non-finite coordinates, arrays of the wrong shape, rings with
    fewer than 3 distinct vertices or zero area, rings that are not simple
    (edges that cross, a vertex touching a non-adjacent edge, collinear edges
    that overlap, adjacent edges that fold back into a 360-degree spike),
    holes that cross or touch the outer ring or another hole, holes outside
    the outer ring or inside another hole, and point holes that lie outside
    the region, on its boundary, inside a hole or on another point hole.

    It costs ``O(n log n + k)`` for ``n`` vertices and ``k`` pairs of edges
    whose bounding boxes overlap.
    """

    # Annotated as Any: the constructor takes any coordinate sequences, which
    # __post_init__ turns into read-only float64 arrays.
    outer: Any
    holes: Any = ()
    points: Any = field(default_factory=lambda: np.empty((0, 2)))

    def __post_init__(self) -> None:
        holes_in = self.holes
        if holes_in is None:
            holes_in = ()
        elif isinstance(holes_in, np.ndarray) and holes_in.ndim == 2:
            raise InvalidRegionError(
                "holes: expected a sequence of rings, got a single (m, 2) array "
                "(wrap it in a list for one hole)"
            )
        try:
            holes_list = list(holes_in)
        except TypeError:
            raise InvalidRegionError(
                f"holes: expected a sequence of rings, got {type(holes_in).__name__}"
            ) from None
        cleaned = [_clean_ring(self.outer, 0)]
        cleaned += [_clean_ring(h, r + 1) for r, h in enumerate(holes_list)]
        rings = [c for c, _ in cleaned]
        index = [i for _, i in cleaned]
        points = _clean_points(self.points)

        signs = []
        for r, ring in enumerate(rings):
            s = _area_sign(ring)
            if s == 0:
                raise InvalidRegionError(f"{_ring_name(r)} has zero area")
            signs.append(s)

        _validate(rings, index, points)

        # Orientation: the region lies to the left of every edge.
        want = [1] + [-1] * (len(rings) - 1)
        rings = [
            ring if s == w else ring[::-1] for ring, s, w in zip(rings, signs, want, strict=True)
        ]
        object.__setattr__(self, "outer", _readonly(rings[0]))
        object.__setattr__(self, "holes", tuple(_readonly(h) for h in rings[1:]))
        object.__setattr__(self, "points", _readonly(points))

    # -- derived quantities -------------------------------------------------

    @property
    def rings(self) -> tuple[np.ndarray, ...]:
        """The outer ring followed by the holes."""
        return (self.outer, *self.holes)

    @property
    def n_vertices(self) -> int:
        """Total number of ring vertices (point holes not counted)."""
        return sum(len(r) for r in self.rings)

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """All ring edges in ring order.

        Returns
        -------
        starts, ends : ndarray, shape (E, 2)
            End points of edge ``e``; the region lies to its left.
        ring_index : ndarray of int, shape (E,)
            The ring of each edge (0 for the outer ring, ``j + 1`` for hole ``j``).
        vertex_index : ndarray of int, shape (E,)
            The index, within its ring, of the vertex each edge starts at.
        """
        rings = self.rings
        starts = np.concatenate(rings)
        ends = np.concatenate([np.roll(r, -1, axis=0) for r in rings])
        sizes = [len(r) for r in rings]
        ring_index = np.repeat(np.arange(len(rings)), sizes)
        vertex_index = np.concatenate([np.arange(n) for n in sizes])
        return starts, ends, ring_index, vertex_index

    @property
    def area(self) -> float:
        """Area of the region: the outer ring's minus the holes'."""
        return _area_float(self.outer) + sum(_area_float(h) for h in self.holes)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the outer ring."""
        lo = self.outer.min(axis=0)
        hi = self.outer.max(axis=0)
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    # -- conversions --------------------------------------------------------

    def to_shapely(self) -> shapely.Polygon:
        """The region as a shapely Polygon (point holes are not included)."""
        return shapely.Polygon(self.outer, list(self.holes))

    @classmethod
    def from_shapely(cls, polygon: Any, points: Any = ()) -> Region:
        """Build a region from a shapely Polygon and optional point holes.

        Raises
        ------
        InvalidRegionError
            If ``polygon`` is not a non-empty Polygon (for a MultiPolygon use
            :func:`regions_from_shapely`) or is not a valid region.
        """
        if isinstance(polygon, shapely.MultiPolygon):
            raise InvalidRegionError(
                "got a MultiPolygon, which may have several components: "
                "use regions_from_shapely() to get one Region per component"
            )
        if not isinstance(polygon, shapely.Polygon):
            raise InvalidRegionError(f"expected a shapely Polygon, got {type(polygon).__name__}")
        if polygon.is_empty:
            raise InvalidRegionError("the shapely Polygon is empty")
        outer = shapely.get_coordinates(polygon.exterior)
        holes = [shapely.get_coordinates(h) for h in polygon.interiors]
        return cls(outer, holes, points=points)

    def __repr__(self) -> str:
        return (
            f"Region({self.n_vertices} vertices, {len(self.holes)} holes, "
            f"{len(self.points)} point holes)"
        )


def _innermost(q: np.ndarray, ring: np.ndarray, depth: np.ndarray, n: int) -> np.ndarray:
    """For each of ``n`` points, the deepest ring containing it (-1 if none)."""
    out = np.full(n, -1, dtype=np.int64)
    if q.size:
        order = np.lexsort((depth[ring], q))
        q, ring = q[order], ring[order]
        last = np.concatenate([q[1:] != q[:-1], [True]])
        out[q[last]] = ring[last]
    return out


def _regions_from_parts(
    parts: Sequence[tuple[Any, Sequence[Any]]], points: Any = ()
) -> list[Region]:
    """One Region per ``(outer, holes)`` part, each point hole given to the part containing it.

    The parts must be disjoint: their rings may not meet and no part may lie
    inside another (an island inside a hole of another part is fine).
    """
    pts = _clean_points(points)
    if len(parts) == 1:
        return [Region(parts[0][0], parts[0][1], points=pts)]
    bare = [Region(o, h) for o, h in parts]
    rings = [ring for reg in bare for ring in reg.rings]
    counts = [len(reg.rings) for reg in bare]
    comp = np.repeat(np.arange(len(bare)), counts)
    first_ring = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    is_outer = np.zeros(len(rings), dtype=bool)
    is_outer[first_ring] = True

    def name(r: int) -> str:
        c = int(comp[r])
        k = r - int(first_ring[c])
        return f"component {c} " + ("outer ring" if k == 0 else f"hole {k - 1}")

    edges = _Edges(rings)
    bad = edges.bad_pairs()
    if bad is not None:
        _raise_bad_pair(edges, rings, [np.arange(len(r)) for r in rings], bad, name, False)

    def containing_component(q: np.ndarray, ring: np.ndarray, n: int) -> np.ndarray:
        # inside component c: inside its outer ring and none of its holes
        depth = np.zeros((n, len(bare)), dtype=np.int64)
        np.add.at(depth, (q, comp[ring]), np.where(is_outer[ring], 1, -1))
        owner = np.full(n, -1)
        k, c = np.nonzero(depth == 1)
        owner[k] = c
        return owner

    reps = np.array([reg.outer[0] for reg in bare])
    _, q, ring = edges.locate(reps, first_ring)
    host = containing_component(q, ring, len(bare))
    nested = np.flatnonzero(host >= 0)
    if nested.size:
        c = int(nested[0])
        raise InvalidRegionError(
            f"component {c} lies inside component {int(host[c])}: components must not overlap"
        )
    if len(pts) == 0:
        return bare

    boundary, q, ring = edges.locate(pts, np.full(len(pts), -1))
    on = np.flatnonzero(boundary >= 0)
    if on.size:
        k = int(on[0])
        raise InvalidRegionError(
            f"point hole {k} at {_fmt(*pts[k])} lies on the boundary "
            f"({name(int(edges.ring[boundary[k]]))})"
        )
    owner = containing_component(q, ring, len(pts))
    lost = np.flatnonzero(owner < 0)
    if lost.size:
        k = int(lost[0])
        raise InvalidRegionError(
            f"point hole {k} at {_fmt(*pts[k])} lies outside the region (in no component)"
        )
    return [Region(reg.outer, reg.holes, points=pts[owner == c]) for c, reg in enumerate(bare)]


def _split_boundary_points(ring_in: Any, points_in: Any) -> tuple[np.ndarray, np.ndarray]:
    """Insert the points lying exactly on a ring's edges into the ring as vertices.

    For inputs (such as CG:SHOP point sets) in which every point must become a
    mesh vertex: a point on an edge becomes a 180-degree vertex of the ring, a
    point equal to a ring vertex is dropped.  Returns the new ring and the
    points that are not on it.
    """
    ring, _ = _clean_ring(ring_in, 0)
    pts = _clean_points(points_in)
    if len(pts) == 0:
        return ring, pts
    edges = _Edges([ring])
    boundary, _, _ = edges.locate(pts, np.full(len(pts), -1))
    on = np.flatnonzero(boundary >= 0)
    if on.size == 0:
        return ring, pts
    e = boundary[on]
    a, b = ring[e], np.roll(ring, -1, axis=0)[e]
    p = pts[on]
    interior = np.any(p != a, axis=1) & np.any(p != b, axis=1)
    on, e, a, b, p = on[interior], e[interior], a[interior], b[interior], p[interior]
    # order along each edge: the points are collinear with it, so one coordinate decides
    use_x = a[:, 0] != b[:, 0]
    along = np.where(
        use_x,
        (p[:, 0] - a[:, 0]) * np.sign(b[:, 0] - a[:, 0]),
        (p[:, 1] - a[:, 1]) * np.sign(b[:, 1] - a[:, 1]),
    )
    order = np.lexsort((along, e))
    # insert point k after vertex e[k]: a stable merge on "position e + 1/2"
    key = np.concatenate([np.arange(len(ring), dtype=np.float64), e[order] + 0.5])
    merged = np.concatenate([ring, p[order]])[np.argsort(key, kind="stable")]
    rest = np.delete(pts, np.flatnonzero(boundary >= 0), axis=0)
    # points equal to a ring vertex are dropped (they are already vertices)
    return merged, rest


def _regions_from_rings(
    rings_in: Sequence[Any],
    seeds: Any = (),
    points: Any = (),
    ids: Sequence[np.ndarray] | None = None,
) -> list[Region]:
    """Regions bounded by disjoint rings, as in Triangle's ``.poly`` format.

    The rings (any orientation) cut the plane into faces; the unbounded face
    and every face holding a hole seed are removed, and each remaining face is
    a component whose holes are the rings directly inside it.  ``ids[k]`` gives
    the names (e.g. file vertex numbers) of ring ``k``'s vertices for messages.

    Raises
    ------
    InvalidRegionError
        If rings meet, a seed lies on a ring, two remaining faces share a ring
        (a ring with no seed inside a region: an internal constraint, which is
        not supported), or no face remains.
    """

    def name(k: int) -> str:
        return f"segment ring {k}"

    cleaned = [_clean_ring(r, k, name(k)) for k, r in enumerate(rings_in)]
    rings = [c for c, _ in cleaned]
    index = [(np.asarray(ids[k])[i] if ids is not None else i) for k, (_, i) in enumerate(cleaned)]
    for k, ring in enumerate(rings):
        if _area_sign(ring) == 0:
            raise InvalidRegionError(f"{name(k)} has zero area")
    m = len(rings)
    if m == 0:
        raise InvalidRegionError("there are no rings")
    edges = _Edges(rings)
    bad = edges.bad_pairs()
    if bad is not None:
        _raise_bad_pair(edges, rings, index, bad, name, False)

    reps = np.array([r[0] for r in rings])
    _, q, ring = edges.locate(reps, np.arange(m))
    depth = np.bincount(q, minlength=m)
    parent = _innermost(q, ring, depth, m)

    seeds = _clean_points(seeds)
    removed = np.zeros(m, dtype=bool)
    if len(seeds):
        boundary, sq, sring = edges.locate(seeds, np.full(len(seeds), -1))
        on = np.flatnonzero(boundary >= 0)
        if on.size:
            k = int(on[0])
            raise InvalidRegionError(
                f"hole point {k} at {_fmt(*seeds[k])} lies on {name(int(edges.ring[boundary[k]]))}"
            )
        face = _innermost(sq, sring, depth, len(seeds))
        removed[face[face >= 0]] = True
    kept = np.flatnonzero(~removed)
    for k in kept.tolist():
        if parent[k] >= 0 and not removed[parent[k]]:
            raise InvalidRegionError(
                f"{name(int(k))} lies inside the region with no hole point inside it: "
                "segments inside the region (constraints) are not supported"
            )
    if kept.size == 0:
        raise InvalidRegionError("no region is left: every ring has a hole point inside it")
    parts = [(rings[k], [rings[c] for c in np.flatnonzero(parent == k)]) for k in kept]
    return _regions_from_parts(parts, points)


def regions_from_shapely(geom: Any, points: Any = ()) -> list[Region]:
    """One Region per polygon of a shapely Polygon or MultiPolygon.

    Each point hole is assigned to the component that contains it.

    Raises
    ------
    InvalidRegionError
        For other geometry types, invalid components, or a point hole that
        lies in no component or on a boundary.
    """
    if isinstance(geom, shapely.Polygon):
        return [Region.from_shapely(geom, points)]
    if not isinstance(geom, shapely.MultiPolygon):
        raise InvalidRegionError(
            f"expected a shapely Polygon or MultiPolygon, got {type(geom).__name__}"
        )
    parts = []
    for poly in geom.geoms:
        if poly.is_empty:
            continue
        parts.append(
            (
                shapely.get_coordinates(poly.exterior),
                [shapely.get_coordinates(h) for h in poly.interiors],
            )
        )
    if not parts:
        raise InvalidRegionError("the MultiPolygon is empty")
    return _regions_from_parts(parts, points)


def as_region(obj: Any, points: Iterable[Any] | None = None) -> Region:
    """Coerce ``obj`` to a Region.

    Parameters
    ----------
    obj : Region, shapely Polygon or array_like of shape (n, 2)
        A Region is returned as is (or with ``points`` added to its point
        holes); a coordinate sequence is taken as the outer ring.
    points : array_like, shape (k, 2), optional
        Point holes to add.

    Raises
    ------
    InvalidRegionError
        For a MultiPolygon (use :func:`regions_from_shapely`), another
        geometry type, or an invalid region.
    """
    if isinstance(obj, Region):
        if points is None:
            return obj
        extra = _clean_points(points)
        if len(extra) == 0:
            return obj
        return Region(obj.outer, obj.holes, points=np.concatenate([obj.points, extra]))
    if isinstance(obj, shapely.MultiPolygon):
        raise InvalidRegionError(
            "got a MultiPolygon, which may have several components: "
            "use regions_from_shapely() to get one Region per component"
        )
    if isinstance(obj, shapely.Polygon):
        return Region.from_shapely(obj, () if points is None else points)
    if isinstance(obj, shapely.Geometry):
        raise InvalidRegionError(f"expected a shapely Polygon, got {type(obj).__name__}")
    if isinstance(obj, (str, bytes)):
        raise InvalidRegionError(
            f"expected a Region, a shapely Polygon or a coordinate sequence, got "
            f"{type(obj).__name__} (use nonobtuse.io.read_region for files)"
        )
    return Region(obj, points=() if points is None else points)
