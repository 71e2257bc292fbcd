"""Exact step 2 on small blocks of targets: enumerate feasible groups, then partition.

For a block of ``n <= 12`` targets every subset is a bitmask. Groups are
enumerated level by level (apriori): a subset of ``k`` targets is placed only
when all its ``k - 1``-subsets are score-feasible, which loses nothing because
scores never rise when a target joins (each ``E_k <= 1``). A dynamic programme
over bitmasks then finds the partition into feasible groups with the fewest
groups, tie-broken by :data:`TIE_BREAK`. Blocks of equal size are processed
together, so the work is a few array operations per bitmask, not per block.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._validate import FloatArray
from ._oracle import BoolArray, IntArray, Oracle, PairTable

EXACT_MAX = 12
"""Largest block the exact search accepts (the DP visits ``3**n / 2`` mask pairs)."""

TIE_BREAK = (
    "among partitions with the fewest groups, the largest sum of group scores, then the "
    "largest minimum group score (scores compared to 1e-6), then the first found when groups "
    "are built around the lowest-indexed target"
)

_QMAX = 10**6  # scores are compared as integers in units of 1e-6
_SUM_SPAN = (1 << 24) - 1  # > EXACT_MAX * _QMAX
_MIN_SPAN = (1 << 21) - 1  # > _QMAX + 1
_NO = np.iinfo(np.int64).max


@dataclass(frozen=True)
class _Tables:
    """Bitmask tables for blocks of ``n`` targets (index ``k`` = subsets of size k)."""

    masks: list[IntArray]  # masks with k bits
    bits: list[IntArray]  # (n_k, k) local indices of those bits, ascending
    subs: list[IntArray]  # (n_k, k) each mask with one bit removed
    # (n_k, 2**(k-1)): per mask with k bits, its submasks holding its lowest bit, ascending
    dp_subs: list[IntArray]


@lru_cache(maxsize=EXACT_MAX + 1)
def _tables(n: int) -> _Tables:
    every = np.arange(1 << n, dtype=np.int64)
    shifts = np.arange(n, dtype=np.int64)
    has_bit = ((every[:, None] >> shifts) & 1).astype(bool)
    pop = has_bit.sum(axis=1)
    masks, bits, subs = [], [], []
    for k in range(n + 1):
        mk = every[pop == k]
        bk = np.nonzero(has_bit[mk])[1].reshape(mk.size, k).astype(np.int64)
        masks.append(mk)
        bits.append(bk)
        subs.append(mk[:, None] & ~(np.int64(1) << bk))
    dp_subs = [np.zeros((1, 0), dtype=np.int64)]
    for k in range(1, n + 1):
        # row i of ``pick`` selects a subset of the k - 1 higher bits; counting i upwards
        # counts the submasks upwards too, since the bits are in ascending order
        pick = (np.arange(1 << (k - 1))[:, None] >> np.arange(k - 1)) & 1
        higher = np.int64(1) << bits[k][:, 1:]  # (n_k, k - 1)
        dp_subs.append((np.int64(1) << bits[k][:, :1]) + higher @ pick.T.astype(np.int64))
    return _Tables(masks, bits, subs, dp_subs)


@dataclass
class _Blocks:
    """All blocks of one size ``n``: per-subset placement results, (C, 2**n)."""

    idx: IntArray  # (C, n) global target indices, ascending per row
    sfeas: BoolArray  # score >= threshold
    feas: BoolArray  # and unique
    score: FloatArray
    goal: FloatArray  # (C, 2**n, 2)


def _init_blocks(idx: IntArray, oracle: Oracle, pairs: PairTable) -> _Blocks:
    c, n = idx.shape
    full = 1 << n
    st = _Blocks(
        idx=idx,
        sfeas=np.zeros((c, full), dtype=bool),
        feas=np.zeros((c, full), dtype=bool),
        score=np.zeros((c, full)),
        goal=np.zeros((c, full, 2)),
    )
    one = np.int64(1) << np.arange(n, dtype=np.int64)
    st.sfeas[:, one] = True  # one camera per target is always acceptable
    st.feas[:, one] = True
    st.score[:, one] = oracle.singleton_scores[idx]
    st.goal[:, one] = oracle.singleton_goals[idx]
    if n >= 2:
        t = _tables(n)
        m2, b2 = t.masks[2], t.bits[2]
        found, row = pairs.lookup(idx[:, b2[:, 0]], idx[:, b2[:, 1]])
        ok = found & pairs.edges[row]
        st.sfeas[:, m2] = ok
        st.feas[:, m2] = ok & pairs.unique[row]
        st.score[:, m2] = np.where(found, pairs.scores[row], 0.0)
        st.goal[:, m2] = pairs.goals[row]
    return st


def _enumerate(states: dict[int, _Blocks], oracle: Oracle) -> None:
    """Place every candidate group of 3 or more targets, level by level."""
    for k in range(3, max(states) + 1):
        requests: list[tuple[_Blocks, IntArray, IntArray]] = []
        rows: list[IntArray] = []
        for n, st in states.items():
            if n < k:
                continue
            t = _tables(n)
            cand = st.sfeas[:, t.subs[k]].all(axis=2)  # (C, n_k): all k-1 subsets pass
            c, j = np.nonzero(cand)
            if c.size:
                requests.append((st, c, t.masks[k][j]))
                rows.append(st.idx[c[:, None], t.bits[k][j]])
        if not requests:
            return  # no k-group passes, so no larger one can
        goals, scores, unique = oracle.place(np.concatenate(rows))
        start = 0
        for st, c, m in requests:
            sl = slice(start, start + c.size)
            start += c.size
            st.score[c, m] = scores[sl]
            st.goal[c, m] = goals[sl]
            st.sfeas[c, m] = scores[sl] >= oracle.threshold
            st.feas[c, m] = st.sfeas[c, m] & unique[sl]


def _partition(st: _Blocks) -> tuple[IntArray, IntArray]:
    """Optimal partition of every block: returns (block row, group mask) pairs."""
    c, n = st.idx.shape
    full = 1 << n
    t = _tables(n)
    q = np.rint(np.clip(st.score, 0.0, 1.0) * _QMAX).astype(np.int64)
    f_cnt = np.zeros((c, full), dtype=np.int64)
    f_sum = np.zeros((c, full), dtype=np.int64)
    f_min = np.full((c, full), _QMAX + 1, dtype=np.int64)
    choice = np.zeros((c, full), dtype=np.int64)
    rows = np.arange(c)
    # masks with k bits only need masks with fewer bits: one level of the DP at a time
    for k in range(1, n + 1):
        masks, subs = t.masks[k], t.dp_subs[k]  # (n_k,), (n_k, 2**(k-1))
        rest = masks[:, None] ^ subs
        cnt = f_cnt[:, rest] + 1  # (C, n_k, 2**(k-1))
        total = f_sum[:, rest] + q[:, subs]
        low = np.minimum(f_min[:, rest], q[:, subs])
        # one integer orders (fewest groups, largest sum, largest minimum)
        key = (cnt << 45) + ((_SUM_SPAN - total) << 21) + (_MIN_SPAN - low)
        key = np.where(st.feas[:, subs], key, _NO)
        j = np.argmin(key, axis=2)  # first minimum: the lowest submask on ties
        best = key.min(axis=2)  # a singleton is always feasible, so best < _NO
        f_cnt[:, masks] = best >> 45  # the key holds the three values: decode them
        f_sum[:, masks] = _SUM_SPAN - ((best >> 21) & _SUM_SPAN)
        f_min[:, masks] = _MIN_SPAN - (best & _MIN_SPAN)
        choice[:, masks] = subs[np.arange(masks.size), j]
    out_c, out_m = [], []
    left = np.full(c, full - 1, dtype=np.int64)
    for _ in range(n):
        alive = left > 0
        if not alive.any():
            break
        g = choice[rows, left]
        out_c.append(rows[alive])
        out_m.append(g[alive])
        left = np.where(alive, left ^ g, 0)
    return np.concatenate(out_c), np.concatenate(out_m)


def solve_blocks(
    blocks: list[IntArray], oracle: Oracle, pairs: PairTable
) -> tuple[list[tuple[int, ...]], FloatArray, FloatArray, BoolArray]:
    """Minimum partition of each block into feasible groups.

    Parameters
    ----------
    blocks : list of int arrays
        Disjoint sets of target indices, each of 1 to :data:`EXACT_MAX` targets.
    oracle, pairs
        The step's placement oracle and pair table.

    Returns
    -------
    groups, goals (G, 2), scores (G,), unique (G,)
    """
    by_size: dict[int, list[IntArray]] = {}
    for block in blocks:
        by_size.setdefault(len(block), []).append(np.sort(block))
    return solve_block_sets({n: np.stack(b) for n, b in by_size.items()}, oracle, pairs)


def solve_block_sets(
    by_size: dict[int, IntArray], oracle: Oracle, pairs: PairTable
) -> tuple[list[tuple[int, ...]], FloatArray, FloatArray, BoolArray]:
    """:func:`solve_blocks` for blocks given as one (C, n) matrix per size n, rows ascending."""
    states = {n: _init_blocks(idx, oracle, pairs) for n, idx in sorted(by_size.items())}
    if not states:
        return [], np.zeros((0, 2)), np.zeros(0), np.zeros(0, dtype=bool)
    _enumerate(states, oracle)
    groups: list[tuple[int, ...]] = []
    goals, scores, unique = [], [], []
    for n, st in states.items():
        c, m = _partition(st)
        has_bit = ((m[:, None] >> np.arange(n)) & 1).astype(bool)
        # each group's members first (ascending), then one Python slice per group
        members = np.sort(np.where(has_bit, st.idx[c], np.iinfo(np.int64).max), axis=1)
        groups += [tuple(row[:size]) for row, size in
                   zip(members.tolist(), has_bit.sum(axis=1).tolist(), strict=True)]
        goals.append(st.goal[c, m])
        scores.append(st.score[c, m])
        unique.append(st.feas[c, m])
    return groups, np.concatenate(goals), np.concatenate(scores), np.concatenate(unique)
