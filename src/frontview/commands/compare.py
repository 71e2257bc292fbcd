"""``frontview compare``: policies side by side on one scenario, with confidence intervals.

Runs each policy of ``--policies`` on seeds ``--seed-start .. --seed-start +
--seeds - 1`` of SCENARIO (a built-in name or a YAML file), prints the table
(mean evaluation, coverage, cameras used, energy max share, team lifetime,
first battery depletion; each ``mean [low, high]`` over the seeds) and writes
into ``--out`` (default ``out/compare-<scenario name>/``): ``compare.csv`` (one
row per policy),
``compare.md``, ``runs.csv`` (one row per run; also ``runs.parquet`` when
pyarrow is importable), ``compare.png`` (bars with intervals; a metric with
no value in any run, such as the first depletion when no battery ran out, is
left out) and ``tradeoff.png`` (evaluation against lifetime), or ``.pdf`` /
``.svg`` with ``--figure-format``. Outputs are staged and moved in
atomically; ``--out``'s parent folder must exist. When every seed of a policy
gives the same run (a scenario without randomness), a warning says so on
stderr and in ``compare.md``: its intervals have zero width.

With ``--suite NAME`` (instead of SCENARIO) every member of the versioned
benchmark suite (:data:`frontview.experiments.suite.SUITES`) is run with its
own seed count (``--seeds`` overrides it only when given; ``--members``
picks members) and ``suite.md`` (per member: a table with intervals, the
paired differences against the first policy, the Pareto flags),
``suite.csv`` (the tables' numbers) and ``runs.csv`` (every run's own metrics:
member, policy, seed) are written into ``--out`` (default
``out/suite-<NAME>/``).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path
from typing import Any

import yaml

from .._io import write_text
from ..errors import ParameterError
from ..experiments.compare import compare_policies, scenario_document
from ..experiments.stats import CI_METHODS
from ..experiments.sweep import IdenticalRunsWarning
from ..experiments.tables import has_parquet, write_table
from ..metrics import LIFETIME_LEVEL, LIFETIME_WINDOW
from ..plotting.output import FIGURE_FORMATS
from ..policies.registry import policy_names
from ._common import check_out_folder, float_type, int_type
from .sweep import add_executor_options, open_executor, progress_for, staged_outputs

__all__ = ["add_parser", "parse_options", "run"]


def parse_options(items: list[str] | None) -> dict[str, dict[str, Any]]:
    """``["energy.weight=0.2", ...]`` as ``{"energy": {"weight": 0.2}}`` (values read as YAML).

    Examples
    --------
    >>> parse_options(["energy.weight=0.2", "static.layout=initial"])
    {'energy': {'weight': 0.2}, 'static': {'layout': 'initial'}}
    >>> parse_options(["weight=0.2"])
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: --set expects POLICY.OPTION=VALUE, got 'weight=0.2'
    """
    out: dict[str, dict[str, Any]] = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        policy, dot, option = key.partition(".")
        if not (sep and dot and policy and option):
            raise ParameterError(f"--set expects POLICY.OPTION=VALUE, got {item!r}")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            raise ParameterError(f"--set {item!r}: the value is not valid YAML") from None
        out.setdefault(policy, {})[option] = value
    return out


def add_parser(subparsers: Any) -> None:
    """Register ``frontview compare``."""
    parser = subparsers.add_parser(
        "compare",
        help="compare policies on a scenario over seeds, with confidence intervals",
        description=(
            "Run every policy of --policies on --seeds seeds of a scenario (a built-in name "
            "or a YAML file), print mean evaluation, coverage, cameras used, energy max share, "
            "team lifetime and first battery depletion per policy as mean [confidence "
            "interval] over the seeds, and "
            "write compare.csv, compare.md, runs.csv (and runs.parquet with pyarrow), "
            "compare.png and tradeoff.png into --out (default out/compare-<scenario name>/). "
            f"Policies: {', '.join(policy_names())}."
        ),
    )
    parser.add_argument("scenario", metavar="SCENARIO_OR_NAME", nargs="?", default=None,
                        help="built-in scenario name (see `frontview scenarios`) or YAML path "
                             "(or give --suite)")
    parser.add_argument("--suite", default=None, metavar="NAME",
                        help="run a versioned benchmark suite of generated scenarios instead "
                             "(e.g. v1); writes suite.md, suite.csv and runs.csv")
    parser.add_argument("--members", default=None, metavar="A,B",
                        help="with --suite: only these members (comma-separated)")
    parser.add_argument("--policies", required=True, metavar="A,B,C",
                        help=f"comma-separated policy names ({', '.join(policy_names())})")
    parser.add_argument("--seeds", type=int_type(minimum=1), default=None, metavar="N",
                        help="seeds per policy (default 10; with --suite each member's own)")
    parser.add_argument("--seed-start", type=int_type(minimum=0), default=0, metavar="S",
                        help="first seed (default 0)")
    parser.add_argument("--set", action="append", default=None, metavar="POLICY.OPTION=VALUE",
                        dest="options", help="a policy option, e.g. energy.weight=0.2 "
                                             "(repeatable)")
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default: out/compare-<scenario name>/)")
    parser.add_argument("--confidence", default=0.95,
                        type=float_type(low=0, high=1, low_open=True, high_open=True),
                        help="confidence level of the intervals (default 0.95)")
    parser.add_argument("--ci", choices=CI_METHODS, default="t",
                        help="interval method: t (Student, default) or bootstrap (percentile)")
    parser.add_argument("--lifetime-level", type=float_type(low=0, high=1, low_open=True),
                        default=LIFETIME_LEVEL,
                        help=f"coverage level of the team lifetime (default {LIFETIME_LEVEL})")
    parser.add_argument("--lifetime-window", type=float_type(low=0), default=LIFETIME_WINDOW,
                        help=f"window of the team lifetime, s (default {LIFETIME_WINDOW:g})")
    parser.add_argument("--figure-format", choices=FIGURE_FORMATS, default="png",
                        help="format of compare.* and tradeoff.* (default png)")
    add_executor_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview compare``."""
    from matplotlib.figure import Figure

    from ..experiments.plots import plot_comparison, plot_tradeoff, plotted_metrics
    from ..plotting.output import save_figure

    policies = [p.strip() for p in args.policies.split(",") if p.strip()]
    if (args.suite is None) == (args.scenario is None):
        raise ParameterError("give a SCENARIO or --suite NAME, not both or neither")
    if args.suite is not None:
        return _run_suite(args, policies)
    if args.seeds is None:
        args.seeds = 10
    options = parse_options(args.options)
    doc, _ = scenario_document(args.scenario)
    name = str(doc.get("name", args.scenario))
    out = args.out if args.out is not None else Path("out") / f"compare-{name}"
    check_out_folder(out, given=args.out is not None)  # before the runs, not after
    seeds = range(args.seed_start, args.seed_start + args.seeds)
    with open_executor(args.jobs, args.dask, timeout=args.dask_timeout) as executor, \
            warnings.catch_warnings():
        warnings.simplefilter("ignore", IdenticalRunsWarning)  # printed below, once
        cmp = compare_policies(
            args.scenario, policies, seeds=seeds, options=options, executor=executor,
            max_workers=args.jobs, progress=progress_for(args.progress, f"compare {name}"),
            confidence=args.confidence, method=args.ci, lifetime_level=args.lifetime_level,
            lifetime_window=args.lifetime_window,
        )
    same = cmp.identical_note()
    if same is not None:
        print(f"frontview compare: warning: {same}", file=sys.stderr)
    ext = args.figure_format
    with staged_outputs(out, given=args.out is not None) as staging:
        cmp.write_csv(staging / "compare.csv")
        write_text(staging / "compare.md", cmp.to_markdown())
        result = cmp.result
        write_table(result.rows, result.columns, staging / "runs.csv")
        if has_parquet():
            write_table(result.rows, result.columns, staging / "runs.parquet")
        shown = plotted_metrics(cmp)  # no empty panel (first depletion when none ran out)
        fig = Figure(figsize=(3.2 * len(shown), 4.6), layout="constrained")
        plot_comparison(cmp, axes=list(fig.subplots(1, len(shown), squeeze=False)[0]))
        save_figure(fig, staging / f"compare.{ext}", dpi=110)
        fig = Figure(figsize=(7.5, 4.5))
        plot_tradeoff(cmp, ax=fig.add_subplot())
        save_figure(fig, staging / f"tradeoff.{ext}", dpi=110)
        names = sorted(p.name for p in staging.iterdir())
    print(cmp.to_text())
    print()
    print(cmp.note())
    for fname in names:
        print(f"wrote {out / fname}")
    return 0


def _run_suite(args: argparse.Namespace, policies: list[str]) -> int:
    """``frontview compare --suite NAME``."""
    from ..experiments.suite import run_suite, suite_members

    if args.options:
        raise ParameterError("--set is not used with --suite; give options in --policies "
                             "(NAME:KEY=VALUE)")
    only = None if args.members is None else [m.strip() for m in args.members.split(",")
                                              if m.strip()]
    suite_members(args.suite, only=only)  # unknown names fail before any run
    out = args.out if args.out is not None else Path("out") / f"suite-{args.suite}"
    check_out_folder(out, given=args.out is not None)
    bars: dict[str, Any] = {}

    def progress(member: str, done: int, total: int) -> None:
        if member not in bars:
            bars[member] = progress_for(args.progress, f"suite {args.suite} {member}")
        if bars[member] is not None:
            bars[member](done, total)

    with open_executor(args.jobs, args.dask, timeout=args.dask_timeout) as executor, \
            warnings.catch_warnings():
        warnings.simplefilter("ignore", IdenticalRunsWarning)
        report = run_suite(args.suite, policies, only=only, seeds=args.seeds,
                           executor=executor, max_workers=args.jobs, progress=progress)
    text = report.to_markdown()
    with staged_outputs(out, given=args.out is not None) as staging:
        write_text(staging / "suite.md", text)
        report.write_csv(staging / "suite.csv")
        report.write_runs_csv(staging / "runs.csv")
        names = sorted(p.name for p in staging.iterdir())
    print(text)
    for fname in names:
        print(f"wrote {out / fname}")
    return 0
