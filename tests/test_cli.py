"""The command line: every input format through ``mesh`` to every output family and back."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import nonobtuse
from nonobtuse import cli, examples
from nonobtuse.io.writers import (
    mesh_edges,
    parse_coordinate,
    read_cgshop_solution,
    read_mesh,
    triangles_from_edges,
    write_mesh,
)

ROOT = Path(nonobtuse.__file__).resolve().parent.parent
meshio = pytest.importorskip("meshio")


def certify(region, points, triangles):
    cert = nonobtuse.verify(region, points, triangles)
    assert cert.valid, cert.summary()
    assert cert.ok(), cert.summary()
    return cert


def run(argv, capsys):
    code = cli.main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


# --------------------------------------------------------------------------
# input files, one per format the readers know
# --------------------------------------------------------------------------

HOLES = examples.get("holes")


def _ring(r, close=False):
    r = np.asarray(r, float).tolist()
    return r + r[:1] if close else r


def write_inputs(d: Path) -> dict[str, tuple[Path, object]]:
    """{format: (file, the region it describes)}."""
    out = {}
    rings = [_ring(HOLES.outer, True)] + [_ring(h, True) for h in HOLES.holes]
    p = d / "holes.geojson"
    p.write_text(json.dumps({"type": "Polygon", "coordinates": rings}))
    out["geojson"] = (p, HOLES)

    def wkt_ring(r):
        return "(" + ", ".join(f"{x!r} {y!r}" for x, y in r) + ")"

    p = d / "holes.wkt"
    p.write_text("POLYGON (" + ", ".join(wkt_ring(r) for r in rings) + ")")
    out["wkt"] = (p, HOLES)

    verts, segs, k = [], [], 0
    holes_pts = []
    for j, ring in enumerate([HOLES.outer, *HOLES.holes]):
        ring = np.asarray(ring, float).tolist()
        n = len(ring)
        for i in range(n):
            verts.append((k + i + 1, *ring[i]))
            segs.append((k + i + 1, k + (i + 1) % n + 1))
        k += n
        if j > 0:
            holes_pts.append(np.mean(ring, axis=0).tolist())  # the holes here are convex
    lines = [f"{len(verts)} 2 0 0"] + [f"{i} {x!r} {y!r}" for i, x, y in verts]
    lines += [f"{len(segs)} 0"] + [f"{i + 1} {a} {b}" for i, (a, b) in enumerate(segs)]
    lines += [f"{len(holes_pts)}"] + [f"{i + 1} {x!r} {y!r}" for i, (x, y) in enumerate(holes_pts)]
    p = d / "holes.poly"
    p.write_text("\n".join(lines) + "\n")
    out["poly"] = (p, HOLES)

    p = d / "rings.json"
    doc = {"outer": _ring(HOLES.outer), "holes": [_ring(h) for h in HOLES.holes]}
    p.write_text(json.dumps(doc))
    out["json-rings"] = (p, HOLES)

    # a CG:SHOP 2025 instance: an integer polygon and interior points
    xs = [0, 40, 40, 22, 0, 10, 31, 17]
    ys = [0, 0, 30, 16, 30, 12, 7, 14]
    inst = {
        "content_type": "CG_SHOP_2025_Instance",
        "instance_uid": "cli-test-0",
        "num_points": len(xs),
        "points_x": xs,
        "points_y": ys,
        "region_boundary": [0, 1, 2, 3, 4],
        "num_constraints": 0,
        "additional_constraints": [],
    }
    p = d / "instance.json"
    p.write_text(json.dumps(inst))
    from nonobtuse.io.readers import read_region

    out["cgshop"] = (p, read_region(p))
    return out


OUTPUTS = [
    ".vtu",
    ".msh",
    ".xdmf",
    ".obj",
    ".ply",
    ".off",
    ".stl",
    ".json",
    ".node",
    ".solution.json",
]


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    return write_inputs(tmp_path_factory.mktemp("inputs"))


@pytest.mark.parametrize("fmt", ["geojson", "wkt", "poly", "json-rings", "cgshop", "builtin"])
def test_every_input_to_every_output(fmt, inputs, tmp_path, capsys):
    if fmt == "builtin":
        src, region = "points", examples.get("points")
    else:
        src, region = inputs[fmt]
    ref = nonobtuse.triangulate(region)
    certify(region, ref.points, ref.triangles)
    for suffix in OUTPUTS:
        if suffix == ".xdmf":
            pytest.importorskip("h5py")
        out = tmp_path / f"mesh{suffix}"
        code, stdout, err = run(["mesh", src, "-o", out, "-q"], capsys)
        assert code == 0, err
        assert err == ""
        if suffix == ".solution.json":
            check_solution(out, ref, region, src if fmt == "cgshop" else None)
            continue
        pts, tris = read_mesh(out)
        if suffix == ".stl":  # single precision facets
            assert len(tris) == ref.n_triangles
            np.testing.assert_allclose(pts[tris], ref.points[ref.triangles], rtol=1e-6, atol=1e-6)
            continue
        np.testing.assert_array_equal(pts, ref.points)
        np.testing.assert_array_equal(tris, ref.triangles)
        certify(region, pts, tris)
        if suffix in (".vtu", ".msh", ".xdmf"):
            m = meshio.read(out)
            assert set(m.cell_data) >= {"construction", "max_angle"}
            assert m.cell_data["max_angle"][0].max() <= 90 + 1e-8
        for f in tmp_path.iterdir():
            f.unlink()


def check_solution(path, ref, region, instance_path):
    sol = json.loads(path.read_text())
    assert sol["content_type"] == "CG_SHOP_2025_Solution"
    for v in sol["steiner_points_x"] + sol["steiner_points_y"]:
        assert isinstance(v, int) or (isinstance(v, str) and "/" in v)
    if instance_path is not None:
        inst = json.loads(Path(instance_path).read_text())
        assert sol["instance_uid"] == inst["instance_uid"]
    else:
        blocks = [
            np.asarray(r, float).reshape(-1, 2)
            for r in (region.outer, *region.holes, region.points)
        ]
        given = np.vstack(blocks)
        inst = {"points_x": given[:, 0].tolist(), "points_y": given[:, 1].tolist()}
    pts, edges = read_cgshop_solution(path, inst)
    # exact coordinates: every mesh point comes back bit for bit
    assert len(pts) == ref.n_points
    assert {tuple(p) for p in pts.tolist()} == {tuple(p) for p in ref.points.tolist()}
    assert len(edges) == len(mesh_edges(ref.triangles))
    tris = triangles_from_edges(pts, edges)
    if len(region.holes):
        import shapely

        c = pts[tris].mean(axis=1)
        tris = tris[shapely.contains_xy(region.to_shapely(), c[:, 0], c[:, 1])]
    assert len(tris) == ref.n_triangles
    certify(region, pts, tris)


def test_exact_rationals():
    for x in [0.1, -2.5, 1e-300, 3.0, -7.0, 2.0**60 + 2.0**9]:
        from nonobtuse.io.writers import exact_coordinate

        v = exact_coordinate(x)
        assert parse_coordinate(v) == Fraction(x)
        assert isinstance(v, int) == (x == int(x))


def test_solution_verifies_through_the_cli(inputs, tmp_path, capsys):
    src, _ = inputs["cgshop"]
    out = tmp_path / "x.solution.json"
    assert run(["mesh", src, "-o", out, "-q"], capsys)[0] == 0
    code, stdout, _ = run(["verify", out, "--region", src], capsys)
    assert code == 0, stdout
    assert "accepted" in stdout


# --------------------------------------------------------------------------
# verify
# --------------------------------------------------------------------------


def test_verify_accepts_good_and_rejects_broken(tmp_path, capsys):
    region = examples.get("l-shape")
    tri = nonobtuse.triangulate(region)
    certify(region, tri.points, tri.triangles)
    good = tmp_path / "good.vtu"
    write_mesh(tri, good)
    code, out, _ = run(["verify", good, "--region", "l-shape"], capsys)
    assert code == 0 and "VALID" in out

    # a missing triangle: a hole in the mesh
    holey = tmp_path / "holey.json"
    write_mesh((tri.points, tri.triangles[1:]), holey)
    code, out, _ = run(["verify", holey, "--region", "l-shape"], capsys)
    assert code == 1 and "INVALID" in out

    # a moved Steiner point: still a triangulation, but with obtuse angles
    # (the Steiner corner with the largest angle, moved halfway to the
    # opposite side's midpoint, makes that angle obtuse)
    pts = tri.points.copy()
    angles = np.where(tri.triangles >= len(region.outer), tri.angles(), -1.0)
    t, c = np.unravel_index(np.argmax(angles), angles.shape)
    k = tri.triangles[t, c]
    opposite = pts[np.delete(tri.triangles[t], c)].mean(axis=0)
    pts[k] += 0.5 * (opposite - pts[k])
    tris = tri.triangles
    moved = tmp_path / "moved.json"
    write_mesh((pts, tris), moved)
    cert = nonobtuse.verify(region, pts, tris)
    code, out, _ = run(["verify", moved, "--region", "l-shape"], capsys)
    assert code == (0 if cert.ok() else 1)
    assert not cert.ok()

    # out-of-range indices: rejected, not a crash
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"points": [[0, 0], [1, 0], [0, 1]], "triangles": [[0, 1, 2]]}))
    code, out, _ = run(["verify", bad, "--region", "l-shape"], capsys)
    assert code == 1


# --------------------------------------------------------------------------
# bad inputs: one line, exit 2, nothing written
# --------------------------------------------------------------------------


def bad_cases(d: Path):
    bow = d / "bow.json"
    bow.write_text(json.dumps({"outer": [[0, 0], [1, 1], [1, 0], [0, 1]]}))
    broken = d / "broken.json"
    broken.write_text("{not json")
    garbage = d / "garbage.geojson"
    garbage.write_text(json.dumps({"type": "Point", "coordinates": "x"}))
    pts = d / "pts.txt"
    pts.write_text("1 2 3\n")
    return [
        (["mesh", d / "missing.json", "-o", d / "out.vtu"], "missing.json"),
        (["mesh", bow, "-o", d / "out.vtu"], "bow.json"),
        (["mesh", broken, "-o", d / "out.vtu"], "broken.json"),
        (["mesh", garbage, "-o", d / "out.vtu"], "garbage.geojson"),
        (["mesh", "no-such-example", "-o", d / "out.vtu"], "no-such-example"),
        (["mesh", "square", "-o", d / "out.unknown"], "out.unknown"),
        (["mesh", "square", "-o", d / "out.vtu", "--points", pts], "pts.txt"),
        (["mesh", "square", "-o", d / "out.vtu", "--png", d / "out.jpg"], "out.jpg"),
        (["verify", d / "missing.vtu", "--region", "square"], "missing.vtu"),
        (["verify", broken, "--region", "square"], "broken.json"),
        (["animate", bow, "-o", d / "out.gif"], "bow.json"),
        (["animate", "square", "-o", d / "out.avi"], "out.avi"),
    ]


def test_bad_inputs_exit_2_with_one_line(tmp_path, capsys):
    for argv, name in bad_cases(tmp_path):
        code, out, err = run(argv, capsys)
        assert code == 2, (argv, out, err)
        lines = [ln for ln in err.splitlines() if ln.startswith("nonobtuse: error")]
        assert len(lines) == 1, err
        assert name in lines[0], err
        assert "Traceback" not in err
        assert not any(p.name.startswith("out") for p in tmp_path.iterdir()), argv


def test_bad_command_line(capsys):
    code, _, err = run(["mesh"], capsys)
    assert code == 2 and "nonobtuse: error" in err
    code, _, err = run(["frobnicate"], capsys)
    assert code == 2


def test_point_holes_from_a_file(tmp_path, capsys):
    pts = tmp_path / "pts.txt"
    pts.write_text("# extra point holes\n0.25 0.5\n0.75, 0.25\n")
    out = tmp_path / "m.json"
    code, _, err = run(["mesh", "square", "-o", out, "--points", pts, "-q"], capsys)
    assert code == 0, err
    p, t = read_mesh(out)
    region = nonobtuse.Region(examples.get("square").outer, points=[(0.25, 0.5), (0.75, 0.25)])
    certify(region, p, t)


def test_stats_and_png(tmp_path, capsys):
    out, png = tmp_path / "m.msh", tmp_path / "m.png"
    code, stdout, err = run(["mesh", "star", "-o", out, "--png", png, "--stats"], capsys)
    assert code == 0, err
    for word in (
        "triangles per vertex",
        "largest angle",
        "excess",
        "time per stage",
        "subdivision",
        "VALID",
    ):
        assert word in stdout
    assert png.read_bytes().startswith(b"\x89PNG")
    pts, tris = read_mesh(out)
    certify(examples.get("star"), pts, tris)


def test_examples_lists_every_builtin(capsys):
    code, out, _ = run(["examples"], capsys)
    assert code == 0
    for name in examples.names():
        assert name in out


def test_every_builtin_is_valid_and_meshes():
    for name in examples.names():
        r = examples.get(name)
        tri = nonobtuse.triangulate(r)
        certify(r, tri.points, tri.triangles)
    r = examples.get("fig11")
    assert 35 <= r.n_vertices <= 45 and 2 <= len(r.holes) <= 3
    with pytest.raises(KeyError, match="fig11"):
        examples.get("nope")


def test_animate_command(tmp_path, capsys):
    out = tmp_path / "steps.gif"
    code, stdout, err = run(["animate", "square", "-o", out, "--max-frames", "4"], capsys)
    assert code == 0, err
    from PIL import Image

    assert Image.open(out).n_frames == 4


def test_demo(tmp_path, capsys):
    code, out, err = run(["demo", "--out", tmp_path / "demo", "--max-frames", "4"], capsys)
    assert code == 0, err
    names = sorted(p.name for p in (tmp_path / "demo").iterdir())
    assert {"fig11.json", "fig11.png", "fig11-steps.gif", "fig11-angles.png"} <= set(names)
    for n in names:
        assert n in out
    pts, tris = read_mesh(tmp_path / "demo" / "fig11.json")
    certify(examples.get("fig11"), pts, tris)


# --------------------------------------------------------------------------
# as a subprocess
# --------------------------------------------------------------------------


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def test_python_m_mesh_and_bad_input(tmp_path):
    out = tmp_path / "m.vtu"
    r = subprocess.run(
        [sys.executable, "-m", "nonobtuse", "mesh", "l-shape", "-o", str(out)],
        capture_output=True,
        text=True,
        env=_env(),
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    pts, tris = read_mesh(out)
    certify(examples.get("l-shape"), pts, tris)
    r = subprocess.run(
        [sys.executable, "-m", "nonobtuse", "mesh", "nope.json", "-o", "x.vtu"],
        capture_output=True,
        text=True,
        env=_env(),
        cwd=tmp_path,
    )
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "nope.json" in r.stderr
    assert not (tmp_path / "x.vtu").exists()


def test_python_m_examples():
    r = subprocess.run(
        [sys.executable, "-m", "nonobtuse", "examples"], capture_output=True, text=True, env=_env()
    )
    assert r.returncode == 0 and "fig11" in r.stdout


# --------------------------------------------------------------------------
# writers and readers directly
# --------------------------------------------------------------------------


def test_triangle_files_zero_based_and_malformed(tmp_path):
    region = examples.get("square")
    tri = nonobtuse.triangulate(region)
    certify(region, tri.points, tri.triangles)
    write_mesh(tri, tmp_path / "a.ele")
    assert (tmp_path / "a.node").exists()
    node = (tmp_path / "a.node").read_text().splitlines()
    ele = (tmp_path / "a.ele").read_text().splitlines()
    assert node[1].split()[:2] == [str(tri.n_points), "2"]
    # renumber from 0, as Triangle's -z switch writes
    (tmp_path / "b.node").write_text(
        "\n".join(
            [node[1]] + [" ".join([str(int(r.split()[0]) - 1), *r.split()[1:]]) for r in node[2:]]
        )
    )
    (tmp_path / "b.ele").write_text(
        "\n".join([ele[1]] + [" ".join([str(int(v) - 1) for v in r.split()[:4]]) for r in ele[2:]])
    )
    pts, tris = read_mesh(tmp_path / "b.node")
    np.testing.assert_array_equal(pts, tri.points)
    np.testing.assert_array_equal(tris, tri.triangles)
    (tmp_path / "c.node").write_text("3 2 0 0\n1 0 0\n2 1 0\n")
    (tmp_path / "c.ele").write_text("1 3 0\n1 1 2 3\n")
    with pytest.raises(ValueError, match="c.node: header says 3 nodes, found 2"):
        read_mesh(tmp_path / "c.ele")
    with pytest.raises(ValueError, match="needs both"):
        read_mesh(tmp_path / "d.node")


def test_failed_write_leaves_nothing(tmp_path, monkeypatch):
    tri = nonobtuse.triangulate(examples.get("square"))
    certify(tri.region, tri.points, tri.triangles)

    def boom(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(meshio, "write", boom)
    with pytest.raises(ValueError, match="disk full"):
        write_mesh(tri, tmp_path / "m.vtu")
    assert list(tmp_path.iterdir()) == []


def test_to_pyvista():
    pv = pytest.importorskip("pyvista")
    from nonobtuse.io.writers import CONSTRUCTION_CODES, to_pyvista

    tri = nonobtuse.triangulate(examples.get("holes"))
    certify(tri.region, tri.points, tri.triangles)
    mesh = to_pyvista(tri)
    assert isinstance(mesh, pv.PolyData)
    assert mesh.n_cells == tri.n_triangles and mesh.n_points == tri.n_points
    codes = np.asarray(mesh.cell_data["construction"])
    assert set(codes.tolist()) <= set(CONSTRUCTION_CODES.values())
    assert np.asarray(mesh.cell_data["max_angle"]).max() <= 90 + 1e-8
