"""Faults a scenario can inject: :class:`FaultEvent` and :class:`FaultPlan` (plain data).

Kinds (each for one robot, from ``at`` until ``until``, or for good when
``until`` is None):

``breakdown``
    The robot stops at once, its camera goes dark and it stops reporting. The
    team notices only when its heartbeat has been silent for ``notice_after``
    seconds; until then the policy may still count on it.
``camera``
    The camera fails while the robot still drives and reports: it reports the
    failure, so the policy stops assigning it from the next planning step.
``blind``
    The camera sees nothing (glare, a covered lens) but the robot does not
    know: it is still assigned, and watches nothing.
``drift``
    The robot's localization drifts: its belief moves away from the truth at
    ``rate`` m/s in direction ``direction`` (radians).

Random faults: ``breakdown_rate`` (per robot per second) draws breakdowns
from a random stream of the run's seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ..errors import ParameterError

__all__ = ["FAULT_KINDS", "FaultEvent", "FaultPlan"]

FAULT_KINDS = ("breakdown", "camera", "blind", "drift")
"""What can fail (see the module docstring)."""


def _number(value: object) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


@dataclass(frozen=True, kw_only=True)
class FaultEvent:
    """One fault of one robot.

    Parameters
    ----------
    kind : {"breakdown", "camera", "blind", "drift"}
    robot : int
        Robot index (camera ``robot + 1`` in plots), >= 0.
    at : float
        Start time, s (>= 0).
    until : float or None
        End time, s (> ``at``); None: for good. A breakdown is always for good.
    rate : float
        Drift speed of the belief, m/s (>= 0; ``drift`` only); default 0.05.
    direction : float
        Direction of the drift, radians; default 0.

    Examples
    --------
    >>> FaultEvent(kind="camera", robot=1, at=2.0, until=5.0).until
    5.0
    >>> FaultEvent(kind="breakdown", robot=0, at=2.0, until=5.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: FaultEvent.until must be None for a breakdown ... got 5.0
    """

    #: fields given in degrees (``<name>_deg``) in scenario files
    ANGLES: ClassVar[tuple[str, ...]] = ("direction",)

    kind: str
    robot: int
    at: float
    until: float | None = None
    rate: float = 0.05
    direction: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise ParameterError(f"FaultEvent.kind must be one of {', '.join(FAULT_KINDS)}, "
                                 f"got {self.kind!r}")
        if not isinstance(self.robot, int) or isinstance(self.robot, bool) or self.robot < 0:
            raise ParameterError(f"FaultEvent.robot must be an int >= 0, got {self.robot!r}")
        if not _number(self.at) or self.at < 0:
            raise ParameterError(f"FaultEvent.at must be >= 0, got {self.at!r}")
        if self.until is not None:
            if self.kind == "breakdown":
                raise ParameterError("FaultEvent.until must be None for a breakdown (it is for "
                                     f"good), got {self.until!r}")
            if not _number(self.until) or self.until <= self.at:
                raise ParameterError(f"FaultEvent.until must be > at = {self.at!r}, "
                                     f"got {self.until!r}")
        if not _number(self.rate) or self.rate < 0:
            raise ParameterError(f"FaultEvent.rate must be >= 0, got {self.rate!r}")
        if not _number(self.direction):
            raise ParameterError(f"FaultEvent.direction must be finite, got {self.direction!r}")

    def active(self, t: float) -> bool:
        """Whether the fault is in force at time ``t``."""
        return t >= self.at and (self.until is None or t < self.until)


@dataclass(frozen=True, kw_only=True)
class FaultPlan:
    """The ``faults`` section: timed events, random breakdowns and how fast they are noticed.

    Parameters
    ----------
    events : tuple of FaultEvent
    breakdown_rate : float
        Random breakdowns per robot per second (>= 0); default 0.
    notice_after : float
        Heartbeat silence after which the team takes a robot for broken, s
        (>= 0); default 0.5 (one planning period of the paper's scenarios).

    Examples
    --------
    >>> FaultPlan(events=(FaultEvent(kind="breakdown", robot=0, at=6.0),)).notice_after
    0.5
    """

    events: tuple[FaultEvent, ...] = ()
    breakdown_rate: float = 0.0
    notice_after: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "events", tuple(self.events))
        if not all(isinstance(e, FaultEvent) for e in self.events):
            raise ParameterError("FaultPlan.events must be FaultEvent instances")
        for name in ("breakdown_rate", "notice_after"):
            value = getattr(self, name)
            if not _number(value) or value < 0:
                raise ParameterError(f"FaultPlan.{name} must be >= 0, got {value!r}")

    def to_dict(self) -> dict[str, object]:
        """A JSON-able description (for the trace's metadata)."""
        return {
            "events": [{"kind": e.kind, "robot": e.robot, "at": e.at, "until": e.until,
                        "rate": e.rate, "direction": e.direction} for e in self.events],
            "breakdown_rate": self.breakdown_rate, "notice_after": self.notice_after,
        }
