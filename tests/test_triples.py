"""Split disks of small arc polygons from every triple of their sides (paper Lemma 1).

A polygon of at most TRIPLES_MAX sides gets, of all the disks tangent to
three of its sides in the region's way (apollonius_roots, two per triple at
most), the first valid one in the sampled search's ranking.  Checked here:
the closed form finds the disk of a triple whatever its sides are, and on
the polygons that real packings ask about (straight sides, arcs, reflex
arcs that sweep more than pi), also asked with a preferred side or with
consecutive sides allowed (as for a region that stage 2 fails on), the
enumerated disk is valid and ranks no worse than the one the sampled search
finds.  Every packing made goes to the mesh
verifier.
"""

from __future__ import annotations

import importlib
import itertools

import numpy as np
import pytest
import shapes
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import nonobtuse
from nonobtuse.geometry.constructions import apollonius_many, apollonius_roots

sub = importlib.import_module("nonobtuse.packing.subdivide")
packmod = importlib.import_module("nonobtuse.packing.pack")


def _disk_and_sides(rng, kinds):
    """A disk (x, y, r) and three sides tangent to it in the region's way: lines with
    the disk on their normal's side, circles outside which it lies."""
    x, r = rng.uniform(-5, 5, 2), rng.uniform(0.01, 3)
    ang = rng.uniform(0, 2 * np.pi, 3)
    rho = rng.uniform(0.01, 4, 3)
    u = np.stack([np.cos(ang), np.sin(ang)], 1)
    a = np.where(kinds[:, None], x + (r + rho)[:, None] * u, x + r * u)
    b = np.where(kinds[:, None], np.stack([rho, np.zeros(3)], 1), -u)
    return np.r_[x, r], a, b


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.lists(st.booleans(), min_size=3, max_size=3))
def test_closed_form_finds_the_disk_of_any_three_sides(seed, kinds):
    rng = np.random.default_rng(seed)
    kinds = np.array(kinds)
    disk, a, b = _disk_and_sides(rng, kinds)
    roots, real = apollonius_roots(kinds[None], a[None], b[None])
    assert real.shape == (1, 2) and roots.shape == (1, 2, 3)
    if not kinds.any():
        assert not real[0, 1]  # three lines: one disk
    err = np.where(real[0], np.abs(roots[0] - disk).max(axis=1), np.inf)
    j = int(err.argmin())
    scale = np.abs(disk).max() + np.abs(a).max()
    assert err[j] <= 1e-7 * scale
    # the root polishes to the disk itself (the residuals apollonius_many accepts)
    sol, ok = apollonius_many(kinds[None], a[None], b[None], roots[0, j][None])
    assert ok[0] and np.abs(sol[0] - disk).max() <= 1e-9 * scale


def test_closed_form_on_degenerate_sides():
    # two parallel lines facing the same way: no disk touches both; and a triple
    # with a repeated line: no isolated solution; neither raises
    kinds = np.zeros((2, 3), bool)
    a = np.array([[[0, 0], [0, 1], [3, 0]], [[0, 0], [0, 0], [3, 0]]], float)
    n = np.array([[0, 1], [0, 1], [-1, 0]], float)
    b = np.stack([n, np.array([[0, 1], [0, 1], [-1, 0]], float)])
    roots, real = apollonius_roots(kinds, a, b)
    assert not real.any()
    assert apollonius_roots(kinds[:0], a[:0], b[:0])[1].shape == (0, 2)


def _asked(region, monkeypatch):
    """Every find_split_disks call that packing ``region`` makes: (arr, offsets, allow,
    prefer), and the packing, whose mesh is verified."""
    calls = []
    real = packmod.find_split_disks

    def spy(arr, offsets, allow, prefer, **kw):
        calls.append((arr, np.asarray(offsets), list(allow), list(prefer)))
        return real(arr, offsets, allow, prefer, **kw)

    monkeypatch.setattr(packmod, "find_split_disks", spy)
    mesh = nonobtuse.triangulate(region)
    assert mesh.verify().valid
    return calls


def _rank(m, touch, allow, prefer):
    """The ranking's key (smaller is better, the radius left out) of a disk touching
    sides ``touch``: that of the best admissible triple among them."""
    keys = []
    for t in itertools.combinations(sorted(touch.tolist()), 3):
        tl = np.array([t])
        if not sub._balanced(tl, m, allow)[0]:
            continue
        pieces = [int(s[0]) for s in sub._pieces(tl, m)]
        worst = max(pieces)
        free = prefer is None
        hit = not free and list(t) == sorted(((prefer - 1) % m, prefer, (prefer + 1) % m))
        n3 = sum(p == 3 for p in pieces)
        n4 = sum(p == 4 for p in pieces)
        lopsided = worst > max(0.75 * m, 8)
        keys.append((not hit, lopsided and free, n3 * free, -n4 * free, worst * free))
    return min(keys)


@pytest.mark.parametrize("mode", ["as asked", "prefer", "allow"])
@pytest.mark.parametrize(
    "name", ["star", "spiral", "comb", "five_holes", "spikes", "holes_near_boundary"]
)
def test_enumerated_disks_are_valid_and_rank_first(name, mode, monkeypatch):
    region = {
        "star": lambda: shapes.star(3, 120),
        "spiral": shapes.spiral,
        "comb": shapes.comb,
        "five_holes": shapes.five_holes,
        "spikes": shapes.spikes,
        "holes_near_boundary": shapes.holes_near_boundary,
    }[name]()
    calls = _asked(region, monkeypatch)
    checked = 0
    for arr, offsets, allow, prefer in calls:
        sizes = np.diff(offsets)
        # the shapes' packings ask neither for a preferred side nor for consecutive
        # sides (a failed stage 2 does): asked here of the same polygons
        if mode == "prefer":
            prefer = [int(k) % max(int(m), 1) for k, m in enumerate(sizes)]
        elif mode == "allow":
            allow = [True] * len(sizes)
        small = np.flatnonzero(sizes <= sub.TRIPLES_MAX)
        if not len(small):
            continue
        pref = np.array([-1 if p is None else p for p in prefer])
        got = sub._enumerated(arr, offsets, small, np.array(allow)[small], pref[small])
        monkeypatch.setattr(sub, "TRIPLES_MAX", 0)
        sampled = sub.find_split_disks(arr, offsets, allow, prefer)
        monkeypatch.undo()
        for q in small.tolist():
            a, m = int(offsets[q]), int(sizes[q])
            alone = arr.take(np.arange(a, a + m))
            if sampled[q] is not None:
                # whatever the samples find, the enumeration finds too
                assert q in got
            if q not in got:
                continue
            disk, touch = got[q]
            # valid: tangent within the sides it touches, clear of the others
            assert list(sub.validate_disk(alone, tuple(touch[:3]), np.array(disk))) == list(touch)
            if not allow[q]:
                assert max(sub.piece_sizes(touch.tolist(), m)) < m
            if sampled[q] is None:
                continue
            # ranks no worse than the sampled one
            s_touch = sampled[q][1]
            assert _rank(m, touch, allow[q], prefer[q]) <= _rank(m, s_touch, allow[q], prefer[q])
            checked += 1
    assert checked > 0


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(shapes.regions())
def test_random_regions_pack_with_and_without_triples(region):
    # the packings differ (the closed form's bits and better-ranked disks), and
    # both meshes are valid conforming nonobtuse triangulations of the region
    for limit in (0, sub.TRIPLES_MAX):
        old = sub.TRIPLES_MAX
        sub.TRIPLES_MAX = limit
        try:
            mesh = nonobtuse.triangulate(region)
        finally:
            sub.TRIPLES_MAX = old
        report = mesh.verify()
        assert report.valid, report
