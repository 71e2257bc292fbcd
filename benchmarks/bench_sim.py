"""Simulator speed: robot-steps per second for teams of M = 10, 100 and 1000 robots.

A robot-step is one robot advanced by one integration step ``dt``. Each case
runs a team of M robots scattered over a square hallway with K = max(2, M // 20)
random-walking targets, planned by the real planner every dT = 1 s and
integrated at dt = 0.01 s (100 steps per plan), and reports medians over
repeats of:

* ``inner_robot_steps_per_s``: M * steps / time in the integration loop
  (controller, dynamics, pan, battery, goal motion and recording; planning
  excluded), the number the performance work targets (10^6 at M = 1000);
* ``total_robot_steps_per_s``: M * steps / wall time of the whole run,
  planning and target sampling included;
* ``plan_s``: mean time of one planning step.

Run: ``python benchmarks/bench_sim.py`` (``--quick`` for a short run).
``run(quick)`` returns the rows, for ``frontview bench``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from frontview import ViewSpec
from frontview.controllers import TrackingController
from frontview.scheduling import Planner
from frontview.sim import SimConfig, Simulator
from frontview.targets import RandomWalk

SIZES = (10, 100, 1000)


def build(m: int, *, duration: float, seed: int = 0) -> Simulator:
    """A simulator of ``m`` robots and ``max(2, m // 20)`` random-walk targets."""
    rng = np.random.default_rng(seed)
    k = max(2, m // 20)
    side = 2.0 * np.sqrt(m)  # keeps the density of robots constant
    robots = np.column_stack([rng.uniform(0, side, (m, 2)), rng.uniform(-np.pi, np.pi, m)])
    targets = [
        RandomWalk(start=tuple(rng.uniform(0.2 * side, 0.8 * side, 2)), speed=0.08,
                   heading=float(rng.uniform(-np.pi, np.pi)), turn_std=0.5,
                   bounds=((0.0, 0.0), (side, side)))
        for _ in range(k)
    ]
    spec = ViewSpec(0.6, 0.12)
    return Simulator(
        spec=spec, planner=Planner(spec), controller=TrackingController(), robots=robots,
        targets=targets,
        config=SimConfig(duration=duration, dt=0.01, plan_dt=1.0, goal_motion="extrapolate"),
    )


def run(quick: bool = False) -> list[dict]:
    """One row per team size: robot-steps per second (medians over repeats)."""
    repeats = 2 if quick else 5
    duration = 2.0 if quick else 5.0
    rows = []
    for m in SIZES:
        inner, total, plan = [], [], []
        for rep in range(repeats):
            sim = build(m, duration=duration, seed=rep)
            start = time.perf_counter()
            sim.run(seed=rep)
            wall = time.perf_counter() - start
            steps = sim.timing["steps"]
            inner.append(m * steps / sim.timing["step_s"])
            total.append(m * steps / wall)
            plan.append(sim.timing["plan_s"] / sim.timing["plans"])
        rows.append({
            "suite": "sim",
            "case": f"M={m} robots, K={max(2, m // 20)} targets, dt=0.01 s, dT=1 s",
            "robots": m,
            "steps": int(steps),
            "repeats": repeats,
            "inner_robot_steps_per_s": statistics.median(inner),
            "total_robot_steps_per_s": statistics.median(total),
            "plan_s": statistics.median(plan),
        })
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer, shorter repeats")
    parser.add_argument("--json", action="store_true", help="print rows as JSON")
    args = parser.parse_args()
    rows = run(quick=args.quick)
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"{'M':>6} {'inner robot-steps/s':>20} {'total robot-steps/s':>20} {'plan step':>10}")
    for row in rows:
        print(f"{row['robots']:>6} {row['inner_robot_steps_per_s']:>20.3g} "
              f"{row['total_robot_steps_per_s']:>20.3g} {row['plan_s'] * 1e3:>8.1f} ms")


if __name__ == "__main__":
    main()
