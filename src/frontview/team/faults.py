"""Faults to inject into a team run: lossy or slow links, partitions, killed nodes.

Node names are ``robot/<id>``, ``leader`` and ``world``; a link is an ordered
pair of them (sender, receiver). Patterns select nodes: a name, a shell
pattern (``robot/*``), ``*`` for every node, or ``team`` for the robots and
the leader (the team's radio network; the world node stands for the physics
and the sensors, whose links are not radio links).

Link faults are applied where a message is received, per link and per
message, from a hash of (seed, sender, receiver, kind, sequence number): the
same seed drops the same messages whatever the threads and processes do, and
each receiver of a broadcast loses it independently. In lock-step time a
receiver knows when a message it was waiting for will not come this step
(dropped or delayed past it), as a radio slot that passed; in real time it
only sees nothing arrive.

From the command line (``frontview team --drop 0.2 --kill robot/0@3``):

``--drop P[@SRC->DST][:T0-T1]``
    Drop a fraction ``P`` of the messages on the matching links, between
    times ``T0`` and ``T1`` (s; default all the run).
``--delay S[@SRC->DST][:T0-T1]``
    Deliver them ``S`` seconds late (simulated seconds in lock-step).
``--partition A,B|C,D[:T0-T1]``
    No message crosses between the groups of patterns (``|`` separates them).
``--kill NODE@T``
    Kill the process of ``NODE`` (``robot/3``, ``leader``) at time ``T``.
"""

from __future__ import annotations

import fnmatch
import hashlib
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError

__all__ = [
    "DELIVER",
    "DROP",
    "FaultPlan",
    "Kill",
    "LinkFault",
    "Partition",
    "node_matches",
    "parse_delay",
    "parse_drop",
    "parse_kill",
    "parse_partition",
]

DELIVER = 0.0
"""A :meth:`FaultPlan.verdict`: deliver now."""
DROP = math.inf
"""A :meth:`FaultPlan.verdict`: never deliver."""

_NODE = re.compile(r"^(robot/\d+|leader|world)$")


def node_matches(pattern: str, node: str) -> bool:
    """Whether node name ``node`` matches ``pattern`` (see the module docstring).

    Examples
    --------
    >>> node_matches("team", "robot/3"), node_matches("team", "world")
    (True, False)
    >>> node_matches("robot/*", "robot/12"), node_matches("leader", "robot/0")
    (True, False)
    """
    if pattern == "team":
        return node == "leader" or node.startswith("robot/")
    return fnmatch.fnmatchcase(node, pattern)


def _window(start: float, stop: float, owner: str) -> None:
    for name, value in (("start", start), ("stop", stop)):
        if not isinstance(value, int | float) or isinstance(value, bool) or math.isnan(value):
            raise ParameterError(f"{owner}.{name} must be a number of seconds, got {value!r}")
    if not start < stop:
        raise ParameterError(f"{owner}.start must be < stop, got {start} and {stop}")


@dataclass(frozen=True, kw_only=True)
class LinkFault:
    """Loss and delay on the links from ``src`` to ``dst`` nodes (patterns).

    Parameters
    ----------
    drop : float
        Fraction of messages lost, in [0, 1).
    delay : float
        Seconds a delivered message comes late (>= 0).
    src, dst : str
        Node patterns; default ``team`` (robots and leader).
    start, stop : float
        When the fault acts, simulated s; default the whole run.

    Examples
    --------
    >>> LinkFault(drop=1.5)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: LinkFault.drop must be in [0, 1), got 1.5
    """

    drop: float = 0.0
    delay: float = 0.0
    src: str = "team"
    dst: str = "team"
    start: float = 0.0
    stop: float = math.inf

    def __post_init__(self) -> None:
        if not isinstance(self.drop, int | float) or not 0.0 <= self.drop < 1.0:
            raise ParameterError(f"LinkFault.drop must be in [0, 1), got {self.drop!r}")
        if not isinstance(self.delay, int | float) or not 0.0 <= self.delay < math.inf:
            raise ParameterError(f"LinkFault.delay must be >= 0 s, got {self.delay!r}")
        _window(self.start, self.stop, "LinkFault")

    def applies(self, sender: str, receiver: str, t: float) -> bool:
        """Whether this fault acts on the link at simulated time ``t``."""
        return (self.start <= t < self.stop and node_matches(self.src, sender)
                and node_matches(self.dst, receiver))


@dataclass(frozen=True, kw_only=True)
class Partition:
    """Between ``start`` and ``stop`` no message crosses between two of ``groups``.

    Parameters
    ----------
    groups : sequence of sequence of str
        Two or more groups of node patterns; nodes in none of them are not cut off.
    start, stop : float
    """

    groups: tuple[tuple[str, ...], ...]
    start: float = 0.0
    stop: float = math.inf

    def __post_init__(self) -> None:
        groups = tuple(tuple(g) for g in self.groups)
        if len(groups) < 2 or not all(groups):
            raise ParameterError(
                f"Partition.groups must be two or more non-empty groups, got {self.groups!r}")
        object.__setattr__(self, "groups", groups)
        _window(self.start, self.stop, "Partition")

    def side(self, node: str) -> int:
        """Index of the group ``node`` is in (-1: none)."""
        for i, group in enumerate(self.groups):
            if any(node_matches(p, node) for p in group):
                return i
        return -1

    def cuts(self, sender: str, receiver: str, t: float) -> bool:
        """Whether the partition cuts the link at ``t``."""
        if not self.start <= t < self.stop:
            return False
        a, b = self.side(sender), self.side(receiver)
        return a >= 0 and b >= 0 and a != b


@dataclass(frozen=True, kw_only=True)
class Kill:
    """Kill node ``node`` (``robot/<id>`` or ``leader``) at simulated time ``at``."""

    node: str
    at: float

    def __post_init__(self) -> None:
        if not isinstance(self.node, str) or not _NODE.match(self.node) or self.node == "world":
            raise ParameterError(
                f"Kill.node must be robot/<id> or leader, got {self.node!r}")
        if not isinstance(self.at, int | float) or not 0.0 <= self.at < math.inf:
            raise ParameterError(f"Kill.at must be a time >= 0 s, got {self.at!r}")


@dataclass(frozen=True, kw_only=True)
class FaultPlan:
    """Every fault of a run.

    Examples
    --------
    >>> plan = FaultPlan(links=(LinkFault(drop=0.2),), seed=1)
    >>> verdicts = [plan.verdict("robot/1", "leader", "pose", seq, 1.0) for seq in range(1000)]
    >>> round(sum(v == DROP for v in verdicts) / 1000, 1)
    0.2
    >>> plan.verdict("world", "leader", "targets", 3, 1.0)  # not a team link
    0.0
    """

    links: tuple[LinkFault, ...] = ()
    partitions: tuple[Partition, ...] = ()
    kills: tuple[Kill, ...] = ()
    seed: int = 0

    def __post_init__(self) -> None:
        for name, kind in (("links", LinkFault), ("partitions", Partition), ("kills", Kill)):
            items = tuple(getattr(self, name))
            if not all(isinstance(i, kind) for i in items):
                raise ParameterError(f"FaultPlan.{name} must hold {kind.__name__} objects")
            object.__setattr__(self, name, items)

    def __bool__(self) -> bool:
        return bool(self.links or self.partitions or self.kills)

    def verdict(self, sender: str, receiver: str, kind: str, seq: int, t: float) -> float:
        """Seconds late the message arrives: :data:`DELIVER` (0), a delay, or :data:`DROP`."""
        for part in self.partitions:
            if part.cuts(sender, receiver, t):
                return DROP
        delay = 0.0
        for i, fault in enumerate(self.links):
            if not fault.applies(sender, receiver, t):
                continue
            u = _uniform(self.seed, i, sender, receiver, kind, seq) if fault.drop else 1.0
            if u < fault.drop:
                return DROP
            delay += fault.delay
        return delay

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (for the trace's meta)."""
        def num(x: float) -> float | None:
            return None if math.isinf(x) else x

        return {
            "seed": self.seed,
            "links": [{"drop": f.drop, "delay": f.delay, "src": f.src, "dst": f.dst,
                       "start": f.start, "stop": num(f.stop)} for f in self.links],
            "partitions": [{"groups": [list(g) for g in p.groups], "start": p.start,
                            "stop": num(p.stop)} for p in self.partitions],
            "kills": [{"node": k.node, "at": k.at} for k in self.kills],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FaultPlan:
        """The plan of :meth:`to_dict` output (a fault file's contents)."""
        if not isinstance(data, dict):
            raise ParameterError(f"faults must be a mapping, got {type(data).__name__}")
        unknown = set(data) - {"seed", "links", "partitions", "kills"}
        if unknown:
            raise ParameterError(f"faults: unknown keys {sorted(unknown)}; known: seed, links, "
                                 "partitions, kills")

        def stop(d: dict[str, Any]) -> dict[str, Any]:
            d = dict(d)
            if d.get("stop") is None:
                d["stop"] = math.inf
            return d

        try:
            return cls(
                seed=int(data.get("seed", 0)),
                links=tuple(LinkFault(**stop(d)) for d in data.get("links", ())),
                partitions=tuple(Partition(**stop(d)) for d in data.get("partitions", ())),
                kills=tuple(Kill(**d) for d in data.get("kills", ())),
            )
        except TypeError as exc:
            raise ParameterError(f"faults: {exc}") from None


def _uniform(seed: int, index: int, sender: str, receiver: str, kind: str, seq: int) -> float:
    digest = hashlib.blake2b(f"{seed}|{index}|{sender}|{receiver}|{kind}|{seq}".encode(),
                             digest_size=8).digest()
    return int.from_bytes(digest, "big") / 2.0**64


_WINDOW = r"(?::(?P<t0>[0-9.]+)-(?P<t1>[0-9.]*|inf))?"
_LINK = re.compile(r"^(?P<value>[0-9.eE+-]+)(?:@(?P<src>[^>]+)->(?P<dst>[^:]+))?" + _WINDOW + "$")


def _times(match: re.Match[str]) -> dict[str, float]:
    t0, t1 = match.group("t0"), match.group("t1")
    if t0 is None:
        return {}
    return {"start": float(t0), "stop": math.inf if t1 in ("", "inf") else float(t1)}


def _link(text: str, what: str) -> LinkFault:
    match = _LINK.match(text.strip())
    if match is None:
        raise ParameterError(f"--{what} must be VALUE[@SRC->DST][:T0-T1], got {text!r}")
    kwargs: dict[str, Any] = {what: float(match.group("value")), **_times(match)}
    if match.group("src"):
        kwargs.update(src=match.group("src"), dst=match.group("dst"))
    return LinkFault(**kwargs)


def parse_drop(text: str) -> LinkFault:
    """``P[@SRC->DST][:T0-T1]`` -> a :class:`LinkFault` that drops.

    Examples
    --------
    >>> parse_drop("0.2@robot/*->leader:1-5")
    LinkFault(drop=0.2, delay=0.0, src='robot/*', dst='leader', start=1.0, stop=5.0)
    """
    return _link(text, "drop")


def parse_delay(text: str) -> LinkFault:
    """``S[@SRC->DST][:T0-T1]`` -> a :class:`LinkFault` that delays."""
    return _link(text, "delay")


def parse_partition(text: str) -> Partition:
    """``A,B|C[:T0-T1]`` -> a :class:`Partition`.

    Examples
    --------
    >>> parse_partition("leader,robot/0|robot/*:2-4").groups
    (('leader', 'robot/0'), ('robot/*',))
    """
    body, _, window = text.strip().partition(":")
    kwargs: dict[str, Any] = {}
    if window:
        match = re.match(r"^(?P<t0>[0-9.]+)-(?P<t1>[0-9.]*|inf)$", window)
        if match is None:
            raise ParameterError(f"--partition window must be T0-T1, got {window!r}")
        kwargs = _times(match)
    groups = tuple(tuple(p for p in g.split(",") if p) for g in body.split("|"))
    return Partition(groups=groups, **kwargs)


def parse_kill(text: str) -> Kill:
    """``NODE@T`` -> a :class:`Kill`.

    Examples
    --------
    >>> parse_kill("robot/0@3")
    Kill(node='robot/0', at=3.0)
    """
    node, sep, at = text.strip().partition("@")
    try:
        when = float(at)
    except ValueError:
        when = math.nan
    if not sep or math.isnan(when):
        raise ParameterError(f"--kill must be NODE@SECONDS (robot/3@5.0), got {text!r}")
    return Kill(node=node, at=when)


def merge(plans: Sequence[FaultPlan]) -> FaultPlan:
    """One plan with every fault of ``plans`` (the first one's seed)."""
    out = FaultPlan()
    for p in plans:
        out = FaultPlan(links=out.links + p.links, partitions=out.partitions + p.partitions,
                        kills=out.kills + p.kills, seed=plans[0].seed if plans else 0)
    return out

