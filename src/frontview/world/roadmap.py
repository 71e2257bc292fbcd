"""Shortest collision-free paths: a visibility graph of the free space shrunk by the robot's size.

A disc robot of radius ``r`` can be treated as a point in the free space
eroded by ``r`` (its configuration space). There, a shortest path is a
polyline that bends only at reflex corners (corners where the free space is
locally non-convex, i.e. the obstacles' convex corners), so the graph has one
node per reflex corner and an edge between every pair that see each other.
The erosion uses mitred joins: obstacle corners stay corners (a rounded
erosion would add many nodes), at the cost of a small detour around sharp
corners. Shortest paths come from the node-to-node distances of
:func:`scipy.sparse.csgraph.dijkstra` (computed once), all robots of a team in
one call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from .._validate import FloatArray, as_points
from ..errors import PlanningError
from . import _kernels
from ._geometry import EdgeIndex, polygon_parts, ring_edges
from .region import Region

__all__ = ["Path", "Roadmap"]

_ZERO_LENGTH = 1e-12  # csgraph reads an explicit 0 weight as "no edge"


@dataclass(frozen=True, repr=False)
class Path:
    """A collision-free polyline from a start to a goal.

    Attributes
    ----------
    waypoints : ndarray, shape (n, 2)
        From the start (first) to the goal (last). When the start or goal was
        closer to a wall than the roadmap's clearance, the second (or last)
        point is its nearest point at that clearance.
    length : float
        Total length, metres; ``inf`` if no path was found.
    found : bool
        False when the goal is in a part of S the start cannot reach (then
        ``waypoints`` holds only the start).
    """

    waypoints: FloatArray
    length: float
    found: bool

    def __repr__(self) -> str:
        return (
            f"Path(n_waypoints={len(self.waypoints)}, length={self.length:.6g}, "
            f"found={self.found})"
        )


class Roadmap:
    """Visibility graph of a region for disc robots of a given clearance.

    Parameters
    ----------
    world : Region
    clearance : float
        Distance the path keeps from every wall and obstacle (the robot's
        radius plus a margin), metres.

    Attributes
    ----------
    nodes : ndarray, shape (V, 2)
        Reflex corners of the shrunk free space.
    space : shapely geometry
        The free space shrunk by ``clearance``.

    Examples
    --------
    A 1 m pillar between start and goal; robots keep 0.5 m from it:

    >>> room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    ...               obstacles=[[[4.5, 2.5], [5.5, 2.5], [5.5, 3.5], [4.5, 3.5]]])
    >>> roadmap = Roadmap(room, 0.5)
    >>> len(roadmap.nodes)
    4
    >>> path = roadmap.shortest_path([1.0, 2.5], [9.0, 3.0])
    >>> path.waypoints.round(3).tolist()
    [[1.0, 2.5], [4.0, 2.0], [6.0, 2.0], [9.0, 3.0]]
    >>> round(path.length, 6)  # sqrt(3^2 + 0.5^2) + 2 + sqrt(3^2 + 1^2)
    8.203659
    """

    def __init__(self, world: Region, clearance: float) -> None:
        if not isinstance(clearance, int | float) or not math.isfinite(clearance) or clearance < 0:
            raise PlanningError(
                f"Roadmap.clearance must be a finite number >= 0, got {clearance!r}"
            )
        space = world.eroded(float(clearance))
        if space.is_empty:
            raise PlanningError(
                f"Roadmap.clearance {clearance!r} leaves no room: "
                "no point of S is that far from the walls"
            )
        self.world = world
        self.clearance = float(clearance)
        self.space = space
        self._edges = ring_edges(space)
        self._sight = EdgeIndex(self._edges)
        self.nodes = _reflex_corners(space)
        v = len(self.nodes)
        i, j = np.triu_indices(v, 1)
        seen = self._visible(self.nodes[i], self.nodes[j])
        i, j = i[seen], j[seen]
        w = np.hypot(*(self.nodes[i] - self.nodes[j]).T) + _ZERO_LENGTH
        self._pairs = (np.concatenate([i, j]), np.concatenate([j, i]), np.concatenate([w, w]))
        self._between: tuple[FloatArray, np.ndarray] | None = None
        self._node_paths()  # node-to-node distances with the graph, not in a robot's first step

    def __repr__(self) -> str:
        return (
            f"Roadmap(clearance={self.clearance:g}, n_nodes={len(self.nodes)}, "
            f"n_links={len(self._pairs[0]) // 2})"
        )

    @property
    def n_links(self) -> int:
        """Number of node pairs that see each other."""
        return len(self._pairs[0]) // 2

    def _visible(self, p: FloatArray, q: FloatArray) -> np.ndarray:
        """Whether segments p -> q lie in the shrunk free space (both ends assumed in it).

        The numpy crossing test rejects most blocked pairs; the rest, which can
        touch corners exactly (paths run along walls and through corners), get
        shapely's exact ``covers``, but for those the compiled kernels find
        clear of every edge and vertex by a margin.
        """
        out = ~self._sight.crosses(p, q)
        if out.any():
            # clear of every edge and vertex by a margin: in the space without asking shapely
            exact = out.copy()
            exact[out] = ~self._sight.surely_inside(p[out], q[out])
        else:
            exact = out
        if exact.any():
            same = np.all(p[exact] == q[exact], axis=1)
            lines = shapely.linestrings(np.stack([p[exact], q[exact]], axis=1))
            ok = shapely.covers(self.space, lines)
            if same.any():
                ok[same] = shapely.intersects_xy(self.space, p[exact][same, 0],
                                                 p[exact][same, 1])
            out[exact] = ok
        return out

    def shortest_path(self, start: Any, goal: Any) -> Path:
        """The shortest path from ``start`` to ``goal`` (each shape (2,)); as ``shortest_paths``."""
        s = as_points(start, "start", 2)
        g = as_points(goal, "goal", 2)
        if s.shape != (2,) or g.shape != (2,):
            raise PlanningError(f"start and goal must have shape (2,), got {s.shape} and {g.shape}")
        return self.shortest_paths(s[None], g[None])[0]

    def shortest_paths(self, starts: Any, goals: Any) -> list[Path]:
        """Shortest paths for M robots at once.

        Parameters
        ----------
        starts, goals : array_like, shape (M, 2)

        Returns
        -------
        list of Path, length M
        """
        s0 = as_points(starts, "starts", 2)
        g0 = as_points(goals, "goals", 2)
        if s0.ndim != 2 or g0.shape != s0.shape:
            raise PlanningError(
                f"starts and goals must both have shape (M, 2), got {s0.shape} and {g0.shape}"
            )
        routes = self._routes(s0, g0)
        out = []
        for i, pts in enumerate(routes):
            if pts is None:
                out.append(Path(s0[i][None].copy(), math.inf, False))
            else:
                out.append(Path(pts, float(np.hypot(*np.diff(pts, axis=0).T).sum()), True))
        return out

    def _routes(self, s0: FloatArray, g0: FloatArray) -> list[FloatArray | None]:
        """The waypoints of :meth:`shortest_paths` (validated input), None where not found."""
        pts, lengths = self._route_points(s0, g0)
        parts = np.split(pts, np.cumsum(lengths)[:-1]) if len(lengths) else []
        return [part if n else None for part, n in zip(parts, lengths.tolist(), strict=True)]

    def _route_points(self, s0: FloatArray, g0: FloatArray) -> tuple[FloatArray, np.ndarray]:
        """:meth:`_routes` flat: the routes' waypoints one after another, (n, 2), and each
        route's number of waypoints, (m,) (0: not found)."""
        m = len(s0)
        lengths = np.zeros(m, dtype=np.intp)
        if m == 0:
            return np.zeros((0, 2)), lengths
        # both ends surely with clearance and the goal surely in plain view (the kernels'
        # cheap tests, False when unsure): the path is start -> goal, no shapely needed
        plain = self._sight.plain_view(s0, g0)
        apart = np.any(g0 != s0, axis=1)
        lengths[plain] = 1 + apart[plain]
        rest = np.flatnonzero(~plain)
        exact = self._exact_routes(s0[rest], g0[rest]) if len(rest) else []
        for i, route in zip(rest.tolist(), exact, strict=True):
            lengths[i] = 0 if route is None else len(route)
        ends = np.cumsum(lengths)
        starts = ends - lengths
        out = np.empty((int(ends[-1]), 2))
        out[starts[plain]] = s0[plain]
        two = plain & apart
        out[starts[two] + 1] = g0[two]
        for i, route in zip(rest.tolist(), exact, strict=True):
            if route is not None:
                out[starts[i]:ends[i]] = route
        return out, lengths

    def _nearest_free(self, points: FloatArray) -> FloatArray:
        """``world.nearest_free(points, clearance=self.clearance)``, (n, 2): points the
        kernels' raster finds surely in the shrunk space stay put without asking shapely."""
        out = np.array(points, dtype=np.float64, copy=True)
        unsure = ~self._sight.surely_inside_points(out)
        if unsure.any():
            out[unsure] = self.world.nearest_free(out[unsure], clearance=self.clearance)
        return out

    def _exact_routes(self, s0: FloatArray, g0: FloatArray) -> list[FloatArray | None]:
        """:meth:`_routes` with shapely's exact tests (m > 0)."""
        m = len(s0)
        # points too close to a wall join the graph at their nearest point with clearance
        s, g = np.split(self._nearest_free(np.concatenate([s0, g0])), 2)
        # a goal in plain view is reached straight (the shortest path, and what Dijkstra
        # would return): only the others need the graph, which is what a robot tracking a
        # goal that moves a little every step saves
        direct = self._visible(s, g)
        routes: list[FloatArray | None] = [None] * m
        if direct.any():  # start (its nearest point with clearance), goal: no node between
            which = np.flatnonzero(direct)
            ends = np.stack([s0[which], s[which], g[which]], axis=1)
            kept = np.ones((len(which), 3), dtype=bool)
            kept[:, 0] = np.any(s[which] != s0[which], axis=1)
            kept[:, 2] = np.any(g[which] != s[which], axis=1)
            parts = np.split(ends[kept], np.cumsum(kept.sum(axis=1))[:-1])
            for i, pts in zip(which.tolist(), parts, strict=True):
                routes[i] = pts
        rest = np.flatnonzero(~direct)
        if not rest.size:
            return routes
        for i, chain in zip(rest.tolist(), self._chains(s[rest], g[rest]), strict=True):
            if chain is None:
                continue
            pts = np.concatenate([s[None, i], self.nodes[chain], g[None, i]])
            if not np.array_equal(s[i], s0[i]):
                pts = np.concatenate([s0[None, i], pts])
            keep = np.ones(len(pts), dtype=bool)
            keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
            routes[i] = pts[keep]
        return routes

    def _node_paths(self) -> tuple[FloatArray, np.ndarray]:
        """Shortest distances and predecessors between every pair of nodes (computed once)."""
        if self._between is None:
            v = len(self.nodes)
            i, j, w = self._pairs
            graph = coo_matrix((w + _ZERO_LENGTH, (i, j)), shape=(v, v)).tocsr()
            dist, pred = dijkstra(graph, directed=True, return_predecessors=True)
            self._between = (dist, pred)
        return self._between

    def _chains(self, s: FloatArray, g: FloatArray) -> list[list[int] | None]:
        """Roadmap nodes on the shortest path of each start-goal pair (None: unreachable).

        A path leaves its start for a node it sees, follows the node graph and
        reaches its goal from a node that sees it: the best first and last
        nodes come from the node-to-node distances, computed once per roadmap.
        """
        m, v = len(s), len(self.nodes)
        out: list[list[int] | None] = [None] * m
        if not v:
            return out
        between, pred = self._node_paths()
        si, ni = np.repeat(np.arange(m), v), np.tile(np.arange(v), m)
        # every start to every node and every node to every goal, in one sight test
        seen = self._visible(np.concatenate([s[si], self.nodes[ni]]),
                             np.concatenate([self.nodes[ni], g[si]]))
        leave = np.where(seen[:m * v].reshape(m, v),
                         np.hypot(*(s[si] - self.nodes[ni]).T).reshape(m, v) + _ZERO_LENGTH,
                         np.inf)
        reach = np.where(seen[m * v:].reshape(m, v),
                         np.hypot(*(self.nodes[ni] - g[si]).T).reshape(m, v) + _ZERO_LENGTH,
                         np.inf)
        fast = _kernels.load()
        step = max(1, (1 << 21) // (v * v))  # robots per (robots, v, v) block
        for lo in range(0, m, step):
            hi = min(lo + step, m)
            if fast is None:
                total = leave[lo:hi, :, None] + between[None] + reach[lo:hi, None, :]
                best = total.reshape(hi - lo, -1).argmin(axis=1)
            else:  # the same sums and the same first least one, without the block
                best = fast.best_pairs(leave[lo:hi], between, reach[lo:hi])
            for k, i in enumerate(range(lo, hi)):
                first, last = divmod(int(best[k]), v)
                if not np.isfinite(leave[i, first] + between[first, last] + reach[i, last]):
                    continue
                chain = [last]
                while chain[-1] != first:
                    chain.append(int(pred[first, chain[-1]]))
                out[i] = chain[::-1]
        return out

def _reflex_corners(space: Any) -> FloatArray:
    """Vertices where the free space turns right (it is on the left of its oriented rings)."""
    rings = shapely.get_rings(polygon_parts(space))
    out = []
    for ring in rings:
        c = np.asarray(ring.coords)[:-1]
        if len(c) < 3:
            continue
        e_in = c - np.roll(c, 1, axis=0)
        e_out = np.roll(c, -1, axis=0) - c
        turn = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
        out.append(c[turn < 0.0])
    return np.concatenate(out) if out else np.zeros((0, 2))
