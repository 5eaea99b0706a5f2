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


def good(triangles, slack=ANGLE_SLACK):
    """Whether every triangle is counter-clockwise, non-degenerate and nonobtuse."""
    for t in triangles:
        a, b, c = t
        scale = max(abs(b[0] - a[0]), abs(b[1] - a[1]), abs(c[0] - a[0]), abs(c[1] - a[1]))
        if not orient(a, b, c) > 1e-13 * scale * scale:
            return False
        if max_angle(t) > HALF_PI + slack:
            return False
    return True


def fan(p, polygon, skip=None):
    """Triangles joining p to every edge of a polygon (except edge ``skip``, which holds p)."""
    n = len(polygon)
    return [(p, polygon[i], polygon[(i + 1) % n]) for i in range(n) if i != skip]


def midpoint(a, b):
    return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))
