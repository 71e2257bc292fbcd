"""How well the team's own grouping could have done, and how much of it the team got.

:func:`reference_bound` is what a team that moves instantly would get with the
groups the policy chose: at every planning step, each group of targets (the
present targets sharing an observer) is placed at its optimum (eq. 4 with eq.
5; in a world the region-aware optimum, free points that see the group) and
each target is scored by its own eq. (3) from there; an unobserved target
scores 0. The bound is the mean over the present targets and the planning
steps. :func:`efficiency` is ``mean_evaluation / bound``: the share of that
the driving, panning team actually achieved (the paper's Fig. 7 shows the
gap: a lagging tracking controller).

It is computed from the trace alone (true poses and observers at the
planning samples), so it is the same for every policy, whatever goals it
sends (held, predicted or none).

:func:`churn` counts how often the team changes its mind: handoffs (a target's
observer changes from one robot to another between consecutive samples) and
camera-count changes (the sum of ``|Δ cameras used|`` between consecutive
planning samples), both per target per minute of presence.
:func:`handoff_causes` sorts the handoffs by what happened to the target's
group (:data:`HANDOFF_CAUSES`), from the trace alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..evaluation import evaluate
from ..placement import optimal_positions
from ..sim.trace import Trace
from ..world.placement import optimal_positions_in
from ..world.visibility import evaluate_visible

__all__ = ["HANDOFF_CAUSES", "Churn", "churn", "efficiency", "handoff_causes", "reference_bound"]

_CHUNK = 512  # groups per placement call


def _planning_rows(trace: Trace) -> np.ndarray:
    from .scores import _planning_samples

    return np.flatnonzero(_planning_samples(trace))


def _clearance(trace: Trace) -> float:
    nav = trace.meta.get("navigation") or {}
    return float(nav.get("radius", 0.0)) + float(nav.get("path_margin", 0.0))


def reference_bound(trace: Trace) -> float | None:
    """Mean eq. (3) of the present targets at their group's optimum, over the planning steps.

    See the module docstring. None when no planning step with a present
    target was recorded.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> round(reference_bound(_example_trace()), 6)
    1.0
    """
    rows = _planning_rows(trace)
    if rows.size == 0:
        return None
    present = trace.present[rows]
    if not present.any():
        return None
    obs = np.where(present, trace.observer[rows], -1)
    tgt = np.asarray(trace.targets, dtype=np.float64)[rows]
    m = max(trace.n_robots, 1)
    r_idx, k_idx = np.nonzero(obs >= 0)
    score = np.zeros(present.shape)
    if r_idx.size:
        key = r_idx * m + obs[r_idx, k_idx]
        _, group = np.unique(key, return_inverse=True)
        sizes = np.bincount(group)
        order = np.argsort(group, kind="stable")
        starts = np.cumsum(sizes) - sizes
        rank = np.empty_like(order)
        rank[order] = np.arange(order.size) - starts[group[order]]
        goals = np.empty((sizes.size, 2))
        world, clearance = trace.world, _clearance(trace)
        for size in np.unique(sizes):  # a few sizes: one batched placement each
            ids = np.flatnonzero(sizes == size)
            slot = np.full(sizes.size, -1)
            slot[ids] = np.arange(ids.size)
            sel = slot[group] >= 0
            packed = np.empty((ids.size, int(size), 3))
            packed[slot[group[sel]], rank[sel]] = tgt[r_idx[sel], k_idx[sel]]
            for lo in range(0, ids.size, _CHUNK):
                part = packed[lo:lo + _CHUNK]
                batch = (optimal_positions(part, trace.spec) if world is None else
                         optimal_positions_in(world, part, trace.spec, clearance=clearance))
                goals[ids[lo:lo + _CHUNK]] = batch.positions
        at = goals[group]
        poses = tgt[r_idx, k_idx]
        each = (evaluate(at, poses, trace.spec) if world is None
                else evaluate_visible(at, poses, trace.spec, world))
        score[r_idx, k_idx] = np.nan_to_num(np.asarray(each, dtype=np.float64))
    count = present.sum(axis=1)
    ok = count > 0
    return float(np.mean(score.sum(axis=1)[ok] / count[ok]))


def efficiency(mean_evaluation: float, bound: float | None) -> float | None:
    """``mean_evaluation / bound``; None without a positive bound.

    Examples
    --------
    >>> efficiency(0.45, 0.9)
    0.5
    """
    if bound is None or not bound > 0:
        return None
    return float(mean_evaluation / bound)


@dataclass(frozen=True)
class Churn:
    """Changes of mind per target per minute of presence (see the module docstring).

    Attributes
    ----------
    handoffs_per_target_minute : float
    camera_changes_per_target_minute : float
    target_minutes : float
        Minutes of presence summed over the targets.
    """

    handoffs_per_target_minute: float
    camera_changes_per_target_minute: float
    target_minutes: float


def churn(trace: Trace) -> Churn:
    """Handoffs and camera-count changes of ``trace``, per target per minute.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> churn(_example_trace()).handoffs_per_target_minute
    0.0
    """
    present, obs, t = trace.present, trace.observer, np.asarray(trace.t, dtype=np.float64)
    if len(t) < 2:
        return Churn(0.0, 0.0, 0.0)
    both = present[:-1] & present[1:]
    dt = np.diff(t)
    minutes = float((both * dt[:, None]).sum() / 60.0)
    handoffs = int((both & (obs[:-1] >= 0) & (obs[1:] >= 0) & (obs[:-1] != obs[1:])).sum())
    rows = _planning_rows(trace)
    changes = 0
    if rows.size > 1:
        m = trace.n_robots
        o = np.where(present[rows], obs[rows], -1)
        used = np.zeros((rows.size, m + 1), dtype=bool)
        used[np.arange(rows.size)[:, None], np.where(o >= 0, o, m)] = True
        cameras = used[:, :m].sum(axis=1)
        changes = int(np.abs(np.diff(cameras)).sum())
    if minutes <= 0:
        return Churn(0.0, 0.0, 0.0)
    return Churn(handoffs / minutes, changes / minutes, minutes)


HANDOFF_CAUSES = ("depleted", "group moved", "joined", "split", "regrouped")
"""Why a target's observer changed from robot ``a`` to ``b`` between two samples, the first
that applies:

``depleted``
    ``a`` is no longer available (its battery ran out).
``group moved``
    ``b`` now observes exactly the targets ``a`` observed: the group kept its
    members and changed robot (step 3 reassigned it).
``joined``
    ``b`` already observed other targets and keeps them: the target joined an
    existing camera (a merge).
``split``
    ``a`` keeps some of the target's former group-mates: the target left a
    group that stays (a break, or a move to a better partition).
``regrouped``
    anything else (both groups changed membership).
"""


def handoff_causes(trace: Trace) -> dict[str, int]:
    """The handoffs of :func:`churn` counted by cause (:data:`HANDOFF_CAUSES`).

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> handoff_causes(_example_trace())
    {'depleted': 0, 'group moved': 0, 'joined': 0, 'split': 0, 'regrouped': 0}
    """
    out = dict.fromkeys(HANDOFF_CAUSES, 0)
    present, obs = trace.present, np.asarray(trace.observer, dtype=np.int64)
    if len(trace) < 2:
        return out
    o = np.where(present, obs, -1)
    both = present[:-1] & present[1:]
    move = both & (o[:-1] >= 0) & (o[1:] >= 0) & (o[:-1] != o[1:])
    for i, k in zip(*np.nonzero(move), strict=True):
        before, after = o[i], o[i + 1]
        a, b = int(before[k]), int(after[k])
        was_a = set(np.flatnonzero(before == a).tolist())
        now_b = set(np.flatnonzero(after == b).tolist())
        had_b = set(np.flatnonzero(before == b).tolist())
        still_a = set(np.flatnonzero(after == a).tolist())
        if not trace.available[i + 1, a]:
            cause = "depleted"
        elif now_b == was_a:
            cause = "group moved"
        elif had_b & now_b:
            cause = "joined"
        elif still_a & was_a:
            cause = "split"
        else:
            cause = "regrouped"
        out[cause] += 1
    return out
