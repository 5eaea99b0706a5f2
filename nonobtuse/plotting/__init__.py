"""Drawing with matplotlib: packings, meshes and the algorithm's steps.

Importing this package imports nothing heavy; matplotlib (and Pillow for
animations) are imported by the functions that need them, and a missing one
raises an ImportError that says ``pip install "nonobtuse[viz]"``.

- :func:`draw` draws a :class:`~nonobtuse.frames.history.State`, a
  :class:`~nonobtuse.Triangulation` or a :class:`~nonobtuse.packing.Packing`.
- :func:`plot_triangulation` draws a mesh (what ``Triangulation.plot`` does).
- :func:`png_bytes` renders any of them to PNG bytes (``_repr_png_``).
- :func:`animate` writes a GIF (or an MP4 through ffmpeg) of a
  :class:`~nonobtuse.History`.
"""

from .draw import (
    CASE_COLOURS,
    CONSTRUCTION_COLOURS,
    DISK_COLOURS,
    animate,
    draw,
    plot_triangulation,
    png_bytes,
    sample_arc_polygons,
)

__all__ = [
    "CASE_COLOURS",
    "CONSTRUCTION_COLOURS",
    "DISK_COLOURS",
    "animate",
    "draw",
    "plot_triangulation",
    "png_bytes",
    "sample_arc_polygons",
]
