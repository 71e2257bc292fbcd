"""Line of sight against a brute-force shapely reference, occlusion-aware evaluation, pan FOV."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from _world_layouts import random_points, random_region
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import ViewSpec, evaluate, evaluate_combined
from frontview.world._geometry import segments_cross
from frontview.world.region import Region
from frontview.world.visibility import (
    NearSight,
    Viewsheds,
    evaluate_combined_visible,
    evaluate_in_view,
    evaluate_visible,
    in_field_of_view,
    line_of_sight,
)

ROOM = Region(
    boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
    obstacles=[[[3, 1.5], [5, 1.5], [5, 2.5], [3, 2.5]]],
)
SPEC = ViewSpec(2.0, 0.4)


def brute_force(region: Region, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The reference: shapely says whether each closed segment lies in the closed free space."""
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    return shapely.covers(region.free_space, lines)


def test_line_of_sight_by_hand():
    # straight through the pillar; above it; along its south side; from inside it; from outside S
    a = np.array([[1.0, 2.0], [1.0, 3.0], [1.0, 1.5], [4.0, 2.0], [-1.0, 2.0]])
    b = np.array([[7.0, 2.0], [7.0, 3.0], [7.0, 1.5], [7.0, 2.0], [1.0, 2.0]])
    expected = [False, True, True, False, False]
    for method in ("segments", "viewshed", "auto"):
        assert line_of_sight(a, b, ROOM, method=method).tolist() == expected
    assert line_of_sight(a, b, None).tolist() == [True] * 5
    assert line_of_sight([1.0, 3.0], [7.0, 3.0], ROOM) is True


@settings(max_examples=25)
@given(st.integers(0, 100_000))
def test_both_kernels_agree_with_shapely_on_random_layouts(seed):
    region = random_region(seed)
    a = random_points(region, 300, seed)
    b = random_points(region, 300, seed + 1)
    ref = brute_force(region, a, b)
    assert np.array_equal(line_of_sight(a, b, region, method="segments"), ref)
    assert np.array_equal(line_of_sight(a, b, region, method="viewshed"), ref)


@settings(max_examples=25)
@given(st.integers(0, 100_000))
def test_viewsheds_of_many_observers_agree_with_shapely(seed):
    region = random_region(seed)
    observers = np.concatenate([region.sample_free(4, seed=seed), random_points(region, 2, seed)])
    points = random_points(region, 400, seed + 7)
    seen = Viewsheds(region, observers).visible(points)  # (400, 6)
    for k, o in enumerate(observers):
        ref = brute_force(region, np.broadcast_to(o, points.shape), points)
        assert np.array_equal(seen[:, k], ref), k


@settings(max_examples=25)
@given(st.integers(0, 100_000), st.sampled_from([0.5, 2.0, 50.0]))
def test_near_sight_agrees_with_shapely(seed, radius):
    # near segments test the observer's near walls only, far ones (radius 0.5: most) all walls
    region = random_region(seed)
    observers = np.concatenate([region.sample_free(4, seed=seed), random_points(region, 2, seed)])
    points = random_points(region, 400, seed + 7)
    ns = NearSight(region, observers, radius=radius)
    for k, o in enumerate(observers):
        ref = brute_force(region, np.broadcast_to(o, points.shape), points)
        # the far end's freeness is the caller's test: compare on free points
        free = np.asarray(region.is_free(points))
        assert np.array_equal(ns.visible(points, k)[free], ref[free]), k
    assert ns.free.tolist() == np.asarray(region.is_free(observers)).tolist()


def test_near_sight_clear_observers_see_their_whole_disc():
    ns = NearSight(ROOM, [[1.0, 2.0], [6.5, 2.0], [1.5, 0.5]], radius=0.9)
    # (1, 2) is 1 m from the west wall and 2 m from the pillar; (6.5, 2) 1.5 m from it
    # and from the east wall; (1.5, 0.5) 0.5 m from the south wall
    assert ns.clear.tolist() == [True, True, False]
    ang = np.linspace(0, 2 * np.pi, 50)
    disc = np.array([1.0, 2.0]) + 0.9 * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    assert ns.visible(disc, 0).all() and ROOM.is_free(disc).all()
    assert "max_near_edges=" in repr(ns) and len(ns) == 3


def test_observer_on_a_wall_agrees_with_shapely():
    rng = np.random.default_rng(5)
    on_wall = np.array([[4.0, 0.0], [8.0, 1.0], [4.0, 1.5], [3.0, 2.0]])  # walls and pillar sides
    points = rng.uniform([-1, -1], [9, 5], (500, 2))
    seen = Viewsheds(ROOM, on_wall).visible(points)
    for k, o in enumerate(on_wall):
        ref = brute_force(ROOM, np.broadcast_to(o, points.shape), points)
        assert np.array_equal(seen[:, k], ref), k


def test_viewshed_polygon_by_hand():
    vs = Viewsheds(ROOM, [[1.0, 2.0], [4.0, 2.0], [9.0, 2.0]])
    poly = vs.polygons()
    # the pillar's near corners (3, 1.5) and (3, 2.5) cast a shadow of slopes +-1/4: it is a
    # trapezoid from x = 3 (height 1) to x = 8 (height 3.5), area 11.25, 2 of it the pillar
    assert poly[0].area == pytest.approx(32 - 2 - 9.25)
    assert poly[1].is_empty and poly[2].is_empty  # inside the pillar; outside S
    assert vs.free.tolist() == [True, False, False]
    assert repr(vs) == "Viewsheds(n_observers=3, n_edges=8)"


@settings(max_examples=15)
@given(st.integers(0, 100_000))
def test_viewshed_polygon_holds_exactly_the_visible_points(seed):
    region = random_region(seed)
    observer = region.sample_free(1, seed=seed)
    vs = Viewsheds(region, observer)
    points = random_points(region, 400, seed + 3)
    inside = shapely.contains_xy(vs.polygons()[0].buffer(1e-9), points[:, 0], points[:, 1])
    assert np.array_equal(inside, vs.visible(points)[:, 0])


def test_broadcasting_shapes():
    cams = np.array([[1.0, 3.0], [1.0, 2.0], [6.0, 3.5]])
    tgts = np.array([[7.0, 3.0], [7.0, 2.0]])
    grid = line_of_sight(cams[:, None, :], tgts[None, :, :], ROOM)
    assert grid.shape == (3, 2)
    # (1, 3) -> (7, 2) dips to y = 2.33 at x = 5: into the pillar; (1, 2) sees neither
    assert grid.tolist() == [[True, False], [False, False], [True, True]]
    with_index = Viewsheds(ROOM, tgts).visible(cams[:, None, :], np.array([[0, 1]]))
    assert with_index.tolist() == grid.tolist()


def test_evaluate_visible_is_evaluate_masked_by_line_of_sight():
    rng = np.random.default_rng(0)
    cams = rng.uniform([0, 0], [8, 4], (200, 2))
    targets = np.column_stack([rng.uniform([0, 0], [8, 4], (200, 2)), rng.uniform(-3, 3, 200)])
    got = evaluate_visible(cams, targets, SPEC, ROOM)
    ref = np.where(brute_force(ROOM, cams, targets[:, :2]), evaluate(cams, targets, SPEC), 0.0)
    np.testing.assert_allclose(got, ref, rtol=0, atol=0)
    open_plane = evaluate_visible(cams, targets, SPEC, None)
    np.testing.assert_array_equal(open_plane, evaluate(cams, targets, SPEC))


def test_evaluate_visible_by_hand():
    # target at (1, 2) facing +x: its optimum (3, 2) lies on the pillar's west face (closed free
    # space, visible, E = 1); (6, 2) is behind the pillar; (1, 0) on the south wall is a side view
    # at d_opt: E_dist = 1, E_facing = 0.5 (1 + cos 90 deg) = 0.5
    target = [1.0, 2.0, 0.0]
    got = evaluate_visible([[3.0, 2.0], [6.0, 2.0], [1.0, 0.0]], target, SPEC, ROOM)
    np.testing.assert_allclose(got, [1.0, 0.0, 0.5], atol=1e-12)


def test_evaluate_combined_visible_against_brute_force():
    rng = np.random.default_rng(1)
    cams = rng.uniform([-0.5, -0.5], [8.5, 4.5], (300, 2))
    targets = np.array([[1.0, 2.0, 0.0], [2.0, 3.5, -0.5], [6.5, 1.0, 2.5]])
    got = evaluate_combined_visible(cams, targets, SPEC, ROOM)
    seen = np.stack([brute_force(ROOM, cams, np.broadcast_to(t[:2], cams.shape)) for t in targets])
    ref = np.where(seen.all(axis=0), evaluate_combined(cams, targets, SPEC), 0.0)
    np.testing.assert_array_equal(got, ref)
    assert isinstance(evaluate_combined_visible([1.0, 3.0], targets, SPEC, ROOM), float)


def test_in_field_of_view_by_hand():
    fov = math.pi / 2  # +-45 degrees
    pts = [[1.0, 0.9], [1.0, 1.1], [-1.0, 0.0], [0.0, 0.0]]
    assert in_field_of_view([0.0, 0.0, 0.0], pts, fov).tolist() == [True, False, False, True]
    # panned to pi: the bearing of (-1, 0.1) is just below pi and (-1, -0.1) just above -pi
    back = in_field_of_view([0.0, 0.0, math.pi], [[-1.0, 0.1], [-1.0, -0.1], [1.0, 0.0]], fov)
    assert back.tolist() == [True, True, False]
    assert in_field_of_view([0.0, 0.0, 0.0], [[-1.0, 0.0, 2.0]], None).tolist() == [True]
    with pytest.raises(ValueError, match="fov must be > 0, got -1"):
        in_field_of_view([0.0, 0.0, 0.0], pts, -1)
    with pytest.raises(ValueError, match=r"points must have shape \(\.\.\., 2\) or \(\.\.\., 3\)"):
        in_field_of_view([0.0, 0.0, 0.0], [[1.0, 2.0, 3.0, 4.0]], fov)


def test_evaluate_in_view_by_hand():
    spec = ViewSpec(2.0, 0.4, fov=math.pi / 3)
    target = [2.0, 2.0, math.pi]  # faces -x: its optimum (0, 2) is on the west wall
    # aimed at it: E = 1; panned 90 degrees away: outside the 60-degree image
    got = evaluate_in_view([[0.0, 2.0, 0.0], [0.0, 2.0, math.pi / 2]], target, spec, ROOM)
    np.testing.assert_allclose(got, [1.0, 0.0], atol=1e-12)
    # aimed along the line of sight, but the pillar is in between: 0 (and > 0 without it)
    assert evaluate_in_view([6.0, 2.0, math.pi], [2.0, 2.0, 0.0], spec, ROOM) == 0.0
    assert evaluate_in_view([6.0, 2.0, math.pi], [2.0, 2.0, 0.0], spec) > 0.0


def test_visibility_validation():
    with pytest.raises(ValueError, match="method must be 'auto', 'segments' or 'viewshed'"):
        line_of_sight([0, 0], [1, 1], ROOM, method="rays")
    with pytest.raises(ValueError, match=r"observers must have shape \(K, 2\)"):
        Viewsheds(ROOM, [1.0, 2.0])
    vs = Viewsheds(ROOM, [[1.0, 2.0]])
    with pytest.raises(IndexError, match=r"which must be in \[0, 1\), got 0\.\.1"):
        vs.visible([[1.0, 1.0], [2.0, 2.0]], np.array([0, 1]))
    with pytest.raises(TypeError, match="which must hold integer observer indices"):
        vs.visible([[1.0, 1.0]], np.array([0.0]))
    with pytest.raises(ValueError, match=r"a must have shape \(\.\.\., 2\)"):
        line_of_sight([[0, 0, 0]], [1, 1], ROOM)
    with pytest.raises(ValueError, match=r"observers must have shape \(K, 2\)"):
        NearSight(ROOM, [1.0, 2.0], radius=1.0)
    with pytest.raises(ValueError, match=r"radius must be a finite number > 0, got inf"):
        NearSight(ROOM, [[1.0, 2.0]], radius=math.inf)
    ns = NearSight(ROOM, [[1.0, 2.0]], radius=1.0)
    with pytest.raises(IndexError, match=r"which must be in \[0, 1\), got 0\.\.1"):
        ns.visible([[1.0, 1.0], [2.0, 2.0]], np.array([0, 1]))
    with pytest.raises(TypeError, match="which must hold integer observer indices"):
        ns.visible([[1.0, 1.0]], np.array([0.0]))


def test_segments_from_an_edge_end_never_cross_that_edge():
    # orientations are exact when a segment starts or ends on an edge's end, either end: the
    # roadmap's vertex-to-vertex links rely on it (a rounding error would drop a link)
    rng = np.random.default_rng(8)
    edges = rng.uniform(-1e3, 1e3, (200, 2, 2))
    far = rng.uniform(-1e3, 1e3, (200, 2))
    for end in (0, 1):
        for p, q in ((edges[:, end], far), (far, edges[:, end])):
            crossed = [segments_cross(p[i:i + 1], q[i:i + 1], edges[i:i + 1])[0]
                       for i in range(len(edges))]
            assert not any(crossed)
    # and a proper crossing is found: the segment between the two edges' midpoints' sides
    mid = edges.mean(axis=1)
    normal = (edges[:, 1] - edges[:, 0]) @ np.array([[0.0, -1.0], [1.0, 0.0]])
    hits = [segments_cross((mid + normal)[i:i + 1], (mid - normal)[i:i + 1], edges[i:i + 1])[0]
            for i in range(len(edges))]
    assert all(hits)
