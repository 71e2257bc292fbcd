"""Step 2 of Section IV.B: as few cameras as possible, each with a good, unique view.

The paper starts with one camera for all targets and adds one camera at a time
until every camera's optimal position (eq. 4 with eq. 5) is a single global
maximum scoring at least ``threshold``. :func:`group_targets` computes the
number where that loop stops, the minimum number of *feasible* groups, directly:

1. Targets farther apart than :func:`pair_distance_bound` can never share a
   camera; a k-d tree finds the closer pairs and one batched placement scores
   them. A pair that may share a camera is an *edge*.
2. Groups never span two connected components of the edge graph (every pair
   inside a group is an edge, since adding a target never raises the score), so
   each component is solved on its own.
3. A component of at most ``exact_limit`` targets is solved exactly: feasible
   groups are enumerated with apriori pruning and a bitmask dynamic programme
   finds the minimum partition (a proved minimum, relative to the placement).
4. A larger component is grouped by greedy agglomeration from singletons,
   fewest-options-first (:mod:`frontview.scheduling._merge`), in a few batched
   rounds. No exponential work happens outside small components. (Cutting a
   large component into exact pieces and merging across them was tried and
   left more groups: the cuts split natural groups.)

Among minimum partitions the exact search prefers the best observation:
:data:`TIE_BREAK`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .._validate import FloatArray, as_points
from ..errors import InputShapeError, PlanningError
from ..evaluation import ViewSpec
from ..placement import UNIQUE_RTOL
from ._exact import EXACT_MAX, TIE_BREAK, solve_block_sets
from ._merge import merge_groups
from ._oracle import BoolArray, Oracle, PairTable, pair_distance_bound

__all__ = [
    "EXACT_MAX",
    "GROUPING_METHODS",
    "TIE_BREAK",
    "Grouping",
    "group_targets",
    "pair_distance_bound",
]

GROUPING_METHODS = ("auto", "exact", "greedy")
"""``"auto"``: exact search on components of at most ``exact_limit`` targets,
greedy merging above; ``"exact"``: exact search on every component (error above
:data:`EXACT_MAX`); ``"greedy"``: greedy merging everywhere (the scalable method
alone, for measuring its gap)."""


@dataclass(frozen=True, repr=False)
class Grouping:
    """Result of :func:`group_targets`.

    Attributes
    ----------
    groups : tuple of tuple of int
        Target indices per camera, each sorted; groups ordered by their
        smallest target index.
    goals : ndarray, shape (G, 2)
        Optimal camera position of each group.
    scores : ndarray, shape (G,)
        ``evaluate_combined`` of each group at its goal.
    unique : ndarray of bool, shape (G,)
        Whether each goal is a single global maximum.
    exact : bool
        True when G is a proved minimum (no component needed the greedy merge).
    n_components : int
        Connected components of the "may share a camera" graph.
    largest_component : int
        Targets in the largest component.
    n_placements : int
        Multi-target placements computed (pairs included).
    """

    groups: tuple[tuple[int, ...], ...]
    goals: FloatArray
    scores: FloatArray
    unique: BoolArray
    exact: bool
    n_components: int
    largest_component: int
    n_placements: int

    def __len__(self) -> int:
        return len(self.groups)

    def __repr__(self) -> str:
        return (
            f"Grouping(G={len(self.groups)}, exact={self.exact}, "
            f"n_components={self.n_components}, largest_component={self.largest_component}, "
            f"n_placements={self.n_placements})"
        )


def validate_grouping_options(
    owner: str, threshold: Any, method: Any, exact_limit: Any, unique_rtol: Any
) -> None:
    """Check step-2 options; messages name ``owner.field`` and the value."""
    if not isinstance(threshold, (int, float)) or isinstance(threshold, bool):
        raise PlanningError(f"{owner}.threshold must be a number, got {threshold!r}")
    if not (math.isfinite(threshold) and 0.0 < threshold <= 1.0):
        raise PlanningError(f"{owner}.threshold must be in (0, 1], got {threshold!r}")
    if method not in GROUPING_METHODS:
        raise PlanningError(
            f"{owner}.grouping must be one of {', '.join(GROUPING_METHODS)}, got {method!r}"
        )
    if not isinstance(exact_limit, int) or isinstance(exact_limit, bool) or not (
        1 <= exact_limit <= EXACT_MAX
    ):
        raise PlanningError(
            f"{owner}.exact_limit must be an int in [1, {EXACT_MAX}], got {exact_limit!r}"
        )
    if not isinstance(unique_rtol, (int, float)) or isinstance(unique_rtol, bool) or not (
        0.0 <= unique_rtol < 1.0
    ):
        raise PlanningError(f"{owner}.unique_rtol must be in [0, 1), got {unique_rtol!r}")


def as_targets(targets: Any) -> FloatArray:
    """``targets`` as a finite (K, 3) array; an empty input gives (0, 3)."""
    try:
        arr = np.asarray(targets, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputShapeError(f"targets must be a numeric array of shape (K, 3): {exc}") from None
    if arr.size == 0 and arr.ndim <= 2:
        return np.zeros((0, 3))
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputShapeError(f"targets must have shape (K, 3), got shape {arr.shape}")
    return as_points(arr, "targets", 3)


def group_targets(
    targets: Any,
    spec: ViewSpec,
    *,
    threshold: float = 0.5,
    method: str = "auto",
    exact_limit: int = 8,
    unique_rtol: float = UNIQUE_RTOL,
) -> Grouping:
    """Partition targets into the fewest camera groups with a good, unique view (step 2).

    Parameters
    ----------
    targets : array_like, shape (K, 3)
        Target poses (x, y, phi), phi in radians. K = 0 gives no groups.
    spec : ViewSpec
    threshold : float, optional
        Minimum acceptable ``evaluate_combined`` of a group, in (0, 1]. The
        paper uses 0.5. A single target is always its own acceptable group.
    method : {"auto", "exact", "greedy"}, optional
        See :data:`GROUPING_METHODS`.
    exact_limit : int, optional
        Largest component solved by exact search, 1 to
        :data:`EXACT_MAX`; default 8.
    unique_rtol : float, optional
        Uniqueness tolerance of the placement (see
        :data:`frontview.placement.UNIQUE_RTOL`).

    Returns
    -------
    Grouping

    Examples
    --------
    Two targets side by side facing the same way share a camera; a third one far
    away needs its own:

    >>> spec = ViewSpec(2.0, 0.4)
    >>> grouping = group_targets([[0, 0, np.pi / 2], [1, 0, np.pi / 2], [20, 0, 0.0]], spec)
    >>> grouping.groups
    ((0, 1), (2,))
    >>> grouping.scores.round(2)
    array([0.97, 1.  ])
    >>> grouping.exact
    True
    """
    validate_grouping_options("group_targets", threshold, method, exact_limit, unique_rtol)
    tgt = as_targets(targets)
    k = tgt.shape[0]
    if k == 0:
        return Grouping(
            groups=(), goals=np.zeros((0, 2)), scores=np.zeros(0),
            unique=np.zeros(0, dtype=bool), exact=True, n_components=0,
            largest_component=0, n_placements=0,
        )
    oracle = Oracle(tgt, spec, float(threshold), float(unique_rtol))
    pairs = PairTable.build(oracle)
    e = pairs.pairs[pairs.edges]
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(k, k))
    n_comp, comp = connected_components(graph, directed=False)
    sizes = np.bincount(comp, minlength=n_comp)
    limit = EXACT_MAX if method == "exact" else exact_limit
    if method == "exact" and sizes.max() > EXACT_MAX:
        raise PlanningError(
            f"group_targets: a cluster of {int(sizes.max())} targets exceeds the exact "
            f"search limit {EXACT_MAX}; use method='auto'"
        )
    cut = 1 if method == "greedy" else limit
    # members of every component, ascending within it; components up to ``cut`` targets
    # become one (C, n) matrix per size n for the exact search, the others merge greedily
    order = np.argsort(comp, kind="stable")
    starts = np.cumsum(sizes) - sizes
    blocks = {
        int(n): order[starts[sizes == n][:, None] + np.arange(n)]
        for n in np.unique(sizes[sizes <= cut])
    }
    groups, goals, scores, unique = solve_block_sets(blocks, oracle, pairs)
    large = sizes > cut
    if large.any():
        inside = np.sort(np.flatnonzero(large[comp]))
        labels = np.full(k, -1, dtype=np.int64)
        labels[inside] = np.arange(inside.size)
        labels, m_goal, m_score, m_unique = merge_groups(
            labels, oracle.singleton_goals[inside], oracle.singleton_scores[inside],
            np.ones(inside.size, dtype=bool), oracle, pairs,
        )
        ids, counts = np.unique(labels[inside], return_counts=True)
        by_group = inside[np.lexsort((inside, labels[inside]))].tolist()  # ascending per group
        ends = np.cumsum(counts).tolist()
        groups = groups + [tuple(by_group[a:b]) for a, b in zip([0, *ends[:-1]], ends,
                                                               strict=True)]
        goals = np.concatenate([goals, m_goal[ids]])
        scores = np.concatenate([scores, m_score[ids]])
        unique = np.concatenate([unique, m_unique[ids]])
    order = np.argsort([g[0] for g in groups], kind="stable")
    return Grouping(
        groups=tuple(groups[i] for i in order),
        goals=goals[order],
        scores=scores[order],
        unique=unique[order],
        exact=bool(np.all(sizes[large] <= 2)),
        n_components=int(n_comp),
        largest_component=int(sizes.max()),
        n_placements=oracle.n_placements,
    )
