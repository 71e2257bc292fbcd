"""Animations of a trace: GIF through Pillow, MP4 through ffmpeg when it is on PATH.

Each frame shows the targets (circles with facing marks), the cameras
(squares with their pan direction), each camera's goal (a cross) and a dotted
line from each observed target to its observer. Cameras are labelled from 1.
A run in a world is drawn over its region (walls, obstacles, doorways), and
targets appear only while they are present.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_path
from ..errors import FrontviewError
from ..sim.trace import Trace

__all__ = ["WRITERS", "animate", "available_writers"]

WRITERS = ("gif", "mp4")


def available_writers() -> list[str]:
    """The formats this machine can write: ``gif`` always, ``mp4`` with ffmpeg on PATH."""
    return ["gif", "mp4"] if shutil.which("ffmpeg") else ["gif"]


def animate(
    trace: Trace,
    path: str | os.PathLike[str],
    *,
    fmt: str | None = None,
    fps: int = 15,
    max_frames: int = 200,
    dpi: int = 80,
) -> Path:
    """Write an animation of ``trace`` to ``path`` atomically.

    Parameters
    ----------
    trace : Trace
    path : path-like
        Output file; its suffix gives the format unless ``fmt`` is given.
    fmt : {"gif", "mp4"}, optional
    fps : int
        Frames per second of the file.
    max_frames : int
        Samples are thinned evenly to at most this many frames.
    dpi : int

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    FrontviewError
        For an unknown format, or ``mp4`` without ffmpeg.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter

    out = Path(path)
    kind = (fmt or out.suffix.lstrip(".")).lower()
    if kind not in WRITERS:
        raise FrontviewError(f"animation format must be one of {WRITERS}, got {kind!r}")
    if out.suffix.lower() != f".{kind}":
        raise FrontviewError(f"a {kind} animation needs a path ending in .{kind}, got {out.name!r}")
    if kind == "mp4" and "mp4" not in available_writers():
        raise FrontviewError("mp4 animations need ffmpeg on PATH; use --animate gif")
    if fps < 1 or max_frames < 1:
        raise ValueError(f"fps and max_frames must be >= 1, got {fps} and {max_frames}")
    frames = np.unique(np.linspace(0, len(trace) - 1, min(max_frames, len(trace))).astype(int))

    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    world = trace.world
    if world is not None:
        from ..world.drawing import draw_region

        draw_region(world, ax=ax, labels=True)
    pts = np.concatenate([trace.targets[..., :2].reshape(-1, 2),
                          trace.robots[..., :2].reshape(-1, 2)])
    if world is not None:
        pts = np.concatenate([pts, np.asarray(world.bounds).reshape(2, 2)])
    pts = pts[np.isfinite(pts).all(axis=1)]  # absent targets are NaN
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.1 * float((hi - lo).max() or 1.0)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    d_opt = float(trace.meta.get("spec", {}).get("d_opt", 1.0))
    mark = d_opt / 6.0
    (targets,) = ax.plot([], [], "o", ms=14, mfc="none", mec="0.25", mew=1.2)
    (cameras,) = ax.plot([], [], "s", ms=8, mfc="none", mec="tab:blue", mew=1.5)
    (goals,) = ax.plot([], [], "x", ms=6, color="tab:green")
    facing_lines = [ax.plot([], [], "-", color="0.25", lw=1.2)[0] for _ in range(trace.n_targets)]
    pan_lines = [ax.plot([], [], "-", color="tab:blue", lw=1.0)[0] for _ in range(trace.n_robots)]
    links = [ax.plot([], [], ":", color="tab:orange", lw=1.0)[0] for _ in range(trace.n_targets)]
    labels = [ax.text(0, 0, str(i + 1), fontsize=8, color="tab:blue")
              for i in range(trace.n_robots)]
    clock = ax.set_title("")

    def draw(n: int) -> list[Any]:
        tg, rb = trace.targets[n], trace.robots[n]
        targets.set_data(tg[:, 0], tg[:, 1])
        cameras.set_data(rb[:, 0], rb[:, 1])
        goals.set_data(trace.goals[n, :, 0], trace.goals[n, :, 1])
        for k, line in enumerate(facing_lines):
            line.set_data([tg[k, 0], tg[k, 0] + mark * np.cos(tg[k, 2])],
                          [tg[k, 1], tg[k, 1] + mark * np.sin(tg[k, 2])])
            who = trace.observer[n, k]
            if who >= 0:
                links[k].set_data([tg[k, 0], rb[who, 0]], [tg[k, 1], rb[who, 1]])
            else:
                links[k].set_data([], [])
        for i, line in enumerate(pan_lines):
            line.set_data([rb[i, 0], rb[i, 0] + mark * np.cos(rb[i, 3])],
                          [rb[i, 1], rb[i, 1] + mark * np.sin(rb[i, 3])])
            labels[i].set_position((rb[i, 0] + 0.3 * mark, rb[i, 1] + 0.3 * mark))
        clock.set_text(f"{trace.meta.get('name', 'simulation')}   t = {trace.t[n]:5.2f} s")
        return [targets, cameras, goals, *facing_lines, *pan_lines, *links, *labels, clock]

    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    writer = PillowWriter(fps=fps) if kind == "gif" else FFMpegWriter(fps=fps)
    try:
        with atomic_path(out) as tmp:
            anim.save(str(tmp), writer=writer, dpi=dpi)
    finally:
        plt.close(fig)
    return out
