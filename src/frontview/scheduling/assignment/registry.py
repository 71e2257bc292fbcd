"""Assignment rules by name: the ``assignment`` option of the paper's policy."""

from __future__ import annotations

from typing import Any

from ..._registry import Registry
from ...errors import PlanningError
from .base import AssignmentRule

__all__ = ["ASSIGNMENT_RULES", "assignment_rule_names", "make_assignment_rule",
           "register_assignment_rule"]

ASSIGNMENT_RULES: Registry[AssignmentRule] = Registry("assignment rule")
"""Registered :class:`AssignmentRule` classes by their ``name``."""

register_assignment_rule = ASSIGNMENT_RULES.register


def assignment_rule_names() -> tuple[str, ...]:
    """Registered rule names, sorted.

    Examples
    --------
    >>> assignment_rule_names()
    ('energy', 'greedy', 'hungarian')
    """
    return ASSIGNMENT_RULES.names()


def make_assignment_rule(name: str, **options: Any) -> AssignmentRule:
    """The rule registered as ``name``, built with ``options``.

    Raises
    ------
    UnknownNameError
        For an unknown name (the message suggests one and lists the valid ones).
    PlanningError
        For an unknown option.

    Examples
    --------
    >>> make_assignment_rule("energy", weight=2.0)
    EnergyRule(weight=2.0)
    >>> make_assignment_rule("gredy")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown assignment rule 'gredy'; did you mean 'greedy'? ...
    """
    cls = ASSIGNMENT_RULES.lookup(name)
    try:
        return cls(**options)
    except TypeError as exc:
        raise PlanningError(f"assignment rule {name!r}: {exc}") from None
