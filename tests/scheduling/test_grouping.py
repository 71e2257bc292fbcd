"""Tests of step 2 (target grouping) in frontview.scheduling.grouping."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from frontview import InputShapeError, NonFiniteError, PlanningError, ViewSpec
from frontview.evaluation import evaluate, evaluate_combined
from frontview.placement import grid_search_position, optimal_position, optimal_positions
from frontview.scheduling import EXACT_MAX, group_targets, pair_distance_bound

SPEC = ViewSpec(2.0, 0.4)
HALF_PI = math.pi / 2


# ---------------------------------------------------------------- references


def _set_partitions(items):
    """Every partition of ``items`` (Bell(n) of them), independent of the DP."""
    if not items:
        yield []
        return
    first, rest = items[0], items[1:]
    for part in _set_partitions(rest):
        yield [[first], *part]
        for i in range(len(part)):
            yield [*part[:i], [first, *part[i]], *part[i + 1:]]


def brute_force(targets, spec=SPEC, threshold=0.5):
    """Minimum partition by exhaustive search: every subset placed with the
    un-batched ``optimal_position``, every set partition tried, no pruning.

    Returns the key (number of groups, -sum, -min of scores in 1e-6 units) of the
    best partition, the same order the planner documents (TIE_BREAK).
    """
    k = len(targets)
    feasible, score = {}, {}
    for r in range(1, k + 1):
        for subset in itertools.combinations(range(k), r):
            if r == 1:
                feasible[subset], score[subset] = True, 1.0
                continue
            pl = optimal_position(targets[list(subset)], spec)
            feasible[subset] = pl.unique and pl.score >= threshold
            score[subset] = pl.score
    best = None
    for part in _set_partitions(list(range(k))):
        groups = [tuple(sorted(g)) for g in part]
        if all(feasible[g] for g in groups):
            q = [round(score[g] * 1e6) for g in groups]
            key = (len(groups), -sum(q), -min(q))
            best = key if best is None or key < best else best
    return best


def key_of(grouping):
    q = [round(s * 1e6) for s in grouping.scores]
    return (len(grouping.groups), -sum(q), -min(q))


def random_cluster(rng, k, side, spread):
    """K targets in a side x side square, facing roughly +y (so groups form)."""
    xy = rng.uniform(0.0, side, (k, 2))
    phi = rng.normal(HALF_PI, spread, k)
    return np.column_stack([xy, phi])


def check_valid(grouping, targets, threshold=0.5, spec=SPEC):
    """Partition of all targets; each multi-target group feasible; scores consistent."""
    members = sorted(t for g in grouping.groups for t in g)
    assert members == list(range(len(targets)))
    assert [g[0] for g in grouping.groups] == sorted(g[0] for g in grouping.groups)
    for g, goal, score, unique in zip(
        grouping.groups, grouping.goals, grouping.scores, grouping.unique, strict=True
    ):
        assert list(g) == sorted(g)
        assert score == pytest.approx(evaluate_combined(goal, targets[list(g)], spec), abs=1e-12)
        if len(g) > 1:
            assert unique and score >= threshold


# ------------------------------------------------------------ exactness


@settings(max_examples=25)
@given(
    seed=st.integers(0, 2**32 - 1),
    k=st.integers(2, 7),
    side=st.floats(0.5, 4.0),
    spread=st.floats(0.05, 1.5),
    threshold=st.sampled_from([0.3, 0.5, 0.7]),
)
def test_exact_matches_brute_force(seed, k, side, spread, threshold):
    targets = random_cluster(np.random.default_rng(seed), k, side, spread)
    grouping = group_targets(targets, SPEC, threshold=threshold, method="exact")
    assert grouping.exact
    check_valid(grouping, targets, threshold)
    assert key_of(grouping) == brute_force(targets, threshold=threshold)


@pytest.mark.parametrize("seed", [3, 11])
def test_exact_matches_brute_force_eight_targets(seed):
    # K = 8, the size the issue requires exact: 255 subsets, Bell(8) = 4140 partitions
    targets = random_cluster(np.random.default_rng(seed), 8, 3.0, 0.3)
    grouping = group_targets(targets, SPEC)  # default "auto" is exact up to 8
    assert grouping.exact and grouping.largest_component <= 8
    assert key_of(grouping) == brute_force(targets)


def test_monotonicity_of_placement_scores():
    # the pruning relies on: adding a target never raises the best score (E_k <= 1);
    # checked here on the placement oracle itself, 600 random groups
    rng = np.random.default_rng(7)
    for k in (1, 2, 3, 4):
        base = np.stack([random_cluster(rng, k + 1, 3.0, 0.8) for _ in range(150)])
        if k == 1:
            smaller = np.ones(150)  # a single target scores 1 in closed form
        else:
            smaller = optimal_positions(base[:, :k], SPEC).scores
        larger = optimal_positions(base, SPEC).scores
        assert np.all(larger <= smaller + 1e-12)


# ------------------------------------------------------------ hand cases


def test_side_by_side_pair_shares_one_camera():
    # by symmetry the optimum is at x = 0.5; maximise E(0.5, y)^2 over y independently
    targets = np.array([[0.0, 0.0, HALF_PI], [1.0, 0.0, HALF_PI]])
    res = minimize_scalar(lambda y: -evaluate([0.5, y], targets[0], SPEC), bounds=(0.5, 4.0),
                          method="bounded", options={"xatol": 1e-10})
    grouping = group_targets(targets, SPEC)
    assert grouping.groups == ((0, 1),)
    np.testing.assert_allclose(grouping.goals[0], [0.5, res.x], atol=1e-6)
    assert grouping.scores[0] == pytest.approx(res.fun**2, abs=1e-9)  # 0.9685
    # the same pair with a stricter threshold needs two cameras, each scoring 1
    strict = group_targets(targets, SPEC, threshold=0.99)
    assert strict.groups == ((0,), (1,))
    np.testing.assert_allclose(strict.goals, [[0.0, 2.0], [1.0, 2.0]], atol=1e-12)
    np.testing.assert_allclose(strict.scores, [1.0, 1.0])


def test_facing_pair_is_ambiguous_so_two_cameras():
    # two targets facing each other: the mirror images across the x axis score alike,
    # "no single global maximum" (paper, step 2), whatever the threshold
    targets = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, math.pi]])
    assert not optimal_position(targets, SPEC).unique
    grouping = group_targets(targets, SPEC, threshold=1e-6)
    assert grouping.groups == ((0,), (1,))


def test_far_targets_need_no_placement():
    targets = np.array([[0.0, 0.0, 0.0], [50.0, 0.0, 1.0], [0.0, 50.0, 2.0]])
    grouping = group_targets(targets, SPEC)
    assert grouping.groups == ((0,), (1,), (2,))
    assert grouping.n_placements == 0 and grouping.n_components == 3
    # closed form: d_opt along phi
    np.testing.assert_allclose(grouping.goals[1], [50 + 2 * math.cos(1.0), 2 * math.sin(1.0)])


def test_no_targets():
    grouping = group_targets(np.zeros((0, 3)), SPEC)
    assert grouping.groups == () and grouping.goals.shape == (0, 2) and grouping.exact
    assert len(group_targets([], SPEC)) == 0


def test_singleton_within_short_max_range():
    # max_range 1.5 < d_opt: the best single view is at 1.5 in front,
    # E = exp(-0.5 ((1.5 - 2) / 0.4)^2) = exp(-0.78125)
    spec = ViewSpec(2.0, 0.4, max_range=1.5)
    grouping = group_targets([[0.0, 0.0, 0.0]], spec)
    np.testing.assert_allclose(grouping.goals, [[1.5, 0.0]])
    assert grouping.scores[0] == pytest.approx(math.exp(-0.78125))


def test_tie_break_prefers_larger_score_sum():
    # A, B, C on a line facing +y: AB (1 m apart) and BC (1.3 m) may share a camera,
    # ABC may not at this threshold; {AB, C} and {A, BC} both use 2 cameras and the
    # rule picks the larger sum of scores, i.e. the closer pair AB
    targets = np.array([[0.0, 0.0, HALF_PI], [1.0, 0.0, HALF_PI], [2.3, 0.0, HALF_PI]])
    s_ab = optimal_position(targets[[0, 1]], SPEC).score
    s_bc = optimal_position(targets[[1, 2]], SPEC).score
    s_abc = optimal_position(targets, SPEC).score
    assert s_abc < s_bc < s_ab
    threshold = 0.5 * (s_abc + s_bc)
    grouping = group_targets(targets, SPEC, threshold=threshold)
    assert grouping.groups == ((0, 1), (2,))
    assert key_of(grouping) == brute_force(targets, threshold=threshold)


def test_pair_distance_bound():
    # 2 (d_opt + sigma sqrt(-2 ln 0.5)) = 2 (2 + 0.4 * 1.177410) = 4.941928
    assert pair_distance_bound(SPEC, 0.5) == pytest.approx(4.941928, abs=1e-6)
    assert pair_distance_bound(SPEC, 1.0) == pytest.approx(4.0)
    assert pair_distance_bound(ViewSpec(2.0, 0.4, max_range=1.0), 0.5) == pytest.approx(2.0)


@pytest.mark.parametrize("phis", [(HALF_PI, HALF_PI), (0.0, math.pi), (HALF_PI, -HALF_PI)])
def test_pairs_beyond_the_bound_cannot_reach_the_threshold(phis):
    # independent check of the bound with the grid reference, just past it
    gap = pair_distance_bound(SPEC, 0.5) * 1.001
    targets = np.array([[0.0, 0.0, phis[0]], [gap, 0.0, phis[1]]])
    _, best, _ = grid_search_position(targets, SPEC, spacing=0.05)
    assert best < 0.5


# ------------------------------------------------------------ scalable method


def test_scalable_never_beats_exact_and_gap_is_small():
    # dense clusters of 8 to 11 targets: exact search (limit 12) against the scalable
    # greedy merge, both alone ("greedy") and as "auto" would run it on a cluster
    # larger than its exact_limit
    rng = np.random.default_rng(2024)
    gaps = []
    for _ in range(10):
        targets = random_cluster(rng, int(rng.integers(8, 12)), 3.0, 0.25)
        exact = group_targets(targets, SPEC, method="exact")
        greedy = group_targets(targets, SPEC, method="greedy")
        auto = group_targets(targets, SPEC, exact_limit=4)
        for g in (exact, greedy, auto):
            check_valid(g, targets)
        assert exact.exact and not auto.exact
        assert auto.groups == greedy.groups
        gaps.append(len(greedy) - len(exact))
    assert min(gaps) >= 0  # the exact answer is a minimum
    # measured: one extra group in one of these 10 clusters (mean 0.1); the benchmark
    # measures 200 clusters (frontview bench planning, the "grouping_gap" row)
    assert np.mean(gaps) <= 0.3


def test_large_crowd_uses_scalable_path():
    rng = np.random.default_rng(5)
    targets = random_cluster(rng, 60, 14.0, 0.2)
    grouping = group_targets(targets, SPEC)
    assert not grouping.exact and grouping.largest_component > 8
    check_valid(grouping, targets)
    assert len(grouping) < 60  # some targets share cameras


@settings(max_examples=15)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(1, 25), side=st.floats(1.0, 20.0),
       method=st.sampled_from(["auto", "greedy"]))
def test_grouping_invariants(seed, k, side, method):
    targets = random_cluster(np.random.default_rng(seed), k, side, 0.5)
    grouping = group_targets(targets, SPEC, method=method)
    check_valid(grouping, targets)
    again = group_targets(targets, SPEC, method=method)  # deterministic
    assert again.groups == grouping.groups
    np.testing.assert_array_equal(again.goals, grouping.goals)


@settings(max_examples=10)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(2, 7))
def test_minimum_count_does_not_depend_on_target_order(seed, k):
    rng = np.random.default_rng(seed)
    targets = random_cluster(rng, k, 3.0, 0.4)
    perm = rng.permutation(k)
    a = group_targets(targets, SPEC, method="exact")
    b = group_targets(targets[perm], SPEC, method="exact")
    assert len(a) == len(b)


# ------------------------------------------------------------ validation


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"threshold": -0.1}, r"threshold must be in \(0, 1\], got -0.1"),
        ({"threshold": 0.0}, r"threshold must be in \(0, 1\], got 0.0"),
        ({"threshold": 1.5}, r"threshold must be in \(0, 1\], got 1.5"),
        ({"threshold": float("nan")}, r"threshold must be in \(0, 1\], got nan"),
        ({"threshold": True}, r"threshold must be a number, got True"),
        ({"method": "best"}, r"grouping must be one of auto, exact, greedy, got 'best'"),
        ({"exact_limit": 0}, r"exact_limit must be an int in \[1, 12\], got 0"),
        ({"exact_limit": 13}, r"exact_limit must be an int in \[1, 12\], got 13"),
        ({"exact_limit": 4.0}, r"exact_limit must be an int in \[1, 12\], got 4.0"),
        ({"unique_rtol": 1.0}, r"unique_rtol must be in \[0, 1\), got 1.0"),
    ],
)
def test_bad_options(kwargs, match):
    with pytest.raises(PlanningError, match=match):
        group_targets([[0.0, 0.0, 0.0]], SPEC, **kwargs)


def test_bad_targets():
    with pytest.raises(InputShapeError, match=r"targets must have shape \(K, 3\), got shape"):
        group_targets([[0.0, 0.0]], SPEC)
    with pytest.raises(NonFiniteError, match=r"targets must be finite, got nan at index \(1, 2\)"):
        group_targets([[0.0, 0.0, 0.0], [1.0, 1.0, float("nan")]], SPEC)
    with pytest.raises(InputShapeError, match="targets must be a numeric array"):
        group_targets([[0.0, 0.0, 0.0], [1.0]], SPEC)


def test_exact_method_refuses_huge_clusters():
    targets = random_cluster(np.random.default_rng(0), EXACT_MAX + 8, 1.5, 0.1)
    with pytest.raises(PlanningError, match=r"cluster of \d+ targets exceeds the exact"):
        group_targets(targets, SPEC, method="exact")
