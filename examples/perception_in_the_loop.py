"""The paper's scenarios with estimated perception instead of perfect knowledge (issue 6).

Runs ``paper-fig4`` and ``paper-fig6`` over 5 seeds twice: with perfect
perception (the paper's assumption) and with estimated perception, that is
Kalman tracking of the targets from the team's own cameras
(:class:`frontview.perception.TargetEstimator`) and beacon localization of the
robots (dead reckoning plus eq. (6) fixes,
:class:`frontview.perception.RobotLocalizer`) with four beacons at the corners
of the scene, 0.5 m out. It prints, per scenario, the mean evaluation (the
paper's objective) of both and their difference, and the estimation errors.

Run with ``python examples/perception_in_the_loop.py`` (about a minute).
"""

from __future__ import annotations

import copy

import numpy as np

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
SEEDS = (0, 1, 2, 3, 4)
MARGIN = 0.5  # m between the scene's bounding box and the beacons


def _beacons(trace) -> list[list[float]]:
    """Four beacons at the corners of everything the perfect run visited, MARGIN out."""
    pts = np.concatenate([trace.robots[..., :2].reshape(-1, 2),
                          trace.targets[..., :2].reshape(-1, 2)])
    lo, hi = np.nanmin(pts, axis=0) - MARGIN, np.nanmax(pts, axis=0) + MARGIN
    return [[lo[0], lo[1]], [hi[0], lo[1]], [lo[0], hi[1]], [hi[0], hi[1]]]


def run(name: str) -> dict[str, float]:
    """Mean evaluation with perfect and estimated perception, and the errors, over SEEDS."""
    data = parse_yaml(builtin_text(name), file=f"builtin:{name}")
    perfect = parse_scenario(data, file=name)
    rows: dict[str, list[float]] = {k: [] for k in
                                    ("perfect", "estimated", "robot_pos", "robot_head",
                                     "target_pos", "target_face")}
    for seed in SEEDS:
        base = simulate(perfect, seed=seed)
        noisy = copy.deepcopy(data)
        noisy["perception"] = {
            "targets": "kalman",
            "localization": "beacon",
            "beacons": [[float(v) for v in b] for b in _beacons(base)],
        }
        est = simulate(parse_scenario(noisy, file=name), seed=seed)
        rows["perfect"].append(compute_metrics(base).mean_evaluation)
        rows["estimated"].append(compute_metrics(est).mean_evaluation)
        rows["robot_pos"].append(robot_position_rmse(est))
        rows["robot_head"].append(robot_heading_rmse(est))
        rows["target_pos"].append(target_position_rmse(est))
        rows["target_face"].append(target_facing_rmse(est))
    return {k: float(np.mean(v)) for k, v in rows.items()}


def main() -> None:
    print(f"mean over seeds {list(SEEDS)}")
    print(f"{'scenario':12} {'perfect':>8} {'estimated':>9} {'change':>8}  "
          f"{'robot m':>8} {'robot deg':>9} {'target m':>8} {'facing deg':>10}")
    for name in SCENARIOS:
        r = run(name)
        print(f"{name:12} {r['perfect']:8.4f} {r['estimated']:9.4f} "
              f"{r['estimated'] - r['perfect']:+8.4f}  {r['robot_pos']:8.4f} "
              f"{np.degrees(r['robot_head']):9.3f} {r['target_pos']:8.4f} "
              f"{np.degrees(r['target_face']):10.3f}")


if __name__ == "__main__":
    main()
