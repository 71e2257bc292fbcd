"""Label placement and the trajectory plot of a crowded world (8 cameras, 20 people)."""

from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from frontview.plotting.labels import LabelPlacer, overlapping_pairs
from frontview.plotting.trajectories import mark_indices, plot_trajectories

matplotlib.use("Agg")


def boxes(texts, renderer):
    return np.array([[b.x0, b.y0, b.x1, b.y1] for b in
                     (t.get_window_extent(renderer) for t in texts)])


def test_overlapping_pairs_by_hand():
    # touching edges do not overlap; a shared interior does
    b = np.array([[0, 0, 1, 1], [1, 0, 2, 1], [0.5, 0.5, 1.5, 1.5]])
    assert overlapping_pairs(b) == [(0, 2), (1, 2)]


def test_placer_never_overlaps_and_drops_what_does_not_fit():
    fig = Figure(figsize=(3, 3))
    ax = fig.add_subplot()
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    placer = LabelPlacer(ax)
    for i in range(60):  # far more labels than fit around one point
        placer.add(f"label {i}", [[0.5, 0.5]])
    assert 1 <= len(placer.placed) < 60
    assert placer.dropped == 60 - len(placer.placed)
    assert overlapping_pairs(boxes(placer.placed, placer.renderer)) == []


def test_crowded_world_is_readable(crowd):
    fig = Figure(figsize=(9, 6))
    art = plot_trajectories(crowd, ax=fig.add_subplot())
    placer = art["labels"]
    texts = [*placer.placed, *art["doors"]]
    renderer = placer.renderer
    assert overlapping_pairs(boxes(texts, renderer)) == []  # no label on another
    frame = art["ax"].get_window_extent(renderer)
    for b in boxes(placer.placed, renderer):  # every label inside the axes
        assert frame.x0 <= b[0] and b[2] <= frame.x1 and frame.y0 <= b[1] and b[3] <= frame.y1
    shown = {t.get_text() for t in placer.placed}
    assert {f"{i}" for i in range(1, 9)} <= shown  # every camera named
    objects = {s for s in shown if s.startswith("O")}
    assert len(objects) >= 15  # most of the 20 people; the rest left out, not piled up
    # the legend stands outside the data
    legend = art["legend"].get_window_extent(renderer)
    assert legend.x0 >= frame.x1
    # door names differ from object labels: boxed, italic, naming the kind of door
    doors = {t.get_text(): t for t in art["doors"]}
    assert set(doors) == {"west (in)", "east (out)", "north (in/out)"}
    assert all(t.get_fontstyle() == "italic" and t.get_bbox_patch() is not None
               for t in doors.values())
    assert all(t.get_fontstyle() == "normal" and t.get_bbox_patch() is None
               for t in placer.placed)
    # time marks along every path, at the mark times
    idx = mark_indices(crowd)
    for i, dots in enumerate(art["time_marks"]):
        np.testing.assert_array_equal(dots.get_xydata(), crowd.robots[idx, i, :2])
    assert any(t.get_text().endswith(" s") for t in placer.placed)  # some times written
    # cropped to the world
    assert art["ax"].get_xlim()[0] > -1.0 and art["ax"].get_xlim()[1] < 13.0


def test_camera_colours_match_between_plots(crowd):
    from frontview.plotting._style import camera_colors
    from frontview.plotting.evaluation import plot_camera_evaluations

    traj = plot_trajectories(crowd, ax=Figure().add_subplot())
    ev = plot_camera_evaluations(crowd, ax=Figure().add_subplot())
    want = camera_colors(crowd.n_robots)
    for i, line in enumerate(traj["cameras"]):
        assert matplotlib.colors.same_color(line.get_color(), want[i])
    for i, line in ev["lines"].items():
        assert matplotlib.colors.same_color(line.get_color(), want[i])
