"""The paper's loop (Section IV.B) in time, one step at a time: :class:`Simulation`.

Every planning period ``dT`` (``plan_dt``):

1. the sensors (:mod:`frontview.sensors`), the only readers of the truth,
   turn it into measurements: a pose sensor's odometry and beacon ranges every
   ``dt``, which the localizer turns into the robots' beliefs, and a target
   sensor's camera scans (at the actual pans), which a tracker turns into
   confirmed tracks (:mod:`frontview.sim.tracking_mode`). From there on only
   measurements and beliefs are used: the policy, the controllers, the pan
   servo and the navigator never see a true pose. Perfect perception (the
   default, the paper's assumption) hands the truth over as the estimate;
2. -3. the team policy (:mod:`frontview.policies`) groups the targets, places
   one camera per group (eq. 4) and assigns robots; released robots get no goal;
4. robots drive to their goals at the finer step ``dt``: in the open plane
   each body is driven by its own law (a unicycle by the tracking controller);
   in a region S a navigator plans around obstacles and other robots and gives
   a velocity reference that each body tracks within its limits, and a
   unicycle's actual step is checked against the navigator's step-safety
   half-planes (:func:`frontview.world.step_is_safe`); each pan camera turns
   towards the centroid of the targets (tracks) its robot observes, from
   where the robot believes it is.

Outside code acts between steps: :meth:`Simulation.step` (one period) and
:meth:`Simulation.advance` (``n`` steps ``dt``) take goal or command
overrides for chosen robots, :meth:`Simulation.propose` shows the policy's
plan for the coming period first, :attr:`Simulation.state` reads the current
:class:`SimState` and :meth:`Simulation.trace` records any prefix.
:meth:`Simulation.run` is the batch loop over :meth:`Simulation.step`.

Between planning steps a goal either stays where the policy put it
(``goal_motion="hold"``) or moves with the mean velocity of its targets,
estimated from the last two estimates (``"extrapolate"``), which is also fed
forward to the tracking law. A robot whose battery is empty stops at once,
observes nothing and is no longer available to the policy.

All physics is in pure, vectorised functions (the bodies, the controllers,
:func:`frontview.controllers.pan_step`, :func:`frontview.dynamics.energy_draw`);
this class owns the state and time. The same seed gives the same trace, bit
for bit. The truth moves the world and scores it (:func:`score_sample`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix
from ..bodies import BODIES, PanCamera
from ..config import FaultPlan, IdlePolicy, SimConfig
from ..controllers.base import Controller
from ..controllers.pan import aim_points, pan_step
from ..dynamics.battery import Battery, energy_draw
from ..dynamics.unicycle import UnicycleLimits
from ..errors import ParameterError, ParameterTypeError, SimulationError
from ..evaluation import ViewSpec
from ..perception.base import TrackerBase
from ..perception.estimator import PerfectTargets
from ..perception.localizer import PerfectLocalizer
from ..personal_space import LOOKAHEAD, MARGIN, clear_goals
from ..rng import Seed, make_rng
from ..targets.base import MotionModel
from ..targets.visitors import Traffic
from ..world.navigation import NavigationParams
from ..world.region import Region
from .faults import FaultMasks, FaultSchedule
from .foresight import CELL, LAYER, SafetyField, safety_field
from .goal_motion import goal_velocities
from .keep_clear import GOAL_MARGIN, GOAL_REACH, Movers, open_plane_step
from .paths import sample_target_paths
from .perception_hooks import (
    Localizer,
    believed_state,
    feed_observers,
    pan_in_belief,
    pose_covariance,
    reset_state,
)
from .recorder import Recorder
from .scoring import score_sample
from .state import SimState
from .team import Team
from .trace import Trace
from .tracking_mode import TrackingLoop, TrackScoring
from .world_mode import WorldDriver, default_navigation

__all__ = ["Overrides", "Simulation"]

_FIELD_SPEED = 0.8
"""Share of the slowest live robot's top speed the safety field assumes."""

Overrides = Mapping[int, Sequence[float]] | FloatArray | None
"""Per-robot values for the next period: ``{robot: (a, b)}``, or an ``(M, 2)``
array whose NaN rows leave a robot alone, or None."""


def _stacked(value: Any, kind: type, n: int, name: str) -> Any:
    if isinstance(value, kind):
        return value
    items = list(value)
    if len(items) != n or not all(isinstance(i, kind) for i in items):
        raise ParameterError(f"{name} must be one {kind.__name__} or {n} of them (one per robot)")
    return kind.stack(items)  # type: ignore[attr-defined]


class Simulation:
    """A team of robots with pan cameras observing moving targets, stepped from outside.

    Parameters
    ----------
    spec : ViewSpec
        The evaluation model (eqs. 1-5).
    policy : Policy
        Plans groups, goals and assignment every ``dT``
        (:mod:`frontview.policies`; e.g. :class:`frontview.scheduling.Planner`).
    controller : Controller
        The tracking law of the unicycle bodies.
    robots : array_like, shape (M, 3)
        Initial poses ``x, y, heading``.
    targets : sequence of MotionModel
        One motion model per target.
    config : SimConfig
    limits : UnicycleLimits or sequence of them, optional
        One for the whole team, or one per robot; default :class:`UnicycleLimits`.
    battery : Battery or sequence of them, optional
        Likewise; default :class:`Battery`.
    camera : PanCamera or sequence of them, optional
        Likewise; default :class:`PanCamera` (pans at once).
    bodies : str or sequence of str, optional
        The registered body of the team or of each robot
        (:data:`frontview.bodies.BODIES`); default ``"unicycle"``.
    pans : array_like, shape (M,), optional
        Initial pan angles (world frame); default the headings.
    estimator : optional
        The target side of perception. A tracker
        (:class:`frontview.perception.TrackerBase`, e.g. ``"gnn"``) sees only the
        ``sensor``'s scans and the believed camera poses; the policy then gets
        its confirmed tracks and the pan cameras aim at them
        (:mod:`frontview.sim.tracking_mode`). Default perfect knowledge
        (:class:`~frontview.perception.PerfectTargets`). An older estimator
        with ``estimate(t, true_targets, rng)`` is still run, but reads the
        truth: a stand-in for tests.
    localizer : Localizer, optional
        Estimates the robot poses every ``dt`` from the ``pose_sensor``'s
        readings (:meth:`~frontview.perception.RobotLocalizer.localize`); the
        policy, the controllers, the pan servo and (in a world) the navigator
        use the estimates, the commands move the true robots. Default perfect.
        An object with only ``update(t, true_poses, rng)`` reads the truth
        (a test stand-in).
    sensor : SensorBase, optional
        The target sensor of a tracker (default
        :class:`frontview.sensors.CameraSensor` with its defaults).
    pose_sensor : SensorBase, optional
        The localizer's sensor (default ``localizer.default_sensor()``).
    scoring : TrackScoring, optional
        GOSPA's cut-off and order, also the observer mapping's cut-off
        (default ``TrackScoring()``: 1 m, p = 1).
    world : Region, optional
        The region S; default None, the open plane. The policy should place
        inside it too (the scenario builder gives it the world).
    navigation : NavigationParams, optional
        Robot radius and navigator settings in a world; default a 0.05 m radius.
    traffic : Traffic, optional
        Targets that come and go through the world's doorways, after ``targets``.
    idle : IdlePolicy, optional
        What released robots do in a world; default ``IdlePolicy("stop")``.
    threshold : float, optional
        The evaluation that counts as a good view in the trace; default the
        policy's ``threshold`` attribute, else 0.5.
    faults : FaultPlan, optional
        Breakdowns, camera failures, blind cameras and localization drift
        (:mod:`frontview.config.faults`): applied to the truth, and told to the
        policy only as the team could observe them (:mod:`frontview.sim.faults`).
    meta : dict, optional
        Extra JSON-able entries for :attr:`Trace.meta` (e.g. the scenario name).
    personal_space : float, optional
        The least distance between a robot's centre and a target's centre, m
        (>= 0; default 0, off). Every plan's goals are moved out of the
        believed targets' discs (:func:`frontview.personal_space.clear_goals`)
        and the robots avoid the believed targets as moving obstacles, in a
        world through the navigator and in the open plane through the same
        avoidance (:mod:`frontview.sim.keep_clear`, which states what the
        guarantee assumes). Goals that outside code overrides are not moved;
        the motion still keeps clear.
    foresight : float, optional
        With personal space in the open plane: seconds over which the team
        forecasts the believed targets and keeps robots out of pockets that
        close (:mod:`frontview.sim.foresight`; default 0, off;
        :data:`~frontview.sim.foresight.HORIZON`, 12 s, is the look measured on
        the v3 suite's ``open-crowded``, where it did not keep the clearance either).

    Examples
    --------
    One robot, one target walking along +x and facing it; a stand-in policy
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
    >>> sim = Simulation(spec=ViewSpec(2.0, 0.4), policy=Ahead(),
    ...                  controller=TrackingController(), robots=[[2.0, 0.0, 0.0]],
    ...                  targets=[ConstantVelocity(start=(0, 0), velocity=(0.1, 0))],
    ...                  config=SimConfig(duration=4.0, dt=0.05, plan_dt=0.5))
    >>> sim.reset(seed=1)
    SimState(t=0 s, robots=1, targets present=1, done=False)
    >>> sim.step(goals={0: (5.0, 0.0)}).goals.tolist()  # outside code takes over robot 0
    [[5.0, 0.0]]
    >>> while not sim.done:
    ...     _ = sim.step()
    >>> trace = sim.trace()
    >>> trace
    Trace(name='simulation', samples=81, t=0..4 s, robots=1, targets=1)
    >>> bool(trace.camera_eval[-1, 0] > 0.99), trace.goals[5, 0].tolist()
    (True, [5.0, 0.0])
    """

    def __init__(
        self,
        *,
        spec: ViewSpec,
        policy: Any,
        controller: Controller,
        robots: Any,
        targets: Sequence[MotionModel],
        config: SimConfig,
        limits: UnicycleLimits | Sequence[UnicycleLimits] | None = None,
        battery: Battery | Sequence[Battery] | None = None,
        camera: PanCamera | Sequence[PanCamera] | None = None,
        bodies: str | Sequence[str] = "unicycle",
        pans: Any = None,
        estimator: Any = None,
        localizer: Localizer | None = None,
        sensor: Any = None,
        pose_sensor: Any = None,
        scoring: TrackScoring | None = None,
        world: Region | None = None,
        navigation: NavigationParams | None = None,
        traffic: Traffic | None = None,
        idle: IdlePolicy | None = None,
        threshold: float | None = None,
        faults: FaultPlan | None = None,
        meta: dict[str, Any] | None = None,
        personal_space: float = 0.0,
        foresight: float = 0.0,
    ) -> None:
        for name, value, kind in (("spec", spec, ViewSpec), ("controller", controller, Controller),
                                  ("config", config, SimConfig)):
            if not isinstance(value, kind):
                raise ParameterTypeError(f"{name} must be a {kind.__name__}, got {value!r}")
        if not callable(getattr(policy, "plan", None)):
            raise ParameterTypeError(f"policy must have a plan(...) method, got {policy!r}")
        poses = as_matrix(robots, "robots", 3)
        if poses.shape[0] == 0:
            raise ParameterError("robots must hold at least one pose")
        m = poses.shape[0]
        self.targets = tuple(targets)
        if not all(isinstance(t, MotionModel) for t in self.targets) or not (
            self.targets or traffic is not None
        ):
            raise ParameterError("targets must be a non-empty sequence of MotionModel")
        _check_world(world, navigation, traffic, idle)
        self.spec, self.policy, self.controller, self.config = spec, policy, controller, config
        self.world, self.navigation, self.traffic, self.idle = world, navigation, traffic, idle
        self.poses = poses
        self.limits = _stacked(UnicycleLimits() if limits is None else limits,
                               UnicycleLimits, m, "limits")
        self.battery = _stacked(Battery() if battery is None else battery, Battery, m, "battery")
        self.camera = _stacked(PanCamera() if camera is None else camera, PanCamera, m, "camera")
        kinds = (bodies,) * m if isinstance(bodies, str) else tuple(bodies)
        if len(kinds) != m:
            raise ParameterError(f"bodies must be one name or {m} of them, got {len(kinds)}")
        for body_name in kinds:
            BODIES.lookup(body_name)
        self.team = Team(kinds, self.limits)
        if pans is None:
            self.pans = poses[:, 2].copy()
        else:
            self.pans = np.asarray(pans, dtype=np.float64)
            if self.pans.shape != (m,) or not np.all(np.isfinite(self.pans)):
                raise ParameterError(f"pans must be {m} finite angles, got {pans!r}")
        self.estimator: Any = PerfectTargets() if estimator is None else estimator
        self.localizer: Localizer = PerfectLocalizer() if localizer is None else localizer
        if not isinstance(self.localizer, Localizer):
            raise ParameterTypeError(
                f"localizer must have update(t, true_poses, rng), got {localizer!r}")
        self.pose_sensor = pose_sensor
        if pose_sensor is None and type(self.localizer) is not PerfectLocalizer:
            try:
                self.pose_sensor = self.localizer.default_sensor()  # type: ignore[attr-defined]
            except (AttributeError, NotImplementedError):
                self.pose_sensor = None  # an old-style localizer: update(t, true_poses, rng)
        _check_fits(self.pose_sensor, self.localizer, "pose_sensor", "localizer", "poses")
        self.tracking: TrackingLoop | None = None
        if isinstance(self.estimator, TrackerBase):
            from ..sensors.camera import CameraSensor

            target_sensor = CameraSensor() if sensor is None else sensor
            _check_fits(target_sensor, self.estimator, "sensor", "estimator", "targets")
            period = getattr(target_sensor, "period", None)
            every = (config.steps_per_plan if period is None
                     else max(1, round(period / config.dt)))
            options = getattr(self.estimator, "options", None)
            self.tracking = TrackingLoop(
                target_sensor, self.estimator, TrackScoring() if scoring is None else scoring,
                every, world, lead_time=float(getattr(options, "lead_time", 0.0)))
        elif sensor is not None:
            raise ParameterError("sensor needs a tracker as estimator (frontview.perception."
                                 "TRACKERS); the perfect estimator senses nothing")
        default_thr = getattr(policy, "threshold", None)
        self.threshold = float(threshold if threshold is not None
                               else default_thr if isinstance(default_thr, (int, float))
                               else 0.5)
        if faults is not None and not isinstance(faults, FaultPlan):
            raise ParameterTypeError(f"faults must be a FaultPlan or None, got {faults!r}")
        self.faults = faults
        if not isinstance(personal_space, (int, float)) or isinstance(personal_space, bool):
            raise ParameterTypeError(f"personal_space must be a number, got {personal_space!r}")
        if not (math.isfinite(personal_space) and personal_space >= 0.0):
            raise ParameterError(f"personal_space must be a finite number >= 0 (m), "
                                 f"got {personal_space!r}")
        self.personal_space = float(personal_space)
        if not isinstance(foresight, (int, float)) or isinstance(foresight, bool):
            raise ParameterTypeError(f"foresight must be a number of seconds, got {foresight!r}")
        if not (math.isfinite(foresight) and foresight >= 0.0):
            raise ParameterError(f"foresight must be a finite number >= 0 (s), got {foresight!r}")
        self.foresight = float(foresight)
        # what placement and avoidance keep: the bodies' tracking lag eats the margin, not s
        self._keep = self.personal_space * (1.0 + MARGIN)
        turn = np.broadcast_to(np.asarray(self.limits.max_turn_rate, dtype=np.float64), (m,))
        self._react = float(np.max(np.where(self.team.exact_velocity, 0.0, math.pi / turn)))
        self.meta = dict(meta or {})
        self.timing: dict[str, float] = {}
        self._started = False

    # ---------------------------------------------------------------- set-up

    @property
    def n_robots(self) -> int:
        """M."""
        return int(self.poses.shape[0])

    def reset(self, seed: Seed = None) -> SimState:
        """Start a run from the initial poses; returns the first :class:`SimState`.

        Parameters
        ----------
        seed : int, Generator or None
            Randomness of target motion, target estimation and localization
            (separate streams).
        """
        cfg = self.config
        rng = make_rng(seed)
        self._seed = seed if isinstance(seed, int) else None
        target_rng, self._estimate_rng = rng.spawn(2)
        # a third child: the first two (and so every existing seed's run) stay as they were
        (self._localize_rng,) = rng.spawn(1)
        self._schedule = None
        if self.faults is not None:  # a fourth child: the others' streams stay as they were
            (fault_rng,) = rng.spawn(1)
            self._schedule = FaultSchedule(self.faults, self.n_robots, cfg.duration, fault_rng)
        self._masks: FaultMasks | None = None
        reset_state(self.estimator, self.localizer, self.pose_sensor)
        if self.tracking is not None:
            self.tracking.reset(self.n_robots)
        self._perfect_poses = type(self.localizer) is PerfectLocalizer
        n_steps, dt = cfg.n_steps, cfg.dt
        m, k = self.n_robots, len(self.targets)
        self._times = np.arange(n_steps + 1, dtype=np.float64) * dt
        paths = sample_target_paths(self.targets, self._times, target_rng,
                                    traffic=self.traffic, world=self.world)
        k = paths.shape[1]
        self._paths = paths
        self._present_at = ~np.isnan(paths[..., 0])  # (T, K): who is in S at each step
        self._driver = None
        if self.world is not None:
            self._driver = WorldDriver(
                self.world, self.navigation or default_navigation(self.limits, dt),
                self.limits, dt, self.spec, self.idle or IdlePolicy(), self.poses,
            )
        self.recorder = Recorder(
            m, k, capacity=n_steps // cfg.record_every + 2,
            optional=() if self.tracking is None else ("gospa", "target_track",
                                                       "tracks_confirmed"))
        self._state = self.team.initial_state(self.poses)
        self._pan = self.pans.copy()
        self._energy = np.zeros(m)
        self._distance = np.zeros(m)
        self._alive = np.ones(m, dtype=bool)
        self._goals = np.full((m, 2), np.nan)
        self._goal_vel = np.zeros((m, 2))
        self._observer = np.full(k, -1, dtype=np.int64)
        self._plan: Any = None
        self._last_estimate: FloatArray | None = None
        self._believed = self._state[:, :3]
        self._pose_cov = np.zeros((m, 3, 3))
        self._i = 0
        self._sensed = -1  # the step whose localization (and plan, if due) is done
        self._goal_override: FloatArray | None = None
        self._command_override: FloatArray | None = None
        self._override_period = -1
        self._plan_s = self._step_s = 0.0
        # the targets as believed at the last plan (old-style estimators): time, poses, velocity
        self._belief: tuple[float, FloatArray, FloatArray] | None = None
        self._clear_stops = 0
        self._give_way = np.full(self.n_robots, -1)  # give_way's last candidates
        self._escaping = np.zeros(self.n_robots, dtype=bool)  # robots the field leads out
        self._field: SafetyField | None = None  # the crowd's safety field, a layer old at most
        self._started = True
        return self.state

    # ---------------------------------------------------------------- reading

    @property
    def done(self) -> bool:
        """Whether the run has reached its duration (no more steps)."""
        return self._started and self._i > self.config.n_steps

    @property
    def fraction(self) -> float:
        """Share of the run completed, in [0, 1]."""
        return min(1.0, self._i / max(1, self.config.n_steps))

    @property
    def time(self) -> float:
        """Simulated time of the current state, s."""
        return float(min(self._i, self.config.n_steps) * self.config.dt)

    @property
    def state(self) -> SimState:
        """The current :class:`SimState` (a snapshot)."""
        self._need_reset()
        i = min(self._i, self.config.n_steps)
        k = self._paths.shape[1]
        est = self._last_estimate if self._last_estimate is not None else np.full((k, 3), np.nan)
        cap = np.asarray(self.battery.capacity, dtype=np.float64)
        believed = self._believed if self._sensed == self._i else self._localized_view()
        return SimState(
            t=float(self._times[i]), step_index=i, robots=self._state.copy(),
            pan=self._pan.copy(), believed=np.array(believed, copy=True),
            energy=self._energy.copy(), battery=np.clip(1.0 - self._energy / cap, 0.0, 1.0),
            available=self._alive.copy(), targets=self._paths[i].copy(),
            present=self._present_at[i].copy(), estimates=np.array(est, copy=True),
            plan=self._plan, goals=self._goals.copy(), observer=self._observer.copy(),
            done=self.done, **self._track_state(),
        )

    def _track_state(self) -> dict[str, Any]:
        if self.tracking is None:
            return {}
        conf = self.tracking.tracks.confirmed_tracks()
        _, robot = self.tracking._current(conf.time)
        return {"tracks": conf.poses(), "track_ids": conf.ids.copy(),
                "track_observer": robot.astype(np.int64)}

    def _localized_view(self) -> FloatArray:
        # the beliefs as of the last localization (the truth under perfect localization)
        return self._state[:, :3] if self._perfect_poses else self._believed

    def _need_reset(self) -> None:
        if not self._started:
            raise SimulationError("call reset(seed) before stepping or reading the state")

    # ---------------------------------------------------------------- acting

    def propose(self) -> Any:
        """The policy's plan for the coming period, made now (before any override).

        At the start of a period this localizes, estimates and plans (what
        :meth:`step` would do first), so outside code can read the proposal,
        then override some robots; calling it again changes nothing.
        Between planning steps it returns the plan in force.
        """
        self._need_reset()
        if self.done:
            raise SimulationError("the simulation is done; call reset(seed) to run again")
        self._sense(self._i)
        return self._plan

    def override(self, *, goals: Overrides = None, commands: Overrides = None) -> None:
        """Replace chosen robots' goals or body commands for the coming period.

        They apply to the current planning period: at its start (before or
        after :meth:`propose`) goals replace the policy's for the whole period
        and are held still; between planning steps (after :meth:`advance`)
        they apply at once, for the rest of the period. Commands (``(v,
        omega)`` for a unicycle, ``(vx, vy)`` for a disc) replace what the
        controller or the navigator would command. Both lapse when the next
        period starts. A robot with an empty battery ignores them.

        Parameters
        ----------
        goals, commands : mapping or ndarray, optional
            ``{robot: (a, b)}`` or an ``(M, 2)`` array with NaN rows for robots
            left alone.
        """
        self._need_reset()
        if goals is None and commands is None:
            return
        period = self._i // self.config.steps_per_plan
        if period != self._override_period:
            self._goal_override = self._command_override = None
            self._override_period = period
        if goals is not None:
            self._goal_override = self._as_override(goals, "goals")
            if self._sensed == self._i or self._i % self.config.steps_per_plan:
                self._apply_goal_override()  # the plan of this period is made: now
        if commands is not None:
            self._command_override = self._as_override(commands, "commands")

    def step(self, *, goals: Overrides = None, commands: Overrides = None) -> SimState:
        """Advance one planning period ``dT``, with optional overrides (see :meth:`override`).

        Returns the state at the start of the next period (at the end of the
        run, the last state, with ``done`` True).
        """
        self._need_reset()
        if self.done:
            raise SimulationError("the simulation is done; call reset(seed) to run again")
        self.override(goals=goals, commands=commands)
        per_plan, n_steps = self.config.steps_per_plan, self.config.n_steps
        while True:
            self._tick()
            i = self._i
            if i > n_steps or (i % per_plan == 0 and i < n_steps):
                break
        return self.state

    def advance(self, n: int = 1, *, goals: Overrides = None,
                commands: Overrides = None) -> SimState:
        """Advance ``n`` integration steps ``dt`` (planning where a period starts)."""
        self._need_reset()
        if not isinstance(n, int) or isinstance(n, bool) or n < 0:
            raise ParameterError(f"advance: n must be an int >= 0, got {n!r}")
        self.override(goals=goals, commands=commands)
        for _ in range(n):
            if self.done:
                break
            self._tick()
        return self.state

    def run(self, *, seed: Seed = None,
            progress: Callable[[float], None] | None = None) -> Trace:
        """Reset, step to the end and return the :class:`Trace`.

        Parameters
        ----------
        seed : int, Generator or None
        progress : callable, optional
            Called with 0 at the start, then the completed fraction (0..1) after
            every period.
        """
        self.reset(seed)
        if progress is not None:
            progress(self.fraction)  # 0.0: the run has started
        while not self.done:
            self.step()
            if progress is not None:
                progress(self.fraction)
        return self.trace()

    def trace(self, *, upto: int | None = None) -> Trace:
        """The :class:`Trace` recorded so far (its first ``upto`` samples, default all).

        The reference quantities (:attr:`Trace.single_camera_best`) are left
        to :func:`frontview.metrics.with_reference`.
        """
        self._need_reset()
        self.timing = {
            "plan_s": self._plan_s, "step_s": self._step_s,
            "steps": float(min(self._i, self.config.n_steps)),  # integration steps done
            "robots": float(self.n_robots), "plans": float(len(self.recorder._plan_times)),
        }
        return self.recorder.trace(upto=upto, spec=self.spec, world=self.world,
                                   threshold=self.threshold, meta=self._meta())

    # ---------------------------------------------------------------- the loop

    def _as_override(self, value: Any, name: str) -> FloatArray:
        m = self.n_robots
        out = np.full((m, 2), np.nan)
        if isinstance(value, Mapping):
            for robot, pair in value.items():
                if not isinstance(robot, (int, np.integer)) or not 0 <= int(robot) < m:
                    raise ParameterError(f"{name}: robot index must be in [0, {m}), got {robot!r}")
                out[int(robot)] = np.asarray(pair, dtype=np.float64).reshape(2)
        else:
            arr = np.asarray(value, dtype=np.float64)
            if arr.shape != (m, 2):
                raise ParameterError(f"{name} must have shape ({m}, 2), got {arr.shape}")
            out[:] = arr
        rows = ~np.isnan(out).any(axis=1)
        if not np.all(np.isfinite(out[rows])):
            raise ParameterError(f"{name} must be finite (NaN rows: no override)")
        return out

    def _apply_goal_override(self) -> None:
        over = self._goal_override
        if over is None:
            return
        rows = ~np.isnan(over[:, 0]) & self._alive
        self._goals = np.where(rows[:, None], over, self._goals)
        self._goal_vel = np.where(rows[:, None], 0.0, self._goal_vel)

    def _sense(self, i: int) -> None:
        """Localize at step ``i``, scan when due and, at a planning step, estimate and plan.

        The sensors (the pose sensor, the target sensor) are the only readers of
        the truth here; everything after them works on measurements and beliefs.
        """
        if self._sensed == i:
            return
        if i // self.config.steps_per_plan > self._override_period:
            # overrides lapse with their period (here, so propose() never sees stale ones)
            self._goal_override = self._command_override = None
        t = float(self._times[i])
        state = self._state
        if self._schedule is not None:
            self._masks = self._schedule.masks(t)
        # perfect localization is the truth: skip the call and the copies (the hot loop)
        if self._perfect_poses:
            self._believed = state[:, :3]
        elif self.pose_sensor is not None:
            readings = self.pose_sensor.measure(t, state[:, :3], self._localize_rng)
            self._believed = np.asarray(self.localizer.localize(readings),  # type: ignore[attr-defined]
                                        dtype=np.float64)
            self._pose_cov = pose_covariance(self.localizer, self.n_robots)
        else:  # an old-style localizer reads the truth itself
            self._believed = np.asarray(
                self.localizer.update(t, state[:, :3], self._localize_rng), dtype=np.float64)
        if self._masks is not None and self._masks.drift.any():
            self._believed = np.array(self._believed, dtype=np.float64, copy=True)
            self._believed[:, :2] += self._masks.drift
        self._sensed = i
        tracking = self.tracking
        if tracking is not None and i % tracking.scan_every == 0:
            bel_cams = np.column_stack([
                self._believed[:, :2], self._believed[:, 2] + (self._pan - state[:, 2])])
            tracking.scan(t, self._paths[i], np.column_stack([state[:, :2], self._pan]),
                          self._alive.copy(), self._estimate_rng, bel_cams, self._pose_cov)
        if i % self.config.steps_per_plan and not (
                tracking is not None and tracking.first_tracks()):
            return
        tic = time.perf_counter()
        if tracking is not None:
            self._plan_tracks(t, tracking)
        else:
            self._plan_targets(i, t)
        self._apply_goal_override()
        self.recorder.plan(t)
        self._plan_s += time.perf_counter() - tic

    def _plan_mask(self) -> np.ndarray:
        """The robots the team counts on: live batteries, less the faults it knows of."""
        if self._masks is None:
            return self._alive
        return self._alive & ~self._masks.unavailable

    def _plan_targets(self, i: int, t: float) -> None:
        """Plan on the estimates of the present targets (perfect, or an old-style estimator)."""
        state = self._state
        tgt, present = self._paths[i], self._present_at[i]
        alive, k = self._plan_mask(), self._paths.shape[1]
        feed_observers(self.estimator, state, self._pan, self._believed, alive, tgt[present],
                       self.world)
        # the estimator and the policy see only the targets present in S
        seen_now = np.asarray(self.estimator.estimate(t, tgt[present], self._estimate_rng))
        plan = self.policy.plan(self._believed, seen_now, available=alive.copy(),
                                energy_used=self._energy.copy(), previous=self._plan)
        goals = np.array(plan.robot_goals(), dtype=np.float64)
        observer = np.full(k, -1, dtype=np.int64)
        observer[present] = np.asarray(plan.observer(), dtype=np.int64)
        estimate = np.full((k, 3), np.nan)
        estimate[present] = seen_now
        goals[~alive] = np.nan
        if self._driver is not None:
            self._driver.learn(seen_now)
            goals = self._driver.idle_goals(self._believed[:, :2], goals, alive)
        velocity = _velocity(estimate, self._last_estimate, self.config.plan_dt)
        goals = self._clear(goals, seen_now, observer[present], velocity[present])
        self._goals, self._observer = goals, observer
        if self.config.goal_motion == "extrapolate":
            self._goal_vel = self._goal_velocities(estimate, self._last_estimate)
        if self.personal_space > 0.0:
            self._belief = (t, estimate, velocity)
        self._last_estimate, self._plan = estimate, plan

    def _plan_tracks(self, t: float, tracking: TrackingLoop) -> None:
        """Plan on the confirmed tracks (K_est of them): measurements and beliefs only."""
        alive = self._plan_mask()
        seen_now, conf = tracking.plan_inputs(t)
        # hysteresis compares targets by index: only valid for the same tracks in the same order
        previous = self._plan if tracking.same_tracks(conf) else None
        plan = self.policy.plan(self._believed, seen_now, available=alive.copy(),
                                energy_used=self._energy.copy(), previous=previous)
        goals = np.array(plan.robot_goals(), dtype=np.float64)
        tracking.planned(conf, plan.observer())
        goals[~alive] = np.nan
        if self._driver is not None:
            self._driver.learn(seen_now)
            goals = self._driver.idle_goals(self._believed[:, :2], goals, alive)
        self._goals = self._clear(goals, seen_now, tracking.plan_observer,
                                  np.asarray(conf.velocity[:, :2], dtype=np.float64))
        if self.config.goal_motion == "extrapolate":
            self._goal_vel = tracking.goal_velocities(goals)
        self._plan = plan

    def _clear(self, goals: FloatArray, believed: FloatArray, observer: Any,
               velocities: FloatArray) -> FloatArray:
        """The plan's goals moved out of the believed targets' personal space (if any), now
        and where the others walk over the next :data:`~frontview.personal_space.LOOKAHEAD`."""
        if self.personal_space == 0.0 or not len(believed):
            return goals
        clearance = 0.0 if self._driver is None else self._driver.clearance
        goals = clear_goals(goals, believed, observer, self.spec, self._keep,
                            world=self.world, clearance=clearance, velocities=velocities,
                            lookahead=LOOKAHEAD)
        # a goal where the crowd is closing moves out of it; with no safe place near, its
        # robot is released (the goal would draw it into the pocket)
        if self._field is not None:
            goals = self._field.nearest(goals, float(self._times[self._i]), GOAL_MARGIN,
                                        GOAL_REACH)
        return goals

    def _movers(self) -> Movers:
        """The present targets as the team believes them now, for the avoidance.

        Perfect perception: the truth, moving straight over the coming step
        (a target entering S at its end stands where it enters). A tracker:
        its confirmed tracks. An old-style estimator: its last estimates,
        extrapolated at the velocity of the last two.
        """
        i, dt = self._i, self.config.dt
        if self._driver is None:
            base = 0.5 * self._keep  # see keep_clear: half each
        else:
            base = max(self._keep - self._driver.params.radius, 0.0)
        t = float(self._times[i])
        if self.tracking is not None:
            conf = self.tracking.tracks.confirmed_tracks()
            pos, vel = conf.positions(t), np.array(conf.velocity[:, :2], dtype=np.float64)
            watcher = self.tracking.watchers(t)
        elif isinstance(self.estimator, PerfectTargets):
            now, then = self._paths[i, :, :2], self._paths[min(i + 1, len(self._paths) - 1), :, :2]
            here, there = ~np.isnan(now[:, 0]), ~np.isnan(then[:, 0])
            pos = np.where(here[:, None], now, then)[here | there]
            vel = np.where((here & there)[:, None], (then - now) / dt, 0.0)[here | there]
            watcher = self._observer[here | there]
        elif self._belief is None:
            pos, vel = np.empty((0, 2)), np.empty((0, 2))
            watcher = np.empty(0, dtype=np.int64)
        else:
            t0, est, est_vel = self._belief
            known = ~np.isnan(est[:, 0])
            pos, vel = est[known, :2] + est_vel[known] * (t - t0), est_vel[known]
            watcher = self._observer[known]
        # a walking target's disc grows by what it walks while a unicycle turns round
        return Movers(pos, vel, base + self._react * np.hypot(vel[:, 0], vel[:, 1]), watcher)

    def _crowd_field(self, movers: Movers, vmax: FloatArray, alive: np.ndarray,
                     t: float) -> SafetyField | None:
        """The safety field of the believed targets, recomputed every layer (None: off)."""
        if self.foresight == 0.0 or not alive.any():
            return None
        field = self._field
        if field is None or t - field.t0 >= field.layer - 1e-9:
            # a unicycle turns and ramps: the field assumes a share of the top speed
            speed = _FIELD_SPEED * float(vmax[alive].min())
            layer = max(LAYER, CELL / speed)
            field = safety_field(movers.positions, movers.velocities, self._keep, speed, t,
                                 horizon=max(self.foresight, layer), layer=layer)
            self._field = field
        return field

    def _tick(self) -> None:
        """One integration step: sense (and plan), pan, record, move."""
        i, cfg = self._i, self.config
        dt, n_steps = cfg.dt, cfg.n_steps
        self._sense(i)
        tic = time.perf_counter()
        state, alive, m = self._state, self._alive, self.n_robots
        tgt, present, observer = self._paths[i], self._present_at[i], self._observer
        # who can see: a live battery, and no broken, failed or blinded camera
        looking = alive if self._masks is None else alive & ~self._masks.dark
        tracking = self.tracking
        t = float(self._times[i])
        if tracking is None:
            # a robot with an empty battery observes nothing, whatever the plan said,
            # and nobody observes a target that has left
            seen = np.where(observer >= 0, looking[np.maximum(observer, 0)], False) & present
            obs = np.where(seen, observer, -1)
            aims = aim_points(tgt, obs, m)
        else:  # the pan servo aims at the robot's tracks (beliefs only)
            aims = tracking.aims(t, alive)
        if self._perfect_poses:
            self._pan = pan = pan_step(self._pan, state, aims, self.camera.max_pan_rate, dt)
        else:  # turned from where the robot believes it is and looks
            self._pan = pan = pan_in_belief(self._pan, state, self._believed, aims,
                                            self.camera.max_pan_rate, dt)
        if i % cfg.record_every == 0 or i == n_steps:
            extra: dict[str, Any] = {}
            if tracking is None:
                est = self._last_estimate
            else:  # scoring: the truth against the tracks (see tracking_mode)
                observer, ids, gospa, est = tracking.score(t, tgt)
                seen = np.where(observer >= 0, looking[np.maximum(observer, 0)], False) & present
                obs = np.where(seen, observer, -1)
                self._observer = obs
                self._last_estimate = est
                extra = {"gospa": gospa, "target_track": ids,
                         "tracks_confirmed": int(tracking.tracks.confirmed.sum())}
            cam, each = score_sample(state, pan, obs, tgt, present, self.spec, self.world)
            self.recorder.append(
                t=self._times[i], robots=np.column_stack([state[:, :3], pan]),
                targets=tgt, goals=self._goals, observer=obs, camera_eval=cam,
                target_eval=each, energy=self._energy, distance=self._distance,
                available=alive, active=present, robots_estimated=self._believed,
                targets_estimated=np.nan if est is None else est, **extra,
            )
        if i < n_steps:
            self._move(dt)
        self._step_s += time.perf_counter() - tic
        self._i = i + 1

    def _move(self, dt: float) -> None:
        state, alive, goals = self._state, self._alive, self._goals
        if self._masks is not None and self._masks.broken.any():
            alive = alive & ~self._masks.broken  # a broken robot halts where it is
        over = self._command_override
        space = self.personal_space
        if self._driver is None:
            view = state if self._perfect_poses else believed_state(state, self._believed)
            command = self.team.to_goals(view, goals, self._goal_vel, self.controller, dt)
            if over is not None:
                rows = ~np.isnan(over[:, 0])
                command = np.where(rows[:, None], over, command)
            if space > 0.0:  # the targets are moving obstacles (keep_clear)
                vmax = np.broadcast_to(np.asarray(self.limits.max_speed, dtype=np.float64),
                                       (self.n_robots,))
                movers = self._movers()
                t = float(self._times[self._i])
                new, moved, turned, stops = open_plane_step(
                    self.team, state, view, command, alive, dt, vmax, self._keep, movers,
                    memory=self._give_way, field=self._crowd_field(movers, vmax, alive, t), t=t,
                    idle=np.isnan(goals[:, 0]), escaping=self._escaping)
                self._clear_stops += stops
            else:
                new, moved, turned = self.team.step(state, command, dt, ~alive)
        else:  # the navigator's velocity, tracked by each body (world_mode)
            near = None if space == 0.0 else self._movers()
            new, moved, turned = self._driver.step(
                state, goals, alive, dt, self.team, over,
                believed=None if self._perfect_poses else self._believed,
                movers=None if near is None else near.as_tuple(),
                watchers=None if near is None else near.watcher)
        self._state = new
        draw = energy_draw(moved, turned, dt, self.battery, asleep=self._asleep(goals))
        capacity = self.battery.capacity
        self._energy = np.minimum(self._energy + np.where(self._alive, draw, 0.0), capacity)
        self._distance = self._distance + moved
        self._alive = self._energy < capacity
        if self.config.goal_motion == "extrapolate":
            goals = goals + self._goal_vel * dt
            if self._driver is not None:  # a goal drifting with its targets stays in S
                goals = self._driver.keep_free(goals)
            self._goals = goals

    def _asleep(self, goals: FloatArray) -> Any:
        """Robots asleep this step (camera off), when the plan puts its released robots to
        sleep: those with no goal, and those it sends to a spot of their own
        (``TeamPlan.hold``: a standby robot), while they drive there and wait."""
        plan = self._plan
        if self.battery.sleep_power is None or not getattr(plan, "sleep_released", False):
            return None
        idle = np.isnan(goals[:, 0])
        if getattr(plan, "hold", None) is None or not plan.released:
            return idle
        idle[list(plan.released)] = True
        return idle

    def _goal_velocities(self, estimate: FloatArray, last: FloatArray | None) -> FloatArray:
        """Mean velocity of each robot's targets over the last ``dT`` (0 at the first plan)."""
        return goal_velocities(estimate, last, self._observer, self._goals, self.config.plan_dt)

    def _meta(self) -> dict[str, Any]:
        cfg = self.config
        controller = {k: v for k, v in vars(self.controller).items() if not k.startswith("_")}
        kinds = self.team.kinds
        meta: dict[str, Any] = {
            "name": "simulation",
            "dt": cfg.dt,
            "plan_dt": cfg.plan_dt,
            "duration": cfg.duration,
            "goal_motion": cfg.goal_motion,
            "single_camera_max_targets": cfg.single_camera_max_targets,
            "controller": {"kind": self.controller.name, **controller},
            "bodies": kinds[0] if len(set(kinds)) == 1 else list(kinds),
            "seed": getattr(self, "_seed", None),
            "indexing": "robots and targets from 0 in arrays; camera i+1 in plots",
            "personal_space": self.personal_space,
        }
        if self.personal_space > 0.0 and self._driver is None:
            meta["personal_space_stops"] = self._clear_stops  # open-plane emergency stops
        if self.tracking is not None:
            meta["tracking"] = {
                "tracker": getattr(self.tracking.tracker, "name", type(self.tracking.tracker)
                                   .__name__),
                "sensor": getattr(self.tracking.sensor, "name", ""),
                "scan_every": self.tracking.scan_every,
                "gospa": self.tracking.scoring.to_dict(),
            }
        if self._schedule is not None and self.faults is not None:
            meta["faults"] = {**self.faults.to_dict(), "events": self._schedule.to_list()}
        if self._driver is not None:
            # the world is the trace's typed field, not a meta entry
            meta.update({k: v for k, v in self._driver.meta().items() if k != "world"})
            meta["traffic"] = None if self.traffic is None else self.traffic.to_dict()
        meta.update(self.meta)
        return meta


def _velocity(estimate: FloatArray, last: FloatArray | None, period: float) -> FloatArray:
    """Each target's velocity ``(K, 2)`` from its last two estimates (0 where one is missing)."""
    if last is None:
        return np.zeros((len(estimate), 2))
    vel = (estimate[:, :2] - last[:, :2]) / period
    return np.where(np.isnan(vel), 0.0, vel)


def _check_fits(sensor: Any, consumer: Any, sensor_name: str, consumer_name: str,
                role: str) -> None:
    """A sensor must sense what its consumer needs and produce what it consumes."""
    if sensor is None:
        return
    got = getattr(sensor, "role", role)
    if got != role:
        raise ParameterError(f"{sensor_name} must sense {role}, got a sensor of {got}: "
                             f"{sensor!r}")
    produces, consumes = getattr(sensor, "produces", None), getattr(consumer, "consumes", None)
    if isinstance(produces, type) and isinstance(consumes, type) and not issubclass(
            produces, consumes):
        raise ParameterError(
            f"{consumer_name} {getattr(consumer, 'name', type(consumer).__name__)!r} consumes "
            f"{consumes.__name__}, but {sensor_name} {getattr(sensor, 'name', '')!r} produces "
            f"{produces.__name__}")


def _check_world(world: Any, navigation: Any, traffic: Any, idle: Any) -> None:
    for name, value, kind in (("world", world, Region),
                              ("navigation", navigation, NavigationParams),
                              ("traffic", traffic, Traffic), ("idle", idle, IdlePolicy)):
        if value is not None and not isinstance(value, kind):
            raise ParameterTypeError(f"{name} must be a {kind.__name__} or None, got {value!r}")
        if value is not None and world is None and name != "world":
            raise ParameterError(f"{name} needs a world (a Region) to act in")
    if traffic is not None:
        traffic.check(world)


_ = math  # angles are wrapped by the bodies and the pan law
