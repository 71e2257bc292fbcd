"""The simulator loop: determinism, evaluation bookkeeping, release, batteries, goals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview import ViewSpec, evaluate, evaluate_combined, optimal_position
from frontview.bodies import PanCamera
from frontview.config import SimConfig
from frontview.controllers import PointController, TrackingController
from frontview.dynamics import Battery, UnicycleLimits
from frontview.metrics import with_reference
from frontview.perception import PerfectTargets
from frontview.scheduling import Planner
from frontview.sim import Simulation
from frontview.targets import ConstantVelocity, RandomWalk

SPEC = ViewSpec(0.6, 0.12)


class ScriptedPlan:
    def __init__(self, goals, observer):
        self.goals, self.obs = np.asarray(goals, float), np.asarray(observer)

    def robot_goals(self):
        return self.goals

    def observer(self):
        return self.obs


class Scripted:
    """Robot i watches target i from d_opt in front of it; robots past ``release_at`` stop."""

    def __init__(self, release_at=math.inf, offset=0.6):
        self.calls = []
        self.release_at, self.offset = release_at, offset
        self.t = 0.0

    def plan(self, robots, targets, *, available=None, energy_used=None, previous=None):
        self.calls.append(
            {"available": available.copy(), "energy": energy_used.copy(), "previous": previous}
        )
        m, k = len(robots), len(targets)
        goals = np.full((m, 2), np.nan)
        observer = np.full(k, -1)
        n = min(m, k)
        front = targets[:n, :2] + self.offset * np.column_stack(
            [np.cos(targets[:n, 2]), np.sin(targets[:n, 2])]
        )
        goals[:n] = front
        observer[:n] = np.arange(n)
        if len(self.calls) > self.release_at:
            goals[:] = np.nan
            observer[:] = -1
        return ScriptedPlan(goals, observer)


def walker(y=0.0, speed=0.1):
    return ConstantVelocity(start=(0.0, y), velocity=(speed, 0.0))


def make(policy=None, *, robots=((0.6, 0.0, 0.0),), targets=None, **cfg):
    config = {"duration": 4.0, "dt": 0.02, "plan_dt": 0.5, **cfg}
    return Simulation(
        spec=SPEC,
        policy=Scripted() if policy is None else policy,
        controller=TrackingController(),
        robots=np.array(robots, float),
        targets=[walker()] if targets is None else targets,
        config=SimConfig(**config),
    )


def test_same_seed_same_trace_and_seed_matters():
    targets = [
        RandomWalk(start=(0, 0), speed=0.08, turn_std=1.0),
        RandomWalk(start=(0.5, 0.5), speed=0.05, turn_std=1.0),
    ]

    def run(seed):
        sim = Simulation(
            spec=SPEC,
            policy=Planner(SPEC),
            controller=TrackingController(),
            robots=[[0, 1, 0], [1, 0, 1], [-1, 0, 2]],
            targets=targets,
            config=SimConfig(duration=3.0, dt=0.02, plan_dt=0.5),
        )
        return sim.run(seed=seed)

    a, b, c = run(5), run(5), run(6)
    assert a.equals(b)
    for name, arr in a.arrays().items():
        assert np.array_equal(arr, getattr(b, name), equal_nan=arr.dtype.kind == "f"), name
    assert not np.array_equal(a.targets, c.targets)


def test_trace_shapes_and_recording_every_n_steps():
    trace = make(record_every=10, goal_motion="hold").run(seed=0)
    # 200 steps of 0.02 s: samples at steps 0, 10, ..., 200
    assert trace.t == pytest.approx(np.arange(21) * 0.2)
    assert trace.robots.shape == (21, 1, 4)
    assert trace.targets.shape == (21, 1, 3)
    assert trace.observer.dtype.kind == "i"
    assert trace.plan_times == pytest.approx(np.arange(9) * 0.5)
    assert trace.meta["plan_dt"] == 0.5 and trace.spec.d_opt == 0.6


def test_evaluations_match_an_independent_computation():
    sim = make(
        robots=((0.3, 0.4, 1.0), (0.0, -0.7, 0.0)),
        targets=[walker(), walker(0.3, 0.05)],
        duration=2.0,
    )
    trace = with_reference(sim.run(seed=0))
    for j in range(0, len(trace), 17):
        for m in range(2):
            cam = trace.robots[j, m, :2]
            mine = trace.targets[j, trace.observer[j] == m]
            assert trace.camera_eval[j, m] == pytest.approx(evaluate_combined(cam, mine, SPEC))
            k = m  # the scripted planner gives robot m target m
            assert trace.target_eval[j, k] == pytest.approx(
                evaluate(cam, trace.targets[j, k], SPEC)
            )
        best = optimal_position(trace.targets[j], SPEC)
        assert trace.single_camera_best[j] == pytest.approx(best.score, abs=1e-9)
        assert trace.single_camera_goal[j] == pytest.approx(best.position, abs=1e-6)


def test_unobserved_targets_score_zero_and_idle_cameras_nan():
    # two robots, three targets: the scripted planner leaves target 2 unobserved
    trace = make(
        robots=((0, 1, 0), (0, -1, 0)), targets=[walker(), walker(0.5), walker(1.0)], duration=1.0
    ).run(seed=0)
    assert np.all(trace.observer[:, 2] == -1)
    assert np.all(trace.target_eval[:, 2] == 0.0)
    released = make(Scripted(release_at=1), robots=((0, 1, 0),), duration=2.0).run(seed=0)
    after = released.t > 0.5
    assert np.isnan(released.camera_eval[after]).all()
    assert np.isnan(released.goals[after]).all()


def test_released_robots_brake_and_stop():
    lim = UnicycleLimits()
    sim = make(Scripted(release_at=2), robots=((-0.5, 0.0, 0.0),), duration=4.0)
    trace = sim.run(seed=0)
    # released at t = 1.0 s while moving; braking from <= 0.25 m/s at 0.5 m/s^2 takes
    # <= 0.5 s, so from t = 1.6 s on the robot no longer moves
    late = trace.t >= 1.6
    assert np.ptp(trace.robots[late, 0, 0]) == 0.0
    assert np.ptp(trace.robots[late, 0, 1]) == 0.0
    assert lim.max_accel == 0.5


def test_empty_battery_stops_the_robot_and_makes_it_unavailable():
    # idle draw only 1 W against 1 J: empty at t = 1 s whatever the motion adds
    planner = Scripted()
    sim = Simulation(
        spec=SPEC,
        policy=planner,
        controller=TrackingController(),
        robots=[[-0.3, 0.0, 0.0]],
        targets=[walker()],
        config=SimConfig(duration=3.0, dt=0.02, plan_dt=0.5),
        battery=Battery(capacity=1.0, idle_power=1.0),
    )
    trace = sim.run(seed=0)
    dead = ~trace.available[:, 0]
    assert dead.any() and trace.t[dead][0] <= 1.0 + 1e-9
    assert trace.energy[-1, 0] == pytest.approx(1.0)
    assert np.all(trace.observer[dead] == -1)
    assert np.ptp(trace.robots[dead, 0, :3], axis=0).max() == 0.0  # frozen on the spot
    # the planner was told: the plans after death had available = False
    late_calls = [c for c in planner.calls if not c["available"][0]]
    assert late_calls and late_calls[0]["energy"][0] == pytest.approx(1.0)


def test_idle_energy_by_hand():
    # a robot with no goal never moves: its energy is idle_power * t exactly
    sim = make(Scripted(release_at=0), robots=((1.0, 1.0, 0.0),), duration=2.0)
    trace = sim.run(seed=0)
    assert trace.energy[:, 0] == pytest.approx(0.5 * trace.t)
    assert trace.distance[-1, 0] == 0.0


def test_goals_extrapolate_with_their_targets_velocity():
    trace = make(goal_motion="extrapolate", duration=2.0).run(seed=0)
    # the first plan has no velocity estimate; from the second (t = 0.5 s) on the goal
    # moves with the target: 0.6 m in front of it at all times
    later = trace.t >= 0.5
    front = trace.targets[later, 0, :2] + [0.6, 0.0]
    assert trace.goals[later, 0] == pytest.approx(front, abs=1e-12)
    held = make(goal_motion="hold", duration=2.0).run(seed=0)
    between = (held.t > 0.5) & (held.t < 1.0)
    assert np.ptp(held.goals[between, 0, 0]) == 0.0


def test_tracking_law_beats_position_control_on_a_moving_target():
    def final_eval(controller, motion):
        sim = Simulation(
            spec=SPEC,
            policy=Scripted(),
            controller=controller,
            robots=[[0.6, 0.0, 0.0]],
            targets=[walker()],
            config=SimConfig(duration=20.0, dt=0.02, plan_dt=0.5, goal_motion=motion),
        )
        return sim.run(seed=0).camera_eval[-1, 0]

    tracked = final_eval(TrackingController(), "extrapolate")
    lagging = final_eval(PointController(), "extrapolate")
    # Kanayama with feed-forward: no steady lag. The position controller lags by
    # u / k_rho = 0.1 m (see the controller tests), E = exp(-0.5 (0.1 / 0.12)^2) = 0.707
    assert tracked > 0.999
    assert lagging == pytest.approx(math.exp(-0.5 * (0.1 / 0.12) ** 2), rel=0.02)


def test_pan_points_at_the_observed_targets():
    trace = make(robots=((0.5, 0.5, 0.0),), duration=1.0).run(seed=0)
    bearing = np.arctan2(
        trace.targets[:, 0, 1] - trace.robots[:, 0, 1],
        trace.targets[:, 0, 0] - trace.robots[:, 0, 0],
    )
    assert np.allclose(np.cos(trace.robots[:, 0, 3] - bearing), 1.0)


def test_fov_zeroes_a_target_the_camera_does_not_face():
    # camera pans slowly (0.1 rad/s) from facing away (+x) towards the target behind it
    spec = ViewSpec(0.6, 0.12, fov=math.radians(60))
    sim = Simulation(
        spec=spec,
        policy=Scripted(),
        controller=TrackingController(),
        robots=[[0.6, 0.0, 0.0]],
        pans=[0.0],
        targets=[ConstantVelocity(start=(0, 0), facing=0.0)],
        config=SimConfig(duration=2.0, dt=0.02, plan_dt=0.5),
        camera=PanCamera(max_pan_rate=0.1),
    )
    trace = sim.run(seed=0)
    # the robot sits on its goal (E = 1 with the camera aimed) but looks the wrong way
    assert np.all(trace.target_eval[:, 0] == 0.0)
    assert np.all(trace.camera_eval[:, 0] == 0.0)


def test_estimator_hook_is_used():
    class Shifted(PerfectTargets):
        def estimate(self, t, true_targets, rng):
            out = super().estimate(t, true_targets, rng)
            out[:, 1] += 1.0
            return out

    sim = Simulation(
        spec=SPEC,
        policy=Scripted(),
        controller=TrackingController(),
        robots=[[0.6, 0.0, 0.0]],
        targets=[walker()],
        estimator=Shifted(),
        config=SimConfig(duration=0.5, dt=0.02, plan_dt=0.5, goal_motion="hold"),
    )
    trace = sim.run(seed=0)
    assert trace.goals[0, 0] == pytest.approx([0.6, 1.0])


def test_progress_reports_fractions_up_to_one():
    seen = []
    make(duration=1.0).run(seed=0, progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen)


def test_timing_is_reported():
    sim = make(duration=1.0)
    sim.run(seed=0)
    assert sim.timing["steps"] == 50 and sim.timing["plans"] == 3
    assert sim.timing["step_s"] > 0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"duration": 0.0}, r"SimConfig.duration must be > 0, got 0.0"),
        ({"duration": 1.0, "dt": -0.1}, r"SimConfig.dt must be > 0"),
        (
            {"duration": 1.0, "plan_dt": 0.03},
            r"plan_dt must be a whole multiple of dt = 0.02, got 0.03",
        ),
        ({"duration": 1.0, "plan_dt": 0.01}, r"plan_dt must be a whole multiple"),
        ({"duration": 1.01}, r"duration must be a whole multiple of dt"),
        (
            {"duration": 1.0, "goal_motion": "drift"},
            r"goal_motion must be one of \('hold', 'extrapolate'\), got 'drift'",
        ),
        ({"duration": 1.0, "record_every": 0}, r"record_every must be an int >= 1, got 0"),
        (
            {"duration": 1.0, "single_camera_max_targets": 1.5},
            r"single_camera_max_targets must be an int >= 1",
        ),
    ],
)
def test_config_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SimConfig(**kwargs)


def test_simulator_validation():
    base = {
        "spec": SPEC,
        "policy": Scripted(),
        "controller": TrackingController(),
        "robots": [[0, 0, 0]],
        "targets": [walker()],
        "config": SimConfig(duration=1.0),
    }
    cases = [
        ({"spec": (0.6, 0.12)}, TypeError, "spec must be a ViewSpec"),
        ({"controller": "kanayama"}, TypeError, "controller must be a Controller"),
        ({"config": {"duration": 1}}, TypeError, "config must be a SimConfig"),
        ({"robots": [[0, 0]]}, ValueError, r"robots must have shape \(N, 3\)"),
        ({"robots": np.zeros((0, 3))}, ValueError, "at least one pose"),
        ({"targets": []}, ValueError, "non-empty sequence of MotionModel"),
        (
            {"limits": [UnicycleLimits(), UnicycleLimits()]},
            ValueError,
            "limits must be one UnicycleLimits or 1 of them",
        ),
        ({"battery": [1.0]}, ValueError, "battery must be one Battery or 1 of them"),
        ({"pans": [0.0, 1.0]}, ValueError, "pans must be 1 finite angles"),
    ]
    for change, error, match in cases:
        with pytest.raises(error, match=match):
            Simulation(**{**base, **change})
