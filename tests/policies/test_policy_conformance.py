"""One conformance check run over every registered team policy (after Gymnasium's env_checker)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.config import SimConfig
from frontview.controllers import TrackingController
from frontview.errors import InputShapeError, PlanningError
from frontview.policies import (
    POLICIES,
    Policy,
    PolicyContext,
    parse_policy_spec,
    policy_names,
)
from frontview.scheduling import Plan
from frontview.sim import Simulation
from frontview.targets import ConstantVelocity, RandomWalk

SPEC = ViewSpec(0.6, 0.12)
START = np.array([[0.0, 0.0, 0.0], [1.5, 0.2, 1.0], [0.4, 1.6, -2.0], [2.5, 2.0, 3.0]])
MODELS = (
    ConstantVelocity(start=(0.5, 0.5), velocity=(0.05, 0.02)),
    RandomWalk(start=(1.5, 1.5), speed=0.05, turn_std=0.5, bounds=((0, 0), (3, 3))),
)
CONTEXT = PolicyContext(spec=SPEC, robots=START, targets=MODELS, duration=4.0, plan_dt=0.5)
# every registered policy, and the paper's with each of its other assignment rules
# (the former "hungarian" and "energy" policies), and the preset whose plans are TeamPlans
VARIANTS = [*policy_names(), "paper:assignment=hungarian", "paper:assignment=energy",
            "frontal"]


def build(variant):
    choice = parse_policy_spec(variant)
    return choice.build(CONTEXT)


def test_registry_holds_the_issue_policies():
    # the old "energy" and "hungarian" policies are "paper" with an assignment option
    assert policy_names() == ("acmommt", "nearest", "paper", "static")


def random_inputs(rng, m, k):
    robots = np.column_stack([rng.uniform(0, 3, (m, 2)), rng.uniform(-np.pi, np.pi, m)])
    targets = np.column_stack([rng.uniform(0, 3, (k, 2)), rng.uniform(-np.pi, np.pi, k)])
    available = rng.random(m) < 0.75
    energy = rng.uniform(0, 30, m)
    return robots, targets, available, energy


def check_plan(plan, robots, targets, available):
    m, k = robots.shape[0], targets.shape[0]
    assert isinstance(plan, Plan)
    assert (plan.n_robots, plan.n_targets) == (m, k)
    served = plan.assignment[plan.assignment >= 0]
    assert np.all(available[served]), "an unavailable robot was given a group"
    observer = plan.observer()
    assert observer.shape == (k,)
    assert np.all((observer == -1) | ((observer >= 0) & (observer < m)))
    assert np.all(available[observer[observer >= 0]])
    goals = plan.robot_goals()
    assert goals.shape == (m, 2)
    assert np.all(np.isfinite(goals[served])), "a serving robot has no goal"
    # NaN rows are whole rows; unavailable robots never get a goal
    assert np.array_equal(np.isnan(goals[:, 0]), np.isnan(goals[:, 1]))
    assert np.all(np.isnan(goals[~available]))
    assert np.all((plan.scores >= 0) & (plan.scores <= 1))


@pytest.mark.parametrize("name", VARIANTS)
def test_policy_conformance(name):
    policy = build(name)
    assert isinstance(policy, Policy)
    clone = pickle.loads(pickle.dumps(policy))  # process pools and Dask ship policies
    rng = np.random.default_rng(11)
    for m, k in [(4, 1), (4, 2), (4, 3), (4, 6)]:
        robots, targets, available, energy = random_inputs(rng, m, k)
        previous = None
        for _ in range(3):  # a few steps, each fed the previous plan
            plan = policy.plan(robots, targets, available=available, energy_used=energy,
                               previous=previous)
            check_plan(plan, robots, targets, available)
            again = clone.plan(robots, targets, available=available, energy_used=energy,
                               previous=previous)
            assert plan.to_dict() == again.to_dict(), "same inputs, different plan"
            previous = plan
            robots = robots + rng.normal(0, 0.05, robots.shape)
            targets = targets + rng.normal(0, 0.05, targets.shape)
    nobody = policy.plan(robots, targets, available=np.zeros(4, dtype=bool))
    assert np.all(nobody.observer() == -1) and np.all(np.isnan(nobody.robot_goals()))


@pytest.mark.parametrize("name", VARIANTS)
def test_policy_rejects_bad_inputs(name):
    policy = build(name)
    targets = [[0.0, 0.0, 0.0]]
    with pytest.raises(InputShapeError, match=r"available must have shape \(4,\)"):
        policy.plan(START, targets, available=[True, False])
    with pytest.raises(InputShapeError, match=r"targets must have shape \(K, 3\)"):
        policy.plan(START, [[0.0, 0.0]])
    with pytest.raises((PlanningError, InputShapeError), match="energy_used"):
        policy.plan(START, targets, energy_used=[-1.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize("name", VARIANTS)
def test_policy_drives_the_simulator(name):
    policy = build(name)
    sim = Simulation(spec=SPEC, policy=policy, controller=TrackingController(), robots=START,
                    targets=MODELS, config=SimConfig(duration=4.0, dt=0.05, plan_dt=0.5))
    trace = sim.run(seed=3)
    assert trace.observer.shape == (81, 2)
    assert np.all(np.isfinite(trace.robots))
    assert np.all((trace.target_eval >= 0) & (trace.target_eval <= 1))
    again = Simulation(spec=SPEC, policy=build(name),
                       controller=TrackingController(), robots=START, targets=MODELS,
                       config=SimConfig(duration=4.0, dt=0.05, plan_dt=0.5)).run(seed=3)
    assert trace.equals(again), "same seed, different trace"


def test_every_entry_documents_itself():
    for cls in POLICIES.values():
        assert cls.summary and cls.from_context.__doc__
        cls.Options()  # every option has a default
