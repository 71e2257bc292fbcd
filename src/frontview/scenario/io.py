"""Loading scenarios from YAML files or the built-ins shipped inside the package."""

from __future__ import annotations

import difflib
import os
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..errors import ScenarioError
from ._reader import UniqueKeyLoader
from .schema import Scenario, parse_scenario

__all__ = ["builtin_names", "builtin_text", "load_scenario", "parse_yaml"]

_BUILTIN = "builtin"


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
    """Parse YAML text, rejecting duplicate keys; errors name ``file``."""
    try:
        return yaml.load(text, Loader=UniqueKeyLoader)
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{file}: invalid YAML: {exc}") from None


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
        text = path.read_text(encoding="utf-8")
        data = parse_yaml(text, file=str(path))
        return parse_scenario(data, file=str(path), default_name=path.stem)
    name = os.fspath(name_or_path)
    if name.endswith((".yaml", ".yml")) or os.sep in name:
        raise FileNotFoundError(f"no scenario file {name!r}")
    text = builtin_text(name)
    file = f"{name}.yaml"
    return parse_scenario(parse_yaml(text, file=file), file=file, source=f"builtin:{name}",
                          default_name=name)
