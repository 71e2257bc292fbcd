"""Cross-check of the tracker and of GOSPA against Stone Soup on the same detections.

Needs the ``dev`` extra (``stonesoup``). One fixed all-round camera watches three
targets crossing a floor, with dropouts and clutter; both trackers get the same
world-frame detections with the same per-detection covariances:

* frontview's :class:`~frontview.perception.MultiTargetTracker` (GNN, 3-of-4
  confirmation, death after 1 s of silence in view);
* Stone Soup's ``MultiTargetTracker`` with a constant-velocity Kalman filter of the
  same process noise, ``GNNWith2DAssignment`` gated at the same chi-square gate,
  ``MultiMeasurementInitiator`` (3 points) and an ``UpdateTimeDeleter`` of 1 s.

Their mean GOSPA must be comparable (within 25 % of each other), and at every scan
frontview's :func:`~frontview.perception.gospa` must equal Stone Soup's
``GOSPAMetric`` (same ``c``, ``p``; ``alpha = 2`` in both) to rounding, for both
trackers' tracks.
"""

from __future__ import annotations

import dataclasses
import datetime

import numpy as np
import pytest

from frontview.perception import MultiTargetTracker, default_gate, gospa, place_detections
from frontview.sensors import CameraSensor, Viewpoints, camera_scan

ss = pytest.importorskip("stonesoup")

from stonesoup.dataassociator.neighbour import GNNWith2DAssignment  # noqa: E402
from stonesoup.deleter.time import UpdateTimeDeleter  # noqa: E402
from stonesoup.hypothesiser.distance import DistanceHypothesiser  # noqa: E402
from stonesoup.initiator.simple import MultiMeasurementInitiator  # noqa: E402
from stonesoup.measures import Mahalanobis  # noqa: E402
from stonesoup.metricgenerator.ospametric import GOSPAMetric  # noqa: E402
from stonesoup.models.measurement.linear import LinearGaussian  # noqa: E402
from stonesoup.models.transition.linear import (  # noqa: E402
    CombinedLinearGaussianTransitionModel,
    ConstantVelocity,
)
from stonesoup.predictor.kalman import KalmanPredictor  # noqa: E402
from stonesoup.tracker.simple import MultiTargetTracker as StoneSoupTracker  # noqa: E402
from stonesoup.types.detection import Detection  # noqa: E402
from stonesoup.types.state import GaussianState, State, StateVector  # noqa: E402
from stonesoup.updater.kalman import KalmanUpdater  # noqa: E402

T0 = datetime.datetime(2024, 1, 1)
DT, N, ACCEL, SIGMA = 0.1, 120, 0.1, 0.05
C, P = 1.0, 1


def _scene():
    rng = np.random.default_rng(4)
    starts = np.array([[1.0, 1.0], [9.0, 2.0], [2.0, 5.0]])
    vel = np.array([[0.30, 0.10], [-0.25, 0.12], [0.20, -0.15]])
    times = np.arange(N) * DT
    truth = starts[None] + times[:, None, None] * vel[None]
    facing = np.arctan2(vel[:, 1], vel[:, 0])
    sensor = CameraSensor(detection_prob=0.9, clutter_rate=1.0, max_range=8.0,
                          position_sigma=SIGMA, range_sigma_slope=0.0, fixed=((5.0, 3.0, 0.0),))
    views = Viewpoints(np.array([[5.0, 3.0, 0.0]]), np.zeros((1, 3, 3)), np.array([True]))
    scans = []
    for i, t in enumerate(times):
        scan = camera_scan(t, np.empty((0, 3)), np.column_stack([truth[i], facing]), sensor, rng)
        scans.append(dataclasses.replace(scan, n_team=0))
    return times, truth, scans, views


@pytest.fixture(scope="module")
def runs():
    times, truth, scans, views = _scene()
    mine = MultiTargetTracker(accel_sigma=ACCEL, confirm_hits=3, confirm_window=4,
                              delete_after=1.0)
    my_tracks = [mine.update(s, views).confirmed_tracks().positions() for s in scans]

    trans = CombinedLinearGaussianTransitionModel([ConstantVelocity(ACCEL**2)] * 2)
    model = LinearGaussian(ndim_state=4, mapping=(0, 2), noise_covar=np.eye(2) * SIGMA**2)
    predictor, updater = KalmanPredictor(trans), KalmanUpdater(model)
    hyp = DistanceHypothesiser(predictor, updater, measure=Mahalanobis(),
                               missed_distance=float(np.sqrt(default_gate(0.999))))
    assoc = GNNWith2DAssignment(hyp)
    prior = GaussianState(StateVector([0, 0, 0, 0]), np.diag([0, 0.5**2, 0, 0.5**2]))
    initiator = MultiMeasurementInitiator(
        prior, deleter=UpdateTimeDeleter(datetime.timedelta(seconds=0.25)),
        data_associator=assoc, updater=updater, measurement_model=model, min_points=3)

    class Reader:  # the same detections, in the world frame, with their covariances
        def __iter__(self):
            for t, scan in zip(times, scans, strict=True):
                z, r, _, _ = place_detections(scan, views)
                ts = T0 + datetime.timedelta(seconds=float(t))
                yield ts, {Detection(StateVector(z[n]), timestamp=ts,
                                     measurement_model=LinearGaussian(4, (0, 2), r[n]))
                           for n in range(len(z))}

    tracker = StoneSoupTracker(initiator=initiator,
                               deleter=UpdateTimeDeleter(datetime.timedelta(seconds=1.0)),
                               detector=Reader(), data_associator=assoc, updater=updater)
    ss_tracks = [np.array([np.ravel(tk.state_vector)[[0, 2]] for tk in tracks]).reshape(-1, 2)
                 for _, tracks in tracker]
    return times, truth, my_tracks, ss_tracks


def test_gospa_equals_stone_soups_at_every_scan_for_both_trackers(runs):
    times, truth, mine, theirs = runs
    metric = GOSPAMetric(c=C, p=P)
    worst = 0.0
    for i, t in enumerate(times):
        ts = T0 + datetime.timedelta(seconds=float(t))
        truth_states = [State(StateVector(x), timestamp=ts) for x in truth[i]]
        for est in (mine[i], theirs[i]):
            ref, _ = metric.compute_gospa_metric(
                [State(StateVector(x), timestamp=ts) for x in est], truth_states)
            ours = gospa(truth[i], est, c=C, p=P)
            worst = max(worst, abs(ours.distance - ref.value["distance"]),
                        abs(ours.localisation - ref.value["localisation"]),
                        abs(ours.missed - ref.value["missed"]),
                        abs(ours.false - ref.value["false"]))
    assert worst < 1e-9


def test_the_trackers_errors_are_comparable(runs):
    _, truth, mine, theirs = runs
    g_mine = np.mean([gospa(truth[i], mine[i], c=C, p=P).distance for i in range(N)])
    g_theirs = np.mean([gospa(truth[i], theirs[i], c=C, p=P).distance for i in range(N)])
    assert 0.0 < g_mine < 0.5 and 0.0 < g_theirs < 0.5
    assert abs(g_mine - g_theirs) <= 0.25 * g_theirs
    # after the confirmation latency both hold exactly the three targets
    assert [len(m) for m in mine[-10:]] == [3] * 10
    assert [len(s) for s in theirs[-10:]] == [3] * 10
