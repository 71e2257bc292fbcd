"""``"disc"``: a holonomic disc robot that moves at the commanded planar velocity.

The command is a velocity ``(vx, vy)``, clipped to ``max_speed`` and followed
at once and exactly (``p += v dt``): the motion a navigator's step-safety
guarantee is proved for. The body's heading, which only the drawing and the
battery see (the camera pans on its own), turns towards the direction of
travel at ``max_turn_rate``; the acceleration limits do not apply. Towards a
goal it drives straight at full speed and lands on it within a step, plus the
goal's own velocity.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import FloatArray
from ..controllers.base import Controller
from ..dynamics.unicycle import HEADING, SPEED, TURN_RATE
from .base import BodyStep, RobotBody
from .registry import register_body

__all__ = ["DiscBody"]

_TWO_PI = 2.0 * math.pi
_MOVING = 1e-9  # m/s below which the heading stays put
_SPEED_RTOL = 1e-9  # a navigator's velocity at the limit is not rescaled by rounding


@register_body
class DiscBody(RobotBody):
    """A holonomic disc: uses ``max_speed`` and ``max_turn_rate`` of its limits.

    Examples
    --------
    >>> body = DiscBody()
    >>> s = body.initial_state([[0.0, 0.0, 0.0]])
    >>> body.step(s, np.array([[0.0, 0.1]]), 0.5).state.round(4)
    array([[0.    , 0.05  , 1.5708, 0.1   , 3.1416]])
    """

    name = "disc"
    exact_velocity = True

    def to_goals(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        controller: Controller, dt: float,
    ) -> FloatArray:
        """Straight at the goal, landing on it within a step, plus the goal's velocity."""
        has = ~np.isnan(goals[:, 0])
        d = np.where(has[:, None], goals - state[:, :2], 0.0)
        dist = np.hypot(d[:, 0], d[:, 1])
        vmax = np.broadcast_to(np.asarray(self.limits.max_speed, dtype=float), dist.shape)
        v = d * (np.minimum(vmax, dist / dt) / np.maximum(dist, 1e-300))[:, None]
        v += np.where(has[:, None], goal_velocities, 0.0)
        return self._clip(v)

    def to_velocity(self, state: FloatArray, velocity: FloatArray, dt: float) -> FloatArray:
        """The reference itself (clipped to ``max_speed`` in :meth:`step`)."""
        return velocity

    def _clip(self, v: FloatArray) -> FloatArray:
        speed = np.hypot(v[:, 0], v[:, 1])
        vmax = np.asarray(self.limits.max_speed, dtype=float)
        over = speed > vmax * (1.0 + _SPEED_RTOL)
        if not np.any(over):
            return v
        return v * np.where(over, vmax / np.maximum(speed, 1e-300), 1.0)[:, None]

    def step(
        self, state: FloatArray, command: FloatArray, dt: float, *,
        halt: np.ndarray | None = None,
    ) -> BodyStep:
        """Move by ``v dt``; turn the heading towards the motion."""
        v = self._clip(command)
        if halt is not None:
            v = np.where(halt[:, None], 0.0, v)
        p = state[:, :2]
        out = state.copy()
        out[:, :2] = p + v * dt
        speed = np.hypot(v[:, 0], v[:, 1])
        heading = state[:, HEADING]
        want = np.arctan2(v[:, 1], v[:, 0])
        delta = np.remainder(want - heading + math.pi, _TWO_PI) - math.pi
        limit = np.asarray(self.limits.max_turn_rate, dtype=float) * dt
        turn = np.where(speed > _MOVING, np.clip(delta, -limit, limit), 0.0)
        out[:, HEADING] = np.remainder(heading + turn + math.pi, _TWO_PI) - math.pi
        out[:, SPEED] = speed
        out[:, TURN_RATE] = turn / dt
        return BodyStep(out, speed * dt, np.abs(turn))
