"""``"paper"``: the scheduler of Section IV.B with the paper's closest-robot rule.

Every ``dT``: group the targets so each camera's view scores at least the
threshold (step 2), place one camera per group (eq. 4 with eq. 5) and give
each goal to the closest free robot, the next closest on a conflict (step 3,
:class:`~frontview.scheduling.GreedyPolicy`). This is
:class:`frontview.scheduling.Planner` with ``assignment="greedy"`` and the
context's threshold and hysteresis; the policy has no options of its own.
"""

from __future__ import annotations

from ..scheduling import Planner
from .base import NoOptions
from .context import PolicyContext
from .registry import register_policy

__all__ = ["build_paper"]


@register_policy(
    "paper", options=NoOptions,
    summary="the paper's scheduler: grouping, eq. (4) placement, closest free robot",
)
def build_paper(context: PolicyContext, options: NoOptions) -> Planner:
    """The paper's planner for ``context`` (``options`` is :class:`NoOptions`).

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> build_paper(PolicyContext(spec=ViewSpec(0.6, 0.12)), NoOptions()).policy.name
    'greedy'
    """
    return Planner(context.spec, threshold=context.threshold, assignment="greedy",
                   hysteresis=context.hysteresis)
