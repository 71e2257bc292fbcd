"""Unicycles giving way to people: commands picked from the reachable set.

A unicycle tracks the navigator's planar velocity with the heading law of
:func:`frontview.bodies.track_velocity`: it never reverses, it turns only
towards the reference, and an emergency stop froze it where it was. Giving
way to a person that walks on, this could pin it against a wall facing into
it, and the person walked into it (issue 16).

:func:`give_way` replaces the command of a unicycle only when the step it
would make, held for a short horizon, brings it closer to a mover (a person,
moving straight at its velocity) than the mover's disc allows. Then it tries a
fixed set of commands over the unicycle's whole range (forward, reverse,
standing, turning either way, turning in place), moves each through the
unicycle's own dynamics (:func:`frontview.dynamics.unicycle_step`: the speed
and turn limits, the acceleration ramps) over the horizon, and keeps those
whose first step lies in the step-safety set of walls and robots (the check
:meth:`~frontview.sim.world_mode.WorldDriver.step` makes afterwards). Among
them it takes the command of least worst violation of the movers' discs and of
the walls over the horizon (the first step against the movers' step-safety
half-planes, as :func:`frontview.world.step_is_safe`; later samples against
the discs themselves), then, on ties, the one that ends nearest to where the
reference leads and keeps a margin off the walls. Robots that are not
threatened keep their command bit for bit. Each robot looks only at the
movers within its reach over the horizon. In the open plane there are no
walls, and the robots pass through each other (``mates=False``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .._validate import FloatArray
from ..bodies.unicycle import HEADING_GAIN, track_velocity
from ..dynamics.unicycle import UnicycleLimits, modulo, unicycle_step
from ..world._geometry import closest_points_on_segments
from ..world.region import Region

__all__ = ["HORIZON", "WALL_MARGIN", "GiveWay", "arc_hull", "give_way"]

HORIZON = 1.5
"""Seconds over which a command is held and its consequences looked at."""
WALL_MARGIN = 0.1
"""Metres beyond the robot's radius kept off walls while giving way (room to turn and
reverse)."""
_SAMPLE = 0.1  # s between the horizon's samples after the first step
_SPEEDS = (0.5, 1.0)  # candidate speeds, fractions of max_speed
_DIRECTIONS = 16  # candidate directions, evenly round the circle
_TIE = 1e-9  # violations this close count as equal (m)
_TWO_PI = 2.0 * math.pi
_FAR = 1e9  # where padding movers stand (m): beyond every reach


class GiveWay(NamedTuple):
    """Result of :func:`give_way`.

    Attributes
    ----------
    command : ndarray, shape (M, 2)
        The commands, some replaced (the input array itself when none is).
    handled : ndarray of bool, shape (M,)
        Robots whose command was chosen against the movers here (the emergency
        stop for movers alone does not apply to them: the choice weighed it).
    stop : ndarray of bool, shape (M,)
        Robots for which an emergency stop was the best choice.
    cornered : ndarray of bool, shape (M,)
        Robots with no command whose step is safe from walls and robots and keeps to
        the movers' step-safety half-planes (the guarantee cannot hold for them).
    """

    command: FloatArray
    handled: np.ndarray
    stop: np.ndarray
    cornered: np.ndarray


def arc_hull(start: FloatArray, end: FloatArray) -> FloatArray:
    """Points ``(M, 2, 2)`` whose hull with the start holds each unicycle's arc: its end
    and the apex of its end tangents (as :mod:`frontview.sim.world_mode` checks them)."""
    p = start[:, :2]
    cx, cy = end[:, 0] - start[:, 0], end[:, 1] - start[:, 1]
    dtheta = modulo(end[:, 2] - start[:, 2] + math.pi, _TWO_PI) - math.pi
    reach = 0.5 * np.hypot(cx, cy) / np.maximum(np.cos(0.5 * dtheta), 1e-12)
    ax, ay = np.cos(start[:, 2]), np.sin(start[:, 2])
    reach[cx * ax + cy * ay < 0.0] *= -1.0  # reversing: the apex is behind
    out = np.empty((len(start), 2, 2))
    out[:, 0] = end[:, :2]
    out[:, 1, 0] = p[:, 0] + reach * ax
    out[:, 1, 1] = p[:, 1] + reach * ay
    return out


def give_way(
    state: FloatArray, command: FloatArray, reference: FloatArray, rows: np.ndarray,
    limits: UnicycleLimits, world: Region | None, radius: float, positions: FloatArray,
    max_speed: FloatArray, movers: tuple[FloatArray, FloatArray, FloatArray], dt: float,
    *, horizon: float = HORIZON, mates: bool = True,
) -> GiveWay:
    """Commands of the unicycles ``rows``, changed where they would run into a mover.

    Parameters
    ----------
    state : ndarray, shape (M, 5)
        The body states the robots decide on.
    command : ndarray, shape (M, 2)
        The tracking commands ``(v, omega)``.
    reference : ndarray, shape (M, 2)
        The navigator's planar velocities.
    rows : ndarray of int
        The unicycles that may give way (alive, not overridden).
    limits : UnicycleLimits
        The team's (stacked or shared) limits.
    world : Region or None
    radius : float
        The robots' radius, m.
    positions : ndarray, shape (M, 2)
        Every robot's position (the others' discs, for the step-safety check).
    max_speed : ndarray, shape (M,)
    movers : tuple
        ``(positions (K, 2), velocities (K, 2), radius (K,))``, validated.
    dt : float
        The simulation step, s.
    horizon : float, optional
        Seconds ahead that are looked at (>= dt).
    mates : bool, optional
        Whether the robots keep clear of each other (default); False in the
        open plane, where robots are points that pass through each other.

    Returns
    -------
    GiveWay
    """
    q, u, rk = movers
    m = len(positions)
    none = np.zeros(m, dtype=bool)
    if not len(rows) or not len(q):
        return GiveWay(command, none, none, none)
    p = state[rows, :2]
    reach = radius + rk[None, :] + (max_speed[rows, None] + np.hypot(u[:, 0], u[:, 1])) * horizon
    gap = np.hypot(p[:, None, 0] - q[None, :, 0], p[:, None, 1] - q[None, :, 1])
    within = gap < reach
    keep = within.any(axis=1)
    rows, gap, within = rows[keep], gap[keep], within[keep]
    if not len(rows):
        return GiveWay(command, none, none, none)
    near = _Near.of(movers, gap, within)
    n_later = max(math.ceil((horizon - dt) / _SAMPLE - 1e-9), 0)
    # the navigator's reference, tracked as the body does, first: robots it keeps clear
    # keep their command as it is
    one = np.zeros(1, dtype=bool)
    own = _score(state[rows], reference[rows][:, None], one, one, rows, limits, world, radius,
                 positions, max_speed, near, dt, n_later, reference, horizon,
                 first=command[rows][:, None], mates=mates)
    # threatened: into a mover, a wall or a robot over the horizon, or a first step that
    # would be stopped (near people a robot heading for a wall or a robot gets room early)
    threatened = (own.viol[:, 0] > 0.0) | ~own.ok[:, 0]
    if not threatened.any():
        return GiveWay(command, none, none, none)
    rows, near = rows[threatened], near.take(threatened)
    vmax = _per(limits.max_speed, rows, len(positions))
    angle = np.arange(_DIRECTIONS) * (_TWO_PI / _DIRECTIONS)
    fan = np.column_stack([np.cos(angle), np.sin(angle)])
    # the reference as tracked; an emergency stop (then standing); braking to a stand
    refs = [reference[rows][:, None], np.zeros((len(rows), 2, 2))]
    back = [np.zeros(3, dtype=bool)]
    for share in _SPEEDS:
        for reverse in (False, True):
            refs.append(fan[None] * (share * vmax)[:, None, None])
            back.append(np.full(_DIRECTIONS, reverse))
    ref = np.concatenate(refs, axis=1)  # (n, C, 2)
    halt = np.zeros(ref.shape[1], dtype=bool)
    halt[1] = True
    sc = _score(state[rows], ref, np.concatenate(back), halt, rows, limits, world, radius,
                positions, max_speed, near, dt, n_later, reference, horizon, mates=mates)
    viol, cost, ok, first = sc.viol, sc.cost, sc.ok, sc.first
    worst = np.where(ok, np.maximum(viol, 0.0), np.inf)
    # an emergency stop only when it does strictly better than every way of driving on
    moving = np.delete(worst, 1, axis=1).min(axis=1)
    worst[:, 1] = np.where(worst[:, 1] < moving - _TIE, worst[:, 1], np.inf)
    best = worst.min(axis=1, keepdims=True)
    # least violation first; among (near) equals, the cheapest
    pick = np.argmin(np.where(worst <= best + _TIE, cost, np.inf), axis=1)
    usable = np.isfinite(best[:, 0])
    out = command.copy()
    chosen = first[np.arange(len(rows)), pick]
    out[rows[usable]] = chosen[usable]
    handled, stop, cornered = none.copy(), none.copy(), none.copy()
    handled[rows[usable]] = True
    stop[rows[usable & (pick == 1)]] = True
    cornered[rows] = ~np.any(ok & (sc.step <= 0.0), axis=1)
    return GiveWay(out, handled, stop, cornered)


def _law(state: FloatArray, ref: FloatArray, reverse: np.ndarray) -> FloatArray:
    """Commands ``(v, omega)`` that track planar velocities ``ref``: forward only as
    :func:`~frontview.bodies.track_velocity`, or backwards too (``reverse`` rows) when the
    body faces away from the reference."""
    cmd = track_velocity(state, ref)
    if reverse.any():
        r = state[reverse]
        err = np.remainder(np.arctan2(ref[reverse, 1], ref[reverse, 0]) - r[:, 2] + math.pi,
                           _TWO_PI) - math.pi
        speed = np.hypot(ref[reverse, 0], ref[reverse, 1])
        away = np.abs(err) > 0.5 * math.pi
        err_b = np.where(away, np.remainder(err + _TWO_PI, _TWO_PI) - math.pi, err)
        cmd[reverse] = np.column_stack([speed * np.cos(err), HEADING_GAIN * err_b])
    return cmd


def _per(value: object, rows: np.ndarray, m: int) -> FloatArray:
    return np.broadcast_to(np.asarray(value, dtype=np.float64), (m,))[rows]


class _Near(NamedTuple):
    """The movers within reach of each robot, ``(n, k)``; padding rows are far away."""

    positions: FloatArray  # (n, k, 2)
    velocities: FloatArray  # (n, k, 2)
    radius: FloatArray  # (n, k)

    @classmethod
    def of(cls, movers: tuple[FloatArray, FloatArray, FloatArray], gap: FloatArray,
           within: np.ndarray) -> _Near:
        q, u, rk = movers
        k = int(within.sum(axis=1).max())
        pick = np.argsort(np.where(within, gap, np.inf), axis=1, kind="stable")[:, :k]
        real = np.take_along_axis(within, pick, axis=1)
        pos = np.where(real[..., None], q[pick], _FAR)
        return cls(pos, np.where(real[..., None], u[pick], 0.0), np.where(real, rk[pick], 0.0))

    def take(self, rows: np.ndarray) -> _Near:
        return _Near(self.positions[rows], self.velocities[rows], self.radius[rows])

    def repeat(self, c: int) -> _Near:
        """Each robot's movers once per candidate, ``(n c, k)``."""
        return _Near(*(np.repeat(a, c, axis=0) for a in self))


class _Scores(NamedTuple):
    """What :func:`_score` finds for each candidate, ``(n, C)`` (``first``: ``(n, C, 2)``)."""

    viol: FloatArray  # worst violation over the horizon: movers, walls, robots (m)
    cost: FloatArray  # tracking and wall-margin cost
    ok: np.ndarray  # first step in the step-safety set of walls and robots, turn < pi
    first: FloatArray  # the first step's command
    step: FloatArray  # the first step's violation of the movers' half-planes (m)


def _score(
    state: FloatArray, ref: FloatArray, reverse: np.ndarray, halt: np.ndarray, rows: np.ndarray,
    limits: UnicycleLimits, world: Region | None, radius: float, positions: FloatArray,
    max_speed: FloatArray, movers: _Near, dt: float,
    n_later: int, velocities: FloatArray, horizon: float, *, first: FloatArray | None = None,
    mates: bool = True,
) -> _Scores:
    """Score candidates ``ref`` ``(n, C, 2)`` for the robots ``rows`` (states ``state``).

    A candidate is a planar velocity ``ref[:, c]`` tracked by :func:`_law`
    (backwards too where ``reverse[c]``) over the horizon, after a first step that
    is an emergency stop where ``halt[c]``; ``first`` replaces the commands of the
    first step. Later samples count less the further ahead they are. Without
    ``mates`` the other robots are not looked at.
    """
    n, c, _ = ref.shape
    q, u, rk = movers.repeat(c)  # (n c, k, ...)
    who = np.repeat(rows, c)
    lim = limits.take(who)
    s0 = np.repeat(state, c, axis=0)
    flat = ref.reshape(-1, 2)
    back = np.tile(reverse, n)
    cmd = _law(s0, flat, back) if first is None else first.reshape(-1, 2)
    s1 = unicycle_step(s0, cmd, lim, dt, halt=np.tile(halt, n) if halt.any() else None).state
    p0 = s0[:, :2]
    hull = arc_hull(s0, s1)  # (n C, 2, 2)
    d = hull - p0[:, None, :]
    dtheta = np.remainder(s1[:, 2] - s0[:, 2] + math.pi, _TWO_PI) - math.pi
    ok = np.abs(dtheta) < math.pi
    vm = max_speed[who]
    # step safety against walls and the other robots (step_is_safe's half-planes)
    edges = None
    if world is not None and len(world.edges):
        cx, cy, de = closest_points_on_segments(state[:, :2], world.edges)  # (n, E)
        normal = np.stack([cx - state[:, 0:1], cy - state[:, 1:2]], axis=-1)
        normal /= np.maximum(de, 1e-300)[..., None]
        on = np.repeat(de < (radius + max_speed[rows] * dt)[:, None], c, axis=0)
        lhs = np.einsum("iec,ipc->iep", np.repeat(normal, c, axis=0), d)
        rhs = np.repeat(de - radius, c, axis=0)
        ok &= ~np.any(on[..., None] & (lhs > rhs[..., None] + 1e-12), axis=(1, 2))
        # the horizon can reach only the edges this near (and only their distances matter
        # up to the margin)
        reach = radius + WALL_MARGIN + (max_speed[rows] * horizon)[:, None]
        near = (de < reach).any(axis=0)
        if near.any():
            edges = np.ascontiguousarray(world.edges[near])
    mates = mates and len(positions) > 1
    if mates:
        rel = positions[None, :, :] - state[:, None, :2]  # (n, M, 2)
        dist = np.hypot(rel[..., 0], rel[..., 1])
        dist[np.arange(n), rows] = np.inf
        on = dist < 2.0 * radius + (max_speed[rows, None] + max_speed[None, :]) * dt
        nrm = rel / np.maximum(dist, 1e-300)[..., None]
        lhs = np.einsum("ijc,ipc->ijp", np.repeat(nrm, c, axis=0), d)
        rhs = np.repeat(0.5 * (dist - 2.0 * radius), c, axis=0)
        ok &= ~np.any(np.repeat(on, c, axis=0)[..., None] & (lhs > rhs[..., None] + 1e-12),
                      axis=(1, 2))
    # the movers: the first step against their step-safety half-planes
    rel = q - p0[:, None, :]
    dist = np.hypot(rel[..., 0], rel[..., 1])
    rr = radius + rk
    near = dist < rr + (vm[:, None] + np.hypot(u[..., 0], u[..., 1])) * dt
    nrm = rel / np.maximum(dist, 1e-300)[..., None]
    lhs = np.einsum("ikc,ipc->ikp", nrm, d) - dt * (nrm * u).sum(-1)[..., None]
    over = np.where(near[..., None], lhs - (dist - rr)[..., None], -np.inf)
    step_viol = over.max(axis=(1, 2), initial=-np.inf)
    # then the horizon's samples: the discs themselves, the walls and the other robots
    # (moving on at their references); what is further ahead counts less (less certain)
    s, t = s1, dt
    viol = step_viol.copy()
    wall_pen = np.zeros(n * c)
    if mates:
        others = np.ones((n, len(positions)), dtype=bool)
        others[np.arange(n), rows] = False
        others = np.repeat(others, c, axis=0)
    for _ in range(n_later):
        s = unicycle_step(s, _law(s, flat, back), lim, _SAMPLE).state
        t += _SAMPLE
        weight = 1.0 - 0.5 * t / horizon
        at = q + u * t
        gap = np.hypot(s[:, None, 0] - at[..., 0], s[:, None, 1] - at[..., 1])
        worst = weight * (rr - gap).max(axis=1)
        if edges is not None:
            dw = closest_points_on_segments(s[:, :2], edges)[2].min(axis=1)
            worst = np.maximum(worst, weight * (radius - dw))
            wall_pen += np.maximum(radius + WALL_MARGIN - dw, 0.0) ** 2
        if mates:
            there = positions + velocities * t
            gap = np.hypot(s[:, None, 0] - there[None, :, 0], s[:, None, 1] - there[None, :, 1])
            worst = np.maximum(
                worst, weight * np.where(others, 2.0 * radius - gap, -np.inf).max(axis=1))
        viol = np.maximum(viol, worst)
    aim = state[:, :2] + ref[:, 0] * t  # where the first reference leads, (n, 2)
    miss = s[:, :2] - np.repeat(aim, c, axis=0)
    cost = (miss ** 2).sum(-1) + wall_pen
    return _Scores(viol.reshape(n, c), cost.reshape(n, c), ok.reshape(n, c),
                   cmd.reshape(n, c, 2), step_viol.reshape(n, c))
