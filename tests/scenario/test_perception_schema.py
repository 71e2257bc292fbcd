"""The scenario file's ``perception`` section: stages by registered name, presets, the
earlier format, building, and every validation."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from frontview.errors import ScenarioError
from frontview.metrics import target_position_rmse
from frontview.perception import (
    MultiTargetTracker,
    PerfectLocalizer,
    PerfectTargets,
    RobotLocalizer,
)
from frontview.scenario import build_simulation, parse_scenario
from frontview.scenario.build import simulate
from frontview.sensors import BeaconSensor, CameraSensor

BASE = {
    "name": "unit",
    "sim": {"duration": 1.0, "dt": 0.05, "plan_dt": 0.5},
    "view": {"d_opt": 0.6, "sigma": 0.12},
    "robots": [{"position": [0.0, -0.6], "heading_deg": 90}, {"position": [1.0, -0.6]}],
    "targets": [{"kind": "constant_velocity", "start": [0.0, 0.0], "velocity": [0.05, 0.0]}],
}
FULL = {
    "sensor": {"kind": "camera", "position_sigma": 0.05, "fov_deg": 90, "period": 0.1},
    "tracker": {"kind": "gnn", "lead_time": 0.25, "confirm_hits": 2, "delete_after": 2.0},
    "observers": [{"position": [0.5, 1.0], "heading_deg": -90}],
    "pose_sensor": {"kind": "beacon", "beacons": [[-1, -1], [2, -1], [-1, 2]],
                    "ranging": {"temperature": 25.0, "n_pings": 3},
                    "odometry": {"slip_sigma": 0.03}, "faults": {"multipath_prob": 0.2},
                    "initial_sigma": 0.02},
    "localizer": {"kind": "beacon", "detector": {"alpha": 0.02, "start": "dead-reckoning"},
                  "start": "dead-reckoning", "heading_gain": 0.4},
    "scoring": {"c": 0.5, "p": 2},
}
OLD = {  # the format before issue 12: still read
    "targets": "kalman",
    "sensor": {"position_sigma": 0.05, "fov_deg": 90},
    "tracker": {"lead_time": 0.25},
    "localization": "beacon",
    "beacons": [[-1, -1], [2, -1], [-1, 2]],
    "ranging": {"temperature": 25.0, "n_pings": 3},
    "detector": {"alpha": 0.02, "start": "dead-reckoning"},
    "localizer": {"initial_sigma": 0.02, "start": "dead-reckoning"},
}


def with_perception(section, base=BASE):
    data = copy.deepcopy(base)
    data["perception"] = section
    return data


def parse(section):
    return parse_scenario(with_perception(section), file="s.yaml")


def test_without_a_section_perception_is_perfect_and_old_files_are_unchanged():
    sc = parse_scenario(copy.deepcopy(BASE), file="s.yaml")
    assert sc.perception is None
    sim = build_simulation(sc)
    assert isinstance(sim.estimator, PerfectTargets) and isinstance(sim.localizer, PerfectLocalizer)
    trace = simulate(sc, seed=0)
    assert "perception" not in trace.meta and trace.gospa is None


def test_every_field_reaches_its_stage():
    p = parse(FULL).perception
    assert p.targets == "gnn" and p.localization == "beacon"
    assert p.sensor.options["position_sigma"] == 0.05
    assert p.sensor.options["fov"] == pytest.approx(math.pi / 2)  # fov_deg: 90 -> radians
    assert p.sensor.options["period"] == 0.1
    assert p.tracker.options == {"lead_time": 0.25, "confirm_hits": 2, "delete_after": 2.0}
    assert p.observers == ((0.5, 1.0, pytest.approx(-math.pi / 2)),)
    assert p.beacons == ((-1.0, -1.0), (2.0, -1.0), (-1.0, 2.0))
    assert p.scoring == (0.5, 2.0)
    lp = p.localizer_params()
    assert lp.ranging.temperature == 25.0 and lp.ranging.n_pings == 3
    assert lp.odometry.slip_sigma == 0.03 and lp.faults.multipath_prob == 0.2
    assert lp.detector is not None and lp.detector.alpha == 0.02
    assert lp.detector.start == "dead-reckoning" and lp.start == "dead-reckoning"
    assert lp.initial_sigma == 0.02 and lp.heading_gain == 0.4


def test_the_earlier_format_is_read_into_the_stages():
    p = parse(OLD).perception
    assert p.tracker.kind == "gnn" and p.tracker.options == {"lead_time": 0.25}
    assert p.sensor.kind == "camera" and p.sensor.options["max_range"] == 4.0  # the old default
    assert p.beacons == ((-1.0, -1.0), (2.0, -1.0), (-1.0, 2.0))
    lp = p.localizer_params()
    assert lp.ranging.n_pings == 3 and lp.detector.alpha == 0.02 and lp.initial_sigma == 0.02


def test_presets_and_names():
    assert not parse("perfect").perception.estimated
    est = parse("estimated").perception
    assert (est.sensor.kind, est.tracker.kind, est.pose_sensor.kind, est.localizer.kind) == (
        "camera", "gnn", "beacon", "beacon")
    assert est.sensor.options["period"] == 0.05  # every simulation step
    # the corners of the scene (robots' and targets' starts), 1 m out
    assert est.beacons == ((-1.0, -1.6), (2.0, -1.6), (-1.0, 1.0), (2.0, 1.0))
    mixed = parse({"preset": "estimated", "localizer": "perfect"}).perception
    assert mixed.tracker.kind == "gnn" and mixed.localizer.kind == "perfect"
    assert mixed.pose_sensor is None
    only = parse({"tracker": "gnn"}).perception
    assert only.sensor.kind == "camera" and only.localizer.kind == "perfect"


def test_detector_null_solves_plain_eq6():
    section = {"localizer": {"kind": "beacon", "detector": None},
               "pose_sensor": {"kind": "beacon", "beacons": [[0, 0], [3, 0]]}}
    assert parse(section).perception.localizer_params().detector is None


def test_build_gives_fresh_stages_and_a_run_records_tracking():
    sc = parse(FULL)
    a, b = build_simulation(sc), build_simulation(sc)
    assert isinstance(a.estimator, MultiTargetTracker) and a.estimator.options.confirm_hits == 2
    assert isinstance(a.tracking.sensor, CameraSensor) and len(a.tracking.sensor.fixed) == 1
    assert isinstance(a.localizer, RobotLocalizer) and isinstance(a.pose_sensor, BeaconSensor)
    assert a.estimator is not b.estimator and a.localizer is not b.localizer
    np.testing.assert_array_equal(a.pose_sensor.beacons, [[-1, -1], [2, -1], [-1, 2]])
    assert a.tracking.scan_every == 2 and a.tracking.scoring.c == 0.5
    trace = simulate(sc, seed=0)
    assert trace.meta["perception"]["targets"] == "gnn"
    assert trace.meta["tracking"]["gospa"] == {"c": 0.5, "p": 2.0, "alpha": 2.0}
    assert trace.gospa.shape == (len(trace),) and trace.target_track.shape == (len(trace), 1)
    assert not np.array_equal(trace.robots_estimated, trace.robots[..., :3])
    assert simulate(sc, seed=0).equals(trace)


@pytest.mark.parametrize(("section", "message"), [
    ("kalman", r"s.yaml: perception: expected one of estimated, perfect, found 'kalman'"),
    ({"presets": "estimated"},
     r"s.yaml: perception.presets: unknown key; did you mean 'preset'\?"),
    ({"tracker": "gnm"}, r"s.yaml: perception.tracker: expected one of gnn, perfect, found "
                         r"'gnm'; did you mean 'gnn'\?"),
    ({"tracker": {"confirm_hits": 2}}, r"s.yaml: perception.tracker.kind: missing required key"),
    ({"tracker": {"kind": "gnn", "confirm_hits": 9}},
     r"s.yaml: perception.tracker.confirm_hits: expected in \[1, confirm_window=4\]"),
    ({"tracker": {"kind": "gnn", "delete_afte": 1}},
     r"s.yaml: perception.tracker.delete_afte: unknown key; did you mean 'delete_after'\?"),
    ({"sensor": "camera"}, r"s.yaml: perception.sensor: only used with a tracker"),
    ({"tracker": "gnn", "sensor": "beacon"},
     r"s.yaml: perception.sensor: expected a target sensor, found 'beacon'"),
    ({"tracker": "gnn", "sensor": {"kind": "camera", "position_sigm": 0.1}},
     r"s.yaml: perception.sensor.position_sigm: unknown key; did you mean 'position_sigma'\?"),
    ({"tracker": "gnn", "sensor": {"kind": "camera", "position_sigma": -1}},
     r"s.yaml: perception.sensor.position_sigma: expected > 0, found -1"),
    ({"tracker": "gnn", "observers": [{"heading_deg": 0}]},
     r"s.yaml: perception.observers\[0\].position: missing required key"),
    ({"observers": [{"position": [0, 0]}]}, r"s.yaml: perception.observers: only used with"),
    ({"localizer": "beacons"}, r"s.yaml: perception.localizer: expected one of beacon, perfect"),
    ({"pose_sensor": "beacon"}, r"s.yaml: perception.pose_sensor: only used with a localizer"),
    ({"localizer": "beacon", "pose_sensor": "camera"},
     r"s.yaml: perception.pose_sensor: expected a pose sensor, found 'camera'"),
    ({"localizer": "beacon", "pose_sensor": "beacon"},
     r"s.yaml: perception.pose_sensor.beacons: missing required key"),
    ({"localizer": "beacon", "pose_sensor": {"kind": "beacon", "beacons": []}},
     r"s.yaml: perception.pose_sensor.beacons: expected at least one beacon"),
    ({"localizer": "beacon", "pose_sensor": {"kind": "beacon", "beacons": [[0, 0, 1]]}},
     r"s.yaml: perception.pose_sensor.beacons\[0\]: expected a point"),
    ({"localizer": "beacon",
      "pose_sensor": {"kind": "beacon", "beacons": [[0, 0]], "ranging": {"n_pings": 0.5}}},
     r"s.yaml: perception.pose_sensor.ranging.n_pings: expected an integer"),
    ({"localizer": {"kind": "beacon", "detector": {"start": "best"}}},
     r"s.yaml: perception.localizer.detector.start: expected one of dead-reckoning, "
     r"multistart"),
    ({"localizer": {"kind": "beacon", "heading_gain": 2.0}},
     r"s.yaml: perception.localizer.heading_gain: expected in \[0, 1\], found 2.0"),
    ({"localizer": {"kind": "beacon", "ranging": {}}},
     r"s.yaml: perception.localizer.ranging: unknown key"),
    ({"scoring": {"c": 0}}, r"s.yaml: perception.scoring.c: expected > 0"),
    # the earlier format
    ({"targets": "kalmann"}, r"s.yaml: perception.targets: expected one of .*did you mean "
                             r"'kalman'\?"),
    ({"beacons": [[0, 0]]}, r"s.yaml: perception.beacons: only used with localization: beacon"),
    ({"localization": "beacon"}, r"s.yaml: perception.beacons: missing required key"),
])
def test_errors_name_the_file_and_key_path(section, message):
    with pytest.raises(ScenarioError, match=message):
        parse(section)


ROOM = {
    "name": "room",
    "sim": {"duration": 3.0, "dt": 0.05, "plan_dt": 0.5},
    "view": {"d_opt": 1.0, "sigma": 0.2},
    "robots": [{"position": [1.0, 1.0]}, {"position": [5.0, 1.0]}],
    "world": {"boundary": [[0, 0], [8, 0], [8, 5], [0, 5]],
              "entrances": {"west": [[0, 1.5], [0, 3.5]]},
              "exits": {"east": [[8, 1.5], [8, 3.5]]}},
    "traffic": {"visitors": [{"entrance": "west", "exit": "east", "enter_at": 0.0,
                              "speed": 0.3}]},
}


def test_tracking_runs_with_traffic_and_beacons_cover_the_world():
    sc = parse_scenario(with_perception("estimated", ROOM), file="room.yaml")
    assert sc.perception.beacons == ((-1.0, -1.0), (9.0, -1.0), (-1.0, 6.0), (9.0, 6.0))
    # the hall is wider than the default 5 m ultrasonic reach: the preset reaches across it
    assert sc.perception.localizer_params().ranging.max_range > 11.0
    a, b = simulate(sc, seed=1), simulate(sc, seed=1)
    assert a.equals(b)
    tracked = a.target_track[:, 0] >= 0
    assert tracked[-20:].all()  # the visitor is tracked once it is well inside
    assert 0.0 < target_position_rmse(a) < 0.2
