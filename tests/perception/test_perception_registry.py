"""One conformance check over every registered target estimator and localizer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.perception import (
    LOCALIZERS,
    TARGET_ESTIMATORS,
    TRACKERS,
    LocalizerBase,
    TargetEstimatorBase,
    make_localizer,
    make_target_estimator,
)

BEACONS = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]
LOCALIZER_ARGS = {"beacon": {"beacons": BEACONS}}


def _targets(t):
    return np.array([[0.5 + 0.2 * t, 1.0, 0.0], [2.0, 2.0 - 0.1 * t, -math.pi / 2]])


def _robots(t):
    return np.array([[1.0 + 0.1 * t, 0.5, 0.3], [3.0, 3.0 - 0.05 * t, 2.0]])


def test_registries_hold_the_documented_names():
    assert {"perfect", "kalman"} <= set(TARGET_ESTIMATORS)
    assert {"perfect", "beacon"} <= set(LOCALIZERS)


def _run_estimator(name, seed):
    est = make_target_estimator(name)
    out = []
    rng = np.random.default_rng(seed)
    for i in range(8):
        t = 0.25 * i
        est.observe_from(_robots(t))
        out.append(est.estimate(t, _targets(t), rng))
    return est, np.array(out)


@pytest.mark.parametrize("name", sorted(TARGET_ESTIMATORS))
def test_target_estimator_conformance(name):
    est, out = _run_estimator(name, 3)
    assert isinstance(est, TargetEstimatorBase) and est.name == name
    assert out.shape == (8, 2, 3) and np.all(np.isfinite(out))
    assert np.all(np.abs(out[..., 2]) <= math.pi + 1e-12)
    np.testing.assert_array_equal(out, _run_estimator(name, 3)[1])  # same seed, same output
    est.reset()
    est.observe_from(_robots(0.0))
    assert est.estimate(0.0, _targets(0.0)[:1], np.random.default_rng(0)).shape == (1, 3)


def _run_localizer(name, seed):
    loc = make_localizer(name, **LOCALIZER_ARGS.get(name, {}))
    rng = np.random.default_rng(seed)
    return loc, np.array([loc.update(0.2 * i, _robots(0.2 * i), rng) for i in range(10)])


@pytest.mark.parametrize("name", sorted(LOCALIZERS))
def test_localizer_conformance(name):
    loc, out = _run_localizer(name, 5)
    assert isinstance(loc, LocalizerBase) and loc.name == name
    truth = np.array([_robots(0.2 * i) for i in range(10)])
    assert out.shape == (10, 2, 3)
    assert np.abs(out[..., :2] - truth[..., :2]).max() < 0.1
    np.testing.assert_array_equal(out, _run_localizer(name, 5)[1])
    loc.reset()
    assert loc.update(0.0, _robots(0.0)[:1], np.random.default_rng(0)).shape == (1, 3)


def test_a_name_cannot_be_registered_twice():
    from frontview.perception.base import register_target_estimator
    from frontview.perception.estimator import PerfectTargets

    with pytest.raises(ValueError,
                       match="a target estimator named 'perfect' is already registered"):
        register_target_estimator("perfect")(type("Other", (PerfectTargets,), {}))
    assert register_target_estimator("perfect")(PerfectTargets) is PerfectTargets


def test_unknown_names_get_a_suggestion():
    with pytest.raises(ValueError,
                       match=r"unknown target estimator 'kalmann'.*did you mean 'kalman'"):
        make_target_estimator("kalmann")
    with pytest.raises(ValueError, match=r"unknown localizer 'becon'.*did you mean 'beacon'"):
        make_localizer("becon")


# --- the measurement stages (issue 12): sensors, trackers, localizers from readings -------


def test_every_sensor_declares_its_role_and_measurement_type():
    from frontview.sensors import SENSORS, CameraScan, PoseReadings

    assert {"camera", "beacon", "perfect"} <= set(SENSORS)
    for name in SENSORS:
        cls = SENSORS[name]
        assert cls.role in ("targets", "poses")
        assert cls.produces is (CameraScan if cls.role == "targets" else PoseReadings)


@pytest.mark.parametrize("name", sorted(TRACKERS))
def test_tracker_conformance(name):
    from frontview.perception import TrackerBase, make_tracker
    from frontview.sensors import CameraSensor, Viewpoints, camera_scan

    sensor = CameraSensor(detection_prob=1.0)

    def run():
        trk, rng = make_tracker(name), np.random.default_rng(2)
        out = []
        for i in range(8):
            t = 0.25 * i
            cams = _robots(t)
            scan = camera_scan(t, cams, _targets(t), sensor, rng)
            views = Viewpoints(cams, np.zeros((2, 3, 3)), np.ones(2, dtype=bool))
            out.append(trk.update(scan, views))
        return trk, out

    trk, out = run()
    assert isinstance(trk, TrackerBase) and trk.name == name and name in TRACKERS
    last = out[-1].confirmed_tracks()
    assert len(last) == 2 and np.all(np.isfinite(last.poses()))
    assert np.all(np.diff(last.ids) > 0)  # identities ascending, never reused
    again = run()[1][-1].confirmed_tracks()
    np.testing.assert_array_equal(last.mean, again.mean)  # same seed, same tracks
    trk.reset()
    assert len(trk.tracks()) == 0


@pytest.mark.parametrize("name", sorted(LOCALIZERS))
def test_localizers_fed_by_their_default_sensor_match_update(name):
    loc = make_localizer(name, **LOCALIZER_ARGS.get(name, {}))
    sensor = loc.default_sensor()
    rng_a, rng_b = np.random.default_rng(5), np.random.default_rng(5)
    fed = [loc.localize(sensor.measure(0.2 * i, _robots(0.2 * i), rng_a)) for i in range(10)]
    other = make_localizer(name, **LOCALIZER_ARGS.get(name, {}))
    direct = [other.update(0.2 * i, _robots(0.2 * i), rng_b) for i in range(10)]
    np.testing.assert_array_equal(np.array(fed), np.array(direct))
    assert loc.covariance.shape == (2, 3, 3)
