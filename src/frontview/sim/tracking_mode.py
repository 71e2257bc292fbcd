"""The simulator with a multi-target tracker: sensors -> tracker -> policy, then scoring.

With a tracker (:class:`frontview.perception.TrackerBase`, for example the
``"gnn"`` :class:`~frontview.perception.MultiTargetTracker`),
:class:`frontview.sim.Simulation` hands this module three jobs; without one
nothing here runs.

Sensing and tracking (:meth:`TrackingLoop.scan`)
    Every scan period the target sensor (the only reader of the truth, e.g.
    :class:`~frontview.sensors.CameraSensor`) turns the true targets and the
    cameras' true poses and actual pans into a
    :class:`~frontview.sensors.CameraScan`; the tracker places it in the world
    with the *believed* camera poses and their covariance (the localizer's:
    :class:`~frontview.sensors.Viewpoints`) and updates its tracks.

Deciding (:meth:`TrackingLoop.plan_inputs`, :meth:`TrackingLoop.planned`, :meth:`TrackingLoop.aims`)
    At a planning step the policy gets the K_est confirmed tracks ``(K_est, 3)``
    (predicted ``lead_time`` ahead), whose number may differ from the truth's;
    its ``observer()`` says which robot watches each track. When the plan in
    force watches no track (at the start, or once every target has left), the
    first scan with a confirmed track brings a plan at once, between planning
    steps (:meth:`TrackingLoop.first_tracks`). Between plans each
    pan camera aims at the centroid of its robot's tracks, predicted at
    constant velocity to the current step. A track that dies is no longer
    aimed at; one confirmed after the plan waits for the next plan.

Scoring (:meth:`TrackingLoop.score`, truth side)
    At every recorded sample the present true targets and the confirmed tracks
    (predicted to the sample time) are matched by the GOSPA assignment
    (:func:`frontview.perception.match_targets`: optimal, within the cut-off
    ``c``). **A true target counts as observed by robot r when the track
    matched to it is one the plan gave to r.** A target with no matched track,
    or matched to a track no robot watches (a track confirmed after the plan),
    is unobserved; a robot watching a false track observes nothing. The
    sample's GOSPA, the matched track of each target (its identity, for
    switches and purity) and the number of confirmed tracks go to the trace.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray, positive
from ..errors import ParameterError
from ..perception.gospa import match_targets
from ..perception.tracker import TrackSet
from ..sensors.measurements import Viewpoints

__all__ = ["TrackScoring", "TrackingLoop"]


@dataclass(frozen=True, kw_only=True)
class TrackScoring:
    """How tracks are scored against the truth: GOSPA's cut-off ``c`` (m) and order ``p``.

    ``c`` is also the largest distance at which a track stands for a true
    target (for the observer mapping). Defaults: ``c = 1`` m, ``p = 1``.

    Examples
    --------
    >>> TrackScoring(c=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: TrackScoring.c must be > 0, got 0.0
    """

    c: float = 1.0
    p: float = 1.0

    def __post_init__(self) -> None:
        positive("TrackScoring", "c", self.c)
        if not isinstance(self.p, (int, float)) or isinstance(self.p, bool) or self.p < 1:
            raise ParameterError(f"TrackScoring.p must be >= 1, got {self.p!r}")

    def to_dict(self) -> dict[str, float]:
        """JSON-able, with ``alpha`` (always 2)."""
        return {"c": float(self.c), "p": float(self.p), "alpha": 2.0}


class TrackingLoop:
    """The tracker's side of a run (see the module docstring).

    Parameters
    ----------
    sensor : SensorBase
        A target sensor (``role == "targets"``).
    tracker : TrackerBase
    scoring : TrackScoring
    scan_every : int
        Integration steps between scans.
    world : Region or None
        The team's map (line of sight to predicted tracks).
    lead_time : float
        Seconds ahead the policy's track poses are predicted.
    """

    def __init__(self, sensor: Any, tracker: Any, scoring: TrackScoring, scan_every: int,
                 world: Any, lead_time: float = 0.0) -> None:
        self.sensor, self.tracker, self.scoring = sensor, tracker, scoring
        self.scan_every, self.world, self.lead_time = int(scan_every), world, float(lead_time)
        self.reset(0)

    def reset(self, n_robots: int) -> None:
        """Start a run."""
        self.sensor.reset()
        self.tracker.reset()
        self.tracks = TrackSet.empty()
        self.plan_ids = np.empty(0, dtype=np.int64)  # the tracks of the plan in force
        self.plan_observer = np.empty(0, dtype=np.int64)
        self.n_robots = n_robots
        self.last_scan: Any = None

    # ------------------------------------------------------------ sensing (truth)

    def scan(self, t: float, targets: FloatArray, cameras: FloatArray, alive: np.ndarray,
             rng: np.random.Generator, believed_cameras: FloatArray,
             pose_covariance: FloatArray) -> None:
        """Sense the true ``targets`` (K, 3) from the ``cameras`` (M, 3), then track.

        Parameters
        ----------
        t : float
        targets : ndarray, shape (K, 3)
            True poses, NaN rows for absent targets (the sensor's input only).
        cameras : ndarray, shape (M, 3)
            True ``(x, y, pan)`` (the sensor's input only).
        alive : ndarray of bool, shape (M,)
        rng : numpy.random.Generator
        believed_cameras : ndarray, shape (M, 3)
            Believed ``(x, y, pan)``: what the tracker places detections with.
        pose_covariance : ndarray, shape (M, 3, 3)
        """
        scan = self.sensor.measure(t, targets, rng, cameras=cameras, active=alive,
                                   world=self.world)
        self.last_scan = scan
        # --- from here on: measurements and beliefs only
        n_fixed = scan.fixed.shape[0]
        views = Viewpoints(
            poses=np.concatenate([believed_cameras, scan.fixed]),
            covariance=np.concatenate([pose_covariance, np.zeros((n_fixed, 3, 3))]),
            active=np.concatenate([alive, np.ones(n_fixed, dtype=bool)]),
            world=self.world,
        )
        self.tracks = self.tracker.update(scan, views)

    # ------------------------------------------------------------ deciding (beliefs)

    def plan_inputs(self, t: float) -> tuple[FloatArray, TrackSet]:
        """The policy's targets ``(K_est, 3)``: confirmed tracks ``lead_time`` ahead."""
        conf = self.tracks.confirmed_tracks()
        return conf.poses(t + self.lead_time), conf

    def first_tracks(self) -> bool:
        """Whether the plan in force watches no track and the tracker now has confirmed ones.

        Then the simulator plans at once, between planning steps: with no
        target known there was nothing to plan, so the team starts as soon as
        it knows one (at the start of a run, or after every target had left).
        """
        return self.plan_ids.size == 0 and bool(self.tracks.confirmed.any())

    def same_tracks(self, conf: TrackSet) -> bool:
        """Whether ``conf`` holds the tracks of the plan in force, in order (for hysteresis)."""
        return bool(np.array_equal(conf.ids, self.plan_ids))

    def planned(self, conf: TrackSet, observer: Any) -> None:
        """Note the plan: ``observer`` (K_est,) is the robot of each track of ``conf``."""
        obs = np.asarray(observer, dtype=np.int64).reshape(-1)
        if obs.shape != conf.ids.shape:
            raise ParameterError(f"the plan's observer() must have {len(conf)} entries (one per "
                                 f"track), got {obs.shape}")
        self.plan_ids, self.plan_observer = conf.ids.copy(), obs

    def _current(self, t: float) -> tuple[FloatArray, np.ndarray]:
        """Confirmed track positions at ``t`` (J, 2) and the robot watching each (-1)."""
        conf = self.tracks.confirmed_tracks()
        pos = conf.positions(t)
        robot = np.full(len(conf), -1, dtype=np.int64)
        if self.plan_ids.size and len(conf):
            where = np.minimum(np.searchsorted(self.plan_ids, conf.ids), self.plan_ids.size - 1)
            known = self.plan_ids[where] == conf.ids
            robot[known] = self.plan_observer[where[known]]
        return pos, robot

    def watchers(self, t: float) -> np.ndarray:
        """The robot watching each confirmed track at ``t`` (J,), -1: none."""
        return self._current(t)[1]

    def aims(self, t: float, alive: np.ndarray) -> FloatArray:
        """Aim point of each robot ``(M, 2)``: its live tracks' centroid at ``t`` (NaN: none)."""
        pos, robot = self._current(t)
        ok = robot >= 0
        ok[ok] = alive[robot[ok]]
        m = self.n_robots
        idx = robot[ok]
        count = np.bincount(idx, minlength=m).astype(np.float64)
        with np.errstate(invalid="ignore", divide="ignore"):
            cx = np.bincount(idx, weights=pos[ok, 0], minlength=m) / count
            cy = np.bincount(idx, weights=pos[ok, 1], minlength=m) / count
        out = np.stack([cx, cy], axis=1)
        out[count == 0] = np.nan
        return out

    def goal_velocities(self, goals: FloatArray) -> FloatArray:
        """Mean estimated velocity of each robot's tracks ``(M, 2)`` (0 without a goal)."""
        conf = self.tracks.confirmed_tracks()
        _, robot = self._current(self.tracks.time)
        ok = robot >= 0
        m = self.n_robots
        count = np.maximum(np.bincount(robot[ok], minlength=m), 1)
        vel = conf.velocity[ok]
        out = np.stack([np.bincount(robot[ok], weights=vel[:, 0], minlength=m) / count,
                        np.bincount(robot[ok], weights=vel[:, 1], minlength=m) / count], axis=1)
        out[np.isnan(goals[:, 0])] = 0.0
        return out

    # ------------------------------------------------------------ scoring (truth)

    def score(self, t: float, targets: FloatArray) -> tuple[np.ndarray, np.ndarray, float,
                                                             FloatArray]:
        """Match the true ``targets`` (K, 3; NaN rows absent) to the tracks at ``t``.

        Returns
        -------
        observer : ndarray of int, shape (K,)
            The robot observing each true target (see the module docstring).
        target_track : ndarray of int, shape (K,)
            The identity of the track matched to each target, -1 for none.
        gospa : float
        estimate : ndarray, shape (K, 3)
            The matched track's pose, NaN where none.
        """
        conf = self.tracks.confirmed_tracks()
        pos, robot = self._current(t)
        rows, dist = match_targets(targets, pos, c=self.scoring.c, p=self.scoring.p)
        hit = rows >= 0
        target_track = np.where(hit, conf.ids[np.maximum(rows, 0)] if len(conf) else -1, -1)
        observer = np.where(hit, robot[np.maximum(rows, 0)] if len(conf) else -1, -1)
        estimate = np.full((targets.shape[0], 3), np.nan)
        if len(conf):
            estimate[hit, :2] = pos[rows[hit]]
            estimate[hit, 2] = conf.facing[rows[hit]]
        return observer.astype(np.int64), target_track.astype(np.int64), dist, estimate
