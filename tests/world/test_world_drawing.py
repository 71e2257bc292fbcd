"""Drawing the world: functions return the Axes and add the expected artists."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from frontview.world.drawing import draw_paths, draw_polygons, draw_region
from frontview.world.region import Region
from frontview.world.roadmap import Roadmap
from frontview.world.visibility import Viewsheds

ROOM = Region(boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
              obstacles=[[[3, 1.5], [5, 1.5], [5, 2.5], [3, 2.5]]],
              entrances={"w": [[0, 1], [0, 3]]}, exits={"e": [[8, 1], [8, 3]]})


def test_draw_region_on_given_axes():
    _, ax = plt.subplots()
    out = draw_region(ROOM, ax)
    assert out is ax
    assert len(ax.patches) == 2  # free space (with its hole) and the pillar
    assert len(ax.lines) == 2 and [t.get_text() for t in ax.texts] == ["w", "e"]
    assert ax.get_aspect() == 1.0
    x0, x1 = ax.get_xlim()
    assert x0 <= 0 and x1 >= 8


def test_draw_viewshed_and_paths():
    ax = draw_polygons(Viewsheds(ROOM, [[1.0, 2.0]]).polygons(), facecolor="yellow", alpha=0.4)
    assert len(ax.patches) == 1
    path = Roadmap(ROOM, 0.3).shortest_path([1.0, 2.0], [7.0, 2.0])
    draw_paths([path, np.array([[0.5, 0.5], [1.0, 1.0]])], ax, color="k")
    assert len(ax.lines) == 2
    np.testing.assert_allclose(ax.lines[0].get_xydata(), path.waypoints)
