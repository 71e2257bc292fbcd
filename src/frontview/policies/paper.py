"""``"paper"``: the scheduler of Section IV.B, with its step-3 assignment rule as an option.

Every ``dT``: group the targets so each camera's view scores at least the
threshold (step 2), place one camera per group (eq. 4 with eq. 5; in a world
at free points that see the group) and give the goals to free robots (step 3)
by the ``assignment`` rule:

* ``greedy`` (default): the closest free robot, the next closest on a conflict
  (the paper's rule, :class:`~frontview.scheduling.GreedyRule`);
* ``hungarian``: the team's least total travel (:class:`~frontview.scheduling.HungarianRule`);
* ``energy``: distance plus ``energy_weight`` metres per joule of extra energy
  already used, least total cost (:class:`~frontview.scheduling.EnergyRule`),
  so the work rotates through the team (Section IV of the paper).

Options
-------
threshold : float
    Least acceptable evaluation of a group's view, in (0, 1]; default 0.5.
assignment : {"greedy", "hungarian", "energy"}
    Default ``"greedy"``.
energy_weight : float or None
    With ``assignment: energy`` only: metres per joule (>= 0; default 1).
hysteresis : float
    Relative margin in [0, 1) a switch of robots must win by; default 0.2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

from ..errors import PlanningError
from ..scheduling import Planner
from ..scheduling.assignment import ASSIGNMENT_RULES, make_assignment_rule
from .context import PolicyContext
from .registry import register_policy

__all__ = ["PaperOptions", "PaperPolicy"]


@dataclass(frozen=True, kw_only=True)
class PaperOptions:
    """Options of ``"paper"`` (see the module docstring).

    Examples
    --------
    >>> PaperOptions(assignment="hungarian", energy_weight=0.2)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: PaperOptions.energy_weight is only used with assignment: ...
    """

    threshold: float = 0.5
    assignment: str = "greedy"
    energy_weight: float | None = None
    hysteresis: float = 0.2

    def __post_init__(self) -> None:
        ASSIGNMENT_RULES.lookup(self.assignment)
        w = self.energy_weight
        if w is not None:
            if self.assignment != "energy":
                raise PlanningError(
                    "PaperOptions.energy_weight is only used with assignment: energy, "
                    f"got assignment {self.assignment!r}")
            if (not isinstance(w, (int, float)) or isinstance(w, bool) or not math.isfinite(w)
                    or w < 0):
                raise PlanningError(f"PaperOptions.energy_weight must be >= 0, got {w!r}")
        for name, value, ok, want in (
            ("threshold", self.threshold, lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
            ("hysteresis", self.hysteresis, lambda v: 0.0 <= v < 1.0, "in [0, 1)"),
        ):
            if (not isinstance(value, (int, float)) or isinstance(value, bool)
                    or not math.isfinite(value) or not ok(value)):
                raise PlanningError(f"PaperOptions.{name} must be {want}, got {value!r}")


@register_policy
@dataclass(frozen=True)
class PaperPolicy(Planner):
    """The paper's scheduler as a registered policy: a :class:`~frontview.scheduling.Planner`.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> ctx = PolicyContext(spec=ViewSpec(0.6, 0.12))
    >>> PaperPolicy.from_context(ctx, PaperOptions(assignment="hungarian")).policy.name
    'hungarian'
    """

    name: ClassVar[str] = "paper"
    summary: ClassVar[str] = ("the paper's scheduler: grouping, eq. (4) placement, assignment "
                              "rule (greedy: closest free robot)")
    Options: ClassVar[type] = PaperOptions

    @classmethod
    def from_context(cls, context: PolicyContext, options: Any) -> PaperPolicy:
        """The planner for ``context``, placing in its world."""
        extra = {} if options.energy_weight is None else {"weight": float(options.energy_weight)}
        return cls(context.spec, threshold=options.threshold,
                   assignment=make_assignment_rule(options.assignment, **extra),
                   hysteresis=options.hysteresis, placer=context.placer)
