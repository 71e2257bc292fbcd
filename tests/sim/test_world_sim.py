"""The simulator in a region S: navigation, occlusion, field of view, traffic, idle policies."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.bodies import PanCamera
from frontview.config import IdlePolicy, SimConfig
from frontview.controllers import TrackingController
from frontview.dynamics import Battery, UnicycleLimits
from frontview.metrics import compute_metrics
from frontview.scheduling import Planner
from frontview.sim import Simulation, Trace
from frontview.targets import ConstantVelocity
from frontview.targets.visitors import ArrivalProcess, Traffic, Visitor, visitor_paths
from frontview.world import (
    NavigationParams,
    OccupancyMap,
    Region,
    evaluate_in_view,
    line_of_sight,
    optimal_positions_in,
)

SPEC = ViewSpec(1.0, 0.2)
ROOM = Region(
    boundary=[[0, 0], [8, 0], [8, 5], [0, 5]],
    obstacles=[[[3.6, 2.1], [4.4, 2.1], [4.4, 2.9], [3.6, 2.9]]],
    entrances={"west": [[0, 1.5], [0, 3.5]], "east": [[8, 1.5], [8, 3.5]]},
    exits={"west": [[0, 1.5], [0, 3.5]], "east": [[8, 1.5], [8, 3.5]]},
)
NAV = NavigationParams(radius=0.15, max_speed=0.6, dt=0.05)
CLEAR = NAV.radius + NAV.path_margin
LIMITS = UnicycleLimits(max_speed=0.6, max_turn_rate=2 * math.pi)


class Fixed:
    """A stand-in planner: fixed goals and observers (a NaN goal releases the robot)."""

    def __init__(self, goals, observer):
        self.goals, self.obs = np.asarray(goals, float), np.asarray(observer)

    def plan(self, robots, targets, **kw):
        return self

    def robot_goals(self):
        return self.goals

    def observer(self):
        return self.obs


def world_planner(world=ROOM, clearance=CLEAR, **kw):
    return Planner(SPEC, placer=functools.partial(optimal_positions_in, world,
                                                  clearance=clearance), **kw)


def sim_in(world=ROOM, *, robots, planner=None, targets=(), traffic=None, idle=None,
           duration=6.0, spec=SPEC, limits=LIMITS, bodies="disc", **kw):
    # disc bodies: the holonomic world kinematics these numbers were pinned with
    return Simulation(
        spec=spec, policy=planner or world_planner(world), controller=TrackingController(),
        robots=robots, targets=targets, config=SimConfig(duration=duration, dt=0.05,
                                                         plan_dt=0.5),
        limits=limits, world=world, navigation=NAV, traffic=traffic, idle=idle,
        bodies=bodies, **kw,
    )


TRAFFIC = Traffic(
    radius=0.2,
    visitors=(Visitor(entrance="west", exit="east", enter_at=0.0, speed=0.4, door_at=0.3),
              Visitor(entrance="east", exit="west", enter_at=2.0, speed=0.3, door_at=0.6)),
    arrivals=ArrivalProcess(rate=0.4, stop=5.0, speed=(0.25, 0.35)),
)
ROBOTS = [[1.0, 0.6, 0.0], [4.0, 0.6, 0.0], [7.0, 0.6, np.pi], [4.0, 4.4, 0.0]]


@pytest.fixture(scope="module")
def busy_run():
    return sim_in(robots=ROBOTS, traffic=TRAFFIC).run(seed=3)


def pair_gaps(trace):
    p = trace.robots[..., :2]
    i, j = np.triu_indices(p.shape[1], 1)
    return np.hypot(p[:, i, 0] - p[:, j, 0], p[:, i, 1] - p[:, j, 1])


def test_a_world_run_is_deterministic_for_a_seed(busy_run):
    again = sim_in(robots=ROBOTS, traffic=TRAFFIC).run(seed=3)
    assert again.equals(busy_run)
    other = sim_in(robots=ROBOTS, traffic=TRAFFIC).run(seed=4)
    assert not other.equals(busy_run)
    assert busy_run.world.to_mapping() == ROOM.to_mapping()
    assert busy_run.meta["navigation"]["radius"] == 0.15


def test_robots_never_collide_enter_obstacles_or_leave_s(busy_run):
    assert pair_gaps(busy_run).min() >= 2 * NAV.radius * (1 - 1e-9)
    wall = ROOM.wall_distance(busy_run.robots[..., :2].reshape(-1, 2))
    assert wall.min() >= NAV.radius * (1 - 1e-9)


def test_planned_goals_are_free_and_see_the_targets_they_watch(busy_run):
    tr = busy_run
    # every goal, also while it drifts with its targets between plans, is in S, clear
    goals = tr.goals.reshape(-1, 2)
    goals = goals[~np.isnan(goals[:, 0])]
    assert len(goals) and np.all(ROOM.is_free(goals, clearance=CLEAR - 1e-6))
    at_plan = np.isin(np.round(tr.t / 0.05), np.round(tr.plan_times / 0.05))
    checked = 0
    for i in np.flatnonzero(at_plan):
        for k in np.flatnonzero(tr.observer[i] >= 0):
            goal = tr.goals[i, tr.observer[i, k]]
            assert ROOM.is_free(goal, clearance=CLEAR - 1e-9)
            assert line_of_sight(goal, tr.targets[i, k, :2], ROOM)
            checked += 1
    assert checked > 20


def test_explicit_visitors_appear_and_leave_on_time(busy_run):
    tr = busy_run
    expect = visitor_paths(ROOM, TRAFFIC.visitors, tr.t, clearance=TRAFFIC.radius)
    for k in range(2):  # the two explicit visitors come first and have fixed doorway points
        want = (tr.t >= expect.enter_at[k]) & (tr.t < expect.leave_at[k])
        np.testing.assert_array_equal(tr.active[:, k], want)
        np.testing.assert_array_equal(tr.targets[:, k], expect.poses[:, k])
    assert tr.n_targets > 2  # and the arrivals after them
    absent = ~tr.active
    assert np.isnan(tr.targets[absent]).all() and np.isnan(tr.target_eval[absent]).all()
    assert (tr.observer[absent] == -1).all()
    assert np.isfinite(tr.target_eval[tr.active]).all()


def test_target_eval_is_the_occluded_in_view_evaluation_of_the_observer(busy_run):
    tr = busy_run
    seen = (tr.observer >= 0) & tr.active
    n, k = np.nonzero(seen)
    cams = tr.robots[n, tr.observer[n, k]][:, [0, 1, 3]]  # x, y, pan
    want = evaluate_in_view(cams, tr.targets[n, k], SPEC, ROOM)
    np.testing.assert_allclose(tr.target_eval[n, k], want, rtol=0, atol=1e-12)
    assert np.all(tr.target_eval[tr.active & ~seen] == 0.0)


def test_a_wall_between_camera_and_target_gives_zero():
    wall = Region(boundary=[[0, 0], [6, 0], [6, 4], [0, 4]],
                  obstacles=[[[2.9, 0], [3.1, 0], [3.1, 4], [2.9, 4]]])
    still = ConstantVelocity(start=(2.0, 2.0), velocity=(0.0, 0.0), facing=0.0)
    for robot, expected in (([3.5, 2.0, np.pi], 0.0), ([2.0 + 0.5, 2.0, np.pi], None)):
        tr = sim_in(wall, robots=[robot], planner=Fixed([robot[:2]], [0]), targets=[still],
                    duration=1.0).run(seed=0)
        if expected is None:  # same side, 0.5 m in front of it: E_dist only
            e = math.exp(-0.5 * ((0.5 - 1.0) / 0.2) ** 2)
            np.testing.assert_allclose(tr.target_eval[:, 0], e, rtol=1e-9)
        else:  # 1.5 m in front, but behind the wall: E is 0 there, though eq. 3 is 0.04
            assert np.all(tr.target_eval[:, 0] == expected)
            assert np.all(tr.camera_eval[:, 0] == 0.0)


def test_the_field_of_view_at_the_actual_pan_angle_counts():
    # a 60 degree camera looking away (+x) from a target at its back; the pan turns at
    # 1 rad/s towards it (pi to go), so the target enters the image once |pan - pi| <= 30 deg
    spec = ViewSpec(1.0, 0.2, fov=math.radians(60))
    still = ConstantVelocity(start=(2.0, 2.0), velocity=(0.0, 0.0), facing=0.0)
    slow = PanCamera(max_pan_rate=1.0)
    tr = sim_in(ROOM, robots=[[3.0, 2.0, 0.0]], planner=Fixed([[3.0, 2.0]], [0]),
                targets=[still], spec=spec, limits=UnicycleLimits(max_speed=0.6),
                camera=slow, duration=4.0).run(seed=0)
    in_view = tr.t >= math.pi - math.radians(30) - 0.05 + 1e-9  # pan recorded before the step
    assert np.all(tr.target_eval[~in_view, 0] == 0.0)
    np.testing.assert_allclose(tr.target_eval[in_view, 0], 1.0)


def test_robots_drive_around_the_pillar_and_each_other():
    robots = [[2.5, 2.5, 0.0], [5.5, 2.5, np.pi]]
    goals = [[5.5, 2.5], [2.5, 2.5]]  # swap places through the pillar's position
    tr = sim_in(robots=robots, planner=Fixed(goals, [-1]), targets=[
        ConstantVelocity(start=(1.0, 4.5), velocity=(0.0, 0.0), facing=0.0)],
        duration=20.0).run(seed=0)
    np.testing.assert_allclose(tr.robots[-1, :, :2], goals, atol=NAV.goal_tolerance)
    assert pair_gaps(tr).min() >= 2 * NAV.radius * (1 - 1e-9)
    assert ROOM.wall_distance(tr.robots[..., :2].reshape(-1, 2)).min() >= NAV.radius - 1e-9
    # no shorter than the way round the pillar 0.2 m clear (radius + path margin):
    # 2 sqrt(0.9^2 + 0.6^2) + 1.2 = 3.3633 m, not the 3 m straight line through it
    assert tr.distance[-1].min() >= 2 * math.hypot(0.9, 0.6) + 1.2 - 1e-9


def test_a_released_robot_holds_where_it_was_released():
    class ReleaseAfter:
        def __init__(self):
            self.calls = 0

        def plan(self, robots, targets, **kw):
            self.calls += 1
            go = self.calls <= 2  # a goal for two planning steps (1 s), then none
            return Fixed([[6.0, 1.0] if go else [np.nan, np.nan]], [0] if go else [-1])

    still = ConstantVelocity(start=(6.0, 4.0), velocity=(0.0, 0.0), facing=0.0)
    tr = sim_in(robots=[[1.0, 1.0, 0.0]], planner=ReleaseAfter(), targets=[still],
                idle=IdlePolicy(kind="stop"), duration=4.0).run(seed=0)
    released = tr.t >= 1.0
    assert np.isnan(tr.goals[released]).all()
    here = tr.robots[released, 0, :2]
    np.testing.assert_array_equal(here, np.broadcast_to(here[0], here.shape))
    # it had moved: 0.6 m/s for 1 s minus the start-up
    assert 0.4 < here[0, 0] - 1.0 <= 0.6 + 1e-9


def test_busy_paths_sends_idle_robots_to_the_learnt_waiting_spots():
    # one target walks west to east repeatedly in y = 1; robot 1 is never needed
    walk = Traffic(radius=0.2, arrivals=ArrivalProcess(rate=0.5, stop=8.0, entrances=["west"],
                                                       exits=["east"], speed=0.5))
    idle = IdlePolicy(kind="busy-paths", cell=0.5, warmup=4)
    tr = sim_in(robots=[[1.0, 4.4, 0.0], [7.0, 4.4, 0.0]], traffic=walk, idle=idle,
                duration=8.0).run(seed=1)
    # reference: the same map fed with the true positions at every planning step
    occ = OccupancyMap(ROOM, cell=0.5)
    seen = 0
    checked = 0
    for i in np.flatnonzero(np.isin(np.round(tr.t, 6), np.round(tr.plan_times, 6))):
        pts = tr.targets[i, tr.active[i], :2]
        occ.add(pts)
        seen += len(pts)
        idle_robots = np.flatnonzero(np.all(tr.observer[i][:, None] != np.arange(2), axis=0))
        if seen < 4 or len(idle_robots) != 1:
            continue
        spot = occ.waiting_spots(1, min_spacing=SPEC.d_opt, spec=SPEC, clearance=CLEAR)
        np.testing.assert_allclose(tr.goals[i, idle_robots[0]], spot[0])
        checked += 1
    assert checked >= 3


def test_an_empty_battery_stops_a_robot_and_the_others_avoid_it():
    tiny = [Battery(capacity=2.0, idle_power=0.0), Battery()]
    still = ConstantVelocity(start=(4.0, 4.0), velocity=(0.0, 0.0), facing=0.0)
    sim = sim_in(robots=[[1.0, 2.5, 0.0], [7.0, 2.5, np.pi]],
                 planner=Fixed([[7.0, 2.5], [1.0, 2.5]], [0]), targets=[still],
                 battery=tiny, duration=20.0)
    tr = sim.run(seed=0)
    dead = ~tr.available[:, 0]
    assert dead.any() and not dead[0]
    stopped = tr.robots[dead, 0, :2]
    np.testing.assert_array_equal(stopped, np.broadcast_to(stopped[0], stopped.shape))
    assert pair_gaps(tr).min() >= 2 * NAV.radius * (1 - 1e-9)
    np.testing.assert_allclose(tr.robots[-1, 1, :2], [1.0, 2.5], atol=NAV.goal_tolerance)


def test_metrics_of_a_world_run_count_present_targets(busy_run):
    m = compute_metrics(busy_run)
    ev = busy_run.target_eval[busy_run.active]
    assert m.mean_evaluation == pytest.approx(ev.mean())
    assert m.n_targets == busy_run.n_targets
    assert 0 < m.first_good_view_share <= 1


def test_trace_with_a_world_round_trips(tmp_path, busy_run):
    busy_run.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    assert back.equals(busy_run)
    assert back.world.to_mapping() == ROOM.to_mapping()
    # a file written before `active` existed still loads: every finite pose is present
    arrays = {k: v for k, v in busy_run.arrays().items() if k != "active"}
    # files of earlier versions always carried the view spec in their metadata
    np.savez(tmp_path / "old.npz", **arrays,
             meta_json=np.array('{"spec": {"d_opt": 1.0, "sigma": 0.2}}'))
    old = Trace.load(tmp_path / "old.npz")
    np.testing.assert_array_equal(old.active, busy_run.active)


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"robots": [[3.8, 2.5, 0.0]]}, ValueError,
     r"robots\[0\] starts at \[3.8, 2.5\], not 0.15 m clear of walls and obstacles"),
    ({"robots": [[1.0, 1.0, 0.0], [1.2, 1.0, 0.0]]}, ValueError,
     r"robots\[0\] and robots\[1\] start 0.2 m apart, closer than 2 \* navigation.radius"),
    ({"traffic": Traffic(visitors=(Visitor(entrance="north", exit="east", enter_at=0,
                                           speed=1),))},
     ValueError, r"visitors\[0\].entrance: no entrance named 'north'"),
    ({"idle": "busy-paths"}, TypeError, r"idle must be a IdlePolicy or None"),
])
def test_world_errors(kwargs, error, match):
    base = {"robots": [[1.0, 1.0, 0.0]], "targets": [ConstantVelocity(start=(1, 4),
                                                                      velocity=(0, 0), facing=0)]}
    with pytest.raises(error, match=match):
        sim_in(**{**base, **kwargs}).run(seed=0)


def test_world_options_need_a_world():
    with pytest.raises(ValueError, match="navigation needs a world"):
        Simulation(spec=SPEC, policy=Planner(SPEC), controller=TrackingController(),
                   robots=[[0, 0, 0]],
                   targets=[ConstantVelocity(start=(0, 0), velocity=(0, 0), facing=0)],
                   config=SimConfig(duration=1.0), navigation=NAV)


def test_an_idle_policy_must_be_known():
    with pytest.raises(ValueError, match=r"IdlePolicy.kind must be one of \('stop', "
                                         r"'busy-paths'\), got 'wander'"):
        IdlePolicy(kind="wander")
    with pytest.raises(ValueError, match=r"IdlePolicy.decay must be in \(0, 1\], got 1.5"):
        IdlePolicy(decay=1.5)
