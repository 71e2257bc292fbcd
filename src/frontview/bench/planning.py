"""One planning step (Section IV.B) at scale, against the plain-loop reference.

Scenes: K targets uniform in a square sized so that each has on average
``density`` others within :func:`~frontview.scheduling.pair_distance_bound`,
facing roughly the same way (+y, normal heading spread), and M robots uniform
in the same square.

* ``spread``: density 2, heading spread 0.5 rad: spread-out targets, small
  clusters, the exact partition everywhere;
* ``clustered``: density 8, spread 0.2 rad: a crowd walking the same way, where
  many targets share cameras and the largest clusters need the scalable merge.

Rows (``kind``):

* ``step``: the (K, M) of issue 7, (10, 20), (100, 200) and (500, 1000), per
  scene and policy: median wall and CPU time of :meth:`Planner.plan`, wall time
  of its step 2, and of :func:`~frontview.scheduling._reference.naive_plan` (the
  paper's algorithm as plain loops, checked to give the same plan) timed
  interleaved in the same run, on the sizes where it takes under a second; the
  50 ms target of K = 500, M = 1000 (on wall time);
* ``scale_K`` / ``scale_M``: medians for growing K at M = 1000 and growing M at
  K = 100, then a ``growth`` row with the fitted exponents (time ~ size^exponent,
  from wall and from CPU times);
* ``grouping_gap``: the scalable merge against the exact minimum on clusters of
  5 to 12 targets (number of cameras, not time).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from ..evaluation import ViewSpec
from ..scheduling import Planner, group_targets, pair_distance_bound
from ..scheduling._reference import naive_plan
from ._timing import growth_exponent, interleaved_medians

SPEC = ViewSpec(2.0, 0.4)
SCENES = {"spread": (2.0, 0.5), "clustered": (8.0, 0.2)}
STEP_SIZES = ((10, 20), (100, 200), (500, 1000))
TARGET_MS = 50.0
"""Issue 7: a planning step with K = 500, M = 1000 in at most 50 ms (median)."""


def scene(k: int, m: int, kind: str, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Robots (M, 2) and targets (K, 3) of a benchmark scene (see the module docstring)."""
    density, spread = SCENES[kind]
    rng = np.random.default_rng(seed)
    side = math.sqrt(max(k, 1) * math.pi * pair_distance_bound(SPEC, 0.5) ** 2 / density)
    targets = np.column_stack([rng.uniform(0, side, (k, 2)), rng.normal(math.pi / 2, spread, k)])
    return rng.uniform(0, side, (m, 2)), targets


def _step(k: int, m: int, kind: str, policy: str, repeats: int, naive: bool) -> dict[str, Any]:
    robots, targets = scene(k, m, kind)
    planner = Planner(SPEC, assignment=policy)
    plan = planner.plan(robots, targets)
    fns = [lambda: planner.plan(robots, targets), lambda: group_targets(targets, SPEC)]
    if naive:
        reference = naive_plan(robots, targets, SPEC, policy=policy)
        if reference.groups != plan.groups or not np.array_equal(
            reference.assignment, plan.assignment
        ):
            raise AssertionError(f"planner and naive reference differ at K={k}, M={m}, {kind}")
        fns.append(lambda: naive_plan(robots, targets, SPEC, policy=policy))
    # the reference takes up to a second a call: fewer rounds when it takes part
    times = interleaved_medians(fns, max(3, repeats // 3) if naive else repeats)
    grouping = group_targets(targets, SPEC)
    at_target = (k, m) == (500, 1000)
    return {
        "suite": "planning", "kind": "step", "scene": kind, "K": k, "M": m, "policy": policy,
        "median_ms": 1e3 * times[0].wall, "cpu_ms": 1e3 * times[0].cpu,
        "grouping_ms": 1e3 * times[1].wall,
        "reference_ms": 1e3 * times[2].wall if naive else None,
        "speedup": times[2].wall / times[0].wall if naive else None,
        "groups": len(plan.groups), "exact": plan.exact,
        "largest_cluster": grouping.largest_component,
        "repeats": max(3, repeats // 3) if naive else repeats,
        "target_ms": TARGET_MS if at_target else None,
        "meets_target": bool(1e3 * times[0].wall <= TARGET_MS) if at_target else None,
    }


def _scaling(name: str, sizes: tuple[int, ...], kind: str, repeats: int) -> list[dict[str, Any]]:
    rows, wall, cpu = [], [], []
    for size in sizes:
        k, m = (size, 1000) if name == "K" else (100, size)
        robots, targets = scene(k, m, kind)
        step = functools.partial(Planner(SPEC).plan, robots, targets)
        (t,) = interleaved_medians([step], repeats)
        wall.append(t.wall)
        cpu.append(t.cpu)
        rows.append({"suite": "planning", "kind": f"scale_{name}", "scene": kind, "K": k,
                     "M": m, "policy": "greedy", "median_ms": 1e3 * t.wall,
                     "cpu_ms": 1e3 * t.cpu, "repeats": repeats})
    rows.append({"suite": "planning", "kind": "growth", "scene": kind, "in": name,
                 "sizes": f"{sizes[0]}-{sizes[-1]}", "fixed": "M=1000" if name == "K" else "K=100",
                 "exponent": growth_exponent(sizes, wall),
                 "cpu_exponent": growth_exponent(sizes, cpu)})
    return rows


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
        "suite": "planning", "kind": "grouping_gap", "instances": n_instances,
        "mean_exact_groups": float(np.mean(sizes)), "mean_extra_groups": float(g.mean()),
        "max_extra_groups": int(g.max()), "share_optimal": float(np.mean(g == 0)),
        "relative_gap": float(g.sum() / np.sum(sizes)), "min_extra_groups": int(g.min()),
    }


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All rows (see the module docstring); ``quick``: fewer sizes and repeats."""
    repeats = 3 if quick else 11
    rows = []
    for kind in SCENES:
        for k, m in STEP_SIZES:
            for policy in ("greedy", "hungarian"):
                naive = k <= (10 if quick else 100)
                rows.append(_step(k, m, kind, policy, repeats, naive))
    k_sizes = (50, 500) if quick else (25, 50, 100, 200, 500)
    m_sizes = (100, 2000) if quick else (100, 200, 500, 1000, 2000, 4000)
    for kind in SCENES:
        rows += _scaling("K", k_sizes, kind, repeats)
        rows += _scaling("M", m_sizes, kind, repeats)
    rows.append(grouping_gap(10 if quick else 200))
    return rows
