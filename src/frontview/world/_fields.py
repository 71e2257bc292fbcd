"""Validation of plain scenario data shared by the world's parameter objects.

A field error is a :class:`~frontview.errors.ScenarioError` that also carries
the field's path, so :meth:`Region.from_mapping` can restate it under the key
path of the scenario file (``world.obstacles[2] ...``).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from .._validate import FloatArray
from ..errors import ScenarioError

#: Sides of the polygon that stands in for a circular obstacle in a scenario file.
CIRCLE_SIDES = 16


def _FieldError(path: str, detail: str, owner: str = "Region") -> ScenarioError:
    """A ScenarioError that remembers its field path (for :meth:`Region.from_mapping`)."""
    exc = ScenarioError(f"{owner}.{path} {detail}")
    exc.path = path  # type: ignore[attr-defined]
    exc.detail = detail  # type: ignore[attr-defined]
    return exc


def _field_path(exc: ScenarioError) -> tuple[str, str] | None:
    path, detail = getattr(exc, "path", None), getattr(exc, "detail", None)
    return None if path is None or detail is None else (str(path), str(detail))


def _ring(value: Any, path: str) -> FloatArray:
    """A polygon outline as an (N, 2) array without the closing repeat, or a _FieldError."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise _FieldError(path, f"must be a list of [x, y] points, got {value!r}") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise _FieldError(path, f"must have shape (N, 2) (a list of [x, y]), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise _FieldError(path, f"must be finite, got {arr.tolist()!r}")
    if len(arr) >= 2 and np.array_equal(arr[0], arr[-1]):
        arr = arr[:-1]
    if len(arr) < 3:
        raise _FieldError(path, f"needs at least 3 points, got {len(arr)}")
    if np.linalg.matrix_rank(arr - arr[0]) < 2:
        raise _FieldError(path, "has zero area (its points are collinear)")
    poly = Polygon(arr)
    if not poly.is_valid:
        reason = shapely.is_valid_reason(poly)
        raise _FieldError(path, f"is not a simple polygon: {reason}")
    arr.setflags(write=False)
    return arr


def _shape(item: Any, path: str) -> FloatArray | Any:
    """An obstacle entry of a scenario file: a point list, a rect or a circle."""
    if not isinstance(item, Mapping):
        return item  # a point list, checked by Region
    keys = set(item)
    if "rect" in keys and keys <= {"rect"}:
        try:
            xmin, ymin, xmax, ymax = (float(v) for v in item["rect"])
        except (TypeError, ValueError):
            xmin = ymin = xmax = ymax = math.nan
        if not (xmin < xmax and ymin < ymax):
            raise ScenarioError(
                f"{path}.rect must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, "
                f"got {item['rect']!r}"
            )
        return np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]])
    if "circle" in keys and keys <= {"circle", "sides"}:
        try:
            x, y, radius = (float(v) for v in item["circle"])
        except (TypeError, ValueError):
            x = y = radius = math.nan
        if not (math.isfinite(x) and math.isfinite(y) and radius > 0):
            raise ScenarioError(
                f"{path}.circle must be [x, y, radius] with radius > 0, got {item['circle']!r}"
            )
        sides = item.get("sides", CIRCLE_SIDES)
        if not isinstance(sides, int) or isinstance(sides, bool) or sides < 3:
            raise ScenarioError(f"{path}.sides must be an integer >= 3, got {sides!r}")
        ang = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
        return np.column_stack([x + radius * np.cos(ang), y + radius * np.sin(ang)])
    unknown = sorted(map(str, keys - {"rect", "circle", "sides"})) or sorted(map(str, keys))
    close = difflib.get_close_matches(unknown[0], ["rect", "circle", "sides"], n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise ScenarioError(
        f"{path} must be a list of [x, y], {{rect: [...]}} or {{circle: [x, y, r]}}, "
        f"got keys {sorted(map(str, keys))}{hint}"
    )
