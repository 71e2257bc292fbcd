"""The fast planner against the plain-loop reference of the paper's algorithm.

Every fast path of a planning step (k-d tree pair search, pair screen, batched
and compacted placement, level-wise partition DP, vectorised merge, reduced
assignment problem) must give the plan that ``naive_plan`` computes one pair,
one group and one robot at a time.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.scheduling import Planner, pair_distance_bound
from frontview.scheduling._reference import naive_plan

SPEC = ViewSpec(2.0, 0.4)


def scene(seed, k, m, density, spread, spec=SPEC):
    """K targets at ``density`` neighbours within the pair bound, facing about +y; M robots."""
    rng = np.random.default_rng(seed)
    side = math.sqrt(k * math.pi * pair_distance_bound(spec, 0.5) ** 2 / density)
    targets = np.column_stack([rng.uniform(0, side, (k, 2)), rng.normal(math.pi / 2, spread, k)])
    return rng.uniform(0, side, (m, 2)), targets


def assert_same_plan(fast, ref):
    assert fast.groups == ref.groups
    np.testing.assert_array_equal(fast.assignment, ref.assignment)
    np.testing.assert_allclose(fast.goals, ref.goals, atol=1e-9)
    np.testing.assert_allclose(fast.scores, ref.scores, atol=1e-12)
    np.testing.assert_array_equal(fast.unique, ref.unique)
    assert fast.exact == ref.exact and fast.released == ref.released


@pytest.mark.parametrize("policy", ["greedy", "hungarian"])
@pytest.mark.parametrize(
    ("seed", "k", "m", "density", "spread"),
    [
        (0, 10, 20, 2.0, 0.5),  # sparse: small components, exact partition
        (1, 30, 60, 2.0, 0.5),
        (2, 12, 30, 8.0, 0.2),  # crowded: a component above 8 targets, the scalable merge
        (3, 40, 80, 8.0, 0.2),
        (4, 25, 400, 3.0, 1.0),  # robots far outnumber goals: the reduced assignment
        (5, 30, 12, 4.0, 0.3),  # fewer robots than groups: priority order
    ],
)
def test_planner_equals_the_plain_loop_reference(policy, seed, k, m, density, spread):
    robots, targets = scene(seed, k, m, density, spread)
    fast = Planner(SPEC, assignment=policy).plan(robots, targets)
    assert_same_plan(fast, naive_plan(robots, targets, SPEC, policy=policy))


def test_reference_covers_both_grouping_paths():
    # the cases above must exercise the scalable merge as well as the exact search
    robots, targets = scene(3, 40, 80, 8.0, 0.2)
    assert not naive_plan(robots, targets, SPEC).exact
    robots, targets = scene(1, 30, 60, 2.0, 0.5)
    assert naive_plan(robots, targets, SPEC).exact


@pytest.mark.parametrize(
    "spec",
    [ViewSpec(2.0, 0.4, facing_offset=0.6), ViewSpec(2.0, 0.4, max_range=2.3),
     ViewSpec(0.6, 0.12)],
)
def test_reference_equality_across_view_specs(spec):
    robots, targets = scene(6, 30, 70, 5.0, 0.4, spec)
    for threshold in (0.3, 0.6):
        fast = Planner(spec, threshold=threshold).plan(robots, targets)
        assert_same_plan(fast, naive_plan(robots, targets, spec, threshold=threshold))


def test_reference_hand_case():
    # Paper, first simulation at the moment one camera suffices: two targets 1 m apart
    # facing +y share the camera at (0.5, 1.94) (score 0.97 > 0.5, see test_grouping);
    # robot 0 at (0, 3) is 1.18 m from it, robot 1 at (4, 0) 4.0 m: robot 0 goes.
    plan = naive_plan([[0.0, 3.0], [4.0, 0.0]], [[0, 0, math.pi / 2], [1, 0, math.pi / 2]], SPEC)
    assert plan.groups == ((0, 1),) and plan.assignment.tolist() == [0]
    np.testing.assert_allclose(plan.goals[0], [0.5, 1.93919], atol=1e-5)


def test_reference_rejects_unknown_policy():
    with pytest.raises(ValueError, match=r"naive_plan supports policy 'greedy' or 'hungarian', "
                                         r"got 'energy'"):
        naive_plan([[0.0, 0.0]], [[0.0, 0.0, 0.0]], SPEC, policy="energy")
