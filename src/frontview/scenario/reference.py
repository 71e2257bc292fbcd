"""The scenario-file format as a JSON Schema, from the live dataclasses.

One walk over the parameter dataclasses the reader fills
(:mod:`frontview.scenario.schema`, :mod:`frontview.scenario._world`,
:mod:`frontview.scenario._perception`) writes a JSON Schema (draft 2020-12)
of the format: keys and their types from the fields' type hints (as the
reader converts them), defaults from the fields, fields in a class's
``ANGLES`` as ``<field>_deg`` in degrees, descriptions and units from the
numpydoc ``Parameters`` sections, the ``kind`` choices from the registries
(controllers, target motion, bodies, policies and their ``Options``,
sensors, trackers, localizers). The documentation renders its scenario
reference page from this schema (``docs/_ext/scenario_reference.py``), so the
page, the schema and the reader cannot drift apart unnoticed: the test suite
validates every built-in scenario against it and reads every documented key
back through the reader.

The schema checks key names, types, required keys and choices (an editor
completes and flags them); ranges, geometry and cross-field rules stay the
reader's. Two annotations that validators ignore: ``x-unit`` (the unit of a
value as written in files) and ``x-source`` (the class a mapping is read into).

    python -m frontview.scenario.reference > scenario.schema.json

Examples
--------
>>> schema = scenario_schema()
>>> schema["$schema"]
'https://json-schema.org/draft/2020-12/schema'
>>> schema["$defs"]["SimConfig"]["properties"]["dt"]["default"]
0.02
>>> schema["$defs"]["RobotDefaults"]["properties"]["max_turn_rate_deg"]["x-unit"]
'deg/s'
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
import sys
import types
import typing
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from ._schema_text import (
    in_degrees,
    json_value,
    params,
    plain,
    shown,
    summary,
    unit_of,
    without_default,
)

__all__ = ["SOURCE", "UNIT", "main", "scenario_schema"]

DRAFT = "https://json-schema.org/draft/2020-12/schema"
UNIT = "x-unit"
"""Annotation keyword (ignored by validators) giving a key's unit as written in files."""
SOURCE = "x-source"
"""Annotation keyword naming the Python class a mapping is read into."""

_POINT = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
_NULL = {"type": "null"}


# --- types ---------------------------------------------------------------------------------


def _choices(doc_type: str) -> list[str] | None:
    """``{"a", "b"}`` in a numpydoc type: the choices."""
    match = re.fullmatch(r"\{(.*)\}(?:,? optional)?", doc_type.strip())
    if match is None:
        return None
    return [c.strip().strip("'\"") for c in match[1].split(",")]


def _type_schema(tp: Any, doc_type: str = "") -> dict[str, Any]:
    """The JSON Schema of a value of type hint ``tp`` as the reader reads it."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        rest = [a for a in args if a is not type(None)]
        base: dict[str, Any]
        if float in rest:  # float | FloatArray: a number in files (one value for every robot)
            base = {"type": "number"}
        elif len(rest) == 1:
            base = _type_schema(rest[0], doc_type)
        else:
            base = {"anyOf": [_type_schema(a) for a in rest]}
        return {"anyOf": [base, _NULL]} if type(None) in args else base
    if origin is typing.Literal:
        return {"enum": list(args)}
    if tp is bool:
        return {"type": "boolean"}
    if tp is int:
        return {"type": "integer"}
    if tp is float:
        return {"type": "number"}
    if tp is str:
        choices = _choices(doc_type)
        return {"type": "string", **({"enum": choices} if choices else {})}
    if origin is tuple:
        if args == (float, float):
            return dict(_POINT)
        if len(args) == 2 and args[1] is Ellipsis:
            return {"type": "array", "items": _type_schema(args[0])}
        return {"type": "array", "prefixItems": [_type_schema(a) for a in args],
                "minItems": len(args), "maxItems": len(args), "items": False}
    if dataclasses.is_dataclass(tp):
        return {"$ref": f"#/$defs/{getattr(tp, '__name__', '')}"}
    return {}


class _Walk:
    """Collects ``$defs`` while the top-level schema is written."""

    def __init__(self) -> None:
        self.defs: dict[str, dict[str, Any]] = {}

    def ref(self, name: str, build: Callable[[], dict[str, Any]]) -> dict[str, Any]:
        if name not in self.defs:
            self.defs[name] = {}  # a placeholder against recursion
            self.defs[name] = build()
        return {"$ref": f"#/$defs/{name}"}

    def fields(self, cls: Any, *, exclude: Iterable[str] = (), angles: Iterable[str] | None = None,
               docs: Iterable[Any] = ()) -> dict[str, dict[str, Any]]:
        """File key -> schema of the init fields of dataclass ``cls``."""
        hints = typing.get_type_hints(cls)
        angle_set = set(getattr(cls, "ANGLES", ()) if angles is None else angles)
        entries = params(cls, *docs)
        out: dict[str, dict[str, Any]] = {}
        for f in dataclasses.fields(cls):
            if not f.init or f.name in set(exclude) or f.name.startswith("_"):
                continue
            degrees = f.name in angle_set
            doc_type, text = entries.get(f.name, ("", ""))
            tp = hints[f.name]
            union = typing.get_origin(tp) in (typing.Union, types.UnionType)
            if dataclasses.is_dataclass(tp) or (union and any(
                    dataclasses.is_dataclass(a) for a in typing.get_args(tp))):
                inner = next(a for a in (tp, *typing.get_args(tp)) if dataclasses.is_dataclass(a))
                prop = self.dataclass(inner)
                if type(None) in typing.get_args(tp):
                    prop = {"anyOf": [prop, _NULL]}
            else:
                prop = _type_schema(tp, doc_type)
            out[f"{f.name}_deg" if degrees else f.name] = _annotate(
                prop, f, text, degrees)
        return out

    def dataclass(self, cls: Any, *, name: str | None = None, extra: Mapping[str, Any] = {},
                  exclude: Iterable[str] = (), angles: Iterable[str] | None = None,
                  docs: Iterable[Any] = (), description: str | None = None) -> dict[str, Any]:
        """A ``$defs`` entry for dataclass ``cls`` (unknown keys rejected); its ``$ref``."""
        def build() -> dict[str, Any]:
            props = {**extra, **self.fields(cls, exclude=exclude, angles=angles, docs=docs)}
            required = [k for k, v in props.items() if v.pop("x-required", False)]
            return _object(props, required, description or summary(cls),
                           f"{cls.__module__}.{cls.__qualname__}")
        return self.ref(name or cls.__name__, build)

    def by_kind(self, registry: Mapping[str, Any], *, options: Callable[[Any], Any] = lambda c: c,
                docs: Callable[[Any], Iterable[Any]] = lambda c: ()) -> dict[str, Any]:
        """A mapping with ``kind`` (a registered name) and that class's fields."""
        names = sorted(registry)
        branches = []
        for kind in names:
            cls = options(registry[kind])
            kind_prop = {"const": kind, "description": plain(summary(registry[kind]))}
            ref = self.dataclass(cls, extra={"kind": kind_prop}, docs=docs(registry[kind]))
            self.defs[ref["$ref"].rsplit("/", 1)[1]].setdefault("required", []).insert(0, "kind")
            branches.append({"if": {"properties": {"kind": {"const": kind}}, "required": ["kind"]},
                             "then": ref})
        return {"type": "object", "required": ["kind"],
                "properties": {"kind": {"enum": names}}, "allOf": branches}


def _annotate(prop: dict[str, Any], f: dataclasses.Field[Any], text: str,
              degrees: bool) -> dict[str, Any]:
    prop = dict(prop)
    unit = "m" if _is_position(prop) else unit_of(text, degrees)
    if f.default is not dataclasses.MISSING:
        value = json_value(f.default, degrees)
        if value is not dataclasses.MISSING:
            prop["default"] = value
        elif isinstance(f.default, float):
            prop["x-default"] = shown(f.default, degrees)
        if prop.get("default") is not None or "x-default" in prop:
            text = without_default(text)
    elif f.default_factory is dataclasses.MISSING:
        prop["x-required"] = True
    if degrees:
        text = in_degrees(text)
    if text:
        prop["description"] = plain(text)
    if unit:
        prop[UNIT] = unit
    return prop


def _is_position(schema: Mapping[str, Any]) -> bool:
    """A point, a list of points or a box: positions, in metres."""
    for s in (schema, *schema.get("anyOf", ())):
        items = s.get("items")
        if s == _POINT or (isinstance(items, dict) and (items == _POINT or items.get("items")
                                                        == _POINT)):
            return True
        if s.get("prefixItems") and all(p == _POINT for p in s["prefixItems"]):
            return True
    return False


def _object(props: dict[str, Any], required: list[str], description: str = "",
            source: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {"type": "object"}
    if description:
        out["description"] = plain(description)
    if source:
        out[SOURCE] = source
    out["properties"] = props
    if required:
        out["required"] = required
    out["additionalProperties"] = False
    return out


def _key(schema: dict[str, Any], description: str, *, unit: str = "", default: Any = None,
         has_default: bool = False) -> dict[str, Any]:
    out = {**schema, "description": description}
    if unit:
        out[UNIT] = unit
    if has_default:
        out["default"] = default
    return out


# --- the format --------------------------------------------------------------------------


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a scenario file, from the live dataclasses.

    Returns
    -------
    dict
        JSON-able; ``$defs`` holds one entry per mapping type, each with an
        ``x-source`` annotation naming the class it is read into, and keys
        with an ``x-unit`` annotation where they have a unit.
    """
    from ..bodies import BODIES, PanCamera
    from ..config import IDLE_POLICIES, IdlePolicy, SimConfig
    from ..controllers.base import Controller
    from ..controllers.registry import CONTROLLERS
    from ..dynamics.battery import Battery
    from ..dynamics.unicycle import UnicycleLimits
    from ..evaluation import ViewSpec
    from ..policies.registry import POLICIES
    from ..targets.registry import MOTION_MODELS
    from . import schema as s

    w = _Walk()
    scenario_docs = params(s.Scenario)
    w.dataclass(SimConfig)
    w.dataclass(ViewSpec, angles=s.VIEW_ANGLES)
    body_keys = {
        "body": _key({"enum": sorted(BODIES)}, "A registered robot body "
                     "(frontview.bodies.BODIES).", default="unicycle", has_default=True),
        "battery": w.dataclass(Battery),
        "camera": w.dataclass(PanCamera),
    }
    robot_doc = params(s.RobotSpec)
    pose: dict[str, Any] = {}
    for key in s.ROBOT_POSE_KEYS:
        name = key.removesuffix("_deg")
        degrees = key != name
        _, text = robot_doc.get(name, ("", ""))
        text = in_degrees(text) if degrees else text
        value: dict[str, Any] = _POINT if name == "position" else {"type": "number"}
        default = {"heading": 0.0}.get(name)
        pose[key] = _key(value, plain(text), unit=unit_of(text, degrees), default=default,
                         has_default=name == "heading")
    limits = w.fields(UnicycleLimits)
    for prop in limits.values():
        prop.pop("x-required", None)
    w.defs["RobotDefaults"] = _object(
        {**limits, **body_keys}, [], "Defaults for every robot: the UnicycleLimits fields, "
        "battery, camera and body.", "frontview.scenario.schema.RobotSpec")
    w.defs["Robot"] = _object(
        {**pose, **limits, **body_keys}, ["position"], "One robot: its start pose, and any "
        "robot_defaults key for this robot alone.", "frontview.scenario.schema.RobotSpec")
    w.defs["Controller"] = {**w.by_kind(CONTROLLERS), "description": plain(
        summary(Controller))}
    w.defs["Target"] = {**w.by_kind(MOTION_MODELS), "description": "A target and its "
                        "registered motion model (kind)."}
    policy_kinds = w.by_kind(POLICIES, options=lambda c: c.Options,
                             docs=lambda c: (sys.modules[c.__module__], c))
    w.defs["Policy"] = {"description": "The team policy: a registered name, or a mapping with "
                        "kind and its options.",
                        "if": {"type": "string"}, "then": {"enum": sorted(POLICIES)},
                        "else": policy_kinds}
    idle = w.fields(IdlePolicy)
    w.defs["IdlePolicy"] = {"description": plain(summary(IdlePolicy)),
                            "if": {"type": "string"}, "then": {"enum": list(IDLE_POLICIES)},
                            "else": _object(idle, [], "", "frontview.config.IdlePolicy")}
    _world_defs(w)
    _perception_def(w)

    described = {"name": "Default: the file's stem.", "description": "Free text.",
                 "seed": "The run's seed (>= 0); frontview run --seed overrides it.",
                 "robots": "At least one robot; robot 0 is camera 1 in plots.",
                 "targets": "Targets with a motion model; may be omitted when traffic brings "
                            "them. Target 0 is object 1 in plots."}
    refs = {"sim": "SimConfig", "view": "ViewSpec", "controller": "Controller",
            "robot_defaults": "RobotDefaults", "policy": "Policy", "world": "Region",
            "navigation": "NavigationParams", "traffic": "Traffic", "idle": "IdlePolicy",
            "perception": "Perception"}
    nullable = {"controller", "robot_defaults", "policy", "world", "navigation", "traffic",
                "idle", "perception", "seed", "personal_space", "foresight"}
    props: dict[str, Any] = {}
    for key in s.TOP_KEYS:
        text = described.get(key) or scenario_docs.get(key, ("", ""))[1]
        if key in refs:
            schema: dict[str, Any] = {"$ref": f"#/$defs/{refs[key]}"}
            text = text or w.defs[refs[key]].get("description", "")
        elif key == "robots":
            schema = {"type": "array", "items": {"$ref": "#/$defs/Robot"}, "minItems": 1}
        elif key == "targets":
            schema = {"type": "array", "items": {"$ref": "#/$defs/Target"}}
        elif key == "seed":
            schema = {"type": "integer", "minimum": 0}
        elif key == "personal_space":
            schema = {"type": "number", "minimum": 0}
        elif key == "foresight":
            schema = {"type": "number", "minimum": 0, "maximum": s.MAX_FORESIGHT}
        else:
            schema = {"type": "string"}
        if key in nullable:
            schema = {"anyOf": [schema, _NULL]}
        props[key] = {**schema, "description": plain(text)}
    props["description"]["default"] = ""
    props["personal_space"].update({"default": 0.0, UNIT: "m"})
    props["foresight"].update({"default": 0.0, UNIT: "s"})
    out = {
        "$schema": DRAFT,
        "title": "frontview scenario",
        "description": "A frontview scenario file (YAML or JSON). Angles are in degrees as "
                       "<name>_deg keys; everything else SI: metres, seconds, joules.",
        **_object(props, ["sim", "view", "robots"]),
        "anyOf": [{"required": ["targets"]}, {"required": ["traffic"]}],
        "dependentRequired": {k: ["world"] for k in ("navigation", "traffic", "idle")},
        "$defs": dict(sorted(w.defs.items())),
    }
    return out


def _world_defs(w: _Walk) -> None:
    from ..targets.visitors import ArrivalProcess, Traffic, Visitor
    from ..world import navigation
    from ..world._fields import CIRCLE_SIDES
    from ..world.region import Region
    from . import _world

    segment = {"type": "array", "items": _POINT, "minItems": 2, "maxItems": 2}
    doors = {"type": "object", "additionalProperties": segment}
    numbers = {"type": "array", "items": {"type": "number"}}
    obstacle = {"anyOf": [
        {"type": "array", "items": _POINT, "minItems": 3},
        _object({"rect": {**numbers, "minItems": 4, "maxItems": 4,
                          "description": "[xmin, ymin, xmax, ymax]", UNIT: "m"}}, ["rect"]),
        _object({"circle": {**numbers, "minItems": 3, "maxItems": 3,
                            "description": "[x, y, radius]", UNIT: "m"},
                 "sides": {"type": "integer", "minimum": 3, "default": CIRCLE_SIDES,
                           "description": "Sides of the polygon drawn for the circle."}},
                ["circle"]),
    ]}
    keys = getattr(sys.modules[Region.__module__], "_MAPPING_KEYS",
                   ("boundary", "obstacles", "entrances", "exits"))
    region = {
        "boundary": _key({"type": "array", "items": _POINT, "minItems": 3},
                         "Outline of the region S, a simple polygon [[x, y], ...].", unit="m"),
        "obstacles": _key({"type": "array", "items": obstacle}, "Obstacles inside S: "
                          "polygons, {rect: [xmin, ymin, xmax, ymax]} or {circle: [x, y, r]}.",
                          unit="m"),
        "entrances": _key({"anyOf": [doors, _NULL]}, "Doorways where targets enter, by name: "
                          "name: [[x0, y0], [x1, y1]] on the boundary.", unit="m"),
        "exits": _key({"anyOf": [doors, _NULL]}, "Doorways where targets leave, by name "
                      "(a name may be both an entrance and an exit).", unit="m"),
    }
    w.defs["Region"] = _object({k: region[k] for k in keys if k in region}, ["boundary"],
                               summary(Region), "frontview.world.Region")
    w.dataclass(navigation.NavigationParams, exclude=("max_speed", "dt"),
                description=summary(navigation.NavigationParams) + " max_speed and dt come from "
                "the robots and the sim.")
    w.dataclass(Visitor)
    arrival = w.fields(ArrivalProcess)
    names = {"anyOf": [{"type": "array", "items": {"type": "string"}},
                       {"type": "object", "additionalProperties": {"type": "number",
                                                                   "exclusiveMinimum": 0}},
                       _NULL]}
    for key in ("entrances", "exits"):
        arrival[key] = {**names, **{k: v for k, v in arrival[key].items() if k != "anyOf"}}
    arrival["speed"] = {**arrival["speed"], "anyOf": [{"type": "number"}, _POINT]}
    arrival["speed"].pop("type", None)
    allowed = getattr(_world, "_ARRIVAL_KEYS", tuple(arrival))
    required = [k for k, v in arrival.items() if v.pop("x-required", False)]
    w.defs["ArrivalProcess"] = _object({k: v for k, v in arrival.items() if k in allowed},
                                       required, summary(ArrivalProcess),
                                       "frontview.targets.visitors.ArrivalProcess")
    traffic = w.fields(Traffic)
    traffic["visitors"] = {**traffic["visitors"], "description": "Explicit walkers."}
    traffic["arrivals"] = {**traffic["arrivals"], "description": "A seeded Poisson process "
                           "of walkers."}
    allowed = getattr(_world, "_TRAFFIC_KEYS", tuple(traffic))
    w.defs["Traffic"] = {**_object({k: v for k, v in traffic.items() if k in allowed}, [],
                                   summary(Traffic), "frontview.targets.visitors.Traffic"),
                         "anyOf": [{"required": ["visitors"]}, {"required": ["arrivals"]}]}


def _stage(w: _Walk, name: str, kinds: Mapping[str, tuple[Any, dict[str, Any]]],
           description: str) -> dict[str, Any]:
    """A perception stage: a registered name, or a mapping with ``kind`` and its options."""
    branches = []
    for kind, (cls, props) in kinds.items():
        ref_name = f"{name}:{kind}"
        kind_prop = {"const": kind, "description": plain(summary(cls)) if cls else ""}
        w.defs[ref_name] = _object({"kind": kind_prop, **props}, ["kind"], "",
                                   f"{cls.__module__}.{cls.__qualname__}" if cls else "")
        branches.append({"if": {"properties": {"kind": {"const": kind}}, "required": ["kind"]},
                         "then": {"$ref": f"#/$defs/{ref_name}"}})
    names = sorted(kinds)
    w.defs[name] = {"description": description, "if": {"type": "string"},
                    "then": {"enum": names},
                    "else": {"type": "object", "required": ["kind"],
                             "properties": {"kind": {"enum": names}}, "allOf": branches}}
    return {"$ref": f"#/$defs/{name}"}


def _perception_def(w: _Walk) -> None:
    """The ``perception`` section: stages by registered name, from the live registries."""
    import importlib

    p = importlib.import_module("frontview.scenario._perception")
    from ..perception import LocalizerParams
    from ..perception.base import LOCALIZERS, TRACKERS
    from ..sensors.base import SENSORS

    keys = tuple(getattr(p, "PERCEPTION_KEYS", ()))
    spec_doc = params(getattr(p, "PerceptionSpec", None) or "")
    loc_fields = w.fields(LocalizerParams)
    for prop in loc_fields.values():
        prop.pop("x-required", None)

    def role(r: str) -> dict[str, Any]:
        return {k: SENSORS[k] for k in SENSORS if getattr(SENSORS[k], "role", "") == r}

    def options(cls: Any, **kw: Any) -> dict[str, Any]:
        if not dataclasses.is_dataclass(cls):
            return {}
        props = w.fields(cls, **kw)
        for prop in props.values():
            prop.pop("x-required", None)
        return props

    tracker_options = getattr(sys.modules.get("frontview.perception.tracker"), "TrackerOptions",
                              None)
    parts = dict(getattr(p, "_POSE_SENSOR_PARTS", {}))
    pose_numbers = tuple(getattr(p, "_POSE_SENSOR_NUMBERS", ()))
    loc_numbers = tuple(getattr(p, "_LOCALIZER_NUMBERS", ()))
    starts = list(getattr(p, "_STARTS", ("multistart", "dead-reckoning")))
    from ..perception import FaultDetector

    beacon_pose = {"beacons": _key({"type": "array", "items": _POINT, "minItems": 1},
                                   "Beacon positions; default (preset estimated): the corners "
                                   "of the scene, 1 m out.", unit="m"),
                   **{k: {**w.dataclass(c), "description": plain(summary(c))}
                      for k, c in parts.items()},
                   **{k: loc_fields[k] for k in pose_numbers if k in loc_fields}}
    detector = {"anyOf": [w.dataclass(FaultDetector), _NULL], "description": plain(
        loc_fields.get("detector", {}).get("description", "Residual tests; null: plain "
                                           "eq. (6)."))}
    beacon_loc = {"detector": detector,
                  "start": {**loc_fields.get("start", {}), "enum": starts},
                  **{k: loc_fields[k] for k in loc_numbers if k in loc_fields}}
    beacon_loc["start"].pop("type", None)
    known: dict[str, Callable[[], dict[str, Any]]] = {
        "preset": lambda: _key({"enum": ["perfect", "estimated"]}, "The base the other keys "
                               "change: perfect knowledge, or every stage estimated with its "
                               "defaults.", default="perfect", has_default=True),
        "sensor": lambda: _stage(w, "TargetSensor", {
            k: (c, options(c, exclude=("fixed",), angles=("fov",))) for k, c in
            role("targets").items()}, "The target sensor (with a tracker): a registered "
            "sensor of targets, or a mapping with kind and its options."),
        "tracker": lambda: _stage(w, "Tracker", {
            "perfect": (None, {}), **{k: (c, options(tracker_options)) for k, c in
                                      TRACKERS.items()}},
            "The multi-target tracker: perfect (the truth) or a registered tracker."),
        "pose_sensor": lambda: _stage(w, "PoseSensor", {
            k: (c, {} if k == "perfect" else beacon_pose) for k, c in role("poses").items()},
            "The sensor the localizer reads (with a localizer other than perfect)."),
        "localizer": lambda: _stage(w, "Localizer", {
            k: (c, {} if k == "perfect" else beacon_loc) for k, c in LOCALIZERS.items()},
            "How robots estimate their own poses: perfect or a registered localizer."),
        "observers": lambda: {"type": "array", "description": "Fixed cameras besides the "
                              "team's (with a tracker).", "items": _object({
                                  "position": _key(_POINT, "Where it stands.", unit="m"),
                                  "heading_deg": _key({"type": "number"}, "Its heading.",
                                                      unit="deg", default=0.0,
                                                      has_default=True)}, ["position"])},
        "scoring": lambda: {**_object({
            "c": _key({"type": "number", "exclusiveMinimum": 0}, "GOSPA cut-off.", unit="m",
                      default=1.0, has_default=True),
            "p": _key({"type": "number", "minimum": 1}, "GOSPA order.", default=1.0,
                      has_default=True)}, []), "description": plain(
            spec_doc.get("scoring", ("", "GOSPA's cut-off and order."))[1])},
    }
    props = {k: known[k]() if k in known else {"description": "See "
                                               "frontview.scenario._perception."}
             for k in keys}
    for key in getattr(p, "_OLD_KEYS", ()):
        props[key] = {"deprecated": True, "description": "The earlier format, still read "
                      "(see frontview.scenario._perception)."}
    body = _object(props, [], "", "frontview.scenario._perception.PerceptionSpec")
    w.defs["Perception"] = {
        "description": plain(summary(p)) + " A preset name, or a mapping.",
        "if": {"type": "string"}, "then": {"enum": ["perfect", "estimated"]}, "else": body}


def main(argv: list[str] | None = None) -> int:
    """``python -m frontview.scenario.reference``: print the JSON Schema."""
    parser = argparse.ArgumentParser(prog="python -m frontview.scenario.reference",
                                     description="Print the JSON Schema of scenario files.")
    parser.parse_args(argv)
    sys.stdout.write(json.dumps(scenario_schema(), indent=2) + "\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
