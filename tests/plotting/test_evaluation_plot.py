"""Evaluation plots (Figs. 5 and 7)."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

from frontview.plotting.evaluation import (
    active_cameras,
    plot_camera_evaluations,
    plot_evaluation,
    plot_single_camera_best,
)
from frontview.scenario import load_scenario, simulate

matplotlib.use("Agg")
import matplotlib.pyplot as plt


@pytest.fixture(scope="module")
def trace():
    sc = load_scenario("paper-fig6")
    return simulate(sc)


def test_active_cameras_are_those_that_observed(trace):
    assert active_cameras(trace) == [0, 5]  # cameras 1 and 6


def test_top_panel_is_the_single_camera_best_and_threshold(trace):
    _, ax = plt.subplots()
    out = plot_single_camera_best(trace, ax=ax)
    assert out["ax"] is ax
    assert np.array_equal(out["best"].get_ydata(), trace.single_camera_best)
    assert out["threshold"].get_ydata()[0] == 0.5
    assert plot_single_camera_best(trace, threshold=0.7)["threshold"].get_ydata()[0] == 0.7


def test_bottom_panel_has_one_line_per_active_camera(trace):
    out = plot_camera_evaluations(trace)
    assert sorted(out["lines"]) == [0, 5]
    line = out["lines"][5]
    assert line.get_label() == "camera 6"
    assert np.array_equal(line.get_ydata(), trace.camera_eval[:, 5], equal_nan=True)
    chosen = plot_camera_evaluations(trace, cameras=[1])
    assert list(chosen["lines"]) == [1]
    with pytest.raises(ValueError, match="camera index 8 out of range for 8 robots"):
        plot_camera_evaluations(trace, cameras=[8])


def test_both_panels(trace, monkeypatch):
    monkeypatch.setattr(plt, "show", lambda *a, **k: pytest.fail("plt.show called"))
    out = plot_evaluation(trace)
    assert out["top"]["ax"] is not out["bottom"]["ax"]
    assert out["top"]["ax"].figure is out["bottom"]["ax"].figure
    _, (a, b) = plt.subplots(2, 1)
    given = plot_evaluation(trace, axes=[a, b])
    assert given["top"]["ax"] is a and given["bottom"]["ax"] is b
    with pytest.raises(ValueError, match="axes must be two Axes"):
        plot_evaluation(trace, axes=[a])


def test_world_panel_says_why_the_single_camera_curve_is_zero(crowd):
    from frontview.plotting.evaluation import single_camera_note

    out = plot_single_camera_best(crowd)
    assert "no single camera sees all the objects" in out["note"]
    assert out["note"] == single_camera_note(crowd)
    assert "Note:" in out["legend"].get_title().get_text()
    # the share of present objects viewed at the threshold is drawn instead
    share = out["viewed"].get_ydata()
    present = crowd.present.sum(axis=1)
    np.testing.assert_allclose(share[present > 0], 1.0)  # 0.8 >= 0.5 for everyone present
    assert np.isnan(share[present == 0]).all()
    # the number present is drawn on a second axis
    np.testing.assert_array_equal(out["present"].get_ydata(), present)
    assert out["legend"].get_window_extent().x0 >= out["ax"].get_window_extent().x1


def test_no_note_when_the_curve_is_informative(trace):
    out = plot_single_camera_best(trace)
    assert out["note"] is None and out["viewed"] is None and out["present"] is None
