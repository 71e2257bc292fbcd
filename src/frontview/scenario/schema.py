"""The scenario file format, validated into frozen dataclasses.

A scenario is a YAML mapping (angles in degrees, as ``<name>_deg`` keys;
everything else SI: metres, seconds, joules)::

    name: my-scenario            # default: the file's stem
    description: free text
    seed: 0                      # optional; `frontview run --seed` overrides it
    sim:                         # SimConfig
      duration: 12.0             # required, s
      dt: 0.02                   # integration step, s
      plan_dt: 0.5               # the paper's dT, s
      goal_motion: hold          # hold | extrapolate
      record_every: 1
    view:                        # ViewSpec (eqs. 1-5)
      d_opt: 0.6                 # required, m
      sigma: 0.12                # required, m
      facing_offset_deg: 0
      fov_deg: null
      max_range: null
    planner:                     # PlannerOptions
      threshold: 0.5
      assignment: greedy
      hysteresis: 0.2
    controller:                  # a registered Controller and its gains
      kind: kanayama
      k_rho: 1.0
    robot_defaults:              # UnicycleLimits fields and a battery, for every robot
      max_speed: 0.25
      max_turn_rate_deg: 230
      battery: {capacity: 3900, per_meter: 5}
    robots:                      # at least one
      - position: [0.0, 0.0]     # required
        heading_deg: 90          # default 0
        pan_deg: 90              # default: the heading
        max_speed: 0.2           # any robot_defaults key overrides it for this robot
    targets:                     # at least one; `kind` is a registered motion model
      - kind: constant_velocity
        start: [1.0, 0.0]
        velocity: [0.1, 0.0]
        facing_deg: null         # default: the direction of motion

Unknown keys are errors (with a "did you mean"), and so is a key given twice.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .._validate import non_negative, positive
from ..controllers.base import Controller
from ..controllers.registry import CONTROLLERS
from ..dynamics.battery import Battery
from ..dynamics.unicycle import UnicycleLimits
from ..evaluation import ViewSpec
from ..sim.simulator import SimConfig
from ..targets.base import MotionModel
from ..targets.registry import MOTION_MODELS
from . import _reader as r

__all__ = ["PlannerOptions", "RobotSpec", "Scenario", "parse_scenario"]

TOP_KEYS = (
    "name", "description", "seed", "sim", "view", "planner", "controller",
    "robot_defaults", "robots", "targets",
)
ROBOT_POSE_KEYS = ("position", "heading_deg", "pan_deg")


VIEW_ANGLES = ("facing_offset", "fov")
"""ViewSpec fields written in degrees in files (``facing_offset_deg``, ``fov_deg``)."""


@dataclass(frozen=True, kw_only=True)
class PlannerOptions:
    """Options of :class:`frontview.scheduling.Planner` (Section IV.B).

    Parameters
    ----------
    threshold : float
        Least acceptable evaluation of a group's optimal position, in (0, 1];
        default 0.5 (the paper's).
    assignment : str
        Assignment policy name; default ``"greedy"`` (the paper's closest-robot rule).
    hysteresis : float
        Relative margin a switch of robots must win by, in [0, 1); default 0.2.
    """

    threshold: float = 0.5
    assignment: str = "greedy"
    hysteresis: float = 0.2

    def __post_init__(self) -> None:
        positive("PlannerOptions", "threshold", self.threshold)
        if self.threshold > 1:
            raise ValueError(f"PlannerOptions.threshold must be in (0, 1], got {self.threshold!r}")
        non_negative("PlannerOptions", "hysteresis", self.hysteresis)
        if self.hysteresis >= 1:
            raise ValueError(
                f"PlannerOptions.hysteresis must be in [0, 1), got {self.hysteresis!r}"
            )
        if not isinstance(self.assignment, str) or not self.assignment:
            raise ValueError(
                f"PlannerOptions.assignment must be a policy name, got {self.assignment!r}"
            )


@dataclass(frozen=True, kw_only=True)
class RobotSpec:
    """One robot of a scenario.

    Parameters
    ----------
    position : (float, float)
        Start position, m.
    heading : float
        Start heading, radians.
    pan : float or None
        Start pan angle (world frame), radians; None: the heading.
    limits : UnicycleLimits
    battery : Battery
    """

    position: tuple[float, float]
    heading: float = 0.0
    pan: float | None = None
    limits: UnicycleLimits = field(default_factory=UnicycleLimits)
    battery: Battery = field(default_factory=Battery)

    @property
    def pose(self) -> tuple[float, float, float]:
        """``(x, y, heading)``."""
        return (*self.position, self.heading)


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A validated scenario: everything :func:`frontview.scenario.build_simulator` needs.

    Attributes
    ----------
    name, description : str
    source : str
        Where it came from: a file path, or ``builtin:<name>``.
    seed : int or None
    sim : SimConfig
    view : ViewSpec
    planner : PlannerOptions
    controller : Controller
    robots : tuple of RobotSpec
        Robot 0 is "camera 1" in plots.
    targets : tuple of MotionModel
        Target 0 is "target 1" ("Object 1" in the paper) in plots.
    """

    name: str
    description: str
    source: str
    seed: int | None
    sim: SimConfig
    view: ViewSpec
    planner: PlannerOptions
    controller: Controller
    robots: tuple[RobotSpec, ...]
    targets: tuple[MotionModel, ...]

    def __repr__(self) -> str:
        return (
            f"Scenario(name={self.name!r}, robots={len(self.robots)}, "
            f"targets={len(self.targets)}, duration={self.sim.duration:g} s)"
        )


def _kind_of(data: Mapping[str, Any], registry: Mapping[str, type], ctx: r.Context) -> type:
    if "kind" not in data:
        raise ctx.key("kind").fail(
            f"missing required key (expected one of {', '.join(sorted(registry))})"
        )
    return registry[r.choice(data["kind"], registry, ctx.key("kind"))]


def _controller(data: Any, ctx: r.Context) -> Controller:
    if data is None:
        data = {"kind": "kanayama"}
    data = r.mapping(data, ctx)
    cls = _kind_of(data, CONTROLLERS, ctx)
    values = r.read_fields(cls, data, ctx, extra=("kind",))
    return r.construct(cls, values, data, ctx)


def _target(data: Any, ctx: r.Context) -> MotionModel:
    data = r.mapping(data, ctx)
    cls = _kind_of(data, MOTION_MODELS, ctx)
    values = r.read_fields(cls, data, ctx, extra=("kind",))
    return r.construct(cls, values, data, ctx)


def _robot_body(data: Mapping[str, Any], ctx: r.Context, *, extra: tuple[str, ...],
                base: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Limits and battery values of a robot (or robot_defaults) mapping, over ``base``."""
    limit_values = dict(base.get("limits", {}))
    limit_values.update(r.read_fields(UnicycleLimits, data, ctx, extra=(*extra, "battery")))
    battery_values = dict(base.get("battery", {}))
    if "battery" in data:
        battery_ctx = ctx.key("battery")
        battery_data = r.mapping(data["battery"], battery_ctx)
        battery_values.update(r.read_fields(Battery, battery_data, battery_ctx))
        r.construct(Battery, battery_values, battery_data, battery_ctx)
    return limit_values, battery_values


def _robots(data: Mapping[str, Any], ctx: r.Context) -> tuple[RobotSpec, ...]:
    defaults_ctx = ctx.key("robot_defaults")
    raw_defaults = r.mapping(data.get("robot_defaults") or {}, defaults_ctx)
    d_limits, d_battery = _robot_body(raw_defaults, defaults_ctx, extra=(), base={})
    r.construct(UnicycleLimits, d_limits, raw_defaults, defaults_ctx)
    if "robots" not in data:
        raise ctx.key("robots").fail("missing required key (expected a list of robots)")
    robots = []
    for i, item in enumerate(r.sequence(data["robots"], ctx.key("robots"), min_len=1)):
        rc = ctx.key("robots").item(i)
        item = r.mapping(item, rc)
        limits, battery = _robot_body(
            item, rc, extra=ROBOT_POSE_KEYS, base={"limits": d_limits, "battery": d_battery}
        )
        if "position" not in item:
            raise rc.key("position").fail("missing required key (expected a point [x, y])")
        position = r.convert(item["position"], "point", False, rc.key("position"), degrees=False)
        heading = r.convert(item.get("heading_deg", 0.0), "number", False, rc.key("heading_deg"),
                            degrees=True)
        pan = r.convert(item.get("pan_deg"), "number", True, rc.key("pan_deg"), degrees=True)
        for key, value in (("heading_deg", heading), ("pan_deg", pan)):
            if value is not None and not math.isfinite(value):
                raise rc.key(key).error("a finite angle in degrees", item[key])
        robots.append(RobotSpec(
            position=position, heading=heading, pan=pan,
            limits=r.construct(UnicycleLimits, limits, item, rc),
            battery=r.construct(Battery, battery, item.get("battery", {}), rc.key("battery")),
        ))
    return tuple(robots)


def parse_scenario(data: Any, *, file: str, source: str | None = None,
                   default_name: str = "scenario") -> Scenario:
    """Validate a loaded YAML document into a :class:`Scenario`.

    Parameters
    ----------
    data : object
        The parsed YAML.
    file : str
        Name used in error messages.
    source : str, optional
        Recorded as :attr:`Scenario.source`; default ``file``.
    default_name : str
        Name when the file has no ``name`` key.

    Raises
    ------
    ScenarioError
        Naming the file, the key path, what was expected and what was found.
    """
    ctx = r.Context(file)
    data = r.mapping(data, ctx)
    r.reject_unknown(data, TOP_KEYS, ctx)
    name = r.convert(data.get("name", default_name), "str", False, ctx.key("name"), degrees=False)
    description = r.convert(data.get("description", ""), "str", False, ctx.key("description"),
                            degrees=False)
    seed = r.convert(data.get("seed"), "int", True, ctx.key("seed"), degrees=False)
    if seed is not None and seed < 0:
        raise ctx.key("seed").error("an integer >= 0", seed)
    for key in ("sim", "view"):
        if key not in data:
            raise ctx.key(key).fail("missing required key (expected a mapping)")
    sim = r.read_dataclass(SimConfig, data["sim"], ctx.key("sim"))
    view = r.read_dataclass(ViewSpec, data["view"], ctx.key("view"), angles=VIEW_ANGLES)
    planner = r.read_dataclass(PlannerOptions, data.get("planner") or {}, ctx.key("planner"))
    controller = _controller(data.get("controller"), ctx.key("controller"))
    robots = _robots(data, ctx)
    if "targets" not in data:
        raise ctx.key("targets").fail("missing required key (expected a list of targets)")
    targets = tuple(
        _target(item, ctx.key("targets").item(i))
        for i, item in enumerate(r.sequence(data["targets"], ctx.key("targets"), min_len=1))
    )
    return Scenario(
        name=name, description=description.strip(), source=source or file, seed=seed,
        sim=sim, view=view, planner=planner, controller=controller, robots=robots,
        targets=targets,
    )
