"""The reference bound, efficiency and churn of metrics.json (frontview.metrics.bound)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from frontview import ViewSpec, evaluate
from frontview.metrics import compute_metrics
from frontview.metrics.bound import (
    HANDOFF_CAUSES,
    churn,
    efficiency,
    handoff_causes,
    reference_bound,
)
from frontview.sim.trace import _example_trace

SPEC = ViewSpec(2.0, 0.4)


def _trace(targets, observer, *, t=None, plan_times=None):
    targets = np.asarray(targets, dtype=float)
    observer = np.asarray(observer, dtype=np.int64)
    n, k = observer.shape
    t = np.arange(n) * 0.5 if t is None else np.asarray(t, dtype=float)
    return dataclasses.replace(
        _example_trace(), t=t, robots=np.zeros((n, 2, 4)), targets=targets,
        goals=np.zeros((n, 2, 2)), observer=observer, camera_eval=np.ones((n, 2)),
        target_eval=np.full((n, k), 0.5), single_camera_best=None, single_camera_goal=None,
        energy=np.zeros((n, 2)), distance=np.zeros((n, 2)), available=np.ones((n, 2), bool),
        plan_times=t if plan_times is None else np.asarray(plan_times, dtype=float),
        active=np.ones((n, k), bool), robots_estimated=np.zeros((n, 2, 3)),
        targets_estimated=targets, spec=SPEC)


def _grid_optimum(group):
    """Brute force: the best eq. (5) point of a group on a 2 mm grid (independent of placement)."""
    xs = np.arange(-1.0, 3.0, 0.002)
    ys = np.arange(0.5, 3.5, 0.002)
    gx, gy = np.meshgrid(xs, ys)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    score = np.prod([evaluate(pts, np.broadcast_to(p, (pts.shape[0], 3)), SPEC) for p in group],
                    axis=0)
    return pts[np.argmax(score)]


def test_bound_scores_each_target_at_its_groups_optimum():
    # targets 0 and 1 share robot 0, target 2 is unobserved (counts 0)
    tgt = [[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2], [9.0, 9.0, 0.0]]
    trace = _trace([tgt], [[0, 0, -1]])
    goal = _grid_optimum(tgt[:2])
    want = (float(evaluate(goal, tgt[0], SPEC)) + float(evaluate(goal, tgt[1], SPEC))) / 3
    assert reference_bound(trace) == pytest.approx(want, abs=2e-3)


def test_bound_uses_planning_samples_only_and_efficiency_divides():
    tgt = [[[0.0, 0.0, np.pi / 2]]] * 3
    trace = _trace(tgt, [[0], [-1], [0]], t=[0.0, 0.25, 0.5], plan_times=[0.0, 0.5])
    assert reference_bound(trace) == pytest.approx(1.0)
    m = compute_metrics(trace)
    assert m.bound == pytest.approx(1.0)
    assert m.efficiency == pytest.approx(m.mean_evaluation)
    assert efficiency(0.5, None) is None and efficiency(0.5, 0.0) is None


def test_churn_counts_handoffs_and_camera_changes_per_target_minute():
    tgt = np.zeros((4, 2, 3))
    tgt[..., 2] = np.pi / 2
    # target 0: robot 0 -> 1 (a handoff); target 1: robot 1, then shares robot 1 -> cameras 2, 1
    observer = [[0, 1], [1, 1], [1, 1], [1, 1]]
    moves = churn(_trace(tgt, observer, t=[0.0, 30.0, 60.0, 90.0]))
    assert moves.target_minutes == pytest.approx(3.0)  # two targets, 1.5 min each
    assert moves.handoffs_per_target_minute == pytest.approx(1 / 3)
    assert moves.camera_changes_per_target_minute == pytest.approx(1 / 3)
    metrics = compute_metrics(_trace(tgt, observer, t=[0.0, 30.0, 60.0, 90.0]))
    assert metrics.handoffs_per_target_minute == pytest.approx(1 / 3)


def test_bound_of_a_trace_without_planning_steps_is_none():
    trace = _trace([[[0.0, 0.0, 0.0]]], [[0]], plan_times=[])
    assert reference_bound(trace) is None
    assert compute_metrics(trace).efficiency is None


def _causes(observer, available=None):
    observer = np.asarray(observer, dtype=np.int64)
    n, k = observer.shape
    tr = _trace(np.zeros((n, k, 3)), observer)
    robots = max(2, int(observer.max()) + 1)
    avail = np.ones((n, robots), bool) if available is None else np.asarray(available, bool)
    return handoff_causes(dataclasses.replace(
        tr, robots=np.zeros((n, robots, 4)), goals=np.zeros((n, robots, 2)),
        camera_eval=np.ones((n, robots)), energy=np.zeros((n, robots)),
        distance=np.zeros((n, robots)), available=avail, robots_estimated=np.zeros((n, robots, 3))))


def test_handoff_causes_by_hand():
    none = dict.fromkeys(HANDOFF_CAUSES, 0)
    # 0 and 1 share robot 0; target 1 leaves for robot 1 (split); then 0 joins robot 1
    assert _causes([[0, 0], [0, 1], [1, 1]]) == {**none, "split": 1, "joined": 1}
    # the pair {0, 1} changes robot as a whole: two handoffs, the group moved
    assert _causes([[0, 0], [2, 2]]) == {**none, "group moved": 2}
    # robot 0 runs empty and its target goes to robot 1
    assert _causes([[0], [1]], available=[[True, True], [False, True]]) == {**none, "depleted": 1}
    # {0, 1} on robot 0 and {2} on robot 1 become {0} on 1 and {1, 2} on 0: both regrouped...
    got = _causes([[0, 0, 1], [1, 0, 0]])
    # ... target 0: robot 1 kept nothing of its old group (2 left), robot 0 kept target 1: split;
    # target 2: robot 0 already had target 1 and keeps it: joined
    assert got == {**none, "split": 1, "joined": 1}
    # absent targets and unobserved samples are not handoffs
    assert sum(_causes([[0, -1], [-1, 1], [1, 1]]).values()) == 0


def test_handoff_causes_add_up_to_churns_handoffs():
    rng = np.random.default_rng(3)
    obs = rng.integers(-1, 4, size=(30, 6))
    tr = _trace(np.zeros((30, 6, 3)), obs)
    tr = dataclasses.replace(tr, robots=np.zeros((30, 4, 4)), goals=np.zeros((30, 4, 2)),
                             camera_eval=np.ones((30, 4)), energy=np.zeros((30, 4)),
                             distance=np.zeros((30, 4)), available=np.ones((30, 4), bool),
                             robots_estimated=np.zeros((30, 4, 3)))
    c = churn(tr)
    assert sum(handoff_causes(tr).values()) == round(c.handoffs_per_target_minute
                                                     * c.target_minutes)
    # metrics.json carries the same counts
    from frontview.metrics import compute_metrics

    assert compute_metrics(tr).to_dict()["handoff_causes"] == handoff_causes(tr)
