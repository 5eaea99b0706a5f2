"""The result of :func:`nonobtuse.triangulate`: arrays, labels and exports."""

from __future__ import annotations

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
        """The exact certificate of :func:`nonobtuse.verify` for this mesh."""
        from .verify import verify

        return verify(self.region, self.points, self.triangles, **kwargs)

    def stats(self) -> dict[str, Any]:
        """Sizes and quality: n, triangles, per vertex, Steiner points, largest angle."""
        n = int(self.packing.vertices.shape[0] + len(self.region.points))
        return {
            "n": n,
            "points": self.n_points,
            "steiner_points": self.n_points - n,
            "triangles": self.n_triangles,
            "triangles_per_vertex": self.n_triangles / max(n, 1),
            "max_angle_deg": float(np.degrees(self.max_angle())),
            "disks": int(len(self.packing.disks) + len(self.centring_disks)),
        }

    def __repr__(self) -> str:
        return (
            f"Triangulation({self.n_points} points, {self.n_triangles} triangles, "
            f"max angle {np.degrees(self.max_angle()):.12f} deg)"
        )
