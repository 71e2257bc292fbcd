"""Faults in a run: which robots are broken, blind or drifting at a time (:class:`FaultSchedule`).

The schedule turns a :class:`frontview.config.FaultPlan` (timed events and a
random breakdown rate) into per-robot masks. The simulation applies them to
the truth (a broken robot halts, a dark or blind camera sees nothing, a
drifting robot's belief moves away) and tells the policy only what the team
can observe: a broken robot is taken out once its heartbeat has been silent
for ``notice_after`` seconds; a failed camera is reported by its robot; a
blind camera and a drift are not reported at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import FloatArray
from ..config.faults import FaultEvent, FaultPlan
from ..errors import ParameterError

__all__ = ["FaultMasks", "FaultSchedule"]


@dataclass(frozen=True)
class FaultMasks:
    """The faults in force at one time, per robot (M robots).

    Attributes
    ----------
    broken : ndarray of bool
        Halted, camera dark, silent.
    dark : ndarray of bool
        Sees nothing (broken, failed camera or blind).
    unavailable : ndarray of bool
        What the team knows: broken and noticed, or a reported camera failure.
    drift : ndarray, shape (M, 2)
        Offset of each robot's belief from its localizer's estimate, m.
    """

    broken: np.ndarray
    dark: np.ndarray
    unavailable: np.ndarray
    drift: FloatArray


class FaultSchedule:
    """The events of a run: the plan's timed ones plus random breakdowns.

    Parameters
    ----------
    plan : FaultPlan
    n_robots : int
    duration : float
        Length of the run, s (random breakdowns are drawn up to it).
    rng : numpy.random.Generator
        The stream of the random breakdowns.

    Examples
    --------
    >>> plan = FaultPlan(events=(FaultEvent(kind="breakdown", robot=1, at=2.0),), notice_after=0.5)
    >>> sched = FaultSchedule(plan, 3, 10.0, np.random.default_rng(0))
    >>> m = sched.masks(2.2)
    >>> m.broken.tolist(), m.unavailable.tolist()
    ([False, True, False], [False, False, False])
    >>> sched.masks(2.5).unavailable.tolist()
    [False, True, False]
    """

    def __init__(self, plan: FaultPlan, n_robots: int, duration: float,
                 rng: np.random.Generator) -> None:
        events = list(plan.events)
        for e in events:
            if e.robot >= n_robots:
                raise ParameterError(f"faults: robot {e.robot} does not exist (the team has "
                                     f"{n_robots} robots, 0..{n_robots - 1})")
        if plan.breakdown_rate > 0:
            first = rng.exponential(1.0 / plan.breakdown_rate, size=n_robots)
            for robot in np.flatnonzero(first < duration):
                events.append(FaultEvent(kind="breakdown", robot=int(robot),
                                         at=float(first[robot])))
        self.events = tuple(sorted(events, key=lambda e: (e.at, e.robot)))
        self.plan, self.n_robots = plan, n_robots

    def masks(self, t: float) -> FaultMasks:
        """The masks at time ``t`` (s)."""
        m = self.n_robots
        broken, dark, unavailable = (np.zeros(m, dtype=bool) for _ in range(3))
        drift = np.zeros((m, 2))
        for e in self.events:
            if not e.active(t):
                continue
            if e.kind == "breakdown":
                broken[e.robot] = dark[e.robot] = True
                if t - e.at >= self.plan.notice_after - 1e-12:
                    unavailable[e.robot] = True
            elif e.kind == "camera":
                dark[e.robot] = unavailable[e.robot] = True
            elif e.kind == "blind":
                dark[e.robot] = True
            else:  # drift
                d = e.rate * (t - e.at)
                drift[e.robot] += d * np.array([np.cos(e.direction), np.sin(e.direction)])
        return FaultMasks(broken, dark, unavailable, drift)

    def to_list(self) -> list[dict[str, object]]:
        """The events of the run (timed and drawn), JSON-able, for the trace's metadata."""
        return [{"kind": e.kind, "robot": e.robot, "at": e.at, "until": e.until}
                for e in self.events]
