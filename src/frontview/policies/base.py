"""What every team policy shares: the :class:`Policy` interface and :class:`TeamPlan`.

A *policy* decides every ``dT`` which robot observes which targets and where
each robot should go. The simulator asks only for ``policy.plan(robots,
targets, *, available, energy_used, previous)`` and reads the returned
:class:`~frontview.scheduling.Plan` through ``robot_goals()`` and
``observer()``. The paper's scheduler (:class:`frontview.scheduling.Planner`,
registered as ``paper``) is such a policy; the baselines of
:mod:`frontview.policies` are others.

A plain :class:`~frontview.scheduling.Plan` gives goals only to the robots
serving a group, and the simulator stops the others. Baselines whose robots
move without observing (A-CMOMMT robots repelled by teammates, static cameras
still driving to their stations) return a :class:`TeamPlan`, whose ``hold``
gives such robots a goal too. Keeping this in the plan, not in the simulator,
is what lets one simulator run every policy.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np

from .._validate import FloatArray, as_points
from ..errors import InputShapeError, PlanningError
from ..evaluation import ViewSpec, evaluate
from ..scheduling import Plan
from ..scheduling.grouping import as_targets

__all__ = [
    "Policy",
    "PolicyInputs",
    "TeamPlan",
    "front_positions",
    "plan_from_observer",
    "policy_inputs",
]


@runtime_checkable
class Policy(Protocol):
    """The interface of a team policy: one :meth:`plan` call per ``dT``.

    :class:`frontview.scheduling.Planner` and every policy of
    :func:`frontview.policies.make_policy` satisfy it;
    :func:`frontview.testing.check_policy` checks a new one.
    """

    def plan(
        self,
        robots: Any,
        targets: Any,
        *,
        available: Any = None,
        energy_used: Any = None,
        previous: Plan | None = None,
    ) -> Plan:
        """Plan one step.

        Parameters
        ----------
        robots : array_like, shape (M, >=2)
            Robot positions in the first two columns (heading and pan may follow).
        targets : array_like, shape (K, 3)
            Estimated target poses ``(x, y, phi)``.
        available : array_like of bool, shape (M,), optional
            False for robots that cannot work (empty battery); default all True.
        energy_used : array_like, shape (M,), optional
            Energy each robot has used so far, J; default zeros.
        previous : Plan, optional
            The plan this policy returned at the previous step.
        """
        ...


def _frozen(arr: np.ndarray) -> np.ndarray:
    out = np.array(arr, copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, repr=False)
class TeamPlan(Plan):
    """A :class:`~frontview.scheduling.Plan` that can also move robots without a group.

    Attributes
    ----------
    hold : ndarray, shape (M, 2)
        Goal of each robot that serves no group (NaN rows: stop, as in a plain
        plan). Rows of robots that serve a group are ignored: their goal is
        their group's.

    Examples
    --------
    >>> plan = TeamPlan(groups=((0,),), goals=[[0.0, 2.0]], scores=[1.0], unique=[True],
    ...                 assignment=[1], n_robots=3, n_targets=1,
    ...                 hold=[[5.0, 5.0], [9.0, 9.0], [np.nan, np.nan]])
    >>> plan
    TeamPlan(G=1, served=1, released=2, unobserved=0, policy='')
    >>> plan.robot_goals()  # robot 1 serves the group; robot 0 holds; robot 2 stops
    array([[ 5.,  5.],
           [ 0.,  2.],
           [nan, nan]])
    """

    hold: Any = None

    def __post_init__(self) -> None:
        super().__post_init__()
        m = self.n_robots
        if self.hold is None:
            hold = np.full((m, 2), np.nan)
        else:
            try:
                hold = np.asarray(self.hold, dtype=np.float64)
            except (TypeError, ValueError) as exc:
                raise PlanningError(f"TeamPlan.hold must be numbers, got {self.hold!r}") from exc
            if hold.shape != (m, 2):
                raise PlanningError(
                    f"TeamPlan.hold must have shape ({m}, 2) (one row per robot), "
                    f"got {hold.shape}"
                )
            nan_rows = np.isnan(hold)
            if np.any(nan_rows[:, 0] != nan_rows[:, 1]) or np.any(np.isinf(hold)):
                raise PlanningError(
                    "TeamPlan.hold rows must be finite points or all-NaN (stop), "
                    f"got {hold.tolist()}"
                )
        object.__setattr__(self, "hold", _frozen(hold))

    def __repr__(self) -> str:
        return "Team" + super().__repr__()

    @classmethod
    def from_plan(cls, plan: Plan, hold: Any) -> TeamPlan:
        """``plan`` (its every field) with the robots without a group sent to ``hold``.

        Examples
        --------
        >>> base = Plan(groups=((0,),), goals=[[0.0, 2.0]], scores=[1.0], unique=[True],
        ...             assignment=[1], n_robots=2, n_targets=1, policy="demo")
        >>> TeamPlan.from_plan(base, [[5.0, 5.0], [np.nan, np.nan]]).robot_goals()
        array([[5., 5.],
               [0., 2.]])
        """
        return cls(**{f.name: getattr(plan, f.name) for f in fields(plan) if f.init},
                   hold=hold)

    def robot_goals(self) -> FloatArray:
        """Goal of every robot, shape (M, 2): its group's, else its ``hold`` row."""
        out = super().robot_goals()
        idle = np.isnan(out[:, 0])
        out[idle] = self.hold[idle]
        return out

    def to_dict(self) -> dict[str, Any]:
        """:meth:`Plan.to_dict` plus ``hold`` (None for rows that stop)."""
        out = super().to_dict()
        out["hold"] = [None if np.isnan(p[0]) else [float(p[0]), float(p[1])]
                       for p in self.hold]
        return out


class PolicyInputs(NamedTuple):
    """Validated :meth:`Policy.plan` arguments (see :func:`policy_inputs`)."""

    robots: FloatArray
    targets: FloatArray
    available: np.ndarray
    energy_used: FloatArray
    previous: Plan | None


def policy_inputs(
    robots: Any, targets: Any, available: Any, energy_used: Any, previous: Any
) -> PolicyInputs:
    """Check the arguments of :meth:`Policy.plan` as :class:`~frontview.scheduling.Planner` does.

    Parameters
    ----------
    robots : array_like, shape (M, >=2)
        Only the first two columns are kept.
    targets : array_like, shape (K, 3)
    available : array_like of bool, shape (M,), or None (all True)
    energy_used : array_like, shape (M,), or None (zeros)
        Finite and >= 0.
    previous : Plan or None
        A previous plan for other M or K is ignored (returned as None).

    Raises
    ------
    InputShapeError, NonFiniteError, PlanningError

    Examples
    --------
    >>> policy_inputs([[0, 0, 1.0]], [[1, 1, 0]], None, None, None).available
    array([ True])
    >>> policy_inputs([[0, 0]], [[1, 1, 0]], [True, False], None, None)
    Traceback (most recent call last):
    ...
    frontview.errors.InputShapeError: available must have shape (1,) (one flag per robot), got (2,)
    """
    arr = np.asarray(robots, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] < 2 or arr.shape[0] == 0:
        raise InputShapeError(f"robots must have shape (M, >=2) with M >= 1, got {arr.shape}")
    pos = np.array(as_points(arr[:, :2], "robots", 2))
    m = pos.shape[0]
    tgt = as_targets(targets)
    if available is None:
        avail = np.ones(m, dtype=bool)
    else:
        flags = np.asarray(available)
        if flags.shape != (m,):
            raise InputShapeError(
                f"available must have shape ({m},) (one flag per robot), got {flags.shape}"
            )
        if flags.dtype != bool and not (
            flags.dtype.kind in "iuf" and bool(np.all((flags == 0) | (flags == 1)))
        ):
            raise PlanningError(f"available must hold booleans, got {flags.tolist()!r}")
        avail = flags.astype(bool)
    if energy_used is None:
        energy = np.zeros(m)
    else:
        energy = np.asarray(energy_used, dtype=np.float64)
        if energy.shape != (m,):
            raise InputShapeError(
                f"energy_used must have shape ({m},) (one value per robot), got {energy.shape}"
            )
        if not np.all(np.isfinite(energy) & (energy >= 0)):
            raise PlanningError(f"energy_used must be finite and >= 0, got {energy.tolist()}")
    if previous is not None and not isinstance(previous, Plan):
        raise PlanningError(f"previous must be a Plan or None, got {type(previous).__name__}")
    if previous is not None and (previous.n_robots != m or previous.n_targets != tgt.shape[0]):
        previous = None
    return PolicyInputs(pos, tgt, avail, energy, previous)


def front_positions(targets: FloatArray, spec: ViewSpec) -> FloatArray:
    """Eq. (4) for single targets in closed form: ``d_opt`` straight in front, shape (K, 2).

    The facing term is 1 along the ray ``phi + facing_offset`` and eq. (1)
    peaks at ``d_opt`` (or is largest at ``max_range`` when that is shorter):
    :func:`frontview.placement.front_optima`, shared with
    :func:`frontview.optimal_position` and the planner.

    Examples
    --------
    >>> front_positions(np.array([[0.0, 0.0, np.pi / 2]]), ViewSpec(2.0, 0.4)).round(12)
    array([[0., 2.]])
    """
    from ..placement import front_optima  # the one closed form of eq. (4) for one target

    return front_optima(targets, spec)[0]


def plan_from_observer(
    observer: np.ndarray,
    robot_goals: FloatArray,
    targets: FloatArray,
    spec: ViewSpec,
    *,
    policy: str,
    hold: FloatArray | None = None,
    sleep: bool = False,
    carry: Any = None,
) -> TeamPlan:
    """A :class:`TeamPlan` from "robot observing each target" and "goal of each robot".

    Targets sharing an observer form one group (ordered by smallest target
    index); each unobserved target is a group of its own with no robot, whose
    goal is its single-target optimum (:func:`front_positions`). Scores are
    eq. (5) of each group at its goal. ``exact`` is False (baselines do not
    minimise the number of cameras) and ``unique`` True (not tested).

    Parameters
    ----------
    observer : ndarray of int, shape (K,)
        Robot observing each target, -1 for none; a robot may observe several.
    robot_goals : ndarray, shape (M, 2)
        Goal of each robot; only the rows of observing robots are used for groups.
    targets : ndarray, shape (K, 3)
    spec : ViewSpec
    policy : str
        Recorded as :attr:`Plan.policy`.
    hold : ndarray, shape (M, 2), optional
        Goals of robots that observe nothing (NaN: stop); default all stop.
    sleep : bool, optional
        :attr:`Plan.sleep_released`: released robots sleep; default False.
    carry : object, optional
        :attr:`Plan.carry`: the policy's memory for its next step.

    Examples
    --------
    Robot 1 watches targets 0 and 2; target 1 is unobserved:

    >>> tgt = np.array([[0.0, 0.0, np.pi / 2], [5.0, 0.0, 0.0], [0.2, 0.0, np.pi / 2]])
    >>> plan = plan_from_observer(np.array([1, -1, 1]), np.array([[0., 0.], [0.1, 0.6]]),
    ...                           tgt, ViewSpec(0.6, 0.12), policy="demo")
    >>> plan.groups, plan.assignment.tolist(), plan.goals[1].tolist()
    (((0, 2), (1,)), [1, -1], [5.6, 0.0])
    """
    k = targets.shape[0]
    m = robot_goals.shape[0]
    observer = np.asarray(observer, dtype=np.int64)
    # group key per target: its robot, or a key of its own when unobserved
    keys = np.where(observer >= 0, observer, m + np.arange(k))
    uniq, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")  # groups by their smallest target index
    rank = np.empty(order.size, dtype=np.int64)
    rank[order] = np.arange(order.size)
    group_of = rank[inverse.reshape(-1)]
    n_groups = order.size
    members = np.argsort(group_of, kind="stable")
    bounds = np.searchsorted(group_of[members], np.arange(n_groups + 1))
    groups = tuple(tuple(int(t) for t in members[bounds[g]:bounds[g + 1]])
                   for g in range(n_groups))
    robot = uniq[order]
    assignment = np.where(robot < m, robot, -1)
    own = front_positions(targets, spec)
    goals = np.empty((n_groups, 2))
    served = assignment >= 0
    goals[served] = robot_goals[assignment[served]]
    lone = ~served
    goals[lone] = own[members[bounds[:-1][lone]]]
    each = np.asarray(evaluate(goals[group_of], targets, spec), dtype=np.float64).reshape(-1)
    scores = np.ones(n_groups)
    np.multiply.at(scores, group_of, each)
    return TeamPlan(
        groups=groups, goals=goals, scores=scores, unique=np.ones(n_groups, dtype=bool),
        assignment=assignment, n_robots=m, n_targets=k, exact=False, policy=policy,
        hold=hold, sleep_released=bool(sleep), carry=carry,
    )
