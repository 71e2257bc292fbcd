"""Plots of a :class:`~frontview.experiments.compare.Comparison`.

* :func:`plot_comparison`: one bar chart per compared metric, each bar a
  policy's mean over seeds with its confidence interval as an error bar;
* :func:`plot_tradeoff`: mean evaluation against team lifetime, one dot per
  run and a cross per policy (its means, with both intervals).

Functions take ``axes``/``ax`` (created when None), return the artists and
never call ``plt.show()``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from .compare import TABLE_METRICS, Comparison

__all__ = ["plot_comparison", "plot_tradeoff"]


def _colors(n: int) -> list[Any]:
    import matplotlib.pyplot as plt

    cmap = plt.get_cmap("tab10")
    return [cmap(i % 10) for i in range(n)]


def plot_comparison(
    comparison: Comparison, *, axes: Sequence[Axes] | None = None
) -> dict[str, Any]:
    """Bars with confidence intervals, one panel per metric of :data:`TABLE_METRICS`.

    Parameters
    ----------
    comparison : Comparison
    axes : sequence of Axes, optional
        One per metric (6); default a new 1 x 6 figure.

    Returns
    -------
    dict
        ``"axes"`` and ``"bars"`` (one BarContainer per metric).
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, created = plt.subplots(1, len(TABLE_METRICS), figsize=(3.2 * len(TABLE_METRICS), 3.6))
        axes = list(np.atleast_1d(created))
    if len(axes) != len(TABLE_METRICS):
        raise ValueError(f"axes must hold {len(TABLE_METRICS)} Axes, got {len(axes)}")
    x = np.arange(len(comparison.policies))
    colors = _colors(len(x))
    bars = []
    for ax, (metric, title) in zip(axes, TABLE_METRICS, strict=True):
        cis = [comparison.interval(p, metric) for p in comparison.policies]
        means = np.array([c.mean for c in cis])
        err = np.array([[c.mean - c.low, c.high - c.mean] for c in cis]).T
        err = np.where(np.isfinite(err), err, 0.0)
        bars.append(ax.bar(x, means, yerr=err, color=colors, capsize=4, edgecolor="black",
                           linewidth=0.6))
        ax.set_xticks(x, comparison.labels, rotation=35, ha="right", fontsize=8)
        ax.set_title(title, fontsize=10)
        if metric in ("mean_evaluation", "coverage", "energy_max_share"):
            ax.set_ylim(0.0, 1.0)
        ax.grid(axis="y", alpha=0.3)
    axes[0].figure.suptitle(
        f"{comparison.scenario}: mean over {len(comparison.seeds)} seeds, "
        f"{round(100 * comparison.confidence)}% CI", fontsize=10)
    return {"axes": list(axes), "bars": bars}


def plot_tradeoff(comparison: Comparison, *, ax: Axes | None = None) -> dict[str, Any]:
    """Mean evaluation against team lifetime: runs as dots, policy means as crosses.

    Returns
    -------
    dict
        ``"ax"``, ``"runs"`` (PathCollections) and ``"means"`` (ErrorbarContainers).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4.5))
    runs, means = [], []
    for policy, label, color in zip(comparison.policies, comparison.labels,
                                    _colors(len(comparison.policies)), strict=True):
        life = comparison.values(policy, "lifetime")
        ev = comparison.values(policy, "mean_evaluation")
        runs.append(ax.scatter(life, ev, s=12, color=color, alpha=0.35, linewidths=0))
        ci_l = comparison.interval(policy, "lifetime")
        ci_e = comparison.interval(policy, "mean_evaluation")
        xerr = np.nan_to_num([[ci_l.mean - ci_l.low], [ci_l.high - ci_l.mean]])
        yerr = np.nan_to_num([[ci_e.mean - ci_e.low], [ci_e.high - ci_e.mean]])
        means.append(ax.errorbar([ci_l.mean], [ci_e.mean], xerr=xerr, yerr=yerr, fmt="o",
                                 color=color, capsize=3, label=label, markeredgecolor="black"))
    ax.set_xlabel("team lifetime (s)")
    ax.set_ylabel("mean evaluation")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"{comparison.scenario}: evaluation against lifetime", fontsize=10)
    return {"ax": ax, "runs": runs, "means": means}
