"""Entrances and exits of the region S: named segments on its outer boundary."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..errors import ScenarioError
from ._fields import _field_path, _FieldError

__all__ = ["Portal"]


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class Portal:
    """A named entrance or exit of S: a segment lying on the outer boundary.

    Parameters
    ----------
    name : str
        Name the scenario file and the trace use (non-empty).
    segment : array_like, shape (2, 2)
        The doorway's two end points ``[[x0, y0], [x1, y1]]``, metres.

    Examples
    --------
    >>> door = Portal(name="north", segment=[[4.0, 10.0], [6.0, 10.0]])
    >>> door.length, door.midpoint.tolist()
    (2.0, [5.0, 10.0])
    >>> Portal(name="", segment=[[0, 0], [1, 0]])
    Traceback (most recent call last):
    ...
    frontview.errors.ScenarioError: Portal.name must be a non-empty string, got ''
    """

    name: str
    segment: FloatArray

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise _FieldError("name", f"must be a non-empty string, got {self.name!r}", "Portal")
        try:
            seg = np.array(self.segment, dtype=np.float64)
        except (TypeError, ValueError):
            raise _FieldError(
                "segment", f"must be [[x0, y0], [x1, y1]], got {self.segment!r}", "Portal"
            ) from None
        if seg.shape != (2, 2) or not np.all(np.isfinite(seg)):
            raise _FieldError(
                "segment", f"must be two finite points [[x0, y0], [x1, y1]], got {seg.tolist()!r}",
                "Portal",
            )
        if not np.hypot(*(seg[1] - seg[0])) > 0.0:
            raise _FieldError("segment", f"has zero length, got {seg.tolist()!r}", "Portal")
        seg.setflags(write=False)
        object.__setattr__(self, "segment", seg)

    @property
    def length(self) -> float:
        """Width of the doorway, metres."""
        return float(np.hypot(*(self.segment[1] - self.segment[0])))

    @property
    def midpoint(self) -> FloatArray:
        """Centre of the doorway, shape (2,)."""
        return 0.5 * (self.segment[0] + self.segment[1])

    def __repr__(self) -> str:
        (x0, y0), (x1, y1) = self.segment
        return f"Portal(name={self.name!r}, segment=(({x0:g}, {y0:g}), ({x1:g}, {y1:g})))"


def _portals(value: Any, path: str) -> tuple[Portal, ...]:
    """Entrances or exits from a mapping ``name -> segment`` or a sequence of Portal."""
    if isinstance(value, Mapping):
        items = []
        for name, seg in value.items():
            try:
                items.append(Portal(name=name, segment=seg))
            except ScenarioError as exc:
                where = _field_path(exc)
                detail = where[1] if where else str(exc)
                raise _FieldError(f"{path}[{name!r}]", detail) from None
        return tuple(items)
    if isinstance(value, Portal):
        value = (value,)
    if not isinstance(value, Sequence) or not all(isinstance(p, Portal) for p in value):
        raise _FieldError(path, f"must map names to [[x0, y0], [x1, y1]], got {value!r}")
    names = [p.name for p in value]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise _FieldError(path, f"has duplicate names {dup}")
    return tuple(value)
