"""The Zenoh transport: one peer-mode session per node, explicit endpoints, no multicast.

Every session runs in Zenoh's ``peer`` mode with multicast scouting off, so a
node finds the others only through the endpoints it is given: it listens on
its own ``listen`` endpoints and connects to ``connect`` (usually the world
node's). Peers that connect to a common one learn of each other by gossip
and connect directly, which Zenoh needs: a peer does not forward between two
others. A peer that should be reachable must therefore listen; on one
machine ``tcp/127.0.0.1:0`` (a free port on loopback) does.

Importing this module imports ``zenoh`` (the ``[team]`` extra); nothing in
:mod:`frontview` imports it unless a Zenoh transport is asked for.
"""

from __future__ import annotations

import json
import socket
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError, SimulationError
from .transport import Callback, Handler, Transport

__all__ = ["ZenohEndpoints", "ZenohTransport", "free_port", "zenoh_available"]


def zenoh_available() -> bool:
    """Whether the ``zenoh`` package (``eclipse-zenoh``) can be imported."""
    try:
        import zenoh  # noqa: F401
    except ImportError:
        return False
    return True


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port that is free on ``host`` now (the OS picks it)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((host, 0))
        return int(sock.getsockname()[1])


def _check_endpoint(endpoint: str, name: str) -> None:
    proto, sep, rest = endpoint.partition("/")
    if not sep or proto not in {"tcp", "udp", "unixsock-stream"} or not rest:
        raise ParameterError(
            f"ZenohEndpoints.{name} entries must look like tcp/127.0.0.1:7447, got {endpoint!r}")


@dataclass(frozen=True, kw_only=True)
class ZenohEndpoints:
    """Where a node's Zenoh session listens and what it connects to.

    Parameters
    ----------
    listen : sequence of str
        Endpoints to listen on; default ``("tcp/127.0.0.1:0",)``, a free
        loopback port.
    connect : sequence of str
        Endpoints to connect to at start (retried until they answer).

    Examples
    --------
    >>> ZenohEndpoints(connect=("tcp/127.0.0.1:7447",)).listen
    ('tcp/127.0.0.1:0',)
    >>> ZenohEndpoints(connect=("127.0.0.1:7447",))
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: ZenohEndpoints.connect entries must look like ...
    """

    listen: tuple[str, ...] = ("tcp/127.0.0.1:0",)
    connect: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for name in ("listen", "connect"):
            value = getattr(self, name)
            if isinstance(value, str) or not isinstance(value, Sequence):
                raise ParameterError(f"ZenohEndpoints.{name} must be a sequence of endpoints, "
                                     f"got {value!r}")
            object.__setattr__(self, name, tuple(value))
            for endpoint in getattr(self, name):
                _check_endpoint(endpoint, name)

    def config(self) -> Any:
        """The ``zenoh.Config`` of these endpoints (peer mode, no multicast scouting)."""
        import zenoh

        cfg = zenoh.Config()
        cfg.insert_json5("mode", json.dumps("peer"))
        cfg.insert_json5("scouting/multicast/enabled", "false")
        cfg.insert_json5("listen/endpoints", json.dumps(list(self.listen)))
        cfg.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        return cfg


class ZenohTransport(Transport):
    """A :class:`Transport` over one Zenoh session.

    Parameters
    ----------
    endpoints : ZenohEndpoints

    Notes
    -----
    Publications go through one declared publisher per key (declared on first
    use; reliable, and blocking rather than dropping when a queue is full),
    subscriptions through ``Session.declare_subscriber`` with a callback and
    queries through ``Session.declare_queryable`` / ``Session.get``; Zenoh
    calls the callbacks on its own threads.
    """

    def __init__(self, endpoints: ZenohEndpoints) -> None:
        import zenoh

        self.endpoints = endpoints
        self._zenoh = zenoh
        self._session = zenoh.open(endpoints.config())
        self._lock = threading.Lock()
        self._publishers: dict[str, Any] = {}
        self._subscribers: list[Any] = []
        self.closed = False

    def __repr__(self) -> str:
        return f"ZenohTransport(listen={list(self.endpoints.listen)}, " \
               f"connect={list(self.endpoints.connect)}, closed={self.closed})"

    def publish(self, key: str, payload: bytes) -> None:
        """``Publisher.put`` on the key's publisher."""
        with self._lock:
            if self.closed:
                raise SimulationError(f"publish on a closed transport: {key}")
            pub = self._publishers.get(key)
            if pub is None:
                # BLOCK, not Zenoh's default DROP: a lock-step run must not lose a message
                # to a full queue (lost messages are the fault injector's business)
                pub = self._publishers[key] = self._session.declare_publisher(
                    key, congestion_control=self._zenoh.CongestionControl.BLOCK,
                    reliability=self._zenoh.Reliability.RELIABLE)
        pub.put(payload)

    def subscribe(self, key_expr: str, callback: Callback) -> None:
        """``Session.declare_subscriber`` with a callback that hands over key and bytes."""

        def on_sample(sample: Any) -> None:
            callback(str(sample.key_expr), sample.payload.to_bytes())

        with self._lock:
            if self.closed:
                raise SimulationError(f"subscribe on a closed transport: {key_expr}")
            self._subscribers.append(self._session.declare_subscriber(key_expr, on_sample))

    def serve(self, key_expr: str, handler: Handler) -> None:
        """``Session.declare_queryable``: each query is answered by ``handler``, or not at all."""

        def on_query(query: Any) -> None:
            request = b"" if query.payload is None else query.payload.to_bytes()
            reply = handler(str(query.key_expr), request)
            if reply is not None:
                query.reply(query.key_expr, reply)
            query.drop()  # finalise: the asker need not wait for its timeout

        with self._lock:
            if self.closed:
                raise SimulationError(f"serve on a closed transport: {key_expr}")
            self._subscribers.append(self._session.declare_queryable(key_expr, on_query))

    def query(self, key: str, payload: bytes, *, timeout: float) -> list[bytes]:
        """``Session.get``: every reply that comes within ``timeout`` s."""
        with self._lock:
            if self.closed:
                raise SimulationError(f"query on a closed transport: {key}")
        out = []
        for reply in self._session.get(key, payload=payload, timeout=timeout):
            if reply.ok is not None:
                out.append(reply.ok.payload.to_bytes())
        return out

    def peers(self) -> int:
        """How many peers the session is connected to now."""
        return len(list(self._session.info.peers_zid()))

    def close(self) -> None:
        """Undeclare everything and close the session."""
        with self._lock:
            if self.closed:
                return
            self.closed = True
            subs, pubs = self._subscribers, list(self._publishers.values())
            self._subscribers, self._publishers = [], {}
        for entity in (*subs, *pubs):
            try:
                entity.undeclare()
            except Exception:  # the session may already be going down
                pass
        self._session.close()
