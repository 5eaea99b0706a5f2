"""Stage 2 and the collapse of a big packing in two halves of its regions
(nonobtuse.triangulation.halves.assemble_and_collapse_in_halves).

The cut applies to packings whose mesh will have SPLIT_MIN triangles or
more (a 10^4-vertex polygon's); here it is lowered so that the tests' small
packings are cut too.  Every mesh goes through the exact verifier
(test_collapse.check_mesh).
"""

from __future__ import annotations

import numpy as np
import pytest
import shapes
from hypothesis import HealthCheck, given, settings
from test_collapse import check_mesh

import nonobtuse
from nonobtuse import forked
from nonobtuse.mesh import Assembled
from nonobtuse.triangulation import halves
from nonobtuse.triangulation.assemble import assemble, assembled_with_owners


@pytest.fixture
def cut_all(monkeypatch):
    """Every packing of this test is cut, and the first half runs in a child."""
    monkeypatch.setattr(halves, "SPLIT_MIN", 0)
    monkeypatch.setattr(forked, "_two_cores", lambda: True)


def bits(mesh):
    return (
        mesh.points.tobytes(),
        mesh.triangles.tobytes(),
        list(mesh.kinds),
        mesh.centring_disks.tobytes(),
    )


def given_mask(region, n_points):
    protected = np.zeros(n_points, bool)
    protected[: region.n_vertices + len(region.points)] = True
    return protected


def shared_points(packing, half):
    """The coordinates that both halves' assembled meshes have."""
    meshes = [assemble(packing, regions=np.flatnonzero(half == h))[0] for h in (0, 1)]
    keys = [set(map(tuple, m.tolist())) for m in meshes]
    return keys[0] & keys[1]


@pytest.mark.parametrize("shape", list(shapes.MESH_PASS_SHAPES))
def test_the_halves_give_a_valid_mesh_near_the_whole_one(shape, cut_all, monkeypatch):
    region = shapes.MESH_PASS_SHAPES[shape]()
    mesh = nonobtuse.triangulate(region)
    assert isinstance(mesh.assembled, Assembled)
    before = tuple(mesh.assembled)
    after = (mesh.points, mesh.triangles, mesh.kinds)
    check_mesh(region, before, after, given_mask(region, len(before[0])))
    # the lazy assembled mesh is the whole assembly's, bit for bit
    whole = assemble(mesh.packing)
    for a, b in zip(before, whole[:3], strict=True):
        assert np.array_equal(a, b)
    # the centring disks are the whole assembly's, in region order
    assert np.array_equal(mesh.centring_disks, whole[3])
    # the seam is a big part of meshes this small; the collapse still removes most
    monkeypatch.setattr(halves, "SPLIT_MIN", 10**12)
    one = nonobtuse.triangulate(region)
    assert one.assembled is not None and not isinstance(one.assembled, Assembled)
    assert mesh.n_triangles <= 1.2 * one.n_triangles
    assert mesh.n_triangles < 2 / 3 * len(before[1])


@pytest.mark.parametrize("shape", ["comb", "five_holes", "point_holes"])
def test_every_point_the_halves_share_is_a_seam_point(shape):
    region = shapes.MESH_PASS_SHAPES[shape]()
    packing = nonobtuse.pack(region)
    half, seam = halves.cut_regions(packing) or (None, None)
    if half is None:  # too small to cut by default: cut it all the same
        table = halves._RegionTable(packing)
        half = halves._region_halves(packing, table, halves._region_triangles(table))
        seam = halves._seam_points(packing, table, half)
    assert 0 < half.sum() < len(half)
    given_points = {tuple(p) for p in packing.vertices.tolist()}
    given_points |= {tuple(p) for p in np.asarray(region.points).reshape(-1, 2).tolist()}
    shared = shared_points(packing, half)
    assert shared - given_points, "the halves share no point: the cut is not tested"
    assert shared - given_points <= {tuple(p) for p in seam.tolist()}


def test_the_halves_are_cut_along_the_long_side_at_half_the_triangles(monkeypatch):
    region = shapes.comb()  # wider than tall
    packing = nonobtuse.pack(region)
    table = halves._RegionTable(packing)
    estimate = halves._region_triangles(table)
    half = halves._region_halves(packing, table, estimate)
    # a packing this small is not cut, unless the threshold says so
    assert halves.cut_regions(packing) is None
    monkeypatch.setattr(halves, "SPLIT_MIN", int(estimate.sum()))
    got, seam = halves.cut_regions(packing)
    assert np.array_equal(got, half)
    assert np.array_equal(seam, halves._seam_points(packing, table, half))
    monkeypatch.setattr(halves, "SPLIT_MIN", int(estimate.sum()) + 1)
    assert halves.cut_regions(packing) is None
    x = np.array([r.sides[0].start[0] for r in packing.regions])
    assert x[half == 0].max() <= x[half == 1].min()
    assert abs(estimate[half == 0].sum() - estimate.sum() / 2) <= estimate.max()
    # the estimate is near the real counts
    real = np.array([len(t) for t in _region_triangle_lists(packing)])
    assert abs(real.sum() / estimate.sum() - 1) < 0.25


def _region_triangle_lists(packing):
    """Each region's triangles, from one assembly per region (small packings only)."""
    out = []
    for q in range(len(packing.regions)):
        out.append(assemble(packing, regions=[q])[1])
    return out


def test_a_child_process_and_one_process_give_the_same_bits(cut_all, monkeypatch):
    region = shapes.five_holes()
    children, real_start = [], forked._start

    def start(job):
        children.append(real_start(job))
        return children[-1]

    monkeypatch.setattr(forked, "_start", start)
    two = nonobtuse.triangulate(region)
    assert len(children) == 1 and children[0].exitcode == 0
    assert two.verify().valid
    monkeypatch.setattr(forked, "ENABLED", False)
    one = nonobtuse.triangulate(region)
    assert len(children) == 1
    assert bits(two) == bits(one)


def test_a_recorder_gets_the_whole_assembly_and_the_same_mesh(cut_all):
    from nonobtuse.frames.events import MeshSimplified, RegionTriangulated
    from nonobtuse.frames.history import ListRecorder, TimingRecorder

    region = shapes.five_holes()
    plain = nonobtuse.triangulate(region)
    rec = ListRecorder()
    recorded = nonobtuse.triangulate(region, recorder=rec)
    assert bits(recorded) == bits(plain)
    # the events build the assembled mesh: every region's triangles
    triangulated = [e for e in rec.events if isinstance(e, RegionTriangulated)]
    assert sum(len(e.triangles) for e in triangulated) == len(recorded.assembled[1])
    done = [e for e in rec.events if isinstance(e, MeshSimplified)]
    assert len(done) == 1
    assert done[0].triangles == len(plain.assembled[1]) - plain.n_triangles
    assert done[0].points == len(plain.assembled[0]) - plain.n_points
    # a recorder of the stage marks: no assembly of the whole, the same counts
    timing = TimingRecorder(stages_only=True)
    timed = nonobtuse.triangulate(region, recorder=timing)
    assert bits(timed) == bits(plain)
    assert isinstance(timed.assembled, Assembled) and timed.assembled._mesh is None
    marks = [e for e in timing.events if isinstance(e, MeshSimplified)]
    assert marks == done
    assert {"triangulation", "simplification"} <= set(timing.stage_times())


@pytest.mark.parametrize("side", [0, 1])
def test_a_cut_with_every_region_on_one_side_is_the_whole_collapse(side):
    region = shapes.five_holes()
    packing = nonobtuse.pack(region)
    half = np.full(len(packing.regions), side, np.int8)
    n_given = region.n_vertices + len(region.points)
    pts, tris, kinds, extra, sizes = halves.assemble_and_collapse_in_halves(
        packing, n_given, (half, np.zeros((0, 2)))
    )
    whole = assemble(packing)
    assert sizes == (len(whole[0]), len(whole[1]))
    from nonobtuse.triangulation import collapse as col

    want = col.collapse(*whole[:3], given_mask(region, len(whole[0])))
    for a, b in zip((pts, tris, kinds), want, strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(extra, whole[3])


def test_the_owners_of_the_centring_disks_are_their_regions():
    packing = nonobtuse.pack(shapes.five_holes())
    *_, extra, owners = assembled_with_owners(packing)
    assert len(extra) >= 1 and len(extra) == len(owners) and np.all(np.diff(owners) >= 0)
    for q in np.unique(owners).tolist():
        alone = assemble(packing, regions=[q])[3]
        assert np.array_equal(alone, extra[owners == q])


def test_regions_cannot_be_chosen_with_a_recorder():
    from nonobtuse.frames.history import ListRecorder

    packing = nonobtuse.pack(shapes.square())
    with pytest.raises(ValueError, match="regions"):
        assemble(packing, recorder=ListRecorder(), regions=[0])


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(shapes.regions(max_outer=12, max_holes=2))
def test_halves_on_random_regions(region):
    saved = halves.SPLIT_MIN, forked.ENABLED
    halves.SPLIT_MIN, forked.ENABLED = 0, False
    try:
        mesh = nonobtuse.triangulate(region)
    finally:
        halves.SPLIT_MIN, forked.ENABLED = saved
    before = tuple(mesh.assembled)
    after = (mesh.points, mesh.triangles, mesh.kinds)
    check_mesh(region, before, after, given_mask(region, len(before[0])))
    assert mesh.n_triangles <= len(before[1])
    # the points both halves' assembled meshes have are given or seam points
    packing = mesh.packing
    table = halves._RegionTable(packing)
    half = halves._region_halves(packing, table, halves._region_triangles(table))
    seam = {tuple(p) for p in halves._seam_points(packing, table, half).tolist()}
    given_points = {tuple(p) for p in before[0][: region.n_vertices + len(region.points)].tolist()}
    assert shared_points(packing, half) - given_points <= seam
