"""A run as one self-contained HTML page: scrub through it in any browser, offline.

:func:`write_replay` writes a single file with every number and the whole
viewer inline (no script, style, font or image is fetched; a Content Security
Policy in the page forbids it), so it opens from disk, from an e-mail or from a
CI artefact. The page shows:

* the region S (walls, obstacles, entrances and exits) when the run had one;
* targets with their facing, robots with heading, pan and field-of-view
  wedge, goals, observer lines and the single-camera optimum, with faint
  trails;
* a time slider with play/pause, speed and single-step, and the keyboard
  (space, left/right, home/end);
* the evaluation of each camera over time with the single-camera best view
  and the threshold; click to seek;
* the plan at the selected time: groups, planned and actual scores,
  released and unavailable robots (read back from the trace, see
  :func:`frontview.viz.frames.plan_steps`);
* a tooltip for every object; wheel to zoom, drag to pan.

Limits. The arrays are stored as little-endian float32 in base64 (about
5.4 bytes a number). A trace is thinned on write to at most
``ReplayOptions.max_samples`` rows (default 2000) and about
``ReplayOptions.max_values`` numbers (default 3,000,000, so a file stays
under about 17 MB), keeping the first and last rows; plans are always kept
in full. The viewer draws a few SVG elements per robot and target: it stays
interactive (a frame in a few milliseconds) up to a few hundred robots and
targets, and the evaluation panel draws one line per camera.
"""

from __future__ import annotations

import base64
import html
import json
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .._io import write_text
from .frames import (
    VizError,
    decimation_indices,
    plan_steps,
    robot_radius,
    run_spec,
    run_threshold,
    run_world,
    scene_bounds,
    trace_array,
)

__all__ = ["Replay", "ReplayOptions", "replay_data", "replay_html", "write_replay"]

#: the placeholder in the template that the data replaces
_DATA_MARK = "/*__FRONTVIEW_REPLAY_DATA__*/null"


@dataclass(frozen=True, kw_only=True)
class ReplayOptions:
    """How a trace is written into a replay page.

    Attributes
    ----------
    max_samples : int
        Most rows kept (>= 2); a longer trace is thinned to every n-th row.
    max_values : int
        Most numbers kept in all, about (rows x numbers per row); bounds the
        file size for large teams (about 5.4 bytes per number).
    title : str or None
        Page title; default the scenario name.
    trails : bool
        Whether the page starts with trails shown (a toggle in the page).
    """

    max_samples: int = 2000
    max_values: int = 3_000_000
    title: str | None = None
    trails: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.max_samples, int) or self.max_samples < 2:
            raise VizError(f"ReplayOptions.max_samples must be an int >= 2, got "
                           f"{self.max_samples!r}")
        if not isinstance(self.max_values, int) or self.max_values < 1000:
            raise VizError(f"ReplayOptions.max_values must be an int >= 1000, got "
                           f"{self.max_values!r}")


@dataclass(frozen=True)
class Replay:
    """What :func:`write_replay` wrote.

    Attributes
    ----------
    path : Path
    bytes : int
        File size.
    samples : int
        Rows written.
    source_samples : int
        Rows of the trace.
    stride : int
        Rows of the trace per row written (1 when nothing was dropped).
    """

    path: Path
    bytes: int
    samples: int
    source_samples: int
    stride: int


def _b64(array: Any, dtype: str) -> str:
    data = np.ascontiguousarray(np.asarray(array), dtype=np.dtype(dtype).newbyteorder("<"))
    return base64.b64encode(data.tobytes()).decode("ascii")


def _per_sample(m: int, k: int) -> int:
    # robots 4, goals 2, camera_eval 1, energy 1, available 1 per robot;
    # targets 3, observer 1, target_eval 1, active 1 per target; 4 shared
    return 9 * m + 6 * k + 4


def replay_data(trace: Any, *, options: ReplayOptions | None = None) -> dict[str, Any]:
    """Everything the replay page reads, as a JSON-able dict (big arrays in base64).

    Parameters
    ----------
    trace : Trace
    options : ReplayOptions, optional

    Returns
    -------
    dict
        ``rows`` are the trace rows kept; ``arrays`` maps a field name to
        ``{"dtype", "shape", "b64"}``.
    """
    options = ReplayOptions() if options is None else options
    t_all = np.asarray(trace.t, dtype=float)
    m, k = trace.n_robots, trace.n_targets
    rows = decimation_indices(len(t_all), _per_sample(m, k), max_samples=options.max_samples,
                              max_values=options.max_values)
    s = rows.size
    world = run_world(trace)
    spec = run_spec(trace)
    meta = trace.meta
    observer = np.asarray(trace.observer)[rows]
    if m >= 2**15:
        raise VizError(f"a replay holds at most {2**15 - 1} robots, got {m}")
    arrays = {
        "robots": (np.asarray(trace.robots)[rows], "f4"),
        "targets": (np.asarray(trace.targets)[rows], "f4"),
        "goals": (np.asarray(trace.goals)[rows], "f4"),
        "observer": (observer, "i2"),
        "camera_eval": (np.asarray(trace.camera_eval)[rows], "f4"),
        "target_eval": (np.asarray(trace.target_eval)[rows], "f4"),
        "single_camera_best": (trace_array(trace, "single_camera_best")[rows], "f4"),
        "single_camera_goal": (trace_array(trace, "single_camera_goal")[rows], "f4"),
        "energy": (np.asarray(trace.energy)[rows], "f4"),
        "available": (np.asarray(trace.available)[rows], "u1"),
        "active": (trace.present[rows], "u1"),
    }
    stride = int(rows[1] - rows[0]) if s > 1 else 1
    return {
        "format": "frontview-replay/1",
        "name": str(meta.get("name") or "run"),
        "title": options.title or str(meta.get("name") or "frontview run"),
        "description": str(meta.get("description") or ""),
        "robots": m,
        "targets": k,
        "t": [float(v) for v in t_all[rows]],
        "rows": [int(r) for r in rows],
        "source_samples": len(t_all),
        "stride": stride,
        "limits": {"max_samples": options.max_samples, "max_values": options.max_values},
        "spec": {"d_opt": spec.d_opt, "sigma": spec.sigma, "fov": spec.fov,
                 "max_range": spec.max_range},
        "threshold": run_threshold(trace),
        "radius": robot_radius(trace),
        "bounds": list(scene_bounds(trace, world)),
        "world": None if world is None else world.to_mapping(),
        "plan_times": [float(v) for v in np.asarray(trace.plan_times, dtype=float)],
        "plans": [p.to_dict() for p in plan_steps(trace)],
        "trails": bool(options.trails),
        "arrays": {name: {"dtype": dt, "shape": list(a.shape), "b64": _b64(a, dt)}
                   for name, (a, dt) in arrays.items()},
    }


def _template() -> str:
    return resources.files(__package__).joinpath("replay.html").read_text(encoding="utf-8")


def replay_html(trace: Any, *, options: ReplayOptions | None = None) -> str:
    """The replay page of ``trace`` as one HTML string (see the module docstring)."""
    data = replay_data(trace, options=options)
    # NaN never reaches JSON (arrays are binary); "</" is escaped so no string closes the script
    text = json.dumps(data, allow_nan=False, separators=(",", ":")).replace("</", "<\\/")
    page = _template()
    if _DATA_MARK not in page:  # pragma: no cover - a broken package
        raise VizError("the replay template lacks its data placeholder")
    page = page.replace("__FRONTVIEW_TITLE__", html.escape(data["title"]))
    return page.replace(_DATA_MARK, text)


def write_replay(
    trace: Any, path: str | os.PathLike[str], *, options: ReplayOptions | None = None
) -> Replay:
    """Write the replay page of ``trace`` to ``path``, atomically.

    Parameters
    ----------
    trace : Trace
    path : path
        The ``.html`` file to write.
    options : ReplayOptions, optional

    Returns
    -------
    Replay

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from frontview.sim.trace import _example_trace
    >>> trace = _example_trace()
    >>> trace.meta["spec"] = {"d_opt": 2.0, "sigma": 0.4}
    >>> with tempfile.TemporaryDirectory() as d:
    ...     out = write_replay(trace, pathlib.Path(d) / "replay.html")
    ...     (out.samples, out.stride, out.bytes > 10_000)
    (2, 1, True)
    """
    options = ReplayOptions() if options is None else options
    page = replay_html(trace, options=options)
    target = Path(path)
    write_text(target, page)
    n = len(trace.t)
    rows = decimation_indices(n, _per_sample(trace.n_robots, trace.n_targets),
                              max_samples=options.max_samples, max_values=options.max_values)
    stride = int(rows[1] - rows[0]) if rows.size > 1 else 1
    return Replay(target, target.stat().st_size, int(rows.size), n, stride)
