"""The two perception roles the simulator calls, their bases and registries.

* A **target estimator** turns the true target poses into what the team
  believes (step 1 of the paper's algorithm): ``estimate(t, true_targets, rng)``
  returns ``(K, 3)`` poses. ``observe_from(robots)`` tells it where the
  observing robots are before each call.
* A **localizer** turns the true robot poses into the robots' own estimates
  each step: ``update(t, true_poses, rng)`` returns ``(M, 3)`` poses.

Each has a ``"perfect"`` implementation (the paper's simulations) and an
estimated one (``"kalman"``, ``"beacon"``), registered under the names scenario
files use; :func:`make_target_estimator` and :func:`make_localizer` build one by
name.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, ClassVar, TypeVar

import numpy as np

from .._registry import Registry
from .._validate import FloatArray

__all__ = [
    "LOCALIZERS",
    "TARGET_ESTIMATORS",
    "TRACKERS",
    "LocalizerBase",
    "TargetEstimatorBase",
    "TrackerBase",
    "register_localizer",
    "register_target_estimator",
    "register_tracker",
]


class TargetEstimatorBase(ABC):
    """What the simulator needs from a target estimator."""

    name: ClassVar[str] = ""

    def observe_from(  # noqa: B027 (optional hook: estimators that observe nothing skip it)
        self, robots: Any, *, believed: Any = None, visible: Any = None, pose_sigma: Any = None
    ) -> None:
        """Set the observing robots for the next :meth:`estimate` (default: ignored).

        Parameters
        ----------
        robots : array_like, shape (M, >=3)
            True ``(x, y, sensor_direction)`` of the observing robots.
        believed : array_like, shape (M, >=3), optional
            The robots' own estimates of those poses (detections are placed in
            the world with these); default: the true poses.
        visible : array_like of bool, shape (M, K), optional
            Line-of-sight mask from a world model; default: all clear.
        pose_sigma : float or array_like, shape (M,), optional
            Position standard deviation of the believed poses, metres (for
            example from the localizer); it widens each robot's detections.
        """

    @abstractmethod
    def estimate(self, t: float, true_targets: Any, rng: np.random.Generator) -> FloatArray:
        """Estimated target poses ``(K, 3)`` at time ``t``."""

    @abstractmethod
    def reset(self) -> None:
        """Forget all tracks."""


class TrackerBase(ABC):
    """What the simulator needs from a multi-target tracker: measurements in, tracks out.

    A tracker never sees the truth: :meth:`update` gets a sensor's scan (for
    example a :class:`~frontview.sensors.CameraScan`) and the team's beliefs
    about its cameras (:class:`~frontview.sensors.Viewpoints`), and returns
    its tracks (:class:`~frontview.perception.TrackSet`).
    """

    name: ClassVar[str] = ""
    consumes: ClassVar[type] = object

    @abstractmethod
    def update(self, scan: Any, views: Any) -> Any:
        """Predict to ``scan.time``, take in the scan, return the :class:`TrackSet`."""

    @abstractmethod
    def tracks(self) -> Any:
        """The current :class:`TrackSet` (as of the last scan)."""

    @abstractmethod
    def reset(self) -> None:
        """Forget all tracks."""


class LocalizerBase(ABC):
    """What the simulator needs from a robot localizer.

    The simulator feeds :meth:`localize` the readings of a pose sensor (the
    one :meth:`default_sensor` describes, unless a scenario names another that
    produces what the localizer ``consumes``). :meth:`update` is the older
    entry point that measures the truth itself, for experiments.
    """

    name: ClassVar[str] = ""
    consumes: ClassVar[type] = object

    def localize(self, readings: Any) -> FloatArray:
        """Estimated poses ``(M, 3)`` from one step's readings."""
        raise NotImplementedError(f"{type(self).__name__} does not localize from readings")

    def default_sensor(self, beacons: Any = None) -> Any:
        """The pose sensor this localizer is usually fed by."""
        raise NotImplementedError(f"{type(self).__name__} names no default sensor")

    @property
    def covariance(self) -> FloatArray:
        """Pose covariance ``(M, 3, 3)`` of the last estimates."""
        raise NotImplementedError

    @abstractmethod
    def update(self, t: float, true_poses: Any, rng: np.random.Generator) -> FloatArray:
        """Estimated robot poses ``(M, 3)`` at time ``t``."""

    @abstractmethod
    def reset(self) -> None:
        """Forget all state."""


TARGET_ESTIMATORS: Registry[TargetEstimatorBase] = Registry("target estimator")
"""Registered target estimators by name (``perfect``, ``kalman``)."""

TRACKERS: Registry[TrackerBase] = Registry("tracker")
"""Registered multi-target trackers by name (``gnn``)."""

LOCALIZERS: Registry[LocalizerBase] = Registry("localizer")
"""Registered robot localizers by name (``perfect``, ``beacon``)."""

_T = TypeVar("_T", bound=type)


def _register(registry: Registry[Any], name: str) -> Callable[[_T], _T]:
    def deco(cls: _T) -> _T:
        cls.name = name  # type: ignore[attr-defined]
        return registry.register(cls)

    return deco


def register_target_estimator(name: str) -> Callable[[_T], _T]:
    """Class decorator: register a :class:`TargetEstimatorBase` under ``name``."""
    return _register(TARGET_ESTIMATORS, name)


def register_tracker(name: str) -> Callable[[_T], _T]:
    """Class decorator: register a :class:`TrackerBase` under ``name``."""
    return _register(TRACKERS, name)


def register_localizer(name: str) -> Callable[[_T], _T]:
    """Class decorator: register a :class:`LocalizerBase` under ``name``."""
    return _register(LOCALIZERS, name)
