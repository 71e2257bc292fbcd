"""Where targets go: an occupancy map over S, and waiting spots for idle robots.

The paper's further work (Section VI): "the algorithm could benefit from
learning about the most transited paths in the region, so that the sensors
would gravitate towards high-target-density areas". :class:`OccupancyMap`
accumulates target positions in a grid over S (optionally forgetting old ones
geometrically) and proposes waiting spots: the free cells that maximise the
expected distance evaluation, eq. (1), of the targets seen so far, i.e. the
traffic density convolved with the ring ``exp(-0.5 ((r - d_opt) / sigma)^2)``.
A robot waiting there is already about ``d_opt`` from where targets usually
are, instead of standing in their way. Occlusion and facing are not modelled
in the proposal (the target's heading is unknown in advance).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validate import FloatArray, as_points
from ..errors import PlanningError
from ..evaluation import ViewSpec
from .region import Region

__all__ = ["OccupancyMap"]


class OccupancyMap:
    """A decaying histogram of target positions over the region.

    Parameters
    ----------
    world : Region
    cell : float, optional
        Grid cell size, metres (> 0).
    decay : float, optional
        Factor applied to the old counts at every :meth:`add` (1 keeps
        everything; 0.99 forgets with a half-life of about 69 updates).

    Attributes
    ----------
    counts : ndarray, shape (ny, nx)
        Accumulated (decayed) weight per cell; row ``i`` is ``y`` from
        ``ymin + i * cell``.
    centres : ndarray, shape (ny, nx, 2)
        Cell centres.
    free : ndarray of bool, shape (ny, nx)
        Cells whose centre is in the free space.

    Examples
    --------
    >>> room = Region(boundary=[[0, 0], [10, 0], [10, 10], [0, 10]])
    >>> occ = OccupancyMap(room, cell=0.5)
    >>> occ.add([[2.1, 2.2], [2.3, 2.4], [8.0, 8.0]])
    >>> occ.total, occ.counts.shape
    (3.0, (20, 20))
    >>> occ.waiting_spots(1, min_spacing=1.0).tolist()  # the busiest cell's centre
    [[2.25, 2.25]]
    """

    def __init__(self, world: Region, *, cell: float = 0.5, decay: float = 1.0) -> None:
        if not (isinstance(cell, int | float) and math.isfinite(cell) and cell > 0):
            raise PlanningError(f"OccupancyMap.cell must be > 0, got {cell!r}")
        if not (isinstance(decay, int | float) and 0 < decay <= 1):
            raise PlanningError(f"OccupancyMap.decay must be in (0, 1], got {decay!r}")
        self.world = world
        self.cell = float(cell)
        self.decay = float(decay)
        xmin, ymin, xmax, ymax = world.bounds
        self.origin = np.array([xmin, ymin])
        nx = max(1, math.ceil((xmax - xmin) / cell - 1e-9))
        ny = max(1, math.ceil((ymax - ymin) / cell - 1e-9))
        xs = xmin + (np.arange(nx) + 0.5) * cell
        ys = ymin + (np.arange(ny) + 0.5) * cell
        self.centres = np.stack(np.meshgrid(xs, ys), axis=-1)
        self.free = np.asarray(world.is_free(self.centres))
        self.counts = np.zeros((ny, nx))
        self.total = 0.0
        # scipy.signal takes about a second to import: here, with the world, rather than
        # inside the first planning step that asks for waiting spots
        from scipy.signal import fftconvolve
        self._convolve = fftconvolve

    def __repr__(self) -> str:
        ny, nx = self.counts.shape
        return f"OccupancyMap(cell={self.cell:g}, shape=({ny}, {nx}), total={self.total:.6g})"

    def _cells(self, pts: FloatArray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ij = np.floor((pts - self.origin) / self.cell).astype(int)
        ny, nx = self.counts.shape
        inside = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny)
        return ij[:, 1], ij[:, 0], inside

    def add(self, points: Any, *, weights: Any = None) -> None:
        """Decay once, then count ``points``, shape (N, 2) (points off the grid are ignored)."""
        pts = as_points(points, "points", 2).reshape(-1, 2)
        w = np.ones(len(pts)) if weights is None else np.broadcast_to(
            np.asarray(weights, dtype=float), (len(pts),)
        )
        if np.any(w < 0) or not np.all(np.isfinite(w)):
            raise PlanningError(
                f"weights must be finite and >= 0, got {np.asarray(weights).tolist()!r}"
            )
        self.counts *= self.decay
        self.total *= self.decay
        row, col, inside = self._cells(pts)
        np.add.at(self.counts, (row[inside], col[inside]), w[inside])
        self.total += float(w[inside].sum())

    def density(self, points: Any) -> float | FloatArray:
        """Share of the accumulated weight in the cell of each point (0 outside the grid)."""
        pts = as_points(points, "points", 2)
        flat = pts.reshape(-1, 2)
        row, col, inside = self._cells(flat)
        out = np.zeros(len(flat))
        if self.total > 0:
            out[inside] = self.counts[row[inside], col[inside]] / self.total
        shaped = out.reshape(pts.shape[:-1])
        return float(shaped) if shaped.ndim == 0 else shaped

    def readiness(self, spec: ViewSpec | None = None) -> FloatArray:
        """Score of each cell as a waiting spot, shape (ny, nx); 0 on blocked cells.

        Without ``spec``: the traffic share of the cell itself. With ``spec``:
        the expected eq. (1) over the traffic, ``sum_x share(x) E_dist(|c - x|)``.
        """
        share = self.counts / self.total if self.total > 0 else np.zeros_like(self.counts)
        if spec is None:
            return np.where(self.free, share, 0.0)
        half = math.ceil(spec.reach / self.cell)
        off = np.arange(-half, half + 1) * self.cell
        r = np.hypot(*np.meshgrid(off, off))
        kernel = np.exp(-0.5 * ((r - spec.d_opt) / spec.sigma) ** 2)
        score = self._convolve(share, kernel, mode="same")
        return np.where(self.free, np.clip(score, 0.0, None), 0.0)

    def waiting_spots(
        self,
        n: int,
        *,
        min_spacing: float,
        spec: ViewSpec | None = None,
        clearance: float = 0.0,
    ) -> FloatArray:
        """Up to ``n`` waiting spots, best first, at least ``min_spacing`` apart.

        Parameters
        ----------
        n : int
            How many spots (idle robots) are wanted.
        min_spacing : float
            Minimum distance between two spots, metres (> 0).
        spec : ViewSpec, optional
            If given, spots maximise :meth:`readiness` with it (about ``d_opt``
            from the traffic); otherwise they are the busiest cells.
        clearance : float, optional
            Distance a spot keeps from walls (a robot's radius).

        Returns
        -------
        ndarray, shape (n', 2), n' <= n
            Cell centres; fewer than ``n`` when the map is empty or too few
            cells score above 0.
        """
        if not isinstance(n, int | np.integer) or n < 0:
            raise PlanningError(f"n must be an integer >= 0, got {n!r}")
        if not (isinstance(min_spacing, int | float) and min_spacing > 0):
            raise PlanningError(f"min_spacing must be > 0, got {min_spacing!r}")
        score = self.readiness(spec)
        if clearance > 0:
            roomy = np.asarray(self.world.is_free(self.centres, clearance=clearance))
            score = np.where(roomy, score, 0.0)
        flat, pts = score.ravel().copy(), self.centres.reshape(-1, 2)
        floor = 1e-9 * float(flat.max(initial=0.0))  # below it: FFT round-off, not traffic
        spots: list[FloatArray] = []
        for _ in range(n):  # greedy peaks with exclusion discs; n is the few idle robots
            k = int(np.argmax(flat))
            if not flat[k] > floor:
                break
            spots.append(pts[k])
            flat[np.hypot(*(pts - pts[k]).T) < min_spacing] = 0.0
        return np.array(spots).reshape(-1, 2)
