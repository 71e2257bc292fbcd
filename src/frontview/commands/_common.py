"""Helpers shared by the CLI commands: option types, output folders, progress bars, figures.

Option types (:func:`int_type`, :func:`float_type`, :func:`degrees_type`)
are for argparse's ``type=``: a bad value makes argparse exit with status 2
and ``argument --seed: expected an integer >= 0, got '-1'``, naming the
option and echoing the value exactly as typed (degrees stay degrees).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from ..errors import ParameterError

__all__ = ["FractionProgress", "RunProgress", "add_animation_options", "animation_options",
           "check_out_folder", "degrees_type", "float_type", "int_type", "parse_pose_deg",
           "poses_array", "progress_wanted", "save_figure"]


def parse_pose_deg(text: str) -> tuple[float, float, float]:
    """Parse ``"X,Y,DEG"`` (heading in degrees, as at every CLI edge) to radians.

    Examples
    --------
    >>> parse_pose_deg("0,0,90")
    (0.0, 0.0, 1.5707963267948966)
    """
    parts = text.split(",")
    try:
        x, y, deg = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected X,Y,DEG (three numbers, heading in degrees), got {text!r}"
        ) from None
    if not all(math.isfinite(v) for v in (x, y, deg)):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return x, y, math.radians(deg)


def int_type(*, minimum: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer, at least ``minimum``.

    Examples
    --------
    >>> int_type(minimum=0)("3")
    3
    >>> int_type(minimum=0)("-1")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected an integer >= 0, got '-1'
    """
    want = "an integer" if minimum is None else f"an integer >= {minimum}"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}") from None
        if minimum is not None and value < minimum:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}")
        return value

    parse.__name__ = "integer"  # what argparse calls the type in its own messages
    return parse


def _interval(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    if low is not None and high is not None:
        return f"in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    if low is not None:
        return f"{'>' if low_open else '>='} {low:g}"
    if high is not None:
        return f"{'<' if high_open else '<='} {high:g}"
    return ""


def float_type(
    *, low: float | None = None, high: float | None = None, low_open: bool = False,
    high_open: bool = False, unit: str = "a number",
) -> Callable[[str], float]:
    """An argparse type: a finite number in the given interval (open ends with ``*_open``).

    Examples
    --------
    >>> float_type(low=0, low_open=True)("0.4")
    0.4
    >>> float_type(low=0, high=1, low_open=True, high_open=True)("1.5")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a number in (0, 1), got '1.5'
    """
    where = _interval(low, high, low_open, high_open)
    want = f"{unit} {where}".strip()

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}") from None
        bad = not math.isfinite(value)
        bad |= low is not None and (value <= low if low_open else value < low)
        bad |= high is not None and (value >= high if high_open else value > high)
        if bad:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}")
        return value

    parse.__name__ = "number"
    return parse


def degrees_type(
    *, low: float | None = None, high: float | None = None, low_open: bool = False,
    high_open: bool = False,
) -> Callable[[str], float]:
    """An argparse type: an angle given in degrees, checked and echoed in degrees, as radians.

    Examples
    --------
    >>> round(degrees_type(low=0, high=360, low_open=True)("90"), 6)
    1.570796
    >>> degrees_type(low=0, high=360, low_open=True)("400")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected degrees in (0, 360], got '400'
    """
    check = float_type(low=low, high=high, low_open=low_open, high_open=high_open,
                       unit="degrees")

    def parse(text: str) -> float:
        return math.radians(check(text))

    parse.__name__ = "degrees"
    return parse


def check_out_folder(out: Path, *, option: str = "--out", given: bool = True) -> Path:
    """Check that ``out``'s parent exists, so that only ``out`` itself will be created.

    A folder given on the command line is created if missing, but its
    parents are not: a typo in a path (``--out reslts/run1``) is an error,
    not a new folder tree. A default path (``given=False``) may create its
    parents.

    Raises
    ------
    ValueError
        Naming the option, the value and the missing folder.

    Examples
    --------
    >>> check_out_folder(Path("/no/such/folder/out"))
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: --out /no/such/folder/out: the folder /no/such/folder does ...
    """
    if out.exists() and not out.is_dir():
        raise ParameterError(f"{option} {out}: exists and is not a folder")
    parent = out.parent
    if given and not parent.is_dir():
        raise ParameterError(f"{option} {out}: the folder {parent} does not exist (create it "
                         f"first, or choose another {option})")
    return out


def save_figure(fig: object, path: str | os.PathLike[str], *, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically as PNG, PDF or SVG (from the suffix)."""
    from ..plotting.output import save_figure as save

    return save(fig, path, dpi=dpi)


def poses_array(poses: list[tuple[float, float, float]]) -> np.ndarray:
    """The ``--target`` list as a ``(K, 3)`` array."""
    return np.asarray(poses, dtype=float).reshape(-1, 3)


def progress_wanted(choice: str, stream: TextIO | None = None) -> bool:
    """Whether ``--progress CHOICE`` shows a bar: always, never, or auto (a terminal only)."""
    stream = sys.stderr if stream is None else stream
    return choice == "always" or (choice == "auto" and stream.isatty())


_BAR = ("{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} {unit} "
        "[{elapsed} elapsed, ETA {remaining}]")


class RunProgress:
    """A tqdm bar counting runs, with elapsed time and ETA: call it as ``bar(done, total)``.

    Parameters
    ----------
    stream : text stream
    label : str
    """

    def __init__(self, stream: TextIO, label: str) -> None:
        self.stream, self.label = stream, label
        self.bar: Any = None

    def __call__(self, done: int, total: int) -> None:
        from tqdm import tqdm

        if self.bar is None:
            self.bar = tqdm(total=total, desc=self.label, unit="runs", file=self.stream,
                            bar_format=_BAR, mininterval=0.0, miniters=1, dynamic_ncols=True)
        self.bar.update(done - self.bar.n)
        if done >= total:
            self.bar.close()


class FractionProgress:
    """A tqdm bar of a fraction 0..1 (a simulation, an animation), with ETA.

    Shown once ``delay`` seconds have passed, so short work prints nothing.
    ``frontview run`` can pass one to the simulation and another to
    :func:`frontview.plotting.animation.animate` (``progress=``), so that
    rendering is covered too.
    """

    def __init__(self, stream: TextIO, label: str, *, delay: float = 0.0) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=1000, desc=label, file=stream, delay=delay, mininterval=0.1,
                        bar_format="{desc}: {percentage:3.0f}%|{bar}| "
                                   "[{elapsed} elapsed, ETA {remaining}]",
                        dynamic_ncols=True)

    def __call__(self, fraction: float) -> None:
        target = round(1000 * min(max(fraction, 0.0), 1.0))
        self.bar.update(target - self.bar.n)
        if target >= 1000:
            self.bar.close()

    def close(self) -> None:
        """End the bar (idempotent)."""
        self.bar.close()


def add_animation_options(parser: argparse.ArgumentParser) -> None:
    """``--fps``, ``--max-frames``, ``--start``, ``--stop``, ``--size`` and ``--dpi``."""
    group = parser.add_argument_group("animation (with --animate)")
    group.add_argument("--fps", type=int_type(minimum=1), default=15,
                       help="frames per second of the animation (default 15)")
    group.add_argument("--max-frames", type=int_type(minimum=1), default=200, metavar="N",
                       help="samples are thinned evenly to at most N frames (default 200)")
    group.add_argument("--start", type=float_type(), default=None, metavar="SECONDS",
                       help="first time drawn (default: the start of the run)")
    group.add_argument("--stop", type=float_type(), default=None, metavar="SECONDS",
                       help="last time drawn (default: the end of the run)")
    group.add_argument("--size", type=_size, default=None, metavar="W,H",
                       help="frame size in inches, legend included (default: from the "
                            "world's aspect)")
    group.add_argument("--dpi", type=int_type(minimum=10), default=100,
                       help="pixels per inch of the frames (default 100)")


def _size(text: str) -> tuple[float, float]:
    parts = text.split(",")
    try:
        w, h = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected W,H (two numbers, inches), got {text!r}") from None
    if not (w > 0 and h > 0 and math.isfinite(w) and math.isfinite(h)):
        raise argparse.ArgumentTypeError(f"expected two positive numbers, got {text!r}")
    return w, h


def animation_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`~frontview.plotting.animation.animate` from the options."""
    return {"fps": args.fps, "max_frames": args.max_frames, "start": args.start,
            "stop": args.stop, "size": args.size, "dpi": args.dpi}
