"""Confidence intervals over seeds: Student's t (default) or a percentile bootstrap.

Monte Carlo runs with different seeds are independent draws of a metric, so
the mean over n seeds has the usual interval

    ``mean +- t_{(1 + confidence) / 2, n - 1} * s / sqrt(n)``

with ``s`` the sample standard deviation (ddof = 1). It is exact for normal
draws and close for moderate n otherwise. For skewed or bounded metrics (a
lifetime censored at the run's duration, a share near 0 or 1) the percentile
bootstrap is offered: resample the n values with replacement ``n_boot``
times (seeded) and take the ``(1 - confidence) / 2`` and ``(1 + confidence) /
2`` quantiles of the resampled means. Non-finite values (a metric undefined
for some run) are dropped first; with fewer than two values the interval is
undefined (NaN bounds).

Differences between two policies on the same seeds are paired
(:func:`paired_difference`): the interval of the mean of per-seed
differences, which removes the scenario-to-scenario variance both share.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from ..errors import ParameterError

__all__ = ["CI_METHODS", "Interval", "mean_ci", "paired_difference"]

CI_METHODS = ("t", "bootstrap")
"""Names of the interval methods (see the module docstring)."""


@dataclass(frozen=True)
class Interval:
    """A mean and its confidence interval.

    Attributes
    ----------
    mean : float
        NaN when no finite value was given.
    low, high : float
        Bounds; NaN when fewer than two values were given.
    n : int
        Number of finite values used.
    std : float
        Sample standard deviation (ddof = 1); NaN for n < 2.
    confidence : float
    method : str

    Examples
    --------
    >>> str(Interval(0.5, 0.4, 0.6, 10, 0.1, 0.95, "t"))
    '0.500 [0.400, 0.600]'
    """

    mean: float
    low: float
    high: float
    n: int
    std: float
    confidence: float
    method: str

    def __str__(self) -> str:
        return self.format()

    def format(self, digits: int = 3) -> str:
        """``"mean [low, high]"`` with ``digits`` decimals (``n/a`` where undefined)."""
        def show(v: float) -> str:
            return "n/a" if not math.isfinite(v) else f"{v:.{digits}f}"

        if not math.isfinite(self.low):
            return show(self.mean)
        return f"{show(self.mean)} [{show(self.low)}, {show(self.high)}]"

    @property
    def half_width(self) -> float:
        """``(high - low) / 2``."""
        return 0.5 * (self.high - self.low)


def _check(confidence: float, method: str) -> None:
    if not isinstance(confidence, (int, float)) or not 0.0 < confidence < 1.0:
        raise ParameterError(f"confidence must be in (0, 1), got {confidence!r}")
    if method not in CI_METHODS:
        raise ParameterError(f"method must be one of {CI_METHODS}, got {method!r}")


def mean_ci(
    values: Sequence[float] | np.ndarray,
    *,
    confidence: float = 0.95,
    method: str = "t",
    n_boot: int = 4000,
    seed: int = 0,
) -> Interval:
    """Mean of ``values`` and its confidence interval.

    Parameters
    ----------
    values : array_like of float
        One value per seed; non-finite entries are dropped.
    confidence : float, optional
        In (0, 1); default 0.95.
    method : {"t", "bootstrap"}, optional
        Default ``"t"``.
    n_boot : int, optional
        Bootstrap resamples; default 4000.
    seed : int, optional
        Seed of the bootstrap; default 0.

    Returns
    -------
    Interval

    Examples
    --------
    Values 1, 2, 3: mean 2, s = 1, t_{0.975, 2} = 4.3027, half-width 4.3027 / sqrt(3):

    >>> ci = mean_ci([1.0, 2.0, 3.0])
    >>> round(ci.mean, 6), round(ci.low, 4), round(ci.high, 4)
    (2.0, -0.4841, 4.4841)
    >>> mean_ci([1.0, 2.0], method="jackknife")
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: method must be one of ('t', 'bootstrap'), got 'jackknife'
    """
    _check(confidence, method)
    arr = np.asarray(values, dtype=np.float64).reshape(-1)
    arr = arr[np.isfinite(arr)]
    n = int(arr.size)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0, math.nan, confidence, method)
    mean = float(arr.mean())
    if n < 2:
        return Interval(mean, math.nan, math.nan, 1, math.nan, confidence, method)
    std = float(arr.std(ddof=1))
    if method == "t":
        half = float(stats.t.ppf(0.5 * (1.0 + confidence), n - 1)) * std / math.sqrt(n)
        low, high = mean - half, mean + half
    else:
        if not isinstance(n_boot, int) or n_boot < 1:
            raise ParameterError(f"n_boot must be an int >= 1, got {n_boot!r}")
        rng = np.random.default_rng(seed)
        means = arr[rng.integers(0, n, size=(n_boot, n))].mean(axis=1)
        alpha = 0.5 * (1.0 - confidence)
        low, high = (float(q) for q in np.quantile(means, [alpha, 1.0 - alpha]))
    return Interval(mean, float(low), float(high), n, std, confidence, method)


def paired_difference(a: Any, b: Any, **options: Any) -> Interval:
    """Interval of the mean of ``a - b`` over paired runs (same seeds, same order).

    Parameters
    ----------
    a, b : array_like of float, same length
    **options
        Passed to :func:`mean_ci`.

    Examples
    --------
    >>> str(paired_difference([3.0, 4.0, 5.0], [1.0, 2.0, 3.0]))  # differences 2, 2, 2
    '2.000 [2.000, 2.000]'
    """
    x = np.asarray(a, dtype=np.float64).reshape(-1)
    y = np.asarray(b, dtype=np.float64).reshape(-1)
    if x.shape != y.shape:
        raise ParameterError(f"paired values must have the same length, got {x.size} and {y.size}")
    return mean_ci(x - y, **options)
