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
to a way out within its reach (:meth:`SafetyField.escape`).

Ways out are ranked on a second field, the **risk**: the straight forecast is the
mean of a walk whose heading drifts, and a margin that is thin seconds ahead is
likely lost. Each target's true position is taken as normal about its forecast,
its error ``sigma(tau)`` growing with the look ahead ``tau``
(:func:`forecast_error`); ``P_l(x)`` is the chance that some target at layer ``l``
is within its clearance of ``x``, ``D_l(x)`` the expected depth inside the
clearances there, summed over the targets (:func:`expected_depth`), and with
``c_l = P_l + D_l / \\delta``

.. math::

    R_L(x) = \\Delta c_L(x) + a c_a(x), \\qquad R_l(x) = \\Delta c_l(x) +
    \\min_{|y - x| \\le v\\,\\Delta} R_{l+1}(y)

the least expected time, in seconds, a robot at ``x`` spends inside a clearance
from then to the horizon, each ``\\delta`` (:data:`DEPTH`) of depth counting one
second more (:attr:`SafetyField.risk`). ``c_a`` is the same for a robot standing
on over the ``after`` seconds ``a`` beyond the horizon while the targets walk on,
counted for all of them (a pocket that closes beyond the horizon is a trap).
Unlike the maximin value, the risk tells paths apart where the value ties (every
path through the same gap has the same worst margin, and with no way out left
every cell has the same):
it prefers a wide gap to a narrow one and leaving a closing pocket sooner, and
a robot that cannot stay out keeps as shallow as it can (with the chance alone,
every cell of a closed pocket is one second inside per second, and a robot drove
as deep as its task led it: 0.22 m from a target on the v3 suite's
``open-crowded``, where 0.5 m is the clearance). This is a forecast, not the
truth: the simulator leaves margins for it (:mod:`frontview.sim.keep_clear`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage, special

from .._validate import FloatArray
from ..errors import ParameterError
from ..world._geometry import point_segment_distance

__all__ = ["AFTER", "BLUR", "CAP", "CELL", "DEPTH", "ERROR_CAP", "HORIZON", "LAYER", "SPREAD",
           "TIE", "SafetyField", "breach_terms", "expected_depth", "forecast_error",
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
DEPTH = 0.1
"""Metres: the risk counts each second inside a clearance as one, plus one for every this
much of expected depth (a robot that cannot stay out stays as shallow as it can)."""
_ROOT_TWO_PI = math.sqrt(2.0 * math.pi)
_SURE = 1.0 - 1e-12
"""The largest chance of being inside that is logged (log(1 - 1) would be -inf)."""
TIE = 0.004
"""Seconds of risk: cells this close to the least are equally good ways out."""
SPREAD = 0.3
"""rad/sqrt(s): the drift of a target's heading the risk assumes (a random walk's heading
diffuses; :func:`forecast_error`)."""
BLUR = 0.02
"""Metres: the forecast's error now (the estimate and the grid's cell)."""
ERROR_CAP = 0.15
"""Metres: the largest forecast error the risk assumes. Beyond it the chance of a breach
is nearly flat in space and tells no way out from another; the cap keeps the risk's
reach (and its cost) to three of it beyond each clearance."""


def forecast_error(speed: FloatArray | float, tau: FloatArray | float, *, spread: float = SPREAD,
                   blur: float = BLUR, cap: float = ERROR_CAP) -> FloatArray:
    """The standard error, m, of a straight forecast ``tau`` seconds ahead of a target
    walking at ``speed`` whose heading drifts by ``spread`` rad/sqrt(s).

    A heading that is a Brownian motion turns the walk by ``spread * sqrt(s) * N(0, 1)``
    after ``s`` seconds; to first order the lateral error after ``tau`` is ``speed``
    times the integral of that, of variance ``speed^2 spread^2 tau^3 / 3``. Added to
    ``blur`` in quadrature, capped at ``cap``; broadcasts.

    Examples
    --------
    >>> float(forecast_error(0.08, 0.0))
    0.02
    >>> round(float(forecast_error(0.08, 3.0)), 4)  # sqrt(0.02^2 + 0.024^2 * 27 / 3)
    0.0747
    >>> float(forecast_error(0.08, 12.0))  # capped
    0.15
    """
    speed, tau = np.asarray(speed, dtype=float), np.asarray(tau, dtype=float)
    drift = (speed * spread) ** 2 * tau ** 3 / 3.0
    return np.asarray(np.minimum(np.sqrt(blur ** 2 + drift), cap))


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
    risk : ndarray, shape (L + 1, ny, nx)
        ``risk[l, j, i]``: the least expected seconds inside a clearance, from
        ``t0 + l * layer`` to the horizon, of a robot at cell ``(i, j)``, each
        :data:`DEPTH` of depth counting a second more (the module's ``R_l``); off
        the grid: 0. What :meth:`escape` ranks ways out by,
        never what thresholds are read on.
    """

    t0: float
    layer: float
    origin: FloatArray
    cell: float
    speed: float
    value: FloatArray
    cap: float
    risk: FloatArray

    def _index(self, t: float) -> int:
        return int(min(max(math.ceil((t - self.t0) / self.layer - 1e-9), 0),
                       len(self.value) - 1))

    def _cells(self, points: FloatArray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ij = np.rint((np.asarray(points, dtype=float) - self.origin) / self.cell).astype(np.int64)
        ny, nx = self.value.shape[1:]
        inside = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny)
        return np.clip(ij[:, 0], 0, nx - 1), np.clip(ij[:, 1], 0, ny - 1), inside

    def _around(self, points: FloatArray, radius: float, grid: FloatArray, fill: float,
                ) -> tuple[FloatArray, FloatArray, np.ndarray]:
        """The cells within ``radius`` of each point's cell, ``(n, D, 2)``, their values in
        ``grid`` (one layer; ``fill`` off the grid), ``(n, D)``, and which points are on
        it."""
        k = int(radius / self.cell)
        dy, dx = np.mgrid[-k:k + 1, -k:k + 1]
        disc = dx ** 2 + dy ** 2 <= (radius / self.cell) ** 2 + 1e-9
        i, j, inside = self._cells(points)
        ny, nx = grid.shape
        ci, cj = i[:, None] + dx[disc][None], j[:, None] + dy[disc][None]
        on = (ci >= 0) & (ci < nx) & (cj >= 0) & (cj < ny)
        v = np.where(on, grid[np.clip(cj, 0, ny - 1), np.clip(ci, 0, nx - 1)], fill)
        return self.origin + self.cell * np.stack([ci, cj], axis=-1), v, inside

    def at(self, points: FloatArray, t: float) -> FloatArray:
        """The value ``(n,)`` at ``points`` ``(n, 2)`` at time ``t`` (the first layer at
        or after it; the nearest cell)."""
        i, j, inside = self._cells(points)
        return np.where(inside, self.value[self._index(t), j, i], self.cap)

    def risk_at(self, points: FloatArray, t: float) -> FloatArray:
        """The risk ``(n,)`` (:attr:`risk`, s) at ``points`` ``(n, 2)`` at time ``t``, read as
        :meth:`at` reads the value (0 off the grid)."""
        i, j, inside = self._cells(points)
        return np.where(inside, self.risk[self._index(t), j, i], 0.0)

    def arrival(self, t: float) -> float:
        """When, from ``t``, the way out of :meth:`escape` is to be reached: the layer a
        layer on (at most the horizon)."""
        return self.t0 + self._index(t + self.layer) * self.layer

    def nearest(self, points: FloatArray, t: float, level: float, radius: float) -> FloatArray:
        """Each point ``(n, 2)`` moved to the nearest cell within ``radius`` whose value at
        ``t`` is at least ``level`` (a point already there, off the grid, NaN or with no
        such cell is NaN: it has no safe place near)."""
        points = np.array(points, dtype=float)
        known: np.ndarray = np.asarray(np.isfinite(points).all(axis=1))
        low = known & (self.at(np.where(known[:, None], points, 0.0), t) < level)
        if not low.any():
            return points
        cells, v, _ = self._around(points[low], radius, self.value[self._index(t)], self.cap)
        miss = np.hypot(*(cells - points[low][:, None]).transpose(2, 0, 1))
        pick = np.argmin(np.where(v >= level, miss, np.inf), axis=1)
        rows = np.arange(len(pick))
        found = v[rows, pick] >= level
        moved = points[low]
        moved[found] = cells[rows, pick][found]
        moved[~found] = np.nan
        points[low] = moved
        return points

    def escape(self, points: FloatArray, t: float, prefer: FloatArray | None = None, *,
               tie: FloatArray | float = TIE) -> tuple[FloatArray, FloatArray]:
        """The cell of least :attr:`risk` within reach of each point by :meth:`arrival`, and
        its risk: ``(waypoints (n, 2), risks (n,))`` (a point off the grid is its own
        waypoint, at 0).

        Among the cells within ``tie`` (s, scalar or ``(n,)``; default :data:`TIE`) of the
        least, the one nearest ``prefer`` ``(n, 2)`` (default: the point itself). A robot
        that prefers the cell ahead of it keeps to one way out instead of turning between
        equal ones; one with a task that prefers where its task leads gives up no more of it
        than ``tie`` allows.
        """
        l = self._index(t + self.layer)
        reach = self.speed * max(self.t0 + l * self.layer - t, 0.0)
        points = np.asarray(points, dtype=float)
        cells, risk, inside = self._around(points, reach, self.risk[l], 0.0)
        target = points if prefer is None else np.asarray(prefer, dtype=float)
        miss = np.hypot(*(cells - target[:, None]).transpose(2, 0, 1))
        good = risk <= risk.min(axis=1, keepdims=True) + np.reshape(tie, (-1, 1))
        best = np.argmin(np.where(good, miss, np.inf), axis=1)
        rows = np.arange(len(best))
        out = np.where(inside[:, None], cells[rows, best], points)
        return out, np.where(inside, risk[rows, best], 0.0)


def safety_field(
    positions: FloatArray, velocities: FloatArray, clearance: FloatArray | float, speed: float,
    t0: float = 0.0, *, horizon: float = HORIZON, layer: float = LAYER, cell: float = CELL,
    cap: float = CAP, after: float = AFTER, spread: float = SPREAD, blur: float = BLUR,
    error_cap: float = ERROR_CAP,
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
    spread, blur, error_cap : float, optional
        The forecast's error for :attr:`SafetyField.risk` (:func:`forecast_error`;
        :data:`SPREAD` >= 0, :data:`BLUR` > 0, :data:`ERROR_CAP` > 0); the walk on
        beyond the horizon has the horizon's error.

    Returns
    -------
    SafetyField

    Examples
    --------
    A target walking at 0.2 m/s along x towards a robot 2 m ahead that drives at
    0.125 m/s, 1 m clearance: standing, the robot is caught at 10 s; stepping
    aside it keeps 6 cm, as the straight sideways path does by hand (nearest at
    ``t = 7.2 s``: ``hypot(2 - 0.2 t, 0.125 t) - 1 = 0.06``); 1.2 m to the side
    it has the cap. The way of least risk is sideways, either way.

    >>> f = safety_field([[0.0, 0.0]], [[0.2, 0.0]], 1.0, 0.125, horizon=20.0, cap=0.5)
    >>> f.at([[2.0, 0.0], [2.0, 1.2]], 0.0).round(2)
    array([0.06, 0.5 ])
    >>> waypoint, risk = f.escape(np.array([[2.0, 0.0]]), 0.0)
    >>> abs(waypoint).round(2)
    array([[2.  , 0.05]])
    >>> bool(risk[0] < f.risk_at(np.array([[2.0, 0.0]]), 0.4)[0])  # less than standing
    True
    """
    q = np.asarray(positions, dtype=float).reshape(-1, 2)
    u = np.asarray(velocities, dtype=float).reshape(-1, 2)
    rho = np.broadcast_to(np.asarray(clearance, dtype=float), (len(q),))
    for name, given in (("speed", speed), ("horizon", horizon), ("layer", layer),
                        ("cell", cell), ("cap", cap)):
        if not (math.isfinite(given) and given > 0.0):
            raise ParameterError(f"safety_field {name} must be a finite number > 0, got "
                                 f"{given!r}")
    for name, given in (("after", after), ("spread", spread)):
        if not (math.isfinite(given) and given >= 0.0):
            raise ParameterError(f"safety_field {name} must be a finite number >= 0, got "
                                 f"{given!r}")
    for name, given in (("blur", blur), ("error_cap", error_cap)):
        if not (math.isfinite(given) and given > 0.0):
            raise ParameterError(f"safety_field {name} must be a finite number > 0, got "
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
    times = np.arange(n_layers + 1, dtype=np.float64) * layer
    if not len(q):
        value = np.full((n_layers + 1, 1, 1), cap)
        return SafetyField(float(t0), layer, np.zeros(2), cell, float(speed), value, cap,
                           np.zeros_like(value))
    ahead = q[None] + u[None] * times[:, None, None]  # (L + 1, K, 2)
    beyond = ahead[-1] + u * after  # where the last layer's walk on ends
    pad = float(rho.max()) + max(cap, 3.0 * error_cap) + cell
    both = np.concatenate([ahead.reshape(-1, 2), beyond])
    lo, hi = both.min(axis=0) - pad, both.max(axis=0) + pad
    nx, ny = (np.ceil((hi - lo) / cell).astype(int) + 1)
    error = forecast_error(np.hypot(u[:, 0], u[:, 1])[None], times[:, None], spread=spread,
                           blur=blur, cap=error_cap)  # (L + 1, K)
    margin = np.full((n_layers + 1, ny, nx), cap)
    # the risk's cost c_l = P_l + D_l / DEPTH: the targets independent, the chance that none is
    # inside is the product of each's chance of staying out
    log_out, depth = np.zeros_like(margin), np.zeros_like(margin)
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
            # the risk looks out to three errors beyond the clearance (within the patch)
            kr = math.ceil((rho[c] + 3.0 * error[l, c]) / cell)
            a0, a1 = max(i - kr, 0), min(i + kr + 1, nx)
            b0, b1 = max(j - kr, 0), min(j + kr + 1, ny)
            out, deep = breach_terms(-d[b0 - j0:b1 - j0, a0 - i0:a1 - i0], error[l, c])
            log_out[l, b0:b1, a0:a1] += out
            depth[l, b0:b1, a0:a1] += deep
    risk = layer * (np.asarray(-np.expm1(log_out)) + depth / DEPTH)
    if after > 0.0:  # the last layer: standing on while the targets walk on, and if caught,
        # inside for the rest of it
        _walk_on(margin[-1], lo, cell, ahead[-1], u * after, rho, pad)
        chance, deep = _chance_and_depth(-margin[-1], error[-1].max())
        risk[-1] += after * (chance + deep / DEPTH)
    r = speed * layer / cell
    kk = int(r)
    dy, dx = np.mgrid[-kk:kk + 1, -kk:kk + 1]
    foot = dx ** 2 + dy ** 2 <= r ** 2 + 1e-9
    value = margin
    for l in range(n_layers - 1, -1, -1):
        reach = ndimage.grey_dilation(value[l + 1], footprint=foot, mode="constant", cval=cap)
        np.minimum(value[l], reach, out=value[l])
        risk[l] += ndimage.grey_erosion(risk[l + 1], footprint=foot, mode="constant", cval=0.0)
    return SafetyField(float(t0), layer, lo.copy(), cell, float(speed), value, cap, risk)


def expected_depth(depth: FloatArray | float, sigma: FloatArray | float) -> FloatArray:
    """``E[max(0, depth + sigma Z)]``, ``Z`` standard normal: the expected depth inside a
    clearance of a point the forecast puts ``depth`` inside it (negative: outside), its
    error of standard deviation ``sigma`` (> 0); broadcasts.

    Examples
    --------
    On the clearance's edge, ``sigma / sqrt(2 pi)``; far inside, the depth; far outside,
    nothing:

    >>> expected_depth(np.array([0.0, 0.3, -0.3]), 0.05).round(5)
    array([0.01995, 0.3    , 0.     ])
    """
    return _chance_and_depth(depth, sigma)[1]


def breach_terms(depth: FloatArray | float, sigma: FloatArray | float,
                 ) -> tuple[FloatArray, FloatArray]:
    """One target's terms of the risk's cost at points the forecast puts ``depth`` inside
    its clearance (error ``sigma``): the log of the chance of being outside (what sums over
    independent targets) and :func:`expected_depth` (summed as it is); broadcasts."""
    chance, deep = _chance_and_depth(depth, sigma)
    return np.log1p(-np.minimum(chance, _SURE)), deep


def _chance_and_depth(depth: FloatArray | float, sigma: FloatArray | float,
                      ) -> tuple[FloatArray, FloatArray]:
    """The chance of being inside and :func:`expected_depth`, from one ``z``."""
    depth, sigma = np.asarray(depth, dtype=float), np.asarray(sigma, dtype=float)
    z = depth / sigma
    chance = special.ndtr(z)
    return chance, np.asarray(depth * chance + sigma * np.exp(-0.5 * z * z) / _ROOT_TWO_PI)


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
