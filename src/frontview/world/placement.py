"""Eq. (4) inside the region: the best camera position among free points that see every target.

The unconstrained optimum of :func:`frontview.optimal_positions` is often
behind an obstacle, inside one, or outside S, but more often it is not:

0. Shortcut: where that optimum ``p*`` is feasible it is the best feasible
   point, and it is the answer unless its uniqueness is in doubt. It is not
   unique when a near tie of the open plane is feasible too; it is unique
   when the open plane's near ties (if any) are not, and no second,
   constrained maximum stands in the band ``E >= (1 - unique_rtol) E*``:
   either no wall comes near enough the group's targets to touch the band or
   its lines of sight, or samples of the band (a polar grid of spacing ``h``
   around the first target) are all feasible, or, where the feasible set's
   edge cuts the band, no feasible sample of a wider band (``E >= (1 - 4
   unique_rtol) E*``) is a maximum among its feasible neighbours below an
   infeasible one. Line of sight for these few points comes from
   :class:`~frontview.world.visibility.NearSight` (the walls near each target
   only). The other groups take the search below; when ``p*`` is feasible
   but its uniqueness unsettled, the search only looks for the runner-up (its
   climbs stop at ``1e-4 h``, from grid starts above that wider band).

The feasible set of a group, free points (with an optional clearance for the
robot's body) with a line of sight to every target of the group, is searched
in three vectorised stages:

1. Candidates: a polar grid of spacing ``h`` (default ``sigma / 2``) over the
   disc of radius ``spec.reach`` around the group's first target, plus the
   unconstrained optimum. Any point scoring above ``exp(-8)`` lies within
   ``d_opt + 4 sigma`` of every target, so the disc holds every maximum that
   matters. Feasibility comes from :class:`~frontview.world.visibility.Viewsheds`
   of all targets of the searched groups (one build per call).
2. Starts: the feasible grid points that are local maxima of eq. (5) on the
   grid, best first, and the unconstrained optimum when it is feasible.
3. Refinement: a compass search (eight directions, step halved on failure)
   that only accepts feasible points, so it slides up to a maximum on the edge
   of a shadow as well as to a smooth one.

Refined maxima closer than ``h`` merge; a runner-up scoring at least
``(1 - unique_rtol)`` of the best makes the placement not unique, as in the
unconstrained :func:`frontview.optimal_position`. A group with no feasible
point returns the free point nearest to its unconstrained optimum, score 0 and
``method="infeasible"``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import shapely

from .._validate import FloatArray, as_points
from ..errors import InputShapeError, ParameterError
from ..evaluation import ViewSpec, _pair_kernel
from ..placement import (
    UNIQUE_RTOL,
    Placement,
    PlacementBatch,
    front_optima,
    optimal_position,
    optimal_positions,
)
from .region import Region
from .visibility import NearSight, Viewsheds

__all__ = ["METHODS", "optimal_position_in", "optimal_positions_in"]

METHODS = ("auto", "search")
"""``method`` of :func:`optimal_positions_in`: ``"auto"`` takes the open-plane optimum
where it is provably the answer and searches the other groups; ``"search"`` searches all."""

TWO_PI = 2.0 * math.pi
_MAX_CALLS = 40  # objective calls of one compass search or one slide
#: The shortcut looks for second maxima in the band E >= (1 - this * unique_rtol) E*: four
#: times the uniqueness band, for a maximum between samples scores up to that much more.
_BAND_RTOL_FACTOR = 4.0
#: Region.eroded mitres convex corners; shapely's mitre limit bounds their reach (clearances).
_MITRE_LIMIT = 5.0
#: Least open-plane score the shortcut trusts (at 4e-4 a lesser maximum was seen).
_SHORTCUT_MIN_SCORE = 0.01
#: Spacing of the band's samples, in grid spacings (the search's own grid has 1).
_BAND_SPACING = 1.0
#: Final step of the climbs that only look for a runner-up, in grid spacings.
_RUNNER_XTOL = 1e-4
_GOLDEN = math.pi * (3.0 - math.sqrt(5.0))
_COMPASS = np.stack(
    [np.cos(np.arange(8) * math.pi / 4), np.sin(np.arange(8) * math.pi / 4)], axis=-1
)


def _as_groups(targets: Any, mask: Any) -> tuple[FloatArray, np.ndarray]:
    tgt = as_points(targets, "targets", 3)
    if tgt.ndim != 3 or tgt.shape[1] == 0:
        raise InputShapeError(
            f"targets must have shape (B, K, 3) with K >= 1, got shape {tgt.shape}"
        )
    if mask is None:
        return tgt, np.ones(tgt.shape[:2], dtype=bool)
    m = np.asarray(mask, dtype=bool)
    if m.shape != tgt.shape[:2]:
        raise InputShapeError(f"mask must have shape {tgt.shape[:2]}, got shape {m.shape}")
    if not m.any(axis=1).all():
        bad = int(np.flatnonzero(~m.any(axis=1))[0])
        raise InputShapeError(f"mask[{bad}] selects no target; every group needs one")
    return tgt, m


class _Objective:
    """Eq. (5) of each group on the feasible set; -1 outside it. Points are (B, S, 2).

    ``sight`` answers the line-of-sight queries (observer ``b * K + j`` is target
    ``j`` of group ``b``), built by ``sight(observers)``; by default
    :class:`Viewsheds` of all of them. The searches call it a few dozen times
    on small arrays, so the per-target terms and the eroded space are kept.
    """

    def __init__(
        self, world: Region, tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, clearance: float,
        sight: Callable[[FloatArray], Viewsheds | NearSight] | None = None,
    ) -> None:
        b = tgt.shape[0]
        first = mask.argmax(axis=1)
        # padding entries repeat a real target: same views and bearings; the product skips them
        self.filled = np.where(mask[..., None], tgt, tgt[np.arange(b), first][:, None])
        self.mask = mask[:, None, :]
        self._all_real = bool(mask.all())
        self.world, self.spec, self.clearance = world, spec, clearance
        self._free = world.eroded(clearance)
        psi = self.filled[..., 2] + spec.facing_offset
        # eq. (3)'s per-target terms as evaluate() computes them (half the facing direction)
        self._terms = (self.filled[..., 0], self.filled[..., 1], 0.5 * np.cos(psi),
                       0.5 * np.sin(psi))
        obs = self.filled[..., :2].reshape(-1, 2)
        self.sight = Viewsheds(world, obs) if sight is None else sight(obs)
        self.calls = 0

    def _eq5(self, p: FloatArray, rows: np.ndarray | None) -> FloatArray:
        """Eq. (5) of points ``p`` (B, S, 2) for their groups, or (n, 2) for groups ``rows``."""
        if rows is None:
            terms = [t[:, None, :] for t in self._terms]  # (B, 1, K)
            cx, cy = p[..., 0, None], p[..., 1, None]  # (B, S, 1)
            mask = self.mask
        else:
            terms = [t[rows] for t in self._terms]  # (n, K)
            cx, cy = p[:, 0, None], p[:, 1, None]
            mask = self.mask[rows, 0]
        e = np.empty(np.broadcast_shapes(cx.shape, terms[0].shape))
        _pair_kernel(cx, cy, *terms, spec=self.spec, out=e)
        e = (e if self._all_real else np.where(mask, e, 1.0)).prod(axis=-1)
        fov = self.spec.fov
        if fov is not None and fov < TWO_PI:
            bearings = np.sort(np.arctan2(terms[1] - cy, terms[0] - cx), axis=-1)
            gaps = np.diff(bearings, axis=-1, append=bearings[..., :1] + TWO_PI)
            e = np.where(TWO_PI - gaps.max(axis=-1) <= fov + 1e-12, e, 0.0)
        return e

    def scores(self, p: FloatArray) -> FloatArray:
        """Eq. (5) of points (B, S, 2) for their groups, ignoring walls (the fov cut included)."""
        return self._eq5(p, None)

    def scores_at(self, rows: np.ndarray, pts: FloatArray) -> FloatArray:
        """:meth:`scores` of points (n, 2), each for its group ``rows`` (n,)."""
        return self._eq5(pts, rows)

    def feasible(self, rows: np.ndarray, pts: FloatArray) -> np.ndarray:
        """Whether points (n, 2) are free and see every target of their groups ``rows`` (n,)."""
        ok = np.asarray(shapely.intersects_xy(self._free, pts[:, 0], pts[:, 1]), dtype=bool)
        if not ok.any():
            return ok
        k = self.filled.shape[1]
        # the kernel skips re-validating arrays this class built itself
        which = rows[ok][:, None] * k + np.arange(k)  # (n, K) observer of each pair
        obs = self.sight.observers
        dx = (pts[ok][:, 0:1] - obs[which, 0]).ravel()
        dy = (pts[ok][:, 1:2] - obs[which, 1]).ravel()
        ok[ok] = self.sight._seen(dx, dy, which.ravel()).reshape(-1, k).all(axis=-1)
        return ok

    def __call__(self, p: FloatArray, floor: FloatArray | None = None) -> FloatArray:
        """Scores of points (B, S, 2); with ``floor`` (B, S), points scoring no more
        than it are returned as -1 without the (costlier) feasibility test."""
        self.calls += p.shape[0] * p.shape[1]
        e = self.scores(p)
        out = np.full(e.shape, -1.0)
        test = np.ones(e.shape, dtype=bool) if floor is None else e > floor
        rows, cols = np.nonzero(test)
        if rows.size:
            ok = self.feasible(rows, p[rows, cols])
            out[rows[ok], cols[ok]] = e[rows[ok], cols[ok]]
        return out


def _polar_candidates(anchor: FloatArray, spec: ViewSpec, h: float) -> tuple[FloatArray, int]:
    """Grid points (B, n_r * n_a, 2) on rings of spacing h around each anchor; returns n_a too."""
    reach = spec.reach
    radii = np.arange(0.5 * h, reach + 0.5 * h, h)
    n_a = max(16, math.ceil(TWO_PI * reach / h))
    ang = TWO_PI * np.arange(n_a) / n_a
    ring = np.stack([np.cos(ang), np.sin(ang)], axis=-1)  # (n_a, 2)
    pts = anchor[:, None, None, :] + radii[None, :, None, None] * ring[None, None]
    return pts.reshape(len(anchor), -1, 2), n_a


def _grid_maxima(score: FloatArray, n_a: int) -> np.ndarray:
    """Feasible points (score >= 0) no worse than their 8 neighbours on the polar grid."""
    b = score.shape[0]
    grid = score.reshape(b, -1, n_a)  # (B, n_r, n_a), angles wrap around
    pad = np.pad(grid, ((0, 0), (1, 1), (0, 0)), constant_values=-np.inf)
    best = np.full_like(grid, -np.inf)
    for dr in (-1, 0, 1):
        rows = pad[:, 1 + dr : 1 + dr + grid.shape[1]]
        for da in (-1, 0, 1):
            if dr or da:
                best = np.maximum(best, np.roll(rows, da, axis=2))
    return ((grid >= best) & (grid >= 0.0)).reshape(b, -1)


def _best_move(
    objective: _Objective, p: FloatArray, val: FloatArray, trial: FloatArray, active: np.ndarray
) -> tuple[FloatArray, FloatArray, np.ndarray, np.ndarray]:
    """Evaluate trials (B, S, T, 2) in one call; move active starts to their best better trial."""
    b, s, t, _ = trial.shape
    floor = np.where(active, val, np.inf)
    tv = objective(trial.reshape(b, s * t, 2), np.repeat(floor, t, axis=1)).reshape(b, s, t)
    j = tv.argmax(axis=-1)
    gain = np.take_along_axis(tv, j[..., None], axis=-1)[..., 0]
    move = active & (gain > val)
    best = np.take_along_axis(trial, j[..., None, None], axis=2)[:, :, 0]
    return np.where(move[..., None], best, p), np.where(move, gain, val), move, j


def _compass_search(
    objective: _Objective, p: FloatArray, val: FloatArray, h: float, xtol: float,
    max_calls: int = _MAX_CALLS,
) -> tuple[FloatArray, FloatArray, int, np.ndarray]:
    """Climb every start (B, S, 2) within the feasible set.

    Each call tries 16 directions at three step lengths (``step``, ``step/4``,
    ``step/16``): the objective costs little per point and much per call. The
    directions turn by the golden angle every iteration so that, over
    iterations, they are dense. Along a slanted edge of the feasible set it
    zigzags with small gains; ``max_calls`` bounds that, and
    :func:`_slide_along_edges` finishes the job. Returns points, values, calls,
    converged flags.
    """
    scales = np.array([1.0, 0.25, 0.0625])
    step = np.where(val >= 0.0, 0.5 * h, 0.0)
    calls = 0
    while calls < max_calls:
        active = step > xtol
        if not active.any():
            break
        turn = calls * _GOLDEN
        ang = turn + np.arange(16) * (TWO_PI / 16)
        ring = np.stack([np.cos(ang), np.sin(ang)], axis=-1)
        dirs = (scales[:, None, None] * ring).reshape(-1, 2)
        trial = p[:, :, None, :] + step[..., None, None] * dirs  # (B, S, 48, 2)
        p, val, move, j = _best_move(objective, p, val, trial, active)
        calls += 1
        used = scales[j // 16] * step
        step = np.where(move, np.minimum(4.0 * used, h), step * scales[-1] * 0.25)
    return p, val, calls, ~(step > xtol)


def _slide_along_edges(
    objective: _Objective, p: FloatArray, val: FloatArray, h: float, xtol: float
) -> tuple[FloatArray, FloatArray, int]:
    """Move points that stalled next to the feasible set's edge along that edge.

    A compass search stalls near a maximum on a slanted edge (a shadow's side,
    a wall): the directions that gain and stay feasible form a wedge narrower
    than its spacing. Locally the edge is a line; it crosses a small circle
    around the point twice, and locating the two feasible-to-infeasible
    transitions on that circle gives two points of it. A 1-D search along the
    line they span then reaches the maximum on the edge.
    """
    b, s, _ = p.shape
    r0 = h / 8.0
    n_dir = 64
    ang = TWO_PI * np.arange(n_dir) / n_dir
    ring = p[:, :, None, :] + r0 * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    f = objective(ring.reshape(b, s * n_dir, 2)).reshape(b, s, n_dir) >= 0.0
    calls = 1
    near = (val >= 0.0) & f.any(axis=-1) & ~f.all(axis=-1)
    if not near.any():
        return p, val, calls
    nxt = np.roll(f, -1, axis=-1)
    i1 = np.argmax(f & ~nxt, axis=-1)  # feasible, then infeasible counter-clockwise
    i2 = (np.argmax(~f & nxt, axis=-1) + 1) % n_dir  # feasible, after an infeasible one
    lo = np.stack([ang[i1], ang[i2]], axis=-1)  # (B, S, 2): feasible bearings
    width = np.array([1.0, -1.0]) * (TWO_PI / n_dir)  # towards the infeasible neighbour
    frac = np.arange(1, 33) / 32.0
    for _ in range(3):  # each round narrows the bracket 32-fold
        bear = lo[..., None] + width[:, None] * frac  # (B, S, 2, 32)
        q = p[:, :, None, None, :] + r0 * np.stack([np.cos(bear), np.sin(bear)], axis=-1)
        ok = objective(q.reshape(b, s * 64, 2)).reshape(b, s, 2, 32) >= 0.0
        calls += 1
        # the last feasible sample before the first infeasible one
        first_bad = np.where(ok.all(-1), 32, np.argmin(ok, axis=-1))
        lo = lo + width * np.where(first_bad > 0, frac[np.maximum(first_bad - 1, 0)], 0.0)
        width = width / 32.0
    edge = p[:, :, None, :] + r0 * np.stack([np.cos(lo), np.sin(lo)], axis=-1)  # (B, S, 2, 2)
    u = edge[:, :, 1] - edge[:, :, 0]
    u /= np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), 1e-300)
    # start from the chord point nearest p: on the edge, between two feasible points
    start = edge[:, :, 0] + ((p - edge[:, :, 0]) * u).sum(-1, keepdims=True) * u
    cur = np.where(near[..., None], start, p)
    cval = objective(cur)
    calls += 1
    ok_start = near & (cval >= 0.0)
    cval = np.where(ok_start, cval, -1.0)
    span = np.where(ok_start, 2.0 * h, 0.0)
    offsets = np.linspace(-1.0, 1.0, 33)
    while (span > xtol).any() and calls < _MAX_CALLS:
        trial = cur[:, :, None, :] + (span[..., None] * offsets)[..., None] * u[:, :, None, :]
        cur, cval, moved, j = _best_move(objective, cur, cval, trial, span > xtol)
        calls += 1
        at_end = moved & ((j == 0) | (j == len(offsets) - 1))
        span = np.where(at_end, span, span / 8.0)  # keep the span while still climbing off its end
    better = ok_start & (cval > val)
    return np.where(better[..., None], cur, p), np.where(better, cval, val), calls


def _solve_in(
    world: Region,
    tgt: FloatArray,
    mask: np.ndarray,
    spec: ViewSpec,
    *,
    clearance: float,
    unique_rtol: float,
    spacing: float | None,
    n_starts: int,
    xtol: float | None,
    method: str = "auto",
    unconstrained: PlacementBatch | None = None,
    settle_unique: bool = True,
) -> dict[str, Any]:
    if not 0 <= unique_rtol < 1:
        raise ParameterError(f"unique_rtol must be in [0, 1), got {unique_rtol!r}")
    if not clearance >= 0 or not math.isfinite(clearance):
        raise ParameterError(f"clearance must be a finite number >= 0, got {clearance!r}")
    if spacing is not None and not (spacing > 0 and math.isfinite(spacing)):
        raise ParameterError(f"spacing must be a finite number > 0, got {spacing!r}")
    if not isinstance(n_starts, int) or n_starts < 1:
        raise ParameterError(f"n_starts must be an integer >= 1, got {n_starts!r}")
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if not isinstance(settle_unique, bool | np.bool_):
        raise ParameterError(f"settle_unique must be True or False, got {settle_unique!r}")
    h = spec.sigma / 2.0 if spacing is None else float(spacing)
    tol = 1e-7 * spec.d_opt if xtol is None else float(xtol)
    b = tgt.shape[0]
    free = _unconstrained(tgt, mask, spec, unique_rtol, unconstrained)
    opts: dict[str, Any] = {"clearance": clearance, "unique_rtol": unique_rtol, "h": h,
                            "tol": tol, "n_starts": n_starts}
    if method == "search":
        objective = _Objective(world, tgt, mask, spec, clearance)
        out = _search(world, tgt, mask, spec, objective, free["positions"], **opts)
        out["shortcut"] = np.zeros(b, dtype=bool)
        return out
    sure, here, unique = _shortcut(world, tgt, mask, spec, free, clearance=clearance,
                                   unique_rtol=unique_rtol, h=h)
    out = {
        "positions": free["positions"].copy(),
        "scores": free["scores"].copy(),
        "unique": unique,
        # where the region rules out the open plane's near tie, it is no runner-up
        "runner_up": np.where(unique & ~free["unique"], 0.0, free["runner_up"]),
        "n_maxima": free["n_maxima"].copy(),
        "converged": np.ones(b, dtype=bool),
        "feasible": np.ones(b, dtype=bool),
        "nit": 0,
        "nfev": b,
        "unconstrained": free["positions"],
        "shortcut": sure,
    }
    keys = ("positions", "scores", "unique", "runner_up", "n_maxima", "converged", "feasible")
    # a feasible p* is the answer: only its uniqueness needs the runner-up search
    unsettled = ~sure & here
    if not settle_unique:
        out["unique"][unsettled] = False  # not proven
        unsettled[:] = False
    for rest, known in ((np.flatnonzero(~sure & ~here), False), (np.flatnonzero(unsettled), True)):
        if not rest.size:
            continue
        sub = tgt[rest], mask[rest]
        objective = _Objective(world, *sub, spec, clearance)
        part = _search(world, *sub, spec, objective, free["positions"][rest], **opts,
                       best_known=free["scores"][rest] if known else None)
        for key in keys:
            out[key][rest] = part[key]
        out["nit"] += part["nit"]
        out["nfev"] += part["nfev"] - rest.size
        out["search"] = (rest, part)
    return out


def _unconstrained(
    tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, unique_rtol: float,
    given: PlacementBatch | None,
) -> dict[str, Any]:
    """The open-plane optima of eq. (4): one-target groups in closed form, the rest by
    :func:`frontview.optimal_positions`, unless the caller has them (``given``)."""
    b = tgt.shape[0]
    if given is not None:
        if not isinstance(given, PlacementBatch) or len(given) != b:
            raise ParameterError(
                f"unconstrained must be a PlacementBatch of the {b} groups, got {given!r}")
        return {"positions": np.asarray(given.positions, dtype=np.float64),
                "scores": np.asarray(given.scores, dtype=np.float64),
                "unique": np.asarray(given.unique, dtype=bool),
                "runner_up": np.asarray(given.runner_up_scores, dtype=np.float64),
                "n_maxima": np.asarray(given.n_maxima)}
    out = {"positions": np.empty((b, 2)), "scores": np.empty(b),
           "unique": np.ones(b, dtype=bool), "runner_up": np.zeros(b),
           "n_maxima": np.ones(b, dtype=np.int64)}
    one = mask.sum(axis=1) == 1
    if one.any():  # one target: straight in front of it, the only maximum
        rows = np.flatnonzero(one)
        out["positions"][rows], out["scores"][rows] = front_optima(
            tgt[rows, mask[rows].argmax(axis=1)], spec)
    if not one.all():
        rows = np.flatnonzero(~one)
        batch = optimal_positions(tgt[rows], spec, mask=mask[rows], unique_rtol=unique_rtol)
        out["positions"][rows], out["scores"][rows] = batch.positions, batch.scores
        out["unique"][rows], out["runner_up"][rows] = batch.unique, batch.runner_up_scores
        out["n_maxima"][rows] = batch.n_maxima
    return out


def _band_floor(spec: ViewSpec) -> float:
    """A level above which eq. (5) is 0 beyond ``spec.reach`` of every target."""
    if spec.max_range is not None and spec.reach >= spec.max_range:
        return 0.0  # E = 0 beyond max_range
    return math.exp(-0.5 * ((spec.reach - spec.d_opt) / spec.sigma) ** 2)


def _shortcut(
    world: Region, tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, free: dict[str, Any], *,
    clearance: float, unique_rtol: float, h: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Groups (B,) whose open-plane optimum is also the answer in the region, those where
    it is feasible (the answer, its uniqueness perhaps unsettled), and the uniqueness.

    That optimum ``p*`` (score ``E*``) is feasible; then no feasible point
    scores more. If a maximum of the open plane ties with it (``>= (1 - rtol)
    E*``, farther than ``h``) and is feasible too, the placement is not
    unique. Otherwise it is unique unless the feasible set's edge leaves a
    second, constrained maximum in the band of near ties (a shadow or a wall
    across it, with a maximum on its far side). Each factor of eq. (5) is at
    most 1, so a band ``E >= level`` lies in the annulus and wedge where the
    first target's distance and facing terms reach ``level``; it is sampled
    there, ``_BAND_SPACING * h`` apart (the search's grid spacing), unless no
    wall comes that near any target of the group (then it is free and in view
    as a whole). Every other group takes the search.
    """
    b, k = mask.shape
    ties = (1.0 - unique_rtol) * free["scores"]
    level = (1.0 - _BAND_RTOL_FACTOR * unique_rtol) * free["scores"]
    # walls within reach of a target, or of a point within reach, by a mitre's length
    radius = spec.reach + _MITRE_LIMIT * clearance + 1e-9 * world.diameter
    objective = _Objective(world, tgt, mask, spec, clearance,
                           sight=lambda obs: NearSight(world, obs, radius=radius))
    here = objective.feasible(np.arange(b), free["positions"])
    unique = free["unique"].copy()
    sure = here & (level > _band_floor(spec))
    # the open-plane seeds aim at maxima that matter; below this they may miss the best
    sure &= free["scores"] >= _SHORTCUT_MIN_SCORE
    for i in np.flatnonzero(sure & ~unique):  # few: the open plane's near ties
        one = optimal_position(tgt[i][mask[i]], spec, unique_rtol=unique_rtol)
        alt = one.maxima[1:]
        alt = alt[(one.maxima_scores[1:] >= ties[i])
                  & (np.hypot(*(alt - free["positions"][i]).T) > h)]
        if not (len(alt) and objective.feasible(np.full(len(alt), i), alt).any()):
            unique[i] = True  # the ties are out of the region: settled below
    tied = sure & ~unique
    assert isinstance(objective.sight, NearSight)
    # every point of the band of ties is within this of every target (each factor of eq. 5
    # reaches the level there); no wall that near, by a mitre's length: free and in view
    near = spec.d_opt + spec.sigma * np.sqrt(-2.0 * np.log(np.clip(ties, 1e-300, 1.0)))
    if spec.max_range is not None:
        near = np.minimum(near, spec.max_range)
    gap = objective.sight.wall_distance.reshape(-1, k).min(axis=1)  # padding repeats a target
    clear = gap > near + _MITRE_LIMIT * clearance + 1e-9 * world.diameter
    # the band of near ties first (most groups: all of it feasible), then, where the
    # feasible set's edge cuts it, a wider band for maxima along that edge
    check = np.flatnonzero(sure & ~tied & ~clear)
    if check.size:
        cut = _band_peaks(objective, check, ties[check], None, h)
        check = check[cut]
    if check.size:
        sure[check] = ~_band_peaks(objective, check, level[check], free["positions"][check], h)
    return sure, here, unique


def _band_peaks(objective: _Objective, rows: np.ndarray, level: FloatArray,
                best: FloatArray | None, h: float) -> np.ndarray:
    """Whether the band ``E >= level`` of each group ``rows`` may hold a second maximum
    (with ``best`` None: whether any of its samples is infeasible).

    The band is sampled on a polar grid around the first target (spacing
    ``_BAND_SPACING * h``, over the sector where its distance and facing terms
    reach ``level``). A constrained maximum shows as a feasible sample no
    lower than its feasible neighbours and lower than an infeasible one (a
    sample lower than none is an unconstrained maximum, which the open-plane
    uniqueness already rules out); one within ``h`` of ``best`` is the
    optimum itself.
    """
    spec = objective.spec
    anchor = objective.filled[rows, 0]  # the first real target (padding repeats it)
    width = spec.sigma * np.sqrt(-2.0 * np.log(level))
    r1 = spec.d_opt + width
    if spec.max_range is not None:
        r1 = np.minimum(r1, spec.max_range)
    r0 = np.clip(spec.d_opt - width, 0.0, r1)  # max_range may cut the annulus short
    half = np.arccos(np.clip(2.0 * level - 1.0, -1.0, 1.0))  # E_facing >= level
    step = _BAND_SPACING * h
    n_r = np.ceil((r1 - r0) / step).astype(np.int64) + 1
    n_a = np.ceil(2.0 * half * r1 / step).astype(np.int64) + 1
    count = n_r * n_a
    base = np.cumsum(count) - count
    g = np.repeat(np.arange(rows.size), count)  # sample -> group (of rows)
    j = np.arange(int(count.sum())) - base[g]
    ir, ia = j // n_a[g], j % n_a[g]
    rad = r0[g] + (r1 - r0)[g] * ir / np.maximum(n_r[g] - 1, 1)
    psi = anchor[g, 2] + spec.facing_offset
    ang = psi - half[g] + 2.0 * half[g] * ia / np.maximum(n_a[g] - 1, 1)
    pts = anchor[g, :2] + rad[:, None] * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    sub = rows[g]
    e = objective.scores_at(sub, pts)
    test = e >= level[g]
    if not test.any():
        return np.zeros(rows.size, dtype=bool)
    feasible = np.zeros(e.shape, dtype=bool)
    feasible[test] = objective.feasible(sub[test], pts[test])
    if best is None or feasible[test].all():
        out = np.zeros(rows.size, dtype=bool)
        out[np.unique(g[test & ~feasible])] = True
        return out
    # samples below the level are lower than every candidate: their feasibility is moot
    cand = np.flatnonzero(feasible)
    cand = cand[np.hypot(*(pts[cand] - best[g[cand]]).T) > h]
    is_max = np.ones(cand.size, dtype=bool)
    blocked = np.zeros(cand.size, dtype=bool)
    gc, rc, ac = g[cand], ir[cand], ia[cand]
    for dr in (-1, 0, 1):
        for da in (-1, 0, 1):
            if not (dr or da):
                continue
            r, a = rc + dr, ac + da
            there = (r >= 0) & (r < n_r[gc]) & (a >= 0) & (a < n_a[gc])
            nb = np.where(there, base[gc] + r * n_a[gc] + a, 0)
            higher = there & (e[nb] > e[cand])
            is_max &= ~(higher & feasible[nb])
            blocked |= higher & test[nb] & ~feasible[nb]
    peak = np.zeros(rows.size, dtype=bool)
    peak[np.unique(gc[is_max & blocked])] = True
    return peak


def _search(
    world: Region, tgt: FloatArray, mask: np.ndarray, spec: ViewSpec, objective: _Objective,
    free_pos: FloatArray, *, clearance: float, unique_rtol: float, h: float, tol: float,
    n_starts: int, best_known: FloatArray | None = None,
) -> dict[str, Any]:
    """The full search of the module docstring (stages 1-3) for B groups.

    With ``best_known`` (B,), the score of the feasible ``free_pos``, that
    point is the answer and only its runner-up is sought: the climbs stop at a
    step of ``1e-4 h`` (the runner-up's score decides uniqueness, not its place).
    """
    if best_known is not None:
        tol = max(tol, _RUNNER_XTOL * h)
    b = tgt.shape[0]
    rows = np.arange(b)
    anchor = tgt[rows, mask.argmax(axis=1), :2]
    cand, n_a = _polar_candidates(anchor, spec, h)
    cval = objective(cand)
    peaks = np.where(_grid_maxima(cval, n_a), cval, -np.inf)
    n_grid = min(n_starts, peaks.shape[1])
    top = np.argsort(-peaks, axis=1, kind="stable")[:, :n_grid]
    grid_starts = np.take_along_axis(cand, top[..., None], axis=1)
    # fewer grid maxima than n_starts: the rest are padding, marked infeasible
    is_peak = np.isfinite(np.take_along_axis(peaks, top, axis=1))
    grid_val = np.where(is_peak, np.take_along_axis(cval, top, axis=1), -1.0)
    starts = np.concatenate([free_pos[:, None], grid_starts], axis=1)
    sval = np.concatenate([objective(free_pos[:, None]), grid_val], axis=1)
    if best_known is not None:
        # as the band check assumes: a second maximum in the band of near ties shows on the
        # grid above the check's wider level; lower starts are left out
        low = sval < ((1.0 - _BAND_RTOL_FACTOR * unique_rtol) * best_known)[:, None]
        low[:, 0] = False
        sval = np.where(low, -1.0, sval)
    pts, val, nit, done = _compass_search(objective, starts, sval, h, tol)
    # a slide along an edge ends at the best point of a line; a second, short climb
    # makes it a local maximum in the plane (it may leave the edge again)
    pts, val, n_slide = _slide_along_edges(objective, pts, val, h, tol)
    pts, val, n_climb, done = _compass_search(objective, pts, val, h / 8.0, tol, max_calls=20)
    nit += n_slide + n_climb
    if best_known is not None:  # the climb from the optimum only met rounding noise
        pts[:, 0], val[:, 0], done[:, 0] = free_pos, best_known, True
    # merge maxima closer than the grid spacing, best first
    valid = val >= 0.0
    order = np.argsort(-np.where(valid, val, -np.inf), axis=1, kind="stable")
    pts = np.take_along_axis(pts, order[..., None], axis=1)
    val = np.take_along_axis(val, order, axis=1)
    valid = np.take_along_axis(valid, order, axis=1)
    done = np.take_along_axis(done, order, axis=1)
    s = pts.shape[1]
    near = np.linalg.norm(pts[:, :, None] - pts[:, None], axis=-1) <= h
    earlier = np.tril(np.ones((s, s), dtype=bool), -1)
    first = valid & ~(near & earlier & valid[:, None, :]).any(axis=-1)
    feasible = valid[:, 0]
    ranked = np.where(first, val, -1.0)
    runner = np.clip(np.sort(ranked, axis=1)[:, -2] if s > 1 else np.zeros(b), 0.0, None)
    best = np.where(feasible[:, None], pts[:, 0], world.nearest_free(free_pos, clearance=clearance))
    score = np.where(feasible, val[:, 0], 0.0)
    unique = feasible & (runner < (1.0 - unique_rtol) * score)
    return {
        "positions": best,
        "scores": score,
        "unique": unique,
        "runner_up": runner,
        "n_maxima": first.sum(axis=1),
        "converged": done[rows, 0] | ~feasible,
        "feasible": feasible,
        "nit": nit,
        "nfev": objective.calls,
        "points": pts,
        "point_scores": val,
        "first": first,
        "unconstrained": free_pos,
    }


def optimal_positions_in(
    world: Region,
    targets: Any,
    spec: ViewSpec,
    *,
    mask: Any = None,
    clearance: float = 0.0,
    unique_rtol: float = UNIQUE_RTOL,
    spacing: float | None = None,
    n_starts: int = 6,
    xtol: float | None = None,
    method: str = "auto",
    unconstrained: PlacementBatch | None = None,
    settle_unique: bool = True,
) -> PlacementBatch:
    """Place one camera for each of B target groups, inside the region and in view of its group.

    Parameters
    ----------
    world : Region
    targets : array_like, shape (B, K, 3)
        B groups of up to K target poses; pad short groups and mark real entries in ``mask``.
    spec : ViewSpec
    mask : array_like of bool, shape (B, K), optional
        True for real targets. Default: all real.
    clearance : float, optional
        Minimum distance from the camera position to walls and obstacles (the
        robot's radius), metres.
    unique_rtol : float, optional
        Relative tolerance of the uniqueness test (see :data:`frontview.placement.UNIQUE_RTOL`).
    spacing : float, optional
        Candidate grid spacing; default ``spec.sigma / 2``. Feasible pockets
        narrower than this may be missed.
    n_starts : int, optional
        Grid maxima refined per group (plus the unconstrained optimum).
    xtol : float, optional
        Final compass step; default ``1e-7 * d_opt``.
    method : {"auto", "search"}, optional
        ``"auto"`` (default) returns the open-plane optimum of a group where
        it is feasible and no edge of the feasible set cuts the band of near
        ties around it (see :data:`METHODS`), and searches the other groups;
        ``"search"`` searches every group.
    unconstrained : PlacementBatch, optional
        The groups' open-plane placements (:func:`frontview.optimal_positions`
        with the same ``unique_rtol``), if the caller has them; default:
        computed here.
    settle_unique : bool, optional
        False when the caller ignores ``unique`` (the planner's one-target
        groups): a group whose open-plane optimum is feasible takes it without
        the search for a runner-up, and ``unique`` is True only where the
        shortcut proved it. Positions and scores are those of the default.

    Returns
    -------
    PlacementBatch
        As :func:`frontview.optimal_positions`; ``extra["feasible"]`` (B,) says
        which groups have a feasible point (the others score 0),
        ``extra["unconstrained"]`` holds the unconstrained optima and
        ``extra["shortcut"]`` (B,) marks the groups answered by them (their
        ``runner_up_scores`` are the open plane's, or 0 where the region rules
        out the open plane's near tie).

    Examples
    --------
    A wall between the target and its unconstrained optimum (0, 2):

    >>> from frontview import ViewSpec
    >>> room = Region(boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
    ...               obstacles=[[[-0.5, 0.8], [0.5, 0.8], [0.5, 1.2], [-0.5, 1.2]]])
    >>> batch = optimal_positions_in(room, [[[0.0, 0.0, np.pi / 2]], [[3.0, -3.0, 0.0]]],
    ...                              ViewSpec(2.0, 0.4))
    >>> batch.scores.round(4), batch.unique
    (array([0.924, 1.   ]), array([False,  True]))
    """
    tgt, m = _as_groups(targets, mask)
    out = _solve_in(
        world, tgt, m, spec, clearance=clearance, unique_rtol=unique_rtol,
        spacing=spacing, n_starts=n_starts, xtol=xtol, method=method,
        unconstrained=unconstrained, settle_unique=settle_unique,
    )
    return PlacementBatch(
        positions=out["positions"],
        scores=out["scores"],
        unique=out["unique"],
        runner_up_scores=out["runner_up"],
        n_maxima=out["n_maxima"],
        n_iterations=int(out["nit"]),
        converged=out["converged"],
        extra={"feasible": out["feasible"], "unconstrained": out["unconstrained"],
               "shortcut": out["shortcut"]},
    )


def optimal_position_in(
    world: Region,
    targets: Any,
    spec: ViewSpec,
    *,
    clearance: float = 0.0,
    unique_rtol: float = UNIQUE_RTOL,
    spacing: float | None = None,
    n_starts: int = 6,
    xtol: float | None = None,
    method: str = "auto",
) -> Placement:
    """The best free position that sees all ``targets``, eqs. (4)-(5) restricted to the region.

    Parameters
    ----------
    world : Region
    targets : array_like, shape (K, 3) or (3,)
    spec : ViewSpec
    clearance, unique_rtol, spacing, n_starts, xtol, method
        As :func:`optimal_positions_in`.

    Returns
    -------
    Placement
        ``method`` is ``"visible-search"``, or ``"infeasible"`` when no free
        point sees every target (then ``score`` is 0 and ``position`` the free
        point nearest to the unconstrained optimum).

    Examples
    --------
    The wall hides the unconstrained optimum (0, 2); the best visible points
    are the two ends of the shadow's edge at distance ``d_opt``, where
    ``E = 0.5 (1 + 0.8 / sqrt(0.89))``:

    >>> from frontview import ViewSpec
    >>> room = Region(boundary=[[-5, -5], [5, -5], [5, 5], [-5, 5]],
    ...               obstacles=[[[-0.5, 0.8], [0.5, 0.8], [0.5, 1.2], [-0.5, 1.2]]])
    >>> p = optimal_position_in(room, [0.0, 0.0, np.pi / 2], ViewSpec(2.0, 0.4))
    >>> round(p.score, 6), p.unique, np.abs(p.position).round(4)
    (0.923999, False, array([1.06 , 1.696]))
    """
    tgt = as_points(targets, "targets", 3)
    if tgt.ndim == 1:
        tgt = tgt[None]
    if tgt.ndim != 2 or tgt.shape[0] == 0:
        raise InputShapeError(f"targets must have shape (K, 3) with K >= 1, got shape {tgt.shape}")
    out = _solve_in(
        world, tgt[None], np.ones((1, len(tgt)), dtype=bool), spec, clearance=clearance,
        unique_rtol=unique_rtol, spacing=spacing, n_starts=n_starts, xtol=xtol, method=method,
    )
    if "search" in out:  # the maxima the search found
        part = out["search"][1]
        keep = part["first"][0]
        maxima, maxima_scores = part["points"][0][keep], part["point_scores"][0][keep]
    elif "points" in out:
        keep = out["first"][0]
        maxima, maxima_scores = out["points"][0][keep], out["point_scores"][0][keep]
    else:  # the shortcut: the open plane's maxima, those the region keeps
        one = optimal_position(tgt, spec, unique_rtol=unique_rtol)
        rest = one.maxima[1:]
        objective = _Objective(world, tgt[None], np.ones((1, len(tgt)), dtype=bool), spec,
                               clearance)
        keep = objective.feasible(np.zeros(len(rest), dtype=np.intp), rest)
        maxima = np.concatenate([out["positions"][:1], rest[keep]])
        maxima_scores = np.concatenate([out["scores"][:1], one.maxima_scores[1:][keep]])
    feasible = bool(out["feasible"][0])
    return Placement(
        position=out["positions"][0],
        score=float(out["scores"][0]),
        unique=bool(out["unique"][0]),
        maxima=maxima,
        maxima_scores=maxima_scores,
        n_iterations=int(out["nit"]),
        n_evaluations=int(out["nfev"]),
        converged=bool(out["converged"][0]),
        method="visible-search" if feasible else "infeasible",
    )
