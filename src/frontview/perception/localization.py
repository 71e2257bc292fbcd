"""The Millibots' maximum-likelihood position fix, eq. (6), solved exactly.

Eq. (6) multiplies a dead-reckoning prior by one range likelihood per beacon::

    P(x, y) = N(x - x_d, sigma_x^2) N(y - y_d, sigma_y^2) prod_i N(r(i) - r_b(i), sigma_b^2)

with ``r(i)`` the distance from beacon ``i`` to ``(x, y)`` and ``r_b(i)`` the
burst-mean range. Its logarithm is, up to a constant, ``-J / 2`` with the
weighted sum of squares

    J(p) = ((x - x_d) / sigma_x)^2 + ((y - y_d) / sigma_y)^2
           + sum_i ((|p - b_i| - r_b(i)) / sigma_b)^2,

so the maximum likelihood is the minimum of a nonlinear least-squares problem.
:func:`maximum_likelihood_position` minimises it with Levenberg-Marquardt (a
Gauss-Newton step on the 2x2 normal equations, with the positive part of the
range terms' curvature, damped when it would not descend),
for all robots (and, for fault isolation, all hypotheses) in one set of array
operations.

``start="dead-reckoning"`` is the Appendix's procedure: climb from the
dead-reckoning guess. With few beacons or a weak prior, ``J`` can have a second
minimum (the mirror image of the position across the line through two beacons),
so the default ``start="multistart"`` also seeds from every pairwise
intersection of two range circles, ranks all seeds by ``J`` and refines the
best ``n_refine``: the result is then the global maximum of eq. (6) in every
case we have compared with a dense grid.

At the optimum, ``J`` is chi-square distributed with ``dof = n_residuals - 2``
degrees of freedom when the model holds; :mod:`frontview.perception.faults`
builds its residual tests on that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .._stats import chi2_sf
from .._validate import FloatArray, as_points
from ..errors import InputShapeError, ParameterError

__all__ = ["LocalizationResult", "eq6_cost", "maximum_likelihood_position"]

Start = Literal["multistart", "dead-reckoning"]
_TINY = 1e-300
_DEGENERATE = 1e-12  # det(A) / trace(A)^2 below this: the fix is not determined


@dataclass(frozen=True, repr=False)
class LocalizationResult:
    """Result of :func:`maximum_likelihood_position` for a batch of shape ``(...)``.

    Attributes
    ----------
    position : ndarray, shape (..., 2)
        Maximum-likelihood position.
    cost : ndarray, shape (...)
        ``J`` at the optimum (``-2 log P`` up to a constant).
    covariance : ndarray, shape (..., 2, 2)
        Inverse Gauss-Newton Hessian ``(J^T J)^-1``: the Laplace approximation
        of the posterior covariance. NaN where not ``determined``.
    dof : ndarray of int, shape (...)
        Residuals used minus 2.
    p_value : ndarray, shape (...)
        ``P(chi2_dof >= cost)``; 1 where ``dof == 0``, NaN where not determined.
    range_residuals : ndarray, shape (..., B)
        ``(|p - b_i| - r_b(i)) / sigma_b`` at the optimum; NaN for unused ranges.
    prior_offset : ndarray, shape (..., 2)
        ``p - p_d`` at the optimum, metres; NaN where the prior is unused.
    prior_cost : ndarray, shape (...)
        The prior's share of ``cost``; 0 where it is unused.
    determined : ndarray of bool, shape (...)
        The data fix a position: the prior is used, or two or more ranges are
        used and not degenerate.
    converged : ndarray of bool, shape (...)
    n_iterations : int
        Levenberg-Marquardt iterations of the slowest problem.
    """

    position: FloatArray
    cost: FloatArray
    covariance: FloatArray
    dof: np.ndarray
    p_value: FloatArray
    range_residuals: FloatArray
    prior_offset: FloatArray
    prior_cost: FloatArray
    determined: np.ndarray
    converged: np.ndarray
    n_iterations: int

    def __repr__(self) -> str:
        n = int(np.prod(self.cost.shape))
        return (
            f"LocalizationResult(n={n}, mean_cost={float(np.nanmean(self.cost)):.4g}, "
            f"converged={int(np.sum(self.converged))}/{n}, n_iterations={self.n_iterations})"
        )


@dataclass(frozen=True)
class _Problem:
    """Flattened inputs: N problems, B beacons."""

    mu: FloatArray  # (N, 2)
    lam: FloatArray  # (N, 3): prior information (xx, xy, yy), 0 where the prior is unused
    bx: FloatArray  # (N, B)
    by: FloatArray
    r: FloatArray  # (N, B), 0 where unused
    w: FloatArray  # (N, B), 1 / sigma_b where used, else 0

    def take(self, idx: np.ndarray) -> _Problem:
        return _Problem(
            self.mu[idx], self.lam[idx], self.bx[idx], self.by[idx], self.r[idx], self.w[idx]
        )


def _cost(px: FloatArray, py: FloatArray, pb: _Problem) -> FloatArray:
    """J at points ``(N, S)`` for problems ``(N,)``."""
    dx = px[..., None] - pb.bx[:, None, :]
    dy = py[..., None] - pb.by[:, None, :]
    rr = (np.sqrt(dx * dx + dy * dy) - pb.r[:, None, :]) * pb.w[:, None, :]
    ex = px - pb.mu[:, None, 0]
    ey = py - pb.mu[:, None, 1]
    lxx, lxy, lyy = pb.lam[:, None, 0], pb.lam[:, None, 1], pb.lam[:, None, 2]
    return (rr * rr).sum(-1) + lxx * ex * ex + 2.0 * lxy * ex * ey + lyy * ey * ey


def _normal_equations(
    px: FloatArray, py: FloatArray, pb: _Problem, *, curvature: bool = False
) -> tuple[FloatArray, ...]:
    """Cost, gradient ``J^T r`` and Gauss-Newton matrix ``J^T J`` at points ``(N,)``.

    With ``curvature``, the matrix also gets the second-order range terms
    ``r_i w_i (I - u_i u_i^T) / d_i``: the exact Hessian (halved) when that is
    positive definite, else only the positive terms (points outside their range
    circle). Gauss-Newton alone lacks that curvature across the circles: it
    zig-zags when the prior is weak and converges only linearly when a range is
    far off (a multipath hypothesis under test).
    """
    dx = px[:, None] - pb.bx
    dy = py[:, None] - pb.by
    dist = np.sqrt(dx * dx + dy * dy)
    safe = np.maximum(dist, 1e-12)
    # a point exactly on a beacon has no direction to it: that row of the Jacobian is 0
    ux = np.where(dist > 0, dx / safe, 0.0) * pb.w
    uy = np.where(dist > 0, dy / safe, 0.0) * pb.w
    rr = (dist - pb.r) * pb.w
    lxx, lxy, lyy = pb.lam[:, 0], pb.lam[:, 1], pb.lam[:, 2]
    ex, ey = px - pb.mu[:, 0], py - pb.mu[:, 1]
    cost = (rr * rr).sum(-1) + lxx * ex * ex + 2.0 * lxy * ex * ey + lyy * ey * ey
    gx = (rr * ux).sum(-1) + lxx * ex + lxy * ey
    gy = (rr * uy).sum(-1) + lxy * ex + lyy * ey
    axx = (ux * ux).sum(-1) + lxx
    axy = (ux * uy).sum(-1) + lxy
    ayy = (uy * uy).sum(-1) + lyy
    if curvature:
        k = rr * pb.w / safe  # (N, B)
        nx, ny = np.where(dist > 0, dx / safe, 0.0), np.where(dist > 0, dy / safe, 0.0)
        cxx, cxy, cyy = k * (1.0 - nx * nx), -k * nx * ny, k * (1.0 - ny * ny)
        fxx, fxy, fyy = axx + cxx.sum(-1), axy + cxy.sum(-1), ayy + cyy.sum(-1)
        exact = (fxx > 0) & (fxx * fyy - fxy * fxy > 0)
        pos = k > 0
        axx = np.where(exact, fxx, axx + np.where(pos, cxx, 0.0).sum(-1))
        axy = np.where(exact, fxy, axy + np.where(pos, cxy, 0.0).sum(-1))
        ayy = np.where(exact, fyy, ayy + np.where(pos, cyy, 0.0).sum(-1))
    return cost, gx, gy, axx, axy, ayy


def _levenberg_marquardt(
    px: FloatArray, py: FloatArray, pb: _Problem, *, xtol: float, max_iter: int
) -> tuple[FloatArray, FloatArray, np.ndarray, int]:
    """Minimise J from ``(N,)`` starts; returns x, y, converged, iterations."""
    px, py = px.copy(), py.copy()
    n = px.shape[0]
    lam = np.full(n, 1e-3)
    converged = np.zeros(n, dtype=bool)
    active = np.arange(n)
    iterations = 0
    while active.size and iterations < max_iter:
        iterations += 1
        sub = pb.take(active)
        x, y = px[active], py[active]
        cost, gx, gy, axx, axy, ayy = _normal_equations(x, y, sub, curvature=True)
        lam_a = lam[active]
        # Marquardt's scaling keeps the damped step meaningful when x and y are unequal
        dxx = axx + lam_a * (axx + _TINY)
        dyy = ayy + lam_a * (ayy + _TINY)
        det = dxx * dyy - axy * axy
        with np.errstate(divide="ignore", invalid="ignore"):
            sx = -(dyy * gx - axy * gy) / det
            sy = -(dxx * gy - axy * gx) / det
        bad = ~(np.isfinite(sx) & np.isfinite(sy))
        sx, sy = np.where(bad, 0.0, sx), np.where(bad, 0.0, sy)
        nx, ny = x + sx, y + sy
        new_cost = _cost(nx[:, None], ny[:, None], sub)[:, 0]
        # near the minimum the change of J is below its rounding: take such steps anyway
        accept = (new_cost <= cost + 1e-13 * np.maximum(cost, 1.0)) & ~bad
        px[active] = np.where(accept, nx, x)
        py[active] = np.where(accept, ny, y)
        lam[active] = np.where(accept, np.maximum(lam_a / 3.0, 1e-12), lam_a * 4.0)
        step = np.hypot(sx, sy)
        scale = 1.0 + np.hypot(x, y)
        # a negligible step that was barely damped: converged (accepted or lost to rounding)
        done = ((step <= xtol * scale) & (accept | (lam_a < 1.0))) | (np.hypot(gx, gy) == 0.0)
        # no damped step descends any more: at the minimum to rounding
        done |= ~accept & (lam_a > 1e10)
        converged[active[done]] = True
        active = active[~done]
    return px, py, converged, iterations


def _prior_information(
    guess_sigma: Any, prior_information: Any, batch: tuple[int, ...]
) -> FloatArray:
    """Prior information matrices as ``(..., 3)`` components (xx, xy, yy)."""
    if prior_information is None:
        if guess_sigma is None:
            raise ParameterError("guess_sigma is required unless prior_information is given")
        sig = np.broadcast_to(as_points(guess_sigma, "guess_sigma", 2), (*batch, 2))
        if np.any(sig <= 0):
            raise ParameterError("guess_sigma must be > 0")
        inv = 1.0 / sig**2
        return np.stack([inv[..., 0], np.zeros(batch), inv[..., 1]], axis=-1)
    lam = np.asarray(prior_information, dtype=float)
    try:
        lam = np.broadcast_to(lam, (*batch, 2, 2))
    except ValueError as exc:
        raise InputShapeError(
            f"prior_information must broadcast to {(*batch, 2, 2)}, got shape {lam.shape}"
        ) from exc
    xx, xy, yx, yy = lam[..., 0, 0], lam[..., 0, 1], lam[..., 1, 0], lam[..., 1, 1]
    psd = (xx >= 0) & (yy >= 0) & (xx * yy - xy * xy >= -1e-9 * (xx + yy) ** 2)
    if not np.all(np.isfinite(lam)) or not np.allclose(xy, yx) or not np.all(psd):
        raise ParameterError("prior_information must be finite, symmetric, positive semi-definite")
    return np.stack([xx, xy, yy], axis=-1)


def _broadcast_inputs(
    guess: Any, guess_sigma: Any, beacons: Any, ranges: Any, range_sigma: Any,
    valid: Any, use_prior: Any, prior_information: Any = None,
) -> tuple[tuple[int, ...], int, _Problem, np.ndarray, np.ndarray]:
    mu = as_points(guess, "guess", 2)
    batch = mu.shape[:-1]
    lam = _prior_information(guess_sigma, prior_information, batch)
    bcn = as_points(beacons, "beacons", 2)
    if bcn.ndim < 2:
        raise InputShapeError(f"beacons must have shape (..., B, 2), got shape {bcn.shape}")
    nb = bcn.shape[-2]
    try:
        bcn = np.broadcast_to(bcn, (*batch, nb, 2))
    except ValueError as exc:
        raise InputShapeError(
            f"beacons of shape {bcn.shape} do not broadcast to the batch {batch}"
        ) from exc
    rng_arr = np.asarray(ranges, dtype=float)
    if rng_arr.shape != (*batch, nb):
        raise InputShapeError(f"ranges must have shape {(*batch, nb)}, got shape {rng_arr.shape}")
    ok = np.ones(rng_arr.shape, dtype=bool) if valid is None else np.asarray(valid, dtype=bool)
    if ok.shape != rng_arr.shape:
        raise InputShapeError(f"valid must have shape {rng_arr.shape}, got shape {ok.shape}")
    ok = ok & np.isfinite(rng_arr)
    sb = np.broadcast_to(np.asarray(range_sigma, dtype=float), rng_arr.shape)
    if np.any(ok & ~(sb > 0)) or not np.all(np.isfinite(sb[ok])):
        raise ParameterError(f"range_sigma must be finite and > 0, got {range_sigma!r}")
    usep = (
        np.ones(batch, dtype=bool) if use_prior is None
        else np.broadcast_to(np.asarray(use_prior, dtype=bool), batch)
    )
    n = int(np.prod(batch)) if batch else 1
    w = np.where(ok, 1.0 / np.where(ok, sb, 1.0), 0.0)
    problem = _Problem(
        mu=mu.reshape(n, 2),
        lam=np.where(usep[..., None], lam, 0.0).reshape(n, 3),
        bx=np.ascontiguousarray(bcn[..., 0]).reshape(n, nb),
        by=np.ascontiguousarray(bcn[..., 1]).reshape(n, nb),
        r=np.where(ok, rng_arr, 0.0).reshape(n, nb),
        w=w.reshape(n, nb),
    )
    return batch, nb, problem, ok.reshape(n, nb), usep.reshape(n)


def _circle_seeds(pb: _Problem, used: np.ndarray) -> tuple[FloatArray, FloatArray]:
    """Pairwise range-circle intersections, (N, 2P) each for x and y (NaN when unusable).

    Circles that miss each other give the point on the centre line between them.
    """
    nb = pb.bx.shape[1]
    if nb < 2:
        n = pb.bx.shape[0]
        return np.empty((n, 0)), np.empty((n, 0))
    i, j = np.triu_indices(nb, 1)
    cx, cy = pb.bx[:, i], pb.by[:, i]
    ex, ey = pb.bx[:, j] - cx, pb.by[:, j] - cy
    d = np.hypot(ex, ey)
    safe = np.maximum(d, 1e-12)
    ri, rj = pb.r[:, i], pb.r[:, j]
    a = (ri * ri - rj * rj + d * d) / (2.0 * safe)
    h = np.sqrt(np.maximum(ri * ri - a * a, 0.0))
    ux, uy = ex / safe, ey / safe
    ok = used[:, i] & used[:, j] & (d > 1e-12)
    mx, my = cx + a * ux, cy + a * uy
    xs = np.concatenate([mx - h * uy, mx + h * uy], axis=1)
    ys = np.concatenate([my + h * ux, my - h * ux], axis=1)
    ok2 = np.concatenate([ok, ok], axis=1)
    return np.where(ok2, xs, np.nan), np.where(ok2, ys, np.nan)


def eq6_cost(
    positions: Any,
    guess: Any,
    guess_sigma: Any,
    beacons: Any,
    ranges: Any,
    range_sigma: Any,
    *,
    valid: Any = None,
    use_prior: Any = None,
) -> FloatArray:
    """``J`` of eq. (6) at candidate positions: ``-2 log P`` up to a constant.

    Parameters
    ----------
    positions : array_like, shape (..., S, 2)
        S candidate positions for each problem of the batch ``(...)``.
    guess, guess_sigma, beacons, ranges, range_sigma, valid, use_prior
        As for :func:`maximum_likelihood_position`.

    Returns
    -------
    ndarray, shape (..., S)

    Examples
    --------
    >>> cost = eq6_cost([[0.0, 0.0], [0.1, 0.0]], [0.0, 0.0], [0.1, 0.1], [[3.0, 0.0]], [3.0], 0.05)
    >>> cost.round(6)  # at the guess and 1 sigma off: (0.1 / 0.1)^2 + (0.1 / 0.05)^2
    array([0., 5.])
    """
    batch, _, pb, _, _ = _broadcast_inputs(
        guess, guess_sigma, beacons, ranges, range_sigma, valid, use_prior
    )
    pts = as_points(positions, "positions", 2)
    if pts.shape[:-2] != batch or pts.ndim != len(batch) + 2:
        raise InputShapeError(
            f"positions must have shape {(*batch, 'S', 2)}, got shape {pts.shape}"
        )
    s = pts.shape[-2]
    flat = pts.reshape(-1, s, 2)
    return _cost(flat[..., 0], flat[..., 1], pb).reshape(*batch, s)


def maximum_likelihood_position(
    guess: Any,
    guess_sigma: Any,
    beacons: Any,
    ranges: Any,
    range_sigma: Any,
    *,
    valid: Any = None,
    use_prior: Any = None,
    prior_information: Any = None,
    start: Start = "multistart",
    n_refine: int = 3,
    xtol: float = 1e-10,
    max_iter: int = 100,
) -> LocalizationResult:
    """Maximise eq. (6): the most likely position given dead reckoning and beacon ranges.

    Parameters
    ----------
    guess : array_like, shape (..., 2)
        Dead-reckoning position ``(x_d, y_d)`` for each problem of the batch.
    guess_sigma : array_like, shape (..., 2) or (2,)
        ``(sigma_x, sigma_y)`` of the dead-reckoning prior, > 0. May be None
        when ``prior_information`` is given.
    beacons : array_like, shape (B, 2) or (..., B, 2)
        Beacon positions, shared by the batch or per problem.
    ranges : array_like, shape (..., B)
        Burst-mean ranges ``r_b(i)``; NaN entries are treated as missing.
    range_sigma : float or array_like broadcastable to (..., B)
        ``sigma_b`` of the range mean, > 0.
    valid : array_like of bool, shape (..., B), optional
        Which ranges to use (default: every finite one).
    use_prior : bool or array_like of bool, shape (...), optional
        Whether the dead-reckoning term enters (default True); without it the
        guess only seeds the search.
    prior_information : array_like, shape (..., 2, 2), optional
        A generalisation of eq. (6): the prior term becomes
        ``(p - p_d)^T L (p - p_d)`` with this symmetric positive semi-definite
        ``L`` instead of ``diag(1 / sigma_x^2, 1 / sigma_y^2)``; a rank-1 ``L``
        leaves one direction free (used for the "phantom travel" fault
        hypothesis of :mod:`frontview.perception.faults`).
    start : {"multistart", "dead-reckoning"}
        Seeds of the search (see the module docstring).
    n_refine : int
        With ``"multistart"``, how many of the best seeds are refined.
    xtol : float
        Relative step size at which an iteration counts as converged.
    max_iter : int
        Iteration limit.

    Returns
    -------
    LocalizationResult

    Examples
    --------
    Three beacons, exact ranges to (1, 1), a dead-reckoning guess 5 cm off:

    >>> beacons = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]
    >>> true = np.array([1.0, 1.0])
    >>> ranges = np.hypot(*(true - np.array(beacons)).T)
    >>> fix = maximum_likelihood_position([1.05, 1.0], [0.05, 0.05], beacons, ranges, 0.01)
    >>> fix.position.round(3)
    array([1.001, 1.   ])
    >>> int(fix.dof), bool(fix.converged)
    (3, True)
    """
    if start not in ("multistart", "dead-reckoning"):
        raise ParameterError(f"start must be 'multistart' or 'dead-reckoning', got {start!r}")
    if not isinstance(n_refine, int) or isinstance(n_refine, bool) or n_refine < 1:
        raise ParameterError(f"n_refine must be an int >= 1, got {n_refine!r}")
    if not (isinstance(max_iter, int) and max_iter >= 1):
        raise ParameterError(f"max_iter must be an int >= 1, got {max_iter!r}")
    if not (math.isfinite(xtol) and xtol > 0):
        raise ParameterError(f"xtol must be > 0, got {xtol!r}")
    batch, nb, pb, used, usep = _broadcast_inputs(
        guess, guess_sigma, beacons, ranges, range_sigma, valid, use_prior, prior_information
    )
    n = pb.mu.shape[0]
    sx, sy = pb.mu[:, :1], pb.mu[:, 1:]
    if start == "multistart":
        cx, cy = _circle_seeds(pb, used)
        sx, sy = np.concatenate([sx, cx], axis=1), np.concatenate([sy, cy], axis=1)
    s = sx.shape[1]
    k = min(n_refine, s)
    if s > 1:
        seed_cost = _cost(np.nan_to_num(sx), np.nan_to_num(sy), pb)
        seed_cost = np.where(np.isfinite(sx), seed_cost, np.inf)
        order = np.argsort(seed_cost, axis=1, kind="stable")[:, :k]
        sx, sy = np.take_along_axis(sx, order, 1), np.take_along_axis(sy, order, 1)
        # a problem with fewer usable seeds than k refines its best seed again
        sx = np.where(np.isfinite(sx), sx, sx[:, :1])
        sy = np.where(np.isfinite(sy), sy, sy[:, :1])
    rows = np.repeat(np.arange(n), k)
    fx, fy, conv, nit = _levenberg_marquardt(
        sx.reshape(-1), sy.reshape(-1), pb.take(rows), xtol=xtol, max_iter=max_iter
    )
    fx, fy, conv = fx.reshape(n, k), fy.reshape(n, k), conv.reshape(n, k)
    final = _cost(fx, fy, pb)
    # equal minima (two beacons, no prior): prefer the one nearer the guess
    near = np.hypot(fx - pb.mu[:, :1], fy - pb.mu[:, 1:])
    tie = final <= final.min(axis=1, keepdims=True) * (1.0 + 1e-9) + 1e-12
    best = np.argmin(np.where(tie, near, np.inf), axis=1)
    take = best[:, None]
    px = np.take_along_axis(fx, take, 1)[:, 0]
    py = np.take_along_axis(fy, take, 1)[:, 0]
    converged = np.take_along_axis(conv, take, 1)[:, 0]
    return _summarise(px, py, pb, used, usep, batch, nb, converged, nit)


def _summarise(
    px: FloatArray, py: FloatArray, pb: _Problem, used: np.ndarray, usep: np.ndarray,
    batch: tuple[int, ...], nb: int, converged: np.ndarray, nit: int,
) -> LocalizationResult:
    cost, _, _, axx, axy, ayy = _normal_equations(px, py, pb)
    det = axx * ayy - axy * axy
    lxx, lxy, lyy = pb.lam[:, 0], pb.lam[:, 1], pb.lam[:, 2]
    ltr = lxx + lyy
    # residuals the prior contributes: the rank of its information matrix
    rank = np.where(ltr > 0, np.where(lxx * lyy - lxy * lxy > _DEGENERATE * ltr * ltr, 2, 1), 0)
    n_res = used.sum(axis=1) + np.where(usep, rank, 0)
    dof = n_res - 2
    trace = axx + ayy
    determined = (dof >= 0) & (det > _DEGENERATE * trace * trace) & (trace > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        cov = np.stack([ayy, -axy, -axy, axx], axis=-1).reshape(-1, 2, 2) / det[:, None, None]
    cov = np.where(determined[:, None, None], cov, np.nan)
    p_value = np.where(dof >= 1, chi2_sf(cost, np.maximum(dof, 1)), 1.0)
    p_value = np.where(determined, p_value, np.nan)
    dist = np.hypot(px[:, None] - pb.bx, py[:, None] - pb.by)
    range_res = np.where(used, (dist - pb.r) * pb.w, np.nan)
    off = np.stack([px, py], axis=-1) - pb.mu
    prior_cost = lxx * off[:, 0] ** 2 + 2.0 * lxy * off[:, 0] * off[:, 1] + lyy * off[:, 1] ** 2
    off = np.where(usep[:, None], off, np.nan)
    return LocalizationResult(
        position=np.stack([px, py], axis=-1).reshape(*batch, 2),
        cost=cost.reshape(batch),
        covariance=cov.reshape(*batch, 2, 2),
        dof=dof.reshape(batch),
        p_value=p_value.reshape(batch),
        range_residuals=range_res.reshape(*batch, nb),
        prior_offset=off.reshape(*batch, 2),
        prior_cost=prior_cost.reshape(batch),
        determined=determined.reshape(batch),
        converged=converged.reshape(batch),
        n_iterations=int(nit),
    )
