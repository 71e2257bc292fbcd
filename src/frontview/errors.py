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
    "ParameterError",
    "ParameterTypeError",
    "PlanningError",
    "ScenarioError",
    "SimulationError",
    "UnknownNameError",
]


class FrontviewError(Exception):
    """Base class of every error frontview raises on purpose.

    The command line reports these as bad input (exit status 2); anything else
    that escapes is an internal error.
    """


class ParameterError(FrontviewError, ValueError):
    """A parameter object's field is out of its domain (``ViewSpec.sigma must be > 0, got -1``)."""


class ParameterTypeError(FrontviewError, TypeError):
    """A parameter has the wrong type (a string where a number belongs)."""


class UnknownNameError(FrontviewError, ValueError):
    """A name is not registered (a controller, policy, body, ...); the message suggests one."""


class SimulationError(FrontviewError, ValueError):
    """A simulation was used out of order (stepped after its end, before its reset)."""


class InputShapeError(FrontviewError, ValueError):
    """An array argument has the wrong shape."""


class NonFiniteError(FrontviewError, ValueError):
    """An array argument holds NaN or infinity."""


class ScenarioError(FrontviewError, ValueError):
    """A scenario or input file is invalid; the message names file and key path."""


class PlanningError(FrontviewError, ValueError):
    """Planner options or inputs are inconsistent."""
