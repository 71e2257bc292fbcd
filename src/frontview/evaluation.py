"""The paper's evaluation model, eqs. (1)-(5), array-first.

A camera at ``(x, y)`` looks at a target with pose ``(x, y, phi)``. With the
camera aimed at the target (``theta_r = theta_aim``, eq. 4), the geometry needs
only the offset ``d = camera - target``: its length ``r`` and the cosine ``c``
between ``d`` and the direction the target should face the camera,
``psi = phi + facing_offset``. Then ``cos(theta_aim - psi) = -c`` and

* eq. (1): ``E_dist = exp(-0.5 * ((r - d_opt) / sigma) ** 2)``
* eq. (2): ``E_facing = 0.5 * (1 - cos(theta_aim - phi - facing_offset)) = 0.5 * (1 + c)``
* eq. (3): ``E = E_dist * E_facing``
* eq. (5): ``E_combined = prod_k E_k`` (one camera, all targets of a group).

Angles are radians, lengths in any consistent unit (metres in the simulator).
"""

from __future__ import annotations

import math
from dataclasses import KW_ONLY, dataclass
from typing import Any

import numpy as np

from ._validate import MAX_COORDINATE, FloatArray, as_points, finite, positive, scalar_or_array
from .errors import ParameterError

__all__ = [
    "MAX_SIGMA_RATIO",
    "MIN_D_OPT",
    "MIN_SIGMA_RATIO",
    "ViewSpec",
    "e_dist",
    "e_facing",
    "evaluate",
    "evaluate_combined",
    "evaluate_combined_gradient",
    "evaluate_gradient",
    "fits_in_fov",
]

TWO_PI = 2.0 * math.pi

MIN_D_OPT = 1e-6
"""Smallest ``d_opt``; the largest is :data:`frontview._validate.MAX_COORDINATE` (1e9)."""
MIN_SIGMA_RATIO = 1e-6
"""Smallest ``sigma / d_opt``: a distance Gaussian a millionth of the distance wide."""
MAX_SIGMA_RATIO = 1e6
"""Largest ``sigma / d_opt``: beyond it eq. (1) is flat over any scene."""


@dataclass(frozen=True)
class ViewSpec:
    """Parameters of the evaluation function (Section IV.A).

    Parameters
    ----------
    d_opt : float
        Optimal camera-target distance, m, eq. (1); in ``[1e-6, 1e9]``
        (:data:`MIN_D_OPT`, :data:`~frontview._validate.MAX_COORDINATE`). See
        :func:`frontview.optics.optimal_distance` to derive it from a camera.
    sigma : float
        Width of the distance Gaussian, m, eq. (1); > 0, with ``sigma / d_opt`` in
        ``[1e-6, 1e6]`` (:data:`MIN_SIGMA_RATIO`, :data:`MAX_SIGMA_RATIO`), the
        domain in which eqs. (1)-(5), their gradients and the placement's Newton
        steps stay in floating-point range.
    facing_offset : float, optional
        Desired angle between the target's facing direction and the direction
        from target to camera, radians. 0 (default) is the paper's frontal view,
        ``pi/2`` a profile view of the target's left side.
    fov : float or None, optional
        Horizontal field of view in radians, in (0, 2*pi]. Only matters when one
        camera watches several targets (eq. 5): all must fit in one image.
        None means unlimited.
    max_range : float or None, optional
        Range, m: targets farther than this get E = 0. None means unlimited.

    Examples
    --------
    >>> ViewSpec(2.0, 0.4)
    ViewSpec(d_opt=2.0, sigma=0.4, facing_offset=0.0, fov=None, max_range=None)
    >>> ViewSpec(2.0, -0.4)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: ViewSpec.sigma must be > 0, got -0.4
    >>> ViewSpec(2.0, 1e-155)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: ViewSpec.sigma must be in [2e-06, 2e+06] (1e-06 to 1e+06 ...
    """

    d_opt: float
    sigma: float
    _: KW_ONLY
    facing_offset: float = 0.0
    fov: float | None = None
    max_range: float | None = None

    def __post_init__(self) -> None:
        positive("ViewSpec", "d_opt", self.d_opt)
        positive("ViewSpec", "sigma", self.sigma)
        if not MIN_D_OPT <= self.d_opt <= MAX_COORDINATE:
            raise ParameterError(
                f"ViewSpec.d_opt must be in [{MIN_D_OPT:g}, {MAX_COORDINATE:g}], "
                f"got {self.d_opt!r}"
            )
        lo, hi = MIN_SIGMA_RATIO * self.d_opt, MAX_SIGMA_RATIO * self.d_opt
        if not lo <= self.sigma <= hi:
            raise ParameterError(
                f"ViewSpec.sigma must be in [{lo:g}, {hi:g}] ({MIN_SIGMA_RATIO:g} to "
                f"{MAX_SIGMA_RATIO:g} times d_opt), got {self.sigma!r}"
            )
        finite("ViewSpec", "facing_offset", self.facing_offset)
        if self.fov is not None:
            positive("ViewSpec", "fov", self.fov)
            if self.fov > TWO_PI + 1e-12:
                raise ParameterError(f"ViewSpec.fov must be in (0, 2*pi], got {self.fov!r}")
        if self.max_range is not None:
            positive("ViewSpec", "max_range", self.max_range)

    @property
    def reach(self) -> float:
        """Distance beyond which E is negligible (< 1.2e-4): ``d_opt + 4.25 sigma``."""
        reach = self.d_opt + 4.25 * self.sigma
        return reach if self.max_range is None else min(reach, self.max_range)


def _geometry(cameras: Any, targets: Any, spec: ViewSpec) -> tuple[FloatArray, ...]:
    """Broadcast offsets: returns ``dx, dy, r, c, fx, fy`` (``c`` is 0 where r == 0)."""
    cam = as_points(cameras, "cameras", 2)
    tgt = as_points(targets, "targets", 3)
    dx = cam[..., 0] - tgt[..., 0]
    dy = cam[..., 1] - tgt[..., 1]
    psi = tgt[..., 2] + spec.facing_offset
    fx, fy = np.cos(psi), np.sin(psi)
    r = np.hypot(dx, dy)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(r > 0, (dx * fx + dy * fy) / r, -1.0)
    return dx, dy, r, c, fx, fy


def _dist_term(r: FloatArray, spec: ViewSpec) -> FloatArray:
    z = (r - spec.d_opt) / spec.sigma
    out = np.exp(-0.5 * z * z)
    if spec.max_range is not None:
        out = np.where(r <= spec.max_range, out, 0.0)
    return out


def e_dist(cameras: Any, targets: Any, spec: ViewSpec) -> float | FloatArray:
    """Distance evaluation, eq. (1).

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
        Camera positions (x, y).
    targets : array_like, shape (..., 3)
        Target poses (x, y, phi); broadcast against ``cameras``.
    spec : ViewSpec

    Returns
    -------
    float or ndarray
        ``exp(-0.5 ((r - d_opt) / sigma)^2)``, 0 beyond ``spec.max_range``.

    Examples
    --------
    >>> spec = ViewSpec(2.0, 0.4)
    >>> e_dist([0.0, 2.0], [0.0, 0.0, 0.0], spec)
    1.0
    >>> round(e_dist([0.0, 2.4], [0.0, 0.0, 0.0], spec), 6)  # one sigma off: exp(-1/2)
    0.606531
    """
    _, _, r, _, _, _ = _geometry(cameras, targets, spec)
    return scalar_or_array(_dist_term(r, spec))


def e_facing(cameras: Any, targets: Any, spec: ViewSpec) -> float | FloatArray:
    """Facing evaluation, eq. (2), with the camera aimed at the target.

    ``0.5 * (1 - cos(theta_aim - phi - facing_offset))``: 1 when the target faces
    the camera (at the desired offset), 0 when it faces straight away. A camera
    exactly on the target scores 0.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
        Camera positions (x, y).
    targets : array_like, shape (..., 3)
        Target poses (x, y, phi); broadcast against ``cameras``.
    spec : ViewSpec
        Uses ``facing_offset``.

    Examples
    --------
    >>> spec = ViewSpec(2.0, 0.4)
    >>> e_facing([0.0, 2.0], [0.0, 0.0, np.pi / 2], spec)  # target faces +y, camera at +y
    1.0
    >>> round(e_facing([2.0, 0.0], [0.0, 0.0, np.pi / 2], spec), 12)  # side view
    0.5
    """
    _, _, _, c, _, _ = _geometry(cameras, targets, spec)
    return scalar_or_array(0.5 * (1.0 + c))


def evaluate(cameras: Any, targets: Any, spec: ViewSpec) -> float | FloatArray:
    """Total evaluation of camera-target pairs, eq. (3): ``E_dist * E_facing``.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
        Camera positions.
    targets : array_like, shape (..., 3)
        Target poses (x, y, phi), broadcast against ``cameras`` (use
        ``cameras[:, None]`` and ``targets[None]`` for all pairs).
    spec : ViewSpec

    Returns
    -------
    float or ndarray
        Values in [0, 1]; a float for one pair.

    Examples
    --------
    >>> spec = ViewSpec(2.0, 0.4)
    >>> evaluate([0.0, 2.0], [0.0, 0.0, np.pi / 2], spec)  # Fig. 2 optimum
    1.0
    >>> evaluate([[0.0, 2.0], [0.0, -2.0]], [0.0, 0.0, np.pi / 2], spec).round(6)
    array([1., 0.])
    """
    cam = as_points(cameras, "cameras", 2)
    tgt = as_points(targets, "targets", 3)
    return scalar_or_array(_evaluate_pairs(cam, tgt, spec))


_EXP_FLOOR = -700.0
# computed by the same vectorised loop as in the kernel, so the subtraction there gives exactly 0
_EXP_FLOOR_VALUE = float(np.exp(np.full(16, _EXP_FLOOR))[0])
_CHUNK = 1 << 15
"""Pairs per block in :func:`_evaluate_pairs`: a block's temporaries (4 x 256 kB) stay
in the CPU cache, which bounds the throughput of large broadcasts."""


def _evaluate_pairs(cam: FloatArray, tgt: FloatArray, spec: ViewSpec) -> FloatArray:
    """Eq. (3) on validated arrays: the hot path of the library (planner, simulator, plots).

    Per-target quantities (the facing direction) are computed once at the targets'
    own shape. Large broadcasts are evaluated in blocks along their first axis,
    each in place on three temporaries, so every pass works in cache rather than
    main memory (about 1.5 times the throughput of one pass over the whole array).
    """
    if cam.ndim == 1 and tgt.ndim == 1:  # one pair: in-place ufuncs need arrays
        return _evaluate_pairs(cam[None], tgt[None], spec)[0]
    shape = np.broadcast_shapes(cam.shape[:-1], tgt.shape[:-1])
    psi = tgt[..., 2] + spec.facing_offset
    # half the facing direction folds eq. (2)'s factor 1/2 into the dot product
    hfx, hfy = 0.5 * np.cos(psi), 0.5 * np.sin(psi)
    parts = [cam[..., 0], cam[..., 1], tgt[..., 0], tgt[..., 1], hfx, hfy]
    out = np.empty(shape)
    rows = max(1, _CHUNK // max(math.prod(shape[1:]), 1))
    if rows >= shape[0]:
        _pair_kernel(*parts, spec=spec, out=out)
        return out
    # blocks along the first output axis; an input broadcast along it is not sliced
    parts = [a.reshape((1,) * (len(shape) - a.ndim) + a.shape) for a in parts]
    for start in range(0, shape[0], rows):
        block = slice(start, start + rows)
        _pair_kernel(*(a[block] if a.shape[0] > 1 else a for a in parts), spec=spec,
                     out=out[block])
    return out


def _pair_kernel(
    cx: FloatArray, cy: FloatArray, tx: FloatArray, ty: FloatArray,
    hfx: FloatArray, hfy: FloatArray, *, spec: ViewSpec, out: FloatArray,
) -> None:
    """``out = E_dist * E_facing``, eqs. (1)-(3), for broadcastable per-coordinate inputs."""
    dx = np.subtract(cx, tx)
    dy = np.subtract(cy, ty)
    r = np.multiply(dx, dx)
    r += np.multiply(dy, dy, out=out)  # ``out`` is scratch until the last line
    np.sqrt(r, out=r)
    dx *= hfx
    dy *= hfy
    dx += dy  # (d . f) / 2
    on_target = not r.all()
    with np.errstate(invalid="ignore", divide="ignore"):
        dx /= r
    dx += 0.5  # E_facing, eq. (2): (1 + cos) / 2
    if on_target:
        dx[r == 0] = 0.0  # a camera on the target sees nothing of it
    if spec.max_range is not None:
        dx[r > spec.max_range] = 0.0
    r -= spec.d_opt
    r *= r
    r *= -0.5 / (spec.sigma * spec.sigma)
    # E_dist, eq. (1). Underflowing exponents take a scalar slow path of np.exp (20x slower,
    # and most pairs of a large scene are far apart): clamp them, then subtract the clamped
    # value, which leaves every E_dist above 1e-288 bit for bit and makes far pairs exactly 0.
    np.maximum(r, _EXP_FLOOR, out=r)
    np.exp(r, out=r)
    r -= _EXP_FLOOR_VALUE
    np.multiply(r, dx, out=out)


def fits_in_fov(cameras: Any, targets: Any, fov: float | None) -> bool | np.ndarray:
    """Whether all K targets fit in one image of width ``fov`` from each camera.

    The smallest arc holding all bearings is ``2 pi`` minus the largest gap
    between consecutive sorted bearings.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
    targets : array_like, shape (K, 3) or (K, 2)
    fov : float or None
        Field of view in radians; None means always True.
    """
    cam = as_points(cameras, "cameras", 2)
    tgt = np.asarray(targets, dtype=float)
    if fov is None or tgt.shape[0] <= 1 or fov >= TWO_PI:
        out = np.ones(cam.shape[:-1], dtype=bool)
        return bool(out) if out.ndim == 0 else out
    bearings = np.arctan2(
        tgt[:, 1] - cam[..., None, 1], tgt[:, 0] - cam[..., None, 0]
    )
    bearings = np.sort(bearings, axis=-1)
    gaps = np.diff(bearings, axis=-1, append=bearings[..., :1] + TWO_PI)
    out = TWO_PI - gaps.max(axis=-1) <= fov + 1e-12
    return bool(out) if out.ndim == 0 else out


def evaluate_combined(cameras: Any, targets: Any, spec: ViewSpec) -> float | FloatArray:
    """One camera watching all K targets, eq. (5): the product of eq. (3) over K.

    Zero where a finite ``spec.fov`` cannot hold all targets in one image, or
    where a target is beyond ``spec.max_range``.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
    targets : array_like, shape (K, 3)
    spec : ViewSpec

    Returns
    -------
    float or ndarray, shape (...)

    Examples
    --------
    >>> spec = ViewSpec(2.0, 0.4)
    >>> two = [[-0.5, 0.0, np.pi / 2], [0.5, 0.0, np.pi / 2]]
    >>> round(evaluate_combined([0.0, 2.0], two, spec), 4)
    0.9477
    """
    tgt = as_points(targets, "targets", 3)
    if tgt.ndim != 2 or tgt.shape[0] == 0:
        raise ParameterError(f"targets must have shape (K, 3) with K >= 1, got shape {tgt.shape}")
    cam = as_points(cameras, "cameras", 2)
    each = np.asarray(evaluate(cam[..., None, :], tgt, spec))
    out = each.prod(axis=-1)
    if spec.fov is not None:
        out = np.where(fits_in_fov(cam, tgt, spec.fov), out, 0.0)
    return scalar_or_array(out)


def evaluate_gradient(cameras: Any, targets: Any, spec: ViewSpec) -> FloatArray:
    """Gradient of :func:`evaluate` with respect to the camera position.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
    targets : array_like, shape (..., 3)
        Broadcast against ``cameras``.
    spec : ViewSpec

    Returns
    -------
    ndarray, shape (..., 2)
        ``dE/dx, dE/dy``; 0 where the camera sits on the target or beyond
        ``max_range``.

    Examples
    --------
    >>> spec = ViewSpec(2.0, 0.4)
    >>> evaluate_gradient([0.0, 2.0], [0.0, 0.0, np.pi / 2], spec).round(12)  # a maximum
    array([0., 0.])
    """
    dx, dy, r, c, fx, fy = _geometry(cameras, targets, spec)
    ed = _dist_term(r, spec)
    ef = 0.5 * (1.0 + c)
    safe_r = np.where(r > 0, r, 1.0)
    ux, uy = dx / safe_r, dy / safe_r
    k = -(r - spec.d_opt) / spec.sigma**2 * ed * ef  # d(E_dist)/dr * E_facing
    gx = k * ux + ed * 0.5 * (fx - c * ux) / safe_r
    gy = k * uy + ed * 0.5 * (fy - c * uy) / safe_r
    out = np.stack([gx, gy], axis=-1)
    return np.where((r > 0)[..., None], out, 0.0)


def evaluate_combined_gradient(cameras: Any, targets: Any, spec: ViewSpec) -> FloatArray:
    """Gradient of the smooth product of eq. (5) with respect to the camera position.

    The ``fov`` and ``max_range`` cut-offs are steps; where they zero
    :func:`evaluate_combined` the gradient is 0 too.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
    targets : array_like, shape (K, 3)
    spec : ViewSpec

    Returns
    -------
    ndarray, shape (..., 2)
    """
    tgt = as_points(targets, "targets", 3)
    cam = as_points(cameras, "cameras", 2)
    each = np.asarray(evaluate(cam[..., None, :], tgt, spec))  # (..., K)
    grads = evaluate_gradient(cam[..., None, :], tgt, spec)  # (..., K, 2)
    # product of the others, without dividing by a possibly zero factor
    ones = np.ones_like(each[..., :1])
    before = np.cumprod(np.concatenate([ones, each[..., :-1]], axis=-1), axis=-1)
    after = np.cumprod(np.concatenate([ones, each[..., :0:-1]], axis=-1), axis=-1)[..., ::-1]
    out = ((before * after)[..., None] * grads).sum(axis=-2)
    if spec.fov is not None:
        out = np.where(np.asarray(fits_in_fov(cam, tgt, spec.fov))[..., None], out, 0.0)
    return out
