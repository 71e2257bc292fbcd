"""``"energy"``: the paper's scheduler with the energy-aware assignment rule.

Steps 1-2 as in ``"paper"``; step 3 charges each robot for the energy it has
already used (:class:`~frontview.scheduling.EnergyPolicy`: cost = distance +
``weight`` x (energy used - least energy used in the team), minimum total
cost), so the observation work rotates through the team instead of draining
the robot that happens to stay closest (Section IV of the paper).

Options
-------
weight : float
    Metres of travel one joule of extra used energy is worth (>= 0, default
    1). With the default battery model (5 J per metre driven) a weight of 0.2
    makes a joule used cost as much as the metre that used it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import PlanningError
from ..scheduling import EnergyPolicy, Planner
from .context import PolicyContext
from .registry import register_policy

__all__ = ["EnergyOptions", "build_energy"]


@dataclass(frozen=True, kw_only=True)
class EnergyOptions:
    """Options of ``"energy"``.

    Parameters
    ----------
    weight : float
        Metres per joule of extra used energy, >= 0; default 1.

    Examples
    --------
    >>> EnergyOptions(weight=-1.0)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: EnergyOptions.weight must be >= 0, got -1.0
    """

    weight: float = 1.0

    def __post_init__(self) -> None:
        w = self.weight
        if not isinstance(w, (int, float)) or isinstance(w, bool) or not math.isfinite(w) or w < 0:
            raise PlanningError(f"EnergyOptions.weight must be >= 0, got {w!r}")


@register_policy(
    "energy", options=EnergyOptions,
    summary="the paper's scheduler, step 3 charging each robot for the energy it used",
)
def build_energy(context: PolicyContext, options: EnergyOptions) -> Planner:
    """The energy-aware planner for ``context``.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> build_energy(PolicyContext(spec=ViewSpec(0.6, 0.12)), EnergyOptions(weight=0.2)).policy
    EnergyPolicy(weight=0.2)
    """
    return Planner(context.spec, threshold=context.threshold,
                   assignment=EnergyPolicy(weight=float(options.weight)),
                   hysteresis=context.hysteresis)
