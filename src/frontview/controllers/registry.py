"""Controllers by name: the ``controller.kind`` of scenario files."""

from __future__ import annotations

import difflib
from typing import Any, TypeVar

from .base import Controller

__all__ = ["CONTROLLERS", "make_controller", "register_controller"]

CONTROLLERS: dict[str, type[Controller]] = {}
"""Registered controller classes by :attr:`Controller.name`."""

C = TypeVar("C", bound=type[Controller])


def register_controller(cls: C) -> C:
    """Class decorator: add a :class:`Controller` subclass to :data:`CONTROLLERS`."""
    if not cls.name:
        raise ValueError(f"{cls.__name__} needs a non-empty class attribute 'name'")
    if cls.name in CONTROLLERS and CONTROLLERS[cls.name] is not cls:
        raise ValueError(f"a controller named {cls.name!r} is already registered")
    CONTROLLERS[cls.name] = cls
    return cls


def make_controller(kind: str, **params: Any) -> Controller:
    """Build the controller registered as ``kind`` with gains ``params``.

    Examples
    --------
    >>> make_controller("kanayama", k_x=2.0).k_x
    2.0
    >>> make_controller("kanayma")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: unknown controller 'kanayma'; did you mean 'kanayama'? ...
    """
    if kind not in CONTROLLERS:
        close = difflib.get_close_matches(kind, CONTROLLERS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(
            f"unknown controller {kind!r}{hint} (choose from {', '.join(sorted(CONTROLLERS))})"
        )
    return CONTROLLERS[kind](**params)
