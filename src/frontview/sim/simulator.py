"""The paper's loop (Section IV.B) in time: estimate, plan every ``dT``, track at ``dt``.

Every planning step ``dT`` (``plan_dt``):

1. the estimator turns the true target poses into estimates (ground truth by
   default; :mod:`frontview.sim.estimator`);
2. -3. the planner groups the targets, places one camera per group (eq. 4)
   and assigns robots to the groups; robots it releases get no goal;
4. robots track their goals with their controller, integrated at the smaller
   step ``dt`` by the pure unicycle dynamics, while each pan camera turns
   towards the centroid of the targets its robot observes.

Between planning steps a goal either stays where the planner put it
(``goal_motion="hold"``: a position set-point every ``dT``, as the paper's
robots received) or moves with the mean velocity of its targets, estimated
from the last two estimates (``"extrapolate"``), which is also fed forward to
the tracking law. Released robots stop (their controller gets no goal and they
brake at their acceleration limit); a robot whose battery is empty stops at
once, observes nothing and is no longer available to the planner.

The simulator is a stateful shell: all physics is in pure, vectorised
functions (:func:`frontview.dynamics.unicycle_step`,
:meth:`frontview.controllers.Controller.command`,
:func:`frontview.controllers.pan_step`, :func:`frontview.dynamics.energy_draw`),
with no Python loop over robots or targets. Target paths are sampled in full
before the loop. The same seed gives the same trace, bit for bit.

Perception (:mod:`frontview.perception`): every ``dt`` a ``localizer`` turns
the true robot poses into the robots' own estimates, which the planner and the
controller use (the commands still move the true robots); before each target
estimate an estimator with an ``observe_from`` hook learns where the cameras
are. Both default to perfect knowledge, the paper's assumption, and draw from
a random stream of their own, so runs with the defaults are unchanged. The
trace records the estimates beside the truth.

In a region S (``world``, a :class:`frontview.world.Region`), robots are driven
by a :class:`frontview.world.Navigator` around obstacles and each other,
evaluations need a clear line of sight and the target in the image at the
actual pan angle, released robots follow an :class:`IdlePolicy`, and
``traffic`` (:class:`frontview.sim.visitors.Traffic`) adds targets that enter
and leave through the region's doorways: the estimator and the planner see
only the targets present, and the trace marks them in ``active``. See
:mod:`frontview.sim.world_mode`. Without a world none of this runs.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from .._validate import FloatArray, as_matrix, positive
from ..controllers.base import Controller
from ..controllers.pan import aim_points, pan_step
from ..dynamics.battery import Battery, energy_draw
from ..dynamics.unicycle import UnicycleLimits, initial_state, unicycle_step
from ..evaluation import ViewSpec, _evaluate_pairs
from ..perception.localizer import PerfectLocalizer
from ..placement import optimal_positions
from ..rng import Seed, make_rng
from ..targets.base import MotionModel
from ..world.navigation import NavigationParams
from ..world.placement import optimal_positions_in
from ..world.region import Region
from ..world.visibility import evaluate_in_view
from .estimator import Estimator, GroundTruth
from .perception_hooks import Localizer, believed_state, feed_observers, reset_state
from .trace import Trace
from .visitors import Traffic
from .world_mode import IdlePolicy, WorldDriver, default_navigation

__all__ = ["GOAL_MOTIONS", "PlanLike", "PlannerLike", "SimConfig", "Simulator"]

GOAL_MOTIONS = ("hold", "extrapolate")
"""How goals move between planning steps (see the module docstring)."""

_TWO_PI = 2.0 * math.pi
_PLACEMENT_CHUNK = 256  # samples per optimal_positions call in the single-camera pass


class PlanLike(Protocol):
    """What the simulator reads from a plan (:class:`frontview.scheduling.Plan`)."""

    def robot_goals(self) -> FloatArray:
        """``(M, 2)`` goal per robot, NaN for released robots."""
        ...

    def observer(self) -> np.ndarray:
        """``(K,)`` robot observing each target, -1 for none."""
        ...


class PlannerLike(Protocol):
    """What the simulator needs from a planner (:class:`frontview.scheduling.Planner`)."""

    def plan(
        self,
        robots: FloatArray,
        targets: FloatArray,
        *,
        available: np.ndarray | None = None,
        energy_used: FloatArray | None = None,
        previous: Any = None,
    ) -> Any:
        """A :class:`PlanLike` for robots ``(M, 3)`` and target estimates ``(K, 3)``."""
        ...


@dataclass(frozen=True, kw_only=True)
class SimConfig:
    """Time and recording settings of a simulation.

    Parameters
    ----------
    duration : float
        Simulated time, s; a whole number of steps ``dt``.
    dt : float
        Integration step, s; default 0.02.
    plan_dt : float
        The paper's ``dT``: time between planning steps, s, a whole multiple
        of ``dt``; default 0.5.
    goal_motion : {"hold", "extrapolate"}
        How goals move between planning steps; default ``"extrapolate"``.
    record_every : int
        Record every n-th integration step (and the last); default 1.
    single_camera_max_targets : int
        Compute :attr:`Trace.single_camera_best` only for up to this many
        targets (its cost grows with K^2 per sample); default 8.

    Examples
    --------
    >>> SimConfig(duration=10.0, dt=0.02, plan_dt=0.5).steps_per_plan
    25
    >>> SimConfig(duration=10.0, dt=0.02, plan_dt=0.25)
    Traceback (most recent call last):
    ...
    ValueError: SimConfig.plan_dt must be a whole multiple of dt = 0.02, got 0.25
    """

    duration: float
    dt: float = 0.02
    plan_dt: float = 0.5
    goal_motion: str = "extrapolate"
    record_every: int = 1
    single_camera_max_targets: int = 8

    def __post_init__(self) -> None:
        positive("SimConfig", "duration", self.duration)
        positive("SimConfig", "dt", self.dt)
        positive("SimConfig", "plan_dt", self.plan_dt)
        if not _whole(self.plan_dt / self.dt):
            raise ValueError(
                f"SimConfig.plan_dt must be a whole multiple of dt = {self.dt!r}, "
                f"got {self.plan_dt!r}"
            )
        if not _whole(self.duration / self.dt):
            raise ValueError(
                f"SimConfig.duration must be a whole multiple of dt = {self.dt!r}, "
                f"got {self.duration!r}"
            )
        if self.goal_motion not in GOAL_MOTIONS:
            raise ValueError(
                f"SimConfig.goal_motion must be one of {GOAL_MOTIONS}, got {self.goal_motion!r}"
            )
        for name in ("record_every", "single_camera_max_targets"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"SimConfig.{name} must be an int >= 1, got {value!r}")

    @property
    def n_steps(self) -> int:
        """Integration steps in the run."""
        return round(self.duration / self.dt)

    @property
    def steps_per_plan(self) -> int:
        """Integration steps per planning step."""
        return round(self.plan_dt / self.dt)


def _whole(ratio: float) -> bool:
    return ratio >= 1 - 1e-9 and abs(ratio - round(ratio)) <= 1e-9 * max(1.0, ratio)


def _stacked(value: Any, kind: type, n: int, name: str) -> Any:
    if isinstance(value, kind):
        return value
    items = list(value)
    if len(items) != n or not all(isinstance(i, kind) for i in items):
        raise ValueError(f"{name} must be one {kind.__name__} or {n} of them (one per robot)")
    return kind.stack(items)  # type: ignore[attr-defined]


class Simulator:
    """A team of unicycle robots with pan cameras observing moving targets.

    Parameters
    ----------
    spec : ViewSpec
        The evaluation model (eqs. 1-5).
    planner : PlannerLike
        Plans groups, goals and assignment every ``dT``
        (:class:`frontview.scheduling.Planner`).
    controller : Controller
        The tracking law of every robot.
    robots : array_like, shape (M, 3)
        Initial poses ``x, y, heading``.
    targets : sequence of MotionModel
        One motion model per target.
    config : SimConfig
    limits : UnicycleLimits or sequence of them, optional
        One for the whole team, or one per robot; default :class:`UnicycleLimits`.
    battery : Battery or sequence of them, optional
        Likewise; default :class:`Battery`.
    pans : array_like, shape (M,), optional
        Initial pan angles (world frame); default the headings.
    estimator : Estimator, optional
        Default :class:`GroundTruth`. One with an ``observe_from`` hook
        (:class:`frontview.perception.TargetEstimator`) is told before every
        estimate where the cameras are (true poses with the pan as heading) and
        where their robots believe they are.
    localizer : Localizer, optional
        Estimates the robot poses every ``dt`` from the true ones
        (:class:`frontview.perception.RobotLocalizer`); the planner and the
        controller use the estimates, the commands move the true robots.
        Default :class:`frontview.perception.PerfectLocalizer`. In a world the
        navigator still steers with the true poses.
    meta : dict, optional
        Extra JSON-able entries for :attr:`Trace.meta` (e.g. the scenario name).
    world : Region, optional
        The region S; default None, the open plane. The planner should place
        inside it too (``Planner(placer=...)``; the scenario builder does so).
    navigation : NavigationParams, optional
        Robot radius and navigator settings in a world (its ``max_speed`` and
        ``dt`` come from ``limits`` and ``config``); default a 0.05 m radius.
    traffic : Traffic, optional
        Targets that come and go through the world's doorways, after ``targets``.
    idle : IdlePolicy, optional
        What released robots do in a world; default ``IdlePolicy("stop")``.

    Examples
    --------
    One robot, one target walking along +x and facing it; a stand-in planner
    puts the robot's goal ``d_opt`` in front of the target:

    >>> from frontview.controllers import TrackingController
    >>> from frontview.targets import ConstantVelocity
    >>> class Ahead:
    ...     def plan(self, robots, targets, **kw):
    ...         return _Fixed(targets[:1, :2] + [[2.0, 0.0]])
    >>> class _Fixed:
    ...     def __init__(self, g): self.g = g
    ...     def robot_goals(self): return self.g
    ...     def observer(self): return np.array([0])
    >>> sim = Simulator(spec=ViewSpec(2.0, 0.4), planner=Ahead(),
    ...                 controller=TrackingController(), robots=[[2.0, 0.0, 0.0]],
    ...                 targets=[ConstantVelocity(start=(0, 0), velocity=(0.1, 0))],
    ...                 config=SimConfig(duration=4.0, dt=0.05, plan_dt=0.5))
    >>> trace = sim.run(seed=1)
    >>> trace
    Trace(name='simulation', samples=81, t=0..4 s, robots=1, targets=1)
    >>> bool(trace.camera_eval[-1, 0] > 0.99)
    True
    """

    def __init__(
        self,
        *,
        spec: ViewSpec,
        planner: PlannerLike,
        controller: Controller,
        robots: Any,
        targets: Sequence[MotionModel],
        config: SimConfig,
        limits: UnicycleLimits | Sequence[UnicycleLimits] | None = None,
        battery: Battery | Sequence[Battery] | None = None,
        pans: Any = None,
        estimator: Estimator | None = None,
        meta: dict[str, Any] | None = None,
        localizer: Localizer | None = None,
        world: Region | None = None,
        navigation: NavigationParams | None = None,
        traffic: Traffic | None = None,
        idle: IdlePolicy | None = None,
    ) -> None:
        if not isinstance(spec, ViewSpec):
            raise TypeError(f"spec must be a ViewSpec, got {spec!r}")
        if not isinstance(controller, Controller):
            raise TypeError(f"controller must be a Controller, got {controller!r}")
        if not isinstance(config, SimConfig):
            raise TypeError(f"config must be a SimConfig, got {config!r}")
        poses = as_matrix(robots, "robots", 3)
        if poses.shape[0] == 0:
            raise ValueError("robots must hold at least one pose")
        self.targets = tuple(targets)
        if not all(isinstance(m, MotionModel) for m in self.targets) or not (
            self.targets or traffic is not None
        ):
            raise ValueError("targets must be a non-empty sequence of MotionModel")
        self._check_world(world, navigation, traffic, idle)
        self.world, self.traffic = world, traffic
        self.navigation, self.idle = navigation, idle
        m = poses.shape[0]
        self.spec = spec
        self.planner = planner
        self.controller = controller
        self.config = config
        self.poses = poses
        self.limits = _stacked(UnicycleLimits() if limits is None else limits,
                               UnicycleLimits, m, "limits")
        self.battery = _stacked(Battery() if battery is None else battery, Battery, m, "battery")
        if pans is None:
            self.pans = poses[:, 2].copy()
        else:
            self.pans = np.asarray(pans, dtype=np.float64)
            if self.pans.shape != (m,) or not np.all(np.isfinite(self.pans)):
                raise ValueError(f"pans must be {m} finite angles, got {pans!r}")
        self.estimator: Estimator = GroundTruth() if estimator is None else estimator
        self.localizer: Localizer = PerfectLocalizer() if localizer is None else localizer
        if not isinstance(self.localizer, Localizer):
            raise TypeError(f"localizer must have update(t, true_poses, rng), got {localizer!r}")
        self.meta = dict(meta or {})
        self.timing: dict[str, float] = {}

    @staticmethod
    def _check_world(world: Any, navigation: Any, traffic: Any, idle: Any) -> None:
        for name, value, kind in (("world", world, Region),
                                  ("navigation", navigation, NavigationParams),
                                  ("traffic", traffic, Traffic), ("idle", idle, IdlePolicy)):
            if value is not None and not isinstance(value, kind):
                raise TypeError(f"{name} must be a {kind.__name__} or None, got {value!r}")
            if value is not None and world is None and name != "world":
                raise ValueError(f"{name} needs a world (a Region) to act in")
        if traffic is not None:
            traffic.check(world)

    @property
    def n_robots(self) -> int:
        """M."""
        return int(self.poses.shape[0])

    def _meta(self, seed: Seed, driver: WorldDriver | None = None) -> dict[str, Any]:
        spec = self.spec
        controller = {k: v for k, v in vars(self.controller).items() if not k.startswith("_")}
        meta: dict[str, Any] = {
            "name": "simulation",
            "dt": self.config.dt,
            "plan_dt": self.config.plan_dt,
            "duration": self.config.duration,
            "goal_motion": self.config.goal_motion,
            "threshold": getattr(self.planner, "threshold", None),
            "spec": {
                "d_opt": spec.d_opt, "sigma": spec.sigma, "facing_offset": spec.facing_offset,
                "fov": spec.fov, "max_range": spec.max_range,
            },
            "controller": {"kind": self.controller.name, **controller},
            "seed": seed if isinstance(seed, int) else None,
            "indexing": "robots and targets from 0 in arrays; camera i+1 in plots",
        }
        if driver is not None:
            meta.update(driver.meta())
            meta["traffic"] = None if self.traffic is None else self.traffic.to_dict()
        meta.update(self.meta)
        return meta

    def run(
        self, *, seed: Seed = None, progress: Callable[[float], None] | None = None
    ) -> Trace:
        """Simulate ``config.duration`` seconds and return the :class:`Trace`.

        Parameters
        ----------
        seed : int, Generator or None
            Randomness of target motion, target estimation and localization
            (separate streams).
        progress : callable, optional
            Called with the completed fraction (0..1) about a hundred times.
        """
        cfg, lim = self.config, self.limits
        rng = make_rng(seed)
        target_rng, estimate_rng = rng.spawn(2)
        # a third child: the first two (and so every existing seed's run) stay as they were
        (localize_rng,) = rng.spawn(1)
        reset_state(self.estimator, self.localizer)
        perfect_poses = type(self.localizer) is PerfectLocalizer
        n_steps, per_plan, dt = cfg.n_steps, cfg.steps_per_plan, cfg.dt
        m, k = self.n_robots, len(self.targets)
        times = np.arange(n_steps + 1, dtype=np.float64) * dt
        paths = np.stack(
            [mod.sample(times, r) for mod, r in
             zip(self.targets, target_rng.spawn(k), strict=True)],
            axis=1,
        ) if k else np.zeros((n_steps + 1, 0, 3))  # (T, K, 3)
        if self.traffic is not None and self.world is not None:
            # the visitors' streams branch off after the fixed targets' ones
            visits = self.traffic.sample(self.world, times, seed=target_rng.spawn(1)[0])
            paths = np.concatenate([paths, visits.poses], axis=1)
            k = paths.shape[1]
        present_at = ~np.isnan(paths[..., 0])  # (T, K): who is in S at each step
        driver = None
        if self.world is not None:
            driver = WorldDriver(
                self.world, self.navigation or default_navigation(lim, dt), lim, dt,
                self.spec, self.idle or IdlePolicy(), self.poses,
            )

        rec_idx = np.unique(np.append(np.arange(0, n_steps + 1, cfg.record_every), n_steps))
        n_rec = rec_idx.size
        rec = {
            "robots": np.empty((n_rec, m, 4)),
            "goals": np.empty((n_rec, m, 2)),
            "observer": np.empty((n_rec, k), dtype=np.int64),
            "camera_eval": np.empty((n_rec, m)),
            "target_eval": np.empty((n_rec, k)),
            "energy": np.empty((n_rec, m)),
            "distance": np.empty((n_rec, m)),
            "available": np.empty((n_rec, m), dtype=bool),
            "active": present_at[rec_idx],
            "robots_estimated": np.empty((n_rec, m, 3)),
            "targets_estimated": np.empty((n_rec, k, 3)),
        }
        plan_times: list[float] = []

        state = initial_state(self.poses)
        pan = self.pans.copy()
        energy = np.zeros(m)
        distance = np.zeros(m)
        alive = np.ones(m, dtype=bool)
        goals = np.full((m, 2), np.nan)
        goal_vel = np.zeros((m, 2))
        observer = np.full(k, -1, dtype=np.int64)
        previous: Any = None
        last_estimate: FloatArray | None = None
        capacity = self.battery.capacity
        extrapolate = cfg.goal_motion == "extrapolate"
        plan_s = step_s = 0.0
        report_every = max(1, n_steps // 100)
        j = 0
        for i in range(n_steps + 1):
            tgt = paths[i]
            present = present_at[i]
            # perfect localization is the truth: skip the call and the copies (the hot loop)
            believed = state[:, :3] if perfect_poses else np.asarray(
                self.localizer.update(float(times[i]), state[:, :3], localize_rng),
                dtype=np.float64,
            )
            if i % per_plan == 0:
                tic = time.perf_counter()
                feed_observers(self.estimator, state, pan, believed, alive, tgt[present],
                               self.world)
                # the estimator and the planner see only the targets present in S
                seen_now = np.asarray(
                    self.estimator.estimate(float(times[i]), tgt[present], estimate_rng)
                )
                plan = self.planner.plan(
                    believed, seen_now, available=alive.copy(), energy_used=energy.copy(),
                    previous=previous,
                )
                goals = np.array(plan.robot_goals(), dtype=np.float64)
                observer = np.full(k, -1, dtype=np.int64)
                observer[present] = np.asarray(plan.observer(), dtype=np.int64)
                estimate = np.full((k, 3), np.nan)
                estimate[present] = seen_now
                goals[~alive] = np.nan
                if driver is not None:
                    driver.learn(seen_now)
                    goals = driver.idle_goals(state[:, :2], goals, alive)
                if extrapolate:
                    goal_vel = self._goal_velocities(estimate, last_estimate, observer, goals)
                last_estimate, previous = estimate, plan
                plan_times.append(float(times[i]))
                plan_s += time.perf_counter() - tic
            tic = time.perf_counter()
            # a robot with an empty battery observes nothing, whatever the plan said,
            # and nobody observes a target that has left
            seen = np.where(observer >= 0, alive[np.maximum(observer, 0)], False) & present
            obs = np.where(seen, observer, -1)
            pan = pan_step(pan, state, aim_points(tgt, obs, m), lim.max_pan_rate, dt)
            if i == rec_idx[j]:
                rec["robots_estimated"][j] = believed
                rec["targets_estimated"][j] = last_estimate if last_estimate is not None else np.nan
                self._record(rec, j, state, pan, goals, obs, tgt, energy, distance, alive,
                             present)
                j += 1
            if i < n_steps:
                if driver is None:
                    command = self.controller.command(
                        state if perfect_poses else believed_state(state, believed),
                        goals, goal_vel, lim)
                    step = unicycle_step(state, command, lim, dt, halt=~alive)
                    state, moved, turned = step.state, step.distance, step.turned
                else:  # the navigator's velocity replaces the controller (world_mode)
                    state, moved, turned = driver.step(state, goals, alive, dt)
                draw = energy_draw(moved, turned, dt, self.battery)
                energy = np.minimum(energy + np.where(alive, draw, 0.0), capacity)
                distance += moved
                alive = energy < capacity
                if extrapolate:
                    goals = goals + goal_vel * dt
                    if driver is not None:  # a goal drifting with its targets stays in S
                        goals = driver.keep_free(goals)
            step_s += time.perf_counter() - tic
            if progress is not None and (i % report_every == 0 or i == n_steps):
                progress(i / n_steps)

        tic = time.perf_counter()
        rec_targets = paths[rec_idx]
        best, best_pos = self._single_camera(rec_targets, rec["active"], rec_idx, per_plan,
                                             driver)
        post_s = time.perf_counter() - tic
        self.timing = {
            "plan_s": plan_s, "step_s": step_s, "single_camera_s": post_s,
            "steps": float(n_steps), "robots": float(m), "plans": float(len(plan_times)),
        }
        return Trace(
            t=times[rec_idx], targets=rec_targets, single_camera_best=best,
            single_camera_goal=best_pos, plan_times=np.array(plan_times),
            meta=self._meta(seed, driver), **rec,
        )

    def _goal_velocities(
        self, estimate: FloatArray, last: FloatArray | None, observer: np.ndarray,
        goals: FloatArray,
    ) -> FloatArray:
        """Mean velocity of each robot's targets over the last ``dT`` (0 at the first plan)."""
        m = self.n_robots
        if last is None or last.shape != estimate.shape:
            return np.zeros((m, 2))
        vel = (estimate[:, :2] - last[:, :2]) / self.config.plan_dt
        vel[np.isnan(vel)] = 0.0  # a target that entered or left since the last plan
        seen = observer >= 0
        idx = observer[seen]
        count = np.maximum(np.bincount(idx, minlength=m), 1)
        out = np.stack([
            np.bincount(idx, weights=vel[seen, 0], minlength=m) / count,
            np.bincount(idx, weights=vel[seen, 1], minlength=m) / count,
        ], axis=1)
        out[np.isnan(goals[:, 0])] = 0.0
        return out

    def _record(
        self, rec: dict[str, np.ndarray], j: int, state: FloatArray, pan: FloatArray,
        goals: FloatArray, obs: np.ndarray, tgt: FloatArray, energy: FloatArray,
        distance: FloatArray, alive: np.ndarray, present: np.ndarray,
    ) -> None:
        m = state.shape[0]
        rec["robots"][j, :, :3] = state[:, :3]
        rec["robots"][j, :, 3] = pan
        rec["goals"][j] = goals
        rec["observer"][j] = obs
        rec["energy"][j] = energy
        rec["distance"][j] = distance
        rec["available"][j] = alive
        seen = obs >= 0
        who = obs[seen]
        pos = state[who, :2]
        if self.world is not None:  # occlusion, and the image at the actual pan
            cams = np.column_stack([pos, pan[who]])
            each = np.asarray(evaluate_in_view(cams, tgt[seen], self.spec, self.world),
                              dtype=np.float64).reshape(-1)
        else:
            # the kernel of evaluate(): these arrays are ours and finite, no need to check
            each = _evaluate_pairs(pos, tgt[seen], self.spec)
        if self.spec.fov is not None and self.world is None:
            bearing = np.arctan2(tgt[seen, 1] - pos[:, 1], tgt[seen, 0] - pos[:, 0])
            off = np.remainder(bearing - pan[who] + math.pi, _TWO_PI) - math.pi
            each = np.where(np.abs(off) <= 0.5 * self.spec.fov + 1e-9, each, 0.0)
        target_eval = np.zeros(tgt.shape[0])
        target_eval[seen] = each
        target_eval[~present] = np.nan
        rec["target_eval"][j] = target_eval
        cam = np.ones(m)
        np.multiply.at(cam, who, each)
        cam[np.bincount(who, minlength=m) == 0] = np.nan
        rec["camera_eval"][j] = cam

    def _single_camera(
        self, targets: FloatArray, active: np.ndarray, steps: np.ndarray, per_plan: int,
        driver: WorldDriver | None,
    ) -> tuple[FloatArray, FloatArray]:
        """Eq. (5) at the eq. (4) optimum of the targets present, per sample.

        NaN where no target, or more than ``single_camera_max_targets``, is
        present. In a world the optimum is the region-aware one (free points in
        view of every target); it costs milliseconds per sample, so it is
        computed at the first sample of every planning interval and held
        until the next.
        """
        n = targets.shape[0]
        scores, positions = np.full(n, np.nan), np.full((n, 2), np.nan)
        count = active.sum(axis=1)
        todo = (count >= 1) & (count <= self.config.single_camera_max_targets)
        if driver is not None:
            bucket = steps // per_plan
            todo &= np.concatenate([[True], bucket[1:] != bucket[:-1]])
        rows = np.flatnonzero(todo)
        if rows.size == 0:
            return scores, positions
        # the present targets first in each row, padded with a copy of the first one
        width = int(count[rows].max())
        order = np.argsort(~active[rows], axis=1, kind="stable")[:, :width]
        mask = np.take_along_axis(active[rows], order, axis=1)
        packed = np.take_along_axis(targets[rows], order[..., None], axis=1)
        packed = np.where(mask[..., None], packed, packed[:, :1])
        full = bool(mask.all())
        for lo in range(0, rows.size, _PLACEMENT_CHUNK):
            sl = slice(lo, lo + _PLACEMENT_CHUNK)
            sub = None if full else mask[sl]
            if driver is None or self.world is None:
                batch = optimal_positions(packed[sl], self.spec, mask=sub)
            else:
                batch = optimal_positions_in(self.world, packed[sl], self.spec, mask=sub,
                                             clearance=driver.clearance)
            scores[rows[sl]] = batch.scores
            positions[rows[sl]] = batch.positions
        if driver is not None:  # hold each planning step's value until the next
            last = np.maximum.accumulate(np.where(todo, np.arange(n), -1))
            ok = (last >= 0) & (count >= 1) & (count <= self.config.single_camera_max_targets)
            src = np.maximum(last, 0)
            scores = np.where(ok, scores[src], np.nan)
            positions = np.where(ok[:, None], positions[src], np.nan)
        return scores, positions
