"""Target motion models, each a :class:`MotionModel` registered by name in :data:`MOTION_MODELS`.

* ``"constant_velocity"``: :class:`ConstantVelocity` (the paper's Section V);
* ``"waypoints"``: :class:`Waypoints`, a polyline at constant speed;
* ``"random_walk"``: :class:`RandomWalk`, a correlated random walk, optionally in a box.

A target's facing angle is its direction of motion unless the model's
``facing`` is given.
"""

from __future__ import annotations

from .base import MotionModel, facing_from_velocity
from .constant_velocity import ConstantVelocity
from .random_walk import RandomWalk
from .registry import MOTION_MODELS, make_motion, register_motion
from .waypoints import Waypoints

__all__ = [
    "MOTION_MODELS",
    "ConstantVelocity",
    "MotionModel",
    "RandomWalk",
    "Waypoints",
    "facing_from_velocity",
    "make_motion",
    "register_motion",
]
