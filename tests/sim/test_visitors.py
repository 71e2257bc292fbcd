"""Targets that come and go: visitors' paths and times, the arrival process, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.targets.visitors import ArrivalProcess, Traffic, Visitor, visitor_paths
from frontview.world import Region

HALL = Region(
    boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    entrances={"west": [[0, 2], [0, 4]], "south": [[6, 0], [8, 0]]},
    exits={"east": [[10, 2], [10, 4]], "west": [[0, 2], [0, 4]]},
)
PILLAR = Region(
    boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
    obstacles=[[[4, 2], [6, 2], [6, 4], [4, 4]]],
    entrances={"west": [[0, 2], [0, 4]]},
    exits={"east": [[10, 2], [10, 4]]},
)
INSET = 1.0 + 1e-6  # doorway points sit a hair further in than the clearance


def test_a_visitor_crosses_the_hall_straight_at_its_speed():
    v = Visitor(entrance="west", exit="east", enter_at=2.0, speed=0.5, door_at=0.5)
    t = np.array([0.0, 1.99, 2.0, 4.0, 10.0])
    out = visitor_paths(HALL, [v], t, clearance=0.25)
    x0 = 0.25 * INSET
    # present from t = 2 s, at x0 + 0.5 (t - 2) along y = 3, facing +x
    assert np.isnan(out.poses[:2, 0]).all()
    np.testing.assert_allclose(out.poses[2:, 0], [[x0, 3, 0], [x0 + 1.0, 3, 0],
                                                 [x0 + 4.0, 3, 0]], atol=1e-12)
    # it walks 10 - 2 x0 m at 0.5 m/s and leaves then
    assert out.leave_at[0] == pytest.approx(2.0 + (10 - 2 * x0) / 0.5, rel=1e-12)
    assert out.enter_at[0] == 2.0


def test_presence_is_the_half_open_interval_from_entry_to_exit():
    v = Visitor(entrance="west", exit="east", enter_at=1.0, speed=1.0, door_at=0.5)
    probe = visitor_paths(HALL, [v], [0.0], clearance=0.2)
    leave = float(probe.leave_at[0])
    t = np.array([0.0, np.nextafter(1.0, 0), 1.0, 5.0, np.nextafter(leave, 0), leave, leave + 1])
    out = visitor_paths(HALL, [v], t, clearance=0.2)
    present = ~np.isnan(out.poses[:, 0, 0])
    np.testing.assert_array_equal(present, [False, False, True, True, True, False, False])


def test_the_path_goes_around_an_obstacle_by_the_shortest_way():
    v = Visitor(entrance="west", exit="east", enter_at=0.0, speed=1.0, door_at=0.5)
    out = visitor_paths(PILLAR, [v], np.arange(0.0, 12.0, 0.25), clearance=0.5)
    # around the 2 m pillar grown by 0.5 m: corners (3.5, 1.5) and (6.5, 1.5) (or the
    # mirror pair above); from (0.5, 3): 2 sqrt(3^2 + 1.5^2) + 3 = 9.708204 m
    x0 = 0.5 * INSET
    length = 2 * math.hypot(3.5 - x0, 1.5) + 3.0
    assert out.leave_at[0] == pytest.approx(length, rel=1e-9)
    pts = out.poses[:, 0]
    pts = pts[~np.isnan(pts[:, 0])]
    assert np.all(PILLAR.wall_distance(pts[:, :2]) >= 0.5 - 1e-9)
    np.testing.assert_allclose(np.abs(out.waypoints[0][1] - [0, 3]), [3.5, 1.5], atol=1e-9)


def test_a_stop_and_a_wait_before_the_exit():
    v = Visitor(entrance="west", exit="east", enter_at=0.0, speed=1.0, door_at=0.5,
                stop=(5.0, 5.0), dwell=3.0)
    probe = visitor_paths(HALL, [v], [0.0], clearance=0.2)
    first = math.hypot(5.0 - 0.2 * INSET, 2.0)  # straight from (x0, 3) to the stop
    second = math.hypot(10.0 - 0.2 * INSET - 5.0, 2.0)  # and on to (10 - x0, 3)
    assert probe.leave_at[0] == pytest.approx(first + 3.0 + second, rel=1e-12)
    t = np.array([first - 0.5, first + 0.1, first + 2.9, first + 3.5])
    pose = visitor_paths(HALL, [v], t, clearance=0.2).poses[:, 0]
    # waiting: still at the stop, facing the way it came (up and to the right)
    heading_in = math.atan2(2.0, 5.0 - 0.2 * INSET)
    np.testing.assert_allclose(pose[1:3], [[5, 5, heading_in]] * 2, atol=1e-12)
    assert pose[3, 2] == pytest.approx(math.atan2(-2.0, 5.0 - 0.2 * INSET))


def test_random_doorway_points_come_from_the_visitor_streams():
    v = [Visitor(entrance="west", exit="east", enter_at=0.0, speed=1.0)] * 2
    t = np.array([0.0])
    a = visitor_paths(HALL, v, t, rngs=[np.random.default_rng(1), np.random.default_rng(2)])
    b = visitor_paths(HALL, v, t, rngs=[np.random.default_rng(1), np.random.default_rng(2)])
    np.testing.assert_array_equal(a.poses, b.poses)
    assert a.poses[0, 0, 1] != a.poses[0, 1, 1]  # different streams, different points
    assert np.all((a.poses[0, :, 1] >= 2.0) & (a.poses[0, :, 1] <= 4.0))


def test_arrivals_are_seeded_timed_and_weighted():
    arrivals = ArrivalProcess(rate=2.0, start=1.0, stop=50.0, max_visitors=1000,
                              entrances={"west": 3, "south": 1}, speed=(0.2, 0.4))
    a = arrivals.sample(HALL, 60.0, seed=7)
    assert a == arrivals.sample(HALL, 60.0, seed=7)
    assert a != arrivals.sample(HALL, 60.0, seed=8)
    times = np.array([v.enter_at for v in a])
    assert np.all(np.diff(times) > 0) and times.min() >= 1.0 and times.max() < 50.0
    # about rate x 49 s = 98 arrivals (Poisson: sd ~ 10)
    assert 60 < len(a) < 140
    west = np.mean([v.entrance == "west" for v in a])
    assert 0.6 < west < 0.9  # weight 3 of 4
    # nobody leaves by the door they came in through while another exit exists
    assert all(v.exit == "east" for v in a if v.entrance == "west")
    assert all(0.2 <= v.speed <= 0.4 for v in a)


def test_arrival_counts_follow_the_rate_over_seeds():
    arrivals = ArrivalProcess(rate=0.5, max_visitors=500)
    counts = [len(arrivals.sample(HALL, 40.0, seed=s)) for s in range(300)]
    # mean of a Poisson count with mean 20: standard error sqrt(20 / 300) ~ 0.26
    assert np.mean(counts) == pytest.approx(20.0, abs=1.2)


def test_max_visitors_caps_the_arrivals():
    assert len(ArrivalProcess(rate=10.0, max_visitors=5).sample(HALL, 100.0, seed=0)) == 5


def test_the_only_exit_may_be_the_way_in():
    room = Region(boundary=[[0, 0], [6, 0], [6, 6], [0, 6]],
                  entrances={"door": [[2, 0], [4, 0]]}, exits={"door": [[2, 0], [4, 0]]})
    arrivals = ArrivalProcess(rate=1.0, stops=((3.0, 4.0),), dwell=2.0)
    visitors = arrivals.sample(room, 10.0, seed=0)
    assert visitors and all(v.exit == "door" and v.stop == (3.0, 4.0) for v in visitors)
    out = Traffic(radius=0.2, arrivals=arrivals).sample(room, np.arange(0, 40, 0.5), seed=0)
    # Traffic draws the arrivals up to the last time from the first child of its seed
    arrival_rng, _ = np.random.default_rng(0).spawn(2)
    assert out.poses.shape == (80, len(arrivals.sample(room, 39.5, seed=arrival_rng)), 3)


@given(st.integers(0, 2**31 - 1))
def test_walkers_stay_clear_of_walls_and_obstacles(seed):
    region = Region(
        boundary=[[0, 0], [12, 0], [12, 8], [0, 8]],
        obstacles=[[[3, 2], [4, 2], [4, 6], [3, 6]], [[7, 0], [8, 0], [8, 3], [7, 3]]],
        entrances={"w": [[0, 3], [0, 5]], "n": [[5, 8], [7, 8]]},
        exits={"e": [[12, 3], [12, 5]], "n": [[5, 8], [7, 8]]},
    )
    traffic = Traffic(radius=0.3, arrivals=ArrivalProcess(rate=0.5, stop=10.0,
                                                          stops=((10.0, 1.5), (1.0, 7.0))))
    out = traffic.sample(region, np.arange(0.0, 80.0, 0.5), seed=seed)
    pts = out.poses[..., :2].reshape(-1, 2)
    pts = pts[~np.isnan(pts[:, 0])]
    assert np.all(region.wall_distance(pts) >= 0.3 - 1e-9)
    present = ~np.isnan(out.poses[..., 0])
    t = np.arange(0.0, 80.0, 0.5)[:, None]
    np.testing.assert_array_equal(present, (t >= out.enter_at) & (t < out.leave_at))


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"speed": 0.0}, r"Visitor.speed must be > 0, got 0.0"),
    ({"enter_at": -1.0}, r"Visitor.enter_at must be >= 0, got -1.0"),
    ({"dwell": 2.0}, r"Visitor.dwell needs a stop to wait at, got dwell=2.0"),
    ({"door_at": 1.5}, r"Visitor.door_at must be in \[0, 1\], got 1.5"),
    ({"stop": (1.0,)}, r"Visitor.stop must be a finite point \(x, y\), got \(1.0,\)"),
    ({"entrance": ""}, r"Visitor.entrance must be a doorway name, got ''"),
])
def test_visitor_validation(kwargs, match):
    base = {"entrance": "west", "exit": "east", "enter_at": 0.0, "speed": 0.3}
    with pytest.raises(ValueError, match=match):
        Visitor(**{**base, **kwargs})


def test_visitor_doorways_and_stops_are_checked_against_the_world():
    with pytest.raises(ValueError, match=r"visitors\[0\].entrance: .*did you mean 'west'\?"):
        visitor_paths(HALL, [Visitor(entrance="wset", exit="east", enter_at=0, speed=1)], [0.0])
    with pytest.raises(ValueError, match=r"visitors\[0\].stop \[5.0, 3.0\] is not in the free"):
        visitor_paths(PILLAR, [Visitor(entrance="west", exit="east", enter_at=0, speed=1,
                                       stop=(5.0, 3.0))], [0.0])


def test_no_path_for_a_walker_too_wide_for_the_gap():
    narrow = Region(boundary=[[0, 0], [10, 0], [10, 6], [0, 6]],
                    obstacles=[[[4, 0], [5, 0], [5, 2.7], [4, 2.7]],
                               [[4, 3.3], [5, 3.3], [5, 6], [4, 6]]],
                    entrances={"west": [[0, 2], [0, 4]]}, exits={"east": [[10, 2], [10, 4]]})
    v = Visitor(entrance="west", exit="east", enter_at=0.0, speed=1.0)
    assert visitor_paths(narrow, [v], [0.0], clearance=0.25).leave_at[0] > 9.0
    with pytest.raises(ValueError, match=r"visitors\[0\]: no path from entrance 'west' to exit "
                                         r"'east' for a body of radius 0.4 m"):
        visitor_paths(narrow, [v], [0.0], clearance=0.4)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"rate": 0.0}, r"ArrivalProcess.rate must be > 0, got 0.0"),
    ({"start": 5.0, "stop": 5.0}, r"ArrivalProcess.stop must be > start = 5.0, got 5.0"),
    ({"max_visitors": 0}, r"ArrivalProcess.max_visitors must be an int >= 1, got 0"),
    ({"speed": (0.5, 0.2)}, r"ArrivalProcess.speed must have lo <= hi, got \[0.5, 0.2\]"),
    ({"speed": (0.1, 0.2, 0.3)}, r"ArrivalProcess.speed must be a number or a range"),
    ({"entrances": {"west": 0}}, r"ArrivalProcess.entrances\['west'\] must be a weight > 0"),
    ({"exits": []}, r"ArrivalProcess.exits must name at least one doorway"),
    ({"exits": "east"}, r"ArrivalProcess.exits must be a list of names or a mapping"),
    ({"dwell": 1.0}, r"ArrivalProcess.dwell needs stops to wait at, got 1.0"),
])
def test_arrival_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ArrivalProcess(**{"rate": 1.0, **kwargs})


def test_arrival_doorways_are_checked_against_the_world():
    with pytest.raises(ValueError, match=r"arrivals.exits: no exit named 'est'; did you mean"):
        Traffic(arrivals=ArrivalProcess(rate=1.0, exits=["est"])).check(HALL)
    no_exits = Region(boundary=[[0, 0], [1, 0], [1, 1]], entrances={"a": [[0, 0], [1, 0]]})
    with pytest.raises(ValueError, match=r"ArrivalProcess: the world has no exits"):
        ArrivalProcess(rate=1.0).sample(no_exits, 5.0, seed=0)


def test_traffic_validation_and_description():
    with pytest.raises(ValueError, match=r"Traffic.radius must be > 0, got -0.1"):
        Traffic(radius=-0.1)
    with pytest.raises(TypeError, match=r"Traffic.visitors must hold Visitor objects"):
        Traffic(visitors=({"entrance": "west"},))
    t = Traffic(visitors=(Visitor(entrance="west", exit="east", enter_at=0.0, speed=1.0),),
                arrivals=ArrivalProcess(rate=0.1, entrances=["west"]))
    d = t.to_dict()
    assert d["visitors"][0]["entrance"] == "west"
    assert d["arrivals"]["entrances"] == [["west", 1.0]]


def test_a_normalised_arrival_process_can_be_rebuilt():
    import dataclasses

    a = ArrivalProcess(rate=1.0, entrances={"west": 3, "south": 1}, exits=["east"])
    assert a.entrances == (("west", 3.0), ("south", 1.0)) and a.exits == (("east", 1.0),)
    b = dataclasses.replace(a, rate=2.0)
    assert (b.entrances, b.exits, b.rate) == (a.entrances, a.exits, 2.0)
