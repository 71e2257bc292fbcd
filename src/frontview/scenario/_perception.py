"""The ``perception`` section of a scenario: sensors, tracker and localizer by registered name.

Perception is optional; without it (or with ``perception: perfect``) the team
knows everything exactly, the paper's assumption. ``perception: estimated``
turns every stage on with its defaults (:func:`estimated_defaults` says which);
a mapping chooses each stage by its registered name, with its options, over a
``preset`` (default ``perfect``)::

    perception:
      preset: estimated          # perfect | estimated: the base the keys below change
      sensor:                    # target sensor (frontview.sensors.SENSORS): camera
        kind: camera
        fov_deg: 90              # CameraSensor fields; default fov and max_range: the view's
        period: 0.05             # s between scans (null: one per planning step)
      tracker: {kind: gnn, confirm_hits: 3, confirm_window: 4, delete_after: 1.5}
                                 # perfect | gnn (frontview.perception.TRACKERS): TrackerOptions
      observers:                 # fixed cameras besides the team's (the camera sensor's)
        - {position: [0, -1], heading_deg: 90}
      pose_sensor:               # the localizer's sensor: perfect | beacon
        kind: beacon
        beacons: [[0, 0], [4, 0], [0, 4]]   # default: the corners of the scene, see below
        ranging: {temperature: 20}          # RangingModel fields
        odometry: {slip_sigma: 0.02}        # OdometryModel fields
        faults: {multipath_prob: 0.2}       # FaultGenerator fields
        fix_interval: null       # and initial_sigma, initial_heading_sigma
      localizer:                 # perfect | beacon (frontview.perception.LOCALIZERS)
        kind: beacon
        detector: {alpha: 0.01}  # FaultDetector fields, or null: plain eq. (6)
        heading_gain: 0.5        # and start, heading_baseline
      scoring: {c: 1.0, p: 1}    # GOSPA cut-off (m) and order; also the observer mapping's

Each of ``sensor``, ``tracker``, ``pose_sensor`` and ``localizer`` may also be
just a name. A sensor must produce what its consumer ``consumes``
(:class:`~frontview.sensors.CameraScan` for a tracker,
:class:`~frontview.sensors.PoseReadings` for a localizer), which the builder
checks; the perfect tracker needs no target sensor.

The keys of the earlier format (``targets: kalman``, ``localization: beacon``,
top-level ``beacons``, ``ranging``, ``odometry``, ``faults``, ``detector``,
``sensor``/``tracker``/``localizer`` as plain field mappings) are still read:
``kalman`` now means the ``gnn`` tracker.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ..perception import (
    FaultDetector,
    FaultGenerator,
    LocalizerParams,
    OdometryModel,
    RangingModel,
)
from ..perception.base import LOCALIZERS, TRACKERS
from ..perception.tracker import TrackerOptions
from ..sensors.base import SENSORS
from ..sensors.camera import CameraSensor
from . import _reader as r

__all__ = ["PERCEPTION_KEYS", "PerceptionSpec", "Stage", "estimated_defaults",
           "parse_perception"]

PERCEPTION_KEYS = ("preset", "sensor", "tracker", "observers", "pose_sensor", "localizer",
                   "scoring")
_OLD_KEYS = ("targets", "localization", "beacons", "ranging", "odometry", "faults", "detector")
_STARTS = ("multistart", "dead-reckoning")
_POSE_SENSOR_PARTS = {"ranging": RangingModel, "odometry": OdometryModel,
                      "faults": FaultGenerator}
_POSE_SENSOR_NUMBERS = ("fix_interval", "initial_sigma", "initial_heading_sigma")
_LOCALIZER_NUMBERS = ("heading_baseline", "heading_gain")
_BEACON_MARGIN = 1.0  # m around the scene for the default beacons


@dataclass(frozen=True)
class Stage:
    """One stage of perception: a registered ``kind`` and its ``options`` (keyword arguments)."""

    kind: str
    options: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True, kw_only=True)
class PerceptionSpec:
    """The ``perception`` section, validated (see the module docstring).

    Attributes
    ----------
    sensor : Stage or None
        The target sensor (None with the perfect tracker).
    tracker : Stage
        ``perfect`` or a registered tracker.
    pose_sensor : Stage or None
        The localizer's sensor (None with the perfect localizer).
    localizer : Stage
    scoring : (float, float)
        GOSPA's cut-off ``c`` (m) and order ``p``.
    preset : str
    """

    sensor: Stage | None = None
    tracker: Stage = field(default_factory=lambda: Stage("perfect"))
    pose_sensor: Stage | None = None
    localizer: Stage = field(default_factory=lambda: Stage("perfect"))
    scoring: tuple[float, float] = (1.0, 1.0)
    preset: str = "perfect"

    @property
    def targets(self) -> str:
        """``perfect``, or the tracker's name."""
        return self.tracker.kind

    @property
    def localization(self) -> str:
        """``perfect``, or the localizer's name."""
        return self.localizer.kind

    @property
    def beacons(self) -> tuple[tuple[float, float], ...]:
        """The beacons of a beacon pose sensor (empty otherwise)."""
        if self.pose_sensor is None:
            return ()
        return tuple(tuple(b) for b in self.pose_sensor.options.get("beacons", ()))

    @property
    def observers(self) -> tuple[tuple[float, float, float], ...]:
        """The fixed cameras of the target sensor."""
        return () if self.sensor is None else tuple(self.sensor.options.get("fixed", ()))

    @property
    def estimated(self) -> bool:
        """Whether any stage is not perfect."""
        return self.tracker.kind != "perfect" or self.localizer.kind != "perfect"

    def localizer_params(self) -> LocalizerParams:
        """The :class:`~frontview.perception.LocalizerParams` of a beacon localizer."""
        sensor = {} if self.pose_sensor is None else dict(self.pose_sensor.options)
        sensor.pop("beacons", None)
        return LocalizerParams(**sensor, **self.localizer.options)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able summary for trace metadata."""
        return {"preset": self.preset, "targets": self.tracker.kind,
                "sensor": None if self.sensor is None else self.sensor.kind,
                "localization": self.localizer.kind,
                "pose_sensor": None if self.pose_sensor is None else self.pose_sensor.kind,
                "observers": len(self.observers), "beacons": [list(b) for b in self.beacons],
                "scoring": {"c": self.scoring[0], "p": self.scoring[1], "alpha": 2.0}}


def default_beacons(robots: Any, targets: Any, world: Any) -> tuple[tuple[float, float], ...]:
    """Four beacons at the corners of the scene, ``_BEACON_MARGIN`` (1 m) outside it.

    The scene is the world's bounding box, or in the open plane the box of the
    robots' and the targets' start positions.
    """
    if world is not None:
        x0, y0, x1, y1 = world.bounds
    else:
        pts = [tuple(rb.position) for rb in robots]
        pts += [tuple(m.start) for m in targets if getattr(m, "start", None) is not None]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        x0, y0, x1, y1 = min(xs), min(ys), max(xs), max(ys)
    x0, y0, x1, y1 = x0 - _BEACON_MARGIN, y0 - _BEACON_MARGIN, x1 + _BEACON_MARGIN, \
        y1 + _BEACON_MARGIN
    return ((x0, y0), (x1, y0), (x0, y1), (x1, y1))


def estimated_defaults(*, robots: Any, targets: Any, world: Any, view: Any,
                       sim: Any) -> PerceptionSpec:
    """What ``perception: estimated`` means for a scenario.

    * sensor ``camera``: the defaults of :class:`~frontview.sensors.CameraSensor`,
      with the view's field of view and range (the camera's image), scanning
      every simulation step;
    * tracker ``gnn``: the defaults of :class:`~frontview.perception.TrackerOptions`;
    * pose sensor ``beacon`` with four beacons at the corners of the scene, 1 m
      out (:func:`default_beacons`), and a ranging reach of at least the
      scene's diagonal (a large hall needs more than the default 5 m);
    * localizer ``beacon`` (:class:`~frontview.perception.RobotLocalizer`) with
      its defaults.
    """
    beacons = default_beacons(robots, targets, world)
    (x0, y0), (x1, y1) = beacons[0], beacons[3]
    reach = math.hypot(x1 - x0, y1 - y0) + 0.5
    ranging = RangingModel()
    if reach > ranging.max_range:
        ranging = replace(ranging, max_range=reach)
    return PerceptionSpec(
        preset="estimated",
        sensor=Stage("camera", {"fov": view.fov, "max_range": view.max_range,
                                "period": sim.dt}),
        tracker=Stage("gnn"),
        pose_sensor=Stage("beacon", {"beacons": beacons, "ranging": ranging}),
        localizer=Stage("beacon"),
    )


def _stage_of(value: Any, registry: Mapping[str, type], ctx: r.Context,
              extra: tuple[str, ...] = ()) -> tuple[str, Mapping[str, Any]]:
    """A stage given as a name or as a mapping with ``kind``: its name and raw options."""
    names = (*registry, *extra)
    if isinstance(value, str) or not isinstance(value, Mapping):
        return r.choice(value, names, ctx), {}
    data = r.mapping(value, ctx)
    if "kind" not in data:
        raise ctx.key("kind").fail(f"missing required key (expected one of "
                                   f"{', '.join(sorted(names))})")
    kind = r.choice(data["kind"], names, ctx.key("kind"))
    return kind, {k: v for k, v in data.items() if k != "kind"}


def _sensor(value: Any, ctx: r.Context, base: Stage | None, view: Any) -> Stage:
    kind, raw = _stage_of(value, SENSORS, ctx)
    if SENSORS[kind].role != "targets":
        raise ctx.fail(f"expected a target sensor, found {kind!r} (a sensor of "
                       f"{SENSORS[kind].role})")
    values = dict(base.options) if base is not None and base.kind == kind else {
        "fov": view.fov, "max_range": view.max_range}
    values.update(r.read_fields(CameraSensor, raw, ctx, exclude=("fixed",), angles=("fov",)))
    r.construct(CameraSensor, values, raw, ctx, angles=("fov",))
    return Stage(kind, values)


def _tracker(value: Any, ctx: r.Context, base: Stage) -> Stage:
    kind, raw = _stage_of(value, TRACKERS, ctx, extra=("perfect",))
    if kind == "perfect":
        r.reject_unknown(raw, (), ctx)
        return Stage("perfect")
    values = dict(base.options) if base.kind == kind else {}
    values.update(r.read_fields(TrackerOptions, raw, ctx))
    r.construct(TrackerOptions, values, raw, ctx)
    return Stage(kind, values)


def _pose_sensor(value: Any, ctx: r.Context, base: Stage | None) -> Stage:
    kind, raw = _stage_of(value, SENSORS, ctx)
    if SENSORS[kind].role != "poses":
        raise ctx.fail(f"expected a pose sensor, found {kind!r} (a sensor of "
                       f"{SENSORS[kind].role})")
    if kind == "perfect":
        r.reject_unknown(raw, (), ctx)
        return Stage("perfect")
    r.reject_unknown(raw, ("beacons", *_POSE_SENSOR_PARTS, *_POSE_SENSOR_NUMBERS), ctx)
    values: dict[str, Any] = dict(base.options) if base is not None and base.kind == kind else {}
    if "beacons" in raw:
        beacons = r.convert(raw["beacons"], "points", False, ctx.key("beacons"), degrees=False)
        if not beacons:
            raise ctx.key("beacons").error("at least one beacon [x, y]", raw["beacons"])
        values["beacons"] = beacons
    if "beacons" not in values:
        raise ctx.key("beacons").fail("missing required key (expected a list of points)")
    for key, cls in _POSE_SENSOR_PARTS.items():
        if key in raw:
            values[key] = r.read_dataclass(cls, raw[key], ctx.key(key))
    own = r.read_fields(LocalizerParams, {k: raw[k] for k in _POSE_SENSOR_NUMBERS if k in raw},
                        ctx, exclude=(*_POSE_SENSOR_PARTS, "detector", "start"))
    values.update(own)
    r.construct(LocalizerParams, {k: v for k, v in values.items() if k != "beacons"}, raw, ctx)
    return Stage(kind, values)


def _localizer(value: Any, ctx: r.Context, base: Stage) -> Stage:
    kind, raw = _stage_of(value, LOCALIZERS, ctx)
    if kind == "perfect":
        r.reject_unknown(raw, (), ctx)
        return Stage("perfect")
    r.reject_unknown(raw, ("detector", "start", *_LOCALIZER_NUMBERS), ctx)
    values: dict[str, Any] = dict(base.options) if base.kind == kind else {}
    if "detector" in raw:
        dc = ctx.key("detector")
        if raw["detector"] is None:
            values["detector"] = None
        else:
            det_raw = r.mapping(raw["detector"], dc)
            det = r.read_fields(FaultDetector, det_raw, dc, exclude=("start",), extra=("start",))
            if "start" in det_raw:
                det["start"] = r.choice(det_raw["start"], _STARTS, dc.key("start"))
            values["detector"] = r.construct(FaultDetector, det, det_raw, dc)
    if "start" in raw:
        values["start"] = r.choice(raw["start"], _STARTS, ctx.key("start"))
    values.update(r.read_fields(LocalizerParams, {k: raw[k] for k in _LOCALIZER_NUMBERS
                                                  if k in raw}, ctx,
                                exclude=(*_POSE_SENSOR_PARTS, "detector", "start",
                                         *_POSE_SENSOR_NUMBERS)))
    r.construct(LocalizerParams, values, raw, ctx)
    return Stage(kind, values)


def _observer_pose(item: Any, ctx: r.Context) -> tuple[float, float, float]:
    item = r.mapping(item, ctx)
    r.reject_unknown(item, ("position", "heading_deg"), ctx)
    if "position" not in item:
        raise ctx.key("position").fail("missing required key (expected a point [x, y])")
    x, y = r.convert(item["position"], "point", False, ctx.key("position"), degrees=False)
    heading = r.convert(item.get("heading_deg", 0.0), "number", False, ctx.key("heading_deg"),
                        degrees=True)
    if not math.isfinite(heading) or not (math.isfinite(x) and math.isfinite(y)):
        raise ctx.error("a finite pose", item)
    return (x, y, heading)


def _modernise(data: Mapping[str, Any], ctx: r.Context) -> dict[str, Any]:
    """The earlier format's keys rewritten into the current ones."""
    out = {k: v for k, v in data.items() if k not in _OLD_KEYS}
    targets = data.get("targets")
    if targets is not None:
        kind = r.choice(targets, ("perfect", "kalman", *TRACKERS), ctx.key("targets"))
        kind = "gnn" if kind == "kalman" else kind
        old = data.get("tracker")
        if isinstance(old, Mapping) and "kind" not in old:  # TrackerParams-style options
            out["tracker"] = {"kind": kind, **{k: v for k, v in old.items()
                                               if k != "init_position_sigma"}}
        elif "tracker" not in data:
            out["tracker"] = kind
        if kind != "perfect" and isinstance(data.get("sensor"), Mapping) and \
                "kind" not in data["sensor"]:
            out["sensor"] = {"kind": "camera", "max_range": 4.0, **data["sensor"]}
    elif isinstance(data.get("sensor"), Mapping) and "kind" not in data["sensor"]:
        raise ctx.key("sensor").fail("only used with a tracker (tracker: gnn)")
    localization = data.get("localization")
    pose_keys = [k for k in ("beacons", "ranging", "odometry", "faults") if k in data]
    if localization is not None:
        kind = r.choice(localization, tuple(LOCALIZERS), ctx.key("localization"))
        old_loc = data.get("localizer")
        if kind == "perfect":
            if pose_keys or "detector" in data:
                key = (pose_keys or ["detector"])[0]
                raise ctx.key(key).fail("only used with localization: beacon")
            out["localizer"] = "perfect"
        else:
            pose = {"kind": "beacon", **{k: data[k] for k in pose_keys}}
            loc: dict[str, Any] = {"kind": kind}
            if "detector" in data:
                loc["detector"] = data["detector"]
            if isinstance(old_loc, Mapping) and "kind" not in old_loc:
                lc = ctx.key("localizer")
                for key, value in old_loc.items():
                    if key in _POSE_SENSOR_NUMBERS:
                        pose[key] = value
                    elif key in ("start", *_LOCALIZER_NUMBERS):
                        loc[key] = value
                    else:
                        r.reject_unknown({key: value}, ("start", *_LOCALIZER_NUMBERS,
                                                        *_POSE_SENSOR_NUMBERS), lc)
            if "beacons" not in data:
                raise ctx.key("beacons").fail("missing required key (expected a list of points)")
            out["pose_sensor"], out["localizer"] = pose, loc
    elif pose_keys or "detector" in data:
        key = (pose_keys or ["detector"])[0]
        raise ctx.key(key).fail("only used with localization: beacon")
    return out


def parse_perception(data: Any, ctx: r.Context, *, robots: Any, targets: Any, world: Any,
                     view: Any, sim: Any) -> PerceptionSpec | None:
    """The ``perception`` section (None when absent)."""
    if data is None:
        return None
    estimated = estimated_defaults(robots=robots, targets=targets, world=world, view=view,
                                   sim=sim)
    if isinstance(data, str):
        name = r.choice(data, ("perfect", "estimated"), ctx)
        return PerceptionSpec() if name == "perfect" else estimated
    data = r.mapping(data, ctx)
    r.reject_unknown(data, (*PERCEPTION_KEYS, *_OLD_KEYS), ctx)
    data = _modernise(data, ctx)
    preset = r.choice(data.get("preset", "perfect"), ("perfect", "estimated"), ctx.key("preset"))
    base = estimated if preset == "estimated" else PerceptionSpec()
    tracker = (_tracker(data["tracker"], ctx.key("tracker"), base.tracker) if "tracker" in data
               else base.tracker)
    sensor = base.sensor
    if "sensor" in data:
        if tracker.kind == "perfect":
            raise ctx.key("sensor").fail("only used with a tracker (tracker: gnn)")
        sensor = _sensor(data["sensor"], ctx.key("sensor"), base.sensor, view)
    elif tracker.kind != "perfect" and sensor is None:
        sensor = Stage("camera", {"fov": view.fov, "max_range": view.max_range})
    if tracker.kind == "perfect":
        sensor = None
    if "observers" in data:
        oc = ctx.key("observers")
        if sensor is None:
            raise oc.fail("only used with a tracker (tracker: gnn)")
        fixed = tuple(_observer_pose(item, oc.item(i))
                      for i, item in enumerate(r.sequence(data["observers"], oc)))
        sensor = Stage(sensor.kind, {**sensor.options, "fixed": fixed})
    localizer = (_localizer(data["localizer"], ctx.key("localizer"), base.localizer)
                 if "localizer" in data else base.localizer)
    pose_sensor = base.pose_sensor
    if "pose_sensor" in data:
        if localizer.kind == "perfect":
            raise ctx.key("pose_sensor").fail("only used with a localizer (localizer: beacon)")
        pose_sensor = _pose_sensor(data["pose_sensor"], ctx.key("pose_sensor"), base.pose_sensor)
    elif localizer.kind != "perfect" and pose_sensor is None:
        pose_sensor = estimated.pose_sensor
    if localizer.kind == "perfect":
        pose_sensor = None
    scoring = base.scoring
    if "scoring" in data:
        sc = ctx.key("scoring")
        raw = r.mapping(data["scoring"], sc)
        r.reject_unknown(raw, ("c", "p"), sc)
        c = r.convert(raw.get("c", scoring[0]), "number", False, sc.key("c"), degrees=False)
        p = r.convert(raw.get("p", scoring[1]), "number", False, sc.key("p"), degrees=False)
        if c <= 0:
            raise sc.key("c").error("> 0", raw.get("c"))
        if p < 1:
            raise sc.key("p").error(">= 1", raw.get("p"))
        scoring = (c, p)
    return PerceptionSpec(sensor=sensor, tracker=tracker, pose_sensor=pose_sensor,
                          localizer=localizer, scoring=scoring, preset=preset)
