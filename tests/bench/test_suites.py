"""Every benchmark suite runs in quick mode and returns well-formed rows (no timing asserts).

The rows are what ``frontview bench`` prints and what ``--json`` writes: dicts of
JSON scalars, each naming its suite and kind, with positive times and rates,
finite growth exponents, and the issue's targets on the rows that carry them.
"""

from __future__ import annotations

import json
import math

import pytest

from frontview.bench import SUITES, load
from frontview.cli import main
from frontview.commands.bench import format_table, targets_summary


@pytest.fixture(scope="module")
def rows():
    """Each suite's quick rows, computed once for the module."""
    return {name: load(name)(quick=True) for name in SUITES}


def _positive(row, *keys):
    for key in keys:
        value = row[key]
        assert isinstance(value, float) and math.isfinite(value) and value > 0, (key, row)


def test_rows_are_json_dicts_naming_suite_and_kind(rows):
    for name, suite_rows in rows.items():
        assert suite_rows, name
        for row in suite_rows:
            assert row["suite"] == name and isinstance(row["kind"], str)
            assert json.loads(json.dumps(row)) == row  # JSON scalars only
        for row in suite_rows:
            if row["kind"] in ("growth", "memory_growth"):
                assert math.isfinite(row["exponent"])


def test_planning_rows(rows):
    steps = [r for r in rows["planning"] if r["kind"] == "step"]
    assert {(r["K"], r["M"], r["scene"]) for r in steps} == {
        (k, m, scene) for k, m in ((10, 20), (100, 200), (500, 1000))
        for scene in ("spread", "clustered")
    }
    for r in steps:
        _positive(r, "median_ms", "cpu_ms", "grouping_ms")
        assert r["groups"] >= 1 and r["largest_cluster"] >= 1
        if r["K"] == 10:  # the plain-loop reference was timed (and gave the same plan)
            _positive(r, "reference_ms", "speedup")
        assert (r["meets_target"] is not None) == ((r["K"], r["M"]) == (500, 1000))
    growth = {(r["scene"], r["in"]) for r in rows["planning"] if r["kind"] == "growth"}
    assert growth == {(s, axis) for s in ("spread", "clustered") for axis in ("K", "M")}
    (gap,) = [r for r in rows["planning"] if r["kind"] == "grouping_gap"]
    assert gap["min_extra_groups"] >= 0  # the scalable merge never beats the exact minimum


def test_evaluation_rows(rows):
    (target,) = [r for r in rows["evaluation"] if r.get("meets_target") is not None]
    assert (target["M"], target["K"]) == (1000, 1000)
    for r in rows["evaluation"]:
        if r["kind"] == "throughput":
            _positive(r, "median_ms", "pairs_per_s", "numpy_plain_pairs_per_s",
                      "python_loop_pairs_per_s")


def test_placement_rows(rows):
    grid = [r for r in rows["placement"] if r["kind"] == "grid_reference"]
    assert [r["K"] for r in grid] == [1, 2, 3]
    for r in grid:
        _positive(r, "median_ms", "reference_ms", "speedup")
        assert r["score_gap_min"] > -1e-9  # never worse than the dense grid
    assert {r["K"] for r in rows["placement"] if r["kind"] == "growth"} == {2, 3}


def test_sim_rows(rows):
    through = [r for r in rows["sim"] if r["kind"] == "throughput"]
    assert [r["M"] for r in through] == [10, 100, 1000]
    for r in through:
        _positive(r, "inner_robot_steps_per_s", "robot_steps_per_s", "cpu_robot_steps_per_s",
                  "plan_ms")
    memory = [r for r in rows["sim"] if r["kind"] == "memory"]
    assert {(r["M"], r["record_every"]) for r in memory} == {(200, 1), (1000, 1), (1000, 10)}
    for r in memory:
        _positive(r, "peak_mb", "bytes_per_sample")
    (growth,) = [r for r in rows["sim"] if r["kind"] == "memory_growth"]
    assert isinstance(growth["meets_target"], bool)


def test_pipeline_rows(rows):
    scen = [r for r in rows["pipeline"] if r["kind"] == "scenario"]
    assert {(r["scenario"], r["perception"]) for r in scen} == {
        (s, p) for s in ("crowded", "office", "atrium") for p in ("perfect", "estimated")}
    for r in scen:
        _positive(r, "plan_s", "navigate_s", "record_s", "median_ms", "real_time_factor",
                  "reference_plan_ms", "reference_real_time_factor")
        if r["perception"] == "estimated":
            _positive(r, "sense_s", "estimate_s")
    kinds = {r["kind"]: r for r in rows["pipeline"]}
    assert (kinds["world_crowd"]["K"], kinds["world_crowd"]["M"]) == (100, 200)
    _positive(kinds["world_crowd"], "robot_steps_per_s", "inner_robot_steps_per_s", "navigate_s")
    crowd = kinds["world_crowd"]
    assert crowd["meets_target"] == (crowd["inner_robot_steps_per_s"]
                                     >= crowd["target_inner_robot_steps_per_s"])
    assert (kinds["dense_crowd"]["K"], kinds["dense_crowd"]["M"]) == (500, 1000)
    for kind in ("world_crowd_plan", "dense_crowd"):
        _positive(kinds[kind], "median_ms", "reference_ms")
        assert isinstance(kinds[kind]["meets_target"], bool)
    gif = kinds["animation"]
    assert (gif["scenario"], gif["format"], gif["frames"]) == ("atrium", "gif", 20)
    _positive(gif, "median_s", "reference_s", "ratio")
    assert gif["ratio"] == gif["reference_s"] / gif["median_s"]


def test_table_and_targets_summary(rows):
    everything = [r for suite_rows in rows.values() for r in suite_rows]
    table = format_table(everything)
    for name in SUITES:
        assert f"{name}: " in table
    summary = targets_summary(everything)
    # one line per target of issue 7: planning (2 scenes x 2 policies), evaluation, sim, memory;
    # and of issue 19 (pipeline): crowded, world crowd plan and simulation, dense crowd, GIF
    assert summary.count(": met") + summary.count(": NOT met") == 7 + 5


def test_cli_json_out_and_unknown_suite(tmp_path, capsys, monkeypatch, rows):
    # the command's plumbing, on the evaluation rows computed above (no second run)
    from frontview.commands import bench as command

    monkeypatch.setattr(command, "load", lambda name: lambda quick: rows[name])
    out = tmp_path / "rows.json"
    assert main(["bench", "evaluation", "--quick", "--json", "--out", str(out)]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads(out.read_text()) == rows["evaluation"]
    assert main(["bench", "evaluation", "planning"]) == 0
    text = capsys.readouterr().out
    assert "evaluation: throughput" in text and "planning: step" in text and "targets:" in text
    assert main(["bench", "nosuch"]) == 2
    assert "unknown benchmark suite 'nosuch'" in capsys.readouterr().err
