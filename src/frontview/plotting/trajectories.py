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

from ..errors import ParameterError
from ..sim.trace import Trace
from .labels import OFFSETS

__all__ = ["mark_indices", "plot_trajectories"]


def mark_indices(trace: Trace, every: float | None = None, *, max_marks: int = 15) -> np.ndarray:
    """Sample indices at which to draw marks.

    By default every planning step, thinned to every n-th step so that at most
    ``max_marks`` remain; with ``every``, every ``every`` seconds.
    """
    if every is None:
        times = trace.plan_times if trace.plan_times.size else trace.t[:1]
        times = times[:: _nice_stride(times, max_marks)]
    else:
        if not every > 0:
            raise ParameterError(f"every must be > 0, got {every!r}")
        times = np.arange(trace.t[0], trace.t[-1] + 1e-9, every)
    idx = np.searchsorted(trace.t, times - 1e-9)
    return np.unique(np.clip(idx, 0, len(trace) - 1))


def _nice_stride(times: np.ndarray, max_marks: int) -> int:
    """Every how many planning steps to mark: at most ``max_marks``, a round number of seconds."""
    stride = max(1, -(-len(times) // max_marks))
    if len(times) < 2 or stride == 1:
        return stride
    step = float(np.median(np.diff(times)))
    if not step > 0:
        return stride
    raw = stride * step
    for nice in (m * 10.0 ** e for e in range(-3, 5) for m in (1.0, 2.0, 2.5, 5.0)):
        n = nice / step
        if nice >= raw - 1e-9 and abs(n - round(n)) < 1e-6:
            return max(stride, round(n))
    return stride


def _label_times(trace: Trace, idx: np.ndarray, *, most: int = 6) -> np.ndarray:
    """The marks (a subset of ``idx``) whose times are written out: at most ``most``, evenly."""
    if idx.size <= most:
        return idx
    return idx[np.unique(np.linspace(0, idx.size - 1, most).round().astype(int))]


def plot_trajectories(
    trace: Trace,
    *,
    ax: Axes | None = None,
    every: float | None = None,
    circle_radius: float | None = None,
    title: str | None = None,
    time_labels: int = 6,
) -> dict[str, Any]:
    """Draw target paths, the single-camera optimum and camera paths (Figs. 4 and 6).

    Every camera path carries a dot at each mark time (``every``) and some of
    them the time in seconds; objects are circles at the same times. Labels
    (objects, cameras, times) are placed so that none overlaps another
    (:class:`~frontview.plotting.labels.LabelPlacer`); those that fit nowhere
    are left out. With more than six objects, they are labelled ``O1``,
    ``O2``, ... The legend stands outside the axes; in a world, door names
    stand outside the walls.

    Parameters
    ----------
    trace : Trace
    ax : matplotlib Axes, optional
        Drawn into; a new figure otherwise.
    every : float, optional
        Seconds between marks; default every planning step (thinned to 15 marks).
    circle_radius : float, optional
        Radius of the target circles, m; default ``d_opt / 20``.
    title : str, optional
    time_labels : int
        How many mark times to write out along the paths (0 for none).

    Returns
    -------
    dict
        Artists: ``"ax"``, ``"targets"`` (list of PatchCollection, one per target),
        ``"facing"`` (LineCollection), ``"single_camera"`` (Line2D or None),
        ``"cameras"`` (list of Line2D), ``"starts"`` (list of Line2D),
        ``"time_marks"`` (list of Line2D, one per camera), ``"labels"`` (the
        :class:`~frontview.plotting.labels.LabelPlacer` holding the placed
        labels), ``"doors"`` (door names), ``"legend"``, and ``"world"`` (the
        Axes the region was drawn on, or None without a world).
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from ._style import (
        ENTRANCE_COLOR,
        EXIT_COLOR,
        camera_colors,
        data_limits,
        draw_world,
        world_limits,
    )
    from .labels import LabelPlacer

    if ax is None:
        _, ax = plt.subplots(figsize=(9, 6))
    world = trace.world
    doors: list[Any] = []
    if world is not None:
        doors = draw_world(world, ax)
    idx = mark_indices(trace, every)
    d_opt = float(trace.spec.d_opt)
    if circle_radius is not None:
        radius = circle_radius
    elif world is not None:  # visible at the scale of the whole world
        xmin, ymin, xmax, ymax = world.bounds
        radius = max(d_opt / 20.0, 0.01 * max(xmax - xmin, ymax - ymin))
    else:
        radius = d_opt / 20.0
    colors = camera_colors(trace.n_robots)
    short = trace.n_targets > 6

    target_circles = []
    segments: list[np.ndarray] = []
    present = trace.present
    object_marks: list[np.ndarray] = []
    for k in range(trace.n_targets):
        here = idx[present[idx, k]]
        if here.size == 0:  # came and went between two marks: draw where it was once
            here = np.flatnonzero(present[:, k])[:1]
        path = np.where(present[:, k, None], trace.targets[:, k, :2], np.nan)
        ax.plot(path[:, 0], path[:, 1], "-", color="0.55", lw=0.7, zorder=2)
        pts = trace.targets[here, k]
        circles = PatchCollection(
            [Circle((float(x), float(y)), radius) for x, y in pts[:, :2]],
            facecolors="none", edgecolors="0.25", linewidths=1.1, zorder=3,
        )
        ax.add_collection(circles)
        target_circles.append(circles)
        tips = pts[:, :2] + radius * np.column_stack([np.cos(pts[:, 2]), np.sin(pts[:, 2])])
        segments.extend(np.stack([pts[:, :2], tips], axis=1))
        object_marks.append(pts[:, :2])
    facing = LineCollection(segments, colors="0.25", linewidths=1.2, zorder=3)
    ax.add_collection(facing)

    single = None
    goal = getattr(trace, "single_camera_goal", None)  # None: a trace without reference values
    best = np.full((idx.size, 2), np.nan) if goal is None else np.asarray(goal)[idx]
    ok = ~np.isnan(best[:, 0])
    if ok.any():
        (single,) = ax.plot(best[ok, 0], best[ok, 1], "o", ms=4, mfc="none", mec="tab:gray",
                            zorder=2)

    camera_lines, starts, time_marks = [], [], []
    for i in range(trace.n_robots):
        color = colors[i]
        path = trace.robots[:, i, :2]
        (line,) = ax.plot(path[:, 0], path[:, 1], "-", color=color, lw=1.6,
                          label=f"camera {i + 1}", zorder=4)
        (dots,) = ax.plot(path[idx, 0], path[idx, 1], "o", ms=3.4, color=color, mec="white",
                          mew=0.5, zorder=5)
        (start,) = ax.plot(path[0, 0], path[0, 1], "s", ms=9, mfc="white", mec=color, mew=1.6,
                           zorder=5)
        camera_lines.append(line)
        starts.append(start)
        time_marks.append(dots)

    # limits first: labels are placed in display space, which the limits fix
    if world is not None:
        xlim, ylim = world_limits(world)
    else:
        pts = np.concatenate([trace.robots[..., :2].reshape(-1, 2),
                              trace.targets[..., :2].reshape(-1, 2), best[ok]])
        xlim, ylim = data_limits(pts, pad=max(3 * radius, 0.05 * d_opt))
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"{trace.meta.get('name', 'simulation')}: trajectories")

    handles = [
        Line2D([], [], ls="none", marker="o", ms=8, mfc="none", mec="0.25",
               label="objects (every mark)"),
        Line2D([], [], ls="none", marker="s", ms=7, mfc="white", mec="0.3", mew=1.4,
               label="camera start"),
        Line2D([], [], ls="none", marker="o", ms=3, color="0.3",
               label=_marks_label(trace, idx, every)),
    ]
    if single is not None:
        handles.append(Line2D([], [], ls="none", marker="o", ms=4, mfc="none", mec="tab:gray",
                              label="single-camera optimum"))
    if world is not None:
        handles += [Line2D([], [], color=ENTRANCE_COLOR, lw=4, label="entrance"),
                    Line2D([], [], color=EXIT_COLOR, lw=4, label="exit")]
    handles += camera_lines
    legend = ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                       fontsize=8, borderaxespad=0.0, frameon=False)

    placer = LabelPlacer(ax)
    placer.block(doors)
    placer.block_points(trace.robots[0, :, :2], radius=6.0)
    every_nth = max(1, len(trace) // 400)  # lines are kept clear of labels where they can be
    placer.block_points(trace.robots[::every_nth, :, :2], radius=1.5)
    for marks in object_marks:
        placer.block_points(marks, radius=3.0)
    for i in range(trace.n_robots):
        placer.add(f"{i + 1}", trace.robots[0, i, :2], fontsize=9, color=colors[i],
                   fontweight="bold")
    for k, marks in enumerate(object_marks):
        placer.add(f"O{k + 1}" if short else f"Object {k + 1}", marks, fontsize=8, color="0.2")
    for n in _label_times(trace, idx, most=time_labels) if time_labels > 0 else []:
        text = f"{trace.t[n]:g} s"
        for i in range(trace.n_robots):
            if placer.add(text, trace.robots[n, i, :2], fontsize=7, color=colors[i],
                          offsets=OFFSETS[:4]) is not None:
                break
    return {"ax": ax, "targets": target_circles, "facing": facing, "single_camera": single,
            "cameras": camera_lines, "starts": starts, "time_marks": time_marks,
            "labels": placer, "doors": doors, "legend": legend,
            "world": ax if world is not None else None}


def _marks_label(trace: Trace, idx: np.ndarray, every: float | None) -> str:
    if every is not None:
        return f"marks every {every:g} s"
    if idx.size >= 2:
        step = float(np.median(np.diff(trace.t[idx])))
        return f"marks every {step:.3g} s"
    return "marks"
