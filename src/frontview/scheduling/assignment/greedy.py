"""``"greedy"``: the paper's step 3 made precise.

Repeatedly take the globally closest (free robot, unserved goal) pair, so a robot
closest to two goals takes the nearer one and the other goal goes to its next
closest robot ("if there is a conflict ... the next closest robot is assigned").
Ties are broken by the lower robot row, then the lower goal column.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..._validate import FloatArray
from .._oracle import IntArray
from .base import AssignmentRule
from .registry import register_assignment_rule

__all__ = ["GreedyRule", "greedy_match"]


def greedy_match(cost: FloatArray) -> IntArray:
    """Greedy matching in increasing order of ``(cost, row, column)``, vectorised.

    A pair that is the cheapest both of its row and of its column comes before
    every other pair touching either, so the sequential greedy takes it; taking
    all such mutual minima at once and repeating on what is left gives exactly
    the sequential result in a few array passes.

    Parameters
    ----------
    cost : ndarray, shape (n, G), n >= G

    Returns
    -------
    ndarray of int, shape (G,)
        Row matched to each column.

    Examples
    --------
    Robot 0 is closest to both goals; it takes the nearer (goal 1), goal 0 goes
    to robot 1:

    >>> greedy_match(np.array([[1.0, 0.5], [2.0, 3.0], [4.0, 4.0]]))
    array([1, 0])
    """
    n, g = cost.shape
    out = np.full(g, -1, dtype=np.int64)
    rows, cols = np.arange(n), np.arange(g)
    c = np.asarray(cost, dtype=np.float64)
    while cols.size:
        best_col = np.argmin(c, axis=1)  # first minimum: lowest column on ties
        best_row = np.argmin(c, axis=0)  # lowest row on ties
        mutual = np.flatnonzero(best_col[best_row] == np.arange(cols.size))
        out[cols[mutual]] = rows[best_row[mutual]]
        keep_r = np.ones(rows.size, dtype=bool)
        keep_r[best_row[mutual]] = False
        keep_c = np.ones(cols.size, dtype=bool)
        keep_c[mutual] = False
        rows, cols = rows[keep_r], cols[keep_c]
        c = c[keep_r][:, keep_c]
    return out


@register_assignment_rule
@dataclass(frozen=True, kw_only=True)
class GreedyRule(AssignmentRule):
    """Globally closest free robot/goal pair first (the paper's rule).

    Examples
    --------
    >>> GreedyRule().match(np.array([[1.0, 0.5], [2.0, 3.0]]))
    array([1, 0])
    """

    name = "greedy"
    reduction = "greedy"

    def match(self, cost: FloatArray) -> IntArray:
        return greedy_match(cost)
