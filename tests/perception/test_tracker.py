"""The multi-target tracker's track management, by hand: birth, M-of-N confirmation,
coasting, death after silence, identities across an occlusion, fused births, and the
observer's pose uncertainty in the detection covariance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from frontview.errors import ParameterError
from frontview.perception import MultiTargetTracker, TrackerOptions, place_detections
from frontview.sensors import CameraScan, Viewpoints

ONE_CAMERA = Viewpoints(np.zeros((1, 3)), np.zeros((1, 3, 3)), np.array([True]))


def scan(t, points, *, camera=None, sigma=0.05, fov=None, max_range=None, n_team=1):
    """Detections at camera-frame ``points`` (the camera at the origin, looking along +x)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    n = len(pts)
    cam = np.zeros(n, dtype=np.int64) if camera is None else np.asarray(camera)
    return CameraScan(t, pts, np.full(n, np.nan), np.full(n, sigma), 0.1, cam, n_team,
                      fov=fov, max_range=max_range)


def test_m_of_n_confirmation_by_hand():
    # 3 of 4: hits at scans 1, 2, 4 -> tentative, tentative, tentative, confirmed
    trk = MultiTargetTracker(confirm_hits=3, confirm_window=4)
    seen = [[2.0, 0.0]]
    states = [trk.update(scan(0.1 * i, pts), ONE_CAMERA) for i, pts in
              enumerate([seen, seen, [], seen])]
    assert [len(s) for s in states] == [1, 1, 1, 1]
    assert [bool(s.confirmed.any()) for s in states] == [False, False, False, True]
    assert states[-1].ids.tolist() == [0]


def test_a_tentative_track_that_cannot_reach_m_in_n_dies():
    # one hit, then misses: at the fourth scan (N = 4) it has 1 < 3 hits and is dropped
    trk = MultiTargetTracker(confirm_hits=3, confirm_window=4)
    sizes = [len(trk.update(scan(0.1 * i, [[2.0, 0.0]] if i == 0 else []), ONE_CAMERA))
             for i in range(5)]
    assert sizes == [1, 1, 1, 0, 0]
    assert trk.births == 1 and trk.deaths == 1


def test_death_after_silence_in_view_and_coasting_out_of_view():
    # confirmed at t = 0.2 (3 of 4, scans every 0.1 s), last detection at t = 0.2
    def run(**view):
        trk = MultiTargetTracker(delete_after=1.0, max_coast=3.0)
        for i in range(3):
            trk.update(scan(0.1 * i, [[2.0, 0.0]], **view), ONE_CAMERA)
        alive = []
        for i in range(3, 40):
            alive.append(len(trk.update(scan(0.1 * i, [], **view), ONE_CAMERA)))
        return np.array(alive)

    in_view = run(max_range=5.0)
    # silent in view: 0.1 s per scan from t = 0.3; gone at the scan with 1.0 s of silence,
    # t = 1.2 (index 9 of the list that starts at t = 0.3)
    assert in_view[:9].tolist() == [1] * 9 and in_view[9:].max() == 0
    # out of every camera's view (the camera reaches 1 m) the track coasts; it dies at
    # max_coast = 3 s after its last detection, t = 3.2 (index 29)
    out_of_view = run(max_range=1.0)
    assert out_of_view[:29].tolist() == [1] * 29 and out_of_view[29:].max() == 0


def test_the_identity_survives_an_occlusion_and_the_coast_follows_the_motion():
    # a target at 0.5 m/s along +x, seen, then hidden for 1 s (the camera's range drops to
    # 1 m: out of view, so the track coasts), then seen again
    trk = MultiTargetTracker(accel_sigma=0.2)
    ids = []
    for i in range(40):
        t = 0.1 * i
        x = 0.5 + 0.5 * t
        hidden = 1.5 <= t < 2.5
        out = trk.update(scan(t, [] if hidden else [[x, 0.0]], sigma=0.02,
                              max_range=1.0 if hidden else 10.0), ONE_CAMERA)
        ids.append(out.confirmed_tracks().ids.tolist())
        if hidden:  # the coasting track moves on at the estimated velocity
            assert out.positions()[0, 0] == pytest.approx(x, abs=0.05)
    assert ids[3:] == [[0]] * 37  # one identity from confirmation to the end


def test_two_cameras_seeing_one_target_make_one_track_with_the_fused_position():
    # camera 0 at the origin looking +x, camera 1 at (4, 0) looking -x; a target at (2, 0)
    views = Viewpoints(np.array([[0.0, 0.0, 0.0], [4.0, 0.0, math.pi]]), np.zeros((2, 3, 3)),
                       np.array([True, True]))
    trk = MultiTargetTracker()
    # camera 0 sees it 2.1 m ahead (x = 2.1, sigma 0.1), camera 1 too (x = 4 - 2.1 = 1.9,
    # sigma 0.2): weights 1/0.1^2 = 100 and 1/0.2^2 = 25
    out = trk.update(CameraScan(0.0, np.array([[2.1, 0.0], [2.1, 0.0]]), np.full(2, np.nan),
                                np.array([0.1, 0.2]), 0.1, np.array([0, 1]), 2), views)
    assert len(out) == 1
    want = (100 * 2.1 + 25 * 1.9) / 125  # the information-weighted mean, 2.06
    assert out.mean[0, 0] == pytest.approx(want, abs=1e-12)
    assert out.covariance[0, 0, 0] == pytest.approx(1 / 125, rel=1e-12)
    # the next scan: both detections go to the one track (many-to-one across cameras)
    out = trk.update(CameraScan(0.1, np.array([[2.0, 0.0], [2.0, 0.0]]), np.full(2, np.nan),
                                np.array([0.1, 0.2]), 0.1, np.array([0, 1]), 2), views)
    assert len(out) == 1 and trk.last_assignment.tolist() == [0, 0]


def test_an_outlier_next_to_a_confirmed_track_starts_no_track():
    trk = MultiTargetTracker()
    for i in range(4):
        trk.update(scan(0.1 * i, [[2.0, 0.0]], sigma=0.01), ONE_CAMERA)
    # a second detection 0.1 m away: far outside the gate of a 1 cm track, but closer than
    # min_separation (0.15 m): it is the same target's outlier, not a new one
    trk.update(scan(0.4, [[2.0, 0.0], [2.1, 0.0]], sigma=0.01, camera=[0, 0]), ONE_CAMERA)
    assert len(trk.tracks()) == 1
    # 1 m away it is a new (tentative) track
    trk.update(scan(0.5, [[2.0, 0.0], [3.0, 0.0]], sigma=0.01, camera=[0, 0]), ONE_CAMERA)
    assert len(trk.tracks()) == 2 and trk.tracks().confirmed.tolist() == [True, False]


def test_the_observers_pose_uncertainty_widens_its_detections():
    # a camera believed at the origin looking along +x with sigma_xy = 0.1 and sigma_theta =
    # 0.05, seeing a target 4 m ahead (sensor sigma 0.02): along the line of sight
    # 0.02^2 + 0.1^2, across it 0.02^2 + 0.1^2 + (4 * 0.05)^2
    cov = np.diag([0.01, 0.01, 0.0025])[None]
    z, r, _, _ = place_detections(scan(0.0, [[4.0, 0.0]], sigma=0.02),
                                  Viewpoints(np.zeros((1, 3)), cov, np.array([True])))
    np.testing.assert_allclose(z, [[4.0, 0.0]])
    np.testing.assert_allclose(r[0], np.diag([0.0004 + 0.01, 0.0004 + 0.01 + 0.04]), atol=1e-15)


def test_scans_must_not_go_back_and_options_are_checked():
    trk = MultiTargetTracker()
    trk.update(scan(1.0, []), ONE_CAMERA)
    with pytest.raises(ParameterError, match="must not go back in time"):
        trk.update(scan(0.5, [[1.0, 0.0]]), ONE_CAMERA)
    with pytest.raises(ParameterError, match="views must hold the scan's 1 cameras, got 2"):
        trk.update(scan(2.0, []), Viewpoints(np.zeros((2, 3)), np.zeros((2, 3, 3)),
                                             np.ones(2, dtype=bool)))
    with pytest.raises(ParameterError, match=r"TrackerOptions\.delete_after must be > 0"):
        TrackerOptions(delete_after=0.0)
    with pytest.raises(ParameterError, match="options or keywords, not both"):
        MultiTargetTracker(TrackerOptions(), confirm_hits=2)
    trk.reset()
    assert len(trk.tracks()) == 0 and trk.births == 0
