"""Environment speed: PettingZoo steps per second for 8 and 100 agents (needs ``frontview[env]``).

One environment step is one planning period ``dT`` for every agent: the
policy's proposal (planning), the agents' goals, the ``dT / dt`` integration
steps, the rewards, observations and infos. Scenes:

* M = 8: ``paper-fig6`` (the paper's hallway, 2 targets, dT / dt = 25), and
  ``crowded`` (8 cameras in a room with a pillar and people coming and going,
  navigation around obstacles and each other, dT / dt = 10);
* M = 100: a generated open arena of side ``2 sqrt(M)`` m with M / 10
  random-walking targets (:func:`frontview.experiments.generate_scenario`),
  dT / dt = 10.

Rows (``kind``):

* ``skipped``: the ``env`` extra (PettingZoo, Gymnasium) is not installed;
* ``steps``: per scene and action, medians over repeats of
  ``env_steps_per_s`` (wall time of ``env.step`` over an episode),
  ``agent_steps_per_s`` (M times that), ``sim_share`` (the share of that
  time spent in :meth:`Simulation.propose`, the planning, and
  :meth:`Simulation.step`, the integration: the rest is the environment's
  own cost), ``env_ms_per_step`` (that rest per step: observations, rewards,
  infos, the proposal's bookkeeping) and, for ``follow``,
  ``bare_sim_steps_per_s``, the periods per second of the bare
  :meth:`Simulation.step` loop on the same scene and seeds (the reference).
  Actions: ``follow`` (every agent :data:`~frontview.env.FOLLOW`: the
  planner's run), ``random`` (sampled goal offsets).
"""

from __future__ import annotations

import dataclasses
import statistics
import time
from typing import Any

from ..experiments.generator import GeneratorConfig, generate_scenario
from ..scenario import Scenario, build_simulation, load_scenario

SIZES = (8, 100)


def scene(name: str, *, periods: int) -> Scenario:
    """A benchmark scene, its duration cut to ``periods`` planning periods."""
    if name.startswith("arena-"):
        m = int(name.split("-")[1])
        side = 2.0 * m ** 0.5
        sc = generate_scenario(GeneratorConfig(
            n_cameras=m, n_targets=max(2, m // 10), arena=(side, side),
            duration=1000.0, goal_motion="extrapolate"), seed=0).scenario
    else:
        sc = load_scenario(name)
    duration = periods * sc.sim.plan_dt
    return dataclasses.replace(sc, sim=dataclasses.replace(sc.sim, duration=duration))


def _env_rate(sc: Scenario, action: str, seed: int) -> tuple[float, float]:
    """Env steps per second over an episode, and the share of that time in the simulation."""
    from ..env import FOLLOW, parallel_env

    env = parallel_env(sc)
    env.reset(seed=seed)
    for i, a in enumerate(env.possible_agents):
        env.action_space(a).seed(i)
    sim = env.team.sim
    inner = [0.0]

    def timed(method: Any) -> Any:
        def call(*args: Any, **kwargs: Any) -> Any:
            tic = time.perf_counter()
            try:
                return method(*args, **kwargs)
            finally:
                inner[0] += time.perf_counter() - tic
        return call

    # the simulation's own work: planning (propose) and the period's integration (step)
    sim.step = timed(sim.step)
    sim.propose = timed(sim.propose)
    steps, elapsed = 0, 0.0
    while env.agents:
        if action == "follow":
            actions: dict[str, Any] = dict.fromkeys(env.agents, FOLLOW)
        else:
            actions = {a: env.action_space(a).sample() for a in env.agents}
        tic = time.perf_counter()
        env.step(actions)
        elapsed += time.perf_counter() - tic
        steps += 1
    return steps / elapsed, inner[0] / elapsed


def _sim_rate(sc: Scenario, seed: int) -> float:
    sim = build_simulation(sc)
    sim.reset(seed)
    steps, elapsed = 0, 0.0
    while not sim.done:
        tic = time.perf_counter()
        sim.step()
        elapsed += time.perf_counter() - tic
        steps += 1
    return steps / elapsed


def _row(name: str, sc: Scenario, action: str, repeats: int) -> dict[str, Any]:
    _env_rate(sc, action, 0)  # warm-up (imports, caches)
    runs = [_env_rate(sc, action, rep) for rep in range(repeats)]
    rate = statistics.median(r for r, _ in runs)
    share = statistics.median(s for _, s in runs)
    bare = statistics.median(_sim_rate(sc, rep) for rep in range(repeats)) \
        if action == "follow" else None
    m = len(sc.robots)
    return {
        "suite": "env", "kind": "steps", "scene": name, "M": m,
        "K": len(sc.targets) if sc.traffic is None else None, "action": action,
        "dT_over_dt": sc.sim.steps_per_plan, "repeats": repeats,
        "env_steps_per_s": rate, "agent_steps_per_s": m * rate,
        "sim_share": share, "env_ms_per_step": 1e3 * (1.0 - share) / rate,
        "bare_sim_steps_per_s": bare,
    }


def run(quick: bool = False) -> list[dict[str, Any]]:
    """All rows (see the module docstring); ``quick``: shorter episodes, fewer repeats.

    Without the ``env`` extra installed, one ``skipped`` row says so.
    """
    try:
        import frontview.env  # noqa: F401
    except ImportError as exc:
        return [{"suite": "env", "kind": "skipped", "reason": str(exc)}]
    repeats = 2 if quick else 5
    periods = 6 if quick else 40
    rows = []
    for name in ("paper-fig6", "crowded", f"arena-{SIZES[1]}"):
        sc = scene(name, periods=periods)
        for action in ("follow", "random"):
            rows.append(_row(name, sc, action, repeats))
    return rows
