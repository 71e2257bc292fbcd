"""Timing helpers: medians over repeats, and growth exponents."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

__all__ = ["median_time", "growth_exponent"]


def median_time(fn: Callable[[], Any], *, repeats: int = 7, min_time: float = 0.05) -> float:
    """Median wall time of one call of ``fn`` over ``repeats`` batches.

    Each batch calls ``fn`` often enough to last about ``min_time`` seconds, so
    fast calls are not dominated by timer resolution.
    """
    fn()  # warm-up (imports, caches)
    start = time.perf_counter()
    fn()
    once = max(time.perf_counter() - start, 1e-7)
    inner = max(1, int(min_time / once))
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            fn()
        samples.append((time.perf_counter() - start) / inner)
    return float(np.median(samples))


def growth_exponent(sizes: Sequence[float], times: Sequence[float]) -> float:
    """Least-squares slope of log(time) against log(size)."""
    slope = np.polyfit(np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float)), 1)[0]
    return float(slope)
