"""Evaluation throughput: camera-target pairs per second of eq. (3).

Rows (``kind``):

* ``throughput``: :func:`frontview.evaluate` on all pairs of M cameras and K
  targets (uniform in a 40 m square), median wall and CPU time, against two
  references timed interleaved in the same run: the paper's formula written as
  one plain numpy expression (``hypot``, ``arctan2``, ``cos``, ``exp`` over the
  whole array) and a Python loop over pairs (on 30 x 30, it is slow). The
  1000 x 1000 row carries the 5e7 pairs/s target of issue 7;
* ``growth``: the fitted exponent of the time in M (K = 1000) and in K (M = 1000);
  1 means linear in the number of pairs.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from ..evaluation import ViewSpec, evaluate
from ._timing import growth_exponent, interleaved_medians

SPEC = ViewSpec(2.0, 0.4)
TARGET_PAIRS_PER_S = 5e7
"""Issue 7: at least 5 x 10^7 camera-target pairs per second on one core."""


def _python_loop(cams: np.ndarray, tgts: np.ndarray, spec: ViewSpec) -> float:
    """The naive reference: eqs. (1)-(3) pair by pair in plain Python."""
    total = 0.0
    for cx, cy in cams:
        for tx, ty, phi in tgts:
            r = math.hypot(cx - tx, cy - ty)
            aim = math.atan2(ty - cy, tx - cx)
            total += math.exp(-0.5 * ((r - spec.d_opt) / spec.sigma) ** 2) * 0.5 * (
                1 - math.cos(aim - phi)
            )
    return total


def _numpy_plain(cams: np.ndarray, tgts: np.ndarray, spec: ViewSpec) -> np.ndarray:
    """The paper's eqs. (1)-(3) as one straightforward numpy expression (all pairs)."""
    dx = tgts[None, :, 0] - cams[:, None, 0]
    dy = tgts[None, :, 1] - cams[:, None, 1]
    aim = np.arctan2(dy, dx)
    e_dist = np.exp(-0.5 * ((np.hypot(dx, dy) - spec.d_opt) / spec.sigma) ** 2)
    out: np.ndarray = e_dist * 0.5 * (1.0 - np.cos(aim - tgts[None, :, 2]))
    return out


def _scene(m: int, k: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    cams = rng.uniform(-20, 20, (m, 2))
    tgts = np.column_stack([rng.uniform(-20, 20, (k, 2)), rng.uniform(-math.pi, math.pi, k)])
    return cams, tgts


def _all_pairs(cams: np.ndarray, tgts: np.ndarray) -> Any:
    return evaluate(cams[:, None, :], tgts[None, :, :], SPEC)


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All rows (see the module docstring); ``quick``: smaller sizes, fewer repeats."""
    repeats = 3 if quick else 9
    rows: list[dict[str, Any]] = []
    sizes = ((100, 100), (300, 300), (1000, 1000)) if quick else (
        (100, 100), (300, 300), (1000, 1000), (2000, 2000))
    small_c, small_t = _scene(30, 30, seed=1)
    for m, k in sizes:
        cams, tgts = _scene(m, k)
        ours, plain, loop = interleaved_medians(
            [functools.partial(_all_pairs, cams, tgts),
             functools.partial(_numpy_plain, cams, tgts, SPEC),
             functools.partial(_python_loop, small_c, small_t, SPEC)], repeats)
        pairs = m * k
        target = (m, k) == (1000, 1000)
        rows.append({
            "suite": "evaluation", "kind": "throughput", "M": m, "K": k,
            "median_ms": 1e3 * ours.wall, "pairs_per_s": pairs / ours.wall,
            "cpu_pairs_per_s": pairs / ours.cpu,
            "numpy_plain_pairs_per_s": pairs / plain.wall,
            "python_loop_pairs_per_s": 900 / loop.wall,
            "speedup_vs_plain": plain.wall / ours.wall, "speedup_vs_loop": loop.wall / ours.wall
            * pairs / 900, "repeats": repeats,
            "target_pairs_per_s": TARGET_PAIRS_PER_S if target else None,
            "meets_target": bool(pairs / ours.wall >= TARGET_PAIRS_PER_S) if target else None,
        })
    grid = (100, 300, 1000) if quick else (100, 300, 1000, 3000)
    for axis in ("M", "K"):
        wall, cpu = [], []
        for n in grid:
            cams, tgts = _scene(n, 1000) if axis == "M" else _scene(1000, n)
            (t,) = interleaved_medians([functools.partial(_all_pairs, cams, tgts)], repeats)
            wall.append(t.wall)
            cpu.append(t.cpu)
        rows.append({"suite": "evaluation", "kind": "growth", "in": axis,
                     "sizes": f"{grid[0]}-{grid[-1]}",
                     "fixed": "K=1000" if axis == "M" else "M=1000",
                     "exponent": growth_exponent(grid, wall),
                     "cpu_exponent": growth_exponent(grid, cpu)})
    return rows
