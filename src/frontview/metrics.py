"""Summary numbers of a simulation, as written to ``metrics.json``.

Every metric is computed from a :class:`frontview.sim.Trace` over its samples
(T samples, M robots, K targets); robots are numbered from 0 in the per-robot
lists (camera 1 is entry 0).

``mean_evaluation``
    Mean of ``target_eval`` over all samples and targets: the paper's
    objective, "the mean value of the evaluation function over time"
    (Section II), with an unobserved target counting 0.
``coverage``
    Share of target-samples with ``target_eval >= threshold``.
``cameras_used_mean``
    Mean over samples of the number of robots observing at least one target.
``handoffs``
    Number of times a target's observer changes from one robot to another
    between consecutive samples (a target lost and later re-acquired does not
    count; see ``acquisitions`` and ``losses``).
``acquisitions``, ``losses``
    Changes from unobserved to observed, and from observed to unobserved.
``distance``, ``energy``
    Per robot: path length (m) and energy used (J) at the end of the run.
``energy_max_share``
    The largest robot's share of all energy used (1/M when the work is spread
    perfectly, 1 when one robot does everything; 0 if nothing was used).
``threshold``, ``duration``, ``n_robots``, ``n_targets``
    Echoed for reference.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .sim.trace import Trace

__all__ = ["Metrics", "compute_metrics"]


@dataclass(frozen=True, kw_only=True)
class Metrics:
    """The metrics of one run; see the module docstring for each field."""

    mean_evaluation: float
    coverage: float
    cameras_used_mean: float
    handoffs: int
    acquisitions: int
    losses: int
    distance: tuple[float, ...]
    energy: tuple[float, ...]
    energy_max_share: float
    threshold: float
    duration: float
    n_robots: int
    n_targets: int

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (tuples become lists)."""
        out = asdict(self)
        out["distance"] = list(self.distance)
        out["energy"] = list(self.energy)
        return out

    def __repr__(self) -> str:
        return (
            f"Metrics(mean_evaluation={self.mean_evaluation:.4g}, coverage={self.coverage:.4g}, "
            f"cameras_used_mean={self.cameras_used_mean:.4g}, handoffs={self.handoffs}, "
            f"energy_max_share={self.energy_max_share:.4g})"
        )


def compute_metrics(trace: Trace, *, threshold: float | None = None) -> Metrics:
    """The :class:`Metrics` of ``trace``.

    Parameters
    ----------
    trace : Trace
    threshold : float, optional
        Evaluation counted as covered; default the trace's planner threshold.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> compute_metrics(_example_trace())
    Metrics(mean_evaluation=1, coverage=1, cameras_used_mean=1, handoffs=0, energy_max_share=0)
    """
    thr = trace.threshold if threshold is None else float(threshold)
    ev = trace.target_eval
    obs = trace.observer
    m = trace.n_robots
    counts = np.zeros((len(trace), m + 1), dtype=np.int64)  # column m collects the -1s
    np.add.at(counts, (np.arange(len(trace))[:, None], np.where(obs >= 0, obs, m)), 1)
    cameras = (counts[:, :m] > 0).sum(axis=1)
    before, after = obs[:-1], obs[1:]
    handoffs = int(((before >= 0) & (after >= 0) & (before != after)).sum())
    acquisitions = int(((before < 0) & (after >= 0)).sum())
    losses = int(((before >= 0) & (after < 0)).sum())
    energy = trace.energy[-1] if len(trace) else np.zeros(m)
    distance = trace.distance[-1] if len(trace) else np.zeros(m)
    total = float(energy.sum())
    return Metrics(
        mean_evaluation=float(ev.mean()) if ev.size else 0.0,
        coverage=float((ev >= thr).mean()) if ev.size else 0.0,
        cameras_used_mean=float(cameras.mean()) if cameras.size else 0.0,
        handoffs=handoffs,
        acquisitions=acquisitions,
        losses=losses,
        distance=tuple(float(d) for d in distance),
        energy=tuple(float(e) for e in energy),
        energy_max_share=float(energy.max() / total) if total > 0 else 0.0,
        threshold=thr,
        duration=float(trace.t[-1] - trace.t[0]) if len(trace) else 0.0,
        n_robots=m,
        n_targets=trace.n_targets,
    )
