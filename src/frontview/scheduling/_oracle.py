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
from ..evaluation import ViewSpec
from ..placement import _optimal_positions_compiled, front_optima, optimal_positions
from . import _pair_bound

IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

_SCREEN_MIN = 32  # candidate pairs below which PairTable.build skips the pair screen
COMPILED_BATCH = 64
"""Groups of one width from which a placement call climbs them compiled (the numba twin of
the scalar ascent, when the kernels are on): the same optima up to rounding, and small
teams, the paper's among them, keep the numpy ascent bit for bit."""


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
    grows towards ``d_opt`` and the facing term is 1 all along that ray); see
    :func:`frontview.placement.front_optima`. Returns goals (K, 2) and scores (K,).
    """
    return front_optima(targets, spec)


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

        Rows are batched by width class (2, 3-4, 5-8, ...): one placement call per
        class keeps the per-call overhead of the Newton iterations low, while the
        padding of a row stays below its own size (the seed count of a group grows
        with the square of its size). Every row must hold at least two targets.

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
        width_class = np.ceil(np.log2(sizes)).astype(np.int64)
        for cls in np.unique(width_class):
            rows = np.flatnonzero(width_class == cls)
            width = int(sizes[rows].max())
            idx = packed[rows, :width]
            mask = np.arange(width) < sizes[rows, None]
            # padding repeats the group's first target (masked out of every score)
            idx = np.where(mask, idx, idx[:, :1])
            place = _optimal_positions_compiled if len(rows) >= COMPILED_BATCH else \
                optimal_positions
            batch = place(
                self.targets[idx], self.spec, mask=None if mask.all() else mask,
                unique_rtol=self.unique_rtol,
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
    """Placements of the target pairs that may share a camera.

    ``keys`` are ``i * K + j`` for ``i < j``, sorted. Pairs farther apart than
    :func:`pair_distance_bound`, or ruled out by
    :func:`~frontview.scheduling._pair_bound.may_share`, are absent and count as
    not score-feasible: both tests are proofs, so no pair that could reach the
    threshold is missing.
    """

    n_targets: int
    pairs: IntArray  # (P, 2), i < j
    keys: IntArray  # (P,)
    goals: FloatArray  # (P, 2)
    scores: FloatArray  # (P,)
    unique: BoolArray  # (P,)
    edges: BoolArray  # (P,) score-feasible: may share a camera

    @classmethod
    def build(cls, oracle: Oracle, *, screen: bool = True) -> PairTable:
        """Find the candidate pairs with a k-d tree, screen them, place them in one batch.

        ``screen=False`` skips :func:`~frontview.scheduling._pair_bound.may_share`
        (the reference the screened table is tested against).
        """
        k = oracle.targets.shape[0]
        bound = pair_distance_bound(oracle.spec, oracle.threshold)
        if k >= 2:
            tree = cKDTree(oracle.targets[:, :2])
            pairs = np.asarray(tree.query_pairs(bound, output_type="ndarray"), dtype=np.int64)
            pairs = pairs.reshape(-1, 2)
        else:
            pairs = np.zeros((0, 2), dtype=np.int64)
        pairs = np.sort(pairs, axis=1)
        # a few pairs cost one placement call either way: screen only when it saves work
        if screen and len(pairs) >= _SCREEN_MIN:
            pairs = pairs[_pair_bound.may_share(oracle.targets, pairs, oracle.spec,
                                                oracle.threshold)]
        keys = pairs[:, 0] * k + pairs[:, 1]
        order = np.argsort(keys)
        pairs, keys = pairs[order], keys[order]
        goals, scores, unique = oracle.place(pairs)
        return cls(k, pairs, keys, goals, scores, unique, scores >= oracle.threshold)

    def lookup(self, i: IntArray, j: IntArray) -> tuple[BoolArray, IntArray]:
        """Rows of pairs ``(i, j)`` (any order): ``found`` flags and row indices."""
        lo, hi = np.minimum(i, j), np.maximum(i, j)
        return find_sorted(self.keys, lo * self.n_targets + hi)
