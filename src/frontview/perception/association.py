"""Global-nearest-neighbour association of unlabelled detections to target tracks.

Each robot reports unlabelled detections; a robot sees a target at most once,
but several robots may see the same target. So the assignment is one-to-one
*within each robot's detections* and many-to-one across robots: a
block-diagonal problem, one linear assignment per robot. We solve all blocks
in one call of scipy's sparse Jonker-Volgenant solver
(:func:`scipy.sparse.csgraph.min_weight_full_bipartite_matching`) on the
bipartite graph

* rows: the N detections;
* columns: a (robot, track) slot for every gated pair, plus one "unassigned"
  slot per detection;
* weights: the squared Mahalanobis distance ``d2`` of the innovation for a
  gated pair (``d2 <= gate``), and ``gate`` for staying unassigned.

Only gated pairs become edges, so the graph stays sparse however many robots
and targets there are, and no Python loop runs over robots. Minimising the
total weight is the global nearest neighbour (GNN) rule: no detection farther
than the gate is used, and among the rest the joint assignment with the least
total distance wins. A constant is added to every weight because the sparse
solver treats explicit zeros as missing edges; every row is matched exactly
once, so the constant shifts all totals alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.sparse import csr_array
from scipy.sparse.csgraph import min_weight_full_bipartite_matching

from .._stats import chi2_ppf
from .._validate import FloatArray, as_matrix
from ..errors import InputShapeError, ParameterError

__all__ = ["Association", "associate", "default_gate", "mahalanobis2"]


def default_gate(probability: float = 0.999) -> float:
    """Chi-square gate for 2-d innovations that keeps ``probability`` of true pairs.

    Examples
    --------
    >>> round(default_gate(0.999), 3)
    13.816
    """
    if not 0.0 < probability < 1.0:
        raise ParameterError(f"probability must be in (0, 1), got {probability!r}")
    return float(chi2_ppf(probability, 2))


@dataclass(frozen=True, repr=False)
class Association:
    """Result of :func:`associate`.

    Attributes
    ----------
    track : ndarray of int, shape (N,)
        Track of each detection, -1 when unassigned.
    distance2 : ndarray, shape (N,)
        Squared Mahalanobis distance to the assigned track; NaN when unassigned.
    n_gated : int
        Detection-track pairs inside the gate (the edges of the problem).
    """

    track: np.ndarray
    distance2: FloatArray
    n_gated: int

    def __repr__(self) -> str:
        n = self.track.size
        return f"Association(n={n}, assigned={int((self.track >= 0).sum())}, gated={self.n_gated})"


def mahalanobis2(predicted: Any, innovation_cov: Any, detections: Any, det_var: Any) -> FloatArray:
    """Squared Mahalanobis distances ``(N, K)`` between detections and predicted tracks.

    The innovation covariance of pair (n, k) is ``S_k + det_var[n] I``, or
    ``S_k + det_var[n]`` when ``det_var`` holds full (N, 2, 2) covariances.

    Examples
    --------
    >>> mahalanobis2([[0.0, 0.0]], [np.eye(2)], [[3.0, 4.0]], [0.0])
    array([[25.]])
    """
    pred = as_matrix(predicted, "predicted", 2)
    cov = np.asarray(innovation_cov, dtype=float)
    if cov.shape != (pred.shape[0], 2, 2):
        raise InputShapeError(
            f"innovation_cov must have shape ({pred.shape[0]}, 2, 2), got shape {cov.shape}"
        )
    det = as_matrix(detections, "detections", 2)
    raw = np.asarray(det_var, dtype=float)
    if raw.ndim == 3:  # full detection covariances R_n, (N, 2, 2)
        a = cov[None, :, 0, 0] + raw[:, None, 0, 0]
        b = cov[None, :, 0, 1] + raw[:, None, 0, 1]
        d = cov[None, :, 1, 1] + raw[:, None, 1, 1]
    else:
        var = np.broadcast_to(raw, (det.shape[0],))
        # the entries of S_k + var_n I, (N, K) each, without building (N, K, 2, 2)
        a = cov[None, :, 0, 0] + var[:, None]
        b = np.broadcast_to(cov[None, :, 0, 1], a.shape)
        d = cov[None, :, 1, 1] + var[:, None]
    dx = det[:, None, 0] - pred[None, :, 0]
    dy = det[:, None, 1] - pred[None, :, 1]
    return (d * dx * dx - 2.0 * b * dx * dy + a * dy * dy) / (a * d - b * b)


def associate(
    predicted: Any,
    innovation_cov: Any,
    detections: Any,
    det_var: Any,
    sensor: Any,
    *,
    gate: float | None = None,
) -> Association:
    """Assign detections to tracks: one-to-one per robot, gated, least total distance.

    Parameters
    ----------
    predicted : array_like, shape (K, 2)
        Predicted track positions.
    innovation_cov : array_like, shape (K, 2, 2)
        Track position covariances ``H P H^T`` (the detection noise is added here).
    detections : array_like, shape (N, 2)
    det_var : array_like, shape (N,) or (N, 2, 2)
        Isotropic variance, or full covariance, of each detection.
    sensor : array_like of int, shape (N,)
        The robot that made each detection.
    gate : float, optional
        Largest squared Mahalanobis distance of a pair (default
        :func:`default_gate` at 0.999).

    Returns
    -------
    Association

    Examples
    --------
    Two tracks, one robot seeing both (in swapped order), a second robot seeing one:

    >>> pred = [[0.0, 0.0], [2.0, 0.0]]
    >>> cov = 0.01 * np.stack([np.eye(2)] * 2)
    >>> det = [[2.05, 0.0], [0.02, 0.0], [0.0, 0.03]]
    >>> associate(pred, cov, det, [0.01, 0.01, 0.01], [0, 0, 1]).track.tolist()
    [1, 0, 0]
    """
    g = default_gate() if gate is None else gate
    if not isinstance(g, (int, float)) or not math.isfinite(g) or g <= 0:
        raise ParameterError(f"gate must be > 0, got {gate!r}")
    pred = as_matrix(predicted, "predicted", 2)
    det = as_matrix(detections, "detections", 2)
    n, k = det.shape[0], pred.shape[0]
    sens = np.asarray(sensor)
    if sens.shape != (n,) or (n and not np.issubdtype(sens.dtype, np.integer)):
        raise InputShapeError(f"sensor must be an int array of shape ({n},), got {sens.shape}")
    if n == 0 or k == 0:
        return Association(np.full(n, -1), np.full(n, np.nan), 0)
    d2 = mahalanobis2(pred, innovation_cov, det, det_var)
    _, block = np.unique(sens, return_inverse=True)
    rows, cols = np.nonzero(d2 <= g)
    # only (robot, track) slots that some gated pair reaches become columns
    slots, slot = np.unique(block[rows] * k + cols, return_inverse=True)
    n_slots = slots.size
    dummy = n_slots + np.arange(n)
    weights = np.concatenate([d2[rows, cols], np.full(n, float(g))]) + 1.0
    graph = csr_array(
        (weights, (np.concatenate([rows, np.arange(n)]), np.concatenate([slot, dummy]))),
        shape=(n, n_slots + n),
    )
    row_ind, col_ind = min_weight_full_bipartite_matching(graph)
    track = np.full(n, -1)
    real = col_ind < n_slots
    track[row_ind[real]] = slots[col_ind[real]] % k
    dist = np.full(n, np.nan)
    hit = track >= 0
    dist[hit] = d2[np.flatnonzero(hit), track[hit]]
    return Association(track, dist, int(rows.size))
