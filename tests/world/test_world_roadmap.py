"""Visibility-graph paths: hand-computed detours, a brute-force all-vertices reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from _world_layouts import random_region
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra

from frontview.errors import PlanningError
from frontview.world.region import Region
from frontview.world.roadmap import Path, Roadmap

ROOM = Region(
    boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    obstacles=[[[4.5, 2.5], [5.5, 2.5], [5.5, 3.5], [4.5, 3.5]]],
)


def brute_force_length(region: Region, clearance: float, start, goal) -> float:
    """Shortest path through every vertex of the shrunk free space, visibility by shapely."""
    space = region.eroded(clearance)
    verts = shapely.get_coordinates(shapely.get_rings(shapely.get_parts(space)))
    pts = np.concatenate([[start], [goal], np.unique(verts, axis=0)])
    n = len(pts)
    i, j = np.triu_indices(n, 1)
    lines = shapely.linestrings(np.stack([pts[i], pts[j]], axis=1))
    ok = shapely.covers(space.buffer(1e-9), lines)
    w = np.full((n, n), np.inf)
    w[i[ok], j[ok]] = w[j[ok], i[ok]] = np.hypot(*(pts[i[ok]] - pts[j[ok]]).T)
    dense = np.where(np.isfinite(w), w, 0.0)
    return float(dijkstra(dense, directed=False, indices=0)[1])


def test_detour_around_a_pillar_by_hand():
    rm = Roadmap(ROOM, 0.5)
    # the pillar grows to [4, 6] x [2, 4]; its four corners are the only reflex corners
    assert sorted(map(tuple, rm.nodes.round(9).tolist())) == [(4, 2), (4, 4), (6, 2), (6, 4)]
    assert rm.n_links == 4  # the four sides; the diagonals cross the pillar
    path = rm.shortest_path([1.0, 2.5], [9.0, 3.0])
    assert isinstance(path, Path) and path.found
    np.testing.assert_allclose(path.waypoints, [[1, 2.5], [4, 2], [6, 2], [9, 3]], atol=1e-12)
    assert path.length == pytest.approx(math.hypot(3, 0.5) + 2 + math.hypot(3, 1))


def test_direct_path_when_in_view():
    path = Roadmap(ROOM, 0.5).shortest_path([1.0, 1.0], [9.0, 1.0])
    np.testing.assert_allclose(path.waypoints, [[1, 1], [9, 1]])
    assert path.length == pytest.approx(8.0)
    same = Roadmap(ROOM, 0.5).shortest_path([1.0, 1.0], [1.0, 1.0])
    assert same.found and same.length == pytest.approx(0.0) and len(same.waypoints) == 1


def test_unreachable_goal():
    split = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
                   obstacles=[[[4.9, 0], [5.1, 0], [5.1, 6], [4.9, 6]]])
    path = Roadmap(split, 0.3).shortest_path([1.0, 3.0], [9.0, 3.0])
    assert not path.found and path.length == math.inf
    np.testing.assert_array_equal(path.waypoints, [[1.0, 3.0]])


def test_start_near_a_wall_joins_at_clearance():
    # 0.2 m from the south wall with a 0.5 m clearance: the path first steps to y = 0.5
    path = Roadmap(ROOM, 0.5).shortest_path([2.0, 0.2], [8.0, 0.5])
    np.testing.assert_allclose(path.waypoints[:2], [[2.0, 0.2], [2.0, 0.5]], atol=1e-6)
    assert path.length == pytest.approx(0.3 + 6.0, abs=1e-6)


@settings(max_examples=20)
@given(st.integers(0, 100_000), st.sampled_from([0.0, 0.25]))
def test_paths_are_clear_and_as_short_as_the_brute_force(seed, clearance):
    region = random_region(seed, n_obstacles=6)
    rm = Roadmap(region, clearance)
    pts = region.sample_free(6, seed=seed, clearance=clearance + 1e-6)
    starts, goals = pts[:3], pts[3:]
    paths = rm.shortest_paths(starts, goals)
    for s, g, path in zip(starts, goals, paths, strict=True):
        ref = brute_force_length(region, clearance, s, g)
        if not np.isfinite(ref):
            assert not path.found
            continue
        assert path.found
        np.testing.assert_allclose(path.waypoints[[0, -1]], [s, g])
        lines = shapely.linestrings(np.stack([path.waypoints[:-1], path.waypoints[1:]], axis=1))
        assert shapely.covers(rm.space.buffer(1e-9), lines).all()
        assert path.length == pytest.approx(np.hypot(*np.diff(path.waypoints, axis=0).T).sum())
        # the reflex-corner graph is exact: same length as the graph of all corners
        assert path.length == pytest.approx(ref, rel=1e-9, abs=1e-9)


def test_batch_equals_single_queries():
    region = random_region(7)
    rm = Roadmap(region, 0.2)
    pts = region.sample_free(8, seed=1, clearance=0.3)
    batch = rm.shortest_paths(pts[:4], pts[4:])
    for i in range(4):
        one = rm.shortest_path(pts[i], pts[4 + i])
        assert one.length == pytest.approx(batch[i].length)
        np.testing.assert_allclose(one.waypoints, batch[i].waypoints)
    assert rm.shortest_paths(np.zeros((0, 2)), np.zeros((0, 2))) == []


def test_roadmap_validation():
    with pytest.raises(PlanningError, match=r"Roadmap\.clearance must be a finite number >= 0"):
        Roadmap(ROOM, -0.1)
    with pytest.raises(PlanningError, match=r"Roadmap\.clearance 4 leaves no room"):
        Roadmap(ROOM, 4)
    rm = Roadmap(ROOM, 0.5)
    with pytest.raises(PlanningError, match=r"starts and goals must both have shape \(M, 2\)"):
        rm.shortest_paths([[1.0, 1.0]], [[1.0, 1.0], [2.0, 2.0]])
    with pytest.raises(PlanningError, match=r"start and goal must have shape \(2,\)"):
        rm.shortest_path([[1.0, 1.0]], [2.0, 2.0])
    assert repr(rm) == "Roadmap(clearance=0.5, n_nodes=4, n_links=4)"
