"""Launching a team: every node in its own process over Zenoh, or all of them in threads.

:func:`run_team` starts the world node, the leader node and one node per
robot as separate processes (``frontview node ...``) on this machine. The
world listens on a loopback port; every other node listens on a free
loopback port of its own and connects to the world's, and Zenoh's gossip
then links every pair of peers directly. Kills are carried out by this
launcher, which follows the world's clock (the ticks in its log):
``SIGKILL`` to the node's process group at the simulated time asked for.
When the world has finished (or everything has stopped), the node logs are
merged into one trace
(:func:`frontview.team.logs.merge_logs`), including those of killed nodes.

:func:`run_team_threads` runs the same nodes as threads of this process, on
an in-memory bus (the unit tests) or on one Zenoh session each (many robot
nodes in one process); a kill there stops the node's thread and closes its
transport, as a crash would.
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ScenarioError, SimulationError
from ..metrics import Metrics, compute_metrics, with_reference
from ..scenario import load_scenario
from ..scenario.schema import Scenario
from ..sim.trace import Trace
from .faults import FaultPlan
from .leader import LeaderNode
from .logs import NodeLog, merge_logs, read_log
from .options import TeamOptions
from .robot import RobotNode
from .transport import MemoryBus, MemoryTransport, Transport
from .world import WorldNode

__all__ = ["TeamRun", "load_team_scenario", "run_team", "run_team_threads", "team_meta"]


@dataclass(frozen=True)
class TeamRun:
    """What a team run produced.

    Attributes
    ----------
    trace : Trace
        The merged trace, with its reference quantities.
    metrics : Metrics
    folder : Path
        Where the node logs are.
    seconds : float
        Wall time of the run.
    plans : tuple of (float, str, int)
        Every plan published: simulated time, by whom, term.
    takeovers : tuple of (float, str, int)
        Every takeover by a standby: simulated time, who, new term.
    latency : tuple of float
        Planning latency of every plan, s.
    stats : dict
        Message counts of each node.
    """

    trace: Trace
    metrics: Metrics
    folder: Path
    seconds: float
    plans: tuple[tuple[float, str, int], ...] = ()
    takeovers: tuple[tuple[float, str, int], ...] = ()
    latency: tuple[float, ...] = ()
    stats: dict[str, dict[str, int]] = field(default_factory=dict)

    def __repr__(self) -> str:
        return (f"TeamRun(mean_evaluation={self.metrics.mean_evaluation:.4g}, "
                f"plans={len(self.plans)}, takeovers={len(self.takeovers)}, "
                f"seconds={self.seconds:.3g})")


def load_team_scenario(source: str | os.PathLike[str], *,
                       duration: float | None = None) -> Scenario:
    """A scenario, optionally cut short to ``duration`` seconds (> 0)."""
    scenario = load_scenario(source)
    if duration is None:
        return scenario
    if not isinstance(duration, int | float) or not 0 < duration:
        raise ScenarioError(f"duration must be > 0 s, got {duration!r}")
    return dataclasses.replace(scenario, sim=dataclasses.replace(scenario.sim,
                                                                 duration=float(duration)))


def team_meta(scenario: Scenario, options: TeamOptions, faults: FaultPlan | None,
              *, mode: str) -> dict[str, Any]:
    """The trace meta of a team run: the in-process run's keys plus ``team``."""
    cfg, controller = scenario.sim, scenario.controller
    kinds = [rb.body for rb in scenario.robots]
    meta: dict[str, Any] = {
        "name": scenario.name, "description": scenario.description, "source": scenario.source,
        "policy": scenario.policy.to_dict(), "dt": cfg.dt, "plan_dt": cfg.plan_dt,
        "duration": cfg.duration, "goal_motion": cfg.goal_motion,
        "single_camera_max_targets": cfg.single_camera_max_targets,
        "controller": {"kind": controller.name,
                       **{k: v for k, v in vars(controller).items() if not k.startswith("_")}},
        "bodies": kinds[0] if len(set(kinds)) == 1 else kinds,
        "seed": options.seed if options.seed is not None else scenario.seed,
        "indexing": "robots and targets from 0 in arrays; camera i+1 in plots",
        "team": {"mode": mode, "options": options.to_dict(),
                 "faults": None if not faults else faults.to_dict()},
    }
    return json.loads(json.dumps(meta, default=str))


def _summary(folder: Path, scenario: Scenario, options: TeamOptions,
             faults: FaultPlan | None, mode: str, seconds: float) -> TeamRun:
    trace = with_reference(merge_logs(folder, scenario,
                                      meta=team_meta(scenario, options, faults, mode=mode)))
    plans, takeovers, latency, stats = [], [], [], {}
    dt = scenario.sim.dt
    for path in sorted(folder.glob("*.jsonl")):
        node = path.stem.replace("robot-", "robot/")
        for rec in read_log(path):
            if rec["kind"] == "plan":
                plans.append((rec["step"] * dt, node, int(rec["term"])))
                latency.append(float(rec["latency"]))
            elif rec["kind"] == "takeover":
                takeovers.append((float(rec["t"]), node, int(rec["term"])))
            elif rec["kind"].endswith("_end") and "stats" in rec:
                stats[node] = rec["stats"]
    return TeamRun(trace=trace, metrics=compute_metrics(trace), folder=folder, seconds=seconds,
                   plans=tuple(sorted(plans)), takeovers=tuple(sorted(takeovers)),
                   latency=tuple(latency), stats=stats)


# ---------------------------------------------------------------- threads


def run_team_threads(
    scenario: Scenario, *, options: TeamOptions | None = None, faults: FaultPlan | None = None,
    folder: str | os.PathLike[str] | None = None,
    transport: Callable[[str], Transport] | None = None,
    timeout: float = 600.0,
) -> TeamRun:
    """Run the team as threads of this process (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
    options : TeamOptions, optional
    faults : FaultPlan, optional
        Kills stop the node's thread at the given simulated time.
    folder : path, optional
        Where the node logs go; default a new temporary folder.
    transport : callable, optional
        ``transport(node_name) -> Transport``; default one shared in-memory bus.
    timeout : float
        Wall seconds before the run is abandoned (:class:`SimulationError`).
    """
    options = options or TeamOptions()
    out = Path(tempfile.mkdtemp(prefix="frontview-team-")) if folder is None else Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    bus = MemoryBus()
    make = transport or (lambda name: MemoryTransport(bus))
    nodes: dict[str, Any] = {}
    logs: list[NodeLog] = []

    def log(name: str) -> NodeLog:
        logs.append(NodeLog(out / f"{name.replace('/', '-')}.jsonl"))
        return logs[-1]

    nodes["world"] = WorldNode(scenario, make("world"), options=options, faults=faults,
                               log=log("world"))
    if options.leader:
        nodes["leader"] = LeaderNode(scenario, make("leader"), options=options, faults=faults,
                                     log=log("leader"))
    for r in range(len(scenario.robots)):
        nodes[f"robot/{r}"] = RobotNode(scenario, r, make(f"robot/{r}"), options=options,
                                        faults=faults, log=log(f"robot/{r}"))
    kills = sorted((faults.kills if faults else ()), key=lambda k: k.at)
    errors: list[BaseException] = []

    def body(node: Any) -> None:
        try:
            node.run()
        except BaseException as exc:  # reported after the join
            if node.stopped.is_set():
                return  # killed mid-publication: that is the crash we asked for
            errors.append(exc)
            nodes["world"].stopped.set()

    threads = [threading.Thread(target=body, args=(node,), name=name, daemon=True)
               for name, node in nodes.items()]
    tic = time.perf_counter()
    for th in threads:
        th.start()
    world, deadline = nodes["world"], time.monotonic() + timeout
    pending = list(kills)
    try:
        while threads[0].is_alive():
            if time.monotonic() > deadline:
                raise SimulationError(f"team run did not finish in {timeout} s")
            while pending and world.step * scenario.sim.dt >= pending[0].at - 1e-9:
                victim = nodes.get(pending.pop(0).node)
                if victim is not None:
                    victim.close()
            threads[0].join(0.005)
        for th in threads[1:]:
            th.join(max(1.0, 2 * options.step_timeout))
    finally:
        for node in nodes.values():
            node.close()
        for lg in logs:
            lg.close()
    if errors:
        raise errors[0]
    return _summary(out, scenario, options, faults, "threads", time.perf_counter() - tic)


# ---------------------------------------------------------------- processes


def _node_command(kind: str, source: str, *, robot: int | None, listen: str,
                  connect: Sequence[str], log: Path, options: TeamOptions,
                  faults: FaultPlan | None, duration: float | None) -> list[str]:
    cmd = [sys.executable, "-m", "frontview", "node", kind, "--scenario", str(source),
           "--listen", listen, "--log", str(log),
           "--options-json", json.dumps(options.to_dict())]
    for endpoint in connect:
        cmd += ["--connect", endpoint]
    if robot is not None:
        cmd += ["--id", str(robot)]
    if faults:
        cmd += ["--faults-json", json.dumps(faults.to_dict())]
    if duration is not None:
        cmd += ["--duration", repr(float(duration))]
    return cmd


def _world_step(path: Path, last: int) -> int:
    """The latest step the world's log has reached (its ``tick`` records)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            fh.seek(max(0, fh.tell() - 4096))
            tail = fh.read().decode(errors="replace").splitlines()
    except OSError:
        return last
    for line in reversed(tail):
        if '"kind":"tick"' in line:
            try:
                return max(last, int(json.loads(line)["step"]))
            except (ValueError, KeyError):
                continue
    return last


def run_team(
    source: str | os.PathLike[str], *, options: TeamOptions | None = None,
    faults: FaultPlan | None = None, folder: str | os.PathLike[str] | None = None,
    duration: float | None = None, timeout: float = 600.0, port: int | None = None,
) -> TeamRun:
    """Run the team of scenario ``source`` as processes over Zenoh on loopback.

    Parameters
    ----------
    source : str or path
        A built-in scenario name or a YAML file (each node loads it itself).
    options : TeamOptions, optional
    faults : FaultPlan, optional
        Link faults go to every node; kills are done by the launcher.
    folder : path, optional
        Where the node logs go; default a new temporary folder.
    duration : float, optional
        Cut the scenario short (s).
    timeout : float
        Wall seconds before the run is abandoned; every process is killed.
    port : int, optional
        The world's loopback port; default a free one.

    Raises
    ------
    SimulationError
        If the run does not finish in ``timeout`` or the world node fails.
    """
    from .zenoh_transport import free_port

    options = options or TeamOptions()
    scenario = load_team_scenario(source, duration=duration)
    out = Path(tempfile.mkdtemp(prefix="frontview-team-")) if folder is None else Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    hub = f"tcp/127.0.0.1:{port or free_port()}"
    own = "tcp/127.0.0.1:0"
    specs: list[tuple[str, str, int | None]] = [("world", "world", None)]
    if options.leader:
        specs.append(("leader", "leader", None))
    specs += [(f"robot/{r}", "robot", r) for r in range(len(scenario.robots))]
    procs: dict[str, subprocess.Popen[bytes]] = {}
    errs: dict[str, Any] = {}
    clock = {"step": -1}
    tic = time.perf_counter()
    try:
        for name, kind, robot in specs:
            cmd = _node_command(kind, str(source), robot=robot,
                                listen=hub if kind == "world" else own,
                                connect=() if kind == "world" else (hub,),
                                log=out / f"{name.replace('/', '-')}.jsonl", options=options,
                                faults=faults, duration=duration)
            errs[name] = open(out / f"{name.replace('/', '-')}.stderr", "wb")
            procs[name] = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=errs[name],
                                           start_new_session=True)
        pending = sorted((faults.kills if faults else ()), key=lambda k: k.at)
        deadline = time.monotonic() + timeout
        world = procs["world"]
        while world.poll() is None:
            if time.monotonic() > deadline:
                raise SimulationError(f"team run did not finish in {timeout} s "
                                      f"(logs in {out})")
            if pending:
                clock["step"] = _world_step(out / "world.jsonl", clock["step"])
            while pending and clock["step"] * scenario.sim.dt >= pending[0].at - 1e-9:
                victim = procs.get(pending.pop(0).node)
                if victim is not None and victim.poll() is None:
                    os.killpg(victim.pid, signal.SIGKILL)
            time.sleep(0.002)
        grace = time.monotonic() + max(3.0, 2 * options.step_timeout)
        while time.monotonic() < grace and any(p.poll() is None for p in procs.values()):
            time.sleep(0.02)
        if world.returncode != 0:
            text = (out / "world.stderr").read_text(errors="replace").strip().splitlines()
            raise SimulationError(f"the world node failed ({world.returncode}): "
                                  f"{text[-1] if text else 'no message'} (logs in {out})")
    finally:
        for proc in procs.values():
            if proc.poll() is None:
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            proc.wait(timeout=10)
        for fh in errs.values():
            fh.close()
    return _summary(out, scenario, options, faults, "processes", time.perf_counter() - tic)

