"""Tests of the Plan result object (frontview.scheduling.base)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from frontview import PlanningError, ViewSpec
from frontview.scheduling import Plan, Planner


def make(**overrides):
    fields = {
        "groups": ((0, 2), (1,)),
        "goals": [[0.0, 2.0], [5.0, 1.0]],
        "scores": [0.8, 1.0],
        "unique": [True, True],
        "assignment": [1, -1],
        "n_robots": 3,
        "n_targets": 3,
    }
    fields.update(overrides)
    return Plan(**fields)


def test_derived_fields():
    plan = make()
    assert plan.released == (0, 2)
    assert plan.unobserved == (1,)
    np.testing.assert_array_equal(plan.observer(), [1, -1, 1])
    goals = plan.robot_goals()
    assert np.isnan(goals[[0, 2]]).all()
    np.testing.assert_array_equal(goals[1], [0.0, 2.0])
    assert repr(plan) == "Plan(G=2, served=1, released=2, unobserved=1, policy='')"


def test_arrays_are_read_only():
    plan = make()
    with pytest.raises(ValueError, match="read-only"):
        plan.goals[0, 0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        plan.assignment[0] = 2


def test_dict_round_trip_is_json_and_nan_free():
    plan = Planner(ViewSpec(2.0, 0.4)).plan(
        [[0.0, 3.0], [9.0, 9.0], [4.0, 4.0]],
        [[0.0, 0.0, 1.5], [1.0, 0.0, 1.5], [30.0, 0.0, 0.0]],
        available=[True, True, False],
    )
    data = json.loads(json.dumps(plan.to_dict(), allow_nan=False))
    assert data["robot_goals"][2] is None  # unavailable, released
    again = Plan.from_dict(data)
    assert again.groups == plan.groups and again.released == plan.released
    np.testing.assert_array_equal(again.assignment, plan.assignment)
    np.testing.assert_array_equal(again.goals, plan.goals)
    assert again.policy == "greedy" and again.exact


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        ({"goals": [[0.0, 2.0]]}, r"Plan.goals must have shape \(2, 2\), got \(1, 2\)"),
        ({"scores": [1.0]}, r"Plan.scores must have shape \(2,\) \(one per group\)"),
        ({"assignment": [1]}, r"Plan.assignment must have shape \(2,\)"),
        ({"groups": ((0,), (1,))}, r"Plan.groups must partition the targets 0..2"),
        ({"groups": ((0, 1), (1, 2))}, r"Plan.groups must partition the targets 0..2"),
        ({"assignment": [3, -1]}, r"entries must be -1 or robot indices < 3, got \[3, -1\]"),
        ({"assignment": [-2, -1]}, r"entries must be -1 or robot indices < 3"),
        ({"assignment": [1, 1]}, r"must not give a robot two groups, got \[1, 1\]"),
        ({"n_robots": -1}, r"must be >= 0, got -1 and 3"),
        ({"goals": [[0.0, np.nan], [1.0, 1.0]]}, r"Plan.goals must be finite"),
    ],
)
def test_inconsistent_plans_are_rejected(overrides, match):
    with pytest.raises(PlanningError, match=match):
        make(**overrides)


def test_from_dict_errors():
    with pytest.raises(PlanningError, match=r"plan is missing key\(s\) \['n_robots'\]"):
        Plan.from_dict({"groups": [], "goals": [], "scores": [], "assignment": [],
                        "n_targets": 0})
    with pytest.raises(PlanningError,
                       match=r"plan.groups\[0\]\[0\] must be an integer in \[0, 1\), got 'a'"):
        Plan.from_dict({"groups": [["a"]], "goals": [[0, 0]], "scores": [1],
                        "assignment": [0], "n_robots": 1, "n_targets": 1})


GOOD = {"groups": [[0, 1]], "goals": [[0.0, 2.0]], "scores": [0.9], "assignment": [0],
        "n_robots": 2, "n_targets": 2}


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        # a huge count must be refused before anything is allocated (issue 18: 931 GiB)
        ({"n_robots": 10**14},
         r"plan.n_robots must be an integer in \[0, 1000000\], got 100000000000000"),
        ({"n_targets": 10**400},
         r"plan.n_targets must be an integer .*got <an integer of about 401 digits>"),
        ({"n_robots": 2.5}, r"plan.n_robots must be an integer"),
        ({"n_robots": True}, r"plan.n_robots must be an integer"),
        ({"groups": [[0, float("inf")]]},
         r"plan.groups\[0\]\[1\] must be an integer in \[0, 2\), got inf"),
        ({"groups": [[0, 10**30]]}, r"plan.groups\[0\]\[1\] must be an integer in \[0, 2\)"),
        ({"groups": [[0, -1]]}, r"plan.groups\[0\]\[1\] must be an integer in \[0, 2\), got -1"),
        ({"groups": "01"}, r"plan.groups must be a list, got '01'"),
        ({"groups": [[0], [1], [1]]}, r"plan.groups has 3 groups for 2 targets"),
        ({"goals": [[0.0, None]]}, r"plan.goals\[0\]\[1\] must be a finite number, got None"),
        ({"goals": [[0.0, 2.0, 3.0]]}, r"plan.goals\[0\] must have 2 entries, got 3"),
        ({"scores": [float("nan")]}, r"plan.scores\[0\] must be a finite number, got nan"),
        ({"scores": 0.9}, r"plan.scores must be a list, got 0.9"),
        ({"assignment": [1e300]}, r"plan.assignment\[0\] must be -1 or an integer in \[0, 2\)"),
        ({"assignment": [0.5]}, r"plan.assignment\[0\] must be -1 or an integer"),
        ({"unique": ["yes"]}, r"plan.unique\[0\] must be true or false, got 'yes'"),
        ({"exact": "no"}, r"plan.exact must be true or false, got 'no'"),
        ({"policy": 3}, r"plan.policy must be a string, got 3"),
    ],
)
def test_from_dict_rejects_malformed_fields(overrides, match):
    with pytest.raises(PlanningError, match=match):
        Plan.from_dict({**GOOD, **overrides})


def test_from_dict_accepts_integral_floats_and_round_trips():
    plan = Plan.from_dict({**GOOD, "n_robots": 2.0, "groups": [[0.0, 1]]})
    assert plan.groups == ((0, 1),) and plan.n_robots == 2
    assert Plan.from_dict(plan.to_dict()).to_dict() == plan.to_dict()
