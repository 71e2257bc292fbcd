"""Targets that come and go: visitors enter S through an entrance, walk around obstacles, leave.

The paper's S has "entrances and exits" (Section II) and its targets navigate
within it; in a world the number of targets K therefore changes over time. A
:class:`Visitor` enters through a named entrance at a given time, walks at
constant speed along the shortest obstacle-free path (a
:class:`~frontview.world.Roadmap` of the region shrunk by the visitor's body
radius) to an optional stop, waits there, walks on to a named exit and
leaves. An :class:`ArrivalProcess` draws visitors from a seeded Poisson
process with weighted entrances and exits, so that some paths are busier than
others (what :mod:`frontview.world.occupancy` learns).

:func:`visitor_paths` samples whole trajectories before the simulation loop,
like the motion models of :mod:`frontview.targets`: an ``(T, V, 3)`` array of
poses ``(x, y, phi)``, NaN while a visitor is absent. A visitor is present on
the half-open interval ``[enter_at, leave_at)``: it appears at its entrance
point at ``enter_at`` and is gone once it reaches its exit point. It faces the
direction it walks (and, while waiting, the direction it arrived from).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray, non_negative, positive
from ..errors import ParameterError, ParameterTypeError
from ..rng import Seed, make_rng
from ..world.region import Region
from ..world.roadmap import Roadmap

__all__ = ["ArrivalProcess", "Traffic", "Visitor", "VisitorPaths", "visitor_paths"]

_TWO_PI = 2.0 * math.pi


def _point(owner: str, name: str, value: Any) -> tuple[float, float]:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = np.zeros(0)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)) or isinstance(value, str):
        raise ParameterError(f"{owner}.{name} must be a finite point (x, y), got {value!r}")
    return (float(arr[0]), float(arr[1]))


def _name(owner: str, field: str, value: Any) -> None:
    if not isinstance(value, str) or not value:
        raise ParameterError(f"{owner}.{field} must be a doorway name, got {value!r}")


@dataclass(frozen=True, kw_only=True)
class Visitor:
    """One target that enters S, optionally waits at a stop, and leaves.

    Parameters
    ----------
    entrance, exit : str
        Names of an entrance and an exit of the region.
    enter_at : float
        Time it appears, s (>= 0).
    speed : float
        Walking speed, m/s (> 0).
    stop : (float, float) or None
        A point it walks to before heading for the exit (a desk, a shop).
    dwell : float
        Seconds it waits at ``stop`` (>= 0; needs a stop when > 0).
    door_at : float or None
        Where across the entrance doorway it appears, as a fraction in [0, 1]
        from the doorway's first end point; None draws it (and the exit point)
        uniformly from the visitor's random stream.

    Examples
    --------
    >>> Visitor(entrance="west", exit="east", enter_at=2.0, speed=0.3)  # doctest: +ELLIPSIS
    Visitor(entrance='west', exit='east', enter_at=2.0, speed=0.3, stop=None, ...)
    >>> Visitor(entrance="west", exit="east", enter_at=-1.0, speed=0.3)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: Visitor.enter_at must be >= 0, got -1.0
    """

    entrance: str
    exit: str
    enter_at: float
    speed: float
    stop: tuple[float, float] | None = None
    dwell: float = 0.0
    door_at: float | None = None

    def __post_init__(self) -> None:
        _name("Visitor", "entrance", self.entrance)
        _name("Visitor", "exit", self.exit)
        non_negative("Visitor", "enter_at", self.enter_at)
        positive("Visitor", "speed", self.speed)
        non_negative("Visitor", "dwell", self.dwell)
        if self.stop is not None:
            object.__setattr__(self, "stop", _point("Visitor", "stop", self.stop))
        elif self.dwell > 0:
            raise ParameterError(f"Visitor.dwell needs a stop to wait at, got dwell={self.dwell!r}")
        if self.door_at is not None:
            non_negative("Visitor", "door_at", self.door_at)
            if self.door_at > 1:
                raise ParameterError(f"Visitor.door_at must be in [0, 1], got {self.door_at!r}")

    def check(self, world: Region, *, where: str = "Visitor") -> None:
        """Raise ``ValueError`` naming ``where`` unless the doorways exist in ``world``."""
        for kind, name in (("entrance", self.entrance), ("exit", self.exit)):
            try:
                world.portal(name, kind=kind)
            except KeyError as exc:
                raise ParameterError(f"{where}.{kind}: {exc.args[0]}") from None
        if self.stop is not None and not world.is_free(self.stop):
            raise ParameterError(f"{where}.stop {list(self.stop)} is not in the free space of S")


def _weights(owner: str, field: str, value: Any) -> tuple[tuple[str, float], ...] | None:
    """Doorway names with weights: None (all, equally), a list of names, name -> weight, or
    the ``(name, weight)`` pairs this returns (so that ``dataclasses.replace`` works)."""
    if value is None:
        return None
    if isinstance(value, Mapping):
        items = tuple((k, v) for k, v in value.items())
    elif isinstance(value, Sequence) and not isinstance(value, str):
        items = tuple(
            tuple(k) if isinstance(k, tuple) and len(k) == 2 else (k, 1.0) for k in value
        )
    else:
        raise ParameterError(
            f"{owner}.{field} must be a list of names or a mapping name -> weight, got {value!r}"
        )
    if not items:
        raise ParameterError(f"{owner}.{field} must name at least one doorway, got {value!r}")
    out = []
    for name, w in items:
        _name(owner, field, name)
        if not isinstance(w, int | float) or isinstance(w, bool) or not (
            math.isfinite(w) and w > 0
        ):
            raise ParameterError(f"{owner}.{field}[{name!r}] must be a weight > 0, got {w!r}")
        out.append((name, float(w)))
    return tuple(out)


@dataclass(frozen=True, kw_only=True)
class ArrivalProcess:
    """Visitors arriving as a Poisson process, through weighted entrances to weighted exits.

    Parameters
    ----------
    rate : float
        Mean arrivals per second (> 0).
    start : float
        First possible arrival time, s (>= 0).
    stop : float or None
        No arrival at or after this time, s; None: until the end of the run.
    max_visitors : int
        At most this many arrivals (>= 1).
    entrances, exits : list of str, mapping of str to float, or None
        The doorways used, each with a weight (a list weighs them equally;
        None uses every entrance or exit of the region equally). A visitor
        does not leave through the doorway it entered by unless that is the
        only exit.
    speed : float or (float, float)
        Walking speed, m/s, or a range it is drawn from uniformly.
    stops : sequence of (float, float)
        Points of interest; if given, each visitor walks to one of them
        (uniformly chosen) before its exit, and waits ``dwell`` seconds.
    dwell : float
        Seconds at the stop.

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    ...               entrances={"west": [[0, 2], [0, 4]]}, exits={"east": [[10, 2], [10, 4]]})
    >>> arrivals = ArrivalProcess(rate=0.5, speed=(0.2, 0.4), stop=20.0)
    >>> visitors = arrivals.sample(room, 30.0, seed=1)
    >>> len(visitors), visitors[0].entrance, visitors[0].exit
    (7, 'west', 'east')
    >>> all(0 <= v.enter_at < 20 for v in visitors)
    True
    """

    rate: float
    start: float = 0.0
    stop: float | None = None
    max_visitors: int = 100
    entrances: Any = None
    exits: Any = None
    speed: float | tuple[float, float] = 0.3
    stops: tuple[tuple[float, float], ...] = ()
    dwell: float = 0.0

    def __post_init__(self) -> None:
        positive("ArrivalProcess", "rate", self.rate)
        non_negative("ArrivalProcess", "start", self.start)
        if self.stop is not None:
            positive("ArrivalProcess", "stop", self.stop)
            if self.stop <= self.start:
                raise ParameterError(
                    f"ArrivalProcess.stop must be > start = {self.start!r}, got {self.stop!r}"
                )
        if not isinstance(self.max_visitors, int) or isinstance(self.max_visitors, bool) or (
            self.max_visitors < 1
        ):
            raise ParameterError(
                f"ArrivalProcess.max_visitors must be an int >= 1, got {self.max_visitors!r}"
            )
        object.__setattr__(self, "entrances", _weights("ArrivalProcess", "entrances",
                                                       self.entrances))
        object.__setattr__(self, "exits", _weights("ArrivalProcess", "exits", self.exits))
        speed = self.speed
        if isinstance(speed, Sequence) and not isinstance(speed, str):
            if len(speed) != 2:
                raise ParameterError(
                    f"ArrivalProcess.speed must be a number or a range (lo, hi), got {speed!r}"
                )
            positive("ArrivalProcess", "speed[0]", speed[0])
            positive("ArrivalProcess", "speed[1]", speed[1])
            if speed[1] < speed[0]:
                raise ParameterError(
                    f"ArrivalProcess.speed must have lo <= hi, got {list(speed)!r}"
                )
            object.__setattr__(self, "speed", (float(speed[0]), float(speed[1])))
        else:
            positive("ArrivalProcess", "speed", speed)
        stops = tuple(_point("ArrivalProcess", f"stops[{i}]", p) for i, p in enumerate(self.stops))
        object.__setattr__(self, "stops", stops)
        non_negative("ArrivalProcess", "dwell", self.dwell)
        if self.dwell > 0 and not stops:
            raise ParameterError(f"ArrivalProcess.dwell needs stops to wait at, got {self.dwell!r}")

    def check(self, world: Region, *, where: str = "ArrivalProcess") -> None:
        """Raise ``ValueError`` naming ``where`` unless every doorway and stop fits ``world``."""
        for kind, chosen in (("entrance", self.entrances), ("exit", self.exits)):
            names = [p.name for p in (world.entrances if kind == "entrance" else world.exits)]
            if chosen is None and not names:
                raise ParameterError(f"{where}: the world has no {kind}s")
            for name, _ in chosen or ():
                try:
                    world.portal(name, kind=kind)
                except KeyError as exc:
                    raise ParameterError(f"{where}.{kind}s: {exc.args[0]}") from None
        for i, p in enumerate(self.stops):
            if not world.is_free(p):
                raise ParameterError(f"{where}.stops[{i}] {list(p)} is not in the free space of S")

    def sample(self, world: Region, duration: float, *, seed: Seed = None) -> tuple[Visitor, ...]:
        """The visitors arriving before ``min(stop, duration)``, in order of arrival.

        Parameters
        ----------
        world : Region
        duration : float
            Length of the run, s.
        seed : int, Generator or None
        """
        self.check(world)
        rng = make_rng(seed)
        end = duration if self.stop is None else min(self.stop, duration)
        gaps = rng.exponential(1.0 / self.rate, self.max_visitors)
        times = self.start + np.cumsum(gaps)
        times = times[times < end]
        n = len(times)
        ent_names, ent_w = _choices(self.entrances, world.entrances)
        exit_names, exit_w = _choices(self.exits, world.exits)
        ent = rng.choice(len(ent_names), size=n, p=ent_w / ent_w.sum())
        u = rng.random(n)  # the exit is drawn by inverse CDF, without the entrance's name
        if isinstance(self.speed, tuple):
            speed = rng.uniform(self.speed[0], self.speed[1], n)
        else:
            speed = np.full(n, float(self.speed))
        stop_idx = rng.integers(0, len(self.stops), n) if self.stops else np.full(n, -1)
        out = []
        for i in range(n):  # builds n small frozen objects once per run
            w = exit_w.copy()
            same = exit_names.index(ent_names[ent[i]]) if ent_names[ent[i]] in exit_names else -1
            if same >= 0 and len(exit_names) > 1:
                w[same] = 0.0
            j = min(int(np.searchsorted(np.cumsum(w) / w.sum(), u[i], side="right")),
                    len(w) - 1)
            out.append(Visitor(
                entrance=ent_names[ent[i]], exit=exit_names[j], enter_at=float(times[i]),
                speed=float(speed[i]),
                stop=self.stops[stop_idx[i]] if stop_idx[i] >= 0 else None,
                dwell=self.dwell if stop_idx[i] >= 0 else 0.0,
            ))
        return tuple(out)


def _choices(chosen: Any, portals: Sequence[Any]) -> tuple[list[str], FloatArray]:
    if chosen is None:
        return [p.name for p in portals], np.ones(len(portals))
    return [name for name, _ in chosen], np.array([w for _, w in chosen])


@dataclass(frozen=True, repr=False)
class VisitorPaths:
    """Result of :func:`visitor_paths`.

    Attributes
    ----------
    poses : ndarray, shape (T, V, 3)
        ``x, y, phi`` of each visitor at each time, NaN while it is absent.
    enter_at, leave_at : ndarray, shape (V,)
        The interval ``[enter_at, leave_at)`` each visitor is present (``leave_at``
        may lie beyond the last time).
    waypoints : list of ndarray (n_v, 2)
        The walked polyline of each visitor, entrance point first.
    """

    poses: FloatArray
    enter_at: FloatArray
    leave_at: FloatArray
    waypoints: list[FloatArray]

    def __repr__(self) -> str:
        return f"VisitorPaths(samples={self.poses.shape[0]}, visitors={self.poses.shape[1]})"


def visitor_paths(
    world: Region,
    visitors: Sequence[Visitor],
    times: Any,
    *,
    rngs: Sequence[np.random.Generator] | None = None,
    clearance: float = 0.1,
) -> VisitorPaths:
    """Sample every visitor's pose at ``times`` (whole trajectories, before the loop).

    Parameters
    ----------
    world : Region
    visitors : sequence of Visitor
    times : array_like, shape (T,)
        Non-decreasing times, s.
    rngs : sequence of Generator, optional
        One stream per visitor, for the doorway points of visitors without
        ``door_at``; default streams seeded 0, 1, ...
    clearance : float
        Distance visitors keep from walls and obstacles (their body radius), m.

    Returns
    -------
    VisitorPaths

    Examples
    --------
    A 10 m room with a door on each side; a visitor enters the middle of the
    west door at t = 1 s and walks 9.6 m (0.2 m inside each door) at 1 m/s:

    >>> room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    ...               entrances={"west": [[0, 2], [0, 4]]}, exits={"east": [[10, 2], [10, 4]]})
    >>> v = Visitor(entrance="west", exit="east", enter_at=1.0, speed=1.0, door_at=0.5)
    >>> out = visitor_paths(room, [v], [0.0, 1.0, 2.0, 10.6, 11.0], clearance=0.2)
    >>> out.poses[:, 0].round(6).tolist()
    [[nan, nan, nan], [0.2, 3.0, 0.0], [1.2, 3.0, 0.0], [nan, nan, nan], [nan, nan, nan]]
    >>> float(out.leave_at[0])
    10.6
    """
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0):
        raise ParameterError("times must be a finite, non-decreasing (T,) array")
    positive("visitor_paths", "clearance", clearance)
    n = len(visitors)
    streams = list(rngs) if rngs is not None else [make_rng(i) for i in range(n)]
    if len(streams) != n:
        raise ParameterError(f"rngs must hold one Generator per visitor ({n}), got {len(streams)}")
    poses = np.full((len(t), n, 3), np.nan)
    enter = np.zeros(n)
    leave = np.zeros(n)
    lines: list[FloatArray] = []
    if n == 0:
        return VisitorPaths(poses, enter, leave, lines)
    for i, v in enumerate(visitors):
        v.check(world, where=f"visitors[{i}]")
    roadmap = Roadmap(world, clearance)
    # doorway points lie a hair further in than the clearance, so they test as free
    inset = clearance * (1.0 + 1e-6)
    starts, ends, legs_a, legs_b, owner = [], [], [], [], []
    for i, (v, rng) in enumerate(zip(visitors, streams, strict=True)):
        door = world.portal(v.entrance, kind="entrance")
        out = world.portal(v.exit, kind="exit")
        a = v.door_at if v.door_at is not None else float(rng.random())
        b = v.door_at if v.door_at is not None else float(rng.random())
        s = door.segment[0] + a * (door.segment[1] - door.segment[0])
        e = out.segment[0] + b * (out.segment[1] - out.segment[0])
        s = world.nearest_free(s + inset * world.inward_normal(door), clearance=clearance)
        e = world.nearest_free(e + inset * world.inward_normal(out), clearance=clearance)
        stops = [s] + ([np.asarray(v.stop)] if v.stop is not None else []) + [e]
        for p, q in itertools.pairwise(stops):
            legs_a.append(p)
            legs_b.append(q)
            owner.append(i)
        starts.append(s)
        ends.append(e)
    paths = roadmap.shortest_paths(np.array(legs_a), np.array(legs_b))
    for i, v in enumerate(visitors):
        legs = [p for p, o in zip(paths, owner, strict=True) if o == i]
        if not all(p.found for p in legs):
            raise ParameterError(
                f"visitors[{i}]: no path from entrance {v.entrance!r} to exit {v.exit!r}"
                + (f" through stop {list(v.stop)}" if v.stop is not None else "")
                + f" for a body of radius {clearance} m"
            )
        pts, knots = _timeline(legs, v)
        lines.append(pts)
        enter[i] = v.enter_at
        leave[i] = v.enter_at + knots[-1]
        poses[:, i] = _walk(pts, knots, t - v.enter_at)
    return VisitorPaths(poses, enter, leave, lines)


def _timeline(legs: Sequence[Any], v: Visitor) -> tuple[FloatArray, FloatArray]:
    """Polyline vertices and the times (from entry) the visitor is at each of them."""
    pieces = [legs[0].waypoints]
    for leg in legs[1:]:
        pieces.append(leg.waypoints)  # the stop appears twice: arrival and departure
    pts = np.concatenate(pieces)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    dur = seg / v.speed
    if len(legs) > 1:
        # the zero-length joint between the two legs is the wait at the stop
        joint = len(legs[0].waypoints) - 1
        dur[joint] = v.dwell
    knots = np.concatenate([[0.0], np.cumsum(dur)])
    return pts, knots


def _walk(pts: FloatArray, knots: FloatArray, tau: FloatArray) -> FloatArray:
    """Poses at times ``tau`` since entry along the timed polyline; NaN outside [0, end)."""
    out = np.full((len(tau), 3), np.nan)
    present = (tau >= 0.0) & (tau < knots[-1])
    if not present.any():
        return out
    tp = tau[present]
    j = np.clip(np.searchsorted(knots, tp, side="right") - 1, 0, len(pts) - 2)
    span = knots[j + 1] - knots[j]
    frac = np.where(span > 0, (tp - knots[j]) / np.where(span > 0, span, 1.0), 0.0)
    d = np.diff(pts, axis=0)
    out[present, :2] = pts[j] + frac[:, None] * d[j]
    # heading of each segment; a still segment (the wait) keeps the previous heading
    heading = np.arctan2(d[:, 1], d[:, 0])
    moving = np.hypot(d[:, 0], d[:, 1]) > 0
    last = np.maximum.accumulate(np.where(moving, np.arange(len(d)), 0))
    heading = heading[last]
    out[present, 2] = np.remainder(heading[j] + math.pi, _TWO_PI) - math.pi
    return out


@dataclass(frozen=True, kw_only=True)
class Traffic:
    """The targets that come and go in a run: explicit visitors and an arrival process.

    Parameters
    ----------
    radius : float
        Body radius of the walkers, m (> 0): their paths keep this far from
        walls and obstacles.
    visitors : sequence of Visitor
    arrivals : ArrivalProcess or None

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    ...               entrances={"west": [[0, 2], [0, 4]]}, exits={"east": [[10, 2], [10, 4]]})
    >>> traffic = Traffic(radius=0.2, arrivals=ArrivalProcess(rate=0.2, stop=10.0))
    >>> paths = traffic.sample(room, np.arange(0.0, 60.0, 0.5), seed=3)
    >>> paths.poses.shape[1] == len(paths.enter_at)
    True
    """

    radius: float = 0.15
    visitors: tuple[Visitor, ...] = ()
    arrivals: ArrivalProcess | None = None

    def __post_init__(self) -> None:
        positive("Traffic", "radius", self.radius)
        visitors = tuple(self.visitors)
        if not all(isinstance(v, Visitor) for v in visitors):
            raise ParameterTypeError(
                f"Traffic.visitors must hold Visitor objects, got {self.visitors!r}"
            )
        object.__setattr__(self, "visitors", visitors)
        if self.arrivals is not None and not isinstance(self.arrivals, ArrivalProcess):
            raise ParameterTypeError(
                f"Traffic.arrivals must be an ArrivalProcess or None, got {self.arrivals!r}"
            )

    def check(self, world: Region) -> None:
        """Raise ``ValueError`` (naming the visitor or the arrivals) unless all fit ``world``."""
        for i, v in enumerate(self.visitors):
            v.check(world, where=f"visitors[{i}]")
        if self.arrivals is not None:
            self.arrivals.check(world, where="arrivals")

    def sample(self, world: Region, times: Any, *, seed: Seed = None) -> VisitorPaths:
        """Draw the arrivals, then every visitor's trajectory at ``times``.

        The explicit visitors come first, then the arrivals in order of arrival.
        The arrival process and each visitor have their own child stream of
        ``seed``, so adding visitors does not change the arrivals.
        """
        t = np.asarray(times, dtype=np.float64)
        rng = make_rng(seed)
        arrival_rng, path_rng = rng.spawn(2)
        walkers = list(self.visitors)
        if self.arrivals is not None:
            duration = float(t[-1]) if t.size else 0.0
            walkers += self.arrivals.sample(world, duration, seed=arrival_rng)
        return visitor_paths(world, walkers, t, rngs=path_rng.spawn(len(walkers)),
                             clearance=self.radius)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able description (for :attr:`frontview.sim.Trace.meta`; tuples become lists)."""
        import json
        from dataclasses import asdict

        out = {
            "radius": self.radius,
            "visitors": [asdict(v) for v in self.visitors],
            "arrivals": None if self.arrivals is None else asdict(self.arrivals),
        }
        return dict(json.loads(json.dumps(out)))
