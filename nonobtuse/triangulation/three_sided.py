"""Three-sided remainder regions (paper Lemma 2).

With three arcs, R+ is the triangle of the disk centres and the tangency
points are the contact points of its inscribed circle, so joining the
incentre to the six vertices of R+ gives six right triangles.  When the
triangle of centres is nonobtuse we use four triangles instead (no Steiner
point): the contact triangle and the three isosceles corner triangles
(o_i, t, t'), whose apex angle is the triangle's angle at o_i <= 90 degrees
and whose base angles are acute; the contact triangle's angles are
(pi - A_i) / 2 < 90 degrees.

With a straight side, the common tangent at the tangency point of the two
arcs meets the straight side at the midpoint s of the two tangency points on
it (equal tangent lengths); s is a safe Steiner point on P's boundary and the
four triangles joining s to R+ are right-angled at the tangency points.
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry.constructions import incentre
from .common import fan, good, midpoint, nonobtuse_at
from .four_sided import (
    _HUGE,
    _as_points,
    _fan_many,
    _good_many,
    _nonobtuse_at_many,
    _on_edge_many,
)


def triangulate_three_sided(objs, ts, on_edge):
    """Triangles of R+ for a three-sided region; returns (triangles, construction)."""
    lines = [i for i, o in enumerate(objs) if o.is_line]
    if not lines:
        o = [ob.centre for ob in objs]
        if all(nonobtuse_at(o[i - 1], o[i], o[(i + 1) % 3]) for i in range(3)):
            tris = [(ts[i], o[i], ts[(i + 1) % 3]) for i in range(3)] + [tuple(ts)]
            if good(tris):
                return tris, "three-arc contact"
        c = incentre(o[0], o[1], o[2])
        poly = [ts[0], o[0], ts[1], o[1], ts[2], o[2]]
        tris = fan(c, poly)
        return (tris, "three-arc incentre") if good(tris) else (None, None)
    if len(lines) != 1:
        return None, None
    k = lines[0]
    # rotate so that the straight side is side 0: from ts[0] to ts[1]
    objs = objs[k:] + objs[:k]
    ts = ts[k:] + ts[:k]
    s = on_edge(objs[0].edge, midpoint(ts[0], ts[1]))
    poly = [ts[0], ts[1], objs[1].centre, ts[2], objs[2].centre]
    tris = fan(s, poly, skip=0)
    return (tris, "three-sided straight") if good(tris) else (None, None)


def triangulate_three_sided_many(lines, centres, ts, edge_a, edge_b):
    """:func:`triangulate_three_sided` of many regions with the same straight sides.

    Parameters
    ----------
    lines : 3 bools, True where the regions' side i is straight (the same for all).
    centres : (k, 3, 2) the disks' centres, in side order (a line's rows are not read).
    ts : (k, 3, 2) the tangency points (t_i where side i starts).
    edge_a, edge_b : (k, 3, 2) a straight side's edge of P, its end points
        (the rows of arcs are not read).

    Returns
    -------
    A list of k results ``(triangles, construction)``, triangles a read-only
    float64 array (T, 3, 2), or None where the scalar function must decide:
    more than one straight side, a huge or non-finite coordinate, or no
    construction whose triangles are :func:`.common.good` (the scalar code then
    fails the same way).  Where a result is given it is the scalar one to the
    bit: the same doubles through the same IEEE operations in the same order
    (``midpoint`` as ``0.5 * (a + b)``, :func:`.four_sided._on_edge_many` with
    ``point_on_segment``'s branches, the incentre's side lengths by
    ``math.dist`` itself, which numpy's hypot need not equal), and the tests
    :func:`.four_sided._nonobtuse_at_many` and :func:`.four_sided._good_many`,
    which give the scalar answers (the rows they cannot decide exactly go to
    the scalar predicates).
    """
    lines = tuple(bool(x) for x in lines)
    o = np.asarray(centres, dtype=np.float64).reshape(-1, 3, 2)
    t = np.asarray(ts, dtype=np.float64).reshape(-1, 3, 2)
    k = len(t)
    out: list = [None] * k
    if k == 0 or sum(lines) > 1:
        return out
    disk = ~np.array(lines)
    ea = np.asarray(edge_a, dtype=np.float64).reshape(-1, 3, 2)
    eb = np.asarray(edge_b, dtype=np.float64).reshape(-1, 3, 2)
    # as in the four-sided batches: no products that could overflow
    live = (np.abs(t) < _HUGE).all(axis=(1, 2)) & (np.abs(o[:, disk]) < _HUGE).all(axis=(1, 2))
    live &= (np.abs(ea[:, ~disk]) < _HUGE).all(axis=(1, 2))
    live &= (np.abs(eb[:, ~disk]) < _HUGE).all(axis=(1, 2))
    with np.errstate(all="ignore"):
        if not any(lines):
            _three_arcs_many(o, t, live, out)
        else:
            _straight_many(lines.index(True), o, t, ea, eb, live, out)
    return out


def _keep(out, tris, rows, name):
    """Store rows' triangles (k, T, 3, 2) in ``out`` as slices of one read-only array."""
    rows = np.flatnonzero(rows)
    if not len(rows):
        return
    chosen = tris[rows]
    chosen.flags.writeable = False
    for j, row in enumerate(rows.tolist()):
        out[row] = (chosen[j], name)


def _three_arcs_many(o, t, live, out):
    """The two constructions of three arcs, in the scalar order: contact, then incentre."""
    o0, o1, o2 = o[:, 0], o[:, 1], o[:, 2]
    t0, t1, t2 = t[:, 0], t[:, 1], t[:, 2]
    # all(nonobtuse_at(o[i - 1], o[i], o[i + 1])): the scalar predicate is pure,
    # so testing on after a False (the batch does not stop) changes nothing
    acute = _nonobtuse_at_many(o2, o0, o1, live)
    acute = _nonobtuse_at_many(o0, o1, o2, acute)
    acute = _nonobtuse_at_many(o1, o2, o0, acute)
    contact = np.stack(
        [np.stack(tri, axis=1) for tri in ((t0, o0, t1), (t1, o1, t2), (t2, o2, t0), (t0, t1, t2))],
        axis=1,
    )
    taken = _good_many(contact, acute)
    _keep(out, contact, taken, "three-arc contact")
    rest = live & ~taken
    rows = np.flatnonzero(rest)
    if not len(rows):
        return
    # incentre(o0, o1, o2) with math.dist's side lengths
    a, b, c = (_as_points(x[rows]) for x in (o0, o1, o2))
    la = np.fromiter(map(math.dist, b, c), dtype=np.float64, count=len(rows))
    lb = np.fromiter(map(math.dist, a, c), dtype=np.float64, count=len(rows))
    lc = np.fromiter(map(math.dist, a, b), dtype=np.float64, count=len(rows))
    s = la + lb + lc
    p = np.zeros((len(o), 2))
    p[rows, 0] = (la * o0[rows, 0] + lb * o1[rows, 0] + lc * o2[rows, 0]) / s
    p[rows, 1] = (la * o0[rows, 1] + lb * o1[rows, 1] + lc * o2[rows, 1]) / s
    fans = np.stack(_fan_many(p, [t0, o0, t1, o1, t2, o2], None), axis=1)
    _keep(out, fans, _good_many(fans, rest), "three-arc incentre")


def _straight_many(k, o, t, ea, eb, live, out):
    """One straight side, side k: the fan from the midpoint s of its tangency points."""
    turn = [(k + j) % 3 for j in range(3)]
    o, t = o[:, turn], t[:, turn]
    s = _on_edge_many(ea[:, k], eb[:, k], 0.5 * (t[:, 0] + t[:, 1]))
    fans = np.stack(_fan_many(s, [t[:, 0], t[:, 1], o[:, 1], t[:, 2], o[:, 2]], 0), axis=1)
    _keep(out, fans, _good_many(fans, live), "three-sided straight")
