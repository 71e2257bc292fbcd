"""The steppable simulation: stepping, reading the state, overriding robots, recording prefixes."""

from __future__ import annotations

import numpy as np
import pytest

from frontview.errors import ParameterError, SimulationError
from frontview.metrics import with_reference
from frontview.scenario import build_simulation, load_scenario


@pytest.fixture
def sim():
    return build_simulation(load_scenario("paper-fig6"))


def test_reading_or_stepping_before_reset_is_an_error(sim):
    with pytest.raises(SimulationError, match=r"call reset\(seed\)"):
        sim.step()
    with pytest.raises(SimulationError, match=r"call reset\(seed\)"):
        _ = sim.state


def test_a_step_is_one_planning_period_and_the_state_is_a_snapshot(sim):
    first = sim.reset(seed=0)
    assert first.t == 0.0 and first.plan is None and not first.done
    after = sim.step()
    assert after.t == pytest.approx(0.5)  # dT
    assert after.step_index == 25
    assert after.plan is not None and after.goals.shape == (8, 2)
    with pytest.raises(ValueError):  # read-only
        after.robots[0, 0] = 1.0
    assert np.array_equal(after.believed, after.robots[:, :3])  # perfect localization


def test_advance_in_dt_equals_stepping_in_dT(sim):
    sim.reset(seed=0)
    while not sim.done:
        sim.step()
    stepped = sim.trace()
    sim.reset(seed=0)
    while not sim.done:
        sim.advance(7)  # not a divisor of the 25 steps per period
    assert sim.trace().same_arrays(stepped)


def test_outside_code_overrides_one_robots_goals_and_the_trace_shows_it(sim):
    sim.reset(seed=0)
    plain = build_simulation(load_scenario("paper-fig6")).run(seed=0)
    for _ in range(4):
        sim.step()
    proposal = sim.propose()  # the policy's plan for the coming period
    assert proposal is sim.state.plan
    park = (1.0, 1.5)
    sim.step(goals={7: park})  # robot 7 (camera 8) is sent away for one period
    while not sim.done:
        sim.step()
    trace = sim.trace()
    period = slice(4 * 25, 5 * 25)
    assert np.all(trace.goals[period, 7] == park)
    assert not np.array_equal(trace.robots[period.stop, 7], plain.robots[period.stop, 7])
    # before the override nothing differed
    assert np.array_equal(trace.robots[: period.start + 1], plain.robots[: period.start + 1])
    # the override lapsed with its period: the policy's goal is back
    assert not np.all(trace.goals[period.stop + 1, 7] == park)


def test_command_override_drives_the_robot_as_told(sim):
    sim.reset(seed=0)
    start = sim.state.robots[2, :2].copy()
    commands = np.full((8, 2), np.nan)
    commands[2] = (0.2, 0.0)  # straight ahead along its heading
    state = sim.step(commands=commands)
    heading = sim.poses[2, 2]
    moved = state.robots[2, :2] - start
    assert np.hypot(*moved) > 0.05
    assert abs(np.arctan2(moved[1], moved[0]) - heading) < 1e-6


def test_trace_of_a_prefix_and_of_a_finished_run(sim):
    sim.reset(seed=0)
    for _ in range(3):
        sim.step()
    prefix = sim.trace()
    assert len(prefix) == 75 and prefix.t[-1] == pytest.approx(1.48)
    assert sim.trace(upto=10).t.tolist() == prefix.t[:10].tolist()
    while not sim.done:
        sim.step()
    whole = with_reference(sim.trace())
    assert len(whole) == 751
    assert np.array_equal(whole.robots[:75], prefix.robots)
    with pytest.raises(SimulationError, match="done"):
        sim.step()


def test_overrides_are_checked(sim):
    sim.reset(seed=0)
    with pytest.raises(ParameterError, match=r"goals: robot index must be in \[0, 8\), got 9"):
        sim.step(goals={9: (0.0, 0.0)})
    with pytest.raises(ParameterError, match=r"commands must have shape \(8, 2\)"):
        sim.step(commands=np.zeros((3, 2)))
    with pytest.raises(ParameterError, match="advance: n must be an int >= 0, got -1"):
        sim.advance(-1)


def test_propose_never_sees_the_last_periods_override(sim):
    sim.reset(seed=0)
    sim.step(goals={0: (9.0, 9.0)})
    plan = sim.propose()  # the next period: the override has lapsed
    want = np.asarray(plan.robot_goals(), dtype=float)[0]
    got = sim.state.goals[0]
    assert not np.array_equal(got, [9.0, 9.0])
    assert np.array_equal(got, want, equal_nan=True)


def test_a_recorder_window_costs_only_its_length(sim):
    sim.reset(seed=0)
    sim.step()
    sim.step()
    whole = sim.recorder.arrays()
    window = sim.recorder.arrays(start=25)
    assert np.array_equal(window["robots"], whole["robots"][25:])
    assert window["t"][0] == whole["t"][25]
