"""Tests of the exact mesh certificate (nonobtuse.verify) and its exact predicates."""

from __future__ import annotations

import math
from fractions import Fraction
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from nonobtuse.errors import InvalidMeshError
from nonobtuse.geometry.exact import (
    dot_sign,
    dot_sign_vectors,
    exact_sum,
    orient2d,
    orient2d_exact,
    twice_area_ring,
    twice_area_sum,
)
from nonobtuse.verify import Certificate, VerificationError, verify


def region(outer, holes=(), points=None):
    """A stand-in for nonobtuse.Region: only the three attributes verify reads."""
    return SimpleNamespace(
        outer=np.asarray(outer, dtype=float),
        holes=tuple(np.asarray(h, dtype=float) for h in holes),
        points=np.zeros((0, 2)) if points is None else np.asarray(points, dtype=float),
    )


def has_problem(cert: Certificate, *words: str) -> bool:
    return any(all(w in p for w in words) for p in cert.problems)


# --------------------------------------------------------------------------
# named meshes
# --------------------------------------------------------------------------

SQUARE = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
SQUARE_TRIS = [[0, 1, 2], [0, 2, 3]]


def square_with_hole():
    """3x3 square with a CW 1x1 hole, eight triangles around the hole."""
    outer = [[0, 0], [3, 0], [3, 3], [0, 3]]
    hole = [[1, 1], [1, 2], [2, 2], [2, 1]]  # clockwise
    pts = np.array(outer + [[1, 1], [2, 1], [2, 2], [1, 2]], dtype=float)
    tris = [
        [0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5],
        [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7],
    ]  # fmt: skip
    return region(outer, [hole]), pts, np.array(tris)


def square_with_point_hole():
    outer = [[0, 0], [2, 0], [2, 2], [0, 2]]
    pts = np.array(outer + [[1, 1]], dtype=float)
    tris = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    return region(outer, points=[[1, 1]]), pts, tris


def grid(nx, ny, x1=1.0, y1=0.7):
    """Structured grid of right triangles on [0, x1] x [0, y1] (non-dyadic spacing)."""
    xs, ys = np.linspace(0.0, x1, nx + 1), np.linspace(0.0, y1, ny + 1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel()])
    idx = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)
    p00, p10 = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    p11, p01 = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    tris = np.concatenate([np.column_stack([p00, p10, p11]), np.column_stack([p00, p11, p01])])
    outer = [[0.0, 0.0], [xs[-1], 0.0], [xs[-1], ys[-1]], [0.0, ys[-1]]]
    return region(outer), pts, tris


# --------------------------------------------------------------------------
# exact predicates
# --------------------------------------------------------------------------


def test_orient2d_beats_naive_float():
    p, q, r = (0.5, 0.5000000000000008), (12.0, 12.0), (24.0, 24.0)
    assert (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) == 0.0
    assert orient2d(p, q, r) == 1
    assert orient2d(q, p, r) == -1
    assert orient2d((0.5, 0.5), q, r) == 0


def sign(v):
    return (v > 0) - (v < 0)


@pytest.mark.parametrize("scale", [1.0, 2.0**-700, 2.0**700])
def test_predicates_match_fractions_on_degenerate_data(scale):
    rng = np.random.default_rng(7)
    n = 3000
    x = rng.random((n, 3))
    # Exactly collinear (on y = 2x) with inexact differences, half nudged by one ulp.
    a, b, c = (np.column_stack([x[:, i], 2 * x[:, i]]) * scale for i in range(3))
    c[1::2, 1] = np.nextafter(c[1::2, 1], np.inf)
    expected = [sign(v) for v in orient2d_exact(a, b, c)]
    assert orient2d(a, b, c).tolist() == expected
    assert 0 in expected and 1 in expected and -1 in expected

    def dot_exact(p, q, r):
        F = Fraction
        return sign(
            (F(p[0]) - F(q[0])) * (F(r[0]) - F(q[0])) + (F(p[1]) - F(q[1])) * (F(r[1]) - F(q[1]))
        )

    # Nearly right angles.
    v = rng.random((n, 2)) - 0.5
    w = np.column_stack([-v[:, 1], v[:, 0]]) * rng.random((n, 1))
    q = rng.random((n, 2))
    p, r = (q + v) * scale, (q + w) * scale
    q = q * scale
    assert dot_sign(p, q, r).tolist() == [dot_exact(p[i], q[i], r[i]) for i in range(n)]
    assert dot_sign_vectors(q, p, q, r).tolist() == dot_sign(p, q, r).tolist()


def test_exact_sums():
    assert exact_sum([1e100, 1.0, -1e100, 2.0**-60]) == 1 + Fraction(1, 2**60)
    rng = np.random.default_rng(3)
    pts = rng.random((50, 2))
    tris = rng.integers(0, 50, (400, 3))

    def cross(p, q):
        return Fraction(p[0]) * Fraction(q[1]) - Fraction(p[1]) * Fraction(q[0])

    expected = sum(
        cross(pts[i], pts[j]) + cross(pts[j], pts[k]) + cross(pts[k], pts[i]) for i, j, k in tris
    )
    assert twice_area_sum(pts, tris) == expected
    assert twice_area_sum(pts, tris, chunk=7) == expected
    assert twice_area_sum(pts * 2.0**-700, tris) == expected * Fraction(2) ** -1400
    ring = pts[:10]
    assert twice_area_ring(ring) == sum(cross(ring[i], ring[(i + 1) % 10]) for i in range(10))


# --------------------------------------------------------------------------
# good meshes
# --------------------------------------------------------------------------


def test_square_two_right_triangles():
    cert = verify(region(SQUARE), SQUARE, SQUARE_TRIS)
    assert cert.valid and cert.problems == ()
    assert cert.max_angle == math.pi / 2 and cert.max_angle_excess == 0.0
    assert cert.obtuse_count == 0 and cert.right_count == 2
    assert cert.area_exact_equal and cert.area_mesh == cert.area_region == 1.0
    assert cert.boundary_offset_max == 0.0 and cert.boundary_offset_ulps == 0.0
    assert cert.ok() and cert.ok(angle_tol=0.0)
    cert.raise_if_invalid()
    assert "VALID" in cert.summary()


def test_square_with_hole():
    cert = verify(*square_with_hole())
    assert cert.valid, cert.problems
    assert cert.area_region == 8.0 and cert.area_exact_equal


def test_point_hole():
    cert = verify(*square_with_point_hole())
    assert cert.valid, cert.problems
    assert cert.right_count == 4 and cert.obtuse_count == 0


def test_steiner_point_exactly_on_slanted_edge():
    reg = region([[0, 0], [4, 0], [0, 4]])
    pts = [[0, 0], [4, 0], [0, 4], [2, 2]]
    cert = verify(reg, pts, [[0, 1, 3], [0, 3, 2]])
    assert cert.valid, cert.problems
    assert cert.boundary_offset_max == 0.0 and cert.area_exact_equal
    assert cert.right_count == 2


def test_steiner_point_not_representable_on_slanted_edge():
    reg = region([[0, 0], [3, 0], [0, 1]])
    # One third of the way from (3, 0) to (0, 1): y = 1/3 is rounded.
    pts = [[0, 0], [3, 0], [0, 1], [2, 1 / 3]]
    cert = verify(reg, pts, [[0, 1, 3], [0, 3, 2]])
    assert cert.valid, cert.problems
    assert 0 < cert.boundary_offset_ulps <= 1
    assert 0 < cert.boundary_offset_max < 1e-16
    assert not cert.area_exact_equal
    # The same point moved a thousand ulps off the edge is a problem.
    far = [[0, 0], [3, 0], [0, 1], [2, 1 / 3 + 1000 * np.spacing(3.0)]]
    bad = verify(reg, far, [[0, 1, 3], [0, 3, 2]])
    assert not bad.valid and has_problem(bad, "boundary point 3", "off the edge")
    assert verify(reg, far, [[0, 1, 3], [0, 3, 2]], vertex_tolerance_ulps=2000).valid


def test_right_angle_plus_1e12():
    # The angle at the origin is pi/2 + atan(1e-12), obtuse, decided exactly.
    reg = region([[0, 0], [1, 0], [1, 1], [-1e-12, 1]])
    cert = verify(reg, reg.outer, [[0, 1, 3], [1, 2, 3]])
    assert cert.valid, cert.problems
    assert cert.obtuse_count == 1 and cert.right_count == 1
    assert cert.max_angle_excess > 0
    assert cert.max_angle_excess == pytest.approx(1e-12, rel=1e-3)
    assert cert.max_angle_triangle == 0
    assert not cert.ok(angle_tol=1e-13) and cert.ok(angle_tol=1e-10)
    with pytest.raises(VerificationError, match="exceeds 90 degrees"):
        cert.raise_if_invalid(angle_tol=1e-13)
    cert.raise_if_invalid(angle_tol=None)


def test_large_grid():
    reg, pts, tris = grid(400, 250)  # 2 * 10**5 triangles
    assert len(tris) == 200_000
    cert = verify(reg, pts, tris)
    assert cert.valid, cert.problems
    assert cert.right_count == len(tris) and cert.obtuse_count == 0
    assert cert.max_angle == math.pi / 2
    assert cert.area_exact_equal


# --------------------------------------------------------------------------
# bad meshes
# --------------------------------------------------------------------------


def test_dropped_triangle():
    cert = verify(region(SQUARE), SQUARE, [[0, 1, 2]])
    assert not cert.valid
    assert has_problem(cert, "point 3", "not used")
    assert has_problem(cert, "boundary edge (2, 0)", "not on the region boundary")
    assert has_problem(cert, "mesh area 0.5 differs")
    with pytest.raises(VerificationError, match="not on the region boundary"):
        cert.raise_if_invalid()


def test_moved_input_vertex():
    pts = np.array(SQUARE)
    pts[2, 0] = np.nextafter(1.0, 2.0)
    cert = verify(region(SQUARE), pts, SQUARE_TRIS)
    assert not cert.valid
    assert has_problem(cert, "outer ring vertex 2", "not a mesh point")


def test_t_junction():
    pts = SQUARE + [[0.5, 0.5]]
    cert = verify(region(SQUARE), pts, [[0, 1, 2], [0, 4, 3], [4, 2, 3]])
    assert not cert.valid
    assert has_problem(cert, "T-junction: point 4 lies inside edge (2, 0) of triangle 0")


def test_flipped_triangle():
    cert = verify(region(SQUARE), SQUARE, [[0, 1, 2], [0, 3, 2]])
    assert not cert.valid
    assert has_problem(cert, "triangle 1", "clockwise")


def test_duplicated_triangle():
    cert = verify(region(SQUARE), SQUARE, [[0, 1, 2], [0, 2, 3], [1, 2, 0]])
    assert not cert.valid
    assert has_problem(cert, "triangles 0, 2 are duplicates")
    assert has_problem(cert, "used twice in the same direction")


def test_hole_covered():
    reg, pts, tris = square_with_hole()
    cert = verify(reg, pts, np.vstack([tris, [[4, 5, 6], [4, 6, 7]]]))
    assert not cert.valid
    assert has_problem(cert, "hole 0 vertex", "not on the mesh boundary")
    assert has_problem(cert, "mesh area 9.0 differs from region area 8.0")


def test_missing_point_hole():
    reg, _, _ = square_with_point_hole()
    pts = reg.outer
    cert = verify(reg, pts, [[0, 1, 2], [0, 2, 3]])
    assert not cert.valid
    assert has_problem(cert, "point hole 0 (1.0, 1.0) is not a mesh point")


def test_point_hole_on_boundary():
    reg = region([[0, 0], [2, 0], [2, 2], [0, 2]], points=[[1, 0]])
    pts = [[0, 0], [2, 0], [2, 2], [0, 2], [1, 0]]
    cert = verify(reg, pts, [[0, 4, 3], [4, 1, 2], [4, 2, 3]])
    assert not cert.valid
    assert has_problem(cert, "point hole 0", "on the mesh boundary")


def test_duplicate_points():
    pts = SQUARE + [[1.0, 1.0]]
    cert = verify(region(SQUARE), pts, [[0, 1, 2], [0, 4, 3]])
    assert not cert.valid
    assert has_problem(cert, "points 2 and 4 are equal")


def test_negative_zero_is_zero():
    pts = np.array(SQUARE)
    pts[0] = [-0.0, -0.0]
    assert verify(region(SQUARE), pts, SQUARE_TRIS).valid


@pytest.mark.parametrize(
    "points, triangles",
    [
        (SQUARE, [[0, 1, 4]]),
        (SQUARE, [[0, 1, -1]]),
        (SQUARE, np.zeros((0, 3), dtype=int)),
        (SQUARE, [[0.0, 1.0, 2.0]]),
        (SQUARE, [[0, 1]]),
        ([[0, 0], [1, 0], [np.nan, 1]], [[0, 1, 2]]),
    ],
)
def test_malformed_mesh_raises(points, triangles):
    with pytest.raises(InvalidMeshError):
        verify(region(SQUARE), points, triangles)


def test_out_of_range_names_the_triangle():
    with pytest.raises(InvalidMeshError, match=r"triangle 1 = \[0, 2, 7\]"):
        verify(region(SQUARE), SQUARE, [[0, 1, 2], [0, 2, 7]])


def test_many_problems_are_capped():
    reg, pts, tris = grid(30, 30)
    cert = verify(reg, pts, tris[:, ::-1])
    assert not cert.valid
    assert cert.problem_count > 1800 and len(cert.problems) <= 20
    assert has_problem(cert, "more clockwise triangles")


# --------------------------------------------------------------------------
# properties
# --------------------------------------------------------------------------


@st.composite
def convex_triangulations(draw):
    from scipy.spatial import ConvexHull, Delaunay

    n = draw(st.integers(4, 30))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    scale = draw(st.sampled_from([1.0, 1e-3, 1e6]))
    offset = draw(st.sampled_from([0.0, 10.0, -1e4]))
    pts = (rng.random((n, 2)) - 0.5) * scale + offset
    tri = Delaunay(pts)
    assume(len(tri.coplanar) == 0)
    simplices = tri.simplices.copy()
    o = orient2d(pts[simplices[:, 0]], pts[simplices[:, 1]], pts[simplices[:, 2]])
    assume(bool((o != 0).all()))
    simplices[o < 0] = simplices[o < 0][:, ::-1]
    hull = ConvexHull(pts).vertices  # counter-clockwise in 2-D
    return region(pts[hull]), pts, simplices


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(convex_triangulations(), st.data())
def test_random_convex_triangulation_is_valid_and_needs_every_triangle(mesh, data):
    reg, pts, tris = mesh
    cert = verify(reg, pts, tris)
    assert cert.valid, cert.problems
    assert cert.area_exact_equal
    drop = data.draw(st.integers(0, len(tris) - 1))
    assert not verify(reg, pts, np.delete(tris, drop, axis=0)).valid


def test_rings_given_in_the_other_orientation_are_reoriented():
    reg, pts, tris = square_with_hole()
    flipped = region(reg.outer[::-1], [h[::-1] for h in reg.holes])
    cert = verify(flipped, pts, tris)
    assert cert.valid, cert.problems
    assert cert.area_region == 8.0
