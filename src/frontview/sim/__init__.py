"""The simulation: the paper's estimate-plan-track loop in time, stepped from outside.

:class:`Simulation` owns the state and time (``reset``, ``step``, ``advance``,
``propose``, ``override``, ``state``); :class:`Recorder` appends its samples;
:class:`Trace` is the result. Robots and targets are numbered from 0 in
arrays and from 1 in plots and file names (camera 1 is robot 0). In a region
S (:class:`frontview.world.Region`) the simulation also navigates around
obstacles (:mod:`~frontview.sim.world_mode`) and evaluates with occlusion and
the field of view.
"""

from __future__ import annotations

from .recorder import Recorder
from .simulation import Overrides, Simulation
from .state import SimState
from .team import Team
from .trace import TRACE_ARRAYS, Trace

__all__ = [
    "TRACE_ARRAYS",
    "Overrides",
    "Recorder",
    "SimState",
    "Simulation",
    "Team",
    "Trace",
]
