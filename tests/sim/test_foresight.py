"""The crowd's safety field (frontview.sim.foresight)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.errors import ParameterError
from frontview.sim.foresight import SafetyField, safety_field


def _centres(field: SafetyField) -> np.ndarray:
    """Every cell centre of the grid, ``(ny, nx, 2)``."""
    ny, nx = field.value.shape[1:]
    gx, gy = np.meshgrid(np.arange(nx), np.arange(ny))
    return field.origin + field.cell * np.stack([gx, gy], axis=-1)


def test_a_standing_target_leaves_the_distance_less_the_clearance_capped():
    # a robot can always stand: its value is its margin now, exactly, at every layer
    f = safety_field([[1.0, -2.0]], [[0.0, 0.0]], 0.5, 0.25, horizon=4.0, layer=0.4, cap=1.0,
                     discount=0.0)
    pts = _centres(f).reshape(-1, 2)
    want = np.minimum(np.hypot(pts[:, 0] - 1.0, pts[:, 1] + 2.0) - 0.5, 1.0)
    for l in (0, 5, 10):
        np.testing.assert_allclose(f.value[l].reshape(-1), want, atol=1e-12)
    assert f.at(np.array([[1.0, -1.2]]), 0.0)[0] == pytest.approx(0.3)
    assert f.at(np.array([[40.0, 40.0]]), 0.0)[0] == 1.0  # off the grid: the cap


def test_stepping_aside_from_a_faster_target_by_hand():
    # target at 0.2 m/s head-on from 2 m, robot at 0.125 m/s, 1 m clearance: standing it is
    # caught (margin -1 when the target reaches it); the sideways path keeps
    # min_t hypot(2 - 0.2 t, 0.125 t) - 1 = 0.0600 (t = 7.19 s); the grid's path is no better
    # than the continuous one and, sampled every layer, within a cell of it
    f = safety_field([[0.0, 0.0]], [[0.2, 0.0]], 1.0, 0.125, horizon=20.0, layer=0.4,
                     cell=0.05, cap=0.5, after=0.0, discount=0.0)
    t = np.linspace(0.0, 20.0, 200001)
    best = float((np.hypot(2.0 - 0.2 * t, 0.125 * t) - 1.0).min())
    assert best == pytest.approx(0.0600, abs=1e-4)
    got = float(f.at(np.array([[2.0, 0.0]]), 0.0)[0])
    assert best - 0.05 <= got <= best + 0.05 * 0.2  # speed off by at most a cell per layer
    way, value = f.escape(np.array([[2.0, 0.0]]), 0.0)
    assert abs(way[0, 1]) > 0.0 and abs(way[0, 0] - 2.0) <= 0.05 + 1e-12
    assert value[0] == pytest.approx(got)


def test_a_closing_ring_is_left_through_a_gap_before_it_shuts():
    # six people on a 2 m ring walking inwards at 0.04 m/s: the gaps between neighbours
    # (as wide as the ring's radius) shut at R = 1.0 (25 s), the centre at R = 0.5 (37.5 s)
    angle = np.arange(6) * math.pi / 3
    out = np.column_stack([np.cos(angle), np.sin(angle)])

    def at(t, points):
        f = safety_field((2.0 - 0.04 * t) * out, -0.04 * out, 0.5, 0.2, t)
        return f.at(np.asarray(points, dtype=float), t)

    centre = [[0.0, 0.0]]
    assert at(0.0, centre)[0] > 0.4  # time enough
    assert 0.0 < at(10.0, centre)[0] < 0.3  # closing: time to go
    assert at(20.0, centre)[0] < 0.0  # too late: every gap shuts before the robot is out
    # at 10 s the way out is through a gap, not past a person
    to_gap = np.array([[math.cos(math.pi / 6), math.sin(math.pi / 6)]])
    assert at(10.0, to_gap)[0] > at(10.0, [[1.0, 0.0]])[0] + 0.1


def test_standing_on_after_the_horizon_by_hand():
    # horizon one layer; then 10 s standing while the target walks on along x at 0.1 m/s:
    # the last layer's margin is the distance to the segment (0.04, 0)-(1.04, 0) less 0.5
    f = safety_field([[0.0, 0.0]], [[0.1, 0.0]], 0.5, 0.25, horizon=0.4, layer=0.4,
                     after=10.0, discount=0.0)
    pts = _centres(f).reshape(-1, 2)
    x = np.clip(pts[:, 0], 0.04, 1.04)
    want = np.minimum(np.hypot(pts[:, 0] - x, pts[:, 1]) - 0.5, f.cap)
    np.testing.assert_allclose(f.value[-1].reshape(-1), want, atol=1e-12)
    assert np.all(f.value[0] <= f.value[-1].max())


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0), st.floats(-0.1, 0.1),
                          st.floats(-0.1, 0.1)), min_size=1, max_size=5),
       st.floats(0.15, 0.3))
def test_the_value_is_between_standing_and_the_margin_now(walkers, speed):
    w = np.array(walkers)
    f = safety_field(w[:, :2], w[:, 2:], 0.4, speed, horizon=3.0, layer=0.4, cap=0.6,
                     after=0.0, discount=0.0)
    pts = _centres(f).reshape(-1, 2)
    times = np.arange(len(f.value)) * f.layer
    margins = []
    for l, t in enumerate(times):
        at = w[:, :2] + w[:, 2:] * t
        m = np.minimum(np.hypot(pts[:, None, 0] - at[None, :, 0],
                                pts[:, None, 1] - at[None, :, 1]).min(axis=1) - 0.4, 0.6)
        margins.append(m)
        # no better than the margin now; no worse than standing from here on
        assert np.all(f.value[l].reshape(-1) <= m + 1e-12)
    standing = np.minimum.accumulate(np.array(margins)[::-1], axis=0)[::-1]
    for l in range(len(times)):
        assert np.all(f.value[l].reshape(-1) >= standing[l] - 1e-12)
    faster = safety_field(w[:, :2], w[:, 2:], 0.4, 2.0 * speed, horizon=3.0, layer=0.4,
                          cap=0.6, after=0.0, discount=0.0)
    assert faster.value.shape == f.value.shape
    assert np.all(faster.value >= f.value - 1e-12)  # a faster robot does no worse
    # the discount leaves the value alone, and lowers the order by at most its cost over
    # the layers still ahead
    cheap = safety_field(w[:, :2], w[:, 2:], 0.4, speed, horizon=3.0, layer=0.4, cap=0.6,
                         after=0.0, discount=0.01)
    ahead = (len(times) - 1 - np.arange(len(times)))[:, None, None] * 0.01 * 0.4
    np.testing.assert_array_equal(cheap.value, f.value)
    np.testing.assert_array_equal(f.order, f.value)
    assert np.all(cheap.order <= f.value + 1e-12)
    assert np.all(cheap.order >= f.value - ahead - 1e-12)



def test_escape_stays_within_reach_and_does_at_least_as_well_as_standing():
    rng = np.random.default_rng(4)
    q = rng.uniform(-2.0, 2.0, (12, 2))
    f = safety_field(q, rng.normal(0.0, 0.05, (12, 2)), 0.5, 0.25, 1.0, horizon=6.0)
    pts = rng.uniform(-2.0, 2.0, (200, 2))
    for t in (1.0, 1.13, 1.39):
        way, value = f.escape(pts, t)
        reach = f.speed * (f.arrival(t) - t)
        assert np.all(np.hypot(*(way - pts).T) <= reach + f.cell * math.sqrt(0.5) + 1e-9)
        # ranked on the discounted order; the point's own cell is among the candidates
        assert np.all(value >= f.at(pts, f.arrival(t), ranked=True) - 1e-12)
        np.testing.assert_allclose(f.at(way, f.arrival(t), ranked=True), value)
        assert np.all(f.order <= f.value + 1e-12)


def test_no_targets_give_the_cap_everywhere():
    f = safety_field(np.empty((0, 2)), np.empty((0, 2)), 0.5, 0.25)
    assert f.at(np.array([[0.0, 0.0], [9.0, 9.0]]), 3.0).tolist() == [f.cap, f.cap]


@pytest.mark.parametrize("kwargs, match", [
    ({"speed": 0.0}, "speed must be a finite number > 0"),
    ({"speed": math.nan}, "speed must be a finite number > 0"),
    ({"horizon": -1.0}, "horizon must be a finite number > 0"),
    ({"layer": 5.0, "horizon": 2.0}, "layer must be at most the horizon"),
    ({"cell": 0.0}, "cell must be a finite number > 0"),
    ({"cap": math.inf}, "cap must be a finite number > 0"),
    ({"speed": 0.05, "layer": 0.4}, r"speed \* layer >= cell"),
    ({"positions": [[math.nan, 0.0]]}, "finite positions and velocities"),
    ({"velocities": [[0.0, 0.0], [1.0, 1.0]]}, "of one shape"),
    ({"clearance": -0.5}, "clearances >= 0"),
    ({"after": -1.0}, "after must be a finite number >= 0"),
    ({"discount": math.nan}, "discount must be a finite number >= 0"),
])
def test_bad_arguments_are_refused(kwargs, match):
    args = {"positions": [[0.0, 0.0]], "velocities": [[0.1, 0.0]], "clearance": 0.5,
            "speed": 0.25, **kwargs}
    with pytest.raises(ParameterError, match=match):
        safety_field(**args)


def test_nearest_moves_only_low_points_and_only_as_far_as_needed():
    # a standing target at the origin, 0.5 m clearance, no discount: the value is the
    # distance less 0.5, so level 0.2 is the circle of radius 0.7
    f = safety_field([[0.0, 0.0]], [[0.0, 0.0]], 0.5, 0.25, horizon=2.0, discount=0.0)
    pts = np.array([[0.6, 0.0], [0.0, -0.65], [1.5, 0.0], [np.nan, np.nan], [0.0, 0.0]])
    out = f.nearest(pts, 0.0, 0.2, 0.3)
    assert np.hypot(*out[0]) >= 0.7 - 1e-9 and np.hypot(*(out[0] - pts[0])) <= 0.1 + 0.05
    assert out[1, 1] <= -0.7 + 1e-9 and abs(out[1, 0]) <= 0.05 + 1e-9
    assert out[2].tolist() == [1.5, 0.0]  # high already: kept exactly
    assert np.isnan(out[3]).all()  # no goal: none
    assert out[4].tolist() == [0.0, 0.0]  # nothing good within 0.3 m: kept
    assert np.all(f.at(out[:2], 0.0) >= 0.2)
