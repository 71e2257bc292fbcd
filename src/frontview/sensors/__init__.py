"""Sensors: the only stage that reads the truth (truth -> measurements).

Stone Soup's detection simulators turn ground truth into detections and its
trackers see only those; frontview splits perception the same way:

* :class:`CameraSensor` (``"camera"``): every camera's unlabelled detections
  of the targets, in the camera's own frame, with noise, dropouts, clutter,
  a field of view at the actual pan, a range and (in a world) line of sight;
  the facing where it shows. Result: :class:`CameraScan`.
* :class:`BeaconSensor` (``"beacon"``): the Appendix's localization
  measurements, wheel odometry every step and ultrasonic ranges to the beacon
  robots once per ping cycle. Result: :class:`PoseReadings`.
* :class:`PerfectPoseSensor` (``"perfect"``): exact pose fixes.

Sensors are registered under the names scenario files use (:data:`SENSORS`,
:func:`make_sensor`); each declares the measurement type it ``produces``, and
each tracker or localizer the type it ``consumes``, so a scenario may pair any
two that fit. The truth a measurement carries for scoring (``source``, the
injected faults) is labelled "evaluation only": estimators must not read it,
and a test poisons it to make sure.
"""

from __future__ import annotations

from .base import SENSORS, SensorBase, make_sensor, register_sensor
from .beacon import BeaconSensor, PerfectPoseSensor
from .camera import CameraSensor, camera_scan
from .measurements import CameraScan, PoseReadings, Viewpoints

__all__ = [
    "SENSORS",
    "BeaconSensor",
    "CameraScan",
    "CameraSensor",
    "PerfectPoseSensor",
    "PoseReadings",
    "SensorBase",
    "Viewpoints",
    "camera_scan",
    "make_sensor",
    "register_sensor",
]
