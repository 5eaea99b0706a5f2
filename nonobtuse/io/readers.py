"""Read regions from files.

Formats, chosen by extension and, where that is ambiguous, by content:

``.geojson`` (or ``.json`` with a ``"type"`` key)
    GeoJSON Polygon, MultiPolygon, Feature, FeatureCollection or
    GeometryCollection; Point and MultiPoint geometries become point holes.
``.wkt``
    Well-known text: POLYGON, MULTIPOLYGON, or a GEOMETRYCOLLECTION of
    polygons and points (points become point holes).
``.poly``
    Triangle's planar straight-line graph format (Shewchuk): vertices,
    segments, and hole points.  The segments must form disjoint closed rings;
    a ring with a hole point inside bounds a hole, vertices on no segment
    become point holes.  A vertex count of zero means the vertices are in the
    ``.node`` file of the same name.
CG:SHOP 2025 instance (``.json`` with ``"instance_uid"``)
    The ring ``region_boundary`` bounds the region; every other point is a
    point hole, except that a point lying exactly on a boundary edge (as some
    point-set instances have on their convex hull) is inserted into the ring
    as a 180-degree vertex.  Instances with ``additional_constraints`` are
    refused.
Plain JSON of rings
    ``{"outer": [[x, y], ...], "holes": [[[x, y], ...], ...], "points": [[x, y], ...]}``
    or a bare list of rings ``[outer, hole, hole, ...]`` (a single ring is
    accepted too).

Every failure (missing file, unparsable text, wrong structure, invalid
region) raises :class:`~nonobtuse.errors.InvalidRegionError` whose message
starts with the file name.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from nonobtuse.errors import InvalidRegionError
from nonobtuse.region import Region

__all__ = ["read_region", "read_regions"]


class _FormatError(Exception):
    """A problem with the file's structure (the caller adds the file name)."""


def read_region(path: str | os.PathLike[str]) -> Region:
    """Read a region with one connected component from ``path``.

    Raises
    ------
    InvalidRegionError
        If the file cannot be read or parsed, does not describe a valid
        region, or describes several components (use :func:`read_regions`).
    """
    regions = read_regions(path)
    if len(regions) != 1:
        raise InvalidRegionError(
            f"{path}: the file holds {len(regions)} separate polygons; "
            "use read_regions() to read one Region per component"
        )
    return regions[0]


def read_regions(path: str | os.PathLike[str]) -> list[Region]:
    """Read every component of the region in ``path``, one Region each.

    Point holes are assigned to the component that contains them.  See the
    module docstring for the formats.

    Raises
    ------
    InvalidRegionError
        If the file cannot be read or parsed or does not describe valid
        regions; the message names the file.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise InvalidRegionError(f"{path}: cannot read the file ({err})") from None
    suffix = path.suffix.lower()
    try:
        if suffix in (".geojson", ".json"):
            data = _load_json(text)
            if suffix == ".geojson":
                return _from_geojson(data)
            return _from_json(data)
        if suffix == ".wkt":
            return _from_wkt(text)
        if suffix == ".poly":
            return _from_poly(text, path)
        # unknown extension: sniff
        head = text.lstrip()[:32].upper()
        if head.startswith(("{", "[")):
            return _from_json(_load_json(text))
        if head.startswith(("POLYGON", "MULTIPOLYGON", "GEOMETRYCOLLECTION", "SRID")):
            return _from_wkt(text)
        return _from_poly(text, path)
    except _FormatError as err:
        raise InvalidRegionError(f"{path}: {err}") from None
    except InvalidRegionError as err:
        raise InvalidRegionError(f"{path}: {err}") from err


# --------------------------------------------------------------------------
# JSON: GeoJSON, CG:SHOP, plain rings
# --------------------------------------------------------------------------


def _load_json(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise _FormatError(f"not valid JSON ({err})") from None


def _from_json(data: Any) -> list[Region]:
    if isinstance(data, dict):
        if "instance_uid" in data or "region_boundary" in data:
            return [_from_cgshop(data)]
        if "type" in data:
            return _from_geojson(data)
        if "outer" in data:
            return [_from_plain(data)]
        raise _FormatError(
            "unrecognised JSON: expected GeoJSON (a 'type' key), a CG:SHOP instance "
            "('instance_uid') or rings ('outer', 'holes', 'points'); "
            f"got keys {sorted(data)[:8]}"
        )
    if isinstance(data, list):
        if not data:
            raise _FormatError("the list of rings is empty")
        if _is_position(data[0]):
            return [Region(data)]  # a single ring
        return [Region(data[0], data[1:])]
    raise _FormatError(
        f"unrecognised JSON: expected an object or a list, got {type(data).__name__}"
    )


def _is_position(obj: Any) -> bool:
    return (
        isinstance(obj, (list, tuple))
        and len(obj) in (2, 3)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in obj)
    )


def _from_plain(data: dict[str, Any]) -> Region:
    unknown = set(data) - {"outer", "holes", "points"}
    if unknown:
        raise _FormatError(f"unknown keys {sorted(unknown)} (expected 'outer', 'holes', 'points')")
    holes = data.get("holes") or []
    if not isinstance(holes, list):
        raise _FormatError("'holes' must be a list of rings")
    return Region(data["outer"], holes, points=data.get("points") or ())


def _from_cgshop(data: dict[str, Any]) -> Region:
    for key in ("points_x", "points_y", "region_boundary"):
        if key not in data:
            raise _FormatError(f"CG:SHOP instance without '{key}'")
    constraints = data.get("additional_constraints") or []
    if constraints:
        raise InvalidRegionError(
            f"the instance has {len(constraints)} additional constraint segments "
            "(a planar straight-line graph); constraint segments are not supported"
        )
    xs, ys, boundary = data["points_x"], data["points_y"], data["region_boundary"]
    if not (isinstance(xs, list) and isinstance(ys, list) and isinstance(boundary, list)):
        raise _FormatError("'points_x', 'points_y' and 'region_boundary' must be lists")
    if len(xs) != len(ys):
        raise _FormatError(f"'points_x' has {len(xs)} entries but 'points_y' has {len(ys)}")
    coords = []
    for k, (x, y) in enumerate(zip(xs, ys, strict=True)):
        for v in (x, y):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise _FormatError(f"point {k}: coordinate {v!r} is not a number")
            if isinstance(v, int) and float(v) != v:
                raise _FormatError(f"point {k}: coordinate {v} is not exactly a double")
        coords.append((float(x), float(y)))
    on_boundary = set()
    for k in boundary:
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k < len(coords):
            raise _FormatError(f"region_boundary: {k!r} is not a point index")
        on_boundary.add(k)
    from nonobtuse.region import _split_boundary_points

    outer = [coords[k] for k in boundary]
    points = [p for k, p in enumerate(coords) if k not in on_boundary]
    # Every point must be a vertex: a point lying on a boundary edge (point-set
    # instances have such points on the convex hull) becomes a 180-degree vertex.
    outer, points = _split_boundary_points(outer, points)  # type: ignore[assignment]
    return Region(outer, points=points)


def _from_geojson(data: Any) -> list[Region]:
    polygons: list[tuple[Any, list[Any]]] = []
    points: list[Any] = []

    def positions(obj: Any, what: str) -> list[list[float]]:
        if not isinstance(obj, list):
            raise _FormatError(f"{what}: expected a list of positions")
        out = []
        for p in obj:
            if not (isinstance(p, list) and len(p) >= 2 and _is_position(p[:2])):
                raise _FormatError(f"{what}: {p!r} is not a position [x, y]")
            out.append([float(p[0]), float(p[1])])
        return out

    def polygon(coords: Any, what: str) -> None:
        if not isinstance(coords, list) or not coords:
            raise _FormatError(f"{what}: expected a non-empty list of rings")
        rings = [positions(r, f"{what} ring {k}") for k, r in enumerate(coords)]
        polygons.append((rings[0], rings[1:]))

    def walk(obj: Any, what: str) -> None:
        if obj is None:
            return  # a Feature without geometry
        if not isinstance(obj, dict) or "type" not in obj:
            raise _FormatError(f"{what}: expected a GeoJSON object with a 'type'")
        kind = obj["type"]
        if kind == "FeatureCollection":
            feats = obj.get("features")
            if not isinstance(feats, list):
                raise _FormatError(f"{what}: FeatureCollection without a 'features' list")
            for k, f in enumerate(feats):
                walk(f, f"feature {k}")
        elif kind == "Feature":
            walk(obj.get("geometry"), f"{what} geometry")
        elif kind == "GeometryCollection":
            geoms = obj.get("geometries")
            if not isinstance(geoms, list):
                raise _FormatError(f"{what}: GeometryCollection without a 'geometries' list")
            for k, g in enumerate(geoms):
                walk(g, f"{what} geometry {k}")
        elif kind in ("Polygon", "MultiPolygon", "Point", "MultiPoint"):
            if "coordinates" not in obj:
                raise _FormatError(f"{what}: {kind} without 'coordinates'")
            coords = obj["coordinates"]
            if kind == "Polygon":
                polygon(coords, what)
            elif kind == "MultiPolygon":
                if not isinstance(coords, list):
                    raise _FormatError(f"{what}: expected a list of polygons")
                for k, c in enumerate(coords):
                    polygon(c, f"{what} polygon {k}")
            elif kind == "Point":
                points.extend(positions([coords], what))
            else:
                points.extend(positions(coords, what))
        else:
            raise _FormatError(
                f"{what}: unsupported GeoJSON type {kind!r} "
                "(expected Polygon, MultiPolygon, Point, MultiPoint, Feature or a collection)"
            )

    walk(data, "GeoJSON")
    return _components(polygons, points)


def _components(polygons: list[tuple[Any, list[Any]]], points: list[Any]) -> list[Region]:
    from nonobtuse.region import _regions_from_parts

    if not polygons:
        raise _FormatError("the file holds no polygon")
    return _regions_from_parts(polygons, points)


# --------------------------------------------------------------------------
# WKT
# --------------------------------------------------------------------------


def _from_wkt(text: str) -> list[Region]:
    import shapely
    import shapely.wkt

    try:
        geom = shapely.wkt.loads(text.strip())
    except (shapely.errors.ShapelyError, ValueError, TypeError) as err:
        raise _FormatError(f"not valid WKT ({err})") from None
    polygons: list[tuple[Any, list[Any]]] = []
    points: list[Any] = []

    def walk(g: Any) -> None:
        if g.is_empty:
            return
        if isinstance(g, shapely.Polygon):
            polygons.append(
                (
                    shapely.get_coordinates(g.exterior),
                    [shapely.get_coordinates(h) for h in g.interiors],
                )
            )
        elif isinstance(g, (shapely.Point, shapely.MultiPoint)):
            points.extend(shapely.get_coordinates(g).tolist())
        elif isinstance(g, (shapely.MultiPolygon, shapely.GeometryCollection)):
            for part in g.geoms:
                walk(part)
        else:
            raise _FormatError(
                f"unsupported WKT geometry {g.geom_type} (expected POLYGON or MULTIPOLYGON)"
            )

    walk(geom)
    return _components(polygons, points)


# --------------------------------------------------------------------------
# Triangle's .poly
# --------------------------------------------------------------------------


def _poly_lines(text: str, name: str):
    """Yield ``(line number, tokens)`` of non-blank lines, comments removed."""
    for number, line in enumerate(text.splitlines(), start=1):
        tokens = line.split("#", 1)[0].split()
        if tokens:
            yield number, tokens


class _Tokens:
    """Sequential access to the lines of a .poly or .node file."""

    def __init__(self, text: str, name: str):
        self.lines = list(_poly_lines(text, name))
        self.pos = 0
        self.name = name

    def next(self, what: str) -> tuple[int, list[str]]:
        if self.pos >= len(self.lines):
            raise _FormatError(f"{self.name}: unexpected end of file (expected {what})")
        line = self.lines[self.pos]
        self.pos += 1
        return line

    def done(self) -> bool:
        return self.pos >= len(self.lines)


def _number(token: str, cast: type, where: str) -> Any:
    try:
        value = cast(token)
    except ValueError:
        raise _FormatError(f"{where}: {token!r} is not a valid {cast.__name__}") from None
    return value


def _read_vertices(tok: _Tokens, header: tuple[int, list[str]]) -> tuple[list[int], list]:
    """Read a vertex header line and the vertex lines after it."""
    number, fields = header
    where = f"{tok.name} line {number}"
    if len(fields) < 2:
        raise _FormatError(f"{where}: expected '<# of vertices> <dimension> ...'")
    count = _number(fields[0], int, where)
    dim = _number(fields[1], int, where)
    if dim != 2:
        raise _FormatError(f"{where}: dimension is {dim}, only 2 is supported")
    ids, coords = [], []
    for _ in range(count):
        number, fields = tok.next(f"{count} vertices")
        where = f"{tok.name} line {number}"
        if len(fields) < 3:
            raise _FormatError(f"{where}: expected '<vertex #> <x> <y> ...'")
        ids.append(_number(fields[0], int, where))
        coords.append((_number(fields[1], float, where), _number(fields[2], float, where)))
    return ids, coords


def _from_poly(text: str, path: Path) -> list[Region]:
    from nonobtuse.region import _regions_from_rings

    tok = _Tokens(text, path.name)
    header = tok.next("the vertex header")
    if header[1] and header[1][0] == "0":
        node = path.with_suffix(".node")
        try:
            node_text = node.read_text(encoding="utf-8")
        except OSError as err:
            raise _FormatError(
                f"the vertices are in {node.name}, which cannot be read ({err})"
            ) from None
        ntok = _Tokens(node_text, node.name)
        ids, coords = _read_vertices(ntok, ntok.next("the vertex header"))
    else:
        ids, coords = _read_vertices(tok, header)
    row = {}
    for k, i in enumerate(ids):
        if i in row:
            raise _FormatError(f"vertex number {i} is used twice")
        row[i] = k

    number, fields = tok.next("the segment header")
    nseg = _number(fields[0], int, f"{tok.name} line {number}")
    adjacency: list[list[int]] = [[] for _ in coords]
    seen: dict[tuple[int, int], int] = {}
    for _ in range(nseg):
        number, fields = tok.next(f"{nseg} segments")
        where = f"{tok.name} line {number}"
        if len(fields) < 3:
            raise _FormatError(f"{where}: expected '<segment #> <endpoint> <endpoint> ...'")
        seg = _number(fields[0], int, where)
        ends = []
        for t in fields[1:3]:
            v = _number(t, int, where)
            if v not in row:
                raise _FormatError(f"{where}: segment {seg} uses unknown vertex {v}")
            ends.append(row[v])
        a, b = ends
        if a == b:
            raise _FormatError(f"{where}: segment {seg} joins vertex {ids[a]} to itself")
        key = (min(a, b), max(a, b))
        if key in seen:
            raise _FormatError(f"{where}: segment {seg} repeats segment {seen[key]}")
        seen[key] = seg
        adjacency[a].append(b)
        adjacency[b].append(a)

    seeds = []
    if not tok.done():
        number, fields = tok.next("the hole header")
        nholes = _number(fields[0], int, f"{tok.name} line {number}")
        for _ in range(nholes):
            number, fields = tok.next(f"{nholes} holes")
            where = f"{tok.name} line {number}"
            if len(fields) < 3:
                raise _FormatError(f"{where}: expected '<hole #> <x> <y>'")
            seeds.append((_number(fields[1], float, where), _number(fields[2], float, where)))
    # an optional regional attributes section follows; it does not change the region

    for k, nbrs in enumerate(adjacency):
        if len(nbrs) not in (0, 2):
            raise _FormatError(
                f"vertex {ids[k]} is an endpoint of {len(nbrs)} segments: the segments "
                "must form disjoint closed rings (constraint segments are not supported)"
            )
    rings, ring_ids = [], []
    visited = [False] * len(coords)
    for start, nbrs in enumerate(adjacency):
        if visited[start] or not nbrs:
            continue
        ring = [start]
        visited[start] = True
        prev, cur = start, nbrs[0]
        while cur != start:
            visited[cur] = True
            ring.append(cur)
            a, b = adjacency[cur]
            prev, cur = cur, (b if a == prev else a)
        rings.append([coords[k] for k in ring])
        ring_ids.append([ids[k] for k in ring])
    if not rings:
        raise _FormatError("the file has no segments, so no region")
    points = [coords[k] for k, nbrs in enumerate(adjacency) if not nbrs]
    return _regions_from_rings(rings, seeds, points, ids=ring_ids)  # type: ignore[arg-type]
