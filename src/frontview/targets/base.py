"""The target-motion interface: a pose trajectory sampled at given times."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray
from ..errors import ParameterError

__all__ = ["MotionModel", "check_times", "facing_from_velocity"]


class MotionModel(ABC):
    """How one target moves: ``sample(times, rng) -> (T, 3)`` poses ``(x, y, phi)``.

    Implementations are frozen dataclasses registered with
    :func:`frontview.targets.register_motion` under :attr:`name`, the ``kind``
    of a target in scenario files. ``phi``, the facing angle of eqs. (2)-(3),
    is the direction of motion unless the model's ``facing`` field fixes it.
    A whole trajectory is sampled at once, so the simulator's inner loop only
    indexes an array; randomness comes only from ``rng``.
    """

    #: registry key, used as a target's ``kind`` in scenario files
    name: ClassVar[str] = ""
    #: fields given in degrees (``<field>_deg``) in scenario files
    ANGLES: ClassVar[tuple[str, ...]] = ()

    @abstractmethod
    def sample(self, times: FloatArray, rng: np.random.Generator) -> FloatArray:
        """Poses at ``times``.

        Parameters
        ----------
        times : ndarray, shape (T,)
            Non-decreasing times, s, from the start of the motion (t = 0).
        rng : numpy.random.Generator
            Used by random models only.

        Returns
        -------
        ndarray, shape (T, 3)
            ``x, y, phi`` with ``phi`` in ``[-pi, pi)``.
        """


def check_times(times: Any) -> FloatArray:
    """``times`` as a finite, non-decreasing, non-negative ``(T,)`` float array."""
    arr = np.asarray(times, dtype=np.float64)
    if arr.ndim != 1 or arr.size == 0:
        raise ParameterError(f"times must have shape (T,) with T >= 1, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or arr[0] < 0 or np.any(np.diff(arr) < 0):
        raise ParameterError("times must be finite, >= 0 and non-decreasing")
    return arr


def facing_from_velocity(vx: FloatArray, vy: FloatArray, fixed: float | None) -> FloatArray:
    """The facing angle: ``fixed`` if given, else the direction of ``(vx, vy)``."""
    if fixed is not None:
        return np.full(np.shape(vx), np.remainder(fixed + math.pi, 2 * math.pi) - math.pi)
    return np.remainder(np.arctan2(vy, vx) + math.pi, 2 * math.pi) - math.pi


def check_point(owner: str, name: str, value: Any) -> tuple[float, float]:
    """``value`` as a finite ``(x, y)`` tuple of floats, or a ``ValueError`` naming the field."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = np.zeros(0)
    if arr.shape != (2,) or isinstance(value, str):
        raise ParameterError(f"{owner}.{name} must be a point (x, y), got {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{owner}.{name} must be finite, got {value!r}")
    return (float(arr[0]), float(arr[1]))


def check_angle(owner: str, name: str, value: Any, *, optional: bool) -> None:
    """Raise unless ``value`` is a finite number (or None when ``optional``)."""
    if value is None and optional:
        return
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise ParameterError(f"{owner}.{name} must be a finite angle in radians, got {value!r}")
