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
    f = safety_field([[1.0, -2.0]], [[0.0, 0.0]], 0.5, 0.25, horizon=4.0, layer=0.4, cap=1.0)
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
                     cell=0.05, cap=0.5, after=0.0)
    t = np.linspace(0.0, 20.0, 200001)
    best = float((np.hypot(2.0 - 0.2 * t, 0.125 * t) - 1.0).min())
    assert best == pytest.approx(0.0600, abs=1e-4)
    got = float(f.at(np.array([[2.0, 0.0]]), 0.0)[0])
    assert best - 0.05 <= got <= best + 0.05 * 0.2  # speed off by at most a cell per layer
    way, risk = f.escape(np.array([[2.0, 0.0]]), 0.0)
    assert abs(way[0, 1]) > 0.0 and abs(way[0, 0] - 2.0) <= 0.05 + 1e-12  # sideways
    assert risk[0] == pytest.approx(f.risk_at(way, f.arrival(0.0))[0])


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
                     after=10.0)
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
                     after=0.0)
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
                          cap=0.6, after=0.0)
    assert faster.value.shape == f.value.shape
    assert np.all(faster.value >= f.value - 1e-12)  # a faster robot does no worse
    assert np.all(faster.risk <= f.risk + 1e-12)  # and runs no more risk
    # a layer's cost is a chance (at most 1) plus each target's expected depth, at most its
    # clearance plus sigma / sqrt(2 pi) (in DEPTH): never more than that for the layers left
    from frontview.sim.foresight import DEPTH, ERROR_CAP

    most = 1.0 + len(w) * (0.4 + ERROR_CAP / math.sqrt(2.0 * math.pi)) / DEPTH
    cost = f.risk[-1] / f.layer
    assert np.all((0.0 <= cost) & (cost <= most))
    left = (len(times) - np.arange(len(times)))[:, None, None] * f.layer
    assert np.all((f.risk >= 0.0) & (f.risk <= most * left + 1e-12))


def test_escape_stays_within_reach_and_runs_no_more_risk_than_standing():
    rng = np.random.default_rng(4)
    q = rng.uniform(-2.0, 2.0, (12, 2))
    f = safety_field(q, rng.normal(0.0, 0.05, (12, 2)), 0.5, 0.25, 1.0, horizon=6.0)
    pts = rng.uniform(-2.0, 2.0, (200, 2))
    for t in (1.0, 1.13, 1.39):
        way, risk = f.escape(pts, t)
        reach = f.speed * (f.arrival(t) - t)
        assert np.all(np.hypot(*(way - pts).T) <= reach + f.cell * math.sqrt(0.5) + 1e-9)
        # the point's own cell is among the candidates
        assert np.all(risk <= f.risk_at(pts, f.arrival(t)) + 1e-12)
        np.testing.assert_allclose(f.risk_at(way, f.arrival(t)), risk)
        # a wider tie leaves the way nearer the preferred point, at most that much riskier
        aim = pts + np.array([0.3, 0.0])
        near, near_risk = f.escape(pts, t, prefer=aim, tie=0.05)
        assert np.all(near_risk <= risk + 0.05 + 1e-12)
        assert np.all(np.hypot(*(near - aim).T) <= np.hypot(*(way - aim).T) + 1e-12)


def test_the_risk_of_one_layer_by_hand():
    # one standing target, one layer (no look ahead beyond it, no walk on): the risk at
    # distance d is layer * (Phi(mu / sigma) + E[max(0, mu + sigma Z)] / DEPTH), mu = rho
    # - d, sigma = BLUR at tau = 0, and the least of the next layer's within reach added
    # (there sigma is still BLUR: the target stands)
    from scipy.stats import norm

    from frontview.sim.foresight import BLUR, DEPTH

    def cost(d: float) -> float:
        mu = 0.5 - d
        deep = mu * norm.cdf(mu / BLUR) + BLUR * norm.pdf(mu / BLUR)
        return float(norm.cdf(mu / BLUR) + deep / DEPTH)

    f = safety_field([[0.0, 0.0]], [[0.0, 0.0]], 0.5, 0.25, horizon=0.4, layer=0.4,
                     after=0.0)
    x = f.origin[0] + f.cell * round((0.52 - f.origin[0]) / f.cell)  # a cell's centre
    now = 0.4 * cost(x)
    nxt = 0.4 * cost(x + 0.1)  # a layer's reach, 0.1 m, further out
    assert f.risk_at(np.array([[x, 0.0]]), 0.4)[0] == pytest.approx(now, rel=1e-9)
    assert f.risk_at(np.array([[x, 0.0]]), 0.0)[0] == pytest.approx(now + nxt, rel=1e-9)


def test_the_expected_depth_is_the_integral_it_stands_for():
    from scipy import integrate
    from scipy.stats import norm

    from frontview.sim.foresight import expected_depth

    for depth, sigma in ((0.0, 0.05), (0.04, 0.02), (-0.1, 0.15), (0.3, 0.1), (-0.5, 0.02)):
        def inside(z: float, depth: float = depth, sigma: float = sigma) -> float:
            return max(0.0, depth + sigma * z) * float(norm.pdf(z))

        want, _ = integrate.quad(inside, -12.0, 12.0, points=[-depth / sigma], epsabs=1e-13)
        assert float(expected_depth(depth, sigma)) == pytest.approx(want, rel=1e-7, abs=1e-12)


def test_a_robot_caught_inside_keeps_as_shallow_as_it_can():
    # a robot that cannot leave a standing target's 1 m clearance by the horizon: the chance
    # of being inside is 1 everywhere it can be, and only the depth tells its cells apart
    # (shallower is less risk); without it every cell would tie
    f = safety_field([[0.0, 0.0]], [[0.0, 0.0]], 1.0, 0.125, horizon=2.0, layer=0.4,
                     after=0.0)
    depths = np.array([0.9, 0.6, 0.3])
    risk = f.risk_at(np.column_stack([1.0 - depths, np.zeros(3)]), 0.0)
    assert np.all(np.diff(risk) < -0.5)
    way, _ = f.escape(np.array([[0.4, 0.0]]), 0.0)
    assert way[0, 0] > 0.4 + 0.04  # outwards, as far as a layer reaches


def test_the_forecast_error_grows_as_the_drifting_heading_by_hand():
    # speed 0.08 m/s, spread 0.3 rad/sqrt(s): variance 0.02^2 + 0.0048^2 tau^3 / 3
    from frontview.sim.foresight import forecast_error

    tau = np.array([0.0, 1.0, 2.0, 4.0])
    want = np.sqrt(0.02 ** 2 + (0.08 * 0.3) ** 2 * tau ** 3 / 3.0)
    np.testing.assert_allclose(forecast_error(0.08, tau, cap=1.0), want, rtol=1e-12)
    assert float(forecast_error(0.08, 12.0)) == 0.15  # capped
    assert float(forecast_error(0.0, 12.0)) == 0.02  # a standing target: the blur alone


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
    ({"spread": -0.1}, "spread must be a finite number >= 0"),
    ({"blur": 0.0}, "blur must be a finite number > 0"),
    ({"error_cap": math.nan}, "error_cap must be a finite number > 0"),
])
def test_bad_arguments_are_refused(kwargs, match):
    args = {"positions": [[0.0, 0.0]], "velocities": [[0.1, 0.0]], "clearance": 0.5,
            "speed": 0.25, **kwargs}
    with pytest.raises(ParameterError, match=match):
        safety_field(**args)


def test_nearest_moves_only_low_points_and_only_as_far_as_needed():
    # a standing target at the origin, 0.5 m clearance: the value is the
    # distance less 0.5, so level 0.2 is the circle of radius 0.7
    f = safety_field([[0.0, 0.0]], [[0.0, 0.0]], 0.5, 0.25, horizon=2.0)
    pts = np.array([[0.6, 0.0], [0.0, -0.65], [1.5, 0.0], [np.nan, np.nan], [0.0, 0.0]])
    out = f.nearest(pts, 0.0, 0.2, 0.3)
    assert np.hypot(*out[0]) >= 0.7 - 1e-9 and np.hypot(*(out[0] - pts[0])) <= 0.1 + 0.05
    assert out[1, 1] <= -0.7 + 1e-9 and abs(out[1, 0]) <= 0.05 + 1e-9
    assert out[2].tolist() == [1.5, 0.0]  # high already: kept exactly
    assert np.isnan(out[3]).all()  # no goal: none
    assert np.isnan(out[4]).all()  # nothing good within 0.3 m: no safe place near
    assert np.all(f.at(out[:2], 0.0) >= 0.2)
