"""The sensor role: a small base, a registry keyed by the names scenario files use."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, ClassVar, TypeVar

import numpy as np

from .._registry import Registry

__all__ = ["SENSORS", "SensorBase", "make_sensor", "register_sensor"]


class SensorBase(ABC):
    """What the simulator needs from a sensor.

    Attributes
    ----------
    name : str
        The registered name.
    role : {"targets", "poses"}
        What it senses: the targets (for a tracker) or the robots' own poses
        (for a localizer).
    produces : type
        The measurement type :meth:`measure` returns
        (:class:`~frontview.sensors.CameraScan`, :class:`~frontview.sensors.PoseReadings`).
    """

    name: ClassVar[str] = ""
    role: ClassVar[str] = ""
    produces: ClassVar[type] = object

    @abstractmethod
    def measure(self, t: float, truth: Any, rng: np.random.Generator, **context: Any) -> Any:
        """Measurements at time ``t`` from the truth (the only place that reads it)."""

    def reset(self) -> None:  # noqa: B027 (stateless sensors need nothing)
        """Forget any state (a new run starts)."""


SENSORS: Registry[SensorBase] = Registry("sensor")
"""Registered sensors by name (``camera``, ``beacon``, ``perfect``)."""

_T = TypeVar("_T", bound=type)


def register_sensor(name: str) -> Callable[[_T], _T]:
    """Class decorator: register a :class:`SensorBase` under ``name``."""

    def deco(cls: _T) -> _T:
        cls.name = name  # type: ignore[attr-defined]
        return SENSORS.register(cls)

    return deco


def make_sensor(name: str, **options: Any) -> SensorBase:
    """Build the sensor registered as ``name`` with its options.

    Examples
    --------
    >>> make_sensor("camera", fov=1.5).fov
    1.5
    >>> make_sensor("camra")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown sensor 'camra'; did you mean 'camera'?...
    """
    from . import beacon, camera  # noqa: F401  (fill the registry)

    return SENSORS.make(name, **options)
