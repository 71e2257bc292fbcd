"""``"acmommt"``: A-CMOMMT, weighted local force vectors (Parker, Autonomous Robots 2002).

L. E. Parker, "Distributed Algorithms for Multi-Robot Observation of Multiple
Moving Targets", *Autonomous Robots* 12(3):231-255, 2002 (the paper's
reference [2] is its ICRA 1997 precursor). Each robot moves along the sum of
local force vectors: attraction towards the targets it knows of, weighted
down for targets that teammates already observe, and repulsion from nearby
teammates, so the team spreads over the targets. Robots carry 360-degree
sensors: a target is *observed* when it is within the sensing range, and no
sensor-target arrangement (facing) is enforced, which is exactly what the
paper's evaluation function adds.

Force profiles (Parker's piecewise-linear magnitudes; positive attracts):

* robot l to target k at distance d (``d_o1 < d_o2 < d_o3 < d_pt``): from -1
  at d = 0 rising linearly to 0 at ``d_o1`` (too close: pushed back), to 1 at
  ``d_o2``, 1 up to the sensing range ``d_o3``, then falling linearly to 0 at
  the predictive tracking range ``d_pt`` (targets known beyond the sensor
  from teammates' reports), 0 beyond;
* robot l to teammate i (``d_r1 < d_r2``): -1 (repulsion) up to ``d_r1``,
  rising linearly to 0 at ``d_r2``, 0 beyond.

``F_l = sum_k w_lk f(d_lk) u_lk + sum_i g(d_li) u_li`` with ``u`` the unit
vectors from robot l towards target k and teammate i. The weight ``w_lk`` is 1
for a target no teammate observes and ``shared_weight`` (< 1) for one that
another robot already has in its sensing range; Parker derives it from
higher-level reasoning about which targets need attention, and a constant
reduced weight is the simplest rule with that effect. A lone robot settles at
``d_o1`` from its target, in any direction.

Mapping onto this simulator (every ``dT``): each robot's goal is its position
plus ``step`` along ``F_l / |F_l|`` (it holds still when the forces cancel);
the camera of a target is the robot, among those with the target in sensing
range, that evaluates it best (eq. 3) from where it stands; a target no robot
senses is unobserved. Robots without targets keep moving under the forces.

Defaults, scaled to the view model (all in metres): ``d_o1 = d_opt`` (a lone
robot's equilibrium is the paper's optimal distance), ``d_o2 = d_opt + 2
sigma``, ``d_o3 = d_opt + 4.25 sigma`` (beyond it eq. 1 is below 1.2e-4),
``d_pt = 2 d_o3``, ``d_r1 = d_opt``, ``d_r2 = d_o3``, ``shared_weight = 0.5``,
``step = d_opt / 4``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, ClassVar, NamedTuple

import numpy as np

from .._validate import FloatArray
from ..errors import PlanningError
from ..evaluation import ViewSpec, evaluate
from ..scheduling import Plan
from .base import TeamPlan, plan_from_observer, policy_inputs
from .context import PolicyContext
from .registry import register_policy

__all__ = [
    "AcmommtOptions",
    "AcmommtPolicy",
    "ForceProfile",
    "robot_force",
    "target_force",
]


class ForceProfile(NamedTuple):
    """Resolved A-CMOMMT distances (m), weight and step (see the module docstring)."""

    too_close: float
    full_attraction: float
    sensing_range: float
    predictive_range: float
    repulse_full: float
    repulse_zero: float
    shared_weight: float
    step: float


def target_force(distance: Any, profile: ForceProfile) -> FloatArray:
    """Magnitude of a target's pull at ``distance`` (positive attracts).

    Examples
    --------
    With ``d_o1, d_o2, d_o3, d_pt = 1, 2, 3, 5``:

    >>> p = ForceProfile(1.0, 2.0, 3.0, 5.0, 1.0, 2.0, 0.5, 0.1)
    >>> target_force(np.array([0.0, 0.5, 1.0, 1.5, 2.5, 4.0, 6.0]), p)
    array([-1. , -0.5,  0. ,  0.5,  1. ,  0.5,  0. ])
    """
    xp = [0.0, profile.too_close, profile.full_attraction, profile.sensing_range,
          profile.predictive_range]
    return np.interp(distance, xp, [-1.0, 0.0, 1.0, 1.0, 0.0], right=0.0)


def robot_force(distance: Any, profile: ForceProfile) -> FloatArray:
    """Magnitude of a teammate's push at ``distance`` (negative repels).

    Examples
    --------
    With ``d_r1, d_r2 = 1, 2``:

    >>> p = ForceProfile(1.0, 2.0, 3.0, 5.0, 1.0, 2.0, 0.5, 0.1)
    >>> robot_force(np.array([0.0, 1.0, 1.5, 2.0, 3.0]), p)
    array([-1. , -1. , -0.5,  0. ,  0. ])
    """
    xp = [0.0, profile.repulse_full, profile.repulse_zero]
    return np.interp(distance, xp, [-1.0, -1.0, 0.0], right=0.0)


@register_policy
@dataclass(frozen=True, kw_only=True)
class AcmommtPolicy:
    """A-CMOMMT force-vector control (see the module docstring for each parameter).

    Parameters
    ----------
    spec : ViewSpec
        Used for the default distances and for choosing each target's camera.
    too_close, full_attraction, sensing_range, predictive_range : float, optional
        Parker's ``d_o1 < d_o2 < d_o3 < d_pt``, m.
    repulse_full, repulse_zero : float, optional
        Parker's ``d_r1 < d_r2``, m.
    shared_weight : float, optional
        Weight of a target another robot observes, in [0, 1]; default 0.5.
    step : float, optional
        Goal distance along the force each ``dT``, m (> 0).

    Attributes
    ----------
    profile : ForceProfile
        The resolved values.

    Examples
    --------
    A robot 0.3 m in front of a target (``d_opt = 0.6``) is pushed back
    out, away from it:

    >>> policy = AcmommtPolicy(spec=ViewSpec(0.6, 0.12))
    >>> plan = policy.plan([[0.0, 0.3]], [[0.0, 0.0, np.pi / 2]])
    >>> plan.robot_goals().round(3), plan.observer()
    (array([[0.  , 0.45]]), array([0]))
    >>> AcmommtPolicy(spec=ViewSpec(0.6, 0.12), too_close=2.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: AcmommtPolicy needs 0 < too_close < ..., got 2, 0.84, 1.11, 2.22
    """

    name: ClassVar[str] = "acmommt"
    summary: ClassVar[str] = ("A-CMOMMT (Parker 2002): weighted force vectors to targets, "
                              "away from teammates")
    Options: ClassVar[type]  # AcmommtOptions, below

    spec: ViewSpec
    too_close: float | None = None
    full_attraction: float | None = None
    sensing_range: float | None = None
    predictive_range: float | None = None
    repulse_full: float | None = None
    repulse_zero: float | None = None
    shared_weight: float = 0.5
    step: float | None = None
    context: PolicyContext | None = field(default=None, repr=False, compare=False)
    profile: ForceProfile = field(init=False, repr=False, compare=False)

    @classmethod
    def from_context(cls, context: PolicyContext, options: Any) -> AcmommtPolicy:
        """The policy for ``context`` (goals kept to free points of its world).

        Examples
        --------
        >>> AcmommtPolicy.from_context(PolicyContext(spec=ViewSpec(0.6, 0.12)),
        ...                            AcmommtOptions()).profile.sensing_range
        1.11
        """
        return cls(spec=context.spec, context=context, **asdict(options))

    def __post_init__(self) -> None:
        spec = self.spec
        if not isinstance(spec, ViewSpec):
            raise PlanningError(f"AcmommtPolicy.spec must be a ViewSpec, got {spec!r}")
        for name in ("too_close", "full_attraction", "sensing_range", "predictive_range",
                     "repulse_full", "repulse_zero", "shared_weight", "step"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, (int, float))
                                      or isinstance(value, bool) or not math.isfinite(value)):
                raise PlanningError(f"AcmommtPolicy.{name} must be a finite number, got {value!r}")
        d1 = spec.d_opt if self.too_close is None else float(self.too_close)
        d2 = spec.d_opt + 2 * spec.sigma if self.full_attraction is None else self.full_attraction
        d3 = spec.d_opt + 4.25 * spec.sigma if self.sensing_range is None else self.sensing_range
        dp = 2.0 * d3 if self.predictive_range is None else self.predictive_range
        r1 = spec.d_opt if self.repulse_full is None else self.repulse_full
        r2 = d3 if self.repulse_zero is None else self.repulse_zero
        step = spec.d_opt / 4.0 if self.step is None else self.step
        if not 0.0 < d1 < d2 < d3 < dp:
            raise PlanningError(
                "AcmommtPolicy needs 0 < too_close < full_attraction < sensing_range < "
                f"predictive_range, got {d1:.3g}, {d2:.3g}, {d3:.3g}, {dp:.3g}"
            )
        if not 0.0 < r1 < r2:
            raise PlanningError(
                f"AcmommtPolicy needs 0 < repulse_full < repulse_zero, got {r1:.3g}, {r2:.3g}"
            )
        if not 0.0 <= self.shared_weight <= 1.0:
            raise PlanningError(
                f"AcmommtPolicy.shared_weight must be in [0, 1], got {self.shared_weight!r}"
            )
        if not step > 0.0:
            raise PlanningError(f"AcmommtPolicy.step must be > 0, got {step!r}")
        profile = ForceProfile(float(d1), float(d2), float(d3), float(dp), float(r1),
                               float(r2), float(self.shared_weight), float(step))
        object.__setattr__(self, "profile", profile)

    def forces(self, robots: FloatArray, targets: FloatArray, available: np.ndarray
               ) -> tuple[FloatArray, np.ndarray]:
        """Summed force on each robot (M, 2) and which robots sense which targets (M, K).

        Unavailable robots feel and exert no force and sense nothing.
        """
        p = self.profile
        dt = targets[None, :, :2] - robots[:, None, :]  # (M, K, 2) towards the targets
        d_t = np.hypot(dt[..., 0], dt[..., 1])
        senses = available[:, None] & (d_t <= p.sensing_range)
        sensed_by_others = senses.sum(axis=0)[None, :] - senses
        weight = np.where(sensed_by_others > 0, p.shared_weight, 1.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            u_t = np.where(d_t[..., None] > 0, dt / d_t[..., None], 0.0)
        pull = (weight * target_force(d_t, p))[..., None] * u_t
        dr = robots[None, :, :] - robots[:, None, :]  # (M, M, 2) towards the teammates
        d_r = np.hypot(dr[..., 0], dr[..., 1])
        with np.errstate(invalid="ignore", divide="ignore"):
            u_r = np.where(d_r[..., None] > 0, dr / d_r[..., None], 0.0)
        mag = np.where(available[None, :] & (d_r > 0), robot_force(d_r, p), 0.0)
        push = mag[..., None] * u_r
        total = pull.sum(axis=1) + push.sum(axis=1)
        total[~available] = 0.0
        return total, senses

    def plan(
        self,
        robots: Any,
        targets: Any,
        *,
        available: Any = None,
        energy_used: Any = None,
        previous: Plan | None = None,
    ) -> TeamPlan:
        """One step; see :meth:`frontview.policies.Policy.plan`."""
        pos, tgt, avail, _, _ = policy_inputs(robots, targets, available, energy_used,
                                              previous)
        force, senses = self.forces(pos, tgt, avail)
        norm = np.hypot(force[:, 0], force[:, 1])
        moving = norm > 1e-9
        goals = pos.copy()
        goals[moving] += self.profile.step * force[moving] / norm[moving, None]
        ctx = self.context
        if ctx is not None and ctx.world is not None:  # a force never pushes into a wall
            goals = ctx.free(goals)
            value = np.asarray(ctx.evaluate(pos[:, None, :], tgt[None, :, :]),
                               dtype=np.float64).reshape(senses.shape)
            senses = senses & (value > 0.0)  # a wall hides the target
        else:
            value = np.asarray(evaluate(pos[:, None, :], tgt[None, :, :], self.spec),
                               dtype=np.float64).reshape(senses.shape)
        value = np.where(senses, value, -1.0)
        best = np.argmax(value, axis=0)
        observer = np.where(senses.any(axis=0), best, -1).astype(np.int64)
        hold = np.where(avail[:, None], goals, np.nan)
        return plan_from_observer(observer, goals, tgt, self.spec, policy="acmommt", hold=hold)


@dataclass(frozen=True, kw_only=True)
class AcmommtOptions:
    """Options of ``"acmommt"``: the :class:`AcmommtPolicy` parameters (None: the default).

    Examples
    --------
    >>> AcmommtOptions(step=0.2).step
    0.2
    """

    too_close: float | None = None
    full_attraction: float | None = None
    sensing_range: float | None = None
    predictive_range: float | None = None
    repulse_full: float | None = None
    repulse_zero: float | None = None
    shared_weight: float = 0.5
    step: float | None = None


AcmommtPolicy.Options = AcmommtOptions
