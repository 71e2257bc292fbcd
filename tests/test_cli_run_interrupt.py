"""Interrupted and killed ``frontview run``: old or new complete outputs, no stray folder.

Issue 18, part 4. Real subprocesses: a SIGKILL at several moments of a run that
replaces earlier results, then SIGINT and SIGTERM, which must stop cleanly.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from frontview._io import remove_stale_staging, staged_folder
from frontview.scenario import builtin_text

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")


def _cmd(scenario: Path, out: Path) -> list[str]:
    return [sys.executable, "-m", "frontview", "run", str(scenario), "--out", str(out),
            "--progress", "never"]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    src = str(Path(__import__("frontview").__file__).parents[1])
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    env["MPLBACKEND"] = "Agg"
    return env


def _digest(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def _scenario(tmp_path: Path, name: str, duration: float) -> Path:
    data = yaml.safe_load(builtin_text("paper-fig4"))
    data["sim"]["duration"] = duration
    data["name"] = name
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def _stray(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".staging." in p.name)


def test_sigkill_while_writing_leaves_old_or_new_outputs(tmp_path):
    old_sc, new_sc = _scenario(tmp_path, "old", 3.0), _scenario(tmp_path, "new", 4.0)
    runs = tmp_path / "runs"
    runs.mkdir()
    ref_new = runs / "ref-new"
    started = time.perf_counter()
    subprocess.run(_cmd(new_sc, ref_new), check=True, env=_env(), capture_output=True)
    full = time.perf_counter() - started
    out = runs / "out"
    subprocess.run(_cmd(old_sc, out), check=True, env=_env(), capture_output=True)
    old, new = _digest(out), _digest(ref_new)
    assert old != new and set(old) == set(new)
    # kills spread over the second half of a run: simulation, plots, the swap
    for fraction in (0.55, 0.7, 0.8, 0.88, 0.94, 0.98):
        proc = subprocess.Popen(_cmd(new_sc, out), env=_env(), stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(full * fraction)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        now = _digest(out)
        assert now in (old, new), f"mixed outputs after a kill at {fraction:.2f} of a run"
        if now == new:  # start again from the old results for the next kill
            subprocess.run(_cmd(old_sc, out), check=True, env=_env(), capture_output=True)
    # the next complete run removes whatever staging folder a kill left
    subprocess.run(_cmd(new_sc, out), check=True, env=_env(), capture_output=True)
    assert _digest(out) == new
    assert _stray(runs) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_sigint_and_sigterm_stop_cleanly(tmp_path, sig):
    sc = _scenario(tmp_path, "long", 400.0)  # long enough to be interrupted mid-run
    out = tmp_path / "out"
    out.mkdir()
    (out / "metrics.json").write_text("old\n")
    proc = subprocess.Popen([*_cmd(sc, out)[:-1], "always"], env=_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = proc.stderr.read(1)  # the progress bar: the run is under way
    time.sleep(0.5)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    err = first + err
    assert proc.returncode == 128 + sig, err
    assert "Traceback" not in err
    assert err.endswith(f"frontview run: interrupted by {signal.Signals(sig).name}; partial "
                        "outputs discarded, earlier results left as they were\n"), err
    assert (out / "metrics.json").read_text() == "old\n"
    assert _stray(tmp_path) == []


def test_staged_folder_swaps_keeps_other_files_and_follows_umask(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "a.txt").write_text("old a")
    (out / "notes.txt").write_text("mine")
    stale = tmp_path / ".out.staging.999999999.abcd"  # a pid that cannot be alive
    stale.mkdir()
    legacy = tmp_path / ".out.staging.x1y2z3"
    legacy.mkdir()
    with staged_folder(out) as staging:
        assert not stale.exists() and not legacy.exists()
        (staging / "a.txt").write_text("new a")
    assert (out / "a.txt").read_text() == "new a"
    assert (out / "notes.txt").read_text() == "mine"
    assert _stray(tmp_path) == []
    mode = out.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    assert mode == 0o777 & ~umask


def test_a_live_runs_staging_folder_is_kept(tmp_path):
    live = tmp_path / f".out.staging.{os.getppid()}.abcd"
    live.mkdir()
    assert remove_stale_staging(tmp_path / "out") == []
    assert live.exists()


def test_failure_inside_the_staged_folder_leaves_out_untouched(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "a.txt").write_text("old")
    with pytest.raises(RuntimeError, match="boom"), staged_folder(out) as staging:
        (staging / "a.txt").write_text("half")
        raise RuntimeError("boom")
    assert (out / "a.txt").read_text() == "old"
    assert _stray(tmp_path) == []
