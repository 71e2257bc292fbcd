"""frontview: teams of mobile pan cameras that keep good, frontal views of moving targets.

Implements and extends Navarro-Serment, Dolan and Khosla, *Optimal Sensor
Placement for Cooperative Distributed Vision*: the evaluation model (eqs. 1-5),
optimal placement (eq. 4), and everything built on them.

The names below are loaded on first use, so ``import frontview`` (and the
command line's ``--help``) stays cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_EXPORTS = {
    "errors": ("FrontviewError", "InputShapeError", "NonFiniteError", "ParameterError",
               "PlanningError", "ScenarioError", "UnknownNameError"),
    "evaluation": ("ViewSpec", "e_dist", "e_facing", "evaluate", "evaluate_combined",
                   "evaluate_combined_gradient", "evaluate_gradient", "fits_in_fov"),
    "metrics": ("Metrics", "compute_metrics", "with_reference"),
    "optics": ("field_of_view", "focal_length_px", "image_fraction", "optimal_distance"),
    "placement": ("Placement", "PlacementBatch", "optimal_position", "optimal_positions"),
    "scenario": ("Scenario", "load_scenario", "simulate", "build_simulation"),
    "scheduling": ("Plan", "Planner", "group_targets"),
    "config": ("SimConfig",),
    "sim": ("Simulation", "SimState", "Trace"),
}
_WHERE = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = [
    "FrontviewError",
    "InputShapeError",
    "Metrics",
    "NonFiniteError",
    "ParameterError",
    "Placement",
    "PlacementBatch",
    "Plan",
    "Planner",
    "PlanningError",
    "Scenario",
    "ScenarioError",
    "SimConfig",
    "SimState",
    "Simulation",
    "Trace",
    "UnknownNameError",
    "ViewSpec",
    "__version__",
    "build_simulation",
    "compute_metrics",
    "e_dist",
    "e_facing",
    "evaluate",
    "evaluate_combined",
    "evaluate_combined_gradient",
    "evaluate_gradient",
    "field_of_view",
    "fits_in_fov",
    "focal_length_px",
    "group_targets",
    "image_fraction",
    "load_scenario",
    "optimal_distance",
    "optimal_position",
    "optimal_positions",
    "simulate",
    "with_reference",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))


if TYPE_CHECKING:  # for type checkers and editors: the same names, eagerly
    from .config import SimConfig
    from .errors import (
        FrontviewError,
        InputShapeError,
        NonFiniteError,
        ParameterError,
        PlanningError,
        ScenarioError,
        UnknownNameError,
    )
    from .evaluation import (
        ViewSpec,
        e_dist,
        e_facing,
        evaluate,
        evaluate_combined,
        evaluate_combined_gradient,
        evaluate_gradient,
        fits_in_fov,
    )
    from .metrics import Metrics, compute_metrics, with_reference
    from .optics import field_of_view, focal_length_px, image_fraction, optimal_distance
    from .placement import Placement, PlacementBatch, optimal_position, optimal_positions
    from .scenario import Scenario, build_simulation, load_scenario, simulate
    from .scheduling import Plan, Planner, group_targets
    from .sim import SimState, Simulation, Trace
