"""Smoke tests of the benchmarks: each script's ``--quick`` run prints its tables, and every
mesh or packing it made is valid.

The scripts are loaded from their paths (``benchmarks/`` is not a package).  Each case runs in a
forked child under the script's time limit, so a hang fails the test instead of stalling it.
About 15 seconds in all.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import nonobtuse.examples

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"_bench_{name}", BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def _run(name: str, capsys):
    """``main(['--quick'])`` of a script: its module, rows and printed output."""
    module = _load(name)
    rows = module.main(["--quick", "--timeout", "60"])
    out = capsys.readouterr().out
    assert rows, f"{name} returned no rows"
    bad = [r for r in rows if r.get("status") != "ok" or r.get("valid") is not True]
    assert not bad, f"{name}: cases that failed or gave an invalid result: {bad}"
    return module, rows, out


def _assert_header(out: str, columns) -> None:
    """The table with these columns is printed (its header line, padding aside)."""
    header = "|" + "|".join(c.header for c in columns if c.key != "traced_mib") + "|"
    lines = {line.replace(" ", "") for line in out.splitlines()}
    assert header.replace(" ", "") in lines, f"no table with header {header}"


def test_bench_pack_quick(capsys):
    module, rows, out = _run("bench_pack", capsys)
    _assert_header(out, module.COLUMNS)
    _assert_header(out, module.common.GROWTH_COLUMNS)
    assert {r["family"] for r in rows} == {"simple", "holes"}
    assert all(r["n"] <= 1000 and r["disks_per_vertex"] > 0 for r in rows)
    assert max(r["holes"] for r in rows) <= 30


def test_bench_size_quick(capsys):
    module, rows, out = _run("bench_size", capsys)
    _assert_header(out, module.COLUMNS)
    _assert_header(out, module.SUMMARY_COLUMNS)
    instances = [r for r in rows if r["category"] != "example"]
    assert 5 <= len(instances) <= 8
    assert {r["category"] for r in instances} == {"ortho", "simple-polygon", "point-set"}
    assert all(r["ratio"] >= 1 for r in instances)  # never below the best known
    assert all(r["valid"] and r["ok"] for r in instances)
    # issue 3's target (median <= 15 triangles per vertex), on the quick instances
    assert sorted(r["triangles_per_vertex"] for r in instances)[len(instances) // 2] <= 15
    examples = [r["label"] for r in rows if r["category"] == "example"]
    assert examples == nonobtuse.examples.names()


def test_bench_scale_quick(capsys):
    module, rows, out = _run("bench_scale", capsys)
    _assert_header(out, module.stage_columns(rows))
    _assert_header(out, module.TRIANGLE_COLUMNS)
    assert {r["family"] for r in rows} == set(module.common.FAMILIES)
    for r in rows:
        assert r["n"] <= 1000
        assert r["subdivision_s"] > 0 and r["triangulation_s"] > 0
        assert r["triangle_triangles"] > 0 and r["time_ratio"] > 0
        assert r["ok"] and r["excess_count"] == 0  # no angle above 90 degrees beyond rounding


@pytest.mark.parametrize("family", ["star", "simple", "comb", "holes"])
def test_generators_are_reproducible(family):
    common = _load("bench_scale").common  # the module the scripts import
    build = common.FAMILIES[family]
    a, b, c = build(200, 3), build(200, 3), build(200, 4)
    assert common.region_size(a) == 200
    assert np.array_equal(a.outer, b.outer) and len(a.holes) == len(b.holes)
    assert not (a.outer.shape == c.outer.shape and np.array_equal(a.outer, c.outer))
