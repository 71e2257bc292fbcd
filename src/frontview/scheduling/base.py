"""The result of one planning step: :class:`Plan`.

A plan is what the scheduler of Section IV.B decides every ``dT``: which targets
share a camera (step 2), where each camera should stand, and which robot goes
there (step 3). Robots without a task are *released* (the simulator stops them).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validate import FloatArray
from ..errors import PlanningError

__all__ = ["Plan"]

IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


def _frozen(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, repr=False)
class Plan:
    """One planning step: groups of targets, camera goals and the robots serving them.

    Attributes
    ----------
    groups : tuple of tuple of int
        Target indices per camera used (G groups), each sorted, groups ordered
        by their smallest target index. Every target is in exactly one group.
    goals : ndarray, shape (G, 2)
        Optimal camera position of each group, eq. (4) with eq. (5).
    scores : ndarray, shape (G,)
        ``evaluate_combined`` of each group at its goal.
    unique : ndarray of bool, shape (G,)
        Whether each goal is a single global maximum (always True for a group
        of several targets; step 2 only accepts unique placements).
    assignment : ndarray of int, shape (G,)
        Robot index serving each group, -1 when no robot is free for it.
    n_robots : int
        M, the number of robots the plan was made for.
    n_targets : int
        K, the number of targets.
    exact : bool
        True when the number of groups is a proved minimum (every cluster of
        targets that could share cameras was solved by exact search).
    policy : str
        Name of the assignment policy that produced ``assignment``.
    released : tuple of int
        Derived: robots with no task, ascending (unavailable robots included).
    unobserved : tuple of int
        Derived: targets whose group has no robot, ascending.

    Examples
    --------
    >>> plan = Plan(groups=((0, 1), (2,)), goals=[[0.0, 2.0], [5.0, 2.0]], scores=[0.9, 1.0],
    ...             unique=[True, True], assignment=[3, -1], n_robots=4, n_targets=3)
    >>> plan
    Plan(G=2, served=1, released=3, unobserved=1, policy='')
    >>> plan.released, plan.unobserved
    ((0, 1, 2), (2,))
    >>> plan.observer()
    array([ 3,  3, -1])
    >>> plan.robot_goals()[3]
    array([0., 2.])
    """

    groups: tuple[tuple[int, ...], ...]
    goals: FloatArray
    scores: FloatArray
    unique: BoolArray
    assignment: IntArray
    n_robots: int
    n_targets: int
    exact: bool = True
    policy: str = ""
    released: tuple[int, ...] = field(init=False)
    unobserved: tuple[int, ...] = field(init=False)

    def __post_init__(self) -> None:
        groups = tuple(tuple(int(t) for t in g) for g in self.groups)
        n_groups = len(groups)
        goals = np.asarray(self.goals, dtype=np.float64)
        if n_groups == 0 and goals.size == 0:
            goals = goals.reshape(0, 2)
        scores = np.asarray(self.scores, dtype=np.float64).reshape(-1)
        unique = np.asarray(self.unique, dtype=bool).reshape(-1)
        assignment = np.asarray(self.assignment, dtype=np.int64).reshape(-1)
        if goals.shape != (n_groups, 2):
            raise PlanningError(f"Plan.goals must have shape ({n_groups}, 2), got {goals.shape}")
        if not np.all(np.isfinite(goals)):
            raise PlanningError(f"Plan.goals must be finite, got {goals.tolist()}")
        for name, arr in (("scores", scores), ("unique", unique), ("assignment", assignment)):
            if arr.shape != (n_groups,):
                raise PlanningError(
                    f"Plan.{name} must have shape ({n_groups},) (one per group), got {arr.shape}"
                )
        if self.n_robots < 0 or self.n_targets < 0:
            raise PlanningError(
                f"Plan.n_robots and Plan.n_targets must be >= 0, got "
                f"{self.n_robots} and {self.n_targets}"
            )
        members = np.fromiter((t for g in groups for t in g), dtype=np.int64)
        if members.size != self.n_targets or not np.array_equal(
            np.sort(members), np.arange(self.n_targets)
        ):
            raise PlanningError(
                f"Plan.groups must partition the targets 0..{self.n_targets - 1}, got {groups}"
            )
        served = assignment[assignment >= 0]
        if np.any(assignment < -1) or np.any(served >= self.n_robots):
            raise PlanningError(
                f"Plan.assignment entries must be -1 or robot indices < {self.n_robots}, "
                f"got {assignment.tolist()}"
            )
        if np.unique(served).size != served.size:
            raise PlanningError(
                f"Plan.assignment must not give a robot two groups, got {assignment.tolist()}"
            )
        object.__setattr__(self, "groups", groups)
        object.__setattr__(self, "goals", _frozen(goals))
        object.__setattr__(self, "scores", _frozen(scores))
        object.__setattr__(self, "unique", _frozen(unique))
        object.__setattr__(self, "assignment", _frozen(assignment))
        busy = np.zeros(self.n_robots, dtype=bool)
        busy[served] = True
        object.__setattr__(self, "released", tuple(int(r) for r in np.flatnonzero(~busy)))
        observer = self.observer()
        object.__setattr__(
            self, "unobserved", tuple(int(t) for t in np.flatnonzero(observer < 0))
        )

    def __repr__(self) -> str:
        served = int((self.assignment >= 0).sum())
        return (
            f"Plan(G={len(self.groups)}, served={served}, released={len(self.released)}, "
            f"unobserved={len(self.unobserved)}, policy={self.policy!r})"
        )

    def robot_goals(self) -> FloatArray:
        """Goal of every robot, shape (M, 2); NaN rows for released robots."""
        out = np.full((self.n_robots, 2), np.nan)
        served = self.assignment >= 0
        out[self.assignment[served]] = self.goals[served]
        return out

    def observer(self) -> IntArray:
        """Robot observing each target, shape (K,); -1 for unobserved targets."""
        out = np.full(self.n_targets, -1, dtype=np.int64)
        sizes = np.fromiter((len(g) for g in self.groups), dtype=np.int64, count=len(self.groups))
        members = np.fromiter((t for g in self.groups for t in g), dtype=np.int64,
                              count=int(sizes.sum()))
        out[members] = np.repeat(self.assignment, sizes)
        return out

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (NaN-free; ``robot_goals`` uses None for released robots)."""
        robot_goals = [None if np.isnan(p[0]) else [float(p[0]), float(p[1])]
                       for p in self.robot_goals()]
        return {
            "n_robots": self.n_robots,
            "n_targets": self.n_targets,
            "policy": self.policy,
            "exact": self.exact,
            "groups": [list(g) for g in self.groups],
            "goals": self.goals.tolist(),
            "scores": self.scores.tolist(),
            "unique": self.unique.tolist(),
            "assignment": self.assignment.tolist(),
            "released": list(self.released),
            "unobserved": list(self.unobserved),
            "robot_goals": robot_goals,
            "observer": self.observer().tolist(),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Plan:
        """Rebuild a plan from :meth:`to_dict` output (derived keys are ignored).

        Raises
        ------
        PlanningError
            If a required key is missing or the fields are inconsistent.
        """
        required = ("groups", "goals", "scores", "assignment", "n_robots", "n_targets")
        missing = [k for k in required if k not in data]
        if missing:
            raise PlanningError(f"plan is missing key(s) {missing}")
        groups: Sequence[Sequence[int]] = data["groups"]
        try:
            return cls(
                groups=tuple(tuple(int(t) for t in g) for g in groups),
                goals=np.asarray(data["goals"], dtype=np.float64),
                scores=data["scores"],
                unique=data.get("unique", [True] * len(groups)),
                assignment=data["assignment"],
                n_robots=int(data["n_robots"]),
                n_targets=int(data["n_targets"]),
                exact=bool(data.get("exact", True)),
                policy=str(data.get("policy", "")),
            )
        except (TypeError, ValueError) as exc:
            if isinstance(exc, PlanningError):
                raise
            raise PlanningError(f"plan has a malformed field: {exc}") from exc
