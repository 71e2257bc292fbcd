"""The robot localizer the simulator plugs in: true poses in, estimated poses out.

Every call of :meth:`RobotLocalizer.update` stands for one simulator step:

1. **Dead reckoning.** The odometer measures the arc each robot really drove
   (from its previous and current true pose) with slip noise and, when the
   seeded :class:`~frontview.perception.faults.FaultGenerator` says a robot
   collided, phantom travel; :class:`~frontview.perception.dead_reckoning.DeadReckoning`
   integrates it.
2. **A fix, once per ping cycle.** When the team leader's schedule
   (:func:`~frontview.perception.ranging.ping_schedule`) completes a cycle, every
   robot has a burst-mean range to each beacon (with multipath from the
   generator) and eq. (6) is solved from the dead-reckoning guess, through the
   residual tests of :func:`~frontview.perception.faults.fault_tolerant_position`
   unless fault detection is off, with the odometer's travel since the position
   was last checked against the beacons (phantom travel is looked for along it,
   and it bounds how far a faulty dead reckoning may have gone). The fix
   replaces the dead-reckoning position.
   Ranges are taken at the poses of the fix instant: at Millibot speeds a robot
   moves a few centimetres during a cycle, which this model ignores.
3. **Heading.** Eq. (6) fixes position only, so the heading would drift with the
   odometer. Once a robot has driven ``heading_baseline`` metres since its last
   heading correction, the angle between its fix-to-fix displacement and the
   dead-reckoned displacement over the same stretch is the heading error (a
   heading error rotates the whole dead-reckoned path); ``heading_gain`` of it
   is removed. This is our addition; the paper does not say how the heading is
   kept.

Beacon robots are stationary at known positions given at construction (the
Millibots move beacons between cycles; a caller can pass new positions with
:meth:`RobotLocalizer.set_beacons`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray, as_matrix, non_negative, positive
from ..errors import ParameterError, ParameterTypeError
from ..sensors.measurements import PoseReadings
from .base import LocalizerBase, register_localizer
from .dead_reckoning import DeadReckoning, OdometryModel, wrap_angle
from .faults import (
    DetectionRates,
    FaultDetector,
    FaultGenerator,
    detection_rates,
    fault_tolerant_position,
)
from .localization import Start, maximum_likelihood_position
from .ranging import RangeMeasurements, RangingModel

__all__ = ["FixReport", "LocalizerParams", "PerfectLocalizer", "RobotLocalizer"]

_MIN_PRIOR_SIGMA = 1e-4  # metres: keeps eq. (6)'s prior finite right after an exact start


@dataclass(frozen=True, kw_only=True)
class LocalizerParams:
    """Settings of :class:`RobotLocalizer`.

    Parameters
    ----------
    ranging : RangingModel
        The ultrasonic ranging system.
    odometry : OdometryModel
        The odometer, used both to simulate it and (its noise levels) as the
        localizer's own model; the slip bias stays unknown to the localizer.
    faults : FaultGenerator
        Faults injected into the simulated world (default: none).
    detector : FaultDetector or None
        Residual tests (default ``FaultDetector()``); None solves plain eq. (6)
        with every range.
    start : {"multistart", "dead-reckoning"}
        Seeds of the plain eq. (6) solve (``detector=None``).
    fix_interval : float or None
        Seconds between fixes; None (default) is one ping cycle of the schedule.
    initial_sigma : float
        Standard deviation of the initial position error, metres (default 0.01).
    initial_heading_sigma : float
        Standard deviation of the initial heading error, radians (default 0.02).
    heading_baseline : float
        Travel between heading corrections, metres (default 0.3).
    heading_gain : float
        Share of the measured heading error removed, in [0, 1] (default 0.5).

    Examples
    --------
    >>> LocalizerParams(heading_gain=2.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: LocalizerParams.heading_gain must be in [0, 1], got 2.0
    """

    ranging: RangingModel = field(default_factory=RangingModel)
    odometry: OdometryModel = field(default_factory=OdometryModel)
    faults: FaultGenerator = field(default_factory=FaultGenerator)
    detector: FaultDetector | None = field(default_factory=FaultDetector)
    start: Start = "multistart"
    fix_interval: float | None = None
    initial_sigma: float = 0.01
    initial_heading_sigma: float = 0.02
    heading_baseline: float = 0.3
    heading_gain: float = 0.5

    def __post_init__(self) -> None:
        for name, kind in (
            ("ranging", RangingModel), ("odometry", OdometryModel), ("faults", FaultGenerator)
        ):
            if not isinstance(getattr(self, name), kind):
                raise ParameterTypeError(f"LocalizerParams.{name} must be a {kind.__name__}, "
                                f"got {getattr(self, name)!r}")
        if self.detector is not None and not isinstance(self.detector, FaultDetector):
            raise ParameterTypeError(f"LocalizerParams.detector must be a FaultDetector or None, "
                            f"got {self.detector!r}")
        if self.start not in ("multistart", "dead-reckoning"):
            raise ParameterError(f"LocalizerParams.start must be 'multistart' or 'dead-reckoning', "
                             f"got {self.start!r}")
        if self.fix_interval is not None:
            positive("LocalizerParams", "fix_interval", self.fix_interval)
        non_negative("LocalizerParams", "initial_sigma", self.initial_sigma)
        non_negative("LocalizerParams", "initial_heading_sigma", self.initial_heading_sigma)
        positive("LocalizerParams", "heading_baseline", self.heading_baseline)
        g = self.heading_gain
        if not isinstance(g, (int, float)) or isinstance(g, bool) or not 0.0 <= g <= 1.0:
            raise ParameterError(f"LocalizerParams.heading_gain must be in [0, 1], got {g!r}")


@dataclass(frozen=True, repr=False)
class FixReport:
    """What happened at one fix (diagnostics; the truth fields are for evaluation only).

    Attributes
    ----------
    time : float
    prior : ndarray, shape (M, 2)
        Dead-reckoning guess before the fix.
    position : ndarray, shape (M, 2)
        Estimate after the fix.
    true_position : ndarray, shape (M, 2)
    ranges : RangeMeasurements
    flagged_range : ndarray of bool, shape (M, B)
        Ranges isolated as faulty (all False without a detector).
    flagged_dead_reckoning : ndarray of bool, shape (M,)
    injected_multipath : ndarray of bool, shape (M, B)
        Heard ranges that carried multipath.
    injected_collision : ndarray of bool, shape (M,)
        Robots whose odometer got phantom travel since the previous fix.
    """

    time: float
    prior: FloatArray
    position: FloatArray
    true_position: FloatArray
    ranges: RangeMeasurements
    flagged_range: np.ndarray
    flagged_dead_reckoning: np.ndarray
    injected_multipath: np.ndarray
    injected_collision: np.ndarray

    @property
    def range_rates(self) -> DetectionRates:
        """Flagged against injected multipath, over the ranges heard."""
        return detection_rates(
            self.flagged_range, self.injected_multipath, mask=self.ranges.valid
        )

    @property
    def dead_reckoning_rates(self) -> DetectionRates:
        """Flagged against injected collisions, over the robots."""
        return detection_rates(self.flagged_dead_reckoning, self.injected_collision)

    def __repr__(self) -> str:
        err = np.hypot(*(self.position - self.true_position).T)
        return (
            f"FixReport(t={self.time:.4g}, M={len(err)}, rms_error={math.sqrt(np.mean(err**2)):.4g}"
            f", flagged_ranges={int(self.flagged_range.sum())}"
            f", flagged_dead_reckoning={int(self.flagged_dead_reckoning.sum())})"
        )


@register_localizer("beacon")
class RobotLocalizer(LocalizerBase):
    """Dead reckoning plus beacon fixes (eq. 6) with fault detection, for M robots.

    Parameters
    ----------
    beacons : array_like, shape (B, 2)
        Positions of the stationary beacon robots.
    params : LocalizerParams, optional

    Examples
    --------
    >>> loc = RobotLocalizer([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    >>> rng = np.random.default_rng(0)
    >>> poses = np.array([[1.0, 1.0, 0.0], [2.0, 3.0, 1.0]])
    >>> for step in range(20):  # drive straight at 0.1 m/s, dt = 0.1 s
    ...     poses[:, :2] += 0.01 * np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])], -1)
    ...     est = loc.update(0.1 * step, poses, rng)
    >>> bool(np.all(np.hypot(*(est[:, :2] - poses[:, :2]).T) < 0.03))
    True
    """

    consumes: ClassVar[type] = PoseReadings

    def __init__(self, beacons: Any, params: LocalizerParams | None = None) -> None:
        self.params = LocalizerParams() if params is None else params
        if not isinstance(self.params, LocalizerParams):
            raise ParameterTypeError(f"params must be LocalizerParams, got {self.params!r}")
        self.sensor = self.default_sensor(beacons)
        self.reset()

    def default_sensor(self, beacons: Any = None) -> Any:
        """The :class:`~frontview.sensors.BeaconSensor` these params describe.

        :meth:`update` measures with it; the simulator builds one per run.
        """
        from ..sensors.beacon import BeaconSensor  # sensors import perception's models

        p = self.params
        return BeaconSensor(
            self.beacons if beacons is None else beacons, ranging=p.ranging,
            odometry=p.odometry, faults=p.faults, fix_interval=p.fix_interval,
            initial_sigma=p.initial_sigma, initial_heading_sigma=p.initial_heading_sigma,
        )

    @property
    def beacons(self) -> FloatArray:
        """Beacon positions ``(B, 2)``."""
        return self.sensor.beacons

    @property
    def schedule(self) -> Any:
        """The ping schedule of the beacon sensor."""
        return self.sensor.schedule

    @property
    def fix_interval(self) -> float:
        """Seconds between fixes."""
        return float(self.sensor.fix_interval)

    def set_beacons(self, beacons: Any) -> None:
        """Replace the beacon positions ``(B, 2)`` used from the next fix on."""
        self.sensor.set_beacons(beacons)

    def reset(self) -> None:
        """Forget all state; the next :meth:`update` starts afresh."""
        self.sensor.reset()
        self._dr: DeadReckoning | None = None
        self._time = -math.inf
        self._anchor = np.empty((0, 2))
        self._dr_travel = np.empty((0, 2))
        self._fix_travel = np.empty((0, 2))
        self._phantom = np.empty(0)
        self.last_fix: FixReport | None = None
        self.n_fixes = 0
        self.range_rates = DetectionRates(0, 0, 0, 0)
        self.dead_reckoning_rates = DetectionRates(0, 0, 0, 0)

    def update(self, t: float, true_poses: Any, rng: np.random.Generator) -> FloatArray:
        """Measure with :attr:`sensor` and :meth:`localize`: true poses in, estimates out.

        A convenience for experiments outside the simulator (which measures
        with its own sensor stage and calls :meth:`localize`).

        Parameters
        ----------
        t : float
            Simulation time, seconds, non-decreasing between calls.
        true_poses : array_like, shape (M, >=3)
            True ``(x, y, heading)`` (extra columns such as pan are ignored).
        rng : numpy.random.Generator

        Returns
        -------
        ndarray, shape (M, 3)
            Estimated ``(x, y, heading)``.
        """
        return self.localize(self.sensor.measure(t, true_poses, rng))

    @property
    def covariance(self) -> FloatArray:
        """Pose covariance ``(M, 3, 3)`` of the current estimates (dead reckoning + fixes)."""
        return self._reckoner().covariance.copy()

    def localize(self, readings: PoseReadings) -> FloatArray:
        """Advance with one step's :class:`~frontview.sensors.PoseReadings`; estimated poses.

        Odometry is integrated, and a fix (eq. 6, through the residual tests
        unless ``detector`` is None) is made whenever the readings carry ranges.
        """
        if not isinstance(readings, PoseReadings):
            raise ParameterTypeError(f"readings must be PoseReadings, got {readings!r}")
        t = readings.time
        if t < self._time:
            raise ParameterError(f"t must not decrease: got {t!r} after {self._time!r}")
        if self._dr is None or readings.start is not None:
            if readings.start is None:
                raise ParameterError("the first readings must carry the start poses")
            self._start(np.asarray(readings.start, dtype=np.float64))
        elif readings.odometry is not None:
            meas_s, meas_th = readings.odometry
            before = self._dr.poses[:, :2].copy()
            self._dr.step(meas_s, meas_th)
            moved = self._dr.poses[:, :2] - before
            self._dr_travel += moved
            self._fix_travel += moved
            if readings.injected_collision is not None:  # diagnostics only
                self._phantom += readings.injected_collision
        self._time = t
        if readings.ranges is not None:
            self._fix(t, readings)
        return self._reckoner().poses.copy()

    def _reckoner(self) -> DeadReckoning:
        if self._dr is None:
            raise RuntimeError("RobotLocalizer has no state yet: call update() first")
        return self._dr

    def _start(self, start: FloatArray) -> None:
        p = self.params
        m = start.shape[0]
        self._dr = DeadReckoning(
            start, p.odometry, position_sigma=max(p.initial_sigma, _MIN_PRIOR_SIGMA),
            heading_sigma=p.initial_heading_sigma,
        )
        self._anchor = start[:, :2].copy()
        self._dr_travel = np.zeros((m, 2))
        self._fix_travel = np.zeros((m, 2))
        self._phantom = np.zeros(m)

    def _fix(self, t: float, readings: PoseReadings) -> None:
        p = self.params
        dr = self._reckoner()
        meas = readings.ranges
        beacons = np.asarray(readings.beacons, dtype=np.float64)
        m, nb = dr.poses.shape[0], beacons.shape[0]
        excess = np.asarray(meas.excess)  # diagnostics only (injected faults)
        true_pos = (np.full((m, 2), np.nan) if readings.true_poses is None
                    else np.asarray(readings.true_poses, dtype=np.float64)[:, :2])
        prior = dr.poses[:, :2].copy()
        sigma = np.maximum(dr.position_sigma, _MIN_PRIOR_SIGMA)
        if p.detector is None:
            fix = maximum_likelihood_position(
                prior, sigma, beacons, meas.mean, meas.sigma, valid=meas.valid, start=p.start
            )
            position, cov, ok = fix.position, fix.covariance, fix.determined
            flag_r = np.zeros((m, nb), dtype=bool)
            flag_dr = np.zeros(m, dtype=bool)
            verified = ok
        else:
            ft = fault_tolerant_position(
                prior, sigma, beacons, meas.mean, meas.sigma, valid=meas.valid,
                travel=self._fix_travel, detector=p.detector,
            )
            position, cov, ok = ft.position, ft.covariance, ft.chosen.determined
            flag_r, flag_dr = ft.range_fault, ft.dead_reckoning_fault
            # a fix that had to drop every range (or found nothing consistent) has not
            # checked the odometer: its travel keeps counting towards the next check
            used = meas.valid & ~flag_r
            verified = ok & ft.resolved & (used.sum(axis=1) >= 2)
        dr.correct(position, cov, ok)
        # a flagged dead reckoning still counts here: phantom travel lengthens the
        # odometer's path without turning it, and a heading error is exactly what
        # shows up as dead reckoning off to the side
        self._correct_heading(ok)
        report = FixReport(
            time=float(t), prior=prior, position=dr.poses[:, :2].copy(),
            true_position=true_pos.copy(), ranges=meas, flagged_range=flag_r,
            flagged_dead_reckoning=flag_dr, injected_multipath=(excess > 0) & meas.valid,
            injected_collision=self._phantom > 0,
        )
        self._phantom = np.zeros(m)
        self._fix_travel[verified] = 0.0
        self.last_fix = report
        self.n_fixes += 1
        self.range_rates = self.range_rates + report.range_rates
        self.dead_reckoning_rates = self.dead_reckoning_rates + report.dead_reckoning_rates

    def _correct_heading(self, trusted: np.ndarray) -> None:
        dr = self._reckoner()
        p = self.params
        fix_travel = dr.poses[:, :2] - self._anchor
        odo = self._dr_travel
        length = np.hypot(odo[:, 0], odo[:, 1])
        due = trusted & (length >= p.heading_baseline)
        cross = odo[:, 0] * fix_travel[:, 1] - odo[:, 1] * fix_travel[:, 0]
        dot = odo[:, 0] * fix_travel[:, 0] + odo[:, 1] * fix_travel[:, 1]
        error = np.arctan2(cross, dot)
        dr.poses[:, 2] = np.where(due, wrap_angle(dr.poses[:, 2] + p.heading_gain * error),
                                  dr.poses[:, 2])
        # the measured angle's variance: both fix errors across the baseline
        var_fix = dr.covariance[:, 0, 0] + dr.covariance[:, 1, 1]
        var_meas = 2.0 * var_fix / np.maximum(length, 1e-9) ** 2
        g = p.heading_gain
        var_h = dr.covariance[:, 2, 2]
        dr.covariance[:, 2, 2] = np.where(due, (1 - g) ** 2 * var_h + g**2 * var_meas, var_h)
        self._anchor[due] = dr.poses[due, :2]
        self._dr_travel[due] = 0.0


@register_localizer("perfect")
class PerfectLocalizer(LocalizerBase):
    """Every robot knows its pose exactly: the paper's simulations (Section V).

    Examples
    --------
    >>> PerfectLocalizer().update(0.0, [[1.0, 2.0, 0.5, 0.1]], np.random.default_rng(0))
    array([[1. , 2. , 0.5]])
    """

    consumes: ClassVar[type] = PoseReadings

    def __init__(self) -> None:
        self._poses = np.empty((0, 3))

    def reset(self) -> None:
        """Nothing to forget."""
        self._poses = np.empty((0, 3))

    def update(self, t: float, true_poses: Any, rng: np.random.Generator) -> FloatArray:
        """Return the true ``(x, y, heading)``."""
        return as_matrix(true_poses, "true_poses", 3, min_width=True)[:, :3].copy()

    def default_sensor(self, beacons: Any = None) -> Any:
        """A :class:`~frontview.sensors.PerfectPoseSensor`."""
        from ..sensors.beacon import PerfectPoseSensor

        return PerfectPoseSensor()

    def localize(self, readings: PoseReadings) -> FloatArray:
        """The exact poses of a perfect reading."""
        if readings.start is None:
            raise ParameterError("PerfectLocalizer needs readings with the poses (start)")
        self._poses = np.asarray(readings.start, dtype=np.float64)[:, :3].copy()
        return self._poses.copy()

    @property
    def covariance(self) -> FloatArray:
        """Zeros ``(M, 3, 3)``: the poses are exact."""
        return np.zeros((self._poses.shape[0], 3, 3))
