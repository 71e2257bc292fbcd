"""Shared helpers of the environment tests: shortened built-in scenarios, tiny batteries."""

from __future__ import annotations

import dataclasses

import pytest

from frontview.dynamics.battery import Battery
from frontview.scenario import Scenario, load_scenario

pytest.importorskip("pettingzoo")
pytest.importorskip("gymnasium")

#: durations (s) that keep the world scenarios' API tests quick; the paper's run in full
SHORT = {"paper-fig4": None, "paper-fig6": None, "office": 12.0, "crowded": 4.0}


def shortened(name: str, duration: float | None = None) -> Scenario:
    """The built-in ``name``, its duration cut to ``duration`` (None: unchanged)."""
    sc = load_scenario(name)
    if duration is None:
        return sc
    return dataclasses.replace(sc, sim=dataclasses.replace(sc.sim, duration=duration))


def with_batteries(sc: Scenario, capacities: dict[int, float]) -> Scenario:
    """``sc`` with the batteries of chosen robots (by index) replaced by tiny ones."""
    robots = list(sc.robots)
    for i, cap in capacities.items():
        robots[i] = dataclasses.replace(robots[i], battery=Battery(capacity=cap))
    return dataclasses.replace(sc, robots=tuple(robots))


@pytest.fixture(name="shortened")
def _shortened_fixture():
    """:func:`shortened`, for the tests."""
    return shortened


@pytest.fixture(name="with_batteries")
def _with_batteries_fixture():
    """:func:`with_batteries`, for the tests."""
    return with_batteries


@pytest.fixture(params=list(SHORT))
def scenario(request: pytest.FixtureRequest) -> Scenario:
    """Each scenario of the issue's acceptance list, shortened where it is slow."""
    return shortened(request.param, SHORT[request.param])
