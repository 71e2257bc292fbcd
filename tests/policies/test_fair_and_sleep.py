"""The static baseline's warm-up layout and released robots that sleep (issue 16)."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.dynamics.battery import Battery, energy_draw
from frontview.errors import ParameterError, PlanningError
from frontview.policies import PolicyContext, make_policy

SPEC = ViewSpec(0.6, 0.12)
UP = np.pi / 2


def test_static_warmup_plans_only_from_what_it_saw():
    # no motion models and no traffic in the context: the layout cannot peek at the future
    ctx = PolicyContext(spec=SPEC, robots=[[0, 0, 0], [3, 0, 0]], plan_dt=0.5)
    policy = make_policy("static", ctx, warmup=1.0)
    robots = np.array([[0.0, 0.0], [3.0, 0.0]])
    tgt = [[1.0, 1.0, UP]]
    plan, goals = None, []
    for _ in range(4):
        plan = policy.plan(robots, tgt, previous=plan)
        goals.append(plan.robot_goals())
    # warm-up (2 steps): every camera holds where it stands
    assert np.allclose(goals[0], robots) and np.allclose(goals[1], robots)
    # then one station in front of the seen target, and it is held
    assert np.allclose(goals[2], goals[3])
    assert np.min(np.hypot(goals[2][:, 0] - 1.0, goals[2][:, 1] - 1.6)) < 1e-6


def test_static_warmup_option_errors():
    with pytest.raises(PlanningError, match=r"StaticOptions\.warmup must be > 0, got 0"):
        make_policy("static", PolicyContext(spec=SPEC), warmup=0)


def test_energy_draw_asleep_uses_sleep_power():
    bat = Battery(idle_power=0.5, sleep_power=0.05)
    draw = energy_draw(np.zeros(2), np.zeros(2), 1.0, bat, asleep=np.array([True, False]))
    assert draw.tolist() == [0.05, 0.5]
    # no sleep power: asleep changes nothing
    assert energy_draw(np.zeros(2), np.zeros(2), 1.0, Battery(),
                       asleep=np.array([True, False])).tolist() == [0.5, 0.5]
    stacked = Battery.stack([Battery(), Battery(sleep_power=0.1)])
    assert stacked.sleep_power.tolist() == [0.5, 0.1]
    assert Battery.stack([Battery(), Battery()]).sleep_power is None
    with pytest.raises(ParameterError, match=r"Battery\.sleep_power must be >= 0, got -1.0"):
        Battery(sleep_power=-1.0)


def test_sleeping_released_robots_save_energy_in_a_run():
    from frontview.experiments.generator import GeneratorConfig, generate_scenario
    from frontview.metrics import compute_metrics
    from frontview.scenario import simulate
    from frontview.scenario.schema import parse_scenario

    gen = generate_scenario(GeneratorConfig(n_cameras=4, n_targets=1, duration=5.0,
                                            sleep_power=0.05), seed=3)
    used = {}
    for sleep in (False, True):
        doc = dict(gen.document, policy={"kind": "nearest", "sleep": sleep})
        m = compute_metrics(simulate(parse_scenario(doc, file="gen.yaml")))
        used[sleep] = sum(m.energy)
    # three released robots for 5 s: 3 * 5 * (0.5 - 0.05) J less, up to their first moves
    assert used[False] - used[True] == pytest.approx(3 * 5 * 0.45, rel=0.05)
