"""Trajectory plots in the style of Figs. 4 and 6 of the paper.

Target paths are big circles with a facing mark at every planning step, the
single-camera optimum (eq. 4 with eq. 5 for all targets) is a series of small
circles, and each camera's path starts from a square mark. Cameras and
objects are labelled from 1 (camera 1 is robot 0 of the trace). A run in a
world is drawn over its region (:func:`frontview.world.drawing.draw_region`):
walls, obstacles, entrances (green) and exits (red); a target that comes and
goes is drawn only while it is present.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle

from ..sim.trace import Trace

__all__ = ["mark_indices", "plot_trajectories"]


def mark_indices(trace: Trace, every: float | None = None, *, max_marks: int = 15) -> np.ndarray:
    """Sample indices at which to draw marks.

    By default every planning step, thinned to every n-th step so that at most
    ``max_marks`` remain; with ``every``, every ``every`` seconds.
    """
    if every is None:
        times = trace.plan_times if trace.plan_times.size else trace.t[:1]
        times = times[:: max(1, -(-len(times) // max_marks))]
    else:
        if not every > 0:
            raise ValueError(f"every must be > 0, got {every!r}")
        times = np.arange(trace.t[0], trace.t[-1] + 1e-9, every)
    idx = np.searchsorted(trace.t, times - 1e-9)
    return np.unique(np.clip(idx, 0, len(trace) - 1))


def plot_trajectories(
    trace: Trace,
    *,
    ax: Axes | None = None,
    every: float | None = None,
    circle_radius: float | None = None,
    title: str | None = None,
) -> dict[str, Any]:
    """Draw target paths, the single-camera optimum and camera paths (Figs. 4 and 6).

    Parameters
    ----------
    trace : Trace
    ax : matplotlib Axes, optional
        Drawn into; a new figure otherwise.
    every : float, optional
        Seconds between marks; default every planning step.
    circle_radius : float, optional
        Radius of the target circles, m; default ``d_opt / 20``.
    title : str, optional

    Returns
    -------
    dict
        Artists: ``"ax"``, ``"targets"`` (list of PatchCollection, one per target),
        ``"facing"`` (LineCollection), ``"single_camera"`` (Line2D or None),
        ``"cameras"`` (list of Line2D), ``"starts"`` (list of Line2D), ``"world"``
        (the Axes the region was drawn on, or None without a world).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(9, 6))
    world = trace.world
    drawn = None
    if world is not None:
        from ..world.drawing import draw_region

        drawn = draw_region(world, ax=ax)
    idx = mark_indices(trace, every)
    d_opt = float(trace.meta.get("spec", {}).get("d_opt", 1.0))
    radius = d_opt / 20.0 if circle_radius is None else circle_radius
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    target_circles = []
    segments: list[np.ndarray] = []
    present = trace.present
    for k in range(trace.n_targets):
        here = idx[present[idx, k]]
        if here.size == 0:  # came and went between two marks: draw where it was once
            here = np.flatnonzero(present[:, k])[:1]
        pts = trace.targets[here, k]
        circles = PatchCollection(
            [Circle((float(x), float(y)), radius) for x, y in pts[:, :2]],
            facecolors="none", edgecolors="0.25", linewidths=1.1,
            label="objects" if k == 0 else None,
        )
        ax.add_collection(circles)
        target_circles.append(circles)
        tips = pts[:, :2] + radius * np.column_stack([np.cos(pts[:, 2]), np.sin(pts[:, 2])])
        segments.extend(np.stack([pts[:, :2], tips], axis=1))
        if len(pts):
            ax.annotate(f"Object {k + 1}", pts[0, :2], textcoords="offset points",
                        xytext=(-12, -24), fontsize=9, color="0.25")
    facing = LineCollection(segments, colors="0.25", linewidths=1.2)
    ax.add_collection(facing)

    single = None
    best = trace.single_camera_goal[idx]
    ok = ~np.isnan(best[:, 0])
    if ok.any():
        (single,) = ax.plot(best[ok, 0], best[ok, 1], "o", ms=4, mfc="none", mec="tab:gray",
                            label="single-camera optimum")

    camera_lines, starts = [], []
    for i in range(trace.n_robots):
        color = colors[i % len(colors)]
        path = trace.robots[:, i, :2]
        (line,) = ax.plot(path[:, 0], path[:, 1], "-", color=color, lw=1.6,
                          label=f"camera {i + 1}")
        (start,) = ax.plot(path[0, 0], path[0, 1], "s", ms=9, mfc="none", mec=color, mew=1.6)
        ax.annotate(f"{i + 1}", path[0], textcoords="offset points", xytext=(6, 6),
                    fontsize=9, color=color)
        camera_lines.append(line)
        starts.append(start)

    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"{trace.meta.get('name', 'simulation')}: trajectories")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0)
    ax.autoscale_view()
    return {"ax": ax, "targets": target_circles, "facing": facing, "single_camera": single,
            "cameras": camera_lines, "starts": starts, "world": drawn}
