"""Personal space: camera goals outside every target's disc (:func:`clear_goals`).

A scenario's ``personal_space`` ``s`` (m) is the least distance between a
robot's centre and a target's centre, the same definition everywhere: in
placement (here), in motion (the targets are moving obstacles for the
navigator and, in the open plane, for the tracking bodies:
:mod:`frontview.sim.keep_clear`) and in the metrics
(``min_target_distance``). ``s = 0`` turns it off.

Placement works on the targets as the team believes them (their estimates),
never on the truth. A goal that lies inside some target's disc of radius
``s`` moves to the best point outside every disc near it: candidates are its
radial projections onto the discs that hold it, points on the boundaries of
the discs near it and where two of them cross, and rings around it; a
candidate must be outside every disc and, in a world, ``clearance`` from
every wall with a line of sight to each of its group's targets. Among them
the one with the highest eq. (5) for the robot's group wins, the nearest to
the original goal on a tie; a robot without a group (an idle one) takes the
nearest. A goal already outside every disc is left as it is. With the targets'
velocities and a ``lookahead``, a goal also keeps out of the discs of the
targets outside its robot's group where they will be halfway and all the way
through it, walking on straight (the simulator looks :data:`LOOKAHEAD`
ahead): robots do not wait where people are heading (where a pocket between
them would close round a robot). Its own group walks with it.

Examples
--------
A robot's goal 0.2 m in front of another person (facing -y) who stands where
the robot should be: it moves out of the 0.5 m disc, to the point on the disc
that best sees its own target at the origin (facing +y, ``d_opt`` 1 m away),
off to the side rather than straight back towards it (where eq. 3 would be
0.32, at 0.7 m):

>>> from frontview.evaluation import ViewSpec, evaluate
>>> spec = ViewSpec(1.0, 0.2)
>>> targets = np.array([[0.0, 0.0, np.pi / 2], [0.0, 1.2, -np.pi / 2]])
>>> goals = clear_goals([[0.0, 1.0]], targets, [0, -1], spec, 0.5)
>>> goals.round(2), round(float(np.hypot(*(goals[0] - targets[1, :2]))), 6)
(array([[0.41, 0.91]]), 0.5)
>>> round(float(evaluate(goals[0], targets[0], spec)), 3), round(float(evaluate(
...     [0.0, 0.7], targets[0], spec)), 3)
(0.956, 0.325)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ._validate import FloatArray
from .errors import InputShapeError, ParameterError
from .evaluation import ViewSpec, evaluate_combined
from .world.region import Region
from .world.visibility import line_of_sight

__all__ = ["LOOKAHEAD", "MARGIN", "N_ANGLES", "clear_goals", "outside_discs"]

MARGIN = 0.01
"""The simulator places and avoids at ``s (1 + MARGIN)``: a unicycle that cannot yet
turn or speed up to its safe velocity makes a step a little short of safe, and
that lag then eats into the margin (5 mm at ``s = 0.5`` m), not into ``s``."""

LOOKAHEAD = 3.0
"""Seconds ahead over which the simulator keeps goals out of where the other targets walk
(:func:`clear_goals`' ``lookahead``)."""
N_ANGLES = 32
"""Candidates on each disc's boundary and on each ring around a goal."""
_OUT = 1e-9
"""Candidates sit this much (relative) outside a disc, so rounding cannot put them in it."""
_RINGS = (0.5, 1.0, 2.0)
"""Rings around a blocked goal, in units of ``s``: free points that are not on a boundary."""


def outside_discs(points: Any, centres: Any, radius: float) -> np.ndarray:
    """Whether each point ``(N, 2)`` is at least ``radius`` from every centre ``(K, 2)``.

    Examples
    --------
    >>> outside_discs([[0.0, 0.0], [2.0, 0.0]], [[0.5, 0.0]], 1.0).tolist()
    [False, True]
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    c = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    if not len(c):
        return np.ones(len(p), dtype=bool)
    gap = np.hypot(p[:, None, 0] - c[None, :, 0], p[:, None, 1] - c[None, :, 1])
    return np.asarray((gap >= radius).all(axis=1))


def _circle(centres: FloatArray, radius: float, n: int) -> FloatArray:
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    ring = np.column_stack([np.cos(a), np.sin(a)]) * radius
    return (centres[:, None, :] + ring[None]).reshape(-1, 2)


def _crossings(centres: FloatArray, radius: float) -> FloatArray:
    """Where the boundaries of two discs of equal ``radius`` cross (the corners of a union)."""
    if len(centres) < 2:
        return np.empty((0, 2))
    i, j = np.triu_indices(len(centres), 1)
    d = centres[j] - centres[i]
    dist = np.hypot(d[:, 0], d[:, 1])
    ok = (dist > 0.0) & (dist < 2.0 * radius)
    if not ok.any():
        return np.empty((0, 2))
    d, dist, mid = d[ok], dist[ok], 0.5 * (centres[i[ok]] + centres[j[ok]])
    h = np.sqrt(np.maximum(radius * radius - 0.25 * dist * dist, 0.0))
    perp = np.column_stack([-d[:, 1], d[:, 0]]) / dist[:, None]
    return np.concatenate([mid + h[:, None] * perp, mid - h[:, None] * perp])


def _candidates(goal: FloatArray, centres: FloatArray, facing: FloatArray, space: float,
                n_angles: int) -> FloatArray:
    """Points near ``goal`` to choose from (before the outside-every-disc test)."""
    rel = goal - centres
    dist = np.hypot(rel[:, 0], rel[:, 1])
    out_r = space * (1.0 + _OUT)
    inside = dist < space
    # radial projections; a goal on a centre goes the way its target faces
    away = np.where(dist[inside, None] > 0.0, rel[inside] / np.maximum(dist[inside], 1e-300)[
        :, None], np.column_stack([np.cos(facing[inside]), np.sin(facing[inside])]))
    parts = [centres[inside] + out_r * away]
    near = centres[dist < 3.0 * space]
    parts.append(_circle(near, out_r, n_angles))
    parts.append(_crossings(near, out_r))
    for ring in _RINGS:
        parts.append(_circle(goal[None], ring * space, n_angles))
    # beyond every disc: always outside, whatever the crowd
    far = float(dist.max()) + out_r
    parts.append(_circle(goal[None], far, n_angles))
    return np.concatenate(parts)


def clear_goals(
    goals: Any, targets: Any, observer: Any, spec: ViewSpec, space: float, *,
    world: Region | None = None, clearance: float = 0.0, n_angles: int = N_ANGLES,
    velocities: Any = None, lookahead: float = 0.0,
) -> FloatArray:
    """Goals moved out of every target's personal-space disc (see the module docstring).

    Parameters
    ----------
    goals : array_like, shape (M, 2)
        The plan's goals; NaN rows (no goal) stay NaN.
    targets : array_like, shape (K, 3)
        The targets as the team believes them, ``(x, y, phi)``; rows with a
        NaN position are ignored.
    observer : array_like of int, shape (K,)
        The robot whose group each target is in (-1: none): a robot's group
        is the targets it observes, scored by eq. (5).
    spec : ViewSpec
    space : float
        The personal space ``s``, m (>= 0; 0 returns the goals unchanged).
    world : Region, optional
        In a world, candidates must be ``clearance`` from every wall and see
        each of the group's targets.
    clearance : float
        How far goals keep from walls, m (>= 0).
    n_angles : int
        Candidates per circle (>= 4).
    velocities : array_like, shape (K, 2), optional
        The targets' believed velocities; with ``lookahead``, a goal keeps out
        of the discs of the targets outside its robot's group also where they
        will be halfway and all the way through the next ``lookahead`` seconds,
        walking on straight: a robot does not wait where people are heading (a
        pocket between them closes round it). Its own group walks with it.
    lookahead : float
        Seconds (>= 0; default 0: the discs where the targets are now).

    Returns
    -------
    ndarray, shape (M, 2)
        Every goal at least ``s`` from every target (in a world, when some
        candidate is free of walls; otherwise the goal stays where it was and
        the navigator keeps the robot out of the disc).

    Raises
    ------
    ParameterError, InputShapeError
        On a bad ``space``, ``clearance`` or ``n_angles``, or mismatched shapes.

    Examples
    --------
    A goal 0.1 m from a lone target with no group (an idle robot) moves
    straight out to 0.5 m:

    >>> clear_goals([[0.1, 0.0]], [[0.0, 0.0, 0.0]], [-1], ViewSpec(1.0, 0.2), 0.5).round(6)
    array([[0.5, 0. ]])
    """
    g = np.array(goals, dtype=np.float64)
    if g.ndim != 2 or g.shape[1] != 2:
        raise InputShapeError(f"goals must have shape (M, 2), got shape {g.shape}")
    tgt = np.asarray(targets, dtype=np.float64).reshape(-1, 3)
    obs = np.asarray(observer).reshape(-1)
    if obs.shape != (len(tgt),):
        raise InputShapeError(f"observer must have shape ({len(tgt)},), got {obs.shape}")
    for name, value in (("space", space), ("clearance", clearance)):
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not (
                math.isfinite(value) and value >= 0.0):
            raise ParameterError(f"clear_goals: {name} must be a finite number >= 0, "
                                 f"got {value!r}")
    if not isinstance(n_angles, int) or isinstance(n_angles, bool) or n_angles < 4:
        raise ParameterError(f"clear_goals: n_angles must be an int >= 4, got {n_angles!r}")
    if not isinstance(lookahead, (int, float)) or isinstance(lookahead, bool) or not (
            math.isfinite(lookahead) and lookahead >= 0.0):
        raise ParameterError(f"clear_goals: lookahead must be a finite number >= 0, "
                             f"got {lookahead!r}")
    known = ~np.isnan(tgt[:, :2]).any(axis=1)
    ahead = np.empty((0, 3))
    ahead_obs = np.empty(0, dtype=np.int64)
    if velocities is not None and lookahead > 0.0:
        vel = np.asarray(velocities, dtype=np.float64)
        if vel.shape != (len(tgt), 2):
            raise InputShapeError(f"velocities must have shape ({len(tgt)}, 2), "
                                  f"got {vel.shape}")
        go = known & np.isfinite(vel).all(axis=1) & (np.hypot(vel[:, 0], vel[:, 1]) > 0.0)
        ahead = np.concatenate([np.column_stack([tgt[go, :2] + vel[go] * (f * lookahead),
                                                 tgt[go, 2]]) for f in (0.5, 1.0)])
        ahead_obs = np.tile(obs[go].astype(np.int64), 2)
    tgt, obs = tgt[known], obs[known].astype(np.int64)
    if space == 0.0 or not len(tgt):
        return g
    centres = tgt[:, :2]
    has = ~np.isnan(g[:, 0])
    blocked = np.zeros(len(g), dtype=bool)
    blocked[has] = ~outside_discs(g[has], centres, space)
    if len(ahead):
        gap = np.hypot(g[:, None, 0] - ahead[None, :, 0], g[:, None, 1] - ahead[None, :, 1])
        theirs = ahead_obs[None, :] != np.arange(len(g))[:, None]
        blocked |= has & ((gap < space) & theirs).any(axis=1)
    for i in np.flatnonzero(blocked):
        discs = np.concatenate([tgt, ahead[ahead_obs != i]]) if len(ahead) else tgt
        g[i] = _best(g[i], discs, tgt[obs == i], spec, space, world, clearance, n_angles)
    return g


def _best(goal: FloatArray, targets: FloatArray, group: FloatArray, spec: ViewSpec,
          space: float, world: Region | None, clearance: float, n_angles: int) -> FloatArray:
    """The best candidate for one blocked goal (see the module docstring)."""
    cand = _candidates(goal, targets[:, :2], targets[:, 2], space, n_angles)
    cand = cand[_valid(cand, targets, space, world, clearance)]
    if not len(cand):
        return goal
    best = _pick(cand, goal, group, spec, space, world)
    # on a disc's boundary: a finer look between its neighbours on that circle
    rel = best - targets[:, :2]
    dist = np.hypot(rel[:, 0], rel[:, 1])
    k = int(np.argmin(dist))
    if len(group) and dist[k] <= space * (1.0 + 2.0 * _OUT):
        step = 2.0 * math.pi / n_angles
        a = math.atan2(rel[k, 1], rel[k, 0]) + np.linspace(-step, step, n_angles + 1)
        fine = targets[k, :2] + dist[k] * np.column_stack([np.cos(a), np.sin(a)])
        cand = np.concatenate([best[None], fine])  # the first is valid: it was picked
        return _pick(cand[_valid(cand, targets, space, world, clearance)], goal, group, spec,
                     space, world)
    return best


def _valid(cand: FloatArray, targets: FloatArray, space: float, world: Region | None,
           clearance: float) -> np.ndarray:
    """Which candidates are outside every disc (and, in a world, free of walls)."""
    ok = outside_discs(cand, targets[:, :2], space)
    if world is not None and len(cand):
        ok &= np.asarray(world.is_free(cand, clearance=clearance), dtype=bool)
    return ok


def _pick(cand: FloatArray, goal: FloatArray, group: FloatArray, spec: ViewSpec,
          space: float, world: Region | None) -> FloatArray:
    """The highest-scoring candidate, the nearest to ``goal`` among ties."""
    score = _score(cand, group, spec, world)
    near = _ties(np.hypot(cand[:, 0] - goal[0], cand[:, 1] - goal[1]), space)
    return np.asarray(cand[np.lexsort((near, -score))[0]], dtype=np.float64)


def _ties(near: FloatArray, space: float) -> FloatArray:
    """Distances to the goal, equal within a millionth of ``s``: on a tie the earlier
    candidate wins (the radial projections come first)."""
    return np.floor(near / (space * 1e-6))


def _score(cand: FloatArray, group: FloatArray, spec: ViewSpec,
           world: Region | None) -> FloatArray:
    """Eq. (5) of ``group`` at each candidate; 0 where a wall hides one of its targets."""
    if not len(group) or not len(cand):
        return np.zeros(len(cand))
    score = np.asarray(evaluate_combined(cand, group, spec), dtype=np.float64).reshape(-1)
    if world is not None:
        seen = np.asarray(line_of_sight(cand[:, None, :], group[None, :, :2], world))
        score = np.where(seen.reshape(len(cand), -1).all(axis=1), score, 0.0)
    return score
