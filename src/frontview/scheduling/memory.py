"""What the planner adds across steps: predicted goals and battery tiers.

* :func:`predicted_goals`: the paper places each camera for the targets'
  current poses, so a robot that needs ``tau`` seconds to get there arrives
  behind a moving group. With ``predict`` the group is placed for its poses
  ``tau`` later, ``tau`` the robot's intercept time (the least root of
  ``|goal + v tau - robot| = speed tau`` for the goal moving with the group's
  mean velocity ``v``, at most ``lead_max``), the velocity the difference of
  the last two estimates over ``plan_dt``.
* :class:`TieredRule`: step 3 with a battery reserve. Each robot's used battery
  share, in tiers of ``reserve``, costs ``reserve_distance`` metres per tier
  above the freshest free robot; matched greedily like the paper's rule. Work
  stays with a robot until it crosses a tier, and passes then only to a
  fresher robot within that many metres (rotation only when a fresh robot is
  close); robots that are low are used last.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..errors import PlanningError
from ._oracle import IntArray
from .assignment.base import AssignmentProblem, AssignmentRule
from .assignment.greedy import greedy_match
from .grouping import Grouping
from .stable import place_groups

__all__ = ["PREDICT_MODES", "TieredRule", "check_memory_fields", "check_memory_options",
           "predicted_goals"]

PREDICT_MODES = ("off", "all", "arrivals")
"""Which served groups :func:`predicted_goals` places ahead (see :class:`Planner`)."""


@dataclass(frozen=True, kw_only=True)
class TieredRule(AssignmentRule):
    """Distance plus ``weight`` metres per battery tier used above the freshest; greedy.

    ``energy_used`` of the problem holds the tiers (whole numbers).

    Examples
    --------
    Robot 0 is nearer but one tier lower than robot 1:

    >>> p = AssignmentProblem(distances=[[0.2], [0.9]], energy_used=[1.0, 0.0],
    ...                       incumbent=[0])
    >>> TieredRule(weight=1.0).assign(p)  # 0.8 * 1.2 = 0.96 against 0.9
    array([1])
    >>> TieredRule(weight=0.5).assign(p)  # 0.8 * 0.7 = 0.56 against 0.9
    array([0])
    """

    name = "tiered"
    reduction = "greedy"  # every cost is at least the distance: the near-robot proof holds
    weight: float = 1.0

    def cost(self, problem: AssignmentProblem) -> FloatArray:
        e = problem.energy_used
        extra = e - e.min() if e.size else e
        return problem.distances + self.weight * extra[:, None]

    def match(self, cost: FloatArray) -> IntArray:
        return greedy_match(cost)


def _per_robot(value: Any, m: int, name: str) -> FloatArray:
    arr = np.broadcast_to(np.asarray(value, dtype=np.float64), (m,)) if np.ndim(value) == 0 \
        else np.asarray(value, dtype=np.float64)
    if arr.shape != (m,):
        raise PlanningError(f"Planner.{name} must be one value or {m} (one per robot), "
                            f"got shape {arr.shape}")
    return arr


def _tiers(energy: FloatArray, capacity: Any, m: int, reserve: float) -> FloatArray:
    cap = _per_robot(capacity, m, "capacity")
    return np.floor(np.clip(energy / cap, 0.0, 1.0) / reserve)


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def check_memory_fields(obj: Any, owner: str, none: str) -> None:
    """Validate the memory options ``obj`` shares with the planner: grouping hysteresis and
    patience, prediction, sleep and reserve; messages name ``<owner>.<field>``, and ``none``
    is how the owner's users write no value (``None`` in Python, ``null`` in a file)."""
    gh = obj.group_hysteresis
    if gh is not None and not (_number(gh) and 0.0 <= gh < 1.0):
        raise PlanningError(f"{owner}.group_hysteresis must be in [0, 1) or {none}, got {gh!r}")
    gp = obj.group_patience
    if not isinstance(gp, int) or isinstance(gp, bool) or gp < 1:
        raise PlanningError(f"{owner}.group_patience must be an int >= 1, got {gp!r}")
    if obj.predict not in PREDICT_MODES:
        raise PlanningError(f"{owner}.predict must be one of {', '.join(PREDICT_MODES)}, "
                            f"got {obj.predict!r}")
    if not isinstance(obj.sleep, bool):
        raise PlanningError(f"{owner}.sleep must be true or false, got {obj.sleep!r}")
    r = obj.reserve
    if r is not None and not (_number(r) and 0.0 < r <= 1.0):
        raise PlanningError(f"{owner}.reserve must be in (0, 1] or {none}, got {r!r}")
    for name in ("lead_max", "reserve_distance"):
        v = getattr(obj, name)
        if not _number(v) or v < 0:
            raise PlanningError(f"{owner}.{name} must be >= 0, got {v!r}")


def check_memory_options(planner: Any) -> None:
    """Validate the planner's memory options; messages name ``Planner.<field>`` and the value."""
    check_memory_fields(planner, "Planner", "None")
    v = planner.plan_dt
    if not _number(v) or v <= 0:
        raise PlanningError(f"Planner.plan_dt must be > 0, got {v!r}")
    r = planner.reserve
    for name, needed in (("robot_speed", planner.predict != "off"), ("capacity", r is not None)):
        v = getattr(planner, name)
        if v is None:
            if needed:
                what = "predict" if name == "robot_speed" else "reserve"
                raise PlanningError(f"Planner.{what} needs Planner.{name} (the robots' "
                                    f"{'top speeds' if name == 'robot_speed' else 'batteries'})")
            continue
        arr = np.asarray(v, dtype=np.float64)
        if arr.ndim > 1 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise PlanningError(f"Planner.{name} must be > 0 (one value or one per robot), "
                                f"got {v!r}")


def _intercept(offset: FloatArray, vel: FloatArray, speed: FloatArray) -> FloatArray:
    """Least ``tau >= 0`` with ``|offset + vel tau| = speed tau`` (inf when the goal outruns)."""
    a = (vel**2).sum(axis=1) - speed**2
    b = 2.0 * (offset * vel).sum(axis=1)
    c = (offset**2).sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0))
        roots = np.stack([(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)], axis=1)
        linear = np.where(b < 0, -c / b, np.inf)  # a == 0: as fast as the goal
    roots = np.where(roots >= 0, roots, np.inf)
    ok = (b * b - 4.0 * a * c) >= 0
    tau = np.where(ok, roots.min(axis=1), np.inf)
    return np.where(np.abs(a) < 1e-12, linear, np.where(c == 0, 0.0, tau))


def predicted_goals(
    planner: Any, grouping: Grouping, assignment: IntArray, robots: FloatArray,
    targets: FloatArray, previous_targets: Any,
) -> FloatArray:
    """Goals of ``grouping`` placed for where each served group will be on its robot's arrival.

    ``assignment`` holds the robots to place for (-1: keep the goal). Unserved
    groups, groups of targets that did not move and the first step (no
    previous estimates, or another number of targets) keep their goals.
    """
    goals = np.array(grouping.goals, dtype=np.float64, copy=True)
    prev = None if previous_targets is None else np.asarray(previous_targets, dtype=np.float64)
    k, g = targets.shape[0], len(grouping.groups)
    if prev is None or prev.shape != targets.shape or g == 0:
        return goals
    vel = (targets[:, :2] - prev[:, :2]) / float(planner.plan_dt)
    sizes = np.fromiter((len(x) for x in grouping.groups), dtype=np.int64, count=g)
    members = np.fromiter((t for x in grouping.groups for t in x), dtype=np.int64,
                          count=int(sizes.sum()))
    group_of = np.empty(k, dtype=np.int64)
    group_of[members] = np.repeat(np.arange(g), sizes)
    gvel = np.stack([np.bincount(group_of, weights=vel[:, i], minlength=g) for i in (0, 1)],
                    axis=1) / sizes[:, None]
    served = assignment >= 0
    speed = _per_robot(planner.robot_speed, robots.shape[0], "robot_speed")
    rob = robots[np.maximum(assignment, 0), :2]
    spd = speed[np.maximum(assignment, 0)]
    tau = np.minimum(_intercept(goals - rob, gvel, spd), float(planner.lead_max))
    tau = np.where(served, tau, 0.0)
    moving = served & (np.hypot(gvel[:, 0], gvel[:, 1]) * tau > 1e-9)
    if not moving.any():
        return goals
    ahead_targets = np.array(targets, copy=True)
    ahead_targets[:, :2] += vel * tau[group_of][:, None]
    ids = np.flatnonzero(moving)
    new, _, _ = place_groups(tuple(grouping.groups[i] for i in ids), ahead_targets,
                             planner._place)
    goals[ids] = new
    return goals
