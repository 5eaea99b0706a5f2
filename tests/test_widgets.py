"""The ipywidgets Explorer without a browser: set widget values, check state, counters, image."""

from __future__ import annotations

import io
import re
import subprocess
import sys
from datetime import UTC, datetime

import numpy as np
import pytest

pytest.importorskip("ipywidgets")
pytest.importorskip("matplotlib")
PIL = pytest.importorskip("PIL.Image")

import nonobtuse  # noqa: E402
from nonobtuse import examples  # noqa: E402
from nonobtuse.widgets import CASE_LEMMAS, Explorer, RegionTable, StepRenderer  # noqa: E402


def pixels(png) -> np.ndarray:
    png = bytes(png)
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    return np.asarray(PIL.open(io.BytesIO(png)).convert("RGB"))


def png_of(explorer) -> bytes:
    return bytes(explorer.image.value)


def text(html: str) -> str:
    return re.sub(r"<[^>]+>", " ", html).replace("&nbsp;", " ")


def certified(history):
    """The history, once its mesh has passed the exact verifier."""
    tri = history.triangulation
    cert = nonobtuse.verify(tri.region, tri.points, tri.triangles)
    assert cert.valid and cert.ok(), cert.summary()
    return history


@pytest.fixture()
def explorer():
    ex = Explorer(example="square")
    certified(ex.history)
    return ex


def test_starts_at_step_zero_of_the_example(explorer):
    h = explorer.history
    assert explorer.example.value == "square"
    assert explorer.slider.min == 0 and explorer.slider.max == len(h) - 1
    assert explorer.play.max == len(h) - 1
    assert explorer.state.index == 0
    assert explorer.state == h[0]
    assert "step 0" in text(explorer.counters.value)
    assert pixels(png_of(explorer)).shape[2] == 3
    assert ("corner disks (Sec. 3)", "corners") in explorer.stage.options


def test_slider_changes_state_counters_and_image(explorer):
    h = explorer.history
    first_png, first_html = png_of(explorer), explorer.counters.value
    k = h.stage_starts["subdivision"] + 2
    explorer.slider.value = k
    assert explorer.state.index == k
    assert explorer.state == h[k]
    assert f"step {k}" in text(explorer.counters.value)
    assert explorer.counters.value != first_html
    assert png_of(explorer) != first_png
    assert not np.array_equal(pixels(png_of(explorer)), pixels(first_png))
    # the stage dropdown follows the slider without moving it
    assert explorer.stage.value == "subdivision"
    assert explorer.slider.value == k


def test_consecutive_steps_give_different_images(explorer):
    h = explorer.history
    k = h.stage_starts["triangulation"] + 1
    explorer.slider.value = k
    a = png_of(explorer)
    explorer.next_button.click()
    assert explorer.slider.value == k + 1
    b = png_of(explorer)
    assert a != b
    assert explorer.state.counters["triangles"] > h[k].counters["triangles"]
    explorer.prev_button.click()
    assert explorer.slider.value == k
    assert png_of(explorer) == a  # the same state draws the same picture


def test_counters_show_disks_regions_triangles_and_angle(explorer):
    explorer.go(-1)
    last = explorer.history[-1]
    t = text(explorer.counters.value)
    for kind, count in last.counters["disks"].items():
        assert f"{kind}: {count}" in t
    for case, count in last.counters["regions"].items():
        assert f"{case}: {count}" in t
    assert f"triangles : {last.counters['triangles']}" in t
    assert "largest angle so far" in t and "90.000000\u00b0" in t and "\u2264 90\u00b0" in t


def test_play_is_linked_to_the_slider(explorer):
    explorer.play.value = 7
    assert explorer.slider.value == 7
    assert explorer.state.index == 7
    explorer.slider.value = 3
    assert explorer.play.value == 3


def test_redraw_only_on_change(explorer):
    explorer.slider.value = 5
    png = png_of(explorer)
    explorer.image.value = b""
    explorer.redraw()  # nothing changed: nothing drawn
    assert png_of(explorer) == b""
    explorer.redraw(force=True)
    assert png_of(explorer) == png


def test_stage_filter_jumps_to_the_start_of_each_stage(explorer):
    h = explorer.history
    labels = dict((v, k) for k, v in explorer.stage.options)
    assert list(labels) == list(h.stage_starts)
    for stage, start in h.stage_starts.items():
        before = explorer.counters.value
        explorer.stage.value = stage
        assert explorer.slider.value == start
        assert explorer.state.stage == stage
        assert labels[stage] in text(explorer.counters.value)
        if start:
            assert explorer.counters.value != before


def test_region_chooser_jumps_highlights_and_names_the_lemma(explorer):
    h = explorer.history
    table = explorer.regions
    rid = next(r for r in range(len(table)) if table.cases[r] == "four-sided centred")
    explorer.slider.value = 0
    plain = png_of(explorer)
    explorer.region_select.value = rid
    # shown at the step that triangulated it, its triangles highlighted
    assert explorer.slider.value == table.resolved[rid]
    assert explorer.state.focus_region.id == rid
    t = text(explorer.counters.value)
    assert f"region {rid}" in t and "four-sided centred" in t
    assert "Lemma 4" in t
    assert table.constructions[rid] in t
    assert png_of(explorer) != plain
    # the same step without the selection looks different (the blue outline)
    selected_png = png_of(explorer)
    explorer.region_select.value = -1
    assert explorer.slider.value == table.resolved[rid]
    assert png_of(explorer) != selected_png
    assert "created at step" not in text(explorer.counters.value)
    # a split region jumps to its split
    split = next(r for r in range(len(table)) if table.cases[r] == "to split")
    explorer.region_select.value = split
    assert explorer.slider.value == table.resolved[split]
    assert "split at step" in text(explorer.counters.value)
    assert "Lemma 1" in text(explorer.counters.value)
    assert h[explorer.slider.value].describe() == f"region {split} split"


def test_region_table_matches_the_history():
    h = certified(nonobtuse.steps(examples.get("holes")))
    t = RegionTable.from_history(h)
    assert len(t) == h.n_regions
    for rid in range(len(t)):
        assert t.cases[rid] == h.region_case(rid)
        assert h[int(t.created[rid])].focus_region.id == rid
        if t.constructions[rid]:
            s = h[int(t.resolved[rid])]
            assert s.focus_triangles == slice(int(t.tri_start[rid]), int(t.tri_stop[rid]))
            assert set(s.kinds[s.focus_triangles]) == {t.constructions[rid]}
    # the events build the mesh as stage 2 assembles it (before any later simplification)
    assembled = getattr(h.triangulation, "assembled", None)
    n = h.triangulation.n_triangles if assembled is None else len(assembled[1])
    assert int((t.tri_stop - t.tri_start).sum()) == n
    assert set(t.cases) - {"to split"} <= set(CASE_LEMMAS)


def test_example_dropdown_rebuilds_the_history(explorer):
    old = explorer.history
    explorer.slider.value = 10
    explorer.example.value = "l-shape"
    assert explorer.history is not old
    assert len(explorer.history) != len(old)
    assert explorer.slider.value == 0 and explorer.slider.max == len(explorer.history) - 1
    assert explorer.history.region.n_vertices == 6
    assert len(explorer.region_select.options) == explorer.history.n_regions + 1
    explorer.go(-1)
    assert f"triangles : {explorer.history.triangulation.n_triangles}" in text(
        explorer.counters.value
    )


def test_a_given_history_and_an_uploaded_file():
    h = certified(nonobtuse.steps(examples.get("star")))
    ex = Explorer(h)
    assert ex.history is h
    assert ex.example.value == ""  # "(your region)"
    wkt = b"POLYGON ((0 0, 3 0, 3 2, 0 2, 0 0), (1 0.5, 2 0.5, 2 1.5, 1 1.5, 1 0.5))"
    ex.upload.value = (
        {
            "name": "frame.wkt",
            "type": "text/plain",
            "size": len(wkt),
            "content": memoryview(wkt),
            "last_modified": datetime.now(UTC),
        },
    )
    assert ex.history is not h
    assert len(ex.history.region.holes) == 1
    assert "frame.wkt" in ex.message.value
    assert ex.upload.value == ()  # cleared, so the same file can be chosen again
    ex.go(-1)
    assert ex.state.counters["triangles"] == ex.history.triangulation.n_triangles
    # a broken file leaves the history and says why
    before = ex.history
    ex.upload.value = (
        {
            "name": "bad.wkt",
            "type": "text/plain",
            "size": 3,
            "content": memoryview(b"POLYGON (("),
            "last_modified": datetime.now(UTC),
        },
    )
    assert ex.history is before
    assert "could not use bad.wkt" in ex.message.value
    # back to a built-in example
    ex.example.value = "square"
    assert ex.history.region.n_vertices == 4


def test_display_delegates_to_the_box(explorer):
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    view = bundle["application/vnd.jupyter.widget-view+json"]
    assert view["model_id"] == explorer.widget.model_id
    assert explorer.image in explorer.widget.children[3].children


def test_full_drawing_mode_matches_in_size():
    ex = Explorer(example="square", fast=False)
    ex.go(-1)
    a = pixels(png_of(ex))
    fast = Explorer(ex.history)
    fast.go(-1)
    assert a.shape == pixels(png_of(fast)).shape


def test_missing_ipywidgets_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "ipywidgets", None)
    with pytest.raises(ImportError, match=r'pip install "nonobtuse\[viz\]"'):
        Explorer(example="square")


def test_import_nonobtuse_does_not_import_widgets():
    code = (
        "import sys, nonobtuse; nonobtuse.triangulate([(0,0),(1,0),(1,1),(0,1)]); "
        "print(any(m in sys.modules for m in ('ipywidgets', 'matplotlib', 'pyvista')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.slow
def test_step_redraw_of_a_1000_vertex_region():
    """The incremental renderer on a mesh of more than 10^4 triangles, at the
    steps that cost most (many open regions mid-subdivision, all triangles at the
    end), and the Explorer stepping from a fresh jump.  How fast it is belongs to
    the benchmarks, not to an assertion here."""
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).parent))
    from shapes import comb

    region = comb(teeth=250, depth=3.0)
    assert region.n_vertices == 1000
    # the mesh as assembled (simplification and collapse leave a quarter of it)
    h = certified(nonobtuse.steps(region, simplify=False))
    assert h.triangulation.n_triangles > 10000  # a large mesh: the point of the test
    renderer = StepRenderer(h)
    table = RegionTable.from_history(h)
    n = len(h)
    images = []
    for i in [n // 4, h.stage_starts["triangulation"], n - 2, n - 1, (3 * n) // 4, 1]:
        first = renderer.render(h[i], None, table)  # first visit samples the regions' arcs
        again = renderer.render(h[i], 5, table)
        assert first[:8] == again[:8] == b"\x89PNG\r\n\x1a\n"
        images.append(again)
    assert len(set(images)) == len(images), "different steps draw different pictures"
    ex = Explorer(h)
    ex.slider.value = n - 50
    for _ in range(5):
        ex.step(+1)
    assert ex.slider.value == n - 45
