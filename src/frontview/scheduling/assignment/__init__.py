"""Step-3 assignment policies behind one base, by name (see :func:`make_assignment_rule`).

* ``"greedy"``: globally closest free robot/goal pair first (the paper's rule).
* ``"hungarian"``: minimum total travel distance.
* ``"energy"``: distance plus a charge for energy already used, so the work
  spreads over the team.

All apply the same hysteresis (:func:`apply_hysteresis`). The planner solves them on
the robots near the goals (:func:`assign_nearby`), which gives the same answer.
"""

from __future__ import annotations

from .base import AssignmentProblem, AssignmentRule, apply_hysteresis
from .energy import EnergyRule
from .greedy import GreedyRule, greedy_match
from .hungarian import HungarianRule, optimal_match
from .nearby import NEARBY_K, assign_nearby, distance_matrix
from .registry import (
    ASSIGNMENT_RULES,
    assignment_rule_names,
    make_assignment_rule,
    register_assignment_rule,
)

__all__ = [
    "ASSIGNMENT_RULES",
    "NEARBY_K",
    "AssignmentProblem",
    "AssignmentRule",
    "EnergyRule",
    "GreedyRule",
    "HungarianRule",
    "apply_hysteresis",
    "assign_nearby",
    "assignment_rule_names",
    "distance_matrix",
    "greedy_match",
    "make_assignment_rule",
    "optimal_match",
    "register_assignment_rule",
]
