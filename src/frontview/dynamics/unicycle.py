"""Unicycle kinematics with speed, turn-rate and acceleration limits: pure and vectorised.

The body of robot m is the row ``state[m] = (x, y, heading, v, omega)``:
position in metres, heading in radians (world frame, counter-clockwise from
+x), forward speed ``v`` in m/s (negative when reversing) and turn rate
``omega`` in rad/s. One step of length ``dt``:

1. the commanded ``(v, omega)`` is clipped to ``|v| <= max_speed`` and
   ``|omega| <= max_turn_rate``;
2. the actual ``(v, omega)`` ramps towards the command at ``max_accel`` and
   ``max_turn_accel`` (the motors cannot jump), then holds, so it changes by
   at most ``max_accel * dt`` in a step;
3. the pose moves along the circular arc of the step's mean ``(v, omega)``
   (exact means of that ramp-and-hold profile): with ``dtheta = omega dt`` the
   chord is
   ``v dt sinc(dtheta / 2)`` in the direction ``heading + dtheta / 2``, which is
   exact for constant velocities and has no special case at ``omega = 0``.

The defaults are at the scale of the paper's 7 x 7 x 7 cm Millibots: a top
speed of 0.25 m/s (about 3.5 body lengths per second), a turn rate of 4 rad/s,
0.5 m/s^2 and 10 rad/s^2 of acceleration, and an unlimited camera pan rate
(the paper's holonomic pointing).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar, NamedTuple

import numpy as np

from .._validate import FloatArray, as_matrix
from ..errors import ParameterError, ParameterTypeError

__all__ = [
    "HEADING",
    "SPEED",
    "STATE_WIDTH",
    "SUBSET_MIN",
    "TURN_RATE",
    "UnicycleLimits",
    "UnicycleStep",
    "X",
    "Y",
    "initial_state",
    "modulo",
    "unicycle_step",
    "wrap_angle",
]

X, Y, HEADING, SPEED, TURN_RATE = range(5)
STATE_WIDTH = 5
"""Columns of a body state: ``x, y, heading, v, omega``."""

_TWO_PI = 2.0 * math.pi

SUBSET_MIN = 256
"""From this many robots on, the inner-loop functions (:func:`unicycle_step`, the
controllers, :func:`~frontview.controllers.pan_step`) work on the busy robots only
when at most three quarters are busy; below it one pass over all is cheaper (a
numpy call costs about a microsecond whatever its size). Both give the same numbers."""


def wrap_angle(angle: Any) -> Any:
    """Wrap angles to ``[-pi, pi)``.

    Examples
    --------
    >>> round(wrap_angle(3 * np.pi / 2), 6)
    -1.570796
    >>> wrap_angle(np.array([np.pi, -np.pi])).round(6)
    array([-3.141593, -3.141593])
    """
    out = modulo(np.asarray(angle, dtype=np.float64) + math.pi, _TWO_PI) - math.pi
    return float(out) if np.ndim(out) == 0 else out


_SMALL = 128  # arrays below this size take np.remainder in modulo


def modulo(x: Any, period: float) -> Any:
    """``np.remainder(x, period)`` for ``period > 0``, bit for bit, at half its cost.

    ``np.remainder`` is ``fmod`` plus a sign fix-up in a slow generic loop; doing
    the fix-up as one masked addition gives the same numbers (numpy's own formula;
    only a zero result may keep the sign of ``x``), which matters in the
    simulator's inner loop.

    Examples
    --------
    >>> modulo(np.array([-1.0, 7.0]), 3.0)
    array([2., 1.])
    """
    if np.size(x) < _SMALL:  # small arrays: the call overheads decide, and one call is fewer
        return np.remainder(x, period)
    out = np.fmod(x, period)
    np.add(out, period, out=out, where=out < 0)
    return out


def _check_limit(owner: str, name: str, value: Any, *, allow_inf: bool) -> None:
    try:
        arr = None if isinstance(value, (bool, str)) else np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.ndim > 1:
        raise ParameterTypeError(f"{owner}.{name} must be a number, got {value!r}")
    bad = np.isnan(arr) | (arr <= 0) | (np.isinf(arr) if not allow_inf else False)
    if np.any(bad):
        shown = value if arr.ndim == 0 else float(arr[np.argmax(bad)])
        bound = "> 0" if allow_inf else "> 0 and finite"
        raise ParameterError(f"{owner}.{name} must be {bound}, got {shown!r}")


@dataclass(frozen=True, kw_only=True)
class UnicycleLimits:
    """Actuation limits of a unicycle robot and its pan camera.

    Every field is a float for one robot, or an ``(M,)`` array for a team
    (see :meth:`stack`); the step functions broadcast either.

    Parameters
    ----------
    max_speed : float
        Largest forward or reverse speed, m/s; default 0.25.
    max_turn_rate : float
        Largest body turn rate, rad/s; default 4.0.
    max_accel : float
        Largest change of speed, m/s^2; default 0.5; ``inf`` for none.
    max_turn_accel : float
        Largest change of turn rate, rad/s^2; default 10.0; ``inf`` for none.

    The pan camera's rate limit is the camera's own
    (:class:`frontview.bodies.PanCamera`).

    Examples
    --------
    >>> UnicycleLimits(max_speed=0.3).max_speed
    0.3
    >>> UnicycleLimits(max_speed=-1.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: UnicycleLimits.max_speed must be > 0 and finite, got -1.0
    """

    #: fields given in degrees (``<name>_deg``) in scenario files
    ANGLES: ClassVar[tuple[str, ...]] = ("max_turn_rate", "max_turn_accel")

    max_speed: float | FloatArray = 0.25
    max_turn_rate: float | FloatArray = 4.0
    max_accel: float | FloatArray = 0.5
    max_turn_accel: float | FloatArray = 10.0

    def __post_init__(self) -> None:
        _check_limit("UnicycleLimits", "max_speed", self.max_speed, allow_inf=False)
        _check_limit("UnicycleLimits", "max_turn_rate", self.max_turn_rate, allow_inf=False)
        for name in ("max_accel", "max_turn_accel"):
            _check_limit("UnicycleLimits", name, getattr(self, name), allow_inf=True)

    def take(self, rows: np.ndarray) -> UnicycleLimits:
        """The limits of robots ``rows`` (scalar fields stay scalars).

        The values were validated when this object was made, so they are not
        checked again: this is for the inner loop of the simulator.

        Examples
        --------
        >>> team = UnicycleLimits.stack([UnicycleLimits(), UnicycleLimits(max_speed=0.1)])
        >>> team.take(np.array([1])).max_speed
        array([0.1])
        """
        values = [getattr(self, name) for name in _LIMIT_FIELDS]
        if not any(getattr(v, "ndim", 0) for v in values):
            return self  # one set of limits for the whole team
        out = object.__new__(UnicycleLimits)
        for name, value in zip(_LIMIT_FIELDS, values, strict=True):
            object.__setattr__(out, name, value[rows] if getattr(value, "ndim", 0) else value)
        return out

    @classmethod
    def stack(cls, items: Sequence[UnicycleLimits]) -> UnicycleLimits:
        """One limits object whose fields are ``(M,)`` arrays, robot m from ``items[m]``.

        Examples
        --------
        >>> team = UnicycleLimits.stack([UnicycleLimits(), UnicycleLimits(max_speed=0.1)])
        >>> team.max_speed
        array([0.25, 0.1 ])
        """
        if len(items) == 0:
            raise ParameterError("UnicycleLimits.stack needs at least one robot's limits")
        return cls(**{
            f.name: np.array([np.asarray(getattr(i, f.name), dtype=np.float64) for i in items])
            for f in fields(cls)
        })


class UnicycleStep(NamedTuple):
    """Result of :func:`unicycle_step`.

    Attributes
    ----------
    state : ndarray, shape (M, 5)
        The new body states.
    distance : ndarray, shape (M,)
        Path length covered in the step, metres (``|mean v| dt``).
    turned : ndarray, shape (M,)
        Absolute heading change in the step, radians (``|mean omega| dt``).
    """

    state: FloatArray
    distance: FloatArray
    turned: FloatArray


_LIMIT_FIELDS = tuple(f.name for f in fields(UnicycleLimits))


def initial_state(poses: Any) -> FloatArray:
    """Body states at rest for poses ``(M, 3)`` (x, y, heading).

    Examples
    --------
    >>> initial_state([[0.0, 1.0, 0.5]])
    array([[0. , 1. , 0.5, 0. , 0. ]])
    """
    arr = as_matrix(poses, "poses", 3)
    out = np.zeros((arr.shape[0], STATE_WIDTH))
    out[:, :2] = arr[:, :2]
    out[:, HEADING] = wrap_angle(arr[:, 2])
    return out


def unicycle_step(
    state: FloatArray,
    command: FloatArray,
    limits: UnicycleLimits,
    dt: float,
    *,
    halt: np.ndarray | None = None,
) -> UnicycleStep:
    """Advance unicycle bodies by one step ``dt`` under a velocity command.

    Parameters
    ----------
    state : ndarray, shape (M, 5)
        ``x, y, heading, v, omega`` per robot.
    command : ndarray, shape (M, 2)
        Desired ``(v, omega)``; clipped to the limits.
    limits : UnicycleLimits
        Scalars or ``(M,)`` arrays.
    dt : float
        Step length, s.
    halt : ndarray of bool, shape (M,), optional
        Robots that stop at once (an empty battery cuts the motors): their
        velocities become 0 and they do not move.

    Returns
    -------
    UnicycleStep
        New states, and the distance and turn of the step (for the battery).

    Notes
    -----
    Inputs are trusted (this is the simulator's inner loop); validate with
    :func:`frontview._validate.as_matrix` at the edge. Robots at rest with a zero
    command (most released robots) are left exactly as they are and cost nothing.

    Examples
    --------
    A robot at rest facing +x, told to drive at 0.2 m/s, reaches it after
    0.4 s at 0.5 m/s^2; in the first 0.1 s it ramps the whole step, so its mean
    speed is 0.025 m/s:

    >>> s = initial_state([[0.0, 0.0, 0.0]])
    >>> step = unicycle_step(s, np.array([[0.2, 0.0]]), UnicycleLimits(), 0.1)
    >>> step.state.round(6)
    array([[0.0025, 0.    , 0.    , 0.05  , 0.    ]])
    """
    m = state.shape[0]
    fast = _compiled() if m >= COMPILED_MIN else None
    if fast is not None:  # the same numbers, bit for bit, in one call
        s, d, t = fast(
            np.ascontiguousarray(state, dtype=np.float64),
            np.ascontiguousarray(command, dtype=np.float64), _per_robot(limits, m), float(dt),
            _NO_HALT if halt is None else np.asarray(halt, dtype=np.bool_), halt is not None)
        return UnicycleStep(s, d, t)
    if m >= SUBSET_MIN:
        moving = (state[:, SPEED] != 0.0) | (state[:, TURN_RATE] != 0.0)
        moving |= (command[:, 0] != 0.0) | (command[:, 1] != 0.0)
        if halt is not None:
            moving &= ~halt
        rows = np.flatnonzero(moving)
        if 4 * rows.size <= 3 * m:
            # the others stay put exactly; halted ones lose their speed (motors cut)
            out = state.copy()
            if halt is not None:
                out[halt, SPEED] = 0.0
                out[halt, TURN_RATE] = 0.0
            distance, turned = np.zeros(m), np.zeros(m)
            if rows.size:
                sub = _step(state[rows], command[rows], limits.take(rows), dt, None)
                out[rows], distance[rows], turned[rows] = sub.state, sub.distance, sub.turned
            return UnicycleStep(out, distance, turned)
    return _step(state, command, limits, dt, halt)


COMPILED_MIN = 32
"""Robots from which :func:`unicycle_step` calls its compiled twin (when the kernels are
on). A few robots gain little from it, and a process stepping one body (a team's robot
node) then never waits for numba to compile it."""

_NO_HALT = np.zeros(0, dtype=np.bool_)
_PER_ROBOT: dict[int, tuple[UnicycleLimits, FloatArray]] = {}


def _per_robot(limits: UnicycleLimits, m: int) -> FloatArray:
    """The step's four limits per robot, ``(4, m)`` (kept for the last few teams)."""
    entry = _PER_ROBOT.get(id(limits))
    if entry is None or entry[0] is not limits or entry[1].shape[1] != m:
        if len(_PER_ROBOT) >= 8:
            _PER_ROBOT.clear()
        table = np.empty((4, m))
        for row, value in enumerate((limits.max_speed, limits.max_turn_rate, limits.max_accel,
                                     limits.max_turn_accel)):
            table[row] = value
        entry = _PER_ROBOT[id(limits)] = (limits, table)
    return entry[1]


def _compiled() -> Any:
    """The kernel of :mod:`._numba_unicycle`, or None (numba missing or turned off: numpy)."""
    from ..world import _kernels

    kernels = _kernels.load()
    return None if kernels is None else kernels.unicycle_steps


def _step(
    state: FloatArray, command: FloatArray, limits: UnicycleLimits, dt: float,
    halt: np.ndarray | None,
) -> UnicycleStep:
    """:func:`unicycle_step` on every row given."""
    v0 = state[:, SPEED]
    w0 = state[:, TURN_RATE]
    vmax, wmax = limits.max_speed, limits.max_turn_rate
    v_cmd = np.clip(command[:, 0], -vmax, vmax)
    w_cmd = np.clip(command[:, 1], -wmax, wmax)
    dv = limits.max_accel * dt
    dw = limits.max_turn_accel * dt
    v1 = v0 + np.clip(v_cmd - v0, -dv, dv)
    w1 = w0 + np.clip(w_cmd - w0, -dw, dw)
    # the speed ramps at the limit for tau = |change| / accel <= dt, then holds: the
    # exact mean over the step is v1 - (v1 - v0) tau / (2 dt) (tau = 0 without a limit)
    inv_2dt = 0.5 / dt
    v_mean = v1 - (v1 - v0) * (np.abs(v1 - v0) / limits.max_accel) * inv_2dt
    w_mean = w1 - (w1 - w0) * (np.abs(w1 - w0) / limits.max_turn_accel) * inv_2dt
    if halt is not None:
        v1 = np.where(halt, 0.0, v1)
        w1 = np.where(halt, 0.0, w1)
        v_mean = np.where(halt, 0.0, v_mean)
        w_mean = np.where(halt, 0.0, w_mean)
    dtheta = w_mean * dt
    # np.sinc(x) = sin(pi x) / (pi x): the chord of an arc of angle dtheta
    chord = v_mean * dt * np.sinc(dtheta / _TWO_PI)
    heading = state[:, HEADING]
    mid = heading + 0.5 * dtheta
    out = np.empty_like(state)
    out[:, X] = state[:, X] + chord * np.cos(mid)
    out[:, Y] = state[:, Y] + chord * np.sin(mid)
    # a heading that does not turn is kept as it is (re-wrapping it could move it by an ulp)
    turned = modulo(heading + dtheta + math.pi, _TWO_PI) - math.pi
    out[:, HEADING] = np.where(dtheta == 0.0, heading, turned)
    out[:, SPEED] = v1
    out[:, TURN_RATE] = w1
    return UnicycleStep(out, np.abs(v_mean) * dt, np.abs(dtheta))
