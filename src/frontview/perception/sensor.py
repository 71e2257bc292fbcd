"""Noisy, unlabelled target detections from the robots of the team (step 1 of IV.B).

A robot sees a target when it is within ``max_range``, inside the field of view
centred on the robot's sensor direction, not occluded (an optional mask from a
world model), and the detector fires (``detection_prob``: dropouts). A
detection is a relative measurement in the robot's frame, as a camera or sonar
gives it:

* position: the target's offset from the robot, rotated into the robot's
  frame, plus isotropic Gaussian noise whose standard deviation grows with the
  range, ``position_sigma + range_sigma_slope * range``;
* facing: seen with probability ``facing_prob`` (a person seen from behind or
  in profile may not show where they face), with noise ``facing_sigma``; NaN
  otherwise.

The robot then places the detection in the world with the pose it *believes*
it has, so localization error enters the target estimates as it would on the
Millibots. Optional clutter adds false detections, uniform over each robot's
sensed sector. Detections carry no target identity and are shuffled: the
estimator has to associate them (:mod:`frontview.perception.association`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix, check_view_limits, non_negative, positive
from ..errors import InputShapeError, ParameterError
from .dead_reckoning import wrap_angle

__all__ = ["Detections", "TargetSensor", "observe_targets"]


@dataclass(frozen=True, kw_only=True)
class TargetSensor:
    """Detection model of the observing robots.

    Parameters
    ----------
    position_sigma : float
        Position noise at zero range, metres (default 0.03).
    range_sigma_slope : float
        Added position noise per metre of range (default 0.01).
    facing_sigma : float
        Facing noise when the facing is seen, radians (default 0.15).
    detection_prob : float
        Probability a visible target is detected, in (0, 1] (default 0.9).
    facing_prob : float
        Probability a detection also gives the facing, in [0, 1] (default 0.7).
    max_range : float or None
        Sensing range, metres (default 4); None is unlimited.
    fov : float or None
        Field of view centred on the sensor direction, radians in (0, 2 pi];
        None (default) sees all around.
    clutter_rate : float
        Mean number of false detections per robot and call (default 0); needs
        a finite ``max_range``.

    Examples
    --------
    >>> TargetSensor(detection_prob=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: TargetSensor.detection_prob must be in (0, 1], got 0.0
    """

    position_sigma: float = 0.03
    range_sigma_slope: float = 0.01
    facing_sigma: float = 0.15
    detection_prob: float = 0.9
    facing_prob: float = 0.7
    max_range: float | None = 4.0
    fov: float | None = None
    clutter_rate: float = 0.0

    def __post_init__(self) -> None:
        positive("TargetSensor", "position_sigma", self.position_sigma)
        non_negative("TargetSensor", "range_sigma_slope", self.range_sigma_slope)
        positive("TargetSensor", "facing_sigma", self.facing_sigma)
        dp = self.detection_prob
        if not isinstance(dp, (int, float)) or isinstance(dp, bool) or not 0.0 < dp <= 1.0:
            raise ParameterError(f"TargetSensor.detection_prob must be in (0, 1], got {dp!r}")
        fp = self.facing_prob
        if not isinstance(fp, (int, float)) or isinstance(fp, bool) or not 0.0 <= fp <= 1.0:
            raise ParameterError(f"TargetSensor.facing_prob must be in [0, 1], got {fp!r}")
        check_view_limits("TargetSensor", max_range=self.max_range, fov=self.fov,
                          clutter_rate=self.clutter_rate)

    def sigma_at(self, distance: Any) -> FloatArray:
        """Position noise standard deviation at ``distance`` metres."""
        return self.position_sigma + self.range_sigma_slope * np.asarray(distance, dtype=float)


@dataclass(frozen=True, repr=False)
class Detections:
    """One call's detections, in the world frame, unlabelled and shuffled.

    Attributes
    ----------
    position : ndarray, shape (N, 2)
    facing : ndarray, shape (N,)
        World-frame facing, radians; NaN where not seen.
    sigma : ndarray, shape (N,)
        Position noise standard deviation the sensor reports.
    sensor : ndarray of int, shape (N,)
        Index of the robot that made each detection.
    source : ndarray of int, shape (N,)
        True target index, -1 for clutter: for evaluation only, an estimator
        must not read it.
    """

    position: FloatArray
    facing: FloatArray
    sigma: FloatArray
    sensor: np.ndarray
    source: np.ndarray

    def __len__(self) -> int:
        return int(self.sensor.size)

    def __repr__(self) -> str:
        return (
            f"Detections(n={len(self)}, with_facing={int(np.isfinite(self.facing).sum())}, "
            f"clutter={int((self.source < 0).sum())})"
        )


def observe_targets(
    robots: Any,
    targets: Any,
    sensor: TargetSensor,
    rng: np.random.Generator,
    *,
    believed: Any = None,
    visible: Any = None,
) -> Detections:
    """Simulate every robot's detections of the K targets.

    Parameters
    ----------
    robots : array_like, shape (M, >=3)
        True ``(x, y, sensor_direction)`` of the observers (for a pan camera
        pass the pan angle in the third column).
    targets : array_like, shape (K, 3)
        True target poses ``(x, y, phi)``.
    sensor : TargetSensor
    rng : numpy.random.Generator
        The number of draws depends only on M, K and the clutter counts, so
        the same seed gives the same detections.
    believed : array_like, shape (M, >=3), optional
        The observers' estimated poses, used to place detections in the world
        (default: the true ones).
    visible : array_like of bool, shape (M, K), optional
        Line of sight (default: all clear).

    Returns
    -------
    Detections

    Examples
    --------
    >>> sensor = TargetSensor(detection_prob=1.0, max_range=3.0)
    >>> det = observe_targets([[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0], [5.0, 0.0, 0.0]], sensor,
    ...                       np.random.default_rng(0))
    >>> len(det), det.source.tolist()  # the target 5 m away is out of range
    (1, [0])
    """
    rob = as_matrix(robots, "robots", 3, min_width=True)[:, :3]
    tgt = as_matrix(targets, "targets", 3)
    bel = rob if believed is None else as_matrix(believed, "believed", 3, min_width=True)[:, :3]
    if bel.shape != rob.shape:
        raise InputShapeError(f"believed must have shape {rob.shape}, got {bel.shape}")
    m, k = rob.shape[0], tgt.shape[0]
    vis = np.ones((m, k), dtype=bool) if visible is None else np.asarray(visible, dtype=bool)
    if vis.shape != (m, k):
        raise InputShapeError(f"visible must have shape ({m}, {k}), got shape {vis.shape}")

    dx = tgt[None, :, 0] - rob[:, None, 0]
    dy = tgt[None, :, 1] - rob[:, None, 1]
    dist = np.hypot(dx, dy)
    bearing = wrap_angle(np.arctan2(dy, dx) - rob[:, None, 2])
    seen = vis.copy()
    if sensor.max_range is not None:
        seen &= dist <= sensor.max_range
    if sensor.fov is not None:
        seen &= np.abs(bearing) <= 0.5 * sensor.fov
    # fixed-shape draws: the same seed gives the same noise whatever is visible
    fires = rng.random((m, k)) < sensor.detection_prob
    shows_facing = rng.random((m, k)) < sensor.facing_prob
    noise = rng.standard_normal((m, k, 3))
    seen &= fires
    sig = sensor.sigma_at(dist)
    # the measurement in the robot's frame: rotate the true offset, add noise
    c, s = np.cos(rob[:, None, 2]), np.sin(rob[:, None, 2])
    bx = c * dx + s * dy + sig * noise[..., 0]
    by = -s * dx + c * dy + sig * noise[..., 1]
    rel_face = tgt[None, :, 2] - rob[:, None, 2] + sensor.facing_sigma * noise[..., 2]
    # ... placed in the world with the pose the robot believes it has
    cb, sb = np.cos(bel[:, None, 2]), np.sin(bel[:, None, 2])
    wx = bel[:, None, 0] + cb * bx - sb * by
    wy = bel[:, None, 1] + sb * bx + cb * by
    wface = np.where(shows_facing, wrap_angle(rel_face + bel[:, None, 2]), np.nan)
    rows, cols = np.nonzero(seen)
    pos = np.stack([wx[rows, cols], wy[rows, cols]], axis=-1)
    face = wface[rows, cols]
    sigma = sig[rows, cols]
    sens = rows
    src = cols
    if sensor.clutter_rate > 0:
        cpos, csens = _clutter(rob, bel, sensor, rng)
        pos = np.concatenate([pos, cpos])
        face = np.concatenate([face, np.full(len(csens), np.nan)])
        sigma = np.concatenate([sigma, sensor.sigma_at(np.hypot(*(cpos - bel[csens, :2]).T))])
        sens = np.concatenate([sens, csens])
        src = np.concatenate([src, np.full(len(csens), -1)])
    order = rng.permutation(len(sens))
    return Detections(
        position=pos[order].reshape(-1, 2), facing=face[order], sigma=sigma[order],
        sensor=sens[order].astype(int), source=src[order].astype(int),
    )


def _clutter(
    rob: FloatArray, bel: FloatArray, sensor: TargetSensor, rng: np.random.Generator
) -> tuple[FloatArray, np.ndarray]:
    """False detections uniform over each robot's sensed sector (believed frame)."""
    if sensor.max_range is None:
        raise ParameterError("clutter needs a finite TargetSensor.max_range")
    counts = rng.poisson(sensor.clutter_rate, rob.shape[0])
    sens = np.repeat(np.arange(rob.shape[0]), counts)
    n = sens.size
    half = math.pi if sensor.fov is None else 0.5 * sensor.fov
    r = sensor.max_range * np.sqrt(rng.random(n))  # uniform over the area
    a = bel[sens, 2] + rng.uniform(-half, half, n)
    return np.stack([bel[sens, 0] + r * np.cos(a), bel[sens, 1] + r * np.sin(a)], axis=-1), sens
