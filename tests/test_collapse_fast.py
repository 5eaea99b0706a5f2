"""The collapse pass's bookkeeping at scale (nonobtuse.triangulation.collapse).

The greedy pass decided in numpy sweeps (:func:`collapse._first_fit`) takes
the moves that the plain loop in order takes, and asks for a collapse's
search only where it matters; the pairs come from the round's links; the
points on P's boundary are carried from round to round.  Each is checked
against the plain version it replaces, on the meshes that stage 2 assembles
(every mesh made here goes through the exact verifier).
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from shapes import assembled

import nonobtuse
from nonobtuse.triangulation import collapse as col
from nonobtuse.triangulation import simplify as simp


def plain_first_fit(a, b, stars, alive, answer):
    """The loop that _first_fit replaces: each move in order, unless a triangle is dead.

    ``answer[k]`` is None for a move that is possible, else whether it is
    (asked only when the loop reaches the move).  Returns the taken moves and
    the moves the loop asked about.
    """
    taken, asked = [], []
    for k in range(len(a)):
        star = list(stars[a[k]]) + (list(stars[b[k]]) if b[k] >= 0 else [])
        if not alive[star].all():
            continue
        if answer[k] is not None:
            asked.append(k)
            if not answer[k]:
                continue
        alive[star] = False
        taken.append(k)
    return taken, asked


def random_moves(seed, n_points=400, n_moves=1500):
    """Stars of random triangles (shared between points) and random moves on them."""
    rng = np.random.default_rng(seed)
    n_tris = 3 * n_points
    stars = [
        np.sort(rng.choice(n_tris, rng.integers(1, 8), replace=False)) for _ in range(n_points)
    ]
    first = np.zeros(n_points + 1, dtype=np.intp)
    np.cumsum([len(s) for s in stars], out=first[1:])
    tri_of = np.concatenate(stars)
    a = rng.integers(0, n_points, n_moves)
    b = np.where(rng.random(n_moves) < 0.7, rng.integers(0, n_points, n_moves), -1)
    b = np.where(b == a, -1, b)
    alive = rng.random(n_tris) > 0.05
    answer = [None if r < 0.4 else bool(r < 0.7) for r in rng.random(n_moves).tolist()]
    return stars, first, tri_of, a, b, alive, answer


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("few", [1, 2000])
def test_first_fit_takes_what_the_plain_loop_takes(seed, few, monkeypatch):
    # few = 1: sweeps down to the last move; 2000: the loop in Python at once
    monkeypatch.setattr(col, "_FEW_MOVES", few)
    monkeypatch.setattr(col, "_FEW_SEARCHES", few)
    stars, first, tri_of, a, b, alive, answer = random_moves(seed)
    want, reached = plain_first_fit(a, b, stars, alive.copy(), answer)
    known = np.array([x is None for x in answer])
    truth = np.array([bool(x) for x in answer])
    asked: list[int] = []

    def resolve(moves):
        assert not known[moves].any() and np.all(np.diff(moves) > 0)
        asked.extend(moves.tolist())
        return truth[moves]

    got_alive = alive.copy()
    got = col._first_fit(a, b, first, tri_of, got_alive, known=known, resolve=resolve)
    assert got.tolist() == want
    # the triangles of the taken moves, and only those, are dead now
    dead = np.zeros(len(alive), bool)
    for k in want:
        dead[stars[a[k]]] = True
        if b[k] >= 0:
            dead[stars[b[k]]] = True
    assert np.array_equal(got_alive, alive & ~dead)
    # every move the plain loop asks about is asked once; fewer others than all
    assert len(asked) == len(set(asked)) and set(reached) <= set(asked)
    unknown = int((~known).sum())
    assert len(asked) < unknown


def test_first_fit_without_searches_is_the_plain_loop():
    stars, first, tri_of, a, b, alive, _ = random_moves(7)
    want, _ = plain_first_fit(a, b, stars, alive.copy(), [None] * len(a))
    got = col._first_fit(a, b, first, tri_of, alive.copy())
    assert got.tolist() == want and len(want) > 10


@pytest.fixture(scope="module")
def five_holes():
    return assembled(shapes.five_holes())


def test_pairs_are_simplifys(five_holes):
    # the pairs from the round's links are simplify's, in other groups
    _, pts, tris, _, protected = five_holes
    n = len(pts)
    by_point, first = simp._corner_index(tris, n)
    dirty = np.random.default_rng(0).random(n) < 0.5
    candidate = ~protected
    flagged = simp._in_degenerate(tris, n)
    boundary = simp._on_boundary(tris, n)
    deg, link = col._links(tris, by_point, first, candidate & ~flagged & ~boundary)

    def rows(groups):
        return sorted(
            (p, q, tuple(c))
            for u, v, corners in groups
            for p, q, c in zip(u.tolist(), v.tolist(), corners.tolist(), strict=True)
        )

    want = rows(simp._pair_polygons(tris, by_point, first, candidate, dirty))
    got = rows(col._pair_polygons(deg, link, dirty))
    assert got == want and len(want) > 100


def test_a_round_with_the_carried_boundary_is_the_plain_round(five_holes):
    # the boundary found once and carried over the rounds (only removals change it)
    # gives the rounds that finding it on each round's mesh gives
    reg, pts, tris, kinds, protected = five_holes
    dirty = np.ones(len(pts), bool)
    edge = simp._on_boundary(tris, len(pts))
    for _ in range(3):
        plain = col._collapse_round(pts, tris, kinds, protected, dirty)
        got = col._collapse_round(pts, tris, kinds, protected, dirty, edge)
        assert all(np.array_equal(x, y) for x, y in zip(plain[:5], got[:5], strict=True))
        assert plain[5] == got[5] > 0
        pts, tris, kinds, keep, dirty, _ = got
        protected = np.concatenate([protected, np.zeros(len(keep) - len(protected), bool)])[keep]
        edge = np.concatenate([edge, np.zeros(len(keep) - len(edge), bool)])[keep]
        assert np.array_equal(edge, simp._on_boundary(tris, len(pts)))
        assert dirty.sum() < len(pts)
        cert = nonobtuse.verify(reg, pts, tris)
        assert cert.valid, cert.summary()


def test_the_padding_keeps_the_widest_polygon(five_holes):
    # leaving out pairs must not narrow the table: the seeds' sums depend on its width
    groups = [
        (np.array([0, 1]), np.array([2, 3]), np.arange(8).reshape(2, 4), 2),
        (np.array([4]), np.array([5]), np.arange(6).reshape(1, 6), 2),
    ]
    dead = np.zeros(8, bool)
    dead[4] = True
    u, v, corners, count, gain = col._padded(groups, dead)
    assert corners.shape == (2, 6) and count.tolist() == [4, 4] and u.tolist() == [0, 1]
    assert (corners[:, 4:] == -1).all()


def test_collapse_alone_on_an_assembled_mesh(five_holes):
    reg, pts, tris, kinds, protected = five_holes
    before = nonobtuse.verify(reg, pts, tris)
    points, triangles, labels = col.collapse(pts, tris, kinds, protected)
    cert = nonobtuse.verify(reg, points, triangles)
    assert cert.valid, cert.summary()
    assert cert.max_angle_excess <= max(before.max_angle_excess, simp.SLACK_CAP)
    assert len(triangles) < len(tris) / 3 and len(labels) == len(triangles)


def test_first_fit_asks_before_the_loop_in_python(monkeypatch):
    # many searches left when the sweeps stop: all are asked before the last moves go
    # one by one (a move whose search fails is never taken)
    monkeypatch.setattr(col, "_FEW_MOVES", 10**6)
    monkeypatch.setattr(col, "_FEW_SEARCHES", 1)
    stars, first, tri_of, a, b, alive, answer = random_moves(8)
    want, _ = plain_first_fit(a, b, stars, alive.copy(), answer)
    known = np.array([x is None for x in answer])
    truth = np.array([bool(x) for x in answer])
    got = col._first_fit(a, b, first, tri_of, alive.copy(), known, lambda k: truth[k])
    assert got.tolist() == want


def test_the_links_table_holds_the_candidates_rows_only():
    _, pts, tris, _, protected = shapes.assembled(shapes.five_holes())
    n = len(pts)
    by_point, first = simp._corner_index(tris, n)
    boundary = simp._on_boundary(tris, n)
    some = ~protected & ~boundary & (np.arange(n) % 3 == 0)
    deg, link = col._links(tris, by_point, first, some)
    assert len(link.table) == int((some & (np.diff(first) <= simp.MAX_STAR)).sum()) + 1
    # a point's row is its link; the others' rows are all -1
    assert (link.of(np.flatnonzero(~some)) == -1).all()
    every, _ = col._links(tris, by_point, first, ~protected & ~boundary)
    faces = {frozenset(t) for t in tris.tolist()}
    assert (deg > 0).sum() > 50
    for v in np.flatnonzero(deg > 0).tolist():
        d, row = deg[v], link.of(np.array([v]))[0].tolist()
        assert all(x == -1 for x in row[d:]) and every[v] == d
        # the link is the ring of v's neighbours, each next to the one before
        ring = row[:d]
        assert set(ring) == set(tris[(tris == v).any(axis=1)].ravel().tolist()) - {v}
        assert all(frozenset((v, ring[i], ring[(i + 1) % d])) in faces for i in range(d))
