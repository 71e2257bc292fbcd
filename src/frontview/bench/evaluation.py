"""Evaluation throughput: camera-target pairs per second for eq. (3)."""

from __future__ import annotations

import math

import numpy as np

from ..evaluation import ViewSpec, evaluate
from ._timing import median_time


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


def run(quick: bool = False) -> list[dict]:
    """Pairs per second of :func:`frontview.evaluate` (all pairs of M cameras x K targets)."""
    rng = np.random.default_rng(0)
    spec = ViewSpec(2.0, 0.4)
    rows = []
    m, k = (300, 300) if quick else (1000, 1000)
    cams = rng.uniform(-20, 20, (m, 2))
    tgts = np.column_stack([rng.uniform(-20, 20, (k, 2)), rng.uniform(-math.pi, math.pi, k)])
    t = median_time(lambda: evaluate(cams[:, None, :], tgts[None, :, :], spec), repeats=5)
    small_c, small_t = cams[:30], tgts[:30]
    t_ref = median_time(lambda: _python_loop(small_c, small_t, spec), repeats=3)
    pairs_ref = len(small_c) * len(small_t)
    rows.append({
        "suite": "evaluation", "case": f"evaluate {m}x{k} pairs",
        "median_s": t, "pairs_per_s": m * k / t,
        "reference": "python loop", "reference_pairs_per_s": pairs_ref / t_ref,
        "speedup": (m * k / t) / (pairs_ref / t_ref),
    })
    return rows
