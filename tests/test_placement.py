"""Tests of eq. (4)/(5) placement in frontview.placement."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from frontview import (
    InputShapeError,
    ViewSpec,
    evaluate_combined,
    optimal_position,
    optimal_positions,
)
from frontview.placement import grid_search_position

SPEC = ViewSpec(2.0, 0.4)
angle = st.floats(-math.pi, math.pi, allow_nan=False)
near = st.floats(-2.0, 2.0, allow_nan=False)


def test_single_target_closed_form():
    pl = optimal_position([1.0, -2.0, math.radians(30)], SPEC)
    np.testing.assert_allclose(pl.position, [1 + 2 * math.cos(math.radians(30)), -2 + 1.0])
    assert pl.score == pytest.approx(1.0)
    assert pl.unique and pl.method == "closed-form" and pl.n_iterations == 0


def test_fig2_golden():
    # Paper Fig. 2: d_opt = 2, sigma = 0.4, target at the origin facing +y: peak at (0, 2).
    pl = optimal_position([0.0, 0.0, math.pi / 2], SPEC)
    np.testing.assert_allclose(pl.position, [0.0, 2.0], atol=1e-12)
    assert pl.score == pytest.approx(1.0)


def test_fig3_golden_reconstruction():
    # Paper Fig. 3 gives no set-up; ours: the Fig. 2 spec, targets at (-1, 0) and (1, 0), both
    # facing +y. By symmetry the optimum lies on x = 0, where each factor is
    # exp(-((sqrt(1+y^2) - 2)/0.4)^2 / 2) * (1 + y/sqrt(1+y^2)) / 2. An independent 1-D brute
    # force over y (1e6 points, then the product of both equal factors) gives the golden value.
    y = np.linspace(0.0, 4.0, 1_000_001)
    r = np.sqrt(1 + y * y)
    f = np.exp(-0.5 * ((r - 2) / 0.4) ** 2) * 0.5 * (1 + y / r)
    best = int(np.argmax(f * f))
    targets = [[-1.0, 0.0, math.pi / 2], [1.0, 0.0, math.pi / 2]]
    pl = optimal_position(targets, SPEC)
    assert pl.score == pytest.approx(float((f * f)[best]), abs=1e-9)
    assert pl.score == pytest.approx(0.8713, abs=1e-4)  # "evaluated at only 87%"
    np.testing.assert_allclose(pl.position, [0.0, y[best]], atol=1e-5)
    assert pl.unique


def test_facing_each_other_is_not_unique():
    # Mirror symmetry about the x axis: two maxima of equal score at (0, +-1.70).
    pl = optimal_position([[-1.0, 0.0, 0.0], [1.0, 0.0, math.pi]], SPEC)
    assert not pl.unique
    assert len(pl.maxima) == 2
    assert pl.maxima_scores[0] == pytest.approx(pl.maxima_scores[1], rel=1e-9)
    np.testing.assert_allclose(np.sort(pl.maxima[:, 1]), [-1.70047345, 1.70047345], atol=1e-6)


def test_unique_rtol_controls_decision():
    # Two maxima 0.97 and 3e-4 apart (Fig.-3-like scene): unique unless rtol ~ 1.
    tg = [[-0.5, 0, math.pi / 2], [0.5, 0, math.pi / 2]]
    assert optimal_position(tg, SPEC).unique
    assert not optimal_position(tg, SPEC, unique_rtol=0.99999).unique


def test_maxima_sorted_and_first_is_position():
    pl = optimal_position([[0, 0, 1.0], [1, 1, 2.0], [2, -1, 1.5]], SPEC)
    assert np.all(np.diff(pl.maxima_scores) <= 0)
    np.testing.assert_array_equal(pl.maxima[0], pl.position)
    assert pl.converged and pl.n_evaluations > 0
    assert "Placement(position=" in repr(pl)


@settings(max_examples=12, deadline=None)
@given(st.lists(st.tuples(near, near, angle), min_size=2, max_size=3))
def test_matches_dense_grid_reference(targets):
    tg = np.array(targets)
    pl = optimal_position(tg, SPEC)
    _, grid_score, _ = grid_search_position(tg, SPEC, spacing=SPEC.sigma / 12)
    # ours is the global maximum: never worse than the brute force (to 1e-9)
    assert pl.score >= grid_score - 1e-9
    assert pl.score == pytest.approx(float(evaluate_combined(pl.position, tg, SPEC)))


@given(st.lists(st.tuples(near, near, angle), min_size=2, max_size=4), angle,
       st.floats(-5, 5), st.floats(-5, 5))
def test_placement_moves_with_the_scene(targets, rot, sx, sy):
    tg = np.array(targets)
    c, s = math.cos(rot), math.sin(rot)
    rotm = np.array([[c, -s], [s, c]])
    moved = np.column_stack([tg[:, :2] @ rotm.T + [sx, sy], tg[:, 2] + rot])
    a, b = optimal_position(tg, SPEC), optimal_position(moved, SPEC)
    assert b.score == pytest.approx(a.score, rel=1e-7, abs=1e-12)
    if a.unique and a.score > 1e-6:
        np.testing.assert_allclose(b.position, rotm @ a.position + [sx, sy], atol=1e-5)


@given(st.lists(st.tuples(near, near, angle), min_size=1, max_size=4))
def test_score_at_most_one(targets):
    assert 0.0 <= optimal_position(np.array(targets), SPEC).score <= 1.0 + 1e-12


def test_batched_matches_single():
    rng = np.random.default_rng(4)
    groups = rng.uniform(-2, 2, size=(20, 3, 3))
    mask = rng.random((20, 3)) < 0.7
    mask[:, 0] = True
    batch = optimal_positions(groups, SPEC, mask=mask)
    for i in range(20):
        single = optimal_position(groups[i][mask[i]], SPEC)
        assert batch.scores[i] == pytest.approx(single.score, rel=1e-9, abs=1e-15)
        if mask[i].sum() > 1:
            assert batch.unique[i] == single.unique
    assert len(batch) == 20 and batch.converged.all()


@pytest.mark.parametrize(
    "spec", [SPEC, ViewSpec(2.0, 0.4, fov=math.radians(70)), ViewSpec(1.0, 0.3, max_range=1.4)]
)
def test_padded_groups_equal_unpadded(spec):
    # the planner places groups of 3 and 4 targets in one call, padded with copies of each
    # group's first target: padding must change nothing (seeds of padding are not climbed,
    # the fov test ignores it); the reference is one unpadded call per group size
    rng = np.random.default_rng(7)
    groups = np.concatenate([rng.uniform(-1.5, 1.5, (40, 4, 2)),
                             rng.normal(math.pi / 2, 0.6, (40, 4, 1))], axis=-1)
    sizes = np.array([3, 4] * 20)
    mask = np.arange(4) < sizes[:, None]
    padded = np.where(mask[..., None], groups, groups[:, :1])
    batch = optimal_positions(padded, spec, mask=mask)
    for size in (3, 4):
        rows = np.flatnonzero(sizes == size)
        ref = optimal_positions(groups[rows, :size], spec)
        np.testing.assert_allclose(batch.scores[rows], ref.scores, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(batch.positions[rows], ref.positions, atol=1e-7)
        np.testing.assert_array_equal(batch.unique[rows], ref.unique)
        np.testing.assert_array_equal(batch.n_maxima[rows], ref.n_maxima)


def test_batched_single_target_groups_score_one():
    groups = np.array([[[0, 0, 0.3], [9, 9, 9]], [[1, 2, -1.0], [9, 9, 9]]])
    batch = optimal_positions(groups, SPEC, mask=[[True, False], [True, False]])
    np.testing.assert_allclose(batch.scores, 1.0)
    np.testing.assert_allclose(batch.positions[0], [2 * math.cos(0.3), 2 * math.sin(0.3)])


def test_fov_limited_placement_falls_back_to_feasible():
    # Targets 6 m apart facing +y: the smooth optimum sees them ~113 deg apart; a 60 deg fov
    # forces the camera back, found by the grid fallback, and the result fits in the fov.
    spec = ViewSpec(2.0, 0.8, fov=math.radians(60))
    tg = np.array([[-3.0, 0, math.pi / 2], [3.0, 0, math.pi / 2]])
    pl = optimal_position(tg, spec)
    assert pl.method == "newton+grid"
    assert pl.score > 0
    assert pl.score == pytest.approx(float(evaluate_combined(pl.position, tg, spec)))


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: optimal_position(np.zeros((0, 3)), SPEC), InputShapeError, r"K >= 1"),
        (lambda: optimal_position([[0, 0]], SPEC), InputShapeError, r"shape \(\.\.\., 3\)"),
        (lambda: optimal_position([[0, 0, math.nan]], SPEC), ValueError, r"finite"),
        (lambda: optimal_position([0, 0, 0], SPEC, unique_rtol=1.0), ValueError, r"unique_rtol"),
        (lambda: optimal_positions(np.zeros((2, 3)), SPEC), InputShapeError, r"\(B, K, 3\)"),
        (lambda: optimal_positions(np.zeros((2, 2, 3)), SPEC, mask=[True, True]), InputShapeError,
         r"mask must have shape \(2, 2\)"),
        (lambda: optimal_positions(np.zeros((1, 2, 3)), SPEC, mask=[[False, False]]),
         InputShapeError, r"mask\[0\] selects no target"),
        (lambda: optimal_positions(np.zeros((1, 2, 3)), SPEC, unique_rtol=-0.1), ValueError,
         r"unique_rtol"),
    ],
)
def test_validation(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(near, near, angle), min_size=2, max_size=3))
def test_scalar_and_vectorised_ascents_agree(targets):
    # one small group climbs on Python scalars; forcing the numpy path must give the same
    # placement (the two implement one iteration; see frontview._newton_scalar)
    import frontview.placement as placement

    tg = np.array(targets)
    scalar = optimal_position(tg, SPEC)
    saved = placement.SCALAR_MAX_PAIRS
    placement.SCALAR_MAX_PAIRS = 0
    try:
        vector = optimal_position(tg, SPEC)
    finally:
        placement.SCALAR_MAX_PAIRS = saved
    assert scalar.score == pytest.approx(vector.score, rel=1e-9, abs=1e-15)
    assert scalar.unique == vector.unique
    if scalar.unique and scalar.score > 1e-6:
        np.testing.assert_allclose(scalar.position, vector.position, atol=1e-6)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.lists(st.tuples(near, near, angle), min_size=3, max_size=3),
                min_size=1, max_size=6),
       st.integers(1, 3), st.booleans())
def test_compiled_ascent_places_as_optimal_positions(groups, size, padded):
    # the world planner's open-plane optima: one compiled call, the same placements
    pytest.importorskip("numba")  # optional: the compiled ascent
    from frontview.placement import _optimal_positions_compiled

    tg = np.array(groups)[:, :size]
    mask = None
    if padded and size > 1:
        mask = np.ones(tg.shape[:2], dtype=bool)
        mask[::2, -1] = False
    got = _optimal_positions_compiled(tg, SPEC, mask=mask)
    want = optimal_positions(tg, SPEC, mask=mask)
    np.testing.assert_allclose(got.scores, want.scores, rtol=1e-9, atol=1e-15)
    clear = np.abs(want.runner_up_scores - 0.95 * want.scores) > 1e-6  # no tie at the margin
    np.testing.assert_array_equal(got.unique[clear], want.unique[clear])
    single = want.unique & (want.scores > 1e-6)
    np.testing.assert_allclose(got.positions[single], want.positions[single], atol=1e-6)


def test_compiled_climb_is_the_scalar_climb():
    pytest.importorskip("numba")  # optional: the compiled ascent
    from frontview._newton_compiled import climb_groups
    from frontview._newton_scalar import climb_all
    from frontview.placement import _MAX_ITER, _complex_targets, _seeds

    rng = np.random.default_rng(7)
    tg = np.concatenate([rng.uniform(0, 3, (30, 3, 2)), rng.uniform(-math.pi, math.pi, (30, 3, 1))],
                        axis=-1)
    mask = np.ones((30, 3), dtype=bool)
    mask[::3, 2] = False
    tz, f = _complex_targets(tg, SPEC)
    seeds, valid = _seeds(tz, f, mask, SPEC, 1024)
    z, lam, done, _, _ = climb_groups(seeds, valid, tz, f, mask, SPEC.d_opt, SPEC.sigma, 1e-8,
                                      _MAX_ITER)
    for b in range(30):
        real = [(complex(a), complex(c)) for a, c, m in zip(tz[b], f[b], mask[b], strict=True) if m]
        pts, eig, ok, _, _ = climb_all(seeds[b].tolist(), valid[b].tolist(), real,
                                       d_opt=SPEC.d_opt, sigma=SPEC.sigma, xtol=1e-8,
                                       max_iter=_MAX_ITER)
        np.testing.assert_allclose(z[b], pts, atol=1e-9)
        np.testing.assert_array_equal(done[b], ok)
        np.testing.assert_array_equal(np.isinf(lam[b]), np.isinf(eig))


def test_compiled_ascent_without_the_kernels_is_optimal_positions():
    from frontview.placement import _optimal_positions_compiled
    from frontview.world import _kernels

    rng = np.random.default_rng(1)
    tg = np.concatenate([rng.uniform(0, 3, (5, 2, 2)), rng.uniform(-math.pi, math.pi, (5, 2, 1))],
                        axis=-1)
    before = _kernels.use_kernels(False)
    try:
        got = _optimal_positions_compiled(tg, SPEC)
    finally:
        _kernels.use_kernels(before)
    want = optimal_positions(tg, SPEC)
    np.testing.assert_array_equal(got.positions, want.positions)
    np.testing.assert_array_equal(got.unique, want.unique)
    from frontview.errors import ParameterError

    with pytest.raises(ParameterError, match="unique_rtol"):
        _optimal_positions_compiled(tg, SPEC, unique_rtol=1.5)


def test_compiled_climb_stops_a_seed_on_a_target_as_the_scalar_climb_does():
    # on a target the Newton system is singular (climb_all's ZeroDivisionError): the seed stays
    pytest.importorskip("numba")
    from frontview._newton_compiled import climb_groups
    from frontview._newton_scalar import climb_all

    facing = complex(math.cos(0.3), math.sin(0.3))
    seeds = np.array([[2.0 + 0j, 0j, 1.0 + 1.0j]])
    z, lam, done, _, _ = climb_groups(seeds, np.ones((1, 3), dtype=bool), np.array([[0j, 2 + 0j]]),
                                      np.array([[1 + 0j, facing]]), np.ones((1, 2), dtype=bool),
                                      2.0, 0.4, 1e-8, 60)
    pts, eig, ok, _, _ = climb_all(seeds[0].tolist(), [True] * 3, [(0j, 1 + 0j), (2 + 0j, facing)],
                                   d_opt=2.0, sigma=0.4, xtol=1e-8, max_iter=60)
    np.testing.assert_array_equal(z[0, :2], seeds[0, :2])
    np.testing.assert_allclose(z[0], pts, atol=1e-12)
    np.testing.assert_allclose(lam[0], eig, rtol=1e-12)
    assert done.all() and all(ok)
