"""Animations of a trace: GIF through Pillow, MP4 through ffmpeg when it is on PATH.

Each frame shows the targets (grey circles with facing marks, only while
present), each camera in the colour of its path in the trajectory plot (a
square with its number, the path so far as a trail, its field-of-view
wedge at the actual pan, or a pan line when the view spec has no field of
view), each camera's goal (a cross joined to it by a dashed line) and a
dotted line from each observed target to its observer. A run in a world is
drawn over its region, cropped to it; a legend beside the axes names every
mark.

Rendering draws the static parts (world, axes, legend) once and, for every
frame, only the moving artists over a copy of that background (blitting), so
an animation costs a small fraction of a full redraw per frame.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_path
from ..errors import FrontviewError, ParameterError
from ..sim.trace import Trace

__all__ = ["WRITERS", "animate", "available_writers", "frame_indices"]

WRITERS = ("gif", "mp4")


def available_writers() -> list[str]:
    """The formats this machine can write: ``gif`` always, ``mp4`` with ffmpeg on PATH."""
    return ["gif", "mp4"] if shutil.which("ffmpeg") else ["gif"]


def frame_indices(
    trace: Trace, *, max_frames: int = 200, start: float | None = None, stop: float | None = None
) -> np.ndarray:
    """The samples drawn as frames: those in ``[start, stop]`` (s), thinned to ``max_frames``.

    Raises
    ------
    ValueError
        If ``max_frames < 1`` or no sample lies in ``[start, stop]``.

    Examples
    --------
    >>> from frontview.sim.trace import _example_trace
    >>> frame_indices(_example_trace()).tolist(), frame_indices(_example_trace(), start=0.05)
    ([0, 1], array([1]))
    """
    if max_frames < 1:
        raise ParameterError(f"max_frames must be >= 1, got {max_frames}")
    t = np.asarray(trace.t, dtype=float)
    lo = -np.inf if start is None else float(start)
    hi = np.inf if stop is None else float(stop)
    inside = np.flatnonzero((t >= lo - 1e-9) & (t <= hi + 1e-9))
    if inside.size == 0:
        raise ParameterError(f"no sample between start={start} and stop={stop} s "
                         f"(the trace spans {t[0]:g}..{t[-1]:g} s)")
    pick = np.linspace(0, inside.size - 1, min(max_frames, inside.size)).round().astype(int)
    return inside[np.unique(pick)]


def _default_size(xlim: tuple[float, float], ylim: tuple[float, float]) -> tuple[float, float]:
    """Figure inches: a 5.2 in wide map (height from the aspect, 2.5-6.5 in) plus the legend."""
    aspect = (ylim[1] - ylim[0]) / max(xlim[1] - xlim[0], 1e-9)
    height = float(np.clip(5.2 * aspect, 2.5, 6.5))
    return 5.2 * min(1.0, 6.5 / max(5.2 * aspect, 1e-9)) + 2.0, height + 0.6


def _glyph(text: str) -> Any:
    """``text`` as a marker path of unit size (what ``scatter(marker="$1$")`` draws)."""
    from matplotlib.markers import MarkerStyle

    style = MarkerStyle(f"${text}$")
    return style.get_path().transformed(style.get_transform())


def _wedges(rb: np.ndarray, fov: float, reach: float, n: int = 10) -> np.ndarray:
    """Field-of-view polygons, shape (M, n + 2, 2): apex, then the arc at ``reach``."""
    ang = rb[:, 3, None] + np.linspace(-fov / 2, fov / 2, n)[None, :]
    arc = rb[:, None, :2] + reach * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    apex = rb[:, None, :2]
    return np.concatenate([apex, arc, apex], axis=1)


class _Scene:
    """The figure with its static background and the moving artists of every frame."""

    def __init__(self, trace: Trace, *, size: Sequence[float] | None, dpi: int,
                 frames: np.ndarray | None = None) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import LineCollection, PathCollection, PolyCollection
        from matplotlib.figure import Figure
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch
        from matplotlib.transforms import IdentityTransform, ScaledTranslation

        from ._style import (
            ENTRANCE_COLOR,
            EXIT_COLOR,
            camera_colors,
            data_limits,
            draw_world,
            world_limits,
        )

        self.trace = trace
        self.frames = np.arange(len(trace)) if frames is None else np.asarray(frames)
        world = trace.world
        spec = trace.spec
        self.d_opt = float(spec.d_opt)
        fov = getattr(spec, "fov", None)
        self.fov = None if fov is None else float(fov)
        reach = getattr(spec, "max_range", None)
        self.reach = 1.5 * self.d_opt if reach is None else min(float(reach), 3.0 * self.d_opt)
        self.mark = self.d_opt / 4.0
        if world is not None:
            xlim, ylim = world_limits(world, margin=0.06)
        else:
            pts = np.concatenate([trace.targets[..., :2].reshape(-1, 2),
                                  trace.robots[..., :2].reshape(-1, 2),
                                  trace.goals.reshape(-1, 2)])
            xlim, ylim = data_limits(pts, pad=0.5 * self.d_opt)
        width, height = _default_size(xlim, ylim) if size is None else (float(size[0]),
                                                                        float(size[1]))
        if not (width > 0 and height > 0):
            raise ParameterError(f"size must be two positive numbers (inches), got {size!r}")
        fig = Figure(figsize=(width, height), dpi=dpi, layout="constrained")
        self.canvas = FigureCanvasAgg(fig)
        self.fig = fig
        ax = fig.add_subplot()
        self.ax = ax
        if world is not None:
            draw_world(world, ax)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(str(trace.meta.get("name", "simulation")), loc="left", fontsize=10)
        m = trace.n_robots
        self.colors = colors = camera_colors(m)
        # animated artists are left out of the background and drawn frame by frame
        self.trails = [ax.plot([], [], "-", color=colors[i], lw=1.0, alpha=0.55,
                               animated=True)[0] for i in range(m)]
        if self.fov is not None:
            self.views: Any = PolyCollection([], facecolors=[(*c[:3], 0.18) for c in colors],
                                             edgecolors=[(*c[:3], 0.6) for c in colors],
                                             linewidths=0.6, animated=True)
        else:
            self.views = LineCollection([], colors=colors, linewidths=1.4, animated=True)
        ax.add_collection(self.views)
        self.goal_lines = LineCollection([], linewidths=0.8, linestyles="--", animated=True)
        ax.add_collection(self.goal_lines)
        self.goals = ax.scatter([], [], marker="x", s=36, linewidths=1.6, zorder=6,
                                animated=True)
        self.links = LineCollection([], linewidths=1.0, linestyles=":", zorder=4,
                                    animated=True)
        ax.add_collection(self.links)
        self.targets = ax.scatter([], [], s=90, facecolors="white", edgecolors="0.2",
                                  linewidths=1.2, zorder=5, animated=True)
        self.facing = LineCollection([], colors="0.2", linewidths=1.4, zorder=5,
                                     animated=True)
        ax.add_collection(self.facing)
        self.cameras = ax.scatter([], [], marker="s", s=60, facecolors="white",
                                  edgecolors=colors, linewidths=1.8, zorder=7, animated=True)
        # camera numbers as marker paths in one collection: far cheaper per frame than texts
        self.numbers = PathCollection(
            [_glyph(str(i + 1)) for i in range(m)], sizes=[55.0], offsets=np.zeros((m, 2)),
            offset_transform=ax.transData + ScaledTranslation(8 / 72, 8 / 72,
                                                              fig.dpi_scale_trans),
            facecolors=colors, edgecolors="none", zorder=8, animated=True)
        self.numbers.set_transform(IdentityTransform())  # glyphs sized in points, as scatter
        ax.add_collection(self.numbers)
        self.clock = ax.text(1.0, 1.01, "", transform=ax.transAxes, ha="right", va="bottom",
                             fontsize=9, family="monospace", animated=True)
        view = (Patch(facecolor=(0.4, 0.4, 0.4, 0.2), edgecolor="0.4",
                      label=f"field of view ({np.degrees(self.fov):.0f} deg)")
                if self.fov is not None else Line2D([], [], color="0.4", lw=1.4,
                                                    label="pan direction (no FOV limit)"))
        handles = [
            Line2D([], [], ls="none", marker="o", ms=8, mfc="white", mec="0.2", label="object"),
            Line2D([], [], color="0.2", lw=1.4, label="object facing"),
            view,
            Line2D([], [], ls="--", marker="x", color="0.4", label="camera goal"),
            Line2D([], [], ls=":", color="0.4", label="observes"),
        ]
        if world is not None:
            handles += [Line2D([], [], color=ENTRANCE_COLOR, lw=4, label="entrance"),
                        Line2D([], [], color=EXIT_COLOR, lw=4, label="exit")]
        handles += [Line2D([], [], ls="-", marker="s", ms=6, mfc="white", mec=colors[i],
                           mew=1.6, color=colors[i], lw=1.0, label=f"camera {i + 1}")
                    for i in range(m)]
        fig.legend(handles=handles, loc="outside right upper", fontsize=7, frameon=False)
        self.artists = [*self.trails, self.views, self.goal_lines, self.goals, self.links,
                        self.targets, self.facing, self.cameras, self.numbers, self.clock]
        self.canvas.draw()
        self.canvas.draw()  # constrained layout settles on the second pass
        fig.set_layout_engine("none")  # the layout is fixed now; frames only blit over it
        self.background = self.canvas.copy_from_bbox(fig.bbox)

    def frame(self, n: int) -> Any:
        """Draw sample ``n`` over the background; the frame as an RGB PIL image."""
        self.update(n)
        self.canvas.restore_region(self.background)
        for artist in self.artists:
            self.fig.draw_artist(artist)
        from PIL import Image

        w, h = self.canvas.get_width_height(physical=True)
        rgba = Image.frombuffer("RGBA", (w, h), self.canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        return rgba.convert("RGB")

    def update(self, n: int) -> None:
        """Set the moving artists to sample ``n`` (drawing is the caller's)."""
        tr = self.trace
        rb, tg = tr.robots[n], tr.targets[n]
        colors = np.asarray(self.colors)
        present = tr.present[n] & np.isfinite(tg[:, :2]).all(axis=1)
        # trails through the frame samples only: as smooth as the animation, far fewer points
        past = self.frames[: np.searchsorted(self.frames, n, side="right")]
        trail = tr.robots[past]
        for i, line in enumerate(self.trails):
            line.set_data(trail[:, i, 0], trail[:, i, 1])
        if self.fov is not None:
            self.views.set_verts(list(_wedges(rb, self.fov, self.reach)))
        else:
            tips = rb[:, :2] + self.reach * np.column_stack([np.cos(rb[:, 3]), np.sin(rb[:, 3])])
            self.views.set_segments(list(np.stack([rb[:, :2], tips], axis=1)))
        goals = tr.goals[n]
        has = np.isfinite(goals).all(axis=1)
        self.goals.set_offsets(goals[has] if has.any() else np.empty((0, 2)))
        self.goals.set_color(colors[has])
        self.goal_lines.set_segments(list(np.stack([rb[has, :2], goals[has]], axis=1)))
        self.goal_lines.set_color(colors[has])
        seen = present & (tr.observer[n] >= 0)
        who = tr.observer[n][seen]
        self.links.set_segments(list(np.stack([tg[seen, :2], rb[who, :2]], axis=1)))
        self.links.set_color(colors[who])
        pts = tg[present]
        self.targets.set_offsets(pts[:, :2] if len(pts) else np.empty((0, 2)))
        tips = pts[:, :2] + self.mark * np.column_stack([np.cos(pts[:, 2]), np.sin(pts[:, 2])])
        self.facing.set_segments(list(np.stack([pts[:, :2], tips], axis=1)))
        self.cameras.set_offsets(rb[:, :2])
        self.numbers.set_offsets(rb[:, :2])
        self.clock.set_text(f"t = {tr.t[n]:6.2f} s")


def _write_gif(scene: _Scene, frames: np.ndarray, path: Path, fps: int,
               tick: Callable[[], None]) -> None:
    from PIL import Image

    # one palette for every frame, from a strip of a few of them, so colours do not flicker
    sample = [scene.frame(int(n)) for n in frames[np.linspace(0, len(frames) - 1,
                                                              min(4, len(frames))).astype(int)]]
    strip = Image.new("RGB", (sample[0].width, sample[0].height * len(sample)))
    for i, im in enumerate(sample):
        strip.paste(im, (0, i * im.height))
    palette = strip.quantize(colors=255, method=Image.Quantize.MEDIANCUT)

    def paletted() -> Any:  # frames are drawn as the file is written: memory stays flat
        for n in frames:
            yield scene.frame(int(n)).quantize(palette=palette, dither=Image.Dither.NONE)
            tick()

    images = paletted()
    first = next(images)
    first.save(path, format="GIF", save_all=True, append_images=images,
               duration=max(1, round(1000 / fps)), loop=0, optimize=False)


def _write_mp4(scene: _Scene, frames: np.ndarray, path: Path, fps: int,
               tick: Callable[[], None]) -> None:
    w, h = scene.canvas.get_width_height(physical=True)
    w2, h2 = w - w % 2, h - h % 2  # yuv420p needs even sizes
    cmd = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
           "-s", f"{w2}x{h2}", "-r", str(fps), "-i", "-", "-an", "-vcodec", "libx264",
           "-pix_fmt", "yuv420p", "-f", "mp4", str(path)]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    stdin = proc.stdin
    if stdin is None:  # pragma: no cover -- stdin=PIPE always gives one
        raise FrontviewError("could not start ffmpeg")
    try:
        for n in frames:
            stdin.write(scene.frame(int(n)).crop((0, 0, w2, h2)).tobytes())
            tick()
        stdin.close()
    except BrokenPipeError:
        pass
    err = proc.stderr.read().decode(errors="replace") if proc.stderr is not None else ""
    if proc.wait() != 0:
        raise FrontviewError(f"ffmpeg failed writing {path.name}: {err.strip()}")


def animate(
    trace: Trace,
    path: str | os.PathLike[str],
    *,
    fmt: str | None = None,
    fps: int = 15,
    max_frames: int = 200,
    start: float | None = None,
    stop: float | None = None,
    size: Sequence[float] | None = None,
    dpi: int = 100,
    progress: Callable[[float], None] | None = None,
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
    start, stop : float, optional
        The time span drawn, s; default the whole run.
    size : (float, float), optional
        Figure width and height in inches (the legend included); default
        from the world's aspect.
    dpi : int
        Pixels per inch: a frame is ``size * dpi`` pixels.
    progress : callable, optional
        Receives the completed fraction (0..1) after every frame drawn and
        written (frames are encoded as they are drawn, so 1.0 means done).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    FrontviewError
        For an unknown format, or ``mp4`` without ffmpeg.
    ValueError
        For ``fps``, ``max_frames``, ``dpi`` or ``size`` out of range, or an
        empty ``[start, stop]``.
    """
    out = Path(path)
    kind = (fmt or out.suffix.lstrip(".")).lower()
    if kind not in WRITERS:
        raise FrontviewError(f"animation format must be one of {WRITERS}, got {kind!r}")
    if out.suffix.lower() != f".{kind}":
        raise FrontviewError(f"a {kind} animation needs a path ending in .{kind}, got {out.name!r}")
    if kind == "mp4" and "mp4" not in available_writers():
        raise FrontviewError("mp4 animations need ffmpeg on PATH; use --animate gif")
    if fps < 1 or max_frames < 1 or dpi < 10:
        raise ParameterError(f"fps and max_frames must be >= 1 and dpi >= 10, got fps={fps}, "
                         f"max_frames={max_frames}, dpi={dpi}")
    frames = frame_indices(trace, max_frames=max_frames, start=start, stop=stop)
    scene = _Scene(trace, size=size, dpi=dpi, frames=frames)
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(min(done / len(frames), 1.0))

    try:
        with atomic_path(out) as tmp:
            (_write_gif if kind == "gif" else _write_mp4)(scene, frames, tmp, fps, tick)
    finally:
        scene.fig.clear()
    return out
