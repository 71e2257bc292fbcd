"""Target motion models: a conformance test over the registry, and each model by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.targets import (
    MOTION_MODELS,
    ConstantVelocity,
    MotionModel,
    RandomWalk,
    Waypoints,
    make_motion,
    register_motion,
)

#: one example instance of every registered model (the conformance test needs one each)
EXAMPLES = {
    "constant_velocity": lambda: ConstantVelocity(start=(1.0, 2.0), velocity=(0.1, -0.2)),
    "waypoints": lambda: Waypoints(points=((0, 0), (1, 0), (1, 1)), speed=0.3, loop=True),
    "random_walk": lambda: RandomWalk(
        start=(0.0, 0.0), speed=0.2, turn_std=1.0, bounds=((-1, -1), (1, 1))
    ),
}
TIMES = np.linspace(0.0, 20.0, 401)


def test_every_registered_model_has_an_example():
    assert set(EXAMPLES) == set(MOTION_MODELS)


@pytest.mark.parametrize("kind", sorted(MOTION_MODELS))
def test_conformance(kind):
    model = EXAMPLES[kind]()
    assert isinstance(model, MotionModel) and model.name == kind
    poses = model.sample(TIMES, np.random.default_rng(3))
    assert poses.shape == (TIMES.size, 3)
    assert np.all(np.isfinite(poses))
    assert np.all((poses[:, 2] >= -math.pi) & (poses[:, 2] < math.pi))
    # same stream, same path; the model itself holds no state
    again = model.sample(TIMES, np.random.default_rng(3))
    assert np.array_equal(poses, again)
    # speed is bounded by the model's (finite differences never exceed it by much)
    step = np.hypot(*np.diff(poses[:, :2], axis=0).T) / np.diff(TIMES)
    assert step.max() < 1.0
    # a given facing overrides the direction of motion
    fixed = type(model)(**{**vars(model), "facing": 0.5}).sample(TIMES, np.random.default_rng(3))
    assert np.allclose(fixed[:, 2], 0.5)
    assert np.array_equal(fixed[:, :2], poses[:, :2])


@pytest.mark.parametrize("kind", sorted(MOTION_MODELS))
def test_times_are_validated(kind):
    model = EXAMPLES[kind]()
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="non-decreasing"):
        model.sample(np.array([0.0, 2.0, 1.0]), rng)
    with pytest.raises(ValueError, match=r"times must have shape \(T,\)"):
        model.sample(np.zeros((2, 2)), rng)
    with pytest.raises(ValueError, match=">= 0"):
        model.sample(np.array([-1.0, 0.0]), rng)


def test_constant_velocity_by_hand():
    # (1, 2) + 3 s * (0.1, -0.2) = (1.3, 1.4); facing atan2(-0.2, 0.1)
    pose = ConstantVelocity(start=(1, 2), velocity=(0.1, -0.2)).sample(
        np.array([3.0]), np.random.default_rng(0)
    )[0]
    assert pose == pytest.approx([1.3, 1.4, math.atan2(-0.2, 0.1)])


def test_still_target_keeps_its_given_facing():
    pose = ConstantVelocity(start=(1, 2), facing=4.0).sample(
        np.array([0.0, 5.0]), np.random.default_rng(0)
    )
    assert pose[:, :2].tolist() == [[1.0, 2.0], [1.0, 2.0]]
    assert pose[:, 2] == pytest.approx([4.0 - 2 * math.pi] * 2)


def test_waypoint_loop_by_hand():
    # unit square at 1 m/s: perimeter 4 m, so t = 4.5 s is 0.5 m into the first side
    square = Waypoints(points=((0, 0), (1, 0), (1, 1), (0, 1)), speed=1.0, loop=True)
    poses = square.sample(np.array([0.0, 2.5, 3.5, 4.5]), np.random.default_rng(0))
    assert poses[:, :2] == pytest.approx(np.array([[0, 0], [0.5, 1], [0, 0.5], [0.5, 0]]))
    assert poses[:, 2] == pytest.approx([0.0, -math.pi, -math.pi / 2, 0.0])


def test_waypoints_stop_at_the_end():
    poses = Waypoints(points=((0, 0), (0, 2)), speed=0.5).sample(
        np.array([2.0, 4.0, 100.0]), np.random.default_rng(0)
    )
    assert poses[:, 1].tolist() == [1.0, 2.0, 2.0]


@given(st.floats(0.0, 3.0), st.floats(0.05, 1.0), st.integers(0, 10_000))
def test_unbounded_random_walk_moves_at_its_speed(turn_std, speed, seed):
    times = np.linspace(0.0, 10.0, 101)
    poses = RandomWalk(start=(0.0, 0.0), speed=speed, turn_std=turn_std).sample(
        times, np.random.default_rng(seed)
    )
    steps = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert steps == pytest.approx(np.full(100, speed * 0.1))
    # facing is the direction of the step that led to each sample
    heading = np.arctan2(*np.diff(poses[:, :2], axis=0).T[::-1])
    assert np.allclose(np.cos(poses[1:, 2] - heading), 1.0)


@given(st.integers(0, 10_000))
def test_bounded_random_walk_stays_in_its_box(seed):
    model = RandomWalk(start=(0.2, -0.3), speed=0.5, turn_std=2.0, bounds=((-0.5, -1), (0.5, 1)))
    poses = model.sample(np.linspace(0, 60, 1201), np.random.default_rng(seed))
    assert poses[:, 0].min() >= -0.5 - 1e-12 and poses[:, 0].max() <= 0.5 + 1e-12
    assert poses[:, 1].min() >= -1 - 1e-12 and poses[:, 1].max() <= 1 + 1e-12


def test_random_walk_heading_diffusion():
    # heading increments are N(0, turn_std^2 dt): with turn_std = 0.5 and dt = 0.1 the
    # variance is 0.025; 20 000 increments estimate it within a few percent
    times = np.arange(20_001) * 0.1
    poses = RandomWalk(start=(0, 0), speed=1.0, turn_std=0.5).sample(
        times, np.random.default_rng(7)
    )
    steps = np.diff(poses[:, :2], axis=0)
    headings = np.unwrap(np.arctan2(steps[:, 1], steps[:, 0]))
    assert np.var(np.diff(headings)) == pytest.approx(0.025, rel=0.05)


def test_random_walk_differs_between_streams():
    model = EXAMPLES["random_walk"]()
    a = model.sample(TIMES, np.random.default_rng(1))
    b = model.sample(TIMES, np.random.default_rng(2))
    assert not np.array_equal(a, b)


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: ConstantVelocity(start=(0, 0)), r"facing must be given for a still target"),
        (
            lambda: ConstantVelocity(start=(0, 0, 0), velocity=(1, 0)),
            r"ConstantVelocity.start must be a point",
        ),
        (
            lambda: ConstantVelocity(start=(0, math.nan), velocity=(1, 0)),
            r"ConstantVelocity.start must be finite",
        ),
        (lambda: ConstantVelocity(start=(0, 0), velocity="fast"), r"velocity must be a point"),
        (
            lambda: ConstantVelocity(start=(0, 0), velocity=(1, 0), facing=math.inf),
            r"facing must be a finite angle",
        ),
        (lambda: Waypoints(points=((0, 0),), speed=1.0), r"points must hold at least 2 points"),
        (
            lambda: Waypoints(points=((0, 0), (0, 0)), speed=1.0),
            r"points\[0\] and the next point coincide",
        ),
        (lambda: Waypoints(points=((0, 0), (1, 0)), speed=0.0), r"Waypoints.speed must be > 0"),
        (
            lambda: Waypoints(points=((0, 0), (1,)), speed=1.0),
            r"Waypoints.points\[1\] must be a point",
        ),
        (lambda: RandomWalk(start=(0, 0), speed=-1.0), r"RandomWalk.speed must be > 0"),
        (lambda: RandomWalk(start=(0, 0), speed=1.0, turn_std=-1.0), r"turn_std must be >= 0"),
        (
            lambda: RandomWalk(start=(5, 0), speed=1.0, bounds=((0, 0), (1, 1))),
            r"start must lie inside bounds",
        ),
        (
            lambda: RandomWalk(start=(0, 0), speed=1.0, bounds=((1, 1), (0, 0))),
            r"bounds must have min < max",
        ),
        (
            lambda: RandomWalk(start=(0, 0), speed=1.0, bounds=(1, 2, 3)),
            r"bounds must be \(\(xmin, ymin\)",
        ),
        (
            lambda: RandomWalk(start=(0, 0), speed=1.0, heading=None),
            r"heading must be a finite angle",
        ),
    ],
)
def test_model_validation(factory, match):
    with pytest.raises(ValueError, match=match):
        factory()


def test_waypoints_loop_flag_type():
    with pytest.raises(TypeError, match=r"Waypoints\.loop must be a bool"):
        Waypoints(points=((0, 0), (1, 0)), speed=1.0, loop="yes")


def test_registry_errors():
    with pytest.raises(ValueError, match=r"did you mean 'random_walk'\?"):
        make_motion("random_wlak")

    class Nameless(MotionModel):
        def sample(self, times, rng):  # pragma: no cover
            return np.zeros((len(times), 3))

    with pytest.raises(ValueError, match="non-empty class attribute 'name'"):
        register_motion(Nameless)

    class Clash(Nameless):
        name = "waypoints"

    with pytest.raises(ValueError, match="'waypoints' is already registered"):
        register_motion(Clash)
