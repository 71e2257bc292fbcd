"""Multi-target tracking from camera scans: track birth, confirmation, coasting and death.

:class:`MultiTargetTracker` (registered ``"gnn"``) is the target half of step 1
of the paper's loop when the team does not know the targets: it sees only
:class:`~frontview.sensors.CameraScan` objects (unlabelled detections in each
camera's frame) and the team's beliefs about its cameras
(:class:`~frontview.sensors.Viewpoints`), never the truth. Each scan:

1. **Predict** every track to the scan time (constant velocity,
   :func:`~frontview.perception.kalman.cv_predict`; facing random walk).
2. **Place** the detections in the world with the *believed* camera poses. A
   detection ``r`` (camera frame) of a camera believed at ``(p, theta)`` with
   pose covariance ``Sigma`` (the localizer's) is ``z = p + R(theta) r`` with
   covariance ``sigma^2 I + J Sigma J^T``, ``J = [I, dR/dtheta r]``: the
   observer's own uncertainty widens its detections, most across the line of
   sight of far ones.
3. **Associate** by global nearest neighbour
   (:func:`~frontview.perception.association.associate`): one-to-one within
   each camera, many-to-one across cameras (several cameras may see a
   target), gated at ``gate_probability``.
4. **Update** each track once with the information-weighted fusion of its
   detections (equal to the sequential updates for independent noise), and its
   facing with the facings seen, else with its direction of motion.
5. **Birth**: unassociated detections that lie within the gate of each other
   (from different cameras) are one new *tentative* track.
6. **Confirmation** (M of N): a tentative track with ``confirm_hits`` hits in
   its first ``confirm_window`` scans is *confirmed*; one that cannot make it
   is dropped. Only confirmed tracks reach the policy.
7. **Coasting and death**: a confirmed track without detections coasts on its
   prediction. It dies when it has been silent for ``delete_after`` seconds
   *while some active camera should have seen it* (inside a field of view, in
   range and, on the team's map, in line of sight, from the believed poses), or
   ``max_coast`` seconds in all, or its position uncertainty passes
   ``max_position_sigma``. A target hidden behind a wall or outside every
   camera's view keeps its track (and so its identity) until ``max_coast``,
   and is picked up again if it reappears inside the gate. A tentative track
   that lies inside the gate of a confirmed one is dropped (a duplicate).

Track identities are integers that are never reused within a run. Everything
is vectorised over tracks and detections; the only Python loops are over the
few steps of the update.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from scipy.sparse import csr_array
from scipy.sparse.csgraph import connected_components

from .._validate import FloatArray, non_negative, positive
from ..errors import ParameterError, ParameterTypeError
from ..sensors.measurements import CameraScan, Viewpoints
from .association import associate, default_gate
from .base import TrackerBase, register_tracker
from .dead_reckoning import wrap_angle
from .kalman import (
    _inv2,
    cv_predict,
    facing_from_velocity,
    facing_predict,
    facing_update,
    position_update,
)

__all__ = ["MultiTargetTracker", "TrackSet", "TrackerOptions", "place_detections"]


@dataclass(frozen=True, kw_only=True)
class TrackerOptions:
    """Settings of :class:`MultiTargetTracker` (see the module docstring).

    Parameters
    ----------
    accel_sigma : float
        White-noise acceleration, m/s^2 per sqrt(Hz) (default 0.3: people
        walking, turning now and then).
    facing_rate_sigma : float
        Facing random walk, rad per sqrt(s) (default 0.15).
    init_speed_sigma : float
        Speed uncertainty of a new track (born at rest), m/s (default 0.5).
    init_facing_sigma : float
        Facing uncertainty of a new track whose facing was not seen, rad
        (default pi).
    gate_probability : float
        Share of true detections the association gate keeps (default 0.999).
    exclusion_probability : float
        A detection no track took starts no track when it lies inside this
        (wider) gate of a confirmed track: it is an outlier of that target
        (default 1 - 1e-6).
    min_separation : float
        Two targets are never closer than this, m: a detection no track took
        starts no track this close to a confirmed track, and of two confirmed
        tracks this close (and inside the exclusion gate) the younger is dropped
        (default 0.15).
    confirm_hits, confirm_window : int
        M and N of the M-of-N confirmation (defaults 3 and 4 scans).
    delete_after : float
        Silence while in view before a confirmed track dies, s (default 1.5).
    max_coast : float
        Silence, in view or not, before a confirmed track dies, s (default 8).
    max_position_sigma : float
        A track whose position standard deviation (RMS of the axes) passes this
        dies, m (default 2).
    min_speed : float
        Below this estimated speed the direction of motion says nothing about
        the facing, m/s (default 0.05).
    facing_motion_sigma : float
        How far a walking target may face from its direction of motion, rad
        (default 0.2).
    lead_time : float
        Seconds ahead :meth:`TrackSet.poses` predicts for the planner (default 0).

    Examples
    --------
    >>> TrackerOptions(confirm_hits=5, confirm_window=4)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: TrackerOptions.confirm_hits must be in [1, confirm_window=4],
    got 5
    """

    accel_sigma: float = 0.3
    facing_rate_sigma: float = 0.15
    init_speed_sigma: float = 0.5
    init_facing_sigma: float = math.pi
    gate_probability: float = 0.999
    exclusion_probability: float = 1.0 - 1e-6
    min_separation: float = 0.15
    confirm_hits: int = 3
    confirm_window: int = 4
    delete_after: float = 1.5
    max_coast: float = 8.0
    max_position_sigma: float = 2.0
    min_speed: float = 0.05
    facing_motion_sigma: float = 0.2
    lead_time: float = 0.0

    def __post_init__(self) -> None:
        for name in ("accel_sigma", "facing_rate_sigma", "init_speed_sigma",
                     "init_facing_sigma", "facing_motion_sigma", "max_position_sigma",
                     "delete_after", "max_coast"):
            positive("TrackerOptions", name, getattr(self, name))
        non_negative("TrackerOptions", "min_speed", self.min_speed)
        non_negative("TrackerOptions", "min_separation", self.min_separation)
        ep = self.exclusion_probability
        if not isinstance(ep, float) or not self.gate_probability <= ep < 1.0:
            raise ParameterError(f"TrackerOptions.exclusion_probability must be in "
                                 f"[gate_probability, 1), got {ep!r}")
        non_negative("TrackerOptions", "lead_time", self.lead_time)
        gp = self.gate_probability
        if not isinstance(gp, float) or not 0.0 < gp < 1.0:
            raise ParameterError(f"TrackerOptions.gate_probability must be in (0, 1), got {gp!r}")
        n = self.confirm_window
        if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 16:
            raise ParameterError(f"TrackerOptions.confirm_window must be an int in [1, 16], "
                                 f"got {n!r}")
        m = self.confirm_hits
        if not isinstance(m, int) or isinstance(m, bool) or not 1 <= m <= n:
            raise ParameterError(f"TrackerOptions.confirm_hits must be in [1, confirm_window="
                                 f"{n}], got {m!r}")


@dataclass(frozen=True, repr=False)
class TrackSet:
    """The tracks after a scan (J tracks), as arrays.

    Attributes
    ----------
    time : float
        Time of the last scan, s.
    ids : ndarray of int, shape (J,)
        Track identities (never reused in a run), ascending.
    mean : ndarray, shape (J, 4)
        ``x, y, vx, vy``.
    covariance : ndarray, shape (J, 4, 4)
    facing : ndarray, shape (J,)
    facing_var : ndarray, shape (J,)
    confirmed : ndarray of bool, shape (J,)
    """

    time: float
    ids: np.ndarray
    mean: FloatArray
    covariance: FloatArray
    facing: FloatArray
    facing_var: FloatArray
    confirmed: np.ndarray

    def __len__(self) -> int:
        return int(self.ids.size)

    def __repr__(self) -> str:
        return (f"TrackSet(t={self.time:.4g}, tracks={len(self)}, "
                f"confirmed={int(self.confirmed.sum())})")

    @classmethod
    def empty(cls, time: float = -math.inf) -> TrackSet:
        """No tracks."""
        return cls(time, np.empty(0, dtype=np.int64), np.empty((0, 4)), np.empty((0, 4, 4)),
                   np.empty(0), np.empty(0), np.empty(0, dtype=bool))

    def select(self, rows: Any) -> TrackSet:
        """The tracks ``rows`` (a mask or indices)."""
        return TrackSet(self.time, self.ids[rows], self.mean[rows], self.covariance[rows],
                        self.facing[rows], self.facing_var[rows], self.confirmed[rows])

    def confirmed_tracks(self) -> TrackSet:
        """Only the confirmed tracks (what the policy sees)."""
        return self.select(self.confirmed)

    def positions(self, t: float | None = None) -> FloatArray:
        """Positions ``(J, 2)`` at constant velocity at time ``t`` (default the scan's)."""
        h = 0.0 if t is None else float(t) - self.time
        return self.mean[:, :2] + h * self.mean[:, 2:]

    def poses(self, t: float | None = None) -> FloatArray:
        """``(x, y, phi)`` ``(J, 3)`` predicted to time ``t`` (default the scan's)."""
        return np.column_stack([self.positions(t), self.facing])

    @property
    def velocity(self) -> FloatArray:
        """``(J, 2)`` estimated velocities."""
        return self.mean[:, 2:]


def place_detections(scan: CameraScan, views: Viewpoints) -> tuple[FloatArray, FloatArray,
                                                                   FloatArray, FloatArray]:
    """World positions, their covariances, facings and facing variances of a scan's detections.

    See step 2 of the module docstring.

    Returns
    -------
    z : ndarray, shape (N, 2)
    r : ndarray, shape (N, 2, 2)
    facing : ndarray, shape (N,)
        World-frame facing, NaN where not seen.
    facing_var : ndarray, shape (N,)

    Examples
    --------
    A camera believed at the origin looking along +y, heading variance 0.01,
    sees a target 2 m ahead: the heading error spreads across the line of
    sight (x), 0.01 * 2^2 = 0.04 m^2 on top of the sensor's 0.01:

    >>> from frontview.sensors import CameraScan, Viewpoints
    >>> scan = CameraScan(0.0, np.array([[2.0, 0.0]]), np.array([np.nan]), np.array([0.1]),
    ...                   0.1, np.array([0]), 1)
    >>> cov = np.diag([0.0, 0.0, 0.01])[None]
    >>> z, r, f, fv = place_detections(scan, Viewpoints(np.array([[0.0, 0.0, np.pi / 2]]), cov,
    ...                                                 np.array([True])))
    >>> z.round(9).tolist(), r[0].round(9).tolist()
    ([[0.0, 2.0]], [[0.05, 0.0], [0.0, 0.01]])
    """
    cam = scan.camera
    pose = views.poses[cam]
    sig = views.covariance[cam]
    th = pose[:, 2]
    c, s = np.cos(th), np.sin(th)
    rx, ry = scan.relative[:, 0], scan.relative[:, 1]
    wx, wy = c * rx - s * ry, s * rx + c * ry
    z = np.stack([pose[:, 0] + wx, pose[:, 1] + wy], axis=-1)
    # J = [I, dR/dtheta r] with dR/dtheta r = (-wy, wx)
    jac = np.zeros((cam.size, 2, 3))
    jac[:, 0, 0] = jac[:, 1, 1] = 1.0
    jac[:, 0, 2], jac[:, 1, 2] = -wy, wx
    r = np.einsum("nij,njk,nlk->nil", jac, sig, jac)
    r[:, 0, 0] += scan.sigma**2
    r[:, 1, 1] += scan.sigma**2
    facing = wrap_angle(scan.facing + th)
    facing_var = np.full(cam.size, scan.facing_sigma**2) + sig[:, 2, 2]
    return z, r, facing, facing_var


_POPCOUNT = np.array([bin(i).count("1") for i in range(1 << 16)], dtype=np.int64)


@register_tracker("gnn")
class MultiTargetTracker(TrackerBase):
    """Global-nearest-neighbour tracking with M-of-N birth and silence-based death.

    Parameters
    ----------
    options : TrackerOptions, optional
        Keyword arguments may be given instead (``MultiTargetTracker(confirm_hits=2)``).

    Examples
    --------
    One camera at the origin looking along +x sees a target 2 m ahead in
    three scans (no noise): the track is tentative after the first two and
    confirmed at the third (3 of 4); then the target is gone and the track
    coasts, silent in view, and dies at the scan ``delete_after`` = 1.5 s after
    its last detection:

    >>> from frontview.sensors import CameraScan, Viewpoints
    >>> views = Viewpoints(np.zeros((1, 3)), np.zeros((1, 3, 3)), np.array([True]))
    >>> def scan(t, n):
    ...     return CameraScan(t, np.tile([[2.0, 0.0]], (n, 1)), np.full(n, np.nan),
    ...                       np.full(n, 0.05), 0.1, np.zeros(n, dtype=int), 1)
    >>> trk = MultiTargetTracker()
    >>> [int(trk.update(scan(0.5 * i, 1), views).confirmed.sum()) for i in range(3)]
    [0, 0, 1]
    >>> [len(trk.update(scan(1.0 + 0.5 * i, 0), views)) for i in range(1, 4)]
    [1, 1, 0]
    """

    consumes: ClassVar[type] = CameraScan

    def __init__(self, options: TrackerOptions | None = None, **kwargs: Any) -> None:
        if options is not None and kwargs:
            raise ParameterError("give MultiTargetTracker options or keywords, not both")
        self.options = TrackerOptions(**kwargs) if options is None else options
        if not isinstance(self.options, TrackerOptions):
            raise ParameterTypeError(f"options must be TrackerOptions, got {self.options!r}")
        self._gate = default_gate(self.options.gate_probability)
        self._exclusion = default_gate(self.options.exclusion_probability)
        self.reset()

    def reset(self) -> None:
        """Forget all tracks; identities start again at 0."""
        self._set = TrackSet.empty()
        self._hits = np.empty(0, dtype=np.int64)
        self._age = np.empty(0, dtype=np.int64)
        self._silent = np.empty(0)
        self._last_hit = np.empty(0)
        self._next_id = 0
        self.last_assignment = np.empty(0, dtype=np.int64)
        self.births = self.deaths = 0

    def tracks(self) -> TrackSet:
        """The tracks as of the last scan."""
        return self._set

    # ------------------------------------------------------------------ the scan

    def update(self, scan: Any, views: Any) -> TrackSet:
        """Take in one scan (see the module docstring); returns the new :class:`TrackSet`."""
        if not isinstance(scan, CameraScan):
            raise ParameterTypeError(f"scan must be a CameraScan, got {type(scan).__name__}")
        if not isinstance(views, Viewpoints):
            raise ParameterTypeError(f"views must be Viewpoints, got {type(views).__name__}")
        if views.poses.shape[0] != scan.n_cameras:
            raise ParameterError(f"views must hold the scan's {scan.n_cameras} cameras, got "
                                 f"{views.poses.shape[0]}")
        op = self.options
        t = float(scan.time)
        ts = self._set
        if t < ts.time:
            raise ParameterError(f"scans must not go back in time: {t!r} after {ts.time!r}")
        dt = t - ts.time if len(ts) else 0.0
        mean, cov = cv_predict(ts.mean, ts.covariance, dt, op.accel_sigma)
        facing, fvar = facing_predict(ts.facing, ts.facing_var, dt, op.facing_rate_sigma)
        z, r, zf, zfv = place_detections(scan, views)
        assoc = associate(mean[:, :2], cov[:, :2, :2], z, r, scan.camera, gate=self._gate)
        trk = assoc.track
        self.last_assignment = trk.copy()
        hit_rows = trk >= 0
        j = len(ts)
        mean, cov, facing, fvar, hit = self._fuse(mean, cov, facing, fvar, z[hit_rows],
                                                  r[hit_rows], zf[hit_rows], zfv[hit_rows],
                                                  trk[hit_rows], j)
        observable = self._observable(mean[:, :2], views, scan)
        silent = np.where(hit, 0.0, self._silent + np.where(observable, dt, 0.0))
        last_hit = np.where(hit, t, self._last_hit)
        mask = (1 << op.confirm_window) - 1
        hits = ((self._hits << 1) | hit.astype(np.int64)) & mask
        age = self._age + 1
        confirmed = ts.confirmed | (_POPCOUNT[hits] >= op.confirm_hits)
        # births from the detections no track took, unless they are outliers of a track
        free = ~hit_rows & ~self._near(z, r, mean, cov, confirmed)
        b_mean, b_cov, b_face, b_fvar = self._births(z[free], r[free], zf[free], zfv[free],
                                                     scan.camera[free])
        n_new = b_mean.shape[0]
        ids = np.concatenate([ts.ids, self._next_id + np.arange(n_new, dtype=np.int64)])
        self._next_id += n_new
        self.births += n_new
        mean = np.concatenate([mean, b_mean])
        cov = np.concatenate([cov, b_cov])
        facing = np.concatenate([facing, b_face])
        fvar = np.concatenate([fvar, b_fvar])
        confirmed = np.concatenate([confirmed, np.full(n_new, op.confirm_hits <= 1)])
        hits = np.concatenate([hits, np.ones(n_new, dtype=np.int64)])
        age = np.concatenate([age, np.ones(n_new, dtype=np.int64)])
        silent = np.concatenate([silent, np.zeros(n_new)])
        last_hit = np.concatenate([last_hit, np.full(n_new, t)])
        keep = self._survivors(t, mean, cov, confirmed, age, silent, last_hit)
        self.deaths += int((~keep).sum())
        self._set = TrackSet(t, ids[keep], mean[keep], cov[keep], wrap_angle(facing[keep]),
                             fvar[keep], confirmed[keep])
        self._hits, self._age = hits[keep], age[keep]
        self._silent, self._last_hit = silent[keep], last_hit[keep]
        return self._set

    def _fuse(
        self, mean: FloatArray, cov: FloatArray, facing: FloatArray, fvar: FloatArray,
        z: FloatArray, r: FloatArray, zf: FloatArray, zfv: FloatArray, trk: np.ndarray, j: int,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, np.ndarray]:
        """Information-weighted fusion of each track's detections, then one update."""
        op = self.options
        w = _inv2(r) if len(trk) else np.empty((0, 2, 2))
        info = np.zeros((j, 2, 2))
        np.add.at(info, trk, w)
        wz = np.zeros((j, 2))
        np.add.at(wz, trk, np.einsum("nij,nj->ni", w, z))
        hit = np.bincount(trk, minlength=j) > 0
        safe = np.where(hit[:, None, None], info, np.eye(2))
        r_fused = _inv2(safe)
        z_fused = np.einsum("kij,kj->ki", r_fused, wz)
        mean, cov = position_update(mean, cov, z_fused, r_fused, hit)
        seen = np.isfinite(zf)
        wf = 1.0 / zfv[seen]
        innov = wrap_angle(zf[seen] - facing[trk[seen]])
        fsum = np.bincount(trk[seen], weights=wf, minlength=j)
        fin = np.bincount(trk[seen], weights=wf * innov, minlength=j)
        face_seen = fsum > 0
        fsafe = np.where(face_seen, fsum, 1.0)
        facing, fvar = facing_update(facing, fvar, facing + fin / fsafe, 1.0 / fsafe, face_seen)
        heading, hvar = facing_from_velocity(mean, cov)
        speed = np.hypot(mean[:, 2], mean[:, 3])
        moving = ~face_seen & (speed > op.min_speed)
        facing, fvar = facing_update(facing, fvar, heading,
                                     np.where(moving, hvar, 1.0) + op.facing_motion_sigma**2,
                                     moving)
        return mean, cov, facing, fvar, hit

    def _near(self, z: FloatArray, r: FloatArray, mean: FloatArray, cov: FloatArray,
              rows: np.ndarray) -> np.ndarray:
        """``(N,)`` bool: points ``z`` (cov ``r``) inside the exclusion zone of tracks ``rows``."""
        if not rows.any() or z.shape[0] == 0:
            return np.zeros(z.shape[0], dtype=bool)
        d2 = _pair_d2(z, r, mean[rows, :2], cov[rows, :2, :2])
        dist = np.hypot(z[:, None, 0] - mean[None, rows, 0], z[:, None, 1] - mean[None, rows, 1])
        return np.asarray(((d2 <= self._exclusion) | (dist <= self.options.min_separation))
                          .any(axis=1), dtype=bool)

    def _births(
        self, z: FloatArray, r: FloatArray, zf: FloatArray, zfv: FloatArray, camera: np.ndarray,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """New tentative tracks: one per cluster of gated detections from different cameras."""
        op = self.options
        n = z.shape[0]
        if n == 0:
            return np.empty((0, 4)), np.empty((0, 4, 4)), np.empty(0), np.empty(0)
        d2 = _pair_d2(z, r, z, r)
        link = (d2 <= self._gate) & (camera[:, None] != camera[None, :])
        _, label = connected_components(csr_array(link.astype(np.int8)), directed=False)
        g = int(label.max()) + 1
        w = _inv2(r)
        info = np.zeros((g, 2, 2))
        np.add.at(info, label, w)
        wz = np.zeros((g, 2))
        np.add.at(wz, label, np.einsum("nij,nj->ni", w, z))
        pos_cov = _inv2(info)
        mean = np.zeros((g, 4))
        mean[:, :2] = np.einsum("kij,kj->ki", pos_cov, wz)
        cov = np.zeros((g, 4, 4))
        cov[:, :2, :2] = pos_cov
        cov[:, 2, 2] = cov[:, 3, 3] = op.init_speed_sigma**2
        seen = np.isfinite(zf)
        fw = np.zeros(g)
        np.add.at(fw, label[seen], 1.0 / zfv[seen])
        # circular mean of the facings seen, weighted by their information
        fc = np.bincount(label[seen], weights=np.cos(zf[seen]) / zfv[seen], minlength=g)
        fs = np.bincount(label[seen], weights=np.sin(zf[seen]) / zfv[seen], minlength=g)
        has = fw > 0
        face = np.where(has, np.arctan2(fs, fc), 0.0)
        fvar = np.where(has, 1.0 / np.where(has, fw, 1.0), op.init_facing_sigma**2)
        return mean, cov, face, fvar

    def _observable(self, pos: FloatArray, views: Viewpoints, scan: CameraScan) -> np.ndarray:
        """``(J,)`` bool: some active camera should have seen a track at ``pos``."""
        j = pos.shape[0]
        if j == 0:
            return np.zeros(0, dtype=bool)
        cams = views.poses
        dx = pos[None, :, 0] - cams[:, None, 0]
        dy = pos[None, :, 1] - cams[:, None, 1]
        ok = np.repeat(np.asarray(views.active, dtype=bool)[:, None], j, axis=1)
        if scan.max_range is not None:
            ok &= np.hypot(dx, dy) <= scan.max_range
        if scan.fov is not None:
            ok &= np.abs(wrap_angle(np.arctan2(dy, dx) - cams[:, None, 2])) <= 0.5 * scan.fov
        if views.world is not None and ok.any():
            from ..world.visibility import line_of_sight

            rows, cols = np.nonzero(ok)
            ok[rows, cols] = np.asarray(line_of_sight(cams[rows, :2], pos[cols], views.world),
                                        dtype=bool)
        return np.asarray(ok.any(axis=0), dtype=bool)

    def _survivors(
        self, t: float, mean: FloatArray, cov: FloatArray, confirmed: np.ndarray,
        age: np.ndarray, silent: FloatArray, last_hit: FloatArray,
    ) -> np.ndarray:
        """Which tracks live on after this scan (see step 7 of the module docstring)."""
        op = self.options
        psig = np.sqrt(0.5 * (cov[:, 0, 0] + cov[:, 1, 1]))
        dead = confirmed & ((silent >= op.delete_after - 1e-9)
                            | (t - last_hit >= op.max_coast - 1e-9))
        dead |= psig > op.max_position_sigma
        dead |= ~confirmed & (age >= op.confirm_window)  # M of N is out of reach
        live = confirmed & ~dead
        if live.sum() > 1:  # two confirmed tracks on one target: the younger goes
            b = np.flatnonzero(live)
            d2 = _pair_d2(mean[b, :2], cov[b, :2, :2], mean[b, :2], cov[b, :2, :2])
            dist = np.hypot(mean[b, None, 0] - mean[None, b, 0],
                            mean[b, None, 1] - mean[None, b, 1])
            same = (d2 <= self._exclusion) & (dist <= op.min_separation)
            older = np.tri(b.size, k=-1, dtype=bool)  # rows come in age order (ids ascending)
            dead[b[(same & older).any(axis=1)]] = True
            live = confirmed & ~dead
        tentative = ~confirmed & ~dead
        if tentative.any():  # a tentative track on a confirmed one: a duplicate
            a = np.flatnonzero(tentative)
            dead[a[self._near(mean[a, :2], cov[a, :2, :2], mean, cov, live)]] = True
        return ~dead


def _pair_d2(za: FloatArray, ra: FloatArray, zb: FloatArray, rb: FloatArray) -> FloatArray:
    """Squared Mahalanobis distances ``(A, B)`` between points with covariances, pairwise."""
    d = za[:, None, :] - zb[None, :, :]
    s = ra[:, None] + rb[None, :]
    det = s[..., 0, 0] * s[..., 1, 1] - s[..., 0, 1] * s[..., 1, 0]
    return np.asarray((s[..., 1, 1] * d[..., 0] ** 2 - 2 * s[..., 0, 1] * d[..., 0] * d[..., 1]
                       + s[..., 0, 0] * d[..., 1] ** 2) / det, dtype=np.float64)
