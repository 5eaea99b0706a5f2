"""Remainder regions holding a vertex of P (paper Section 4, Fig. 4).

The corner region of a convex vertex v is the kite (v, t_out, o, t_in) with
right angles at the tangency points: two right triangles along v-o.  At a
reflex vertex the region R+ is (v, t_out, o2, t_mid, o1, t_in) with right
angles at the three tangency points (t_mid lies on the bisector, which is
perpendicular to o1 o2): four right triangles joining v to the centres.
"""

from __future__ import annotations


def triangulate_corner(polygon):
    """Fan from the vertex of P (the first point of R+) over R+."""
    v = polygon[0]
    return [(v, polygon[i], polygon[i + 1]) for i in range(1, len(polygon) - 1)]
