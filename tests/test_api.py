"""Tests that police the public API (after python-control's docstrings_test)."""

from __future__ import annotations

import inspect

import pytest

import frontview

PUBLIC = [getattr(frontview, name) for name in frontview.__all__ if not name.startswith("_")]
CALLABLES = [obj for obj in PUBLIC if inspect.isfunction(obj) or inspect.isclass(obj)]


def test_all_names_exist():
    for name in frontview.__all__:
        assert hasattr(frontview, name), name


@pytest.mark.parametrize("obj", CALLABLES, ids=lambda o: o.__name__)
def test_public_objects_have_docstrings(obj):
    assert inspect.getdoc(obj), f"{obj.__name__} has no docstring"


@pytest.mark.parametrize(
    "func", [o for o in CALLABLES if inspect.isfunction(o)], ids=lambda o: o.__name__
)
def test_every_parameter_is_documented(func):
    doc = inspect.getdoc(func) or ""
    for name, param in inspect.signature(func).parameters.items():
        if param.kind in (param.VAR_POSITIONAL, param.VAR_KEYWORD):
            continue
        assert name in doc, f"{func.__name__}: parameter {name!r} is not documented"


@pytest.mark.parametrize(
    "func", [o for o in CALLABLES if inspect.isfunction(o)], ids=lambda o: o.__name__
)
def test_options_are_keyword_only(func):
    # data positional, options keyword-only (STYLE.md habit 2): any parameter with a
    # default must be keyword-only
    for name, param in inspect.signature(func).parameters.items():
        if param.default is not param.empty:
            assert param.kind is param.KEYWORD_ONLY, f"{func.__name__}: {name} is positional"
