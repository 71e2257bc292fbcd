"""The simulator in a region S: navigation, occlusion-aware evaluation and idle policies.

With a :class:`~frontview.world.Region`, :class:`frontview.sim.Simulator`
delegates three things to this module; without one nothing here runs and the
open-plane behaviour is unchanged.

Driving (:class:`WorldDriver`)
    Robots are discs of radius ``navigation.radius``. Every step the
    :class:`~frontview.world.Navigator` plans roadmap paths to the goals that
    changed and returns velocities that keep every pair at least ``2 radius``
    apart and every robot ``radius`` from every wall and obstacle, *for
    straight motion at that velocity over the step*. The robots are moved
    exactly so (``p += v dt``): the navigator's velocity replaces the tracking
    controller's command, because a unicycle's arcs, its heading lag and its
    acceleration ramps would void that guarantee. The body heading then turns
    towards the direction of travel at ``max_turn_rate`` (it is drawn and
    costs energy; the camera pans independently, the paper's holonomic
    pointing), speeds obey ``max_speed``, and acceleration limits are not
    modelled. An empty battery stops a robot on the spot; the others avoid it.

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
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._validate import FloatArray, non_negative, positive
from ..dynamics.unicycle import UnicycleLimits
from ..evaluation import ViewSpec
from ..world.navigation import NavigationParams, Navigator
from ..world.occupancy import OccupancyMap
from ..world.region import Region

__all__ = ["DEFAULT_RADIUS", "IDLE_POLICIES", "IdlePolicy", "WorldDriver", "default_navigation"]

DEFAULT_RADIUS = 0.05
"""Robot radius without a ``navigation`` setting, m: half the diagonal of a 7 cm Millibot."""

IDLE_POLICIES = ("stop", "busy-paths")
"""What released robots do in a world (see the module docstring)."""

_TWO_PI = 2.0 * math.pi
_MOVING = 1e-9  # m/s below which a robot's heading stays put


@dataclass(frozen=True, kw_only=True)
class IdlePolicy:
    """What robots without a task do (see the module docstring).

    Parameters
    ----------
    kind : {"stop", "busy-paths"}
        Default ``"stop"``.
    cell : float
        Occupancy grid cell, m (> 0); default 0.5.
    decay : float
        Factor on the old counts at every planning step, in (0, 1]; default 1
        (remember everything).
    min_spacing : float or None
        Least distance between two waiting spots, m; default ``d_opt``.
    warmup : int
        Target estimates the map must hold before robots are sent to it (>= 0);
        default 10.

    Examples
    --------
    >>> IdlePolicy(kind="busy-paths", cell=0.25)
    IdlePolicy(kind='busy-paths', cell=0.25, decay=1.0, min_spacing=None, warmup=10)
    >>> IdlePolicy(kind="wander")
    Traceback (most recent call last):
    ...
    ValueError: IdlePolicy.kind must be one of ('stop', 'busy-paths'), got 'wander'
    """

    kind: str = "stop"
    cell: float = 0.5
    decay: float = 1.0
    min_spacing: float | None = None
    warmup: int = 10

    def __post_init__(self) -> None:
        if self.kind not in IDLE_POLICIES:
            raise ValueError(f"IdlePolicy.kind must be one of {IDLE_POLICIES}, got {self.kind!r}")
        positive("IdlePolicy", "cell", self.cell)
        positive("IdlePolicy", "decay", self.decay)
        if self.decay > 1:
            raise ValueError(f"IdlePolicy.decay must be in (0, 1], got {self.decay!r}")
        if self.min_spacing is not None:
            positive("IdlePolicy", "min_spacing", self.min_spacing)
        if not isinstance(self.warmup, int) or isinstance(self.warmup, bool):
            raise TypeError(f"IdlePolicy.warmup must be an int, got {self.warmup!r}")
        non_negative("IdlePolicy", "warmup", self.warmup)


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

    def _check_start(self, p: FloatArray) -> None:
        r = self.params.radius
        free = np.asarray(self.world.is_free(p, clearance=r))
        if not free.all():
            i = int(np.flatnonzero(~free)[0])
            raise ValueError(
                f"robots[{i}] starts at {p[i].tolist()}, not {r} m clear of walls and "
                "obstacles (navigation.radius)"
            )
        gap = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))
        np.fill_diagonal(gap, np.inf)
        if len(p) > 1 and gap.min() < 2 * r:
            a, b = (int(x) for x in np.unravel_index(int(np.argmin(gap)), gap.shape))
            raise ValueError(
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
        out[ok] = self.world.nearest_free(goals[ok], clearance=self.clearance)
        return out

    def step(
        self, state: FloatArray, goals: FloatArray, alive: np.ndarray, dt: float
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Move the team one step towards ``goals`` (NaN: hold) without collisions.

        Returns the new body states ``(M, 5)``, and the distance driven and
        angle turned by each robot in the step.
        """
        p = state[:, :2]
        target = np.where(np.isnan(goals), self.hold, goals)
        target = np.where(alive[:, None], target, p)  # an empty battery: stay put
        self.navigator.set_goals(p, target)
        v = self.navigator.step(p, max_speed=self.vmax)
        v[~alive] = 0.0
        self.navigator.velocities[~alive] = 0.0
        out = state.copy()
        out[:, :2] = p + v * dt
        speed = np.hypot(v[:, 0], v[:, 1])
        heading = state[:, 2]
        want = np.arctan2(v[:, 1], v[:, 0])
        delta = np.remainder(want - heading + math.pi, _TWO_PI) - math.pi
        limit = self.turn_rate * dt
        turn = np.where(speed > _MOVING, np.clip(delta, -limit, limit), 0.0)
        out[:, 2] = np.remainder(heading + turn + math.pi, _TWO_PI) - math.pi
        out[:, 3] = speed
        out[:, 4] = turn / dt
        return out, speed * dt, np.abs(turn)
