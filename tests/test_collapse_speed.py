"""The collapse pass's numpy kernels, rewritten for speed, against the plain ones they replace.

The removals' programme (:mod:`~nonobtuse.triangulation.simplify`'s
``_two_tips_block``, ``_feasible``, ``_programme``, ``_unfold``,
``_shapely_of``, ``_chain_cycles``, ``_pairs_at``) and the search's
reductions (``_across``) now read their tables flat with ``np.take``, reduce
short axes column by column and share the edges they compute; each must give
the very arrays the plain version gives.  The plain versions are kept here,
as they were, and compared on hand-built inputs (degenerate ones included)
and on the polygons of meshes that stage 2 assembles; the whole pass is
compared with the plain kernels swapped back in, and every mesh made here
goes through the exact verifier.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from shapes import assembled

import nonobtuse
from nonobtuse.triangulation import collapse as col
from nonobtuse.triangulation import simplify as simp

# --------------------------------------------------------------------------
# The plain kernels, as they were before the rewrite
# --------------------------------------------------------------------------


def plain_two_tips_block(corners):
    x, y = corners[:, :, 0], corners[:, :, 1]
    ux, uy = np.roll(x, 1, axis=1) - x, np.roll(y, 1, axis=1) - y
    vx, vy = np.roll(x, -1, axis=1) - x, np.roll(y, -1, axis=1) - y
    size = np.maximum(np.abs(x).max(axis=1), np.abs(y).max(axis=1))[:, None]
    blunt = (-(ux * vx + uy * vy) > 2e-3 * np.abs(ux * vy - uy * vx)) & (
        size * size < 1e20 * np.minimum(ux * ux + uy * uy, vx * vx + vy * vy)
    )
    marked = ~blunt
    d = marked.shape[1]
    count = marked.sum(axis=1)
    gap = d - 1 - marked[:, ::-1].argmax(axis=1) - marked.argmax(axis=1)
    return (count > 2) | ((count == 2) & (gap != 1) & (gap != d - 1))


def plain_shapely_of(ax, ay, bx, by, cx, cy, size):
    """The clear cases of _shapely_of as they were (the near ones go on as there)."""
    abx, aby, bcx, bcy, cax, cay = bx - ax, by - ay, cx - bx, cy - by, ax - cx, ay - cy
    ok = abx * (cy - ay) - aby * (cx - ax) > 0
    minus = [cax * abx + cay * aby, abx * bcx + aby * bcy, bcx * cax + bcy * cay]
    cross = [np.abs(cax * aby - cay * abx), np.abs(abx * bcy - aby * bcx)]
    cross.append(np.abs(bcx * cay - bcy * cax))
    rest = ok & ~((minus[0] < 0) & (minus[1] < 0) & (minus[2] < 0))
    shortest = np.minimum(
        np.minimum(abx * abx + aby * aby, bcx * bcx + bcy * bcy), cax * cax + cay * cay
    )
    blunt = (
        (minus[0] > 2e-3 * cross[0]) | (minus[1] > 2e-3 * cross[1]) | (minus[2] > 2e-3 * cross[2])
    ) & (size * size < 1e20 * shortest)
    return ok & ~(rest & blunt), rest & ~blunt


def plain_feasible(x, y):
    n_stars, d = x.shape
    gon = simp._gon(d)
    size = np.maximum(np.abs(x).max(axis=1), np.abs(y).max(axis=1))
    feasible = np.zeros((n_stars, d, d), dtype=bool)
    idx = np.arange(d - 1)
    feasible[:, idx, idx + 1] = True
    for i, k, j, row in gon.steps:
        cand = feasible[:, i[:, None], k] & feasible[:, k, j[:, None]]
        s, a, b = np.nonzero(cand)
        if len(s):
            t = gon.tri[row[a, b]]
            ti, tk, tj = t[:, 0], t[:, 1], t[:, 2]
            good = simp._shapely_of(
                x[s, ti], y[s, ti], x[s, tk], y[s, tk], x[s, tj], y[s, tj], size[s]
            )
            cand[s[~good], a[~good], b[~good]] = False
        feasible[:, i, j] = cand.any(axis=2)
    return feasible[:, 0, d - 1]


def plain_programme(allowed, d):
    n_stars = len(allowed)
    feasible = np.zeros((n_stars, d, d), dtype=bool)
    apex = np.zeros((n_stars, d, d), dtype=np.intp)
    idx = np.arange(d - 1)
    feasible[:, idx, idx + 1] = True
    for i, k, j, row in simp._gon(d).steps:
        cand = allowed[:, row] & feasible[:, i[:, None], k] & feasible[:, k, j[:, None]]
        feasible[:, i, j] = cand.any(axis=2)
        apex[:, i, j] = cand.argmax(axis=2) + i + 1
    return feasible[:, 0, d - 1], apex


def plain_chain_cycles(x, y):
    d = x.shape[1]
    srt = np.sort(x, axis=1)
    good = (srt[:, 1:] != srt[:, :-1]).all(axis=1)
    meets = y[:, :, None] == x[:, None, :]
    good &= meets.any(axis=1).all(axis=1)
    next_slot = meets.argmax(axis=2)
    rows = np.arange(len(x))
    slot = np.zeros((len(x), d), dtype=np.intp)
    for step in range(1, d):
        slot[:, step] = next_slot[rows, slot[:, step - 1]]
    order = np.take_along_axis(x, slot, axis=1)
    srt = np.sort(order, axis=1)
    good &= (y[rows, slot[:, -1]] == order[:, 0]) & (srt[:, 1:] != srt[:, :-1]).all(axis=1)
    return good, slot, order


def plain_pairs_at(a, t, cands, at, link, deg, dirty):
    u = cands[a]
    v = link[a, t]
    b = at[v]
    use = (v > u) & (deg[b] > 0) & (dirty[u] | dirty[v])
    a, b, u, t, v = (x[use] for x in (a, b, u, t, v))
    du, dv = deg[a], deg[b]
    size = du + dv - 4
    use = (size >= 3) & (size <= simp.MAX_PAIR)
    a, b, u, t, v, du, dv, size = (x[use] for x in (a, b, u, t, v, du, dv, size))
    i = (link[b] == u[:, None]).argmax(axis=1)
    q, p = link[a, (t + 1) % du], link[a, (t - 1) % du]
    use = (link[b, (i + 1) % dv] == p) & (link[b, (i - 1) % dv] == q)
    a, b, u, t, v, i, du, dv, size = (x[use] for x in (a, b, u, t, v, i, du, dv, size))
    groups = []
    for d in range(3, simp.MAX_PAIR + 1):
        sel = np.flatnonzero(size == d)
        if not len(sel):
            continue
        s = np.arange(d)[None, :]
        la, lb, ta, ib = a[sel, None], b[sel, None], t[sel, None], i[sel, None]
        da, db = du[sel, None], dv[sel, None]
        corners = np.where(
            s < da - 1, link[la, (ta + 1 + s) % da], link[lb, (ib + 2 + s - (da - 1)) % db]
        )
        srt = np.sort(corners, axis=1)
        simple = (srt[:, 1:] != srt[:, :-1]).all(axis=1)
        groups.append((u[sel][simple], v[sel][simple], corners[simple]))
    return groups


def plain_fan_score(xe, ye, ex, ey, elen, real, wx, wy, skip_a=None, skip_b=None):
    with np.errstate(divide="ignore", invalid="ignore"):
        ax = wx[:, :, None] - xe[:, None, :]
        ay = wy[:, :, None] - ye[:, None, :]
        rr = ax * ax + ay * ay
        r = np.sqrt(rr)
        ra, rb, rra = r[:, :, :-1], r[:, :, 1:], rr[:, :, :-1]
        ax, ay = ax[:, :, :-1], ay[:, :, :-1]
        e, f, g = ex[:, None, :], ey[:, None, :], elen[:, None, :]
        dot = e * ax + f * ay
        cross = e * ay - f * ax
        at_a = dot / (g * ra)
        at_b = (g * g - dot) / (g * rb)
        at_w = (rra - dot) / (ra * rb)
    if skip_a is not None:
        at_a = np.where(skip_a[:, None, :], np.inf, at_a)
        at_b = np.where(skip_b[:, None, :], np.inf, at_b)
    score = np.minimum(np.minimum(at_a, at_b), at_w)
    score = np.where(cross > 0, score, -np.inf)
    return np.where(real[:, None, :], score, np.inf).min(axis=2)


def plain_unfold(apex, d):
    out = [simp._walk(table, 0, d - 1) for table in apex.tolist()]
    return np.array(out, dtype=np.intp).reshape(len(apex), d - 2, 3)


# --------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------


def random_polygons(seed, n, d):
    """Polygons (n, d, 2): convex-ish rings, random ones, and degenerate ones mixed."""
    rng = np.random.default_rng(seed)
    angle = np.sort(rng.random((n, d)) * 2 * np.pi, axis=1)
    radius = 1 + 0.3 * rng.random((n, d))
    ring = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=2)
    ring[1::4] = rng.random((len(ring[1::4]), d, 2))  # tangled
    ring[2::8, 1] = ring[2::8, 0]  # a repeated corner
    ring[3::8, 2] = 0.5 * (ring[3::8, 1] + ring[3::8, 3])  # a straight angle
    # an edge far shorter than the polygon (1e-12), at a straight angle
    ring[4::8, 1] = ring[4::8, 0] + 1e-12 * (ring[4::8, 2] - ring[4::8, 0])
    ring[5::8] = np.round(ring[5::8] * 4) / 4  # right angles, ties
    ring[6::8] *= 1e-9  # tiny
    ring[7::8] += 1e6  # far off
    return ring


def first_round_links(region):
    """The links of collapse's first round on ``region``'s assembled mesh: (points, deg, link)."""
    _, pts, tris, _, protected = assembled(region)
    n = len(pts)
    by_point, first = simp._corner_index(tris, n)
    flagged = simp._in_degenerate(tris, n)
    boundary = simp._on_boundary(tris, n)
    deg, link = col._links(tris, by_point, first, ~protected & ~flagged & ~boundary)
    return pts, deg, link


@pytest.fixture(scope="module")
def mesh_polygons():
    """The removals' polygons of a round on an assembled mesh, by size: (xy, corners)."""
    pts, deg, link = first_round_links(shapes.grid_holes())
    n = len(pts)
    out = {}
    for _, _, corners in col._pair_polygons(deg, link, np.ones(n, bool)):
        out.setdefault(corners.shape[1], []).append(corners)
    for d in range(3, simp.MAX_STAR + 1):
        out.setdefault(d, []).append(link.of(np.flatnonzero(deg == d))[:, :d])
    return pts, {d: np.concatenate(c) for d, c in out.items() if sum(map(len, c))}


# --------------------------------------------------------------------------
# The kernels
# --------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(5000, 2), (5000, 7), (3000, 4, 12), (10, 7), (4000, 17)])
def test_across_is_the_reduction(shape):
    rng = np.random.default_rng(len(shape))
    marked = rng.random(shape) < 0.3
    assert np.array_equal(simp._across(np.logical_or, marked), marked.any(axis=-1))
    assert np.array_equal(simp._across(np.logical_and, ~marked), (~marked).all(axis=-1))
    assert np.array_equal(simp._count(marked), marked.sum(axis=-1))
    values = rng.standard_normal(shape)
    values[values > 2] = np.inf
    values[values < -2] = np.nan
    for ufunc in (np.maximum, np.minimum):
        got, want = simp._across(ufunc, values), ufunc.reduce(values, axis=-1)
        assert np.array_equal(got, want, equal_nan=True)


@pytest.mark.parametrize("d", [4, 5, 7, 12])
def test_two_tips_as_plain(d, mesh_polygons):
    corners = random_polygons(d, 4000, d)
    got = simp._two_tips_block(corners)
    assert np.array_equal(got, plain_two_tips_block(corners))
    assert 0 < got.sum() < len(got)
    xy, polygons = mesh_polygons
    c = xy[polygons.get(d, np.zeros((0, d), dtype=np.intp))]
    assert np.array_equal(simp._two_tips_block(c), plain_two_tips_block(c))


def test_shapely_of_as_plain():
    rng = np.random.default_rng(7)
    p = rng.random((60000, 6))
    p[::3, 4] = p[::3, 0] + 0.5 * (p[::3, 2] - p[::3, 0])  # nearly straight
    p[1::3, 3] = p[1::3, 1]
    p[1::3, 4] = p[1::3, 0]  # right angles at b
    p[2::9] = np.round(p[2::9] * 8) / 8  # exact right angles and degenerate ones
    for scale in (1e-9, 1.0, 1e7):
        q = p * scale
        size = np.abs(q).max(axis=1)
        got = simp._shapely_of(*q.T, size)
        clear, near = plain_shapely_of(*q.T, size)
        # the clear cases are decided alike, the near ones by the same code after
        assert np.array_equal(got[~near], clear[~near])
        assert near.any() and got.any() and not got.all()


@pytest.mark.parametrize("d", [4, 6, 8, 10])
def test_feasible_and_the_programme_as_plain(d, mesh_polygons):
    xy, polygons = mesh_polygons
    for corners in (random_polygons(d, 3000, d), xy[polygons[d][:3000]]):
        assert len(corners) > 100
        x, y = corners[:, :, 0], corners[:, :, 1]
        got = simp._feasible(x, y)
        assert np.array_equal(got, plain_feasible(x, y))
        allowed = simp._shapely(x, y, simp._gon(d).tri) & simp._clear_of_star(corners)
        found, apex = simp._programme(allowed, d)
        want_found, want_apex = plain_programme(allowed, d)
        assert np.array_equal(found, want_found) and np.array_equal(apex, want_apex)
    assert got.any()


@pytest.mark.parametrize("d", [3, 4, 7, 12])
@pytest.mark.parametrize("n", [5, 2000])
def test_unfold_lists_the_walk(d, n):
    rng = np.random.default_rng(d * n)
    apex = np.zeros((n, d, d), dtype=np.intp)
    for i in range(d):
        for j in range(i + 2, d):
            apex[:, i, j] = rng.integers(i + 1, j, n)
    got = simp._unfold(apex, d)
    want = [simp._walk(table, 0, d - 1) for table in apex.tolist()]
    assert got.tolist() == [[list(t) for t in w] for w in want]


@pytest.mark.parametrize("d", [3, 5, 9, 12])
def test_chain_cycles_as_plain(d):
    rng = np.random.default_rng(d)
    n = 6000
    labels = np.argsort(rng.random((n, 40)), axis=1)[:, :d]
    x, y = labels.copy(), np.roll(labels, -1, axis=1)
    h = max(1, d // 2)
    y[1::5, :h] = np.roll(labels[1::5, :h], -1, axis=1)  # two cycles
    y[1::5, h:] = np.roll(labels[1::5, h:], -1, axis=1)
    y[2::5, 0] = 99  # a head
    x[3::5, 1] = x[3::5, 0]  # a corner twice
    x[4::10] = rng.integers(0, 6, (len(x[4::10]), d))  # anything
    y[4::10] = rng.integers(0, 6, (len(y[4::10]), d))
    perm = np.argsort(rng.random((n, d)), axis=1)
    x, y = np.take_along_axis(x, perm, axis=1), np.take_along_axis(y, perm, axis=1)
    got, want = simp._chain_cycles(x, y), plain_chain_cycles(x, y)
    assert all(np.array_equal(g, w) for g, w in zip(got, want, strict=True))
    assert 0 < got[0].sum() < n


def test_pairs_as_plain():
    pts, deg, link = first_round_links(shapes.spiral())
    n = len(pts)
    cands = np.flatnonzero(deg > 0)
    at = np.full(n, -1, dtype=np.intp)
    at[cands] = np.arange(len(cands))
    degrees = np.append(deg[cands], 0)
    links = link.of(cands)
    for seed in range(3):
        dirty = np.random.default_rng(seed).random(n) < 0.5
        a, t = np.nonzero(links >= 0)
        got = simp._pairs_at(a, t, cands, at, links, degrees, dirty)
        want = plain_pairs_at(a, t, cands, at, links, degrees, dirty)
        assert len(got) == len(want) > 3
        for g, w in zip(got, want, strict=True):
            assert all(np.array_equal(p, q) for p, q in zip(g, w, strict=True))


def test_fan_score_as_plain():
    rng = np.random.default_rng(3)
    s, k, d = 700, 8, 7
    count = rng.integers(4, d + 1, s)
    corners = random_polygons(11, s, d)
    corners[:, :, 0][np.arange(d)[None, :] >= count[:, None]] = np.nan  # (padding)
    xy = corners.reshape(-1, 2)
    xe, ye = col._wrapped(xy, np.arange(s * d).reshape(s, d), count)
    (_, _), (ex, ey, elen), _, _ = col._turns(xe, ye, count)
    real = np.arange(d)[None, :] < count[:, None]
    wx = xe[:, :1] + rng.standard_normal((s, k))
    wy = ye[:, :1] + rng.standard_normal((s, k))
    wx[:, 0], wy[:, 0] = xe[:, 1], ye[:, 1]  # on a corner
    skip_a = rng.random((s, d)) < 0.2
    skip_b = rng.random((s, d)) < 0.2
    for skip in ((), (skip_a, skip_b)):
        got = col._fan_score(xe, ye, ex, ey, elen, real, wx, wy, *skip)
        want = plain_fan_score(xe, ye, ex, ey, elen, real, wx, wy, *skip)
        # equal, but for the sign of a zero (which no decision sees)
        assert np.array_equal(got, want)
        assert (got >= 0).any() and np.isneginf(got).any()


# --------------------------------------------------------------------------
# The pass
# --------------------------------------------------------------------------


def test_solve_polygons_without_the_ears_as_one_by_one(mesh_polygons):
    xy, polygons = mesh_polygons
    total = 0
    for d in (4, 5, 6, 9):
        corners = polygons[d][:1500]
        found, new = simp._solve_polygons(xy, corners)
        want_found, want_new = [], []
        for p, row in enumerate(corners.tolist()):
            tris = simp._triangulate_polygon(xy[row, 0].tolist(), xy[row, 1].tolist())
            if tris is not None:
                want_found.append(p)
                want_new.append(tuple(row[c] for t in tris for c in t))
        assert found.tolist() == want_found and new == want_new
        total += len(found)
        stars = xy[corners[simp._two_tips_block(xy[corners])]]
        with_ears, without = simp._solve_stars(stars), simp._solve_stars(stars, ears=False)
        assert all(np.array_equal(a, b) for a, b in zip(with_ears, without, strict=True))
    assert total > 10


@pytest.mark.parametrize("shape", ["five_holes", "comb", "spiral", "grid_holes"])
def test_collapse_as_with_the_plain_kernels(shape, monkeypatch):
    reg, pts, tris, kinds, protected = assembled(getattr(shapes, shape)())
    got = col.collapse(pts, tris, kinds, protected)
    with monkeypatch.context() as m:
        m.setattr(simp, "_two_tips_block", plain_two_tips_block)
        m.setattr(simp, "_feasible", plain_feasible)
        m.setattr(simp, "_programme", plain_programme)
        m.setattr(simp, "_chain_cycles", plain_chain_cycles)
        m.setattr(simp, "_pairs_at", plain_pairs_at)
        m.setattr(simp, "_across", lambda ufunc, a: ufunc.reduce(a, axis=-1))
        m.setattr(simp, "_unfold", plain_unfold)
        want = col.collapse(pts, tris, kinds, protected)
    assert got[0].tobytes() == want[0].tobytes()
    assert np.array_equal(got[1], want[1]) and list(got[2]) == list(want[2])
    cert = nonobtuse.verify(reg, got[0], got[1])
    assert cert.valid, cert.summary()
    assert len(got[1]) < len(tris)
