"""Every registered controller: shapes, idle robots, still goals reached from any start."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.controllers import CONTROLLERS, Controller, make_controller, register_controller
from frontview.dynamics import UnicycleLimits, initial_state, unicycle_step

NAMES = sorted(CONTROLLERS)


def test_the_registry_holds_the_documented_controllers():
    assert {"kanayama", "go_to_point"} <= set(NAMES)
    for name, cls in CONTROLLERS.items():
        assert issubclass(cls, Controller) and cls.name == name


@pytest.mark.parametrize("name", NAMES)
def test_shapes_and_idle_rows(name):
    ctrl = make_controller(name)
    state = initial_state([[0, 0, 0], [1, 1, 1], [2, 0, -2]])
    goals = np.array([[1.0, 0.0], [np.nan, np.nan], [0.0, 0.0]])
    out = ctrl.command(state, goals, np.zeros((3, 2)), UnicycleLimits())
    assert out.shape == (3, 2)
    assert np.all(np.isfinite(out))
    assert out[1].tolist() == [0.0, 0.0]  # no goal: no motion


@pytest.mark.parametrize("name", NAMES)
def test_robot_on_its_still_goal_gets_no_command(name):
    ctrl = make_controller(name)
    out = ctrl.command(
        initial_state([[0.3, -0.2, 1.0]]),
        np.array([[0.3, -0.2]]),
        np.zeros((1, 2)),
        UnicycleLimits(),
    )
    assert out.tolist() == [[0.0, 0.0]]


@pytest.mark.parametrize("name", NAMES)
def test_still_goal_is_reached_from_any_start(name):
    # every start of a 9 x 9 grid over [-1.5, 1.5]^2 times 8 headings, driven as one team
    # for 30 s at 0.02 s (the farthest start is 2.1 m away at 0.25 m/s)
    ctrl = make_controller(name)
    lim = UnicycleLimits()
    xs = np.linspace(-1.5, 1.5, 9)
    x, y, h = np.meshgrid(xs, xs, np.linspace(-math.pi, math.pi, 8, endpoint=False))
    state = initial_state(np.column_stack([x.ravel(), y.ravel(), h.ravel()]))
    goals = np.zeros((len(state), 2))
    for _ in range(1500):
        state = unicycle_step(state, ctrl.command(state, goals, goals, lim), lim, 0.02).state
    assert np.hypot(state[:, 0], state[:, 1]).max() < 0.01


@pytest.mark.parametrize("name", NAMES)
@given(x=st.floats(-1, 1), y=st.floats(-1, 1), heading=st.floats(-math.pi, math.pi),
       ux=st.floats(-0.2, 0.2), uy=st.floats(-0.2, 0.2))
def test_commands_are_finite_for_any_moving_goal(name, x, y, heading, ux, uy):
    ctrl = make_controller(name)
    out = ctrl.command(initial_state([[x, y, heading]]), np.zeros((1, 2)),
                       np.array([[ux, uy]]), UnicycleLimits())
    assert out.shape == (1, 2) and np.all(np.isfinite(out))


def test_registry_errors():
    with pytest.raises(
        ValueError, match=r"unknown controller 'go_to_pont'; did you mean 'go_to_point'\?"
    ):
        make_controller("go_to_pont")

    class Nameless(Controller):
        def _law(self, state, goals, goal_velocities, limits):  # pragma: no cover
            return np.zeros((len(state), 2))

    with pytest.raises(ValueError, match="needs a non-empty class attribute 'name'"):
        register_controller(Nameless)

    class Clash(Nameless):
        name = "kanayama"

    with pytest.raises(ValueError, match="'kanayama' is already registered"):
        register_controller(Clash)
