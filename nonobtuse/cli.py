"""The ``nonobtuse`` command: mesh, animate, verify, demo, examples.

::

    nonobtuse mesh INPUT -o OUTPUT [--png FILE] [--stats] [--points FILE]
    nonobtuse animate INPUT -o steps.gif [--fps N] [--max-frames N]
    nonobtuse verify MESH --region INPUT [--angle-tol RAD]
    nonobtuse demo [--out DIR]
    nonobtuse examples

INPUT is a region file (GeoJSON, WKT, Triangle .poly, CG:SHOP 2025 instance,
JSON rings; see :mod:`nonobtuse.io.readers`) or the name of a built-in region
(``nonobtuse examples`` lists them).  OUTPUT's suffix picks the mesh format
(:mod:`nonobtuse.io.writers`).

Exit status: 0 on success; 1 when ``verify`` rejects a mesh; 2 for a bad
command line, an unreadable file or an invalid region (one line on stderr
naming the file and the problem, nothing written at OUTPUT); 3 when the
algorithm itself fails (a bug: the message says so).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from .errors import ConstructionError, InvalidMeshError, NonobtuseError

DEMO_EXAMPLE = "fig11"


class CLIError(Exception):
    """A problem to report in one line, with exit status 2."""


# --------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    if isinstance(exc, KeyError) and len(exc.args) == 1 and isinstance(exc.args[0], str):
        text = exc.args[0]
    return "; ".join(line.strip() for line in text.splitlines() if line.strip())


def _naming(where, exc: BaseException) -> CLIError:
    msg = _one_line(exc)
    where = str(where)
    return CLIError(msg if msg.startswith(where) else f"{where}: {msg}")


def load_regions(spec: str):
    """(list of Region, CG:SHOP instance dict or None) for a file name or a built-in name."""
    from . import examples

    path = Path(spec)
    if path.is_file():
        from .io.readers import read_regions

        try:
            regions = read_regions(path)
        except (NonobtuseError, ValueError, OSError) as exc:
            raise _naming(spec, exc) from exc
        if not regions:
            raise CLIError(f"{spec}: the file holds no region")
        instance = None
        if path.suffix.lower() == ".json":
            try:
                doc = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                doc = None
            if isinstance(doc, dict) and "instance_uid" in doc:
                instance = doc
        return regions, instance
    if spec in examples.EXAMPLES:
        return [examples.get(spec)], None
    if path.exists():
        raise CLIError(f"{spec}: not a regular file")
    raise CLIError(
        f"{spec}: no such file, nor a built-in region (built-ins: {', '.join(examples.names())})"
    )


def load_points(spec) -> np.ndarray:
    """Extra point holes: a JSON list of [x, y] or a text file of "x y" / "x,y" lines."""
    path = Path(spec)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise CLIError(f"{spec}: cannot read the file ({exc})") from exc
    try:
        if path.suffix.lower() in (".json", ".geojson") or text.lstrip().startswith("["):
            data = json.loads(text)
            pts = np.asarray(data, dtype=np.float64)
        else:
            rows = []
            for k, line in enumerate(text.splitlines(), 1):
                fields = line.split("#", 1)[0].replace(",", " ").split()
                if not fields:
                    continue
                if len(fields) != 2:
                    raise ValueError(f"line {k}: expected two numbers, got {len(fields)}")
                rows.append([float(fields[0]), float(fields[1])])
            pts = np.asarray(rows, dtype=np.float64).reshape(-1, 2)
    except (ValueError, TypeError) as exc:
        raise CLIError(f"{spec}: not a list of points ({_one_line(exc)})") from exc
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise CLIError(f"{spec}: points must be pairs x, y; got an array of shape {pts.shape}")
    if not np.isfinite(pts).all():
        raise CLIError(f"{spec}: points must be finite numbers")
    return pts


def _progress_recorder(stages_only=False):
    """A TimingRecorder that drives a tqdm bar on stderr when stderr is a terminal.

    ``stages_only`` when no :class:`History` is wanted: the bar then shows the
    stages, and the run builds no event stream (over a gigabyte at 10**5 vertices).
    """
    from .frames.events import StageStarted
    from .frames.history import TimingRecorder

    bar = None
    if sys.stderr.isatty():
        try:
            from tqdm import tqdm

            bar = tqdm(desc="corners", unit=" events", file=sys.stderr, leave=False)
        except ImportError:
            bar = None

    def tick(event):
        if isinstance(event, StageStarted):
            bar.set_description(event.stage, refresh=False)
        bar.update(1)

    rec = TimingRecorder(tick if bar is not None else None, stages_only=stages_only)
    rec.bar = bar
    return rec


def _close(rec):
    rec.stop()
    if getattr(rec, "bar", None) is not None:
        rec.bar.close()


def triangulate_input(regions, points=None, recorder=None):
    """Triangulate one region, or several components as one mesh."""
    # the core's vectorised searches compute (and then mask) NaNs in degenerate
    # lanes; their RuntimeWarnings are noise on a command line
    with np.errstate(invalid="ignore", divide="ignore"):
        return _triangulate_input(regions, points, recorder)


def _triangulate_input(regions, points, recorder):
    from .api import triangulate

    if len(regions) == 1:
        return triangulate(regions[0], points=points, recorder=recorder)
    import shapely

    multi = shapely.MultiPolygon([r.to_shapely() for r in regions])
    own = [np.asarray(r.points, float).reshape(-1, 2) for r in regions]
    if points is not None:
        own.append(np.asarray(points, float).reshape(-1, 2))
    allpts = np.vstack(own) if own else np.zeros((0, 2))
    return triangulate(multi, points=allpts if len(allpts) else None, recorder=recorder)


def certify(regions, points, triangles):
    """Certificates of the mesh, one per component of the region."""
    from .verify import verify

    if len(regions) == 1:
        return [verify(regions[0], points, triangles)]
    import shapely

    pts = np.asarray(points, float)
    tris = np.asarray(triangles, np.int64)
    centroids = pts[tris].mean(axis=1)
    out = []
    for r in regions:
        inside = shapely.contains_xy(r.to_shapely(), centroids[:, 0], centroids[:, 1])
        sub = tris[inside]
        used, local = np.unique(sub, return_inverse=True)
        out.append(verify(r, pts[used], local.reshape(-1, 3)))
    return out


# --------------------------------------------------------------------------
# commands
# --------------------------------------------------------------------------


def _check_output(path: str):
    from .io.writers import mesh_format

    try:
        return mesh_format(path)
    except (ValueError, ImportError) as exc:
        raise _naming(path, exc) from exc


def _check_png(path):
    if path is not None and Path(path).suffix.lower() != ".png":
        raise CLIError(f"{path}: --png writes a PNG file; give it a .png name")


def _write_png(obj, path, **kwargs):
    from .io.writers import _atomic
    from .plotting import png_bytes

    data = png_bytes(obj, **kwargs)
    _atomic(Path(path), lambda p: Path(p).write_bytes(data))


def _stats_lines(tri, regions, stage_times, certs, wall) -> list[str]:
    n = sum(len(r.outer) + sum(len(h) for h in r.holes) + len(r.points) for r in regions)
    m = tri.n_triangles
    deg = math.degrees(tri.max_angle()) if m else float("nan")
    excess = max(c.max_angle_excess for c in certs)
    valid = all(c.valid for c in certs)
    lines = [
        f"n (vertices + point holes): {n}",
        f"points:                     {tri.n_points} ({tri.n_points - n} Steiner)",
        f"triangles:                  {m}",
        f"triangles per vertex:       {m / max(n, 1):.2f}",
        f"largest angle:              {deg:.12f} deg (excess over 90: {excess:.3g} rad)",
        f"certificate:                {'VALID' if valid else 'INVALID'}",
    ]
    times = ", ".join(f"{s} {t:.3f} s" for s, t in stage_times.items())
    lines.append(f"time per stage:             {times}; total {wall:.3f} s")
    return lines


def cmd_mesh(args) -> int:
    from .io.writers import write_mesh

    fmt = _check_output(args.output)
    _check_png(args.png)
    regions, instance = load_regions(args.input)
    points = load_points(args.points) if args.points else None
    rec = _progress_recorder(stages_only=True)
    t0 = time.perf_counter()
    tri = _triangulate_named(args.input, regions, rec, points=points)
    wall = time.perf_counter() - t0
    try:
        write_mesh(tri, args.output, instance=instance if fmt == "cgshop-solution" else None)
    except (ValueError, OSError, ImportError) as exc:
        raise _naming(args.output, exc) from exc
    written = [args.output]
    if args.png:
        try:
            _write_png(tri, args.png)
        except (ValueError, OSError, ImportError) as exc:
            raise _naming(args.png, exc) from exc
        written.append(args.png)
    if args.stats:
        regs = tri.region if isinstance(tri.region, list) else [tri.region]
        certs = certify(regs, tri.points, tri.triangles)
        print("\n".join(_stats_lines(tri, regs, rec.stage_times(), certs, wall)))
    if not args.quiet:
        print(
            f"wrote {', '.join(str(w) for w in written)} "
            f"({tri.n_triangles} triangles, {tri.n_points} points)"
        )
    return 0


def _triangulate_named(source, regions, rec, points=None):
    """Triangulate with a progress recorder; an input problem names ``source``."""
    try:
        return triangulate_input(regions, points=points, recorder=rec)
    except ConstructionError:
        raise
    except (NonobtuseError, ValueError) as exc:
        raise _naming(source, exc) from exc
    finally:
        _close(rec)


def cmd_animate(args) -> int:
    from .frames.history import History
    from .plotting import animate

    out = Path(args.output)
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise CLIError(f"{out}: animations are written as .gif or .mp4")
    if args.fps <= 0 or args.max_frames <= 0:
        raise CLIError("--fps and --max-frames must be positive")
    regions, _ = load_regions(args.input)
    rec = _progress_recorder()
    tri = _triangulate_named(args.input, regions, rec)
    history = History(tri, rec.events, rec.times, rec.stage_times())
    try:
        animate(
            history,
            out,
            fps=args.fps,
            max_frames=args.max_frames,
            progress=True,
            color_by=args.color_by,
        )
    except (ValueError, OSError, ImportError, RuntimeError) as exc:
        raise _naming(out, exc) from exc
    if not args.quiet:
        print(f"wrote {out} ({min(len(history), args.max_frames)} frames of {len(history)} steps)")
    return 0


def read_any_mesh(path, regions, instance):
    """(points, triangles) of a mesh file; a CG:SHOP solution is rebuilt from its edges."""
    from .io.writers import mesh_format, read_cgshop_solution, read_mesh, triangles_from_edges

    if mesh_format(path) != "cgshop-solution":
        return read_mesh(path)
    if instance is None:
        # the region's vertices play the instance's points, as write_mesh numbers them
        blocks = [
            np.asarray(r, float).reshape(-1, 2)
            for reg in regions
            for r in (reg.outer, *reg.holes, reg.points)
        ]
        given = np.vstack(blocks)
        instance = {"points_x": given[:, 0].tolist(), "points_y": given[:, 1].tolist()}
    pts, edges = read_cgshop_solution(path, instance)
    if len(edges) and (edges.min() < 0 or edges.max() >= len(pts)):
        raise ValueError(f"{path}: edge indices outside [0, {len(pts)})")
    tris = triangles_from_edges(pts, edges)
    if any(len(r.holes) for r in regions) and len(tris):
        # a triangular hole is a face of the edge graph too: keep faces inside the region
        import shapely

        c = pts[tris].mean(axis=1)
        keep = np.zeros(len(tris), bool)
        for r in regions:
            keep |= shapely.contains_xy(r.to_shapely(), c[:, 0], c[:, 1])
        tris = tris[keep]
    return pts, tris


def cmd_verify(args) -> int:
    regions, instance = load_regions(args.region)
    try:
        pts, tris = read_any_mesh(args.mesh, regions, instance)
    except (ValueError, OSError, ImportError, KeyError) as exc:
        raise _naming(args.mesh, exc) from exc
    try:
        certs = certify(regions, pts, tris)
    except InvalidMeshError as exc:
        print(f"{args.mesh}: INVALID: {_one_line(exc)}")
        return 1
    ok = all(c.ok(args.angle_tol) for c in certs)
    for k, c in enumerate(certs):
        if len(certs) > 1:
            print(f"component {k}:")
        print(c.summary())
    verdict = "accepted" if ok else "rejected"
    print(
        f"{args.mesh}: {verdict} (valid and no angle above 90 deg + {args.angle_tol:g} rad)"
        if ok
        else f"{args.mesh}: {verdict}"
    )
    return 0 if ok else 1


def cmd_demo(args) -> int:
    from . import examples
    from .frames.history import History
    from .io.writers import write_mesh
    from .plotting import animate

    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _naming(out, exc) from exc
    region = examples.get(DEMO_EXAMPLE)
    rec = _progress_recorder()
    t0 = time.perf_counter()
    try:
        tri = triangulate_input([region], recorder=rec)
    finally:
        _close(rec)
    wall = time.perf_counter() - t0
    cert = certify([region], tri.points, tri.triangles)[0]
    print(
        f"meshed the built-in region {DEMO_EXAMPLE!r} "
        f"({region.n_vertices} vertices, {len(region.holes)} holes) in {wall:.2f} s"
    )
    print(cert.summary())
    written = []
    mesh_path = out / f"{DEMO_EXAMPLE}.json"
    write_mesh(tri, mesh_path)
    written.append((mesh_path, "the mesh (points, triangles, constructions)"))
    try:
        vtu = out / f"{DEMO_EXAMPLE}.vtu"
        write_mesh(tri, vtu)
        written.append((vtu, "the mesh for ParaView, with cell data"))
    except ImportError:
        pass
    png = out / f"{DEMO_EXAMPLE}.png"
    _write_png(tri, png)
    written.append((png, "the mesh coloured by construction"))
    png2 = out / f"{DEMO_EXAMPLE}-angles.png"
    _write_png(tri, png2, color_by="angle")
    written.append((png2, "the mesh coloured by each triangle's largest angle"))
    png3 = out / f"{DEMO_EXAMPLE}-packing.png"
    _write_png(tri.packing, png3)
    written.append((png3, "the disk packing of stage 1 and its remainder regions"))
    gif = out / f"{DEMO_EXAMPLE}-steps.gif"
    history = History(tri, rec.events, rec.times, rec.stage_times())
    animate(history, gif, fps=args.fps, max_frames=args.max_frames, progress=True)
    written.append((gif, f"the algorithm step by step ({len(history)} steps)"))
    width = max(len(str(p)) for p, _ in written)
    print("wrote:")
    for p, what in written:
        print(f"  {str(p):<{width}}  {what}")
    return 0 if cert.ok() else 1


def cmd_examples(args) -> int:
    from . import examples

    width = max(len(n) for n in examples.names())
    for name in examples.names():
        r = examples.get(name)
        print(
            f"{name:<{width}}  {r.n_vertices:3d} vertices, {len(r.holes)} holes, "
            f"{len(r.points)} point holes: {examples.describe(name)}"
        )
    return 0


# --------------------------------------------------------------------------
# the parser
# --------------------------------------------------------------------------


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line and status 2, like every other input problem
        self.print_usage(sys.stderr)
        raise CLIError(message)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="nonobtuse",
        description="Nonobtuse triangulation of polygonal regions (Bern, Mitchell and Ruppert).",
    )
    p.add_argument("--version", action="version", version=_version())
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    m = sub.add_parser("mesh", help="triangulate a region and write the mesh")
    m.add_argument("input", metavar="INPUT", help="region file or built-in name")
    m.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUTPUT",
        help="mesh file; the suffix picks the format (.vtu, .msh, .json, "
        ".solution.json, .node, ...)",
    )
    m.add_argument("--png", metavar="FILE", help="also draw the mesh to a PNG")
    m.add_argument(
        "--stats",
        action="store_true",
        help="print sizes, the largest angle, the certificate and time per stage",
    )
    m.add_argument(
        "--points", metavar="FILE", help="extra point holes: JSON [[x, y], ...] or lines 'x y'"
    )
    m.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    m.set_defaults(func=cmd_mesh)

    a = sub.add_parser("animate", help="animate the algorithm's steps (GIF, or MP4 with ffmpeg)")
    a.add_argument("input", metavar="INPUT", help="region file or built-in name")
    a.add_argument("-o", "--output", required=True, metavar="FILE", help="steps.gif or .mp4")
    a.add_argument("--fps", type=int, default=10)
    a.add_argument("--max-frames", type=int, default=200)
    a.add_argument("--color-by", choices=("construction", "angle"), default="construction")
    a.add_argument("-q", "--quiet", action="store_true")
    a.set_defaults(func=cmd_animate)

    v = sub.add_parser("verify", help="certify a mesh file against its region (exit 1 if not)")
    v.add_argument("mesh", metavar="MESH", help="mesh file (any format `mesh` writes)")
    v.add_argument("--region", required=True, metavar="INPUT", help="region file or built-in name")
    v.add_argument(
        "--angle-tol",
        type=float,
        default=1e-10,
        help="radians an angle may exceed 90 degrees by (default 1e-10)",
    )
    v.set_defaults(func=cmd_verify)

    d = sub.add_parser("demo", help=f"mesh, verify, draw and animate the {DEMO_EXAMPLE!r} example")
    d.add_argument("--out", default="nonobtuse-demo", metavar="DIR")
    d.add_argument("--fps", type=int, default=10)
    d.add_argument("--max-frames", type=int, default=120)
    d.set_defaults(func=cmd_demo)

    e = sub.add_parser("examples", help="list the built-in regions")
    e.set_defaults(func=cmd_examples)
    return p


def _version() -> str:
    from . import __version__

    return f"nonobtuse {__version__}"


def main(argv=None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 0
        return args.func(args)
    except CLIError as exc:
        print(f"nonobtuse: error: {exc}", file=sys.stderr)
        return 2
    except ConstructionError as exc:
        print(f"nonobtuse: internal error (please report it): {_one_line(exc)}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("nonobtuse: interrupted", file=sys.stderr)
        return 130
    except SystemExit as exc:  # --help, --version
        return exc.code if isinstance(exc.code, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
