"""The controller interface: body velocity commands that drive robots to (moving) goals."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import ClassVar

from .._validate import FloatArray
from ..dynamics.unicycle import UnicycleLimits

__all__ = ["Controller"]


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

    @abstractmethod
    def command(
        self,
        state: FloatArray,
        goals: FloatArray,
        goal_velocities: FloatArray,
        limits: UnicycleLimits,
    ) -> FloatArray:
        """Desired ``(v, omega)`` for every robot.

        Parameters
        ----------
        state : ndarray, shape (M, 5)
            Body states ``x, y, heading, v, omega`` (:mod:`frontview.dynamics`).
        goals : ndarray, shape (M, 2)
            Goal positions; a NaN row means "no goal" and must give ``(0, 0)``.
        goal_velocities : ndarray, shape (M, 2)
            The goals' velocities, m/s (zeros for still goals).
        limits : UnicycleLimits
            The robots' limits, so a law can account for saturation.

        Returns
        -------
        ndarray, shape (M, 2)
            Finite commands; :func:`frontview.dynamics.unicycle_step` clips them.
        """
