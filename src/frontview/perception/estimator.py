"""Step 1 of the paper's algorithm: the team's estimate of every target's pose.

:class:`TargetEstimator` is the object the simulator plugs in. Each call of
:meth:`TargetEstimator.estimate` is one planning step:

1. predict every track to time ``t`` (constant velocity, :mod:`.kalman`);
2. simulate the observing robots' detections of the true targets
   (:func:`.sensor.observe_targets`: noise, dropouts, range and field of view,
   placed in the world with the robots' believed poses);
3. associate the unlabelled detections to tracks (:func:`.association.associate`);
4. fuse each track's detections (several robots may see one target) and
   update: with independent isotropic noise, one update with the
   inverse-variance weighted mean and variance ``1 / sum(1 / sigma_i^2)`` equals
   the sequential updates, and is one vectorised call;
5. update the facing with the facings seen, else with the direction of motion;
6. return the poses, predicted ``lead_time`` seconds ahead if asked: the robots
   need time to reach their goals, so the planner may place them for where the
   targets will be.

Track k is born from target k at the first call (a noisy look at each target,
as an operator tagging targets would give); after that identity is kept only by
association, so row k of the estimate is the track that started on target k and
estimation errors can be measured row by row. The number of targets is fixed
between :meth:`~TargetEstimator.reset` calls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix, non_negative, positive
from ..errors import InputShapeError, ParameterError, ParameterTypeError
from .association import associate, default_gate
from .base import TargetEstimatorBase, register_target_estimator
from .dead_reckoning import wrap_angle
from .kalman import (
    cv_predict,
    facing_from_velocity,
    facing_predict,
    facing_update,
    position_update,
)
from .sensor import Detections, TargetSensor, observe_targets

__all__ = ["EstimateStep", "PerfectTargets", "TargetEstimator", "TrackerParams"]


@dataclass(frozen=True, kw_only=True)
class TrackerParams:
    """Filter settings of :class:`TargetEstimator`.

    Parameters
    ----------
    accel_sigma : float
        White-noise acceleration, m/s^2 per sqrt(Hz) (default 0.5): how hard
        targets may manoeuvre.
    facing_rate_sigma : float
        Facing random walk, rad per sqrt(s) (default 0.5).
    init_position_sigma : float
        Position error of a new track, metres (default 0.03: one detection).
    init_speed_sigma : float
        Speed uncertainty of a new track (it starts at rest), m/s (default 0.5).
    init_facing_sigma : float
        Facing error of a new track, radians (default 0.3).
    gate_probability : float
        Share of true detections the association gate keeps (default 0.999).
    min_speed : float
        Below this estimated speed, m/s, the direction of motion says nothing
        about the facing (default 0.05).
    facing_motion_sigma : float
        How far, radians, a walking target may face from its direction of motion
        (default 0.2).
    lead_time : float
        Seconds ahead the returned poses are predicted (default 0).

    Examples
    --------
    >>> TrackerParams(lead_time=-1.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: TrackerParams.lead_time must be >= 0, got -1.0
    """

    accel_sigma: float = 0.5
    facing_rate_sigma: float = 0.5
    init_position_sigma: float = 0.03
    init_speed_sigma: float = 0.5
    init_facing_sigma: float = 0.3
    gate_probability: float = 0.999
    min_speed: float = 0.05
    facing_motion_sigma: float = 0.2
    lead_time: float = 0.0

    def __post_init__(self) -> None:
        for name in (
            "accel_sigma", "facing_rate_sigma", "init_position_sigma", "init_speed_sigma",
            "init_facing_sigma", "facing_motion_sigma",
        ):
            positive("TrackerParams", name, getattr(self, name))
        gp = self.gate_probability
        if not isinstance(gp, float) or not 0.0 < gp < 1.0:
            raise ParameterError(f"TrackerParams.gate_probability must be in (0, 1), got {gp!r}")
        non_negative("TrackerParams", "min_speed", self.min_speed)
        non_negative("TrackerParams", "lead_time", self.lead_time)


@dataclass(frozen=True, repr=False)
class EstimateStep:
    """Diagnostics of one :meth:`TargetEstimator.estimate` call.

    Attributes
    ----------
    time : float
    detections : Detections
    track : ndarray of int, shape (N,)
        Track each detection went to (-1: unassigned).
    updated : ndarray of bool, shape (K,)
        Tracks that received at least one detection.
    facing_seen : ndarray of bool, shape (K,)
        Tracks whose facing was observed.
    position_sigma : ndarray, shape (K,)
        RMS of the position standard deviations after the update.
    """

    time: float
    detections: Detections
    track: np.ndarray
    updated: np.ndarray
    facing_seen: np.ndarray
    position_sigma: FloatArray

    def __repr__(self) -> str:
        return (
            f"EstimateStep(t={self.time:.4g}, detections={len(self.detections)}, "
            f"updated={int(self.updated.sum())}/{self.updated.size})"
        )


@register_target_estimator("kalman")
class TargetEstimator(TargetEstimatorBase):
    """Constant-velocity Kalman tracking of K targets from the team's detections.

    Parameters
    ----------
    sensor : TargetSensor, optional
        The detection model (default ``TargetSensor()``).
    tracker : TrackerParams, optional
        Filter settings (default ``TrackerParams()``).
    observers : array_like, shape (M, >=3), optional
        Poses of observing robots that stay put (for example the rest of the
        team R_T); :meth:`observe_from` replaces them, for moving observers.
        Without observers nothing is seen and the tracks only predict.

    Examples
    --------
    A target walking along x at 0.5 m/s, watched by one robot:

    >>> est = TargetEstimator(TargetSensor(detection_prob=1.0))
    >>> est.observe_from([[0.0, -1.0, np.pi / 2]])
    >>> rng = np.random.default_rng(0)
    >>> for step in range(30):
    ...     t = 0.2 * step
    ...     out = est.estimate(t, [[-1.0 + 0.5 * t, 0.0, 0.0]], rng)
    >>> bool(abs(out[0, 0] - (-1.0 + 0.5 * t)) < 0.05), bool(abs(est.mean[0, 2] - 0.5) < 0.1)
    (True, True)
    """

    def __init__(
        self,
        sensor: TargetSensor | None = None,
        tracker: TrackerParams | None = None,
        *,
        observers: Any = None,
    ) -> None:
        self.sensor = TargetSensor() if sensor is None else sensor
        self.tracker = TrackerParams() if tracker is None else tracker
        if not isinstance(self.sensor, TargetSensor):
            raise ParameterTypeError(f"sensor must be a TargetSensor, got {self.sensor!r}")
        if not isinstance(self.tracker, TrackerParams):
            raise ParameterTypeError(f"tracker must be TrackerParams, got {self.tracker!r}")
        self._gate = default_gate(self.tracker.gate_probability)
        self._robots: FloatArray | None = None
        self._believed: FloatArray | None = None
        self._visible: np.ndarray | None = None
        self._pose_var = np.empty(0)
        if observers is not None:
            self.observe_from(observers)
        self.reset()

    def reset(self) -> None:
        """Forget all tracks (the next call starts new ones)."""
        self.mean = np.empty((0, 4))
        self.covariance = np.empty((0, 4, 4))
        self.facing = np.empty(0)
        self.facing_var = np.empty(0)
        self._time = -math.inf
        self.last: EstimateStep | None = None

    def observe_from(
        self, robots: Any, *, believed: Any = None, visible: Any = None, pose_sigma: Any = None
    ) -> None:
        """Set the observing robots for the next :meth:`estimate` (see the base class)."""
        rob = as_matrix(robots, "robots", 3, min_width=True)[:, :3].copy()
        if pose_sigma is None:
            self._pose_var = np.zeros(rob.shape[0])
        else:
            ps = np.asarray(pose_sigma, dtype=float)
            try:
                ps = np.broadcast_to(ps, (rob.shape[0],)).copy()
            except ValueError as exc:
                raise InputShapeError(
                    f"pose_sigma must be a float or shape ({rob.shape[0]},), got shape {ps.shape}"
                ) from exc
            if not np.all(np.isfinite(ps)) or np.any(ps < 0):
                raise ParameterError(f"pose_sigma must be finite and >= 0, got {pose_sigma!r}")
            self._pose_var = ps**2
        bel = None if believed is None else as_matrix(
            believed, "believed", 3, min_width=True)[:, :3].copy()
        if bel is not None and bel.shape != rob.shape:
            raise InputShapeError(f"believed must have shape {rob.shape}, got {bel.shape}")
        self._robots, self._believed = rob, bel
        self._visible = None if visible is None else np.asarray(visible, dtype=bool).copy()

    @property
    def n_tracks(self) -> int:
        """Number of tracks (K), 0 before the first call."""
        return int(self.mean.shape[0])

    def estimate(self, t: float, true_targets: Any, rng: np.random.Generator) -> FloatArray:
        """Observe the true targets through the sensor model, filter, return ``(K, 3)`` poses.

        Parameters
        ----------
        t : float
            Time, seconds, non-decreasing between calls.
        true_targets : array_like, shape (K, 3)
            True poses; only seen through the sensor (and at track birth).
        rng : numpy.random.Generator

        Returns
        -------
        ndarray, shape (K, 3)
            Estimated ``(x, y, phi)``, predicted ``lead_time`` ahead.
        """
        tgt = as_matrix(true_targets, "true_targets", 3)
        if not math.isfinite(t):
            raise ParameterError(f"t must be finite, got {t!r}")
        if t < self._time:
            raise ParameterError(f"t must not decrease: got {t!r} after {self._time!r}")
        tp = self.tracker
        if self.n_tracks == 0:
            self._birth(tgt, rng)
        elif tgt.shape[0] != self.n_tracks:
            raise InputShapeError(
                f"TargetEstimator tracks {self.n_tracks} targets, got {tgt.shape[0]}: "
                f"call reset() when the set of targets changes"
            )
        else:
            dt = t - self._time
            self.mean, self.covariance = cv_predict(self.mean, self.covariance, dt, tp.accel_sigma)
            self.facing, self.facing_var = facing_predict(
                self.facing, self.facing_var, dt, tp.facing_rate_sigma
            )
        self._time = t
        det = self._observe(tgt, rng)
        self._update(t, det)
        return self.predict(tp.lead_time)

    def predict(self, horizon: float = 0.0) -> FloatArray:
        """Current estimates moved ``horizon`` seconds ahead at constant velocity, ``(K, 3)``."""
        non_negative("TargetEstimator.predict", "horizon", horizon)
        pos = self.mean[:, :2] + horizon * self.mean[:, 2:]
        return np.concatenate([pos, self.facing[:, None]], axis=1)

    def _birth(self, tgt: FloatArray, rng: np.random.Generator) -> None:
        tp = self.tracker
        k = tgt.shape[0]
        noise = rng.standard_normal((k, 3))
        self.mean = np.zeros((k, 4))
        self.mean[:, :2] = tgt[:, :2] + tp.init_position_sigma * noise[:, :2]
        self.covariance = np.zeros((k, 4, 4))
        self.covariance[:, 0, 0] = self.covariance[:, 1, 1] = tp.init_position_sigma**2
        self.covariance[:, 2, 2] = self.covariance[:, 3, 3] = tp.init_speed_sigma**2
        self.facing = wrap_angle(tgt[:, 2] + tp.init_facing_sigma * noise[:, 2])
        self.facing_var = np.full(k, tp.init_facing_sigma**2)

    def _observe(self, tgt: FloatArray, rng: np.random.Generator) -> Detections:
        if self._robots is None:
            empty = np.empty(0)
            return Detections(np.empty((0, 2)), empty, empty, empty.astype(int), empty.astype(int))
        return observe_targets(
            self._robots, tgt, self.sensor, rng, believed=self._believed, visible=self._visible
        )

    def _update(self, t: float, det: Detections) -> None:
        tp = self.tracker
        k = self.n_tracks
        # the observer's own position error adds to each of its detections
        var = det.sigma**2 + (self._pose_var[det.sensor] if len(det) else 0.0)
        assoc = associate(
            self.mean[:, :2], self.covariance[:, :2, :2], det.position, var,
            det.sensor, gate=self._gate,
        )
        hit = assoc.track >= 0
        trk = assoc.track[hit]
        # inverse-variance fusion of all detections of a track
        w = 1.0 / var[hit]
        wsum = np.bincount(trk, weights=w, minlength=k)
        zx = np.bincount(trk, weights=w * det.position[hit, 0], minlength=k)
        zy = np.bincount(trk, weights=w * det.position[hit, 1], minlength=k)
        updated = wsum > 0
        safe = np.where(updated, wsum, 1.0)
        z = np.stack([zx / safe, zy / safe], axis=-1)
        self.mean, self.covariance = position_update(
            self.mean, self.covariance, z, 1.0 / safe, updated
        )
        # facings seen: fuse their innovations about the predicted facing
        face = det.facing[hit]
        seen = np.isfinite(face)
        wf = np.full(seen.sum(), 1.0 / self.sensor.facing_sigma**2)
        innov = wrap_angle(face[seen] - self.facing[trk[seen]])
        fsum = np.bincount(trk[seen], weights=wf, minlength=k)
        fin = np.bincount(trk[seen], weights=wf * innov, minlength=k)
        facing_seen = fsum > 0
        fsafe = np.where(facing_seen, fsum, 1.0)
        self.facing, self.facing_var = facing_update(
            self.facing, self.facing_var, self.facing + fin / fsafe, 1.0 / fsafe, facing_seen
        )
        # otherwise a walking target faces roughly where it goes
        heading, hvar = facing_from_velocity(self.mean, self.covariance)
        speed = np.hypot(self.mean[:, 2], self.mean[:, 3])
        moving = ~facing_seen & (speed > tp.min_speed)
        self.facing, self.facing_var = facing_update(
            self.facing, self.facing_var, heading,
            np.where(moving, hvar, 1.0) + tp.facing_motion_sigma**2, moving,
        )
        psig = np.sqrt(0.5 * (self.covariance[:, 0, 0] + self.covariance[:, 1, 1]))
        self.last = EstimateStep(
            time=float(t), detections=det, track=assoc.track, updated=updated,
            facing_seen=facing_seen, position_sigma=psig,
        )


@register_target_estimator("perfect")
class PerfectTargets(TargetEstimatorBase):
    """The true target poses: the paper's simulations assume perfect knowledge.

    Examples
    --------
    >>> PerfectTargets().estimate(0.0, [[1.0, 2.0, 0.5]], np.random.default_rng(0))
    array([[1. , 2. , 0.5]])
    """

    def reset(self) -> None:
        """Nothing to forget."""

    def estimate(self, t: float, true_targets: Any, rng: np.random.Generator) -> FloatArray:
        """Return a copy of the truth."""
        return as_matrix(true_targets, "true_targets", 3).copy()
