"""Benchmark of one planning step (Section IV.B) and of the step-2 grouping gap.

Run ``python benchmarks/bench_planning.py [--quick]``. Prints medians over
repeats; :func:`run` returns the same rows as dicts (for ``frontview bench``).

Scenes: targets uniform in a square sized so that each target has on average
``density`` others within :func:`~frontview.scheduling.pair_distance_bound`,
facing roughly the same way (+y, normal spread ``spread`` rad); robots uniform in
the same square. ``sparse`` (density 2, spread 0.5) is a sparse crowd,
``crowd`` (density 8, spread 0.2) a dense one walking the same way, where many
targets may share cameras and large clusters need the scalable method.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from typing import Any

import numpy as np

from frontview import ViewSpec
from frontview.scheduling import Planner, group_targets, pair_distance_bound

SPEC = ViewSpec(2.0, 0.4)
SCENES = {"sparse": (2.0, 0.5), "crowd": (8.0, 0.2)}


def scene(k: int, m: int, kind: str, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Robots (M, 2) and targets (K, 3) of a benchmark scene."""
    density, spread = SCENES[kind]
    rng = np.random.default_rng(seed)
    side = math.sqrt(max(k, 1) * math.pi * pair_distance_bound(SPEC, 0.5) ** 2 / density)
    targets = np.column_stack([rng.uniform(0, side, (k, 2)), rng.normal(math.pi / 2, spread, k)])
    return rng.uniform(0, side, (m, 2)), targets


def _medians_ms(fns: list[Any], repeats: int) -> list[float]:
    """Median wall time of each function, timed interleaved so load affects all alike."""
    for fn in fns:
        fn()  # warm-up (imports, caches of the bitmask tables)
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for fn, out in zip(fns, times, strict=True):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
    return [1e3 * statistics.median(t) for t in times]


def _step(k: int, m: int, kind: str, policy: str, repeats: int) -> dict[str, Any]:
    robots, targets = scene(k, m, kind)
    planner = Planner(SPEC, assignment=policy)
    plan = planner.plan(robots, targets)
    total, grouping_ms = _medians_ms(
        [lambda: planner.plan(robots, targets), lambda: group_targets(targets, SPEC)], repeats
    )
    grouping = group_targets(targets, SPEC)
    return {
        "name": "planning_step", "scene": kind, "K": k, "M": m, "policy": policy,
        "median_ms": total, "grouping_ms": grouping_ms, "groups": len(plan.groups),
        "exact": plan.exact, "largest_cluster": grouping.largest_component,
        "repeats": repeats,
    }


def grouping_gap(n_instances: int, seed: int = 1) -> dict[str, Any]:
    """Scalable (greedy merge) against exact grouping on clusters of 5 to 12 targets.

    Each instance is one dense cluster (targets in a 2-5 m square, facing +y with a
    0.1-0.6 rad spread, threshold 0.3, 0.5 or 0.7), solved with
    ``method="exact"`` and ``method="greedy"``.
    """
    rng = np.random.default_rng(seed)
    gaps, sizes = [], []
    for _ in range(n_instances):
        k = int(rng.integers(5, 13))
        side, spread = rng.uniform(2.0, 5.0), rng.uniform(0.1, 0.6)
        threshold = float(rng.choice([0.3, 0.5, 0.7]))
        targets = np.column_stack([rng.uniform(0, side, (k, 2)),
                                   rng.normal(math.pi / 2, spread, k)])
        exact = group_targets(targets, SPEC, threshold=threshold, method="exact")
        greedy = group_targets(targets, SPEC, threshold=threshold, method="greedy")
        gaps.append(len(greedy) - len(exact))
        sizes.append(len(exact))
    g = np.asarray(gaps)
    return {
        "name": "grouping_gap", "instances": n_instances,
        "mean_exact_groups": float(np.mean(sizes)), "mean_extra_groups": float(g.mean()),
        "max_extra_groups": int(g.max()), "share_optimal": float(np.mean(g == 0)),
        "relative_gap": float(g.sum() / np.sum(sizes)), "min_extra_groups": int(g.min()),
    }


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All benchmark rows: the K=50/M=100 step, scaling in K and M, the grouping gap."""
    repeats = 3 if quick else 9
    rows = []
    for kind in SCENES:
        for policy in ("greedy", "hungarian", "energy"):
            rows.append(_step(50, 100, kind, policy, repeats))
    ks = (10, 50, 200) if quick else (10, 25, 50, 100, 200, 500)
    for kind in SCENES:
        for k in ks:
            row = _step(k, 2 * k, kind, "greedy", repeats)
            rows.append({**row, "name": "scale_K"})
    ms = (50, 200, 1000) if quick else (50, 100, 200, 500, 1000)
    for m in ms:
        row = _step(50, m, "sparse", "hungarian", repeats)
        rows.append({**row, "name": "scale_M"})
    rows.append(grouping_gap(40 if quick else 200))
    return rows


def _print(rows: list[dict[str, Any]]) -> None:
    print(f"{'case':14} {'scene':7} {'K':>4} {'M':>5} {'policy':10} {'median ms':>10} "
          f"{'group ms':>9} {'G':>4} {'exact':>5} {'cluster':>7}")
    for r in rows:
        if r["name"] == "grouping_gap":
            print(f"\ngrouping gap over {r['instances']} clusters of 5-12 targets: greedy merge "
                  f"uses {r['mean_extra_groups']:.3f} more groups than exact on average "
                  f"({100 * r['relative_gap']:.1f} % of {r['mean_exact_groups']:.2f}), "
                  f"max {r['max_extra_groups']}, optimal in {100 * r['share_optimal']:.0f} %, "
                  f"never fewer: {r['min_extra_groups'] >= 0}")
            continue
        print(f"{r['name']:14} {r['scene']:7} {r['K']:>4} {r['M']:>5} {r['policy']:10} "
              f"{r['median_ms']:>10.2f} {r['grouping_ms']:>9.2f} {r['groups']:>4} "
              f"{r['exact']!s:>5} {r['largest_cluster']:>7}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer sizes and repeats")
    _print(run(quick=parser.parse_args().quick))
