"""The paper's policy against every baseline on generated scenarios, with confidence intervals.

Usage::

    python examples/compare_policies.py OUT_DIR [--seeds 30] [--jobs N] [--quick]

Every seed generates its own scenario (6 cameras, 3 random-walk targets at
0.04-0.08 m/s in a 4 m x 4 m arena; :mod:`frontview.experiments.generator`)
and every policy runs on it, so all comparisons are paired. Batteries hold 40
J and the electronics draw 0.05 W: a robot the closest-robot rule keeps busy
(about 0.75 W) runs out after roughly a minute, and the whole team within the
180 s run, so the team lifetime is measured, not censored.

Writes into OUT_DIR:

* ``main/``: the ``frontview compare`` outputs for all six policies
  (compare.csv/.md, runs.csv, compare.png, tradeoff.png);
* ``differences.csv`` / ``.md``: each baseline minus the paper's policy,
  paired over seeds, with 95% intervals;
* ``weights.csv`` / ``.md``: the energy-aware rule for several weights
  against the closest-robot rule (lifetime, first depletion, evaluation);
* ``ample.csv`` / ``.md``: the same scenarios with batteries that never run
  out, to price the energy-aware rule in evaluation alone (and to see its
  energy spread: with finite batteries every battery ends empty, so the
  largest energy share is 1/6 for every policy that drains them);
* ``README.md``: all the tables.

``--quick`` runs 3 seeds of 30 s scenarios (a smoke test, not an experiment).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from frontview._io import write_text
from frontview.commands.sweep import RunProgress, staged_outputs
from frontview.experiments import (
    Comparison,
    compare_policies,
    markdown_table,
    paired_difference,
    write_table,
)
from frontview.experiments.compare import TABLE_METRICS
from frontview.experiments.plots import plot_comparison, plot_tradeoff

POLICIES = ["paper", "energy", "hungarian", "nearest", "static", "acmommt"]
ENERGY_WEIGHT = 0.1  # m/J: a robot that has driven 1 m more (5 J) must be 0.5 m closer
WEIGHTS = [0.02, 0.05, 0.1, 0.2, 0.5]
METRICS = [("mean_evaluation", "mean evaluation", 3), ("coverage", "coverage", 3),
           ("cameras_used_mean", "cameras used", 2), ("energy_max_share", "energy max share", 3),
           ("lifetime", "lifetime (s)", 1), ("first_depletion", "first depletion (s)", 1)]


def scenario(quick: bool, **overrides: Any) -> dict[str, Any]:
    """The generator settings of the experiment."""
    cfg: dict[str, Any] = {
        "n_cameras": 6, "n_targets": 3, "n_obstacles": 0, "arena": [4.0, 4.0],
        "target_speed": [0.04, 0.08], "robot_speed": 0.25, "duration": 180.0, "dt": 0.05,
        "battery_capacity": 40.0, "idle_power": 0.05,
    }
    if quick:
        cfg.update(duration=30.0, battery_capacity=8.0)
    cfg.update(overrides)
    return cfg


def run(label: str, policies: list[str], seeds: range, args: argparse.Namespace,
        **kwargs: Any) -> Comparison:
    bar = RunProgress(sys.stderr, label)
    return compare_policies(None, policies, seeds=seeds, max_workers=args.jobs, progress=bar,
                            **kwargs)


def differences(cmp: Comparison, base: str) -> tuple[list[str], list[list[str]], list[dict]]:
    header = ["policy minus " + base] + [title for _, title, _ in METRICS]
    body, rows = [], []
    for policy, label in zip(cmp.policies, cmp.labels, strict=True):
        if policy == base:
            continue
        cells, row = [label], {"policy": label}
        for metric, _, digits in METRICS:
            ci = cmp.difference(policy, base, metric)
            cells.append(ci.format(digits) + (f" (n={ci.n})" if ci.n < len(cmp.seeds) else ""))
            row.update({f"{metric}_diff": ci.mean, f"{metric}_ci_low": ci.low,
                        f"{metric}_ci_high": ci.high, f"{metric}_n": ci.n})
        body.append(cells)
        rows.append(row)
    return header, body, rows


def write_diff(folder: Path, name: str, title: str, cmp: Comparison, base: str) -> str:
    header, body, rows = differences(cmp, base)
    columns = ["policy"] + [f"{m}_{s}" for m, _, _ in METRICS
                            for s in ("diff", "ci_low", "ci_high", "n")]
    write_table(rows, columns, folder / f"{name}.csv")
    text = (f"## {title}\n\nPaired over the same {len(cmp.seeds)} seeds (generated scenarios); "
            f"mean difference [95% Student-t interval].\n\n{markdown_table(header, body)}\n")
    write_text(folder / f"{name}.md", text)
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path, help="folder for the tables and figures")
    parser.add_argument("--seeds", type=int, default=30, help="seeds (default 30, at least 20)")
    parser.add_argument("--jobs", type=int, default=None, help="worker processes")
    parser.add_argument("--quick", action="store_true", help="3 short seeds: a smoke test")
    args = parser.parse_args(argv)
    n = 3 if args.quick else args.seeds
    if not args.quick and n < 20:
        parser.error("--seeds must be at least 20 (the issue's bar), or use --quick")
    seeds = range(n)
    started = time.perf_counter()
    energy_opts = {"energy": {"weight": ENERGY_WEIGHT}}

    main_cmp = run("all policies", POLICIES, seeds, args, generator=scenario(args.quick),
                   options=energy_opts)
    weight_cmps = {w: run(f"energy weight {w}", ["energy"], seeds, args,
                          generator=scenario(args.quick), options={"energy": {"weight": w}})
                   for w in WEIGHTS}
    ample = run("ample batteries", ["paper", "energy"], seeds, args,
                generator=scenario(args.quick, battery_capacity=1e6), options=energy_opts)
    elapsed = time.perf_counter() - started

    out: Path = args.out
    with staged_outputs(out) as staging:
        main_dir = staging / "main"
        main_dir.mkdir()
        main_cmp.write_csv(main_dir / "compare.csv")
        write_text(main_dir / "compare.md", main_cmp.to_markdown())
        write_table(main_cmp.result.rows, main_cmp.result.columns, main_dir / "runs.csv")
        fig = Figure(figsize=(19, 4.2))
        plot_comparison(main_cmp, axes=list(fig.subplots(1, len(TABLE_METRICS))))
        fig.savefig(main_dir / "compare.png", dpi=110, bbox_inches="tight")
        fig = Figure(figsize=(6.5, 4.5))
        plot_tradeoff(main_cmp, ax=fig.add_subplot())
        fig.savefig(main_dir / "tradeoff.png", dpi=110, bbox_inches="tight")

        sections = [main_cmp.to_markdown().replace("# ", "## ", 1)]
        sections.append(write_diff(staging, "differences", "Every baseline against the paper",
                                   main_cmp, "paper"))
        # the weight sweep: each energy run paired with the main run's closest-robot rule
        header = ["energy weight (m/J)"] + [f"{t} minus paper" for _, t, _ in METRICS]
        body, rows = [], []
        for w in WEIGHTS:
            cmp = weight_cmps[w]
            cells, row = [f"{w:g}"], {"weight": w}
            for metric, _, digits in METRICS:
                ci = paired_difference(cmp.values("energy", metric),
                                       main_cmp.values("paper", metric))
                cells.append(ci.format(digits))
                row.update({f"{metric}_diff": ci.mean, f"{metric}_ci_low": ci.low,
                            f"{metric}_ci_high": ci.high})
            body.append(cells)
            rows.append(row)
        write_table(rows, ["weight"] + [f"{m}_{s}" for m, _, _ in METRICS
                                        for s in ("diff", "ci_low", "ci_high")],
                    staging / "weights.csv")
        text = ("## The energy-aware rule for several weights, minus the closest-robot rule\n\n"
                f"Paired over {n} seeds; mean difference [95% Student-t interval].\n\n"
                f"{markdown_table(header, body)}\n")
        write_text(staging / "weights.md", text)
        sections.append(text)
        text = write_diff(staging, "ample", "Batteries that never run out: the "
                          "energy-aware rule's cost in evaluation alone", ample, "paper")
        absolute = ample.to_markdown().replace("# ", "### ", 1)
        write_text(staging / "ample.md", f"{text}\n{absolute}")
        sections.append(f"{text}\n{absolute}")
        write_text(staging / "README.md",
                   "# frontview: the paper's policy against the baselines\n\n"
                   f"Reproduce: `python examples/compare_policies.py OUT --seeds {n}"
                   f"{' --quick' if args.quick else ''}` ({elapsed:.0f} s here).\n\n"
                   + "\n".join(sections))
    print(main_cmp.to_text())
    print()
    print((out / "differences.md").read_text())
    print((out / "weights.md").read_text())
    print((out / "ample.md").read_text())
    print(f"wrote {out}/ in {elapsed:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
