"""The scenario-file reference page, rendered from the JSON Schema of the format.

:func:`frontview.scenario.reference.scenario_schema` walks the live
dataclasses; this renders what it wrote as reStructuredText: the top-level
keys, then one section per ``$defs`` entry in the order a file meets them,
each with the key paths where it is used, the class it is read into and a
table of its keys (type, unit, default, description).
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Iterable, Mapping
from typing import Any

from frontview.scenario.reference import SOURCE, UNIT, scenario_schema

__all__ = ["reference_rst"]

_POINT = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}


def _rst(text: str) -> str:
    """Plain text safe in a reStructuredText paragraph."""
    text = text.replace("\\", "\\\\")
    for char in "*|`":
        text = text.replace(char, "\\" + char)
    return re.sub(r"(\w)_(?=\W|$)", r"\1\\_", text)





def _label(name: str) -> str:
    return f"scenario-{name.lower().replace('_', '-')}"


def _describe(schema: Mapping[str, Any]) -> str:
    """A short RST type of a schema ("number", "[x, y]", "list of :ref:`Robot`")."""
    if "$ref" in schema:
        name = schema["$ref"].rsplit("/", 1)[1]
        return f":ref:`{name} <{_label(name)}>`"
    if "const" in schema:
        return f"``{schema['const']}``"
    if "enum" in schema:
        return "one of " + ", ".join(f"``{v}``" for v in schema["enum"])
    if "anyOf" in schema:
        parts = [_describe(s) for s in schema["anyOf"]]
        return " or ".join(dict.fromkeys(p for p in parts if p))
    kind = schema.get("type")
    if kind == "array":
        if schema == _POINT or (schema.get("minItems") == 2 and schema.get("maxItems") == 2
                                and schema.get("items") == {"type": "number"}):
            return "[x, y]"
        if "prefixItems" in schema:
            return "[" + ", ".join(_describe(s) for s in schema["prefixItems"]) + "]"
        items = schema.get("items", {})
        if items == _POINT:
            return "list of [x, y]"
        if items.get("type") == "number":
            return f"list of {schema.get('minItems', '')} numbers".replace("of  ", "of ")
        return f"list of {_describe(items)}"
    if kind == "object":
        if "properties" not in schema:
            return f"mapping of names to {_describe(schema.get('additionalProperties', {}))}"
        return "mapping: " + ", ".join(f"``{k}``" for k in schema["properties"])
    if kind == "null":
        return "null"
    return {"number": "number", "integer": "integer", "boolean": "true or false",
            "string": "string"}.get(str(kind), "")


def _default(prop: Mapping[str, Any], required: bool) -> str:
    if required:
        return "**required**"
    if "default" in prop:
        return f"``{json.dumps(prop['default'])}``"
    if "x-default" in prop:
        return f"``{prop['x-default']}``"
    return ""


def _table(props: Mapping[str, Any], required: Iterable[str]) -> list[str]:
    need = set(required)
    out = [".. list-table::", "   :header-rows: 1", "   :widths: 18 20 8 12 42",
           "   :width: 100%", "   :class: scenario-keys", "", "   * - key", "     - type",
           "     - unit", "     - default", "     - description"]
    for key, prop in props.items():
        cells = [f"``{key}``", _describe(prop), prop.get(UNIT, ""),
                 _default(prop, key in need), _rst(prop.get("description", ""))]
        if key == "kind" and "const" in prop:
            cells[3] = "**required**"
        out.append(f"   * - {cells[0]}")
        out.extend(f"     - {c}" if c else "     -" for c in cells[1:])
    return [*out, ""]


def _uses(schema: Mapping[str, Any]) -> dict[str, list[str]]:
    """``$defs`` name -> key paths where it is used (``robots[].battery``)."""
    out: dict[str, list[str]] = {}
    seen: set[tuple[str, str]] = set()

    def visit(node: Any, path: str) -> None:
        if isinstance(node, dict):
            if "$ref" in node:
                name = node["$ref"].rsplit("/", 1)[1]
                if (name, path) not in seen:
                    seen.add((name, path))
                    out.setdefault(name, []).append(path)
                    visit(schema["$defs"][name], path)
            for key, value in node.items():
                if key == "properties":
                    for k, v in value.items():
                        visit(v, f"{path}.{k}" if path else k)
                elif key == "items":
                    visit(value, f"{path}[]")
                elif key in ("anyOf", "allOf", "then", "else", "prefixItems"):
                    visit(value, path)
        elif isinstance(node, list):
            for item in node:
                visit(item, path)

    visit({k: v for k, v in schema.items() if k != "$defs"}, "")
    return out


def reference_rst(schema: Mapping[str, Any] | None = None) -> str:
    """The scenario-file reference page (reStructuredText) rendered from :func:`scenario_schema`.

    Every key with its type, unit, default and description; one section per
    mapping type, titled by the class it is read into and naming where in a
    file it is used.
    """
    schema = scenario_schema() if schema is None else schema
    uses = _uses(schema)
    out = ["Top-level keys", "--------------", "", _rst(schema["description"]), "",
           *_table(schema["properties"], schema.get("required", ())),
           "Either ``targets`` or ``traffic`` must be given; ``navigation``, ``traffic`` and "
           "``idle`` need a ``world``.", ""]
    for name in sorted(schema["$defs"], key=lambda n: list(uses).index(n) if n in uses
                       else len(uses)):
        node = schema["$defs"][name]
        where = ", ".join(f"``{p}``" for p in uses.get(name, []))
        out += [f".. _{_label(name)}:", "", name, "-" * len(name), ""]
        if node.get("description"):
            out += [_rst(node["description"]), ""]
        body = node.get("else", node)  # a name, or a mapping: "if string then enum else ..."
        source = node.get(SOURCE) or body.get(SOURCE, "")
        facts = []
        if where:
            facts.append(f"Used at {where}.")
        if source:
            facts.append(f"Read into :class:`{_public(source)}`.")
        if facts:
            out += [" ".join(facts), ""]
        if body is not node:
            out += ["A name, one of " + ", ".join(f"``{v}``" for v in node["then"]["enum"])
                    + ", or a mapping" + (":" if "properties" in body else "."), ""]
        props = body.get("properties", {})
        if "allOf" in body and "kind" in props and all("if" in b for b in body["allOf"]):
            out += ["The mapping's ``kind`` chooses its keys: " + ", ".join(
                f"``{b['if']['properties']['kind']['const']}`` ({_describe(b['then'])})"
                for b in body["allOf"]) + ".", ""]
        elif props:
            out += _table(props, body.get("required", ()))
    return "\n".join(out).rstrip() + "\n"


_PUBLIC = {"frontview.config.sim": "frontview.config", "frontview.config.idle": "frontview.config",
           "frontview.dynamics.unicycle": "frontview.dynamics",
           "frontview.dynamics.battery": "frontview.dynamics",
           "frontview.bodies.camera": "frontview.bodies",
           "frontview.world.navigation": "frontview.world", "frontview.world.region":
           "frontview.world", "frontview.targets.visitors": "frontview.targets"}


def _public(path: str) -> str:
    """``frontview.config.sim.SimConfig`` -> the public ``frontview.config.SimConfig``."""
    module, _, name = path.rpartition(".")
    if module in _PUBLIC:
        return f"{_PUBLIC[module]}.{name}"
    package = module.rpartition(".")[0]
    parent = sys.modules.get(package)
    if parent is not None and name in getattr(parent, "__all__", ()):
        return f"{package}.{name}"
    return path


