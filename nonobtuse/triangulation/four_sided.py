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

from ..geometry.constructions import circumcentre, pole, radical_foot
from .common import Obj, fan, good, has_sliver, midpoint, nonobtuse_at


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
