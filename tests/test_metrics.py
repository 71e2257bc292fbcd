"""metrics.json: each metric on a hand-made trace."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from frontview.evaluation import ViewSpec
from frontview.metrics import compute_metrics, first_good_view, team_lifetime
from frontview.sim import Trace
from frontview.sim.trace import TRACE_ARRAYS


def trace_of(observer, target_eval, energy_final=(1.0, 3.0, 0.0), threshold=0.5):
    observer = np.asarray(observer, dtype=np.int64)
    n, k = observer.shape
    m = len(energy_final)
    energy = np.linspace(0, 1, n)[:, None] * np.asarray(energy_final)[None]
    return Trace(
        spec=ViewSpec(0.6, 0.12),
        t=np.arange(n) * 0.5,
        robots=np.zeros((n, m, 4)),
        targets=np.zeros((n, k, 3)),
        goals=np.zeros((n, m, 2)),
        observer=observer,
        camera_eval=np.zeros((n, m)),
        target_eval=np.asarray(target_eval, float),
        single_camera_best=np.zeros(n),
        single_camera_goal=np.zeros((n, 2)),
        energy=energy,
        distance=energy * 0.1,
        available=np.ones((n, m), dtype=bool),
        plan_times=np.arange(n) * 0.5,
        meta={"threshold": threshold},
    )


def test_metrics_by_hand():
    # target 0 goes robot 0 -> 1 (a handoff), then is lost, then re-acquired by robot 1;
    # target 1 stays with robot 0
    observer = [[0, 0], [1, 0], [-1, 0], [1, 0]]
    evals = [[0.9, 0.4], [0.6, 0.5], [0.0, 0.7], [0.8, 0.1]]
    m = compute_metrics(trace_of(observer, evals))
    assert m.mean_evaluation == pytest.approx(4.0 / 8)  # sum of evals 4.0 over 8 entries
    assert m.coverage == pytest.approx(5 / 8)  # 0.9 0.6 0.5 0.7 0.8 are >= 0.5
    # cameras with a target per sample: {0}, {0, 1}, {0}, {0, 1}
    assert m.cameras_used_mean == pytest.approx(1.5)
    assert (m.handoffs, m.losses, m.acquisitions) == (1, 1, 1)
    assert m.energy == (1.0, 3.0, 0.0)
    assert m.distance == pytest.approx((0.1, 0.3, 0.0))
    assert m.energy_max_share == pytest.approx(0.75)
    assert (m.n_robots, m.n_targets, m.duration, m.threshold) == (3, 2, 1.5, 0.5)
    assert compute_metrics(trace_of(observer, evals), threshold=0.85).coverage == pytest.approx(
        1 / 8
    )


def test_no_energy_used_gives_zero_share_and_json_round_trip():
    m = compute_metrics(trace_of([[0]], [[1.0]], energy_final=(0.0, 0.0)))
    assert m.energy_max_share == 0.0
    data = json.loads(json.dumps(m.to_dict()))
    assert data["energy"] == [0.0, 0.0] and data["handoffs"] == 0


@given(
    st.lists(st.lists(st.integers(-1, 3), min_size=3, max_size=3), min_size=2, max_size=12),
    st.integers(0, 1000),
)
def test_metric_invariants(obs, seed):
    rng = np.random.default_rng(seed)
    observer = np.array(obs)
    evals = np.where(observer >= 0, rng.uniform(0, 1, observer.shape), 0.0)
    m = compute_metrics(trace_of(observer, evals, energy_final=(1, 2, 3, 4)))
    assert 0.0 <= m.coverage <= 1.0 and 0.0 <= m.mean_evaluation <= 1.0
    assert 0.0 <= m.cameras_used_mean <= 3  # at most K targets' worth of cameras
    changes = int((observer[1:] != observer[:-1]).sum())
    assert m.handoffs + m.losses + m.acquisitions == changes
    assert 0.25 <= m.energy_max_share <= 1.0


# --- team lifetime ----------------------------------------------------------------------------

def coverage_trace(covered, available=None, dt=1.0):
    """One target; ``covered[j]`` says whether its evaluation is 1 (else 0) at t = j * dt."""
    covered = np.asarray(covered, dtype=float)
    n = covered.size
    tr = trace_of(np.zeros((n, 1), dtype=np.int64), covered[:, None], energy_final=(1.0, 1.0))
    fields = {name: getattr(tr, name) for name in TRACE_ARRAYS}
    fields["t"] = np.arange(n) * dt
    if available is not None:
        fields["available"] = np.asarray(available, dtype=bool)
    return Trace(**fields, spec=tr.spec, meta=tr.meta)


def test_lifetime_by_hand():
    # coverage 1,1,1,1,0,0,0,0 at t = 0..7 s; centred 2 s window: sample 3 averages
    # t = 2, 3, 4 -> 2/3, sample 4 averages 3, 4, 5 -> 1/3; the last >= 0.5 is t = 3
    m = compute_metrics(coverage_trace([1, 1, 1, 1, 0, 0, 0, 0]), lifetime_window=2.0)
    assert (m.lifetime, m.lifetime_censored) == (3.0, False)
    assert (m.lifetime_level, m.lifetime_window) == (0.5, 2.0)
    # window 0: the instantaneous coverage, last covered sample t = 3 as well
    assert compute_metrics(coverage_trace([1, 1, 1, 1, 0, 0, 0, 0]),
                           lifetime_window=0.0).lifetime == 3.0


def test_lifetime_ignores_brief_dips_and_censors_survivors():
    # a 1-sample dip averages to 2/3 over a 2 s window: the team still covers
    m = compute_metrics(coverage_trace([1, 1, 1, 0, 1, 1, 1]), lifetime_window=2.0)
    assert (m.lifetime, m.lifetime_censored) == (6.0, True)
    # the same dip ends the lifetime without a window
    m = compute_metrics(coverage_trace([1, 1, 1, 0, 0, 0, 0]), lifetime_window=0.0)
    assert (m.lifetime, m.lifetime_censored) == (2.0, False)
    never = compute_metrics(coverage_trace([0, 0, 0, 0]))
    assert (never.lifetime, never.lifetime_censored) == (0.0, False)


def test_first_depletion_and_depleted_count():
    avail = np.ones((5, 2), dtype=bool)
    avail[3:, 1] = False  # robot 1 empty from t = 1.5 s (dt 0.5)
    m = compute_metrics(coverage_trace([1, 1, 1, 1, 1], available=avail, dt=0.5))
    assert (m.first_depletion, m.depleted) == (1.5, 1)
    assert compute_metrics(coverage_trace([1, 1])).first_depletion is None
    assert json.loads(json.dumps(m.to_dict()))["first_depletion"] == 1.5


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"level": 0.0}, r"lifetime level must be in \(0, 1\], got 0.0"),
    ({"level": 1.5}, r"lifetime level must be in \(0, 1\], got 1.5"),
    ({"window": -1.0}, "window must be a number >= 0, got -1.0"),
])
def test_lifetime_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        team_lifetime(coverage_trace([1, 0]), **kwargs)


def brute_windowed(t, c, window):
    """Reference: a loop over samples averaging those within window / 2."""
    return np.array([c[np.abs(t - ti) <= window / 2 + 1e-9].mean() for ti in t])


@given(st.lists(st.booleans(), min_size=1, max_size=40), st.floats(0.0, 8.0),
       st.floats(0.05, 1.0))
def test_lifetime_invariants(covered, window, level):
    tr = coverage_trace(covered, dt=0.5)
    life = team_lifetime(tr, window=window, level=level)
    c = np.asarray(covered, dtype=float)
    np.testing.assert_allclose(life.windowed, brute_windowed(tr.t, c, window))
    assert 0.0 <= life.time <= tr.t[-1]
    after = tr.t > life.time
    assert np.all(life.windowed[after] < level)  # never back above the level afterwards
    if life.censored:
        assert life.time == tr.t[-1] and life.windowed[-1] >= level
    higher = team_lifetime(tr, window=window, level=min(1.0, level + 0.2))
    assert higher.time <= life.time  # a stricter level is met on a subset of the samples


# --- targets that come and go (issue 5): only present target-samples count ---------------


def traffic_trace(observer, target_eval, active, threshold=0.5):
    """A trace whose targets are absent where ``active`` is False (NaN pose and evaluation)."""
    observer = np.asarray(observer, dtype=np.int64)
    active = np.asarray(active, dtype=bool)
    n, k = observer.shape
    targets = np.where(active[..., None], 0.0, np.nan) * np.ones((n, k, 3))
    return Trace(
        spec=ViewSpec(0.6, 0.12),
        t=np.arange(n) * 0.5, robots=np.zeros((n, 2, 4)), targets=targets,
        goals=np.zeros((n, 2, 2)), observer=observer, camera_eval=np.zeros((n, 2)),
        target_eval=np.asarray(target_eval, float), single_camera_best=np.zeros(n),
        single_camera_goal=np.zeros((n, 2)), energy=np.zeros((n, 2)),
        distance=np.zeros((n, 2)), available=np.ones((n, 2), dtype=bool),
        plan_times=np.arange(n) * 0.5, active=active, meta={"threshold": threshold},
    )


NAN = float("nan")
# target 0 is there throughout; target 1 enters at t = 0.5 s and leaves after t = 1.5 s
TRAFFIC = {
    "observer": [[0, -1], [0, 1], [-1, 1], [1, 0], [1, -1]],
    "target_eval": [[0.2, NAN], [0.6, 0.4], [0.0, 0.45], [0.8, 0.6], [0.9, NAN]],
    "active": [[True, False], [True, True], [True, True], [True, True], [True, False]],
}


def test_metrics_count_only_present_targets_by_hand():
    m = compute_metrics(traffic_trace(**TRAFFIC))
    # 8 present target-samples: target 0's sum 2.5 and target 1's 1.45
    assert m.mean_evaluation == pytest.approx(3.95 / 8)
    assert m.coverage == pytest.approx(4 / 8)  # 0.6, 0.8, 0.9 and target 1's 0.6
    # target 0: 0 -> 0 -> -1 (loss) -> 1 (acquisition) -> 1; target 1 is present in
    # samples 1-3 only: 1 -> 1 -> 0 (handoff); its entry (-1 -> 1) and exit (0 -> -1)
    # count as neither acquisition nor loss
    assert (m.handoffs, m.losses, m.acquisitions) == (1, 1, 1)
    assert m.cameras_used_mean == pytest.approx(7 / 5)  # {0}, {0,1}, {1}, {0,1}, {1}
    assert m.targets_present_mean == pytest.approx(8 / 5)  # 1, 2, 2, 2, 1 present
    # first good view: target 0 at 0.5 s after t = 0; target 1 at 1.5 - 0.5 = 1.0 s
    np.testing.assert_allclose(first_good_view(traffic_trace(**TRAFFIC)), [0.5, 1.0])
    assert m.first_good_view_mean == pytest.approx(0.75)
    assert m.first_good_view_share == 1.0
    assert m.n_targets == 2


def test_lifetime_coverage_is_a_share_of_the_present_targets():
    life = team_lifetime(traffic_trace(**TRAFFIC), window=0.0)
    # covered / present per sample: 0/1, 1/2, 0/2, 2/2, 1/1
    np.testing.assert_allclose(life.windowed, [0.0, 0.5, 0.0, 1.0, 1.0])
    assert (life.time, life.censored) == (2.0, True)
    # with nobody present there is nothing to miss: such a sample counts as covered
    empty = traffic_trace([[-1], [0]], [[NAN], [0.0]], [[False], [True]])
    np.testing.assert_allclose(team_lifetime(empty, window=0.0).windowed, [1.0, 0.0])


def test_first_good_view_of_a_target_never_seen_well_is_nan():
    tr = traffic_trace([[0, -1], [0, 1], [0, -1]], [[0.9, NAN], [0.9, 0.3], [0.9, NAN]],
                       [[True, False], [True, True], [True, False]])
    np.testing.assert_array_equal(np.isnan(first_good_view(tr)), [False, True])
    m = compute_metrics(tr)
    assert m.first_good_view_mean == 0.0 and m.first_good_view_share == 0.5
    # a threshold nobody reaches: no good view at all
    none = compute_metrics(tr, threshold=0.95)
    assert none.first_good_view_mean is None and none.first_good_view_share == 0.0
    assert json.loads(json.dumps(none.to_dict()))["first_good_view_mean"] is None


@given(st.integers(0, 10_000))
def test_an_absent_sample_never_changes_the_metrics_of_present_ones(seed):
    """Brute force: metrics equal those of the present target-samples listed one by one."""
    rng = np.random.default_rng(seed)
    n, k = 8, 3
    active = rng.random((n, k)) < 0.7
    observer = np.where(active, rng.integers(-1, 2, (n, k)), -1)
    evals = np.where(active, np.where(observer >= 0, rng.random((n, k)), 0.0), NAN)
    m = compute_metrics(traffic_trace(observer, evals, active))
    vals = [evals[i, j] for i in range(n) for j in range(k) if active[i, j]]
    if vals:
        assert m.mean_evaluation == pytest.approx(np.mean(vals))
        assert m.coverage == pytest.approx(np.mean(np.array(vals) >= 0.5))
    both = [(observer[i, j], observer[i + 1, j]) for i in range(n - 1) for j in range(k)
            if active[i, j] and active[i + 1, j]]
    assert m.handoffs == sum(a >= 0 and b >= 0 and a != b for a, b in both)
    assert m.losses == sum(a >= 0 > b for a, b in both)
    assert m.acquisitions == sum(b >= 0 > a for a, b in both)


def test_metrics_json_reports_estimation_errors():
    # perfect perception: every error is exactly 0; a believed pose 0.3 m off in x for
    # every robot-sample gives a robot position RMSE of 0.3 m (hand value)
    import dataclasses

    from frontview import compute_metrics, load_scenario, simulate

    trace = simulate(load_scenario("paper-fig4"), seed=0)
    exact = compute_metrics(trace)
    assert exact.robot_position_rmse == 0.0 and exact.target_position_rmse == 0.0
    shifted = trace.robots[..., :3].copy()
    shifted[..., 0] += 0.3
    off = compute_metrics(dataclasses.replace(trace, robots_estimated=shifted))
    assert off.robot_position_rmse == pytest.approx(0.3)
    assert off.to_dict()["robot_position_rmse"] == pytest.approx(0.3)
