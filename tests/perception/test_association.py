"""Global nearest-neighbour association: optimality, gating, crossing targets."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.errors import InputShapeError
from frontview.perception.association import associate, default_gate, mahalanobis2
from frontview.perception.estimator import TargetEstimator, TrackerParams
from frontview.perception.sensor import TargetSensor


def test_mahalanobis_by_hand():
    # S = diag(1, 4) + 0 * I: d = (3, 4) -> 9 / 1 + 16 / 4 = 13
    d2 = mahalanobis2([[0.0, 0.0]], [np.diag([1.0, 4.0])], [[3.0, 4.0], [0.0, 0.0]], [0.0, 1.0])
    np.testing.assert_allclose(d2, [[13.0], [0.0]])


def _brute_force_cost(d2, sensor, gate):
    """Least total cost over every per-sensor one-to-one partial assignment."""
    total = 0.0
    for s in np.unique(sensor):
        rows = np.flatnonzero(sensor == s)
        k = d2.shape[1]
        best = math.inf
        # each detection picks a track or -1; tracks used at most once per sensor
        for choice in itertools.product(range(-1, k), repeat=len(rows)):
            used = [c for c in choice if c >= 0]
            if len(used) != len(set(used)):
                continue
            cost = 0.0
            for r, c in zip(rows, choice, strict=True):
                if c < 0:
                    cost += gate
                elif d2[r, c] <= gate:
                    cost += d2[r, c]
                else:
                    cost = math.inf
            best = min(best, cost)
        total += best
    return total


@given(seed=st.integers(0, 100_000), n=st.integers(0, 7), k=st.integers(1, 3),
       n_sensors=st.integers(1, 3))
def test_matches_brute_force_optimum(seed, n, k, n_sensors):
    rng = np.random.default_rng(seed)
    pred = rng.uniform(0, 2, (k, 2))
    cov = np.stack([np.diag(rng.uniform(0.01, 0.1, 2)) for _ in range(k)])
    det = rng.uniform(0, 2, (n, 2))
    var = rng.uniform(0.001, 0.02, n)
    sensor = rng.integers(0, n_sensors, n)
    gate = 9.0
    out = associate(pred, cov, det, var, sensor, gate=gate)
    d2 = mahalanobis2(pred, cov, det, var)
    ours = sum(d2[i, t] if t >= 0 else gate for i, t in enumerate(out.track))
    assert ours == pytest.approx(_brute_force_cost(d2, sensor, gate), abs=1e-9)
    # one-to-one within each sensor, and nothing beyond the gate
    for s in np.unique(sensor):
        tracks = out.track[(sensor == s) & (out.track >= 0)]
        assert len(tracks) == len(set(tracks.tolist()))
    hit = out.track >= 0
    assert np.all(out.distance2[hit] <= gate) and np.all(np.isnan(out.distance2[~hit]))


def test_two_sensors_may_share_a_track():
    pred = [[0.0, 0.0], [3.0, 0.0]]
    cov = np.stack([0.01 * np.eye(2)] * 2)
    out = associate(pred, cov, [[0.05, 0.0], [-0.02, 0.03]], [0.01, 0.01], [0, 1])
    assert out.track.tolist() == [0, 0]


def test_outliers_beyond_the_gate_stay_unassigned():
    out = associate([[0.0, 0.0]], [0.01 * np.eye(2)], [[2.0, 2.0], [0.01, 0.0]], [0.01, 0.01],
                    [0, 0])
    assert out.track.tolist() == [-1, 0] and out.n_gated == 1


def test_empty_inputs():
    out = associate(np.empty((0, 2)), np.empty((0, 2, 2)), [[1.0, 1.0]], [0.1], [0])
    assert out.track.tolist() == [-1]
    out = associate([[0.0, 0.0]], [np.eye(2)], np.empty((0, 2)), np.empty(0),
                    np.empty(0, dtype=int))
    assert out.track.size == 0


def test_default_gate_is_the_chi_square_quantile():
    # 2 degrees of freedom: P(chi2 <= g) = 1 - exp(-g / 2) -> g = -2 ln(1 - p)
    assert default_gate(0.99) == pytest.approx(-2 * math.log(0.01))
    with pytest.raises(ValueError, match=r"probability must be in \(0, 1\)"):
        default_gate(1.0)


def test_association_validation():
    with pytest.raises(ValueError, match="gate must be > 0"):
        associate([[0.0, 0.0]], [np.eye(2)], [[0.0, 0.0]], [0.1], [0], gate=0.0)
    with pytest.raises(InputShapeError, match=r"sensor must be an int array of shape \(1,\)"):
        associate([[0.0, 0.0]], [np.eye(2)], [[0.0, 0.0]], [0.1], [0.5])
    with pytest.raises(InputShapeError, match=r"innovation_cov must have shape \(1, 2, 2\)"):
        associate([[0.0, 0.0]], np.eye(2), [[0.0, 0.0]], [0.1], [0])


def _crossing_run(seed, *, accel_sigma=0.5):
    """Two targets on an X, meeting at the origin at t = 6 s, watched by two robots."""
    sensor = TargetSensor(position_sigma=0.05, range_sigma_slope=0.0, detection_prob=0.9,
                          max_range=None, facing_prob=0.0)
    est = TargetEstimator(sensor, TrackerParams(accel_sigma=accel_sigma),
                          observers=[[0.0, -3.0, math.pi / 2], [0.0, 3.0, -math.pi / 2]])
    rng = np.random.default_rng(seed)
    kept = []
    for i in range(60):
        t = 0.2 * i
        s = -3.0 + 0.5 * t
        truth = np.array([[s, s, math.pi / 4], [s, -s, -math.pi / 4]])
        out = est.estimate(t, truth, rng)
        d = np.hypot(out[:, None, 0] - truth[None, :, 0], out[:, None, 1] - truth[None, :, 1])
        if abs(s) > 0.1:  # at the crossing itself the two are one point
            kept.append(d[0, 0] < d[0, 1] and d[1, 1] < d[1, 0])
    return kept


@pytest.mark.parametrize("seed", range(5))
def test_crossing_targets_keep_their_identities(seed):
    # the constant-velocity prediction carries each track through the meeting point
    assert all(_crossing_run(seed))
