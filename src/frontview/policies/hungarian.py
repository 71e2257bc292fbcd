"""``"hungarian"``: the paper's scheduler with a minimum-total-distance assignment.

Steps 1-2 as in ``"paper"``; step 3 gives the goals to the free robots so
that the team's total travel is least (``scipy.optimize.linear_sum_assignment``,
:class:`~frontview.scheduling.HungarianPolicy`). No options.
"""

from __future__ import annotations

from ..scheduling import Planner
from .base import NoOptions
from .context import PolicyContext
from .registry import register_policy

__all__ = ["build_hungarian"]


@register_policy(
    "hungarian", options=NoOptions,
    summary="the paper's scheduler, step 3 minimising the team's total travel",
)
def build_hungarian(context: PolicyContext, options: NoOptions) -> Planner:
    """The minimum-total-distance planner for ``context``.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> build_hungarian(PolicyContext(spec=ViewSpec(0.6, 0.12)), NoOptions()).policy.name
    'hungarian'
    """
    return Planner(context.spec, threshold=context.threshold, assignment="hungarian",
                   hysteresis=context.hysteresis)
