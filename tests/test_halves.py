"""Collapse in two halves and along their seam (nonobtuse.triangulation.halves).

The split applies to meshes of SPLIT_MIN triangles or more (a 10^4-vertex
polygon's); here it is lowered so that the tests' small meshes are split
too.  Every mesh goes through the exact verifier (test_collapse.check_mesh).
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from hypothesis import HealthCheck, given, settings
from test_collapse import assembled_of, check_mesh

import nonobtuse
from nonobtuse import forked
from nonobtuse.triangulation import collapse as col
from nonobtuse.triangulation import halves


@pytest.fixture
def split_all(monkeypatch):
    """Every mesh of this test is split, and the first half runs in a child."""
    monkeypatch.setattr(halves, "SPLIT_MIN", 0)
    monkeypatch.setattr(forked, "_two_cores", lambda: True)


def bits(out):
    points, triangles, kinds = out
    return points.tobytes(), triangles.tobytes(), list(kinds)


@pytest.mark.parametrize("shape", list(shapes.MESH_PASS_SHAPES))
def test_halves_give_a_valid_mesh_near_the_whole_collapse(shape, split_all):
    region = shapes.MESH_PASS_SHAPES[shape]()
    given_mesh, protected = assembled_of(region)
    copies = [a.copy() for a in given_mesh] + [protected.copy()]
    after = halves.collapse_in_halves(*given_mesh, protected)
    check_mesh(region, given_mesh, after, protected)
    # the input is not touched
    for a, b in zip((*given_mesh, protected), copies, strict=True):
        assert np.array_equal(a, b)
    # on meshes this small the seam is a big part (0.71-1.12 of the whole's count)
    whole = col.collapse(*given_mesh, protected)
    assert len(after[1]) <= 1.2 * len(whole[1])
    assert len(after[1]) < 2 / 3 * len(given_mesh[1])


def test_on_a_bigger_mesh_the_seam_costs_next_to_nothing(split_all):
    region = shapes.star(1, 1000)
    given_mesh, protected = assembled_of(region)
    after = halves.collapse_in_halves(*given_mesh, protected)
    check_mesh(region, given_mesh, after, protected)
    whole = col.collapse(*given_mesh, protected)
    # 31 215 triangles: 12 236 after the halves, 12 254 after one collapse
    assert abs(len(after[1]) / len(whole[1]) - 1) <= 0.02


def test_the_halves_are_cut_where_the_centroids_median_is(split_all):
    region = shapes.comb()
    (points, triangles, _), _ = assembled_of(region)
    assert nonobtuse.verify(region, points, triangles).valid
    half = halves._halves(points, triangles)
    assert abs(int(half.sum()) - len(triangles) / 2) <= 0.5
    # the comb is wider than tall: the cut is along x
    x = points[triangles, 0].sum(axis=1)
    assert x[half == 0].max() <= x[half == 1].min()
    seam = halves._seam(triangles, half, len(points))
    for h in (0, 1):
        others = np.zeros(len(points), bool)
        others[triangles[half != h].ravel()] = True
        mine = np.unique(triangles[half == h])
        assert np.array_equal(mine[others[mine]], np.flatnonzero(seam))


def test_a_child_process_and_one_process_give_the_same_bits(split_all, monkeypatch):
    region = shapes.five_holes()
    given_mesh, protected = assembled_of(region)
    children, real_start = [], forked._start

    def start(job):
        children.append(real_start(job))
        return children[-1]

    monkeypatch.setattr(forked, "_start", start)
    two = halves.collapse_in_halves(*given_mesh, protected)
    assert len(children) == 1 and children[0].exitcode == 0
    check_mesh(region, given_mesh, two, protected)  # and the others are its bits
    monkeypatch.setattr(forked, "ENABLED", False)
    one = halves.collapse_in_halves(*given_mesh, protected)
    assert len(children) == 1
    assert bits(two) == bits(one)
    monkeypatch.setattr(forked, "ENABLED", True)
    monkeypatch.setattr(forked, "_two_cores", lambda: False)
    assert bits(halves.collapse_in_halves(*given_mesh, protected)) == bits(one)
    assert len(children) == 1


def test_small_meshes_are_collapsed_whole():
    region = shapes.five_holes()
    given_mesh, protected = assembled_of(region)
    assert len(given_mesh[1]) < halves.SPLIT_MIN
    after = halves.collapse_in_halves(*given_mesh, protected)
    assert bits(after) == bits(col.collapse(*given_mesh, protected))
    check_mesh(region, given_mesh, after, protected)


def test_the_seam_rounds_start_from_the_seam(split_all, monkeypatch):
    given_mesh, protected = assembled_of(shapes.five_holes())
    calls = []
    real = col.collapse_rounds

    def rounds(pts, tris, labels, fixed, dirty=None):
        calls.append((len(pts), None if dirty is None else dirty.copy(), fixed.copy()))
        return real(pts, tris, labels, fixed, dirty)

    monkeypatch.setattr(forked, "ENABLED", False)
    monkeypatch.setattr(col, "collapse_rounds", rounds)
    after = halves.collapse_in_halves(*given_mesh, protected)
    assert len(calls) == 3 and calls[0][1] is None and calls[1][1] is None
    n, dirty, fixed = calls[2]
    # the seam's Steiner points are free again, the input's vertices still fixed (on
    # a mesh this small the band around the seam is the whole mesh: nothing else is)
    k = int(protected.sum())
    assert fixed[:k].all() and not fixed[k:].any()
    assert dirty.any() and not (dirty & fixed).any()
    check_mesh(shapes.five_holes(), given_mesh, after, protected)


def test_the_seam_rounds_touch_only_the_band_around_the_seam(split_all, monkeypatch):
    region = shapes.star(1, 1000)
    given_mesh, protected = assembled_of(region)
    monkeypatch.setattr(forked, "ENABLED", False)
    joined = []
    real_seam_rounds = halves._seam_rounds

    def seam_rounds(pts, tris, labels, fixed, dirty):
        joined.append((pts.copy(), tris.copy(), dirty.copy()))
        return real_seam_rounds(pts, tris, labels, fixed, dirty)

    monkeypatch.setattr(halves, "_seam_rounds", seam_rounds)
    monkeypatch.setattr(halves, "SEAM_RINGS", 3)
    after = halves.collapse_in_halves(*given_mesh, protected)
    check_mesh(region, given_mesh, after, protected)
    pts, tris, dirty = joined[0]
    near = dirty.copy()
    for _ in range(3):
        band = near[tris].any(axis=1)
        near[tris[band].ravel()] = True
    assert 0 < band.sum() < len(tris) / 2
    # the triangles outside the band are in the result as they were (same corners)

    def corners(points, triangles):
        return {tuple(sorted(map(tuple, points[t].tolist()))) for t in triangles}

    assert corners(pts, tris[~band]) <= corners(after[0], after[1])
    # and the seam's rounds did move points in the band
    assert len(after[1]) < len(tris)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(shapes.regions(max_outer=12, max_holes=2))
def test_halves_on_random_regions(region):
    given_mesh, protected = assembled_of(region)
    saved = halves.SPLIT_MIN, forked.ENABLED
    halves.SPLIT_MIN, forked.ENABLED = 0, False
    try:
        after = halves.collapse_in_halves(*given_mesh, protected)
    finally:
        halves.SPLIT_MIN, forked.ENABLED = saved
    check_mesh(region, given_mesh, after, protected)
    assert len(after[1]) <= len(given_mesh[1])
