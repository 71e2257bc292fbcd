"""Trackers, target estimators and robot localizers by name: ``perception.tracker``
and ``perception.localizer`` in scenario files."""

from __future__ import annotations

from typing import Any

from . import estimator, localizer, tracker
from .base import (
    LOCALIZERS,
    TARGET_ESTIMATORS,
    TRACKERS,
    LocalizerBase,
    TargetEstimatorBase,
    TrackerBase,
)

__all__ = ["make_localizer", "make_target_estimator", "make_tracker"]

del estimator, localizer, tracker  # imported to fill the registries


def make_tracker(name: str, **kwargs: Any) -> TrackerBase:
    """Build the multi-target tracker registered as ``name`` (``"gnn"``) with its options.

    Examples
    --------
    >>> make_tracker("gnn", confirm_hits=2).options.confirm_hits
    2
    """
    return TRACKERS.make(name, **kwargs)


def make_target_estimator(name: str, **kwargs: Any) -> TargetEstimatorBase:
    """Build the target estimator registered as ``name`` (``"perfect"``, ``"kalman"``).

    Examples
    --------
    >>> make_target_estimator("perfect").name
    'perfect'
    >>> make_target_estimator("kalmann")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown target estimator 'kalmann'; did you mean 'kalman'?...
    """
    return TARGET_ESTIMATORS.make(name, **kwargs)


def make_localizer(name: str, **kwargs: Any) -> LocalizerBase:
    """Build the localizer registered as ``name`` (``"perfect"``, ``"beacon"``).

    Examples
    --------
    >>> make_localizer("beacon", beacons=[[0.0, 0.0], [3.0, 0.0]]).name
    'beacon'
    """
    return LOCALIZERS.make(name, **kwargs)
