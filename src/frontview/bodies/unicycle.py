"""``"unicycle"``: a differential-drive robot with speed, turn-rate and acceleration limits.

The default body, and the paper's Millibots. Motion is the exact arc of
:func:`frontview.dynamics.unicycle_step` (the command ``(v, omega)`` clipped
to the limits and ramped at the acceleration limits). Towards goals it is
driven by the team's tracking controller (Kanayama's law by default); it
tracks a navigator's planar velocity reference with the heading law of
:func:`track_velocity`.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import FloatArray
from ..controllers.base import Controller
from ..dynamics.unicycle import HEADING, modulo, unicycle_step
from .base import BodyStep, RobotBody
from .registry import register_body

__all__ = ["HEADING_GAIN", "UnicycleBody", "track_velocity"]

HEADING_GAIN = 4.0
"""rad/s of turn per radian of heading error when tracking a velocity reference."""

_TWO_PI = 2.0 * math.pi


def track_velocity(state: FloatArray, velocity: FloatArray, *, gain: float = HEADING_GAIN
                   ) -> FloatArray:
    """Unicycle commands ``(v, omega)`` that follow planar velocities ``(n, 2)``.

    The body turns towards the reference (``omega = gain * error``) and drives
    at the reference's component along its heading, never backwards: a robot
    facing away from where it should go turns on the spot first.

    Examples
    --------
    >>> track_velocity(np.array([[0.0, 0.0, 0.0, 0.0, 0.0]]), np.array([[0.0, 0.2]])).round(4)
    array([[0.    , 6.2832]])
    >>> track_velocity(np.array([[0.0, 0.0, 0.0, 0.0, 0.0]]), np.array([[0.3, 0.0]]))
    array([[0.3, 0. ]])
    """
    heading = state[:, HEADING]
    want = np.arctan2(velocity[:, 1], velocity[:, 0])
    err = modulo(want - heading + math.pi, _TWO_PI) - math.pi
    speed = np.hypot(velocity[:, 0], velocity[:, 1])
    still = speed == 0.0
    v = np.where(still, 0.0, speed * np.maximum(np.cos(err), 0.0))
    w = np.where(still, 0.0, gain * err)
    return np.stack([v, w], axis=1)


@register_body
class UnicycleBody(RobotBody):
    """A unicycle: all fields of :class:`~frontview.dynamics.UnicycleLimits` apply.

    Examples
    --------
    >>> from frontview.dynamics import UnicycleLimits
    >>> body = UnicycleBody(UnicycleLimits(max_speed=0.2))
    >>> s = body.initial_state([[0.0, 0.0, 0.0]])
    >>> body.step(s, np.array([[0.2, 0.0]]), 0.1).state.round(4)
    array([[0.0025, 0.    , 0.    , 0.05  , 0.    ]])
    """

    name = "unicycle"
    exact_velocity = False

    def to_goals(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        controller: Controller, dt: float,
    ) -> FloatArray:
        """The tracking controller's command (:meth:`Controller.command`)."""
        return controller.command(state, goals, goal_velocities, self.limits)

    def to_velocity(self, state: FloatArray, velocity: FloatArray, dt: float) -> FloatArray:
        """:func:`track_velocity`."""
        return track_velocity(state, velocity)

    def step(
        self, state: FloatArray, command: FloatArray, dt: float, *,
        halt: np.ndarray | None = None,
    ) -> BodyStep:
        """:func:`frontview.dynamics.unicycle_step`."""
        out = unicycle_step(state, command, self.limits, dt, halt=halt)
        return BodyStep(out.state, out.distance, out.turned)
