"""`frontview sweep`, called through frontview.cli.main, locally and on a loopback Dask cluster."""

from __future__ import annotations

import csv

import distributed
import pytest
import yaml

from frontview.cli import main
from frontview.experiments.tables import has_parquet

SPEC = {
    "name": "tiny",
    "scenario": "paper-fig4",
    "seeds": 2,
    "grid": [{"sim.duration": [2.0], "policy": ["paper", "static"]},
             {"sim.duration": [2.0], "policy": ["paper"], "policy.assignment": ["energy"],
              "policy.energy_weight": [0.1, 1.0]}],
    "metrics": ["mean_evaluation", "coverage", "lifetime", "energy_total"],
}


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(SPEC))
    return path


def read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_sweep_writes_runs_and_summary(spec, tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["sweep", str(spec), "--out", str(out), "--jobs", "1", "--format", "csv",
                 "--progress", "always"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["runs.csv", "summary.csv", "summary.md"]
    runs = read(out / "runs.csv")
    assert [(r["policy"], r["policy.energy_weight"], r["seed"]) for r in runs] == [
        ("paper", "", "0"), ("paper", "", "1"), ("static", "", "0"), ("static", "", "1"),
        ("paper", "0.1", "0"), ("paper", "0.1", "1"), ("paper", "1.0", "0"),
        ("paper", "1.0", "1")]
    summary = read(out / "summary.csv")
    assert len(summary) == 4 and summary[0]["n"] == "2"
    mean = sum(float(r["coverage"]) for r in runs[:2]) / 2
    assert float(summary[0]["coverage_mean"]) == pytest.approx(mean)
    captured = capsys.readouterr()
    assert "| policy | sim.duration | policy.assignment | policy.energy_weight |" in captured.out
    assert "8/8 runs" in captured.err  # the progress bar
    assert "tiny" in (out / "summary.md").read_text()


def test_sweep_on_a_dask_cluster_matches_the_local_run(spec, tmp_path):
    assert main(["sweep", str(spec), "--out", str(tmp_path / "local"), "--format", "csv",
                 "--jobs", "2"]) == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  host="127.0.0.1", protocol="tcp",
                                  dashboard_address=None) as cluster:
        assert main(["sweep", str(spec), "--out", str(tmp_path / "dask"), "--format", "csv",
                     "--dask", cluster.scheduler_address]) == 0
    assert read(tmp_path / "dask" / "runs.csv") == read(tmp_path / "local" / "runs.csv")


def test_default_out_and_formats(spec, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", str(spec), "--jobs", "1"]) == 0
    names = sorted(p.name for p in (tmp_path / "out" / "sweep-tiny").iterdir())
    extra = ["runs.parquet", "summary.parquet"] if has_parquet() else []
    assert names == sorted(["runs.csv", "summary.csv", "summary.md", *extra])


@pytest.mark.parametrize(("data", "args", "message"), [
    ({**SPEC, "grid": {"policy": ["closest"]}}, [], "policy: expected one of acmommt"),
    ({**SPEC, "seed": 1}, [], "seed: unknown key; did you mean 'seeds'"),
    (SPEC, ["--dask", "tcp://127.0.0.1:1", "--dask-timeout", "0.5"],
     "could not connect to the Dask scheduler at tcp://127.0.0.1:1"),
])
def test_sweep_errors(tmp_path, capsys, data, args, message):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), *args]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_missing_spec_and_parquet_without_pyarrow(tmp_path, capsys):
    assert main(["sweep", str(tmp_path / "none.yaml")]) == 2
    assert "no sweep spec file" in capsys.readouterr().err
    if not has_parquet():
        path = tmp_path / "s.yaml"
        path.write_text(yaml.safe_dump(SPEC))
        assert main(["sweep", str(path), "--format", "parquet"]) == 2
        assert "needs pyarrow" in capsys.readouterr().err


FIG4_ONLY = {"name": "still", "scenario": "paper-fig4", "seeds": 2,
             "grid": {"sim.duration": [1.0], "policy": ["nearest"]},
             "metrics": ["coverage"]}


def test_identical_seeds_warn_on_stderr_and_in_the_summary(tmp_path, capsys):
    path = tmp_path / "still.yaml"
    path.write_text(yaml.safe_dump(FIG4_ONLY))
    out = tmp_path / "res"
    assert main(["sweep", str(path), "--out", str(out), "--jobs", "1", "--format", "csv",
                 "--progress", "always"]) == 0
    err = capsys.readouterr().err
    assert "frontview sweep: warning: all 2 seeds gave identical runs" in err
    assert "1/2 runs" in err and "ETA" in err  # live, with --jobs 1
    assert "**Warning**: all 2 seeds gave identical runs" in (out / "summary.md").read_text()


def test_sweep_option_errors_and_out_parents(tmp_path, capsys):
    path = tmp_path / "still.yaml"
    path.write_text(yaml.safe_dump(FIG4_ONLY))
    with pytest.raises(SystemExit):
        main(["sweep", str(path), "--jobs", "0"])
    assert "argument --jobs: expected an integer >= 1, got '0'" in capsys.readouterr().err
    out = tmp_path / "no" / "such" / "res"
    assert main(["sweep", str(path), "--out", str(out), "--jobs", "1"]) == 2
    assert "the folder" in capsys.readouterr().err and not (tmp_path / "no").exists()
