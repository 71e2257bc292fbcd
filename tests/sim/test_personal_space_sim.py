"""Personal space in the simulator: goals and motion keep robots clear of targets."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from frontview.config import SimConfig
from frontview.controllers import TrackingController
from frontview.errors import ParameterError, ParameterTypeError, ScenarioError
from frontview.evaluation import ViewSpec
from frontview.experiments.generator import GeneratorConfig, generate_scenario
from frontview.experiments.suite import SUITES
from frontview.metrics.scores import clearance_breaches, compute_metrics, min_target_distance
from frontview.policies.registry import split_policy_spec
from frontview.scenario import build_simulation, load_scenario, parse_scenario, simulate
from frontview.sim import Simulation
from frontview.targets import ConstantVelocity
from frontview.world.region import Region


class _OnTarget:
    """A stand-in policy: robot 0's goal is right on target 1, and it watches target 0."""

    def plan(self, robots, targets, **kw):
        return _Plan(targets[1:2, :2].copy(), len(targets))


class _Plan:
    def __init__(self, goals, k):
        self.goals, self.k = goals, k

    def robot_goals(self):
        return self.goals

    def observer(self):
        return np.array([0] + [-1] * (self.k - 1))


def _sim(space, **kw):
    targets = [ConstantVelocity(start=(0.0, 0.0), velocity=(0.0, 0.0), facing=math.pi / 2),
               ConstantVelocity(start=(0.0, 1.0), velocity=(0.0, 0.0), facing=-math.pi / 2)]
    return Simulation(spec=ViewSpec(1.0, 0.2), policy=_OnTarget(),
                      controller=TrackingController(), robots=[[1.5, 2.0, math.pi]],
                      targets=targets, config=SimConfig(duration=20.0, dt=0.05, plan_dt=0.5),
                      personal_space=space, **kw)


@pytest.mark.parametrize("body", ["unicycle", "disc"])
def test_a_robot_whose_goal_is_on_a_standing_target_stops_outside_its_disc(body):
    trace = _sim(0.5, bodies=body).run(seed=0)
    gap = np.hypot(*(trace.robots[:, 0, :2] - [0.0, 1.0]).T)
    assert gap.min() >= 0.5
    assert gap[-1] < 0.6  # it got there: next to the person, not far off
    assert np.all(np.hypot(*(trace.goals[1:, 0] - [0.0, 1.0]).T) >= 0.5)
    assert trace.meta["personal_space"] == 0.5
    m = compute_metrics(trace)
    assert m.personal_space == 0.5 and m.min_target_distance == pytest.approx(
        min(gap.min(), np.hypot(*trace.robots[:, 0, :2].T).min()))


def test_without_personal_space_the_robot_drives_onto_the_target():
    trace = _sim(0.0).run(seed=0)
    assert np.hypot(*(trace.robots[-1, 0, :2] - [0.0, 1.0])).min() < 0.05
    assert trace.meta["personal_space"] == 0.0
    assert compute_metrics(trace).personal_space == 0.0


@pytest.mark.parametrize("body", ["disc", "unicycle"])
def test_in_a_world_the_navigator_keeps_the_robot_out_of_the_disc(body):
    room = Region(boundary=[[-3, -3], [3, -3], [3, 3], [-3, 3]])
    trace = _sim(0.5, world=room, bodies=body).run(seed=0)
    gap = np.hypot(*(trace.robots[:, 0, :2] - [0.0, 1.0]).T)
    assert gap.min() >= 0.5 and gap[-1] < 0.6
    assert trace.meta["bodies"] == body


def test_in_a_world_unicycles_give_way_to_people_walking_at_them():
    # two people crossing a walled floor at the robots: unicycles that stopped whenever
    # their step failed the people's constraints were walked into (see world_mode)
    sc = _crossing(1, 0.5)
    sc = dataclasses.replace(sc, world=Region(boundary=[[-4, -4], [4, -4], [4, 4], [-4, 4]]))
    trace = simulate(sc, seed=1)
    assert trace.meta["bodies"] == "unicycle"
    assert min_target_distance(trace) >= 0.5


def test_bad_personal_space_is_an_error():
    with pytest.raises(ParameterError, match="personal_space must be a finite number >= 0"):
        _sim(-0.1)
    with pytest.raises(ParameterTypeError, match="personal_space must be a number"):
        _sim("0.5")


class _Idle:
    """A stand-in policy that gives no robot a goal."""

    def plan(self, robots, targets, **kw):
        return _Released(len(robots), len(targets))


class _Released:
    def __init__(self, m, k):
        self.m, self.k = m, k

    def robot_goals(self):
        return np.full((self.m, 2), np.nan)

    def observer(self):
        return np.full(self.k, -1)


def _ring(foresight, **kw):
    """An idle unicycle in the middle of six people on a 2 m ring walking inwards at
    0.04 m/s: the gaps between them shut at 25 s, the middle at 37.5 s."""
    angle = np.arange(6) * math.pi / 3
    people = [ConstantVelocity(start=(2.0 * math.cos(a), 2.0 * math.sin(a)),
                               velocity=(-0.04 * math.cos(a), -0.04 * math.sin(a)),
                               facing=a + math.pi) for a in angle]
    return Simulation(spec=ViewSpec(1.0, 0.2), policy=_Idle(), controller=TrackingController(),
                      robots=[[0.0, 0.0, 0.3]], targets=people,
                      config=SimConfig(duration=40.0, dt=0.05, plan_dt=0.5),
                      personal_space=0.5, foresight=foresight, **kw)


@pytest.mark.parametrize("bodies", ["unicycle", "disc"])
def test_a_robot_leaves_a_closing_ring_while_its_gaps_are_open(bodies):
    # looking 8 s ahead (give_way) the robot stays until the gaps have shut; the safety
    # field (sim.foresight) sees the middle close and takes it out through a gap
    caught = _ring(0.0, bodies=bodies).run(seed=0)
    assert clearance_breaches(caught).robots == 1 and min_target_distance(caught) < 0.45
    trace = _ring(12.0, bodies=bodies).run(seed=0)
    assert min_target_distance(trace) >= 0.5
    assert np.hypot(*trace.robots[-1, 0, :2]) > 1.0  # outside the ring


def test_bad_foresight_is_an_error():
    with pytest.raises(ParameterError, match="foresight must be a finite number >= 0"):
        _ring(-1.0)
    with pytest.raises(ParameterTypeError, match="foresight must be a number of seconds"):
        _ring("12")


def _crossing(seed: int, space: float) -> object:
    """Two people crossing a 4 m x 4 m floor from two sides; three robots start apart."""
    rng = np.random.default_rng(seed)
    targets = []
    for k in range(2):
        a = k * math.pi / 2 + rng.uniform(-0.3, 0.3)
        speed = rng.uniform(0.05, 0.1)
        side = np.array([math.cos(k * math.pi / 2), math.sin(k * math.pi / 2)])
        start = -2.0 * side + np.array([-side[1], side[0]]) * rng.uniform(-1.2, 1.2)
        targets.append({"kind": "constant_velocity", "start": start.round(3).tolist(),
                         "velocity": (speed * np.array([math.cos(a), math.sin(a)])).round(4)
                         .tolist()})
    doc = {"name": "crossing", "seed": seed,
           "sim": {"duration": 40.0, "dt": 0.05, "plan_dt": 0.5},
           "view": {"d_opt": 0.6, "sigma": 0.12}, "robot_defaults": {"max_speed": 0.25},
           "robots": [{"position": [-2.5 + 1.0 * i, 2.5]} for i in range(3)],
           "targets": targets, "personal_space": space}
    return parse_scenario(doc, file="crossing.yaml")


@pytest.mark.parametrize("seed", range(5))
def test_crossing_targets_in_the_open_plane_never_come_closer_than_the_clearance(seed):
    # robots at 0.25 m/s, people at 0.05-0.1 m/s; without personal space robots come close
    m = compute_metrics(simulate(_crossing(seed, 0.5), seed=seed))
    assert m.min_target_distance >= 0.5
    assert m.mean_evaluation > 0.3


@pytest.mark.parametrize("seed", range(5))
def test_open_plane_unicycles_among_random_walkers_keep_the_clearance(seed):
    # suite v2's open-few-fast (targets at half the robots' speed, random walks) with a 0.5 m
    # clearance. On seed 2 robot 4 stood between two people walking at it from either side:
    # the velocity filter alone left it facing the wrong way and it stopped there (0.156 m);
    # a unicycle now picks among its reachable commands, as in worlds (give_way)
    member = {m.name: m for m in SUITES["v2"]}["open-few-fast"]
    cfg = GeneratorConfig.from_dict({**member.generator, "personal_space": 0.5})
    trace = simulate(generate_scenario(cfg, seed=seed).scenario, seed=seed)
    assert trace.meta["bodies"] == "unicycle" and trace.meta["personal_space"] == 0.5
    closest = min_target_distance(trace)
    assert closest is not None and closest >= 0.5


def test_a_unicycle_a_person_walks_into_a_corner_leaves_while_it_can():
    # suite v3 world-few, seed 2: robot 5 films a person walking south to the wall near the
    # south-east corner, from between the person and the wall. Looking 1.5 s ahead it saw
    # the trap too late, turned on the spot between two ways out, and was pinned in the
    # corner (0.431 m). It now leaves while a way out is open (give_way's escape horizon)
    # and keeps to the way it took
    member = {m.name: m for m in SUITES["v3"]}["world-few"]
    cfg = GeneratorConfig.from_dict({**member.generator, "duration": 55.0})
    trace = simulate(generate_scenario(cfg, seed=2).scenario, seed=2)
    closest = min_target_distance(trace)
    assert closest is not None and closest >= 0.5


def test_a_unicycle_squeezed_between_two_people_leaves_outside_the_clearance():
    # suite v3 battery-open, seed 5, policy frontal: at 42.3 s robot 10 films person 1 from
    # 0.57 m, between it and person 0 (1.4 m apart, walking at each other). It leaves
    # sideways at full speed. Of give_way's directions, 22.5 degrees apart, due east scored
    # worse over the long look and the next one passed person 1 at 0.494 m; in the open
    # plane a robot whose best direction still runs into someone also tries the two halfway
    # to its neighbours (refine), and one of them keeps it clear
    member = {m.name: m for m in SUITES["v3"]}["battery-open"]
    cfg = GeneratorConfig.from_dict({**member.generator, "duration": 45.0})
    doc = dict(generate_scenario(cfg, seed=5).document)
    _, options = split_policy_spec("frontal")
    doc["policy"] = {**doc["policy"], **options}
    trace = simulate(parse_scenario(doc, file="battery-open-5.yaml"), seed=5)
    closest = min_target_distance(trace)
    assert closest is not None and closest >= 0.5


def test_crossing_without_personal_space_comes_closer():
    closest = [compute_metrics(simulate(_crossing(s, 0.0), seed=s)).min_target_distance
               for s in range(5)]
    assert min(closest) < 0.5


@pytest.mark.parametrize("seed", range(5))
def test_in_a_builtin_world_no_robot_comes_closer_than_the_clearance(seed):
    # disc bodies (exact velocities): see the report on unicycles and emergency stops
    sc = load_scenario("office")
    sc = dataclasses.replace(
        sc, personal_space=0.5, sim=dataclasses.replace(sc.sim, duration=30.0),
        robots=tuple(dataclasses.replace(r, body="disc") for r in sc.robots))
    closest = min_target_distance(simulate(sc, seed=seed))
    assert closest is not None and closest >= 0.5


_ONE_TARGET = {"sim": {"duration": 1.0}, "view": {"d_opt": 0.6, "sigma": 0.12},
               "robots": [{"position": [0, 0]}],
               "targets": [{"kind": "constant_velocity", "start": [1, 0],
                            "velocity": [0.1, 0]}]}


def test_personal_space_and_foresight_in_scenario_files():
    def read(**keys):
        return parse_scenario({**_ONE_TARGET, **keys}, file="s.yaml")

    assert read().personal_space == 0.0 and read().foresight == 0.0  # both off
    assert read(personal_space=0.5).personal_space == 0.5
    assert read(personal_space=None).personal_space == 0.0
    assert read(foresight=6).foresight == 6.0
    assert read(foresight=0).foresight == read(foresight=None).foresight == 0.0
    assert build_simulation(read(personal_space=0.5, foresight=12)).foresight == 12.0


@pytest.mark.parametrize("key, value, message", [
    ("personal_space", -0.5, r"^s\.yaml: personal_space: expected a distance in metres in "
                             r"\[0, 1e\+09\], found -0\.5$"),
    ("personal_space", "far", r"^s\.yaml: personal_space: expected a number, found 'far'$"),
    ("personal_space", math.inf, r"personal_space: expected a finite number"),
    ("foresight", -1, r"^s\.yaml: foresight: expected a time in seconds in \[0, 600\], "
                      r"found -1$"),
    ("foresight", "long", r"^s\.yaml: foresight: expected a number, found 'long'$"),
    ("foresight", math.nan, r"foresight: expected a finite number"),
])
def test_bad_personal_space_or_foresight_in_a_file_is_one_clear_error(key, value, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario({**_ONE_TARGET, key: value}, file="s.yaml")


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("name", ["office", "atrium"])
def test_unicycles_in_builtin_worlds_keep_the_clearance(name, seed):
    # full runs with the default unicycle bodies: robots giving way must not get pinned
    # against a wall facing into it (give_way); on the code before it, 3 of 5 seeds of
    # each came to 0.09-0.47 m
    sc = dataclasses.replace(load_scenario(name), personal_space=0.5)
    trace = simulate(sc, seed=seed)
    assert trace.meta["bodies"] == "unicycle"
    closest = min_target_distance(trace)
    assert closest is not None and closest >= 0.5 - 1e-9
