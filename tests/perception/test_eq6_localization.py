"""Eq. (6): the maximum-likelihood fix against an independent brute-force maximum."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import minimize
from scipy.stats import norm

from frontview.errors import InputShapeError
from frontview.perception.localization import eq6_cost, maximum_likelihood_position


def _log_normal(x, sigma):
    return -0.5 * (x / sigma) ** 2 - np.log(sigma * math.sqrt(2.0 * math.pi))


def _log_likelihood(p, guess, sigma, beacons, ranges, sigma_b):
    """log of eq. (6), written from the paper: a product of normal densities."""
    p = np.asarray(p, dtype=float)
    r = np.hypot(p[..., None, 0] - beacons[:, 0], p[..., None, 1] - beacons[:, 1])
    return (
        _log_normal(p[..., 0] - guess[0], sigma[0])
        + _log_normal(p[..., 1] - guess[1], sigma[1])
        + _log_normal(r - ranges, sigma_b).sum(axis=-1)
    )


def _brute_force_maximum(guess, sigma, beacons, ranges, sigma_b):
    """A dense grid over the whole plausible box, then Nelder-Mead from its best cell.

    Nelder-Mead uses no derivatives and knows nothing of the least-squares form,
    so it is independent of the library's Levenberg-Marquardt.
    """
    args = (guess, sigma, beacons, ranges, sigma_b)
    lo = np.minimum(beacons.min(axis=0), guess) - ranges.max() - 1.0
    hi = np.maximum(beacons.max(axis=0), guess) + ranges.max() + 1.0
    xs, ys = np.linspace(lo[0], hi[0], 801), np.linspace(lo[1], hi[1], 801)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    start = grid.reshape(-1, 2)[np.argmax(_log_likelihood(grid, *args))]
    res = minimize(
        lambda q: -_log_likelihood(q, *args), start, method="Nelder-Mead",
        options={"xatol": 1e-11, "fatol": 1e-14, "maxiter": 20000, "maxfev": 40000},
    )
    return res.x


def test_log_likelihood_helper_is_the_normal_density():
    args = (np.array([0.1, -0.2]), np.array([0.3, 0.4]), np.array([[1.0, 1.0]]),
            np.array([1.5]), 0.05)
    p = np.array([0.2, 0.1])
    r = math.hypot(0.8, 0.9)
    expected = (norm.logpdf(0.1, scale=0.3) + norm.logpdf(0.3, scale=0.4)
                + norm.logpdf(r - 1.5, scale=0.05))
    assert _log_likelihood(p, *args) == pytest.approx(expected, rel=1e-12)


def _case(seed, n_beacons, prior_sigma):
    rng = np.random.default_rng(seed)
    beacons = rng.uniform(-3.0, 3.0, (n_beacons, 2))
    true = rng.uniform(-2.0, 2.0, 2)
    sigma = np.full(2, prior_sigma) * rng.uniform(0.5, 1.5, 2)
    guess = true + rng.normal(0.0, sigma)
    sigma_b = rng.uniform(0.01, 0.08)
    ranges = np.hypot(*(true - beacons).T) + rng.normal(0.0, sigma_b, n_beacons)
    return guess, sigma, beacons, np.abs(ranges), sigma_b


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("n_beacons", [1, 2, 3, 5])
def test_multistart_matches_brute_force_maximum(seed, n_beacons):
    # a weak prior (0.5 m) lets the mirror image across two beacons compete: the
    # default multistart must still find the global maximum
    guess, sigma, beacons, ranges, sigma_b = _case(100 * n_beacons + seed, n_beacons, 0.5)
    ref = _brute_force_maximum(guess, sigma, beacons, ranges, sigma_b)
    fix = maximum_likelihood_position(guess, sigma, beacons, ranges, sigma_b)
    assert np.hypot(*(fix.position - ref)) < 1e-6
    assert bool(fix.converged)


@pytest.mark.parametrize("seed", range(6))
def test_dead_reckoning_start_matches_brute_force_with_a_good_prior(seed):
    # the Appendix's procedure: climb from the dead-reckoning guess (5 cm prior)
    guess, sigma, beacons, ranges, sigma_b = _case(seed, 3, 0.05)
    ref = _brute_force_maximum(guess, sigma, beacons, ranges, sigma_b)
    fix = maximum_likelihood_position(
        guess, sigma, beacons, ranges, sigma_b, start="dead-reckoning"
    )
    assert np.hypot(*(fix.position - ref)) < 1e-6


def test_cost_is_minus_twice_the_log_likelihood_up_to_a_constant():
    guess, sigma, beacons, ranges, sigma_b = _case(3, 4, 0.2)
    pts = np.random.default_rng(0).uniform(-2, 2, (5, 2))
    cost = eq6_cost(pts, guess, sigma, beacons, ranges, sigma_b)
    loglik = _log_likelihood(pts, guess, sigma, beacons, ranges, sigma_b)
    np.testing.assert_allclose(np.diff(cost), -2.0 * np.diff(loglik), rtol=1e-10, atol=1e-9)


def test_exact_data_recovers_the_truth():
    beacons = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    true = np.array([1.2, 0.7])
    ranges = np.hypot(*(true - beacons).T)
    fix = maximum_likelihood_position(true, [0.1, 0.1], beacons, ranges, 0.01)
    np.testing.assert_allclose(fix.position, true, atol=1e-12)
    assert fix.cost == pytest.approx(0.0, abs=1e-18)
    assert int(fix.dof) == 3 and fix.p_value == pytest.approx(1.0)
    np.testing.assert_allclose(fix.range_residuals, 0.0, atol=1e-9)


def test_covariance_is_the_inverse_gauss_newton_hessian():
    # at zero residual the Hessian of J is 2 J^T J, so cov = 2 inv(Hessian of J)
    beacons = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 2.0]])
    true = np.array([1.0, 1.0])
    guess, sigma, sb = true, np.array([0.05, 0.08]), 0.02
    ranges = np.hypot(*(true - beacons).T)
    fix = maximum_likelihood_position(guess, sigma, beacons, ranges, sb)
    h = 1e-4
    def cost(q):
        return float(eq6_cost(np.asarray(q)[None], guess, sigma, beacons, ranges, sb)[0])
    hess = np.empty((2, 2))
    for i in range(2):
        for j in range(2):
            ei, ej = np.eye(2)[i] * h, np.eye(2)[j] * h
            hess[i, j] = (cost(true + ei + ej) - cost(true + ei - ej) - cost(true - ei + ej)
                          + cost(true - ei - ej)) / (4 * h * h)
    np.testing.assert_allclose(fix.covariance, 2.0 * np.linalg.inv(hess), rtol=1e-5)


def test_two_beacons_without_prior_take_the_mirror_nearer_the_guess():
    beacons = np.array([[0.0, 0.0], [2.0, 0.0]])
    ranges = np.array([math.sqrt(2.0), math.sqrt(2.0)])  # (1, +-1) both fit exactly
    up = maximum_likelihood_position([0.8, 0.6], [1.0, 1.0], beacons, ranges, 0.01,
                                     use_prior=False)
    down = maximum_likelihood_position([0.9, -0.4], [1.0, 1.0], beacons, ranges, 0.01,
                                       use_prior=False)
    np.testing.assert_allclose(up.position, [1.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(down.position, [1.0, -1.0], atol=1e-9)
    assert int(up.dof) == 0 and bool(up.determined)


def test_one_range_without_prior_is_not_determined():
    fix = maximum_likelihood_position([0.0, 0.0], [1.0, 1.0], [[2.0, 0.0]], [1.0], 0.01,
                                      use_prior=False)
    assert not bool(fix.determined)
    assert np.all(np.isnan(fix.covariance)) and np.isnan(fix.p_value)


def test_missing_ranges_are_ignored():
    beacons = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    true = np.array([1.0, 2.0])
    ranges = np.hypot(*(true - beacons).T)
    with_nan = ranges.copy()
    with_nan[1] = np.nan
    a = maximum_likelihood_position([1.1, 2.0], [0.05, 0.05], beacons, with_nan, 0.01)
    b = maximum_likelihood_position([1.1, 2.0], [0.05, 0.05], beacons, ranges, 0.01,
                                    valid=[True, False, True])
    np.testing.assert_allclose(a.position, b.position, atol=1e-12)
    assert int(a.dof) == 2 and np.isnan(a.range_residuals[1])


def test_batches_and_per_problem_beacons():
    rng = np.random.default_rng(5)
    beacons = rng.uniform(0, 4, (2, 3, 4, 2))
    true = rng.uniform(1, 3, (2, 3, 2))
    ranges = np.hypot(true[..., None, 0] - beacons[..., 0], true[..., None, 1] - beacons[..., 1])
    fix = maximum_likelihood_position(true + 0.01, [0.05, 0.05], beacons, ranges, 0.005)
    assert fix.position.shape == (2, 3, 2) and fix.covariance.shape == (2, 3, 2, 2)
    np.testing.assert_allclose(fix.position, true, atol=2e-3)
    single = maximum_likelihood_position(true[1, 2] + 0.01, [0.05, 0.05], beacons[1, 2],
                                         ranges[1, 2], 0.005)
    np.testing.assert_allclose(single.position, fix.position[1, 2], atol=1e-10)


def test_rank_one_prior_information_leaves_one_direction_free():
    # information only across x: the fix slides along x to where the ranges agree
    beacons = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    true = np.array([1.0, 1.0])
    ranges = np.hypot(*(true - beacons).T)
    lam = np.array([[0.0, 0.0], [0.0, 1e4]])
    fix = maximum_likelihood_position([1.3, 1.0], None, beacons, ranges, 0.01,
                                      prior_information=lam)
    np.testing.assert_allclose(fix.position, true, atol=1e-9)
    assert int(fix.dof) == 2  # three ranges + one prior residual - two unknowns


@given(
    angle=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
    seed=st.integers(0, 1000),
)
def test_fix_moves_with_a_rigid_motion_of_the_scene(angle, shift, seed):
    guess, _, beacons, ranges, sigma_b = _case(seed, 4, 0.1)
    sigma = np.array([0.1, 0.1])  # isotropic: the prior turns with the scene
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    a = maximum_likelihood_position(guess, sigma, beacons, ranges, sigma_b)
    b = maximum_likelihood_position(guess @ rot.T + shift, sigma, beacons @ rot.T + shift,
                                    ranges, sigma_b)
    np.testing.assert_allclose(b.position, a.position @ rot.T + shift, atol=1e-6)
    assert b.cost == pytest.approx(float(a.cost), rel=1e-6, abs=1e-9)


def test_same_input_same_output():
    args = _case(9, 4, 0.3)
    a = maximum_likelihood_position(*args)
    b = maximum_likelihood_position(*args)
    np.testing.assert_array_equal(a.position, b.position)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"guess": [0.0]}, InputShapeError, r"guess must have shape \(\.\.\., 2\)"),
        ({"guess_sigma": [0.0, 0.1]}, ValueError, "guess_sigma must be > 0"),
        ({"guess_sigma": None}, ValueError, "guess_sigma is required"),
        ({"ranges": [1.0, 2.0, 3.0]}, InputShapeError, r"ranges must have shape \(2,\)"),
        ({"valid": [True]}, InputShapeError, r"valid must have shape \(2,\)"),
        ({"range_sigma": 0.0}, ValueError, "range_sigma must be finite and > 0"),
        ({"beacons": [1.0, 2.0]}, InputShapeError, r"beacons must have shape \(\.\.\., B, 2\)"),
        ({"start": "grid"}, ValueError, "start must be 'multistart' or 'dead-reckoning'"),
        ({"n_refine": 0}, ValueError, "n_refine must be an int >= 1, got 0"),
        ({"max_iter": 0}, ValueError, "max_iter must be an int >= 1, got 0"),
        ({"xtol": -1.0}, ValueError, "xtol must be > 0"),
        ({"prior_information": [[1.0, 0.0], [0.0, -1.0]]}, ValueError,
         "prior_information must be finite, symmetric, positive semi-definite"),
        ({"prior_information": np.ones((3, 2, 2))}, InputShapeError,
         r"prior_information must broadcast to \(2, 2\)"),
    ],
)
def test_validation(kwargs, error, message):
    args = {
        "guess": [0.0, 0.0], "guess_sigma": [0.1, 0.1], "beacons": [[1.0, 0.0], [0.0, 1.0]],
        "ranges": [1.0, 1.0], "range_sigma": 0.01,
    }
    args.update(kwargs)
    with pytest.raises(error, match=message):
        maximum_likelihood_position(
            args.pop("guess"), args.pop("guess_sigma"), args.pop("beacons"), args.pop("ranges"),
            args.pop("range_sigma"), **args,
        )


def test_beacons_must_broadcast_to_the_batch():
    with pytest.raises(InputShapeError, match=r"do not broadcast to the batch \(2,\)"):
        maximum_likelihood_position(np.zeros((2, 2)), [0.1, 0.1], np.zeros((3, 1, 2)),
                                    np.ones((2, 1)), 0.01)


def test_eq6_cost_validation():
    with pytest.raises(InputShapeError, match="positions must have shape"):
        eq6_cost([0.0, 0.0], [0.0, 0.0], [0.1, 0.1], [[1.0, 0.0]], [1.0], 0.01)
