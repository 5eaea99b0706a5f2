"""Python's cyclic garbage collector, kept out of the stages that make no cycles.

The stages build millions of small objects (sides, regions, triangles of
tuples) and no reference cycles: every pass of the collector over them frees
nothing (none did on ``simple_polygon(10^5)``), and the objects made while it
was off land in its youngest generation, which the next pass then walks in
full.  On that polygon the passes cost 2.1 s of the 70 s of the parent
process, two thirds of them the two passes that first met the subdivision's
objects; with :func:`cycle_free` around packing and assembly, one pass at
the end, of a few milliseconds.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager


def promote():
    """Move every object the collector tracks to its oldest generation, without a pass.

    (``gc.freeze`` moves them to the permanent generation, ``gc.unfreeze``
    back to the oldest one, which a full pass alone walks.)  Objects that are
    garbage later are freed by their reference counts as before; only cycles
    among them wait for a full pass.
    """
    gc.freeze()
    gc.unfreeze()


@contextmanager
def cycle_free():
    """The collector off for the duration, what it tracks promoted after (:func:`promote`).

    For code that makes no reference cycles; nested uses leave it off until
    the outermost ends, which restores the state it found.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            promote()
            gc.enable()
