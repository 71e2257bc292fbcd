"""What the plots share: camera colours, the world drawn with named doors, axis limits.

Every figure of a trace colours camera ``i`` (robot ``i`` of the trace) with
``camera_colors(M)[i]``, so a camera's path, its evaluation curve and its
marks in an animation match.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["ENTRANCE_COLOR", "EXIT_COLOR", "camera_colors", "data_limits", "draw_world",
           "world_limits"]

ENTRANCE_COLOR = "tab:green"
EXIT_COLOR = "tab:red"
DOOR_STYLE = {"fontsize": 7, "fontstyle": "italic", "color": "0.15"}


def camera_colors(n: int) -> list[Any]:
    """``n`` colours, one per camera: tab10 up to 10 cameras, tab20 up to 20, then cycled.

    Examples
    --------
    >>> len(camera_colors(3)), camera_colors(12)[0] == camera_colors(12)[0]
    (3, True)
    """
    import matplotlib

    name = "tab10" if n <= 10 else "tab20"
    cmap = matplotlib.colormaps[name]
    return [cmap(i % cmap.N) for i in range(n)]


def world_limits(world: Any, *, margin: float = 0.07) -> tuple[tuple[float, float],
                                                              tuple[float, float]]:
    """x and y limits cropped to the world, with ``margin`` (share of its size) for door names."""
    xmin, ymin, xmax, ymax = world.bounds
    pad = margin * max(xmax - xmin, ymax - ymin)
    return (xmin - pad, xmax + pad), (ymin - pad, ymax + pad)


def data_limits(points: np.ndarray, *, pad: float) -> tuple[tuple[float, float],
                                                            tuple[float, float]]:
    """x and y limits around the finite rows of ``points`` (shape (N, 2)), padded by ``pad``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.isfinite(pts).all(axis=1)]
    if not len(pts):
        return (-1.0, 1.0), (-1.0, 1.0)
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    return (float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1]))


def draw_world(world: Any, ax: Any, *, names: bool = True) -> list[Any]:
    """Draw S (:func:`frontview.world.drawing.draw_region`) and name its doors outside the walls.

    Door names are set apart from the labels of objects and cameras: small
    italic text in a white box, just outside the wall (turned along a
    vertical wall), saying whether the door is an entrance, an exit or both
    (``lobby (in/out)``).

    Returns
    -------
    list of Text
        The door names, empty with ``names=False``.
    """
    from ..world.drawing import draw_region

    draw_region(world, ax=ax, labels=False)
    if not names:
        return []
    doors: dict[tuple[str, bytes], dict[str, Any]] = {}
    for kind, portals in (("in", world.entrances), ("out", world.exits)):
        for p in portals:
            key = (p.name, np.round(np.asarray(p.segment, dtype=float), 6).tobytes())
            entry = doors.setdefault(key, {"portal": p, "kinds": []})
            entry["kinds"].append(kind)
    xmin, ymin, xmax, ymax = world.bounds
    gap = 0.015 * max(xmax - xmin, ymax - ymin)
    texts = []
    for (name, _), entry in doors.items():
        p = entry["portal"]
        inward = world.inward_normal(p)
        x, y = np.asarray(p.midpoint, dtype=float) - gap * inward
        vertical = abs(inward[0]) > abs(inward[1])
        if vertical:  # turned along the wall, so the margin it needs is one line high
            ha, va, rotation = ("right" if inward[0] > 0 else "left"), "center", 90
        else:
            ha, va, rotation = "center", ("top" if inward[1] > 0 else "bottom"), 0
        color = ENTRANCE_COLOR if entry["kinds"] == ["in"] else (
            EXIT_COLOR if entry["kinds"] == ["out"] else "0.3")
        texts.append(ax.text(
            x, y, f"{name} ({'/'.join(entry['kinds'])})", ha=ha, va=va,
            rotation=rotation,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": color, "lw": 0.6},
            zorder=6, **DOOR_STYLE,
        ))
    return texts
