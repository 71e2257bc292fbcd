"""Helpers shared by the CLI commands: parsing of poses given in degrees."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

import numpy as np

__all__ = ["parse_pose_deg", "save_figure"]


def parse_pose_deg(text: str) -> tuple[float, float, float]:
    """Parse ``"X,Y,DEG"`` (heading in degrees, as at every CLI edge) to radians.

    Examples
    --------
    >>> parse_pose_deg("0,0,90")
    (0.0, 0.0, 1.5707963267948966)
    """
    parts = text.split(",")
    try:
        x, y, deg = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected X,Y,DEG (three numbers, heading in degrees), got {text!r}"
        ) from None
    if not all(math.isfinite(v) for v in (x, y, deg)):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return x, y, math.radians(deg)


def save_figure(fig: object, path: str | os.PathLike[str], *, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically (same-folder temporary name, then rename)."""
    from .._io import atomic_path

    target = Path(path)
    with atomic_path(target) as tmp:
        fig.savefig(tmp, dpi=dpi, format=target.suffix.lstrip(".") or "png")  # type: ignore[attr-defined]
    return target


def poses_array(poses: list[tuple[float, float, float]]) -> np.ndarray:
    """The ``--target`` list as a ``(K, 3)`` array."""
    return np.asarray(poses, dtype=float).reshape(-1, 3)
