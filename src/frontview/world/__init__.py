"""The region S and what it changes: occlusion, constrained placement, navigation.

The paper's S is "a finite two-dimensional spatial region, with entrances and
exits" (Section II); its further work (Section VI) asks for obstacles in the
evaluation, navigation with collision avoidance, and learning the most
transited paths. This subpackage provides them as pure functions and small
classes the simulator composes:

* :mod:`~frontview.world.region`: :class:`Region` (polygon, obstacles, doorways).
* :mod:`~frontview.world.visibility`: line of sight, :class:`Viewsheds`,
  occlusion-aware evaluation, field of view at a pan angle.
* :mod:`~frontview.world.placement`: eq. (4) restricted to free, visible points.
* :mod:`~frontview.world.roadmap`: shortest paths on a visibility graph.
* :mod:`~frontview.world.avoidance`: reciprocal collision avoidance.
* :mod:`~frontview.world.navigation`: path following + avoidance for a team.
* :mod:`~frontview.world.occupancy`: where targets go, and where idle robots wait.
"""

from __future__ import annotations

from .avoidance import safe_velocities
from .navigation import NavigationParams, Navigator, preferred_velocities
from .occupancy import OccupancyMap
from .placement import optimal_position_in, optimal_positions_in
from .region import Portal, Region
from .roadmap import Path, Roadmap
from .visibility import (
    Viewsheds,
    evaluate_combined_visible,
    evaluate_in_view,
    evaluate_visible,
    in_field_of_view,
    line_of_sight,
)

__all__ = [
    "NavigationParams",
    "Navigator",
    "OccupancyMap",
    "Path",
    "Portal",
    "Region",
    "Roadmap",
    "Viewsheds",
    "evaluate_combined_visible",
    "evaluate_in_view",
    "evaluate_visible",
    "in_field_of_view",
    "line_of_sight",
    "optimal_position_in",
    "optimal_positions_in",
    "preferred_velocities",
    "safe_velocities",
]
