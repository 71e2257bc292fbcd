"""Faults in a run (issue 18, part 5): applied to the truth, noticed only as the team could."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from frontview import compute_metrics
from frontview.config import FaultEvent, FaultPlan
from frontview.errors import ParameterError, ScenarioError
from frontview.scenario import load_scenario, parse_scenario, simulate
from frontview.sim.faults import FaultSchedule


def _with(scenario, *events, **plan):
    return dataclasses.replace(scenario, faults=FaultPlan(events=events, **plan))


@pytest.fixture(scope="module")
def fig6():
    return load_scenario("paper-fig6")


def test_a_broken_robot_halts_and_is_noticed_only_after_its_heartbeat_is_silent(fig6):
    trace = simulate(_with(fig6, FaultEvent(kind="breakdown", robot=0, at=8.0)), seed=0)
    t = trace.t
    after = t >= 8.0
    first = int(np.argmax(after))
    # it stops on the spot (the motors are cut at once) and watches nothing
    assert np.allclose(trace.robots[after, 0, :2], trace.robots[first, 0, :2])
    assert np.all(trace.observer[after] != 0)
    # the 8.0 s plan still counted on it (no heartbeat missed yet): its goal is kept
    plan = int(np.searchsorted(t, 8.0))
    assert np.isfinite(trace.goals[plan, 0]).all()
    # from the 8.5 s plan on (notice_after = 0.5 s) it is out of the plan
    assert np.isnan(trace.goals[t >= 8.5, 0]).all()


def test_the_observed_target_is_watched_again_within_measured_planning_steps(fig6):
    trace = simulate(_with(fig6, FaultEvent(kind="breakdown", robot=0, at=8.0)), seed=0)
    (rec,) = compute_metrics(trace).faults
    assert rec["kind"] == "breakdown" and rec["robot"] == 0 and rec["targets"] == [1]
    assert rec["recovered"] and rec["recovery_steps"] <= 6  # measured: 5 (2.44 s)
    later = trace.t >= 8.0 + rec["recovery_s"]
    assert trace.target_eval[later, 1][0] >= 0.5  # observed again above the threshold
    assert np.all(trace.observer[later, 1] != 0)  # by another robot


def test_a_failed_camera_is_reported_and_its_robot_still_drives(fig6):
    event = FaultEvent(kind="camera", robot=0, at=3.0, until=9.0)
    trace = simulate(_with(fig6, event), seed=0)
    window = (trace.t >= 3.5) & (trace.t < 9.0)
    assert np.all(trace.observer[window] != 0)  # reported: not assigned from the next plan
    assert np.all(trace.observer[(trace.t >= 3.0) & (trace.t < 9.0)] != 0)  # and sees nothing
    assert trace.available[:, 0].all()  # not broken: it reports and may drive


def test_a_blind_camera_stays_assigned_but_sees_nothing(fig6):
    base = simulate(fig6, seed=0)
    trace = simulate(_with(fig6, FaultEvent(kind="blind", robot=0, at=2.0, until=4.0)), seed=0)
    window = (trace.t >= 2.0) & (trace.t < 4.0)
    assert np.all(np.isfinite(trace.goals[window, 0]))  # the team does not know
    watched = base.observer[window] == 0
    assert watched.any() and np.all(trace.target_eval[window][watched] == 0.0)


def test_localization_drift_moves_the_belief_not_the_truth(fig6):
    event = FaultEvent(kind="drift", robot=2, at=1.0, rate=0.1, direction=0.0)
    trace = simulate(_with(fig6, event), seed=0)
    off = trace.robots_estimated[:, 2, 0] - trace.robots[:, 2, 0]
    k = int(np.searchsorted(trace.t, 3.0))
    assert off[k] == pytest.approx(0.1 * (trace.t[k] - 1.0))
    assert np.all(off[trace.t < 1.0] == 0.0)


def test_random_breakdowns_are_drawn_from_the_seed():
    plan = FaultPlan(breakdown_rate=0.05)
    a = FaultSchedule(plan, 20, 30.0, np.random.default_rng(1)).to_list()
    b = FaultSchedule(plan, 20, 30.0, np.random.default_rng(1)).to_list()
    c = FaultSchedule(plan, 20, 30.0, np.random.default_rng(2)).to_list()
    assert a == b and a != c
    assert all(e["kind"] == "breakdown" and 0 <= e["at"] < 30.0 for e in a)


def test_faults_in_a_scenario_file():
    doc = {
        "sim": {"duration": 2.0}, "view": {"d_opt": 0.6, "sigma": 0.12},
        "robots": [{"position": [0, 1]}, {"position": [1, 1]}],
        "targets": [{"kind": "constant_velocity", "start": [0, 0], "velocity": [0.05, 0]}],
        "faults": {"events": [{"kind": "drift", "robot": 1, "at": 0.5, "rate": 0.02,
                               "direction_deg": 90}], "notice_after": 1.0},
    }
    sc = parse_scenario(doc, file="f.yaml")
    assert sc.faults.events[0].direction == pytest.approx(np.pi / 2)
    bad = {**doc, "faults": {"events": [{"kind": "breakdown", "robot": 5, "at": 1.0}]}}
    with pytest.raises(ScenarioError, match=r"f\.yaml: faults\.events\[0\]\.robot: expected a "
                                            r"robot index in \[0, 2\), found 5"):
        parse_scenario(bad, file="f.yaml")
    worse = {**doc, "faults": {"events": [{"kind": "meltdown", "robot": 0, "at": 1.0}]}}
    with pytest.raises(ScenarioError, match=r"faults\.events\[0\]\.kind"):
        parse_scenario(worse, file="f.yaml")


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"kind": "breakdown", "robot": 0, "at": 1.0, "until": 2.0}, "must be None for a breakdown"),
    ({"kind": "camera", "robot": 0, "at": 2.0, "until": 1.0}, r"until must be > at = 2.0"),
    ({"kind": "camera", "robot": -1, "at": 1.0}, r"robot must be an int >= 0, got -1"),
    ({"kind": "drift", "robot": 0, "at": 1.0, "rate": -0.1}, r"rate must be >= 0, got -0.1"),
])
def test_fault_events_are_validated(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        FaultEvent(**kwargs)
