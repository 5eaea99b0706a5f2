"""Headless drawing tests (matplotlib's Agg backend): PNGs, steps, big meshes, animations."""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
PIL = pytest.importorskip("PIL.Image")

import nonobtuse  # noqa: E402
from nonobtuse import examples, plotting  # noqa: E402
from nonobtuse.frames import StageStarted  # noqa: E402

ROOT = Path(nonobtuse.__file__).resolve().parent.parent


def certified(tri):
    cert = nonobtuse.verify(tri.region, tri.points, tri.triangles)
    assert cert.valid, cert.summary()
    assert cert.ok(), cert.summary()
    return tri


def image(png: bytes) -> np.ndarray:
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    return np.asarray(PIL.open(io.BytesIO(png)).convert("RGB"))


@pytest.fixture(scope="module")
def square_history():
    h = nonobtuse.steps(examples.get("square"))
    certified(h.triangulation)
    return h


@pytest.fixture(scope="module")
def holes_history():
    h = nonobtuse.steps(examples.get("points"))
    certified(h.triangulation)
    return h


def test_png_of_each_kind_of_object(holes_history):
    tri = holes_history.triangulation
    for obj, kw in [
        (tri, {}),
        (tri, {"color_by": "angle", "show_disks": True}),
        (tri.packing, {}),
        (holes_history, {}),
        (holes_history[len(holes_history) // 2], {}),
        (holes_history[holes_history.stage_starts["triangulation"] + 5], {"legend": False}),
    ]:
        img = image(plotting.png_bytes(obj, **kw))
        assert img.shape[0] > 100 and img.shape[1] > 100
        assert img.std() > 0  # something was drawn


def test_consecutive_states_differ(square_history):
    h = square_history
    prev = None
    for i in range(len(h)):
        img = image(plotting.png_bytes(h[i], figsize=(4, 3), dpi=60, legend=False))
        if prev is not None:
            assert prev.shape != img.shape or not np.array_equal(prev, img), f"step {i}"
        prev = img


def test_consecutive_pictures_differ_without_titles(square_history):
    # with no title only the geometry and the highlight tell steps apart
    h = square_history
    prev = None
    for i in range(len(h)):
        if isinstance(h[i].event, StageStarted):
            prev = None
            continue
        img = image(plotting.png_bytes(h[i], figsize=(4, 3), dpi=60, legend=False, title=False))
        if prev is not None:
            assert not np.array_equal(prev, img), f"step {i} looks like step {i - 1}"
        prev = img


def test_sampled_arcs_do_not_repeat_end_points(holes_history):
    state = holes_history[holes_history.stage_starts["triangulation"]]
    regions = list(state.regions.values())
    polys = plotting.sample_arc_polygons(regions, state.disks)
    assert len(polys) == len(regions)
    for poly, region in zip(polys, regions, strict=True):
        d = np.hypot(*np.diff(np.vstack([poly, poly[:1]]), axis=0).T)
        assert (d > 0).all()  # no duplicated consecutive point, nor a closing duplicate
        starts = np.array([s.start for s in region.sides])
        # every side's start (a tangency point or a vertex of P) is a sample, exactly
        for p in starts:
            assert (poly == p).all(axis=1).any()


def test_big_mesh_draws():
    # a mesh of more than 10^4 triangles goes through the collection code paths
    # (no per-triangle artists; how long it takes is for the benchmarks)
    a = np.linspace(0, 2 * np.pi, 700, endpoint=False)
    r = 10 + 1.5 * np.sin(7 * a) + 0.8 * np.cos(13 * a + 0.3)
    ring = np.round(np.column_stack([r * np.cos(a), r * np.sin(a)]), 3)
    # (the mesh as assembled: simplification and collapse leave a quarter)
    tri = certified(nonobtuse.triangulate(ring, simplify=False))
    assert tri.n_triangles >= 10_000
    img = image(plotting.png_bytes(tri, color_by="construction"))
    assert img.std() > 0


def test_plot_triangulation_and_draw_return_axes(holes_history):
    import matplotlib.pyplot as plt

    tri = holes_history.triangulation
    ax = plotting.plot_triangulation(tri)
    assert ax.get_aspect() == 1.0
    assert len(ax.collections) >= 2
    plt.close(ax.figure)
    fig, ax2 = plt.subplots()
    assert plotting.draw(holes_history[10], ax2) is ax2
    plt.close(fig)


def test_draw_rejects_bad_arguments(holes_history):
    with pytest.raises(ValueError, match="color_by"):
        plotting.png_bytes(holes_history.triangulation, color_by="colour")
    with pytest.raises(TypeError):
        plotting.png_bytes(42)


def test_animate_gif(square_history, tmp_path):
    out = plotting.animate(
        square_history, tmp_path / "steps.gif", fps=5, max_frames=6, progress=False
    )
    im = PIL.open(out)
    assert im.n_frames == 6
    assert sorted(p.name for p in tmp_path.iterdir()) == ["steps.gif"]


def test_animate_errors_leave_nothing(square_history, tmp_path, monkeypatch):
    with pytest.raises(ValueError, match=".gif or .mp4"):
        plotting.animate(square_history, tmp_path / "steps.avi")
    monkeypatch.setattr("shutil.which", lambda name: None)
    with pytest.raises(RuntimeError, match="ffmpeg"):
        plotting.animate(square_history, tmp_path / "steps.mp4")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not __import__("shutil").which("ffmpeg"), reason="needs ffmpeg")
def test_animate_mp4(square_history, tmp_path):  # pragma: no cover - depends on ffmpeg
    out = plotting.animate(square_history, tmp_path / "steps.mp4", max_frames=4, progress=False)
    assert out.stat().st_size > 0


def test_missing_matplotlib_says_how_to_install(monkeypatch, holes_history):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(ImportError, match=r'pip install "nonobtuse\[viz\]"'):
        plotting.png_bytes(holes_history.triangulation)


def test_import_is_light():
    code = (
        "import sys, nonobtuse, nonobtuse.plotting, nonobtuse.frames.history, "
        "nonobtuse.io.writers, nonobtuse.examples, nonobtuse.cli; "
        "print(sorted(m for m in ('matplotlib', 'pyvista', 'meshio', 'PIL') "
        "if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    assert out.stdout.strip() == "[]"
