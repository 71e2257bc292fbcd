"""A team of robots whose bodies may differ: one state array, one body per group of rows.

:class:`Team` groups the robots by body kind and dispatches each call to the
bodies, so the simulation never names a concrete body. With one kind (the
usual case) it hands the whole arrays to that body, unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..bodies import BODIES, BodyStep, RobotBody
from ..controllers.base import Controller
from ..dynamics.unicycle import UnicycleLimits

__all__ = ["Team"]


class Team:
    """The robots' bodies, grouped by kind.

    Parameters
    ----------
    kinds : sequence of str
        The registered body of each robot (:data:`frontview.bodies.BODIES`).
    limits : UnicycleLimits
        The team's limits, stacked (one entry per robot) or shared.

    Examples
    --------
    >>> team = Team(["unicycle", "disc"], UnicycleLimits())
    >>> team
    Team(unicycle: [0], disc: [1])
    >>> team.exact_velocity.tolist()
    [False, True]
    """

    def __init__(self, kinds: Sequence[str], limits: UnicycleLimits) -> None:
        self.kinds = tuple(kinds)
        self.limits = limits
        m = len(self.kinds)
        names = list(dict.fromkeys(self.kinds))
        self.groups: list[tuple[RobotBody, np.ndarray | None]] = []
        for name in names:
            cls = BODIES.lookup(name)
            if len(names) == 1:
                self.groups.append((cls(limits), None))
            else:
                picked = np.flatnonzero(np.array(self.kinds) == name)
                self.groups.append((cls(limits.take(picked)), picked))
        self.unicycle = np.array(self.kinds) == "unicycle"  # the robots give_way steers
        self.exact_velocity = np.zeros(m, dtype=bool)
        for body, rows in self.groups:
            self.exact_velocity[slice(None) if rows is None else rows] = body.exact_velocity

    def __repr__(self) -> str:
        parts = []
        for body, rows in self.groups:
            shown = "all" if rows is None else rows.tolist()
            parts.append(f"{body.name}: {shown}")
        return f"Team({', '.join(parts)})"

    def _each(self, fn: Any, *arrays: FloatArray) -> FloatArray:
        if len(self.groups) == 1:
            return np.asarray(fn(self.groups[0][0], *arrays))
        out = np.zeros((arrays[0].shape[0], 2))
        for body, rows in self.groups:
            out[rows] = fn(body, *(a[rows] for a in arrays))
        return out

    def initial_state(self, poses: FloatArray) -> FloatArray:
        """Rows at rest for the start poses ``(M, 3)``."""
        return self.groups[0][0].initial_state(poses)

    def to_goals(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        controller: Controller, dt: float,
    ) -> FloatArray:
        """Each body's command towards its goal (:meth:`RobotBody.to_goals`)."""
        return self._each(lambda b, s, g, u: b.to_goals(s, g, u, controller, dt),
                          state, goals, goal_velocities)

    def to_velocity(self, state: FloatArray, velocity: FloatArray, dt: float) -> FloatArray:
        """Each body's command that tracks a planar velocity (:meth:`RobotBody.to_velocity`)."""
        return self._each(lambda b, s, v: b.to_velocity(s, v, dt), state, velocity)

    def step(
        self, state: FloatArray, command: FloatArray, dt: float, halt: np.ndarray
    ) -> BodyStep:
        """Move every body one step (:meth:`RobotBody.step`)."""
        if len(self.groups) == 1:
            return self.groups[0][0].step(state, command, dt, halt=halt)
        out = state.copy()
        moved, turned = np.zeros(len(state)), np.zeros(len(state))
        for body, rows in self.groups:
            part = body.step(state[rows], command[rows], dt, halt=halt[rows])
            out[rows], moved[rows], turned[rows] = part
        return BodyStep(out, moved, turned)
