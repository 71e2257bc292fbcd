"""Robot bodies: unicycle kinematics with limits (pure, vectorised) and batteries.

A robot's body state is one row ``(x, y, heading, v, omega)`` of an ``(M, 5)``
array (metres, radians, m/s, rad/s); the pan camera's angle is kept apart, in
:mod:`frontview.controllers.pan`, because the paper points it independently of
the body.
"""

from __future__ import annotations

from .battery import Battery, energy_draw
from .unicycle import (
    HEADING,
    SPEED,
    STATE_WIDTH,
    TURN_RATE,
    UnicycleLimits,
    UnicycleStep,
    X,
    Y,
    initial_state,
    unicycle_step,
    wrap_angle,
)

__all__ = [
    "HEADING",
    "SPEED",
    "STATE_WIDTH",
    "TURN_RATE",
    "Battery",
    "UnicycleLimits",
    "UnicycleStep",
    "X",
    "Y",
    "energy_draw",
    "initial_state",
    "unicycle_step",
    "wrap_angle",
]
