"""Plans and samples read back from a trace (frontview.viz.frames)."""

from __future__ import annotations

import numpy as np
import pytest

from frontview.viz.frames import (
    VizError,
    decimation_indices,
    plan_steps,
    run_spec,
    scene_bounds,
    scene_samples,
)


@pytest.mark.parametrize("n, per, max_samples, max_values", [
    (10, 4, 4, 1000), (751, 90, 2000, 3_000_000), (5001, 1000, 2000, 300_000), (2, 1, 2, 1000),
])
def test_decimation_keeps_ends_and_respects_limits(n, per, max_samples, max_values):
    rows = decimation_indices(n, per, max_samples=max_samples, max_values=max_values)
    assert rows[0] == 0 and rows[-1] == n - 1
    assert np.all(np.diff(rows) > 0)
    assert rows.size <= max(2, min(max_samples, max_values // per))


def test_decimation_rejects_bad_input():
    with pytest.raises(VizError, match="no samples"):
        decimation_indices(0, 4, max_samples=10, max_values=1000)
    with pytest.raises(VizError, match="max_samples must be >= 2"):
        decimation_indices(10, 4, max_samples=1, max_values=1000)


def test_fig6_plans_show_the_handoff(fig6_trace):
    """Before 5.5 s camera 1 watches both objects; from 5.5 s cameras 1 and 6 split them."""
    plans = plan_steps(fig6_trace)
    assert len(plans) == len(fig6_trace.plan_times)
    before = next(p for p in plans if p.t == pytest.approx(5.0))
    after = next(p for p in plans if p.t == pytest.approx(5.5))
    assert [(g.camera, g.targets) for g in before.groups] == [(0, (0, 1))]
    assert 0.5 < before.groups[0].planned < 0.6  # just above the threshold, the joint view
    assert sorted((g.camera, g.targets) for g in after.groups) == [(0, (1,)), (5, (0,))]
    # a lone target gets eq. (4)'s optimum: eq. (5) = 1 at the goal (hand calculation)
    assert all(g.planned == pytest.approx(1.0) for g in after.groups)
    assert set(after.released) == {1, 2, 3, 4, 6, 7} and after.unavailable == ()


def test_plan_dict_is_json_ready(fig6_trace):
    import json

    text = json.dumps([p.to_dict() for p in plan_steps(fig6_trace)], allow_nan=False)
    assert '"released"' in text


def test_scene_samples_follow_the_trace(fig6_trace):
    rows = [0, 100, len(fig6_trace.t) - 1]
    for s, i in zip(scene_samples(fig6_trace, rows), rows, strict=True):
        assert s.index == i and s.t == fig6_trace.t[i]
        np.testing.assert_array_equal(s.robots, fig6_trace.robots[i])
        np.testing.assert_array_equal(s.observer, fig6_trace.observer[i])


def test_bounds_hold_everything(fig6_trace, crowded_trace):
    x0, y0, x1, y1 = scene_bounds(fig6_trace)
    xy = fig6_trace.robots[..., :2].reshape(-1, 2)
    assert np.all((xy >= [x0, y0]) & (xy <= [x1, y1]))
    assert run_spec(fig6_trace).d_opt == pytest.approx(0.6)
    from frontview.viz.frames import run_world

    b = scene_bounds(crowded_trace, run_world(crowded_trace))
    assert b[0] < 0 and b[2] > 8 and b[1] < 0 and b[3] > 5
