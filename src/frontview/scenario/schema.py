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
    policy:                      # the team policy (frontview.policies); default paper
      kind: paper                # paper | nearest | static | acmommt
      threshold: 0.5             # the options of that policy: for paper these four
      assignment: greedy         # greedy | hungarian | energy
      energy_weight: null        # m per J, with assignment: energy (default 1)
      hysteresis: 0.2
    controller:                  # a registered Controller and its gains (unicycle bodies)
      kind: kanayama
      k_rho: 1.0
    robot_defaults:              # for every robot:
      body: unicycle             # a registered body: unicycle | disc
      max_speed: 0.25            # UnicycleLimits fields
      max_turn_rate_deg: 230
      battery: {capacity: 3900, per_meter: 5}
      camera: {max_pan_rate_deg: 90}                 # PanCamera fields
    robots:                      # at least one
      - position: [0.0, 0.0]     # required
        heading_deg: 90          # default 0
        pan_deg: 90              # default: the heading
        max_speed: 0.2           # any robot_defaults key overrides it for this robot
        body: disc
    targets:                     # at least one; `kind` is a registered motion model
      - kind: constant_velocity
        start: [1.0, 0.0]
        velocity: [0.1, 0.0]
        facing_deg: null         # default: the direction of motion

``personal_space: 0.5`` (m, default 0: off) keeps every robot's centre at
least that far from every target's centre, in the open plane and in worlds:
goals move out of the targets' discs, and robots avoid targets as moving
obstacles (:mod:`frontview.personal_space`). ``foresight: 12`` (s; default 0 or
null: off) is how far ahead the team then forecasts the crowd in the open
plane, to leave pockets of people before they close (:mod:`frontview.sim.foresight`).

``policy`` may also be just a name (``policy: nearest``). Its options are
checked whatever else the file says: a misspelt one is an error with a "did
you mean". The policy's ``threshold`` (0.5 for policies without one) is also
what the metrics count as a good view.

A scenario may also take place in a region S with obstacles, entrances and
exits, with targets that come and go (``world``, ``navigation``, ``traffic``,
``idle``; see :mod:`frontview.scenario._world`). Then ``targets`` may be
omitted when ``traffic`` brings them. Without ``world`` the team works in the
open plane, as before.

Perception (optional; default perfect knowledge, the paper's assumption):
``perception: estimated`` turns on camera detections, the ``gnn`` multi-target
tracker and beacon localization with their defaults; a mapping chooses each
stage by its registered name with options (see
:mod:`frontview.scenario._perception`)::

    perception:
      preset: estimated
      sensor: {kind: camera, fov_deg: 90, period: 0.05}
      tracker: {kind: gnn, confirm_hits: 3, delete_after: 1.5}
      pose_sensor: {kind: beacon, beacons: [[0, 0], [4, 0], [0, 4]]}
      localizer: {kind: beacon, detector: {alpha: 0.01}}

Unknown keys are errors (with a "did you mean"), and so is a key given twice.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from .._validate import MAX_COORDINATE
from ..bodies import BODIES, PanCamera
from ..config import FaultEvent, FaultPlan, IdlePolicy, SimConfig
from ..controllers.base import Controller
from ..controllers.registry import CONTROLLERS
from ..dynamics.battery import Battery
from ..dynamics.unicycle import UnicycleLimits
from ..errors import FrontviewError, ScenarioError
from ..evaluation import ViewSpec
from ..policies.paper import PaperOptions
from ..policies.registry import POLICIES, PolicyChoice
from ..targets.base import MotionModel
from ..targets.registry import MOTION_MODELS
from ..targets.visitors import Traffic
from ..world.navigation import NavigationParams
from ..world.region import Region
from . import _reader as r
from ._perception import PerceptionSpec, parse_perception
from ._world import WORLD_KEYS, parse_world_sections

__all__ = ["PerceptionSpec", "RobotSpec", "Scenario", "parse_scenario"]

TOP_KEYS = (
    "name", "description", "seed", "sim", "view", "controller",
    "robot_defaults", "robots", "targets", "policy", *WORLD_KEYS, "perception", "faults",
    "personal_space", "foresight",
)
ROBOT_POSE_KEYS = ("position", "heading_deg", "pan_deg")
_BODY_KEYS = ("battery", "camera", "body")


MAX_FORESIGHT = 600.0
"""The longest ``foresight``, s (a forecast of walkers beyond minutes means nothing)."""

VIEW_ANGLES = ("facing_offset", "fov")
"""ViewSpec fields written in degrees in files (``facing_offset_deg``, ``fov_deg``)."""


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
    camera : PanCamera
    body : str
        A registered robot body (:data:`frontview.bodies.BODIES`); default ``"unicycle"``.
    """

    position: tuple[float, float]
    heading: float = 0.0
    pan: float | None = None
    limits: UnicycleLimits = field(default_factory=UnicycleLimits)
    battery: Battery = field(default_factory=Battery)
    camera: PanCamera = field(default_factory=PanCamera)
    body: str = "unicycle"

    @property
    def pose(self) -> tuple[float, float, float]:
        """``(x, y, heading)``."""
        return (*self.position, self.heading)


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A validated scenario: everything :func:`frontview.scenario.build_simulation` needs.

    Attributes
    ----------
    name, description : str
    source : str
        Where it came from: a file path, or ``builtin:<name>``.
    seed : int or None
    sim : SimConfig
    view : ViewSpec
    policy : PolicyChoice
        The team policy and its options (default ``paper``).
    controller : Controller
    robots : tuple of RobotSpec
        Robot 0 is "camera 1" in plots.
    targets : tuple of MotionModel
        Target 0 is "target 1" ("Object 1" in the paper) in plots.
    world : Region or None
        The region S; None: the open plane.
    navigation : NavigationParams or None
        Robot radius and navigator settings in the world (``max_speed`` and
        ``dt`` are placeholders: the simulator takes the robots' and the sim's).
    traffic : Traffic or None
        Targets that come and go, after ``targets``.
    idle : IdlePolicy or None
        What released robots do in the world (None: stop).
    perception : PerceptionSpec or None
        Estimated perception; None: perfect (the paper's assumption).
    faults : FaultPlan or None
        Breakdowns and sensor faults; None: none.
    personal_space : float
        The least distance, m, between a robot's centre and a target's centre
        (>= 0; 0, the default, turns it off): goals are placed outside every
        target's disc of this radius and robots avoid targets as moving
        obstacles (:mod:`frontview.personal_space`).
    foresight : float
        With personal space in the open plane, the seconds over which the team
        forecasts the believed targets to keep robots out of pockets that close
        (>= 0; default 0, off; :data:`frontview.sim.foresight.HORIZON`, 12 s, is
        the usual look; :mod:`frontview.sim.foresight`).
    """

    name: str
    description: str
    source: str
    seed: int | None
    sim: SimConfig
    view: ViewSpec
    policy: PolicyChoice
    controller: Controller
    robots: tuple[RobotSpec, ...]
    targets: tuple[MotionModel, ...]
    world: Region | None = None
    navigation: NavigationParams | None = None
    traffic: Traffic | None = None
    idle: IdlePolicy | None = None
    perception: PerceptionSpec | None = None
    faults: FaultPlan | None = None
    personal_space: float = 0.0
    foresight: float = 0.0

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


def _policy(data: Any, ctx: r.Context) -> PolicyChoice:
    """The ``policy`` key: a registered name, or a mapping with ``kind`` and its options."""
    if data is None:
        return PolicyChoice("paper", PaperOptions())
    if isinstance(data, str) or not isinstance(data, Mapping):
        return PolicyChoice(r.choice(data, POLICIES, ctx), POLICIES[str(data)].Options())
    data = r.mapping(data, ctx)
    if "kind" not in data:
        raise ctx.key("kind").fail(
            f"missing required key (expected one of {', '.join(sorted(POLICIES))})"
        )
    entry = POLICIES[r.choice(data["kind"], POLICIES, ctx.key("kind"))]
    values = r.read_fields(entry.Options, data, ctx, extra=("kind",))
    return PolicyChoice(entry.name, r.construct(entry.Options, values, data, ctx))


def _robot_body(data: Mapping[str, Any], ctx: r.Context, *, extra: tuple[str, ...],
                base: Mapping[str, Any]) -> dict[str, Any]:
    """Limits, battery, camera and body of a robot (or robot_defaults) mapping, over ``base``."""
    out: dict[str, Any] = {
        "limits": dict(base.get("limits", {})), "battery": dict(base.get("battery", {})),
        "camera": dict(base.get("camera", {})), "body": base.get("body", "unicycle"),
    }
    out["limits"].update(r.read_fields(UnicycleLimits, data, ctx, extra=(*extra, *_BODY_KEYS)))
    for key, cls in (("battery", Battery), ("camera", PanCamera)):
        if key in data:
            sub_ctx = ctx.key(key)
            sub = r.mapping(data[key], sub_ctx)
            out[key].update(r.read_fields(cls, sub, sub_ctx))
            r.construct(cls, out[key], sub, sub_ctx)
    if "body" in data:
        out["body"] = r.choice(data["body"], BODIES, ctx.key("body"))
    return out


def _robots(data: Mapping[str, Any], ctx: r.Context) -> tuple[RobotSpec, ...]:
    defaults_ctx = ctx.key("robot_defaults")
    raw_defaults = r.mapping(data.get("robot_defaults") or {}, defaults_ctx)
    defaults = _robot_body(raw_defaults, defaults_ctx, extra=(), base={})
    r.construct(UnicycleLimits, defaults["limits"], raw_defaults, defaults_ctx)
    if "robots" not in data:
        raise ctx.key("robots").fail("missing required key (expected a list of robots)")
    robots = []
    for i, item in enumerate(r.sequence(data["robots"], ctx.key("robots"), min_len=1)):
        rc = ctx.key("robots").item(i)
        item = r.mapping(item, rc)
        own = _robot_body(item, rc, extra=ROBOT_POSE_KEYS, base=defaults)
        if "position" not in item:
            raise rc.key("position").fail("missing required key (expected a point [x, y])")
        position = r.convert(item["position"], "point", False, rc.key("position"), degrees=False)
        if not all(math.isfinite(c) and abs(c) <= MAX_COORDINATE for c in position):
            raise rc.key("position").error(
                f"a point with finite coordinates within +-{MAX_COORDINATE:g} m", item["position"])
        heading = r.convert(item.get("heading_deg", 0.0), "number", False, rc.key("heading_deg"),
                            degrees=True)
        pan = r.convert(item.get("pan_deg"), "number", True, rc.key("pan_deg"), degrees=True)
        for key, value in (("heading_deg", heading), ("pan_deg", pan)):
            if value is not None and not math.isfinite(value):
                raise rc.key(key).error("a finite angle in degrees", item[key])
        robots.append(RobotSpec(
            position=position, heading=heading, pan=pan,
            limits=r.construct(UnicycleLimits, own["limits"], item, rc),
            battery=r.construct(Battery, own["battery"], item.get("battery", {}),
                                rc.key("battery")),
            camera=r.construct(PanCamera, own["camera"], item.get("camera", {}),
                               rc.key("camera")),
            body=own["body"],
        ))
    return tuple(robots)


def _faults(data: Any, ctx: r.Context, n_robots: int) -> FaultPlan | None:
    """The ``faults`` section: ``events`` (a list of FaultEvent mappings), ``breakdown_rate``
    and ``notice_after``."""
    if data is None:
        return None
    data = r.mapping(data, ctx)
    values = r.read_fields(FaultPlan, data, ctx, exclude=("events",), extra=("events",))
    events = []
    ec = ctx.key("events")
    for i, item in enumerate(r.sequence(data.get("events", []), ec)):
        event = r.read_dataclass(FaultEvent, item, ec.item(i))
        if event.robot >= n_robots:
            raise ec.item(i).key("robot").error(f"a robot index in [0, {n_robots})", event.robot)
        events.append(event)
    return r.construct(FaultPlan, {**values, "events": tuple(events)}, data, ctx)


def _personal_space(value: Any, ctx: r.Context) -> float:
    """The ``personal_space`` key: a finite number of metres >= 0 (null: 0)."""
    if value is None:
        return 0.0
    space = r.convert(value, "number", False, ctx, degrees=False)
    if space < 0.0 or space > MAX_COORDINATE:
        raise ctx.error(f"a distance in metres in [0, {MAX_COORDINATE:g}]", value)
    return float(space)


def _foresight(value: Any, ctx: r.Context) -> float:
    """The ``foresight`` key: a finite number of seconds >= 0 (null: 0, off)."""
    if value is None:
        return 0.0
    seconds = r.convert(value, "number", False, ctx, degrees=False)
    if not 0.0 <= seconds <= MAX_FORESIGHT:
        raise ctx.error(f"a time in seconds in [0, {MAX_FORESIGHT:g}]", value)
    return float(seconds)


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
    try:
        return _parse(data, file=file, source=source, default_name=default_name)
    except ScenarioError:
        raise
    except FrontviewError as exc:  # a check below the reader: still name the file
        raise ScenarioError(f"{file}: {' '.join(str(exc).split())}") from None


def _parse(data: Any, *, file: str, source: str | None, default_name: str) -> Scenario:
    ctx = r.Context(file)
    data = r.mapping(data, ctx)
    if "planner" in data:  # the section of earlier versions: one planning concept now
        raise ctx.key("planner").fail(
            "the planner section is now part of policy: write policy: {kind: paper, "
            "threshold: ..., assignment: ..., hysteresis: ...}")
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
    controller = _controller(data.get("controller"), ctx.key("controller"))
    robots = _robots(data, ctx)
    world = parse_world_sections(data, ctx, robots=robots, dt=sim.dt)
    if "targets" not in data and world["traffic"] is None:
        raise ctx.key("targets").fail("missing required key (expected a list of targets)")
    targets = tuple(
        _target(item, ctx.key("targets").item(i))
        for i, item in enumerate(r.sequence(
            data.get("targets", []), ctx.key("targets"),
            min_len=0 if world["traffic"] is not None else 1,
        ))
    )
    return Scenario(
        personal_space=_personal_space(data.get("personal_space", 0.0),
                                       ctx.key("personal_space")),
        foresight=_foresight(data.get("foresight", 0.0), ctx.key("foresight")),
        name=name, description=description.strip(), source=source or file, seed=seed,
        sim=sim, view=view, policy=_policy(data.get("policy"), ctx.key("policy")),
        controller=controller, robots=robots, targets=targets, **world,
        faults=_faults(data.get("faults"), ctx.key("faults"), len(robots)),
        perception=parse_perception(data.get("perception"), ctx.key("perception"),
                                    robots=robots, targets=targets, world=world["world"],
                                    view=view, sim=sim),
    )
