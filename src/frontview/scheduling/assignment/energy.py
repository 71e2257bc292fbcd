"""``"energy"``: spread the observation work so no single battery is drained (Section IV).

The paper notes that the robot at an optimal position tends to stay the closest
to it, so the rule "closest robot" keeps one robot working until its battery
dies. This policy charges each robot for the energy it has already used:

``cost[i, g] = distance[i, g] + weight * (energy_used[i] - min(energy_used))``

and minimises the total cost (``linear_sum_assignment``). ``weight`` converts
energy into metres: a robot that has used ``E`` more than the freshest robot
must be ``weight * E`` metres closer to win a goal. A working robot's cost
therefore grows until a fresher robot, even a farther one, takes over, and the
work rotates through the team. With all energies equal it is ``"hungarian"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..._validate import FloatArray
from ...errors import PlanningError
from .._oracle import IntArray
from .base import AssignmentProblem, AssignmentRule
from .hungarian import optimal_match
from .registry import register_assignment_rule

__all__ = ["EnergyRule"]


@register_assignment_rule
@dataclass(frozen=True, kw_only=True)
class EnergyRule(AssignmentRule):
    """Distance plus a charge for energy already used; minimum total cost.

    Parameters
    ----------
    weight : float, optional
        Metres of travel that one unit of used energy is worth (>= 0, default 1).

    Examples
    --------
    Robot 0 is nearer (1 m against 2 m) but has used 3 units more energy:

    >>> p = AssignmentProblem(distances=[[1.0], [2.0]], energy_used=[3.0, 0.0],
    ...                       incumbent=[-1])
    >>> EnergyRule(weight=1.0).assign(p)  # costs 1 + 3 against 2 + 0
    array([1])
    >>> EnergyRule(weight=0.1).assign(p)  # costs 1 + 0.3 against 2
    array([0])
    """

    name = "energy"
    # None: the cheapest robot for a goal need not be a near one (a fresh robot farther
    # away may win), so the near-robot proof of assign_nearby rarely holds; always full
    weight: float = 1.0

    def __post_init__(self) -> None:
        if (
            not isinstance(self.weight, (int, float))
            or isinstance(self.weight, bool)
            or not math.isfinite(self.weight)
            or self.weight < 0
        ):
            raise PlanningError(f"EnergyRule.weight must be >= 0, got {self.weight!r}")

    def cost(self, problem: AssignmentProblem) -> FloatArray:
        e = problem.energy_used
        extra = e - e.min() if e.size else e
        return problem.distances + self.weight * extra[:, None]

    def match(self, cost: FloatArray) -> IntArray:
        return optimal_match(cost)
