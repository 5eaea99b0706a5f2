"""Events emitted by the stages, and recorders that receive them.

Each stage takes an optional ``recorder``; when it is None (the default) the
stages skip building events altogether, so recording costs nothing.  A
recorder is anything with an ``emit(event)`` method.  Events are small frozen
dataclasses in algorithm order, enough to rebuild every intermediate state.

A recorder with a true ``stages_only`` attribute gets only the stage marks
(:class:`StageStarted`, :class:`MeshSimplified`): the stages then build no
other event, so timing a big run costs what running it costs (at 10**5
vertices the full stream is two million events and over a gigabyte).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Event:
    """Base class of all events."""


@dataclass(frozen=True)
class StageStarted(Event):
    """A stage begins: 'corners', 'holes', 'subdivision', 'triangulation'."""

    stage: str


@dataclass(frozen=True)
class DiskPlaced(Event):
    """A disk was added to the packing.

    ``kind`` is 'corner', 'reflex', 'point', 'bridge', 'split' or 'centring';
    ``touches`` names what it is tangent to (side descriptions), ``pieces`` how
    many regions it split its region into (splits only).
    """

    index: int
    kind: str
    disk: tuple[float, float, float]
    touches: tuple[str, ...] = ()
    pieces: tuple[int, ...] = ()


@dataclass(frozen=True)
class RegionCreated(Event):
    """A remainder region (arc polygon) appeared.

    ``id`` numbers regions in order of creation; ``sides`` is a tuple of
    :class:`~nonobtuse.packing.arcpolygon.Side`; ``vertex`` is the index of the
    vertex of P a corner region holds (-1 otherwise).  During hole connection
    the rings are shown as they were before the bridges; the joined polygon is
    created once the holes are all connected.
    """

    id: int
    sides: tuple = field(repr=False)
    vertex: int = -1


@dataclass(frozen=True)
class RegionClosed(Event):
    """A remainder region was split by a disk (or joined to others) and is gone."""

    id: int


@dataclass(frozen=True)
class RegionClassified(Event):
    """A final remainder region and the case of Section 4 that applies to it.

    ``region`` indexes ``Packing.regions``; ``id`` is its creation number.
    Cases: 'corner', 'three-sided straight', 'three-sided arcs',
    'four-sided centred', 'four-sided reflex', 'four-sided uncentred'.
    """

    region: int
    id: int
    case: str
    n_sides: int


@dataclass(frozen=True)
class RegionTriangulated(Event):
    """Triangles emitted for a region, with the construction that made them."""

    region: int
    construction: str
    triangles: tuple[tuple[int, int, int], ...] = field(repr=False)
    new_points: tuple[tuple[float, float], ...] = field(repr=False, default=())


@dataclass(frozen=True)
class MeshSimplified(Event):
    """Steiner points whose stars retriangulate without them were removed.

    After this event the mesh is the final one; ``points`` and ``triangles``
    count what was removed.
    """

    points: int
    triangles: int


def detailed(recorder):
    """``recorder`` if it takes every event, else None (None or ``stages_only``).

    The stages build their detail events only for the recorder this returns;
    stage marks go to ``recorder`` itself.
    """
    if recorder is None or getattr(recorder, "stages_only", False):
        return None
    return recorder


class NullRecorder:
    """Records nothing."""

    def emit(self, event: Event) -> None:  # pragma: no cover - trivial
        pass


class ListRecorder:
    """Keeps every event in a list, in order."""

    def __init__(self):
        self.events: list[Event] = []

    def emit(self, event: Event) -> None:
        self.events.append(event)

    def __len__(self):
        return len(self.events)
