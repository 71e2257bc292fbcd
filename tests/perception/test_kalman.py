"""The vectorised constant-velocity Kalman filter and the facing filter."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.perception.dead_reckoning import wrap_angle
from frontview.perception.kalman import (
    cv_predict,
    cv_process_noise,
    cv_transition,
    facing_from_velocity,
    facing_update,
    position_update,
)


def test_one_step_by_hand():
    # x0 = (0, 0, 1, 0), P0 = I, dt = 1, accel_sigma^2 = 3, z = (2, 0), R = 1.
    # Predict, per axis: F P F^T = [[2, 1], [1, 1]], Q = 3 [[1/3, 1/2], [1/2, 1]]
    #   -> P = [[3, 2.5], [2.5, 4]]; x = (1, 0, 1, 0).
    # Update along x: S = 3 + 1 = 4, K = (3/4, 2.5/4) = (0.75, 0.625)
    #   x = 1 + 0.75 * 1 = 1.75, vx = 1 + 0.625 = 1.625
    #   P_xx = 3 - 0.75 * 3 = 0.75, P_xv = 2.5 - 0.75 * 2.5 = 0.625,
    #   P_vv = 4 - 0.625 * 2.5 = 2.4375; along y the innovation is 0, same covariances.
    mean, cov = cv_predict(np.array([[0.0, 0.0, 1.0, 0.0]]), np.eye(4)[None], 1.0, math.sqrt(3))
    np.testing.assert_allclose(mean, [[1.0, 0.0, 1.0, 0.0]])
    np.testing.assert_allclose(cov[0][np.ix_([0, 2], [0, 2])], [[3.0, 2.5], [2.5, 4.0]])
    mean, cov = position_update(mean, cov, [[2.0, 0.0]], 1.0)
    np.testing.assert_allclose(mean, [[1.75, 0.0, 1.625, 0.0]], atol=1e-12)
    block = [[0.75, 0.625], [0.625, 2.4375]]
    np.testing.assert_allclose(cov[0][np.ix_([0, 2], [0, 2])], block, atol=1e-12)
    np.testing.assert_allclose(cov[0][np.ix_([1, 3], [1, 3])], block, atol=1e-12)
    np.testing.assert_allclose(cov[0][0, 1], 0.0, atol=1e-15)


def test_transition_and_process_noise_by_hand():
    f = cv_transition(0.5)
    np.testing.assert_allclose(f @ [1.0, 2.0, 3.0, 4.0], [2.5, 4.0, 3.0, 4.0])
    q = cv_process_noise(2.0, 0.5)
    # 0.25 * [[8/3, 2], [2, 2]] on each axis, nothing across axes
    np.testing.assert_allclose(q[np.ix_([1, 3], [1, 3])], [[2.0 / 3.0, 0.5], [0.5, 0.5]])
    assert q[0, 1] == 0.0 and q[0, 3] == 0.0


def test_masked_tracks_are_left_alone():
    mean = np.array([[0.0, 0.0, 1.0, 0.0], [5.0, 5.0, 0.0, 0.0]])
    cov = np.stack([np.eye(4)] * 2)
    new_mean, new_cov = position_update(mean, cov, [[1.0, 0.0], [np.nan, np.nan]], 0.5,
                                        [True, False])
    np.testing.assert_array_equal(new_mean[1], mean[1])
    np.testing.assert_array_equal(new_cov[1], cov[1])
    assert new_mean[0, 0] == pytest.approx(1.0 / 1.5)  # gain 1 / (1 + 0.5)


def test_fused_update_equals_sequential_updates():
    # two independent position measurements of one track: one update with the
    # inverse-variance mean and variance 1 / (1/r1 + 1/r2) is the same posterior
    mean = np.array([[0.3, -0.2, 0.5, 0.1]])
    a = np.random.default_rng(0).normal(size=(4, 4))
    cov = (a @ a.T + np.eye(4))[None]
    z1, r1, z2, r2 = np.array([[0.5, 0.0]]), 0.04, np.array([[0.2, -0.1]]), 0.09
    m_seq, p_seq = position_update(*position_update(mean, cov, z1, r1), z2, r2)
    w1, w2 = 1 / r1, 1 / r2
    z = (w1 * z1 + w2 * z2) / (w1 + w2)
    m_one, p_one = position_update(mean, cov, z, 1 / (w1 + w2))
    np.testing.assert_allclose(m_one, m_seq, atol=1e-12)
    np.testing.assert_allclose(p_one, p_seq, atol=1e-12)


@given(seed=st.integers(0, 10_000), r=st.floats(1e-4, 10.0), dt=st.floats(0.0, 5.0))
def test_covariances_stay_symmetric_positive_definite(seed, r, dt):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(3, 4, 4))
    cov = a @ np.swapaxes(a, 1, 2) + 1e-3 * np.eye(4)
    mean = rng.normal(size=(3, 4))
    mean, cov = cv_predict(mean, cov, dt, 0.7)
    mean, cov = position_update(mean, cov, rng.normal(size=(3, 2)), r)
    np.testing.assert_allclose(cov, np.swapaxes(cov, 1, 2), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(cov) > 0)


def test_tracks_a_constant_velocity_target():
    rng = np.random.default_rng(1)
    mean, cov = np.zeros((1, 4)), np.diag([1.0, 1.0, 1.0, 1.0])[None]
    for step in range(1, 80):
        mean, cov = cv_predict(mean, cov, 0.1, 0.1)
        truth = np.array([0.3, -0.2]) * 0.1 * step
        mean, cov = position_update(mean, cov, truth[None] + rng.normal(0, 0.05, (1, 2)), 0.0025)
    np.testing.assert_allclose(mean[0, 2:], [0.3, -0.2], atol=0.06)


def test_facing_update_wraps_and_weights():
    # prior 3.0 (var 1), measurement -3.0 (var 1): the short way across +-pi;
    # gain 1/2, innovation wrap(-3 - 3) = 2 pi - 6, new facing 3 + (pi - 3) = pi (= -pi)
    phi, var = facing_update(np.array([3.0, 0.0]), np.array([1.0, 0.5]), [-3.0, np.nan],
                             [1.0, 1.0])
    assert abs(float(wrap_angle(phi[0] - math.pi))) < 1e-12
    assert var[0] == pytest.approx(0.5)
    assert phi[1] == 0.0 and var[1] == 0.5  # NaN: no measurement


def test_facing_from_velocity_by_hand():
    mean = np.array([[0.0, 0.0, 2.0, 0.0], [0.0, 0.0, 0.0, 0.0]])
    cov = np.zeros((2, 4, 4))
    cov[:, 2, 2], cov[:, 3, 3] = 0.04, 0.16
    heading, var = facing_from_velocity(mean, cov)
    # moving along +x at 2 m/s: lateral velocity variance 0.16 / speed^2 4 = 0.04
    assert heading[0] == pytest.approx(0.0) and var[0] == pytest.approx(0.04)
    assert np.isinf(var[1])
