"""Tests of the shared strategy registry."""

from __future__ import annotations

import pytest

from frontview._registry import Registry
from frontview.errors import PlanningError


def _family():
    reg: Registry[object] = Registry("widget", error=PlanningError)

    @reg.register
    class Alpha:
        name = "alpha"

        def __init__(self, size=1):
            self.size = size

    return reg, Alpha


def test_register_lookup_make():
    reg, alpha = _family()
    assert reg.lookup("alpha") is alpha
    assert reg.make("alpha", size=3).size == 3
    assert list(reg) == ["alpha"] and len(reg) == 1 and "alpha" in reg
    assert dict(reg) == {"alpha": alpha}
    assert reg.register(alpha) is alpha  # registering the same class again is harmless


def test_unknown_name_suggests_and_lists():
    reg, _ = _family()
    with pytest.raises(PlanningError, match=r"unknown widget 'alpah'; did you mean 'alpha'\? "
                                            r"\(choose from alpha\)"):
        reg.make("alpah")
    with pytest.raises(KeyError):
        reg["alpah"]


def test_registration_errors():
    reg, _ = _family()

    class Nameless:
        name = ""

    class Clash:
        name = "alpha"

    with pytest.raises(ValueError, match="needs a non-empty class attribute 'name'"):
        reg.register(Nameless)
    with pytest.raises(ValueError, match="a widget named 'alpha' is already registered"):
        reg.register(Clash)
