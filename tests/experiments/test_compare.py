"""compare_policies and its tables and plots, in-process."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import yaml
from matplotlib.figure import Figure

from frontview.errors import PlanningError, ScenarioError
from frontview.experiments import SerialExecutor, compare_policies, paired_difference
from frontview.experiments.compare import TABLE_METRICS, policy_grid
from frontview.experiments.plots import plot_comparison, plot_tradeoff, plotted_metrics
from frontview.experiments.sweep import IdenticalRunsWarning
from frontview.scenario.io import builtin_text

GEN = {"n_cameras": 3, "n_targets": 2, "duration": 3.0, "battery_capacity": 1.0,
       "idle_power": 0.2}


@pytest.fixture(scope="module")
def cmp():
    return compare_policies(None, ["paper", "nearest", "acmommt"], seeds=[3, 4], generator=GEN,
                            options={"acmommt": {"step": 0.1}}, executor=SerialExecutor())


def test_rows_are_the_runs_means(cmp):
    assert cmp.labels == ("paper", "nearest", "acmommt (step=0.1)")
    assert cmp.seeds == (3, 4)
    row = cmp.rows()[1]
    ev = cmp.values("nearest", "mean_evaluation")
    assert ev.size == 2 and row["mean_evaluation_mean"] == pytest.approx(ev.mean())
    assert row["n"] == 2 and set(cmp.columns()) >= set(row)
    diff = cmp.difference("nearest", "paper", "coverage")
    ref = paired_difference(cmp.values("nearest", "coverage"), cmp.values("paper", "coverage"))
    assert (diff.mean, diff.low) == (ref.mean, ref.low)


def test_text_and_markdown(cmp):
    text = cmp.to_text().splitlines()
    assert text[0].startswith("policy") and set(text[1]) <= {"-", " "}
    assert len({len(line) for line in text}) == 1  # aligned columns
    md = cmp.to_markdown()
    assert md.startswith("# Policy comparison: generated scenarios")
    assert "| acmommt (step=0.1) |" in md and "2 seeds (3..4)" in md


def test_first_depletion_cell_shows_missing_runs():
    # batteries that never run out: no run has a first depletion
    big = compare_policies(None, ["nearest"], seeds=[0, 1], executor=SerialExecutor(),
                           generator={**GEN, "battery_capacity": 1e6})
    header, body = big.table()
    assert body[0][header.index("first depletion (s)")] == "n/a (n=0)"
    assert math.isnan(big.rows()[0]["first_depletion_mean"])


def test_plots(cmp):
    fig = Figure()
    art = plot_comparison(cmp, axes=list(fig.subplots(1, len(TABLE_METRICS))),
                          metrics=[m for m, _ in TABLE_METRICS])
    assert len(art["bars"]) == len(TABLE_METRICS)
    assert all(len(b) == 3 for b in art["bars"])
    heights = [bar.get_height() for bar in art["bars"][0]]
    np.testing.assert_allclose(heights, [cmp.interval(p, "mean_evaluation").mean
                                         for p in cmp.policies])
    with pytest.raises(ValueError, match=r"axes must hold 6 Axes \(one per metric"):
        plot_comparison(cmp, axes=[fig.add_subplot()])
    tr = plot_tradeoff(cmp, ax=Figure().add_subplot())
    assert [t.get_text() for t in tr["ax"].get_legend().get_texts()] == list(cmp.labels)


def test_policy_grid_keeps_the_scenarios_options():
    base = {"kind": "paper", "assignment": "energy", "energy_weight": 0.1}
    grid = policy_grid(["paper", "nearest"], {"paper": {"energy_weight": 0.3}}, base=base)
    assert grid == [{"policy": ["paper"], "policy.assignment": ["energy"],
                     "policy.energy_weight": [0.3]}, {"policy": ["nearest"]}]
    assert policy_grid(["paper"], None, base) == [
        {"policy": ["paper"], "policy.assignment": ["energy"], "policy.energy_weight": [0.1]}]
    # a spec's own options sit over the base's
    assert policy_grid(["paper:energy_weight=0.5"], None, base) == [
        {"policy": ["paper"], "policy.assignment": ["energy"], "policy.energy_weight": [0.5]}]


@pytest.mark.parametrize(("call", "error", "match"), [
    (lambda: policy_grid([], None), ScenarioError, "give at least one policy"),
    (lambda: policy_grid(["static"], {"static": {"draws": -1}}), PlanningError,
     "StaticOptions.draws must be an int >= 1"),
    (lambda: compare_policies("paper-fig4", ["paper"], generator=GEN), ScenarioError,
     "not both"),
    (lambda: compare_policies(None, ["paper"]), ScenarioError, "give a scenario or a generator"),
    (lambda: compare_policies("missing.yaml", ["paper"]), FileNotFoundError,
     "no scenario file 'missing.yaml'"),
])
def test_errors(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_no_empty_first_depletion_panel():
    # batteries that never run out: no run has a first depletion, so no panel for it
    big = compare_policies(None, ["nearest", "paper"], seeds=[0, 1], executor=SerialExecutor(),
                           generator={**GEN, "battery_capacity": 1e6, "duration": 1.0})
    shown = [m for m, _ in plotted_metrics(big)]
    assert "first_depletion" not in shown and len(shown) == len(TABLE_METRICS) - 1
    art = plot_comparison(big)
    assert art["metrics"] == shown and len(art["axes"]) == len(shown)
    assert "not drawn (no value in any run): first depletion" in \
        art["axes"][0].figure.get_suptitle()
    assert all(len(ax.patches) == 2 for ax in art["axes"])  # every panel has its bars


def test_identical_seeds_warn_and_say_so_in_the_note():
    # paper-fig4 has no randomness: every seed gives the same run
    doc = {**yaml.safe_load(builtin_text("paper-fig4"))}
    doc["sim"] = {**doc["sim"], "duration": 1.0}
    with pytest.warns(IdenticalRunsWarning, match="all 3 seeds gave identical runs for nearest"):
        same = compare_policies(doc, ["nearest"], seeds=3, executor=SerialExecutor())
    assert same.identical_policies == ("nearest",)
    assert same.interval("nearest", "coverage").low == same.interval("nearest", "coverage").high
    assert "Warning: all 3 seeds gave identical runs" in same.note()
    assert "zero width" in same.to_markdown()
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdenticalRunsWarning)  # random targets: no warning
        varied = compare_policies(None, ["nearest"], seeds=[0, 1], executor=SerialExecutor(),
                                  generator={**GEN, "duration": 1.0})
    assert varied.identical_policies == () and "Warning" not in varied.note()
