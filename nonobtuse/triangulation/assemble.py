"""Stage 2: triangulate every augmented remainder region and join them.

Each R+ is triangulated on its own (modules corner, three_sided, four_sided)
using Steiner points only inside R+ or on P's boundary, never on the radii
that bound the sectors.  Neighbouring regions therefore share whole edges:
the radius from a disk centre to a tangency point is an edge of both regions
beside it, with the very same end points (the same doubles, since both come
from the one tangency point of the packing), and the union is conforming.
Points are merged by their exact coordinates.
"""

from __future__ import annotations

import math
from array import array
from itertools import chain
from operator import attrgetter

import numpy as np

from ..errors import ConstructionError
from ..frames.events import (
    DiskPlaced,
    RegionClassified,
    RegionTriangulated,
    StageStarted,
    detailed,
)
from ..geometry.constructions import point_on_segment
from .common import Obj, orient
from .corner import triangulate_corner, triangulate_corner_many
from .four_sided import (
    BATCH_MIN,
    _circle_centre,
    augmented_polygon,
    triangulate_four_groups,
    triangulate_four_sided,
)
from .three_sided import triangulate_three_sided, triangulate_three_sided_many


def side_objects(sides, disks, edge_normal):
    """The objects (disks or lines of P) that carry a region's sides."""
    objs = []
    for s in sides:
        if s.disk is None:
            objs.append(Obj(edge=s.edge, normal=tuple(edge_normal[s.edge].tolist())))
        else:
            x, y, r = disks[s.disk].tolist()
            objs.append(Obj(centre=(x, y), radius=r))
    return objs


def region_objects(packing, region):
    return side_objects(region.sides, packing.disks, packing.edge_normal)


def classify(packing, region) -> str:
    """The case of Section 4 that applies to a remainder region."""
    if region.holds_vertex:
        return "corner"
    sides = region.sides
    if len(sides) == 3:
        return "three-sided straight" if any(s.disk is None for s in sides) else "three-sided arcs"
    if any(s.disk is not None and s.sweep > math.pi for s in sides):
        return "four-sided reflex"
    ts = tangency_points(sides)
    c = _circle_centre(ts)
    if c is not None and all(orient(ts[i], ts[(i + 1) % 4], c) > 0 for i in range(4)):
        return "four-sided centred"
    return "four-sided uncentred"


def triangulate_region(packing, region):
    """(triangles, construction name, extra disks) for one remainder region."""
    return triangulate_sides(
        region.sides,
        region.holds_vertex,
        packing.disks,
        packing.edge_start,
        packing.edge_end,
        packing.edge_normal,
    )


def triangulate_sides(sides, holds_vertex, disks, edge_start, edge_end, edge_normal):
    """Triangles of R+ for a region given by its sides: (triangles, name, extra disks).

    ``triangles`` is None when no construction applies (the packing stage then
    splits the region further).
    """

    def on_edge(e, p):
        return point_on_segment(edge_start[e], edge_end[e], p)

    objs = side_objects(sides, disks, edge_normal)
    return _triangulate(objs, tangency_points(sides), holds_vertex, on_edge)


def triangulate_sides_many(regions, disks, edge_start, edge_end, edge_normal, quads=None):
    """:func:`triangulate_sides` of many regions (none holding a vertex of P), in order.

    The four-sided regions, nearly all of stage 1's final regions, go through
    :func:`.four_sided.triangulate_four_many` together, a batch per pattern of
    straight sides; it gives the very results of the scalar constructions, or
    leaves a region to them; every other region, and those of a pattern with
    fewer than :data:`.four_sided.BATCH_MIN` regions, is triangulated on its own.

    ``quads``, optional: the four-sided regions' sides as arrays, row i for
    ``regions[i]`` (rows of other regions are not read): ``(lines, index,
    starts)``, whether each side is straight (k, 4), its edge or disk (k, 4)
    and where it starts (k, 4, 2), the very values of the :class:`.Side`
    objects (stage 1 has them in its side tables), which saves reading them
    one by one.
    """
    out: list = [None] * len(regions)
    four = np.array([len(sides) == 4 for sides in regions], dtype=bool)
    if quads is None:
        lines = np.array(
            [
                [s.disk is None for s in sides] if f else [False] * 4
                for sides, f in zip(regions, four, strict=True)
            ],
            dtype=bool,
        ).reshape(-1, 4)
    else:
        lines = np.asarray(quads[0], dtype=bool).reshape(-1, 4)
    # the patterns of straight sides in order of first appearance, each with its regions
    code = lines @ np.array([1, 2, 4, 8])
    code[~four] = -1
    kinds, first = np.unique(code, return_index=True)
    groups: dict[tuple[bool, ...], np.ndarray] = {}
    for c in kinds[np.argsort(first)].tolist():
        members = np.nonzero(code == c)[0]
        # a small batch costs more than its regions one by one
        if c >= 0 and len(members) >= BATCH_MIN:
            groups[tuple(bool(c >> k & 1) for k in range(4))] = members
    rows = np.asarray(disks, dtype=np.float64)
    batches = []
    for pattern, members in groups.items():
        if quads is None:
            sel = [regions[i] for i in members.tolist()]
            index = np.array(
                [[s.edge if s.disk is None else s.disk for s in sides] for sides in sel],
                dtype=np.int64,
            ).reshape(-1, 4)
            ts = np.array([[s.start for s in sides] for sides in sel], dtype=np.float64)
        else:
            index = np.asarray(quads[1], dtype=np.int64)[members]
            ts = np.asarray(quads[2], dtype=np.float64)[members]
        # a line's disk row and a disk's edge row are placeholders (row 0): not read
        line = np.array(pattern)
        d = rows[np.where(line, 0, index)] if len(rows) else np.zeros((len(members), 4, 3))
        edges = np.where(line, index, 0)
        batches.append((pattern, d[..., :2], d[..., 2], ts, edge_start[edges], edge_end[edges]))
    for members, res in zip(groups.values(), triangulate_four_groups(batches), strict=True):
        for i, r in zip(members.tolist(), res, strict=True):
            out[i] = r
    for i, sides in enumerate(regions):
        if out[i] is None:
            out[i] = triangulate_sides(sides, False, disks, edge_start, edge_end, edge_normal)
    return out


def tangency_points(sides):
    """The region's vertices t_i (where side i starts), as pairs of Python floats.

    The same doubles: numpy scalars would make every operation of the
    constructions several times slower.
    """
    return [(float(s.start[0]), float(s.start[1])) for s in sides]


def _triangulate(objs, ts, holds_vertex, on_edge):
    """:func:`triangulate_sides` for the region's objects and tangency points."""
    if holds_vertex:
        return triangulate_corner(augmented_polygon(objs, ts)), "corner", ()
    if len(objs) == 3:
        tris, name = triangulate_three_sided(objs, ts, on_edge)
        return tris, name, ()
    if len(objs) == 4:
        return triangulate_four_sided(objs, ts, on_edge, on_edge)
    raise ConstructionError(f"remainder region with {len(objs)} sides")


def _region_triangulator(packing):
    """:func:`triangulate_region` for the regions of one packing, each object made once.

    A disk borders about six regions: its :class:`Obj` is built at its first
    and reused (they are immutable), as are the straight sides'.
    """
    # rows read as they are needed: the batches leave few regions to this
    disks = packing.disks
    edge_start, edge_end, edge_normal = packing.edge_start, packing.edge_end, packing.edge_normal
    made: dict[tuple[bool, int], Obj] = {}

    def on_edge(e, p):
        return point_on_segment(edge_start[e], edge_end[e], p)

    def obj(s):
        key = (s.disk is None, s.edge if s.disk is None else s.disk)
        o = made.get(key)
        if o is None:
            if s.disk is None:
                o = Obj(edge=s.edge, normal=tuple(edge_normal[s.edge].tolist()))
            else:
                x, y, r = disks[s.disk].tolist()
                o = Obj(centre=(x, y), radius=r)
            made[key] = o
        return o

    def triangulate(region):
        sides = region.sides
        objs = [obj(s) for s in sides]
        return _triangulate(objs, tangency_points(sides), region.holds_vertex, on_edge)

    return triangulate


def _small_regions_many(packing, which=None):
    """Stage 2's results for the corner and three-sided regions, in numpy batches.

    Returns a dict region index -> ``(triangles, construction, ())``, the
    triangles a read-only float64 array (T, 3, 2) holding the very doubles, in
    the very order, of the scalar result of :func:`_region_triangulator`
    (:func:`.corner.triangulate_corner_many`,
    :func:`.three_sided.triangulate_three_sided_many`).  The regions are
    grouped by (corner or not, which sides are straight); a group smaller than
    :data:`.four_sided.BATCH_MIN` (a batch costs some tens of numpy calls), the
    regions stage 1 triangulated already, the four-sided ones and those a
    batch leaves undecided are not in the dict: the scalar code takes them.
    ``which``: the indices of the regions to look at, ascending (all if None).
    """
    done = packing.constructions
    regions = packing.regions
    groups: dict[tuple, list] = {}
    for q in range(len(regions)) if which is None else which:
        region = regions[q]
        sides = region.sides
        corner = region.holds_vertex
        if q in done or not (corner or len(sides) == 3):
            continue
        groups.setdefault((corner, tuple([s.disk is None for s in sides])), []).append(q)
    out = {}
    centres = np.asarray(packing.disks, dtype=np.float64).reshape(-1, 3)[:, :2]
    for (corner, lines), qs in groups.items():
        if len(qs) < BATCH_MIN:
            continue
        # the group's sides, region after region, read in one pass each
        every = list(chain.from_iterable([regions[q].sides for q in qs]))
        n = len(lines)
        index = np.fromiter(
            (s.edge if s.disk is None else s.disk for s in every), np.int64, len(every)
        ).reshape(-1, n)
        ts = np.fromiter(
            chain.from_iterable(map(attrgetter("start"), every)), np.float64, 2 * len(every)
        ).reshape(-1, n, 2)
        line = np.array(lines)
        # a line's centre row and a disk's edge row are placeholders (row 0): not read
        o = centres[np.where(line, 0, index)] if len(centres) else np.zeros((*index.shape, 2))
        if corner:
            tris = triangulate_corner_many(lines, o, ts)
            for j, q in enumerate(qs):
                out[q] = (tris[j], "corner", ())
            continue
        edges = np.where(line, index, 0)
        res = triangulate_three_sided_many(
            lines, o, ts, packing.edge_start[edges], packing.edge_end[edges]
        )
        for q, r in zip(qs, res, strict=True):
            if r is not None:
                out[q] = (r[0], r[1], ())
    return out


def assemble(packing, *, recorder=None, regions=None):
    """Triangulate every region; returns (points, triangles, kinds, extra disks).

    Points are numbered in the order they are first met: P's vertices in ring
    order, the point holes, then the corners of the regions' triangles, region
    by region; equal coordinates are one point (:func:`first_seen`).  The
    regions are triangulated first and merged at once, so the cost beyond the
    constructions is a sort of all triangle corners, O(m log m).  With a
    recorder the events are those of a region-by-region merge, in that order
    (also when a region fails: the regions before it, then its classification).
    The regions stage 1 did not triangulate, corner and three-sided ones, go
    through numpy batches first (:func:`_small_regions_many`, the scalar
    results bit for bit); the rest through the scalar constructions.

    ``regions``, optional: the indices of the regions to triangulate, ascending
    (the others are left out, and the numbering is first met among theirs;
    P's vertices and the point holes are always the first points).  Not with
    a recorder.
    """
    return assembled_with_owners(packing, recorder, regions)[:4]


def assembled_with_owners(packing, recorder=None, regions=None):
    """:func:`assemble`'s four results, and the region of each extra disk (ascending)."""
    if regions is not None and recorder is not None:
        raise ValueError("assemble: the events are those of every region (no regions= with them)")
    if recorder is not None:
        recorder.emit(StageStarted("triangulation"))
    rec = detailed(recorder) is not None
    given = np.concatenate(
        (
            np.asarray(packing.vertices, np.float64).reshape(-1, 2),
            np.asarray(packing.region.points, np.float64).reshape(-1, 2),
        )
    )
    corners = _CornerRows(given)
    made = []  # (number of triangles, construction, extra disks, index) of each region
    results = []  # the regions' results themselves, for the events only
    cases = []
    failure = None
    triangulate = _region_triangulator(packing)
    which = range(len(packing.regions)) if regions is None else [int(q) for q in regions]
    batched = _small_regions_many(packing, which)
    try:
        for q in which:
            region = packing.regions[q]
            if rec:
                cases.append(classify(packing, region))
            done = packing.constructions.get(q)
            if done is None:
                done = batched.get(q)
            res = done if done is not None else triangulate(region)
            if res[0] is None:
                raise ConstructionError(
                    f"no nonobtuse triangulation found for remainder region {q} "
                    f"({region.n_sides} sides)"
                )
            # a scalar result's corners are copied now, so that its tuples go
            # with it (all of them at once: some 14 MB at 10^4 vertices)
            corners.add(res[0])
            made.append((len(res[0]), res[1], res[2], q))
            if rec:
                results.append(res)
    except Exception as exc:
        if not rec:
            raise
        failure = exc
    # the objects made for the scalar constructions are not needed for the merge
    del triangulate
    counts = [count for count, _, _, _ in made]
    every = corners.rows()
    first, ids = first_seen(every)
    points = every[first]
    triangles = ids[len(given) :].reshape(-1, 3)
    kinds = np.repeat(np.array([name for _, name, _, _ in made], dtype=object), counts)
    extra = [d for _, _, disks, _ in made for d in disks]
    owners = [q for _, _, disks, q in made for _ in disks]
    if rec:
        # region q's new points are those first met among its corners
        offsets = len(given) + 3 * np.concatenate(([0], np.cumsum(counts, dtype=np.int64)))
        new = np.searchsorted(first, offsets).tolist()
        _emit_regions(recorder, packing, results, cases, new, points, triangles)
        if failure is not None:
            q = len(results)
            region = packing.regions[q]
            if len(cases) > q:
                recorder.emit(RegionClassified(q, region.id, cases[q], region.n_sides))
            raise failure
    return (
        points,
        triangles,
        kinds,
        np.array(extra, dtype=np.float64).reshape(-1, 3),
        np.array(owners, dtype=np.int64),
    )


class _CornerRows:
    """The corners of the regions' triangles, region by region: one array (m, 2) at the end.

    The rows start with the points ``given``.  A region's triangles are an
    array (T, 3, 2) (the batched constructions of
    :func:`.four_sided.triangulate_four_many`), kept as a block (a view: the
    packing holds it anyway), or a list of triangles of pairs of Python floats
    (the scalar constructions), whose floats are appended at once to a buffer
    of doubles (``array('d')``, 8 bytes each), so that the tuples need not
    outlive their region.  :meth:`rows` joins the blocks and buffers in order:
    the very doubles, as one ``np.fromiter`` over all the tuples gave them.
    """

    def __init__(self, given):
        self.blocks = [np.asarray(given, dtype=np.float64).reshape(-1, 2)]
        self.run = array("d")  # the scalar results' floats since the last block

    def add(self, triangles):
        if isinstance(triangles, np.ndarray):
            self._close_run()
            self.blocks.append(triangles.reshape(-1, 2))
        else:
            self.run.extend(chain.from_iterable(chain.from_iterable(triangles)))

    def _close_run(self):
        if len(self.run):
            self.blocks.append(np.frombuffer(self.run, dtype=np.float64).reshape(-1, 2))
            self.run = array("d")

    def rows(self):
        """All the rows, in order (the collector is empty after)."""
        self._close_run()
        blocks, self.blocks = self.blocks, []
        return np.concatenate(blocks)


def _emit_regions(recorder, packing, results, cases, new, points, triangles):
    """The events of a region-by-region assembly: classified, its disks, triangulated.

    Region q's triangles follow region q - 1's; its new points are
    ``points[new[q]:new[q + 1]]``.
    """
    k = len(packing.disks)
    end = 0
    # tuples straight from columns: no list per row for the collector to scan
    points = list(zip(*points.T.tolist(), strict=True))
    triangles = list(zip(*triangles.T.tolist(), strict=True))
    for q, (tris, name, disks) in enumerate(results):
        region = packing.regions[q]
        recorder.emit(RegionClassified(q, region.id, cases[q], region.n_sides))
        for d in disks:
            recorder.emit(DiskPlaced(k, "centring", tuple(d), (f"region {q}",)))
            k += 1
        start, end = end, end + len(tris)
        ids = tuple(triangles[start:end])
        made = tuple(points[new[q] : new[q + 1]])
        recorder.emit(RegionTriangulated(q, name, ids, made))


def first_seen(xy):
    """Merge equal points, numbering them in the order they are first met.

    Returns ``(first, ids)``: the rows of ``xy`` (n, 2) that hold a point's
    first occurrence, ascending, and for every row the number of its point, so
    ``xy[first][ids] == xy`` and the numbering is a dict's first-seen order.
    Equal means equal as doubles (-0.0 is 0.0; no NaN is expected).

    The rows are grouped by a 64-bit hash of their coordinates' bits: one sort
    of (hash, row) packed in a uint64, O(n log n), so each group lists its rows
    in order.  Groups whose rows are not all the same point (hash collisions,
    a handful among millions) are regrouped exactly by a lexicographic sort.
    """
    n = len(xy)
    if n == 0:
        rows = np.arange(n, dtype=np.int64)
        return rows, rows
    # adding 0.0 turns -0.0 into 0.0 and changes no other double, so equal
    # coordinates have equal bits
    bits = np.ascontiguousarray(xy, dtype=np.float64) + 0.0
    bits = bits.view(np.uint64)
    bx, by = bits[:, 0], bits[:, 1]
    rep = _representatives(bx, by, _mix(bx, by))
    # the merge's arrays are some 50 bytes a row at their peak: each goes as
    # soon as it is not needed
    del bits, bx, by
    is_first = rep == np.arange(n, dtype=np.int64)
    first = np.flatnonzero(is_first)
    number = np.cumsum(is_first, dtype=np.int64)
    number -= 1
    return first, number[rep]


def _mix(bx, by):
    """A 64-bit hash of two 64-bit patterns (the splitmix64 finaliser of a combination).

    Unsigned array arithmetic wraps modulo 2**64, as the finaliser wants.
    """
    h = bx * np.uint64(0x9E3779B97F4A7C15)
    h += by
    h ^= h >> np.uint64(31)
    h *= np.uint64(0xBF58476D1CE4E5B9)
    h ^= h >> np.uint64(27)
    h *= np.uint64(0x94D049BB133111EB)
    h ^= h >> np.uint64(31)
    return h


def _representatives(bx, by, h):
    """For every row, the first row with the same (bx, by): the head of its group.

    ``h`` holds the rows' 64-bit hashes; it is overwritten (the sort is done in
    it, so that the merge's largest arrays are not doubled).
    """
    n = len(bx)
    shift = np.uint64(max(1, (n - 1).bit_length()))
    # hash in the high bits, row in the low: sorting orders each group by row
    # (the packed values are distinct, so any sort gives the same order)
    packed = h
    packed >>= shift
    packed <<= shift
    packed |= np.arange(n, dtype=np.uint64)
    packed.sort()
    order = (packed & ((np.uint64(1) << shift) - np.uint64(1))).view(np.int64)
    packed >>= shift  # now the groups' keys
    head = np.ones(n, dtype=bool)
    np.not_equal(packed[1:], packed[:-1], out=head[1:])
    # each sorted position's group start (np.where(head, arange, 0), accumulated in place)
    start = np.arange(n, dtype=np.int64)
    start *= head
    np.maximum.accumulate(start, out=start)
    heads = order[start]
    del start
    rep = np.empty(n, dtype=np.int64)
    rep[order] = heads
    del heads
    # rows whose pattern is not their head's: rep[order] is heads, so this is
    # the clash of the sorted rows, read in the rows' order
    clash = _clashes(bx, by, rep)
    if clash.any():
        clash = clash[order]
        group = np.cumsum(head) - 1
        redo = order[np.isin(group, group[clash])]
        rep[redo] = _representatives_exact(bx[redo], by[redo], redo)
    return rep


def _clashes(bx, by, rep, block=1 << 20):
    """Rows whose (bx, by) is not their representative's, a block of rows at a time.

    Blocks keep the gathered copies small (they would be four arrays of n).
    """
    out = np.empty(len(rep), dtype=bool)
    for s in range(0, len(rep), block):
        r = rep[s : s + block]
        out[s : s + block] = (bx[s : s + block] != bx[r]) | (by[s : s + block] != by[r])
    return out


def _representatives_exact(bx, by, rows):
    """:func:`_representatives` for a few rows, by a lexicographic sort of (bx, by, row)."""
    k = np.lexsort((rows, by, bx))
    head = np.ones(len(k), dtype=bool)
    head[1:] = (bx[k][1:] != bx[k][:-1]) | (by[k][1:] != by[k][:-1])
    out = np.empty(len(k), dtype=np.int64)
    out[k] = rows[k][np.maximum.accumulate(np.where(head, np.arange(len(k)), 0))]
    return out
