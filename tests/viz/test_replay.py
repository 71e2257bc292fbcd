"""The HTML replay's content (frontview.viz.replay); the browser test is test_browser.py."""

from __future__ import annotations

import base64
import json
import re

import numpy as np
import pytest

from frontview.viz import ReplayOptions, VizError, replay_data, replay_html, write_replay


def _decode(entry):
    raw = base64.b64decode(entry["b64"])
    return np.frombuffer(raw, dtype=np.dtype(entry["dtype"]).newbyteorder("<")).reshape(
        entry["shape"])


def test_data_round_trips_the_trace(fig6_trace):
    data = replay_data(fig6_trace)
    assert data["rows"] == list(range(len(fig6_trace.t)))
    robots = _decode(data["arrays"]["robots"])
    np.testing.assert_allclose(robots, fig6_trace.robots, rtol=1e-6, atol=1e-6)
    np.testing.assert_array_equal(_decode(data["arrays"]["observer"]), fig6_trace.observer)
    ev = _decode(data["arrays"]["camera_eval"])
    np.testing.assert_array_equal(np.isnan(ev), np.isnan(fig6_trace.camera_eval))
    assert data["spec"]["d_opt"] == pytest.approx(0.6) and data["threshold"] == 0.5
    assert data["world"] is None and len(data["plans"]) == len(fig6_trace.plan_times)


def test_page_is_self_contained(crowded_trace):
    page = replay_html(crowded_trace)
    assert "__FRONTVIEW" not in page
    assert "default-src 'none'" in page  # the page may not fetch anything
    # no reference to any other resource: the only URLs are the SVG namespace
    urls = set(re.findall(r"(?:https?:)?//[\w.-]+\.[a-z]{2,}[^\s\"')]*", page))
    assert urls <= {"http://www.w3.org/2000/svg"}, urls
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=\"(?!data:)", page)
    data = json.loads(re.search(r"const D = (\{.*?\});\n", page, re.S).group(1))
    assert data["world"]["obstacles"] and data["world"]["entrances"]


def test_large_traces_are_thinned(fig6_trace, tmp_path):
    options = ReplayOptions(max_samples=50)
    out = write_replay(fig6_trace, tmp_path / "r.html", options=options)
    assert out.samples <= 50 and out.stride > 1 and out.source_samples == len(fig6_trace.t)
    data = replay_data(fig6_trace, options=options)
    assert data["rows"][-1] == len(fig6_trace.t) - 1
    small = write_replay(fig6_trace, tmp_path / "s.html", options=ReplayOptions(max_values=2000))
    assert small.samples <= 2000 // (9 * 8 + 6 * 2 + 4) and small.bytes < out.bytes
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


@pytest.mark.parametrize("kwargs, match", [
    ({"max_samples": 1}, "max_samples must be an int >= 2"),
    ({"max_values": 10}, "max_values must be an int >= 1000"),
])
def test_options_are_checked(kwargs, match):
    with pytest.raises(VizError, match=match):
        ReplayOptions(**kwargs)
