"""A robot node: its body, its controller, its pan camera, its battery, its radio.

Every integration step ``dt`` a robot node

1. reports its body's true state to the world (a simulated body only: this
   is the physics of the simulation, not a radio message);
2. reads its sensors (the world's ``sense``): its localization fix, the
   targets its camera detects and, in a region, the ranges to its neighbours;
3. tells the team its believed pose (with covariance), its battery every
   ``dT`` and a heartbeat every ``heartbeat_period``;
4. at a planning step, takes the plan of the leader it follows (waiting for
   it in lock-step); a robot that hears no plan holds its goal and keeps its
   camera on its targets; a standby robot whose leader has gone silent takes
   over and plans itself (:class:`~frontview.team.leader.PlanningCore`);
5. turns its camera towards its targets (:func:`frontview.controllers.pan_step`),
   drives one step towards its goal (its body's law in the open plane, the
   navigator with its neighbours in a region) and pays for it in energy.

Only the body (:class:`SimulatedBody`) knows the truth; everything the robot
decides with comes from its sensors and its radio. The arithmetic is the
in-process simulation's, one robot at a time, so a lock-step team reproduces
:class:`frontview.sim.Simulation` to the last bit in the open plane.

Hardware: a :class:`BodyDriver` is what a robot node needs from a body; a
driver for a real robot implements it (its ``truth`` returns None: there is
no world to tell) and the node runs unchanged.
"""

from __future__ import annotations

import time
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._validate import FloatArray
from ..bodies import BODIES
from ..config import IdlePolicy
from ..controllers.pan import aim_points, pan_step
from ..dynamics.battery import energy_draw
from ..dynamics.unicycle import UnicycleLimits
from ..errors import ParameterError
from ..scenario.schema import Scenario
from ..sim.perception_hooks import believed_state
from ..sim.team import Team
from ..sim.world_mode import WorldDriver, default_navigation
from .faults import FaultPlan
from .leader import LeaderRole, PlanningCore, priority_of, wait_for_inputs
from .logs import NodeLog
from .messages import (
    Battery,
    Clock,
    Heartbeat,
    Message,
    PlanMessage,
    PlanRequest,
    Pose,
    RobotTruth,
    Sense,
)
from .options import TeamOptions
from .runtime import ScenarioNode
from .transport import Transport

__all__ = ["BodyDriver", "RobotNode", "SimulatedBody"]


@runtime_checkable
class BodyDriver(Protocol):
    """What a robot node needs from its body (simulated or hardware).

    Attributes ``energy`` (J used), ``distance`` (m driven), ``alive`` (battery
    left) and ``pan`` (rad, world frame) are read after every step.
    """

    energy: float
    distance: float
    alive: bool
    pan: float

    def odometry(self) -> FloatArray:
        """The body's own pose estimate ``(3,)``."""
        ...

    def truth(self, step: int, t: float) -> RobotTruth | None:
        """The true state for the world simulator; None on hardware."""
        ...

    def aim(self, aims: FloatArray, dt: float) -> None:
        """Turn the camera towards ``aims`` ``(1, 2)`` (NaN: hold) for ``dt``."""
        ...

    def drive(self, goal: FloatArray, goal_velocity: FloatArray, belief: FloatArray,
              dt: float, neighbours: Any = None) -> None:
        """Drive ``dt`` towards ``goal`` ``(2,)`` (NaN: stop) given the believed pose."""
        ...


class SimulatedBody:
    """Robot ``robot`` of ``scenario`` as a simulated body (the robot-model protocol).

    Parameters
    ----------
    scenario : Scenario
    robot : int

    Examples
    --------
    >>> from frontview.scenario import load_scenario
    >>> body = SimulatedBody(load_scenario("paper-fig6"), 0)
    >>> body.drive(np.array([0.5, 0.3]), np.zeros(2), body.odometry(), 0.02)
    >>> bool(body.distance > 0), body.alive
    (True, True)
    """

    def __init__(self, scenario: Scenario, robot: int) -> None:
        if not 0 <= robot < len(scenario.robots):
            raise ParameterError(
                f"robot id must be in [0, {len(scenario.robots)}), got {robot}")
        spec = scenario.robots[robot]
        self.robot = robot
        self.body = BODIES.lookup(spec.body)(spec.limits)
        self.controller = scenario.controller
        self.battery, self.camera = spec.battery, spec.camera
        self.state = self.body.initial_state(np.array([spec.pose], dtype=np.float64))
        self.pan = float(spec.heading if spec.pan is None else spec.pan)
        self.energy, self.distance, self.alive = 0.0, 0.0, True
        self.perfect = scenario.perception is None or scenario.perception.localization == \
            "perfect"
        self.world = scenario.world
        self.driver: WorldDriver | None = None
        if scenario.world is not None:
            limits = UnicycleLimits.stack([rb.limits for rb in scenario.robots])
            starts = np.array([rb.pose for rb in scenario.robots], dtype=np.float64)
            self.team = Team([rb.body for rb in scenario.robots], limits)
            self.driver = WorldDriver(
                scenario.world,
                scenario.navigation or default_navigation(limits, scenario.sim.dt),
                limits, scenario.sim.dt, scenario.view, scenario.idle or IdlePolicy(), starts)
            self.positions = starts[:, :2].copy()  # the team as last sensed
            self.velocities = np.zeros_like(self.positions)
            self.team_goals = np.full_like(self.positions, np.nan)

    def __repr__(self) -> str:
        return f"SimulatedBody(robot={self.robot}, body={self.body.name!r})"

    def odometry(self) -> FloatArray:
        """The true pose (a simulated odometer is exact)."""
        return np.array(self.state[0, :3], copy=True)

    def truth(self, step: int, t: float) -> RobotTruth:
        """The body's true state."""
        return RobotTruth(step=step, t=t, robot=self.robot, state=self.state[0].copy(),
                          pan=self.pan, energy=self.energy, distance=self.distance,
                          alive=self.alive)

    def aim(self, aims: FloatArray, dt: float) -> None:
        """:func:`frontview.controllers.pan_step` within the camera's rate."""
        self.pan = float(pan_step(np.array([self.pan]), self.state, aims,
                                  self.camera.max_pan_rate, dt)[0])

    def sense_neighbours(self, ranges: Any) -> None:
        """Where the neighbours are, from ranges and bearings to them."""
        if self.driver is None or ranges is None:
            return
        ids = np.asarray(ranges.ids, dtype=np.int64)
        own = self.state[0, :2]
        self.positions[self.robot] = own
        if ids.size:
            self.positions[ids, 0] = own[0] + ranges.ranges * np.cos(ranges.bearings)
            self.positions[ids, 1] = own[1] + ranges.ranges * np.sin(ranges.bearings)
            self.velocities[ids] = ranges.velocities

    def drive(self, goal: FloatArray, goal_velocity: FloatArray, belief: FloatArray,
              dt: float, neighbours: Any = None) -> None:
        """One step of the body's law (open plane) or of the navigator (region)."""
        halt = np.array([not self.alive])
        if self.driver is None:
            state = self.state if self.perfect else believed_state(self.state, belief[None])
            command = self.body.to_goals(state, goal[None], goal_velocity[None],
                                         self.controller, dt)
            new, moved, turned = self.body.step(self.state, command, dt, halt=halt)
        else:
            new, moved, turned = self._navigate(goal, dt)
        self.state = new
        draw = float(energy_draw(moved, turned, dt, self.battery)[0])
        capacity = float(np.asarray(self.battery.capacity))
        self.energy = min(self.energy + (draw if self.alive else 0.0), capacity)
        self.distance = self.distance + float(moved[0])
        self.alive = self.energy < capacity

    def _navigate(self, goal: FloatArray, dt: float) -> tuple[FloatArray, Any, Any]:
        # the navigator's law is decentralised: a robot's velocity depends on its own path
        # and on its neighbours' positions and velocities only, so every robot runs it over
        # the team as it senses it and keeps its own row
        assert self.driver is not None
        r, m = self.robot, len(self.positions)
        states = np.zeros((m, 5))
        states[:, :2] = self.positions
        states[r] = self.state[0]
        goals = self.team_goals.copy()
        goals[r] = goal
        alive = np.ones(m, dtype=bool)
        alive[r] = self.alive
        nav = self.driver.navigator
        if len(nav.velocities) == m:
            mine = nav.velocities[r].copy()
            nav.velocities[:] = self.velocities
            nav.velocities[r] = mine
        new, moved, turned = self.driver.step(states, goals, alive, dt, self.team)
        return new[r:r + 1], moved[r:r + 1], turned[r:r + 1]

    def keep_free(self, goal: FloatArray) -> FloatArray:
        """A drifting goal kept clear of the walls (region only)."""
        if self.driver is None or np.isnan(goal[0]):
            return goal
        return np.asarray(self.driver.keep_free(goal[None]), dtype=np.float64)[0]

    def follow(self, plan: PlanMessage) -> None:
        """Learn the team's goals and hold points from a plan (region only)."""
        if self.driver is None:
            return
        goals = plan.goal_array()
        if goals.shape == self.team_goals.shape:
            self.team_goals = goals
        for g in plan.goals:
            if 0 <= g.robot < len(self.driver.hold) and not np.isnan(g.hold[0]):
                self.driver.hold[g.robot] = g.hold


class RobotNode(ScenarioNode):
    """Robot ``robot`` of ``scenario`` as a node of the team (see the module docstring).

    A robot that knows it missed a plan asks the leaders for it (a query on
    ``leader/last_plan``), up to :attr:`ASKS` times.

    Parameters
    ----------
    scenario : Scenario
    robot : int
    transport : Transport
    options : TeamOptions
    faults : FaultPlan, optional
    log : NodeLog, optional
    body : BodyDriver, optional
        Default :class:`SimulatedBody`.
    """

    #: how many times a robot asks for a plan it missed
    ASKS = 3

    def __init__(self, scenario: Scenario, robot: int, transport: Transport, *,
                 options: TeamOptions | None = None, faults: FaultPlan | None = None,
                 log: NodeLog | None = None, body: BodyDriver | None = None) -> None:
        super().__init__(f"robot/{robot}", scenario, transport, options=options, faults=faults,
                         log=log)
        keys = self.keys
        self.robot = int(robot)
        self.body: Any = SimulatedBody(scenario, robot) if body is None else body
        m = len(scenario.robots)
        self.succession = self.options.succession(m)
        self.standby = self.robot in self.succession
        rank = self.succession.index(self.robot) if self.standby else 0
        self.rank = rank
        self.core = PlanningCore(scenario, robot_timeout=self.options.robot_timeout,
                                 lockstep=not self.options.realtime) if self.standby else None
        leads_now = not self.options.leader and self.standby and rank == 0
        self.role = LeaderRole(1 + rank, leading=leads_now)
        self.senses: dict[int, Sense] = {}
        self.clock: Clock | None = None
        self.ended = False
        self.plan: PlanMessage | None = None  # the plan acted on
        self.incoming: PlanMessage | None = None  # the best plan heard, not yet acted on
        self.plan_resolved: set[int] = set()
        self.goal = np.full(2, np.nan)
        self.goal_velocity = np.zeros(2)
        self.targets: tuple[int, ...] = ()
        self.belief = self.body.odometry()
        self.takeovers: list[tuple[int, float]] = []
        self.latency: list[float] = []
        self.latest: PlanMessage | None = None  # the last plan this robot made as leader
        self.recovered = 0  # plans got by asking after missing them
        self.late = 0.0  # real time: how far behind its schedule this step started, s
        self.listen(keys.robot(robot, "sense"))
        self.listen(keys.world("clock"))
        self.listen(keys.leader("plan"))
        self.listen(keys.leader("heartbeat"))
        if self.standby:
            for topic in ("pose", "battery", "heartbeat"):
                self.listen(keys.all_robots(topic))
            self.listen(keys.world("targets"))
            self.answer(keys.leader("last_plan"),
                        lambda request: self.latest if self.role.leading else None)

    # ------------------------------------------------------------ receiving

    def handle(self, message: Message) -> None:
        """Sensors, clock, plans, leaders' heartbeats and (as a standby) the team's news."""
        if isinstance(message, Sense):
            # the world may run ahead of us: keep every step's readings until used
            self.senses[message.step] = message
            return
        if isinstance(message, Clock):
            if message.phase == "start":
                self.clock = message
            elif message.phase == "end":
                self.ended = True
            return
        if isinstance(message, PlanMessage):
            self.plan_resolved.add(message.step)
            self._hear_leader(message.term, message.sender, message.t)
            best = self.incoming or self.plan
            if best is None or (message.term, message.step) >= (best.term, best.step):
                self.incoming = message
        elif isinstance(message, Heartbeat) and message.role == "leader":
            self._hear_leader(message.term, message.sender, message.t)
        if self.core is not None:
            self.core.take(message)

    def lost(self, message: Message) -> None:
        """A plan that will not come this step still ends the wait for it."""
        if isinstance(message, PlanMessage):
            self.plan_resolved.add(message.step)

    def _hear_leader(self, term: int, sender: str, t: float) -> None:
        self.role.hear(term, priority_of(sender, self.succession), t)
        self.heard_wall["leader"] = time.monotonic()  # whoever leads, for waits

    # ------------------------------------------------------------ the loop

    def run(self) -> int:
        """Run to the end of the scenario; returns the number of steps done."""
        cfg, opts = self.scenario.sim, self.options
        hello = time.monotonic() + opts.startup_timeout
        need = {"leader"} if opts.leader else set()
        if self.standby:
            need |= {f"robot/{r}" for r in range(len(self.scenario.robots)) if r != self.robot}
        elif not opts.leader:
            need |= {f"robot/{self.succession[0]}"}
        while self.clock is None and time.monotonic() < hello and not self.stopped.is_set():
            self._send_truth(0)
            role = "leader" if self.role.leading else "standby" if self.standby else "robot"
            ready = need <= self.heard_from
            self.send(self.keys.robot(self.robot, "heartbeat"),
                      Heartbeat(role=role, term=self.role.term, ready=ready))
            if self.role.leading:
                self.send(self.keys.leader("heartbeat"),
                          Heartbeat(role="leader", term=self.role.term, ready=ready))
            self.pump(lambda: self.clock is not None, 0.2)
        if self.clock is None:
            return 0

        def pulse() -> Heartbeat:
            role = "leader" if self.role.leading else "standby" if self.standby else "robot"
            return Heartbeat(step=self.step, t=self.step * cfg.dt, role=role,
                             term=self.role.term)

        self.start_pulse(self.keys.robot(self.robot, "heartbeat"), pulse)
        done = 0
        for i in range(cfg.n_steps + 1):
            if self.stopped.is_set() or (self.ended and not any(s >= i for s in self.senses)):
                break
            self.advance_to(i)
            t = i * cfg.dt
            if opts.realtime:
                due = self.clock.epoch + (i + 0.5) * cfg.dt
                self.sleep_until(time.monotonic() + (due - time.time()))
                self.late = max(0.0, time.time() - due)
            else:
                if i > 0 and i % self.clock.truth_every == 0:
                    self._send_truth(i)
                if not self.pump(lambda: self._sensed(i), opts.startup_timeout):  # noqa: B023
                    break  # the world is gone
            self._step(i, t)
            done = i + 1
            if opts.realtime and i < cfg.n_steps and (i + 1) % self.clock.truth_every == 0:
                self._send_truth(i + 1)
        if self.log is not None:
            self.log.write("robot_end", steps=done, takeovers=self.takeovers,
                           recovered=self.recovered, stats=self.stats.to_dict())
        return done

    def _sensed(self, i: int) -> bool:
        return i in self.senses or self.resolved("sense", "world", i) or self.ended

    def _send_truth(self, i: int) -> None:
        truth = self.body.truth(i, i * self.scenario.sim.dt)
        if truth is not None:
            self.send(self.keys.robot(self.robot, "truth"), truth)

    def _step(self, i: int, t: float) -> None:
        cfg, opts = self.scenario.sim, self.options
        # this step's readings (in real time the latest there are)
        usable = [s for s in self.senses if s <= i]
        sense = self.senses[max(usable)] if usable else None
        for s in usable:
            if s < i:
                del self.senses[s]
        if sense is not None and sense.fix is not None:
            self.belief = np.array(sense.fix.pose, copy=True)
        else:
            self.belief = self.body.odometry()
        cov = np.zeros((3, 3)) if sense is None or sense.fix is None else sense.fix.covariance
        planning = i % cfg.steps_per_plan == 0
        beat = i % max(1, round(opts.heartbeat_period / cfg.dt)) == 0
        pose = Pose(step=i, t=t, robot=self.robot, pose=self.belief, covariance=cov)
        if planning or beat:
            pose = self.send(self.keys.robot(self.robot, "pose"), pose)
        battery = Battery(step=i, t=t, robot=self.robot, energy=self.body.energy,
                          level=max(0.0, 1.0 - self.body.energy
                                    / float(np.asarray(self.body.battery.capacity)))
                          if hasattr(self.body, "battery") else 1.0, alive=self.body.alive)
        if planning:
            battery = self.send(self.keys.robot(self.robot, "battery"), battery)
            role = "leader" if self.role.leading else "standby" if self.standby else "robot"
            self.send(self.keys.robot(self.robot, "heartbeat"),
                      Heartbeat(step=i, t=t, role=role, term=self.role.term))
        if self.role.leading and beat:
            self.send(self.keys.leader("heartbeat"),
                      Heartbeat(step=i, t=t, role="leader", term=self.role.term))
        if self.core is not None:  # a standby's own news, which it does not hear back
            self.core.take(pose)
            if planning:
                self.core.take(battery)
        if planning:
            self._plan_step(i, t)
        self._take_plan()
        self._aim(sense, cfg.dt)
        if self.log is not None and (i % cfg.record_every == 0 or i == cfg.n_steps):
            self.log.write(
                "step", step=i, t=t, pose=self.body.odometry(), pan=self.body.pan,
                belief=self.belief, goal=self.goal, energy=self.body.energy,
                distance=self.body.distance, alive=self.body.alive, targets=list(self.targets),
                term=-1 if self.plan is None else self.plan.term,
                plan_step=-1 if self.plan is None else self.plan.step, late=self.late)
        if i < cfg.n_steps:
            self.body.drive(self.goal, self.goal_velocity, self.belief, cfg.dt)
            if cfg.goal_motion == "extrapolate":
                self.goal = self.goal + self.goal_velocity * cfg.dt
                if hasattr(self.body, "keep_free"):
                    self.goal = self.body.keep_free(self.goal)

    def _plan_step(self, i: int, t: float) -> None:
        cfg, opts = self.scenario.sim, self.options
        if self.core is not None:
            silence = opts.leader_silence(cfg.plan_dt) + self.rank * cfg.plan_dt
            if self.role.maybe_take_over(t, silence):
                self.takeovers.append((self.role.term, t))
                if self.log is not None:
                    self.log.write("takeover", step=i, t=t, term=self.role.term)
            if self.role.leading:
                self._lead(i, t)
        if not opts.realtime and (self.plan is None or self.plan.step < i):
            # wait while a leader is heard from (it may be planning for long)
            def pending() -> set[str]:
                done = i in self.plan_resolved or self._has_plan(i)
                return set() if done else {"leader"}

            self.wait_for(pending, opts.step_timeout)
        # a plan that was sent but lost (or, in real time, a whole period without one):
        # ask the leader for it again, a few times
        missed = (i in self.plan_resolved if not opts.realtime
                  else i >= cfg.steps_per_plan and (self.plan is None or self.plan.step
                                                    < i - cfg.steps_per_plan))
        for _ in range(self.ASKS if missed else 0):
            if self._has_plan(i) or (self.plan is not None and self.plan.step >= i):
                break
            for reply in self.ask(self.keys.leader("last_plan"),
                                  PlanRequest(step=i, t=t, robot=self.robot),
                                  timeout=min(opts.step_timeout, 0.5)):
                if isinstance(reply, PlanMessage):
                    self.handle(reply)
            if self._has_plan(i):
                self.recovered += 1

    def _has_plan(self, i: int) -> bool:
        return self.incoming is not None and self.incoming.step >= i

    def _lead(self, i: int, t: float) -> None:
        assert self.core is not None
        if not self.options.realtime:
            wait_for_inputs(self, self.core, i, t, skip=self.robot)
        tic = time.perf_counter()
        msg = self.core.plan(i, t, term=self.role.term)
        sent = self.send(self.keys.leader("plan"), msg)
        self.latest = sent
        self.latency.append(time.perf_counter() - tic)
        if self.log is not None:
            self.log.write("plan", step=i, term=self.role.term, latency=self.latency[-1],
                           available=self.core.available(t))
        self.handle(sent)  # our own plan, as the others get it

    def _take_plan(self) -> None:
        new = self.incoming
        if new is None or (self.plan is not None
                           and (new.term, new.step) <= (self.plan.term, self.plan.step)):
            return
        if new.term < self.role.best[0]:
            return  # a deposed leader's plan
        self.plan, self.incoming = new, None
        if self.robot >= len(new.goals):
            return
        order = new.goals[self.robot]
        alive = self.body.alive
        self.goal = np.array(order.point, copy=True) if alive else np.full(2, np.nan)
        self.goal_velocity = np.array(order.velocity, copy=True) if alive else np.zeros(2)
        self.targets = order.targets
        if hasattr(self.body, "follow"):
            self.body.follow(new)

    def _aim(self, sense: Sense | None, dt: float) -> None:
        """Pan towards the centroid of the robot's targets: detected, else as planned."""
        if hasattr(self.body, "sense_neighbours") and sense is not None:
            self.body.sense_neighbours(sense.ranges)
        points = []
        if self.body.alive and self.targets:
            seen = {} if sense is None else dict(zip(sense.detections.ids,
                                                     sense.detections.poses, strict=True))
            for k in self.targets:  # ascending, as the in-process sum runs
                if k in seen:
                    points.append(seen[k][:2])
                elif (self.scenario.world is not None and self.plan is not None
                      and k < len(self.plan.estimates)
                      and not np.isnan(self.plan.estimates[k, 0])):
                    points.append(self.plan.estimates[k, :2])  # occluded: where it was planned
        if points:
            pts = np.array(points, dtype=np.float64)
            aims = aim_points(pts, np.zeros(len(pts), dtype=np.int64), 1)
        else:
            aims = np.full((1, 2), np.nan)
        self.body.aim(aims, dt)
