"""``optimal_position`` against the dense-grid reference, for 1, 2 and 3 targets."""

from __future__ import annotations

import math

import numpy as np

from ..evaluation import ViewSpec
from ..placement import grid_search_position, optimal_position, optimal_positions
from ._timing import median_time

#: the paper's scenes (Fig. 2, our Fig. 3 reconstruction) and a three-target scene
FIXED: dict[int, np.ndarray] = {
    1: np.array([[0.0, 0.0, math.pi / 2]]),
    2: np.array([[-1.0, 0.0, math.pi / 2], [1.0, 0.0, math.pi / 2]]),
    3: np.array([[-1.0, 0.0, math.pi / 2], [0.0, 0.5, math.pi / 2], [1.0, 0.0, 1.8]]),
}


def scenes(k: int, n: int, seed: int = 0) -> list[np.ndarray]:
    """The fixed scene for ``k`` targets, then ``n - 1`` random ones (3 m box, any heading)."""
    rng = np.random.default_rng(seed + k)
    out = [FIXED[k]]
    for _ in range(n - 1):
        out.append(np.column_stack([rng.uniform(-1.5, 1.5, (k, 2)),
                                    rng.uniform(-math.pi, math.pi, k)]))
    return out


def run(quick: bool = False) -> list[dict]:
    """Median speed ratio and worst score gap of ``optimal_position`` against the grid.

    The reference is :func:`frontview.placement.grid_search_position`: a grid of
    spacing ``sigma / 40`` over the targets' box grown by ``spec.reach``, then
    Nelder-Mead from its best point. Both are timed on the same scenes in the same
    run; the gap is ``ours - grid`` (positive: ours is better).
    """
    spec = ViewSpec(2.0, 0.4)
    rows = []
    repeats = 3 if quick else 5
    n_scenes = 3 if quick else 10
    for k in (1, 2, 3):
        ratios, gaps, t_ours_all, t_grid_all, n_pts = [], [], [], [], 0
        for tg in scenes(k, 1 if k == 1 else n_scenes):
            t_ours = median_time(lambda tg=tg: optimal_position(tg, spec), repeats=repeats)
            t_grid = median_time(lambda tg=tg: grid_search_position(tg, spec), repeats=repeats,
                                 min_time=0.0)
            _, grid_score, n_pts = grid_search_position(tg, spec)
            ratios.append(t_grid / t_ours)
            gaps.append(optimal_position(tg, spec).score - grid_score)
            t_ours_all.append(t_ours)
            t_grid_all.append(t_grid)
        rows.append({
            "suite": "placement", "case": f"optimal_position K={k} ({len(ratios)} scenes)",
            "median_s": float(np.median(t_ours_all)),
            "reference": f"grid sigma/40 (~{n_pts} pts) + Nelder-Mead",
            "reference_median_s": float(np.median(t_grid_all)),
            "speedup": float(np.median(ratios)), "speedup_min": float(np.min(ratios)),
            "score_gap_min": float(np.min(gaps)), "score_gap_max": float(np.max(gaps)),
        })
    rng = np.random.default_rng(1)
    b = 200 if quick else 2000
    groups = np.concatenate(
        [rng.uniform(-1.5, 1.5, (b, 3, 2)), rng.uniform(-math.pi, math.pi, (b, 3, 1))], axis=-1
    )
    t_batch = median_time(lambda: optimal_positions(groups, spec), repeats=repeats, min_time=0.0)
    rows.append({
        "suite": "placement", "case": f"optimal_positions batch B={b}, K=3",
        "median_s": t_batch, "groups_per_s": b / t_batch,
    })
    return rows
