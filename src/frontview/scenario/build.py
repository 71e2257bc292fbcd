"""From a :class:`Scenario` (plain data) to a running :class:`frontview.sim.Simulation`.

Parsing a scenario imports no simulation code; this module is the separate
step that builds the runtime objects from it: the policy (given the world
through its :class:`~frontview.policies.PolicyContext`), the estimators and
the simulation itself.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..config import DEFAULT_RADIUS
from ..errors import ScenarioError
from ..metrics.reference import with_reference
from ..perception import make_localizer, make_target_estimator, make_tracker
from ..policies import Policy, PolicyContext
from ..rng import Seed
from ..sensors import make_sensor
from ..sim.simulation import Simulation
from ..sim.trace import Trace
from ..sim.tracking_mode import TrackScoring
from .schema import PerceptionSpec, Scenario

__all__ = ["build_policy", "build_simulation", "placement_clearance", "policy_context",
           "simulate"]


def placement_clearance(scenario: Scenario) -> float:
    """How far camera goals keep from walls in the scenario's world, m.

    The robot's radius plus the navigator's path margin: the distance its
    roadmap keeps, so that a robot can stand exactly on its goal.
    """
    nav = scenario.navigation
    if nav is None:
        from ..world.navigation import NavigationParams

        nav = NavigationParams(radius=DEFAULT_RADIUS, max_speed=1.0, dt=1.0)
    return nav.radius + nav.path_margin


def policy_context(scenario: Scenario) -> PolicyContext:
    """The :class:`PolicyContext` of a scenario: its view, world, team and targets."""
    return PolicyContext(
        spec=scenario.view,
        world=scenario.world,
        clearance=placement_clearance(scenario) if scenario.world is not None else 0.0,
        robots=np.array([rb.pose for rb in scenario.robots]),
        targets=scenario.targets,
        traffic=scenario.traffic,
        duration=scenario.sim.duration,
        plan_dt=scenario.sim.plan_dt,
        max_speeds=np.array([rb.limits.max_speed for rb in scenario.robots]),
        capacities=np.array([rb.battery.capacity for rb in scenario.robots]),
        target_clearance=scenario.personal_space,
    )


def build_policy(scenario: Scenario) -> Policy:
    """The scenario's team policy, built for its world.

    Raises
    ------
    ScenarioError
        If the policy cannot be built, naming the scenario's file and section.
    """
    try:
        return scenario.policy.build(policy_context(scenario))
    except ValueError as exc:
        file = scenario.source.removeprefix("builtin:")
        raise ScenarioError(f"{file}: policy: {exc}") from None


def _estimator(perception: PerceptionSpec | None) -> Any:
    """A fresh target estimator (a new one per simulation: it keeps tracks).

    ``perfect`` knowledge, or the registered tracker with its options.
    """
    if perception is None or perception.tracker.kind == "perfect":
        return make_target_estimator("perfect")
    return make_tracker(perception.tracker.kind, **perception.tracker.options)


def _target_sensor(perception: PerceptionSpec | None) -> Any:
    """The tracker's target sensor (None with perfect knowledge)."""
    if perception is None or perception.sensor is None:
        return None
    return make_sensor(perception.sensor.kind, **perception.sensor.options)


def _localizer(perception: PerceptionSpec | None) -> Any:
    """A fresh robot localizer."""
    if perception is None or perception.localizer.kind == "perfect":
        return make_localizer("perfect")
    beacons = perception.beacons or ((0.0, 0.0),)
    return make_localizer(perception.localizer.kind, beacons=beacons,
                          params=perception.localizer_params())


def _pose_sensor(perception: PerceptionSpec | None) -> Any:
    """The localizer's sensor (None: the localizer's own default, or perfect)."""
    if perception is None or perception.pose_sensor is None:
        return None
    return make_sensor(perception.pose_sensor.kind, **perception.pose_sensor.options)


def _perception_stages(perception: PerceptionSpec | None) -> dict[str, Any]:
    """The perception keyword arguments of :class:`Simulation`, each stage checked to fit."""
    stages = {
        "estimator": _estimator(perception), "localizer": _localizer(perception),
        "sensor": _target_sensor(perception), "pose_sensor": _pose_sensor(perception),
    }
    if perception is not None:
        stages["scoring"] = TrackScoring(c=perception.scoring[0], p=perception.scoring[1])
    return stages


def build_simulation(scenario: Scenario, *, policy: Any = None) -> Simulation:
    """A :class:`Simulation` for ``scenario`` (its policy built unless given)."""
    robots = scenario.robots
    perception = scenario.perception
    extra_meta = {} if perception is None else {"perception": perception.to_dict()}
    try:
        stages = _perception_stages(perception)
    except ValueError as exc:
        file = scenario.source.removeprefix("builtin:")
        raise ScenarioError(f"{file}: perception: {exc}") from None
    return Simulation(
        spec=scenario.view,
        policy=build_policy(scenario) if policy is None else policy,
        controller=scenario.controller,
        robots=np.array([rb.pose for rb in robots]),
        pans=np.array([rb.heading if rb.pan is None else rb.pan for rb in robots]),
        targets=scenario.targets,
        config=scenario.sim,
        limits=[rb.limits for rb in robots],
        battery=[rb.battery for rb in robots],
        camera=[rb.camera for rb in robots],
        bodies=[rb.body for rb in robots],
        threshold=scenario.policy.threshold,
        faults=scenario.faults,
        meta={
            "name": scenario.name,
            "description": scenario.description,
            "source": scenario.source,
            "policy": scenario.policy.to_dict() if policy is None else {"kind": "custom"},
            **extra_meta,
        },
        world=scenario.world,
        navigation=scenario.navigation,
        traffic=scenario.traffic,
        idle=scenario.idle,
        personal_space=scenario.personal_space,
        foresight=scenario.foresight,
        **stages,
    )


def simulate(
    scenario: Scenario,
    *,
    seed: Seed = None,
    progress: Callable[[float], None] | None = None,
    policy: Any = None,
) -> Trace:
    """Run ``scenario`` and return its trace, with its reference quantities.

    A short loop over :meth:`Simulation.step`; the trace's
    :attr:`~frontview.sim.Trace.single_camera_best` comes from
    :func:`frontview.metrics.with_reference`.

    Parameters
    ----------
    scenario : Scenario
        From :func:`load_scenario` or :func:`parse_scenario`.
    seed : int or Generator, optional
        Overrides the scenario's own seed.
    progress : callable, optional
        Called with the completed fraction of the run.
    policy : object, optional
        Replaces the scenario's policy (anything with the ``Policy.plan`` signature).
    """
    sim = build_simulation(scenario, policy=policy)
    sim.reset(scenario.seed if seed is None else seed)
    while not sim.done:
        sim.step()
        if progress is not None:
            progress(sim.fraction)
    return with_reference(sim.trace())
