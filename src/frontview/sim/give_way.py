"""Unicycles giving way to people: commands picked from the reachable set.

A unicycle tracks the navigator's planar velocity with the heading law of
:func:`frontview.bodies.track_velocity`: it never reverses, it turns only
towards the reference, and an emergency stop froze it where it was. Giving
way to a person that walks on, this could pin it against a wall facing into
it, and the person walked into it (issue 16).

:func:`give_way` replaces the command of a unicycle when the step it would
make, held for a short horizon (:data:`HORIZON`), brings it closer to a mover
(a person, moving straight at its velocity) than the mover's disc allows; or
when that is clear but, after the command's first step, no candidate keeps
:data:`SLACK` clear any more over the longer :data:`ESCAPE` horizon and
:data:`AFTER` seconds of standing where it ends (a pocket closing
round the robot in a crowd, a person walking it into a corner): the robot
leaves while a way out is still open, not once it has closed. Then it tries a
fixed set of commands over the unicycle's whole range (forward, reverse,
standing, turning either way, turning in place), moves each through the
unicycle's own dynamics (:func:`frontview.dynamics.unicycle_step`: the speed
and turn limits, the acceleration ramps) over the escape horizon, and keeps
those whose first step lies in the step-safety set of walls and robots (the
check :meth:`~frontview.sim.world_mode.WorldDriver.step` makes afterwards).
Among them it takes the command of least worst violation of the movers' discs
and of the walls (the first step against the movers' step-safety half-planes,
as :func:`frontview.world.step_is_safe`; later samples against the discs
themselves; beyond them, the discs walking on past where it ends, in closed
form, at half weight), then of least violation summed over the horizon (inside a disc
already, the worst is the present one whatever the robot does), then the one
that ends nearest to where the reference leads and keeps a margin off the
walls; optionally (``refine``, the open plane), when the direction it took still runs
into a disc, also the two halfway between it and its neighbours. A robot keeps the
candidate it took on the last step while that stays within :data:`COMMIT` of the best:
one that switches between two ways out every step turns on the spot and takes neither.
Robots that are not threatened keep their command bit for bit. Each robot looks only at the
movers within its reach over the horizons. In the open plane there are no
walls, and the robots pass through each other (``mates=False``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .._validate import FloatArray
from ..bodies.unicycle import HEADING_GAIN, track_velocity
from ..dynamics.unicycle import UnicycleLimits, modulo, unicycle_step
from ..world._geometry import closest_points_on_segments
from ..world.region import Region
from .foresight import DEPTH, SafetyField, breach_terms, forecast_error

__all__ = ["AFTER", "BRAKE", "COMMIT", "ESCAPE", "HORIZON", "RISK_COMMIT", "SLACK", "WALL_MARGIN",
           "GiveWay", "arc_hull", "give_way", "lead_out"]

HORIZON = 1.5
"""Seconds within which a command that runs into a mover is replaced."""
AFTER = 5.0
"""Seconds beyond the escape horizon over which each candidate stands where it ended while
the movers walk on, checked in closed form at half weight: a way out must lead somewhere
(standing in a pocket that closes later is no way out)."""
ESCAPE = 3.0
"""Seconds over which the candidates are held and looked at, and over which a way out
must stay open after the command's first step (else it is replaced too)."""
WALL_MARGIN = 0.1
"""Metres beyond the robot's radius kept off walls while giving way (room to turn and
reverse)."""
SLACK = 0.03
"""Metres (weighted) by which a way out must keep clear of every disc: a robot that leaves
only when the last way out is closing leaves along its edge."""
COMMIT = 0.01
"""Metres of worst violation a robot's last candidate may lose to the best and still be
kept."""
BRAKE = 0.5
"""Seconds within which a way out led by the crowd's risk (:func:`lead_out`) may not run into a
disc (a robot at full speed stops within them): beyond, the risk weighs it."""
RISK_COMMIT = 0.004
"""Seconds of risk a led robot's last candidate may lose to the best and still be kept."""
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
    choice : ndarray of int, shape (M,)
        The candidate each handled robot took (-1: none); passed back as
        ``previous`` on the next step, it is kept while it stays near the best.
    """

    command: FloatArray
    handled: np.ndarray
    stop: np.ndarray
    cornered: np.ndarray
    choice: np.ndarray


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
    *, horizon: float = HORIZON, escape: float = ESCAPE, mates: bool = True,
    previous: np.ndarray | None = None, after: float = AFTER, watchers: np.ndarray | None = None,
    refine: bool = False,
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
        A command that runs into a mover within this many seconds is replaced (>= dt).
    escape : float, optional
        Seconds over which candidates are held and scored (>= horizon); a command
        is replaced too when, after its first step, no candidate held this long
        keeps clear (a pocket closing round the robot, a person pinning it to a
        wall).
    mates : bool, optional
        Whether the robots keep clear of each other (default); False in the
        open plane, where robots are points that pass through each other.
    after : float, optional
        Seconds beyond ``escape`` over which each candidate stands where it ended while
        the movers walk on, checked in closed form (:data:`AFTER`; 0: not looked at).
    watchers : ndarray of int, shape (K,), optional
        The robot that films each mover (-1: none); a robot's own targets walk
        with it, and are left out of what it checks beyond ``escape``.
    previous : ndarray of int, shape (M,), optional
        The last step's :attr:`GiveWay.choice`: a robot keeps its candidate
        while it does at most :data:`COMMIT` worse than the best (a robot that
        switches between two ways out every step turns on the spot and takes
        neither).
    refine : bool, optional
        Whether a robot whose best direction of the fan still runs into a disc also tries
        the two halfway to its neighbours, and takes one that ranks better (default
        False). The fan's directions are 22.5 degrees apart: a robot squeezed between
        two people can have its way out between two of them. :attr:`GiveWay.choice`
        stays the fan's (the refinement is made again on each step).

    Returns
    -------
    GiveWay
    """
    m = len(positions)
    none = np.zeros(m, dtype=bool)
    long = max(escape, horizon)
    rows, gap, within = _in_reach(state, rows, movers, radius, max_speed, long + after)
    if not len(rows):
        return GiveWay(command, none, none, none, np.full(m, -1))
    mine = (np.zeros(gap.shape, dtype=bool) if watchers is None
            else np.asarray(watchers)[None, :] == rows[:, None])
    near = _Near.of(movers, gap, within, mine)
    n_later = max(math.ceil((long - dt) / _SAMPLE - 1e-9), 0)
    # the navigator's reference, tracked as the body does, first: robots it keeps clear
    # keep their command as it is
    one = np.zeros(1, dtype=bool)
    own = _score(state[rows], reference[rows][:, None], one, one, rows, limits, world, radius,
                 positions, max_speed, near, dt, n_later, reference, long,
                 first=command[rows][:, None], mates=mates, soon=horizon, after=after)
    # threatened: into a mover, a wall or a robot soon, or a first step that would be
    # stopped (near people a robot heading for a wall or a robot gets room early)
    threatened = (own.soon[:, 0] > 0.0) | ~own.ok[:, 0]
    # or clear for now but not later: threatened too if no way out stays open after the
    # first step
    later = ~threatened & (own.viol[:, 0] > 0.0)
    if later.any():
        threatened[later] = ~_way_out(own.stepped[later, 0], rows[later], near.take(later),
                                      limits, world, radius, positions, max_speed, dt, long,
                                      reference, mates, after)
    if not threatened.any():
        return GiveWay(command, none, none, none, np.full(m, -1))
    rows, near = rows[threatened], near.take(threatened)
    ref, back, halt = _candidates(reference[rows], _per(limits.max_speed, rows, len(positions)))
    sc = _score(state[rows], ref, back, halt, rows, limits, world, radius,
                positions, max_speed, near, dt, n_later, reference, long, mates=mates,
                after=after)
    viol, cost, ok, first = sc.viol, sc.cost, sc.ok, sc.first
    worst = _stop_last(np.where(ok, np.maximum(viol, 0.0), np.inf))
    best = worst.min(axis=1, keepdims=True)
    # least worst violation first; among (near) equals, the least violation summed over
    # the horizon (inside a disc already, the worst is the present one whatever the
    # robot does), then the cheapest
    pick = _rank(worst, sc.total, cost)
    usable = np.isfinite(best[:, 0])
    if previous is not None:
        last = previous[rows]
        keep = (last > 1) & usable  # the emergency stop and the reference are not kept
        at = np.where(keep, last, 0)
        i = np.arange(len(rows))
        keep &= (worst[i, at] <= best[:, 0] + COMMIT) & (sc.total[i, at]
                                                          <= sc.total[i, pick] + COMMIT)
        pick = np.where(keep, at, pick)
    out = command.copy()
    chosen = first[np.arange(len(rows)), pick]
    if refine:
        chosen = _refined(chosen, pick, usable, worst, sc, state, rows, limits, world, radius,
                          positions, max_speed, near, dt, n_later, reference, long, mates,
                          after)
    out[rows[usable]] = chosen[usable]
    handled, stop, cornered = none.copy(), none.copy(), none.copy()
    handled[rows[usable]] = True
    stop[rows[usable & (pick == 1)]] = True
    cornered[rows] = ~np.any(ok & (sc.step <= 0.0), axis=1)
    choice = np.full(m, -1)
    choice[rows[usable]] = pick[usable]
    return GiveWay(out, handled, stop, cornered, choice)


def lead_out(
    state: FloatArray, command: FloatArray, reference: FloatArray, rows: np.ndarray,
    limits: UnicycleLimits, radius: float, positions: FloatArray, max_speed: FloatArray,
    movers: tuple[FloatArray, FloatArray, FloatArray], dt: float, field: SafetyField,
    t: float, *, horizon: float = HORIZON, previous: np.ndarray | None = None,
) -> GiveWay:
    """Commands of the unicycles ``rows`` that the crowd's safety field leads out (the open
    plane, no walls, robots passing through each other).

    The field's way out assumes a robot that drives any way at once; a unicycle
    must turn first, and a way out it cannot drive is lost while it turns.
    Each robot tries :func:`give_way`'s candidates (the reference, a stop, the
    fan at two speeds, forward and reversing) through its own dynamics over
    ``horizon`` seconds and takes, among those that run into no disc within
    :data:`BRAKE` (least worst violation there, if none), the one of least
    risk: the expected seconds inside a clearance on the way, each
    :data:`~frontview.sim.foresight.DEPTH` of depth a second more (the movers'
    forecast error growing as the field's,
    :func:`~frontview.sim.foresight.forecast_error`), plus the field's risk where
    it ends (:meth:`~frontview.sim.foresight.SafetyField.risk_at`). A robot keeps
    the candidate it took on the last step (``previous``) while that stays within
    :data:`COMMIT` there and :data:`RISK_COMMIT` in risk of the best.

    Parameters
    ----------
    state, command, reference, rows, limits, radius, positions, max_speed, movers, dt
        As for :func:`give_way`; ``reference`` is the field's planar velocity to its way
        out (the candidates' tracking cost is the miss of where it leads).
    field : SafetyField
    t : float
        The time now, s (the field's clock).
    horizon : float, optional
        Seconds the candidates are held (>= dt).
    previous : ndarray of int, shape (M,), optional
        The last step's :attr:`GiveWay.choice`.

    Returns
    -------
    GiveWay
        ``cornered`` is all False (the choice weighs every candidate).
    """
    m = len(positions)
    none = np.zeros(m, dtype=bool)
    rows, gap, within = _in_reach(state, rows, movers, radius, max_speed, horizon)
    if not len(rows):
        return GiveWay(command, none, none, none, np.full(m, -1))
    near = _Near.of(movers, gap, within, np.zeros(gap.shape, dtype=bool))
    n_later = max(math.ceil((horizon - dt) / _SAMPLE - 1e-9), 0)
    ref, back, halt = _candidates(reference[rows], _per(limits.max_speed, rows, m))
    sc = _score(state[rows], ref, back, halt, rows, limits, None, radius, positions, max_speed,
                near, dt, n_later, reference, horizon, mates=False, soon=BRAKE, after=0.0,
                error=forecast_error)
    n, c = sc.viol.shape
    ends = field.risk_at(sc.end[..., :2].reshape(-1, 2), t + dt + n_later * _SAMPLE)
    risk = sc.risk + ends.reshape(n, c)
    worst = _stop_last(np.where(sc.ok, np.maximum(sc.soon, 0.0), np.inf))
    best = worst.min(axis=1)
    pick = _rank(worst, risk, sc.cost)
    i = np.arange(len(rows))
    if previous is not None:
        last = previous[rows]
        at = np.where(last > 1, last, 0)
        kept = ((last > 1) & (worst[i, at] <= best + COMMIT)
                & (risk[i, at] <= risk[i, pick] + RISK_COMMIT))
        pick = np.where(kept, at, pick)
    usable = np.isfinite(best)
    out = command.copy()
    out[rows[usable]] = sc.first[i, pick][usable]
    handled, stop = none.copy(), none.copy()
    handled[rows[usable]] = True
    stop[rows[usable & (pick == 1)]] = True
    choice = np.full(m, -1)
    choice[rows[usable]] = pick[usable]
    return GiveWay(out, handled, stop, none.copy(), choice)


def _in_reach(state: FloatArray, rows: np.ndarray,
              movers: tuple[FloatArray, FloatArray, FloatArray], radius: float,
              max_speed: FloatArray, span: float,
              ) -> tuple[np.ndarray, FloatArray, np.ndarray]:
    """The robots of ``rows`` that some mover can come within reach of over ``span`` seconds,
    their distances to every mover ``(n, K)`` and which are within that reach."""
    q, u, rk = movers
    if not len(rows) or not len(q):
        return rows[:0], np.empty((0, len(q))), np.empty((0, len(q)), dtype=bool)
    p = state[rows, :2]
    reach = radius + rk[None, :] + (max_speed[rows, None] + np.hypot(u[:, 0], u[:, 1])) * span
    gap = np.hypot(p[:, None, 0] - q[None, :, 0], p[:, None, 1] - q[None, :, 1])
    within = gap < reach
    keep = within.any(axis=1)
    return rows[keep], gap[keep], within[keep]


def _stop_last(worst: FloatArray) -> FloatArray:
    """``worst`` ``(n, C)`` (column 1: the emergency stop) with the stop ruled out (inf)
    unless it does strictly better than every way of driving on, in place."""
    moving = np.delete(worst, 1, axis=1).min(axis=1)
    worst[:, 1] = np.where(worst[:, 1] < moving - _TIE, worst[:, 1], np.inf)
    return worst


def _rank(worst: FloatArray, total: FloatArray, cost: FloatArray) -> np.ndarray:
    """Each row's best candidate ``(n, C)``: least worst violation, then (among equals) least
    summed, then the cheapest."""
    tied = worst <= worst.min(axis=1, keepdims=True) + _TIE
    summed = np.where(tied, total, np.inf)
    tied &= summed <= summed.min(axis=1, keepdims=True) + _TIE
    return np.asarray(np.argmin(np.where(tied, cost, np.inf), axis=1))


def _refined(
    chosen: FloatArray, pick: np.ndarray, usable: np.ndarray, worst: FloatArray, sc: _Scores,
    state: FloatArray, rows: np.ndarray, limits: UnicycleLimits, world: Region | None,
    radius: float, positions: FloatArray, max_speed: FloatArray, near: _Near, dt: float,
    n_later: int, reference: FloatArray, long: float, mates: bool, after: float,
) -> FloatArray:
    """``chosen`` first-step commands, replaced where a direction halfway between the picked
    fan direction and a neighbour ranks better (same speed, same reversing). Only where the
    pick still runs into a disc: a clear way out stays as it was."""
    i = np.flatnonzero(usable & (pick >= 3) & (worst[np.arange(len(pick)), pick] > 0.0))
    if not len(i):
        return chosen
    block, k = np.divmod(pick[i] - 3, _DIRECTIONS)
    share = np.asarray(_SPEEDS)[block // 2]
    angle = (k[:, None] + np.array([-0.5, 0.5])) * (_TWO_PI / _DIRECTIONS)  # (n, 2)
    vmax = _per(limits.max_speed, rows[i], len(positions)) * share
    half = np.stack([np.cos(angle), np.sin(angle)], axis=-1) * vmax[:, None, None]
    # driven as the pick is (forward only, or reversing too); the cost is the miss of where
    # the reference leads, as for the fan
    back = np.repeat((block % 2 == 1)[:, None], 2, axis=1)
    sc2 = _score(state[rows[i]], half, back, np.zeros(2, dtype=bool), rows[i], limits, world,
                 radius, positions, max_speed, near.take(i), dt, n_later, reference, long,
                 mates=mates, after=after, aim=reference[rows[i]])
    w2 = np.where(sc2.ok, np.maximum(sc2.viol, 0.0), np.inf)
    # ranked as the fan is, the pick in column 0
    best = _rank(np.column_stack([worst[i, pick[i]], w2]),
                 np.column_stack([sc.total[i, pick[i]], sc2.total]),
                 np.column_stack([sc.cost[i, pick[i]], sc2.cost]))
    out = chosen.copy()
    better = best > 0
    out[i[better]] = sc2.first[np.flatnonzero(better), best[better] - 1]
    return out


def _candidates(reference: FloatArray, vmax: FloatArray,
                ) -> tuple[FloatArray, np.ndarray, np.ndarray]:
    """Candidate references ``(n, C, 2)``, which of them may reverse and which halt: the
    reference as tracked; an emergency stop (then standing); braking to a stand; the fan
    of directions at two speeds, forward only and reversing too."""
    n = len(reference)
    angle = np.arange(_DIRECTIONS) * (_TWO_PI / _DIRECTIONS)
    fan = np.column_stack([np.cos(angle), np.sin(angle)])
    refs = [reference[:, None], np.zeros((n, 2, 2))]
    back = [np.zeros(3, dtype=bool)]
    for share in _SPEEDS:
        for reverse in (False, True):
            refs.append(fan[None] * (share * vmax)[:, None, None])
            back.append(np.full(_DIRECTIONS, reverse))
    halt = np.zeros(3 + 4 * _DIRECTIONS, dtype=bool)
    halt[1] = True
    return np.concatenate(refs, axis=1), np.concatenate(back), halt


def _way_out(
    state: FloatArray, rows: np.ndarray, movers: _Near, limits: UnicycleLimits,
    world: Region | None, radius: float, positions: FloatArray, max_speed: FloatArray,
    dt: float, long: float, reference: FloatArray, mates: bool, after: float,
) -> np.ndarray:
    """Whether some candidate, from ``state`` (one step ahead), keeps :data:`SLACK` clear of
    the movers (one step on), the walls and the robots until ``long`` seconds from now, and
    of the movers for ``after`` seconds more, standing there."""
    ahead = movers.ahead(dt)
    n_later = max(math.ceil((long - 2.0 * dt) / _SAMPLE - 1e-9), 0)
    ref, back, halt = _candidates(reference[rows], _per(limits.max_speed, rows, len(positions)))
    sc = _score(state, ref, back, halt, rows, limits, world, radius, positions, max_speed,
                ahead, dt, n_later, reference, long, mates=mates, after=after)
    return np.asarray(np.any(sc.ok & (sc.viol <= -SLACK), axis=1))


def _closest_pass(end: FloatArray, q: FloatArray, u: FloatArray, span: float) -> FloatArray:
    """Least distance ``(n, C, k)`` from robots standing at ``end`` ``(n, C, 2)`` of movers
    at ``q`` ``(n, k, 2)`` walking on at ``u`` over the next ``span`` seconds."""
    r = q[:, None] - end[:, :, None, :]
    w = u[:, None]  # (n, 1, k, 2): the same walk for every candidate
    ww = (w * w).sum(-1)
    tau = np.clip(-(r * w).sum(-1) / np.maximum(ww, 1e-300), 0.0, span)
    closest = r + w * tau[..., None]
    return np.hypot(closest[..., 0], closest[..., 1])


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
    own: np.ndarray  # (n, k): the robot films this mover (it walks with it)

    @classmethod
    def of(cls, movers: tuple[FloatArray, FloatArray, FloatArray], gap: FloatArray,
           within: np.ndarray, mine: np.ndarray) -> _Near:
        """``mine`` ``(n, K)``: which movers each robot films."""
        q, u, rk = movers
        k = int(within.sum(axis=1).max())
        pick = np.argsort(np.where(within, gap, np.inf), axis=1, kind="stable")[:, :k]
        real = np.take_along_axis(within, pick, axis=1)
        pos = np.where(real[..., None], q[pick], _FAR)
        return cls(pos, np.where(real[..., None], u[pick], 0.0), np.where(real, rk[pick], 0.0),
                   real & np.take_along_axis(mine, pick, axis=1))

    def take(self, rows: np.ndarray) -> _Near:
        return _Near(*(a[rows] for a in self))

    def ahead(self, dt: float) -> _Near:
        """The movers ``dt`` seconds on."""
        return self._replace(positions=self.positions + self.velocities * dt)


class _Scores(NamedTuple):
    """What :func:`_score` finds for each candidate, ``(n, C)`` (``first``: ``(n, C, 2)``)."""

    viol: FloatArray  # worst violation over the horizon: movers, walls, robots (m)
    cost: FloatArray  # tracking and wall-margin cost
    ok: np.ndarray  # first step in the step-safety set of walls and robots, turn < pi
    first: FloatArray  # the first step's command
    step: FloatArray  # the first step's violation of the movers' half-planes (m)
    soon: FloatArray  # worst violation up to ``soon`` seconds ahead (m)
    total: FloatArray  # violations summed over the horizon's samples (m)
    stepped: FloatArray  # the state after the first step, (n, C, 5)
    end: FloatArray  # the state at the horizon's end, (n, C, 5)
    risk: FloatArray  # expected seconds inside a disc over the samples (with ``error``)


def _score(
    state: FloatArray, ref: FloatArray, reverse: np.ndarray, halt: np.ndarray, rows: np.ndarray,
    limits: UnicycleLimits, world: Region | None, radius: float, positions: FloatArray,
    max_speed: FloatArray, movers: _Near, dt: float,
    n_later: int, velocities: FloatArray, horizon: float, *, first: FloatArray | None = None,
    mates: bool = True, soon: float = 0.0, after: float = AFTER, aim: FloatArray | None = None,
    error: Callable[[FloatArray, float], FloatArray] | None = None,
) -> _Scores:
    """Score candidates ``ref`` ``(n, C, 2)`` for the robots ``rows`` (states ``state``).

    A candidate is a planar velocity ``ref[:, c]`` tracked by :func:`_law`
    (backwards too where ``reverse[c]``, ``(C,)`` or per robot ``(n, C)``) over the
    horizon, after a first step that is an emergency stop where ``halt[c]``;
    ``first`` replaces the commands of the first step. Later samples count less the
    further ahead they are. Without ``mates`` the other robots are not looked at.
    The cost is the miss of where ``aim`` ``(n, 2)`` leads (default: ``ref[:, 0]``).
    """
    n, c, _ = ref.shape
    q, u, rk = movers.positions, movers.velocities, movers.radius  # (n, k, ...): per robot
    who = np.repeat(rows, c)
    lim = limits.take(who)
    s0 = np.repeat(state, c, axis=0)
    flat = ref.reshape(-1, 2)
    back = np.broadcast_to(reverse, (n, c)).reshape(-1)
    cmd = _law(s0, flat, back) if first is None else first.reshape(-1, 2)
    s1 = unicycle_step(s0, cmd, lim, dt, halt=np.tile(halt, n) if halt.any() else None).state
    p0 = s0[:, :2]
    hull = arc_hull(s0, s1)  # (n C, 2, 2)
    d = hull - p0[:, None, :]
    dtheta = np.remainder(s1[:, 2] - s0[:, 2] + math.pi, _TWO_PI) - math.pi
    ok = np.abs(dtheta) < math.pi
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
    # the movers: the first step against their step-safety half-planes (the candidates
    # of a robot differ only in their displacements d); shapes (n, C, k, 2 points)
    rel = q - state[:, None, :2]
    dist = np.hypot(rel[..., 0], rel[..., 1])
    rr = radius + rk
    near = dist < rr + (max_speed[rows, None] + np.hypot(u[..., 0], u[..., 1])) * dt
    nrm = rel / np.maximum(dist, 1e-300)[..., None]
    lhs = (np.einsum("nkx,ncpx->nckp", nrm, d.reshape(n, c, 2, 2))
           - dt * (nrm * u).sum(-1)[:, None, :, None])
    over = np.where(near[:, None, :, None], lhs - (dist - rr)[:, None, :, None], -np.inf)
    step_viol = over.max(axis=(2, 3), initial=-np.inf).reshape(-1)
    rr = rr[:, None, :]  # (n, 1, k)
    # then the horizon's samples: the discs themselves, the walls and the other robots
    # (moving on at their references); what is further ahead counts less (less certain)
    s, t = s1, dt
    viol = step_viol.copy()
    near_viol = step_viol.copy()
    total = np.maximum(step_viol, 0.0)
    risk = np.zeros(n * c)
    pace = None if error is None else np.hypot(u[..., 0], u[..., 1])[:, None]  # (n, 1, k)
    wall_pen = np.zeros(n * c)
    if mates:
        others = np.ones((n, len(positions)), dtype=bool)
        others[np.arange(n), rows] = False
        others = np.repeat(others, c, axis=0)
    for _ in range(n_later):
        s = unicycle_step(s, _law(s, flat, back), lim, _SAMPLE).state
        t += _SAMPLE
        weight = 1.0 - 0.5 * t / horizon
        at = (q + u * t)[:, None]  # (n, 1, k, 2)
        sp = s.reshape(n, c, 1, -1)
        gap = np.hypot(sp[..., 0] - at[..., 0], sp[..., 1] - at[..., 1])
        worst = weight * (rr - gap).max(axis=2).reshape(-1)
        if pace is not None and error is not None:  # the field's cost (independent movers)
            out, deep = breach_terms(rr - gap, error(pace, t))
            risk += (deep.sum(axis=2) / DEPTH - np.expm1(out.sum(axis=2))).reshape(-1) * _SAMPLE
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
        total += np.maximum(worst, 0.0)
        if t <= soon + 1e-9:
            near_viol = np.maximum(near_viol, worst)
    if after > 0.0:  # beyond the horizon: standing where it ends, the movers walking on
        gap = _closest_pass(s[:, :2].reshape(n, c, 2), q + u * t, u, after)
        # a robot's own targets walk with it: not a pocket closing round it
        gap = np.where(movers.own[:, None, :], np.inf, gap)
        worst = 0.5 * (rr - gap).max(axis=2).reshape(-1)
        viol = np.maximum(viol, worst)
        total += np.maximum(worst, 0.0)
    lead = ref[:, 0] if aim is None else aim
    miss = s[:, :2] - np.repeat(state[:, :2] + lead * t, c, axis=0)  # where ``lead`` leads
    cost = (miss ** 2).sum(-1) + wall_pen
    return _Scores(viol.reshape(n, c), cost.reshape(n, c), ok.reshape(n, c),
                   cmd.reshape(n, c, 2), step_viol.reshape(n, c), near_viol.reshape(n, c),
                   total.reshape(n, c), s1.reshape(n, c, -1), s.reshape(n, c, -1),
                   risk.reshape(n, c))
