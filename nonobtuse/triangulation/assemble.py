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

import numpy as np

from ..errors import ConstructionError
from ..frames.events import DiskPlaced, RegionClassified, RegionTriangulated, StageStarted
from ..geometry.constructions import point_on_segment
from .common import Obj, orient
from .corner import triangulate_corner
from .four_sided import _circle_centre, augmented_polygon, triangulate_four_sided
from .three_sided import triangulate_three_sided


def side_objects(sides, disks, edge_normal):
    """The objects (disks or lines of P) that carry a region's sides."""
    objs = []
    for s in sides:
        if s.disk is None:
            objs.append(Obj(edge=s.edge, normal=tuple(edge_normal[s.edge])))
        else:
            x, y, r = disks[s.disk]
            objs.append(Obj(centre=(float(x), float(y)), radius=float(r)))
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
    ts = [s.start for s in sides]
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
    ts = [s.start for s in sides]
    if holds_vertex:
        return triangulate_corner(augmented_polygon(objs, ts)), "corner", ()
    if len(objs) == 3:
        tris, name = triangulate_three_sided(objs, ts, on_edge)
        return tris, name, ()
    if len(objs) == 4:
        return triangulate_four_sided(objs, ts, on_edge, on_edge)
    raise ConstructionError(f"remainder region with {len(objs)} sides")


def assemble(packing, *, recorder=None):
    """Triangulate every region; returns (points, triangles, kinds, extra disks)."""
    index: dict[tuple[float, float], int] = {}
    points: list[tuple[float, float]] = []
    triangles: list[tuple[int, int, int]] = []
    kinds: list[str] = []
    extra = []
    # input vertices first, in ring order, then point holes
    for p in packing.vertices:
        key = (float(p[0]), float(p[1]))
        index.setdefault(key, len(points))
        if len(points) < len(index):
            points.append(key)
    for p in np.asarray(packing.region.points, float).reshape(-1, 2):
        key = (float(p[0]), float(p[1]))
        if key not in index:
            index[key] = len(points)
            points.append(key)
    if recorder is not None:
        recorder.emit(StageStarted("triangulation"))
    for q, region in enumerate(packing.regions):
        if recorder is not None:
            recorder.emit(RegionClassified(q, region.id, classify(packing, region), region.n_sides))
        done = packing.constructions.get(q)
        tris, name, disks = done if done is not None else triangulate_region(packing, region)
        if tris is None:
            raise ConstructionError(
                f"no nonobtuse triangulation found for remainder region {q} "
                f"({region.n_sides} sides)"
            )
        first_new = len(points)
        ids = []
        for t in tris:
            tri = []
            for p in t:
                key = (float(p[0]), float(p[1]))
                k = index.get(key)
                if k is None:
                    k = index[key] = len(points)
                    points.append(key)
                tri.append(k)
            ids.append(tuple(tri))
        triangles += ids
        kinds += [name] * len(ids)
        for d in disks:
            extra.append(d)
            if recorder is not None:
                k = len(packing.disks) + len(extra) - 1
                recorder.emit(DiskPlaced(k, "centring", tuple(d), (f"region {q}",)))
        if recorder is not None:
            recorder.emit(RegionTriangulated(q, name, tuple(ids), tuple(points[first_new:])))
    return (
        np.array(points, dtype=np.float64).reshape(-1, 2),
        np.array(triangles, dtype=np.int64).reshape(-1, 3),
        np.array(kinds, dtype=object),
        np.array(extra, dtype=np.float64).reshape(-1, 3),
    )
