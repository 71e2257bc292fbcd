"""The world sections of scenario files: valid files, and errors naming file and key path."""

from __future__ import annotations

import copy
import functools

import numpy as np
import pytest
import yaml

from frontview.config import IdlePolicy
from frontview.errors import ScenarioError
from frontview.scenario import build_policy, build_simulation, load_scenario
from frontview.targets.visitors import ArrivalProcess, Visitor
from frontview.world import Region

WORLD = {
    "name": "room",
    "sim": {"duration": 2.0, "dt": 0.05, "plan_dt": 0.5},
    "view": {"d_opt": 1.0, "sigma": 0.2},
    "robots": [{"position": [1.0, 1.0]}, {"position": [5.0, 1.0]}],
    "world": {
        "boundary": [[0, 0], [8, 0], [8, 5], [0, 5]],
        "obstacles": [{"rect": [3.6, 2.1, 4.4, 2.9]}, {"circle": [6, 4, 0.3]}],
        "entrances": {"west": [[0, 1.5], [0, 3.5]]},
        "exits": {"east": [[8, 1.5], [8, 3.5]]},
    },
    "navigation": {"radius": 0.15, "path_margin": 0.05},
    "traffic": {
        "radius": 0.2,
        "visitors": [{"entrance": "west", "exit": "east", "enter_at": 0.5, "speed": 0.3,
                      "stop": [6.0, 2.0], "dwell": 1.0}],
        "arrivals": {"rate": 0.2, "entrances": {"west": 2}, "exits": ["east"],
                     "speed": [0.2, 0.4]},
    },
    "idle": {"kind": "busy-paths", "cell": 0.25},
}


def write(tmp_path, data):
    path = tmp_path / "room.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def load_changed(tmp_path, change):
    data = copy.deepcopy(WORLD)
    change(data)
    return load_scenario(write(tmp_path, data))


def test_a_world_scenario_loads_into_typed_objects(tmp_path):
    sc = load_scenario(write(tmp_path, WORLD))
    assert isinstance(sc.world, Region) and len(sc.world.obstacles) == 2
    assert [p.name for p in sc.world.entrances] == ["west"]
    assert (sc.navigation.radius, sc.navigation.path_margin) == (0.15, 0.05)
    assert sc.traffic.radius == 0.2
    assert sc.traffic.visitors == (Visitor(entrance="west", exit="east", enter_at=0.5,
                                           speed=0.3, stop=(6.0, 2.0), dwell=1.0),)
    assert sc.traffic.arrivals == ArrivalProcess(rate=0.2, entrances={"west": 2},
                                                 exits=["east"], speed=(0.2, 0.4))
    assert sc.idle == IdlePolicy(kind="busy-paths", cell=0.25)
    assert sc.targets == ()  # traffic brings them
    # the planner places inside the world, 0.2 m (radius + margin) clear of walls
    placer = build_policy(sc).placer
    assert isinstance(placer, functools.partial) and placer.args == (sc.world,)
    assert placer.keywords == {"clearance": pytest.approx(0.2)}
    sim = build_simulation(sc)
    assert sim.world is sc.world and sim.traffic is sc.traffic and sim.idle is sc.idle
    trace = sim.run(seed=0)
    assert trace.world.to_mapping() == sc.world.to_mapping()


def test_idle_as_a_plain_name_and_worlds_without_extras(tmp_path):
    sc = load_changed(tmp_path, lambda d: d.update(idle="stop"))
    assert sc.idle == IdlePolicy(kind="stop")

    def bare(d):
        for key in ("navigation", "traffic", "idle"):
            del d[key]
        d["targets"] = [{"kind": "constant_velocity", "start": [1, 4], "velocity": [0.1, 0]}]

    sc = load_changed(tmp_path, bare)
    assert sc.navigation is None and sc.traffic is None and sc.idle is None
    assert len(sc.targets) == 1


def test_without_a_world_nothing_changes(tmp_path):
    def plane(d):
        for key in ("world", "navigation", "traffic", "idle"):
            del d[key]
        d["targets"] = [{"kind": "constant_velocity", "start": [1, 4], "velocity": [0.1, 0]}]

    sc = load_changed(tmp_path, plane)
    assert sc.world is None and build_policy(sc).placer is None
    assert build_simulation(sc).world is None


def rect(i, value):
    def change(d):
        d["world"]["obstacles"][i] = value
    return change


def setter(*path_and_value):
    """A change setting the key path ``path_and_value[:-1]`` to ``path_and_value[-1]``."""
    *path, value = path_and_value

    def change(d):
        node = d
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return change


def deleter(*keys):
    def change(d):
        for key in keys:
            del d[key]
    return change


@pytest.mark.parametrize(("change", "match"), [
    (setter("world", "boundary", [[0, 0], [1, 1], [1, 0], [0, 1]]),
     r"room.yaml: world.boundary is not a simple polygon: Self-intersection"),
    (rect(0, {"rect": [4, 2, 3, 3]}),
     r"room.yaml: world.obstacles\[0\].rect must be \[xmin, ymin, xmax, ymax\] with xmin < xmax"),
    (rect(1, {"circle": [7.9, 4, 0.3]}),
     r"room.yaml: world.obstacles\[1\] is not inside Region.boundary"),
    (setter("world", "obstacle", []), r"room.yaml: world.obstacle is not a known key; "
                                      r"did you mean 'obstacles'\?"),
    (setter("world", "exits", {"east": [[8, 6], [8, 7]]}),
     r"room.yaml: world.exits\['east'\] \[\[8.0, 6.0\], \[8.0, 7.0\]\] is not on the outer "
     r"boundary"),
    (setter("world", "boundary", "square"), r"room.yaml: world.boundary must be a list of"),
    (setter("navigation", "radius", -0.1),
     r"room.yaml: navigation.radius: expected > 0, found -0.1"),
    (setter("navigation", "max_speed", 1.0),
     r"room.yaml: navigation.max_speed: unknown key; did you mean 'max_edges'\? \(expected one"),
    (setter("robots", 0, "position", [4.0, 2.5]),
     r"room.yaml: robots\[0\].position: \[4.0, 2.5\] is not 0.15 m clear of the walls and "
     r"obstacles of the world"),
    (setter("robots", 1, "position", [1.2, 1.0]),
     r"room.yaml: robots\[1\].position: \[1.2, 1.0\] is 0.2 m from robots\[0\], closer than "
     r"2 \* navigation.radius = 0.3"),
    (setter("traffic", "visitors", 0, "entrance", "wset"),
     r"room.yaml: traffic.visitors\[0\].entrance: no entrance named 'wset'; "
     r"did you mean 'west'\?"),
    (setter("traffic", "visitors", 0, "stop", [4.0, 2.5]),
     r"room.yaml: traffic.visitors\[0\].stop \[4.0, 2.5\] is not in the free space of S"),
    (setter("traffic", "visitors", 0, "speed", 0),
     r"room.yaml: traffic.visitors\[0\].speed: expected > 0, found 0"),
    (setter("traffic", "visitors", 0, "hurry", True),
     r"room.yaml: traffic.visitors\[0\].hurry: unknown key"),
    (setter("traffic", "arrivals", "exits", ["north"]),
     r"room.yaml: traffic.arrivals.exits: no exit named 'north'"),
    (setter("traffic", "arrivals", "rate", "often"),
     r"room.yaml: traffic.arrivals.rate: expected a number, found 'often'"),
    (setter("traffic", "arrivals", "speed", [0.1, 0.2, 0.3]),
     r"room.yaml: traffic.arrivals.speed: expected a number or a range \[lo, hi\]"),
    (setter("traffic", "arrivals", "rates", 1.0),
     r"room.yaml: traffic.arrivals.rates: unknown key; did you mean 'rate'\?"),
    (setter("traffic", "arrivals", "entrances", {"west": "lots"}),
     r"room.yaml: traffic.arrivals.entrances.west: expected a number, found 'lots'"),
    (setter("traffic", "arrivals", "entrances", {"west": -1}),
     r"room.yaml: traffic.arrivals.entrances.west: expected a weight > 0, found -1"),
    (setter("traffic", "radius", 0),
     r"room.yaml: traffic.radius: expected > 0, found 0"),
    (setter("traffic", "walkers", []), r"room.yaml: traffic.walkers: unknown key"),
    (setter("idle", "kind", "wander"),
     r"room.yaml: idle.kind: expected one of \('stop', 'busy-paths'\), found 'wander'"),
    (setter("idle", "busy-path"), r"room.yaml: idle: expected one of busy-paths, stop, found "
                                  r"'busy-path'; did you mean 'busy-paths'\?"),
])
def test_bad_world_sections_name_file_and_key_path(tmp_path, change, match):
    with pytest.raises(ScenarioError, match=match):
        load_changed(tmp_path, change)


def test_traffic_needs_visitors_or_arrivals(tmp_path):
    with pytest.raises(ScenarioError, match=r"room.yaml: traffic: expected visitors or arrivals"):
        load_changed(tmp_path, setter("traffic", {"radius": 0.2}))


@pytest.mark.parametrize("key", ["navigation", "traffic", "idle"])
def test_world_options_need_a_world(tmp_path, key):
    def change(d):
        del d["world"]
        for other in ("navigation", "traffic", "idle"):
            if other != key:
                del d[other]
    with pytest.raises(ScenarioError, match=rf"room.yaml: {key}: needs a world section"):
        load_changed(tmp_path, change)


def test_targets_are_required_without_traffic(tmp_path):
    with pytest.raises(ScenarioError, match=r"room.yaml: targets: missing required key"):
        load_changed(tmp_path, deleter("traffic"))
    with pytest.raises(ScenarioError, match=r"room.yaml: targets: expected a list of at least 1"):
        load_changed(tmp_path, lambda d: (d.pop("traffic"), d.update(targets=[])))


def test_robot_positions_use_the_default_radius_without_navigation(tmp_path):
    def change(d):
        del d["navigation"]
        d["robots"][0]["position"] = [3.58, 2.5]  # 0.02 m from the pillar: inside 0.05
    with pytest.raises(ScenarioError, match=r"robots\[0\].position: \[3.58, 2.5\] is not 0.05 m"):
        load_changed(tmp_path, change)
    np.testing.assert_allclose(load_changed(tmp_path, deleter("navigation")).robots[0].position,
                               [1.0, 1.0])
