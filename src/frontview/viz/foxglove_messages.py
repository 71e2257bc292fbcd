"""A run as Foxglove messages: one set of channels shared by the MCAP export and the live stream.

Topics (all in the ``world`` frame; x, y in metres, the plane z = 0):

``/frontview/world`` (``foxglove.SceneUpdate``, once)
    The region S: boundary, obstacles (filled), entrances (green) and exits
    (red; purple when a door is both).
``/frontview/scene`` (``foxglove.SceneUpdate``, every sample)
    Robots (body, heading arrow, field-of-view wedge at the pan angle, label),
    targets (body, facing arrow, label), goals with a line from their robot,
    observer lines, and the single-camera optimum. Each message first deletes
    the previous sample's entities, so absent targets disappear.
``/tf`` (``foxglove.FrameTransforms``, every sample)
    ``world -> robot_<i>`` (position, heading), ``robot_<i> -> camera_<i>``
    (pan relative to the heading) and ``world -> target_<k>`` (position,
    facing), numbered from 0 like the trace.
``/frontview/evaluation`` (JSON, every sample)
    ``cameras[i].evaluation`` (eq. 5, null when observing nothing),
    ``cameras[i].energy``, ``targets[k].evaluation`` (eq. 3), ``targets[k].observer``
    (-1 for none), ``single_camera_best`` and ``threshold``: paths a Plot panel
    can draw, e.g. ``/frontview/evaluation.cameras[0].evaluation``.
``/frontview/plan`` (JSON, at every planning step)
    The groups (robot, targets, goal, planned score), released and
    unavailable robots (see :func:`frontview.viz.frames.plan_steps`).

Message times are ``start_ns`` plus the simulation time. Robots and targets
are numbered from 0 in every field; the labels drawn say "1" for robot 0, as
the plots do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .frames import PlanStep, SceneSample, VizError

__all__ = [
    "EVALUATION_SCHEMA",
    "PLAN_SCHEMA",
    "TOPICS",
    "FoxgloveChannels",
    "SceneStyle",
    "evaluation_message",
    "plan_message",
    "require_foxglove",
    "style_for",
]

#: every topic written, in the order of the module docstring
TOPICS = ("/frontview/world", "/frontview/scene", "/tf", "/frontview/evaluation",
          "/frontview/plan")

_NUMBER = {"type": ["number", "null"]}

#: JSON schema of ``/frontview/evaluation``
EVALUATION_SCHEMA: dict[str, Any] = {
    "title": "frontview.Evaluation",
    "type": "object",
    "properties": {
        "t": {"type": "number", "description": "simulation time, s"},
        "single_camera_best": _NUMBER,
        "threshold": {"type": "number"},
        "mean_target_evaluation": _NUMBER,
        "cameras": {"type": "array", "items": {"type": "object", "properties": {
            "robot": {"type": "integer"}, "evaluation": _NUMBER, "energy": {"type": "number"},
            "available": {"type": "boolean"}, "targets": {"type": "integer"}}}},
        "targets": {"type": "array", "items": {"type": "object", "properties": {
            "target": {"type": "integer"}, "evaluation": _NUMBER,
            "observer": {"type": "integer"}, "active": {"type": "boolean"}}}},
    },
}

#: JSON schema of ``/frontview/plan``
PLAN_SCHEMA: dict[str, Any] = {
    "title": "frontview.Plan",
    "type": "object",
    "properties": {
        "index": {"type": "integer"},
        "t": {"type": "number"},
        "groups": {"type": "array", "items": {"type": "object", "properties": {
            "robot": {"type": "integer"}, "label": {"type": "string"},
            "targets": {"type": "array", "items": {"type": "integer"}},
            "goal": {"type": "array", "items": _NUMBER}, "planned": _NUMBER}}},
        "released": {"type": "array", "items": {"type": "integer"}},
        "unavailable": {"type": "array", "items": {"type": "integer"}},
        "groups_count": {"type": "integer"},
    },
}

_PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
            "#7f7f7f", "#bcbd22", "#17becf")


def require_foxglove() -> Any:
    """Import ``foxglove`` (the ``viz`` extra) or say how to install it."""
    try:
        import foxglove
        import foxglove.messages
    except ImportError as exc:  # pragma: no cover - the extra is installed in tests
        raise VizError(
            "Foxglove output needs the viz extra: pip install 'frontview[viz]' "
            f"({exc})"
        ) from exc
    return foxglove


def _rgb(i: int) -> tuple[float, float, float]:
    if i < len(_PALETTE):
        h = _PALETTE[i]
        return int(h[1:3], 16) / 255, int(h[3:5], 16) / 255, int(h[5:7], 16) / 255
    import colorsys

    return colorsys.hls_to_rgb(((i * 137.508) % 360) / 360, 0.42, 0.62)


def _none(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


@dataclass(frozen=True, kw_only=True)
class SceneStyle:
    """Sizes of what is drawn in the 3D panel (metres and radians).

    Attributes
    ----------
    radius : float
        Robot body radius.
    fov : float
        Wedge angle (the camera's field of view; a nominal 120 degrees when
        the run has none).
    reach : float
        Wedge length.
    wedge_segments : int
        Triangles per wedge.
    """

    radius: float
    fov: float
    reach: float
    wedge_segments: int = 12

    def __post_init__(self) -> None:
        for name in ("radius", "fov", "reach"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise VizError(f"SceneStyle.{name} must be a finite number > 0, got {value!r}")
        if self.wedge_segments < 1:
            raise VizError(f"SceneStyle.wedge_segments must be >= 1, got {self.wedge_segments}")


def evaluation_message(sample: SceneSample, threshold: float) -> dict[str, Any]:
    """The JSON of ``/frontview/evaluation`` for one sample."""
    obs = np.asarray(sample.observer)
    active = np.asarray(sample.active, dtype=bool)
    counts = np.bincount(obs[obs >= 0], minlength=len(sample.robots))
    te = np.asarray(sample.target_eval, dtype=float)
    present = te[active]
    mean = float(np.nansum(present) / present.size) if present.size else float("nan")
    return {
        "t": float(sample.t),
        "single_camera_best": _none(sample.single_camera_best),
        "threshold": float(threshold),
        "mean_target_evaluation": _none(mean),
        "cameras": [{"robot": i, "evaluation": _none(e), "energy": float(en),
                     "available": bool(a), "targets": int(c)}
                    for i, (e, en, a, c) in enumerate(zip(
                        sample.camera_eval, sample.energy, sample.available, counts,
                        strict=True))],
        "targets": [{"target": k, "evaluation": _none(e), "observer": int(o),
                     "active": bool(a)}
                    for k, (e, o, a) in enumerate(zip(te, obs, active, strict=True))],
    }


def plan_message(plan: PlanStep) -> dict[str, Any]:
    """The JSON of ``/frontview/plan`` for one planning step."""
    return {
        "index": plan.index, "t": plan.t,
        "groups": [{"robot": g.camera, "label": f"camera {g.camera + 1}",
                    "targets": list(g.targets), "goal": [_none(v) for v in g.goal],
                    "planned": _none(g.planned)} for g in plan.groups],
        "groups_count": len(plan.groups),
        "released": list(plan.released), "unavailable": list(plan.unavailable),
    }


class FoxgloveChannels:
    """The channels of :data:`TOPICS` on one Foxglove context, and the code that fills them.

    Parameters
    ----------
    context : foxglove.Context
        Where the messages go: an MCAP writer or a WebSocket server opened on
        the same context receives them.
    style : SceneStyle
    threshold : float
        Written into every evaluation message (the planner's threshold).
    start_ns : int
        Time of t = 0, nanoseconds.
    """

    def __init__(self, context: Any, *, style: SceneStyle, threshold: float,
                 start_ns: int = 0) -> None:
        fg = require_foxglove()
        from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel

        self._m = fg.messages
        self.style, self.threshold, self.start_ns = style, float(threshold), int(start_ns)
        self.world = SceneUpdateChannel("/frontview/world", context=context)
        self.scene = SceneUpdateChannel("/frontview/scene", context=context)
        self.tf = FrameTransformsChannel("/tf", context=context)
        self.evaluation = fg.Channel("/frontview/evaluation", schema=EVALUATION_SCHEMA,
                                     context=context)
        self.plan = fg.Channel("/frontview/plan", schema=PLAN_SCHEMA, context=context)
        half = 0.5 * style.fov
        ang = np.linspace(-half, half, style.wedge_segments + 1)
        self._arc = np.column_stack([style.reach * np.cos(ang), style.reach * np.sin(ang)])

    # -- small builders ------------------------------------------------------------------
    def _ns(self, t: float) -> int:
        return self.start_ns + round(float(t) * 1e9)

    def _stamp(self, t: float) -> Any:
        ns = self._ns(t)
        return self._m.Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)

    def _yaw(self, yaw: float) -> Any:
        return self._m.Quaternion(z=math.sin(0.5 * float(yaw)), w=math.cos(0.5 * float(yaw)))

    def _pose(self, x: float, y: float, z: float = 0.0, yaw: float = 0.0) -> Any:
        m = self._m
        return m.Pose(position=m.Vector3(x=float(x), y=float(y), z=float(z)),
                      orientation=self._yaw(yaw))

    def _color(self, rgb: tuple[float, float, float], a: float = 1.0) -> Any:
        return self._m.Color(r=rgb[0], g=rgb[1], b=rgb[2], a=a)

    def _line(self, pts: Any, rgb: tuple[float, float, float], *, thickness: float,
              loop: bool = False, a: float = 1.0) -> Any:
        m = self._m
        kind = m.LinePrimitiveLineType.LineLoop if loop else m.LinePrimitiveLineType.LineStrip
        return m.LinePrimitive(type=kind, pose=self._pose(0, 0), thickness=thickness,
                               scale_invariant=False, color=self._color(rgb, a),
                               points=[m.Point3(x=float(p[0]), y=float(p[1]), z=0.0)
                                       for p in pts])

    def _text(self, x: float, y: float, z: float, text: str) -> Any:
        m = self._m
        return m.TextPrimitive(pose=self._pose(x, y, z), billboard=True, font_size=14.0,
                               scale_invariant=True, color=self._color((0.05, 0.05, 0.05)),
                               text=text)

    # -- the world -----------------------------------------------------------------------
    def log_world(self, world: Any, t: float = 0.0) -> None:
        """Log the region S once (nothing in the open plane but an empty update)."""
        m = self._m
        entities = []
        if world is not None:
            import shapely

            data = world.to_mapping()
            stamp = self._stamp(t)
            wall = (0.2, 0.2, 0.2)
            entities.append(m.SceneEntity(
                timestamp=stamp, frame_id="world", id="world/boundary",
                lines=[self._line(data["boundary"], wall, thickness=0.04, loop=True)]))
            for j, poly in enumerate(data.get("obstacles", [])):
                tris = shapely.constrained_delaunay_triangles(shapely.Polygon(poly))
                points = [m.Point3(x=float(x), y=float(y), z=0.0)
                          for tri in tris.geoms for x, y in tri.exterior.coords[:3]]
                entities.append(m.SceneEntity(
                    timestamp=stamp, frame_id="world", id=f"world/obstacle/{j}",
                    triangles=[m.TriangleListPrimitive(
                        pose=self._pose(0, 0), points=points,
                        color=self._color((0.6, 0.6, 0.6), 0.9))],
                    lines=[self._line(poly, (0.3, 0.3, 0.3), thickness=0.02, loop=True)]))
            doors: dict[str, list[Any]] = {}
            for role in ("entrances", "exits"):
                for name, seg in (data.get(role) or {}).items():
                    key = repr(seg)
                    doors.setdefault(key, [name, seg, []])[2].append(
                        "entrance" if role == "entrances" else "exit")
            for j, (name, seg, roles) in enumerate(doors.values()):
                rgb = ((0.48, 0.25, 0.75) if len(roles) > 1 else
                       (0.16, 0.62, 0.23) if roles[0] == "entrance" else (0.75, 0.22, 0.17))
                mid = np.mean(np.asarray(seg, dtype=float), axis=0)
                entities.append(m.SceneEntity(
                    timestamp=stamp, frame_id="world", id=f"world/door/{j}",
                    lines=[self._line(seg, rgb, thickness=0.08)],
                    texts=[self._text(mid[0], mid[1], 0.1, f"{name} ({' and '.join(roles)})")]))
        self.world.log(m.SceneUpdate(entities=entities), log_time=self._ns(t))

    # -- one sample ----------------------------------------------------------------------
    def log_sample(self, sample: SceneSample) -> None:
        """Log the scene, the transforms and the evaluations of one sample."""
        m = self._m
        t = float(sample.t)
        ns, stamp = self._ns(t), self._stamp(t)
        st = self.style
        r = st.radius
        robots = np.asarray(sample.robots, dtype=float)
        targets = np.asarray(sample.targets, dtype=float)
        goals = np.asarray(sample.goals, dtype=float)
        observer = np.asarray(sample.observer)
        active = np.asarray(sample.active, dtype=bool) & np.isfinite(targets[:, 0])
        cam_eval = np.asarray(sample.camera_eval, dtype=float)
        entities = []
        transforms = []
        for i, (x, y, heading, pan) in enumerate(robots):
            rgb = _rgb(i)
            alive = bool(sample.available[i])
            body = rgb if alive else (0.6, 0.6, 0.6)
            fan = [m.Point3(x=0.0, y=0.0, z=0.01)]
            wedge_pts = []
            for a, b in zip(self._arc[:-1], self._arc[1:], strict=True):
                wedge_pts += [fan[0], m.Point3(x=float(a[0]), y=float(a[1]), z=0.01),
                              m.Point3(x=float(b[0]), y=float(b[1]), z=0.01)]
            watching = math.isfinite(cam_eval[i])
            entities.append(m.SceneEntity(
                timestamp=stamp, frame_id="world", id=f"robot/{i}",
                metadata=[m.KeyValuePair(key="camera", value=str(i + 1)),
                          m.KeyValuePair(key="evaluation", value=f"{cam_eval[i]:.3f}"),
                          m.KeyValuePair(key="available", value=str(alive).lower())],
                cylinders=[m.CylinderPrimitive(pose=self._pose(x, y, 0.5 * r),
                                               size=m.Vector3(x=2 * r, y=2 * r, z=r),
                                               bottom_scale=1.0, top_scale=1.0,
                                               color=self._color(body))],
                arrows=[m.ArrowPrimitive(pose=self._pose(x, y, r, heading),
                                         shaft_length=1.2 * r, shaft_diameter=0.25 * r,
                                         head_length=0.6 * r, head_diameter=0.6 * r,
                                         color=self._color((0.1, 0.1, 0.1)))],
                triangles=[] if not alive else [m.TriangleListPrimitive(
                    pose=self._pose(x, y, 0.0, pan), points=wedge_pts,
                    color=self._color(rgb, 0.22 if watching else 0.07))],
                texts=[self._text(x + r, y + r, 2 * r, str(i + 1))]))
            transforms.append(m.FrameTransform(
                timestamp=stamp, parent_frame_id="world", child_frame_id=f"robot_{i}",
                translation=m.Vector3(x=float(x), y=float(y), z=0.0),
                rotation=self._yaw(heading)))
            transforms.append(m.FrameTransform(
                timestamp=stamp, parent_frame_id=f"robot_{i}", child_frame_id=f"camera_{i}",
                translation=m.Vector3(x=0.0, y=0.0, z=r),
                rotation=self._yaw(pan - heading)))
            gx, gy = goals[i]
            if math.isfinite(gx) and math.isfinite(gy):
                entities.append(m.SceneEntity(
                    timestamp=stamp, frame_id="world", id=f"goal/{i}",
                    spheres=[m.SpherePrimitive(pose=self._pose(gx, gy, 0.3 * r),
                                               size=m.Vector3(x=0.6 * r, y=0.6 * r, z=0.6 * r),
                                               color=self._color(rgb, 0.9))],
                    lines=[self._line([(x, y), (gx, gy)], rgb, thickness=0.15 * r, a=0.6)]))
        for k in np.flatnonzero(active):
            x, y, phi = targets[k]
            entities.append(m.SceneEntity(
                timestamp=stamp, frame_id="world", id=f"target/{k}",
                metadata=[m.KeyValuePair(key="object", value=str(k + 1)),
                          m.KeyValuePair(key="observer", value=str(int(observer[k])))],
                cubes=[m.CubePrimitive(pose=self._pose(x, y, 0.7 * r, phi),
                                       size=m.Vector3(x=1.4 * r, y=1.4 * r, z=1.4 * r),
                                       color=self._color((0.95, 0.95, 0.95)))],
                arrows=[m.ArrowPrimitive(pose=self._pose(x, y, 1.5 * r, phi),
                                         shaft_length=1.6 * r, shaft_diameter=0.3 * r,
                                         head_length=0.7 * r, head_diameter=0.7 * r,
                                         color=self._color((0.1, 0.1, 0.1)))],
                texts=[self._text(x + r, y - r, 2 * r, f"O{k + 1}")]))
            transforms.append(m.FrameTransform(
                timestamp=stamp, parent_frame_id="world", child_frame_id=f"target_{k}",
                translation=m.Vector3(x=float(x), y=float(y), z=0.0),
                rotation=self._yaw(phi)))
            o = int(observer[k])
            if o >= 0:
                ox, oy = robots[o, :2]
                entities.append(m.SceneEntity(
                    timestamp=stamp, frame_id="world", id=f"observe/{k}",
                    lines=[self._line([(ox, oy), (x, y)], _rgb(o), thickness=0.2 * r)]))
        sx, sy = np.asarray(sample.single_camera_goal, dtype=float)
        if math.isfinite(sx) and math.isfinite(sy):
            ring = np.linspace(0, 2 * math.pi, 24, endpoint=False)
            pts = np.column_stack([sx + 0.9 * r * np.cos(ring), sy + 0.9 * r * np.sin(ring)])
            entities.append(m.SceneEntity(
                timestamp=stamp, frame_id="world", id="single_camera",
                lines=[self._line(pts, (0.0, 0.0, 0.0), thickness=0.12 * r, loop=True)]))
        deletion = m.SceneEntityDeletion(timestamp=stamp,
                                         type=m.SceneEntityDeletionType.All)
        self.scene.log(m.SceneUpdate(deletions=[deletion], entities=entities), log_time=ns)
        self.tf.log(m.FrameTransforms(transforms=transforms), log_time=ns)
        self.evaluation.log(evaluation_message(sample, self.threshold), log_time=ns)

    def log_plan(self, plan: PlanStep) -> None:
        """Log one planning step on ``/frontview/plan``."""
        self.plan.log(plan_message(plan), log_time=self._ns(plan.t))


def style_for(trace_or_spec: Any, *, radius: float | None = None) -> SceneStyle:
    """The :class:`SceneStyle` of a run: its field of view (120 degrees if none) and d_opt."""
    from .frames import robot_radius, run_spec

    if hasattr(trace_or_spec, "meta"):
        spec = run_spec(trace_or_spec)
        radius = robot_radius(trace_or_spec) if radius is None else radius
    else:
        spec = trace_or_spec
        radius = 0.1 * spec.d_opt if radius is None else radius
    fov = spec.fov if spec.fov is not None else math.radians(120.0)
    reach = spec.max_range if spec.max_range is not None else 1.25 * spec.d_opt
    return SceneStyle(radius=float(radius), fov=float(fov), reach=float(reach))
