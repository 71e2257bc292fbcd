"""``optimal_position`` against the dense-grid reference, for 1, 2 and 3 targets."""

from __future__ import annotations

import math

import numpy as np

from ..evaluation import ViewSpec
from ..placement import grid_search_position, optimal_position, optimal_positions
from ._timing import median_time

#: fixed scenes (Fig. 2, Fig. 3, and a three-target scene), d_opt = 2, sigma = 0.4
SCENES: dict[int, np.ndarray] = {
    1: np.array([[0.0, 0.0, math.pi / 2]]),
    2: np.array([[-1.0, 0.0, math.pi / 2], [1.0, 0.0, math.pi / 2]]),
    3: np.array([[0.0, 0.0, 1.0], [1.0, 1.0, 2.0], [2.0, -1.0, 1.5]]),
}


def run(quick: bool = False) -> list[dict]:
    """Speed ratio and score gap of ``optimal_position`` against the grid, and batched rate."""
    spec = ViewSpec(2.0, 0.4)
    rows = []
    repeats = 3 if quick else 7
    for k, targets in SCENES.items():
        t_ours = median_time(lambda tg=targets: optimal_position(tg, spec), repeats=repeats)
        t_grid = median_time(
            lambda tg=targets: grid_search_position(tg, spec), repeats=repeats, min_time=0.0
        )
        ours = optimal_position(targets, spec)
        _, grid_score, n_points = grid_search_position(targets, spec)
        rows.append({
            "suite": "placement", "case": f"optimal_position K={k}",
            "median_s": t_ours, "reference": f"grid sigma/40 ({n_points} pts) + Nelder-Mead",
            "reference_median_s": t_grid, "speedup": t_grid / t_ours,
            "score": ours.score, "score_gap": ours.score - grid_score,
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
