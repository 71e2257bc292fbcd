"""``optimal_position`` against the dense-grid reference, for 1, 2 and 3 targets.

Rows (``kind``):

* ``grid_reference``: per K in {1, 2, 3}, over the paper's scene (Fig. 2, our
  Fig. 3 reconstruction, a three-target scene) and random ones: the median time
  of :func:`~frontview.optimal_position`, of the reference
  :func:`~frontview.placement.grid_search_position` (a grid of spacing
  ``sigma / 40``, ``sigma / 20`` in quick mode, over the targets' box grown by
  ``spec.reach``, then Nelder-Mead from its best point) timed in the same run,
  their ratio, and the score gap ``ours - grid`` (positive: ours is better);
* ``batch``: :func:`~frontview.optimal_positions` on B random groups of K = 2
  and 3 targets (groups per second), then ``growth``: the exponent of the time
  in B (1 is linear).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from ..evaluation import ViewSpec
from ..placement import grid_search_position, optimal_position, optimal_positions
from ._timing import growth_exponent, interleaved_medians, median_time

SPEC = ViewSpec(2.0, 0.4)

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


def groups(b: int, k: int, seed: int = 1) -> np.ndarray:
    """``b`` random groups of ``k`` targets in a 3 m box, any heading: (b, k, 3)."""
    rng = np.random.default_rng(seed)
    return np.concatenate(
        [rng.uniform(-1.5, 1.5, (b, k, 2)), rng.uniform(-math.pi, math.pi, (b, k, 1))], axis=-1
    )


def _against_grid(k: int, n_scenes: int, repeats: int, spacing: float) -> dict[str, Any]:
    ratios, gaps, ours_s, grid_s, n_pts = [], [], [], [], 0
    reference = functools.partial(grid_search_position, spec=SPEC, spacing=spacing)
    for tg in scenes(k, 1 if k == 1 else n_scenes):
        ours = median_time(functools.partial(optimal_position, tg, SPEC), repeats=repeats)
        _, grid_score, n_pts = reference(tg)  # also warms it up
        (grid,) = interleaved_medians([functools.partial(reference, tg)], repeats, warmup=False)
        ratios.append(grid.wall / ours)
        gaps.append(optimal_position(tg, SPEC).score - grid_score)
        ours_s.append(ours)
        grid_s.append(grid.wall)
    return {
        "suite": "placement", "kind": "grid_reference", "K": k, "scenes": len(ratios),
        "median_ms": 1e3 * float(np.median(ours_s)),
        "reference": f"grid sigma/{SPEC.sigma / spacing:.0f} (~{n_pts} pts) + Nelder-Mead",
        "reference_ms": 1e3 * float(np.median(grid_s)),
        "speedup": float(np.median(ratios)), "speedup_min": float(np.min(ratios)),
        "score_gap_min": float(np.min(gaps)), "score_gap_max": float(np.max(gaps)),
    }


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All rows (see the module docstring); ``quick``: fewer scenes, sizes and repeats."""
    repeats = 2 if quick else 5
    # quick: the fixed scenes only, on a grid of half the resolution
    spacing = SPEC.sigma / (20.0 if quick else 40.0)
    rows = [_against_grid(k, 1 if quick else 10, repeats, spacing) for k in (1, 2, 3)]
    sizes = (50, 200) if quick else (100, 400, 1600)
    growth = []
    for k in (2, 3):
        times = []
        for b in sizes:
            batch = groups(b, k)
            (t,) = interleaved_medians([functools.partial(optimal_positions, batch, SPEC)],
                                       repeats)
            times.append(t.wall)
            rows.append({"suite": "placement", "kind": "batch", "K": k, "B": b,
                         "median_ms": 1e3 * t.wall, "cpu_ms": 1e3 * t.cpu,
                         "groups_per_s": b / t.wall, "repeats": repeats})
        growth.append({"suite": "placement", "kind": "growth", "in": "B", "K": k,
                       "sizes": f"{sizes[0]}-{sizes[-1]}",
                       "exponent": growth_exponent(sizes, times)})
    return rows + growth
