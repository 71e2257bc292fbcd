"""``"hungarian"``: minimum total travel distance (``scipy.optimize.linear_sum_assignment``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..._validate import FloatArray
from .._oracle import IntArray
from .base import AssignmentRule
from .registry import register_assignment_rule

__all__ = ["HungarianRule", "optimal_match"]


def optimal_match(cost: FloatArray) -> IntArray:
    """Rows matched to each column minimising the total cost (n >= G).

    Examples
    --------
    Greedy would give goal 1 to robot 0 (cost 0.5) and pay 2 for goal 0; the
    optimum pays 1 + 1:

    >>> optimal_match(np.array([[1.0, 0.5], [2.0, 1.0]]))
    array([0, 1])
    """
    row, col = linear_sum_assignment(cost)
    out = np.full(cost.shape[1], -1, dtype=np.int64)
    out[col] = row
    return out


@register_assignment_rule
@dataclass(frozen=True, kw_only=True)
class HungarianRule(AssignmentRule):
    """Minimum total distance travelled by the team."""

    name = "hungarian"
    reduction = "optimal"

    def match(self, cost: FloatArray) -> IntArray:
        return optimal_match(cost)
