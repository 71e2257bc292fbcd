"""Loading scenarios from YAML files or the built-ins shipped inside the package."""

from __future__ import annotations

import difflib
import os
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..errors import ScenarioError
from ._reader import StrictLoader
from .schema import Scenario, parse_scenario

__all__ = ["MAX_FILE_BYTES", "builtin_names", "builtin_text", "load_scenario", "parse_yaml",
           "read_text"]

_BUILTIN = "builtin"

MAX_FILE_BYTES = 4 * 1024 * 1024
"""Largest scenario file read (4 MiB; the built-ins are under 10 kB)."""


def _builtin_dir() -> Any:
    return resources.files(__package__).joinpath(_BUILTIN)


def builtin_names() -> list[str]:
    """Names of the built-in scenarios (``paper-fig4``, ``paper-fig6``, ...), sorted.

    Examples
    --------
    >>> "paper-fig4" in builtin_names()
    True
    """
    return sorted(
        entry.name[: -len(".yaml")]
        for entry in _builtin_dir().iterdir()
        if entry.name.endswith(".yaml")
    )


def builtin_text(name: str) -> str:
    """The YAML text of built-in scenario ``name``."""
    if name not in builtin_names():
        close = difflib.get_close_matches(name, builtin_names(), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ScenarioError(
            f"unknown scenario {name!r}{hint} (built-ins: {', '.join(builtin_names())}; "
            "or give the path of a YAML file)"
        )
    return str(_builtin_dir().joinpath(f"{name}.yaml").read_text(encoding="utf-8"))


def parse_yaml(text: str, *, file: str) -> Any:
    """Parse YAML text with :class:`~frontview.scenario._reader.StrictLoader`.

    YAML 1.2 core-schema scalars (no ``1_000``, ``12:30:00``, ``0x10``, ``yes``),
    no duplicate keys, no aliases, at most 32 levels deep. Errors are one line
    naming ``file``, the line and the column.
    """
    if len(text) > MAX_FILE_BYTES:
        raise ScenarioError(f"{file}: larger than the limit of {MAX_FILE_BYTES} bytes")
    try:
        return yaml.load(text, Loader=StrictLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1} column {mark.column + 1}: " if mark else ""
        problem = " ".join(str(exc.problem or exc.context or "syntax error").split())
        if exc.context and exc.problem:
            problem += f" ({' '.join(str(exc.context).split())})"
        raise ScenarioError(f"{file}: invalid YAML: {where}{problem}") from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{file}: invalid YAML: {' '.join(str(exc).split())}") from None
    except RecursionError:  # pragma: no cover - the depth limit comes first
        raise ScenarioError(f"{file}: invalid YAML: nested too deep") from None


def read_text(path: str | os.PathLike[str]) -> str:
    """A scenario file's text: at most :data:`MAX_FILE_BYTES`, UTF-8, errors naming the file."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            if os.fstat(fh.fileno()).st_size > MAX_FILE_BYTES:
                raise ScenarioError(f"{p}: larger than the limit of {MAX_FILE_BYTES} bytes")
            raw = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ScenarioError(f"{p}: cannot read: {exc.strerror}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise ScenarioError(f"{p}: larger than the limit of {MAX_FILE_BYTES} bytes")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ScenarioError(
            f"{p}: not UTF-8 text (byte 0x{raw[exc.start]:02x} on line {line})"
        ) from None


def load_scenario(name_or_path: str | os.PathLike[str]) -> Scenario:
    """A :class:`Scenario` from a built-in name or a YAML file path.

    A string that names an existing file is read as a file; otherwise it must
    be a built-in name (see :func:`builtin_names`).

    Parameters
    ----------
    name_or_path : str or path
        A built-in scenario name (``frontview scenarios`` lists them) or a YAML file.

    Raises
    ------
    ScenarioError
        For an unknown name or an invalid file (naming file and key path).

    Examples
    --------
    >>> load_scenario("paper-fig4")
    Scenario(name='paper-fig4', robots=2, targets=2, duration=12 s)
    """
    path = Path(name_or_path)
    if path.is_file():
        text = read_text(path)
        data = parse_yaml(text, file=str(path))
        return parse_scenario(data, file=str(path), default_name=path.stem)
    name = os.fspath(name_or_path)
    if name.endswith((".yaml", ".yml")) or os.sep in name:
        raise FileNotFoundError(f"no scenario file {name!r}")
    text = builtin_text(name)
    file = f"{name}.yaml"
    return parse_scenario(parse_yaml(text, file=file), file=file, source=f"builtin:{name}",
                          default_name=name)
