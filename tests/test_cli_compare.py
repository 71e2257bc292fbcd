"""`frontview compare`, called through frontview.cli.main."""

from __future__ import annotations

import csv

import pytest
import yaml

from frontview.cli import main
from frontview.commands.compare import parse_options
from frontview.experiments import SerialExecutor, compare_policies
from frontview.scenario.io import builtin_text

SMALL = {
    "name": "small",
    "sim": {"duration": 2.0, "dt": 0.05, "plan_dt": 0.25},
    "view": {"d_opt": 0.6, "sigma": 0.12},
    "robot_defaults": {"battery": {"capacity": 1.5, "idle_power": 0.5}},
    "robots": [{"position": [0.0, 0.6]}, {"position": [1.0, 0.0]}, {"position": [2.0, 1.0]}],
    "targets": [
        {"kind": "random_walk", "start": [0.0, 0.0], "speed": 0.05, "heading_deg": 90,
         "turn_std_deg": 30},
        {"kind": "constant_velocity", "start": [1.0, 0.3], "velocity": [0.04, 0.0]},
    ],
}
OUTPUTS = ["compare.csv", "compare.md", "compare.png", "runs.csv", "tradeoff.png"]


@pytest.fixture
def small(tmp_path):
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    return path


def test_compare_prints_and_writes_everything(small, tmp_path, capsys):
    out = tmp_path / "cmp"
    argv = ["compare", str(small), "--policies", "paper,nearest,static", "--seeds", "3",
            "--out", str(out), "--jobs", "1", "--set", "static.layout=initial"]
    assert main(argv) == 0
    names = sorted(p.name for p in out.iterdir())
    assert [n for n in names if n != "runs.parquet"] == OUTPUTS
    printed = capsys.readouterr().out
    for title in ("mean evaluation", "coverage", "cameras used", "energy max share",
                  "lifetime (s)", "static (layout=initial)", "95% Student-t interval"):
        assert title in printed
    with open(out / "compare.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["policy"] for r in rows] == ["paper", "nearest", "static"]
    # reference: the library call on the same seeds
    ref = compare_policies(str(small), ["paper", "nearest", "static"], seeds=3,
                           options={"static": {"layout": "initial"}},
                           executor=SerialExecutor())
    for row, want in zip(rows, ref.rows(), strict=True):
        assert float(row["mean_evaluation_mean"]) == want["mean_evaluation_mean"]
        assert float(row["lifetime_ci_low"]) == want["lifetime_ci_low"]
    with open(out / "runs.csv", newline="") as fh:
        assert len(list(csv.DictReader(fh))) == 9
    assert (out / "compare.png").read_bytes()[:4] == b"\x89PNG"
    assert "| policy |" in (out / "compare.md").read_text()
    assert not [p for p in tmp_path.iterdir() if "staging" in p.name]


def test_batteries_run_out_and_show_in_the_table(small, tmp_path, capsys):
    # 1.5 J at 0.5 W idle: every battery is empty after 3 s at most, within 2 s if moving
    out = tmp_path / "cmp"
    assert main(["compare", str(small), "--policies", "nearest", "--seeds", "2",
                 "--out", str(out), "--jobs", "1", "--seed-start", "4"]) == 0
    with open(out / "runs.csv", newline="") as fh:
        runs = list(csv.DictReader(fh))
    assert [r["seed"] for r in runs] == ["4", "5"]
    assert all(r["first_depletion"] != "" for r in runs)


@pytest.mark.parametrize(("args", "message"), [
    (["--policies", "paper,closest"], "unknown policy 'closest'"),
    (["--policies", "paper", "--set", "paper.weight=1"], "policy 'paper' has no option"),
    (["--policies", "paper", "--set", "weight=1"], "--set expects POLICY.OPTION=VALUE"),
    (["--policies", "paper", "--set", "nearest.x=1"], "options given for 'nearest'"),
    (["--policies", "paper,paper"], "policies must be distinct"),
])
def test_compare_errors_leave_earlier_results(small, tmp_path, capsys, args, message):
    out = tmp_path / "cmp"
    out.mkdir()
    (out / "compare.csv").write_text("earlier")
    assert main(["compare", str(small), "--out", str(out), "--jobs", "1", *args]) == 2
    import re

    assert re.search(message, capsys.readouterr().err)
    assert (out / "compare.csv").read_text() == "earlier"


def test_unknown_scenario(capsys):
    assert main(["compare", "paper-fig9", "--policies", "paper"]) == 2
    assert "unknown scenario 'paper-fig9'" in capsys.readouterr().err


def test_help_says_what_is_written(capsys):
    with pytest.raises(SystemExit):
        main(["compare", "--help"])
    text = capsys.readouterr().out
    assert "compare.csv" in text and "acmommt" in text and "--dask" in text


def test_parse_options_reads_yaml_values():
    assert parse_options(["energy.weight=0.5", "acmommt.step=null"]) == {
        "energy": {"weight": 0.5}, "acmommt": {"step": None}}
    with pytest.raises(ValueError, match="not valid YAML"):
        parse_options(["energy.weight=[1"])


@pytest.mark.parametrize(("args", "message"), [
    (["--seeds", "0"], "argument --seeds: expected an integer >= 1, got '0'"),
    (["--seed-start", "-1"], "argument --seed-start: expected an integer >= 0, got '-1'"),
    (["--confidence", "1.2"], r"argument --confidence: expected a number in \(0, 1\), got '1.2'"),
    (["--jobs", "zero"], "argument --jobs: expected an integer >= 1, got 'zero'"),
    (["--lifetime-level", "2"], r"argument --lifetime-level: expected a number in \(0, 1\]"),
])
def test_option_errors_name_the_option_and_echo_the_value(small, capsys, args, message):
    import re

    with pytest.raises(SystemExit) as info:
        main(["compare", str(small), "--policies", "paper", *args])
    assert info.value.code == 2
    assert re.search(message, capsys.readouterr().err)


def test_out_with_a_missing_parent_is_refused_and_creates_nothing(small, tmp_path, capsys):
    out = tmp_path / "typo" / "cmp"
    assert main(["compare", str(small), "--policies", "paper", "--seeds", "1", "--jobs", "1",
                 "--out", str(out)]) == 2
    assert f"--out {out}: the folder {out.parent} does not exist" in capsys.readouterr().err
    assert not (tmp_path / "typo").exists()


def test_identical_seeds_warn_live_progress_svg_and_no_empty_panel(tmp_path, capsys):
    # paper-fig4 has no randomness: the README's own compare example gave zero-width intervals
    scenario = yaml.safe_load(builtin_text("paper-fig4"))
    scenario["sim"] = {**scenario["sim"], "duration": 1.0}
    path = tmp_path / "fig4.yaml"
    path.write_text(yaml.safe_dump(scenario))
    out = tmp_path / "cmp"
    assert main(["compare", str(path), "--policies", "paper,nearest", "--seeds", "2",
                 "--jobs", "1", "--out", str(out), "--progress", "always",
                 "--figure-format", "svg"]) == 0
    err = capsys.readouterr().err
    assert "warning: all 2 seeds gave identical runs for" in err
    assert "zero width" in (out / "compare.md").read_text()
    # a live bar with an ETA: one update per finished run, with --jobs 1 too
    assert "1/4 runs" in err and "2/4 runs" in err and "ETA" in err
    svg = (out / "compare.svg").read_text()
    assert svg.startswith("<?xml") and (out / "tradeoff.svg").exists()
    # no battery runs out in 1 s: no "first depletion" panel
    assert "first depletion (s)</" not in svg.replace("\n", "")
    assert "not drawn (no value in any run): first depletion" in svg
