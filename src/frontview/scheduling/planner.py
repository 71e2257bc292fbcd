"""The scheduler of Section IV.B as one object: :class:`Planner`.

Every ``dT`` the simulator calls :meth:`Planner.plan` with the robots and the
estimated targets (step 1 happens elsewhere). The planner groups the targets
(step 2, :func:`~frontview.scheduling.grouping.group_targets`), places one
camera per group, assigns free robots to the goals (step 3, a policy from
:mod:`frontview.scheduling.assignment`, solved on the robots near the goals by
:func:`~frontview.scheduling.assignment.assign_nearby`, which gives the full
problem's answer) and releases the rest (step 4 is the controllers' job).

Short of robots, groups are served in :data:`PRIORITY` order and the targets of
the others are reported in :attr:`Plan.unobserved`.

The ``placer`` option swaps the placement of steps 2-3 (eq. 4 with eq. 5) for
another function with the signature of :func:`frontview.optimal_positions`,
e.g. the region-aware :func:`frontview.world.optimal_positions_in`: every
placement the grouping makes, singletons included, then comes from it, so the
groups, their goals, scores and uniqueness all follow the constrained search.
With that search the open-plane optima it starts from come from one compiled
climb per batch (:func:`frontview.placement._optimal_positions_compiled`), and
one-target groups skip the runner-up search (step 2 never reads their
uniqueness).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import sys
from collections.abc import Callable
from dataclasses import KW_ONLY, dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components

from .._validate import FloatArray, as_points
from ..errors import InputShapeError, PlanningError, UnknownNameError
from ..evaluation import ViewSpec
from ..placement import UNIQUE_RTOL, PlacementBatch, _optimal_positions_compiled, optimal_positions
from ._exact import EXACT_MAX, solve_blocks
from ._merge import merge_groups
from ._oracle import BoolArray, IntArray, Oracle, PairTable
from .assignment import AssignmentRule, assign_nearby, make_assignment_rule
from .base import Plan
from .grouping import Grouping, as_targets, group_targets, validate_grouping_options
from .memory import TieredRule, _tiers, check_memory_options, predicted_goals
from .stable import keep_groups

__all__ = ["PRIORITY", "Placer", "Planner", "incumbents"]

Placer = Callable[..., PlacementBatch]
"""A placement function: ``placer(targets (B, K, 3), spec, *, mask=(B, K) bool, unique_rtol)``
returning a :class:`~frontview.placement.PlacementBatch`, like
:func:`frontview.optimal_positions`."""

PRIORITY = (
    "groups with more targets first, then higher score, then lower group index "
    "(the group's position in Plan.groups)"
)


def _as_robots(robots: Any) -> FloatArray:
    try:
        arr = np.asarray(robots, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputShapeError(f"robots must be a numeric array of shape (M, >=2): {exc}") from None
    if arr.size == 0 and arr.ndim <= 2:
        return np.zeros((0, 2))
    if arr.ndim != 2 or arr.shape[1] < 2:
        raise InputShapeError(f"robots must have shape (M, >=2), got shape {arr.shape}")
    return as_points(arr, "robots", arr.shape[1])


def _as_flags(value: Any, m: int) -> BoolArray:
    if value is None:
        return np.ones(m, dtype=bool)
    arr = np.asarray(value)
    if arr.shape != (m,):
        raise InputShapeError(
            f"available must have shape ({m},) (one flag per robot), got shape {arr.shape}"
        )
    if arr.dtype != bool:
        ok = arr.dtype.kind in "iuf" and bool(np.all((arr == 0) | (arr == 1)))
        if not ok:
            raise PlanningError(f"available must hold booleans, got {arr.tolist()!r}")
    return arr.astype(bool)


def _as_energy(value: Any, m: int) -> FloatArray:
    if value is None:
        return np.zeros(m)
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise PlanningError(f"energy_used must be numbers, got {value!r}") from exc
    if arr.shape != (m,):
        raise InputShapeError(
            f"energy_used must have shape ({m},) (one value per robot), got shape {arr.shape}"
        )
    bad = np.flatnonzero(~np.isfinite(arr) | (arr < 0))
    if bad.size:
        i = int(bad[0])
        raise PlanningError(f"energy_used must be finite and >= 0, got {arr[i]} at index {i}")
    return arr


def incumbents(
    groups: tuple[tuple[int, ...], ...], previous: Plan, n_robots: int
) -> IntArray:
    """Robot that served each current group at the previous step, -1 for none.

    Current and previous groups are matched one to one maximising the number of
    shared targets (``linear_sum_assignment``); a group sharing no target with
    its match has no incumbent. Target indices are taken to name the same
    targets at both steps; indices beyond the current K, and robots beyond
    ``n_robots``, are ignored.

    Examples
    --------
    >>> prev = Plan(groups=((0, 1), (2,)), goals=[[0, 0], [1, 1]], scores=[1, 1],
    ...             unique=[True, True], assignment=[4, 2], n_robots=5, n_targets=3)
    >>> incumbents(((0,), (1, 2)), prev, 5)  # the one-to-one match sharing most targets
    array([4, 2])
    """
    g = len(groups)
    out = np.full(g, -1, dtype=np.int64)
    if g == 0 or not previous.groups:
        return out
    k = 1 + max(max(grp) for grp in groups)
    overlap = _overlap(groups, previous.groups, k)
    if not overlap.any():
        return out
    rows, cols = linear_sum_assignment(overlap, maximize=True)
    robot = previous.assignment[cols]
    ok = (overlap[rows, cols] > 0) & (robot >= 0) & (robot < n_robots)
    out[rows[ok]] = robot[ok]
    return out


def _overlap(
    groups: tuple[tuple[int, ...], ...], before: tuple[tuple[int, ...], ...], k: int
) -> FloatArray:
    """Shared targets (indices below ``k``) of each pair of groups, (len(groups), len(before)).

    Step 2 partitions the targets, so a target names one group on each side and
    the counts are one ``bincount`` of label pairs; groups that share targets
    take the sparse product of their indicator matrices.
    """
    g, h = len(groups), len(before)
    rows, cols = _members(groups, k)
    rows_b, cols_b = _members(before, k)
    cur = np.full(k, -1, dtype=np.int64)
    prev = np.full(k, -1, dtype=np.int64)
    cur[cols], prev[cols_b] = rows, rows_b
    if (np.bincount(cols, minlength=k).max(initial=0) > 1
            or np.bincount(cols_b, minlength=k).max(initial=0) > 1):
        a = csr_matrix((np.ones(cols.size), (rows, cols)), shape=(g, k))
        b = csr_matrix((np.ones(cols_b.size), (rows_b, cols_b)), shape=(h, k))
        return np.asarray((a @ b.T).todense())
    both = (cur >= 0) & (prev >= 0)
    counts = np.bincount(cur[both] * h + prev[both], minlength=g * h)
    return counts.reshape(g, h).astype(np.float64)


def _members(groups: tuple[tuple[int, ...], ...], k: int) -> tuple[IntArray, IntArray]:
    """Group and target index of every membership with a target index below ``k``."""
    sizes = np.fromiter((len(grp) for grp in groups), dtype=np.int64, count=len(groups))
    cols = np.fromiter((t for grp in groups for t in grp), dtype=np.int64, count=int(sizes.sum()))
    rows = np.repeat(np.arange(len(groups)), sizes)
    keep = cols < k
    return rows[keep], cols[keep]


@dataclass(frozen=True)
class Planner:
    """Sensor selection and scheduling of Section IV.B, one call per ``dT``.

    Parameters
    ----------
    spec : ViewSpec
        The evaluation model (eqs. 1-5).
    threshold : float, optional
        Minimum acceptable evaluation of a camera watching a group, in (0, 1];
        the paper uses 0.5.
    assignment : str or AssignmentRule, optional
        Step-3 policy: ``"greedy"`` (default, the paper's rule),
        ``"hungarian"``, ``"energy"``, or a policy instance with options
        (e.g. ``EnergyRule(weight=2.0)``).
    hysteresis : float, optional
        Relative margin in [0, 1): a robot keeps its group unless a switch
        saves more than this fraction of its cost (default 0.2).
    hysteresis_distance : float, optional
        Absolute margin added to the relative one, in metres (default 0).
    grouping : {"auto", "exact", "greedy"}, optional
        Step-2 method (see :func:`~frontview.scheduling.grouping.group_targets`).
    exact_limit : int, optional
        Largest cluster solved by exact search (default 8).
    unique_rtol : float, optional
        Uniqueness tolerance of the placement.
    placer : callable, optional
        Replaces :func:`frontview.optimal_positions` in every placement of
        steps 2-3, singletons included (see :data:`Placer`). For a region ``S``,
        ``functools.partial(frontview.world.optimal_positions_in, S,
        clearance=r)`` places cameras only at free points, ``r`` from every
        wall, that see every target of their group; groups whose constrained
        optimum is below ``threshold`` or not unique are split, as the paper's
        step 2 prescribes. Default None: the open plane.
    group_hysteresis : float or None, optional
        Step 2 with memory (:func:`~frontview.scheduling.stable.keep_groups`):
        the previous partition is kept while feasible unless a fresh one saves
        a camera, or beats its mean score by more than this margin, for
        ``group_patience`` consecutive steps. Default None: regroup from
        scratch every step (the paper).
    group_patience : int, optional
        Consecutive winning steps before a fresh partition is adopted (>= 1,
        default 3).
    predict : {"off", "all", "arrivals"}, optional
        Place each served group for where it will be when its robot arrives
        (:func:`~frontview.scheduling.memory.predicted_goals`): the targets'
        velocity estimated from the previous step's estimates (over
        ``plan_dt``), the travel time the robot's distance over its
        ``robot_speed``, at most ``lead_max``. ``"all"``: every served group
        (for goals held still between steps); ``"arrivals"``: only groups whose
        robot is new to them (for goals that move with their targets).
        Default ``"off"`` (goals for the current poses).
    lead_max : float, optional
        Longest prediction, s (>= 0, default 2).
    robot_speed : float or array_like (M,), optional
        Top speed of the robots, m/s (> 0); needed by ``predict``.
    plan_dt : float, optional
        Time between two calls, s (> 0, default 0.5): the velocity estimate's step.
    reserve : float or None, optional
        Battery share per *tier* (in (0, 1]): a robot is charged
        ``reserve_distance`` metres for every tier of its battery it has used
        more than the freshest free robot, so work passes to a fresher robot
        only when one is that close, and low robots are kept in reserve.
        Needs ``capacity``; replaces the ``assignment`` rule's cost by this
        tiered charge, matched greedily. Default None (off).
    reserve_distance : float, optional
        Metres per tier (>= 0, default 1).
    capacity : float or array_like (M,), optional
        Battery capacities, J (> 0).
    sleep : bool, optional
        Released robots turn their camera off (the battery's ``sleep_power``;
        :attr:`Plan.sleep_released`). Default False.

    Attributes
    ----------
    policy : AssignmentRule
        The resolved step-3 policy.

    Examples
    --------
    The first simulation of the paper, at a moment when one camera suffices:

    >>> planner = Planner(ViewSpec(2.0, 0.4), threshold=0.5)
    >>> targets = [[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]]
    >>> plan = planner.plan([[0.0, 3.0], [4.0, 0.0]], targets)
    >>> plan.groups, plan.assignment, plan.released
    (((0, 1),), array([0]), (1,))
    >>> Planner(ViewSpec(2.0, 0.4), threshold=-0.1)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: Planner.threshold must be in (0, 1], got -0.1
    """

    spec: ViewSpec
    _: KW_ONLY
    threshold: float = 0.5
    assignment: str | AssignmentRule = "greedy"
    hysteresis: float = 0.2
    hysteresis_distance: float = 0.0
    grouping: str = "auto"
    exact_limit: int = 8
    unique_rtol: float = UNIQUE_RTOL
    placer: Placer | None = None
    group_hysteresis: float | None = None
    group_patience: int = 3
    predict: str = "off"
    lead_max: float = 2.0
    robot_speed: Any = None
    plan_dt: float = 0.5
    reserve: float | None = None
    reserve_distance: float = 1.0
    capacity: Any = None
    sleep: bool = False
    policy: AssignmentRule = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.spec, ViewSpec):
            raise PlanningError(f"Planner.spec must be a ViewSpec, got {self.spec!r}")
        validate_grouping_options(
            "Planner", self.threshold, self.grouping, self.exact_limit, self.unique_rtol
        )
        for name, value, ok, want in (
            ("hysteresis", self.hysteresis, lambda v: 0.0 <= v < 1.0, "in [0, 1)"),
            ("hysteresis_distance", self.hysteresis_distance, lambda v: v >= 0.0, ">= 0"),
        ):
            if (
                not isinstance(value, (int, float))
                or isinstance(value, bool)
                or not math.isfinite(value)
                or not ok(value)
            ):
                raise PlanningError(f"Planner.{name} must be {want}, got {value!r}")
        check_memory_options(self)
        if self.placer is not None and not callable(self.placer):
            raise PlanningError(
                f"Planner.placer must be a placement function or None, got {self.placer!r}"
            )
        if isinstance(self.assignment, AssignmentRule):
            policy = self.assignment
        elif isinstance(self.assignment, str):
            try:
                policy = make_assignment_rule(self.assignment)
            except (PlanningError, UnknownNameError) as exc:
                raise PlanningError(f"Planner.assignment: {exc}") from None
        else:
            raise PlanningError(
                f"Planner.assignment must be a policy name or an AssignmentRule, "
                f"got {self.assignment!r}"
            )
        object.__setattr__(self, "policy", policy)

    def plan(
        self,
        robots: Any,
        targets: Any,
        *,
        available: Any = None,
        energy_used: Any = None,
        previous: Plan | None = None,
    ) -> Plan:
        """One planning step: group, place, assign, release.

        Parameters
        ----------
        robots : array_like, shape (M, >=2)
            Robot positions in the first two columns; further columns (heading,
            pan) are ignored.
        targets : array_like, shape (K, 3)
            Estimated target poses (x, y, phi).
        available : array_like of bool, shape (M,), optional
            False for robots that cannot take a task (empty battery). Default all.
        energy_used : array_like, shape (M,), optional
            Energy each robot has used so far (>= 0); the ``"energy"`` policy
            charges for it. Default zeros.
        previous : Plan, optional
            The previous step's plan, for hysteresis.

        Returns
        -------
        Plan

        Raises
        ------
        InputShapeError, NonFiniteError, PlanningError
            For inputs of the wrong shape, NaN or infinite entries, or invalid
            flags and energies.
        """
        pos = _as_robots(robots)
        m = pos.shape[0]
        tgt = as_targets(targets)
        avail = _as_flags(available, m)
        energy = _as_energy(energy_used, m)
        if previous is not None and not isinstance(previous, Plan):
            raise PlanningError(f"previous must be a Plan or None, got {type(previous).__name__}")
        if self.placer is None:
            grouping = group_targets(
                tgt, self.spec, threshold=self.threshold, method=self.grouping,
                exact_limit=self.exact_limit, unique_rtol=self.unique_rtol,
            )
        else:
            grouping = _group_with_placer(self, tgt)
        carry = previous.carry if previous is not None and isinstance(previous.carry, dict) \
            else {}
        streak = 0
        if self.group_hysteresis is not None:
            grouping, streak = keep_groups(
                grouping, previous, tgt, streak=int(carry.get("streak", 0)),
                threshold=float(self.threshold), margin=float(self.group_hysteresis),
                patience=int(self.group_patience), place=self._place, regroup=self._regroup,
                merge=lambda held: self._merge(tgt, held),
            )
        n_groups = len(grouping)
        assignment = np.full(n_groups, -1, dtype=np.int64)
        free = np.flatnonzero(avail)
        n_serve = min(n_groups, free.size)
        if n_serve:
            sizes = np.fromiter((len(g) for g in grouping.groups), dtype=np.int64)
            order = np.lexsort((np.arange(n_groups), -grouping.scores, -sizes))
            served = np.sort(order[:n_serve])
            held = np.full(n_groups, -1, dtype=np.int64)
            if previous is not None:
                held = incumbents(grouping.groups, previous, m)
            row_of = np.full(m, -1, dtype=np.int64)
            row_of[free] = np.arange(free.size)
            held = held[served]
            inc_rows = np.where(held >= 0, row_of[np.maximum(held, 0)], -1)
            rule, charged = self.policy, energy[free]
            if self.reserve is not None:
                rule = TieredRule(weight=float(self.reserve_distance))
                charged = _tiers(energy, self.capacity, m, float(self.reserve))[free]
            rows = assign_nearby(
                rule, pos[free, :2], grouping.goals[served], charged, inc_rows,
                hysteresis=float(self.hysteresis),
                hysteresis_distance=float(self.hysteresis_distance),
            )
            assignment[served] = free[rows]
        goals = grouping.goals
        if self.predict != "off":
            # "arrivals": a robot that keeps its group is tracking it (a simulator that
            # moves goals with their targets feeds that forward); only newcomers lead
            arriving = assignment >= 0
            if previous is not None and self.predict == "arrivals":
                arriving &= assignment != incumbents(grouping.groups, previous, m)
            goals = predicted_goals(self, grouping, np.where(arriving, assignment, -1), pos, tgt,
                                    carry.get("targets"))
        return Plan(
            groups=grouping.groups,
            goals=goals,
            scores=grouping.scores,
            unique=grouping.unique,
            assignment=assignment,
            n_robots=m,
            n_targets=tgt.shape[0],
            exact=grouping.exact,
            policy=self.policy.name,
            sleep_released=bool(self.sleep),
            carry={"streak": streak, "targets": tgt},
        )

    def _place(self, groups: FloatArray) -> PlacementBatch:
        """Eq. (4) for ``(B, n, 3)`` groups through the placer (the open plane's by default)."""
        if self.placer is None:
            return optimal_positions(groups, self.spec, unique_rtol=self.unique_rtol)
        return self.placer(groups, self.spec, unique_rtol=self.unique_rtol)

    def _merge(self, tgt: FloatArray, held: Grouping) -> Grouping:
        """``held`` with its groups merged greedily while feasible (:func:`merge_groups`)."""
        k = tgt.shape[0]
        # a merge must clear the threshold by the margin, so it does not break at once
        thr = min(1.0, float(self.threshold) + float(self.group_hysteresis or 0.0))
        rtol = float(self.unique_rtol)
        oracle = (Oracle(tgt, self.spec, thr, rtol) if self.placer is None
                  else _PlacerOracle(tgt, self.spec, thr, rtol, placer=self.placer))
        pairs = PairTable.build(oracle)
        labels = np.empty(k, dtype=np.int64)
        for gid, grp in enumerate(held.groups):
            labels[list(grp)] = gid
        labels, goals, scores, unique = merge_groups(
            labels, np.asarray(held.goals), np.asarray(held.scores),
            np.asarray(held.unique), oracle, pairs)
        ids = np.unique(labels)
        if ids.size == len(held):
            return held
        order = np.lexsort((np.arange(k), labels))
        ends = np.cumsum(np.bincount(labels)[ids]).tolist()
        flat = order.tolist()
        groups = tuple(tuple(flat[a:b]) for a, b in zip([0, *ends[:-1]], ends, strict=True))
        first = np.argsort([grp[0] for grp in groups], kind="stable")
        return dataclasses.replace(
            held, groups=tuple(groups[i] for i in first), goals=goals[ids][first],
            scores=scores[ids][first], unique=unique[ids][first])

    def _regroup(self, targets: FloatArray) -> Grouping:
        """Step 2 from scratch on ``targets`` (K', 3)."""
        if self.placer is None:
            return group_targets(targets, self.spec, threshold=self.threshold,
                                 method=self.grouping, exact_limit=self.exact_limit,
                                 unique_rtol=self.unique_rtol)
        return _group_with_placer(self, targets)


@dataclass
class _PlacerOracle(Oracle):
    """The step-2 oracle with every placement, singletons included, from ``placer``."""

    placer: Placer | None = None

    def __post_init__(self) -> None:
        assert self.placer is not None  # set by _group_with_placer; not user input
        # step 2 never reads a one-target group's uniqueness: the region-aware placer
        # skips the runner-up search that would settle it
        extra = {"settle_unique": False} if _takes_unconstrained(self.placer) else {}
        batch = self.placer(self.targets[:, None, :], self.spec, unique_rtol=self.unique_rtol,
                            **extra)
        self.singleton_goals = np.asarray(batch.positions, dtype=np.float64)
        self.singleton_scores = np.asarray(batch.scores, dtype=np.float64)

    def place(self, members: IntArray) -> tuple[FloatArray, FloatArray, BoolArray]:
        """As :meth:`Oracle.place`, through the placer (rows bucketed by group size).

        A group whose open-plane optimum already scores below the threshold
        cannot reach it under constraints either (the feasible set only
        shrinks), so it keeps the cheap open-plane result: the step-2 decisions
        are the same, and the placer runs only on groups that may pass.
        """
        assert self.placer is not None
        b = members.shape[0]
        pos, score, unique = np.zeros((b, 2)), np.zeros(b), np.zeros(b, dtype=bool)
        if b == 0:
            return pos, score, unique
        valid = members >= 0
        sizes = valid.sum(axis=1)
        packed = np.sort(np.where(valid, members, np.iinfo(np.int64).max), axis=1)
        for size in np.unique(sizes):
            rows = np.flatnonzero(sizes == size)
            groups = self.targets[packed[rows, :size]]
            free = _open_plane(self.placer)(groups, self.spec, unique_rtol=self.unique_rtol)
            pos[rows], score[rows], unique[rows] = free.positions, free.scores, free.unique
            hope = free.scores >= self.threshold
            if hope.any():
                extra = {}
                if _takes_unconstrained(self.placer):  # the open-plane optima, once
                    extra["unconstrained"] = _rows_of(free, hope)
                batch = self.placer(groups[hope], self.spec, unique_rtol=self.unique_rtol,
                                    **extra)
                sub = rows[hope]
                pos[sub], score[sub], unique[sub] = batch.positions, batch.scores, batch.unique
        self.n_placements += b
        return pos, score, unique


def _takes_unconstrained(placer: Placer) -> bool:
    """Whether ``placer`` is the region-aware search, which takes the open-plane optima."""
    func = placer.func if isinstance(placer, functools.partial) else placer
    # without importing the world modules (shapely) into open-plane planning
    module = sys.modules.get("frontview.world.placement")
    return module is not None and func is getattr(module, "optimal_positions_in", None)


def _open_plane(placer: Placer) -> Callable[..., PlacementBatch]:
    """The open-plane optima behind ``placer``: for the region-aware search, the compiled
    climb (many small groups per call; same placements up to rounding), else numpy's."""
    return _optimal_positions_compiled if _takes_unconstrained(placer) else optimal_positions


def _rows_of(batch: PlacementBatch, keep: BoolArray) -> PlacementBatch:
    """The rows ``keep`` of a placement batch."""
    return PlacementBatch(
        positions=batch.positions[keep], scores=batch.scores[keep], unique=batch.unique[keep],
        runner_up_scores=batch.runner_up_scores[keep], n_maxima=batch.n_maxima[keep],
        n_iterations=batch.n_iterations, converged=batch.converged[keep])


def _group_with_placer(planner: Planner, tgt: FloatArray) -> Grouping:
    """:func:`group_targets` with the planner's placer behind every placement.

    The same composition as :func:`~frontview.scheduling.grouping.group_targets`
    (pair table, components, exact blocks, greedy merge), on an oracle that
    places through ``planner.placer``. The pair bound of the open plane stays
    valid: a constrained optimum never scores more than the unconstrained one.
    """
    k = tgt.shape[0]
    if k == 0:
        return group_targets(tgt, planner.spec, threshold=planner.threshold)
    oracle = _PlacerOracle(tgt, planner.spec, float(planner.threshold),
                           float(planner.unique_rtol), placer=planner.placer)
    pairs = PairTable.build(oracle)
    e = pairs.pairs[pairs.edges]
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(k, k))
    n_comp, comp = connected_components(graph, directed=False)
    sizes = np.bincount(comp, minlength=n_comp)
    members = np.split(np.argsort(comp, kind="stable"), np.cumsum(sizes)[:-1])
    if planner.grouping == "exact" and sizes.max() > EXACT_MAX:
        raise PlanningError(
            f"Planner: a cluster of {int(sizes.max())} targets exceeds the exact search "
            f"limit {EXACT_MAX}; use grouping='auto'"
        )
    limit = EXACT_MAX if planner.grouping == "exact" else planner.exact_limit
    cut = 1 if planner.grouping == "greedy" else limit
    small = [mb for mb in members if mb.size <= cut]
    large = [mb for mb in members if mb.size > cut]
    groups, goals, scores, unique = solve_blocks(small, oracle, pairs)
    if large:
        inside = np.concatenate(large)
        labels = np.full(k, -1, dtype=np.int64)
        labels[inside] = np.arange(inside.size)
        labels, m_goal, m_score, m_unique = merge_groups(
            labels, oracle.singleton_goals[inside], oracle.singleton_scores[inside],
            np.ones(inside.size, dtype=bool), oracle, pairs,
        )
        ids = np.unique(labels[inside])
        order = np.argsort(labels[inside], kind="stable")
        merged = np.split(inside[order], np.cumsum(np.bincount(labels[inside])[ids])[:-1])
        groups = groups + [tuple(np.sort(g).tolist()) for g in merged]
        goals = np.concatenate([goals, m_goal[ids]])
        scores = np.concatenate([scores, m_score[ids]])
        unique = np.concatenate([unique, m_unique[ids]])
    order = np.argsort([g[0] for g in groups], kind="stable")
    return Grouping(
        groups=tuple(groups[i] for i in order), goals=goals[order], scores=scores[order],
        unique=unique[order], exact=all(mb.size <= 2 for mb in large),
        n_components=int(n_comp), largest_component=int(sizes.max()),
        n_placements=oracle.n_placements,
    )
