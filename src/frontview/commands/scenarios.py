"""``frontview scenarios``: list the built-in scenarios, or print one's YAML."""

from __future__ import annotations

import argparse
import textwrap
from typing import Any

from ..scenario import builtin_names, builtin_text, load_scenario

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    """Register ``frontview scenarios``."""
    parser = subparsers.add_parser(
        "scenarios",
        help="list the built-in scenarios",
        description=(
            "List the built-in scenarios (run one with `frontview run NAME`), or print the "
            "YAML of one with --show NAME, as a starting point for your own file. Writes "
            "nothing but standard output."
        ),
    )
    parser.add_argument("--show", metavar="NAME", default=None,
                        help="print the YAML of built-in scenario NAME")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview scenarios``."""
    if args.show is not None:
        print(builtin_text(args.show), end="")
        return 0
    for name in builtin_names():
        scenario = load_scenario(name)
        targets = f"{len(scenario.targets)} targets"
        if scenario.traffic is not None:
            targets = "targets come and go" if not scenario.targets else f"{targets} + traffic"
        world = ", world" if scenario.world is not None else ""
        head = (f"{name:<14} {len(scenario.robots)} robots, {targets}{world}, "
                f"{scenario.sim.duration:g} s")
        print(head)
        for line in textwrap.wrap(scenario.description, 76):
            print(f"    {line}")
    return 0
