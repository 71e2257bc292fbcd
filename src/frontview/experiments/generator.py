"""Random scenarios for Monte Carlo experiments: :func:`generate_scenario`.

A generated scenario is a rectangular arena (origin at its lower-left corner)
with ``n_obstacles`` axis-aligned boxes, ``n_cameras`` robots and
``n_targets`` targets at random free positions, each target with a speed
drawn uniformly from ``target_speed``, and finite batteries. Everything random
comes from the seed, so the same configuration and seed give the same
scenario; the run's own randomness (a random walk's turns) uses the same seed
through the simulator, on separate streams.

Targets are random walks reflected at the arena's walls (minus ``margin``)
when there are no obstacles, and looped polylines through random free
waypoints whose legs keep ``margin`` from every obstacle otherwise
(``target_motion: auto``); random walks would cross the boxes.

Obstacles always shape where robots, targets and waypoints may be, and are
returned beside the scenario (:attr:`GeneratedScenario.obstacles`, and
:meth:`GeneratedScenario.region` as a :class:`frontview.world.Region`). They
are written into the scenario document only with ``world=True``, as its
``world`` section (the arena's outline and ``{rect: [xmin, ymin, xmax,
ymax]}`` boxes), and only where the scenario schema has that section; without
it the simulator sees the open plane and the obstacles block neither sight
nor motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import shapely
import yaml
from shapely.geometry import LineString, box

from .._validate import FloatArray
from ..controllers import CONTROLLERS
from ..errors import ParameterError
from ..scenario.schema import TOP_KEYS, Scenario, parse_scenario

__all__ = ["TARGET_MOTIONS", "GeneratedScenario", "GeneratorConfig", "generate_scenario"]

TARGET_MOTIONS = ("auto", "random_walk", "waypoints")
"""How generated targets move (see the module docstring)."""

_GENERATOR_STREAM = 0x6E4E  # keeps scenario draws apart from the simulator's streams
_TRIES = 2000
_START_SLACK = 1.1
"""Targets start this many clearances from every robot (room for the first step)."""


@dataclass(frozen=True, kw_only=True)
class GeneratorConfig:
    """What to generate (SI units; angles in radians).

    Parameters
    ----------
    n_cameras, n_targets : int
        Robots (>= 1) and targets (>= 1); defaults 6 and 3.
    n_obstacles : int
        Boxes (>= 0); default 0.
    arena : (float, float)
        Width and height, m; default (4, 4).
    target_speed : (float, float)
        Range of the targets' speeds, m/s (0 < low <= high); default (0.04, 0.08).
    robot_speed : float
        Every robot's top speed, m/s; default 0.25.
    target_motion : {"auto", "random_walk", "waypoints"}
        Default ``"auto"``.
    turn_std : float
        Heading diffusion of random walks, rad/sqrt(s); default 0.3.
    n_waypoints : int
        Waypoints of each looped path (>= 2); default 4.
    obstacle_size : (float, float)
        Range of the boxes' side lengths, m; default (0.3, 0.8).
    margin : float
        Clearance from walls and obstacles of every start, waypoint and path
        leg, m (>= 0); default 0.3.
    duration, dt, plan_dt : float
        Run length, integration step and the paper's ``dT``, s; defaults 120,
        0.05 and 0.5.
    goal_motion : str
        ``"hold"`` or ``"extrapolate"`` (default).
    d_opt, sigma : float
        View model, m; defaults 0.6 and 0.12 (the built-in scenarios').
    threshold, hysteresis : float
        Planner options; defaults 0.5 and 0.2.
    battery_capacity, per_meter, per_radian, idle_power : float
        Every robot's battery (J, J/m, J/rad, W); defaults 3900, 5, 0.2, 0.5
        (:class:`frontview.dynamics.Battery`'s).
    sleep_power : float or None
        The battery's draw while asleep (camera off), W (>= 0); default None
        (not written: no sleep).
    policy : str or None
        A team policy name for the scenario's ``policy`` key; default None.
    controller : str
        The robots' tracking controller, a registered ``controller.kind``
        (:mod:`frontview.controllers`); default ``"kanayama"``. In a world the
        navigator drives the robots and the controller is not used.
    world : bool
        Write the arena and obstacles as the scenario's ``world`` section
        (needs a schema with one); default False.
    personal_space : float
        The scenario's ``personal_space``, m (>= 0); default 0 (off, not
        written). Targets then start farther than it from every robot, as
        the clearance's guarantee assumes (:mod:`frontview.sim.keep_clear`).
    foresight : float
        The scenario's ``foresight``, s (>= 0): how far ahead the team forecasts
        the crowd with personal space in the open plane
        (:mod:`frontview.sim.foresight`); default 0 (off, not written).

    Examples
    --------
    >>> GeneratorConfig(n_targets=0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: GeneratorConfig.n_targets must be an int >= 1, got 0
    """

    n_cameras: int = 6
    n_targets: int = 3
    n_obstacles: int = 0
    arena: tuple[float, float] = (4.0, 4.0)
    target_speed: tuple[float, float] = (0.04, 0.08)
    robot_speed: float = 0.25
    target_motion: str = "auto"
    turn_std: float = 0.3
    n_waypoints: int = 4
    obstacle_size: tuple[float, float] = (0.3, 0.8)
    margin: float = 0.3
    duration: float = 120.0
    dt: float = 0.05
    plan_dt: float = 0.5
    goal_motion: str = "extrapolate"
    d_opt: float = 0.6
    sigma: float = 0.12
    threshold: float = 0.5
    hysteresis: float = 0.2
    battery_capacity: float = 3900.0
    per_meter: float = 5.0
    per_radian: float = 0.2
    idle_power: float = 0.5
    sleep_power: float | None = None
    policy: str | None = None
    controller: str = "kanayama"
    world: bool = False
    personal_space: float = 0.0
    foresight: float = 0.0

    def __post_init__(self) -> None:
        for name, low in (("n_cameras", 1), ("n_targets", 1), ("n_obstacles", 0),
                          ("n_waypoints", 2)):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < low:
                raise ParameterError(
                    f"GeneratorConfig.{name} must be an int >= {low}, got {value!r}"
                )
        for name in ("arena", "target_speed", "obstacle_size"):
            pair = _pair(name, getattr(self, name))
            object.__setattr__(self, name, pair)
            if not 0.0 < pair[0] or (name != "arena" and pair[0] > pair[1]):
                want = "> 0" if name == "arena" else "0 < low <= high"
                raise ParameterError(f"GeneratorConfig.{name} must be {want}, got {pair!r}")
        if self.arena[1] <= 0:
            raise ParameterError(f"GeneratorConfig.arena must be > 0, got {self.arena!r}")
        for name in ("robot_speed", "duration", "dt", "plan_dt", "d_opt", "sigma", "threshold",
                     "battery_capacity"):
            _number(name, getattr(self, name), strict=True)
        for name in ("turn_std", "margin", "hysteresis", "per_meter", "per_radian", "idle_power",
                     "personal_space", "foresight"):
            _number(name, getattr(self, name), strict=False)
        if self.sleep_power is not None:
            _number("sleep_power", self.sleep_power, strict=False)
        if self.target_motion not in TARGET_MOTIONS:
            raise ParameterError(
                f"GeneratorConfig.target_motion must be one of {TARGET_MOTIONS}, "
                f"got {self.target_motion!r}"
            )
        if self.target_motion == "random_walk" and self.n_obstacles:
            raise ParameterError(
                "GeneratorConfig.target_motion 'random_walk' ignores obstacles; use 'waypoints' "
                f"or 'auto' with n_obstacles = {self.n_obstacles}"
            )
        if min(self.arena) <= 2 * self.margin:
            raise ParameterError(
                f"GeneratorConfig.margin must leave room in the arena, got {self.margin!r} "
                f"for arena {self.arena!r}"
            )
        if self.policy is not None and not isinstance(self.policy, str):
            raise ParameterError(
                f"GeneratorConfig.policy must be a policy name, got {self.policy!r}"
            )
        if not isinstance(self.world, bool):
            raise ParameterError(f"GeneratorConfig.world must be true or false, got {self.world!r}")
        if not isinstance(self.controller, str) or self.controller not in CONTROLLERS:
            raise ParameterError(
                f"GeneratorConfig.controller must be one of {', '.join(CONTROLLERS.names())}, "
                f"got {self.controller!r}"
            )
        if self.world and "world" not in TOP_KEYS:
            raise ParameterError(
                "GeneratorConfig.world needs a scenario schema with a `world` section, "
                "which this frontview does not have"
            )

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> GeneratorConfig:
        """A config from plain values (lists accepted for pairs); unknown keys are errors."""
        valid = [f.name for f in fields(cls)]
        unknown = sorted(set(data) - set(valid))
        if unknown:
            raise ParameterError(
                f"GeneratorConfig has no field(s) {unknown}; valid: {', '.join(valid)}"
            )
        return cls(**data)

    def to_dict(self) -> dict[str, Any]:
        """The fields as plain values (pairs as lists)."""
        return {f.name: (list(v) if isinstance(v := getattr(self, f.name), tuple) else v)
                for f in fields(self)}


def _pair(name: str, value: Any) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ParameterError(
            f"GeneratorConfig.{name} must be a pair of numbers, got {value!r}"
        ) from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise ParameterError(f"GeneratorConfig.{name} must be finite, got {value!r}")
    return (a, b)


def _number(name: str, value: Any, *, strict: bool) -> None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or (value <= 0 if strict else value < 0):
        raise ParameterError(
            f"GeneratorConfig.{name} must be {'> 0' if strict else '>= 0'}, got {value!r}"
        )


@dataclass(frozen=True)
class GeneratedScenario:
    """A generated scenario and what the schema cannot hold.

    Attributes
    ----------
    config : GeneratorConfig
    seed : int
    document : dict
        The scenario as a YAML-ready mapping (what :func:`parse_scenario` reads).
    scenario : Scenario
        The validated scenario.
    obstacles : tuple of ndarray, shape (4, 2)
        Box outlines, counter-clockwise.
    """

    config: GeneratorConfig
    seed: int
    document: dict[str, Any]
    scenario: Scenario
    obstacles: tuple[FloatArray, ...]

    def to_yaml(self) -> str:
        """The scenario document as YAML text."""
        return str(yaml.safe_dump(self.document, sort_keys=False, default_flow_style=None))

    def region(self) -> Any:
        """The arena and obstacles as a :class:`frontview.world.Region`."""
        from ..world import Region

        w, h = self.config.arena
        return Region(boundary=[[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]],
                      obstacles=[o.tolist() for o in self.obstacles])


def _obstacles(cfg: GeneratorConfig, rng: np.random.Generator) -> list[Any]:
    w, h = cfg.arena
    lo, hi = cfg.obstacle_size
    placed: list[Any] = []
    for _ in range(_TRIES):
        if len(placed) == cfg.n_obstacles:
            break
        sx, sy = rng.uniform(lo, hi, size=2)
        if sx + 2 * cfg.margin >= w or sy + 2 * cfg.margin >= h:
            continue
        cx = rng.uniform(cfg.margin + sx / 2, w - cfg.margin - sx / 2)
        cy = rng.uniform(cfg.margin + sy / 2, h - cfg.margin - sy / 2)
        candidate = box(cx - sx / 2, cy - sy / 2, cx + sx / 2, cy + sy / 2)
        # keep a corridor of width 2 * margin between boxes so free space stays connected
        if all(candidate.distance(p) >= 2 * cfg.margin for p in placed):
            placed.append(candidate)
    if len(placed) < cfg.n_obstacles:
        raise ParameterError(
            f"could not place {cfg.n_obstacles} obstacles of size {cfg.obstacle_size} with "
            f"margin {cfg.margin} in arena {cfg.arena} (placed {len(placed)})"
        )
    return placed


def _free_points(cfg: GeneratorConfig, rng: np.random.Generator, n: int, blocked: Any,
                 *, what: str, gap: float = 0.0, away: FloatArray | None = None,
                 apart: float = 0.0) -> FloatArray:
    """``n`` uniform points ``margin`` from the walls and obstacles, ``gap`` from each other
    and ``apart`` from every point of ``away``."""
    w, h = cfg.arena
    out = np.empty((n, 2))
    got = 0
    for _ in range(_TRIES):
        if got == n:
            break
        p = rng.uniform([cfg.margin, cfg.margin], [w - cfg.margin, h - cfg.margin])
        if blocked is not None and blocked.intersects(shapely.Point(p)):
            continue
        if got and np.min(np.hypot(*(out[:got] - p).T)) < gap:
            continue
        if away is not None and np.min(np.hypot(*(away - p).T)) <= apart:
            continue
        out[got] = p
        got += 1
    if got < n:
        raise ParameterError(f"could not place {n} {what} in the free space of the arena")
    return out


def _loop(cfg: GeneratorConfig, rng: np.random.Generator, start: FloatArray,
          blocked: Any) -> list[list[float]]:
    """A closed path of ``n_waypoints`` free points from ``start`` whose legs avoid ``blocked``."""
    points = [start]
    for _ in range(_TRIES):
        if len(points) == cfg.n_waypoints:
            closing = LineString([points[-1], points[0]])
            if blocked is None or not closing.intersects(blocked):
                break
            points.pop()
            continue
        nxt = _free_points(cfg, rng, 1, blocked, what="waypoints")[0]
        leg = LineString([points[-1], nxt])
        if leg.length > cfg.margin and (blocked is None or not leg.intersects(blocked)):
            points.append(nxt)
    else:
        raise ParameterError("could not find obstacle-free target paths; lower n_obstacles")
    return [[round(float(x), 4), round(float(y), 4)] for x, y in points]


def generate_scenario(config: GeneratorConfig, *, seed: int) -> GeneratedScenario:
    """A random scenario for ``config`` and ``seed`` (see the module docstring).

    Parameters
    ----------
    config : GeneratorConfig
    seed : int
        >= 0; also the scenario's run seed.

    Returns
    -------
    GeneratedScenario

    Raises
    ------
    ValueError
        If the obstacles, robots or paths cannot be fitted into the arena.

    Examples
    --------
    >>> gen = generate_scenario(GeneratorConfig(n_cameras=4, n_targets=2, duration=10.0), seed=7)
    >>> gen.scenario
    Scenario(name='generated-7', robots=4, targets=2, duration=10 s)
    >>> gen.document == generate_scenario(gen.config, seed=7).document
    True
    """
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise ParameterError(f"seed must be an int >= 0, got {seed!r}")
    cfg = config
    rng = np.random.default_rng([seed, _GENERATOR_STREAM])
    boxes = _obstacles(cfg, rng)
    blocked = shapely.union_all([b.buffer(cfg.margin, join_style="mitre") for b in boxes]) \
        if boxes else None
    if blocked is not None:
        shapely.prepare(blocked)
    robots = _free_points(cfg, rng, cfg.n_cameras, blocked, what="robots", gap=cfg.margin)
    headings = rng.uniform(-180.0, 180.0, size=cfg.n_cameras)
    # with personal space, targets start outside every robot's clearance (the same draws
    # as without it wherever they already do)
    starts = _free_points(cfg, rng, cfg.n_targets, blocked, what="targets",
                          away=robots if cfg.personal_space > 0.0 else None,
                          apart=cfg.personal_space * _START_SLACK)
    speeds = rng.uniform(*cfg.target_speed, size=cfg.n_targets)
    motion = cfg.target_motion
    if motion == "auto":
        motion = "waypoints" if boxes else "random_walk"
    w, h = cfg.arena
    targets: list[dict[str, Any]] = []
    for k in range(cfg.n_targets):  # a handful of targets, once per scenario
        if motion == "random_walk":
            targets.append({
                "kind": "random_walk",
                "start": [round(float(v), 4) for v in starts[k]],
                "speed": round(float(speeds[k]), 5),
                "heading_deg": round(float(rng.uniform(-180.0, 180.0)), 3),
                "turn_std_deg": round(math.degrees(cfg.turn_std), 6),
                "bounds": [[cfg.margin, cfg.margin], [w - cfg.margin, h - cfg.margin]],
            })
        else:
            targets.append({
                "kind": "waypoints",
                "points": _loop(cfg, rng, starts[k], blocked),
                "speed": round(float(speeds[k]), 5),
                "loop": True,
            })
    document: dict[str, Any] = {
        "name": f"generated-{seed}",
        "description": (
            f"generated: {cfg.n_cameras} cameras, {cfg.n_targets} targets ({motion}, "
            f"{cfg.target_speed[0]:g}-{cfg.target_speed[1]:g} m/s), {cfg.n_obstacles} "
            f"obstacles in a {w:g} x {h:g} m arena"
        ),
        "seed": seed,
        "sim": {"duration": cfg.duration, "dt": cfg.dt, "plan_dt": cfg.plan_dt,
                "goal_motion": cfg.goal_motion},
        "view": {"d_opt": cfg.d_opt, "sigma": cfg.sigma},
        "controller": {"kind": cfg.controller},
        "robot_defaults": {
            "max_speed": cfg.robot_speed,
            "battery": {"capacity": cfg.battery_capacity, "per_meter": cfg.per_meter,
                        "per_radian": cfg.per_radian, "idle_power": cfg.idle_power,
                        **({} if cfg.sleep_power is None else {"sleep_power": cfg.sleep_power})},
        },
        "robots": [{"position": [round(float(x), 4), round(float(y), 4)],
                    "heading_deg": round(float(hd), 3)}
                   for (x, y), hd in zip(robots, headings, strict=True)],
        "targets": targets,
    }
    policy: Any = {"kind": "paper", "threshold": cfg.threshold, "hysteresis": cfg.hysteresis}
    if cfg.policy is not None:
        given = {"kind": cfg.policy} if isinstance(cfg.policy, str) else dict(cfg.policy)
        # the generator's threshold and hysteresis are the paper policy's defaults here
        policy = {**policy, **given} if given.get("kind") == "paper" else given
    document["policy"] = policy
    if cfg.personal_space > 0.0:
        document["personal_space"] = cfg.personal_space
    if cfg.foresight > 0.0:
        document["foresight"] = cfg.foresight
    if cfg.world:
        document["world"] = {
            "boundary": [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]],
            "obstacles": [{"rect": [round(float(v), 4) for v in b.bounds]} for b in boxes],
        }
    scenario = parse_scenario(document, file=f"generated-{seed}.yaml",
                              source=f"generated:{seed}")
    # shapely's box() is counter-clockwise already; drop the closing repeat
    outlines = tuple(np.asarray(shapely.get_coordinates(b.exterior)[:-1], dtype=np.float64)
                     for b in boxes)
    return GeneratedScenario(config=cfg, seed=seed, document=document, scenario=scenario,
                             obstacles=outlines)

