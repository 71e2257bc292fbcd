"""Traces for the viewer tests: short runs of the built-in scenarios, and the system Chromium."""

from __future__ import annotations

import os
import shutil

import pytest
import yaml


def short_run(name: str, duration: float, **overrides):
    """Simulate built-in ``name`` for ``duration`` s (seed 0)."""
    from frontview.scenario import builtin_text, parse_scenario, simulate

    data = yaml.safe_load(builtin_text(name))
    data["sim"]["duration"] = duration
    data.update(overrides)
    return simulate(parse_scenario(data, file=f"{name}.yaml"), seed=0)


@pytest.fixture(scope="session")
def fig6_trace():
    """paper-fig6 for 8 s: the handoff at 5.5 s is in it."""
    return short_run("paper-fig6", 8.0)


@pytest.fixture(scope="session")
def crowded_trace():
    """crowded for 6 s: a region with a pillar and doors, visitors coming in."""
    return short_run("crowded", 6.0)


@pytest.fixture(scope="session")
def chromium():
    """Path of the system Chromium. CI (root) installs it in `make`; never skipped as root."""
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        pytest.fail("chromium is missing: `make .venv/.installed` installs it with apt-get")
    pytest.skip("chromium is not installed and we are not root to install it")
