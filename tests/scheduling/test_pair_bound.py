"""Tests of the pair screen of step 2 (frontview.scheduling._pair_bound.may_share).

The screen is a proof: a pair it rules out can never reach the threshold. It is
checked against the placement (the oracle step 2 uses) on random pairs, against
the dense-grid reference on hand-built pairs, and step 2 with the screen must
give exactly what it gives without it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import ViewSpec
from frontview.placement import grid_search_position, optimal_positions
from frontview.scheduling import _oracle, group_targets
from frontview.scheduling._oracle import Oracle, PairTable
from frontview.scheduling._pair_bound import may_share

SPEC = ViewSpec(2.0, 0.4)
HALF_PI = math.pi / 2


def screen(a, b, spec=SPEC, threshold=0.5):
    """may_share for the pairs (a[i], b[i])."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    n = len(a)
    pairs = np.column_stack([np.arange(n), n + np.arange(n)])
    return may_share(np.concatenate([a, b]), pairs, spec, threshold)


def test_one_behind_the_other_is_ruled_out():
    # target 2 stands 3 m in front of target 1, both facing +y: a camera 1.5-2.5 m in front
    # of target 1 is behind target 2. The dense grid confirms the pair scores < 0.5.
    a, b = [0.0, 0.0, HALF_PI], [0.0, 3.0, HALF_PI]
    assert not screen(a, b)[0]
    _, best, _ = grid_search_position(np.array([a, b]), SPEC, spacing=0.05)
    assert best < 0.5


def test_facing_apart_is_ruled_out_and_side_by_side_kept():
    # back to back 2 m apart: each needs the camera on its own side (the pair scores 0.065)
    assert not screen([0.0, 0.0, -HALF_PI], [0.0, 2.0, HALF_PI])[0]
    # side by side 1.5 m apart, facing +y: they share a camera (score 0.87 > 0.5)
    assert screen([0.0, 0.0, HALF_PI], [1.5, 0.0, HALF_PI])[0]
    # facing each other 4 m apart: the camera in the middle scores 1
    assert screen([0.0, 0.0, 0.0], [4.0, 0.0, math.pi])[0]


def test_coincident_targets_are_kept():
    # the angles are undefined for coincident targets: the screen must not decide
    assert screen([1.0, 1.0, 0.3], [1.0, 1.0, 0.3])[0]


def test_threshold_one_only_keeps_what_scores_one():
    # E_1 E_2 = 1 needs r = d_opt and a frontal view of both: only equal poses
    assert not screen([0.0, 0.0, 0.0], [0.2, 0.0, 0.0], threshold=1.0)[0]


def test_max_range_below_the_ring_rules_out_everything():
    # with max_range 1.2 a single target scores at most exp(-0.5 (0.8 / 0.4)^2) = 0.135
    spec = ViewSpec(2.0, 0.4, max_range=1.2)
    assert not screen([0.0, 0.0, 0.0], [0.5, 0.0, 0.0], spec, 0.3)[0]


SPECS = [
    (ViewSpec(2.0, 0.4), 0.5),
    (ViewSpec(2.0, 0.4), 0.8),
    (ViewSpec(2.0, 0.4), 0.05),
    (ViewSpec(1.0, 0.3, facing_offset=0.7), 0.3),
    (ViewSpec(2.0, 0.4, max_range=2.1), 0.5),
    (ViewSpec(0.6, 0.12), 0.5),
    (ViewSpec(2.0, 1.5), 0.5),
]


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), case=st.integers(0, len(SPECS) - 1))
def test_never_rules_out_a_pair_that_reaches_the_threshold(seed, case):
    # 400 random pairs within 2.5 d_opt (some collinear, some nearly coincident);
    # the placement of every pair is the reference
    spec, threshold = SPECS[case]
    rng = np.random.default_rng(seed)
    n, half = 400, 2.5 * spec.d_opt
    a = np.column_stack([rng.uniform(-half, half, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    b = np.column_stack([rng.uniform(-half, half, (n, 2)), rng.uniform(-math.pi, math.pi, n)])
    b[:40, :2] = a[:40, :2] + rng.normal(0.0, 1e-7, (40, 2))
    b[40:80, 1] = a[40:80, 1]
    kept = screen(a, b, spec, threshold)
    scores = optimal_positions(np.stack([a, b], axis=1), spec).scores
    assert not np.any((scores >= threshold) & ~kept)


def crowd(seed, k, side, spread):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(0, side, (k, 2)), rng.normal(HALF_PI, spread, k)])


@pytest.mark.parametrize(("seed", "k", "side", "spread"), [(0, 120, 25.0, 0.2), (1, 80, 30.0, 1.0)])
def test_screened_table_has_the_same_edges(seed, k, side, spread):
    targets = crowd(seed, k, side, spread)
    oracle = Oracle(targets, SPEC, 0.5, 0.05)
    full = PairTable.build(oracle, screen=False)
    fast = PairTable.build(oracle, screen=True)
    assert len(fast.pairs) < len(full.pairs)  # the screen does rule pairs out
    np.testing.assert_array_equal(fast.pairs[fast.edges], full.pairs[full.edges])
    np.testing.assert_allclose(fast.scores[fast.edges], full.scores[full.edges], atol=1e-12)
    np.testing.assert_allclose(fast.goals[fast.edges], full.goals[full.edges], atol=1e-9)
    np.testing.assert_array_equal(fast.unique[fast.edges], full.unique[full.edges])


@pytest.mark.parametrize(("seed", "k", "side"), [(2, 60, 14.0), (3, 40, 20.0)])
def test_grouping_is_the_same_without_the_screen(monkeypatch, seed, k, side):
    targets = crowd(seed, k, side, 0.3)
    fast = group_targets(targets, SPEC)
    monkeypatch.setattr(_oracle._pair_bound, "may_share",
                        lambda t, p, s, th: np.ones(len(p), dtype=bool))
    slow = group_targets(targets, SPEC)
    assert fast.groups == slow.groups
    np.testing.assert_allclose(fast.goals, slow.goals, atol=1e-9)
    np.testing.assert_allclose(fast.scores, slow.scores, atol=1e-12)
    assert fast.n_placements < slow.n_placements
