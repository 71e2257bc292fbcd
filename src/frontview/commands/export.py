"""``frontview export``: write a run as an MCAP log for Foxglove.

Needs the ``viz`` extra (``pip install 'frontview[viz]'``). The topics are
listed in :mod:`frontview.viz.foxglove_messages`; a layout for the Foxglove
app is ``docs/foxglove-layout.json``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    """Register ``frontview export``."""
    parser = subparsers.add_parser(
        "export",
        help="write a run as an MCAP log for Foxglove",
        description=(
            "Write a trace as MCAP with Foxglove schemas: /frontview/world and "
            "/frontview/scene (foxglove.SceneUpdate: walls, robots, field-of-view wedges, "
            "targets, goals, observer lines), /tf (foxglove.FrameTransforms), "
            "/frontview/evaluation and /frontview/plan (JSON, for plot and raw-message "
            "panels). Open it in the Foxglove app with docs/foxglove-layout.json. Needs the "
            "viz extra: pip install 'frontview[viz]'."
        ),
    )
    parser.add_argument("trace", metavar="RUN_DIR_OR_TRACE", type=Path,
                        help="a run folder (with trace.npz) or a trace.npz file")
    parser.add_argument("--mcap", type=Path, required=True, metavar="OUT.mcap",
                        help="the MCAP file to write (replaced atomically)")
    parser.add_argument("--every", type=int, default=1,
                        help="write every n-th sample (default 1: all)")
    parser.add_argument("--start-ns", type=int, default=0,
                        help="log time of t = 0 in ns since the epoch (default 0)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview export``."""
    from ..sim.trace import Trace
    from ..viz.mcap import McapOptions, export_mcap
    from .view import resolve_trace

    options = McapOptions(every=args.every, start_ns=args.start_ns)
    info = export_mcap(Trace.load(resolve_trace(args.trace)), args.mcap, options=options)
    print(f"wrote {info.path} ({info.bytes / 1e6:.2f} MB, {info.samples} samples, "
          f"{info.plans} plans)")
    return 0
