"""Timing helpers: medians over repeats, and growth exponents."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Timing", "growth_exponent", "interleaved_medians", "median_time"]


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


@dataclass(frozen=True)
class Timing:
    """Medians of one benchmarked call: wall time and this process's CPU time, seconds.

    On a shared machine the wall time includes waiting for a core; the CPU time
    does not, and is the better estimate of the speed on one free core.
    """

    wall: float
    cpu: float


def interleaved_medians(
    fns: Sequence[Callable[[], Any]], repeats: int, *, warmup: bool = True
) -> list[Timing]:
    """Median wall and CPU time of one call of each function, the calls interleaved.

    One warm-up call each (unless ``warmup`` is False), then ``repeats`` rounds
    calling every function once: on a shared machine, load then slows all
    candidates alike, so their ratios (fast path against reference) are
    measured under the same conditions.
    """
    if warmup:
        for fn in fns:
            fn()
    wall: list[list[float]] = [[] for _ in fns]
    cpu: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            start, start_cpu = time.perf_counter(), time.process_time()
            fn()
            cpu[i].append(time.process_time() - start_cpu)
            wall[i].append(time.perf_counter() - start)
    return [Timing(float(np.median(w)), float(np.median(c))) for w, c in zip(wall, cpu,
                                                                          strict=True)]


def growth_exponent(sizes: Sequence[float], times: Sequence[float]) -> float:
    """Least-squares slope of log(time) against log(size): time ~ size ** exponent.

    Examples
    --------
    >>> round(growth_exponent([10, 100, 1000], [1.0, 100.0, 10000.0]), 6)
    2.0
    """
    slope = np.polyfit(np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float)), 1)[0]
    return float(slope)
