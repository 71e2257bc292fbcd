"""Step 3 of Section IV.B: which free robot serves which camera goal.

A policy turns an :class:`AssignmentProblem` (distances from the free robots to
the goals, each robot's energy used, the incumbent robot of each goal) into one
robot per goal. Every policy shares the same shape: a cost matrix
(:meth:`AssignmentRule.cost`), the hysteresis discount of
:func:`apply_hysteresis`, then a matching (:meth:`AssignmentRule.match`).

Hysteresis: the incumbent's cost for the goal it already serves is replaced by
``(1 - hysteresis) * cost - hysteresis_distance``. A challenger therefore wins
only if it saves more than that margin (in the greedy order for ``"greedy"``,
in total cost for the optimal policies), so two near-equal robots do not
swap the task back and forth.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..._validate import FloatArray
from ...errors import PlanningError
from .._oracle import IntArray

__all__ = ["AssignmentProblem", "AssignmentRule", "apply_hysteresis"]


@dataclass(frozen=True, kw_only=True)
class AssignmentProblem:
    """The data of one assignment: n free robots, G goals, ``n >= G``.

    Parameters
    ----------
    distances : ndarray, shape (n, G)
        Euclidean distance from each free robot to each goal.
    energy_used : ndarray, shape (n,)
        Energy each free robot has used so far (>= 0).
    incumbent : ndarray of int, shape (G,)
        Row of the robot that served each goal's group at the previous step,
        -1 for none. No row appears twice.
    hysteresis : float
        Relative margin in [0, 1) (see the module docstring).
    hysteresis_distance : float
        Absolute margin in cost units (metres for distance costs), >= 0.
    """

    distances: FloatArray
    energy_used: FloatArray
    incumbent: IntArray
    hysteresis: float = 0.0
    hysteresis_distance: float = 0.0

    def __post_init__(self) -> None:
        d = np.asarray(self.distances, dtype=np.float64)
        if d.ndim != 2 or d.shape[0] < d.shape[1]:
            raise PlanningError(
                f"AssignmentProblem.distances must have shape (n, G) with n >= G, got {d.shape}"
            )
        if not np.all(np.isfinite(d)) or np.any(d < 0):
            raise PlanningError("AssignmentProblem.distances must be finite and >= 0")
        e = np.asarray(self.energy_used, dtype=np.float64)
        if e.shape != (d.shape[0],) or not np.all(np.isfinite(e)):
            raise PlanningError(
                f"AssignmentProblem.energy_used must be finite with shape ({d.shape[0]},), "
                f"got shape {e.shape}"
            )
        inc = np.asarray(self.incumbent, dtype=np.int64)
        if inc.shape != (d.shape[1],):
            raise PlanningError(
                f"AssignmentProblem.incumbent must have shape ({d.shape[1]},), got {inc.shape}"
            )
        held = inc[inc >= 0]
        if np.any(inc < -1) or np.any(held >= d.shape[0]) or np.unique(held).size != held.size:
            raise PlanningError(
                f"AssignmentProblem.incumbent must hold distinct rows < {d.shape[0]} or -1, "
                f"got {inc.tolist()}"
            )
        if not (math.isfinite(self.hysteresis) and 0.0 <= self.hysteresis < 1.0):
            raise PlanningError(
                f"AssignmentProblem.hysteresis must be in [0, 1), got {self.hysteresis!r}"
            )
        if not (math.isfinite(self.hysteresis_distance) and self.hysteresis_distance >= 0.0):
            raise PlanningError(
                "AssignmentProblem.hysteresis_distance must be >= 0, "
                f"got {self.hysteresis_distance!r}"
            )
        object.__setattr__(self, "distances", d)
        object.__setattr__(self, "energy_used", e)
        object.__setattr__(self, "incumbent", inc)

    @property
    def n_robots(self) -> int:
        """n, the number of free robots (rows)."""
        return int(self.distances.shape[0])

    @property
    def n_goals(self) -> int:
        """G, the number of goals (columns)."""
        return int(self.distances.shape[1])


def apply_hysteresis(cost: FloatArray, problem: AssignmentProblem) -> FloatArray:
    """Discount each incumbent's cost for the goal it holds (see the module docstring).

    Examples
    --------
    >>> p = AssignmentProblem(distances=[[1.0, 2.0], [3.0, 4.0]], energy_used=[0.0, 0.0],
    ...                       incumbent=[-1, 1], hysteresis=0.25, hysteresis_distance=0.5)
    >>> apply_hysteresis(p.distances, p)  # 0.75 * 4 - 0.5
    array([[1. , 2. ],
           [3. , 2.5]])
    """
    out = np.array(cost, dtype=np.float64, copy=True)
    cols = np.flatnonzero(problem.incumbent >= 0)
    rows = problem.incumbent[cols]
    out[rows, cols] = (1.0 - problem.hysteresis) * out[rows, cols] - problem.hysteresis_distance
    return out


class AssignmentRule(ABC):
    """Base of the step-3 policies; subclasses register under :attr:`name`.

    Subclasses are frozen dataclasses holding their options. They implement
    :meth:`match` and may override :meth:`cost`; :meth:`assign` is the entry
    point and is not overridden.
    """

    name: ClassVar[str] = ""
    reduction: ClassVar[str | None] = None
    """How :func:`~frontview.scheduling.assignment.nearby.assign_nearby` may prove an
    answer found on the robots near the goals: ``"greedy"`` for policies that take
    pairs in increasing cost, ``"optimal"`` for minimum total cost, None (default)
    to always solve the full problem."""

    def cost(self, problem: AssignmentProblem) -> FloatArray:
        """Cost of giving each goal to each robot, shape (n, G); default: the distance."""
        return problem.distances

    @abstractmethod
    def match(self, cost: FloatArray) -> IntArray:
        """One distinct row per column of ``cost`` (n, G), n >= G: shape (G,)."""

    def assign(self, problem: AssignmentProblem) -> IntArray:
        """Rows (free robots) serving each goal, shape (G,), all distinct.

        Examples
        --------
        >>> from frontview.scheduling.assignment import make_assignment_rule
        >>> problem = AssignmentProblem(distances=[[1.0, 5.0], [2.0, 1.5]],
        ...                             energy_used=[0.0, 0.0], incumbent=[-1, -1])
        >>> make_assignment_rule("greedy").assign(problem)
        array([0, 1])
        """
        if problem.n_goals == 0:
            return np.zeros(0, dtype=np.int64)
        rows = np.asarray(self.match(apply_hysteresis(self.cost(problem), problem)))
        return rows.astype(np.int64)

    def options(self) -> dict[str, Any]:
        """The policy's options as a dict (for JSON output)."""
        return {k: v for k, v in vars(self).items() if not k.startswith("_")}
