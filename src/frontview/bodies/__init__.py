"""Robot bodies as strategies: how a robot moves under a command, within its limits.

* ``"unicycle"`` (:class:`UnicycleBody`, the default): a differential drive
  with speed, turn-rate and acceleration limits, driven by the team's
  tracking controller;
* ``"disc"`` (:class:`DiscBody`): a holonomic disc that moves at the commanded
  velocity at once.

:class:`PanCamera` holds the pan camera's own limits. A scenario chooses the
body for the whole team (``robot_defaults.body``) or per robot
(``robots[i].body``).
"""

from __future__ import annotations

from .base import BodyStep, RobotBody
from .camera import PanCamera
from .disc import DiscBody
from .registry import BODIES, make_body, register_body
from .unicycle import UnicycleBody, track_velocity

__all__ = [
    "BODIES",
    "BodyStep",
    "DiscBody",
    "PanCamera",
    "RobotBody",
    "UnicycleBody",
    "make_body",
    "register_body",
    "track_velocity",
]
