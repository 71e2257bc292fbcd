"""The scenario file's ``policy:`` key: parsing, errors that name the key, and the built team."""

from __future__ import annotations

import copy

import pytest

from frontview.errors import ScenarioError
from frontview.policies import AcmommtPolicy, NearestPolicy, PaperOptions, StaticPolicy
from frontview.scenario import build_policy, build_simulation, parse_scenario
from frontview.scheduling import EnergyRule, Planner

BASE = {
    "name": "tiny",
    "sim": {"duration": 1.0, "dt": 0.05, "plan_dt": 0.25},
    "view": {"d_opt": 0.6, "sigma": 0.12},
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
    assert (sc.policy.kind, sc.policy.options) == ("paper", PaperOptions())
    assert isinstance(build_policy(sc), Planner)


def test_the_old_planner_section_is_an_error():
    doc = copy.deepcopy(BASE)
    doc["planner"] = {"threshold": 0.5, "hysteresis": 0.1}
    with pytest.raises(ScenarioError, match=r"tiny.yaml: planner: the planner section is now "
                                            r"part of policy"):
        parse_scenario(doc, file="tiny.yaml")


@pytest.mark.parametrize(("value", "kind"), [
    ("nearest", NearestPolicy),
    ({"kind": "acmommt", "step": 0.2}, AcmommtPolicy),
    ({"kind": "static", "layout": "initial"}, StaticPolicy),
    ("static", StaticPolicy),
])
def test_policy_key_builds_that_policy(value, kind):
    sc = scenario_with(value)
    policy = build_policy(sc)
    assert isinstance(policy, kind)
    trace = build_simulation(sc).run(seed=0)
    assert trace.meta["policy"]["kind"] == sc.policy.kind


def test_policy_options_reach_the_policy_and_the_context():
    energy = build_policy(scenario_with({"kind": "paper", "assignment": "energy",
                                         "energy_weight": 0.25, "hysteresis": 0.1}))
    assert isinstance(energy, Planner) and energy.policy == EnergyRule(weight=0.25)
    assert energy.hysteresis == 0.1  # from policy.hysteresis
    assert build_policy(scenario_with({"kind": "acmommt", "step": 0.2})).profile.step == 0.2


@pytest.mark.parametrize(("value", "match"), [
    ("greedy", r"tiny.yaml: policy: expected one of acmommt, nearest, paper, static, "
               r"found 'greedy'"),
    ("papr", r"found 'papr'; did you mean 'paper'\?"),
    ({"kind": "nearst"}, r"policy.kind: expected one of .*found 'nearst'; did you mean 'nearest'"),
    ({"kind": "energy"}, r"policy.kind: expected one of acmommt, nearest, paper, static, "
                         r"found 'energy'"),
    ({"energy_weight": 1.0},
     r"tiny.yaml: policy.kind: missing required key \(expected one of acmommt"),
    ({"kind": "paper", "assignment": "energy", "weight": 1.0},
     r"policy.weight: unknown key; did you mean 'energy_weight'\?"),
    ({"kind": "paper", "assignment": "enrgy"},
     r"tiny.yaml: policy(\.assignment)?: .*energy, greedy, hungarian.*'enrgy'"),
    ({"kind": "paper", "assignment": "energy", "energy_weight": -1},
     r"policy.energy_weight: expected >= 0, found -1"),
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
        build_policy(sc)
