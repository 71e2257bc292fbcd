"""Unicycle dynamics: exact arcs, limits, halting, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.bodies import PanCamera
from frontview.dynamics import (
    HEADING,
    SPEED,
    TURN_RATE,
    UnicycleLimits,
    initial_state,
    unicycle_step,
    wrap_angle,
)

FREE = UnicycleLimits(
    max_speed=10.0, max_turn_rate=50.0, max_accel=math.inf, max_turn_accel=math.inf
)


def drive(state, command, limits, dt, n):
    for _ in range(n):
        state = unicycle_step(state, command, limits, dt).state
    return state


@given(
    v=st.floats(-1.0, 1.0),
    w=st.floats(-3.0, 3.0),
    dt=st.floats(0.001, 0.2),
    n=st.integers(1, 50),
)
def test_constant_command_follows_the_exact_circular_arc(v, w, dt, n):
    # closed form from the origin, heading 0: x = v/w sin(wT), y = v/w (1 - cos wT)
    # (the straight line x = vT when w = 0); written with sinc to cover w -> 0
    s = drive(initial_state([[0.0, 0.0, 0.0]]), np.array([[v, w]]), FREE, dt, n)
    big_t = n * dt
    chord = v * big_t * np.sinc(w * big_t / (2 * math.pi))
    assert s[0, 0] == pytest.approx(chord * math.cos(w * big_t / 2), abs=1e-9)
    assert s[0, 1] == pytest.approx(chord * math.sin(w * big_t / 2), abs=1e-9)
    assert s[0, HEADING] == pytest.approx(wrap_angle(w * big_t), abs=1e-9)


def test_acceleration_ramp_distance_by_hand():
    # 0 -> 0.2 m/s at 0.5 m/s^2 takes 0.4 s and covers 0.5 * 0.5 * 0.4^2 = 0.04 m;
    # the remaining 0.6 s at 0.2 m/s add 0.12 m: 0.16 m after 1 s (exact: the speed
    # is linear within each step and the step integrates its mean)
    s = drive(initial_state([[0.0, 0.0, 0.0]]), np.array([[0.2, 0.0]]), UnicycleLimits(), 0.1, 10)
    assert s[0, 0] == pytest.approx(0.16, abs=1e-12)
    assert s[0, SPEED] == pytest.approx(0.2)


def test_commands_are_clipped_to_speed_and_turn_limits():
    lim = UnicycleLimits(
        max_speed=0.25, max_turn_rate=4.0, max_accel=math.inf, max_turn_accel=math.inf
    )
    step = unicycle_step(
        initial_state([[0, 0, 0], [0, 0, 0]]), np.array([[5.0, -9.0], [-5.0, 9.0]]), lim, 0.01
    )
    assert step.state[:, SPEED].tolist() == [0.25, -0.25]
    assert step.state[:, TURN_RATE].tolist() == [-4.0, 4.0]
    # distance and turn of the step: |v| dt and |omega| dt
    assert step.distance == pytest.approx([0.0025, 0.0025])
    assert step.turned == pytest.approx([0.04, 0.04])


@given(
    cmd=st.lists(st.tuples(st.floats(-3, 3), st.floats(-20, 20)), min_size=1, max_size=6),
    dt=st.floats(0.001, 0.1),
)
def test_limits_hold_for_any_command(cmd, dt):
    lim = UnicycleLimits()
    command = np.array(cmd)
    s0 = initial_state(np.zeros((len(cmd), 3)))
    s0[:, SPEED] = 0.1
    s1 = unicycle_step(s0, command, lim, dt).state
    assert np.all(np.abs(s1[:, SPEED]) <= lim.max_speed + 1e-12)
    assert np.all(np.abs(s1[:, SPEED] - s0[:, SPEED]) <= lim.max_accel * dt + 1e-12)
    assert np.all(np.abs(s1[:, TURN_RATE]) <= lim.max_turn_accel * dt + 1e-12)
    assert np.all((s1[:, HEADING] >= -math.pi) & (s1[:, HEADING] < math.pi))


def test_per_robot_limits_broadcast():
    lim = UnicycleLimits.stack([UnicycleLimits(max_speed=0.1), UnicycleLimits(max_speed=0.3)])
    s = drive(initial_state(np.zeros((2, 3))), np.array([[1.0, 0.0], [1.0, 0.0]]), lim, 0.1, 20)
    assert s[:, SPEED].tolist() == pytest.approx([0.1, 0.3])


def test_halted_robots_stop_at_once_and_do_not_move():
    s = initial_state([[1.0, 2.0, 0.5], [0.0, 0.0, 0.0]])
    s[:, SPEED] = 0.2
    s[:, TURN_RATE] = 1.0
    step = unicycle_step(
        s, np.array([[0.2, 1.0], [0.2, 1.0]]), UnicycleLimits(), 0.1, halt=np.array([True, False])
    )
    assert step.state[0].tolist() == [1.0, 2.0, 0.5, 0.0, 0.0]
    assert step.distance[0] == 0.0 and step.turned[0] == 0.0
    assert step.distance[1] > 0


@given(st.floats(-50, 50))
def test_wrap_angle_range_and_equivalence(a):
    w = wrap_angle(a)
    assert -math.pi <= w < math.pi
    assert math.cos(w) == pytest.approx(math.cos(a), abs=1e-9)
    assert math.sin(w) == pytest.approx(math.sin(a), abs=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (
            {"max_speed": 0.0},
            ValueError,
            r"UnicycleLimits.max_speed must be > 0 and finite, got 0.0",
        ),
        ({"max_speed": math.inf}, ValueError, r"max_speed must be > 0 and finite"),
        ({"max_turn_rate": -1.0}, ValueError, r"max_turn_rate must be > 0 and finite, got -1.0"),
        ({"max_accel": -0.5}, ValueError, r"max_accel must be > 0, got -0.5"),
        ({"max_turn_accel": math.nan}, ValueError, r"max_turn_accel must be > 0"),
        ({"max_speed": "fast"}, TypeError, r"max_speed must be a number, got 'fast'"),
        ({"max_speed": True}, TypeError, r"max_speed must be a number, got True"),
        (
            {"max_speed": np.array([0.1, -0.1])},
            ValueError,
            r"max_speed must be > 0 and finite, got -0.1",
        ),
    ],
)
def test_limits_validation(kwargs, error, match):
    with pytest.raises(error, match=match):
        UnicycleLimits(**kwargs)


def test_pan_rate_validation():
    # the pan rate moved from UnicycleLimits to the camera's own spec
    with pytest.raises(ValueError, match=r"PanCamera.max_pan_rate must be > 0, got 0.0"):
        PanCamera(max_pan_rate=0.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_pan_rate'"):
        UnicycleLimits(max_pan_rate=1.0)


def test_stack_needs_robots():
    with pytest.raises(ValueError, match="at least one"):
        UnicycleLimits.stack([])


def test_initial_state_validates_shape():
    with pytest.raises(ValueError, match=r"poses must have shape \(N, 3\)"):
        initial_state([[0.0, 1.0]])
    assert initial_state([[0, 0, 4.0]])[0, HEADING] == pytest.approx(4.0 - 2 * math.pi)
