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
import sys
from collections.abc import Mapping
from typing import Any

import numpy as np

from .._io import write_json
from ..errors import FrontviewError, ScenarioError
from ..evaluation import ViewSpec
from ..scheduling import Plan, Planner, make_policy

__all__ = ["add_parser", "load_request", "run"]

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
Lengths are in the input's unit. Exit code 0, or 2 on bad input (the message
names the file, the field and the value).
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
    text = sys.stdin.read() if args.input == "-" else _read(args.input)
    planner, call = load_request(text, source=source)
    plan = planner.plan(**call)
    data = plan.to_dict()
    if args.out:
        write_json(args.out, data)
    print(json.dumps(data, indent=2))
    return 0


def _read(path: str) -> str:
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read()
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such file") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read: {exc.strerror}") from None


def _unknown(source: str, where: str, keys: Mapping[str, Any], valid: tuple[str, ...]) -> None:
    for key in keys:
        if key not in valid:
            close = difflib.get_close_matches(str(key), valid, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ScenarioError(
                f"{source}: unknown key {where + str(key)!r}{hint}; valid: {', '.join(valid)}"
            )


def _number(source: str, path: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"{source}: {path} must be a finite number, got {value!r}")
    return float(value)


def _rows(source: str, name: str, value: Any, width: int, exact: bool) -> np.ndarray:
    """A list of number rows as (N, width) (extra columns dropped unless ``exact``)."""
    if not isinstance(value, list):
        raise ScenarioError(f"{source}: {name} must be a list of rows, got {value!r}")
    want = f"{width} numbers" if exact else f"at least {width} numbers"
    out = np.zeros((len(value), width))
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) < width or (exact and len(row) != width):
            raise ScenarioError(f"{source}: {name}[{i}] must be a list of {want}, got {row!r}")
        for j, v in enumerate(row):
            number = _number(source, f"{name}[{i}][{j}]", v)
            if j < width:
                out[i, j] = number
    return out


def _per_robot(source: str, name: str, value: Any, m: int) -> list[Any]:
    if not isinstance(value, list):
        raise ScenarioError(f"{source}: {name} must be a list, got {value!r}")
    if len(value) != m:
        raise ScenarioError(
            f"{source}: {name} has {len(value)} entries, expected {m} (one per robot)"
        )
    return value


def _spec(source: str, raw: Any, degrees: bool) -> ViewSpec:
    if not isinstance(raw, dict):
        raise ScenarioError(f"{source}: spec must be an object, got {raw!r}")
    _unknown(source, "spec.", raw, SPEC_KEYS)
    for key in ("d_opt", "sigma"):
        if key not in raw:
            raise ScenarioError(f"{source}: spec.{key} is required")
    values: dict[str, Any] = {}
    for key in SPEC_KEYS:
        if raw.get(key) is not None:
            values[key] = _number(source, f"spec.{key}", raw[key])
    if degrees and "fov" in values and not 0 < values["fov"] <= 360:
        raise ScenarioError(f"{source}: spec.fov must be in (0, 360] degrees, got {raw['fov']!r}")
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
        raise ScenarioError(f"{source}: options must be an object, got {raw!r}")
    _unknown(source, "options.", raw, OPTION_KEYS)
    opts = dict(raw)
    policy_opts = opts.pop("assignment_options", None) or {}
    if not isinstance(policy_opts, dict):
        raise ScenarioError(
            f"{source}: options.assignment_options must be an object, got {policy_opts!r}"
        )
    name = opts.get("assignment", "greedy")
    if policy_opts:
        try:
            opts["assignment"] = make_policy(name, **policy_opts)
        except FrontviewError as exc:
            msg = str(exc)
            for owner in ("EnergyPolicy.", "GreedyPolicy.", "HungarianPolicy."):
                msg = msg.replace(owner, "options.assignment_options.")
            raise ScenarioError(f"{source}: options.assignment: {msg}") from None
    try:
        return Planner(spec, **opts)
    except (FrontviewError, TypeError, ValueError) as exc:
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
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ScenarioError(
            f"{source}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: the input must be a JSON object, got {type(data).__name__}")
    _unknown(source, "", data, TOP_KEYS)
    for key in ("spec", "robots", "targets"):
        if key not in data:
            raise ScenarioError(f"{source}: {key} is required")
    angles = data.get("angles", "deg")
    if angles not in ("deg", "rad"):
        raise ScenarioError(f"{source}: angles must be 'deg' or 'rad', got {angles!r}")
    degrees = angles == "deg"
    spec = _spec(source, data["spec"], degrees)
    planner = _planner(source, spec, data.get("options", {}))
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
                raise ScenarioError(f"{source}: available[{i}] must be true or false, got {v!r}")
        call["available"] = np.asarray(flags, dtype=bool)
    if data.get("energy_used") is not None:
        values = _per_robot(source, "energy_used", data["energy_used"], m)
        energy = np.array([_number(source, f"energy_used[{i}]", v) for i, v in enumerate(values)])
        if np.any(energy < 0):
            i = int(np.flatnonzero(energy < 0)[0])
            raise ScenarioError(f"{source}: energy_used[{i}] must be >= 0, got {values[i]!r}")
        call["energy_used"] = energy
    if data.get("previous") is not None:
        if not isinstance(data["previous"], dict):
            raise ScenarioError(f"{source}: previous must be an object (an earlier plan output)")
        try:
            call["previous"] = Plan.from_dict(data["previous"])
        except FrontviewError as exc:
            raise ScenarioError(f"{source}: previous: {exc}") from None
    return planner, call
