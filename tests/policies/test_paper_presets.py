"""The paper policy's presets (PRESETS) and its facing slack (slack_goals)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview import ViewSpec, evaluate
from frontview.errors import PlanningError
from frontview.policies import PolicyContext, make_policy
from frontview.policies.paper import PRESETS, slack_goals
from frontview.policies.registry import make_options, split_policy_spec

SPEC = ViewSpec(2.0, 0.4)
CTX = PolicyContext(spec=SPEC, max_speeds=np.full(2, 0.25), capacities=np.full(2, 100.0))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_is_a_valid_paper_spec(name):
    kind, options = split_policy_spec(PRESETS[name])
    assert kind == "paper"
    make_options(kind, options)  # raises for a bad key or value
    make_policy(kind, CTX, **options)


def _grouping_over_steps(spec_text, steps=6):
    """Two targets side by side, first served apart: the groups at each of ``steps`` plans."""
    kind, options = split_policy_spec(spec_text)
    policy = make_policy(kind, CTX, **options)
    robots = [[0.0, 2.0], [1.0, 2.0]]
    apart = [[0.0, 0.0, np.pi / 2], [10.0, 0.0, np.pi / 2]]
    side_by_side = [[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]]
    plan = policy.plan(robots, apart)
    out = [plan.groups]
    for _ in range(steps - 1):
        plan = policy.plan(robots, side_by_side, previous=plan)
        out.append(plan.groups)
    return out


def test_calm_never_merges_held_groups_while_stable_and_the_paper_do():
    # side by side, one camera serves both (score 0.97 > 0.5 + 0.2): the paper merges at once,
    # stable as soon as the held partition merges greedily; calm needs a score of
    # threshold + 0.5 = 1 from a merge, which this pair does not reach
    paper = _grouping_over_steps("paper")
    stable = _grouping_over_steps(PRESETS["stable"])
    calm = _grouping_over_steps(PRESETS["calm"])
    assert paper[1] == ((0, 1),)
    assert stable[-1] == ((0, 1),)
    assert all(groups == ((0,), (1,)) for groups in calm)


def _one_target_plan(goal, robot=0):
    from frontview.scheduling import Plan

    return Plan(groups=((0,),), goals=[goal], scores=[1.0], unique=[True], assignment=[robot],
                n_robots=1, n_targets=1)


@given(bearing=st.floats(-np.pi, np.pi), heading=st.floats(-np.pi, np.pi),
       slack=st.floats(0.0, np.pi / 2), dist=st.floats(0.1, 5.0))
def test_slack_goal_keeps_the_distance_and_stays_within_the_slack(bearing, heading, slack,
                                                                  dist):
    target = np.array([[0.3, -0.2, heading]])
    best = target[0, :2] + 2.0 * np.array([np.cos(heading), np.sin(heading)])
    robot = target[:, :2] + dist * np.array([[np.cos(bearing), np.sin(bearing)]])
    goal = slack_goals(_one_target_plan(best), robot, target, slack)[0]
    off = goal - target[0, :2]
    assert np.hypot(*off) == pytest.approx(2.0)
    turn = abs(np.angle(np.exp(1j * (np.arctan2(off[1], off[0]) - heading))))
    want = min(abs(np.angle(np.exp(1j * (bearing - heading)))), slack)
    assert turn == pytest.approx(want, abs=1e-9)
    # the view from the turned goal loses at most eq. (2)'s (1 - cos slack) / 2
    assert float(evaluate(goal, target[0], SPEC)) >= 0.5 * (1 + np.cos(slack)) - 1e-9


def test_slack_goals_leave_groups_unserved_goals_and_the_optimum_alone():
    from frontview.scheduling import Plan

    plan = Plan(groups=((0, 1), (2,)), goals=[[0.5, 2.0], [5.0, 2.0]], scores=[0.9, 1.0],
                unique=[True, True], assignment=[0, -1], n_robots=1, n_targets=3)
    tgt = np.array([[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2], [5.0, 0.0, np.pi / 2]])
    out = slack_goals(plan, np.array([[3.0, 3.0]]), tgt, 0.5)
    assert out.tolist() == [[0.5, 2.0], [5.0, 2.0]]
    # a robot already on the optimum's bearing, or on its target, keeps the optimum
    on_line = slack_goals(_one_target_plan([0.0, 2.0]), np.array([[0.0, 5.0]]), tgt[:1], 0.5)
    on_top = slack_goals(_one_target_plan([0.0, 2.0]), np.array([[0.0, 0.0]]), tgt[:1], 0.5)
    assert on_line[0] == pytest.approx([0.0, 2.0]) and on_top[0] == pytest.approx([0.0, 2.0])


def test_facing_slack_turns_the_goal_of_a_served_target_in_a_plan():
    policy = make_policy("paper", CTX, facing_slack=0.5)
    plain = make_policy("paper", CTX)
    robots = [[2.0, 2.0], [9.0, 9.0]]
    tgt = [[0.0, 0.0, np.pi / 2]]
    got, ref = policy.plan(robots, tgt), plain.plan(robots, tgt)
    assert got.assignment.tolist() == ref.assignment.tolist() == [0]
    assert ref.goals[0] == pytest.approx([0.0, 2.0])
    assert got.goals[0] == pytest.approx([2.0 * np.sin(0.5), 2.0 * np.cos(0.5)])


@pytest.mark.parametrize(("options", "match"), [
    ({"facing_slack": -0.1}, r"PaperOptions.facing_slack must be in \[0, pi/2\] or null"),
    ({"facing_slack": 2.0}, r"PaperOptions.facing_slack must be in \[0, pi/2\]"),
    ({"facing_slack": True}, r"PaperOptions.facing_slack must be"),
])
def test_facing_slack_validation(options, match):
    with pytest.raises(PlanningError, match=match):
        make_options("paper", options)


def test_facing_slack_in_a_world_keeps_only_turns_that_are_free_and_see_the_target():
    from frontview.policies.paper import PaperPolicy
    from frontview.world import Region

    with pytest.raises(PlanningError, match=r"PaperPolicy.facing_slack must be in \[0, pi/2\]"):
        PaperPolicy(SPEC, facing_slack=float("nan"))
    # a target at (5, 3) facing +y: optimum (5, 5); a robot at 45 degrees to its right
    # would have its goal turned 0.5 rad toward (7, 5)
    robots = [[7.0, 5.0, 0.0]]
    target = [[5.0, 3.0, np.pi / 2]]
    open_goal = make_policy("paper", CTX, facing_slack=0.5).plan(robots, target).goals[0]
    turned = 3.0 + 2.0 * np.array([np.sin(0.5), np.cos(0.5)]) + [2.0, 0.0]
    assert open_goal == pytest.approx(turned)
    free = Region(boundary=[[0, 0], [10, 0], [10, 10], [0, 10]])
    box = [[5.6, 4.4], [6.6, 4.4], [6.6, 5.4], [5.6, 5.4]]  # round the turned goal only
    blocked = Region(boundary=[[0, 0], [10, 0], [10, 10], [0, 10]], obstacles=[box])
    goals = {}
    for name, world in (("free", free), ("blocked", blocked)):
        ctx = PolicyContext(spec=SPEC, world=world)
        goals[name] = make_policy("paper", ctx, facing_slack=0.5).plan(robots, target).goals[0]
    assert goals["free"] == pytest.approx(turned, abs=1e-6)
    assert goals["blocked"] == pytest.approx([5.0, 5.0], abs=1e-6)  # the optimum, free


def test_a_preset_name_is_a_policy_spec_and_takes_further_options():
    from frontview.policies import parse_policy_spec
    from frontview.policies.paper import PRESETS

    calm = parse_policy_spec("calm")
    assert calm.kind == "paper" and calm == parse_policy_spec(PRESETS["calm"])
    tuned = parse_policy_spec("calm:group_patience=5")
    assert tuned.options.group_patience == 5 and tuned.options.group_hysteresis == 0.5


def test_an_unknown_policy_name_lists_the_presets_too():
    import pytest

    from frontview.errors import UnknownNameError
    from frontview.policies import parse_policy_spec

    with pytest.raises(UnknownNameError, match=r"unknown policy 'calmer' \(choose from acmommt, "
                       r"nearest, paper, static, or a preset of paper: calm, calm-open, "
                       r"endurance, frontal, stable\)"):
        parse_policy_spec("calmer")
