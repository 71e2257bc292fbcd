"""Sensor selection and scheduling, Section IV.B: group targets, place, assign, release.

>>> from frontview import ViewSpec
>>> from frontview.scheduling import Planner
>>> plan = Planner(ViewSpec(2.0, 0.4)).plan([[0.0, 0.0], [9.0, 9.0]], [[0.0, 3.0, 0.0]])
>>> plan.assignment, plan.released
(array([0]), (1,))
"""

from __future__ import annotations

from .assignment import (
    AssignmentProblem,
    AssignmentRule,
    EnergyRule,
    GreedyRule,
    HungarianRule,
    assignment_rule_names,
    make_assignment_rule,
    register_assignment_rule,
)
from .base import Plan
from .grouping import (
    EXACT_MAX,
    GROUPING_METHODS,
    TIE_BREAK,
    Grouping,
    group_targets,
    pair_distance_bound,
)
from .planner import PRIORITY, Planner, incumbents

__all__ = [
    "EXACT_MAX",
    "GROUPING_METHODS",
    "PRIORITY",
    "TIE_BREAK",
    "AssignmentProblem",
    "AssignmentRule",
    "EnergyRule",
    "GreedyRule",
    "Grouping",
    "HungarianRule",
    "Plan",
    "Planner",
    "assignment_rule_names",
    "group_targets",
    "incumbents",
    "make_assignment_rule",
    "pair_distance_bound",
    "register_assignment_rule",
]
