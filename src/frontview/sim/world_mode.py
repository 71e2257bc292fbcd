"""The simulator in a region S: navigation, occlusion-aware evaluation and idle policies.

With a :class:`~frontview.world.Region`, :class:`frontview.sim.Simulation`
delegates three things to this module; without one nothing here runs and the
open-plane behaviour is unchanged.

Driving (:class:`WorldDriver`)
    Robots are discs of radius ``navigation.radius``. Every step the
    :class:`~frontview.world.Navigator` plans roadmap paths to the goals that
    changed and returns velocity references inside each robot's step-safety
    half-planes (:func:`frontview.world.safe_velocities`): moving straight at
    them keeps every pair at least ``2 radius`` apart and every robot
    ``radius`` from every wall. Each body tracks its reference within its own
    limits (:meth:`frontview.bodies.RobotBody.to_velocity`). A ``disc`` moves
    exactly at it, so the guarantee holds as it is. A ``unicycle`` moves on an
    arc, lags in heading and ramps its speed, so its actual step is checked:
    the arc lies in the triangle of its start, its end and the apex of its end
    tangents, and the step is safe when the end and the apex lie in the
    step-safety set (a convex set of displacements, safe at every point:
    :func:`frontview.world.step_is_safe`). A unicycle whose step fails the
    check makes an emergency stop instead: it stays where it is, with its
    speeds set to zero. Among movers (personal space), a unicycle that the
    tracked reference would bring into a mover's disc (or a wall, or a robot)
    within a short horizon, or that would leave itself no way out over a longer
    one, takes its command from :func:`frontview.sim.give_way.give_way`
    instead: the least violation over commands across its reachable set (turning
    on the spot, reversing, and an emergency stop among them), first steps safe
    from walls and robots; an emergency stop there still turns on the spot
    (a rotation does not move the disc, and a robot frozen facing a wall could
    never turn clear). Other robots whose step fails only the movers'
    constraints stop only when standing still leaves them farther from them
    than the step would (people walk on: a stopped robot gets walked into).
    ``mover_stops`` counts the stops for movers and ``cornered`` the robot-steps
    for which no command keeps to the movers' step-safety half-planes.
    **What the guarantee assumes**: robots start apart
    and clear of walls; an emergency stop takes effect within one step (as
    the motor cut of an empty battery does; the acceleration limits do not
    bound it); every robot's arc turns by less than ``pi`` in a step. An
    empty battery stops a robot on the spot; the others avoid it. Commands
    that outside code overrides are checked the same way, whatever the body.

Evaluation
    A target counts as seen by its observer only with a clear line of sight
    and inside the field of view at the camera's actual pan angle:
    :func:`frontview.world.evaluate_in_view` for ``target_eval`` and
    ``camera_eval``.

Idle robots (:class:`IdlePolicy`)
    ``stop``: a released robot holds the position where it was released
    (it still gives way to others). ``busy-paths``: the paper's "learning about
    the most transited paths in the region, so that the sensors would
    gravitate towards high-target-density areas" (Section VI). Every planning
    step the target estimates are added to an
    :class:`~frontview.world.OccupancyMap`, and released robots drive to its
    :meth:`~frontview.world.OccupancyMap.waiting_spots` (cells about
    ``d_opt`` from where targets usually walk), matched to robots by least
    total distance. Until the map holds ``warmup`` estimates they hold, as
    with ``stop``.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._validate import FloatArray
from ..config import DEFAULT_RADIUS, IdlePolicy
from ..dynamics.unicycle import UnicycleLimits
from ..errors import ScenarioError
from ..evaluation import ViewSpec
from ..world.avoidance import _steps_safe, step_is_safe
from ..world.navigation import NavigationParams, Navigator
from ..world.occupancy import OccupancyMap
from ..world.region import Region
from .give_way import GiveWay, arc_hull, give_way
from .team import Team

__all__ = ["WorldDriver", "default_navigation"]

_TWO_PI = 2.0 * math.pi


def default_navigation(limits: UnicycleLimits, dt: float) -> NavigationParams:
    """Navigation for Millibot-sized robots: radius :data:`DEFAULT_RADIUS`."""
    vmax = float(np.max(np.asarray(limits.max_speed)))
    return NavigationParams(radius=DEFAULT_RADIUS, max_speed=vmax, dt=dt)


class WorldDriver:
    """Drives a team through a region: the simulator's world-mode shell (see the module).

    Parameters
    ----------
    world : Region
    navigation : NavigationParams
        Its ``max_speed`` and ``dt`` are replaced by the robots' limits and the
        simulation step.
    limits : UnicycleLimits
        The team's (stacked) limits.
    dt : float
    spec : ViewSpec
    idle : IdlePolicy
    poses : ndarray, shape (M, 3)
        Start poses; they must be free of walls and of each other.
    """

    def __init__(
        self, world: Region, navigation: NavigationParams, limits: UnicycleLimits, dt: float,
        spec: ViewSpec, idle: IdlePolicy, poses: FloatArray,
    ) -> None:
        m = len(poses)
        self.world, self.spec, self.idle = world, spec, idle
        self.limits = limits
        self.vmax = np.broadcast_to(np.asarray(limits.max_speed, dtype=float), (m,)).copy()
        self.turn_rate = np.broadcast_to(
            np.asarray(limits.max_turn_rate, dtype=float), (m,)
        ).copy()
        self.params = replace(navigation, max_speed=float(self.vmax.max()), dt=float(dt))
        self.clearance = self.params.radius + self.params.path_margin
        self._check_start(poses[:, :2])
        self.navigator = Navigator(world, self.params)
        self.hold = poses[:, :2].copy()
        self._was_idle = np.zeros(m, dtype=bool)
        self.occupancy = (
            OccupancyMap(world, cell=idle.cell, decay=idle.decay)
            if idle.kind == "busy-paths" else None
        )
        self._seen = 0
        self._kept = np.zeros((0, 2))  # the last goals keep_free returned
        self.emergency_stops = 0
        self.mover_stops = 0  # of which for movers alone (standing still was better)
        self.cornered = 0  # robot-steps with no way to keep to the movers' step-safety sets
        self._choice: np.ndarray | None = None  # give_way's last candidates

    def _check_start(self, p: FloatArray) -> None:
        r = self.params.radius
        free = np.asarray(self.world.is_free(p, clearance=r))
        if not free.all():
            i = int(np.flatnonzero(~free)[0])
            raise ScenarioError(
                f"robots[{i}] starts at {p[i].tolist()}, not {r} m clear of walls and "
                "obstacles (navigation.radius)"
            )
        gap = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))
        np.fill_diagonal(gap, np.inf)
        if len(p) > 1 and gap.min() < 2 * r:
            a, b = (int(x) for x in np.unravel_index(int(np.argmin(gap)), gap.shape))
            raise ScenarioError(
                f"robots[{min(a, b)}] and robots[{max(a, b)}] start {gap[a, b]:.4g} m apart, "
                f"closer than 2 * navigation.radius = {2 * r}"
            )

    def meta(self) -> dict[str, Any]:
        """JSON-able settings for :attr:`Trace.meta`."""
        prm = self.params
        return {
            "world": self.world.to_mapping(),
            "navigation": {
                "radius": prm.radius, "path_margin": prm.path_margin,
                "time_horizon": prm.time_horizon,
                "obstacle_time_horizon": prm.obstacle_time_horizon,
                "goal_tolerance": prm.goal_tolerance, "max_neighbors": prm.max_neighbors,
                "max_edges": prm.max_edges,
            },
            "emergency_stops": self.emergency_stops,
            "mover_stops": self.mover_stops,
            "cornered": self.cornered,
            "idle": {
                "kind": self.idle.kind, "cell": self.idle.cell, "decay": self.idle.decay,
                "min_spacing": self.idle.min_spacing, "warmup": self.idle.warmup,
            },
        }

    def learn(self, estimates: FloatArray) -> None:
        """Add a planning step's target estimates ``(K, >=2)`` to the occupancy map."""
        if self.occupancy is not None and len(estimates):
            self.occupancy.add(estimates[:, :2])
            self._seen += len(estimates)

    def idle_goals(
        self, positions: FloatArray, goals: FloatArray, alive: np.ndarray
    ) -> FloatArray:
        """Goals for released robots, at a planning step: held positions or waiting spots.

        Parameters
        ----------
        positions : ndarray, shape (M, 2)
        goals : ndarray, shape (M, 2)
            The plan's goals, NaN for released robots.
        alive : ndarray of bool, shape (M,)

        Returns
        -------
        ndarray, shape (M, 2)
            ``goals`` with the released, live robots' rows filled: NaN again for
            ``stop`` (the trace records no goal), a waiting spot for
            ``busy-paths`` when the map has one for it.
        """
        idle = np.isnan(goals[:, 0]) & alive
        # a robot released just now holds where it is; one still idle keeps its spot
        fresh = idle & ~self._was_idle
        self.hold[fresh] = positions[fresh]
        self._was_idle = idle
        out = goals.copy()
        if self.occupancy is None or not idle.any() or self._seen < self.idle.warmup:
            return out
        who = np.flatnonzero(idle)
        spacing = self.spec.d_opt if self.idle.min_spacing is None else self.idle.min_spacing
        spots = self.occupancy.waiting_spots(
            len(who), min_spacing=spacing, spec=self.spec, clearance=self.clearance
        )
        if not len(spots):
            return out
        cost = np.hypot(*(positions[who, None, :] - spots[None]).transpose(2, 0, 1))
        rows, cols = linear_sum_assignment(cost)
        out[who[rows]] = spots[cols]
        # should the map later offer fewer spots, a robot waits at its last one
        self.hold[who[rows]] = spots[cols]
        return out

    def keep_free(self, goals: FloatArray) -> FloatArray:
        """Goals moved to the nearest point ``clearance`` from every wall (NaN rows stay)."""
        ok = ~np.isnan(goals[:, 0])
        if not ok.any():
            return goals
        out = goals.copy()
        # the roadmap's space is S shrunk by this clearance (its raster first, then shapely)
        out[ok] = self.navigator.roadmap._nearest_free(goals[ok])
        self._kept = out  # the navigator need not test these again (step)
        return out

    def step(
        self, state: FloatArray, goals: FloatArray, alive: np.ndarray, dt: float, team: Team,
        override: FloatArray | None = None, *, believed: FloatArray | None = None,
        movers: Any = None, watchers: np.ndarray | None = None,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Move the team one step towards ``goals`` (NaN: hold) without collisions.

        Parameters
        ----------
        state : ndarray, shape (M, 5)
        goals : ndarray, shape (M, 2)
        alive : ndarray of bool, shape (M,)
        dt : float
        team : Team
            The bodies that track the navigator's velocities.
        override : ndarray, shape (M, 2), optional
            Body commands that replace the tracking of some robots (NaN rows: none).
        believed : ndarray, shape (M, 3), optional
            The robots' believed poses (the localizer's). When given, the
            navigator plans, the bodies track and the step-safety check runs
            on the beliefs: the robots decide with what they know; the
            commands then move the true bodies (and a stop holds them).
            Default: the true poses (perfect localization).
        movers : tuple or None, optional
            ``(positions (K, 2), velocities (K, 2), radius)`` of discs the
            robots keep clear of without their reacting (see
            :func:`frontview.world.safe_velocities`), in the navigator and
            in the emergency-stop check.
        watchers : ndarray of int, shape (K,), optional
            The robot that films each mover (-1: none), for
            :func:`~frontview.sim.give_way.give_way`.

        Returns
        -------
        state, distance, turned
            The new body states ``(M, 5)``, and the distance driven and angle
            turned by each robot in the step.
        """
        view = state
        if believed is not None:  # decide on the beliefs (speeds are the body's own)
            view = np.array(state, dtype=np.float64, copy=True)
            view[:, :3] = believed
        p = view[:, :2]
        target = np.where(np.isnan(goals), self.hold, goals)
        target = np.where(alive[:, None], target, p)  # an empty battery: stay put
        kept = self._kept
        free = None if kept.shape != target.shape else np.all(target == kept, axis=1)
        self.navigator.set_goals(p, target, free=free)
        v = self.navigator.step(p, max_speed=self.vmax, movers=movers)
        v[~alive] = 0.0
        self.navigator.velocities[~alive] = 0.0
        command = team.to_velocity(view, v, dt)
        halt, handled = ~alive, None
        if movers is not None and len(movers[0]):
            way = self._give_way(view, command, v, alive, override, team, movers, dt, watchers)
            command, handled = way.command, way.handled
            self.cornered += int(way.cornered.sum())
            if way.stop.any():
                halt = halt | way.stop
                self.emergency_stops += int(way.stop.sum())
                self.mover_stops += int(way.stop.sum())
        check = ~team.exact_velocity
        if override is not None:
            rows = ~np.isnan(override[:, 0])
            command = np.where(rows[:, None], override, command)
            check = check | rows
        out, moved, turned = team.step(state, command, dt, halt)
        if check.any():
            if believed is None:
                out, moved, turned, _, _ = self._emergency_stops(state, out, moved, turned,
                                                                 check, dt, movers, handled)
                self.navigator.velocities = (out[:, :2] - p) / dt
            else:  # the robots check the step they predict from their beliefs
                predicted, _, _ = team.step(view, command, dt, halt)
                _, _, _, stop, spin = self._emergency_stops(view, predicted, moved, turned,
                                                            check, dt, movers, handled)
                stop &= ~np.all(predicted[:, :3] == view[:, :3], axis=1)
                spin &= stop
                if stop.any():
                    out = out.copy()
                    halt = stop & ~spin
                    out[halt, :3] = state[halt, :3]
                    out[halt, 3:] = 0.0
                    out[spin, :2] = state[spin, :2]  # the turn on the spot goes on
                    out[spin, 3] = 0.0
                    moved, turned = np.where(stop, 0.0, moved), np.where(halt, 0.0, turned)
                self.navigator.velocities = np.where(stop[:, None], 0.0, (predicted[:, :2] - p)
                                                     / dt)
        return out, moved, turned

    def _give_way(
        self, view: FloatArray, command: FloatArray, v: FloatArray, alive: np.ndarray,
        override: FloatArray | None, team: Team, movers: Any, dt: float,
        watchers: np.ndarray | None = None,
    ) -> GiveWay:
        """Unicycle commands that give way to the movers (:func:`~frontview.sim.give_way`)."""
        rows = alive & team.unicycle
        if override is not None:
            rows &= np.isnan(override[:, 0])
        if not rows.any():
            none = np.zeros(len(rows), dtype=bool)
            self._choice = None
            return GiveWay(command, none, none, none, np.full(len(rows), -1))
        q, u = np.asarray(movers[0], dtype=float), np.asarray(movers[1], dtype=float)
        rk = np.broadcast_to(np.asarray(movers[2], dtype=float), (len(q),))
        if self._choice is None or len(self._choice) != len(view):
            self._choice = np.full(len(view), -1)
        way = give_way(view, command, v, np.flatnonzero(rows), self.limits, self.world,
                       self.params.radius, view[:, :2], self.vmax, (q, u, rk), dt,
                       previous=self._choice, watchers=watchers)
        self._choice = way.choice
        return way

    def _emergency_stops(
        self, state: FloatArray, out: FloatArray, moved: FloatArray, turned: FloatArray,
        check: np.ndarray, dt: float, movers: Any = None, handled: np.ndarray | None = None,
    ) -> tuple[FloatArray, FloatArray, FloatArray, np.ndarray, np.ndarray]:
        """Robots ``check`` whose step leaves their step-safety set stay put, speeds zero.

        Among people (``movers``), a stopped robot still turns on the spot as its step
        did (a rotation does not move its disc; a robot frozen facing a wall could
        never turn clear of it). Returns the new states, distances and turns, which
        robots stopped and which of them turn on the spot.
        """
        p = state[:, :2]
        points = arc_hull(state, out)
        dtheta = np.remainder(out[:, 2] - state[:, 2] + math.pi, _TWO_PI) - math.pi
        # our own arrays, checked when the driver was made: the avoidance's unchecked core
        radii = self.navigator.radii(len(p))
        safe = _steps_safe(p, points, radii, self.vmax, self.world, float(dt), None)
        stop = check & (~safe | (np.abs(dtheta) >= math.pi))
        if movers is not None and len(movers[0]):
            # against the movers (people, who walk on), standing still is no refuge: a robot
            # whose step is safe from walls and robots stops for them only when that leaves
            # it farther from their discs than its step does (as keep_clear in the open plane)
            clear = check & ~stop
            if handled is not None:  # give_way weighed stopping for these already
                clear &= ~handled
            near = clear.copy()
            near[clear] = ~step_is_safe(p[clear], points[clear], self.params.radius,
                                        self.vmax[clear], None, dt=dt, movers=movers)
            near &= np.any(out[:, :2] != p, axis=1)
            if near.any():
                q, u = np.asarray(movers[0], dtype=float), np.asarray(movers[1], dtype=float)
                ahead = q + u * dt
                stay = _gap(p[near], ahead) > _gap(out[near, :2], ahead)
                self.mover_stops += int(stay.sum())
                # cornered: standing still fails the movers' constraints as well
                self.cornered += int((~step_is_safe(
                    p[near], np.repeat(p[near][:, None], 2, axis=1), self.params.radius,
                    self.vmax[near], None, dt=dt, movers=movers)).sum())
                stop[np.flatnonzero(near)[stay]] = True
        spin = np.zeros(len(p), dtype=bool)
        if not stop.any():
            return out, moved, turned, stop, spin
        self.emergency_stops += int(stop.sum())
        if movers is not None and len(movers[0]):
            spin = stop & (np.abs(dtheta) < math.pi)
        halt = stop & ~spin
        out = out.copy()
        out[halt, :3] = state[halt, :3]
        out[halt, 3:] = 0.0
        out[spin, :2] = state[spin, :2]
        out[spin, 3] = 0.0
        return out, np.where(stop, 0.0, moved), np.where(halt, 0.0, turned), stop, spin


def _gap(points: FloatArray, centres: FloatArray) -> FloatArray:
    """Each point's least distance to the centres."""
    return np.asarray(np.hypot(points[:, None, 0] - centres[None, :, 0],
                               points[:, None, 1] - centres[None, :, 1]).min(axis=1))
