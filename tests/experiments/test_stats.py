"""Confidence intervals over seeds: hand values, scipy as reference, coverage, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from frontview.experiments.stats import Interval, mean_ci, paired_difference


def test_t_interval_by_hand_and_against_scipy():
    # 2, 4, 4, 4, 5, 5, 7, 9: mean 5, s = sqrt(32 / 7) = 2.13809; t_{0.975, 7} = 2.36462
    values = [2, 4, 4, 4, 5, 5, 7, 9]
    ci = mean_ci(values)
    half = 2.364624251592785 * math.sqrt(32 / 7) / math.sqrt(8)
    assert (ci.mean, ci.n) == (5.0, 8)
    assert ci.low == pytest.approx(5 - half) and ci.high == pytest.approx(5 + half)
    ref = stats.t.interval(0.9, 7, loc=5.0, scale=stats.sem(values))
    ci90 = mean_ci(values, confidence=0.9)
    assert (ci90.low, ci90.high) == pytest.approx(ref)
    assert ci.std == pytest.approx(math.sqrt(32 / 7))


def test_t_interval_covers_the_true_mean_about_95_percent():
    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(400):
        ci = mean_ci(rng.normal(3.0, 2.0, size=10))
        hits += ci.low <= 3.0 <= ci.high
    assert 0.92 <= hits / 400 <= 0.98  # binomial sd of the share: 0.011


def test_bootstrap_is_seeded_and_brackets_the_mean():
    values = np.random.default_rng(2).exponential(1.0, size=25)
    a = mean_ci(values, method="bootstrap", seed=5)
    b = mean_ci(values, method="bootstrap", seed=5)
    assert a == b and a.low < a.mean < a.high
    assert mean_ci([1.0, 1.0, 1.0], method="bootstrap").half_width == 0.0


def test_undefined_intervals():
    assert math.isnan(mean_ci([]).mean)
    one = mean_ci([0.5, float("nan")])  # NaN dropped: one value, no interval
    assert (one.mean, one.n) == (0.5, 1) and math.isnan(one.low)
    assert one.format() == "0.500"
    assert Interval(math.nan, math.nan, math.nan, 0, math.nan, 0.95, "t").format() == "n/a"


def test_paired_difference_removes_the_shared_variance():
    base = np.array([10.0, 20.0, 30.0, 40.0])
    ci = paired_difference(base + np.array([1.0, 1.2, 0.8, 1.0]), base)
    assert ci.mean == pytest.approx(1.0) and ci.high - ci.low < 0.6
    assert mean_ci(base + 1).high - mean_ci(base + 1).low > 20  # unpaired: swamped


@pytest.mark.parametrize(("call", "match"), [
    (lambda: mean_ci([1.0, 2.0], confidence=1.0), r"confidence must be in \(0, 1\), got 1.0"),
    (lambda: mean_ci([1.0, 2.0], method="normal"), "method must be one of"),
    (lambda: mean_ci([1.0, 2.0], method="bootstrap", n_boot=0), "n_boot must be an int >= 1"),
    (lambda: paired_difference([1.0], [1.0, 2.0]), "same length, got 1 and 2"),
])
def test_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()
