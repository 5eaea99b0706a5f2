"""nonobtuse: linear-size nonobtuse triangulation of polygonal regions.

An implementation of Bern, Mitchell and Ruppert, "Linear-Size Nonobtuse
Triangulation of Polygons": any polygonal region, holes and point holes
included, is triangulated with O(n) triangles and no angle above 90 degrees.

Core API (imports nothing heavy): :class:`Region`, :func:`pack` (stage 1, the
disk packing), :func:`triangulate` (both stages), :func:`verify` (an exact
certificate).  Drawing lives in :mod:`nonobtuse.plotting`, imported on use.
"""

from __future__ import annotations

from .api import pack, triangulate
from .errors import ConstructionError, InvalidMeshError, InvalidRegionError, NonobtuseError
from .mesh import Triangulation
from .region import Region

# bound after the submodule import, so the name is the function, not the module
from .verify import Certificate, VerificationError, verify

__version__ = "0.1.0"

_LAZY = {
    "steps": ("nonobtuse.frames.history", "steps"),
    "History": ("nonobtuse.frames.history", "History"),
    "examples": ("nonobtuse.examples", None),
    "io": ("nonobtuse.io", None),
    "plotting": ("nonobtuse.plotting", None),
}


def __getattr__(name):
    # Submodules and names whose modules import more than numpy load on first use.
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        mod = importlib.import_module(module)
        value = mod if attr is None else getattr(mod, attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'nonobtuse' has no attribute {name!r}")


__all__ = [
    "Certificate",
    "ConstructionError",
    "InvalidMeshError",
    "InvalidRegionError",
    "NonobtuseError",
    "Region",
    "Triangulation",
    "VerificationError",
    "pack",
    "steps",
    "triangulate",
    "verify",
]
