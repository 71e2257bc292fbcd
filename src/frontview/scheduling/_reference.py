"""The planning step of Section IV.B as plain Python loops: the reference of the fast planner.

:func:`naive_plan` makes the same decisions as :meth:`Planner.plan` (with
``grouping="auto"`` and no previous plan) the straightforward way: every pair
of targets is examined in a double loop, every candidate group is placed by its
own call of the eq. (4)-(5) solver, components are found by union-find, the
exact partition is a memoised recursion over bitmasks, the scalable merge and
the greedy assignment are loops over groups and robot-goal pairs. No k-d tree,
no batching, no pair screen, no reduced assignment problem.

It exists for two reasons: the tests check that the planner's fast paths give
the same plan on small scenes, and ``frontview bench planning`` times it against
the planner in the same run (on the small sizes; it grows like K^2 and M K).
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..errors import ParameterError
from ..evaluation import ViewSpec, evaluate
from ..placement import UNIQUE_RTOL, optimal_positions
from ._exact import _MIN_SPAN, _QMAX, _SUM_SPAN
from ._oracle import pair_distance_bound
from .base import Plan

__all__ = ["naive_plan"]

Group = tuple[int, ...]


class _Placements:
    """Placement of one group at a time (goal, score, unique), memoised by group."""

    def __init__(self, targets: np.ndarray, spec: ViewSpec, unique_rtol: float) -> None:
        self.targets, self.spec, self.rtol = targets, spec, unique_rtol
        self.memo: dict[Group, tuple[np.ndarray, float, bool]] = {}

    def __call__(self, group: Group) -> tuple[np.ndarray, float, bool]:
        if group not in self.memo:
            if len(group) == 1:  # closed form, capped at max_range (see singleton_goals)
                x, y, phi = self.targets[group[0]]
                dist = self.spec.d_opt
                if self.spec.max_range is not None:
                    dist = min(dist, self.spec.max_range)
                psi = phi + self.spec.facing_offset
                goal = np.array([x + dist * math.cos(psi), y + dist * math.sin(psi)])
                self.memo[group] = (goal, float(evaluate(goal, self.targets[group[0]],
                                                         self.spec)), True)
            else:
                one = optimal_positions(self.targets[list(group)][None], self.spec,
                                        unique_rtol=self.rtol)
                self.memo[group] = (one.positions[0], float(one.scores[0]), bool(one.unique[0]))
        return self.memo[group]


def _quantised(score: float) -> int:
    return int(np.rint(min(max(score, 0.0), 1.0) * _QMAX))


def _exact_partition(
    block: list[int], place: _Placements, edge: dict[Group, bool], threshold: float
) -> list[Group]:
    """Fewest feasible groups of ``block`` (sorted), tie-broken as ``TIE_BREAK`` says."""
    n = len(block)
    sfeas: dict[int, bool] = {}
    feas: dict[int, bool] = {}
    score: dict[int, float] = {}

    def group_of(mask: int) -> Group:
        return tuple(block[i] for i in range(n) if mask >> i & 1)

    for i in range(n):
        sfeas[1 << i] = feas[1 << i] = True
        score[1 << i] = place((block[i],))[1]
    for i, j in itertools.combinations(range(n), 2):
        mask, group = (1 << i) | (1 << j), (block[i], block[j])
        sfeas[mask] = edge.get(group, False)
        feas[mask] = sfeas[mask] and place(group)[2]
        score[mask] = place(group)[1] if group in edge else 0.0
    for k in range(3, n + 1):  # apriori: place a k-set only if all its (k-1)-subsets pass
        found = False
        for combo in itertools.combinations(range(n), k):
            mask = sum(1 << i for i in combo)
            if all(sfeas.get(mask & ~(1 << i), False) for i in combo):
                found = True
                _, s, unique = place(group_of(mask))
                score[mask], sfeas[mask] = s, s >= threshold
                feas[mask] = sfeas[mask] and unique
        if not found:
            break
    best: dict[int, tuple[int, int, int, int]] = {0: (0, 0, _QMAX + 1, 0)}  # cnt, sum, min
    for m in range(1, 1 << n):
        low = m & -m
        choice: tuple[int, int, int, int] | None = None
        key_best: tuple[int, int, int] | None = None
        s = 0
        while True:  # submasks of m in increasing order
            s = (s - m) & m
            if s == 0:
                break
            if not s & low or not feas.get(s, False):
                continue
            cnt, total, low_q, _ = best[m ^ s]
            q = _quantised(score[s])
            cand = (cnt + 1, total + q, min(low_q, q))
            key = (cand[0], _SUM_SPAN - cand[1], _MIN_SPAN - cand[2])
            if key_best is None or key < key_best:
                key_best, choice = key, (*cand, s)
        assert choice is not None  # singletons are always feasible
        best[m] = choice
    groups, left = [], (1 << n) - 1
    while left:
        s = best[left][3]
        groups.append(group_of(s))
        left ^= s
    return groups


def _greedy_merge(
    members: list[int], place: _Placements, edge: dict[Group, bool], threshold: float
) -> list[Group]:
    """The scalable merge of ``_merge.merge_groups``, one candidate at a time."""
    n0 = len(members)
    cap = 2 * n0
    groups: dict[int, Group] = {i: (t,) for i, t in enumerate(members)}
    next_id = n0
    while True:
        ids = sorted(groups)
        candidates = []
        for a, b in itertools.combinations(ids, 2):
            pairs = [tuple(sorted((s, t))) for s in groups[a] for t in groups[b]]
            if all(edge.get(p, False) for p in pairs):  # every pair may share: a clique
                union = tuple(sorted(groups[a] + groups[b]))
                _, s, unique = place(union)
                if s >= threshold and unique:
                    candidates.append((a, b, s))
        if not candidates:
            break
        options: dict[int, int] = {}
        for a, b, _ in candidates:
            options[a] = options.get(a, 0) + 1
            options[b] = options.get(b, 0) + 1
        ranked = sorted(candidates, key=lambda c: (min(options[c[0]], options[c[1]]), -c[2],
                                                   c[0] * cap + c[1]))
        rank = {(a, b): r for r, (a, b, _) in enumerate(ranked)}
        first: dict[int, int] = {}
        for (a, b), r in rank.items():
            first[a] = min(first.get(a, r), r)
            first[b] = min(first.get(b, r), r)
        for a, b, _ in sorted(candidates, key=lambda c: c[0] * cap + c[1]):
            if first[a] == rank[(a, b)] and first[b] == rank[(a, b)]:
                groups[next_id] = tuple(sorted(groups.pop(a) + groups.pop(b)))
                next_id += 1
    return list(groups.values())


def naive_plan(
    robots: Any,
    targets: Any,
    spec: ViewSpec,
    *,
    threshold: float = 0.5,
    policy: str = "greedy",
    exact_limit: int = 8,
    unique_rtol: float = UNIQUE_RTOL,
) -> Plan:
    """One planning step (group, place, assign) with plain loops; see the module docstring.

    Parameters
    ----------
    robots : array_like, shape (M, >=2)
    targets : array_like, shape (K, 3)
    spec : ViewSpec
    threshold, exact_limit, unique_rtol
        As for :class:`~frontview.scheduling.Planner`.
    policy : {"greedy", "hungarian"}
        ``"greedy"``: closest free robot/goal pair first, by a loop over all sorted
        pairs; ``"hungarian"``: ``linear_sum_assignment`` on the full matrix.

    Returns
    -------
    Plan

    Examples
    --------
    >>> plan = naive_plan([[0.0, 3.0], [4.0, 0.0]],
    ...                   [[0.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]], ViewSpec(2.0, 0.4))
    >>> plan.groups, plan.assignment, plan.released
    (((0, 1),), array([0]), (1,))
    """
    pos = np.asarray(robots, dtype=float)
    pos = pos[:, :2] if pos.size else np.zeros((0, 2))
    tgt = np.asarray(targets, dtype=float).reshape(-1, 3)
    k = len(tgt)
    place = _Placements(tgt, spec, unique_rtol)
    bound = pair_distance_bound(spec, threshold)
    edge: dict[Group, bool] = {}
    for i in range(k):
        for j in range(i + 1, k):
            if math.hypot(tgt[j, 0] - tgt[i, 0], tgt[j, 1] - tgt[i, 1]) <= bound:
                edge[(i, j)] = place((i, j))[1] >= threshold
    parent = list(range(k))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for (i, j), ok in edge.items():
        if ok:
            parent[root(i)] = root(j)
    components: dict[int, list[int]] = {}
    for i in range(k):
        components.setdefault(root(i), []).append(i)
    groups: list[Group] = []
    exact = True  # a proved minimum unless the merge ran on a component of 3 or more
    for block in components.values():
        if len(block) <= exact_limit:
            groups += _exact_partition(block, place, edge, threshold)
        else:
            groups += _greedy_merge(block, place, edge, threshold)
            exact = exact and len(block) <= 2
    groups.sort(key=lambda g: g[0])
    goals = np.array([place(g)[0] for g in groups]).reshape(-1, 2)
    scores = np.array([place(g)[1] for g in groups])
    unique = np.array([place(g)[2] for g in groups], dtype=bool)
    # step 3: serve groups by priority (more targets, higher score, lower index)
    order = sorted(range(len(groups)), key=lambda g: (-len(groups[g]), -scores[g], g))
    served = sorted(order[:min(len(groups), len(pos))])
    assignment = np.full(len(groups), -1, dtype=np.int64)
    if policy == "greedy":
        pairs = sorted(
            (math.sqrt((pos[r, 0] - goals[g, 0]) ** 2 + (pos[r, 1] - goals[g, 1]) ** 2), r, g)
            for r in range(len(pos)) for g in served
        )
        busy: set[int] = set()
        for _, r, g in pairs:
            if assignment[g] < 0 and r not in busy:
                assignment[g] = r
                busy.add(r)
    elif policy == "hungarian":
        cost = np.array([[math.dist(pos[r], goals[g]) for g in served] for r in range(len(pos))])
        rows, cols = linear_sum_assignment(cost.reshape(len(pos), len(served)))
        assignment[np.asarray(served)[cols]] = rows
    else:
        raise ParameterError(f"naive_plan supports policy 'greedy' or 'hungarian', got {policy!r}")
    return Plan(groups=tuple(groups), goals=goals, scores=scores, unique=unique,
                assignment=assignment, n_robots=len(pos), n_targets=k,
                exact=exact, policy=policy)
