"""The ``frontview`` command line: a thin dispatcher.

Each sub-command lives in :mod:`frontview.commands` as a module with
``add_parser(subparsers)`` and ``run(args) -> int``; this file only wires them.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence

from . import __version__
from .errors import FrontviewError

__all__ = ["main"]

COMMANDS = ("field", "plan", "run", "scenarios", "demo", "bench", "compare", "sweep",
            "view", "export", "node", "team")


#: one line per command for ``frontview --help``, which then imports no command module
#: (``frontview COMMAND --help`` imports that command's module for its own options)
SUMMARIES = {
    "field": "draw the evaluation heat map for one camera and K targets (Figs. 2-3)",
    "plan": "one planning step: robots + targets (JSON) -> plan (JSON on stdout)",
    "run": "simulate a scenario; write trace, metrics and plots",
    "scenarios": "list the built-in scenarios",
    "demo": "reproduce the paper's figures into --out",
    "bench": "run the benchmarks and print medians (table or --json)",
    "compare": "compare policies on a scenario over seeds, with confidence intervals",
    "sweep": "run a parameter grid over seeds; write runs and summary tables",
    "view": "write a self-contained HTML replay of a run",
    "export": "write a run as an MCAP log for Foxglove",
    "node": "run one node of a distributed team (robot, leader or world) over Zenoh",
    "team": "run a scenario as a distributed team over Zenoh; write trace, metrics, plots",
}


def build_parser(only: str | None = "") -> argparse.ArgumentParser:
    """The argument parser.

    Parameters
    ----------
    only : str or None
        ``""`` (default): every sub-command with its options; a command name:
        that command with its options and the others as one-line stubs; None:
        stubs only (enough for ``frontview --help``, and fast).
    """
    parser = argparse.ArgumentParser(
        prog="frontview",
        description="Plan, simulate and compare teams of mobile cameras that keep frontal views.",
    )
    parser.add_argument("--version", action="version", version=f"frontview {__version__}")
    parser.add_argument("--debug", action="store_true",
                        help="show the traceback of an internal error")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        if only is None or (only and name != only):
            sub.add_parser(name, help=SUMMARIES.get(name, ""))
            continue
        try:
            module = importlib.import_module(f".commands.{name}", __package__)
        except ModuleNotFoundError as exc:
            if exc.name == f"{__package__}.commands.{name}":
                continue  # a command not written yet
            raise
        module.add_parser(sub)
    return parser


def _glue_negative_values(argv: Sequence[str]) -> list[str]:
    """Let ``--target -1,0,90`` through: argparse would take ``-1,0,90`` for an option.

    No option of ours starts with a digit, so ``--opt -<digit>...`` always means a value.
    """
    out: list[str] = []
    for token in argv:
        prev = out[-1] if out else ""
        if (
            re.match(r"^-\.?\d", token)
            and prev.startswith("--")
            and "=" not in prev
            and prev != "--"
        ):
            out[-1] = f"{prev}={token}"
        else:
            out.append(token)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code.

    0: done; 2: bad input (a :class:`~frontview.errors.FrontviewError`, or a
    file that cannot be read), reported in one line; 1: an internal error, a
    bug of ours, reported as such (its traceback with ``--debug``).
    """
    tokens = _glue_negative_values(sys.argv[1:] if argv is None else argv)
    chosen = next((t for t in tokens if not t.startswith("-")), None)
    parser = build_parser(only=chosen if chosen in COMMANDS else None)
    args = parser.parse_args(tokens)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except (FrontviewError, FileNotFoundError, IsADirectoryError, NotADirectoryError,
            PermissionError, UnicodeDecodeError) as exc:
        print(f"frontview {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"frontview {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of our output went away (| head): not an error
        sys.stderr.close()
        return 0
    except Exception as exc:
        if args.debug:
            raise
        print(f"frontview {args.command}: internal error (a bug in frontview, not in your "
              f"input): {type(exc).__name__}: {_one_line(exc)}; run again with --debug for "
              "the traceback", file=sys.stderr)
        return 1


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
