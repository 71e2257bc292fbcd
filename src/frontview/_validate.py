"""Small validators shared by the public functions (never ``assert``)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InputShapeError, NonFiniteError, ParameterError, ParameterTypeError

FloatArray = NDArray[np.float64]

MAX_COORDINATE = 1e9
"""Largest magnitude of a coordinate (or angle) :func:`as_points` accepts: 1e9 length
units (a million kilometres in metres). Within it, squared distances and the
exponents of eq. (1) stay far from float64 overflow for every valid
:class:`~frontview.evaluation.ViewSpec`."""


def as_points(value: Any, name: str, width: int) -> FloatArray:
    """Return ``value`` as a float array whose last axis has ``width`` entries.

    Raises
    ------
    InputShapeError
        If the last axis is not ``width`` long.
    NonFiniteError
        If any entry is NaN, infinite, or larger in magnitude than
        :data:`MAX_COORDINATE`.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        shown = repr(value)
        shown = shown if len(shown) <= 80 else shown[:77] + "..."
        raise InputShapeError(f"{name} must be a numeric array, got {shown}") from None
    if arr.ndim == 0 or arr.shape[-1] != width:
        raise InputShapeError(
            f"{name} must have shape (..., {width}), got shape {arr.shape}"
        )
    # two reductions without temporaries; NaN makes both comparisons False
    if arr.size and not (-MAX_COORDINATE <= arr.min() and arr.max() <= MAX_COORDINATE):
        bad = np.argwhere(~(np.abs(arr) <= MAX_COORDINATE))[0]
        value_at = arr[tuple(bad)]
        where = f"at index {tuple(int(i) for i in bad)}"
        if not np.isfinite(value_at):
            raise NonFiniteError(f"{name} must be finite, got {value_at} {where}")
        raise NonFiniteError(
            f"{name} must be within +-{MAX_COORDINATE:g} (the coordinate extent), "
            f"got {value_at:g} {where}"
        )
    return arr


def as_matrix(value: Any, name: str, width: int, *, min_width: bool = False) -> FloatArray:
    """Return ``value`` as a finite ``(N, width)`` array (``width`` or more if ``min_width``)."""
    arr = np.asarray(value, dtype=np.float64) if not isinstance(value, np.ndarray) else value
    if arr.ndim != 2 or (arr.shape[1] < width if min_width else arr.shape[1] != width):
        want = f"(N, >={width})" if min_width else f"(N, {width})"
        raise InputShapeError(f"{name} must have shape {want}, got shape {np.shape(value)}")
    return as_points(arr, name, arr.shape[1])


def shown(value: Any, *, limit: int = 80) -> str:
    """``repr(value)`` for messages: short, one line, safe for huge integers.

    ``repr`` of an int past Python's digit limit raises, and a 300-digit number
    is no help in a message: such ints are shown by their size.
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        digits = int(value.bit_length() * math.log10(2)) + 1
        return f"{'-' if value < 0 else ''}<an integer of about {digits} digits>"
    text = repr(value).replace("\n", " ")
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _real(owner: str, field: str, value: Any) -> float:
    """``value`` as a float: TypeError for non-numbers, ValueError for ints beyond float."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise ParameterTypeError(f"{owner}.{field} must be a number, got {shown(value)}")
    try:
        return float(value)
    except OverflowError:
        raise ParameterError(
            f"{owner}.{field} must be a finite number, got {shown(value)}"
        ) from None


def positive(owner: str, field: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number > 0."""
    number = _real(owner, field, value)
    if not math.isfinite(number) or number <= 0:
        raise ParameterError(f"{owner}.{field} must be > 0, got {shown(value)}")


def non_negative(owner: str, field: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number >= 0."""
    number = _real(owner, field, value)
    if not math.isfinite(number) or number < 0:
        raise ParameterError(f"{owner}.{field} must be >= 0, got {shown(value)}")


def finite(owner: str, field: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number."""
    number = _real(owner, field, value)
    if not math.isfinite(number):
        raise ParameterError(f"{owner}.{field} must be finite, got {shown(value)}")


def scalar_or_array(value: FloatArray) -> float | FloatArray:
    """A 0-d result becomes a Python float, as numpy ufuncs do for scalars."""
    return float(value) if np.ndim(value) == 0 else value


def check_view_limits(owner: str, *, max_range: Any, fov: Any, clutter_rate: Any) -> None:
    """The checks every camera model shares: ``max_range > 0``, ``fov`` in (0, 2 pi] (each
    or None), ``clutter_rate >= 0`` and no clutter without a range to spread it over."""
    if max_range is not None:
        positive(owner, "max_range", max_range)
    if fov is not None:
        positive(owner, "fov", fov)
        if fov > 2.0 * math.pi + 1e-12:
            raise ParameterError(f"{owner}.fov must be in (0, 2*pi], got {fov!r}")
    non_negative(owner, "clutter_rate", clutter_rate)
    if clutter_rate > 0 and max_range is None:
        raise ParameterError(
            f"{owner}.clutter_rate must be 0 when max_range is None, got {clutter_rate!r}")
