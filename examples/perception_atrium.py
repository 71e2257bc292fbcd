"""The atrium with traffic under estimated perception (issue 12): tracking and its cost.

Runs the built-in ``atrium`` (people arriving at random through four doors, five
cameras) over 10 seeds twice: with perfect perception (the paper's assumption)
and with ``perception: estimated``, that is camera detections (noise, dropouts,
line of sight) tracked by the ``gnn`` multi-target tracker (M-of-N birth,
coasting, death after silence) from the robots' beacon-localized poses. It
prints, with 95 % confidence intervals over the seeds (Student t):

* the mean GOSPA (c = 1 m, p = 1, alpha = 2) of the tracks against the truth,
* the identity switches per target, the track purity and the time from a
  target's entry to its first confirmed track,
* the mean evaluation (the paper's objective) of both and the change, paired
  by seed.

Run with ``python examples/perception_atrium.py`` (a few minutes on 2 cores;
``--seeds N`` for fewer).
"""

from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from scipy import stats

from frontview.metrics import compute_metrics
from frontview.scenario import parse_scenario, simulate
from frontview.scenario.io import builtin_text, parse_yaml


def _one(seed: int) -> dict[str, float]:
    data = parse_yaml(builtin_text("atrium"), file="builtin:atrium")
    perfect = compute_metrics(simulate(parse_scenario(data, file="atrium"), seed=seed))
    data["perception"] = "estimated"
    est = compute_metrics(simulate(parse_scenario(data, file="atrium"), seed=seed))
    return {
        "perfect": perfect.mean_evaluation, "estimated": est.mean_evaluation,
        "change": est.mean_evaluation - perfect.mean_evaluation,
        "gospa": est.gospa_mean, "switches": est.identity_switches_per_target,
        "purity": est.track_purity, "time_to_track": est.time_to_track_mean,
        "tracked_share": est.time_to_track_share, "targets": float(est.n_targets),
    }


def interval(values: list[float]) -> tuple[float, float]:
    """Mean and half-width of the 95 % Student-t interval."""
    x = np.asarray(values, dtype=float)
    if x.size < 2:
        return float(x.mean()), math.nan
    half = stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size)
    return float(x.mean()), float(half)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    seeds = list(range(args.seeds))
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(_one, seeds))
    print(f"atrium with traffic, seeds {seeds[0]}..{seeds[-1]} "
          f"({sum(r['targets'] for r in rows) / len(rows):.1f} targets per run)")
    for key, label in (("gospa", "mean GOSPA (c = 1 m, p = 1), m"),
                       ("switches", "identity switches per target"),
                       ("purity", "track purity"),
                       ("time_to_track", "time to first confirmed track, s"),
                       ("tracked_share", "share of targets ever tracked"),
                       ("perfect", "mean evaluation, perfect perception"),
                       ("estimated", "mean evaluation, estimated perception"),
                       ("change", "change in mean evaluation (estimated - perfect)")):
        mean, half = interval([r[key] for r in rows])
        print(f"  {label:48s} {mean:+.4f} +- {half:.4f}" if key == "change"
              else f"  {label:48s} {mean:.4f} +- {half:.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
