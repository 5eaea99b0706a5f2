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

from ..geometry.constructions import incentre
from .common import fan, good, midpoint, nonobtuse_at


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
