"""Exact sign predicates and exact sums on float64 data, vectorised.

Every predicate here answers the sign of a polynomial in the input doubles
*exactly*: no tolerance is involved.  Each is an adaptive cascade in the spirit
of Shewchuk (*Adaptive precision floating-point arithmetic and fast robust
geometric predicates*, 1997), written for whole numpy arrays at once:

1. **Sign shortcut.**  The expressions are ``t1 + t2`` with ``t1``, ``t2``
   products of two coordinate differences.  Rounding is monotone and keeps
   zero, so the float difference ``fl(a - b)`` has the sign of ``a - b`` and the
   float product has the sign of the exact product.  When ``t1`` and ``t2`` do
   not have strictly opposite signs there is no cancellation and the sign of
   the float result is exact.  This settles exact zeros (axis-parallel edges,
   right angles of structured grids) at the cost of a comparison.
2. **Static filter.**  Otherwise the float result ``det`` has the exact sign when
   ``|det| > (3 + 16 eps) eps (|t1| + |t2|)`` with ``eps = 2**-53``
   (Shewchuk's ``ccwerrboundA``; the bound covers the two rounded differences
   of each product, the two rounded products and the final rounded sum, and
   the rounding of the bound itself).
3. **Exact expansions.**  Rows that fail the filter are recomputed exactly with
   error-free transformations: each difference becomes ``h + t`` (Knuth's
   two-sum), each product of such pairs becomes a sum of doubles (Dekker's
   two-product with Veltkamp's split), and the terms are accumulated into a
   nonoverlapping expansion (Shewchuk's grow-expansion) whose largest component
   carries the sign.  When every difference is exact (or a factor is exactly
   zero) only four terms are needed.
4. **Rational fallback.**  The error-free transformations need the data away
   from overflow and underflow.  Rows with a nonzero coordinate outside
   ``[2**-400, 2**400]`` in magnitude skip stages 1 to 3 and are evaluated with
   :class:`fractions.Fraction` (exact, slow, and never met in practice).

In that safe range every coordinate is an integer multiple of ``2**-452``, so
differences, products and their rounding errors are multiples of ``2**-904``:
nothing underflows, and nothing overflows either, which is what the error
analysis of stages 1 to 3 assumes.

:func:`twice_area_sum` and :func:`twice_area_ring` sum signed twice-areas
exactly: every cross product ``x1*y2 - y1*x2`` is split into four doubles by
two-product, and the doubles are summed exactly by :func:`exact_sum`, which
writes each as ``M * 2**e`` with a 53-bit integer ``M``, splits ``M`` into 27-
and 26-bit halves and adds the halves per exponent with ``np.bincount`` (the
running sums stay below ``2**53``, so the float accumulation is exact).  The
exact results are :class:`fractions.Fraction` values with a power-of-two
denominator.  Cost: about 100 array operations per triangle, a second or so
per million triangles.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

__all__ = [
    "CCW_ERRBOUND_A",
    "dot_sign",
    "dot_sign_vectors",
    "exact_sum",
    "orient2d",
    "orient2d_exact",
    "twice_area_ring",
    "twice_area_sum",
    "two_diff",
    "two_product",
    "two_sum",
]

_EPS = 2.0**-53
#: Shewchuk's ``ccwerrboundA``: relative error bound of the float determinant.
CCW_ERRBOUND_A = (3.0 + 16.0 * _EPS) * _EPS
_SPLITTER = 2.0**27 + 1.0
_SAFE_MAX = 2.0**400
_SAFE_MIN = 2.0**-400
# np.bincount accumulates float weights; 2**24 halves of at most 2**27 stay below 2**53.
_SUM_CHUNK = 2**24


# --------------------------------------------------------------------------
# error-free transformations (valid elementwise, barring overflow/underflow)
# --------------------------------------------------------------------------


def two_sum(a, b):
    """Return ``(s, e)`` with ``s = fl(a + b)`` and ``a + b = s + e`` exactly (Knuth)."""
    s = a + b
    bv = s - a
    av = s - bv
    return s, (a - av) + (b - bv)


def two_diff(a, b):
    """Return ``(d, e)`` with ``d = fl(a - b)`` and ``a - b = d + e`` exactly."""
    d = a - b
    bv = a - d
    av = d + bv
    return d, (a - av) + (bv - b)


def _split(a):
    # Veltkamp's split: a = hi + lo, each half fits in 26 bits.
    c = _SPLITTER * a
    big = c - a
    hi = c - big
    return hi, a - hi


def two_product(a, b):
    """Return ``(p, e)`` with ``p = fl(a * b)`` and ``a * b = p + e`` exactly (Dekker).

    Requires ``|a|, |b| <= 2**995`` and no underflow of the error term, which
    holds for inputs built from coordinates in the safe range of this module.
    """
    p = a * b
    ahi, alo = _split(a)
    bhi, blo = _split(b)
    err1 = p - ahi * bhi
    err2 = err1 - alo * bhi
    err3 = err2 - ahi * blo
    return p, alo * blo - err3


def _expansion_sign(columns):
    """Exact sign of the sum of the given columns (1-D arrays of equal length).

    Grow-expansion (Shewchuk, Theorem 10) turns the terms into a nonoverlapping
    expansion in increasing order of magnitude (zeros interspersed); the sign
    of such an expansion is the sign of its last nonzero component.
    """
    expansion = [columns[0]]
    for b in columns[1:]:
        q = b
        grown = []
        for comp in expansion:
            q, h = two_sum(q, comp)
            grown.append(h)
        grown.append(q)
        expansion = grown
    stack = np.stack(expansion)
    nonzero = stack != 0
    last = stack.shape[0] - 1 - np.argmax(nonzero[::-1], axis=0)
    return np.sign(stack[last, np.arange(stack.shape[1])]).astype(np.int8)


def _in_safe_range(*coords):
    safe = np.ones(coords[0].shape, dtype=bool)
    for c in coords:
        a = np.abs(c)
        safe &= (a <= _SAFE_MAX) & ((a >= _SAFE_MIN) | (c == 0))
    return safe


# --------------------------------------------------------------------------
# the shared kernel: sign of (u1 - u2)(v1 - v2) + s (w1 - w2)(z1 - z2)
# --------------------------------------------------------------------------


def _sign_two_products(u1, u2, v1, v2, w1, w2, z1, z2, negate):
    """Exact sign of ``(u1-u2)*(v1-v2) + s*(w1-w2)*(z1-z2)``, ``s = -1 if negate else 1``.

    All arguments are 1-D float64 arrays of one length; returns int8 signs.
    """
    with np.errstate(all="ignore"):  # unsafe rows may overflow; they are redone below
        t1 = (u1 - u2) * (v1 - v2)
        t2 = (w1 - w2) * (z1 - z2)
        if negate:
            t2 = -t2
        det = t1 + t2
        out = np.nan_to_num(np.sign(det)).astype(np.int8)

    safe = _in_safe_range(u1, u2, v1, v2, w1, w2, z1, z2)
    # Stage 1: no cancellation, so the float sign is the exact sign.
    settled = np.sign(t1) * np.sign(t2) >= 0
    # Stage 2: Shewchuk's static filter.
    unsettled = ~settled
    bound = CCW_ERRBOUND_A * (np.abs(t1[unsettled]) + np.abs(t2[unsettled]))
    settled[unsettled] = np.abs(det[unsettled]) > bound
    settled &= safe

    todo = np.flatnonzero(~settled & safe)
    if todo.size:
        args = [x[todo] for x in (u1, u2, v1, v2, w1, w2, z1, z2)]
        out[todo] = _sign_expansion_stage(*args, negate=negate)

    for i in np.flatnonzero(~safe):
        out[i] = _sign_fraction(u1[i], u2[i], v1[i], v2[i], w1[i], w2[i], z1[i], z2[i], negate)
    return out


def _sign_expansion_stage(u1, u2, v1, v2, w1, w2, z1, z2, *, negate):
    hu, tu = two_diff(u1, u2)
    hv, tv = two_diff(v1, v2)
    hw, tw = two_diff(w1, w2)
    hz, tz = two_diff(z1, z2)
    # A product is a single two-product when both differences are exact or
    # one factor is exactly zero (then the other's rounding is irrelevant).
    simple = (((tu == 0) & (tv == 0)) | (hu == 0) | (hv == 0)) & (
        ((tw == 0) & (tz == 0)) | (hw == 0) | (hz == 0)
    )
    s = -1.0 if negate else 1.0
    out = np.empty(u1.shape, dtype=np.int8)

    k = np.flatnonzero(simple)
    if k.size:
        p1, e1 = two_product(hu[k], hv[k])
        p2, e2 = two_product(hw[k], hz[k])
        out[k] = _expansion_sign([e1, p1, s * e2, s * p2])

    k = np.flatnonzero(~simple)
    if k.size:
        cols = []
        for (ah, at, bh, bt), sign in (
            ((hu[k], tu[k], hv[k], tv[k]), 1.0),
            ((hw[k], tw[k], hz[k], tz[k]), s),
        ):
            for x, y in ((at, bt), (at, bh), (ah, bt), (ah, bh)):
                p, e = two_product(x, y)
                cols.extend((sign * e, sign * p))
        out[k] = _expansion_sign(cols)
    return out


def _fraction_value(u1, u2, v1, v2, w1, w2, z1, z2, negate):
    F = Fraction
    first = (F(float(u1)) - F(float(u2))) * (F(float(v1)) - F(float(v2)))
    second = (F(float(w1)) - F(float(w2))) * (F(float(z1)) - F(float(z2)))
    return first - second if negate else first + second


def _sign_fraction(*args):
    value = _fraction_value(*args)
    return (value > 0) - (value < 0)


def _xy(*arrays):
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in arrays))
    shape = arrays[0].shape
    if shape[-1:] != (2,):
        raise ValueError(f"points must have shape (..., 2), got {shape}")
    flat = [a.reshape(-1, 2) for a in arrays]
    return shape[:-1], [(f[:, 0], f[:, 1]) for f in flat]


# --------------------------------------------------------------------------
# public predicates
# --------------------------------------------------------------------------


def orient2d(a, b, c):
    """Exact orientation of the triangles ``(a, b, c)``.

    Parameters
    ----------
    a, b, c : array_like of shape (..., 2)
        Points (broadcast against each other), finite float64.

    Returns
    -------
    numpy.ndarray of int8
        ``+1`` where ``c`` lies left of the directed line ``ab`` (counter-
        clockwise), ``-1`` right of it, ``0`` exactly on it.  The determinant is
        ``(ax - cx)(by - cy) - (ay - cy)(bx - cx)``, decided by the cascade in
        the module docstring (float first, error bound ``(3 + 16 eps) eps``
        times the sum of the two products' magnitudes, exact where uncertain).

    Examples
    --------
    >>> orient2d([[0, 0], [0, 0]], [[1, 0], [1, 1]], [[0, 1], [2, 2]]).tolist()
    [1, 0]
    >>> p, q, r = (0.5, 0.5000000000000008), (12.0, 12.0), (24.0, 24.0)
    >>> (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])  # naive float: "collinear"
    0.0
    >>> int(orient2d(p, q, r))
    1
    """
    shape, ((ax, ay), (bx, by), (cx, cy)) = _xy(a, b, c)
    out = _sign_two_products(ax, cx, by, cy, ay, cy, bx, cx, negate=True)
    return out.reshape(shape)


def dot_sign(a, b, c):
    """Exact sign of ``(a - b) . (c - b)``: the angle at ``b`` of the triangle ``abc``.

    ``-1`` means the angle at ``b`` is obtuse, ``0`` exactly right, ``+1`` acute.
    Same error bound and cascade as :func:`orient2d`.

    Examples
    --------
    >>> dot_sign([[1, 0], [1, 0]], [[0, 0], [0, 0]], [[0, 1], [-1e-300, 1]]).tolist()
    [0, -1]
    """
    shape, ((ax, ay), (bx, by), (cx, cy)) = _xy(a, b, c)
    out = _sign_two_products(ax, bx, cx, bx, ay, by, cy, by, negate=False)
    return out.reshape(shape)


def dot_sign_vectors(p, q, r, s):
    """Exact sign of ``(q - p) . (s - r)``: whether two directions agree."""
    shape, ((px, py), (qx, qy), (rx, ry), (sx, sy)) = _xy(p, q, r, s)
    out = _sign_two_products(qx, px, sx, rx, qy, py, sy, ry, negate=False)
    return out.reshape(shape)


def orient2d_exact(a, b, c) -> list[Fraction]:
    """Exact orientation determinants as fractions (slow; for a few points only)."""
    _, ((ax, ay), (bx, by), (cx, cy)) = _xy(a, b, c)
    return [
        _fraction_value(ax[i], cx[i], by[i], cy[i], ay[i], cy[i], bx[i], cx[i], True)
        for i in range(ax.size)
    ]


# --------------------------------------------------------------------------
# exact sums
# --------------------------------------------------------------------------


def _exact_sum_scaled(values) -> tuple[int, int]:
    """Return ``(N, E)`` with ``sum(values) == N * 2**E`` exactly (finite input)."""
    v = np.asarray(values, dtype=np.float64).ravel()
    v = v[v != 0]
    if v.size == 0:
        return 0, 0
    mant, expo = np.frexp(v)
    big = np.ldexp(mant, 53).astype(np.int64)  # exact: |big| < 2**53
    expo = expo.astype(np.int64) - 53
    emin = int(expo.min())
    bucket = expo - emin
    hi = (big >> 26).astype(np.float64)  # floor; |hi| <= 2**27
    lo = (big & ((1 << 26) - 1)).astype(np.float64)  # 0 <= lo < 2**26
    total = 0
    for start in range(0, v.size, _SUM_CHUNK):
        sl = slice(start, start + _SUM_CHUNK)
        shi = np.bincount(bucket[sl], weights=hi[sl])
        slo = np.bincount(bucket[sl], weights=lo[sl])
        for k in np.flatnonzero((shi != 0) | (slo != 0)):
            total += ((int(shi[k]) << 26) + int(slo[k])) << int(k)
    return total, emin


def _as_fraction(n: int, e: int) -> Fraction:
    return Fraction(n << e) if e >= 0 else Fraction(n, 1 << -e)


def exact_sum(values) -> Fraction:
    """Exact sum of finite float64 values, as a :class:`~fractions.Fraction`.

    Examples
    --------
    >>> exact_sum([1e100, 1.0, -1e100, 2.0**-60]) == 1 + Fraction(1, 2**60)
    True
    """
    return _as_fraction(*_exact_sum_scaled(values))


def _cross_terms(x1, y1, x2, y2):
    # x1*y2 - y1*x2 as four doubles with an exact sum.
    p1, e1 = two_product(x1, y2)
    p2, e2 = two_product(y1, x2)
    return [p1, e1, -p2, -e2]


def _scaled_ints(coords):
    """Python ints ``X`` and exponent ``E`` with ``coords == X * 2**E`` exactly."""
    c = np.asarray(coords, dtype=np.float64)
    mant, expo = np.frexp(c)
    big = np.ldexp(mant, 53).astype(np.int64)
    expo = expo.astype(np.int64) - 53
    nz = big != 0
    emin = int(expo[nz].min()) if nz.any() else 0
    shift = np.where(nz, expo - emin, 0)
    ints = np.empty(c.shape, dtype=object)
    flat = ints.reshape(-1)
    for i, (m, s) in enumerate(zip(big.ravel().tolist(), shift.ravel().tolist(), strict=True)):
        flat[i] = m << s
    return ints, emin


def twice_area_sum(points, triangles, *, chunk: int = 2**19) -> Fraction:
    """Exact sum of the signed twice-areas of the triangles.

    Uses ``2 area(abc) = a x b + b x c + c x a`` (cross products of position
    vectors), each product split into doubles by :func:`two_product`, summed by
    :func:`exact_sum`.  Coordinates outside the safe range fall back to Python
    integers (``points = X * 2**E``) in numpy object arrays.

    Examples
    --------
    >>> pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.1, 0.7]]
    >>> twice_area_sum(pts, [[0, 1, 2], [0, 2, 3]]) == twice_area_ring(pts)
    True
    """
    pts = np.asarray(points, dtype=np.float64)
    tris = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    x, y = pts[:, 0], pts[:, 1]
    if not bool(_in_safe_range(x, y).all()):
        xi, ex = _scaled_ints(x)
        yi, ey = _scaled_ints(y)
        total = 0
        for i, j in ((0, 1), (1, 2), (2, 0)):
            a, b = tris[:, i], tris[:, j]
            total += int((xi[a] * yi[b] - yi[a] * xi[b]).sum())
        return _as_fraction(total, ex + ey)
    parts = []
    for start in range(0, len(tris), chunk):
        t = tris[start : start + chunk]
        terms = []
        for i, j in ((0, 1), (1, 2), (2, 0)):
            a, b = t[:, i], t[:, j]
            terms.extend(_cross_terms(x[a], y[a], x[b], y[b]))
        parts.append(_exact_sum_scaled(np.concatenate(terms)))
    if not parts:
        return Fraction(0)
    exp = min(e for _, e in parts)
    num = sum(n << (e - exp) for n, e in parts)
    return _as_fraction(num, exp)


def twice_area_ring(ring) -> Fraction:
    """Exact signed twice-area of a closed ring (shoelace formula), positive if CCW.

    The ring is given without repeating its first vertex.
    """
    r = np.asarray(ring, dtype=np.float64).reshape(-1, 2)
    if len(r) < 3:
        return Fraction(0)
    nxt = np.roll(r, -1, axis=0)
    x1, y1, x2, y2 = r[:, 0], r[:, 1], nxt[:, 0], nxt[:, 1]
    if not bool(_in_safe_range(x1, y1).all()):
        total = sum(
            (Fraction(float(a)) * Fraction(float(d)) - Fraction(float(b)) * Fraction(float(c)))
            for a, b, c, d in zip(x1, y1, x2, y2, strict=True)
        )
        return Fraction(total)
    return exact_sum(np.concatenate(_cross_terms(x1, y1, x2, y2)))
