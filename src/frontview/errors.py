"""The frontview error hierarchy.

Every error raised for bad user input derives from :class:`FrontviewError` and
from the matching builtin (``ValueError``, ``TypeError``), so callers can catch
either.
"""

from __future__ import annotations

__all__ = [
    "FrontviewError",
    "InputShapeError",
    "NonFiniteError",
    "PlanningError",
    "ScenarioError",
]


class FrontviewError(Exception):
    """Base class of every error frontview raises on purpose."""


class InputShapeError(FrontviewError, ValueError):
    """An array argument has the wrong shape."""


class NonFiniteError(FrontviewError, ValueError):
    """An array argument holds NaN or infinity."""


class ScenarioError(FrontviewError, ValueError):
    """A scenario or input file is invalid; the message names file and key path."""


class PlanningError(FrontviewError, ValueError):
    """Planner options or inputs are inconsistent."""
