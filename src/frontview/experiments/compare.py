"""Policies side by side on one scenario: means over seeds with confidence intervals.

:func:`compare_policies` runs every policy on every seed (a
:class:`~frontview.experiments.sweep.SweepSpec` whose grid is the policies)
and :class:`Comparison` turns the runs into the table of ``frontview
compare``: per policy the mean evaluation, coverage, cameras used, largest
energy share, team lifetime and the time the first battery ran out (runs in
which none did are left out of that mean), each as ``mean [low, high]`` over
the seeds
(:func:`~frontview.experiments.stats.mean_ci`). Policies run on the same
seeds, so differences between two of them are paired
(:meth:`Comparison.difference`).
"""

from __future__ import annotations

import concurrent.futures as cf
import os
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..metrics import LIFETIME_LEVEL, LIFETIME_WINDOW
from ..policies.registry import split_policy_spec
from ..scenario.io import builtin_text, parse_yaml
from ..scenario.schema import parse_scenario
from .stats import Interval, mean_ci, paired_difference
from .sweep import IdenticalRunsWarning, SweepResult, SweepSpec, run_sweep
from .tables import markdown_table, write_table

__all__ = ["TABLE_METRICS", "Comparison", "compare_policies", "policy_grid", "scenario_document"]

TABLE_METRICS = (
    ("mean_evaluation", "mean evaluation"),
    ("coverage", "coverage"),
    ("cameras_used_mean", "cameras used"),
    ("energy_max_share", "energy max share"),
    ("lifetime", "lifetime (s)"),
    ("first_depletion", "first depletion (s)"),
)
"""The compared metrics and their column titles."""


def scenario_document(source: str | os.PathLike[str]) -> tuple[dict[str, Any], str]:
    """The YAML document and file label of a built-in scenario name or a scenario file.

    Raises
    ------
    ScenarioError
        For an unknown name or an invalid scenario.
    """
    path = Path(source)
    if path.is_file():
        doc = parse_yaml(path.read_text(encoding="utf-8"), file=str(path))
        label = str(path)
        doc.setdefault("name", path.stem)
    else:
        name = os.fspath(source)
        if name.endswith((".yaml", ".yml")) or os.sep in name:
            raise FileNotFoundError(f"no scenario file {name!r}")
        doc = parse_yaml(builtin_text(name), file=f"{name}.yaml")
        label = f"{name}.yaml"
    if not isinstance(doc, dict):
        raise ScenarioError(f"{label}: expected a mapping of keys to values")
    parse_scenario(doc, file=label)
    return doc, label


def policy_grid(
    policies: Sequence[str], options: Mapping[str, Mapping[str, Any]] | None = None,
    base: Any = None,
) -> list[dict[str, list[Any]]]:
    """One grid per policy: ``{"policy": [name], "policy.<option>": [value], ...}``.

    A policy is a name or ``NAME:KEY=VALUE[:KEY=VALUE...]``
    (:func:`frontview.policies.parse_policy_spec`), e.g.
    ``paper:assignment=energy``. Options of the base scenario's own ``policy``
    mapping are kept for that policy, under those of the spec and of ``options``.

    Raises
    ------
    PlanningError
        For an unknown policy or option name (listing the valid ones).

    Examples
    --------
    >>> policy_grid(["paper", "paper:assignment=energy"],
    ...             {"paper:assignment=energy": {"energy_weight": 0.2}})
    [{'policy': ['paper']}, {'policy': ['paper'], 'policy.assignment': ['energy'],
     'policy.energy_weight': [0.2]}]
    """
    from ..policies.registry import make_options

    if not policies:
        raise ScenarioError("give at least one policy")
    if len(set(policies)) != len(policies):
        raise ScenarioError(f"policies must be distinct, got {list(policies)}")
    extra = dict(options or {})
    for name in extra:
        if name not in policies:
            raise ScenarioError(f"options given for {name!r}, which is not among {list(policies)}")
    grids = []
    for text in policies:
        name, given = split_policy_spec(text)
        merged: dict[str, Any] = {}
        if isinstance(base, Mapping) and base.get("kind") == name:
            merged.update({k: v for k, v in base.items() if k != "kind"})
        merged.update(given)
        merged.update(extra.get(text, {}))
        make_options(name, merged)  # validates names and values now, not in a worker
        grid: dict[str, list[Any]] = {"policy": [name]}
        grid.update({f"policy.{k}": [v] for k, v in merged.items()})
        grids.append(grid)
    return grids


@dataclass(frozen=True)
class Comparison:
    """The runs of :func:`compare_policies` and the tables made from them.

    Attributes
    ----------
    result : SweepResult
        Every run (one grid point per policy).
    policies : tuple of str
    labels : tuple of str
        Each policy with its options, e.g. ``energy (weight=0.2)``.
    scenario : str
        The scenario's name.
    confidence : float
    method : str
        Interval method (:data:`frontview.experiments.stats.CI_METHODS`).
    """

    result: SweepResult
    policies: tuple[str, ...]
    labels: tuple[str, ...]
    scenario: str
    confidence: float = 0.95
    method: str = "t"

    @property
    def seeds(self) -> tuple[int, ...]:
        """The seeds every policy ran with."""
        return tuple(self.result.spec.seeds)

    def values(self, policy: str, metric: str) -> np.ndarray:
        """``metric`` of ``policy`` on every seed, in seed order."""
        return self.result.values(metric, self.policies.index(policy))

    def interval(self, policy: str, metric: str) -> Interval:
        """Mean and interval of ``metric`` for ``policy`` over the seeds."""
        return mean_ci(self.values(policy, metric), confidence=self.confidence,
                       method=self.method)

    def difference(self, a: str, b: str, metric: str) -> Interval:
        """Paired interval of ``metric(a) - metric(b)`` over the seeds."""
        return paired_difference(self.values(a, metric), self.values(b, metric),
                                 confidence=self.confidence, method=self.method)

    def rows(self) -> list[dict[str, Any]]:
        """One row per policy: ``policy``, ``label``, ``n``, ``censored`` and each metric's
        ``<metric>_mean``, ``<metric>_ci_low``, ``<metric>_ci_high``."""
        out = []
        for name, label in zip(self.policies, self.labels, strict=True):
            row: dict[str, Any] = {"policy": name, "label": label, "n": len(self.seeds)}
            for metric, _ in TABLE_METRICS:
                ci = self.interval(name, metric)
                row[f"{metric}_mean"] = ci.mean
                row[f"{metric}_ci_low"] = ci.low
                row[f"{metric}_ci_high"] = ci.high
            censored = self.values(name, "lifetime_censored")
            row["lifetime_censored_share"] = float(censored.mean()) if censored.size else 0.0
            out.append(row)
        return out

    def columns(self) -> tuple[str, ...]:
        """Columns of :meth:`rows` (the CSV)."""
        stats = tuple(f"{m}_{s}" for m, _ in TABLE_METRICS for s in ("mean", "ci_low", "ci_high"))
        return ("policy", "label", "n", *stats, "lifetime_censored_share")

    def table(self, *, digits: int = 3) -> tuple[list[str], list[list[str]]]:
        """Header and body of the printed table (``mean [low, high]`` cells)."""
        header = ["policy", *(title for _, title in TABLE_METRICS), "censored"]
        body = []
        for name, label in zip(self.policies, self.labels, strict=True):
            cells = [label]
            for metric, _ in TABLE_METRICS:
                d = 1 if metric in ("lifetime", "first_depletion") else digits
                ci = self.interval(name, metric)
                short = f" (n={ci.n})" if ci.n < len(self.seeds) else ""
                cells.append(ci.format(d) + short)
            censored = self.values(name, "lifetime_censored")
            cells.append(f"{int(censored.sum())}/{censored.size}")
            body.append(cells)
        return header, body

    def to_text(self) -> str:
        """The table as aligned plain text (what ``frontview compare`` prints)."""
        header, body = self.table()
        widths = [max(len(r[i]) for r in [header, *body]) for i in range(len(header))]
        lines = ["  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                           for i, (c, w) in enumerate(zip(row, widths, strict=True)))
                 for row in [header, *body]]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    @property
    def identical_policies(self) -> tuple[str, ...]:
        """Policies whose seeds all gave identical runs (zero-width intervals)."""
        return tuple(self.labels[i] for i in self.result.identical_points())

    def identical_note(self) -> str | None:
        """A warning sentence when some policy's seeds gave identical runs, else None."""
        same = self.identical_policies
        if not same:
            return None
        return (f"all {len(self.seeds)} seeds gave identical runs for {', '.join(same)}: "
                f"scenario {self.scenario} has no randomness there, so the intervals have "
                "zero width and more seeds add nothing (vary the scenario, e.g. random_walk "
                "targets, traffic or perception noise, or use a generator)")

    def note(self) -> str:
        """What the numbers are (seeds, interval, lifetime definition, identical seeds)."""
        spec = self.result.spec
        seeds = self.seeds
        span = f"{seeds[0]}..{seeds[-1]}" if seeds == tuple(range(seeds[0], seeds[-1] + 1)) \
            else ", ".join(map(str, seeds))
        how = ("Student-t interval" if self.method == "t" else "percentile bootstrap interval")
        return (
            f"Scenario {self.scenario}; {len(seeds)} seeds ({span}) per policy; cells are the "
            f"mean over seeds [{round(100 * self.confidence)}% {how}]. Lifetime: last time the "
            f"coverage averaged over a centred {spec.lifetime_window:g} s window is at least "
            f"{spec.lifetime_level:g}; 'censored' counts runs where the team outlived the run "
            "(their lifetime is the duration, a lower bound)."
        ) + (f" Warning: {same}." if (same := self.identical_note()) else "")

    def to_markdown(self) -> str:
        """A Markdown report: heading, table and note."""
        header, body = self.table()
        return (f"# Policy comparison: {self.scenario}\n\n{markdown_table(header, body)}\n\n"
                f"{self.note()}\n")

    def write_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`rows` as CSV, atomically."""
        return write_table(self.rows(), self.columns(), path)


def _label(name: str, point: Mapping[str, Any]) -> str:
    opts = [f"{k.removeprefix('policy.')}={v}" for k, v in point.items()
            if k.startswith("policy.")]
    return f"{name} ({', '.join(opts)})" if opts else name


def compare_policies(
    scenario: str | os.PathLike[str] | Mapping[str, Any] | None,
    policies: Sequence[str],
    *,
    seeds: Sequence[int] | int = 10,
    options: Mapping[str, Mapping[str, Any]] | None = None,
    generator: Mapping[str, Any] | None = None,
    executor: cf.Executor | None = None,
    max_workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    confidence: float = 0.95,
    method: str = "t",
    lifetime_level: float = LIFETIME_LEVEL,
    lifetime_window: float = LIFETIME_WINDOW,
) -> Comparison:
    """Run ``policies`` on ``scenario`` for every seed and tabulate them.

    Parameters
    ----------
    scenario : str, path, mapping or None
        A built-in name, a scenario file or a scenario document; None with
        ``generator``.
    policies : sequence of str
        Registered policy names (:func:`frontview.policies.policy_names`).
    seeds : int or sequence of int, optional
        A count (seeds 0..n-1) or the seeds; default 10.
    options : mapping, optional
        Policy options by policy name, e.g. ``{"energy": {"weight": 0.2}}``.
    generator : mapping, optional
        :class:`~frontview.experiments.GeneratorConfig` values: every seed
        generates its own scenario (the same for all policies).
    executor, max_workers, progress
        As for :func:`~frontview.experiments.sweep.run_sweep`.
    confidence : float, optional
        Default 0.95.
    method : {"t", "bootstrap"}, optional
        Default ``"t"``.
    lifetime_level, lifetime_window : float, optional
        Team lifetime options (:func:`frontview.metrics.team_lifetime`).

    Returns
    -------
    Comparison

    Warns
    -----
    IdenticalRunsWarning
        When every seed of some policy gave the same run (see
        :meth:`Comparison.identical_note`).

    Examples
    --------
    >>> from frontview.experiments import SerialExecutor
    >>> cmp = compare_policies("paper-fig4", ["paper", "nearest"], seeds=1,
    ...                        executor=SerialExecutor())
    >>> [row["policy"] for row in cmp.rows()], cmp.rows()[1]["cameras_used_mean_mean"]
    (['paper', 'nearest'], 2.0)
    """
    seed_list = tuple(range(seeds)) if isinstance(seeds, int) else tuple(seeds)
    if generator is not None and scenario is not None:
        raise ScenarioError("give a scenario or a generator, not both")
    if generator is not None:
        doc = None
        label = "generated"
        name = "generated scenarios"
        base_policy = generator.get("policy")
    else:
        if scenario is None:
            raise ScenarioError("give a scenario or a generator")
        if isinstance(scenario, Mapping):
            doc, label = dict(scenario), "<scenario>"
            parse_scenario(doc, file=label)
        else:
            doc, label = scenario_document(scenario)
        name = str(doc.get("name", label))
        base_policy = doc.get("policy")
    base = {"kind": base_policy} if isinstance(base_policy, str) else base_policy
    grids = policy_grid(policies, options, base)
    spec = SweepSpec(name=f"compare-{name}", scenario=doc, generator=generator, source=label,
                     grid=grids, seeds=seed_list, lifetime_level=lifetime_level,
                     lifetime_window=lifetime_window)
    result = run_sweep(spec, executor=executor, max_workers=max_workers, progress=progress,
                       warn_identical=False)
    labels = tuple(_label(p["policy"], p) for p in spec.points())
    cmp = Comparison(result=result, policies=tuple(policies), labels=labels, scenario=name,
                     confidence=confidence, method=method)
    note = cmp.identical_note()
    if note is not None:
        warnings.warn(f"compare {name}: {note}", IdenticalRunsWarning, stacklevel=2)
    return cmp

