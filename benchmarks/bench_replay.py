"""Replay size and load time in headless Chromium; with --docs, the docs' screenshot and layout.

    python benchmarks/bench_replay.py [--out out/bench-replay] [--docs]

Measures, for paper-fig6 (15 s), crowded (30 s) and a generated 100-robot run
(100 robots, 20 targets, 20 s): the HTML file size, the time from navigation
to the first drawn frame (median of 3 loads, ``performance.now()`` in the
page when it is ready) and the mean time to draw one frame after a seek.
With ``--docs`` it also writes ``docs/images/replay-paper-fig6.png`` (the
replay at t = 6 s) and ``docs/foxglove-layout.json``. Needs Chromium on PATH.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import time
from pathlib import Path

import numpy as np

from frontview.scenario import load_scenario, parse_scenario, simulate
from frontview.viz import write_replay

DOCS = Path(__file__).resolve().parent.parent / "docs"


def hundred_robots(duration: float = 20.0, n_robots: int = 100, n_targets: int = 20) -> dict:
    """A 100-robot scenario in YAML form: robots on a grid, targets crossing it."""
    rng = np.random.default_rng(0)
    side = int(np.ceil(np.sqrt(n_robots)))
    robots = [{"position": [float(2.0 * (i % side)), float(2.0 * (i // side))],
               "heading_deg": 90} for i in range(n_robots)]
    targets = [{"kind": "constant_velocity",
                "start": [float(rng.uniform(0, 18)), float(rng.uniform(0, 18))],
                "velocity": [float(v) for v in rng.uniform(-0.15, 0.15, 2)]}
               for _ in range(n_targets)]
    return {"name": "hundred-robots", "seed": 0,
            "sim": {"duration": duration, "dt": 0.05, "plan_dt": 0.5},
            "view": {"d_opt": 1.0, "sigma": 0.2},  # the default policy, threshold 0.5
            "robots": robots, "targets": targets}


def measure(browser, path: Path, loads: int = 3) -> dict:
    page = browser.new_page(viewport={"width": 1280, "height": 820})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    ready = []
    for _ in range(loads):
        page.goto(path.as_uri())
        page.wait_for_function("() => window.frontviewReplay && window.frontviewReplay.ready")
        ready.append(page.evaluate("frontviewReplay.loadMs"))
    frames = page.evaluate("""() => { const r = window.frontviewReplay, out = [];
        for (let j = 0; j < 50; j++) { r.seek(Math.floor(j * (r.samples - 1) / 49));
          out.push(r.frameMs); } return out; }""")
    page.close()
    return {"load_ms": statistics.median(ready), "frame_ms": statistics.mean(frames),
            "errors": errors}


def write_layout(path: Path) -> None:
    import foxglove.layouts as fl

    plot = fl.PlotPanel(title="evaluation", config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=f"/frontview/evaluation.cameras[{i}].evaluation",
                             label=f"camera {i + 1}") for i in range(8)]
        + [fl.PlotSeries(value="/frontview/evaluation.single_camera_best",
                         label="single-camera best"),
           fl.PlotSeries(value="/frontview/evaluation.threshold", label="threshold")],
        min_y_value=0.0, max_y_value=1.05, show_legend=True))
    layout = fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=2, content=fl.ThreeDeePanel(
            title="scene", config=fl.ThreeDeeConfig(fixed_frame="world", follow_tf="world"))),
        fl.SplitItem(proportion=1, content=fl.SplitContainer(direction="column", items=[
            fl.SplitItem(content=plot),
            fl.SplitItem(content=fl.RawMessagesPanel(
                title="plan", config=fl.RawMessagesConfig(topic_path="/frontview/plan"))),
        ])),
    ]))
    path.write_text(json.dumps(json.loads(layout.to_json()), indent=2) + "\n")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/bench-replay"))
    parser.add_argument("--docs", action="store_true")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    runs = {"paper-fig6": lambda: simulate(load_scenario("paper-fig6"), seed=0),
            "crowded": lambda: simulate(load_scenario("crowded"), seed=0),
            "hundred-robots": lambda: simulate(parse_scenario(hundred_robots(),
                                                              file="hundred.yaml"), seed=0)}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        for name, make in runs.items():
            tic = time.perf_counter()
            trace = make()
            sim_s = time.perf_counter() - tic
            info = write_replay(trace, args.out / f"{name}.html")
            res = measure(browser, info.path)
            print(f"{name}: {trace.n_robots} robots, {trace.n_targets} targets, "
                  f"{info.source_samples} samples -> {info.samples} kept (stride {info.stride}); "
                  f"{info.bytes / 1e6:.2f} MB; first frame {res['load_ms']:.0f} ms; "
                  f"frame {res['frame_ms']:.1f} ms; page errors {len(res['errors'])}; "
                  f"(simulated in {sim_s:.1f} s)")
            if args.docs and name == "paper-fig6":
                page = browser.new_page(viewport={"width": 1400, "height": 860})
                page.goto(info.path.as_uri())
                page.wait_for_function("() => window.frontviewReplay.ready")
                page.evaluate("frontviewReplay.seekTime(6.0)")
                (DOCS / "images").mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(DOCS / "images" / "replay-paper-fig6.png"))
                page.close()
        browser.close()
    if args.docs:
        write_layout(DOCS / "foxglove-layout.json")
        print(f"wrote {DOCS / 'images' / 'replay-paper-fig6.png'} and "
              f"{DOCS / 'foxglove-layout.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
