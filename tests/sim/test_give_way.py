"""Unicycles giving way to people in a world: frontview.sim.give_way and the stops."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.bodies.unicycle import track_velocity
from frontview.config import IdlePolicy
from frontview.dynamics.unicycle import UnicycleLimits, unicycle_step
from frontview.evaluation import ViewSpec
from frontview.scenario import load_scenario, simulate
from frontview.sim import give_way as module
from frontview.sim.give_way import arc_hull, give_way
from frontview.sim.team import Team
from frontview.sim.world_mode import WorldDriver
from frontview.world import _kernels
from frontview.world.avoidance import step_is_safe
from frontview.world.navigation import NavigationParams
from frontview.world.region import Region

ROOM = Region(boundary=[[0, 0], [6, 0], [6, 4], [0, 4]])
LIMITS = UnicycleLimits(max_speed=0.6, max_turn_rate=2 * math.pi)
R = 0.15
DT = 0.05


def _movers(q, u, radius=0.355):
    q, u = np.atleast_2d(np.asarray(q, float)), np.atleast_2d(np.asarray(u, float))
    return q, u, np.full(len(q), radius)


def _way(state, command, reference, movers, positions=None):
    state = np.atleast_2d(np.asarray(state, float))
    pos = state[:, :2] if positions is None else positions
    return give_way(state, np.atleast_2d(np.asarray(command, float)),
                    np.atleast_2d(np.asarray(reference, float)), np.arange(len(state)), LIMITS,
                    ROOM, R, pos, np.full(len(pos), 0.6), movers, DT)


def _first_step(state, command):
    return unicycle_step(np.atleast_2d(state), np.atleast_2d(command), LIMITS, DT).state


def test_a_robot_far_from_every_person_keeps_its_command_as_it_is():
    state = np.array([[1.0, 1.0, 0.0, 0.3, 0.0]])
    command = np.array([[0.4, 0.1]])
    way = _way(state, command, [[0.4, 0.0]], _movers([5.0, 3.0], [0.0, 0.0]))
    assert way.command is command
    assert not way.handled.any() and not way.stop.any() and not way.cornered.any()


def test_a_robot_clear_over_the_horizon_keeps_its_command():
    # a person 2 m behind, walking away: the tracking command is kept bit for bit
    state = np.array([[3.0, 2.0, 0.0, 0.3, 0.0]])
    command = np.array([[0.3, 0.0]])
    way = _way(state, command, [[0.3, 0.0]], _movers([1.4, 2.0], [-0.3, 0.0]))
    assert way.command is command and not way.handled.any()


def test_a_robot_facing_a_wall_with_a_person_behind_it_turns_or_backs_off_the_wall():
    # touching the east wall (x = 6) and facing it; a person walks at it from the west.
    # Tracking the reference (slide north along the wall, a little into it) drives into the
    # wall: the wall stop would freeze it there. It must get a safe step that is not a stop.
    state = np.array([[6.0 - R - 1e-6, 2.0, 0.0, 0.0, 0.0]])
    reference = np.array([[0.05, 0.3]])
    command = np.array([[0.3 * math.cos(math.atan2(0.3, 0.05)), 4.0 * math.atan2(0.3, 0.05)]])
    movers = _movers([5.0, 2.0], [0.3, 0.0])
    way = _way(state, command, reference, movers)
    assert way.handled[0] and not way.stop[0]
    end = _first_step(state, way.command)
    assert step_is_safe(state[:, :2], arc_hull(state, end), R, 0.6, ROOM, dt=DT)[0]
    assert way.command[0, 1] != 0.0  # it turns (on the spot or backing off)
    assert way.command[0, 0] <= 0.0  # and never further into the wall


def test_a_person_walking_at_a_standing_robot_is_given_way_to_by_reversing():
    # facing the person, in the middle of the room: backing away or turning away are the
    # ways out; standing (the old emergency stop) is not chosen
    state = np.array([[3.0, 2.0, 0.0, 0.0, 0.0]])
    movers = _movers([3.8, 2.0], [-0.3, 0.0])
    way = _way(state, [[0.0, 0.0]], [[0.0, 0.0]], movers)
    assert way.handled[0] and not way.stop[0]
    assert way.command[0, 0] < 0.0 or abs(way.command[0, 1]) > 0.0


def _spots(rng, m):
    """``m`` random positions in the room, 0.5 m from its walls."""
    return np.column_stack([rng.uniform(0.5, 5.5, m), rng.uniform(0.5, 3.5, m)])


def _moving(rng, pos, *, spin):
    """Unicycle states at ``pos``: random headings and speeds, turning (``spin``) or not."""
    m = len(pos)
    turn = rng.uniform(-6, 6, m) if spin else np.zeros(m)
    return np.column_stack([pos, rng.uniform(-math.pi, math.pi, m), rng.uniform(0, 0.6, m),
                            turn])


def _people_and_commands(rng, state, near, spread):
    """People within ``spread`` of the points ``near`` (one each), walking anywhere, and
    random references with their tracking commands."""
    q = near + rng.uniform(-spread, spread, near.shape)
    u = rng.uniform(-0.35, 0.35, near.shape)
    reference = rng.uniform(-0.6, 0.6, (len(state), 2))
    return q, u, reference, track_velocity(state, reference)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), k=st.integers(1, 4))
def test_property_the_chosen_step_is_safe_from_walls_and_robots(seed, k):
    rng = np.random.default_rng(seed)
    m, pos = 3, _spots(rng, 3)
    pos[1] = pos[0] + [0.31 * math.cos(seed), 0.31 * math.sin(seed)]  # a neighbour touching
    pos[:, 0] = np.clip(pos[:, 0], R + 1e-3, 6 - R - 1e-3)
    pos[:, 1] = np.clip(pos[:, 1], R + 1e-3, 4 - R - 1e-3)
    state = _moving(rng, pos, spin=True)
    q, u, reference, command = _people_and_commands(rng, state, pos[[0] * k], 1.0)
    way = give_way(state, command, reference, np.arange(m), LIMITS, ROOM, R, pos,
                   np.full(m, 0.6), _movers(q, u), DT)
    changed = np.flatnonzero(np.any(way.command != command, axis=1))
    if not len(changed):
        return
    end = unicycle_step(state, way.command, LIMITS, DT, halt=way.stop).state
    safe = step_is_safe(pos, arc_hull(state, end), R, 0.6, ROOM, dt=DT)
    assert safe[changed].all()


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), k=st.integers(1, 5))
def test_property_people_out_of_reach_change_nothing(seed, k):
    # each robot looks only at the people within its reach over the horizon: adding people
    # far from every robot, before and after the others, gives the same commands
    rng = np.random.default_rng(seed)
    m, pos = 3, _spots(rng, 3)
    state = _moving(rng, pos, spin=False)
    q, u, reference, command = _people_and_commands(rng, state, pos[rng.integers(0, m, k)], 0.8)
    far_q, far_u = np.array([[40.0, 40.0], [-30.0, 5.0]]), np.array([[0.3, 0.0], [0.0, -0.3]])
    mine = give_way(state, command, reference, np.arange(m), LIMITS, ROOM, R, pos,
                    np.full(m, 0.6), _movers(q, u), DT)
    more = give_way(state, command, reference, np.arange(m), LIMITS, ROOM, R, pos,
                    np.full(m, 0.6), _movers(np.vstack([far_q[:1], q, far_q[1:]]),
                                              np.vstack([far_u[:1], u, far_u[1:]])), DT)
    assert np.array_equal(mine.command, more.command)
    assert all(np.array_equal(a, b) for a, b in zip(mine[1:], more[1:], strict=True))


def _driver(pose):
    nav = NavigationParams(radius=R, max_speed=0.6, dt=DT)
    return WorldDriver(ROOM, nav, LIMITS, DT, ViewSpec(1.0, 0.2), IdlePolicy(),
                       np.array([pose]))


def test_a_wall_stop_among_people_still_turns_on_the_spot():
    # an override drives the robot into the wall: the step fails, the robot stops there,
    # but keeps the turn of its step (a rotation does not move its disc)
    pose = [6.0 - R - 1e-6, 2.0, 0.0]
    drv = _driver(pose)
    team = Team(["unicycle"], LIMITS)
    state = np.array([[*pose, 0.3, 2.0]])
    over = np.array([[0.6, 6.0]])
    movers = _movers([1.0, 1.0], [0.0, 0.0])
    out, moved, turned = drv.step(state, np.array([[1.0, 2.0]]), np.array([True]), DT, team,
                                  over, movers=movers)
    assert drv.emergency_stops == 1
    assert np.array_equal(out[0, :2], state[0, :2]) and moved[0] == 0.0
    assert out[0, 3] == 0.0 and out[0, 2] > 0.0 and turned[0] > 0.0
    # without people the stop freezes the robot as before (the traces without personal
    # space stay as they were)
    drv = _driver(pose)
    out, moved, turned = drv.step(state, np.array([[1.0, 2.0]]), np.array([True]), DT, team,
                                  over)
    assert np.array_equal(out[0, :3], state[0, :3]) and turned[0] == 0.0 and out[0, 4] == 0.0


def test_kernels_and_numpy_give_the_same_run_among_people(monkeypatch):
    sc = load_scenario("crowded")
    sc = dataclasses.replace(sc, personal_space=0.5,
                             sim=dataclasses.replace(sc.sim, duration=5.0))
    calls = []
    real = module._score

    def spy(*args, **kw):
        out = real(*args, **kw)
        calls.append(out.ok.shape[1])
        return out

    monkeypatch.setattr(module, "_score", spy)
    fast = simulate(sc, seed=0)
    before = _kernels.use_kernels(False)
    try:
        slow = simulate(sc, seed=0)
    finally:
        _kernels.use_kernels(before)
    assert max(calls) > 1  # robots were threatened and chose among the candidates
    # the two paths agree to rounding (as the navigator's own test: not bit for bit, even
    # without people), and the rounding never tips a choice here
    np.testing.assert_allclose(fast.robots, slow.robots, rtol=0, atol=1e-6)
    assert fast.meta["cornered"] == slow.meta["cornered"]
    assert fast.meta["emergency_stops"] == slow.meta["emergency_stops"]
