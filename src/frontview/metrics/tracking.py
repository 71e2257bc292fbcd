"""Tracking scores of a run with a tracker: GOSPA, identity switches, purity, time to a track.

They read the trace's per-sample GOSPA (:attr:`frontview.sim.Trace.gospa`) and
the identity of the confirmed track matched to each true target at each
sample (:attr:`frontview.sim.Trace.target_track`, GOSPA's assignment within
its cut-off ``c``); a run without a tracker has neither, and every score is
None there.

``gospa_mean``
    Mean over samples of GOSPA (``alpha = 2``; ``c`` and ``p`` in
    ``trace.meta["tracking"]["gospa"]``). Missed targets and false tracks cost
    ``c^p / 2`` each.
``identity_switches``
    Per target, the number of times the track matched to it changes to a
    different identity between two samples at which it has one (a target
    lost and re-acquired by the same track does not switch; one picked up by
    a new track does): the CLEAR-MOT count.
``track_purity``
    Over all matched (track, sample) pairs, the share whose target is the
    track's most frequent one: 1 when every track stays on one target.
``time_to_track``
    Per target, the time from its entry (first present sample) to the first
    sample at which a confirmed track is matched to it; NaN if none ever is.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import FloatArray
from ..sim.trace import Trace

__all__ = ["identity_switches", "time_to_track", "track_purity", "tracking_scores"]


def _ids(trace: Trace) -> np.ndarray | None:
    return None if trace.target_track is None else np.asarray(trace.target_track, dtype=np.int64)


def identity_switches(trace: Trace) -> np.ndarray:
    """Identity switches of each target ``(K,)`` (see the module docstring).

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> import dataclasses
    >>> base = _example_trace()
    >>> tt = np.array([[3], [3]])
    >>> identity_switches(dataclasses.replace(base, target_track=tt)).tolist()
    [0]
    """
    tt = _ids(trace)
    if tt is None or tt.size == 0:
        return np.zeros(trace.n_targets, dtype=np.int64)
    valid = tt >= 0
    rows = np.arange(tt.shape[0])[:, None]
    last = np.maximum.accumulate(np.where(valid, rows, -1), axis=0)
    prev = np.vstack([np.full((1, tt.shape[1]), -1), last[:-1]])
    prev_id = np.take_along_axis(tt, np.maximum(prev, 0), axis=0)
    switch = valid & (prev >= 0) & (tt != prev_id)
    return np.asarray(switch.sum(axis=0), dtype=np.int64)


def track_purity(trace: Trace) -> float:
    """Share of matched track-samples on their track's most frequent target (NaN: none)."""
    tt = _ids(trace)
    if tt is None:
        return float("nan")
    k = tt.shape[1]
    ids, target = tt[tt >= 0], np.nonzero(tt >= 0)[1]
    if ids.size == 0:
        return float("nan")
    pairs, counts = np.unique(ids * k + target, return_counts=True)
    track = pairs // k
    starts = np.flatnonzero(np.r_[True, track[1:] != track[:-1]])
    return float(np.maximum.reduceat(counts, starts).sum() / counts.sum())


def time_to_track(trace: Trace) -> FloatArray:
    """Per target, seconds from its entry to its first matched confirmed track (NaN: never)."""
    tt = _ids(trace)
    k = trace.n_targets
    out = np.full(k, np.nan)
    if tt is None or len(trace) == 0 or k == 0:
        return out
    present = trace.present
    tracked = (tt >= 0) & present
    entered, got = present.any(axis=0), tracked.any(axis=0)
    t_in = trace.t[np.argmax(present, axis=0)]
    t_got = trace.t[np.argmax(tracked, axis=0)]
    ok = entered & got
    out[ok] = t_got[ok] - t_in[ok]
    return out


def tracking_scores(trace: Trace) -> dict[str, Any]:
    """The tracking fields of ``metrics.json`` (all None without a tracker)."""
    if trace.target_track is None or trace.gospa is None:
        return {}
    sw = identity_switches(trace)
    appeared = trace.present.any(axis=0)
    ttt = time_to_track(trace)
    got = ~np.isnan(ttt)
    purity = track_purity(trace)
    gospa = np.asarray(trace.gospa, dtype=np.float64)
    conf = trace.tracks_confirmed
    return {
        "gospa_mean": float(np.nanmean(gospa)) if np.isfinite(gospa).any() else None,
        "identity_switches": int(sw.sum()),
        "identity_switches_per_target": (float(sw[appeared].mean()) if appeared.any()
                                         else None),
        "track_purity": purity if np.isfinite(purity) else None,
        "time_to_track_mean": float(ttt[got].mean()) if got.any() else None,
        "time_to_track_share": float(got[appeared].mean()) if appeared.any() else 0.0,
        "tracks_confirmed_mean": None if conf is None else float(np.mean(conf)),
    }
