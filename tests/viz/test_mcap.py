"""MCAP export read back with the mcap reader (frontview.viz.mcap)."""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pytest

pytest.importorskip("foxglove")
from mcap.decoder import DecoderFactory as _Base
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from frontview.viz.mcap import McapOptions, export_mcap


class _Json(_Base):
    def decoder_for(self, message_encoding, schema):
        return json.loads if message_encoding == "json" else None


def _read(path):
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory(), _Json()])
        summary = reader.get_summary()
        schemas = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        out = []
        for _schema, channel, message, decoded in reader.iter_decoded_messages(
                log_time_order=True):
            out.append((channel.topic, message.log_time, decoded))
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    return schemas, out, meta


def test_fig6_read_back(fig6_trace, tmp_path):
    info = export_mcap(fig6_trace, tmp_path / "fig6.mcap")
    n, p = len(fig6_trace.t), len(fig6_trace.plan_times)
    assert (info.samples, info.plans) == (n, p)
    schemas, messages, meta = _read(info.path)
    assert schemas == {"/frontview/world": "foxglove.SceneUpdate",
                       "/frontview/scene": "foxglove.SceneUpdate",
                       "/tf": "foxglove.FrameTransforms",
                       "/frontview/evaluation": "frontview.Evaluation",
                       "/frontview/plan": "frontview.Plan"}
    counts = Counter(topic for topic, _, _ in messages)
    assert counts == {"/frontview/world": 1, "/frontview/scene": n, "/tf": n,
                      "/frontview/evaluation": n, "/frontview/plan": p}
    scene = [(t, m) for topic, t, m in messages if topic == "/frontview/scene"]
    np.testing.assert_array_equal([t for t, _ in scene], np.round(fig6_trace.t * 1e9))
    row = int(np.argmin(np.abs(fig6_trace.t - 6.0)))
    _, update = scene[row]
    entities = {e.id: e for e in update.entities}
    for i, (x, y, heading, _pan) in enumerate(fig6_trace.robots[row]):
        pos = entities[f"robot/{i}"].cylinders[0].pose.position
        assert (pos.x, pos.y) == pytest.approx((x, y))
        q = entities[f"robot/{i}"].arrows[0].pose.orientation
        assert 2 * np.arctan2(q.z, q.w) == pytest.approx(np.angle(np.exp(1j * heading)))
    assert {"observe/0", "observe/1", "goal/0", "goal/5"} <= set(entities)
    assert update.deletions[0].type == 1  # ALL: absent objects disappear
    tf = [m for topic, _, m in messages if topic == "/tf"][row]
    frames = {f.child_frame_id: f for f in tf.transforms}
    assert frames["target_1"].translation.x == pytest.approx(fig6_trace.targets[row, 1, 0])
    ev = [m for topic, _, m in messages if topic == "/frontview/evaluation"][row]
    for i, cam in enumerate(ev["cameras"]):
        want = fig6_trace.camera_eval[row, i]
        assert cam["evaluation"] is None if np.isnan(want) else cam["evaluation"] == pytest.approx(
            want)
    plans = [m for topic, _, m in messages if topic == "/frontview/plan"]
    at = next(m for m in plans if m["t"] == pytest.approx(5.5))
    assert sorted(g["robot"] for g in at["groups"]) == [0, 5]
    assert json.loads(meta["frontview"]["spec"])["d_opt"] == pytest.approx(0.6)


def test_region_and_thinning(crowded_trace, tmp_path):
    info = export_mcap(crowded_trace, tmp_path / "c.mcap", options=McapOptions(every=10))
    _, messages, _ = _read(info.path)
    world = next(m for topic, _, m in messages if topic == "/frontview/world")
    ids = {e.id for e in world.entities}
    assert {"world/boundary", "world/obstacle/0", "world/door/0", "world/door/1"} == ids
    assert info.samples == len(range(0, len(crowded_trace.t), 10)) + (
        (len(crowded_trace.t) - 1) % 10 != 0)


def test_bad_options():
    from frontview.viz import VizError

    with pytest.raises(VizError, match="every must be an int >= 1"):
        McapOptions(every=0)
