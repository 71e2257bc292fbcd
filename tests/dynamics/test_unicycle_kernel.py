"""The compiled unicycle step is the numpy step, bit for bit (signs of zero included)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview.dynamics import UnicycleLimits, unicycle_step
from frontview.dynamics.unicycle import COMPILED_MIN, SUBSET_MIN
from frontview.world import _kernels

pytest.importorskip("numba")


def _both(state, command, limits, dt, halt):
    fast = unicycle_step(state, command, limits, dt, halt=halt)
    before = _kernels.use_kernels(False)
    try:
        slow = unicycle_step(state, command, limits, dt, halt=halt)
    finally:
        _kernels.use_kernels(before)
    return fast, slow


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 100_000), st.sampled_from([COMPILED_MIN, 127, 128, 200, SUBSET_MIN, 400]),
       st.booleans(), st.sampled_from(["none", "some", "all"]))
def test_the_kernel_is_the_numpy_step_bit_for_bit(seed, m, per_robot, halt_kind):
    rng = np.random.default_rng(seed)
    # rows at rest with a zero command (the large-team subset path), moving and turning rows
    state = np.column_stack([rng.uniform(-5, 5, (m, 2)), rng.uniform(-4, 4, m),
                             rng.normal(0, 0.2, m) * (rng.random(m) < 0.4),
                             rng.normal(0, 2.0, m) * (rng.random(m) < 0.4)])
    command = rng.normal(0, 0.5, (m, 2)) * (rng.random((m, 1)) < 0.5)
    if per_robot:
        limits = UnicycleLimits.stack([
            UnicycleLimits(max_speed=float(rng.uniform(0.1, 0.4)),
                           max_accel=np.inf if rng.random() < 0.3 else 0.5) for _ in range(m)])
    else:
        limits = UnicycleLimits()
    halt = {"none": None, "some": rng.random(m) < 0.2, "all": np.ones(m, dtype=bool)}[halt_kind]
    fast, slow = _both(state, command, limits, 0.05, halt)
    for a, b in zip(fast, slow, strict=True):
        assert a.shape == b.shape
        assert np.array_equal(a, b)
        assert np.array_equal(np.signbit(a), np.signbit(b))


def test_the_kernel_leaves_robots_at_rest_exactly_as_they_are():
    # a large team mostly at rest: the numpy code moves only the others; so does the kernel
    m = 2 * SUBSET_MIN
    state = np.zeros((m, 5))
    state[:, 2] = np.linspace(-3, 3, m)
    state[-1, 3] = -0.0
    command = np.zeros((m, 2))
    command[:10] = [0.2, 0.5]
    fast, slow = _both(state, command, UnicycleLimits(), 0.1, None)
    np.testing.assert_array_equal(fast.state[10:], state[10:])
    assert np.signbit(fast.state[-1, 3]) and np.array_equal(fast.state, slow.state)
    assert (fast.distance[:10] > 0).all() and (fast.distance[10:] == 0).all()


def test_a_few_robots_step_in_numpy(monkeypatch):
    # a team's robot node steps one body: it must not wait for numba to compile the kernel
    from frontview.dynamics import unicycle

    monkeypatch.setattr(unicycle, "_compiled", None)  # would fail if called
    state = np.zeros((COMPILED_MIN - 1, 5))
    out = unicycle_step(state, np.full((COMPILED_MIN - 1, 2), 0.1), UnicycleLimits(), 0.1)
    assert (out.distance > 0).all()
