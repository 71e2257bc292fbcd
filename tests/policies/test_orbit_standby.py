"""The paper policy's ``orbit_step`` (slack_goals) and ``standby`` (standby_goals) options."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview import ViewSpec
from frontview.dynamics.battery import Battery
from frontview.errors import PlanningError
from frontview.placement import optimal_positions
from frontview.policies import PolicyContext, make_policy
from frontview.policies.base import TeamPlan
from frontview.policies.paper import PRESETS, PaperPolicy, slack_goals, standby_goals
from frontview.policies.registry import split_policy_spec
from frontview.scenario import parse_scenario, simulate
from frontview.scheduling import Plan
from frontview.world import Region

SPEC = ViewSpec(0.6, 0.12)
CTX = PolicyContext(spec=SPEC, max_speeds=np.full(4, 0.25))


def _angle(a):
    return float(np.angle(np.exp(1j * a)))


def _one_target_plan(goal):
    return Plan(groups=((0,),), goals=[goal], scores=[1.0], unique=[True], assignment=[0],
                n_robots=1, n_targets=1)


@given(bearing=st.floats(-np.pi, np.pi), heading=st.floats(-np.pi, np.pi),
       slack=st.floats(0.0, np.pi / 2), orbit=st.floats(0.01, np.pi), dist=st.floats(0.1, 5.0))
def test_orbit_goal_keeps_the_distance_and_moves_at_most_orbit_toward_the_window(
        bearing, heading, slack, orbit, dist):
    target = np.array([[0.3, -0.2, heading]])
    best = target[0, :2] + 0.6 * np.array([np.cos(heading), np.sin(heading)])
    robot = target[:, :2] + dist * np.array([[np.cos(bearing), np.sin(bearing)]])
    goal = slack_goals(_one_target_plan(best), robot, target, slack, orbit=orbit)[0]
    off = goal - target[0, :2]
    assert np.hypot(*off) == pytest.approx(0.6)
    goal_bearing = math.atan2(off[1], off[0])
    # never more than ``orbit`` round from the robot's own bearing
    assert abs(_angle(goal_bearing - bearing)) <= orbit + 1e-9
    # and never farther from the optimum than the robot, nor than the slack window
    before = abs(_angle(bearing - heading))
    after = abs(_angle(goal_bearing - heading))
    assert after == pytest.approx(max(min(before, slack), before - orbit), abs=1e-9)


def test_orbit_within_reach_of_the_window_is_the_slack_goal():
    target = np.array([[0.0, 0.0, np.pi / 2]])
    plan = _one_target_plan([0.0, 0.6])
    robot = np.array([[np.cos(np.pi / 2 - 0.6), np.sin(np.pi / 2 - 0.6)]])  # 0.6 rad round
    assert slack_goals(plan, robot, target, 0.5, orbit=0.2) == pytest.approx(
        slack_goals(plan, robot, target, 0.5))
    # 0.6 rad off, slack 0, step 0.2: 0.4 rad off after the step, on the robot's side
    goal = slack_goals(plan, robot, target, 0.0, orbit=0.2)[0]
    assert math.atan2(goal[1], goal[0]) == pytest.approx(np.pi / 2 - 0.4)


def _served_two():
    # target 0 at the origin facing +y, target 1 at (5, 0) facing +x; robots 0 and 1 serve
    targets = np.array([[0.0, 0.0, np.pi / 2], [5.0, 0.0, 0.0]])
    plan = Plan(groups=((0,), (1,)), goals=[[0.0, 0.6], [5.6, 0.0]], scores=[1.0, 1.0],
                unique=[True, True], assignment=[0, 1], n_robots=5, n_targets=2)
    return plan, targets


def _place(groups):
    return optimal_positions(groups, SPEC)


def test_standby_spots_are_behind_the_targets_by_least_total_travel():
    plan, targets = _served_two()
    robots = np.array([[0.0, 1.0], [5.0, 1.0], [4.0, 0.0], [0.0, -1.0], [9.0, 9.0]])
    hold = standby_goals(plan, robots, targets, np.ones(5, bool), place=_place)
    # behind target 0 is (0, -0.6): robot 3 (0.4 away); behind target 1 is (4.4, 0): robot 2
    assert hold[3] == pytest.approx([0.0, -0.6])
    assert hold[2] == pytest.approx([4.4, 0.0])
    assert np.isnan(hold[[0, 1, 4]]).all()  # serving robots and the surplus spare stop


def test_standby_skips_unavailable_robots_shared_groups_and_unserved_targets():
    plan, targets = _served_two()
    robots = np.array([[0.0, 1.0], [5.0, 1.0], [4.0, 0.0], [0.0, -1.0], [9.0, 9.0]])
    avail = np.array([True, True, False, True, True])
    hold = standby_goals(plan, robots, targets, avail, place=_place)
    assert np.isnan(hold[2]).all()
    assert np.isfinite(hold[[3, 4]]).all()  # the two free robots cover the two targets
    pair = Plan(groups=((0, 1),), goals=[[2.5, 2.0]], scores=[0.6], unique=[True],
                assignment=[0], n_robots=3, n_targets=2)
    assert np.isnan(standby_goals(pair, robots[:3], targets, np.ones(3, bool),
                                  place=_place)).all()
    unserved = Plan(groups=((0,), (1,)), goals=[[0.0, 0.6], [5.6, 0.0]], scores=[1.0, 1.0],
                    unique=[True, True], assignment=[0, -1], n_robots=3, n_targets=2)
    hold = standby_goals(unserved, robots[:3], targets, np.ones(3, bool), place=_place)
    assert np.isfinite(hold).all(axis=1).sum() == 1


def test_standby_in_a_world_waits_at_a_free_point_that_sees_the_target():
    # a box right behind the target: the turned optimum (1, 0.4) is inside it
    world = Region(boundary=[[-2, -2], [4, -2], [4, 4], [-2, 4]],
                   obstacles=[[[0.6, 0.2], [1.4, 0.2], [1.4, 0.6], [0.6, 0.6]]])
    ctx = PolicyContext(spec=SPEC, world=world, max_speeds=np.full(2, 0.25))
    policy = make_policy("paper", ctx, standby=True)
    plan = policy.plan(np.array([[1.0, 2.0, 0.0], [3.0, 3.0, 0.0]]),
                       np.array([[1.0, 1.0, np.pi / 2]]))
    assert isinstance(plan, TeamPlan)
    spot = plan.robot_goals()[1]
    assert np.isfinite(spot).all() and world.is_free(spot[None], clearance=ctx.clearance).all()
    assert float(ctx.evaluate(spot, np.array([1.0, 1.0, -np.pi / 2]))) > 0.5


@pytest.mark.parametrize(("options", "match"), [
    ({"orbit_step": 0.0}, r"PaperOptions.orbit_step must be in \(0, pi\] or null, got 0.0"),
    ({"orbit_step": 4.0}, r"PaperOptions.orbit_step must be in \(0, pi\]"),
    ({"orbit_step": True}, r"PaperOptions.orbit_step must be"),
    ({"orbit_step": float("nan")}, r"PaperOptions.orbit_step must be"),
    ({"standby": "yes"}, r"PaperOptions.standby must be true or false, got 'yes'"),
])
def test_orbit_and_standby_validation(options, match):
    with pytest.raises(PlanningError, match=match):
        make_policy("paper", CTX, **options)


def test_policy_fields_are_checked():
    with pytest.raises(PlanningError, match=r"PaperPolicy.orbit_step must be in \(0, pi\]"):
        PaperPolicy(SPEC, orbit_step=-1.0)
    with pytest.raises(PlanningError, match=r"PaperPolicy.standby must be true or false"):
        PaperPolicy(SPEC, standby=1)


def test_in_a_world_an_orbit_goal_behind_a_wall_stays_at_the_optimum():
    # target at (2, 1) facing +y (optimum (2, 1.6)); the robot at (2.6, 1) bears 90 degrees
    # off, so a step of 0.5 rad puts its goal on the bearing 0.5 rad, inside the box
    robots = [[2.6, 1.0, 0.0]]
    target = [[2.0, 1.0, np.pi / 2]]
    step = 0.5
    want = np.array([2.0, 1.0]) + 0.6 * np.array([np.cos(step), np.sin(step)])
    box = [[2.3, 1.2], [2.8, 1.2], [2.8, 1.6], [2.3, 1.6]]
    for obstacles, expected in (([], want), ([box], [2.0, 1.6])):
        world = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]], obstacles=obstacles)
        ctx = PolicyContext(spec=SPEC, world=world)
        goal = make_policy("paper", ctx, orbit_step=step).plan(robots, target).goals[0]
        assert goal == pytest.approx(expected, abs=1e-6)


def _reversing_scenario(policy):
    # a target walks +x, turns about at x = 2 and walks back; two robots
    return parse_scenario({
        "name": "reverse", "seed": 0,
        "sim": {"duration": 30.0, "dt": 0.05, "plan_dt": 0.5},
        "view": {"d_opt": 0.6, "sigma": 0.12},
        "controller": {"kind": "pursuit"},
        "robots": [{"position": [0.6, 0.0], "heading_deg": 0.0},
                   {"position": [-0.6, 0.0], "heading_deg": 0.0}],
        "targets": [{"kind": "waypoints", "points": [[0.0, 0.0], [2.0, 0.0]], "speed": 0.1,
                     "loop": True}],
        "policy": policy,
    }, file="reverse.yaml")


def test_over_a_turn_about_standby_hands_over_and_orbit_drives_round():
    kind, options = split_policy_spec(PRESETS["calm"])
    runs = {}
    for name, extra in (("plain", {}), ("orbit", {"orbit_step": 0.35}),
                        ("standby", {"standby": True})):
        trace = simulate(_reversing_scenario({"kind": kind, **options, **extra}))
        before, after = trace.t < 20.0, (trace.t >= 20.0) & (trace.t < 30.0)  # turn at t = 20
        runs[name] = (float(np.nanmean(trace.target_eval[after, 0])),
                      set(trace.observer[before, 0].tolist()),
                      set(trace.observer[after, 0].tolist()))
    # robot 0 serves the walk out; without standby it keeps the target after the turn
    assert all(r[1] == {0} for r in runs.values())
    assert runs["plain"][2] == runs["orbit"][2] == {0}
    # crossing the target (plain) sees almost nothing for 6 of these 10 s; driving round
    # keeps eq. (1) up and eq. (2) rises on the way; the robot waiting behind takes over
    # at once
    assert runs["plain"][0] < 0.25
    assert runs["orbit"][0] > runs["plain"][0] + 0.1
    assert runs["standby"][2] == {1}
    assert runs["standby"][0] > 0.9


def test_a_standby_robot_keeps_its_camera_off_when_released_robots_sleep():
    # the turn-about scene with a battery that sleeps: robot 1 drives behind the target with
    # its camera off (the sleep power instead of the idle power), and drives the same way
    kind, options = split_policy_spec(PRESETS["calm"])
    traces = {}
    for sleep in (False, True):
        doc = _reversing_scenario({"kind": kind, **options, "standby": True, "sleep": sleep})
        doc = dataclasses.replace(doc, robots=tuple(
            dataclasses.replace(r, battery=Battery(idle_power=0.5, sleep_power=0.05))
            for r in doc.robots))
        traces[sleep] = simulate(doc)
    awake, asleep = traces[False], traces[True]
    np.testing.assert_array_equal(awake.robots, asleep.robots)
    # the walk out: robot 0 serves (awake in both runs), robot 1 waits behind
    win = (awake.t >= 8.0) & (awake.t <= 14.0)
    assert set(awake.observer[win, 0].tolist()) == {0}
    # every step of dt = 0.05 s, robot 1 saves (0.5 - 0.05) W * 0.05 s; robot 0 nothing
    saved = np.diff(awake.energy[win] - asleep.energy[win], axis=0)
    assert saved[:, 1] == pytest.approx(np.full(len(saved), 0.45 * 0.05), rel=1e-9)
    np.testing.assert_array_equal(saved[:, 0], 0.0)
