"""Dead reckoning with wheel slip: the ``(x_d, y_d)`` guess of eq. (6) and its spread.

Over one step a unicycle moves along a circular arc of length ``ds`` while
turning by ``dtheta``; :func:`body_increments` recovers both exactly from two
poses and :func:`integrate` composes them back, so a noise-free odometer
reproduces the true path to rounding.

The odometer (:class:`OdometryModel`) measures the arc with

* a slip bias: the wheels turn a little more than the body travels (the
  Millibots' tracks skid), unknown to the robot;
* random slip whose variance grows with the distance travelled
  (``slip_sigma**2 * |ds|``), and a heading random walk with distance and with
  turning (``drift_sigma**2 * |ds| + turn_sigma**2 * |dtheta|``);
* optionally a *phantom* travel: in a collision with an unseen obstacle the
  wheels keep turning while the body stays put (the dead-reckoning fault of
  reference [5]).

:class:`DeadReckoning` integrates the measured increments and propagates the
pose covariance with the usual linearisation, so eq. (6) gets ``sigma_x`` and
``sigma_y`` from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix, finite, non_negative
from ..errors import InputShapeError, ParameterError

__all__ = ["DeadReckoning", "OdometryModel", "body_increments", "integrate", "wrap_angle"]


def wrap_angle(angle: Any) -> Any:
    """Wrap radians to ``[-pi, pi)``.

    Examples
    --------
    >>> round(float(wrap_angle(3 * np.pi / 2)), 6)
    -1.570796
    """
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def _sinc_half(dtheta: FloatArray) -> FloatArray:
    """``sin(dtheta/2) / (dtheta/2)``: chord length over arc length for a turn of dtheta."""
    return np.sinc(dtheta / (2.0 * np.pi))


def body_increments(before: Any, after: Any) -> tuple[FloatArray, FloatArray]:
    """Arc length and turn between two poses, assuming a constant-curvature step.

    Parameters
    ----------
    before, after : array_like, shape (M, >=3)
        Poses ``(x, y, theta)``; extra columns are ignored.

    Returns
    -------
    ds : ndarray, shape (M,)
        Signed arc length (negative when driving backwards).
    dtheta : ndarray, shape (M,)
        Turn, wrapped to ``[-pi, pi)``.

    Examples
    --------
    >>> ds, dth = body_increments([[0.0, 0.0, 0.0]], [[1.0, 1.0, np.pi / 2]])
    >>> round(float(ds[0]), 6), round(float(dth[0]), 6)  # a quarter circle of radius 1
    (1.570796, 1.570796)
    """
    a = as_matrix(before, "before", 3, min_width=True)
    b = as_matrix(after, "after", 3, min_width=True)
    if a.shape[0] != b.shape[0]:
        raise InputShapeError(
            f"before and after must have the same rows, got {a.shape} and {b.shape}"
        )
    dth = wrap_angle(b[:, 2] - a[:, 2])
    mid = a[:, 2] + 0.5 * dth
    chord = (b[:, 0] - a[:, 0]) * np.cos(mid) + (b[:, 1] - a[:, 1]) * np.sin(mid)
    return chord / _sinc_half(dth), dth


def integrate(poses: Any, ds: Any, dtheta: Any) -> FloatArray:
    """Advance poses ``(M, 3)`` along arcs of length ``ds`` turning by ``dtheta``.

    Examples
    --------
    >>> integrate([[0.0, 0.0, 0.0]], [np.pi / 2], [np.pi / 2]).round(6)
    array([[1.      , 1.      , 1.570796]])
    """
    p = as_matrix(poses, "poses", 3, min_width=True)[:, :3]
    s = np.asarray(ds, dtype=float)
    th = np.asarray(dtheta, dtype=float)
    mid = p[:, 2] + 0.5 * th
    chord = s * _sinc_half(th)
    return np.stack(
        [p[:, 0] + chord * np.cos(mid), p[:, 1] + chord * np.sin(mid), wrap_angle(p[:, 2] + th)],
        axis=-1,
    )


@dataclass(frozen=True, kw_only=True)
class OdometryModel:
    """Wheel odometry errors (see the module docstring).

    Parameters
    ----------
    slip_bias : float
        Mean fraction by which measured travel exceeds true travel (default 0.02).
    slip_sigma : float
        Random slip, m / sqrt(m): the travel error over ``ds`` has standard
        deviation ``slip_sigma * sqrt(|ds|)`` (default 0.03).
    drift_sigma : float
        Heading random walk with travel, rad / sqrt(m) (default 0.02).
    turn_sigma : float
        Heading random walk with turning, rad / sqrt(rad) (default 0.03).

    Examples
    --------
    >>> OdometryModel(slip_sigma=-1.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: OdometryModel.slip_sigma must be >= 0, got -1.0
    """

    slip_bias: float = 0.02
    slip_sigma: float = 0.03
    drift_sigma: float = 0.02
    turn_sigma: float = 0.03

    def __post_init__(self) -> None:
        for name in ("slip_sigma", "drift_sigma", "turn_sigma"):
            non_negative("OdometryModel", name, getattr(self, name))
        finite("OdometryModel", "slip_bias", self.slip_bias)
        if self.slip_bias <= -1.0:
            raise ParameterError(f"OdometryModel.slip_bias must be > -1, got {self.slip_bias!r}")

    def variance(self, ds: Any, dtheta: Any) -> tuple[FloatArray, FloatArray]:
        """Variances of the measured travel and turn for true increments ``ds, dtheta``."""
        s = np.abs(np.asarray(ds, dtype=float))
        th = np.abs(np.asarray(dtheta, dtype=float))
        return self.slip_sigma**2 * s, self.drift_sigma**2 * s + self.turn_sigma**2 * th

    def sample(
        self, ds: Any, dtheta: Any, rng: np.random.Generator, *, phantom: Any = None
    ) -> tuple[FloatArray, FloatArray]:
        """Measured ``(ds, dtheta)`` for true increments, plus optional phantom travel.

        Always draws two normal arrays of the increments' shape, so runs with
        and without faults share their noise.

        Examples
        --------
        >>> ds, dth = OdometryModel().sample([0.0], [0.0], np.random.default_rng(0))
        >>> float(ds[0]), float(dth[0])  # a robot that did not move measures no motion
        (0.0, 0.0)
        """
        s = np.asarray(ds, dtype=float)
        th = np.asarray(dtheta, dtype=float)
        var_s, var_th = self.variance(s, th)
        noise_s = rng.standard_normal(s.shape)
        noise_th = rng.standard_normal(th.shape)
        meas_s = s * (1.0 + self.slip_bias) + np.sqrt(var_s) * noise_s
        if phantom is not None:
            meas_s = meas_s + np.asarray(phantom, dtype=float)
        return meas_s, th + np.sqrt(var_th) * noise_th


class DeadReckoning:
    """Integrated odometry for M robots with its linearised pose covariance.

    Parameters
    ----------
    poses : array_like, shape (M, >=3)
        Initial pose estimates.
    model : OdometryModel
        Noise model the robot assumes for its own odometer.
    position_sigma : float or array_like (M,), optional
        Initial standard deviation of x and y (default 0).
    heading_sigma : float or array_like (M,), optional
        Initial standard deviation of the heading (default 0).

    Examples
    --------
    >>> dr = DeadReckoning([[0.0, 0.0, 0.0]], OdometryModel())
    >>> dr.step([1.0], [0.0])
    >>> dr.poses.round(6).tolist(), dr.position_sigma.round(4).tolist()
    ([[1.0, 0.0, 0.0]], [[0.03, 0.01]])
    """

    def __init__(
        self,
        poses: Any,
        model: OdometryModel,
        *,
        position_sigma: Any = 0.0,
        heading_sigma: Any = 0.0,
    ) -> None:
        self.model = model
        self.poses = as_matrix(poses, "poses", 3, min_width=True)[:, :3].copy()
        m = self.poses.shape[0]
        self.covariance = np.zeros((m, 3, 3))
        ps = np.broadcast_to(np.asarray(position_sigma, dtype=float), (m,))
        hs = np.broadcast_to(np.asarray(heading_sigma, dtype=float), (m,))
        if np.any(ps < 0) or np.any(hs < 0) or not np.all(np.isfinite(ps + hs)):
            raise ParameterError(
                "DeadReckoning position_sigma and heading_sigma must be finite, >= 0"
            )
        self.covariance[:, 0, 0] = self.covariance[:, 1, 1] = ps**2
        self.covariance[:, 2, 2] = hs**2

    @property
    def position_sigma(self) -> FloatArray:
        """``(sigma_x, sigma_y)`` per robot, shape (M, 2): the prior of eq. (6)."""
        return np.sqrt(np.stack([self.covariance[:, 0, 0], self.covariance[:, 1, 1]], axis=-1))

    def step(self, ds: Any, dtheta: Any) -> None:
        """Integrate measured increments and grow the covariance (first-order)."""
        s = np.asarray(ds, dtype=float)
        th = np.asarray(dtheta, dtype=float)
        var_s, var_th = self.model.variance(s, th)
        mid = self.poses[:, 2] + 0.5 * th
        sinc = _sinc_half(th)
        chord = s * sinc
        c, sn = np.cos(mid), np.sin(mid)
        m = s.shape[0]
        jac_pose = np.broadcast_to(np.eye(3), (m, 3, 3)).copy()
        jac_pose[:, 0, 2] = -chord * sn
        jac_pose[:, 1, 2] = chord * c
        jac_noise = np.zeros((m, 3, 2))
        jac_noise[:, 0, 0], jac_noise[:, 1, 0] = sinc * c, sinc * sn
        jac_noise[:, 0, 1], jac_noise[:, 1, 1] = -0.5 * chord * sn, 0.5 * chord * c
        jac_noise[:, 2, 1] = 1.0
        noise = np.zeros((m, 2, 2))
        noise[:, 0, 0], noise[:, 1, 1] = var_s, var_th
        self.covariance = np.einsum("mij,mjk,mlk->mil", jac_pose, self.covariance, jac_pose)
        self.covariance += np.einsum("mij,mjk,mlk->mil", jac_noise, noise, jac_noise)
        self.poses = integrate(self.poses, s, th)

    def correct(self, positions: Any, position_covariance: Any, mask: Any) -> None:
        """Replace positions (and their 2x2 covariance) by a fix where ``mask`` is True.

        The cross-covariance between position and heading is dropped for those
        robots: a fix from ranges says nothing about the heading.
        """
        sel = np.asarray(mask, dtype=bool)
        pos = np.asarray(positions, dtype=float)
        cov = np.asarray(position_covariance, dtype=float)
        self.poses[sel, :2] = pos[sel]
        self.covariance[sel, :2, :2] = cov[sel]
        self.covariance[sel, :2, 2] = 0.0
        self.covariance[sel, 2, :2] = 0.0
