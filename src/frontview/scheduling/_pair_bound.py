"""A cheap proof that two targets cannot share a camera, before any placement is run.

Most pairs within :func:`~frontview.scheduling.pair_distance_bound` still cannot
reach the threshold ``t`` together (one walks behind the other, or they face
apart); placing them is most of the cost of step 2. :func:`may_share` rules such
pairs out with a few array operations per pair and never rules out a pair that
can reach ``t`` (``tests/scheduling/test_pair_bound.py`` checks this against the
placement).

The argument. Write ``r_k`` for the camera's distance to target ``k``, ``a = d_opt``
and ``E_k = D_k F_k`` (eq. 1 times eq. 2). Suppose a camera ``x`` has
``E_1 E_2 >= t`` and let ``F >= F_1 F_2`` be any bound on the facing product at
``x``. Then ``D_1 D_2 >= t / F``, i.e. ``(r_1 - a)^2 + (r_2 - a)^2 <= rho^2`` with
``rho^2 = 2 sigma^2 ln(F / t)``, so both ``r_k`` lie in ``[a - rho, a + rho]``
(capped at ``max_range``). On either side of the line through the targets, a
point with given ``r_1, r_2`` sits at the angle ``alpha_1`` from that line seen
from target 1, with ``cos alpha_1 = (r_1^2 + D^2 - r_2^2) / (2 r_1 D)`` (law of
cosines, ``D`` the targets' distance), and likewise for target 2; over the box of
radii, ``alpha_k`` spans an interval computed in closed form below. The facing
factor ``F_k = (1 + cos theta_k) / 2`` is largest where the direction from the
target is closest to the direction it should be seen from, so the interval gives
a new bound ``F' = F_1' F_2'`` with ``F' >= F_1 F_2`` at ``x``. Starting from
``F = 1`` and repeating shrinks ``rho``; if ``F`` falls below ``t`` on both sides,
no such ``x`` exists. Eq. (5)'s ``fov`` cut-off only lowers scores, so it does not
affect the proof.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .._validate import FloatArray
from ..evaluation import ViewSpec

__all__ = ["may_share"]

_ROUNDS = 4  # tightening rounds: more gain little (measured on the benchmark scenes)
_SLACK = 1e-9  # radians and relative score: rounding never turns the test unsound
_TWO_PI = 2.0 * math.pi


def _best_cos(start: FloatArray, length: FloatArray, want: FloatArray) -> FloatArray:
    """Largest ``cos(angle - want)`` over the arcs ``[start, start + length]``."""
    off = np.mod(want - start, _TWO_PI)  # position of ``want`` along the arc
    to_end = np.minimum(np.abs(off - length), _TWO_PI - off)  # to the nearer end
    return np.where(off <= length, 1.0, np.cos(np.minimum(to_end, math.pi)))


def may_share(
    targets: FloatArray, pairs: NDArray[np.int64], spec: ViewSpec, threshold: float
) -> NDArray[np.bool_]:
    """False for pairs proved unable to score ``threshold`` with one camera (see module doc).

    Parameters
    ----------
    targets : ndarray, shape (K, 3)
    pairs : int ndarray, shape (P, 2)
        Target indices.
    spec : ViewSpec
    threshold : float
        In (0, 1].

    Returns
    -------
    ndarray of bool, shape (P,)
        True where the pair may reach ``threshold`` (it must then be placed).

    Examples
    --------
    Side by side and facing the same way they can share; one 3 m behind the
    other they cannot (the camera in front of the first stands in the second's back):

    >>> spec = ViewSpec(2.0, 0.4)
    >>> tg = np.array([[0, 0, np.pi / 2], [1.5, 0, np.pi / 2], [0, 3, np.pi / 2]])
    >>> may_share(tg, np.array([[0, 1], [0, 2]]), spec, 0.5)
    array([ True, False])
    """
    p1, p2 = targets[pairs[:, 0]], targets[pairs[:, 1]]
    ex, ey = p2[:, 0] - p1[:, 0], p2[:, 1] - p1[:, 1]
    dist = np.hypot(ex, ey)
    # (nearly) coincident targets: the angles below are undefined, keep the pair
    close = dist < 1e-9 * spec.d_opt
    dist = np.where(close, 1.0, dist)
    line = np.arctan2(ey, ex)
    want1 = p1[:, 2] + spec.facing_offset  # direction each target should be seen from
    want2 = p2[:, 2] + spec.facing_offset
    top = spec.d_opt + spec.sigma * math.sqrt(2.0 * math.log(1.0 / threshold))
    if spec.max_range is not None:
        top = min(top, spec.max_range)

    def cos_alpha(r: FloatArray, other: FloatArray) -> FloatArray:
        # law of cosines at the target for radii (r, other), clipped to real angles
        return np.clip((r + (dist * dist - other * other) / r) / (2.0 * dist), -1.0, 1.0)

    # row 0: cameras left of the line from target 1 to target 2, row 1: right of it
    left = np.array([[True], [False]])
    bound = np.ones((2, len(pairs)))
    for _ in range(_ROUNDS):
        rho = spec.sigma * np.sqrt(2.0 * np.log(np.maximum(bound / threshold, 1.0)))
        lo = np.maximum(spec.d_opt - rho, 1e-12 * spec.d_opt)
        hi = np.minimum(spec.d_opt + rho, top)
        # cos(alpha) falls with the other radius; in its own radius r it is convex with
        # its minimum at r = sqrt(D^2 - other^2): its extremes over the box [lo, hi]^2
        inner = np.sqrt(np.maximum(dist * dist - hi * hi, 0.0))
        widest = np.where(dist > hi, cos_alpha(np.clip(inner, lo, hi), hi), cos_alpha(lo, hi))
        narrowest = np.maximum(cos_alpha(lo, lo), cos_alpha(hi, lo))
        a_min = np.arccos(narrowest) - _SLACK
        a_max = np.arccos(widest) + _SLACK
        # directions from target 1 (line +- alpha_1) and from target 2 (line + pi -+ alpha_2)
        from1 = line + np.where(left, a_min, -a_max)
        from2 = line + math.pi + np.where(left, -a_max, a_min)
        span = a_max - a_min
        facing = (1.0 + _best_cos(from1, span, want1)) * (1.0 + _best_cos(from2, span, want2))
        bound = np.where(lo > hi, 0.0, np.minimum(bound, 0.25 * facing))
    return close | (bound.max(axis=0) * (1.0 + _SLACK) >= threshold)
