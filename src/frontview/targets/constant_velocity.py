"""A target moving in a straight line at constant velocity (the paper's Section V objects)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .._validate import FloatArray
from ..errors import ParameterError
from .base import MotionModel, check_angle, check_point, check_times, facing_from_velocity
from .registry import register_motion

__all__ = ["ConstantVelocity"]


@register_motion
@dataclass(frozen=True, kw_only=True)
class ConstantVelocity(MotionModel):
    """Straight-line motion ``p(t) = start + velocity * t``.

    Parameters
    ----------
    start : (float, float)
        Position at t = 0, m.
    velocity : (float, float)
        m/s; default still.
    facing : float or None
        Facing angle, radians; None (default) faces the direction of motion,
        which a still target does not have, so it must then be given.

    Examples
    --------
    >>> m = ConstantVelocity(start=(0.0, 1.0), velocity=(0.5, 0.0))
    >>> m.sample(np.array([0.0, 2.0]), np.random.default_rng(0))
    array([[0., 1., 0.],
           [1., 1., 0.]])
    >>> ConstantVelocity(start=(0.0, 0.0))
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: ConstantVelocity.facing must be given for a still target ...
    """

    name: ClassVar[str] = "constant_velocity"
    ANGLES: ClassVar[tuple[str, ...]] = ("facing",)

    start: tuple[float, float]
    velocity: tuple[float, float] = (0.0, 0.0)
    facing: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", check_point("ConstantVelocity", "start", self.start))
        vel = check_point("ConstantVelocity", "velocity", self.velocity)
        object.__setattr__(self, "velocity", vel)
        check_angle("ConstantVelocity", "facing", self.facing, optional=True)
        if self.facing is None and vel == (0.0, 0.0):
            raise ParameterError(
                "ConstantVelocity.facing must be given for a still target (velocity (0, 0))"
            )

    def sample(self, times: FloatArray, rng: np.random.Generator) -> FloatArray:
        """Poses at ``times``; see :meth:`MotionModel.sample`."""
        t = check_times(times)
        (x0, y0), (vx, vy) = self.start, self.velocity
        out = np.empty((t.size, 3))
        out[:, 0] = x0 + vx * t
        out[:, 1] = y0 + vy * t
        out[:, 2] = facing_from_velocity(np.asarray(vx), np.asarray(vy), self.facing)
        return out
