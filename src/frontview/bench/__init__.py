"""Benchmarks behind ``frontview bench`` and the scripts in ``benchmarks/``.

Each module has ``run(quick: bool = False) -> list[dict]``; a row names its
``suite`` and ``kind`` and gives medians over repeats (wall and CPU time), with a
naive reference measured in the same run where one exists, fitted growth
exponents, and the targets of issue 7 on the rows they concern (``meets_target``).
Speed targets live here, never in timed unit tests.

* ``evaluation``: camera-target pairs per second of eq. (3);
* ``placement``: ``optimal_position`` against the dense grid, batched placement;
* ``planning``: one planning step for (K, M) up to (500, 1000), growth in K and M;
* ``sim``: simulator robot-steps per second for M = 10, 100, 1000, memory per step;
* ``visibility``: occlusion-aware scoring of 10^5 points against 20 obstacles;
* ``navigation``: roadmap paths, reciprocal avoidance, crowded swaps (collisions counted);
* ``localization``: the eq. (6) fix and the fault-tolerant fix for many robots.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from ..errors import ParameterError

__all__ = ["SUITES", "load"]

#: suite name -> module under frontview.bench
SUITES: dict[str, str] = {
    "evaluation": "evaluation",
    "placement": "placement",
    "planning": "planning",
    "sim": "sim",
    "visibility": "visibility",
    "navigation": "navigation",
    "localization": "localization",
    "env": "env",
    "pipeline": "pipeline",
}


def load(name: str) -> Callable[..., list[dict]]:
    """The ``run`` function of the benchmark suite ``name``."""
    if name not in SUITES:
        raise ParameterError(f"unknown benchmark suite {name!r}; choose from {sorted(SUITES)}")
    module = importlib.import_module(f".{SUITES[name]}", __name__)
    run: Callable[..., list[dict]] = module.run
    return run
