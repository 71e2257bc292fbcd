"""A distributed team: each robot its own node, a leader that plans every ``dT``, faults.

The paper's team (Section IV.B and its Appendix) as separate nodes that talk
through a :class:`Transport` (in memory, or Zenoh in peer mode on explicit
endpoints: :mod:`frontview.team.zenoh_transport`, the ``[team]`` extra):

* :class:`WorldNode`: the simulated truth of the targets, each robot's
  sensors, the tracking team's estimates, and the clock;
* :class:`RobotNode`: a body (simulated, or a :class:`BodyDriver`), its
  controller, pan camera and battery; a standby leader inside;
* :class:`LeaderNode`: runs the scenario's registered policy every ``dT``
  on what it has heard (:class:`PlanningCore`) and publishes the plan.

Messages are versioned dataclasses (:mod:`frontview.team.messages`) under
the keys of :class:`TeamKeys`. Time runs lock-step by default (a team run
reproduces the in-process run) or in real time. Faults
(:class:`FaultPlan`): lossy and slow links, partitions, killed nodes.
:func:`run_team` launches the team as processes, :func:`run_team_threads`
as threads. Importing this package does not import Zenoh.
"""

from __future__ import annotations

from .faults import FaultPlan, Kill, LinkFault, Partition
from .keys import TeamKeys
from .launch import TeamRun, load_team_scenario, run_team, run_team_threads
from .leader import LeaderNode, PlanningCore
from .logs import NodeLog, merge_logs
from .messages import SCHEMA_VERSION, decode, encode
from .options import TeamOptions
from .robot import BodyDriver, RobotNode, SimulatedBody
from .transport import MemoryBus, MemoryTransport, Transport
from .world import WorldNode, target_paths

__all__ = [
    "SCHEMA_VERSION",
    "BodyDriver",
    "FaultPlan",
    "Kill",
    "LeaderNode",
    "LinkFault",
    "MemoryBus",
    "MemoryTransport",
    "NodeLog",
    "Partition",
    "PlanningCore",
    "RobotNode",
    "SimulatedBody",
    "TeamKeys",
    "TeamOptions",
    "TeamRun",
    "Transport",
    "WorldNode",
    "decode",
    "encode",
    "load_team_scenario",
    "merge_logs",
    "run_team",
    "run_team_threads",
    "target_paths",
]
