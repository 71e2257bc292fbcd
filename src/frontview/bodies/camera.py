"""The pan camera's own limits: :class:`PanCamera`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray
from ..errors import ParameterError, ParameterTypeError

__all__ = ["PanCamera"]


@dataclass(frozen=True, kw_only=True)
class PanCamera:
    """A robot's pan camera.

    The pan angle is the optical axis in the world frame; the mount turns it
    independently of the body (the paper's holonomic pointing). Its field of
    view is the evaluation model's (:attr:`frontview.ViewSpec.fov`), which the
    planner needs too, so it is not repeated here.

    Parameters
    ----------
    max_pan_rate : float or ndarray
        Largest world-frame pan rate, rad/s (> 0); default ``inf``: the camera
        aims at once. One value, or one per robot (:meth:`stack`).

    Examples
    --------
    >>> PanCamera(max_pan_rate=1.0)
    PanCamera(max_pan_rate=1.0)
    >>> PanCamera(max_pan_rate=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: PanCamera.max_pan_rate must be > 0, got 0.0
    """

    #: fields given in degrees (``<name>_deg``) in scenario files
    ANGLES: ClassVar[tuple[str, ...]] = ("max_pan_rate",)

    max_pan_rate: float | FloatArray = math.inf

    def __post_init__(self) -> None:
        value = self.max_pan_rate
        try:
            arr = None if isinstance(value, (bool, str)) else np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.ndim > 1:
            raise ParameterTypeError(f"PanCamera.max_pan_rate must be a number, got {value!r}")
        if np.any(np.isnan(arr) | (arr <= 0)):
            raise ParameterError(f"PanCamera.max_pan_rate must be > 0, got {value!r}")

    @classmethod
    def stack(cls, items: Sequence[PanCamera]) -> PanCamera:
        """One camera spec with an ``(M,)`` array field, robot m from ``items[m]``.

        Examples
        --------
        >>> PanCamera.stack([PanCamera(), PanCamera(max_pan_rate=2.0)]).max_pan_rate
        array([inf,  2.])
        """
        rates: Any = np.array([float(np.asarray(c.max_pan_rate)) for c in items])
        if rates.size and np.all(rates == rates[0]):
            rates = float(rates[0])  # one value for all keeps the inner loop on scalars
        return cls(max_pan_rate=rates)
