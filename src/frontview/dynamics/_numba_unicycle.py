"""The compiled twin of :func:`frontview.dynamics.unicycle_step` (numba).

Imported only through :func:`frontview.world._kernels.load`, which re-exports
:func:`unicycle_steps`. It does the same floating-point operations in the same
order as the numpy code, row by row, so the two agree bit for bit (the tests
compare them so), including the choice of which robots are left exactly as
they are.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from .unicycle import _SMALL as SMALL
from .unicycle import SUBSET_MIN

_TWO_PI = 2.0 * math.pi
_EPS = float(np.finfo(np.float64).eps)  # np.sinc's stand-in for 0


@njit(cache=True, inline="always")
def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one value (NaN stays NaN)."""
    if x != x:
        return x
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@njit(cache=True, inline="always")
def _row(state: np.ndarray, command: np.ndarray, i: int, vmax: float, wmax: float,
         amax: float, awmax: float, dt: float, halt: bool, out: np.ndarray,
         distance: np.ndarray, turned: np.ndarray, wrap_small: bool) -> None:
    """One row of ``unicycle._step``."""
    v0 = state[i, 3]
    w0 = state[i, 4]
    v_cmd = _clip(command[i, 0], -vmax, vmax)
    w_cmd = _clip(command[i, 1], -wmax, wmax)
    dv = amax * dt
    dw = awmax * dt
    v1 = v0 + _clip(v_cmd - v0, -dv, dv)
    w1 = w0 + _clip(w_cmd - w0, -dw, dw)
    inv_2dt = 0.5 / dt
    v_mean = v1 - (v1 - v0) * (abs(v1 - v0) / amax) * inv_2dt
    w_mean = w1 - (w1 - w0) * (abs(w1 - w0) / awmax) * inv_2dt
    if halt:
        v1 = 0.0
        w1 = 0.0
        v_mean = 0.0
        w_mean = 0.0
    dtheta = w_mean * dt
    x = math.pi * (dtheta / _TWO_PI)
    y = x if x != 0.0 else _EPS
    chord = v_mean * dt * (math.sin(y) / y)
    heading = state[i, 2]
    mid = heading + 0.5 * dtheta
    out[i, 0] = state[i, 0] + chord * math.cos(mid)
    out[i, 1] = state[i, 1] + chord * math.sin(mid)
    if dtheta == 0.0:
        out[i, 2] = heading
    else:
        a = heading + dtheta + math.pi
        if wrap_small:  # np.remainder (numpy's divmod: a zero is +0)
            r = np.fmod(a, _TWO_PI)
            if r != 0.0:
                if r < 0.0:
                    r += _TWO_PI
            else:
                r = 0.0
        else:  # unicycle.modulo's fmod and fix-up
            r = np.fmod(a, _TWO_PI)
            if r < 0.0:
                r += _TWO_PI
        out[i, 2] = r - math.pi
    out[i, 3] = v1
    out[i, 4] = w1
    distance[i] = abs(v_mean) * dt
    turned[i] = abs(dtheta)


@njit(cache=True, inline="always")
def _moving(state: np.ndarray, command: np.ndarray, i: int, halted: bool) -> bool:
    """Whether row ``i`` moves or is told to (a halted robot does not)."""
    return not halted and (state[i, 3] != 0.0 or state[i, 4] != 0.0
                           or command[i, 0] != 0.0 or command[i, 1] != 0.0)


@njit(cache=True)
def unicycle_steps(state: np.ndarray, command: np.ndarray, limits: np.ndarray, dt: float,
                   halt: np.ndarray, has_halt: bool
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`frontview.dynamics.unicycle_step`: new states, distances and turns.

    ``limits`` holds max_speed, max_turn_rate, max_accel and max_turn_accel per
    robot, ``(4, M)``; ``halt`` is read only when ``has_halt``.
    """
    m = state.shape[0]
    vmax, wmax, amax, awmax = limits[0], limits[1], limits[2], limits[3]
    subset_min, small = SUBSET_MIN, SMALL
    out = np.empty_like(state)
    distance = np.zeros(m)
    turned = np.zeros(m)
    if m >= subset_min:
        n = 0
        for i in range(m):
            if _moving(state, command, i, has_halt and halt[i]):
                n += 1
        if 4 * n <= 3 * m:  # the numpy code's subset: the others stay exactly as they are
            for i in range(m):
                if _moving(state, command, i, has_halt and halt[i]):
                    _row(state, command, i, vmax[i], wmax[i], amax[i], awmax[i], dt, False,
                         out, distance, turned, n < small)
                else:
                    for c in range(state.shape[1]):
                        out[i, c] = state[i, c]
                    if has_halt and halt[i]:
                        out[i, 3] = 0.0
                        out[i, 4] = 0.0
            return out, distance, turned
    for i in range(m):
        _row(state, command, i, vmax[i], wmax[i], amax[i], awmax[i], dt,
             has_halt and halt[i], out, distance, turned, m < small)
    return out, distance, turned
