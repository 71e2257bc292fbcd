"""Scenario files: YAML validated into frozen dataclasses, and the built-in scenarios.

See :mod:`frontview.scenario.schema` for the format. Built-ins live in
``frontview/scenario/builtin/*.yaml`` inside the package (``paper-fig4`` and
``paper-fig6`` reproduce Section V of the paper). Reading a scenario imports
no simulation code; :mod:`frontview.scenario.build` (loaded on first use of
:func:`simulate`, :func:`build_simulation` or :func:`build_policy`) builds
the runtime from it.
"""

from __future__ import annotations

from typing import Any

from .io import builtin_names, builtin_text, load_scenario, parse_yaml
from .schema import RobotSpec, Scenario, parse_scenario

__all__ = [
    "RobotSpec",
    "Scenario",
    "build_policy",
    "build_simulation",
    "builtin_names",
    "builtin_text",
    "load_scenario",
    "parse_scenario",
    "parse_yaml",
    "simulate",
]

_BUILD = ("build_policy", "build_simulation", "simulate")


def __getattr__(name: str) -> Any:
    if name in _BUILD:
        from . import build

        return getattr(build, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
