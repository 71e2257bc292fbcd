"""The example inputs under examples/ run through the CLI as the README says."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from frontview.cli import main
from frontview.experiments.sweep import load_sweep_spec

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_example_sweep_spec_runs(tmp_path, capsys):
    spec = load_sweep_spec(EXAMPLES / "sweep.yaml")
    assert len(spec.seeds) >= 2 and len(spec.points()) == 4
    out = tmp_path / "sweep"
    assert main(["sweep", str(EXAMPLES / "sweep.yaml"), "--out", str(out), "--jobs", "1",
                 "--format", "csv", "--progress", "never"]) == 0
    captured = capsys.readouterr()
    assert "identical runs" not in captured.err  # a generator: the seeds differ
    with open(out / "runs.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(spec.seeds) * len(spec.points())
    assert "| policy |" in (out / "summary.md").read_text()


def test_example_plan_request_runs(tmp_path, capsys):
    out = tmp_path / "plan.json"
    assert main(["plan", str(EXAMPLES / "plan_request.json"), "--out", str(out)]) == 0
    plan = json.loads(out.read_text())
    assert plan == json.loads(capsys.readouterr().out)
    assert plan["n_robots"] == 4 and plan["n_targets"] == 3
    assert plan["unobserved"] == []  # every target is watched
    assert 3 not in plan["assignment"]  # robot 4 is unavailable
