"""``frontview run``: simulate a scenario and write its trace, metrics and plots.

Outputs go to ``--out`` (default ``out/<scenario name>/``): ``trace.npz``,
``metrics.json``, ``trajectories.png``, ``evaluation.png`` and, with
``--animate``, ``animation.gif`` or ``animation.mp4``. Everything is first
written to a staging folder beside the output folder and only then moved in,
file by file with atomic renames, so a run that fails leaves earlier results
untouched.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from .._io import write_json
from ..metrics import Metrics, compute_metrics
from ..rng import Seed
from ..scenario import load_scenario, simulate
from ..sim.trace import Trace

__all__ = ["ProgressBar", "RunResult", "add_parser", "run", "run_scenario", "write_outputs"]


@dataclass(frozen=True)
class RunResult:
    """What :func:`run_scenario` wrote.

    Attributes
    ----------
    out : Path
        The output folder.
    files : tuple of Path
        The files written, in order.
    metrics : Metrics
    trace : Trace
    """

    out: Path
    files: tuple[Path, ...]
    metrics: Metrics
    trace: Trace


class ProgressBar:
    """A one-line progress bar on a stream, shown only once a run has taken ``delay`` s.

    Parameters
    ----------
    stream : text stream
    label : str
    width : int
        Characters of the bar.
    delay : float
        Seconds before the bar first appears, so short runs print nothing.
    """

    def __init__(self, stream: TextIO, label: str, *, width: int = 30, delay: float = 0.5):
        self.stream, self.label, self.width, self.delay = stream, label, width, delay
        self.start = time.perf_counter()
        self.shown = False

    def __call__(self, fraction: float) -> None:
        elapsed = time.perf_counter() - self.start
        if elapsed < self.delay and fraction < 1.0:
            return
        if fraction >= 1.0 and not self.shown:
            return  # finished before the bar was worth showing
        filled = round(self.width * min(max(fraction, 0.0), 1.0))
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {100 * fraction:5.1f}%  {elapsed:6.1f} s")
        if fraction >= 1.0:
            self.stream.write("\n")
        self.stream.flush()
        self.shown = True


def write_outputs(
    trace: Trace, out: Path, *, animate: str | None = None, metrics: Metrics | None = None
) -> tuple[Path, ...]:
    """Write a trace's outputs into ``out`` through a staging folder (see the module docstring)."""
    from matplotlib.figure import Figure

    from ..plotting.animation import animate as write_animation
    from ..plotting.evaluation import plot_evaluation
    from ..plotting.trajectories import plot_trajectories

    metrics = compute_metrics(trace) if metrics is None else metrics
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging.", dir=out.parent))
    try:
        names = ["trace.npz", "metrics.json", "trajectories.png", "evaluation.png"]
        trace.save(staging / "trace.npz")
        write_json(staging / "metrics.json", metrics.to_dict())
        fig = Figure(figsize=(9, 6))
        plot_trajectories(trace, ax=fig.add_subplot())
        fig.savefig(staging / "trajectories.png", dpi=110, bbox_inches="tight")
        fig = Figure(figsize=(7.5, 6))
        top, bottom = fig.subplots(2, 1, sharex=True)
        plot_evaluation(trace, axes=[top, bottom])
        fig.savefig(staging / "evaluation.png", dpi=110, bbox_inches="tight")
        if animate is not None:
            name = f"animation.{animate}"
            write_animation(trace, staging / name, fmt=animate)
            names.append(name)
        out.mkdir(parents=True, exist_ok=True)
        for name in names:
            os.replace(staging / name, out / name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return tuple(out / n for n in names)


def run_scenario(
    source: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    *,
    seed: Seed = None,
    animate: str | None = None,
    progress: Callable[[float], None] | None = None,
) -> RunResult:
    """Load, simulate and write one scenario (the work of ``frontview run``).

    Parameters
    ----------
    source : str or path
        A built-in scenario name or a YAML file.
    out : path, optional
        Output folder; default ``out/<scenario name>``.
    seed : int, optional
        Overrides the scenario's seed.
    animate : {"gif", "mp4"}, optional
    progress : callable, optional
        Receives the completed fraction of the simulation.
    """
    scenario = load_scenario(source)
    folder = Path("out") / scenario.name if out is None else Path(out)
    trace = simulate(scenario, seed=seed, progress=progress)
    metrics = compute_metrics(trace)
    files = write_outputs(trace, folder, animate=animate, metrics=metrics)
    return RunResult(folder, files, metrics, trace)


def add_parser(subparsers: Any) -> None:
    """Register ``frontview run``."""
    from ..plotting.animation import WRITERS

    parser = subparsers.add_parser(
        "run",
        help="simulate a scenario; write trace, metrics and plots",
        description=(
            "Simulate a scenario (a built-in name such as paper-fig4, or a YAML file) and "
            "write trace.npz, metrics.json, trajectories.png and evaluation.png (and "
            "animation.gif/.mp4 with --animate) into --out, default out/<scenario name>/. "
            "Outputs are staged and moved in atomically: a failed run leaves earlier "
            "results intact. Cameras are numbered from 1 in plots, from 0 in trace arrays."
        ),
    )
    parser.add_argument("scenario", metavar="SCENARIO_OR_NAME",
                        help="built-in scenario name (see `frontview scenarios`) or YAML path")
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default: out/<scenario name>/)")
    parser.add_argument("--seed", type=int, default=None,
                        help="random seed (default: the scenario's own)")
    parser.add_argument("--animate", choices=WRITERS, default=None,
                        help="also write an animation (mp4 needs ffmpeg on PATH)")
    parser.add_argument("--progress", choices=("auto", "always", "never"), default="auto",
                        help="progress bar on stderr: auto (default) shows it on a terminal "
                             "for runs longer than half a second, always shows it at once")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview run``."""
    show = args.progress == "always" or (args.progress == "auto" and sys.stderr.isatty())
    delay = 0.0 if args.progress == "always" else 0.5
    bar = ProgressBar(sys.stderr, f"simulating {args.scenario}", delay=delay) if show else None
    result = run_scenario(args.scenario, args.out, seed=args.seed, animate=args.animate,
                          progress=bar)
    m = result.metrics
    print(f"{result.trace.meta.get('name')}: mean evaluation {m.mean_evaluation:.3f}, "
          f"coverage {m.coverage:.3f}, cameras used {m.cameras_used_mean:.2f}, "
          f"handoffs {m.handoffs}")
    for path in result.files:
        print(f"wrote {path}")
    return 0
