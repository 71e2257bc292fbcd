"""What a viewer shows of a run, read from a :class:`~frontview.sim.Trace`.

The replay, the MCAP export and the live stream all draw the same things: the
poses, goals and observer lines of one sample (:class:`SceneSample`), and the
plan made at each planning step (:class:`PlanStep`). This module computes them
from a trace with numpy only, so the HTML replay needs nothing beyond the core.

The trace does not store the planner's internal scores, so a plan is read back
from what it decided: at a planning time the recorded ``observer`` says which
camera was given which targets (the groups), ``goals`` where it was sent, and
the planned score of a group is eq. (5) at that goal for the targets as the
planner estimated them (``targets_estimated``). Robots given no target are the
released ones; robots whose battery is empty are listed apart.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import FrontviewError

__all__ = [
    "Group",
    "PlanStep",
    "SceneSample",
    "VizError",
    "decimation_indices",
    "plan_steps",
    "robot_radius",
    "run_spec",
    "run_threshold",
    "run_world",
    "scene_bounds",
    "scene_samples",
    "trace_array",
]


class VizError(FrontviewError, ValueError):
    """A trace or an option cannot be shown (bad option value, empty trace, missing extra)."""


@dataclass(frozen=True, kw_only=True, repr=False)
class SceneSample:
    """One instant of a run, everything a viewer draws (M robots, K targets).

    Attributes
    ----------
    t : float
        Time, s.
    index : int
        The sample's row in the source trace (-1 when streamed live).
    robots : ndarray, shape (M, 4)
        ``x, y, heading, pan`` (m, rad, pan in the world frame).
    targets : ndarray, shape (K, 3)
        ``x, y, phi``; NaN rows for absent targets.
    goals : ndarray, shape (M, 2)
        NaN where a robot has no goal.
    observer : ndarray of int, shape (K,)
        The observing robot of each target, -1 for none.
    camera_eval : ndarray, shape (M,)
        Eq. (5) of each camera for its targets; NaN when it observes none.
    target_eval : ndarray, shape (K,)
    single_camera_best : float
        NaN when not computed.
    single_camera_goal : ndarray, shape (2,)
    available : ndarray of bool, shape (M,)
    active : ndarray of bool, shape (K,)
    energy : ndarray, shape (M,)
        Cumulative energy used, J.
    """

    t: float
    index: int
    robots: np.ndarray
    targets: np.ndarray
    goals: np.ndarray
    observer: np.ndarray
    camera_eval: np.ndarray
    target_eval: np.ndarray
    single_camera_best: float
    single_camera_goal: np.ndarray
    available: np.ndarray
    active: np.ndarray
    energy: np.ndarray

    def __repr__(self) -> str:
        return (f"SceneSample(t={self.t:.3f}, index={self.index}, robots={len(self.robots)}, "
                f"targets={len(self.targets)})")


@dataclass(frozen=True, kw_only=True, repr=False)
class Group:
    """One camera's share of a plan.

    Attributes
    ----------
    camera : int
        Robot index (from 0; "camera ``camera + 1``" in the viewers).
    targets : tuple of int
        The targets it was given (from 0).
    goal : tuple of float
        Where it was sent, ``(x, y)``; NaN when it had no goal.
    planned : float
        Eq. (5) at ``goal`` for the estimated targets (NaN without a goal).
    """

    camera: int
    targets: tuple[int, ...]
    goal: tuple[float, float]
    planned: float

    def __repr__(self) -> str:
        return f"Group(camera={self.camera}, targets={self.targets}, planned={self.planned:.3f})"

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (NaN as None)."""
        return {"camera": self.camera, "targets": list(self.targets),
                "goal": [_finite_or_none(v) for v in self.goal],
                "planned": _finite_or_none(self.planned)}


@dataclass(frozen=True, kw_only=True, repr=False)
class PlanStep:
    """The plan made at one planning time, as recorded in the trace.

    Attributes
    ----------
    index : int
        Planning step number, from 0.
    t : float
        Its time, s.
    sample : int
        The trace row recorded at (or first after) that time.
    groups : tuple of Group
    released : tuple of int
        Robots that observe nothing after this plan.
    unavailable : tuple of int
        Robots whose battery is empty.
    """

    index: int
    t: float
    sample: int
    groups: tuple[Group, ...]
    released: tuple[int, ...]
    unavailable: tuple[int, ...]

    def __repr__(self) -> str:
        return (f"PlanStep(index={self.index}, t={self.t:.3f}, groups={len(self.groups)}, "
                f"released={len(self.released)})")

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form."""
        return {"index": self.index, "t": self.t, "sample": self.sample,
                "groups": [g.to_dict() for g in self.groups],
                "released": list(self.released), "unavailable": list(self.unavailable)}


def _finite_or_none(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def run_spec(trace: Any) -> Any:
    """The run's :class:`~frontview.evaluation.ViewSpec`.

    ``meta["spec"]`` when the trace carries it (traces of older versions keep
    the spec there), else ``trace.spec``.
    """
    from ..evaluation import ViewSpec

    data = trace.meta.get("spec")
    if isinstance(data, dict):
        names = ("d_opt", "sigma", "facing_offset", "fov", "max_range")
        return ViewSpec(**{n: data[n] for n in names if n in data})
    return trace.spec


def run_world(trace: Any) -> Any:
    """The run's :class:`~frontview.world.Region`, or None in the open plane."""
    world = getattr(trace, "world", None)
    if world is not None:
        return world
    data = trace.meta.get("world")
    if isinstance(data, dict):
        from ..world.region import Region

        return Region.from_mapping(data, where="meta.world")
    return None


def run_threshold(trace: Any) -> float:
    """The planner's threshold: ``meta["threshold"]`` if set, else ``trace.threshold``."""
    value = trace.meta.get("threshold")
    if isinstance(value, int | float):
        return float(value)
    return float(getattr(trace, "threshold", 0.5))


def trace_array(trace: Any, name: str) -> np.ndarray:
    """``trace.<name>`` as an array; the reference quantities (None until computed) as NaN."""
    value = getattr(trace, name, None)
    if value is not None:
        return np.asarray(value)
    if name == "single_camera_best":
        return np.full(len(trace.t), np.nan)
    if name == "single_camera_goal":
        return np.full((len(trace.t), 2), np.nan)
    raise VizError(f"the trace has no {name!r}")


def decimation_indices(
    n_samples: int, per_sample: int, *, max_samples: int, max_values: int
) -> np.ndarray:
    """The rows kept when a trace is thinned for a viewer: every ``stride``-th, and the last.

    Parameters
    ----------
    n_samples : int
        T, the rows of the trace.
    per_sample : int
        Numbers stored per row (grows with M and K).
    max_samples : int
        At most this many rows are kept.
    max_values : int
        At most about this many numbers in all (``rows * per_sample``).

    Returns
    -------
    ndarray of int
        Increasing row indices, always with the first and the last row.

    Examples
    --------
    >>> decimation_indices(10, 4, max_samples=4, max_values=1000).tolist()
    [0, 3, 6, 9]
    >>> decimation_indices(3, 4, max_samples=100, max_values=1000).tolist()
    [0, 1, 2]
    """
    if n_samples < 1:
        raise VizError("the trace has no samples to show")
    if max_samples < 2:
        raise VizError(f"max_samples must be >= 2, got {max_samples}")
    budget = max(2, min(max_samples, max_values // max(per_sample, 1)))
    if n_samples <= budget:
        return np.arange(n_samples)
    stride = math.ceil((n_samples - 1) / (budget - 1))
    rows = np.arange(0, n_samples, stride)
    if rows[-1] != n_samples - 1:
        rows = np.append(rows[: budget - 1], n_samples - 1)
    return rows


def scene_samples(trace: Any, rows: Any = None) -> Iterator[SceneSample]:
    """The :class:`SceneSample` of each of ``rows`` (default every row) of ``trace``."""
    rows = range(len(trace.t)) if rows is None else rows
    active = trace.present
    best = trace_array(trace, "single_camera_best")
    best_goal = trace_array(trace, "single_camera_goal")
    for i in rows:
        i = int(i)
        yield SceneSample(
            t=float(trace.t[i]), index=i, robots=trace.robots[i], targets=trace.targets[i],
            goals=trace.goals[i], observer=trace.observer[i], camera_eval=trace.camera_eval[i],
            target_eval=trace.target_eval[i],
            single_camera_best=float(best[i]), single_camera_goal=best_goal[i],
            available=trace.available[i], active=active[i], energy=trace.energy[i],
        )


def plan_steps(trace: Any) -> tuple[PlanStep, ...]:
    """Every plan of a run, read back from the trace (see the module docstring).

    Returns
    -------
    tuple of PlanStep
        One per entry of ``trace.plan_times``.
    """
    from ..evaluation import evaluate_combined

    spec = run_spec(trace)
    t = np.asarray(trace.t, dtype=float)
    plan_times = np.asarray(trace.plan_times, dtype=float)
    if t.size == 0 or plan_times.size == 0:
        return ()
    # the sample recorded at the planning step (same time up to rounding), else the next one
    rows = np.minimum(np.searchsorted(t, plan_times - 1e-9), t.size - 1)
    m = trace.n_robots
    steps = []
    for p, (tp, i) in enumerate(zip(plan_times, rows, strict=True)):
        obs = np.asarray(trace.observer[i])
        est = np.asarray(trace.targets_estimated[i])
        goals = np.asarray(trace.goals[i])
        groups = []
        for cam in np.unique(obs[obs >= 0]):
            mine = np.flatnonzero(obs == cam)
            goal = goals[cam]
            planned = float("nan")
            if np.all(np.isfinite(goal)) and np.all(np.isfinite(est[mine])):
                planned = float(evaluate_combined(goal, est[mine], spec))
            groups.append(Group(camera=int(cam), targets=tuple(int(k) for k in mine),
                                goal=(float(goal[0]), float(goal[1])), planned=planned))
        alive = np.asarray(trace.available[i], dtype=bool)
        busy = np.zeros(m, dtype=bool)
        busy[obs[obs >= 0]] = True
        steps.append(PlanStep(
            index=p, t=float(tp), sample=int(i), groups=tuple(groups),
            released=tuple(int(r) for r in np.flatnonzero(~busy & alive)),
            unavailable=tuple(int(r) for r in np.flatnonzero(~alive)),
        ))
    return tuple(steps)


def robot_radius(trace: Any) -> float:
    """The robots' drawn radius: the navigator's ``radius`` if the run had one, else d_opt / 10."""
    nav = trace.meta.get("navigation")
    if isinstance(nav, dict) and isinstance(nav.get("radius"), int | float) and nav["radius"] > 0:
        return float(nav["radius"])
    return 0.1 * float(run_spec(trace).d_opt)


def scene_bounds(trace: Any, world: Any = None) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` of everything drawn, with a margin.

    In a world it is the region's boundary; in the open plane the extent of
    robots, targets, goals and single-camera optima over the whole run.
    """
    if world is not None:
        pts = np.asarray(world.to_mapping()["boundary"], dtype=float)
    else:
        parts = [np.asarray(trace.robots)[..., :2].reshape(-1, 2),
                 np.asarray(trace.targets)[..., :2].reshape(-1, 2),
                 np.asarray(trace.goals).reshape(-1, 2),
                 trace_array(trace, "single_camera_goal").reshape(-1, 2)]
        pts = np.concatenate(parts)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if pts.size == 0:
            pts = np.zeros((1, 2))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(max(hi[0] - lo[0], hi[1] - lo[1], run_spec(trace).d_opt))
    pad = 0.06 * span + 2 * robot_radius(trace)
    return (float(lo[0] - pad), float(lo[1] - pad), float(hi[0] + pad), float(hi[1] + pad))
