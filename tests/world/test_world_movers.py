"""Movers (discs that move without reacting): hand cases, the one-step guarantee, errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from frontview.errors import InputShapeError, ParameterTypeError, PlanningError
from frontview.world.avoidance import safe_velocities, step_is_safe


def test_mover_ahead_by_hand():
    # robot r = 0.5 at the origin, person R = 0.3 at (1, 0) walking at -0.5 m/s, dt = 0.1:
    # n = (1, 0); n . v <= n . u + (d - r - R) / dt = -0.5 + 0.2 / 0.1 = 1.5 m/s
    person = ([[1.0, 0.0]], [[-0.5, 0.0]], 0.3)
    v = safe_velocities([[0.0, 0.0]], [[2.0, 0.0]], 0.5, 2.0, dt=0.1, movers=person,
                        obstacle_time_horizon=1e-3)
    np.testing.assert_allclose(v, [[1.5, 0.0]], atol=1e-8)
    # sideways motion is free of the step-safety half-plane
    v = safe_velocities([[0.0, 0.0]], [[0.0, 1.0]], 0.5, 2.0, dt=0.1, movers=person,
                        obstacle_time_horizon=1e-3)
    np.testing.assert_allclose(v, [[0.0, 1.0]], atol=1e-8)


def test_mover_walking_away_lets_the_robot_follow():
    # the same person walking away at 0.5 m/s: n . v <= 0.5 + 2 = 2.5, the speed limit 2 binds
    person = ([[1.0, 0.0]], [[0.5, 0.0]], 0.3)
    v = safe_velocities([[0.0, 0.0]], [[3.0, 0.0]], 0.5, 2.0, dt=0.1, movers=person,
                        obstacle_time_horizon=1e-3)
    np.testing.assert_allclose(v, [[2.0, 0.0]], atol=1e-8)


def test_anticipation_slows_early():
    # 2 m of gap, person walking at the robot at 1 m/s: step safety alone allows 20 - 1 m/s,
    # the obstacle-horizon line (tau_obs = 1 s) n . v <= n . u + gap / tau_obs = -1 + 2 = 1
    person = ([[3.0, 0.0]], [[-1.0, 0.0]], 0.5)
    v = safe_velocities([[0.0, 0.0]], [[1.5, 0.0]], 0.5, 1.5, dt=0.1, movers=person)
    assert v[0, 0] == pytest.approx(1.0, abs=1e-6)


def test_robot_inside_a_mover_is_pushed_out():
    # robot centre 0.6 m from a still mover, r + R = 0.8: it must gain 0.2 m in the step
    person = ([[0.6, 0.0]], [[0.0, 0.0]], 0.3)
    v = safe_velocities([[0.0, 0.0]], [[0.0, 0.0]], 0.5, 3.0, dt=0.1, movers=person)
    assert v[0, 0] <= -2.0 + 1e-8  # n . v <= (0.6 - 0.8) / 0.1
    assert np.hypot(*(0.1 * v[0] - [0.6, 0.0])) >= 0.8 - 1e-9


def test_mover_radius_per_mover_and_zero():
    q = [[1.0, 0.0], [0.0, 1.0]]
    u = [[0.0, 0.0], [0.0, 0.0]]
    v = safe_velocities([[0.0, 0.0]], [[5.0, 5.0]], 0.5, 10.0, dt=0.1,
                        movers=(q, u, [0.3, 0.0]), obstacle_time_horizon=1e-3)
    # x: (1 - 0.8) / 0.1 = 2; y: (1 - 0.5) / 0.1 = 5
    np.testing.assert_allclose(v, [[2.0, 5.0]], atol=1e-8)
    same = safe_velocities([[0.0, 0.0]], [[5.0, 5.0]], 0.5, 10.0, dt=0.1,
                           movers=(np.zeros((0, 2)), np.zeros((0, 2)), 0.3))
    np.testing.assert_allclose(same, [[5.0, 5.0]])


def test_step_is_safe_with_a_mover_by_hand():
    # n . (d - u dt) <= d_k - r - R: 1 - 0.8 = 0.2; u = (-1, 0), dt = 0.1 -> n . d <= 0.1
    person = ([[1.0, 0.0]], [[-1.0, 0.0]], 0.3)
    ok = step_is_safe([[0.0, 0.0]], [[[0.09, 0.0]]], 0.5, 1.5, dt=0.1, movers=person)
    bad = step_is_safe([[0.0, 0.0]], [[[0.11, 0.0]]], 0.5, 1.5, dt=0.1, movers=person)
    assert ok.tolist() == [True] and bad.tolist() == [False]
    # out of reach (r + R + (vmax + |u|) dt = 0.99 < 1.01): not checked
    far = ([[1.01, 0.0]], [[-1.0, 0.0]], 0.3)
    assert step_is_safe([[0.0, 0.0]], [[[0.5, 0.0]]], 0.5, 0.9, dt=0.1, movers=far).all()


def _hard_rows(p, r, vmax, q, u, rk, dt):
    """The step-safety half-planes of the brief, written independently: (M, C, 2), (M, C)."""
    a_rows, b_rows = [], []
    for i in range(len(p)):
        a_i, b_i = [], []
        for j in range(len(p)):
            d = np.hypot(*(p[j] - p[i]))
            if j != i and d < 2 * r + 2 * vmax * dt:
                a_i.append((p[j] - p[i]) / d)
                b_i.append((d - 2 * r) / (2 * dt))
        for k in range(len(q)):
            d = np.hypot(*(q[k] - p[i]))
            if d < r + rk[k] + (vmax + np.hypot(*u[k])) * dt:
                n = (q[k] - p[i]) / d
                a_i.append(n)
                b_i.append(n @ u[k] + (d - r - rk[k]) / dt)
        a_rows.append(np.array(a_i).reshape(-1, 2))
        b_rows.append(np.array(b_i))
    return a_rows, b_rows


def _feasible(a, b, vmax):
    """Whether a . v <= b has a point in the 32-gon inscribed in the speed disc."""
    ang = np.arange(32) * 2 * np.pi / 32
    poly_a = np.column_stack([np.cos(ang), np.sin(ang)])
    poly_b = np.full(32, vmax * np.cos(np.pi / 32))
    res = linprog(np.zeros(2), A_ub=np.vstack([a, poly_a]), b_ub=np.concatenate([b, poly_b]),
                  bounds=[(None, None)] * 2, method="highs")
    return res.status == 0


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 100_000), st.sampled_from([0.05, 0.1, 0.3]))
def test_one_step_keeps_clear_of_movers(seed, dt):
    rng = np.random.default_rng(seed)
    r, vmax = 0.25, 1.0
    n_rob, n_mov = int(rng.integers(1, 7)), int(rng.integers(1, 7))
    pts = []  # greedy: robots and movers start clear of each other
    rk = rng.uniform(0.0, 0.4, n_mov)
    radii = np.concatenate([np.full(n_rob, r), rk])
    while len(pts) < n_rob + n_mov:
        c = rng.uniform(0, 4, 2)
        i = len(pts)
        if all(np.hypot(*(c - x)) >= radii[i] + radii[j] + 1e-6 for j, x in enumerate(pts)):
            pts.append(c)
    pts = np.array(pts)
    p, q = pts[:n_rob], pts[n_rob:]
    ang = rng.uniform(0, 2 * np.pi, n_mov)
    u = rng.uniform(0, 0.9 * vmax, n_mov)[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    vp = rng.normal(0.0, vmax, p.shape)
    v = safe_velocities(p, vp, r, vmax, dt=dt, velocities=rng.normal(0, 0.5, p.shape),
                        movers=(q, u, rk))
    assert (np.hypot(*v.T) <= vmax * (1 + 1e-9)).all()
    a_rows, b_rows = _hard_rows(p, r, vmax, q, u, rk, dt)
    for i in range(n_rob):
        if not _feasible(a_rows[i], b_rows[i], vmax):
            continue
        # the closest approach over the step of the straight relative motion, exactly
        rel0 = q - p[i]
        rv = u - v[i]
        t = np.clip(-(rel0 * rv).sum(1) / np.maximum((rv * rv).sum(1), 1e-300), 0.0, dt)
        gap = np.hypot(*(rel0 + t[:, None] * rv).T)
        assert (gap >= r + rk - 1e-9).all()
        d = np.hypot(*(p + dt * v - (p[i] + dt * v[i])).T)
        d[i] = np.inf
        assert (d >= 2 * r - 1e-9).all()


def test_mover_validation():
    p, vp = [[0.0, 0.0]], [[1.0, 0.0]]
    with pytest.raises(ParameterTypeError, match=r"movers must be None or a tuple"):
        safe_velocities(p, vp, 0.3, 1.0, dt=0.1, movers=[[1.0, 0.0]])
    with pytest.raises(ParameterTypeError, match=r"movers must be None or a tuple"):
        step_is_safe(p, [[[0.0, 0.0]]], 0.3, 1.0, dt=0.1, movers=([[1.0, 0.0]], [[0.0, 0.0]]))
    with pytest.raises(InputShapeError, match=r"movers positions must have shape \(N, 2\)"):
        safe_velocities(p, vp, 0.3, 1.0, dt=0.1, movers=([1.0, 0.0], [[0.0, 0.0]], 0.3))
    with pytest.raises(InputShapeError, match=r"movers velocities must have shape \(1, 2\)"):
        safe_velocities(p, vp, 0.3, 1.0, dt=0.1, movers=([[1.0, 0.0]], np.zeros((2, 2)), 0.3))
    with pytest.raises(InputShapeError, match=r"movers radius must be a number or have shape"):
        safe_velocities(p, vp, 0.3, 1.0, dt=0.1, movers=([[1.0, 0.0]], [[0.0, 0.0]], [0.3, 1]))
    with pytest.raises(PlanningError, match=r"movers radius must be finite and >= 0"):
        safe_velocities(p, vp, 0.3, 1.0, dt=0.1, movers=([[1.0, 0.0]], [[0.0, 0.0]], -0.1))
    with pytest.raises(PlanningError, match=r"movers radius must be finite and >= 0"):
        step_is_safe(p, [[[0.0, 0.0]]], 0.3, 1.0, dt=0.1,
                     movers=([[1.0, 0.0]], [[0.0, 0.0]], np.nan))
    with pytest.raises(Exception, match=r"movers positions"):
        safe_velocities(p, vp, 0.3, 1.0, dt=0.1, movers=([[np.inf, 0.0]], [[0.0, 0.0]], 0.3))


def test_navigator_keeps_clear_of_a_person_crossing_its_path():
    from frontview.world.navigation import NavigationParams, Navigator
    from frontview.world.region import Region

    hall = Region(boundary=[[0, 0], [12, 0], [12, 8], [0, 8]])
    nav = Navigator(hall, NavigationParams(radius=0.3, max_speed=1.0, dt=0.1))
    p = np.array([[1.0, 4.0]])
    nav.set_goals(p, [[11.0, 4.0]])
    q, u, rad = np.array([[6.0, 0.8]]), np.array([[0.0, 0.6]]), 0.4
    min_gap = np.inf
    for _ in range(200):
        v = nav.step(p, movers=(q, u, rad))
        p, q = p + 0.1 * v, q + 0.1 * u
        min_gap = min(min_gap, float(np.hypot(*(p[0] - q[0]))))
        if q[0, 1] > 7.0:
            u = np.zeros_like(u)  # the person stops by the far wall
    assert min_gap >= 0.7 - 1e-9
    assert nav.arrived(p).all()


def test_world_driver_gives_way_to_a_mover_it_cannot_outrun():
    from frontview.config import IdlePolicy
    from frontview.dynamics.unicycle import UnicycleLimits
    from frontview.evaluation import ViewSpec
    from frontview.sim.team import Team
    from frontview.sim.world_mode import WorldDriver, default_navigation
    from frontview.world.region import Region

    hall = Region(boundary=[[0, 0], [12, 0], [12, 8], [0, 8]])
    limits = UnicycleLimits()
    team = Team(["unicycle"], limits)
    poses = np.array([[2.0, 4.0, 0.0]])
    driver = WorldDriver(hall, default_navigation(limits, 0.1), limits, 0.1, ViewSpec(2.0, 0.4),
                         IdlePolicy(), poses)
    state = team.initial_state(poses)
    state[:, 3] = float(np.max(limits.max_speed))  # already driving ahead at full speed
    goals = np.array([[10.0, 4.0]])
    alive = np.ones(1, dtype=bool)
    r = driver.params.radius
    # a person just ahead walking at the robot: the ramped-down arc would still enter it
    gap = r + 0.3 + 0.01
    person = (np.array([[2.0 + gap, 4.0]]), np.array([[-0.3, 0.0]]), 0.3)
    free, _, _ = driver.step(state, goals, alive, 0.1, team)
    assert driver.emergency_stops == 0
    given, moved, _ = driver.step(state, goals, alive, 0.1, team, movers=person)
    assert free[0, 0] > 2.0
    # the person alone closes 0.03 m of the 0.01 m of slack in the step, so no command
    # keeps to the person's half-plane (cornered); the robot slows and turns away
    # (give_way) rather than stopping dead to be walked into
    assert driver.cornered == 1
    assert 2.0 < given[0, 0] < free[0, 0] and given[0, 2] != 0.0 and moved[0] < 0.025


def test_a_unicycle_outrunning_a_person_from_behind_does_not_stop():
    # stepping ahead leaves it farther from the person than standing still would, so
    # failing the mover check is no reason to stop (the walls and robots still are)
    from frontview.config import IdlePolicy
    from frontview.dynamics.unicycle import UnicycleLimits
    from frontview.evaluation import ViewSpec
    from frontview.sim.team import Team
    from frontview.sim.world_mode import WorldDriver, default_navigation
    from frontview.world.region import Region

    hall = Region(boundary=[[0, 0], [12, 0], [12, 8], [0, 8]])
    limits = UnicycleLimits()
    team = Team(["unicycle"], limits)
    poses = np.array([[4.0, 4.0, 0.0]])
    driver = WorldDriver(hall, default_navigation(limits, 0.1), limits, 0.1, ViewSpec(2.0, 0.4),
                         IdlePolicy(), poses)
    state = team.initial_state(poses)
    state[:, 3] = float(np.max(limits.max_speed))
    r = driver.params.radius
    gap = r + 0.3 + 0.01
    person = (np.array([[4.0 - gap, 4.0]]), np.array([[1.0, 0.0]]), 0.3)  # faster, behind
    out, moved, _ = driver.step(state, np.array([[10.0, 4.0]]), np.ones(1, dtype=bool), 0.1,
                                team, movers=person)
    assert driver.emergency_stops == 0 and driver.mover_stops == 0
    assert driver.cornered == 1  # standing still fails the person's constraint as well
    assert moved[0] > 0.0 and out[0, 0] > 4.0
    meta = driver.meta()
    assert meta["mover_stops"] == 0 and meta["cornered"] == 1
