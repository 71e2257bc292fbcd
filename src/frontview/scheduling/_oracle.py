"""Scoring candidate groups for step 2: the single place that calls the placement code.

A *group* is a set of target indices one camera would watch. It is
*score-feasible* when its optimal placement (eqs. 4-5) scores at least the
threshold, and *feasible* when in addition that placement is unique. Scores
never rise when a target joins a group (every factor ``E_k <= 1``), so a group
that is not score-feasible rules out all its supersets; uniqueness has no such
property and is never used for pruning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from .._validate import FloatArray
from ..evaluation import ViewSpec, evaluate
from ..placement import optimal_positions

IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


def pair_distance_bound(spec: ViewSpec, threshold: float) -> float:
    """Largest distance between two targets that can still share one camera.

    A camera farther than ``d_opt + sigma * sqrt(-2 ln threshold)`` from a
    target has ``E_dist < threshold`` there, and eq. (5) is a product of factors
    <= 1, so two targets farther apart than twice that cannot reach
    ``threshold`` together. With ``spec.max_range`` the camera must also be within
    ``max_range`` of both. The result carries a relative slack of 1e-9 so the
    bound never rejects a pair the placement would accept.

    Examples
    --------
    >>> round(pair_distance_bound(ViewSpec(2.0, 0.4), 0.5), 6)  # 2 (2 + 0.4 sqrt(2 ln 2))
    4.941928
    """
    reach = spec.d_opt + spec.sigma * math.sqrt(-2.0 * math.log(threshold))
    if spec.max_range is not None:
        reach = min(reach, spec.max_range)
    return 2.0 * reach * (1.0 + 1e-9)


def singleton_goals(targets: FloatArray, spec: ViewSpec) -> tuple[FloatArray, FloatArray]:
    """Closed-form optimum of one target: straight in front of it (eq. 4).

    The distance is ``d_opt``, or ``max_range`` when that is shorter (eq. 1
    grows towards ``d_opt`` and the facing term is 1 all along that ray).
    Returns goals (K, 2) and scores (K,).
    """
    dist = spec.d_opt if spec.max_range is None else min(spec.d_opt, spec.max_range)
    psi = targets[:, 2] + spec.facing_offset
    goals = targets[:, :2] + dist * np.stack([np.cos(psi), np.sin(psi)], axis=-1)
    scores = np.asarray(evaluate(goals, targets, spec), dtype=np.float64).reshape(-1)
    return goals, scores


@dataclass
class Oracle:
    """Batched scoring of target groups; counts the placements it computes."""

    targets: FloatArray
    spec: ViewSpec
    threshold: float
    unique_rtol: float
    n_placements: int = 0
    singleton_goals: FloatArray = field(init=False)
    singleton_scores: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        self.singleton_goals, self.singleton_scores = singleton_goals(self.targets, self.spec)

    def place(self, members: IntArray) -> tuple[FloatArray, FloatArray, BoolArray]:
        """Place one camera for each row of ``members`` (B, w), -1 marking padding.

        Rows are bucketed by group size so no call carries more padding than
        needed (the seed count of the placement grows with the square of the
        width). Every row must hold at least two targets.

        Returns positions (B, 2), scores (B,) and unique flags (B,).
        """
        b = members.shape[0]
        pos = np.zeros((b, 2))
        score = np.zeros(b)
        unique = np.zeros(b, dtype=bool)
        if b == 0:
            return pos, score, unique
        valid = members >= 0
        sizes = valid.sum(axis=1)
        # valid entries first, in ascending order, then padding
        packed = np.sort(np.where(valid, members, np.iinfo(np.int64).max), axis=1)
        for size in np.unique(sizes):
            rows = np.flatnonzero(sizes == size)
            idx = packed[rows, :size]
            batch = optimal_positions(
                self.targets[idx], self.spec, unique_rtol=self.unique_rtol
            )
            pos[rows] = batch.positions
            score[rows] = batch.scores
            unique[rows] = batch.unique
        self.n_placements += b
        return pos, score, unique


def find_sorted(keys: IntArray, query: IntArray) -> tuple[BoolArray, IntArray]:
    """Whether each ``query`` is in the sorted ``keys``, and its position there."""
    if keys.size == 0:
        return np.zeros(query.shape, dtype=bool), np.zeros(query.shape, dtype=np.int64)
    pos = np.minimum(np.searchsorted(keys, query), keys.size - 1)
    return keys[pos] == query, pos


@dataclass(frozen=True)
class PairTable:
    """Placements of every target pair within :func:`pair_distance_bound`.

    ``keys`` are ``i * K + j`` for ``i < j``, sorted; pairs beyond the bound are
    absent and count as not score-feasible.
    """

    n_targets: int
    pairs: IntArray  # (P, 2), i < j
    keys: IntArray  # (P,)
    goals: FloatArray  # (P, 2)
    scores: FloatArray  # (P,)
    unique: BoolArray  # (P,)
    edges: BoolArray  # (P,) score-feasible: may share a camera

    @classmethod
    def build(cls, oracle: Oracle) -> PairTable:
        """Find the candidate pairs with a k-d tree and place them in one batch."""
        k = oracle.targets.shape[0]
        bound = pair_distance_bound(oracle.spec, oracle.threshold)
        if k >= 2:
            tree = cKDTree(oracle.targets[:, :2])
            pairs = np.asarray(tree.query_pairs(bound, output_type="ndarray"), dtype=np.int64)
            pairs = pairs.reshape(-1, 2)
        else:
            pairs = np.zeros((0, 2), dtype=np.int64)
        pairs = np.sort(pairs, axis=1)
        keys = pairs[:, 0] * k + pairs[:, 1]
        order = np.argsort(keys)
        pairs, keys = pairs[order], keys[order]
        goals, scores, unique = oracle.place(pairs)
        return cls(k, pairs, keys, goals, scores, unique, scores >= oracle.threshold)

    def lookup(self, i: IntArray, j: IntArray) -> tuple[BoolArray, IntArray]:
        """Rows of pairs ``(i, j)`` (any order): ``found`` flags and row indices."""
        lo, hi = np.minimum(i, j), np.maximum(i, j)
        return find_sorted(self.keys, lo * self.n_targets + hi)
