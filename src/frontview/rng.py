"""Seeding: one place turns a seed into a :class:`numpy.random.Generator`."""

from __future__ import annotations

import numpy as np

from .errors import ParameterTypeError

Seed = int | np.random.Generator | None

__all__ = ["Seed", "make_rng"]


def make_rng(seed: Seed = None) -> np.random.Generator:
    """Return a Generator for ``seed`` (an int, a Generator passed through, or None).

    Examples
    --------
    >>> int(make_rng(3).integers(100)) == int(make_rng(3).integers(100))
    True
    """
    if isinstance(seed, bool):
        raise ParameterTypeError(f"seed must be an int, a Generator or None, got {seed!r}")
    return np.random.default_rng(seed)
