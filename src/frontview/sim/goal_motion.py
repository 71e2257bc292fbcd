"""How goals move between planning steps under ``goal_motion: extrapolate`` (pure)."""

from __future__ import annotations

import numpy as np

from .._validate import FloatArray

__all__ = ["goal_velocities"]


def goal_velocities(estimate: FloatArray, last: FloatArray | None, observer: np.ndarray,
                    goals: FloatArray, plan_dt: float) -> FloatArray:
    """Mean velocity of each robot's targets over the last ``dT`` (0 at the first plan).

    The goal motion of ``goal_motion: extrapolate`` (as in the in-process
    simulation): targets that entered or left since the last plan count 0,
    robots without a goal get 0.

    Examples
    --------
    >>> goal_velocities(np.array([[1.0, 0.0, 0.0]]), np.array([[0.5, 0.0, 0.0]]),
    ...                 np.array([0]), np.array([[2.0, 0.0]]), 0.5)
    array([[1., 0.]])
    """
    m = goals.shape[0]
    if last is None or last.shape != estimate.shape:
        return np.zeros((m, 2))
    vel = (estimate[:, :2] - last[:, :2]) / plan_dt
    vel[np.isnan(vel)] = 0.0
    seen = observer >= 0
    idx = observer[seen]
    count = np.maximum(np.bincount(idx, minlength=m), 1)
    out = np.stack([
        np.bincount(idx, weights=vel[seen, 0], minlength=m) / count,
        np.bincount(idx, weights=vel[seen, 1], minlength=m) / count,
    ], axis=1)
    out[np.isnan(goals[:, 0])] = 0.0
    return out
