"""Every node's log, and the one trace merged from them at the end of a run.

Each node appends JSON lines to its own file (``robot-3.jsonl``,
``leader.jsonl``, ``world.jsonl``) and flushes every line, so a node that is
killed loses at most the line it was writing: a half line is skipped on
reading. :func:`merge_logs` turns a folder of logs into a
:class:`~frontview.sim.Trace` the metrics and plots take as they take an
in-process run's:

* robots, pans, goals, energy, distance, beliefs: from each robot's own log
  (after a robot's last line it stays where it was, unavailable);
* targets: the world's truth;
* observer: for each target the robot that was acting on a plan that gave it
  that target (the newest plan wins if two were), where the target is present
  and the robot alive;
* camera and target evaluations: scored from the truth afterwards
  (:func:`frontview.sim.scoring.score_sample`), as the in-process run does;
* plan times: the steps at which any leader published a plan.
"""

from __future__ import annotations

import json
import os
import threading
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..scenario.schema import Scenario
from ..sim.scoring import score_sample
from ..sim.trace import Trace
from .messages import _plain

__all__ = ["NodeLog", "merge_logs", "read_log"]


class NodeLog:
    """A node's append-only JSON-lines log, flushed line by line.

    Parameters
    ----------
    path : path
        The file (created with its folder; an existing one is replaced).
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "w", encoding="utf-8", buffering=1)
        self._lock = threading.Lock()

    def __repr__(self) -> str:
        return f"NodeLog({str(self.path)!r})"

    def write(self, kind: str, **fields: Any) -> None:
        """Append one record ``{"kind": kind, **fields}`` (arrays as lists, NaN as null)."""
        line = json.dumps({"kind": kind, **{k: _plain(v) for k, v in fields.items()}},
                          separators=(",", ":"), allow_nan=False)
        with self._lock:
            if not self._file.closed:
                self._file.write(line + "\n")

    def close(self) -> None:
        """Close the file."""
        with self._lock:
            self._file.close()


def read_log(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The records of a log; a line cut short by a crash is skipped."""
    out = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            try:
                out.append(json.loads(line))
            except ValueError:
                continue
    return out


def _array(value: Any, shape: tuple[int, ...] | None = None) -> np.ndarray:
    arr = np.array(value, dtype=np.float64)
    return arr if shape is None else arr.reshape(shape)


def merge_logs(folder: str | os.PathLike[str], scenario: Scenario, *,
               meta: dict[str, Any] | None = None) -> Trace:
    """The :class:`Trace` of a team run from the node logs in ``folder``.

    Raises
    ------
    ScenarioError
        If the world's log is missing (without the truth there is nothing to score).
    """
    folder = Path(folder)
    world_file = folder / "world.jsonl"
    if not world_file.exists():
        raise ScenarioError(f"{folder}: no world.jsonl: the world node did not run")
    cfg = scenario.sim
    world = read_log(world_file)
    start = next((r for r in world if r["kind"] == "world_start"), None)
    if start is None:
        raise ScenarioError(f"{world_file}: the world node did not start")
    n = int(start["n_steps"])
    targets = _array(start["targets"])
    if targets.size == 0:
        targets = np.zeros((n + 1, 0, 3))
    k = targets.shape[1]
    present = ~np.isnan(targets[..., 0])
    m = len(scenario.robots)
    rows = [i for i in range(n + 1) if i % cfg.record_every == 0 or i == n]
    index = {i: j for j, i in enumerate(rows)}
    t_count = len(rows)

    robots = np.full((t_count, m, 4), np.nan)
    believed = np.full((t_count, m, 3), np.nan)
    goals = np.full((t_count, m, 2), np.nan)
    energy = np.zeros((t_count, m))
    distance = np.zeros((t_count, m))
    available = np.zeros((t_count, m), dtype=bool)
    claims = np.full((t_count, m, k), False)
    rank = np.full((t_count, m, 2), -1.0)  # (term, plan step) of the plan a robot acted on
    last_row = np.full(m, -1)
    for r in range(m):
        path = folder / f"robot-{r}.jsonl"
        records = read_log(path) if path.exists() else []
        for rec in records:
            if rec["kind"] != "step" or rec["step"] not in index:
                continue
            j = index[rec["step"]]
            robots[j, r] = _array(rec["pose"] + [rec["pan"]])
            believed[j, r] = _array(rec["belief"])
            goals[j, r] = _array(rec["goal"], (2,))
            energy[j, r], distance[j, r] = rec["energy"], rec["distance"]
            available[j, r] = rec["alive"]
            for tk in rec["targets"]:
                if 0 <= tk < k:
                    claims[j, r, tk] = True
            rank[j, r] = (rec["term"], rec["plan_step"])
            last_row[r] = max(last_row[r], j)
        if last_row[r] < 0:  # never ran: where it started, unavailable
            rb = scenario.robots[r]
            pan = rb.heading if rb.pan is None else rb.pan
            robots[0, r] = [*rb.pose, pan]
            believed[0, r] = rb.pose
            last_row[r] = 0
        for j in range(1, t_count):  # after a crash (or a missed line): hold the last row
            if np.isnan(robots[j, r, 0]):
                robots[j, r], believed[j, r] = robots[j - 1, r], believed[j - 1, r]
                energy[j, r], distance[j, r] = energy[j - 1, r], distance[j - 1, r]
                available[j, r] = False
                goals[j, r] = np.nan
    observer = np.full((t_count, k), -1, dtype=np.int64)
    for j in range(t_count):
        for tk in range(k):
            who = np.flatnonzero(claims[j, :, tk] & available[j])
            if who.size and present[rows[j], tk]:
                best = max(who, key=lambda r: (rank[j, r, 0], rank[j, r, 1], -r))
                observer[j, tk] = best
    spec, region = scenario.view, scenario.world
    camera_eval = np.full((t_count, m), np.nan)
    target_eval = np.full((t_count, k), np.nan)
    for j, i in enumerate(rows):
        camera_eval[j], target_eval[j] = score_sample(
            robots[j, :, :2], robots[j, :, 3], observer[j], targets[i], present[i], spec, region)

    estimates = np.full((t_count, k, 3), np.nan)
    by_step = {int(r["step"]): _array(r["estimates"]).reshape(-1, 3)
               for r in world if r["kind"] == "estimates"}
    current = None
    for j, i in enumerate(rows):
        for s in range(rows[j - 1] + 1 if j else 0, i + 1):
            if s in by_step:
                current = by_step[s]
        if current is not None and current.shape == (k, 3):
            estimates[j] = current
    plan_steps: set[int] = set()
    for path in sorted(folder.glob("*.jsonl")):
        if path.name == "world.jsonl":
            continue
        plan_steps.update(int(r["step"]) for r in read_log(path) if r["kind"] == "plan")
    times = np.arange(n + 1, dtype=np.float64) * cfg.dt
    threshold = scenario.policy.threshold
    return Trace(
        t=times[rows], robots=robots, targets=targets[rows], goals=goals, observer=observer,
        camera_eval=camera_eval, target_eval=target_eval, energy=energy, distance=distance,
        available=available, plan_times=times[sorted(s for s in plan_steps if s <= n)],
        active=present[rows], robots_estimated=believed, targets_estimated=estimates,
        spec=spec, world=region,
        threshold=float(threshold) if isinstance(threshold, int | float) else 0.5,
        meta=dict(meta or {}),
    )
