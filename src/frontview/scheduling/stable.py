"""Step 2 with memory: keep the previous partition while it stays feasible, :func:`keep_groups`.

The paper's step 2 regroups from scratch every ``dT``, so two equally good
partitions can alternate and every change of membership is a handoff (a
robot driving). With a hysteresis the planner instead carries the previous
partition forward:

1. every previous group is placed again at the targets' current poses; it is
   *feasible* when it is a single target, or its optimum scores at least the
   threshold and is unique (the paper's own acceptance test);
2. the feasible groups are kept; only the targets of infeasible groups are
   grouped afresh (:func:`~frontview.scheduling.grouping.group_targets` on
   them alone), and then held groups merge greedily wherever the merged group
   scores at least ``threshold + margin`` and is unique (so that it does not
   break again at once; :func:`~frontview.scheduling._merge.merge_groups` started
   from the held partition: a merge moves one group's targets to another's
   robot, a regrouping from scratch may move all of them), which gives the
   *held* partition;
3. the fresh partition of all targets replaces the held one only when it wins
   for ``patience`` consecutive planning steps, where winning means fewer
   cameras, or as many cameras and a mean group score (each target weighted
   by its group's eq. 5 score) higher by more than ``margin``.

Target indices name the same targets at consecutive steps (fixed targets);
when the number of targets changes (visitors coming and going) the memory
is dropped and the fresh partition is used.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from .._validate import FloatArray
from ..placement import PlacementBatch
from .base import Plan
from .grouping import Grouping

__all__ = ["keep_groups", "place_groups"]

Place = Callable[[FloatArray], PlacementBatch]
"""Placement of ``(B, n, 3)`` groups of one size (eq. 4 with eq. 5)."""


def place_groups(
    groups: tuple[tuple[int, ...], ...], targets: FloatArray, place: Place
) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """Goals, scores and uniqueness of ``groups`` at ``targets``, one batched call per size."""
    g = len(groups)
    goals, scores, unique = np.zeros((g, 2)), np.zeros(g), np.zeros(g, dtype=bool)
    sizes = np.fromiter((len(x) for x in groups), dtype=np.int64, count=g)
    for size in np.unique(sizes):
        ids = np.flatnonzero(sizes == size)
        members = np.array([groups[i] for i in ids], dtype=np.int64)
        batch = place(targets[members])
        goals[ids] = batch.positions
        scores[ids] = batch.scores
        unique[ids] = batch.unique
    return goals, scores, unique


def _mean_score(groups: tuple[tuple[int, ...], ...], scores: FloatArray, k: int) -> float:
    sizes = np.fromiter((len(x) for x in groups), dtype=np.float64, count=len(groups))
    return float((sizes * scores).sum() / max(k, 1))


def _ordered(groups: list[tuple[int, ...]], goals: FloatArray, scores: FloatArray,
             unique: np.ndarray, like: Grouping) -> Grouping:
    order = np.argsort([grp[0] for grp in groups], kind="stable")
    return replace(like, groups=tuple(groups[i] for i in order), goals=goals[order],
                   scores=scores[order], unique=unique[order])


def keep_groups(
    fresh: Grouping,
    previous: Plan | None,
    targets: FloatArray,
    *,
    streak: int,
    threshold: float,
    margin: float,
    patience: int,
    place: Place,
    regroup: Callable[[FloatArray], Grouping],
    merge: Callable[[Grouping], Grouping] | None = None,
) -> tuple[Grouping, int]:
    """The partition to use now and the fresh partition's new winning streak.

    Parameters
    ----------
    fresh : Grouping
        Step 2 from scratch on ``targets``.
    previous : Plan or None
        The previous step's plan (its ``groups``).
    targets : ndarray, shape (K, 3)
    streak : int
        Consecutive steps the fresh partition has won so far.
    threshold, margin : float
        The planner's threshold; the score margin a fresh partition with as
        many cameras must win by.
    patience : int
        Consecutive wins before the fresh partition is adopted (>= 1).
    place : callable
        Placement of ``(B, n, 3)`` groups (the planner's placer).
    regroup : callable
        Step 2 from scratch on a subset ``(K', 3)`` of the targets.
    merge : callable, optional
        Greedy merging of a partition of ``targets`` (default: none).

    Examples
    --------
    Two targets side by side share a camera; the previous plan had them apart,
    which is still feasible, so it is kept until the merge has won twice:

    >>> from frontview import ViewSpec, optimal_positions
    >>> from frontview.scheduling import group_targets
    >>> spec = ViewSpec(2.0, 0.4)
    >>> tgt = np.array([[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]])
    >>> fresh = group_targets(tgt, spec)
    >>> prev = Plan(groups=((0,), (1,)), goals=[[0, 2], [1, 2]], scores=[1, 1],
    ...             unique=[True, True], assignment=[0, 1], n_robots=2, n_targets=2)
    >>> kw = dict(threshold=0.5, margin=0.05, patience=2,
    ...           place=lambda b: optimal_positions(b, spec),
    ...           regroup=lambda t: group_targets(t, spec))
    >>> held, streak = keep_groups(fresh, prev, tgt, streak=0, **kw)
    >>> held.groups, streak
    (((0,), (1,)), 1)
    >>> keep_groups(fresh, prev, tgt, streak=streak, **kw)[0].groups
    ((0, 1),)
    """
    k = targets.shape[0]
    if previous is None or previous.n_targets != k or k == 0 or not previous.groups:
        return fresh, 0
    old = previous.groups
    goals, scores, unique = place_groups(old, targets, place)
    single = np.fromiter((len(x) == 1 for x in old), dtype=bool, count=len(old))
    feasible = single | ((scores >= threshold) & unique)
    kept = [old[i] for i in np.flatnonzero(feasible)]
    rest = np.array(sorted(t for i in np.flatnonzero(~feasible) for t in old[i]), dtype=np.int64)
    groups = list(kept)
    h_goals, h_scores, h_unique = [goals[feasible]], [scores[feasible]], [unique[feasible]]
    if rest.size:
        sub = regroup(targets[rest])
        groups += [tuple(int(rest[t]) for t in grp) for grp in sub.groups]
        h_goals.append(sub.goals)
        h_scores.append(sub.scores)
        h_unique.append(sub.unique)
    held = _ordered(groups, np.concatenate(h_goals), np.concatenate(h_scores),
                    np.concatenate(h_unique), fresh)
    if merge is not None:
        held = merge(held)
    if held.groups == fresh.groups:
        return fresh, 0
    n_fresh, n_held = len(fresh), len(held)
    wins = n_fresh < n_held or (
        n_fresh == n_held
        and _mean_score(fresh.groups, fresh.scores, k)
        > _mean_score(held.groups, held.scores, k) + margin
    )
    if not wins:
        return held, 0
    if streak + 1 >= patience:
        return fresh, 0
    return held, streak + 1
