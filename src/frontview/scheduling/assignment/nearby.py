"""Step 3 on the robots near the goals: the same answer as the full problem, cheaper.

With M robots and G goals the full problem costs O(M G) to set up and more to
solve. Only robots close to some goal can win one, so :func:`assign_nearby` keeps
the ``k`` nearest free robots of each goal (a k-d tree query) and the incumbents,
solves the policy on that reduced problem, and then *proves* that the robots left
out could not change the answer. When the proof fails (a goal had to take a far
robot) it solves the full problem, so the result is always the full problem's.

The proofs. Every left-out robot is at least ``kth[g]`` (the distance of goal
``g``'s ``k``-th candidate) from goal ``g`` and costs that much (hysteresis only
discounts incumbents, which are kept). Policies whose costs are not distances
(``"energy"``) set ``reduction = None`` and always get the full problem.

* ``reduction = "greedy"`` (pairs taken in increasing cost): if every goal gets
  a robot costing less than its ``kth``, every pair with a left-out robot comes
  after its goal was served and is skipped, so the full run makes the same choices.
* ``reduction = "optimal"`` (minimum total cost): the reduced optimum is optimal
  for the full problem if the assignment LP has dual prices ``u`` (goals) and
  ``v <= 0`` (robots, 0 for idle ones) with ``u_g + v_r <= cost[r, g]``,
  equality on the assignment, and ``u_g <= kth[g]`` (the left-out robots are idle,
  ``v = 0``). The largest ``u`` meeting the upper bounds is a shortest-path
  problem over the goals (Bellman-Ford, vectorised); the proof holds if it also
  meets ``v <= 0``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from ..._validate import FloatArray
from .._oracle import IntArray
from .base import AssignmentProblem, AssignmentRule, apply_hysteresis

__all__ = ["NEARBY_K", "assign_nearby", "distance_matrix"]

NEARBY_K = 8
"""Candidate robots kept per goal by :func:`assign_nearby`."""

_MARGIN = 1e-9  # relative: the k-d tree's distances and ours may differ in the last bits
_MAX_ROUNDS = 40  # Bellman-Ford rounds (each O(G^2)); settles in a few on planner scenes


def distance_matrix(robots: FloatArray, goals: FloatArray) -> FloatArray:
    """Euclidean distances, shape (n, G): ``sqrt(dx^2 + dy^2)`` in one C pass (``cdist``)."""
    return cdist(robots, goals)


def assign_nearby(
    policy: AssignmentRule,
    robots: FloatArray,
    goals: FloatArray,
    energy_used: FloatArray,
    incumbent: IntArray,
    *,
    hysteresis: float,
    hysteresis_distance: float,
    k: int = NEARBY_K,
) -> IntArray:
    """Rows of ``robots`` serving each goal: ``policy.assign`` of the full problem.

    Parameters
    ----------
    policy : AssignmentRule
        Its ``reduction`` decides how the reduced answer is proved (None: the
        full problem is always solved).
    robots : ndarray, shape (n, 2)
        Free robot positions, n >= G.
    goals : ndarray, shape (G, 2)
    energy_used : ndarray, shape (n,)
    incumbent : int ndarray, shape (G,)
        Row of each goal's incumbent robot, -1 for none.
    hysteresis, hysteresis_distance : float
        As in :class:`AssignmentProblem`.
    k : int, optional
        Candidates per goal, at most; fewer when goals are many (``n // (4 G)``),
        and below 2 the full problem is solved directly.

    Returns
    -------
    ndarray of int, shape (G,)

    Examples
    --------
    Fifty robots on a line and two goals near its ends: the reduced problem has
    12 robots (6 per goal) and gives the full problem's answer.

    >>> from frontview.scheduling.assignment import make_assignment_rule
    >>> robots = np.column_stack([np.arange(50.0), np.zeros(50)])
    >>> goals = np.array([[2.2, 1.0], [46.6, 1.0]])
    >>> assign_nearby(make_assignment_rule("greedy"), robots, goals, np.zeros(50),
    ...               np.array([-1, -1]), hysteresis=0.2, hysteresis_distance=0.0)
    array([ 2, 47])
    """
    n, g = robots.shape[0], goals.shape[0]

    def full() -> IntArray:
        problem = AssignmentProblem(
            distances=distance_matrix(robots, goals), energy_used=energy_used,
            incumbent=incumbent, hysteresis=hysteresis, hysteresis_distance=hysteresis_distance,
        )
        return policy.assign(problem)

    rule = policy.reduction
    # fewer candidates when goals are many: the reduced problem must stay small to pay
    k = min(k, n // (4 * g)) if g else 0
    if rule is None or k < 2:
        return full()
    kth, near = cKDTree(robots).query(goals, k=k)
    rows = np.unique(np.concatenate([near.reshape(-1), incumbent[incumbent >= 0]]))
    if rows.size > n // 2 or rows.size < g:
        return full()
    sub_inc = np.where(incumbent >= 0, np.searchsorted(rows, np.maximum(incumbent, 0)), -1)
    problem = AssignmentProblem(
        distances=distance_matrix(robots[rows], goals), energy_used=energy_used[rows],
        incumbent=sub_inc, hysteresis=hysteresis, hysteresis_distance=hysteresis_distance,
    )
    chosen = policy.assign(problem)
    cost = apply_hysteresis(policy.cost(problem), problem)
    floor = kth[:, -1] * (1.0 - _MARGIN)  # least cost of a robot left out, per goal
    proved = (
        _greedy_proof(cost, chosen, floor) if rule == "greedy"
        else _optimal_proof(cost, chosen, floor)
    )
    return rows[chosen] if proved else full()


def _greedy_proof(cost: FloatArray, chosen: IntArray, floor: FloatArray) -> bool:
    """Every goal served below the cost of any robot left out (see the module doc)."""
    return bool(np.all(cost[chosen, np.arange(chosen.size)] < floor))


def _optimal_proof(cost: FloatArray, chosen: IntArray, floor: FloatArray) -> bool:
    """Dual prices that stay valid with the left-out robots exist (see the module doc)."""
    n, g = cost.shape
    cols = np.arange(g)
    held = cost[chosen, cols]  # cost of each goal's robot
    idle = np.ones(n, dtype=bool)
    idle[chosen] = False
    # upper bounds: u_g <= cost of any idle robot for g, and <= the left-out robots' floor
    upper = np.minimum(cost[idle].min(axis=0), floor) if idle.any() else floor.copy()
    # u_h <= u_g + cost[robot of g, h] - held[g]: moving g's robot to h must not pay
    step = cost[chosen] - held[:, None]  # (G, G)
    u = upper
    scale = 1e-12 * (1.0 + float(np.abs(held).max()))
    for _ in range(_MAX_ROUNDS):
        relaxed = np.minimum(u, (u[:, None] + step).min(axis=0))
        if np.array_equal(relaxed, u):
            return bool(np.all(u >= held - scale))  # v_r = held - u_g <= 0
        u = relaxed
        if np.any(u < held - scale):
            return False  # u only falls: v <= 0 cannot be met
    return False  # not settled: let the full problem decide
