"""Fuzzed scenario files (issue 18, part 6): mutations of the built-in YAML files must parse
or fail with one line naming the file (and the key path), never with a traceback.

Parsing only (``load_scenario``), no simulation. The long run is ``benchmarks/fuzz.py``.
"""

from __future__ import annotations

import importlib.util
import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from frontview.errors import ScenarioError
from frontview.scenario import load_scenario

_SPEC = importlib.util.spec_from_file_location(
    "frontview_fuzz", Path(__file__).parents[2] / "benchmarks" / "fuzz.py"
)
fuzz = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(fuzz)
DOCS = fuzz._builtin_docs()


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**32 - 1))
def test_every_mutated_builtin_parses_or_fails_cleanly(tmp_path, seed):
    raw = fuzz.scenario_text(random.Random(seed), DOCS)
    status, detail = fuzz.run_scenario_file(raw, tmp_path)
    assert status in ("run", "clean"), f"{status} for {raw[:300]!r}:\n{detail}"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (b"name: a\nname: b\n", r"invalid YAML: line 2 column 1: duplicate key 'name'"),
        (b"a: &x [1]\nb: *x\n", r"invalid YAML: line 2 column 4: aliases are not allowed \(\*x\)"),
        (b"a: " + b"[" * 50 + b"]" * 50 + b"\n", r"nested deeper than 32 levels"),
        (b"seed: " + b"9" * 40 + b"\n", r"an integer of 40 digits is too large \(at most 18\)"),
        (b"seed: 1e400\n", r"the number 1e400 is beyond the floating-point range"),
        (b"name: caf\xe9\n", r"not UTF-8 text \(byte 0xe9 on line 1\)"),
    ],
)
def test_strict_reader_errors(tmp_path, text, match):
    path = tmp_path / "s.yaml"
    path.write_bytes(text)
    with pytest.raises(ScenarioError, match=match) as info:
        load_scenario(path)
    assert str(info.value).startswith(str(path)) and "\n" not in str(info.value)


@pytest.mark.parametrize("form", ["1_000", "12:30:00", "0x10", "0o17", "yes", "2024-01-02"])
def test_yaml_1_1_number_forms_are_strings(form):
    from frontview.scenario import parse_yaml

    assert parse_yaml(f"a: {form}\n", file="f.yaml") == {"a": form}  # the schema then rejects them
    assert parse_yaml("a: 017\nb: 1e3\nc: .inf\n", file="f.yaml") == {"a": 17, "b": 1000.0,
                                                                     "c": float("inf")}


def test_oversized_file_is_refused(tmp_path, monkeypatch):
    import frontview.scenario.io as sio

    monkeypatch.setattr(sio, "MAX_FILE_BYTES", 100)
    path = tmp_path / "big.yaml"
    path.write_text("name: x\n" * 50)
    with pytest.raises(ScenarioError, match=r"big.yaml: larger than the limit of 100 bytes"):
        load_scenario(path)


def test_an_empty_obstacle_mapping_is_a_clean_error():
    from frontview.world.region import Region

    with pytest.raises(ScenarioError, match=r"world.obstacles\[0\] is an empty mapping"):
        Region.from_mapping({"boundary": [[0, 0], [4, 0], [4, 4]], "obstacles": [{}]},
                            where="world")
