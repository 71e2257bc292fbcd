"""The open-plane filter of personal space: frontview.sim.keep_clear.open_plane_step."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.controllers import TrackingController
from frontview.dynamics.unicycle import UnicycleLimits
from frontview.sim.give_way import arc_hull
from frontview.sim.keep_clear import Movers, open_plane_step
from frontview.sim.team import Team

LIMITS = UnicycleLimits(max_speed=1.0)


def _movers(q, u, space):
    q, u = np.atleast_2d(q).astype(float), np.atleast_2d(u).astype(float)
    return Movers(q, u, np.full(len(q), 0.5 * space))


def test_a_robot_out_of_reach_keeps_its_command_bit_for_bit():
    team = Team(["unicycle", "disc"], LIMITS)
    state = team.initial_state(np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]))
    goals = np.array([[1.0, 0.5], [2.0, 1.0]])
    command = team.to_goals(state, goals, np.zeros((2, 2)), TrackingController(), 0.05)
    alive = np.ones(2, dtype=bool)
    out, moved, turned, stops = open_plane_step(
        team, state, state, command, alive, 0.05, np.ones(2), 0.5,
        _movers([[50.0, 50.0]], [[0.1, 0.0]], 0.5))
    ref = team.step(state, command, 0.05, ~alive)
    assert np.array_equal(out, ref.state) and np.array_equal(moved, ref.distance)
    assert np.array_equal(turned, ref.turned)
    assert stops == 0


def test_a_disc_robot_driving_through_a_standing_person_goes_round_the_disc():
    team = Team(["disc"], LIMITS)
    state = team.initial_state(np.array([[0.0, 0.0, 0.0]]))
    dt, space = 0.1, 0.5
    closest = np.inf
    movers = _movers([[0.55, 0.0]], [[0.0, 0.0]], space)
    for _ in range(30):
        command = np.array([[1.0, 0.0]])  # full speed at the person
        state, _, _, _ = open_plane_step(team, state, state, command, np.ones(1, bool), dt,
                                         np.ones(1), space, movers)
        gap = float(np.hypot(*(state[0, :2] - [0.55, 0.0])))
        assert gap >= space
        closest = min(closest, gap)
    assert state[0, 0] > 1.0  # past the person
    assert closest < space + 0.05  # close by, not in a wide detour


@settings(max_examples=60, deadline=None)
@given(x=st.floats(0.51, 0.9), speed=st.floats(0.0, 0.5), angle=st.floats(-0.5, 0.5))
def test_a_person_walking_into_a_disc_robot_pushes_it_back(x, speed, angle):
    team = Team(["disc"], LIMITS)
    state = team.initial_state(np.array([[0.0, 0.0, 0.0]]))
    dt, space = 0.05, 0.5
    q = np.array([[x, 0.0]])
    u = -speed * np.array([[np.cos(angle), np.sin(angle)]])  # towards the robot, roughly
    out, _, _, _ = open_plane_step(team, state, state, np.zeros((1, 2)), np.ones(1, bool), dt,
                                   np.ones(1), space, _movers(q, u, space))
    # the straight motions of both over the step keep them apart: check a fine sampling
    for s in np.linspace(0.0, 1.0, 21):
        robot = state[0, :2] + s * (out[0, :2] - state[0, :2])
        assert np.hypot(*(robot - (q[0] + s * u[0] * dt))) >= space - 1e-9


def test_arc_hull_of_a_straight_step_is_its_end_twice_over():
    start = np.array([[0.0, 0.0, 0.0]])
    end = np.array([[0.1, 0.0, 0.0]])
    assert np.allclose(arc_hull(start, end), [[[0.1, 0.0], [0.05, 0.0]]])


def test_a_robot_the_field_leads_keeps_to_its_way_out_until_it_is_clear():
    # one person standing at the origin: the field's value at a point is its distance less
    # the clearance (capped); a filming robot 0.6 m away (value 0.1, above LEAD_MARGIN)
    # holding still is not led, and one 0.51 m away (0.01) is, away from the person;
    # once escaping it stays so until RESUME_MARGIN clear (at 0.6 m its risk is the least
    # within reach, to the tie: it has nowhere better to go, and stands); 0.5 m beyond
    # that it is released and keeps its command
    from frontview.sim.foresight import safety_field
    from frontview.sim.keep_clear import LEAD_MARGIN, RESUME_MARGIN

    space, dt = 0.5, 0.05
    field = safety_field([[0.0, 0.0]], [[0.0, 0.0]], space, 0.2, 0.0)
    team = Team(["disc"], LIMITS)
    movers = _movers([[0.0, 0.0]], [[0.0, 0.0]], space)
    still = np.zeros((1, 2))
    assert LEAD_MARGIN < 0.1 < RESUME_MARGIN < 0.6
    for escaping, x, flagged, moves in ((False, 0.6, False, False), (False, 0.51, True, True),
                                        (True, 0.6, True, False), (True, 1.1, False, False)):
        state = team.initial_state(np.array([[x, 0.0, 0.0]]))
        flag = np.array([escaping])
        out, _, _, _ = open_plane_step(team, state, state, still, np.ones(1, bool), dt,
                                       np.ones(1), space, movers, field=field, t=0.0,
                                       idle=np.zeros(1, bool), escaping=flag)
        assert bool(flag[0]) == flagged
        moved = float(np.hypot(*(out[0, :2] - state[0, :2])))
        assert (moved > 0.0) == moves
        if moves:  # away from the person
            assert np.hypot(*out[0, :2]) > x


def test_a_robot_the_forecast_has_no_way_out_for_is_led_where_it_runs_least_risk():
    # six people on a 0.7 m ring walk inwards: their gaps are shut, and the middle closes in
    # 4 s: the forecast has no way out (the value is negative everywhere in reach), and the
    # value's way out would be wherever its worst breach is least; the risk leads the
    # robot to where it runs the least
    from frontview.sim.foresight import safety_field

    space, dt = 0.5, 0.05
    a = np.arange(6) * np.pi / 3
    ring = 0.7 * np.column_stack([np.cos(a), np.sin(a)])
    walk = -0.05 * np.column_stack([np.cos(a), np.sin(a)])
    field = safety_field(ring, walk, space, 0.2, 0.0)
    start = np.array([[0.1, 0.05]])
    reach = start + 0.1 * np.column_stack([np.cos(np.arange(8) * np.pi / 4),
                                           np.sin(np.arange(8) * np.pi / 4)])
    assert np.all(field.at(np.vstack([start, reach]), 0.0) < 0.0)
    team = Team(["disc"], LIMITS)
    state = team.initial_state(np.array([[*start[0], 0.0]]))
    movers = _movers(ring, walk, space)
    still = np.zeros((1, 2))
    flag = np.array([True])
    led, _, _, _ = open_plane_step(team, state, state, still, np.ones(1, bool), dt, np.ones(1),
                                   space, movers, field=field, t=0.0, idle=np.ones(1, bool),
                                   escaping=flag)
    alone, _, _, _ = open_plane_step(team, state, state, still, np.ones(1, bool), dt,
                                     np.ones(1), space, movers)
    assert not np.array_equal(led, alone)  # led, not left to the avoidance
    way, _ = field.escape(start, 0.0)
    ahead = field.arrival(0.0)
    assert field.risk_at(way, ahead)[0] < field.risk_at(start, ahead)[0]  # less than staying
    assert np.dot(led[0, :2] - start[0], way[0] - start[0]) > 0.0  # towards it
