"""Docstring text for the scenario reference: numpydoc sections, units, degrees, defaults.

Helpers of :mod:`frontview.scenario.reference`; plain functions of strings.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
import math
import re
from typing import Any

__all__ = ["doc_sections", "in_degrees", "json_value", "params", "plain", "shown", "summary",
           "unit_of", "without_default"]


# --- numpydoc sections ---------------------------------------------------------------------


def doc_sections(doc: str | None) -> dict[str, dict[str, tuple[str, str]]]:
    """``{section title: {name: (type, description)}}`` of a numpydoc docstring.

    Only the name-list sections (``Parameters``, ``Attributes``, ``Options`` ...)
    are useful here; ``a, b : float`` gives both names the same entry.

    Examples
    --------
    >>> doc_sections('''Summary.
    ...
    ... Parameters
    ... ----------
    ... a, b : float
    ...     Lengths, m.
    ... ''')["Parameters"]["b"]
    ('float', 'Lengths, m.')
    """
    lines = inspect.cleandoc(doc or "").splitlines()
    out: dict[str, dict[str, tuple[str, str]]] = {}
    section: dict[str, tuple[str, str]] | None = None
    names: list[str] = []
    kind = ""
    body: list[str] = []

    def flush() -> None:
        if section is not None and names:
            text = " ".join(" ".join(body).split())
            for name in names:
                section[name] = (kind, text)

    i = 0
    while i < len(lines):
        line = lines[i]
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if line.strip() and re.fullmatch(r"-{3,}", nxt.strip()) and not line.startswith(" "):
            flush()
            names, body = [], []
            section = out.setdefault(line.strip(), {})
            i += 2
            continue
        if section is not None and line and not line.startswith(" "):
            flush()
            head, _, kind = line.partition(" : ")
            names = [n.strip() for n in head.split(",") if n.strip().isidentifier()]
            kind, body = kind.strip(), []
        elif section is not None and line.startswith(" "):
            body.append(line.strip())
        i += 1
    flush()
    return out


def params(*owners: Any) -> dict[str, tuple[str, str]]:
    """Name -> (type, description) from the docstrings of ``owners``, first mention wins."""
    out: dict[str, tuple[str, str]] = {}
    for owner in owners:
        doc = owner if isinstance(owner, str) else inspect.getdoc(owner)
        for title, entries in doc_sections(doc).items():
            if title in ("Parameters", "Attributes", "Options", "Other Parameters"):
                for name, entry in entries.items():
                    out.setdefault(name, entry)
    return out


def summary(cls: Any) -> str:
    doc = inspect.getdoc(cls) or ""
    return " ".join(doc.split("\n\n")[0].split())


# --- units and degrees ---------------------------------------------------------------------

_UNIT = re.compile(
    r"(?<![\w/^.'])(rad/s\^2|rad/s|m/s\^2|m/s|J/m|J/rad|1/s|1/m\^2|1/m|radians|rad|metres|meters|"
    r"[Ss]econds|Celsius|per second|J|W|m|s)(?![\w/^])")
_UNIT_NAMES = {"radians": "rad", "metres": "m", "meters": "m", "seconds": "s", "Seconds": "s",
               "Celsius": "°C", "per second": "1/s"}
_TO_DEGREES = ((r"\brad/s\^2\b", "deg/s^2"), (r"\brad/s\b", "deg/s"), (r"\bradians\b", "degrees"),
               (r"\brad\b", "deg"), (r"2 ?\*? ?pi\b", "360"), (r"\bpi/2\b", "90"),
               (r"\bpi\b", "180"))


def unit_of(description: str, degrees: bool) -> str:
    match = _UNIT.search(description)
    unit = "" if match is None else _UNIT_NAMES.get(match[1], match[1])
    if degrees:
        return unit.replace("rad", "deg") if unit.startswith("rad") else "deg"
    return unit


def in_degrees(text: str) -> str:
    for pattern, new in _TO_DEGREES:
        text = re.sub(pattern, new, text)
    return text


def plain(text: str) -> str:
    """Docstring markup to plain text for JSON (``:class:`~a.B``` -> ``B``)."""
    text = re.sub(r":\w+:`(~?)([^`<]*?)(?:\s*<[^>]*>)?`",
                  lambda m: m[2].split(".")[-1] if m[1] else m[2], text)
    text = text.replace("``", "").replace("`", "")
    for python, yaml in (("None", "null"), ("True", "true"), ("False", "false")):
        text = re.sub(rf"\b{python}\b", yaml, text)
    return text


def json_value(value: Any, degrees: bool) -> Any:
    """A field default as written in files, or ``dataclasses.MISSING`` if JSON has none."""
    if isinstance(value, bool) or value is None or isinstance(value, (str, int)):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            return dataclasses.MISSING
        return float(f"{math.degrees(value):.6g}") if degrees else value
    if isinstance(value, tuple):
        items = [json_value(v, degrees) for v in value]
        return dataclasses.MISSING if dataclasses.MISSING in items else items
    return dataclasses.MISSING


def shown(value: Any, degrees: bool) -> str:
    """A default for the reference table (``inf`` too)."""
    if isinstance(value, float) and not math.isfinite(value):
        return "inf" if value > 0 else str(value)
    shown = json_value(value, degrees)
    return "" if shown is dataclasses.MISSING else json.dumps(shown)


_VALUE = r"(?:``[^`]*``|[-+\w.]+?)(?: (?:and|or) (?:``[^`]*``|[-+\w.]+?))?(?: (?:us|ms|cm))?"
_DEFAULT = re.compile(r"(?P<lead>[;,]\s*|\s*\(|^)[Dd]efaults? (?:is )?" + _VALUE
                      + r"(?P<tail>\)|, |\.(?=\s|$)|(?=[;\s]|$))")


def without_default(text: str) -> str:
    """A description less its "default X" phrase (the reference has a default column).

    Examples
    --------
    >>> without_default("Largest body turn rate, rad/s; default 4.0.")
    'Largest body turn rate, rad/s.'
    >>> without_default("Usable energy, J; default 3900 (a 3.6 V, 300 mAh pack).")
    'Usable energy, J (a 3.6 V, 300 mAh pack).'
    >>> without_default("Seed of the draws (>= 0, default 0).")
    'Seed of the draws (>= 0).'
    """
    def repl(m: re.Match[str]) -> str:
        lead, tail = m["lead"], m["tail"]
        if "(" in lead:
            return "" if tail == ")" else " ("
        if tail == ")":
            return ")"
        if lead == "":
            return ""
        return "." if tail.startswith(".") else (", " if tail == ", " else "")

    out = re.sub(r"\s+([.,;)])", r"\1", _DEFAULT.sub(repl, text).strip())
    if re.match(r"^[.;,]", out) or not text[:1].isupper():
        return re.sub(r"^[.;,]\s*", "", out)
    return out[:1].upper() + out[1:]
