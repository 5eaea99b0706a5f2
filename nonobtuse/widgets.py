"""An ipywidgets explorer of the algorithm's steps, for Jupyter and Voila.

:class:`Explorer` steps through a :class:`~nonobtuse.History` (paper
Section 3: corner disks, hole connection, subdivision; Section 4: the
triangulation of every augmented remainder region R+).  It shows one PNG in
an ``ipywidgets.Image`` (so it works without a browser, in tests, and in
Voila), counters in an ``ipywidgets.HTML`` and offers Play / step buttons, a
stage filter, a region chooser, built-in examples and a file upload.

Drawing is incremental where the algorithm allows it: disks and triangles
only ever grow (they are prefixes of the final arrays, see
:mod:`nonobtuse.frames.history`), so each construction's triangles are one
compound path whose prefix is taken per step, the sampled outline of every
remainder region is computed once, and the empty axes are rendered once and
restored (Agg blitting) before each step.  A step of a 1,000-vertex region
(tens of thousands of triangles) draws in a fraction of a second; the
colours are those of :mod:`nonobtuse.plotting`.  ``Explorer(..., fast=False)``
draws every step with :func:`nonobtuse.plotting.draw` instead (with its
legend; slower on big meshes).

ipywidgets, matplotlib and Pillow are imported when an Explorer is made; a
missing one raises an ImportError that says ``pip install "nonobtuse[viz]"``.
"""

from __future__ import annotations

import html
import io
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

_VIZ_HINT = 'pip install "nonobtuse[viz]"'

#: the stages of the paper, as the stage filter names them
STAGE_LABELS = {
    "corners": "corner disks (Sec. 3)",
    "holes": "hole connection (Sec. 3)",
    "subdivision": "subdivision (Sec. 3, Lemma 1)",
    "triangulation": "triangulation (Sec. 4)",
    "simplification": "simplification (fewer Steiner points)",
}
#: where the paper treats each case of a remainder region
CASE_LEMMAS = {
    "corner": "Section 4, Fig. 4: a vertex of P; right triangles from the disk centres",
    "three-sided straight": "Lemma 2: a safe Steiner point on P's boundary, four right triangles",
    "three-sided arcs": "Lemma 2: the incentre of R+ (six right triangles) or the contact "
    "triangle when the centres' triangle is nonobtuse",
    "four-sided centred": "Lemma 4: kites around the centre of the circle through R's vertices "
    "(Lemma 3), or the power fan of Lemma 5",
    "four-sided reflex": "Lemma 5: the power fan; if it fails, a centring disk C* (Lemmas 5-7)",
    "four-sided uncentred": "Lemmas 6 and 7: the power fan, or a centring disk C* splitting R "
    "into two centred pieces",
    "to split": "Section 3, Lemma 1: split by a disk tangent to three sides",
}
#: outline colour of the selected region, its disks and its triangles
SELECT = "#0a47c2"
#: accepted uploads (nonobtuse.io.read_region decides by the suffix)
UPLOAD_SUFFIXES = (".geojson", ".json", ".wkt", ".poly")
#: an event's triangles are outlined in red only up to this many
MAX_OUTLINED = 2000
#: the example dropdown's entry for a region that is not a built-in example
CUSTOM = ""


def _require():
    """Import ipywidgets, matplotlib and Pillow, or say how to install them."""
    try:
        import ipywidgets
        import matplotlib  # noqa: F401
        import PIL  # noqa: F401
    except ImportError as exc:
        raise ImportError(
            f"the explorer needs ipywidgets, matplotlib and Pillow ({exc.name} is missing): "
            f"{_VIZ_HINT}"
        ) from exc
    return ipywidgets


# --------------------------------------------------------------------------
# what happened to every remainder region
# --------------------------------------------------------------------------


@dataclass
class RegionTable:
    """The life of every remainder region of a history, read from its events.

    Region ids are creation numbers over the whole run (the ids of
    ``State.regions``).  Arrays are indexed by id: ``created`` and
    ``resolved`` are event indices (``resolved`` is where the region was split
    or triangulated, -1 if never), ``cases`` the case of Section 4 (or
    'to split'), ``constructions`` the construction that triangulated it (or
    ''), and ``tri_start``/``tri_stop`` its slice of the final triangles.
    """

    created: np.ndarray
    resolved: np.ndarray
    cases: list[str]
    constructions: list[str]
    tri_start: np.ndarray
    tri_stop: np.ndarray
    objects: dict[int, Any] = field(default_factory=dict)

    @classmethod
    def from_history(cls, history) -> RegionTable:
        from .frames.events import (
            RegionClassified,
            RegionClosed,
            RegionCreated,
            RegionTriangulated,
            StageStarted,
        )

        created: list[int] = []
        resolved: list[int] = []
        cases: list[str] = []
        constructions: list[str] = []
        starts: list[int] = []
        stops: list[int] = []
        id_off = 0
        by_index: dict[int, int] = {}
        n_tris = 0
        for i, e in enumerate(history.events):
            if isinstance(e, StageStarted) and e.stage == "corners":
                # each component of a MultiPolygon numbers its regions from 0
                id_off = len(created)
                by_index = {}
            elif isinstance(e, RegionCreated):
                created.append(i)
                resolved.append(-1)
                cases.append("to split")
                constructions.append("")
                starts.append(0)
                stops.append(0)
            elif isinstance(e, RegionClosed):
                resolved[e.id + id_off] = i
            elif isinstance(e, RegionClassified):
                gid = e.id + id_off
                by_index[e.region] = gid
                cases[gid] = e.case
            elif isinstance(e, RegionTriangulated):
                gid = by_index[e.region]
                resolved[gid] = i
                constructions[gid] = e.construction
                starts[gid] = n_tris
                n_tris += len(e.triangles)
                stops[gid] = n_tris
        return cls(
            np.asarray(created, np.int64),
            np.asarray(resolved, np.int64),
            cases,
            constructions,
            np.asarray(starts, np.int64),
            np.asarray(stops, np.int64),
        )

    def __len__(self) -> int:
        return len(self.created)

    def region(self, history, rid: int):
        """The RemainderRegion with id ``rid`` (from its creation event's state)."""
        if rid not in self.objects:
            self.objects[rid] = history[int(self.created[rid])].focus_region
        return self.objects[rid]

    def label(self, rid: int) -> str:
        case = self.cases[rid]
        return f"{rid}: {'split' if case == 'to split' else case}"


# --------------------------------------------------------------------------
# drawing
# --------------------------------------------------------------------------


def _compound(polys_or_array, lengths=None):
    """One matplotlib Path holding many closed polygons (fast to fill in Agg).

    Either an (m, k, 2) array of m polygons with k corners, or a concatenated
    (N, 2) vertex array with the ``lengths`` of its polygons.
    """
    from matplotlib.path import Path

    if lengths is None:
        v = np.asarray(polys_or_array, float)
        m, k = v.shape[:2]
        verts = np.concatenate([v, v[:, :1]], axis=1).reshape(-1, 2)
        codes = np.full((m, k + 1), Path.LINETO, np.uint8)
        codes[:, 0] = Path.MOVETO
        codes[:, -1] = Path.CLOSEPOLY
        return Path(verts, codes.ravel())
    lengths = np.asarray(lengths, np.int64)
    v = np.asarray(polys_or_array, float)
    # repeat each polygon's first vertex as its closing vertex
    first = np.cumsum(lengths) - lengths
    closed_len = lengths + 1
    out_first = np.cumsum(closed_len) - closed_len
    verts = np.empty((len(v) + len(lengths), 2))
    mask = np.ones(len(verts), bool)
    mask[out_first + lengths] = False
    verts[mask] = v
    verts[out_first + lengths] = v[first]
    codes = np.full(len(verts), Path.LINETO, np.uint8)
    codes[out_first] = Path.MOVETO
    codes[out_first + lengths] = Path.CLOSEPOLY
    return Path(verts, codes)


def _empty_path():
    from matplotlib.path import Path

    return Path(np.zeros((0, 2)))


class _TriangleLayer:
    """One mesh's triangles, drawn as prefixes: the first m triangles for any m.

    Triangles only ever grow, so a raster holding the empty axes and the first
    k triangles (k <= m, the largest kept) is restored and only triangles
    k .. m - 1 are drawn; a raster is kept every ``spacing`` triangles (at most
    about 17 of them).  Each construction's triangles form one compound path,
    cheap to cut and fast to fill.
    """

    def __init__(self, points, triangles, kinds):
        from .plotting.draw import CONSTRUCTION_COLOURS, _colour_list

        kinds = np.asarray(kinds, dtype=object)
        m = len(triangles)
        verts = points[triangles] if m else np.zeros((0, 3, 2))
        self.groups = []
        for name, colour in _colour_list(kinds.tolist(), CONSTRUCTION_COLOURS).items():
            idx = np.flatnonzero(kinds == name)
            path = _compound(verts[idx])
            self.groups.append((idx, path.vertices, path.codes, colour))
        self.linewidth = 0.4 if m < 2000 else (0.2 if m < 20000 else 0.1)
        self.spacing = max(500, m // 16)
        self.rasters: dict[int, Any] = {}

    def artist(self, stop, start=0):
        """Triangles ``start .. stop - 1``, one path per construction (None if none)."""
        from matplotlib.collections import PathCollection
        from matplotlib.path import Path

        paths, faces = [], []
        for idx, verts, codes, colour in self.groups:
            a, b = (int(c) for c in np.searchsorted(idx, [start, stop]))
            if b > a:
                paths.append(Path(verts[4 * a : 4 * b], codes[4 * a : 4 * b]))
                faces.append(colour)
        if not paths:
            return None
        return PathCollection(
            paths, facecolors=faces, edgecolors="#333333", linewidths=self.linewidth, zorder=2
        )

    def restore(self, renderer, m):
        """Put the empty axes and the first ``m`` triangles into the renderer's canvas."""
        canvas, ax = renderer.canvas, renderer.ax
        rasters = self.rasters
        k = max((j for j in rasters if j <= m), default=0)
        canvas.restore_region(rasters.get(k, renderer._empty))
        # draw up to the last checkpoint at or below m first, so rasters stay evenly spaced
        base = (m // self.spacing) * self.spacing
        for lo, hi in ((k, base), (max(k, base), m)):
            if hi <= lo:
                continue
            art = self.artist(hi, start=lo)
            if art is not None:
                ax.add_collection(art, autolim=False)
                ax.draw_artist(art)
                art.remove()
            if hi == base and base not in rasters:
                rasters[base] = canvas.copy_from_bbox(renderer.figure.bbox)


class StepRenderer:
    """Renders states of one history to PNG bytes, incrementally (see module docstring).

    Parameters
    ----------
    history : the :class:`~nonobtuse.History` to draw.
    width : image width in pixels; the height follows the region's shape.
    fast : blit prebuilt compound paths (True) or call
        :func:`nonobtuse.plotting.draw` for every step (False).
    """

    def __init__(self, history, *, width: int = 640, dpi: int = 96, fast: bool = True):
        import matplotlib.colors as mcolors
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import LineCollection
        from matplotlib.figure import Figure

        from .plotting.draw import DISK_COLOURS, _colour_list

        self.history = history
        self.fast = fast
        tri = history.triangulation
        inputs = history.region if isinstance(history.region, list) else [history.region]
        self.inputs = inputs
        lo = np.min([np.asarray(r.outer, float).min(axis=0) for r in inputs], axis=0)
        hi = np.max([np.asarray(r.outer, float).max(axis=0) for r in inputs], axis=0)
        span = np.maximum(hi - lo, 1e-300)
        pad = 0.03 * float(span.max())
        self.limits = (lo - pad, hi + pad)
        w_in = width / dpi
        aspect = float((span[1] + 2 * pad) / (span[0] + 2 * pad))
        h_in = float(np.clip(w_in * aspect, 0.4 * w_in, 1.4 * w_in)) + 0.25
        self.figure = Figure(figsize=(w_in, h_in), dpi=dpi, facecolor="white")
        self.canvas = FigureCanvasAgg(self.figure)
        top = 1.0 - 0.25 / h_in
        self.ax = self.figure.add_axes((0.005, 0.005, 0.99, top - 0.01))
        self._reset_axes()

        # static: the region's rings and point holes, drawn on top of everything
        from .plotting.draw import region_outline

        rings, pts = region_outline(inputs)
        self._outline = LineCollection(rings, colors="k", linewidths=1.2, zorder=4)
        if fast:
            # animated: skipped by canvas.draw(), so the cached background is the empty axes
            self._outline.set_animated(True)
            self.ax.add_collection(self._outline, autolim=False)
        self._point_holes = np.vstack(pts) if pts else np.zeros((0, 2))

        # triangles: the mesh the events build (stage 2 as assembled), and the final
        # mesh if a later step changed it; each drawn as prefixes (see _TriangleLayer)
        meshes = []
        assembled = getattr(tri, "assembled", None)
        if assembled is not None:
            meshes.append(tuple(assembled[:3]))
        meshes.append((tri.points, tri.triangles, tri.kinds))
        self._meshes = meshes
        self._layers: dict[int, _TriangleLayer] = {}

        # disks: colours of every disk of the run, prefixes per step
        disk_colours = _colour_list(list(history.disk_kinds), DISK_COLOURS)
        self._disk_rgba = (
            mcolors.to_rgba_array([disk_colours[k] for k in history.disk_kinds])
            if len(history.disks)
            else np.zeros((0, 4))
        )
        self._region_polys: dict[int, np.ndarray] = {}
        self._empty = None  # raster of the empty axes

    def _reset_axes(self):
        ax = self.ax
        lo, hi = self.limits
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal", adjustable="box")
        ax.set_axis_off()

    # -- pieces ----------------------------------------------------------------
    def region_polygons(self, regions) -> list[np.ndarray]:
        """Sampled outlines of RemainderRegions (cached by id; new ones in one call)."""
        from .plotting.draw import sample_arc_polygons

        missing = [r for r in regions if r.id not in self._region_polys]
        if missing:
            polys = sample_arc_polygons(missing, self.history.disks)
            for r, p in zip(missing, polys, strict=True):
                self._region_polys[r.id] = p
        return [self._region_polys[r.id] for r in regions]

    def _regions_artist(self, state):
        from matplotlib.collections import PathCollection

        from .plotting.draw import CASE_COLOURS, _colour_list

        ids = sorted(state.regions)
        if not ids:
            return None
        polys = self.region_polygons([state.regions[k] for k in ids])
        cases = [state.cases[k] for k in ids]
        colours = _colour_list(cases, CASE_COLOURS)
        paths, faces = [], []
        case_arr = np.asarray(cases, dtype=object)
        for case, colour in colours.items():
            sel = np.flatnonzero(case_arr == case)
            group = [polys[j] for j in sel if len(polys[j])]
            if not group:
                continue
            lengths = [len(p) for p in group]
            paths.append(_compound(np.vstack(group), lengths))
            faces.append(colour)
        return PathCollection(
            paths, facecolors=faces, edgecolors="#555555", linewidths=0.4, alpha=0.85, zorder=1
        )

    def layer(self, state) -> _TriangleLayer:
        """The triangle layer whose mesh ``state.triangles`` is a prefix of."""
        tris = state.triangles
        found = [
            k
            for k, mesh in enumerate(self._meshes)
            if len(tris) <= len(mesh[1])
            and (len(tris) == 0 or tris is mesh[1] or np.may_share_memory(tris, mesh[1]))
        ]
        if not found:
            # not a prefix of a known mesh: a layer of its own, not kept
            return _TriangleLayer(state.points, tris, state.kinds)
        k = found[0]
        if k not in self._layers:
            self._layers[k] = _TriangleLayer(*self._meshes[k])
        return self._layers[k]

    @property
    def event_layer(self) -> _TriangleLayer:
        """The layer of the mesh the events build (RegionTable's triangle slices)."""
        if 0 not in self._layers:
            self._layers[0] = _TriangleLayer(*self._meshes[0])
        return self._layers[0]

    def _disks_artist(self, k, alpha, edge=None, lw=0.6, indices=None):
        from matplotlib.collections import EllipseCollection

        d = self.history.disks[:k] if indices is None else self.history.disks[indices]
        if not len(d):
            return None
        rgba = self._disk_rgba[:k] if indices is None else self._disk_rgba[indices]
        face = "none" if edge is not None else rgba
        return EllipseCollection(
            2 * d[:, 2],
            2 * d[:, 2],
            np.zeros(len(d)),
            units="xy",
            offsets=d[:, :2],
            offset_transform=self.ax.transData,
            facecolors=face,
            edgecolors=rgba if edge is None else edge,
            linewidths=lw,
            alpha=alpha,
            zorder=3,
        )

    def _focus_overlays(self, state):
        """Red outlines: what the latest event did (as plotting.draw's highlight)."""
        from matplotlib.collections import PathCollection
        from matplotlib.patches import Circle, PathPatch

        from .plotting.draw import HIGHLIGHT

        out = []
        if state.focus_disk >= 0:
            x, y, r = state.disks[state.focus_disk]
            out.append(Circle((x, y), r, fill=False, ec=HIGHLIGHT, lw=2.0, zorder=6))
        if state.focus_region is not None:
            poly = self.region_polygons([state.focus_region])[0]
            if len(poly):
                out.append(
                    PathPatch(
                        _compound(poly, [len(poly)]), fc="none", ec=HIGHLIGHT, lw=2.0, zorder=6
                    )
                )
        ft = state.focus_triangles
        # an event that changed the whole mesh (a simplification) is not outlined triangle by
        # triangle: it would hide the mesh and cost seconds to stroke
        if 0 < ft.stop - ft.start <= MAX_OUTLINED:
            verts = state.points[state.triangles[ft]]
            out.append(
                PathCollection(
                    [_compound(verts)],
                    facecolors="none",
                    edgecolors=HIGHLIGHT,
                    linewidths=1.2,
                    zorder=6,
                )
            )
        return out

    def _selection_overlays(self, state, selected, table):
        """Blue: the selected region's outline, its disks and its triangles so far."""
        from matplotlib.collections import PathCollection
        from matplotlib.patches import PathPatch

        out = []
        if selected is not None and selected >= 0 and table.created[selected] <= state.index:
            region = table.region(self.history, selected)
            disks = sorted({s.disk for s in region.sides if s.disk is not None})
            if disks:
                out.append(self._disks_artist(0, 1.0, edge=SELECT, lw=1.8, indices=disks))
            a, b = int(table.tri_start[selected]), int(table.tri_stop[selected])
            b = min(b, len(state.triangles))
            # the table indexes the mesh the events build: not the final one if it was changed
            if b > a and self.layer(state) is self.event_layer:
                out.append(
                    PathCollection(
                        [_compound(state.points[state.triangles[a:b]])],
                        facecolors=[(0.04, 0.28, 0.76, 0.35)],
                        edgecolors=SELECT,
                        linewidths=1.0,
                        zorder=7,
                    )
                )
            poly = self.region_polygons([region])[0]
            if len(poly):
                out.append(
                    PathPatch(
                        _compound(poly, [len(poly)]),
                        fc="none",
                        ec=SELECT,
                        lw=2.5,
                        ls="--",
                        zorder=7,
                    )
                )
        return out

    def _caption(self, state):
        c = state.counters
        angle = (
            ""
            if math.isnan(c["max_angle"])
            else (f"   largest angle {math.degrees(c['max_angle']):.4f}\u00b0")
        )
        return (
            f"step {state.index} / {len(self.history) - 1}   {state.stage}   "
            f"{len(state.disks)} disks   {c['triangles']} triangles{angle}"
        )

    # -- rendering -------------------------------------------------------------
    def render(self, state, selected: int | None = None, table: RegionTable | None = None) -> bytes:
        """PNG bytes of ``state``, with region ``selected`` (an id) outlined in blue."""
        if table is None:
            table = RegionTable.from_history(self.history)
        if self.fast:
            self._render_fast(state, selected, table)
        else:
            self._render_full(state, selected, table)
        return self._png()

    def _render_fast(self, state, selected, table):
        from matplotlib.collections import Collection

        ax, fig = self.ax, self.figure
        m = len(state.triangles)
        self._restore_triangles(state)
        # regions after triangles: open regions and triangulated R+ have disjoint interiors
        artists = [
            self._regions_artist(state),
            self._disks_artist(len(state.disks), 0.25 if m else 0.45),
            self._outline,
        ]
        artists += self._focus_overlays(state)
        artists += self._selection_overlays(state, selected, table)
        for a in artists:
            if a is None:
                continue
            if a is not self._outline:
                if isinstance(a, Collection):
                    ax.add_collection(a, autolim=False)
                else:
                    ax.add_patch(a)
            ax.draw_artist(a)
        if len(self._point_holes):
            (marks,) = ax.plot(
                self._point_holes[:, 0],
                self._point_holes[:, 1],
                "k+",
                ms=6,
                zorder=5,
                scalex=False,
                scaley=False,
            )
            ax.draw_artist(marks)
            marks.remove()
        text = self._add_caption(state)
        fig.draw_artist(text)
        text.remove()
        for a in artists:
            if a is not None and a is not self._outline:
                a.remove()

    def _restore_triangles(self, state):
        """Put the empty axes and the state's triangles into the canvas."""
        canvas = self.canvas
        if self._empty is None:
            canvas.draw()
            self._empty = canvas.copy_from_bbox(self.figure.bbox)
        self.layer(state).restore(self, len(state.triangles))

    def _render_full(self, state, selected, table):
        from matplotlib.collections import Collection

        from .plotting import draw

        ax = self.ax
        ax.clear()
        draw(state, ax, legend=False, title=False)
        self._reset_axes()
        for a in self._selection_overlays(state, selected, table):
            if isinstance(a, Collection):
                ax.add_collection(a, autolim=False)
            else:
                ax.add_patch(a)
        for t in list(self.figure.texts):
            t.remove()
        self._add_caption(state)
        self.canvas.draw()

    def _add_caption(self, state):
        """The state's caption at the figure's top left (both render paths)."""
        return self.figure.text(
            0.01,
            1.0 - 0.02,
            self._caption(state),
            ha="left",
            va="top",
            fontsize=8,
            family="monospace",
        )

    def _png(self) -> bytes:
        from PIL import Image

        rgba = np.asarray(self.canvas.buffer_rgba())
        buf = io.BytesIO()
        Image.fromarray(np.ascontiguousarray(rgba[..., :3])).save(
            buf, format="png", compress_level=3
        )
        return buf.getvalue()


# --------------------------------------------------------------------------
# the explorer
# --------------------------------------------------------------------------


def _swatch(colour: str) -> str:
    return (
        f'<span style="display:inline-block;width:0.9em;height:0.9em;background:{colour};'
        f'border:1px solid #555;margin-right:0.3em;vertical-align:middle"></span>'
    )


class Explorer:
    """Step through the algorithm with widgets: Play, step, stage, region, example, upload.

    Parameters
    ----------
    history_or_region : a :class:`~nonobtuse.History`, or anything
        :func:`nonobtuse.steps` accepts (a Region, a shapely polygon, a ring);
        None to start on the built-in ``example``.
    example : name of a built-in example (:func:`nonobtuse.examples.names`).
    width : image width in pixels.
    fast : incremental drawing (True) or :func:`nonobtuse.plotting.draw` per step.

    Attributes
    ----------
    history : the History shown.
    slider : ``IntSlider`` over the event indices; ``play`` (``Play``) is linked to it.
    prev_button, next_button : step back and forward.
    stage : ``Dropdown`` of the stages; choosing one jumps to its first step
        (it follows the slider).
    region_select : ``Dropdown`` of region ids (-1: none); choosing one jumps
        to the step that split or triangulated it and outlines it, its disks
        and its triangles in blue, with its case and lemma in the counters.
    example : ``Dropdown`` of built-in examples (rebuilds the history).
    upload : ``FileUpload`` of a GeoJSON, WKT or .poly region (rebuilds it).
    counters : ``HTML``: step, disks by kind, regions by case, triangles,
        largest angle so far, the selected region.
    image : ``Image`` holding the PNG of the current step.
    message : ``HTML`` for errors (an invalid upload) and notes.
    widget : the top-level box to display.
    state : the current :class:`~nonobtuse.frames.history.State`.

    Examples
    --------
    >>> from nonobtuse.widgets import Explorer
    >>> ex = Explorer(example="square")
    >>> ex.slider.value = ex.history.stage_starts["triangulation"]
    >>> ex.state.stage
    'triangulation'
    """

    def __init__(
        self, history_or_region=None, *, example: str = "fig11", width: int = 640, fast: bool = True
    ):
        widgets = _require()
        from . import examples

        self._w = widgets
        self._width = width
        self._fast = fast
        self._syncing = False
        self._shown: tuple | None = None
        self.render_seconds = 0.0
        names = examples.names()

        self.example = widgets.Dropdown(
            options=names, description="example", layout=widgets.Layout(width="220px")
        )
        self.upload = widgets.FileUpload(
            accept=",".join(UPLOAD_SUFFIXES), multiple=False, description="upload region"
        )
        self.play = widgets.Play(
            value=0, min=0, max=1, step=1, interval=120, description="play", show_repeat=False
        )
        self.prev_button = widgets.Button(
            description="\u25c0 step", tooltip="previous step", layout=widgets.Layout(width="80px")
        )
        self.next_button = widgets.Button(
            description="step \u25b6", tooltip="next step", layout=widgets.Layout(width="80px")
        )
        self.slider = widgets.IntSlider(
            value=0,
            min=0,
            max=1,
            description="step",
            continuous_update=True,
            layout=widgets.Layout(width="420px"),
        )
        self.stage = widgets.Dropdown(
            options=[], description="stage", layout=widgets.Layout(width="330px")
        )
        self.region_select = widgets.Dropdown(
            options=[("none", -1)],
            value=-1,
            description="region",
            layout=widgets.Layout(width="330px"),
        )
        self.counters = widgets.HTML()
        self.image = widgets.Image(format="png")
        self.message = widgets.HTML()
        self._link = widgets.link((self.play, "value"), (self.slider, "value"))

        self.widget = widgets.VBox(
            [
                widgets.HBox([self.example, self.upload]),
                widgets.HBox([self.play, self.prev_button, self.next_button, self.slider]),
                widgets.HBox([self.stage, self.region_select]),
                widgets.HBox([self.image, self.counters]),
                self.message,
            ]
        )

        self.slider.observe(self._on_step, names="value")
        self.stage.observe(self._on_stage, names="value")
        self.region_select.observe(self._on_region, names="value")
        self.example.observe(self._on_example, names="value")
        self.upload.observe(self._on_upload, names="value")
        self.prev_button.on_click(lambda _: self.step(-1))
        self.next_button.on_click(lambda _: self.step(+1))

        if history_or_region is None:
            self._syncing = True
            self.example.value = example
            self._syncing = False
            self.load(examples.get(example), name=example)
        else:
            self.load(history_or_region, name=None)

    # -- loading ---------------------------------------------------------------
    def load(self, history_or_region, name: str | None = None) -> None:
        """Show a new History (or run :func:`nonobtuse.steps` on a region) from step 0.

        ``name`` is the built-in example's name, or None for another region.
        """
        from .frames.history import History, steps

        history = (
            history_or_region
            if isinstance(history_or_region, History)
            else steps(history_or_region)
        )
        self.history = history
        self.regions = RegionTable.from_history(history)
        self.renderer = StepRenderer(history, width=self._width, fast=self._fast)
        self._shown = None
        n = len(history)
        self._syncing = True
        try:
            if name is None:
                from . import examples

                opts = [("(your region)", CUSTOM)] + [(k, k) for k in examples.names()]
                self.example.options = opts
                self.example.value = CUSTOM
            elif CUSTOM in [o[1] if isinstance(o, tuple) else o for o in self.example.options]:
                from . import examples

                self.example.options = examples.names()
                self.example.value = name
            self.stage.options = [(STAGE_LABELS.get(s, s), s) for s in history.stage_starts]
            self.stage.value = history[0].stage
            self.region_select.options = [("none", -1)] + [
                (self.regions.label(r), r) for r in range(len(self.regions))
            ]
            self.region_select.value = -1
            self.slider.value = 0
            self.play.value = 0
            self.slider.max = max(n - 1, 0)
            self.play.max = max(n - 1, 0)
            # about 20 seconds to play any history through
            self.play.step = max(1, n // 160)
        finally:
            self._syncing = False
        self.message.value = ""
        self.redraw()

    # -- navigation ------------------------------------------------------------
    @property
    def state(self):
        """The State shown (``history[slider.value]``)."""
        return self.history[self.slider.value]

    @property
    def selected(self) -> int:
        """The selected region id, or -1."""
        return int(self.region_select.value)

    def step(self, delta: int) -> None:
        """Move the slider by ``delta`` steps (clamped)."""
        self.slider.value = int(np.clip(self.slider.value + delta, 0, self.slider.max))

    def go(self, index: int) -> None:
        """Show step ``index`` (negative counts from the end)."""
        n = len(self.history)
        self.slider.value = int(index) % n if n else 0

    def _on_step(self, change):
        if self._syncing:
            return
        stage = self.history[self.slider.value].stage
        if self.stage.value != stage:
            self._syncing = True
            try:
                self.stage.value = stage
            finally:
                self._syncing = False
        self.redraw()

    def _on_stage(self, change):
        if self._syncing or change["new"] is None:
            return
        start = self.history.stage_starts[change["new"]]
        if self.history[self.slider.value].stage != change["new"]:
            self.slider.value = start

    def _on_region(self, change):
        if self._syncing:
            return
        rid = int(change["new"])
        if rid >= 0:
            t = self.regions
            target = int(t.resolved[rid]) if t.resolved[rid] >= 0 else int(t.created[rid])
            if self.slider.value != target:
                self.slider.value = target  # redraws
                return
        self.redraw()

    def _on_example(self, change):
        if self._syncing or not change["new"]:
            return
        from . import examples

        self.message.value = f"computing the steps of {html.escape(change['new'])} \u2026"
        self.load(examples.get(change["new"]), name=change["new"])

    def _on_upload(self, change):
        files = change["new"]
        if not files:
            return
        item = files[0] if isinstance(files, list | tuple) else next(iter(files.values()))
        name = item.get("name") or item.get("metadata", {}).get("name", "region")
        try:
            self.load_file(name, bytes(item["content"]))
        except Exception as exc:  # noqa: BLE001 - shown to the user, not swallowed silently
            self.message.value = (
                f'<span style="color:#b00">could not use {html.escape(name)}: '
                f"{html.escape(str(exc))}</span>"
            )
        finally:
            # cleared, so that choosing the same file again is a change
            self.upload.value = ()

    def load_file(self, name: str, content: bytes) -> None:
        """Read a region file's bytes (GeoJSON, WKT, .poly) and show its steps."""
        from .io import read_region

        suffix = Path(name).suffix.lower()
        if suffix not in UPLOAD_SUFFIXES:
            raise ValueError(f"expected one of {', '.join(UPLOAD_SUFFIXES)}, not {suffix!r}")
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / Path(name).name
            path.write_bytes(content)
            region = read_region(path)
        self.load(region, name=None)
        self.message.value = f"{html.escape(name)}: {region!r}"

    # -- drawing ---------------------------------------------------------------
    def redraw(self, force: bool = False) -> None:
        """Render the current step into ``image`` and ``counters`` (only if it changed)."""
        import time

        key = (id(self.history), int(self.slider.value), self.selected)
        if key == self._shown and not force:
            return
        state = self.state
        t0 = time.perf_counter()
        png = self.renderer.render(state, self.selected, self.regions)
        self.render_seconds = time.perf_counter() - t0
        self.image.value = png
        self.counters.value = self._counters_html(state)
        self._shown = key

    def _counters_html(self, state) -> str:
        from .plotting.draw import CASE_COLOURS, DISK_COLOURS

        c = state.counters
        esc = html.escape
        rows = [
            f"<b>step {state.index}</b> of {len(self.history) - 1}: {esc(state.describe())}",
            f"stage: <b>{esc(STAGE_LABELS.get(state.stage, state.stage))}</b>",
            "<b>disks</b> (" + str(len(state.disks)) + ")",
        ]
        for kind, count in c["disks"].items():
            rows.append(
                f"&nbsp;&nbsp;{_swatch(DISK_COLOURS.get(kind, '#ccc'))}{esc(kind)}: {count}"
            )
        rows.append(f"<b>regions</b>: {c['open_regions']} open; classified so far:")
        for case, count in c["regions"].items():
            rows.append(
                f"&nbsp;&nbsp;{_swatch(CASE_COLOURS.get(case, '#ccc'))}{esc(case)}: {count}"
            )
        angle = (
            "\u2013"
            if math.isnan(c["max_angle"])
            else (
                f"{math.degrees(c['max_angle']):.6f}\u00b0"
                + (" (\u2264 90\u00b0)" if c["max_angle"] <= math.pi / 2 + 1e-12 else " (obtuse!)")
            )
        )
        rows.append(f"<b>triangles</b>: {c['triangles']} &nbsp; <b>points</b>: {c['points']}")
        rows.append(f"<b>largest angle so far</b>: {angle}")
        rid = self.selected
        if rid >= 0:
            t = self.regions
            case = t.cases[rid]
            region = t.region(self.history, rid)
            rows.append(
                f'<hr style="margin:4px 0"><b style="color:{SELECT}">region {rid}</b>: '
                f"{esc(case)}, {region.n_sides} sides"
            )
            rows.append(f"<i>{esc(CASE_LEMMAS.get(case, ''))}</i>")
            rows.append(f"created at step {int(t.created[rid])}")
            if t.resolved[rid] >= 0:
                if t.constructions[rid]:
                    n = int(t.tri_stop[rid] - t.tri_start[rid])
                    rows.append(
                        f"triangulated at step {int(t.resolved[rid])}: {n} triangles "
                        f"({esc(t.constructions[rid])})"
                    )
                else:
                    rows.append(f"split at step {int(t.resolved[rid])}")
        return (
            '<div style="font-family:sans-serif;font-size:12px;line-height:1.45;'
            'padding-left:8px;min-width:260px">' + "<br>".join(rows) + "</div>"
        )

    # -- display ---------------------------------------------------------------
    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def __repr__(self) -> str:
        return f"Explorer({self.history!r}, step {self.slider.value})"


__all__ = ["CASE_LEMMAS", "STAGE_LABELS", "Explorer", "RegionTable", "StepRenderer"]
