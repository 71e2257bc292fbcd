"""``njit`` for the compiled kernels: numba's, or a decorator that leaves the function as it is.

Only the kernel modules import this (after :func:`frontview.world._kernels.load`
found numba); the plain fallback lets doctest collection import them without it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["njit"]


def _plain(*args: Any, **kwargs: Any) -> Callable[[Any], Any]:
    return lambda fn: fn


try:
    import numba

    njit: Any = numba.njit
except ImportError:  # imported without numba (doctest collection): plain Python functions
    njit = _plain
