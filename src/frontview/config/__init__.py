"""Plain parameter dataclasses read from scenario files; nothing here imports the runtime.

The simulation's own settings live here (:class:`SimConfig`, :class:`IdlePolicy`);
the other parameter objects live beside the code they parameterise, in modules
that import no simulator code: :class:`frontview.ViewSpec`,
:class:`frontview.dynamics.UnicycleLimits`, :class:`frontview.dynamics.Battery`,
:class:`frontview.bodies.PanCamera`, :class:`frontview.world.NavigationParams`,
the controllers' gains and the target motion models.
"""

from __future__ import annotations

from .faults import FAULT_KINDS, FaultEvent, FaultPlan
from .idle import DEFAULT_RADIUS, IDLE_POLICIES, IdlePolicy
from .sim import GOAL_MOTIONS, SimConfig

__all__ = [
    "DEFAULT_RADIUS",
    "FAULT_KINDS",
    "GOAL_MOTIONS",
    "IDLE_POLICIES",
    "FaultEvent",
    "FaultPlan",
    "IdlePolicy",
    "SimConfig",
]
