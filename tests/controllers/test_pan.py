"""Pan pointing: aim points, rate limit, the short way round."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.controllers import aim_points, pan_step


def test_aim_points_are_centroids_of_observed_targets():
    targets = np.array([[0.0, 0.0, 1.0], [2.0, 2.0, 0.0], [4.0, 0.0, 0.0], [9.0, 9.0, 0.0]])
    out = aim_points(targets, np.array([2, 2, 0, -1]), 3)
    assert out[0].tolist() == [4.0, 0.0]
    assert np.isnan(out[1]).all()
    assert out[2].tolist() == [1.0, 1.0]


def test_unlimited_rate_points_straight_at_the_aim():
    out = pan_step(np.array([0.0]), np.array([[1.0, 1.0]]), np.array([[1.0, 3.0]]), math.inf, 0.1)
    assert out[0] == pytest.approx(math.pi / 2)


def test_rate_limit_and_the_short_way_round():
    # from 3.0 rad to an aim at bearing -3.0 rad: the short way is +0.283 rad through pi;
    # at 1 rad/s for 0.1 s the camera turns +0.1
    aim = np.array([[math.cos(-3.0), math.sin(-3.0)]])
    out = pan_step(np.array([3.0]), np.zeros((1, 2)), aim, 1.0, 0.1)
    assert out[0] == pytest.approx(3.1)


def test_no_aim_keeps_the_pan():
    out = pan_step(np.array([0.7]), np.zeros((1, 2)), np.full((1, 2), np.nan), 1.0, 0.1)
    assert out[0] == pytest.approx(0.7, abs=1e-15)


@given(st.floats(-3.1, 3.1), st.floats(-3.1, 3.1), st.floats(0.1, 5.0), st.floats(0.01, 0.5))
def test_pan_never_turns_faster_than_its_rate(p0, bearing, rate, dt):
    aim = np.array([[math.cos(bearing), math.sin(bearing)]])
    out = pan_step(np.array([p0]), np.zeros((1, 2)), aim, rate, dt)[0]
    turned = abs((out - p0 + math.pi) % (2 * math.pi) - math.pi)
    assert turned <= rate * dt + 1e-9
    assert -math.pi <= out < math.pi
