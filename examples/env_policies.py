"""Three controllers through the camera-team environment, with 95% confidence intervals.

Runs each controller of :mod:`frontview.env.baselines` through
:func:`frontview.env.parallel_env` on two scenes, for several seeds:

* ``random``: every agent samples its action space (a goal offset in its own
  frame, up to its reach in one planning period);
* ``planner``: every agent follows the paper planner's proposal (the
  ``FOLLOW`` action: the run is the one ``frontview run`` makes);
* ``nearest``: every agent drives to the optimal viewpoint (``d_opt`` in front)
  of the nearest target it observes, from its own observation only.

The scenes are ``paper-fig6`` (the paper's hallway: only the random controller
varies with the seed) and a generated open arena of 6 cameras and 3
random-walking targets, a new arena per seed. Who observes which target is
always the planner's assignment; the controllers choose where the robots go.

For each (scene, controller) it prints the episode return (the sum over
periods of the agents' rewards, averaged over the agents; a reward is the
camera's own evaluation over the period) and the mean evaluation (the
paper's objective) as mean [95% CI] over the seeds (Student t).

Run with ``python examples/env_policies.py`` (about a minute; ``--seeds N``
for more or fewer). Needs ``pip install 'frontview[env]'``; no deep-learning
library.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from frontview.env import parallel_env
from frontview.env.baselines import nearest_target_actions, proposal_actions, random_actions
from frontview.experiments.generator import GeneratorConfig, generate_scenario
from frontview.experiments.stats import mean_ci
from frontview.scenario import Scenario, load_scenario

CONTROLLERS: dict[str, Callable[[Any, dict[str, Any]], dict[str, Any]]] = {
    "random": random_actions,
    "planner": proposal_actions,
    "nearest": nearest_target_actions,
}

ARENA = GeneratorConfig(n_cameras=6, n_targets=3, arena=(4.0, 4.0), duration=30.0,
                        goal_motion="extrapolate")


def scenes(seed: int) -> dict[str, Scenario]:
    """The scenes of one seed."""
    return {"paper-fig6": load_scenario("paper-fig6"),
            "arena-6x3": generate_scenario(ARENA, seed=seed).scenario}


def episode(scenario: Scenario, controller: Callable[..., dict[str, Any]],
            seed: int, max_steps: int | None = None) -> tuple[float, float]:
    """One episode: (return per agent, mean evaluation)."""
    env = parallel_env(scenario, max_steps=max_steps)
    obs, _ = env.reset(seed=seed)
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(seed * 1000 + i)
    total = 0.0
    while env.agents:
        obs, rewards, _, _, _ = env.step(controller(env, obs))
        total += sum(rewards.values())
    return total / len(env.possible_agents), env.metrics().mean_evaluation


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="seeds per cell (default 10)")
    parser.add_argument("--max-steps", type=int, default=None,
                        help="cut every episode to this many periods (default: whole episodes)")
    args = parser.parse_args(argv)
    seeds = range(args.seeds)
    results: dict[tuple[str, str], list[tuple[float, float]]] = {}
    for seed in seeds:
        for scene, scenario in scenes(seed).items():
            for name, controller in CONTROLLERS.items():
                results.setdefault((scene, name), []).append(
                    episode(scenario, controller, seed, args.max_steps))
    print(f"{'scene':<12} {'controller':<10} {'return per agent':<26} mean evaluation"
          f"   ({args.seeds} seeds, mean [95% CI])")
    for (scene, name), rows in results.items():
        ret = mean_ci([r for r, _ in rows])
        ev = mean_ci([e for _, e in rows])
        print(f"{scene:<12} {name:<10} {ret.format(2):<26} {ev.format(3)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
