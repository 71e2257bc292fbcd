"""Personal space in motion: targets as moving obstacles (:func:`open_plane_step`, :class:`Movers`).

The definition is :mod:`frontview.personal_space`'s: a robot's centre keeps
at least ``s`` from every target's centre. The targets are handed to the
avoidance (:func:`frontview.world.safe_velocities`'s ``movers``) as the team
believes them: their positions and velocities now (with perfect perception,
the truth: the straight motion of the coming step; with a tracker, the
confirmed tracks). In a world the navigator takes them
(:meth:`frontview.sim.world_mode.WorldDriver.step`); the disc of each mover
there is ``s`` less the robot's radius.

Two margins sit on top of ``s`` in placement and avoidance, never in the
guarantee or the metrics: ``s (1 + MARGIN)``
(:data:`frontview.personal_space.MARGIN`, 1 %) and, in a team with
unicycles, a walking target's disc grows by its speed times ``pi /
max_turn_rate`` (what it walks while a unicycle turns round): a unicycle
cannot reverse or turn at once, so it must start giving way earlier.

In the open plane (no navigator) each robot's body first computes its
command towards its goal as always; the velocity of the step it would make
is then filtered by :func:`frontview.world.safe_velocities` against the
targets alone (robots are points here and still pass through each other,
as in the open plane without personal space; the robot and target discs
share ``s`` half and half), and the body tracks the safe velocity
(:meth:`frontview.bodies.RobotBody.to_velocity`). Before that, with the
crowd's safety field (:mod:`frontview.sim.foresight`), a robot whose
commanded step would leave it a value below :data:`LEAD_MARGIN`
(:data:`IDLE_MARGIN` for a robot without a goal) is commanded towards the
field's cell of least risk within its reach instead (a robot with a goal:
the one nearest where its goal leads, within :data:`GOAL_TIE` of the least):
a pocket that closes round it seconds later is seen while its gaps are still
open, and where the forecast has no way out left the risk still tells the
cells apart (by depth too: a robot that cannot stay out keeps as shallow as it
can). A robot so led keeps to its way out until the value where it
stands is :data:`EXIT_MARGIN` (:data:`RESUME_MARGIN` with a goal). A led
unicycle takes what it can drive of that way
(:func:`frontview.sim.give_way.lead_out`: its candidates through its own
dynamics, of least risk on the way and from where they end). Robots out of
reach of every target keep their command bit for bit. A unicycle cannot
drive the safe velocity at once: as in worlds it picks among its reachable
commands over a horizon, and leaves a closing pocket of targets while a way
out is open (:func:`frontview.sim.give_way.give_way`, without walls, and
without the other robots, which it passes through here; with people alone to
give way to, it also tries the directions halfway between the fan's,
``refine``). A body that does not move
exactly at its reference and was not handled so has its actual step checked
against the step-safety half-planes, as in :mod:`frontview.sim.world_mode`;
when it fails (the body cannot yet turn or speed up to the safe velocity) the
robot stops only if standing still leaves it farther from the targets' discs
than its step does: against targets that walk on, stopping is no refuge.

**What the guarantee assumes**: every target moves straight at the believed
velocity within a step (true of the simulator's sampled paths with perfect
perception; with estimated perception it holds only up to the estimation
error); robots start outside every disc, are faster than the targets and are
not cornered (a robot that must stop, or is pinned against a wall, cannot
outrun a target walking into it); an emergency stop takes effect within one
step; a unicycle's arc turns by less than ``pi`` in a step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import FloatArray
from ..world.avoidance import safe_velocities, step_is_safe
from .foresight import TIE, SafetyField
from .give_way import ESCAPE, HORIZON, arc_hull, give_way, lead_out
from .team import Team

__all__ = [
    "EXIT_MARGIN",
    "GOAL_MARGIN",
    "GOAL_REACH",
    "GOAL_TIE",
    "IDLE_MARGIN",
    "LEAD_MARGIN",
    "RESUME_MARGIN",
    "Movers",
    "open_plane_step",
]

LEAD_MARGIN = 0.08
"""Metres: a robot whose next step leaves it a safety-field value below this
(:mod:`frontview.sim.foresight`) drives to the field's way out instead. Small: a robot
filming a target stands ``d_opt - s`` from it (0.1 m in the suite)."""
IDLE_MARGIN = 0.3
"""Metres: :data:`LEAD_MARGIN` for robots without a goal. They have no task to keep, so
they leave early, while the way out is wide (the forecast errs more the further ahead)."""
GOAL_MARGIN = 0.06
"""Metres: a planned goal whose safety-field value is below this moves to the nearest
point within :data:`GOAL_REACH` that has it (a goal in a closing pocket would draw its
robot in, and the field would have to fight the task to keep it out)."""
GOAL_REACH = 0.5
"""Metres a goal may move for :data:`GOAL_MARGIN`."""
EXIT_MARGIN = 0.2
"""Metres: a robot without a goal that the field leads keeps to its way out until the value
where it stands is at least this. The forecast changes from one layer to the next: a
robot that turns back at the first recovered centimetre is led out again a second later,
into a pocket that has closed meanwhile."""
RESUME_MARGIN = 0.12
"""Metres: :data:`EXIT_MARGIN` for a robot with a goal (it resumes its task sooner: a
robot filming stands only ``d_opt - s`` from its target, and waiting for more cost
nearly a tenth of the mean evaluation on the v3 suite's ``open-crowded``)."""

GOAL_TIE = 0.04
"""Seconds of risk (:attr:`frontview.sim.foresight.SafetyField.risk`) a robot with a task may
take more than the least within its reach, for a way out nearer where its task leads:
without it a filming robot the field leads drives off its view to the crowd's safest cell
(a tenth of the mean evaluation on the v3 suite's ``open-crowded``)."""

_TWO_PI = 2.0 * math.pi
_TAU = 1.0
"""ORCA's anticipation horizon against targets in the open plane, s (the navigator's
default obstacle horizon)."""
_APART = 1e4
"""Metres between the robots' private frames in one vectorised avoidance call: far beyond
any reach, and near enough that coordinates keep sub-nanometre precision."""


@dataclass(frozen=True)
class Movers:
    """Targets as the avoidance sees them: positions and velocities ``(K, 2)``, radii ``(K,)``,
    and the robot filming each (``watcher``, -1: none; None: not known)."""

    positions: FloatArray
    velocities: FloatArray
    radius: FloatArray
    watcher: np.ndarray | None = None

    def as_tuple(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(positions, velocities, radius)``: the avoidance's ``movers`` argument."""
        return self.positions, self.velocities, self.radius


def open_plane_step(
    team: Team, state: FloatArray, view: FloatArray, command: FloatArray, alive: np.ndarray,
    dt: float, max_speed: FloatArray, space: float, movers: Movers,
    memory: np.ndarray | None = None, field: SafetyField | None = None, t: float = 0.0,
    idle: np.ndarray | None = None, escaping: np.ndarray | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, int]:
    """One open-plane step that keeps every robot ``space`` from every target.

    Parameters
    ----------
    team : Team
    state : ndarray, shape (M, 5)
        The true body states (what the commands move).
    view : ndarray, shape (M, 5)
        The states as the robots believe them (``state`` with perfect
        localization): the robots decide on these.
    command : ndarray, shape (M, 2)
        The bodies' commands towards their goals.
    alive : ndarray of bool, shape (M,)
    dt : float
    max_speed : ndarray, shape (M,)
    space : float
        Personal space, m (> 0).
    movers : Movers
        The believed targets; the robots count as discs of ``space / 2``, so
        ``movers.radius`` should be at least the other half.
    memory : ndarray of int, shape (M,), optional
        The candidates the unicycles took on the last step
        (:attr:`frontview.sim.give_way.GiveWay.choice`, -1: none), updated in
        place: the simulator keeps one per run, so a robot keeps to its way out.
    field : SafetyField, optional
        The crowd's safety field (:func:`frontview.sim.foresight.safety_field`):
        a robot whose commanded step would leave it a value below
        :data:`LEAD_MARGIN` drives to the field's way out instead (the avoidance
        below still filters it; the unicycle's long look of
        :func:`~frontview.sim.give_way.give_way` leaves it to the field).
    t : float, optional
        The time now, s (the field's clock).
    idle : ndarray of bool, shape (M,), optional
        Robots without a goal: the field leads them from :data:`IDLE_MARGIN` on.
    escaping : ndarray of bool, shape (M,), optional
        The robots the field led and that are not yet clear, updated in place:
        the simulator keeps one per run, so a led robot keeps to its way out
        until it stands :data:`EXIT_MARGIN` clear (:data:`RESUME_MARGIN` with
        a goal).

    Returns
    -------
    state, distance, turned, stops
        The new states ``(M, 5)``, the distance and angle of each robot's
        step, and how many robots made an emergency stop.
    """
    p = view[:, :2]
    q, u, rk = movers.positions, movers.velocities, movers.radius
    r = 0.5 * space
    # the last step's choices go to give_way; robots it does not handle now choose none
    previous = None if memory is None else memory.copy()
    if memory is not None:
        memory[:] = -1
    if not len(q):
        out, moved, turned = team.step(state, command, dt, ~alive)
        return out, moved, turned, 0
    lead = np.zeros(len(p), dtype=bool)
    if field is not None:
        free = np.zeros(len(p), dtype=bool) if idle is None else idle
        command, lead, planar = _follow_field(team, view, command, alive, dt, max_speed,
                                              field, t, free, escaping)
    gap = np.hypot(p[:, None, 0] - q[None, :, 0], p[:, None, 1] - q[None, :, 1])
    closing = max_speed[:, None] + np.hypot(u[:, 0], u[:, 1])[None, :]
    near = alive & (gap < r + rk[None, :] + closing * max(_TAU, dt)).any(axis=1)
    # unicycles look further ahead (give_way's escape horizon)
    uni = alive & team.unicycle & (gap < r + rk[None, :] + closing * max(ESCAPE, dt)).any(axis=1)
    if not (near | uni).any():
        out, moved, turned = team.step(state, command, dt, ~alive)
        return out, moved, turned, 0
    predicted, _, _ = team.step(view, command, dt, ~alive)
    wanted = (predicted[:, :2] - p) / dt
    rows = np.flatnonzero(near)
    # robots do not avoid each other here: each solves its own program, all in one call, in
    # frames _APART metres apart (each with its own copy of the targets)
    shift = np.column_stack([np.arange(len(rows)) * _APART, np.zeros(len(rows))])
    copies = (
        (q[None] + shift[:, None]).reshape(-1, 2), np.tile(u, (len(rows), 1)),
        np.tile(rk, len(rows)),
    )
    safe_v = wanted.copy()
    if len(rows):
        safe_v[rows] = safe_velocities(p[rows] + shift, wanted[rows], r, max_speed[rows], None,
                                       dt=dt, obstacle_time_horizon=_TAU, movers=copies)
    changed = np.any(safe_v != wanted, axis=1)
    if changed.any():
        command = np.where(changed[:, None], team.to_velocity(view, safe_v, dt), command)
    # a unicycle cannot drive the safe velocity at once: it picks among its reachable
    # commands over a horizon, as in worlds (give_way; robots pass through each other here)
    halt, handled, stops = ~alive, np.zeros(len(p), dtype=bool), 0
    led = uni & lead
    if field is not None and led.any():  # what the unicycles can drive of the field's way
        way = lead_out(view, command, planar, np.flatnonzero(led), team.limits, r, p,
                       max_speed, (q, u, rk), dt, field, t, previous=previous)
        command, handled, halt = way.command, way.handled, halt | way.stop
        stops += int(way.stop.sum())
        if memory is not None:
            memory[led] = way.choice[led]
    for rows_uni, long in ((uni & ~lead, {}), (led & ~handled, {"escape": HORIZON,
                                                                 "after": 0.0})):
        if not rows_uni.any():
            continue
        # robots the field leads look only as far as a collision (the field looked on)
        way = give_way(view, command, safe_v, np.flatnonzero(rows_uni), team.limits, None, r,
                       p, max_speed, (q, u, rk), dt, mates=False, previous=previous,
                       watchers=movers.watcher, refine=True, **long)
        command, handled, halt = way.command, handled | way.handled, halt | way.stop
        stops += int(way.stop.sum())
        if memory is not None:
            memory[rows_uni] = way.choice[rows_uni]
    out, moved, turned = team.step(state, command, dt, halt)
    check = near & ~team.exact_velocity & ~handled
    if not check.any():
        return out, moved, turned, stops
    mine, _, _ = team.step(view, command, dt, ~alive)  # the step the robots predict
    hull = arc_hull(view, mine)
    dtheta = np.abs(np.remainder(mine[:, 2] - view[:, 2] + math.pi, _TWO_PI) - math.pi)
    safe = np.ones(len(p), dtype=bool)
    which = np.flatnonzero(check)
    at = np.searchsorted(rows, which)  # checked robots are near ones: their frames
    safe[which] = step_is_safe(p[which] + shift[at], hull[which] + shift[at][:, None], r,
                               max_speed[which], None, dt=dt, movers=copies)
    unsafe = check & (~safe | (dtheta >= math.pi)) & np.any(mine[:, :2] != view[:, :2], axis=1)
    if not unsafe.any():
        return out, moved, turned, stops
    # against targets that walk on, standing still is no refuge: a robot stops only when
    # that leaves it farther inside the discs' complement than the step it cannot make safe
    ahead = q + u * dt
    stop = unsafe & (_margin(view[:, :2], ahead, space) > _margin(mine[:, :2], ahead, space))
    if not stop.any():
        return out, moved, turned, stops
    out = out.copy()
    out[stop, :3] = state[stop, :3]
    out[stop, 3:] = 0.0
    return (out, np.where(stop, 0.0, moved), np.where(stop, 0.0, turned),
            stops + int(stop.sum()))


def _follow_field(team: Team, view: FloatArray, command: FloatArray, alive: np.ndarray,
                  dt: float, max_speed: FloatArray, field: SafetyField, t: float,
                  free: np.ndarray, escaping: np.ndarray | None = None,
                  ) -> tuple[FloatArray, np.ndarray, FloatArray]:
    """Commands of the robots whose step would leave them a field value below
    :data:`LEAD_MARGIN` (:data:`IDLE_MARGIN` for the ``free`` ones, without a goal), or
    that are ``escaping`` and stand below :data:`RESUME_MARGIN` (:data:`EXIT_MARGIN`),
    replaced by the way to the field's cell of least risk within reach, where that is less
    than the commanded step's; which robots it leads; and their planar velocities ``(M, 2)``
    (zero for the others). ``escaping`` is updated in place."""
    stepped, _, _ = team.step(view, command, dt, ~alive)
    level = np.where(free, IDLE_MARGIN, LEAD_MARGIN)
    clear = np.where(free, EXIT_MARGIN, RESUME_MARGIN)
    value = field.at(stepped[:, :2], t + dt)
    lead = alive & (value < level)
    if escaping is not None:
        escaping &= alive & (field.at(view[:, :2], t) < clear)
        lead |= escaping
    planar = np.zeros((len(view), 2))
    if not lead.any():
        return command, lead, planar
    rows = np.flatnonzero(lead)
    p = view[rows, :2]
    ahead = field.arrival(t) - t
    # a robot without a task prefers the cell ahead of it as far as it reaches (it keeps to
    # the way out it took); one with a task the cell its task's step leads to, at a little
    # more risk (GOAL_TIE): it films on while it can
    heading = view[rows, 2]
    aim = np.where(free[rows, None], p + field.speed * ahead * np.column_stack(
        [np.cos(heading), np.sin(heading)]), stepped[rows, :2])
    way, risk = field.escape(p, t, prefer=aim, tie=np.where(free[rows], TIE, GOAL_TIE))
    better = risk < field.risk_at(stepped[rows, :2], t + dt)
    rows, p, way = rows[better], p[better], way[better]
    lead = np.zeros_like(lead)
    if not len(rows):
        return command, lead, planar
    lead[rows] = True
    if escaping is not None:
        escaping[rows] = True
    # reach the way point by the field's next layer, no faster than the robot can drive
    vel = (way - p) / max(ahead, dt)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    vel *= np.minimum(1.0, max_speed[rows] / np.maximum(speed, 1e-12))[:, None]
    planar[rows] = vel
    out = command.copy()
    out[rows] = team.to_velocity(view, planar, dt)[rows]
    return out, lead, planar


def _margin(points: FloatArray, centres: FloatArray, space: float) -> FloatArray:
    """Each point's least distance to the centres, less ``space`` (negative: inside a disc)."""
    gap = np.hypot(points[:, None, 0] - centres[None, :, 0],
                   points[:, None, 1] - centres[None, :, 1])
    return np.asarray(gap.min(axis=1) - space)
