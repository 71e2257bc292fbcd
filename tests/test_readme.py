"""Every ```python block of README.md runs, each on its own (a newcomer copies one at a time)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def python_blocks(text: str) -> list[tuple[int, str]]:
    """``(line number, code)`` of every fenced ```python block of ``text``."""
    return [(text[: m.start()].count("\n") + 1, m.group(1)) for m in BLOCK.finditer(text)]


def test_the_readme_has_python_blocks():
    assert len(python_blocks(README.read_text(encoding="utf-8"))) >= 3
    assert python_blocks("x\n```python\na = 1\n```\n") == [(2, "a = 1\n")]


@pytest.mark.parametrize(
    ("line", "code"), python_blocks(README.read_text(encoding="utf-8")),
    ids=lambda v: f"line{v}" if isinstance(v, int) else "",
)
def test_readme_block_runs_on_its_own(line, code, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)  # blocks may write files (trace.npz)
    exec(compile(code, f"README.md:{line}", "exec"), {"__name__": "__readme__"})
