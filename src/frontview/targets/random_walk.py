"""A target wandering at constant speed with a randomly drifting heading, optionally in a box."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .._validate import FloatArray, non_negative, positive
from ..errors import ParameterError
from .base import MotionModel, check_angle, check_point, check_times, facing_from_velocity
from .registry import register_motion

__all__ = ["RandomWalk"]


def _fold(u: FloatArray, lo: float, hi: float) -> tuple[FloatArray, FloatArray]:
    """Reflect ``u`` into ``[lo, hi]`` (a triangle wave); returns position and velocity sign."""
    width = hi - lo
    phase = np.remainder(u - lo, 2.0 * width)
    forward = phase <= width
    return lo + np.where(forward, phase, 2.0 * width - phase), np.where(forward, 1.0, -1.0)


@register_motion
@dataclass(frozen=True, kw_only=True)
class RandomWalk(MotionModel):
    """Constant speed, heading a Brownian motion: a correlated random walk.

    Over a sampling interval ``dt`` the heading changes by
    ``turn_std * sqrt(dt) * N(0, 1)``; the target moves ``speed * dt`` along
    the heading at the interval's start. With ``bounds`` the path is reflected
    at the walls of the box (mirror folding of the free path, so a reflection
    flips the velocity component normal to the wall).

    Parameters
    ----------
    start : (float, float)
        Position at t = 0, m (inside ``bounds``).
    speed : float
        m/s, > 0.
    heading : float
        Initial direction of motion, radians; default 0.
    turn_std : float
        Heading diffusion, rad / sqrt(s), >= 0; default 0.5.
    bounds : ((xmin, ymin), (xmax, ymax)) or None
        Box the target stays in; default None (unbounded).
    facing : float or None
        Fixed facing angle, radians; default None (direction of motion).

    Examples
    --------
    With ``turn_std=0`` the walk is a straight line, reflected at ``x = 1``:

    >>> m = RandomWalk(start=(0.0, 0.0), speed=1.0, turn_std=0.0, bounds=((-2, -2), (1, 2)))
    >>> m.sample(np.array([0.0, 0.5, 1.5]), np.random.default_rng(0)).round(6)
    array([[ 0.      ,  0.      ,  0.      ],
           [ 0.5     ,  0.      ,  0.      ],
           [ 0.5     ,  0.      , -3.141593]])
    """

    name: ClassVar[str] = "random_walk"
    ANGLES: ClassVar[tuple[str, ...]] = ("heading", "turn_std", "facing")

    start: tuple[float, float]
    speed: float
    heading: float = 0.0
    turn_std: float = 0.5
    bounds: tuple[tuple[float, float], tuple[float, float]] | None = None
    facing: float | None = None

    def __post_init__(self) -> None:
        start = check_point("RandomWalk", "start", self.start)
        object.__setattr__(self, "start", start)
        positive("RandomWalk", "speed", self.speed)
        check_angle("RandomWalk", "heading", self.heading, optional=False)
        non_negative("RandomWalk", "turn_std", self.turn_std)
        check_angle("RandomWalk", "facing", self.facing, optional=True)
        if self.bounds is not None:
            try:
                lo_raw, hi_raw = self.bounds
            except (TypeError, ValueError):
                raise ParameterError(
                    f"RandomWalk.bounds must be ((xmin, ymin), (xmax, ymax)), got {self.bounds!r}"
                ) from None
            lo = check_point("RandomWalk", "bounds[0]", lo_raw)
            hi = check_point("RandomWalk", "bounds[1]", hi_raw)
            if not (lo[0] < hi[0] and lo[1] < hi[1]):
                raise ParameterError(f"RandomWalk.bounds must have min < max, got {self.bounds!r}")
            if not (lo[0] <= start[0] <= hi[0] and lo[1] <= start[1] <= hi[1]):
                raise ParameterError(
                    f"RandomWalk.start must lie inside bounds {(lo, hi)!r}, got {start!r}"
                )
            object.__setattr__(self, "bounds", (lo, hi))

    def sample(self, times: FloatArray, rng: np.random.Generator) -> FloatArray:
        """Poses at ``times``; see :meth:`MotionModel.sample`."""
        t = check_times(times)
        dt = np.diff(t)
        noise = rng.standard_normal(dt.size) * (self.turn_std * np.sqrt(dt))
        heading = self.heading + np.concatenate([[0.0], np.cumsum(noise)])
        cx, cy = np.cos(heading), np.sin(heading)
        x = self.start[0] + np.concatenate([[0.0], np.cumsum(self.speed * dt * cx[:-1])])
        y = self.start[1] + np.concatenate([[0.0], np.cumsum(self.speed * dt * cy[:-1])])
        # direction of motion over the interval that ends at each sample (the first: initial)
        mx = np.concatenate([cx[:1], cx[:-1]])
        my = np.concatenate([cy[:1], cy[:-1]])
        if self.bounds is not None:
            (x0, y0), (x1, y1) = self.bounds
            x, sx = _fold(x, x0, x1)
            y, sy = _fold(y, y0, y1)
            mx, my = mx * sx, my * sy
        out = np.empty((t.size, 3))
        out[:, 0], out[:, 1] = x, y
        out[:, 2] = facing_from_velocity(mx, my, self.facing)
        return out


