"""``"static"``: cameras placed once, offline, then only panning (Matsuyama et al.'s setting).

The paper contrasts its mobile cameras with Matsuyama, Wada and Tokai
("Active image capturing and dynamic scene visualization by cooperative
distributed vision", AMCP 1998), whose cameras keep fixed positions planned
offline. This baseline plans such a layout and never moves it:

1. **Offline layout** (:func:`static_layout`). Sample where the targets will
   be over the run (:func:`predict_target_poses`: the scenario's motion models
   over ``[0, duration]`` every ``dT``, a few independent draws for random
   models, from a layout seed of their own so the layout never sees the run's
   actual paths). Choose M camera positions that maximise the expected
   evaluation of the best camera for a sampled target pose,
   ``mean_n max_m E(x_m, p_n)`` (eq. 3), over candidate positions (the
   single-target optimum of every sampled pose, eq. 4): greedily, which is
   within ``1 - 1/e`` of the best choice because the objective is a monotone
   submodular facility-location function, then improved by single swaps until
   no swap helps.
2. **Deployment.** Robot i is given station i of a minimum-total-distance
   matching of the team's start positions to the layout; it drives there at
   the first plan (the trip's energy counts) and then holds it.
3. **Every dT**: each target is watched by the available camera that
   evaluates it best from where it stands now (several targets may share a
   camera: it only pans); no camera moves off its station.

With ``layout: initial`` the stations are the robots' start positions (the
cameras never move at all: each goal is the robot's current position).

With ``layout: warmup`` (the default) the layout is planned from what the
policy itself saw, never from the scenario's motion models: for the first
``warmup`` seconds the cameras stay where they stand and pan (as ``initial``)
while the policy collects the target estimates it is given; then step 1 runs
on those poses and the robots drive to their stations and hold them. The
run is scored throughout, warm-up included. ``optimized`` plans from the
scenario's own motion models (an oracle: for deterministic paths it is the
run's own future) and is kept for comparison.

Options
-------
layout : {"warmup", "optimized", "initial"}
    Default ``"warmup"``.
warmup : float
    With ``layout: warmup``: seconds of observation before the layout (> 0,
    default 20).
draws : int
    Independent draws of the target motion for the prediction (>= 1, default 4).
max_points : int
    Sampled poses kept (a seeded random subset; >= 1, default 1500): the
    layout costs ``O(max_points^2)`` memory and time.
layout_seed : int
    Seed of the prediction draws and the subset (>= 0, default 0).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._validate import FloatArray, as_matrix
from ..errors import PlanningError
from ..evaluation import ViewSpec, evaluate
from ..rng import make_rng
from ..scheduling import Plan
from ..targets.base import MotionModel
from .base import TeamPlan, front_positions, plan_from_observer, policy_inputs
from .context import PolicyContext
from .registry import register_policy

__all__ = [
    "LAYOUTS",
    "StaticLayout",
    "StaticOptions",
    "StaticPolicy",
    "predict_target_poses",
    "static_layout",
]

LAYOUTS = ("warmup", "optimized", "initial")
"""Where the static cameras stand (see the module docstring)."""

_LAYOUT_STREAM = 0x57A71C  # keeps layout draws apart from any run seed's streams


def predict_target_poses(
    models: Sequence[MotionModel], times: FloatArray, *, draws: int = 4, seed: int = 0
) -> FloatArray:
    """Sample the targets' motion models, ``draws`` times: shape (draws, T, K, 3).

    Parameters
    ----------
    models : sequence of MotionModel
        One per target.
    times : ndarray, shape (T,)
        Sample times, s.
    draws : int, optional
        Independent draws (random models differ between draws); default 4.
    seed : int, optional
        Seed of the draws (streams separate from the simulator's); default 0.

    Examples
    --------
    >>> from frontview.targets import ConstantVelocity
    >>> poses = predict_target_poses([ConstantVelocity(start=(0, 0), velocity=(1, 0))],
    ...                              np.array([0.0, 2.0]), draws=2)
    >>> poses.shape, poses[1, 1, 0].tolist()
    ((2, 2, 1, 3), [2.0, 0.0, 0.0])
    """
    if not isinstance(draws, int) or isinstance(draws, bool) or draws < 1:
        raise PlanningError(f"draws must be an int >= 1, got {draws!r}")
    if not models:
        raise PlanningError("predict_target_poses needs at least one motion model")
    root = np.random.default_rng([int(seed), _LAYOUT_STREAM])
    streams = root.spawn(draws * len(models))
    # offline, once per run: a loop over draws and targets is not a hot path
    out = np.stack([
        np.stack([m.sample(times, streams[d * len(models) + i]) for i, m in enumerate(models)],
                 axis=1)
        for d in range(draws)
    ])
    return np.asarray(out, dtype=np.float64)


@dataclass(frozen=True)
class StaticLayout:
    """An offline camera layout (:func:`static_layout`).

    Attributes
    ----------
    positions : ndarray, shape (M, 2)
        Camera stations, in the order they were chosen.
    expected_evaluation : float
        ``mean_n max_m E(positions[m], poses[n])`` over the poses used.
    greedy_evaluation : float
        The same objective after the greedy pass, before the swaps.
    n_points : int
        Number of sampled poses used.
    swaps : int
        Improving swaps made after the greedy pass.
    """

    positions: FloatArray
    expected_evaluation: float
    greedy_evaluation: float
    n_points: int
    swaps: int


def static_layout(
    poses: Any, n_cameras: int, spec: ViewSpec, *, max_points: int = 1500, seed: int = 0,
    max_passes: int = 5, context: PolicyContext | None = None,
) -> StaticLayout:
    """Camera stations maximising the expected best evaluation over sampled target poses.

    Parameters
    ----------
    poses : array_like, shape (N, 3)
        Sampled target poses ``(x, y, phi)``.
    n_cameras : int
        M >= 1.
    spec : ViewSpec
    max_points : int, optional
        Keep a seeded random subset of at most this many poses; default 1500.
    seed : int, optional
        Seed of that subset; default 0.
    max_passes : int, optional
        Rounds of single swaps after the greedy pass; default 5.
    context : PolicyContext, optional
        In a world, candidates are each pose's region-aware optimum and walls
        block the evaluation; default the open plane.

    Returns
    -------
    StaticLayout

    Examples
    --------
    Two clusters of targets facing +y; two cameras stand in front of each:

    >>> poses = [[0, 0, np.pi / 2], [0.1, 0, np.pi / 2], [5, 0, np.pi / 2], [5.1, 0, np.pi / 2]]
    >>> layout = static_layout(poses, 2, ViewSpec(0.6, 0.12))
    >>> sorted(np.round(layout.positions[:, 0], 1).tolist()), np.round(layout.positions[:, 1], 2)
    ([0.0, 5.0], array([0.6, 0.6]))
    >>> static_layout(poses, 0, ViewSpec(0.6, 0.12))
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: static_layout: n_cameras must be an int >= 1, got 0
    """
    for name, number in (("n_cameras", n_cameras), ("max_points", max_points),
                         ("max_passes", max_passes)):
        low = 0 if name == "max_passes" else 1
        if not isinstance(number, int) or isinstance(number, bool) or number < low:
            raise PlanningError(f"static_layout: {name} must be an int >= {low}, got {number!r}")
    pts = as_matrix(poses, "poses", 3)
    if pts.shape[0] == 0:
        raise PlanningError("static_layout needs at least one sampled pose")
    if pts.shape[0] > max_points:
        keep = make_rng(seed).choice(pts.shape[0], size=max_points, replace=False)
        pts = pts[np.sort(keep)]
    if context is None or context.world is None:
        cand = front_positions(pts, spec)
        # value[c, n]: eq. (3) of sampled pose n from candidate station c
        value = np.asarray(evaluate(cand[:, None, :], pts[None, :, :], spec), dtype=np.float64)
    else:
        cand = context.place(pts[:, None, :]).positions
        value = np.asarray(context.evaluate(cand[:, None, :], pts[None, :, :]),
                           dtype=np.float64)
    n_cand = cand.shape[0]
    chosen: list[int] = []
    best = np.zeros(pts.shape[0])
    for _ in range(n_cameras):
        gain = np.maximum(value - best, 0.0).sum(axis=1)
        if len(chosen) < n_cand:
            gain[chosen] = -np.inf
        c = int(np.argmax(gain))
        chosen.append(c)
        best = np.maximum(best, value[c])
    greedy = float(best.mean())
    picked = np.array(chosen)
    swaps = 0
    for _ in range(max_passes):
        improved = False
        for j in range(n_cameras):
            others = np.delete(picked, j)
            rest = value[others].max(axis=0) if others.size else np.zeros(pts.shape[0])
            totals = np.maximum(value, rest).sum(axis=1)
            current = totals[picked[j]]
            totals[others] = -np.inf  # a station taken twice adds nothing
            c = int(np.argmax(totals))
            if totals[c] > current * (1.0 + 1e-12):
                picked[j] = c
                swaps += 1
                improved = True
        if not improved:
            break
    expected = float(value[picked].max(axis=0).mean())
    return StaticLayout(positions=cand[picked].copy(), expected_evaluation=expected,
                        greedy_evaluation=greedy, n_points=int(pts.shape[0]), swaps=swaps)


def assign_stations(starts: FloatArray, stations: FloatArray) -> FloatArray:
    """Reorder ``stations`` (M, 2) so robot i's is row i, minimising total distance."""
    cost = np.hypot(starts[:, None, 0] - stations[None, :, 0],
                    starts[:, None, 1] - stations[None, :, 1])
    rows, cols = linear_sum_assignment(cost)
    out = np.empty_like(stations)
    out[rows] = stations[cols]
    return out


@register_policy
@dataclass(frozen=True, kw_only=True)
class StaticPolicy:
    """Cameras on fixed stations; every dT each target goes to the camera that sees it best.

    Parameters
    ----------
    spec : ViewSpec
    positions : array_like, shape (M, 2), optional
        Station of each robot. None (default): wherever each robot stands, so
        no robot ever moves.

    Examples
    --------
    Robot 0 stands in front of both targets, robot 1 behind them; robot 0 pans
    between them and robot 1 holds its station:

    >>> policy = StaticPolicy(spec=ViewSpec(0.6, 0.12))
    >>> plan = policy.plan([[0.0, 0.6], [0.0, -0.6]],
    ...                    [[0.0, 0.0, np.pi / 2], [0.1, 0.0, np.pi / 2]])
    >>> plan.groups, plan.assignment, plan.robot_goals().tolist()
    (((0, 1),), array([0]), [[0.0, 0.6], [0.0, -0.6]])
    """

    name: ClassVar[str] = "static"
    summary: ClassVar[str] = ("cameras on stations planned offline from predicted target "
                              "positions; pan only")
    Options: ClassVar[type]  # StaticOptions, below

    spec: ViewSpec
    positions: Any = None
    context: PolicyContext | None = field(default=None, repr=False, compare=False)
    warmup_steps: int | None = None
    max_points: int = 1500
    layout_seed: int = 0

    @classmethod
    def from_context(cls, context: PolicyContext, options: Any) -> StaticPolicy:
        """The policy with the layout of ``options`` for ``context``.

        The targets are predicted from their motion models, visitors from a
        sample of the scenario's traffic drawn with the layout seed (never the
        run's own).

        Raises
        ------
        PlanningError
            For ``layout: optimized`` without the context's robots, targets
            (or traffic) and duration.

        Examples
        --------
        >>> from frontview.targets import ConstantVelocity
        >>> ctx = PolicyContext(spec=ViewSpec(0.6, 0.12), robots=[[0, 0, 0], [3, 0, 0]],
        ...                     targets=[ConstantVelocity(start=(0, 0), velocity=(0.1, 0))],
        ...                     duration=10.0)
        >>> StaticPolicy.from_context(ctx, StaticOptions(layout="optimized")).positions.shape
        (2, 2)
        """
        if options.layout == "initial":
            return cls(spec=context.spec, context=context)
        if options.layout == "warmup":
            steps = max(1, round(float(options.warmup) / context.plan_dt))
            return cls(spec=context.spec, context=context, warmup_steps=steps,
                       max_points=options.max_points, layout_seed=options.layout_seed)
        starts = context.start_poses[:, :2]
        if not (context.targets or context.traffic is not None) or context.duration is None:
            raise PlanningError("the static layout needs PolicyContext.targets (or traffic) "
                                "and duration (to predict targets)")
        times = np.arange(0.0, context.duration + 0.5 * context.plan_dt, context.plan_dt)
        parts = []
        if context.targets:
            parts.append(predict_target_poses(context.targets, times, draws=options.draws,
                                              seed=options.layout_seed).reshape(-1, 3))
        if context.traffic is not None and context.world is not None:
            rng = np.random.default_rng([int(options.layout_seed), _LAYOUT_STREAM, 1])
            for stream in rng.spawn(options.draws):
                visits = context.traffic.sample(context.world, times, seed=stream).poses
                flat = visits.reshape(-1, 3)
                parts.append(flat[~np.isnan(flat[:, 0])])
        poses = np.concatenate(parts) if parts else np.zeros((0, 3))
        layout = static_layout(poses, starts.shape[0], context.spec,
                               max_points=options.max_points, seed=options.layout_seed,
                               context=context)
        return cls(spec=context.spec, positions=assign_stations(starts, layout.positions),
                   context=context)

    def __post_init__(self) -> None:
        if not isinstance(self.spec, ViewSpec):
            raise PlanningError(f"StaticPolicy.spec must be a ViewSpec, got {self.spec!r}")
        if self.positions is not None:
            pos = np.array(as_matrix(self.positions, "StaticPolicy.positions", 2))
            pos.setflags(write=False)
            object.__setattr__(self, "positions", pos)

    def plan(
        self,
        robots: Any,
        targets: Any,
        *,
        available: Any = None,
        energy_used: Any = None,
        previous: Plan | None = None,
    ) -> TeamPlan:
        """One step; see :meth:`frontview.policies.Policy.plan`."""
        pos, tgt, avail, _, _ = policy_inputs(robots, targets, available, energy_used,
                                              previous)
        m = pos.shape[0]
        carry: dict[str, Any] | None = None
        if self.warmup_steps is not None:
            carry = self._warm(pos, tgt, previous)
        if carry is not None and carry["stations"] is not None:
            stations = np.array(carry["stations"])
        elif self.positions is None:
            stations = pos
        elif self.positions.shape[0] != m:
            raise PlanningError(
                f"StaticPolicy has {self.positions.shape[0]} stations for {m} robots"
            )
        else:
            stations = np.array(self.positions)
        ctx = self.context
        scores = (evaluate(pos[:, None, :], tgt[None, :, :], self.spec)
                  if ctx is None else ctx.evaluate(pos[:, None, :], tgt[None, :, :]))
        value = np.asarray(scores, dtype=np.float64).reshape(m, tgt.shape[0])
        value[~avail] = -1.0
        observer = np.argmax(value, axis=0) if m else np.zeros(0, dtype=np.int64)
        observer = np.where(avail.any(), observer, -1).astype(np.int64)
        hold = np.where(avail[:, None], stations, np.nan)
        return plan_from_observer(observer, stations, tgt, self.spec, policy="static",
                                  hold=hold, carry=carry)

    def _warm(self, pos: FloatArray, tgt: FloatArray, previous: Plan | None) -> dict[str, Any]:
        """The warm-up memory: poses seen so far, steps, and the stations once planned."""
        old = previous.carry if previous is not None and isinstance(previous.carry, dict) \
            else None
        if old is None:  # a new run: start observing
            old = {"seen": [], "steps": 0, "stations": None}
        if old["stations"] is not None:
            return old
        seen = [*old["seen"], np.array(tgt, copy=True)]
        steps = old["steps"] + 1
        stations = None
        if steps > int(self.warmup_steps or 0):
            poses = np.concatenate(seen) if seen else np.zeros((0, 3))
            if poses.shape[0]:
                layout = static_layout(poses, pos.shape[0], self.spec,
                                       max_points=self.max_points, seed=self.layout_seed,
                                       context=self.context)
                stations = assign_stations(pos[:, :2], layout.positions)
            else:
                stations = np.array(pos[:, :2])
            seen = []
        return {"seen": seen, "steps": steps, "stations": stations}


@dataclass(frozen=True, kw_only=True)
class StaticOptions:
    """Options of ``"static"`` (see the module docstring).

    Examples
    --------
    >>> StaticOptions(layout="grid")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: StaticOptions.layout must be one of (...), got 'grid'
    """

    layout: str = "warmup"
    warmup: float = 20.0
    draws: int = 4
    max_points: int = 1500
    layout_seed: int = 0

    def __post_init__(self) -> None:
        if self.layout not in LAYOUTS:
            raise PlanningError(
                f"StaticOptions.layout must be one of {LAYOUTS}, got {self.layout!r}"
            )
        for name, low in (("draws", 1), ("max_points", 1), ("layout_seed", 0)):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < low:
                raise PlanningError(f"StaticOptions.{name} must be an int >= {low}, got {value!r}")
        w = self.warmup
        if (not isinstance(w, (int, float)) or isinstance(w, bool) or not np.isfinite(w)
                or w <= 0):
            raise PlanningError(f"StaticOptions.warmup must be > 0, got {w!r}")


StaticPolicy.Options = StaticOptions
