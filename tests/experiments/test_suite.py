"""The versioned benchmark suite and ``frontview compare --suite``."""

from __future__ import annotations

import numpy as np
import pytest

from frontview.cli import main
from frontview.errors import ParameterError
from frontview.experiments.suite import SUITES, pareto_front, suite_members


def test_suite_v1_is_frozen_and_valid():
    names = [m.name for m in SUITES["v1"]]
    assert names == ["open-few-slow", "open-few-fast", "open-crowded", "world-few",
                     "world-crowded", "battery-open"]
    for member in SUITES["v1"]:
        member.config()
    battery = [m for m in SUITES["v1"] if "battery" in m.tags]
    assert battery and all(m.seeds >= 20 for m in battery)


def test_suite_v2_is_v1_with_the_pursuit_controller():
    assert [m.name for m in SUITES["v2"]] == [m.name for m in SUITES["v1"]]
    for old, new in zip(SUITES["v1"], SUITES["v2"], strict=True):
        assert new.generator == {**old.generator, "controller": "pursuit"}
        assert (new.seeds, new.tags) == (old.seeds, old.tags)
        assert new.config().controller == "pursuit" and old.config().controller == "kanayama"


def test_suite_v3_is_v2_with_personal_space():
    assert [m.name for m in SUITES["v3"]] == [m.name for m in SUITES["v2"]]
    for old, new in zip(SUITES["v2"], SUITES["v3"], strict=True):
        assert new.generator == {**old.generator, "personal_space": 0.5}
        assert (new.seeds, new.tags) == (old.seeds, old.tags)
        assert new.config().personal_space == 0.5 and old.config().personal_space == 0.0


def test_pareto_front_and_member_errors():
    assert pareto_front([0.8, 0.8, 0.7], [2.0, 3.0, 1.0]) == [True, False, True]
    with pytest.raises(ParameterError, match="suite 'v1' has no member 'nope'"):
        suite_members("v1", only=["nope"])


def test_compare_suite_writes_the_report(tmp_path, capsys):
    out = tmp_path / "suite"
    code = main(["compare", "--suite", "v1", "--members", "open-few-slow", "--seeds", "2",
                 "--policies", "paper,nearest", "--jobs", "1", "--progress", "never",
                 "--out", str(out)])
    assert code == 0
    text = (out / "suite.md").read_text()
    assert "## open-few-slow" in text and "Paired differences" in text and "Pareto" in text
    assert "pareto_cameras" in (out / "suite.csv").read_text().splitlines()[0]
    assert "closest to a target (m)" in text
    # v1 has no personal space: nothing to count
    assert "breach_robots_mean" in (out / "suite.csv").read_text().splitlines()[0]


def test_the_suite_report_gives_the_least_distance_over_the_seeds(tmp_path):
    import csv

    out = tmp_path / "suite"
    assert main(["compare", "--suite", "v3", "--members", "open-few-fast", "--seeds", "2",
                 "--policies", "paper,nearest", "--jobs", "1", "--progress", "never",
                 "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "suite.csv").open()))
    assert [r["policy"] for r in rows] == ["paper", "nearest"]
    for row in rows:  # the clearance held on both seeds, and the cell is their least
        assert 0.5 <= float(row["min_target_distance"]) < 1.0
        assert float(row["breach_robots_mean"]) == 0.0  # no robot came inside it
    text = (out / "suite.md").read_text()
    assert f"| {float(rows[0]['min_target_distance']):.3f} |" in text
    assert "robots inside the clearance" in text
    # every run's own row: the table's least is the least of its seeds' rows, its mean the
    # mean of theirs
    runs = list(csv.DictReader((out / "runs.csv").open()))
    assert [(r["policy"], int(r["seed"])) for r in runs] == [
        ("paper", 0), ("paper", 1), ("nearest", 0), ("nearest", 1)]
    for row in rows:
        mine = [r for r in runs if r["policy"] == row["policy"]]
        assert min(float(r["min_target_distance"]) for r in mine) == pytest.approx(
            float(row["min_target_distance"]), rel=1e-12)
        assert np.mean([float(r["mean_evaluation"]) for r in mine]) == pytest.approx(
            float(row["mean_evaluation_mean"]), rel=1e-12)
        assert all(float(r["breach_seconds"]) == 0.0 for r in mine)


def test_compare_needs_a_scenario_or_a_suite(capsys):
    assert main(["compare", "--policies", "paper"]) != 0
    assert "give a SCENARIO or --suite NAME, not both or neither" in capsys.readouterr().err
