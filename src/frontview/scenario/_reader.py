"""Reading YAML mappings into validated dataclasses, with errors that name file and key path.

Every error is a :class:`frontview.errors.ScenarioError` worded
``"<file>: <key path>: expected <what>, found <value>"``; an unknown key adds
a ``difflib`` suggestion. The expected types of a dataclass's keys come from
its type hints; fields listed in its ``ANGLES`` class attribute are written
in degrees in files, as ``<field>_deg``. Range checks stay in the dataclasses'
own ``__post_init__``; their messages (``"Owner.field must be > 0, got -1"``)
are re-worded here with the key path and the value as written in the file.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import types
import typing
from collections.abc import Iterable, Mapping
from typing import Any

import yaml

from ..errors import ParameterTypeError, ScenarioError

__all__ = ["Context", "StrictLoader", "UniqueKeyLoader", "dataclass_keys", "read_dataclass"]

_FIELD = re.compile(r"^\w+\.(?P<field>\w+)(?P<index>\[\d+\])?\s+(?P<rest>.*)$")
_MESSAGE = re.compile(
    r"^\w+\.(?P<field>\w+)(?P<index>\[\d+\])?\s+must (?:be |hold )?(?P<expected>.*?),?\s+"
    r"got (?P<found>.*)$"
)


class UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that rejects a key given twice in one mapping."""


def _unique_mapping(loader: UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> Any:
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)

MAX_DEPTH = 32
"""Deepest nesting of mappings and lists in a scenario file (the built-ins need 5)."""
MAX_INT_DIGITS = 18
"""Longest integer a scenario file may write: counts, seeds and steps fit in int64."""


class StrictLoader(UniqueKeyLoader):
    """:class:`UniqueKeyLoader` with the YAML 1.2 core schema, less its hex and octal ints.

    PyYAML resolves plain scalars with YAML 1.1 rules: ``1_000`` is 1000,
    ``12:30:00`` is 45000 (base 60), ``0x10`` is 16, ``017`` is 15, ``yes`` and
    ``on`` are true and ``2024-01-02`` is a date. Here only ``true``/``false``,
    ``null``/``~``, decimal integers and decimal floats (with ``.inf``,
    ``.nan``) are resolved; everything else stays a string, which the schema
    then rejects where it wants a number ("expected a number, found '0x10'").
    Aliases (``*name``) are refused, so no "billion laughs" expansion can happen;
    nesting deeper than :data:`MAX_DEPTH` and integers longer than
    :data:`MAX_INT_DIGITS` digits are errors with the line and column.
    """

    yaml_implicit_resolvers: dict[Any, Any] = {}  # noqa: RUF012 (PyYAML reads the class attribute)
    _depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.events.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, f"aliases are not allowed (*{event.anchor})", event.start_mark
            )
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested deeper than {MAX_DEPTH} levels",
                    self.peek_event().start_mark,
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _core_int(loader: StrictLoader, node: yaml.ScalarNode) -> int:
    text = loader.construct_scalar(node)
    digits = len(text.lstrip("+-"))
    if digits > MAX_INT_DIGITS:
        raise yaml.constructor.ConstructorError(
            None, None, f"an integer of {digits} digits is too large (at most "
            f"{MAX_INT_DIGITS})", node.start_mark,
        )
    return int(text, 10)  # decimal: "017" is 17, not YAML 1.1's octal 15


def _core_float(loader: StrictLoader, node: yaml.ScalarNode) -> float:
    text = str(loader.construct_scalar(node))
    low = text.lower().lstrip("+-")
    if low in (".inf", ".nan"):
        value = math.nan if low == ".nan" else math.inf
        return -value if text.startswith("-") else value
    value = float(text)
    if not math.isfinite(value):
        raise yaml.constructor.ConstructorError(
            None, None, f"the number {text} is beyond the floating-point range", node.start_mark
        )
    return value


for _tag, _pattern, _first in (
    ("tag:yaml.org,2002:bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("tag:yaml.org,2002:null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ("tag:yaml.org,2002:int", r"^[-+]?[0-9]+$", "-+0123456789"),
    ("tag:yaml.org,2002:float",
     r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
     r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$", "-+0123456789."),
):
    StrictLoader.add_implicit_resolver(_tag, re.compile(_pattern), list(_first))
StrictLoader.add_constructor("tag:yaml.org,2002:int", _core_int)
StrictLoader.add_constructor("tag:yaml.org,2002:float", _core_float)


@dataclasses.dataclass(frozen=True)
class Context:
    """Where a value sits: the file's name and the key path inside it."""

    file: str
    path: str = ""

    def key(self, name: str) -> Context:
        """The context of key ``name`` under this one."""
        return Context(self.file, f"{self.path}.{name}" if self.path else name)

    def item(self, index: int) -> Context:
        """The context of list item ``index`` under this one."""
        return Context(self.file, f"{self.path}[{index}]")

    def error(self, expected: str, found: Any, *, hint: str = "") -> ScenarioError:
        """``<file>: <path>: expected ..., found ...`` (and an optional hint)."""
        where = f"{self.file}: {self.path}" if self.path else self.file
        return ScenarioError(f"{where}: expected {expected}, found {_show(found)}{hint}")

    def fail(self, message: str) -> ScenarioError:
        """``<file>: <path>: message``."""
        where = f"{self.file}: {self.path}" if self.path else self.file
        return ScenarioError(f"{where}: {message}")


def _show(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, Mapping):
        return "a mapping"
    return repr(value)


def mapping(value: Any, ctx: Context) -> Mapping[str, Any]:
    """``value`` if it is a mapping with string keys, else a ScenarioError."""
    if not isinstance(value, Mapping):
        raise ctx.error("a mapping of keys to values", value)
    for key in value:
        if not isinstance(key, str):
            raise ctx.error("string keys", key)
    return value


def sequence(value: Any, ctx: Context, *, min_len: int = 0) -> list[Any]:
    """``value`` if it is a list of at least ``min_len`` items."""
    if not isinstance(value, list):
        raise ctx.error("a list", value)
    if len(value) < min_len:
        raise ctx.error(f"a list of at least {min_len} item(s)", value)
    return value


def reject_unknown(data: Mapping[str, Any], allowed: Iterable[str], ctx: Context) -> None:
    """Raise for the first key of ``data`` not in ``allowed``, with a suggestion."""
    allowed = list(allowed)
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise ctx.key(key).fail(
                f"unknown key; {hint}(expected one of: {', '.join(sorted(allowed))})"
            )


def choice(value: Any, options: Iterable[str], ctx: Context) -> str:
    """``value`` if it is one of ``options``, else an error with a suggestion."""
    options = sorted(options)
    if isinstance(value, str) and value in options:
        return value
    close = difflib.get_close_matches(value, options, n=1) if isinstance(value, str) else []
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise ctx.error(f"one of {', '.join(options)}", value, hint=hint)


# --- type kinds ---------------------------------------------------------------------------

_EXPECTED = {
    "number": "a number",
    "int": "an integer",
    "bool": "true or false",
    "str": "a string",
    "point": "a point [x, y]",
    "points": "a list of points [[x, y], ...]",
    "box": "a box [[xmin, ymin], [xmax, ymax]]",
}


def _kind(tp: Any) -> tuple[str, bool]:
    """The reader kind of a type hint, and whether None is allowed."""
    args = typing.get_args(tp)
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        optional = type(None) in args
        rest = [a for a in args if a is not type(None)]
        if float in rest:  # ``float | FloatArray``: a number in files
            return "number", optional
        kind, _ = _kind(rest[0])
        return kind, optional
    if tp is bool:
        return "bool", False
    if tp is int:
        return "int", False
    if tp is float:
        return "number", False
    if tp is str:
        return "str", False
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return "points", False
        if len(args) == 2 and all(typing.get_origin(a) is tuple for a in args):
            return "box", False
        if args == (float, float):
            return "point", False
    raise ParameterTypeError(f"no scenario reader for type {tp!r}")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_point(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 2 and all(_is_number(v) for v in value)


def convert(value: Any, kind: str, optional: bool, ctx: Context, *, degrees: bool) -> Any:
    """Check ``value`` against ``kind`` and convert it (degrees to radians, lists to tuples)."""
    expected = _EXPECTED[kind] + (" or null" if optional else "")
    if value is None:
        if optional:
            return None
        raise ctx.error(expected, value)
    if kind == "number":
        if not _is_number(value):
            raise ctx.error(expected, value)
        if not math.isfinite(value):
            raise ctx.error(expected.replace("a number", "a finite number"), value)
        return math.radians(value) if degrees else float(value)
    if kind == "int":
        if not isinstance(value, int) or isinstance(value, bool):
            raise ctx.error(expected, value)
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise ctx.error(expected, value)
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ctx.error(expected, value)
        return value
    if kind == "point":
        if not _is_point(value):
            raise ctx.error(expected, value)
        return (float(value[0]), float(value[1]))
    if kind == "points":
        if not isinstance(value, list):
            raise ctx.error(expected, value)
        for i, p in enumerate(value):
            if not _is_point(p):
                raise ctx.item(i).error(_EXPECTED["point"], p)
        return tuple((float(p[0]), float(p[1])) for p in value)
    if kind == "box":
        if not (isinstance(value, list) and len(value) == 2 and all(map(_is_point, value))):
            raise ctx.error(expected, value)
        return tuple((float(p[0]), float(p[1])) for p in value)
    raise AssertionError(kind)  # pragma: no cover - _kind returns only the kinds above


# --- dataclasses ------------------------------------------------------------------------


def _angles(cls: type, angles: Iterable[str] | None) -> set[str]:
    return set(getattr(cls, "ANGLES", ()) if angles is None else angles)


def dataclass_keys(
    cls: type, *, exclude: Iterable[str] = (), angles: Iterable[str] | None = None
) -> dict[str, tuple[str, str, bool, bool]]:
    """File key -> ``(field, kind, optional, degrees)`` for the init fields of ``cls``.

    ``angles`` overrides the class's ``ANGLES`` (for classes defined elsewhere).
    """
    hints = typing.get_type_hints(cls)
    angle_set = _angles(cls, angles)
    skip = set(exclude)
    out = {}
    for f in dataclasses.fields(cls):
        if not f.init or f.name in skip or f.name.startswith("_"):
            continue
        kind, optional = _kind(hints[f.name])
        degrees = f.name in angle_set
        out[f"{f.name}_deg" if degrees else f.name] = (f.name, kind, optional, degrees)
    return out


def _required(cls: type) -> set[str]:
    return {
        f.name for f in dataclasses.fields(cls)
        if f.init and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    }


def read_fields(
    cls: type, data: Mapping[str, Any], ctx: Context, *, exclude: Iterable[str] = (),
    extra: Iterable[str] = (), angles: Iterable[str] | None = None,
) -> dict[str, Any]:
    """Check ``data``'s keys against the fields of ``cls``; returns field -> converted value.

    ``extra`` names keys that the caller reads itself (allowed, not converted).
    """
    keys = dataclass_keys(cls, exclude=exclude, angles=angles)
    reject_unknown(data, [*keys, *extra], ctx)
    values: dict[str, Any] = {}
    for key, (name, kind, optional, degrees) in keys.items():
        if key in data:
            values[name] = convert(data[key], kind, optional, ctx.key(key), degrees=degrees)
    missing = sorted(
        key for key, (name, *_rest) in keys.items()
        if name in _required(cls) and name not in values
    )
    if missing:
        raise ctx.key(missing[0]).fail(
            f"missing required key (expected {_EXPECTED[keys[missing[0]][1]]})"
        )
    return values


def construct(
    cls: type, values: dict[str, Any], data: Mapping[str, Any], ctx: Context, *,
    angles: Iterable[str] | None = None,
) -> Any:
    """``cls(**values)``, its validation errors re-worded with the key path and file value."""
    try:
        return cls(**values)
    except (ValueError, TypeError) as exc:
        raise _reword(exc, data, ctx, _angles(cls, angles)) from None


def read_dataclass(
    cls: type, data: Any, ctx: Context, *, exclude: Iterable[str] = (),
    angles: Iterable[str] | None = None,
) -> Any:
    """Read a mapping into an instance of the dataclass ``cls`` (see the module docstring)."""
    data = mapping(data, ctx)
    values = read_fields(cls, data, ctx, exclude=exclude, angles=angles)
    return construct(cls, values, data, ctx, angles=angles)


def _reword(
    exc: Exception, data: Mapping[str, Any], ctx: Context, angles: set[str]
) -> ScenarioError:
    message = str(exc)
    match = _MESSAGE.match(message)
    if match is None:
        loose = _FIELD.match(message)
        if loose is None:
            return ctx.fail(message)
        key = f"{loose['field']}_deg" if loose["field"] in angles else loose["field"]
        return ctx.key(key + (loose["index"] or "")).fail(loose["rest"])
    name = match["field"]
    key = f"{name}_deg" if name in angles else name
    sub = ctx.key(key)
    if match["index"]:
        sub = Context(sub.file, sub.path + match["index"])
    _, sep, suggestion = match["found"].partition("; did you mean ")
    hint = f"; did you mean {suggestion}" if sep else ""
    if key in data and not match["index"]:
        return sub.error(match["expected"], data[key], hint=hint)
    return sub.fail(f"expected {match['expected']}, found {match['found']}")
