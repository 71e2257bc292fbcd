"""How large a distributed team runs in real time at dT = 0.5 s on this machine.

``python benchmarks/bench_team.py [--quick] [--json] [--duration S]``

A synthetic hallway: M robots on two walls, M/4 targets walking along it,
``dt = 0.05 s``, ``dT = 0.5 s``, the paper's policy. Every team runs with
``--realtime`` (each node on its own wall clock) for ``--duration`` seconds,
in two ways:

* ``processes``: the world, the leader and one process per robot, over Zenoh
  on loopback (``frontview.team.run_team``);
* ``one process``: the same nodes as threads of this process, one Zenoh
  session each (``frontview.team.run_team_threads`` with a Zenoh transport).

A team *keeps up* when 99% of the robots' steps start less than ``dt / 2``
late, the leader publishes every plan and its planning latency stays below
``dT``. The table gives, per team size, the steps' lateness (p99), the leader's
planning latency (median and max), the message rate (all nodes, messages per
wall second) and whether it kept up; the largest size that kept up is the
answer. Needs the ``[team]`` extra.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np

from frontview.team import TeamOptions, load_team_scenario, run_team, run_team_threads
from frontview.team.logs import read_log
from frontview.team.zenoh_transport import ZenohEndpoints, ZenohTransport, free_port

DT, PLAN_DT = 0.05, 0.5


def hallway(m: int) -> str:
    """The YAML of an ``m``-robot hallway with ``max(1, m // 4)`` targets."""
    k = max(1, m // 4)
    half = (m + 1) // 2
    length = max(4.0, 0.6 * half)
    robots = [f"  - {{position: [{0.3 + 0.6 * i:.2f}, -0.05], heading_deg: 90}}"
              for i in range(half)]
    robots += [f"  - {{position: [{0.6 + 0.6 * i:.2f}, 1.05], heading_deg: -90}}"
               for i in range(m - half)]
    targets = [f"  - {{kind: constant_velocity, start: [{0.2 + length * j / k:.2f}, "
               f"{0.4 + 0.2 * (j % 2):.2f}], velocity: [{0.05 + 0.01 * (j % 3):.2f}, 0.0]}}"
               for j in range(k)]
    return textwrap.dedent(f"""\
        name: bench-team-{m}
        description: synthetic hallway for bench_team.py
        seed: 0
        sim: {{duration: 5.0, dt: {DT}, plan_dt: {PLAN_DT}, goal_motion: hold}}
        view: {{d_opt: 0.6, sigma: 0.12}}
        policy: {{kind: paper, threshold: 0.5, assignment: greedy, hysteresis: 0.2}}
        controller: {{kind: kanayama, k_rho: 1.5}}
        robot_defaults: {{max_speed: 0.25}}
        robots:
        """) + "\n".join(robots) + "\ntargets:\n" + "\n".join(targets) + "\n"


def measure(run, folder: Path, duration: float) -> dict:
    """The row of one run: lateness, planning latency, message rate, kept up."""
    late = []
    for path in folder.glob("robot-*.jsonl"):
        late += [r.get("late", 0.0) for r in read_log(path) if r["kind"] == "step"]
    lat = np.array(run.latency) if run.latency else np.array([np.nan])
    sent = sum(s["sent"] for s in run.stats.values())
    expected_plans = round(duration / PLAN_DT) + 1
    p99 = float(np.percentile(late, 99)) if late else float("nan")
    return {
        "late_p99_ms": 1e3 * p99,
        "plan_ms_median": 1e3 * float(np.median(lat)),
        "plan_ms_max": 1e3 * float(np.max(lat)),
        "plans": len(run.plans), "plans_expected": expected_plans,
        "msgs_per_s": sent / duration,
        "kept_up": bool(p99 < DT / 2 and len(run.plans) >= expected_plans
                        and np.max(lat) < PLAN_DT),
        "mean_evaluation": run.metrics.mean_evaluation,
    }


def one_size(m: int, mode: str, duration: float) -> dict:
    work = Path(tempfile.mkdtemp(prefix=f"bench-team-{m}-"))
    source = work / "scenario.yaml"
    source.write_text(hallway(m))
    options = TeamOptions(realtime=True, step_timeout=2.0, startup_timeout=120.0)
    logs = work / "logs"
    if mode == "processes":
        run = run_team(source, options=options, duration=duration, folder=logs, timeout=600)
    else:
        hub = f"tcp/127.0.0.1:{free_port()}"

        def transport(name: str) -> ZenohTransport:
            if name == "world":
                return ZenohTransport(ZenohEndpoints(listen=(hub,)))
            return ZenohTransport(ZenohEndpoints(connect=(hub,)))

        scenario = load_team_scenario(source, duration=duration)
        run = run_team_threads(scenario, options=options, folder=logs, transport=transport,
                               timeout=600)
    row = {"mode": mode, "robots": m, **measure(run, logs, duration)}
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two sizes per mode")
    parser.add_argument("--json", action="store_true", help="print JSON rows")
    parser.add_argument("--duration", type=float, default=5.0, help="simulated s per run")
    args = parser.parse_args(argv)
    sizes = {"processes": (4, 8) if args.quick else (4, 8, 12, 16, 20, 24),
             "one process": (8, 16) if args.quick else (8, 16, 20, 24, 32, 48)}
    rows = []
    for mode, ms in sizes.items():
        for m in ms:
            row = one_size(m, mode, args.duration)
            rows.append(row)
            if not args.json:
                print(f"{mode:12s} M={m:3d}  late p99 {row['late_p99_ms']:7.1f} ms  plan "
                      f"{row['plan_ms_median']:6.1f}/{row['plan_ms_max']:6.1f} ms  "
                      f"plans {row['plans']}/{row['plans_expected']}  "
                      f"{row['msgs_per_s']:7.0f} msg/s  "
                      f"{'keeps up' if row['kept_up'] else 'FALLS BEHIND'}", flush=True)
            if not row["kept_up"]:
                break
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        for mode in sizes:
            ok = [r["robots"] for r in rows if r["mode"] == mode and r["kept_up"]]
            print(f"largest team in real time ({mode}): {max(ok) if ok else 'none'} robots")
    return 0


if __name__ == "__main__":
    sys.exit(main())
