"""Robot bodies by name: the ``body`` key of scenario files."""

from __future__ import annotations

from typing import Any

from .._registry import Registry
from .base import RobotBody

__all__ = ["BODIES", "make_body", "register_body"]

BODIES: Registry[RobotBody] = Registry("robot body")
"""Registered :class:`RobotBody` classes by their ``name``."""

register_body = BODIES.register


def make_body(kind: str, **params: Any) -> RobotBody:
    """Build the body registered as ``kind``.

    Examples
    --------
    >>> make_body("disc")
    DiscBody()
    >>> make_body("disk")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown robot body 'disk'; did you mean 'disc'? ...
    """
    return BODIES.make(kind, **params)
