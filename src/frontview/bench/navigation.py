"""Navigation: roadmap, paths, avoidance, a crowded swap. Run: python benchmarks/bench_navigation.py

Rows give median wall times over repeats. The crowded swap is issue 5's
"crowded scenario": n disc robots (r = 0.25 m, 1 m/s, dt = 0.1 s) on a 5 m
circle around a pillar each cross to the antipode, with a plain Euler
integrator; it reports collisions (pairs closer than 2r), obstacle entries
(discs overlapping an obstacle or leaving S), arrivals and time per step.

``run(quick=False) -> list[dict]`` is what a ``frontview bench`` suite imports.
"""

from __future__ import annotations

import math
import time

import numpy as np
import shapely

from frontview.bench._timing import median_time
from frontview.world.avoidance import safe_velocities
from frontview.world.navigation import NavigationParams, Navigator
from frontview.world.region import Region
from frontview.world.roadmap import Roadmap

from .visibility import hall  # the same 40 m x 30 m hall with 20 boxes


def swap_room() -> Region:
    """14 m square, a 0.8 m pillar (16-gon) in the middle and two 1 m boxes."""
    ang = np.arange(16) * math.pi / 8
    pillar = 0.8 * np.column_stack([np.cos(ang), np.sin(ang)])
    return Region(
        boundary=[[-7, -7], [7, -7], [7, 7], [-7, 7]],
        obstacles=[pillar, [[2.5, 2.5], [3.5, 2.5], [3.5, 3.5], [2.5, 3.5]],
                   [[-3.5, -3.0], [-2.5, -3.0], [-2.5, -2.0], [-3.5, -2.0]]],
    )


def _spread(region: Region, n: int, gap: float, clearance: float, seed: int) -> np.ndarray:
    """n free points at least ``gap`` apart (greedy thinning of uniform samples)."""
    cand = region.sample_free(50 * n, seed=seed, clearance=clearance)
    keep: list[int] = []
    for i, q in enumerate(cand):
        if not keep or np.hypot(*(cand[keep] - q).T).min() >= gap:
            keep.append(i)
            if len(keep) == n:
                break
    return cand[keep]


def crowded_swap(n: int, *, max_steps: int = 1000) -> dict:
    """Run the antipodal swap; return its counts and timing."""
    world, r, dt = swap_room(), 0.25, 0.1
    ang = 2 * math.pi * np.arange(n) / n
    p = 5.0 * np.column_stack([np.cos(ang), np.sin(ang)])
    nav = Navigator(world, NavigationParams(radius=r, max_speed=1.0, dt=dt))
    nav.set_goals(p, -p)
    blocked = shapely.union_all([shapely.Polygon(o) for o in world.obstacles])
    collisions = entries = steps = 0
    min_gap = math.inf
    step_times = []
    for steps in range(1, max_steps + 1):  # noqa: B007 (steps is reported)
        t = time.perf_counter()
        v = nav.step(p)
        step_times.append(time.perf_counter() - t)
        p = p + dt * v
        d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        collisions += int((d < 2 * r - 1e-9).sum() // 2)
        discs = shapely.buffer(shapely.points(p), r - 1e-9)
        entries += int(shapely.intersects(discs, blocked).sum())
        entries += int((~shapely.covers(world.outer, discs)).sum())
        min_gap = min(min_gap, float(d.min()) - 2 * r)
        if nav.arrived(p).all():
            break
    return {
        "suite": "navigation", "case": f"crowded swap, {n} robots",
        "median_s": float(np.median(step_times)), "per": "step",
        "steps": steps, "sim_time_s": steps * dt, "arrived": int(nav.arrived(p).sum()),
        "collisions": collisions, "obstacle_entries": entries, "min_gap_m": min_gap,
        "replans": nav.n_replans,
    }


def _rows(quick: bool = False) -> list[dict]:
    """Roadmap build, batched paths, avoidance per step, and the crowded swap."""
    repeats = 3 if quick else 7
    world = hall()
    rows = []
    t = median_time(lambda: Roadmap(world, 0.3), repeats=repeats, min_time=0.0)
    rm = Roadmap(world, 0.3)
    rows.append({"suite": "navigation", "case": "Roadmap build, hall, clearance 0.3",
                 "median_s": t, "nodes": len(rm.nodes), "links": rm.n_links})
    pts = world.sample_free(40, seed=1, clearance=0.31)
    t = median_time(lambda: rm.shortest_paths(pts[:20], pts[20:]), repeats=repeats)
    rows.append({"suite": "navigation", "case": "shortest_paths, 20 robots", "median_s": t})
    rng = np.random.default_rng(2)
    for m in (20, 50) if quick else (20, 50, 100):
        p = _spread(world, m, 0.6, 0.3, seed=m)
        vp = rng.normal(0.0, 1.0, p.shape)
        def step(p: np.ndarray = p, vp: np.ndarray = vp) -> object:
            return safe_velocities(p, vp, 0.25, 1.0, world, dt=0.1)

        t = median_time(step, repeats=repeats)
        rows.append({"suite": "navigation", "case": f"safe_velocities, {m} robots",
                     "median_s": t, "per": "step"})
    for n in (20,) if quick else (20, 40):
        rows.append(crowded_swap(n))
    return rows


def run(quick: bool = False) -> list[dict]:
    """The ``navigation`` suite of ``frontview bench``: every row names its suite and kind."""
    rows = _rows(quick=quick)
    for row in rows:
        row["suite"] = "navigation"
        row.setdefault("kind", str(row.get("name", "case")))
    return rows
