"""Tests of the Fig. 2/3 heat map."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.plotting.field import field_grid, plot_field

SPEC = ViewSpec(2.0, 0.4)


def test_field_grid_peak_at_fig2_optimum():
    xs, ys, values = field_grid([[0, 0, math.pi / 2]], SPEC, resolution=201)
    i, j = np.unravel_index(np.argmax(values), values.shape)
    assert (xs[j], ys[i]) == pytest.approx((0.0, 2.0), abs=(xs[1] - xs[0]))
    assert values.max() == pytest.approx(1.0, abs=1e-3)


def test_plot_field_returns_artists():
    art = plot_field([[-1, 0, math.pi / 2], [1, 0, math.pi / 2]], SPEC, resolution=31)
    assert art["ax"].get_xlabel() == "x [m]"
    np.testing.assert_allclose(art["optimum"].get_offsets()[0], [0.0, 1.74603], atol=1e-4)
    assert len(art["targets"].get_offsets()) == 2
