"""`frontview view`, `frontview export` and `frontview run --view`."""

from __future__ import annotations

import pytest

from frontview.cli import main


@pytest.fixture()
def run_dir(fig6_trace, tmp_path):
    fig6_trace.save(tmp_path / "trace.npz")
    return tmp_path


def test_view_writes_replay_beside_trace(run_dir, capsys):
    assert main(["view", str(run_dir)]) == 0
    assert (run_dir / "replay.html").stat().st_size > 10_000
    assert "replay.html" in capsys.readouterr().out


def test_view_thins_on_request(run_dir, tmp_path, capsys):
    out = tmp_path / "small.html"
    assert main(["view", str(run_dir / "trace.npz"), "--out", str(out),
                 "--max-samples", "20"]) == 0
    assert "samples, every" in capsys.readouterr().out


def test_view_missing_trace(tmp_path, capsys):
    assert main(["view", str(tmp_path)]) == 2
    assert "no trace at" in capsys.readouterr().err


def test_export_mcap(run_dir, capsys):
    pytest.importorskip("foxglove")
    out = run_dir / "run.mcap"
    assert main(["export", str(run_dir), "--mcap", str(out), "--every", "5"]) == 0
    assert out.read_bytes()[:8] == b"\x89MCAP0\r\n"
    assert "plans" in capsys.readouterr().out


def test_run_view(tmp_path, capsys):
    assert main(["run", "paper-fig6", "--out", str(tmp_path / "r"), "--view",
                 "--progress", "never"]) == 0
    assert (tmp_path / "r" / "replay.html").is_file()
    assert "replay.html" in capsys.readouterr().out
