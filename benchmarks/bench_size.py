"""Stage 2 size: triangles per vertex on the CG:SHOP 2025 instances and the built-in examples.

The 75 instances of the categories ortho, simple-polygon and point-set (simple
polygons, and convex polygons with interior points as point holes; see
``shared/benchmarks/cgshop2025/README.md``), each triangulated and verified
exactly in a child process of its own, set against the best known solution
(``best_known.csv``: hours of local search, no size guarantee).  Then medians
per category and overall, and the named examples of :mod:`nonobtuse.examples`.

Run ``python benchmarks/bench_size.py`` (``--quick``: six small instances).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import common  # noqa: E402
from common import Column  # noqa: E402

import nonobtuse  # noqa: E402
import nonobtuse.examples  # noqa: E402
import nonobtuse.io  # noqa: E402

#: instances per category in --quick (the smallest)
QUICK_PER_CATEGORY = 2

COLUMNS = [
    Column("label", "instance"),
    Column("n", "n", "d"),
    Column("triangles", "triangles", "d"),
    Column("triangles_per_vertex", "tri/vertex", ".2f"),
    Column("steiner_per_vertex", "Steiner/vertex", ".2f"),
    Column("best_triangles", "best known", "d"),
    Column("ratio", "ratio", ".1f"),
    Column("max_angle_excess", "max excess rad", ".1e"),
    Column("obtuse", "obtuse (exact)", "d"),
    Column("valid", "valid"),
    Column("ok", "ok(1e-10)"),
    Column("seconds", "time s", ".3f"),
    Column("verify_s", "verify s", ".3f"),
    Column("status", "status"),
]

SUMMARY_COLUMNS = [
    Column("label", "category"),
    Column("count", "instances", "d"),
    Column("valid", "all valid"),
    Column("ok", "all ok(1e-10)"),
    Column("triangles_per_vertex", "median tri/vertex", ".2f"),
    Column("steiner_per_vertex", "median Steiner/vertex", ".2f"),
    Column("best_per_vertex", "median best tri/vertex", ".2f"),
    Column("ratio", "median ratio", ".1f"),
    Column("max_angle_excess", "max excess rad", ".1e"),
    Column("seconds", "median time s", ".3f"),
    Column("total_s", "total time s", ".1f"),
]


def summarize(label: str, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Medians of the rows that ran; ``valid`` is whether every row is valid."""
    ran = [r for r in rows if r.get("status") == "ok"]

    def median(key):
        values = [r[key] for r in ran if r.get(key) is not None]
        return statistics.median(values) if values else None

    return {
        "label": label,
        "count": len(rows),
        "valid": bool(rows) and all(r.get("valid") for r in rows),
        "ok": bool(rows) and all(r.get("ok") for r in rows),
        "triangles_per_vertex": median("triangles_per_vertex"),
        "steiner_per_vertex": median("steiner_per_vertex"),
        "best_per_vertex": median("best_per_vertex"),
        "ratio": median("ratio"),
        "max_angle_excess": max((r["max_angle_excess"] for r in ran), default=None),
        "seconds": median("seconds"),
        "total_s": sum(r["seconds"] for r in ran),
    }


def main(argv: list[str] | None = None) -> list[dict[str, Any]]:
    """Run the benchmark, print its tables and return its rows (instances, then examples)."""
    parser = common.base_parser(__doc__.splitlines()[0], timeout=300.0)
    args = parser.parse_args(argv)
    instances = common.cgshop_instances()
    if args.quick:
        instances = [
            i
            for cat in common.CGSHOP_CATEGORIES
            for i in [j for j in instances if j.category == cat][:QUICK_PER_CATEGORY]
        ]
    if args.max_n is not None:
        instances = [i for i in instances if i.n_points <= args.max_n]

    def case(region):
        return common.triangulate_case(region, args.tracemalloc)

    rows = []
    for inst in instances:
        t0 = time.perf_counter()
        region = nonobtuse.io.read_region(inst.path)
        row: dict[str, Any] = {
            "label": inst.uid,
            "category": inst.category,
            "n": common.region_size(region),
            "region_s": time.perf_counter() - t0,
            "best_triangles": inst.best_triangles,
        }
        common.run_case(row, region, case, args.timeout)
        if inst.best_triangles and row.get("triangles"):
            row["ratio"] = row["triangles"] / inst.best_triangles
            row["best_per_vertex"] = inst.best_triangles / row["n"]
        rows.append(row)
    common.print_table(rows, COLUMNS, "CG:SHOP 2025 instances (ortho, simple-polygon, point-set)")

    summary = [
        summarize(cat, [r for r in rows if r["category"] == cat])
        for cat in common.CGSHOP_CATEGORIES
    ]
    summary.append(summarize("all", rows))
    common.print_table(summary, SUMMARY_COLUMNS, "Medians per category")

    examples = []
    for name in nonobtuse.examples.names():
        region = nonobtuse.examples.get(name)
        row = {"label": name, "category": "example", "n": common.region_size(region)}
        examples.append(common.run_case(row, region, case, args.timeout))
    common.print_table(
        examples,
        [c for c in COLUMNS if c.key not in ("best_triangles", "ratio")],
        "Built-in examples (nonobtuse.examples)",
    )
    rows += examples
    common.print_failures(rows)
    return rows


if __name__ == "__main__":
    sys.exit(0 if all(r["valid"] for r in main()) else 1)
