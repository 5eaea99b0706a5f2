"""The algorithm as a stream of events (see :mod:`nonobtuse.frames.events`)."""

from .events import (
    DiskPlaced,
    Event,
    ListRecorder,
    MeshSimplified,
    NullRecorder,
    RegionClassified,
    RegionClosed,
    RegionCreated,
    RegionTriangulated,
    StageStarted,
)

__all__ = [
    "DiskPlaced",
    "Event",
    "ListRecorder",
    "MeshSimplified",
    "NullRecorder",
    "RegionClassified",
    "RegionClosed",
    "RegionCreated",
    "RegionTriangulated",
    "StageStarted",
]
