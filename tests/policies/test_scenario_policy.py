"""The scenario file's ``policy:`` key: parsing, errors that name the key, and the built team."""

from __future__ import annotations

import copy

import pytest

from frontview.errors import ScenarioError
from frontview.policies import AcmommtPolicy, NearestPolicy, StaticPolicy
from frontview.scenario import build_planner, build_simulator, parse_scenario
from frontview.scheduling import EnergyPolicy, Planner

BASE = {
    "name": "tiny",
    "sim": {"duration": 1.0, "dt": 0.05, "plan_dt": 0.25},
    "view": {"d_opt": 0.6, "sigma": 0.12},
    "planner": {"threshold": 0.5, "hysteresis": 0.1},
    "robots": [{"position": [0.0, 0.6]}, {"position": [1.0, 0.0]}],
    "targets": [{"kind": "constant_velocity", "start": [0.0, 0.0], "velocity": [0.05, 0.0]}],
}


def scenario_with(policy):
    doc = copy.deepcopy(BASE)
    if policy is not None:
        doc["policy"] = policy
    return parse_scenario(doc, file="tiny.yaml")


def test_no_policy_key_keeps_the_planner():
    sc = scenario_with(None)
    assert sc.policy is None
    assert isinstance(build_planner(sc), Planner)


@pytest.mark.parametrize(("value", "kind"), [
    ("nearest", NearestPolicy),
    ({"kind": "acmommt", "step": 0.2}, AcmommtPolicy),
    ({"kind": "static", "layout": "initial"}, StaticPolicy),
    ("static", StaticPolicy),
])
def test_policy_key_builds_that_policy(value, kind):
    sc = scenario_with(value)
    policy = build_planner(sc)
    assert isinstance(policy, kind)
    trace = build_simulator(sc).run(seed=0)
    assert trace.meta["policy"]["kind"] == sc.policy.kind


def test_policy_options_reach_the_policy_and_the_context():
    energy = build_planner(scenario_with({"kind": "energy", "weight": 0.25}))
    assert isinstance(energy, Planner) and energy.policy == EnergyPolicy(weight=0.25)
    assert energy.hysteresis == 0.1  # from planner.hysteresis
    assert build_planner(scenario_with({"kind": "acmommt", "step": 0.2})).profile.step == 0.2


@pytest.mark.parametrize(("value", "match"), [
    ("greedy", r"tiny.yaml: policy: expected one of acmommt, energy, hungarian, nearest, "
               r"paper, static, found 'greedy'"),
    ("papr", r"found 'papr'; did you mean 'paper'\?"),
    ({"kind": "enrgy"}, r"policy.kind: expected one of .*found 'enrgy'; did you mean 'energy'"),
    ({"weight": 1.0}, r"tiny.yaml: policy.kind: missing required key \(expected one of acmommt"),
    ({"kind": "energy", "wieght": 1.0}, r"policy.wieght: unknown key; did you mean 'weight'\?"),
    ({"kind": "energy", "weight": -1}, r"policy.weight: expected >= 0, found -1"),
    ({"kind": "static", "layout": 3}, r"policy.layout: expected a string, found 3"),
    (3, r"tiny.yaml: policy: expected one of acmommt.*found 3"),
])
def test_bad_policy_keys_name_the_key_and_the_valid_names(value, match):
    with pytest.raises(ScenarioError, match=match):
        scenario_with(value)


def test_build_errors_name_the_policy_section():
    doc = copy.deepcopy(BASE)
    doc["policy"] = {"kind": "acmommt", "too_close": 5.0}
    sc = parse_scenario(doc, file="tiny.yaml")  # the distances are checked when built
    with pytest.raises(ScenarioError, match=r"tiny.yaml: policy: AcmommtPolicy needs 0 < "):
        build_planner(sc)
