"""Tests of the pinhole optics helper."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview import field_of_view, focal_length_px, image_fraction, optimal_distance


def test_optimal_distance_hand_value():
    # 1.7 m person filling 80% of a 3.6 mm sensor, 4 mm lens: 4 * 1.7 / (0.8 * 3.6) = 2.3611 m
    assert optimal_distance(focal_length=4, sensor_height=3.6, target_height=1.7, fill=0.8) == (
        pytest.approx(4 * 1.7 / (0.8 * 3.6))
    )


def test_field_of_view_hand_value():
    # 36 mm wide sensor, 18 mm lens: 2 atan(1) = 90 deg
    assert field_of_view(focal_length=18, sensor_width=36) == pytest.approx(math.pi / 2)
    assert focal_length_px(fov=math.pi / 2, image_width_px=640) == pytest.approx(320)


@given(st.floats(0.5, 50), st.floats(0.5, 30), st.floats(0.05, 5), st.floats(0.01, 1))
def test_fraction_inverts_distance(f, h, height, fill):
    d = optimal_distance(focal_length=f, sensor_height=h, target_height=height, fill=fill)
    got = image_fraction(d, focal_length=f, sensor_height=h, target_height=height)
    assert got == pytest.approx(fill)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: optimal_distance(focal_length=0, sensor_height=1, target_height=1, fill=0.5),
         r"optimal_distance.focal_length must be > 0, got 0"),
        (lambda: optimal_distance(focal_length=1, sensor_height=1, target_height=1, fill=1.5),
         r"optimal_distance.fill must be in \(0, 1\], got 1.5"),
        (lambda: optimal_distance(focal_length=1, sensor_height=-1, target_height=1, fill=0.5),
         r"sensor_height must be > 0"),
        (lambda: optimal_distance(focal_length=1, sensor_height=1, target_height=0, fill=0.5),
         r"target_height must be > 0"),
        (lambda: image_fraction(0, focal_length=1, sensor_height=1, target_height=1),
         r"image_fraction.distance must be > 0"),
        (lambda: field_of_view(focal_length=1, sensor_width=0), r"sensor_width must be > 0"),
        (lambda: field_of_view(focal_length=-1, sensor_width=1), r"focal_length must be > 0"),
        (lambda: focal_length_px(fov=math.pi, image_width_px=10), r"fov must be < pi"),
        (lambda: focal_length_px(fov=1.0, image_width_px=0), r"image_width_px must be > 0"),
    ],
)
def test_validation(call, match):
    with pytest.raises(ValueError, match=match):
        call()
