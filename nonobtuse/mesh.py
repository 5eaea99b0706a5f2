"""The result of :func:`nonobtuse.triangulate`: arrays, labels and exports."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


def triangle_angles(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(M, 3) angles in radians at the three corners of every triangle."""
    p = points[triangles]
    out = np.empty(triangles.shape, dtype=float)
    for k in range(3):
        a = p[:, k]
        u = p[:, (k + 1) % 3] - a
        v = p[:, (k + 2) % 3] - a
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        dot = u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1]
        out[:, k] = np.arctan2(cross, dot)
    return out


class Assembled(Sequence):
    """(points, triangles, kinds) as stage 2 assembles a packing, made when first read.

    A big packing is assembled in two halves, each collapsed on its own
    (:func:`.triangulation.halves.assemble_and_collapse_in_halves`), so the
    whole assembled mesh is never made; this makes it when asked, the very
    arrays :func:`.triangulation.assemble.assemble` gives (a few seconds and
    some hundred MB at 10^5 vertices), and keeps them.
    """

    def __init__(self, packing):
        self._packing = packing
        self._mesh: tuple | None = None

    def _made(self) -> tuple:
        if self._mesh is None:
            from .triangulation.assemble import assemble

            self._mesh = tuple(assemble(self._packing)[:3])
        return self._mesh

    def __getitem__(self, i):
        return self._made()[i]

    def __len__(self) -> int:
        return 3

    def __repr__(self) -> str:
        state = "made" if self._mesh is not None else "not made yet"
        return f"Assembled(points, triangles, kinds: {state})"


@dataclass(frozen=True, eq=False)
class Triangulation:
    """A nonobtuse triangulation of a polygonal region.

    Attributes
    ----------
    points : (N, 2) float64 vertices: the input vertices first (outer ring,
        then holes, in ring order), then the point holes, then Steiner points.
    triangles : (M, 3) int64 vertex indices, counter-clockwise.
    kinds : (M,) str, the construction that made each triangle ('corner',
        'three-arc contact', 'four-sided kites', ...).
    packing : the stage 1 :class:`~nonobtuse.packing.Packing`.
    region : the input :class:`~nonobtuse.Region`.
    centring_disks : (C, 3) the disks C* added in stage 2 (Lemmas 5-7).
    """

    points: np.ndarray
    triangles: np.ndarray
    kinds: np.ndarray
    packing: Any
    region: Any
    centring_disks: np.ndarray
    #: for a merged MultiPolygon result: (first point, first triangle) of each component
    parts: tuple[tuple[int, int], ...] = ()
    #: (points, triangles, kinds) as stage 2 assembled them, before Steiner points
    #: were removed (None when ``triangulate(simplify=False)``; an :class:`Assembled`,
    #: computed when first read, for a mesh assembled in halves)
    assembled: Sequence[Any] | None = None

    def __post_init__(self):
        for name in ("points", "triangles", "kinds", "centring_disks"):
            getattr(self, name).flags.writeable = False

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def n_triangles(self) -> int:
        return len(self.triangles)

    def angles(self) -> np.ndarray:
        """(M, 3) angles of every triangle, in radians."""
        return triangle_angles(self.points, self.triangles)

    def max_angle(self) -> float:
        """The largest angle of the mesh, in radians."""
        return float(self.angles().max())

    def verify(self, **kwargs):
        """The exact certificate of :func:`nonobtuse.verify` for this mesh.

        For a merged MultiPolygon result each component is certified on its
        own and the certificates are combined (valid when all are).
        """
        from .verify import verify

        if not self.parts:
            return verify(self.region, self.points, self.triangles, **kwargs)
        certs = []
        bounds = list(self.parts) + [(self.n_points, self.n_triangles)]
        for k, region in enumerate(self.region):
            (p0, t0), (p1, t1) = bounds[k], bounds[k + 1]
            certs.append(verify(region, self.points[p0:p1], self.triangles[t0:t1] - p0, **kwargs))
        return _combine(certs, [t for _, t in self.parts])

    def stats(self) -> dict[str, Any]:
        """Sizes and quality: n, triangles, per vertex, Steiner points, largest angle."""
        packings = self.packing if isinstance(self.packing, list) else [self.packing]
        regions = self.region if isinstance(self.region, list) else [self.region]
        n = sum(int(p.vertices.shape[0]) for p in packings) + sum(len(r.points) for r in regions)
        return {
            "n": n,
            "points": self.n_points,
            "steiner_points": self.n_points - n,
            "triangles": self.n_triangles,
            "triangles_per_vertex": self.n_triangles / max(n, 1),
            "max_angle_deg": float(np.degrees(self.max_angle())),
            "disks": sum(len(p.disks) for p in packings) + len(self.centring_disks),
        }

    # -- drawing and export (optional extras, imported on use) -------------
    def plot(self, ax=None, **kwargs):
        """Draw the mesh with matplotlib (see :func:`nonobtuse.plotting.plot_triangulation`)."""
        from .plotting import plot_triangulation

        return plot_triangulation(self, ax=ax, **kwargs)

    def _repr_png_(self):
        try:
            from .plotting import png_bytes
        except ImportError:
            return None
        return png_bytes(self)

    def to_meshio(self):
        """A meshio.Mesh with cell data 'construction' and 'max_angle'."""
        from .io.writers import to_meshio

        return to_meshio(self)

    def to_pyvista(self):
        """A pyvista.PolyData with the same cell data."""
        from .io.writers import to_pyvista

        return to_pyvista(self)

    def write(self, path, **kwargs):
        """Write to any format of :func:`nonobtuse.io.writers.write_mesh` (by extension)."""
        from .io.writers import write_mesh

        return write_mesh(self, path, **kwargs)

    def __repr__(self) -> str:
        return (
            f"Triangulation({self.n_points} points, {self.n_triangles} triangles, "
            f"max angle {np.degrees(self.max_angle()):.12f} deg)"
        )


def _combine(certs, triangle_offsets):
    """One certificate for several components' certificates."""
    from dataclasses import replace

    first = certs[0]
    k = max(range(len(certs)), key=lambda i: certs[i].max_angle)
    worst = certs[k]
    return replace(
        worst,
        max_angle_triangle=worst.max_angle_triangle + triangle_offsets[k],
        valid=all(c.valid for c in certs),
        problems=tuple(f"component {k}: {p}" for k, c in enumerate(certs) for p in c.problems),
        problem_count=sum(c.problem_count for c in certs),
        n_points=sum(c.n_points for c in certs),
        n_triangles=sum(c.n_triangles for c in certs),
        obtuse_count=sum(c.obtuse_count for c in certs),
        right_count=sum(c.right_count for c in certs),
        boundary_offset_max=max(c.boundary_offset_max for c in certs),
        boundary_offset_ulps=max(c.boundary_offset_ulps for c in certs),
        area_mesh=sum(c.area_mesh for c in certs),
        area_region=sum(c.area_region for c in certs),
        area_exact_equal=all(c.area_exact_equal for c in certs),
        area_mesh_exact=sum((c.area_mesh_exact for c in certs), first.area_mesh_exact * 0),
        area_region_exact=sum((c.area_region_exact for c in certs), first.area_region_exact * 0),
    )
