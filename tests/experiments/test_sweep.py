"""Sweeps: overrides, spec validation and files, running on executors, writing tables."""

from __future__ import annotations

import csv
import math
import re

import numpy as np
import pytest
import yaml

from frontview.errors import ScenarioError
from frontview.experiments import sweep as sweep_mod
from frontview.experiments.sweep import (
    METRIC_COLUMNS,
    SerialExecutor,
    SweepSpec,
    apply_overrides,
    load_sweep_spec,
    metric_row,
    parse_sweep_spec,
    run_sweep,
)
from frontview.experiments.tables import has_parquet
from frontview.metrics import compute_metrics
from frontview.scenario import parse_scenario, parse_yaml, simulate
from frontview.scenario.io import builtin_text

FIG4 = parse_yaml(builtin_text("paper-fig4"), file="paper-fig4.yaml")


def small_spec(**kwargs):
    base = {"scenario": FIG4, "grid": [{"sim.duration": [2.0], "policy": ["paper", "nearest"]}],
            "seeds": [0, 1], "metrics": ["mean_evaluation", "coverage", "lifetime"]}
    return SweepSpec(**{**base, **kwargs})


def test_apply_overrides_paths():
    doc = {"robots": [{"position": [0, 0]}, {"position": [1, 1]}], "policy": "paper"}
    apply_overrides(doc, {"robots.1.max_speed": 0.3, "robot_defaults.battery.capacity": 40,
                          "policy.weight": 0.1, "policy": "energy"})
    assert doc["robots"][1] == {"position": [1, 1], "max_speed": 0.3}
    assert doc["robot_defaults"] == {"battery": {"capacity": 40}}
    assert doc["policy"] == {"kind": "energy", "weight": 0.1}


@pytest.mark.parametrize(("overrides", "match"), [
    ({"name.x": 1}, r"grid key 'name.x': name is not a mapping"),
    ({"robots.5.max_speed": 1}, r"robots.5 is not an index of the list"),
    ({"robots.x": 1}, r"grid key 'robots.x': x is not an index of the list"),
])
def test_apply_overrides_errors(overrides, match):
    with pytest.raises(ScenarioError, match=match):
        apply_overrides({"name": "n", "robots": [{}]}, overrides)


def test_points_and_tasks_are_ordered():
    spec = SweepSpec(scenario=FIG4, grid=[{"a.x": [1, 2], "b": ["p", "q"]}, {"c": [0]}],
                     seeds=[3, 4])
    assert spec.points() == [{"a.x": 1, "b": "p"}, {"a.x": 1, "b": "q"}, {"a.x": 2, "b": "p"},
                             {"a.x": 2, "b": "q"}, {"c": 0}]
    tasks = spec.tasks()
    assert [(t.index, t.point_index, t.seed) for t in tasks[:3]] == [(0, 0, 3), (1, 0, 4),
                                                                     (2, 1, 3)]
    assert len(tasks) == 10


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"generator": {}}, "give exactly one of `scenario` and `generator`"),
    ({"grid": [{"seed": [1]}]}, r"grid\[0\].seed: seeds are set by `seeds`"),
    ({"grid": [{"x": []}]}, r"grid\[0\].x: expected a non-empty list of values, found \[\]"),
    ({"grid": [{"generator.n_targets": [2]}]}, "generator.\\* keys need a `generator` base"),
    ({"seeds": [1, 1]}, r"seeds: expected distinct integers >= 0, found \[1, 1\]"),
    ({"seeds": [-1]}, "seeds: expected distinct integers >= 0"),
    ({"metrics": ["speed"]}, r"metrics: expected names from mean_evaluation.*found \['speed'\]"),
])
def test_spec_validation(kwargs, match):
    with pytest.raises(ScenarioError, match=match):
        SweepSpec(**{"scenario": FIG4, **kwargs})


def test_validate_checks_every_point_before_running():
    spec = small_spec(grid=[{"policy": ["paper", "closest"]}])
    with pytest.raises(ScenarioError, match=r"\[policy=closest\]: policy: expected one of"):
        run_sweep(spec, executor=SerialExecutor())
    bad = small_spec(grid=[{"policy": ["acmommt"], "policy.too_close": [9.0]}])
    with pytest.raises(ScenarioError, match="policy: AcmommtPolicy needs"):
        bad.validate()


def test_serial_run_matches_a_direct_simulation():
    spec = small_spec()
    calls = []
    result = run_sweep(spec, executor=SerialExecutor(), progress=lambda d, t: calls.append((d, t)))
    assert calls == [(0, 4), (1, 4), (2, 4), (3, 4), (4, 4)]
    assert [(r["policy"], r["seed"]) for r in result.rows] == [
        ("paper", 0), ("paper", 1), ("nearest", 0), ("nearest", 1)]
    # reference: the same document built by hand, simulated and measured directly
    doc = dict(FIG4, seed=1, policy="nearest", sim={**FIG4["sim"], "duration": 2.0})
    m = compute_metrics(simulate(parse_scenario(doc, file="ref.yaml"), seed=1))
    row = result.rows[3]
    assert row["mean_evaluation"] == m.mean_evaluation and row["lifetime"] == m.lifetime
    assert result.columns == ("run", "point", "sim.duration", "policy", "seed",
                              "mean_evaluation", "coverage", "lifetime")
    assert run_sweep(spec, executor=SerialExecutor()).rows == result.rows  # deterministic


def test_generator_sweeps_make_one_scenario_per_seed():
    spec = SweepSpec(generator={"n_cameras": 3, "n_targets": 2, "duration": 2.0},
                     grid=[{"generator.n_targets": [1, 2]}], seeds=[0, 1],
                     metrics=["coverage"])
    assert spec.document({"generator.n_targets": 1}, 0)["robots"] != \
        spec.document({"generator.n_targets": 1}, 1)["robots"]
    assert len(spec.document({"generator.n_targets": 1}, 0)["targets"]) == 1
    rows = run_sweep(spec, executor=SerialExecutor()).rows
    assert [r["generator.n_targets"] for r in rows] == [1, 1, 2, 2]
    with pytest.raises(ScenarioError, match=r"generator: GeneratorConfig\.n_targets must be"):
        spec.document({"generator.n_targets": 0}, 0)


def test_a_failing_run_names_itself(monkeypatch):
    real = sweep_mod.simulate

    def flaky(scenario, *, seed):
        if seed == 1:
            raise RuntimeError("battery fire")
        return real(scenario, seed=seed)

    monkeypatch.setattr(sweep_mod, "simulate", flaky)
    with pytest.raises(RuntimeError, match="battery fire") as info:
        run_sweep(small_spec(), executor=SerialExecutor())
    # runs 1 and 3 both fail (seed 1); whichever is collected first is reported
    assert re.fullmatch(r"in sweep run [13] \(point \{'sim.duration': 2.0, 'policy': "
                        r"'(paper|nearest)'\}, seed 1\)", info.value.__notes__[0])


def test_summary_and_files(tmp_path):
    result = run_sweep(small_spec(), executor=SerialExecutor())
    summary = result.summary()
    assert [s["policy"] for s in summary] == ["paper", "nearest"]
    ev = result.values("mean_evaluation", 1)
    assert summary[1]["mean_evaluation_mean"] == pytest.approx(ev.mean())
    half = 12.706204736174698 * ev.std(ddof=1) / math.sqrt(2)  # t_{0.975, 1}
    assert summary[1]["mean_evaluation_ci_high"] == pytest.approx(ev.mean() + half)
    paths = result.write(tmp_path, formats=["csv"])
    assert sorted(p.name for p in paths) == ["runs.csv", "summary.csv"]
    with open(tmp_path / "runs.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["coverage"]) for r in rows] == [r["coverage"] for r in result.rows]
    assert rows[0]["policy"] == "paper" and rows[0]["sim.duration"] == "2.0"


def test_parquet_tables(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    result = run_sweep(small_spec(), executor=SerialExecutor())
    result.write(tmp_path, formats=["parquet"])
    table = pq.read_table(tmp_path / "runs.parquet").to_pylist()
    assert table == [dict(r) for r in result.rows]


def test_default_formats_follow_pyarrow(tmp_path):
    result = run_sweep(small_spec(seeds=[0]), executor=SerialExecutor())
    names = sorted(p.name for p in result.write(tmp_path))
    expect = ["runs.csv", "summary.csv"] + (["runs.parquet", "summary.parquet"]
                                            if has_parquet() else [])
    assert names == sorted(expect)


def test_metric_row_covers_every_column():
    trace = simulate(parse_scenario(dict(FIG4, sim={**FIG4["sim"], "duration": 1.0}),
                                    file="f.yaml"), seed=0)
    row = metric_row(compute_metrics(trace))
    assert set(row) == set(METRIC_COLUMNS)
    assert row["first_depletion"] is None  # no battery ran out


def test_spec_files(tmp_path):
    scen = tmp_path / "sc" / "mine.yaml"
    scen.parent.mkdir()
    scen.write_text(yaml.safe_dump(dict(FIG4, name="mine")))
    spec_file = scen.parent / "s.yaml"
    spec_file.write_text(yaml.safe_dump({
        "name": "demo", "scenario": "mine.yaml", "seeds": {"start": 5, "count": 2},
        "grid": {"policy": ["paper"]}, "metrics": ["coverage"],
        "lifetime": {"level": 0.6, "window": 4},
    }))
    spec = load_sweep_spec(spec_file)
    assert (spec.name, spec.seeds, spec.scenario["name"]) == ("demo", (5, 6), "mine")
    assert (spec.lifetime_level, spec.lifetime_window) == (0.6, 4.0)
    assert parse_sweep_spec({"scenario": "paper-fig6", "seeds": 3}, file="x.yaml").seeds == \
        (0, 1, 2)
    inline = parse_sweep_spec({"scenario": FIG4, "seeds": [4, 2]}, file="x.yaml")
    assert inline.seeds == (4, 2) and inline.points() == [{}]
    gen = parse_sweep_spec({"generator": {"n_cameras": 2}}, file="x.yaml")
    assert gen.generator == {"n_cameras": 2}


@pytest.mark.parametrize(("data", "match"), [
    ({"scenario": "paper-fig4", "seed": 3}, r"x.yaml: seed: unknown key; did you mean 'seeds'"),
    ({"scenario": "nowhere"}, r"scenario: expected a scenario file or a built-in name"),
    ({"scenario": 3}, r"scenario: expected a scenario file, a built-in name or a scenario"),
    ({"generator": {"cameras": 2}}, r"generator: GeneratorConfig has no field"),
    ({"scenario": "paper-fig4", "seeds": 0}, r"seeds: expected a count >= 1"),
    ({"scenario": "paper-fig4", "seeds": {"count": 0}}, r"seeds: expected start >= 0 and"),
    ({"scenario": "paper-fig4", "grid": 3}, r"grid: expected a mapping of key -> values"),
    ({"scenario": "paper-fig4", "metrics": "coverage"}, r"metrics: expected a list"),
    ({"scenario": "paper-fig4", "lifetime": {"level": 2}}, r"lifetime.level: expected a number"),
    ({"scenario": "paper-fig4", "lifetime": {"size": 2}}, r"lifetime.size: unknown key"),
])
def test_spec_file_errors(data, match):
    with pytest.raises(ScenarioError, match=match):
        parse_sweep_spec(data, file="x.yaml")


def test_missing_spec_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no sweep spec file"):
        load_sweep_spec(tmp_path / "none.yaml")


def test_serial_executor_delivers_exceptions():
    fut = SerialExecutor().submit(lambda: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        fut.result()
    assert np.isfinite(SerialExecutor().submit(math.sqrt, 4.0).result())


def test_serial_progress_is_live():
    # with SerialExecutor every run is reported as it finishes, not all at the end
    spec = small_spec()
    finished = []
    real = sweep_mod.run_task

    def counting(task):
        row = real(task)
        finished.append(task.index)
        return row

    seen = []
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sweep_mod, "run_task", counting)
        run_sweep(spec, executor=SerialExecutor(),
                  progress=lambda d, t: seen.append((d, len(finished))))
    assert seen == [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4)]


def test_identical_seeds_are_found_and_warned():
    spec = small_spec()  # paper-fig4: no randomness, so both seeds of each point agree
    with pytest.warns(sweep_mod.IdenticalRunsWarning, match="all 2 seeds gave identical runs"):
        result = run_sweep(spec, executor=SerialExecutor())
    assert result.identical_points() == [0, 1]
    assert "policy=paper" in result.identical_note()
    single = run_sweep(small_spec(seeds=[0]), executor=SerialExecutor())
    assert single.identical_points() == [] and single.identical_note() is None
