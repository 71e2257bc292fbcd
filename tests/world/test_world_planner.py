"""The planner's ``placer`` hook: region-aware grouping and placement (issue 5)."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import ViewSpec, optimal_positions
from frontview.errors import PlanningError
from frontview.scheduling import Planner
from frontview.world import Region, evaluate_visible, line_of_sight, optimal_positions_in

SPEC = ViewSpec(2.0, 0.4)
WALL = Region(boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
              obstacles=[[[-0.3, -4], [0.3, -4], [0.3, 4], [-0.3, 4]]])


def targets_of(seed, k, size=12.0):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(0, size, k), rng.uniform(0, size, k),
                            rng.uniform(-np.pi, np.pi, k)])


@given(st.integers(0, 10_000), st.integers(1, 9))
@settings(max_examples=25)
def test_the_open_plane_placer_reproduces_the_default_planner(seed, k):
    tg = targets_of(seed, k)
    robots = np.random.default_rng(seed + 1).uniform(0, 12, (5, 2))
    a = Planner(SPEC).plan(robots, tg)
    b = Planner(SPEC, placer=optimal_positions).plan(robots, tg)
    assert a.groups == b.groups
    np.testing.assert_array_equal(a.assignment, b.assignment)
    # singletons: closed form (default) against the numeric optimum (placer), both d_opt ahead
    np.testing.assert_allclose(a.goals, b.goals, atol=1e-6)
    np.testing.assert_allclose(a.scores, b.scores, atol=1e-9)


def test_a_wall_between_two_targets_splits_their_group():
    # side by side, 2 m apart, facing +y: in the open one camera at about (0, 1.75) sees
    # both; a wall along x = 0 hides each from the other side, so each needs its own camera,
    # d_opt in front of it
    two = [[-1.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]]
    open_plan = Planner(SPEC).plan([[0.0, 3.0], [2.0, 3.0]], two)
    assert open_plan.groups == ((0, 1),)
    placer = functools.partial(optimal_positions_in, WALL, clearance=0.1)
    plan = Planner(SPEC, placer=placer).plan([[0.0, 3.0], [2.0, 3.0]], two)
    assert plan.groups == ((0,), (1,))
    np.testing.assert_allclose(plan.goals, [[-1.0, 2.0], [1.0, 2.0]], atol=1e-6)
    np.testing.assert_allclose(plan.scores, [1.0, 1.0])


def test_an_obstacle_on_the_best_spot_moves_the_goal_to_the_best_free_point():
    # a box covers the unconstrained optimum (0, 2) of a target at the origin facing +y
    box = Region(boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
                 obstacles=[[[-3, 1.4], [3, 1.4], [3, 3], [-3, 3]]])
    placer = functools.partial(optimal_positions_in, box, clearance=0.1)
    plan = Planner(SPEC, placer=placer).plan([[4.0, 4.0]], [[0.0, 0.0, np.pi / 2]])
    goal, score = plan.goals[0], plan.scores[0]
    assert box.is_free(goal, clearance=0.1 - 1e-9)
    # brute force: the best of a 1 cm grid of free points (0.1 m clear) that see the target
    xs, ys = np.meshgrid(np.arange(-4.0, 4.0, 0.01), np.arange(-1.0, 1.5, 0.01))
    grid = np.stack([xs.ravel(), ys.ravel()], axis=-1)
    # and the edge of the free set 0.1 m before the box, where the optimum lies
    edge = np.column_stack([np.arange(-4.0, 4.0, 0.001), np.full(8000, 1.3 - 1e-9)])
    grid = np.concatenate([grid, edge])
    grid = grid[box.is_free(grid, clearance=0.1)]
    best = evaluate_visible(grid, [0.0, 0.0, np.pi / 2], SPEC, box).max()
    assert best - 1e-4 <= score <= best + 1e-4  # the edge's resolution
    assert score < 0.9  # well below the open plane's 1: the box is in the way


@given(st.integers(0, 10_000))
@settings(max_examples=15)
def test_placements_are_free_and_see_their_group(seed):
    rng = np.random.default_rng(seed)
    region = Region(boundary=[[0, 0], [12, 0], [12, 10], [0, 10]],
                    obstacles=[[[3, 3], [4, 3], [4, 7], [3, 7]], [[7, 1], [9, 1], [9, 2], [7, 2]],
                               [[7, 6], [8, 6], [8, 9], [7, 9]]])
    tg = np.column_stack([region.sample_free(6, seed=rng, clearance=0.2),
                          rng.uniform(-np.pi, np.pi, 6)])
    placer = functools.partial(optimal_positions_in, region, clearance=0.15)
    plan = Planner(ViewSpec(1.5, 0.3), placer=placer).plan(rng.uniform(0, 10, (6, 2)), tg)
    assert sorted(t for g in plan.groups for t in g) == list(range(6))
    for group, goal, score in zip(plan.groups, plan.goals, plan.scores, strict=True):
        if score > 0:
            assert region.is_free(goal, clearance=0.15 - 1e-9)
            assert np.all(line_of_sight(goal, tg[list(group), :2], region))
        if len(group) > 1:  # step 2 only keeps good, unique shared views
            assert score >= 0.5


def test_the_placer_must_be_callable():
    with pytest.raises(PlanningError, match=r"Planner.placer must be a placement function or "
                                            r"None, got 3"):
        Planner(SPEC, placer=3)


def test_no_targets_with_a_placer():
    placer = functools.partial(optimal_positions_in, WALL, clearance=0.1)
    plan = Planner(SPEC, placer=placer).plan([[0.0, 3.0]], np.zeros((0, 3)))
    assert plan.groups == () and plan.released == (0,)


@given(st.integers(0, 10_000))
@settings(max_examples=10)
def test_handing_the_open_plane_optima_to_the_placer_changes_nothing(seed):
    # the planner passes its open-plane placements to the region search (computed once);
    # the same search behind a plain wrapper gets none and computes them itself (the open
    # plane's Newton steps run while any row of a batch moves: optima agree to ~1e-9)
    rng = np.random.default_rng(seed)
    region = Region(boundary=[[0, 0], [12, 0], [12, 10], [0, 10]],
                    obstacles=[[[3, 3], [4, 3], [4, 7], [3, 7]], [[7, 6], [8, 6], [8, 9], [7, 9]]])
    tg = np.column_stack([region.sample_free(8, seed=rng, clearance=0.2),
                          rng.uniform(-np.pi, np.pi, 8)])
    robots = rng.uniform(0, 10, (8, 2))
    placer = functools.partial(optimal_positions_in, region, clearance=0.15)
    calls = []

    def wrapped(groups, spec, **kwargs):
        calls.append(sorted(kwargs))
        return placer(groups, spec, **kwargs)

    a = Planner(SPEC, placer=placer).plan(robots, tg)
    b = Planner(SPEC, placer=wrapped).plan(robots, tg)
    assert a.groups == b.groups and np.array_equal(a.unique, b.unique)
    assert a.goals == pytest.approx(b.goals, abs=1e-6)
    assert a.scores == pytest.approx(b.scores, abs=1e-9)
    assert all(kw == ["unique_rtol"] for kw in calls)


def test_only_the_region_search_is_handed_the_open_plane_optima():
    from frontview.scheduling.planner import _takes_unconstrained

    assert _takes_unconstrained(functools.partial(optimal_positions_in, WALL, clearance=0.1))
    assert _takes_unconstrained(optimal_positions_in)
    assert not _takes_unconstrained(optimal_positions)
    assert not _takes_unconstrained(lambda groups, spec, **kw: optimal_positions(groups, spec))
