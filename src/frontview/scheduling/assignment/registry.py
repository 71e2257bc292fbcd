"""The assignment policies by name: the names the planner, CLI and scenario files use."""

from __future__ import annotations

import difflib
from collections.abc import Callable
from typing import Any, TypeVar

from ...errors import PlanningError
from .base import AssignmentPolicy

__all__ = ["make_policy", "policy_names", "register_policy"]

_REGISTRY: dict[str, type[AssignmentPolicy]] = {}

P = TypeVar("P", bound=type[AssignmentPolicy])


def register_policy(cls: P) -> P:
    """Class decorator: make ``cls`` available as ``make_policy(cls.name)``."""
    if not cls.name or cls.name in _REGISTRY:
        raise ValueError(f"policy name {cls.name!r} is empty or already registered")
    _REGISTRY[cls.name] = cls
    return cls


def policy_names() -> tuple[str, ...]:
    """Registered policy names, sorted.

    Examples
    --------
    >>> policy_names()
    ('energy', 'greedy', 'hungarian')
    """
    return tuple(sorted(_REGISTRY))


def make_policy(name: str, **options: Any) -> AssignmentPolicy:
    """The policy registered as ``name``, built with ``options``.

    Raises
    ------
    PlanningError
        For an unknown name (the message lists the valid ones) or option.

    Examples
    --------
    >>> make_policy("energy", weight=2.0)
    EnergyPolicy(weight=2.0)
    >>> make_policy("gredy")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: unknown ... 'gredy' (did you mean 'greedy'?); valid: energy, ...
    """
    cls: Callable[..., AssignmentPolicy] | None = _REGISTRY.get(name)
    if cls is None:
        close = difflib.get_close_matches(str(name), list(_REGISTRY), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise PlanningError(
            f"unknown assignment policy {name!r}{hint}; valid: {', '.join(policy_names())}"
        )
    try:
        return cls(**options)
    except TypeError as exc:
        raise PlanningError(f"assignment policy {name!r}: {exc}") from exc
