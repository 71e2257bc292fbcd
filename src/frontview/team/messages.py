"""The team's message schema, version 1: frozen dataclasses to and from JSON bytes.

Every message carries a header: the schema version ``"v": 1``, its ``kind``,
the ``sender`` node (``robot/3``, ``leader``, ``world``), a sequence number
``seq`` (counted per sender, kind and addressee: a key, or the asker of a reply)
and the simulated step and time it belongs to
(``step``, ``t`` in seconds; ``t = step * dt``). Arrays travel as nested lists
with NaN as ``null``; floats keep every bit (JSON numbers are written with
Python's shortest round-trip repr), which is what lets a lock-step run over
the network reproduce the in-process one. Poses are ``(x, y, heading)`` in
metres and radians in the world frame, covariances ``3 x 3`` in the same units.

A reader refuses a message of another schema version, or of an unknown kind,
with a :class:`~frontview.errors.ParameterError` (a node logs and skips it).

Kinds
-----
``truth`` (:class:`RobotTruth`)
    A simulated robot's true body state, for the world simulator only (on
    hardware there is no such message: the world is the world).
``sense`` (:class:`Sense`)
    What a robot's own sensors give it this step: a localization fix
    (:class:`Pose`), target :class:`Detections` and, in a region, the
    :class:`Ranges` to its neighbours.
``pose``, ``battery``, ``heartbeat``
    A robot's believed pose with covariance, its battery, its liveness.
``targets`` (:class:`TargetEstimates`)
    The target estimates of step 1 of the paper's loop (the tracking team R_T).
``plan`` (:class:`PlanMessage`)
    A leader's plan: one :class:`Goal` per robot, the observer of each target,
    the estimates it planned with and the policy's plan itself.
``plan_request`` (:class:`PlanRequest`)
    A robot that missed a plan asks the leaders for the latest (a query).
``clock`` (:class:`Clock`)
    The world's time: start, every step, end.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from ..errors import ParameterError

__all__ = [
    "KINDS",
    "SCHEMA_VERSION",
    "Battery",
    "Clock",
    "Detections",
    "Goal",
    "Heartbeat",
    "Message",
    "PlanMessage",
    "PlanRequest",
    "Pose",
    "Ranges",
    "RobotTruth",
    "Sense",
    "TargetEstimates",
    "decode",
    "encode",
]

SCHEMA_VERSION = 1

#: kind -> message class
KINDS: dict[str, type[Message]] = {}


def _plain(value: Any) -> Any:
    """JSON-ready: arrays to lists, NaN to None, nested messages to dicts."""
    if isinstance(value, Message | Goal):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        if value.dtype == bool:
            return value.tolist()
        return _plain(value.tolist())
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, float | np.floating):
        return None if math.isnan(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def _floats(value: Any, shape: tuple[int, ...], name: str) -> np.ndarray:
    """A float array from nested lists (None: NaN); ``-1`` in ``shape`` is free."""
    try:
        arr = np.array(value if value is not None else [], dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"message field {name} must be numbers, got {value!r}") from exc
    if arr.size == 0 and any(s == -1 for s in shape):
        arr = arr.reshape([0 if s == -1 else s for s in shape])
    if arr.ndim != len(shape) or any(s not in (-1, a) for s, a in zip(shape, arr.shape,
                                                                       strict=True)):
        raise ParameterError(f"message field {name} must have shape {shape}, got {arr.shape}")
    return arr


def _register(cls: type[Message]) -> type[Message]:
    KINDS[cls.KIND] = cls
    return cls


@dataclass(frozen=True, kw_only=True)
class Message:
    """The header every message has (see the module docstring)."""

    KIND: ClassVar[str] = ""
    #: array fields: name -> shape (-1: any length)
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {}

    sender: str = ""
    seq: int = 0
    step: int = 0
    t: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """The message as a JSON-ready dict, with ``v`` and ``kind``."""
        out: dict[str, Any] = {"v": SCHEMA_VERSION, "kind": self.KIND}
        for f in fields(self):
            out[f.name] = _plain(getattr(self, f.name))
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Message:
        """The message of :meth:`to_dict` output (checks ``v`` and the array shapes)."""
        if data.get("v") != SCHEMA_VERSION:
            raise ParameterError(
                f"message schema version must be {SCHEMA_VERSION}, got {data.get('v')!r}")
        names = {f.name for f in fields(cls)}
        kwargs = {k: v for k, v in data.items() if k in names}
        for name, shape in cls.ARRAYS.items():
            if name in kwargs:
                kwargs[name] = _floats(kwargs[name], shape, f"{cls.KIND}.{name}")
        return cls(**cls._nested(kwargs))

    @classmethod
    def _nested(cls, kwargs: dict[str, Any]) -> dict[str, Any]:
        return kwargs


@_register
@dataclass(frozen=True, kw_only=True)
class Heartbeat(Message):
    """A node is alive: its ``role`` (``robot``, ``leader``, ``standby``, ``world``), for
    leaders its ``term`` (a takeover raises it) and, before the start, whether it has
    heard every node it must talk to (``ready``)."""

    KIND: ClassVar[str] = "heartbeat"
    role: str = "robot"
    term: int = 0
    ready: bool = True


@_register
@dataclass(frozen=True, kw_only=True)
class Pose(Message):
    """Robot ``robot``'s believed pose ``(x, y, heading)`` and its ``3 x 3`` covariance
    (zeros: exact, as under the paper's assumption that robots know their poses)."""

    KIND: ClassVar[str] = "pose"
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {"pose": (3,), "covariance": (3, 3)}
    robot: int = 0
    pose: np.ndarray = field(default_factory=lambda: np.zeros(3))
    covariance: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))


@_register
@dataclass(frozen=True, kw_only=True)
class Battery(Message):
    """Robot ``robot``'s battery: ``energy`` used (J), ``level`` left in [0, 1], and
    whether it can still work (``alive``)."""

    KIND: ClassVar[str] = "battery"
    robot: int = 0
    energy: float = 0.0
    level: float = 1.0
    alive: bool = True


@_register
@dataclass(frozen=True, kw_only=True)
class Detections(Message):
    """Targets robot ``robot``'s camera detects: their ``ids`` and poses ``(n, 3)``
    ``(x, y, phi)`` in the world frame, with one standard deviation of position
    ``sigma`` (m, 0 for a perfect sensor)."""

    KIND: ClassVar[str] = "detections"
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {"poses": (-1, 3)}
    robot: int = 0
    ids: tuple[int, ...] = ()
    poses: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    sigma: float = 0.0

    @classmethod
    def _nested(cls, kwargs: dict[str, Any]) -> dict[str, Any]:
        kwargs["ids"] = tuple(int(i) for i in kwargs.get("ids", ()))
        return kwargs


@_register
@dataclass(frozen=True, kw_only=True)
class Ranges(Message):
    """Range and bearing (world frame) from robot ``robot`` to its neighbours ``ids``,
    with each neighbour's velocity ``(vx, vy)`` from successive ranges, m and m/s."""

    KIND: ClassVar[str] = "ranges"
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {
        "ranges": (-1,), "bearings": (-1,), "velocities": (-1, 2)}
    robot: int = 0
    ids: tuple[int, ...] = ()
    ranges: np.ndarray = field(default_factory=lambda: np.zeros(0))
    bearings: np.ndarray = field(default_factory=lambda: np.zeros(0))
    velocities: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    @classmethod
    def _nested(cls, kwargs: dict[str, Any]) -> dict[str, Any]:
        kwargs["ids"] = tuple(int(i) for i in kwargs.get("ids", ()))
        return kwargs


@_register
@dataclass(frozen=True, kw_only=True)
class Sense(Message):
    """One step of robot ``robot``'s sensors: a localization ``fix`` (None: the robot's
    own odometry is exact), its ``detections`` and, in a region, its ``ranges``."""

    KIND: ClassVar[str] = "sense"
    robot: int = 0
    fix: Pose | None = None
    detections: Detections = field(default_factory=Detections)
    ranges: Ranges | None = None

    @classmethod
    def _nested(cls, kwargs: dict[str, Any]) -> dict[str, Any]:
        for name, kind in (("fix", Pose), ("detections", Detections), ("ranges", Ranges)):
            value = kwargs.get(name)
            if isinstance(value, dict):
                kwargs[name] = kind.from_dict(value)
        return kwargs


@_register
@dataclass(frozen=True, kw_only=True)
class RobotTruth(Message):
    """A simulated robot's true body ``state`` ``(x, y, heading, v, omega)``, pan angle,
    energy used, distance driven and battery state, at the start of ``step``."""

    KIND: ClassVar[str] = "truth"
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {"state": (5,)}
    robot: int = 0
    state: np.ndarray = field(default_factory=lambda: np.zeros(5))
    pan: float = 0.0
    energy: float = 0.0
    distance: float = 0.0
    alive: bool = True


@_register
@dataclass(frozen=True, kw_only=True)
class TargetEstimates(Message):
    """Every target's estimated pose ``(K, 3)`` (NaN rows: not in S) at a planning step."""

    KIND: ClassVar[str] = "targets"
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {"estimates": (-1, 3)}
    estimates: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def present(self) -> np.ndarray:
        """Which targets are in S (finite rows)."""
        return ~np.isnan(self.estimates[:, 0])


@dataclass(frozen=True, kw_only=True)
class Goal:
    """One robot's orders in a plan.

    Attributes
    ----------
    robot : int
    point : ndarray, shape (2,)
        Where to go; NaN: released (no goal).
    velocity : ndarray, shape (2,)
        How fast the goal moves (``goal_motion: extrapolate``), m/s.
    hold : ndarray, shape (2,)
        Where a released robot waits in a region (NaN: where it stands).
    targets : tuple of int
        The targets it observes.
    """

    robot: int
    point: np.ndarray
    velocity: np.ndarray
    hold: np.ndarray
    targets: tuple[int, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Goal:
        """The goal of :meth:`to_dict` output."""
        return cls(robot=int(data["robot"]), point=_floats(data["point"], (2,), "goal.point"),
                   velocity=_floats(data["velocity"], (2,), "goal.velocity"),
                   hold=_floats(data["hold"], (2,), "goal.hold"),
                   targets=tuple(int(i) for i in data.get("targets", ())))


@_register
@dataclass(frozen=True, kw_only=True)
class PlanMessage(Message):
    """A leader's plan for the period starting at ``step``.

    Attributes
    ----------
    term : int
        The leader's term; robots follow the highest term they have heard.
    goals : tuple of Goal
        One per robot.
    observer : ndarray, shape (K,)
        The robot observing each target (-1: none), as floats (NaN-free).
    estimates : ndarray, shape (K, 3)
        The target estimates the plan was made with (NaN: absent).
    plan : dict or None
        The policy's plan (:meth:`frontview.scheduling.Plan.to_dict`), the
        ``previous`` plan of whoever plans next.
    """

    KIND: ClassVar[str] = "plan"
    ARRAYS: ClassVar[dict[str, tuple[int, ...]]] = {"observer": (-1,), "estimates": (-1, 3)}
    term: int = 0
    goals: tuple[Goal, ...] = ()
    observer: np.ndarray = field(default_factory=lambda: np.zeros(0))
    estimates: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    plan: dict[str, Any] | None = None

    @classmethod
    def _nested(cls, kwargs: dict[str, Any]) -> dict[str, Any]:
        kwargs["goals"] = tuple(Goal.from_dict(g) for g in kwargs.get("goals", ()))
        return kwargs

    def goal_array(self) -> np.ndarray:
        """Every robot's goal point, ``(M, 2)``."""
        return np.array([g.point for g in self.goals]).reshape(-1, 2)


@_register
@dataclass(frozen=True, kw_only=True)
class PlanRequest(Message):
    """Robot ``robot`` missed the plan of ``step`` and asks for the latest one."""

    KIND: ClassVar[str] = "plan_request"
    robot: int = 0


@_register
@dataclass(frozen=True, kw_only=True)
class Clock(Message):
    """The world's time: ``phase`` ``start`` (with the wall-clock epoch ``epoch`` of step
    0 in real time), ``step`` or ``end``, the run's length ``n_steps``, and every how
    many steps the world needs the robots' true states (``truth_every``)."""

    KIND: ClassVar[str] = "clock"
    phase: str = "step"
    epoch: float = 0.0
    n_steps: int = 0
    truth_every: int = 1


def encode(message: Message) -> bytes:
    """The JSON bytes of ``message``.

    Examples
    --------
    >>> raw = encode(Battery(sender="robot/0", step=25, t=0.5, robot=0, energy=1.5))
    >>> raw[:40]
    b'{"v":1,"kind":"battery","sender":"robot/'
    >>> decode(raw).energy
    1.5
    """
    return json.dumps(message.to_dict(), separators=(",", ":"), allow_nan=False).encode()


def decode(raw: bytes | str) -> Message:
    """The message of :func:`encode`'s bytes.

    Raises
    ------
    ParameterError
        Not JSON, another schema version, an unknown kind or a malformed field.

    Examples
    --------
    >>> decode(b'{"v": 2, "kind": "pose"}')
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: message schema version must be 1, got 2
    """
    try:
        data = json.loads(raw)
    except (ValueError, UnicodeDecodeError) as exc:
        raise ParameterError(f"message is not JSON: {exc}") from None
    if not isinstance(data, dict):
        raise ParameterError(f"message must be a JSON object, got {type(data).__name__}")
    if data.get("v") != SCHEMA_VERSION:
        raise ParameterError(
            f"message schema version must be {SCHEMA_VERSION}, got {data.get('v')!r}")
    kind = KINDS.get(str(data.get("kind")))
    if kind is None:
        raise ParameterError(f"unknown message kind {data.get('kind')!r}; known: "
                             f"{', '.join(sorted(KINDS))}")
    try:
        return kind.from_dict(data)
    except (TypeError, KeyError) as exc:
        raise ParameterError(f"malformed {data.get('kind')} message: {exc}") from None
