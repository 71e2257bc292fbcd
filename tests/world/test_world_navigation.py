"""Navigation: the crowded swap (zero collisions, zero obstacle entries), path following, params."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from frontview.errors import InputShapeError, PlanningError
from frontview.world.navigation import NavigationParams, Navigator, preferred_velocities
from frontview.world.region import Region

PILLAR = np.column_stack([0.8 * np.cos(np.arange(16) * math.pi / 8),
                          0.8 * np.sin(np.arange(16) * math.pi / 8)])
HALL = Region(
    boundary=[[-7, -7], [7, -7], [7, 7], [-7, 7]],
    obstacles=[PILLAR, [[2.5, 2.5], [3.5, 2.5], [3.5, 3.5], [2.5, 3.5]],
               [[-3.5, -3.0], [-2.5, -3.0], [-2.5, -2.0], [-3.5, -2.0]]],
)


def run_swap(n: int = 20, steps: int = 400, r: float = 0.25, dt: float = 0.1):
    """n discs on a 5 m circle each cross to the antipode, through the pillar's neighbourhood."""
    ang = 2 * math.pi * np.arange(n) / n
    p = 5.0 * np.column_stack([np.cos(ang), np.sin(ang)])
    goals = -p
    nav = Navigator(HALL, NavigationParams(radius=r, max_speed=1.0, dt=dt))
    nav.set_goals(p, goals)
    obstacles = shapely.union_all([shapely.Polygon(o) for o in HALL.obstacles])
    collisions = entries = 0
    min_gap, min_wall = math.inf, math.inf
    trace = [p]
    n_steps = 0
    for _ in range(steps):
        n_steps += 1
        p = p + dt * nav.step(p)  # a plain Euler integrator, as in the simulator
        trace.append(p)
        d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        collisions += int((d < 2 * r - 1e-9).sum() // 2)
        discs = shapely.buffer(shapely.points(p), r - 1e-9)
        entries += int(shapely.intersects(discs, obstacles).sum())
        entries += int((~shapely.covers(HALL.outer, discs)).sum())
        min_gap = min(min_gap, float(d.min()) - 2 * r)
        min_wall = min(min_wall, float(HALL.wall_distance(p).min()) - r)
        if nav.arrived(p).all():
            break
    return {"collisions": collisions, "entries": entries, "arrived": int(nav.arrived(p).sum()),
            "steps": n_steps, "min_gap": min_gap, "min_wall": min_wall, "trace": np.array(trace)}


def test_crowded_swap_has_zero_collisions_and_zero_obstacle_entries():
    out = run_swap()
    assert out["collisions"] == 0
    assert out["entries"] == 0
    assert out["min_gap"] >= -1e-9 and out["min_wall"] >= -1e-9
    # everyone gets there: 10 m at 1 m/s is 100 steps alone; the crowd costs a few times that
    assert out["arrived"] == 20
    assert out["steps"] < 400


def test_swap_is_deterministic():
    a, b = run_swap(n=8, steps=60), run_swap(n=8, steps=60)
    np.testing.assert_array_equal(a["trace"], b["trace"])


def test_single_robot_goes_around_a_long_wall():
    # a wall from the south wall to y = 4 between start and goal: the straight line is blocked
    room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
                  obstacles=[[[4.8, 0], [5.2, 0], [5.2, 4], [4.8, 4]]])
    nav = Navigator(room, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    p = np.array([[2.0, 1.0]])
    nav.set_goals(p, [[8.0, 1.0]])
    top = 0.0
    for _ in range(300):
        p = p + 0.1 * nav.step(p)
        top = max(top, p[0, 1])
        assert room.wall_distance(p)[0] >= 0.3 - 1e-9
    assert nav.arrived(p).all()
    # it had to climb over the wall's end: above y = 4 + clearance 0.35 minus a little
    assert top >= 4.3


def test_changed_goal_replans_only_that_robot():
    room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]])
    nav = Navigator(room, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    p = np.array([[1.0, 1.0], [1.0, 5.0]])
    nav.set_goals(p, [[9.0, 1.0], [9.0, 5.0]])
    assert nav.n_replans == 2
    nav.set_goals(p, [[9.0, 1.0], [5.0, 3.0]])
    assert nav.n_replans == 3
    np.testing.assert_allclose(nav.paths[1][-1], [5.0, 3.0])


# a wall from the south wall to y = 4: start and goal on either side of it
WALLED = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
                obstacles=[[[4.8, 0], [5.2, 0], [5.2, 4], [4.8, 4]]])


def test_a_goal_that_drifts_a_little_keeps_its_path_around_the_wall():
    nav = Navigator(WALLED, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    p = np.array([[2.0, 1.0]])
    nav.set_goals(p, [[8.0, 1.0]])
    before = nav.paths[0]
    assert len(before) == 4  # start, the wall's two corners at clearance 0.35, goal
    nav.set_goals(p + np.array([0.1, 0.0]), [[8.0, 1.1]])  # 0.1 m: repaired, not planned again
    assert (nav.n_replans, nav.n_repairs) == (1, 1)
    np.testing.assert_array_equal(nav.paths[0][:-1], before[:-1])
    np.testing.assert_array_equal(nav.paths[0][-1], [8.0, 1.1])
    # the repaired path is the one a new plan would take from the same start
    fresh = nav.roadmap.shortest_path(before[0], [8.0, 1.1]).waypoints
    np.testing.assert_allclose(nav.paths[0], fresh, atol=1e-12)


def test_a_goal_that_moves_far_or_out_of_sight_is_planned_anew():
    # a box whose shrunk outline (clearance 0.35) spans x 4.15..5.85, y 1.65..3.35
    room = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
                  obstacles=[[[4.5, 2], [5.5, 2], [5.5, 3], [4.5, 3]]])
    nav = Navigator(room, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    p = np.array([[1.0, 1.5], [1.0, 1.5], [1.0, 1.5]])
    nav.set_goals(p, [[7.0, 1.5], [7.0, 1.5], [7.0, 1.0]])
    assert [len(w) for w in nav.paths] == [2, 2, 2]  # below the box, in plain view
    # robot 0: 0.2 m up, and the line from (1, 1.5) now clips the box's corner at x = 5.85
    # (y = 1.5 + 0.2 * 4.85 / 6 = 1.662 > 1.65); robot 1: 0.5 m, beyond repair_distance;
    # robot 2: 0.1 m, still in view: repaired
    goals = np.array([[7.0, 1.7], [7.0, 1.0], [7.0, 1.1]])
    nav.set_goals(p, goals)
    assert (nav.n_replans, nav.n_repairs) == (5, 1)
    fresh = nav.roadmap.shortest_paths(p, goals)
    assert len(fresh[0].waypoints) == 3  # round the corner now
    for got, want in zip(nav.paths, fresh, strict=True):
        np.testing.assert_allclose(got, want.waypoints, atol=1e-12)


def test_goals_known_free_repair_as_the_tested_ones():
    # goals pushed against the wall (as keep_free does) drift along it; telling the navigator
    # they are the roadmap's own free points skips its test and changes nothing
    params = NavigationParams(radius=0.3, max_speed=1.0, dt=0.1)
    told, tested = Navigator(WALLED, params), Navigator(WALLED, params)
    p = np.array([[2.0, 1.0], [2.0, 3.0]])
    goals = np.array([[8.0, 0.1], [5.3, 2.0]])  # in the south wall's band, in the wall
    for _ in range(12):
        kept = told.roadmap._nearest_free(goals)
        told.set_goals(p, kept, free=np.ones(2, dtype=bool))
        tested.set_goals(p, kept)
        for a, b in zip(told.paths, tested.paths, strict=True):
            np.testing.assert_array_equal(a, b)
        goals = goals + np.array([0.03, -0.01])
    assert told.n_repairs == tested.n_repairs > 0
    with pytest.raises(InputShapeError, match=r"free must have shape \(2,\), got shape \(3,\)"):
        told.set_goals(p, kept, free=[True, True, False])


def test_repair_distance_zero_plans_every_move_anew():
    nav = Navigator(WALLED, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1,
                                             repair_distance=0.0))
    p = np.array([[2.0, 1.0]])
    nav.set_goals(p, [[8.0, 1.0]])
    nav.set_goals(p, [[8.0, 1.1]])
    assert (nav.n_replans, nav.n_repairs) == (2, 0)


def test_preferred_velocities_by_hand():
    v = preferred_velocities([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]],
                             [[3.0, 4.0], [1.0, 1.05], [2.0, 2.0]], [1.0, 1.0, 1.0], dt=0.1)
    # full speed along (3, 4)/5; 0.05 m away lands in one step: 0.5 m/s; on the waypoint: 0
    np.testing.assert_allclose(v, [[0.6, 0.8], [0.0, 0.5], [0.0, 0.0]], atol=1e-12)
    with pytest.raises(InputShapeError, match=r"waypoints must have shape \(1, 2\)"):
        preferred_velocities([[0.0, 0.0]], [[1.0, 0.0], [2.0, 0.0]], 1.0, dt=0.1)
    with pytest.raises(PlanningError, match=r"dt must be finite and > 0, got -1"):
        preferred_velocities([[0.0, 0.0]], [[1.0, 0.0]], 1.0, dt=-1)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"radius": 0.0}, PlanningError, r"NavigationParams\.radius must be > 0, got 0\.0"),
        ({"dt": math.inf}, PlanningError, r"NavigationParams\.dt must be > 0, got inf"),
        ({"path_margin": -0.1}, PlanningError, r"NavigationParams\.path_margin must be >= 0"),
        ({"repair_distance": -0.1}, PlanningError,
         r"NavigationParams\.repair_distance must be >= 0, got -0\.1"),
        ({"repair_distance": math.nan}, PlanningError, r"NavigationParams\.repair_distance"),
        ({"goal_tolerance": "a"}, TypeError, r"NavigationParams\.goal_tolerance must be a number"),
        ({"max_edges": 1.5}, PlanningError, r"NavigationParams\.max_edges must be an integer >= 0"),
    ],
)
def test_navigation_params_validation(kwargs, error, match):
    base = {"radius": 0.3, "max_speed": 1.0, "dt": 0.1}
    with pytest.raises(error, match=match):
        NavigationParams(**{**base, **kwargs})


def test_navigator_usage_errors():
    nav = Navigator(HALL, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    with pytest.raises(PlanningError, match="step got 1 robots but goals were set for 0"):
        nav.step([[1.0, 1.0]])
    with pytest.raises(InputShapeError, match=r"goals must have shape \(1, 2\)"):
        nav.set_goals([[1.0, 1.0]], [[2.0, 2.0], [3.0, 3.0]])
