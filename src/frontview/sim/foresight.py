"""Foresight in a crowd: the best clearance a robot can still keep (:func:`safety_field`).

Random walkers close pockets round robots that stand among them: the way out
is open seconds before the pocket closes, and a robot that checks only straight
commands over a few seconds (:func:`frontview.sim.give_way.give_way`) stays in
it until none is left (issue 16). The safety field looks further: it forecasts
each believed target walking straight at its believed velocity (the best
forecast of a random walk's mean), samples the forecast every ``layer``
seconds up to ``horizon``, and computes backwards, on a grid, the value

.. math::

    V_L(x) = c_L(x), \\qquad V_l(x) = \\min\\Big(c_l(x),
    \\max_{|y - x| \\le v\\,\\Delta} V_{l+1}(y)\\Big),

where ``c_l(x)`` is the distance from ``x`` to the nearest forecast target at
layer ``l`` less the clearance, and ``v`` the robots' speed: the largest
worst margin a robot at ``x`` at layer ``l`` can keep from then to the
horizon (a maximin path in space-time, the discrete viability value of the
crowd). Margins are capped at ``cap``: beyond it nothing matters. A robot
whose next step would leave it with a value below its margin drives instead
to the best cell within its reach (:meth:`SafetyField.escape`).

Ways out are ranked on a second value where each layer ahead costs a little
(``discount``): of two paths through the same gap, the one through it sooner
is the better. The last layer stands ``after``
seconds more while the targets walk on: a pocket that closes just beyond the
horizon is no refuge. This is a forecast, not the truth: walkers turn, and
the value can promise a way out that closes; the simulator leaves margins
for it (:mod:`frontview.sim.keep_clear`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .._validate import FloatArray
from ..errors import ParameterError
from ..world._geometry import point_segment_distance

__all__ = ["AFTER", "CAP", "CELL", "DISCOUNT", "HORIZON", "LAYER", "TIE", "SafetyField",
           "safety_field"]

HORIZON = 12.0
"""Seconds the field looks ahead."""
LAYER = 0.4
"""Seconds between the forecast's samples."""
CELL = 0.05
"""The grid's cell, m."""
AFTER = 8.0
"""Seconds beyond the horizon over which the last layer stands while the targets walk
on: without it a pocket that closes just after the horizon looks as good as open ground,
and a robot stays in it until its exits have shut."""
CAP = 0.5
"""Margins beyond this (m) count as this: far from every target nothing differs."""
TIE = 0.01
"""Metres: cells this close to the best value are equally good ways out."""
DISCOUNT = 0.0025
"""Metres per second ahead by which a margin counts less (:func:`safety_field`)."""


@dataclass(frozen=True)
class SafetyField:
    """The values ``V_l`` of :func:`safety_field` on a grid.

    Attributes
    ----------
    t0 : float
        Time of layer 0, s.
    layer : float
        Seconds between layers.
    origin : ndarray, shape (2,)
        Centre of cell ``[0, 0]``, m.
    cell : float
    speed : float
        The speed the value assumes, m/s.
    value : ndarray, shape (L + 1, ny, nx)
        ``value[l, j, i]``: the margin, m, a robot at cell ``(i, j)`` at
        ``t0 + l * layer`` can keep to the horizon. Outside the grid: ``cap``.
    cap : float
    order : ndarray, shape (L + 1, ny, nx)
        The same with each layer ahead costing ``discount * layer``: what
        :meth:`escape` ranks ways out by (of two paths through the same gap, the one
        through it sooner is the better), never what thresholds are read on.
    """

    t0: float
    layer: float
    origin: FloatArray
    cell: float
    speed: float
    value: FloatArray
    cap: float
    order: FloatArray

    def _index(self, t: float) -> int:
        return int(min(max(math.ceil((t - self.t0) / self.layer - 1e-9), 0),
                       len(self.value) - 1))

    def _cells(self, points: FloatArray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ij = np.rint((np.asarray(points, dtype=float) - self.origin) / self.cell).astype(np.int64)
        ny, nx = self.value.shape[1:]
        inside = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny)
        return np.clip(ij[:, 0], 0, nx - 1), np.clip(ij[:, 1], 0, ny - 1), inside

    def _around(self, points: FloatArray, radius: float, grid: FloatArray,
                ) -> tuple[FloatArray, FloatArray, np.ndarray]:
        """The cells within ``radius`` of each point's cell, ``(n, D, 2)``, their values in
        ``grid`` (one layer; ``cap`` off the grid), ``(n, D)``, and which points are on it."""
        k = int(radius / self.cell)
        dy, dx = np.mgrid[-k:k + 1, -k:k + 1]
        disc = dx ** 2 + dy ** 2 <= (radius / self.cell) ** 2 + 1e-9
        i, j, inside = self._cells(points)
        ny, nx = grid.shape
        ci, cj = i[:, None] + dx[disc][None], j[:, None] + dy[disc][None]
        on = (ci >= 0) & (ci < nx) & (cj >= 0) & (cj < ny)
        v = np.where(on, grid[np.clip(cj, 0, ny - 1), np.clip(ci, 0, nx - 1)], self.cap)
        return self.origin + self.cell * np.stack([ci, cj], axis=-1), v, inside

    def at(self, points: FloatArray, t: float, *, ranked: bool = False) -> FloatArray:
        """The value ``(n,)`` at ``points`` ``(n, 2)`` at time ``t`` (the first layer at
        or after it; the nearest cell); ``ranked``: :attr:`order`'s instead."""
        i, j, inside = self._cells(points)
        grid = self.order if ranked else self.value
        return np.where(inside, grid[self._index(t), j, i], self.cap)

    def arrival(self, t: float) -> float:
        """When, from ``t``, the way out of :meth:`escape` is to be reached: the layer a
        layer on (at most the horizon)."""
        return self.t0 + self._index(t + self.layer) * self.layer

    def nearest(self, points: FloatArray, t: float, level: float, radius: float) -> FloatArray:
        """Each point ``(n, 2)`` moved to the nearest cell within ``radius`` whose value at
        ``t`` is at least ``level`` (a point already there, off the grid, NaN or with no
        such cell stays)."""
        points = np.array(points, dtype=float)
        known: np.ndarray = np.asarray(np.isfinite(points).all(axis=1))
        low = known & (self.at(np.where(known[:, None], points, 0.0), t) < level)
        if not low.any():
            return points
        cells, v, _ = self._around(points[low], radius, self.value[self._index(t)])
        miss = np.hypot(*(cells - points[low][:, None]).transpose(2, 0, 1))
        pick = np.argmin(np.where(v >= level, miss, np.inf), axis=1)
        rows = np.arange(len(pick))
        found = v[rows, pick] >= level
        moved = points[low]
        moved[found] = cells[rows, pick][found]
        points[low] = moved
        return points

    def escape(self, points: FloatArray, t: float, prefer: FloatArray | None = None,
               ) -> tuple[FloatArray, FloatArray]:
        """The best cell within reach of each point by :meth:`arrival`, by :attr:`order`,
        and its :attr:`order`: ``(waypoints (n, 2), ranks (n,))`` (a point off the grid is
        its own waypoint, at ``cap``).

        Many cells share the best value (every path through the same gap does): among
        those within :data:`TIE` of it, the one nearest ``prefer`` ``(n, 2)`` (default:
        the point itself). A robot that prefers the cell ahead of it keeps to one way
        out instead of turning between equal ones.
        """
        l = self._index(t + self.layer)
        reach = self.speed * max(self.t0 + l * self.layer - t, 0.0)
        points = np.asarray(points, dtype=float)
        cells, v, inside = self._around(points, reach, self.order[l])
        target = points if prefer is None else np.asarray(prefer, dtype=float)
        miss = np.hypot(*(cells - target[:, None]).transpose(2, 0, 1))
        good = v >= v.max(axis=1, keepdims=True) - TIE
        best = np.argmin(np.where(good, miss, np.inf), axis=1)
        rows = np.arange(len(best))
        out = np.where(inside[:, None], cells[rows, best], points)
        return out, np.where(inside, v[rows, best], self.cap)


def safety_field(
    positions: FloatArray, velocities: FloatArray, clearance: FloatArray | float, speed: float,
    t0: float = 0.0, *, horizon: float = HORIZON, layer: float = LAYER, cell: float = CELL,
    cap: float = CAP, after: float = AFTER, discount: float = DISCOUNT,
) -> SafetyField:
    """The safety field of targets walking straight from ``positions`` at ``velocities``.

    Parameters
    ----------
    positions, velocities : ndarray, shape (K, 2)
        The believed targets now (at ``t0``).
    clearance : float or ndarray, shape (K,)
        The distance, m, a robot's centre keeps from each target's centre.
    speed : float
        The robots' speed, m/s (> 0).
    t0 : float, optional
    horizon, layer, cell, cap : float, optional
        See :data:`HORIZON`, :data:`LAYER`, :data:`CELL`, :data:`CAP` (> 0; ``layer <=
        horizon``).
    after : float, optional
        :data:`AFTER` (>= 0): the last layer's margin is the least over this many
        seconds more of standing there, the targets walking on.
    discount : float, optional
        :data:`DISCOUNT` (>= 0, m/s), for :attr:`SafetyField.order`: there each
        layer's look ahead costs ``discount * layer``, ``V_l = min(c_l, max V_{l+1} -
        discount * layer)``. Without it every path through the same gap has the same
        value, and a robot that may leave now or later waits; with it, of two such
        paths the one through the gap sooner is the better (the gap narrows, and the
        forecast of it errs less). :attr:`SafetyField.value` has none: a margin held
        steady reads as itself.

    Returns
    -------
    SafetyField

    Examples
    --------
    A target walking at 0.2 m/s along x towards a robot 2 m ahead that drives at
    0.125 m/s, 1 m clearance: standing, the robot is caught at 10 s; stepping
    aside (the escape waypoint is sideways) it keeps 6 cm, as the straight
    sideways path does by hand (nearest at ``t = 7.2 s``: ``hypot(2 - 0.2 t,
    0.125 t) - 1 = 0.06``); 1.2 m to the side it has the cap.

    >>> f = safety_field([[0.0, 0.0]], [[0.2, 0.0]], 1.0, 0.125, horizon=20.0, cap=0.5,
    ...                  discount=0.0)
    >>> f.at([[2.0, 0.0], [2.0, 1.2]], 0.0).round(2)
    array([0.06, 0.5 ])
    >>> waypoint, value = f.escape(np.array([[2.0, 0.0]]), 0.0)
    >>> abs(waypoint).round(2), value.round(2)  # either side: the same
    (array([[2.  , 0.05]]), array([0.06]))
    """
    q = np.asarray(positions, dtype=float).reshape(-1, 2)
    u = np.asarray(velocities, dtype=float).reshape(-1, 2)
    rho = np.broadcast_to(np.asarray(clearance, dtype=float), (len(q),))
    for name, given in (("speed", speed), ("horizon", horizon), ("layer", layer),
                        ("cell", cell), ("cap", cap)):
        if not (math.isfinite(given) and given > 0.0):
            raise ParameterError(f"safety_field {name} must be a finite number > 0, got "
                                 f"{given!r}")
    for name, given in (("after", after), ("discount", discount)):
        if not (math.isfinite(given) and given >= 0.0):
            raise ParameterError(f"safety_field {name} must be a finite number >= 0, got "
                                 f"{given!r}")
    if speed * layer < cell:
        raise ParameterError(f"safety_field needs speed * layer >= cell (a layer's reach at "
                             f"least one cell), got {speed!r} * {layer!r} < {cell!r}")
    if layer > horizon:
        raise ParameterError(f"safety_field layer must be at most the horizon ({horizon!r}), "
                             f"got {layer!r}")
    if len(u) != len(q) or not (np.all(np.isfinite(q)) and np.all(np.isfinite(u))
                                and np.all(np.isfinite(rho)) and np.all(rho >= 0.0)):
        raise ParameterError("safety_field needs finite positions and velocities of one shape "
                             "and clearances >= 0")
    n_layers = round(horizon / layer)
    times = np.arange(n_layers + 1) * layer
    if not len(q):
        value = np.full((n_layers + 1, 1, 1), cap)
        return SafetyField(float(t0), layer, np.zeros(2), cell, float(speed), value, cap,
                           value.copy())
    ahead = q[None] + u[None] * times[:, None, None]  # (L + 1, K, 2)
    beyond = ahead[-1] + u * after  # where the last layer's walk on ends
    pad = float(rho.max()) + cap + cell
    both = np.concatenate([ahead.reshape(-1, 2), beyond])
    lo, hi = both.min(axis=0) - pad, both.max(axis=0) + pad
    nx, ny = (np.ceil((hi - lo) / cell).astype(int) + 1)
    margin = np.full((n_layers + 1, ny, nx), cap)
    k = math.ceil(pad / cell)
    # a slice per layer and target: patches overlap, and fancy-indexed scatters over all
    # layers at once measured 3x slower than these views
    for l in range(n_layers + 1):
        centre = np.rint((ahead[l] - lo) / cell).astype(np.int64)
        for c, (i, j) in enumerate(centre):
            i0, i1, j0, j1 = max(i - k, 0), min(i + k + 1, nx), max(j - k, 0), min(j + k + 1, ny)
            gx = lo[0] + np.arange(i0, i1) * cell
            gy = lo[1] + np.arange(j0, j1) * cell
            d = np.hypot(gx[None, :] - ahead[l, c, 0], gy[:, None] - ahead[l, c, 1]) - rho[c]
            np.minimum(margin[l, j0:j1, i0:i1], d, out=margin[l, j0:j1, i0:i1])
    if after > 0.0:  # the last layer: standing on while the targets walk on
        _walk_on(margin[-1], lo, cell, ahead[-1], u * after, rho, pad)
    r = speed * layer / cell
    kk = int(r)
    dy, dx = np.mgrid[-kk:kk + 1, -kk:kk + 1]
    foot = dx ** 2 + dy ** 2 <= r ** 2 + 1e-9
    value, order = margin, margin.copy()
    for l in range(n_layers - 1, -1, -1):
        for grid, cost in ((value, 0.0), (order, discount * layer)):
            reach = ndimage.grey_dilation(grid[l + 1], footprint=foot, mode="constant",
                                          cval=cap)
            np.minimum(grid[l], reach - cost, out=grid[l])
    return SafetyField(float(t0), layer, lo.copy(), cell, float(speed), value, cap, order)


def _walk_on(margin: FloatArray, lo: FloatArray, cell: float, start: FloatArray,
             walk: FloatArray, rho: FloatArray, pad: float) -> None:
    """Lower ``margin`` (one layer, in place) to each cell's distance from each target's
    segment ``start`` to ``start + walk``, less its clearance."""
    ny, nx = margin.shape
    for c in range(len(start)):
        seg = np.array([[start[c], start[c] + walk[c]]])
        i0, j0 = np.floor((seg[0].min(axis=0) - pad - lo) / cell).astype(int)
        i1, j1 = np.ceil((seg[0].max(axis=0) + pad - lo) / cell).astype(int) + 1
        i0, j0, i1, j1 = max(i0, 0), max(j0, 0), min(i1, nx), min(j1, ny)
        gx, gy = np.meshgrid(lo[0] + np.arange(i0, i1) * cell, lo[1] + np.arange(j0, j1) * cell)
        d = point_segment_distance(np.column_stack([gx.ravel(), gy.ravel()]), seg)
        np.minimum(margin[j0:j1, i0:i1], d.reshape(gx.shape) - rho[c],
                   out=margin[j0:j1, i0:i1])
