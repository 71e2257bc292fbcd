"""The message schema, key expressions, fault verdicts, options and logs: no network."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from frontview.errors import ParameterError
from frontview.team import FaultPlan, LinkFault, NodeLog, Partition, TeamKeys, TeamOptions
from frontview.team.faults import DELIVER, DROP, Kill, parse_delay, parse_drop, parse_kill
from frontview.team.keys import key_matches
from frontview.team.logs import read_log
from frontview.team.messages import (
    KINDS,
    Battery,
    Clock,
    Detections,
    Goal,
    Heartbeat,
    PlanMessage,
    PlanRequest,
    Pose,
    Ranges,
    RobotTruth,
    Sense,
    TargetEstimates,
    decode,
    encode,
)
from frontview.team.transport import MemoryBus, MemoryTransport

EXAMPLES = [
    Heartbeat(sender="leader", seq=3, step=5, t=0.1, role="leader", term=2, ready=False),
    Pose(robot=1, pose=np.array([0.1, -2.0, math.pi]), covariance=np.eye(3) * 1e-4),
    Battery(robot=2, energy=12.5, level=0.99, alive=True),
    Detections(robot=0, ids=(0, 3), poses=np.array([[1.0, 2.0, 0.5], [3.0, 4.0, -0.5]]),
               sigma=0.02),
    Ranges(robot=0, ids=(1,), ranges=np.array([1.5]), bearings=np.array([0.3]),
           velocities=np.array([[0.1, 0.0]])),
    Sense(robot=0, fix=Pose(robot=0, pose=np.array([1.0, 2.0, 3.0])),
          detections=Detections(robot=0, ids=(1,), poses=np.array([[0.0, 0.0, 0.0]]))),
    RobotTruth(robot=4, state=np.array([1.0, 2.0, 0.3, 0.1, 0.0]), pan=1.0, energy=2.0,
               distance=0.5, alive=False),
    TargetEstimates(estimates=np.array([[0.0, 1.0, 2.0], [np.nan] * 3])),
    PlanMessage(term=1, goals=(Goal(robot=0, point=np.array([np.nan, np.nan]),
                                    velocity=np.zeros(2), hold=np.array([1.0, 2.0]),
                                    targets=(0, 2)),),
                observer=np.array([0.0, -1.0]), estimates=np.zeros((2, 3)),
                plan={"groups": [[0]]}),
    PlanRequest(robot=3, step=25, t=0.5),
    Clock(phase="start", epoch=1.7e9, n_steps=750, truth_every=25),
]


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    if hasattr(a, "to_dict"):
        return json.dumps(a.to_dict()) == json.dumps(b.to_dict())
    if isinstance(a, tuple) and a and hasattr(a[0], "to_dict"):
        return [x.to_dict() for x in a] == [y.to_dict() for y in b]
    return a == b


@pytest.mark.parametrize("message", EXAMPLES, ids=lambda m: m.KIND)
def test_every_kind_round_trips_bit_for_bit(message):
    back = decode(encode(message))
    assert type(back) is type(message)
    for name in vars(message):
        assert _same(getattr(message, name), getattr(back, name)), name


def test_every_registered_kind_has_an_example():
    assert {m.KIND for m in EXAMPLES} == set(KINDS)


def test_floats_survive_exactly():
    x = np.array([0.1 + 0.2, 1 / 3, np.nextafter(1.0, 2.0)])
    assert decode(encode(Pose(pose=x))).pose.tolist() == x.tolist()


def test_header_has_version_and_kind():
    data = json.loads(encode(Battery(sender="robot/2", seq=7)))
    assert (data["v"], data["kind"], data["sender"], data["seq"]) == (1, "battery", "robot/2", 7)


@pytest.mark.parametrize("raw, match", [
    (b"not json", "not JSON"),
    (b"[1, 2]", "JSON object"),
    (b'{"v": 2, "kind": "pose"}', "schema version must be 1, got 2"),
    (b'{"v": 1, "kind": "teleport"}', "unknown message kind 'teleport'"),
    (b'{"v": 1, "kind": "pose", "pose": [1, 2]}', r"pose.pose must have shape \(3,\)"),
    (b'{"v": 1, "kind": "pose", "pose": ["a", 1, 2]}', "must be numbers"),
])
def test_bad_messages_are_refused_in_one_line(raw, match):
    with pytest.raises(ParameterError, match=match):
        decode(raw)


def test_keys_and_matching():
    keys = TeamKeys("t1")
    assert keys.robot(2, "pose") == "frontview/t1/robot/2/pose"
    assert key_matches(keys.all_robots("pose"), keys.robot(11, "pose"))
    assert not key_matches(keys.all_robots("pose"), keys.robot(11, "battery"))
    assert key_matches(keys.everything(), keys.world("targets"))
    assert not key_matches(keys.leader("plan"), keys.leader("last_plan"))
    with pytest.raises(ParameterError, match="team name"):
        TeamKeys("a/b")


def test_memory_bus_publish_subscribe_and_query():
    bus = MemoryBus()
    a, b = MemoryTransport(bus), MemoryTransport(bus)
    got: list[tuple[str, bytes]] = []
    b.subscribe("x/*/y", lambda k, p: got.append((k, p)))
    b.serve("x/q", lambda k, p: p + b"!")
    a.publish("x/1/y", b"one")
    a.publish("x/1/z", b"two")
    assert got == [("x/1/y", b"one")]
    assert a.query("x/q", b"hi", timeout=1.0) == [b"hi!"]
    b.close()
    a.publish("x/2/y", b"three")
    assert len(got) == 1 and a.query("x/q", b"hi", timeout=1.0) == []


class TestFaults:
    def test_drop_is_deterministic_per_link_and_about_right(self):
        plan = FaultPlan(links=(LinkFault(drop=0.2),), seed=3)
        first = [plan.verdict("leader", "robot/1", "plan", s, 1.0) for s in range(4000)]
        again = [plan.verdict("leader", "robot/1", "plan", s, 1.0) for s in range(4000)]
        other = [plan.verdict("leader", "robot/2", "plan", s, 1.0) for s in range(4000)]
        assert first == again
        assert first != other  # each receiver of a broadcast loses its own copies
        assert abs(sum(v == DROP for v in first) / 4000 - 0.2) < 0.02

    def test_patterns_windows_and_partitions(self):
        plan = FaultPlan(links=(LinkFault(delay=0.1, src="robot/*", dst="leader",
                                          start=1.0, stop=2.0),),
                         partitions=(Partition(groups=(("leader",), ("robot/3",)),
                                               start=5.0),))
        assert plan.verdict("robot/0", "leader", "pose", 0, 1.5) == pytest.approx(0.1)
        assert plan.verdict("robot/0", "leader", "pose", 0, 2.5) == DELIVER
        assert plan.verdict("leader", "robot/0", "plan", 0, 1.5) == DELIVER
        assert plan.verdict("leader", "robot/3", "plan", 0, 6.0) == DROP
        assert plan.verdict("leader", "robot/2", "plan", 0, 6.0) == DELIVER
        assert plan.verdict("world", "leader", "targets", 0, 1.5) == DELIVER

    def test_cli_forms(self):
        assert parse_drop("0.2") == LinkFault(drop=0.2)
        assert parse_delay("0.05@leader->robot/*:1-3") == LinkFault(
            delay=0.05, src="leader", dst="robot/*", start=1.0, stop=3.0)
        assert parse_kill("leader@3.5") == Kill(node="leader", at=3.5)
        plan = FaultPlan(links=(parse_drop("0.1:2-"),), kills=(parse_kill("robot/2@1"),))
        assert FaultPlan.from_dict(json.loads(json.dumps(plan.to_dict()))) == plan

    @pytest.mark.parametrize("call, match", [
        (lambda: parse_drop("lots"), "--drop must be VALUE"),
        (lambda: LinkFault(drop=1.0), r"LinkFault.drop must be in \[0, 1\), got 1.0"),
        (lambda: LinkFault(delay=-1.0), "LinkFault.delay must be >= 0"),
        (lambda: LinkFault(start=3.0, stop=1.0), "LinkFault.start must be < stop"),
        (lambda: parse_kill("robot/1"), "--kill must be NODE@SECONDS"),
        (lambda: Kill(node="world", at=1.0), "Kill.node must be robot/<id> or leader"),
        (lambda: Partition(groups=(("leader",),)), "two or more non-empty groups"),
        (lambda: FaultPlan.from_dict({"lnks": []}), "unknown keys"),
    ])
    def test_bad_faults(self, call, match):
        with pytest.raises(ParameterError, match=match):
            call()


@pytest.mark.parametrize("kwargs, match", [
    ({"step_timeout": 0}, "TeamOptions.step_timeout must be > 0, got 0"),
    ({"robot_timeout": -1.0}, "TeamOptions.robot_timeout must be > 0"),
    ({"standbys": (0, 0)}, "must not repeat"),
    ({"standbys": (-1,)}, "robot ids >= 0"),
    ({"leader": False, "standbys": ()}, "at least one standby"),
])
def test_bad_options(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        TeamOptions(**kwargs)


def test_options_round_trip_and_succession():
    opts = TeamOptions(standbys=(3, 1), leader_timeout=1.0, realtime=True)
    assert TeamOptions.from_dict(opts.to_dict()) == opts
    assert TeamOptions().succession(8) == (0, 1)
    assert TeamOptions().leader_silence(0.5) == pytest.approx(0.75)
    with pytest.raises(ParameterError, match="names robot 3, but the team has 2"):
        opts.succession(2)


def test_a_log_cut_by_a_crash_loses_only_its_last_line(tmp_path):
    log = NodeLog(tmp_path / "robot-0.jsonl")
    log.write("step", step=0, pose=np.array([np.nan, 1.0]))
    log.write("step", step=1)
    log.close()
    with open(tmp_path / "robot-0.jsonl", "a") as fh:
        fh.write('{"kind": "step", "ste')  # SIGKILL mid-line
    records = read_log(tmp_path / "robot-0.jsonl")
    assert [r["step"] for r in records] == [0, 1]
    assert records[0]["pose"] == [None, 1.0]
