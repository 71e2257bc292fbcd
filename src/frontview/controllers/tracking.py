"""Tracking moving goals: Kanayama's law with feed-forward of the goal's velocity.

Why this law
------------
The paper's robots used the target-tracking controller of Lee et al. (IROS
2000), a Lyapunov design for unicycles following a moving point. Kanayama,
Kimura, Miyazaki and Noguchi (ICRA 1990, "A stable tracking control method for
an autonomous mobile robot") is the classic law of that family, with a proof
that holds for any initial error, few gains, and a direct physical reading. A
moving goal at ``g`` with velocity ``u`` defines a reference pose ``(g,
theta_r)`` with ``theta_r`` the direction of ``u`` and reference speed ``v_r =
feedforward * |u|``. In the robot's frame the error is ``e_x, e_y`` (goal ahead,
goal to the left) and ``e_theta = theta_r - heading``, and

    ``v = v_r cos(e_theta) + k_x e_x``
    ``omega = omega_r + v_r (k_y e_y + k_theta sin(e_theta))``

with ``omega_r = 0`` (the goal's turning is not known; it acts as a slowly
varying disturbance). With ``V = (e_x^2 + e_y^2) / 2 + (1 - cos e_theta) / k_y``,
``dV/dt = -k_x e_x^2 - v_r k_theta sin^2(e_theta) / k_y <= 0`` for ``v_r > 0``:
the error converges and, unlike a position controller, a goal moving at
constant velocity is followed without a steady lag (the feed-forward carries
the robot at the goal's speed). Linearised, the lateral error is a
second-order system with natural frequency ``v_r sqrt(k_y)`` and damping
``k_theta / (2 sqrt(k_y))``; the defaults give critical damping.

The still-goal fallback
-----------------------
Kanayama's steering is proportional to ``v_r``: for a still goal it cannot
correct a lateral error, so a robot beside a still goal would never reach it.
Below ``blend_speed`` the command is therefore blended linearly (in goal speed)
with the polar regulation law of :mod:`frontview.controllers.point`, which
converges to still goals from any start; at 0 it is that law alone, at and
above ``blend_speed`` Kanayama's alone. Both ends are proven; the narrow band
between them is checked numerically in the tests.

Setting ``feedforward=0`` removes the goal's velocity and leaves the
regulator: a position controller that lags behind moving goals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .._validate import FloatArray, non_negative, positive
from ..dynamics.unicycle import HEADING, UnicycleLimits
from ..errors import ParameterError, ParameterTypeError
from .base import Controller
from .point import regulate
from .registry import register_controller

__all__ = ["TrackingController"]

_TWO_PI = 2.0 * math.pi


@register_controller
@dataclass(frozen=True, kw_only=True)
class TrackingController(Controller):
    """Kanayama tracking of moving goals with a regulation fallback for still goals.

    See the module docstring for the law, its stability argument and the
    fallback.

    Parameters
    ----------
    k_x : float
        Along-track gain, 1/s; default 1.5.
    k_y : float
        Cross-track gain, 1/m^2; default 100.
    k_theta : float
        Heading gain, 1/m; default 20 (``2 sqrt(k_y)``: critical damping).
    k_rho, k_alpha : float
        Gains of the still-goal regulator, 1/s; defaults 1.0 and 4.0.
    feedforward : float
        Share of the goal's velocity fed forward, in [0, 1]; default 1.
    blend_speed : float
        Goal speed at and above which Kanayama's law acts alone, m/s; default 0.02.
    reverse : bool
        Whether the robot may back up; default True. If False, commanded
        speeds are never negative.
    arrive_radius : float
        Distance within which a robot on a still goal stops, m; default 0.002.

    Examples
    --------
    On a goal moving along +x at 0.1 m/s, a robot sitting on it with the
    right heading gets exactly the feed-forward speed:

    >>> from frontview.dynamics import UnicycleLimits, initial_state
    >>> ctrl = TrackingController()
    >>> ctrl.command(initial_state([[0, 0, 0]]), np.array([[0.0, 0.0]]),
    ...              np.array([[0.1, 0.0]]), UnicycleLimits()).round(6)
    array([[0.1, 0. ]])
    >>> TrackingController(feedforward=2.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: TrackingController.feedforward must be in [0, 1], got 2.0
    """

    name: ClassVar[str] = "kanayama"

    k_x: float = 1.5
    k_y: float = 100.0
    k_theta: float = 20.0
    k_rho: float = 1.0
    k_alpha: float = 4.0
    feedforward: float = 1.0
    blend_speed: float = 0.02
    reverse: bool = True
    arrive_radius: float = 0.002

    def __post_init__(self) -> None:
        for name in ("k_x", "k_y", "k_theta", "k_rho", "k_alpha", "blend_speed", "arrive_radius"):
            positive("TrackingController", name, getattr(self, name))
        non_negative("TrackingController", "feedforward", self.feedforward)
        if self.feedforward > 1:
            raise ParameterError(
                f"TrackingController.feedforward must be in [0, 1], got {self.feedforward!r}"
            )
        if not isinstance(self.reverse, bool):
            raise ParameterTypeError(
                f"TrackingController.reverse must be a bool, got {self.reverse!r}"
            )

    def _law(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        limits: UnicycleLimits,
    ) -> FloatArray:
        """The command of robots that all have a goal."""
        dx = goals[:, 0] - state[:, 0]
        dy = goals[:, 1] - state[:, 1]
        v_reg, w_reg = regulate(
            state, dx, dy, limits.max_speed, k_rho=self.k_rho, k_alpha=self.k_alpha,
            reverse=self.reverse, arrive_radius=self.arrive_radius,
        )
        ux = self.feedforward * goal_velocities[:, 0]
        uy = self.feedforward * goal_velocities[:, 1]
        v_r = np.hypot(ux, uy)
        heading = state[:, HEADING]
        c, s = np.cos(heading), np.sin(heading)
        e_x = c * dx + s * dy
        e_y = c * dy - s * dx
        e_theta = np.arctan2(uy, ux) - heading
        v_k = v_r * np.cos(e_theta) + self.k_x * e_x
        w_k = v_r * (self.k_y * e_y + self.k_theta * np.sin(e_theta))
        weight = np.minimum(v_r / self.blend_speed, 1.0)
        v = weight * v_k + (1.0 - weight) * v_reg
        w = weight * w_k + (1.0 - weight) * w_reg
        if not self.reverse:
            v = np.maximum(v, 0.0)
        return np.stack([v, w], axis=1)


@register_controller
@dataclass(frozen=True, kw_only=True)
class PursuitController(Controller):
    """Velocity-vector pursuit: drive along the goal's velocity plus a pull toward it.

    The desired velocity is ``w = feedforward * u + k_p (g - p)`` (goal ``g``
    moving at ``u``, robot at ``p``), scaled down to the top speed. The robot
    turns its axis onto the line of ``w`` (either way when it may reverse, so
    it never turns more than 90 degrees) and drives at the projection of
    ``w`` on its heading, ``v = w . (cos theta, sin theta)``:

        ``v = |w| cos(alpha)``,  ``omega = k_alpha * alpha_line * min(1, |w| / w_min)``

    with ``alpha`` the angle from the heading to ``w`` and ``alpha_line`` the
    same angle folded into (-pi/2, pi/2] (or ``alpha`` itself without
    reverse). Kanayama's law (:class:`TrackingController`) corrects a lateral
    error only as fast as the goal moves (its steering scales with ``v_r``),
    so a goal that jumps sideways, as a frontal goal does when its target
    turns, is caught slowly; here any error is closed at up to top speed.
    Once aligned (``alpha = 0``), the position error obeys
    ``de/dt = -k_p e`` up to saturation; while turning the projected speed
    still never drives away from ``w`` (``v w . heading >= 0``). The factor
    ``min(1, |w| / w_min)`` stops turning on the spot when nothing is asked.

    Parameters
    ----------
    k_p : float
        Pull toward the goal, 1/s; default 2.
    k_alpha : float
        Turn gain, 1/s; default 6.
    feedforward : float
        Share of the goal's velocity fed forward, in [0, 1]; default 1.
    w_min : float
        Desired speed below which turning fades out, m/s; default 0.01.
    reverse : bool
        Whether the robot may back up; default True.

    Examples
    --------
    A goal 0.1 m to the left of a robot facing +x, still: no forward speed,
    a left turn (the axis turns onto the line to the goal):

    >>> from frontview.dynamics import UnicycleLimits, initial_state
    >>> ctrl = PursuitController()
    >>> ctrl.command(initial_state([[0, 0, 0]]), np.array([[0.0, 0.1]]),
    ...              np.zeros((1, 2)), UnicycleLimits()).round(6)
    array([[0.      , 9.424778]])
    >>> PursuitController(k_p=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: PursuitController.k_p must be > 0, got 0.0
    """

    name: ClassVar[str] = "pursuit"

    k_p: float = 2.0
    k_alpha: float = 6.0
    feedforward: float = 1.0
    w_min: float = 0.01
    reverse: bool = True

    def __post_init__(self) -> None:
        for name in ("k_p", "k_alpha", "w_min"):
            positive("PursuitController", name, getattr(self, name))
        non_negative("PursuitController", "feedforward", self.feedforward)
        if self.feedforward > 1:
            raise ParameterError(
                f"PursuitController.feedforward must be in [0, 1], got {self.feedforward!r}"
            )
        if not isinstance(self.reverse, bool):
            raise ParameterTypeError(
                f"PursuitController.reverse must be a bool, got {self.reverse!r}"
            )

    def _law(
        self, state: FloatArray, goals: FloatArray, goal_velocities: FloatArray,
        limits: UnicycleLimits,
    ) -> FloatArray:
        """The command of robots that all have a goal."""
        wx = self.feedforward * goal_velocities[:, 0] + self.k_p * (goals[:, 0] - state[:, 0])
        wy = self.feedforward * goal_velocities[:, 1] + self.k_p * (goals[:, 1] - state[:, 1])
        w = np.hypot(wx, wy)
        scale = np.asarray(limits.max_speed, dtype=np.float64) / np.maximum(
            w, np.asarray(limits.max_speed, dtype=np.float64))
        wx, wy, w = wx * scale, wy * scale, w * scale
        heading = state[:, HEADING]
        c, s = np.cos(heading), np.sin(heading)
        v = wx * c + wy * s
        alpha = np.arctan2(wy * c - wx * s, v)  # from the heading to w, in (-pi, pi]
        if self.reverse:
            alpha = np.where(alpha > 0.5 * math.pi, alpha - math.pi,
                             np.where(alpha <= -0.5 * math.pi, alpha + math.pi, alpha))
        else:
            v = np.maximum(v, 0.0)
        omega = self.k_alpha * alpha * np.minimum(w / self.w_min, 1.0)
        return np.stack([v, omega], axis=1)
