"""Occupancy map: counting, decay, waiting spots at the busiest cells or about d_opt from them."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.errors import PlanningError
from frontview.world.occupancy import OccupancyMap
from frontview.world.region import Region

ROOM = Region(boundary=[[0, 0], [10, 0], [10, 10], [0, 10]],
              obstacles=[[[6, 6], [8, 6], [8, 8], [6, 8]]])


def test_counts_decay_and_density_by_hand():
    occ = OccupancyMap(ROOM, cell=1.0, decay=0.5)
    occ.add([[0.5, 0.5], [0.7, 0.2], [9.5, 9.5], [20.0, 1.0]])  # the last is off the grid
    assert occ.counts[0, 0] == 2.0 and occ.counts[9, 9] == 1.0 and occ.total == 3.0
    occ.add([[0.5, 0.5]], weights=2.0)  # old counts halve, then +2
    assert occ.counts[0, 0] == pytest.approx(2 * 0.5 + 2) and occ.total == pytest.approx(1.5 + 2)
    assert occ.density([[0.1, 0.9], [9.9, 9.9]]).tolist() == pytest.approx([3 / 3.5, 0.5 / 3.5])
    assert occ.density([50.0, 50.0]) == 0.0
    assert repr(occ) == "OccupancyMap(cell=1, shape=(10, 10), total=3.5)"


def test_blocked_cells_are_not_free():
    occ = OccupancyMap(ROOM, cell=1.0)
    assert not occ.free[6, 6] and not occ.free[7, 7] and occ.free[5, 5]
    assert occ.free.sum() == 100 - 4


def test_waiting_spots_are_the_busiest_cells_with_spacing():
    occ = OccupancyMap(ROOM, cell=0.5)
    rng = np.random.default_rng(0)
    occ.add(rng.normal([2.0, 2.0], 0.1, (200, 2)))
    occ.add(rng.normal([8.0, 3.0], 0.1, (100, 2)))
    spots = occ.waiting_spots(5, min_spacing=2.0)
    assert len(spots) == 2  # only two busy places, 2 m exclusion around each
    assert np.hypot(*(spots[0] - [2.0, 2.0])) < 0.5 and np.hypot(*(spots[1] - [8.0, 3.0])) < 0.5
    assert OccupancyMap(ROOM).waiting_spots(3, min_spacing=1.0).shape == (0, 2)


def test_view_ready_spots_ring_the_traffic_at_d_opt():
    # all traffic in one cell: the expected E_dist is exp(-0.5 ((r - d_opt) / sigma)^2) of the
    # distance r to it, largest on the ring r = d_opt (to within a cell)
    occ = OccupancyMap(ROOM, cell=0.25)
    occ.add([[3.1, 3.1]] * 10)
    spec = ViewSpec(2.0, 0.4)
    spots = occ.waiting_spots(4, min_spacing=1.0, spec=spec)
    r = np.hypot(*(spots - [3.125, 3.125]).T)
    assert len(spots) == 4
    assert np.all(np.abs(r - 2.0) <= 0.25 * np.sqrt(0.5) + 1e-9)
    # with clearance 1 m no spot is within 1 m of a wall or the obstacle
    safe = occ.waiting_spots(6, min_spacing=0.5, spec=spec, clearance=1.0)
    assert (ROOM.wall_distance(safe) >= 1.0 - 1e-9).all()


def test_occupancy_validation():
    with pytest.raises(PlanningError, match=r"OccupancyMap\.cell must be > 0, got 0"):
        OccupancyMap(ROOM, cell=0)
    with pytest.raises(PlanningError, match=r"OccupancyMap\.decay must be in \(0, 1\], got 1\.5"):
        OccupancyMap(ROOM, decay=1.5)
    occ = OccupancyMap(ROOM)
    with pytest.raises(PlanningError, match="weights must be finite and >= 0"):
        occ.add([[1.0, 1.0]], weights=-1.0)
    with pytest.raises(PlanningError, match="n must be an integer >= 0"):
        occ.waiting_spots(-1, min_spacing=1.0)
    with pytest.raises(PlanningError, match="min_spacing must be > 0"):
        occ.waiting_spots(1, min_spacing=0.0)


def test_the_map_brings_its_convolution_along():
    # scipy.signal takes about a second to import: the map loads it when it is built (with
    # the world), not at the first waiting-spot query, which runs inside a planning step
    import scipy.signal

    occ = OccupancyMap(ROOM, cell=0.5)
    assert occ._convolve is scipy.signal.fftconvolve
    occ.add([[2.0, 2.0]])
    assert occ.readiness(ViewSpec(1.0, 0.2)).max() > 0.0
