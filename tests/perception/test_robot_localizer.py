"""The step-by-step robot localizer the simulator plugs in."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.errors import InputShapeError
from frontview.perception.dead_reckoning import OdometryModel, integrate, wrap_angle
from frontview.perception.faults import FaultDetector, FaultGenerator
from frontview.perception.localizer import LocalizerParams, PerfectLocalizer, RobotLocalizer
from frontview.perception.ranging import RangingModel

BEACONS = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]])


def _drive(loc, n_steps, dt, rng, *, m=5, turn=0.2, speed=0.1, seed=0):
    """Robots on gentle arcs around the room centre; returns (truths, estimates)."""
    start_rng = np.random.default_rng(seed)
    poses = np.column_stack([start_rng.uniform(1.0, 3.0, (m, 2)), start_rng.uniform(-3, 3, m)])
    truths, ests = [], []
    for step in range(n_steps):
        if step:
            poses = integrate(poses, np.full(m, speed * dt), np.full(m, turn * dt))
        truths.append(poses.copy())
        ests.append(loc.update(step * dt, poses, rng))
    return np.array(truths), np.array(ests)


def test_estimates_follow_the_truth():
    loc = RobotLocalizer(BEACONS)
    truths, ests = _drive(loc, 120, 0.1, np.random.default_rng(1))
    err = np.hypot(*(ests[..., :2] - truths[..., :2]).transpose(2, 0, 1))
    assert err.max() < 0.05
    assert np.sqrt(np.mean(err**2)) < 0.015
    assert ests.shape == truths.shape


def test_fixes_come_once_per_ping_cycle():
    loc = RobotLocalizer(BEACONS)
    cycle = loc.schedule.cycle  # 4 beacons x 5 pings x (5 m / 343 m/s + 5 ms) = 0.391 s
    assert cycle == pytest.approx(20 * (5.0 / RangingModel().speed + 0.005))
    assert loc.fix_interval == cycle
    _drive(loc, 40, 0.1, np.random.default_rng(2))  # 3.9 s: fixes at 0, 0.4, ..., 3.6
    assert loc.n_fixes == math.floor(3.9 / 0.4) + 1
    assert loc.last_fix is not None and loc.last_fix.time == pytest.approx(3.6)


def test_same_seed_same_estimates():
    params = LocalizerParams(faults=FaultGenerator(multipath_prob=0.2, collision_prob=0.05))
    a = _drive(RobotLocalizer(BEACONS, params), 30, 0.2, np.random.default_rng(9))[1]
    b = _drive(RobotLocalizer(BEACONS, params), 30, 0.2, np.random.default_rng(9))[1]
    np.testing.assert_array_equal(a, b)


def test_heading_correction_removes_an_initial_heading_error():
    # one robot starts believing its heading is 0.3 rad off; only the correction fixes it
    def run(gain):
        params = LocalizerParams(initial_heading_sigma=1e-9, heading_gain=gain)
        loc = RobotLocalizer(BEACONS, params)
        rng = np.random.default_rng(4)
        pose = np.array([[1.0, 2.0, 0.0]])
        loc.update(0.0, pose, rng)
        loc._reckoner().poses[0, 2] = 0.3  # inject the error
        for step in range(1, 150):
            pose = integrate(pose, [0.02], [0.004])
            est = loc.update(0.2 * step, pose, rng)
        return abs(float(wrap_angle(est[0, 2] - pose[0, 2])))

    uncorrected, corrected = run(0.0), run(0.5)
    assert uncorrected > 0.25
    # what is left is the odometer's own drift over 3 m and the fixes' noise (~0.05 rad)
    assert corrected < 0.1 and corrected < 0.3 * uncorrected


def test_multipath_is_flagged_and_does_not_hurt_much():
    faults = FaultGenerator(multipath_prob=0.2)
    clean = RobotLocalizer(BEACONS, LocalizerParams())
    tolerant = RobotLocalizer(BEACONS, LocalizerParams(faults=faults))
    naive = RobotLocalizer(BEACONS, LocalizerParams(faults=faults, detector=None))
    errs = {}
    for name, loc in (("clean", clean), ("tolerant", tolerant), ("naive", naive)):
        truths, ests = _drive(loc, 60, 0.4, np.random.default_rng(3), m=20)
        errs[name] = float(np.sqrt(np.mean((ests[..., :2] - truths[..., :2]) ** 2)))
    assert tolerant.range_rates.recall > 0.95
    assert tolerant.range_rates.false_alarm_rate < 0.03
    assert errs["tolerant"] < 2.0 * errs["clean"] < errs["naive"]
    assert naive.range_rates.true_positives == 0  # no detector, nothing flagged


def test_collisions_are_flagged():
    faults = FaultGenerator(collision_prob=0.1, collision_travel=(0.1, 0.2))
    loc = RobotLocalizer(BEACONS, LocalizerParams(faults=faults))
    _drive(loc, 80, 0.4, np.random.default_rng(6), m=20)
    rates = loc.dead_reckoning_rates
    assert rates.true_positives + rates.false_negatives > 50
    assert rates.recall > 0.9 and rates.false_alarm_rate < 0.05


def test_plain_eq6_with_the_paper_start():
    params = LocalizerParams(detector=None, start="dead-reckoning")
    truths, ests = _drive(RobotLocalizer(BEACONS, params), 50, 0.2, np.random.default_rng(8))
    assert np.abs(ests[..., :2] - truths[..., :2]).max() < 0.05


def test_a_still_robot_gets_no_phantom_travel():
    faults = FaultGenerator(collision_prob=1.0)
    loc = RobotLocalizer(BEACONS, LocalizerParams(faults=faults, odometry=OdometryModel()))
    rng = np.random.default_rng(0)
    pose = np.array([[2.0, 2.0, 0.0]])
    for step in range(5):
        loc.update(0.4 * step, pose, rng)
    assert loc.dead_reckoning_rates.true_positives + loc.dead_reckoning_rates.false_negatives == 0


def test_beacons_can_move_between_fixes():
    loc = RobotLocalizer(BEACONS)
    loc.set_beacons(BEACONS[:3] + 0.5)
    assert loc.schedule.beacon.max() == 2
    with pytest.raises(InputShapeError, match="at least one beacon"):
        loc.set_beacons(np.empty((0, 2)))


def test_perfect_localizer_returns_the_truth():
    out = PerfectLocalizer().update(1.0, [[1.0, 2.0, 3.0, 4.0]], np.random.default_rng(0))
    np.testing.assert_array_equal(out, [[1.0, 2.0, 3.0]])


def test_update_validation():
    loc = RobotLocalizer(BEACONS)
    rng = np.random.default_rng(0)
    loc.update(1.0, [[1.0, 1.0, 0.0]], rng)
    with pytest.raises(ValueError, match=r"t must not decrease: got 0\.5 after 1\.0"):
        loc.update(0.5, [[1.0, 1.0, 0.0]], rng)
    with pytest.raises(InputShapeError, match=r"true_poses must keep shape \(1, 3\)"):
        loc.update(2.0, [[1.0, 1.0, 0.0], [2.0, 2.0, 0.0]], rng)
    with pytest.raises(ValueError, match="t must be finite"):
        loc.update(float("nan"), [[1.0, 1.0, 0.0]], rng)
    loc.reset()
    loc.update(0.0, [[1.0, 1.0, 0.0], [2.0, 2.0, 0.0]], rng)  # a fresh start accepts new M
    with pytest.raises(RuntimeError, match="call update"):
        RobotLocalizer(BEACONS)._reckoner()


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"heading_gain": 1.5}, ValueError, r"LocalizerParams.heading_gain must be in \[0, 1\]"),
        ({"fix_interval": 0.0}, ValueError, "LocalizerParams.fix_interval must be > 0"),
        ({"initial_sigma": -1.0}, ValueError, "LocalizerParams.initial_sigma must be >= 0"),
        ({"heading_baseline": 0.0}, ValueError, "LocalizerParams.heading_baseline must be > 0"),
        ({"start": "best"}, ValueError, "LocalizerParams.start must be 'multistart'"),
        ({"ranging": 3}, TypeError, "LocalizerParams.ranging must be a RangingModel"),
        ({"detector": "on"}, TypeError, "LocalizerParams.detector must be a FaultDetector"),
    ],
)
def test_params_validation(kwargs, error, message):
    with pytest.raises(error, match=message):
        LocalizerParams(**kwargs)


def test_constructor_validation():
    with pytest.raises(TypeError, match="params must be LocalizerParams"):
        RobotLocalizer(BEACONS, FaultDetector())  # type: ignore[arg-type]
    with pytest.raises(InputShapeError, match=r"beacons must have shape \(N, 2\)"):
        RobotLocalizer([1.0, 2.0])
