"""Scalable step 2 for large clusters: greedy agglomeration of feasible groups.

Start from singletons and merge groups in rounds. Two groups are *candidates*
when every pair of their targets may share a camera (an edge of the pair graph:
a necessary condition, since a group never scores above any of its pairs). Each
round places every new candidate union in one batch and keeps the feasible ones
(unique and at or above the threshold). Merges are ranked by the smaller
number of feasible partners of the two groups (fewest options first, the
minimum-degree rule of greedy matching: a target that can pair with only one
other must not lose it), then by higher score, then by lower ids; every pair
that is the other's best-ranked partner merges. The globally best-ranked merge
is always among them, so each round makes progress; rounds repeat until no
feasible merge is left. Measured on clusters of 9-12 targets this rule leaves
0.15 groups more than the exact minimum on average, against 0.48 for
highest-score-first (see ``frontview bench planning``, the ``grouping_gap`` row).
"""

from __future__ import annotations

import numpy as np

from .._validate import FloatArray
from ._oracle import BoolArray, IntArray, Oracle, PairTable, find_sorted


def _members(labels: IntArray, cap: int) -> IntArray:
    """Members of each group id as rows of a (cap, w) matrix padded with -1."""
    inside = np.flatnonzero(labels >= 0)
    lab = labels[inside]
    order = np.argsort(lab, kind="stable")
    tgt, lab = inside[order], lab[order]
    sizes = np.bincount(lab, minlength=cap)
    starts = np.cumsum(sizes) - sizes
    out = np.full((cap, max(int(sizes.max(initial=0)), 1)), -1, dtype=np.int64)
    out[lab, np.arange(lab.size) - starts[lab]] = tgt
    return out


def merge_groups(
    labels: IntArray,
    goals: FloatArray,
    scores: FloatArray,
    unique: BoolArray,
    oracle: Oracle,
    pairs: PairTable,
) -> tuple[IntArray, FloatArray, FloatArray, BoolArray]:
    """Greedily merge the groups of ``labels`` while a feasible merge exists.

    Parameters
    ----------
    labels : int array, shape (K,)
        Group id ``0..n-1`` of each target taking part (usually one per target),
        -1 for the others.
    goals, scores, unique : arrays indexed by group id, shapes (n, 2), (n,), (n,)
        Placement of each initial group.
    oracle, pairs
        The step's placement oracle and pair table.

    Returns
    -------
    labels, goals, scores, unique
        Final group ids (new ids for merged groups) and placements indexed by id.
    """
    n0 = int(labels.max(initial=-1)) + 1
    cap = 2 * n0  # every merge makes one new id, at most n0 - 1 merges
    g_goal = np.zeros((cap, 2))
    g_score = np.zeros(cap)
    g_unique = np.zeros(cap, dtype=bool)
    g_goal[:n0], g_score[:n0], g_unique[:n0] = goals, scores, unique
    labels = labels.copy()
    inside = labels >= 0
    e = pairs.pairs[pairs.edges]
    e = e[inside[e[:, 0]] & inside[e[:, 1]]]
    next_id = n0
    # placements of unions already computed, by candidate code a * cap + b (a < b)
    seen_code = np.zeros(0, dtype=np.int64)
    seen_goal = np.zeros((0, 2))
    seen_score = np.zeros(0)
    seen_unique = np.zeros(0, dtype=bool)
    while True:
        la, lb = labels[e[:, 0]], labels[e[:, 1]]
        cross = la != lb
        if not cross.any():
            break
        code = np.minimum(la, lb)[cross] * cap + np.maximum(la, lb)[cross]
        code, n_edges = np.unique(code, return_counts=True)
        a, b = code // cap, code % cap
        size = np.bincount(labels[inside], minlength=cap)
        clique = n_edges == size[a] * size[b]
        code, a, b = code[clique], a[clique], b[clique]
        if code.size == 0:
            break
        known, pos = find_sorted(seen_code, code)
        new = np.flatnonzero(~known)
        if new.size:
            n_goal, n_score, n_unique = _place_unions(a[new], b[new], labels, cap, oracle, pairs)
            order = np.argsort(np.concatenate([seen_code, code[new]]), kind="stable")
            seen_code = np.concatenate([seen_code, code[new]])[order]
            seen_goal = np.concatenate([seen_goal, n_goal])[order]
            seen_score = np.concatenate([seen_score, n_score])[order]
            seen_unique = np.concatenate([seen_unique, n_unique])[order]
            pos = np.searchsorted(seen_code, code)
        c_score, c_unique = seen_score[pos], seen_unique[pos]
        ok = (c_score >= oracle.threshold) & c_unique
        if not ok.any():
            break
        code, a, b, pos, c_score = code[ok], a[ok], b[ok], pos[ok], c_score[ok]
        options = np.bincount(np.concatenate([a, b]), minlength=cap)
        rank = np.empty(code.size, dtype=np.int64)
        rank[np.lexsort((code, -c_score, np.minimum(options[a], options[b])))] = np.arange(
            code.size
        )
        best = np.full(cap, code.size, dtype=np.int64)
        np.minimum.at(best, a, rank)
        np.minimum.at(best, b, rank)
        take = (best[a] == rank) & (best[b] == rank)
        a, b, pos = a[take], b[take], pos[take]
        ids = next_id + np.arange(a.size)
        next_id += a.size
        remap = np.arange(cap)
        remap[a], remap[b] = ids, ids
        labels[inside] = remap[labels[inside]]
        g_goal[ids], g_score[ids], g_unique[ids] = seen_goal[pos], seen_score[pos], seen_unique[pos]
    return labels, g_goal, g_score, g_unique


def _place_unions(
    a: IntArray, b: IntArray, labels: IntArray, cap: int, oracle: Oracle, pairs: PairTable
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Placements of the unions of groups ``a[i]`` and ``b[i]``; pairs come from the table."""
    members = _members(labels, cap)
    union = np.concatenate([members[a], members[b]], axis=1)
    size = (union >= 0).sum(axis=1)
    goal = np.zeros((a.size, 2))
    score = np.zeros(a.size)
    uniq = np.zeros(a.size, dtype=bool)
    two = size == 2
    if two.any():
        packed = np.sort(np.where(union[two] >= 0, union[two], np.iinfo(np.int64).max), axis=1)
        found, row = pairs.lookup(packed[:, 0], packed[:, 1])
        goal[two] = pairs.goals[row]
        score[two] = np.where(found, pairs.scores[row], 0.0)
        uniq[two] = found & pairs.unique[row]
    if (~two).any():
        goal[~two], score[~two], uniq[~two] = oracle.place(union[~two])
    return goal, score, uniq
