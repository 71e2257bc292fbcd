"""Perception from measurements only (issue 12): the decision-makers never see the truth,
every built-in runs with ``perception: estimated``, and the tracker copes with traffic."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import frontview.controllers.pan as pan_module
import frontview.sim.simulation as simulation_module
from frontview.metrics import compute_metrics
from frontview.scenario import build_simulation, builtin_names, parse_scenario
from frontview.scenario.io import builtin_text, parse_yaml


def scenario(name, duration, perception="estimated"):
    data = parse_yaml(builtin_text(name), file=name)
    data["sim"]["duration"] = duration
    if perception is not None:
        data["perception"] = perception
    return parse_scenario(data, file=name)


class TruthSpy:
    """Records every call that reaches a true robot or target position.

    Each wrapped decision-maker's array arguments are compared with the truth of the
    step being decided: a row whose (x, y) equals a true robot or present target
    position to 1e-12 m is a leak. With estimated perception every belief carries
    noise, so an exact match means the truth got through.
    """

    def __init__(self, sim):
        self.sim, self.calls, self.leaks = sim, 0, []

    def check(self, where, *arrays):
        sim = self.sim
        i = min(sim._i, sim.config.n_steps)
        truth = np.concatenate([sim._state[:, :2], sim._paths[i][:, :2]])
        truth = truth[np.isfinite(truth[:, 0])]
        self.calls += 1
        for arr in arrays:
            if not isinstance(arr, np.ndarray) or arr.dtype.kind != "f":
                continue  # a plan, a flag, a count: not a pose
            a = np.asarray(arr, dtype=np.float64)
            if a.ndim < 2 or a.shape[-1] < 2 or not a.size or not truth.size:
                continue
            pts = a.reshape(-1, a.shape[-1])[:, :2]
            pts = pts[np.isfinite(pts).all(axis=1)]
            if not pts.size:
                continue
            d = np.hypot(*(pts[:, None, :] - truth[None, :, :]).transpose(2, 0, 1))
            if d.min() < 1e-12:
                self.leaks.append(where)

    def wrap(self, owner, name, where, n_poses=2):
        """Spy on ``owner.name``: its first ``n_poses`` arguments are positions or poses."""
        inner = getattr(owner, name)

        def spy(*args, **kwargs):
            self.check(where, *args[:n_poses])
            return inner(*args, **kwargs)

        setattr(owner, name, spy)


def spied_run(sc, monkeypatch, seed=0):
    sim = build_simulation(sc)
    spy = TruthSpy(sim)
    sim.policy = _Proxy(sim.policy, "plan", spy, "policy")  # policies are frozen
    spy.wrap(sim.team, "to_goals", "controller")
    spied_pan = _spy_pan(spy, pan_module.pan_step)
    monkeypatch.setattr(pan_module, "pan_step", spied_pan)
    monkeypatch.setattr(simulation_module, "pan_step", spied_pan)
    sim.reset(seed)
    if sim._driver is not None:
        spy.wrap(sim._driver.navigator, "set_goals", "navigator")
        spy.wrap(sim._driver.navigator, "step", "navigator", n_poses=1)
    while not sim.done:
        sim.step()
    return spy, sim


class _Proxy:
    """``inner`` with its method ``name`` spied on."""

    def __init__(self, inner, name, spy, where):
        self._inner, self._name, self._spy, self._where = inner, name, spy, where

    def __getattr__(self, attr):
        value = getattr(self._inner, attr)
        if attr != self._name:
            return value

        def spied(*args, **kwargs):
            self._spy.check(self._where, *args[:2])  # robots, targets
            return value(*args, **kwargs)

        return spied


def _spy_pan(spy, inner):
    def pan_step(pan, positions, aims, rate, dt):
        spy.check("pan servo", positions, aims)
        return inner(pan, positions, aims, rate, dt)

    return pan_step


@pytest.mark.parametrize(("name", "duration"), [("crowded", 4.0), ("paper-fig4", 3.0)])
def test_the_decision_makers_never_receive_a_true_pose(name, duration, monkeypatch):
    spy, _ = spied_run(scenario(name, duration), monkeypatch)
    assert spy.calls > 50 and spy.leaks == []
    # ... and the check can fail: with perfect perception the truth reaches them all
    monkeypatch.undo()
    control, _ = spied_run(scenario(name, duration, perception=None), monkeypatch)
    assert {"policy", "pan servo"} <= set(control.leaks)
    assert ("navigator" if name == "crowded" else "controller") in control.leaks


def test_garbage_in_the_evaluation_only_fields_changes_no_decision():
    # the measurements carry their true sources and the injected faults for scoring;
    # replacing them with garbage must leave every decision bit for bit the same
    sc = scenario("crowded", 3.0)
    clean = build_simulation(sc).run(seed=2)
    sim = build_simulation(sc)
    rng = np.random.default_rng(0)
    class Poisoned:
        def __init__(self, inner, poison):
            self.inner, self.poison = inner, poison
            self.role, self.produces = inner.role, inner.produces

        def measure(self, *args, **kwargs):
            return self.poison(self.inner.measure(*args, **kwargs))

        def reset(self):
            self.inner.reset()

    sim.tracking.sensor = Poisoned(sim.tracking.sensor, lambda out: dataclasses.replace(
        out, source=rng.integers(-5, 50, len(out))))
    sim.pose_sensor = Poisoned(sim.pose_sensor, lambda out: dataclasses.replace(
        out, true_poses=np.full_like(out.true_poses, np.nan), injected_collision=None))
    dirty = sim.run(seed=2)
    for field in ("robots", "goals", "robots_estimated", "targets_estimated", "observer",
                  "target_track", "gospa"):
        np.testing.assert_array_equal(getattr(dirty, field), getattr(clean, field), err_msg=field)


@pytest.mark.parametrize("name", builtin_names())
def test_every_builtin_runs_with_estimated_perception(name):
    sc = scenario(name, 4.0)
    sim = build_simulation(sc)
    trace = sim.run(seed=0)
    m = compute_metrics(trace)
    assert 0.0 <= m.mean_evaluation <= 1.0 and m.gospa_mean is not None
    assert trace.gospa.shape == (len(trace),) and np.isfinite(trace.gospa).all()
    state = sim.state
    assert state.tracks.shape == (len(state.track_ids), 3)
    assert state.track_observer.shape == state.track_ids.shape
    assert trace.meta["tracking"]["tracker"] == "gnn"


def test_the_tracker_follows_traffic_through_a_crowded_room():
    trace = build_simulation(scenario("crowded", 12.0)).run(seed=0)
    m = compute_metrics(trace)
    assert m.n_targets >= 5
    assert m.time_to_track_share == 1.0 and m.time_to_track_mean < 0.5
    assert m.track_purity > 0.95 and m.identity_switches_per_target <= 1.0
    # who is counted as observed is decided by the matched track's robot
    obs, tt = trace.observer, trace.target_track
    assert np.all(obs[tt < 0] == -1)


def test_estimated_runs_are_deterministic_and_perfect_ones_record_no_tracking():
    sc = scenario("paper-fig6", 2.0)
    sim = build_simulation(sc)
    assert sim.run(seed=3).equals(sim.run(seed=3))
    perfect = build_simulation(scenario("paper-fig6", 2.0, perception=None)).run(seed=3)
    assert perfect.gospa is None and perfect.target_track is None
    assert "tracking" not in perfect.meta
