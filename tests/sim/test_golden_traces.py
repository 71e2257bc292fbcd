"""The step API against traces saved before the open-loop redesign (tests/data/golden/*.npz).

The golden files were written by the closed ``Simulator.run`` of the previous
release (``frontview.scenario.simulate(load_scenario(name), seed=0)``, every
built-in). The paper scenarios run unicycles as before and must match bit for
bit. The world scenarios ran holonomic discs then, so they run with ``body:
disc`` (their default is now the unicycle) and match to rounding: since issue
19 the region placement returns the open-plane optimum itself where it is
feasible, where the search used to climb to within ~1e-8 m of it, which moves
robots by at most 2.6e-6 m over a whole run. Integer samples (observers,
coverage) still match exactly; the single-camera reference goal is compared by
its score, since a mirror tie may now pick the other of two equal placements.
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


def _assert_close(new: Trace, old: Trace) -> None:
    a, b = new.arrays(), old.arrays()
    assert a.keys() == b.keys()
    for name in b:
        assert a[name].shape == b[name].shape, name
        assert a[name].dtype == b[name].dtype, name
        if name == "single_camera_goal":
            continue  # ties: see the module docstring (its score is compared)
        if a[name].dtype.kind == "f":
            np.testing.assert_allclose(a[name], b[name], rtol=0, atol=1e-5, err_msg=name)
        else:
            assert np.array_equal(a[name], b[name]), name
    assert new.spec == old.spec
    assert new.threshold == old.threshold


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
    check = _assert_same if scenario.world is None else _assert_close
    check(with_reference(sim.trace()), Trace.load(GOLDEN / f"{name}.npz"))


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig6"])
def test_simulate_and_run_equal_the_step_loop(name):
    scenario = load_scenario(name)
    batch = simulate(scenario, seed=0)
    ran = with_reference(build_simulation(scenario).run(seed=0))
    assert batch.same_arrays(ran)
    _assert_same(batch, Trace.load(GOLDEN / f"{name}.npz"))
