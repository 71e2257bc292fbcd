"""A quick run of the fault-tolerance experiment, with loose bounds.

The measured numbers come from ``examples/fault_tolerance_experiment.py`` at full
size; this is the same computation on fewer robots and steps.
"""

from __future__ import annotations

import numpy as np
import pytest

from frontview.perception.experiment import TrialSetup, beacon_ring, fault_tolerance_trials
from frontview.perception.faults import FaultGenerator

QUICK = TrialSetup(n_robots=40, n_steps=25)


@pytest.fixture(scope="module")
def report():
    return fault_tolerance_trials(QUICK, seed=0)


def test_quick_run_meets_loose_bounds(report):
    assert report.n_fixes == 40 * 26
    assert report.ratio <= 2.0  # full run: see the example script
    assert report.range_rates.recall >= 0.9
    assert report.range_rates.false_alarm_rate <= 0.05
    assert report.dead_reckoning_rates.false_alarm_rate <= 0.05
    assert report.clean_range_rates.false_alarm_rate <= 0.05
    # without the residual tests, multipath wrecks the fixes
    assert report.rms["naive"] > 5.0 * report.rms["clean"]


def test_same_seed_same_report(report):
    again = fault_tolerance_trials(QUICK, seed=0)
    assert again.rms == report.rms
    assert again.range_rates == report.range_rates
    assert again.dead_reckoning_rates == report.dead_reckoning_rates


def test_fault_free_pipelines_share_their_noise():
    # with no faults injected, the naive and clean pipelines see identical data
    setup = TrialSetup(n_robots=5, n_steps=4, faults=FaultGenerator())
    out = fault_tolerance_trials(setup, seed=3)
    assert out.rms["naive"] == out.rms["clean"]
    assert out.range_rates.true_positives + out.range_rates.false_negatives == 0


def test_summary_is_flat_and_complete(report):
    summary = report.summary()
    for key in ("rms_ratio_tolerant_over_clean", "range_recall", "range_false_alarm_rate",
                "collision_recall", "collision_false_alarm_rate", "n_fixes"):
        assert key in summary
    assert all(isinstance(v, (int, float)) for v in summary.values())


def test_beacon_ring_by_hand():
    # three beacons on a circle of radius 0.45 * 2 = 0.9 about (1, 1)
    np.testing.assert_allclose(beacon_ring(3, 2.0)[0], [1.9, 1.0])
    np.testing.assert_allclose(np.hypot(*(beacon_ring(3, 2.0) - 1.0).T), 0.9)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_robots": 0}, r"TrialSetup.n_robots must be an int >= 1, got 0"),
        ({"n_steps": 1.5}, r"TrialSetup.n_steps must be an int >= 1, got 1.5"),
        ({"n_beacons": 0}, r"TrialSetup.n_beacons must be an int >= 1, got 0"),
        ({"room": -1.0}, r"TrialSetup.room must be > 0, got -1.0"),
        ({"speed": 0.0}, r"TrialSetup.speed must be > 0, got 0.0"),
        ({"turn_sigma": 0.0}, r"TrialSetup.turn_sigma must be > 0, got 0.0"),
    ],
)
def test_setup_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TrialSetup(**kwargs)
