"""Tests of ``frontview plan INPUT.json``."""

from __future__ import annotations

import io
import json
import math
import re

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.cli import main
from frontview.placement import optimal_position

SPEC = {"d_opt": 2.0, "sigma": 0.4}
# side by side facing +y (90 degrees): one camera; a third target far away
TARGETS = [[0.0, 0.0, 90.0], [1.0, 0.0, 90.0], [30.0, 0.0, 0.0]]
ROBOTS = [[0.0, 3.0], [4.0, 0.0, 90.0], [31.0, 1.0]]


def request(**overrides):
    data = {"spec": dict(SPEC), "robots": ROBOTS, "targets": TARGETS}
    data.update(overrides)
    return data


def run(tmp_path, capsys, data, *extra, raw=None):
    path = tmp_path / "in.json"
    path.write_text(raw if raw is not None else json.dumps(data), encoding="utf-8")
    code = main(["plan", str(path), *extra])
    out, err = capsys.readouterr()
    return code, out, err, str(path)


def test_plan_prints_the_plan(tmp_path, capsys):
    code, out, err, _ = run(tmp_path, capsys, request())
    assert code == 0 and err == ""
    plan = json.loads(out)
    assert plan["groups"] == [[0, 1], [2]]
    assert plan["assignment"] == [0, 2]
    assert plan["released"] == [1] and plan["unobserved"] == []
    assert plan["observer"] == [0, 0, 2]
    assert plan["robot_goals"][1] is None
    # degrees at the file edge: target 0 at 90 deg faces +y, so goal 0 is above the pair
    pair = np.array([[0.0, 0.0, math.pi / 2], [1.0, 0.0, math.pi / 2]])
    expected = optimal_position(pair, ViewSpec(2.0, 0.4)).position
    np.testing.assert_allclose(plan["goals"][0], expected)
    np.testing.assert_allclose(plan["goals"][1], [32.0, 0.0], atol=1e-12)


def test_radians_give_the_same_plan(tmp_path, capsys):
    rad = [[x, y, math.radians(a)] for x, y, a in TARGETS]
    _, deg_out, _, _ = run(tmp_path, capsys, request())
    _, rad_out, _, _ = run(tmp_path, capsys, request(targets=rad, angles="rad"))
    a, b = json.loads(deg_out), json.loads(rad_out)
    assert a["groups"] == b["groups"] and a["assignment"] == b["assignment"]
    np.testing.assert_allclose(a["goals"], b["goals"], atol=1e-12)


def test_out_file_is_written_atomically(tmp_path, capsys):
    out_file = tmp_path / "plans" / "plan.json"
    code, out, _, _ = run(tmp_path, capsys, request(), "--out", str(out_file))
    assert code == 0
    assert json.loads(out_file.read_text()) == json.loads(out)
    assert [p.name for p in out_file.parent.iterdir()] == ["plan.json"]  # no temporary left


def test_stdin(monkeypatch, capsys):
    monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps(request())))
    assert main(["plan", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["groups"] == [[0, 1], [2]]


def test_options_previous_and_energy(tmp_path, capsys):
    # robot 0 served the pair; now robot 1 sits a little nearer its goal, within the margin
    _, first, _, _ = run(tmp_path, capsys, request())
    goal = json.loads(first)["goals"][0]
    robots = [[goal[0], goal[1] + 1.0], [goal[0], goal[1] + 0.9], [31.0, 1.0]]
    data = request(robots=robots, previous=json.loads(first),
                   options={"assignment": "hungarian", "hysteresis": 0.2})
    _, out, _, _ = run(tmp_path, capsys, data)
    assert json.loads(out)["assignment"] == [0, 2]
    data["options"] = {"assignment": "hungarian", "hysteresis": 0.0}
    _, out, _, _ = run(tmp_path, capsys, data)
    assert json.loads(out)["assignment"] == [1, 2]
    # energy: robot 1 has used much more energy, so robot 0 keeps the job even without
    # hysteresis (cost 1.0 against 0.9 + 2 * 5)
    data = request(robots=robots, energy_used=[0.0, 5.0, 0.0], available=[True, True, True],
                   options={"assignment": "energy", "assignment_options": {"weight": 2.0},
                            "hysteresis": 0.0})
    code, out, _, _ = run(tmp_path, capsys, data)
    assert code == 0 and json.loads(out)["policy"] == "energy"
    assert json.loads(out)["assignment"] == [0, 2]


def test_help_says_what_it_writes(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["plan", "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    assert "stdout" in text and "--out FILE" in text and "atomically" in text


@pytest.mark.parametrize(
    ("data", "match"),
    [
        (request(options={"threshold": -0.5}), r"options.threshold must be in \(0, 1\], got -0.5"),
        (request(options={"assignment": "closest"}),
         r"options.assignment: unknown assignment rule 'closest' \(choose from energy, greedy, "
         r"hungarian\)"),
        (request(options={"treshold": 0.5}),
         r"unknown key 'options.treshold' \(did you mean 'threshold'\?\)"),
        (request(options={"assignment": "energy", "assignment_options": {"weight": -1}}),
         r"options.assignment: options.assignment_options.weight must be >= 0, got -1"),
        (request(robotz=[]), r"unknown key 'robotz' \(did you mean 'robots'\?\)"),
        (request(spec={"d_opt": 2.0, "sigma": -0.4}), r"spec.sigma must be > 0, got -0.4"),
        (request(spec={"d_opt": 2.0}), r"spec.sigma is required"),
        (request(spec={"d_opt": 2.0, "sigma": 0.4, "fov": 400}),
         r"spec.fov must be in \(0, 360\] degrees, got 400"),
        (request(targets=[[0, 0, 90], [1, 0]]),
         r"targets\[1\] must be a list of 3 numbers, got \[1, 0\]"),
        (request(targets=[[0, 0, "north"]]),
         r"targets\[0\]\[2\] must be a finite number, got 'north'"),
        (request(robots=[[0, 0], [1]]),
         r"robots\[1\] must be a list of at least 2 numbers, got \[1\]"),
        (request(available=[True, False]),
         r"available has 2 entries, expected 3 \(one per robot\)"),
        (request(available=[True, 1, True]), r"available\[1\] must be true or false, got 1"),
        (request(energy_used=[0, -2, 0]), r"energy_used\[1\] must be >= 0, got -2"),
        (request(angles="grad"), r"angles must be 'deg' or 'rad', got 'grad'"),
        (request(previous={"groups": [[0]]}), r"previous: plan is missing key\(s\)"),
        ({"robots": [], "targets": []}, r"spec is required"),
    ],
)
def test_bad_input_names_file_field_and_value(tmp_path, capsys, data, match):
    code, out, err, path = run(tmp_path, capsys, data)
    assert code == 2 and out == ""
    assert err.startswith(f"frontview plan: error: {path}: ")
    assert re.search(match, err), err


def test_nan_in_json_is_rejected(tmp_path, capsys):
    raw = json.dumps(request()).replace("[1.0, 0.0, 90.0]", "[1.0, NaN, 90.0]")
    code, _, err, path = run(tmp_path, capsys, None, raw=raw)
    assert code == 2
    want = "targets[1][1] must be a finite number (JSON has no NaN or Infinity), got NaN"
    assert f"{path}: {want}" in err


def test_invalid_json_and_missing_file(tmp_path, capsys):
    code, _, err, path = run(tmp_path, capsys, None, raw='{"spec": {"d_opt": 2,}')
    assert code == 2 and f"{path}: invalid JSON at line 1 column 22" in err
    code = main(["plan", str(tmp_path / "nope.json")])
    assert code == 2
    assert f"{tmp_path / 'nope.json'}: no such file" in capsys.readouterr().err
    code, _, err, _ = run(tmp_path, capsys, None, raw="[1, 2]")
    assert code == 2 and "the input must be a JSON object, got list" in err
