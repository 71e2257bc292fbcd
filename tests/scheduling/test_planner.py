"""Tests of frontview.scheduling.Planner (the Section IV.B scheduler)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import InputShapeError, NonFiniteError, PlanningError, ViewSpec
from frontview.evaluation import evaluate_combined
from frontview.placement import optimal_position
from frontview.scheduling import EnergyRule, Plan, Planner, assignment_rule_names

SPEC = ViewSpec(2.0, 0.4)
UP = math.pi / 2
PAIR = [[0.0, 0.0, UP], [1.0, 0.0, UP]]  # side by side facing +y: one camera, E = 0.9685


# ------------------------------------------------------------ the paper's scenario


def test_one_camera_when_good_enough_and_the_other_released():
    # paper, first simulation after 5 s: one camera can watch both objects, the
    # closest camera takes them and the other is released and stopped
    planner = Planner(SPEC, threshold=0.5)
    goal = optimal_position(PAIR, SPEC).position  # (0.5, 1.94)
    robots = [[6.0, 6.0], goal + np.array([0.3, 0.4])]
    plan = planner.plan(robots, PAIR)
    assert plan.groups == ((0, 1),)
    np.testing.assert_allclose(plan.goals[0], goal, atol=1e-9)
    np.testing.assert_array_equal(plan.assignment, [1])
    assert plan.released == (0,) and plan.unobserved == ()
    np.testing.assert_array_equal(plan.observer(), [1, 1])


def test_two_cameras_while_one_view_is_not_good_enough():
    # paper, first 5 s: the single-camera view of both objects scores below 0.5, so each
    # object gets its own camera, each served by the robot nearest its goal
    targets = np.array([[0.0, 0.0, UP], [2.5, 0.0, 0.0]])
    assert optimal_position(targets, SPEC).score < 0.5
    plan = Planner(SPEC, threshold=0.5).plan([[4.4, 0.3], [0.1, 1.8]], targets)
    assert plan.groups == ((0,), (1,))
    np.testing.assert_allclose(plan.goals, [[0.0, 2.0], [4.5, 0.0]], atol=1e-12)
    np.testing.assert_array_equal(plan.assignment, [1, 0])
    assert plan.released == ()


# ------------------------------------------------------------ edge cases


def test_no_targets_releases_every_robot():
    plan = Planner(SPEC).plan([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]], np.zeros((0, 3)))
    assert plan.groups == () and plan.goals.shape == (0, 2) and plan.assignment.shape == (0,)
    assert plan.released == (0, 1, 2) and plan.unobserved == ()
    assert np.isnan(plan.robot_goals()).all() and plan.robot_goals().shape == (3, 2)
    assert plan.observer().shape == (0,)
    assert Planner(SPEC).plan([[0.0, 0.0]], []).released == (0,)


def test_no_robots_leaves_everything_unobserved():
    plan = Planner(SPEC).plan(np.zeros((0, 2)), [*PAIR, [30.0, 0.0, 0.0]])
    assert len(plan.groups) == 2 and plan.released == ()
    np.testing.assert_array_equal(plan.assignment, [-1, -1])
    assert plan.unobserved == (0, 1, 2)


def test_extra_robot_columns_are_ignored():
    robots = np.array([[0.0, 3.0, 1.0, 0.2], [9.0, 9.0, 0.0, 0.0]])
    a = Planner(SPEC).plan(robots, PAIR)
    b = Planner(SPEC).plan(robots[:, :2], PAIR)
    np.testing.assert_array_equal(a.assignment, b.assignment)


# ------------------------------------------------------------ short of robots


def three_groups():
    # groups (0, 1) [2 targets, E = 0.97], (2,) and (3,) [1 target each, E = 1]
    return np.array([*PAIR, [20.0, 0.0, UP], [40.0, 0.0, UP]])


def test_fewer_robots_than_groups_priority():
    targets = three_groups()
    # one robot, standing right at target 3's goal: it still serves the pair (more targets)
    plan = Planner(SPEC).plan([[40.0, 2.0]], targets)
    assert plan.groups == ((0, 1), (2,), (3,))
    np.testing.assert_array_equal(plan.assignment, [0, -1, -1])
    assert plan.unobserved == (2, 3) and plan.released == ()
    # two robots: the pair, then (2,) before (3,) (equal size and score, lower index)
    plan = Planner(SPEC).plan([[40.0, 2.0], [41.0, 2.0]], targets)
    np.testing.assert_array_equal(plan.assignment >= 0, [True, True, False])
    assert plan.unobserved == (3,)


def test_shortage_prefers_higher_score_among_equal_sizes():
    # pair A (1 m apart) scores above pair B (1.5 m apart); one robot, nearer to B
    b = [[30.0, 0.0, UP], [31.5, 0.0, UP]]
    targets = np.array([*PAIR, *b])
    assert optimal_position(PAIR, SPEC).score > optimal_position(b, SPEC).score
    plan = Planner(SPEC).plan([[30.7, 2.0]], targets)
    assert plan.groups == ((0, 1), (2, 3))
    np.testing.assert_array_equal(plan.assignment, [0, -1])
    assert plan.unobserved == (2, 3)


def test_unavailable_robots_are_never_assigned():
    goal = optimal_position(PAIR, SPEC).position
    robots = [goal, goal + np.array([5.0, 0.0]), goal + np.array([9.0, 0.0])]
    plan = Planner(SPEC).plan(robots, PAIR, available=[False, True, True])
    np.testing.assert_array_equal(plan.assignment, [1])
    assert plan.released == (0, 2)
    plan = Planner(SPEC).plan(robots, PAIR, available=np.zeros(3, dtype=bool))
    np.testing.assert_array_equal(plan.assignment, [-1])
    assert plan.unobserved == (0, 1) and plan.released == (0, 1, 2)


# ------------------------------------------------------------ hysteresis


def test_incumbent_keeps_its_group_within_the_margin():
    target = [[0.0, 0.0, UP]]  # goal (0, 2)
    robots = np.array([[0.0, 3.0], [0.0, 3.1]])  # 1.0 m and 1.1 m from the goal
    planner = Planner(SPEC, hysteresis=0.2)
    first = planner.plan(robots, target)
    np.testing.assert_array_equal(first.assignment, [0])
    # now robot 1 is closer (0.9 m vs 1.0 m) but within 20 %: robot 0 keeps the target
    robots = np.array([[0.0, 3.0], [0.0, 2.9]])
    np.testing.assert_array_equal(planner.plan(robots, target, previous=first).assignment, [0])
    # robot 1 at 0.75 m saves more than 0.2 * 1.0: it takes over
    robots = np.array([[0.0, 3.0], [0.0, 2.75]])
    np.testing.assert_array_equal(planner.plan(robots, target, previous=first).assignment, [1])
    # an absolute margin of 0.3 m protects the incumbent again: 0.8 * 1.0 - 0.3 = 0.5 < 0.75
    sticky = Planner(SPEC, hysteresis=0.2, hysteresis_distance=0.3)
    np.testing.assert_array_equal(sticky.plan(robots, target, previous=first).assignment, [0])


@pytest.mark.parametrize("name", assignment_rule_names())
def test_hysteresis_stops_chatter(name):
    # two robots 1 m either side of the goal; the target estimate jitters by +-5 cm
    # along the line between them, so without hysteresis the nearer robot alternates
    rng = np.random.default_rng(1)
    robots = np.array([[-1.0, 2.0], [1.0, 2.0]])
    jitter = 0.05 * np.where(np.arange(40) % 2 == 0, 1.0, -1.0) + rng.normal(0, 0.01, 40)

    def switches(hysteresis):
        planner = Planner(SPEC, assignment=name, hysteresis=hysteresis)
        plan, who = None, []
        for dx in jitter:
            plan = planner.plan(robots, [[dx, 0.0, UP]], previous=plan)
            who.append(int(plan.assignment[0]))
        return int(np.count_nonzero(np.diff(who)))

    assert switches(0.0) >= 30
    assert switches(0.2) == 0


def test_previous_plan_with_other_targets_is_tolerated():
    # targets 0 and 1 were a group served by robot 2; target 5 no longer exists
    previous = Plan(groups=((0, 1), (2,), (3, 4, 5)), goals=np.zeros((3, 2)), scores=[1, 1, 1],
                    unique=[True] * 3, assignment=[2, -1, 7], n_robots=8, n_targets=6)
    robots = np.array([[0.5, 2.5], [0.5, 2.4], [0.5, 2.45]])  # robot 7 no longer exists
    plan = Planner(SPEC).plan(robots, PAIR, previous=previous)
    np.testing.assert_array_equal(plan.assignment, [2])  # 0.8 * 0.51 < 0.46


# ------------------------------------------------------------ energy


def test_energy_policy_spreads_the_work():
    # a static target (goal (0, 2)) and four robots; each step the assigned robot moves
    # to the goal (spending its distance) and observes (spending 1): the paper's concern
    # is that "closest robot" keeps one robot working until its battery dies
    start = np.array([[3.0, 2.0], [-3.5, 2.0], [0.0, 5.2], [0.0, -1.5]])  # 3, 3.5, 3.2, 3.5 m

    def run(planner):
        robots, energy, plan = start.copy(), np.zeros(4), None
        for _ in range(40):
            plan = planner.plan(robots, [[0.0, 0.0, UP]], energy_used=energy, previous=plan)
            r = int(plan.assignment[0])
            energy[r] += 1.0 + float(np.hypot(*(plan.goals[0] - robots[r])))
            robots[r] = plan.goals[0]
        return energy

    greedy = run(Planner(SPEC, assignment="greedy"))
    spread = run(Planner(SPEC, assignment=EnergyRule(weight=1.0)))
    assert np.count_nonzero(greedy) == 1  # robot 0, the nearest, does everything:
    assert greedy[0] == pytest.approx(3.0 + 40.0)  # 3 m once, then 40 observations
    assert np.count_nonzero(spread) == 4
    assert spread.max() < 0.5 * greedy.max()


# ------------------------------------------------------------ invariants


@settings(max_examples=40)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=st.integers(0, 12),
    k=st.integers(0, 10),
    policy=st.sampled_from(assignment_rule_names()),
)
def test_plan_invariants(seed, m, k, policy):
    rng = np.random.default_rng(seed)
    robots = rng.uniform(0, 15, (m, 2))
    targets = np.column_stack([rng.uniform(0, 15, (k, 2)), rng.normal(UP, 0.5, k)])
    available = rng.random(m) < 0.7
    planner = Planner(SPEC, assignment=policy)
    plan = planner.plan(robots, targets, available=available,
                        energy_used=rng.uniform(0, 3, m))
    served = plan.assignment[plan.assignment >= 0]
    assert np.unique(served).size == served.size
    assert np.all(available[served])
    assert served.size == min(len(plan.groups), int(available.sum()))
    assert set(plan.released) == set(range(m)) - set(served.tolist())
    observer = plan.observer()
    assert plan.unobserved == tuple(np.flatnonzero(observer < 0).tolist())
    for g, goal, score, robot in zip(plan.groups, plan.goals, plan.scores, plan.assignment,
                                     strict=True):
        assert score == pytest.approx(evaluate_combined(goal, targets[list(g)], SPEC))
        assert np.all(observer[list(g)] == robot)
        if robot >= 0:
            np.testing.assert_array_equal(plan.robot_goals()[robot], goal)
    # shortage priority: no unserved group outranks a served one (size, then score)
    rank = [(len(g), s) for g, s in zip(plan.groups, plan.scores, strict=True)]
    unserved = [r for r, a in zip(rank, plan.assignment, strict=True) if a < 0]
    if unserved and served.size:
        assert max(unserved) <= min(r for r, a in zip(rank, plan.assignment, strict=True)
                                    if a >= 0)


def test_same_input_same_plan():
    rng = np.random.default_rng(3)
    robots = rng.uniform(0, 20, (30, 2))
    targets = np.column_stack([rng.uniform(0, 20, (25, 2)), rng.normal(UP, 0.4, 25)])
    for name in assignment_rule_names():
        a = Planner(SPEC, assignment=name).plan(robots, targets)
        b = Planner(SPEC, assignment=name).plan(robots, targets)
        assert a.groups == b.groups
        np.testing.assert_array_equal(a.assignment, b.assignment)
        np.testing.assert_array_equal(a.goals, b.goals)


def test_hungarian_never_travels_more_than_greedy():
    rng = np.random.default_rng(8)
    for _ in range(5):
        robots = rng.uniform(0, 20, (12, 2))
        targets = np.column_stack([rng.uniform(0, 20, (10, 2)), rng.uniform(-3, 3, 10)])

        def travel(plan, robots=robots):
            return float(np.nansum(np.hypot(*(plan.robot_goals() - robots).T)))

        g = Planner(SPEC, assignment="greedy").plan(robots, targets)
        h = Planner(SPEC, assignment="hungarian").plan(robots, targets)
        assert travel(h) <= travel(g) + 1e-9


# ------------------------------------------------------------ validation


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"threshold": -0.5}, r"Planner.threshold must be in \(0, 1\], got -0.5"),
        ({"hysteresis": 1.0}, r"Planner.hysteresis must be in \[0, 1\), got 1.0"),
        ({"hysteresis": -0.1}, r"Planner.hysteresis must be in \[0, 1\), got -0.1"),
        ({"hysteresis_distance": -1.0}, r"Planner.hysteresis_distance must be >= 0, got -1.0"),
        ({"assignment": "nearest"},
         r"Planner.assignment: unknown assignment rule 'nearest' "
         r"\(choose from energy, greedy, hungarian\)"),
        ({"assignment": 3}, r"Planner.assignment must be a policy name or an AssignmentRule"),
        ({"grouping": "fast"}, r"Planner.grouping must be one of auto, exact, greedy"),
        ({"exact_limit": 20}, r"Planner.exact_limit must be an int in \[1, 12\], got 20"),
    ],
)
def test_planner_options_validation(kwargs, match):
    with pytest.raises(PlanningError, match=match):
        Planner(SPEC, **kwargs)


def test_planner_needs_a_viewspec():
    with pytest.raises(PlanningError, match=r"Planner.spec must be a ViewSpec, got \(2.0, 0.4\)"):
        Planner((2.0, 0.4))  # type: ignore[arg-type]


def test_planner_is_frozen():
    planner = Planner(SPEC)
    with pytest.raises(AttributeError):
        planner.threshold = 0.9  # type: ignore[misc]


@pytest.mark.parametrize(
    ("robots", "targets", "kwargs", "error", "match"),
    [
        ([[0.0], [1.0]], PAIR, {}, InputShapeError,
         r"robots must have shape \(M, >=2\), got shape \(2, 1\)"),
        ([[0.0, 0.0], [np.nan, 1.0]], PAIR, {}, NonFiniteError,
         r"robots must be finite, got nan at index \(1, 0\)"),
        ([[0.0, 0.0], [1.0]], PAIR, {}, InputShapeError, r"robots must be a numeric array"),
        ([[0.0, 0.0]], [[0.0, 0.0]], {}, InputShapeError,
         r"targets must have shape \(K, 3\), got shape \(1, 2\)"),
        ([[0.0, 0.0]], [[0.0, 0.0, np.inf]], {}, NonFiniteError, r"targets must be finite"),
        ([[0.0, 0.0]], PAIR, {"available": [True, False]}, InputShapeError,
         r"available must have shape \(1,\) \(one flag per robot\), got shape \(2,\)"),
        ([[0.0, 0.0]], PAIR, {"available": [0.5]}, PlanningError,
         r"available must hold booleans, got \[0.5\]"),
        ([[0.0, 0.0]], PAIR, {"energy_used": [1.0, 2.0]}, InputShapeError,
         r"energy_used must have shape \(1,\) \(one value per robot\), got shape \(2,\)"),
        ([[0.0, 0.0]], PAIR, {"energy_used": [-1.0]}, PlanningError,
         r"energy_used must be finite and >= 0, got -1.0 at index 0"),
        ([[0.0, 0.0]], PAIR, {"energy_used": [np.nan]}, PlanningError,
         r"energy_used must be finite and >= 0, got nan at index 0"),
        ([[0.0, 0.0]], PAIR, {"previous": {"groups": []}}, PlanningError,
         r"previous must be a Plan or None, got dict"),
    ],
)
def test_plan_input_validation(robots, targets, kwargs, error, match):
    with pytest.raises(error, match=match):
        Planner(SPEC).plan(robots, targets, **kwargs)


def test_integer_availability_flags_are_accepted():
    plan = Planner(SPEC).plan([[0.0, 3.0], [9.0, 9.0]], PAIR, available=[0, 1])
    np.testing.assert_array_equal(plan.assignment, [1])


def _overlap_by_hand(groups, before, k):
    return np.array([[float(len({t for t in a if t < k} & set(b))) for b in before]
                     for a in groups]).reshape(len(groups), len(before))


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.integers(1, 12), st.integers(0, 2**32 - 1), st.booleans())
def test_group_overlap_counts_shared_targets(k, k_before, seed, partition):
    from frontview.scheduling.planner import _overlap

    rng = np.random.default_rng(seed)

    def grouping(n):
        if partition:  # step 2's output: every target in one group
            labels = rng.integers(0, max(1, n // 2), n)
            return tuple(tuple(np.flatnonzero(labels == g).tolist()) for g in np.unique(labels))
        # any groups, a target possibly in several (the sparse product)
        return tuple(tuple(sorted(set(rng.integers(0, n, rng.integers(1, 4)).tolist())))
                     for _ in range(rng.integers(1, 6)))

    groups, before = grouping(k), grouping(k_before)
    got = _overlap(groups, before, k)
    np.testing.assert_array_equal(got, _overlap_by_hand(groups, before, k))
    assert got.dtype == np.float64
