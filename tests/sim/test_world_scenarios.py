"""The built-in world scenarios: zero collisions in `crowded`, and `office` and `atrium` run.

A collision is checked from the trace alone: two robots closer than twice the
navigation radius (overlapping discs), or a robot centre closer than the
radius to a wall or an obstacle (its body inside one, or outside S).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.patches import PathPatch

from frontview.config import SimConfig
from frontview.metrics import compute_metrics
from frontview.plotting.animation import animate
from frontview.plotting.trajectories import plot_trajectories
from frontview.scenario import load_scenario, simulate


def collisions(trace):
    """(robot pairs overlapping, robot-samples touching a wall) counted from the trace."""
    world = trace.world
    r = trace.meta["navigation"]["radius"]
    p = trace.robots[..., :2]
    i, j = np.triu_indices(p.shape[1], 1)
    gap = np.hypot(p[:, i, 0] - p[:, j, 0], p[:, i, 1] - p[:, j, 1])
    # 1e-9 relative: the navigator's feasibility tolerance, far below any real overlap
    overlap = int((gap < 2 * r * (1 - 1e-9)).sum())
    wall = world.wall_distance(p.reshape(-1, 2))
    inside = int((wall < r * (1 - 1e-9)).sum())
    return overlap, inside, gap, wall


def with_disc_bodies(sc):
    """The scenario with holonomic robots: the world kinematics before the unicycle default."""
    return dataclasses.replace(sc, robots=tuple(dataclasses.replace(r, body="disc")
                                                for r in sc.robots))


@pytest.fixture(scope="module")
def crowded():
    return simulate(load_scenario("crowded"))  # unicycle bodies, the default


@pytest.fixture(scope="module")
def crowded_disc():
    return simulate(with_disc_bodies(load_scenario("crowded")))


def test_crowded_has_zero_collisions(crowded):
    overlap, inside, gap, wall = collisions(crowded)
    assert (overlap, inside) == (0, 0)
    # and it is crowded: eight robots, up to ten people, robots brushing past each other
    r = crowded.meta["navigation"]["radius"]
    assert crowded.n_robots == 8 and crowded.present.sum(axis=1).max() >= 8
    assert gap.min() < 2 * r + 0.05 and wall.min() < r + 0.05


def test_crowded_keeps_watching(crowded_disc):
    # pinned with the holonomic robots of earlier versions: disc bodies
    m = compute_metrics(crowded_disc)
    assert m.mean_evaluation > 0.5 and m.first_good_view_share == 1.0
    assert m.cameras_used_mean > 3


@pytest.mark.parametrize("name", ["office", "atrium"])
def test_office_and_atrium_run_without_collisions(name):
    sc = load_scenario(name)
    short = dataclasses.replace(sc, sim=SimConfig(duration=15.0, dt=sc.sim.dt,
                                                  plan_dt=sc.sim.plan_dt,
                                                  goal_motion=sc.sim.goal_motion))
    trace = simulate(short)
    overlap, inside, _, _ = collisions(trace)
    assert (overlap, inside) == (0, 0)
    assert trace.n_targets >= 1 and trace.present.any()
    observed = (trace.observer >= 0) & trace.present
    assert observed.any()
    assert trace.world.to_mapping() == sc.world.to_mapping()


def test_plots_draw_the_world(tmp_path, crowded):
    out = plot_trajectories(crowded)
    ax = out["ax"]
    assert out["world"] is ax
    # the free space and the pillar, filled; doorways drawn as lines
    patches = [p for p in ax.patches if isinstance(p, PathPatch)]
    assert len(patches) == 1 + len(crowded.world.obstacles)
    xmin, ymin, xmax, ymax = crowded.world.bounds
    lo, hi = ax.get_xlim(), ax.get_ylim()
    assert lo[0] <= xmin and lo[1] >= xmax and hi[0] <= ymin and hi[1] >= ymax
    path = animate(crowded, tmp_path / "crowded.gif", max_frames=3, dpi=30)
    assert path.stat().st_size > 0
