"""Following the policy's proposal through the environments is the batch run, exactly.

The reference is :func:`frontview.scenario.simulate` (what ``frontview run``
runs) with the same seed; the paper's scenarios in full, the world scenarios
shortened.
"""

from __future__ import annotations

import numpy as np
import pytest

from frontview.env import FOLLOW, parallel_env, team_env
from frontview.env.baselines import proposal_actions
from frontview.metrics import compute_metrics
from frontview.scenario import load_scenario, simulate


def _run_parallel(env, seed, controller=None):
    obs, infos = env.reset(seed=seed)
    while env.agents:
        if controller is None:
            actions = proposal_actions(env, obs)
        else:
            actions = controller(env, obs, infos)
        obs, _, _, _, infos = env.step(actions)
    return env.trace()


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig6"])
@pytest.mark.parametrize("seed", [0, 5])
def test_following_the_proposal_reproduces_the_batch_run(name, seed):
    sc = load_scenario(name)
    reference = simulate(sc, seed=seed)
    trace = _run_parallel(parallel_env(sc), seed)
    assert abs(compute_metrics(trace).mean_evaluation
               - compute_metrics(reference).mean_evaluation) <= 1e-9
    # stronger than the 1e-9: the same run, sample for sample
    for field in ("robots", "goals", "observer", "camera_eval", "target_eval", "energy"):
        np.testing.assert_array_equal(getattr(trace, field), getattr(reference, field), field)


def test_team_env_following_reproduces_the_batch_run():
    sc = load_scenario("paper-fig6")
    reference = compute_metrics(simulate(sc, seed=2)).mean_evaluation
    env = team_env(sc)
    env.reset(seed=2)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(FOLLOW)
        done = terminated or truncated
    assert abs(env.metrics().mean_evaluation - reference) <= 1e-9


@pytest.mark.parametrize("name", ["office", "crowded"])
def test_following_reproduces_world_scenarios(name, shortened):
    sc = shortened(name, 8.0)
    reference = simulate(sc, seed=42)
    trace = _run_parallel(parallel_env(sc), 42)
    assert abs(compute_metrics(trace).mean_evaluation
               - compute_metrics(reference).mean_evaluation) <= 1e-9
    np.testing.assert_array_equal(trace.robots, reference.robots)


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig6"])
def test_expert_choices_reproduce_the_run_where_goals_are_held(name):
    # goal_motion: hold, so the proposal's goal given as an override is the same goal,
    # and "stop" (a zero command) is what the simulation does with a released robot
    sc = load_scenario(name)
    reference = simulate(sc, seed=0)

    def expert(env, obs, infos):
        return {a: infos[a]["expert_action"] for a in env.agents}

    trace = _run_parallel(parallel_env(sc, action="choice"), 0, expert)
    np.testing.assert_array_equal(trace.camera_eval, reference.camera_eval)


def test_an_override_does_not_outlive_its_period():
    # Simulation.propose re-applies the previous period's goal override; the env
    # clears it, so a period of FOLLOW after an overridden one follows the plan
    env = parallel_env("paper-fig6")
    env.reset(seed=0)
    env.step({a: (np.array([1.0, 0.0]) if a == "camera_1" else FOLLOW) for a in env.agents})
    proposed = env.team.state.plan.robot_goals()[0]
    np.testing.assert_array_equal(env.team.proposal[0], proposed)
    env.step(dict.fromkeys(env.agents, FOLLOW))
    trace = env.trace()
    np.testing.assert_array_equal(trace.goals[26, 0], proposed)  # held in paper-fig6


def test_infos_carry_the_proposal_the_simulation_then_follows():
    env = parallel_env("paper-fig6")
    _, infos = env.reset(seed=0)
    first = {a: infos[a]["proposal_goal"].copy() for a in env.agents}
    stops = {a: infos[a]["proposal_stop"] for a in env.agents}
    env.step(dict.fromkeys(env.agents, FOLLOW))
    goals = env.trace().goals[0]
    for i, a in enumerate(env.possible_agents):
        if stops[a]:
            assert np.isnan(goals[i]).all()
        else:
            np.testing.assert_array_equal(goals[i], first[a])
    assert not stops["camera_1"] and infos["camera_1"]["observes"].tolist() == [0, 1]
