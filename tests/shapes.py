"""Named fixture shapes, random valid regions and the CG:SHOP 2025 instances.

Every shape here is deterministic and valid by construction:

* ``SHAPES`` maps a name to a function building a :class:`~nonobtuse.region.Region`;
* :func:`random_polygon_with_holes` builds a random star-shaped polygon with
  small star-shaped holes and point holes from a numpy ``Generator``;
* :func:`regions` is a hypothesis strategy of such regions (at most 40 vertices);
* :func:`cgshop_instances` yields ``(uid, Region)`` for the CG:SHOP 2025
  instances in ``shared/benchmarks/cgshop2025/instances``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

from nonobtuse.region import Region

# --------------------------------------------------------------------------
# Building blocks
# --------------------------------------------------------------------------


def star_ring(
    rng: np.random.Generator,
    n: int,
    centre: Sequence[float] = (0.0, 0.0),
    r_lo: float = 0.6,
    r_hi: float = 1.0,
    jitter: float = 0.3,
) -> np.ndarray:
    """A random polygon star-shaped about ``centre``, counter-clockwise.

    The angles are ``2 pi (k + jitter u_k) / n`` with ``|u_k| <= 1/2``, so
    consecutive angles differ by less than ``pi`` (for ``jitter < 1/2`` and any
    ``n >= 3``) and the polygon is simple with ``centre`` inside it.
    """
    k = np.arange(n)
    theta = 2.0 * np.pi * (k + jitter * rng.uniform(-0.5, 0.5, n)) / n
    r = rng.uniform(r_lo, r_hi, n)
    return np.asarray(centre, dtype=float) + np.c_[r * np.cos(theta), r * np.sin(theta)]


def _inradius(ring: np.ndarray, centre: np.ndarray) -> float:
    """Distance from ``centre`` to the nearest edge of ``ring``."""
    a = ring - centre
    b = np.roll(a, -1, axis=0)
    d = b - a
    t = np.clip(-np.einsum("ij,ij->i", a, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + t[:, None] * d, axis=1)))


def random_polygon_with_holes(
    rng: np.random.Generator,
    n_outer: int = 12,
    n_holes: int | Sequence[int] = 2,
    n_points: int = 3,
    hole_vertices: tuple[int, int] = (3, 6),
) -> Region:
    """A random valid region: star-shaped outer ring, small holes, point holes.

    Parameters
    ----------
    rng : numpy.random.Generator
        Source of randomness (the result is a function of its state).
    n_outer : int
        Vertices of the outer ring (>= 3).
    n_holes : int or sequence of int
        Number of holes, or the vertex count of each hole.
    n_points : int
        Number of point holes.
    hole_vertices : (int, int)
        Inclusive range of vertex counts when ``n_holes`` is a number.

    Holes are star-shaped polygons inside disks that keep a margin from each
    other and from the outer ring; point holes keep the same margin from
    everything.  A hole or point that finds no room after many tries is left
    out, so the region may have fewer holes or points than asked.
    """
    centre = np.zeros(2)
    outer = star_ring(rng, n_outer)
    room = 0.9 * _inradius(outer, centre)
    margin = 0.05 * room
    if isinstance(n_holes, int):
        sizes = [int(rng.integers(hole_vertices[0], hole_vertices[1] + 1)) for _ in range(n_holes)]
    else:
        sizes = list(n_holes)
    disks: list[tuple[np.ndarray, float]] = []
    holes = []
    for m in sizes:
        for _ in range(100):
            rho = room * rng.uniform(0.1, 0.25)
            c = _in_disk(rng, room - rho - margin)
            if all(np.linalg.norm(c - c2) > rho + r2 + margin for c2, r2 in disks):
                disks.append((c, rho))
                holes.append(star_ring(rng, m, c, 0.5 * rho, rho))
                break
    points: list[np.ndarray] = []
    for _ in range(n_points):
        for _ in range(100):
            p = _in_disk(rng, room - margin)
            if all(np.linalg.norm(p - c) > r + margin for c, r in disks) and all(
                np.linalg.norm(p - q) > margin for q in points
            ):
                points.append(p)
                break
    return Region(outer, holes, points=np.array(points).reshape(-1, 2))


def _in_disk(rng: np.random.Generator, radius: float) -> np.ndarray:
    """A uniform random point in the disk of ``radius`` about the origin."""
    r = radius * np.sqrt(rng.uniform())
    t = rng.uniform(0.0, 2.0 * np.pi)
    return np.array([r * np.cos(t), r * np.sin(t)])


@st.composite
def regions(draw: Callable, max_outer: int = 16, max_holes: int = 3) -> Region:
    """Hypothesis strategy: random valid regions with holes and point holes.

    At most ``max_outer + 6 * max_holes`` (34 by default) ring vertices and 4
    point holes.
    """
    seed = draw(st.integers(0, 2**32 - 1))
    n_outer = draw(st.integers(3, max_outer))
    sizes = draw(st.lists(st.integers(3, 6), max_size=max_holes))
    n_points = draw(st.integers(0, 4))
    return random_polygon_with_holes(np.random.default_rng(seed), n_outer, sizes, n_points)


# --------------------------------------------------------------------------
# Named shapes
# --------------------------------------------------------------------------


def _square_ring(x0: float, y0: float, side: float) -> list[tuple[float, float]]:
    return [(x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side)]


def triangle() -> Region:
    return Region([(0.0, 0.0), (1.0, 0.0), (0.3, 0.8)])


def square() -> Region:
    return Region(_square_ring(0.0, 0.0, 1.0))


def thin_rectangle() -> Region:
    """A 1000:1 rectangle."""
    return Region([(0.0, 0.0), (1000.0, 0.0), (1000.0, 1.0), (0.0, 1.0)])


def regular_200gon() -> Region:
    t = np.linspace(0.0, 2.0 * np.pi, 200, endpoint=False)
    return Region(np.c_[np.cos(t), np.sin(t)])


def star(seed: int, n: int) -> Region:
    """A random star-shaped polygon (radii in [0.3, 1])."""
    return Region(star_ring(np.random.default_rng(seed), n, r_lo=0.3))


def comb(teeth: int = 8, depth: float = 5.0) -> Region:
    """A comb: a bar with ``teeth`` unit-wide teeth, unit gaps between them."""
    width = 2 * teeth - 1
    ring = [(0.0, 0.0), (float(width), 0.0)]
    for k in range(teeth - 1, -1, -1):
        x = 2.0 * k
        ring += [(x + 1.0, 1.0 + depth), (x, 1.0 + depth)]
        if k > 0:
            ring += [(x, 1.0), (x - 1.0, 1.0)]
    return Region(ring)


def spiral(turns: float = 3.0, per_turn: int = 32) -> Region:
    """A spiral corridor of width 1 between arms ``2 pi`` apart."""
    theta = np.linspace(0.0, 2.0 * np.pi * turns, int(per_turn * turns) + 1)
    inner = (1.0 + theta)[:, None] * np.c_[np.cos(theta), np.sin(theta)]
    outer = (2.0 + theta)[:, None] * np.c_[np.cos(theta), np.sin(theta)]
    return Region(np.concatenate([inner, outer[::-1]]))


def spikes(n: int = 16, tip_angle: float = 1e-3) -> Region:
    """A regular ``n``-gon with four outward spikes whose tip angle is ``tip_angle`` radians."""
    ring = []
    length = 2.0
    half_width = length * np.tan(tip_angle / 2.0)
    for k in range(n):
        t = 2.0 * np.pi * k / n
        u = np.array([np.cos(t), np.sin(t)])
        if k % 4 == 0:
            v = np.array([-u[1], u[0]])
            base = u * np.cos(np.arcsin(half_width))
            ring += [base - half_width * v, u * (1.0 + length), base + half_width * v]
        else:
            ring.append(u)
    return Region(np.array(ring))


def collinear_square(extra: int = 10) -> Region:
    """A square with ``extra`` collinear vertices on each side (180-degree corners)."""
    s = np.linspace(0.0, 1.0, extra + 2)[:-1]
    ring = np.concatenate(
        [np.c_[s, 0 * s], np.c_[1 + 0 * s, s], np.c_[1 - s, 1 + 0 * s], np.c_[0 * s, 1 - s]]
    )
    return Region(ring)


def one_hole() -> Region:
    return Region(_square_ring(0.0, 0.0, 10.0), [_square_ring(4.0, 4.0, 2.0)])


def five_holes() -> Region:
    holes = [
        _square_ring(1.0, 1.0, 2.0),
        _square_ring(7.0, 1.0, 2.0),
        _square_ring(1.0, 7.0, 2.0),
        [(7.0, 7.0), (9.0, 7.0), (8.0, 9.0)],
        [(5.0, 4.0), (6.0, 5.0), (5.0, 6.0), (4.0, 5.0)],
    ]
    return Region(_square_ring(0.0, 0.0, 10.0), holes)


def grid_holes(k: int = 10) -> Region:
    """A square with a ``k`` by ``k`` grid of unit square holes."""
    holes = [_square_ring(2.0 * i + 1.0, 2.0 * j + 1.0, 1.0) for i in range(k) for j in range(k)]
    return Region(_square_ring(0.0, 0.0, 2.0 * k + 1.0), holes)


def holes_near_boundary(gap: float = 1e-3) -> Region:
    """Holes ``gap`` away from the outer ring (and from each other)."""
    holes = [
        [(gap, gap), (0.5 - gap / 2, gap), (0.5 - gap / 2, 0.5), (gap, 0.5)],
        [(0.5 + gap / 2, gap), (1.0 - gap, gap), (1.0 - gap, 0.5), (0.5 + gap / 2, 0.5)],
        [(0.2, 1.0 - gap), (0.5, 0.6), (0.8, 1.0 - gap)],
    ]
    return Region(_square_ring(0.0, 0.0, 1.0), holes)


def point_holes() -> Region:
    return Region(_square_ring(0.0, 0.0, 4.0), points=[(1.0, 1.0), (2.0, 3.0), (3.0, 1.5)])


def offset_1e6() -> Region:
    """A star with a hole and a point hole, translated by (1e6, 1e6)."""
    rng = np.random.default_rng(7)
    outer = star_ring(rng, 30) + 1e6
    hole = star_ring(rng, 8, (0.0, 0.0), 0.1, 0.2) + 1e6
    return Region(outer, [hole], points=[(1e6 + 0.4, 1e6)])


def scaled_1e4() -> Region:
    """``five_holes`` scaled down by 1e-4, with a point hole."""
    big = five_holes()
    return Region(big.outer * 1e-4, [h * 1e-4 for h in big.holes], points=[(5e-4, 8e-4)])


def integer_l_shape() -> Region:
    return Region([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)])


def integer_orthogonal() -> Region:
    """An orthogonal polygon with integer coordinates and a square hole."""
    ring = [(0, 0), (6, 0), (6, 2), (8, 2), (8, 6), (5, 6), (5, 4), (3, 4), (3, 7), (0, 7)]
    return Region(ring, [[(1, 1), (1, 3), (3, 3), (3, 1)]])


SHAPES: dict[str, Callable[[], Region]] = {
    "triangle": triangle,
    "square": square,
    "thin_rectangle": thin_rectangle,
    "regular_200gon": regular_200gon,
    "star_seed0": lambda: star(0, 20),
    "star_seed1": lambda: star(1, 40),
    "star_seed2": lambda: star(2, 60),
    "comb": comb,
    "spiral": spiral,
    "spikes": spikes,
    "collinear_square": collinear_square,
    "one_hole": one_hole,
    "five_holes": five_holes,
    "grid_holes": grid_holes,
    "holes_near_boundary": holes_near_boundary,
    "point_holes": point_holes,
    "offset_1e6": offset_1e6,
    "scaled_1e-4": scaled_1e4,
    "integer_l_shape": integer_l_shape,
    "integer_orthogonal": integer_orthogonal,
}


#: the shapes the tests of the passes after stage 2 (simplify, collapse) run on
MESH_PASS_SHAPES: dict[str, Callable[[], Region]] = {
    "comb": comb,
    "star": lambda: star(3, 24),
    "five_holes": five_holes,
    "point_holes": point_holes,
    "offset_1e6": offset_1e6,
}

# --------------------------------------------------------------------------
# CG:SHOP 2025 instances
# --------------------------------------------------------------------------

# one finder of the shared benchmark data for the tests and the benchmarks
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from common import cgshop_category, shared_dir  # noqa: E402


def cgshop_files(
    categories: Sequence[str] = ("ortho", "simple-polygon", "point-set"),
) -> list[Path]:
    """Instance files of the given categories, sorted by name."""
    folder = shared_dir() / "benchmarks" / "cgshop2025" / "instances"
    files = sorted(folder.glob("*.instance.json"))
    chosen = [f for f in files if cgshop_category(f.name.split(".")[0]) in categories]
    if not chosen:
        raise FileNotFoundError(f"no CG:SHOP instances of categories {categories} in {folder}")
    return chosen


def cgshop_instances(
    categories: Sequence[str] = ("ortho", "simple-polygon", "point-set"),
) -> Iterator[tuple[str, Region]]:
    """Yield ``(uid, Region)`` for the CG:SHOP 2025 instances of ``categories``."""
    from nonobtuse.io import read_region

    for f in cgshop_files(categories):
        yield f.name.split(".")[0], read_region(f)


def assembled(region):
    """The mesh as stage 2 assembles it, with its protected points (collapse alone)."""
    from nonobtuse.packing import pack
    from nonobtuse.region import as_region
    from nonobtuse.triangulation import assemble

    reg = as_region(region)
    pts, tris, kinds, _ = assemble(pack(reg))
    protected = np.zeros(len(pts), bool)
    protected[: reg.n_vertices + len(reg.points)] = True
    return reg, pts, np.asarray(tris, dtype=np.int64), np.asarray(kinds, dtype=object), protected


def bit_pattern(tris):
    """The bit patterns of triangles' coordinates, in order (-0.0 is not 0.0): equal
    patterns are the very same doubles."""
    return np.array(tris, dtype=np.float64).reshape(-1).view(np.uint64).tobytes()
