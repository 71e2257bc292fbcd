"""Planner options with memory: stable grouping, predicted goals, battery tiers, sleep."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.errors import PlanningError
from frontview.policies import PolicyContext, make_policy
from frontview.scheduling import Planner
from frontview.scheduling.assignment.base import AssignmentProblem
from frontview.scheduling.memory import TieredRule

SPEC = ViewSpec(2.0, 0.4)
UP = np.pi / 2


def test_stable_grouping_keeps_a_feasible_partition_until_the_fresh_one_wins_patience_steps():
    planner = Planner(SPEC, group_hysteresis=0.0, group_patience=3)
    robots = [[0.0, 3.0], [1.0, 3.0], [5.0, 5.0]]
    apart = [[0.0, 0.0, UP], [6.0, 0.0, UP]]
    plan = planner.plan(robots, apart)
    assert plan.groups == ((0,), (1,))
    near = [[0.0, 0.0, UP], [1.0, 0.0, UP]]  # one camera suffices now
    seen = []
    for _ in range(4):
        plan = planner.plan(robots, near, previous=plan)
        seen.append(plan.groups)
    # the merge happens in the held partition's merge pass (feasible, saves a camera) at once
    assert seen[0] == ((0, 1),)
    memoryless = Planner(SPEC).plan(robots, near)
    assert memoryless.groups == ((0, 1),)


def test_stable_grouping_adopts_a_fresh_partition_after_patience_steps():
    # previous: {0, 1} and {2}; fresh puts all three on one camera
    planner = Planner(SPEC, group_hysteresis=0.5, group_patience=2)
    tgt = [[0.0, 0.0, UP], [0.9, 0.0, UP], [1.6, 0.0, UP]]
    fresh = Planner(SPEC).plan([[0, 3], [1, 3], [2, 3]], tgt)
    from frontview.scheduling import Plan

    prev = Plan(groups=((0, 1), (2,)), goals=[[0.45, 2.0], [1.6, 2.0]], scores=[0.9, 1.0],
                unique=[True, True], assignment=[0, 1], n_robots=3, n_targets=3)
    assert fresh.groups == ((0, 1, 2),)
    plan = planner.plan([[0, 3], [1, 3], [2, 3]], tgt, previous=prev)
    # kept: the merge needs 0.5 above the threshold; the fresh one saves a camera, once
    assert plan.groups == ((0, 1), (2,))
    assert planner.plan([[0, 3], [1, 3], [2, 3]], tgt, previous=plan).groups == ((0, 1, 2),)


def test_stable_grouping_drops_memory_when_the_targets_change():
    planner = Planner(SPEC, group_hysteresis=0.1)
    plan = planner.plan([[0, 3], [6, 3]], [[0.0, 0.0, UP], [6.0, 0.0, UP]])
    again = planner.plan([[0, 3], [6, 3]], [[0.0, 0.0, UP]], previous=plan)
    assert again.groups == ((0,),)


def test_predicted_goal_leads_a_constant_velocity_target_by_the_travel_time():
    planner = Planner(SPEC, predict="all", robot_speed=0.5, plan_dt=1.0, lead_max=10.0)
    first = planner.plan([[4.0, 2.0]], [[0.0, 0.0, UP]])
    plan = planner.plan([[4.0, 2.0]], [[0.2, 0.0, UP]], previous=first)
    # target moves +x at 0.2 m/s; front optimum (x, 2); intercept: |x + 0.2 tau - 4| = 0.5 tau
    goal = plan.goals[0]
    # by hand: 4 - (0.2 + 0.2 tau) = 0.5 tau, tau = 3.8 / 0.7
    assert goal[1] == pytest.approx(2.0, abs=1e-3)
    assert goal[0] == pytest.approx(0.2 + 0.2 * 3.8 / 0.7, abs=2e-3)
    held = Planner(SPEC).plan([[4.0, 2.0]], [[0.2, 0.0, UP]], previous=first)
    assert held.goals[0, 0] == pytest.approx(0.2, abs=1e-3)


def test_predict_arrivals_leaves_a_tracking_robot_alone():
    planner = Planner(SPEC, predict="arrivals", robot_speed=0.5, plan_dt=1.0)
    first = planner.plan([[0.0, 2.0]], [[0.0, 0.0, UP]])
    plan = planner.plan([[0.0, 2.0]], [[0.2, 0.0, UP]], previous=first)
    assert plan.goals[0, 0] == pytest.approx(0.2, abs=1e-3)


def test_reserve_tiers_pass_work_to_a_fresh_robot_only_when_it_is_close():
    planner = Planner(SPEC, reserve=0.25, reserve_distance=1.0, capacity=100.0)
    tgt = [[0.0, 0.0, UP]]
    first = planner.plan([[0.0, 2.0], [0.5, 2.0]], tgt)
    assert first.assignment.tolist() == [0]
    # robot 0 has used 30 J (tier 1): robot 1 is 0.5 m away, within 0.8 * 1 m: it takes over
    plan = planner.plan([[0.0, 2.0], [0.5, 2.0]], tgt, energy_used=[30.0, 0.0], previous=first)
    assert plan.assignment.tolist() == [1]
    far = planner.plan([[0.0, 2.0], [3.0, 2.0]], tgt, energy_used=[30.0, 0.0], previous=first)
    assert far.assignment.tolist() == [0]


def test_tiered_rule_charges_per_tier():
    p = AssignmentProblem(distances=[[0.2], [0.9]], energy_used=[2.0, 0.0], incumbent=[-1])
    assert TieredRule(weight=0.5).assign(p).tolist() == [1]  # 0.2 + 1.0 against 0.9


def test_sleep_is_recorded_on_the_plan():
    assert Planner(SPEC, sleep=True).plan([[0, 2]], [[0, 0, UP]]).sleep_released
    assert not Planner(SPEC).plan([[0, 2]], [[0, 0, UP]]).sleep_released


@pytest.mark.parametrize("options, match", [
    ({"group_hysteresis": 1.5}, r"Planner\.group_hysteresis must be in \[0, 1\) or None, got 1.5"),
    ({"group_patience": 0}, r"Planner\.group_patience must be an int >= 1, got 0"),
    ({"predict": "yes"}, r"Planner\.predict must be one of off, all, arrivals, got 'yes'"),
    ({"predict": "all"}, r"Planner\.predict needs Planner\.robot_speed"),
    ({"reserve": 0.25}, r"Planner\.reserve needs Planner\.capacity"),
    ({"reserve": 0.0, "capacity": 1.0}, r"Planner\.reserve must be in \(0, 1\] or None, got 0.0"),
    ({"lead_max": -1.0}, r"Planner\.lead_max must be >= 0, got -1.0"),
    ({"sleep": 1}, r"Planner\.sleep must be true or false, got 1"),
])
def test_planner_memory_option_errors(options, match):
    with pytest.raises(PlanningError, match=match):
        Planner(SPEC, **options)


@pytest.mark.parametrize("options, match", [
    ({"group_hysteresis": -0.1}, r"PaperOptions\.group_hysteresis must be in \[0, 1\)"),
    ({"predict": True}, r"PaperOptions\.predict must be one of off, all, arrivals, got True"),
    ({"reserve": 2.0}, r"PaperOptions\.reserve must be in \(0, 1\] or null, got 2.0"),
    ({"hysteresis_distance": -1.0}, r"PaperOptions\.hysteresis_distance must be >= 0"),
    ({"sleep": "on"}, r"PaperOptions\.sleep must be true or false, got 'on'"),
])
def test_paper_option_errors(options, match):
    with pytest.raises(PlanningError, match=match):
        make_policy("paper", PolicyContext(spec=SPEC), **options)


def test_paper_options_that_need_the_team():
    with pytest.raises(PlanningError, match=r"predict needs the robots' top speeds"):
        make_policy("paper", PolicyContext(spec=SPEC), predict="arrivals")
    with pytest.raises(PlanningError, match=r"reserve needs the robots' batteries"):
        make_policy("paper", PolicyContext(spec=SPEC), reserve=0.25)
    ctx = PolicyContext(spec=SPEC, max_speeds=[0.3, 0.3], capacities=[100.0, 100.0])
    policy = make_policy("paper", ctx, predict="arrivals", reserve=0.25, sleep=True,
                         group_hysteresis=0.1)
    assert policy.plan([[0, 2], [1, 2]], [[0, 0, UP]]).sleep_released
