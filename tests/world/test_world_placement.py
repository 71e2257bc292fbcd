"""Placement inside the region: hand-computed shadow optimum, open-world agreement, invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from _world_layouts import random_region
from hypothesis import example, given, settings
from hypothesis import strategies as st

from frontview import (
    Placement,
    PlacementBatch,
    ViewSpec,
    evaluate_combined,
    optimal_position,
    optimal_positions,
)
from frontview.errors import InputShapeError, ParameterError
from frontview.world.placement import optimal_position_in, optimal_positions_in
from frontview.world.region import Region

SPEC = ViewSpec(2.0, 0.4)
# a 1 m x 0.4 m wall between the target at the origin (facing +y) and its optimum (0, 2)
SHADOW = Region(
    boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
    obstacles=[[[-0.5, 0.8], [0.5, 0.8], [0.5, 1.2], [-0.5, 1.2]]],
)
OPEN = Region(boundary=[[-60, -60], [60, -60], [60, 60], [-60, 60]])


def sees(region: Region, camera: np.ndarray, targets: np.ndarray, tol: float = 1e-9) -> bool:
    """Brute force: every camera-target segment lies in the free space (grown by tol)."""
    lines = shapely.linestrings([[camera, t[:2]] for t in targets])
    return bool(shapely.covers(region.free_space.buffer(tol), lines).all())


def test_shadow_edge_optimum_by_hand():
    # The shadow is bounded by the rays through the near corners (+-0.5, 0.8), at angle
    # alpha = atan2(0.8, 0.5) from the x-axis. On those rays E_dist peaks at r = d_opt = 2 and
    # E_facing = 0.5 (1 + sin alpha) = 0.5 (1 + 0.8 / sqrt(0.89)); turning away from the shadow
    # only lowers E_facing, so the optimum is (+-2 cos alpha, 2 sin alpha), two equal maxima.
    p = optimal_position_in(SHADOW, [0.0, 0.0, math.pi / 2], SPEC)
    assert isinstance(p, Placement)
    assert p.score == pytest.approx(0.5 * (1 + 0.8 / math.sqrt(0.89)), abs=1e-7)
    corner_ray = np.array([0.5, 0.8]) / math.sqrt(0.89)
    assert np.abs(p.position) == pytest.approx(2.0 * corner_ray, abs=1e-5)
    assert p.unique is False and len(p.maxima) == 2
    assert p.maxima[:, 0] == pytest.approx([-p.maxima[1, 0], -p.maxima[0, 0]], abs=1e-5)
    assert p.method == "visible-search" and p.converged


def test_shadow_optimum_beats_a_fine_brute_force_grid():
    target = np.array([[0.0, 0.0, math.pi / 2]])
    p = optimal_position_in(SHADOW, target, SPEC)
    xs = np.linspace(-3, 3, 241)  # 2.5 cm spacing
    grid = np.stack(np.meshgrid(xs, xs), axis=-1).reshape(-1, 2)
    ok = shapely.covers(SHADOW.free_space, shapely.linestrings(
        np.stack([grid, np.broadcast_to(target[0, :2], grid.shape)], axis=1)))
    best = float(np.where(ok, evaluate_combined(grid, target, SPEC), 0.0).max())
    assert best <= p.score + 1e-12
    # grid points stand up to 2.5 cm inside the shadow edge, where E falls by about
    # dE/dn ~ 0.5 cos(alpha) / d_opt ~ 0.13 per metre: within 5e-3 of the optimum
    assert best > p.score - 5e-3


@pytest.mark.parametrize("seed", range(40))
def test_open_world_matches_unconstrained_placement(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 4))
    targets = np.column_stack([rng.uniform(-2, 2, (k, 2)), rng.uniform(-math.pi, math.pi, k)])
    free = optimal_position(targets, SPEC)
    inside = optimal_position_in(OPEN, targets, SPEC)
    assert inside.score == pytest.approx(free.score, abs=1e-9)
    assert inside.position == pytest.approx(free.position, abs=1e-6)
    if free.score > 1e-3:
        assert inside.unique == free.unique


def test_mirror_maxima_are_not_unique():
    # two targets facing each other: two mirror-image optima (as the unconstrained placement)
    p = optimal_position_in(OPEN, [[-1, 0, 0.0], [1, 0, math.pi]], SPEC)
    assert p.unique is False
    assert len(p.maxima) == 2
    assert p.maxima_scores[0] == pytest.approx(p.maxima_scores[1], abs=1e-9)


def test_wall_between_targets_is_infeasible():
    # a wall from floor to ceiling splits S in two: nothing sees both targets
    split = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
                   obstacles=[[[4.9, 0], [5.1, 0], [5.1, 6], [4.9, 6]]])
    targets = [[3.0, 3.0, 0.0], [7.0, 3.0, math.pi]]
    p = optimal_position_in(split, targets, SPEC)
    assert p.method == "infeasible" and p.score == 0.0 and not p.unique
    assert split.is_free(p.position)
    batch = optimal_positions_in(split, [targets], SPEC)
    assert batch.extra["feasible"].tolist() == [False]


def test_clearance_keeps_the_camera_off_the_wall():
    # a full-height wall at x = 3 east of a target at (1, 2) facing +x: its optimum (3, 2) is on
    # the wall; 0.3 m clearance confines the camera to x <= 2.7, where the best points are two
    # mirror images on that line (found here by a brute-force 1-D scan of x = 2.7)
    room = Region(boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
                  obstacles=[[[3, 0], [5, 0], [5, 4], [3, 4]]])
    target = np.array([[1.0, 2.0, 0.0]])
    p = optimal_position_in(room, target, SPEC, clearance=0.3)
    assert room.wall_distance(p.position) >= 0.3 - 1e-9
    ys = np.linspace(0.3, 3.7, 340_001)
    line = np.column_stack([np.full_like(ys, 2.7), ys])
    e = np.asarray(evaluate_combined(line, target, SPEC))
    assert p.position[0] == pytest.approx(2.7, abs=1e-6)
    assert p.score == pytest.approx(e.max(), abs=1e-8)
    assert abs(p.position[1] - 2.0) == pytest.approx(abs(ys[e.argmax()] - 2.0), abs=1e-4)
    assert not p.unique and len(p.maxima) == 2


def test_batch_matches_single_groups():
    region = random_region(11)
    rng = np.random.default_rng(3)
    pts = region.sample_free(6, seed=2)
    groups = np.zeros((3, 2, 3))
    groups[:, :, :2] = pts.reshape(3, 2, 2)
    groups[:, :, 2] = rng.uniform(-math.pi, math.pi, (3, 2))
    mask = np.array([[True, True], [True, False], [True, True]])
    batch = optimal_positions_in(region, groups, SPEC, mask=mask)
    assert isinstance(batch, PlacementBatch) and len(batch) == 3
    for b in range(3):
        single = optimal_position_in(region, groups[b][mask[b]], SPEC)
        assert batch.scores[b] == pytest.approx(single.score, abs=1e-9)
        assert batch.positions[b] == pytest.approx(single.position, abs=1e-9)


@settings(max_examples=30)
@given(st.integers(0, 100_000), st.integers(1, 3), st.sampled_from([0.0, 0.2]))
@example(1049, 1, 0.2)  # a better grid point next to a convex corner, outside is_free
def test_placements_are_free_and_see_their_targets(seed, k, clearance):
    region = random_region(seed)
    rng = np.random.default_rng(seed)
    pos = region.sample_free(k, seed=seed)
    targets = np.column_stack([pos, rng.uniform(-math.pi, math.pi, k)])
    p = optimal_position_in(region, targets, SPEC, clearance=clearance)
    # never inside an obstacle or outside S, and clear of the walls by the clearance
    assert region.outer.covers(shapely.Point(p.position))
    assert not any(shapely.Polygon(o).contains(shapely.Point(p.position)) for o in region.obstacles)
    assert region.wall_distance(p.position) >= clearance - 1e-9
    if p.method != "infeasible":
        assert sees(region, p.position, targets)
        direct = float(evaluate_combined(p.position, targets, SPEC))
        assert p.score == pytest.approx(direct, abs=1e-12)
        # no feasible point of a coarse brute-force grid (spacing sigma) does clearly better
        xmin, ymin, xmax, ymax = region.bounds
        xs, ys = np.arange(xmin, xmax, 0.4), np.arange(ymin, ymax, 0.4)
        grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        # feasible as the placement defines it: Region.is_free's mitred erosion, which is
        # conservative next to convex obstacle corners (exact distance >= clearance there
        # is not enough; seed 1049 has a better grid point in such a corner)
        grid = grid[np.asarray(region.is_free(grid, clearance=clearance))]
        ok = np.ones(len(grid), dtype=bool)
        for t in targets:
            ok &= shapely.covers(region.free_space, shapely.linestrings(
                np.stack([grid, np.broadcast_to(t[:2], grid.shape)], axis=1)))
        best = float(np.where(ok, evaluate_combined(grid, targets, SPEC), 0.0).max(initial=0.0))
        # (optima in a corner of S are reached to within the search tolerance, 1e-7 d_opt)
        assert p.score >= best - 1e-6
    else:
        assert p.score == 0.0


def test_fov_limits_the_group():
    # two targets 3 m apart facing +y: with a 60-degree image the camera must stand back
    spec = ViewSpec(2.0, 0.4, fov=math.pi / 3)
    targets = np.array([[-1.5, 0.0, math.pi / 2], [1.5, 0.0, math.pi / 2]])
    p = optimal_position_in(OPEN, targets, spec)
    bearings = np.arctan2(targets[:, 1] - p.position[1], targets[:, 0] - p.position[0])
    assert abs(bearings[0] - bearings[1]) <= math.pi / 3 + 1e-9
    assert p.score == pytest.approx(float(evaluate_combined(p.position, targets, spec)), abs=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"unique_rtol": 1.0}, ValueError, r"unique_rtol must be in \[0, 1\), got 1\.0"),
        ({"clearance": -0.1}, ValueError, r"clearance must be a finite number >= 0, got -0\.1"),
        ({"spacing": 0.0}, ValueError, r"spacing must be a finite number > 0, got 0\.0"),
        ({"n_starts": 0}, ValueError, r"n_starts must be an integer >= 1, got 0"),
    ],
)
def test_option_validation(kwargs, error, match):
    with pytest.raises(error, match=match):
        optimal_position_in(SHADOW, [0.0, 0.0, 0.0], SPEC, **kwargs)


def test_shape_validation():
    with pytest.raises(InputShapeError, match=r"targets must have shape \(K, 3\) with K >= 1"):
        optimal_position_in(SHADOW, np.zeros((0, 3)), SPEC)
    with pytest.raises(InputShapeError, match=r"targets must have shape \(B, K, 3\)"):
        optimal_positions_in(SHADOW, np.zeros((2, 3)), SPEC)
    with pytest.raises(InputShapeError, match=r"mask must have shape \(1, 2\)"):
        optimal_positions_in(SHADOW, np.zeros((1, 2, 3)), SPEC, mask=[True, False])
    with pytest.raises(InputShapeError, match=r"mask\[0\] selects no target"):
        optimal_positions_in(SHADOW, np.zeros((1, 2, 3)), SPEC, mask=[[False, False]])


def _ascends_to(region, targets, spec, clearance, start, best, n=200):
    """Whether the straight segment from ``start`` to ``best`` is feasible and eq. (5) never
    falls along it: then ``start`` is no maximum of the feasible set (an unfinished climb)."""
    line = np.linspace(start, best, n)
    ok = np.asarray(region.is_free(line, clearance=clearance))
    for t in targets:
        ok &= shapely.covers(region.free_space.buffer(1e-9), shapely.linestrings(
            np.stack([line, np.broadcast_to(t[:2], line.shape)], axis=1)))
    e = np.asarray(evaluate_combined(line, targets, spec))
    return bool(ok.all() and (np.diff(e) >= -1e-12).all())


@pytest.mark.parametrize("seed", range(8))
def test_shortcut_matches_the_full_search(seed):
    # "auto" against "search" on random groups: never a worse score, always feasible, and
    # where uniqueness differs the search's runner-up is an unfinished climb, not a maximum
    region = random_region(seed)
    rng = np.random.default_rng(seed)
    spec = [SPEC, ViewSpec(1.0, 0.2), ViewSpec(2.0, 0.4, fov=math.pi / 2)][seed % 3]
    clearance = [0.0, 0.1, 0.2][seed % 3]
    shortcuts = 0
    for k in (1, 2, 3):
        centre = region.sample_free(6, seed=seed + 10 * k)
        pts = centre[:, None] + rng.normal(0.0, 0.6 * spec.d_opt, (6, k, 2)) * (k > 1)
        pts[:, 0] = centre
        pts = pts[np.asarray(region.is_free(pts.reshape(-1, 2))).reshape(6, k).all(axis=1)]
        groups = np.concatenate([pts, rng.uniform(-math.pi, math.pi, (len(pts), k, 1))], -1)
        if not len(groups):
            continue
        auto = optimal_positions_in(region, groups, spec, clearance=clearance)
        shortcuts += int(auto.extra["shortcut"].sum())
        for b, targets in enumerate(groups):
            full = optimal_position_in(region, targets, spec, clearance=clearance,
                                       method="search")
            assert auto.scores[b] >= full.score - 1e-6
            if auto.extra["feasible"][b]:
                assert region.is_free(auto.positions[b], clearance=clearance)
                assert sees(region, auto.positions[b], targets)
            if bool(auto.unique[b]) != full.unique:
                assert auto.unique[b] and auto.extra["shortcut"][b]
                ties = full.maxima[1:][full.maxima_scores[1:] >= 0.95 * full.score]
                assert all(_ascends_to(region, targets, spec, clearance, q, full.position)
                           for q in ties)
    # (seed 2: 17 obstacles in 7.6 m x 7.8 m and 0.2 m clearance leave no optimum free)
    assert shortcuts > 0 or seed == 2


def test_shortcut_on_open_ground_is_the_open_plane_optimum():
    rng = np.random.default_rng(4)
    groups = np.concatenate([rng.uniform(-2, 2, (20, 2, 2)),
                             rng.uniform(-math.pi, math.pi, (20, 2, 1))], axis=-1)
    free = optimal_positions(groups, SPEC)
    auto = optimal_positions_in(OPEN, groups, SPEC)
    # every open-plane-unique optimum is taken as it is, bit for bit
    assert np.array_equal(auto.extra["shortcut"], free.unique & (free.scores >= 0.01))
    sure = auto.extra["shortcut"]
    assert np.array_equal(auto.positions[sure], free.positions[sure])
    assert np.array_equal(auto.scores[sure], free.scores[sure])
    # handing the open-plane placements over gives the same answer
    given_free = optimal_positions_in(OPEN, groups, SPEC, unconstrained=free)
    assert np.array_equal(given_free.positions, auto.positions)
    assert np.array_equal(given_free.unique, auto.unique)


def test_a_shadow_across_the_band_leaves_a_second_maximum():
    # a 0.1 m post 1 m from the target, 12 degrees off its facing direction: its shadow cuts
    # the band of near ties around (0, 2); beyond it, on the shadow's far edge (about 15
    # degrees off), E_facing = 0.5 (1 + cos 15 deg) ~ 0.98 > 0.95: two placements nearly tie
    c = np.array([math.sin(math.radians(12)), math.cos(math.radians(12))])
    post = Region(boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
                  obstacles=[c + 0.05 * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])])
    target = [[0.0, 0.0, math.pi / 2]]
    for method in ("auto", "search"):
        p = optimal_position_in(post, target, SPEC, method=method)
        assert p.score == pytest.approx(1.0, abs=1e-9)
        assert p.position == pytest.approx([0.0, 2.0], abs=1e-5)
        assert p.unique is False, method
    assert not optimal_positions_in(post, [target], SPEC).extra["shortcut"][0]


def test_a_wall_clipping_the_band_leaves_the_optimum_unique():
    # a box just beyond (0, 2) cuts the outer rim of the band but leaves it in one piece,
    # with E rising towards (0, 2) everywhere in it: no second maximum, no search needed
    wall = Region(boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
                  obstacles=[[[-0.3, 2.08], [0.3, 2.08], [0.3, 2.3], [-0.3, 2.3]]])
    target = [[0.0, 0.0, math.pi / 2]]
    batch = optimal_positions_in(wall, [target], SPEC)
    assert batch.extra["shortcut"].tolist() == [True]
    assert batch.unique.tolist() == [True]
    assert batch.positions[0] == pytest.approx([0.0, 2.0], abs=1e-12)
    full = optimal_position_in(wall, target, SPEC, method="search")
    assert full.unique and full.score == pytest.approx(1.0, abs=1e-9)


def test_method_and_unconstrained_validation():
    with pytest.raises(ValueError, match=r"method must be one of auto, search, got 'fast'"):
        optimal_position_in(SHADOW, [0.0, 0.0, 0.0], SPEC, method="fast")
    free = optimal_positions([[[0.0, 0.0, 0.0]]], SPEC)
    with pytest.raises(ValueError, match=r"unconstrained must be a PlacementBatch of the 2 "):
        optimal_positions_in(SHADOW, np.zeros((2, 1, 3)), SPEC, unconstrained=free)


@pytest.mark.parametrize("spec", [ViewSpec(2.0, 0.4, max_range=1.5),
                                  ViewSpec(2.0, 0.4, facing_offset=0.7)])
def test_shortcut_with_a_short_range_or_a_facing_offset(spec):
    # the band's sector follows max_range (the annulus ends there) and the facing offset
    room = Region(boundary=[[-4, -4], [4, -4], [4, 4], [-4, 4]],
                  obstacles=[[[1.5, 1.5], [2.5, 1.5], [2.5, 2.5], [1.5, 2.5]]])
    targets = np.array([[[0.0, 0.0, 0.3]], [[-1.0, -1.0, 2.0]]])
    auto = optimal_positions_in(room, targets, spec)
    full = optimal_positions_in(room, targets, spec, method="search")
    assert auto.extra["shortcut"].all()
    assert auto.scores == pytest.approx(full.scores, abs=1e-9)
    assert auto.positions == pytest.approx(full.positions, abs=1e-5)
    # one maximum each (straight in front); the search's climbs stall on the max_range
    # circle, where E jumps to 0, and may report a stalled point as a near tie there
    assert auto.unique.tolist() == [True, True]
    if spec.max_range is None:
        assert full.unique.tolist() == [True, True]


@pytest.mark.parametrize("size", [1, 2])
def test_without_settling_uniqueness_the_placements_are_the_same(size):
    # the planner's one-target groups: a feasible open-plane optimum is taken as it is
    n_skipped = 0
    for seed in range(8):
        region = random_region(seed)
        rng = np.random.default_rng(seed)
        centre = region.sample_free(40, seed=seed)
        spread = rng.normal(0.0, 0.8, (40, size, 2)) * (np.arange(size) > 0)[:, None]
        pts = centre[:, None, :] + spread
        ok = np.asarray(region.is_free(pts.reshape(-1, 2))).reshape(40, size).all(axis=1)
        tg = np.concatenate([pts[ok], rng.uniform(-math.pi, math.pi, (int(ok.sum()), size, 1))],
                            axis=-1)
        full = optimal_positions_in(region, tg, SPEC, clearance=0.1)
        fast = optimal_positions_in(region, tg, SPEC, clearance=0.1, settle_unique=False)
        np.testing.assert_allclose(fast.scores, full.scores, rtol=0, atol=1e-9)
        np.testing.assert_allclose(fast.positions, full.positions, atol=1e-6)
        assert not (fast.unique & ~full.unique).any()  # unique only where proven
        # p* feasible but its uniqueness unsettled: kept without a search
        kept = ~fast.extra["shortcut"] & (fast.positions == fast.extra["unconstrained"]).all(-1)
        assert not fast.unique[kept].any()
        n_skipped += int(kept.sum())
    assert n_skipped > 0  # some groups left the search out


def test_settle_unique_must_be_a_flag():
    with pytest.raises(ParameterError, match="settle_unique"):
        optimal_positions_in(Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]]),
                             [[[2.0, 2.0, 0.0]]], SPEC, settle_unique="no")
