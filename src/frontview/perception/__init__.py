"""Perception: the team's estimates of the targets and of its own robots.

The paper's simulations assume perfect knowledge (Section V); this package
removes that assumption.

* Targets (step 1 of Section IV.B): :class:`TargetSensor` detections with noise,
  dropouts, range and field of view; :class:`TargetEstimator` tracks them with
  a constant-velocity Kalman filter vectorised over targets and global
  nearest-neighbour association.
* Robots (Appendix): ultrasonic time-of-flight ranging to beacon robots
  (:class:`RangingModel`, :func:`ping_schedule`), dead reckoning with slip
  (:class:`OdometryModel`), the maximum-likelihood fix of eq. (6)
  (:func:`maximum_likelihood_position`), fault detection and isolation
  (:func:`fault_tolerant_position`), and :class:`RobotLocalizer`, which puts them
  together step by step.
* Tracking from measurements only: :class:`MultiTargetTracker` (``"gnn"``)
  takes the :mod:`frontview.sensors` camera scans and the believed camera
  poses, and manages tracks (M-of-N birth, coasting, death after silence);
  :func:`gospa` scores tracks against the truth.
* ``"perfect"`` stand-ins (:class:`PerfectTargets`, :class:`PerfectLocalizer`)
  and registries (:func:`make_target_estimator`, :func:`make_localizer`) let a
  scenario choose.
"""

from __future__ import annotations

from .association import Association, associate, default_gate, mahalanobis2
from .base import (
    LOCALIZERS,
    TARGET_ESTIMATORS,
    TRACKERS,
    LocalizerBase,
    TargetEstimatorBase,
    TrackerBase,
)
from .dead_reckoning import DeadReckoning, OdometryModel, body_increments, integrate
from .estimator import EstimateStep, PerfectTargets, TargetEstimator, TrackerParams
from .faults import (
    DetectionRates,
    FaultDetector,
    FaultGenerator,
    FaultTolerantFix,
    detection_rates,
    fault_tolerant_position,
)
from .gospa import Gospa, gospa, match_targets
from .localization import LocalizationResult, eq6_cost, maximum_likelihood_position
from .localizer import FixReport, LocalizerParams, PerfectLocalizer, RobotLocalizer
from .ranging import (
    PingSchedule,
    RangeMeasurements,
    RangingModel,
    measure_ranges,
    ping_schedule,
    speed_of_sound,
)
from .registry import make_localizer, make_target_estimator, make_tracker
from .sensor import Detections, TargetSensor, observe_targets
from .tracker import MultiTargetTracker, TrackerOptions, TrackSet, place_detections

__all__ = [
    "LOCALIZERS",
    "TARGET_ESTIMATORS",
    "TRACKERS",
    "Association",
    "DeadReckoning",
    "DetectionRates",
    "Detections",
    "EstimateStep",
    "FaultDetector",
    "FaultGenerator",
    "FaultTolerantFix",
    "FixReport",
    "Gospa",
    "LocalizationResult",
    "LocalizerBase",
    "LocalizerParams",
    "MultiTargetTracker",
    "OdometryModel",
    "PerfectLocalizer",
    "PerfectTargets",
    "PingSchedule",
    "RangeMeasurements",
    "RangingModel",
    "RobotLocalizer",
    "TargetEstimator",
    "TargetEstimatorBase",
    "TargetSensor",
    "TrackSet",
    "TrackerBase",
    "TrackerOptions",
    "TrackerParams",
    "associate",
    "body_increments",
    "default_gate",
    "detection_rates",
    "eq6_cost",
    "fault_tolerant_position",
    "gospa",
    "integrate",
    "mahalanobis2",
    "make_localizer",
    "make_target_estimator",
    "make_tracker",
    "match_targets",
    "maximum_likelihood_position",
    "measure_ranges",
    "observe_targets",
    "ping_schedule",
    "place_detections",
    "speed_of_sound",
]
