"""Regression tests: the events of Section V (Figs. 4-7) happen in the built-in scenarios.

Cameras and objects are numbered from 1 in the paper and from 0 in arrays:
camera 1 is robot 0, camera 6 robot 5, Object 1 target 0, Object 2 target 1.
"""

from __future__ import annotations

import numpy as np
import pytest

from frontview.scenario import load_scenario, simulate

CAM1, CAM2, CAM6 = 0, 1, 5
OBJ1, OBJ2 = 0, 1


@pytest.fixture(scope="module")
def fig4():
    return simulate(load_scenario("paper-fig4"))


@pytest.fixture(scope="module")
def fig6():
    return simulate(load_scenario("paper-fig6"))


def crossing(t, values, level):
    """First time ``values`` crosses ``level`` (linear interpolation)."""
    side = values >= level
    i = int(np.flatnonzero(side != side[0])[0])
    return t[i - 1] + (level - values[i - 1]) * (t[i] - t[i - 1]) / (values[i] - values[i - 1])


def test_fig4_single_camera_view_rises_through_the_threshold_between_4_and_6_s(fig4):
    best = fig4.single_camera_best
    assert best[0] < 0.5
    assert np.all(best[fig4.t < 4.0] < 0.5)
    assert 4.0 <= crossing(fig4.t, best, 0.5) <= 6.0
    assert np.all(best[fig4.t > 6.0] > 0.5)
    assert np.all(np.diff(best) > 0)  # the gap closes all the time: monotone


def test_fig4_camera_1_watches_object_2_and_camera_2_object_1_at_first(fig4):
    early = fig4.t < 4.0
    assert np.all(fig4.observer[early, OBJ2] == CAM1)
    assert np.all(fig4.observer[early, OBJ1] == CAM2)


def test_fig4_camera_1_takes_both_and_camera_2_is_released_and_stops(fig4):
    both = np.all(fig4.observer == CAM1, axis=1)
    switch = fig4.t[np.argmax(both)]
    assert 4.0 <= switch <= 6.0
    assert np.all(both[fig4.t >= switch])  # and keeps them to the end
    after = fig4.t >= switch
    assert np.isnan(fig4.goals[after, CAM2]).all()
    assert np.isnan(fig4.camera_eval[after, CAM2]).all()
    # camera 2 brakes at its acceleration limit, then stands still
    parked = fig4.t >= switch + 1.0
    assert np.ptp(fig4.robots[parked, CAM2, :2], axis=0).max() == 0.0
    # before the switch both cameras had good views of their own object
    settled = (fig4.t > 3.0) & (fig4.t < switch)
    assert np.all(fig4.camera_eval[settled, CAM1] > 0.8)
    assert np.all(fig4.camera_eval[settled, CAM2] > 0.9)
    # after it, camera 1 manoeuvres to the joint optimum and its view of both recovers
    assert fig4.camera_eval[-1, CAM1] > 0.65


def test_fig6_camera_1_first_watches_both_following_the_single_camera_optimum(fig6):
    early = fig6.t < 4.0
    assert np.all(fig6.observer[early] == CAM1)
    assert fig6.single_camera_best[0] > 0.5
    # after its approach, camera 1 stays close behind the optimum it follows
    follow = (fig6.t > 2.5) & (fig6.t < 5.0)
    gap = np.hypot(*(fig6.robots[follow, CAM1, :2] - fig6.single_camera_goal[follow]).T)
    assert gap.max() < 0.1  # (d_opt = 0.6 m; it started 0.4 m away)


def test_fig6_camera_6_is_called_in_for_object_1_between_4_and_6_s(fig6):
    best = fig6.single_camera_best
    assert 4.0 <= crossing(fig6.t, best, 0.5) <= 6.0
    split = fig6.t[np.argmax(fig6.observer[:, OBJ1] != CAM1)]
    assert 4.0 <= split <= 6.0
    after = fig6.t >= split
    assert np.all(fig6.observer[after, OBJ1] == CAM6)
    assert np.all(fig6.observer[after, OBJ2] == CAM1)
    idle = [m for m in range(8) if m not in (CAM1, CAM6)]
    assert np.isnan(fig6.camera_eval[:, idle]).all()
    assert np.ptp(fig6.robots[:, idle, :2], axis=0).max() == 0.0  # never moved


def steady(trace, camera, start=11.0):
    window = trace.camera_eval[trace.t >= start, camera]
    return window.mean(), np.ptp(window)


def test_fig6_camera_1_steady_state_is_below_1_because_of_lag(fig6):
    level, ripple = steady(fig6, CAM1)
    assert 0.8 < level < 0.97  # good, but not the optimum's 1
    assert ripple < 0.03  # settled: only the ripple of the dT set-points
    # the lag: camera 1 trails Object 2's optimal position along the direction of motion
    t = fig6.t >= 11.0
    optimum = fig6.targets[t, OBJ2, :2] + [0.6, 0.0]
    trail = optimum[:, 0] - fig6.robots[t, CAM1, 0]
    assert np.all(trail > 0.03)


def test_fig6_handoff_transient_overshoots_then_settles(fig6):
    split = fig6.t[np.argmax(fig6.observer[:, OBJ1] != CAM1)]
    window = (fig6.t >= split) & (fig6.t < 11.0)
    peak_at = fig6.t[window][np.nanargmax(fig6.camera_eval[window, CAM6])]
    peak = np.nanmax(fig6.camera_eval[window, CAM6])
    level, ripple = steady(fig6, CAM6)
    assert peak > level + 0.1  # overshoot ...
    assert peak_at < 10.0  # ... early in the transient ...
    assert ripple < 0.05  # ... then a settled steady state
    assert level > 0.5
    # the fall after the peak: the evaluation drops below the steady level before settling
    after_peak = (fig6.t > peak_at) & (fig6.t < 11.0)
    assert fig6.camera_eval[after_peak, CAM6].min() < level
