"""The optional world sections of a scenario file: ``world``, ``navigation``, ``traffic``, ``idle``.

::

    world:                       # the region S (frontview.world.Region.from_mapping)
      boundary: [[0, 0], [12, 0], [12, 8], [0, 8]]
      obstacles:                 # polygons, {rect: [xmin, ymin, xmax, ymax]},
        - {rect: [5, 3, 6, 5]}   # or {circle: [x, y, r]}
      entrances: {west: [[0, 3], [0, 5]]}
      exits: {east: [[12, 3], [12, 5]]}
    navigation:                  # robot bodies and the navigator (NavigationParams)
      radius: 0.15               # required, m; max_speed and dt come from the robots and sim
      path_margin: 0.05
    traffic:                     # targets that come and go
      radius: 0.2                # walkers' body radius, m
      visitors:                  # explicit walkers (Visitor)
        - {entrance: west, exit: east, enter_at: 0.0, speed: 0.3}
        - {entrance: west, exit: east, enter_at: 5.0, speed: 0.3, stop: [8, 2], dwell: 4}
      arrivals:                  # and/or a seeded Poisson process (ArrivalProcess)
        rate: 0.1                # per second
        entrances: {west: 3}     # names with weights, or a list of names
        exits: [east]
        speed: [0.25, 0.35]      # a number or a range
    idle: busy-paths             # stop | busy-paths, or {kind: busy-paths, cell: 0.5, ...}

``navigation``, ``traffic`` and ``idle`` need a ``world``; with a world, robots
must start ``navigation.radius`` clear of walls, obstacles and each other,
and every named doorway must exist.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..config import DEFAULT_RADIUS, IDLE_POLICIES, IdlePolicy
from ..errors import FrontviewError, ScenarioError
from ..targets.visitors import ArrivalProcess, Traffic, Visitor
from ..world.navigation import NavigationParams
from ..world.region import Region
from . import _reader as r

__all__ = ["WORLD_KEYS", "parse_world_sections"]

WORLD_KEYS = ("world", "navigation", "traffic", "idle")
"""Top-level keys read here."""

_TRAFFIC_KEYS = ("radius", "visitors", "arrivals")
_ARRIVAL_KEYS = ("rate", "start", "stop", "max_visitors", "entrances", "exits", "speed",
                 "stops", "dwell")


def _region(data: Any, ctx: r.Context) -> Region:
    try:
        return Region.from_mapping(data, where=ctx.path)
    except ScenarioError as exc:
        raise ScenarioError(f"{ctx.file}: {exc}") from None
    except FrontviewError as exc:  # geometry checks below the reader (extent, degenerate)
        raise ctx.fail(str(exc)) from None


def _navigation(data: Any, ctx: r.Context, dt: float) -> NavigationParams:
    data = r.mapping(data, ctx)
    values = r.read_fields(NavigationParams, data, ctx, exclude=("max_speed", "dt"))
    # max_speed and dt are placeholders: the simulator takes them from the robots and sim
    return r.construct(NavigationParams, {**values, "max_speed": 1.0, "dt": dt}, data, ctx)


def _number_or_range(value: Any, ctx: r.Context) -> float | tuple[float, float]:
    if isinstance(value, list):
        if len(value) != 2:
            raise ctx.error("a number or a range [lo, hi]", value)
        lo = r.convert(value[0], "number", False, ctx.item(0), degrees=False)
        hi = r.convert(value[1], "number", False, ctx.item(1), degrees=False)
        return (lo, hi)
    return float(r.convert(value, "number", False, ctx, degrees=False))


def _doorways(value: Any, ctx: r.Context) -> Any:
    if value is None:
        return None
    if isinstance(value, list):
        for i, name in enumerate(value):
            r.convert(name, "str", False, ctx.item(i), degrees=False)
        return value
    data = r.mapping(value, ctx)
    for name, w in data.items():
        if not r.convert(w, "number", False, ctx.key(name), degrees=False) > 0:
            raise ctx.key(name).error("a weight > 0", w)
    return dict(data)


def _arrivals(data: Any, ctx: r.Context) -> ArrivalProcess:
    data = r.mapping(data, ctx)
    r.reject_unknown(data, _ARRIVAL_KEYS, ctx)
    if "rate" not in data:
        raise ctx.key("rate").fail("missing required key (expected a number, arrivals per s)")
    values: dict[str, Any] = {}
    for key in ("rate", "start", "dwell"):
        if key in data:
            values[key] = r.convert(data[key], "number", False, ctx.key(key), degrees=False)
    if "stop" in data:
        values["stop"] = r.convert(data["stop"], "number", True, ctx.key("stop"), degrees=False)
    if "max_visitors" in data:
        values["max_visitors"] = r.convert(data["max_visitors"], "int", False,
                                           ctx.key("max_visitors"), degrees=False)
    if "speed" in data:
        values["speed"] = _number_or_range(data["speed"], ctx.key("speed"))
    for key in ("entrances", "exits"):
        if key in data:
            values[key] = _doorways(data[key], ctx.key(key))
    if "stops" in data:
        values["stops"] = r.convert(data["stops"], "points", False, ctx.key("stops"),
                                    degrees=False)
    return r.construct(ArrivalProcess, values, data, ctx)


def _traffic(data: Any, ctx: r.Context, world: Region) -> Traffic:
    data = r.mapping(data, ctx)
    r.reject_unknown(data, _TRAFFIC_KEYS, ctx)
    values: dict[str, Any] = {}
    if "radius" in data:
        values["radius"] = r.convert(data["radius"], "number", False, ctx.key("radius"),
                                     degrees=False)
    visitors = []
    if "visitors" in data:
        vctx = ctx.key("visitors")
        for i, item in enumerate(r.sequence(data["visitors"], vctx)):
            ictx = vctx.item(i)
            visitor = r.read_dataclass(Visitor, item, ictx)
            try:
                visitor.check(world, where=ictx.path)
            except ValueError as exc:
                raise ScenarioError(f"{ctx.file}: {exc}") from None
            visitors.append(visitor)
    values["visitors"] = tuple(visitors)
    if data.get("arrivals") is not None:
        actx = ctx.key("arrivals")
        arrivals = _arrivals(data["arrivals"], actx)
        try:
            arrivals.check(world, where=actx.path)
        except ValueError as exc:
            raise ScenarioError(f"{ctx.file}: {exc}") from None
        values["arrivals"] = arrivals
    if not visitors and "arrivals" not in values:
        raise ctx.fail("expected visitors or arrivals (or both), found neither")
    return r.construct(Traffic, values, data, ctx)


def _idle(data: Any, ctx: r.Context) -> IdlePolicy:
    if isinstance(data, str) or not isinstance(data, Mapping):
        return IdlePolicy(kind=r.choice(data, IDLE_POLICIES, ctx))
    return r.read_dataclass(IdlePolicy, data, ctx)


def _check_robots(robots: Any, world: Region, radius: float, ctx: r.Context) -> None:
    p = np.array([rb.position for rb in robots], dtype=float)
    free = np.asarray(world.is_free(p, clearance=radius))
    if not free.all():
        i = int(np.flatnonzero(~free)[0])
        raise ctx.key("robots").item(i).key("position").fail(
            f"{p[i].tolist()} is not {radius} m clear of the walls and obstacles of the world "
            "(navigation.radius)"
        )
    gap = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1])
    np.fill_diagonal(gap, np.inf)
    if len(p) > 1 and gap.min() < 2 * radius:
        a, b = sorted(int(x) for x in np.unravel_index(int(np.argmin(gap)), gap.shape))
        raise ctx.key("robots").item(b).key("position").fail(
            f"{p[b].tolist()} is {gap[a, b]:.4g} m from robots[{a}], closer than "
            f"2 * navigation.radius = {2 * radius}"
        )


def parse_world_sections(
    data: Mapping[str, Any], ctx: r.Context, *, robots: Any, dt: float
) -> dict[str, Any]:
    """Read the world sections of a scenario; returns the :class:`Scenario` fields they set.

    Raises
    ------
    ScenarioError
        Naming the file and the key path (``world.obstacles[1].rect ...``,
        ``traffic.visitors[0].entrance ...``).
    """
    out: dict[str, Any] = {"world": None, "navigation": None, "traffic": None, "idle": None}
    if data.get("world") is None:
        for key in WORLD_KEYS[1:]:
            if data.get(key) is not None:
                raise ctx.key(key).fail("needs a world section (the region S) to act in")
        return out
    world = _region(data["world"], ctx.key("world"))
    out["world"] = world
    if data.get("navigation") is not None:
        out["navigation"] = _navigation(data["navigation"], ctx.key("navigation"), dt)
    radius = DEFAULT_RADIUS if out["navigation"] is None else out["navigation"].radius
    _check_robots(robots, world, radius, ctx)
    if data.get("traffic") is not None:
        out["traffic"] = _traffic(data["traffic"], ctx.key("traffic"), world)
    if data.get("idle") is not None:
        out["idle"] = _idle(data["idle"], ctx.key("idle"))
    return out
