"""The step-by-step history (nonobtuse.frames.history): events rebuild the mesh exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest

import nonobtuse
from nonobtuse import examples
from nonobtuse.frames import (
    DiskPlaced,
    ListRecorder,
    MeshSimplified,
    RegionClassified,
    RegionClosed,
    RegionCreated,
    RegionTriangulated,
    StageStarted,
)
from nonobtuse.frames.history import STAGES, History, State


def certified(tri):
    cert = nonobtuse.verify(tri.region, tri.points, tri.triangles)
    assert cert.valid, cert.summary()
    assert cert.ok(), cert.summary()
    return tri


@pytest.fixture(scope="module", params=["l-shape", "holes", "points"])
def history(request):
    h = nonobtuse.steps(examples.get(request.param))
    certified(h.triangulation)
    return h


def test_final_state_is_triangulate_exactly(history):
    ref = certified(nonobtuse.triangulate(history.region))
    last = history[-1]
    assert last.points is history.triangulation.points
    assert last.triangles is history.triangulation.triangles
    np.testing.assert_array_equal(last.points, ref.points)
    np.testing.assert_array_equal(last.triangles, ref.triangles)
    np.testing.assert_array_equal(last.kinds, ref.kinds)
    assert last.regions == {}
    assert last.counters["triangles"] == ref.n_triangles
    assert last.counters["points"] == ref.n_points
    assert last.counters["max_angle"] == pytest.approx(ref.max_angle(), abs=0)


def test_new_points_rebuild_the_points_array():
    tri_rec = ListRecorder()
    region = examples.get("holes")
    tri = certified(nonobtuse.triangulate(region, recorder=tri_rec))
    # the stage 2 events build the assembled mesh; MeshSimplified then removes points
    points, triangles, _ = tri.assembled
    assert nonobtuse.verify(tri.region, points, triangles).valid
    base = np.vstack([tri.packing.vertices, np.asarray(tri.region.points).reshape(-1, 2)])
    new = [p for e in tri_rec.events if isinstance(e, RegionTriangulated) for p in e.new_points]
    rebuilt = np.vstack([base, np.asarray(new, float).reshape(-1, 2)])
    np.testing.assert_array_equal(rebuilt, points)
    tris = [t for e in tri_rec.events if isinstance(e, RegionTriangulated) for t in e.triangles]
    np.testing.assert_array_equal(np.asarray(tris), triangles)
    done = [e for e in tri_rec.events if isinstance(e, MeshSimplified)]
    assert len(done) == 1
    assert done[0].points == len(points) - tri.n_points
    assert done[0].triangles == len(triangles) - tri.n_triangles


def test_event_counts_match_packing_and_mesh(history):
    tri = history.triangulation
    ev = history.events
    placed = [e for e in ev if isinstance(e, DiskPlaced)]
    packing_disks = [e for e in placed if e.kind != "centring"]
    assert len(packing_disks) == len(tri.packing.disks)
    assert len(placed) - len(packing_disks) == len(tri.centring_disks)
    np.testing.assert_array_equal(history.disks, np.vstack([tri.packing.disks, tri.centring_disks]))
    assert list(history.disk_kinds[: len(packing_disks)]) == list(tri.packing.disk_kinds)
    classified = [e for e in ev if isinstance(e, RegionClassified)]
    triangulated = [e for e in ev if isinstance(e, RegionTriangulated)]
    assert len(classified) == len(triangulated) == len(tri.packing.regions)
    assert sum(len(e.triangles) for e in triangulated) == len(tri.assembled[1])
    created = sum(isinstance(e, RegionCreated) for e in ev)
    closed = sum(isinstance(e, RegionClosed) for e in ev)
    assert created - closed == len(tri.packing.regions)
    counts = history[-1].counters
    assert sum(counts["disks"].values()) == len(placed)
    assert sum(counts["regions"].values()) == len(tri.packing.regions)


def test_jumping_equals_walking(history):
    walked = list(history)
    assert len(walked) == len(history)
    rng = np.random.default_rng(7)
    for i in rng.permutation(len(history))[:60]:
        assert history[int(i)] == walked[int(i)]
    assert history[-1] == walked[-1]
    assert history[-len(history)] == walked[0]
    assert history[3:6] == walked[3:6]
    with pytest.raises(IndexError):
        history[len(history)]


def test_states_grow_monotonically(history):
    prev = None
    for s in history:
        assert isinstance(s, State)
        if prev is not None:
            assert len(s.disks) >= len(prev.disks)
            if not isinstance(s.event, MeshSimplified):  # the one step that removes points
                assert len(s.points) >= len(prev.points)
                assert len(s.triangles) >= len(prev.triangles)
            assert STAGES.index(s.stage) >= STAGES.index(prev.stage)
        if len(s.triangles):
            assert s.triangles.max() < len(s.points)
            assert s.counters["max_angle"] <= math.pi / 2 + 1e-10
        assert s.counters["open_regions"] == len(s.regions)
        for r in s.regions.values():
            for side in r.sides:
                assert side.disk is None or side.disk < len(s.disks)
        prev = s


def test_stage_starts_ordered(history):
    starts = history.stage_starts
    assert list(starts) == list(STAGES)
    idx = [starts[s] for s in STAGES]
    assert idx == sorted(idx)
    for stage, i in starts.items():
        assert history.events[i] == StageStarted(stage)
        assert history[i].stage == stage
    assert set(history.stage_times) == set(STAGES)


def test_focus_follows_events(history):
    for s in history:
        e = s.event
        if isinstance(e, DiskPlaced):
            assert tuple(s.disks[s.focus_disk]) == tuple(e.disk)
        if isinstance(e, RegionTriangulated):
            assert s.focus_triangles.stop - s.focus_triangles.start == len(e.triangles)
            assert s.focus_region is not None and s.focus_region.id not in s.regions
        if isinstance(e, RegionCreated):
            assert s.focus_region.id in s.regions
        assert s.describe()


def test_multipolygon_history():
    shapely = pytest.importorskip("shapely")
    mp = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(2, 0, 3, 2)])
    h = nonobtuse.steps(mp)
    tri = h.triangulation
    for part in tri.region:
        assert part is not None
    # each component separately: the merged mesh is certified component-wise here
    offs = 0
    for pk, reg in zip(tri.packing, tri.region, strict=True):
        sub = nonobtuse.triangulate(reg)
        certified(sub)
        np.testing.assert_array_equal(tri.points[offs : offs + sub.n_points], sub.points)
        offs += sub.n_points
        assert len(pk.disks) == len(sub.packing.disks)
    assert h[-1].triangles is tri.triangles
    assert h.stage_starts["corners"] == 0
    assert len(h.disks) == sum(len(p.disks) for p in tri.packing) + len(tri.centring_disks)


def test_steps_rejects_a_recorder():
    with pytest.raises(TypeError):
        nonobtuse.steps(examples.get("square"), recorder=ListRecorder())


def test_lazy_exports():
    assert nonobtuse.steps is nonobtuse.frames.history.steps
    assert nonobtuse.History is History


def test_thin():
    h = nonobtuse.steps(examples.get("square"))
    certified(h.triangulation)
    n = len(h)
    assert h.thin(10**6) == list(range(n))
    t = h.thin(7)
    assert len(t) == 7 and t[0] == 0 and t[-1] == n - 1
    assert h.thin(1) == [n - 1]


@pytest.mark.parametrize("name", ["l-shape", "holes", "points"])
def test_stages_only_recorder_gets_the_marks_alone(name):
    """A stages-only recorder: the same mesh, only the stage marks, the same stages."""
    from nonobtuse.frames.history import TimingRecorder

    region = examples.get(name)
    rec = TimingRecorder(stages_only=True)
    tri = certified(nonobtuse.triangulate(region, recorder=rec))
    ref = nonobtuse.triangulate(region)
    np.testing.assert_array_equal(tri.points, ref.points)
    np.testing.assert_array_equal(tri.triangles, ref.triangles)
    assert {type(e) for e in rec.events} == {StageStarted, MeshSimplified}
    assert [e.stage for e in rec.events if isinstance(e, StageStarted)] == list(STAGES)
    assert list(rec.stage_times()) == list(STAGES)
    # the full recorder of the same run reports the same summary
    full = TimingRecorder()
    nonobtuse.triangulate(region, recorder=full)
    assert [e for e in full.events if isinstance(e, StageStarted | MeshSimplified)] == rec.events
    assert len(full.events) > len(rec.events)
