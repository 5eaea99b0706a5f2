"""Shared pieces of the stage 2 constructions (paper Section 4).

A remainder region is described to the constructions as a cycle of
*objects* (a disk, or a straight side: a line of P) and the tangency points
between consecutive objects.  A construction returns a list of triangles,
each a triple of points (x, y) in counter-clockwise order, or None when its
hypotheses do not hold for this region; the caller then tries another.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

HALF_PI = 0.5 * math.pi
#: an angle counts as nonobtuse up to this many radians of rounding
ANGLE_SLACK = 1e-12


@dataclass(frozen=True, slots=True)
class Obj:
    """A side's supporting object: a disk (centre, radius) or a line of P."""

    centre: tuple[float, float] | None = None
    radius: float = math.inf
    edge: int = -1
    normal: tuple[float, float] | None = None

    @property
    def is_line(self) -> bool:
        return self.centre is None


def orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def angle_at(a, b, c):
    """Angle at b of triangle abc."""
    ux, uy = a[0] - b[0], a[1] - b[1]
    vx, vy = c[0] - b[0], c[1] - b[1]
    return math.atan2(abs(ux * vy - uy * vx), ux * vx + uy * vy)


def max_angle(t):
    a, b, c = t
    return max(angle_at(c, a, b), angle_at(a, b, c), angle_at(b, c, a))


def rounding_slack(t):
    """Angle error that rounding the corners of triangle t to doubles can cause.

    A corner at distance |x| from the origin moves by up to an ulp, about
    2.2e-16 |x|; over an edge of length l that turns an angle by |x| eps / l.
    Far from the origin (coordinates 1e6, features of size 10) this exceeds
    1e-12 rad, and no construction in floating point can do better.
    """
    a, b, c = t
    size = max(abs(a[0]), abs(a[1]), abs(b[0]), abs(b[1]), abs(c[0]), abs(c[1]))
    shortest = min(math.dist(a, b), math.dist(b, c), math.dist(c, a))
    return ANGLE_SLACK + 16 * 2.220446049250313e-16 * size / max(shortest, 1e-300)


def good(triangles):
    """Whether every triangle is counter-clockwise, non-degenerate and nonobtuse.

    Nonobtuse up to :func:`rounding_slack`: the right angles of the
    constructions are right only up to rounding.
    """
    for t in triangles:
        a, b, c = t
        scale = max(abs(b[0] - a[0]), abs(b[1] - a[1]), abs(c[0] - a[0]), abs(c[1] - a[1]))
        if not orient(a, b, c) > 1e-13 * scale * scale:
            return False
        if max_angle(t) > HALF_PI + rounding_slack(t):
            return False
    return True


def fan(p, polygon, skip=None):
    """Triangles joining p to every edge of a polygon (except edge ``skip``, which holds p)."""
    n = len(polygon)
    return [(p, polygon[i], polygon[(i + 1) % n]) for i in range(n) if i != skip]


def midpoint(a, b):
    return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))
