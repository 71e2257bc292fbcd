"""Camera detections of the targets: truth in, unlabelled detections in each camera's frame out.

A camera sees a target when it is inside the field of view centred on the
camera's *actual* pan, within ``max_range``, in line of sight (in a world) and
the detector fires (``detection_prob``: dropouts). A detection is the target's
offset in the camera's frame plus isotropic Gaussian noise of standard
deviation ``position_sigma + range_sigma_slope * range``; the facing shows
with probability ``facing_prob``, with noise ``facing_sigma``. Clutter adds
false detections, uniform over each camera's sensed sector. The detections
are shuffled and carry no identity: placing them in the world with the
robots' *believed* poses, and associating them, is the tracker's job
(:mod:`frontview.perception.tracker`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from .._validate import FloatArray, as_matrix, check_view_limits, non_negative, positive
from ..errors import InputShapeError, ParameterError
from .base import SensorBase, register_sensor
from .measurements import CameraScan

__all__ = ["CameraSensor", "camera_scan"]


def _wrap(a: Any) -> Any:
    return np.remainder(np.asarray(a) + math.pi, 2.0 * math.pi) - math.pi


@register_sensor("camera")
@dataclass(frozen=True, kw_only=True)
class CameraSensor(SensorBase):
    """The team's cameras as target detectors (see the module docstring).

    Parameters
    ----------
    position_sigma : float
        Position noise at zero range, metres (default 0.03).
    range_sigma_slope : float
        Added position noise per metre of range (default 0.01).
    facing_sigma : float
        Facing noise when the facing shows, radians (default 0.15).
    detection_prob : float
        Probability a visible target is detected, in (0, 1] (default 0.9).
    facing_prob : float
        Probability a detection also gives the facing, in [0, 1] (default 0.7).
    max_range : float or None
        Sensing range, metres; None (default) unlimited.
    fov : float or None
        Field of view centred on the pan, radians in (0, 2 pi]; None (default)
        all around.
    clutter_rate : float
        Mean false detections per camera and scan (default 0); needs a
        finite ``max_range``.
    period : float or None
        Seconds between scans; None (default): one scan per planning step.
    fixed : tuple of (x, y, direction)
        Fixed cameras besides the team's (for example the rest of the team
        R_T, parked where they see the scene), surveyed exactly.

    Examples
    --------
    >>> CameraSensor(detection_prob=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: CameraSensor.detection_prob must be in (0, 1], got 0.0
    """

    role: ClassVar[str] = "targets"
    produces: ClassVar[type] = CameraScan

    position_sigma: float = 0.03
    range_sigma_slope: float = 0.01
    facing_sigma: float = 0.15
    detection_prob: float = 0.9
    facing_prob: float = 0.7
    max_range: float | None = None
    fov: float | None = None
    clutter_rate: float = 0.0
    period: float | None = None
    fixed: tuple[tuple[float, float, float], ...] = ()

    def __post_init__(self) -> None:
        positive("CameraSensor", "position_sigma", self.position_sigma)
        non_negative("CameraSensor", "range_sigma_slope", self.range_sigma_slope)
        positive("CameraSensor", "facing_sigma", self.facing_sigma)
        for name, lo_open in (("detection_prob", True), ("facing_prob", False)):
            v = getattr(self, name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and (
                (0.0 < v <= 1.0) if lo_open else (0.0 <= v <= 1.0))
            if not ok:
                raise ParameterError(
                    f"CameraSensor.{name} must be in {'(0' if lo_open else '[0'}, 1], got {v!r}")
        check_view_limits("CameraSensor", max_range=self.max_range, fov=self.fov,
                          clutter_rate=self.clutter_rate)
        if self.period is not None:
            positive("CameraSensor", "period", self.period)
        fixed = np.asarray(self.fixed, dtype=np.float64).reshape(-1, 3) if len(self.fixed) else (
            np.empty((0, 3)))
        if not np.all(np.isfinite(fixed)):
            raise ParameterError(f"CameraSensor.fixed must be finite poses, got {self.fixed!r}")
        object.__setattr__(self, "fixed", tuple(tuple(float(v) for v in p) for p in fixed))

    def sigma_at(self, distance: Any) -> FloatArray:
        """Position noise standard deviation at ``distance`` metres."""
        return self.position_sigma + self.range_sigma_slope * np.asarray(distance, dtype=float)

    def measure(self, t: float, truth: Any, rng: np.random.Generator, **context: Any) -> CameraScan:
        """A :class:`CameraScan` of the true targets ``(K, 3)`` (NaN rows: absent).

        Keyword context: ``cameras`` (M, 3) true ``(x, y, pan)`` of the team's
        cameras, ``active`` (M,) bool, ``world`` (a Region or None).
        """
        return camera_scan(t, context["cameras"], truth, self, rng,
                           active=context.get("active"), world=context.get("world"))


def camera_scan(
    t: float, cameras: Any, targets: Any, sensor: CameraSensor, rng: np.random.Generator, *,
    active: Any = None, world: Any = None,
) -> CameraScan:
    """Simulate one scan of the team's (and the fixed) cameras.

    Parameters
    ----------
    t : float
    cameras : array_like, shape (M, 3)
        True ``(x, y, pan)`` of the team's cameras.
    targets : array_like, shape (K, 3)
        True target poses; NaN rows (absent targets) are never seen.
    sensor : CameraSensor
    rng : numpy.random.Generator
        The draws have fixed shapes (cameras x targets), so the same seed gives
        the same noise whatever is visible.
    active : array_like of bool, shape (M,), optional
        Cameras that are on (default all).
    world : Region, optional
        Walls and obstacles block the view.

    Examples
    --------
    >>> scan = camera_scan(0.0, [[0.0, 0.0, 0.0]], [[2.0, 0.0, np.pi], [np.nan] * 3],
    ...                    CameraSensor(detection_prob=1.0, position_sigma=1e-9,
    ...                                 range_sigma_slope=0.0, facing_prob=1.0),
    ...                    np.random.default_rng(0))
    >>> scan.relative.round(6).tolist(), scan.source.tolist()  # 2 m straight ahead
    ([[2.0, 0.0]], [0])
    """
    team = as_matrix(cameras, "cameras", 3, min_width=True)[:, :3]
    tgt = np.asarray(targets, dtype=np.float64).reshape(-1, 3)
    n_team = team.shape[0]
    fixed = np.asarray(sensor.fixed, dtype=np.float64).reshape(-1, 3)
    cams = np.concatenate([team, fixed])
    on = np.ones(n_team, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    if on.shape != (n_team,):
        raise InputShapeError(f"active must have shape ({n_team},), got {on.shape}")
    on = np.concatenate([on, np.ones(fixed.shape[0], dtype=bool)])
    c, k = cams.shape[0], tgt.shape[0]
    present = np.isfinite(tgt[:, 0])
    safe = np.where(present[:, None], tgt, 0.0)
    dx = safe[None, :, 0] - cams[:, None, 0]
    dy = safe[None, :, 1] - cams[:, None, 1]
    dist = np.hypot(dx, dy)
    seen = on[:, None] & present[None, :]
    if sensor.max_range is not None:
        seen &= dist <= sensor.max_range
    if sensor.fov is not None:
        seen &= np.abs(_wrap(np.arctan2(dy, dx) - cams[:, None, 2])) <= 0.5 * sensor.fov
    fires = rng.random((c, k)) < sensor.detection_prob
    shows = rng.random((c, k)) < sensor.facing_prob
    noise = rng.standard_normal((c, k, 3))
    seen &= fires
    if world is not None and seen.any():
        from ..world.visibility import line_of_sight

        rows, cols = np.nonzero(seen)
        seen[rows, cols] = np.asarray(
            line_of_sight(cams[rows, :2], safe[cols, :2], world), dtype=bool)
    sig = sensor.sigma_at(dist)
    cos, sin = np.cos(cams[:, None, 2]), np.sin(cams[:, None, 2])
    bx = cos * dx + sin * dy + sig * noise[..., 0]
    by = -sin * dx + cos * dy + sig * noise[..., 1]
    face = np.where(shows, _wrap(safe[None, :, 2] - cams[:, None, 2]
                                 + sensor.facing_sigma * noise[..., 2]), np.nan)
    rows, cols = np.nonzero(seen)
    rel = np.stack([bx[rows, cols], by[rows, cols]], axis=-1)
    facing, sigma, cam, src = face[rows, cols], sig[rows, cols], rows, cols
    if sensor.clutter_rate > 0 and sensor.max_range is not None:
        counts = rng.poisson(sensor.clutter_rate, c) * on
        ccam = np.repeat(np.arange(c), counts)
        half = math.pi if sensor.fov is None else 0.5 * sensor.fov
        r = sensor.max_range * np.sqrt(rng.random(ccam.size))
        a = rng.uniform(-half, half, ccam.size)
        rel = np.concatenate([rel, np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)])
        facing = np.concatenate([facing, np.full(ccam.size, np.nan)])
        sigma = np.concatenate([sigma, sensor.sigma_at(r)])
        cam = np.concatenate([cam, ccam])
        src = np.concatenate([src, np.full(ccam.size, -1)])
    order = rng.permutation(cam.size)
    return CameraScan(
        time=float(t), relative=rel[order].reshape(-1, 2), facing=facing[order],
        sigma=sigma[order], facing_sigma=sensor.facing_sigma,
        camera=cam[order].astype(np.int64), n_team=n_team, fixed=fixed,
        fov=sensor.fov, max_range=sensor.max_range, source=src[order].astype(np.int64),
    )
