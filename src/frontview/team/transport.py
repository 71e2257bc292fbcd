"""How nodes talk: the :class:`Transport` interface and its in-memory implementation.

A transport moves opaque bytes under string keys: :meth:`Transport.publish`
sends, :meth:`Transport.subscribe` registers a callback for every key that
matches a key expression (Zenoh's ``*`` and ``**``), :meth:`Transport.serve`
answers queries (a Zenoh queryable) that :meth:`Transport.query` asks, and
:meth:`Transport.close` stops all of them. Callbacks may run on any thread;
the nodes only put what they get into a queue. :class:`MemoryBus` with
:class:`MemoryTransport` is the transport of the unit tests and of many nodes
in one process without a network;
:class:`frontview.team.zenoh_transport.ZenohTransport` is the real one.
"""

from __future__ import annotations

import threading
from abc import ABC, abstractmethod
from collections.abc import Callable

from ..errors import SimulationError
from .keys import key_matches

__all__ = ["Callback", "Handler", "MemoryBus", "MemoryTransport", "Transport"]

Callback = Callable[[str, bytes], None]
"""``callback(key, payload)``."""

Handler = Callable[[str, bytes], "bytes | None"]
"""``handler(key, request) -> reply`` (None: no reply)."""


class Transport(ABC):
    """Publish and subscribe bytes under keys (see the module docstring)."""

    @abstractmethod
    def publish(self, key: str, payload: bytes) -> None:
        """Send ``payload`` under ``key`` (a concrete key, no wildcards)."""

    @abstractmethod
    def subscribe(self, key_expr: str, callback: Callback) -> None:
        """Call ``callback(key, payload)`` for every message whose key matches ``key_expr``."""

    @abstractmethod
    def serve(self, key_expr: str, handler: Handler) -> None:
        """Answer queries on ``key_expr`` with ``handler(key, request)`` (a queryable)."""

    @abstractmethod
    def query(self, key: str, payload: bytes, *, timeout: float) -> list[bytes]:
        """Ask every server of ``key``; their replies, within ``timeout`` s."""

    @abstractmethod
    def close(self) -> None:
        """Stop publishing and delivering; idempotent."""

    def __enter__(self) -> Transport:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class MemoryBus:
    """An in-process message bus: every :class:`MemoryTransport` on it hears every other.

    Delivery is synchronous, in the publisher's thread, to every matching
    subscription (the publisher's own included, as Zenoh does).

    Examples
    --------
    >>> bus = MemoryBus()
    >>> a, b = MemoryTransport(bus), MemoryTransport(bus)
    >>> got = []
    >>> b.subscribe("team/robot/*/pose", lambda key, data: got.append((key, data)))
    >>> a.publish("team/robot/1/pose", b"x")
    >>> a.publish("team/leader/plan", b"y")
    >>> got
    [('team/robot/1/pose', b'x')]
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._subs: list[tuple[MemoryTransport, str, Callback]] = []
        self._servers: list[tuple[MemoryTransport, str, Handler]] = []
        self.published = 0

    def _add(self, owner: MemoryTransport, key_expr: str, callback: Callback) -> None:
        with self._lock:
            self._subs.append((owner, key_expr, callback))

    def _remove(self, owner: MemoryTransport) -> None:
        with self._lock:
            self._subs = [s for s in self._subs if s[0] is not owner]
            self._servers = [s for s in self._servers if s[0] is not owner]

    def _serve(self, owner: MemoryTransport, key_expr: str, handler: Handler) -> None:
        with self._lock:
            self._servers.append((owner, key_expr, handler))

    def _query(self, key: str, payload: bytes) -> list[bytes]:
        with self._lock:
            servers = list(self._servers)
        replies = [handler(key, payload) for _, expr, handler in servers
                   if key_matches(expr, key)]
        return [r for r in replies if r is not None]

    def _deliver(self, key: str, payload: bytes) -> None:
        with self._lock:
            subs = list(self._subs)
            self.published += 1
        for _, expr, callback in subs:
            if key_matches(expr, key):
                callback(key, payload)


class MemoryTransport(Transport):
    """A node's connection to a :class:`MemoryBus`."""

    def __init__(self, bus: MemoryBus) -> None:
        self.bus = bus
        self.closed = False

    def __repr__(self) -> str:
        return f"MemoryTransport(closed={self.closed})"

    def publish(self, key: str, payload: bytes) -> None:
        """Deliver at once to every matching subscription on the bus."""
        if self.closed:
            raise SimulationError(f"publish on a closed transport: {key}")
        self.bus._deliver(key, bytes(payload))

    def subscribe(self, key_expr: str, callback: Callback) -> None:
        """Register ``callback`` for ``key_expr``."""
        if self.closed:
            raise SimulationError(f"subscribe on a closed transport: {key_expr}")
        self.bus._add(self, key_expr, callback)

    def serve(self, key_expr: str, handler: Handler) -> None:
        """Answer queries on ``key_expr``."""
        if self.closed:
            raise SimulationError(f"serve on a closed transport: {key_expr}")
        self.bus._serve(self, key_expr, handler)

    def query(self, key: str, payload: bytes, *, timeout: float) -> list[bytes]:
        """Every matching server's reply, at once (``timeout`` does not apply)."""
        if self.closed:
            raise SimulationError(f"query on a closed transport: {key}")
        return self.bus._query(key, bytes(payload))

    def close(self) -> None:
        """Leave the bus."""
        if not self.closed:
            self.closed = True
            self.bus._remove(self)
