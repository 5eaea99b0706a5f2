"""Results are deterministic (issue 6): the same input gives the same mesh.

Three checks on a few seeded regions of ``benchmarks/common.py``:

* two runs in one process give bit-identical meshes;
* a fresh interpreter with another string-hash seed gives the same bits (no
  dependence on set or dict order of strings, on ids or on the clock);
* the triangle count and a digest of the mesh's combinatorics (triangles and
  the construction of each) match the pins below.

The digest leaves the coordinates' last bits out on purpose: numpy picks SIMD
code for ``sin``, ``arctan2`` and friends by CPU (AVX2 here, AVX-512 on other
machines), and those may differ in the last place, while every decision the
algorithm takes, and so the mesh's combinatorics, stays the same.  When a
change alters the output on purpose, say so in its commit and update the
pins (``python tests/test_determinism.py`` prints them).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import nonobtuse

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCHMARKS))

import common  # noqa: E402

CASES = {
    "simple-300-s0": lambda: common.simple_polygon(300, 0),
    "simple-300-s1": lambda: common.simple_polygon(300, 1),
    "star-300-s2": lambda: common.star_polygon(300, 2),
    "holes-10-s0": lambda: common.holes_polygon(60, 0),  # about 10 holes
}

#: (triangles, digest of the combinatorics) per case
PINS: dict[str, tuple[int, str]] = {
    "holes-10-s0": (491, "8552fdaa8027c7b8"),
    "simple-300-s0": (1841, "778ebf566a4a474a"),
    "simple-300-s1": (1903, "bb78d16b02eceb31"),
    "star-300-s2": (1639, "f6e916f3ec73c34d"),
}


def combinatorics_digest(tri) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(tri.triangles, dtype=np.int64).tobytes())
    h.update("\n".join(map(str, tri.kinds)).encode())
    h.update(str(tri.points.shape).encode())
    return h.hexdigest()[:16]


def bits_digest(tri) -> str:
    h = hashlib.sha256(np.ascontiguousarray(tri.points).tobytes())
    h.update(np.ascontiguousarray(tri.triangles, dtype=np.int64).tobytes())
    return h.hexdigest()


@pytest.mark.parametrize("name", sorted(CASES))
def test_pinned_mesh(name):
    region = CASES[name]()
    a = nonobtuse.triangulate(region)
    b = nonobtuse.triangulate(region)
    assert bits_digest(a) == bits_digest(b), "two runs in one process differ"
    assert a.verify().ok(1e-10)
    assert (a.n_triangles, combinatorics_digest(a)) == PINS[name]


def test_fresh_interpreter_gives_the_same_bits():
    name = "holes-10-s0"
    here = bits_digest(nonobtuse.triangulate(CASES[name]()))
    tests = str(Path(__file__).parent)
    code = (
        f"import sys; sys.path.insert(0, {str(BENCHMARKS)!r}); sys.path.insert(0, {tests!r}); "
        "import test_determinism as t, nonobtuse; "
        f"print(t.bits_digest(nonobtuse.triangulate(t.CASES[{name!r}]())))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONHASHSEED": "12345"},
    )
    assert out.stdout.split()[-1] == here


if __name__ == "__main__":
    for name in sorted(CASES):
        t = nonobtuse.triangulate(CASES[name]())
        print(f"    {name!r}: ({t.n_triangles}, {combinatorics_digest(t)!r}),")
