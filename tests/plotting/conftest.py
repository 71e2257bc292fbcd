"""Synthetic traces for the plotting tests, built with ``Trace(...)``: no simulation."""

from __future__ import annotations

import numpy as np
import pytest

from frontview import ViewSpec
from frontview.sim.trace import Trace
from frontview.world import Region


def crowd_trace(*, robots: int = 8, people: int = 20, samples: int = 121,
                fov: float | None = np.pi / 2, world: bool = True) -> Trace:
    """``robots`` cameras and ``people`` targets walking across a 12 x 8 m room for 30 s.

    People enter by the west door and leave by the east one, each present
    for part of the run (so K changes); camera i observes target i mod M.
    """
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 30.0, samples)
    s = t / t[-1]
    start = np.column_stack([np.full(people, 0.3), rng.uniform(2.5, 5.5, people)])
    end = np.column_stack([np.full(people, 11.7), rng.uniform(1.0, 7.0, people)])
    enter = rng.uniform(0.0, 0.5, people)
    leave = np.minimum(enter + rng.uniform(0.3, 0.6, people), 1.0)
    frac = np.clip((s[:, None] - enter) / (leave - enter), 0.0, 1.0)
    xy = start + frac[..., None] * (end - start)
    heading = np.arctan2(end[:, 1] - start[:, 1], end[:, 0] - start[:, 0])
    targets = np.concatenate([xy, np.broadcast_to(heading, (samples, people))[..., None]], -1)
    active = (s[:, None] >= enter) & (s[:, None] <= leave)
    targets[~active] = np.nan
    home = np.column_stack([np.linspace(1.0, 11.0, robots), np.tile([0.6, 7.4], robots)[:robots]])
    wobble = 0.8 * np.sin(2 * np.pi * s[:, None] + np.arange(robots))
    rx = home[:, 0] + wobble
    ry = home[:, 1] + 0.5 * wobble * np.where(home[:, 1] < 4, 1, -1)
    pan = np.where(home[:, 1] < 4, np.pi / 2, -np.pi / 2) + 0.3 * wobble
    pose = np.stack([rx, ry, np.zeros_like(rx), pan], axis=-1)
    observer = np.where(active, np.arange(people) % robots, -1)
    ev = np.where(active, 0.8, np.nan)
    cam = np.full((samples, robots), np.nan)
    cam[:, : min(robots, people)] = 0.7
    region = Region(
        boundary=[[0, 0], [12, 0], [12, 8], [0, 8]],
        obstacles=[[[5, 3], [7, 3], [7, 5], [5, 5]]],
        entrances={"west": [[0, 3], [0, 5]], "north": [[5, 8], [7, 8]]},
        exits={"east": [[12, 3], [12, 5]], "north": [[5, 8], [7, 8]]},
    ) if world else None
    return Trace(
        t=t, robots=pose, targets=targets, goals=pose[..., :2] + 0.2, observer=observer,
        camera_eval=cam, target_eval=ev, single_camera_best=np.where(active.sum(1) > 0, 0.0,
                                                                     np.nan),
        single_camera_goal=np.full((samples, 2), np.nan),
        energy=np.cumsum(np.full((samples, robots), 0.1), axis=0),
        distance=np.zeros((samples, robots)), available=np.ones((samples, robots), bool),
        plan_times=t[::4], active=active, spec=ViewSpec(1.0, 0.2, fov=fov), world=region,
        threshold=0.5, meta={"name": "crowd"},
    )


@pytest.fixture(scope="session")
def make_crowd():
    """:func:`crowd_trace`, for tests that build their own variant."""
    return crowd_trace


@pytest.fixture(scope="session")
def crowd():
    """8 cameras and 20 people in a 12 x 8 m world with three doors."""
    return crowd_trace()
