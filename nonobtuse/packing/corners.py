"""Stage 1a: disks at the corners of P and at point holes (paper Section 3, Fig. 2).

At each convex vertex one disk tangent to both edges; at each reflex vertex two
disks of equal radius, tangent to the edges and to the angle bisector (so they
touch each other on the bisector); at a vertex with a 180-degree angle one disk
tangent to the edge line at the vertex itself, which makes the vertex a
tangency point of the packing; a disk centred on each point hole.

Every corner disk belongs to a one-parameter family ``centre = v + r * a``
(a homothety from the vertex v), so "as large as safely possible" is decided
per vertex by a first-hit computation: the radius at which the growing disk
first touches a non-incident edge, vertex or point hole.  We take a fixed
fraction of that radius (room for the disks at the feature it hit) capped so
that tangency points stay within the nearer half of each incident edge, then
shrink pairs that still overlap.  Shrinking a corner disk moves it into the
corner region it already covers, so it never creates a new conflict: one pass
suffices.  Candidate features come from shapely STRtree queries (split into
tiles on long thin inputs, :class:`TiledTree`), so the cost is near-linear in n.

Then :func:`tighten_edges` grows disks until the two disks at the ends of an
edge touch, where their other edges, the first-hit bound and the order of the
tangency points on each edge allow it (the packing then has fewer sides), and
:func:`shared_corner_disks` gives the two convex corners of a short edge one
disk tangent to three edges (two sides fewer).  The paper isolates each vertex
by one or two disks; nothing in its Section 4 needs the disks of different
vertices to differ, and a shared disk's corner regions are still triangulated
by two right triangles each.

Everything here works on arrays; the two greedy passes keep a loop over the
edges, but do their floating point work in bulk beforehand wherever it does not
depend on the choices made before (:func:`_untouched_growth`,
:func:`_shared_disk_room`).  The results are bit-identical to the vertex by
vertex code: the same IEEE operations in the same order, and ``math.hypot``,
``math.dist``, ``math.atan2`` and ``pow`` where that code used them (numpy's
``hypot``, ``arctan2`` and ``x * x`` may differ in the last bit).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import shapely

from .arcpolygon import disk_boxes

#: fraction of the first-hit radius used for corner disks
HIT_FRACTION = 0.5
#: tangency points stay within this fraction of each incident edge
EDGE_FRACTION = 0.45
#: corner disks may grow to this many times their capped radius to touch a neighbour
GROW_LIMIT = 4.0
#: fraction of the clearance used for point-hole disks
POINT_FRACTION = 0.5

CONVEX, REFLEX, STRAIGHT = 0, 1, 2
TWO_PI = 2.0 * math.pi
#: convex corners turning less than this are handled as 180-degree corners
NEAR_STRAIGHT = 1e-7


def _exact_turn_sign(p, q, r):
    """Exact sign of the cross product (q - p) x (r - q)."""
    px, py = Fraction(p[0]), Fraction(p[1])
    qx, qy = Fraction(q[0]), Fraction(q[1])
    rx, ry = Fraction(r[0]), Fraction(r[1])
    v = (qx - px) * (ry - qy) - (qy - py) * (rx - qx)
    return (v > 0) - (v < 0)


class CornerFamilies:
    """Vectorised description of the corner disks of every vertex.

    For vertex i: ``kind[i]`` (CONVEX, REFLEX, STRAIGHT); ``a1[i]``, ``a2[i]``
    centre offsets per unit radius (a2 only for REFLEX); ``g_in[i]``,
    ``g_out[i]`` tangency offsets on the incoming / outgoing edge per unit
    radius; ``g_mid[i]`` the tangency of the reflex pair on the bisector.
    """

    def __init__(self, verts, prev, nxt):
        d_in = verts - prev
        d_out = nxt - verts
        self.len_in = np.hypot(*d_in.T)
        self.len_out = np.hypot(*d_out.T)
        d_in = d_in / self.len_in[:, None]
        d_out = d_out / self.len_out[:, None]
        n_in = np.column_stack((-d_in[:, 1], d_in[:, 0]))
        n_out = np.column_stack((-d_out[:, 1], d_out[:, 0]))
        cross = d_in[:, 0] * d_out[:, 1] - d_in[:, 1] * d_out[:, 0]
        dot = np.einsum("ij,ij->i", d_in, d_out)
        sign = np.sign(cross).astype(int)
        turn = np.arctan2(cross, dot)
        theta = math.pi - turn  # interior angle
        self.theta = theta
        # decide near-collinear corners exactly: a 180-degree corner is special
        unsure = np.nonzero(np.abs(cross) < 1e-9)[0]
        for i in unsure:
            sign[i] = _exact_turn_sign(prev[i], verts[i], nxt[i])
        kind = np.where(sign > 0, CONVEX, np.where(sign < 0, REFLEX, STRAIGHT))
        # A convex corner that turns by less than NEAR_STRAIGHT radians would put
        # its tangency points within rounding of the vertex (at distance r * turn / 2)
        # and make slivers; it is treated as a 180-degree corner instead, the disk
        # tangent at the vertex along the bisector: both angles there stay
        # acute and the disk leaves the edges' lines by r * turn^2 / 8 at most.
        kind = np.where((kind == CONVEX) & (turn < NEAR_STRAIGHT), STRAIGHT, kind)
        # a 360-degree spike cannot occur in a valid region
        self.kind = kind
        b = n_in + n_out
        b /= np.hypot(*b.T)[:, None]
        n = len(verts)
        self.a1 = np.zeros((n, 2))
        self.a2 = np.zeros((n, 2))
        self.g_in = np.zeros((n, 2))
        self.g_out = np.zeros((n, 2))
        self.g_mid = np.zeros((n, 2))
        cv = kind == CONVEX
        h = 0.5 * theta[cv]
        self.a1[cv] = b[cv] / np.sin(h)[:, None]
        self.g_in[cv] = -d_in[cv] / np.tan(h)[:, None]
        self.g_out[cv] = d_out[cv] / np.tan(h)[:, None]
        rf = kind == REFLEX
        q = 0.25 * theta[rf]
        w1 = -d_in[rf] + b[rf]
        w1 /= np.hypot(*w1.T)[:, None]
        w2 = b[rf] + d_out[rf]
        w2 /= np.hypot(*w2.T)[:, None]
        self.a1[rf] = w1 / np.sin(q)[:, None]
        self.a2[rf] = w2 / np.sin(q)[:, None]
        self.g_in[rf] = -d_in[rf] / np.tan(q)[:, None]
        self.g_out[rf] = d_out[rf] / np.tan(q)[:, None]
        self.g_mid[rf] = b[rf] / np.tan(q)[:, None]
        st = kind == STRAIGHT
        self.a1[st] = b[st]

    def radius_cap(self):
        """Largest radius keeping each disk's footprint in the nearer part of each edge.

        The footprint of a disk tangent to an edge is the stretch of the edge
        under it, [s - r, s + r] around its tangency point at distance s from
        the vertex.  Keeping it within :data:`EDGE_FRACTION` of the edge makes
        the disks of the two ends of an edge disjoint.
        """
        gi = np.hypot(*self.g_in.T)
        go = np.hypot(*self.g_out.T)
        return EDGE_FRACTION * np.minimum(self.len_in / (gi + 1.0), self.len_out / (go + 1.0))


def first_hit_segments(v, a, q0, q1):
    """Radius at which the disk (v + r a, r) first touches segment q0q1 (vectorised).

    Returns inf where it never does.
    """
    e = q1 - q0
    le = np.hypot(*e.T)
    u = np.column_stack((-e[:, 1], e[:, 0])) / le[:, None]
    s0 = np.einsum("ij,ij->i", v - q0, u)
    k = np.einsum("ij,ij->i", a, u)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_pos = np.where((s0 > 0) & (k < 1), s0 / (1 - k), np.inf)
        r_neg = np.where((s0 < 0) & (k > -1), -s0 / (1 + k), np.inf)
    r_line = np.minimum(r_pos, r_neg)
    c = v + np.where(np.isfinite(r_line), r_line, 0.0)[:, None] * a
    t = np.einsum("ij,ij->i", c - q0, e) / (le * le)
    r_line = np.where((t >= 0) & (t <= 1), r_line, np.inf)
    return np.minimum(r_line, np.minimum(first_hit_points(v, a, q0), first_hit_points(v, a, q1)))


def first_hit_points(v, a, q):
    """Radius at which the disk (v + r a, r) first contains point q (vectorised)."""
    w = v - q
    a2 = np.einsum("ij,ij->i", a, a) - 1.0
    bb = np.einsum("ij,ij->i", a, w)
    cc = np.einsum("ij,ij->i", w, w)
    disc = bb * bb - a2 * cc
    with np.errstate(divide="ignore", invalid="ignore"):
        root = cc / (-bb + np.sqrt(np.maximum(disc, 0.0)))
    ok = (bb < 0) & (disc >= 0)
    return np.where(ok & (root > 0), root, np.inf)


def corner_radii(verts, fam: CornerFamilies, edge_start, edge_end, vertex_edges, points):
    """Radius of the corner disk(s) at every vertex (see the module docstring).

    Returns (radii, largest): the radii capped to the nearer part of each
    edge, and the largest radius each vertex could take (a fraction of its
    first hit) if its neighbours allow it.
    """
    n = len(verts)
    cap = fam.radius_cap()
    # features within this distance of a vertex can be touched by its disks up
    # to radius GROW_LIMIT * cap: the first hit is complete up to there
    reach = GROW_LIMIT * cap * (np.maximum(np.hypot(*fam.a1.T), np.hypot(*fam.a2.T)) + 1.0)
    segs = shapely.linestrings(np.stack((edge_start, edge_end), axis=1))
    tree = TiledTree(segs)
    vi, ei = tree.query(shapely.points(verts), predicate="dwithin", distance=reach)
    incident = (ei == vertex_edges[vi, 0]) | (ei == vertex_edges[vi, 1])
    vi, ei = vi[~incident], ei[~incident]
    hit = np.full(n, np.inf)
    for a in (fam.a1, fam.a2):
        use = np.ones(len(vi), bool) if a is fam.a1 else fam.kind[vi] == REFLEX
        if use.any():
            r = first_hit_segments(
                verts[vi[use]], a[vi[use]], edge_start[ei[use]], edge_end[ei[use]]
            )
            np.minimum.at(hit, vi[use], r)
    if len(points):
        ptree = TiledTree(shapely.points(points))
        vj, pj = ptree.query(shapely.points(verts), predicate="dwithin", distance=reach)
        for a in (fam.a1, fam.a2):
            use = np.ones(len(vj), bool) if a is fam.a1 else fam.kind[vj] == REFLEX
            if use.any():
                r = first_hit_points(verts[vj[use]], a[vj[use]], points[pj[use]])
                np.minimum.at(hit, vj[use], r)
    return np.minimum(HIT_FRACTION * hit, cap), np.minimum(HIT_FRACTION * hit, GROW_LIMIT * cap)


def shrink_overlaps(verts, fam: CornerFamilies, radii, touching=None, next_v=None):
    """Shrink corner disks of different vertices that overlap (one pass).

    Pairs on an edge flagged in ``touching`` are tangent on purpose and kept.
    """
    centres, rad, owner = corner_disks_arrays(verts, fam, radii)
    # boxes a little larger than the disks, so that touching disks are found
    grow = rad * (1 + 1e-6) + 1e-15 * np.abs(centres).max(axis=1)
    boxes = disk_boxes(centres, grow)
    tree = TiledTree(boxes)
    # axis-parallel boxes meet exactly when their envelopes do: the bare
    # envelope query gives the pairs of predicate="intersects", without GEOS
    # testing each pair (which pairs, not their order, matters below)
    i, j = tree.query(boxes)
    keep = (i < j) & (owner[i] != owner[j])
    if touching is not None and touching.any():
        out_disk = np.arange(len(verts))
        rf = np.nonzero(fam.kind == REFLEX)[0]
        out_disk[rf] = len(verts) + np.arange(len(rf))
        e = np.nonzero(touching)[0]
        # the tangent pairs, both ways round, as keys x * m + y of disk pairs
        m = len(centres)
        x, y = out_disk[e].astype(np.int64), np.asarray(next_v)[e].astype(np.int64)
        tangent = np.concatenate((x * m + y, y * m + x))
        keep &= ~np.isin(i.astype(np.int64) * m + j, tangent)
    i, j = i[keep], j[keep]
    d = np.hypot(*(centres[i] - centres[j]).T)
    # near-tangency counts too: two disks must keep a visible gap
    bad = d < (rad[i] + rad[j]) * (1 + 1e-6)
    factor = np.ones(len(verts))
    a, b = i[bad], j[bad]
    if len(a):
        va, vb = owner[a], owner[b]
        ua = (centres[a] - verts[va]) / rad[a, None]
        ub = (centres[b] - verts[vb]) / rad[b, None]
        lo, hi = np.zeros(len(a)), np.ones(len(a))
        for _ in range(60):  # bisection on the common scale factor of each pair
            f = 0.5 * (lo + hi)
            ca = verts[va] + (f * rad[a])[:, None] * ua
            cb = verts[vb] + (f * rad[b])[:, None] * ub
            apart = np.hypot(*(ca - cb).T) > f * (rad[a] + rad[b])
            lo = np.where(apart, f, lo)
            hi = np.where(apart, hi, f)
        np.minimum.at(factor, va, 0.8 * lo)
        np.minimum.at(factor, vb, 0.8 * lo)
    return radii * factor


def corner_disks_arrays(verts, fam, radii):
    """Centres, radii and owning vertex of every corner disk."""
    c1 = verts + radii[:, None] * fam.a1
    rf = np.nonzero(fam.kind == REFLEX)[0]
    c2 = verts[rf] + radii[rf, None] * fam.a2[rf]
    centres = np.vstack((c1, c2))
    rad = np.concatenate((radii, radii[rf]))
    owner = np.concatenate((np.arange(len(verts)), rf))
    return centres, rad, owner


def point_hole_radii(points, edge_start, edge_end, disk_centres, disk_radii):
    """Radius of the disk centred on each point hole: a fraction of its clearance.

    The clearance is the distance to the nearest edge, corner disk, or half the
    distance to the nearest other point hole.  Returns (radii, the distance to
    the nearest edge or corner disk alone).
    """
    if len(points) == 0:
        return np.zeros(0), np.zeros(0)
    segs = shapely.linestrings(np.stack((edge_start, edge_end), axis=1))
    tree = shapely.STRtree(segs)
    pts = shapely.points(points)
    _, d_edge = tree.query_nearest(pts, return_distance=True, all_matches=False)
    to_boundary = np.asarray(d_edge, dtype=float)
    boxes = disk_boxes(disk_centres, disk_radii)
    dtree = shapely.STRtree(boxes)
    pi, di = dtree.query(pts, predicate="dwithin", distance=to_boundary)
    if len(pi):
        gap = np.hypot(*(points[pi] - disk_centres[di]).T) - disk_radii[di]
        np.minimum.at(to_boundary, pi, gap)
    clearance = to_boundary.copy()
    if len(points) > 1:
        from scipy.spatial import cKDTree

        dd, _ = cKDTree(points).query(points, k=2)
        # half way to the nearest point hole: the two disks then keep a gap
        clearance = np.minimum(clearance, 0.5 * dd[:, 1])
    return POINT_FRACTION * clearance, to_boundary


def _smallest_positive_root(a, b, c):
    """Smallest positive root of a x^2 + 2 b x + c = 0 (or None)."""
    if abs(a) < 1e-14 * (abs(b) + abs(c)):
        return -c / (2 * b) if b != 0 and -c / (2 * b) > 0 else None
    disc = b * b - a * c
    if disc < 0:
        return None
    sq = math.sqrt(disc)
    roots = [
        x for x in ((-b - sq) / a, (-b + sq) / a, c / (-b - sq) if b + sq != 0 else -1) if x > 0
    ]
    return min(roots) if roots else None


def _polish_touching(r, v, a, c, rho):
    """Newton on |v + r a - c| = r + rho from the quadratic's root r.

    The quadratic's coefficients cancel (its root can be off by 1e-12
    relative), and a tangency missed by that much bends the right angles of
    the regions at the tangency point beyond the stage 2 slack.
    """
    for _ in range(4):
        dx, dy = v[0] + r * a[0] - c[0], v[1] + r * a[1] - c[1]
        d = math.hypot(dx, dy)
        if not d > 0:
            break
        slope = (dx * a[0] + dy * a[1]) / d - 1.0
        if slope == 0.0:
            break
        step = (d - r - rho) / slope
        r -= step
        if abs(step) <= 4 * 2.220446049250313e-16 * r:
            break
    return float(r) if r > 0 else None


def smallest_positive_roots(a, b, c):
    """Row-wise :func:`_smallest_positive_root`, NaN where it gives None.

    The same operations in the same order, so every root is bit-identical to
    the scalar function's (which the greedy in :func:`tighten_edges` still
    uses for the edges whose disks changed).
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        linear = np.abs(a) < 1e-14 * (np.abs(b) + np.abs(c))
        lin = -c / (2 * b)
        lin = np.where((b != 0) & (lin > 0), lin, np.nan)
        disc = b * b - a * c
        sq = np.sqrt(np.maximum(disc, 0.0))
        x1 = (-b - sq) / a
        x2 = (-b + sq) / a
        x3 = np.where(b + sq != 0, c / (-b - sq), -1.0)
        pos = (x1 > 0) | (x2 > 0) | (x3 > 0)
        least = np.minimum(
            np.where(x1 > 0, x1, np.inf),
            np.minimum(np.where(x2 > 0, x2, np.inf), np.where(x3 > 0, x3, np.inf)),
        )
        quad = np.where((disc < 0) | ~pos, np.nan, least)
    return np.where(linear, lin, quad)


def polish_touching_many(r, v, a, c, rho):
    """Row-wise :func:`_polish_touching` (NaN in, or a non-positive result: NaN out).

    Each row runs the same Newton iterations and stops where the scalar loop
    breaks; distances are :func:`math.hypot` (np.hypot may round differently),
    so the results are bit-identical.
    """
    r = np.array(r, float)
    active = np.isfinite(r)
    for _ in range(4):
        idx = np.nonzero(active)[0]
        if not len(idx):
            break
        ri, ai = r[idx], a[idx]
        dx = v[idx, 0] + ri * ai[:, 0] - c[idx, 0]
        dy = v[idx, 1] + ri * ai[:, 1] - c[idx, 1]
        d = np.fromiter(map(math.hypot, dx.tolist(), dy.tolist()), float, len(idx))
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = (dx * ai[:, 0] + dy * ai[:, 1]) / d - 1.0
            stop = ~(d > 0) | (slope == 0.0)
            step = (d - ri - rho[idx]) / slope
        moved = ri - step
        r[idx[~stop]] = moved[~stop]
        done = stop | (np.abs(step) <= 4 * 2.220446049250313e-16 * moved)
        active[idx[done]] = False
    return np.where(r > 0, r, np.nan)


def tighten_edges(verts, fam: CornerFamilies, radii, largest, next_v, prev_v, points=None):
    """Grow corner disks so that the two disks at the ends of an edge touch.

    The paper's implementation uses maximal radii "to reduce output size by a
    constant factor"; here is why it pays.  Subdividing an m-sided arc
    polygon into three- and four-sided regions always leaves m - 3
    four-sided regions (each split adds one disk, two regions and six sides),
    and the big remainder region gets one straight side per edge of P.  When
    the disks at both ends of an edge touch, that straight side becomes a
    small three-sided region (four triangles) and the big polygon loses a
    side: one four-sided region (8 to 16 triangles) fewer.

    Greedy over the edges: a vertex whose disk already touches a neighbour is
    locked; the smaller disk of an edge (or its free one) grows up to the
    first-hit bound ``largest`` until it touches the other, never overlapping the disk at the
    vertex's other edge, and never enclosing a vertex of P or a point hole in
    the pocket between the edge and the two disks (that pocket becomes a
    region of its own).  Returns (radii, touching) where ``touching[e]`` says
    whether the disks at both ends of edge e (from vertex e) touch.

    The greedy is sequential, but an edge whose two vertices are still free
    sees the radii it would see first: its growth and its pocket test are
    computed for all edges at once beforehand (:func:`_untouched_growth`),
    and only the edges next to a locked vertex are worked out one by one.
    """
    n = len(verts)
    others = verts if points is None or len(points) == 0 else np.vstack((verts, points))
    tree = TiledTree(shapely.points(others))
    g_in = np.hypot(*fam.g_in.T)
    g_out = np.hypot(*fam.g_out.T)
    # centre offset per unit radius of each vertex's disk on its incoming / outgoing edge
    dir_in = fam.a1
    dir_out = np.where((fam.kind == REFLEX)[:, None], fam.a2, fam.a1)
    grown, pocket = _untouched_growth(verts, radii, next_v, dir_in, dir_out, tree)
    alone = _pocket_alone(verts, np.maximum(radii, largest), next_v, dir_in, dir_out, tree)
    # the greedy over Python floats (bit-identical to numpy's scalar arithmetic)
    rad = radii.tolist()
    big = largest.tolist()
    vx, vy = verts[:, 0].tolist(), verts[:, 1].tolist()
    ix, iy = dir_in[:, 0].tolist(), dir_in[:, 1].tolist()
    ox, oy = dir_out[:, 0].tolist(), dir_out[:, 1].tolist()
    gi, go = g_in.tolist(), g_out.tolist()
    len_in = ((1 - 1e-9) * fam.len_in).tolist()
    len_out = ((1 - 1e-9) * fam.len_out).tolist()
    nxt, prv = next_v.tolist(), prev_v.tolist()
    r_grown = grown.tolist()
    pk = pocket.tolist()
    alone_l = alone.tolist()
    locked = [False] * n
    touching = np.zeros(n, bool)
    for a in range(n):
        b = nxt[a]
        if a == b or locked[a] and locked[b]:
            continue
        # only one disk grows, the smaller or the free one: a common factor would
        # put the tangency point on the symmetry axis of a symmetric input,
        # where the medial axis meets it, and later split disks would be degenerate
        if locked[a] or locked[b]:
            fixed, free = (a, b) if locked[a] else (b, a)
            rho = rad[fixed]
            if fixed == a:
                cx, cy, ax, ay = vx[a] + rho * ox[a], vy[a] + rho * oy[a], ix[b], iy[b]
            else:
                cx, cy, ax, ay = vx[b] + rho * ix[b], vy[b] + rho * iy[b], ox[a], oy[a]
            wx, wy = vx[free] - cx, vy[free] - cy
            r = _smallest_positive_root(
                ax * ax + ay * ay - 1.0, ax * wx + ay * wy - rho, wx * wx + wy * wy - rho**2
            )
            if r is not None:
                r = _polish_touching(r, (vx[free], vy[free]), (ax, ay), (cx, cy), rho)
            if r is None:
                continue
        else:
            fixed, free = (b, a) if rad[a] <= rad[b] else (a, b)
            r = r_grown[a]
            if r != r:  # NaN: no touching radius
                continue
        if r > big[free] or r < rad[free]:
            continue
        # the disk stays off the disk across its other edge
        if free == a:
            j = prv[a]
            d = math.dist(
                (vx[a] + r * ix[a], vy[a] + r * iy[a]),
                (vx[j] + rad[j] * ox[j], vy[j] + rad[j] * oy[j]),
            )
        else:
            j = nxt[b]
            d = math.dist(
                (vx[b] + r * ox[b], vy[b] + r * oy[b]),
                (vx[j] + rad[j] * ix[j], vy[j] + rad[j] * iy[j]),
            )
        if not d >= (r + rad[j]) * (1 + 1e-6):
            continue
        # its tangency points stay before the neighbours' on both edges: a disk
        # grown past its neighbour's tangency point would jump over the
        # neighbour's disk, leaving it inside its own corner region
        p, q = prv[free], nxt[free]
        if not (
            r * gi[free] + rad[p] * go[p] < len_in[free]
            and r * go[free] + rad[q] * gi[q] < len_out[free]
        ):
            continue
        ra = r if free == a else rad[a]
        rb = r if free == b else rad[b]
        if locked[a] or locked[b] or pk[a] < 0:
            empty = _pocket_empty(
                alone_l[a],
                tree,
                a,
                b,
                (vx[a] + ra * ox[a], vy[a] + ra * oy[a]),
                (vx[a], vy[a]),
                (vx[b], vy[b]),
                (vx[b] + rb * ix[b], vy[b] + rb * iy[b]),
            )
        else:
            empty = pk[a] > 0
        if not empty:
            continue
        rad[free] = r
        locked[a] = locked[b] = True
        touching[a] = True
    return np.array(rad), touching


def _pocket_empty(alone, tree, a, b, *quad):
    """No vertex or point hole but a and b in the quadrilateral holding the pocket of edge ab.

    ``alone`` says that no other one is anywhere near the edge (see
    :func:`_pocket_alone`); the quadrilateral then only has to be valid.
    """
    poly = shapely.Polygon(quad)
    if not poly.is_valid:
        return False
    if alone:
        return True
    hits = tree.query_one(poly, predicate="intersects")
    return all(h in (a, b) for h in hits.tolist())


def _pocket_alone(verts, most, next_v, dir_in, dir_out, tree):
    """Edges with no vertex or point hole but their own near any pocket quadrilateral.

    The pocket of edge ab is the quadrilateral (c_a, a, b, c_b) with the disk
    centres c_a = a + r_a * dir_out[a] and c_b = b + r_b * dir_in[b]; a disk
    in :func:`tighten_edges` only grows, and never beyond ``largest``, so
    ``r <= most = max(radii, largest)`` and every pocket of the edge lies in the
    bounding box of a, b and the two centres at radius ``most``.  Nothing else
    in that box: nothing else in the pocket, whatever the radii.
    """
    b = next_v
    far_a = verts + most[:, None] * dir_out
    far_b = verts[b] + most[b, None] * dir_in[b]
    pts = np.stack((verts, far_a, verts[b], far_b), axis=1)
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    ei, hi_ = tree.query(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]))
    other = (hi_ != ei) & (hi_ != b[ei])
    alone = np.ones(len(verts), bool)
    alone[ei[other]] = False
    return alone


def _untouched_growth(verts, radii, next_v, dir_in, dir_out, tree):
    """The growth :func:`tighten_edges` gives each edge whose vertices are both still free.

    Returns (grown, pocket): the radius at which the edge's free disk touches
    the fixed one (NaN for none), and the pocket test of the quadrilateral the
    greedy would then build (1 empty, 0 not, -1 not computed: the growth fails
    the radius checks here).  Both are the scalar computations of the greedy,
    done for all edges at once on the initial radii, which an edge with two
    free vertices still has when its turn comes.
    """
    n = len(verts)
    a = np.arange(n)
    b = next_v
    a_free = radii[a] <= radii[b]
    fixed = np.where(a_free, b, a)
    free = np.where(a_free, a, b)
    rho = radii[fixed]
    cf = verts[fixed] + rho[:, None] * np.where(a_free[:, None], dir_in[b], dir_out[a])
    af = np.where(a_free[:, None], dir_out[a], dir_in[b])
    w = verts[free] - cf
    # rho ** 2 as the scalar code squares a numpy float: libm's pow, not rho * rho
    rho2 = np.fromiter(map(pow, rho.tolist(), [2.0] * n), float, n)
    r = smallest_positive_roots(
        af[:, 0] * af[:, 0] + af[:, 1] * af[:, 1] - 1.0,
        af[:, 0] * w[:, 0] + af[:, 1] * w[:, 1] - rho,
        w[:, 0] * w[:, 0] + w[:, 1] * w[:, 1] - rho2,
    )
    r = polish_touching_many(r, verts[free], af, cf, rho)
    r[a == b] = np.nan
    # pocket tests (in bulk) for the edges whose growth passes the radius check
    # (the other checks are cheap and left to the greedy)
    pocket = np.full(n, -1, np.int8)
    with np.errstate(invalid="ignore"):
        e = np.nonzero(np.isfinite(r) & (r >= radii[free]))[0]
    if len(e):
        ra = np.where(free[e] == e, r[e], radii[e])
        rb = np.where(free[e] == b[e], r[e], radii[b[e]])
        quads = np.stack(
            (
                verts[e] + ra[:, None] * dir_out[e],
                verts[e],
                verts[b[e]],
                verts[b[e]] + rb[:, None] * dir_in[b[e]],
            ),
            axis=1,
        )
        polys = shapely.polygons(quads)
        valid = shapely.is_valid(polys)
        qi, hi = tree.query(polys, predicate="intersects")
        other = (hi != e[qi]) & (hi != b[e[qi]])
        empty = valid.copy()
        empty[qi[other]] = False
        pocket[e] = empty
    return r, pocket


#: a shared corner disk's tangency points on the two outer edges stay within
#: this fraction of them (room for the corner disks at their far ends)
SHARED_EDGE_FRACTION = 0.6


def shared_candidates(fam: CornerFamilies, touching, j_of, p_of):
    """The edges that may get a shared corner disk, and each one's radius (by edge start).

    Both corners convex, no disk of the three vertices touching a neighbour,
    the tangency points within :data:`SHARED_EDGE_FRACTION` of the outer
    edges (see :func:`shared_corner_disks`); whether the disk keeps clear of
    the rest is decided after.  Returns (idx, big_r), big_r over every edge.
    """
    g_in = np.hypot(*fam.g_in.T)
    g_out = np.hypot(*fam.g_out.T)
    convex = fam.kind == CONVEX
    cand = convex & convex[j_of] & ~touching & ~touching[p_of] & ~touching[j_of]
    with np.errstate(divide="ignore", invalid="ignore"):
        big_r = np.where(cand, fam.len_out / (g_out + g_in[j_of]), 0.0)
        cand &= np.isfinite(big_r) & (big_r > 0)
        cand &= big_r * g_in <= SHARED_EDGE_FRACTION * fam.len_in
        cand &= big_r * g_out[j_of] <= SHARED_EDGE_FRACTION * fam.len_out[j_of]
    return np.nonzero(cand)[0], big_r


def shared_corner_disks(verts, fam: CornerFamilies, radii, touching, next_v, prev_v, points=None):
    """Edges whose two convex corners can share one disk tangent to three edges.

    The disk tangent to an edge and to the edges before and after it isolates
    both of the edge's vertices (each keeps a corner region of two right
    triangles) and takes the edge out of the remainder region A together with
    one arc: A has two sides fewer, so the subdivision leaves two four-sided
    regions fewer (see :func:`tighten_edges` for the count).  An edge
    qualifies when both corners are convex, no disk of its vertices touches a
    neighbour along an edge, the disk's tangency points lie within
    :data:`SHARED_EDGE_FRACTION` of the outer edges, the disk keeps off every
    other edge, vertex and point hole, and off every other corner disk except
    the two across the outer edges, which shrink towards their vertices to
    make room (a shrunk corner disk stays inside the corner region it covers).
    Edges are taken greedily in ring order; two shared disks never share a
    vertex or overlap.

    Returns (radii, shared): ``shared[i]`` is the shared disk's radius for the
    edge from vertex i (its centre is ``verts[i] + shared[i] * fam.a1[i]``),
    0 where the edge keeps two disks; ``radii`` has the shrunk neighbours.
    """
    n = len(verts)
    radii = radii.copy()
    shared = np.zeros(n)
    if n < 3:
        return radii, shared
    j_of = np.asarray(next_v)
    p_of = np.asarray(prev_v)
    idx, big_r = shared_candidates(fam, touching, j_of, p_of)
    if not len(idx):
        return radii, shared
    centres = verts[idx] + big_r[idx, None] * fam.a1[idx]
    rr = big_r[idx]
    slack = 1e-6
    # other edges, vertices and point holes must stay clear
    segs = shapely.linestrings(np.stack((verts, verts[j_of]), axis=1))
    ci, ei = TiledTree(segs).query(
        shapely.points(centres), predicate="dwithin", distance=rr * (1 + slack)
    )
    own = (ei == p_of[idx[ci]]) | (ei == idx[ci]) | (ei == j_of[idx[ci]])
    ok = np.ones(len(idx), bool)
    ok[ci[~own]] = False
    if points is not None and len(points):
        pi, _ = TiledTree(shapely.points(points)).query(
            shapely.points(centres), predicate="dwithin", distance=rr * (1 + slack)
        )
        ok[pi] = False
    disk_c, disk_r, owner = corner_disks_arrays(verts, fam, radii)
    fine, shrink_q, shrink_w, shrink_r = _shared_disk_room(
        verts, fam, touching, idx, j_of, p_of, centres, rr, ok, disk_c, disk_r, owner, slack
    )
    # candidates whose disks' boxes meet: a shared disk must keep off the
    # shared disks chosen before it (neighbours as CSR rows, in query order)
    grow = rr * (1 + slack)
    cboxes = disk_boxes(centres, grow)
    qa, qb = TiledTree(cboxes).query(cboxes)  # envelopes: as in shrink_overlaps
    other = qa != qb
    qa, qb = qa[other], qb[other]
    order = np.argsort(qa, kind="stable")
    meets = qb[order].tolist()
    row = np.searchsorted(qa[order], np.arange(len(idx) + 1)).tolist()
    cx, cy, rl = centres[:, 0].tolist(), centres[:, 1].tolist(), rr.tolist()
    idx_l, j_l = idx.tolist(), j_of.tolist()
    taken = [False] * len(idx)
    used = [False] * n
    # the greedy itself: only the vertices used and the shared disks taken so
    # far depend on the order; the room each disk needs was decided above
    for q in np.nonzero(ok & fine)[0].tolist():
        i = idx_l[q]
        j = j_l[i]
        if used[i] or used[j]:
            continue
        c, r = (cx[q], cy[q]), rl[q]
        if any(
            taken[y] and math.dist(c, (cx[y], cy[y])) < (r + rl[y]) * (1 + slack)
            for y in meets[row[q] : row[q + 1]]
        ):
            continue
        shared[i] = r
        used[i] = used[j] = True
        taken[q] = True
    # the disks across the outer edges shrink to make room (the order of the
    # minima does not matter)
    go = np.array(taken, bool)[shrink_q]
    np.minimum.at(radii, shrink_w[go], shrink_r[go])
    return radii, shared


def _shared_disk_room(
    verts, fam, touching, idx, j_of, p_of, centres, rr, ok, disk_c, disk_r, owner, slack
):
    """Which candidate shared disks have room among the corner disks, and the shrinking it takes.

    A candidate disk q (of the edge from ``idx[q]``) must keep a gap of
    ``slack`` times its radius to every corner disk but its own vertices';
    only the disk across each outer edge may come closer, and then shrinks
    to 0.8 times the radius at which it would touch, unless a touching pair
    of its depends on its radius.  None of this depends on which disks the
    greedy of :func:`shared_corner_disks` takes, so it is decided for all
    candidates at once.  Returns (fine, q, w, rho): per candidate whether it
    has room, and the shrinks (candidate, vertex, new radius bound).
    """
    n = len(verts)
    cand = np.nonzero(ok)[0]
    fine = np.zeros(len(idx), bool)
    fine[cand] = True
    none = np.zeros(0, np.int64)
    if not len(cand):
        return fine, none, none, np.zeros(0)
    c = centres[cand]
    reach = rr[cand] * (1 + slack)
    boxes = shapely.box(c[:, 0] - reach, c[:, 1] - reach, c[:, 0] + reach, c[:, 1] + reach)
    pq, k = TiledTree(disk_boxes(disk_c, disk_r)).query(boxes)
    q = cand[pq]
    i = idx[q]
    j = j_of[i]
    w = owner[k]
    near = (w != i) & (w != j)
    q, i, j, w, k = q[near], i[near], j[near], w[near], k[near]
    r = rr[q]
    dist = np.fromiter(map(math.dist, centres[q].tolist(), disk_c[k].tolist()), float, len(q))
    gap = dist - (r + disk_r[k])
    close = ~(gap >= slack * r)
    q, i, j, w, k, r = q[close], i[close], j[close], w[close], k[close], r[close]
    # only the disks across the two outer edges may shrink, and only when no
    # touching pair of theirs depends on their radius
    before = (w == p_of[i]) & ((fam.kind[w] != REFLEX) | (k >= n))
    after = ~before & (w == j_of[j]) & (k < n)
    locked = np.where(before, touching[p_of[w]], touching[w])
    a = (disk_c[k] - verts[w]) / disk_r[k, None]
    wv = verts[w] - centres[q]
    root = smallest_positive_roots(
        a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1] - 1.0,
        a[:, 0] * wv[:, 0] + a[:, 1] * wv[:, 1] - r,
        wv[:, 0] * wv[:, 0] + wv[:, 1] * wv[:, 1] - r * r,
    )
    bad = ~(before | after) | locked | np.isnan(root)
    fine[q[bad]] = False
    return fine, q[~bad], w[~bad], 0.8 * root[~bad]


# -- vectorised geometry of the corner disks --------------------------------
# Stage 1 later compares these coordinates and angles exactly (tangency points
# are shared by the regions on both sides), so each helper does the same IEEE
# operations in the same order as the scalar code it replaces.


def points_on_edges(edge_start, edge_end, p):
    """Row-wise :func:`~nonobtuse.geometry.constructions.point_on_segment`.

    The point of the line of each segment nearest the matching row of ``p``,
    exactly on it for axis-parallel segments, projected from the nearer end
    point otherwise; bit-identical to the scalar function (same operations,
    no fused multiply-adds in numpy's element-wise arithmetic).
    """
    a, b = edge_start, edge_end
    dx = b[:, 0] - a[:, 0]
    dy = b[:, 1] - a[:, 1]
    s = ((p[:, 0] - a[:, 0]) * dx + (p[:, 1] - a[:, 1]) * dy) / (dx * dx + dy * dy)
    near = s <= 0.5
    t = 1.0 - s
    x = np.where(near, a[:, 0] + s * dx, b[:, 0] - t * dx)
    y = np.where(near, a[:, 1] + s * dy, b[:, 1] - t * dy)
    vertical = a[:, 0] == b[:, 0]
    horizontal = ~vertical & (a[:, 1] == b[:, 1])
    x = np.where(vertical, a[:, 0], np.where(horizontal, p[:, 0], x))
    y = np.where(vertical, p[:, 1], np.where(horizontal, a[:, 1], y))
    return np.column_stack((x, y))


def directions(o, p):
    """Angle of each ``p - o`` by :func:`math.atan2`, row by row.

    Deliberately libm's atan2 through :mod:`math` rather than ``np.arctan2``,
    whose SIMD versions may round differently in the last bit, which would move
    the sweeps of the arcs away from those of the scalar code.
    """
    d = p - o
    return np.fromiter(map(math.atan2, d[:, 1].tolist(), d[:, 0].tolist()), float, len(d))


def clockwise_sweeps(angle_start, angle_end, expected):
    """Clockwise sweeps from one direction to another, picked near ``expected``.

    Row-wise :func:`~nonobtuse.packing.arcpolygon.cw_angle` (from the two
    directions) followed by the disambiguation of ``pack._sweep``: the sweep
    is taken within pi of its expected value and clamped to [0, 2 pi].
    ``np.remainder`` rounds as Python's float ``%`` (both are fmod with the
    same sign correction).
    """
    a = np.remainder(angle_start - angle_end, TWO_PI)
    over = a - expected > math.pi
    under = ~over & (expected - a > math.pi)
    a = np.where(over, a - TWO_PI, np.where(under, a + TWO_PI, a))
    return np.minimum(np.maximum(a, 0.0), TWO_PI)


#: a bulk query of at least this many geometries runs in two threads when two cores
#: are usable (GEOS's tree queries release the GIL): simple_polygon(10^5)'s corners
#: ask some 60 queries of 10^5 to 6 10^5 geometries
THREAD_MIN_QUERIES = 20_000


def _bulk_query(tree, queries, predicate=None, distance=None):
    """``tree.query(queries, predicate, distance)``, a big one in two threads.

    The halves are consecutive runs of ``queries``; the tree gives a query's
    pairs in the same order whatever the others, so the joined pairs are the
    whole's, in its order.
    """
    from .subdivide import THREADS, _cores

    def run(sel):
        if predicate == "dwithin":
            dist = distance if np.ndim(distance) == 0 else distance[sel]
            return tree.query(queries[sel], predicate=predicate, distance=dist)
        return tree.query(queries[sel], predicate=predicate)

    n = len(queries)
    if not THREADS or n < 2 * THREAD_MIN_QUERIES or _cores() < 2:
        return run(slice(None))
    from concurrent.futures import ThreadPoolExecutor

    cut = n // 2
    with ThreadPoolExecutor(max_workers=1) as pool:
        later = pool.submit(run, slice(cut, None))
        qa, ga = run(slice(0, cut))
        qb, gb = later.result()
    return np.concatenate([qa, qb + cut]), np.concatenate([ga, gb])


class TiledTree:
    """``shapely.STRtree`` over tiles: fast on long thin inputs, same pairs.

    shapely's STRtree packs the geometries into strips of the plane, and on an
    input much longer than wide (a comb of n teeth) its nodes become long thin
    strips too, so that a query visits O(sqrt n) of them: the corner stage of
    a comb grew by some 15x per 10x of n.  Here the geometries are split into
    about square slabs across the long axis (at least ``per_tile`` in each),
    with one STRtree per slab, plus one for the geometries longer than a slab
    (the comb's bar), which every query visits.  Each pair is found in the one
    tree holding its tree geometry and tested by the same GEOS predicate, so
    :meth:`query` returns the pairs of ``STRtree(geoms).query`` -- in another
    order, which no caller here depends on (they take minima, any and all).
    """

    def __init__(self, geoms, per_tile: int = 256):
        self.geoms = geoms
        n = len(geoms)
        self.tiles: list[tuple[np.ndarray, shapely.STRtree]] = []
        self.axis = 0
        self.edges = np.zeros(0)
        self.over = 0.0
        self.big: tuple[np.ndarray, shapely.STRtree] | None = None
        bounds = shapely.bounds(geoms) if n else np.zeros((0, 4))
        k = 1
        if n:
            lo, hi = bounds[:, :2].min(axis=0), bounds[:, 2:].max(axis=0)
            ext = hi - lo
            ax = int(ext[1] > ext[0])
            with np.errstate(divide="ignore", invalid="ignore"):
                k = int(min(ext[ax] / ext[1 - ax], n / per_tile)) if ext[1 - ax] > 0 else 1
        if k < 2:
            self.tiles.append((np.arange(n), shapely.STRtree(geoms)))
            return
        self.axis = ax
        width = ext[ax] / k
        self.edges = lo[ax] + width * np.arange(1, k)
        size = bounds[:, ax + 2] - bounds[:, ax]
        big = size > width
        centre = 0.5 * (bounds[:, ax] + bounds[:, ax + 2])
        tile = np.searchsorted(self.edges, centre, side="right")
        slab_lo = np.concatenate(([-np.inf], self.edges))[tile]
        slab_hi = np.concatenate((self.edges, [np.inf]))[tile]
        small = ~big
        self.over = float(
            max(
                np.max(slab_lo[small] - bounds[small, ax], initial=0.0),
                np.max(bounds[small, ax + 2] - slab_hi[small], initial=0.0),
            )
        )
        order = np.nonzero(small)[0]
        order = order[np.argsort(tile[order], kind="stable")]
        starts = np.searchsorted(tile[order], np.arange(k + 1))
        for t in range(k):
            m = order[starts[t] : starts[t + 1]]
            self.tiles.append((m, shapely.STRtree(geoms[m])))
        if big.any():
            m = np.nonzero(big)[0]
            self.big = (m, shapely.STRtree(geoms[m]))
        self.scale = float(np.abs(bounds).max())

    def query(self, queries, predicate=None, distance=None):
        """The (query index, tree index) pairs of ``STRtree.query`` on an array of queries."""
        if len(self.tiles) == 1:
            m, tree = self.tiles[0]
            qi, gi = _bulk_query(tree, queries, predicate, distance)
            return qi, m[gi]
        nq = len(queries)
        d = np.zeros(nq) if distance is None else np.broadcast_to(distance, (nq,)).astype(float)
        qb = shapely.bounds(queries)
        ax = self.axis
        # where each query's envelope (grown by its distance) could meet a
        # tile's geometries: a generous margin, the tiles only sort the work
        pad = d + self.over + 1e-9 * (self.scale + np.abs(d)) + 1e-300
        t0 = np.searchsorted(self.edges, qb[:, ax] - pad, side="right")
        t1 = np.searchsorted(self.edges, qb[:, ax + 2] + pad, side="right")
        count = t1 - t0 + 1
        qi = np.repeat(np.arange(nq), count)
        ti = np.repeat(t0, count) + np.arange(len(qi)) - np.repeat(np.cumsum(count) - count, count)
        order = np.argsort(ti, kind="stable")
        qi, ti = qi[order], ti[order]
        starts = np.searchsorted(ti, np.arange(len(self.tiles) + 1))
        groups = [
            (qi[starts[t] : starts[t + 1]], self.tiles[t])
            for t in range(len(self.tiles))
            if starts[t + 1] > starts[t]
        ]
        if self.big is not None:
            groups.append((np.arange(nq), self.big))
        out_q, out_g = [np.zeros(0, np.int64)], [np.zeros(0, np.int64)]
        for sel, (m, tree) in groups:
            if not len(m):
                continue
            a, b = _bulk_query(
                tree, queries[sel], predicate, d[sel] if predicate == "dwithin" else None
            )
            out_q.append(sel[a])
            out_g.append(m[b])
        return np.concatenate(out_q), np.concatenate(out_g)

    def query_one(self, geom, predicate=None):
        """The tree indices of ``STRtree.query`` on one geometry."""
        return self.query(np.array([geom]), predicate=predicate)[1]
