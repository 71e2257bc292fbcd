"""Where the targets go: every target's path over a run, drawn once from its own stream."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..targets.base import MotionModel

__all__ = ["sample_target_paths"]


def sample_target_paths(
    targets: Sequence[MotionModel], times: FloatArray, rng: np.random.Generator, *,
    traffic: Any = None, world: Any = None,
) -> FloatArray:
    """Poses ``(T, K, 3)`` of the fixed targets, then the visitors of ``traffic`` in ``world``.

    Each fixed target samples from a child stream of ``rng``; the visitors'
    streams branch off after them, so adding traffic leaves the fixed targets'
    paths as they were. An absent visitor's rows are NaN. The simulation and
    a team's world node draw the same paths from the same seed with it.

    Examples
    --------
    >>> from frontview.targets import ConstantVelocity
    >>> p = sample_target_paths([ConstantVelocity(start=(0, 0), velocity=(1, 0))],
    ...                         np.array([0.0, 0.5]), np.random.default_rng(0))
    >>> p.shape, p[1, 0, :2].tolist()
    ((2, 1, 3), [0.5, 0.0])
    """
    k = len(targets)
    paths = np.stack(
        [mod.sample(times, r) for mod, r in zip(targets, rng.spawn(k), strict=True)], axis=1,
    ) if k else np.zeros((len(times), 0, 3))
    if traffic is not None and world is not None:
        visits = traffic.sample(world, times, seed=rng.spawn(1)[0])
        paths = np.concatenate([paths, visits.poses], axis=1)
    return paths
