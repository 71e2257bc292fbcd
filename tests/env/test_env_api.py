"""PettingZoo's and Gymnasium's own conformance checkers on the camera-team environments."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

from frontview.env import FOLLOW, parallel_env, team_env


def test_parallel_api_test_passes(scenario):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker warns about what it does not assert
        parallel_api_test(parallel_env(scenario), num_cycles=1000)


def test_parallel_seed_test_passes(scenario):
    parallel_seed_test(lambda: parallel_env(scenario))


@pytest.mark.parametrize("action", ["residual", "choice"])
def test_other_action_kinds_pass_both_checkers(action, shortened):
    sc = shortened("paper-fig6", 5.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(parallel_env(sc, action=action))
    parallel_seed_test(lambda: parallel_env(sc, action=action))


@pytest.mark.parametrize(("name", "action", "observation"), [
    ("paper-fig6", "offset", "agents"),
    ("paper-fig6", "choice", "state"),
    ("office", "residual", "agents"),
])
def test_team_env_passes_check_env(name, action, observation, shortened):
    env = team_env(shortened(name, 3.0), action=action, observation=observation)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


def test_spaces_are_bounded_and_contain_every_observation_and_state(shortened):
    env = parallel_env(shortened("crowded", 3.0), n_targets=3, n_teammates=2)
    obs, _ = env.reset(seed=1)
    for agent in env.possible_agents:
        space = env.observation_space(agent)
        assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
        assert space.shape == (env.team.layout.size,)
        box = env.action_space(agent)
        assert np.all(np.isfinite(box.low)) and np.all(np.isfinite(box.high))
    while env.agents:
        assert env.state() in env.state_space
        for agent, value in obs.items():
            assert value in env.observation_space(agent), agent
        obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})


def test_team_env_follow_runs_to_truncation():
    env = team_env("paper-fig4")
    env.reset(seed=0)
    steps, truncated, terminated = 0, False, False
    while not (truncated or terminated):
        _, _, terminated, truncated, _ = env.step(FOLLOW)
        steps += 1
    assert truncated and not terminated and steps == 24  # 12 s / dT 0.5 s
