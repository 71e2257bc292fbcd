"""Navigation for a team of disc robots: roadmap paths, path following, collision avoidance.

The pure pieces are :func:`preferred_velocities` (head for the current
waypoint) and :func:`frontview.world.avoidance.safe_velocities` (keep apart
and off the walls). :class:`Navigator` is the stateful shell the simulator
holds: it plans paths when goals change (a goal that drifts a little keeps
its path, with the end moved, while the path's last bend sees it), moves each
robot's waypoint along its path (skipping to the farthest waypoint already in
clear view, and replanning when a robot has been pushed out of sight of its
path), and returns safe velocities every step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from .._validate import FloatArray, as_matrix
from ..errors import InputShapeError, ParameterTypeError, PlanningError
from ._geometry import EdgeIndex, ring_edges
from .avoidance import _movers, _safe_velocities
from .region import Region
from .roadmap import Roadmap

__all__ = ["NavigationParams", "Navigator", "preferred_velocities"]

_LOOKAHEAD = 3  # waypoints checked for a clear view per step
_STUCK_SPEED = 0.1  # fraction of max_speed below which a robot that wants to move is held
_STUCK_STEPS = 10  # steps held before the right-hand-rule sidestep
_DETOUR_STEPS = 10  # steps of sidestepping


def preferred_velocities(
    positions: Any, waypoints: Any, max_speed: Any, *, dt: float
) -> FloatArray:
    """Straight at each robot's waypoint at full speed, slowing to land on it within one step.

    Parameters
    ----------
    positions, waypoints : array_like, shape (M, 2)
    max_speed : float or array_like, shape (M,)
    dt : float
        Step length, seconds (> 0).

    Returns
    -------
    ndarray, shape (M, 2)
        Speed ``min(max_speed, distance / dt)``, 0 on the waypoint.

    Examples
    --------
    >>> preferred_velocities([[0.0, 0.0], [0.0, 0.0]], [[3.0, 4.0], [0.05, 0.0]], 1.0, dt=0.1)
    array([[0.6, 0.8],
           [0.5, 0. ]])
    """
    p = as_matrix(positions, "positions", 2)
    w = as_matrix(waypoints, "waypoints", 2)
    if w.shape != p.shape:
        raise InputShapeError(f"waypoints must have shape {p.shape}, got shape {w.shape}")
    if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
        raise PlanningError(f"dt must be finite and > 0, got {dt!r}")
    return _preferred(p, w, np.broadcast_to(np.asarray(max_speed, dtype=float), (len(p),)), dt)


def _preferred(p: FloatArray, w: FloatArray, vmax: FloatArray, dt: float) -> FloatArray:
    """:func:`preferred_velocities` on validated arrays."""
    d = w - p
    dist = np.hypot(d[:, 0], d[:, 1])
    speed = np.minimum(vmax, dist / dt)
    return d * (speed / np.maximum(dist, 1e-300))[:, None]


@dataclass(frozen=True, kw_only=True)
class NavigationParams:
    """Parameters of :class:`Navigator`.

    Parameters
    ----------
    radius : float
        Robot radius, metres (> 0).
    max_speed : float
        Speed limit, m/s (> 0).
    dt : float
        Control step, seconds (> 0).
    path_margin : float, optional
        Extra distance the planned paths keep from walls beyond ``radius``
        (so that avoidance has room to swerve), metres (>= 0).
    time_horizon, obstacle_time_horizon : float, optional
        ORCA horizons, seconds (> 0).
    goal_tolerance : float, optional
        A robot within this distance of its goal has arrived, metres (> 0).
    repair_distance : float, optional
        A goal that moves at most this far (a goal drifting with its targets)
        keeps its path around the obstacles, with only its last point moved,
        while the path's last bend still sees it; farther moves, and moves
        that hide the goal, plan a new path. Metres (>= 0; 0: every move
        plans anew).
    max_neighbors, max_edges : int, optional
        As :func:`~frontview.world.avoidance.safe_velocities`.

    Examples
    --------
    >>> NavigationParams(radius=0.2, max_speed=0.5, dt=0.1)  # doctest: +ELLIPSIS
    NavigationParams(radius=0.2, max_speed=0.5, dt=0.1, path_margin=0.05, ...)
    >>> NavigationParams(radius=0.2, max_speed=-0.5, dt=0.1)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: NavigationParams.max_speed must be > 0, got -0.5
    """

    radius: float
    max_speed: float
    dt: float
    path_margin: float = 0.05
    time_horizon: float = 2.0
    obstacle_time_horizon: float = 1.0
    goal_tolerance: float = 0.01
    repair_distance: float = 0.2
    max_neighbors: int = 8
    max_edges: int = 6

    def __post_init__(self) -> None:
        for name in ("radius", "max_speed", "dt", "time_horizon", "obstacle_time_horizon",
                     "goal_tolerance", "path_margin", "repair_distance"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or isinstance(value, bool):
                raise ParameterTypeError(f"NavigationParams.{name} must be a number, got {value!r}")
            zero_ok = name in ("path_margin", "repair_distance")
            ok = value >= 0 if zero_ok else value > 0
            if not (math.isfinite(value) and ok):
                rel = ">= 0" if zero_ok else "> 0"
                raise PlanningError(f"NavigationParams.{name} must be {rel}, got {value!r}")
        for name in ("max_neighbors", "max_edges"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise PlanningError(
                    f"NavigationParams.{name} must be an integer >= 0, got {value!r}"
                )


class Navigator:
    """Drives a team to its goals around obstacles without collisions (stateful shell).

    Parameters
    ----------
    world : Region
    params : NavigationParams

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    ...               obstacles=[[[4.5, 2.5], [5.5, 2.5], [5.5, 3.5], [4.5, 3.5]]])
    >>> nav = Navigator(room, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    >>> p = np.array([[1.0, 3.0], [9.0, 3.0]])
    >>> nav.set_goals(p, [[9.0, 3.0], [1.0, 3.0]])
    >>> for _ in range(200):
    ...     p = p + nav.step(p) * 0.1
    >>> bool(nav.arrived(p).all())
    True
    """

    def __init__(self, world: Region, params: NavigationParams) -> None:
        self.world = world
        self.params = params
        self.roadmap = Roadmap(world, params.radius + params.path_margin)
        # where a robot centre may be: a round erosion (the mitred one the roadmap uses is
        # conservative at corners, and would hide waypoints from robots that are fine)
        body = shapely.orient_polygons(world.free_space.buffer(-params.radius, quad_segs=8))
        self._body_edges = ring_edges(body)
        self._sight = EdgeIndex(self._body_edges)
        self.goals = np.zeros((0, 2))
        self.index = np.zeros(0, dtype=int)
        self.velocities = np.zeros((0, 2))
        self._held = np.zeros(0, dtype=int)
        self._detour = np.zeros(0, dtype=int)
        self.n_replans = 0
        self.n_repairs = 0
        self._radii = np.zeros(0)
        # every path's waypoints in one buffer (path i: flat[offsets[i]:offsets[i] + last[i]
        # + 1]), so that the per-step gathers and replans are array operations, not loops
        self._flat = np.zeros((0, 2))
        self._offsets = np.zeros(0, dtype=np.intp)
        self._last = np.zeros(0, dtype=np.intp)
        self._used = 0  # points of the flat buffer in use

    def __repr__(self) -> str:
        return f"Navigator(n_robots={len(self.goals)}, roadmap={self.roadmap!r})"

    @property
    def paths(self) -> list[FloatArray]:
        """Each robot's current path, from where it was planned to its goal, (n_i, 2) each."""
        return [self._flat[o:o + n + 1].copy()
                for o, n in zip(self._offsets.tolist(), self._last.tolist(), strict=True)]

    def set_goals(self, positions: Any, goals: Any, *, free: Any = None) -> None:
        """Plan paths for the robots whose goal changed (all of them the first time).

        Parameters
        ----------
        positions, goals : array_like, shape (M, 2)
        free : array_like of bool, shape (M,), optional
            Goals known to lie in the roadmap's shrunk free space (points that
            :meth:`Region.nearest_free` at the roadmap's clearance leaves put,
            such as its results): a repair skips that test for them.
        """
        p = as_matrix(positions, "positions", 2)
        g = as_matrix(goals, "goals", 2)
        if g.shape != p.shape:
            raise InputShapeError(f"goals must have shape {p.shape}, got shape {g.shape}")
        m = len(p)
        if len(self.goals) != m:
            self.goals = g.copy()
            self._flat = np.zeros((2 * m + 64, 2))
            self._flat[:m] = p
            self._offsets = np.arange(m, dtype=np.intp)
            self._last = np.zeros(m, dtype=np.intp)
            self._used = m
            self.index = np.zeros(m, dtype=int)
            self.velocities = np.zeros((m, 2))
            self._held = np.zeros(m, dtype=int)
            self._detour = np.zeros(m, dtype=int)
            changed = np.ones(m, dtype=bool)
        else:
            moved = np.hypot(*(g - self.goals).T)
            changed = moved > self.params.goal_tolerance
            self.goals = np.where(changed[:, None], g, self.goals)
            known = np.zeros(m, dtype=bool) if free is None else np.asarray(free, dtype=bool)
            if known.shape != (m,):
                raise InputShapeError(f"free must have shape ({m},), got shape {known.shape}")
            changed &= ~self._repair(changed & (moved <= self.params.repair_distance), known)
        self._plan(p, np.flatnonzero(changed))

    def _repair(self, small: np.ndarray, free: np.ndarray) -> np.ndarray:
        """Move the last point of the paths of ``small`` (their goal moved a little) to the new
        goal where the point before it still sees it; returns which were repaired."""
        which = np.flatnonzero(small & (self._last >= 1))
        done = np.zeros(len(small), dtype=bool)
        if not len(which):
            return done
        roadmap = self.roadmap
        end = self.goals[which]
        unsure = ~free[which]
        if unsure.any():
            end[unsure] = roadmap._nearest_free(end[unsure])
        last = self._offsets[which] + self._last[which]
        bend = self._flat[last - 1]
        ok = np.any(end != bend, axis=1)
        ok[ok] = roadmap._visible(bend[ok], end[ok])
        self._flat[last[ok]] = end[ok]
        done[which[ok]] = True
        self.n_repairs += int(ok.sum())
        return done

    def _plan(self, p: FloatArray, which: np.ndarray) -> None:
        if not len(which):
            return
        pts, lengths = self.roadmap._route_points(p[which], self.goals[which])
        lost = lengths == 0
        if lost.any():  # no path: the robot's path is where it stands
            ends = np.cumsum(lengths)
            parts = np.split(pts, ends[:-1])
            for k in np.flatnonzero(lost).tolist():
                parts[k] = p[which[k]][None]
            pts = np.concatenate(parts)
            lengths = np.where(lost, 1, lengths)
        self.index[which] = 0
        self.n_replans += len(which)
        total = len(pts)
        if self._used + total > len(self._flat):  # full: keep the other robots' paths only
            size = self._last + 1
            size[which] = 0
            kept = int(size.sum())
            starts = np.cumsum(size) - size
            gather = np.repeat(self._offsets - starts, size) + np.arange(kept)
            flat = np.zeros((2 * (kept + total) + 64, 2))
            flat[:kept] = self._flat[gather]
            self._flat, self._offsets, self._used = flat, starts, kept
        # new paths go after the used part of the buffer, so that a step that replans a few
        # robots moves no other path
        self._flat[self._used:self._used + total] = pts
        self._offsets[which] = self._used + np.cumsum(lengths) - lengths
        self._last[which] = lengths - 1
        self._used += total

    def _clear(self, p: FloatArray, q: FloatArray) -> np.ndarray:
        """Whether a robot centred at p can move straight to q without touching a wall."""
        return ~self._sight.crosses(p, q)

    def radii(self, m: int) -> FloatArray:
        """The robots' radii as the avoidance core takes them, shape (m,) (kept between steps)."""
        if len(self._radii) != m:
            self._radii = np.full(m, float(self.params.radius))
        return self._radii

    def step(self, positions: Any, *, max_speed: Any = None, movers: Any = None) -> FloatArray:
        """Safe velocities for this step; call ``set_goals`` first.

        Parameters
        ----------
        positions : array_like, shape (M, 2)
        max_speed : float or array_like, shape (M,), optional
            Per-robot speed limits for this step (each > 0); default
            ``params.max_speed`` for every robot.
        movers : tuple or None, optional
            ``(positions (K, 2), velocities (K, 2), radius)`` of discs that do
            not react (people): kept clear of as
            :func:`~frontview.world.avoidance.safe_velocities` says.

        Returns
        -------
        ndarray, shape (M, 2)
        """
        p = as_matrix(positions, "positions", 2)
        m = len(p)
        if m != len(self.goals):
            raise PlanningError(f"step got {m} robots but goals were set for {len(self.goals)}")
        prm = self.params
        vmax = np.broadcast_to(
            np.asarray(prm.max_speed if max_speed is None else max_speed, dtype=float), (m,)
        )
        if not np.all(np.isfinite(vmax) & (vmax > 0)):
            raise PlanningError(f"max_speed must be finite and > 0, got {vmax.tolist()!r}")
        hidden = self._advance(p)
        if hidden.any():  # pushed out of sight of the path: plan again from here
            self._plan(p, np.flatnonzero(hidden))
            self._advance(p)
        target = self._waypoints(self.index)
        vp = _preferred(p, target, vmax, prm.dt)
        # right-hand rule against deadlocks: a robot that wants to move but has been
        # held still for a while sidesteps to its right for a while
        detour = self._detour > 0
        if detour.any():
            vp[detour] = vp[detour] @ np.array([[0.0, -1.0], [1.0, 0.0]])
        # positions and speeds are checked above, the rest are ours: the unchecked core
        v = _safe_velocities(
            p, vp, self.radii(m), np.ascontiguousarray(vmax), self.world, prm.dt, self.velocities,
            prm.time_horizon, prm.obstacle_time_horizon, prm.max_neighbors, prm.max_edges,
            _movers(movers),
        )
        self.velocities = v
        wants = np.hypot(*vp.T) > 0.5 * vmax
        held = wants & (np.hypot(*v.T) < _STUCK_SPEED * vmax)
        self._held = np.where(held, self._held + 1, 0)
        start = (self._held >= _STUCK_STEPS) & ~detour
        self._detour = np.where(start, _DETOUR_STEPS, np.maximum(self._detour - 1, 0))
        self._held[start] = 0
        return v

    def _advance(self, p: FloatArray) -> np.ndarray:
        """Move each robot's waypoint index past reached waypoints and to the farthest clear one.

        Returns whether each robot's waypoint is out of its sight then.
        """
        flat, offsets, last = self._flat, self._offsets, self._last
        fast = self._sight.kernels()
        if fast is not None and len(p):
            return np.asarray(fast[0].advance(
                np.ascontiguousarray(p, dtype=np.float64), flat, offsets, last, self.index,
                float(self.params.goal_tolerance), _LOOKAHEAD, self._sight.edges, *fast[1]))
        for _ in range(_LOOKAHEAD):
            target = self._waypoints(self.index)
            at = (np.hypot(*(p - target).T) <= self.params.goal_tolerance) & (self.index < last)
            if not at.any():
                break
            self.index[at] += 1
        for ahead in range(1, _LOOKAHEAD + 1):
            nxt = np.minimum(self.index + ahead, last)
            cand = np.flatnonzero(nxt > self.index)
            if not len(cand):
                break
            q = self._waypoints(nxt[cand], cand)
            ok = self._clear(p[cand], q)
            self.index[cand[ok]] = nxt[cand[ok]]
        return ~self._clear(p, self._waypoints(self.index))

    def _waypoints(self, index: np.ndarray, robots: np.ndarray | None = None) -> FloatArray:
        """Waypoint ``index[j]`` of robot ``robots[j]`` (default: of every robot), (n, 2)."""
        start = self._offsets if robots is None else self._offsets[robots]
        return self._flat[start + index]

    def arrived(self, positions: Any) -> np.ndarray:
        """Whether each robot is within ``goal_tolerance`` of its path's end (goal, or nearest
        point of it with clearance)."""
        p = as_matrix(positions, "positions", 2)
        ends = self._flat[self._offsets + self._last]
        return np.asarray(np.hypot(*(p - ends).T) <= self.params.goal_tolerance)
