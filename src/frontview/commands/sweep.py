"""``frontview sweep``: run a parameter grid over seeds and aggregate the results.

Reads a sweep spec (:mod:`frontview.experiments.sweep` describes the format),
runs every (grid point, seed) on a local process pool (``--jobs``), in this
process (``--jobs 1``) or on a Dask cluster (``--dask tcp://HOST:PORT``; the
workers need frontview installed), with a progress bar (runs done, ETA) on
stderr that moves after every run. Writes into ``--out`` (default
``out/sweep-<name>/``; its parent folder must exist): ``runs.csv`` (one row
per run), ``summary.csv`` (per grid point: n and each metric's mean with its
confidence interval), the same as ``.parquet`` when pyarrow is importable,
and ``summary.md``. The folder is staged beside ``--out`` and swapped in
atomically, so a failed sweep leaves earlier results intact. When every seed
of a grid point gives the same run, a warning says so (stderr and
``summary.md``). ``examples/sweep.yaml`` is a commented example spec.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .._io import write_text
from ..errors import ParameterError
from ..experiments.stats import CI_METHODS, mean_ci
from ..experiments.sweep import SerialExecutor, SweepResult, load_sweep_spec, run_sweep
from ..experiments.tables import has_parquet, markdown_table
from ._common import RunProgress, check_out_folder, float_type, int_type, progress_wanted

__all__ = ["RunProgress", "add_executor_options", "add_parser", "open_executor", "progress_for",
           "run", "staged_outputs"]


def progress_for(choice: str, label: str) -> Callable[[int, int], None] | None:
    """The progress callback for ``--progress`` (auto: only on a terminal): a tqdm bar of runs
    with elapsed time and ETA, updated after every run (with ``--jobs 1`` too)."""
    if progress_wanted(choice):
        return RunProgress(sys.stderr, label)
    return None


@contextmanager
def open_executor(jobs: int | None, dask: str | None, *, timeout: float = 20.0) -> Iterator[Any]:
    """The executor for ``--jobs`` / ``--dask``: a Dask client's, a serial one, or None (pool).

    ``timeout`` bounds the wait for the Dask scheduler, s.

    Raises
    ------
    ValueError
        If ``--dask`` is given without the distributed package, or the
        scheduler cannot be reached.
    """
    if dask is not None:
        try:
            from distributed import Client
        except ImportError:
            raise ParameterError(
                "--dask needs the distributed package: pip install 'frontview[dask]'"
            ) from None
        try:
            client = Client(dask, timeout=f"{timeout}s")
        except (OSError, TimeoutError) as exc:
            raise ParameterError(
                f"could not connect to the Dask scheduler at {dask}: {exc}"
            ) from None
        try:
            yield client.get_executor(pure=False)
        finally:
            client.close()
    elif jobs == 1:
        yield SerialExecutor()
    else:
        yield None


@contextmanager
def staged_outputs(out: Path, *, given: bool = True) -> Iterator[Path]:
    """A staging folder beside ``out`` that replaces it atomically on success
    (:func:`frontview._io.staged_folder`).

    ``out`` is created, but its parent folders only when ``given`` is False
    (a default path): see :func:`~frontview.commands._common.check_out_folder`.
    """
    from .._io import staged_folder

    check_out_folder(out, given=given)
    with staged_folder(out) as staging:
        yield staging


def add_executor_options(parser: argparse.ArgumentParser) -> None:
    """``--jobs``, ``--dask`` and ``--progress``, shared by sweep and compare."""
    parser.add_argument("--jobs", type=int_type(minimum=1), default=None, metavar="N",
                        help="local worker processes (default: one per CPU; 1 runs in this "
                             "process)")
    parser.add_argument("--dask", default=None, metavar="tcp://HOST:PORT",
                        help="run on the Dask cluster with this scheduler address instead")
    parser.add_argument("--dask-timeout", type=float_type(low=0, low_open=True), default=20.0,
                        metavar="SECONDS",
                        help="how long to wait for the Dask scheduler (default 20)")
    parser.add_argument("--progress", choices=("auto", "always", "never"), default="auto",
                        help="progress bar on stderr, with ETA, updated after every run: "
                             "auto (default) on a terminal only")


def _cells(result: SweepResult, summary: list[dict[str, Any]], confidence: float,
           method: str) -> tuple[list[str], list[list[str]]]:
    params = list(result.param_columns)
    header = [*params, "n", *result.spec.metrics]
    body = []
    for i, row in enumerate(summary):
        cells = [str(row.get(p, "")) for p in params] + [str(row["n"])]
        for m in result.spec.metrics:
            ci = mean_ci(result.values(m, i), confidence=confidence, method=method)
            cells.append(ci.format(1 if m in ("lifetime", "first_depletion") else 3))
        body.append(cells)
    return header, body


def add_parser(subparsers: Any) -> None:
    """Register ``frontview sweep``."""
    parser = subparsers.add_parser(
        "sweep",
        help="run a parameter grid over seeds; write runs and summary tables",
        description=(
            "Run the grid of a sweep spec (YAML: scenario or generator, seeds, grid, metrics) "
            "over its seeds on a local process pool or a Dask cluster, and write runs.csv, "
            "summary.csv (mean and confidence interval per grid point), their .parquet "
            "versions when pyarrow is importable, and summary.md into --out (default "
            "out/sweep-<name>/). Outputs are staged and moved in atomically. See "
            "examples/sweep.yaml for a commented spec."
        ),
    )
    parser.add_argument("spec", metavar="SPEC.yaml", type=Path, help="the sweep spec file")
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default: out/sweep-<name>/)")
    parser.add_argument("--format", choices=("auto", "csv", "parquet"), default="auto",
                        help="table format: csv, parquet (needs pyarrow) or auto (default: csv, "
                             "and parquet too when pyarrow is importable)")
    parser.add_argument("--confidence", default=0.95,
                        type=float_type(low=0, high=1, low_open=True, high_open=True),
                        help="confidence level of the intervals (default 0.95)")
    parser.add_argument("--ci", choices=CI_METHODS, default="t",
                        help="interval method: t (Student, default) or bootstrap (percentile)")
    add_executor_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview sweep``."""
    if args.format == "parquet" and not has_parquet():
        raise ParameterError("--format parquet needs pyarrow (pip install pyarrow)")
    spec = load_sweep_spec(args.spec)
    out = args.out if args.out is not None else Path("out") / f"sweep-{spec.name}"
    check_out_folder(out, given=args.out is not None)  # before hours of runs, not after
    formats = {"csv": ("csv",), "parquet": ("parquet",)}.get(
        args.format, ("csv", "parquet") if has_parquet() else ("csv",))
    with open_executor(args.jobs, args.dask, timeout=args.dask_timeout) as executor:
        result = run_sweep(spec, executor=executor, max_workers=args.jobs,
                           progress=progress_for(args.progress, f"sweep {spec.name}"),
                           warn_identical=False)
    same = result.identical_note()
    if same is not None:
        print(f"frontview sweep: warning: {same}", file=sys.stderr)
    summary = result.summary(confidence=args.confidence, method=args.ci)
    header, body = _cells(result, summary, args.confidence, args.ci)
    table = markdown_table(header, body)
    warning = f"\n**Warning**: {same}.\n" if same is not None else ""
    with staged_outputs(out, given=args.out is not None) as staging:
        result.write(staging, formats=formats, confidence=args.confidence, method=args.ci)
        write_text(staging / "summary.md",
                   f"# Sweep {spec.name}\n\n{len(result.rows)} runs, seeds "
                   f"{', '.join(map(str, spec.seeds))}; cells are mean "
                   f"[{round(100 * args.confidence)}% {args.ci} interval] over seeds.\n\n"
                   f"{table}\n{warning}")
        names = sorted(p.name for p in staging.iterdir())
    print(table)
    for name in names:
        print(f"wrote {out / name}")
    return 0
