"""The fast paths of stage 2 decide exactly as the plain formulas they replace.

* :func:`common.good` and :func:`common.nonobtuse_at` skip ``atan2`` for
  clearly acute or clearly right angles: checked against the formulas on
  random, near-right (on both sides of the rounding slack, near the origin
  and far from it), degenerate and non-finite triangles;
* :func:`common.has_sliver` is ``max(rounding_slack(t) for t in ...) > limit``;
* :func:`assemble.first_seen` numbers points as a dict of coordinates would,
  also when the hash collides and with -0.0;
* :func:`assemble.assemble` gives what a region-by-region dict merge gives,
  and the same events.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import nonobtuse
from nonobtuse.errors import ConstructionError
from nonobtuse.frames.events import ListRecorder, RegionClassified, RegionTriangulated
from nonobtuse.triangulation.assemble import (
    _representatives,
    first_seen,
    triangulate_region,
)
from nonobtuse.triangulation.assemble import assemble as assemble_mesh
from nonobtuse.triangulation.common import (
    ANGLE_SLACK,
    HALF_PI,
    angle_at,
    good,
    has_sliver,
    max_angle,
    nonobtuse_at,
    orient,
    rounding_slack,
)


def good_reference(triangles):
    """:func:`common.good` as it was: the formulas, triangle by triangle."""
    for t in triangles:
        a, b, c = t
        scale = max(abs(b[0] - a[0]), abs(b[1] - a[1]), abs(c[0] - a[0]), abs(c[1] - a[1]))
        if not orient(a, b, c) > 1e-13 * scale * scale:
            return False
        if max_angle(t) > HALF_PI + rounding_slack(t):
            return False
    return True


def as_triangle(row):
    ax, ay, bx, by, cx, cy = (float(v) for v in row)
    return ((ax, ay), (bx, by), (cx, cy))


def near_right(rng, m):
    """m triangles right-angled at a random corner up to a tiny turn, at many scales."""
    legs = 10.0 ** rng.uniform(-6, 3, (m, 2))
    turn = rng.uniform(0, 2 * np.pi, m)
    # the turn of the second leg away from 90 degrees: log-uniform, both signs
    eps = np.sign(rng.uniform(-1, 1, m)) * 10.0 ** rng.uniform(-17, -6, m)
    eps[rng.random(m) < 0.05] = 0.0
    far = 10.0 ** rng.uniform(-3, 7, m)
    origin = far[:, None] * rng.uniform(-1, 1, (m, 2))
    corner = origin
    u = np.stack([np.cos(turn), np.sin(turn)], 1) * legs[:, :1]
    w = turn + HALF_PI + eps
    v = np.stack([np.cos(w), np.sin(w)], 1) * legs[:, 1:]
    p, q = corner + u, corner + v
    rows = []
    for i in range(m):
        pts = [tuple(corner[i]), tuple(p[i]), tuple(q[i])]
        k = i % 3  # the right angle at a, b or c
        pts = pts[k:] + pts[:k]
        rows.append(tuple((float(x), float(y)) for x, y in pts))
    return rows


SPECIAL = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1e-310, 1e300, -1e300, 1e160, math.inf]
SPECIAL += [-math.inf, math.nan]


def special_triangles(rng, m):
    vals = np.array(SPECIAL)
    rows = rng.uniform(-1, 1, (m, 6))
    mask = rng.random((m, 6)) < 0.3
    rows[mask] = vals[rng.integers(0, len(vals), mask.sum())]
    return [as_triangle(r) for r in rows]


def triangle_cases(seed=0):
    rng = np.random.default_rng(seed)
    cases = [as_triangle(r) for r in rng.uniform(-1, 1, (3000, 6))]
    cases += near_right(rng, 20000)
    cases += special_triangles(rng, 3000)
    # degenerate: collinear and repeated corners
    for r in rng.uniform(-1, 1, (500, 4)):
        a, b = (r[0], r[1]), (r[2], r[3])
        cases.append((a, b, (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))))
        cases.append((a, a, b))
    # counter-clockwise copies of the clockwise ones, so more reach the angle test
    cases += [(t[0], t[2], t[1]) for t in cases if orient(*t) < 0]
    return cases


def test_good_is_the_formula():
    cases = triangle_cases()
    for t in cases:
        assert good([t]) == good_reference([t]), t
    # several triangles: the first failure decides, as before
    for i in range(0, len(cases) - 3, 3):
        assert good(cases[i : i + 3]) == good_reference(cases[i : i + 3])
    # the near-right ones cover both answers and the slow path
    answers = {good([t]) for t in near_right(np.random.default_rng(1), 5000)}
    assert answers == {True, False}


def test_nonobtuse_at_is_the_formula():
    for a, b, c in triangle_cases(1):
        for p, q, r in ((a, b, c), (b, c, a), (c, a, b)):
            assert nonobtuse_at(p, q, r) == (angle_at(p, q, r) <= HALF_PI + ANGLE_SLACK)


def test_has_sliver_is_the_formula():
    tris = [t for t in triangle_cases(2) if good_reference([t])]
    rng = np.random.default_rng(3)
    for limit in (1e-11, 1e-9):
        for _ in range(2000):
            pick = [tris[i] for i in rng.integers(0, len(tris), rng.integers(1, 12))]
            assert has_sliver(pick, limit) == (max(rounding_slack(t) for t in pick) > limit)


def first_seen_reference(xy):
    index: dict[tuple[float, float], int] = {}
    first, ids = [], []
    for i, (x, y) in enumerate(xy.tolist()):
        k = index.setdefault((x, y), len(index))
        if k == len(first):
            first.append(i)
        ids.append(k)
    return np.array(first, dtype=np.int64), np.array(ids, dtype=np.int64)


@pytest.mark.parametrize("n", [0, 1, 2, 17, 5000])
def test_first_seen_is_a_dict(n):
    rng = np.random.default_rng(n)
    base = rng.integers(-3, 4, (max(n // 4, 1), 2)).astype(float) / 2
    xy = base[rng.integers(0, len(base), n)]
    xy[rng.random(xy.shape) < 0.2] *= -1  # -0.0 where there were zeros
    first, ids = first_seen(xy)
    ref_first, ref_ids = first_seen_reference(xy)
    assert np.array_equal(first, ref_first) and np.array_equal(ids, ref_ids)
    assert ids.dtype == np.int64 and (xy[first][ids] == xy).all()


def test_first_seen_hash_collisions():
    rng = np.random.default_rng(7)
    xy = rng.integers(0, 50, (4000, 2)).astype(float)
    bits = (xy + 0.0).view(np.uint64)
    for h in (bits[:, 0] & np.uint64(7), np.zeros(len(xy), np.uint64)):
        rep = _representatives(bits[:, 0], bits[:, 1], h)
        _, ref_ids = first_seen_reference(xy)
        ref_first = first_seen_reference(xy)[0]
        assert np.array_equal(rep, ref_first[ref_ids])


def assemble_reference(packing):
    """The region-by-region dict merge (the assembly before the batched one)."""
    index: dict[tuple[float, float], int] = {}
    points, triangles, kinds, made = [], [], [], []
    given = list(np.asarray(packing.vertices, float).reshape(-1, 2))
    given += list(np.asarray(packing.region.points, float).reshape(-1, 2))
    for p in given:
        key = (float(p[0]), float(p[1]))
        if key not in index:
            index[key] = len(points)
            points.append(key)
    for q, region in enumerate(packing.regions):
        done = packing.constructions.get(q)
        tris, name, _ = done if done is not None else triangulate_region(packing, region)
        first_new = len(points)
        ids = []
        for t in tris:
            tri = []
            for p in t:
                key = (float(p[0]), float(p[1]))
                if key not in index:
                    index[key] = len(points)
                    points.append(key)
                tri.append(index[key])
            ids.append(tuple(tri))
        triangles += ids
        kinds += [name] * len(ids)
        made.append((tuple(ids), tuple(points[first_new:])))
    return np.array(points).reshape(-1, 2), np.array(triangles).reshape(-1, 3), kinds, made


def test_assemble_is_the_dict_merge():
    region = nonobtuse.Region(
        [(0, 0), (6, 0), (6, 1), (3, 1), (3, 4), (0, 4)],
        holes=[[(1, 2), (2, 2), (2, 3)]],
        points=[(1, 0.5), (4.5, 0.5)],
    )
    packing = nonobtuse.pack(region)
    points, triangles, kinds, made = assemble_reference(packing)
    rec = ListRecorder()
    out = assemble_mesh(packing, recorder=rec)
    assert out[0].tobytes() == points.tobytes() and out[1].tobytes() == triangles.tobytes()
    assert out[1].dtype == np.int64 and list(out[2]) == kinds
    events = [(e.triangles, e.new_points) for e in rec.events if isinstance(e, RegionTriangulated)]
    assert events == made
    plain = assemble_mesh(packing)
    assert all(np.array_equal(x, y) for x, y in zip(out, plain, strict=True))


def test_assemble_failure_keeps_the_events_before_it():
    packing = nonobtuse.pack([(0, 0), (5, 0), (5, 1), (2, 1), (2, 3), (0, 3)])
    q = len(packing.regions) // 2
    broken = dataclasses.replace(
        packing, constructions={**packing.constructions, q: (None, "", ())}
    )
    rec = ListRecorder()
    with pytest.raises(ConstructionError, match=f"remainder region {q} "):
        assemble_mesh(broken, recorder=rec)
    full = ListRecorder()
    assemble_mesh(packing, recorder=full)
    # everything up to and including region q's classification, nothing after
    cut = next(
        i for i, e in enumerate(full.events) if isinstance(e, RegionClassified) and e.region == q
    )
    assert rec.events == full.events[: cut + 1]
    with pytest.raises(ConstructionError):
        assemble_mesh(broken)
