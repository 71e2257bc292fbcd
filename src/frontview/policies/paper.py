"""``"paper"``: the scheduler of Section IV.B, with its step-3 assignment rule as an option.

Every ``dT``: group the targets so each camera's view scores at least the
threshold (step 2), place one camera per group (eq. 4 with eq. 5; in a world
at free points that see the group) and give the goals to free robots (step 3)
by the ``assignment`` rule:

* ``greedy`` (default): the closest free robot, the next closest on a conflict
  (the paper's rule, :class:`~frontview.scheduling.GreedyRule`);
* ``hungarian``: the team's least total travel (:class:`~frontview.scheduling.HungarianRule`);
* ``energy``: distance plus ``energy_weight`` metres per joule of extra energy
  already used, least total cost (:class:`~frontview.scheduling.EnergyRule`),
  so the work rotates through the team (Section IV of the paper).

Options
-------
threshold : float
    Least acceptable evaluation of a group's view, in (0, 1]; default 0.5.
assignment : {"greedy", "hungarian", "energy"}
    Default ``"greedy"``.
energy_weight : float or None
    With ``assignment: energy`` only: metres per joule (>= 0; default 1).
hysteresis : float
    Relative margin in [0, 1) a switch of robots must win by; default 0.2.
hysteresis_distance : float
    Absolute margin, m (>= 0), a challenger must also win by; default 0.
group_hysteresis : float or None
    Step 2 with memory: keep the previous partition while it is feasible
    unless a fresh one saves a camera or beats its mean score by more than
    this margin (in [0, 1)) for ``group_patience`` steps; default None (regroup
    every step, the paper).
group_patience : int
    Default 3.
predict : {"off", "all", "arrivals"}
    Place each group for where it will be when its robot arrives: every
    served group (``all``, for ``goal_motion: hold``) or only those whose
    robot is new to them (``arrivals``, for ``goal_motion: extrapolate``);
    default ``off``.
lead_max : float
    Longest prediction, s; default 2.
reserve : float or None
    Battery share per tier: each tier a robot has used above the freshest
    costs ``reserve_distance`` metres in step 3 (greedy), so work rotates only
    to a fresher robot that close and low robots are used last; default None.
reserve_distance : float
    Default 1 m.
sleep : bool
    Released robots turn their camera off (the battery's ``sleep_power``);
    default False.
facing_slack : float or None
    A robot watching one target keeps its bearing from the
    target while that is within this angle, rad (in [0, pi/2]), of the
    optimal one, and only its distance is corrected: its goal is the optimum
    turned about the target onto the nearest bearing within the slack. Eq. (2)
    is flat at its optimum (an angle ``e`` off costs ``(1 - cos e) / 2``:
    2% at 0.3 rad) while eq. (1) is not, and the optimum of a random-walk
    target swings sideways with every turn of its heading. In a world, a
    turned goal that is not free or does not see its target is left at the
    optimum (which is). Default None (the optimum).
orbit_step : float or None
    A robot watching one target moves round it toward the
    optimal bearing (or the ``facing_slack`` window) by at most this angle
    per planning step, rad (in (0, pi]): its goal is on its own bearing from
    the target, turned by at most ``orbit_step``, at the optimal distance.
    When the optimum jumps round the target (a random walk reflected at a
    wall faces about), the robot keeps eq. (1) at its peak and eq. (2) rises
    on the way, instead of crossing the target at an evaluation near 0. In a
    world as for ``facing_slack``. Default None (the goal is the optimum, or
    its ``facing_slack`` turn).
standby : bool
    Free robots wait where a served lone target's optimum would be if the
    target turned round (:func:`standby_goals`, in a world a free point that
    sees the target), one per target by least total travel, so a target that
    turns about is handed to a robot already in front of it. Standing by
    keeps those robots awake and driving; default False.

Presets
-------
:data:`PRESETS` names option sets measured on the benchmark suite
(``frontview compare --suite v1``) as policy specs for ``--policies``:

* ``stable``: assignment and grouping hysteresis; about a third of the
  paper's handoffs on ``open-crowded`` for 7% more cameras.
* ``calm``: as ``stable``, but held groups never merge (``threshold +
  group_hysteresis`` is 1) and a fresh partition must win for 500 s: under
  one handoff per target per minute on the crowded members and a higher mean
  evaluation, for about 45% more cameras than the paper's (``open-crowded``:
  96 against 67). Shared cameras are what churn: on random-walk targets a
  group formed at a score of 0.9 breaks after 6 s on average, and each
  shared camera costs a handoff when it forms and one when it breaks.
* ``calm-open``: ``calm`` with ``facing_slack=0.5`` (measured in the open
  plane).
* ``frontal``: a camera per target (``threshold=0.95``: only near-perfect
  shared views; held groups never merge), with ``facing_slack=0.15``,
  ``orbit_step=0.35`` and ``standby=true``: on suite ``v2`` (the ``pursuit``
  controller) an efficiency of about 0.92 on ``open-few-slow``, 0.94 on
  ``open-crowded`` and 0.9 on the world members, at the highest mean
  evaluation. It uses about as many cameras as ``nearest``, and standby
  robots stay awake and drive (about 1.5 times the paper's energy), so it is
  not for battery-limited teams. With ``threshold`` this high, the trace's
  coverage counts only views of 0.95 and more.
* ``endurance``: ``stable`` with a fine battery reserve (tiers of 10%, half
  a metre each), sleeping released robots and ``facing_slack=0.5``: the first
  battery runs out about 1.75 times later than with closest-robot assignment
  (``nearest:sleep=true``), at a higher mean evaluation, because robots
  drive less.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._validate import FloatArray
from ..errors import PlanningError
from ..scheduling import Plan, Planner
from ..scheduling.assignment import ASSIGNMENT_RULES, make_assignment_rule
from ..scheduling.grouping import as_targets
from ..scheduling.memory import check_memory_fields
from ..world.visibility import evaluate_visible
from .base import TeamPlan
from .context import PolicyContext
from .registry import register_policy

__all__ = ["PRESETS", "PaperOptions", "PaperPolicy", "slack_goals"]


PRESETS: dict[str, str] = {
    "stable": "paper:hysteresis_distance=0.3:group_hysteresis=0.2:group_patience=10",
    "calm": "paper:hysteresis_distance=0.3:group_hysteresis=0.5:group_patience=1000",
    "calm-open": ("paper:hysteresis_distance=0.3:group_hysteresis=0.5:group_patience=1000:"
                  "facing_slack=0.5"),
    "frontal": ("paper:threshold=0.95:hysteresis_distance=0.3:group_hysteresis=0.05:"
                "group_patience=1000:facing_slack=0.15:orbit_step=0.35:standby=true"),
    "endurance": ("paper:hysteresis_distance=0.3:group_hysteresis=0.2:group_patience=10:"
                  "reserve=0.1:reserve_distance=0.5:sleep=true:facing_slack=0.5"),
}
"""Named option sets of ``"paper"`` as policy specs (see the module docstring)."""


@dataclass(frozen=True, kw_only=True)
class PaperOptions:
    """Options of ``"paper"`` (see the module docstring).

    Examples
    --------
    >>> PaperOptions(assignment="hungarian", energy_weight=0.2)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: PaperOptions.energy_weight is only used with assignment: ...
    """

    threshold: float = 0.5
    assignment: str = "greedy"
    energy_weight: float | None = None
    hysteresis: float = 0.2
    hysteresis_distance: float = 0.0
    group_hysteresis: float | None = None
    group_patience: int = 3
    predict: str = "off"
    lead_max: float = 2.0
    reserve: float | None = None
    reserve_distance: float = 1.0
    sleep: bool = False
    facing_slack: float | None = None
    orbit_step: float | None = None
    standby: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.assignment, str) or self.assignment not in ASSIGNMENT_RULES:
            close = difflib.get_close_matches(str(self.assignment), ASSIGNMENT_RULES.names(), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise PlanningError(
                f"PaperOptions.assignment must be one of {', '.join(ASSIGNMENT_RULES.names())}, "
                f"got {self.assignment!r}{hint}")
        w = self.energy_weight
        if w is not None:
            if self.assignment != "energy":
                raise PlanningError(
                    "PaperOptions.energy_weight is only used with assignment: energy, "
                    f"got assignment {self.assignment!r}")
            if (not isinstance(w, (int, float)) or isinstance(w, bool) or not math.isfinite(w)
                    or w < 0):
                raise PlanningError(f"PaperOptions.energy_weight must be >= 0, got {w!r}")
        for name, value, ok, want in (
            ("threshold", self.threshold, lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
            ("hysteresis", self.hysteresis, lambda v: 0.0 <= v < 1.0, "in [0, 1)"),
        ):
            if (not isinstance(value, (int, float)) or isinstance(value, bool)
                    or not math.isfinite(value) or not ok(value)):
                raise PlanningError(f"PaperOptions.{name} must be {want}, got {value!r}")
        _check_memory(self)


@register_policy
@dataclass(frozen=True, kw_only=True)
class PaperPolicy(Planner):
    """The paper's scheduler as a registered policy: a :class:`~frontview.scheduling.Planner`.

    Besides the planner's fields: ``facing_slack``, ``orbit_step`` and
    ``standby`` (the options of the module docstring), and ``region`` and
    ``region_clearance``, the world (a :class:`~frontview.world.Region`, or
    None for the open plane) and robot clearance that turned goals are
    checked against (:meth:`from_context` sets them).

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> ctx = PolicyContext(spec=ViewSpec(0.6, 0.12))
    >>> PaperPolicy.from_context(ctx, PaperOptions(assignment="hungarian")).policy.name
    'hungarian'
    """

    name: ClassVar[str] = "paper"
    summary: ClassVar[str] = ("the paper's scheduler: grouping, eq. (4) placement, assignment "
                              "rule (greedy: closest free robot)")
    Options: ClassVar[type] = PaperOptions

    facing_slack: float | None = None
    orbit_step: float | None = None
    standby: bool = False
    region: Any = None
    region_clearance: float = 0.0

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_turning("PaperPolicy", self, "None")

    @classmethod
    def from_context(cls, context: PolicyContext, options: Any) -> PaperPolicy:
        """The planner for ``context``, placing in its world."""
        extra = {} if options.energy_weight is None else {"weight": float(options.energy_weight)}
        if options.predict != "off" and context.max_speeds is None:
            raise PlanningError("PaperOptions.predict needs the robots' top speeds "
                                "(PolicyContext.max_speeds)")
        if options.reserve is not None and context.capacities is None:
            raise PlanningError("PaperOptions.reserve needs the robots' batteries "
                                "(PolicyContext.capacities)")
        return cls(context.spec, threshold=options.threshold,
                   assignment=make_assignment_rule(options.assignment, **extra),
                   hysteresis=options.hysteresis,
                   hysteresis_distance=options.hysteresis_distance, placer=context.placer,
                   group_hysteresis=options.group_hysteresis,
                   group_patience=options.group_patience, predict=options.predict,
                   lead_max=options.lead_max, robot_speed=context.max_speeds,
                   plan_dt=context.plan_dt, reserve=options.reserve,
                   reserve_distance=options.reserve_distance, capacity=context.capacities,
                   sleep=options.sleep, facing_slack=options.facing_slack,
                   orbit_step=options.orbit_step, standby=options.standby,
                   region=context.world, region_clearance=context.clearance)

    def plan(
        self,
        robots: Any,
        targets: Any,
        *,
        available: Any = None,
        energy_used: Any = None,
        previous: Plan | None = None,
    ) -> Plan:
        """:meth:`Planner.plan`; with ``facing_slack`` or ``orbit_step``, single-target
        goals turned toward their robots (:func:`slack_goals`); with ``standby``, a
        :class:`~frontview.policies.base.TeamPlan` whose free robots wait behind the
        served lone targets (:func:`standby_goals`)."""
        plan = super().plan(robots, targets, available=available, energy_used=energy_used,
                            previous=previous)
        if not plan.groups:
            return plan
        pos = np.asarray(robots, dtype=np.float64)[:, :2]
        tgt = as_targets(targets)
        if self.facing_slack is not None or self.orbit_step is not None:
            goals = slack_goals(plan, pos, tgt, float(self.facing_slack or 0.0),
                                orbit=self.orbit_step)
            if self.region is not None:
                goals = _keep_placeable(plan, goals, tgt, self.spec, self.region,
                                        self.region_clearance)
            plan = dataclasses.replace(plan, goals=goals)
        if not self.standby:
            return plan
        free = (np.ones(plan.n_robots, dtype=bool) if available is None
                else np.asarray(available, dtype=bool))
        hold = standby_goals(plan, pos, tgt, free, place=self._place)
        return TeamPlan.from_plan(plan, hold)


def slack_goals(plan: Plan, robots: FloatArray, targets: FloatArray, slack: float,
                orbit: float | None = None) -> FloatArray:
    """``plan.goals`` with each served single-target goal turned about its target onto the
    bearing of its robot, by at most ``slack`` rad (see ``facing_slack``); with
    ``orbit``, onto the robot's bearing turned toward that by at most ``orbit`` rad
    (see ``orbit_step``).

    Examples
    --------
    A target at the origin facing +y has its optimum at (0, 2); a robot at
    (2, 2) bears 45 degrees off it, so with a slack of 0.5 rad the goal turns
    by 0.5 rad toward it, at the same distance:

    >>> p = Plan(groups=((0,),), goals=[[0.0, 2.0]], scores=[1.0], unique=[True],
    ...          assignment=[0], n_robots=1, n_targets=1)
    >>> slack_goals(p, np.array([[2.0, 2.0]]), np.array([[0.0, 0.0, np.pi / 2]]), 0.5).round(4)
    array([[0.9589, 1.7552]])
    >>> slack_goals(p, np.array([[0.1, 2.0]]), np.array([[0.0, 0.0, np.pi / 2]]), 0.5).round(4)
    array([[0.0999, 1.9975]])

    A robot at (2, -2), 135 degrees round from the optimum, orbits: its goal is
    on its own bearing (-45 degrees) turned 0.5 rad toward the optimum:

    >>> slack_goals(p, np.array([[2.0, -2.0]]), np.array([[0.0, 0.0, np.pi / 2]]), 0.0,
    ...             orbit=0.5).round(4)
    array([[ 1.9191, -0.5631]])
    """
    goals = np.array(plan.goals, dtype=np.float64, copy=True)
    rows = _served_singletons(plan)
    if rows.size == 0:
        return goals
    tgt = targets[[plan.groups[i][0] for i in rows], :2]
    offset = goals[rows] - tgt
    bearing = robots[plan.assignment[rows]] - tgt
    radius = np.hypot(offset[:, 0], offset[:, 1])
    best = np.arctan2(offset[:, 1], offset[:, 0])
    off = np.angle(np.exp(1j * (np.arctan2(bearing[:, 1], bearing[:, 0]) - best)))
    # a robot on its target has no bearing: keep the optimum
    off = np.where(np.hypot(bearing[:, 0], bearing[:, 1]) > 0, off, 0.0)
    turn = best + np.clip(off, -slack, slack)
    if orbit is not None:
        # from the robot's own bearing, at most ``orbit`` toward the slack window
        turn = best + off - np.clip(off - np.clip(off, -slack, slack), -orbit, orbit)
    goals[rows] = tgt + radius[:, None] * np.column_stack([np.cos(turn), np.sin(turn)])
    return goals


def _served_singletons(plan: Plan) -> np.ndarray:
    """Indices of the plan's one-target groups that have a robot."""
    sizes = np.fromiter((len(g) for g in plan.groups), dtype=np.int64, count=len(plan.groups))
    return np.flatnonzero((sizes == 1) & (plan.assignment >= 0))


def _keep_placeable(plan: Plan, goals: FloatArray, targets: FloatArray, spec: Any,
                    region: Any, clearance: float) -> FloatArray:
    """``goals`` where they are free and see their group; the plan's own elsewhere."""
    moved = np.flatnonzero(np.any(goals != plan.goals, axis=1))
    if moved.size == 0:
        return goals
    out = goals.copy()
    who = np.array([plan.groups[i][0] for i in moved])  # turned goals serve one target
    ok = np.asarray(region.is_free(goals[moved], clearance=clearance), dtype=bool)
    ok &= np.asarray(evaluate_visible(goals[moved], targets[who], spec, region)) > 0
    out[moved[~ok]] = plan.goals[moved[~ok]]
    return out


def standby_goals(plan: Plan, robots: FloatArray, targets: FloatArray, available: Any, *,
                  place: Any) -> FloatArray:
    """Goals of the free robots: each at the optimum of a served lone target turned round.

    A served single-target group gets at most one spare robot, by least total
    travel (:func:`scipy.optimize.linear_sum_assignment`; spares left over, or
    groups left without one, when the counts differ). The spot is eq. (4) for
    the target with its heading turned by pi, from ``place`` (a ``(B, n, 3) ->``
    :class:`~frontview.placement.PlacementBatch` function: the planner's own,
    so in a world it is free and sees the target).

    Returns
    -------
    ndarray, shape (M, 2)
        A :class:`~frontview.policies.base.TeamPlan` ``hold``: the spares' spots,
        NaN for every other robot.

    Examples
    --------
    A target at the origin facing +y, served by robot 0: the free robot 2
    waits 0.6 m behind it, robot 1 (unavailable) gets nothing:

    >>> from frontview import ViewSpec
    >>> from frontview.placement import optimal_positions
    >>> p = Plan(groups=((0,),), goals=[[0.0, 0.6]], scores=[1.0], unique=[True],
    ...          assignment=[0], n_robots=3, n_targets=1)
    >>> place = lambda g: optimal_positions(g, ViewSpec(0.6, 0.12))
    >>> standby_goals(p, np.zeros((3, 2)), np.array([[0.0, 0.0, np.pi / 2]]),
    ...               np.array([True, False, True]), place=place).round(6) + 0.0
    array([[ nan,  nan],
           [ nan,  nan],
           [ 0. , -0.6]])
    """
    hold = np.full((plan.n_robots, 2), np.nan)
    free = np.array(available, dtype=bool, copy=True)
    free[plan.assignment[plan.assignment >= 0]] = False
    spares = np.flatnonzero(free)
    rows = _served_singletons(plan)
    if spares.size == 0 or rows.size == 0:
        return hold
    turned = np.array(targets[[plan.groups[i][0] for i in rows]], dtype=np.float64)
    turned[:, 2] += math.pi
    spots = np.asarray(place(turned[:, None, :]).positions, dtype=np.float64)
    cost = np.hypot(robots[spares, None, 0] - spots[None, :, 0],
                    robots[spares, None, 1] - spots[None, :, 1])
    r, c = linear_sum_assignment(cost)
    hold[spares[r]] = spots[c]
    return hold


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_memory(options: PaperOptions) -> None:
    check_memory_fields(options, "PaperOptions", "null")
    v = options.hysteresis_distance
    if not _number(v) or v < 0:
        raise PlanningError(f"PaperOptions.hysteresis_distance must be >= 0, got {v!r}")
    _check_turning("PaperOptions", options, "null")


def _check_turning(owner: str, obj: Any, none: str) -> None:
    """``facing_slack``, ``orbit_step`` and ``standby`` of ``obj`` (options or policy)."""
    fs = obj.facing_slack
    if fs is not None and not (_number(fs) and 0.0 <= fs <= 0.5 * math.pi):
        raise PlanningError(f"{owner}.facing_slack must be in [0, pi/2] or {none}, got {fs!r}")
    step = obj.orbit_step
    if step is not None and not (_number(step) and 0.0 < step <= math.pi):
        raise PlanningError(f"{owner}.orbit_step must be in (0, pi] or {none}, got {step!r}")
    if not isinstance(obj.standby, bool):
        raise PlanningError(f"{owner}.standby must be true or false, got {obj.standby!r}")
