"""Collision avoidance: hand cases, the one-step guarantee, and the velocity program's optimum."""

from __future__ import annotations

import numpy as np
import pytest
from _world_layouts import random_region
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from frontview.errors import InputShapeError, PlanningError
from frontview.world.avoidance import _closest_feasible, safe_velocities
from frontview.world.region import Region

ROOM = Region(boundary=[[0, 0], [10, 0], [10, 10], [0, 10]])


def test_alone_in_the_open_keeps_the_preferred_velocity_clipped():
    v = safe_velocities([[5.0, 5.0]], [[3.0, 4.0]], 0.3, 1.0, ROOM, dt=0.1)
    np.testing.assert_allclose(v, [[0.6, 0.8]])  # (3, 4) scaled to speed 1
    np.testing.assert_allclose(safe_velocities([[5.0, 5.0]], [[0.1, 0.2]], 0.3, 1.0, dt=0.1),
                               [[0.1, 0.2]])


def test_approach_to_a_wall_by_hand():
    # 0.05 m of room between the disc (r = 0.5) and the west wall: ORCA's wall half-plane allows
    # at most (d - r) / tau_obs = 0.05 / 1 = 0.05 m/s towards it; sliding along it is free
    v = safe_velocities([[0.55, 5.0]], [[-1.0, 0.5]], 0.5, 2.0, ROOM, dt=0.1)
    np.testing.assert_allclose(v, [[-0.05, 0.5]], atol=1e-9)


def test_head_on_pair_swerves_symmetrically():
    v = safe_velocities([[0.0, 0.0], [3.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], 0.5, 1.0, dt=0.1)
    np.testing.assert_allclose(v[0], -v[1], atol=1e-12)
    assert v[0, 1] < 0 < v[1, 1]  # each to its own right
    assert (np.hypot(*v.T) <= 1.0 + 1e-12).all()


def test_static_neighbour_is_not_entered_by_hand():
    # robot 1 holds still (preferred 0) 1.05 m ahead; r = 0.5 each, dt = 0.1. Step safety lets
    # robot 0 close at most half the 0.05 m gap per step: 0.025 / 0.1 = 0.25 m/s along x
    v = safe_velocities([[0.0, 0.0], [1.05, 0.0]], [[1.0, 0.0], [0.0, 0.0]], 0.5, 1.0, dt=0.1,
                        time_horizon=1e-3)
    assert v[0, 0] <= 0.25 + 1e-9
    p = np.array([[0.0, 0.0], [1.05, 0.0]]) + 0.1 * v
    assert np.hypot(*(p[0] - p[1])) >= 1.0 - 1e-9


def _random_team(seed: int):
    region = random_region(seed, n_obstacles=8)
    rng = np.random.default_rng(seed)
    r = rng.uniform(0.1, 0.3)
    cand = region.sample_free(200, seed=seed, clearance=r + 1e-6)
    keep = []  # greedy thinning: discs never start overlapping
    for i, q in enumerate(cand):
        if all(np.hypot(*(q - cand[j])) >= 2 * r + 1e-6 for j in keep):
            keep.append(i)
        if len(keep) == 25:
            break
    p = cand[keep]
    vmax = rng.uniform(0.5, 2.0)
    vp = rng.normal(0.0, vmax, p.shape)
    return region, p, vp, r, vmax


@settings(max_examples=40)
@given(st.integers(0, 100_000), st.sampled_from([0.05, 0.2, 0.5]))
def test_one_step_never_collides_or_touches_a_wall(seed, dt):
    region, p, vp, r, vmax = _random_team(seed)
    v = safe_velocities(p, vp, r, vmax, region, dt=dt, velocities=np.zeros_like(p))
    assert (np.hypot(*v.T) <= vmax * (1 + 1e-9)).all()
    # check the whole step, not only its end: sample the straight motion
    for t in np.linspace(0.0, dt, 6)[1:]:
        q = p + t * v
        d = np.hypot(*(q[:, None] - q[None]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        assert d.min() >= 2 * r - 1e-9
        assert region.wall_distance(q).min() >= r - 1e-9


@pytest.mark.parametrize("seed", range(12))
def test_velocity_program_matches_a_general_solver(seed):
    # min |v - v_pref|^2 s.t. a.v <= b, |v| <= vmax; compared with SLSQP from many starts
    rng = np.random.default_rng(seed)
    c = int(rng.integers(1, 7))
    ang = rng.uniform(0, 2 * np.pi, c)
    a = np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    b = rng.uniform(-0.3, 1.0, c)
    vmax = 1.0
    vp = rng.normal(0, 1.5, 2)
    on = np.ones((1, c), dtype=bool)
    v, found = _closest_feasible(vp[None], a[None], b[None], on, np.array([vmax]))
    cons = [{"type": "ineq", "fun": lambda x, i=i: b[i] - a[i] @ x} for i in range(c)]
    cons.append({"type": "ineq", "fun": lambda x: vmax**2 - x @ x})
    best = None
    for x0 in rng.uniform(-1, 1, (20, 2)):
        res = minimize(lambda x: np.sum((x - vp) ** 2), x0, constraints=cons, method="SLSQP",
                       options={"ftol": 1e-12, "maxiter": 500})
        feasible = (a @ res.x <= b + 1e-7).all() and res.x @ res.x <= vmax**2 + 1e-7
        if feasible and (best is None or res.fun < best):
            best = res.fun
    if best is None:
        assert not found[0]
    else:
        assert found[0]
        assert np.sum((v[0] - vp) ** 2) == pytest.approx(best, abs=1e-6)


def test_dense_crowd_stays_safe_for_many_steps():
    # 36 robots packed 0.6 m apart (r = 0.25) in a 4 m box, all pushing to random places
    box = Region(boundary=[[0, 0], [4, 0], [4, 4], [0, 4]])
    g = np.linspace(0.5, 3.5, 6)
    p = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    rng = np.random.default_rng(0)
    goals = rng.permutation(p)
    v = np.zeros_like(p)
    for _ in range(100):
        vp = goals - p
        v = safe_velocities(p, vp, 0.25, 1.0, box, dt=0.1, velocities=v)
        p = p + 0.1 * v
        d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        assert d.min() >= 0.5 - 1e-9
        assert box.wall_distance(p).min() >= 0.25 - 1e-9


def test_avoidance_validation():
    p = [[0.0, 0.0], [2.0, 0.0]]
    with pytest.raises(InputShapeError, match=r"preferred_velocities must have shape \(2, 2\)"):
        safe_velocities(p, [[1.0, 0.0]], 0.3, 1.0, dt=0.1)
    with pytest.raises(InputShapeError, match=r"radius must be a number or have shape \(2,\)"):
        safe_velocities(p, p, [0.3, 0.3, 0.3], 1.0, dt=0.1)
    with pytest.raises(PlanningError, match=r"max_speed must be finite and > 0"):
        safe_velocities(p, p, 0.3, -1.0, dt=0.1)
    with pytest.raises(PlanningError, match=r"dt must be finite and > 0, got 0"):
        safe_velocities(p, p, 0.3, 1.0, dt=0)
    with pytest.raises(TypeError, match=r"time_horizon must be a number"):
        safe_velocities(p, p, 0.3, 1.0, dt=0.1, time_horizon="2")
    with pytest.raises(PlanningError, match=r"max_neighbors must be an integer >= 0"):
        safe_velocities(p, p, 0.3, 1.0, dt=0.1, max_neighbors=-1)
    with pytest.raises(InputShapeError, match=r"velocities must have shape \(2, 2\)"):
        safe_velocities(p, p, 0.3, 1.0, dt=0.1, velocities=[[0.0, 0.0]])
    assert safe_velocities(np.zeros((0, 2)), np.zeros((0, 2)), 0.3, 1.0, dt=0.1).shape == (0, 2)
