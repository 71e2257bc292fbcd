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

__all__ = ["build_planner", "build_simulator", "placement_clearance", "simulate"]


def placement_clearance(scenario: Scenario) -> float:
    """How far camera goals keep from walls in the scenario's world, m.

    The robot's radius plus the navigator's path margin: the distance its
    roadmap keeps, so that a robot can stand exactly on its goal.
    """
    from ..sim.world_mode import DEFAULT_RADIUS
    from ..world.navigation import NavigationParams

    nav = scenario.navigation or NavigationParams(radius=DEFAULT_RADIUS, max_speed=1.0, dt=1.0)
    return nav.radius + nav.path_margin


def build_planner(scenario: Scenario) -> PlannerLike:
    """The scenario's team policy: its ``policy``, else a :class:`frontview.scheduling.Planner`.

    Raises
    ------
    ScenarioError
        If the planner rejects the options (e.g. an unknown assignment policy)
        or the policy cannot be built, naming the scenario's file and section.
    """
    from ..scheduling import Planner

    if scenario.policy is not None:
        from ..policies import PolicyContext

        try:
            policy: PlannerLike = scenario.policy.build(PolicyContext.from_scenario(scenario))
        except ValueError as exc:
            file = scenario.source.removeprefix("builtin:")
            raise ScenarioError(f"{file}: policy: {exc}") from None
        return policy
    opts = scenario.planner
    placer = None
    if scenario.world is not None:  # place only at free points that see the whole group
        from functools import partial

        from ..world.placement import optimal_positions_in

        placer = partial(optimal_positions_in, scenario.world,
                         clearance=placement_clearance(scenario))
    try:
        planner: PlannerLike = Planner(
            scenario.view, threshold=opts.threshold, assignment=opts.assignment,
            hysteresis=opts.hysteresis, placer=placer,
        )
    except ValueError as exc:
        file = scenario.source.removeprefix("builtin:")
        raise ScenarioError(f"{file}: planner: {exc}") from None
    return planner


def build_simulator(scenario: Scenario, *, planner: PlannerLike | None = None) -> Simulator:
    """A :class:`Simulator` for ``scenario`` (its planner built unless given).

    With a ``perception`` section, the simulator gets a fresh target estimator
    and robot localizer from it (:class:`frontview.scenario.schema.PerceptionSpec`).
    """
    robots = scenario.robots
    perception = scenario.perception
    extra_meta = {} if perception is None else {"perception": perception.to_dict()}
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
            "policy": None if scenario.policy is None else scenario.policy.to_dict(),
            **extra_meta,
        },
        world=scenario.world,
        navigation=scenario.navigation,
        traffic=scenario.traffic,
        idle=scenario.idle,
        estimator=None if perception is None else perception.make_estimator(),
        localizer=None if perception is None else perception.make_localizer(),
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
