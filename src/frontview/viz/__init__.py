"""Seeing a run: a self-contained HTML replay, MCAP logs for Foxglove, and a live stream.

* :mod:`~frontview.viz.frames`: what every viewer draws, read from a trace
  (samples, plans), numpy only.
* :mod:`~frontview.viz.replay`: one HTML file, nothing fetched (core only).
* :mod:`~frontview.viz.mcap`: ``.mcap`` with Foxglove schemas (``frontview[viz]``).
* :mod:`~frontview.viz.live`: the same messages over Foxglove's WebSocket
  protocol while the simulation steps (``frontview[viz]``).

The Foxglove modules import ``foxglove`` only when used, so ``import
frontview.viz`` works with the core dependencies alone.
"""

from __future__ import annotations

from .frames import Group, PlanStep, SceneSample, VizError, plan_steps, scene_samples
from .replay import Replay, ReplayOptions, replay_data, replay_html, write_replay

__all__ = [
    "Group",
    "PlanStep",
    "Replay",
    "ReplayOptions",
    "SceneSample",
    "VizError",
    "plan_steps",
    "replay_data",
    "replay_html",
    "scene_samples",
    "write_replay",
]
