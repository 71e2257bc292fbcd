"""Scoring a sample from the truth: each camera's and each target's evaluation.

The truth scores the run: the cameras' true positions and actual pan angles
against the true target poses. In a world a target counts only with a clear
line of sight; with a field of view it must be in the image at the actual pan
(:func:`frontview.world.evaluate_in_view`).
"""

from __future__ import annotations

import numpy as np

from .._validate import FloatArray
from ..evaluation import ViewSpec, _evaluate_pairs
from ..world._geometry import EdgeIndex
from ..world.region import Region
from ..world.visibility import in_field_of_view

__all__ = ["score_sample"]

_SIGHT: dict[int, tuple[Region, EdgeIndex]] = {}


def _sight_lines(world: Region) -> EdgeIndex:
    """The wall edges of ``world`` indexed for sight checks (kept for the last few worlds)."""
    entry = _SIGHT.get(id(world))
    if entry is None or entry[0] is not world:
        if len(_SIGHT) >= 4:
            _SIGHT.clear()
        entry = _SIGHT[id(world)] = (world, EdgeIndex(world.edges))
    return entry[1]


def score_sample(
    positions: FloatArray, pan: FloatArray, observer: np.ndarray, targets: FloatArray,
    present: np.ndarray, spec: ViewSpec, world: Region | None,
) -> tuple[FloatArray, FloatArray]:
    """Eq. (5) per camera and eq. (3) per target for one sample.

    Parameters
    ----------
    positions : ndarray, shape (M, >=2)
        True camera positions.
    pan : ndarray, shape (M,)
        Actual pan angles (world frame).
    observer : ndarray of int, shape (K,)
        Robot observing each target (-1: none).
    targets : ndarray, shape (K, 3)
        True target poses (NaN rows for absent targets).
    present : ndarray of bool, shape (K,)
    spec : ViewSpec
    world : Region or None

    Returns
    -------
    camera_eval : ndarray, shape (M,)
        NaN for cameras observing nothing.
    target_eval : ndarray, shape (K,)
        0 when unobserved, NaN when absent.

    Examples
    --------
    >>> cam, tgt = score_sample(np.array([[0.0, 2.0]]), np.array([-np.pi / 2]), np.array([0, -1]),
    ...                         np.array([[0.0, 0.0, np.pi / 2], [5.0, 5.0, 0.0]]),
    ...                         np.array([True, True]), ViewSpec(2.0, 0.4), None)
    >>> cam.tolist(), tgt.tolist()
    ([1.0], [1.0, 0.0])
    """
    m = positions.shape[0]
    seen = observer >= 0
    who = observer[seen]
    pos = positions[who, :2]
    if world is not None:  # occlusion, and the image at the actual pan
        # evaluate_in_view on our own finite arrays, its line of sight by the edge index
        tgt = targets[seen]
        each = _evaluate_pairs(pos, tgt, spec)
        if each.size:
            sight = _sight_lines(world)
            n = len(pos)
            ends = np.concatenate([pos, tgt[:, :2]])
            free = sight.surely_inside_points(ends)  # the raster, then the exact test for the rest
            if not free.all():
                free[~free] = world.is_free(ends[~free])
            clear = free[:n] & free[n:]
            clear[clear] = ~sight.crosses(pos[clear], tgt[clear, :2])
            each = np.where(clear, each, 0.0)
            if spec.fov is not None:
                inside = in_field_of_view(np.column_stack([pos, pan[who]]), tgt, spec.fov)
                each = np.where(inside, each, 0.0)
    else:
        # the kernel of evaluate(): these arrays are ours and finite, no need to check
        each = _evaluate_pairs(pos, targets[seen], spec)
        if spec.fov is not None and each.size:
            inside = in_field_of_view(np.column_stack([pos, pan[who]]), targets[seen], spec.fov)
            each = np.where(inside, each, 0.0)
    target_eval = np.zeros(targets.shape[0])
    target_eval[seen] = each
    target_eval[~present] = np.nan
    cam = np.ones(m)
    np.multiply.at(cam, who, each)
    cam[np.bincount(who, minlength=m) == 0] = np.nan
    return cam, target_eval
