"""``frontview view``: write a run's self-contained HTML replay.

Reads ``trace.npz`` (or a run folder holding one) and writes one HTML file
with all data and script inline (see :mod:`frontview.viz.replay`), by default
``replay.html`` beside the trace.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

__all__ = ["add_parser", "resolve_trace", "run"]


def resolve_trace(path: Path) -> Path:
    """``path`` itself if it is a file, else ``path/trace.npz``; FileNotFoundError if missing."""
    candidate = path / "trace.npz" if path.is_dir() else path
    if not candidate.is_file():
        raise FileNotFoundError(f"no trace at {candidate} (give a trace.npz or a run folder)")
    return candidate


def add_parser(subparsers: Any) -> None:
    """Register ``frontview view``."""
    parser = subparsers.add_parser(
        "view",
        help="write a self-contained HTML replay of a run",
        description=(
            "Write one HTML file that replays a run in any browser, offline: the region, "
            "robots with pan and field of view, targets, goals and observer lines, a time "
            "slider with play/pause and speed, each camera's evaluation over time and the "
            "plan at the selected step. Default output: replay.html beside the trace. Long "
            "or large runs are thinned to --max-samples rows and about --max-values numbers."
        ),
    )
    parser.add_argument("run_path", metavar="RUN_DIR_OR_TRACE", type=Path,
                        help="a run folder (with trace.npz) or a trace.npz file")
    parser.add_argument("--out", type=Path, default=None,
                        help="the HTML file to write (default: replay.html beside the trace)")
    parser.add_argument("--max-samples", type=int, default=2000,
                        help="most samples kept (default 2000)")
    parser.add_argument("--max-values", type=int, default=3_000_000,
                        help="most numbers kept in all, bounds the file size (default 3e6, "
                             "about 17 MB)")
    parser.add_argument("--title", default=None, help="page title (default: scenario name)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview view``."""
    from ..sim.trace import Trace
    from ..viz.replay import ReplayOptions, write_replay

    options = ReplayOptions(max_samples=args.max_samples, max_values=args.max_values,
                            title=args.title)
    source = resolve_trace(args.run_path)
    out = args.out if args.out is not None else source.parent / "replay.html"
    info = write_replay(Trace.load(source), out, options=options)
    thinned = (f", every {info.stride}th of {info.source_samples} samples"
               if info.stride > 1 else "")
    print(f"wrote {info.path} ({info.bytes / 1e6:.2f} MB, {info.samples} samples{thinned})")
    return 0
