"""metrics.json: each metric on a hand-made trace."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.metrics import compute_metrics
from frontview.sim import Trace


def trace_of(observer, target_eval, energy_final=(1.0, 3.0, 0.0), threshold=0.5):
    observer = np.asarray(observer, dtype=np.int64)
    n, k = observer.shape
    m = len(energy_final)
    energy = np.linspace(0, 1, n)[:, None] * np.asarray(energy_final)[None]
    return Trace(
        t=np.arange(n) * 0.5,
        robots=np.zeros((n, m, 4)),
        targets=np.zeros((n, k, 3)),
        goals=np.zeros((n, m, 2)),
        observer=observer,
        camera_eval=np.zeros((n, m)),
        target_eval=np.asarray(target_eval, float),
        single_camera_best=np.zeros(n),
        single_camera_goal=np.zeros((n, 2)),
        energy=energy,
        distance=energy * 0.1,
        available=np.ones((n, m), dtype=bool),
        plan_times=np.arange(n) * 0.5,
        meta={"threshold": threshold},
    )


def test_metrics_by_hand():
    # target 0 goes robot 0 -> 1 (a handoff), then is lost, then re-acquired by robot 1;
    # target 1 stays with robot 0
    observer = [[0, 0], [1, 0], [-1, 0], [1, 0]]
    evals = [[0.9, 0.4], [0.6, 0.5], [0.0, 0.7], [0.8, 0.1]]
    m = compute_metrics(trace_of(observer, evals))
    assert m.mean_evaluation == pytest.approx(4.0 / 8)  # sum of evals 4.0 over 8 entries
    assert m.coverage == pytest.approx(5 / 8)  # 0.9 0.6 0.5 0.7 0.8 are >= 0.5
    # cameras with a target per sample: {0}, {0, 1}, {0}, {0, 1}
    assert m.cameras_used_mean == pytest.approx(1.5)
    assert (m.handoffs, m.losses, m.acquisitions) == (1, 1, 1)
    assert m.energy == (1.0, 3.0, 0.0)
    assert m.distance == pytest.approx((0.1, 0.3, 0.0))
    assert m.energy_max_share == pytest.approx(0.75)
    assert (m.n_robots, m.n_targets, m.duration, m.threshold) == (3, 2, 1.5, 0.5)
    assert compute_metrics(trace_of(observer, evals), threshold=0.85).coverage == pytest.approx(
        1 / 8
    )


def test_no_energy_used_gives_zero_share_and_json_round_trip():
    m = compute_metrics(trace_of([[0]], [[1.0]], energy_final=(0.0, 0.0)))
    assert m.energy_max_share == 0.0
    data = json.loads(json.dumps(m.to_dict()))
    assert data["energy"] == [0.0, 0.0] and data["handoffs"] == 0


@given(
    st.lists(st.lists(st.integers(-1, 3), min_size=3, max_size=3), min_size=2, max_size=12),
    st.integers(0, 1000),
)
def test_metric_invariants(obs, seed):
    rng = np.random.default_rng(seed)
    observer = np.array(obs)
    evals = np.where(observer >= 0, rng.uniform(0, 1, observer.shape), 0.0)
    m = compute_metrics(trace_of(observer, evals, energy_final=(1, 2, 3, 4)))
    assert 0.0 <= m.coverage <= 1.0 and 0.0 <= m.mean_evaluation <= 1.0
    assert 0.0 <= m.cameras_used_mean <= 3  # at most K targets' worth of cameras
    changes = int((observer[1:] != observer[:-1]).sum())
    assert m.handoffs + m.losses + m.acquisitions == changes
    assert 0.25 <= m.energy_max_share <= 1.0
