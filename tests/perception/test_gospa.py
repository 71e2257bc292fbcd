"""GOSPA and the tracking scores of a trace, by hand."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.errors import ParameterError
from frontview.metrics import compute_metrics, identity_switches, time_to_track, track_purity
from frontview.perception import gospa, match_targets
from frontview.sim.trace import _example_trace


def test_gospa_by_hand():
    # p = 2, c = 2: pairs at 0.5 and 1.0 m, one missed target: sqrt(0.25 + 1 + 4 / 2)
    g = gospa([[0, 0], [3, 0], [9, 9]], [[0.5, 0], [3, 1]], c=2.0, p=2)
    assert g.distance == pytest.approx(math.sqrt(3.25), rel=1e-12)
    assert (g.localisation, g.missed, g.false) == pytest.approx((1.25, 2.0, 0.0))
    assert g.assignment.tolist() == [0, 1, -1]
    # a pair at the cut-off or beyond is one miss and one false track
    far = gospa([[0, 0]], [[5, 0]], c=1.0, p=1)
    assert far.distance == pytest.approx(1.0) and far.assignment.tolist() == [-1]
    assert gospa(np.empty((0, 2)), [[1, 1], [2, 2]], c=1.0).distance == pytest.approx(1.0)
    assert gospa(np.empty((0, 2)), np.empty((0, 2))).distance == 0.0
    with pytest.raises(ParameterError, match="gospa: p must be in"):
        gospa([[0, 0]], [[0, 0]], p=0.5)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), max_size=4),
       st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), max_size=4))
def test_gospa_is_symmetric_and_zero_only_on_equal_sets(xs, ys):
    x, y = np.array(xs).reshape(-1, 2), np.array(ys).reshape(-1, 2)
    a, b = gospa(x, y, c=1.0, p=1), gospa(y, x, c=1.0, p=1)
    assert a.distance == pytest.approx(b.distance, abs=1e-12)
    assert gospa(x, x, c=1.0).distance == 0.0
    # bounded by c^p / 2 per unmatched point
    assert a.distance <= 0.5 * (len(x) + len(y)) + 1e-12


def test_match_targets_leaves_absent_targets_out():
    rows, dist = match_targets(np.array([[np.nan, np.nan], [1.0, 0.0]]),
                               np.array([[1.0, 0.1]]), c=1.0)
    assert rows.tolist() == [-1, 0] and dist == pytest.approx(0.1)


def tracked(target_track, gospa_values=None):
    """The example trace stretched to T samples of K targets, with tracking arrays."""
    tt = np.asarray(target_track)
    n, k = tt.shape
    base = _example_trace()
    arrays = {name: np.repeat(arr[:1], n, axis=0) for name, arr in base.arrays().items()
              if name != "plan_times"}
    arrays["t"] = 0.5 * np.arange(n)
    arrays["targets"] = np.tile(arrays["targets"][:, :1], (1, k, 1))
    for name in ("observer", "target_eval", "targets_estimated"):
        arrays[name] = np.repeat(arrays[name][:, :1], k, axis=1)
    arrays.pop("active", None)
    return dataclasses.replace(
        base, **arrays, active=np.ones((n, k), dtype=bool), plan_times=np.array([0.0]),
        target_track=tt, gospa=np.zeros(n) if gospa_values is None else np.asarray(gospa_values),
        tracks_confirmed=np.ones(n, dtype=np.int64))


def test_identity_switches_purity_and_time_to_track_by_hand():
    # target 0: untracked, track 4, lost, track 4 again (no switch), track 7 (a switch);
    # target 1: track 5 throughout, then track 4 takes it (a switch)
    trace = tracked([[-1, 5], [4, 5], [-1, 5], [4, 5], [7, 4]], gospa_values=[1, 0, 0.5, 0, 0])
    assert identity_switches(trace).tolist() == [1, 1]
    # track-samples: 4 -> {t0: 2, t1: 1}, 5 -> {t1: 4}, 7 -> {t0: 1}: purity (2 + 4 + 1) / 8
    assert track_purity(trace) == pytest.approx(7 / 8)
    np.testing.assert_allclose(time_to_track(trace), [0.5, 0.0])
    m = compute_metrics(trace)
    assert m.gospa_mean == pytest.approx(0.3) and m.identity_switches == 2
    assert m.identity_switches_per_target == 1.0 and m.track_purity == pytest.approx(7 / 8)
    assert m.time_to_track_mean == pytest.approx(0.25) and m.time_to_track_share == 1.0
    assert m.tracks_confirmed_mean == 1.0


def test_without_a_tracker_the_tracking_scores_are_none():
    m = compute_metrics(_example_trace())
    assert m.gospa_mean is None and m.identity_switches is None and m.track_purity is None
    assert "gospa_mean" in m.to_dict()
