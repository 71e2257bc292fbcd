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
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._io import staged_folder, write_json
from ..metrics import Metrics, compute_metrics, with_reference
from ..plotting.output import FIGURE_FORMATS
from ..rng import Seed
from ..scenario import build_simulation, load_scenario
from ..sim.trace import Trace
from ._common import (
    FractionProgress,
    add_animation_options,
    animation_options,
    check_out_folder,
    int_type,
    progress_wanted,
)

__all__ = ["RunResult", "add_parser", "run", "run_scenario", "write_outputs"]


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


def write_outputs(
    trace: Trace, out: Path, *, animate: str | None = None, metrics: Metrics | None = None,
    animation: dict[str, Any] | None = None, figure_format: str = "png",
) -> tuple[Path, ...]:
    """Write a trace's outputs into ``out`` through a staging folder (see the module docstring).

    ``animation`` holds the keyword arguments of
    :func:`frontview.plotting.animation.animate` (fps, frames, size, progress);
    ``figure_format`` is ``png``, ``pdf`` or ``svg``.
    """
    from matplotlib.figure import Figure

    from ..plotting.animation import animate as write_animation
    from ..plotting.evaluation import plot_evaluation
    from ..plotting.output import save_figure
    from ..plotting.trajectories import plot_trajectories

    trace = with_reference(trace)
    metrics = compute_metrics(trace) if metrics is None else metrics
    with staged_folder(out) as staging:
        ext = figure_format
        names = ["trace.npz", "metrics.json", f"trajectories.{ext}", f"evaluation.{ext}"]
        trace.save(staging / "trace.npz")
        write_json(staging / "metrics.json", metrics.to_dict())
        fig = Figure(figsize=(9, 6))
        plot_trajectories(trace, ax=fig.add_subplot())
        save_figure(fig, staging / f"trajectories.{ext}", dpi=110)
        fig = Figure(figsize=(7.5, 6))
        top, bottom = fig.subplots(2, 1, sharex=True)
        plot_evaluation(trace, axes=[top, bottom])
        save_figure(fig, staging / f"evaluation.{ext}", dpi=110)
        if animate is not None:
            name = f"animation.{animate}"
            write_animation(trace, staging / name, fmt=animate, **(animation or {}))
            names.append(name)
    return tuple(out / n for n in names)


def run_scenario(
    source: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    *,
    seed: Seed = None,
    animate: str | None = None,
    progress: Callable[[float], None] | None = None,
    animation: dict[str, Any] | None = None,
    figure_format: str = "png",
    live: Any = None,
    on_live_start: Callable[[Any], None] | None = None,
) -> RunResult:
    """Load, simulate and write one scenario (the work of ``frontview run``).

    The simulation is a loop over :meth:`frontview.sim.Simulation.step`; with
    ``live`` (:class:`frontview.viz.live.LiveOptions`) the same run is streamed
    to Foxglove while it steps, and its trace is the one written.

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
    animation : dict, optional
        Options of the animation (see :func:`write_outputs`).
    figure_format : {"png", "pdf", "svg"}
    live : LiveOptions, optional
    on_live_start : callable, optional
        Called with the live stream once it listens (to print its URL).
    """
    scenario = load_scenario(source)
    folder = Path("out") / scenario.name if out is None else Path(out)
    sim = build_simulation(scenario)
    run_seed = scenario.seed if seed is None else seed
    if live is None:
        sim.reset(run_seed)
        while not sim.done:
            sim.step()
            if progress is not None:
                progress(sim.fraction)
    else:
        from ..viz.live import simulation_prefixes, stream_run

        def prefixes() -> Any:
            for prefix in simulation_prefixes(sim, seed=run_seed):
                if progress is not None:
                    progress(sim.fraction)
                yield prefix

        stream_run(prefixes(), options=live, on_start=on_live_start)
    trace = with_reference(sim.trace())
    metrics = compute_metrics(trace)
    files = write_outputs(trace, folder, animate=animate, metrics=metrics,
                          animation=animation, figure_format=figure_format)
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
    parser.add_argument("--seed", type=int_type(minimum=0), default=None,
                        help="random seed (default: the scenario's own)")
    parser.add_argument("--animate", choices=WRITERS, default=None,
                        help="also write an animation (mp4 needs ffmpeg on PATH)")
    parser.add_argument("--figure-format", choices=FIGURE_FORMATS, default="png",
                        help="format of trajectories.* and evaluation.* (default png)")
    add_animation_options(parser)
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


def _live_options(args: argparse.Namespace) -> Any:
    from ..viz.live import LiveOptions

    return LiveOptions(port=args.live_port, wait_for_client=args.live_wait,
                       speed=args.live_speed if args.live_speed > 0 else None)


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
    if args.out is not None:
        check_out_folder(args.out)
    show = progress_wanted(args.progress)
    delay = 0.0 if args.progress == "always" else 0.5
    bar = FractionProgress(sys.stderr, f"simulating {args.scenario}", delay=delay) if show else None
    animation = animation_options(args)
    if show and args.animate is not None:
        animation["progress"] = FractionProgress(sys.stderr, f"rendering animation.{args.animate}",
                                                 delay=delay)
    live = _live_options(args) if getattr(args, "live", False) else None
    try:
        result = run_scenario(
            args.scenario, args.out, seed=args.seed, animate=args.animate, progress=bar,
            animation=animation, figure_format=args.figure_format, live=live,
            on_live_start=lambda s: print(f"live: {s.url} (open it in Foxglove)", flush=True),
        )
    finally:
        for each in (bar, animation.get("progress")):
            if each is not None:
                each.close()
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
