"""Stage 2's corner and three-sided regions in numpy batches, bit for bit the scalar code (issue 6).

:func:`.assemble.assemble` triangulates the regions stage 1 did not keep
(corner regions, three-sided ones) in batches per case and pattern of straight
sides (:func:`.assemble._small_regions_many`,
:func:`.three_sided.triangulate_three_sided_many`,
:func:`.corner.triangulate_corner_many`).  Checked here:

* on real packings, every batched result is the scalar one of
  :func:`.assemble.triangulate_region`: same construction, same doubles (bit
  patterns, -0.0 included) in the same order; the assembly with and without the
  batches is the same four arrays, and its mesh goes through
  :func:`nonobtuse.verify`;
* on built regions, the batch against :func:`.three_sided.triangulate_three_sided`
  and :func:`.corner.triangulate_corner`: three arcs around a nonobtuse, a
  right and an obtuse triangle of centres, a straight side on a slanted and
  on an axis-parallel edge, corner regions at a convex and a reflex vertex, and
  regions whose triangles are not :func:`.common.good` (the batch leaves them
  to the scalar code, which finds nothing either); every built mesh is verified.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
import shapes

import common  # isort: skip  (benchmarks/, put on the path by shapes)
import nonobtuse
from nonobtuse.geometry.constructions import point_on_segment
from nonobtuse.region import Region
from nonobtuse.triangulation.assemble import (
    _small_regions_many,
    assemble,
    first_seen,
    triangulate_region,
)
from nonobtuse.triangulation.common import Obj
from nonobtuse.triangulation.corner import triangulate_corner, triangulate_corner_many
from nonobtuse.triangulation.four_sided import augmented_polygon
from nonobtuse.triangulation.three_sided import (
    triangulate_three_sided,
    triangulate_three_sided_many,
)

# the module (the package's ``assemble`` is the function)
assemble_module = importlib.import_module("nonobtuse.triangulation.assemble")

SHAPES = {
    "simple": lambda: common.simple_polygon(1000, 0),
    "holes": lambda: common.holes_polygon(1000, 1),
    "comb": lambda: common.comb(300, 0),
    "star": lambda: common.star_polygon(1000, 1),
    "spiral": shapes.spiral,
}


pattern = shapes.bit_pattern


@pytest.fixture(scope="module", params=sorted(SHAPES))
def packing(request):
    return nonobtuse.pack(SHAPES[request.param]())


def test_batched_results_are_the_scalar_ones(packing):
    got = _small_regions_many(packing)
    small = [
        q
        for q, r in enumerate(packing.regions)
        if q not in packing.constructions and (r.holds_vertex or len(r.sides) == 3)
    ]
    # every shape has enough corner and three-sided regions for batches
    assert len(got) >= 0.9 * len(small)
    assert set(got) <= set(small)
    names = set()
    for q, (tris, name, extra) in got.items():
        want = triangulate_region(packing, packing.regions[q])
        assert (name, extra) == (want[1], tuple(want[2]))
        assert isinstance(tris, np.ndarray) and not tris.flags.writeable
        assert tris.dtype == np.float64 and tris.shape == (len(want[0]), 3, 2)
        assert pattern(tris) == pattern(want[0])
        names.add(name)
    assert "corner" in names and "three-sided straight" in names


def test_corner_regions_at_convex_and_reflex_vertices(packing):
    """Both kinds of corner region (3 sides: convex; 4 sides: reflex) are batched."""
    got = _small_regions_many(packing)
    sides = {len(packing.regions[q].sides) for q, r in got.items() if r[1] == "corner"}
    assert 3 in sides
    if packing.region is not None and any(
        len(r.sides) == 4 and r.holds_vertex for r in packing.regions
    ):
        assert 4 in sides


def test_assembly_is_the_same_without_batches(packing, monkeypatch):
    want = assemble(packing)
    cert = nonobtuse.verify(packing.region, want[0], want[1])
    assert cert.valid, cert
    monkeypatch.setattr(assemble_module, "_small_regions_many", lambda p, which=None: {})
    old = assemble(packing)
    assert want[0].tobytes() == old[0].tobytes()
    assert want[1].tobytes() == old[1].tobytes()
    assert list(want[2]) == list(old[2])
    assert want[3].tobytes() == old[3].tobytes()


# --------------------------------------------------------------------------
# Built regions
# --------------------------------------------------------------------------


def tangent_disks(o, r):
    """Centres (3, 2) of mutually tangent disks and their tangency points t_i
    (between disks i - 1 and i), as the packing places them."""
    o = np.asarray(o, dtype=np.float64)
    t = np.array([o[i - 1] + r[i - 1] / (r[i - 1] + r[i]) * (o[i] - o[i - 1]) for i in range(3)])
    return o, t


def rotated(points, angle, shift=(0.0, 0.0)):
    c, s = math.cos(angle), math.sin(angle)
    p = np.asarray(points, dtype=np.float64)
    return np.stack((c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1]), -1) + shift


def three_arcs(sides, angle=0.0, flip=False):
    """Three mutually tangent disks of centres a triangle with these side lengths."""
    a, b, c = sides  # |o1 o2|, |o0 o2|, |o0 o1|
    r0, r1, r2 = (b + c - a) / 2, (a + c - b) / 2, (a + b - c) / 2
    x = (b * b + c * c - a * a) / (2 * c)
    o = [(0.0, 0.0), (c, 0.0), (x, math.sqrt(b * b - x * x))]
    o = rotated(o, angle, (3.0, -1.0))
    if flip:  # clockwise: no construction is good
        o = o[::-1]
        r0, r2 = r2, r0
    return tangent_disks(o, [r0, r1, r2])


def straight(direction, r1, r2, start=(0.3, 0.7)):
    """A straight side t0 -> t1 along ``direction`` and two tangent disks over it.

    Returns (centres (3, 2), tangency points (3, 2), edge end points a, b).
    """
    u = np.array(direction, dtype=np.float64) / math.hypot(*direction)
    n = np.array((-u[1], u[0]))
    t0 = np.asarray(start, dtype=np.float64)
    t1 = t0 + 2 * math.sqrt(r1 * r2) * u
    o1, o2 = t1 + r1 * n, t0 + r2 * n
    t2 = o1 + r1 / (r1 + r2) * (o2 - o1)
    o = np.array([(0.0, 0.0), o1, o2])
    # the edge of P: from before t0 to after t1
    return o, np.array([t0, t1, t2]), t0 - u, t1 + 2 * u


def scalar_three(o, t, lines, ea, eb, radii=(1.0, 1.0, 1.0)):
    objs = [
        Obj(edge=i) if line else Obj(centre=tuple(o[i].tolist()), radius=radii[i])
        for i, line in enumerate(lines)
    ]
    ts = [tuple(p) for p in t.tolist()]

    def on_edge(e, p):
        return point_on_segment(ea[e], eb[e], p)

    return triangulate_three_sided(objs, ts, on_edge)


def batch_three(o, t, lines, ea, eb, copies=3):
    """The batch on ``copies`` equal rows (each row's result must be the same)."""
    rep = lambda x: np.repeat(np.asarray(x, dtype=np.float64)[None], copies, axis=0)  # noqa: E731
    res = triangulate_three_sided_many(lines, rep(o), rep(t), rep(ea), rep(eb))
    assert len(res) == copies
    assert all((r is None) == (res[0] is None) for r in res)
    if res[0] is not None:
        assert all(pattern(r[0]) == pattern(res[0][0]) and r[1] == res[0][1] for r in res)
    return res[0]


def verify_fan(ring, tris):
    """verify() of triangles tiling the polygon ``ring`` (Steiner points on its boundary)."""
    rows = np.asarray(tris, dtype=np.float64).reshape(-1, 2)
    given = np.asarray(ring, dtype=np.float64)
    first, ids = first_seen(np.concatenate((given, rows)))
    points = np.concatenate((given, rows))[first]
    cert = nonobtuse.verify(Region(outer=given), points, ids[len(given) :].reshape(-1, 3))
    assert cert.valid, cert


@pytest.mark.parametrize(
    ("sides", "angle", "name"),
    [
        ((5.0, 5.5, 6.0), 0.0, "three-arc contact"),  # acute triangle of centres
        ((5.0, 4.0, 3.0), 0.0, "three-arc contact"),  # right angle at o0, exactly
        ((5.0, 4.0, 3.0), 0.7, "three-arc contact"),  # right up to rounding
        ((9.0, 5.0, 5.0), 0.3, "three-arc incentre"),  # obtuse at o0
        ((11.0, 4.0, 8.0), 1.1, "three-arc incentre"),
    ],
)
def test_three_arcs(sides, angle, name):
    o, t = three_arcs(sides, angle)
    zero = np.zeros((3, 2))
    want = scalar_three(o, t, (False,) * 3, zero, zero)
    got = batch_three(o, t, (False,) * 3, zero, zero)
    assert want[1] == name and got is not None and got[1] == name
    assert pattern(got[0]) == pattern(want[0])
    verify_fan([t[0], o[0], t[1], o[1], t[2], o[2]], got[0])


@pytest.mark.parametrize(
    ("direction", "k"),
    [((1.0, 0.0), 0), ((0.0, 1.0), 1), ((3.0, 1.7), 2), ((-1.0, 2.3), 0)],
)
def test_straight_side(direction, k):
    """One straight side, on an axis-parallel or slanted edge, at each position k."""
    o, t, a, b = straight(direction, 1.0, 0.6)
    ring = [t[0], t[1], o[1], t[2], o[2]]
    # turn the region so that the straight side is side k
    turn = [(j - k) % 3 for j in range(3)]
    o, t = o[turn], t[turn]
    lines = tuple(j == k for j in range(3))
    ea = np.repeat(a[None], 3, axis=0)
    eb = np.repeat(b[None], 3, axis=0)
    want = scalar_three(o, t, lines, ea, eb)
    got = batch_three(o, t, lines, ea, eb)
    assert want[1] == "three-sided straight" and got is not None and got[1] == want[1]
    assert pattern(got[0]) == pattern(want[0])
    verify_fan(ring, got[0])


def test_not_good_is_left_to_the_scalar_code():
    """Clockwise regions: nothing is good, the batch gives None as the scalar code does."""
    o, t = three_arcs((5.0, 5.5, 6.0), flip=True)
    zero = np.zeros((3, 2))
    assert scalar_three(o, t, (False,) * 3, zero, zero) == (None, None)
    assert batch_three(o, t, (False,) * 3, zero, zero) is None
    o, t, a, b = straight((1.0, 0.2), 1.0, 0.6)
    o, t = o[[0, 2, 1]], t[[1, 0, 2]]  # reversed: clockwise
    ea, eb = np.repeat(a[None], 3, axis=0), np.repeat(b[None], 3, axis=0)
    lines = (True, False, False)
    assert scalar_three(o, t, lines, ea, eb) == (None, None)
    assert batch_three(o, t, lines, ea, eb) is None
    # two straight sides: no construction
    assert batch_three(o, t, (True, True, False), ea, eb) is None
    # a huge coordinate: left to the scalar code
    o, t = three_arcs((5.0, 5.5, 6.0))
    assert batch_three(o * 1e61, t * 1e61, (False,) * 3, zero, zero) is None


def test_mixed_rows_are_decided_row_by_row():
    """Contact, incentre and failing rows in one batch: each its scalar result."""
    cases = [
        three_arcs(s, a, f)
        for s, a, f in [
            ((5.0, 5.5, 6.0), 0.2, False),
            ((9.0, 5.0, 5.0), 0.3, False),
            ((5.0, 5.5, 6.0), 0.0, True),
            ((5.0, 4.0, 3.0), 0.7, False),
        ]
    ]
    o = np.array([c[0] for c in cases])
    t = np.array([c[1] for c in cases])
    zero = np.zeros((len(cases), 3, 2))
    res = triangulate_three_sided_many((False,) * 3, o, t, zero, zero)
    for i, r in enumerate(res):
        want = scalar_three(o[i], t[i], (False,) * 3, zero[i], zero[i])
        if want[0] is None:
            assert r is None
        else:
            assert r[1] == want[1] and pattern(r[0]) == pattern(want[0])
    assert [None if r is None else r[1] for r in res] == [
        "three-arc contact",
        "three-arc incentre",
        None,
        "three-arc contact",
    ]


def corner_case(reflex):
    """A corner region: (lines, centres, tangency points, R+ ring)."""
    if not reflex:
        # square corner at v, one disk tangent to both edges
        v, o, r = np.array([0.5, -0.25]), np.array([1.5, 0.75]), 1.0
        t_out, t_in = v + (r, 0.0), v + (0.0, r)
        lines = (True, False, True)
        centres = np.array([(0.0, 0.0), o, (0.0, 0.0)])
        ts = np.array([v, t_out, t_in])
        return lines, centres, ts, [v, t_out, o, t_in]
    # a reflex vertex of 270 degrees, two equal disks tangent at the bisector
    r = 1.0
    a = r * (math.sqrt(2.0) - 1.0)
    v = np.array([0.0, 0.0])
    o2, o1 = np.array([a, r]), np.array([-r, -a])
    t_out, t_in, t_mid = np.array([a, 0.0]), np.array([0.0, -a]), 0.5 * (o1 + o2)
    lines = (True, False, False, True)
    centres = np.array([(0.0, 0.0), o2, o1, (0.0, 0.0)])
    ts = np.array([v, t_out, t_mid, t_in])
    return lines, centres, ts, [v, t_out, o2, t_mid, o1, t_in]


@pytest.mark.parametrize("reflex", [False, True])
def test_corner_regions(reflex):
    lines, centres, ts, ring = corner_case(reflex)
    objs = [
        Obj(edge=i) if line else Obj(centre=tuple(centres[i].tolist()), radius=1.0)
        for i, line in enumerate(lines)
    ]
    want = triangulate_corner(augmented_polygon(objs, [tuple(p) for p in ts.tolist()]))
    got = triangulate_corner_many(lines, centres[None].repeat(2, 0), ts[None].repeat(2, 0))
    assert got.shape == (2, len(want), 3, 2) and not got.flags.writeable
    assert pattern(got[0]) == pattern(want) and pattern(got[1]) == pattern(want)
    # -0.0 is copied as it is
    ts = ts.copy()
    ts[0, 0] = -0.0
    got = triangulate_corner_many(lines, centres[None], ts[None])
    assert np.signbit(got[0, :, 0, 0]).all()
    verify_fan(ring, triangulate_corner_many(lines, centres[None], corner_case(reflex)[2][None])[0])
