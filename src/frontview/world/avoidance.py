"""Reciprocal collision avoidance for disc robots, vectorised over the team.

Each robot picks the velocity closest to its preferred one inside a set of
half-planes in velocity space (and its speed disc):

* **ORCA** half-planes (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body
  collision avoidance", ISRR 2009) for every neighbour within reach of the
  time horizon ``tau``: each robot takes half the responsibility of avoiding a
  collision within ``tau``. They anticipate, so robots swerve early and
  smoothly. Walls get the analogous ``n . v <= (d - r) / tau_obs``.
* **Step-safety** half-planes, the buffered-Voronoi-cell condition (Zhou,
  Wang, Bandyopadhyay, Schwager, RA-L 2017) for one step of length ``dt``:
  ``n_ij . v_i <= (d_ij - r_i - r_j) / (2 dt)`` towards each neighbour and
  ``n . v_i <= (d - r_i) / dt`` towards each wall edge. Because the distance
  to a convex set (a disc, a segment) is convex along a straight motion,
  these keep every pair at least ``r_i + r_j`` apart and every robot at least
  ``r_i`` from every wall during the whole step, whatever the others do
  within their own half-planes. They always contain ``v = 0``.

Movers (people, or anything else that moves without reacting) are discs
that move straight at their velocity ``u_k`` over the step; the robot takes
the whole responsibility: step-safety ``n . v <= n . u_k + (d - r_i - R_k) / dt``
(hard, like walls) and, for the nearest few, ORCA's anticipation with the
obstacle horizon (soft).

When ORCA and step-safety together leave no velocity (dense crowds against
walls), ORCA is dropped for that robot and step-safety alone decides, so the
guarantee never lapses. The small linear program of each robot (2 variables,
C half-planes and a disc) is solved exactly for all robots at once by
enumerating its candidate optima: the clipped preferred velocity, its
projection on each line, each line's two crossings of the speed circle and
each pair of lines' intersection. With numba installed (the ``fast`` extra),
compiled kernels (:mod:`frontview.world._numba_kernels`) solve each program by
RVO2's incremental linear program and look only at neighbours within reach,
to the same answers; ``FRONTVIEW_NUMBA=0`` selects the numpy code.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix
from ..errors import InputShapeError, ParameterTypeError, PlanningError
from . import _kernels
from ._geometry import closest_points_on_segments
from .region import Region

__all__ = ["safe_velocities", "step_is_safe"]

#: Feasibility tolerance of the velocity program, relative to the speed limit.
VEL_RTOL = 1e-9


def _per_robot(value: Any, m: int, name: str) -> FloatArray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(m, float(arr))
    if arr.shape != (m,):
        raise InputShapeError(
            f"{name} must be a number or have shape ({m},), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise PlanningError(f"{name} must be finite and > 0, got {arr.tolist()!r}")
    return arr


def _positive(name: str, value: float) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise ParameterTypeError(f"{name} must be a number, got {value!r}")
    if not (math.isfinite(value) and value > 0):
        raise PlanningError(f"{name} must be finite and > 0, got {value!r}")
    return float(value)


def _c(a: FloatArray) -> FloatArray:
    """A C-contiguous, writeable float64 array (one compiled signature for the kernels)."""
    if a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable:
        return a
    return np.array(a, dtype=np.float64, order="C")


def _world_edges(world: Region | None) -> FloatArray:
    return np.zeros((0, 2, 2)) if world is None else _c(world.edges)


def _movers(movers: Any) -> tuple[FloatArray, FloatArray, FloatArray] | None:
    """Validated ``(positions (K, 2), velocities (K, 2), radius (K,))``, or None."""
    if movers is None:
        return None
    if not isinstance(movers, tuple) or len(movers) != 3:
        raise ParameterTypeError(
            "movers must be None or a tuple (positions, velocities, radius), "
            f"got {type(movers).__name__}"
        )
    q = as_matrix(movers[0], "movers positions", 2)
    u = as_matrix(movers[1], "movers velocities", 2)
    if u.shape != q.shape:
        raise InputShapeError(f"movers velocities must have shape {q.shape}, got shape {u.shape}")
    rad = np.asarray(movers[2], dtype=float)
    if rad.ndim == 0:
        rad = np.full(len(q), float(rad))
    if rad.shape != (len(q),):
        raise InputShapeError(
            f"movers radius must be a number or have shape ({len(q)},), got shape {rad.shape}"
        )
    if not np.all(np.isfinite(rad)) or np.any(rad < 0):
        raise PlanningError(f"movers radius must be finite and >= 0, got {rad.tolist()!r}")
    return q, u, rad


def _orca_lines(
    rel: FloatArray, rel_vel: FloatArray, rr: FloatArray, v_own: FloatArray, tau: float,
    dt: float, share: float = 0.5,
) -> tuple[FloatArray, FloatArray]:
    """ORCA half-planes ``a . v <= b`` for robot-neighbour pairs (RVO2's construction).

    ``rel = p_j - p_i``, ``rel_vel = v_i - v_j``, ``rr = r_i + r_j``, all (..., 2) or (...);
    ``share`` is robot i's part of the avoidance (1 against a mover that does not react).
    """
    px, py = rel[..., 0], rel[..., 1]
    vx, vy = rel_vel[..., 0], rel_vel[..., 1]
    dist2 = px * px + py * py
    r2 = rr * rr
    apart = dist2 > r2
    # apart: the velocity obstacle is a cone truncated by a disc at rel / tau
    wx, wy = vx - px / tau, vy - py / tau
    w2 = wx * wx + wy * wy
    dot1 = wx * px + wy * py
    on_disc = (dot1 < 0.0) & (dot1 * dot1 > r2 * w2)
    wlen = np.sqrt(np.maximum(w2, 1e-300))
    ux_d, uy_d = wx / wlen, wy / wlen
    dir_disc = np.stack([uy_d, -ux_d], axis=-1)
    u_disc = (rr / tau - wlen)[..., None] * np.stack([ux_d, uy_d], axis=-1)
    leg = np.sqrt(np.maximum(dist2 - r2, 0.0))
    safe2 = np.maximum(dist2, 1e-300)
    left = (px * wy - py * wx) > 0.0
    left_dir = np.stack([px * leg - py * rr, px * rr + py * leg], axis=-1) / safe2[..., None]
    right_dir = -np.stack([px * leg + py * rr, -px * rr + py * leg], axis=-1) / safe2[..., None]
    dir_leg = np.where(left[..., None], left_dir, right_dir)
    proj = (vx * dir_leg[..., 0] + vy * dir_leg[..., 1])[..., None]
    u_leg = proj * dir_leg - rel_vel
    # overlapping already: get out within one step
    cx, cy = vx - px / dt, vy - py / dt
    clen = np.sqrt(np.maximum(cx * cx + cy * cy, 1e-300))
    ucx, ucy = cx / clen, cy / clen
    dir_hit = np.stack([ucy, -ucx], axis=-1)
    u_hit = (rr / dt - clen)[..., None] * np.stack([ucx, ucy], axis=-1)
    direction = np.where(
        apart[..., None], np.where(on_disc[..., None], dir_disc, dir_leg), dir_hit
    )
    u = np.where(apart[..., None], np.where(on_disc[..., None], u_disc, u_leg), u_hit)
    point = v_own + share * u
    a = np.stack([direction[..., 1], -direction[..., 0]], axis=-1)  # permitted: left of direction
    return a, (a * point).sum(-1)


def _closest_feasible(
    vp: FloatArray, a: FloatArray, b: FloatArray, active: np.ndarray, vmax: FloatArray
) -> tuple[FloatArray, np.ndarray]:
    """Per robot, the velocity nearest ``vp`` with ``a . v <= b`` (active rows) and ``|v| <= vmax``.

    Returns velocities (M, 2) and whether each program was feasible; an
    infeasible one gets the candidate in the speed disc of least worst violation.
    """
    m, c, _ = a.shape
    tol = VEL_RTOL * vmax[:, None]
    ax, ay = a[..., 0], a[..., 1]
    speed = np.hypot(vp[:, 0], vp[:, 1])
    clip = np.minimum(1.0, vmax / np.maximum(speed, 1e-300))
    cands = [vp[:, None] * clip[:, None, None], np.zeros((m, 1, 2))]
    valid = [np.ones((m, 2), dtype=bool)]
    g = ax * vp[:, None, 0] + ay * vp[:, None, 1] - b
    cands.append(vp[:, None] - g[..., None] * a)
    valid.append(active)
    h2 = vmax[:, None] ** 2 - b * b
    hh = np.sqrt(np.maximum(h2, 0.0))[..., None]
    foot = b[..., None] * a
    tang = np.stack([-ay, ax], axis=-1)
    cands += [foot + hh * tang, foot - hh * tang]
    valid += [active & (h2 >= 0.0)] * 2
    if c > 1:
        i, j = np.triu_indices(c, 1)
        det = ax[:, i] * ay[:, j] - ay[:, i] * ax[:, j]
        ok = active[:, i] & active[:, j] & (np.abs(det) > 1e-9)
        sdet = np.where(ok, det, 1.0)
        x = (b[:, i] * ay[:, j] - b[:, j] * ay[:, i]) / sdet
        y = (ax[:, i] * b[:, j] - ax[:, j] * b[:, i]) / sdet
        cands.append(np.stack([x, y], axis=-1))
        valid.append(ok)
    cand = np.concatenate(cands, axis=1)  # (M, N, 2)
    ok = np.concatenate(valid, axis=1)
    excess = np.einsum("mnk,mck->mnc", cand, a) - b[:, None, :]
    lines = np.where(active[:, None, :], excess, -np.inf).max(axis=-1, initial=-np.inf)
    over = np.hypot(cand[..., 0], cand[..., 1]) - vmax[:, None]
    worst = np.maximum(lines, over)
    feasible = ok & (worst <= tol)
    cost = ((cand - vp[:, None]) ** 2).sum(-1)
    pick = np.argmin(np.where(feasible, cost, np.inf), axis=1)
    # the speed limit holds even then (0 is always a candidate)
    fallback = np.argmin(np.where(ok & (over <= tol), lines, np.inf), axis=1)
    found = feasible.any(axis=1)
    pick = np.where(found, pick, fallback)
    return cand[np.arange(m), pick], found


def _least_violation(
    a: FloatArray, b: FloatArray, active: np.ndarray, vmax: FloatArray
) -> FloatArray:
    """Per robot, the ``v`` with ``|v| <= vmax`` that minimises ``max_c (a_c . v - b_c)``.

    For a program with no feasible point (a robot cornered by walls, robots and
    movers), the velocity that breaks its worst half-plane least. The objective
    is convex and piecewise linear, so its minimum over the disc lies where one
    piece meets the circle at its steepest descent (``-vmax a_c / |a_c|``), where
    two pieces are equal on the circle, or where three are equal inside it (or
    at 0 when nothing is active); every such point is a candidate, and the best
    one within the speed limit is taken (the lowest candidate on ties).
    """
    m, c, _ = a.shape
    norm = np.maximum(np.hypot(a[..., 0], a[..., 1]), 1e-300)
    cands = [np.zeros((m, 1, 2)), -(vmax[:, None] / norm)[..., None] * a]
    valid = [np.ones((m, 1), dtype=bool), active]
    if c > 1:
        i, j = np.triu_indices(c, 1)
        d = a[:, i] - a[:, j]
        e = b[:, i] - b[:, j]
        d2 = np.maximum((d * d).sum(-1), 1e-300)
        foot = (e / d2)[..., None] * d
        h2 = vmax[:, None] ** 2 - e * e / d2
        along = (np.sqrt(np.maximum(h2, 0.0)) / np.sqrt(d2))[..., None] * np.stack(
            [-d[..., 1], d[..., 0]], axis=-1)
        ok = active[:, i] & active[:, j] & (h2 >= 0.0) & (d2 > 1e-18)
        cands += [foot + along, foot - along]
        valid += [ok, ok]
    if c > 2:
        i, j, k = (np.asarray(x) for x in zip(*_triples(c), strict=True))
        d1, d2_ = a[:, i] - a[:, j], a[:, i] - a[:, k]
        e1, e2 = b[:, i] - b[:, j], b[:, i] - b[:, k]
        det = d1[..., 0] * d2_[..., 1] - d1[..., 1] * d2_[..., 0]
        ok = active[:, i] & active[:, j] & active[:, k] & (np.abs(det) > 1e-12)
        sdet = np.where(ok, det, 1.0)
        x = (e1 * d2_[..., 1] - e2 * d1[..., 1]) / sdet
        y = (d1[..., 0] * e2 - d2_[..., 0] * e1) / sdet
        cands.append(np.stack([x, y], axis=-1))
        valid.append(ok)
    cand = np.concatenate(cands, axis=1)
    ok = np.concatenate(valid, axis=1)
    excess = np.einsum("mnk,mck->mnc", cand, a) - b[:, None, :]
    lines = np.where(active[:, None, :], excess, -np.inf).max(axis=-1, initial=-np.inf)
    inside = np.hypot(cand[..., 0], cand[..., 1]) <= vmax[:, None] * (1.0 + VEL_RTOL)
    pick = np.argmin(np.where(ok & inside, lines, np.inf), axis=1)
    return cand[np.arange(m), pick]


def _triples(c: int) -> list[tuple[int, int, int]]:
    return [(i, j, k) for i in range(c) for j in range(i + 1, c) for k in range(j + 1, c)]


def safe_velocities(
    positions: Any,
    preferred_velocities: Any,
    radius: Any,
    max_speed: Any,
    world: Region | None = None,
    *,
    dt: float,
    velocities: Any = None,
    time_horizon: float = 2.0,
    obstacle_time_horizon: float = 1.0,
    max_neighbors: int = 8,
    max_edges: int = 6,
    movers: Any = None,
) -> FloatArray:
    """Velocities near the preferred ones that keep disc robots apart and inside the free space.

    Parameters
    ----------
    positions : array_like, shape (M, 2)
        Robot centres, metres; assumed to start apart and clear of walls.
    preferred_velocities : array_like, shape (M, 2)
        What each robot would do alone (e.g. towards its next waypoint), m/s.
    radius, max_speed : float or array_like, shape (M,)
        Robot radii (metres) and speed limits (m/s), > 0.
    world : Region or None, optional
        Walls and obstacles to stay clear of; None for an open plane.
    dt : float
        The step the velocities will be held for; the safety guarantee is
        for straight motion over ``dt``.
    velocities : array_like, shape (M, 2), optional
        Current velocities, used by ORCA's anticipation; default the
        preferred ones.
    time_horizon, obstacle_time_horizon : float, optional
        ORCA horizons for robots and walls, seconds.
    max_neighbors, max_edges : int, optional
        ORCA considers this many nearest robots and wall edges (the
        step-safety half-planes always include every robot and edge within
        reach of one step); also this many nearest movers.
    movers : tuple or None, optional
        ``(positions (K, 2), velocities (K, 2), radius)`` of discs that move
        straight at their velocities and do not react (radius a number or
        (K,), >= 0): each robot keeps ``|p_i - q_k| >= r_i + radius_k``
        during the step, and is pushed out of a disc it already is in.

    Returns
    -------
    ndarray, shape (M, 2)
        Velocities with ``|v_i| <= max_speed_i``. Moving every robot by
        ``v_i dt`` keeps ``|p_i - p_j| >= r_i + r_j`` and a distance of at
        least ``r_i`` to every wall edge (and ``r_i + radius_k`` from every
        mover moving at its velocity), whenever each robot's step-safety
        program is feasible.

    Examples
    --------
    Two robots heading at each other both swerve the same way (to their right),
    each taking half of the avoidance:

    >>> v = safe_velocities([[0.0, 0.0], [3.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]],
    ...                     0.5, 1.0, dt=0.1)
    >>> bool(v[0, 1] < 0 < v[1, 1]), np.allclose(v[0], -v[1])
    (True, True)
    >>> safe_velocities([[0.0, 0.0]], [[1.0, 0.0]], 0.5, 1.0, dt=0.1)
    array([[1., 0.]])

    A person (radius 0.3) 1 m ahead walking towards the robot at 0.5 m/s: the
    gap of 0.2 m may close by at most 0.2 m in the step of 0.1 s, of which
    the person takes 0.05 m:

    >>> person = ([[1.0, 0.0]], [[-0.5, 0.0]], 0.3)
    >>> safe_velocities([[0.0, 0.0]], [[2.0, 0.0]], 0.5, 2.0, dt=0.1, movers=person,
    ...                 obstacle_time_horizon=1e-3).round(6)
    array([[1.5, 0. ]])
    """
    p = as_matrix(positions, "positions", 2)
    m = len(p)
    vp = as_matrix(preferred_velocities, "preferred_velocities", 2)
    if vp.shape != p.shape:
        raise InputShapeError(
            f"preferred_velocities must have shape {p.shape}, got shape {vp.shape}"
        )
    r = _per_robot(radius, m, "radius")
    vmax = _per_robot(max_speed, m, "max_speed")
    dt = _positive("dt", dt)
    tau = _positive("time_horizon", time_horizon)
    tau_obs = _positive("obstacle_time_horizon", obstacle_time_horizon)
    for name, val in (("max_neighbors", max_neighbors), ("max_edges", max_edges)):
        if not isinstance(val, int) or isinstance(val, bool) or val < 0:
            raise PlanningError(f"{name} must be an integer >= 0, got {val!r}")
    vc = vp if velocities is None else as_matrix(velocities, "velocities", 2)
    if vc.shape != p.shape:
        raise InputShapeError(f"velocities must have shape {p.shape}, got shape {vc.shape}")
    return _safe_velocities(p, vp, r, vmax, world, dt, vc, tau, tau_obs, max_neighbors,
                            max_edges, _movers(movers))


def _safe_velocities(
    p: FloatArray, vp: FloatArray, r: FloatArray, vmax: FloatArray, world: Region | None,
    dt: float, vc: FloatArray, tau: float, tau_obs: float, max_neighbors: int, max_edges: int,
    mv: tuple[FloatArray, FloatArray, FloatArray] | None,
) -> FloatArray:
    """:func:`safe_velocities` on validated arrays (``r``, ``vmax`` per robot, ``mv`` the
    validated movers or None)."""
    m = len(p)
    if m == 0:
        return np.zeros((0, 2))
    kernels = _kernels.load()
    if kernels is not None:
        q, u, rk = mv if mv is not None else (np.zeros((0, 2)),) * 2 + (np.zeros(0),)
        return np.asarray(kernels.velocities(
            _c(p), _c(vp), _c(vc), _c(r), _c(vmax), _world_edges(world), _c(q), _c(u), _c(rk),
            dt, tau, tau_obs, max_neighbors, max_edges, VEL_RTOL))
    rows = np.arange(m)[:, None]
    blocks_a: list[FloatArray] = []
    blocks_b: list[FloatArray] = []
    blocks_on: list[np.ndarray] = []
    hard: list[np.ndarray] = []

    def add(a: FloatArray, b: FloatArray, on: np.ndarray, is_hard: bool) -> None:
        blocks_a.append(a)
        blocks_b.append(np.where(on, b, 1.0))
        blocks_on.append(on)
        hard.append(np.full(on.shape[1], is_hard))

    if m > 1:
        rel = p[None, :, :] - p[:, None, :]  # rel[i, j] = p_j - p_i
        dist = np.hypot(rel[..., 0], rel[..., 1])
        np.fill_diagonal(dist, np.inf)
        rr = r[:, None] + r[None, :]
        reach_step = rr + (vmax[:, None] + vmax[None, :]) * dt
        reach_orca = rr + (vmax[:, None] + vmax[None, :]) * tau
        order = np.argsort(dist, axis=1, kind="stable")
        n_step = int((dist < reach_step).sum(axis=1).max())
        if n_step:
            # by slack, so that the first n_step hold every one within reach
            j = np.argsort(dist - reach_step, axis=1, kind="stable")[:, :n_step]
            d, rel_j, rr_j = dist[rows, j], rel[rows, j], rr[rows, j]
            on = d < reach_step[rows, j]
            n = rel_j / np.maximum(d, 1e-300)[..., None]
            tol = VEL_RTOL * vmax[:, None]
            add(n, (d - rr_j) / (2.0 * dt) - tol, on, True)
        n_orca = min(max_neighbors, m - 1)
        if n_orca:
            j = order[:, :n_orca]
            on = dist[rows, j] < reach_orca[rows, j]
            if on.any():
                a, b = _orca_lines(
                    rel[rows, j], vc[:, None, :] - vc[j], rr[rows, j], vc[:, None, :], tau, dt
                )
                add(a, b, on, False)
    if world is not None and len(world.edges):
        cx, cy, d = closest_points_on_segments(p, world.edges)  # (M, E)
        order = np.argsort(d, axis=1, kind="stable")
        reach_step = (r + vmax * dt)[:, None]
        reach_obs = (r + vmax * tau_obs)[:, None]
        normal = np.stack([cx - p[:, 0:1], cy - p[:, 1:2]], axis=-1)
        normal /= np.maximum(d, 1e-300)[..., None]
        n_step = int((d < reach_step).sum(axis=1).max())
        if n_step:
            e = order[:, :n_step]
            on = d[rows, e] < reach_step
            tol = VEL_RTOL * vmax[:, None]
            add(normal[rows, e], (d[rows, e] - r[:, None]) / dt - tol, on, True)
        n_obs = min(max_edges, len(world.edges))
        if n_obs:
            e = order[:, :n_obs]
            on = d[rows, e] < reach_obs
            if on.any():
                add(normal[rows, e], (d[rows, e] - r[:, None]) / tau_obs, on, False)
    if mv is not None and len(mv[0]):
        q, u, rk = mv
        rel = q[None, :, :] - p[:, None, :]  # rel[i, k] = q_k - p_i
        dist = np.hypot(rel[..., 0], rel[..., 1])
        rr = r[:, None] + rk[None, :]
        closing = vmax[:, None] + np.hypot(u[:, 0], u[:, 1])[None, :]
        order = np.argsort(dist, axis=1, kind="stable")
        slack = dist - (rr + closing * dt)
        n_step = int((slack < 0.0).sum(axis=1).max())
        if n_step:
            k = np.argsort(slack, axis=1, kind="stable")[:, :n_step]
            d, rr_k = dist[rows, k], rr[rows, k]
            on = slack[rows, k] < 0.0
            n = rel[rows, k] / np.maximum(d, 1e-300)[..., None]
            tol = VEL_RTOL * vmax[:, None]
            add(n, (n * u[k]).sum(-1) + (d - rr_k) / dt - tol, on, True)
        n_orca = min(max_neighbors, len(q))
        if n_orca:
            k = order[:, :n_orca]
            on = dist[rows, k] < rr[rows, k] + closing[rows, k] * tau_obs
            if on.any():
                a, b = _orca_lines(rel[rows, k], vc[:, None, :] - u[k], rr[rows, k],
                                   vc[:, None, :], tau_obs, dt, share=1.0)
                add(a, b, on, False)
    if not blocks_a:
        speed = np.hypot(vp[:, 0], vp[:, 1])
        return vp * np.minimum(1.0, vmax / np.maximum(speed, 1e-300))[:, None]
    a = np.concatenate(blocks_a, axis=1)
    b = np.concatenate(blocks_b, axis=1)
    on = np.concatenate(blocks_on, axis=1)
    is_hard = np.concatenate(hard)
    v, found = _closest_feasible(vp, a, b, on, vmax)
    if not found.all():
        # ORCA over-constrains this robot: keep only the step-safety half-planes
        redo = np.flatnonzero(~found)
        ha, hb, hon = a[redo][:, is_hard], b[redo][:, is_hard], on[redo][:, is_hard]
        v_safe, ok = _closest_feasible(vp[redo], ha, hb, hon, vmax[redo])
        if not ok.all():  # cornered: the least worst violation within the speed limit
            bad = ~ok
            v_safe[bad] = _least_violation(ha[bad], hb[bad], hon[bad], vmax[redo][bad])
        v[redo] = v_safe
    return v


def step_is_safe(
    positions: Any, waypoints: Any, radius: Any, max_speed: Any, world: Region | None = None,
    *, dt: float, movers: Any = None,
) -> np.ndarray:
    """Whether each robot's motion stays inside its step-safety half-planes.

    The step-safety half-planes of :func:`safe_velocities`, written for
    displacements (``n . d <= (d_ij - r_i - r_j) / 2`` towards each neighbour
    within reach, ``n . d <= d_e - r_i`` towards each wall edge within reach),
    bound a convex set of displacements that contains 0. Every point of it
    keeps the robot clear of the walls and, when each neighbour keeps to its
    own set, of the neighbours. Towards each mover within reach the set has
    ``n . (d - u_k dt) <= d_k - r_i - radius_k``. A motion whose path lies in the convex hull of
    ``waypoints`` (for a unicycle's arc: its chord's end and the apex of its
    tangents) is safe when every waypoint is in the set.

    Parameters
    ----------
    positions : array_like, shape (M, 2)
        Where the robots start the step.
    waypoints : array_like, shape (M, P, 2)
        Points (absolute) whose hull with the start holds each robot's path.
    radius, max_speed : float or array_like, shape (M,)
    world : Region or None
    dt : float
    movers : tuple or None, optional
        As :func:`safe_velocities`.

    Returns
    -------
    ndarray of bool, shape (M,)

    Examples
    --------
    Two robots 1 m apart, radius 0.4: each may close 0.1 m of the gap.

    >>> p = [[0.0, 0.0], [1.0, 0.0]]
    >>> step_is_safe(p, [[[0.09, 0.0]], [[0.91, 0.0]]], 0.4, 1.0, dt=0.2)
    array([ True,  True])
    >>> step_is_safe(p, [[[0.15, 0.0]], [[1.0, 0.0]]], 0.4, 1.0, dt=0.2)
    array([False,  True])
    """
    p = as_matrix(positions, "positions", 2)
    m = len(p)
    w = np.asarray(waypoints, dtype=float)
    if w.ndim != 3 or w.shape[0] != m or w.shape[2] != 2:
        raise InputShapeError(f"waypoints must have shape ({m}, P, 2), got shape {w.shape}")
    return _steps_safe(p, w, _per_robot(radius, m, "radius"),
                       _per_robot(max_speed, m, "max_speed"), world, _positive("dt", dt),
                       _movers(movers))


def _steps_safe(
    p: FloatArray, w: FloatArray, r: FloatArray, vmax: FloatArray, world: Region | None,
    dt: float, mv: tuple[FloatArray, FloatArray, FloatArray] | None,
) -> np.ndarray:
    """:func:`step_is_safe` on validated arrays (``r``, ``vmax`` per robot, ``mv`` the
    validated movers or None)."""
    m = len(p)
    kernels = _kernels.load()
    if kernels is not None and m:
        q, u, rk = mv if mv is not None else (np.zeros((0, 2)),) * 2 + (np.zeros(0),)
        return np.asarray(kernels.steps_safe(_c(p), _c(w), _c(r), _c(vmax), _world_edges(world),
                                             _c(q), _c(u), _c(rk), dt))
    d = w - p[:, None, :]  # (M, P, 2) displacements
    ok = np.ones(m, dtype=bool)
    if m > 1:
        rel = p[None, :, :] - p[:, None, :]
        dist = np.hypot(rel[..., 0], rel[..., 1])
        np.fill_diagonal(dist, np.inf)
        rr = r[:, None] + r[None, :]
        on = dist < rr + (vmax[:, None] + vmax[None, :]) * dt
        n = rel / np.maximum(dist, 1e-300)[..., None]
        lhs = np.einsum("ijc,ipc->ijp", n, d)  # n_ij . d_i for every waypoint
        rhs = 0.5 * (dist - rr)
        ok &= ~np.any(on[..., None] & (lhs > rhs[..., None] + 1e-12), axis=(1, 2))
    if world is not None and len(world.edges):
        cx, cy, de = closest_points_on_segments(p, world.edges)  # (M, E)
        on = de < (r + vmax * dt)[:, None]
        normal = np.stack([cx - p[:, 0:1], cy - p[:, 1:2]], axis=-1)
        normal /= np.maximum(de, 1e-300)[..., None]
        lhs = np.einsum("iec,ipc->iep", normal, d)
        rhs = de - r[:, None]
        ok &= ~np.any(on[..., None] & (lhs > rhs[..., None] + 1e-12), axis=(1, 2))
    if mv is not None and len(mv[0]) and m:
        q, u, rk = mv
        rel = q[None, :, :] - p[:, None, :]
        dist = np.hypot(rel[..., 0], rel[..., 1])
        rr = r[:, None] + rk[None, :]
        on = dist < rr + (vmax[:, None] + np.hypot(u[:, 0], u[:, 1])[None, :]) * dt
        n = rel / np.maximum(dist, 1e-300)[..., None]
        lhs = np.einsum("ikc,ipc->ikp", n, d) - dt * (n * u[None]).sum(-1)[..., None]
        rhs = dist - rr
        ok &= ~np.any(on[..., None] & (lhs > rhs[..., None] + 1e-12), axis=(1, 2))
    return ok
