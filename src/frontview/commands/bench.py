"""``frontview bench``: run the benchmark suites and print a table (or JSON)."""

from __future__ import annotations

import argparse
import json
import sys

from ..bench import SUITES, load


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench",
        help="run the benchmarks and print medians (table or --json)",
        description=(
            "Run benchmark suites (all by default) and print one row per case: the median "
            "time over repeats, rates, and the ratio against a naive reference measured in "
            "the same run. Nothing is written unless --out is given."
        ),
    )
    p.add_argument("suites", nargs="*", metavar="SUITE",
                   help=f"suites to run (default all): {', '.join(SUITES)}")
    p.add_argument("--quick", action="store_true", help="smaller sizes, fewer repeats")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", default=None, help="also write the rows as JSON to this file")
    p.set_defaults(func=run)


def _fmt(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def format_table(rows: list[dict]) -> str:
    """Rows as an aligned text table (columns: the union of keys, in first-seen order)."""
    keys: list[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    cells = [[_fmt(row.get(k, "")) for k in keys] for row in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    lines = ["  ".join(k.ljust(w) for k, w in zip(keys, widths, strict=True))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(cell, widths, strict=True)) for cell in cells]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    names = args.suites or list(SUITES)
    rows: list[dict] = []
    for name in names:
        suite_rows = load(name)(quick=args.quick)
        rows += suite_rows
        if not args.json:
            print(format_table(suite_rows), end="\n\n", flush=True)
    if args.json:
        json.dump(rows, sys.stdout, indent=2)
        print()
    if args.out:
        from .._io import write_json

        write_json(args.out, rows)
    return 0
