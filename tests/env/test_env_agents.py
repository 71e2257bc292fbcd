"""Agents, rewards, observations and seeding of the camera-team environments."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from frontview.env import FOLLOW, EnvOptions, parallel_env, team_env
from frontview.env.spaces import OWN_FIELDS
from frontview.errors import ParameterError, SimulationError
from frontview.metrics import compute_metrics
from frontview.scenario import load_scenario, parse_scenario
from frontview.scenario.io import builtin_text, parse_yaml


def _rollout(env, seed, steps=None):
    """Seeded random actions; the episode's observations, rewards and agents per step."""
    obs, _ = env.reset(seed=seed)
    for i, a in enumerate(env.possible_agents):
        env.action_space(a).seed(100 + i)
    out = []
    while env.agents and (steps is None or len(out) < steps):
        obs, rewards, _, _, _ = env.step({a: env.action_space(a).sample() for a in env.agents})
        out.append((sorted(obs), np.stack([obs[a] for a in sorted(obs)]),
                    [rewards[a] for a in sorted(rewards)]))
    return out


# ---------------------------------------------------------------- agents and batteries


def test_an_agent_whose_battery_empties_is_terminated_and_leaves(with_batteries):
    # idle draw 0.5 W: 1 J lasts 2 s for the released camera 3; camera 1 also drives
    # (5 J/m), so 2.6 J lasts it less than 5.2 s
    sc = with_batteries(load_scenario("paper-fig6"), {2: 1.0, 0: 2.6})
    env = parallel_env(sc)
    env.reset(seed=0)
    gone: dict[str, float] = {}
    while env.agents:
        live = list(env.agents)
        t = env.team.state.t
        obs, rewards, term, trunc, infos = env.step(dict.fromkeys(live, FOLLOW))
        assert set(obs) == set(rewards) == set(term) == set(trunc) == set(infos) == set(live)
        for a in live:
            if term[a]:
                assert a not in env.agents and not trunc[a]
                assert infos[a]["battery"] == 0.0
                gone[a] = t
        assert not set(gone) & set(env.agents)  # no agent comes back
    assert set(gone) == {"camera_1", "camera_3"}
    assert 1.5 <= gone["camera_3"] < 2.0 and gone["camera_1"] < 5.2
    trace = env.trace()
    assert not trace.available[-1, 0] and not trace.available[-1, 2]
    assert np.isnan(trace.camera_eval[-1, 2])  # a dead camera observes nothing


def test_a_dead_robot_ignores_actions_in_the_team_env(with_batteries):
    sc = with_batteries(load_scenario("paper-fig4"), {0: 0.4, 1: 0.4})
    env = team_env(sc)
    env.reset(seed=0)
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(np.ones((2, 2), dtype=np.float32))
        steps += 1
    assert terminated and not truncated and steps == 1  # 0.4 J: gone within 0.8 s
    assert not info["available"].any()
    with pytest.raises(SimulationError, match="episode is over"):
        env.step(FOLLOW)


# ---------------------------------------------------------------- seeding


def test_same_seed_same_episode_and_other_seeds_differ(shortened):
    sc = shortened("crowded", 3.0)  # visitors arrive at random
    a, b = _rollout(parallel_env(sc), 3), _rollout(parallel_env(sc), 3)
    assert len(a) == len(b)
    for (na, oa, ra), (nb, ob, rb) in zip(a, b, strict=True):
        assert na == nb and ra == rb
        np.testing.assert_array_equal(oa, ob)
    c = _rollout(parallel_env(sc), 4)
    assert any(not np.array_equal(x[1], y[1]) for x, y in zip(a, c, strict=False))


def test_unseeded_resets_continue_reproducibly_from_the_last_seed(shortened):
    sc = shortened("crowded", 1.0)
    first, second = parallel_env(sc), parallel_env(sc)
    for env in (first, second):
        env.reset(seed=11)
    obs1, _ = first.reset()
    obs2, _ = second.reset()
    for a in obs1:
        np.testing.assert_array_equal(obs1[a], obs2[a])
    assert first.team.sim.trace().meta["seed"] != 11  # a new episode, not a replay


def test_team_env_seeding_is_reproducible(shortened):
    sc = shortened("crowded", 2.0)
    runs = []
    for _ in range(2):
        env = team_env(sc, action="choice")
        obs, _ = env.reset(seed=5)
        env.action_space.seed(0)
        seq = [obs]
        done = False
        while not done:
            obs, r, term, trunc, _ = env.step(env.action_space.sample())
            seq += [obs, np.array([r])]
            done = term or trunc
        runs.append(np.concatenate([s.ravel() for s in seq]))
    np.testing.assert_array_equal(*runs)


# ---------------------------------------------------------------- rewards


def test_own_reward_is_the_period_mean_of_the_camera_evaluation():
    env = parallel_env("paper-fig6")
    env.reset(seed=0)
    marks, rewards = [0], []
    while env.agents:
        _, r, _, _, _ = env.step(dict.fromkeys(env.agents, FOLLOW))
        rewards.append([r[a] for a in env.possible_agents])
        marks.append(len(env.team.sim.recorder))
    cam = np.nan_to_num(env.trace().camera_eval)
    for p, row in enumerate(rewards):
        np.testing.assert_allclose(row, cam[marks[p]:marks[p + 1]].mean(axis=0), atol=1e-12)


def test_team_reward_weighted_by_samples_is_the_mean_evaluation():
    env = parallel_env("paper-fig4", team_weight=1.0)
    env.reset(seed=0)
    total, samples, start = 0.0, 0, 0
    while env.agents:
        _, r, _, _, _ = env.step(dict.fromkeys(env.agents, FOLLOW))
        assert r["camera_1"] == r["camera_2"]
        n = len(env.team.sim.recorder) - start
        total, samples, start = total + r["camera_1"] * n, samples + n, start + n
    assert math.isclose(total / samples, compute_metrics(env.trace()).mean_evaluation,
                        rel_tol=0, abs_tol=1e-12)


def test_energy_penalty_charges_the_share_of_battery_used():
    plain, charged = parallel_env("paper-fig4"), parallel_env("paper-fig4", energy_penalty=10.0)
    plain.reset(seed=0)
    charged.reset(seed=0)
    act = {"camera_1": np.array([1.0, 0.0]), "camera_2": FOLLOW}
    _, r0, _, _, _ = plain.step(act)
    _, r1, _, _, info = charged.step(act)
    cap = load_scenario("paper-fig4").robots[0].battery.capacity
    for a in ("camera_1", "camera_2"):
        used = info[a]["energy_used"] / cap
        assert used > 0
        assert math.isclose(r0[a] - r1[a], 10.0 * used, rel_tol=1e-12)


# ---------------------------------------------------------------- actions


def test_an_offset_moves_the_goal_in_the_robots_own_frame():
    env = parallel_env("paper-fig6", max_offset=0.3)
    env.reset(seed=0)
    pose = env.team.state.believed[5].copy()  # camera 6 faces -y
    env.step({a: (np.array([1.0, 0.5]) if a == "camera_6" else FOLLOW) for a in env.agents})
    goal = env.trace().goals[0, 5]
    forward = np.array([np.cos(pose[2]), np.sin(pose[2])])
    left = np.array([-forward[1], forward[0]])
    np.testing.assert_allclose(goal, pose[:2] + 0.3 * forward + 0.15 * left, atol=1e-12)


def test_out_of_box_offsets_are_clipped_and_residuals_start_at_the_proposal():
    env = parallel_env("paper-fig6", action="residual", max_offset=0.2)
    _, infos = env.reset(seed=0)
    base = infos["camera_1"]["proposal_goal"].copy()
    heading = env.team.state.believed[0, 2]
    env.step({a: (np.array([5.0, 0.0]) if a == "camera_1" else FOLLOW) for a in env.agents})
    goal = env.trace().goals[0, 0]
    np.testing.assert_allclose(goal, base + 0.2 * np.array([np.cos(heading), np.sin(heading)]),
                               atol=1e-12)


def test_goals_in_a_world_are_moved_to_free_space(shortened):
    sc = shortened("office", 2.0)
    env = parallel_env(sc, max_offset=5.0)
    env.reset(seed=0)
    # camera 4 in the middle room faces -y, towards the corridor wall 5 m away
    env.step({a: (np.array([1.0, 0.0]) if a == "camera_4" else FOLLOW) for a in env.agents})
    goal = env.trace().goals[0, 3]
    assert bool(sc.world.is_free(goal, clearance=0.19))


def test_choices_are_the_nearest_proposed_goals_and_zero_stops():
    env = parallel_env("paper-fig6", action="choice", n_choices=3)
    _, infos = env.reset(seed=0)
    mask = infos["camera_2"]["action_mask"]
    assert mask.tolist() == [1, 1, 0, 0]  # one group at the start: one goal to choose
    plan_goal = env.team.state.plan.goals[0]
    actions = dict.fromkeys(env.agents, FOLLOW)
    actions.update(camera_2=1, camera_3=0, camera_4=3)  # 3 does not exist: stop
    env.step(actions)
    trace = env.trace()
    np.testing.assert_array_equal(trace.goals[0, 1], plan_goal)
    np.testing.assert_allclose(trace.robots[-1, 2, :2], trace.robots[0, 2, :2])
    np.testing.assert_allclose(trace.robots[-1, 3, :2], trace.robots[0, 3, :2])


# ---------------------------------------------------------------- observations


def _noisy(name: str):
    data = parse_yaml(builtin_text(name), file=f"builtin:{name}")
    data["perception"] = {"targets": "kalman", "localization": "beacon",
                          "beacons": [[-1.0, -1.0], [6.0, -1.0], [6.0, 2.0], [-1.0, 2.0]]}
    return parse_scenario(data, file=name)


def test_observations_read_beliefs_not_the_truth():
    env = parallel_env(_noisy("paper-fig6"), n_targets=2, length_scale=1.0)
    env.reset(seed=0)
    layout = env.team.layout
    for _ in range(4):
        obs, *_ = env.step(dict.fromkeys(env.agents, FOLLOW))
    st = env.team.state
    x, y = layout.index("own", 0, "x"), layout.index("own", 0, "y")
    for i, a in enumerate(env.possible_agents):
        np.testing.assert_allclose(obs[a][[x, y]], st.believed[i, :2], atol=1e-6)
    assert not np.allclose(st.believed[:, :2], st.robots[:, :2], atol=1e-6)  # noisy beliefs
    # the nearest target slot is the estimate, in the robot's frame
    me = st.believed[0]
    near = np.argmin(np.hypot(*(st.estimates[:, :2] - me[:2]).T))
    d = st.estimates[near, :2] - me[:2]
    c, s = np.cos(me[2]), np.sin(me[2])
    fwd, left = layout.index("target", 0, "forward"), layout.index("target", 0, "left")
    np.testing.assert_allclose(obs["camera_1"][[fwd, left]],
                               [c * d[0] + s * d[1], -s * d[0] + c * d[1]], atol=1e-6)


def test_observation_layout_names_every_entry():
    env = parallel_env("paper-fig6", n_targets=3, n_teammates=5)
    layout = env.team.layout
    assert len(layout.names) == layout.size == env.observation_space("camera_1").shape[0]
    assert layout.names[: len(OWN_FIELDS)] == tuple(f"own.{f}" for f in OWN_FIELDS)
    obs, _ = env.reset(seed=0)
    mask = [layout.index("teammate", j, "mask") for j in range(5)]
    assert obs["camera_1"][mask].tolist() == [1, 1, 1, 1, 1]  # 7 teammates, 5 slots
    tmask = [layout.index("target", j, "mask") for j in range(3)]
    assert obs["camera_1"][tmask].tolist() == [1, 1, 0]  # 2 targets, 3 slots


# ---------------------------------------------------------------- errors


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"n_targets": -1}, r"EnvOptions.n_targets must be an int >= 0, got -1"),
    ({"max_offset": 0.0}, r"EnvOptions.max_offset must be a finite number > 0 or None, got 0.0"),
    ({"team_weight": 1.5}, r"EnvOptions.team_weight must be in \[0, 1\], got 1.5"),
    ({"energy_penalty": float("nan")}, r"EnvOptions.energy_penalty must be a finite number"),
    ({"action": "goal"}, r"EnvOptions.action must be one of offset, residual, choice"),
    ({"max_step": 3}, r"unknown environment option 'max_step'; did you mean 'max_steps'\?"),
    ({"n_choices": True}, r"EnvOptions.n_choices must be an int >= 1, got True"),
])
def test_bad_options_raise_parameter_errors(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        parallel_env("paper-fig4", **kwargs)


def test_bad_actions_raise_parameter_errors():
    env = parallel_env("paper-fig4")
    env.reset(seed=0)
    with pytest.raises(ParameterError, match="no action for live agent 'camera_2'"):
        env.step({"camera_1": FOLLOW})
    with pytest.raises(ParameterError, match="unknown agent 'camera_9'"):
        env.step({"camera_1": FOLLOW, "camera_2": FOLLOW, "camera_9": FOLLOW})
    with pytest.raises(ParameterError, match=r"actions\['camera_1'\] must be 2 finite numbers"):
        env.step({"camera_1": [np.nan, 0.0], "camera_2": FOLLOW})
    choice = parallel_env("paper-fig4", action="choice")
    choice.reset(seed=0)
    with pytest.raises(ParameterError, match=r"must be an int in \[0, 4\]"):
        choice.step({"camera_1": 7, "camera_2": FOLLOW})
    with pytest.raises(ParameterError, match=r"team_env: action must have shape \(2, 2\)"):
        team = team_env("paper-fig4")
        team.reset(seed=0)
        team.step(np.zeros(3))
    with pytest.raises(SimulationError, match="call reset"):
        parallel_env("paper-fig4").team.observations()


def test_max_steps_truncates_every_agent():
    env = parallel_env("paper-fig6", options=EnvOptions(max_steps=3))
    env.reset(seed=0)
    for _ in range(3):
        _, _, term, trunc, _ = env.step(dict.fromkeys(env.agents, FOLLOW))
    assert all(trunc.values()) and not any(term.values()) and env.agents == []
    with pytest.raises(SimulationError, match="no agents are left"):
        env.step({})


def test_the_core_package_does_not_import_the_env_libraries():
    import subprocess
    import sys

    code = ("import sys, frontview; frontview.simulate; frontview.load_scenario; "
            "import frontview.scenario, frontview.sim; "
            "print(any(m.split('.')[0] in ('pettingzoo', 'gymnasium') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_options_round_trip_through_dataclasses():
    opt = EnvOptions(action="choice", n_choices=2)
    assert dataclasses.replace(opt, n_choices=3).n_choices == 3
    with pytest.raises(dataclasses.FrozenInstanceError):
        opt.n_choices = 5  # type: ignore[misc]
