"""Benchmark of perception: the eq. (6) fix, fault isolation, the localizer, target tracking.

Run ``python benchmarks/bench_localization.py [--quick]``. Prints medians over
repeats; :func:`run` returns the same rows as dicts (for ``frontview bench``).

* ``eq6_fix``: :func:`~frontview.perception.maximum_likelihood_position` for M
  robots and 4 beacons in one vectorised call, against a naive reference: one
  ``scipy.optimize.least_squares`` (Levenberg-Marquardt) per robot from the
  dead-reckoning guess, in a Python loop, measured in the same run; and the
  largest position difference between the two.
* ``fault_tolerant_fix``: :func:`~frontview.perception.fault_tolerant_position`
  at 20 % multipath for M robots and B beacons (all hypotheses in one call).
* ``localizer_update``: one :meth:`RobotLocalizer.update` that includes a fix.
* ``target_estimate``: one :meth:`TargetEstimator.estimate` for K targets seen by
  M = K / 2 robots (detection, association, fusion, update).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from frontview.perception import (
    FaultGenerator,
    RobotLocalizer,
    TargetEstimator,
    TargetSensor,
    fault_tolerant_position,
    maximum_likelihood_position,
)
from frontview.perception.experiment import beacon_ring

ROOM = 4.0
SIGMA_B = 0.0046  # the default RangingModel's sigma of a 5-ping mean
SIGMA_DR = 0.01


def _median_s(fn: Callable[[], Any], repeats: int) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _scene(m: int, b: int, seed: int = 0, multipath: float = 0.0) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    beacons = beacon_ring(b, ROOM)
    true = rng.uniform(0.5, ROOM - 0.5, (m, 2))
    guess = true + rng.normal(0.0, SIGMA_DR, (m, 2))
    dist = np.hypot(true[:, None, 0] - beacons[:, 0], true[:, None, 1] - beacons[:, 1])
    excess = FaultGenerator(multipath_prob=multipath).multipath((m, b), rng)
    ranges = dist + rng.normal(0.0, SIGMA_B, (m, b)) + excess
    return beacons, true, guess, ranges


def _reference(beacons: np.ndarray, guess: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Eq. (6) robot by robot with scipy's least_squares: the naive baseline."""
    out = np.empty_like(guess)
    for i in range(len(guess)):  # the naive reference loops over robots on purpose
        def residuals(p: np.ndarray, i: int = i) -> np.ndarray:
            r = np.hypot(p[0] - beacons[:, 0], p[1] - beacons[:, 1]) - ranges[i]
            return np.concatenate([(p - guess[i]) / SIGMA_DR, r / SIGMA_B])
        out[i] = least_squares(residuals, guess[i], method="lm", xtol=1e-12, ftol=1e-12).x
    return out


def _eq6(m: int, repeats: int) -> dict[str, Any]:
    beacons, _, guess, ranges = _scene(m, 4)
    def ours() -> Any:
        return maximum_likelihood_position(guess, [SIGMA_DR, SIGMA_DR], beacons, ranges, SIGMA_B)
    def paper_start() -> Any:
        return maximum_likelihood_position(guess, [SIGMA_DR, SIGMA_DR], beacons, ranges, SIGMA_B,
                                           start="dead-reckoning")
    t_ours, t_dr = _median_s(ours, repeats), _median_s(paper_start, repeats)
    t_ref = _median_s(lambda: _reference(beacons, guess, ranges), max(1, repeats // 3))
    diff = float(np.max(np.hypot(*(ours().position - _reference(beacons, guess, ranges)).T)))
    return {
        "name": "eq6_fix", "M": m, "B": 4, "median_ms": 1e3 * t_ours,
        "dead_reckoning_start_ms": 1e3 * t_dr, "reference_ms": 1e3 * t_ref,
        "speedup": t_ref / t_ours, "max_difference_m": diff, "repeats": repeats,
    }


def _fault_tolerant(m: int, b: int, repeats: int) -> dict[str, Any]:
    beacons, _, guess, ranges = _scene(m, b, multipath=0.2)
    t = _median_s(lambda: fault_tolerant_position(guess, [SIGMA_DR, SIGMA_DR], beacons, ranges,
                                                  SIGMA_B), repeats)
    fix = fault_tolerant_position(guess, [SIGMA_DR, SIGMA_DR], beacons, ranges, SIGMA_B)
    return {"name": "fault_tolerant_fix", "M": m, "B": b, "median_ms": 1e3 * t,
            "hypotheses_per_robot": fix.n_hypotheses / m, "repeats": repeats}


def _localizer(m: int, repeats: int) -> dict[str, Any]:
    beacons = beacon_ring(4, ROOM)
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0.5, ROOM - 0.5, (m, 2)), rng.uniform(-3, 3, m)])
    loc = RobotLocalizer(beacons)
    clock = [0.0]
    def step() -> None:
        clock[0] += loc.fix_interval  # every call is a fix
        poses[:, :2] += 0.01
        loc.update(clock[0], poses, rng)
    return {"name": "localizer_update", "M": m, "B": 4,
            "median_ms": 1e3 * _median_s(step, repeats), "repeats": repeats}


def _targets(k: int, repeats: int) -> dict[str, Any]:
    rng = np.random.default_rng(0)
    side = float(np.sqrt(k)) * 2.0
    robots = np.column_stack([rng.uniform(0, side, (k // 2, 2)), rng.uniform(-3, 3, k // 2)])
    targets = np.column_stack([rng.uniform(0, side, (k, 2)), rng.uniform(-3, 3, k)])
    est = TargetEstimator(TargetSensor(max_range=3.0), observers=robots)
    clock = [0.0]
    def step() -> None:
        clock[0] += 0.5
        targets[:, 0] += 0.05
        est.estimate(clock[0], targets, rng)
    row = {"name": "target_estimate", "K": k, "M": k // 2,
           "median_ms": 1e3 * _median_s(step, repeats), "repeats": repeats}
    row["detections"] = len(est.last.detections) if est.last is not None else 0
    return row


def _rows(quick: bool = False) -> list[dict[str, Any]]:
    """All benchmark rows (fewer sizes and repeats with ``quick``)."""
    repeats = 3 if quick else 9
    rows = [_eq6(m, repeats) for m in ((10, 100) if quick else (10, 100, 1000))]
    for b in (4, 6):
        for m in ((10, 100) if quick else (10, 100, 1000)):
            rows.append(_fault_tolerant(m, b, repeats))
    rows += [_localizer(m, repeats) for m in ((10, 100) if quick else (10, 100, 1000))]
    rows += [_targets(k, repeats) for k in ((10, 100) if quick else (10, 100, 500))]
    return rows


def run(quick: bool = False) -> list[dict]:
    """The ``localization`` suite of ``frontview bench``: every row names its suite and kind."""
    rows = _rows(quick=quick)
    for row in rows:
        row["suite"] = "localization"
        row.setdefault("kind", str(row.get("name", "case")))
    return rows
