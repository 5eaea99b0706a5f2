"""Remainder regions holding a vertex of P (paper Section 4, Fig. 4).

The corner region of a convex vertex v is the kite (v, t_out, o, t_in) with
right angles at the tangency points: two right triangles along v-o.  At a
reflex vertex the region R+ is (v, t_out, o2, t_mid, o1, t_in) with right
angles at the three tangency points (t_mid lies on the bisector, which is
perpendicular to o1 o2): four right triangles joining v to the centres.
"""

from __future__ import annotations

import numpy as np


def triangulate_corner(polygon):
    """Fan from the vertex of P (the first point of R+) over R+."""
    v = polygon[0]
    return [(v, polygon[i], polygon[i + 1]) for i in range(1, len(polygon) - 1)]


def triangulate_corner_many(lines, centres, ts):
    """:func:`triangulate_corner` of ``augmented_polygon`` for many corner regions.

    ``lines`` (n bools) says which of the regions' n sides are straight (the
    same for all), ``centres`` (k, n, 2) are the disks' centres (a line's rows
    are not read) and ``ts`` (k, n, 2) the tangency points.  R+ is each t_i
    followed by its disk's centre; the fan from its first point copies those
    doubles without arithmetic, so the read-only float64 array (k, T, 3, 2)
    holds the scalar triangles to the bit, in order.
    """
    o = np.asarray(centres, dtype=np.float64)
    t = np.asarray(ts, dtype=np.float64)
    polygon = []
    for i, line in enumerate(lines):
        polygon.append(t[:, i])
        if not line:
            polygon.append(o[:, i])
    if len(polygon) < 3:
        return np.zeros((len(t), 0, 3, 2))
    v = polygon[0]
    out = np.stack(
        [np.stack((v, polygon[i], polygon[i + 1]), axis=1) for i in range(1, len(polygon) - 1)],
        axis=1,
    ).reshape(len(t), -1, 3, 2)
    out.flags.writeable = False
    return out
