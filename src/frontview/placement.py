"""Optimal camera placement, eqs. (4) and (5).

One target has a closed form (:func:`front_optima`): the camera stands
``d_opt`` in front of it along ``phi + facing_offset`` and scores 1; with a
``max_range`` shorter than ``d_opt`` it stands at ``max_range`` instead, where
eq. (1) is largest among the points in range. For a group of targets the score
``prod_k E_k`` is maximised from a small set of geometric seeds (each target's
own optimum, their centroid, and every pairwise intersection of the
``d_opt`` rings), climbed together by a vectorised trust-region Newton method on
``log E`` with the analytic Hessian. The converged points are the local maxima
found; they decide :attr:`Placement.unique`.

The batched :func:`optimal_positions` runs all groups of a planning step in one
set of array operations; each iteration works on the seeds still climbing only,
with the targets on the leading axis so the sums over them are row additions.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._newton_scalar import _LOG_FLOOR, climb_all
from ._validate import FloatArray, as_points
from .errors import InputShapeError, ParameterError, PlanningError
from .evaluation import ViewSpec, _evaluate_pairs, evaluate_combined

__all__ = [
    "GRID_BUDGET",
    "MAX_GROUP_TARGETS",
    "MAX_SEEDS",
    "UNIQUE_RTOL",
    "WORK_BUDGET",
    "Placement",
    "PlacementBatch",
    "front_optima",
    "grid_search_position",
    "optimal_position",
    "optimal_positions",
]

UNIQUE_RTOL = 0.05
"""Default ``unique_rtol``: a second local maximum scoring at least
``(1 - 0.05) * best`` makes a placement ambiguous (paper, Section IV.B step 2)."""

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


def front_optima(targets: Any, spec: ViewSpec) -> tuple[FloatArray, FloatArray]:
    """Eq. (4) for single targets in closed form: positions (K, 2) and scores (K,).

    The facing term, eq. (2), is 1 along the ray ``phi + facing_offset`` from
    the target and below 1 off it, while eq. (1) depends on the distance only:
    the optimum is on that ray, at ``d_opt`` (score 1), or at ``max_range`` when
    that is shorter (eq. 1 grows towards ``d_opt``, and beyond ``max_range``
    E = 0), scoring ``exp(-0.5 ((max_range - d_opt) / sigma)^2)``. The point is
    pulled in by a few units in the last place where rounding would put it
    just beyond ``max_range``. This is the one closed form behind
    :func:`optimal_position`, :func:`optimal_positions` for one-target groups,
    the planner's singletons and :func:`frontview.policies.front_positions`.

    Parameters
    ----------
    targets : array_like, shape (K, 3)
    spec : ViewSpec

    Examples
    --------
    >>> pos, score = front_optima([[0.0, 0.0, 0.0]], ViewSpec(2.0, 0.4, max_range=1.5))
    >>> pos.round(12), score.round(6)  # exp(-0.5 (0.5 / 0.4)^2) = exp(-0.78125)
    (array([[1.5, 0. ]]), array([0.457833]))
    """
    tgt = as_points(targets, "targets", 3).reshape(-1, 3)
    dist = spec.d_opt if spec.max_range is None else min(spec.d_opt, spec.max_range)
    psi = tgt[:, 2] + spec.facing_offset
    unit = np.stack([np.cos(psi), np.sin(psi)], axis=-1)
    goals = tgt[:, :2] + dist * unit
    if spec.max_range is not None and spec.max_range < spec.d_opt:
        # the kernel's own distance: a point rounded beyond max_range would score 0
        lengths = np.full(len(tgt), float(dist))
        for _ in range(64):
            d = goals - tgt[:, :2]
            over = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) > spec.max_range
            if not over.any():
                break
            ulp = np.maximum(np.spacing(np.abs(tgt[over, :2]).max(axis=1)), np.spacing(dist))
            lengths[over] -= 4.0 * ulp
            goals[over] = tgt[over, :2] + lengths[over, None] * unit[over]
    scores = _evaluate_pairs(goals, tgt, spec)
    return goals, scores


@functools.lru_cache(maxsize=64)
def _pairs(k: int) -> tuple[np.ndarray, np.ndarray]:
    i, j = np.triu_indices(k, 1)
    return i, j


def _complex_targets(tgt: FloatArray, spec: ViewSpec) -> tuple[np.ndarray, np.ndarray]:
    """Target positions and desired viewing directions as complex numbers, (B, K) each."""
    return tgt[..., 0] + 1j * tgt[..., 1], np.exp(1j * (tgt[..., 2] + spec.facing_offset))


def _seed_count(k: int, max_seeds: int) -> int:
    """Seeds :func:`_seeds` makes for groups of ``k`` targets under ``max_seeds``."""
    full = k + 1 + k * (k - 1)
    if full <= max_seeds:
        return full
    own = min(k, max_seeds - 1)
    return own + 1 + 2 * ((max_seeds - 1 - own) // 2)


def _seeds(
    tz: np.ndarray, f: np.ndarray, mask: np.ndarray, spec: ViewSpec, max_seeds: int
) -> tuple[np.ndarray, np.ndarray]:
    """Seed points (B, S) complex and their validity (B, S).

    Each target's own optimum, their centroid, and both intersections of every
    pair of ``d_opt`` rings (the chord midpoint when the rings do not meet).
    Past ``max_seeds`` (large groups: the pairs grow with ``K^2``) only the
    closest pairs of each group give ring seeds, and beyond that only evenly
    spaced targets give their own optimum.
    """
    b, k = mask.shape
    own = tz + spec.d_opt * f  # (B, K)
    centroid = (own * mask).sum(axis=1) / np.maximum(mask.sum(axis=1), 1)
    n_own = min(k, max_seeds - 1)
    if n_own < k:  # thinned: evenly spaced targets of the group
        cols = np.unique(np.linspace(0, k - 1, n_own).round().astype(np.int64))
        seeds, valid = [own[:, cols], centroid[:, None]], [mask[:, cols], np.ones((b, 1), bool)]
    else:
        seeds, valid = [own, centroid[:, None]], [mask, np.ones((b, 1), dtype=bool)]
    if k > 1:
        i, j = _pairs(k)
        n_pairs = i.size if k + 1 + k * (k - 1) <= max_seeds else (max_seeds - 1 - n_own) // 2
        if n_pairs < i.size and n_pairs > 0:
            # the closest pairs of each group (rings that meet near both targets)
            gap = np.where(mask[:, i] & mask[:, j], np.abs(tz[:, j] - tz[:, i]), np.inf)
            pick = np.argpartition(gap, n_pairs - 1, axis=1)[:, :n_pairs]  # (B, n_pairs)
            i, j = i[pick], j[pick]
        elif n_pairs <= 0:
            i = j = np.zeros((b, 0), dtype=np.int64)
        else:
            i, j = np.broadcast_to(i, (b, i.size)), np.broadcast_to(j, (b, j.size))
        rows = np.arange(b)[:, None]
        zi = tz[rows, i]
        delta = tz[rows, j] - zi
        half = 0.5 * np.abs(delta)
        unit = delta / np.maximum(2.0 * half, 1e-12)
        mid = zi + half * unit
        across = 1j * np.sqrt(np.maximum(spec.d_opt**2 - half * half, 0.0)) * unit
        pair_ok = mask[rows, i] & mask[rows, j]
        seeds += [mid + across, mid - across]
        valid += [pair_ok, pair_ok]
    points, ok = np.concatenate(seeds, axis=1), np.concatenate(valid, axis=1)
    # seeds of padding targets are not climbed (ok is False): park them on the centroid
    return np.where(ok, points, centroid[:, None]), ok


def _log_objective(
    z: np.ndarray, tz: np.ndarray, f: np.ndarray, m: FloatArray | None, spec: ViewSpec
) -> tuple[FloatArray, np.ndarray, FloatArray, np.ndarray]:
    """``log prod_k E_k`` at seeds ``z`` (B, S), with gradient and Hessian, in complex form.

    Points and vectors are complex numbers ``x + iy`` (targets ``tz``, facing
    directions ``f``, both (K, B): targets lead, so the sums over them are fast
    additions of whole rows). A symmetric 2 x 2 matrix is stored as its half
    trace ``t`` and ``w = (h_xx - h_yy) / 2 + i h_xy``, so that ``H v = t v + w conj(v)``
    and its eigenvalues are ``t +- |w|``. This halves the number of numpy calls,
    which dominate at these array sizes. ``m`` (K, B, 1) weights padding targets 0.

    Returns ``val`` (B, S), gradient ``g`` (B, S) complex, ``t`` (B, S), ``w`` (B, S) complex.
    """
    d = z[None] - tz[:, :, None]  # (K, B, S)
    dx, dy = d.real, d.imag
    ir = 1.0 / np.sqrt(np.maximum(dx * dx + dy * dy, 1e-24))
    u = d * ir
    fk = f[:, :, None]
    c = u.real * fk.real + u.imag * fk.imag
    ioc = 1.0 / np.maximum(1.0 + c, _LOG_FLOOR)
    inv_s = 1.0 / spec.sigma
    zz = inv_s / ir - spec.d_opt * inv_s  # (r - d_opt) / sigma
    val = -np.log(ioc) - 0.5 * zz * zz  # + log(1/2) per target, a constant left out
    gc = (fk - c * u) * ir  # gradient of c
    g = gc * ioc - (zz * inv_s) * u
    # Hessians: distance term -[(1-q) u u^T + q I] / s^2 with 1 - q = d_opt / r; facing term
    # from c's Hessian [-(f u^T + u f^T) - c I + 3c u u^T] / r^2 and -grad(c) grad(c)^T / oc^2.
    dr = spec.d_opt * ir
    ir2oc = ir * ir * ioc
    hoc2 = 0.5 * ioc * ioc
    gx, gy = gc.real, gc.imag
    t = (dr - 2.0) * (0.5 * inv_s * inv_s) - 0.5 * c * ir2oc - (gx * gx + gy * gy) * hoc2
    w = (dr * (-0.5 * inv_s * inv_s) + 1.5 * c * ir2oc) * (u * u)
    w -= (fk * ir2oc) * u + gc * gc * hoc2
    if m is not None:
        val, g, t, w = val * m, g * m, t * m, w * m
    return val.sum(0), g.sum(0), t.sum(0), w.sum(0)


def _newton_ascent(
    z: np.ndarray, tz: np.ndarray, f: np.ndarray, mask: np.ndarray, valid: np.ndarray,
    spec: ViewSpec, *, xtol: float, weights: FloatArray | None = None,
) -> tuple[np.ndarray, FloatArray, np.ndarray, int, int]:
    """Trust-region Newton ascent of the ``valid`` seeds ``z`` (B, S, complex) at once.

    Returns points (B, S, complex), the Hessian's largest eigenvalue (inf for a
    seed merged into another's maximum, 0 for seeds not climbed), converged flags
    (True for seeds not climbed), iterations and evaluations. Seeds whose step
    turns non-finite (a degenerate spot such as two coincident targets) stop
    where they are. ``weights`` (B, K) count coincident targets merged into one
    column (see :func:`_collapse`); None means the 0/1 ``mask``.
    """
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _newton_loop(z, tz, f, mask, valid, spec, xtol, weights)


def _newton_loop(
    z: np.ndarray, tz: np.ndarray, f: np.ndarray, mask: np.ndarray, valid: np.ndarray,
    spec: ViewSpec, xtol: float, weights: FloatArray | None = None,
) -> tuple[np.ndarray, FloatArray, np.ndarray, int, int]:
    # a seed exactly on a target has no direction to it: nudge it in front of that target
    hit = (np.abs(z[:, :, None] - tz[:, None, :]) < 1e-9 * spec.d_opt) & mask[:, None, :]
    if hit.any():
        z = z + (hit * f[:, None, :]).sum(axis=2) * (1e-3 * spec.d_opt)
    b, s = z.shape
    tz, f = np.ascontiguousarray(tz.T), np.ascontiguousarray(f.T)  # (K, B), see _log_objective
    if weights is not None:
        m: FloatArray | None = np.ascontiguousarray(weights.T)[:, :, None]
    else:
        m = None if mask.all() else mask.T[:, :, None].astype(float)

    def objective(at: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, ...]:
        out = _log_objective(at[:, None], tz[:, rows], f[:, rows],
                             None if m is None else m[:, rows], spec)
        return tuple(o[:, 0] for o in out)

    # Only seeds still climbing are iterated (``act``: flat seed indices, ascending, with
    # their state in compact arrays): most converge within a few iterations and a handful
    # take ~20, so this does about a fifth of the work of iterating every seed throughout.
    # Seeds that finished keep their point and value in the flat arrays ``zf``, ``valf``.
    zf = np.array(z, dtype=complex).reshape(-1)
    act = np.flatnonzero(valid)
    rows = act // s
    za = zf[act]
    va, ga, ta, wa = objective(za, rows)
    valf = np.full(b * s, -np.inf)
    valf[act] = va
    lam = np.zeros(b * s)  # largest Hessian eigenvalue of each finished seed
    settled = np.zeros(b * s, dtype=bool)  # climbed seeds that finished (or merged)
    ra = np.full(act.size, spec.sigma)  # trust radii
    n_eval = act.size
    floor_shift = 1e-6 / spec.sigma**2
    merge_radius = spec.sigma / 20.0
    iterations = 0
    for iterations in range(1, _MAX_ITER + 1):  # noqa: B007 (reported after the loop)
        # shift the Hessian until it is negative definite: always an ascent direction
        aw = np.abs(wa)
        tt = ta - np.maximum(ta + aw + floor_shift, 0.0)
        step = (wa * np.conj(ga) - tt * ga) / (tt * tt - aw * aw)
        length = np.abs(step)
        # converged: a full Newton step this short, or a gain below rounding of log E;
        # a degenerate seed (on a target, or a flat plateau) stops where it is
        gain = 0.5 * (ga.real * step.real + ga.imag * step.imag)
        stop = ~np.isfinite(length) | (length <= xtol) | (gain <= 1e-15 * (1.0 + np.abs(va)))
        if stop.any():
            settled[act[stop]] = True
            lam[act[stop]] = (ta + aw)[stop]
            go = ~stop
            act, rows, za, va, ga, ta, wa, ra, step, length = (
                x[go] for x in (act, rows, za, va, ga, ta, wa, ra, step, length)
            )
            if act.size == 0:
                break
        trial = za + np.minimum(1.0, ra / np.maximum(length, 1e-300)) * step
        tval, tg, tt_, tw = objective(trial, rows)
        n_eval += act.size
        better = (tval >= va) & np.isfinite(tval)
        za, va, ga, ta, wa = (np.where(better, new, old) for new, old in
                              ((trial, za), (tval, va), (tg, ga), (tt_, ta), (tw, wa)))
        zf[act], valf[act] = za, va
        ra = np.where(better, np.minimum(2.0 * ra, 4.0 * spec.d_opt), 0.25 * ra)
        small = ra <= xtol
        settled[act[small]] = True
        # a climbing seed that enters the close neighbourhood (sigma / 20) of a finished,
        # higher seed would end there: it merges now instead of crawling the last metres
        peers = rows[:, None] * s + np.arange(s)  # (N, S) flat indices of each seed's group
        joins = settled[peers] & (valf[peers] > va[:, None])
        joins &= np.abs(zf[peers] - za[:, None]) < merge_radius
        merged = joins.any(axis=1) & ~small
        stop = merged | small
        if stop.any():
            settled[act[stop]] = True
            lam[act[stop]] = np.where(merged, np.inf, ta + np.abs(wa))[stop]
            go = ~stop
            act, rows, za, va, ga, ta, wa, ra = (
                x[go] for x in (act, rows, za, va, ga, ta, wa, ra)
            )
            if act.size == 0:
                break
    lam[act] = ta + np.abs(wa)  # seeds still climbing after the last iteration
    done = ~valid.reshape(-1) | settled
    return zf.reshape(b, s), lam.reshape(b, s), done.reshape(b, s), iterations, n_eval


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


#: one group with at most this many seed-target pairs climbs on Python scalars (see
#: :mod:`frontview._newton_scalar`): faster than numpy below this size
SCALAR_MAX_PAIRS = 40

MAX_SEEDS = 1024
"""Most seeds climbed per group. The full set, ``K^2 + 1`` for K targets, fits up to
K = 31; larger groups keep their closest pairs' ring seeds (see :func:`_seeds`)."""

WORK_BUDGET = 1 << 18
"""Seed-target pairs one Newton batch holds (about 50 MB of temporaries). Groups
are climbed in chunks of rows within it, and a group too large for it climbs fewer
seeds: the cost of a placement grows linearly with its number of targets."""

MAX_GROUP_TARGETS = 1_000_000
"""Most targets in one group; a larger request is refused before any work."""

COINCIDENT = 1e-6
"""Targets of one group closer than ``COINCIDENT * sigma`` and facing within
``COINCIDENT`` radians of each other climb as one target counted several times
(:func:`_collapse`): coincident targets cost the climb nothing extra. Their
scores are still computed with every target."""

_COLLAPSE_MIN = 4  # groups with fewer targets are not searched for coincident ones


def _collapse(
    tgt: FloatArray, mask: np.ndarray, spec: ViewSpec
) -> tuple[FloatArray, np.ndarray, FloatArray] | None:
    """Merge (near-)coincident targets of each group: packed targets, mask and weights.

    Returns None when no two targets of a group coincide (the usual case: the
    climb then runs on the targets as given). Otherwise targets (B, U, 3), mask
    (B, U) and weights (B, U), the number of targets each column stands for;
    the representative is the first target of its cell.
    """
    b, k = mask.shape
    if k < _COLLAPSE_MIN:
        return None
    rows, cols = np.nonzero(mask)
    pts = tgt[rows, cols]
    origin = tgt[rows, mask.argmax(axis=1)[rows]]
    step = COINCIDENT * spec.sigma
    psi = np.mod(pts[:, 2] + spec.facing_offset, 2.0 * math.pi)
    keys = np.stack([rows.astype(np.float64), np.floor((pts[:, 0] - origin[:, 0]) / step),
                     np.floor((pts[:, 1] - origin[:, 1]) / step), np.floor(psi / COINCIDENT)],
                    axis=1)
    uniq, first, counts = np.unique(keys, axis=0, return_index=True, return_counts=True)
    if uniq.shape[0] == rows.size:
        return None
    urow = uniq[:, 0].astype(np.int64)  # sorted by row first
    per_row = np.bincount(urow, minlength=b)
    u = int(per_row.max())
    slot = np.arange(urow.size) - (np.cumsum(per_row) - per_row)[urow]
    rep = pts[first]
    packed = np.broadcast_to(rep[np.searchsorted(urow, np.arange(b))][:, None], (b, u, 3)).copy()
    packed[urow, slot] = rep
    weights = np.zeros((b, u))
    weights[urow, slot] = counts
    return packed, weights > 0, weights


def _solve(
    tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, unique_rtol: float, xtol: float,
    *, compiled: bool = False,
) -> dict[str, Any]:
    """Place B groups: merge coincident targets, bound the seeds, climb in chunks of rows."""
    b, k = mask.shape
    if k > MAX_GROUP_TARGETS:
        raise PlanningError(
            f"placement: a group of {k} targets exceeds the budget of {MAX_GROUP_TARGETS}"
        )
    merged = _collapse(tgt, mask, spec)
    climb_tgt, climb_mask, weights = (tgt, mask, None) if merged is None else merged
    u = climb_mask.shape[1]
    max_seeds = max(2, min(MAX_SEEDS, WORK_BUDGET // max(u, k)))
    s = _seed_count(u, max_seeds)
    per_chunk = max(1, min(WORK_BUDGET // (s * max(u, k)), (16 * WORK_BUDGET) // (s * s)))
    if per_chunk >= b:
        return _solve_rows(tgt, mask, climb_tgt, climb_mask, weights, spec, unique_rtol, xtol,
                           max_seeds, compiled=compiled)
    parts = [
        _solve_rows(tgt[c], mask[c], climb_tgt[c], climb_mask[c],
                    None if weights is None else weights[c], spec, unique_rtol, xtol, max_seeds,
                    compiled=compiled)
        for c in (slice(a, a + per_chunk) for a in range(0, b, per_chunk))
    ]
    out: dict[str, Any] = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]
                           if key not in ("nit", "nfev")}
    out["nit"] = max(p["nit"] for p in parts)
    out["nfev"] = sum(p["nfev"] for p in parts)
    return out


def _solve_rows(
    tgt: FloatArray, mask: np.ndarray, climb_tgt: FloatArray, climb_mask: np.ndarray,
    weights: FloatArray | None, spec: ViewSpec, unique_rtol: float, xtol: float,
    max_seeds: int, *, compiled: bool = False,
) -> dict[str, Any]:
    """Seeds and climb on ``climb_tgt`` (merged coincident targets), scores on ``tgt``."""
    ctz, cf = _complex_targets(climb_tgt, spec)
    seeds, valid = _seeds(ctz, cf, climb_mask, spec, max_seeds)
    if compiled and weights is None:
        climb = _compiled_climber()
        z, lam_max, done, nit, nfev = climb(
            np.ascontiguousarray(seeds), np.ascontiguousarray(valid), np.ascontiguousarray(ctz),
            np.ascontiguousarray(cf), np.ascontiguousarray(climb_mask), float(spec.d_opt),
            float(spec.sigma), float(xtol), _MAX_ITER)
    elif (weights is None and tgt.shape[0] == 1
          and seeds.shape[1] * tgt.shape[1] <= SCALAR_MAX_PAIRS):
        pts, lam, ok, nit, nfev = climb_all(
            seeds[0].tolist(), valid[0].tolist(),
            [(complex(a), complex(b)) for a, b, m in zip(ctz[0], cf[0], mask[0], strict=True)
             if m],
            d_opt=spec.d_opt, sigma=spec.sigma, xtol=xtol, max_iter=_MAX_ITER,
        )
        z, lam_max, done = np.array([pts]), np.array([lam]), np.array([ok])
    else:
        z, lam_max, done, nit, nfev = _newton_ascent(seeds, ctz, cf, climb_mask, valid, spec,
                                                     xtol=xtol, weights=weights)
    tz = ctz if weights is None else _complex_targets(tgt, spec)[0]
    b, s = z.shape
    p = np.stack([z.real, z.imag], axis=-1)
    # true scores, with the fov / max_range cut-offs; padding targets count as factor 1
    e = _evaluate_pairs(p[:, :, None, :], tgt[:, None], spec)  # (B, S, K)
    score = np.where(mask[:, None, :], e, 1.0).prod(-1)
    if spec.fov is not None:
        score = np.where(_fits_in_fov(p, tgt, mask, spec.fov), score, 0.0)
    on_target = (np.abs(z[:, :, None] - tz[:, None, :]) < 1e-6 * spec.d_opt) & mask[:, None, :]
    with np.errstate(invalid="ignore"):
        is_max = valid & (lam_max < 0) & ~on_target.any(axis=-1)
    # seeds that reached the same maximum: keep the first of each cluster
    same = np.abs(z[:, :, None] - z[:, None, :]) <= 1e-6 * (spec.d_opt + spec.sigma)
    same &= is_max[:, None, :] & is_max[:, :, None]
    first = is_max & ~(same & _strictly_lower(s)).any(axis=-1)
    ranked = np.where(first, score, -1.0)
    order = np.argsort(-ranked, axis=1, kind="stable")
    rows = np.arange(b)
    # a group with no valid maximum (cannot happen for sane input) falls back to seed 0
    best = np.where(first[rows, order[:, 0]], order[:, 0], 0)
    best_score = score[rows, best]
    runner = np.clip(ranked[rows, order[:, 1]], 0.0, None) if s > 1 else np.zeros(b)
    return {
        "positions": p[rows, best],
        "scores": best_score,
        "unique": runner < (1.0 - unique_rtol) * best_score,
        "runner_up": runner,
        "n_maxima": first.sum(axis=1),
        "converged": done.all(axis=1),
        "nit": nit,
        "nfev": nfev,
        "points": p,
        "point_scores": ranked,
        "order": order,
    }


def _fits_in_fov(p: FloatArray, tgt: FloatArray, mask: np.ndarray, fov: float) -> np.ndarray:
    """:func:`~frontview.evaluation.fits_in_fov` for seeds ``p`` (B, S, 2) of padded groups.

    A padding target takes the bearing of its group's first real target: a
    repeated bearing adds a zero gap, so the widest gap, hence the answer, is the
    unpadded one.
    """
    if fov >= 2.0 * math.pi or tgt.shape[1] <= 1:
        return np.ones(p.shape[:2], dtype=bool)
    bearings = np.arctan2(tgt[:, None, :, 1] - p[..., 1, None],
                          tgt[:, None, :, 0] - p[..., 0, None])  # (B, S, K)
    first = np.argmax(mask, axis=1)  # (B,)
    fill = np.take_along_axis(bearings, first[:, None, None], axis=2)  # (B, S, 1)
    bearings = np.sort(np.where(mask[:, None, :], bearings, fill), axis=-1)
    gaps = np.diff(bearings, axis=-1, append=bearings[..., :1] + 2.0 * math.pi)
    return 2.0 * math.pi - gaps.max(axis=-1) <= fov + 1e-12


@functools.lru_cache(maxsize=64)
def _strictly_lower(s: int) -> np.ndarray:
    return np.tril(np.ones((s, s), dtype=bool), -1)


def optimal_positions(
    targets: Any,
    spec: ViewSpec,
    *,
    mask: Any = None,
    unique_rtol: float = UNIQUE_RTOL,
    xtol: float = 1e-8,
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
    return _optimal_positions(targets, spec, mask, unique_rtol, xtol, compiled=False)


def _optimal_positions(
    targets: Any, spec: ViewSpec, mask: Any, unique_rtol: float, xtol: float, *, compiled: bool
) -> PlacementBatch:
    """:func:`optimal_positions`; ``compiled``: the ascent of :func:`_compiled_climber`."""
    if not 0 <= unique_rtol < 1:
        raise ParameterError(f"unique_rtol must be in [0, 1), got {unique_rtol!r}")
    tgt, m = _as_groups(targets, mask)
    out = _solve(tgt, m, spec, unique_rtol, xtol, compiled=compiled)
    if spec.max_range is not None and spec.max_range < spec.d_opt:
        # the Newton ascent does not see max_range: one-target groups take the closed form
        one = np.flatnonzero(m.sum(axis=1) == 1)
        if one.size:
            goals, scores = front_optima(tgt[one, m[one].argmax(axis=1)], spec)
            out["positions"][one], out["scores"][one] = goals, scores
    return PlacementBatch(
        positions=out["positions"],
        scores=out["scores"],
        unique=out["unique"],
        runner_up_scores=out["runner_up"],
        n_maxima=out["n_maxima"],
        n_iterations=out["nit"],
        converged=out["converged"],
    )


def _optimal_positions_compiled(
    targets: Any, spec: ViewSpec, *, mask: Any = None, unique_rtol: float = UNIQUE_RTOL,
    xtol: float = 1e-8,
) -> PlacementBatch:
    """:func:`optimal_positions` with each group climbed by the compiled scalar twin.

    The region-aware planner's open-plane optima (many groups of two or three
    targets): each group climbs as one small group does on Python scalars
    (:func:`~frontview._newton_scalar.climb_all`), all of them in one compiled
    call. The same placements as :func:`optimal_positions` up to rounding; the
    numpy ascent where numba is missing or turned off (see
    :func:`_compiled_climber`), and for groups with coincident targets.
    """
    return _optimal_positions(targets, spec, mask, unique_rtol, xtol,
                              compiled=_compiled_climber() is not None)


def _compiled_climber() -> Any:
    """:func:`frontview._newton_compiled.climb_groups`, or None without the compiled kernels.

    It follows the world's kernel switch (:func:`frontview.world._kernels.load`:
    numba installed, ``FRONTVIEW_NUMBA`` not 0, :func:`~frontview.world._kernels.use_kernels`).
    """
    from .world import _kernels

    if _kernels.load() is None:
        return None
    from ._newton_compiled import climb_groups

    return climb_groups


GRID_BUDGET = 1 << 23
"""Most camera-target pairs :func:`grid_search_position` evaluates (about 64 MB)."""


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
        Grid spacing; default ``spec.sigma / 40``. A grid that would evaluate more
        than :data:`GRID_BUDGET` camera-target pairs is made coarser to fit.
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
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step > 0):
        raise ParameterError(f"spacing must be a finite number > 0, got {step!r}")
    lo = tgt[:, :2].min(axis=0) - spec.reach
    hi = tgt[:, :2].max(axis=0) + spec.reach
    # estimated before it starts: past the budget the grid gets coarser, never larger
    cells = (float(hi[0] - lo[0]) / step + 2.0) * (float(hi[1] - lo[1]) / step + 2.0)
    budget = max(GRID_BUDGET // len(tgt), 64)
    if cells > budget:
        step *= math.sqrt(cells / budget)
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
    xtol: float = 1e-8,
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
        raise ParameterError(f"unique_rtol must be in [0, 1), got {unique_rtol!r}")
    tgt = as_points(targets, "targets", 3)
    if tgt.ndim == 1:
        tgt = tgt[None]
    if tgt.ndim != 2 or tgt.shape[0] == 0:
        raise InputShapeError(f"targets must have shape (K, 3) with K >= 1, got shape {tgt.shape}")
    if tgt.shape[0] == 1:
        goals, scores = front_optima(tgt, spec)
        pos, score = goals[0], float(scores[0])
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
