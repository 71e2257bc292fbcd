"""Writing figures: PNG, PDF or SVG, chosen by the file's suffix, written atomically."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..errors import ParameterError

__all__ = ["FIGURE_FORMATS", "figure_format", "save_figure"]

#: the formats every figure of frontview can be written as
FIGURE_FORMATS = ("png", "pdf", "svg")


def figure_format(path: str | os.PathLike[str], fmt: str | None = None) -> str:
    """The format of a figure file: ``fmt``, else the suffix of ``path``.

    Raises
    ------
    ValueError
        For a format other than :data:`FIGURE_FORMATS`.

    Examples
    --------
    >>> figure_format("fig2.PDF")
    'pdf'
    >>> figure_format("fig2.jpg")
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: figure format must be one of png, pdf, svg (from the file ...
    """
    kind = (fmt or Path(path).suffix.lstrip(".")).lower()
    if kind not in FIGURE_FORMATS:
        where = "" if fmt else " (from the file suffix)"
        raise ParameterError(f"figure format must be one of {', '.join(FIGURE_FORMATS)}{where}, "
                         f"got {kind!r}")
    return kind


def save_figure(
    fig: Any, path: str | os.PathLike[str], *, fmt: str | None = None, dpi: int = 150,
    tight: bool = True,
) -> Path:
    """Save a matplotlib figure as PNG, PDF or SVG, atomically.

    Parameters
    ----------
    fig : matplotlib Figure
    path : path-like
        The file; its suffix gives the format unless ``fmt`` is given.
    fmt : {"png", "pdf", "svg"}, optional
    dpi : int
        Resolution of PNGs (and of the raster parts of PDF and SVG).
    tight : bool
        Crop to the drawn content (legends placed outside the axes included).

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> _ = fig.add_subplot().plot([0, 1], [1, 0])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = save_figure(fig, pathlib.Path(d) / "line.svg")
    ...     p.read_text()[:5]
    '<?xml'
    """
    from .._io import atomic_path

    target = Path(path)
    kind = figure_format(target, fmt)
    options: dict[str, Any] = {"dpi": dpi, "format": kind}
    if tight:
        options["bbox_inches"] = "tight"
    if kind == "pdf":
        # a reproducible file: no creation date, so the same figure gives the same bytes
        options["metadata"] = {"Creator": "frontview", "CreationDate": None}
    elif kind == "svg":
        options["metadata"] = {"Creator": "frontview", "Date": None}
    import matplotlib

    # a fixed salt makes SVG element ids, and so the file, the same from run to run
    with atomic_path(target) as tmp, matplotlib.rc_context({"svg.hashsalt": "frontview"}):
        fig.savefig(tmp, **options)
    return target
