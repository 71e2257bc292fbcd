"""Reference quantities of a run, computed from its trace: the single-camera best view.

The top plots of the paper's Figs. 5 and 7 show the best evaluation one
camera could have of all targets at once: eq. (5) at the optimum of eq. (4)
for the targets present, at every sample. It is a property of the targets'
motion alone, so it is computed here, from the trace, not by the simulation.
In a world the optimum is the region-aware one (free points that see every
target, :func:`frontview.world.optimal_positions_in`); it costs milliseconds
per sample, so it is computed at the first sample of every planning interval
and held until the next.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._validate import FloatArray
from ..evaluation import ViewSpec
from ..placement import optimal_positions
from ..sim.trace import Trace
from ..world.placement import optimal_positions_in
from ..world.region import Region

__all__ = ["MAX_TARGETS", "single_camera_reference", "with_reference"]

MAX_TARGETS = 8
"""Default largest number of targets present for which the reference is computed
(its cost grows with K^2 per sample)."""

_CHUNK = 256  # samples per placement call


def single_camera_reference(
    targets: FloatArray, active: np.ndarray, spec: ViewSpec, *, world: Region | None = None,
    clearance: float = 0.0, plan_bucket: np.ndarray | None = None,
    max_targets: int = MAX_TARGETS,
) -> tuple[FloatArray, FloatArray]:
    """Eq. (5) at the eq. (4) optimum of the targets present, per sample.

    Parameters
    ----------
    targets : ndarray, shape (T, K, 3)
    active : ndarray of bool, shape (T, K)
    spec : ViewSpec
    world : Region, optional
        Place only at free points (``clearance`` from walls) that see every target.
    clearance : float
    plan_bucket : ndarray of int, shape (T,), optional
        The planning interval of each sample; with a world, the reference is
        computed at the first sample of each interval and held.
    max_targets : int
        NaN where more targets than this (or none) are present.

    Returns
    -------
    scores : ndarray, shape (T,)
    positions : ndarray, shape (T, 2)

    Examples
    --------
    The paper's Fig. 3 scene: two targets 2 m apart, both facing +y.

    >>> tg = np.array([[[-1.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]]])
    >>> s, p = single_camera_reference(tg, np.ones((1, 2), dtype=bool), ViewSpec(2.0, 0.4))
    >>> round(float(s[0]), 4), p[0].round(3).tolist()
    (0.8713, [0.0, 1.746])
    """
    n = targets.shape[0]
    scores, positions = np.full(n, np.nan), np.full((n, 2), np.nan)
    count = active.sum(axis=1)
    todo = (count >= 1) & (count <= max_targets)
    held = world is not None and plan_bucket is not None
    if held:
        assert plan_bucket is not None
        todo &= np.concatenate([[True], plan_bucket[1:] != plan_bucket[:-1]])
    rows = np.flatnonzero(todo)
    if rows.size == 0:
        return scores, positions
    # the present targets first in each row, padded with a copy of the first one
    width = int(count[rows].max())
    order = np.argsort(~active[rows], axis=1, kind="stable")[:, :width]
    mask = np.take_along_axis(active[rows], order, axis=1)
    packed = np.take_along_axis(targets[rows], order[..., None], axis=1)
    packed = np.where(mask[..., None], packed, packed[:, :1])
    full = bool(mask.all())
    for lo in range(0, rows.size, _CHUNK):
        sl = slice(lo, lo + _CHUNK)
        sub = None if full else mask[sl]
        if world is None:
            batch = optimal_positions(packed[sl], spec, mask=sub)
        else:
            batch = optimal_positions_in(world, packed[sl], spec, mask=sub, clearance=clearance)
        scores[rows[sl]] = batch.scores
        positions[rows[sl]] = batch.positions
    if held:  # hold each planning step's value until the next
        last = np.maximum.accumulate(np.where(todo, np.arange(n), -1))
        ok = (last >= 0) & (count >= 1) & (count <= max_targets)
        src = np.maximum(last, 0)
        scores = np.where(ok, scores[src], np.nan)
        positions = np.where(ok[:, None], positions[src], np.nan)
    return scores, positions


def with_reference(trace: Trace) -> Trace:
    """``trace`` with :attr:`~Trace.single_camera_best` and ``single_camera_goal`` filled.

    A trace that has them is returned as it is. The settings come from the
    trace: its spec and world, ``meta["dt"]`` and ``meta["plan_dt"]`` (the
    planning intervals), ``meta["navigation"]`` (the placement clearance:
    radius plus path margin) and ``meta["single_camera_max_targets"]``.
    """
    if trace.single_camera_best is not None and trace.single_camera_goal is not None:
        return trace
    meta = trace.meta
    bucket = None
    if "dt" in meta and "plan_dt" in meta and len(trace.t):
        steps = np.rint(np.asarray(trace.t) / float(meta["dt"])).astype(np.int64)
        bucket = steps // max(1, round(float(meta["plan_dt"]) / float(meta["dt"])))
    nav = meta.get("navigation") or {}
    clearance = float(nav.get("radius", 0.0)) + float(nav.get("path_margin", 0.0))
    best, goal = single_camera_reference(
        np.asarray(trace.targets), trace.present, trace.spec, world=trace.world,
        clearance=clearance, plan_bucket=bucket,
        max_targets=int(meta.get("single_camera_max_targets", MAX_TARGETS)),
    )
    return dataclasses.replace(trace, single_camera_best=best, single_camera_goal=goal)
