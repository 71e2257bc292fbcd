"""Monte Carlo sweeps: a parameter grid over seeds, run on any ``concurrent.futures.Executor``.

A sweep is a base scenario (a scenario document, or a :class:`GeneratorConfig`
that generates a new scenario for every seed), a grid of overrides and a list
of seeds. Every (grid point, seed) pair is one run: build the scenario
document, apply the point's overrides, simulate with the seed, compute the
metrics. Runs are independent, so they go to an executor: a local process
pool by default, a Dask cluster through ``distributed.Client.get_executor()``,
or :class:`SerialExecutor` in-process. Results come back in any order and are
put in task order, so the result does not depend on the executor.

Grid keys are dotted paths into the scenario document (``planner.threshold``,
``robot_defaults.battery.capacity``, ``robots.0.max_speed``), ``policy`` (a
policy name or ``{kind: ..., option: ...}``), ``policy.<option>``, or, with a
generator, ``generator.<field>``. Shorter paths are applied first, so
``policy`` is set before ``policy.weight``. A spec file (:func:`load_sweep_spec`)::

    name: energy-weight
    generator: {n_cameras: 6, n_targets: 3, battery_capacity: 40}
    # or: scenario: paper-fig6 (a built-in name, a YAML path relative to
    # this file, or an inline scenario mapping)
    seeds: 20                 # or a list [0, 4, 9], or {start: 100, count: 20}
    grid:                     # a mapping of key -> values, or a list of them
      - policy: [paper, nearest]
      - policy: [energy]
        policy.weight: [0.05, 0.2]
    metrics: [mean_evaluation, coverage, lifetime]   # default: all
    lifetime: {level: 0.5, window: 10}
"""

from __future__ import annotations

import concurrent.futures as cf
import copy
import itertools
import math
import multiprocessing
import os
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..metrics import LIFETIME_LEVEL, LIFETIME_WINDOW, Metrics, compute_metrics
from ..scenario import _reader as r
from ..scenario.build import build_policy, simulate
from ..scenario.io import builtin_names, builtin_text, parse_yaml
from ..scenario.schema import Scenario, parse_scenario
from .generator import GeneratorConfig, generate_scenario
from .stats import mean_ci
from .tables import cell, has_parquet, write_table

__all__ = [
    "METRIC_COLUMNS",
    "IdenticalRunsWarning",
    "SerialExecutor",
    "SweepResult",
    "SweepSpec",
    "SweepTask",
    "apply_overrides",
    "load_sweep_spec",
    "metric_row",
    "parse_sweep_spec",
    "run_sweep",
    "run_task",
]

METRIC_COLUMNS = (
    "mean_evaluation", "coverage", "cameras_used_mean", "energy_max_share", "lifetime",
    "lifetime_censored", "first_depletion", "depleted", "handoffs", "acquisitions", "losses",
    "energy_total", "distance_total", "bound", "efficiency", "handoffs_per_target_minute",
    "camera_changes_per_target_minute", "min_target_distance", "breach_robots",
    "breach_seconds",
)
"""Per-run metric columns (see :mod:`frontview.metrics`); ``energy_total`` and
``distance_total`` sum the per-robot values; ``first_depletion`` is None (an
empty cell) when no battery ran out, ``min_target_distance`` when no live robot
and present target ever share a sample, ``breach_robots`` and ``breach_seconds``
without personal space."""

SPEC_KEYS = ("name", "scenario", "generator", "seeds", "grid", "metrics", "lifetime")


def metric_row(metrics: Metrics) -> dict[str, Any]:
    """The :data:`METRIC_COLUMNS` of one run.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> from frontview.metrics import compute_metrics
    >>> metric_row(compute_metrics(_example_trace()))["lifetime"]
    0.1
    """
    out: dict[str, Any] = {name: getattr(metrics, name) for name in METRIC_COLUMNS
                           if hasattr(metrics, name)}
    out["energy_total"] = float(sum(metrics.energy))
    out["distance_total"] = float(sum(metrics.distance))
    return out


def _depth(key: str) -> int:
    return key.count(".")


def apply_overrides(document: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Set dotted-path ``overrides`` in a scenario ``document`` (in place; also returned).

    Shorter paths are applied first. A string ``policy`` becomes ``{kind: ...}``
    when one of its options is set; missing mappings on the way are created.

    Raises
    ------
    ScenarioError
        If a path runs through something that is not a mapping or a list index.

    Examples
    --------
    >>> doc = {"view": {"d_opt": 0.6}, "policy": "nearest"}
    >>> apply_overrides(doc, {"policy.energy_weight": 0.2, "policy": "paper",
    ...                       "policy.assignment": "energy", "view.d_opt": 0.5})
    {'view': {'d_opt': 0.5}, 'policy': {'kind': 'paper', 'energy_weight': 0.2,
                                         'assignment': 'energy'}}
    """
    for key in sorted(overrides, key=_depth):
        parts = key.split(".")
        cur: Any = document
        for i, part in enumerate(parts[:-1]):
            where = ".".join(parts[:i + 1])
            if isinstance(cur, list):
                if not part.isdigit() or int(part) >= len(cur):
                    raise ScenarioError(f"grid key {key!r}: {where} is not an index of the list")
                cur = cur[int(part)]
                continue
            nxt = cur.get(part)
            if nxt is None:
                nxt = cur[part] = {}
            elif isinstance(nxt, str) and where == "policy":
                nxt = cur[part] = {"kind": nxt}
            elif not isinstance(nxt, (dict, list)):
                raise ScenarioError(f"grid key {key!r}: {where} is not a mapping")
            cur = nxt
        last = parts[-1]
        value = copy.deepcopy(overrides[key])
        if isinstance(cur, list):
            if not last.isdigit() or int(last) >= len(cur):
                raise ScenarioError(f"grid key {key!r}: {last} is not an index of the list")
            cur[int(last)] = value
        else:
            cur[last] = value
    return document


@dataclass(frozen=True, kw_only=True)
class SweepSpec:
    """A sweep: base scenario, grid of overrides, seeds, metrics (see the module docstring).

    Parameters
    ----------
    name : str
    scenario : mapping, optional
        A scenario document (as read from YAML). Exactly one of ``scenario``
        and ``generator`` is given.
    generator : mapping, optional
        :class:`GeneratorConfig` field values; each seed generates a scenario.
    source : str
        Name used in error messages; default ``"<sweep>"``.
    grid : sequence of mapping
        Each maps keys to non-empty lists of values; the sweep runs the
        cartesian product of each mapping, one mapping after the other.
    seeds : sequence of int
        Distinct seeds >= 0.
    metrics : sequence of str
        Columns of :data:`METRIC_COLUMNS` to keep; default all.
    lifetime_level, lifetime_window : float
        Team lifetime options (:func:`frontview.metrics.team_lifetime`).

    Examples
    --------
    >>> spec = SweepSpec(generator={"n_cameras": 3, "n_targets": 2, "duration": 4.0},
    ...                  grid=[{"policy": ["paper", "nearest"]}], seeds=[0, 1])
    >>> [(t.point["policy"], t.seed) for t in spec.tasks()]
    [('paper', 0), ('paper', 1), ('nearest', 0), ('nearest', 1)]
    >>> SweepSpec(scenario={}, grid=[{"seed": [1]}])
    Traceback (most recent call last):
    ...
    frontview.errors.ScenarioError: <sweep>: grid[0].seed: seeds are set by `seeds`, not the grid
    """

    name: str = "sweep"
    scenario: Mapping[str, Any] | None = None
    generator: Mapping[str, Any] | None = None
    source: str = "<sweep>"
    grid: Sequence[Mapping[str, Sequence[Any]]] = ({},)
    seeds: Sequence[int] = (0,)
    metrics: Sequence[str] = METRIC_COLUMNS
    lifetime_level: float = LIFETIME_LEVEL
    lifetime_window: float = LIFETIME_WINDOW
    _points: tuple[dict[str, Any], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        ctx = r.Context(self.source)
        if (self.scenario is None) == (self.generator is None):
            raise ctx.fail("give exactly one of `scenario` and `generator`")
        grid = tuple(dict(g) for g in (self.grid or ({},)))
        for i, g in enumerate(grid):
            for key, values in g.items():
                kc = ctx.key("grid").item(i).key(str(key))
                if not isinstance(key, str) or not key:
                    raise kc.fail("grid keys must be non-empty strings")
                if key == "seed":
                    raise kc.fail("seeds are set by `seeds`, not the grid")
                if key.startswith("generator.") and self.generator is None:
                    raise kc.fail("generator.* keys need a `generator` base")
                if not isinstance(values, (list, tuple)) or not values:
                    raise kc.error("a non-empty list of values", values)
                g[key] = tuple(values)
        seeds = tuple(self.seeds)
        if not seeds or any(not isinstance(s, int) or isinstance(s, bool) or s < 0
                            for s in seeds) or len(set(seeds)) != len(seeds):
            raise ctx.key("seeds").error("distinct integers >= 0", list(seeds))
        level, window = self.lifetime_level, self.lifetime_window
        if not (isinstance(level, (int, float)) and 0.0 < level <= 1.0):
            raise ctx.key("lifetime").key("level").error("a number in (0, 1]", level)
        if not (isinstance(window, (int, float)) and math.isfinite(window) and window >= 0.0):
            raise ctx.key("lifetime").key("window").error("a number >= 0", window)
        bad = [m for m in self.metrics if m not in METRIC_COLUMNS]
        if bad or not self.metrics:
            raise ctx.key("metrics").error(f"names from {', '.join(METRIC_COLUMNS)}", bad)
        points = []
        for g in grid:
            keys = list(g)
            for combo in itertools.product(*(g[k] for k in keys)):
                points.append(dict(zip(keys, combo, strict=True)))
        object.__setattr__(self, "grid", grid)
        object.__setattr__(self, "seeds", seeds)
        object.__setattr__(self, "metrics", tuple(self.metrics))
        object.__setattr__(self, "_points", tuple(points))

    def points(self) -> list[dict[str, Any]]:
        """The grid points, in order (each a mapping of grid key to value)."""
        return [dict(p) for p in self._points]

    def tasks(self) -> list[SweepTask]:
        """One task per (point, seed), point-major."""
        return [SweepTask(index=i * len(self.seeds) + j, point_index=i, point=dict(p), seed=s,
                          spec=self)
                for i, p in enumerate(self._points) for j, s in enumerate(self.seeds)]

    def document(self, point: Mapping[str, Any], seed: int) -> dict[str, Any]:
        """The scenario document of ``point`` and ``seed``."""
        gen_over = {k.removeprefix("generator."): v for k, v in point.items()
                    if k.startswith("generator.")}
        doc_over = {k: v for k, v in point.items() if not k.startswith("generator.")}
        if self.generator is not None:
            try:
                config = GeneratorConfig.from_dict({**self.generator, **gen_over})
            except ValueError as exc:
                raise ScenarioError(f"{self.source}: generator: {exc}") from None
            doc = copy.deepcopy(generate_scenario(config, seed=seed).document)
        else:
            doc = copy.deepcopy(dict(self.scenario or {}))
        doc["seed"] = seed
        return apply_overrides(doc, doc_over)

    def scenario_for(self, point: Mapping[str, Any], seed: int) -> Scenario:
        """The validated :class:`Scenario` of ``point`` and ``seed``."""
        label = ", ".join(f"{k}={cell(v)}" for k, v in point.items()) or "base"
        return parse_scenario(self.document(point, seed), file=f"{self.source} [{label}]",
                              source=self.source)

    def validate(self) -> None:
        """Build every point's scenario and policy for the first seed, so errors show early."""
        for p in self._points:
            build_policy(self.scenario_for(p, self.seeds[0]))


@dataclass(frozen=True)
class SweepTask:
    """One run of a sweep: ``spec``'s point ``point_index`` with ``seed``."""

    index: int
    point_index: int
    point: dict[str, Any]
    seed: int
    spec: SweepSpec


def run_task(task: SweepTask) -> dict[str, Any]:
    """Simulate one task and return its row (a top-level function, so workers can unpickle it).

    Returns
    -------
    dict
        ``run``, ``point``, the point's grid values, ``seed`` and the spec's metrics.
    """
    spec = task.spec
    try:
        scenario = spec.scenario_for(task.point, task.seed)
        trace = simulate(scenario, seed=task.seed)
        metrics = compute_metrics(trace, lifetime_level=spec.lifetime_level,
                                  lifetime_window=spec.lifetime_window)
    except Exception as exc:
        exc.add_note(f"in sweep run {task.index} (point {task.point}, seed {task.seed})")
        raise
    values = metric_row(metrics)
    row: dict[str, Any] = {"run": task.index, "point": task.point_index}
    row.update({k: cell(v) for k, v in task.point.items()})
    row["seed"] = task.seed
    row.update({m: values[m] for m in spec.metrics})
    return row


class SerialExecutor(cf.Executor):
    """An executor that runs each call at once, in this process (for debugging and tiny sweeps).

    Examples
    --------
    >>> SerialExecutor().submit(pow, 2, 5).result()
    32
    """

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> cf.Future[Any]:
        future: cf.Future[Any] = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # delivered through the future, as a pool would
            future.set_exception(exc)
        return future


def _pool(max_workers: int | None) -> cf.Executor:
    # forkserver/spawn, not fork: a parent holding threads (a Dask client, a GUI) can
    # deadlock a forked child
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
    if ctx.get_start_method() == "forkserver":
        # the server imports the simulator once; workers forked from it start warm
        ctx.set_forkserver_preload([__name__])
    return cf.ProcessPoolExecutor(max_workers=max_workers or os.cpu_count() or 1, mp_context=ctx)


@dataclass(frozen=True)
class SweepResult:
    """The rows of a finished sweep, in task order.

    Attributes
    ----------
    spec : SweepSpec
    rows : tuple of dict
        One per run (see :func:`run_task`).
    """

    spec: SweepSpec
    rows: tuple[dict[str, Any], ...]

    @property
    def param_columns(self) -> tuple[str, ...]:
        """Grid keys, in order of first appearance."""
        seen: dict[str, None] = {}
        for p in self.spec.points():
            seen.update(dict.fromkeys(p))
        return tuple(seen)

    @property
    def columns(self) -> tuple[str, ...]:
        """Columns of :attr:`rows`."""
        return ("run", "point", *self.param_columns, "seed", *self.spec.metrics)

    def values(self, metric: str, point: int) -> np.ndarray:
        """``metric`` of every run of grid point ``point``, in seed order (floats; NaN for None)."""
        return np.array([math.nan if row[metric] is None else float(row[metric])
                         for row in self.rows if row["point"] == point])

    def identical_points(self) -> list[int]:
        """Grid points whose seeds all gave the same metrics (none with a single seed).

        Such a point's intervals have zero width: the scenario (with that
        point's overrides) has no randomness, so more seeds add nothing.

        Examples
        --------
        >>> spec = SweepSpec(scenario=parse_yaml(builtin_text("paper-fig4"), file="fig4"),
        ...                  grid=[{"sim.duration": [1.0]}], seeds=[0, 1], metrics=["coverage"])
        >>> run_sweep(spec, executor=SerialExecutor(), warn_identical=False).identical_points()
        [0]
        """
        if len(self.spec.seeds) < 2:
            return []
        metrics = [m for m in self.spec.metrics if m in self.columns]
        out = []
        for i in range(len(self.spec.points())):
            runs = [row for row in self.rows if row["point"] == i]
            first = [_comparable(runs[0].get(m)) for m in metrics] if runs else []
            if len(runs) > 1 and all([_comparable(r.get(m)) for m in metrics] == first
                                     for r in runs[1:]):
                out.append(i)
        return out

    def identical_note(self) -> str | None:
        """A sentence naming the grid points whose seeds gave identical runs, or None."""
        same = self.identical_points()
        if not same:
            return None
        points = self.spec.points()
        names = "; ".join(", ".join(f"{k}={v}" for k, v in points[i].items()) or "the base"
                          for i in same)
        return (f"all {len(self.spec.seeds)} seeds gave identical runs for {len(same)} of "
                f"{len(points)} grid points ({names}): the scenario has no randomness there, "
                "so the intervals have zero width")

    def summary(self, *, confidence: float = 0.95, method: str = "t") -> list[dict[str, Any]]:
        """Per grid point: its values, ``n`` and each metric's mean and interval.

        Booleans (``lifetime_censored``) average to the share of runs.
        """
        out = []
        for i, p in enumerate(self.spec.points()):
            row: dict[str, Any] = {"point": i, **{k: cell(v) for k, v in p.items()},
                                   "n": len(self.spec.seeds)}
            for m in self.spec.metrics:
                ci = mean_ci(self.values(m, i), confidence=confidence, method=method)
                row[f"{m}_mean"] = ci.mean
                row[f"{m}_ci_low"] = ci.low
                row[f"{m}_ci_high"] = ci.high
            out.append(row)
        return out

    def summary_columns(self) -> tuple[str, ...]:
        """Columns of :meth:`summary`."""
        stats = tuple(f"{m}_{s}" for m in self.spec.metrics for s in ("mean", "ci_low", "ci_high"))
        return ("point", *self.param_columns, "n", *stats)

    def write(
        self, folder: str | os.PathLike[str], *, formats: Sequence[str] | None = None,
        confidence: float = 0.95, method: str = "t",
    ) -> tuple[Path, ...]:
        """Write ``runs.<fmt>`` and ``summary.<fmt>`` into ``folder`` (atomically, file by file).

        ``formats`` default: ``("csv", "parquet")`` when pyarrow is importable,
        else ``("csv",)``.
        """
        fmts = tuple(formats) if formats is not None else (
            ("csv", "parquet") if has_parquet() else ("csv",))
        base = Path(folder)
        paths = []
        summary = self.summary(confidence=confidence, method=method)
        for fmt in fmts:
            paths.append(write_table(self.rows, self.columns, base / f"runs.{fmt}"))
            paths.append(write_table(summary, self.summary_columns(), base / f"summary.{fmt}"))
        return tuple(paths)


class IdenticalRunsWarning(UserWarning):
    """Every seed of a grid point gave the same run: its confidence intervals have zero width."""


def _comparable(value: Any) -> Any:
    # NaN equal to NaN, so two runs without a depletion compare equal
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return value


def _run_serial(tasks: Sequence[SweepTask], rows: list[dict[str, Any] | None],
                progress: Callable[[int, int], None] | None) -> None:
    # one run at a time, reporting after each: SerialExecutor.submit would run every task
    # before the first result could be reported
    for done, task in enumerate(tasks, start=1):
        rows[task.index] = run_task(task)
        if progress is not None:
            progress(done, len(tasks))


def run_sweep(
    spec: SweepSpec,
    *,
    executor: cf.Executor | None = None,
    max_workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    warn_identical: bool = True,
) -> SweepResult:
    """Run every task of ``spec`` on ``executor`` and collect the rows in task order.

    Parameters
    ----------
    spec : SweepSpec
    executor : concurrent.futures.Executor, optional
        Any executor (``distributed.Client(...).get_executor()`` for Dask,
        :class:`SerialExecutor` in-process). Default: a process pool of
        ``max_workers`` that is shut down afterwards. Its workers start by
        ``forkserver`` (``spawn`` where that is missing), so a script that uses
        it needs the ``if __name__ == "__main__":`` guard.
    max_workers : int, optional
        Size of the default pool; default the number of CPUs.
    progress : callable, optional
        Called as ``progress(done, total)`` after each finished run (and once
        with ``done = 0``); with :class:`SerialExecutor` too, run by run.
    warn_identical : bool, optional
        Warn (:class:`IdenticalRunsWarning`) when every seed of a grid point
        gave the same metrics (:meth:`SweepResult.identical_points`).

    Returns
    -------
    SweepResult

    Raises
    ------
    ScenarioError
        If a grid point does not make a valid scenario (checked before any run).
    Exception
        The first failure of a run, with a note naming the run; the other
        pending runs are cancelled.

    Examples
    --------
    >>> spec = SweepSpec(scenario=parse_yaml(builtin_text("paper-fig4"), file="fig4"),
    ...                  grid=[{"sim.duration": [2.0]}], seeds=[0], metrics=["coverage"])
    >>> run_sweep(spec, executor=SerialExecutor()).rows[0]["sim.duration"]
    2.0
    """
    spec.validate()
    tasks = spec.tasks()
    total = len(tasks)
    own = executor is None
    pool = _pool(max_workers) if executor is None else executor
    rows: list[dict[str, Any] | None] = [None] * total
    futures: dict[cf.Future[Any], int] = {}
    try:
        if progress is not None:
            progress(0, total)
        if isinstance(pool, SerialExecutor):
            _run_serial(tasks, rows, progress)
        else:
            futures = {pool.submit(run_task, t): t.index for t in tasks}
            done = 0
            for fut in cf.as_completed(futures):
                rows[futures[fut]] = fut.result()
                done += 1
                if progress is not None:
                    progress(done, total)
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise
    finally:
        if own:
            pool.shutdown(wait=True, cancel_futures=True)
    result = SweepResult(spec=spec, rows=tuple(row for row in rows if row is not None))
    note = result.identical_note() if warn_identical else None
    if note is not None:
        warnings.warn(f"sweep {spec.name}: {note}", IdenticalRunsWarning, stacklevel=2)
    return result


def _seeds(value: Any, ctx: r.Context) -> tuple[int, ...]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise ctx.error("a count >= 1, a list of seeds or {start, count}", value)
        return tuple(range(value))
    if isinstance(value, list):
        return tuple(value)
    if isinstance(value, Mapping):
        r.reject_unknown(value, ("start", "count"), ctx)
        start = r.convert(value.get("start", 0), "int", False, ctx.key("start"), degrees=False)
        count = r.convert(value.get("count"), "int", False, ctx.key("count"), degrees=False)
        if start < 0 or count < 1:
            raise ctx.error("start >= 0 and count >= 1", dict(value))
        return tuple(range(start, start + count))
    raise ctx.error("a count >= 1, a list of seeds or {start, count}", value)


def parse_sweep_spec(data: Any, *, file: str, base_dir: str | os.PathLike[str] = ".") -> SweepSpec:
    """Validate a loaded sweep-spec document (see the module docstring).

    Parameters
    ----------
    data : object
        The parsed YAML.
    file : str
        Name used in error messages.
    base_dir : path, optional
        Folder that relative ``scenario`` paths are resolved against.

    Raises
    ------
    ScenarioError
        Naming the file and key path.
    """
    ctx = r.Context(file)
    data = r.mapping(data, ctx)
    r.reject_unknown(data, SPEC_KEYS, ctx)
    name = r.convert(data.get("name", Path(file).stem), "str", False, ctx.key("name"),
                     degrees=False)
    scenario: dict[str, Any] | None = None
    source = file
    if "scenario" in data:
        raw = data["scenario"]
        sc = ctx.key("scenario")
        if isinstance(raw, Mapping):
            scenario = dict(r.mapping(raw, sc))
        elif isinstance(raw, str):
            path = Path(base_dir) / raw
            if path.is_file():
                scenario = parse_yaml(path.read_text(encoding="utf-8"), file=str(path))
                source = str(path)
            elif raw in builtin_names():
                scenario = parse_yaml(builtin_text(raw), file=f"{raw}.yaml")
                source = f"{raw}.yaml"
            else:
                raise sc.error(f"a scenario file or a built-in name ({', '.join(builtin_names())})",
                               raw)
            parse_scenario(scenario, file=source)
        else:
            raise sc.error("a scenario file, a built-in name or a scenario mapping", raw)
    generator = None
    if "generator" in data:
        gc = ctx.key("generator")
        generator = dict(r.mapping(data["generator"] or {}, gc))
        try:
            GeneratorConfig.from_dict(generator)
        except (TypeError, ValueError) as exc:
            raise gc.fail(str(exc)) from None
    grid_raw = data.get("grid", {})
    grid = [grid_raw] if isinstance(grid_raw, Mapping) else grid_raw
    if not isinstance(grid, list):
        raise ctx.key("grid").error("a mapping of key -> values, or a list of them", grid_raw)
    for i, g in enumerate(grid):
        r.mapping(g, ctx.key("grid").item(i))
    seeds = _seeds(data.get("seeds", 1), ctx.key("seeds"))
    metrics = data.get("metrics", list(METRIC_COLUMNS))
    if not isinstance(metrics, list):
        raise ctx.key("metrics").error("a list of metric names", metrics)
    life = r.mapping(data.get("lifetime") or {}, ctx.key("lifetime"))
    r.reject_unknown(life, ("level", "window"), ctx.key("lifetime"))
    level = r.convert(life.get("level", LIFETIME_LEVEL), "number", False,
                      ctx.key("lifetime").key("level"), degrees=False)
    window = r.convert(life.get("window", LIFETIME_WINDOW), "number", False,
                       ctx.key("lifetime").key("window"), degrees=False)
    if not 0 < level <= 1:
        raise ctx.key("lifetime").key("level").error("a number in (0, 1]", level)
    if window < 0:
        raise ctx.key("lifetime").key("window").error("a number >= 0", window)
    return SweepSpec(name=name, scenario=scenario, generator=generator, source=source,
                     grid=grid, seeds=seeds, metrics=metrics, lifetime_level=level,
                     lifetime_window=window)


def load_sweep_spec(path: str | os.PathLike[str]) -> SweepSpec:
    """Read and validate a sweep-spec YAML file (relative scenario paths from its folder).

    Raises
    ------
    FileNotFoundError
        If ``path`` is not a file.
    ScenarioError
        For an invalid spec.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"no sweep spec file {os.fspath(path)!r}")
    data = parse_yaml(p.read_text(encoding="utf-8"), file=str(p))
    return parse_sweep_spec(data, file=str(p), base_dir=p.parent)
