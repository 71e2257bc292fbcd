"""The compiled navigation kernels when numba is installed (the ``fast`` extra), else None.

numba is imported on the first call of :func:`load` (when a navigator first
steps), never at ``import frontview``, so the CLI starts as fast without it.
The kernels are compiled with ``cache=True``: the first run on a machine
compiles them (a few seconds), later runs load them from numba's cache.
Setting ``FRONTVIEW_NUMBA=0`` in the environment (read once, at the first
call), or :func:`use_kernels` (False), selects the numpy code, which gives the
same answers.
"""

from __future__ import annotations

import os
from types import ModuleType

__all__ = ["load", "use_kernels"]

_state: dict[str, ModuleType | bool | None] = {"module": None, "tried": False, "enabled": True}


def use_kernels(enabled: bool) -> bool:
    """Turn the compiled kernels on or off for this process; returns the previous setting."""
    before = bool(_state["enabled"])
    _state["enabled"] = bool(enabled)
    return before


def load() -> ModuleType | None:
    """The kernel module, or None (numba missing or broken, or kernels turned off)."""
    if not _state["enabled"]:
        return None
    if not _state["tried"]:
        _state["tried"] = True
        if os.environ.get("FRONTVIEW_NUMBA", "1") == "0":
            return None  # module stays None: numpy for the rest of the process
        try:
            import numba  # noqa: F401

            from . import _numba_kernels
        except ImportError:  # no numba (or one that does not fit this numpy): numpy it is
            _numba_kernels = None  # type: ignore[assignment]
        _state["module"] = _numba_kernels
    module = _state["module"]
    return module if isinstance(module, ModuleType) else None
