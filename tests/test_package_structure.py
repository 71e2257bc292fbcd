"""The package's structure: cheap imports, configuration free of the runtime, no import cycles."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "src" / "frontview"


def _loaded(statement: str) -> list[str]:
    out = subprocess.run([sys.executable, "-X", "importtime", "-c", statement],
                         capture_output=True, text=True, check=True)
    return [line.rsplit("|", 1)[-1].strip() for line in out.stderr.splitlines()
            if line.startswith("import time:")]


def test_reading_scenarios_loads_no_simulation_module():
    mods = _loaded("import frontview.scenario; frontview.scenario.load_scenario('office')")
    sim = [m for m in mods if m == "frontview.sim" or m.startswith("frontview.sim.")]
    assert sim == []
    assert "frontview.scenario.build" not in mods


def test_import_frontview_loads_only_the_package_root():
    mods = _loaded("import frontview")
    ours = sorted(m for m in mods if m.startswith("frontview"))
    assert ours == ["frontview"]
    assert "scipy" not in mods and "matplotlib" not in mods


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _top_level_imports(path: Path, name: str) -> set[str]:
    """Modules imported at import time (not inside functions or TYPE_CHECKING blocks)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("frontview"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.startswith("frontview"):
                out.add(mod)
                out.update(f"{mod}.{a.name}" for a in node.names)
    return out


def test_no_import_cycles_between_modules():
    files = {_module_name(p): p for p in ROOT.rglob("*.py")}
    graph = {name: {m for m in _top_level_imports(path, name) if m in files and m != name}
             for name, path in files.items()}
    # a module importing its own package's __init__ (or a parent's) is not a cycle of code
    for name in graph:
        graph[name] = {m for m in graph[name] if not name.startswith(m + ".")}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert cycles == []


def test_top_level_help_imports_no_command_module():
    mods = _loaded("import contextlib, io\nfrom frontview.cli import main\n"
                   "with contextlib.redirect_stdout(io.StringIO()):\n"
                   "    try:\n        main(['--help'])\n    except SystemExit:\n        pass")
    assert [m for m in mods if m.startswith("frontview.commands")] == []
    assert "scipy" not in mods and "matplotlib" not in mods and "numpy" not in mods


def test_every_command_has_a_summary_for_the_top_level_help():
    from frontview.cli import COMMANDS, SUMMARIES

    assert set(COMMANDS) == set(SUMMARIES)
