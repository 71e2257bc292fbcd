"""Scores of a run from its trace: the summary numbers of ``metrics.json``
(:mod:`~frontview.metrics.scores`) and the reference quantities the plots compare
against (:mod:`~frontview.metrics.reference`: the single-camera best view)."""

from __future__ import annotations

from .reference import MAX_TARGETS, single_camera_reference, with_reference
from .scores import (
    LIFETIME_LEVEL,
    LIFETIME_WINDOW,
    ClearanceBreaches,
    Lifetime,
    Metrics,
    clearance_breaches,
    compute_metrics,
    first_good_view,
    min_target_distance,
    robot_heading_rmse,
    robot_position_rmse,
    target_facing_rmse,
    target_position_rmse,
    team_lifetime,
    windowed_coverage,
)
from .tracking import identity_switches, time_to_track, track_purity, tracking_scores

__all__ = [
    "LIFETIME_LEVEL",
    "LIFETIME_WINDOW",
    "MAX_TARGETS",
    "ClearanceBreaches",
    "Lifetime",
    "Metrics",
    "clearance_breaches",
    "compute_metrics",
    "first_good_view",
    "identity_switches",
    "min_target_distance",
    "robot_heading_rmse",
    "robot_position_rmse",
    "single_camera_reference",
    "target_facing_rmse",
    "target_position_rmse",
    "team_lifetime",
    "time_to_track",
    "track_purity",
    "tracking_scores",
    "windowed_coverage",
    "with_reference",
]
