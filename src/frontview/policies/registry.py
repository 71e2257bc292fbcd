"""Team policies by name: the names the CLI (``--policies``) and scenario files (``policy:``) use.

Each registered class has a ``name``, a one-line ``summary``, an ``Options``
frozen dataclass (the keys a scenario's ``policy:`` mapping may carry besides
``kind``) and a ``from_context(context, options)`` class method that builds
the policy. Policy modules register themselves on import, in the one
:class:`~frontview._registry.Registry` class every family shares.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from .._registry import Registry
from ..errors import PlanningError, UnknownNameError
from .base import Policy
from .context import PolicyContext

__all__ = [
    "POLICIES",
    "PolicyChoice",
    "make_options",
    "make_policy",
    "parse_policy_spec",
    "policy_names",
    "register_policy",
    "split_policy_spec",
]

POLICIES: Registry[Any] = Registry("policy")
"""Registered policy classes by their ``name``."""

register_policy = POLICIES.register


def policy_names() -> tuple[str, ...]:
    """Registered policy names, sorted.

    Examples
    --------
    >>> policy_names()
    ('acmommt', 'nearest', 'paper', 'static')
    """
    return POLICIES.names()


def option_names(cls: Any) -> tuple[str, ...]:
    """The option names of policy class ``cls``, in declaration order."""
    return tuple(f.name for f in fields(cls.Options))


def make_options(name: str, options: Mapping[str, Any]) -> Any:
    """``Options(**options)`` of the policy ``name``, with unknown keys reported by name.

    Examples
    --------
    >>> make_options("paper", {"assignment": "energy"}).assignment
    'energy'
    >>> make_options("paper", {"asignment": "energy"})
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: policy 'paper' has no option 'asignment'; did you mean ...
    """
    import difflib

    cls = POLICIES.lookup(name)
    valid = option_names(cls)
    for key in options:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise PlanningError(
                f"policy {name!r} has no option {key!r}{hint} "
                f"(choose from {', '.join(valid) if valid else 'none'})"
            )
    try:
        return cls.Options(**options)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, PlanningError):
            raise
        raise PlanningError(f"policy {name!r}: {exc}") from None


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
    UnknownNameError
        For an unknown name.
    PlanningError
        For an unknown option (the message lists the valid ones) or an
        invalid option value.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> policy = make_policy("paper", PolicyContext(spec=ViewSpec(0.6, 0.12)),
    ...                      assignment="energy", energy_weight=0.5)
    >>> policy.policy
    EnergyRule(weight=0.5)
    """
    return PolicyChoice(name, make_options(name, options)).build(context)


def parse_policy_spec(text: str) -> PolicyChoice:
    """A policy from the command line: ``NAME`` or ``NAME:KEY=VALUE[:KEY=VALUE...]``.

    Values are read as YAML scalars (numbers, booleans, strings).

    Examples
    --------
    >>> parse_policy_spec("paper:assignment=energy:energy_weight=0.2").label
    'paper:assignment=energy:energy_weight=0.2'
    >>> parse_policy_spec("paper:assignment")
    Traceback (most recent call last):
    ...
    frontview.errors.PlanningError: policy 'paper:assignment': expected KEY=VALUE after ':', ...
    """
    name, options = split_policy_spec(text)
    return PolicyChoice(name, make_options(name, options))


def split_policy_spec(text: str) -> tuple[str, dict[str, Any]]:
    """``NAME[:KEY=VALUE...]`` as the name and the options given (not yet validated).

    ``NAME`` may also be a preset of the paper policy
    (:data:`frontview.policies.paper.PRESETS`: ``stable``, ``calm``,
    ``calm-open``, ``endurance``): its options, then those given after it.

    Examples
    --------
    >>> split_policy_spec("paper:assignment=energy:energy_weight=0.2")
    ('paper', {'assignment': 'energy', 'energy_weight': 0.2})
    >>> split_policy_spec("stable:group_patience=4")
    ('paper', {'hysteresis_distance': 0.3, 'group_hysteresis': 0.2, 'group_patience': 4})
    """
    from .paper import PRESETS

    name, options = _split(str(text))
    if name in PRESETS:
        name, preset = _split(PRESETS[name])
        options = {**preset, **options}
    elif name not in POLICIES:
        raise UnknownNameError(
            f"unknown policy {name!r} (choose from {', '.join(sorted(POLICIES))}, or a preset "
            f"of paper: {', '.join(sorted(PRESETS))})"
        )
    return name, options


def _split(text: str) -> tuple[str, dict[str, Any]]:
    import yaml

    name, *pairs = text.split(":")
    options: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise PlanningError(f"policy {text!r}: expected KEY=VALUE after ':', got {pair!r}")
        options[key] = yaml.safe_load(value) if value else ""
    return name, options


@dataclass(frozen=True)
class PolicyChoice:
    """A policy named in a scenario file or on the command line: ``kind`` and its options.

    Attributes
    ----------
    kind : str
        A registered name.
    options : object
        An instance of the policy's ``Options`` dataclass.
    """

    kind: str
    options: Any

    @property
    def label(self) -> str:
        """A short name for tables: the kind, with the options that differ from the defaults."""
        default = POLICIES.lookup(self.kind).Options()
        diff = [f"{f.name}={getattr(self.options, f.name)}" for f in fields(self.options)
                if getattr(self.options, f.name) != getattr(default, f.name)]
        return self.kind if not diff else f"{self.kind}:{':'.join(diff)}"

    @property
    def threshold(self) -> float:
        """The policy's evaluation threshold if it has one, else the paper's 0.5."""
        value = getattr(self.options, "threshold", None)
        return 0.5 if value is None else float(value)

    def build(self, context: PolicyContext) -> Policy:
        """The policy for ``context``."""
        policy: Policy = POLICIES.lookup(self.kind).from_context(context, self.options)
        return policy

    def to_dict(self) -> dict[str, Any]:
        """``{"kind": ..., **options}`` as in a scenario file."""
        return {"kind": self.kind, **{f.name: getattr(self.options, f.name)
                                      for f in fields(self.options)}}
