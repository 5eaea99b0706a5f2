"""Each stage 2 construction on regions built for it (paper Section 4).

A region is built from circles (and lines) that are tangent in a cycle; its
augmented region R+ is then a simple polygon, and the construction's
triangles must tile exactly that polygon: we check it with the exact
certificate, using R+ itself as the region to cover.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import nonobtuse
from nonobtuse.geometry.constructions import CIRCLE, LINE, apollonius, pole, tangency_residuals
from nonobtuse.triangulation.common import Obj
from nonobtuse.triangulation.four_sided import augmented_polygon, triangulate_four_sided
from nonobtuse.triangulation.three_sided import triangulate_three_sided


def on_x_axis(edge, p):
    """Straight sides here lie on y = 0 (edge 0) or y = H (edge 1)."""
    return (float(p[0]), 0.0 if edge == 0 else TOP)


TOP = 2.0


def tangent_point(a: Obj, b: Obj):
    if a.is_line:
        return on_x_axis(a.edge, b.centre)
    if b.is_line:
        return on_x_axis(b.edge, a.centre)
    (x1, y1), (x2, y2) = a.centre, b.centre
    s = a.radius / (a.radius + b.radius)
    return (x1 + s * (x2 - x1), y1 + s * (y2 - y1))


def cycle(objs):
    """Tangency points t_i between consecutive objects (t_i between i-1 and i)."""
    return [tangent_point(objs[i - 1], objs[i]) for i in range(len(objs))]


def circle(x, y, r):
    return Obj(centre=(float(x), float(y)), radius=float(r))


def third_circle(c1: Obj, c2: Obj, r, upper=True):
    """The circle of radius r tangent to c1 and c2 (above or below their centre line)."""
    (x1, y1), (x2, y2) = c1.centre, c2.centre
    d = math.dist(c1.centre, c2.centre)
    a = ((c1.radius + r) ** 2 - (c2.radius + r) ** 2 + d * d) / (2 * d)
    h = math.sqrt((c1.radius + r) ** 2 - a * a)
    ux, uy = (x2 - x1) / d, (y2 - y1) / d
    s = 1 if upper else -1
    return circle(x1 + a * ux - s * h * uy, y1 + a * uy + s * h * ux, r)


BOTTOM = Obj(edge=0, normal=(0.0, 1.0))
TOP_LINE = Obj(edge=1, normal=(0.0, -1.0))


def certify(objs, ts, tris, tol=1e-12):
    """Exact certificate that the triangles tile R+ with no obtuse angle (to rounding)."""
    poly = augmented_polygon(objs, ts)
    index, points = {}, []
    for t in tris:
        for p in t:
            index.setdefault(p, len(index))
    points = np.array(list(index), dtype=float)
    triangles = np.array([[index[p] for p in t] for t in tris])
    cert = nonobtuse.verify(nonobtuse.Region(poly), points, triangles)
    assert cert.valid, cert.summary()
    assert cert.max_angle_excess <= tol, cert.summary()
    return cert


# -- Lemma 2: three-sided regions ------------------------------------------------


def three_arcs(r1, r2, r3):
    c1, c2 = circle(0, 0, r1), circle(r1 + r2, 0, r2)
    c3 = third_circle(c1, c2, r3, upper=True)
    objs = [c1, c2, c3]
    return objs, cycle(objs)


def test_three_arcs_nonobtuse_centres_use_the_contact_triangle():
    objs, ts = three_arcs(1.0, 1.2, 0.9)
    tris, name = triangulate_three_sided(objs, ts, on_x_axis)
    assert name == "three-arc contact" and len(tris) == 4
    certify(objs, ts, tris)


def test_three_arcs_obtuse_centres_use_the_incentre():
    objs, ts = three_arcs(1.0, 1.0, 0.05)  # tiny disk: the centre triangle is obtuse there
    tris, name = triangulate_three_sided(objs, ts, on_x_axis)
    assert name == "three-arc incentre" and len(tris) == 6
    certify(objs, ts, tris)
    from nonobtuse.mesh import triangle_angles

    pts = np.array([p for t in tris for p in t]).reshape(-1, 2)
    angles = triangle_angles(pts, np.arange(len(pts)).reshape(-1, 3))
    assert np.sum(np.abs(angles - math.pi / 2) < 1e-12) == 6  # six right triangles


def test_three_arcs_radius_ratio_1e6():
    objs, ts = three_arcs(1.0, 1.0, 1e-6)
    tris, _ = triangulate_three_sided(objs, ts, on_x_axis)
    certify(objs, ts, tris)


def test_three_sided_with_a_straight_side_cuts_at_the_midpoint():
    r1, r2 = 1.0, 0.3
    c1 = circle(0, r1, r1)
    c2 = circle(2 * math.sqrt(r1 * r2), r2, r2)
    objs = [BOTTOM, c2, c1]
    ts = cycle(objs)
    tris, name = triangulate_three_sided(objs, ts, on_x_axis)
    assert name == "three-sided straight" and len(tris) == 4
    # the safe Steiner point is the midpoint of the two tangency points on the line
    s = {p for t in tris for p in t} - set(augmented_polygon(objs, ts))
    assert s == {(math.sqrt(r1 * r2), 0.0)}
    certify(objs, ts, tris)


# -- Lemmas 3-7: four-sided regions ---------------------------------------------


def four_arcs(r1, r3, gap, r2, r4):
    """C1, C3 on the x axis with a gap; C2 above and C4 below, tangent to both."""
    c1, c3 = circle(0, 0, r1), circle(r1 + r3 + gap, 0, r3)
    c2 = third_circle(c1, c3, r2, upper=True)
    c4 = third_circle(c1, c3, r4, upper=False)
    objs = [c1, c4, c3, c2]  # counter-clockwise around the gap
    return objs, cycle(objs)


def test_lemma3_vertices_are_cocircular():
    objs, ts = four_arcs(1.0, 0.7, 0.6, 0.9, 1.3)
    from nonobtuse.geometry.constructions import circumcentre

    c = circumcentre(ts[0], ts[1], ts[2])
    assert math.dist(c, ts[3]) == pytest.approx(math.dist(c, ts[0]), rel=1e-12)


def test_four_sided_centred_region():
    objs, ts = four_arcs(1.0, 1.0, 0.5, 1.0, 1.0)
    tris, name, extra = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    assert name in ("four-sided kites", "four-sided power fan") and not extra
    assert 8 <= len(tris) <= 16
    certify(objs, ts, tris)


def test_kites_of_a_symmetric_region_split_in_two():
    # a symmetric region: the circle through the vertices is orthogonal to all four
    # disks, so each kite has right angles at its tangency points: 8 triangles
    objs, ts = four_arcs(1.0, 1.0, 2 * math.sqrt(2) - 2, 1.0, 1.0)
    tris, _, _ = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    assert len(tris) == 8
    certify(objs, ts, tris)


@pytest.mark.parametrize("r2, r4", [(0.16, 3.0), (3.0, 0.16), (0.2, 0.2), (5.0, 0.151)])
def test_four_sided_uncentred_both_sides(r2, r4):
    objs, ts = four_arcs(1.0, 0.8, 0.3, r2, r4)
    tris, name, extra = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    assert tris is not None
    certify(objs, ts, tris)


def test_four_sided_reflex_arc_gets_a_centring_disk():
    # C2 small and low between C1 and C3: its arc facing the region exceeds pi
    c1, c3 = circle(-1.2, 0, 1.0), circle(1.2, 0, 1.0)
    c2 = third_circle(c3, c1, 0.25, upper=False)  # below the line of centres
    c4 = third_circle(c1, c3, 3.0, upper=False)
    assert math.dist(c2.centre, c4.centre) > c2.radius + c4.radius
    objs = [c1, c4, c3, c2]
    ts = cycle(objs)
    tris, name, extra = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    assert tris is not None
    certify(objs, ts, tris)


def test_four_sided_with_a_straight_side():
    c1, c3 = circle(0, 1.0, 1.0), circle(3.0, 0.6, 0.6)
    c2 = third_circle(c3, c1, 0.8, upper=True)
    objs = [BOTTOM, c3, c2, c1]
    ts = cycle(objs)
    tris, name, _ = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    certify(objs, ts, tris)


def test_four_sided_strip_between_two_straight_sides():
    h = TOP / 2
    c1, c3 = circle(0, h, h), circle(10.0, h, h)
    objs = [BOTTOM, c3, TOP_LINE, c1]
    ts = cycle(objs)
    tris, _, _ = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    certify(objs, ts, tris)


def test_near_straight_huge_arc_behaves_like_a_line():
    big = circle(0.0, -1e6, 1e6)  # nearly the x axis
    c1 = circle(0.0, 1.0, 1.0)  # tangent to it at the origin
    c3 = max(
        (third_circle(big, c1, 0.6, upper=u) for u in (True, False)), key=lambda c: c.centre[0]
    )
    c2 = third_circle(c1, c3, 0.8, upper=True)
    objs = [big, c3, c2, c1]
    ts = cycle(objs)
    tris, name, _ = triangulate_four_sided(objs, ts, on_x_axis, on_x_axis)
    assert tris is not None
    # the huge disk's centre lies 1e6 away: its sector's right angles carry that
    # coordinate's rounding (ulp(1e6) / edge length)
    certify(objs, ts, tris, tol=1e-10)


# -- the geometry kernel ---------------------------------------------------------


def test_apollonius_polishes_to_full_precision():
    kinds = [CIRCLE, LINE, CIRCLE]
    a = [(0.0, 1.0), (0.0, 0.0), (3.0, 0.5)]
    b = [(1.0, 0.0), (0.0, 1.0), (0.5, 0.0)]
    x, y, r = apollonius(kinds, a, b, (1.5, 0.4, 0.4))
    res = tangency_residuals((x, y), r, kinds, a, b)
    assert np.max(np.abs(res)) <= 4e-16 * 4
    assert r > 0 and y > 0  # on the line's side, outside both circles


def test_pole_is_the_radical_centre():
    o, rho = (0.0, 0.0), 2.0
    t1, t2 = (2.0, 0.0), (0.0, 2.0)
    p = pole(o, rho, t1, t2)
    assert p == pytest.approx((2.0, 2.0))


def test_apollonius_many_agrees_with_apollonius():
    from nonobtuse.geometry.constructions import apollonius_many

    rng = np.random.default_rng(3)
    kinds = [CIRCLE, LINE, CIRCLE]
    a = [(0.0, 1.0), (0.0, 0.0), (3.0, 0.5)]
    b = [(1.0, 0.0), (0.0, 1.0), (0.5, 0.0)]
    guesses = np.array([(1.5, 0.4, 0.4)] + [(1.7, 0.7, 0.7)] * 3) + rng.uniform(-0.1, 0.1, (4, 3))
    # a last row with a parallel pair and no third side in reach: Newton cannot converge
    rows_a = [a] * 4 + [[(0.0, 0.0), (0.0, 2.0), (0.0, 4.0)]]
    rows_b = [b] * 4 + [[(0.0, 1.0), (0.0, -1.0), (0.0, 1.0)]]
    circle = np.array([[k == CIRCLE for k in kinds]] * 4 + [[False] * 3])
    sols, ok = apollonius_many(circle, rows_a, rows_b, np.vstack([guesses, [(5.0, 1.0, 1.0)]]))
    assert ok.tolist() == [True] * 4 + [False]
    for sol, g in zip(sols[:4], guesses, strict=True):
        want = apollonius(kinds, a, b, g)
        assert want is not None
        assert sol == pytest.approx(want, rel=1e-14, abs=1e-14)
        res = tangency_residuals(sol[:2], sol[2], kinds, a, b)
        assert np.max(np.abs(res)) <= 4e-16 * 8
