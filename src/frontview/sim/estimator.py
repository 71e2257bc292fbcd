"""Target estimation, step (1) of the paper's loop: a hook for perception modules.

An estimator is any object with ``estimate(t, true_targets, rng) -> (K, 3)``.
The simulator calls it once every planning step ``dT`` with the true target
poses and its own random stream; the planner sees only the estimate.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from .._validate import FloatArray

__all__ = ["Estimator", "GroundTruth"]


@runtime_checkable
class Estimator(Protocol):
    """What the simulator needs from a target estimator."""

    def estimate(
        self, t: float, true_targets: FloatArray, rng: np.random.Generator
    ) -> FloatArray:
        """Estimated poses ``(K, 3)`` of the targets at time ``t`` (s)."""
        ...


class GroundTruth:
    """The exact poses: the paper's assumption that target states are known.

    Examples
    --------
    >>> GroundTruth().estimate(0.0, np.array([[1.0, 2.0, 0.5]]), np.random.default_rng(0))
    array([[1. , 2. , 0.5]])
    """

    def estimate(
        self, t: float, true_targets: FloatArray, rng: np.random.Generator
    ) -> FloatArray:
        """A copy of ``true_targets``."""
        return np.array(true_targets, dtype=np.float64, copy=True)

    def __repr__(self) -> str:
        return "GroundTruth()"
