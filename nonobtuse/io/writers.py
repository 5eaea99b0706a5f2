"""Writing meshes: every meshio format, Triangle's .node/.ele, JSON, CG:SHOP 2025.

:func:`write_mesh` picks the format from the file name:

``*.solution.json``
    A CG:SHOP 2025 solution (``content_type`` ``"CG_SHOP_2025_Solution"``):
    the Steiner points (every mesh point that is not a point of the instance)
    and every edge of the mesh, indices counting the instance's points first.
    Coordinates are exact: an integer, or the double's exact value as a
    ``"p/q"`` string (the competition's format accepts only these).
``*.json``
    ``{"format": "nonobtuse-mesh", "points", "triangles", "kinds"}`` with
    coordinates written so that they read back bit for bit.
``*.node`` / ``*.ele``
    Jonathan Shewchuk's Triangle format, both files of the pair, 1-based,
    boundary markers on the nodes and the construction code as the
    triangles' attribute.
any meshio suffix (``.vtu``, ``.vtk``, ``.msh``, ``.xdmf``, ``.obj``, ``.ply``, ``.off``, ...)
    Through :func:`to_meshio`: points with z = 0, one triangle block, and
    where the format stores cell data, ``"construction"`` (the codes of
    :data:`CONSTRUCTION_CODES`) and ``"max_angle"`` (each triangle's largest
    angle in degrees).  Gmsh files also name the constructions as physical
    groups.

Every write is atomic: the files are written into a temporary folder beside
the output and renamed into place only when complete, so an error leaves
nothing half-written.  meshio, pyvista and h5py are imported only when used.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from fractions import Fraction
from pathlib import Path

import numpy as np

#: integer codes of the Section 4 constructions in cell data (stable across meshes);
#: a name not listed gets a code from 100 up, in sorted order
CONSTRUCTION_CODES = {
    "corner": 1,
    "three-sided straight": 2,
    "three-arc contact": 3,
    "three-arc incentre": 4,
    "four-sided power fan": 5,
    "four-sided kites": 6,
    "four-sided centring disk": 7,
    "simplified": 8,
}
#: meshio formats whose writers store cell data of ours (the others get the bare mesh)
_CELL_DATA_FORMATS = {"gmsh", "gmsh22", "vtk", "vtu", "xdmf", "hmf", "med", "tecplot"}
_IO_HINT = 'pip install "nonobtuse[io]"'


# --------------------------------------------------------------------------
# mesh pieces
# --------------------------------------------------------------------------


def _arrays(tri):
    """points (N, 2) float64, triangles (M, 3) int64, kinds (M,) of a mesh-like object."""
    if isinstance(tri, tuple | list) and len(tri) in (2, 3):
        pts, tris = tri[0], tri[1]
        kinds = tri[2] if len(tri) == 3 else None
    else:
        pts, tris = tri.points, tri.triangles
        kinds = getattr(tri, "kinds", None)
    pts = np.asarray(pts, dtype=np.float64)
    tris = np.asarray(tris, dtype=np.int64)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"points must have shape (N, 2), got {pts.shape}")
    if tris.ndim != 2 or tris.shape[1] != 3:
        raise ValueError(f"triangles must have shape (M, 3), got {tris.shape}")
    if kinds is None:
        kinds = np.full(len(tris), "", dtype=object)
    return pts, tris, np.asarray(kinds, dtype=object)


def construction_codes(kinds) -> tuple[np.ndarray, dict[str, int]]:
    """(codes (M,) int32, legend name -> code) for the triangles' construction names."""
    kinds = np.asarray(kinds, dtype=object)
    names = sorted(set(kinds.tolist()))
    legend = {}
    extra = 100
    for name in names:
        if name in CONSTRUCTION_CODES:
            legend[name] = CONSTRUCTION_CODES[name]
        else:
            legend[name] = extra
            extra += 1
    codes = np.fromiter((legend[k] for k in kinds), np.int32, len(kinds))
    return codes, legend


def max_angles_deg(points, triangles) -> np.ndarray:
    """(M,) largest angle of every triangle, in degrees."""
    from ..mesh import triangle_angles

    if len(triangles) == 0:
        return np.zeros(0)
    return np.degrees(triangle_angles(points, triangles).max(axis=1))


def mesh_edges(triangles) -> np.ndarray:
    """(E, 2) the undirected edges of the triangles, each once, smaller index first."""
    t = np.asarray(triangles, dtype=np.int64)
    e = np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def boundary_vertices(triangles, n_points) -> np.ndarray:
    """(N,) bool: the vertices on an edge used by only one triangle."""
    t = np.asarray(triangles, dtype=np.int64)
    e = np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    e.sort(axis=1)
    uniq, count = np.unique(e, axis=0, return_counts=True)
    out = np.zeros(n_points, bool)
    out[uniq[count == 1].ravel()] = True
    return out


def to_meshio(tri, *, cell_data: bool = True):
    """The mesh as a ``meshio.Mesh``: z = 0 points, one "triangle" block.

    With ``cell_data``: ``"construction"`` (int32 codes of
    :data:`CONSTRUCTION_CODES`) and ``"max_angle"`` (degrees), and the legend
    as ``field_data`` ``{name: [code, 2]}`` (Gmsh's physical names).
    """
    try:
        import meshio
    except ImportError as exc:
        raise ImportError(f"meshio formats need meshio: {_IO_HINT}") from exc
    pts, tris, kinds = _arrays(tri)
    xyz = np.column_stack([pts, np.zeros(len(pts))])
    if not cell_data:
        return meshio.Mesh(xyz, [("triangle", tris)])
    codes, legend = construction_codes(kinds)
    return meshio.Mesh(
        xyz,
        [("triangle", tris)],
        cell_data={"construction": [codes], "max_angle": [max_angles_deg(pts, tris)]},
        field_data={name: np.array([code, 2]) for name, code in legend.items()},
    )


def to_pyvista(tri):
    """The mesh as a ``pyvista.PolyData`` with cell data "construction" and "max_angle".

    The legend is kept as two parallel field data arrays,
    ``"construction_names"`` (str) and ``"construction_legend_codes"``.
    """
    try:
        import pyvista as pv
    except ImportError as exc:
        raise ImportError('to_pyvista needs pyvista: pip install "nonobtuse[viz]"') from exc
    pts, tris, kinds = _arrays(tri)
    xyz = np.column_stack([pts, np.zeros(len(pts))])
    faces = np.column_stack([np.full(len(tris), 3, np.int64), tris]).ravel()
    mesh = pv.PolyData(xyz, faces)
    codes, legend = construction_codes(kinds)
    mesh.cell_data["construction"] = codes
    mesh.cell_data["max_angle"] = max_angles_deg(pts, tris)
    mesh.field_data["construction_names"] = np.array(list(legend), dtype=str)
    mesh.field_data["construction_legend_codes"] = np.array(list(legend.values()), dtype=np.int32)
    return mesh


# --------------------------------------------------------------------------
# formats
# --------------------------------------------------------------------------


def mesh_format(path) -> str:
    """The format ``write_mesh``/``read_mesh`` use for ``path``.

    'cgshop-solution', 'json', 'triangle', or a meshio file format name.

    Raises
    ------
    ValueError
        If the suffix is not one of ours nor meshio's.
    """
    name = Path(path).name.lower()
    if name.endswith(".solution.json"):
        return "cgshop-solution"
    if name.endswith(".json"):
        return "json"
    if name.endswith((".node", ".ele")):
        return "triangle"
    try:
        import meshio
    except ImportError as exc:
        raise ImportError(f"{path}: meshio formats need meshio: {_IO_HINT}") from exc
    suffixes = Path(name).suffixes
    for k in (2, 1):
        ext = "".join(suffixes[-k:])
        fmts = meshio.extension_to_filetypes.get(ext)
        if fmts:
            return "gmsh" if "gmsh" in fmts else fmts[0]
    known = sorted(set(meshio.extension_to_filetypes) - {".node", ".ele"})
    raise ValueError(
        f"{path}: unknown mesh format {''.join(suffixes[-1:]) or '(no suffix)'!r}; use "
        f".json, .solution.json, .node/.ele or a meshio suffix ({', '.join(known)})"
    )


def _atomic(path: Path, write):
    """Run ``write(tmp_path)`` in a temporary folder beside ``path``, then move its files in.

    ``write`` writes the file named like ``path`` (and any companions, such as
    an XDMF's .h5 or Triangle's .node/.ele pair) into the temporary folder.
    The main file is moved last, so a reader never sees it without its
    companions.
    """
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    parent.mkdir(parents=True, exist_ok=True)
    tmpdir = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=parent))
    try:
        write(tmpdir / path.name)
        produced = sorted(tmpdir.iterdir(), key=lambda p: p.name == path.name)
        if not produced:
            raise OSError(f"{path}: the writer produced no file")
        for p in produced:
            os.replace(p, parent / p.name)
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    return path


def write_mesh(tri, path, *, instance=None, instance_uid: str | None = None) -> Path:
    """Write a mesh to ``path`` in the format its name says (see the module docstring).

    Parameters
    ----------
    tri : a :class:`~nonobtuse.Triangulation` (or ``(points, triangles[, kinds])``).
    path : output file.  For Triangle's format either name of the pair may be
        given; both ``.node`` and ``.ele`` are written.
    instance : for ``.solution.json`` only: the CG:SHOP instance (a parsed
        dict or a path), whose points come first in the solution's numbering.
        Without it the region's vertices and point holes play that part.
    instance_uid : for ``.solution.json``; default: the instance's, else the
        file name without ``.solution.json``.

    Returns
    -------
    The path written.
    """
    path = Path(path)
    fmt = mesh_format(path)
    if fmt == "cgshop-solution":
        sol = to_cgshop_solution(
            tri,
            instance=instance,
            instance_uid=instance_uid,
            default_uid=path.name[: -len(".solution.json")],
        )
        return _atomic(path, lambda p: _dump_json(sol, p))
    if fmt == "json":
        pts, tris, kinds = _arrays(tri)
        doc = {
            "format": "nonobtuse-mesh",
            "version": 1,
            "points": pts.tolist(),
            "triangles": tris.tolist(),
            "kinds": [str(k) for k in kinds],
        }
        return _atomic(path, lambda p: _dump_json(doc, p))
    if fmt == "triangle":
        stem = path.with_suffix("")
        _atomic_pair(tri, stem)
        return path
    mesh = to_meshio(tri, cell_data=fmt in _CELL_DATA_FORMATS)
    if fmt == "ply" and mesh.cells[0].data.size and mesh.cells[0].data.max() < 2**31:
        # PLY has no 64-bit integers (meshio would cast, with a warning)
        mesh = type(mesh)(mesh.points, [("triangle", mesh.cells[0].data.astype(np.int32))])
    if fmt.startswith("gmsh"):
        codes = mesh.cell_data["construction"][0]
        mesh.cell_data["gmsh:physical"] = [codes]
        mesh.cell_data["gmsh:geometrical"] = [codes]
    else:
        mesh.field_data = {}

    def write(p):
        import meshio

        try:
            meshio.write(p, mesh, file_format=fmt)
        except ImportError as exc:
            raise ImportError(
                f"{path}: writing {fmt} needs {exc.name or 'a package'}: "
                f"pip install {exc.name or 'h5py'}"
            ) from exc
        except Exception as exc:  # meshio's writers raise anything; name the file
            raise ValueError(
                f"{path}: meshio could not write {fmt}: {type(exc).__name__}: {exc}"
            ) from exc

    return _atomic(path, write)


def _dump_json(doc, p):
    with open(p, "w", encoding="utf-8") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")


def _atomic_pair(tri, stem: Path):
    pts, tris, kinds = _arrays(tri)
    codes, legend = construction_codes(kinds)
    marker = boundary_vertices(tris, len(pts)).astype(int)

    def write(p):
        base = p.with_suffix("")
        with open(base.with_suffix(".node"), "w", encoding="ascii") as f:
            f.write("# nonobtuse mesh: <index> <x> <y> <boundary marker>\n")
            f.write(f"{len(pts)} 2 0 1\n")
            for i, ((x, y), m) in enumerate(zip(pts.tolist(), marker.tolist(), strict=True)):
                f.write(f"{i + 1} {x!r} {y!r} {m}\n")
        with open(base.with_suffix(".ele"), "w", encoding="ascii") as f:
            f.write(
                "# construction codes: " + ", ".join(f"{c} {n}" for n, c in legend.items()) + "\n"
            )
            f.write(f"{len(tris)} 3 1\n")
            for i, ((a, b, c), k) in enumerate(zip(tris.tolist(), codes.tolist(), strict=True)):
                f.write(f"{i + 1} {a + 1} {b + 1} {c + 1} {k}\n")

    # the .ele is moved last: it is the file of the pair that needs the other
    _atomic(stem.with_suffix(".ele"), write)


# --------------------------------------------------------------------------
# CG:SHOP 2025
# --------------------------------------------------------------------------


def exact_coordinate(x: float):
    """A double as CG:SHOP 2025 wants a coordinate: an int, or the exact "p/q" string."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"coordinate {x!r} is not finite")
    if x == int(x):
        return int(x)
    q = Fraction(x)
    return f"{q.numerator}/{q.denominator}"


def parse_coordinate(v) -> Fraction:
    """A CG:SHOP coordinate (int, float, "p/q" or integer string) as an exact Fraction."""
    if isinstance(v, bool):
        raise ValueError(f"coordinate {v!r} is not a number")
    if isinstance(v, int | float):
        return Fraction(v)
    if isinstance(v, str):
        return Fraction(v.strip())
    raise ValueError(f"coordinate {v!r} is not a number")


def _load_instance(instance):
    if instance is None or isinstance(instance, dict):
        return instance
    with open(instance, encoding="utf-8") as f:
        return json.load(f)


def to_cgshop_solution(tri, *, instance=None, instance_uid=None, default_uid="nonobtuse"):
    """The mesh as a CG:SHOP 2025 solution dict.

    Every point of the instance (or, without one, every vertex and point hole
    of the region) must be a mesh point with the very same coordinates; the
    other mesh points are the Steiner points, in mesh order.
    """
    pts, tris, _ = _arrays(tri)
    inst = _load_instance(instance)
    if inst is not None:
        if inst.get("content_type") not in (None, "CG_SHOP_2025_Instance"):
            kind = inst.get("content_type")
            raise ValueError(f"not a CG:SHOP 2025 instance: content_type {kind!r}")
        given = np.column_stack(
            [
                [float(parse_coordinate(v)) for v in inst["points_x"]],
                [float(parse_coordinate(v)) for v in inst["points_y"]],
            ]
        ).reshape(-1, 2)
        uid = instance_uid or inst.get("instance_uid") or default_uid
    else:
        regions = getattr(tri, "region", None)
        if regions is None:
            raise ValueError("a CG:SHOP solution needs the instance or the mesh's region")
        regions = regions if isinstance(regions, list) else [regions]
        blocks = [
            np.asarray(r, float).reshape(-1, 2)
            for reg in regions
            for r in (reg.outer, *reg.holes, reg.points)
        ]
        given = np.vstack(blocks) if blocks else np.zeros((0, 2))
        uid = instance_uid or default_uid
    index = {(x, y): i for i, (x, y) in enumerate(pts.tolist())}
    order = []
    for j, (x, y) in enumerate(given.tolist()):
        k = index.get((x, y))
        if k is None:
            raise ValueError(f"instance point {j} ({x!r}, {y!r}) is not a vertex of the mesh")
        order.append(k)
    is_given = np.zeros(len(pts), bool)
    is_given[order] = True
    steiner = np.flatnonzero(~is_given)
    new_index = np.empty(len(pts), np.int64)
    new_index[order] = np.arange(len(order))
    new_index[steiner] = len(given) + np.arange(len(steiner))
    edges = np.sort(new_index[mesh_edges(tris)], axis=1)
    edges = edges[np.lexsort((edges[:, 1], edges[:, 0]))]
    from .. import __version__

    return {
        "content_type": "CG_SHOP_2025_Solution",
        "instance_uid": str(uid),
        "steiner_points_x": [exact_coordinate(x) for x in pts[steiner, 0]],
        "steiner_points_y": [exact_coordinate(y) for y in pts[steiner, 1]],
        "edges": edges.tolist(),
        "meta": {
            "generator": f"nonobtuse {__version__} (Bern, Mitchell and Ruppert)",
            "triangles": int(len(tris)),
            "max_angle_deg": float(max_angles_deg(pts, tris).max()) if len(tris) else 0.0,
        },
    }


def read_cgshop_solution(path, instance):
    """(points (N, 2), edges (E, 2)) of a CG:SHOP 2025 solution and its instance.

    Points are the instance's then the Steiner points, rounded to doubles from
    their exact values.
    """
    with open(path, encoding="utf-8") as f:
        sol = json.load(f)
    if sol.get("content_type") != "CG_SHOP_2025_Solution":
        raise ValueError(f"{path}: not a CG:SHOP 2025 solution")
    inst = _load_instance(instance)
    xs = list(inst["points_x"]) + list(sol["steiner_points_x"])
    ys = list(inst["points_y"]) + list(sol["steiner_points_y"])
    pts = np.array(
        [
            [float(parse_coordinate(x)), float(parse_coordinate(y))]
            for x, y in zip(xs, ys, strict=True)
        ]
    ).reshape(-1, 2)
    return pts, np.asarray(sol["edges"], dtype=np.int64).reshape(-1, 2)


def triangles_from_edges(points, edges) -> np.ndarray:
    """(M, 3) counter-clockwise triangles of a triangulation given by its edges.

    Every bounded face with three edges, found by walking each half-edge's
    left face (at each vertex, turn to the next edge clockwise from the one
    arrived by).  The unbounded face is clockwise and is left out; a
    triangular hole is a face like any other, so callers drop faces that lie
    in holes.  O(E log E).
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    e = np.unique(np.sort(e, axis=1), axis=0)
    e = e[e[:, 0] != e[:, 1]]
    if len(e) == 0:
        return np.zeros((0, 3), np.int64)
    u = np.concatenate([e[:, 0], e[:, 1]])
    v = np.concatenate([e[:, 1], e[:, 0]])
    h = len(u)
    twin = np.concatenate([np.arange(len(e), h), np.arange(len(e))])
    ang = np.arctan2(pts[v, 1] - pts[u, 1], pts[v, 0] - pts[u, 0])
    order = np.lexsort((ang, u))  # half-edges by origin, counter-clockwise
    rank = np.empty(h, np.int64)
    rank[order] = np.arange(h)
    first = np.searchsorted(u[order], np.arange(len(pts)))
    count = np.bincount(u, minlength=len(pts))
    # next(h) leaves v = head(h): the edge just clockwise from twin(h) around v
    t = twin
    r = rank[t] - first[u[t]]
    prev = first[u[t]] + (r - 1) % count[u[t]]
    nxt = order[prev]
    closes = nxt[nxt[nxt]] == np.arange(h)
    lead = closes & (np.arange(h) < nxt) & (np.arange(h) < nxt[nxt])
    a = np.flatnonzero(lead)
    tri = np.column_stack([u[a], u[nxt[a]], u[nxt[nxt[a]]]])
    p = pts[tri]
    area2 = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 1, 1] - p[:, 0, 1]) * (
        p[:, 2, 0] - p[:, 0, 0]
    )
    return tri[area2 > 0]


# --------------------------------------------------------------------------
# reading
# --------------------------------------------------------------------------


def read_mesh(path) -> tuple[np.ndarray, np.ndarray]:
    """(points (N, 2) float64, triangles (M, 3) int64) of a mesh file.

    Reads every meshio format (the triangle cells; z is dropped), Triangle's
    ``.node``/``.ele`` pair (either name) and our ``.json``.  A CG:SHOP
    solution has edges, not triangles: see :func:`read_cgshop_solution`.

    Raises
    ------
    ValueError
        On a malformed file, naming the file and the problem.
    """
    path = Path(path)
    fmt = mesh_format(path)
    if fmt == "cgshop-solution":
        raise ValueError(
            f"{path}: a CG:SHOP solution lists edges, not triangles; "
            "use read_cgshop_solution(path, instance)"
        )
    if fmt == "json":
        with open(path, encoding="utf-8") as f:
            try:
                doc = json.load(f)
            except json.JSONDecodeError as exc:
                raise ValueError(f"{path}: not valid JSON: {exc}") from exc
        if not isinstance(doc, dict) or "points" not in doc or "triangles" not in doc:
            raise ValueError(f"{path}: a mesh JSON needs 'points' and 'triangles'")
        pts = np.asarray(doc["points"], dtype=np.float64).reshape(-1, 2)
        tris = np.asarray(doc["triangles"], dtype=np.int64).reshape(-1, 3)
        return _checked(path, pts, tris)
    if fmt == "triangle":
        return _read_triangle(path)
    import meshio

    try:
        with np.errstate(over="ignore"):  # meshio's STL size check overflows a uint32
            mesh = meshio.read(path, file_format=fmt)
    except Exception as exc:  # meshio's readers raise anything; name the file
        raise ValueError(
            f"{path}: meshio could not read it as {fmt}: {type(exc).__name__}: {exc}"
        ) from exc
    blocks = [c.data for c in mesh.cells if c.type == "triangle"]
    if not blocks:
        raise ValueError(f"{path}: no triangles in the file")
    pts = np.asarray(mesh.points, dtype=np.float64)[:, :2]
    return _checked(path, pts, np.vstack(blocks).astype(np.int64))


def _checked(path, pts, tris):
    if len(tris) and (tris.min() < 0 or tris.max() >= len(pts)):
        raise ValueError(f"{path}: triangle indices outside [0, {len(pts)})")
    return np.ascontiguousarray(pts), np.ascontiguousarray(tris)


def _numbers(path: Path) -> list[list[str]]:
    rows: list[list[str]] = []
    with open(path, encoding="ascii") as f:
        for line in f:
            fields = line.split("#", 1)[0].split()
            if fields:
                rows.append(fields)
    if not rows:
        raise ValueError(f"{path}: empty file")
    return rows


def _table(path: Path, min_cols: int, what: str):
    """Header and body rows of a Triangle file, checked against the header's count."""
    rows = _numbers(path)
    try:
        count = int(rows[0][0])
        header = [int(v) for v in rows[0][1:]]
    except ValueError as exc:
        raise ValueError(f"{path}: malformed header line: {exc}") from exc
    body = rows[1 : count + 1]
    if len(body) != count:
        raise ValueError(f"{path}: header says {count} {what}, found {len(body)}")
    short = [k for k, r in enumerate(body) if len(r) < min_cols]
    if short:
        raise ValueError(f"{path}: {what} line {short[0] + 1} has fewer than {min_cols} numbers")
    return header, body


def _read_triangle(path: Path):
    node, ele = path.with_suffix(".node"), path.with_suffix(".ele")
    for p in (node, ele):
        if not p.exists():
            raise ValueError(f"{path}: Triangle's format needs both {node.name} and {ele.name}")
    header, body = _table(node, 3, "nodes")
    if header and header[0] != 2:
        raise ValueError(f"{node}: dimension {header[0]}, expected 2")
    try:
        ids = np.array([int(r[0]) for r in body], dtype=np.int64)
        pts = np.array([[float(r[1]), float(r[2])] for r in body], dtype=np.float64).reshape(-1, 2)
    except ValueError as exc:
        raise ValueError(f"{node}: malformed node: {exc}") from exc
    header, body = _table(ele, 4, "triangles")
    if header and header[0] != 3:
        raise ValueError(f"{ele}: {header[0]} nodes per triangle; only 3 is supported")
    try:
        tris = np.array([[int(r[1]), int(r[2]), int(r[3])] for r in body], dtype=np.int64)
    except ValueError as exc:
        raise ValueError(f"{ele}: malformed triangle: {exc}") from exc
    # Triangle numbers from 0 or from 1, whichever the first node says
    first = int(ids[0]) if len(ids) else 0
    if not np.array_equal(ids, np.arange(first, first + len(ids))):
        raise ValueError(f"{node}: nodes are not numbered consecutively")
    return _checked(path, pts, (tris - first).reshape(-1, 3))


__all__ = [
    "CONSTRUCTION_CODES",
    "boundary_vertices",
    "construction_codes",
    "exact_coordinate",
    "max_angles_deg",
    "mesh_edges",
    "mesh_format",
    "parse_coordinate",
    "read_cgshop_solution",
    "read_mesh",
    "to_cgshop_solution",
    "to_meshio",
    "to_pyvista",
    "triangles_from_edges",
    "write_mesh",
]
