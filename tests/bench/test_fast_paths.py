"""The simulator's inner-loop fast paths give the numbers of their one-pass versions.

From :data:`~frontview.dynamics.unicycle.SUBSET_MIN` robots on, the dynamics, the
controllers and the pan work on the busy robots only (what makes M = 1000 reach
the benchmark's robot-steps target). Each is compared here, bit for bit, with
the same function applied to every robot at once, on teams where most robots
are idle, some are halted and limits differ per robot.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.controllers import PointController, TrackingController
from frontview.controllers.pan import _turn, pan_step
from frontview.dynamics import UnicycleLimits, initial_state, unicycle_step
from frontview.dynamics.unicycle import SUBSET_MIN, _step, modulo

M = 2 * SUBSET_MIN


def team(seed, busy=0.1):
    """M robots, a ``busy`` share with goals and speed, the rest parked; per-robot limits."""
    rng = np.random.default_rng(seed)
    state = initial_state(np.column_stack([rng.uniform(0, 40, (M, 2)),
                                           rng.uniform(-math.pi, math.pi, M)]))
    n = int(busy * M)
    state[:n, 3] = rng.uniform(-0.2, 0.2, n)
    state[:n, 4] = rng.uniform(-1, 1, n)
    goals = np.full((M, 2), np.nan)
    goals[:n] = state[:n, :2] + rng.normal(0, 1.0, (n, 2))
    velocities = np.zeros((M, 2))
    velocities[:n] = rng.normal(0, 0.05, (n, 2))
    limits = UnicycleLimits.stack([UnicycleLimits(max_speed=float(v))
                                   for v in rng.uniform(0.1, 0.3, M)])
    return state, goals, velocities, limits


@pytest.mark.parametrize("controller", [TrackingController(), PointController()])
def test_controllers_on_busy_robots_equal_one_pass(controller):
    state, goals, velocities, limits = team(0)
    fast = controller.command(state, goals, velocities, limits)  # the subset path
    has = ~np.isnan(goals[:, 0])
    one_pass = controller._law(state, np.where(has[:, None], goals, state[:, :2]),
                               np.where(has[:, None], velocities, 0.0), limits)
    np.testing.assert_array_equal(fast, one_pass)
    assert np.all(fast[~has] == 0.0)  # no goal: (0, 0), the Controller contract


def test_unicycle_step_on_moving_robots_equals_one_pass():
    state, goals, velocities, limits = team(1)
    command = TrackingController().command(state, goals, velocities, limits)
    halt = np.zeros(M, dtype=bool)
    halt[5:40:3] = True  # some moving robots lose power
    fast = unicycle_step(state, command, limits, 0.01, halt=halt)
    full = _step(state, command, limits, 0.01, halt)
    np.testing.assert_array_equal(fast.state, full.state)
    np.testing.assert_array_equal(fast.distance, full.distance)
    np.testing.assert_array_equal(fast.turned, full.turned)
    parked = (state[:, 3] == 0) & (command[:, 0] == 0) & (command[:, 1] == 0)
    np.testing.assert_array_equal(fast.state[parked], state[parked])  # exactly unmoved
    assert np.all(fast.state[halt, 3:] == 0.0)


def test_pan_step_on_aiming_cameras_equals_one_pass():
    rng = np.random.default_rng(2)
    state, _, _, _ = team(2)
    pan = rng.uniform(-math.pi, math.pi, M)
    aims = np.full((M, 2), np.nan)
    aims[:30] = rng.uniform(0, 40, (30, 2))
    rates = rng.uniform(0.5, 3.0, M)
    fast = pan_step(pan, state, aims, rates, 0.05)
    one_pass = np.where(np.isnan(aims[:, 0]), pan, _turn(pan, state, aims, rates, 0.05))
    np.testing.assert_array_equal(fast, one_pass)
    np.testing.assert_array_equal(fast[30:], pan[30:])


def test_modulo_is_numpy_remainder():
    # up to the sign of a zero result, for large arrays (fmod path) and small (remainder)
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-50, 50, 5000), np.arange(-9, 10) * math.pi, [0.0, -1e-300]])
    for period in (math.pi, 2 * math.pi, 3.0):
        for values in (x, x[:50]):
            assert np.array_equal(modulo(values, period) + 0.0, np.remainder(values, period) + 0.0)
