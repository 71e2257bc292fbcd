"""A run streamed to the Foxglove app while it is simulated, over Foxglove's WebSocket protocol.

:class:`LiveStream` starts ``foxglove-sdk``'s WebSocket server on a loopback
address (``127.0.0.1`` by default; other hosts are refused) and publishes the
topics of :mod:`frontview.viz.foxglove_messages`, the same as the MCAP
export. Open the Foxglove app, "Open connection", ``ws://127.0.0.1:8765``,
and load ``docs/foxglove-layout.json``.

What it publishes comes from a growing trace: :meth:`LiveStream.publish`
takes a trace prefix and sends the samples and plans it has not sent yet,
paced to ``LiveOptions.speed`` times real time. :func:`simulation_prefixes`
yields those prefixes from :class:`frontview.sim.Simulation`'s step API
(``reset``, ``step``, ``done``, ``trace``) one planning period at a time, and
:func:`stream_run` ties the two together (what ``frontview run --live``
does). Any other source of prefixes (a replayed trace, a robot's recorder)
streams the same way. Needs the ``viz`` extra.
"""

from __future__ import annotations

import ipaddress
import math
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..rng import Seed
from .foxglove_messages import FoxgloveChannels, require_foxglove, style_for
from .frames import VizError, plan_steps, run_threshold, run_world, scene_samples

__all__ = ["LiveOptions", "LiveReport", "LiveStream", "live_scenario", "simulation_prefixes",
           "stream_run", "trace_prefixes"]


@dataclass(frozen=True, kw_only=True)
class LiveOptions:
    """Where and how fast a run is streamed.

    Attributes
    ----------
    host : str
        A loopback address (``127.0.0.1``, ``::1`` or ``localhost``): the stream
        is for the app on this machine (tunnel it, e.g. ``ssh -L``, to see it elsewhere).
    port : int
        TCP port; 0 picks a free one (read :attr:`LiveStream.port`).
    speed : float or None
        Simulated seconds per wall-clock second (1.0: real time); None streams
        as fast as the simulation runs.
    wait_for_client : float
        Seconds to wait, before the first sample, for a client to subscribe
        to the scene (0: start at once; messages sent with no client are lost).
    linger : float
        Seconds to keep the server up after the last sample.
    name : str
        Server name shown by the app.
    """

    host: str = "127.0.0.1"
    port: int = 8765
    speed: float | None = 1.0
    wait_for_client: float = 0.0
    linger: float = 0.0
    name: str = "frontview"

    def __post_init__(self) -> None:
        if self.host != "localhost":
            try:
                loopback = ipaddress.ip_address(self.host).is_loopback
            except ValueError:
                loopback = False
            if not loopback:
                raise VizError(f"LiveOptions.host must be a loopback address, got {self.host!r}")
        if not isinstance(self.port, int) or not 0 <= self.port <= 65535:
            raise VizError(f"LiveOptions.port must be an int in [0, 65535], got {self.port!r}")
        if self.speed is not None and not (math.isfinite(self.speed) and self.speed > 0):
            raise VizError(f"LiveOptions.speed must be > 0 or None, got {self.speed!r}")
        for name in ("wait_for_client", "linger"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise VizError(f"LiveOptions.{name} must be >= 0, got {value!r}")


@dataclass(frozen=True)
class LiveReport:
    """What a :func:`stream_run` sent.

    Attributes
    ----------
    port : int
    samples : int
    plans : int
    seconds : float
        Wall-clock time of the stream.
    client : bool
        Whether a client was subscribed when the first sample went out.
    """

    port: int
    samples: int
    plans: int
    seconds: float
    client: bool


class LiveStream:
    """A Foxglove WebSocket server fed with trace prefixes (use as a context manager).

    Parameters
    ----------
    options : LiveOptions, optional
    """

    def __init__(self, *, options: LiveOptions | None = None) -> None:
        self.options = LiveOptions() if options is None else options
        self._fg = require_foxglove()
        self.context = self._fg.Context()
        self.server: Any = None
        self.channels: FoxgloveChannels | None = None
        self.samples_sent = 0
        self.plans_sent = 0
        self.client_seen = False
        self._wall0 = 0.0
        self._t0: float | None = None

    def __enter__(self) -> LiveStream:
        self.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def start(self) -> None:
        """Start the server (idempotent)."""
        if self.server is None:
            self.server = self._fg.start_server(
                name=self.options.name, host=self.options.host, port=self.options.port,
                capabilities=[self._fg.Capability.Time], context=self.context)

    @property
    def port(self) -> int:
        """The port the server listens on."""
        if self.server is None:
            raise VizError("the live stream is not started")
        return int(self.server.port)

    @property
    def url(self) -> str:
        """``ws://host:port``, to paste into the Foxglove app."""
        return f"ws://{self.options.host}:{self.port}"

    def close(self) -> None:
        """Stop the server."""
        if self.server is not None:
            self.server.stop()
            self.server = None

    def wait_for_client(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s until a client subscribes to the scene; whether one did."""
        end = time.monotonic() + timeout
        while True:
            if self.channels is not None and self.channels.scene.has_sinks():
                return True
            if time.monotonic() >= end:
                return False
            time.sleep(0.02)

    def publish(self, trace: Any) -> int:
        """Send the samples and plans of ``trace`` (a growing prefix) not sent yet.

        The first call also sends the world and, with ``wait_for_client``,
        waits for a subscriber. Returns the number of samples sent.
        """
        self.start()
        n = len(trace.t)
        if self.channels is None:
            self.channels = FoxgloveChannels(self.context, style=style_for(trace),
                                             threshold=run_threshold(trace),
                                             start_ns=time.time_ns())
            if self.options.wait_for_client > 0:
                self.client_seen = self.wait_for_client(self.options.wait_for_client)
            else:
                self.client_seen = self.channels.scene.has_sinks()
            self.channels.log_world(run_world(trace), float(trace.t[0]) if n else 0.0)
        if n <= self.samples_sent:
            return 0
        channels = self.channels
        plans = [p for p in plan_steps(trace) if p.index >= self.plans_sent]
        sent = 0
        for sample in scene_samples(trace, range(self.samples_sent, n)):
            self._pace(sample.t)
            while plans and plans[0].t <= sample.t + 1e-9:
                channels.log_plan(plans.pop(0))
                self.plans_sent += 1
            channels.log_sample(sample)
            self.server.broadcast_time(channels.start_ns + round(sample.t * 1e9))
            sent += 1
        self.samples_sent = n
        return sent

    def _pace(self, t: float) -> None:
        speed = self.options.speed
        if self._t0 is None:
            self._t0, self._wall0 = t, time.monotonic()
            return
        if speed is None:
            return
        delay = self._wall0 + (t - self._t0) / speed - time.monotonic()
        if delay > 0:
            time.sleep(delay)


def trace_prefixes(trace: Any, *, every: int = 1) -> Iterator[Any]:
    """Prefixes of a finished trace, ``every`` samples longer each (to re-stream a saved run).

    Yields objects with the trace's fields that :meth:`LiveStream.publish` reads.
    """
    if every < 1:
        raise VizError(f"every must be >= 1, got {every}")
    n = len(trace.t)
    for end in [*range(every, n, every), n]:
        yield _Prefix(trace, end)


class _Prefix:
    """The first ``end`` samples of a trace, without copying it."""

    _ROWS = ("t", "robots", "targets", "goals", "observer", "camera_eval", "target_eval",
             "energy", "available", "targets_estimated")

    def __init__(self, trace: Any, end: int) -> None:
        self._trace, self._end = trace, end
        self.meta = trace.meta
        self.n_robots, self.n_targets = trace.n_robots, trace.n_targets
        self.spec = getattr(trace, "spec", None)
        self.world = getattr(trace, "world", None)
        self.threshold = getattr(trace, "threshold", 0.5)
        t_end = float(trace.t[end - 1])
        self.plan_times = np.asarray(trace.plan_times)[np.asarray(trace.plan_times) <= t_end]
        self.present = trace.present[:end]
        for name in ("single_camera_best", "single_camera_goal"):
            value = getattr(trace, name, None)
            setattr(self, name, None if value is None else value[:end])

    def __getattr__(self, name: str) -> Any:
        if name in self._ROWS:
            return getattr(self._trace, name)[: self._end]
        raise AttributeError(name)


def simulation_prefixes(simulation: Any, *, seed: Seed = None) -> Iterator[Any]:
    """Run ``simulation`` one planning period at a time, yielding the trace so far after each.

    Parameters
    ----------
    simulation : frontview.sim.Simulation
        Anything with ``reset(seed)``, ``step()``, ``done`` and ``trace()``.
    seed : int, optional
    """
    for name in ("reset", "step", "trace"):
        if not callable(getattr(simulation, name, None)):
            raise VizError(f"live streaming needs a steppable simulation with {name}(); "
                           f"got {type(simulation).__name__}")
    simulation.reset(seed)
    while not simulation.done:
        simulation.step()
        yield simulation.trace()


def stream_run(
    prefixes: Iterable[Any], *, options: LiveOptions | None = None,
    on_start: Callable[[LiveStream], None] | None = None,
) -> LiveReport:
    """Stream every prefix through one :class:`LiveStream`.

    Parameters
    ----------
    prefixes : iterable of Trace
        Growing prefixes of one run (:func:`simulation_prefixes`,
        :func:`trace_prefixes`).
    options : LiveOptions, optional
    on_start : callable, optional
        Called with the started stream before the first prefix (to print its URL).
    """
    options = LiveOptions() if options is None else options
    tic = time.monotonic()
    with LiveStream(options=options) as stream:
        if on_start is not None:
            on_start(stream)
        for prefix in prefixes:
            stream.publish(prefix)
        if options.linger > 0:
            time.sleep(options.linger)
        port = stream.port
    return LiveReport(port, stream.samples_sent, stream.plans_sent, time.monotonic() - tic,
                      stream.client_seen)


def build_simulation(scenario: Any) -> Any:
    """The scenario's :class:`frontview.sim.Simulation` (``build_simulation``, formerly
    ``build_simulator``, of :mod:`frontview.scenario`)."""
    from .. import scenario as scenarios

    build = getattr(scenarios, "build_simulation", None) or getattr(scenarios,
                                                                    "build_simulator", None)
    if build is None:  # pragma: no cover - guards against a renamed builder
        raise VizError("frontview.scenario has no build_simulation() to step a run live")
    return build(scenario)


def live_scenario(
    source: Any, *, seed: Seed = None, options: LiveOptions | None = None,
    on_start: Callable[[LiveStream], None] | None = None,
) -> LiveReport:
    """Simulate a scenario (a built-in name, a YAML path or a Scenario) and stream it live.

    Builds the scenario's :class:`frontview.sim.Simulation` and streams
    :func:`simulation_prefixes` of it through :func:`stream_run`.
    """
    from .. import scenario as scenarios

    scenario = (scenarios.load_scenario(source)
                if isinstance(source, str) or hasattr(source, "__fspath__") else source)
    simulation = build_simulation(scenario)
    return stream_run(simulation_prefixes(simulation, seed=seed), options=options,
                      on_start=on_start)
