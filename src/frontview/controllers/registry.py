"""Controllers by name: the ``controller.kind`` of scenario files."""

from __future__ import annotations

from typing import Any

from .._registry import Registry
from .base import Controller

__all__ = ["CONTROLLERS", "make_controller", "register_controller"]

CONTROLLERS: Registry[Controller] = Registry("controller")
"""Registered Controller classes by their ``name``."""

register_controller = CONTROLLERS.register


def make_controller(kind: str, **params: Any) -> Controller:
    """Build the controller registered as ``kind`` with gains ``params``.

    Examples
    --------
    >>> make_controller("kanayama", k_x=2.0).k_x
    2.0
    >>> make_controller("kanayma")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown controller 'kanayma'; did you mean 'kanayama'? ...
    """
    return CONTROLLERS.make(kind, **params)
