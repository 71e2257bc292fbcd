"""A cornered robot (no velocity keeps every hard half-plane) breaks the worst one least."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.world import _kernels
from frontview.world.avoidance import _least_violation, safe_velocities


def _worst(v, a, b):
    return (v @ a.T - b).max()


def test_two_opposite_walls_too_close_leave_the_robot_in_the_middle():
    # v_x <= -1 and v_x >= 1 cannot both hold: v_x = 0 breaks each by 1, the least possible
    a = np.array([[[1.0, 0.0], [-1.0, 0.0]]])
    b = np.array([[-1.0, -1.0]])
    v = _least_violation(a, b, np.ones((1, 2), dtype=bool), np.array([2.0]))
    assert v[0, 0] == 0.0 and _worst(v[0], a[0], b[0]) == 1.0


def test_a_half_plane_out_of_reach_gets_full_speed_against_it():
    # v_x <= -3 with |v| <= 1: the best is (-1, 0), short by 2
    a = np.array([[[1.0, 0.0]]])
    b = np.array([[-3.0]])
    v = _least_violation(a, b, np.ones((1, 1), dtype=bool), np.array([1.0]))
    np.testing.assert_allclose(v, [[-1.0, 0.0]])


def test_three_equal_pushes_balance_inside_the_disc():
    # three half-planes 120 degrees apart, each asking to move 1 m/s away from its wall:
    # by symmetry the least worst violation is at rest, each broken by 1
    ang = np.deg2rad([90.0, 210.0, 330.0])
    a = np.stack([np.cos(ang), np.sin(ang)], axis=-1)[None]
    b = np.full((1, 3), -1.0)
    v = _least_violation(a, b, np.ones((1, 3), dtype=bool), np.array([0.5]))
    np.testing.assert_allclose(v, [[0.0, 0.0]], atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 6))
def test_no_point_of_the_speed_disc_breaks_the_worst_half_plane_less(seed, c):
    rng = np.random.default_rng(seed)
    ang = rng.uniform(-np.pi, np.pi, c)
    a = np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    b = rng.uniform(-2.0, 0.5, c)
    vmax = rng.uniform(0.2, 1.5)
    v = _least_violation(a[None], b[None], np.ones((1, c), dtype=bool), np.array([vmax]))[0]
    assert np.hypot(*v) <= vmax * (1 + 1e-9)
    r = vmax * np.sqrt(rng.uniform(0, 1, 20000))
    t = rng.uniform(-np.pi, np.pi, 20000)
    grid = np.stack([r * np.cos(t), r * np.sin(t)], axis=-1)
    best_grid = (grid @ a.T - b).max(axis=1).min()
    assert _worst(v, a, b) <= best_grid + 1e-9


def test_cornered_robots_get_the_same_velocity_from_the_kernel_and_numpy():
    # four robots packed around one in a narrow corridor, a person walking into the middle
    p = np.array([[0.0, 0.0], [0.41, 0.0], [-0.41, 0.0], [0.0, 0.41], [0.0, -0.41]])
    vp = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    movers = (np.array([[0.6, 0.6]]), np.array([[-1.0, -1.0]]), 0.5)
    out = []
    for use in (False, True):
        before = _kernels.use_kernels(use)
        try:
            out.append(safe_velocities(p, vp, 0.2, 0.5, dt=0.1, movers=movers))
        finally:
            _kernels.use_kernels(before)
    np.testing.assert_allclose(out[0], out[1], atol=1e-9)
    assert np.all(np.hypot(*out[1].T) <= 0.5 * (1 + 1e-9))
