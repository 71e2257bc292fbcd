"""Evaluation-over-time plots in the style of Figs. 5 and 7 of the paper.

Top: the best evaluation one camera could have of all targets at once, against
the planner's threshold. Bottom: each camera's evaluation of the targets it
observes (eq. 5 at its actual position; gaps while it observes none).
Cameras are labelled from 1 (camera 1 is robot 0 of the trace).
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from ..errors import ParameterError
from ..sim.trace import Trace

__all__ = ["active_cameras", "plot_camera_evaluations", "plot_evaluation",
           "plot_single_camera_best", "single_camera_note"]


def active_cameras(trace: Trace) -> list[int]:
    """Robot indices (from 0) that observed a target at some sample."""
    return [int(i) for i in np.flatnonzero((~np.isnan(trace.camera_eval)).any(axis=0))]


def _spans(mask: np.ndarray, t: np.ndarray) -> list[tuple[float, float]]:
    """Time spans ``(start, end)`` where ``mask`` holds (each sample covers up to the next)."""
    if not mask.any():
        return []
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    stop = np.append(t[1:], t[-1])
    return [(float(t[a]), float(stop[b - 1])) for a, b in zip(starts, ends, strict=True)]


def single_camera_note(trace: Trace, *, floor: float = 0.01) -> str | None:
    """Why the single-camera curve says little, or None when it is informative.

    The curve is eq. (5) at the best single point for *every* object present;
    in a world with objects spread over rooms it is 0 most of the time (no
    single camera sees them all), and it is undefined (NaN) while nobody is
    present or while more objects are present than the simulator computes it
    for.
    """
    if getattr(trace, "single_camera_best", None) is None:
        return ("not in this trace: frontview.metrics.with_reference computes it")
    best = np.asarray(trace.single_camera_best, dtype=float)
    defined = np.isfinite(best)
    if not defined.any():
        return "not computed in this run (too many objects present)"
    low = float((best[defined] < floor).mean())
    if low > 0.5:
        return (f"below {floor:g} for {round(100 * low)}% of the time it is defined: "
                "no single camera sees all the objects present at once")
    return None


def plot_single_camera_best(
    trace: Trace, *, ax: Axes | None = None, threshold: float | None = None
) -> dict[str, Any]:
    """The best single-camera evaluation of all targets over time, with the threshold.

    The curve is drawn only where it is defined. Where it is not, the panel
    says why: spans with nobody present and spans where it was not computed
    (more objects than the simulator's limit) are shaded. When the number of
    objects present changes (a world with traffic) it is drawn on a second
    axis, and when the curve is near 0 most of the time a note beside the
    legend says what that means (:func:`single_camera_note`); the curve is
    then drawn faintly and the share of the objects present that some camera
    views at or above the threshold is drawn beside it.

    Returns
    -------
    dict
        ``"ax"``, ``"best"`` (Line2D), ``"threshold"`` (Line2D), ``"present"``
        (Line2D of the objects present, or None), ``"note"`` (str or None),
        ``"viewed"`` (Line2D of the share of present objects viewed at or above
        the threshold, drawn when there is a note; else None) and ``"legend"``.
    """
    import matplotlib.pyplot as plt
    from matplotlib.font_manager import FontProperties
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator

    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 3))
    thr = trace.threshold if threshold is None else threshold
    t = np.asarray(trace.t, dtype=float)
    raw = getattr(trace, "single_camera_best", None)
    values = np.full(t.shape, np.nan) if raw is None else np.asarray(raw, dtype=float)
    note = single_camera_note(trace)
    count = trace.present.sum(axis=1)
    # an uninformative curve is drawn faintly, beside the share of objects viewed well
    faint = note is not None
    (best,) = ax.plot(t, values, color="0.55" if faint else "black", lw=1.0 if faint else 1.6,
                      label="one camera, all objects")
    line = ax.axhline(thr, color="tab:red", ls="--", lw=1.0, label=f"threshold {thr:g}")
    handles: list[Any] = [best, line]
    viewed = None
    if faint:
        good = (np.nan_to_num(trace.target_eval, nan=0.0) >= thr) & trace.present
        with np.errstate(invalid="ignore", divide="ignore"):
            share = np.where(count > 0, good.sum(axis=1) / np.maximum(count, 1), np.nan)
        (viewed,) = ax.plot(t, share, color="tab:blue", lw=1.4,
                            label=f"share of objects viewed >= {thr:g}")
        handles.insert(0, viewed)
    nobody = count == 0
    skipped = ~np.isfinite(values) & ~nobody if raw is not None else np.zeros_like(nobody)
    styles: list[tuple[np.ndarray, dict[str, Any], str]] = [
        (nobody, {"facecolor": "0.92", "edgecolor": "none", "hatch": None}, "nobody present"),
        (skipped, {"facecolor": "none", "edgecolor": "0.6", "hatch": "///"},
         "not computed (too many objects)"),
    ]
    for mask, style, label in styles:
        spans = _spans(mask, t)
        for a, b in spans:
            ax.axvspan(a, b, zorder=0, lw=0, **style)
        if spans:
            handles.append(Patch(label=label, lw=0, **style))
    present = None
    if len(np.unique(count)) > 1:
        twin = ax.twinx()
        (present,) = twin.step(t, count, where="post", color="tab:purple", lw=0.9, alpha=0.8,
                               label="objects present (right axis)")
        twin.set_ylim(0, max(1, int(count.max())) * 1.05)
        twin.set_ylabel("objects present", color="tab:purple")
        twin.tick_params(axis="y", colors="tab:purple")
        twin.yaxis.set_major_locator(MaxNLocator(integer=True))
        handles.append(present)
    ax.set_ylim(0.0, 1.05)
    ax.set_xlim(t[0], t[-1])
    ax.set_ylabel("evaluation")
    anchor = (1.12, 1.0) if present is not None else (1.02, 1.0)
    legend = ax.legend(handles=handles, loc="upper left", bbox_to_anchor=anchor, fontsize=8,
                       borderaxespad=0.0, frameon=False, alignment="left")
    if note is not None:
        legend.set_title("\n".join(textwrap.wrap(f"Note: {note}.", 34)),
                         prop=FontProperties(size=7, style="italic"))
    return {"ax": ax, "best": best, "threshold": line, "present": present, "note": note,
            "viewed": viewed, "legend": legend}


def plot_camera_evaluations(
    trace: Trace, *, ax: Axes | None = None, cameras: Sequence[int] | None = None
) -> dict[str, Any]:
    """Each camera's evaluation over time (``trace.camera_eval``), coloured as its path.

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

    from ._style import camera_colors

    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 3))
    colors = camera_colors(trace.n_robots)
    chosen = active_cameras(trace) if cameras is None else [int(c) for c in cameras]
    lines = {}
    for i in chosen:
        if not 0 <= i < trace.n_robots:
            raise ParameterError(f"camera index {i} out of range for {trace.n_robots} robots")
        (lines[i],) = ax.plot(trace.t, trace.camera_eval[:, i], lw=1.5,
                              color=colors[i], label=f"camera {i + 1}")
    ax.set_ylim(0.0, 1.05)
    ax.set_xlim(trace.t[0], trace.t[-1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("evaluation")
    if lines:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0,
                  frameon=False)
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
        raise ParameterError(f"axes must be two Axes (top, bottom), got {len(axes)}")
    top = plot_single_camera_best(trace, ax=axes[0], threshold=threshold)
    bottom = plot_camera_evaluations(trace, ax=axes[1])
    axes[0].set_title(title or f"{trace.meta.get('name', 'simulation')}: evaluation")
    return {"top": top, "bottom": bottom}
