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


def nonobtuse_at(a, b, c):
    """Whether the angle at b of triangle abc is at most 90 degrees: ``angle_at(a, b, c) <=
    HALF_PI + ANGLE_SLACK``, the same answer for every input, mostly without ``atan2``.

    Why the shortcut is exact: with ``x`` and ``y`` the dot product and the
    absolute cross product of :func:`angle_at` (its very operands), when
    ``-x < 1e-13 y`` either x > 0, and ``atan2(y, x)`` is at most pi/2 (an ulp
    above HALF_PI at worst; y may be infinite, never NaN, as ``1e-13 y``
    compared true), or x <= 0 < y, and the angle is pi/2 + atan(|x| / y) <=
    pi/2 + 1.0000000000000002e-13 (the bound holds for subnormal ``1e-13 y``
    too: |x| is then a multiple of the subnormal step below it), which atan2
    returns within an ulp.  Both are below HALF_PI + 1e-12 by far more than an
    ulp.  Any other case (a NaN, an infinite x, x < 0 with a tiny y) goes to
    :func:`angle_at`.
    """
    ux, uy = a[0] - b[0], a[1] - b[1]
    vx, vy = c[0] - b[0], c[1] - b[1]
    if -(ux * vx + uy * vy) < 1e-13 * abs(ux * vy - uy * vx):
        return True
    return angle_at(a, b, c) <= HALF_PI + ANGLE_SLACK


def good(triangles):
    """Whether every triangle is counter-clockwise, non-degenerate and nonobtuse.

    Nonobtuse up to :func:`rounding_slack`: the right angles of the
    constructions are right only up to rounding.  That is, for each triangle t
    with corners a, b, c, ``orient(a, b, c) > 1e-13 scale**2`` (scale: the
    largest coordinate difference from a) and not ``max_angle(t) > HALF_PI +
    rounding_slack(t)``, decided as those expressions decide it but in one
    pass and mostly without the angles.

    Each angle's dot product x and absolute cross product y, the operands of
    :func:`angle_at`, are formed from the edge vectors ab, ac, bc: at a and c
    bit for bit, at b as -x and y exactly (negating operands only flips
    signs, and a zero's sign does not matter to the tests).  When x > 0 the
    angle is at most pi/2 (an ulp above HALF_PI at worst) or NaN; when ``-x <
    1e-13 y`` it is at most HALF_PI + 1.01e-13 (see :func:`nonobtuse_at`).  The
    slack is at least 1e-12, or NaN, which compares false.  So when each angle
    is such, their max (a NaN, or the largest of numbers below the threshold:
    ``max`` never takes a NaN after the first) does not exceed the threshold.
    Only the other triangles, near-right ones rounding may have tipped over and
    obtuse ones, take :func:`max_angle` and :func:`rounding_slack`.
    """
    for t in triangles:
        a, b, c = t
        ax, ay = a
        bx, by = b
        cx, cy = c
        abx, aby, acx, acy = bx - ax, by - ay, cx - ax, cy - ay
        scale = max(abs(abx), abs(aby), abs(acx), abs(acy))
        if not abx * acy - aby * acx > 1e-13 * scale * scale:
            return False
        bcx, bcy = cx - bx, cy - by
        x_a = acx * abx + acy * aby
        minus_x_b = abx * bcx + aby * bcy
        x_c = bcx * acx + bcy * acy
        if x_a > 0 and minus_x_b < 0 and x_c > 0:
            continue  # acute
        if (
            (x_a > 0 or -x_a < 1e-13 * abs(acx * aby - acy * abx))
            and (minus_x_b < 0 or minus_x_b < 1e-13 * abs(abx * bcy - aby * bcx))
            and (x_c > 0 or -x_c < 1e-13 * abs(bcx * acy - bcy * acx))
        ):
            continue  # right up to 1e-13
        if max_angle(t) > HALF_PI + rounding_slack(t):
            return False
    return True


def has_sliver(triangles, limit=1e-11):
    """Whether ``max(rounding_slack(t) for t in triangles) > limit``, same answer, early out.

    Inlines :func:`rounding_slack` (the same operations).  The early out is the
    max's answer because a NaN slack never replaces the running max: only a
    NaN first slack makes the max NaN, and that is answered first.
    """
    first = True
    for a, b, c in triangles:
        size = max(abs(a[0]), abs(a[1]), abs(b[0]), abs(b[1]), abs(c[0]), abs(c[1]))
        shortest = min(math.dist(a, b), math.dist(b, c), math.dist(c, a))
        slack = ANGLE_SLACK + 16 * 2.220446049250313e-16 * size / max(shortest, 1e-300)
        if first and slack != slack:
            return False
        first = False
        if slack > limit:
            return True
    return False


def fan(p, polygon, skip=None):
    """Triangles joining p to every edge of a polygon (except edge ``skip``, which holds p)."""
    n = len(polygon)
    return [(p, polygon[i], polygon[(i + 1) % n]) for i in range(n) if i != skip]


def midpoint(a, b):
    return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))
