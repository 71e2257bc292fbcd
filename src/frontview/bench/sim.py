"""Simulator speed and memory: robot-steps per second, and bytes per recorded step.

A robot-step is one robot advanced by one integration step ``dt``. Each case
runs M robots scattered over an open square (no obstacles) of side ``2 sqrt(M)``
m with K = max(2, M // 20) random-walking targets, planned by the real
:class:`~frontview.scheduling.Planner` every dT = 1 s and integrated at
dt = 0.01 s (100 steps per plan), the tracking controller, goals extrapolated
between plans.

Rows (``kind``):

* ``throughput``: per M in {10, 100, 1000}, medians over repeated runs of
  ``inner_robot_steps_per_s`` (M x steps / time in the integration loop:
  controller, dynamics, pan, battery, goal motion, recording; planning
  excluded), ``robot_steps_per_s`` (M x steps / wall time of the whole run,
  planning and target sampling included; the 10^6 target of issue 7 at
  M = 1000), ``cpu_robot_steps_per_s`` (the same over this process's CPU time,
  the rate on one free core), and the mean planning step;
* ``growth``: the fitted exponent of the integration time per step in M;
* ``memory``: peak traced memory (``tracemalloc``) of runs for two durations,
  M = 200 and 1000 (K = M / 20) recording every step, and M = 1000 recording
  every 10th (``record_every``): the growth per recorded sample, per
  robot-or-target, and per integration step;
* ``memory_growth``: the exponent of the bytes per sample in M. With K = M / 20,
  M x K grows like M^2: an exponent near 1 shows memory per step of O(M + K),
  the target of issue 7 (met below 1.5).
"""

from __future__ import annotations

import statistics
import time
import tracemalloc
from typing import Any

import numpy as np

from ..config import SimConfig
from ..controllers import TrackingController
from ..evaluation import ViewSpec
from ..scheduling import Planner
from ..sim import Simulation
from ..targets import RandomWalk
from ._timing import growth_exponent

SIZES = (10, 100, 1000)
MEMORY_SIZES = (200, 1000)
TARGET_ROBOT_STEPS_PER_S = 1e6
"""Issue 7: at least 10^6 robot-steps per second for M = 1000 without obstacles."""


def build(m: int, *, duration: float, seed: int = 0, record_every: int = 1) -> Simulation:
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
    return Simulation(
        spec=spec, policy=Planner(spec), controller=TrackingController(), robots=robots,
        targets=targets,
        config=SimConfig(duration=duration, dt=0.01, plan_dt=1.0, goal_motion="extrapolate",
                         record_every=record_every),
    )


def _throughput(m: int, duration: float, repeats: int) -> dict[str, Any]:
    inner, total, cpu, plan = [], [], [], []
    build(m, duration=0.5).run(seed=0)  # warm-up (imports, caches)
    steps = 0
    for rep in range(repeats):
        sim = build(m, duration=duration, seed=rep)
        start, start_cpu = time.perf_counter(), time.process_time()
        sim.run(seed=rep)
        cpu_s, wall = time.process_time() - start_cpu, time.perf_counter() - start
        steps = int(sim.timing["steps"])
        inner.append(m * steps / sim.timing["step_s"])
        total.append(m * steps / wall)
        cpu.append(m * steps / cpu_s)
        plan.append(sim.timing["plan_s"] / sim.timing["plans"])
    target = m == 1000
    rate = statistics.median(total)
    return {
        "suite": "sim", "kind": "throughput", "M": m, "K": max(2, m // 20), "steps": steps,
        "repeats": repeats, "inner_robot_steps_per_s": statistics.median(inner),
        "robot_steps_per_s": rate, "cpu_robot_steps_per_s": statistics.median(cpu),
        "plan_ms": 1e3 * statistics.median(plan),
        "target_robot_steps_per_s": TARGET_ROBOT_STEPS_PER_S if target else None,
        "meets_target": bool(rate >= TARGET_ROBOT_STEPS_PER_S) if target else None,
    }


def _peak_bytes(m: int, duration: float, record_every: int) -> int:
    sim = build(m, duration=duration, record_every=record_every)
    tracemalloc.start()
    try:
        sim.run(seed=0)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def _memory(m: int, durations: tuple[float, float], record_every: int) -> dict[str, Any]:
    k = max(2, m // 20)
    short, long = (_peak_bytes(m, d, record_every) for d in durations)
    steps = round((durations[1] - durations[0]) / 0.01)
    samples = steps / record_every
    per_sample = (long - short) / samples
    return {
        "suite": "sim", "kind": "memory", "M": m, "K": k, "record_every": record_every,
        "durations_s": f"{durations[0]:g}, {durations[1]:g}",
        "peak_mb": long / 1e6, "bytes_per_sample": per_sample,
        "bytes_per_sample_per_robot_or_target": per_sample / (m + k),
        "bytes_per_step": (long - short) / steps,
        "m_times_k_bytes": 8.0 * m * k,
    }


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All rows (see the module docstring); ``quick``: shorter runs, fewer repeats."""
    repeats = 2 if quick else 5
    duration = 1.0 if quick else 5.0
    rows = [_throughput(m, duration, repeats) for m in SIZES]
    per_step = [1.0 / (r["inner_robot_steps_per_s"] / r["M"]) for r in rows]
    rows.append({"suite": "sim", "kind": "growth", "in": "M",
                 "sizes": f"{SIZES[0]}-{SIZES[-1]}", "fixed": "K=M/20",
                 "exponent": growth_exponent(SIZES, per_step)})
    durations = (0.5, 1.0) if quick else (5.0, 10.0)
    memory = [_memory(m, durations, 1) for m in MEMORY_SIZES]
    exponent = growth_exponent(MEMORY_SIZES, [r["bytes_per_sample"] for r in memory])
    rows += memory
    rows.append(_memory(MEMORY_SIZES[-1], durations, 10))
    rows.append({"suite": "sim", "kind": "memory_growth", "in": "M",
                 "sizes": f"{MEMORY_SIZES[0]}-{MEMORY_SIZES[-1]}", "fixed": "K=M/20",
                 "exponent": exponent, "m_times_k_exponent": 2.0,
                 "meets_target": bool(exponent < 1.5)})
    return rows
