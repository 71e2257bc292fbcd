"""What a policy may know before the run: :class:`PolicyContext`.

Every policy gets the view model and the world: the region S, how far from
walls a camera must stand, and from those the placement and evaluation that
respect walls and lines of sight (:meth:`PolicyContext.place`,
:meth:`PolicyContext.evaluate`, :meth:`PolicyContext.free`), so that every
policy, baselines included, places only at free points that see their
targets. The static-camera baseline plans its layout offline and so also
needs the team's start poses and a way to predict the targets; the context
carries them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix
from ..errors import PlanningError
from ..evaluation import ViewSpec, evaluate
from ..placement import PlacementBatch, optimal_positions
from ..targets.base import MotionModel
from ..world.placement import optimal_positions_in
from ..world.region import Region
from ..world.visibility import evaluate_visible

__all__ = ["PolicyContext"]


@dataclass(frozen=True, kw_only=True)
class PolicyContext:
    """The set-up a policy is built for.

    Parameters
    ----------
    spec : ViewSpec
        The evaluation model (eqs. 1-5).
    world : Region, optional
        The region S; None (default) for the open plane.
    clearance : float
        How far camera goals keep from walls in the world, m (>= 0; the
        robot's radius plus the navigator's path margin); default 0.
    robots : array_like, shape (M, 3), optional
        Start poses of the team; needed by policies that plan offline.
    targets : sequence of MotionModel, optional
        The targets' motion models, to predict their positions offline.
    traffic : object, optional
        The scenario's :class:`frontview.targets.visitors.Traffic`, to predict
        visitors offline (from a sample of its own).
    duration : float, optional
        Length of the run, s (> 0); how far ahead to predict.
    plan_dt : float
        The paper's ``dT``, s (> 0); default 0.5.
    max_speeds : array_like, shape (M,), optional
        The robots' top speeds, m/s (for policies that predict travel times).
    capacities : array_like, shape (M,), optional
        The robots' battery capacities, J (for policies that keep a reserve).
    target_clearance : float
        How far robots keep from every target, m (>= 0; personal space);
        default 0.

    Examples
    --------
    >>> PolicyContext(spec=ViewSpec(0.6, 0.12)).place(np.array([[[0.0, 0.0, 0.0]]])).positions
    array([[0.6, 0. ]])
    >>> PolicyContext(spec=ViewSpec(0.6, 0.12), clearance=-1.0)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: PolicyContext.clearance must be >= 0, got -1.0
    """

    spec: ViewSpec
    world: Region | None = None
    clearance: float = 0.0
    robots: Any = None
    targets: tuple[MotionModel, ...] = ()
    traffic: Any = None
    duration: float | None = None
    plan_dt: float = 0.5
    max_speeds: Any = None
    capacities: Any = None
    target_clearance: float = 0.0
    _robots: FloatArray | None = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self) -> None:
        if not isinstance(self.spec, ViewSpec):
            raise PlanningError(f"PolicyContext.spec must be a ViewSpec, got {self.spec!r}")
        if self.world is not None and not isinstance(self.world, Region):
            raise PlanningError(f"PolicyContext.world must be a Region, got {self.world!r}")
        for name, value, ok, want in (
            ("clearance", self.clearance, lambda v: v >= 0.0, ">= 0"),
            ("plan_dt", self.plan_dt, lambda v: v > 0.0, "> 0"),
            ("target_clearance", self.target_clearance, lambda v: v >= 0.0, ">= 0"),
        ):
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

    @property
    def placer(self) -> Any:
        """The placement function for :class:`frontview.scheduling.Planner`'s ``placer``:
        None in the open plane (its own eq. 4), the region-aware search in a world."""
        if self.world is None:
            return None
        return partial(optimal_positions_in, self.world, clearance=self.clearance)

    def place(self, targets: Any, *, mask: Any = None) -> PlacementBatch:
        """Eq. (4) for groups ``(B, K, 3)``: in a world, at free points that see the group."""
        if self.world is None:
            return optimal_positions(targets, self.spec, mask=mask)
        return optimal_positions_in(self.world, targets, self.spec, mask=mask,
                                    clearance=self.clearance)

    def evaluate(self, cameras: Any, targets: Any) -> Any:
        """Eq. (3), 0 where a wall blocks the line of sight (broadcast like
        :func:`frontview.evaluate`)."""
        if self.world is None:
            return evaluate(cameras, targets, self.spec)
        return evaluate_visible(cameras, targets, self.spec, self.world)

    def free(self, points: FloatArray) -> FloatArray:
        """Points ``(N, 2)`` moved to the nearest point ``clearance`` from every wall
        (NaN rows stay NaN; the open plane leaves them)."""
        if self.world is None:
            return points
        out = np.array(points, dtype=np.float64, copy=True)
        ok = ~np.isnan(out[:, 0])
        if ok.any():
            out[ok] = self.world.nearest_free(out[ok], clearance=self.clearance)
        return out


def _number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))
