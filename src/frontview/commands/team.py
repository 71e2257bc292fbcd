"""``frontview team``: run a scenario's team as processes over Zenoh; write what ``run`` writes.

The world node, the leader node and one node per robot are started as
processes on this machine (``frontview node ...``), talking over Zenoh in
peer mode on loopback (``tcp/127.0.0.1``), multicast scouting off. Outputs go
to ``--out`` (default ``out/<scenario name>-team/``): ``trace.npz``,
``metrics.json``, ``trajectories.png`` and ``evaluation.png`` as for
``frontview run`` (staged and moved in atomically), then ``team.json`` (plans,
takeovers, planning latency, message counts) and ``logs/`` (every node's log).
Needs the ``[team]`` extra (``pip install frontview[team]``).
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
from pathlib import Path
from typing import Any

import yaml

from .._io import write_json
from ..errors import ParameterError

__all__ = ["add_fault_options", "add_parser", "add_team_options", "faults_from", "run",
           "team_options_from"]


def add_team_options(parser: argparse.ArgumentParser) -> None:
    """The options shared by ``frontview team`` and ``frontview node``."""
    parser.add_argument("--realtime", action="store_true",
                        help="every node steps on its own wall clock (default: lock-step "
                             "simulated time, which reproduces `frontview run`)")
    parser.add_argument("--team", default=None,
                        help="key namespace frontview/<team>/... (default: the scenario name)")
    parser.add_argument("--duration", type=float, default=None,
                        help="cut the scenario short to this many seconds")
    parser.add_argument("--seed", type=int, default=None,
                        help="random seed (default: the scenario's own)")
    parser.add_argument("--step-timeout", type=float, default=None,
                        help="wall seconds a lock-step node waits for an expected message "
                             "before taking its sender for silent (default 2)")
    parser.add_argument("--standbys", default=None, metavar="IDS",
                        help="robots that can take over as leader, in order, e.g. 0,1 "
                             "(default: the first two)")
    parser.add_argument("--no-leader", action="store_true",
                        help="no dedicated leader node: the first standby leads from the start")


def add_fault_options(parser: argparse.ArgumentParser) -> None:
    """The link-fault options (see :mod:`frontview.team.faults` for the forms)."""
    parser.add_argument("--drop", action="append", default=[], metavar="P[@SRC->DST][:T0-T1]",
                        help="drop a fraction P of messages on the links (default: between "
                             "robots and leader); repeatable")
    parser.add_argument("--delay", action="append", default=[], metavar="S[@SRC->DST][:T0-T1]",
                        help="deliver messages S seconds late; repeatable")
    parser.add_argument("--partition", action="append", default=[], metavar="A,B|C,D[:T0-T1]",
                        help="cut the team into groups of node patterns; repeatable")
    parser.add_argument("--fault-seed", type=int, default=0,
                        help="seed of which messages are dropped (default 0)")


def team_options_from(args: argparse.Namespace) -> Any:
    """The :class:`~frontview.team.TeamOptions` of parsed arguments."""
    from ..team import TeamOptions

    base = {} if getattr(args, "options_json", None) is None else json.loads(args.options_json)
    if args.realtime:
        base["realtime"] = True
    for name, value in (("team", args.team), ("seed", args.seed),
                        ("step_timeout", args.step_timeout)):
        if value is not None:
            base[name] = value
    if args.standbys is not None:
        try:
            base["standbys"] = [int(x) for x in args.standbys.split(",") if x.strip()]
        except ValueError:
            raise ParameterError(f"--standbys must be robot ids like 0,1, got "
                                 f"{args.standbys!r}") from None
    if args.no_leader:
        base["leader"] = False
    return TeamOptions.from_dict(base)


def faults_from(args: argparse.Namespace) -> Any:
    """The :class:`~frontview.team.FaultPlan` of parsed arguments (and ``--faults`` file)."""
    from ..team.faults import (
        FaultPlan,
        merge,
        parse_delay,
        parse_drop,
        parse_kill,
        parse_partition,
    )

    plans = []
    if getattr(args, "faults_json", None):
        plans.append(FaultPlan.from_dict(json.loads(args.faults_json)))
    if getattr(args, "faults", None) is not None:
        data = yaml.safe_load(Path(args.faults).read_text(encoding="utf-8")) or {}
        plans.append(FaultPlan.from_dict(data))
    links = tuple(parse_drop(x) for x in args.drop) + tuple(parse_delay(x) for x in args.delay)
    parts = tuple(parse_partition(x) for x in args.partition)
    kills = tuple(parse_kill(x) for x in getattr(args, "kill", []))
    plans.insert(0, FaultPlan(links=links, partitions=parts, kills=kills,
                              seed=args.fault_seed))
    return merge(plans)


def add_parser(subparsers: Any) -> None:
    """Register ``frontview team``."""
    parser = subparsers.add_parser(
        "team",
        help="run a scenario as a distributed team over Zenoh; write trace, metrics, plots",
        description=(
            "Run a scenario's team as separate processes on this machine: a world node "
            "(targets, sensors, clock), a leader node (plans every dT) and one node per "
            "robot, over Zenoh in peer mode on loopback, with optional faults. Writes "
            "trace.npz, metrics.json, trajectories.png, evaluation.png (as `frontview run`), "
            "team.json and logs/ into --out, default out/<scenario name>-team/. "
            "Needs the [team] extra."
        ),
    )
    parser.add_argument("scenario", metavar="SCENARIO_OR_NAME",
                        help="built-in scenario name or YAML path")
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default: out/<scenario name>-team/)")
    parser.add_argument("--threads", action="store_true",
                        help="run the nodes as threads of this process on an in-memory bus "
                             "instead of processes over Zenoh")
    parser.add_argument("--kill", action="append", default=[], metavar="NODE@T",
                        help="kill node robot/N or leader at simulated time T s; repeatable")
    parser.add_argument("--faults", type=Path, default=None,
                        help="a YAML file of faults (keys links, partitions, kills, seed)")
    parser.add_argument("--timeout", type=float, default=600.0,
                        help="wall seconds before the run is abandoned (default 600)")
    add_team_options(parser)
    add_fault_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Entry point of ``frontview team``."""
    from ..team import load_team_scenario, run_team, run_team_threads
    from .run import write_outputs

    options = team_options_from(args)
    faults = faults_from(args)
    scenario = load_team_scenario(args.scenario, duration=args.duration)
    out = Path("out") / f"{scenario.name}-team" if args.out is None else Path(args.out)
    logs = Path(tempfile.mkdtemp(prefix="frontview-team-"))
    try:
        if args.threads:
            result = run_team_threads(scenario, options=options, faults=faults, folder=logs,
                                      timeout=args.timeout)
        else:
            try:
                import zenoh  # noqa: F401
            except ImportError:
                raise ParameterError("frontview team needs Zenoh: pip install "
                                     "'frontview[team]' (or use --threads)") from None
            result = run_team(args.scenario, options=options, faults=faults, folder=logs,
                              duration=args.duration, timeout=args.timeout)
        files = list(write_outputs(result.trace, out, metrics=result.metrics))
        shutil.copytree(logs, out / "logs", dirs_exist_ok=True)
        summary = {
            "seconds": result.seconds,
            "plans": [list(p) for p in result.plans],
            "takeovers": [list(p) for p in result.takeovers],
            "planning_latency_s": list(result.latency),
            "messages": result.stats,
        }
        write_json(out / "team.json", summary)
        files += [out / "team.json", out / "logs"]
    finally:
        shutil.rmtree(logs, ignore_errors=True)
    m = result.metrics
    print(f"{scenario.name} (team, {len(result.plans)} plans, {len(result.takeovers)} "
          f"takeovers, {result.seconds:.1f} s): mean evaluation {m.mean_evaluation:.3f}, "
          f"coverage {m.coverage:.3f}, cameras used {m.cameras_used_mean:.2f}, "
          f"handoffs {m.handoffs}")
    for path in files:
        print(f"wrote {path}")
    return 0
