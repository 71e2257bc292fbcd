"""A versioned benchmark suite of generated scenarios: :data:`SUITES`, :func:`run_suite`.

A suite is a named, frozen list of :class:`SuiteMember`: a generator
configuration (:class:`~frontview.experiments.GeneratorConfig`), its seeds and
tags (``open``/``world``, ``few``/``crowded``, ``slow``/``fast``,
``battery``). A suite's name carries its version (``v1``); a member is
never changed once released, a new version is added instead, so numbers
measured on ``v1`` stay comparable. ``v2`` has ``v1``'s members with the
``pursuit`` tracking controller
(:class:`~frontview.controllers.PursuitController`) instead of ``kanayama``:
on the open-plane members it closes the gap that Kanayama's law leaves when
a goal swings sideways (its steering scales with the goal's speed). In a
world the navigator drives the robots, so there ``v2`` runs as ``v1`` does.
``v3`` has ``v2``'s members with ``personal_space: 0.5`` (m, half a step short
of the generated ``d_opt`` of 0.6 m): the targets start outside every robot's
clearance and are moving obstacles to the robots; its report's last column,
the least robot-target distance over all seeds, says whether the clearance
held in every run.

:func:`run_suite` runs every policy on every member
(:func:`~frontview.experiments.compare.compare_policies`: the same generated
scenario per seed for all policies, so differences are paired) and
:class:`SuiteReport` tabulates them: per member the mean evaluation,
efficiency, handoffs per target per minute, cameras used, total energy,
team lifetime, first depletion and the robots that came inside the
clearance (:func:`~frontview.metrics.clearance_breaches`; ``-`` without
personal space) as ``mean [95% interval]``, the least
robot-target distance over all seeds (:data:`CLOSEST`), paired
differences against the first policy, and a Pareto view (policies that no
other policy beats on mean evaluation and on cameras used, or on mean
evaluation and on energy); :meth:`SuiteReport.run_rows` gives every run's own
metrics (which seed came inside the clearance, and for how long).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError
from .compare import Comparison, compare_policies
from .generator import GeneratorConfig
from .tables import markdown_table, write_table

__all__ = ["CLOSEST", "RUN_METRICS", "SUITES", "SUITE_METRICS", "SuiteMember", "SuiteReport",
           "pareto_front", "run_suite", "suite_names"]


@dataclass(frozen=True)
class SuiteMember:
    """One scenario family of a suite.

    Attributes
    ----------
    name : str
    generator : dict
        :class:`GeneratorConfig` values.
    seeds : int
        Seeds 0..seeds-1 (each generates its own scenario).
    tags : tuple of str
    """

    name: str
    generator: dict[str, Any]
    seeds: int
    tags: tuple[str, ...] = field(default=())

    def config(self) -> GeneratorConfig:
        """The validated generator configuration."""
        return GeneratorConfig.from_dict(dict(self.generator))


_BATTERY = {"battery_capacity": 150.0, "idle_power": 0.5, "sleep_power": 0.05}

_V1 = (
    SuiteMember("open-few-slow", {"n_cameras": 6, "n_targets": 3, "duration": 60.0}, 5,
                ("open", "few", "slow")),
    SuiteMember("open-few-fast", {"n_cameras": 6, "n_targets": 3, "duration": 60.0,
                                  "target_speed": [0.12, 0.18]}, 5,
                ("open", "few", "fast")),
    SuiteMember("open-crowded", {"n_cameras": 200, "n_targets": 100, "arena": [12.0, 12.0],
                                 "duration": 60.0}, 3, ("open", "crowded", "slow")),
    SuiteMember("world-few", {"n_cameras": 6, "n_targets": 3, "n_obstacles": 3,
                              "world": True, "duration": 60.0}, 3, ("world", "few", "slow")),
    SuiteMember("world-crowded", {"n_cameras": 40, "n_targets": 20, "n_obstacles": 4,
                                  "arena": [8.0, 8.0], "world": True, "duration": 40.0}, 2,
                ("world", "crowded", "slow")),
    SuiteMember("battery-open", {"n_cameras": 12, "n_targets": 6, "arena": [6.0, 6.0],
                                 "duration": 400.0, **_BATTERY}, 20,
                ("open", "few", "slow", "battery")),
)

SUITES: dict[str, tuple[SuiteMember, ...]] = {
    "v1": _V1,
    # v1's members, robots driven by the pursuit controller (see the module docstring)
    "v2": tuple(SuiteMember(m.name, {**m.generator, "controller": "pursuit"}, m.seeds, m.tags)
                for m in _V1),
}
# v2's members with a personal space of 0.5 m (see the module docstring)
SUITES["v3"] = tuple(SuiteMember(m.name, {**m.generator, "personal_space": 0.5}, m.seeds, m.tags)
                     for m in SUITES["v2"])
"""The released suites by name (the name is the version)."""

SUITE_METRICS = (
    ("mean_evaluation", "mean evaluation", 3),
    ("efficiency", "efficiency", 3),
    ("handoffs_per_target_minute", "handoffs /target/min", 2),
    ("cameras_used_mean", "cameras used", 1),
    ("energy_total", "energy (J)", 0),
    ("lifetime", "lifetime (s)", 1),
    ("first_depletion", "first depletion (s)", 1),
    ("breach_robots", "robots inside the clearance", 1),
)
"""The columns of the suite report: metric, title, digits."""

CLOSEST = ("min_target_distance", "closest to a target (m)", 3)
RUN_METRICS = (*(m for m, _, _ in SUITE_METRICS), "breach_seconds", "min_target_distance")
"""The metrics of each run in :meth:`SuiteReport.run_rows` (``runs.csv``)."""
"""The last column: the least robot-target distance over every seed (not a mean: the
personal-space guarantee is about every run)."""


def suite_names() -> tuple[str, ...]:
    """The released suite names, sorted.

    Examples
    --------
    >>> suite_names()
    ('v1', 'v2', 'v3')
    """
    return tuple(sorted(SUITES))


def suite_members(name: str, *, only: Sequence[str] | None = None) -> tuple[SuiteMember, ...]:
    """The members of suite ``name`` (those named in ``only``, if given).

    Raises
    ------
    ParameterError
        For an unknown suite or member name.

    Examples
    --------
    >>> [m.name for m in suite_members("v1", only=["open-few-slow"])]
    ['open-few-slow']
    >>> suite_members("v0")
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: unknown suite 'v0' (choose from v1, v2, v3)
    """
    if name not in SUITES:
        raise ParameterError(f"unknown suite {name!r} (choose from {', '.join(suite_names())})")
    members = SUITES[name]
    if only:
        known = [m.name for m in members]
        bad = [o for o in only if o not in known]
        if bad:
            raise ParameterError(f"suite {name!r} has no member {bad[0]!r} "
                                 f"(choose from {', '.join(known)})")
        members = tuple(m for m in members if m.name in only)
    return members


def pareto_front(values: Sequence[float], costs: Sequence[float]) -> list[bool]:
    """Which points no other point beats (higher or equal value at lower or equal cost,
    one of them strictly).

    Examples
    --------
    >>> pareto_front([0.8, 0.7, 0.9], [10.0, 5.0, 12.0])
    [True, True, True]
    >>> pareto_front([0.8, 0.7], [5.0, 6.0])
    [True, False]
    """
    v, c = np.asarray(values, dtype=float), np.asarray(costs, dtype=float)
    out = []
    for i in range(v.size):
        if not (math.isfinite(v[i]) and math.isfinite(c[i])):
            out.append(False)
            continue
        beaten = (v >= v[i]) & (c <= c[i]) & ((v > v[i]) | (c < c[i]))
        out.append(not bool(beaten.any()))
    return out


@dataclass(frozen=True)
class SuiteReport:
    """Every member's :class:`Comparison`, and the tables made from them."""

    suite: str
    members: tuple[SuiteMember, ...]
    comparisons: tuple[Comparison, ...]

    def rows(self) -> list[dict[str, Any]]:
        """One row per (member, policy): means, interval bounds, paired difference to the
        first policy (``<metric>_diff_low/high``) and the two Pareto flags."""
        out = []
        for member, cmp in zip(self.members, self.comparisons, strict=True):
            ev = [cmp.interval(p, "mean_evaluation").mean for p in cmp.policies]
            cams = [cmp.interval(p, "cameras_used_mean").mean for p in cmp.policies]
            energy = [cmp.interval(p, "energy_total").mean for p in cmp.policies]
            front_c, front_e = pareto_front(ev, cams), pareto_front(ev, energy)
            ref = cmp.policies[0]
            for i, (policy, label) in enumerate(zip(cmp.policies, cmp.labels, strict=True)):
                row: dict[str, Any] = {"suite": self.suite, "member": member.name,
                                       "tags": " ".join(member.tags), "policy": policy,
                                       "label": label, "n": len(cmp.seeds)}
                for metric, _, _ in SUITE_METRICS:
                    ci = cmp.interval(policy, metric)
                    row[f"{metric}_mean"], row[f"{metric}_ci_low"] = ci.mean, ci.low
                    row[f"{metric}_ci_high"] = ci.high
                    if i:
                        d = _difference(cmp, policy, ref, metric)
                        row[f"{metric}_diff_low"], row[f"{metric}_diff_high"] = d
                row[CLOSEST[0]] = _least(cmp, policy)
                row["pareto_cameras"], row["pareto_energy"] = front_c[i], front_e[i]
                out.append(row)
        return out

    def columns(self) -> tuple[str, ...]:
        """Columns of :meth:`rows` (the CSV)."""
        stats = tuple(f"{m}_{s}" for m, _, _ in SUITE_METRICS
                      for s in ("mean", "ci_low", "ci_high", "diff_low", "diff_high"))
        return ("suite", "member", "tags", "policy", "label", "n", *stats, CLOSEST[0],
                "pareto_cameras", "pareto_energy")

    def to_markdown(self) -> str:
        """The report: one table per member, then the Pareto view."""
        parts = [f"# Benchmark suite {self.suite}\n",
                 "Cells: mean over seeds [95% Student-t interval]; below each table, the "
                 "paired 95% interval of each policy minus the first, per metric. Pareto: "
                 "not beaten on mean evaluation and cameras used (C) / energy (E).\n"]
        for member, cmp in zip(self.members, self.comparisons, strict=True):
            header = ["policy", *(title for _, title, _ in SUITE_METRICS), CLOSEST[1], "Pareto"]
            ev = [cmp.interval(p, "mean_evaluation").mean for p in cmp.policies]
            front_c = pareto_front(ev, [cmp.interval(p, "cameras_used_mean").mean
                                        for p in cmp.policies])
            front_e = pareto_front(ev, [cmp.interval(p, "energy_total").mean
                                        for p in cmp.policies])
            body, diffs = [], []
            ref = cmp.policies[0]
            for i, (policy, label) in enumerate(zip(cmp.policies, cmp.labels, strict=True)):
                cells = [label]
                for metric, _, digits in SUITE_METRICS:
                    ci = cmp.interval(policy, metric)
                    short = f" (n={ci.n})" if ci.n < len(cmp.seeds) else ""
                    cells.append(ci.format(digits) + short)
                least = _least(cmp, policy)
                cells.append("-" if not math.isfinite(least) else f"{least:.{CLOSEST[2]}f}")
                cells.append("".join(f for f, ok in (("C", front_c[i]), ("E", front_e[i]))
                                     if ok) or "-")
                body.append(cells)
                if i:
                    row = [f"{label} - {cmp.labels[0]}"]
                    for metric, _, digits in SUITE_METRICS:
                        lo, hi = _difference(cmp, policy, ref, metric)
                        row.append("-" if not math.isfinite(lo) else
                                   f"[{lo:.{digits}f}, {hi:.{digits}f}]")
                    diffs.append([*row, "", ""])
            parts.append(f"## {member.name} ({', '.join(member.tags)}; {len(cmp.seeds)} seeds)\n")
            parts.append(markdown_table(header, body) + "\n")
            if diffs:
                parts.append("Paired differences:\n")
                parts.append(markdown_table(["difference", *header[1:]], diffs) + "\n")
        return "\n".join(parts)

    def write_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`rows` as CSV, atomically."""
        return write_table(self.rows(), self.columns(), path)

    def run_rows(self) -> list[dict[str, Any]]:
        """One row per (member, policy, seed): each run's own metrics (:data:`RUN_METRICS`),
        where the tables give only means and the least over the seeds (which seed came
        inside the clearance, and how long)."""
        out = []
        for member, cmp in zip(self.members, self.comparisons, strict=True):
            for policy, label in zip(cmp.policies, cmp.labels, strict=True):
                values = {m: cmp.values(policy, m) for m in RUN_METRICS}
                for i, seed in enumerate(cmp.seeds):
                    row: dict[str, Any] = {"suite": self.suite, "member": member.name,
                                           "policy": policy, "label": label, "seed": seed}
                    row.update({m: float(v[i]) for m, v in values.items()})
                    out.append(row)
        return out

    def write_runs_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`run_rows` as CSV, atomically."""
        return write_table(self.run_rows(), ("suite", "member", "policy", "label", "seed",
                                             *RUN_METRICS), path)


def _least(cmp: Comparison, policy: str) -> float:
    """The least of :data:`CLOSEST`'s metric over the seeds (NaN when no run has one)."""
    values = np.asarray(cmp.values(policy, CLOSEST[0]), dtype=float)
    values = values[np.isfinite(values)]
    return float(values.min()) if values.size else math.nan


def _difference(cmp: Comparison, a: str, b: str, metric: str) -> tuple[float, float]:
    va, vb = cmp.values(a, metric), cmp.values(b, metric)
    ok = np.isfinite(va) & np.isfinite(vb)
    if ok.sum() < 2:
        return (math.nan, math.nan)
    from .stats import paired_difference

    d = paired_difference(va[ok], vb[ok], confidence=cmp.confidence, method=cmp.method)
    return (d.low, d.high)


def run_suite(
    name: str,
    policies: Sequence[str],
    *,
    only: Sequence[str] | None = None,
    seeds: int | None = None,
    executor: cf.Executor | None = None,
    max_workers: int | None = None,
    progress: Callable[[str, int, int], None] | None = None,
) -> SuiteReport:
    """Run ``policies`` on every member of suite ``name``.

    Parameters
    ----------
    name : str
        A released suite (:func:`suite_names`).
    policies : sequence of str
        ``NAME[:KEY=VALUE...]`` specs; the first is the reference of the paired
        differences.
    only : sequence of str, optional
        Member names to run (default all).
    seeds : int, optional
        Replace every member's seed count (for a quick look; the released
        counts are the suite's).
    executor, max_workers
        As for :func:`~frontview.experiments.sweep.run_sweep`.
    progress : callable, optional
        Called as ``progress(member, done, total)``.
    """
    members = suite_members(name, only=only)
    if seeds is not None and (not isinstance(seeds, int) or seeds < 2):
        raise ParameterError(f"seeds must be an int >= 2, got {seeds!r}")
    comparisons = []
    for member in members:
        member.config()  # validated here, not in a worker
        n = member.seeds if seeds is None else seeds
        report = None if progress is None else (
            lambda done, total, _m=member.name: progress(_m, done, total))
        cmp = compare_policies(None, policies, seeds=n, generator=dict(member.generator),
                               executor=executor, max_workers=max_workers, progress=report)
        comparisons.append(cmp)
    return SuiteReport(suite=name, members=members, comparisons=tuple(comparisons))
