"""The Delaunay triangles of many samples from two halves (subdivide._delaunay_halves).

Compared with qhull's triangulation of all the samples: the same triangles on
points in general position, and on nearly cocircular samples (a polygon's
arcs) triangles that are Delaunay to within the cocircularity.  Every mesh
made from them goes through the exact verifier.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest
import shapes
from scipy.spatial import Delaunay, cKDTree

import nonobtuse
from nonobtuse.packing import subdivide as sub

packmod = importlib.import_module("nonobtuse.packing.pack")


@pytest.fixture
def tiled(monkeypatch):
    """The hull checks' answers (True: the halves' triangles were kept)."""
    answers = []
    real = sub._tiles_hull

    def spy(pts, tris, corners):
        answers.append(real(pts, tris, corners))
        return answers[-1]

    monkeypatch.setattr(sub, "_tiles_hull", spy)
    return answers


def triples(tris):
    return set(map(tuple, np.sort(tris, axis=1).tolist()))


def qhull(pts):
    return Delaunay(pts, qhull_options=sub.QHULL).simplices


def arcs_and_noise(seed, circles=400, per=40):
    """Samples on many small circles, jittered as the subdivision's are, and a few loose ones."""
    rng = np.random.default_rng(seed)
    centres = rng.random((circles, 2)) * [8.0, 3.0]
    radii = rng.uniform(0.01, 0.05, circles)
    t = np.linspace(0, 2 * np.pi, per, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t)], axis=1)
    pts = (centres[:, None, :] + radii[:, None, None] * ring[None]).reshape(-1, 2)
    pts += rng.normal(scale=sub.JITTER * 0.05, size=pts.shape)
    return np.vstack([pts, rng.random((2000, 2)) * [8.0, 3.0]])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_in_general_position_the_triangles_are_qhulls(seed, tiled):
    pts = np.random.default_rng(seed).random((20000, 2)) * [3.0, 1.0]
    mine = sub._delaunay_halves(pts)
    assert tiled == [True]
    assert len(triples(mine)) == len(mine)  # no triangle twice
    assert triples(mine) == triples(qhull(pts))


def test_near_cocircular_samples_give_delaunay_triangles_to_within_the_jitter(tiled):
    pts = arcs_and_noise(3)
    mine, whole = sub._delaunay_halves(pts), qhull(pts)
    assert tiled == [True]
    assert len(triples(mine)) == len(mine) == len(whole)
    centre, r = sub._circumcircles(pts[mine])
    nearest, _ = cKDTree(pts).query(centre, k=1)
    # no sample inside a circumcircle by more than a hair of its radius
    assert np.all(nearest >= r * (1 - 1e-5))
    # and most triangles are qhull's own (the rest: diagonals of cocircular quadruples)
    assert len(triples(mine) & triples(whole)) >= 0.95 * len(whole)


def test_one_thread_gives_the_same_triangles(monkeypatch):
    pts = arcs_and_noise(4)
    two = sub._delaunay_halves(pts)
    monkeypatch.setattr(sub, "THREADS", False)
    assert np.array_equal(sub._delaunay_halves(pts), two)


def test_triangles_that_do_not_tile_the_hull_give_way_to_qhulls(monkeypatch):
    pts = arcs_and_noise(6)
    monkeypatch.setattr(sub, "_tiles_hull", lambda pts, tris, corners: False)
    assert np.array_equal(sub._delaunay_halves(pts), qhull(pts))


def test_the_hull_check_sees_a_missing_triangle():
    pts = np.random.default_rng(7).random((3000, 2))
    tris = qhull(pts)
    hull = np.unique(Delaunay(pts).convex_hull)
    assert sub._tiles_hull(pts, tris, hull)
    assert not sub._tiles_hull(pts, tris[1:], hull)
    assert not sub._tiles_hull(pts, np.vstack([tris, tris[:1]]), hull)


def test_a_half_that_qhull_cannot_take_falls_back_to_the_whole():
    rng = np.random.default_rng(5)
    # the left half on one line: qhull fails on it alone, not on the whole
    left = np.column_stack([-rng.random(500) - 0.1, np.zeros(500)])
    right = rng.random((500, 2))
    pts = np.vstack([left, right])
    assert triples(sub._delaunay_halves(pts)) == triples(qhull(pts))


def test_a_big_first_round_is_triangulated_in_halves_and_the_mesh_verifies(monkeypatch):
    calls = []
    real = sub._delaunay_halves

    def spy(pts):
        calls.append(len(pts))
        return real(pts)

    monkeypatch.setattr(sub, "HALVES_MIN_SAMPLES", 2000)
    monkeypatch.setattr(sub, "_delaunay_halves", spy)
    region = shapes.star(2, 400)
    mesh = nonobtuse.triangulate(region)
    assert calls and min(calls) >= 2000
    cert = mesh.verify()
    assert cert.valid and cert.ok(1e-10), cert.summary()
    pk = mesh.packing
    assert all(r.n_sides <= 4 for r in pk.regions)
