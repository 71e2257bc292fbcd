"""The compiled navigation kernels give the numpy functions' answers; numpy is used without them."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from _world_layouts import random_region
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.world import _kernels
from frontview.world._geometry import EdgeIndex, segments_cross
from frontview.world.avoidance import safe_velocities, step_is_safe
from frontview.world.navigation import NavigationParams, Navigator

numba = pytest.importorskip("numba")


def _both(fn):
    """fn() with the kernels and with numpy."""
    assert _kernels.load() is not None
    fast = fn()
    before = _kernels.use_kernels(False)
    try:
        assert _kernels.load() is None
        slow = fn()
    finally:
        _kernels.use_kernels(before)
    return fast, slow


def _scene(seed, n=40, overlap=False):
    region = random_region(seed, n_obstacles=8)
    rng = np.random.default_rng(seed)
    # heterogeneous radii and speed limits; some robots overlapping when asked
    r = rng.uniform(0.05, 0.3, n)
    p = region.sample_free(n, seed=seed, clearance=0.31)
    if overlap:
        p[1::4] = p[0::4][: len(p[1::4])] + rng.normal(0, 0.1, (len(p[1::4]), 2))
    vmax = rng.uniform(0.3, 2.0, n)
    vp = rng.normal(0, 1.0, p.shape)
    vc = rng.normal(0, 1.0, p.shape)
    q = region.sample_free(6, seed=seed + 1)
    u = rng.normal(0, 0.6, q.shape)
    return region, p, vp, vc, r, vmax, (q, u, rng.uniform(0, 0.4, 6))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 100_000), st.sampled_from([0.05, 0.2, 0.5]), st.booleans(),
       st.booleans())
def test_velocities_agree_with_numpy(seed, dt, overlap, with_movers):
    region, p, vp, vc, r, vmax, movers = _scene(seed, overlap=overlap)
    fast, slow = _both(lambda: safe_velocities(
        p, vp, r, vmax, region, dt=dt, velocities=vc, movers=movers if with_movers else None,
        max_neighbors=int(seed % 9), max_edges=int(seed % 7)))
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-9)


def test_velocities_agree_in_a_packed_crowd():
    # the dense-crowd case: many binding half-planes, infeasible ORCA programs
    g = np.linspace(0.5, 3.5, 6)
    p = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    rng = np.random.default_rng(3)
    from frontview.world.region import Region
    box = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]])
    v = np.zeros_like(p)
    for _ in range(30):
        vp = rng.permutation(p) - p
        fast, slow = _both(lambda p=p, vp=vp, v=v: safe_velocities(
            p, vp, 0.29, 1.0, box, dt=0.1, velocities=v))
        np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-9)
        v = fast
        p = p + 0.1 * v


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 100_000), st.booleans())
def test_step_checks_agree_with_numpy(seed, with_movers):
    region, p, _, _, r, vmax, movers = _scene(seed, overlap=seed % 2 == 0)
    rng = np.random.default_rng(seed)
    w = p[:, None, :] + rng.normal(0, 0.15, (len(p), 3, 2))
    fast, slow = _both(lambda: step_is_safe(p, w, r, vmax, region, dt=0.2,
                                            movers=movers if with_movers else None))
    np.testing.assert_array_equal(fast, slow)
    assert 0 < fast.sum() < len(p)  # both outcomes occur, so the test can tell them apart


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 100_000))
def test_edge_index_agrees_with_segments_cross(seed):
    region = random_region(seed)
    rng = np.random.default_rng(seed)
    edges = region.edges
    # random segments, and segments between vertices (exact touches at their ends)
    verts = edges[:, 0]
    p = np.concatenate([rng.uniform(-1, 13, (300, 2)), verts[rng.integers(0, len(verts), 200)]])
    q = np.concatenate([rng.uniform(-1, 13, (300, 2)), verts[rng.integers(0, len(verts), 200)]])
    index = EdgeIndex(edges)
    fast, slow = _both(lambda: index.crosses(p, q))
    np.testing.assert_array_equal(fast, slow)
    np.testing.assert_array_equal(slow, segments_cross(p, q, edges))
    assert 0 < fast.sum() < len(p)


def test_navigator_runs_alike_on_both_paths():
    region = random_region(7, n_obstacles=6)
    start = region.sample_free(12, seed=1, clearance=0.5)
    goals = region.sample_free(12, seed=2, clearance=0.5)

    def run():
        nav = Navigator(region, NavigationParams(radius=0.15, max_speed=1.0, dt=0.1))
        p = start.copy()
        nav.set_goals(p, goals)
        for _ in range(60):
            p = p + 0.1 * nav.step(p)
        return p

    fast, slow = _both(run)
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-6)


def test_the_environment_switch_selects_numpy(monkeypatch):
    monkeypatch.setenv("FRONTVIEW_NUMBA", "0")
    assert _kernels.load() is None
    monkeypatch.setenv("FRONTVIEW_NUMBA", "1")
    assert _kernels.load() is not None


def test_the_cli_does_not_import_numba():
    out = subprocess.run([sys.executable, "-X", "importtime", "-m", "frontview", "--help"],
                         capture_output=True, text=True, check=True)
    mods = [line.rsplit("|", 1)[-1].strip() for line in out.stderr.splitlines()
            if line.startswith("import time:")]
    assert "frontview.cli" in mods or "frontview.__main__" in mods
    assert not any(m.split(".")[0] in ("numba", "llvmlite") for m in mods)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 100_000))
def test_surely_inside_only_claims_what_shapely_confirms(seed):
    import shapely

    from frontview.world.roadmap import Roadmap

    region = random_region(seed)
    roadmap = Roadmap(region, 0.1)
    rng = np.random.default_rng(seed)
    pts = region.nearest_free(rng.uniform(-1, 13, (400, 2)), clearance=0.1)
    nodes = roadmap.nodes[rng.integers(0, max(len(roadmap.nodes), 1), 200)] if len(
        roadmap.nodes) else pts[:200]
    p = np.concatenate([pts[:200], nodes])
    q = np.concatenate([pts[200:], pts[:200]])
    index = roadmap._sight
    clear = ~index.crosses(p, q)
    sure = index.surely_inside(p[clear], q[clear])
    covered = shapely.covers(roadmap.space, shapely.linestrings(np.stack([p, q], axis=1)))
    assert covered[clear][sure].all()
    assert sure.sum() > 0.5 * covered.sum()  # most visible pairs skip shapely
    # and the roadmap's answers are shapely's
    np.testing.assert_array_equal(roadmap._visible(p, q), covered)
