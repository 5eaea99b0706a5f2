"""Built-in named regions: small test shapes and a region in the spirit of Fig. 11.

``EXAMPLES`` maps a name to a function of no arguments returning a fresh
:class:`~nonobtuse.Region`; :func:`get` looks a name up and :func:`names`
lists them.  Every example is deterministic (fixed coordinates, no random
numbers) and has coordinates with short decimal expansions, so files written
from them are easy to read.

Examples
--------
>>> from nonobtuse import examples
>>> examples.names()[:3]
['square', 'l-shape', 'comb']
>>> r = examples.get("fig11")
>>> r.n_vertices, len(r.holes)
(40, 3)
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np


def _region(outer, holes=(), points=()):
    from .region import Region

    return Region(
        np.asarray(outer, dtype=float),
        tuple(np.asarray(h, dtype=float) for h in holes),
        np.asarray(points, dtype=float).reshape(-1, 2),
    )


def square():
    """The unit square: four corner regions and one four-sided gap."""
    return _region([(0, 0), (1, 0), (1, 1), (0, 1)])


def l_shape():
    """An L of three unit squares: one reflex corner."""
    return _region([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])


def comb():
    """A comb with four teeth: many reflex corners along one side."""
    outer = [(0.0, 0.0), (9.0, 0.0), (9.0, 4.0)]
    # teeth of width 1 and slots of width 1, from right to left
    for k in range(4):
        x = 8.0 - 2.0 * k
        outer += [(x, 4.0), (x, 1.0), (x - 1.0, 1.0)]
    outer += [(1.0, 4.0), (0.0, 4.0)]
    return _region(outer)


def star():
    """A five-pointed star: five sharp convex and five reflex corners."""
    pts = []
    for k in range(10):
        r = 1.0 if k % 2 == 0 else 0.45
        a = math.pi / 2 + k * math.pi / 5
        pts.append((round(r * math.cos(a), 4), round(r * math.sin(a), 4)))
    return _region(pts)


def holes():
    """A rectangle with a square hole and a triangular hole."""
    return _region(
        [(0, 0), (6, 0), (6, 4), (0, 4)],
        holes=[
            [(1, 1), (1, 3), (3, 3), (3, 1)],
            [(4, 1), (4.5, 3), (5.2, 1.4)],
        ],
    )


def points():
    """A rectangle with three point holes (isolated points that must be mesh vertices)."""
    return _region([(0, 0), (4, 0), (4, 3), (0, 3)], points=[(1, 1), (2.5, 1.8), (3.2, 0.7)])


# Fig. 11 of the paper shows "a 40-vertex polygonal region": an irregular outer
# boundary with a few holes.  Ours has a 27-vertex outer ring (a lobed blob with
# a deep inlet, rounded to two decimals) and three holes of 4, 4 and 5 vertices.
_FIG11_OUTER = [
    (0.00, 0.00),
    (1.60, -0.40),
    (3.10, 0.15),
    (4.40, -0.30),
    (5.90, 0.25),
    (7.20, 0.05),
    (8.10, 0.90),
    (8.00, 2.10),
    (8.70, 3.00),
    (8.30, 4.30),
    (7.10, 4.60),
    (6.30, 5.60),
    (5.00, 5.30),
    (4.60, 4.10),
    (4.10, 3.70),
    (3.60, 4.30),
    (3.90, 5.50),
    (2.70, 6.00),
    (1.50, 5.40),
    (0.40, 5.70),
    (-0.60, 4.80),
    (-0.20, 3.70),
    (-1.00, 2.80),
    (-0.50, 1.90),
    (0.55, 2.20),
    (0.70, 1.40),
    (-0.40, 0.90),
]
_FIG11_HOLES = [
    [(1.20, 3.20), (2.40, 2.70), (2.90, 3.90), (1.70, 4.50)],
    [(3.20, 1.00), (4.60, 0.90), (4.90, 2.20), (3.70, 2.40)],
    [(5.90, 1.40), (7.10, 1.50), (7.50, 2.70), (6.70, 3.60), (5.60, 2.80)],
]


def fig11():
    """About 40 vertices with three holes, in the spirit of the paper's Fig. 11."""
    return _region(_FIG11_OUTER, holes=_FIG11_HOLES)


EXAMPLES: dict[str, Callable[[], object]] = {
    "square": square,
    "l-shape": l_shape,
    "comb": comb,
    "star": star,
    "holes": holes,
    "points": points,
    "fig11": fig11,
}


def names() -> list[str]:
    """The names of the built-in regions, smallest first, ``'fig11'`` last."""
    return list(EXAMPLES)


def get(name: str):
    """The built-in region called ``name`` (a new :class:`~nonobtuse.Region`).

    Raises
    ------
    KeyError
        If there is no such example; the message lists the names.
    """
    try:
        make = EXAMPLES[name]
    except KeyError:
        raise KeyError(
            f"no built-in region {name!r}; choose one of {', '.join(EXAMPLES)}"
        ) from None
    return make()


def describe(name: str) -> str:
    """The one-line description of example ``name``."""
    doc = EXAMPLES[name].__doc__ or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


__all__ = ["EXAMPLES", "describe", "get", "names"]
