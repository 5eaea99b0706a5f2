"""Exceptions raised by nonobtuse.

Every problem with the caller's input is an :class:`InvalidRegionError`, a
``ValueError`` whose message names what is wrong and where (ring and vertex
index).  A failure of the algorithm itself (a construction that could not be
completed, which should never happen) is a :class:`ConstructionError`.
"""


class NonobtuseError(Exception):
    """Base class of every exception raised by nonobtuse."""


class InvalidRegionError(NonobtuseError, ValueError):
    """The input is not a valid polygonal region (with holes and point holes)."""


class InvalidMeshError(NonobtuseError, ValueError):
    """A mesh handed to :func:`nonobtuse.verify` is malformed (bad shapes, indices)."""


class ConstructionError(NonobtuseError, RuntimeError):
    """A geometric construction of the algorithm failed (a bug: please report it)."""
