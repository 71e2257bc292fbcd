"""The team leader: the paper's loop (Section IV.B) every ``dT`` on what it has heard.

:class:`PlanningCore` is the leader's mind, shared by the dedicated leader
node (:class:`LeaderNode`) and by every standby inside a robot node: it keeps
the latest pose, battery and word from each robot, the target estimates and
the last plan it saw, and at a planning step runs the scenario's registered
policy on them (estimate -> group -> place -> assign), exactly as
:class:`frontview.sim.Simulation` does in one process. A robot that has gone
silent is dropped from the plan (unavailable), so its targets go to others:
in lock-step when a wait for its pose times out (``step_timeout`` of wall
time without a word from it), in real time when it has not been heard from
for ``robot_timeout``. The leader answers queries for its latest plan
(``leader/last_plan``) from robots that missed it.

Leadership: the leader publishes a heartbeat every ``heartbeat_period`` and
its plan every ``dT``, both with its ``term``. A standby that has heard no
leader for ``leader_timeout`` (plus one ``dT`` per standby ahead of it)
takes over with a higher term, from the last plan it saw; a leader that hears
a higher term (or the same term from a leader ahead of it) steps down.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..config import IdlePolicy
from ..policies.base import TeamPlan
from ..scenario.build import build_policy
from ..scenario.schema import Scenario
from ..scheduling import Plan
from ..sim.goal_motion import goal_velocities
from ..sim.world_mode import WorldDriver, default_navigation
from .faults import FaultPlan
from .logs import NodeLog
from .messages import (
    Battery,
    Clock,
    Goal,
    Heartbeat,
    Message,
    PlanMessage,
    Pose,
    TargetEstimates,
)
from .options import TeamOptions
from .runtime import NodeRuntime, ScenarioNode
from .transport import Transport

__all__ = ["LeaderNode", "PlanningCore", "goal_velocities"]


def plan_from_message(data: dict[str, Any] | None) -> Plan | None:
    """The policy's plan carried by a :class:`PlanMessage` (None if it carries none)."""
    if data is None:
        return None
    if "hold" in data:
        hold = [[np.nan, np.nan] if h is None else h for h in data["hold"]]
        return TeamPlan.from_plan(Plan.from_dict(data), hold)
    return Plan.from_dict(data)


class PlanningCore:
    """What a leader knows and how it plans (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
    robot_timeout : float
        Real time: simulated seconds of silence after which a robot is dropped.
    lockstep : bool
        Lock-step: a robot is dropped when a wait for it times out
        (:attr:`silent`), whatever simulated time says (it may only be behind).
    """

    def __init__(self, scenario: Scenario, *, robot_timeout: float,
                 lockstep: bool = True) -> None:
        self.scenario = scenario
        self.policy = build_policy(scenario)
        self.robot_timeout = float(robot_timeout)
        self.lockstep = bool(lockstep)
        self.silent: set[int] = set()  # robots a lock-step wait gave up on
        m = len(scenario.robots)
        self.m = m
        self.believed = np.array([rb.pose for rb in scenario.robots], dtype=np.float64)
        self.energy = np.zeros(m)
        self.alive = np.ones(m, dtype=bool)
        self.heard = np.zeros(m)  # simulated time of the last word from each robot
        self.pose_step = np.full(m, -1)
        self.battery_step = np.full(m, -1)
        self.estimates: TargetEstimates | None = None
        self.last_plan: Plan | None = None
        self.last_estimate: FloatArray | None = None
        self.driver: WorldDriver | None = None
        if scenario.world is not None:
            from ..dynamics.unicycle import UnicycleLimits

            limits = UnicycleLimits.stack([rb.limits for rb in scenario.robots])
            self.driver = WorldDriver(
                scenario.world, scenario.navigation or default_navigation(limits,
                                                                          scenario.sim.dt),
                limits, scenario.sim.dt, scenario.view, scenario.idle or IdlePolicy(),
                self.believed)

    def take(self, message: Message) -> None:
        """Learn from a pose, battery, heartbeat, target estimates or someone else's plan."""
        sender_robot = _robot_of(message.sender)
        if sender_robot is not None and 0 <= sender_robot < self.m:
            self.heard[sender_robot] = max(self.heard[sender_robot], message.t)
            self.silent.discard(sender_robot)
        if isinstance(message, Pose) and 0 <= message.robot < self.m:
            if message.step >= self.pose_step[message.robot]:
                self.believed[message.robot] = message.pose
                self.pose_step[message.robot] = message.step
        elif isinstance(message, Battery) and 0 <= message.robot < self.m:
            if message.step >= self.battery_step[message.robot]:
                self.energy[message.robot] = message.energy
                self.alive[message.robot] = message.alive
                self.battery_step[message.robot] = message.step
        elif isinstance(message, TargetEstimates):
            if self.estimates is None or message.step >= self.estimates.step:
                self.estimates = message
        elif isinstance(message, PlanMessage):
            self.last_plan = plan_from_message(message.plan)
            self.last_estimate = np.array(message.estimates, copy=True)
            if self.driver is not None:
                hold = np.array([g.hold for g in message.goals]).reshape(-1, 2)
                ok = ~np.isnan(hold[:, 0])
                self.driver.hold[ok] = hold[ok]

    def available(self, t: float) -> np.ndarray:
        """The robots that can be planned for at ``t``: battery left and not silent."""
        if self.lockstep:
            out = self.alive.copy()
            out[list(self.silent)] = False
            return out
        return self.alive & (t - self.heard <= self.robot_timeout + 1e-9)

    def plan(self, step: int, t: float, *, term: int) -> PlanMessage:
        """Plan the period that starts at ``step`` with what is known now."""
        est = self.estimates
        k = 0 if est is None else est.estimates.shape[0]
        estimate = np.full((k, 3), np.nan) if est is None else np.array(est.estimates)
        present = ~np.isnan(estimate[:, 0])
        seen_now = estimate[present]
        alive = self.available(t)
        plan = self.policy.plan(self.believed.copy(), seen_now, available=alive.copy(),
                                energy_used=self.energy.copy(), previous=self.last_plan)
        goals = np.array(plan.robot_goals(), dtype=np.float64)
        observer = np.full(k, -1, dtype=np.int64)
        observer[present] = np.asarray(plan.observer(), dtype=np.int64)
        goals[~alive] = np.nan
        hold = np.full((self.m, 2), np.nan)
        if self.driver is not None:
            self.driver.learn(seen_now)
            goals = self.driver.idle_goals(self.believed[:, :2], goals, alive)
            hold = self.driver.hold.copy()
        velocity = np.zeros((self.m, 2))
        if self.scenario.sim.goal_motion == "extrapolate":
            velocity = goal_velocities(estimate, self.last_estimate, observer, goals,
                                       self.scenario.sim.plan_dt)
        self.last_plan, self.last_estimate = plan, estimate
        orders = tuple(
            Goal(robot=r, point=goals[r].copy(), velocity=velocity[r].copy(), hold=hold[r].copy(),
                 targets=tuple(int(x) for x in np.flatnonzero(observer == r)))
            for r in range(self.m))
        return PlanMessage(step=step, t=t, term=term, goals=orders,
                           observer=observer.astype(np.float64), estimates=estimate,
                           plan=plan.to_dict())


def _robot_of(sender: str) -> int | None:
    if sender.startswith("robot/"):
        try:
            return int(sender[6:])
        except ValueError:
            return None
    return None


class LeaderRole:
    """Leadership bookkeeping: terms, who leads, when to take over or step down.

    Parameters
    ----------
    priority : int
        0 for the dedicated leader, 1 + rank for the standby of that rank.
    """

    def __init__(self, priority: int, *, leading: bool) -> None:
        self.priority = int(priority)
        self.leading = bool(leading)
        self.term = 0
        self.best: tuple[int, int] = (0, 10**9)  # (term, priority) of the leader we follow
        self.heard_t = 0.0  # simulated time of the last word from a leader
        self.took_over: list[tuple[int, float]] = []  # (term, t)

    def hear(self, term: int, priority: int, t: float) -> None:
        """Another node leads with ``term`` at ``priority`` (a heartbeat or a plan)."""
        self.heard_t = max(self.heard_t, t)
        if (term, -priority) >= (self.best[0], -self.best[1]):
            self.best = (term, priority)
        if self.leading and (term, -priority) > (self.term, -self.priority):
            self.leading = False  # someone with a better claim leads

    def maybe_take_over(self, t: float, silence: float) -> bool:
        """Take over if no leader has been heard for ``silence`` s; returns whether it did."""
        if self.leading or t - self.heard_t <= silence + 1e-9:
            return False
        self.leading = True
        self.term = max(self.term, self.best[0]) + 1
        self.best = (self.term, self.priority)
        self.took_over.append((self.term, t))
        return True


def priority_of(sender: str, succession: tuple[int, ...]) -> int:
    """The leadership priority of node ``sender``: 0 the leader node, 1 + rank a standby."""
    r = _robot_of(sender)
    if r is None:
        return 0
    return 1 + succession.index(r) if r in succession else 10**6


class LeaderNode(ScenarioNode):
    """The dedicated leader process: plans every ``dT``, publishes plans and heartbeats.

    Parameters
    ----------
    scenario : Scenario
    transport : Transport
    options : TeamOptions
    faults : FaultPlan, optional
    log : NodeLog, optional
    """

    def __init__(self, scenario: Scenario, transport: Transport, *,
                 options: TeamOptions | None = None, faults: FaultPlan | None = None,
                 log: NodeLog | None = None) -> None:
        super().__init__("leader", scenario, transport, options=options, faults=faults, log=log)
        keys = self.keys
        self.core = PlanningCore(scenario, robot_timeout=self.options.robot_timeout,
                                 lockstep=not self.options.realtime)
        self.role = LeaderRole(0, leading=True)
        self.succession = self.options.succession(len(scenario.robots))
        self.clock: Clock | None = None
        self.ended = False
        self.world_step = -1
        self.latency: list[float] = []
        self.latest: PlanMessage | None = None
        self.answer(keys.leader("last_plan"),
                    lambda request: self.latest if self.role.leading else None)
        for topic in ("pose", "battery", "heartbeat"):
            self.listen(keys.all_robots(topic))
        self.listen(keys.world("targets"))
        self.listen(keys.world("clock"))
        self.listen(keys.world("tick"))
        self.listen(keys.leader("plan"))
        self.listen(keys.leader("heartbeat"))

    def handle(self, message: Message) -> None:
        """Update the planning core, the clock and the leadership."""
        if isinstance(message, Clock):
            if message.phase == "start":
                self.clock = message
            elif message.phase == "end":
                self.ended = True
            self.world_step = max(self.world_step, message.step)
            return
        if isinstance(message, PlanMessage) or (isinstance(message, Heartbeat)
                                                and message.role == "leader"):
            self.role.hear(message.term, priority_of(message.sender, self.succession), message.t)
        self.core.take(message)

    def run(self) -> int:
        """Lead until the world ends; returns the number of plans published."""
        cfg, opts = self.scenario.sim, self.options
        hello = time.monotonic() + opts.startup_timeout
        robots = {f"robot/{r}" for r in range(self.core.m)}
        while self.clock is None and time.monotonic() < hello and not self.stopped.is_set():
            self.send(self.keys.leader("heartbeat"), Heartbeat(
                role="leader", term=self.role.term, ready=robots <= self.heard_from))
            self.pump(lambda: self.clock is not None, 0.2)
        if self.clock is None:
            return 0
        self.start_pulse(self.keys.leader("heartbeat"), lambda: Heartbeat(
            step=self.step, t=self.step * cfg.dt, role="leader", term=self.role.term)
            if self.role.leading else Heartbeat(step=self.step, t=self.step * cfg.dt,
                                                 role="standby", term=self.role.term))
        per_plan = cfg.steps_per_plan
        hb_every = max(1, round(opts.heartbeat_period / cfg.dt))
        plans = 0
        next_hb = 0
        for i in range(0, cfg.n_steps + 1, per_plan):
            t = i * cfg.dt
            # heartbeats in between, as the world's clock moves on
            while next_hb < i:
                if not self.pump(lambda: self.world_step >= next_hb or self.ended,  # noqa: B023
                                 opts.step_timeout * (1 if not opts.realtime else 10)):
                    break
                if self.role.leading:
                    self.send(self.keys.leader("heartbeat"), Heartbeat(
                        step=next_hb, t=next_hb * cfg.dt, role="leader", term=self.role.term))
                next_hb += hb_every
            if self.ended or self.stopped.is_set():
                break
            self.advance_to(i)
            if opts.realtime:
                epoch = self.clock.epoch
                self.sleep_until(time.monotonic() + (epoch + (i + 0.25) * cfg.dt - time.time()))
            else:
                self._wait_for_inputs(i, t)
            if self.role.leading:
                tic = time.perf_counter()
                msg = self.core.plan(i, t, term=self.role.term)
                self.latest = self.send(self.keys.leader("plan"), msg)
                self.latency.append(time.perf_counter() - tic)
                plans += 1
                if self.log is not None:
                    self.log.write("plan", step=i, term=self.role.term,
                                   latency=self.latency[-1],
                                   available=self.core.available(t))
        if self.log is not None:
            self.log.write("leader_end", plans=plans, stats=self.stats.to_dict())
        return plans

    def _wait_for_inputs(self, i: int, t: float) -> None:
        wait_for_inputs(self, self.core, i, t, skip=None)


def wait_for_inputs(node: NodeRuntime, core: PlanningCore, i: int, t: float, *,
                    skip: int | None) -> set[str]:
    """Lock-step: wait for the estimates and every live robot's pose and battery of step ``i``.

    Returns the robots given up on (silent for ``step_timeout``).
    """
    expected = [r for r in range(core.m) if r != skip and core.alive[r]
                and r not in core.silent]

    def pending() -> set[str]:
        out = {f"robot/{r}" for r in expected
               if not (node.resolved("pose", f"robot/{r}", i)
                       and node.resolved("battery", f"robot/{r}", i))}
        if not node.resolved("targets", "world", i):
            out.add("world")
        return out

    gone = node.wait_for(pending, node.options.step_timeout)  # type: ignore[attr-defined]
    core.silent |= {int(name.split("/")[1]) for name in gone if name.startswith("robot/")}
    return gone
