"""Kanayama tracking and the polar regulator: hand-computed commands, lag, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.controllers import PointController, PursuitController, TrackingController
from frontview.dynamics import UnicycleLimits, initial_state, unicycle_step

LIM = UnicycleLimits()


def test_kanayama_command_by_hand():
    # robot at the origin facing +x; goal 0.1 m ahead and 0.05 m to the left, moving
    # along +x at 0.1 m/s: e_x = 0.1, e_y = 0.05, e_theta = 0, v_r = 0.1 (>= blend_speed),
    # v = v_r cos 0 + k_x e_x = 0.1 + 1.5 * 0.1 = 0.25
    # w = v_r (k_y e_y + k_theta sin 0) = 0.1 * 100 * 0.05 = 0.5
    out = TrackingController().command(
        initial_state([[0, 0, 0]]), np.array([[0.1, 0.05]]), np.array([[0.1, 0.0]]), LIM
    )
    assert out[0] == pytest.approx([0.25, 0.5])


def test_regulator_command_by_hand():
    # goal at (1, 1) from the origin facing +x: rho = sqrt 2, alpha = pi/4;
    # v = k_rho rho cos alpha = 1.0, saturated at 0.25 (scale s = 0.25);
    # w = k_alpha alpha + s k_rho sin alpha cos alpha = pi + 0.25 * 0.5
    out = PointController().command(
        initial_state([[0, 0, 0]]), np.array([[1.0, 1.0]]), np.zeros((1, 2)), LIM
    )
    assert out[0] == pytest.approx([0.25, math.pi + 0.125])


def test_regulator_backs_up_to_a_goal_behind():
    # goal 0.1 m straight behind: alpha = pi -> alpha mod pi = 0, cos alpha = -1:
    # v = -k_rho * 0.1 = -0.1, no turn; without reverse: v = 0 and turn towards it
    state = initial_state([[0, 0, 0]])
    back = np.array([[-0.1, 0.0]])
    assert PointController().command(state, back, np.zeros((1, 2)), LIM)[0] == pytest.approx(
        [-0.1, 0.0], abs=1e-12
    )
    forward_only = PointController(reverse=False).command(state, back, np.zeros((1, 2)), LIM)
    assert forward_only[0, 0] == 0.0
    assert abs(forward_only[0, 1]) == pytest.approx(4.0 * math.pi)


def test_blend_between_regulator_and_kanayama():
    # goal speed 0.01 = half of blend_speed 0.02: the mean of the two laws
    ctrl = TrackingController()
    state = initial_state([[0, 0, 0]])
    goal = np.array([[0.1, 0.05]])
    vel = np.array([[0.01, 0.0]])
    mixed = ctrl.command(state, goal, vel, LIM)[0]
    reg = PointController().command(state, goal, vel, LIM)[0]
    # Kanayama alone at v_r = 0.01: v = 0.01 + 0.15, w = 0.01 * 100 * 0.05
    kan = np.array([0.16, 0.05])
    assert mixed == pytest.approx(0.5 * reg + 0.5 * kan)


def _track(ctrl, speed, seconds=40.0, dt=0.02):
    """Follow a goal moving along +x from (0, 0) at ``speed``; the final along-track lag."""
    lim = UnicycleLimits()
    state = initial_state([[0.0, -0.1, 0.0]])
    vel = np.array([[speed, 0.0]])
    n = int(seconds / dt)
    for i in range(n):
        goal = np.array([[speed * i * dt, 0.0]])
        state = unicycle_step(state, ctrl.command(state, goal, vel, lim), lim, dt).state
    return speed * n * dt - state[0, 0], state[0, 1]


def test_kanayama_follows_a_moving_goal_without_lag():
    lag, lateral = _track(TrackingController(), 0.1)
    assert abs(lag) < 1e-3 and abs(lateral) < 1e-3


@pytest.mark.parametrize("k_rho", [1.0, 2.0])
def test_position_control_lags_by_speed_over_gain(k_rho):
    # a type-1 loop on a ramp: d(lag)/dt = u - k_rho * lag settles at lag = u / k_rho
    # (0.1 m at k_rho = 1, 0.05 m at k_rho = 2), far below the speed limit
    u, dt = 0.1, 0.02
    lag, lateral = _track(PointController(k_rho=k_rho), u, dt=dt)
    assert lag == pytest.approx(u / k_rho, rel=0.02)
    assert abs(lateral) < 1e-3
    no_ff, _ = _track(TrackingController(k_rho=k_rho, feedforward=0.0), u, dt=dt)
    assert no_ff == pytest.approx(lag, rel=1e-9)


@given(
    x=st.floats(-1, 1),
    y=st.floats(-1, 1),
    h=st.floats(-3, 3),
    gx=st.floats(-1, 1),
    gy=st.floats(-1, 1),
    ux=st.floats(-0.2, 0.2),
    uy=st.floats(-0.2, 0.2),
)
def test_no_reverse_means_no_negative_speed(x, y, h, gx, gy, ux, uy):
    for ctrl in (TrackingController(reverse=False), PointController(reverse=False)):
        out = ctrl.command(
            initial_state([[x, y, h]]), np.array([[gx, gy]]), np.array([[ux, uy]]), LIM
        )
        assert out[0, 0] >= 0.0
        assert np.all(np.isfinite(out))


@pytest.mark.parametrize(
    ("cls", "kwargs", "error", "match"),
    [
        (
            TrackingController,
            {"k_x": 0.0},
            ValueError,
            r"TrackingController.k_x must be > 0, got 0.0",
        ),
        (TrackingController, {"k_y": -1.0}, ValueError, r"TrackingController.k_y must be > 0"),
        (
            TrackingController,
            {"k_theta": -1.0},
            ValueError,
            r"TrackingController.k_theta must be > 0",
        ),
        (TrackingController, {"k_rho": 0}, ValueError, r"TrackingController.k_rho must be > 0"),
        (
            TrackingController,
            {"k_alpha": -2.0},
            ValueError,
            r"TrackingController.k_alpha must be > 0",
        ),
        (TrackingController, {"blend_speed": 0.0}, ValueError, r"blend_speed must be > 0"),
        (TrackingController, {"arrive_radius": 0.0}, ValueError, r"arrive_radius must be > 0"),
        (TrackingController, {"feedforward": -0.1}, ValueError, r"feedforward must be >= 0"),
        (
            TrackingController,
            {"feedforward": 1.5},
            ValueError,
            r"feedforward must be in \[0, 1\], got 1.5",
        ),
        (TrackingController, {"reverse": "yes"}, TypeError, r"reverse must be a bool, got 'yes'"),
        (TrackingController, {"k_x": "1"}, TypeError, r"k_x must be a number"),
        (PointController, {"k_rho": -1.0}, ValueError, r"PointController.k_rho must be > 0"),
        (PointController, {"k_alpha": 0.0}, ValueError, r"PointController.k_alpha must be > 0"),
        (PointController, {"arrive_radius": -1.0}, ValueError, r"arrive_radius must be > 0"),
        (PointController, {"reverse": 1}, TypeError, r"PointController.reverse must be a bool"),
        (PursuitController, {"k_p": 0.0}, ValueError, r"PursuitController.k_p must be > 0"),
        (PursuitController, {"k_alpha": -1.0}, ValueError, r"PursuitController.k_alpha must be"),
        (PursuitController, {"w_min": 0.0}, ValueError, r"PursuitController.w_min must be > 0"),
        (PursuitController, {"feedforward": 1.5}, ValueError, r"feedforward must be in \[0, 1\]"),
        (PursuitController, {"feedforward": -0.5}, ValueError, r"feedforward must be >= 0"),
        (PursuitController, {"reverse": "no"}, TypeError, r"PursuitController.reverse must be"),
    ],
)
def test_controller_validation(cls, kwargs, error, match):
    with pytest.raises(error, match=match):
        cls(**kwargs)


def test_pursuit_command_by_hand():
    ctrl = PursuitController(k_p=2.0, k_alpha=6.0)
    lim = UnicycleLimits()
    # heading +x; goal 0.05 m ahead moving +y at 0.1: w = (0.1, 0.1), |w| = 0.141 < 0.25,
    # v = w . (1, 0) = 0.1, alpha = 45 deg, omega = 6 * pi / 4
    out = ctrl.command(initial_state([[0.0, 0.0, 0.0]]), np.array([[0.05, 0.0]]),
                       np.array([[0.0, 0.1]]), lim)
    assert out[0] == pytest.approx([0.1, 6.0 * math.pi / 4])
    # goal 0.1 m behind, still: back up along the axis (alpha = pi folds to 0), no turn
    back = ctrl.command(initial_state([[0.0, 0.0, 0.0]]), np.array([[-0.1, 0.0]]),
                        np.zeros((1, 2)), lim)
    assert back[0] == pytest.approx([-0.2, 0.0])
    # without reverse: no speed, turn round (alpha = pi)
    fwd = PursuitController(reverse=False).command(
        initial_state([[0.0, 0.0, 0.0]]), np.array([[-0.1, 0.0]]), np.zeros((1, 2)), lim)
    assert fwd[0] == pytest.approx([0.0, 6.0 * math.pi])
    # far goal: w saturates at the top speed; a small w (< w_min) fades the turn
    far = ctrl.command(initial_state([[0.0, 0.0, 0.0]]), np.array([[3.0, 4.0]]),
                       np.zeros((1, 2)), lim)
    assert far[0, 0] == pytest.approx(0.25 * 0.6)
    near = ctrl.command(initial_state([[0.0, 0.0, 0.0]]), np.array([[0.0, 0.002]]),
                        np.zeros((1, 2)), lim)
    assert near[0] == pytest.approx([0.0, 6.0 * (math.pi / 2) * 0.4])


def test_pursuit_follows_a_moving_goal_without_lag():
    lag, lateral = _track(PursuitController(), 0.1)
    assert abs(lag) < 1e-3 and abs(lateral) < 1e-3


def test_pursuit_catches_a_sideways_jump_faster_than_kanayama():
    # a goal moving along +x at 0.05 m/s jumps 0.15 m sideways (what a turning target does to
    # its frontal goal); time until the robot is within 2 cm of it again
    def catch(ctrl, dt=0.02):
        lim = UnicycleLimits()
        state = initial_state([[0.0, 0.0, 0.0]])
        vel = np.array([[0.05, 0.0]])
        for i in range(1, 1000):
            goal = np.array([[0.05 * i * dt, 0.15]])
            state = unicycle_step(state, ctrl.command(state, goal, vel, lim), lim, dt).state
            if np.hypot(*(state[0, :2] - goal[0])) < 0.02:
                return i * dt
        return math.inf

    fast, slow = catch(PursuitController()), catch(TrackingController())
    assert fast < 2.0 and fast < 0.5 * slow


@given(
    x=st.floats(-1, 1), y=st.floats(-1, 1), h=st.floats(-3, 3), gx=st.floats(-1, 1),
    gy=st.floats(-1, 1), ux=st.floats(-0.2, 0.2), uy=st.floats(-0.2, 0.2),
    reverse=st.booleans(),
)
def test_pursuit_never_drives_against_its_desired_velocity(x, y, h, gx, gy, ux, uy, reverse):
    ctrl = PursuitController(reverse=reverse)
    out = ctrl.command(initial_state([[x, y, h]]), np.array([[gx, gy]]), np.array([[ux, uy]]),
                       LIM)
    w = np.array([ux + 2.0 * (gx - x), uy + 2.0 * (gy - y)])
    along = w @ [math.cos(h), math.sin(h)]
    assert np.all(np.isfinite(out))
    assert out[0, 0] * along >= -1e-12 and abs(out[0, 0]) <= LIM.max_speed + 1e-12
    if not reverse:
        assert out[0, 0] >= 0.0
