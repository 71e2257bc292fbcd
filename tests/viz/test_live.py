"""The live stream: a real WebSocket client on loopback receives the first scene."""

from __future__ import annotations

import asyncio
import json
import struct
import threading

import numpy as np
import pytest

pytest.importorskip("foxglove")
websockets = pytest.importorskip("websockets")

# playback and streaming on the wall clock: run alone, after the parallel tests (make test)
pytestmark = pytest.mark.serial
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate  # noqa: E402

from frontview.viz import VizError  # noqa: E402
from frontview.viz.live import (  # noqa: E402
    LiveOptions,
    simulation_prefixes,
    stream_run,
    trace_prefixes,
)


def _first_scene(prefixes, *, speed=None):
    """Stream ``prefixes`` in a thread; connect, subscribe, return the first scene update."""
    started, box = threading.Event(), {}
    options = LiveOptions(port=0, speed=speed, wait_for_client=20.0)

    def serve():
        try:
            box["report"] = stream_run(prefixes, options=options,
                                       on_start=lambda s: (box.update(port=s.port),
                                                           started.set()))
        except BaseException as exc:  # surfaced by the test below
            box["error"] = exc
            started.set()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    assert started.wait(10) and "error" not in box, box.get("error")

    async def client():
        url = f"ws://127.0.0.1:{box['port']}"
        async with websockets.connect(url, subprotocols=["foxglove.sdk.v1"]) as ws:
            channels = {}
            while True:
                msg = await asyncio.wait_for(ws.recv(), 20)
                if isinstance(msg, str):
                    op = json.loads(msg)
                    if op["op"] == "advertise":
                        channels.update({c["topic"]: c for c in op["channels"]})
                        if "/frontview/scene" in channels:
                            sub = {"id": 1, "channelId": channels["/frontview/scene"]["id"]}
                            await ws.send(json.dumps({"op": "subscribe",
                                                      "subscriptions": [sub]}))
                elif msg[0] == 1:  # message data: opcode, subscription, time, payload
                    _, sub_id, log_time = struct.unpack_from("<BIQ", msg)
                    update = SceneUpdate()
                    update.ParseFromString(msg[13:])
                    return sub_id, log_time, update, channels

    result = asyncio.run(client())
    thread.join(30)
    assert "error" not in box, box.get("error")
    return result, box["report"]


def test_client_receives_first_scene(fig6_trace):
    (sub_id, _t, update, channels), report = _first_scene(trace_prefixes(fig6_trace, every=50))
    assert sub_id == 1
    assert {"/frontview/scene", "/frontview/world", "/tf", "/frontview/evaluation",
            "/frontview/plan"} <= set(channels)
    entities = {e.id: e for e in update.entities}
    pos = entities["robot/0"].cylinders[0].pose.position
    assert (pos.x, pos.y) == pytest.approx(tuple(fig6_trace.robots[0, 0, :2]))
    assert report.client and report.samples == len(fig6_trace.t)
    assert report.plans == len(fig6_trace.plan_times)


def test_stream_follows_the_step_api():
    """`frontview run --live`: prefixes from Simulation.step, paced to 20x real time."""
    import frontview.sim
    from frontview.viz.live import build_simulation

    if not hasattr(frontview.sim, "Simulation"):
        pytest.skip("frontview.sim.Simulation (the step API) is not in this tree")
    import yaml

    from frontview.scenario import builtin_text, parse_scenario

    data = yaml.safe_load(builtin_text("paper-fig6"))
    data["sim"]["duration"] = 2.0
    sim = build_simulation(parse_scenario(data, file="paper-fig6.yaml"))
    (_, _, update, _), report = _first_scene(simulation_prefixes(sim, seed=0), speed=20.0)
    assert report.samples == 101 and report.seconds >= 2.0 / 20 * 0.9
    pos = {e.id: e for e in update.entities}["robot/4"].cylinders[0].pose.position
    assert (pos.x, pos.y) == pytest.approx((0.3, 1.05))


@pytest.mark.parametrize("kwargs, match", [
    ({"host": "0.0.0.0"}, "loopback"), ({"host": "example.org"}, "loopback"),
    ({"port": 70000}, "port must be"), ({"speed": 0.0}, "speed must be"),
    ({"wait_for_client": -1.0}, "wait_for_client must be"),
])
def test_options_are_checked(kwargs, match):
    with pytest.raises(VizError, match=match):
        LiveOptions(**kwargs)


def test_prefixes_cover_the_trace(fig6_trace):
    ends = [len(p.t) for p in trace_prefixes(fig6_trace, every=200)]
    assert ends[-1] == len(fig6_trace.t) and np.all(np.diff(ends) > 0)
