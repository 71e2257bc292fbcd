"""The plug-in target estimator: filtering, fusion, facing, prediction, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.errors import InputShapeError
from frontview.perception.estimator import PerfectTargets, TargetEstimator, TrackerParams
from frontview.perception.kalman import cv_predict, position_update
from frontview.perception.sensor import TargetSensor

OBSERVERS = [[0.0, -2.0, math.pi / 2], [2.0, 2.0, -math.pi / 2], [-2.0, 1.0, 0.0]]


def _walk(est, n_steps, dt, seed, *, speed=(0.4, 0.1)):
    rng = np.random.default_rng(seed)
    truths, outs = [], []
    for i in range(n_steps):
        t = dt * i
        tgt = np.array([[-1.0 + speed[0] * t, 0.5 + speed[1] * t, math.atan2(speed[1], speed[0])],
                        [1.0 - 0.3 * t, -0.5, math.pi]])
        truths.append(tgt)
        outs.append(est.estimate(t, tgt, rng))
    return np.array(truths), np.array(outs)


def _steady_state_position_variance(tracker, r_var, dt):
    """Iterate the filter's own Riccati recursion (no data) to its fixed point."""
    mean, cov = np.zeros((1, 4)), np.eye(4)[None]
    for _ in range(500):
        mean, cov = cv_predict(mean, cov, dt, tracker.accel_sigma)
        mean, cov = position_update(mean, cov, [[0.0, 0.0]], r_var)
    return float(cov[0, 0, 0] + cov[0, 1, 1])


@pytest.mark.parametrize("accel_sigma", [0.1, 0.5])
def test_error_is_what_the_filter_claims_and_below_the_raw_detections(accel_sigma):
    sensor = TargetSensor(position_sigma=0.08, range_sigma_slope=0.0, detection_prob=1.0,
                          max_range=None)
    tracker = TrackerParams(accel_sigma=accel_sigma)
    est = TargetEstimator(sensor, tracker, observers=OBSERVERS[:1])
    truths, outs = _walk(est, 200, 0.2, seed=1)
    err2 = np.sum((outs[30:, :, :2] - truths[30:, :, :2]) ** 2, axis=-1)
    claimed = _steady_state_position_variance(tracker, 0.08**2, 0.2)
    # constant-velocity truth: the mean squared error matches the filter's covariance
    assert np.mean(err2) == pytest.approx(claimed, rel=0.25)
    # ... which is below a raw detection's 2 * 0.08^2
    assert claimed < 0.8 * 2 * 0.08**2
    # and the velocity is within four of the filter's own standard deviations
    v_sd = np.sqrt(np.diag(est.covariance[0])[2:])
    assert np.all(np.abs(est.mean[0, 2:] - [0.4, 0.1]) < 4 * v_sd)


def test_same_seed_same_estimates():
    sensor = TargetSensor(clutter_rate=0.3)
    a = _walk(TargetEstimator(sensor, observers=OBSERVERS), 25, 0.2, seed=7)[1]
    b = _walk(TargetEstimator(sensor, observers=OBSERVERS), 25, 0.2, seed=7)[1]
    np.testing.assert_array_equal(a, b)


def test_facing_comes_from_the_motion_when_never_seen():
    sensor = TargetSensor(facing_prob=0.0, max_range=None)
    est = TargetEstimator(sensor, TrackerParams(init_facing_sigma=1.0), observers=OBSERVERS)
    _, outs = _walk(est, 60, 0.2, seed=3)
    # target 0 walks at atan2(0.1, 0.4) = 0.245 rad; target 1 walks towards -x (pi)
    assert abs(outs[-1, 0, 2] - math.atan2(0.1, 0.4)) < 0.15
    assert abs(math.remainder(outs[-1, 1, 2] - math.pi, 2 * math.pi)) < 0.15


def test_observed_facing_is_used():
    sensor = TargetSensor(facing_prob=1.0, facing_sigma=0.05, max_range=None)
    est = TargetEstimator(sensor, observers=OBSERVERS)
    rng = np.random.default_rng(0)
    for i in range(20):  # a target standing still, facing 2 rad
        out = est.estimate(0.2 * i, [[0.0, 0.0, 2.0]], rng)
    assert out[0, 2] == pytest.approx(2.0, abs=0.05)
    assert est.last is not None and est.last.facing_seen.all()


def test_lead_time_predicts_ahead():
    est = TargetEstimator(TargetSensor(max_range=None),
                          TrackerParams(lead_time=1.5, accel_sigma=0.1), observers=OBSERVERS)
    truths, outs = _walk(est, 40, 0.2, seed=2)
    np.testing.assert_allclose(outs[-1], est.predict(1.5))
    np.testing.assert_allclose(est.predict(1.5)[:, :2], est.mean[:, :2] + 1.5 * est.mean[:, 2:])
    # 1.5 s ahead of target 0 is (x + 0.6, y + 0.15)
    np.testing.assert_allclose(outs[-1, 0, :2], truths[-1, 0, :2] + [0.6, 0.15], atol=0.15)


def test_unseen_targets_coast_and_grow_uncertain():
    est = TargetEstimator(TargetSensor(max_range=0.5), observers=[[10.0, 10.0, 0.0]])
    rng = np.random.default_rng(0)
    est.estimate(0.0, [[0.0, 0.0, 0.0]], rng)
    before = est.covariance[0, 0, 0]
    est.estimate(2.0, [[1.0, 0.0, 0.0]], rng)
    assert est.last is not None and not est.last.updated.any()
    assert est.covariance[0, 0, 0] > before
    # no detections: the track only predicts (it was born at rest)
    np.testing.assert_allclose(est.mean[0, :2], est.predict()[0, :2])


def test_two_robots_fuse_like_sequential_updates():
    # the estimator's one fused update equals two sequential Kalman updates
    sensor = TargetSensor(detection_prob=1.0, facing_prob=0.0, max_range=None)
    est = TargetEstimator(sensor, observers=[[0.0, -1.0, 0.0], [3.0, 0.0, 0.0]])
    rng = np.random.default_rng(5)
    est.estimate(0.0, [[0.0, 0.0, 0.0]], rng)
    mean0, cov0 = est.mean.copy(), est.covariance.copy()
    est.estimate(0.5, [[0.1, 0.0, 0.0]], rng)
    det = est.last.detections if est.last is not None else None
    assert det is not None and len(det) == 2
    m, p = cv_predict(mean0, cov0, 0.5, est.tracker.accel_sigma)
    for i in range(2):
        m, p = position_update(m, p, det.position[i][None], det.sigma[i] ** 2)
    np.testing.assert_allclose(est.mean, m, atol=1e-12)
    np.testing.assert_allclose(est.covariance, p, atol=1e-12)


def test_localization_error_of_the_observer_enters_the_estimate():
    # the robot believes it is 0.3 m right of where it is: so is the target it sees
    sensor = TargetSensor(position_sigma=0.01, range_sigma_slope=0.0, detection_prob=1.0,
                          max_range=None)
    est = TargetEstimator(sensor, TrackerParams(accel_sigma=0.05))
    est.observe_from([[0.0, 0.0, 0.0]], believed=[[0.3, 0.0, 0.0]], pose_sigma=0.1)
    rng = np.random.default_rng(0)
    for i in range(100):
        out = est.estimate(0.1 * i, [[1.0, 1.0, 0.0]], rng)
    assert out[0, 0] == pytest.approx(1.3, abs=0.03)
    assert est.last is not None and est.last.updated.all()


def test_pose_sigma_widens_the_detections():
    sensor = TargetSensor(position_sigma=0.01, range_sigma_slope=0.0, detection_prob=1.0,
                          max_range=None)
    covs = []
    for pose_sigma in (0.0, 0.1):
        est = TargetEstimator(sensor)
        est.observe_from([[0.0, 0.0, 0.0]], pose_sigma=pose_sigma)
        rng = np.random.default_rng(0)
        for i in range(5):
            est.estimate(0.2 * i, [[1.0, 0.0, 0.0]], rng)
        covs.append(est.covariance[0, 0, 0])
    assert covs[1] > 10 * covs[0]
    with pytest.raises(ValueError, match="pose_sigma must be finite and >= 0"):
        TargetEstimator().observe_from([[0.0, 0.0, 0.0]], pose_sigma=-1.0)
    with pytest.raises(InputShapeError, match=r"pose_sigma must be a float or shape \(1,\)"):
        TargetEstimator().observe_from([[0.0, 0.0, 0.0]], pose_sigma=[0.1, 0.2])


def test_without_observers_nothing_is_seen():
    est = TargetEstimator()
    rng = np.random.default_rng(0)
    est.estimate(0.0, [[0.0, 0.0, 0.0]], rng)
    est.estimate(1.0, [[1.0, 0.0, 0.0]], rng)
    assert est.last is not None and len(est.last.detections) == 0


def test_perfect_targets_are_the_truth():
    out = PerfectTargets().estimate(0.0, [[1.0, 2.0, 3.0]], np.random.default_rng(0))
    np.testing.assert_array_equal(out, [[1.0, 2.0, 3.0]])


def test_estimate_validation():
    est = TargetEstimator(observers=OBSERVERS)
    rng = np.random.default_rng(0)
    est.estimate(1.0, [[0.0, 0.0, 0.0]], rng)
    with pytest.raises(ValueError, match=r"t must not decrease: got 0\.5 after 1\.0"):
        est.estimate(0.5, [[0.0, 0.0, 0.0]], rng)
    with pytest.raises(InputShapeError, match="tracks 1 targets, got 2: call reset"):
        est.estimate(2.0, [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], rng)
    with pytest.raises(ValueError, match="t must be finite"):
        est.estimate(float("inf"), [[0.0, 0.0, 0.0]], rng)
    est.reset()
    assert est.estimate(0.0, [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], rng).shape == (2, 3)
    with pytest.raises(InputShapeError, match=r"believed must have shape \(3, 3\)"):
        est.observe_from(OBSERVERS, believed=[[0.0, 0.0, 0.0]])
    with pytest.raises(TypeError, match="sensor must be a TargetSensor"):
        TargetEstimator(sensor=TrackerParams())  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="tracker must be TrackerParams"):
        TargetEstimator(tracker=TargetSensor())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"TargetEstimator\.predict\.horizon must be >= 0"):
        est.predict(-1.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"accel_sigma": 0.0}, r"TrackerParams.accel_sigma must be > 0, got 0.0"),
        ({"facing_rate_sigma": -1.0}, r"TrackerParams.facing_rate_sigma must be > 0"),
        ({"init_position_sigma": 0.0}, r"TrackerParams.init_position_sigma must be > 0"),
        ({"gate_probability": 1.0}, r"TrackerParams.gate_probability must be in \(0, 1\)"),
        ({"min_speed": -0.1}, r"TrackerParams.min_speed must be >= 0"),
        ({"lead_time": -1.0}, r"TrackerParams.lead_time must be >= 0, got -1.0"),
    ],
)
def test_tracker_params_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TrackerParams(**kwargs)
