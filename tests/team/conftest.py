"""Shared set-up of the team tests: short runs of the built-in scenarios."""

from __future__ import annotations

import dataclasses

import pytest

from frontview.scenario import load_scenario


def _short(name: str, duration: float):
    sc = load_scenario(name)
    return dataclasses.replace(sc, sim=dataclasses.replace(sc.sim, duration=duration))


@pytest.fixture
def short():
    """``short(name, duration)``: a built-in scenario cut to ``duration`` seconds."""
    return _short
