"""The bucketed side queries of stage 1b equal the full scans they replace.

:class:`nonobtuse.packing.holes.SideIndex` answers the first-hit and distance
queries of hole connection from the sides near the query only; the packing's
output stays bit-identical only if every answer is exactly the scan's (same
side, same floats, ties to the lowest row).  These tests build random pools of
segments and arcs (full circles among them, duplicated sides for ties, long
sides spread over many cells), replace sides as hole connection does, and
compare each query with the scan of every side.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapes
from scipy.spatial import cKDTree

from nonobtuse.errors import ConstructionError
from nonobtuse.packing.arcpolygon import Side
from nonobtuse.packing.holes import SideIndex, SidePool, first_hit, side_boxes
from nonobtuse.packing.pack import _nearest_blocker


def _random_sides(rng, disks, normals, count):
    """Random sides in the unit square: short and long segments, arcs, full circles."""
    sides = []
    for _ in range(count):
        kind = rng.random()
        if kind < 0.5:
            a = rng.random(2)
            length = 0.9 if rng.random() < 0.05 else rng.uniform(0.005, 0.1)
            ang = rng.uniform(0, 2 * math.pi)
            b = a + length * np.array([math.cos(ang), math.sin(ang)])
            # some axis-parallel ones: exact ties in distances and radii
            if rng.random() < 0.2:
                b = np.array([a[0], b[1]]) if rng.random() < 0.5 else np.array([b[0], a[1]])
            d = (b - a) / np.hypot(*(b - a))
            normals.append((-d[1], d[0]))
            sides.append(Side(None, len(normals) - 1, tuple(a), tuple(b)))
        else:
            c = rng.random(2)
            rho = 0.4 if rng.random() < 0.05 else rng.uniform(0.002, 0.05)
            disks.append((c[0], c[1], rho))
            a0 = rng.uniform(0, 2 * math.pi)
            sweep = 2 * math.pi if kind > 0.9 else rng.uniform(0.01, 2 * math.pi - 0.01)
            s = c + rho * np.array([math.cos(a0), math.sin(a0)])
            e = (
                s
                if sweep == 2 * math.pi
                else c + rho * np.array([math.cos(a0 - sweep), math.sin(a0 - sweep)])
            )
            sides.append(Side(len(disks) - 1, -1, tuple(s), tuple(e), sweep))
        if rng.random() < 0.1:
            sides.append(sides[-1])  # a duplicate: a tie, to the lower row
    return sides


def _pools(seed, count=150, replacements=60, cell=0.03):
    """The same random pool with and without an index, after random replacements."""
    rng = np.random.default_rng(seed)
    disks: list = []
    normals: list = []
    first = _random_sides(rng, disks, normals, count)
    chains = [
        _random_sides(rng, disks, normals, int(rng.integers(1, 4))) for _ in range(replacements)
    ]
    d, nrm = np.array(disks).reshape(-1, 3), np.array(normals).reshape(-1, 2)
    plain = SidePool(first, d, nrm)
    indexed = SidePool(first, d, nrm, SideIndex(cell, 1e-9))
    for chain in chains:
        j = int(rng.choice(np.flatnonzero(plain.active)))
        plain.replace(j, chain)
        indexed.replace(j, chain)
    return rng, plain, indexed


def _hit(query, *args):
    try:
        return query(*args)
    except ConstructionError as err:
        return str(err)


@pytest.mark.parametrize("seed", range(6))
def test_first_hit_equals_the_scan(seed):
    rng, plain, indexed = _pools(seed)
    arr = plain.arrays()
    hits = 0
    for _ in range(150):
        p = tuple(rng.random(2).tolist())
        ang = rng.uniform(0, 2 * math.pi)
        n = (math.cos(ang), math.sin(ang))
        want = _hit(first_hit, arr, p, n, plain.active)
        got = _hit(indexed.first_hit, p, n)
        assert got == want
        hits += not isinstance(want, str)
    assert hits > 10  # the comparison is not only of errors


@pytest.mark.parametrize("seed", range(6))
def test_distances_equal_the_scan(seed):
    rng, plain, indexed = _pools(seed + 10)
    arr = plain.arrays()
    inside = 0
    for trial in range(200):
        x = rng.random(2)
        if trial % 10 == 0:  # in an arc's disk: negative distances
            k = int(rng.integers(len(plain.disks)))
            x = plain.disks[k, :2] + 0.5 * plain.disks[k, 2] * rng.uniform(-1, 1, 2)
        full = np.where(plain.active, arr.distances(x), np.inf)
        rows, d, reach = indexed.nearest(x)
        inside += len(rows) == len(arr)
        # the same floats, and the nearest side (lowest row on ties) among them
        assert np.array_equal(d, full[rows])
        assert d.min() == full.min()
        assert rows[np.argmin(d)] == np.argmin(full)
        for r in (0.5 * reach, reach, 0.01, 0.2):
            rows, d = indexed.near(x, r)
            assert np.array_equal(d, full[rows])
            assert set(np.flatnonzero(full <= r)) <= set(rows.tolist())
            assert np.all(np.diff(rows) > 0)
    assert inside > 0  # the fallback for a point in a disk ran


def test_index_forgets_replaced_sides():
    _, plain, indexed = _pools(99)
    live = set(indexed.index.sides.box)
    assert live == set(np.flatnonzero(plain.active).tolist())


def test_side_boxes_hold_their_sides():
    rng, plain, _ = _pools(5, count=300, replacements=0)
    arr = plain.arrays()
    boxes = np.array(side_boxes(arr, np.arange(len(arr))))
    frac = rng.random((len(arr), 50))
    for k in range(50):
        pts = arr.point_at(np.arange(len(arr)), frac[:, k])
        tol = 1e-12
        assert np.all(pts >= boxes[:, :2] - tol) and np.all(pts <= boxes[:, 2:] + tol)
    # arcs reach their circles' extreme points: a box is not the ends' box
    arc = arr.is_arc
    ends = np.maximum(arr.start, arr.end)[:, 0]
    assert np.any(boxes[arc, 2] > ends[arc] + 1e-3)


@pytest.mark.parametrize("seed", range(4))
def test_nearest_blocker_equals_the_ball_query(seed):
    rng = np.random.default_rng(seed)
    pts = rng.random((400, 2))
    pts[1::7] = pts[::7][: len(pts[1::7])]  # duplicates: ties in distance
    tree = cKDTree(pts)
    pending = rng.random(len(pts)) < 0.5
    for _ in range(300):
        q = int(rng.integers(len(pts)))
        x = (float(pts[q][0]), float(pts[q][1]))
        reach = float(rng.choice([rng.uniform(0, 0.2), math.dist(pts[rng.integers(len(pts))], x)]))
        near = [u for u in tree.query_ball_point(x, reach) if pending[u] and u != q]
        want = min(sorted(near), key=lambda u: math.dist(pts[u], x)) if near else None
        assert _nearest_blocker(tree, pts, pending, x, q, reach) == want


def test_a_region_without_holes_builds_no_side_index(monkeypatch):
    import importlib

    packmod = importlib.import_module("nonobtuse.packing.pack")
    region = shapes.star(4, 60)
    expected = packmod.pack(region)

    def refuse(*args, **kwargs):
        raise AssertionError("a side index for a region with nothing to join")

    monkeypatch.setattr(packmod, "SidePool", refuse)
    got = packmod.pack(region)
    assert got.regions == expected.regions
    assert got.disks.tobytes() == expected.disks.tobytes()
    with pytest.raises(AssertionError, match="nothing to join"):
        packmod.pack(shapes.one_hole())
