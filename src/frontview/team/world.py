"""The world node: the simulated truth of the targets, the team's sensors and the clock.

The world owns what no robot may read: where the targets really are. Robots
report their true body states (``truth``: the physics of a simulated body);
from those the world makes what each robot's sensors give it (``sense``: a
localization fix when localization is simulated, the targets its camera
detects and, in a region, the ranges to its neighbours) and, every ``dT``,
the target estimates of the tracking team (``targets``: step 1 of the paper's
loop, done by the scenario's estimator from the cameras' poses). Robot nodes
and leaders never see the truth itself.

In lock-step the world is the clock: a step at which it needs the robots'
true states (every step in a region or with simulated localization, else
every planning step) begins when every robot it expects has reported its
state at that step (a robot silent for ``step_timeout`` is no longer waited
for, until it speaks again); in between it runs ahead to the next such step.
In real time it steps every ``dt`` on the wall clock with what has arrived.

The target paths come from the scenario exactly as
:meth:`frontview.sim.Simulation.reset` draws them (:func:`target_paths`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .._validate import FloatArray
from ..perception.localizer import PerfectLocalizer
from ..rng import Seed, make_rng
from ..scenario.build import build_simulation
from ..scenario.schema import Scenario
from ..sim.paths import sample_target_paths
from ..sim.perception_hooks import feed_observers, reset_state
from .faults import FaultPlan
from .logs import NodeLog
from .messages import (
    Clock,
    Detections,
    Heartbeat,
    Message,
    Pose,
    Ranges,
    RobotTruth,
    Sense,
    TargetEstimates,
)
from .options import TeamOptions
from .runtime import ScenarioNode
from .transport import Transport

__all__ = ["TargetPaths", "WorldNode", "target_paths"]


@dataclass(frozen=True)
class TargetPaths:
    """Every target's true pose at every step, and the run's random streams.

    Attributes
    ----------
    times : ndarray, shape (T,)
    poses : ndarray, shape (T, K, 3)
        NaN while a target is not in S.
    present : ndarray of bool, shape (T, K)
    estimate_rng, localize_rng : Generator
        The streams of target estimation and localization.
    """

    times: FloatArray
    poses: FloatArray
    present: np.ndarray
    estimate_rng: np.random.Generator
    localize_rng: np.random.Generator


def target_paths(scenario: Scenario, seed: Seed) -> TargetPaths:
    """The target paths of ``scenario`` under ``seed``, drawn as the simulation draws them.

    Examples
    --------
    >>> from frontview.scenario import load_scenario
    >>> paths = target_paths(load_scenario("paper-fig6"), 0)
    >>> paths.poses.shape, paths.poses[50, 0].round(3).tolist()
    ((751, 2, 3), [0.39, 0.55, 0.0])
    """
    cfg = scenario.sim
    rng = make_rng(seed)
    target_rng, estimate_rng = rng.spawn(2)
    (localize_rng,) = rng.spawn(1)
    times = np.arange(cfg.n_steps + 1, dtype=np.float64) * cfg.dt
    poses = sample_target_paths(scenario.targets, times, target_rng, traffic=scenario.traffic,
                                world=scenario.world)
    return TargetPaths(times, poses, ~np.isnan(poses[..., 0]), estimate_rng, localize_rng)


class WorldNode(ScenarioNode):
    """The world simulator of a team run (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
    transport : Transport
    options : TeamOptions
    faults : FaultPlan, optional
        Link faults that touch the world's links (the default ones do not).
    log : NodeLog, optional
    """

    def __init__(self, scenario: Scenario, transport: Transport, *,
                 options: TeamOptions | None = None, faults: FaultPlan | None = None,
                 log: NodeLog | None = None) -> None:
        super().__init__("world", scenario, transport, options=options, faults=faults, log=log)
        keys = self.keys
        seed = self.options.seed if self.options.seed is not None else scenario.seed
        self.paths = target_paths(scenario, seed)
        sim = build_simulation(scenario)  # only for its estimator and localizer objects
        self.estimator, self.localizer = sim.estimator, sim.localizer
        reset_state(self.estimator, self.localizer)
        self.perfect_poses = type(self.localizer) is PerfectLocalizer
        m = len(scenario.robots)
        self.m = m
        start = np.array([rb.pose for rb in scenario.robots], dtype=np.float64)
        self.states = np.column_stack([start, np.zeros((m, 2))])
        self.pans = np.array([rb.heading if rb.pan is None else rb.pan
                              for rb in scenario.robots], dtype=np.float64)
        self.alive = np.ones(m, dtype=bool)
        self.previous = self.states[:, :2].copy()  # positions one step ago (neighbour speeds)
        self.truth_step = np.full(m, -1)
        self.expected = set(range(m))
        self.ready: set[str] = set()  # nodes that said they hear everyone they must
        self.silent_events: list[tuple[int, int]] = []
        # the sensors need the robots' true states every step in a region (lines of
        # sight, ranges) or when localization is simulated; in the open plane with exact
        # odometry only the tracking team's cameras do, at the planning steps
        need_every = scenario.world is not None or not self.perfect_poses
        self.truth_every = 1 if need_every else scenario.sim.steps_per_plan
        self.listen(keys.all_robots("truth"))
        self.listen(keys.leader("heartbeat"))
        self.listen(keys.all_robots("heartbeat"))

    def handle(self, message: Message) -> None:
        """Take in a robot's true state, or note the leader's hello."""
        if isinstance(message, RobotTruth):
            r = message.robot
            if 0 <= r < self.m and message.step >= self.truth_step[r]:
                self.states[r] = message.state
                self.pans[r] = message.pan
                self.alive[r] = message.alive
                self.truth_step[r] = message.step
                self.expected.add(r)
        elif isinstance(message, Heartbeat) and message.ready:
            self.ready.add(message.sender)

    # ------------------------------------------------------------ the loop

    def run(self) -> int:
        """Run the world to the end of the scenario; returns the number of steps done."""
        cfg, opts = self.scenario.sim, self.options
        nodes = {f"robot/{r}" for r in range(self.m)} | ({"leader"} if opts.leader else set())
        started = self.pump(lambda: bool((self.truth_step >= 0).all()) and nodes <= self.ready,
                            opts.startup_timeout)
        if not started:
            self.expected = {int(r) for r in np.flatnonzero(self.truth_step >= 0)}
        epoch = time.time() + (0.5 if opts.realtime else 0.0)
        self.send(self.keys.world("clock"), Clock(phase="start", epoch=epoch,
                                                  n_steps=cfg.n_steps,
                                                  truth_every=self.truth_every))
        if self.log is not None:
            self.log.write("world_start", n_steps=cfg.n_steps, dt=cfg.dt,
                           targets=self.paths.poses, epoch=epoch, started=started,
                           missing=[int(r) for r in np.flatnonzero(self.truth_step < 0)])
        for i in range(cfg.n_steps + 1):
            self.advance_to(i)
            if opts.realtime:
                self.sleep_until(time.monotonic() + (epoch + i * cfg.dt - time.time()))
            elif i > 0 and i % self.truth_every == 0:
                self._wait_for_states(i)
            self._sense(i)
            if self.stopped.is_set():
                return i
        self.send(self.keys.world("clock"), Clock(step=cfg.n_steps, t=float(self.paths.times[-1]),
                                                  phase="end", n_steps=cfg.n_steps))
        if self.log is not None:
            self.log.write("world_end", silent=self.silent_events, stats=self.stats.to_dict())
        return cfg.n_steps + 1

    def _wait_for_states(self, i: int) -> None:
        def pending() -> set[str]:
            return {f"robot/{r}" for r in self.expected
                    if self.truth_step[r] < i and not self.resolved("truth", f"robot/{r}", i)}

        for name in sorted(self.wait_for(pending, self.options.step_timeout)):
            r = int(name.split("/")[1])
            self.expected.discard(r)
            self.silent_events.append((i, r))
            if self.log is not None:
                self.log.write("silent", step=i, robot=r)

    def _sense(self, i: int) -> None:
        cfg = self.scenario.sim
        t = float(self.paths.times[i])
        tgt, present = self.paths.poses[i], self.paths.present[i]
        states = self.states
        believed = states[:, :3] if self.perfect_poses else np.asarray(
            self.localizer.update(t, states[:, :3], self.paths.localize_rng), dtype=np.float64)
        world = self.scenario.world
        ids = np.flatnonzero(present)
        if world is not None and ids.size:
            from ..world.visibility import line_of_sight

            sees = np.asarray(line_of_sight(states[:, None, :2], tgt[None, ids, :2], world),
                              dtype=bool).reshape(self.m, ids.size)
        else:
            sees = np.ones((self.m, ids.size), dtype=bool)
        speed = (states[:, :2] - self.previous) / cfg.dt if i > 0 else np.zeros((self.m, 2))
        for r in range(self.m):
            mine = ids[sees[r]]
            fix = None if self.perfect_poses else Pose(
                step=i, t=t, robot=r, pose=believed[r].copy(), covariance=np.full((3, 3), np.nan))
            ranges = None
            if world is not None:
                others = np.array([j for j in range(self.m) if j != r], dtype=np.int64)
                d = states[others, :2] - states[r, :2]
                ranges = Ranges(step=i, t=t, robot=r, ids=tuple(int(j) for j in others),
                                ranges=np.hypot(d[:, 0], d[:, 1]),
                                bearings=np.arctan2(d[:, 1], d[:, 0]),
                                velocities=speed[others])
            self.send(self.keys.robot(r, "sense"), Sense(
                step=i, t=t, robot=r, fix=fix, ranges=ranges,
                detections=Detections(step=i, t=t, robot=r, ids=tuple(int(k) for k in mine),
                                      poses=tgt[mine].copy())))
        self.previous = states[:, :2].copy()
        if i % cfg.steps_per_plan == 0:
            feed_observers(self.estimator, states, self.pans, believed, self.alive, tgt[present],
                           world)
            seen = np.asarray(self.estimator.estimate(t, tgt[present], self.paths.estimate_rng))
            estimates = np.full((tgt.shape[0], 3), np.nan)
            estimates[present] = seen
            self.send(self.keys.world("targets"), TargetEstimates(step=i, t=t,
                                                                   estimates=estimates))
            if self.log is not None:
                self.log.write("estimates", step=i, estimates=estimates)
        if i % max(1, round(self.options.heartbeat_period / cfg.dt)) == 0:
            self.send(self.keys.world("tick"), Clock(step=i, t=t, phase="step",
                                                     n_steps=cfg.n_steps))
            if self.log is not None:
                self.log.write("tick", step=i)

