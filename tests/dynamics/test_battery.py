"""Battery draw and validation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.dynamics import Battery, energy_draw


def test_draw_by_hand():
    # 2 m, 3 rad in 4 s with 5 J/m, 0.2 J/rad, 0.5 W: 10 + 0.6 + 2 = 12.6 J
    b = Battery(per_meter=5.0, per_radian=0.2, idle_power=0.5)
    assert energy_draw(np.array([2.0]), np.array([3.0]), 4.0, b) == pytest.approx([12.6])


@given(
    st.lists(st.tuples(st.floats(0, 10), st.floats(0, 10)), min_size=1, max_size=5),
    st.floats(0.001, 1.0),
)
def test_draw_is_non_negative_and_at_least_idle(pairs, dt):
    d, t = np.array(pairs).T
    out = energy_draw(d, t, dt, Battery())
    assert np.all(out >= Battery().idle_power * dt - 1e-12)


def test_stacked_batteries_broadcast():
    team = Battery.stack([Battery(per_meter=1.0), Battery(per_meter=2.0)])
    out = energy_draw(np.array([1.0, 1.0]), np.zeros(2), 1.0, team)
    assert out.tolist() == pytest.approx([1.5, 2.5])
    with pytest.raises(ValueError, match="at least one"):
        Battery.stack([])


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"capacity": 0.0}, ValueError, r"Battery.capacity must be > 0, got 0.0"),
        ({"per_meter": -1.0}, ValueError, r"Battery.per_meter must be >= 0, got -1.0"),
        ({"per_radian": float("inf")}, ValueError, r"Battery.per_radian must be >= 0"),
        ({"idle_power": -0.1}, ValueError, r"Battery.idle_power must be >= 0, got -0.1"),
        ({"capacity": "big"}, TypeError, r"Battery.capacity must be a number, got 'big'"),
    ],
)
def test_battery_validation(kwargs, error, match):
    with pytest.raises(error, match=match):
        Battery(**kwargs)
