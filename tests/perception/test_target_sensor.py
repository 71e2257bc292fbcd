"""Noisy, unlabelled target detections with dropouts, range and field-of-view limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.errors import InputShapeError
from frontview.perception.sensor import TargetSensor, observe_targets

QUIET = {"position_sigma": 1e-9, "range_sigma_slope": 0.0, "facing_sigma": 1e-9}


def test_range_and_field_of_view_limits():
    sensor = TargetSensor(detection_prob=1.0, max_range=3.0, fov=math.pi / 2, **QUIET)
    robot = [[0.0, 0.0, 0.0]]  # looking along +x, seeing +-45 degrees
    targets = [[2.0, 0.5, 0.0], [2.0, 2.5, 0.0], [3.5, 0.0, 0.0], [-1.0, 0.0, 0.0]]
    det = observe_targets(robot, targets, sensor, np.random.default_rng(0))
    # (2, 2.5) is 51 degrees off axis; (3.5, 0) beyond 3 m; (-1, 0) behind
    assert det.source.tolist() == [0]
    np.testing.assert_allclose(det.position, [[2.0, 0.5]], atol=1e-8)


def test_visibility_mask_blocks_detections():
    sensor = TargetSensor(detection_prob=1.0, **QUIET)
    det = observe_targets([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                          sensor, np.random.default_rng(0), visible=[[True, False], [False, False]])
    assert det.sensor.tolist() == [0] and det.source.tolist() == [0]


def test_noise_grows_with_range_as_specified():
    sensor = TargetSensor(position_sigma=0.02, range_sigma_slope=0.01, detection_prob=1.0,
                          max_range=None)
    m = 4000
    robots = np.column_stack([np.zeros((m, 2)), np.random.default_rng(1).uniform(-3, 3, m)])
    det = observe_targets(robots, [[3.0, 0.0, 0.0]], sensor, np.random.default_rng(2))
    # sigma at 3 m: 0.02 + 0.01 * 3 = 0.05 per axis, whatever the robot's heading
    err = det.position - [3.0, 0.0]
    np.testing.assert_allclose(err.std(axis=0), [0.05, 0.05], rtol=0.05)
    np.testing.assert_allclose(err.mean(axis=0), [0.0, 0.0], atol=0.004)
    np.testing.assert_allclose(det.sigma, 0.05)


def test_dropouts_and_facing_visibility_rates():
    sensor = TargetSensor(detection_prob=0.7, facing_prob=0.4, max_range=None)
    det = observe_targets(np.zeros((5000, 3)), [[1.0, 0.0, 0.3]], sensor,
                          np.random.default_rng(3))
    assert len(det) / 5000 == pytest.approx(0.7, abs=0.02)
    seen = np.isfinite(det.facing)
    assert seen.mean() == pytest.approx(0.4, abs=0.02)
    # facing noise 0.15 rad about the true 0.3 rad
    assert np.std(det.facing[seen]) == pytest.approx(0.15, rel=0.08)
    assert np.mean(det.facing[seen]) == pytest.approx(0.3, abs=0.01)


def test_detections_are_placed_with_the_believed_pose():
    # the robot is at the origin facing +x but believes it is at (1, 0) facing +y:
    # a target 2 m ahead lands 2 m ahead of the believed pose, at (1, 2), facing
    # 0.5 + pi/2 (its relative facing, turned by the believed heading)
    sensor = TargetSensor(detection_prob=1.0, facing_prob=1.0, max_range=None, **QUIET)
    det = observe_targets([[0.0, 0.0, 0.0]], [[2.0, 0.0, 0.5]], sensor,
                          np.random.default_rng(0), believed=[[1.0, 0.0, math.pi / 2]])
    np.testing.assert_allclose(det.position, [[1.0, 2.0]], atol=1e-8)
    np.testing.assert_allclose(det.facing, [0.5 + math.pi / 2], atol=1e-8)


def test_clutter_lies_in_the_sensed_area_and_is_marked():
    sensor = TargetSensor(clutter_rate=3.0, max_range=2.0, detection_prob=1.0)
    robots = np.array([[0.0, 0.0, 0.0], [10.0, 0.0, 1.0]])
    det = observe_targets(np.repeat(robots, 500, axis=0), np.empty((0, 3)), sensor,
                          np.random.default_rng(4))
    assert (det.source == -1).all()
    assert len(det) / 1000 == pytest.approx(3.0, rel=0.05)
    owner = np.repeat(robots, 500, axis=0)[det.sensor]
    assert np.all(np.hypot(*(det.position - owner[:, :2]).T) <= 2.0)
    assert np.all(np.isnan(det.facing))


def test_same_seed_same_detections():
    sensor = TargetSensor(clutter_rate=0.5)
    args = ([[0.0, 0.0, 0.0], [1.0, 2.0, 1.0]], [[1.0, 1.0, 0.0], [2.0, 0.5, 1.0]], sensor)
    a = observe_targets(*args, np.random.default_rng(8))
    b = observe_targets(*args, np.random.default_rng(8))
    np.testing.assert_array_equal(a.position, b.position)
    np.testing.assert_array_equal(a.sensor, b.sensor)
    np.testing.assert_array_equal(a.facing, b.facing)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"position_sigma": 0.0}, r"TargetSensor.position_sigma must be > 0, got 0.0"),
        ({"range_sigma_slope": -0.1}, r"TargetSensor.range_sigma_slope must be >= 0"),
        ({"facing_sigma": -1.0}, r"TargetSensor.facing_sigma must be > 0"),
        ({"detection_prob": 1.5}, r"TargetSensor.detection_prob must be in \(0, 1\], got 1.5"),
        ({"facing_prob": -0.5}, r"TargetSensor.facing_prob must be in \[0, 1\], got -0.5"),
        ({"max_range": 0.0}, r"TargetSensor.max_range must be > 0, got 0.0"),
        ({"fov": 7.0}, r"TargetSensor.fov must be in \(0, 2\*pi\], got 7.0"),
        ({"clutter_rate": -1.0}, r"TargetSensor.clutter_rate must be >= 0"),
        ({"clutter_rate": 1.0, "max_range": None}, r"clutter_rate must be 0 when max_range"),
    ],
)
def test_sensor_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TargetSensor(**kwargs)


def test_observe_validation():
    rng = np.random.default_rng(0)
    with pytest.raises(InputShapeError, match=r"believed must have shape \(1, 3\)"):
        observe_targets([[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]], TargetSensor(), rng,
                        believed=[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    with pytest.raises(InputShapeError, match=r"visible must have shape \(1, 1\)"):
        observe_targets([[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]], TargetSensor(), rng,
                        visible=[True, False])
    with pytest.raises(InputShapeError, match=r"targets must have shape \(N, 3\)"):
        observe_targets([[0.0, 0.0, 0.0]], [[1.0, 0.0]], TargetSensor(), rng)
