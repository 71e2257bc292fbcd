"""Measurement types: what sensors hand to estimators, and nothing else.

Each type carries what a real sensor would report, plus clearly labelled
*evaluation-only* fields (the true source of a detection, the injected faults)
as Stone Soup's ``TrueDetection.groundtruth_path`` does: scoring and
diagnostics may read them, estimators must not (a test replaces them with
garbage and checks that no decision changes).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import FloatArray

__all__ = ["CameraScan", "PoseReadings", "Viewpoints"]


@dataclass(frozen=True, repr=False)
class CameraScan:
    """One scan of every camera: unlabelled target detections in each camera's frame.

    Attributes
    ----------
    time : float
        When the scan was taken, s.
    relative : ndarray, shape (N, 2)
        Each detection's position in its camera's frame: ``x`` along the
        optical axis (the pan direction), ``y`` to its left, metres.
    facing : ndarray, shape (N,)
        The target's facing relative to the optical axis, radians; NaN where
        it did not show.
    sigma : ndarray, shape (N,)
        Position noise standard deviation the camera reports (isotropic in
        its frame), metres.
    facing_sigma : float
        Facing noise standard deviation, radians.
    camera : ndarray of int, shape (N,)
        The camera of each detection: ``0..M-1`` the team's robots, ``M..``
        the fixed cameras.
    n_team : int
        M, the number of team cameras (robots).
    fixed : ndarray, shape (F, 3)
        Surveyed ``(x, y, direction)`` of the fixed cameras: known exactly.
    fov : float or None
        The cameras' field of view, radians (None: all around), and
    max_range : float or None
        their range, metres: the team knows its sensors, so a tracker may
        tell a missed detection from a target out of view.
    source : ndarray of int, shape (N,)
        **Evaluation only**: the true target index of each detection, -1 for
        clutter.
    """

    time: float
    relative: FloatArray
    facing: FloatArray
    sigma: FloatArray
    facing_sigma: float
    camera: np.ndarray
    n_team: int
    fixed: FloatArray = field(default_factory=lambda: np.empty((0, 3)))
    fov: float | None = None
    max_range: float | None = None
    source: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))

    def __len__(self) -> int:
        return int(self.camera.size)

    @property
    def n_cameras(self) -> int:
        """Team plus fixed cameras."""
        return self.n_team + int(self.fixed.shape[0])

    def __repr__(self) -> str:
        return (f"CameraScan(t={self.time:.4g}, detections={len(self)}, "
                f"cameras={self.n_cameras}, with_facing={int(np.isfinite(self.facing).sum())})")


@dataclass(frozen=True, repr=False)
class PoseReadings:
    """One step's localization measurements of M robots (Appendix).

    Attributes
    ----------
    time : float
    start : ndarray, shape (M, 3) or None
        At the first step only: each robot's surveyed start pose (with its
        error), else None.
    odometry : tuple of ndarray or None
        Measured travel and turn ``(ds, dtheta)``, each (M,), since the last
        step; None at the first step.
    ranges : RangeMeasurements or None
        Burst-mean ranges to the beacons when a ping cycle completed at this
        step, else None.
    beacons : ndarray, shape (B, 2)
        The beacons' known positions.
    exact : bool
        True for a perfect sensor: ``start`` is then the exact pose every step.
    true_poses : ndarray, shape (M, 3) or None
        **Evaluation only** (fix diagnostics).
    injected_collision : ndarray, shape (M,) or None
        **Evaluation only**: phantom odometer travel injected this step.
    """

    time: float
    start: FloatArray | None = None
    odometry: tuple[FloatArray, FloatArray] | None = None
    ranges: Any = None
    beacons: FloatArray = field(default_factory=lambda: np.empty((0, 2)))
    exact: bool = False
    true_poses: FloatArray | None = None
    injected_collision: FloatArray | None = None

    def __repr__(self) -> str:
        parts = ["start" if self.start is not None else "",
                 "odometry" if self.odometry is not None else "",
                 "ranges" if self.ranges is not None else ""]
        return f"PoseReadings(t={self.time:.4g}, {', '.join(p for p in parts if p) or 'none'})"


@dataclass(frozen=True, repr=False)
class Viewpoints:
    """Where the team believes its cameras are: what a tracker places detections with.

    Attributes
    ----------
    poses : ndarray, shape (C, 3)
        Believed ``(x, y, direction)`` of every camera of the scan (team
        first, then fixed).
    covariance : ndarray, shape (C, 3, 3)
        Their covariance (the localizer's; zeros for fixed cameras).
    active : ndarray of bool, shape (C,)
        Cameras that were on (a robot with an empty battery sees nothing).
    world : Region or None
        The map the team knows, for line of sight to a predicted track.
    """

    poses: FloatArray
    covariance: FloatArray
    active: np.ndarray
    world: Any = None

    def __repr__(self) -> str:
        return f"Viewpoints(cameras={len(self.poses)}, active={int(self.active.sum())})"
