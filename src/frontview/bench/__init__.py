"""Benchmarks behind ``frontview bench`` and the scripts in ``benchmarks/``.

Each module has ``run(quick: bool = False) -> list[dict]``; a row names the case
and gives medians over repeats, with a naive reference measured in the same run
where one exists. Speed targets live here, never in timed unit tests.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

__all__ = ["SUITES", "load"]

#: suite name -> module under frontview.bench
SUITES: dict[str, str] = {
    "evaluation": "evaluation",
    "placement": "placement",
}


def load(name: str) -> Callable[..., list[dict]]:
    """The ``run`` function of the benchmark suite ``name``."""
    if name not in SUITES:
        raise ValueError(f"unknown benchmark suite {name!r}; choose from {sorted(SUITES)}")
    module = importlib.import_module(f".{SUITES[name]}", __name__)
    return module.run  # type: ignore[no-any-return]
