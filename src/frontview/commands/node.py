"""``frontview node``: run one node of a distributed team (robot, leader or world) over Zenoh.

Each node is a Zenoh peer (multicast scouting off) that listens on
``--listen`` (default a free loopback port) and connects to ``--connect``
(the world node's endpoint, usually). A node writes only its log
(``--log FILE``, JSON lines); ``frontview team`` starts a whole team and
merges the logs. Needs the ``[team]`` extra.
"""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from .team import add_fault_options, add_team_options, faults_from, team_options_from

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    """Register ``frontview node``."""
    parser = subparsers.add_parser(
        "node",
        help="run one node of a distributed team (robot, leader or world) over Zenoh",
        description=(
            "Run one node of a scenario's team: `robot --id N` (a robot's body, controller, "
            "camera and battery), `leader` (plans every dT) or `world` (the simulated "
            "targets, the sensors and the clock). Talks over Zenoh in peer mode with "
            "multicast scouting off, on the given endpoints. Writes only --log."
        ),
    )
    parser.add_argument("kind", choices=("robot", "leader", "world"), help="which node")
    parser.add_argument("--scenario", required=True, metavar="SCENARIO_OR_NAME",
                        help="built-in scenario name or YAML path")
    parser.add_argument("--id", type=int, default=None, help="the robot's id (robot nodes)")
    parser.add_argument("--listen", action="append", default=None, metavar="ENDPOINT",
                        help="Zenoh endpoint to listen on (default tcp/127.0.0.1:0); repeatable")
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT",
                        help="Zenoh endpoint to connect to, e.g. tcp/127.0.0.1:7447; repeatable")
    parser.add_argument("--log", type=Path, default=None, help="the node's log (JSON lines)")
    parser.add_argument("--options-json", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--faults-json", default=None, help=argparse.SUPPRESS)
    add_team_options(parser)
    add_fault_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview node``."""
    try:
        from ..team.zenoh_transport import ZenohEndpoints, ZenohTransport
    except ImportError:
        raise ParameterError("frontview node needs Zenoh: pip install 'frontview[team]'"
                             ) from None
    from ..team import LeaderNode, NodeLog, RobotNode, WorldNode, load_team_scenario

    if args.kind == "robot" and args.id is None:
        raise ParameterError("frontview node robot needs --id N")
    options = team_options_from(args)
    faults = faults_from(args)
    scenario = load_team_scenario(args.scenario, duration=args.duration)
    if args.kind == "robot" and not 0 <= args.id < len(scenario.robots):
        raise ParameterError(f"--id must be in [0, {len(scenario.robots)}) for "
                             f"{scenario.name}, got {args.id}")
    endpoints = ZenohEndpoints(listen=tuple(args.listen or ("tcp/127.0.0.1:0",)),
                               connect=tuple(args.connect))
    log = None if args.log is None else NodeLog(args.log)
    transport = ZenohTransport(endpoints)
    node: Any
    if args.kind == "world":
        node = WorldNode(scenario, transport, options=options, faults=faults, log=log)
    elif args.kind == "leader":
        node = LeaderNode(scenario, transport, options=options, faults=faults, log=log)
    else:
        node = RobotNode(scenario, args.id, transport, options=options, faults=faults, log=log)

    def stop(signum: int, frame: Any) -> None:
        node.stopped.set()

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, stop)
    try:
        done = node.run()
    finally:
        node.close()
        if log is not None:
            log.close()
    print(f"{node.name}: done ({done})", file=sys.stderr)
    return 0
