"""The step API against traces saved before the open-loop redesign (tests/data/golden/*.npz).

The golden files were written by the closed ``Simulator.run`` of the previous
release (``frontview.scenario.simulate(load_scenario(name), seed=0)``, every
built-in). The paper scenarios run unicycles as before and must match bit for
bit; the world scenarios ran holonomic discs then, so they match bit for bit
with ``body: disc`` (their default is now the unicycle).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from frontview.metrics import with_reference
from frontview.scenario import build_simulation, builtin_names, load_scenario, simulate
from frontview.sim import Trace

GOLDEN = Path(__file__).resolve().parents[1] / "data" / "golden"


def _disc(scenario):
    robots = tuple(dataclasses.replace(r, body="disc") for r in scenario.robots)
    return dataclasses.replace(scenario, robots=robots)


def _assert_same(new: Trace, old: Trace) -> None:
    a, b = new.arrays(), old.arrays()
    assert a.keys() == b.keys()
    for name in b:
        assert a[name].shape == b[name].shape, name
        assert a[name].dtype == b[name].dtype, name
        assert np.array_equal(a[name], b[name], equal_nan=a[name].dtype.kind == "f"), name
    assert new.spec == old.spec
    assert new.threshold == old.threshold


def test_every_builtin_has_a_golden_trace():
    assert sorted(p.stem for p in GOLDEN.glob("*.npz")) == builtin_names()


@pytest.mark.parametrize("name", builtin_names())
def test_step_api_reproduces_the_saved_trace(name):
    scenario = load_scenario(name)
    if scenario.world is not None:
        scenario = _disc(scenario)
    sim = build_simulation(scenario)
    sim.reset(seed=0)
    steps = 0
    while not sim.done:
        sim.step()
        steps += 1
    assert steps == round(scenario.sim.duration / scenario.sim.plan_dt)
    _assert_same(with_reference(sim.trace()), Trace.load(GOLDEN / f"{name}.npz"))


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig6"])
def test_simulate_and_run_equal_the_step_loop(name):
    scenario = load_scenario(name)
    batch = simulate(scenario, seed=0)
    ran = with_reference(build_simulation(scenario).run(seed=0))
    assert batch.same_arrays(ran)
    _assert_same(batch, Trace.load(GOLDEN / f"{name}.npz"))
