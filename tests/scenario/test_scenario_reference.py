"""The JSON Schema and reference page of scenario files follow the reader.

The schema is written from the live dataclasses (frontview.scenario.reference;
the docs render their reference page from it, tested in tests/test_docs.py);
these tests hold it to the reader both ways: every built-in scenario validates,
a misspelt key fails in both, every key the schema documents is one the reader
accepts (set to its documented default), and the reader's key lists appear in
full.
"""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest
import yaml

from frontview.errors import ScenarioError
from frontview.scenario import builtin_names, builtin_text, parse_scenario
from frontview.scenario import schema as scenario_schema_module
from frontview.scenario.reference import main, scenario_schema

jsonschema = pytest.importorskip("jsonschema")

SCHEMA = scenario_schema()
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
DEFS = SCHEMA["$defs"]


def builtin(name: str) -> dict[str, Any]:
    return yaml.safe_load(builtin_text(name))


def errors(doc: Any) -> list[str]:
    return [e.message for e in VALIDATOR.iter_errors(doc)]


def test_the_schema_is_a_valid_draft_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    json.dumps(SCHEMA, allow_nan=False)  # plain JSON: no inf or NaN defaults


@pytest.mark.parametrize("name", builtin_names())
def test_every_builtin_scenario_validates(name):
    assert errors(builtin(name)) == []


@pytest.mark.parametrize(("where", "edit"), [
    ("top level", lambda d: d.update(robot=d.pop("robots"))),
    ("sim", lambda d: d["sim"].update(dtt=0.02)),
    ("robots[0]", lambda d: d["robots"][0].update(max_sped=0.2)),
    ("robots[0] in radians", lambda d: d["robots"][0].update(heading=1.0)),
    ("robot_defaults.battery", lambda d: d.setdefault("robot_defaults", {}).update(
        battery={"capacty": 10})),
    ("targets[0]", lambda d: d["targets"][0].update(velocty=[0, 0])),
    ("controller", lambda d: d.update(controller={"kind": "kanayama", "kx": 1.0})),
    ("policy option", lambda d: d.update(policy={"kind": "paper", "asignment": "energy"})),
    ("policy name", lambda d: d.update(policy="papr")),
    ("sensor fov in radians", lambda d: d.update(perception={
        "tracker": "gnn", "sensor": {"kind": "camera", "fov": 2.0}})),
])
def test_a_misspelt_key_fails_in_the_schema_and_the_reader(where, edit):
    doc = builtin("paper-fig4")
    edit(doc)
    assert errors(doc), where
    with pytest.raises(ScenarioError):
        parse_scenario(doc, file="bad.yaml")


def test_a_misspelt_world_key_fails():
    doc = builtin("office")
    doc["world"]["obstacle"] = doc["world"].pop("obstacles")
    assert any("obstacle" in e for e in errors(doc))


def test_missing_required_keys_fail():
    doc = builtin("paper-fig4")
    del doc["sim"]["duration"]
    assert any("duration" in e for e in errors(doc))
    doc = builtin("paper-fig4")
    del doc["targets"]
    assert errors(doc)  # neither targets nor traffic


def test_the_schema_has_every_key_the_reader_lists():
    assert list(SCHEMA["properties"]) == list(scenario_schema_module.TOP_KEYS)
    perception = DEFS["Perception"]["else"]["properties"]
    from frontview.scenario import _perception

    for key in _perception.PERCEPTION_KEYS:
        assert key in perception
        # a key the walker does not know yet is described loosely: teach it
        assert "See frontview.scenario" not in perception[key].get("description", ""), key


def test_units_defaults_and_degrees_come_from_the_dataclasses():
    sim = DEFS["SimConfig"]["properties"]
    assert sim["dt"]["default"] == 0.02 and sim["dt"]["x-unit"] == "s"
    assert DEFS["SimConfig"]["required"] == ["duration"]
    limits = DEFS["Robot"]["properties"]
    assert limits["max_turn_rate_deg"]["x-unit"] == "deg/s"
    assert limits["max_turn_rate_deg"]["default"] == pytest.approx(229.183, abs=1e-3)
    assert limits["max_speed"]["x-unit"] == "m/s"
    assert DEFS["PanCamera"]["properties"]["max_pan_rate_deg"]["x-default"] == "inf"
    assert "fov_deg" in DEFS["ViewSpec"]["properties"]
    assert DEFS["Battery"]["properties"]["capacity"]["x-unit"] == "J"


# --- every documented key is accepted by the reader, at its documented default ----------


def _example(schema: dict[str, Any]) -> Any:
    """A value for a required key of a section built only for this test."""
    kind = schema.get("type")
    if kind == "number":
        return 0.1
    if kind == "array":
        items = schema.get("items", {})
        if items.get("type") == "array":
            return [[0.0, 0.0], [1.0, 0.0]]
        return [0.5, 0.5]
    pytest.skip(f"no example value for {schema}")


def _filled(definition: str, kind: str | None = None) -> dict[str, Any]:
    """A mapping of ``definition`` with its required keys (and ``kind``)."""
    node = DEFS[definition]
    out: dict[str, Any] = {} if kind is None else {"kind": kind}
    for key in node.get("required", []):
        if key != "kind":
            out[key] = _example(node["properties"][key])
    return out


def _cases() -> list[tuple[str, str, Any]]:
    """(label, base scenario, edit setting one documented key to its default)."""
    cases: list[tuple[str, str, Any]] = []

    def keys(definition: str) -> list[tuple[str, Any]]:
        props = DEFS[definition]["properties"]
        return [(k, v["default"]) for k, v in props.items() if "default" in v and k != "kind"]

    def put(path: tuple[Any, ...], value: Any):
        def edit(doc: dict[str, Any]) -> None:
            node = doc
            for step in path[:-1]:
                node = node.setdefault(step, {}) if isinstance(step, str) else node[step]
            node[path[-1]] = value
        return edit

    for definition, path in (("SimConfig", ("sim",)), ("ViewSpec", ("view",)),
                             ("Robot", ("robots", 0)), ("RobotDefaults", ("robot_defaults",)),
                             ("Battery", ("robot_defaults", "battery")),
                             ("PanCamera", ("robot_defaults", "camera"))):
        for key, value in keys(definition):
            cases.append((f"{'.'.join(map(str, path))}.{key}", "paper-fig4",
                          put((*path, key), value)))
    for dispatcher, top in (("Controller", "controller"), ("Policy", "policy")):
        node = DEFS[dispatcher].get("else", DEFS[dispatcher])
        for branch in node["allOf"]:
            kind = branch["if"]["properties"]["kind"]["const"]
            definition = branch["then"]["$ref"].rsplit("/", 1)[1]
            for key, value in keys(definition):
                cases.append((f"{top}[{kind}].{key}", "paper-fig4",
                              put((top,), {**_filled(definition, kind), key: value})))
    for branch in DEFS["Target"]["allOf"]:
        kind = branch["if"]["properties"]["kind"]["const"]
        definition = branch["then"]["$ref"].rsplit("/", 1)[1]
        moving = next((t for t in builtin("paper-fig4")["targets"] if t["kind"] == kind), {})
        facing = {"facing_deg": 0.0} if "facing_deg" in DEFS[definition]["properties"] else {}
        for key, value in keys(definition):  # a still target must be given its facing
            target = {**_filled(definition, kind), **moving, **facing, key: value}
            if key == "facing_deg" and not moving:
                continue
            cases.append((f"targets[{kind}].{key}", "paper-fig4", put(("targets", 0), target)))
    for definition, path in (("NavigationParams", ("navigation",)), ("Traffic", ("traffic",)),
                             ("ArrivalProcess", ("traffic", "arrivals"))):
        for key, value in keys(definition):
            cases.append((f"{'.'.join(path)}.{key}", "crowded", put((*path, key), value)))
    idle = DEFS["IdlePolicy"]["else"]["properties"]
    for key, prop in idle.items():
        if "default" in prop:
            cases.append((f"idle.{key}", "office", put(("idle",), {key: prop["default"]})))
    stages = {"TargetSensor": "sensor", "Tracker": "tracker", "PoseSensor": "pose_sensor",
              "Localizer": "localizer"}
    for definition, key in stages.items():
        for branch in DEFS[definition]["else"]["allOf"]:
            kind = branch["if"]["properties"]["kind"]["const"]
            variant = branch["then"]["$ref"].rsplit("/", 1)[1]
            for option, value in keys(variant):
                cases.append((f"perception.{key}[{kind}].{option}", "paper-fig4", put(
                    ("perception",), {"preset": "estimated", key: {"kind": kind,
                                                                   option: value}})))
    for part, definition in (("ranging", "RangingModel"), ("odometry", "OdometryModel"),
                             ("faults", "FaultGenerator")):
        for option, value in keys(definition):
            cases.append((f"perception.pose_sensor.{part}.{option}", "paper-fig4", put(
                ("perception",), {"preset": "estimated",
                                  "pose_sensor": {"kind": "beacon", part: {option: value}}})))
    for option, value in keys("FaultDetector"):
        cases.append((f"perception.localizer.detector.{option}", "paper-fig4", put(
            ("perception",), {"preset": "estimated",
                              "localizer": {"kind": "beacon", "detector": {option: value}}})))
    return cases


CASES = _cases()


def test_there_are_many_documented_keys_to_check():
    assert len(CASES) > 120


@pytest.mark.parametrize(("label", "base", "edit"), CASES, ids=[c[0] for c in CASES])
def test_every_documented_key_is_read_at_its_default(label, base, edit):
    doc = copy.deepcopy(builtin(base))
    edit(doc)
    assert errors(doc) == [], label
    parse_scenario(doc, file=f"{label}.yaml")


# --- the command line -------------------------------------------------------------------


def test_main_prints_the_schema(capsys):
    assert main([]) == 0
    assert json.loads(capsys.readouterr().out) == SCHEMA
