"""Generated scenarios: determinism, counts, clearances, obstacle-free paths, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

from frontview.experiments.generator import GeneratorConfig, generate_scenario
from frontview.scenario import parse_scenario
from frontview.targets import RandomWalk, Waypoints


def test_same_seed_same_scenario_other_seed_other():
    cfg = GeneratorConfig(n_cameras=4, n_targets=2, n_obstacles=2, duration=10.0)
    a, b = generate_scenario(cfg, seed=5), generate_scenario(cfg, seed=5)
    assert a.document == b.document
    assert all(np.array_equal(x, y) for x, y in zip(a.obstacles, b.obstacles, strict=True))
    assert generate_scenario(cfg, seed=6).document != a.document
    assert a.document["seed"] == 5 and a.scenario.seed == 5


def test_counts_speeds_and_batteries():
    cfg = GeneratorConfig(n_cameras=5, n_targets=3, target_speed=(0.02, 0.03),
                          robot_speed=0.2, battery_capacity=40.0, idle_power=0.05)
    sc = generate_scenario(cfg, seed=1).scenario
    assert len(sc.robots) == 5 and len(sc.targets) == 3
    assert all(isinstance(t, RandomWalk) and 0.02 <= t.speed <= 0.03 for t in sc.targets)
    assert all(rb.limits.max_speed == 0.2 and rb.battery.capacity == 40.0 for rb in sc.robots)
    walk = sc.targets[0]
    assert walk.bounds == ((0.3, 0.3), (3.7, 3.7))  # the arena less the margin


def test_yaml_round_trip():
    gen = generate_scenario(GeneratorConfig(n_obstacles=1, policy="nearest"), seed=2)
    again = parse_scenario(yaml.safe_load(gen.to_yaml()), file="g.yaml")
    assert again.robots == gen.scenario.robots and again.targets == gen.scenario.targets
    assert again.policy.kind == "nearest"


@settings(max_examples=25)
@given(st.integers(0, 10_000), st.integers(1, 6), st.integers(1, 3), st.integers(0, 4))
def test_clearances_hold(seed, m, k, n_obs):
    cfg = GeneratorConfig(n_cameras=m, n_targets=k, n_obstacles=n_obs, margin=0.25)
    try:
        gen = generate_scenario(cfg, seed=seed)
    except ValueError as exc:  # a crowded arena is refused, never half-built
        assert "could not" in str(exc)
        return
    assert len(gen.obstacles) == n_obs
    boxes = [Polygon(o) for o in gen.obstacles]
    assert all(Polygon(o).exterior.is_ccw for o in gen.obstacles)
    robots = np.array([rb.position for rb in gen.scenario.robots])
    assert np.all((robots >= 0.25 - 1e-9) & (robots <= 4.0 - 0.25 + 1e-9))
    gaps = np.hypot(*(robots[:, None] - robots[None]).transpose(2, 0, 1))
    assert np.all(gaps[~np.eye(m, dtype=bool)] >= 0.25 - 1e-9)
    for b in boxes:
        assert np.all(shapely.distance(b, shapely.points(robots)) >= 0.25 - 1e-6)
    for t in gen.scenario.targets:
        assert isinstance(t, Waypoints if n_obs else RandomWalk)
        if n_obs:
            legs = [LineString([p, q]) for p, q in
                    zip(t.points, (*t.points[1:], t.points[0]), strict=True)]
            assert all(leg.distance(b) >= 0.25 - 1e-6 for leg in legs for b in boxes)
    assert gen.region().is_free(robots).all()


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"n_targets": 0}, "GeneratorConfig.n_targets must be an int >= 1, got 0"),
    ({"n_obstacles": -1}, "GeneratorConfig.n_obstacles must be an int >= 0"),
    ({"arena": (4.0,)}, "GeneratorConfig.arena must be a pair of numbers"),
    ({"arena": (4.0, -1.0)}, "GeneratorConfig.arena must be > 0"),
    ({"target_speed": (0.1, 0.05)}, "GeneratorConfig.target_speed must be 0 < low <= high"),
    ({"margin": 2.0}, "GeneratorConfig.margin must leave room in the arena"),
    ({"duration": 0.0}, "GeneratorConfig.duration must be > 0, got 0.0"),
    ({"idle_power": -1.0}, "GeneratorConfig.idle_power must be >= 0"),
    ({"target_motion": "brownian"}, "GeneratorConfig.target_motion must be one of"),
    ({"target_motion": "random_walk", "n_obstacles": 2}, "'random_walk' ignores obstacles"),
    ({"policy": 3}, "GeneratorConfig.policy must be a policy name"),
    ({"controller": "pursuitt"}, r"GeneratorConfig.controller must be one of .*pursuit.*, "
                                 r"got 'pursuitt'"),
    ({"controller": None}, "GeneratorConfig.controller must be one of"),
    ({"personal_space": -0.5}, r"GeneratorConfig.personal_space must be >= 0, got -0.5"),
    ({"personal_space": "far"}, "GeneratorConfig.personal_space must be >= 0, got 'far'"),
    ({"foresight": -1.0}, r"GeneratorConfig.foresight must be >= 0, got -1.0"),
    ({"foresight": math.inf}, r"GeneratorConfig.foresight must be >= 0, got inf"),
])
def test_config_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GeneratorConfig(**kwargs)


def test_generation_errors():
    with pytest.raises(ValueError, match="could not place 30 obstacles"):
        generate_scenario(GeneratorConfig(n_obstacles=30, obstacle_size=(0.8, 1.0)), seed=0)
    with pytest.raises(ValueError, match="seed must be an int >= 0"):
        generate_scenario(GeneratorConfig(), seed=-1)
    with pytest.raises(ValueError, match=r"has no field\(s\) \['cameras'\]"):
        GeneratorConfig.from_dict({"cameras": 3})


def test_unknown_policy_name_fails_in_the_scenario_check():
    from frontview.errors import ScenarioError

    with pytest.raises(ScenarioError, match=r"policy\.kind: expected one of acmommt"):
        generate_scenario(GeneratorConfig(policy="closest"), seed=0)


def test_world_section_only_where_the_schema_has_one():
    from frontview.scenario.schema import TOP_KEYS

    cfg = dict(n_cameras=3, n_targets=2, n_obstacles=2, duration=5.0)
    if "world" not in TOP_KEYS:
        with pytest.raises(ValueError, match="needs a scenario schema with a `world` section"):
            GeneratorConfig(world=True, **cfg)
        return
    gen = generate_scenario(GeneratorConfig(world=True, **cfg), seed=3)
    rects = [o["rect"] for o in gen.document["world"]["obstacles"]]
    expect = [[round(float(v), 4) for v in (*o.min(axis=0), *o.max(axis=0))]
              for o in gen.obstacles]
    assert rects == expect
    assert gen.scenario.world is not None
    assert "world" not in generate_scenario(GeneratorConfig(**cfg), seed=3).document


def test_controller_goes_into_the_document_and_the_default_is_unchanged():
    base = generate_scenario(GeneratorConfig(duration=5.0), seed=3)
    chosen = generate_scenario(GeneratorConfig(duration=5.0, controller="pursuit"), seed=3)
    assert base.document["controller"] == {"kind": "kanayama"}
    assert chosen.document["controller"] == {"kind": "pursuit"}
    assert type(chosen.scenario.controller).__name__ == "PursuitController"
    # the controller draws nothing: everything else is the same scenario
    rest = {k: v for k, v in chosen.document.items() if k != "controller"}
    assert rest == {k: v for k, v in base.document.items() if k != "controller"}


def test_personal_space_goes_into_the_document_and_targets_start_outside_it():
    cfg = dict(n_cameras=12, n_targets=6, arena=(6.0, 6.0), duration=5.0)
    # seed 1 of open-few-slow started a target 0.33 m from a robot
    for seed in range(20):
        base = generate_scenario(GeneratorConfig(**cfg), seed=seed)
        spaced = generate_scenario(GeneratorConfig(personal_space=0.5, **cfg), seed=seed)
        assert "personal_space" not in base.document
        assert spaced.document["personal_space"] == 0.5
        assert spaced.scenario.personal_space == 0.5
        assert "foresight" not in spaced.document and spaced.scenario.foresight == 0.0
        ahead = generate_scenario(GeneratorConfig(personal_space=0.5, foresight=12.0, **cfg),
                                  seed=seed)
        assert ahead.document["foresight"] == 12.0 and ahead.scenario.foresight == 12.0
        robots = np.array([rb.position for rb in spaced.scenario.robots])
        assert robots.tolist() == [list(rb.position) for rb in base.scenario.robots]
        starts = np.array([t.start for t in spaced.scenario.targets])
        gaps = np.hypot(*(robots[:, None] - starts[None]).transpose(2, 0, 1))
        assert gaps.min() > 0.55
        if np.hypot(*(robots[:, None] - np.array([t.start for t in base.scenario.targets])[None])
                    .transpose(2, 0, 1)).min() > 0.55:  # nothing to move: the same draws
            assert [list(t.start) for t in base.scenario.targets] == starts.tolist()
