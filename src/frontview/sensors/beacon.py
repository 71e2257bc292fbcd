"""Localization measurements (Appendix): odometry every step, beacon ranges per ping cycle.

:class:`BeaconSensor` is the measuring half of what
:class:`frontview.perception.RobotLocalizer` used to do alone:

1. at the first step, each robot's surveyed start pose with its error
   (``initial_sigma``, ``initial_heading_sigma``);
2. every step, the wheel odometer's reading of the arc each robot really
   drove (slip noise; phantom travel when the seeded
   :class:`~frontview.perception.FaultGenerator` says a robot collided);
3. when the team leader's ping cycle completes
   (:func:`~frontview.perception.ping_schedule`), every robot's burst-mean
   range to each beacon, with multipath from the generator.

The random draws are made in the order the localizer made them, so a
localizer fed by this sensor reproduces the earlier runs exactly.
:class:`PerfectPoseSensor` reports the exact poses.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray, as_matrix, non_negative, positive
from ..errors import InputShapeError, ParameterError, ParameterTypeError
from ..perception.dead_reckoning import OdometryModel, body_increments, wrap_angle
from ..perception.faults import FaultGenerator
from ..perception.ranging import RangingModel, measure_ranges, ping_schedule
from .base import SensorBase, register_sensor
from .measurements import PoseReadings

__all__ = ["BeaconSensor", "PerfectPoseSensor"]


@register_sensor("beacon")
class BeaconSensor(SensorBase):
    """Odometry and ultrasonic ranges to stationary beacon robots (see the module docstring).

    Parameters
    ----------
    beacons : array_like, shape (B, 2)
        Beacon positions (known to the team).
    ranging : RangingModel, optional
    odometry : OdometryModel, optional
    faults : FaultGenerator, optional
        Injected multipath and collisions (default none).
    fix_interval : float or None
        Seconds between range cycles; None (default) one ping cycle.
    initial_sigma, initial_heading_sigma : float
        Error of the surveyed start pose, m and rad (defaults 0.01, 0.02).

    Examples
    --------
    >>> s = BeaconSensor([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    >>> rng = np.random.default_rng(0)
    >>> first = s.measure(0.0, [[1.0, 1.0, 0.0]], rng)
    >>> first.start is not None, first.ranges is not None, first.odometry is None
    (True, True, True)
    >>> s.measure(0.05, [[1.01, 1.0, 0.0]], rng).odometry is not None
    True
    """

    role: ClassVar[str] = "poses"
    produces: ClassVar[type] = PoseReadings

    def __init__(
        self, beacons: Any, *, ranging: RangingModel | None = None,
        odometry: OdometryModel | None = None, faults: FaultGenerator | None = None,
        fix_interval: float | None = None, initial_sigma: float = 0.01,
        initial_heading_sigma: float = 0.02,
    ) -> None:
        self.ranging = RangingModel() if ranging is None else ranging
        self.odometry = OdometryModel() if odometry is None else odometry
        self.faults = FaultGenerator() if faults is None else faults
        for name, kind in (("ranging", RangingModel), ("odometry", OdometryModel),
                           ("faults", FaultGenerator)):
            if not isinstance(getattr(self, name), kind):
                raise ParameterTypeError(
                    f"BeaconSensor.{name} must be a {kind.__name__}, got {getattr(self, name)!r}")
        if fix_interval is not None:
            positive("BeaconSensor", "fix_interval", fix_interval)
        non_negative("BeaconSensor", "initial_sigma", initial_sigma)
        non_negative("BeaconSensor", "initial_heading_sigma", initial_heading_sigma)
        self._fix_interval = fix_interval
        self.initial_sigma, self.initial_heading_sigma = initial_sigma, initial_heading_sigma
        self.set_beacons(beacons)
        self.reset()

    def set_beacons(self, beacons: Any) -> None:
        """Replace the beacon positions ``(B, 2)`` from the next cycle on."""
        bcn = as_matrix(beacons, "beacons", 2)
        if bcn.shape[0] < 1:
            raise InputShapeError("beacons must hold at least one beacon, got shape (0, 2)")
        self.beacons = bcn
        self.schedule = ping_schedule(bcn.shape[0], self.ranging)
        self.fix_interval = (self.schedule.cycle if self._fix_interval is None
                             else self._fix_interval)

    def reset(self) -> None:
        """Start afresh: the next call is a first step."""
        self._true: FloatArray | None = None
        self._time = -math.inf
        self._next_fix = -math.inf

    def measure(self, t: float, truth: Any, rng: np.random.Generator,
                **context: Any) -> PoseReadings:
        """The readings at time ``t`` of robots whose true poses are ``truth`` ``(M, >=3)``."""
        poses = as_matrix(truth, "true_poses", 3, min_width=True)[:, :3]
        if not math.isfinite(t):
            raise ParameterError(f"t must be finite, got {t!r}")
        if t < self._time:
            raise ParameterError(f"t must not decrease: got {t!r} after {self._time!r}")
        start = odometry = phantom = None
        if self._true is None:
            m = poses.shape[0]
            noise = rng.standard_normal((m, 3))
            start = poses.copy()
            start[:, :2] += self.initial_sigma * noise[:, :2]
            start[:, 2] = wrap_angle(start[:, 2] + self.initial_heading_sigma * noise[:, 2])
            self._next_fix = t  # the first cycle completes at once
        else:
            if poses.shape != self._true.shape:
                raise InputShapeError(
                    f"true_poses must keep shape {self._true.shape}, got {poses.shape}")
            ds, dth = body_increments(self._true, poses)
            phantom = self.faults.collisions(len(ds), rng)
            phantom = np.where(np.abs(ds) > 1e-9, phantom, 0.0)  # a still robot cannot slip
            odometry = self.odometry.sample(ds, dth, rng, phantom=phantom)
        self._true = poses.copy()
        self._time = t
        ranges = None
        if t >= self._next_fix - 1e-9:
            excess = self.faults.multipath((poses.shape[0], self.beacons.shape[0]), rng)
            ranges = measure_ranges(poses, self.beacons, self.ranging, rng, excess=excess)
            self._next_fix = max(self._next_fix + self.fix_interval, t + 0.5 * self.fix_interval)
        return PoseReadings(
            time=float(t), start=start, odometry=odometry, ranges=ranges,
            beacons=self.beacons, true_poses=poses.copy(), injected_collision=phantom,
        )


@register_sensor("perfect")
class PerfectPoseSensor(SensorBase):
    """Exact pose fixes every step (the paper's "all sensors know their positions").

    Examples
    --------
    >>> PerfectPoseSensor().measure(0.0, [[1.0, 2.0, 0.5]], np.random.default_rng(0)).start
    array([[1. , 2. , 0.5]])
    """

    role: ClassVar[str] = "poses"
    produces: ClassVar[type] = PoseReadings

    def measure(self, t: float, truth: Any, rng: np.random.Generator,
                **context: Any) -> PoseReadings:
        """The true poses as an exact reading."""
        poses = as_matrix(truth, "true_poses", 3, min_width=True)[:, :3].copy()
        return PoseReadings(time=float(t), start=poses, exact=True, true_poses=poses.copy())
