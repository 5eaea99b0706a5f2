"""A big level's regions subdivided in two halves (nonobtuse.packing.pack._in_halves).

The split applies to levels of HALVES_MIN_SIDES sides or more (a 10^4-vertex
polygon's second level); here it is lowered so that small regions reach it.
The packing must be the same whether the second half runs in a forked child,
here after the first, or with a recorder that sees every event; every mesh
goes through the exact verifier.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest
import shapes
from hypothesis import HealthCheck, given, settings

import nonobtuse
from nonobtuse import forked
from nonobtuse.frames.events import DiskPlaced, RegionClosed, RegionCreated
from nonobtuse.frames.history import ListRecorder

packmod = importlib.import_module("nonobtuse.packing.pack")

SHAPES = {
    "star": lambda: shapes.star(1, 600),
    "grid_holes": lambda: shapes.grid_holes(6),
    "five_holes": shapes.five_holes,
    "spiral": shapes.spiral,
}


@pytest.fixture
def halves_early(monkeypatch):
    monkeypatch.setattr(packmod, "HALVES_MIN_SIDES", 60)
    monkeypatch.setattr(forked, "_two_cores", lambda: True)
    calls = []
    real = packmod._in_halves

    def spy(b, queue, table, guard):
        calls.append(len(queue))
        return real(b, queue, table, guard)

    monkeypatch.setattr(packmod, "_in_halves", spy)
    return calls


def same_packing(a, b):
    assert a.disks.tobytes() == b.disks.tobytes()
    assert list(a.disk_kinds) == list(b.disk_kinds)
    assert a.regions == b.regions and a.extra_splits == b.extra_splits
    assert sorted(a.constructions) == sorted(b.constructions)
    for k, tris in a.constructions.items():
        other = b.constructions[k]
        if tris is None or other is None:
            assert tris is None and other is None
        else:
            assert shapes.bit_pattern(tris[0]) == shapes.bit_pattern(other[0])
            assert tris[1:] == other[1:]


@pytest.mark.parametrize("shape", list(SHAPES))
def test_a_child_one_process_and_a_recorder_give_one_packing(shape, halves_early, monkeypatch):
    region = SHAPES[shape]()
    children = []
    real_start = forked._start

    def start(job):
        children.append(real_start(job))
        return children[-1]

    monkeypatch.setattr(forked, "_start", start)
    two = packmod.pack(region)
    assert halves_early and len(children) == len(halves_early)
    assert all(c.exitcode == 0 for c in children)
    monkeypatch.setattr(forked, "ENABLED", False)
    one = packmod.pack(region)
    same_packing(two, one)
    rec = ListRecorder()
    seen = packmod.pack(region, recorder=rec)
    same_packing(two, seen)
    assert len(children) == len(halves_early) // 3  # the other two runs made none
    # the events number disks and regions as the packing does
    placed = [e for e in rec.events if isinstance(e, DiskPlaced)]
    assert [e.index for e in placed] == list(range(len(seen.disks)))
    assert np.array_equal(np.array([e.disk for e in placed]), seen.disks)
    created = [e.id for e in rec.events if isinstance(e, RegionCreated)]
    assert created == sorted(set(created))
    open_ids = set(created) - {e.id for e in rec.events if isinstance(e, RegionClosed)}
    assert open_ids == {r.id for r in seen.regions}


@pytest.mark.parametrize("shape", ["star", "grid_holes"])
def test_the_halved_meshes_verify_and_match(shape, halves_early, monkeypatch):
    region = SHAPES[shape]()
    two = nonobtuse.triangulate(region)
    monkeypatch.setattr(forked, "ENABLED", False)
    one = nonobtuse.triangulate(region)
    assert two.points.tobytes() == one.points.tobytes()
    assert np.array_equal(two.triangles, one.triangles)
    for mesh in (two, one):
        cert = mesh.verify()
        assert cert.valid and cert.ok(1e-10), cert.summary()


def test_a_child_that_dies_is_redone_after_the_first_half(halves_early, monkeypatch):
    region = SHAPES["star"]()
    monkeypatch.setattr(forked, "ENABLED", False)
    expected = packmod.pack(region)
    monkeypatch.setattr(forked, "ENABLED", True)
    monkeypatch.setattr(forked, "_answer", lambda job, out: __import__("os")._exit(5))
    same_packing(packmod.pack(region), expected)


def test_the_halves_are_cut_at_the_second_share_of_the_sides(halves_early, monkeypatch):
    runs = []
    real = packmod._to_the_end

    def to_the_end(b, queue, table, guard, halve=False):
        if not halve:  # a half (the whole subdivision is the call with halve)
            runs.append([len(sides) for sides, _, _ in queue])
        return real(b, queue, table, guard, halve)

    monkeypatch.setattr(forked, "ENABLED", False)
    monkeypatch.setattr(packmod, "_to_the_end", to_the_end)
    packmod.pack(SHAPES["grid_holes"]())
    assert len(runs) == 2 and all(runs)
    first, second = sum(runs[0]), sum(runs[1])
    assert first + second >= 60
    # the second half (the child's) has SECOND_SHARE of the sides, to within a region
    share = packmod.SECOND_SHARE * (first + second)
    assert abs(second - share) <= max(runs[0] + runs[1])
    assert second < first


def test_below_the_threshold_no_level_is_halved(monkeypatch):
    calls = []
    monkeypatch.setattr(packmod, "_in_halves", lambda *a: calls.append(a) or [])
    packmod.pack(SHAPES["star"]())
    assert not calls


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(shapes.regions(max_outer=16, max_holes=3))
def test_halves_on_random_regions(region):
    saved = packmod.HALVES_MIN_SIDES, forked.ENABLED
    try:
        packmod.HALVES_MIN_SIDES, forked.ENABLED = 8, False
        mesh = nonobtuse.triangulate(region)
    finally:
        packmod.HALVES_MIN_SIDES, forked.ENABLED = saved
    cert = mesh.verify()
    assert cert.valid and cert.ok(1e-10), cert.summary()
