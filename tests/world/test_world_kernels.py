"""The compiled navigation kernels give the numpy functions' answers; numpy is used without them."""

from __future__ import annotations

import os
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


def _step_checks(seed, with_movers):
    region, p, _, _, r, vmax, movers = _scene(seed, overlap=seed % 2 == 0)
    rng = np.random.default_rng(seed)
    w = p[:, None, :] + rng.normal(0, 0.15, (len(p), 3, 2))
    fast, slow = _both(lambda: step_is_safe(p, w, r, vmax, region, dt=0.2,
                                            movers=movers if with_movers else None))
    np.testing.assert_array_equal(fast, slow)
    return fast


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 100_000), st.booleans())
def test_step_checks_agree_with_numpy(seed, with_movers):
    _step_checks(seed, with_movers)


@pytest.mark.parametrize("with_movers", [False, True])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_step_check_scenes_have_safe_and_unsafe_steps(seed, with_movers):
    # so that the agreement above can tell the two outcomes apart (some scenes are all unsafe)
    fast = _step_checks(seed, with_movers)
    assert 0 < fast.sum() < len(fast)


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


@pytest.mark.parametrize(("value", "numpy"), [("0", True), ("1", False)])
def test_the_environment_switch_selects_numpy(value, numpy):
    code = ("from frontview.world import _kernels; import sys; "
            "sys.exit(0 if (_kernels.load() is None) == (sys.argv[1] == 'numpy') else 1)")
    env = {**os.environ, "FRONTVIEW_NUMBA": value}
    out = subprocess.run([sys.executable, "-c", code, "numpy" if numpy else "numba"], env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr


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


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 100_000))
def test_raster_and_plain_view_only_claim_what_shapely_confirms(seed):
    import shapely

    from frontview.world.roadmap import Roadmap

    region = random_region(seed)
    roadmap = Roadmap(region, 0.2)
    rng = np.random.default_rng(seed)
    # points anywhere, and points right on the shrunk space's corners
    corners = roadmap._edges[:, 0]
    p = np.concatenate([rng.uniform(-1, 13, (400, 2)), corners])
    q = np.concatenate([p[:400] + rng.normal(0, 1.5, (400, 2)), corners[::-1]])
    sure = roadmap._sight.surely_inside_points(p)
    inside = shapely.intersects_xy(roadmap.space, p[:, 0], p[:, 1])
    assert not (sure & ~inside).any()
    assert sure[:400].sum() > 0.7 * inside[:400].sum()  # it claims most of them
    assert not sure[400:].any()  # never a point on the boundary
    plain = roadmap._sight.plain_view(p, q)
    both = inside & shapely.intersects_xy(roadmap.space, q[:, 0], q[:, 1])
    exact = np.zeros(len(p), dtype=bool)
    exact[both] = roadmap._visible(p[both], q[both])
    assert not (plain & ~exact).any()
    # well inside the shrunk space, short segments between such points: all claimed
    deep = region.sample_free(50, seed=seed, clearance=0.2 + 2 * region.diameter / 256)
    near = deep + rng.uniform(-0.01, 0.01, deep.shape)
    ok = shapely.intersects_xy(region.eroded(0.2 + region.diameter / 256), near[:, 0], near[:, 1])
    assert roadmap._sight.surely_inside_points(deep).all()
    assert roadmap._sight.plain_view(deep[ok], near[ok]).all()
    before = _kernels.use_kernels(False)
    try:
        assert not roadmap._sight.surely_inside_points(p).any()
        assert not roadmap._sight.plain_view(p, q).any()
    finally:
        _kernels.use_kernels(before)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 100_000))
def test_routes_with_the_plain_view_shortcut_equal_the_exact_routes(seed):
    from frontview.world.roadmap import Roadmap

    region = random_region(seed)
    roadmap = Roadmap(region, 0.2)
    rng = np.random.default_rng(seed)
    s = region.sample_free(60, seed=seed, clearance=0.1)  # some nearer the walls than 0.2
    g = np.concatenate([s[:30] + rng.normal(0, 0.3, (30, 2)),
                        region.sample_free(30, seed=seed + 1)])
    fast, slow = _both(lambda: roadmap._routes(s, g))
    exact = roadmap._exact_routes(s, g)
    for a, b, c in zip(fast, slow, exact, strict=True):
        assert (a is None) == (b is None) == (c is None)
        if a is not None:
            np.testing.assert_array_equal(a, c)
            np.testing.assert_array_equal(b, c)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 100_000), st.integers(1, 6), st.integers(1, 12))
def test_best_pairs_is_numpys_argmin_of_the_sums(seed, n, v):
    fast = _kernels.load()
    rng = np.random.default_rng(seed)
    # coarse values (ties) and unreachable entries (inf)
    leave = np.where(rng.random((n, v)) < 0.3, np.inf, rng.integers(0, 4, (n, v)) * 0.5)
    reach = np.where(rng.random((n, v)) < 0.3, np.inf, rng.integers(0, 4, (n, v)) * 0.5)
    between = np.where(rng.random((v, v)) < 0.2, np.inf, rng.integers(0, 4, (v, v)) * 0.25)
    want = (leave[:, :, None] + between[None] + reach[:, None, :]).reshape(n, -1).argmin(axis=1)
    np.testing.assert_array_equal(fast.best_pairs(leave, between, reach), want)


def test_the_path_buffer_keeps_every_robots_latest_route():
    # replans of a few robots at a time fill the shared buffer and compact it; every robot's
    # path stays the route planned at its last goal change, and the others' are untouched
    region = random_region(3, n_obstacles=6)
    nav = Navigator(region, NavigationParams(radius=0.15, max_speed=1.0, dt=0.1,
                                             repair_distance=0.0))
    p = region.sample_free(10, seed=1, clearance=0.5)
    goals = region.sample_free(10, seed=2, clearance=0.5)
    nav.set_goals(p, goals)
    want = [w.waypoints if w.found else p[i][None]
            for i, w in enumerate(nav.roadmap.shortest_paths(p, goals))]
    rng = np.random.default_rng(0)
    sizes = set()
    for k in range(60):
        moved = rng.random(10) < 0.4
        goals = np.where(moved[:, None], region.sample_free(10, seed=k + 3, clearance=0.5), goals)
        nav.set_goals(p, goals)
        for i, w in enumerate(nav.roadmap.shortest_paths(p, goals)):
            if moved[i]:
                want[i] = w.waypoints if w.found else p[i][None]
        got = nav.paths
        for i in range(10):
            np.testing.assert_array_equal(got[i], want[i])
        sizes.add(len(nav._flat))
        p = p + rng.normal(0, 1e-3, p.shape)
    assert len(sizes) > 1  # the buffer was compacted or grown at least once
