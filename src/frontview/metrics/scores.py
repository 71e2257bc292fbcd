"""Summary numbers of a simulation, as written to ``metrics.json``.

Every metric is computed from a :class:`frontview.sim.Trace` over its samples
(T samples, M robots, K targets); robots are numbered from 0 in the per-robot
lists (camera 1 is entry 0).

Targets that come and go (a world with traffic) are counted only while they
are present (:attr:`frontview.sim.Trace.active`): every per-target quantity
below (evaluation, coverage, handoffs, acquisitions, losses, the lifetime's
coverage) is taken over the *present target-samples*, and a change of
observer counts only between two consecutive samples at which the target is
present in both (entering or leaving S is neither an acquisition nor a loss).
For the lifetime, a sample with no target present counts as covered.
``n_targets`` counts every target that appears. Without traffic every target
is present at every sample and nothing changes.

``mean_evaluation``
    Mean of ``target_eval`` over all (present) target-samples: the paper's
    objective, "the mean value of the evaluation function over time"
    (Section II), with an unobserved target counting 0.
``coverage``
    Share of (present) target-samples with ``target_eval >= threshold``.
``first_good_view_mean``, ``first_good_view_share``
    Time to the first good view: per target, the time from its entry (its
    first present sample; the first sample for a target there from the
    start) to the first sample at which it is present with ``target_eval >=
    threshold`` (:func:`first_good_view`). The mean is over the targets that
    got such a view (None if none did); the share is the fraction of targets
    that did.
``targets_present_mean``
    Mean over samples of the number of targets present.
``robot_position_rmse``, ``robot_heading_rmse``, ``target_position_rmse``, ``target_facing_rmse``
    Estimation errors of the perception in the loop (0 with perfect perception;
    see the functions of the same names); None where nothing was estimated.
``bound``, ``efficiency``
    The reference bound (what a team that moves instantly would get with the
    policy's own groups: :func:`frontview.metrics.bound.reference_bound`) and
    ``mean_evaluation / bound`` (None without a bound).
``handoffs_per_target_minute``, ``camera_changes_per_target_minute``
    Handoffs, and the summed changes of the number of cameras used between
    planning steps, per target per minute of presence
    (:func:`frontview.metrics.bound.churn`).
``handoff_causes``
    The handoffs by what happened to the target's group: its robot's battery
    emptied, the group moved whole to another robot, the target joined another
    group, split off its group, or was regrouped otherwise
    (:func:`frontview.metrics.bound.handoff_causes`).
``gospa_mean``, ``identity_switches``, ``identity_switches_per_target``, ``track_purity``,
``time_to_track_mean``, ``time_to_track_share``, ``tracks_confirmed_mean``
    With a tracker (None without one): mean GOSPA, identity switches (in all
    and per target that appeared), track purity, the mean time from a
    target's entry to its first confirmed track (over the targets that got
    one) and the share that did, and the mean number of confirmed tracks
    (:mod:`frontview.metrics.tracking`).
``cameras_used_mean``
    Mean over samples of the number of robots observing at least one target.
``handoffs``
    Number of times a target's observer changes from one robot to another
    between consecutive samples (a target lost and later re-acquired does not
    count; see ``acquisitions`` and ``losses``).
``acquisitions``, ``losses``
    Changes from unobserved to observed, and from observed to unobserved.
``distance``, ``energy``
    Per robot: path length (m) and energy used (J) at the end of the run.
``energy_max_share``
    The largest robot's share of all energy used (1/M when the work is spread
    perfectly, 1 when one robot does everything; 0 if nothing was used).
``lifetime``, ``lifetime_censored``
    Team lifetime (s from the first sample): how long the team keeps the
    coverage at or above ``lifetime_level``. With ``c(t)`` the share of targets
    evaluated at or above ``threshold`` at sample ``t`` and ``c_W(t)`` its mean
    over the samples in the centred window ``[t - W/2, t + W/2]`` (``W =
    lifetime_window``, cut at the ends of the run), the lifetime is the last
    sample time at which ``c_W >= lifetime_level``: from then on the windowed
    coverage stays below the level until the end. The window keeps brief dips
    (a handoff, a robot manoeuvring) from ending the lifetime, and centring it
    dates a lasting drop where it happens. ``lifetime_censored`` is True when
    the windowed coverage is still at or above the level at the last sample:
    the team outlived the run and ``lifetime`` is the run's duration, a lower
    bound. A team that never reaches the level has lifetime 0 (not censored).
    See :func:`team_lifetime`.
``lifetime_level``, ``lifetime_window``
    The level (share of targets, in (0, 1]) and window (s) used.
``first_depletion``
    Time (s from the first sample) at which the first battery was empty;
    None if none ran out.
``depleted``
    Number of robots whose battery is empty at the end.
``faults``
    With a scenario's ``faults`` section: per fault, the targets it took a
    camera off and the time (s, and planning steps) until every one of them
    was evaluated at or above ``threshold`` again
    (:func:`frontview.metrics.faults.fault_recovery`); None without faults.
``personal_space``, ``min_target_distance``
    The run's personal space ``s`` (m; 0: off, from the trace's meta) and the
    least distance (m) between a live robot's centre and a present target's
    centre over the recorded samples, true positions (None when no robot and
    target were ever there together). With ``s > 0`` the simulator keeps it
    at or above ``s`` under the assumptions of :mod:`frontview.sim.keep_clear`.
``breach_robots``, ``breach_seconds``
    With ``s > 0``: how many robots came closer than ``s`` to a present
    target, and the robot-seconds they spent there
    (:func:`clearance_breaches`); None with personal space off. Where the
    guarantee's assumptions fail (a crowd closing round a robot) these say how
    far the run broke it, where ``min_target_distance`` says only how deep.
``threshold``, ``duration``, ``n_robots``, ``n_targets``
    Echoed for reference.

Estimation errors (perception, :mod:`frontview.perception`) are separate
functions of the trace, each 0 with perfect perception:

:func:`robot_position_rmse`, :func:`robot_heading_rmse`
    Root mean square, over all robot-samples, of the distance (m) between a
    robot's estimated and true position (``robots_estimated`` against
    ``robots``), and of the wrapped heading error (rad).
:func:`target_position_rmse`, :func:`target_facing_rmse`
    Likewise for the target estimates (``targets_estimated`` against
    ``targets``), over the target-samples taken at planning steps (the
    samples whose time is in ``plan_times``) at which the target is present:
    that is when the estimate is made, and between planning steps it is held,
    so comparing it with the moving truth there would measure the hold, not
    the estimator. An estimator predicting ahead (``lead_time``) is compared
    with the truth at the planning step too. NaN when no such sample was
    recorded.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..errors import ParameterError
from ..sim.trace import Trace
from .tracking import tracking_scores

__all__ = [
    "LIFETIME_LEVEL",
    "LIFETIME_WINDOW",
    "ClearanceBreaches",
    "Lifetime",
    "Metrics",
    "clearance_breaches",
    "compute_metrics",
    "first_good_view",
    "min_target_distance",
    "robot_heading_rmse",
    "robot_position_rmse",
    "target_facing_rmse",
    "target_position_rmse",
    "team_lifetime",
    "windowed_coverage",
]

LIFETIME_LEVEL = 0.5
"""Default coverage level of the team lifetime (half of the targets well observed)."""
LIFETIME_WINDOW = 10.0
"""Default window of the team lifetime, s."""


@dataclass(frozen=True, kw_only=True)
class Metrics:
    """The metrics of one run; see the module docstring for each field."""

    mean_evaluation: float
    coverage: float
    cameras_used_mean: float
    handoffs: int
    acquisitions: int
    losses: int
    distance: tuple[float, ...]
    energy: tuple[float, ...]
    energy_max_share: float
    lifetime: float
    lifetime_censored: bool
    lifetime_level: float
    lifetime_window: float
    first_depletion: float | None
    depleted: int
    threshold: float
    duration: float
    n_robots: int
    n_targets: int
    first_good_view_mean: float | None = None
    first_good_view_share: float = 0.0
    targets_present_mean: float = 0.0
    robot_position_rmse: float | None = None
    robot_heading_rmse: float | None = None
    target_position_rmse: float | None = None
    target_facing_rmse: float | None = None
    gospa_mean: float | None = None
    identity_switches: int | None = None
    identity_switches_per_target: float | None = None
    track_purity: float | None = None
    time_to_track_mean: float | None = None
    time_to_track_share: float | None = None
    tracks_confirmed_mean: float | None = None
    bound: float | None = None
    efficiency: float | None = None
    handoffs_per_target_minute: float = 0.0
    camera_changes_per_target_minute: float = 0.0
    handoff_causes: dict[str, int] | None = None
    faults: tuple[dict[str, Any], ...] | None = None
    personal_space: float = 0.0
    min_target_distance: float | None = None
    breach_robots: int | None = None
    breach_seconds: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (tuples become lists)."""
        out = asdict(self)
        out["distance"] = list(self.distance)
        out["energy"] = list(self.energy)
        out["faults"] = None if self.faults is None else [dict(f) for f in self.faults]
        out["handoff_causes"] = None if self.handoff_causes is None else dict(
            self.handoff_causes)
        return out

    def __repr__(self) -> str:
        return (
            f"Metrics(mean_evaluation={self.mean_evaluation:.4g}, coverage={self.coverage:.4g}, "
            f"cameras_used_mean={self.cameras_used_mean:.4g}, handoffs={self.handoffs}, "
            f"energy_max_share={self.energy_max_share:.4g}, "
            f"lifetime={self.lifetime:.4g}{'+' if self.lifetime_censored else ''})"
        )


@dataclass(frozen=True)
class Lifetime:
    """The team lifetime of a run (see the module docstring).

    Attributes
    ----------
    time : float
        Lifetime, s from the first sample.
    censored : bool
        True when the team still met the level at the end of the run.
    level : float
    window : float
    windowed : ndarray, shape (T,)
        The windowed coverage ``c_W`` at every sample.
    """

    time: float
    censored: bool
    level: float
    window: float
    windowed: FloatArray


def _check_fraction(name: str, value: float, *, low_open: bool) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise ParameterError(f"{name} must be a number, got {value!r}")
    if (value <= 0 if low_open else value < 0) or value > 1:
        raise ParameterError(f"{name} must be in {'(0' if low_open else '[0'}, 1], got {value!r}")
    return float(value)


def windowed_coverage(
    t: FloatArray, coverage: FloatArray, *, window: float
) -> FloatArray:
    """Mean of ``coverage`` over the samples within ``window / 2`` of each sample time.

    Parameters
    ----------
    t : ndarray, shape (T,)
        Non-decreasing sample times, s.
    coverage : ndarray, shape (T,)
        Instantaneous coverage at each sample.
    window : float
        Window length, s (>= 0; 0 keeps each sample alone).

    Examples
    --------
    A drop from full coverage to none at t = 4 s, 2 s window:

    >>> windowed_coverage(np.arange(8.0), np.array([1, 1, 1, 1, 0, 0, 0, 0.0]), window=2.0)
    array([1.        , 1.        , 1.        , 0.66666667, 0.33333333,
           0.        , 0.        , 0.        ])
    """
    if not (isinstance(window, (int, float)) and math.isfinite(window) and window >= 0):
        raise ParameterError(f"window must be a number >= 0, got {window!r}")
    t = np.asarray(t, dtype=np.float64)
    c = np.asarray(coverage, dtype=np.float64)
    lo = np.searchsorted(t, t - 0.5 * window - 1e-9, side="left")
    hi = np.searchsorted(t, t + 0.5 * window + 1e-9, side="right")
    total = np.concatenate([[0.0], np.cumsum(c)])
    return np.asarray((total[hi] - total[lo]) / (hi - lo), dtype=np.float64)


def team_lifetime(
    trace: Trace,
    *,
    level: float = LIFETIME_LEVEL,
    window: float = LIFETIME_WINDOW,
    threshold: float | None = None,
) -> Lifetime:
    """How long the team keeps the windowed coverage at or above ``level``.

    Parameters
    ----------
    trace : Trace
    level : float, optional
        Share of targets that must be covered, in (0, 1]; default 0.5.
    window : float, optional
        Centred averaging window, s (>= 0); default 10.
    threshold : float, optional
        Evaluation counted as covered; default the trace's planner threshold.

    Returns
    -------
    Lifetime

    Raises
    ------
    ValueError
        For a level outside (0, 1] or a negative window.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> life = team_lifetime(_example_trace())
    >>> life.time, life.censored
    (0.1, True)
    >>> team_lifetime(_example_trace(), level=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: lifetime level must be in (0, 1], got 0.0
    """
    lvl = _check_fraction("lifetime level", level, low_open=True)
    thr = trace.threshold if threshold is None else float(threshold)
    ev = trace.target_eval
    present = trace.present
    n_present = present.sum(axis=1)
    hits = ((ev >= thr) & present).sum(axis=1)
    # share of the targets present; with none present there is nothing to miss
    cov = np.where(n_present > 0, hits / np.maximum(n_present, 1), 1.0)
    smooth = windowed_coverage(trace.t, cov, window=window)
    ok = np.flatnonzero(smooth >= lvl)
    if ok.size == 0:
        return Lifetime(0.0, False, lvl, float(window), smooth)
    last = int(ok[-1])
    return Lifetime(float(trace.t[last] - trace.t[0]), last == len(trace) - 1, lvl,
                    float(window), smooth)


def first_good_view(trace: Trace, *, threshold: float | None = None) -> FloatArray:
    """Per target, the time from its entry to its first good view, s (NaN: never).

    A target enters at its first present sample (:attr:`Trace.active`); its
    first good view is the first sample at which it is present and
    ``target_eval >= threshold``.

    Parameters
    ----------
    trace : Trace
    threshold : float, optional
        Default the trace's planner threshold.

    Returns
    -------
    ndarray, shape (K,)

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> first_good_view(_example_trace())
    array([0.])
    """
    thr = trace.threshold if threshold is None else float(threshold)
    present = trace.present
    good = present & (trace.target_eval >= thr)
    k = trace.n_targets
    out = np.full(k, np.nan)
    if len(trace) == 0 or k == 0:
        return out
    entered = present.any(axis=0)
    viewed = good.any(axis=0)
    t_in = trace.t[np.argmax(present, axis=0)]
    t_good = trace.t[np.argmax(good, axis=0)]
    ok = entered & viewed
    out[ok] = t_good[ok] - t_in[ok]
    return out


def compute_metrics(
    trace: Trace,
    *,
    threshold: float | None = None,
    lifetime_level: float = LIFETIME_LEVEL,
    lifetime_window: float = LIFETIME_WINDOW,
) -> Metrics:
    """The :class:`Metrics` of ``trace``.

    Parameters
    ----------
    trace : Trace
    threshold : float, optional
        Evaluation counted as covered; default the trace's planner threshold.
    lifetime_level : float, optional
        Coverage level of the team lifetime, in (0, 1]; default 0.5.
    lifetime_window : float, optional
        Window of the team lifetime, s; default 10.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> compute_metrics(_example_trace())
    Metrics(mean_evaluation=1, coverage=1, cameras_used_mean=1, handoffs=0, energy_max_share=0,
            lifetime=0.1+)
    """
    thr = trace.threshold if threshold is None else float(threshold)
    life = team_lifetime(trace, level=lifetime_level, window=lifetime_window, threshold=thr)
    dead = ~trace.available
    if len(trace) and dead.any():
        first_depletion: float | None = float(trace.t[np.argmax(dead.any(axis=1))] - trace.t[0])
    else:
        first_depletion = None
    present = trace.present
    ev = trace.target_eval[present]  # only the present target-samples count
    obs = trace.observer
    m = trace.n_robots
    counts = np.zeros((len(trace), m + 1), dtype=np.int64)  # column m collects the -1s
    np.add.at(counts, (np.arange(len(trace))[:, None], np.where(obs >= 0, obs, m)), 1)
    cameras = (counts[:, :m] > 0).sum(axis=1)
    before, after = obs[:-1], obs[1:]
    both = present[:-1] & present[1:]  # entering or leaving S is no change of observer
    handoffs = int((both & (before >= 0) & (after >= 0) & (before != after)).sum())
    acquisitions = int((both & (before < 0) & (after >= 0)).sum())
    losses = int((both & (before >= 0) & (after < 0)).sum())
    fgv = first_good_view(trace, threshold=thr)
    got = ~np.isnan(fgv)
    energy = trace.energy[-1] if len(trace) else np.zeros(m)
    distance = trace.distance[-1] if len(trace) else np.zeros(m)
    total = float(energy.sum())
    return Metrics(
        mean_evaluation=float(ev.mean()) if ev.size else 0.0,
        coverage=float((ev >= thr).mean()) if ev.size else 0.0,
        cameras_used_mean=float(cameras.mean()) if cameras.size else 0.0,
        handoffs=handoffs,
        acquisitions=acquisitions,
        losses=losses,
        distance=tuple(float(d) for d in distance),
        energy=tuple(float(e) for e in energy),
        energy_max_share=float(energy.max() / total) if total > 0 else 0.0,
        lifetime=life.time,
        lifetime_censored=life.censored,
        lifetime_level=life.level,
        lifetime_window=life.window,
        first_depletion=first_depletion,
        depleted=int(dead[-1].sum()) if len(trace) else 0,
        threshold=thr,
        duration=float(trace.t[-1] - trace.t[0]) if len(trace) else 0.0,
        n_robots=m,
        n_targets=trace.n_targets,
        first_good_view_mean=float(fgv[got].mean()) if got.any() else None,
        first_good_view_share=float(got.mean()) if got.size else 0.0,
        targets_present_mean=float(present.sum(axis=1).mean()) if len(trace) else 0.0,
        **_estimation_errors(trace),
        **tracking_scores(trace),
        **_bound_and_churn(trace, float(ev.mean()) if ev.size else 0.0),
        faults=_faults(trace, thr),
        personal_space=float(trace.meta.get("personal_space", 0.0) or 0.0),
        **_clearance(trace),
    )


def min_target_distance(trace: Trace) -> float | None:
    """Least distance, m, between a live robot and a present target over the samples.

    True positions; robots with an empty battery and absent targets do not
    count. None when no live robot and present target share a sample.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> tr = _example_trace()
    >>> d = min_target_distance(tr)
    >>> bool(d == np.hypot(*(tr.robots[:, :, None, :2] - tr.targets[:, None, :, :2]).transpose(
    ...     3, 0, 1, 2)).min())
    True
    """
    return _least(_nearest_target(trace))


def _least(gap: FloatArray | None) -> float | None:
    if gap is None or not np.isfinite(gap).any():
        return None
    return float(gap.min())


@dataclass(frozen=True)
class ClearanceBreaches:
    """Result of :func:`clearance_breaches`: how far a run broke its personal space.

    Attributes
    ----------
    robots : int
        Robots that were ever closer than the clearance to a present target.
    onsets : int
        Times a robot came inside the clearance (each entry counts once, however
        long it stays).
    seconds : float
        Robot-seconds spent inside it (each sample weighs the time to the next).
    """

    robots: int
    onsets: int
    seconds: float


def clearance_breaches(trace: Trace, space: float | None = None, *,
                       gap: FloatArray | None = None) -> ClearanceBreaches | None:
    """Where live robots came closer than ``space`` to a present target (true positions).

    Parameters
    ----------
    trace : Trace
    space : float, optional
        The clearance, m (> 0); default the run's personal space (its meta).
    gap : ndarray, shape (T, M), optional
        Each robot's distance to the nearest present target, when already computed.

    Returns
    -------
    ClearanceBreaches or None
        None when the clearance is 0 (personal space off).

    Examples
    --------
    A robot standing 2 m in front of a target breaks a 2.5 m clearance for the one
    sample interval of the trace (0.1 s), and keeps a 2 m one:

    >>> from frontview.sim.trace import _example_trace
    >>> clearance_breaches(_example_trace(), 2.5)
    ClearanceBreaches(robots=1, onsets=1, seconds=0.1)
    >>> clearance_breaches(_example_trace(), 2.0)
    ClearanceBreaches(robots=0, onsets=0, seconds=0.0)
    >>> clearance_breaches(_example_trace()) is None  # no personal space in its meta
    True
    """
    if space is None:
        space = float(trace.meta.get("personal_space", 0.0) or 0.0)
    space = float(space)
    if not math.isfinite(space) or space < 0.0:
        raise ParameterError(f"clearance_breaches space must be a finite number >= 0, got "
                             f"{space!r}")
    if space == 0.0:
        return None
    if gap is None:
        gap = _nearest_target(trace)
    if gap is None:
        return ClearanceBreaches(0, 0, 0.0)
    inside = gap < space
    weight = np.diff(trace.t, append=trace.t[-1])
    entered = inside & ~np.vstack([np.zeros((1, inside.shape[1]), dtype=bool), inside[:-1]])
    return ClearanceBreaches(int(inside.any(axis=0).sum()), int(entered.sum()),
                             round(float((inside * weight[:, None]).sum()), 9))


_CHUNK = 2_000_000  # robot-target pairs per block of samples in _nearest_target


def _nearest_target(trace: Trace) -> FloatArray | None:
    """Each live robot's distance ``(T, M)`` to the nearest present target (inf where
    there is none); None for an empty trace. In blocks of samples, to bound memory."""
    if not len(trace):
        return None
    n, m = trace.available.shape
    out = np.full((n, m), np.inf)
    if not trace.n_targets:
        return out
    step = max(1, _CHUNK // max(m * trace.n_targets, 1))
    for a in range(0, n, step):
        b = min(a + step, n)
        rob, tgt = trace.robots[a:b, :, None, :2], trace.targets[a:b, None, :, :2]
        gap = np.hypot(rob[..., 0] - tgt[..., 0], rob[..., 1] - tgt[..., 1])
        both = trace.available[a:b, :, None] & trace.present[a:b, None, :]
        out[a:b] = np.where(both, gap, np.inf).min(axis=2)
    return out


def _clearance(trace: Trace) -> dict[str, Any]:
    """``min_target_distance`` and the breach counts, from one pass over the distances."""
    gap = _nearest_target(trace)
    found = clearance_breaches(trace, gap=gap)
    return {"min_target_distance": _least(gap),
            "breach_robots": None if found is None else found.robots,
            "breach_seconds": None if found is None else found.seconds}


def _faults(trace: Trace, threshold: float) -> tuple[dict[str, Any], ...] | None:
    from .faults import fault_recovery

    faults = trace.meta.get("faults")
    if not faults:
        return None
    return tuple(fault_recovery(trace, list(faults.get("events", [])), threshold=threshold))


def _bound_and_churn(trace: Trace, mean_evaluation: float) -> dict[str, Any]:
    from .bound import churn, efficiency, handoff_causes, reference_bound

    bound = reference_bound(trace)
    moves = churn(trace)
    return {"bound": bound, "efficiency": efficiency(mean_evaluation, bound),
            "handoffs_per_target_minute": moves.handoffs_per_target_minute,
            "camera_changes_per_target_minute": moves.camera_changes_per_target_minute,
            "handoff_causes": handoff_causes(trace)}


def _estimation_errors(trace: Trace) -> dict[str, Any]:
    return {name: _finite_or_none(fn(trace)) for name, fn in _ESTIMATION_ERRORS.items()}


def _finite_or_none(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def _wrap(angle: FloatArray) -> FloatArray:
    return np.remainder(angle + math.pi, 2.0 * math.pi) - math.pi


def _rms(values: FloatArray) -> float:
    return float(np.sqrt(np.mean(values**2))) if values.size else math.nan


def _planning_samples(trace: Trace) -> np.ndarray:
    """``(T,)`` bool: samples taken at a planning step (time in ``plan_times``)."""
    t = np.asarray(trace.t, dtype=np.float64)
    plans = np.sort(np.asarray(trace.plan_times, dtype=np.float64))
    if plans.size == 0 or t.size == 0:
        return np.zeros(t.size, dtype=bool)
    pos = np.searchsorted(plans, t)
    lo = plans[np.clip(pos - 1, 0, plans.size - 1)]
    hi = plans[np.clip(pos, 0, plans.size - 1)]
    gap = np.minimum(np.abs(t - lo), np.abs(t - hi))
    return gap <= 1e-9 * np.maximum(1.0, np.abs(t))  # times are multiples of dt, not exact


def robot_position_rmse(trace: Trace) -> float:
    """RMS distance between estimated and true robot positions, m (see the module docstring).

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> robot_position_rmse(_example_trace())
    0.0
    """
    err = np.asarray(trace.robots_estimated)[..., :2] - trace.robots[..., :2]
    return _rms(np.hypot(err[..., 0], err[..., 1]).reshape(-1))


def robot_heading_rmse(trace: Trace) -> float:
    """RMS wrapped heading error of the robots' estimates, rad (see the module docstring).

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> robot_heading_rmse(_example_trace())
    0.0
    """
    err = _wrap(np.asarray(trace.robots_estimated)[..., 2] - trace.robots[..., 2])
    return _rms(err.reshape(-1))


def _target_errors(trace: Trace) -> tuple[FloatArray, FloatArray]:
    rows = _planning_samples(trace)
    est = np.asarray(trace.targets_estimated)[rows]
    true = np.asarray(trace.targets)[rows]
    ok = trace.present[rows] & np.isfinite(est).all(axis=-1)
    d = est[ok] - true[ok]
    return np.hypot(d[:, 0], d[:, 1]), _wrap(d[:, 2])


def target_position_rmse(trace: Trace) -> float:
    """RMS distance between estimated and true target positions at planning steps, m.

    See the module docstring; NaN if no planning step was recorded.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> target_position_rmse(_example_trace())
    0.0
    """
    return _rms(_target_errors(trace)[0])


def target_facing_rmse(trace: Trace) -> float:
    """RMS wrapped facing error of the target estimates at planning steps, rad.

    See the module docstring; NaN if no planning step was recorded.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> target_facing_rmse(_example_trace())
    0.0
    """
    return _rms(_target_errors(trace)[1])


_ESTIMATION_ERRORS = {
    "robot_position_rmse": robot_position_rmse,
    "robot_heading_rmse": robot_heading_rmse,
    "target_position_rmse": target_position_rmse,
    "target_facing_rmse": target_facing_rmse,
}
