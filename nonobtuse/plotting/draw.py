"""matplotlib drawings of packings, meshes and steps of the algorithm.

One collection per kind of thing (an ``EllipseCollection`` for all disks, a
``PolyCollection`` for all triangles and one for all remainder regions), so a
mesh of 10**5 triangles draws in a second or two.  Arcs of the remainder
regions (paper Section 3) are sampled clockwise around their disks, with the
number of samples proportional to the arc's sweep and without repeating an
arc's end point (the next side starts there).
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

_VIZ_HINT = 'pip install "nonobtuse[viz]"'

#: fill colours of the disks by kind (DiskPlaced.kind)
DISK_COLOURS = {
    "corner": "#4c72b0",
    "reflex": "#dd8452",
    "point": "#8172b3",
    "bridge": "#55a868",
    "split": "#937860",
    "centring": "#c44e52",
}
#: fill colours of open remainder regions by case of Section 4
CASE_COLOURS = {
    "corner": "#a1c9f4",
    "three-sided straight": "#8de5a1",
    "three-sided arcs": "#d0bbff",
    "four-sided centred": "#fffea3",
    "four-sided reflex": "#ff9f9b",
    "four-sided uncentred": "#ffb482",
    "to split": "#cfcfcf",
}
#: fill colours of triangles by the construction that made them
CONSTRUCTION_COLOURS = {
    "corner": "#a1c9f4",
    "three-sided straight": "#8de5a1",
    "three-arc contact": "#d0bbff",
    "three-arc incentre": "#b9a0e8",
    "four-sided power fan": "#fffea3",
    "four-sided kites": "#ffd27f",
    "four-sided centring disk": "#ff9f9b",
    "simplified": "#b9f2f0",
}
_SPARE_COLOURS = ("#debb9b", "#fab0e4", "#b9f2f0", "#cfcfcf", "#e6e6a8", "#c2d6a4")
#: bins of the largest angle of a triangle, in degrees, for color_by="angle"
ANGLE_BINS = (
    ("< 70\u00b0", "#2c7bb6"),
    ("70\u201380\u00b0", "#abd9e9"),
    ("80\u201390\u00b0", "#ffffbf"),
    ("right (90\u00b0)", "#fdae61"),
    ("obtuse (> 90\u00b0)", "#d7191c"),
)
#: an angle within this many degrees of 90 counts as right in the drawing
RIGHT_SLACK_DEG = 1e-7
HIGHLIGHT = "#e8000b"


def _mpl():
    try:
        import matplotlib
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(f"drawing needs matplotlib: {_VIZ_HINT}") from exc
    return matplotlib


# --------------------------------------------------------------------------
# geometry to draw
# --------------------------------------------------------------------------


def sample_arc_polygons(regions, disks, per_turn: int = 96) -> list[np.ndarray]:
    """Sample remainder regions (arc polygons) as polygons, one (k, 2) array each.

    Each straight side contributes its start point; each arc its start point
    and further points clockwise around its disk, ``per_turn`` per full turn
    (at least two per arc), never its end point, which is the next side's
    start.  Vectorised over all sides of all regions.

    Parameters
    ----------
    regions : sequence of RemainderRegion (or of side tuples).
    disks : (K, 3) disks the sides' ``disk`` indices refer to.
    """
    side_lists = [getattr(r, "sides", r) for r in regions]
    counts = np.fromiter((len(s) for s in side_lists), np.int64, len(side_lists))
    sides = [s for ss in side_lists for s in ss]
    m = len(sides)
    if m == 0:
        return [np.zeros((0, 2)) for _ in side_lists]
    disks = np.asarray(disks, float).reshape(-1, 3)
    start = np.array([s.start for s in sides], float).reshape(m, 2)
    dk = np.fromiter((-1 if s.disk is None else s.disk for s in sides), np.int64, m)
    sweep = np.fromiter((s.sweep for s in sides), float, m)
    arc = dk >= 0
    centre = np.zeros((m, 2))
    radius = np.zeros(m)
    centre[arc] = disks[dk[arc], :2]
    radius[arc] = disks[dk[arc], 2]
    a0 = np.arctan2(start[:, 1] - centre[:, 1], start[:, 0] - centre[:, 0])
    n = np.where(arc, np.maximum(2, np.ceil(sweep / (2 * math.pi) * per_turn)), 1).astype(np.int64)
    owner = np.repeat(np.arange(m), n)
    first = np.cumsum(n) - n
    j = np.arange(owner.size) - first[owner]
    ang = a0[owner] - sweep[owner] * (j / n[owner])
    pts = centre[owner] + radius[owner, None] * np.column_stack((np.cos(ang), np.sin(ang)))
    pts[j == 0] = start  # the exact tangency points
    per_region = np.add.reduceat(n, np.cumsum(counts) - counts) if m else n
    per_region = np.where(counts > 0, per_region, 0)
    return np.split(pts, np.cumsum(per_region)[:-1])


class _Scene:
    """What to draw, gathered from a State, a Triangulation, a Packing or a History."""

    def __init__(self, obj):
        from ..frames.history import History, State

        if isinstance(obj, History):
            obj = obj[-1]
        self.title = ""
        self.focus_disk = -1
        self.focus_region = None
        self.focus_triangles = slice(0, 0)
        self.regions: list = []
        self.cases: list[str] = []
        self.region_disks = np.zeros((0, 3))
        self.points = np.zeros((0, 2))
        self.triangles = np.zeros((0, 3), np.int64)
        self.kinds = np.zeros(0, dtype=object)
        if isinstance(obj, State):
            self.inputs = obj.region if isinstance(obj.region, list) else [obj.region]
            self.disks, self.disk_kinds = obj.disks, obj.disk_kinds
            ids = sorted(obj.regions)
            self.regions = [obj.regions[k] for k in ids]
            self.cases = [obj.cases[k] for k in ids]
            self.region_disks = obj.disks
            self.points, self.triangles, self.kinds = obj.points, obj.triangles, obj.kinds
            self.focus_disk = obj.focus_disk
            self.focus_region = obj.focus_region
            self.focus_triangles = obj.focus_triangles
            c = obj.counters
            angle = (
                ""
                if math.isnan(c["max_angle"])
                else (f", largest angle {math.degrees(c['max_angle']):.6f}\u00b0")
            )
            self.title = (
                f"step {obj.index}: {obj.describe()}\n"
                f"{obj.stage}: {len(obj.disks)} disks, {c['open_regions']} open regions, "
                f"{c['triangles']} triangles{angle}"
            )
        elif hasattr(obj, "triangles") and hasattr(obj, "packing"):
            packings = obj.packing if isinstance(obj.packing, list) else [obj.packing]
            self.inputs = obj.region if isinstance(obj.region, list) else [obj.region]
            cd = np.asarray(obj.centring_disks, float).reshape(-1, 3)
            self.disks = np.vstack([p.disks for p in packings] + [cd])
            self.disk_kinds = np.concatenate(
                [np.asarray(p.disk_kinds, dtype=object) for p in packings]
                + [np.full(len(cd), "centring", dtype=object)]
            )
            self.points, self.triangles, self.kinds = obj.points, obj.triangles, obj.kinds
            deg = math.degrees(obj.max_angle()) if len(obj.triangles) else float("nan")
            self.title = (
                f"{len(obj.triangles)} triangles, {len(obj.points)} points, "
                f"largest angle {deg:.6f}\u00b0"
            )
        elif hasattr(obj, "disks") and hasattr(obj, "regions"):
            from ..triangulation.assemble import classify

            self.inputs = [obj.region]
            self.disks, self.disk_kinds = obj.disks, np.asarray(obj.disk_kinds, dtype=object)
            self.regions = list(obj.regions)
            self.cases = [classify(obj, r) for r in obj.regions]
            self.region_disks = obj.disks
            self.title = f"{len(obj.disks)} disks, {len(obj.regions)} remainder regions"
        else:
            raise TypeError(
                f"draw() takes a State, a Triangulation, a Packing or a History, "
                f"not {type(obj).__name__}"
            )

    def bounds(self):
        lo = np.full(2, np.inf)
        hi = np.full(2, -np.inf)
        for r in self.inputs:
            ring = np.asarray(r.outer, float)
            lo = np.minimum(lo, ring.min(axis=0))
            hi = np.maximum(hi, ring.max(axis=0))
        return lo, hi


def region_outline(regions):
    """The closed rings (outer and holes) and the point-hole arrays of some regions."""
    rings, pts = [], []
    for r in regions:
        for ring in [r.outer, *r.holes]:
            ring = np.asarray(ring, float)
            rings.append(np.vstack([ring, ring[:1]]))
        p = np.asarray(r.points, float).reshape(-1, 2)
        if len(p):
            pts.append(p)
    return rings, pts


def _colour_list(names, table):
    # known names in the table's order (a stable legend), then any others
    present = set(names)
    out = {k: c for k, c in table.items() if k in present}
    spare = iter(_SPARE_COLOURS * 4)
    for name in dict.fromkeys(names):
        if name not in out:
            out[name] = next(spare, "#cccccc")
    return out


def _angle_bins(points, triangles):
    from ..mesh import triangle_angles

    deg = np.degrees(triangle_angles(points, triangles).max(axis=1))
    b = np.digitize(deg, [70.0, 80.0, 90.0 - RIGHT_SLACK_DEG, 90.0 + RIGHT_SLACK_DEG])
    return b


# --------------------------------------------------------------------------
# drawing
# --------------------------------------------------------------------------


def draw(
    obj,
    ax=None,
    *,
    color_by: str = "construction",
    show_disks: bool = True,
    show_regions: bool = True,
    highlight: bool = True,
    legend: bool = True,
    title: bool | str = True,
):
    """Draw a step of the algorithm, a triangulation or a packing on matplotlib axes.

    Parameters
    ----------
    obj : :class:`~nonobtuse.frames.history.State` (one step), a
        :class:`~nonobtuse.History` (its last step), a
        :class:`~nonobtuse.Triangulation` or a :class:`~nonobtuse.packing.Packing`.
    ax : matplotlib Axes; a new figure when None.
    color_by : 'construction' (the Section 4 construction that made each
        triangle) or 'angle' (bins of each triangle's largest angle).
    show_disks : draw the packing's disks, coloured by kind.
    show_regions : shade the open remainder regions by their case of Section 4.
    highlight : outline what the latest event added or touched (a State).
    legend : add a legend of the colours used.
    title : True for an automatic title, a string for your own, False for none.

    Returns
    -------
    The matplotlib Axes.
    """
    _mpl()
    from matplotlib.collections import EllipseCollection, LineCollection, PolyCollection
    from matplotlib.patches import Circle

    if color_by not in ("construction", "angle"):
        raise ValueError(f"color_by must be 'construction' or 'angle', not {color_by!r}")
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(8, 6))
    scene = _Scene(obj)
    used: dict[str, list] = {}
    ntri = len(scene.triangles)
    thin = 0.4 if ntri < 2000 else (0.2 if ntri < 20000 else 0.08)

    # remainder regions, shaded by case
    if show_regions and scene.regions:
        polys = sample_arc_polygons(scene.regions, scene.region_disks)
        colours = _colour_list(scene.cases, CASE_COLOURS)
        ax.add_collection(
            PolyCollection(
                polys,
                facecolors=[colours[c] for c in scene.cases],
                edgecolors="#555555",
                linewidths=0.4,
                alpha=0.85,
                zorder=1,
            )
        )
        used["cases"] = list(colours)

    # triangles
    if ntri:
        verts = scene.points[scene.triangles]
        if color_by == "angle":
            bins = _angle_bins(scene.points, scene.triangles)
            table = np.array([c for _, c in ANGLE_BINS], dtype=object)
            faces = table[bins]
            used["angle_bins"] = sorted(set(bins.tolist()))
        else:
            colours = _colour_list(scene.kinds.tolist(), CONSTRUCTION_COLOURS)
            faces = [colours[k] for k in scene.kinds]
            used["constructions"] = list(colours)
        ax.add_collection(
            PolyCollection(
                verts,
                facecolors=faces,
                edgecolors="#333333",
                linewidths=thin,
                antialiased=ntri < 50000,
                zorder=2,
            )
        )

    # disks, one collection
    if show_disks and len(scene.disks):
        d = np.asarray(scene.disks, float)
        colours = _colour_list(scene.disk_kinds.tolist(), DISK_COLOURS)
        face = [colours[k] for k in scene.disk_kinds]
        alpha = 0.25 if ntri else 0.45
        ax.add_collection(
            EllipseCollection(
                2 * d[:, 2],
                2 * d[:, 2],
                np.zeros(len(d)),
                units="xy",
                offsets=d[:, :2],
                offset_transform=ax.transData,
                facecolors=face,
                edgecolors=face,
                linewidths=0.6,
                alpha=alpha,
                zorder=3,
            )
        )
        used["disks"] = list(colours)

    # the region P: rings and point holes
    rings, pts = region_outline(scene.inputs)
    ax.add_collection(LineCollection(rings, colors="k", linewidths=1.2, zorder=4))
    if pts:
        p = np.vstack(pts)
        ax.plot(p[:, 0], p[:, 1], "k+", ms=6, zorder=5)

    # what the latest event did
    if highlight:
        if scene.focus_disk >= 0:
            x, y, r = scene.disks[scene.focus_disk]
            ax.add_patch(Circle((x, y), r, fill=False, ec=HIGHLIGHT, lw=2.0, zorder=6))
        if scene.focus_region is not None:
            poly = sample_arc_polygons([scene.focus_region], scene.region_disks)[0]
            if len(poly):
                ax.add_collection(
                    PolyCollection(
                        [poly], facecolors="none", edgecolors=HIGHLIGHT, linewidths=2.0, zorder=6
                    )
                )
        ft = scene.focus_triangles
        if ft.stop > ft.start:
            ax.add_collection(
                PolyCollection(
                    scene.points[scene.triangles[ft]],
                    facecolors="none",
                    edgecolors=HIGHLIGHT,
                    linewidths=1.2,
                    zorder=6,
                )
            )

    lo, hi = scene.bounds()
    pad = 0.03 * max(hi - lo)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title if isinstance(title, str) else scene.title, fontsize=9)
    handles = legend_handles(**used)
    if legend and handles:
        ax.legend(
            handles=handles,
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            fontsize=7,
            frameon=False,
            borderaxespad=0.0,
        )
    return ax


def legend_handles(disks=(), cases=(), constructions=(), angle_bins=()) -> list:
    """Legend patches for the given disk kinds, region cases, constructions, angle bins."""
    from matplotlib.patches import Patch

    out = []
    colours = _colour_list(list(cases), CASE_COLOURS)
    out += [
        Patch(facecolor=c, edgecolor="#555555", label=f"region: {k}") for k, c in colours.items()
    ]
    colours = _colour_list(list(constructions), CONSTRUCTION_COLOURS)
    out += [Patch(facecolor=c, edgecolor="k", label=k) for k, c in colours.items()]
    out += [
        Patch(facecolor=ANGLE_BINS[b][1], edgecolor="k", label=f"largest angle {ANGLE_BINS[b][0]}")
        for b in angle_bins
    ]
    colours = _colour_list(list(disks), DISK_COLOURS)
    out += [Patch(facecolor=c, alpha=0.6, label=f"{k} disk") for k, c in colours.items()]
    return out


def plot_triangulation(tri, ax=None, **kwargs):
    """Draw a triangulation: the mesh coloured by construction, no disks by default.

    ``kwargs`` go to :func:`draw` (``color_by='angle'``, ``show_disks=True``, ...).
    Returns the matplotlib Axes.
    """
    kwargs.setdefault("show_disks", False)
    return draw(tri, ax=ax, **kwargs)


def _figure(figsize, dpi):
    _mpl()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def png_bytes(obj, *, figsize=(8.0, 6.0), dpi: int = 100, **kwargs) -> bytes:
    """Render ``obj`` (anything :func:`draw` takes) to PNG bytes, without pyplot.

    ``kwargs`` go to :func:`draw`; a Triangulation is drawn without its disks
    unless ``show_disks=True`` is given.
    """
    import io

    from ..frames.history import History, State

    if not isinstance(obj, State | History) and hasattr(obj, "triangles"):
        kwargs.setdefault("show_disks", False)
    fig = _figure(figsize, dpi)
    ax = fig.add_subplot()
    draw(obj, ax, **kwargs)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    return buf.getvalue()


# --------------------------------------------------------------------------
# animation
# --------------------------------------------------------------------------


def _legend_panel(history, kwargs, size, dpi):
    """The legend of every category the history will show, as an RGB image."""
    last = history[-1]
    tri = history.triangulation
    cats: dict[str, list] = {}
    if kwargs.get("show_regions", True):
        cats["cases"] = sorted({history.region_case(r) for r in range(history.n_regions)})
    if kwargs.get("color_by", "construction") == "angle":
        cats["angle_bins"] = sorted(set(_angle_bins(tri.points, tri.triangles).tolist()))
    else:
        cats["constructions"] = sorted(set(tri.kinds.tolist()))
    if kwargs.get("show_disks", True):
        cats["disks"] = sorted(set(last.disk_kinds.tolist()))
    fig = _figure(size, dpi)
    handles = legend_handles(**cats)
    if handles:
        fig.legend(handles=handles, loc="center left", fontsize=7, frameon=False)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    return img


def _progress(total, enabled, desc):
    if not (enabled and sys.stderr.isatty()):
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=desc, file=sys.stderr, unit="frame", leave=False)


def animate(
    history,
    path,
    fps: int = 10,
    max_frames: int = 200,
    progress: bool = True,
    *,
    figsize=None,
    dpi: int = 90,
    **kwargs,
) -> Path:
    """Write an animation of the algorithm's steps: a GIF, or an MP4 through ffmpeg.

    Parameters
    ----------
    history : a :class:`~nonobtuse.History` (from :func:`nonobtuse.steps`).
    path : output file; ``.gif`` (Pillow) or ``.mp4`` (needs ``ffmpeg`` on PATH).
    fps : frames per second.
    max_frames : long histories are thinned to this many evenly spaced
        steps (the first and the last kept); the last frame is held for two
        seconds.
    progress : show a tqdm bar on stderr (only when stderr is a terminal).
    figsize, dpi : frame size in inches (default: 8 wide, the height fitted
        to the region) and resolution.
    kwargs : passed to :func:`draw`.

    Returns
    -------
    The path written.  The file appears only once complete (written to a
    temporary file beside it, then renamed).
    """
    _mpl()
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"{path}: animations are written as .gif or .mp4, not {suffix!r}")
    ffmpeg = None
    if suffix == ".mp4":
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg is None:
            raise RuntimeError(f"{path}: writing .mp4 needs ffmpeg on PATH; write a .gif instead")
    else:
        try:
            from PIL import Image
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError(f"writing a GIF needs Pillow: {_VIZ_HINT}") from exc
    if fps <= 0:
        raise ValueError(f"fps must be positive, got {fps}")
    figsize_auto = figsize is None
    figsize = (8.0, 5.5) if figsize is None else tuple(figsize)
    frames = history.thin(max_frames)
    if not frames:
        raise ValueError("the history has no events to animate")

    # the legend is the same in every frame: render it once, beside the frames
    legend = kwargs.pop("legend", True)
    main_w = figsize[0] * (0.72 if legend else 1.0)
    if figsize_auto:
        # fit the frame to the region's shape, with room for the two-line title
        lo, hi = _Scene(history[-1]).bounds()
        aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-300)
        figsize = (figsize[0], float(np.clip(main_w * 0.98 * aspect / 0.86, 3.0, 10.0)))
    fig = _figure((main_w, figsize[1]), dpi)
    ax = fig.add_axes((0.01, 0.01, 0.98, 0.86))
    panel = None
    if legend:
        panel = _legend_panel(history, kwargs, (figsize[0] - main_w, figsize[1]), dpi)
    bar = _progress(len(frames), progress, "frames")

    def render(i):
        ax.clear()
        draw(history[i], ax, legend=False, **kwargs)
        fig.canvas.draw()
        img = np.asarray(fig.canvas.buffer_rgba())[..., :3]
        if panel is not None:
            img = np.hstack([img, panel[: img.shape[0]]])
        if bar is not None:
            bar.update(1)
        return img

    path.parent.mkdir(parents=True, exist_ok=True)
    # a temporary folder beside the output: the file appears complete or not at all
    tmpdir = tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent)
    tmp = os.path.join(tmpdir, path.name)
    try:
        if suffix == ".gif":
            images = [Image.fromarray(render(i)).quantize(colors=255) for i in frames]
            durations = [int(round(1000 / fps))] * len(images)
            durations[-1] = max(durations[-1], 2000)
            images[0].save(
                tmp,
                format="GIF",
                save_all=True,
                append_images=images[1:],
                duration=durations,
                loop=0,
                optimize=False,
                disposal=1,
            )
        else:
            first = render(frames[0])
            h, w = first.shape[:2]
            assert ffmpeg is not None
            cmd = [
                ffmpeg,
                "-y",
                "-loglevel",
                "error",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgb24",
                "-s",
                f"{w}x{h}",
                "-r",
                str(fps),
                "-i",
                "-",
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-pix_fmt",
                "yuv420p",
                "-f",
                "mp4",
                tmp,
            ]
            proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
            pipe, errs = proc.stdin, proc.stderr
            assert pipe is not None and errs is not None
            try:
                last = np.ascontiguousarray(first).tobytes()
                pipe.write(last)
                for i in frames[1:]:
                    last = np.ascontiguousarray(render(i)).tobytes()
                    pipe.write(last)
                for _ in range(2 * fps):  # hold the last frame for two seconds
                    pipe.write(last)
                pipe.close()
            except BrokenPipeError:
                pass
            err = errs.read().decode(errors="replace")
            if proc.wait() != 0:
                raise RuntimeError(f"{path}: ffmpeg failed: {err.strip()}")
        os.replace(tmp, path)
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
        if bar is not None:
            bar.close()
    return path


__all__ = [
    "ANGLE_BINS",
    "CASE_COLOURS",
    "CONSTRUCTION_COLOURS",
    "DISK_COLOURS",
    "animate",
    "draw",
    "plot_triangulation",
    "png_bytes",
    "sample_arc_polygons",
]
