"""Random layouts for the world tests: a box or an L-shaped S with random convex obstacles.

Coordinates come from a numpy Generator (continuous values), so segments meet
walls in general position and the brute-force shapely reference is exact.
"""

from __future__ import annotations

import numpy as np
from shapely.geometry import Polygon

from frontview.world.region import Region


def random_region(seed: int, *, n_obstacles: int | None = None) -> Region:
    """A region of about 6-12 m with 2-20 obstacles (rotated boxes and triangles)."""
    rng = np.random.default_rng(seed)
    w, h = rng.uniform(6.0, 12.0, 2)
    if rng.random() < 0.5:
        boundary = np.array([[0, 0], [w, 0], [w, h], [0, h]])
    else:  # L-shaped: a notch out of the top-right corner makes S non-convex
        cx, cy = rng.uniform(0.4, 0.7) * w, rng.uniform(0.4, 0.7) * h
        boundary = np.array([[0, 0], [w, 0], [w, cy], [cx, cy], [cx, h], [0, h]])
    outer = Polygon(boundary)
    count = int(rng.integers(2, 21)) if n_obstacles is None else n_obstacles
    obstacles = []
    while len(obstacles) < count:
        c = rng.uniform([0, 0], [w, h])
        if rng.random() < 0.6:
            a, b = rng.uniform(0.2, 1.2, 2)
            t = rng.uniform(0, np.pi)
            rot = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
            shape = np.array([[-a, -b], [a, -b], [a, b], [-a, b]]) @ rot.T + c
        else:
            ang = np.sort(rng.uniform(0, 2 * np.pi, 3))
            shape = c + rng.uniform(0.3, 1.2) * np.column_stack([np.cos(ang), np.sin(ang)])
        if outer.buffer(-0.05).contains(Polygon(shape)) and Polygon(shape).area > 0.01:
            obstacles.append(shape)
    return Region(boundary=boundary, obstacles=obstacles)


def random_points(region: Region, n: int, seed: int, *, margin: float = 1.0) -> np.ndarray:
    """n points uniform over S's bounding box grown by ``margin``: some free, some not."""
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = region.bounds
    return rng.uniform([xmin - margin, ymin - margin], [xmax + margin, ymax + margin], (n, 2))
