"""Drawing the world: walls, obstacles, doorways, viewsheds and paths on a matplotlib Axes.

Every function takes ``ax=None`` (a new figure then) and returns the Axes; none
calls ``plt.show()``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely

from .region import Region

__all__ = ["draw_paths", "draw_polygons", "draw_region"]


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def draw_polygons(geoms: Any, ax: Any = None, **style: Any) -> Any:
    """Fill shapely polygons (a geometry or a sequence of them) on ``ax``; holes stay empty."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    ax = _axes(ax)
    items = geoms if isinstance(geoms, Sequence) else [geoms]
    for geom in items:
        for poly in shapely.get_parts(geom):
            if poly.is_empty or poly.geom_type != "Polygon":
                continue
            rings = [np.asarray(poly.exterior.coords)]
            rings += [np.asarray(h.coords) for h in poly.interiors]
            verts = np.concatenate(rings)
            codes = np.concatenate([
                [MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 2) + [MplPath.CLOSEPOLY]
                for r in rings
            ])
            ax.add_patch(PathPatch(MplPath(verts, codes), **style))
    ax.autoscale_view()
    return ax


def draw_region(world: Region, ax: Any = None, *, labels: bool = True) -> Any:
    """Draw S: the free space, the obstacles, entrances (green) and exits (red).

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [4, 0], [4, 3], [0, 3]],
    ...               obstacles=[[[1, 1], [2, 1], [2, 2], [1, 2]]], exits={"e": [[4, 1], [4, 2]]})
    >>> ax = draw_region(room)
    >>> len(ax.patches), len(ax.lines)
    (2, 1)
    >>> import matplotlib.pyplot as plt
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    draw_polygons(world.free_space, ax, facecolor="#f4f4f4", edgecolor="black", linewidth=1.2)
    draw_polygons([shapely.Polygon(o) for o in world.obstacles], ax,
                  facecolor="#8a8a8a", edgecolor="black", linewidth=0.8)
    for portals, color in ((world.entrances, "tab:green"), (world.exits, "tab:red")):
        for p in portals:
            (x0, y0), (x1, y1) = p.segment
            ax.plot([x0, x1], [y0, y1], color=color, linewidth=4, solid_capstyle="butt")
            if labels:
                mx, my = p.midpoint + 0.3 * world.inward_normal(p)
                ax.annotate(p.name, (mx, my), ha="center", va="center", fontsize=8, color=color)
    ax.set_aspect("equal")
    return ax


def draw_paths(paths: Sequence[Any], ax: Any = None, **style: Any) -> Any:
    """Draw polylines (``Path`` objects or (n, 2) arrays) with their waypoints."""
    ax = _axes(ax)
    style = {"marker": ".", "linewidth": 1.0, **style}
    for path in paths:
        pts = np.asarray(getattr(path, "waypoints", path), dtype=float)
        ax.plot(pts[:, 0], pts[:, 1], **style)
    return ax
