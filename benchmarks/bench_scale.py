"""Scaling: per-stage time, size and memory from 10**2 to 10**5 vertices, beside Triangle.

Four families of random regions (``common.FAMILIES``: star-shaped polygons,
non-star simple polygons, combs, squares with many holes) at ``n = 10**2 ...
10**5`` vertices.  Each case runs :func:`nonobtuse.triangulate` with a
:class:`~nonobtuse.frames.history.TimingRecorder` and then the exact
:meth:`~nonobtuse.Triangulation.verify`, in a child process of its own; then
Shewchuk's Triangle (``'pq30'``: a quality mesh with no angle below 30 degrees,
so none above 120) on the same region, for the time and the share of obtuse
triangles (exact signs for both).  A case that runs out of ``--timeout`` is
killed and the larger sizes of its family are skipped.

Run ``python benchmarks/bench_scale.py`` (``--quick``: n <= 300, some seconds;
``--max-n 10000``; ``--profile N``: cProfile of one non-star polygon of N
vertices instead of the tables).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import common  # noqa: E402
from common import Column  # noqa: E402

SIZES = (100, 1_000, 10_000, 100_000)
QUICK_SIZES = (30, 300)
TRIANGLE_SWITCHES = "pq30"

STAGE_COLUMNS = [
    Column("family", "family"),
    Column("n", "n", "d"),
    Column("holes", "holes", "d"),
    Column("region_s", "region s", ".3f"),
    Column("corners_s", "corners s", ".3f"),
    Column("holes_s", "holes s", ".3f"),
    Column("subdivision_s", "subdivision s", ".3f"),
    Column("triangulation_s", "triangulation s", ".3f"),
    Column("seconds", "total s", ".3f"),
    Column("verify_s", "verify s", ".3f"),
    Column("triangles_per_vertex", "tri/vertex", ".2f"),
    Column("rss_mib", "peak RSS MiB", ".1f"),
    Column("helper_rss_mib", "helper RSS MiB", ".1f"),
    Column("traced_mib", "traced MiB", ".1f"),
    Column("valid", "valid"),
    Column("max_angle_excess", "max excess rad", ".1e"),
    Column("ok", "ok(1e-10)"),
    Column("status", "status"),
]

TRIANGLE_COLUMNS = [
    Column("family", "family"),
    Column("n", "n", "d"),
    Column("seconds", "ours s", ".3f"),
    Column("triangle_s", "Triangle s", ".4f"),
    Column("time_ratio", "ours/Triangle", ".0f"),
    Column("triangles", "ours triangles", "d"),
    Column("triangle_triangles", "Triangle triangles", "d"),
    Column("obtuse_share", "ours obtuse % (exact)", ".1%"),
    Column("excess_count", "ours > 90deg + 1e-10 rad", "d"),
    Column("triangle_obtuse_share", "Triangle obtuse %", ".1%"),
]


def stage_columns(rows, trace: bool = False) -> list[Column]:
    """STAGE_COLUMNS, with a column for every stage beyond the paper's four that a row reports."""
    extra = []
    for r in rows:
        extra += [s for s in r.get("stages", ()) if s not in common.STAGES and s not in extra]
    at = [c.key for c in STAGE_COLUMNS].index("triangulation_s") + 1
    columns = STAGE_COLUMNS[:at] + [Column(f"{s}_s", f"{s} s", ".3f") for s in extra]
    columns += STAGE_COLUMNS[at:]
    return [c for c in columns if c.key != "traced_mib" or trace]


def scale_case(region, trace: bool = False) -> dict[str, Any]:
    """Our triangulation and verification of ``region``, and Triangle's (runs in a child)."""
    row = common.triangulate_case(region, trace)
    try:
        row.update(triangle_case(region))
    except Exception as err:  # Triangle's failure must not hide our numbers
        row["triangle_error"] = f"{type(err).__name__}: {err}"
        return row
    row["time_ratio"] = row["seconds"] / row["triangle_s"] if row["triangle_s"] > 0 else None
    return row


def triangle_case(region) -> dict[str, Any]:
    """Triangle's ``'pq30'`` mesh of ``region``: time, size, exact share of obtuse triangles."""
    import triangle

    data = common.triangle_input(region)
    t0 = time.perf_counter()
    out = triangle.triangulate(data, TRIANGLE_SWITCHES)
    seconds = time.perf_counter() - t0
    tris = out["triangles"]
    obtuse = common.obtuse_triangles(out["vertices"], tris)
    return {
        "triangle_s": seconds,
        "triangle_triangles": len(tris),
        "triangle_obtuse_share": obtuse / max(len(tris), 1),
    }


def main(argv: list[str] | None = None) -> list[dict[str, Any]]:
    """Run the benchmark, print its tables and return its rows."""
    parser = common.base_parser(__doc__.splitlines()[0], timeout=600.0)
    parser.add_argument(
        "--families",
        default=",".join(common.FAMILIES),
        help="comma-separated families to run (default: all)",
    )
    parser.add_argument(
        "--profile",
        type=int,
        metavar="N",
        default=None,
        help="profile triangulating a non-star polygon of N vertices (no tables)",
    )
    parser.add_argument(
        "--profiler",
        choices=("cprofile", "pyinstrument"),
        default="cprofile",
        help="the profiler of --profile (pyinstrument: pip install pyinstrument)",
    )
    args = parser.parse_args(argv)
    if args.profile is not None:
        import nonobtuse

        region = common.simple_polygon(args.profile, args.seed)
        what = f"simple_polygon({args.profile}, {args.seed})"
        print(f"{args.profiler} of nonobtuse.triangulate({what})")
        print(common.profile(lambda: nonobtuse.triangulate(region), tool=args.profiler))
        return []
    sizes = QUICK_SIZES if args.quick else SIZES
    if args.max_n is not None:
        sizes = tuple(n for n in sizes if n <= args.max_n)

    def case(region):
        return scale_case(region, args.tracemalloc)

    rows = []
    for family in args.families.split(","):
        build = common.FAMILIES[family]
        rows += common.run_series(
            family, sizes, lambda n, b=build: b(n, args.seed), case, timeout=args.timeout
        )
    columns = stage_columns(rows, args.tracemalloc)
    common.print_table(rows, columns, "Per-stage time, size and memory (nonobtuse.triangulate)")
    ran = [r for r in rows if r.get("status") == "ok"]
    common.print_table(
        ran, TRIANGLE_COLUMNS, f"Beside Triangle ('{TRIANGLE_SWITCHES}') on the same regions"
    )
    growth = common.growth_rows(rows, "seconds")
    verify = {(v["family"], v["n"]): v["ratio"] for v in common.growth_rows(rows, "verify_s")}
    for g in growth:
        g["verify_ratio"] = verify.get((g["family"], g["n"]))
    common.print_table(
        growth,
        common.GROWTH_COLUMNS + [Column("verify_ratio", "verify(10n)/verify(n)", ".2f")],
        "Growth per tenfold size (total time; verify)",
    )
    common.print_failures(rows)
    return rows


if __name__ == "__main__":
    sys.exit(0 if all(r["valid"] for r in main()) else 1)
