"""Evaluation-over-time plots in the style of Figs. 5 and 7 of the paper.

Top: the best evaluation one camera could have of all targets at once, against
the planner's threshold. Bottom: each camera's evaluation of the targets it
observes (eq. 5 at its actual position; gaps while it observes none).
Cameras are labelled from 1 (camera 1 is robot 0 of the trace).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from ..sim.trace import Trace

__all__ = ["active_cameras", "plot_camera_evaluations", "plot_evaluation",
           "plot_single_camera_best"]


def active_cameras(trace: Trace) -> list[int]:
    """Robot indices (from 0) that observed a target at some sample."""
    return [int(i) for i in np.flatnonzero((~np.isnan(trace.camera_eval)).any(axis=0))]


def plot_single_camera_best(
    trace: Trace, *, ax: Axes | None = None, threshold: float | None = None
) -> dict[str, Any]:
    """The best single-camera evaluation of all targets over time, with the threshold.

    Returns
    -------
    dict
        ``"ax"``, ``"best"`` (Line2D), ``"threshold"`` (Line2D).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 3))
    thr = trace.threshold if threshold is None else threshold
    (best,) = ax.plot(trace.t, trace.single_camera_best, color="black", lw=1.6,
                      label="one camera, all objects")
    line = ax.axhline(thr, color="tab:red", ls="--", lw=1.0, label=f"threshold {thr:g}")
    ax.set_ylim(0.0, 1.05)
    ax.set_xlim(trace.t[0], trace.t[-1])
    ax.set_ylabel("evaluation")
    ax.legend(loc="best", fontsize=8)
    return {"ax": ax, "best": best, "threshold": line}


def plot_camera_evaluations(
    trace: Trace, *, ax: Axes | None = None, cameras: Sequence[int] | None = None
) -> dict[str, Any]:
    """Each camera's evaluation over time (``trace.camera_eval``).

    Parameters
    ----------
    cameras : sequence of int, optional
        Robot indices (from 0) to draw; default those that ever observed.

    Returns
    -------
    dict
        ``"ax"`` and ``"lines"`` (robot index -> Line2D).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 3))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    chosen = active_cameras(trace) if cameras is None else [int(c) for c in cameras]
    lines = {}
    for i in chosen:
        if not 0 <= i < trace.n_robots:
            raise ValueError(f"camera index {i} out of range for {trace.n_robots} robots")
        (lines[i],) = ax.plot(trace.t, trace.camera_eval[:, i], lw=1.5,
                              color=colors[i % len(colors)], label=f"camera {i + 1}")
    ax.set_ylim(0.0, 1.05)
    ax.set_xlim(trace.t[0], trace.t[-1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("evaluation")
    if lines:
        ax.legend(loc="best", fontsize=8)
    return {"ax": ax, "lines": lines}


def plot_evaluation(
    trace: Trace, *, axes: Sequence[Axes] | None = None, threshold: float | None = None,
    title: str | None = None,
) -> dict[str, Any]:
    """Both panels of Figs. 5 and 7, stacked.

    Parameters
    ----------
    axes : pair of Axes, optional
        Top and bottom; a new two-row figure otherwise.

    Returns
    -------
    dict
        ``"top"`` and ``"bottom"``: the dicts of :func:`plot_single_camera_best`
        and :func:`plot_camera_evaluations`.
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, pair = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True)
        axes = list(pair)
    if len(axes) != 2:
        raise ValueError(f"axes must be two Axes (top, bottom), got {len(axes)}")
    top = plot_single_camera_best(trace, ax=axes[0], threshold=threshold)
    bottom = plot_camera_evaluations(trace, ax=axes[1])
    axes[0].set_title(title or f"{trace.meta.get('name', 'simulation')}: evaluation")
    return {"top": top, "bottom": bottom}
