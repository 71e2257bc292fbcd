"""``"nearest"``: every target gets the nearest free camera, no grouping.

The paper's step 3 without its step 2: each target is its own group, its
goal the single-target optimum of eq. (4) (``d_opt`` in front of it), and the
(free robot, target) pairs are taken globally closest first
(:func:`~frontview.scheduling.assignment.greedy_match`), so one robot never
watches two targets even where one camera could serve both. With fewer free
robots than targets the farthest targets go unobserved.

The incumbent of a target keeps it unless a challenger is closer by more than
the hysteresis margin (the same rule as the planner's:
``(1 - hysteresis) * distance - hysteresis_distance`` for the incumbent).
Robots with no target are released (they stop). No options in scenario files;
the hysteresis is the scenario's ``planner.hysteresis``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ..errors import PlanningError
from ..evaluation import ViewSpec
from ..scheduling import Plan
from ..scheduling.assignment import greedy_match
from .base import TeamPlan, front_positions, plan_from_observer, policy_inputs
from .context import PolicyContext
from .registry import register_policy

__all__ = ["NearestOptions", "NearestPolicy"]


@dataclass(frozen=True, kw_only=True)
class NearestOptions:
    """Options of ``"nearest"``: the switching margins (see :class:`NearestPolicy`) and
    ``sleep`` (released robots turn their camera off; default False)."""

    hysteresis: float = 0.2
    hysteresis_distance: float = 0.0
    sleep: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.sleep, bool):
            raise PlanningError(f"NearestOptions.sleep must be true or false, got {self.sleep!r}")


@register_policy
@dataclass(frozen=True, kw_only=True)
class NearestPolicy:
    """Nearest free camera per target, one target per camera.

    Parameters
    ----------
    spec : ViewSpec
    hysteresis : float
        Relative margin in [0, 1) a challenger must beat the incumbent by; default 0.2.
    hysteresis_distance : float
        Absolute margin, m (>= 0); default 0.
    context : PolicyContext, optional
        The world to place in (each target's own region-aware optimum);
        default the open plane.

    Examples
    --------
    Two targets 0.3 m apart that one camera could watch together still get a
    camera each:

    >>> policy = NearestPolicy(spec=ViewSpec(0.6, 0.12))
    >>> plan = policy.plan([[0.0, 1.0], [0.3, 1.0], [5.0, 5.0]],
    ...                    [[0.0, 0.0, np.pi / 2], [0.3, 0.0, np.pi / 2]])
    >>> plan.groups, plan.assignment, plan.released
    (((0,), (1,)), array([0, 1]), (2,))
    """

    name: ClassVar[str] = "nearest"
    summary: ClassVar[str] = "nearest free camera per target at its eq. (4) optimum, no grouping"
    Options: ClassVar[type] = NearestOptions

    spec: ViewSpec
    hysteresis: float = 0.2
    hysteresis_distance: float = 0.0
    sleep: bool = False
    context: PolicyContext | None = field(default=None, repr=False, compare=False)

    @classmethod
    def from_context(cls, context: PolicyContext, options: NearestOptions) -> NearestPolicy:
        """The policy for ``context`` with ``options``.

        Examples
        --------
        >>> NearestPolicy.from_context(PolicyContext(spec=ViewSpec(0.6, 0.12)),
        ...                            NearestOptions(hysteresis=0.1)).hysteresis
        0.1
        """
        return cls(spec=context.spec, hysteresis=options.hysteresis,
                   hysteresis_distance=options.hysteresis_distance, sleep=options.sleep,
                   context=context)

    def __post_init__(self) -> None:
        if not isinstance(self.spec, ViewSpec):
            raise PlanningError(f"NearestPolicy.spec must be a ViewSpec, got {self.spec!r}")
        for name, value, ok, want in (
            ("hysteresis", self.hysteresis, lambda v: 0.0 <= v < 1.0, "in [0, 1)"),
            ("hysteresis_distance", self.hysteresis_distance, lambda v: v >= 0.0, ">= 0"),
        ):
            if (not isinstance(value, (int, float)) or isinstance(value, bool)
                    or not math.isfinite(value) or not ok(value)):
                raise PlanningError(f"NearestPolicy.{name} must be {want}, got {value!r}")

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
        pos, tgt, avail, _, prev = policy_inputs(robots, targets, available, energy_used,
                                                 previous)
        m, k = pos.shape[0], tgt.shape[0]
        ctx = self.context
        if ctx is None or ctx.world is None or k == 0:
            goals = front_positions(tgt, self.spec)
        else:  # each target's own optimum at a free point that sees it
            goals = ctx.place(tgt[:, None, :]).positions
        free = np.flatnonzero(avail)
        observer = np.full(k, -1, dtype=np.int64)
        if free.size and k:
            cost = np.hypot(pos[free, 0, None] - goals[None, :, 0],
                            pos[free, 1, None] - goals[None, :, 1])
            if prev is not None:
                row_of = np.full(m, -1, dtype=np.int64)
                row_of[free] = np.arange(free.size)
                held = prev.observer()
                rows = np.where(held >= 0, row_of[np.maximum(held, 0)], -1)
                cols = np.flatnonzero(rows >= 0)
                cost[rows[cols], cols] = ((1.0 - self.hysteresis) * cost[rows[cols], cols]
                                          - self.hysteresis_distance)
            if free.size >= k:
                observer = free[greedy_match(cost)]
            else:  # more targets than robots: each robot takes its pair, closest first
                observer[greedy_match(cost.T)] = free
        robot_goals = np.full((m, 2), np.nan)
        seen = observer >= 0
        robot_goals[observer[seen]] = goals[seen]
        return plan_from_observer(observer, robot_goals, tgt, self.spec, policy="nearest",
                                  sleep=self.sleep)
