"""Large placement batches climb compiled: the same plans as the numpy ascent, to rounding."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.scheduling import Planner, _oracle
from frontview.world import _kernels

pytest.importorskip("numba")

SPEC = ViewSpec(2.0, 0.4)


def _crowd(seed: int, k: int = 200, side: float = 56.0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)  # 1 target per 16 m^2, as the dense bench
    targets = np.column_stack([rng.uniform(0, side, (k, 2)), rng.uniform(-np.pi, np.pi, k)])
    return rng.uniform(0, side, (2 * k, 2)), targets


@pytest.mark.parametrize("seed", [0, 1])
def test_a_dense_crowd_plans_the_same_groups_with_the_compiled_climb(seed, monkeypatch):
    robots, targets = _crowd(seed)
    calls = []
    original = _oracle._optimal_positions_compiled

    def counted(*args, **kwargs):
        calls.append(len(args[0]))
        return original(*args, **kwargs)

    monkeypatch.setattr(_oracle, "_optimal_positions_compiled", counted)
    fast = Planner(SPEC).plan(robots, targets)
    assert calls and min(calls) >= _oracle.COMPILED_BATCH  # large batches went compiled
    before = _kernels.use_kernels(False)
    try:
        slow = Planner(SPEC).plan(robots, targets)
    finally:
        _kernels.use_kernels(before)
    assert fast.groups == slow.groups
    np.testing.assert_array_equal(fast.assignment, slow.assignment)
    np.testing.assert_allclose(fast.goals, slow.goals, rtol=0, atol=1e-6)
    np.testing.assert_allclose(fast.scores, slow.scores, rtol=0, atol=1e-12)


def test_small_batches_keep_the_numpy_ascent(monkeypatch):
    # a few targets (the paper's scenes): never the compiled climb, so traces stay bit for bit
    monkeypatch.setattr(_oracle, "_optimal_positions_compiled", None)  # would fail if called
    robots, targets = _crowd(0, k=6, side=6.0)
    plan = Planner(SPEC).plan(robots, targets)
    assert len(plan.groups) >= 1
