"""How fast the team recovers from faults: :func:`fault_recovery`, from the trace.

For every fault that takes a camera off its targets (``breakdown``,
``camera``, ``blind``), the *affected* targets are those the robot observed
at the last sample before the fault. The team has recovered when every
affected target still present is evaluated at or above the threshold again
(by whichever robot): the recovery time is from the fault to that sample, and
is also given in planning steps ``dT``. A fault whose targets never recover
by the end of the run has ``recovered: False`` and no time.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..sim.trace import Trace

__all__ = ["fault_recovery"]


def fault_recovery(trace: Trace, events: list[dict[str, Any]], *,
                   threshold: float | None = None) -> list[dict[str, Any]]:
    """One record per event: kind, robot, time, affected targets, recovery time.

    Parameters
    ----------
    trace : Trace
    events : list of dict
        ``{"kind", "robot", "at", ...}`` (the run's ``meta["faults"]["events"]``).
    threshold : float, optional
        Default the trace's.

    Returns
    -------
    list of dict
        ``kind``, ``robot``, ``at``, ``targets`` (affected, 0-based),
        ``recovered`` (bool), ``recovery_s`` and ``recovery_steps`` (None when
        not recovered or nothing was affected; 0 when nothing was affected).
    """
    thr = trace.threshold if threshold is None else float(threshold)
    plan_dt = float(trace.meta.get("plan_dt", 0.5))
    t = np.asarray(trace.t)
    present = trace.present
    good = np.nan_to_num(np.asarray(trace.target_eval), nan=0.0) >= thr
    out: list[dict[str, Any]] = []
    for e in events:
        record: dict[str, Any] = {"kind": e["kind"], "robot": int(e["robot"]),
                                  "at": float(e["at"])}
        if e["kind"] == "drift":
            continue
        before = np.flatnonzero(t < e["at"])
        start = int(np.searchsorted(t, e["at"]))
        affected = (np.flatnonzero(trace.observer[before[-1]] == e["robot"])
                    if before.size else np.zeros(0, dtype=np.int64))
        record["targets"] = affected.tolist()
        if affected.size == 0:
            record.update(recovered=True, recovery_s=0.0, recovery_steps=0)
            out.append(record)
            continue
        ok = (good[:, affected] | ~present[:, affected]).all(axis=1)
        later = np.flatnonzero(ok[start:])
        if later.size == 0:
            record.update(recovered=False, recovery_s=None, recovery_steps=None)
        else:
            dt = float(t[start + later[0]] - e["at"])
            record.update(recovered=True, recovery_s=dt,
                          recovery_steps=math.ceil(dt / plan_dt - 1e-9))
        out.append(record)
    return out
