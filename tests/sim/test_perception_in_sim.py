"""Perception in the simulator loop (issue 6, part 4): localizer, observers, trace, metrics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.config import SimConfig
from frontview.controllers import TrackingController
from frontview.evaluation import ViewSpec
from frontview.metrics import (
    robot_heading_rmse,
    robot_position_rmse,
    target_facing_rmse,
    target_position_rmse,
)
from frontview.perception import (
    PerfectLocalizer,
    PerfectTargets,
    RobotLocalizer,
    TargetEstimator,
    TargetSensor,
)
from frontview.rng import make_rng
from frontview.scheduling import Planner
from frontview.sim import Simulation
from frontview.sim.perception_hooks import WithFixedObservers
from frontview.sim.trace import Trace, _example_trace
from frontview.targets import ConstantVelocity, RandomWalk

SPEC = ViewSpec(0.6, 0.12)
ROBOTS = [[0.0, -0.6, math.pi / 2], [1.2, -0.6, math.pi / 2]]
BEACONS = [[-1.0, -1.5], [2.5, -1.5], [-1.0, 2.0], [2.5, 2.0]]


def targets():
    # random walks so that the target stream matters
    return [RandomWalk(start=(0.0, 0.0), speed=0.05, turn_std=0.5),
            RandomWalk(start=(1.2, 0.0), speed=0.05, turn_std=0.5)]


def make_sim(**kw):
    return Simulation(
        spec=SPEC, policy=Planner(SPEC), controller=TrackingController(), robots=ROBOTS,
        targets=targets(), config=SimConfig(duration=3.0, dt=0.05, plan_dt=0.5), **kw,
    )


def estimated(**kw):
    return make_sim(estimator=TargetEstimator(TargetSensor(detection_prob=0.9)),
                    localizer=RobotLocalizer(BEACONS), **kw)


OLD_FIELDS = ("t", "robots", "targets", "goals", "observer", "camera_eval", "target_eval",
              "single_camera_best", "single_camera_goal", "energy", "distance", "available",
              "plan_times", "active")


def same(a: Trace, b: Trace, fields=OLD_FIELDS) -> bool:
    return a.meta == b.meta and all(
        np.array_equal(getattr(a, f), getattr(b, f), equal_nan=getattr(a, f).dtype.kind == "f")
        for f in fields
    )


# --- perfect perception is the old simulator ------------------------------------------


def test_perfect_perception_gives_exactly_the_default_trace():
    old = make_sim().run(seed=7)
    new = make_sim(estimator=PerfectTargets(), localizer=PerfectLocalizer()).run(seed=7)
    assert new.equals(old)
    # the robots believed the truth, and the planner saw the truth at every planning step
    assert np.array_equal(new.robots_estimated, new.robots[..., :3])
    plan = np.isin(np.round(new.t / 0.05), np.round(new.plan_times / 0.05))
    assert plan.sum() == 7  # t = 0, 0.5, ..., 3.0 s (the last step plans too)
    assert np.array_equal(new.targets_estimated[plan], new.targets[plan])
    assert robot_position_rmse(new) == 0.0 and target_position_rmse(new) == 0.0


class TruthLocalizer:
    """Not a PerfectLocalizer (so the simulator takes the general path), but exact."""

    def update(self, t, true_poses, rng):
        return np.array(true_poses, dtype=float)[:, :3]


def test_the_general_localizer_path_with_exact_poses_matches_the_perfect_fast_path():
    fast = make_sim().run(seed=9)
    general = make_sim(localizer=TruthLocalizer()).run(seed=9)
    assert general.equals(fast)


def test_target_stream_is_the_one_before_the_localizer_existed():
    # the simulator's target paths come from the first of rng.spawn(2): the localizer's
    # stream is a later child, so every existing seed still samples the same paths
    trace = make_sim().run(seed=11)
    target_rng, _ = make_rng(11).spawn(2)
    times = np.arange(61) * 0.05
    want = np.stack([m.sample(times, r) for m, r in
                     zip(targets(), target_rng.spawn(2), strict=True)], axis=1)
    np.testing.assert_array_equal(trace.targets, want)


# --- estimated perception ----------------------------------------------------------------


def test_estimated_perception_is_deterministic_and_seed_dependent():
    a, b = estimated().run(seed=3), estimated().run(seed=3)
    assert a.equals(b)
    sim = estimated()  # the same simulator twice: the estimator and localizer are reset
    assert sim.run(seed=3).equals(sim.run(seed=3))
    c = estimated().run(seed=4)
    assert not np.array_equal(a.robots_estimated, c.robots_estimated)


def test_estimated_perception_keeps_the_true_targets_and_differs_only_in_beliefs():
    truth = make_sim().run(seed=5)
    est = estimated().run(seed=5)
    # the targets do not depend on perception: same seed, same paths
    np.testing.assert_array_equal(est.targets, truth.targets)
    err = np.hypot(*(est.robots_estimated[..., :2] - est.robots[..., :2]).reshape(-1, 2).T)
    assert 0.0 < err.max() < 0.1  # beacon fixes keep the robots within centimetres
    assert 0.0 < target_position_rmse(est) < 0.2


class ShiftedLocalizer:
    """Every robot believes it is ``shift`` metres east of where it is."""

    def __init__(self, shift):
        self.shift = np.array([shift, 0.0, 0.0])

    def update(self, t, true_poses, rng):
        return np.asarray(true_poses, dtype=float)[:, :3] + self.shift


class FixedGoal:
    """A planner stand-in: robot 0 goes to ``goal``; it records the robots it was given."""

    def __init__(self, goal):
        self.goal, self.seen = np.array([goal]), []

    def plan(self, robots, targets, **kw):
        self.seen.append(np.array(robots))
        goal = self.goal

        class Plan:
            def robot_goals(self):
                return goal

            def observer(self):
                return np.array([0])

        return Plan()


def test_controller_steers_with_the_believed_pose_and_the_planner_sees_it():
    # a robot that believes itself 0.2 m east of its true pose stops when its *belief*
    # reaches the goal (1, 0): its true position is then (0.8, 0)
    planner = FixedGoal([1.0, 0.0])
    sim = Simulation(
        spec=SPEC, policy=planner, controller=TrackingController(),
        robots=[[0.0, 0.0, 0.0]],
        targets=[ConstantVelocity(start=(1.0, 1.0), velocity=(0, 0), facing=0.0)],
        config=SimConfig(duration=20.0, dt=0.05, plan_dt=0.5), localizer=ShiftedLocalizer(0.2),
    )
    trace = sim.run(seed=0)
    np.testing.assert_allclose(trace.robots[-1, 0, :2], [0.8, 0.0], atol=2e-3)
    np.testing.assert_allclose(trace.robots_estimated[-1, 0, :2], [1.0, 0.0], atol=2e-3)
    # the planner got the believed poses: true + 0.2 m in x
    np.testing.assert_allclose(planner.seen[0], [[0.2, 0.0, 0.0]])
    assert robot_position_rmse(trace) == pytest.approx(0.2, abs=1e-12)


class SpyEstimator(PerfectTargets):
    def __init__(self):
        self.calls = []

    def observe_from(self, robots, *, believed=None, visible=None, pose_sigma=None):
        self.calls.append((np.array(robots), np.array(believed), np.array(visible)))


def test_estimator_observes_from_true_cameras_with_believed_poses():
    spy = SpyEstimator()
    sim = make_sim(estimator=spy, localizer=ShiftedLocalizer(0.1),
                   pans=[math.pi / 2 + 0.3, math.pi / 2])
    trace = sim.run(seed=1)
    assert len(spy.calls) == len(trace.plan_times) == 7
    robots, believed, visible = spy.calls[0]
    # at t = 0: true (x, y, pan); believed = shifted x, believed heading + (pan - heading)
    np.testing.assert_allclose(robots, [[0.0, -0.6, math.pi / 2 + 0.3],
                                        [1.2, -0.6, math.pi / 2]])
    np.testing.assert_allclose(believed, [[0.1, -0.6, math.pi / 2 + 0.3],
                                          [1.3, -0.6, math.pi / 2]])
    assert visible.shape == (2, 2) and visible.all()


def test_fixed_observers_are_added_to_the_team():
    inner = TargetEstimator(TargetSensor(detection_prob=1.0))
    est = WithFixedObservers(inner, [[0.6, 1.0, -math.pi / 2]])
    trace = make_sim(estimator=est).run(seed=2)
    assert inner._robots.shape == (3, 3)  # two cameras and the fixed observer
    assert trace.targets_estimated.shape == trace.targets.shape


def test_localizer_must_have_update():
    with pytest.raises(TypeError, match="localizer must have update"):
        make_sim(localizer=object())


# --- trace -----------------------------------------------------------------------------


def test_trace_round_trips_the_estimates(tmp_path):
    trace = estimated().run(seed=0)
    trace.save(tmp_path / "t.npz")
    back = Trace.load(tmp_path / "t.npz")
    assert back.equals(trace)
    np.testing.assert_array_equal(back.robots_estimated, trace.robots_estimated)


def test_old_trace_files_load_with_the_truth_as_estimates(tmp_path):
    trace = _example_trace()
    arrays = {k: v for k, v in trace.arrays().items()
              if k not in ("robots_estimated", "targets_estimated")}
    # files of earlier versions always carried the view spec in their metadata
    old_meta = '{"name": "old", "spec": {"d_opt": 2.0, "sigma": 0.4}}'
    np.savez(tmp_path / "old.npz", **arrays, meta_json=np.array(old_meta))
    back = Trace.load(tmp_path / "old.npz")
    np.testing.assert_array_equal(back.robots_estimated, trace.robots[..., :3])
    np.testing.assert_array_equal(back.targets_estimated, trace.targets)


def test_trace_rejects_estimates_of_the_wrong_shape():
    base = _example_trace()
    arrays = base.arrays()
    arrays["robots_estimated"] = np.zeros((2, 1, 4))
    with pytest.raises(ValueError, match=r"Trace.robots_estimated must have shape \(2, 1, 3\)"):
        Trace(**arrays, spec=SPEC, meta=base.meta)


# --- metrics by hand ---------------------------------------------------------------------


def tiny_trace():
    """Two samples (t = 0, 0.1 s), one plan at t = 0, one robot, two targets."""
    base = _example_trace()
    arrays = base.arrays()
    arrays["targets"] = np.array([[[0.0, 2.0, 0.0], [1.0, 0.0, 3.0]]] * 2)
    arrays["observer"] = np.zeros((2, 2), dtype=np.int64)
    arrays["target_eval"] = np.ones((2, 2))
    arrays["active"] = np.array([[True, False], [True, True]])
    rob = np.zeros((2, 1, 3))
    rob[0, 0] = [0.3, 0.4, 0.1]                       # 0.5 m off, heading 0.1 rad off
    arrays["robots"][1, 0, 2] = -math.pi + 0.05
    rob[1, 0] = [0.0, 0.0, math.pi - 0.05]            # wraps: heading 0.1 rad off
    arrays["robots_estimated"] = rob
    tgt = arrays["targets"].copy()
    tgt[0, 0] += [0.0, 0.2, 0.3]                      # target 0 at the plan: 0.2 m, 0.3 rad
    tgt[0, 1] += [5.0, 5.0, 1.0]                      # target 1 absent at the plan: ignored
    tgt[1] += 9.0                                     # not a planning sample: ignored
    arrays["targets_estimated"] = tgt
    return Trace(**arrays, spec=SPEC, meta=base.meta)


def test_robot_rmse_by_hand():
    trace = tiny_trace()
    # sqrt((0.5^2 + 0^2) / 2) = 0.353553...; headings: sqrt((0.1^2 + 0.1^2) / 2) = 0.1
    assert robot_position_rmse(trace) == pytest.approx(math.sqrt(0.125), rel=1e-12)
    assert robot_heading_rmse(trace) == pytest.approx(0.1, rel=1e-9)


def test_target_rmse_by_hand():
    trace = tiny_trace()
    # one counted target-sample: target 0 at t = 0 (the plan), 0.2 m and 0.3 rad off
    assert target_position_rmse(trace) == pytest.approx(0.2, rel=1e-12)
    assert target_facing_rmse(trace) == pytest.approx(0.3, rel=1e-12)


def test_target_rmse_is_nan_without_a_recorded_plan():
    arrays = tiny_trace().arrays()
    arrays["plan_times"] = np.array([0.05])
    trace = Trace(**arrays, spec=SPEC, meta={})
    assert math.isnan(target_position_rmse(trace)) and math.isnan(target_facing_rmse(trace))


@settings(max_examples=30, deadline=None)
@given(dx=st.floats(-2, 2), dy=st.floats(-2, 2), dh=st.floats(-3, 3))
def test_constant_robot_offset_has_rmse_equal_to_its_size(dx, dy, dh):
    base = _example_trace()
    arrays = base.arrays()
    arrays["robots_estimated"] = arrays["robots"][..., :3] + [dx, dy, dh]
    trace = Trace(**arrays, spec=SPEC, meta={})
    assert robot_position_rmse(trace) == pytest.approx(math.hypot(dx, dy), abs=1e-12)
    assert robot_heading_rmse(trace) == pytest.approx(abs(dh), abs=1e-12)


def test_a_wall_hides_targets_from_the_estimators_cameras():
    from frontview.sim.perception_hooks import feed_observers
    from frontview.world import Region

    room = Region(boundary=[[-2, -2], [4, -2], [4, 2], [-2, 2]],
                  obstacles=[[[0.4, -0.5], [0.8, -0.5], [0.8, 0.5], [0.4, 0.5]]])
    spy = SpyEstimator()
    state = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 1.5, 0.0, 0.0, 0.0]])
    targets = np.array([[1.5, 0.0, 0.0], [-1.0, 1.5, 0.0]])
    feed_observers(spy, state, np.zeros(2), state[:, :3], np.array([True, True]), targets, room)
    # robot 0 at the origin: the pillar (x 0.4..0.8, |y| <= 0.5) hides target 0 at (1.5, 0);
    # robot 1 at (0, 1.5) sees both: its segment to target 0 is at y = 1.5 - x, which is
    # 0.7 > 0.5 at the pillar's far side x = 0.8, so it passes above the pillar
    np.testing.assert_array_equal(spy.calls[0][2], [[False, True], [True, True]])


def _sight_cases():
    """Random worlds, plus cameras on vertices, along edges and outside the free space."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "world"))
    from _world_layouts import random_region

    for seed in range(12):
        world = random_region(seed)
        rng = np.random.default_rng(seed)
        cams = world.sample_free(40, seed=seed)
        verts = world.edges[:, 0]
        # vertices and edge midpoints (grazing and collinear segments), and points anywhere
        lo, hi = verts.min(axis=0), verts.max(axis=0)
        extra = np.concatenate([verts[:10], world.edges[:10].mean(axis=1),
                                rng.uniform(lo - 1.0, hi + 1.0, (10, 2))])
        tgt = np.concatenate([world.sample_free(20, seed=seed + 100), extra])
        yield world, np.concatenate([cams, extra]), tgt


def test_sight_lines_give_the_answers_of_line_of_sight():
    from frontview.sim.perception_hooks import sight_lines
    from frontview.world import line_of_sight

    n_blocked = 0
    for world, cams, tgt in _sight_cases():
        got = sight_lines(cams, tgt, world)
        assert got.shape == (len(cams), len(tgt)) and got.dtype == bool
        want = line_of_sight(cams[:, None], tgt[None], world, method="segments")
        np.testing.assert_array_equal(got, want)
        # the viewsheds agree away from contacts (the first 40 cameras and 20 targets are
        # random free points); on vertices and edges the two methods of line_of_sight differ
        sheds = line_of_sight(cams[:40, None], tgt[None, :20], world, method="viewshed")
        np.testing.assert_array_equal(got[:40, :20], sheds)
        n_blocked += int((~got).sum())
    assert n_blocked > 0  # the worlds hide something


def test_feed_observers_in_a_world_marks_what_line_of_sight_marks():
    from frontview.sim.perception_hooks import feed_observers
    from frontview.world import line_of_sight

    world, cams, tgt = next(_sight_cases())
    spy = SpyEstimator()
    state = np.column_stack([cams, np.zeros((len(cams), 3))])
    alive = np.arange(len(cams)) % 3 > 0
    targets = np.column_stack([tgt, np.zeros(len(tgt))])
    feed_observers(spy, state, np.zeros(len(cams)), state[:, :3], alive, targets, world)
    want = alive[:, None] & line_of_sight(cams[:, None], tgt[None], world, method="segments")
    np.testing.assert_array_equal(spy.calls[0][2], want)
