"""Step 3 on the robots near the goals (assign_nearby) against the full problem."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.scheduling.assignment import (
    AssignmentProblem,
    assign_nearby,
    distance_matrix,
    make_assignment_rule,
    nearby,
)


def full_answer(policy, robots, goals, energy, incumbent, hysteresis=0.2, distance=0.0):
    problem = AssignmentProblem(distances=distance_matrix(robots, goals), energy_used=energy,
                                incumbent=incumbent, hysteresis=hysteresis,
                                hysteresis_distance=distance)
    return make_assignment_rule(policy).assign(problem)


@pytest.fixture
def proofs(monkeypatch):
    """Record the outcome of every proof attempt."""
    seen = []
    for name in ("_greedy_proof", "_optimal_proof"):
        original = getattr(nearby, name)

        def spy(*args, _original=original, _name=name):
            result = _original(*args)
            seen.append((_name, result))
            return result

        monkeypatch.setattr(nearby, name, spy)
    return seen


def test_distance_matrix_hand_values():
    # 3-4-5 triangle and a zero distance
    out = distance_matrix(np.array([[0.0, 0.0], [3.0, 4.0]]), np.array([[3.0, 4.0]]))
    np.testing.assert_array_equal(out, [[5.0], [0.0]])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(40, 600), g=st.integers(1, 12),
       policy=st.sampled_from(["greedy", "hungarian"]), hysteresis=st.sampled_from([0.0, 0.3]))
def test_same_answer_as_the_full_problem(seed, n, g, policy, hysteresis):
    rng = np.random.default_rng(seed)
    robots = rng.uniform(0, 30, (n, 2))
    goals = rng.uniform(0, 30, (g, 2))
    incumbent = np.full(g, -1)
    held = rng.choice(n, size=g // 2, replace=False)
    incumbent[: g // 2] = held  # some goals keep a (possibly far) previous robot
    energy = np.zeros(n)
    fast = assign_nearby(make_assignment_rule(policy), robots, goals, energy, incumbent,
                         hysteresis=hysteresis, hysteresis_distance=0.5)
    ref = full_answer(policy, robots, goals, energy, incumbent, hysteresis, 0.5)
    if policy == "greedy":
        np.testing.assert_array_equal(fast, ref)
    else:  # an optimum; equal to the full one unless two optima tie
        cost = distance_matrix(robots, goals)
        cost[incumbent[incumbent >= 0], np.flatnonzero(incumbent >= 0)] *= 1 - hysteresis
        cost[incumbent[incumbent >= 0], np.flatnonzero(incumbent >= 0)] -= 0.5
        cols = np.arange(g)
        assert cost[fast, cols].sum() == pytest.approx(cost[ref, cols].sum(), abs=1e-9)
        assert np.unique(fast).size == g


@pytest.mark.parametrize("policy", ["greedy", "hungarian"])
def test_reduced_problem_is_used_and_proved(proofs, policy):
    # 2000 robots on a grid, 10 scattered goals: 8 candidates per goal, the proof holds
    xs, ys = np.meshgrid(np.arange(50.0), np.arange(40.0))
    robots = np.column_stack([xs.ravel(), ys.ravel()])
    goals = np.random.default_rng(0).uniform(5, 35, (10, 2))
    fast = assign_nearby(make_assignment_rule(policy), robots, goals, np.zeros(2000),
                         np.full(10, -1), hysteresis=0.2, hysteresis_distance=0.0)
    assert proofs and all(ok for _, ok in proofs)
    np.testing.assert_array_equal(
        fast, full_answer(policy, robots, goals, np.zeros(2000), np.full(10, -1)))


@pytest.mark.parametrize("policy", ["greedy", "hungarian"])
def test_failed_proof_falls_back_to_the_full_problem(proofs, policy):
    # 12 goals in a 2.5 m square, robots spread out: the 8 nearest robots of each goal are
    # mostly shared (about 16 in all), so some goal takes a robot beyond its 8th candidate
    rng = np.random.default_rng(1)
    robots = rng.uniform(0, 40, (600, 2))
    goals = 20.0 + rng.uniform(0, 2.5, (12, 2))
    fast = assign_nearby(make_assignment_rule(policy), robots, goals, np.zeros(600),
                         np.full(12, -1), hysteresis=0.2, hysteresis_distance=0.0)
    assert proofs and not proofs[-1][1]  # the proof failed ...
    np.testing.assert_array_equal(  # ... and the full problem answered
        fast, full_answer(policy, robots, goals, np.zeros(600), np.full(12, -1)))


def test_optimal_proof_hand_cases():
    # goals 0, 1 served by robots 0, 1 at cost 1; robot 2 idle at cost 5 from both.
    # Prices u = (3, 3) (the left-out floor) and v = 1 - 3 = -2 satisfy every constraint.
    cost = np.array([[1.0, 2.0], [2.0, 1.0], [5.0, 5.0]])
    chosen = np.array([0, 1])
    assert nearby._optimal_proof(cost, chosen, np.array([3.0, 3.0]))
    # a left-out robot may be 0.5 from goal 0, cheaper than robot 0: no proof
    assert not nearby._optimal_proof(cost, chosen, np.array([0.5, 3.0]))
    # greedy: served at cost 1 < floor 3 proves it; a floor of 1 (a tie) does not
    assert nearby._greedy_proof(cost, chosen, np.array([3.0, 3.0]))
    assert not nearby._greedy_proof(cost, chosen, np.array([1.0, 3.0]))


def test_energy_policy_always_solves_the_full_problem(proofs):
    rng = np.random.default_rng(2)
    robots, goals = rng.uniform(0, 40, (900, 2)), rng.uniform(0, 40, (5, 2))
    energy = rng.uniform(0, 3, 900)
    fast = assign_nearby(make_assignment_rule("energy"), robots, goals, energy, np.full(5, -1),
                         hysteresis=0.2, hysteresis_distance=0.0)
    assert not proofs  # reduction = None: no reduced problem was tried
    np.testing.assert_array_equal(fast, full_answer("energy", robots, goals, energy,
                                                    np.full(5, -1)))
