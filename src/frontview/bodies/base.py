"""The robot-body protocol: what the simulation needs from a robot's kinematics.

A body turns velocity commands into motion, within its limits. Every body
keeps one row ``(x, y, heading, v, omega)`` per robot (the layout of
:mod:`frontview.dynamics.unicycle`), so one state array serves a mixed team;
what a *command* means is the body's own: ``(v, omega)`` for a unicycle,
a planar velocity ``(vx, vy)`` for a holonomic disc.

A body answers three questions, all vectorised over its robots:

* :meth:`RobotBody.to_goals`: the command that drives towards goal points (the
  open plane), using the team's tracking :class:`~frontview.controllers.Controller`
  if the body needs one;
* :meth:`RobotBody.to_velocity`: the command that tracks a planar velocity
  reference (a navigator's, in a world);
* :meth:`RobotBody.step`: the motion of one step ``dt`` under a command, with
  robots that ``halt`` at once (an empty battery, an emergency stop).

Bodies are registered by name in :data:`frontview.bodies.BODIES` (the
``body`` key of scenario files); :func:`frontview.testing.check_body` checks
a new one.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, ClassVar, NamedTuple

import numpy as np

from .._validate import FloatArray
from ..controllers.base import Controller
from ..dynamics.unicycle import UnicycleLimits, initial_state

__all__ = ["BodyStep", "RobotBody"]


class BodyStep(NamedTuple):
    """Result of :meth:`RobotBody.step`.

    Attributes
    ----------
    state : ndarray, shape (n, 5)
        New rows ``x, y, heading, v, omega``.
    distance : ndarray, shape (n,)
        Path length covered in the step, m (for the battery).
    turned : ndarray, shape (n,)
        Absolute heading change in the step, rad (for the battery).
    """

    state: FloatArray
    distance: FloatArray
    turned: FloatArray


class RobotBody(ABC):
    """Kinematics of a group of robots with their (stacked) limits.

    Parameters
    ----------
    limits : UnicycleLimits
        Speed, turn-rate and acceleration limits, scalars or one entry per
        robot of the group (:meth:`UnicycleLimits.stack`). A body uses the
        fields that apply to it and says which.
    """

    #: registry key, the ``body`` of scenario files
    name: ClassVar[str] = ""
    #: whether :meth:`step` of a :meth:`to_velocity` command moves by exactly
    #: ``v dt`` in a straight line (then a navigator's safety guarantee holds as
    #: it is; otherwise the simulation checks the actual motion)
    exact_velocity: ClassVar[bool] = False

    def __init__(self, limits: UnicycleLimits | None = None) -> None:
        self.limits = UnicycleLimits() if limits is None else limits

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"

    @property
    def max_speed(self) -> Any:
        """Largest speed, m/s (a float or one per robot)."""
        return self.limits.max_speed

    def initial_state(self, poses: Any) -> FloatArray:
        """Rows at rest for poses ``(n, 3)``."""
        return initial_state(poses)

    @abstractmethod
    def to_goals(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        controller: Controller, dt: float,
    ) -> FloatArray:
        """Commands ``(n, 2)`` towards ``goals`` ``(n, 2)`` (NaN rows: stop) moving at
        ``goal_velocities``."""

    @abstractmethod
    def to_velocity(self, state: FloatArray, velocity: FloatArray, dt: float) -> FloatArray:
        """Commands ``(n, 2)`` that track the planar velocity reference ``(n, 2)``."""

    @abstractmethod
    def step(
        self, state: FloatArray, command: FloatArray, dt: float, *,
        halt: np.ndarray | None = None,
    ) -> BodyStep:
        """Advance the rows by ``dt`` under ``command``; ``halt`` rows stop at once."""

    def take(self, rows: np.ndarray) -> RobotBody:
        """The same body for the robots ``rows`` only."""
        return type(self)(self.limits.take(rows))
