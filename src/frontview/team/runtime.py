"""What every node shares: an inbox over a transport, faults applied on receipt, waits.

A :class:`NodeRuntime` subscribes through its :class:`~frontview.team.Transport`,
queues what arrives (transport callbacks run on the transport's threads) and
handles it on the node's own thread in :meth:`NodeRuntime.pump`. A message
passes the :class:`~frontview.team.FaultPlan` first: dropped, it is only
noted as lost; delayed, it is held back (in lock-step until the node reaches
the step it is due at, in real time for the delay in wall seconds).

In lock-step a node waits for *resolutions*: a message (kind, sender, step)
it expects is resolved when it arrives or is known not to arrive this step.
"""

from __future__ import annotations

import dataclasses
import heapq
import itertools
import math
import queue
import threading
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeVar

from ..errors import ParameterError
from .faults import DROP, FaultPlan
from .keys import TeamKeys
from .messages import Message, decode, encode
from .options import TeamOptions
from .transport import Transport

if TYPE_CHECKING:
    from ..scenario.schema import Scenario
    from .logs import NodeLog

__all__ = ["NodeRuntime", "NodeStats", "ScenarioNode"]

M = TypeVar("M", bound=Message)


@dataclass
class NodeStats:
    """Message counts of one node."""

    sent: int = 0
    received: int = 0
    dropped: int = 0
    delayed: int = 0
    malformed: int = 0
    bytes_sent: int = 0

    def to_dict(self) -> dict[str, int]:
        """JSON-ready."""
        return dataclasses.asdict(self)


class NodeRuntime:
    """The messaging shell of a node (see the module docstring).

    Parameters
    ----------
    name : str
        ``robot/<id>``, ``leader`` or ``world``.
    transport : Transport
    keys : TeamKeys
    dt : float
        The integration step, s (turns delays into steps in lock-step).
    realtime : bool
    faults : FaultPlan, optional
    """

    def __init__(self, name: str, transport: Transport, keys: TeamKeys, *, dt: float,
                 realtime: bool = False, faults: FaultPlan | None = None) -> None:
        self.name, self.transport, self.keys = name, transport, keys
        self.dt, self.realtime = float(dt), bool(realtime)
        self.faults = faults if faults else None
        self.stats = NodeStats()
        self.step = 0
        self._queue: queue.Queue[tuple[str, bytes]] = queue.Queue()
        # one count per stream (kind, addressee): each stream is written by one thread in a
        # fixed order, so the fault plan's per-message draws do not depend on how threads
        # interleave (one count for all messages did: replies to asks took their numbers in
        # the order the askers came)
        self._seqs: defaultdict[tuple[str, str], itertools.count[int]] = defaultdict(
            itertools.count)
        self._send_lock = threading.Lock()
        self._held: list[tuple[float, int, Message]] = []  # (due, order, message)
        self._order = itertools.count()
        self._resolved: dict[int, set[tuple[str, str]]] = {}
        self.heard_from: set[str] = set()  # every node a message has come from
        self.heard_wall: dict[str, float] = {}  # when (monotonic) each node was last heard
        self.stopped = threading.Event()

    # ------------------------------------------------------------ sending

    def listen(self, key_expr: str) -> None:
        """Queue every message whose key matches ``key_expr``."""
        self.transport.subscribe(key_expr, lambda key, payload: self._queue.put((key, payload)))

    def send(self, key: str, message: M) -> M:
        """Publish ``message`` under ``key`` with this node's header; returns what was sent."""
        with self._send_lock:
            sent = dataclasses.replace(message, sender=self.name,
                                       seq=next(self._seqs[message.KIND, key]))
            if self.stopped.is_set():
                return sent  # a stopped (crashed) node says nothing more
            payload = encode(sent)
            self.transport.publish(key, payload)
            self.stats.sent += 1
            self.stats.bytes_sent += len(payload)
        return sent

    def answer(self, key_expr: str, reply: Callable[[Message], Message | None]) -> None:
        """Serve queries on ``key_expr``: ``reply(request)`` is sent back (None: nothing).

        A request the faults drop (or delay) gets no answer; the reply is a
        message of this node's, which the asker's faults judge in turn.
        """

        def handler(key: str, payload: bytes) -> bytes | None:
            try:
                request = decode(payload)
            except ParameterError:
                self.stats.malformed += 1
                return None
            if request.sender == self.name or self.stopped.is_set():
                return None
            if self.faults is not None and self.faults.verdict(
                    request.sender, self.name, request.KIND, request.seq, request.t) != 0.0:
                self.stats.dropped += 1
                return None
            self.stats.received += 1
            out = reply(request)
            if out is None:
                return None
            with self._send_lock:
                sent = dataclasses.replace(out, sender=self.name,
                                           seq=next(self._seqs[out.KIND, request.sender]))
                raw = encode(sent)
                self.stats.sent += 1
                self.stats.bytes_sent += len(raw)
            return raw

        self.transport.serve(key_expr, handler)

    def ask(self, key: str, request: Message, *, timeout: float) -> list[Message]:
        """Query ``key`` with ``request``; the replies that get through the faults."""
        with self._send_lock:
            sent = dataclasses.replace(request, sender=self.name,
                                       seq=next(self._seqs[request.KIND, key]))
            raw = encode(sent)
            self.stats.sent += 1
            self.stats.bytes_sent += len(raw)
        if self.stopped.is_set():
            return []
        out = []
        for payload in self.transport.query(key, raw, timeout=timeout):
            try:
                message = decode(payload)
            except ParameterError:
                self.stats.malformed += 1
                continue
            if self.faults is not None and self.faults.verdict(
                    message.sender, self.name, message.KIND, message.seq, message.t) != 0.0:
                self.stats.dropped += 1
                continue
            self.stats.received += 1
            self.heard_from.add(message.sender)
            self.heard_wall[message.sender] = time.monotonic()
            out.append(message)
        return out

    # ------------------------------------------------------------ receiving

    def handle(self, message: Message) -> None:
        """Act on a delivered message (subclasses override)."""

    def lost(self, message: Message) -> None:
        """Note a message that will not be delivered this step (subclasses may override)."""

    def resolved(self, kind: str, sender: str, step: int) -> bool:
        """Whether the message (kind, sender, step) has arrived or is known lost."""
        return (kind, sender) in self._resolved.get(step, ())

    def _resolve(self, message: Message) -> None:
        self._resolved.setdefault(message.step, set()).add((message.KIND, message.sender))

    def advance_to(self, step: int) -> None:
        """Enter ``step``: release lock-step delayed messages due by then, forget old steps."""
        self.step = int(step)
        for old in [s for s in self._resolved if s < self.step - 200]:
            del self._resolved[old]
        if not self.realtime:
            self._release(float(self.step))

    def _release(self, now: float) -> None:
        while self._held and self._held[0][0] <= now:
            _, _, message = heapq.heappop(self._held)
            self.stats.received += 1
            self.handle(message)

    def _receive(self, payload: bytes) -> None:
        try:
            message = decode(payload)
        except ParameterError:
            self.stats.malformed += 1
            return
        if message.sender == self.name:
            return  # our own publication, looped back
        self.heard_from.add(message.sender)
        self.heard_wall[message.sender] = time.monotonic()
        late = (0.0 if self.faults is None else
                self.faults.verdict(message.sender, self.name, message.KIND, message.seq,
                                    message.t))
        if late == DROP:
            self.stats.dropped += 1
            self._resolve(message)
            self.lost(message)
            return
        if late > 0.0:
            self.stats.delayed += 1
            if self.realtime:
                due = time.monotonic() + late
            else:  # simulated seconds to steps; at least the next step
                due = float(message.step + max(1, math.ceil(late / self.dt - 1e-9)))
                self._resolve(message)
                self.lost(message)
            heapq.heappush(self._held, (due, next(self._order), message))
            return
        self.stats.received += 1
        self._resolve(message)
        self.handle(message)

    def pump(self, until: Callable[[], bool] | None = None, timeout: float = 0.0) -> bool:
        """Handle queued messages until ``until()`` holds or ``timeout`` wall seconds pass.

        Returns whether ``until()`` held (with ``until`` None: handles what is
        queued, waiting at most ``timeout``, and returns False).
        """
        deadline = time.monotonic() + max(float(timeout), 0.0)
        while True:
            if self.realtime and self._held:
                self._release(time.monotonic())
            if until is not None and until():
                return True
            if self.stopped.is_set():
                return False
            remaining = deadline - time.monotonic()
            try:
                if remaining <= 0:
                    _, payload = self._queue.get_nowait()
                else:
                    wait = remaining
                    if self.realtime and self._held:
                        wait = min(wait, max(self._held[0][0] - time.monotonic(), 0.0))
                    _, payload = self._queue.get(timeout=min(wait, 0.05))
            except queue.Empty:
                if remaining <= 0:
                    return False
                continue
            self._receive(payload)

    def wait_for(self, pending: Callable[[], set[str]], timeout: float) -> set[str]:
        """Handle messages until ``pending()`` (the nodes still owing us a message) is empty.

        A node that stays silent (no message at all from it) for ``timeout``
        wall seconds from the start of the wait is given up on; a node that
        is only slow keeps the wait going as long as it says anything (its
        pulse, :meth:`start_pulse`). Returns the nodes given up on.
        """
        start = time.monotonic()
        silent: set[str] = set()
        while not self.stopped.is_set():
            owed = pending() - silent
            if not owed:
                break
            self.pump(lambda: not (pending() - silent), 0.05)  # noqa: B023
            now = time.monotonic()
            silent |= {s for s in pending() - silent
                       if now - max(start, self.heard_wall.get(s, start)) > timeout}
        return silent & pending()

    def start_pulse(self, key: str, make: Callable[[], Message], period: float = 0.2) -> None:
        """Send ``make()`` under ``key`` every ``period`` wall seconds until stopped.

        The pulse says "alive" while the node's own thread is busy or waiting
        (a leader planning for long, a robot waiting for a plan), so that
        lock-step waits tell a slow node from a dead one.
        """

        def beat() -> None:
            while not self.stopped.wait(period):
                try:
                    self.send(key, make())
                except Exception:  # the transport is closing: the node is going down
                    return

        threading.Thread(target=beat, name=f"{self.name} pulse", daemon=True).start()

    def sleep_until(self, wall: float) -> None:
        """Handle messages until the monotonic clock reads ``wall``."""
        self.pump(None, wall - time.monotonic())

    def close(self) -> None:
        """Stop and close the transport."""
        self.stopped.set()
        self.transport.close()


class ScenarioNode(NodeRuntime):
    """A node of a team run on ``scenario``: its options, the team's keys, the run's ``dt``.

    The shared start of the leader, robot and world nodes: ``options`` (default
    :class:`TeamOptions`), keys of the team ``options.team`` (default the
    scenario's name), and the scenario and log kept on the node.
    """

    def __init__(self, name: str, scenario: Scenario, transport: Transport, *,
                 options: TeamOptions | None = None, faults: FaultPlan | None = None,
                 log: NodeLog | None = None) -> None:
        self.options = options or TeamOptions()
        super().__init__(name, transport, TeamKeys(self.options.team or scenario.name),
                         dt=scenario.sim.dt, realtime=self.options.realtime, faults=faults)
        self.scenario, self.log = scenario, log
