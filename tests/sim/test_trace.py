"""Trace: .npz round trip, validation, atomic save."""

from __future__ import annotations

import json

import numpy as np
import pytest

from frontview.evaluation import ViewSpec
from frontview.sim import TRACE_ARRAYS, Trace
from frontview.sim.trace import _example_trace

SPEC = ViewSpec(2.0, 0.4)  # the spec of _example_trace


def test_save_load_round_trip(tmp_path):
    trace = _example_trace()
    trace.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    assert back.equals(trace)
    # the threshold is a typed field now; the file's meta_json still carries it
    assert back.meta == {"name": "example"} and back.threshold == 0.5
    with np.load(tmp_path / "t.npz") as data:
        assert json.loads(str(data["meta_json"]))["threshold"] == 0.5
    assert back.observer.dtype == trace.observer.dtype


def test_save_keeps_the_given_name_without_npz_suffix(tmp_path):
    _example_trace().save(tmp_path / "trace.data")
    assert (tmp_path / "trace.data").exists() and not (tmp_path / "trace.data.npz").exists()
    assert Trace.load(tmp_path / "trace.data").equals(_example_trace())


def test_failed_save_leaves_the_old_file(tmp_path):
    path = tmp_path / "t.npz"
    _example_trace().save(path)
    before = path.read_bytes()
    bad = Trace(**_example_trace().arrays(), spec=SPEC, meta={"oops": object()})
    with pytest.raises(TypeError):
        bad.save(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.npz"]


def test_load_rejects_other_npz(tmp_path):
    np.savez(tmp_path / "x.npz", t=np.zeros(2))
    with pytest.raises(ValueError, match=r"is not a frontview trace: missing \['robots'"):
        Trace.load(tmp_path / "x.npz")


def test_sample_counts_must_agree():
    arrays = _example_trace().arrays()
    arrays["energy"] = np.zeros((3, 1))
    with pytest.raises(
        ValueError, match=r"Trace.energy must be an array with 2 samples, got shape \(3, 1\)"
    ):
        Trace(**arrays, spec=SPEC)


def test_equals_detects_differences_and_repr():
    a = _example_trace()
    arrays = a.arrays()
    arrays["camera_eval"] = arrays["camera_eval"] * 0.5
    assert not a.equals(Trace(**arrays, spec=SPEC, meta=a.meta))
    assert not a.equals(Trace(**a.arrays(), spec=SPEC, meta={"name": "other"}))
    assert a.same_arrays(Trace(**a.arrays(), spec=SPEC, meta={"name": "other"}))
    assert repr(a) == "Trace(name='example', samples=2, t=0..0.1 s, robots=1, targets=1)"
    # the tracking arrays (gospa, target_track, tracks_confirmed) exist only with a tracker
    assert set(a.arrays()) == set(TRACE_ARRAYS) - {"gospa", "target_track", "tracks_confirmed"}
    assert (a.n_robots, a.n_targets, len(a), a.threshold) == (1, 1, 2, 0.5)
