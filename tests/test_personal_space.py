"""Goals out of the targets' personal-space discs: frontview.personal_space.clear_goals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.errors import InputShapeError, ParameterError
from frontview.evaluation import ViewSpec, evaluate, evaluate_combined
from frontview.personal_space import clear_goals, outside_discs
from frontview.world.region import Region

SPEC = ViewSpec(1.0, 0.2)


def test_a_goal_outside_every_disc_is_left_exactly_as_it_is():
    goals = np.array([[0.0, 1.0], [np.nan, np.nan], [3.0, 3.0]])
    targets = np.array([[0.0, 0.0, math.pi / 2], [5.0, 5.0, 0.0]])
    out = clear_goals(goals, targets, [0, 2], SPEC, 0.5)
    assert np.array_equal(out, goals, equal_nan=True)


def test_a_lone_idle_goal_moves_radially_to_the_disc():
    # hand-computed: (0.1, 0) from a target at the origin -> (0.5, 0) (plus the 1e-9 push)
    out = clear_goals([[0.1, 0.0]], [[0.0, 0.0, 1.0]], [-1], SPEC, 0.5)
    assert out[0] == pytest.approx([0.5, 0.0], abs=1e-6)
    assert math.hypot(*out[0]) >= 0.5


def test_a_goal_on_a_target_goes_the_way_the_target_faces():
    out = clear_goals([[2.0, 3.0]], [[2.0, 3.0, math.pi / 2]], [-1], SPEC, 0.4)
    assert out[0] == pytest.approx([2.0, 3.4], abs=1e-6)


def test_the_chosen_point_is_the_best_on_the_disc_by_brute_force():
    # own target at the origin facing +y (optimum (0, 1)); a person stands at (0, 1.2)
    targets = np.array([[0.0, 0.0, math.pi / 2], [0.0, 1.2, -math.pi / 2]])
    out = clear_goals([[0.0, 1.0]], targets, [0, -1], SPEC, 0.5)
    th = np.linspace(0.0, 2.0 * math.pi, 200_001)
    ring = np.column_stack([0.5 * np.sin(th), 1.2 - 0.5 * np.cos(th)])
    best = float(np.max(evaluate(ring, targets[0], SPEC)))
    got = float(evaluate(out[0], targets[0], SPEC))
    assert got == pytest.approx(best, abs=1e-4)
    assert got > float(evaluate([0.0, 0.7], targets[0], SPEC)) + 0.5  # better than backing off
    assert math.hypot(out[0, 0], out[0, 1] - 1.2) >= 0.5


def test_a_goal_in_the_overlap_of_two_discs_leaves_both():
    targets = np.array([[-0.3, 0.0, 0.0], [0.3, 0.0, math.pi]])
    out = clear_goals([[0.0, 0.0]], targets, [-1, -1], SPEC, 0.5)
    assert outside_discs(out, targets[:, :2], 0.5).all()
    # the nearest points outside both are the crossings (0, +-0.4)
    assert math.hypot(*out[0]) == pytest.approx(0.4, abs=1e-6)


def test_in_a_world_the_new_goal_is_free_of_walls_and_sees_the_group():
    room = Region(boundary=[[-3, -3], [3, -3], [3, 3], [-3, 3]],
                  obstacles=[[[0.3, 0.6], [2.0, 0.6], [2.0, 2.0], [0.3, 2.0]]])
    targets = np.array([[0.0, 0.0, math.pi / 2], [0.0, 1.2, -math.pi / 2]])
    out = clear_goals([[0.0, 1.0]], targets, [0, -1], SPEC, 0.5, world=room, clearance=0.1)
    assert room.is_free(out, clearance=0.1).all()
    assert outside_discs(out, targets[:, :2], 0.5).all()
    assert out[0, 0] < 0.3  # the wall's side is blocked: it goes left


def test_space_zero_changes_nothing_and_bad_arguments_raise():
    goals = np.array([[0.0, 0.1]])
    assert clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, 0.0) is not None
    assert np.array_equal(clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, 0.0), goals)
    with pytest.raises(ParameterError, match="space must be a finite number >= 0"):
        clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, -1.0)
    with pytest.raises(ParameterError, match="clearance"):
        clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, 0.5, clearance=math.nan)
    with pytest.raises(ParameterError, match="n_angles"):
        clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, 0.5, n_angles=2)
    with pytest.raises(InputShapeError, match="observer"):
        clear_goals(goals, [[0.0, 0.0, 0.0]], [0, 1], SPEC, 0.5)
    with pytest.raises(InputShapeError, match="goals"):
        clear_goals([0.0, 0.1], [[0.0, 0.0, 0.0]], [0], SPEC, 0.5)
    with pytest.raises(ParameterError, match="lookahead must be a finite number >= 0"):
        clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, 0.5, lookahead=-1.0)
    with pytest.raises(InputShapeError, match="velocities"):
        clear_goals(goals, [[0.0, 0.0, 0.0]], [0], SPEC, 0.5, velocities=[[0.1, 0.0]] * 2,
                    lookahead=3.0)


def test_a_goal_where_another_target_walks_moves_out_of_its_path():
    # robot 0 films target 0 from (0, 1); target 1 is 1.2 m east of that goal, walking west
    # at 0.4 m/s: clear of the 0.5 m discs now and 1.5 s on (0.6 m away), on the goal 3 s
    # on. With a 3 s lookahead the goal leaves the later discs too
    goals = np.array([[0.0, 1.0]])
    targets = np.array([[0.0, 0.0, math.pi / 2], [1.2, 1.0, math.pi]])
    velocities = np.array([[0.0, 0.0], [-0.4, 0.0]])
    now = clear_goals(goals, targets, [0, -1], SPEC, 0.5, velocities=velocities)
    assert np.array_equal(now, goals)  # no lookahead: the discs where they are now
    out = clear_goals(goals, targets, [0, -1], SPEC, 0.5, velocities=velocities, lookahead=3.0)
    later = targets[1, :2] + velocities[1] * np.array([[0.0], [1.5], [3.0]])
    assert not np.array_equal(out, goals)
    assert outside_discs(out, later, 0.5).all() and outside_discs(out, targets[:, :2], 0.5).all()
    # the walker in robot 0's own group walks with it: the goal stays
    mine = clear_goals(goals, targets, [0, 0], SPEC, 0.5, velocities=velocities, lookahead=3.0)
    assert np.array_equal(mine, goals)


coord = st.floats(-2.0, 2.0, allow_nan=False)


@settings(max_examples=150, deadline=None)
@given(goal=st.tuples(coord, coord),
       people=st.lists(st.tuples(coord, coord, st.floats(-math.pi, math.pi)), min_size=1,
                       max_size=6),
       space=st.floats(0.05, 1.0), own=st.integers(0, 5))
def test_property_outside_every_disc_and_never_worse_than_needed(goal, people, space, own):
    targets = np.array(people)
    observer = np.full(len(targets), -1)
    observer[own % len(targets)] = 0
    out = clear_goals([goal], targets, observer, SPEC, space)
    assert outside_discs(out, targets[:, :2], space).all()
    g = np.array(goal)
    if outside_discs(g[None], targets[:, :2], space).all():
        assert np.array_equal(out[0], g)  # no move when none is needed
        return
    group = targets[observer == 0]
    # never worse than the plain way out: each radial projection that is outside every disc
    rel = g - targets[:, :2]
    dist = np.hypot(rel[:, 0], rel[:, 1])
    for k in np.flatnonzero((dist < space) & (dist > 0)):
        p = targets[k, :2] + rel[k] / dist[k] * space * (1 + 1e-9)
        if outside_discs(p[None], targets[:, :2], space).all():
            assert float(evaluate_combined(out[0], group, SPEC)) >= float(
                evaluate_combined(p, group, SPEC)) - 1e-12
