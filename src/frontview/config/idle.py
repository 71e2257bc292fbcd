"""What released robots do in a world: :class:`IdlePolicy` (plain data).

``stop``: a released robot holds the position where it was released (it
still gives way to others). ``busy-paths``: the paper's "learning about the
most transited paths in the region, so that the sensors would gravitate
towards high-target-density areas" (Section VI): released robots wait at the
waiting spots of an occupancy map of the target estimates
(:class:`frontview.world.OccupancyMap`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .._validate import non_negative, positive
from ..errors import ParameterError, ParameterTypeError

__all__ = ["DEFAULT_RADIUS", "IDLE_POLICIES", "IdlePolicy"]

DEFAULT_RADIUS = 0.05
"""Robot radius without a ``navigation`` setting, m: half the diagonal of a 7 cm Millibot."""

IDLE_POLICIES = ("stop", "busy-paths")
"""What released robots do in a world (see the module docstring)."""

@dataclass(frozen=True, kw_only=True)
class IdlePolicy:
    """What robots without a task do (see the module docstring).

    Parameters
    ----------
    kind : {"stop", "busy-paths"}
        Default ``"stop"``.
    cell : float
        Occupancy grid cell, m (> 0); default 0.5.
    decay : float
        Factor on the old counts at every planning step, in (0, 1]; default 1
        (remember everything).
    min_spacing : float or None
        Least distance between two waiting spots, m; default ``d_opt``.
    warmup : int
        Target estimates the map must hold before robots are sent to it (>= 0);
        default 10.

    Examples
    --------
    >>> IdlePolicy(kind="busy-paths", cell=0.25)
    IdlePolicy(kind='busy-paths', cell=0.25, decay=1.0, min_spacing=None, warmup=10)
    >>> IdlePolicy(kind="wander")
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: IdlePolicy.kind must be one of ('stop', 'busy-paths'), got ...
    """

    kind: str = "stop"
    cell: float = 0.5
    decay: float = 1.0
    min_spacing: float | None = None
    warmup: int = 10

    def __post_init__(self) -> None:
        if self.kind not in IDLE_POLICIES:
            raise ParameterError(
                f"IdlePolicy.kind must be one of {IDLE_POLICIES}, got {self.kind!r}"
            )
        positive("IdlePolicy", "cell", self.cell)
        positive("IdlePolicy", "decay", self.decay)
        if self.decay > 1:
            raise ParameterError(f"IdlePolicy.decay must be in (0, 1], got {self.decay!r}")
        if self.min_spacing is not None:
            positive("IdlePolicy", "min_spacing", self.min_spacing)
        if not isinstance(self.warmup, int) or isinstance(self.warmup, bool):
            raise ParameterTypeError(f"IdlePolicy.warmup must be an int, got {self.warmup!r}")
        non_negative("IdlePolicy", "warmup", self.warmup)
