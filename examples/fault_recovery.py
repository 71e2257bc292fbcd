"""Kill the robot that observes the most targets at a given time; how fast does the team recover?

``python examples/fault_recovery.py paper-fig6 8.0`` runs the scenario twice
(seed 0): without faults, to find the robot observing the most targets at the
given time, then with that robot breaking down at that time. It prints the
recovery record of ``metrics.json`` (``faults``) and both mean evaluations.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

import frontview as fv
from frontview.config import FaultEvent, FaultPlan
from frontview.scenario import load_scenario, simulate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("at", type=float, help="time of the breakdown, s")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    sc = load_scenario(args.scenario)
    base = simulate(sc, seed=args.seed)
    i = max(0, int(np.searchsorted(base.t, args.at)) - 1)
    obs = base.observer[i]
    if not (obs >= 0).any():
        raise SystemExit(f"nobody observes anything at {args.at} s")
    robot = int(np.bincount(obs[obs >= 0]).argmax())
    fault = FaultPlan(events=(FaultEvent(kind="breakdown", robot=robot, at=args.at),))
    trace = simulate(dataclasses.replace(sc, faults=fault), seed=args.seed)
    m = fv.compute_metrics(trace)
    print(f"{args.scenario}: camera {robot + 1} breaks down at {args.at} s while observing "
          f"{[f'O{k + 1}' for k in np.flatnonzero(obs == robot)]}")
    for rec in m.faults or ():
        print(f"  recovered: {rec['recovered']}, after {rec['recovery_s']:.2f} s = "
              f"{rec['recovery_steps']} planning steps")
    print(f"  mean evaluation {m.mean_evaluation:.4f} (without the fault "
          f"{fv.compute_metrics(base).mean_evaluation:.4f})")


if __name__ == "__main__":
    main()
