"""Trajectory plots (Figs. 4 and 6)."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

from frontview.plotting.trajectories import mark_indices, plot_trajectories
from frontview.scenario import load_scenario, simulate

matplotlib.use("Agg")
import matplotlib.pyplot as plt


@pytest.fixture(scope="module")
def trace():
    return simulate(load_scenario("paper-fig4"))


def test_artists_follow_the_trace(trace, monkeypatch):
    monkeypatch.setattr(plt, "show", lambda *a, **k: pytest.fail("plt.show called"))
    _, ax = plt.subplots()
    out = plot_trajectories(trace, ax=ax)
    assert out["ax"] is ax
    assert len(out["targets"]) == trace.n_targets and len(out["cameras"]) == trace.n_robots
    idx = mark_indices(trace)
    # one circle and one facing mark per target per mark time
    assert all(len(c.get_paths()) == idx.size for c in out["targets"])
    assert len(out["facing"].get_segments()) == trace.n_targets * idx.size
    for i, line in enumerate(out["cameras"]):
        assert np.array_equal(line.get_xydata(), trace.robots[:, i, :2])
        assert line.get_label() == f"camera {i + 1}"  # numbered from 1
        assert out["starts"][i].get_marker() == "s"
        assert np.array_equal(out["starts"][i].get_xydata()[0], trace.robots[0, i, :2])
    assert np.allclose(out["single_camera"].get_xydata(), trace.single_camera_goal[idx])


def test_a_new_figure_when_no_axes(trace):
    out = plot_trajectories(trace, every=2.0)
    assert out["ax"].figure is not None
    assert len(out["facing"].get_segments()) == trace.n_targets * 7  # t = 0, 2, ..., 12


def test_mark_indices():
    class T:
        t = np.arange(0, 10.01, 0.1)
        plan_times = np.arange(0, 10.01, 0.5)

        def __len__(self):
            return len(self.t)

    # 21 planning steps thinned to every 2nd (11 marks <= 15)
    assert T.t[mark_indices(T())] == pytest.approx(np.arange(0, 10.01, 1.0))
    assert T.t[mark_indices(T(), 2.5)] == pytest.approx([0, 2.5, 5, 7.5, 10])
    with pytest.raises(ValueError, match="every must be > 0"):
        mark_indices(T(), 0.0)
