"""End to end: every mesh is a verified, nonobtuse, linear-size triangulation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from shapes import SHAPES, cgshop_instances, regions

import nonobtuse

#: worst angle excess allowed for well-scaled inputs (radians)
ANGLE_TOL = 1e-10


def angle_bound(region, mesh):
    """The excess rounding alone can cause: ulp of the coordinates over the shortest edge.

    Far from the origin (coordinates 1e6, triangles of size 1e-3) a double has
    no more digits than this, so no floating-point construction can do better.
    """
    p = mesh.points[mesh.triangles]
    shortest = min(np.hypot(*(p[:, i] - p[:, (i + 1) % 3]).T).min() for i in range(3))
    return max(ANGLE_TOL, 64 * np.spacing(np.abs(mesh.points).max()) / shortest)


def check(region, per_vertex=50.0):
    mesh = nonobtuse.triangulate(region)
    cert = mesh.verify()
    assert cert.valid, cert.summary()
    assert cert.ok(angle_tol=angle_bound(region, mesh)), cert.summary()
    n = region.n_vertices + len(region.points)
    assert mesh.n_triangles <= per_vertex * n
    assert mesh.triangles.dtype == np.int64 and mesh.points.dtype == np.float64
    assert len(mesh.kinds) == mesh.n_triangles
    # every input vertex and point hole is a vertex with the very same coordinates
    assert np.array_equal(mesh.points[: region.n_vertices], np.vstack(region.rings))
    return mesh, cert


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_named_shapes(name):
    region = SHAPES[name]()
    mesh, cert = check(region)
    if name not in ("offset_1e6",):
        assert cert.max_angle_excess <= ANGLE_TOL


@pytest.mark.parametrize(
    "uid, region", list(cgshop_instances()), ids=lambda v: v if isinstance(v, str) else ""
)
def test_cgshop_instances(uid, region):
    # issue 3 asks for 40 triangles per vertex at most and a median of 15; stage 2
    # builds about 21 in the median (29 at most), the collapse pass leaves 6.75
    # in the median and 11.1 at most, so every instance stays under 15
    mesh, cert = check(region, per_vertex=15.0)
    assert cert.max_angle_excess <= ANGLE_TOL


def test_square_is_exactly_right():
    mesh = nonobtuse.triangulate([(0, 0), (1, 0), (1, 1), (0, 1)])
    cert = mesh.verify()
    assert cert.valid and cert.obtuse_count == 0 and cert.max_angle == math.pi / 2


def test_multipolygon_is_merged():
    from shapely.geometry import MultiPolygon, Polygon

    mp = MultiPolygon(
        [Polygon([(0, 0), (1, 0), (1, 1), (0, 1)]), Polygon([(2, 0), (3, 0), (2.5, 1)])]
    )
    mesh = nonobtuse.triangulate(mp)
    assert isinstance(mesh.region, list) and len(mesh.region) == 2
    cert = mesh.verify()
    assert cert.valid and cert.ok()


def test_multipolygon_passes_simplify_on():
    from shapely.geometry import MultiPolygon, Polygon

    mp = MultiPolygon(
        [Polygon([(0, 0), (3, 0), (3, 1), (0, 1)]), Polygon([(4, 0), (7, 0), (5.5, 2)])]
    )
    plain = nonobtuse.triangulate(mp, simplify=False)
    assert plain.assembled is None and plain.verify().ok(1e-10)
    simplified = nonobtuse.triangulate(mp)
    assert simplified.verify().ok(1e-10)
    assert simplified.n_triangles < plain.n_triangles


def test_collector_threshold_restored(monkeypatch):
    import gc

    import nonobtuse.api

    before = gc.get_threshold()
    assert nonobtuse.triangulate([(0, 0), (2, 0), (2, 1), (0, 1)]).verify().ok(1e-10)
    assert gc.get_threshold() == before

    def fail(*args, **kwargs):
        assert gc.get_threshold()[0] == nonobtuse.api.YOUNG_THRESHOLD
        raise RuntimeError("stage 1 failed")

    monkeypatch.setattr(nonobtuse.api, "pack", fail)
    with pytest.raises(RuntimeError, match="stage 1 failed"):
        nonobtuse.triangulate([(0, 0), (2, 0), (2, 1), (0, 1)])
    assert gc.get_threshold() == before


def test_deterministic():
    region = SHAPES["star_seed1"]()
    a, b = nonobtuse.triangulate(region), nonobtuse.triangulate(region)
    assert np.array_equal(a.points, b.points) and np.array_equal(a.triangles, b.triangles)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(regions())
def test_random_regions(region):
    check(region)
