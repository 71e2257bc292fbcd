"""Ultrasonic time-of-flight ranging and the team leader's ping schedule."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.errors import InputShapeError
from frontview.perception.ranging import (
    PingSchedule,
    RangingModel,
    measure_ranges,
    ping_schedule,
    speed_of_sound,
)


def test_speed_of_sound_hand_values():
    # 331.3 * sqrt(1 + 20 / 273.15) = 331.3 * 1.0359632 = 343.2146 (the Appendix's 343 m/s)
    assert speed_of_sound(20.0) == pytest.approx(343.2146, abs=1e-4)
    assert speed_of_sound(0.0) == pytest.approx(331.3)
    # 331.3 * sqrt(1 - 40 / 273.15) = 331.3 * 0.9238833 = 306.0825
    assert speed_of_sound(-40.0) == pytest.approx(306.0825, abs=1e-4)
    out = speed_of_sound(np.array([0.0, 20.0]))
    assert isinstance(out, np.ndarray) and out.shape == (2,)


def test_speed_of_sound_rejects_impossible_temperatures():
    with pytest.raises(ValueError, match=r"above -273\.15"):
        speed_of_sound(-300.0)
    with pytest.raises(ValueError, match="finite"):
        speed_of_sound(float("nan"))


def test_model_sigmas_by_hand():
    model = RangingModel(tof_sigma=1e-4, n_pings=4)
    # one ping: 1e-4 s * 343.2146 m/s = 0.0343215 m; the mean of 4: half of that
    assert model.ping_sigma == pytest.approx(0.0343215, abs=1e-7)
    assert model.sigma == pytest.approx(0.0171607, abs=1e-7)
    # listening window: 5 m / 343.2146 m/s + 5 ms = 0.0195682 s
    assert model.listen_time == pytest.approx(0.0195682, abs=1e-7)


def test_mean_range_recovers_distance_with_tiny_jitter():
    model = RangingModel(tof_sigma=1e-12)
    out = measure_ranges([[0.0, 0.0], [1.0, 1.0]], [[3.0, 4.0], [1.0, 1.0]], model,
                         np.random.default_rng(0))
    assert out.mean[0, 0] == pytest.approx(5.0, abs=1e-8)
    assert out.mean[1, 0] == pytest.approx(math.hypot(2.0, 3.0), abs=1e-8)
    # the listener at the beacon's own position hears nothing from itself
    assert not out.valid[1, 1] and np.isnan(out.mean[1, 1])


def test_wrong_temperature_scales_ranges():
    # ToF at 30 C converted with the 20 C speed: r * c(20) / c(30)
    model = RangingModel(temperature=30.0, assumed_temperature=20.0, tof_sigma=1e-12)
    out = measure_ranges([[0.0, 0.0]], [[4.0, 0.0]], model, np.random.default_rng(0))
    c20 = 331.3 * math.sqrt(1 + 20 / 273.15)
    c30 = 331.3 * math.sqrt(1 + 30 / 273.15)
    assert out.mean[0, 0] == pytest.approx(4.0 * c20 / c30, abs=1e-9)
    assert out.mean[0, 0] < 4.0  # warmer air is faster: the robot under-reads


def test_averaging_divides_the_spread_by_sqrt_n():
    model = RangingModel(n_pings=9)
    out = measure_ranges(np.zeros((4000, 2)), [[2.0, 0.0]], model, np.random.default_rng(1))
    spread = float(np.std(out.mean[:, 0] - 2.0))
    assert spread == pytest.approx(model.ping_sigma / 3.0, rel=0.06)
    # the burst standard deviation estimates the per-ping spread
    assert float(np.mean(out.std)) == pytest.approx(model.ping_sigma, rel=0.06)


def test_multipath_excess_shares_the_noise_and_can_silence_a_burst():
    model = RangingModel(max_range=3.0)
    lis, bcn = [[0.0, 0.0]], [[1.0, 0.0], [2.5, 0.0]]
    excess = np.array([[0.3, 0.8]])
    clean = measure_ranges(lis, bcn, model, np.random.default_rng(7))
    faulty = measure_ranges(lis, bcn, model, np.random.default_rng(7), excess=excess)
    assert faulty.mean[0, 0] - clean.mean[0, 0] == pytest.approx(0.3, abs=1e-12)
    # 2.5 m + 0.8 m is beyond the 3 m window: nothing is heard
    assert clean.valid[0, 1] and not faulty.valid[0, 1]
    np.testing.assert_array_equal(faulty.excess, excess)


def test_same_seed_same_ranges():
    args = ([[0.2, 0.3], [1.0, 2.0]], [[0.0, 0.0], [3.0, 1.0]], RangingModel())
    a = measure_ranges(*args, np.random.default_rng(3))
    b = measure_ranges(*args, np.random.default_rng(3))
    np.testing.assert_array_equal(a.mean, b.mean)
    np.testing.assert_array_equal(a.std, b.std)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_pings": 0}, r"RangingModel.n_pings must be an int >= 1, got 0"),
        ({"n_pings": 2.5}, r"RangingModel.n_pings must be an int >= 1, got 2.5"),
        ({"tof_sigma": 0.0}, r"RangingModel.tof_sigma must be > 0, got 0.0"),
        ({"max_range": -1.0}, r"RangingModel.max_range must be > 0, got -1.0"),
        ({"temperature": -280.0}, r"RangingModel.temperature must be above -273.15 C"),
        ({"assumed_temperature": float("inf")}, r"RangingModel.assumed_temperature must be"),
        ({"guard_time": -0.1}, r"RangingModel.guard_time must be >= 0, got -0.1"),
    ],
)
def test_ranging_model_validation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RangingModel(**kwargs)


def test_measure_ranges_validation():
    rng = np.random.default_rng(0)
    with pytest.raises(InputShapeError, match=r"excess must have shape \(1, 2\)"):
        measure_ranges([[0.0, 0.0]], [[1.0, 0.0], [2.0, 0.0]], RangingModel(), rng,
                       excess=[0.1, 0.2])
    with pytest.raises(ValueError, match="excess must be finite and >= 0"):
        measure_ranges([[0.0, 0.0]], [[1.0, 0.0]], RangingModel(), rng, excess=[[-0.1]])
    with pytest.raises(InputShapeError, match="listeners must have shape"):
        measure_ranges([0.0, 0.0], [[1.0, 0.0]], RangingModel(), rng)


def test_leader_schedule_by_hand():
    model = RangingModel(n_pings=2)
    sched = ping_schedule(3, model)
    assert sched.beacon.tolist() == [0, 0, 1, 1, 2, 2]
    np.testing.assert_allclose(sched.start, np.arange(6) * model.listen_time)
    assert sched.cycle == pytest.approx(6 * model.listen_time)
    np.testing.assert_allclose(sched.burst_end(4)[:3], np.array([2, 4, 6]) * model.listen_time)
    assert np.isnan(sched.burst_end(4)[3])


@given(
    n_beacons=st.integers(1, 8),
    n_pings=st.integers(1, 6),
    max_range=st.floats(0.5, 10.0),
    guard=st.floats(0.0, 0.02),
)
def test_leader_schedule_never_overlaps(n_beacons, n_pings, max_range, guard):
    model = RangingModel(n_pings=n_pings, max_range=max_range, guard_time=guard)
    sched = ping_schedule(n_beacons, model)
    # every ping's listening window closes before the next ping starts
    ends = sched.start + sched.listen
    assert np.all(ends[:-1] <= sched.start[1:] + 1e-12)
    assert np.bincount(sched.beacon).tolist() == [n_pings] * n_beacons


def test_overlapping_schedule_is_rejected():
    with pytest.raises(ValueError, match=r"ping 1 \(beacon 1\) starts 0.01 s after ping 0"):
        PingSchedule(beacon=[0, 1], start=[0.0, 0.01], listen=0.02, cycle=0.05)
    with pytest.raises(ValueError, match="must cover the last listening window"):
        PingSchedule(beacon=[0, 1], start=[0.0, 0.03], listen=0.02, cycle=0.04)
    with pytest.raises(InputShapeError, match="equal-length 1-d arrays"):
        PingSchedule(beacon=[0, 1], start=[0.0], listen=0.02, cycle=0.1)
    with pytest.raises(ValueError, match=r"PingSchedule.listen must be > 0, got 0.0"):
        PingSchedule(beacon=[0], start=[0.0], listen=0.0, cycle=0.1)
    with pytest.raises(ValueError, match="n_beacons must be an int >= 1"):
        ping_schedule(0, RangingModel())
