"""Step-3 assignment policies behind one base, by name (see :func:`make_policy`).

* ``"greedy"``: globally closest free robot/goal pair first (the paper's rule).
* ``"hungarian"``: minimum total travel distance.
* ``"energy"``: distance plus a charge for energy already used, so the work
  spreads over the team.

All apply the same hysteresis (:func:`apply_hysteresis`). The planner solves them on
the robots near the goals (:func:`assign_nearby`), which gives the same answer.
"""

from __future__ import annotations

from .base import AssignmentPolicy, AssignmentProblem, apply_hysteresis
from .energy import EnergyPolicy
from .greedy import GreedyPolicy, greedy_match
from .hungarian import HungarianPolicy, optimal_match
from .nearby import NEARBY_K, assign_nearby, distance_matrix
from .registry import make_policy, policy_names, register_policy

__all__ = [
    "NEARBY_K",
    "AssignmentPolicy",
    "AssignmentProblem",
    "EnergyPolicy",
    "GreedyPolicy",
    "HungarianPolicy",
    "apply_hysteresis",
    "assign_nearby",
    "distance_matrix",
    "greedy_match",
    "make_policy",
    "optimal_match",
    "policy_names",
    "register_policy",
]
