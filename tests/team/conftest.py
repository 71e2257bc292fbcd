"""Shared set-up of the team tests: Zenoh on loopback only, short runs."""

from __future__ import annotations

import dataclasses

import pytest

from frontview.scenario import load_scenario


def zenoh_missing() -> bool:
    try:
        import zenoh  # noqa: F401
    except ImportError:
        return True
    return False


needs_zenoh = pytest.mark.skipif(zenoh_missing(), reason="needs the [team] extra (eclipse-zenoh)")


def short(name: str, duration: float):
    """A built-in scenario cut to ``duration`` seconds."""
    sc = load_scenario(name)
    return dataclasses.replace(sc, sim=dataclasses.replace(sc.sim, duration=duration))
