"""The whole loop a user runs: worlds, estimated perception and dense crowds (issue 19).

Rows (``kind``):

* ``scenario``: the built-in ``crowded``, ``office`` and ``atrium`` for a short
  duration, with perfect and with estimated perception (``perception:
  estimated``: camera scans, the ``gnn`` tracker, beacon localization), run by
  the scenario's policy and, in the same run, by the simple ``nearest``
  policy (``reference_*``). Each gives the median over repeats of the time per
  phase of the whole run (``sense_s``: the pose and target sensors;
  ``estimate_s``: localizer and tracker; ``plan_s``: the policy, as
  :attr:`Simulation.timing` counts it; ``navigate_s``: driving the bodies, the
  world's navigator included; ``record_s``: scoring and recording;
  ``other_s``: the rest of the integration step), the planning step
  (``median_ms``: the plan time over the number of plans), robot-steps per
  second and the real-time factor (simulated over wall time);
* ``world_crowd``: a generated 40 m x 40 m world with 20 boxes, K = 100
  targets and M = 200 robots (d_opt 2, sigma 0.4), the same phases and, as
  ``robot_steps_per_s``, the robot-steps of the navigated simulation per
  second of wall time (planning included; ``inner_robot_steps_per_s``
  without it, which the target of 2e5 is for: the planning step has its
  own target);
* ``animation``: the ``atrium`` GIF (``frontview run atrium --animate gif``'s
  frames) as shipped (static parts drawn once, frames blitted over them and
  encoded with one palette) against the same scene written the usual
  matplotlib way (``FuncAnimation(blit=False)`` and ``PillowWriter``: every
  frame redrawn, as the renderer the issue timed did), in the same run;
* ``dense_crowd``: one planning step of :class:`frontview.scheduling.Planner`
  for K = 500 targets in 90 m x 90 m (1 per 16 m^2, random headings) and
  M = 1000 robots, d_opt 2, sigma 0.4, against the ``nearest`` policy in the
  same run.

The phases are measured by wrapping the simulation's parts on the instance
(nothing in :mod:`frontview.sim` changes); targets of issue 19 are on the rows
they concern (``target_ms``, ``target_inner_robot_steps_per_s``, ``meets_target``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import statistics
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from ..evaluation import ViewSpec
from ..policies.context import PolicyContext
from ..policies.registry import make_policy
from ..scheduling import Planner
from ._timing import interleaved_medians

SCENARIOS = ("crowded", "office", "atrium")
PHASES = ("sense", "estimate", "plan", "navigate", "record", "other")
DENSE: dict[str, Any] = {"K": 500, "M": 1000, "side": 90.0}
WORLD_CROWD: dict[str, Any] = {"K": 100, "M": 200, "obstacles": 20, "arena": 40.0}
SPEC = ViewSpec(2.0, 0.4)
TARGET_CROWDED_MS = 10.0
TARGET_WORLD_CROWD_MS = 25.0
TARGET_DENSE_MS = 25.0
TARGET_WORLD_ROBOT_STEPS_PER_S = 2e5
TARGET_ANIMATION_SPEEDUP = 10.0
"""Issue 19: crowded planning step <= 10 ms, world crowd <= 25 ms, dense crowd
<= 25 ms, the navigated world simulation at M = 200 >= 2e5 robot-steps/s, the
atrium GIF >= 10x faster than the usual matplotlib rendering."""


def _wrap(obj: Any, name: str, acc: dict[str, float], key: str) -> None:
    """Replace ``obj.name`` on the instance by a call that adds its wall time to ``acc[key]``."""
    original = getattr(obj, name)

    def timed(*args: Any, **kwargs: Any) -> Any:
        tic = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            acc[key] += time.perf_counter() - tic

    object.__setattr__(obj, name, timed)  # also on frozen dataclasses (the sensors)


@contextlib.contextmanager
def _timed_scoring(acc: dict[str, float]) -> Iterator[None]:
    """Count the simulation's ``score_sample`` as recording (the module name, restored)."""
    from ..sim import simulation as module

    original = module.score_sample

    def timed(*args: Any, **kwargs: Any) -> Any:
        tic = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            acc["record"] += time.perf_counter() - tic

    module.score_sample = timed
    try:
        yield
    finally:
        module.score_sample = original


def timed_run(sim: Any, seed: Any) -> dict[str, float]:
    """Run ``sim`` to the end (``reset``, ``step``); wall seconds per phase, and totals."""
    acc = dict.fromkeys(("sense", "estimate", "navigate", "record"), 0.0)
    sim.reset(seed=seed)
    for sensor in (sim.pose_sensor, getattr(sim.tracking, "sensor", None)):
        if sensor is not None:
            _wrap(sensor, "measure", acc, "sense")
    if sim.pose_sensor is not None:
        _wrap(sim.localizer, "localize", acc, "estimate")
    if sim.tracking is not None:
        _wrap(sim.tracking.tracker, "update", acc, "estimate")
    if sim._driver is not None:
        _wrap(sim._driver, "step", acc, "navigate")
    else:
        _wrap(sim.team, "to_goals", acc, "navigate")
        _wrap(sim.team, "step", acc, "navigate")
    _wrap(sim.recorder, "append", acc, "record")
    start = time.perf_counter()
    with _timed_scoring(acc):
        while not sim.done:
            sim.step()
    wall = time.perf_counter() - start
    sim.trace()  # fills sim.timing
    timing = sim.timing
    out = {f"{key}_s": value for key, value in acc.items()}
    out["plan_s"] = timing["plan_s"]
    out["other_s"] = max(0.0, timing["step_s"] - acc["navigate"] - acc["record"])
    out.update(wall_s=wall, steps=timing["steps"], plans=timing["plans"],
               step_s=timing["step_s"], duration=sim.config.duration, robots=timing["robots"])
    return out


def _medians(runs: list[dict[str, float]]) -> dict[str, float]:
    return {key: float(statistics.median(r[key] for r in runs)) for key in runs[0]}


def _summary(t: dict[str, float]) -> dict[str, Any]:
    robot_steps = t["robots"] * t["steps"]
    return {
        **{f"{p}_s": t[f"{p}_s"] for p in PHASES},
        "median_ms": 1e3 * t["plan_s"] / max(t["plans"], 1.0),
        "wall_s": t["wall_s"],
        "real_time_factor": t["duration"] / t["wall_s"],
        "robot_steps_per_s": robot_steps / t["wall_s"],
        "inner_robot_steps_per_s": robot_steps / max(t["step_s"], 1e-12),
    }


def _compare(build: Callable[[Any], Any], seed: Any, repeats: int) -> tuple[dict, dict]:
    """Median phases of the policy's runs and of the ``nearest`` reference, interleaved."""
    from ..scenario.build import policy_context

    ours: list[dict[str, float]] = []
    ref: list[dict[str, float]] = []
    for _ in range(repeats):
        scn = build(None)
        ours.append(timed_run(scn[0], seed))
        nearest = make_policy("nearest", policy_context(scn[1]))
        ref.append(timed_run(build(nearest)[0], seed))
    return _summary(_medians(ours)), _summary(_medians(ref))


def _scenario_builder(scenario: Any) -> Callable[[Any], Any]:
    from ..scenario import build_simulation

    def build(policy: Any) -> tuple[Any, Any]:
        return build_simulation(scenario, policy=policy), scenario

    return build


def _shortened(scenario: Any, duration: float, perception: str) -> Any:
    from ..scenario._perception import parse_perception
    from ..scenario._reader import Context

    sim = dataclasses.replace(scenario.sim, duration=duration)
    est = None
    if perception == "estimated":
        est = parse_perception(
            "estimated", Context(file=f"{scenario.name} (pipeline bench)"),
            robots=scenario.robots, targets=scenario.targets, world=scenario.world,
            view=scenario.view, sim=sim)
    return dataclasses.replace(scenario, sim=sim, perception=est)


def scenario_rows(name: str, *, duration: float, repeats: int) -> list[dict[str, Any]]:
    """Rows for one built-in scenario, perfect and estimated perception."""
    from ..scenario import load_scenario

    base = load_scenario(name)
    rows = []
    for perception in ("perfect", "estimated"):
        scenario = _shortened(base, duration, perception)
        ours, ref = _compare(_scenario_builder(scenario), scenario.seed, repeats)
        target = name == "crowded" and perception == "perfect"
        rows.append({
            "suite": "pipeline", "kind": "scenario", "scenario": name,
            "perception": perception, "M": len(scenario.robots), "sim_s": duration,
            "repeats": repeats, **ours,
            "reference_policy": "nearest", "reference_plan_ms": ref["median_ms"],
            "reference_wall_s": ref["wall_s"],
            "reference_real_time_factor": ref["real_time_factor"],
            "target_ms": TARGET_CROWDED_MS if target else None,
            "meets_target": bool(ours["median_ms"] <= TARGET_CROWDED_MS) if target else None,
        })
    return rows


def world_crowd(*, seed: int = 0, duration: float = 2.0) -> Any:
    """The generated world crowd (K = 100, M = 200, 20 boxes) as a :class:`Scenario`."""
    from ..experiments.generator import GeneratorConfig, generate_scenario

    side = WORLD_CROWD["arena"]
    cfg = GeneratorConfig(
        n_cameras=WORLD_CROWD["M"], n_targets=WORLD_CROWD["K"],
        n_obstacles=WORLD_CROWD["obstacles"], arena=(side, side), obstacle_size=(1.0, 3.0),
        d_opt=SPEC.d_opt, sigma=SPEC.sigma, robot_speed=0.5, target_speed=(0.2, 0.5),
        duration=duration, world=True, policy="paper",
    )
    return generate_scenario(cfg, seed=seed).scenario


def world_crowd_rows(*, duration: float, repeats: int) -> list[dict[str, Any]]:
    """The world crowd: the whole run by phase, and the planning step alone."""
    from ..scenario import build_simulation
    from ..scenario.build import build_policy, policy_context

    scenario = world_crowd(duration=duration)
    ours, ref = _compare(_scenario_builder(scenario), scenario.seed, repeats)
    # the planning step alone, on the start poses (world-aware planner against nearest)
    sim = build_simulation(scenario)
    robots = sim.poses
    targets = _start_targets(sim)
    planner = build_policy(scenario)
    nearest = make_policy("nearest", policy_context(scenario))
    step, reference = interleaved_medians(
        [lambda: planner.plan(robots, targets), lambda: nearest.plan(robots, targets)],
        max(3, repeats))
    # the simulation's own rate: planning has its target on the next row (a plan step of
    # 25 ms every plan_dt alone costs more than 1e-5 s per robot-step at M = 200)
    rate = ours["inner_robot_steps_per_s"]
    return [{
        "suite": "pipeline", "kind": "world_crowd", "K": WORLD_CROWD["K"],
        "M": WORLD_CROWD["M"], "obstacles": WORLD_CROWD["obstacles"], "sim_s": duration,
        "repeats": repeats, **ours,
        "reference_policy": "nearest", "reference_plan_ms": ref["median_ms"],
        "reference_real_time_factor": ref["real_time_factor"],
        "target_inner_robot_steps_per_s": TARGET_WORLD_ROBOT_STEPS_PER_S,
        "meets_target": bool(rate >= TARGET_WORLD_ROBOT_STEPS_PER_S),
    }, {
        "suite": "pipeline", "kind": "world_crowd_plan", "K": WORLD_CROWD["K"],
        "M": WORLD_CROWD["M"], "obstacles": WORLD_CROWD["obstacles"],
        "median_ms": 1e3 * step.wall, "cpu_ms": 1e3 * step.cpu,
        "reference_policy": "nearest", "reference_ms": 1e3 * reference.wall,
        "repeats": max(3, repeats), "target_ms": TARGET_WORLD_CROWD_MS,
        "meets_target": bool(1e3 * step.wall <= TARGET_WORLD_CROWD_MS),
    }]


def _start_targets(sim: Any) -> np.ndarray:
    """The targets' poses at t = 0 of a reset simulation, (K, 3)."""
    sim.reset(seed=0)
    return np.asarray(sim._paths[0][sim._present_at[0]], dtype=np.float64)


def dense_scene(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Robots (1000, 2) and targets (500, 3): 1 target per 16 m^2, random headings."""
    rng = np.random.default_rng(seed)
    side = DENSE["side"]
    targets = np.column_stack([rng.uniform(0, side, (DENSE["K"], 2)),
                               rng.uniform(-np.pi, np.pi, DENSE["K"])])
    return rng.uniform(0, side, (DENSE["M"], 2)), targets


def dense_rows(*, repeats: int) -> list[dict[str, Any]]:
    """One planning step of the dense open-plane crowd, against ``nearest``."""
    robots, targets = dense_scene()
    planner = Planner(SPEC)
    nearest = make_policy("nearest", PolicyContext(spec=SPEC))
    step, reference = interleaved_medians(
        [lambda: planner.plan(robots, targets), lambda: nearest.plan(robots, targets)], repeats)
    plan = planner.plan(robots, targets)
    return [{
        "suite": "pipeline", "kind": "dense_crowd", "K": DENSE["K"], "M": DENSE["M"],
        "area_per_target_m2": DENSE["side"] ** 2 / DENSE["K"], "d_opt": SPEC.d_opt,
        "sigma": SPEC.sigma, "median_ms": 1e3 * step.wall, "cpu_ms": 1e3 * step.cpu,
        "groups": len(plan.groups), "reference_policy": "nearest",
        "reference_ms": 1e3 * reference.wall, "repeats": repeats,
        "target_ms": TARGET_DENSE_MS,
        "meets_target": bool(1e3 * step.wall <= TARGET_DENSE_MS),
    }]


def animation_rows(*, max_frames: int, repeats: int) -> list[dict[str, Any]]:
    """The atrium GIF, blitted as shipped and redrawn per frame, interleaved."""
    import tempfile
    from pathlib import Path

    from ..plotting import animation
    from ..scenario import load_scenario, simulate

    trace = simulate(load_scenario("atrium"), seed=0)
    frames = animation.frame_indices(trace, max_frames=max_frames)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)

        def shipped() -> None:
            animation.animate(trace, out / "shipped.gif", max_frames=max_frames)

        def redrawn() -> None:  # matplotlib's own way: every frame redrawn, PillowWriter
            from matplotlib.animation import FuncAnimation, PillowWriter

            scene = animation._Scene(trace, size=None, dpi=100, frames=frames)
            for artist in scene.artists:
                artist.set_animated(False)
            anim = FuncAnimation(scene.fig, scene.update, frames=[int(n) for n in frames],
                                 blit=False, cache_frame_data=False)
            anim.save(str(out / "redrawn.gif"), writer=PillowWriter(fps=15))
            scene.fig.clear()

        fast, slow = interleaved_medians([shipped, redrawn], repeats, warmup=False)
    speedup = slow.wall / fast.wall
    return [{
        "suite": "pipeline", "kind": "animation", "scenario": "atrium", "format": "gif",
        "frames": len(frames), "median_s": fast.wall, "cpu_s": fast.cpu,
        "reference": "FuncAnimation(blit=False) + PillowWriter", "reference_s": slow.wall,
        "ratio": speedup,
        "repeats": repeats, "target_ratio": TARGET_ANIMATION_SPEEDUP,
        "meets_target": bool(speedup >= TARGET_ANIMATION_SPEEDUP),
    }]


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All rows (see the module docstring); ``quick``: shorter runs, fewer repeats."""
    repeats = 1 if quick else 3
    duration = 1.0 if quick else 5.0
    rows: list[dict[str, Any]] = []
    for name in SCENARIOS:
        rows += scenario_rows(name, duration=duration, repeats=repeats)
    rows += world_crowd_rows(duration=0.5 if quick else 3.0, repeats=repeats)
    rows += dense_rows(repeats=3 if quick else 9)
    rows += animation_rows(max_frames=20 if quick else 200, repeats=1 if quick else 3)
    return rows
