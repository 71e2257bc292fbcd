"""Target-motion models by name: the ``kind`` of a target in scenario files."""

from __future__ import annotations

from typing import Any

from .._registry import Registry
from .base import MotionModel

__all__ = ["MOTION_MODELS", "make_motion", "register_motion"]

MOTION_MODELS: Registry[MotionModel] = Registry("target motion")
"""Registered MotionModel classes by their ``name``."""

register_motion = MOTION_MODELS.register


def make_motion(kind: str, **params: Any) -> MotionModel:
    """Build the motion model registered as ``kind``.

    Examples
    --------
    >>> make_motion("constant_velocity", start=(0, 0), velocity=(1, 0)).velocity
    (1.0, 0.0)
    >>> make_motion("constant_speed")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown target motion 'constant_speed'; did you mean ...
    """
    return MOTION_MODELS.make(kind, **params)
