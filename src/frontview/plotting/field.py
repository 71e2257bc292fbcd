"""The evaluation heat map of Figs. 2 and 3."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes

from .._validate import as_points
from ..evaluation import ViewSpec, evaluate_combined
from ..placement import Placement, optimal_position

__all__ = ["field_grid", "plot_field"]


def field_grid(
    targets: Any, spec: ViewSpec, *, resolution: int = 301, margin: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Evaluate eq. (5) on a square grid around the targets.

    Parameters
    ----------
    targets : array_like, shape (K, 3)
    spec : ViewSpec
    resolution : int, optional
        Grid points per axis.
    margin : float, optional
        Distance beyond the targets' bounding box; default ``spec.reach``.

    Returns
    -------
    xs, ys : ndarray, shape (resolution,)
    values : ndarray, shape (resolution, resolution)
        ``values[i, j]`` is the evaluation at ``(xs[j], ys[i])``.
    """
    tgt = as_points(targets, "targets", 3).reshape(-1, 3)
    pad = spec.reach if margin is None else margin
    lo, hi = tgt[:, :2].min(axis=0) - pad, tgt[:, :2].max(axis=0) + pad
    half = 0.5 * float((hi - lo).max())
    mid = 0.5 * (lo + hi)
    xs = np.linspace(mid[0] - half, mid[0] + half, resolution)
    ys = np.linspace(mid[1] - half, mid[1] + half, resolution)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1)
    return xs, ys, np.asarray(evaluate_combined(grid, tgt, spec))


def plot_field(
    targets: Any,
    spec: ViewSpec,
    *,
    ax: Axes | None = None,
    placement: Placement | None = None,
    resolution: int = 301,
    title: str | None = None,
) -> dict[str, Any]:
    """Draw the evaluation of one camera for all targets, as in Figs. 2-3.

    Targets are drawn as circles with facing arrows; the optimum of eq. (4)/(5)
    as a star, labelled with its score.

    Returns
    -------
    dict
        The artists: ``"image"``, ``"targets"``, ``"arrows"``, ``"optimum"``, and ``"ax"``.
    """
    import matplotlib.pyplot as plt

    tgt = as_points(targets, "targets", 3).reshape(-1, 3)
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 5.2))
    if placement is None:
        placement = optimal_position(tgt, spec)
    xs, ys, values = field_grid(tgt, spec, resolution=resolution)
    # rasterized: a PDF or SVG keeps axes and text as vectors but the 90,000 cells as one image
    image = ax.pcolormesh(xs, ys, values, shading="auto", cmap="viridis", vmin=0.0, vmax=1.0,
                          rasterized=True)
    ax.figure.colorbar(image, ax=ax, label="evaluation E")
    ax.contour(xs, ys, values, levels=[0.25, 0.5, 0.75], colors="white", linewidths=0.6)
    dots = ax.scatter(tgt[:, 0], tgt[:, 1], s=120, facecolors="none", edgecolors="red", lw=2)
    arrow_len = 0.35 * spec.d_opt
    arrows = ax.quiver(
        tgt[:, 0], tgt[:, 1], np.cos(tgt[:, 2]), np.sin(tgt[:, 2]), color="red",
        angles="xy", scale_units="xy", scale=1.0 / arrow_len, width=0.006,
    )
    px, py = placement.position
    optimum = ax.scatter([px], [py], marker="*", s=260, c="white", edgecolors="black", zorder=5)
    ax.annotate(
        f"optimum ({round(px, 2) + 0.0:.2f}, {round(py, 2) + 0.0:.2f})\n"
        f"E = {placement.score:.3f}",
        (px, py),
        textcoords="offset points", xytext=(10, 10), color="white", fontsize=9,
    )
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"d_opt = {spec.d_opt:g}, sigma = {spec.sigma:g}, {len(tgt)} target(s)")
    return {"ax": ax, "image": image, "targets": dots, "arrows": arrows, "optimum": optimum}
