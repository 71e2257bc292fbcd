"""The scenario file's ``perception`` section: parsing, building, and every validation."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from frontview.errors import ScenarioError
from frontview.metrics import target_position_rmse
from frontview.perception import (
    PerfectLocalizer,
    PerfectTargets,
    RobotLocalizer,
    TargetEstimator,
)
from frontview.scenario import build_simulation, parse_scenario
from frontview.scenario.build import simulate
from frontview.sim.perception_hooks import WithFixedObservers

BASE = {
    "name": "unit",
    "sim": {"duration": 1.0, "dt": 0.05, "plan_dt": 0.5},
    "view": {"d_opt": 0.6, "sigma": 0.12},
    "robots": [{"position": [0.0, -0.6], "heading_deg": 90}, {"position": [1.0, -0.6]}],
    "targets": [{"kind": "constant_velocity", "start": [0.0, 0.0], "velocity": [0.05, 0.0]}],
}
FULL = {
    "targets": "kalman",
    "sensor": {"position_sigma": 0.05, "fov_deg": 90},
    "tracker": {"lead_time": 0.25},
    "observers": [{"position": [0.5, 1.0], "heading_deg": -90}],
    "localization": "beacon",
    "beacons": [[-1, -1], [2, -1], [-1, 2]],
    "ranging": {"temperature": 25.0, "n_pings": 3},
    "odometry": {"slip_sigma": 0.03},
    "faults": {"multipath_prob": 0.2},
    "detector": {"alpha": 0.02, "start": "dead-reckoning"},
    "localizer": {"initial_sigma": 0.02, "start": "dead-reckoning"},
}


def with_perception(section):
    data = copy.deepcopy(BASE)
    data["perception"] = section
    return data


def parse(section):
    return parse_scenario(with_perception(section), file="s.yaml")


def test_without_a_section_perception_is_perfect_and_old_files_are_unchanged():
    sc = parse_scenario(copy.deepcopy(BASE), file="s.yaml")
    assert sc.perception is None
    sim = build_simulation(sc)
    assert isinstance(sim.estimator, PerfectTargets) and isinstance(sim.localizer, PerfectLocalizer)
    assert "perception" not in simulate(sc, seed=0).meta


def test_every_field_reaches_its_dataclass():
    p = parse(FULL).perception
    assert p.targets == "kalman" and p.localization == "beacon"
    assert p.sensor.position_sigma == 0.05
    assert p.sensor.fov == pytest.approx(math.pi / 2)  # fov_deg: 90 -> radians
    assert p.tracker.lead_time == 0.25
    assert p.observers == ((0.5, 1.0, pytest.approx(-math.pi / 2)),)
    assert p.beacons == ((-1.0, -1.0), (2.0, -1.0), (-1.0, 2.0))
    lp = p.localizer
    assert lp.ranging.temperature == 25.0 and lp.ranging.n_pings == 3
    assert lp.odometry.slip_sigma == 0.03 and lp.faults.multipath_prob == 0.2
    assert lp.detector is not None and lp.detector.alpha == 0.02
    assert lp.detector.start == "dead-reckoning" and lp.start == "dead-reckoning"
    assert lp.initial_sigma == 0.02


def test_detector_null_solves_plain_eq6():
    section = {"localization": "beacon", "beacons": [[0, 0], [3, 0]], "detector": None}
    assert parse(section).perception.localizer.detector is None


def test_build_gives_fresh_estimators_and_a_run_records_estimates():
    sc = parse(FULL)
    a, b = build_simulation(sc), build_simulation(sc)
    assert isinstance(a.estimator, WithFixedObservers)
    assert isinstance(a.estimator.inner, TargetEstimator)
    assert isinstance(a.localizer, RobotLocalizer)
    assert a.estimator is not b.estimator and a.localizer is not b.localizer
    np.testing.assert_array_equal(a.localizer.beacons, [[-1, -1], [2, -1], [-1, 2]])
    trace = simulate(sc, seed=0)
    assert trace.meta["perception"]["targets"] == "kalman"
    assert not np.array_equal(trace.robots_estimated, trace.robots[..., :3])
    again = simulate(sc, seed=0)
    assert again.equals(trace)


def test_plain_kalman_without_observers_is_the_estimator_itself():
    sim = build_simulation(parse({"targets": "kalman"}))
    assert isinstance(sim.estimator, TargetEstimator)
    assert isinstance(sim.localizer, PerfectLocalizer)
    assert isinstance(build_simulation(parse({})).estimator, PerfectTargets)


@pytest.mark.parametrize(("section", "message"), [
    ("kalman", r"s.yaml: perception: expected a mapping"),
    ({"localisation": "beacon"},
     r"s.yaml: perception.localisation: unknown key; did you mean 'localization'\?"),
    ({"targets": "kalmann"},
     r"s.yaml: perception.targets: expected one of kalman, perfect, found 'kalmann'; "
     r"did you mean 'kalman'\?"),
    ({"localization": "beacons"},
     r"s.yaml: perception.localization: expected one of beacon, perfect"),
    ({"sensor": {"position_sigma": 0.1}},
     r"s.yaml: perception.sensor: only used with targets: kalman"),
    ({"beacons": [[0, 0]]}, r"s.yaml: perception.beacons: only used with localization: beacon"),
    ({"localization": "beacon"}, r"s.yaml: perception.beacons: missing required key"),
    ({"localization": "beacon", "beacons": []},
     r"s.yaml: perception.beacons: expected at least one beacon"),
    ({"localization": "beacon", "beacons": [[0, 0, 1]]},
     r"s.yaml: perception.beacons\[0\]: expected a point"),
    ({"targets": "kalman", "sensor": {"position_sigm": 0.1}},
     r"s.yaml: perception.sensor.position_sigm: unknown key; did you mean 'position_sigma'\?"),
    ({"targets": "kalman", "sensor": {"position_sigma": -1}},
     r"s.yaml: perception.sensor.position_sigma: expected > 0, found -1"),
    ({"targets": "kalman", "tracker": {"lead_time": "soon"}},
     r"s.yaml: perception.tracker.lead_time: expected a number, found 'soon'"),
    ({"targets": "kalman", "observers": [{"heading_deg": 0}]},
     r"s.yaml: perception.observers\[0\].position: missing required key"),
    ({"targets": "kalman", "observers": [{"position": [0, 0], "pan_deg": 0}]},
     r"s.yaml: perception.observers\[0\].pan_deg: unknown key"),
    ({"localization": "beacon", "beacons": [[0, 0]], "ranging": {"n_pings": 0.5}},
     r"s.yaml: perception.ranging.n_pings: expected an integer"),
    ({"localization": "beacon", "beacons": [[0, 0]], "faults": {"multipath_prob": 2}},
     r"s.yaml: perception.faults.multipath_prob"),
    ({"localization": "beacon", "beacons": [[0, 0]], "detector": {"start": "best"}},
     r"s.yaml: perception.detector.start: expected one of dead-reckoning, multistart"),
    ({"localization": "beacon", "beacons": [[0, 0]], "localizer": {"heading_gain": 2.0}},
     r"s.yaml: perception.localizer.heading_gain: expected in \[0, 1\], found 2.0"),
    ({"localization": "beacon", "beacons": [[0, 0]], "localizer": {"ranging": {}}},
     r"s.yaml: perception.localizer.ranging: unknown key"),
])
def test_errors_name_the_file_and_key_path(section, message):
    with pytest.raises(ScenarioError, match=message):
        parse(section)


ROOM = {
    "name": "room",
    "sim": {"duration": 1.0, "dt": 0.05, "plan_dt": 0.5},
    "view": {"d_opt": 1.0, "sigma": 0.2},
    "robots": [{"position": [1.0, 1.0]}, {"position": [5.0, 1.0]}],
    "world": {"boundary": [[0, 0], [8, 0], [8, 5], [0, 5]],
              "entrances": {"west": [[0, 1.5], [0, 3.5]]},
              "exits": {"east": [[8, 1.5], [8, 3.5]]}},
    "traffic": {"visitors": [{"entrance": "west", "exit": "east", "enter_at": 0.0,
                              "speed": 0.3}]},
}


def test_kalman_tracking_is_refused_with_traffic_but_localization_is_not():
    data = copy.deepcopy(ROOM)
    data["perception"] = {"targets": "kalman"}
    with pytest.raises(ScenarioError,
                       match=r"room.yaml: perception.targets: kalman tracks a fixed set"):
        parse_scenario(data, file="room.yaml")
    data["perception"] = {"localization": "beacon", "beacons": [[0, 0], [8, 0], [0, 5]]}
    trace = simulate(parse_scenario(data, file="room.yaml"), seed=0)
    assert trace.robots_estimated.shape == (len(trace), 2, 3)


def test_kalman_tracking_in_a_world_with_fixed_targets_runs_and_is_deterministic():
    data = copy.deepcopy(ROOM)
    del data["traffic"]
    data["targets"] = [{"kind": "constant_velocity", "start": [3.0, 2.5],
                        "velocity": [0.1, 0.0]}]
    data["perception"] = {"targets": "kalman"}
    sc = parse_scenario(data, file="room.yaml")
    a, b = simulate(sc, seed=1), simulate(sc, seed=1)
    assert a.equals(b)
    assert np.isfinite(a.targets_estimated).all()
    # a noisy track (birth sigma 0.03 m, detections 0.03 m): off the truth, by centimetres
    assert 0.0 < target_position_rmse(a) < 0.2
