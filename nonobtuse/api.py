"""The top-level entry points: ``pack`` and ``triangulate``."""

from __future__ import annotations

import gc
from contextlib import contextmanager

import numpy as np

from .collector import cycle_free
from .mesh import Assembled, Triangulation
from .packing import pack
from .triangulation import assemble


def triangulate(region, *, points=None, recorder=None, simplify=True, collapse=True):
    """Nonobtuse triangulation of a polygonal region with O(n) triangles.

    The algorithm of Bern, Mitchell and Ruppert: stage 1 packs the region with
    disks until every gap has at most four sides (:func:`nonobtuse.pack`);
    stage 2 triangulates every augmented gap with right and acute triangles
    that fit together edge to edge (Theorem 1).

    Parameters
    ----------
    region : Region, shapely Polygon or MultiPolygon, or a coordinate sequence
        of the outer ring.  A MultiPolygon is triangulated component by
        component and the results merged into one mesh (its ``packing`` and
        ``region`` are then lists, one per component).
    points : optional extra point holes (isolated interior points that must be
        mesh vertices), added to the region's own.
    recorder : optional event recorder (see :mod:`nonobtuse.frames`).
    simplify : remove Steiner points where the mesh stays nonobtuse; the mesh
        before that step is kept in ``Triangulation.assembled``.
    collapse : how, when ``simplify``: by :mod:`nonobtuse.triangulation.collapse`
        (the default), rounds that remove single Steiner points and pairs and
        replace pairs of adjacent ones by one new point whose fan is nonobtuse
        (CG:SHOP median 20.6 -> 6.8 triangles per vertex; the moved points are
        no longer the constructions' own), or, with ``collapse=False``, by
        :mod:`nonobtuse.triangulation.simplify` alone, which only removes
        points (about a quarter fewer triangles).

    Returns
    -------
    Triangulation

    Examples
    --------
    >>> import nonobtuse
    >>> mesh = nonobtuse.triangulate([(0, 0), (2, 0), (2, 1), (0, 1)])
    >>> bool(mesh.max_angle() <= np.pi / 2 + 1e-12)
    True
    >>> mesh.verify().valid
    True
    """
    from .region import as_region, regions_from_shapely

    try:
        import shapely

        multi = isinstance(region, shapely.MultiPolygon)
    except ImportError:  # pragma: no cover - shapely is a core dependency
        multi = False
    if multi:
        parts = [
            triangulate(r, recorder=recorder, simplify=simplify, collapse=collapse)
            for r in regions_from_shapely(region, points=points or ())
        ]
        return _merge(parts)
    reg = as_region(region, points=points)
    with _collector_relaxed():
        return _triangulate(reg, recorder, simplify, collapse)


#: allocations between two young-generation passes of the cyclic collector
YOUNG_THRESHOLD = 50_000


@contextmanager
def _collector_relaxed():
    """Python's cyclic garbage collector run less often for the duration (restored after).

    The stages build millions of small tuples and lists; at the default
    threshold (700 allocations) the collector's passes cost about a tenth of
    a 10^4-vertex run.  At :data:`YOUNG_THRESHOLD` the run takes 10 % less
    CPU with the same peak memory (switching the collector off saves 13 % but
    lets the stages' few cycles pile up: 17 % more memory).
    """
    was = gc.get_threshold()
    gc.set_threshold(YOUNG_THRESHOLD, *was[1:])
    try:
        yield
    finally:
        gc.set_threshold(*was)


def _triangulate(reg, recorder, simplify, collapse):
    """:func:`triangulate` of one validated :class:`~nonobtuse.Region`."""
    from .frames.events import StageStarted, detailed
    from .triangulation import halves

    # stages 1 and 2 make no reference cycles (the collector's passes over
    # their millions of objects freed nothing): it stays off until they end
    with cycle_free():
        packing = pack(reg, recorder=recorder)
        # a big packing is assembled and collapsed in halves, one per core; a
        # recorder of every event gets the whole assembly's too (the same mesh)
        cut = halves.cut_regions(packing) if simplify and collapse else None
        split = cut is not None
        whole = not split or detailed(recorder) is not None
        if whole:
            pts, tris, kinds, extra = assemble(packing, recorder=recorder)
        elif recorder is not None:
            recorder.emit(StageStarted("triangulation"))
    assembled = None
    if simplify:
        from .frames.events import MeshSimplified
        from .triangulation.simplify import simplify as remove_steiner_points

        assembled = (pts, tris, kinds) if whole else Assembled(packing)
        if recorder is not None:
            recorder.emit(StageStarted("simplification"))
        n_given = reg.n_vertices + len(reg.points)
        if split:
            pts, tris, kinds, extra, before = halves.assemble_and_collapse_in_halves(
                packing, n_given, cut
            )
        else:
            before = (len(pts), len(tris))
            protected = np.zeros(len(pts), bool)
            protected[:n_given] = True
            # collapse's rounds include every removal simplify makes: run on
            # the assembled mesh it ends smaller and sooner than after simplify
            # (CG:SHOP median 6.75 against 7.30 triangles per vertex, 18 % less CPU)
            simplified = halves.collapse_in_halves if collapse else remove_steiner_points
            pts, tris, kinds = simplified(pts, tris, kinds, protected)
        if recorder is not None:
            recorder.emit(MeshSimplified(before[0] - len(pts), before[1] - len(tris)))
    return Triangulation(pts, tris, kinds, packing, reg, extra, assembled=assembled)


def _merge(parts):
    offs = np.cumsum([0] + [p.n_points for p in parts])
    toffs = np.cumsum([0] + [p.n_triangles for p in parts])
    return Triangulation(
        np.vstack([p.points for p in parts]),
        np.vstack([p.triangles + o for p, o in zip(parts, offs, strict=False)]),
        np.concatenate([p.kinds for p in parts]),
        [p.packing for p in parts],
        [p.region for p in parts],
        np.vstack([p.centring_disks for p in parts]),
        tuple((int(o), int(t)) for o, t in zip(offs[:-1], toffs[:-1], strict=True)),
        assembled=_merge_assembled(parts),
    )


def _merge_assembled(parts):
    if all(p.assembled is None for p in parts):
        return None
    pre = [p.assembled or (p.points, p.triangles, p.kinds) for p in parts]
    offs = np.cumsum([0] + [len(a[0]) for a in pre])
    return (
        np.vstack([a[0] for a in pre]),
        np.vstack([a[1] + o for a, o in zip(pre, offs, strict=False)]),
        np.concatenate([a[2] for a in pre]),
    )


__all__ = ["pack", "triangulate"]
