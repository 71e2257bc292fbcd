"""Batteries: motion draws energy per metre and per radian, electronics draw idle power.

The paper's concern (Section IV) is that one robot should not drain its battery
by doing all the moving. The model is the simplest one that captures it: in a
step a robot that drives ``distance`` metres and turns ``turned`` radians uses

    ``per_meter * distance + per_radian * turned + idle_power * dt``  joules,

and once the energy used reaches ``capacity`` the robot stops and can no
longer be assigned. The defaults are order-of-magnitude figures for a
Millibot-sized robot (a 3.6 V, 300 mAh pack is about 3.9 kJ; about 1 W to drive
at 0.2 m/s gives 5 J/m; 0.5 W for the camera, radio and computer), meant to make
energy comparable between robots, not to predict a real battery's life.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray
from ..errors import ParameterError, ParameterTypeError

__all__ = ["Battery", "energy_draw"]


def _check(name: str, value: Any, *, strict: bool) -> None:
    try:
        arr = None if isinstance(value, (bool, str)) else np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.ndim > 1:
        raise ParameterTypeError(f"Battery.{name} must be a number, got {value!r}")
    bad = ~np.isfinite(arr) | ((arr <= 0) if strict else (arr < 0))
    if np.any(bad):
        shown = value if arr.ndim == 0 else float(arr[np.argmax(bad)])
        raise ParameterError(f"Battery.{name} must be {'> 0' if strict else '>= 0'}, got {shown!r}")


@dataclass(frozen=True, kw_only=True)
class Battery:
    """A robot's energy store and its draw; fields are floats or ``(M,)`` arrays.

    Parameters
    ----------
    capacity : float
        Usable energy, J; default 3900 (a 3.6 V, 300 mAh pack).
    per_meter : float
        Energy per metre driven, J/m; default 5.
    per_radian : float
        Energy per radian of body rotation, J/rad; default 0.2.
    idle_power : float
        Constant draw of camera, radio and computer, W; default 0.5.
    sleep_power : float or None
        Draw of a robot its policy has released and put to sleep (camera off,
        radio listening), W; default None: the same as ``idle_power`` (no
        sleep).

    Examples
    --------
    >>> Battery(capacity=100.0).capacity
    100.0
    >>> Battery(per_meter=-1.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: Battery.per_meter must be >= 0, got -1.0
    """

    ANGLES: ClassVar[tuple[str, ...]] = ()

    capacity: float | FloatArray = 3900.0
    per_meter: float | FloatArray = 5.0
    per_radian: float | FloatArray = 0.2
    idle_power: float | FloatArray = 0.5
    sleep_power: float | FloatArray | None = None

    def __post_init__(self) -> None:
        _check("capacity", self.capacity, strict=True)
        for name in ("per_meter", "per_radian", "idle_power"):
            _check(name, getattr(self, name), strict=False)
        if self.sleep_power is not None:
            _check("sleep_power", self.sleep_power, strict=False)

    @classmethod
    def stack(cls, items: Sequence[Battery]) -> Battery:
        """One battery object whose fields are ``(M,)`` arrays, robot m from ``items[m]``."""
        if len(items) == 0:
            raise ParameterError("Battery.stack needs at least one robot's battery")
        def value(item: Battery, name: str) -> Any:
            if name == "sleep_power" and item.sleep_power is None:
                return item.idle_power
            return getattr(item, name)

        if all(i.sleep_power is None for i in items):
            names = [f.name for f in fields(cls) if f.name != "sleep_power"]
        else:
            names = [f.name for f in fields(cls)]
        return cls(**{
            name: np.array([np.asarray(value(i, name), dtype=np.float64) for i in items])
            for name in names
        })


def energy_draw(
    distance: FloatArray, turned: FloatArray, dt: float, battery: Battery, *,
    asleep: Any = None,
) -> FloatArray:
    """Energy used in one step, J, per robot.

    Parameters
    ----------
    distance, turned : ndarray, shape (M,)
        Metres driven and radians turned in the step (see
        :class:`frontview.dynamics.UnicycleStep`).
    dt : float
        Step length, s.
    battery : Battery
    asleep : ndarray of bool, shape (M,), optional
        Robots asleep this step: they draw ``sleep_power`` instead of
        ``idle_power`` (when the battery has one). Default none.

    Examples
    --------
    0.1 m and 0.5 rad in 0.2 s: 5 * 0.1 + 0.2 * 0.5 + 0.5 * 0.2 = 0.7 J.

    >>> energy_draw(np.array([0.1]), np.array([0.5]), 0.2, Battery()).round(12)
    array([0.7])
    """
    if asleep is None or battery.sleep_power is None:
        return (
            battery.per_meter * distance + battery.per_radian * turned + battery.idle_power * dt
        )
    idle = np.where(asleep, battery.sleep_power, battery.idle_power)
    return battery.per_meter * distance + battery.per_radian * turned + idle * dt
