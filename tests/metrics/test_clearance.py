"""How far a run broke its personal space (frontview.metrics.scores.clearance_breaches)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.errors import ParameterError
from frontview.metrics import ClearanceBreaches, clearance_breaches, compute_metrics
from frontview.metrics import scores as scores_module
from frontview.metrics.scores import min_target_distance
from frontview.sim.trace import _example_trace


def _trace(robot_x, *, t=None, available=None, present=None, space=0.5):
    """One target standing at the origin, robots at ``robot_x`` ``(T, M)`` on the x axis."""
    x = np.asarray(robot_x, dtype=float)
    n, m = x.shape
    robots = np.zeros((n, m, 4))
    robots[..., 0] = x
    here = np.ones((n, 1), dtype=bool) if present is None else np.asarray(present)
    targets = np.where(here[..., None], 0.0, np.nan) * np.ones((n, 1, 3))  # absent: NaN
    t = np.arange(n) * 0.1 if t is None else np.asarray(t, dtype=float)
    return dataclasses.replace(
        _example_trace(), t=t, robots=robots, targets=targets, goals=np.zeros((n, m, 2)),
        observer=np.full((n, 1), -1, dtype=np.int64), camera_eval=np.zeros((n, m)),
        target_eval=np.zeros((n, 1)), single_camera_best=np.zeros(n),
        single_camera_goal=np.zeros((n, 2)), energy=np.zeros((n, m)),
        distance=np.zeros((n, m)),
        available=np.ones((n, m), dtype=bool) if available is None else np.asarray(available),
        active=here, robots_estimated=robots[..., :3].copy(),
        targets_estimated=targets.copy(), plan_times=np.zeros(1), meta={"personal_space": space})


def test_breaches_by_hand():
    # robot 0: 0.6, 0.4, 0.45, 0.7, 0.3 -> inside at samples 1, 2 and 4: two onsets,
    # 0.1 + 0.1 + 0 s (each sample weighs the 0.1 s to the next; the last nothing);
    # robot 1 keeps 0.5 exactly (the clearance itself is allowed)
    tr = _trace([[0.6, 0.5], [0.4, 0.5], [0.45, 0.5], [0.7, 0.5], [0.3, 0.5]])
    assert clearance_breaches(tr) == ClearanceBreaches(robots=1, onsets=2, seconds=0.2)
    m = compute_metrics(tr)
    assert (m.breach_robots, m.breach_seconds) == (1, 0.2)
    assert m.min_target_distance == pytest.approx(0.3)
    assert m.to_dict()["breach_robots"] == 1


def test_uneven_samples_weigh_the_time_to_the_next():
    tr = _trace([[0.4], [0.4], [0.6]], t=[0.0, 0.5, 2.0])
    assert clearance_breaches(tr) == ClearanceBreaches(1, 1, 2.0)


def test_dead_robots_and_absent_targets_do_not_count():
    x = [[0.1, 0.1], [0.1, 0.1], [0.1, 0.1]]
    dead = np.array([[True, False], [True, False], [True, False]])
    assert clearance_breaches(_trace(x, available=dead)) == ClearanceBreaches(1, 1, 0.2)
    gone = np.array([[False], [True], [False]])
    assert clearance_breaches(_trace(x, present=gone)) == ClearanceBreaches(2, 2, 0.2)
    assert clearance_breaches(_trace(x, present=np.zeros((3, 1), dtype=bool))) == (
        ClearanceBreaches(0, 0, 0.0))


def test_personal_space_off_gives_none_and_an_explicit_clearance_overrides_it():
    tr = _trace([[0.3], [0.3]], space=0.0)
    assert clearance_breaches(tr) is None
    m = compute_metrics(tr)
    assert m.breach_robots is None and m.breach_seconds is None
    assert clearance_breaches(tr, 0.5) == ClearanceBreaches(1, 1, 0.1)
    assert clearance_breaches(tr, 0.2) == ClearanceBreaches(0, 0, 0.0)


@pytest.mark.parametrize("space", [-0.1, math.nan, math.inf])
def test_a_bad_clearance_is_refused(space):
    with pytest.raises(ParameterError, match="clearance_breaches space"):
        clearance_breaches(_trace([[0.3]]), space)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.lists(st.floats(0.0, 2.0), min_size=3, max_size=3), min_size=1,
                max_size=12), st.floats(0.05, 1.5))
def test_breaches_agree_with_the_least_distance(rows, space):
    tr = _trace(rows, space=space)
    found = clearance_breaches(tr)
    least = min_target_distance(tr)
    assert (found.robots > 0) == (least < space)
    assert found.onsets >= found.robots
    assert 0.0 <= found.seconds <= 3 * (tr.t[-1] - tr.t[0]) + 1e-9


def test_the_blocks_give_what_one_block_gives(monkeypatch):
    rng = np.random.default_rng(3)
    tr = _trace(rng.uniform(0.0, 1.0, (50, 7)))
    whole = clearance_breaches(tr)
    monkeypatch.setattr(scores_module, "_CHUNK", 8)  # one sample per block
    assert clearance_breaches(tr) == whole
    assert min_target_distance(tr) == float(np.abs(tr.robots[..., 0]).min())
