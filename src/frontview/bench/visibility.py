"""Occlusion-aware scoring and constrained placement: ``python benchmarks/bench_visibility.py``.

Issue 5 asks for scoring 10^5 candidate camera points against 20 obstacles in
well under 100 ms. The scene: a 40 m x 30 m hall with 20 random rectangular
obstacles (fixed seed); candidates uniform over the hall. Each row gives the
median wall time over repeats; the naive reference is shapely's exact
``covers`` of each camera-target segment, measured on a subset in the same run.

``run(quick=False) -> list[dict]`` is what a ``frontview bench`` suite imports.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from frontview.bench._timing import median_time
from frontview.evaluation import ViewSpec
from frontview.placement import optimal_positions
from frontview.world.placement import optimal_positions_in
from frontview.world.region import Region
from frontview.world.visibility import Viewsheds, evaluate_combined_visible, line_of_sight

SPEC = ViewSpec(2.0, 0.4)


def hall(n_obstacles: int = 20, seed: int = 0) -> Region:
    """The benchmark scene: 40 m x 30 m, ``n_obstacles`` non-overlapping boxes."""
    rng = np.random.default_rng(seed)
    boxes: list[shapely.Polygon] = []
    while len(boxes) < n_obstacles:
        x, y = rng.uniform([2, 2], [36, 26])
        w, h = rng.uniform(0.5, 3.0, 2)
        b = shapely.box(x, y, x + w, y + h)
        if all(not b.buffer(0.5).intersects(o) for o in boxes):
            boxes.append(b)
    return Region(boundary=[[0, 0], [40, 0], [40, 30], [0, 30]],
                  obstacles=[np.asarray(b.exterior.coords) for b in boxes])


def _rows(quick: bool = False) -> list[dict]:
    """Medians for occlusion-aware eq. (5) on 10^5 candidates, LOS kernels, and placement."""
    world = hall()
    rng = np.random.default_rng(1)
    n = 20_000 if quick else 100_000
    repeats = 3 if quick else 7
    cands = rng.uniform([0, 0], [40, 30], (n, 2))
    # a group of 3 targets within 3 m of each other, and candidates where eq. (5) is never 0
    # (a disc of radius reach around the first target) as well as over the whole hall
    centre = world.sample_free(1, seed=2, clearance=4.0)[0]
    free_targets = centre + rng.uniform(-1.5, 1.5, (3, 2))
    ang = rng.uniform(0, 2 * math.pi, n)
    rad = SPEC.reach * np.sqrt(rng.uniform(0, 1, n))
    near = free_targets[0] + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
    rows = []
    for where, pts in (("within reach", near), ("whole hall", cands)):
        for k in (1, 2, 3):
            targets = np.column_stack([free_targets[:k], rng.uniform(-math.pi, math.pi, k)])
            def score(tg: np.ndarray = targets, p: np.ndarray = pts) -> object:
                return evaluate_combined_visible(p, tg, SPEC, world)

            t = median_time(score, repeats=repeats)
            rows.append({
                "suite": "visibility",
                "case": f"evaluate_combined_visible {n} pts {where}, K={k}",
                "n_obstacles": len(world.obstacles), "n_edges": len(world.edges),
                "median_s": t, "points_per_s": n / t, "target_s": 0.1,
            })
    # the line-of-sight kernels on the same pairs, against shapely's exact covers
    m = 2_000 if quick else 10_000
    a, b = cands[:m], rng.uniform([0, 0], [40, 30], (m, 2))
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    t_ref = median_time(lambda: shapely.covers(world.free_space, lines), repeats=3)
    t = median_time(lambda: line_of_sight(a, b, world, method="segments"), repeats=repeats)
    rows.append({
        "suite": "visibility", "case": f"line_of_sight {m} arbitrary pairs (segments)",
        "median_s": t, "pairs_per_s": m / t, "reference": "shapely.covers per segment",
        "reference_pairs_per_s": m / t_ref, "speedup": t_ref / t,
    })
    # many cameras, few targets: the viewshed kernel against shapely on the same pairs
    cams = near[:m]
    lines = shapely.linestrings(np.stack([cams, np.broadcast_to(free_targets[0], cams.shape)], 1))
    t_ref = median_time(lambda: shapely.covers(world.free_space, lines), repeats=3)
    t = median_time(lambda: line_of_sight(cams, free_targets[0], world), repeats=repeats)
    rows.append({
        "suite": "visibility", "case": f"line_of_sight {m} cameras to 1 target (viewshed)",
        "median_s": t, "pairs_per_s": m / t, "reference": "shapely.covers per segment",
        "reference_pairs_per_s": m / t_ref, "speedup": t_ref / t,
    })
    t = median_time(lambda: Viewsheds(world, free_targets), repeats=repeats)
    rows.append({"suite": "visibility", "case": "Viewsheds build, 3 observers", "median_s": t})
    # constrained placement of a planning step: 10 groups of 3 targets (each group within a
    # 3 m square, as the planner's grouping makes them), against the unconstrained placement
    centres = world.sample_free(10, seed=3, clearance=2.0)
    pos = centres[:, None, :] + rng.uniform(-1.5, 1.5, (10, 3, 2))
    groups = np.concatenate([pos, rng.uniform(-math.pi, math.pi, (10, 3, 1))], axis=-1)
    t_in = median_time(lambda: optimal_positions_in(world, groups, SPEC), repeats=repeats,
                       min_time=0.0)
    t_free = median_time(lambda: optimal_positions(groups, SPEC), repeats=repeats)
    batch = optimal_positions_in(world, groups, SPEC)
    rows.append({
        "suite": "visibility", "case": "optimal_positions_in 10 groups x 3 targets",
        "median_s": t_in, "reference": "optimal_positions (no obstacles)",
        "reference_s": t_free, "feasible_groups": int(batch.extra["feasible"].sum()),
    })
    return rows


def run(quick: bool = False) -> list[dict]:
    """The ``visibility`` suite of ``frontview bench``: every row names its suite and kind."""
    rows = _rows(quick=quick)
    for row in rows:
        row["suite"] = "visibility"
        row.setdefault("kind", str(row.get("name", "case")))
    return rows
