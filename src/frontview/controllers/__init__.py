"""Controllers: feedback laws that drive unicycle robots to their (moving) goals.

Every law is a :class:`Controller` registered by name in :data:`CONTROLLERS`
(the ``controller.kind`` of scenario files):

* ``"kanayama"``: :class:`TrackingController`, Kanayama's tracking law with
  feed-forward of the goal's velocity and a regulation fallback for still goals;
* ``"go_to_point"``: :class:`PointController`, the regulation law alone (a
  position controller, which lags behind moving goals);
* ``"pursuit"``: :class:`PursuitController`, velocity-vector pursuit (the
  goal's velocity plus a pull toward it, the axis turned onto that line).

:mod:`frontview.controllers.pan` points the pan cameras.
"""

from __future__ import annotations

from .base import Controller
from .pan import aim_points, pan_step
from .point import PointController, regulate
from .registry import CONTROLLERS, make_controller, register_controller
from .tracking import PursuitController, TrackingController

__all__ = [
    "CONTROLLERS",
    "Controller",
    "PointController",
    "PursuitController",
    "TrackingController",
    "aim_points",
    "make_controller",
    "pan_step",
    "register_controller",
    "regulate",
]
