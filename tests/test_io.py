"""Tests of the atomic writers."""

from __future__ import annotations

import json
import os
import stat

import pytest

from frontview._io import atomic_path, write_json


def test_write_json_roundtrip(tmp_path):
    path = tmp_path / "sub" / "a.json"
    write_json(path, {"x": 1})
    assert json.loads(path.read_text()) == {"x": 1}
    assert [p.name for p in path.parent.iterdir()] == ["a.json"]


def test_failure_leaves_previous_file_and_no_temporary(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("old")
    with pytest.raises(RuntimeError, match="boom"), atomic_path(path) as tmp:
        tmp.write_text("half")
        raise RuntimeError("boom")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


@pytest.mark.parametrize("umask, want", [(0o022, 0o644), (0o027, 0o640), (0o077, 0o600)])
def test_written_files_follow_the_umask(tmp_path, umask, want):
    # mkstemp creates 0600; an ordinary open() would give 0666 & ~umask (issue 17)
    old = os.umask(umask)
    try:
        write_json(tmp_path / "metrics.json", {"x": 1})
        with atomic_path(tmp_path / "trace.npz") as tmp, open(tmp, "wb") as fh:
            fh.write(b"data")
        plain = tmp_path / "plain.txt"
        plain.write_text("reference")
    finally:
        os.umask(old)
    for name in ("metrics.json", "trace.npz", "plain.txt"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == want, name
