"""Busy paths against idle-stop: does waiting near the traffic shorten the wait for a good view?

The paper's further work (Section VI): "the algorithm could benefit from
learning about the most transited paths in the region, so that the sensors
would gravitate towards high-target-density areas". With ``idle: busy-paths``
released robots drive to waiting spots of an occupancy map learnt online from
the target estimates (:mod:`frontview.sim.world_mode`); with ``idle: stop``
they stop where they were released. This script runs a built-in world
scenario (default ``atrium``: most people cross from the west door to the east
door) under both policies over several seeds, with the same seed giving the
same arrivals under both, and compares

* time to first good view: per target, the time from its entry until its
  ``target_eval`` first reaches the planner's threshold
  (:func:`frontview.metrics.first_good_view`); the per-run figure is the mean
  over the targets that got one, reported with the share that did;
* mean evaluation: the paper's objective over the present target-samples;
* coverage, and the distance the team drove (the price of waiting elsewhere).

Means over seeds come with 95% t-intervals, and the paired differences
(busy-paths minus stop, seed by seed) with theirs. Usage::

    python examples/busy_paths_experiment.py --seeds 10 --out out/busy-paths
    python examples/busy_paths_experiment.py --scenario office --seeds 5 --jobs 2

Writes ``runs.csv`` (one row per seed and policy), ``summary.json`` and
``summary.md`` into ``--out``, atomically.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import math
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from frontview._io import write_json, write_text
from frontview.metrics import compute_metrics, first_good_view
from frontview.scenario import load_scenario, simulate
from frontview.sim.world_mode import IdlePolicy

POLICIES = ("stop", "busy-paths")
FIELDS = ("first_good_view", "viewed_share", "mean_evaluation", "coverage", "distance")


def run_one(scenario_name: str, policy: str, seed: int) -> dict[str, Any]:
    """One simulation; the per-run numbers of the comparison."""
    sc = load_scenario(scenario_name)
    # the scenario's map settings (cell, warmup, ...) with the policy under test
    idle = dataclasses.replace(sc.idle or IdlePolicy(), kind=policy)
    trace = simulate(dataclasses.replace(sc, idle=idle), seed=seed)
    m = compute_metrics(trace)
    fgv = first_good_view(trace)
    return {
        "policy": policy, "seed": seed, "targets": trace.n_targets,
        "first_good_view": float(np.nanmean(fgv)) if np.isfinite(fgv).any() else math.nan,
        "viewed_share": m.first_good_view_share,
        "mean_evaluation": m.mean_evaluation,
        "coverage": m.coverage,
        "distance": float(np.sum(m.distance)),
        "per_target": [None if math.isnan(v) else float(v) for v in fgv],
    }


def interval(values: np.ndarray) -> dict[str, float]:
    """Mean and 95% t-interval half-width of finite ``values``."""
    v = values[np.isfinite(values)]
    if v.size == 0:
        return {"mean": math.nan, "ci95": math.nan, "n": 0}
    half = float(stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / math.sqrt(v.size)) \
        if v.size > 1 else math.nan
    return {"mean": float(v.mean()), "ci95": half, "n": int(v.size)}


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    by = {p: sorted((r for r in rows if r["policy"] == p), key=lambda r: r["seed"])
          for p in POLICIES}
    out: dict[str, Any] = {"policies": {}, "difference": {}}
    for p in POLICIES:
        out["policies"][p] = {f: interval(np.array([r[f] for r in by[p]])) for f in FIELDS}
        pooled = np.array([v for r in by[p] for v in r["per_target"] if v is not None])
        out["policies"][p]["first_good_view_pooled"] = interval(pooled)
    for f in FIELDS:
        diff = np.array([b[f] - a[f] for a, b in zip(by["stop"], by["busy-paths"], strict=True)])
        out["difference"][f] = interval(diff)
    return out


def markdown(summary: dict[str, Any], scenario: str, seeds: int) -> str:
    def cell(d: dict[str, float], unit: str = "") -> str:
        return f"{d['mean']:.3f}{unit} ± {d['ci95']:.3f}"

    lines = [
        f"# Busy paths against idle-stop: `{scenario}`, {seeds} seeds",
        "",
        "Means over seeds with 95% t-intervals; the difference is busy-paths minus stop, "
        "paired by seed.",
        "",
        "| | time to first good view (s) | viewed share | mean evaluation | coverage | "
        "team distance (m) |",
        "|---|---|---|---|---|---|",
    ]
    for p in POLICIES:
        s = summary["policies"][p]
        lines.append(f"| {p} | {cell(s['first_good_view'])} | {cell(s['viewed_share'])} | "
                     f"{cell(s['mean_evaluation'])} | {cell(s['coverage'])} | "
                     f"{cell(s['distance'])} |")
    d = summary["difference"]
    lines.append(f"| difference | {cell(d['first_good_view'])} | {cell(d['viewed_share'])} | "
                 f"{cell(d['mean_evaluation'])} | {cell(d['coverage'])} | "
                 f"{cell(d['distance'])} |")
    pooled = {p: summary["policies"][p]["first_good_view_pooled"] for p in POLICIES}
    lines += ["", "Pooled over all targets of all seeds, time to first good view: " + ", ".join(
        f"{p} {pooled[p]['mean']:.3f} ± {pooled[p]['ci95']:.3f} s (n = {pooled[p]['n']})"
        for p in POLICIES) + "."]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="atrium", help="built-in name or YAML file")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    parser.add_argument("--out", type=Path, default=Path("out/busy-paths"),
                        help="output folder (default out/busy-paths)")
    args = parser.parse_args(argv)
    tasks = [(args.scenario, p, s) for s in range(args.seeds) for p in POLICIES]
    if args.jobs > 1:
        with ProcessPoolExecutor(args.jobs) as pool:
            rows = list(pool.map(run_one, *zip(*tasks, strict=True)))
    else:
        rows = []
        for i, task in enumerate(tasks):
            rows.append(run_one(*task))
            print(f"\r{i + 1}/{len(tasks)} runs", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
    summary = summarise(rows)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["policy", "seed", "targets", *FIELDS])
    writer.writeheader()
    for r in rows:
        writer.writerow({k: r[k] for k in writer.fieldnames})
    text = markdown(summary, args.scenario, args.seeds)
    write_text(args.out / "runs.csv", buf.getvalue())
    write_json(args.out / "summary.json", {"scenario": args.scenario, "seeds": args.seeds,
                                           **summary})
    write_text(args.out / "summary.md", text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
