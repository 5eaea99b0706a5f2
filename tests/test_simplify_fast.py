"""The machinery that makes simplification scale gives the answers of the plain passes.

:func:`~nonobtuse.triangulation.simplify.simplify` runs its passes on one
:class:`_Mesh` (arrays, compacted only before a sweep), remembers what the
sweeps found about stars that stay as they are (:class:`_Verdicts`), and
solves ahead, in batches, the stars that a pass will meet touched
(:class:`_Expected`, :func:`_stars_after`).  None of this may change a bit of
the result:

* the mesh lists the triangles around points as a scan of its rows does, and
  its compaction and corner index are those of the plain compacted mesh; its
  boundary flags are :func:`_on_boundary` of the mesh as it stands;
* the foreseen stars are those the removals leave, and the answers found
  ahead are :func:`_triangulate_polygon`'s from every start of a link;
* the new necessary conditions (:func:`_feasible`, :func:`_two_apart`, the
  sides' test in :func:`_triangulate_polygon`) decide as the tests they
  spare;
* ``simplify`` equals its passes run one by one on compacted arrays, each on
  a fresh mesh (the schedule as it was), on grid meshes and on stage 2's
  meshes of fixture shapes; every mesh made goes through the exact verifier.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from test_simplify import grid_mesh, plain_triangulation, random_star, renumbered

import nonobtuse
from nonobtuse.triangulation import simplify as simp
from nonobtuse.triangulation.assemble import assemble

# --------------------------------------------------------------------------
# References
# --------------------------------------------------------------------------


def passwise_simplify(points, triangles, kinds, protected, passes=2, pairs=True):
    """simplify's schedule with each pass on compacted arrays and a fresh mesh."""
    mesh = [points, triangles, kinds, np.asarray(protected, bool)]
    fresh = {name: np.ones(len(points), bool) for name in ("sweep", "boundary", "pairs")}

    def run(name, sweep, restrict=True):
        pts, tris, labels, kept_fixed = mesh
        only = fresh[name] if restrict else None
        pts, new, labels, keep, touched = sweep(pts, tris, labels, kept_fixed, only)
        mesh[:] = pts, new, labels, kept_fixed[keep]
        for key, mask in fresh.items():
            fresh[key] = mask[keep] | touched
        fresh[name] = touched
        return len(tris) - len(new)

    for _ in range(passes):
        if not run("sweep", simp._sweep, restrict=False):
            break
    if run("boundary", simp._boundary_sweep, restrict=False):
        run("sweep", simp._sweep, restrict=False)
    for _ in range(simp.PAIR_PASSES if pairs else 0):
        gone = 0
        while removed := run("pairs", simp._pair_sweep):
            gone += removed
        if not gone:
            break
        run("boundary", simp._boundary_sweep)
        run("sweep", simp._sweep)
    return tuple(mesh[:3])


def around(triangles, alive, u):
    """The alive rows at point u, ascending, a row with u twice listed twice."""
    return [k for k in np.flatnonzero(alive).tolist() for c in triangles[k] if c == u]


def stage2(region):
    """Stage 2's mesh of ``region`` and its protected points."""
    mesh = nonobtuse.triangulate(region, simplify=False)
    protected = np.zeros(mesh.n_points, bool)
    protected[: region.n_vertices + len(region.points)] = True
    return mesh.points, mesh.triangles, mesh.kinds, protected


def as_triangles(found):
    """An answer of :class:`_Expected` as :func:`_triangulate_polygon` lists it."""
    return None if found is None else [tuple(t) for t in found]


def grid_case(seed, centre_share=0.4):
    """A grid mesh (test_simplify.grid_mesh) renumbered, moved and scaled; some points protected."""
    rng = np.random.default_rng(seed)
    pts, tris = grid_mesh(rng, int(rng.integers(5, 10)), int(rng.integers(5, 10)), centre_share)
    pts, tris = renumbered(rng, pts, tris, rng.choice([1.0, 1e-4]), rng.choice([0.0, 1e6]))
    protected = rng.uniform(size=len(pts)) < 0.1
    kinds = np.array([f"k{t % 3}" for t in range(len(tris))], dtype=object)
    return pts, tris, kinds, protected


def grid_region(points):
    """The rectangle that a grid mesh covers."""
    (x0, y0), (x1, y1) = points.min(axis=0), points.max(axis=0)
    return nonobtuse.Region([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])


def certify(region, points, triangles):
    """The exact certificate of a simplified mesh: valid, and nonobtuse up to rounding.

    Far from the origin rounding alone makes more (as in test_simplify).
    """
    cert = nonobtuse.verify(region, points, triangles)
    p = points[triangles]
    shortest = min(np.hypot(*(p[:, i] - p[:, (i + 1) % 3]).T).min() for i in range(3))
    tol = max(1e-10, 64 * np.spacing(np.abs(points).max()) / shortest)
    assert cert.valid and cert.ok(tol), cert.summary()


def same_mesh(got, want):
    assert got[0].tobytes() == want[0].tobytes()
    assert got[1].dtype == np.int64 and np.array_equal(got[1], want[1])
    assert got[2].dtype == object and list(got[2]) == list(want[2])


# --------------------------------------------------------------------------
# The mesh
# --------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(3))
def test_mesh_lists_stars_and_compacts_as_a_scan_of_its_rows(seed):
    rng = np.random.default_rng(seed)
    pts, tris, kinds, protected = grid_case(seed)
    mesh = simp._Mesh(pts, tris, kinds, protected)
    rows = [tuple(t) for t in tris.tolist()]
    alive = [True] * len(rows)
    labels = list(kinds)
    for step in range(4):
        # kill some rows (old and new ones) and append others, one with a repeated corner
        killed = rng.choice(len(rows), len(rows) // 7, replace=False).tolist()
        added = [tuple(rng.choice(len(pts), 3, replace=False).tolist()) for _ in range(25)]
        added.append((added[0][0], added[0][0], added[0][1]))
        touched = mesh.replace(killed, [c for t in added for c in t], [])
        rows += added
        alive += [True] * len(added)
        labels += [simp.SIMPLIFIED] * len(added)
        for k in killed:
            alive[k] = False
        keep = np.flatnonzero(alive)
        want_touched = np.zeros(len(pts), bool)
        want_touched[[c for k in keep[keep >= len(rows) - len(added)] for c in rows[k]]] = True
        assert np.array_equal(touched, want_touched)
        assert mesh.n_alive == len(keep)
        points = np.unique(rng.choice(len(pts), 40))
        owner, row = mesh.stars(points)
        want = [(int(u), k) for u in points for k in around(rows, alive, u)]
        assert list(zip(owner.tolist(), row.tolist(), strict=True)) == want
        for u in points[:10].tolist():
            ks, corners = mesh.star_of(u)
            assert ks == around(rows, alive, u) and corners == [list(rows[k]) for k in ks]
        if step % 2:
            # compacted: the alive rows in order, indexed as _corner_index does
            mesh.compact()
            rows = [rows[k] for k in keep]
            labels = [labels[k] for k in keep]
            alive = [True] * len(rows)
            assert np.array_equal(mesh.tri[: mesh.size], np.array(rows).reshape(-1, 3))
            by_point, first = simp._corner_index(mesh.tri[: mesh.size], mesh.n)
            assert np.array_equal(mesh.by_point, by_point) and np.array_equal(mesh.first, first)
    points, triangles, got_kinds, used = mesh.compacted()
    assert list(got_kinds) == [labels[k] for k in np.flatnonzero(alive)]
    assert np.array_equal(used, np.isin(np.arange(len(pts)), np.array(rows)[alive]) | protected)
    assert points.tobytes() == pts[used].tobytes() and len(triangles) == sum(alive)


def test_kind_codes_keep_the_labels():
    runs = ["corner"] * 5 + ["kite"] * 3 + ["corner"] * 2 + ["fan"]
    for kinds in (runs, np.array(runs, dtype=object), np.array(runs)):
        codes, names = simp._kind_codes(kinds, len(runs))
        assert [names[c] for c in codes] == list(kinds)
        assert names[-1] == simp.SIMPLIFIED and len(names) == 4
    codes, names = simp._kind_codes(runs + [simp.SIMPLIFIED], len(runs) + 1)
    assert names.count(simp.SIMPLIFIED) == 1 and names[codes[-1]] == simp.SIMPLIFIED
    codes, names = simp._kind_codes([], 0)
    assert len(codes) == 0 and names == [simp.SIMPLIFIED]


@pytest.mark.parametrize("seed", range(3))
def test_boundary_flags_follow_the_mesh(seed):
    pts, tris, kinds, protected = grid_case(seed)
    mesh = simp._Mesh(pts, tris, kinds, protected)
    free = ~mesh.fixed
    for sweep in (simp._sweep_pass, simp._boundary_pass, simp._pair_pass, simp._sweep_pass):
        sweep(mesh, None)
        rows = np.flatnonzero(mesh.alive[: mesh.size])
        want = simp._on_boundary(mesh.tri[rows], mesh.n)
        assert np.array_equal(mesh.boundary() & free, want & free)
    assert mesh.verdicts.inside.any() and (mesh.boundary() & free).any()


# --------------------------------------------------------------------------
# Necessary conditions
# --------------------------------------------------------------------------


def test_feasible_is_the_programme_with_the_shapes_alone():
    rng = np.random.default_rng(11)
    for d in range(3, simp.MAX_STAR + 1):
        kinds = ("circle", "jitter", "grid")
        group = [random_star(rng, d, kinds[n % 3]) for n in range(150)]
        group = np.array([g for g in group if len(g) == d])
        x, y = group[:, :, 0], group[:, :, 1]
        eager, _ = simp._programme(simp._shapely(x, y, simp._gon(d).tri), d)
        assert np.array_equal(simp._feasible(x, y), eager), d
        assert eager.any() or d > 8


def test_two_apart_is_apart():
    rng = np.random.default_rng(5)
    for d in range(4, simp.MAX_STAR + 1):
        marked = rng.uniform(size=(500, d)) < rng.uniform(0.05, 0.5, (500, 1))
        want = [simp._apart(np.flatnonzero(row).tolist(), d) for row in marked]
        assert simp._two_apart(marked).tolist() == want


def test_sides_test_spares_only_polygons_without_a_triangulation():
    # the polygons that the test of the sides rejects are those the programme rejects
    rng = np.random.default_rng(8)
    rejected = 0
    for n in range(600):
        corners = random_star(rng, int(rng.integers(4, 10)), ("circle", "jitter", "grid")[n % 3])
        if len(corners) < 4:
            continue
        got = simp._triangulate_star(corners.tolist())
        assert got == plain_triangulation([tuple(c) for c in corners.tolist()])
        rejected += got is None
    assert rejected > 50


# --------------------------------------------------------------------------
# Stars foreseen, answers found ahead
# --------------------------------------------------------------------------


def stars_of_polygons(rng, count):
    """Star-shaped polygons about points of their own, in one point array."""
    xy, cycles = [], []
    for n in range(count):
        corners = random_star(
            rng, int(rng.integers(3, simp.MAX_STAR + 1)), ("circle", "jitter", "grid")[n % 3]
        )
        if len(corners) < 3:
            continue
        start = sum(len(c) + 1 for c in cycles)
        cycles.append(list(range(start, start + len(corners))))
        xy += corners.tolist() + [corners.mean(axis=0).tolist()]  # the centre last
    return np.array(xy), cycles


def test_expected_answers_are_the_programmes_from_every_start():
    rng = np.random.default_rng(3)
    xy, cycles = stars_of_polygons(rng, 400)
    px, py = xy[:, 0].tolist(), xy[:, 1].tolist()
    expected = simp._Expected()
    for d in range(3, simp.MAX_STAR + 1):
        group = [c for c in cycles if len(c) == d]
        if group:
            # shuffled starts: the table keeps each cycle from its smallest corner
            arr = np.array([np.roll(c, int(rng.integers(d))) for c in group])
            centres = arr.max(axis=1) + 1
            expected.add_cycles(xy, arr, centres, np.ones(len(arr), np.int64))
    found = 0
    for cycle in cycles:
        d, v = len(cycle), cycle[-1] + 1
        for r in range(d):
            order = cycle[r:] + cycle[:r]
            want = simp._triangulate_polygon([px[u] for u in order], [py[u] for u in order])
            assert as_triangles(expected.cycle(order)) == want
            # the star of v, its triangles numbered so that its set yields triangle r first
            corners = {64 * v + (i - r) % d: (v, cycle[i], cycle[(i + 1) % d]) for i in range(d)}
            star = set(sorted(corners))
            assert corners[next(iter(star))][1] == cycle[r]
            solved = simp._solve_current(v, star, corners, px, py)
            assert solved == (None if want is None else tuple(order[c] for t in want for c in t))
            assert expected.star_at(expected.at[v], v, star, corners) == solved
            found += want is not None
        assert expected.cycle(cycle[::-1]) is simp._MISSING
    assert found > 100


def test_expected_fans_are_solve_fan():
    rng = np.random.default_rng(4)
    xy, paths, centres = [], [], []
    for n in range(300):
        # a fan above the segment from a to b, v between them on it (or off it, now and then)
        d = int(rng.integers(2, simp.MAX_STAR))
        if n % 2:  # round the top of a disk
            theta = np.sort(rng.uniform(0.05, np.pi - 0.05, d - 1))[::-1]
            r = rng.uniform(0.4, 1.0, d - 1) if n % 3 else np.ones(d - 1)
            inner = np.c_[r * np.cos(theta), r * np.sin(theta)]
        else:  # the top of a rectangle, bumped
            inner = np.c_[np.linspace(1.0, -1.0, d - 1), 1.0 + rng.uniform(0, 0.3, d - 1)]
            inner[[0, -1], 1] = 1.0
        v = (0.0, 0.0) if n % 7 else (0.0, 1e-3)
        ring = [(1.0, 0.0), *inner.tolist(), (-1.0, 0.0)]
        start = len(xy)
        xy += ring + [v]
        paths.append(list(range(start, start + len(ring))))
        centres.append(start + len(ring))
    xy = np.array(xy) * 1e-3 + 7.0
    px, py = xy[:, 0].tolist(), xy[:, 1].tolist()
    expected = simp._Expected()
    for size in {len(p) for p in paths}:
        sel = [i for i, p in enumerate(paths) if len(p) == size]
        counts = np.ones(len(sel), np.int64)
        expected.add_paths(xy, np.array([paths[i] for i in sel]), np.array(centres)[sel], counts)
    went = 0
    for path, v in zip(paths, centres, strict=True):
        tris = {k: (v, path[k], path[k + 1]) for k in range(len(path) - 1)}
        want = simp._solve_fan(v, list(tris), tris, px, py)
        assert expected.fan_at(expected.at[v]) == want
        found = simp._triangulate_polygon([px[u] for u in path], [py[u] for u in path])
        assert as_triangles(expected.path(path)) == found
        went += want is not None
    assert 20 < went < len(paths)


@pytest.mark.parametrize("seed", range(3))
def test_foreseen_stars_are_those_the_removals_leave(seed):
    pts, tris, kinds, protected = grid_case(seed, 0.6)
    mesh = simp._Mesh(pts, tris, kinds, protected)
    by_point, first = mesh.by_point, mesh.first
    answers, _ = simp._initial_answers(mesh.xy, tris, mesh.fixed, by_point, first)
    # some points that go, no two in one triangle
    rows = [tuple(t) for t in tris.tolist()]
    removed, taken = [], set()
    for v in sorted(answers):
        star = around(rows, [True] * len(rows), v)
        if not taken & set(star):
            removed.append(v)
            taken |= set(star)
    assert len(removed) > 3
    news = [answers[v] for v in removed]
    reach = ~mesh.fixed
    seen = 0
    for points, x, y, count in simp._stars_after(mesh, removed, news, reach):
        for u, xs, ys, c in zip(
            points.tolist(), x.tolist(), y.tolist(), count.tolist(), strict=True
        ):
            # the triangles at u once the removals before u have been made
            before = [(w, t) for w, t in zip(removed, news, strict=True) if w < u]
            gone = {k for w, _ in before for k in around(rows, [True] * len(rows), w)}
            after = [rows[k] for k in range(len(rows)) if k not in gone]
            after += [t[q : q + 3] for _, t in before for q in range(0, len(t), 3)]
            link = [
                (b, cc) if a == u else (cc, a) if b == u else (a, b)
                for a, b, cc in after
                if u in (a, b, cc)
            ]
            assert sorted(zip(xs, ys, strict=True)) == sorted(link)
            assert c == sum(u in t for _, t in before) > 0 and reach[u]
            seen += 1
    touched = {u for w, t in zip(removed, news, strict=True) for u in t if u > w and reach[u]}
    assert seen == len(touched)


# --------------------------------------------------------------------------
# The whole
# --------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(4))
def test_simplify_is_its_passes_one_by_one_on_grids(seed):
    given = grid_case(seed, 0.5)
    got = simp.simplify(*given)
    same_mesh(got, passwise_simplify(*given))
    assert len(got[1]) < len(given[1])
    certify(grid_region(given[0]), got[0], got[1])


@pytest.mark.parametrize("shape", ["comb", "star", "five_holes", "point_holes", "spiral"])
def test_simplify_is_its_passes_one_by_one_on_stage2_meshes(shape, monkeypatch):
    region = {
        "comb": shapes.comb,
        "star": lambda: shapes.star(4, 40),
        "five_holes": shapes.five_holes,
        "point_holes": shapes.point_holes,
        "spiral": shapes.spiral,
    }[shape]()
    given = stage2(region)
    got = simp.simplify(*given)
    same_mesh(got, passwise_simplify(*given))
    # the same with every star solved in batches however few (other code paths)
    monkeypatch.setattr(simp, "_FEW", 1)
    same_mesh(simp.simplify(*given), got)
    assert len(got[1]) < len(given[1])
    certify(region, got[0], got[1])


def boundary_by_sets(tris, n):
    """:func:`simp._on_boundary` by a set of directed edges (the definition)."""
    edges = {(int(a), int(b)) for t in tris.tolist() for a, b in zip(t, t[1:] + t[:1], strict=True)}
    out = np.zeros(n, bool)
    for a, b in edges:
        if (b, a) not in edges:
            out[[a, b]] = True
    return out


@pytest.mark.parametrize(
    "tris",
    [
        [[0, 1, 2], [0, 2, 3]],  # two triangles: every point on the boundary
        [[0, 1, 2], [0, 1, 3], [2, 1, 4]],  # an edge twice the same way round
        [[0, 0, 1], [0, 1, 2]],  # a repeated corner: an edge from 0 to itself
        [[4, 4, 5], [3, 1, 2], [1, 3, 0], [2, 1, 0], [0, 3, 2]],  # and no other edge of 4's
        [[3, 1, 2], [1, 3, 0], [2, 1, 0], [0, 3, 2]],  # a closed surface: none
    ],
)
def test_boundary_points_on_odd_meshes(tris):
    tris = np.array(tris, dtype=np.int64)
    assert np.array_equal(simp._on_boundary(tris, 6), boundary_by_sets(tris, 6))


def test_boundary_points_of_no_triangles_and_of_a_stage_2_mesh():
    assert not simp._on_boundary(np.zeros((0, 3), np.int64), 4).any()
    points, tris, _, _ = assemble(nonobtuse.pack(shapes.five_holes()))
    got = simp._on_boundary(tris, len(points))
    assert np.array_equal(got, boundary_by_sets(tris, len(points)))
    # the mesh's boundary is P's: the outer ring and the five holes
    assert got.sum() > 0 and not got.all()


def test_triangles_with_a_corner_in_a_mask():
    rng = np.random.default_rng(5)
    tris = rng.integers(0, 50, (200, 3))
    mask = rng.random(50) < 0.1
    assert np.array_equal(simp.with_corner_in(mask, tris), mask[tris].any(axis=1))
