"""frontview: teams of mobile pan cameras that keep good, frontal views of moving targets.

Implements and extends Navarro-Serment, Dolan and Khosla, *Optimal Sensor
Placement for Cooperative Distributed Vision*: the evaluation model (eqs. 1-5),
optimal placement (eq. 4), and everything built on them.
"""

from __future__ import annotations

__version__ = "0.1.0"

from .errors import (
    FrontviewError,
    InputShapeError,
    NonFiniteError,
    PlanningError,
    ScenarioError,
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
from .metrics import Metrics, compute_metrics
from .optics import field_of_view, focal_length_px, image_fraction, optimal_distance
from .placement import Placement, PlacementBatch, optimal_position, optimal_positions
from .scenario import Scenario, load_scenario, simulate
from .scheduling import Plan, Planner, group_targets
from .sim import SimConfig, Simulator, Trace

__all__ = [
    "FrontviewError",
    "InputShapeError",
    "Metrics",
    "NonFiniteError",
    "Placement",
    "PlacementBatch",
    "Plan",
    "Planner",
    "PlanningError",
    "Scenario",
    "ScenarioError",
    "SimConfig",
    "Simulator",
    "Trace",
    "ViewSpec",
    "__version__",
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
]
