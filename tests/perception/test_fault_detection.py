"""Residual tests: detecting and isolating multipath ranges and dead-reckoning faults."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.errors import InputShapeError
from frontview.perception.faults import (
    DetectionRates,
    FaultDetector,
    FaultGenerator,
    detection_rates,
    fault_tolerant_position,
)

SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]])
PENTAGON = 2.0 + 1.8 * np.stack(
    [np.cos(2 * np.pi * np.arange(5) / 5), np.sin(2 * np.pi * np.arange(5) / 5)], axis=-1
)


def _ranges(true, beacons):
    return np.hypot(true[..., None, 0] - beacons[:, 0], true[..., None, 1] - beacons[:, 1])


def test_one_multipath_range_is_isolated_and_the_fix_is_exact():
    true = np.array([[1.0, 1.5]])
    ranges = _ranges(true, SQUARE)
    ranges[0, 2] += 0.35
    fix = fault_tolerant_position(true, [0.02, 0.02], SQUARE, ranges, 0.005)
    assert fix.detected.tolist() == [True] and fix.resolved.tolist() == [True]
    assert fix.range_fault.tolist() == [[False, False, True, False]]
    assert not fix.dead_reckoning_fault[0]
    np.testing.assert_allclose(fix.position, true, atol=1e-9)


def test_two_multipath_ranges_of_five_are_isolated():
    true = np.array([[2.3, 1.4]])
    ranges = _ranges(true, PENTAGON)
    ranges[0, [1, 3]] += [0.6, 0.2]
    fix = fault_tolerant_position(true + 0.01, [0.02, 0.02], PENTAGON, ranges, 0.005)
    assert fix.range_fault[0].tolist() == [False, True, False, True, False]
    assert np.hypot(*(fix.position[0] - true[0])) < 0.01


def test_phantom_travel_is_isolated_along_the_direction_driven():
    # the odometer counted 0.15 m along +x that the robot never drove
    true = np.array([[1.5, 2.0]])
    guess = true + np.array([[0.15, 0.0]])
    fix = fault_tolerant_position(guess, [0.01, 0.01], SQUARE, _ranges(true, SQUARE), 0.005,
                                  travel=[[0.2, 0.0]])
    assert fix.dead_reckoning_fault.tolist() == [True]
    assert fix.dead_reckoning_mode.tolist() == [1]
    assert fix.phantom_travel[0] == pytest.approx(0.15, abs=1e-6)
    assert not fix.range_fault.any()
    np.testing.assert_allclose(fix.position, true, atol=1e-6)


def test_dead_reckoning_off_sideways_is_a_plain_fault_within_the_gate():
    true = np.array([[1.5, 2.0]])
    guess = true + np.array([[0.0, 0.2]])  # across the direction driven: not phantom travel
    det = FaultDetector(dead_reckoning_gate=0.5)
    fix = fault_tolerant_position(guess, [0.01, 0.01], SQUARE, _ranges(true, SQUARE), 0.005,
                                  travel=[[0.2, 0.0]], detector=det)
    assert fix.dead_reckoning_mode.tolist() == [2]
    np.testing.assert_allclose(fix.position, true, atol=1e-9)
    # after 5 cm of travel, 20 cm is beyond 5 cm + a 10 cm gate: not allowed
    tight = FaultDetector(dead_reckoning_gate=0.1)
    fix = fault_tolerant_position(guess, [0.01, 0.01], SQUARE, _ranges(true, SQUARE), 0.005,
                                  travel=[[0.05, 0.0]], detector=tight)
    assert fix.dead_reckoning_mode.tolist() == [0]
    assert fix.detected.tolist() == [True] and fix.resolved.tolist() == [False]


def test_phantom_travel_cannot_exceed_the_travel_reported():
    true = np.array([[1.5, 2.0]])
    guess = true + np.array([[0.15, 0.0]])
    fix = fault_tolerant_position(guess, [0.01, 0.01], SQUARE, _ranges(true, SQUARE), 0.005,
                                  travel=[[0.06, 0.0]])
    # 15 cm ahead after 6 cm of travel: not a slip, but within 6 cm + the 10 cm gate
    assert fix.dead_reckoning_mode.tolist() == [2]


def test_a_short_range_is_not_taken_for_multipath():
    true = np.array([[1.0, 1.5]])
    ranges = _ranges(true, PENTAGON)
    ranges[0, 2] -= 0.35  # multipath only lengthens a path
    sided = fault_tolerant_position(true, [0.02, 0.02], PENTAGON, ranges, 0.005)
    assert sided.detected[0] and not sided.range_fault[0, 2]
    free = fault_tolerant_position(true, [0.02, 0.02], PENTAGON, ranges, 0.005,
                                   detector=FaultDetector(one_sided=False))
    assert free.range_fault[0].tolist() == [False, False, True, False, False]


def test_every_range_faulty_falls_back_to_dead_reckoning():
    true = np.array([[1.2, 2.2]])
    ranges = _ranges(true, SQUARE) + np.array([[0.3, 0.5, 0.4, 0.6]])
    fix = fault_tolerant_position(true, [0.01, 0.01], SQUARE, ranges, 0.005)
    assert fix.range_fault.all()
    np.testing.assert_allclose(fix.position, true, atol=1e-12)


def test_missing_ranges_are_never_flagged():
    true = np.array([[1.0, 1.0]])
    ranges = _ranges(true, SQUARE)
    ranges[0, 1] = np.nan
    ranges[0, 3] += 0.5
    fix = fault_tolerant_position(true, [0.02, 0.02], SQUARE, ranges, 0.005)
    assert fix.range_fault[0].tolist() == [False, False, False, True]


def test_false_alarms_on_clean_data_stay_near_alpha():
    rng = np.random.default_rng(11)
    n = 3000
    true = rng.uniform(0.5, 3.5, (n, 2))
    guess = true + rng.normal(0, 0.01, (n, 2))
    ranges = _ranges(true, SQUARE) + rng.normal(0, 0.005, (n, 4))
    det = FaultDetector(alpha=0.01)
    fix = fault_tolerant_position(guess, [0.01, 0.01], SQUARE, ranges, 0.005, detector=det)
    # the no-fault test rejects about alpha of clean fixes; each costs at most one exclusion
    assert 0.004 <= fix.detected.mean() <= 0.02
    assert fix.range_fault.mean() <= 0.01


def test_multipath_recall_at_twenty_percent_single_shot():
    rng = np.random.default_rng(12)
    n = 2000
    true = rng.uniform(0.5, 3.5, (n, 2))
    guess = true + rng.normal(0, 0.01, (n, 2))
    excess = FaultGenerator(multipath_prob=0.2).multipath((n, 5), rng)
    ranges = _ranges(true, PENTAGON) + rng.normal(0, 0.005, (n, 5)) + excess
    fix = fault_tolerant_position(guess, [0.01, 0.01], PENTAGON, ranges, 0.005)
    rates = detection_rates(fix.range_fault, excess > 0)
    assert rates.recall >= 0.98 and rates.false_alarm_rate <= 0.01


def test_hypothesis_table():
    excl, mode = FaultDetector().hypotheses(3)
    assert excl.shape == (24, 3)  # 8 subsets of 3 ranges x 3 dead-reckoning modes
    assert not excl[0].any() and mode[0] == 0
    assert sorted(np.bincount(mode).tolist()) == [8, 8, 8]
    excl, mode = FaultDetector(max_range_faults=1, dead_reckoning=False).hypotheses(3)
    assert excl.shape == (4, 3) and not mode.any()


def test_generator_draws_fixed_shapes_whatever_the_probabilities():
    a, b = np.random.default_rng(2), np.random.default_rng(2)
    FaultGenerator(multipath_prob=0.3, collision_prob=0.1).multipath((50, 4), a)
    FaultGenerator().multipath((50, 4), b)
    FaultGenerator(collision_prob=0.5).collisions(50, a)
    FaultGenerator().collisions(50, b)
    assert a.random() == b.random()


def test_generator_rates_and_sizes():
    gen = FaultGenerator(multipath_prob=0.2, multipath_excess=(0.2, 0.4), collision_prob=0.1)
    excess = gen.multipath((20000,), np.random.default_rng(0))
    hit = excess > 0
    assert hit.mean() == pytest.approx(0.2, abs=0.01)
    assert excess[hit].min() >= 0.2 and excess[hit].max() <= 0.4
    phantom = gen.collisions(20000, np.random.default_rng(1))
    assert (phantom > 0).mean() == pytest.approx(0.1, abs=0.01)
    same = gen.multipath((100,), np.random.default_rng(5))
    np.testing.assert_array_equal(same, gen.multipath((100,), np.random.default_rng(5)))


def test_detection_rates_by_hand():
    r = detection_rates([True, False, True, False, True], [True, True, False, False, False],
                        mask=[True, True, True, True, False])
    assert (r.true_positives, r.false_negatives, r.false_positives, r.true_negatives) == (
        1, 1, 1, 1)
    assert r.recall == 0.5 and r.false_alarm_rate == 0.5
    total = r + DetectionRates(1, 0, 0, 3)
    assert total.recall == pytest.approx(2 / 3) and total.false_alarm_rate == pytest.approx(0.2)
    assert math.isnan(DetectionRates(0, 0, 0, 1).recall)
    assert math.isnan(DetectionRates(1, 0, 0, 0).false_alarm_rate)
    with pytest.raises(InputShapeError, match="flagged and faulty must have the same shape"):
        detection_rates([True], [True, False])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"multipath_prob": -0.1}, r"FaultGenerator.multipath_prob must be in \[0, 1\]"),
        ({"collision_prob": 2.0}, r"FaultGenerator.collision_prob must be in \[0, 1\]"),
        ({"multipath_excess": (0.5, 0.1)}, r"FaultGenerator.multipath_excess must be a tuple"),
        ({"collision_travel": (0.1,)}, r"FaultGenerator.collision_travel must be a tuple"),
    ],
)
def test_generator_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        FaultGenerator(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"alpha": 1.0}, ValueError, r"FaultDetector.alpha must be in \(0, 1\), got 1.0"),
        ({"max_range_faults": -1}, ValueError, "FaultDetector.max_range_faults must be an int"),
        ({"dead_reckoning": 1}, TypeError, "FaultDetector.dead_reckoning must be a bool"),
        ({"start": "random"}, ValueError, "FaultDetector.start must be 'multistart'"),
        ({"n_refine": 0}, ValueError, "FaultDetector.n_refine must be an int >= 1"),
        ({"penalty": 0.0}, ValueError, "FaultDetector.penalty must be > 0, got 0.0"),
        ({"one_sided": "yes"}, TypeError, "FaultDetector.one_sided must be a bool"),
        ({"dead_reckoning_gate": -1.0}, ValueError, "FaultDetector.dead_reckoning_gate must be"),
    ],
)
def test_detector_validation(kwargs, error, message):
    with pytest.raises(error, match=message):
        FaultDetector(**kwargs)


def test_fault_tolerant_position_validation():
    ranges = _ranges(np.array([[1.0, 1.0]]), SQUARE)
    with pytest.raises(InputShapeError, match=r"guess must have shape \(N, 2\)"):
        fault_tolerant_position([1.0, 1.0], [0.01, 0.01], SQUARE, ranges, 0.005)
    with pytest.raises(InputShapeError, match=r"ranges must have shape \(1, B\)"):
        fault_tolerant_position([[1.0, 1.0]], [0.01, 0.01], SQUARE, ranges[0], 0.005)
    with pytest.raises(InputShapeError, match=r"valid must have shape \(1, 4\)"):
        fault_tolerant_position([[1.0, 1.0]], [0.01, 0.01], SQUARE, ranges, 0.005, valid=[True])
    with pytest.raises(InputShapeError, match=r"beacons must have shape \(4, 2\)"):
        fault_tolerant_position([[1.0, 1.0]], [0.01, 0.01], SQUARE[:3], ranges, 0.005)
    with pytest.raises(InputShapeError, match=r"travel must be finite with shape \(1, 2\)"):
        fault_tolerant_position([[1.0, 1.0]], [0.01, 0.01], SQUARE, ranges, 0.005, travel=[1.0])
    with pytest.raises(ValueError, match="guess_sigma must be > 0"):
        fault_tolerant_position([[1.0, 1.0]], [0.0, 0.01], SQUARE, ranges, 0.005)
