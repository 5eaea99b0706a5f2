"""Stage 1 at scale: time, disks per vertex and peak memory of the disk packing.

Random simple (not star-shaped) polygons of ``n = 10**2 ... 10**5`` vertices
and squares with 10, 100 and 1000 small holes (see ``common.py``), each packed
by :func:`nonobtuse.pack` in a child process of its own.  Every packing is
checked (disks inside ``P`` and disjoint, gaps of three or four sides, areas
adding up); the check is not timed.  Then the growth of the time per tenfold
size, ``time(10 n) / time(n)``: about 10 for linear work, ``10 (1 + log 10 /
log n)`` for ``n log n``, 100 for quadratic.

Run ``python benchmarks/bench_pack.py`` (add ``--quick`` for a few seconds of
small sizes, ``--max-n 10000`` to stop at ``10**4`` vertices).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import common  # noqa: E402
from common import Column  # noqa: E402

import nonobtuse  # noqa: E402

POLYGON_SIZES = (100, 1_000, 10_000, 100_000)
HOLE_COUNTS = (10, 100, 1000)
QUICK_POLYGON_SIZES = (30, 300)
QUICK_HOLE_COUNTS = (3, 30)
#: relative slack of the packing check (coordinates are floats)
REL = 1e-9


def check_packing(region, packing) -> list[str]:
    """What is wrong with a packing (an empty list when nothing is).

    Disks have positive finite radii, lie inside ``P`` (centres covered, at
    least ``r`` from the boundary) and do not overlap; every gap has three or
    four sides; the gaps' and disks' areas add up to the area of ``P``.
    Floating-point checks with slack ``1e-9`` of the region's size.
    """
    import shapely

    problems = []
    disks = packing.disks
    xmin, ymin, xmax, ymax = region.bounds
    tol = REL * max(xmax - xmin, ymax - ymin)
    x, y, r = disks[:, 0], disks[:, 1], disks[:, 2]
    if not (np.all(np.isfinite(disks)) and np.all(r > 0)):
        problems.append("a disk has a non-finite or non-positive radius")
    centres = shapely.points(disks[:, :2])
    if not np.all(region.to_shapely().covers(centres)):
        problems.append("a disk centre lies outside P")
    rings = [region.outer, *region.holes]
    edges = shapely.linestrings(
        np.concatenate([np.stack([ring, np.roll(ring, -1, axis=0)], axis=1) for ring in rings])
    )
    _, dist = shapely.STRtree(edges).query_nearest(centres, return_distance=True, all_matches=False)
    if np.any(dist < r - tol):
        problems.append(f"{int(np.sum(dist < r - tol))} disks cross the boundary of P")
    tree = shapely.STRtree(shapely.box(x - r, y - r, x + r, y + r))
    i, j = tree.query(tree.geometries, predicate="intersects")
    keep = i < j
    i, j = i[keep], j[keep]
    gap = np.hypot(x[i] - x[j], y[i] - y[j]) - r[i] - r[j]
    if np.any(gap < -tol):
        problems.append(f"{int(np.sum(gap < -tol))} pairs of disks overlap")
    sides = np.array([len(g.sides) for g in packing.regions])
    if np.any((sides < 3) | (sides > 4)):
        problems.append(f"{int(np.sum((sides < 3) | (sides > 4)))} gaps with other than 3-4 sides")
    total = sum(packing.region_area(k) for k in range(len(packing.regions)))
    total += float(np.sum(np.pi * r**2))
    if not math.isclose(total, region.area, rel_tol=REL):
        problems.append(f"areas add up to {total!r}, not the area of P {region.area!r}")
    return problems


def pack_case(region, trace: bool = False) -> dict[str, Any]:
    """Pack ``region``; time, memory, counts and the check (runs in a child)."""
    m = common.measure(nonobtuse.pack, region)
    packing = m.value
    counts = packing.counts()
    n = common.region_size(region)
    check = common.measure(check_packing, region, packing)
    row = {
        "seconds": m.seconds,
        "rss_mib": m.rss_mib,
        "disks": len(packing.disks),
        "disks_per_vertex": len(packing.disks) / n,
        "gaps": len(packing.regions),
        "three_sided": counts.get("regions_3_sided", 0),
        "four_sided": counts.get("regions_4_sided", 0),
        "check_s": check.seconds,
        "valid": not check.value,
        "problems": "; ".join(check.value),
    }
    if trace:
        row["traced_mib"] = common.measure(nonobtuse.pack, region, trace=True).traced_mib
    return row


COLUMNS = [
    Column("family", "family"),
    Column("n", "n", "d"),
    Column("holes", "holes", "d"),
    Column("seconds", "time s", ".3f"),
    Column("disks", "disks", "d"),
    Column("disks_per_vertex", "disks/vertex", ".2f"),
    Column("three_sided", "3-sided", "d"),
    Column("four_sided", "4-sided", "d"),
    Column("rss_mib", "peak RSS MiB", ".1f"),
    Column("traced_mib", "traced MiB", ".1f"),
    Column("valid", "valid"),
    Column("status", "status"),
]


def main(argv: list[str] | None = None) -> list[dict[str, Any]]:
    """Run the benchmark, print its tables and return its rows."""
    parser = common.base_parser(__doc__.splitlines()[0], timeout=900.0)
    args = parser.parse_args(argv)
    sizes = QUICK_POLYGON_SIZES if args.quick else POLYGON_SIZES
    holes = QUICK_HOLE_COUNTS if args.quick else HOLE_COUNTS
    if args.max_n is not None:
        sizes = tuple(n for n in sizes if n <= args.max_n)
        holes = tuple(k for k in holes if 4 + 5.5 * k <= args.max_n)  # 5.5 vertices per hole

    def case(region):
        return pack_case(region, args.tracemalloc)

    rows = common.run_series(
        "simple",
        sizes,
        lambda n: common.simple_polygon(n, args.seed),
        case,
        timeout=args.timeout,
    )
    rows += common.run_series(
        "holes",
        holes,
        lambda k: common.square_with_holes(k, args.seed),
        case,
        timeout=args.timeout,
        size_key="holes",
    )
    columns = [c for c in COLUMNS if c.key != "traced_mib" or args.tracemalloc]
    common.print_table(rows, columns, "Stage 1 (nonobtuse.pack): time, disks, memory")
    growth = common.growth_rows(rows)
    for g in growth:
        if g["family"] == "holes":
            g["family"] = "holes (10x holes)"
    common.print_table(growth, common.GROWTH_COLUMNS, "Growth of the packing time per tenfold size")
    common.print_failures(rows)
    return rows


if __name__ == "__main__":
    sys.exit(0 if all(r["valid"] for r in main()) else 1)
