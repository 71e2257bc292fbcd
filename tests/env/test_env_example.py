"""The example ``examples/env_policies.py`` runs and prints its table."""

from __future__ import annotations

import importlib.util
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "env_policies.py"


def test_example_prints_a_row_per_scene_and_controller(capsys):
    spec = importlib.util.spec_from_file_location("env_policies", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--seeds", "2", "--max-steps", "4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "mean evaluation" in lines[0] and len(lines) == 1 + 2 * 3
    for line in lines[1:]:
        assert line.split()[1] in ("random", "planner", "nearest") and "[" in line
