"""Tests of the file readers: round trips through every format, CG:SHOP, bad files."""

import json
from collections import Counter

import numpy as np
import pytest
import shapely
from shapes import SHAPES, cgshop_category, cgshop_files, cgshop_instances

from nonobtuse.errors import InvalidRegionError
from nonobtuse.io import read_region, read_regions
from nonobtuse.region import Region


def square(x0, y0, side):
    return [(x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side)]


def canonical(ring):
    """A ring as a tuple of vertices, rotated to start at its smallest vertex."""
    rows = [tuple(map(float, p)) for p in ring]
    k = rows.index(min(rows))
    return tuple(rows[k:] + rows[:k])


def assert_same_region(a: Region, b: Region):
    assert canonical(a.outer) == canonical(b.outer)
    assert sorted(map(canonical, a.holes)) == sorted(map(canonical, b.holes))
    assert sorted(map(tuple, a.points.tolist())) == sorted(map(tuple, b.points.tolist()))


@pytest.fixture
def region():
    """Holes, point holes, a clockwise input and a collinear vertex."""
    return Region(
        [(0, 0), (5, 0), (10, 0), (10, 10), (0, 10)],
        [square(1, 1, 2), [(6, 6), (8, 6), (7, 8)]],
        points=[(5, 5), (2.5, 7.25), (9, 1)],
    )


def closed(ring):
    ring = np.asarray(ring).tolist()
    return ring + ring[:1]


def geojson_polygon(region):
    return {"type": "Polygon", "coordinates": [closed(r) for r in region.rings]}


def wkt_polygon(rings):
    """WKT of a polygon with every double written exactly (shapely's .wkt rounds)."""

    def ring(r):
        return "(" + ", ".join(f"{float(x)!r} {float(y)!r}" for x, y in closed(r)) + ")"

    return "POLYGON (" + ", ".join(ring(r) for r in rings) + ")"


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text if isinstance(text, str) else json.dumps(text))
    return path


# --------------------------------------------------------------------------
# Round trips
# --------------------------------------------------------------------------


def test_geojson_polygon(tmp_path, region):
    bare = Region(region.outer, region.holes)
    path = write(tmp_path, "r.geojson", geojson_polygon(region))
    assert_same_region(read_region(path), bare)


def test_geojson_feature_collection_with_points(tmp_path, region):
    pts = region.points.tolist()
    data = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "Point", "coordinates": pts[0]},
            },
            {"type": "Feature", "properties": {"name": "P"}, "geometry": geojson_polygon(region)},
            {
                "type": "Feature",
                "properties": {},
                "geometry": {"type": "MultiPoint", "coordinates": pts[1:]},
            },
            {"type": "Feature", "properties": {}, "geometry": None},
        ],
    }
    for name in ("r.geojson", "r.json"):
        assert_same_region(read_region(write(tmp_path, name, data)), region)
    feature = {"type": "Feature", "geometry": geojson_polygon(region)}
    assert read_region(write(tmp_path, "f.geojson", feature)).n_vertices == region.n_vertices
    # 3-d positions are accepted (z dropped)
    poly3 = {"type": "Polygon", "coordinates": [[[0, 0, 1], [1, 0, 1], [0, 1, 1], [0, 0, 1]]]}
    assert read_region(write(tmp_path, "z.geojson", poly3)).n_vertices == 3


def test_geojson_multipolygon(tmp_path):
    a, b = Region(square(0, 0, 4), [square(1, 1, 1)]), Region(square(10, 0, 2))
    data = {
        "type": "GeometryCollection",
        "geometries": [
            {
                "type": "MultiPolygon",
                "coordinates": [[closed(r) for r in a.rings], [closed(r) for r in b.rings]],
            },
            {"type": "MultiPoint", "coordinates": [[11, 1], [3, 3]]},
        ],
    }
    path = write(tmp_path, "m.geojson", data)
    parts = read_regions(path)
    assert len(parts) == 2
    assert_same_region(parts[0], Region(a.outer, a.holes, points=[(3, 3)]))
    assert_same_region(parts[1], Region(b.outer, points=[(11, 1)]))
    with pytest.raises(InvalidRegionError, match="2 separate polygons.*read_regions"):
        read_region(path)


def test_wkt(tmp_path, region):
    bare = Region(region.outer, region.holes)
    path = write(tmp_path, "r.wkt", bare.to_shapely().wkt)
    assert_same_region(read_region(path), bare)
    coll = shapely.GeometryCollection([bare.to_shapely(), shapely.MultiPoint(region.points)])
    assert_same_region(read_region(write(tmp_path, "c.wkt", coll.wkt)), region)
    multi = shapely.MultiPolygon(
        [shapely.Polygon(square(0, 0, 1)), shapely.Polygon(square(2, 0, 1))]
    )
    assert len(read_regions(write(tmp_path, "m.wkt", multi.wkt))) == 2
    # sniffed without the extension
    assert_same_region(read_region(write(tmp_path, "r.txt", bare.to_shapely().wkt)), bare)


def poly_text(region, *, base=1, node_file=False, seeds=None, rings=None):
    """Triangle .poly text for ``region`` (vertex attributes, markers and comments).

    With ``rings`` given, those rings (and the ``seeds``) are written instead.
    """
    if rings is None:
        rings = region.rings
    else:
        region = None
    n_ring_vertices = sum(len(r) for r in rings)
    lines = ["# written by the test", ""]
    verts, segs = [], []
    for ring in rings:
        first = len(verts)
        for k, p in enumerate(ring):
            verts.append(p)
            segs.append((first + k, first + (k + 1) % len(ring)))
    verts += [] if region is None else list(region.points)
    vertex_lines = [f"{len(verts)} 2 1 1  # vertices, dim, attributes, markers"]
    vertex_lines += [
        f"{k + base} {float(p[0])!r} {float(p[1])!r} 0.5 {int(k < n_ring_vertices)}"
        for k, p in enumerate(verts)
    ]
    if node_file:
        lines.append("0 2 1 1")
    else:
        lines += vertex_lines
    lines.append(f"{len(segs)} 1")
    lines += [f"{k + base} {a + base} {b + base} 1   # segment" for k, (a, b) in enumerate(segs)]
    if seeds is None:
        seeds = [shapely.Polygon(h).representative_point().coords[0] for h in region.holes]
    lines.append(f"{len(seeds)}")
    lines += [f"{k + base} {float(x)!r} {float(y)!r}" for k, (x, y) in enumerate(seeds)]
    lines += ["1", "1 5.0 5.0 7 0.1  # a regional attribute"]
    return "\n".join(lines) + "\n", "\n".join(vertex_lines) + "\n"


@pytest.mark.parametrize("base", [0, 1])
def test_poly(tmp_path, region, base):
    text, _ = poly_text(region, base=base)
    assert_same_region(read_region(write(tmp_path, "r.poly", text)), region)


def test_poly_with_node_file(tmp_path, region):
    text, node = poly_text(region, node_file=True)
    write(tmp_path, "r.node", node)
    assert_same_region(read_region(write(tmp_path, "r.poly", text)), region)


def test_poly_components_and_islands(tmp_path):
    # a square with a hole, an island inside the hole, and a separate square
    a = Region(square(0, 0, 10), [square(2, 2, 6)])
    island = Region(square(4, 4, 2))
    b = Region(square(20, 0, 1))
    big = square(-100, -100, 300)  # bounds a face that holds a seed: removed
    rings = [np.array(big, dtype=float), *a.rings, island.outer, b.outer]
    text, _ = poly_text(None, rings=rings, seeds=[(3, 3), (-50, -50)])
    regions = read_regions(write(tmp_path, "c.poly", text))
    assert len(regions) == 3
    got = sorted(regions, key=lambda r: r.bounds)
    assert canonical(got[0].outer) == canonical(a.outer) and len(got[0].holes) == 1
    assert canonical(got[1].outer) == canonical(island.outer)
    assert canonical(got[2].outer) == canonical(b.outer)


def test_cgshop_synthetic(tmp_path):
    data = {
        "instance_uid": "toy",
        "num_points": 6,
        "points_x": [0, 4, 4, 0, 1, 2],
        "points_y": [0, 0, 4, 4, 1, 0],
        "region_boundary": [0, 1, 2, 3],
        "num_constraints": 0,
        "additional_constraints": [],
    }
    region = read_region(write(tmp_path, "toy.instance.json", data))
    # (2, 0) is on the boundary: it becomes a 180-degree vertex
    assert_same_region(region, Region([(0, 0), (2, 0), (4, 0), (4, 4), (0, 4)], points=[(1, 1)]))
    data["additional_constraints"] = [[0, 2]]
    with pytest.raises(
        InvalidRegionError, match="toy2.instance.json.*constraint segments are not supported"
    ):
        read_region(write(tmp_path, "toy2.instance.json", data))


def test_plain_json(tmp_path, region):
    data = {
        "outer": region.outer.tolist(),
        "holes": [h.tolist() for h in region.holes],
        "points": region.points.tolist(),
    }
    assert_same_region(read_region(write(tmp_path, "r.json", data)), region)
    rings = [r.tolist() for r in region.rings]
    assert_same_region(
        read_region(write(tmp_path, "l.json", rings)), Region(region.outer, region.holes)
    )
    assert_same_region(read_region(write(tmp_path, "o.json", rings[0])), Region(region.outer))
    assert_same_region(read_region(write(tmp_path, "r.dat", data)), region)  # sniffed


@pytest.mark.parametrize(
    "name", ["grid_holes", "point_holes", "offset_1e6", "scaled_1e-4", "spikes"]
)
def test_fixture_shapes_survive_every_format(tmp_path, name):
    region = SHAPES[name]()
    bare = Region(region.outer, region.holes)
    text, _ = poly_text(region)
    files = {
        "s.poly": (text, region),
        "s.wkt": (wkt_polygon(bare.rings), bare),
        "s.geojson": (json.dumps(geojson_polygon(region)), bare),
        "s.json": (
            json.dumps(
                {
                    "outer": region.outer.tolist(),
                    "holes": [h.tolist() for h in region.holes],
                    "points": region.points.tolist(),
                }
            ),
            region,
        ),
    }
    for fname, (content, want) in files.items():
        got = read_region(write(tmp_path, fname, content))
        assert_same_region(got, want)


# --------------------------------------------------------------------------
# CG:SHOP 2025 benchmark instances
# --------------------------------------------------------------------------


def test_cgshop_polygon_instances_load():
    counts = Counter()
    for uid, region in cgshop_instances(("ortho", "simple-polygon", "point-set")):
        path = next(
            f for f in cgshop_files((cgshop_category(uid),)) if f.name.startswith(uid + ".")
        )
        data = json.loads(path.read_text())
        assert region.n_vertices + len(region.points) == data["num_points"], uid
        assert region.to_shapely().is_valid
        counts[cgshop_category(uid)] += 1
        if cgshop_category(uid) != "point-set":
            assert len(region.points) == 0 and region.n_vertices == data["num_points"]
    assert counts == {"ortho": 13, "simple-polygon": 22, "point-set": 40}


def test_cgshop_exterior_instances_are_refused():
    files = cgshop_files(("simple-polygon-exterior", "simple-polygon-exterior-20"))
    assert len(files) == 75
    for f in files:
        with pytest.raises(
            InvalidRegionError, match="constraint segments are not supported"
        ) as info:
            read_region(f)
        assert f.name in str(info.value)


# --------------------------------------------------------------------------
# Bad files
# --------------------------------------------------------------------------

BAD_FILES = {
    "bad.json": ("{not json", "not valid JSON"),
    "number.json": ("42", "unrecognised JSON"),
    "keys.json": (json.dumps({"vertices": []}), "unrecognised JSON"),
    "typo.json": (json.dumps({"outer": square(0, 0, 1), "hole": []}), "unknown keys ['hole']"),
    "empty.json": ("[]", "empty"),
    "line.geojson": (
        json.dumps({"type": "LineString", "coordinates": [[0, 0], [1, 1]]}),
        "unsupported GeoJSON type 'LineString'",
    ),
    "nocoords.geojson": (json.dumps({"type": "Polygon"}), "without 'coordinates'"),
    "badpos.geojson": (
        json.dumps({"type": "Polygon", "coordinates": [[[0, "a"], [1, 0], [0, 1]]]}),
        "is not a position",
    ),
    "nopoly.geojson": (
        json.dumps({"type": "FeatureCollection", "features": []}),
        "holds no polygon",
    ),
    "selfcross.geojson": (
        json.dumps({"type": "Polygon", "coordinates": [[[0, 0], [3, 0], [0, 1], [1, 1], [0, 0]]]}),
        "ring 0 (outer) edges 1 and 3 intersect",
    ),
    "garbage.wkt": ("POLYGON ((0 0, 1 0,", "not valid WKT"),
    "line.wkt": ("LINESTRING (0 0, 1 1)", "unsupported WKT geometry LineString"),
    "truncated.poly": ("4 2 0 0\n1 0 0\n2 1 0\n", "unexpected end of file"),
    "nan.poly": (
        "3 2 0 0\n1 0 0\n2 x 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n",
        "'x' is not a valid float",
    ),
    "dim3.poly": ("3 3 0 0\n", "dimension is 3"),
    "tee.poly": (
        "4 2 0 0\n1 0 0\n2 1 0\n3 0 1\n4 1 1\n4 0\n1 1 2\n2 2 3\n3 3 1\n4 1 4\n0\n",
        "vertex 1 is an endpoint of 3 segments",
    ),
    "open.poly": ("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n2 0\n1 1 2\n2 2 3\n0\n", "endpoint of 1 segments"),
    "unknown.poly": (
        "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 9\n0\n",
        "unknown vertex 9",
    ),
    "inner.poly": (
        "8 2 0 0\n1 0 0\n2 4 0\n3 4 4\n4 0 4\n5 1 1\n6 2 1\n7 2 2\n8 1 2\n"
        "8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n0\n",
        "constraints) are not supported",
    ),
    "nosegments.poly": ("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n0 0\n0\n", "no segments"),
    "nonode.poly": ("0 2 0 0\n0 0\n0\n", "nonode.node"),
    "dupseg.poly": (
        "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n4 0\n1 1 2\n2 2 3\n3 3 1\n4 2 1\n0\n",
        "repeats segment 1",
    ),
    "seedonring.poly": (
        "3 2 0 0\n1 0 0\n2 2 0\n3 0 2\n3 0\n1 1 2\n2 2 3\n3 3 1\n1\n1 1 0\n",
        "hole point 0 at (1.0, 0.0) lies on segment ring 0",
    ),
    "allholes.poly": (
        "3 2 0 0\n1 0 0\n2 2 0\n3 0 2\n3 0\n1 1 2\n2 2 3\n3 3 1\n1\n1 0.5 0.5\n",
        "no region is left",
    ),
    "outside.json": (
        json.dumps({"outer": square(0, 0, 1), "points": [[5, 5]]}),
        "point hole 0 at (5.0, 5.0) lies outside the region",
    ),
    "cgshop.json": (
        json.dumps({"instance_uid": "x", "points_x": [0, 1], "points_y": [0]}),
        "CG:SHOP instance without 'region_boundary'",
    ),
    "cgshop2.json": (
        json.dumps(
            {
                "instance_uid": "x",
                "points_x": [0, 1, 0],
                "points_y": [0, 0, 1],
                "region_boundary": [0, 1, 7],
            }
        ),
        "region_boundary: 7 is not a point index",
    ),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_name_the_file_and_the_problem(tmp_path, name):
    content, problem = BAD_FILES[name]
    path = write(tmp_path, name, content)
    with pytest.raises(InvalidRegionError) as info:
        read_regions(path)
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert problem in message, message


def test_missing_file(tmp_path):
    path = tmp_path / "missing.geojson"
    with pytest.raises(InvalidRegionError, match="missing.geojson: cannot read the file"):
        read_region(path)
    with pytest.raises(InvalidRegionError, match="cannot read the file"):
        read_region(str(tmp_path))  # a directory
    (tmp_path / "binary.wkt").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(InvalidRegionError, match="binary.wkt"):
        read_region(tmp_path / "binary.wkt")
