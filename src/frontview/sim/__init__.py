"""The simulator: the paper's estimate-plan-track loop in time, and its :class:`Trace`.

Robots and targets are numbered from 0 in arrays and from 1 in plots and file
names (camera 1 is robot 0).
"""

from __future__ import annotations

from .estimator import Estimator, GroundTruth
from .simulator import GOAL_MOTIONS, SimConfig, Simulator
from .trace import TRACE_ARRAYS, Trace

__all__ = [
    "GOAL_MOTIONS",
    "TRACE_ARRAYS",
    "Estimator",
    "GroundTruth",
    "SimConfig",
    "Simulator",
    "Trace",
]
