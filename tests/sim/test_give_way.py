"""Unicycles giving way to people in a world: frontview.sim.give_way and the stops."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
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


def _pocket(**options):
    """Four people 1.2 m north, south, east and west of a standing robot walk at it at
    0.08 m/s (open plane, discs of 0.5 m, the robot at the generator's 0.25 m/s): the gaps
    between them close 6 s in, a person reaches it at 8.75 s. Returns the step of the
    first give-way and the least distance over 15 s of closed loop."""
    limits = UnicycleLimits(max_speed=0.25)
    state = np.zeros((1, 5))
    dirs = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    q, u = 1.2 * dirs, -0.08 * dirs
    first, closest, memory = None, math.inf, None
    for i in range(300):
        way = give_way(state, np.zeros((1, 2)), np.zeros((1, 2)), np.arange(1), limits, None,
                       0.0, state[:, :2], np.full(1, 0.25), (q, u, np.full(4, 0.5)), DT,
                       mates=False, previous=memory, **options)
        if first is None and way.handled[0]:
            first = i
        memory = way.choice
        state = unicycle_step(state, way.command, limits, DT,
                              halt=way.stop if way.stop.any() else None).state
        q = q + u * DT
        closest = min(closest, float(np.hypot(*(q - state[0, :2]).T).min()))
    return first, closest


def test_a_robot_in_a_closing_pocket_leaves_while_a_way_out_is_open():
    # looking only HORIZON ahead, the robot waits until a person is about to reach it; by
    # then the gaps have closed and the four walk into it
    first, closest = _pocket(escape=module.HORIZON, after=0.0)
    assert first * DT > 6.0 and closest < 0.25
    # with the escape horizon and the drive on beyond it, it goes while a gap is open,
    # diagonally between two of them, and keeps the discs
    first, closest = _pocket()
    assert first * DT < 4.0 and closest >= 0.5


def test_a_robot_with_a_way_out_keeps_its_command():
    # the same person, the robot 1.2 m further west: a violation within ESCAPE, but it can
    # still leave after its command's first step, so the command is kept bit for bit
    state = np.array([[4.6, 0.2, 0.0, 0.0, 0.0]])
    command = np.zeros((1, 2))
    way = _way(state, command, [[0.0, 0.0]], _movers([5.45, 0.9], [0.0, -0.15]))
    assert way.command is command and not way.handled.any()
    assert (way.choice == -1).all()


def _mirror(c):
    """The fan candidate mirrored across the robot's heading (east): direction k <-> -k."""
    block, k = divmod(c - 3, module._DIRECTIONS)
    return 3 + block * module._DIRECTIONS + (-k) % module._DIRECTIONS


def test_a_robot_keeps_the_way_out_it_took_while_it_stays_as_good():
    # a person walks straight at a standing robot: turning off north or south is equally
    # good. Told the last step's choice, the robot keeps it; choosing afresh each step it
    # might switch sides every step and turn on the spot
    state = np.array([[3.0, 2.0, 0.0, 0.0, 0.0]])
    movers = _movers([3.8, 2.0], [-0.3, 0.0])
    fresh = _way(state, np.zeros((1, 2)), [[0.0, 0.0]], movers)
    c = int(fresh.choice[0])
    assert fresh.handled[0] and c > 2
    other = _mirror(c)
    assert other != c
    kept = give_way(state, np.zeros((1, 2)), np.zeros((1, 2)), np.arange(1), LIMITS, ROOM, R,
                    state[:, :2], np.full(1, 0.6), movers, DT, previous=np.array([other]))
    assert kept.choice[0] == other
    assert np.allclose(kept.command[0], fresh.command[0] * [1.0, -1.0], atol=1e-9)


def test_refining_leaves_a_clear_way_out_as_it_was():
    # the person walking straight at the standing robot: turning off north or south keeps
    # clear, so the directions halfway between the fan's are not looked at
    state = np.array([[3.0, 2.0, 0.0, 0.0, 0.0]])
    movers = _movers([3.8, 2.0], [-0.3, 0.0])

    def way(refine):
        return give_way(state, np.zeros((1, 2)), np.zeros((1, 2)), np.arange(1), LIMITS, None,
                        R, state[:, :2], np.full(1, 0.6), movers, DT, mates=False,
                        refine=refine)

    plain, refined = way(False), way(True)
    assert plain.handled[0] and refined.choice[0] == plain.choice[0]
    assert np.array_equal(refined.command, plain.command)


def test_refining_takes_the_way_between_two_directions_of_the_fan():
    # a robot heading east at full speed, people standing round it 0.8 m away from 60 to
    # 300 degrees (the one behind walking at it) and two 0.9 m ahead, 0.5 m either side of
    # the line 11.25 degrees south of east: the best direction of the fan (22.5 degrees
    # apart: south of east at full speed) runs into a disc, and the one halfway between
    # it and east ranks better: the robot turns half as fast
    a = -math.pi / 16
    ahead = np.array([math.cos(a), math.sin(a)]) * 0.9
    side = np.array([-math.sin(a), math.cos(a)]) * 0.5
    ring = np.deg2rad(np.arange(60, 301, 30))
    q = np.vstack([ahead + side, ahead - side, 0.8 * np.column_stack([np.cos(ring),
                                                                     np.sin(ring)])])
    u = np.zeros_like(q)
    u[2 + 4] = [0.3, 0.0]  # the one at 180 degrees
    state = np.array([[0.0, 0.0, 0.0, 0.6, 0.0]])

    def way(refine):
        return give_way(state, np.array([[0.6, 0.0]]), np.array([[0.6, 0.0]]), np.arange(1),
                        LIMITS, None, R, state[:, :2], np.full(1, 0.6),
                        (q, u, np.full(len(q), 0.3)), DT, mates=False, refine=refine)

    plain, refined = way(False), way(True)
    assert plain.handled[0] and refined.choice[0] == plain.choice[0]
    assert plain.command[0, 1] < 0.0
    assert refined.command[0, 1] == pytest.approx(plain.command[0, 1] / 2)


def test_a_robot_leaves_a_kept_way_out_that_a_person_catches_up_on():
    # already inside the disc of a person following at 0.32 m/s, the robot drives on at half
    # speed (its last choice). Every candidate shares the present violation, but at half
    # speed the person gains on it all the horizon long: it takes a faster way
    state = np.array([[3.0, 2.0, 0.0, 0.3, 0.0]])
    movers = _movers([2.6, 2.0], [0.32, 0.0])
    slow = 3  # the fan's first block: half speed, forward, heading east
    way = give_way(state, np.array([[0.3, 0.0]]), np.array([[0.3, 0.0]]), np.arange(1), LIMITS,
                   ROOM, R, state[:, :2], np.full(1, 0.6), movers, DT, previous=np.array([slow]))
    assert way.handled[0] and way.choice[0] != slow
    assert way.command[0, 0] > 0.3


def test_a_robots_own_target_is_left_out_beyond_the_escape_horizon():
    # a slow robot (0.1 m/s) leads the target it films, 0.6 m ahead of it, both walking
    # north at 0.1 m/s (open plane, 0.5 m disc). Over ESCAPE the gap holds; standing where
    # any candidate ends, the target walking on would reach it, so for a target it does
    # not film there is no way out. Its own target walks with it: left out beyond ESCAPE,
    # the command is kept, as when nothing is looked at beyond ESCAPE
    limits = UnicycleLimits(max_speed=0.1, max_turn_rate=2 * math.pi)
    state = np.array([[0.0, 0.6, math.pi / 2, 0.1, 0.0]])
    command = np.array([[0.1, 0.0]])

    def way(**options):
        return give_way(state, command, np.array([[0.0, 0.1]]), np.arange(1), limits, None, 0.0,
                        state[:, :2], np.full(1, 0.1), _movers([0.0, 0.0], [0.0, 0.1], 0.5), DT,
                        mates=False, **options)

    other, own, blind = way(watchers=np.array([-1])), way(watchers=np.array([0])), way(after=0.0)
    assert other.handled[0]
    assert own.command is command and not own.handled[0]
    assert blind.command is command and not blind.handled[0]


def _lead(state, movers, reference):
    from frontview.sim.foresight import safety_field
    from frontview.sim.give_way import lead_out

    limits = UnicycleLimits(max_speed=0.25)
    state = np.atleast_2d(np.asarray(state, float))
    reference = np.atleast_2d(np.asarray(reference, float))
    field = safety_field(movers[0], movers[1], 0.5, 0.2, 0.0)
    command = track_velocity(state, reference)
    way = lead_out(state, command, reference, np.arange(len(state)), limits, 0.25,
                   state[:, :2], np.full(len(state), 0.25), movers, DT, field, 0.0)
    return command, way


def test_a_led_unicycle_facing_away_from_its_way_out_reverses_onto_it():
    # the field's way out is straight behind a robot facing a person who walks at it: the
    # tracking law turns it on the spot first (no speed), the person closing meanwhile;
    # what it can drive of the way out is reversing at once, at full speed
    command, way = _lead([[0.0, 0.0, 0.0, 0.0, 0.0]],
                         _movers([[0.75, 0.0]], [[-0.08, 0.0]], 0.25), [[-0.2, 0.0]])
    assert command[0, 0] == 0.0 and command[0, 1] < 0.0  # tracking: turning in place
    assert way.handled[0] and not way.stop[0]
    assert way.command[0].tolist() == [-0.25, 0.0]


def test_a_led_unicycle_out_of_every_persons_reach_keeps_its_command():
    command, way = _lead([[0.0, 0.0, 0.0, 0.0, 0.0]],
                         _movers([[9.0, 9.0]], [[-0.08, 0.0]], 0.25), [[-0.2, 0.0]])
    assert way.command is command
    assert not way.handled.any() and way.choice.tolist() == [-1]
