"""Four-sided remainder regions (paper Lemmas 3-7).

Let the region's objects be C0..C3 in order (disks or straight sides of P),
with tangency points t_i between C_{i-1} and C_i.  Three constructions, each
giving only right or acute triangles when its hypotheses hold; we take the
valid one with the fewest triangles.

*Power fan* (the construction of Lemma 5, used here for every region).  Pick a
diagonal pair of finite disks, say C1 and C3, and call C0, C2 the ears.  The
radical centre p0 of C3, C0, C1 lies on the tangents at t0 and t1 (the
radical axes of tangent circles) and on the radical axis of C1 and C3, which
crosses the line o1 o3 perpendicularly at q.  When C0 is a disk, p0 is the
pole of the chord t0 t1; when C0 is a straight side, p0 is the midpoint of t0
t1 (equal tangent lengths), a safe Steiner point on P's boundary.  Joining p0
to R+'s vertices t0, (o0), t1, o1, q, o3 gives triangles right-angled at t0,
t1 and q, a valid fan exactly when p0 lies inside the triangle o0 o1 o3 (for
a line ear, inside the strip) on the right side of o1 o3; the same for p2.
Twelve right triangles; ten when the angles o1 p0 o3 and o1 p2 o3 are at most
90 degrees, for then q is not needed.  It needs no centre of a circle through
R's vertices, and fails only when p0 or p2 falls outside its triangle (a
reflex ear, or an uncentred configuration).

*Kites* (Lemma 4).  The vertices of R are cocircular (Lemma 3); when the
centre c of their circle lies inside R's hull and no arc is reflex, the kites
(o_i, t_i, c, t_{i+1}) tile R+.  A kite whose angle at its tangency points is
at most 90 degrees splits along o_i c into two triangles; one whose angles at
o_i and c are both at most 90 degrees splits along its chord; otherwise four
right triangles around the chord's midpoint.  A straight side's kite is the
isosceles triangle (t_i, t_{i+1}, c), split at its base midpoint (on P's
boundary) when its apex angle is obtuse.  Eight to sixteen triangles.

*Centring disk* (Lemmas 5-7).  When neither applies, add a disk C* tangent to
two opposite objects Ca, Cb, centred on their line of centres (for a straight
side: the perpendicular from the other centre).  C* may overlap the two other
disks, but their mutual chord separates the centres (Lemma 5); the two
four-sided pieces (Ca, Ca+1, Cb, C*) and (Cb, Cb+1, Ca, C*) are triangulated by
the power fan with the diagonal through C*, sharing the segment of the line of
centres (with o*, and C*'s tangency points on it).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..geometry.constructions import circumcentre, point_on_segment, pole, radical_foot
from .common import (
    ANGLE_SLACK,
    HALF_PI,
    Obj,
    fan,
    good,
    has_sliver,
    max_angle,
    midpoint,
    nonobtuse_at,
    rounding_slack,
)


def augmented_polygon(objs, ts):
    """R+ as a polygon: each tangency point followed by its side's disk centre."""
    out = []
    for o, t in zip(objs, ts, strict=True):
        out.append(t)
        if not o.is_line:
            out.append(o.centre)
    return out


def _ear_point(ob, t_a, t_b, on_edge, line=None):
    """Radical centre for an ear: its pole, or the midpoint on a straight ear.

    When a diagonal object is a straight side, the pole of an ear tangent to it
    lies on that side (the tangent there is the side itself): it is put on the
    edge exactly.
    """
    if ob.is_line:
        return on_edge(ob.edge, midpoint(t_a, t_b))
    p = pole(ob.centre, ob.radius, t_a, t_b)
    if p is not None and line is not None:
        p = on_edge(line.edge, p)
    return p


def power_fan(objs, ts, diagonal, on_edge, fewer_than=None):
    """The power fan with the diagonal through objects (diagonal, diagonal + 2).

    One diagonal object may be a straight side: then q is the foot of the
    other diagonal disk's centre on it (a safe Steiner point on P's boundary)
    and both ear points lie on that side.  With ``fewer_than``, fans of that
    many triangles or more are not checked (None): they cannot win.
    """
    k = (diagonal + 3) % 4  # rotate so that the diagonal objects sit at 1 and 3
    objs = objs[k:] + objs[:k]
    ts = ts[k:] + ts[:k]
    d1, d3 = objs[1], objs[3]
    if d1.is_line and d3.is_line:
        return None
    line = d1 if d1.is_line else d3 if d3.is_line else None
    if fewer_than is not None and _fan_size(objs[0], objs[2], d1, d3) >= fewer_than:
        return None
    p0 = _ear_point(objs[0], ts[0], ts[1], on_edge, line)
    p2 = _ear_point(objs[2], ts[2], ts[3], on_edge, line)
    if p0 is None or p2 is None:
        return None
    if line is None:
        q = radical_foot(d1.centre, d1.radius, d3.centre, d3.radius)
        if q is None:
            return None
    else:
        q = on_edge(line.edge, (d3 if d1.is_line else d1).centre)
    # the two halves of R+ cut by the diagonal, with q marked by None
    halves = []
    for ear, p, ta, tb, da, db in (
        (objs[0], p0, ts[0], ts[1], d1, d3),
        (objs[2], p2, ts[2], ts[3], d3, d1),
    ):
        poly = [ta] + ([] if ear.is_line else [ear.centre]) + [tb]
        poly += ([] if da.is_line else [da.centre]) + [None] + ([] if db.is_line else [db.centre])
        # the polygon edge that holds p: the straight ear, or the straight diagonal side
        if ear.is_line:
            skip = 0
        elif da.is_line:
            skip = poly.index(tb)
        elif db.is_line:
            skip = len(poly) - 1
        else:
            skip = None
        halves.append((p, poly, skip))
    o1, o3 = d1.centre, d3.centre
    merged = line is None and all(nonobtuse_at(o1, p, o3) for p in (p0, p2))
    for use_q in (False, True) if merged else (True,):
        tris = []
        for p, poly, skip in halves:
            i = poly.index(None)
            if use_q:
                ring = poly[:i] + [q] + poly[i + 1 :]
            else:
                ring = poly[:i] + poly[i + 1 :]
                skip = None if skip is None else (skip if skip < i else skip - 1)
            tris += fan(p, ring, skip)
        if fewer_than is not None and len(tris) >= fewer_than:
            continue
        if good(tris):
            return tris
    return None


def _fan_size(ear0, ear2, d1, d3):
    """The fewest triangles :func:`power_fan` can give for these objects.

    Each half's fan has a triangle per edge of its ring (ta, the ear's
    centre, tb, the diagonal centres, q when used) but the edge holding p when
    an object of the half is straight; q comes in when a diagonal object is
    straight (or p's angle over the diagonal is obtuse), adding one per half.
    """
    size = 2 if d1.is_line or d3.is_line else 0
    for ear in (ear0, ear2):
        objs = (ear, d1, d3)
        size += 5 - sum(o.is_line for o in objs) - any(o.is_line for o in objs)
    return size


def _circle_centre(ts):
    """Centre of the circle through the four tangency points (Lemma 3).

    Taken through the three of them that span the largest triangle (the first
    such, dropping t0, t1, t2 or t3 in turn), the best conditioned.
    """
    t0, t1, t2, t3 = ts
    best = area = None
    for a, b, c in ((t1, t2, t3), (t0, t2, t3), (t0, t1, t3), (t0, t1, t2)):
        s = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        if best is None or s > area:
            best, area = (a, b, c), s
    return circumcentre(*best)


def kites(objs, ts, on_edge, fewer_than=None):
    """Lemma 4's kites around the centre of the circle through R's vertices.

    With ``fewer_than``, kites of that many triangles or more are not checked (None).
    """
    # a straight side's kite is one triangle or two, a disk's two or four
    if fewer_than is not None and sum(1 if o.is_line else 2 for o in objs) >= fewer_than:
        return None
    c = _circle_centre(ts)
    if c is None:
        return None
    tris = []
    for i, ob in enumerate(objs):
        ta, tb = ts[i], ts[(i + 1) % 4]
        if ob.is_line:
            if nonobtuse_at(ta, c, tb):
                tris.append((ta, tb, c))
            else:
                m = on_edge(ob.edge, midpoint(ta, tb))
                tris += [(m, tb, c), (m, c, ta)]
            continue
        o = ob.centre
        if nonobtuse_at(o, ta, c) and nonobtuse_at(c, tb, o):
            tris += [(ta, o, c), (o, tb, c)]
        elif nonobtuse_at(ta, o, tb) and nonobtuse_at(tb, c, ta):
            tris += [(ta, o, tb), (ta, tb, c)]
        else:
            m = midpoint(ta, tb)
            tris += [(m, ta, o), (m, o, tb), (m, tb, c), (m, c, ta)]
    if fewer_than is not None and len(tris) >= fewer_than:
        return None
    return tris if good(tris) else None


def centring_disk(ca: Obj, cb: Obj):
    """C*: tangent to two disks, centred on their line of centres.

    Returns (centre, radius, tangency with ca, tangency with cb) or None.
    """
    oa, ra = ca.centre, ca.radius
    ob, rb = cb.centre, cb.radius
    assert oa is not None and ob is not None
    dx, dy = ob[0] - oa[0], ob[1] - oa[1]
    d = math.hypot(dx, dy)
    r = 0.5 * (d - ra - rb)
    if not r > 0:
        return None
    ux, uy = dx / d, dy / d
    c = (oa[0] + (ra + r) * ux, oa[1] + (ra + r) * uy)
    ta = (oa[0] + ra * ux, oa[1] + ra * uy)
    tb = (ob[0] - rb * ux, ob[1] - rb * uy)
    return c, r, ta, tb


def triangulate_four_sided(objs, ts, on_edge, line_point, *, allow_centring=True):
    """Best triangulation of a four-sided R+: (triangles, construction, extra disks)."""
    best = None
    cost = None
    for name, build, args in (
        ("four-sided power fan", power_fan, (objs, ts, 1, on_edge)),
        ("four-sided power fan", power_fan, (objs, ts, 0, on_edge)),
        ("four-sided kites", kites, (objs, ts, on_edge)),
    ):
        # against a best without slivers only a shorter candidate can win: longer
        # ones are not checked (the choice is the same)
        tris = build(*args, None if cost is None or cost[0] else cost[1])
        if tris is None:
            continue
        rank = _cost(tris)
        if cost is None or rank < cost:
            best, cost = (tris, name, ()), rank
    if best is not None or not allow_centring:
        return best if best is not None else (None, None, ())
    for a in (0, 1):
        b = a + 2
        cs = _centring(objs[a], objs[b], line_point)
        if cs is None:
            continue
        c, r, ta, tb = cs
        star = Obj(centre=c, radius=r)
        # piece 1: Ca (ta -> t_{a+1}), C_{a+1}, Cb (t_b -> tb), C* (tb -> ta)
        o1 = [objs[a], objs[a + 1], objs[b], star]
        t1 = [ta, ts[a + 1], ts[b], tb]
        # piece 2: Cb (tb -> t_{b+1}), C_{b+1}, Ca (t_a -> ta), C* (ta -> tb)
        o2 = [objs[b], objs[(b + 1) % 4], objs[a], star]
        t2 = [tb, ts[(b + 1) % 4], ts[a], ta]
        tr1 = triangulate_four_sided(o1, t1, on_edge, line_point, allow_centring=False)[0]
        tr2 = triangulate_four_sided(o2, t2, on_edge, line_point, allow_centring=False)[0]
        if tr1 is None or tr2 is None:
            continue
        tris = tr1 + tr2
        rank = _cost(tris)
        if cost is None or rank < cost:
            best, cost = (tris, "four-sided centring disk", ((c[0], c[1], r),)), rank
    return best if best is not None else (None, None, ())


def _cost(tris):
    """Rank of a candidate triangulation: slivers whose right angles rounding can
    tip over by more than 1e-11 rad last, then fewest triangles."""
    return (has_sliver(tris, 1e-11), len(tris))


def _centring(ca, cb, line_point):
    """C* for a pair of opposite objects (a straight side uses the perpendicular)."""
    if ca.is_line and cb.is_line:
        return None
    if ca.is_line or cb.is_line:
        line, disk, swap = (ca, cb, False) if ca.is_line else (cb, ca, True)
        o, rho = disk.centre, disk.radius
        foot = line_point(line.edge, o)
        dx, dy = foot[0] - o[0], foot[1] - o[1]
        h = math.hypot(dx, dy)
        r = 0.5 * (h - rho)
        if not r > 0:
            return None
        ux, uy = dx / h, dy / h
        c = (o[0] + (rho + r) * ux, o[1] + (rho + r) * uy)
        t_disk = (o[0] + rho * ux, o[1] + rho * uy)
        return (c, r, t_disk, foot) if swap else (c, r, foot, t_disk)
    return centring_disk(ca, cb)


# -- many four-sided regions at once ------------------------------------------
#
# The stage 2 check of stage 1's subdivision runs :func:`triangulate_four_sided`
# on every final four-sided region.  The functions below do the same for many
# regions at once, as numpy arrays, a batch per pattern of straight sides (so
# that the polygons and fans have the same shape in every row): the same
# operations in the same order on the same doubles (numpy's +, -, *, / and abs
# round as Python's, and nothing is fused), so every coordinate and every
# decision is bit for bit the scalar one.  Where the scalar code calls ``math``
# (``atan2`` in the slow branches of :func:`.common.nonobtuse_at` and
# :func:`.common.good`, ``math.dist`` in :func:`.common.has_sliver`, ``hypot``
# in :func:`_centring`), whose last bit numpy need not match, numpy's value
# decides only where it is far from the threshold (``_ANGLE_BAND``,
# ``_SLIVER_BAND``); the few entries near it go to the scalar functions
# themselves, and C* is made by the scalar :func:`_centring`.

#: has_sliver's answer is left to the scalar function when a slack is this
#: close to the limit (relative): np.hypot and math.dist may differ by an ulp
_SLIVER_BAND = 1e-9
#: an angle test is left to the scalar function when numpy's angle is this close
#: to the threshold (radians): numpy's atan2 and hypot may differ from math's
#: in the last bit or two, some 1e-16 here
_ANGLE_BAND = 1e-13
#: a batch costs some 4 ms of numpy calls whatever its size, then some 30 us a
#: region, where the scalar construction takes some 150 to 200 us: fewer
#: regions than this are triangulated one by one
BATCH_MIN = 24
#: regions with a coordinate or radius this large (or not finite) are left to
#: the scalar code: the products of the predicates could overflow
_HUGE = 1e60


def _as_points(a):
    """Rows of an (..., 2) array as tuples of Python floats (for the scalar functions)."""
    return [tuple(p) for p in np.asarray(a).reshape(-1, 2).tolist()]


def _as_triangles(tris):
    """Triangles (an array (T, 3, 2) or the scalar code's list) as a list of tuples of pairs.

    The same doubles: ``tolist`` gives each float64 as the Python float of equal value.
    """
    if not isinstance(tris, np.ndarray):
        return list(tris)
    return [(tuple(a), tuple(b), tuple(c)) for a, b, c in tris.tolist()]


def _triangle_array(tris):
    """The batched results' form of triangles: a read-only float64 array (T, 3, 2)."""
    out = np.array(tris, dtype=np.float64).reshape(-1, 3, 2)
    out.flags.writeable = False
    return out


def _nonobtuse_at_many(a, b, c, where):
    """:func:`.common.nonobtuse_at` for arrays of points (k, 2), at the rows ``where``.

    The shortcut is vectorised (the same operations); the rows it does not decide
    go to the scalar function.  Rows outside ``where`` are False.
    """
    with np.errstate(all="ignore"):
        ux, uy = a[:, 0] - b[:, 0], a[:, 1] - b[:, 1]
        vx, vy = c[:, 0] - b[:, 0], c[:, 1] - b[:, 1]
        x, y = ux * vx + uy * vy, np.abs(ux * vy - uy * vx)
        out = -x < 1e-13 * y
        # the slow branch, angle_at(a, b, c) <= HALF_PI + ANGLE_SLACK, with numpy's
        # atan2 of the very operands where it is far from the threshold
        off = np.arctan2(y, x) - (HALF_PI + ANGLE_SLACK)
    sure = np.abs(off) > _ANGLE_BAND
    out |= sure & (off < 0)
    out &= where
    rest = np.flatnonzero(where & ~out & ~sure)
    if len(rest):
        pa, pb, pc = _as_points(a[rest]), _as_points(b[rest]), _as_points(c[rest])
        out[rest] = [nonobtuse_at(*abc) for abc in zip(pa, pb, pc, strict=True)]
    return out


def _good_many(tris, where, valid=None):
    """:func:`.common.good` of each row of ``tris`` (k, T, 3, 2), at the rows ``where``.

    ``valid`` (k, T) marks the triangles a row has (all when None).  The tests
    of :func:`.common.good` are vectorised with its operations; a triangle that
    is neither acute nor right up to 1e-13 is decided by ``max_angle`` and
    ``rounding_slack`` themselves.  Rows outside ``where`` are False.
    """
    a, b, c = tris[:, :, 0], tris[:, :, 1], tris[:, :, 2]
    ax, ay, bx, by, cx, cy = a[..., 0], a[..., 1], b[..., 0], b[..., 1], c[..., 0], c[..., 1]
    with np.errstate(all="ignore"):
        abx, aby, acx, acy = bx - ax, by - ay, cx - ax, cy - ay
        scale = np.maximum(
            np.maximum(np.abs(abx), np.abs(aby)), np.maximum(np.abs(acx), np.abs(acy))
        )
        oriented = abx * acy - aby * acx > 1e-13 * scale * scale
        bcx, bcy = cx - bx, cy - by
        x_a = acx * abx + acy * aby
        minus_x_b = abx * bcx + aby * bcy
        x_c = bcx * acx + bcy * acy
        fine = (x_a > 0) & (minus_x_b < 0) & (x_c > 0)
        fine |= (
            ((x_a > 0) | (-x_a < 1e-13 * np.abs(acx * aby - acy * abx)))
            & ((minus_x_b < 0) | (minus_x_b < 1e-13 * np.abs(abx * bcy - aby * bcx)))
            & ((x_c > 0) | (-x_c < 1e-13 * np.abs(bcx * acy - bcy * acx)))
        )
    use = np.broadcast_to(where[:, None], oriented.shape)
    if valid is not None:
        use = use & valid
    slow = use & oriented & ~fine
    # the slow branch, max_angle(t) > HALF_PI + rounding_slack(t), with numpy's
    # atan2 and hypot where the answer is clear; the angles from the operands
    # angle_at forms, the slack as has_sliver forms it
    ok = oriented & fine
    sure = np.zeros_like(slow)
    if slow.any():
        i, j = np.nonzero(slow)
        t = tris[i, j]
        a, b, c = t[:, 0], t[:, 1], t[:, 2]
        with np.errstate(all="ignore"):
            worst = np.maximum(
                np.maximum(_angle_many(c, a, b), _angle_many(a, b, c)), _angle_many(b, c, a)
            )
            off = worst - (HALF_PI + _slack_many(t))
        clear = np.abs(off) > _ANGLE_BAND
        sure[i, j] = clear
        ok[i[clear], j[clear]] = off[clear] < 0
    rest = np.argwhere(slow & ~sure)
    if len(rest):
        corners = tris[rest[:, 0], rest[:, 1]].tolist()
        for (i, j), t in zip(rest.tolist(), corners, strict=True):
            tri = (tuple(t[0]), tuple(t[1]), tuple(t[2]))
            ok[i, j] = not max_angle(tri) > HALF_PI + rounding_slack(tri)
    return where & (ok | ~use).all(axis=1)


def _has_sliver_many(tris, where, valid=None, limit=1e-11):
    """:func:`.common.has_sliver` of each row of ``tris`` (k, T, 3, 2), at the rows ``where``.

    The slacks are formed as :func:`.common.rounding_slack` forms them but with
    ``np.hypot`` for ``math.dist``; a row whose answer a slack within
    ``_SLIVER_BAND`` of the limit could change goes to the scalar function.  The
    rows are finite and non-degenerate (they passed :func:`_good_many`), so no
    slack is NaN.
    """
    a, b, c = tris[:, :, 0], tris[:, :, 1], tris[:, :, 2]
    size = np.abs(tris).reshape(*tris.shape[:2], 6).max(axis=2)
    with np.errstate(all="ignore"):
        shortest = np.minimum(
            np.minimum(
                np.hypot(*(b - a).transpose(2, 0, 1)), np.hypot(*(c - b).transpose(2, 0, 1))
            ),
            np.hypot(*(a - c).transpose(2, 0, 1)),
        )
        slack = ANGLE_SLACK + 16 * 2.220446049250313e-16 * size / np.maximum(shortest, 1e-300)
    use = np.broadcast_to(where[:, None], slack.shape)
    if valid is not None:
        use = use & valid
    above = (use & (slack > limit * (1 + _SLIVER_BAND))).any(axis=1)
    near = (use & (np.abs(slack - limit) <= limit * _SLIVER_BAND)).any(axis=1)
    out = above.copy()
    for i in np.flatnonzero(near & ~above).tolist():
        row = tris[i] if valid is None else tris[i][valid[i]]
        out[i] = has_sliver([tuple(map(tuple, t)) for t in row.tolist()], limit)
    return out & where


def _angle_many(a, b, c):
    """:func:`.common.angle_at` for arrays of points (k, 2), with numpy's atan2."""
    ux, uy = a[:, 0] - b[:, 0], a[:, 1] - b[:, 1]
    vx, vy = c[:, 0] - b[:, 0], c[:, 1] - b[:, 1]
    return np.arctan2(np.abs(ux * vy - uy * vx), ux * vx + uy * vy)


def _slack_many(t):
    """:func:`.common.rounding_slack` of triangles (k, 3, 2), with np.hypot for math.dist."""
    a, b, c = t[:, 0], t[:, 1], t[:, 2]
    size = np.abs(t).reshape(-1, 6).max(axis=1)
    shortest = np.minimum(
        np.minimum(np.hypot(*(b - a).T), np.hypot(*(c - b).T)), np.hypot(*(a - c).T)
    )
    return ANGLE_SLACK + 16 * 2.220446049250313e-16 * size / np.maximum(shortest, 1e-300)


def _pole_many(o, rho, t1, t2):
    """:func:`.geometry.constructions.pole` for arrays: (points, None mask)."""
    u1x, u1y = (t1[:, 0] - o[:, 0]) / rho, (t1[:, 1] - o[:, 1]) / rho
    u2x, u2y = (t2[:, 0] - o[:, 0]) / rho, (t2[:, 1] - o[:, 1]) / rho
    d = 1.0 + u1x * u2x + u1y * u2y
    p = np.stack((o[:, 0] + rho * (u1x + u2x) / d, o[:, 1] + rho * (u1y + u2y) / d), axis=1)
    return p, d <= 1e-12


def _radical_foot_many(o1, r1, o2, r2):
    """:func:`.geometry.constructions.radical_foot` for arrays: (points, None mask)."""
    dx, dy = o2[:, 0] - o1[:, 0], o2[:, 1] - o1[:, 1]
    d2 = dx * dx + dy * dy
    s = 0.5 * (1.0 + (r1 * r1 - r2 * r2) / d2)
    return np.stack((o1[:, 0] + s * dx, o1[:, 1] + s * dy), axis=1), d2 == 0.0


def _circle_centre_many(t):
    """:func:`_circle_centre` for arrays (k, 4, 2): (centres, None mask)."""
    triples = np.array(((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)))
    a, b, c = t[:, triples[:, 0]], t[:, triples[:, 1]], t[:, triples[:, 2]]
    s = np.abs(
        (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
        - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
    )
    # the first largest, as the scalar loop's strict comparison keeps it
    k = np.argmax(s, axis=1)
    rows = np.arange(len(t))
    a, b, c = a[rows, k], b[rows, k], c[rows, k]
    bx, by = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    cx, cy = c[:, 0] - a[:, 0], c[:, 1] - a[:, 1]
    d = 2.0 * (bx * cy - by * cx)
    b2 = bx * bx + by * by
    c2 = cx * cx + cy * cy
    centre = np.stack((a[:, 0] + (cy * b2 - by * c2) / d, a[:, 1] + (bx * c2 - cx * b2) / d), 1)
    return centre, d == 0.0


def _on_edge_many(a, b, p):
    """:func:`.geometry.constructions.point_on_segment` for arrays (k, 2): the same branches."""
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    with np.errstate(all="ignore"):
        s = ((p[:, 0] - a[:, 0]) * dx + (p[:, 1] - a[:, 1]) * dy) / (dx * dx + dy * dy)
        r = 1.0 - s
        near = s <= 0.5
        x = np.where(near, a[:, 0] + s * dx, b[:, 0] - r * dx)
        y = np.where(near, a[:, 1] + s * dy, b[:, 1] - r * dy)
    upright, flat = a[:, 0] == b[:, 0], a[:, 1] == b[:, 1]
    x = np.where(upright, a[:, 0], np.where(flat, p[:, 0], x))
    y = np.where(upright, p[:, 1], np.where(flat, a[:, 1], y))
    return np.stack((x, y), axis=1)


class _Regions:
    """Many four-sided regions with the same straight sides, as arrays.

    ``lines`` (4 bools) says which sides are straight; ``o`` (k, 4, 2) and
    ``r`` (k, 4) are the disks' centres and radii, ``t`` (k, 4, 2) the tangency
    points, ``ea``, ``eb`` (k, 4, 2) the end points of a straight side's edge of
    P (the rows of disks and of lines are not used).
    """

    def __init__(self, lines, o, r, t, ea, eb):
        self.lines, self.o, self.r, self.t, self.ea, self.eb = lines, o, r, t, ea, eb

    def turned(self, k):
        """The regions with their objects rotated to start at object k."""
        turn = [(k + j) % 4 for j in range(4)]
        return _Regions(
            tuple(self.lines[j] for j in turn),
            self.o[:, turn],
            self.r[:, turn],
            self.t[:, turn],
            self.ea[:, turn],
            self.eb[:, turn],
        )

    def on_edge(self, i, p):
        return _on_edge_many(self.ea[:, i], self.eb[:, i], p)


def _fan_many(p, ring, skip):
    """:func:`.common.fan` with arrays for points: (k, len(ring) - (skip is not None), 3, 2)."""
    n = len(ring)
    return [np.stack((p, ring[i], ring[(i + 1) % n]), axis=1) for i in range(n) if i != skip]


def _power_fan_many(g: _Regions, diagonal):
    """:func:`power_fan` of regions with the same straight sides.

    Returns (triangles, count, mask): the fan without q in the first ``count``
    rows of ``triangles`` where it is taken (count is its size), else the fan
    with q; the mask says where the scalar function does not return None.  The
    polygons, the edge that holds p and the fans follow the scalar code step by
    step, the objects' kinds being the same in every row.
    """
    g = g.turned((diagonal + 3) % 4)
    lines, o, t = g.lines, g.o, g.t
    k = len(t)
    if lines[1] and lines[3]:
        return np.zeros((k, 1, 3, 2)), np.ones(k, np.int64), np.zeros(k, bool)
    line = 1 if lines[1] else 3 if lines[3] else None
    live = np.ones(k, dtype=bool)
    with np.errstate(all="ignore"):
        ears = []
        for ear in (0, 2):
            ta, tb = t[:, ear], t[:, (ear + 1) % 4]
            if lines[ear]:
                ears.append(g.on_edge(ear, 0.5 * (ta + tb)))
                continue
            pe, none = _pole_many(o[:, ear], g.r[:, ear], ta, tb)
            live &= ~none
            ears.append(pe if line is None else g.on_edge(line, pe))
        p0, p2 = ears
        if line is None:
            q, none = _radical_foot_many(o[:, 1], g.r[:, 1], o[:, 3], g.r[:, 3])
            live &= ~none
        else:
            q = g.on_edge(line, o[:, 4 - line])
    # the two halves of R+, with q marked "q"; points named by object and kind
    point = {("t", j): t[:, j] for j in range(4)}
    point.update({("o", j): o[:, j] for j in range(4)})
    halves = []
    for ear, p, da, db in ((0, p0, 1, 3), (2, p2, 3, 1)):
        ta, tb = ("t", ear), ("t", (ear + 1) % 4)
        poly: list[Any] = [ta] + ([] if lines[ear] else [("o", ear)]) + [tb]
        poly += ([] if lines[da] else [("o", da)]) + ["q"] + ([] if lines[db] else [("o", db)])
        if lines[ear]:
            skip = 0
        elif lines[da]:
            skip = poly.index(tb)
        elif lines[db]:
            skip = len(poly) - 1
        else:
            skip = None
        halves.append((p, poly, skip))
    if line is None:
        merged = _nonobtuse_at_many(o[:, 1], p0, o[:, 3], live)
        merged = _nonobtuse_at_many(o[:, 1], p2, o[:, 3], merged)
    else:
        merged = np.zeros(k, dtype=bool)
    fans = []
    for use_q in (False, True):
        tris = []
        for p, poly, skip in halves:
            i = poly.index("q")
            if use_q:
                ring = poly[:i] + [q] + poly[i + 1 :]
                ring = [point[x] if isinstance(x, tuple) else x for x in ring]
                tris += _fan_many(p, ring, skip)
            else:
                ring = [point[x] for x in poly[:i] + poly[i + 1 :]]
                tris += _fan_many(
                    p, ring, None if skip is None else (skip if skip < i else skip - 1)
                )
        fans.append(np.stack(tris, axis=1))
    short = _good_many(fans[0], merged)
    full = _good_many(fans[1], live & ~short)
    out = fans[1].copy()
    out[short, : fans[0].shape[1]] = fans[0][short]
    count = np.where(short, fans[0].shape[1], fans[1].shape[1])
    return out, count, short | full


def _kites_many(g: _Regions):
    """:func:`kites` of regions with the same straight sides.

    Returns (triangles (k, T, 3, 2), valid (k, T), mask): per side, in the
    scalar order, four slots for a disk (two taken when its kite splits along
    o c or along its chord) and two for a straight side (one taken when its
    triangle is nonobtuse at c).
    """
    lines, o, t = g.lines, g.o, g.t
    k = len(t)
    c, none = _circle_centre_many(t)
    live = ~none
    slots, valid = [], []
    for i in range(4):
        ta, tb = t[:, i], t[:, (i + 1) % 4]
        if lines[i]:
            whole = _nonobtuse_at_many(ta, c, tb, live)
            m = g.on_edge(i, 0.5 * (ta + tb))
            first = np.where(
                whole[:, None, None], np.stack((ta, tb, c), 1), np.stack((m, tb, c), 1)
            )
            slots += [first, np.stack((m, c, ta), 1)]
            valid += [np.ones(k, dtype=bool), ~whole]
            continue
        oi = o[:, i]
        along_oc = _nonobtuse_at_many(oi, ta, c, live)
        along_oc = _nonobtuse_at_many(c, tb, oi, along_oc)
        chord = _nonobtuse_at_many(ta, oi, tb, live & ~along_oc)
        chord = _nonobtuse_at_many(tb, c, ta, chord)
        m = 0.5 * (ta + tb)
        four = ~(along_oc | chord)
        side = [np.stack(tri, 1) for tri in ((m, ta, oi), (m, oi, tb), (m, tb, c), (m, c, ta))]
        for case, pair in (
            (along_oc, ((ta, oi, c), (oi, tb, c))),
            (chord, ((ta, oi, tb), (ta, tb, c))),
        ):
            for j in (0, 1):
                side[j] = np.where(case[:, None, None], np.stack(pair[j], 1), side[j])
        slots += side
        valid += [np.ones(k, dtype=bool)] * 2 + [four] * 2
    tris, taken = np.stack(slots, axis=1), np.stack(valid, axis=1)
    return tris, taken, _good_many(tris, live, taken)


def triangulate_four_many(lines, centres, radii, ts, edge_a, edge_b):
    """:func:`triangulate_four_sided` of many regions with the same straight sides.

    Parameters
    ----------
    lines : 4 bools, True where the regions' side i is straight (the same for all).
    centres : (k, 4, 2) the disks' centres, in the regions' side order.
    radii : (k, 4) their radii.
    ts : (k, 4, 2) the tangency points (t_i where side i starts).
    edge_a, edge_b : (k, 4, 2) a straight side's edge of P, its end points.
        Rows of sides of the other kind are not read.

    Returns
    -------
    A list of k results ``(triangles, construction, extra disks)``, each the
    very one :func:`triangulate_four_sided` gives but for the triangles' form:
    a read-only float64 array (T, 3, 2) of its triangles' very doubles, in
    order (a slice of one array per batch and construction: 16 bytes a
    corner, where a tuple of two Python floats takes 104 and a triangle's
    tuple 64 more; those tuples were most of stage 1's live memory), or None
    where the scalar function must decide: a region no power fan and no kites
    take and no centring disk helps, or one with a huge or non-finite
    coordinate.  The candidates are ranked as there (slivers last,
    then fewest triangles; the first of equals); the scalar one skips
    candidates that cannot win, which does not change the choice.  Cost: O(k)
    numpy work, plus the scalar functions on the few angles and slacks numpy
    cannot decide bit for bit.
    """
    return triangulate_four_groups([(lines, centres, radii, ts, edge_a, edge_b)])[0]


def triangulate_four_groups(groups):
    """:func:`triangulate_four_many` of several groups ``(lines, centres, radii, ts,
    edge_a, edge_b)``: a list of result lists.

    The centring disks' pieces of all the groups' regions are triangulated
    together (a batch per pattern of their straight sides): they are few per
    group, and a batch costs some hundred numpy calls whatever its size.
    """
    made = [
        _Regions(
            tuple(bool(x) for x in lines),
            *(np.asarray(x, dtype=np.float64) for x in arrays),
        )
        for lines, *arrays in groups
    ]
    outs, rest = [], []
    # rows that are not live (a None of the scalar code) may hold NaN or inf:
    # their values are never used, and warnings about them mean nothing
    with np.errstate(all="ignore"):
        for q, g in enumerate(made):
            out, defer = _four_many(g)
            outs.append(out)
            rest += [(q, i) for i, res in enumerate(out) if res is None and not defer[i]]
        if rest:
            regions = [(made[q], i) for q, i in rest]
            for (q, i), res in zip(rest, _centring_many(regions), strict=True):
                outs[q][i] = res
    return outs


def _centring_many(regions):
    """The centring disk branch of :func:`triangulate_four_sided` for regions ``(g, row)``.

    C* is made by the scalar :func:`_centring` (it takes ``math.hypot``); the two
    pieces of every region and choice of opposite pair are triangulated together
    by :func:`_four_many`, a batch per pattern of straight sides (C* is a disk),
    and the choice is the scalar loop's; a pattern with fewer than
    :data:`BATCH_MIN` pieces is left to :func:`triangulate_four_sided` itself.
    A region is None where a piece is deferred (a coordinate not finite) or
    nothing applies.
    """
    # pattern -> [((q, a, piece), o, r, t, ea, eb, (objects, tangency points, line_point))]
    pieces: dict[tuple[bool, ...], list] = {}
    stars = {}
    for q, (g, row) in enumerate(regions):
        lines = g.lines
        o, r = g.o[row].tolist(), g.r[row].tolist()
        t = [tuple(p) for p in g.t[row].tolist()]
        ea, eb = g.ea[row].tolist(), g.eb[row].tolist()
        objs = [
            Obj(edge=i) if lines[i] else Obj(centre=(o[i][0], o[i][1]), radius=r[i])
            for i in range(4)
        ]

        def line_point(i, p, ea=ea, eb=eb):
            return point_on_segment(ea[i], eb[i], p)

        for a in (0, 1):
            b = a + 2
            cs = _centring(objs[a], objs[b], line_point)
            if cs is None:
                continue
            c, rc, ta, tb = cs
            stars[q, a] = (c, rc)
            star = Obj(centre=c, radius=rc)
            # piece 1: Ca (ta -> t_{a+1}), C_{a+1}, Cb (t_b -> tb), C* (tb -> ta);
            # piece 2: Cb (tb -> t_{b+1}), C_{b+1}, Ca (t_a -> ta), C* (ta -> tb)
            for k, (which, corners) in enumerate(
                (
                    ((a, a + 1, b), (ta, t[a + 1], t[b], tb)),
                    ((b, (b + 1) % 4, a), (tb, t[(b + 1) % 4], t[a], ta)),
                )
            ):
                key = (*(lines[i] for i in which), False)
                pieces.setdefault(key, []).append(
                    (
                        (q, a, k),
                        [o[i] for i in which] + [list(c)],
                        [r[i] for i in which] + [rc],
                        corners,
                        [ea[i] for i in which] + [[0.0, 0.0]],
                        [eb[i] for i in which] + [[0.0, 0.0]],
                        ([objs[i] for i in which] + [star], list(corners), line_point),
                    )
                )
    done: dict = {}
    deferred = set()
    for key, items in pieces.items():
        cols = list(zip(*items, strict=True))
        if len(items) < BATCH_MIN:
            for name, (objs, ts, line_point) in zip(cols[0], cols[-1], strict=True):
                tris = triangulate_four_sided(
                    objs, ts, line_point, line_point, allow_centring=False
                )
                done[name] = tris if tris[0] is not None else None
            continue
        sub = _Regions(key, *(np.array(col, dtype=np.float64) for col in cols[1:-1]))
        res, defer = _four_many(sub)
        for name, tri, d in zip(cols[0], res, defer.tolist(), strict=True):
            done[name] = tri
            if d:
                deferred.add(name[0])
    out: list = []
    for q in range(len(regions)):
        best = cost = None
        if q not in deferred:
            for a in (0, 1):
                if (q, a) not in stars:
                    continue
                one, two = done[q, a, 0], done[q, a, 1]
                if one is None or two is None:
                    continue
                # ranked on tuples, by the scalar _cost itself (C* regions are few)
                tris = _as_triangles(one[0]) + _as_triangles(two[0])
                rank = _cost(tris)
                if cost is None or rank < cost:
                    c, rc = stars[q, a]
                    best, cost = (tris, "four-sided centring disk", ((c[0], c[1], rc),)), rank
        out.append(None if best is None else (_triangle_array(best[0]), *best[1:]))
    return out


def _four_many(g: _Regions):
    """The power fans and kites of :func:`triangulate_four_many`: (results, deferred).

    A result is None where neither construction applies or the row is
    deferred (a huge or non-finite coordinate: ``deferred`` is True there).
    """
    k = len(g.t)
    if k == 0:
        return [], np.zeros(0, dtype=bool)
    disk = ~np.array(g.lines)
    tame = (
        (np.abs(g.t) < _HUGE).all(axis=(1, 2))
        & (np.abs(g.o[:, disk]) < _HUGE).all(axis=(1, 2))
        & (np.abs(g.r[:, disk]) < _HUGE).all(axis=1)
        & (g.r[:, disk] > 0).all(axis=1)
        & (np.abs(g.ea[:, ~disk]) < _HUGE).all(axis=(1, 2))
        & (np.abs(g.eb[:, ~disk]) < _HUGE).all(axis=(1, 2))
    )
    candidates = []
    for diagonal in (1, 0):
        tris, count, ok = _power_fan_many(g, diagonal)
        valid = np.arange(tris.shape[1])[None, :] < count[:, None]
        candidates.append((tris, valid, count, ok, "four-sided power fan"))
    tris, valid, ok = _kites_many(g)
    candidates.append((tris, valid, valid.sum(axis=1), ok, "four-sided kites"))
    # a candidate with a coordinate that is not finite (the scalar code's
    # decisions on it are the same, but has_sliver's NaN rule is not copied)
    defer = ~tame
    for tris, valid, _, ok, _ in candidates:
        defer |= ok & ~(np.isfinite(tris).all(axis=(2, 3)) | ~valid).all(axis=1)
    # rank (has a sliver, number of triangles) as one integer; a candidate
    # replaces the best only when strictly lower, as in the scalar loop
    best = np.full(k, -1)
    best_rank = np.full(k, np.iinfo(np.int64).max)
    for j, (tris, valid, count, ok, _) in enumerate(candidates):
        rank = np.where(_has_sliver_many(tris, ok & ~defer, valid), 1000, 0) + count
        better = ok & ~defer & (rank < best_rank)
        best[better] = j
        best_rank[better] = rank[better]
    out: list = [None] * k
    for j, (tris, valid, count, _, name) in enumerate(candidates):
        rows = np.flatnonzero(best == j)
        if not len(rows):
            continue
        # the chosen triangles of these rows, row after row, in one compact array
        # (8 bytes a coordinate, where tuples of Python floats took some 60); a
        # row's result is a slice of it, read-only as the scalar code's tuples
        chosen = tris[rows][valid[rows]]
        chosen.flags.writeable = False
        ends = np.cumsum(count[rows]).tolist()
        start = 0
        for row, end in zip(rows.tolist(), ends, strict=True):
            out[row] = (chosen[start:end], name, ())
            start = end
    return out, defer
