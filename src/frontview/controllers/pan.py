"""Pointing the pan camera: at the centroid of the targets a robot observes, rate-limited.

The pan angle is the camera's optical axis in the world frame (radians,
counter-clockwise from +x), independent of the body's heading: the paper
assumes a holonomic pointing mechanism (Section IV.A), so the mount compensates
the body's rotation and ``max_pan_rate`` limits the world-frame rate.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..dynamics.unicycle import SUBSET_MIN, modulo

__all__ = ["aim_points", "pan_step"]

_TWO_PI = 2.0 * math.pi


def aim_points(targets: FloatArray, observer: np.ndarray, n_robots: int) -> FloatArray:
    """Centroid of the targets each robot observes; NaN for robots observing none.

    Parameters
    ----------
    targets : ndarray, shape (K, >=2)
        Target positions (extra columns ignored).
    observer : ndarray of int, shape (K,)
        The robot observing each target, -1 for none.
    n_robots : int

    Returns
    -------
    ndarray, shape (n_robots, 2)

    Examples
    --------
    >>> tg = np.array([[0.0, 0.0], [2.0, 0.0], [5.0, 5.0]])
    >>> aim_points(tg, np.array([1, 1, -1]), 2)
    array([[nan, nan],
           [ 1.,  0.]])
    """
    seen = observer >= 0
    idx = observer[seen]
    count = np.bincount(idx, minlength=n_robots).astype(np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        cx = np.bincount(idx, weights=targets[seen, 0], minlength=n_robots) / count
        cy = np.bincount(idx, weights=targets[seen, 1], minlength=n_robots) / count
    out = np.stack([cx, cy], axis=1)
    out[count == 0] = np.nan
    return out


def pan_step(
    pan: FloatArray,
    positions: FloatArray,
    aims: FloatArray,
    max_pan_rate: Any,
    dt: float,
) -> FloatArray:
    """Turn each camera towards its aim point by at most ``max_pan_rate * dt``.

    Parameters
    ----------
    pan : ndarray, shape (M,)
        Current pan angles (world frame), radians.
    positions : ndarray, shape (M, >=2)
        Camera positions.
    aims : ndarray, shape (M, 2)
        Points to look at; a NaN row keeps the pan where it is.
    max_pan_rate : float or ndarray, shape (M,)
        rad/s; ``inf`` turns at once.
    dt : float

    Returns
    -------
    ndarray, shape (M,)
        New pan angles in ``[-pi, pi)``; the shorter way round is taken.

    Examples
    --------
    A camera at the origin looking along +x, aim straight up, 1 rad/s for 0.5 s:

    >>> pan_step(np.array([0.0]), np.zeros((1, 2)), np.array([[0.0, 1.0]]), 1.0, 0.5)
    array([0.5])
    """
    aiming = ~np.isnan(aims[:, 0])
    if pan.shape[0] < SUBSET_MIN:
        return np.where(aiming, _turn(pan, positions, aims, max_pan_rate, dt), pan)
    # a large team: only the cameras with an aim turn, the others keep their pan
    out = np.array(pan, dtype=np.float64)
    rows = np.flatnonzero(aiming)
    if rows.size:
        rate = max_pan_rate if np.ndim(max_pan_rate) == 0 else np.asarray(max_pan_rate)[rows]
        out[rows] = _turn(out[rows], positions[rows], aims[rows], rate, dt)
    return out


def _turn(
    pan: FloatArray, positions: FloatArray, aims: FloatArray, max_pan_rate: Any, dt: float
) -> FloatArray:
    """New pan angles towards ``aims``; a NaN aim turns nothing (but may re-wrap the pan)."""
    desired = np.arctan2(aims[:, 1] - positions[:, 1], aims[:, 0] - positions[:, 0])
    # NaN must not reach np.remainder, which is ~15x slower on NaN
    desired = np.where(np.isnan(desired), pan, desired)
    delta = modulo(desired - pan + math.pi, _TWO_PI) - math.pi
    limit = max_pan_rate * dt
    out: FloatArray = modulo(pan + np.clip(delta, -limit, limit) + math.pi, _TWO_PI) - math.pi
    return out
