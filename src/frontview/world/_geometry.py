"""Vectorised plane geometry of the world modules: points (..., 2), segments (E, 2, 2).

Plain numpy kernels: they do not know about regions, so visibility, placement
and navigation use the same arithmetic and the same tolerances.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .._validate import FloatArray

__all__ = [
    "EdgeIndex",
    "closest_points_on_segments",
    "cross2",
    "point_segment_distance",
    "polygon_parts",
    "ring_edges",
    "segments_cross",
]

#: Upper bound on the number of elements of one temporary (pairs x edges) array, so
#: that 10^5 x 200 problems run in chunks that stay in cache-friendly sizes.
CHUNK_ELEMENTS = 1 << 20
#: Block size of :func:`segments_cross`: its many passes are fastest when a block fits in cache.
SEGMENT_CHUNK = 1 << 15
#: Cells along the longer side of the raster that tells points surely inside the region
#: (:meth:`EdgeIndex.surely_inside_points`): points nearer the walls than about a cell get
#: the exact test.
RASTER_CELLS = 256


def cross2(ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray) -> FloatArray:
    """z-component of the cross product ``a x b``, component-wise."""
    return ax * by - ay * bx


def closest_points_on_segments(points: FloatArray, edges: FloatArray) -> tuple[FloatArray, ...]:
    """Closest point of every segment to every point.

    Parameters
    ----------
    points : ndarray, shape (N, 2)
    edges : ndarray, shape (E, 2, 2)
        Segments ``edges[e, 0] -> edges[e, 1]``.

    Returns
    -------
    cx, cy, dist : ndarray, each shape (N, E)
        Closest point on each segment and its distance.
    """
    ax, ay = edges[:, 0, 0], edges[:, 0, 1]
    ex, ey = edges[:, 1, 0] - ax, edges[:, 1, 1] - ay
    len2 = np.maximum(ex * ex + ey * ey, 1e-300)
    px, py = points[:, 0:1], points[:, 1:2]
    t = np.clip(((px - ax) * ex + (py - ay) * ey) / len2, 0.0, 1.0)
    cx, cy = ax + t * ex, ay + t * ey
    return cx, cy, np.hypot(cx - px, cy - py)


def point_segment_distance(points: FloatArray, edges: FloatArray) -> FloatArray:
    """Distance from each point to the nearest of ``edges``.

    Parameters
    ----------
    points : ndarray, shape (N, 2)
    edges : ndarray, shape (E, 2, 2)

    Returns
    -------
    ndarray, shape (N,)
        ``inf`` when there are no edges.
    """
    n = points.shape[0]
    out = np.full(n, np.inf)
    if edges.shape[0] == 0:
        return out
    step = max(1, CHUNK_ELEMENTS // edges.shape[0])
    for lo in range(0, n, step):
        hi = min(lo + step, n)
        out[lo:hi] = closest_points_on_segments(points[lo:hi], edges)[2].min(axis=1)
    return out


def segments_cross(p: FloatArray, q: FloatArray, edges: FloatArray) -> np.ndarray:
    """Whether each segment ``p[i] -> q[i]`` properly crosses any of ``edges``.

    "Properly" means the two segments meet in a single point interior to both:
    touching an endpoint or a vertex, or running along an edge, is not a
    crossing. Those contacts keep the segment in the closed free space, which
    is the convention of :func:`shapely.covers`.

    Parameters
    ----------
    p, q : ndarray, shape (N, 2)
    edges : ndarray, shape (E, 2, 2)

    Returns
    -------
    ndarray of bool, shape (N,)
    """
    n = p.shape[0]
    out = np.zeros(n, dtype=bool)
    if edges.shape[0] == 0 or n == 0:
        return out
    ax, ay = edges[:, 0, 0], edges[:, 0, 1]
    bx, by = edges[:, 1, 0], edges[:, 1, 1]
    ex, ey = bx - ax, by - ay
    px, py, qx, qy = p[:, 0:1], p[:, 1:2], q[:, 0:1], q[:, 1:2]
    dx, dy = qx - px, qy - py
    # Each orientation is written as cross(u, r - s) so that it is exactly 0 when r is s or
    # the far end of u (x*y - y*x rounds to 0): segments between vertices, the roadmap's
    # bread and butter, then never count as crossing the edges they start or end on.
    # In-place passes over cache-sized blocks keep the (chunk, E) work fast.
    step = max(1, SEGMENT_CHUNK // edges.shape[0])
    for lo in range(0, n, step):
        s = slice(lo, min(lo + step, n))
        o1 = (py[s] - ay) * ex
        o1 -= (px[s] - ax) * ey
        o2 = (qy[s] - ay) * ex
        o2 -= (qx[s] - ax) * ey
        o1 *= o2
        hit = o1 < 0.0  # p and q strictly on opposite sides of the edge's line ...
        o3 = (ay - py[s]) * dx[s]
        o3 -= (ax - px[s]) * dy[s]
        o4 = (by - py[s]) * dx[s]
        o4 -= (bx - px[s]) * dy[s]
        o3 *= o4
        hit &= o3 < 0.0  # ... and the edge's ends strictly on opposite sides of the segment's
        out[s] = hit.any(axis=1)
    return out


class EdgeIndex:
    """Fixed edges for many :func:`segments_cross` queries (the navigator's sight checks).

    With the compiled kernels (:mod:`._kernels`) the edges are bucketed in a
    uniform grid, built on the first query, and each segment is tested only
    against the edges of the cells it passes; without them the query is
    :func:`segments_cross`. Both give the same answers.

    Parameters
    ----------
    edges : ndarray, shape (E, 2, 2)

    Examples
    --------
    >>> square = np.array([[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [0, 1]],
    ...                    [[0, 1], [0, 0]]], dtype=float)
    >>> EdgeIndex(square).crosses(np.array([[0.5, 0.5], [0.2, 0.2]]),
    ...                           np.array([[2.0, 0.5], [0.8, 0.8]]))
    array([ True, False])
    """

    def __init__(self, edges: FloatArray) -> None:
        self.edges = np.array(edges, dtype=np.float64, order="C").reshape(-1, 2, 2)
        self._grid: tuple[Any, ...] | None = None
        self._sure: tuple[Any, ...] | None = None
        self._eps = 0.0

    def __repr__(self) -> str:
        return f"EdgeIndex(n_edges={len(self.edges)})"

    def kernels(self) -> tuple[Any, tuple[Any, ...]] | None:
        """The kernel module and the grid arguments of its kernels, or None (numpy)."""
        from . import _kernels

        kernels = _kernels.load()
        if kernels is None or not len(self.edges):
            return None
        if self._grid is None:
            lo = self.edges.reshape(-1, 2).min(axis=0)
            hi = self.edges.reshape(-1, 2).max(axis=0)
            side = max(float((hi - lo).max()), 1e-9)
            cell = side / max(1.0, math.ceil(math.sqrt(len(self.edges))))
            nx, ny = (max(1, math.ceil(float(x) / cell)) for x in (hi - lo) + 1e-12)
            start, items = kernels.edge_grid(self.edges, float(lo[0]), float(lo[1]), cell, nx, ny)
            self._grid = (start, items, float(lo[0]), float(lo[1]), cell, nx, ny)
            self._eps = 1e-9 * max(side, 1.0)
        return kernels, self._grid

    def crosses(self, p: FloatArray, q: FloatArray) -> np.ndarray:
        """Whether each segment ``p[i] -> q[i]`` properly crosses an edge, shape (N,)."""
        fast = self.kernels()
        if fast is None or not len(p):
            return segments_cross(p, q, self.edges)
        return np.asarray(fast[0].segments_cross(
            np.ascontiguousarray(p, dtype=np.float64), np.ascontiguousarray(q, dtype=np.float64),
            self.edges, *fast[1]))

    def surely_inside(self, p: FloatArray, q: FloatArray) -> np.ndarray:
        """For segments that cross no edge, with both ends in the closed region the edges bound:
        True where the segment surely lies in it (no edge or vertex near it, its midpoint
        inside), False where only an exact test can tell. All False without the kernels.
        """
        fast = self.kernels()
        if fast is None or not len(p):
            return np.zeros(len(p), dtype=bool)
        return np.asarray(fast[0].surely_inside(
            np.ascontiguousarray(p, dtype=np.float64), np.ascontiguousarray(q, dtype=np.float64),
            self.edges, *fast[1], self._eps))


    def _raster(self, fast: tuple[Any, tuple[Any, ...]]) -> tuple[Any, ...]:
        """The kernels' raster of cells surely inside the region (built on first use)."""
        if self._sure is None:
            lo = self.edges.reshape(-1, 2).min(axis=0)
            hi = self.edges.reshape(-1, 2).max(axis=0)
            side = max(float((hi - lo).max()), 1e-9)
            h = side / RASTER_CELLS
            nx, ny = (max(1, math.ceil(float(x) / h)) for x in (hi - lo) + 1e-12)
            sure = fast[0].sure_cells(self.edges, float(lo[0]), float(lo[1]), h, nx, ny,
                                      self._eps)
            self._sure = (sure, float(lo[0]), float(lo[1]), h)
        return self._sure

    def surely_inside_points(self, p: FloatArray) -> np.ndarray:
        """Whether each point surely lies in the closed region (more than a rounding margin
        from every edge, by a raster built once), shape (N,). All False without the kernels.
        """
        fast = self.kernels()
        if fast is None or not len(p):
            return np.zeros(len(p), dtype=bool)
        return np.asarray(fast[0].sure_points(np.ascontiguousarray(p, dtype=np.float64),
                                              *self._raster(fast)))

    def plain_view(self, p: FloatArray, q: FloatArray) -> np.ndarray:
        """Whether both ends of each segment ``p[i] -> q[i]`` surely lie in the closed region
        the edges bound and the segment surely does too (no exact test needed), shape (N,).
        All False without the kernels.
        """
        fast = self.kernels()
        if fast is None or not len(p):
            return np.zeros(len(p), dtype=bool)
        return np.asarray(fast[0].plain_view(
            np.ascontiguousarray(p, dtype=np.float64), np.ascontiguousarray(q, dtype=np.float64),
            *self._raster(fast), self.edges, *fast[1], self._eps))

def ring_edges(geom: BaseGeometry) -> FloatArray:
    """All ring edges of a (Multi)Polygon, shape (E, 2, 2), zero-length edges dropped.

    Edges keep the rings' orientation: for :func:`shapely.orient_polygons`
    output, the polygon's interior is on the left of every edge.
    """
    rings = shapely.get_rings(polygon_parts(geom))  # get_rings skips multi-part geometries
    if len(rings) == 0:
        return np.zeros((0, 2, 2))
    coords, index = shapely.get_coordinates(rings, return_index=True)
    same_ring = index[:-1] == index[1:]
    edges = np.stack([coords[:-1][same_ring], coords[1:][same_ring]], axis=1)
    keep = np.hypot(edges[:, 1, 0] - edges[:, 0, 0], edges[:, 1, 1] - edges[:, 0, 1]) > 0.0
    out = np.ascontiguousarray(edges[keep])
    out.setflags(write=False)
    return out


def polygon_parts(geom: BaseGeometry) -> np.ndarray:
    """The non-empty Polygon parts of a geometry (a Polygon, MultiPolygon or collection)."""
    parts = shapely.get_parts(geom)
    keep = (shapely.get_type_id(parts) == 3) & ~shapely.is_empty(parts)
    return np.asarray(parts[keep])
