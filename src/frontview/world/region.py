"""The region S of the paper (Section II): a polygon with obstacles, entrances and exits.

A :class:`Region` is built from plain coordinate lists, the form a scenario
file holds, and checked once: a self-intersecting outline, an obstacle that
reaches outside S or an entrance that is not on the boundary raises a
:class:`~frontview.errors.ScenarioError` naming the field. The free space is
S minus the union of the obstacles (overlapping obstacles merge); it is kept
as a prepared shapely geometry for point queries, and as an ``(E, 2, 2)``
array of its boundary edges, walls and obstacle sides alike, for the
vectorised visibility, placement and navigation kernels.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from numpy.typing import ArrayLike
from shapely.geometry import LineString, Polygon
from shapely.geometry.base import BaseGeometry

from .._validate import FloatArray, as_points
from ..errors import ParameterError, ScenarioError
from ..rng import Seed, make_rng
from ._fields import _field_path, _FieldError, _ring, _shape
from ._geometry import point_segment_distance, polygon_parts, ring_edges
from .portal import Portal, _portals

__all__ = ["Portal", "Region"]

#: Relative tolerance (of the region's diameter) for "on the boundary" tests.
BOUNDARY_RTOL = 1e-7
#: :meth:`Region.nearest_free` lands this far (times the diameter) inside the free space.
NEAREST_INSET_RTOL = 1e-9
_MAPPING_KEYS = ("boundary", "obstacles", "entrances", "exits")


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)
class Region:
    """The region S: an outer polygon, obstacles inside it, named entrances and exits.

    Parameters
    ----------
    boundary : array_like, shape (N, 2)
        Outline of S, metres, as a simple polygon (either orientation; a closing
        repeat of the first point is dropped).
    obstacles : sequence of array_like (M_i, 2), optional
        Obstacle outlines, each a simple polygon covered by S. They may touch the
        boundary and each other; overlapping ones merge.
    entrances, exits : mapping of str to (2, 2) segments, or sequence of Portal
        Doorways on the outer boundary, by name. A name may be both an entrance
        and an exit; within one kind names are unique. (Typed code passes a
        tuple of :class:`Portal`, or uses :meth:`from_mapping`.)

    After construction ``boundary`` is a read-only (N, 2) float array,
    ``obstacles`` a tuple of such arrays and ``entrances`` / ``exits`` tuples of
    :class:`Portal`.

    Raises
    ------
    ScenarioError
        Naming the field, e.g. ``Region.obstacles[2] is not inside Region.boundary``.

    Examples
    --------
    A 10 m x 8 m room with a pillar and a door in its south wall:

    >>> room = Region(
    ...     boundary=[[0, 0], [10, 0], [10, 8], [0, 8]],
    ...     obstacles=[[[4, 3], [6, 3], [6, 5], [4, 5]]],
    ...     entrances={"south": [[1, 0], [2, 0]]},
    ... )
    >>> room
    Region(area=76, n_obstacles=1, n_edges=8, entrances=['south'], exits=[])
    >>> room.is_free([[1.0, 1.0], [5.0, 4.0]])
    array([ True, False])
    >>> Region(boundary=[[0, 0], [1, 1], [1, 0], [0, 1]])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    frontview.errors.ScenarioError: Region.boundary is not a simple polygon: Self-intersection...
    """

    boundary: ArrayLike
    obstacles: Sequence[ArrayLike] = ()
    entrances: tuple[Portal, ...] = ()
    exits: tuple[Portal, ...] = ()
    _outer: Polygon = field(init=False, repr=False)
    _free: BaseGeometry = field(init=False, repr=False)
    _edges: FloatArray = field(init=False, repr=False)
    _inward: dict[str, FloatArray] = field(init=False, repr=False)
    _eroded: dict[float, BaseGeometry] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        boundary = _ring(self.boundary, "boundary")
        if isinstance(self.obstacles, np.ndarray) and self.obstacles.ndim == 2:
            raise _FieldError("obstacles", "must be a list of polygons, got one (N, 2) array")
        if not isinstance(self.obstacles, Sequence | np.ndarray):
            raise _FieldError("obstacles", f"must be a list of polygons, got {self.obstacles!r}")
        obstacles = tuple(_ring(o, f"obstacles[{i}]") for i, o in enumerate(self.obstacles))
        entrances = _portals(self.entrances, "entrances")
        exits = _portals(self.exits, "exits")
        outer = Polygon(boundary)
        for i, obs in enumerate(obstacles):
            if not outer.covers(Polygon(obs)):
                raise _FieldError(
                    f"obstacles[{i}]", "is not inside Region.boundary (it reaches outside S)"
                )
        blocked = shapely.union_all([Polygon(o) for o in obstacles]) if obstacles else None
        free = outer if blocked is None else outer.difference(blocked)
        # obstacles touching along an edge can leave stray lines or points in the difference
        free = shapely.multipolygons(polygon_parts(free)) if free.geom_type != "Polygon" else free
        if not free.area > 0.0:
            raise _FieldError("obstacles", "leave no free space in S")
        free = shapely.orient_polygons(free)  # exteriors CCW, holes CW: free space on the left
        shapely.prepare(free)
        set_(self, "boundary", boundary)
        set_(self, "obstacles", obstacles)
        set_(self, "entrances", entrances)
        set_(self, "exits", exits)
        set_(self, "_outer", outer)
        set_(self, "_free", free)
        set_(self, "_edges", ring_edges(free))
        set_(self, "_eroded", {})
        inward: dict[str, FloatArray] = {}
        for kind, portals in (("entrances", entrances), ("exits", exits)):
            for p in portals:
                inward[f"{kind}:{p.name}"] = self._check_portal(p, f"{kind}[{p.name!r}]")
        set_(self, "_inward", inward)

    def _check_portal(self, portal: Portal, path: str) -> FloatArray:
        """Validate a doorway against S; return its unit inward normal."""
        tol = BOUNDARY_RTOL * self.diameter
        seg = LineString(portal.segment)
        if not self._outer.exterior.buffer(tol).covers(seg):
            raise _FieldError(path, f"{portal.segment.tolist()} is not on the outer boundary of S")
        along = shapely.intersection(self._free.boundary.buffer(tol), seg).length
        if along < (1.0 - 1e-6) * portal.length:
            raise _FieldError(path, "is blocked by an obstacle over part of its width")
        d = (portal.segment[1] - portal.segment[0]) / portal.length
        normal = np.array([-d[1], d[0]])
        probe = portal.midpoint + 1e3 * tol * normal
        if not shapely.contains_xy(self._outer, probe[0], probe[1]):
            normal = -normal
        return normal

    # -- construction from and to plain data -------------------------------------------

    @classmethod
    def from_mapping(cls, data: Any, *, where: str = "world") -> Region:
        """Build a Region from the plain structure of a scenario file.

        Parameters
        ----------
        data : mapping
            ``boundary``: list of ``[x, y]``; ``obstacles`` (optional): list whose
            items are a list of ``[x, y]``, ``{"rect": [xmin, ymin, xmax, ymax]}`` or
            ``{"circle": [x, y, radius]}`` (a 16-gon, or ``"sides": n``);
            ``entrances`` / ``exits`` (optional): mapping of name to
            ``[[x0, y0], [x1, y1]]``.
        where : str, optional
            Key path of ``data`` in the file, prefixed to error messages.

        Raises
        ------
        ScenarioError
            Naming the key path, e.g. ``world.obstacles[1].rect must be
            [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, ...``;
            an unknown key gets a suggestion.

        Examples
        --------
        >>> r = Region.from_mapping({
        ...     "boundary": [[0, 0], [6, 0], [6, 4], [0, 4]],
        ...     "obstacles": [{"rect": [1, 1, 2, 2]}, {"circle": [4, 2, 0.5]}],
        ...     "exits": {"east": [[6, 1], [6, 3]]},
        ... })
        >>> len(r.obstacles), [p.name for p in r.exits]
        (2, ['east'])
        >>> Region.from_mapping({"boundary": [[0, 0], [1, 0], [1, 1]], "obstacle": []})
        Traceback (most recent call last):
        ...
        frontview.errors.ScenarioError: world.obstacle is not a known key; did you mean 'obstacles'?
        """
        if not isinstance(data, Mapping):
            raise ScenarioError(f"{where} must be a mapping with a 'boundary', got {data!r}")
        for key in data:
            if key not in _MAPPING_KEYS:
                close = difflib.get_close_matches(str(key), _MAPPING_KEYS, n=1)
                hint = (
                    f"; did you mean {close[0]!r}?" if close
                    else f"; known keys: {list(_MAPPING_KEYS)}"
                )
                raise ScenarioError(f"{where}.{key} is not a known key{hint}")
        if "boundary" not in data:
            raise ScenarioError(f"{where}.boundary is missing (a list of [x, y] points)")
        raw_obstacles = data.get("obstacles") or []
        if not isinstance(raw_obstacles, Sequence) or isinstance(raw_obstacles, str):
            raise ScenarioError(f"{where}.obstacles must be a list, got {raw_obstacles!r}")
        for i, o in enumerate(raw_obstacles):
            if isinstance(o, Mapping) and not o:  # degenerate: no shape key at all
                raise ScenarioError(
                    f"{where}.obstacles[{i}] is an empty mapping; expected a list of [x, y], "
                    "{rect: [...]} or {circle: [x, y, r]}"
                )
        obstacles = [_shape(o, f"{where}.obstacles[{i}]") for i, o in enumerate(raw_obstacles)]
        try:
            portals = {}
            for kind in ("entrances", "exits"):
                raw = data.get(kind) or {}
                if not isinstance(raw, Mapping):
                    raise ScenarioError(
                        f"{where}.{kind} must map names to [[x0, y0], [x1, y1]], got {raw!r}"
                    )
                portals[kind] = _portals(raw, kind)
            return cls(
                boundary=data["boundary"],
                obstacles=tuple(obstacles),
                entrances=portals["entrances"],
                exits=portals["exits"],
            )
        except ScenarioError as exc:
            field_path = _field_path(exc)
            if field_path is None:
                raise
            raise ScenarioError(f"{where}.{field_path[0]} {field_path[1]}") from None

    def to_mapping(self) -> dict[str, Any]:
        """The plain structure :meth:`from_mapping` reads (floats, lists, dicts).

        Examples
        --------
        >>> r = Region(boundary=[[0, 0], [2, 0], [2, 1]])
        >>> Region.from_mapping(r.to_mapping()).to_mapping() == r.to_mapping()
        True
        """
        return {
            "boundary": np.asarray(self.boundary).tolist(),
            "obstacles": [np.asarray(o).tolist() for o in self.obstacles],
            "entrances": {p.name: p.segment.tolist() for p in self.entrances},
            "exits": {p.name: p.segment.tolist() for p in self.exits},
        }

    @classmethod
    def from_polygon(
        cls,
        polygon: Polygon,
        *,
        obstacles: Sequence[Any] = (),
        entrances: Any = (),
        exits: Any = (),
    ) -> Region:
        """Build a Region from a shapely Polygon whose holes are obstacles.

        Examples
        --------
        >>> from shapely.geometry import box
        >>> r = Region.from_polygon(box(0, 0, 4, 4).difference(box(1, 1, 2, 2)))
        >>> len(r.obstacles), r.area
        (1, 15.0)
        """
        if not isinstance(polygon, Polygon):
            raise _FieldError(
                "boundary", f"must be a shapely Polygon, got {type(polygon).__name__}"
            )
        holes = [np.asarray(h.coords) for h in polygon.interiors]
        return cls(
            boundary=np.asarray(polygon.exterior.coords),
            obstacles=(*holes, *obstacles),
            entrances=entrances,
            exits=exits,
        )

    # -- geometry ------------------------------------------------------------------------

    @property
    def outer(self) -> Polygon:
        """S without its obstacles (shapely Polygon)."""
        return self._outer

    @property
    def free_space(self) -> BaseGeometry:
        """S minus the obstacles: a prepared shapely Polygon (or MultiPolygon)."""
        return self._free

    @property
    def edges(self) -> FloatArray:
        """Walls and obstacle sides of the free space, shape (E, 2, 2), free space on their left."""
        return self._edges

    @property
    def vertices(self) -> FloatArray:
        """Corners of the free space, shape (E, 2) (each edge's start)."""
        return self._edges[:, 0]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of S."""
        xmin, ymin, xmax, ymax = self._outer.bounds
        return float(xmin), float(ymin), float(xmax), float(ymax)

    @property
    def diameter(self) -> float:
        """Diagonal of the bounding box of S, the length scale of the tolerances."""
        xmin, ymin, xmax, ymax = self.bounds
        return math.hypot(xmax - xmin, ymax - ymin)

    @property
    def area(self) -> float:
        """Area of the free space, square metres."""
        return float(self._free.area)

    def eroded(self, clearance: float) -> BaseGeometry:
        """Free space shrunk by ``clearance``: where a disc of that radius fits (cached).

        Corners are mitred rather than rounded, so the shrunk space is a polygon
        with the obstacles' own corners (what the roadmap needs); it is
        slightly conservative at convex obstacle corners.
        """
        if not clearance >= 0.0 or not math.isfinite(clearance):
            raise ParameterError(f"clearance must be a finite number >= 0, got {clearance!r}")
        key = float(clearance)
        if key not in self._eroded:
            geom = self._free if key == 0.0 else self._free.buffer(-key, join_style="mitre")
            geom = shapely.orient_polygons(geom)
            shapely.prepare(geom)
            self._eroded[key] = geom
        return self._eroded[key]

    def is_free(self, points: Any, *, clearance: float = 0.0) -> bool | np.ndarray:
        """Whether points lie in the closed free space (and ``clearance`` from every wall).

        Parameters
        ----------
        points : array_like, shape (..., 2)
        clearance : float, optional
            Required distance to walls and obstacles (a robot's radius). The test
            uses the mitred :meth:`eroded` space, which is slightly conservative
            next to convex obstacle corners.

        Returns
        -------
        bool or ndarray of bool, shape (...)

        Examples
        --------
        >>> room = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]])
        >>> room.is_free([0.2, 2.0]), room.is_free([0.2, 2.0], clearance=0.5)
        (True, False)
        """
        pts = as_points(points, "points", 2)
        geom = self.eroded(clearance)
        out = shapely.intersects_xy(geom, pts[..., 0], pts[..., 1])
        return bool(out) if out.ndim == 0 else np.asarray(out)

    def wall_distance(self, points: Any) -> float | FloatArray:
        """Signed distance to the nearest wall or obstacle: > 0 in free space, < 0 outside.

        Examples
        --------
        >>> room = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]])
        >>> room.wall_distance([[1.0, 2.0], [-0.5, 2.0]]).tolist()
        [1.0, -0.5]
        """
        pts = as_points(points, "points", 2)
        flat = pts.reshape(-1, 2)
        dist = point_segment_distance(flat, self._edges)
        inside = shapely.intersects_xy(self._free, flat[:, 0], flat[:, 1])
        out = np.where(inside, dist, -dist).reshape(pts.shape[:-1])
        return float(out) if out.ndim == 0 else out

    def nearest_free(self, points: Any, *, clearance: float = 0.0) -> FloatArray:
        """The nearest point of the (shrunk) free space to each point (free points stay put).

        A point outside lands ``1e-9`` times the region's diameter inside, so
        that it tests as free despite rounding.

        Examples
        --------
        >>> room = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]])
        >>> room.nearest_free([[5.0, 1.0], [1.0, 1.0]], clearance=0.5).round(6).tolist()
        [[3.5, 1.0], [1.0, 1.0]]
        """
        pts = as_points(points, "points", 2)
        flat = pts.reshape(-1, 2)
        inside = shapely.intersects_xy(self.eroded(clearance), flat[:, 0], flat[:, 1])
        out = flat.copy()
        if not inside.all():
            # aim a hair inside, so that the rounded result still tests as free
            geom = self.eroded(clearance + NEAREST_INSET_RTOL * self.diameter)
            outside = shapely.points(flat[~inside])
            lines = shapely.shortest_line(outside, geom)
            out[~inside] = shapely.get_coordinates(lines).reshape(-1, 2, 2)[:, 1]
        return out.reshape(pts.shape)

    def sample_free(self, n: int, *, seed: Seed = None, clearance: float = 0.0) -> FloatArray:
        """``n`` points uniformly distributed over the (shrunk) free space, shape (n, 2).

        Examples
        --------
        >>> room = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]])
        >>> pts = room.sample_free(100, seed=1, clearance=1.0)
        >>> bool(((pts >= 1.0) & (pts <= 3.0)).all())
        True
        """
        if not isinstance(n, int | np.integer) or n < 0:
            raise ParameterError(f"n must be an integer >= 0, got {n!r}")
        rng = make_rng(seed)
        geom = self.eroded(clearance)
        if geom.is_empty:
            raise ParameterError(f"no free space is {clearance} m away from every wall")
        xmin, ymin, xmax, ymax = geom.bounds
        share = geom.area / max((xmax - xmin) * (ymax - ymin), 1e-300)
        got: list[FloatArray] = []
        have = 0
        while have < n:
            want = int(1.2 * (n - have) / share) + 16
            cand = rng.uniform([xmin, ymin], [xmax, ymax], (want, 2))
            cand = cand[shapely.intersects_xy(geom, cand[:, 0], cand[:, 1])]
            got.append(cand)
            have += len(cand)
        return np.concatenate(got)[:n] if got else np.zeros((0, 2))

    # -- entrances and exits ---------------------------------------------------------------

    def portal(self, name: str, *, kind: str | None = None) -> Portal:
        """The entrance or exit called ``name`` (``kind`` "entrance" or "exit" to choose)."""
        kinds = {"entrance": self.entrances, "exit": self.exits}
        if kind is not None and kind not in kinds:
            raise ParameterError(f"kind must be 'entrance', 'exit' or None, got {kind!r}")
        for k, portals in kinds.items():
            if kind in (None, k):
                for p in portals:
                    if p.name == name:
                        return p
        known = sorted({p.name for p in (*self.entrances, *self.exits)})
        close = difflib.get_close_matches(name, known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else f"; known: {known}"
        raise KeyError(f"no {kind or 'entrance or exit'} named {name!r}{hint}")

    def inward_normal(self, portal: Portal | str) -> FloatArray:
        """Unit vector from the doorway into S, shape (2,)."""
        p = self.portal(portal) if isinstance(portal, str) else portal
        for kind in ("entrances", "exits"):
            key = f"{kind}:{p.name}"
            if key in self._inward and p in getattr(self, kind):
                return self._inward[key].copy()
        raise KeyError(f"{p!r} is not a doorway of this region")

    def sample_portal(
        self, portal: Portal | str, n: int, *, seed: Seed = None, inset: float = 0.0
    ) -> FloatArray:
        """``n`` points spread uniformly across a doorway, ``inset`` metres inside S.

        Targets enter at such points; with ``inset`` equal to their radius they
        start clear of the wall.

        Examples
        --------
        >>> room = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]],
        ...               entrances={"s": [[1, 0], [3, 0]]})
        >>> pts = room.sample_portal("s", 5, seed=0, inset=0.5)
        >>> pts[:, 1].tolist()
        [0.5, 0.5, 0.5, 0.5, 0.5]
        """
        p = self.portal(portal) if isinstance(portal, str) else portal
        if not inset >= 0.0 or not math.isfinite(inset):
            raise ParameterError(f"inset must be a finite number >= 0, got {inset!r}")
        u = make_rng(seed).uniform(0.0, 1.0, n)
        a, b = p.segment
        return a + u[:, None] * (b - a) + inset * self.inward_normal(p)

    def __repr__(self) -> str:
        return (
            f"Region(area={self.area:.6g}, n_obstacles={len(self.obstacles)}, "
            f"n_edges={len(self._edges)}, entrances={[p.name for p in self.entrances]}, "
            f"exits={[p.name for p in self.exits]})"
        )
