"""The team as processes over real Zenoh on loopback: equality with ``frontview run``, faults.

Each test launches a world, a leader and eight robot processes (peers on
``tcp/127.0.0.1``, multicast scouting off) and kills them all when it ends.
Figures are measured in planning steps dT and printed (``pytest -s``).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

pytest.importorskip("zenoh")

from frontview.cli import main
from frontview.team import FaultPlan, Kill, LinkFault, TeamOptions, run_team

# threads and timeouts on the wall clock: run alone, after the parallel tests (make test)
pytestmark = pytest.mark.serial

OPTIONS = TeamOptions(step_timeout=1.0)
LOSS = FaultPlan(links=(LinkFault(drop=0.2),), seed=1)


@pytest.fixture(scope="module")
def fig6_outputs(tmp_path_factory):
    """``frontview team paper-fig6`` and ``frontview run paper-fig6``, once for the module."""
    out = tmp_path_factory.mktemp("fig6")
    assert main(["team", "paper-fig6", "--out", str(out / "team"), "--step-timeout", "1"]) == 0
    assert main(["run", "paper-fig6", "--out", str(out / "run"), "--progress", "never"]) == 0
    return out


def test_lockstep_team_gives_the_metrics_of_run(fig6_outputs):
    team = json.loads((fig6_outputs / "team" / "metrics.json").read_text())
    ref = json.loads((fig6_outputs / "run" / "metrics.json").read_text())
    assert team.keys() == ref.keys()
    for key, want in ref.items():
        got = team[key]
        if isinstance(want, float):
            assert got == pytest.approx(want, rel=1e-12, abs=1e-12), key
        else:
            assert got == want, key
    print(f"\nlock-step over Zenoh: mean evaluation {team['mean_evaluation']!r} vs "
          f"{ref['mean_evaluation']!r}, coverage {team['coverage']!r} vs {ref['coverage']!r}")
    for name in ("trace.npz", "metrics.json", "trajectories.png", "evaluation.png",
                 "team.json", "logs/world.jsonl", "logs/robot-7.jsonl"):
        assert (fig6_outputs / "team" / name).exists(), name


def _steps(seconds: float, plan_dt: float) -> float:
    return seconds / plan_dt


def test_observer_killed_another_robot_observes_within_two_periods(tmp_path):
    run = run_team("paper-fig6", options=OPTIONS, duration=6.0, folder=tmp_path,
                   faults=FaultPlan(kills=(Kill(node="robot/0", at=3.0),)), timeout=180)
    tr, dT = run.trace, 0.5
    # camera 1 (robot 0) watches both objects until t ~ 5 s
    before = np.flatnonzero(tr.t < 2.9)
    assert np.all(tr.observer[before[-1]] == 0)
    dead = int(np.flatnonzero(~tr.available[:, 0])[0])
    for k in range(tr.n_targets):
        later = [j for j in range(dead, len(tr.t))
                 if tr.observer[j, k] not in (-1, 0) and tr.target_eval[j, k] > 0]
        assert later, f"target {k} never observed again"
        delay = _steps(tr.t[later[0]] - tr.t[dead], dT)
        print(f"\nrobot 0 killed (last heard t={tr.t[dead - 1]:.2f} s): target {k} observed by "
              f"robot {tr.observer[later[0], k]} after {delay:.2f} dT")
        assert delay <= 2.0


def test_leader_killed_a_new_leader_plans_within_three_periods(tmp_path):
    run = run_team("paper-fig6", options=OPTIONS, duration=6.0, folder=tmp_path,
                   faults=FaultPlan(kills=(Kill(node="leader", at=3.0),)), timeout=180)
    dT = 0.5
    old = [t for t, who, _ in run.plans if who == "leader"]
    new = [(t, who, term) for t, who, term in run.plans if who != "leader"]
    assert new and new[0][2] > 0 and run.takeovers
    assert max(old) <= 3.0 + 1e-9
    delay = _steps(new[0][0] - 3.0, dT)
    print(f"\nleader killed at t=3.0 s (its last plan t={max(old):.1f} s): {new[0][1]} "
          f"plans (term {new[0][2]}) at t={new[0][0]:.1f} s, {delay:.1f} dT later")
    assert delay <= 3.0
    # and the team keeps planning to the end
    assert [t for t, _, _ in new] == pytest.approx(np.arange(new[0][0], 6.0 + 1e-9, dT))


@pytest.mark.parametrize("name, duration", [("paper-fig6", None), ("crowded", 8.0)])
def test_twenty_percent_loss_keeps_the_mean_evaluation_within_ten_percent(
        name, duration, fig6_outputs, tmp_path):
    if name == "paper-fig6":
        clean = json.loads((fig6_outputs / "team" / "metrics.json").read_text())[
            "mean_evaluation"]
    else:
        clean = run_team(name, options=OPTIONS, duration=duration, folder=tmp_path / "clean",
                         timeout=300).metrics.mean_evaluation
    lossy = run_team(name, options=OPTIONS, duration=duration, faults=LOSS,
                     folder=tmp_path / "lossy", timeout=300)
    dropped = sum(s["dropped"] for s in lossy.stats.values())
    got = lossy.metrics.mean_evaluation
    print(f"\n{name}: 20% loss ({dropped} messages dropped): mean evaluation {got:.4f} vs "
          f"{clean:.4f} loss-free ({100 * (got - clean) / clean:+.1f}%)")
    assert dropped > 0
    assert math.isclose(got, clean, rel_tol=0.10)
