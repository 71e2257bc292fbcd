"""Scenario files: every validation names the file, the key path, expected and found."""

from __future__ import annotations

import copy
import math
import re

import pytest
import yaml

from frontview.controllers import PointController, TrackingController
from frontview.errors import ScenarioError
from frontview.scenario import (
    build_simulation,
    builtin_names,
    builtin_text,
    load_scenario,
)
from frontview.targets import RandomWalk, Waypoints

BASE = {
    "name": "unit",
    "sim": {"duration": 2.0, "dt": 0.02, "plan_dt": 0.5},
    "view": {"d_opt": 0.6, "sigma": 0.12},
    "robots": [
        {"position": [0.0, 0.0], "heading_deg": 90},
        {"position": [1.0, 0.0]},
        {"position": [2.0, 0.0], "max_speed": 0.2},
    ],
    "targets": [{"kind": "constant_velocity", "start": [0.0, 1.0], "velocity": [0.1, 0.0]}],
}


def write(tmp_path, data, name="s.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


def load_changed(tmp_path, change):
    data = copy.deepcopy(BASE)
    change(data)
    return load_scenario(write(tmp_path, data))


def test_a_valid_file_loads_with_degrees_converted_and_defaults_merged(tmp_path):
    data = copy.deepcopy(BASE)
    data["robot_defaults"] = {
        "max_speed": 0.3,
        "max_turn_rate_deg": 180,
        "battery": {"capacity": 50.0},
    }
    data["robots"][2]["battery"] = {"idle_power": 0.1}
    data["view"]["fov_deg"] = 90
    data["controller"] = {"kind": "go_to_point", "k_rho": 2.0}
    data["targets"].append(
        {"kind": "waypoints", "points": [[0, 0], [1, 0]], "speed": 0.1, "facing_deg": 45}
    )
    sc = load_scenario(write(tmp_path, data))
    assert sc.name == "unit" and sc.source == str(tmp_path / "s.yaml")
    assert sc.robots[0].heading == pytest.approx(math.pi / 2)
    assert sc.robots[1].heading == 0.0 and sc.robots[1].pan is None
    assert [r.limits.max_speed for r in sc.robots] == [0.3, 0.3, 0.2]
    assert sc.robots[0].limits.max_turn_rate == pytest.approx(math.pi)
    assert [r.battery.capacity for r in sc.robots] == [50.0, 50.0, 50.0]
    assert sc.robots[2].battery.idle_power == 0.1 and sc.robots[1].battery.idle_power == 0.5
    assert sc.view.fov == pytest.approx(math.pi / 2)
    assert sc.controller == PointController(k_rho=2.0)
    assert sc.targets[1] == Waypoints(points=((0, 0), (1, 0)), speed=0.1, facing=math.pi / 4)
    assert sc.policy.threshold == 0.5 and sc.sim.goal_motion == "extrapolate"
    sim = build_simulation(sc)
    assert sim.n_robots == 3 and sim.limits.max_speed.tolist() == [0.3, 0.3, 0.2]


def test_name_defaults_to_the_file_stem(tmp_path):
    data = copy.deepcopy(BASE)
    del data["name"]
    assert load_scenario(write(tmp_path, data, "hall-3.yaml")).name == "hall-3"
    assert isinstance(load_scenario(write(tmp_path, BASE)).controller, TrackingController)


ERRORS = [
    # (change, message regex); every message starts with the file name
    (
        lambda d: d["robots"][2].update(max_speed=-1),
        r"robots\[2\]\.max_speed: expected > 0 and finite, found -1$",
    ),
    (
        lambda d: d["robots"][2].update(max_speed="fast"),
        r"robots\[2\]\.max_speed: expected a number, found 'fast'$",
    ),
    (
        lambda d: d["robots"][0].update(max_sped=0.2),
        r"robots\[0\]\.max_sped: unknown key; did you mean 'max_speed'\?",
    ),
    (lambda d: d.update(robts=[]), r"s\.yaml: robts: unknown key; did you mean 'robots'\?"),
    (
        lambda d: d["robots"][1].pop("position"),
        r"robots\[1\]\.position: missing required key \(expected a point \[x, y\]\)",
    ),
    (
        lambda d: d["robots"][1].update(position=[1, 2, 3]),
        r"robots\[1\]\.position: expected a point \[x, y\], found \[1, 2, 3\]",
    ),
    (
        lambda d: d["robots"][0].update(heading_deg=".inf"),
        r"robots\[0\]\.heading_deg: expected a number, found '.inf'",
    ),
    (
        lambda d: d["robots"][0].update(battery={"capacity": 0}),
        r"robots\[0\]\.battery\.capacity: expected > 0, found 0$",
    ),
    (
        lambda d: d["robots"][0].update(battery={"capasity": 1}),
        r"robots\[0\]\.battery\.capasity: unknown key; did you mean 'capacity'\?",
    ),
    (
        lambda d: d.update(robot_defaults={"max_accel": -2}),
        r"robot_defaults\.max_accel: expected > 0, found -2$",
    ),
    (lambda d: d.update(robots=[]), r"robots: expected a list of at least 1 item\(s\), found \[\]"),
    (lambda d: d.update(robots={"a": 1}), r"robots: expected a list, found a mapping"),
    (
        lambda d: d["robots"].__setitem__(0, [0, 0]),
        r"robots\[0\]: expected a mapping of keys to values, found \[0, 0\]",
    ),
    (lambda d: d.pop("robots"), r"robots: missing required key"),
    (
        lambda d: d["sim"].pop("duration"),
        r"sim\.duration: missing required key \(expected a number\)",
    ),
    (
        lambda d: d["sim"].update(plan_dt=0.03),
        r"sim\.plan_dt: expected a whole multiple of dt = 0.02, found 0.03",
    ),
    (
        lambda d: d["sim"].update(goal_motion="hld"),
        r"sim\.goal_motion: expected one of \('hold', 'extrapolate'\), found 'hld'",
    ),
    (
        lambda d: d["sim"].update(record_every=2.5),
        r"sim\.record_every: expected an integer, found 2.5",
    ),
    (lambda d: d.pop("sim"), r"sim: missing required key \(expected a mapping\)"),
    (lambda d: d["view"].update(sigma="wide"), r"view\.sigma: expected a number, found 'wide'"),
    (lambda d: d["view"].update(sigma=-0.4), r"view\.sigma: expected > 0, found -0.4"),
    (
        lambda d: d["view"].update(fov_deg=400),
        r"view\.fov_deg: expected in \(0, 2\*pi\], found 400",
    ),
    (lambda d: d["view"].update(fov=1.0), r"view\.fov: unknown key; did you mean 'fov_deg'\?"),
    (lambda d: d["view"].pop("d_opt"), r"view\.d_opt: missing required key"),
    (
        lambda d: d.update(policy={"kind": "paper", "threshold": 2.0}),
        r"policy\.threshold: expected in \(0, 1\], found 2.0",
    ),
    (
        lambda d: d.update(policy={"kind": "paper", "hysteresis": -1}),
        r"policy\.hysteresis: expected in \[0, 1\), found -1",
    ),
    (
        lambda d: d.update(policy={"kind": "paper", "assignment": 3}),
        r"policy\.assignment: expected a string, found 3",
    ),
    (
        lambda d: d.update(planner={"threshold": 0.5}),
        r"s\.yaml: planner: the planner section is now part of policy",
    ),
    (
        lambda d: d.update(controller={"kind": "kanayma"}),
        r"controller\.kind: expected one of go_to_point, kanayama, pursuit, found 'kanayma'; "
        r"did you mean 'kanayama'\?",
    ),
    (
        lambda d: d.update(controller={"k_x": 1.0}),
        r"controller\.kind: missing required key "
        r"\(expected one of go_to_point, kanayama, pursuit\)",
    ),
    (
        lambda d: d.update(controller={"kind": "kanayama", "k_x": -1.0}),
        r"controller\.k_x: expected > 0, found -1.0",
    ),
    (
        lambda d: d.update(controller={"kind": "kanayama", "feedforward": 3}),
        r"controller\.feedforward: expected in \[0, 1\], found 3",
    ),
    (
        lambda d: d.update(controller={"kind": "go_to_point", "k_x": 1.0}),
        r"controller\.k_x: unknown key; "
        r"\(expected one of: arrive_radius, k_alpha, k_rho, kind, reverse\)",
    ),
    (
        lambda d: d["targets"][0].update(kind="constant_speed"),
        r"targets\[0\]\.kind: expected one of .*found 'constant_speed'; "
        r"did you mean 'constant_velocity'\?",
    ),
    (
        lambda d: d["targets"][0].update(start=[1]),
        r"targets\[0\]\.start: expected a point \[x, y\], found \[1\]",
    ),
    (
        lambda d: d["targets"][0].update(velocity=[0, 0]),
        r"targets\[0\]\.facing_deg: must be given for a still target \(velocity \(0, 0\)\)$",
    ),
    (
        lambda d: d["targets"].append(
            {"kind": "waypoints", "points": [[0, 0], [0, 0]], "speed": 1}
        ),
        r"targets\[1\]\.points\[0\]: and the next point coincide: \(0.0, 0.0\)$",
    ),
    (
        lambda d: d["targets"].append({"kind": "waypoints", "points": [[0, 0], "x"], "speed": 1}),
        r"targets\[1\]\.points\[1\]: expected a point \[x, y\], found 'x'",
    ),
    (
        lambda d: d["targets"].append(
            {"kind": "random_walk", "start": [0, 0], "speed": 1, "turn_std_deg": -5}
        ),
        r"targets\[1\]\.turn_std_deg: expected >= 0, found -5",
    ),
    (
        lambda d: d["targets"].append(
            {"kind": "random_walk", "start": [0, 0], "speed": 1, "bounds": [[0, 0]]}
        ),
        r"targets\[1\]\.bounds: expected a box \[\[xmin, ymin\], \[xmax, ymax\]\] or null",
    ),
    (lambda d: d["targets"][0].pop("start"), r"targets\[0\]\.start: missing required key"),
    (lambda d: d.update(seed=-1), r"seed: expected an integer >= 0, found -1"),
    (lambda d: d.update(seed="abc"), r"seed: expected an integer or null, found 'abc'"),
    (lambda d: d.update(name=5), r"name: expected a string, found 5"),
]


@pytest.mark.parametrize(("change", "pattern"), ERRORS)
def test_errors_name_file_key_path_expected_and_found(tmp_path, change, pattern):
    with pytest.raises(ScenarioError) as info:
        load_changed(tmp_path, change)
    message = str(info.value)
    assert message.startswith(str(tmp_path / "s.yaml") + ": ")
    assert re.search(pattern, message), message


def test_non_mapping_document_and_invalid_yaml(tmp_path):
    with pytest.raises(
        ScenarioError, match=r"s\.yaml: expected a mapping of keys to values, found \[1, 2\]"
    ):
        load_scenario(write(tmp_path, "[1, 2]\n"))
    with pytest.raises(ScenarioError, match=r"s\.yaml: invalid YAML"):
        load_scenario(write(tmp_path, "name: [unclosed\n"))


def test_duplicate_keys_are_rejected(tmp_path):
    text = yaml.safe_dump(BASE) + "name: again\n"
    with pytest.raises(ScenarioError, match=r"invalid YAML: .*duplicate key 'name'"):
        load_scenario(write(tmp_path, text))


def test_unknown_assignment_rule_fails_when_the_file_is_read(tmp_path):
    # a misspelt option is an error whatever else the file says (issue 11)
    with pytest.raises(ScenarioError, match=r"s\.yaml: policy(\.assignment)?: .*'gredy'"):
        load_changed(tmp_path, lambda d: d.update(policy={"kind": "paper",
                                                           "assignment": "gredy"}))


def test_unknown_names_and_missing_files():
    with pytest.raises(
        ScenarioError, match=r"unknown scenario 'paper-fig5'; did you mean 'paper-fig[46]'\?"
    ):
        load_scenario("paper-fig5")
    with pytest.raises(FileNotFoundError, match="no scenario file"):
        load_scenario("nowhere/at-all.yaml")


def test_builtins_ship_inside_the_package_and_load():
    assert {"paper-fig4", "paper-fig6"} <= set(builtin_names())
    for name in builtin_names():
        sc = load_scenario(name)
        assert sc.name == name and sc.source == f"builtin:{name}"
        assert sc.description
        assert "Numbering" in builtin_text(name)  # the set-up is documented in comments
        build_simulation(sc)


def test_random_walk_degrees_in_files(tmp_path):
    data = copy.deepcopy(BASE)
    data["targets"] = [
        {
            "kind": "random_walk",
            "start": [0, 0],
            "speed": 0.1,
            "heading_deg": 180,
            "turn_std_deg": 10,
            "bounds": [[-1, -1], [1, 1]],
        }
    ]
    model = load_scenario(write(tmp_path, data)).targets[0]
    assert model == RandomWalk(
        start=(0, 0),
        speed=0.1,
        heading=math.pi,
        turn_std=math.radians(10),
        bounds=((-1, -1), (1, 1)),
    )
