"""Target-motion models by name: the ``kind`` of a target in scenario files."""

from __future__ import annotations

import difflib
from typing import Any, TypeVar

from .base import MotionModel

__all__ = ["MOTION_MODELS", "make_motion", "register_motion"]

MOTION_MODELS: dict[str, type[MotionModel]] = {}
"""Registered motion-model classes by :attr:`MotionModel.name`."""

M = TypeVar("M", bound=type[MotionModel])


def register_motion(cls: M) -> M:
    """Class decorator: add a :class:`MotionModel` subclass to :data:`MOTION_MODELS`."""
    if not cls.name:
        raise ValueError(f"{cls.__name__} needs a non-empty class attribute 'name'")
    if cls.name in MOTION_MODELS and MOTION_MODELS[cls.name] is not cls:
        raise ValueError(f"a motion model named {cls.name!r} is already registered")
    MOTION_MODELS[cls.name] = cls
    return cls


def make_motion(kind: str, **params: Any) -> MotionModel:
    """Build the motion model registered as ``kind``.

    Examples
    --------
    >>> make_motion("constant_velocity", start=(0, 0), velocity=(1, 0)).velocity
    (1.0, 0.0)
    >>> make_motion("constant_speed")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: unknown target motion 'constant_speed'; did you mean 'constant_velocity'? ...
    """
    if kind not in MOTION_MODELS:
        close = difflib.get_close_matches(kind, MOTION_MODELS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(
            f"unknown target motion {kind!r}{hint} (choose from {', '.join(sorted(MOTION_MODELS))})"
        )
    return MOTION_MODELS[kind](**params)
