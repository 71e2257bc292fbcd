"""``frontview bench``: run the benchmark suites and print a table (or JSON)."""

from __future__ import annotations

import argparse
import json
import sys

from ..bench import SUITES, load
from ..errors import ParameterError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="run the benchmarks and print medians (table or --json)",
        description=(
            "Run benchmark suites (all by default) and print one table per kind of row: "
            "median wall and CPU times over repeats, rates, the ratio against a naive "
            "reference measured in the same run, fitted growth exponents, then whether "
            "the performance targets are met. Nothing is written unless --out is given."
        ),
    )
    p.add_argument("suites", nargs="*", metavar="SUITE",
                   help=f"suites to run (default all): {', '.join(SUITES)}")
    p.add_argument("--quick", action="store_true", help="smaller sizes, fewer repeats")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", default=None, help="also write the rows as JSON to this file")
    p.set_defaults(func=run)


def _fmt(value: object) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def format_table(rows: list[dict]) -> str:
    """Rows as aligned text tables, one per run of rows of the same suite and ``kind``.

    Each table has the columns its rows fill (in first-seen order; ``suite`` and
    ``kind`` go to its title line), and ``-`` where a row has no value.

    Examples
    --------
    >>> print(format_table([{"suite": "s", "kind": "k", "n": 1, "t": 0.123456},
    ...                     {"suite": "s", "kind": "k", "n": 2, "t": None}]))
    s: k
    n  t
    1  0.1235
    2  -
    """
    blocks: list[list[dict]] = []
    for row in rows:
        head = (row.get("suite"), row.get("kind"))
        if blocks and (blocks[-1][0].get("suite"), blocks[-1][0].get("kind")) == head:
            blocks[-1].append(row)
        else:
            blocks.append([row])
    out = []
    for block in blocks:
        keys: list[str] = []
        for row in block:
            keys += [k for k, v in row.items()
                     if k not in keys and k not in ("suite", "kind") and v is not None]
        cells = [[_fmt(row.get(k)) for k in keys] for row in block]
        widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
        title = ": ".join(str(v) for v in (block[0].get("suite"), block[0].get("kind")) if v)
        lines = [title] if title else []
        lines.append("  ".join(k.ljust(w) for k, w in zip(keys, widths, strict=True)).rstrip())
        lines += ["  ".join(c.ljust(w) for c, w in zip(cell, widths, strict=True)).rstrip()
                  for cell in cells]
        out.append("\n".join(lines))
    return "\n\n".join(out)


#: target key of a row -> (measured key, comparison) for the summary of targets
TARGETS = {
    "target_ms": ("median_ms", "<="),
    "target_pairs_per_s": ("pairs_per_s", ">="),
    "target_robot_steps_per_s": ("robot_steps_per_s", ">="),
    "target_inner_robot_steps_per_s": ("inner_robot_steps_per_s", ">="),
    "target_ratio": ("ratio", ">="),
}


def targets_summary(rows: list[dict]) -> str:
    """One line per row that carries a target: the case, measured against target, met or not.

    Examples
    --------
    >>> print(targets_summary([{"suite": "planning", "kind": "step", "K": 500, "M": 1000,
    ...                         "median_ms": 41.5, "target_ms": 50.0, "meets_target": True}]))
    targets:
      planning step K=500 M=1000: median_ms 41.5 <= 50: met
    """
    lines = []
    for row in rows:
        if row.get("meets_target") is None:
            continue
        case = " ".join(f"{k}={row[k]}" for k in ("scene", "scenario", "policy", "K", "M", "in")
                        if row.get(k) is not None)
        what = f"exponent {_fmt(row.get('exponent'))} < 1.5 (memory per step O(M + K))"
        for key, (measured, op) in TARGETS.items():
            if row.get(key) is not None:
                what = f"{measured} {_fmt(row[measured])} {op} {_fmt(row[key])}"
        verdict = "met" if row["meets_target"] else "NOT met"
        lines.append(f"  {row['suite']} {row.get('kind', '')} {case}: {what}: {verdict}")
    return "\n".join(["targets:", *lines]) if lines else ""


def run(args: argparse.Namespace) -> int:
    names = args.suites or list(SUITES)
    for name in names:
        if name not in SUITES:
            raise ParameterError(
                f"unknown benchmark suite {name!r}; choose from {', '.join(SUITES)}"
            )
    rows: list[dict] = []
    for name in names:
        suite_rows = load(name)(quick=args.quick)
        rows += suite_rows
        if not args.json:
            print(format_table(suite_rows), end="\n\n", flush=True)
    if not args.json and targets_summary(rows):
        print(targets_summary(rows))
    if args.json:
        json.dump(rows, sys.stdout, indent=2)
        print()
    if args.out:
        from .._io import write_json

        write_json(args.out, rows)
    return 0
