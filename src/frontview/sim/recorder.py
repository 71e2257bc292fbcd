"""Recording a run of any length, sample by sample: :class:`Recorder`.

The recorder appends one sample at a time into arrays that grow by doubling,
so a run whose length is not known in advance (a live run, an environment
episode) is recorded as cheaply as a batch run, and :meth:`Recorder.trace`
turns any prefix into a :class:`~frontview.sim.Trace`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .trace import Trace

__all__ = ["OPTIONAL_SAMPLE_FIELDS", "SAMPLE_FIELDS", "Recorder"]

#: per-sample fields: name -> (shape after the sample axis as a function of (M, K), dtype)
SAMPLE_FIELDS: dict[str, tuple[str, type]] = {
    "t": ("", np.float64),
    "robots": ("M4", np.float64),
    "targets": ("K3", np.float64),
    "goals": ("M2", np.float64),
    "observer": ("K", np.int64),
    "camera_eval": ("M", np.float64),
    "target_eval": ("K", np.float64),
    "energy": ("M", np.float64),
    "distance": ("M", np.float64),
    "available": ("M", np.bool_),
    "active": ("K", np.bool_),
    "robots_estimated": ("M3", np.float64),
    "targets_estimated": ("K3", np.float64),
}

#: per-sample fields recorded only when asked for (a run with a tracker); traces
#: without them (perfect perception) keep exactly the arrays they had
OPTIONAL_SAMPLE_FIELDS: dict[str, tuple[str, type]] = {
    "gospa": ("", np.float64),
    "target_track": ("K", np.int64),
    "tracks_confirmed": ("", np.int64),
}


def _shape(code: str, m: int, k: int) -> tuple[int, ...]:
    dims = {"M": m, "K": k}
    if not code:
        return ()
    return (dims[code[0]],) + ((int(code[1:]),) if len(code) > 1 else ())


class Recorder:
    """Appends samples of a team of ``n_robots`` watching ``n_targets``.

    Parameters
    ----------
    n_robots, n_targets : int
    capacity : int, optional
        Samples to allocate at first (grows by doubling); default 64.
    optional : sequence of str, optional
        Names of :data:`OPTIONAL_SAMPLE_FIELDS` to record too (then required in
        every :meth:`append`).

    Examples
    --------
    >>> rec = Recorder(1, 1)
    >>> for t in (0.0, 0.1, 0.2):
    ...     rec.append(t=t, robots=np.zeros((1, 4)), targets=np.zeros((1, 3)),
    ...                goals=np.zeros((1, 2)), observer=np.zeros(1, dtype=int),
    ...                camera_eval=np.ones(1), target_eval=np.ones(1), energy=np.zeros(1),
    ...                distance=np.zeros(1), available=np.ones(1, dtype=bool),
    ...                active=np.ones(1, dtype=bool), robots_estimated=np.zeros((1, 3)),
    ...                targets_estimated=np.zeros((1, 3)))
    >>> rec.plan(0.0)
    >>> from frontview import ViewSpec
    >>> len(rec), rec.trace(upto=2, spec=ViewSpec(2.0, 0.4)).t.tolist()
    (3, [0.0, 0.1])
    """

    def __init__(self, n_robots: int, n_targets: int, *, capacity: int = 64,
                 optional: tuple[str, ...] = ()) -> None:
        self.n_robots, self.n_targets = int(n_robots), int(n_targets)
        self._n = 0
        fields = dict(SAMPLE_FIELDS)
        for name in optional:
            fields[name] = OPTIONAL_SAMPLE_FIELDS[name]
        self._arrays: dict[str, np.ndarray] = {
            name: np.empty((max(capacity, 1), *_shape(code, self.n_robots, self.n_targets)),
                           dtype=dtype)
            for name, (code, dtype) in fields.items()
        }
        self._plan_times: list[float] = []

    def __len__(self) -> int:
        return self._n

    def append(self, **sample: Any) -> None:
        """Add one sample; every name of :data:`SAMPLE_FIELDS` (and the optional ones
        asked for) must be given."""
        n = self._n
        if n == len(self._arrays["t"]):
            self._arrays = {name: np.concatenate([arr, np.empty_like(arr)])
                            for name, arr in self._arrays.items()}
        for name, arr in self._arrays.items():
            arr[n] = sample[name]
        self._n = n + 1

    def plan(self, t: float) -> None:
        """Note a planning step at time ``t``."""
        self._plan_times.append(float(t))

    def arrays(self, upto: int | None = None, *, start: int = 0) -> dict[str, np.ndarray]:
        """Copies of samples ``start`` to ``upto`` (default all) of every field.

        A window (``start``) costs only its own length, so reading each period's
        samples as a run goes is linear in the run's length.
        """
        n = self._n if upto is None else max(0, min(int(upto), self._n))
        lo = max(0, min(int(start), n))
        out = {name: arr[lo:n].copy() for name, arr in self._arrays.items()}
        t_end = out["t"][-1] if n else -np.inf
        out["plan_times"] = np.array([t for t in self._plan_times if t <= t_end])
        return out

    def trace(self, *, upto: int | None = None, **fields: Any) -> Trace:
        """A :class:`Trace` of the first ``upto`` samples; ``fields`` are the trace's others
        (``spec``, ``world``, ``meta``, ...)."""
        return Trace(**self.arrays(upto), **fields)  # type: ignore[arg-type]
