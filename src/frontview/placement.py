"""Optimal camera placement, eqs. (4) and (5).

One target has a closed form: the camera stands ``d_opt`` in front of it along
``phi + facing_offset`` and scores 1. For a group of targets the score
``prod_k E_k`` is maximised from a small set of geometric seeds (each target's
own optimum, their centroid, and every pairwise intersection of the
``d_opt`` rings), climbed together by a vectorised trust-region Newton method on
``log E`` with the analytic Hessian. The converged points are the local maxima
found; they decide :attr:`Placement.unique`.

The batched :func:`optimal_positions` runs all groups of a planning step in one
set of array operations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._validate import FloatArray, as_points
from .errors import InputShapeError
from .evaluation import ViewSpec, evaluate, evaluate_combined, fits_in_fov

__all__ = [
    "UNIQUE_RTOL",
    "Placement",
    "PlacementBatch",
    "grid_search_position",
    "optimal_position",
    "optimal_positions",
]

UNIQUE_RTOL = 0.05
"""Default ``unique_rtol``: a second local maximum scoring at least
``(1 - 0.05) * best`` makes a placement ambiguous (paper, Section IV.B step 2)."""

_LOG_FLOOR = 1e-150  # keeps log(E_facing) and 1/oc^2 finite directly behind a target
_MAX_ITER = 60


@dataclass(frozen=True, repr=False)
class Placement:
    """Result of :func:`optimal_position`, in the manner of ``scipy.optimize.OptimizeResult``.

    Attributes
    ----------
    position : ndarray, shape (2,)
        The best camera position found.
    score : float
        ``evaluate_combined`` at ``position``.
    unique : bool
        False when another distinct local maximum scores at least
        ``(1 - unique_rtol) * score``: the paper's "no single global maximum".
    maxima : ndarray, shape (n, 2)
        All distinct local maxima found, best first (``maxima[0] == position``).
    maxima_scores : ndarray, shape (n,)
        Their scores.
    n_iterations : int
        Newton iterations until the last seed converged (0 for the closed form).
    n_evaluations : int
        Seed-point evaluations of the objective (value, gradient and Hessian).
    converged : bool
        Whether every seed met the tolerance within the iteration limit.
    method : str
        ``"closed-form"``, ``"newton"`` or ``"newton+grid"`` (fallback when the
        ``fov`` or ``max_range`` cut-off rules out every smooth maximum).
    """

    position: FloatArray
    score: float
    unique: bool
    maxima: FloatArray
    maxima_scores: FloatArray
    n_iterations: int
    n_evaluations: int
    converged: bool
    method: str

    def __repr__(self) -> str:
        x, y = self.position
        return (
            f"Placement(position=({x:.6g}, {y:.6g}), score={self.score:.6g}, "
            f"unique={self.unique}, n_maxima={len(self.maxima_scores)}, method={self.method!r})"
        )


@dataclass(frozen=True, repr=False)
class PlacementBatch:
    """Result of :func:`optimal_positions` for B groups.

    Attributes
    ----------
    positions : ndarray, shape (B, 2)
    scores : ndarray, shape (B,)
    unique : ndarray of bool, shape (B,)
    runner_up_scores : ndarray, shape (B,)
        Score of the best distinct local maximum after the first (0 if none).
    n_maxima : ndarray of int, shape (B,)
    n_iterations : int
    converged : ndarray of bool, shape (B,)
    """

    positions: FloatArray
    scores: FloatArray
    unique: np.ndarray
    runner_up_scores: FloatArray
    n_maxima: np.ndarray
    n_iterations: int
    converged: np.ndarray
    extra: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.scores)

    def __repr__(self) -> str:
        return f"PlacementBatch(n={len(self)}, mean_score={float(np.mean(self.scores)):.4g})"


def _facing_dirs(tgt: FloatArray, spec: ViewSpec) -> FloatArray:
    psi = tgt[..., 2] + spec.facing_offset
    return np.stack([np.cos(psi), np.sin(psi)], axis=-1)


def _seeds(tgt: FloatArray, mask: np.ndarray, spec: ViewSpec) -> tuple[FloatArray, np.ndarray]:
    """Seed points (B, S, 2) and their validity (B, S)."""
    b, k = mask.shape
    pos = tgt[..., :2]
    own = pos + spec.d_opt * _facing_dirs(tgt, spec)  # (B, K, 2)
    w = mask[..., None].astype(float)
    centroid = (own * w).sum(axis=1) / np.maximum(w.sum(axis=1), 1.0)  # (B, 2)
    seeds = [own, centroid[:, None, :]]
    valid = [mask, np.ones((b, 1), dtype=bool)]
    if k > 1:
        i, j = np.triu_indices(k, 1)
        pi, pj = pos[:, i], pos[:, j]  # (B, P, 2)
        delta = pj - pi
        dist = np.hypot(delta[..., 0], delta[..., 1])
        safe = np.maximum(dist, 1e-12)
        # ring intersection: a along the chord, h across it (h = 0: touching or apart)
        a = np.clip(dist / 2.0, 0.0, None)
        h = np.sqrt(np.clip(spec.d_opt**2 - a**2, 0.0, None))
        unit = delta / safe[..., None]
        normal = np.stack([-unit[..., 1], unit[..., 0]], axis=-1)
        mid = pi + a[..., None] * unit
        pair_ok = mask[:, i] & mask[:, j]
        for sign in (1.0, -1.0):
            seeds.append(mid + sign * h[..., None] * normal)
            valid.append(pair_ok)
    return np.concatenate(seeds, axis=1), np.concatenate(valid, axis=1)


def _log_objective(
    px: FloatArray, py: FloatArray, tgt: FloatArray, fdir: FloatArray, m: FloatArray | None,
    spec: ViewSpec,
) -> tuple[FloatArray, ...]:
    """``log prod_k E_k`` at seeds (B, S), its gradient and Hessian, component-wise.

    Returns ``val, gx, gy, hxx, hxy, hyy``, each (B, S). Written out per
    component because the arrays are small and numpy's per-call cost dominates.
    """
    dx = px[:, :, None] - tgt[:, None, :, 0]  # (B, S, K)
    dy = py[:, :, None] - tgt[:, None, :, 1]
    r = np.maximum(np.sqrt(dx * dx + dy * dy), 1e-12)
    ux, uy = dx / r, dy / r
    fx, fy = fdir[:, None, :, 0], fdir[:, None, :, 1]
    c = ux * fx + uy * fy
    oc = np.maximum(1.0 + c, _LOG_FLOOR)
    inv_s2 = 1.0 / spec.sigma**2
    z = (r - spec.d_opt) / spec.sigma
    val = np.log(0.5 * oc) - 0.5 * z * z
    gcx, gcy = (fx - c * ux) / r, (fy - c * uy) / r  # grad of c
    kd = -z / spec.sigma
    gx = kd * ux + gcx / oc
    gy = kd * uy + gcy / oc
    q = 1.0 - spec.d_opt / r  # (r - d_opt) / r
    uxx, uxy, uyy = ux * ux, ux * uy, uy * uy
    ir2oc = 1.0 / (r * r * oc)
    ioc2 = 1.0 / (oc * oc)
    c3 = 3.0 * c
    hxx = -(uxx + q * (1.0 - uxx)) * inv_s2 + (c3 * uxx - 2.0 * fx * ux - c) * ir2oc
    hxx -= gcx * gcx * ioc2
    hyy = -(uyy + q * (1.0 - uyy)) * inv_s2 + (c3 * uyy - 2.0 * fy * uy - c) * ir2oc
    hyy -= gcy * gcy * ioc2
    hxy = -uxy * (1.0 - q) * inv_s2 + (c3 * uxy - fx * uy - fy * ux) * ir2oc - gcx * gcy * ioc2
    parts = (val, gx, gy, hxx, hxy, hyy)
    if m is None:
        return tuple(t.sum(-1) for t in parts)
    return tuple((t * m).sum(-1) for t in parts)


def _newton_ascent(
    p: FloatArray, tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, *, xtol: float
) -> tuple[FloatArray, FloatArray, tuple[FloatArray, ...], np.ndarray, int, int]:
    """Trust-region Newton ascent of all seeds at once.

    Returns points (B, S, 2), log values, Hessian components, converged flags,
    iterations and evaluations. Seeds whose step turns non-finite (a degenerate
    spot such as two coincident targets) stop where they are.
    """
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _newton_loop(p, tgt, mask, spec, xtol)


def _newton_loop(
    p: FloatArray, tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, xtol: float
) -> tuple[FloatArray, FloatArray, tuple[FloatArray, ...], np.ndarray, int, int]:
    fdir = _facing_dirs(tgt, spec)
    m = None if mask.all() else mask[:, None, :].astype(float)
    # a seed exactly on a target has no direction to it: nudge it in front of that target
    gap = np.linalg.norm(p[:, :, None, :] - tgt[:, None, :, :2], axis=-1)  # (B, S, K)
    hit = (gap < 1e-9 * spec.d_opt) & mask[:, None, :]
    nudge = (hit[..., None] * fdir[:, None]).sum(axis=2) * (1e-3 * spec.d_opt)
    p = p + nudge
    px, py = p[..., 0].copy(), p[..., 1].copy()
    val, gx, gy, hxx, hxy, hyy = _log_objective(px, py, tgt, fdir, m, spec)
    radius = np.full(px.shape, spec.sigma)
    done = np.zeros(px.shape, dtype=bool)
    n_eval = px.size
    floor_shift = 1e-6 / spec.sigma**2
    iterations = 0
    for iterations in range(1, _MAX_ITER + 1):  # noqa: B007 (reported after the loop)
        # shift the Hessian until it is negative definite: always an ascent direction
        lam_max = 0.5 * (hxx + hyy) + np.sqrt(0.25 * (hxx - hyy) ** 2 + hxy * hxy)
        shift = np.maximum(lam_max + floor_shift, 0.0)
        a, d = hxx - shift, hyy - shift
        det = a * d - hxy * hxy
        sx = (hxy * gy - d * gx) / det
        sy = (hxy * gx - a * gy) / det
        length = np.sqrt(sx * sx + sy * sy)
        # a degenerate seed (on a target, or a flat plateau) stops where it is
        bad = ~np.isfinite(length)
        done |= bad
        sx, sy, length = np.where(bad, 0.0, sx), np.where(bad, 0.0, sy), np.where(bad, 0.0, length)
        # converged: a full Newton step this short, or a gain below rounding of log E
        gain = 0.5 * (gx * sx + gy * sy)
        done |= (length <= xtol) | (gain <= 1e-15 * (1.0 + np.abs(val)))
        if done.all():
            break
        scale = np.where(done, 0.0, np.minimum(1.0, radius / np.maximum(length, 1e-300)))
        tx, ty = px + scale * sx, py + scale * sy
        trial = _log_objective(tx, ty, tgt, fdir, m, spec)
        n_eval += int((~done).sum())
        better = (trial[0] >= val) & ~done & np.isfinite(trial[0])
        px, py = np.where(better, tx, px), np.where(better, ty, py)
        val, gx, gy, hxx, hxy, hyy = (
            np.where(better, new, old)
            for new, old in zip(trial, (val, gx, gy, hxx, hxy, hyy), strict=True)
        )
        radius = np.where(better, np.minimum(2.0 * radius, 4.0 * spec.d_opt), 0.25 * radius)
        done |= radius <= xtol
    return np.stack([px, py], axis=-1), val, (hxx, hxy, hyy), done, iterations, n_eval


def _as_groups(targets: Any, mask: Any) -> tuple[FloatArray, np.ndarray]:
    tgt = as_points(targets, "targets", 3)
    if tgt.ndim != 3 or tgt.shape[1] == 0:
        raise InputShapeError(
            f"targets must have shape (B, K, 3) with K >= 1, got shape {tgt.shape}"
        )
    if mask is None:
        m = np.ones(tgt.shape[:2], dtype=bool)
    else:
        m = np.asarray(mask, dtype=bool)
        if m.shape != tgt.shape[:2]:
            raise InputShapeError(f"mask must have shape {tgt.shape[:2]}, got shape {m.shape}")
        if not m.any(axis=1).all():
            bad = int(np.flatnonzero(~m.any(axis=1))[0])
            raise InputShapeError(f"mask[{bad}] selects no target; every group needs one")
    return tgt, m


def _solve(
    tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, unique_rtol: float, xtol: float
) -> dict[str, Any]:
    seeds, valid = _seeds(tgt, mask, spec)
    p, _, (hxx, hxy, hyy), done, nit, nfev = _newton_ascent(seeds, tgt, mask, spec, xtol=xtol)
    b, s, _ = p.shape
    # true scores, with the fov / max_range cut-offs; padding targets count as factor 1
    e = np.asarray(evaluate(p[:, :, None, :], tgt[:, None], spec))  # (B, S, K)
    score = np.where(mask[:, None, :], e, 1.0).prod(-1)
    if spec.fov is not None:
        ok = np.stack([np.asarray(fits_in_fov(p[i], tgt[i][mask[i]], spec.fov)) for i in range(b)])
        score = np.where(ok, score, 0.0)
    with np.errstate(over="ignore", invalid="ignore"):
        lam_max = 0.5 * (hxx + hyy) + np.sqrt(0.25 * (hxx - hyy) ** 2 + hxy * hxy)
    on_target = (
        np.linalg.norm(p[:, :, None, :] - tgt[:, None, :, :2], axis=-1) < 1e-6 * spec.d_opt
    ) & mask[:, None, :]
    is_max = valid & (lam_max < 0) & ~on_target.any(axis=-1)
    # merge seeds that reached the same maximum; keep the first of each cluster
    merge = 1e-6 * (spec.d_opt + spec.sigma)
    gap = np.linalg.norm(p[:, :, None] - p[:, None], axis=-1)  # (B, S, S)
    same = (gap <= merge) & is_max[:, None, :] & is_max[:, :, None]
    earlier = np.tril(np.ones((s, s), dtype=bool), -1)
    first = is_max & ~(same & earlier).any(axis=-1)
    ranked = np.where(first, score, -1.0)
    order = np.argsort(-ranked, axis=1, kind="stable")
    rows = np.arange(b)
    best = order[:, 0]
    # a group with no valid maximum (cannot happen for sane input) falls back to seed 0
    best = np.where(first[rows, best], best, 0)
    second = np.where(s > 1, ranked[rows, order[:, 1]] if s > 1 else -1.0, -1.0)
    best_score = score[rows, best]
    runner = np.clip(second, 0.0, None)
    unique = runner < (1.0 - unique_rtol) * best_score
    return {
        "positions": p[rows, best],
        "scores": best_score,
        "unique": unique,
        "runner_up": runner,
        "n_maxima": first.sum(axis=1),
        "converged": done.all(axis=1),
        "nit": nit,
        "nfev": nfev,
        "points": p,
        "point_scores": np.where(first, score, -1.0),
        "order": order,
    }


def optimal_positions(
    targets: Any,
    spec: ViewSpec,
    *,
    mask: Any = None,
    unique_rtol: float = UNIQUE_RTOL,
    xtol: float = 1e-10,
) -> PlacementBatch:
    """Place one camera for each of B target groups in one vectorised call.

    Parameters
    ----------
    targets : array_like, shape (B, K, 3)
        B groups of up to K target poses (x, y, phi); pad short groups and
        mark the real entries in ``mask``.
    spec : ViewSpec
    mask : array_like of bool, shape (B, K), optional
        True for real targets. Default: all real.
    unique_rtol : float, optional
        Relative tolerance of the uniqueness test (see :data:`UNIQUE_RTOL`).
    xtol : float, optional
        Newton step length at which a seed counts as converged.

    Returns
    -------
    PlacementBatch

    Examples
    --------
    >>> spec = ViewSpec(2.0, 0.4)
    >>> groups = [[[0, 0, np.pi / 2], [1, 0, np.pi / 2]], [[5, 5, 0.0], [0, 0, 0]]]
    >>> batch = optimal_positions(groups, spec, mask=[[True, True], [True, False]])
    >>> batch.positions.round(5)
    array([[0.5    , 1.93919],
           [7.     , 5.     ]])
    """
    if not 0 <= unique_rtol < 1:
        raise ValueError(f"unique_rtol must be in [0, 1), got {unique_rtol!r}")
    tgt, m = _as_groups(targets, mask)
    out = _solve(tgt, m, spec, unique_rtol, xtol)
    return PlacementBatch(
        positions=out["positions"],
        scores=out["scores"],
        unique=out["unique"],
        runner_up_scores=out["runner_up"],
        n_maxima=out["n_maxima"],
        n_iterations=out["nit"],
        converged=out["converged"],
    )


def grid_search_position(
    targets: Any, spec: ViewSpec, *, spacing: float | None = None, refine: bool = True
) -> tuple[FloatArray, float, int]:
    """Brute-force reference for eqs. (4)-(5): a dense grid, then a local refinement.

    The grid covers the targets' bounding box grown by ``spec.reach`` (outside
    it every factor is below 1.2e-4). The refinement is Nelder-Mead
    (``scipy.optimize.minimize``) from the best grid point, independent of the
    Newton method of :func:`optimal_position`; it is what tests and benchmarks
    compare against.

    Parameters
    ----------
    targets : array_like, shape (K, 3)
    spec : ViewSpec
    spacing : float, optional
        Grid spacing; default ``spec.sigma / 40``.
    refine : bool, optional
        Polish the best grid point locally (default True).

    Returns
    -------
    position : ndarray, shape (2,)
    score : float
    n_points : int
        Grid points evaluated.

    Examples
    --------
    >>> pos, score, n = grid_search_position([[0, 0, 0.0], [1, 0, 0.0]], ViewSpec(2.0, 0.4))
    >>> ours = optimal_position([[0, 0, 0.0], [1, 0, 0.0]], ViewSpec(2.0, 0.4))
    >>> bool(abs(score - ours.score) < 1e-9)
    True
    """
    from scipy.optimize import minimize

    tgt = as_points(targets, "targets", 3).reshape(-1, 3)
    step = spec.sigma / 40.0 if spacing is None else spacing
    lo = tgt[:, :2].min(axis=0) - spec.reach
    hi = tgt[:, :2].max(axis=0) + spec.reach
    xs = np.arange(lo[0], hi[0] + step, step)
    ys = np.arange(lo[1], hi[1] + step, step)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    values = np.asarray(evaluate_combined(grid, tgt, spec))
    idx = np.unravel_index(int(np.argmax(values)), values.shape)
    best, score = grid[idx], float(values[idx])
    if refine and score > 0:
        res = minimize(
            lambda p: -float(evaluate_combined(p, tgt, spec)), best, method="Nelder-Mead",
            options={"xatol": 1e-12, "fatol": 1e-16, "initial_simplex": best + step * np.array(
                [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), "maxiter": 4000},
        )
        if -res.fun >= score:
            best, score = np.asarray(res.x), float(-res.fun)
    return best, score, int(values.size)


def optimal_position(
    targets: Any,
    spec: ViewSpec,
    *,
    unique_rtol: float = UNIQUE_RTOL,
    xtol: float = 1e-10,
) -> Placement:
    """The best position of one camera watching all ``targets``, eqs. (4)-(5).

    Parameters
    ----------
    targets : array_like, shape (K, 3) or (3,)
        Target poses (x, y, phi), phi in radians.
    spec : ViewSpec
    unique_rtol : float, optional
        A second distinct local maximum scoring at least
        ``(1 - unique_rtol) * score`` makes the placement not unique.
    xtol : float, optional
        Convergence tolerance on the Newton step length.

    Returns
    -------
    Placement

    Examples
    --------
    Fig. 2 of the paper: one target at the origin facing +y.

    >>> spec = ViewSpec(2.0, 0.4)
    >>> optimal_position([0.0, 0.0, np.pi / 2], spec)
    Placement(position=(1.22465e-16, 2), score=1, unique=True, n_maxima=1, method='closed-form')

    Two targets facing each other admit two mirror-image optima:

    >>> optimal_position([[-1, 0, 0.0], [1, 0, np.pi]], spec).unique
    False
    """
    if not 0 <= unique_rtol < 1:
        raise ValueError(f"unique_rtol must be in [0, 1), got {unique_rtol!r}")
    tgt = as_points(targets, "targets", 3)
    if tgt.ndim == 1:
        tgt = tgt[None]
    if tgt.ndim != 2 or tgt.shape[0] == 0:
        raise InputShapeError(f"targets must have shape (K, 3) with K >= 1, got shape {tgt.shape}")
    if tgt.shape[0] == 1:
        psi = tgt[0, 2] + spec.facing_offset
        pos = tgt[0, :2] + spec.d_opt * np.array([math.cos(psi), math.sin(psi)])
        score = float(evaluate_combined(pos, tgt, spec))
        return Placement(pos, score, True, pos[None], np.array([score]), 0, 1, True, "closed-form")
    out = _solve(tgt[None], np.ones((1, tgt.shape[0]), dtype=bool), spec, unique_rtol, xtol)
    order = out["order"][0]
    pts, pscore = out["points"][0], out["point_scores"][0]
    keep = order[pscore[order] >= 0]
    maxima, maxima_scores = pts[keep], pscore[keep]
    position, score = out["positions"][0], float(out["scores"][0])
    method = "newton"
    if score <= 0.0 and (spec.fov is not None or spec.max_range is not None):
        position, score, _ = grid_search_position(tgt, spec, spacing=spec.sigma / 10)
        method = "newton+grid"
    return Placement(
        position=position,
        score=score,
        unique=bool(out["unique"][0]),
        maxima=maxima,
        maxima_scores=maxima_scores,
        n_iterations=int(out["nit"]),
        n_evaluations=int(out["nfev"]),
        converged=bool(out["converged"][0]),
        method=method,
    )
