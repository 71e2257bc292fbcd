"""What a simulation looks like between two steps: :class:`SimState`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import FloatArray

__all__ = ["SimState"]


@dataclass(frozen=True, kw_only=True, repr=False)
class SimState:
    """A read-only snapshot of a :class:`~frontview.sim.Simulation` (M robots, K targets).

    The truth (``robots``, ``pan``, ``targets``) moves the world and scores the
    run; what the team decides with is what it believes (``believed``,
    ``estimates``). Code that acts for the team (an agent, a remote leader)
    should read only the beliefs.

    Attributes
    ----------
    t : float
        Simulated time, s.
    step_index : int
        Integration steps done (``t = step_index * dt``).
    robots : ndarray, shape (M, 5)
        True body states ``x, y, heading, v, omega``.
    pan : ndarray, shape (M,)
        Pan angles (world frame), rad.
    believed : ndarray, shape (M, 3)
        The robots' own pose estimates (the localizer's).
    energy : ndarray, shape (M,)
        Energy used so far, J.
    battery : ndarray, shape (M,)
        Share of the battery left, in [0, 1].
    available : ndarray of bool, shape (M,)
        False once a battery is empty.
    targets : ndarray, shape (K, 3)
        True target poses (NaN rows for targets not in S).
    present : ndarray of bool, shape (K,)
    estimates : ndarray, shape (K, 3)
        The latest planning step's target estimates (NaN for absent targets,
        and before the first plan).
    plan : object or None
        The policy's latest plan (a :class:`frontview.scheduling.Plan`).
    goals : ndarray, shape (M, 2)
        Current goals (NaN: none).
    observer : ndarray of int, shape (K,)
        Robot assigned to each target by the latest plan (-1: none).
    done : bool
        Whether the run has reached its duration.
    tracks : ndarray, shape (J, 3)
        With a tracker: the confirmed tracks' ``x, y, phi`` as of the last
        scan, what the team believes about the targets (J need not be K).
        Empty otherwise.
    track_ids : ndarray of int, shape (J,)
        Their identities.
    track_observer : ndarray of int, shape (J,)
        The robot the plan in force gave each track (-1: none, e.g. a track
        confirmed after the plan).
    """

    t: float
    step_index: int
    robots: FloatArray
    pan: FloatArray
    believed: FloatArray
    energy: FloatArray
    battery: FloatArray
    available: np.ndarray
    targets: FloatArray
    present: np.ndarray
    estimates: FloatArray
    plan: Any
    goals: FloatArray
    observer: np.ndarray
    done: bool
    tracks: FloatArray = field(default_factory=lambda: np.empty((0, 3)))
    track_ids: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    track_observer: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))

    def __post_init__(self) -> None:
        for value in vars(self).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    def __repr__(self) -> str:
        return (f"SimState(t={self.t:.3g} s, robots={len(self.robots)}, "
                f"targets present={int(self.present.sum())}, done={self.done})")
