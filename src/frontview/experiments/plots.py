"""Plots of a :class:`~frontview.experiments.compare.Comparison`.

* :func:`plot_comparison`: one bar chart per compared metric, each bar a
  policy's mean over seeds with its confidence interval as an error bar
  (metrics without a value in any run, such as the first depletion when no
  battery ran out, are left out rather than drawn empty);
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

from ..errors import ParameterError
from .compare import TABLE_METRICS, Comparison

__all__ = ["plot_comparison", "plot_tradeoff", "plotted_metrics"]


def _colors(n: int) -> list[Any]:
    import matplotlib.pyplot as plt

    cmap = plt.get_cmap("tab10")
    return [cmap(i % 10) for i in range(n)]


def plotted_metrics(comparison: Comparison) -> list[tuple[str, str]]:
    """The :data:`TABLE_METRICS` that have a value in some run (``first_depletion`` has none
    when no battery ran out), so that no panel is drawn empty."""
    out = []
    for metric, title in TABLE_METRICS:
        if any(np.isfinite(comparison.values(p, metric)).any() for p in comparison.policies):
            out.append((metric, title))
    return out


def plot_comparison(
    comparison: Comparison, *, axes: Sequence[Axes] | None = None,
    metrics: Sequence[str] | None = None,
) -> dict[str, Any]:
    """Bars with confidence intervals, one panel per metric.

    Parameters
    ----------
    comparison : Comparison
    axes : sequence of Axes, optional
        One per metric; default a new one-row figure.
    metrics : sequence of str, optional
        Metric names of :data:`TABLE_METRICS`; default :func:`plotted_metrics`
        (those with a value in some run: no empty panel).

    Returns
    -------
    dict
        ``"axes"``, ``"bars"`` (one BarContainer per metric) and ``"metrics"``.
    """
    import matplotlib.pyplot as plt

    titles = dict(TABLE_METRICS)
    if metrics is None:
        chosen = plotted_metrics(comparison)
    else:
        unknown = [m for m in metrics if m not in titles]
        if unknown:
            raise ParameterError(f"metrics must be among {list(titles)}, got {unknown}")
        chosen = [(m, titles[m]) for m in metrics]
    if axes is None:
        _, created = plt.subplots(1, len(chosen), figsize=(3.2 * len(chosen), 3.6),
                                  squeeze=False)
        axes = list(created[0])
    if len(axes) != len(chosen):
        raise ParameterError(f"axes must hold {len(chosen)} Axes (one per metric: "
                         f"{', '.join(m for m, _ in chosen)}), got {len(axes)}")
    x = np.arange(len(comparison.policies))
    colors = _colors(len(x))
    short = _short_labels(comparison)
    bars = []
    for ax, (metric, title) in zip(axes, chosen, strict=True):
        cis = [comparison.interval(p, metric) for p in comparison.policies]
        means = np.array([c.mean for c in cis])
        err = np.array([[c.mean - c.low, c.high - c.mean] for c in cis]).T
        err = np.where(np.isfinite(err), err, 0.0)
        bars.append(ax.bar(x, np.nan_to_num(means), yerr=err, color=colors, capsize=4,
                           edgecolor="black", linewidth=0.6))
        ax.set_xticks(x, short, rotation=35 if len(x) > 2 else 0,
                      ha="right" if len(x) > 2 else "center", fontsize=8)
        ax.set_title(title, fontsize=10)
        if metric in ("mean_evaluation", "coverage", "energy_max_share"):
            ax.set_ylim(0.0, 1.0)
        ax.grid(axis="y", alpha=0.3)
    if chosen:
        left_out = [t for m, t in TABLE_METRICS if (m, t) not in chosen and metrics is None]
        extra = f"; not drawn (no value in any run): {', '.join(left_out)}" if left_out else ""
        axes[0].figure.suptitle(
            f"{comparison.scenario}: mean over {len(comparison.seeds)} seeds, "
            f"{round(100 * comparison.confidence)}% CI{extra}", fontsize=10)
        if list(short) != list(comparison.labels):  # the options in full, once, below
            from matplotlib.patches import Patch

            handles = [Patch(facecolor=c, edgecolor="black", linewidth=0.6,
                             label=lab if lab == s else f"{s}: {lab}")
                       for c, s, lab in zip(colors, short, comparison.labels, strict=True)]
            axes[0].figure.legend(handles=handles, loc="outside lower center", fontsize=8,
                                  frameon=False, ncols=1 if len(handles) > 3 else len(handles))
    return {"axes": list(axes), "bars": bars, "metrics": [m for m, _ in chosen]}


def _short_labels(comparison: Comparison) -> list[str]:
    """Tick labels: the policies as given (numbered when one is given twice)."""
    names = list(comparison.policies)
    return [f"{n} #{names[:i].count(n) + 1}" if names.count(n) > 1 else n
            for i, n in enumerate(names)]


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
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
              frameon=False)
    ax.set_title(f"{comparison.scenario}: evaluation against lifetime", fontsize=10)
    return {"ax": ax, "runs": runs, "means": means}
