"""Regulation to a still point: the polar-coordinates law, and the ``go_to_point`` controller.

With ``rho`` the distance to the goal and ``alpha`` the goal's bearing relative
to the heading, the law (Aicardi, Casalino, Bicchi and Balestrino, IEEE RAM
1995; without the final-heading term, since the camera pans and the body's
heading at the goal does not matter)

    ``v = k_rho * rho * cos(alpha)``,
    ``omega = k_alpha * alpha + k_rho * sin(alpha) * cos(alpha)``

gives ``d(alpha)/dt = -k_alpha * alpha`` and ``d(rho)/dt = -k_rho * rho * cos(alpha)^2``,
so ``V = (rho^2 + alpha^2) / 2`` has ``dV/dt = -k_rho rho^2 cos^2(alpha) - k_alpha alpha^2 <= 0``:
every start converges. Two practical changes keep that property:

* when ``v`` saturates at ``max_speed`` by a factor ``s``, the ``sin cos`` term
  is scaled by ``s`` too, which keeps ``d(alpha)/dt = -k_alpha alpha`` exact;
* with ``reverse`` the robot may back up: ``alpha`` is taken modulo ``pi`` (so
  a goal behind is reached backwards without turning round) while ``cos`` keeps
  its sign; the same Lyapunov argument holds with ``alpha`` in ``[-pi/2, pi/2)``.

Within ``arrive_radius`` the command is 0, so a robot parked on its goal does
not dither on numerical noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray, positive
from ..dynamics.unicycle import HEADING, UnicycleLimits, modulo
from ..errors import ParameterTypeError
from .base import Controller
from .registry import register_controller

__all__ = ["PointController", "regulate"]

_TWO_PI = 2.0 * math.pi


def regulate(
    state: FloatArray,
    dx: FloatArray,
    dy: FloatArray,
    max_speed: Any,
    *,
    k_rho: float,
    k_alpha: float,
    reverse: bool,
    arrive_radius: float,
) -> tuple[FloatArray, FloatArray]:
    """The polar regulation law for goal offsets ``(dx, dy)`` (goal minus robot), vectorised.

    Returns
    -------
    v, omega : ndarray, shape (M,)
    """
    heading = state[:, HEADING]
    rho = np.hypot(dx, dy)
    alpha = modulo(np.arctan2(dy, dx) - heading + math.pi, _TWO_PI) - math.pi
    cos_a = np.cos(alpha)
    if reverse:
        alpha_b = modulo(alpha + 0.5 * math.pi, math.pi) - 0.5 * math.pi
    else:
        alpha_b = alpha
        cos_a = np.maximum(cos_a, 0.0)
    v = k_rho * rho * cos_a
    # saturation by the factor s = vmax / |v| (when < 1), applied to both terms
    scale = max_speed / np.maximum(np.abs(v), max_speed)
    v = v * scale
    omega = k_alpha * alpha_b + (k_rho * scale) * cos_a * np.sin(alpha)
    far = rho > arrive_radius
    return np.where(far, v, 0.0), np.where(far, omega, 0.0)


@register_controller
@dataclass(frozen=True, kw_only=True)
class PointController(Controller):
    """Drive to the goal's current position, ignoring its motion: a pure position controller.

    This is the polar regulation law of the module docstring applied to moving
    goals as if each instant's goal were still. On a goal moving at speed
    ``u`` it lags by about ``u / k_rho`` (a type-1 loop following a ramp): the
    behaviour the paper reports of the Millibots' position controller.

    Parameters
    ----------
    k_rho : float
        Distance gain, 1/s; default 1.0.
    k_alpha : float
        Bearing gain, 1/s; default 4.0 (faster than ``k_rho``: turn, then drive).
    reverse : bool
        Whether the robot may back up to a goal behind it; default True.
    arrive_radius : float
        Distance within which the robot stops, m; default 0.002.

    Examples
    --------
    A goal 1 m straight ahead: full speed (clipped at 0.25 m/s), no turn.

    >>> from frontview.dynamics import UnicycleLimits, initial_state
    >>> ctrl = PointController()
    >>> ctrl.command(initial_state([[0, 0, 0]]), np.array([[1.0, 0.0]]), np.zeros((1, 2)),
    ...              UnicycleLimits()).round(6)
    array([[0.25, 0.  ]])
    """

    name: ClassVar[str] = "go_to_point"

    k_rho: float = 1.0
    k_alpha: float = 4.0
    reverse: bool = True
    arrive_radius: float = 0.002

    def __post_init__(self) -> None:
        positive("PointController", "k_rho", self.k_rho)
        positive("PointController", "k_alpha", self.k_alpha)
        positive("PointController", "arrive_radius", self.arrive_radius)
        if not isinstance(self.reverse, bool):
            raise ParameterTypeError(
                f"PointController.reverse must be a bool, got {self.reverse!r}"
            )

    def _law(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        limits: UnicycleLimits,
    ) -> FloatArray:
        """The command of robots that all have a goal."""
        v, w = regulate(
            state, goals[:, 0] - state[:, 0], goals[:, 1] - state[:, 1], limits.max_speed,
            k_rho=self.k_rho, k_alpha=self.k_alpha, reverse=self.reverse,
            arrive_radius=self.arrive_radius,
        )
        return np.stack([v, w], axis=1)
