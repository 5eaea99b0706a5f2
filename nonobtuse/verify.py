"""Exact certificate that a mesh is a nonobtuse triangulation of a region.

:func:`verify` checks a mesh ``(points, triangles)`` against the region ``P``
it claims to triangulate and returns a :class:`Certificate`.  Every
combinatorial or geometric decision is exact on the float64 coordinates (the
predicates of :mod:`nonobtuse.geometry.exact`: float first, exact arithmetic
only where the float answer is uncertain); only the reported angle and offset
magnitudes are float statistics.

The checks
----------
1. Shapes and indices are sane (else :class:`~nonobtuse.errors.InvalidMeshError`).
2. No two points have equal coordinates; every point is used by a triangle.
3. Every triangle is counter-clockwise: exact ``orient2d > 0``.
4. Edge-conforming: every undirected edge is used by one triangle (a boundary
   edge) or by two in opposite directions.  The boundary edges, directed as in
   their triangles, form a graph in which every vertex has one incoming and one
   outgoing edge, so they form closed loops.
5. The loops are exactly the region's rings, subdivided: every input vertex
   (outer ring and holes) is a mesh point with the very same coordinates, and
   following the boundary from each input vertex reaches the next one of its
   ring (outer ring counter-clockwise, holes clockwise, which is the direction
   counter-clockwise triangles induce) without meeting another input vertex.
   The boundary points met in between lie on the input edge (exactly
   collinear) and advance strictly from one end to the other.  Every boundary
   edge is walked exactly once.  Every point hole is a mesh point with the same
   coordinates and is not on the boundary.  Finally the exact sum of the
   triangles' twice-areas equals the exact shoelace twice-area of the region.
6. Angle statistics: largest angle, exact counts of obtuse and right angles.

``valid`` is the conjunction of checks 2 to 5.

Why this certifies a triangulation of exactly the region
--------------------------------------------------------
Write ``c(q)`` for the number of triangles containing a point ``q`` that lies
on no mesh edge.  As a chain, the sum of the triangles' oriented boundaries
cancels on every edge used twice in opposite directions, leaving the boundary
loops; so for every such ``q`` the sum over triangles of the winding number of
``q`` with respect to the triangle equals its winding number with respect to
the loops.  Each triangle is counter-clockwise, so its winding number is 1
inside it and 0 outside, and the left side is ``c(q)``.  The loops are the
region's rings with the region on their left, so the right side is 1 in the
region and 0 outside it.  Hence every point of the region is covered exactly
once and nothing else is covered: the triangles have disjoint interiors and
their union is the region.  A vertex inside another triangle's edge (a
T-junction) would make some point doubly covered, so it cannot survive these
checks; on the boundary it shows up directly as a boundary edge that is not
on the region boundary, and the report then names the vertex inside the edge.

The area equality is the integral of the same statement (the integral of ``c``
is the mesh area, the integral of the right side is the region's area).  With
positively oriented triangles it rules out extra, folded layers of triangles
independently of the edge bookkeeping, so it is kept as a second, independent
certificate computed from the triangles alone.

Boundary Steiner points that cannot be represented
--------------------------------------------------
A point subdividing a slanted input edge usually has no float64
representation exactly on the edge.  Such a point is accepted when its
distance from the edge's line is at most ``vertex_tolerance_ulps`` units in
the last place of the largest coordinate magnitude of the mesh (default 8;
rounding each coordinate to nearest gives at most about 0.7).  The mesh then
covers a region that differs from the input by slivers of that width, so the
areas cannot agree exactly: ``area_exact_equal`` is then False, but this alone
does not make the mesh invalid when every offset is within tolerance and the
area difference is below what those offsets can cause (the sum over the
off-edge points of distance times edge length) or below ``1e-12`` relative.
``boundary_offset_max`` (relative to the edge length) and
``boundary_offset_ulps`` report the largest offset.

Cost
----
Linear-time numpy passes plus one sort of the ``3M`` half-edges and one of the
``N`` points; a million triangles take a few seconds.  The boundary walk is a
Python loop over the boundary vertices only.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from nonobtuse.errors import InvalidMeshError, InvalidRegionError, NonobtuseError
from nonobtuse.geometry.exact import (
    dot_sign,
    dot_sign_vectors,
    orient2d,
    orient2d_exact,
    twice_area_ring,
    twice_area_sum,
)

__all__ = ["Certificate", "VerificationError", "verify"]

#: Default tolerance for boundary Steiner points off a slanted input edge.
DEFAULT_VERTEX_TOLERANCE_ULPS = 8.0
#: Relative area difference accepted when boundary points are off their edges.
AREA_RELATIVE_TOLERANCE = 1e-12
_MAX_LISTED = 20
_MAX_PER_CHECK = 5
_HALF_PI = math.pi / 2


class VerificationError(NonobtuseError, ValueError):
    """A mesh failed :func:`verify`; ``certificate`` holds the full report."""

    def __init__(self, message: str, certificate: Certificate):
        super().__init__(message)
        self.certificate = certificate


@dataclass(frozen=True)
class Certificate:
    """What :func:`verify` established about a mesh.

    Attributes
    ----------
    valid : bool
        The mesh is a conforming triangulation of exactly the region (checks 2
        to 5 of the module docstring; the angle statistics do not enter).
    problems : tuple of str
        Every failed check, naming triangle, edge and point indices (at most
        about 20 lines; ``problem_count`` counts them all).
    problem_count : int
        Number of failed items, listed or not.
    n_points, n_triangles : int
        Mesh size.
    max_angle : float
        Largest angle in radians (float ``atan2``; made consistent with the
        exact signs, so it is ``pi/2`` exactly for a right angle and above
        ``pi/2`` exactly when ``obtuse_count > 0``).
    max_angle_excess : float
        ``max_angle - pi/2``; zero or negative for a nonobtuse mesh.
    max_angle_triangle : int
        A triangle attaining ``max_angle``.
    obtuse_count, right_count : int
        Exact numbers of obtuse and of exactly right angles.
    boundary_offset_max : float
        Largest distance of a boundary Steiner point from the input edge it
        subdivides, relative to that edge's length (0.0 when all are exact).
    boundary_offset_ulps : float
        The same distance in units in the last place of the largest coordinate
        magnitude.
    area_mesh, area_region : float
        Areas (rounded from the exact values ``area_mesh_exact`` and
        ``area_region_exact``, which are :class:`~fractions.Fraction`).
    area_exact_equal : bool
        The exact areas are equal.
    """

    valid: bool
    problems: tuple[str, ...]
    problem_count: int
    n_points: int
    n_triangles: int
    max_angle: float
    max_angle_excess: float
    max_angle_triangle: int
    obtuse_count: int
    right_count: int
    boundary_offset_max: float
    boundary_offset_ulps: float
    area_mesh: float
    area_region: float
    area_exact_equal: bool
    area_mesh_exact: Fraction
    area_region_exact: Fraction
    vertex_tolerance_ulps: float

    def ok(self, angle_tol: float = 1e-10) -> bool:
        """Valid, and no angle exceeds a right angle by more than ``angle_tol`` radians."""
        return self.valid and self.max_angle_excess <= angle_tol

    def raise_if_invalid(self, angle_tol: float | None = 1e-10) -> None:
        """Raise :class:`VerificationError` unless :meth:`ok` (``angle_tol=None``: skip angles)."""
        lines = list(self.problems)
        if angle_tol is not None and self.max_angle_excess > angle_tol:
            lines.append(
                f"max angle exceeds 90 degrees by {self.max_angle_excess:.3g} rad "
                f"(> {angle_tol:g}) in triangle {self.max_angle_triangle}"
            )
        if lines:
            head = "mesh failed verification:"
            raise VerificationError("\n  ".join([head, *lines]), self)

    def summary(self) -> str:
        """A few lines for humans."""
        status = "VALID" if self.valid else f"INVALID ({self.problem_count} problems)"
        area = "exactly equal" if self.area_exact_equal else "not exactly equal"
        lines = [
            f"{status}: {self.n_points} points, {self.n_triangles} triangles",
            f"max angle {math.degrees(self.max_angle):.10f} deg "
            f"(excess {self.max_angle_excess:.3g} rad, triangle {self.max_angle_triangle}); "
            f"{self.obtuse_count} obtuse, {self.right_count} right",
            f"area {self.area_mesh:.17g} (mesh) vs {self.area_region:.17g} (region): {area}",
            f"boundary Steiner offset {self.boundary_offset_max:.3g} of edge length "
            f"({self.boundary_offset_ulps:.3g} ulps, tolerance {self.vertex_tolerance_ulps:g})",
        ]
        lines.extend(f"  - {p}" for p in self.problems[:5])
        if len(self.problems) > 5:
            lines.append(f"  ... {len(self.problems) - 5} more lines in .problems")
        return "\n".join(lines)


class _Report:
    """Collects problems: every one counted, a few per check listed."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.count = 0

    def add(self, message: str) -> None:
        self.count += 1
        if len(self.lines) < _MAX_LISTED:
            self.lines.append(message)

    def add_each(
        self, items: Sequence[Any] | np.ndarray, describe: Callable[[Any], str], what: str
    ) -> None:
        n = len(items)
        self.count += n
        for item in items[:_MAX_PER_CHECK]:
            if len(self.lines) < _MAX_LISTED:
                self.lines.append(describe(item))
        if n > _MAX_PER_CHECK and len(self.lines) < _MAX_LISTED:
            self.lines.append(f"... and {n - _MAX_PER_CHECK} more {what}")

    def problems(self) -> tuple[str, ...]:
        return tuple(self.lines)


# --------------------------------------------------------------------------
# input normalisation
# --------------------------------------------------------------------------


def _as_points(points) -> np.ndarray:
    try:
        pts = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidMeshError(f"points are not a float array: {exc}") from exc
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise InvalidMeshError(f"points must have shape (N, 2), got {pts.shape}")
    if len(pts) < 3:
        raise InvalidMeshError(f"a mesh needs at least 3 points, got {len(pts)}")
    bad = np.flatnonzero(~np.isfinite(pts).all(axis=1))
    if bad.size:
        raise InvalidMeshError(f"points {bad[:10].tolist()} are not finite")
    return pts + 0.0  # +0.0 turns -0.0 into 0.0, and copies


def _as_triangles(triangles, n_points: int) -> np.ndarray:
    tris = np.asarray(triangles)
    if tris.ndim != 2 or tris.shape[1] != 3:
        raise InvalidMeshError(f"triangles must have shape (M, 3), got {tris.shape}")
    if len(tris) < 1:
        raise InvalidMeshError("a mesh needs at least one triangle")
    if not np.issubdtype(tris.dtype, np.integer):
        raise InvalidMeshError(f"triangle indices must be integers, got dtype {tris.dtype}")
    bad = np.flatnonzero(((tris < 0) | (tris >= n_points)).any(axis=1))
    if bad.size:
        t = int(bad[0])
        raise InvalidMeshError(
            f"{bad.size} triangles have indices outside [0, {n_points}); "
            f"first: triangle {t} = {tris[t].tolist()}"
        )
    return tris.astype(np.int64)


def _ring(array, name: str) -> np.ndarray:
    ring = np.asarray(array, dtype=np.float64)
    if ring.ndim != 2 or ring.shape[1] != 2 or len(ring) < 3:
        raise InvalidRegionError(f"{name} must have shape (n >= 3, 2), got {ring.shape}")
    if not np.isfinite(ring).all():
        raise InvalidRegionError(f"{name} has non-finite coordinates")
    if len(ring) > 3 and (ring[0] == ring[-1]).all():
        ring = ring[:-1]  # tolerate a closed ring
    return ring + 0.0


def _region_rings(region) -> tuple[list[np.ndarray], np.ndarray]:
    """Rings (outer first, oriented CCW; holes CW) and point holes of ``region``."""
    rings = [_ring(region.outer, "outer ring")]
    rings += [_ring(h, f"hole {i}") for i, h in enumerate(getattr(region, "holes", ()) or ())]
    raw = getattr(region, "points", None)
    pts = np.zeros((0, 2)) if raw is None else np.asarray(raw, dtype=np.float64).reshape(-1, 2)
    return rings, pts + 0.0


def _ring_name(r: int) -> str:
    return "outer ring" if r == 0 else f"hole {r - 1}"


def _fmt(p) -> str:
    return f"({float(p[0])!r}, {float(p[1])!r})"


# --------------------------------------------------------------------------
# the certificate
# --------------------------------------------------------------------------


def verify(region, points, triangles, *, vertex_tolerance_ulps: float | None = None) -> Certificate:
    """Certify that ``(points, triangles)`` triangulates ``region``; report the angles.

    Parameters
    ----------
    region : Region-like
        Anything with ``outer`` ((n, 2) counter-clockwise ring), ``holes``
        (clockwise rings) and ``points`` ((k, 2) point holes).  Rings given in
        the opposite orientation are reversed (decided by exact area sign).
    points : array_like, shape (N, 2)
        Mesh vertices, finite float64.
    triangles : array_like of int, shape (M, 3)
        Vertex indices, counter-clockwise.
    vertex_tolerance_ulps : float, optional
        Accepted distance of a boundary Steiner point from its input edge, in
        ulps of the largest coordinate magnitude (default 8).

    Returns
    -------
    Certificate
        See the module docstring for the checks and why they suffice.

    Raises
    ------
    InvalidMeshError
        Malformed arrays: wrong shapes, non-finite points, non-integer or
        out-of-range indices, no triangle.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> square = SimpleNamespace(outer=[[0, 0], [1, 0], [1, 1], [0, 1]], holes=(), points=None)
    >>> cert = verify(square, square.outer, [[0, 1, 2], [0, 2, 3]])
    >>> cert.valid, cert.obtuse_count, cert.right_count, cert.max_angle_excess
    (True, 0, 2, 0.0)
    """
    tol_ulps = (
        DEFAULT_VERTEX_TOLERANCE_ULPS
        if vertex_tolerance_ulps is None
        else float(vertex_tolerance_ulps)
    )
    pts = _as_points(points)
    tris = _as_triangles(triangles, len(pts))
    rings, point_holes = _region_rings(region)
    n, m = len(pts), len(tris)
    report = _Report()

    # Orient rings by exact signed area: outer CCW, holes CW.
    ring_areas = []
    for r, ring in enumerate(rings):
        a2 = twice_area_ring(ring)
        if (r == 0 and a2 < 0) or (r > 0 and a2 > 0):
            rings[r] = ring = ring[::-1].copy()
            a2 = -a2
        ring_areas.append(a2)

    # Check 2: duplicate and unused points.
    order, zsorted = _sort_points(pts)
    dup = np.flatnonzero(zsorted[1:] == zsorted[:-1])
    report.add_each(
        dup,
        lambda k: f"points {order[k]} and {order[k + 1]} are equal {_fmt(pts[order[k]])}",
        "pairs of equal points",
    )
    used = np.bincount(tris.ravel(), minlength=n) > 0
    report.add_each(
        np.flatnonzero(~used),
        lambda v: f"point {v} {_fmt(pts[v])} is not used by any triangle",
        "unused points",
    )

    # Check 3: every triangle counter-clockwise (exact).
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    orient = orient2d(a, b, c)
    repeats = (tris[:, 0] == tris[:, 1]) | (tris[:, 1] == tris[:, 2]) | (tris[:, 2] == tris[:, 0])
    report.add_each(
        np.flatnonzero(repeats),
        lambda t: f"triangle {t} {tris[t].tolist()} repeats a vertex",
        "triangles repeating a vertex",
    )
    report.add_each(
        np.flatnonzero((orient == 0) & ~repeats),
        lambda t: f"triangle {t} {tris[t].tolist()} is degenerate (collinear vertices)",
        "degenerate triangles",
    )
    report.add_each(
        np.flatnonzero(orient < 0),
        lambda t: f"triangle {t} {tris[t].tolist()} is clockwise (flipped)",
        "clockwise triangles",
    )

    # Check 4: edge-conforming, boundary loops.
    edges = _match_edges(tris, n, report)

    # Check 5: the boundary loops are the rings; point holes are interior vertices.
    offsets = _check_rings(pts, rings, edges, order, zsorted, report, tol_ulps)
    on_boundary = edges.outdeg + edges.indeg > 0
    if len(point_holes):
        found, idx = _lookup(order, zsorted, point_holes)
        for i in range(len(point_holes)):
            if not found[i]:
                report.add(f"point hole {i} {_fmt(point_holes[i])} is not a mesh point")
            elif on_boundary[idx[i]]:
                report.add(f"point hole {i} is mesh point {idx[i]}, which is on the mesh boundary")

    twice_mesh = twice_area_sum(pts, tris)
    twice_region = sum(ring_areas, Fraction(0))
    area_equal = twice_mesh == twice_region
    if not area_equal:
        diff = abs(twice_mesh - twice_region)
        rel = float(diff / abs(twice_region)) if twice_region else math.inf
        excused = (
            offsets.count > 0
            and offsets.within_tol
            and (rel < AREA_RELATIVE_TOLERANCE or float(diff) <= 2.0 * offsets.twice_area_bound)
        )
        if not excused:
            report.add(
                f"mesh area {float(twice_mesh / 2)!r} differs from region area "
                f"{float(twice_region / 2)!r} (relative difference {rel:.3g})"
            )

    # Check 6: angles.
    angles = _angle_statistics(a, b, c)

    return Certificate(
        valid=report.count == 0,
        problems=report.problems(),
        problem_count=report.count,
        n_points=n,
        n_triangles=m,
        max_angle=angles[0],
        max_angle_excess=angles[0] - _HALF_PI,
        max_angle_triangle=angles[1],
        obtuse_count=angles[2],
        right_count=angles[3],
        boundary_offset_max=offsets.relative,
        boundary_offset_ulps=offsets.ulps,
        area_mesh=float(twice_mesh / 2),
        area_region=float(twice_region / 2),
        area_exact_equal=bool(area_equal),
        area_mesh_exact=twice_mesh / 2,
        area_region_exact=twice_region / 2,
        vertex_tolerance_ulps=tol_ulps,
    )


# --------------------------------------------------------------------------
# points: exact lookup by coordinates
# --------------------------------------------------------------------------


def _complex(xy: np.ndarray) -> np.ndarray:
    z = np.empty(len(xy), dtype=np.complex128)
    z.real = xy[:, 0]
    z.imag = xy[:, 1]
    return z


def _sort_points(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    # Complex numbers sort lexicographically (x, then y) and compare exactly.
    z = _complex(pts)
    order = np.argsort(z, kind="stable")
    return order, z[order]


def _lookup(order, zsorted, queries) -> tuple[np.ndarray, np.ndarray]:
    """For each query point: is it a mesh point (exactly), and which one."""
    q = _complex(np.asarray(queries, dtype=np.float64).reshape(-1, 2))
    pos = np.minimum(np.searchsorted(zsorted, q), len(zsorted) - 1)
    found = zsorted[pos] == q
    return found, np.where(found, order[pos], -1)


# --------------------------------------------------------------------------
# edges
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Edges:
    bu: np.ndarray  # boundary half-edges u -> v, and their triangles
    bv: np.ndarray
    bt: np.ndarray
    outdeg: np.ndarray
    indeg: np.ndarray
    out_edge: np.ndarray  # per vertex: its boundary half-edge if outdeg == 1, else -1
    branches: dict  # vertex with outdeg > 1 -> its boundary half-edges


def _match_edges(tris: np.ndarray, n: int, report: _Report) -> _Edges:
    """Match half-edges (one sort of packed keys); report non-conforming edges."""
    m = len(tris)
    hu = tris.ravel()
    hv = tris[:, [1, 2, 0]].ravel()
    ht = np.repeat(np.arange(m), 3)
    proper = hu != hv  # a repeated vertex index is reported with its triangle
    hu, hv, ht = hu[proper], hv[proper], ht[proper]
    key = np.minimum(hu, hv) * n + np.maximum(hu, hv)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    counts = np.diff(np.r_[starts, len(ks)])

    def edge(e) -> str:
        return f"({hu[e]}, {hv[e]})"

    many = starts[counts >= 3]
    report.add_each(
        many,
        lambda s: (
            f"edge {edge(order[s])} is used by more than two triangles: "
            f"{sorted(ht[order[s : s + counts[np.searchsorted(starts, s)]]].tolist())}"
        ),
        "edges used by more than two triangles",
    )
    pairs = starts[counts == 2]
    first, second = order[pairs], order[pairs + 1]
    same = first[(hu[first] < hv[first]) == (hu[second] < hv[second])]
    same_second = second[(hu[first] < hv[first]) == (hu[second] < hv[second])]
    if same.size:
        partner = dict(zip(same.tolist(), same_second.tolist(), strict=True))
        report.add_each(
            same,
            lambda e: (
                f"edge {edge(e)} is used twice in the same direction, by triangles "
                f"{ht[e]} and {ht[partner[e]]}"
            ),
            "edges used twice in the same direction",
        )
        _report_duplicate_triangles(tris, np.union1d(ht[same], ht[same_second]), report)

    single = order[starts[counts == 1]]
    bu, bv, bt = hu[single], hv[single], ht[single]
    outdeg = np.bincount(bu, minlength=n)
    indeg = np.bincount(bv, minlength=n)
    bad = np.flatnonzero((outdeg + indeg > 0) & ((outdeg != 1) | (indeg != 1)))
    report.add_each(
        bad,
        lambda v: (
            f"mesh boundary is not a simple loop at point {v}: "
            f"{outdeg[v]} outgoing and {indeg[v]} incoming boundary edges"
        ),
        "non-manifold boundary points",
    )
    out_edge = np.full(n, -1, dtype=np.int64)
    simple = outdeg[bu] == 1
    out_edge[bu[simple]] = np.flatnonzero(simple)
    branches: dict[int, list[int]] = {}
    for e in np.flatnonzero(~simple).tolist():
        branches.setdefault(int(bu[e]), []).append(e)
    return _Edges(bu, bv, bt, outdeg, indeg, out_edge, branches)


def _report_duplicate_triangles(tris, candidates, report: _Report) -> None:
    sub = np.sort(tris[candidates], axis=1)
    _, inverse, counts = np.unique(sub, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    groups = [candidates[inverse == g].tolist() for g in np.flatnonzero(counts > 1)]
    report.add_each(
        groups,
        lambda g: f"triangles {', '.join(map(str, g))} are duplicates (same vertices)",
        "groups of duplicate triangles",
    )


# --------------------------------------------------------------------------
# rings
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class _Offsets:
    count: int  # boundary Steiner points not exactly on their edge
    within_tol: bool
    relative: float
    ulps: float
    twice_area_bound: float = 0.0  # how much the off-edge points can change twice the area


def _check_rings(pts, rings, edges: _Edges, order, zsorted, report, tol_ulps) -> _Offsets:
    """Walk the boundary loops from input vertex to input vertex (check 5)."""
    ring_idx = []
    is_input = np.zeros(len(pts), dtype=bool)
    for r, ring in enumerate(rings):
        found, idx = _lookup(order, zsorted, ring)
        for j in np.flatnonzero(~found).tolist():
            report.add(f"{_ring_name(r)} vertex {j} {_fmt(ring[j])} is not a mesh point")
        is_input[idx[found]] = True
        ring_idx.append(idx)

    on_boundary = edges.outdeg + edges.indeg > 0
    out_edge = edges.out_edge.tolist()
    bv = edges.bv.tolist()
    inputs = is_input.tolist()
    walked = np.zeros(len(bv), dtype=np.int64)
    walked_list: list[int] = []
    # Boundary Steiner points: (a, b, previous, point) along input edge a -> b.
    seg_a: list[int] = []
    seg_b: list[int] = []
    seg_prev: list[int] = []
    seg_cur: list[int] = []
    seg_name: list[str] = []
    limit = len(bv)

    for r, idx in enumerate(ring_idx):
        k = len(idx)
        for i in range(k):
            va, vb = int(idx[i]), int(idx[(i + 1) % k])
            where = f"{_ring_name(r)} edge {i} (vertex {i} to {(i + 1) % k})"
            if va < 0 or vb < 0:
                continue  # already reported
            if not on_boundary[va]:
                report.add(
                    f"{_ring_name(r)} vertex {i} is mesh point {va}, "
                    "which is not on the mesh boundary"
                )
                continue
            cur, chain, path, failure = va, [va], [], None
            while True:
                e = out_edge[cur]
                if e < 0:
                    e = _choose_branch(pts, edges, cur, va, vb, inputs)
                if e < 0:
                    failure = f"the boundary branches or ends at point {cur}"
                    break
                path.append(e)
                nxt = bv[e]
                chain.append(nxt)
                if nxt == vb:
                    break
                if inputs[nxt]:
                    failure = f"the boundary reaches input point {nxt} first"
                    break
                cur = nxt
                if len(path) > limit:
                    failure = "the boundary loops without reaching it"
                    break
            if failure is not None:
                report.add(
                    f"{where}: following the mesh boundary from point {va} "
                    f"towards point {vb}, {failure}"
                )
                continue
            walked_list.extend(path)  # edges of failed walks stay stray, and are named
            if len(chain) > 2:
                for j in range(1, len(chain)):
                    seg_a.append(va)
                    seg_b.append(vb)
                    seg_prev.append(chain[j - 1])
                    seg_cur.append(chain[j])
                    seg_name.append(where)

    if walked_list:
        np.add.at(walked, np.asarray(walked_list), 1)
    _report_stray_boundary(pts, edges, walked, report)
    return _check_steiner(pts, seg_a, seg_b, seg_prev, seg_cur, seg_name, report, tol_ulps)


def _choose_branch(pts, edges: _Edges, cur, va, vb, inputs) -> int:
    """At a non-manifold boundary point, the one boundary edge that continues along ``va vb``."""
    heads = [e for e in edges.branches.get(cur, ()) if edges.bv[e] == vb]
    if not heads:
        for e in edges.branches.get(cur, ()):
            w = int(edges.bv[e])
            if not inputs[w] and orient2d(pts[va], pts[vb], pts[w]) == 0:
                if dot_sign_vectors(pts[cur], pts[w], pts[va], pts[vb]) > 0:
                    heads.append(e)
    return heads[0] if len(heads) == 1 else -1


def _report_stray_boundary(pts, edges: _Edges, walked, report) -> None:
    stray = np.flatnonzero(walked == 0)
    twice = np.flatnonzero(walked > 1)
    report.add_each(
        twice,
        lambda e: f"boundary edge ({edges.bu[e]}, {edges.bv[e]}) is walked by several ring edges",
        "boundary edges walked several times",
    )
    if not stray.size:
        return
    report.add_each(
        stray,
        lambda e: (
            f"boundary edge ({edges.bu[e]}, {edges.bv[e]}) of triangle {edges.bt[e]} "
            "is not on the region boundary"
        ),
        "boundary edges not on the region boundary",
    )
    # Name T-junctions: a stray boundary point strictly inside a stray boundary edge.
    es = stray[:2000]
    vs = np.unique(np.r_[edges.bu[es], edges.bv[es]])[:2000]
    ee, vv = np.repeat(es, len(vs)), np.tile(vs, len(es))
    keep = (vv != edges.bu[ee]) & (vv != edges.bv[ee])
    ee, vv = ee[keep], vv[keep]
    u, w, p = pts[edges.bu[ee]], pts[edges.bv[ee]], pts[vv]
    inside = (orient2d(u, w, p) == 0) & (dot_sign(u, p, w) < 0)
    hits = np.flatnonzero(inside)
    report.add_each(
        hits,
        lambda h: (
            f"T-junction: point {vv[h]} lies inside edge "
            f"({edges.bu[ee[h]]}, {edges.bv[ee[h]]}) of triangle {edges.bt[ee[h]]}"
        ),
        "T-junctions",
    )


def _check_steiner(pts, seg_a, seg_b, seg_prev, seg_cur, seg_name, report, tol_ulps) -> _Offsets:
    if not seg_a:
        return _Offsets(0, True, 0.0, 0.0)
    a = pts[np.asarray(seg_a)]
    b = pts[np.asarray(seg_b)]
    prev = pts[np.asarray(seg_prev)]
    cur_idx = np.asarray(seg_cur)
    cur = pts[cur_idx]
    # Strictly monotone from a to b along the input edge.
    backwards = np.flatnonzero(dot_sign_vectors(prev, cur, a, b) <= 0)
    report.add_each(
        backwards,
        lambda j: (
            f"{seg_name[j]}: the mesh boundary does not advance monotonically "
            f"from point {seg_prev[j]} to point {seg_cur[j]}"
        ),
        "non-monotone boundary steps",
    )
    # Collinear with the input edge (the last step ends at b itself).
    interior = cur_idx != np.asarray(seg_b)
    off = np.flatnonzero(interior & (orient2d(a, b, cur) != 0))
    if not off.size:
        return _Offsets(0, True, 0.0, 0.0)
    dets = np.array([abs(float(d)) for d in orient2d_exact(a[off], b[off], cur[off])])
    length = np.hypot(*(b[off] - a[off]).T)
    dist = dets / length
    unit = float(np.spacing(np.abs(pts).max()))
    ulps = dist / unit
    relative = dist / length
    too_far = np.flatnonzero(ulps > tol_ulps)
    report.add_each(
        too_far,
        lambda j: (
            f"{seg_name[off[j]]}: boundary point {seg_cur[off[j]]} lies "
            f"{relative[j]:.3g} (relative to the edge length, {ulps[j]:.3g} ulps) off the edge"
        ),
        "boundary points off their edge",
    )
    # moving a boundary point by dist off an edge of length L changes the area by
    # at most dist * L / 2 (the two thin triangles it makes with the edge)
    bound = float(np.sum(dist * length))
    return _Offsets(
        int(off.size), not too_far.size, float(relative.max()), float(ulps.max()), bound
    )


# --------------------------------------------------------------------------
# angles
# --------------------------------------------------------------------------


def _angle_statistics(a, b, c) -> tuple[float, int, int, int]:
    """Largest angle (float, consistent with exact signs), its triangle, obtuse and right counts."""
    signs = np.stack([dot_sign(b, a, c), dot_sign(c, b, a), dot_sign(a, c, b)], axis=1)
    obtuse = int((signs < 0).sum())
    right = int((signs == 0).sum())
    worst = np.full(len(a), -np.inf)
    for (p, q, r), s in zip(((a, b, c), (b, c, a), (c, a, b)), signs.T, strict=True):
        u, v = q - p, r - p
        dot = u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1]
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        ang = np.arctan2(cross, dot)
        # Make the statistic agree with the exact sign of the angle's cosine.
        ang = np.where(s == 0, _HALF_PI, ang)
        ang = np.where((s > 0) & (ang >= _HALF_PI), np.nextafter(_HALF_PI, 0.0), ang)
        ang = np.where((s < 0) & (ang <= _HALF_PI), np.nextafter(_HALF_PI, 4.0), ang)
        np.maximum(worst, ang, out=worst)
    t = int(np.argmax(worst))
    return float(worst[t]), t, obtuse, right
