"""Tests of the step-3 policies in frontview.scheduling.assignment."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import PlanningError
from frontview.errors import UnknownNameError
from frontview.scheduling.assignment import (
    AssignmentProblem,
    AssignmentRule,
    EnergyRule,
    apply_hysteresis,
    assignment_rule_names,
    greedy_match,
    make_assignment_rule,
    optimal_match,
    register_assignment_rule,
)


def sequential_greedy(cost):
    """Reference: sort every pair by (cost, row, column), take it if both are free."""
    n, g = cost.shape
    out = np.full(g, -1)
    used = np.zeros(n, dtype=bool)
    for _, r, j in sorted((cost[r, j], r, j) for r in range(n) for j in range(g)):
        if not used[r] and out[j] < 0:
            out[j], used[r] = r, True
    return out


def brute_min_total(cost):
    """Reference: the least total over every injective choice of rows."""
    n, g = cost.shape
    return min(sum(cost[r, j] for j, r in enumerate(rows))
               for rows in itertools.permutations(range(n), g))


def problem(distances, energy=None, incumbent=None, **kw):
    d = np.asarray(distances, dtype=float)
    return AssignmentProblem(
        distances=d,
        energy_used=np.zeros(d.shape[0]) if energy is None else energy,
        incumbent=np.full(d.shape[1], -1) if incumbent is None else incumbent,
        **kw,
    )


cost_matrices = st.integers(1, 6).flatmap(
    lambda g: st.integers(g, 7).flatmap(
        lambda n: st.lists(st.integers(0, 6), min_size=n * g, max_size=n * g).map(
            lambda v: np.asarray(v, dtype=float).reshape(n, g)
        )
    )
)


# ------------------------------------------------------------ greedy


def test_greedy_conflict_rule_of_the_paper():
    # robot 0 is the closest to both goals (1.0 and 0.5): it takes the nearer goal 1,
    # goal 0 goes to its next closest robot, robot 2 (1.5 < 2.0)
    d = np.array([[1.0, 0.5], [2.0, 3.0], [1.5, 4.0]])
    np.testing.assert_array_equal(greedy_match(d), [2, 0])
    np.testing.assert_array_equal(make_assignment_rule("greedy").assign(problem(d)), [2, 0])


@settings(max_examples=60)
@given(cost=cost_matrices)
def test_greedy_equals_sequential_reference(cost):
    # small integer costs make many ties: the tie rule (row, then column) must agree
    np.testing.assert_array_equal(greedy_match(cost), sequential_greedy(cost))


def test_greedy_is_not_optimal_but_hungarian_is():
    # greedy pays 0.5 + 2.0, the optimum 1.0 + 1.0
    d = np.array([[1.0, 0.5], [2.0, 1.0]])
    g, h = greedy_match(d), optimal_match(d)
    assert d[g, [0, 1]].sum() == pytest.approx(2.5)
    assert d[h, [0, 1]].sum() == pytest.approx(2.0)


# ------------------------------------------------------------ hungarian


@settings(max_examples=40)
@given(cost=cost_matrices, real=st.booleans())
def test_hungarian_is_optimal_against_brute_force(cost, real):
    if real:
        cost = cost + np.random.default_rng(int(cost.sum())).uniform(0, 0.5, cost.shape)
    rows = make_assignment_rule("hungarian").assign(problem(cost))
    assert len(set(rows.tolist())) == cost.shape[1]
    assert cost[rows, np.arange(cost.shape[1])].sum() == pytest.approx(brute_min_total(cost))


# ------------------------------------------------------------ energy


def test_energy_policy_hand_values():
    # cost = distance + weight * (energy - min energy)
    d = [[1.0, 3.0], [2.0, 2.5], [4.0, 4.0]]
    e = np.array([5.0, 1.0, 1.0])
    p = problem(d, energy=e)
    np.testing.assert_allclose(EnergyRule(weight=0.5).cost(p), [[3.0, 5.0], [2.0, 2.5],
                                                                   [4.0, 4.0]])
    # totals: (0->0, 1->1) 3 + 2.5 = 5.5; (1->0, 2->1) 2 + 4 = 6; (1->0, 0->1) 2 + 5 = 7
    np.testing.assert_array_equal(EnergyRule(weight=0.5).assign(p), [0, 1])
    # heavier charge: robot 0 costs 1 + 8 = 9; (1->0, 2->1) 2 + 4 = 6 wins
    np.testing.assert_array_equal(EnergyRule(weight=2.0).assign(p), [1, 2])


def test_energy_policy_without_weight_is_hungarian():
    rng = np.random.default_rng(0)
    d = rng.uniform(0, 5, (7, 4))
    p = problem(d, energy=rng.uniform(0, 10, 7))
    np.testing.assert_array_equal(EnergyRule(weight=0.0).assign(p), optimal_match(d))


# ------------------------------------------------------------ hysteresis


def test_apply_hysteresis_hand_value():
    # incumbent cost 4 -> (1 - 0.25) * 4 - 0.5 = 2.5; other entries untouched
    p = problem([[1.0, 2.0], [3.0, 4.0]], incumbent=np.array([-1, 1]), hysteresis=0.25,
                hysteresis_distance=0.5)
    np.testing.assert_allclose(apply_hysteresis(p.distances, p), [[1.0, 2.0], [3.0, 2.5]])


@pytest.mark.parametrize("name", ["greedy", "hungarian", "energy"])
def test_incumbent_keeps_goal_within_margin(name):
    policy = make_assignment_rule(name)
    # incumbent robot 1 at 1.1 m, challenger robot 0 at 1.0 m: 0.8 * 1.1 = 0.88 < 1.0
    keep = problem([[1.0], [1.1]], incumbent=np.array([1]), hysteresis=0.2)
    np.testing.assert_array_equal(policy.assign(keep), [1])
    # challenger at 0.85 m saves more than the margin: 0.85 < 0.88
    switch = problem([[0.85], [1.1]], incumbent=np.array([1]), hysteresis=0.2)
    np.testing.assert_array_equal(policy.assign(switch), [0])
    # without hysteresis the nearer robot always wins
    np.testing.assert_array_equal(policy.assign(problem([[1.0], [1.1]])), [0])


# ------------------------------------------------------------ conformance


def check_policy(policy: AssignmentRule, rng: np.random.Generator) -> None:
    """Every registered policy must pass this (in the manner of Gymnasium's env_checker)."""
    assert policy.name in assignment_rule_names()
    assert make_assignment_rule(policy.name).name == policy.name
    # no goals: nothing to do
    assert policy.assign(problem(np.zeros((3, 0)))).shape == (0,)
    for n, g in [(1, 1), (4, 4), (9, 3), (30, 12)]:
        d = rng.uniform(0.0, 10.0, (n, g))
        e = rng.uniform(0.0, 5.0, n)
        inc = np.full(g, -1)
        inc[: g // 2] = rng.permutation(n)[: g // 2]
        p = problem(d, energy=e, incumbent=inc, hysteresis=0.2, hysteresis_distance=0.1)
        rows = policy.assign(p)
        assert rows.shape == (g,) and rows.dtype == np.int64
        assert np.all((rows >= 0) & (rows < n))
        assert np.unique(rows).size == g  # one robot per goal
        np.testing.assert_array_equal(policy.assign(p), rows)  # deterministic
    # all robots equally placed and rested: every incumbent keeps its goal
    inc = np.array([2, 0, -1])
    rows = policy.assign(problem(np.ones((4, 3)), incumbent=inc, hysteresis=0.2))
    np.testing.assert_array_equal(rows[:2], [2, 0])
    # a robot standing on a goal gets it when nothing else is at stake
    d = np.full((3, 1), 5.0)
    d[1, 0] = 0.0
    np.testing.assert_array_equal(policy.assign(problem(d)), [1])


@pytest.mark.parametrize("name", assignment_rule_names())
def test_policy_conformance(name):
    check_policy(make_assignment_rule(name), np.random.default_rng(42))


def test_registry_lists_the_three_policies():
    assert assignment_rule_names() == ("energy", "greedy", "hungarian")


# ------------------------------------------------------------ errors


def test_unknown_policy_lists_valid_names():
    with pytest.raises(UnknownNameError, match=r"unknown assignment rule 'closest' "
                                               r"\(choose from energy, greedy, hungarian\)"):
        make_assignment_rule("closest")
    with pytest.raises(UnknownNameError, match=r"unknown assignment rule 'hungarain'; "
                                               r"did you mean 'hungarian'\? \(choose from"):
        make_assignment_rule("hungarain")


def test_unknown_policy_option():
    with pytest.raises(PlanningError, match=r"assignment rule 'energy': .*'w'"):
        make_assignment_rule("energy", w=1.0)


@pytest.mark.parametrize("weight", [-1.0, float("nan"), "1"])
def test_energy_weight_validation(weight):
    with pytest.raises(PlanningError, match=r"EnergyRule.weight must be >= 0, got"):
        EnergyRule(weight=weight)


def test_register_rejects_duplicate_names():
    @dataclass(frozen=True)
    class Copy(AssignmentRule):
        name = "greedy"

        def match(self, cost):
            return greedy_match(cost)

    with pytest.raises(ValueError,
                       match=r"an assignment rule named 'greedy' is already registered"):
        register_assignment_rule(Copy)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"distances": np.ones((2, 3))}, r"distances must have shape \(n, G\) with n >= G"),
        ({"distances": np.ones(3)}, r"distances must have shape \(n, G\) with n >= G"),
        ({"distances": [[np.nan]]}, r"distances must be finite and >= 0"),
        ({"distances": [[-1.0]]}, r"distances must be finite and >= 0"),
        ({"energy_used": [0.0, 0.0]}, r"energy_used must be finite with shape \(1,\)"),
        ({"incumbent": [0, 0]}, r"incumbent must have shape \(1,\)"),
        ({"incumbent": [3]}, r"incumbent must hold distinct rows < 1 or -1, got \[3\]"),
        ({"hysteresis": 1.0}, r"hysteresis must be in \[0, 1\), got 1.0"),
        ({"hysteresis_distance": -0.1}, r"hysteresis_distance must be >= 0, got -0.1"),
    ],
)
def test_problem_validation(kwargs, match):
    base = {"distances": [[1.0]], "energy_used": [0.0], "incumbent": [-1]}
    base.update(kwargs)
    with pytest.raises(PlanningError, match=match):
        AssignmentProblem(**base)


def test_duplicate_incumbent_rows_rejected():
    with pytest.raises(PlanningError, match=r"distinct rows < 3 or -1, got \[1, 1\]"):
        problem(np.ones((3, 2)), incumbent=np.array([1, 1]))
