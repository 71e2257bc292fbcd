"""Team policies by name: the names the CLI (``--policies``) and scenario files (``policy:``) use.

Each entry pairs a build function ``build(context, options) -> Policy`` with
the frozen dataclass of its options (the keys a scenario's ``policy:`` mapping
may carry besides ``kind``). Policy modules register themselves on import.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any, TypeVar

from ..errors import PlanningError
from .base import Policy
from .context import PolicyContext

__all__ = [
    "POLICIES",
    "PolicyChoice",
    "PolicyEntry",
    "get_policy",
    "make_policy",
    "policy_names",
    "register_policy",
]

BuildFn = Callable[[PolicyContext, Any], Policy]
F = TypeVar("F", bound=BuildFn)


@dataclass(frozen=True)
class PolicyEntry:
    """One registered policy.

    Attributes
    ----------
    name : str
        The registry key.
    build : callable
        ``build(context, options) -> Policy``.
    options : type
        Frozen dataclass of the policy's options (all fields have defaults).
    summary : str
        One line for ``--help`` texts and reports.
    """

    name: str
    build: BuildFn
    options: type
    summary: str

    def option_names(self) -> tuple[str, ...]:
        """Names of the options, in declaration order."""
        return tuple(f.name for f in fields(self.options))


POLICIES: dict[str, PolicyEntry] = {}
"""Registered policies by name."""


def register_policy(name: str, *, options: type, summary: str) -> Callable[[F], F]:
    """Decorator: register ``build(context, options) -> Policy`` under ``name``.

    Raises
    ------
    ValueError
        If ``name`` is empty or taken.
    """

    def decorate(build: F) -> F:
        if not name or name in POLICIES:
            raise ValueError(f"policy name {name!r} is empty or already registered")
        POLICIES[name] = PolicyEntry(name, build, options, summary)
        return build

    return decorate


def policy_names() -> tuple[str, ...]:
    """Registered policy names, sorted.

    Examples
    --------
    >>> policy_names()
    ('acmommt', 'energy', 'hungarian', 'nearest', 'paper', 'static')
    """
    return tuple(sorted(POLICIES))


def get_policy(name: str) -> PolicyEntry:
    """The entry registered as ``name``.

    Raises
    ------
    PlanningError
        For an unknown name; the message lists the valid ones.

    Examples
    --------
    >>> get_policy("paper").summary  # doctest: +ELLIPSIS
    "the paper's scheduler: ..."
    >>> get_policy("papr")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: unknown policy 'papr' (did you mean 'paper'?); valid: ...
    """
    entry = POLICIES.get(name) if isinstance(name, str) else None
    if entry is None:
        close = difflib.get_close_matches(str(name), list(POLICIES), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise PlanningError(f"unknown policy {name!r}{hint}; valid: {', '.join(policy_names())}")
    return entry


def make_policy(name: str, context: PolicyContext, **options: Any) -> Policy:
    """Build the policy registered as ``name`` for ``context``.

    Parameters
    ----------
    name : str
        One of :func:`policy_names`.
    context : PolicyContext
    **options
        The policy's options (see each policy module).

    Raises
    ------
    PlanningError
        For an unknown name or option (the message lists the valid ones) or an
        invalid option value.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> policy = make_policy("energy", PolicyContext(spec=ViewSpec(0.6, 0.12)), weight=0.5)
    >>> policy.policy
    EnergyPolicy(weight=0.5)
    >>> make_policy("energy", PolicyContext(spec=ViewSpec(0.6, 0.12)), wieght=0.5)
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: policy 'energy' has no option 'wieght'; valid: weight
    """
    entry = get_policy(name)
    return entry.build(context, make_options(entry, options))


def make_options(entry: PolicyEntry, options: Mapping[str, Any]) -> Any:
    """``entry.options(**options)``, with unknown keys reported by name."""
    valid = entry.option_names()
    for key in options:
        if key not in valid:
            raise PlanningError(
                f"policy {entry.name!r} has no option {key!r}; "
                f"valid: {', '.join(valid) if valid else '(none)'}"
            )
    try:
        return entry.options(**options)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, PlanningError):
            raise
        raise PlanningError(f"policy {entry.name!r}: {exc}") from None


@dataclass(frozen=True)
class PolicyChoice:
    """A policy named in a scenario file: its ``kind`` and validated options.

    Attributes
    ----------
    kind : str
        A registered name.
    options : object
        An instance of the entry's options dataclass.
    """

    kind: str
    options: Any

    def build(self, context: PolicyContext) -> Policy:
        """The policy for ``context``."""
        return get_policy(self.kind).build(context, self.options)

    def to_dict(self) -> dict[str, Any]:
        """``{"kind": ..., **options}`` as in a scenario file."""
        return {"kind": self.kind, **{f.name: getattr(self.options, f.name)
                                      for f in fields(self.options)}}
