"""`frontview run` and `frontview scenarios`, called through frontview.cli.main."""

from __future__ import annotations

import io
import json
import shutil

import pytest
import yaml

from frontview.cli import main
from frontview.sim import Trace

SMALL = {
    "name": "small",
    "seed": 3,
    "sim": {"duration": 1.0, "dt": 0.05, "plan_dt": 0.25},
    "view": {"d_opt": 0.6, "sigma": 0.12},
    "robots": [{"position": [0.0, 0.6]}, {"position": [1.0, 0.0]}],
    "targets": [
        {
            "kind": "random_walk",
            "start": [0.0, 0.0],
            "speed": 0.05,
            "heading_deg": 90,
            "turn_std_deg": 30,
        }
    ],
}
OUTPUTS = ["evaluation.png", "metrics.json", "trace.npz", "trajectories.png"]


@pytest.fixture
def small(tmp_path):
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    return path


def test_run_writes_every_output(small, tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["run", str(small), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == OUTPUTS
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics) >= {
        "mean_evaluation",
        "coverage",
        "cameras_used_mean",
        "handoffs",
        "distance",
        "energy",
        "energy_max_share",
    }
    trace = Trace.load(out / "trace.npz")
    assert trace.meta["name"] == "small" and trace.meta["seed"] == 3
    assert (out / "trajectories.png").read_bytes()[:4] == b"\x89PNG"
    printed = capsys.readouterr().out
    assert "mean evaluation" in printed and f"wrote {out / 'trace.npz'}" in printed
    assert not [p for p in tmp_path.iterdir() if "staging" in p.name]


def test_seed_option_overrides_and_reproduces(small, tmp_path):
    for name, seed in (("a", "7"), ("b", "7"), ("c", "8")):
        assert main(["run", str(small), "--out", str(tmp_path / name), "--seed", seed]) == 0
    a, b, c = (Trace.load(tmp_path / n / "trace.npz") for n in "abc")
    assert a.equals(b) and a.meta["seed"] == 7
    assert not a.equals(c)


def test_default_out_folder_is_out_slash_name(small, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(small)]) == 0
    assert sorted(p.name for p in (tmp_path / "out" / "small").iterdir()) == OUTPUTS


def test_builtin_by_name(tmp_path):
    assert main(["run", "paper-fig4", "--out", str(tmp_path / "f4")]) == 0
    assert Trace.load(tmp_path / "f4" / "trace.npz").meta["source"] == "builtin:paper-fig4"


def test_failed_runs_leave_previous_results_intact(small, tmp_path, monkeypatch, capsys):
    out = tmp_path / "res"
    assert main(["run", str(small), "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({**SMALL, "view": {"d_opt": -1, "sigma": 0.1}}))
    assert main(["run", str(bad), "--out", str(out)]) == 2
    assert "view.d_opt: expected > 0" in capsys.readouterr().err
    # a failure while writing the outputs (after the trace is saved) changes nothing either

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr("frontview.plotting.evaluation.plot_evaluation", broken)
    # reported as an internal error (exit 1); with --debug the exception itself escapes
    assert main(["run", str(small), "--out", str(out), "--seed", "99"]) == 1
    assert "internal error" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    with pytest.raises(RuntimeError, match="disk full"):
        main(["--debug", "run", str(small), "--out", str(out), "--seed", "99"])
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml", "res", "small.yaml"]


def test_unknown_scenario_is_a_clean_error(capsys):
    assert main(["run", "paper-fig44"]) == 2
    assert "did you mean 'paper-fig4'?" in capsys.readouterr().err


def test_gif_animation(small, tmp_path):
    out = tmp_path / "anim"
    assert main(["run", str(small), "--out", str(out), "--animate", "gif"]) == 0
    assert (out / "animation.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")


@pytest.mark.skipif(shutil.which("ffmpeg") is not None, reason="ffmpeg is installed")
def test_mp4_without_ffmpeg_is_a_clean_error(small, tmp_path, capsys):
    assert main(["run", str(small), "--out", str(tmp_path / "m"), "--animate", "mp4"]) == 2
    assert "mp4 animations need ffmpeg on PATH" in capsys.readouterr().err
    assert not (tmp_path / "m").exists()


def test_progress_bar_appears_only_for_long_runs():
    from frontview.commands._common import FractionProgress

    stream = io.StringIO()
    bar = FractionProgress(stream, "sim", delay=0.0)
    bar(0.0)
    bar(0.5)
    bar(1.0)
    assert "sim: 100%" in stream.getvalue() and "ETA" in stream.getvalue()
    quiet = io.StringIO()
    short = FractionProgress(quiet, "sim", delay=3600.0)
    short(0.5)
    short(1.0)
    assert quiet.getvalue() == ""


def test_progress_always_writes_to_stderr(small, tmp_path, capsys):
    assert main(["run", str(small), "--out", str(tmp_path / "p"), "--progress", "always"]) == 0
    assert "100%" in capsys.readouterr().err


def test_scenarios_lists_and_shows(capsys):
    assert main(["scenarios"]) == 0
    listing = capsys.readouterr().out
    assert "paper-fig4" in listing and "paper-fig6" in listing and "8 robots" in listing
    assert main(["scenarios", "--show", "paper-fig6"]) == 0
    text = capsys.readouterr().out
    assert yaml.safe_load(text)["name"] == "paper-fig6"
    assert main(["scenarios", "--show", "nope"]) == 2


def test_help_says_what_is_written_where(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    text = capsys.readouterr().out
    assert "trace.npz" in text and "out/<scenario name>/" in text
