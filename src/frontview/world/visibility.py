"""Line of sight, occlusion-aware evaluation and the field of view at a pan angle.

The paper evaluates only "points with an unobstructed view of a target"
(Section IV.A). A camera sees a target when the segment between them lies in
the closed free space of the :class:`~frontview.world.region.Region`: touching a
corner or running along a wall does not block, crossing one does.

Two exact kernels answer the question:

* :func:`line_of_sight` with ``method="segments"`` tests each camera-target
  segment against every wall edge at once (numpy, O(pairs x edges)).
* :class:`Viewsheds` computes, for a few observers (the targets), their
  visibility polygons by an angular sweep: sorted corner bearings cut the
  plane into wedges, and in each wedge the nearest wall is one edge. A query
  point then costs one ``atan2``, one ``searchsorted`` and one cross product,
  O(log V) instead of O(E): this is what scores 10^5 candidate camera
  positions in a few milliseconds. Visibility is symmetric, so the observers
  can be either side of the pairs.

A point inside an obstacle or outside S sees nothing and is seen by nothing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from .._validate import FloatArray, as_points, scalar_or_array
from ..errors import ParameterError, ParameterTypeError
from ..evaluation import ViewSpec, evaluate, evaluate_combined
from ._geometry import (
    CHUNK_ELEMENTS,
    closest_points_on_segments,
    point_segment_distance,
    segments_cross,
)
from .region import Region

__all__ = [
    "NearSight",
    "Viewsheds",
    "evaluate_combined_visible",
    "evaluate_in_view",
    "evaluate_visible",
    "in_field_of_view",
    "line_of_sight",
]

TWO_PI = 2.0 * math.pi
#: A point counts as visible up to this relative overshoot of the wall distance
#: (points on a wall are in the closed free space).
VIS_RTOL = 1e-9
#: Observers closer than this (times the region's diameter) to a wall are on it; their
#: wedges are not trusted for points outside S, which get an explicit point-in-region test.
ON_WALL_RTOL = 1e-9


class Viewsheds:
    """Visibility polygons of K observers in a region, for fast point queries.

    Parameters
    ----------
    world : Region
    observers : array_like, shape (K, 2)
        Observer positions (usually the targets).

    Attributes
    ----------
    observers : ndarray, shape (K, 2)
    free : ndarray of bool, shape (K,)
        Whether each observer is in the free space (if not, it sees nothing).

    Examples
    --------
    A pillar between an observer at (1, 2) and the point (7, 2):

    >>> room = Region(boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
    ...               obstacles=[[[3, 1.5], [5, 1.5], [5, 2.5], [3, 2.5]]])
    >>> vs = Viewsheds(room, [[1.0, 2.0]])
    >>> vs.visible([[7.0, 2.0], [7.0, 3.8], [9.0, 2.0]])[:, 0]
    array([False,  True, False])
    >>> round(vs.polygons()[0].area, 6)  # 32 - 2 (pillar) - 9.25 (shadow behind it)
    20.75
    """

    def __init__(self, world: Region, observers: Any) -> None:
        obs = as_points(observers, "observers", 2)
        if obs.ndim != 2:
            raise ParameterError(f"observers must have shape (K, 2), got shape {obs.shape}")
        self.world = world
        self.observers = obs
        edges = world.edges
        self._edges = edges
        k = len(obs)
        clearance = point_segment_distance(obs, edges)
        inside = shapely.intersects_xy(world.free_space, obs[:, 0], obs[:, 1])
        self.free = np.asarray(inside, dtype=bool)
        self._on_wall = self.free & (clearance <= ON_WALL_RTOL * world.diameter)
        eps = ON_WALL_RTOL * world.diameter
        verts = edges[:, 0]
        v = len(verts)
        ang = np.arctan2(verts[None, :, 1] - obs[:, None, 1], verts[None, :, 0] - obs[:, None, 0])
        ang.sort(axis=1)
        nxt = np.concatenate([ang[:, 1:], ang[:, :1] + TWO_PI], axis=1)
        mid = 0.5 * (ang + nxt)  # one ray per wedge between consecutive corner bearings
        ax, ay = edges[:, 0, 0], edges[:, 0, 1]
        ex, ey = edges[:, 1, 0] - ax, edges[:, 1, 1] - ay
        nearest = np.empty((k, v), dtype=np.intp)
        step = max(1, CHUNK_ELEMENTS // max(v * len(edges), 1))
        for lo in range(0, k, step):
            hi = min(lo + step, k)
            dx, dy = np.cos(mid[lo:hi])[..., None], np.sin(mid[lo:hi])[..., None]  # (k, V, 1)
            rx = (ax - obs[lo:hi, 0:1])[:, None, :]  # a - o, (k, 1, E)
            ry = (ay - obs[lo:hi, 1:2])[:, None, :]
            denom = dx * ey - dy * ex
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (rx * ey - ry * ex) / denom
                s = (rx * dy - ry * dx) / denom
            hit = (np.abs(denom) > 1e-300) & (s >= 0.0) & (s <= 1.0) & (t > eps)
            t = np.where(hit, t, np.inf)
            idx = np.argmin(t, axis=-1)
            none = ~np.take_along_axis(hit, idx[..., None], axis=-1)[..., 0]
            nearest[lo:hi] = np.where(none, -1, idx)
        self._angles = ang
        self._edge_of_wedge = nearest
        self._build_bins(ang)
        safe = np.maximum(nearest, 0)
        self._ax, self._ay = ax[safe], ay[safe]
        self._ex, self._ey = ex[safe], ey[safe]
        # cross(a - o, e): the nearest wall's line, as seen from the observer
        self._c = (self._ax - obs[:, 0:1]) * self._ey - (self._ay - obs[:, 1:2]) * self._ex
        self._open = nearest < 0  # no wall in this wedge: only outside S
        # a point p of the wedge is before the wall iff cross(p - o, e) / c = r / t <= 1, i.e.
        # u . (p - o) <= 1 with u = (e_y, -e_x) / c (u = 0 where no wall: always before)
        with np.errstate(divide="ignore", invalid="ignore"):
            ux = np.where(self._open, 0.0, self._ey / self._c)
            uy = np.where(self._open, 0.0, -self._ex / self._c)
        self._ux, self._uy = ux.ravel(), uy.ravel()

    def __len__(self) -> int:
        return len(self.observers)

    def __repr__(self) -> str:
        return f"Viewsheds(n_observers={len(self)}, n_edges={len(self._edges)})"

    def visible(self, points: Any, which: Any = None) -> np.ndarray:
        """Whether points see (and are seen by) observers.

        Parameters
        ----------
        points : array_like, shape (..., 2)
        which : array_like of int, optional
            Observer index for each point, broadcast against ``points.shape[:-1]``.
            If omitted, every point is tested against every observer.

        Returns
        -------
        ndarray of bool
            Shape ``points.shape[:-1]`` with ``which``, else ``points.shape[:-1] + (K,)``.
        """
        pts = as_points(points, "points", 2)
        ox, oy = self.observers[:, 0], self.observers[:, 1]
        if which is None:
            # every point against every observer, without materialising (..., K, 2) copies
            dx = pts[..., None, 0] - ox
            dy = pts[..., None, 1] - oy
            w = np.broadcast_to(np.arange(len(ox)), dx.shape)
        else:
            idx = np.asarray(which)
            if idx.dtype.kind not in "iu":
                raise ParameterTypeError(
                    f"which must hold integer observer indices, got dtype {idx.dtype}"
                )
            if idx.size and (idx.min() < 0 or idx.max() >= len(ox)):
                raise IndexError(
                    f"which must be in [0, {len(ox)}), got {idx.min()}..{idx.max()}"
                )
            shape = np.broadcast_shapes(pts.shape[:-1], idx.shape)
            w = np.broadcast_to(idx, shape)
            dx = np.broadcast_to(pts[..., 0] - ox[idx], shape)
            dy = np.broadcast_to(pts[..., 1] - oy[idx], shape)
        out = self._seen(dx.ravel(), dy.ravel(), w.ravel())
        return out.reshape(dx.shape)

    def _build_bins(self, ang: FloatArray) -> None:
        """A bearing lookup table: per observer and bin, the wedge where the bin starts.

        ``searchsorted`` over all observers' bearings costs a cache miss per
        level; with ~8 bins per wedge a query instead reads its bin's first
        wedge and steps over the (rarely more than one) bearings inside the bin.
        """
        k, v = ang.shape
        n_bins = 1 << max(4, math.ceil(math.log2(8 * v)))
        lo = -math.pi + TWO_PI * np.arange(n_bins + 1) / n_bins
        # local wedge index j in [-1, V-1]; -1 is "before the first bearing" (the wrap wedge)
        start = np.stack([np.searchsorted(a, lo, side="right") - 1 for a in ang]) if k else (
            np.zeros((0, n_bins + 1), dtype=np.intp)
        )  # (K, nb+1)
        self._n_bins = n_bins
        self._bin_lo = lo
        self._bin_scale = n_bins / TWO_PI
        self._bin_start = (start[:, :-1] + 1 + (v + 1) * np.arange(k)[:, None]).ravel()
        self._bin_steps = int((start[:, 1:] - start[:, :-1]).max(initial=0))
        # bearings shifted by one, +inf after the last: the next boundary of wedge j is at j + 1
        self._next = np.concatenate([ang, np.full((k, 1), np.inf)], axis=1).ravel()
        self._stride = v + 1

    def _seen(self, dx: FloatArray, dy: FloatArray, w: np.ndarray) -> np.ndarray:
        """The kernel: offsets ``p - o_w`` (flat arrays) and observer indices ``w``."""
        v = self._angles.shape[1]
        theta = np.arctan2(dy, dx)
        b = ((theta + math.pi) * self._bin_scale).astype(np.intp)
        np.clip(b, 0, self._n_bins - 1, out=b)
        b -= theta < np.take(self._bin_lo, b)  # rounding put theta a hair before its bin
        # g = (V + 1) w + j + 1 indexes _next; stepping g past every bearing <= theta in the bin
        g = np.take(self._bin_start, w * self._n_bins + b)
        for _ in range(self._bin_steps):
            g += np.take(self._next, g) <= theta
        j = g - self._stride * w - 1
        j[j < 0] = v - 1  # before the first bearing: the wrap-around wedge
        wedge = w * v + j
        seen = np.take(self._ux, wedge) * dx + np.take(self._uy, wedge) * dy <= 1.0 + VIS_RTOL
        if not self.free.all():
            seen &= self.free[w]
        if self._on_wall.any():
            # from a wall, rays leaving S meet no edge: check those points explicitly
            check = self._on_wall[w]
            if check.any():
                px = dx[check] + self.observers[w[check], 0]
                py = dy[check] + self.observers[w[check], 1]
                seen[check] &= shapely.intersects_xy(self.world.free_space, px, py)
        return seen

    def polygons(self) -> list[Polygon]:
        """The visibility polygon of each observer, for drawing and checks.

        Empty for an observer outside the free space or on a wall.
        """
        out = []
        for k in range(len(self.observers)):
            if not self.free[k] or self._open[k].any():
                out.append(Polygon())
                continue
            ox, oy = self.observers[k]
            a0 = self._angles[k]
            a1 = np.concatenate([a0[1:], a0[:1] + TWO_PI])
            ring = []
            for theta in (a0, a1):
                dx, dy = np.cos(theta), np.sin(theta)
                t = self._c[k] / (dx * self._ey[k] - dy * self._ex[k])
                ring.append(np.column_stack([ox + t * dx, oy + t * dy]))
            pts = np.stack(ring, axis=1).reshape(-1, 2)  # wedge start, wedge end, ...
            out.append(shapely.make_valid(Polygon(pts)).buffer(0))
        return out


class NearSight:
    """Line of sight from K observers through the walls near each of them only.

    A segment of length at most ``radius`` from an observer can only cross
    edges within ``radius`` of it; in a large world these are a few of its
    edges, so a query tests those (padded to the longest list with a
    zero-length edge, which never crosses) instead of all of them, and costs
    no per-observer build beyond one point-to-edge distance table. Longer
    segments are tested against every edge. The test is that of
    :func:`line_of_sight` with ``method="segments"``: the segment must not
    properly cross an edge, and the observer must be in the free space (the
    other end's freeness is the caller's test, as for :class:`Viewsheds`).

    Parameters
    ----------
    world : Region
    observers : array_like, shape (K, 2)
    radius : float
        Longest segment answered from the near edges alone, metres (> 0).

    Attributes
    ----------
    observers : ndarray, shape (K, 2)
    free : ndarray of bool, shape (K,)
    clear : ndarray of bool, shape (K,)
        True where no edge is within ``radius``: the disc of that radius
        around the observer lies in the free space.
    wall_distance : ndarray, shape (K,)
        Distance from each observer to the nearest edge.

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
    ...               obstacles=[[[3, 1.5], [5, 1.5], [5, 2.5], [3, 2.5]]])
    >>> ns = NearSight(room, [[1.0, 2.0], [6.5, 0.5]], radius=3.0)
    >>> ns.visible([[7.0, 2.0], [7.0, 3.8], [2.0, 2.0]], 0)
    array([False,  True,  True])
    >>> ns.clear.tolist()
    [False, False]
    >>> NearSight(room, [[1.0, 2.0]], radius=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: radius must be a finite number > 0, got 0.0
    """

    def __init__(self, world: Region, observers: Any, *, radius: float) -> None:
        obs = as_points(observers, "observers", 2)
        if obs.ndim != 2:
            raise ParameterError(f"observers must have shape (K, 2), got shape {obs.shape}")
        if not (isinstance(radius, int | float) and math.isfinite(radius) and radius > 0):
            raise ParameterError(f"radius must be a finite number > 0, got {radius!r}")
        self.world = world
        self.observers = obs
        self.radius = float(radius)
        edges = world.edges
        n_e = len(edges)
        # one zero-length edge at the end pads the lists: its orientations are all 0
        self._edges = np.concatenate([edges, np.zeros((1, 2, 2))])
        dist = closest_points_on_segments(obs, edges)[2]  # (K, E)
        self.wall_distance = dist.min(axis=1, initial=np.inf)
        near = dist <= self.radius
        counts = near.sum(axis=1)
        width = max(1, int(counts.max(initial=0)))
        order = np.argsort(~near, axis=1, kind="stable")[:, :width]  # near edges first
        keep = np.take_along_axis(near, order, axis=1)
        self._near = np.where(keep, order, n_e)  # (K, width); n_e is the padding edge
        self.clear = counts == 0
        self.free = np.asarray(shapely.intersects_xy(world.free_space, obs[:, 0], obs[:, 1]),
                               dtype=bool)

    def __len__(self) -> int:
        return len(self.observers)

    def __repr__(self) -> str:
        return (f"NearSight(n_observers={len(self)}, radius={self.radius:g}, "
                f"max_near_edges={self._near.shape[1]})")

    def visible(self, points: Any, which: Any) -> np.ndarray:
        """Whether each point sees its observer ``which`` (broadcast against ``points``).

        Returns
        -------
        ndarray of bool, shape of the broadcast of ``points.shape[:-1]`` and ``which``
        """
        pts = as_points(points, "points", 2)
        idx = np.asarray(which)
        if idx.dtype.kind not in "iu":
            raise ParameterTypeError(
                f"which must hold integer observer indices, got dtype {idx.dtype}")
        if idx.size and (idx.min() < 0 or idx.max() >= len(self)):
            raise IndexError(f"which must be in [0, {len(self)}), got {idx.min()}..{idx.max()}")
        shape = np.broadcast_shapes(pts.shape[:-1], idx.shape)
        w = np.broadcast_to(idx, shape).ravel()
        p = np.broadcast_to(pts, (*shape, 2)).reshape(-1, 2)
        d = p - self.observers[w]
        return self._seen(d[:, 0], d[:, 1], w).reshape(shape)

    def _seen(self, dx: FloatArray, dy: FloatArray, w: np.ndarray) -> np.ndarray:
        """The kernel, as :meth:`Viewsheds._seen`: offsets ``p - o_w`` and observer indices."""
        o = self.observers[w]
        px, py = o[:, 0] + dx, o[:, 1] + dy
        out = self.free[w].copy()
        far = dx * dx + dy * dy > self.radius * self.radius
        near = out & ~far
        if near.any():
            e = self._edges[self._near[w[near]]]  # (n, L, 2, 2)
            out[near] = ~_crosses(px[near, None], py[near, None], o[near, 0, None],
                                  o[near, 1, None], e)
        far &= out
        if far.any():  # rare: a long segment, every edge
            p = np.column_stack([px[far], py[far]])
            out[far] = ~segments_cross(p, o[far], self.world.edges)
        return out


def _crosses(px: FloatArray, py: FloatArray, qx: FloatArray, qy: FloatArray,
             e: FloatArray) -> np.ndarray:
    """:func:`~frontview.world._geometry.segments_cross` with its own edges per segment:
    ``p, q`` (n, 1), edges (n, L, 2, 2); whether each segment properly crosses any."""
    ax, ay, bx, by = e[..., 0, 0], e[..., 0, 1], e[..., 1, 0], e[..., 1, 1]
    ex, ey = bx - ax, by - ay
    dx, dy = qx - px, qy - py
    # the orientations written as in segments_cross, so contacts round to exactly 0
    o1 = (py - ay) * ex - (px - ax) * ey
    o2 = (qy - ay) * ex - (qx - ax) * ey
    o3 = (ay - py) * dx - (ax - px) * dy
    o4 = (by - py) * dx - (bx - px) * dy
    return np.asarray(((o1 * o2 < 0.0) & (o3 * o4 < 0.0)).any(axis=-1), dtype=bool)


def line_of_sight(
    a: Any, b: Any, world: Region | None, *, method: str = "auto"
) -> bool | np.ndarray:
    """Whether the segment from each ``a`` to each ``b`` lies in the free space.

    Parameters
    ----------
    a, b : array_like, shape (..., 2)
        End points, broadcast against each other (``cams[:, None]`` and
        ``targets[None]`` for all pairs). A trailing third column (a pose angle)
        is not accepted: pass ``targets[..., :2]``.
    world : Region or None
        None means an open plane: everything is visible.
    method : {"auto", "segments", "viewshed"}
        ``"segments"`` tests every pair against every wall edge; ``"viewshed"``
        builds :class:`Viewsheds` for the side with fewer distinct points and
        answers each pair in O(log V). ``"auto"`` picks the cheaper one.

    Returns
    -------
    bool or ndarray of bool, shape of the broadcast

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
    ...               obstacles=[[[3, 1.5], [5, 1.5], [5, 2.5], [3, 2.5]]])
    >>> line_of_sight([1.0, 2.0], [[7.0, 2.0], [7.0, 3.8]], room)
    array([False,  True])
    >>> line_of_sight([1.0, 1.5], [7.0, 1.5], room)  # along the pillar's side
    True
    """
    pa = as_points(a, "a", 2)
    pb = as_points(b, "b", 2)
    shape = np.broadcast_shapes(pa.shape[:-1], pb.shape[:-1])
    if world is None:
        out = np.ones(shape, dtype=bool)
        return bool(out) if out.ndim == 0 else out
    if method not in ("auto", "segments", "viewshed"):
        raise ParameterError(f"method must be 'auto', 'segments' or 'viewshed', got {method!r}")
    n_pairs = math.prod(shape)
    if n_pairs == 0:
        return np.zeros(shape, dtype=bool)
    n_a, n_b = math.prod(pa.shape[:-1]), math.prod(pb.shape[:-1])
    observers, others = (pb, pa) if n_b <= n_a else (pa, pb)
    n_obs = min(n_a, n_b)
    if method == "auto":
        # a viewshed costs about V x E to build and O(log V) per query; a pair costs E
        method = "viewshed" if n_pairs >= 2 * n_obs * len(world.edges) else "segments"
    if method == "viewshed":
        which = np.broadcast_to(np.arange(n_obs).reshape(observers.shape[:-1]), shape)
        vs = Viewsheds(world, observers.reshape(-1, 2))
        out = vs.visible(np.broadcast_to(others, (*shape, 2)), which)
    else:
        p = np.broadcast_to(pa, (*shape, 2)).reshape(-1, 2)
        q = np.broadcast_to(pb, (*shape, 2)).reshape(-1, 2)
        free = world.free_space
        ok = shapely.intersects_xy(free, p[:, 0], p[:, 1]) & shapely.intersects_xy(
            free, q[:, 0], q[:, 1]
        )
        ok[ok] = ~segments_cross(p[ok], q[ok], world.edges)
        out = ok.reshape(shape)
    return bool(out) if out.ndim == 0 else out


def evaluate_visible(
    cameras: Any, targets: Any, spec: ViewSpec, world: Region | None
) -> float | FloatArray:
    """Eq. (3) with occlusion: ``E_dist * E_facing``, and 0 where the view is blocked.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
    targets : array_like, shape (..., 3)
        Target poses, broadcast against ``cameras``.
    spec : ViewSpec
    world : Region or None
        None gives plain :func:`frontview.evaluate`.

    Returns
    -------
    float or ndarray
        0 where the segment crosses a wall or obstacle, or either end is not in
        the free space.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> room = Region(boundary=[[-4, -4], [4, -4], [4, 4], [-4, 4]],
    ...               obstacles=[[[-0.5, 0.8], [0.5, 0.8], [0.5, 1.2], [-0.5, 1.2]]])
    >>> spec = ViewSpec(2.0, 0.4)
    >>> evaluate_visible([[0.0, 2.0], [2.0, 0.0]], [0.0, 0.0, np.pi / 2], spec, room).round(6)
    array([0. , 0.5])
    """
    e = np.asarray(evaluate(cameras, targets, spec))
    if world is None:
        return scalar_or_array(e)
    tgt = as_points(targets, "targets", 3)
    seen = line_of_sight(cameras, tgt[..., :2], world)
    return scalar_or_array(np.where(seen, e, 0.0))


def evaluate_combined_visible(
    cameras: Any, targets: Any, spec: ViewSpec, world: Region | None
) -> float | FloatArray:
    """Eq. (5) with occlusion: one camera watching all K targets, 0 if any is hidden.

    Parameters
    ----------
    cameras : array_like, shape (..., 2)
    targets : array_like, shape (K, 3)
    spec : ViewSpec
    world : Region or None

    Returns
    -------
    float or ndarray, shape (...)
        :func:`frontview.evaluate_combined`, zeroed where the camera is not in
        the free space or its line of sight to some target is blocked.

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> room = Region(boundary=[[-4, -4], [4, -4], [4, 4], [-4, 4]],
    ...               obstacles=[[[1.5, -3], [2, -3], [2, 3], [1.5, 3]]])
    >>> two = [[-0.5, 0.0, np.pi / 2], [0.5, 0.0, np.pi / 2]]
    >>> round(evaluate_combined_visible([0.0, 2.0], two, ViewSpec(2.0, 0.4), room), 4)
    0.9477
    >>> evaluate_combined_visible([3.0, 2.0], two, ViewSpec(2.0, 0.4), room)  # behind the wall
    0.0
    """
    e = np.asarray(evaluate_combined(cameras, targets, spec))
    if world is None:
        return scalar_or_array(e)
    cam = as_points(cameras, "cameras", 2)
    tgt = as_points(targets, "targets", 3)
    test = e > 0.0  # where eq. (5) is already 0 the view needs no test
    seen = np.zeros(e.shape, dtype=bool)
    if test.any():
        sub = cam[test]
        if len(sub) >= 2 * len(world.edges):  # many cameras: the targets' viewsheds pay off
            seen[test] = Viewsheds(world, tgt[:, :2]).visible(sub).all(axis=-1)
        else:
            seen[test] = np.asarray(line_of_sight(sub[:, None, :], tgt[:, :2], world)).all(-1)
    return scalar_or_array(np.where(seen, e, 0.0))


def in_field_of_view(camera_poses: Any, points: Any, fov: float | None) -> bool | np.ndarray:
    """Whether points fall inside the image of cameras panned to their actual angle.

    Parameters
    ----------
    camera_poses : array_like, shape (..., 3)
        ``(x, y, pan)``, pan in radians (the optical axis' bearing).
    points : array_like, shape (..., 2) or (..., 3)
        Target positions (a pose's angle is ignored); broadcast against the cameras.
    fov : float or None
        Full horizontal field of view, radians; None means unlimited.

    Returns
    -------
    bool or ndarray of bool
        ``|wrap(bearing - pan)| <= fov / 2``; a point at the camera counts as inside.

    Examples
    --------
    >>> in_field_of_view([0.0, 0.0, 0.0], [[1.0, 0.5], [1.0, 1.5], [-1.0, 0.0]], np.pi / 2)
    array([ True, False, False])
    """
    cam = as_points(camera_poses, "camera_poses", 3)
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 0 or pts.shape[-1] not in (2, 3):
        raise ParameterError(f"points must have shape (..., 2) or (..., 3), got shape {pts.shape}")
    pts = as_points(pts[..., :2], "points", 2)
    shape = np.broadcast_shapes(cam.shape[:-1], pts.shape[:-1])
    if fov is None or fov >= TWO_PI:
        out = np.ones(shape, dtype=bool)
    else:
        if not fov > 0:
            raise ParameterError(f"fov must be > 0, got {fov!r}")
        dx = pts[..., 0] - cam[..., 0]
        dy = pts[..., 1] - cam[..., 1]
        off = np.angle(np.exp(1j * (np.arctan2(dy, dx) - cam[..., 2])))
        out = (np.abs(off) <= 0.5 * fov + 1e-12) | ((dx == 0) & (dy == 0))
    return bool(out) if out.ndim == 0 else out


def evaluate_in_view(
    camera_poses: Any, targets: Any, spec: ViewSpec, world: Region | None = None
) -> float | FloatArray:
    """What a real panning camera scores: eq. (3), gated by occlusion and by its image.

    The facing term keeps the paper's aim-at-the-target geometry (eq. 2 with
    ``theta = theta_aim``); the pan angle only decides whether the target is in
    the image at all, using ``spec.fov``.

    Parameters
    ----------
    camera_poses : array_like, shape (..., 3)
        ``(x, y, pan)``.
    targets : array_like, shape (..., 3)
    spec : ViewSpec
    world : Region or None, optional

    Examples
    --------
    >>> from frontview import ViewSpec
    >>> spec = ViewSpec(2.0, 0.4, fov=np.pi / 3)
    >>> evaluate_in_view([[0.0, 2.0, -np.pi / 2], [0.0, 2.0, 0.0]], [0.0, 0.0, np.pi / 2], spec)
    array([1., 0.])
    """
    cam = as_points(camera_poses, "camera_poses", 3)
    e = np.asarray(evaluate_visible(cam[..., :2], targets, spec, world))
    inside = in_field_of_view(cam, targets, spec.fov)
    return scalar_or_array(np.where(inside, e, 0.0))
