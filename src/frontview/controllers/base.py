"""The controller interface: body velocity commands that drive robots to (moving) goals."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import ClassVar

import numpy as np

from .._validate import FloatArray
from ..dynamics.unicycle import SUBSET_MIN, UnicycleLimits

__all__ = ["Controller", "only_with_goals"]

Law = Callable[[FloatArray, FloatArray, FloatArray, UnicycleLimits], FloatArray]


class Controller(ABC):
    """A feedback law ``(state, goal, goal velocity) -> (v, omega)``, vectorised over robots.

    Implementations are frozen dataclasses of gains (validated in
    ``__post_init__``) registered with
    :func:`frontview.controllers.register_controller` under :attr:`name`, the
    ``controller.kind`` of scenario files. :meth:`command` is pure: the
    simulator owns the state.
    """

    #: registry key, used as ``controller.kind`` in scenario files
    name: ClassVar[str] = ""
    #: fields given in degrees (``<field>_deg``) in scenario files
    ANGLES: ClassVar[tuple[str, ...]] = ()

    def command(
        self,
        state: FloatArray,
        goals: FloatArray,
        goal_velocities: FloatArray,
        limits: UnicycleLimits,
    ) -> FloatArray:
        """Desired ``(v, omega)`` for every robot.

        Robots without a goal get ``(0, 0)``; the others get :meth:`_law`
        (through :func:`only_with_goals`, which skips idle robots in large teams).

        Parameters
        ----------
        state : ndarray, shape (M, 5)
            Body states ``x, y, heading, v, omega`` (:mod:`frontview.dynamics`).
        goals : ndarray, shape (M, 2)
            Goal positions; a NaN row means "no goal" and gives ``(0, 0)``.
        goal_velocities : ndarray, shape (M, 2)
            The goals' velocities, m/s (zeros for still goals).
        limits : UnicycleLimits
            The robots' limits, so a law can account for saturation.

        Returns
        -------
        ndarray, shape (M, 2)
            Finite commands; :func:`frontview.dynamics.unicycle_step` clips them.
        """
        return only_with_goals(self._law, state, goals, goal_velocities, limits)

    @abstractmethod
    def _law(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        limits: UnicycleLimits,
    ) -> FloatArray:
        """The command of robots that all have a goal (arguments as for :meth:`command`).

        A robot whose goal is its own position and still must get exactly ``(0, 0)``.
        """


def only_with_goals(
    law: Law, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
    limits: UnicycleLimits,
) -> FloatArray:
    """Run ``law`` on the robots that have a goal; the others get ``(0, 0)``.

    Released robots (NaN goals) are most of a large team, and a law's
    transcendental functions cost about 20 ns per robot each: skipping them is
    most of a simulation step's time at M = 1000. In small teams, or when most
    robots are busy, the law runs once over all (see
    :data:`~frontview.dynamics.unicycle.SUBSET_MIN`); the numbers are the same.

    Parameters
    ----------
    law : callable
        ``law(state, goals, goal_velocities, limits) -> (n, 2)`` for rows that
        all have a goal (same arguments as :meth:`Controller.command`); a robot
        whose goal is its own position and still must get exactly ``(0, 0)``.
    state, goals, goal_velocities, limits
        As for :meth:`Controller.command`.

    Returns
    -------
    ndarray, shape (M, 2)

    Examples
    --------
    >>> from frontview.dynamics import initial_state
    >>> half = lambda s, g, u, lim: (g - s[:, :2]) / 2
    >>> only_with_goals(half, initial_state([[0, 0, 0], [1, 1, 0]]),
    ...                 np.array([[2.0, 0.0], [np.nan, np.nan]]), np.zeros((2, 2)),
    ...                 UnicycleLimits())
    array([[1., 0.],
           [0., 0.]])
    """
    has = ~np.isnan(goals[:, 0])
    m = state.shape[0]
    rows = np.flatnonzero(has)
    if rows.size == m:
        return law(state, goals, goal_velocities, limits)
    if m < SUBSET_MIN or 4 * rows.size > 3 * m:
        # one pass over all: a robot without a goal is given its own position as goal
        # and a still goal, for which the laws return exactly (0, 0)
        return law(state, np.where(has[:, None], goals, state[:, :2]),
                   np.where(has[:, None], goal_velocities, 0.0), limits)
    out = np.zeros((m, 2))
    if rows.size:
        out[rows] = law(state[rows], goals[rows], goal_velocities[rows], limits.take(rows))
    return out
