"""What a policy may know before the run: :class:`PolicyContext`.

Most policies need only the view model and the planner's threshold and
hysteresis. The static-camera baseline plans its layout offline and so also
needs the team's start poses and the targets' motion models (to predict where
targets will be); the context carries them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validate import FloatArray, as_matrix
from ..errors import PlanningError
from ..evaluation import ViewSpec
from ..targets.base import MotionModel

if TYPE_CHECKING:
    from ..scenario.schema import Scenario

__all__ = ["PolicyContext"]


@dataclass(frozen=True, kw_only=True)
class PolicyContext:
    """The set-up a policy is built for.

    Parameters
    ----------
    spec : ViewSpec
        The evaluation model (eqs. 1-5).
    threshold : float
        Least acceptable evaluation, in (0, 1]; default 0.5 (the paper's).
    hysteresis : float
        Relative switching margin of assignments, in [0, 1); default 0.2.
    robots : array_like, shape (M, 3), optional
        Start poses of the team; needed by policies that plan offline.
    targets : sequence of MotionModel, optional
        The targets' motion models, to predict their positions offline.
    duration : float, optional
        Length of the run, s (> 0); how far ahead to predict.
    plan_dt : float
        The paper's ``dT``, s (> 0); default 0.5.

    Examples
    --------
    >>> PolicyContext(spec=ViewSpec(0.6, 0.12)).threshold
    0.5
    >>> PolicyContext(spec=ViewSpec(0.6, 0.12), threshold=1.5)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: PolicyContext.threshold must be in (0, 1], got 1.5
    """

    spec: ViewSpec
    threshold: float = 0.5
    hysteresis: float = 0.2
    robots: Any = None
    targets: tuple[MotionModel, ...] = ()
    duration: float | None = None
    plan_dt: float = 0.5
    _robots: FloatArray | None = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self) -> None:
        if not isinstance(self.spec, ViewSpec):
            raise PlanningError(f"PolicyContext.spec must be a ViewSpec, got {self.spec!r}")
        checks = (
            ("threshold", self.threshold, lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
            ("hysteresis", self.hysteresis, lambda v: 0.0 <= v < 1.0, "in [0, 1)"),
            ("plan_dt", self.plan_dt, lambda v: v > 0.0, "> 0"),
        )
        for name, value, ok, want in checks:
            if not _number(value) or not ok(value):
                raise PlanningError(f"PolicyContext.{name} must be {want}, got {value!r}")
        if self.duration is not None and not (_number(self.duration) and self.duration > 0):
            raise PlanningError(f"PolicyContext.duration must be > 0, got {self.duration!r}")
        targets = tuple(self.targets)
        if not all(isinstance(t, MotionModel) for t in targets):
            raise PlanningError("PolicyContext.targets must be MotionModel instances")
        object.__setattr__(self, "targets", targets)
        if self.robots is not None:
            poses = np.array(as_matrix(self.robots, "PolicyContext.robots", 3))
            poses.setflags(write=False)
            object.__setattr__(self, "_robots", poses)

    @property
    def start_poses(self) -> FloatArray:
        """The robots' start poses, (M, 3).

        Raises
        ------
        PlanningError
            If the context was built without ``robots``.
        """
        if self._robots is None:
            raise PlanningError("this policy needs PolicyContext.robots (the team's start poses)")
        return self._robots

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> PolicyContext:
        """The context of a :class:`frontview.scenario.Scenario`.

        Parameters
        ----------
        scenario : Scenario
            Its view, planner threshold and hysteresis, robots, targets,
            duration and ``dT`` are used.
        """
        return cls(
            spec=scenario.view,
            threshold=scenario.planner.threshold,
            hysteresis=scenario.planner.hysteresis,
            robots=np.array([rb.pose for rb in scenario.robots]),
            targets=scenario.targets,
            duration=scenario.sim.duration,
            plan_dt=scenario.sim.plan_dt,
        )


def _number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))
