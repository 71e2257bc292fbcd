"""Time and recording settings of a simulation: :class:`SimConfig` (plain data)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._validate import positive
from ..errors import ParameterError

__all__ = ["GOAL_MOTIONS", "MAX_STEPS", "SimConfig"]

MAX_STEPS = 10**8
"""Most integration steps a run (and a planning period) may have: a bound on its memory
and time, checked before anything is allocated."""

GOAL_MOTIONS = ("hold", "extrapolate")
"""How goals move between planning steps: ``hold`` keeps a goal where the
policy put it until the next plan (a position set-point every ``dT``, as the
paper's robots received); ``extrapolate`` moves it with the mean velocity of
its targets' estimates and feeds that velocity forward to the controller."""


@dataclass(frozen=True, kw_only=True)
class SimConfig:
    """Time and recording settings of a simulation.

    Parameters
    ----------
    duration : float
        Simulated time, s; a whole number of steps ``dt``.
    dt : float
        Integration step, s; default 0.02.
    plan_dt : float
        The paper's ``dT``: time between planning steps, s, a whole multiple
        of ``dt``; default 0.5.
    goal_motion : {"hold", "extrapolate"}
        How goals move between planning steps; default ``"extrapolate"``.
    record_every : int
        Record every n-th integration step (and the last); default 1.
    single_camera_max_targets : int
        Compute :attr:`Trace.single_camera_best` only for up to this many
        targets (its cost grows with K^2 per sample); default 8.

    Examples
    --------
    >>> SimConfig(duration=10.0, dt=0.02, plan_dt=0.5).steps_per_plan
    25
    >>> SimConfig(duration=10.0, dt=0.02, plan_dt=0.25)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: SimConfig.plan_dt must be a whole multiple of dt = 0.02, ...
    """

    duration: float
    dt: float = 0.02
    plan_dt: float = 0.5
    goal_motion: str = "extrapolate"
    record_every: int = 1
    single_camera_max_targets: int = 8

    def __post_init__(self) -> None:
        positive("SimConfig", "duration", self.duration)
        positive("SimConfig", "dt", self.dt)
        positive("SimConfig", "plan_dt", self.plan_dt)
        for name in ("duration", "plan_dt"):  # a bounded run: memory and time grow with steps
            steps = getattr(self, name) / self.dt
            if not math.isfinite(steps) or steps > MAX_STEPS:
                raise ParameterError(
                    f"SimConfig.{name} must be at most {MAX_STEPS:.0e} steps of dt = "
                    f"{self.dt!r}, got {getattr(self, name)!r}")
        if not _whole(self.plan_dt / self.dt):
            raise ParameterError(
                f"SimConfig.plan_dt must be a whole multiple of dt = {self.dt!r}, "
                f"got {self.plan_dt!r}"
            )
        if not _whole(self.duration / self.dt):
            raise ParameterError(
                f"SimConfig.duration must be a whole multiple of dt = {self.dt!r}, "
                f"got {self.duration!r}"
            )
        if self.goal_motion not in GOAL_MOTIONS:
            raise ParameterError(
                f"SimConfig.goal_motion must be one of {GOAL_MOTIONS}, got {self.goal_motion!r}"
            )
        for name in ("record_every", "single_camera_max_targets"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ParameterError(f"SimConfig.{name} must be an int >= 1, got {value!r}")

    @property
    def n_steps(self) -> int:
        """Integration steps in the run."""
        return round(self.duration / self.dt)

    @property
    def steps_per_plan(self) -> int:
        """Integration steps per planning step."""
        return round(self.plan_dt / self.dt)


def _whole(ratio: float) -> bool:
    if not math.isfinite(ratio):
        return False
    return ratio >= 1 - 1e-9 and abs(ratio - round(ratio)) <= 1e-9 * max(1.0, ratio)
