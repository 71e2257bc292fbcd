"""A target walking a polyline of waypoints at constant speed, once or in a loop."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .._validate import FloatArray, positive
from ..errors import ParameterError, ParameterTypeError
from .base import MotionModel, check_angle, check_point, check_times, facing_from_velocity
from .registry import register_motion

__all__ = ["Waypoints"]


@register_motion
@dataclass(frozen=True, kw_only=True)
class Waypoints(MotionModel):
    """Constant-speed motion along the segments between ``points``.

    The target starts at ``points[0]`` at t = 0. Without ``loop`` it stops at
    the last point (still facing along the last segment); with ``loop`` it
    walks back to the first point and round again. Facing is the current
    segment's direction unless ``facing`` is given.

    Parameters
    ----------
    points : sequence of (float, float)
        At least two waypoints, m; consecutive points must differ.
    speed : float
        m/s, > 0.
    loop : bool
        Default False.
    facing : float or None
        Fixed facing angle, radians; default None (direction of motion).

    Examples
    --------
    Along +x for 1 m, then +y; at 0.5 m/s the corner is reached at t = 2 s:

    >>> m = Waypoints(points=((0, 0), (1, 0), (1, 1)), speed=0.5)
    >>> m.sample(np.array([1.0, 3.0, 10.0]), np.random.default_rng(0)).round(6)
    array([[0.5     , 0.      , 0.      ],
           [1.      , 0.5     , 1.570796],
           [1.      , 1.      , 1.570796]])
    """

    name: ClassVar[str] = "waypoints"
    ANGLES: ClassVar[tuple[str, ...]] = ("facing",)

    points: tuple[tuple[float, float], ...]
    speed: float
    loop: bool = False
    facing: float | None = None

    def __post_init__(self) -> None:
        try:
            raw = list(self.points)
        except TypeError:
            raw = []
        pts = tuple(check_point("Waypoints", f"points[{i}]", p) for i, p in enumerate(raw))
        if len(pts) < 2:
            raise ParameterError(
                f"Waypoints.points must hold at least 2 points, got {self.points!r}"
            )
        arr = np.asarray(pts + ((pts[0],) if self.loop else ()))
        lengths = np.hypot(*np.diff(arr, axis=0).T)
        if np.any(lengths == 0):
            i = int(np.argmax(lengths == 0))
            raise ParameterError(f"Waypoints.points[{i}] and the next point coincide: {pts[i]!r}")
        object.__setattr__(self, "points", pts)
        positive("Waypoints", "speed", self.speed)
        if not isinstance(self.loop, bool):
            raise ParameterTypeError(f"Waypoints.loop must be a bool, got {self.loop!r}")
        check_angle("Waypoints", "facing", self.facing, optional=True)

    def sample(self, times: FloatArray, rng: np.random.Generator) -> FloatArray:
        """Poses at ``times``; see :meth:`MotionModel.sample`."""
        t = check_times(times)
        pts = np.asarray(self.points + ((self.points[0],) if self.loop else ()))
        seg = np.diff(pts, axis=0)  # (S, 2)
        lengths = np.hypot(seg[:, 0], seg[:, 1])
        starts = np.concatenate([[0.0], np.cumsum(lengths)])  # (S + 1,)
        total = starts[-1]
        s = self.speed * t
        s = np.remainder(s, total) if self.loop else np.minimum(s, total)
        i = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(seg) - 1)
        frac = (s - starts[i]) / lengths[i]
        out = np.empty((t.size, 3))
        out[:, :2] = pts[i] + frac[:, None] * seg[i]
        out[:, 2] = facing_from_velocity(seg[i, 0], seg[i, 1], self.facing)
        return out
