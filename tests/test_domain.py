"""Validated numeric domains, bounded placement work and the single-target optima (issue 18
parts 1-2, issue 11 item 7)."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from frontview.errors import NonFiniteError
from frontview.evaluation import ViewSpec, evaluate
from frontview.placement import front_optima, optimal_position, optimal_positions
from frontview.policies.base import front_positions
from frontview.scheduling import Plan, Planner
from frontview.world.placement import optimal_position_in
from frontview.world.region import Region


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((2.0, 1e-155), r"ViewSpec.sigma must be in \[2e-06, 2e\+06\] .*got 1e-155"),
        ((2.0, 1e300), r"ViewSpec.sigma must be in .*got 1e\+300"),
        ((1e300, 0.4), r"ViewSpec.d_opt must be in \[1e-06, 1e\+09\], got 1e\+300"),
        ((2.0, 10**400), r"ViewSpec.sigma must be a finite number, got <an integer of about 401"),
    ],
)
def test_view_spec_domain(args, match):
    with pytest.raises(ValueError, match=match):
        ViewSpec(*args)


@pytest.mark.parametrize("bad", [1e300, math.inf, -2e9])
def test_coordinates_beyond_the_extent_are_refused(bad):
    spec = ViewSpec(2.0, 0.4)
    with pytest.raises(NonFiniteError, match=r"targets must be (finite|within \+-1e\+09)"):
        evaluate([0.0, 0.0], [bad, 0.0, 0.0], spec)
    with pytest.raises(NonFiniteError, match=r"robots must be (finite|within)"):
        Planner(spec).plan([[bad, 0.0]], [[0.0, 0.0, 0.0]])
    with pytest.raises(NonFiniteError, match=r"targets must be (finite|within)"):
        optimal_position([[0.0, 0.0, 0.0], [bad, 0.0, 0.0]], spec)


def test_optimal_position_inside_a_short_max_range():
    # hand calculation: on the ray in front, E = exp(-0.5 ((1.5 - 2) / 0.4)^2) = exp(-0.78125)
    spec = ViewSpec(2.0, 0.4, max_range=1.5)
    p = optimal_position([0.0, 0.0, 0.0], spec)
    assert p.score == pytest.approx(math.exp(-0.78125), rel=1e-12)  # was 0 (at d_opt)
    np.testing.assert_allclose(p.position, [1.5, 0.0], atol=1e-12)
    # independent brute force: a polar scan of the disc of radius max_range
    r = np.linspace(0.0, 1.5, 601)[1:]
    a = np.linspace(-math.pi, math.pi, 721)
    pts = np.stack(np.meshgrid(r, a), axis=-1)
    grid = np.stack([pts[..., 0] * np.cos(pts[..., 1]), pts[..., 0] * np.sin(pts[..., 1])], -1)
    best = float(np.max(evaluate(grid, [0.0, 0.0, 0.0], spec)))
    assert best <= p.score + 1e-12 and best == pytest.approx(p.score, abs=1e-9)


@pytest.mark.parametrize("spec", [ViewSpec(2.0, 0.4), ViewSpec(2.0, 0.4, max_range=1.5),
                                  ViewSpec(2.0, 0.4, max_range=3.0, facing_offset=0.7)])
def test_the_three_single_target_optima_agree(spec):
    target = np.array([[1.0, -2.0, 0.3]])
    closed = optimal_position(target[0], spec)
    policies = front_positions(target, spec)
    batch = optimal_positions(target[None], spec)
    open_region = Region(boundary=[[-20, -20], [20, -20], [20, 20], [-20, 20]])
    region = optimal_position_in(open_region, target[0], spec)
    want = math.exp(-0.5 * ((min(2.0, spec.max_range or 2.0) - 2.0) / 0.4) ** 2)  # by hand
    for score in (closed.score, batch.scores[0], region.score):
        assert score == pytest.approx(want, rel=1e-9)
    for pos in (policies[0], batch.positions[0], region.position):
        np.testing.assert_allclose(pos, closed.position, atol=1e-6)


def test_front_optima_never_rounds_beyond_max_range():
    spec = ViewSpec(2.0, 0.4, max_range=1.5)
    rng = np.random.default_rng(0)
    tg = np.column_stack([rng.uniform(-1e8, 1e8, (500, 2)), rng.uniform(-7, 7, 500)])
    _, scores = front_optima(tg, spec)
    assert np.all(scores > 0.45)


def test_many_targets_are_placed_within_a_budget():
    rng = np.random.default_rng(1)
    started = time.perf_counter()
    p = optimal_position(rng.uniform(0, 1, (1000, 3)), ViewSpec(2.0, 0.4))  # was out of memory
    assert time.perf_counter() - started < 10 and np.all(np.isfinite(p.position))


def test_coincident_targets_take_linear_time():
    spec = ViewSpec(2.0, 0.4, fov=1.0)
    started = time.perf_counter()
    plan = Planner(spec).plan([[0.0, 0.0]], np.zeros((100, 3)))  # was > 20 s
    assert time.perf_counter() - started < 5
    assert plan.groups == (tuple(range(100)),) and plan.scores[0] == pytest.approx(1.0)
    near = np.random.default_rng(2).normal(0.0, 1e-9, (100, 3))
    assert len(Planner(spec).plan([[0.0, 0.0]], near).groups) == 1


def test_previous_plan_with_huge_counts_does_not_allocate():
    with pytest.raises(ValueError, match=r"plan.n_robots must be an integer in \[0, 1000000\]"):
        Plan.from_dict({"groups": [], "goals": [], "scores": [], "assignment": [],
                        "n_robots": 10**12, "n_targets": 0})


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"duration": 1e300, "dt": 1e-300}, r"SimConfig\.duration must be at most 1e\+08 steps"),
    ({"duration": 10.0, "dt": 1e-9}, r"SimConfig\.duration must be at most 1e\+08 steps"),
    ({"duration": 1.0, "dt": 0.02, "plan_dt": 1e300}, r"SimConfig\.plan_dt must be at most"),
])
def test_runs_are_bounded_in_steps(kwargs, match):
    from frontview.config import SimConfig
    from frontview.errors import ParameterError

    with pytest.raises(ParameterError, match=match):
        SimConfig(**kwargs)
