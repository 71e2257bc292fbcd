"""Shared CLI helpers: option types, --out checks, progress bars with ETA, animation options."""

from __future__ import annotations

import argparse
import io
import math

import pytest

from frontview.commands._common import (
    FractionProgress,
    RunProgress,
    add_animation_options,
    animation_options,
    check_out_folder,
    degrees_type,
    float_type,
    int_type,
)


def parser_with(**types):
    p = argparse.ArgumentParser(prog="x", exit_on_error=False)
    for name, kind in types.items():
        p.add_argument(f"--{name}", type=kind)
    return p


@pytest.mark.parametrize(("kind", "text", "message"), [
    (int_type(minimum=0), "-1", "argument --v: expected an integer >= 0, got '-1'"),
    (int_type(minimum=1), "2.5", "argument --v: expected an integer >= 1, got '2.5'"),
    (float_type(low=0, low_open=True), "0", "argument --v: expected a number > 0, got '0'"),
    (float_type(low=0, high=1, low_open=True, high_open=True), "nan",
     "argument --v: expected a number in (0, 1), got 'nan'"),
    # degrees are echoed in degrees, as typed, never in radians
    (degrees_type(low=0, high=360, low_open=True), "400",
     "argument --v: expected degrees in (0, 360], got '400'"),
])
def test_types_name_the_option_and_echo_the_value(kind, text, message):
    with pytest.raises(argparse.ArgumentError) as info:
        parser_with(v=kind).parse_args([f"--v={text}"])
    assert str(info.value) == message


def test_types_convert():
    assert parser_with(v=degrees_type(low=0, high=360)).parse_args(["--v", "90"]).v == \
        pytest.approx(math.pi / 2)
    assert parser_with(v=int_type(minimum=0)).parse_args(["--v", "0"]).v == 0


def test_check_out_folder(tmp_path):
    assert check_out_folder(tmp_path / "new") == tmp_path / "new"  # the leaf may be new
    with pytest.raises(ValueError, match=r"the folder .* does not exist"):
        check_out_folder(tmp_path / "a" / "b")
    check_out_folder(tmp_path / "a" / "b", given=False)  # a default path may create parents
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="exists and is not a folder"):
        check_out_folder(tmp_path / "file")
    assert not (tmp_path / "a").exists()


def test_progress_bars_show_eta():
    stream = io.StringIO()
    bar = RunProgress(stream, "sweep demo")
    for done in range(4):
        bar(done, 3)
    text = stream.getvalue()
    assert "1/3 runs" in text and "2/3 runs" in text and "3/3 runs" in text
    assert "ETA" in text and "elapsed" in text
    stream = io.StringIO()
    frac = FractionProgress(stream, "rendering")
    for f in (0.25, 0.5, 1.0):
        frac(f)
    assert "100%" in stream.getvalue() and "ETA" in stream.getvalue()


def test_animation_options():
    p = argparse.ArgumentParser(exit_on_error=False)
    add_animation_options(p)
    args = p.parse_args(["--fps", "8", "--max-frames", "50", "--size", "6,4", "--start", "2"])
    assert animation_options(args) == {"fps": 8, "max_frames": 50, "start": 2.0, "stop": None,
                                       "size": (6.0, 4.0), "dpi": 100}
    with pytest.raises(argparse.ArgumentError, match="argument --fps: expected an integer >= 1"):
        p.parse_args(["--fps", "0"])
