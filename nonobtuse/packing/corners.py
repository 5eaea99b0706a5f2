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
suffices.  Candidate features come from a shapely STRtree query, so the cost is
near-linear in n.

Then :func:`tighten_edges` grows disks until the two disks at the ends of an
edge touch, where their other edges, the first-hit bound and the order of the
tangency points on each edge allow it (the packing then has fewer sides), and
:func:`shared_corner_disks` gives the two convex corners of a short edge one
disk tangent to three edges (two sides fewer).  The paper isolates each vertex
by one or two disks; nothing in its Section 4 needs the disks of different
vertices to differ, and a shared disk's corner regions are still triangulated
by two right triangles each.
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
    tree = shapely.STRtree(segs)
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
        ptree = shapely.STRtree(shapely.points(points))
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
    tree = shapely.STRtree(boxes)
    i, j = tree.query(boxes, predicate="intersects")
    keep = (i < j) & (owner[i] != owner[j])
    if touching is not None and touching.any():
        out_disk = np.arange(len(verts))
        rf = np.nonzero(fam.kind == REFLEX)[0]
        out_disk[rf] = len(verts) + np.arange(len(rf))
        e = np.nonzero(touching)[0]
        tangent = set(zip(out_disk[e].tolist(), next_v[e].tolist(), strict=True))
        tangent |= {(b, a) for a, b in tangent}
        keep &= np.array(
            [(x, y) not in tangent for x, y in zip(i.tolist(), j.tolist(), strict=True)], bool
        )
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


def _edge_direction(fam: CornerFamilies, i, out: bool):
    """Centre offset (per unit radius) of vertex i's disk tangent to its out (or in) edge."""
    if fam.kind[i] == REFLEX and out:
        return fam.a2[i]
    return fam.a1[i]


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
    """
    radii = radii.copy()
    n = len(verts)
    others = verts if points is None or len(points) == 0 else np.vstack((verts, points))
    tree = shapely.STRtree(shapely.points(others))

    g_in = np.hypot(*fam.g_in.T)
    g_out = np.hypot(*fam.g_out.T)

    def footprints_ordered(i, r):
        """On both edges of vertex i, its tangency point stays before the neighbour's.

        A disk grown past its neighbour's tangency point would jump over the
        neighbour's disk, leaving it inside i's corner region.
        """
        p, q = prev_v[i], next_v[i]
        ok_in = r * g_in[i] + radii[p] * g_out[p] < (1 - 1e-9) * fam.len_in[i]
        ok_out = r * g_out[i] + radii[q] * g_in[q] < (1 - 1e-9) * fam.len_out[i]
        return bool(ok_in and ok_out)

    def pocket_empty(a, b, ra, rb):
        """No vertex or point hole in the quadrilateral holding the pocket."""
        quad = shapely.Polygon([centre(a, True, ra), verts[a], verts[b], centre(b, False, rb)])
        if not quad.is_valid:
            return False
        hits = tree.query(quad, predicate="intersects")
        return all(h in (a, b) for h in hits.tolist())

    locked = np.zeros(n, bool)
    touching = np.zeros(n, bool)

    def centre(i, out, r):
        return verts[i] + r * _edge_direction(fam, i, out)

    def clear_of_other_side(i, r, skip_out):
        """Vertex i's disk(s) at radius r stay off the disk across its other edge."""
        if skip_out:
            j, c_i, c_j = prev_v[i], centre(i, False, r), centre(prev_v[i], True, radii[prev_v[i]])
        else:
            j, c_i, c_j = next_v[i], centre(i, True, r), centre(next_v[i], False, radii[next_v[i]])
        return math.dist(c_i, c_j) >= (r + radii[j]) * (1 + 1e-6)

    for a in range(n):
        b = next_v[a]
        if a == b or locked[a] and locked[b]:
            continue
        # only one disk grows, the smaller or the free one: a common factor would
        # put the tangency point on the symmetry axis of a symmetric input,
        # where the medial axis meets it, and later split disks would be degenerate
        if locked[a]:
            fixed, free = a, b
        elif locked[b]:
            fixed, free = b, a
        else:
            fixed, free = (b, a) if radii[a] <= radii[b] else (a, b)
        cf = centre(fixed, fixed == a, radii[fixed])
        af = _edge_direction(fam, free, free == a)
        w = verts[free] - cf
        r = _smallest_positive_root(af @ af - 1.0, af @ w - radii[fixed], w @ w - radii[fixed] ** 2)
        if r is not None:
            r = _polish_touching(r, verts[free], af, cf, radii[fixed])
        if r is None or r > largest[free] or r < radii[free]:
            continue
        if not clear_of_other_side(free, r, free == a) or not footprints_ordered(free, r):
            continue
        if not pocket_empty(a, b, r if free == a else radii[a], r if free == b else radii[b]):
            continue
        radii[free] = r
        locked[a] = locked[b] = True
        touching[a] = True
    return radii, touching


#: a shared corner disk's tangency points on the two outer edges stay within
#: this fraction of them (room for the corner disks at their far ends)
SHARED_EDGE_FRACTION = 0.6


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
    g_in = np.hypot(*fam.g_in.T)
    g_out = np.hypot(*fam.g_out.T)
    convex = fam.kind == CONVEX
    cand = convex & convex[j_of] & ~touching & ~touching[p_of] & ~touching[j_of]
    with np.errstate(divide="ignore", invalid="ignore"):
        big_r = np.where(cand, fam.len_out / (g_out + g_in[j_of]), 0.0)
        cand &= np.isfinite(big_r) & (big_r > 0)
        cand &= big_r * g_in <= SHARED_EDGE_FRACTION * fam.len_in
        cand &= big_r * g_out[j_of] <= SHARED_EDGE_FRACTION * fam.len_out[j_of]
    idx = np.nonzero(cand)[0]
    if not len(idx):
        return radii, shared
    centres = verts[idx] + big_r[idx, None] * fam.a1[idx]
    rr = big_r[idx]
    slack = 1e-6
    # other edges, vertices and point holes must stay clear
    segs = shapely.linestrings(np.stack((verts, verts[j_of]), axis=1))
    ci, ei = shapely.STRtree(segs).query(
        shapely.points(centres), predicate="dwithin", distance=rr * (1 + slack)
    )
    own = (ei == p_of[idx[ci]]) | (ei == idx[ci]) | (ei == j_of[idx[ci]])
    ok = np.ones(len(idx), bool)
    ok[ci[~own]] = False
    if points is not None and len(points):
        pi, _ = shapely.STRtree(shapely.points(points)).query(
            shapely.points(centres), predicate="dwithin", distance=rr * (1 + slack)
        )
        ok[pi] = False
    disk_c, disk_r, owner = corner_disks_arrays(verts, fam, radii)
    boxes = disk_boxes(disk_c, disk_r)
    dtree = shapely.STRtree(boxes)
    # candidates whose disks' boxes meet: a shared disk must keep off the
    # shared disks chosen before it
    grow = rr * (1 + slack)
    cboxes = disk_boxes(centres, grow)
    qa, qb = shapely.STRtree(cboxes).query(cboxes, predicate="intersects")
    meets: dict[int, list[int]] = {}
    for x, y in zip(qa.tolist(), qb.tolist(), strict=True):
        if x != y:
            meets.setdefault(x, []).append(y)
    taken = np.zeros(len(idx), bool)
    used = np.zeros(n, bool)
    for q in np.nonzero(ok)[0].tolist():
        i = int(idx[q])
        j = int(j_of[i])
        if used[i] or used[j]:
            continue
        c, r = centres[q], float(rr[q])
        if any(
            taken[y] and math.dist(c, centres[y]) < (r + rr[y]) * (1 + slack)
            for y in meets.get(q, ())
        ):
            continue
        reach = r * (1 + slack)
        near = dtree.query(shapely.box(c[0] - reach, c[1] - reach, c[0] + reach, c[1] + reach))
        shrink: dict[int, float] = {}
        fine = True
        for k in near.tolist():
            w = int(owner[k])
            if w in (i, j):
                continue
            gap = math.dist(c, disk_c[k]) - (r + disk_r[k])
            if gap >= slack * r:
                continue
            # only the disks across the two outer edges may shrink, and only
            # when no touching pair of theirs depends on their radius
            if w == p_of[i] and (fam.kind[w] != REFLEX or k >= n):
                locked = touching[p_of[w]]
            elif w == j_of[j] and k < n:
                locked = touching[w]
            else:
                fine = False
                break
            if locked:
                fine = False
                break
            a = disk_c[k] - verts[w]
            a = a / disk_r[k]
            wv = verts[w] - c
            root = _smallest_positive_root(a @ a - 1.0, a @ wv - r, wv @ wv - r * r)
            if root is None:
                fine = False
                break
            shrink[w] = min(shrink.get(w, math.inf), 0.8 * root)
        if not fine:
            continue
        for w, rho in shrink.items():
            radii[w] = min(radii[w], rho)
        shared[i] = r
        used[i] = used[j] = True
        taken[q] = True
    return radii, shared
