"""Tests of eqs. (1)-(5) in frontview.evaluation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from frontview import (
    InputShapeError,
    NonFiniteError,
    ViewSpec,
    e_dist,
    e_facing,
    evaluate,
    evaluate_combined,
    evaluate_combined_gradient,
    evaluate_gradient,
    fits_in_fov,
)

SPEC = ViewSpec(2.0, 0.4)
coord = st.floats(-20, 20, allow_nan=False)
angle = st.floats(-2 * math.pi, 2 * math.pi, allow_nan=False)


# --- hand-computed values -------------------------------------------------------------

def test_fig2_peak_is_one():
    # Fig. 2: target at the origin facing +y, camera at (0, 2) = d_opt in front.
    assert evaluate([0.0, 2.0], [0.0, 0.0, math.pi / 2], SPEC) == pytest.approx(1.0)


def test_e_dist_one_sigma_off():
    # r = 2.4 = d_opt + sigma  ->  exp(-1/2)
    assert e_dist([0.0, 2.4], [0.0, 0.0, 0.0], SPEC) == pytest.approx(math.exp(-0.5))
    # r = 1.2 = d_opt - 2 sigma -> exp(-2)
    assert e_dist([1.2, 0.0], [0.0, 0.0, 1.0], SPEC) == pytest.approx(math.exp(-2.0))


def test_e_facing_paper_form():
    # eq. (2): 0.5 (1 - cos(theta_aim - phi)). Camera at (2, 0), target at origin with
    # phi = 30 deg: theta_aim = 180 deg, so 0.5 (1 - cos(150 deg)) = 0.5 (1 + sqrt(3)/2).
    phi = math.radians(30)
    want = 0.5 * (1 - math.cos(math.pi - phi))
    assert e_facing([2.0, 0.0], [0.0, 0.0, phi], SPEC) == pytest.approx(want)
    assert want == pytest.approx(0.5 * (1 + math.sqrt(3) / 2))


def test_e_facing_behind_is_zero_and_side_half():
    assert e_facing([0.0, -2.0], [0.0, 0.0, math.pi / 2], SPEC) == pytest.approx(0.0, abs=1e-15)
    assert e_facing([-3.0, 0.0], [0.0, 0.0, math.pi / 2], SPEC) == pytest.approx(0.5)


def test_facing_offset_profile_view():
    # facing_offset = pi/2: best camera on the target's left (target faces +x -> camera at +y).
    spec = ViewSpec(2.0, 0.4, facing_offset=math.pi / 2)
    assert evaluate([0.0, 2.0], [0.0, 0.0, 0.0], spec) == pytest.approx(1.0)
    assert evaluate([2.0, 0.0], [0.0, 0.0, 0.0], spec) == pytest.approx(0.5)


def test_camera_on_target_scores_zero_not_nan():
    assert evaluate([1.0, 1.0], [1.0, 1.0, 0.3], SPEC) == 0.0


def test_max_range_cuts_off():
    spec = ViewSpec(2.0, 0.4, max_range=2.5)
    assert evaluate([0.0, 2.4], [0, 0, math.pi / 2], spec) > 0
    assert evaluate([0.0, 2.6], [0, 0, math.pi / 2], spec) == 0.0


def test_combined_is_product():
    tg = np.array([[-0.5, 0, math.pi / 2], [0.5, 0, math.pi / 2]])
    cam = np.array([0.3, 1.8])
    each = evaluate(cam, tg, SPEC)
    assert evaluate_combined(cam, tg, SPEC) == pytest.approx(each[0] * each[1])


def test_combined_fov():
    # From (0, 2) the targets at (+-1, 0) subtend 2 atan(1/2) = 53.13 deg.
    tg = np.array([[-1.0, 0, math.pi / 2], [1.0, 0, math.pi / 2]])
    wide = ViewSpec(2.0, 0.4, fov=math.radians(54))
    narrow = ViewSpec(2.0, 0.4, fov=math.radians(53))
    assert evaluate_combined([0, 2], tg, wide) > 0
    assert evaluate_combined([0, 2], tg, narrow) == 0.0


def test_fits_in_fov_wraps_around():
    # bearings at +170 and -170 deg from the camera: a 20 deg arc across +-180.
    cam = np.zeros(2)
    tg = np.array([[math.cos(math.radians(a)), math.sin(math.radians(a)), 0] for a in (170, -170)])
    assert fits_in_fov(cam, tg, math.radians(21))
    assert not fits_in_fov(cam, tg, math.radians(19))


def test_broadcasting_shapes():
    cams = np.zeros((4, 1, 2)) + np.array([0.0, 2.0])
    tgts = np.zeros((1, 3, 3))
    assert np.shape(evaluate(cams, tgts, SPEC)) == (4, 3)
    assert np.shape(evaluate_combined(np.zeros((5, 6, 2)), np.zeros((3, 3)), SPEC)) == (5, 6)
    assert isinstance(evaluate([0, 2], [0, 0, 0], SPEC), float)


# --- validation -----------------------------------------------------------------------

@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"d_opt": 0.0, "sigma": 0.4}, r"ViewSpec.d_opt must be > 0, got 0.0"),
        ({"d_opt": 2.0, "sigma": -0.4}, r"ViewSpec.sigma must be > 0, got -0.4"),
        ({"d_opt": math.nan, "sigma": 0.4}, r"ViewSpec.d_opt must be > 0, got nan"),
        ({"d_opt": 2.0, "sigma": 0.4, "fov": 7.0},
         r"ViewSpec.fov must be in \(0, 2\*pi\], got 7.0"),
        ({"d_opt": 2.0, "sigma": 0.4, "fov": 0.0}, r"ViewSpec.fov must be > 0"),
        ({"d_opt": 2.0, "sigma": 0.4, "max_range": -1.0}, r"ViewSpec.max_range must be > 0"),
        ({"d_opt": 2.0, "sigma": 0.4, "facing_offset": math.inf}, r"facing_offset must be finite"),
    ],
)
def test_viewspec_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ViewSpec(**kwargs)


def test_viewspec_rejects_non_number():
    with pytest.raises(TypeError, match=r"ViewSpec.sigma must be a number, got '0.4'"):
        ViewSpec(2.0, "0.4")  # type: ignore[arg-type]


def test_viewspec_is_frozen():
    with pytest.raises(AttributeError):
        SPEC.d_opt = 3.0  # type: ignore[misc]


def test_bad_shapes_and_nan():
    msg = r"cameras must have shape \(\.\.\., 2\), got shape \(3,\)"
    with pytest.raises(InputShapeError, match=msg):
        evaluate([0, 0, 0], [0, 0, 0], SPEC)
    with pytest.raises(InputShapeError, match=r"targets must have shape \(\.\.\., 3\)"):
        evaluate([0, 0], [0, 0], SPEC)
    with pytest.raises(NonFiniteError, match=r"targets must be finite, got nan at index \(2,\)"):
        evaluate([0, 0], [0, 0, math.nan], SPEC)
    with pytest.raises(InputShapeError, match="numeric array"):
        evaluate("ab", [0, 0, 0], SPEC)
    with pytest.raises(ValueError, match=r"targets must have shape \(K, 3\) with K >= 1"):
        evaluate_combined([0, 0], np.zeros((0, 3)), SPEC)


# --- properties -----------------------------------------------------------------------

@given(coord, coord, coord, coord, angle)
def test_e_in_unit_interval(cx, cy, tx, ty, phi):
    e = evaluate([cx, cy], [tx, ty, phi], SPEC)
    assert 0.0 <= e <= 1.0 + 1e-12


@given(coord, coord, coord, coord, angle, angle, coord, coord)
def test_rigid_motion_invariance(cx, cy, tx, ty, phi, rot, sx, sy):
    # E jumps to 0 on the target (eq. 2 is undefined there): a camera closer to its target
    # than the rounding of the moved coordinates (about 1e-14 m at 20 m) may land on it
    assume(math.hypot(cx - tx, cy - ty) > 1e-9)
    c, s = math.cos(rot), math.sin(rot)

    def move(x, y):
        return c * x - s * y + sx, s * x + c * y + sy

    before = evaluate([cx, cy], [tx, ty, phi], SPEC)
    after = evaluate(list(move(cx, cy)), [*move(tx, ty), phi + rot], SPEC)
    assert after == pytest.approx(before, abs=1e-9)


@given(coord, coord, angle, st.floats(0.1, 10), st.floats(0.01, 3))
def test_single_target_closed_form_scores_one(tx, ty, phi, d_opt, sigma):
    spec = ViewSpec(d_opt, sigma)
    cam = [tx + d_opt * math.cos(phi), ty + d_opt * math.sin(phi)]
    assert evaluate(cam, [tx, ty, phi], spec) == pytest.approx(1.0)


@given(st.lists(st.tuples(coord, coord, angle), min_size=1, max_size=5), coord, coord)
def test_combined_at_most_each_factor(targets, cx, cy):
    tg = np.array(targets)
    each = evaluate([cx, cy], tg, SPEC)
    assert evaluate_combined([cx, cy], tg, SPEC) <= each.min() + 1e-15


# --- gradients against finite differences ---------------------------------------------

def _central_difference(f, p, h=1e-6):
    p = np.asarray(p, float)
    return np.array([(f(p + h * e) - f(p - h * e)) / (2 * h) for e in np.eye(2)])


@given(coord, coord, angle, st.floats(0.3, 6), st.floats(0.05, 1))
def test_gradient_matches_finite_difference(tx, ty, phi, r, bearing):
    tgt = [tx, ty, phi]
    cam = [tx + r * math.cos(bearing), ty + r * math.sin(bearing)]
    num = _central_difference(lambda p: evaluate(p, tgt, SPEC), cam)
    np.testing.assert_allclose(evaluate_gradient(cam, tgt, SPEC), num, atol=1e-7)


@given(st.lists(st.tuples(st.floats(-2, 2), st.floats(-2, 2), angle), min_size=1, max_size=4),
       st.floats(-4, 4), st.floats(-4, 4))
def test_combined_gradient_matches_finite_difference(targets, cx, cy):
    tg = np.array(targets)
    if np.min(np.hypot(tg[:, 0] - cx, tg[:, 1] - cy)) < 0.05:
        return  # the gradient is not defined on a target
    num = _central_difference(lambda p: evaluate_combined(p, tg, SPEC), [cx, cy])
    np.testing.assert_allclose(evaluate_combined_gradient([cx, cy], tg, SPEC), num, atol=1e-6)


def test_gradient_zero_at_optimum_and_on_target():
    np.testing.assert_allclose(evaluate_gradient([0, 2], [0, 0, math.pi / 2], SPEC), 0, atol=1e-12)
    np.testing.assert_array_equal(evaluate_gradient([1, 1], [1, 1, 0], SPEC), [0.0, 0.0])
