"""The paper's scenarios with estimated perception instead of perfect knowledge (issues 6, 12).

Runs ``paper-fig4`` and ``paper-fig6`` over 10 seeds twice: with perfect
perception (the paper's assumption) and with ``perception: estimated``, that
is camera detections of the targets (noise, dropouts) tracked by the ``gnn``
multi-target tracker (tracks born from detections, M-of-N confirmation: the
team knows nothing of the targets at the start) and beacon localization of the
robots (dead reckoning plus eq. (6) fixes, :class:`frontview.perception.RobotLocalizer`)
with four beacons at the corners of the scene, 1 m out. It prints, per
scenario, the mean evaluation (the paper's objective) of both, their paired
difference with a 95 % interval over the seeds, and the estimation errors.

Run with ``python examples/perception_in_the_loop.py`` (about a minute).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from frontview.metrics import (
    compute_metrics,
    robot_heading_rmse,
    robot_position_rmse,
    target_facing_rmse,
    target_position_rmse,
)
from frontview.scenario import parse_scenario
from frontview.scenario.build import simulate
from frontview.scenario.io import builtin_text, parse_yaml

SCENARIOS = ("paper-fig4", "paper-fig6")
SEEDS = tuple(range(10))


def run(name: str) -> dict[str, list[float]]:
    """Mean evaluation with perfect and estimated perception, and the errors, per seed."""
    data = parse_yaml(builtin_text(name), file=f"builtin:{name}")
    perfect = parse_scenario(data, file=name)
    data["perception"] = "estimated"
    estimated = parse_scenario(data, file=name)
    rows: dict[str, list[float]] = {k: [] for k in
                                    ("perfect", "estimated", "robot_pos", "robot_head",
                                     "target_pos", "target_face", "gospa")}
    for seed in SEEDS:
        base = compute_metrics(simulate(perfect, seed=seed))
        trace = simulate(estimated, seed=seed)
        est = compute_metrics(trace)
        rows["perfect"].append(base.mean_evaluation)
        rows["estimated"].append(est.mean_evaluation)
        rows["robot_pos"].append(robot_position_rmse(trace))
        rows["robot_head"].append(robot_heading_rmse(trace))
        rows["target_pos"].append(target_position_rmse(trace))
        rows["target_face"].append(target_facing_rmse(trace))
        rows["gospa"].append(est.gospa_mean or math.nan)
    return rows


def main() -> None:
    print(f"seeds {SEEDS[0]}..{SEEDS[-1]}; change = estimated - perfect, 95 % t interval")
    print(f"{'scenario':12} {'perfect':>8} {'estimated':>9} {'change':>17}  {'robot m':>8} "
          f"{'robot deg':>9} {'target m':>8} {'facing deg':>10} {'GOSPA m':>8}")
    for name in SCENARIOS:
        r = run(name)
        diff = np.array(r["estimated"]) - np.array(r["perfect"])
        half = stats.t.ppf(0.975, diff.size - 1) * diff.std(ddof=1) / math.sqrt(diff.size)
        print(f"{name:12} {np.mean(r['perfect']):8.4f} {np.mean(r['estimated']):9.4f} "
              f"{diff.mean():+8.4f} +- {half:.4f}  {np.mean(r['robot_pos']):8.4f} "
              f"{np.degrees(np.mean(r['robot_head'])):9.3f} {np.mean(r['target_pos']):8.4f} "
              f"{np.degrees(np.mean(r['target_face'])):10.3f} {np.mean(r['gospa']):8.4f}")


if __name__ == "__main__":
    main()
