"""Text labels placed without overlap: each tries a few spots and is left out if none is free.

:class:`LabelPlacer` works in display space on an Axes whose limits and
aspect are final (it calls ``ax.apply_aspect()``): a label is accepted only
if its box lies inside the Axes and overlaps no box placed or blocked
before; otherwise the next offset or anchor is tried, and a label that fits
nowhere is dropped (counted in :attr:`LabelPlacer.dropped`). Call it in
order of priority: what must be read first goes first.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

__all__ = ["OFFSETS", "LabelPlacer", "overlapping_pairs"]

#: offsets in points and alignments tried around an anchor, in order
OFFSETS: tuple[tuple[float, float, str, str], ...] = (
    (5, 5, "left", "bottom"),
    (5, -5, "left", "top"),
    (-5, 5, "right", "bottom"),
    (-5, -5, "right", "top"),
    (0, 8, "center", "bottom"),
    (0, -8, "center", "top"),
    (9, 0, "left", "center"),
    (-9, 0, "right", "center"),
    (12, 12, "left", "bottom"),
    (-12, -12, "right", "top"),
)


def _renderer(fig: Any) -> Any:
    canvas = fig.canvas
    if hasattr(canvas, "get_renderer"):
        return canvas.get_renderer()
    return fig._get_renderer()  # a bare Figure's canvas has no renderer of its own


def overlapping_pairs(boxes: np.ndarray) -> list[tuple[int, int]]:
    """Index pairs of boxes ``(x0, y0, x1, y1)`` (shape (N, 4)) whose interiors overlap.

    Examples
    --------
    >>> overlapping_pairs(np.array([[0, 0, 2, 2], [1, 1, 3, 3], [2, 0, 4, 1.5]]))
    [(0, 1), (1, 2)]
    """
    b = np.asarray(boxes, dtype=float).reshape(-1, 4)
    ox = np.minimum(b[:, None, 2], b[None, :, 2]) - np.maximum(b[:, None, 0], b[None, :, 0])
    oy = np.minimum(b[:, None, 3], b[None, :, 3]) - np.maximum(b[:, None, 1], b[None, :, 1])
    hit = (ox > 1e-9) & (oy > 1e-9)
    i, j = np.nonzero(np.triu(hit, 1))
    return [(int(a), int(c)) for a, c in zip(i, j, strict=True)]


class LabelPlacer:
    """Place annotations on ``ax`` so that none overlaps another or leaves the Axes.

    Parameters
    ----------
    ax : matplotlib Axes
        Its limits and aspect must be final.
    pad : float
        Clearance kept around every label, pixels.

    Attributes
    ----------
    placed : list of Text
        The labels drawn, in order.
    dropped : int
        How many labels fit nowhere and were left out.
    """

    def __init__(self, ax: Any, *, pad: float = 1.5) -> None:
        self.ax = ax
        self.pad = pad
        ax.apply_aspect()
        self.renderer = _renderer(ax.figure)
        frame = ax.get_window_extent(self.renderer)
        self.frame = np.array([frame.x0, frame.y0, frame.x1, frame.y1])
        self.boxes = np.empty((0, 4))
        self.placed: list[Any] = []
        self.dropped = 0

    def _extent(self, artist: Any) -> np.ndarray:
        bb = artist.get_window_extent(self.renderer)
        return np.array([bb.x0 - self.pad, bb.y0 - self.pad, bb.x1 + self.pad, bb.y1 + self.pad])

    def _free(self, box: np.ndarray) -> bool:
        f = self.frame
        if box[0] < f[0] or box[1] < f[1] or box[2] > f[2] or box[3] > f[3]:
            return False
        if not len(self.boxes):
            return True
        b = self.boxes
        ox = np.minimum(b[:, 2], box[2]) - np.maximum(b[:, 0], box[0])
        oy = np.minimum(b[:, 3], box[3]) - np.maximum(b[:, 1], box[1])
        return not bool(((ox > 0) & (oy > 0)).any())

    def block(self, artists: Iterable[Any]) -> None:
        """Keep labels off these artists (texts placed by other means, for example)."""
        for artist in artists:
            self.boxes = np.vstack([self.boxes, self._extent(artist)])

    def block_points(self, points: Any, *, radius: float = 4.0) -> None:
        """Keep labels off data points (shape (N, 2)) by ``radius`` pixels (markers)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        pts = pts[np.isfinite(pts).all(axis=1)]
        if not len(pts):
            return
        xy = self.ax.transData.transform(pts)
        self.boxes = np.vstack([self.boxes, np.hstack([xy - radius, xy + radius])])

    def add(
        self, text: str, anchors: Any, *,
        offsets: Sequence[tuple[float, float, str, str]] = OFFSETS, **style: Any,
    ) -> Any:
        """Label the first anchor (data coordinates, shape (N, 2)) where some offset is free.

        Returns
        -------
        Text or None
            The annotation, or None when it fits nowhere (then nothing is drawn).
        """
        pts = np.asarray(anchors, dtype=float).reshape(-1, 2)
        for anchor in pts[np.isfinite(pts).all(axis=1)]:
            for dx, dy, ha, va in offsets:
                label = self.ax.annotate(text, (float(anchor[0]), float(anchor[1])),
                                         xytext=(dx, dy), textcoords="offset points", ha=ha,
                                         va=va, annotation_clip=False, **style)
                box = self._extent(label)
                if self._free(box):
                    self.boxes = np.vstack([self.boxes, box])
                    self.placed.append(label)
                    return label
                label.remove()
        self.dropped += 1
        return None
