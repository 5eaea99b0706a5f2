"""Constructions: disks tangent to sides, tangency points, poles and radical centres.

A *side* of an arc polygon is either a straight piece of an edge of P (a line
with a unit normal pointing into the region) or an arc of a packed disk (the
region lies outside the disk).  Every construction here returns float64
coordinates polished by Newton steps to (close to) full precision: the
residual of each claimed tangency is a few ulps of the region's size.

The construction of a disk tangent to three sides is the Apollonius problem;
we solve it by Newton's method from an approximate centre (a vertex of the
sampled Voronoi diagram), which selects the solution that lies on the region's
side of each side (paper Section 3, Fig. 3: such a disk is centred at a vertex
of the generalised Voronoi diagram).
"""

from __future__ import annotations

import math

import numpy as np

LINE = 0
CIRCLE = 1


def tangency_residuals(centre, radius, kinds, a, b):
    """Residuals of the tangency equations of a disk with several sides.

    For a line side ``a`` is a point on the line and ``b`` its unit normal
    pointing into the region: residual ``(x - a).b - r``.  For a circle side
    ``a`` is the centre and ``b[0]`` the radius: residual ``|x - a| - rho - r``.
    """
    x = np.asarray(centre, dtype=float)
    res = np.empty(len(kinds))
    for k, (kind, ai, bi) in enumerate(zip(kinds, a, b, strict=True)):
        if kind == LINE:
            res[k] = (x[0] - ai[0]) * bi[0] + (x[1] - ai[1]) * bi[1] - radius
        else:
            res[k] = math.hypot(x[0] - ai[0], x[1] - ai[1]) - bi[0] - radius
    return res


def _det3(a, b, c, d, e, f, g, h, i):
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def apollonius(kinds, a, b, guess, *, max_iter=60):
    """Disk tangent to three sides (lines or circles), by Newton from ``guess``.

    Parameters
    ----------
    kinds : sequence of 3 ints (LINE or CIRCLE)
    a, b : sequences of 3 pairs, as in :func:`tangency_residuals`.
    guess : (x, y, r) approximate solution.

    Returns
    -------
    (x, y, r) or None when Newton does not converge to a disk of positive
    radius.  The solution found is the one near ``guess``; on each line it lies
    on the normal's side and outside each circle, as the region requires.
    """
    x, y, r = (float(v) for v in guess)
    for _ in range(max_iter):
        rows = []
        for k in range(3):
            ak, bk = a[k], b[k]
            if kinds[k] == LINE:
                nx, ny = float(bk[0]), float(bk[1])
                f = (x - ak[0]) * nx + (y - ak[1]) * ny - r
            else:
                dx, dy = x - ak[0], y - ak[1]
                d = math.hypot(dx, dy)
                if d == 0.0:
                    return None
                nx, ny = dx / d, dy / d
                f = d - bk[0] - r
            rows.append((nx, ny, f))
        # Newton step: solve J s = f with rows J_k = (nx, ny, -1), by Cramer's rule
        (a1, b1, f1), (a2, b2, f2), (a3, b3, f3) = rows
        det = _det3(a1, b1, -1.0, a2, b2, -1.0, a3, b3, -1.0)
        if det == 0.0 or not math.isfinite(det):
            return None
        step = (
            _det3(f1, b1, -1.0, f2, b2, -1.0, f3, b3, -1.0) / det,
            _det3(a1, f1, -1.0, a2, f2, -1.0, a3, f3, -1.0) / det,
            _det3(a1, b1, f1, a2, b2, f2, a3, b3, f3) / det,
        )
        if not all(math.isfinite(v) for v in step):
            return None
        x -= step[0]
        y -= step[1]
        r -= step[2]
        if abs(step[0]) + abs(step[1]) + abs(step[2]) <= 4e-16 * (abs(x) + abs(y) + abs(r)):
            break
    if not (r > 0.0 and math.isfinite(x) and math.isfinite(y)):
        return None
    res = tangency_residuals((x, y), r, kinds, a, b)
    if np.max(np.abs(res)) > 1e-10 * r + 1e-13 * (abs(x) + abs(y)):
        return None
    return x, y, r


def apollonius_many(is_circle, a, b, guess, *, max_iter=16):
    """:func:`apollonius` for many triples of sides at once (vectorised Newton).

    Parameters
    ----------
    is_circle : (k, 3) bools, True for a circle side, False for a line.
    a, b : (k, 3, 2) floats, as in :func:`tangency_residuals`.
    guess : (k, 3) approximate solutions (x, y, r).

    Returns
    -------
    (k, 3) solutions and a (k,) mask of the rows that converged to a disk of
    positive radius with the residuals :func:`apollonius` accepts.  Each row
    takes Newton steps as :func:`apollonius` does (the same Jacobian, solved
    by elimination), stopping where its step is below the same bound or
    where, near it, the steps stop shrinking (rounding noise: a row that would
    go on to ``max_iter`` holds up the whole batch).  Fewer iterations than
    :func:`apollonius` by default: from a sampled Voronoi vertex Newton takes
    five to ten, and a row still far off after 16 is chaotic (it might land
    on a solution far from its guess), so it is given up.  Cost: O(k) numpy
    work per iteration.
    """
    is_circle = np.asarray(is_circle, dtype=bool)
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    sol = np.array(guess, dtype=float).reshape(-1, 3)
    good = np.ones(len(sol), bool)
    last = np.full(len(sol), np.inf)
    idx = np.arange(len(sol))
    with np.errstate(all="ignore"):
        for _ in range(max_iter):
            if not len(idx):
                break
            x, y, r = sol[idx, 0], sol[idx, 1], sol[idx, 2]
            ai, bi, ci = a[idx], b[idx], is_circle[idx]
            dx, dy = x[:, None] - ai[:, :, 0], y[:, None] - ai[:, :, 1]
            d = np.hypot(dx, dy)
            # a circle side's normal points from its centre to the disk's centre
            nx = np.where(ci, dx / d, bi[:, :, 0])
            ny = np.where(ci, dy / d, bi[:, :, 1])
            f = np.where(ci, d - bi[:, :, 0], dx * bi[:, :, 0] + dy * bi[:, :, 1]) - r[:, None]
            # Newton step: J s = f with rows J_k = (nx, ny, -1); the differences
            # of rows 2 and 3 with row 1 give (sx, sy), then row 1 gives sr
            p, q, g = nx[:, 1:] - nx[:, :1], ny[:, 1:] - ny[:, :1], f[:, 1:] - f[:, :1]
            det = p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]
            sx = (g[:, 0] * q[:, 1] - g[:, 1] * q[:, 0]) / det
            sy = (p[:, 0] * g[:, 1] - p[:, 1] * g[:, 0]) / det
            step = np.column_stack((sx, sy, nx[:, 0] * sx + ny[:, 0] * sy - f[:, 0]))
            bad = (det == 0.0) | ~np.isfinite(step).all(axis=1) | (ci & (d == 0.0)).any(axis=1)
            good[idx[bad]] = False
            ok = ~bad
            idx, step = idx[ok], step[ok]
            sol[idx] -= step
            rel = np.abs(step).sum(axis=1) / np.abs(sol[idx]).sum(axis=1)
            # done: the step is below rounding, or near it and no longer shrinking
            # (steps of a few ulps that go on for ever; the residuals decide)
            done = (rel <= 4e-16) | ((rel < 1e-9) & (rel >= 0.5 * last[idx]))
            last[idx] = rel
            idx = idx[~done]
        x, y, r = sol[:, 0], sol[:, 1], sol[:, 2]
        good &= (r > 0.0) & np.isfinite(x) & np.isfinite(y)
        dx, dy = x[:, None] - a[:, :, 0], y[:, None] - a[:, :, 1]
        res = (
            np.where(is_circle, np.hypot(dx, dy) - b[:, :, 0], dx * b[:, :, 0] + dy * b[:, :, 1])
            - r[:, None]
        )
        good &= np.abs(res).max(axis=1) <= 1e-10 * r + 1e-13 * (np.abs(x) + np.abs(y))
    return sol, good


def apollonius_roots(is_circle, a, b):
    """The disks tangent to three sides in closed form, for many triples: (k, 2, 3), (k, 2).

    Same sides as :func:`apollonius_many` (a line's equation ``(x - a).b = r``,
    a circle's ``|x - a| = b[0] + r``).  Squaring a circle's equation makes
    it ``|x - a|^2 = (r + rho)^2``; a line's, and the differences of two
    circles', are linear in (x, y, r).  So three lines give one solution,
    and otherwise two linear equations leave a line v0 + t d of (x, y, r)
    on which the first circle's quadratic has at most two roots: every disk
    tangent to the three sides in the region's way is one of them (Newton
    from a sample finds only the one near it); for three lines, the third
    line's plane meets that line once.  Returns the roots, in
    coordinates about the first circle's centre (or the first line's point)
    and then shifted back, and a mask of those that are real with r > 0;
    their precision is that of the elimination, to be polished by
    :func:`apollonius_many`.
    """
    is_circle = np.asarray(is_circle, dtype=bool)
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    k = len(a)
    out = np.full((k, 2, 3), np.nan)
    if not k:
        return out, np.zeros((k, 2), bool)
    with np.errstate(all="ignore"):
        # the first circle, or the first line if there is none
        c0 = np.where(is_circle.any(axis=1), is_circle.argmax(axis=1), 0)
        rows = np.arange(k)
        origin = a[rows, c0]
        loc = a - origin[:, None, :]
        scale = np.maximum(np.abs(loc).reshape(k, -1).max(axis=1), 1.0e-300)
        scale = np.where(is_circle.any(axis=1), np.maximum(scale, b[rows, c0, 0]), scale)
        loc = loc / scale[:, None, None]
        rho = np.where(is_circle, b[:, :, 0] / scale[:, None], 0.0)
        rho0 = rho[rows, c0]
        # the linear rows (coefficients of x, y, r; right-hand side): a line's own,
        # a circle's minus the first circle's (whose centre is the origin here)
        nx = np.where(is_circle, -2.0 * loc[:, :, 0], b[:, :, 0])
        ny = np.where(is_circle, -2.0 * loc[:, :, 1], b[:, :, 1])
        nr = np.where(is_circle, -2.0 * (rho - rho0[:, None]), -1.0)
        rhs = np.where(
            is_circle,
            rho**2 - rho0[:, None] ** 2 - (loc[:, :, 0] ** 2 + loc[:, :, 1] ** 2),
            b[:, :, 0] * loc[:, :, 0] + b[:, :, 1] * loc[:, :, 1],
        )
        coef = np.stack((nx, ny, nr), axis=2)
        # the two rows other than the first circle's (or line's)
        other = np.where(c0[:, None] == 0, [1, 2], np.where(c0[:, None] == 1, [0, 2], [0, 1]))
        r1 = coef[rows, other[:, 0]]
        r2 = coef[rows, other[:, 1]]
        h1, h2 = rhs[rows, other[:, 0]], rhs[rows, other[:, 1]]
        d = np.cross(r1, r2)
        g11, g12, g22 = (r1 * r1).sum(1), (r1 * r2).sum(1), (r2 * r2).sum(1)
        gram = g11 * g22 - g12 * g12
        # the point of least norm on both planes, then the line through it along d
        l1 = (h1 * g22 - h2 * g12) / gram
        l2 = (h2 * g11 - h1 * g12) / gram
        v0 = l1[:, None] * r1 + l2[:, None] * r2
        # three lines: where that line meets the first line's plane
        lines = ~is_circle.any(axis=1)
        first = coef[rows, c0]
        t_line = (rhs[rows, c0] - (first * v0).sum(1)) / (first * d).sum(1)
        # |(x, y)|^2 = (r + rho0)^2 on v0 + t d
        qa = d[:, 0] ** 2 + d[:, 1] ** 2 - d[:, 2] ** 2
        qb = v0[:, 0] * d[:, 0] + v0[:, 1] * d[:, 1] - (v0[:, 2] + rho0) * d[:, 2]
        qc = v0[:, 0] ** 2 + v0[:, 1] ** 2 - (v0[:, 2] + rho0) ** 2
        disc = qb * qb - qa * qc
        root = np.sqrt(np.maximum(disc, 0.0))
        # the stable pair of roots (one from the quotient), or the linear one
        big = -(qb + np.where(qb >= 0, root, -root))
        t1 = np.where(qa != 0, big / qa, -qc / (2.0 * qb))
        t2 = np.where(big != 0, qc / big, np.nan)
        real = (disc >= 0) & (gram > 1e-24 * g11 * g22)
        for j, t in enumerate((t1, t2)):
            out[:, j] = v0 + t[:, None] * d
            out[~real, j] = np.nan
        out[lines, 0] = v0[lines] + t_line[lines, None] * d[lines]
        out[lines, 1] = np.nan
        out[lines & ~(gram > 1e-24 * g11 * g22), 0] = np.nan
        out[:, :, :] *= scale[:, None, None]
        out[:, :, :2] += origin[:, None, :]
    ok = np.isfinite(out).all(axis=2) & (out[:, :, 2] > 0)
    return out, ok


def tangency_point_circles(o1, r1, o2, r2):
    """Tangency point of two externally tangent circles, on the line of centres.

    Weighted by the radii so that the point is accurate for very different
    radii (a tiny disk next to a huge one).
    """
    s = r1 / (r1 + r2)
    return (o1[0] + s * (o2[0] - o1[0]), o1[1] + s * (o2[1] - o1[1]))


def pole(o, rho, t1, t2):
    """Intersection of the tangents of circle (o, rho) at t1 and t2.

    This is the radical centre of the circle and the two circles tangent to it
    at t1 and t2 (the tangent at a tangency point is their radical axis).
    Returns None when the tangents are (nearly) parallel.
    """
    u1 = ((t1[0] - o[0]) / rho, (t1[1] - o[1]) / rho)
    u2 = ((t2[0] - o[0]) / rho, (t2[1] - o[1]) / rho)
    d = 1.0 + u1[0] * u2[0] + u1[1] * u2[1]
    if d <= 1e-12:
        return None
    return (o[0] + rho * (u1[0] + u2[0]) / d, o[1] + rho * (u1[1] + u2[1]) / d)


def radical_foot(o1, r1, o2, r2):
    """Where the radical axis of two circles crosses their line of centres."""
    dx, dy = o2[0] - o1[0], o2[1] - o1[1]
    d2 = dx * dx + dy * dy
    if d2 == 0.0:
        return None
    s = 0.5 * (1.0 + (r1 * r1 - r2 * r2) / d2)
    return (o1[0] + s * dx, o1[1] + s * dy)


def circumcentre(a, b, c):
    """Centre of the circle through three points (None if collinear)."""
    bx, by = b[0] - a[0], b[1] - a[1]
    cx, cy = c[0] - a[0], c[1] - a[1]
    d = 2.0 * (bx * cy - by * cx)
    if d == 0.0:
        return None
    b2 = bx * bx + by * by
    c2 = cx * cx + cy * cy
    return (a[0] + (cy * b2 - by * c2) / d, a[1] + (bx * c2 - cx * b2) / d)


def incentre(a, b, c):
    """Centre of the inscribed circle of triangle abc."""
    la = math.dist(b, c)
    lb = math.dist(a, c)
    lc = math.dist(a, b)
    s = la + lb + lc
    return ((la * a[0] + lb * b[0] + lc * c[0]) / s, (la * a[1] + lb * b[1] + lc * c[1]) / s)


def point_on_segment(a, b, p):
    """The point of segment ab's line nearest p, exactly on it for axis-parallel ab.

    On a slanted edge the projection is rounded to double precision (a few
    ulps off the line at most); the certificate reports that offset.
    """
    if a[0] == b[0]:
        return (float(a[0]), float(p[1]))
    if a[1] == b[1]:
        return (float(p[0]), float(a[1]))
    dx, dy = b[0] - a[0], b[1] - a[1]
    # project from the nearer end point: smaller operands, smaller rounding
    s = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)
    if s <= 0.5:
        return (float(a[0] + s * dx), float(a[1] + s * dy))
    s = 1.0 - s
    return (float(b[0] - s * dx), float(b[1] - s * dy))
