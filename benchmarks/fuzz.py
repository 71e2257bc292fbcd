"""Fuzz ``frontview plan`` requests and scenario files (issue 18, part 6): the long run.

Every input must give either a result (a plan; a parsed scenario) or a clean error:
one line that names the file, and for ``frontview plan`` exit code 2 with no
``--out`` file written. Anything else is a crash, reported with the input and
where the traceback ended.

Usage::

    python benchmarks/fuzz.py --plans 10000 --scenarios 10000 [--seed 0] [--show 20]

The test suite runs the same mutators with a bounded example count
(``tests/test_fuzz_plan.py``, ``tests/scenario/test_fuzz_scenario.py``).
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import copy
import io
import json
import random
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any

import yaml

HUGE = [1e300, -1e300, 1e-155, 1e-320, 0.0, -0.0, -1, 10**309, 10**25, 2**63, True, None,
        "1", "", [], {}, [[[]]], 1e9, 1e10, 0.5, 1e6, -7]


def base_request(rng: random.Random) -> dict[str, Any]:
    k = rng.randint(0, 6)
    m = rng.randint(0, 4)
    return {
        "spec": {"d_opt": 2.0, "sigma": 0.4, "fov": rng.choice([None, 60, 360]),
                 "max_range": rng.choice([None, 1.5, 5.0])},
        "robots": [[rng.uniform(-5, 5), rng.uniform(-5, 5)] for _ in range(m)],
        "targets": [[rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-180, 180)]
                    for _ in range(k)],
        "options": {"threshold": 0.5},
    }


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(node, dict):
        for key, value in node.items():
            out += _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            out += _paths(value, (*prefix, i))
    return out


def _get(node: Any, path: tuple) -> Any:
    for p in path:
        node = node[p]
    return node


def _set(node: Any, path: tuple, value: Any) -> Any:
    if not path:
        return value
    _get(node, path[:-1])[path[-1]] = value
    return node


def mutate_tree(data: Any, rng: random.Random, extra_keys: list[str]) -> Any:
    """One structural mutation of a parsed document (wrong types, huge/tiny numbers, nesting)."""
    data = copy.deepcopy(data)
    paths = _paths(data)
    path = rng.choice(paths)
    here = _get(data, path)
    op = rng.randrange(9)
    if op == 0:
        return _set(data, path, rng.choice(HUGE))
    if op == 1 and isinstance(here, (int, float)) and not isinstance(here, bool):
        return _set(data, path, here * rng.choice([-1, 0, 1e-300, 1e300, 1e6, 0.5]))
    if op == 2 and isinstance(here, dict) and here:
        del here[rng.choice(list(here))]
        return data
    if op == 3 and isinstance(here, dict):
        here[rng.choice(extra_keys)] = rng.choice(HUGE)
        return data
    if op == 4 and isinstance(here, list) and here:
        here.append(copy.deepcopy(rng.choice(here)))
        return data
    if op == 5 and isinstance(here, list):
        here.clear()
        return data
    if op == 6:
        deep: Any = rng.choice([0, 1.0, "x"])
        for _ in range(rng.choice([2, 20, 200])):
            deep = [deep]
        return _set(data, path, deep)
    if op == 7 and isinstance(here, list) and here:
        return _set(data, path, [here[0]] * rng.choice([2, 100, 1000]))
    return _set(data, path, {} if isinstance(here, list) else [])


def plan_request_text(rng: random.Random) -> str:
    """A mutated ``frontview plan`` request: JSON text, sometimes not valid JSON."""
    data = base_request(rng)
    if rng.random() < 0.3:
        data["previous"] = {"groups": [[0]], "goals": [[0.0, 2.0]], "scores": [1.0],
                            "assignment": [0], "n_robots": 1, "n_targets": 1}
    keys = ["spec", "sigma", "d_opt", "previous", "n_robots", "groups", "available",
            "energy_used", "angles", "options", "threshold", "exact_limit", "grouping"]
    for _ in range(rng.randint(0, 2)):
        data = mutate_tree(data, rng, keys)
    try:
        text = json.dumps(data)
    except (ValueError, RecursionError):
        text = "{}"
    op = rng.randrange(12)
    if op == 0:
        text = text.replace("2.0", "NaN", 1)
    elif op == 1:
        text = text.replace("0.4", "Infinity", 1)
    elif op == 2:
        text = text[:-1] + ', "spec": {"d_opt": 3, "sigma": 0.1}}'  # duplicate key
    elif op == 3:
        text = text.replace("0.4", "1" * 400, 1)
    elif op == 4 and text:
        i = rng.randrange(len(text))
        text = text[:i] + text[i + 1:]
    elif op == 5:
        text = text.replace("0.4", '"\udcff"', 1)
    elif op == 6:
        text = text.replace("0.4", "1e400", 1)
    elif op == 7:
        text = text.replace('"sigma": 0.4', '"sigma": null', 1)
    elif op == 8:
        text = text.replace('"robots": ', '"robots": ' + "[" * 1200 + "]" * 1199, 1)
    return text


def run_plan(text: str, folder: Path) -> tuple[str, str]:
    """Classify one request: ("run" | "clean" | "crash" | "unclear", detail)."""
    from frontview.cli import main

    path = folder / "in.json"
    path.write_bytes(text.encode("utf-8", "surrogateescape"))
    out = folder / "plan.json"
    out.unlink(missing_ok=True)
    err = io.StringIO()
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            code = main(["plan", str(path), "--out", str(out)])
    except BaseException:
        return "crash", traceback.format_exc()
    message = err.getvalue()
    if code == 0:
        return ("run", "") if out.exists() else ("unclear", "exit 0 without --out file")
    lines = message.strip().splitlines()
    if code == 2 and len(lines) == 1 and str(path) in lines[0] and not out.exists():
        return "clean", lines[0]
    return "unclear", f"exit {code}: {message!r}"


def _builtin_docs() -> dict[str, str]:
    from frontview.scenario import builtin_names, builtin_text

    return {n: builtin_text(n) for n in builtin_names()}


def scenario_text(rng: random.Random, docs: dict[str, str]) -> bytes:
    """A mutated built-in scenario file, as bytes (sometimes not UTF-8, not YAML)."""
    name = rng.choice(sorted(docs))
    text = docs[name]
    if rng.random() < 0.75:
        data = yaml.safe_load(text)
        keys = ["sigma", "d_opt", "fov_deg", "max_range", "duration", "dt", "plan_dt", "speed",
                "obstacles", "boundary", "robots", "targets", "world", "traffic", "seed"]
        for _ in range(rng.randint(1, 3)):
            data = mutate_tree(data, rng, keys)
        try:
            text = yaml.safe_dump(data)
        except (yaml.YAMLError, RecursionError, ValueError):
            text = "{}"
    raw = text.encode("utf-8")
    op = rng.randrange(10)
    if op == 0:
        i = rng.randrange(len(raw) or 1)
        raw = raw[:i] + b"\xff\xfe" + raw[i:]
    elif op == 1:
        raw = raw.replace(b"0.4", rng.choice([b"1_000", b"12:30:00", b"0x10", b"0o17",
                                              b"+.inf", b".nan", b"1e400", b"9" * 40]), 1)
    elif op == 2:
        raw = b"base: &a [1, 2]\n" + raw + b"\nextra: *a\n"
    elif op == 3 and raw:
        i = rng.randrange(len(raw))
        raw = raw[:i] + bytes([rng.randrange(256)]) + raw[i + 1:]
    elif op == 4:
        raw += b"\nname: twice\n"
    elif op == 5:
        raw += b"\nextra: " + b"[" * 1200 + b"]" * 1200 + b"\n"
    return raw


def _where(tb: str) -> str:
    frames = [ln.strip() for ln in tb.splitlines() if ln.strip().startswith("File ")]
    last = tb.strip().splitlines()[-1] if tb.strip() else ""
    return f"{frames[-1] if frames else '?'} :: {last}"


def run_scenario_file(raw: bytes, folder: Path) -> tuple[str, str]:
    """Classify one scenario file: ("run" | "clean" | "crash" | "unclear", detail)."""
    from frontview.errors import FrontviewError
    from frontview.scenario import load_scenario

    path = folder / "fuzz.yaml"
    path.write_bytes(raw)
    try:
        load_scenario(path)
    except (FrontviewError, ValueError) as exc:
        msg = str(exc)
        if "\n" not in msg and msg.startswith(str(path)):
            return "clean", msg
        return "unclear", f"{type(exc).__name__}: {msg!r}"
    except BaseException:
        return "crash", traceback.format_exc()
    return "run", ""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plans", type=int, default=10_000)
    parser.add_argument("--scenarios", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--show", type=int, default=20, help="problems printed per kind")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 3000))
    failed = False
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for kind, n in (("plan requests", args.plans), ("scenario files", args.scenarios)):
            if n <= 0:
                continue
            docs = _builtin_docs()
            counts: collections.Counter[str] = collections.Counter()
            problems: collections.Counter[str] = collections.Counter()
            examples: dict[str, str] = {}
            started = time.perf_counter()
            for _ in range(n):
                if kind == "plan requests":
                    text = plan_request_text(rng)
                    status, detail = run_plan(text, folder)
                    shown_input = text
                else:
                    raw = scenario_text(rng, docs)
                    status, detail = run_scenario_file(raw, folder)
                    shown_input = raw.decode("utf-8", "replace")
                counts[status] += 1
                if status in ("crash", "unclear"):
                    key = _where(detail) if status == "crash" else detail[:120]
                    problems[f"{status}: {key}"] += 1
                    examples.setdefault(f"{status}: {key}", shown_input[:600])
            seconds = time.perf_counter() - started
            print(f"{kind}: tried {n}, clean errors {counts['clean']}, runs {counts['run']}, "
                  f"crashes {counts['crash']}, unclear messages {counts['unclear']} "
                  f"({seconds:.0f} s)")
            for key, count in problems.most_common(args.show):
                print(f"  {count:5d} x {key}\n        input: {examples[key][:300]!r}")
            failed |= counts["crash"] + counts["unclear"] > 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
