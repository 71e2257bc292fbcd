"""From a :class:`Scenario` to a running :class:`frontview.sim.Simulator`."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..rng import Seed
from ..sim.simulator import PlannerLike, Simulator
from ..sim.trace import Trace
from .schema import Scenario

__all__ = ["build_planner", "build_simulator", "simulate"]


def build_planner(scenario: Scenario) -> PlannerLike:
    """The scenario's :class:`frontview.scheduling.Planner`.

    Raises
    ------
    ScenarioError
        If the planner rejects the options (e.g. an unknown assignment policy),
        naming the scenario's file and the ``planner`` section.
    """
    from ..scheduling import Planner

    opts = scenario.planner
    try:
        planner: PlannerLike = Planner(
            scenario.view, threshold=opts.threshold, assignment=opts.assignment,
            hysteresis=opts.hysteresis,
        )
    except ValueError as exc:
        file = scenario.source.removeprefix("builtin:")
        raise ScenarioError(f"{file}: planner: {exc}") from None
    return planner


def build_simulator(scenario: Scenario, *, planner: PlannerLike | None = None) -> Simulator:
    """A :class:`Simulator` for ``scenario`` (its planner built unless given)."""
    robots = scenario.robots
    return Simulator(
        spec=scenario.view,
        planner=build_planner(scenario) if planner is None else planner,
        controller=scenario.controller,
        robots=np.array([rb.pose for rb in robots]),
        pans=np.array([rb.heading if rb.pan is None else rb.pan for rb in robots]),
        targets=scenario.targets,
        config=scenario.sim,
        limits=[rb.limits for rb in robots],
        battery=[rb.battery for rb in robots],
        meta={
            "name": scenario.name,
            "description": scenario.description,
            "source": scenario.source,
            "threshold": scenario.planner.threshold,
            "assignment": scenario.planner.assignment,
        },
    )


def simulate(
    scenario: Scenario,
    *,
    seed: Seed = None,
    progress: Callable[[float], None] | None = None,
    planner: Any = None,
) -> Trace:
    """Run ``scenario`` and return its trace.

    Parameters
    ----------
    scenario : Scenario
        From :func:`load_scenario` or :func:`parse_scenario`.
    seed : int or Generator, optional
        Overrides the scenario's own seed.
    progress : callable, optional
        Called with the completed fraction of the run.
    planner : object, optional
        Replaces the scenario's planner (anything with the ``Planner.plan`` signature).
    """
    sim = build_simulator(scenario, planner=planner)
    return sim.run(seed=scenario.seed if seed is None else seed, progress=progress)
