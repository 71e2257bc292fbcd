"""``frontview plan INPUT.json``: one planning step, JSON in, JSON out.

A one-shot planner other programs can call: it reads robots, targets and
options, runs :meth:`frontview.scheduling.Planner.plan` once and prints the plan
(:meth:`frontview.scheduling.Plan.to_dict`) as JSON on stdout.
"""

from __future__ import annotations

import argparse
import difflib
import json
import math
import os
import re
import sys
from collections.abc import Mapping
from typing import Any

import numpy as np

from .._io import write_json
from .._validate import MAX_COORDINATE, shown
from ..errors import FrontviewError, ScenarioError
from ..evaluation import ViewSpec
from ..scheduling import Plan, Planner, make_assignment_rule

__all__ = ["MAX_DEPTH", "MAX_REQUEST_BYTES", "MAX_ROWS", "add_parser", "load_request", "run"]

MAX_REQUEST_BYTES = 16 * 1024 * 1024
"""Largest request accepted (16 MiB: about 300,000 robots and targets)."""
MAX_DEPTH = 16
"""Deepest nesting of arrays and objects in a request (a request needs 5)."""
MAX_ROWS = 100_000
"""Most robots, and most targets, in one request."""
_MAX_INT_DIGITS = 18  # integers are counts and indices: beyond int64 they are mistakes

TOP_KEYS = ("spec", "robots", "targets", "available", "energy_used", "previous", "options",
            "angles")
SPEC_KEYS = ("d_opt", "sigma", "facing_offset", "fov", "max_range")
OPTION_KEYS = ("threshold", "assignment", "assignment_options", "hysteresis",
               "hysteresis_distance", "grouping", "exact_limit", "unique_rtol")

EPILOG = """\
input (a JSON object; only spec, robots and targets are required):
  {
    "spec": {"d_opt": 2.0, "sigma": 0.4, "facing_offset": 0, "fov": null, "max_range": null},
    "robots": [[x, y], [x, y, heading, ...], ...],   extra columns are ignored
    "targets": [[x, y, phi], ...],
    "available": [true, false, ...],                  one per robot (default: all true)
    "energy_used": [0.0, 1.5, ...],                   one per robot (default: zeros)
    "previous": {...},                                an earlier output, for hysteresis
    "options": {"threshold": 0.5, "assignment": "greedy", "assignment_options": {},
                "hysteresis": 0.2, "hysteresis_distance": 0.0, "grouping": "auto",
                "exact_limit": 8, "unique_rtol": 0.05},
    "angles": "deg"                                   "deg" (default) or "rad": unit of
  }                                                   phi, facing_offset and fov

output: the plan as JSON on stdout (groups, goals, scores, unique, assignment,
released, unobserved, robot_goals, observer, ...); with --out also written to FILE.
Lengths are in the input's unit; coordinates within +-1e9. The request is strict
JSON: no duplicate keys, no NaN or Infinity, at most 16 MiB, 16 levels deep and
100,000 robots and targets. Exit code 0, or 2 on bad input (one line naming the
file, the field and the value); no --out file is written then.
"""


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``frontview plan``."""
    parser = subparsers.add_parser(
        "plan",
        help="one planning step: robots + targets (JSON) -> plan (JSON on stdout)",
        description="Group the targets, place one camera per group and assign robots "
        "(Section IV.B), for one step. Reads INPUT.json ('-' for stdin), prints the plan "
        "as JSON on stdout.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("input", metavar="INPUT.json", help="request file, or - for stdin")
    parser.add_argument("--out", metavar="FILE", help="also write the plan to FILE (atomically)")
    parser.set_defaults(func=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Read the request, plan, print (and optionally write) the plan."""
    source = "<stdin>" if args.input == "-" else args.input
    text = _read_stdin() if args.input == "-" else _read(args.input)
    planner, call = load_request(text, source=source)
    try:
        plan = planner.plan(**call)
    except FrontviewError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
    data = plan.to_dict()
    if args.out:
        write_json(args.out, data)
    print(json.dumps(data, indent=2))
    return 0


def _decode(raw: bytes, source: str) -> str:
    if len(raw) > MAX_REQUEST_BYTES:
        raise ScenarioError(
            f"{source}: the request is larger than the limit of {MAX_REQUEST_BYTES} bytes"
        )
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            f"{source}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start})"
        ) from None


def _read_stdin() -> str:
    stream = getattr(sys.stdin, "buffer", None)
    if stream is None:  # a text stream (tests): already decoded
        text = sys.stdin.read(MAX_REQUEST_BYTES + 1)
        return _decode(text.encode("utf-8", "surrogateescape"), "<stdin>")
    return _decode(stream.read(MAX_REQUEST_BYTES + 1), "<stdin>")


def _read(path: str) -> str:
    try:
        with open(path, "rb") as fh:
            if os.fstat(fh.fileno()).st_size > MAX_REQUEST_BYTES:
                raise ScenarioError(
                    f"{path}: the request is larger than the limit of {MAX_REQUEST_BYTES} bytes"
                )
            raw = fh.read(MAX_REQUEST_BYTES + 1)
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise ScenarioError(f"{path}: is a folder, not a request file") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read: {exc.strerror}") from None
    return _decode(raw, path)


class _Bad:
    """A number JSON may spell but a request may not hold (NaN, 1e400, a 30-digit int)."""

    def __init__(self, text: str, why: str) -> None:
        self.text, self.why = text, why

    def __repr__(self) -> str:
        return self.text


def _parse_float(text: str) -> float | _Bad:
    value = float(text)
    return value if math.isfinite(value) else _Bad(text, "a finite number")


def _parse_int(text: str) -> int | _Bad:
    digits = len(text.lstrip("-"))
    if digits > _MAX_INT_DIGITS:
        return _Bad(f"<an integer of {digits} digits>", f"a number of at most "
                    f"{_MAX_INT_DIGITS} digits")
    return int(text)


def _parse_constant(text: str) -> _Bad:
    return _Bad(text, "a finite number (JSON has no NaN or Infinity)")


class _DuplicateKey(Exception):
    def __init__(self, key: str) -> None:
        self.key = key


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


_STRINGS = re.compile(rb'"(?:[^"\\]|\\.)*"')


def _depth(text: str) -> int:
    """Deepest nesting of ``[`` and ``{`` outside strings (checked before parsing:
    the parser recurses once per level)."""
    raw = np.frombuffer(_STRINGS.sub(b'""', text.encode("utf-8", "surrogateescape")),
                        dtype=np.uint8)
    step = np.isin(raw, (ord("["), ord("{"))).astype(np.int64)
    step -= np.isin(raw, (ord("]"), ord("}")))
    return int(np.cumsum(step).max(initial=0))


def _find_bad(value: Any, path: str) -> tuple[str, _Bad] | None:
    """The first rejected number in the parsed request, with its key path."""
    if isinstance(value, _Bad):
        return path, value
    items: Any = ()
    if isinstance(value, dict):
        items = ((f"{path}.{k}" if path else str(k), v) for k, v in value.items())
    elif isinstance(value, list):
        items = ((f"{path}[{i}]", v) for i, v in enumerate(value))
    for sub, item in items:
        found = _find_bad(item, sub)
        if found is not None:
            return found
    return None


def parse_json(text: str, *, source: str) -> Any:
    """Strict JSON: duplicate keys, NaN/Infinity, overflowing numbers, huge integers and
    deep nesting are errors naming ``source`` (and the key path, where there is one)."""
    if len(text) > MAX_REQUEST_BYTES:
        raise ScenarioError(
            f"{source}: the request is larger than the limit of {MAX_REQUEST_BYTES} bytes"
        )
    depth = _depth(text)
    if depth > MAX_DEPTH:
        raise ScenarioError(
            f"{source}: arrays and objects nested {depth} deep; the limit is {MAX_DEPTH}"
        )
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates, parse_float=_parse_float,
                          parse_int=_parse_int, parse_constant=_parse_constant)
    except json.JSONDecodeError as exc:
        raise ScenarioError(
            f"{source}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None
    except _DuplicateKey as exc:
        raise ScenarioError(f"{source}: duplicate key {shown(exc.key)}") from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise ScenarioError(f"{source}: nested too deep") from None
    bad = _find_bad(data, "")
    if bad is not None:
        where, value = bad
        raise ScenarioError(f"{source}: {where or 'the input'} must be {value.why}, "
                            f"got {value.text}")
    return data


def _unknown(source: str, where: str, keys: Mapping[str, Any], valid: tuple[str, ...]) -> None:
    for key in keys:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ScenarioError(
                f"{source}: unknown key {where + str(key)!r}{hint}; valid: {', '.join(valid)}"
            )


def _number(source: str, path: str, value: Any, *, bound: float | None = None) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    number = float(value) if ok else math.nan  # ints are at most 18 digits (parse_json)
    if not math.isfinite(number):
        raise ScenarioError(f"{source}: {path} must be a finite number, got {shown(value)}")
    if bound is not None and abs(number) > bound:
        raise ScenarioError(
            f"{source}: {path} must be within +-{bound:g} (the coordinate extent), "
            f"got {shown(value)}"
        )
    return number


def _rows(source: str, name: str, value: Any, width: int, exact: bool) -> np.ndarray:
    """A list of number rows as (N, width) (extra columns dropped unless ``exact``)."""
    if not isinstance(value, list):
        raise ScenarioError(f"{source}: {name} must be a list of rows, got {shown(value)}")
    if len(value) > MAX_ROWS:
        raise ScenarioError(
            f"{source}: {name} has {len(value)} rows; the limit is {MAX_ROWS}"
        )
    want = f"{width} numbers" if exact else f"at least {width} numbers"
    out = np.zeros((len(value), width))
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) < width or (exact and len(row) != width):
            raise ScenarioError(
                f"{source}: {name}[{i}] must be a list of {want}, got {shown(row)}"
            )
        for j, v in enumerate(row):
            number = _number(source, f"{name}[{i}][{j}]", v, bound=MAX_COORDINATE)
            if j < width:
                out[i, j] = number
    return out


def _per_robot(source: str, name: str, value: Any, m: int) -> list[Any]:
    if not isinstance(value, list):
        raise ScenarioError(f"{source}: {name} must be a list, got {shown(value)}")
    if len(value) != m:
        raise ScenarioError(
            f"{source}: {name} has {len(value)} entries, expected {m} (one per robot)"
        )
    return value


def _spec(source: str, raw: Any, degrees: bool) -> ViewSpec:
    if not isinstance(raw, dict):
        raise ScenarioError(f"{source}: spec must be an object, got {shown(raw)}")
    _unknown(source, "spec.", raw, SPEC_KEYS)
    for key in ("d_opt", "sigma"):
        if key not in raw:
            raise ScenarioError(f"{source}: spec.{key} is required")
        if raw[key] is None:
            raise ScenarioError(f"{source}: spec.{key} is required (a number), got null")
    values: dict[str, Any] = {}
    for key in SPEC_KEYS:
        if raw.get(key) is not None:
            values[key] = _number(source, f"spec.{key}", raw[key])
    if degrees and "fov" in values and not 0 < values["fov"] <= 360:
        raise ScenarioError(
            f"{source}: spec.fov must be in (0, 360] degrees, got {shown(raw['fov'])}"
        )
    for key in ("facing_offset", "fov"):
        if degrees and key in values:
            values[key] = math.radians(values[key])
    try:
        return ViewSpec(
            values["d_opt"], values["sigma"], facing_offset=values.get("facing_offset", 0.0),
            fov=values.get("fov"), max_range=values.get("max_range"),
        )
    except (TypeError, ValueError) as exc:
        raise ScenarioError(f"{source}: {str(exc).replace('ViewSpec.', 'spec.')}") from None


def _planner(source: str, spec: ViewSpec, raw: Any) -> Planner:
    if not isinstance(raw, dict):
        raise ScenarioError(f"{source}: options must be an object, got {shown(raw)}")
    _unknown(source, "options.", raw, OPTION_KEYS)
    opts = dict(raw)
    policy_opts = opts.pop("assignment_options", None) or {}
    if not isinstance(policy_opts, dict):
        raise ScenarioError(
            f"{source}: options.assignment_options must be an object, got {shown(policy_opts)}"
        )
    for key in [k for k, v in opts.items() if v is None]:
        del opts[key]  # null: the default, as in spec
    name = opts.get("assignment", "greedy")
    if not isinstance(name, str):
        raise ScenarioError(
            f"{source}: options.assignment must be a policy name, got {shown(name)}"
        )
    if policy_opts:
        try:
            opts["assignment"] = make_assignment_rule(name, **policy_opts)
        except FrontviewError as exc:
            msg = re.sub(r"\b[A-Z]\w*(?:Policy|Rule)\.", "options.assignment_options.",
                         str(exc))
            raise ScenarioError(f"{source}: options.assignment: {msg}") from None
    try:
        return Planner(spec, **opts)
    except (FrontviewError, TypeError, ValueError, OverflowError) as exc:
        raise ScenarioError(f"{source}: {str(exc).replace('Planner.', 'options.')}") from None


def load_request(text: str, *, source: str = "<input>") -> tuple[Planner, dict[str, Any]]:
    """Parse a ``frontview plan`` request: a Planner and the keyword arguments of ``plan``.

    Raises
    ------
    ScenarioError
        Naming ``source``, the field and the offending value.

    Examples
    --------
    >>> planner, call = load_request('{"spec": {"d_opt": 2, "sigma": 0.4}, '
    ...                              '"robots": [[0, 0]], "targets": [[0, 2, 90]]}')
    >>> call["targets"].round(4).tolist()
    [[0.0, 2.0, 1.5708]]
    >>> load_request('{"spec": {"d_opt": 2, "sigma": -1}, "robots": [], "targets": []}',
    ...              source="in.json")
    Traceback (most recent call last):
    ...
    frontview.errors.ScenarioError: in.json: spec.sigma must be > 0, got -1.0
    """
    data = parse_json(text, source=source)
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: the input must be a JSON object, got {type(data).__name__}")
    _unknown(source, "", data, TOP_KEYS)
    for key in ("spec", "robots", "targets"):
        if key not in data:
            raise ScenarioError(f"{source}: {key} is required")
    angles = data.get("angles", "deg")
    if angles not in ("deg", "rad"):
        raise ScenarioError(f"{source}: angles must be 'deg' or 'rad', got {shown(angles)}")
    degrees = angles == "deg"
    spec = _spec(source, data["spec"], degrees)
    options = data.get("options")
    planner = _planner(source, spec, {} if options is None else options)
    robots = _rows(source, "robots", data["robots"], 2, exact=False)
    targets = _rows(source, "targets", data["targets"], 3, exact=True)
    if degrees:
        targets[:, 2] = np.radians(targets[:, 2])
    m = robots.shape[0]
    call: dict[str, Any] = {"robots": robots, "targets": targets}
    if data.get("available") is not None:
        flags = _per_robot(source, "available", data["available"], m)
        for i, v in enumerate(flags):
            if not isinstance(v, bool):
                raise ScenarioError(
                    f"{source}: available[{i}] must be true or false, got {shown(v)}"
                )
        call["available"] = np.asarray(flags, dtype=bool)
    if data.get("energy_used") is not None:
        values = _per_robot(source, "energy_used", data["energy_used"], m)
        energy = np.array([_number(source, f"energy_used[{i}]", v) for i, v in enumerate(values)])
        if np.any(energy < 0):
            i = int(np.flatnonzero(energy < 0)[0])
            raise ScenarioError(
                f"{source}: energy_used[{i}] must be >= 0, got {shown(values[i])}"
            )
        call["energy_used"] = energy
    if data.get("previous") is not None:
        if not isinstance(data["previous"], dict):
            raise ScenarioError(f"{source}: previous must be an object (an earlier plan output)")
        try:
            call["previous"] = Plan.from_dict(data["previous"])
        except FrontviewError as exc:
            raise ScenarioError(f"{source}: previous: {exc}") from None
    return planner, call
