"""Animations: colours, wedges, goals, legend, crop, options, progress (synthetic traces)."""

from __future__ import annotations

import shutil

import matplotlib
import numpy as np
import pytest
from PIL import Image

from frontview.errors import FrontviewError
from frontview.plotting._style import camera_colors
from frontview.plotting.animation import _Scene, animate, frame_indices

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def small(make_crowd):
    return make_crowd(robots=3, people=4, samples=41)


def test_gif_takes_frame_fps_size_and_span_options(small, tmp_path):
    seen = []
    out = animate(small, tmp_path / "a.gif", fps=10, max_frames=12, size=(4.0, 3.0), dpi=50,
                  start=5.0, stop=20.0, progress=seen.append)
    with Image.open(out) as im:
        assert im.n_frames == 12
        assert im.size == (200, 150)  # inches x dpi
        assert im.info["duration"] == 100  # ms per frame at 10 fps
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) == 12  # rendering covered
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_frame_indices_span_and_thinning(small):
    idx = frame_indices(small, max_frames=5, start=7.5, stop=15.0)
    assert small.t[idx[0]] == pytest.approx(7.5) and small.t[idx[-1]] == pytest.approx(15.0)
    assert len(idx) == 5
    with pytest.raises(ValueError, match="no sample between start=40"):
        frame_indices(small, start=40.0)
    with pytest.raises(ValueError, match="max_frames must be >= 1"):
        frame_indices(small, max_frames=0)


def test_scene_uses_path_colours_wedges_goals_and_crops(small):
    scene = _Scene(small, size=None, dpi=40)
    colors = camera_colors(small.n_robots)
    image = np.asarray(scene.frame(20))
    assert image.ndim == 3 and image.shape[2] == 3
    # one field-of-view wedge per camera at its pan, in its colour
    verts = scene.views.get_paths()
    assert len(verts) == small.n_robots
    rb = small.robots[20]
    for i, path in enumerate(verts):
        apex = path.vertices[0]
        np.testing.assert_allclose(apex, rb[i, :2])
        mid = path.vertices[1:-1].mean(axis=0) - apex
        assert np.arctan2(mid[1], mid[0]) == pytest.approx(rb[i, 3], abs=1e-6)
        assert matplotlib.colors.same_color(scene.views.get_facecolors()[i][:3], colors[i][:3])
    np.testing.assert_allclose(scene.goals.get_offsets(), small.goals[20])
    labels = [t.get_text() for t in scene.fig.legends[0].get_texts()]
    assert {"object", "camera goal", "field of view (90 deg)", "observes", "entrance",
            "exit"} <= set(labels)
    assert [f"camera {i + 1}" for i in range(3)] == [s for s in labels if s[-1].isdigit()]
    # cropped to the world (0..12 x 0..8 m) with a narrow margin for door names
    x0, x1 = scene.ax.get_xlim()
    assert -1.0 < x0 < 0 and 12 < x1 < 13.0


def test_pan_lines_without_field_of_view(make_crowd, tmp_path):
    tr = make_crowd(robots=2, people=2, samples=11, fov=None, world=False)
    scene = _Scene(tr, size=(3, 3), dpi=30)
    scene.frame(5)
    assert len(scene.views.get_segments()) == 2  # a pan line per camera
    assert "pan direction (no FOV limit)" in [t.get_text() for t in scene.fig.legends[0].texts]
    animate(tr, tmp_path / "b.gif", dpi=30, size=(3, 3))


def test_bad_requests(small, tmp_path):
    with pytest.raises(FrontviewError, match=r"needs a path ending in \.gif"):
        animate(small, tmp_path / "a.png", fmt="gif")
    with pytest.raises(ValueError, match="fps and max_frames must be >= 1"):
        animate(small, tmp_path / "a.gif", fps=0)
    with pytest.raises(ValueError, match="size must be two positive numbers"):
        animate(small, tmp_path / "a.gif", size=(0, 3))
    assert not list(tmp_path.iterdir())


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="mp4 needs ffmpeg on PATH")
def test_mp4_through_ffmpeg(small, tmp_path):
    seen = []
    out = animate(small, tmp_path / "a.mp4", max_frames=8, size=(3.03, 2.01), dpi=50,
                  progress=seen.append)
    data = out.read_bytes()
    assert data[4:8] == b"ftyp" and seen[-1] == 1.0  # odd pixel sizes are cropped to even
