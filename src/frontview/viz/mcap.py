"""A run as an MCAP log with Foxglove schemas, to open in the Foxglove app.

:func:`export_mcap` writes the topics of :mod:`frontview.viz.foxglove_messages`
(scene, transforms, evaluations, plans) through ``foxglove-sdk``'s MCAP
writer (protobuf for the Foxglove schemas, JSON with a JSON schema for the
evaluations and plans; zstd-compressed chunks), plus an MCAP metadata record
``frontview`` with the scenario name, view spec and threshold. A layout for
the app is in ``docs/foxglove-layout.json``. Needs the ``viz`` extra.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._io import atomic_path
from .foxglove_messages import FoxgloveChannels, require_foxglove, style_for
from .frames import VizError, plan_steps, run_spec, run_threshold, run_world, scene_samples

__all__ = ["McapExport", "McapOptions", "export_mcap"]


@dataclass(frozen=True, kw_only=True)
class McapOptions:
    """How a trace is written to MCAP.

    Attributes
    ----------
    every : int
        Write every n-th sample (the last always); 1 writes all.
    start_ns : int
        The log time of t = 0, ns since the Unix epoch (default 0: message
        times are the simulation times).
    """

    every: int = 1
    start_ns: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.every, int) or self.every < 1:
            raise VizError(f"McapOptions.every must be an int >= 1, got {self.every!r}")
        if not isinstance(self.start_ns, int) or self.start_ns < 0:
            raise VizError(f"McapOptions.start_ns must be an int >= 0, got {self.start_ns!r}")


@dataclass(frozen=True)
class McapExport:
    """What :func:`export_mcap` wrote.

    Attributes
    ----------
    path : Path
    bytes : int
    samples : int
        Samples written (messages on ``/frontview/scene``, ``/tf`` and
        ``/frontview/evaluation`` each).
    plans : int
        Messages on ``/frontview/plan``.
    """

    path: Path
    bytes: int
    samples: int
    plans: int


def export_mcap(
    trace: Any, path: str | os.PathLike[str], *, options: McapOptions | None = None
) -> McapExport:
    """Write ``trace`` to ``path`` as MCAP (atomically: a failed export leaves no file).

    Parameters
    ----------
    trace : Trace
    path : path
    options : McapOptions, optional

    Returns
    -------
    McapExport
    """
    options = McapOptions() if options is None else options
    fg = require_foxglove()
    n = len(trace.t)
    if n == 0:
        raise VizError("the trace has no samples to export")
    rows = list(range(0, n, options.every))
    if rows[-1] != n - 1:
        rows.append(n - 1)
    spec = run_spec(trace)
    threshold = run_threshold(trace)
    plans = plan_steps(trace)
    context = fg.Context()
    target = Path(path)
    with atomic_path(target) as tmp:
        writer = fg.open_mcap(tmp, allow_overwrite=True, context=context)
        try:
            writer.write_metadata("frontview", {
                "name": str(trace.meta.get("name", "")),
                "spec": json.dumps({"d_opt": spec.d_opt, "sigma": spec.sigma,
                                    "facing_offset": spec.facing_offset, "fov": spec.fov,
                                    "max_range": spec.max_range}),
                "threshold": repr(threshold),
                "robots": str(trace.n_robots), "targets": str(trace.n_targets),
                "indexing": "robots and targets from 0; labels say camera i+1",
            })
            channels = FoxgloveChannels(context, style=style_for(trace), threshold=threshold,
                                        start_ns=options.start_ns)
            t0 = float(trace.t[0])
            channels.log_world(run_world(trace), t0)
            pending = list(plans)
            for sample in scene_samples(trace, rows):
                # plans go out before the first sample at or after their time
                while pending and pending[0].t <= sample.t + 1e-9:
                    channels.log_plan(pending.pop(0))
                channels.log_sample(sample)
            for plan in pending:
                channels.log_plan(plan)
        finally:
            writer.close()
    return McapExport(target, target.stat().st_size, len(rows), len(plans))
