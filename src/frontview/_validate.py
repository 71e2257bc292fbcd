"""Small validators shared by the public functions (never ``assert``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InputShapeError, NonFiniteError

FloatArray = NDArray[np.float64]


def as_points(value: Any, name: str, width: int) -> FloatArray:
    """Return ``value`` as a float array whose last axis has ``width`` entries.

    Raises
    ------
    InputShapeError
        If the last axis is not ``width`` long.
    NonFiniteError
        If any entry is NaN or infinite.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputShapeError(f"{name} must be a numeric array, got {value!r}") from exc
    if arr.ndim == 0 or arr.shape[-1] != width:
        raise InputShapeError(
            f"{name} must have shape (..., {width}), got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise NonFiniteError(
            f"{name} must be finite, got {arr[tuple(bad)]} at index {tuple(int(i) for i in bad)}"
        )
    return arr


def as_matrix(value: Any, name: str, width: int, *, min_width: bool = False) -> FloatArray:
    """Return ``value`` as a finite ``(N, width)`` array (``width`` or more if ``min_width``)."""
    arr = np.asarray(value, dtype=np.float64) if not isinstance(value, np.ndarray) else value
    if arr.ndim != 2 or (arr.shape[1] < width if min_width else arr.shape[1] != width):
        want = f"(N, >={width})" if min_width else f"(N, {width})"
        raise InputShapeError(f"{name} must have shape {want}, got shape {np.shape(value)}")
    return as_points(arr, name, arr.shape[1])


def positive(owner: str, field: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number > 0."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise TypeError(f"{owner}.{field} must be a number, got {value!r}")
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{owner}.{field} must be > 0, got {value!r}")


def non_negative(owner: str, field: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number >= 0."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise TypeError(f"{owner}.{field} must be a number, got {value!r}")
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"{owner}.{field} must be >= 0, got {value!r}")


def finite(owner: str, field: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise TypeError(f"{owner}.{field} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{owner}.{field} must be finite, got {value!r}")


def scalar_or_array(value: FloatArray) -> float | FloatArray:
    """A 0-d result becomes a Python float, as numpy ufuncs do for scalars."""
    return float(value) if np.ndim(value) == 0 else value
