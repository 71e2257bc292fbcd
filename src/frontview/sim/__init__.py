"""The simulator: the paper's estimate-plan-track loop in time, and its :class:`Trace`.

Robots and targets are numbered from 0 in arrays and from 1 in plots and file
names (camera 1 is robot 0). In a region S (:class:`frontview.world.Region`)
the simulator also navigates around obstacles, evaluates with occlusion and
the field of view, lets targets come and go (:mod:`~frontview.sim.visitors`)
and gives idle robots a policy (:mod:`~frontview.sim.world_mode`).
"""

from __future__ import annotations

from .estimator import Estimator, GroundTruth
from .simulator import GOAL_MOTIONS, SimConfig, Simulator
from .trace import TRACE_ARRAYS, Trace
from .visitors import ArrivalProcess, Traffic, Visitor, VisitorPaths, visitor_paths
from .world_mode import IDLE_POLICIES, IdlePolicy

__all__ = [
    "GOAL_MOTIONS",
    "IDLE_POLICIES",
    "TRACE_ARRAYS",
    "ArrivalProcess",
    "Estimator",
    "GroundTruth",
    "IdlePolicy",
    "SimConfig",
    "Simulator",
    "Trace",
    "Traffic",
    "Visitor",
    "VisitorPaths",
    "visitor_paths",
]
