"""A constant-velocity Kalman filter over all K targets at once, and a facing filter.

Why our own filter rather than filterpy
---------------------------------------
filterpy's ``KalmanFilter`` is one Python object per target with ``(n, 1)``
column-vector state, stepped target by target; its batch helpers filter one
track over many time steps, not many tracks over one step. The planner needs
all K targets every ``dT`` with as little per-target Python as possible, and
the filter is a dozen lines of linear algebra, so we keep state as ``(K, 4)``
means and ``(K, 4, 4)`` covariances and step them with ``numpy`` broadcasting
(``einsum`` and closed-form 2x2 inverses). That adds no dependency (filterpy
is not among ours), filterpy's author describes its aim as largely pedagogical
(equations one-to-one with the book), and a test checks our step against a
hand computation.

Model
-----
State ``(x, y, vx, vy)``; white-noise acceleration of spectral density
``accel_sigma**2`` on each axis, so over ``dt``::

    F = [[I, dt I], [0, I]],   Q = accel_sigma^2 [[dt^3/3 I, dt^2/2 I], [dt^2/2 I, dt I]]

Measurements are positions with isotropic noise; the update uses the Joseph
form so covariances stay symmetric positive definite.

The facing ``phi`` is filtered apart from the position, as a random walk
(``facing_rate_sigma**2`` rad^2/s), updated with observed facings and, when
none is seen, with the direction of motion as a pseudo-measurement whose
variance comes from the velocity covariance (the targets of the simulator face
where they walk unless told otherwise).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import FloatArray
from .dead_reckoning import wrap_angle

__all__ = [
    "cv_predict",
    "cv_process_noise",
    "cv_transition",
    "facing_from_velocity",
    "facing_predict",
    "facing_update",
    "position_innovation",
    "position_update",
]


def cv_transition(dt: float) -> FloatArray:
    """State transition ``F`` (4, 4) of the constant-velocity model.

    Examples
    --------
    >>> cv_transition(0.5)[:2]
    array([[1. , 0. , 0.5, 0. ],
           [0. , 1. , 0. , 0.5]])
    """
    f = np.eye(4)
    f[0, 2] = f[1, 3] = dt
    return f


def cv_process_noise(dt: float, accel_sigma: float) -> FloatArray:
    """Process noise ``Q`` (4, 4) of white-noise acceleration over ``dt``.

    Examples
    --------
    >>> cv_process_noise(1.0, 3.0 ** 0.5)[::2, ::2]  # x and vx: 3 [[1/3, 1/2], [1/2, 1]]
    array([[1. , 1.5],
           [1.5, 3. ]])
    """
    q = accel_sigma**2
    block = q * np.array([[dt**3 / 3.0, dt**2 / 2.0], [dt**2 / 2.0, dt]])
    out = np.zeros((4, 4))
    out[np.ix_([0, 2], [0, 2])] = block
    out[np.ix_([1, 3], [1, 3])] = block
    return out


def cv_predict(
    mean: FloatArray, cov: FloatArray, dt: float, accel_sigma: float
) -> tuple[FloatArray, FloatArray]:
    """Predict means ``(K, 4)`` and covariances ``(K, 4, 4)`` forward by ``dt`` seconds."""
    f = cv_transition(dt)
    new_mean = mean @ f.T
    new_cov = np.einsum("ij,kjl,ml->kim", f, cov, f) + cv_process_noise(dt, accel_sigma)
    return new_mean, new_cov


def _as_r(r_var: Any, k: int) -> FloatArray:
    """Measurement covariances ``(K, 2, 2)``: from isotropic variances (K,) or a scalar."""
    r = np.asarray(r_var, dtype=float)
    if r.ndim == 3:
        return np.broadcast_to(r, (k, 2, 2))
    return np.broadcast_to(r, (k,)).reshape(-1, 1, 1) * np.eye(2)


def position_innovation(
    mean: FloatArray, cov: FloatArray, z: Any, r_var: Any
) -> tuple[FloatArray, FloatArray]:
    """Innovation ``z - H x`` (K, 2) and its covariance ``H P H^T + R`` (K, 2, 2).

    ``r_var`` is the isotropic measurement variance per track, shape (K,) or
    scalar, or full measurement covariances (K, 2, 2).
    """
    nu = np.asarray(z, dtype=float) - mean[:, :2]
    s = cov[:, :2, :2] + _as_r(r_var, mean.shape[0])
    return nu, s


def _inv2(s: FloatArray) -> FloatArray:
    """Closed-form inverse of a stack of 2x2 matrices."""
    a, b, c, d = s[..., 0, 0], s[..., 0, 1], s[..., 1, 0], s[..., 1, 1]
    det = a * d - b * c
    return np.stack([d, -b, -c, a], axis=-1).reshape(s.shape) / det[..., None, None]


def position_update(
    mean: FloatArray, cov: FloatArray, z: Any, r_var: Any, mask: Any = None
) -> tuple[FloatArray, FloatArray]:
    """Kalman update with position measurements, where ``mask`` (K,) is True.

    Parameters
    ----------
    mean : ndarray, shape (K, 4)
    cov : ndarray, shape (K, 4, 4)
    z : array_like, shape (K, 2)
        Measured positions (ignored where ``mask`` is False; may be NaN there).
    r_var : float or array_like, shape (K,) or (K, 2, 2)
        Isotropic measurement variance, or full measurement covariances.
    mask : array_like of bool, shape (K,), optional
        Which tracks have a measurement (default all).

    Returns
    -------
    mean, cov
        Updated copies.

    Examples
    --------
    One step by hand (the test suite repeats it): x0 = (0, 0, 1, 0), P0 = I,
    dt = 1, accel_sigma^2 = 3, z = (2, 0), R = 1. Prediction: x = 1, P_xx = 3,
    P_xv = 2.5, P_vv = 4; gain (3/4, 2.5/4); so x = 1.75, vx = 1.625.

    >>> m, P = cv_predict(np.array([[0.0, 0.0, 1.0, 0.0]]), np.eye(4)[None], 1.0, 3.0 ** 0.5)
    >>> m, P = position_update(m, P, [[2.0, 0.0]], 1.0)
    >>> m.round(4).tolist()
    [[1.75, 0.0, 1.625, 0.0]]
    """
    k = mean.shape[0]
    sel = np.ones(k, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    z_arr = np.where(sel[:, None], np.asarray(z, dtype=float), mean[:, :2])
    raw = np.asarray(r_var, dtype=float)
    if raw.ndim == 3:  # full covariances: an identity where there is no measurement
        r_full = np.where(sel[:, None, None], np.broadcast_to(raw, (k, 2, 2)), np.eye(2))
        nu, s = position_innovation(mean, cov, z_arr, r_full)
    else:
        r = np.where(sel, np.broadcast_to(raw, (k,)), 1.0)
        nu, s = position_innovation(mean, cov, z_arr, r)
    gain = cov[:, :, :2] @ _inv2(s)  # (K, 4, 2)
    new_mean = mean + np.einsum("kij,kj->ki", gain, nu)
    # Joseph form: (I - K H) P (I - K H)^T + K R K^T
    ikh = np.broadcast_to(np.eye(4), (k, 4, 4)).copy()
    ikh[:, :, :2] -= gain
    new_cov = ikh @ cov @ np.swapaxes(ikh, 1, 2)
    if raw.ndim == 3:
        new_cov += gain @ r_full @ np.swapaxes(gain, 1, 2)
    else:
        new_cov += r[:, None, None] * (gain @ np.swapaxes(gain, 1, 2))
    new_cov = 0.5 * (new_cov + np.swapaxes(new_cov, 1, 2))
    return (
        np.where(sel[:, None], new_mean, mean),
        np.where(sel[:, None, None], new_cov, cov),
    )


def facing_predict(phi: FloatArray, var: FloatArray, dt: float, rate_sigma: float) -> tuple[
    FloatArray, FloatArray
]:
    """Random-walk prediction of the facing: the mean stays, the variance grows."""
    return phi.copy(), var + rate_sigma**2 * dt


def facing_update(
    phi: FloatArray, var: FloatArray, z: Any, z_var: Any, mask: Any = None
) -> tuple[FloatArray, FloatArray]:
    """Scalar Kalman update of facings on the circle (wrapped innovation).

    Examples
    --------
    >>> phi, var = facing_update(np.array([3.0]), np.array([1.0]), [-3.0], [1.0])
    >>> round(float(phi[0]), 4), float(var[0])  # halfway across +-pi, not through 0
    (-3.1416, 0.5)
    """
    z_arr = np.asarray(z, dtype=float)
    zv = np.broadcast_to(np.asarray(z_var, dtype=float), phi.shape)
    sel = np.isfinite(z_arr) if mask is None else np.asarray(mask, dtype=bool) & np.isfinite(z_arr)
    gain = var / np.where(sel, var + zv, 1.0)
    innov = wrap_angle(np.where(sel, z_arr, phi) - phi)
    new_phi = wrap_angle(phi + gain * innov)
    new_var = (1.0 - gain) * var
    return np.where(sel, new_phi, phi), np.where(sel, new_var, var)


def facing_from_velocity(mean: FloatArray, cov: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Direction of motion and its variance ``u_perp^T P_vv u_perp / |v|^2`` per track.

    Returns
    -------
    heading : ndarray, shape (K,)
    variance : ndarray, shape (K,)
        ``inf`` where the speed is 0.
    """
    vx, vy = mean[:, 2], mean[:, 3]
    speed2 = vx * vx + vy * vy
    heading = np.arctan2(vy, vx)
    px, py = -np.sin(heading), np.cos(heading)
    pvv = cov[:, 2:, 2:]
    lateral = px * px * pvv[:, 0, 0] + 2 * px * py * pvv[:, 0, 1] + py * py * pvv[:, 1, 1]
    with np.errstate(divide="ignore"):
        var = np.where(speed2 > 0, lateral / np.where(speed2 > 0, speed2, 1.0), np.inf)
    return heading, var
