"""The team as threads on the in-memory bus: the protocol without a network."""

from __future__ import annotations

import numpy as np
import pytest

from frontview.metrics import compute_metrics
from frontview.scenario import simulate
from frontview.team import (
    FaultPlan,
    LinkFault,
    Partition,
    TeamOptions,
    load_team_scenario,
    run_team_threads,
    target_paths,
)
from frontview.team.robot import SimulatedBody

# threads and timeouts on the wall clock: run alone, after the parallel tests (make test)
pytestmark = pytest.mark.serial

#: 30% of the leader's messages to the robots lost, seeded
LOSSY = FaultPlan(links=(LinkFault(drop=0.3, src="leader", dst="robot/*"),), seed=2)


def test_target_paths_are_the_simulations(short):
    sc = short("crowded", 4.0)
    trace = simulate(sc)
    paths = target_paths(sc, sc.seed)
    assert np.array_equal(paths.poses, trace.targets, equal_nan=True)


def test_lockstep_threads_reproduce_the_in_process_run_bit_for_bit(short, tmp_path):
    sc = short("paper-fig6", 6.0)
    ref = simulate(sc)
    run = run_team_threads(sc, folder=tmp_path)
    assert run.trace.robots.shape == ref.robots.shape
    assert np.array_equal(run.trace.robots, ref.robots)
    assert np.array_equal(run.trace.observer, ref.observer)
    assert np.array_equal(run.trace.plan_times, ref.plan_times)
    assert compute_metrics(ref) == run.metrics
    # one log per node, merged
    assert sorted(p.name for p in tmp_path.glob("*.jsonl")) == sorted(
        ["world.jsonl", "leader.jsonl"] + [f"robot-{r}.jsonl" for r in range(8)])


def test_a_lost_plan_is_asked_for_again(short, tmp_path):
    from frontview.team.logs import read_log

    sc = short("paper-fig6", 4.0)
    # a generous timeout: a node slowed by a loaded machine is not a lost one here
    run = run_team_threads(sc, options=TeamOptions(step_timeout=5.0), faults=LOSSY,
                           folder=tmp_path)
    ref = compute_metrics(simulate(sc))
    ends = [r for p in tmp_path.glob("robot-*.jsonl") for r in read_log(p)
            if r["kind"] == "robot_end"]
    assert sum(s["dropped"] for s in run.stats.values()) > 0
    assert sum(e["recovered"] for e in ends) > 0
    # with three asks a robot misses a plan 0.3**4 (0.8%) of the time: about one miss in the
    # run's 8 robots x 8 plans, so the run is nearly loss-free (without the asks: -24%)
    assert run.metrics.mean_evaluation == pytest.approx(ref.mean_evaluation, rel=0.02)


def test_a_lossy_run_loses_the_same_plans_whatever_the_threads_do(short, tmp_path):
    # replies to asks once took their sequence numbers in the order the askers came, so
    # which plans were lost (a hash of the sequence number) changed from run to run
    from frontview.team.logs import read_log

    sc = short("paper-fig6", 3.0)
    runs, recovered = [], []
    for i in range(3):
        folder = tmp_path / str(i)
        runs.append(run_team_threads(sc, options=TeamOptions(step_timeout=5.0),
                                     faults=LOSSY, folder=folder))
        # (heartbeats go by the wall clock, so the message counts may differ)
        recovered.append(sorted((p.name, r["recovered"]) for p in folder.glob("robot-*.jsonl")
                                for r in read_log(p) if r["kind"] == "robot_end"))
    assert sum(n for _, n in recovered[0]) > 0
    for run, again in zip(runs[1:], recovered[1:], strict=True):
        assert again == recovered[0]
        assert np.array_equal(run.trace.robots, runs[0].trace.robots)
        assert run.metrics == runs[0].metrics


def test_a_partitioned_robot_holds_its_goal_and_keeps_its_camera_on_target(short, tmp_path):
    sc = short("paper-fig6", 4.0)
    cut = Partition(groups=(("leader", "robot/1", "robot/2", "robot/3", "robot/4", "robot/5",
                             "robot/6", "robot/7"), ("robot/0",)), start=1.0, stop=2.5)
    # robot 0 (camera 1, watching both targets) is no standby here, or it would lead its side
    run = run_team_threads(sc, options=TeamOptions(step_timeout=0.5, standbys=(1, 2)),
                           faults=FaultPlan(partitions=(cut,)), folder=tmp_path)
    from frontview.team.logs import read_log

    steps = [r for r in read_log(tmp_path / "robot-0.jsonl") if r["kind"] == "step"]
    inside = [r for r in steps if 1.0 < r["t"] < 2.5]
    assert {r["plan_step"] for r in inside} == {25}  # the last plan it heard, at t = 0.5
    assert all(r["goal"] == inside[0]["goal"] for r in inside)  # held
    assert all(r["targets"] == [0, 1] for r in inside)  # and still watching both
    t = run.trace.t
    j = np.flatnonzero((t > 1.0) & (t < 2.5))
    assert np.all(run.trace.target_eval[j] > 0)
    after = [r for r in steps if r["t"] >= 3.0]
    assert after and all(r["plan_step"] >= 125 for r in after)  # back on the team's plans


def test_bad_duration():
    from frontview.errors import ScenarioError

    with pytest.raises(ScenarioError, match="duration must be > 0 s, got -1"):
        load_team_scenario("paper-fig6", duration=-1)


def test_simulated_body_checks_its_id(short):
    from frontview.errors import ParameterError

    with pytest.raises(ParameterError, match=r"robot id must be in \[0, 8\), got 9"):
        SimulatedBody(short("paper-fig6", 1.0), 9)
