"""Fault-tolerant Millibot localization under multipath and collisions, measured.

Runs :func:`frontview.perception.experiment.fault_tolerance_trials` (the same
computation a quick test runs with loose bounds) at full size and prints:

1. the headline, pooled over several seeds: 20 % multipath bursts with 4
   beacons (the issue's condition), then with a 2 % collision chance per fix
   added (4 and 5 beacons), then collisions alone. For each: RMS position
   error of the fault-free, naive (faults, plain eq. 6) and fault-tolerant
   estimates, their ratio, and the recall and false-alarm rates of the
   residual tests (false alarms also on fault-free data);
2. sweeps on seed 0: 3 to 6 beacons with both faults, and 10 % to 40 %
   multipath with 4 beacons.

Usage::

    python examples/fault_tolerance_experiment.py [--seeds 4] [--robots 200] [--steps 100]
        [--quick] [--json results.json]
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from frontview._io import write_json
from frontview.perception.experiment import TrialSetup, fault_tolerance_trials
from frontview.perception.faults import DetectionRates, FaultGenerator


def pooled(setup: TrialSetup, seeds: Sequence[int]) -> dict[str, Any]:
    """Run every seed and pool: RMS over all fixes, rates over all cases."""
    reports = [fault_tolerance_trials(setup, seed=s) for s in seeds]
    n = sum(r.n_fixes for r in reports)
    rms = {k: math.sqrt(sum(r.rms[k] ** 2 * r.n_fixes for r in reports) / n)
           for k in reports[0].rms}
    n_ok = [r.n_fixes - r.n_unidentifiable for r in reports]
    rms_ok = {k: math.sqrt(sum(r.rms_identifiable[k] ** 2 * c for r, c in zip(reports, n_ok,
                                                                            strict=True))
                           / max(sum(n_ok), 1))
              for k in reports[0].rms}

    def total(attr: str) -> DetectionRates:
        out = DetectionRates(0, 0, 0, 0)
        for r in reports:
            out = out + getattr(r, attr)
        return out

    ranges, dr = total("range_rates"), total("dead_reckoning_rates")
    clean_r, clean_dr = total("clean_range_rates"), total("clean_dead_reckoning_rates")
    ratios = [r.ratio for r in reports]
    return {
        "n_beacons": setup.n_beacons,
        "multipath_prob": setup.faults.multipath_prob,
        "collision_prob": setup.faults.collision_prob,
        "seeds": list(seeds),
        "n_fixes": n,
        **{f"rms_{k}_m": v for k, v in rms.items()},
        "rms_ratio": rms["tolerant"] / rms["clean"],
        "rms_ratio_worst_seed": max(ratios),
        "rms_ratio_identifiable": rms_ok["tolerant"] / rms_ok["clean"],
        "n_unidentifiable": n - sum(n_ok),
        "n_multipath": ranges.true_positives + ranges.false_negatives,
        "range_recall": ranges.recall,
        "range_false_alarm_rate": ranges.false_alarm_rate,
        "range_false_alarm_rate_clean": clean_r.false_alarm_rate,
        "n_collisions": dr.true_positives + dr.false_negatives,
        "collision_recall": dr.recall,
        "collision_false_alarm_rate": dr.false_alarm_rate,
        "collision_false_alarm_rate_clean": clean_dr.false_alarm_rate,
        "seconds_per_team_fix_tolerant": sum(r.seconds_per_fix["tolerant"] for r in reports)
        / len(reports),
    }


def _fmt(x: Any) -> str:
    if isinstance(x, float):
        return "  n/a " if math.isnan(x) else f"{x:6.4f}"
    return str(x)


def _table(title: str, rows: list[dict[str, Any]]) -> None:
    print(f"\n{title}")
    cols = [
        ("B", "n_beacons"), ("multipath", "multipath_prob"), ("collide", "collision_prob"),
        ("fixes", "n_fixes"), ("rms clean m", "rms_clean_m"), ("rms naive m", "rms_naive_m"),
        ("rms FT m", "rms_tolerant_m"), ("ratio", "rms_ratio"),
        ("ratio ident.", "rms_ratio_identifiable"), ("unident.", "n_unidentifiable"),
        ("range recall", "range_recall"),
        ("range FA", "range_false_alarm_rate"), ("collision recall", "collision_recall"),
        ("collision FA", "collision_false_alarm_rate"),
        ("FA clean r/c", "range_false_alarm_rate_clean"),
    ]
    print(" | ".join(name for name, _ in cols))
    for r in rows:
        cells = [_fmt(r[key]) for _, key in cols]
        cells[-1] = f"{_fmt(r['range_false_alarm_rate_clean'])}/" \
                    f"{_fmt(r['collision_false_alarm_rate_clean'])}"
        print(" | ".join(cells))


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=4, help="seeds pooled in the headline")
    parser.add_argument("--robots", type=int, default=200, help="robots per run")
    parser.add_argument("--steps", type=int, default=100, help="fixes per robot per run")
    parser.add_argument("--quick", action="store_true", help="2 seeds, 60 robots, 40 steps")
    parser.add_argument("--json", help="also write every row to this JSON file")
    args = parser.parse_args(argv)
    seeds = range(2 if args.quick else args.seeds)
    base = TrialSetup(n_robots=60 if args.quick else args.robots,
                      n_steps=40 if args.quick else args.steps)

    multipath = FaultGenerator(multipath_prob=0.2)
    both = FaultGenerator(multipath_prob=0.2, collision_prob=0.02)
    headline = [
        pooled(replace(base, faults=multipath), seeds),
        pooled(replace(base, faults=both), seeds),
        pooled(replace(base, faults=both, n_beacons=5), seeds),
        pooled(replace(base, faults=FaultGenerator(collision_prob=0.02)), seeds),
    ]
    _table(f"headline, {len(seeds)} seeds pooled: multipath; both faults (4, 5 beacons); "
           f"collisions", headline)
    sweep_b = [pooled(replace(base, faults=both, n_beacons=b), seeds[:1]) for b in (3, 4, 5, 6)]
    _table("beacons, both faults (seed 0)", sweep_b)
    sweep_p = [pooled(replace(base, faults=FaultGenerator(multipath_prob=p)), seeds[:1])
               for p in (0.1, 0.2, 0.3, 0.4)]
    _table("multipath rate, 4 beacons (seed 0)", sweep_p)
    print(f"\nfault-tolerant fix of the whole team ({base.n_robots} robots): "
          f"{1e3 * headline[1]['seconds_per_team_fix_tolerant']:.1f} ms per fix")
    if args.json:
        write_json(args.json, {"headline": headline, "beacons": sweep_b,
                               "multipath_rate": sweep_p})
    return 0


if __name__ == "__main__":
    sys.exit(main())
