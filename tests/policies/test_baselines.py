"""Each baseline on hand-made scenes, the shared plan helpers and the registry."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import ViewSpec
from frontview.errors import ParameterError, PlanningError, UnknownNameError
from frontview.evaluation import evaluate
from frontview.policies import (
    POLICIES,
    AcmommtPolicy,
    NearestPolicy,
    PaperOptions,
    PolicyContext,
    StaticPolicy,
    TeamPlan,
    make_policy,
    plan_from_observer,
    predict_target_poses,
    register_policy,
    static_layout,
)
from frontview.policies.registry import option_names
from frontview.policies.static import assign_stations
from frontview.rng import make_rng
from frontview.scheduling import EnergyRule, Planner
from frontview.targets import RandomWalk

SPEC = ViewSpec(0.6, 0.12)
UP = np.pi / 2


# --- nearest -------------------------------------------------------------------------------

def test_nearest_gives_each_target_its_closest_free_robot():
    # goals are 0.6 m in front (+y) of each target: (0, 0.6) and (3, 0.6)
    targets = [[0.0, 0.0, UP], [3.0, 0.0, UP]]
    plan = NearestPolicy(spec=SPEC).plan([[2.9, 1.0], [0.2, 1.0]], targets)
    assert plan.observer().tolist() == [1, 0]
    np.testing.assert_allclose(plan.robot_goals(), [[3.0, 0.6], [0.0, 0.6]], atol=1e-12)
    assert plan.exact is False and plan.policy == "nearest"


def test_nearest_with_fewer_robots_serves_the_closest_pair():
    # one robot at (2.8, 0.6): 0.2 m from target 1's goal, 2.8 m from target 0's
    plan = NearestPolicy(spec=SPEC).plan([[2.8, 0.6]], [[0.0, 0.0, UP], [3.0, 0.0, UP]])
    assert plan.observer().tolist() == [-1, 0]
    assert plan.unobserved == (0,)


def test_nearest_hysteresis_keeps_the_incumbent():
    targets = [[0.0, 0.0, UP]]  # goal (0, 0.6)
    robots = [[1.0, 0.6], [0.0, 1.5]]  # distances 1.0 and 0.9
    first = NearestPolicy(spec=SPEC, hysteresis=0.0).plan(robots, targets)
    assert first.observer().tolist() == [1]
    held = NearestPolicy(spec=SPEC, hysteresis=0.2).plan(robots, targets, previous=held_by(0))
    # incumbent robot 0 pays 0.8 * 1.0 = 0.8 < 0.9: it keeps the target
    assert held.observer().tolist() == [0]
    switch = NearestPolicy(spec=SPEC, hysteresis=0.05).plan(robots, targets,
                                                            previous=held_by(0))
    assert switch.observer().tolist() == [1]  # 0.95 > 0.9: the challenger wins


def held_by(robot):
    return TeamPlan(groups=((0,),), goals=[[0.0, 0.6]], scores=[1.0], unique=[True],
                    assignment=[robot], n_robots=2, n_targets=1)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"hysteresis": 1.0}, r"NearestPolicy.hysteresis must be in \[0, 1\), got 1.0"),
    ({"hysteresis_distance": -1.0}, r"NearestPolicy.hysteresis_distance must be >= 0"),
    ({"spec": "view"}, "NearestPolicy.spec must be a ViewSpec"),
])
def test_nearest_validation(kwargs, match):
    with pytest.raises(PlanningError, match=match):
        NearestPolicy(**{"spec": SPEC, **kwargs})


# --- static --------------------------------------------------------------------------------

def test_static_cameras_stay_and_targets_go_to_the_best_view():
    stations = [[0.0, 0.6], [0.0, -0.6], [5.0, 5.0]]
    policy = StaticPolicy(spec=SPEC, positions=stations)
    # robots already on their stations; target faces +y: robot 0 sees E = 1, robot 1 E = 0
    plan = policy.plan(stations, [[0.0, 0.0, UP]])
    assert plan.observer().tolist() == [0]
    np.testing.assert_allclose(plan.robot_goals(), stations)
    # in transit the goals are still the stations
    moved = policy.plan([[1.0, 1.0], [0.0, -0.6], [4.0, 4.0]], [[0.0, 0.0, UP]])
    np.testing.assert_allclose(moved.robot_goals(), stations)


def test_static_without_stations_never_moves_and_skips_dead_cameras():
    robots = [[0.0, 0.6], [0.0, -0.6]]
    plan = StaticPolicy(spec=SPEC).plan(robots, [[0.0, 0.0, UP]], available=[False, True])
    assert plan.observer().tolist() == [1]  # robot 0 sees best but its battery is empty
    goals = plan.robot_goals()
    assert np.all(np.isnan(goals[0])) and goals[1].tolist() == [0.0, -0.6]


def test_static_station_count_must_match():
    with pytest.raises(PlanningError, match="StaticPolicy has 1 stations for 2 robots"):
        StaticPolicy(spec=SPEC, positions=[[0.0, 0.0]]).plan([[0, 0], [1, 1]], [[0, 0, 0]])


def objective(stations, poses):
    return float(np.asarray(evaluate(stations[:, None], poses[None], SPEC)).max(axis=0).mean())


@settings(max_examples=15)
@given(st.integers(0, 10_000), st.integers(1, 3))
def test_static_layout_is_within_the_greedy_bound_of_brute_force(seed, m):
    rng = np.random.default_rng(seed)
    poses = np.column_stack([rng.uniform(0, 3, (7, 2)), rng.uniform(-np.pi, np.pi, 7)])
    layout = static_layout(poses, m, SPEC)
    # independent reference: every m-subset of the candidate stations (the poses' optima)
    cand = poses[:, :2] + SPEC.d_opt * np.column_stack([np.cos(poses[:, 2]),
                                                        np.sin(poses[:, 2])])
    best = max(objective(cand[list(c)], poses) for c in itertools.combinations(range(7), m))
    assert layout.expected_evaluation == pytest.approx(objective(layout.positions, poses))
    assert layout.expected_evaluation >= layout.greedy_evaluation - 1e-12
    assert layout.expected_evaluation >= (1 - 1 / math.e) * best - 1e-12
    assert layout.expected_evaluation <= best + 1e-12


def test_static_layout_subsamples_deterministically():
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 3, (50, 2)), rng.uniform(-np.pi, np.pi, 50)])
    a = static_layout(poses, 2, SPEC, max_points=20, seed=4)
    b = static_layout(poses, 2, SPEC, max_points=20, seed=4)
    assert a.n_points == 20 and np.array_equal(a.positions, b.positions)
    with pytest.raises(PlanningError, match="max_points must be an int >= 1, got 0"):
        static_layout(poses, 2, SPEC, max_points=0)
    with pytest.raises(PlanningError, match="needs at least one sampled pose"):
        static_layout(np.zeros((0, 3)), 2, SPEC)


def test_stations_are_matched_to_the_nearest_robots():
    starts = np.array([[0.0, 0.0], [10.0, 0.0]])
    stations = np.array([[9.0, 1.0], [1.0, 1.0]])
    np.testing.assert_array_equal(assign_stations(starts, stations), [[1.0, 1.0], [9.0, 1.0]])


def test_layout_prediction_never_sees_the_run():
    walk = RandomWalk(start=(1.0, 1.0), speed=0.1, turn_std=1.0)
    times = np.linspace(0, 10, 21)
    a = predict_target_poses([walk], times, draws=2, seed=0)
    b = predict_target_poses([walk], times, draws=2, seed=0)
    assert np.array_equal(a, b) and not np.array_equal(a[0], a[1])
    # the simulator's stream of target 0 for run seed 0 (Simulation.reset spawns these)
    run = walk.sample(times, make_rng(0).spawn(2)[0].spawn(1)[0])
    assert not np.allclose(a[0, :, 0], run)
    with pytest.raises(PlanningError, match="draws must be an int >= 1"):
        predict_target_poses([walk], times, draws=0)


def test_build_static_needs_a_prediction():
    with pytest.raises(PlanningError, match=r"needs PolicyContext\.robots"):
        make_policy("static", PolicyContext(spec=SPEC), layout="optimized")
    ctx = PolicyContext(spec=SPEC, robots=[[0, 0, 0]])
    with pytest.raises(PlanningError,
                       match=r"needs PolicyContext\.targets \(or traffic\) and duration"):
        make_policy("static", ctx, layout="optimized")
    assert make_policy("static", ctx, layout="initial").positions is None


# --- A-CMOMMT ------------------------------------------------------------------------------

def test_acmommt_lone_robot_is_pulled_in_from_the_plateau():
    # d_o2 = 0.84 < 1.0 < d_o3 = 1.11: full pull (1) towards the target, straight up;
    # robot 1 is 3 m away (beyond d_pt = 2.22 and d_r2 = 1.11) and feels nothing
    plan = AcmommtPolicy(spec=SPEC).plan([[0.0, -1.0], [3.0, 0.0]], [[0.0, 0.0, 0.0]])
    np.testing.assert_allclose(plan.robot_goals(), [[0.0, -0.85], [3.0, 0.0]])  # step 0.15
    assert plan.observer().tolist() == [0]


def test_acmommt_shared_target_and_repulsion_by_hand():
    # two robots at (-0.5, -0.8) and (0.5, -0.8); target at the origin
    robots = np.array([[-0.5, -0.8], [0.5, -0.8]])
    policy = AcmommtPolicy(spec=SPEC)
    d = math.hypot(0.5, 0.8)  # 0.943: on the plateau, both sense it -> weight 0.5 each
    g = -1.0 + (1.0 - 0.6) / (1.11 - 0.6)  # teammate 1.0 m away, between d_r1 and d_r2
    pull = 0.5 * np.array([0.5, 0.8]) / d
    force0 = pull + g * np.array([1.0, 0.0])
    force, senses = policy.forces(robots, np.array([[0.0, 0.0, 0.0]]), np.array([True, True]))
    np.testing.assert_allclose(force[0], force0)
    np.testing.assert_allclose(force[1], force0 * [-1, 1])
    assert senses.all()
    plan = policy.plan(robots, [[0.0, 0.0, 0.0]])
    step = 0.15 * force0 / np.linalg.norm(force0)
    np.testing.assert_allclose(plan.robot_goals()[0], robots[0] + step)
    # the target faces +x: robot 1, on that side (offset (0.5, -0.8)), has the better view
    assert plan.observer().tolist() == [1]


def test_acmommt_dead_robots_neither_push_nor_sense():
    robots = np.array([[0.0, -1.0], [0.0, -1.3]])
    force, senses = AcmommtPolicy(spec=SPEC).forces(
        robots, np.array([[0.0, 0.0, 0.0]]), np.array([True, False]))
    np.testing.assert_allclose(force, [[0.0, 1.0], [0.0, 0.0]])
    assert senses.tolist() == [[True], [False]]


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"too_close": 0.9}, "needs 0 < too_close < full_attraction"),
    ({"repulse_full": 2.0}, "needs 0 < repulse_full < repulse_zero"),
    ({"shared_weight": 1.5}, r"shared_weight must be in \[0, 1\], got 1.5"),
    ({"step": -0.1}, "step must be > 0"),
    ({"step": float("nan")}, "step must be a finite number"),
])
def test_acmommt_validation(kwargs, match):
    with pytest.raises(PlanningError, match=match):
        AcmommtPolicy(spec=SPEC, **kwargs)


# --- TeamPlan, plan_from_observer ----------------------------------------------------------

def test_plan_from_observer_scores_are_products_per_group():
    targets = np.array([[0.0, 0.0, UP], [0.3, 0.0, UP], [5.0, 0.0, 0.0]])
    robot_goals = np.array([[0.15, 0.6], [9.0, 9.0]])
    plan = plan_from_observer(np.array([0, 0, -1]), robot_goals, targets, SPEC, policy="x")
    assert plan.groups == ((0, 1), (2,))
    e = [evaluate([0.15, 0.6], t, SPEC) for t in targets[:2]]
    assert plan.scores[0] == pytest.approx(e[0] * e[1])
    assert plan.scores[1] == pytest.approx(1.0)  # the lone target's own optimum


@pytest.mark.parametrize(("hold", "match"), [
    ([[0.0, 0.0]], r"TeamPlan.hold must have shape \(2, 2\)"),
    ([[0.0, np.nan], [1.0, 1.0]], "rows must be finite points or all-NaN"),
    ("ab", "TeamPlan.hold must be numbers"),
])
def test_team_plan_validation(hold, match):
    with pytest.raises(PlanningError, match=match):
        TeamPlan(groups=((0,),), goals=[[0.0, 0.0]], scores=[1.0], unique=[True],
                 assignment=[0], n_robots=2, n_targets=1, hold=hold)


def test_team_plan_to_dict_lists_holds():
    plan = TeamPlan(groups=((0,),), goals=[[0.0, 0.0]], scores=[1.0], unique=[True],
                    assignment=[0], n_robots=2, n_targets=1, hold=[[1, 1], [2, 2]])
    data = plan.to_dict()
    assert data["hold"] == [[1.0, 1.0], [2.0, 2.0]]
    assert data["robot_goals"] == [[0.0, 0.0], [2.0, 2.0]]


# --- registry -------------------------------------------------------------------------------

def test_planner_policies_are_the_paper_scheduler():
    ctx = PolicyContext(spec=SPEC)
    paper = make_policy("paper", ctx, threshold=0.4, hysteresis=0.1)
    assert isinstance(paper, Planner) and paper.policy.name == "greedy"
    assert (paper.threshold, paper.hysteresis) == (0.4, 0.1)
    assert make_policy("paper", ctx, assignment="hungarian").policy.name == "hungarian"
    assert (make_policy("paper", ctx, assignment="energy", energy_weight=0.3).policy
            == EnergyRule(weight=0.3))


@pytest.mark.parametrize(("name", "options", "error", "match"), [
    ("closest", {}, UnknownNameError,
     r"unknown policy 'closest'.*\(choose from acmommt, nearest, paper, static\)"),
    ("energy", {}, UnknownNameError, r"unknown policy 'energy'"),
    ("paper", {"weight": 1.0}, PlanningError,
     r"policy 'paper' has no option 'weight'; did you mean 'energy_weight'\? "
     r"\(choose from threshold, assignment, energy_weight, hysteresis, hysteresis_distance"),
    ("paper", {"assignment": "energy", "energy_weight": -2.0}, PlanningError,
     "PaperOptions.energy_weight must be >= 0, got -2.0"),
    ("static", {"layout": "grid"}, PlanningError, "StaticOptions.layout must be one of"),
    ("static", {"draws": 0}, PlanningError, "StaticOptions.draws must be an int >= 1, got 0"),
])
def test_make_policy_errors(name, options, error, match):
    with pytest.raises(error, match=match):
        make_policy(name, PolicyContext(spec=SPEC), **options)


def test_register_rejects_duplicates():
    class Again:
        name = "paper"
        summary = "again"

    with pytest.raises(ParameterError, match="a policy named 'paper' is already registered"):
        register_policy(Again)
    assert POLICIES["paper"] is not Again
    assert option_names(POLICIES.lookup("acmommt"))[0] == "too_close"


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"plan_dt": 0.0}, "PolicyContext.plan_dt must be > 0"),
    ({"duration": -1.0}, "PolicyContext.duration must be > 0"),
    ({"targets": ["walk"]}, "PolicyContext.targets must be MotionModel"),
    ({"spec": None}, "PolicyContext.spec must be a ViewSpec"),
])
def test_context_validation(kwargs, match):
    with pytest.raises(PlanningError, match=match):
        PolicyContext(**{"spec": SPEC, **kwargs})


# threshold and hysteresis moved from the context to the paper policy's options
@pytest.mark.parametrize(("kwargs", "match"), [
    ({"threshold": 0.0}, r"PaperOptions.threshold must be in \(0, 1\]"),
    ({"hysteresis": 1.0}, r"PaperOptions.hysteresis must be in \[0, 1\)"),
])
def test_paper_options_validation(kwargs, match):
    with pytest.raises(PlanningError, match=match):
        PaperOptions(**kwargs)
    with pytest.raises(PlanningError, match=match):
        make_policy("paper", PolicyContext(spec=SPEC), **kwargs)
