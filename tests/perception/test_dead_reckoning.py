"""Dead reckoning with slip: exact arcs, the odometer model and the covariance."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.errors import InputShapeError
from frontview.perception.dead_reckoning import (
    DeadReckoning,
    OdometryModel,
    body_increments,
    integrate,
    wrap_angle,
)

EXACT = OdometryModel(slip_bias=0.0, slip_sigma=0.0, drift_sigma=0.0, turn_sigma=0.0)


def test_quarter_circle_by_hand():
    # a quarter circle of radius 1 from (0, 0) heading +x ends at (1, 1) heading +y
    ds, dth = body_increments([[0.0, 0.0, 0.0]], [[1.0, 1.0, math.pi / 2]])
    assert ds[0] == pytest.approx(math.pi / 2)
    assert dth[0] == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(integrate([[0.0, 0.0, 0.0]], ds, dth), [[1.0, 1.0, math.pi / 2]],
                               atol=1e-12)


def test_reversing_gives_negative_travel():
    ds, dth = body_increments([[0.0, 0.0, 0.0]], [[-0.5, 0.0, 0.0]])
    assert ds[0] == pytest.approx(-0.5) and dth[0] == 0.0


@given(
    x=st.floats(-5, 5), y=st.floats(-5, 5), th=st.floats(-3.1, 3.1),
    ds=st.floats(-1.0, 1.0), dth=st.floats(-3.0, 3.0),
)
def test_integrate_and_increments_are_inverse(x, y, th, ds, dth):
    pose = np.array([[x, y, th]])
    after = integrate(pose, [ds], [dth])
    back_ds, back_dth = body_increments(pose, after)
    assert back_ds[0] == pytest.approx(ds, abs=1e-9)
    assert back_dth[0] == pytest.approx(dth, abs=1e-9)


def test_noise_free_odometer_reproduces_the_path():
    rng = np.random.default_rng(0)
    poses = [np.array([[0.0, 0.0, 0.3]])]
    for _ in range(50):
        poses.append(integrate(poses[-1], [0.05], [rng.normal(0, 0.2)]))
    dr = DeadReckoning(poses[0], EXACT)
    for a, b in itertools.pairwise(poses):
        ds, dth = EXACT.sample(*body_increments(a, b), rng)
        dr.step(ds, dth)
    np.testing.assert_allclose(dr.poses, poses[-1], atol=1e-10)


def test_slip_bias_and_phantom_travel():
    model = OdometryModel(slip_bias=0.1, slip_sigma=0.0, drift_sigma=0.0, turn_sigma=0.0)
    ds, dth = model.sample([1.0, 0.0], [0.2, 0.0], np.random.default_rng(0), phantom=[0.0, 0.3])
    # 1 m measured as 1.1 m; a still robot with 0.3 m phantom travel reads 0.3 m
    np.testing.assert_allclose(ds, [1.1, 0.3])
    np.testing.assert_allclose(dth, [0.2, 0.0])


def test_phantom_does_not_change_the_other_draws():
    model = OdometryModel()
    a = model.sample([0.1, 0.2], [0.0, 0.1], np.random.default_rng(4))
    b = model.sample([0.1, 0.2], [0.0, 0.1], np.random.default_rng(4), phantom=[0.05, 0.0])
    np.testing.assert_allclose(b[0] - a[0], [0.05, 0.0], atol=1e-15)
    np.testing.assert_array_equal(a[1], b[1])


def test_covariance_of_two_straight_metres_by_hand():
    model = OdometryModel(slip_sigma=0.03, drift_sigma=0.02, turn_sigma=0.0)
    dr = DeadReckoning([[0.0, 0.0, 0.0]], model)
    dr.step([1.0], [0.0])
    # step 1: var_x = 0.03^2 = 9e-4; heading var 0.02^2 = 4e-4, of which half the
    # arc acts on y: var_y = (0.5)^2 4e-4 = 1e-4, cov(y, theta) = 0.5 * 4e-4 = 2e-4
    np.testing.assert_allclose(dr.covariance[0], [[9e-4, 0, 0], [0, 1e-4, 2e-4], [0, 2e-4, 4e-4]],
                               atol=1e-15)
    dr.step([1.0], [0.0])
    # step 2: var_y = 1e-4 + 2 * 2e-4 + 4e-4 (lever arm 1) + 1e-4 (new) = 1e-3
    np.testing.assert_allclose(dr.covariance[0, 0, 0], 1.8e-3, atol=1e-15)
    np.testing.assert_allclose(dr.covariance[0, 1, 1], 1.0e-3, atol=1e-15)
    np.testing.assert_allclose(dr.position_sigma[0], np.sqrt([1.8e-3, 1.0e-3]))


def test_propagated_covariance_matches_monte_carlo():
    model = OdometryModel(slip_bias=0.0, slip_sigma=0.05, drift_sigma=0.05, turn_sigma=0.05)
    n, steps = 4000, 20
    rng = np.random.default_rng(2)
    start = np.zeros((n, 3))
    dr = DeadReckoning(start, model)
    truth = start.copy()
    for _ in range(steps):
        ds, dth = np.full(n, 0.1), np.full(n, 0.1)
        nxt = integrate(truth, ds, dth)
        dr.step(*model.sample(ds, dth, rng))
        truth = nxt
    err = dr.poses - truth
    err[:, 2] = wrap_angle(err[:, 2])
    sample = np.cov(err.T)
    # first-order propagation of a gentle arc: within 10 % of the sampled spread
    np.testing.assert_allclose(np.diag(sample), np.diag(dr.covariance[0]), rtol=0.1)


def test_correct_replaces_positions_and_drops_cross_terms():
    dr = DeadReckoning([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], OdometryModel())
    dr.step([1.0, 1.0], [0.0, 0.0])
    heading_var = dr.covariance[:, 2, 2].copy()
    dr.correct([[5.0, 5.0], [9.0, 9.0]], np.stack([1e-4 * np.eye(2)] * 2), [True, False])
    np.testing.assert_allclose(dr.poses[0, :2], [5.0, 5.0])
    np.testing.assert_allclose(dr.poses[1, :2], [2.0, 1.0])
    np.testing.assert_allclose(dr.covariance[0, :2, :2], 1e-4 * np.eye(2))
    assert np.all(dr.covariance[0, :2, 2] == 0.0)
    assert dr.covariance[1, 1, 2] != 0.0
    np.testing.assert_allclose(dr.covariance[:, 2, 2], heading_var)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"slip_sigma": -0.1}, r"OdometryModel.slip_sigma must be >= 0, got -0.1"),
        ({"drift_sigma": float("nan")}, r"OdometryModel.drift_sigma must be >= 0"),
        ({"turn_sigma": -1.0}, r"OdometryModel.turn_sigma must be >= 0, got -1.0"),
        ({"slip_bias": -1.5}, r"OdometryModel.slip_bias must be > -1, got -1.5"),
        ({"slip_bias": float("nan")}, r"OdometryModel.slip_bias must be finite, got nan"),
    ],
)
def test_odometry_model_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        OdometryModel(**kwargs)


def test_dead_reckoning_validation():
    with pytest.raises(ValueError, match="position_sigma and heading_sigma must be finite, >= 0"):
        DeadReckoning([[0.0, 0.0, 0.0]], OdometryModel(), position_sigma=-1.0)
    with pytest.raises(InputShapeError, match=r"poses must have shape \(N, >=3\)"):
        DeadReckoning([[0.0, 0.0]], OdometryModel())
    with pytest.raises(InputShapeError, match="before and after must have the same rows"):
        body_increments([[0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
