"""Experiments: random scenarios, Monte Carlo sweeps on any executor, policy comparisons.

* :mod:`~frontview.experiments.generator`: :func:`generate_scenario`, seeded
  random scenarios (cameras, targets, obstacles, speeds, batteries);
* :mod:`~frontview.experiments.sweep`: :func:`run_sweep`, a grid of overrides
  over seeds on a process pool, a Dask cluster or in-process;
* :mod:`~frontview.experiments.compare`: :func:`compare_policies`, the table
  of ``frontview compare``;
* :mod:`~frontview.experiments.stats`: confidence intervals over seeds;
* :mod:`~frontview.experiments.tables`, :mod:`~frontview.experiments.plots`:
  CSV / Parquet / Markdown output and figures.
"""

from __future__ import annotations

from .compare import TABLE_METRICS, Comparison, compare_policies
from .generator import GeneratedScenario, GeneratorConfig, generate_scenario
from .stats import CI_METHODS, Interval, mean_ci, paired_difference
from .sweep import (
    METRIC_COLUMNS,
    IdenticalRunsWarning,
    SerialExecutor,
    SweepResult,
    SweepSpec,
    SweepTask,
    apply_overrides,
    load_sweep_spec,
    parse_sweep_spec,
    run_sweep,
    run_task,
)
from .tables import has_parquet, markdown_table, write_table

__all__ = [
    "CI_METHODS",
    "METRIC_COLUMNS",
    "TABLE_METRICS",
    "Comparison",
    "GeneratedScenario",
    "GeneratorConfig",
    "IdenticalRunsWarning",
    "Interval",
    "SerialExecutor",
    "SweepResult",
    "SweepSpec",
    "SweepTask",
    "apply_overrides",
    "compare_policies",
    "generate_scenario",
    "has_parquet",
    "load_sweep_spec",
    "markdown_table",
    "mean_ci",
    "paired_difference",
    "parse_sweep_spec",
    "run_sweep",
    "run_task",
    "write_table",
]
