"""Every policy in every built-in scenario, with each body: no goal and no robot inside an
obstacle or outside S, ever (short runs), in the open plane and in a world."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from frontview.policies import POLICIES, PolicyChoice
from frontview.scenario import builtin_names, load_scenario, simulate
from frontview.scenario.build import placement_clearance
from frontview.world import Region

DURATION = {"paper-fig4": 6.0, "paper-fig6": 6.0, "office": 20.0, "atrium": 12.0,
            "crowded": 8.0}


def _in_a_room(scenario):
    """The open-plane scenario inside a room with a pillar in the middle of the action."""
    pts = np.array([r.position for r in scenario.robots])
    lo, hi = pts.min(axis=0) - 2.0, pts.max(axis=0) + 2.0
    mid = 0.5 * (lo + hi)
    room = Region.from_mapping({
        "boundary": [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]],
        "obstacles": [{"circle": [float(mid[0]), float(mid[1]) + 1.3, 0.15]}],
    })
    return dataclasses.replace(scenario, world=room)


CASES = [(name, world) for name in builtin_names() for world in (False, True)
         if world or name.startswith("paper")]


@pytest.mark.parametrize("body", ["unicycle", "disc"])
@pytest.mark.parametrize("policy", sorted(POLICIES))
@pytest.mark.parametrize(("name", "world"), CASES)
def test_goals_and_robots_stay_in_free_space(name, world, policy, body):
    sc = load_scenario(name)
    if world and sc.world is None:
        sc = _in_a_room(sc)
    cls = POLICIES[policy]
    sc = dataclasses.replace(
        sc, policy=PolicyChoice(policy, cls.Options()),
        sim=dataclasses.replace(sc.sim, duration=DURATION[name]),
        robots=tuple(dataclasses.replace(r, body=body) for r in sc.robots),
    )
    trace = simulate(sc, seed=1)
    assert np.all(np.isfinite(trace.robots))
    if sc.world is None:
        return  # the open plane: nothing to hit (the paper scenarios' first half)
    r = sc.navigation.radius if sc.navigation is not None else 0.05
    p = trace.robots[..., :2].reshape(-1, 2)
    assert np.all(np.asarray(sc.world.is_free(p, clearance=r * (1 - 1e-9)))), "robot in a wall"
    goals = trace.goals.reshape(-1, 2)
    goals = goals[~np.isnan(goals[:, 0])]
    if len(goals):
        clear = placement_clearance(sc)
        ok = np.asarray(sc.world.is_free(goals, clearance=clear * (1 - 1e-6)))
        assert ok.all(), f"goal inside an obstacle or outside S: {goals[~ok][:3]}"
    gap = np.hypot(*(trace.robots[:, :, None, :2] - trace.robots[:, None, :, :2])
                   .transpose(3, 0, 1, 2))
    m = trace.n_robots
    gap[:, np.arange(m), np.arange(m)] = np.inf
    assert gap.min() >= 2 * r * (1 - 1e-9), "two robots collided"
