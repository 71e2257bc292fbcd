"""Scenario files: YAML validated into frozen dataclasses, and the built-in paper scenarios.

See :mod:`frontview.scenario.schema` for the format. Built-ins live in
``frontview/scenario/builtin/*.yaml`` inside the package (``paper-fig4`` and
``paper-fig6`` reproduce Section V of the paper).
"""

from __future__ import annotations

from .build import build_planner, build_simulator, simulate
from .io import builtin_names, builtin_text, load_scenario, parse_yaml
from .schema import PlannerOptions, RobotSpec, Scenario, parse_scenario

__all__ = [
    "PlannerOptions",
    "RobotSpec",
    "Scenario",
    "build_planner",
    "build_simulator",
    "builtin_names",
    "builtin_text",
    "load_scenario",
    "parse_scenario",
    "parse_yaml",
    "simulate",
]
