"""``frontview run``: simulate a scenario and write its trace, metrics and plots.

Outputs go to ``--out`` (default ``out/<scenario name>/``): ``trace.npz``,
``metrics.json``, ``trajectories.png``, ``evaluation.png`` and, with
``--animate``, ``animation.gif`` or ``animation.mp4``. Everything is first
written to a staging folder beside the output folder, which then replaces it in
one atomic swap (:func:`frontview._io.staged_folder`), so a run that fails, is
interrupted (SIGINT, SIGTERM: exit 130 or 143, one line, no traceback, partial
outputs discarded) or is killed leaves the earlier results untouched; a staging
folder left by a killed run is removed by the next run into the same folder.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from .._io import staged_folder, write_json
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
    with staged_folder(out) as staging:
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
    parser.add_argument("--view", action="store_true",
                        help="also write replay.html, a self-contained HTML replay")
    parser.add_argument("--live", action="store_true",
                        help="first stream the run to the Foxglove app while it steps "
                             "(ws://127.0.0.1:PORT; needs the viz extra), then write outputs")
    parser.add_argument("--live-port", type=int, default=8765,
                        help="port of --live (default 8765; 0 picks a free one)")
    parser.add_argument("--live-speed", type=float, default=1.0,
                        help="simulated seconds per second for --live (default 1: real "
                             "time; 0: as fast as it runs)")
    parser.add_argument("--live-wait", type=float, default=0.0,
                        help="seconds --live waits for the app to connect before stepping")
    parser.set_defaults(func=run)


def _live(args: argparse.Namespace) -> None:
    from ..viz.live import LiveOptions, live_scenario

    options = LiveOptions(port=args.live_port, wait_for_client=args.live_wait,
                          speed=args.live_speed if args.live_speed > 0 else None)
    report = live_scenario(args.scenario, seed=args.seed, options=options,
                           on_start=lambda s: print(f"live: {s.url} (open it in Foxglove)",
                                                    flush=True))
    print(f"live: streamed {report.samples} samples and {report.plans} plans in "
          f"{report.seconds:.1f} s")


class RunInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived during ``frontview run`` (a KeyboardInterrupt, so that
    ``except Exception`` in the simulation does not swallow it)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _interruptible(func: Callable[[argparse.Namespace], int]) -> Callable[..., int]:
    """Turn SIGINT/SIGTERM into :class:`RunInterrupted`: staged outputs are discarded on the
    way out, one line is printed and the exit code is 128 + the signal number."""

    def wrapper(args: argparse.Namespace) -> int:
        def stop(signum: int, frame: Any) -> None:
            for sig in (signal.SIGINT, signal.SIGTERM):  # once: let the cleanup finish
                signal.signal(sig, signal.SIG_IGN)
            raise RunInterrupted(signum)

        try:
            old = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
        except ValueError:  # not the main thread: no handlers, default behaviour
            return func(args)
        try:
            return func(args)
        except RunInterrupted as exc:
            name = signal.Signals(exc.signum).name
            print(f"frontview run: interrupted by {name}; partial outputs discarded, "
                  "earlier results left as they were", file=sys.stderr)
            return 128 + exc.signum
        finally:
            for sig, handler in old.items():
                signal.signal(sig, handler)

    wrapper.__doc__ = func.__doc__
    return wrapper


@_interruptible
def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview run``."""
    show = args.progress == "always" or (args.progress == "auto" and sys.stderr.isatty())
    delay = 0.0 if args.progress == "always" else 0.5
    bar = ProgressBar(sys.stderr, f"simulating {args.scenario}", delay=delay) if show else None
    if getattr(args, "live", False):
        _live(args)
    result = run_scenario(args.scenario, args.out, seed=args.seed, animate=args.animate,
                          progress=bar)
    m = result.metrics
    print(f"{result.trace.meta.get('name')}: mean evaluation {m.mean_evaluation:.3f}, "
          f"coverage {m.coverage:.3f}, cameras used {m.cameras_used_mean:.2f}, "
          f"handoffs {m.handoffs}")
    if getattr(args, "view", False):
        from ..viz.replay import write_replay

        result = dataclasses.replace(
            result, files=(*result.files, write_replay(result.trace,
                                                       result.out / "replay.html").path))
    for path in result.files:
        print(f"wrote {path}")
    return 0
