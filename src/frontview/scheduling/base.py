"""The result of one planning step: :class:`Plan`.

A plan is what the scheduler of Section IV.B decides every ``dT``: which targets
share a camera (step 2), where each camera should stand, and which robot goes
there (step 3). Robots without a task are *released* (the simulator stops them).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validate import FloatArray
from ..errors import PlanningError

__all__ = ["MAX_PLAN_SIZE", "Plan"]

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
    sleep_released : bool
        True when the policy turns released robots off (camera off, the
        battery's ``sleep_power`` instead of its ``idle_power``); default False.
    carry : object
        What the policy remembers for its next step (its own business: the
        planner keeps the targets it saw and its grouping streak here); not
        compared, not serialised. Default None.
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
    sleep_released: bool = False
    carry: Any = field(default=None, compare=False)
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

        Every field is checked before anything is allocated: counts are integers
        in ``[0, MAX_PLAN_SIZE]``, group entries integers in ``[0, n_targets)``,
        goals and scores finite numbers.

        Raises
        ------
        PlanningError
            If a required key is missing or a field is malformed or inconsistent;
            the message names the field (``plan.groups[1][0]``) and its value.

        Examples
        --------
        >>> try:
        ...     Plan.from_dict({"groups": [[0]], "goals": [[0, 2]], "scores": [1.0],
        ...                     "assignment": [0], "n_robots": 10**12, "n_targets": 1})
        ... except PlanningError as exc:
        ...     print(exc)
        plan.n_robots must be an integer in [0, 1000000], got 1000000000000
        """
        if not isinstance(data, Mapping):
            raise PlanningError(f"plan must be an object, got {_show(data)}")
        required = ("groups", "goals", "scores", "assignment", "n_robots", "n_targets")
        missing = [k for k in required if k not in data]
        if missing:
            raise PlanningError(f"plan is missing key(s) {missing}")
        n_robots = _count(data["n_robots"], "plan.n_robots")
        n_targets = _count(data["n_targets"], "plan.n_targets")
        groups = _list(data["groups"], "plan.groups")
        n_groups = len(groups)
        if n_groups > max(n_targets, 0):
            raise PlanningError(
                f"plan.groups has {n_groups} groups for {n_targets} targets"
            )
        parsed = []
        for g, members in enumerate(groups):
            row = _list(members, f"plan.groups[{g}]")
            parsed.append(tuple(_index(t, f"plan.groups[{g}][{i}]", n_targets)
                                for i, t in enumerate(row)))
        goals = _list(data["goals"], "plan.goals", length=n_groups)
        goal_rows = []
        for g, p in enumerate(goals):
            point = _list(p, f"plan.goals[{g}]", length=2)
            goal_rows.append([_real(v, f"plan.goals[{g}][{i}]") for i, v in enumerate(point)])
        scores = [_real(v, f"plan.scores[{g}]")
                  for g, v in enumerate(_list(data["scores"], "plan.scores", length=n_groups))]
        unique_raw = data.get("unique", [True] * n_groups)
        unique = []
        for g, v in enumerate(_list(unique_raw, "plan.unique", length=n_groups)):
            if not isinstance(v, (bool, np.bool_)):
                raise PlanningError(f"plan.unique[{g}] must be true or false, got {_show(v)}")
            unique.append(bool(v))
        assignment = [
            _index(v, f"plan.assignment[{g}]", n_robots, allow_none=True)
            for g, v in enumerate(_list(data["assignment"], "plan.assignment", length=n_groups))
        ]
        exact = data.get("exact", True)
        if not isinstance(exact, (bool, np.bool_)):
            raise PlanningError(f"plan.exact must be true or false, got {_show(exact)}")
        policy = data.get("policy", "")
        if not isinstance(policy, str):
            raise PlanningError(f"plan.policy must be a string, got {_show(policy)}")
        return cls(
            groups=tuple(parsed),
            goals=np.asarray(goal_rows, dtype=np.float64).reshape(n_groups, 2),
            scores=np.asarray(scores, dtype=np.float64),
            unique=np.asarray(unique, dtype=bool),
            assignment=np.asarray(assignment, dtype=np.int64),
            n_robots=n_robots,
            n_targets=n_targets,
            exact=bool(exact),
            policy=policy,
        )


MAX_PLAN_SIZE = 1_000_000
"""Most robots and targets a plan read by :meth:`Plan.from_dict` may name."""


def _show(value: Any) -> str:
    from .._validate import shown

    return shown(value)


def _list(value: Any, name: str, *, length: int | None = None) -> list[Any]:
    if isinstance(value, tuple):
        value = list(value)
    if not isinstance(value, list):
        raise PlanningError(f"{name} must be a list, got {_show(value)}")
    if length is not None and len(value) != length:
        raise PlanningError(f"{name} must have {length} entries, got {len(value)}")
    return value


def _integer(value: Any) -> int | None:
    """``value`` as an int if it is an integer (or an integral float), else None."""
    if isinstance(value, (bool, np.bool_)):
        return None
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)) and math.isfinite(value) and value == int(value):
        return int(value)
    return None


def _count(value: Any, name: str) -> int:
    n = _integer(value)
    if n is None or not 0 <= n <= MAX_PLAN_SIZE:
        raise PlanningError(
            f"{name} must be an integer in [0, {MAX_PLAN_SIZE}], got {_show(value)}"
        )
    return n


def _index(value: Any, name: str, n: int, *, allow_none: bool = False) -> int:
    i = _integer(value)
    low = -1 if allow_none else 0
    if i is None or not low <= i < n:
        what = f"-1 or an integer in [0, {n})" if allow_none else f"an integer in [0, {n})"
        raise PlanningError(f"{name} must be {what}, got {_show(value)}")
    return i


def _real(value: Any, name: str) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )
    try:
        number = float(value) if ok else math.nan
    except OverflowError:
        number = math.nan
    if not math.isfinite(number):
        raise PlanningError(f"{name} must be a finite number, got {_show(value)}")
    return number
