"""GOSPA: how far a set of track estimates is from the set of true targets, per step.

The generalised optimal sub-pattern assignment metric (Rahmathullah,
García-Fernández and Svensson, 2017, arXiv:1601.05585) with cut-off ``c``,
order ``p`` and ``alpha = 2``::

    GOSPA = ( min_gamma  sum_{(i, j) in gamma} d(x_i, y_j)^p
              + c^p / 2 * (|X| + |Y| - 2 |gamma|) )^(1/p)

over assignments ``gamma`` of truths to estimates with ``d < c``: the
localisation error of the matched pairs, plus ``c^p / 2`` for every missed
target and every false track. It is the metric Stone Soup's ``GOSPAMetric``
computes (its ``alpha`` is fixed at 2), and a test checks that the two agree
on the same tracks. The optimal assignment is scipy's
:func:`~scipy.optimize.linear_sum_assignment` on ``min(d, c)^p``; a pair at
``d >= c`` counts as one miss and one false track (the same cost at
``alpha = 2``).

The same assignment says which track stands for which true target at a step,
and the simulator scores with it (:func:`match_targets`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._validate import FloatArray, positive
from ..errors import ParameterError

__all__ = ["Gospa", "gospa", "match_targets"]


@dataclass(frozen=True, repr=False)
class Gospa:
    """One step's GOSPA and its parts (Stone Soup's names).

    Attributes
    ----------
    distance : float
        The metric.
    localisation : float
        ``sum d^p`` over the matched pairs (not rooted).
    missed, false : float
        ``c^p / 2`` times the number of missed targets and of false tracks.
    assignment : ndarray of int, shape (K,)
        The estimate matched to each truth (within ``c``), -1 for none.
    """

    distance: float
    localisation: float
    missed: float
    false: float
    assignment: np.ndarray

    def __repr__(self) -> str:
        return (f"Gospa(distance={self.distance:.4g}, localisation={self.localisation:.4g}, "
                f"missed={self.missed:.4g}, false={self.false:.4g})")


def _check(c: float, p: float) -> None:
    positive("gospa", "c", c)
    if not isinstance(p, (int, float)) or isinstance(p, bool) or not 1.0 <= p < np.inf:
        raise ParameterError(f"gospa: p must be in [1, inf), got {p!r}")


def gospa(truth: Any, estimates: Any, *, c: float = 1.0, p: float = 1.0) -> Gospa:
    """GOSPA (``alpha = 2``) between true positions ``(K, d)`` and estimates ``(J, d)``.

    Examples
    --------
    Two targets, one track 0.3 m off the first and one false track far away,
    c = 1, p = 1: 0.3 + (1 missed + 1 false) / 2 = 1.3.

    >>> g = gospa([[0.0, 0.0], [5.0, 0.0]], [[0.3, 0.0], [20.0, 0.0]], c=1.0, p=1)
    >>> round(g.distance, 12), g.missed, g.false, g.assignment.tolist()
    (1.3, 0.5, 0.5, [0, -1])
    """
    _check(c, p)
    x = np.asarray(truth, dtype=np.float64)
    y = np.asarray(estimates, dtype=np.float64)
    x = x.reshape(len(x), -1) if x.size else np.empty((len(x), 2))
    y = y.reshape(len(y), -1) if y.size else np.empty((len(y), 2))
    k, j = x.shape[0], y.shape[0]
    half = c**p / 2.0
    assignment = np.full(k, -1, dtype=np.int64)
    if k == 0 or j == 0:
        return Gospa(float((half * (k + j)) ** (1.0 / p)), 0.0, half * k, half * j, assignment)
    d = np.sqrt(((x[:, None, :] - y[None, :, :]) ** 2).sum(axis=-1))
    cost = np.minimum(d, c) ** p
    rows, cols = linear_sum_assignment(cost)
    inside = d[rows, cols] < c
    assignment[rows[inside]] = cols[inside]
    n_pairs = int(inside.sum())
    loc = float(cost[rows[inside], cols[inside]].sum())
    missed, false = half * (k - n_pairs), half * (j - n_pairs)
    return Gospa(float((loc + missed + false) ** (1.0 / p)), loc, missed, false, assignment)


def match_targets(truth: FloatArray, estimates: FloatArray, *, c: float,
                  p: float = 1.0) -> tuple[np.ndarray, float]:
    """The estimate matched to each true target, and the step's GOSPA.

    Parameters
    ----------
    truth : ndarray, shape (K, >=2)
        True positions; NaN rows (targets not present) are left out and get -1.
    estimates : ndarray, shape (J, >=2)
    c, p : float

    Returns
    -------
    assignment : ndarray of int, shape (K,)
        Row of ``estimates`` matched to each target (within ``c``), -1 for none.
    distance : float
        GOSPA over the present targets.

    Examples
    --------
    >>> rows, dist = match_targets(np.array([[0.0, 0.0], [np.nan, np.nan], [3.0, 0.0]]),
    ...                            np.array([[3.1, 0.0], [0.0, 0.2]]), c=1.0)
    >>> rows.tolist(), round(dist, 12)
    ([1, -1, 0], 0.3)
    """
    present = np.flatnonzero(np.isfinite(truth[:, 0]))
    g = gospa(truth[present, :2], estimates[:, :2], c=c, p=p)
    out = np.full(truth.shape[0], -1, dtype=np.int64)
    out[present] = g.assignment
    return out, g.distance
