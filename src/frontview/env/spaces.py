"""What an agent sees: the observation layout, its bounds, and the features as pure functions.

Every feature comes from what the team believes (the robots' own pose
estimates, the estimated targets, the plan), never from the truth. Positions
of other things are in the observing robot's frame (``forward``, ``left``),
divided by a length scale and clipped, so every feature is bounded and
finite; empty slots are zeros with ``mask`` 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from .._validate import FloatArray

__all__ = [
    "OWN_FIELDS",
    "PROPOSAL_FIELDS",
    "ROBOT_STATE_FIELDS",
    "TARGET_FIELDS",
    "TARGET_STATE_FIELDS",
    "TEAMMATE_FIELDS",
    "ObservationLayout",
    "agent_observations",
    "global_state",
    "state_space",
    "to_frame",
]

OWN_FIELDS = ("x", "y", "cos_heading", "sin_heading", "v_forward", "v_left", "turn_rate",
              "battery", "observing", "time")
"""The robot itself: believed position (world frame, scaled), heading, velocity in its
frame over the last period (over ``max_speed``; turn rate over ``max_turn_rate``),
battery share left, whether the plan gives it targets, share of the episode elapsed."""

PROPOSAL_FIELDS = ("has_goal", "goal_forward", "goal_left")
"""The policy's proposed goal for the robot, in its frame (zeros when it is released)."""

TARGET_FIELDS = ("mask", "forward", "left", "cos_facing", "sin_facing", "mine", "others")
"""One estimated target: where, which way it faces (relative to the robot's heading),
whether the plan gives it to this robot or to another."""

TEAMMATE_FIELDS = ("mask", "forward", "left", "cos_heading", "sin_heading", "battery", "busy")
"""One live teammate: its believed pose relative to the robot, battery, whether it has targets."""

ROBOT_STATE_FIELDS = ("alive", "x", "y", "cos_heading", "sin_heading", "v_forward", "v_left",
                      "turn_rate", "battery", "observing")
"""One robot in the global state (world frame, scaled)."""

TARGET_STATE_FIELDS = ("mask", "x", "y", "cos_facing", "sin_facing", "observed")
"""One estimated target in the global state (world frame, scaled)."""

_UNIT = {"mask", "battery", "observing", "time", "has_goal", "mine", "others", "busy", "alive",
         "observed"}
_COS_SIN = {"cos_heading", "sin_heading", "cos_facing", "sin_facing"}


def _bounds(names: tuple[str, ...], clip: float) -> tuple[np.ndarray, np.ndarray]:
    low = np.array([0.0 if n in _UNIT else -1.0 if n in _COS_SIN else -clip for n in names],
                   dtype=np.float32)
    high = np.array([1.0 if n in _UNIT or n in _COS_SIN else clip for n in names],
                    dtype=np.float32)
    return low, high


@dataclass(frozen=True, kw_only=True)
class ObservationLayout:
    """Where each feature sits in an agent's flat observation vector.

    The vector is ``OWN_FIELDS``, then ``PROPOSAL_FIELDS``, then
    ``n_targets`` slots of ``TARGET_FIELDS`` (nearest first), then
    ``n_teammates`` slots of ``TEAMMATE_FIELDS`` (nearest first).

    Parameters
    ----------
    n_targets, n_teammates : int
        Slots of each kind.

    Examples
    --------
    >>> layout = ObservationLayout(n_targets=2, n_teammates=1)
    >>> layout.size, layout.index("target", 0, "forward"), layout.index("teammate", 0, "mask")
    (34, 14, 27)
    >>> layout.names[13]
    'target0.mask'
    """

    n_targets: int
    n_teammates: int

    @property
    def blocks(self) -> tuple[tuple[str, tuple[str, ...], int], ...]:
        """``(block, fields, slots)`` in order."""
        return (("own", OWN_FIELDS, 1), ("proposal", PROPOSAL_FIELDS, 1),
                ("target", TARGET_FIELDS, self.n_targets),
                ("teammate", TEAMMATE_FIELDS, self.n_teammates))

    @property
    def size(self) -> int:
        """Length of the vector."""
        return sum(len(f) * n for _, f, n in self.blocks)

    @property
    def names(self) -> tuple[str, ...]:
        """Every entry's name: ``own.x``, ..., ``target0.mask``, ..., ``teammate3.busy``."""
        out: list[str] = []
        for block, names, slots in self.blocks:
            for s in range(slots):
                tag = block if block in ("own", "proposal") else f"{block}{s}"
                out += [f"{tag}.{n}" for n in names]
        return tuple(out)

    def index(self, block: str, slot: int, field: str) -> int:
        """Position of ``field`` of slot ``slot`` of ``block`` (``"own"``, ``"proposal"``,
        ``"target"``, ``"teammate"``)."""
        tag = block if block in ("own", "proposal") else f"{block}{slot}"
        return self.names.index(f"{tag}.{field}")

    def space(self, clip: float) -> spaces.Box:
        """The bounded ``Box`` of the vector (lengths and velocities in ``[-clip, clip]``)."""
        names = tuple(n.split(".", 1)[1] for n in self.names)
        low, high = _bounds(names, clip)
        return spaces.Box(low=low, high=high, dtype=np.float32)


def state_space(n_robots: int, n_targets: int, clip: float) -> spaces.Box:
    """The ``Box`` of :func:`global_state`: ``n_robots`` robot rows, ``n_targets`` target
    rows, then the share of the episode elapsed.

    Examples
    --------
    >>> space = state_space(2, 3, 20.0)
    >>> space.shape, float(space.high[1])
    ((39,), 20.0)
    """
    names = ROBOT_STATE_FIELDS * n_robots + TARGET_STATE_FIELDS * n_targets + ("time",)
    low, high = _bounds(names, clip)
    return spaces.Box(low=low, high=high, dtype=np.float32)


def to_frame(poses: FloatArray, points: FloatArray) -> FloatArray:
    """Points in the frames of poses: ``(forward, left)`` of each point from each pose.

    Parameters
    ----------
    poses : ndarray, shape (M, 3)
        ``x, y, heading``.
    points : ndarray, shape (M, N, 2)
        Points per pose (world frame).

    Returns
    -------
    ndarray, shape (M, N, 2)

    Examples
    --------
    >>> to_frame(np.array([[1.0, 0.0, np.pi / 2]]), np.array([[[1.0, 2.0]]])).round(12) + 0.0
    array([[[2., 0.]]])
    """
    d = points - poses[:, None, :2]
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def _nearest(dist: FloatArray, n: int) -> np.ndarray:
    """Column indices of the ``n`` smallest entries per row, nearest first (inf: none)."""
    if n == 0 or dist.shape[1] == 0:
        return np.zeros((dist.shape[0], 0), dtype=np.int64)
    take = min(n, dist.shape[1])
    # stable: ties (and the infinite padding) keep index order, so the result is reproducible
    return np.argsort(dist, axis=1, kind="stable")[:, :take]


def agent_observations(
    believed: FloatArray, velocity: FloatArray, battery: FloatArray, alive: np.ndarray,
    proposal: FloatArray, estimates: FloatArray, observer: np.ndarray, *,
    layout: ObservationLayout, time: float, scale: float, clip: float,
) -> np.ndarray:
    """Every robot's observation vector, from beliefs only.

    Parameters
    ----------
    believed : ndarray, shape (M, 3)
        The robots' pose estimates.
    velocity : ndarray, shape (M, 3)
        Forward and left velocity (over ``max_speed``) and turn rate (over
        ``max_turn_rate``) in each robot's frame.
    battery : ndarray, shape (M,)
        Share left.
    alive : ndarray of bool, shape (M,)
    proposal : ndarray, shape (M, 2)
        The policy's proposed goals (NaN: released).
    estimates : ndarray, shape (K, 3)
        Estimated targets (NaN rows: absent).
    observer : ndarray of int, shape (K,)
        The plan's robot for each target (-1: none).
    layout : ObservationLayout
    time : float
        Share of the episode elapsed.
    scale : float
        Length scale, m.
    clip : float
        Bound of scaled lengths and velocities.

    Returns
    -------
    ndarray of float32, shape (M, layout.size)

    Examples
    --------
    One robot at the origin facing +y, one target 1 m ahead of it facing it:

    >>> layout = ObservationLayout(n_targets=1, n_teammates=0)
    >>> obs = agent_observations(np.array([[0.0, 0.0, np.pi / 2]]), np.zeros((1, 3)),
    ...                          np.ones(1), np.ones(1, bool), np.full((1, 2), np.nan),
    ...                          np.array([[0.0, 1.0, -np.pi / 2]]), np.array([0]),
    ...                          layout=layout, time=0.0, scale=1.0, clip=20.0)
    >>> dict(zip(layout.names[13:], obs[0, 13:].round(6).tolist()))
    {'target0.mask': 1.0, 'target0.forward': 1.0, 'target0.left': 0.0,
     'target0.cos_facing': -1.0, 'target0.sin_facing': 0.0, 'target0.mine': 1.0,
     'target0.others': 0.0}
    """
    m = believed.shape[0]
    heading = believed[:, 2]
    cos_h, sin_h = np.cos(heading), np.sin(heading)
    observing = np.bincount(observer[observer >= 0], minlength=m)[:m] > 0
    own = np.column_stack([
        np.clip(believed[:, :2] / scale, -clip, clip), cos_h, sin_h,
        np.clip(velocity, -clip, clip), np.clip(battery, 0.0, 1.0), observing,
        np.full(m, min(max(time, 0.0), 1.0)),
    ])
    has = ~np.isnan(proposal[:, 0])
    goal = to_frame(believed, np.where(has[:, None], proposal, believed[:, :2])[:, None, :])[:, 0]
    prop = np.column_stack([has, np.clip(goal / scale, -clip, clip)])
    parts = [own, prop]

    if layout.n_targets:
        present = ~np.isnan(estimates[:, 0])
        k = estimates.shape[0]
        rel = to_frame(believed, np.broadcast_to(np.nan_to_num(estimates[:, :2]), (m, k, 2)))
        dist = np.where(present[None, :], np.hypot(rel[..., 0], rel[..., 1]), np.inf)
        picked = _nearest(dist, layout.n_targets)
        rows = np.arange(m)[:, None]
        valid = np.isfinite(dist[rows, picked])
        facing = np.nan_to_num(estimates[picked, 2]) - heading[:, None]
        whose = observer[picked]
        block = np.stack([
            valid, *np.moveaxis(np.clip(rel[rows, picked] / scale, -clip, clip), -1, 0),
            np.cos(facing), np.sin(facing), whose == rows, (whose >= 0) & (whose != rows),
        ], axis=-1) * valid[..., None]
        pad = np.zeros((m, layout.n_targets - picked.shape[1], len(TARGET_FIELDS)))
        parts.append(np.concatenate([block, pad], axis=1).reshape(m, -1))

    if layout.n_teammates:
        rel = to_frame(believed, np.broadcast_to(believed[:, :2], (m, m, 2)))
        dist = np.hypot(rel[..., 0], rel[..., 1])
        dist = np.where(alive[None, :] & ~np.eye(m, dtype=bool), dist, np.inf)
        picked = _nearest(dist, layout.n_teammates)
        rows = np.arange(m)[:, None]
        valid = np.isfinite(dist[rows, picked])
        turn = heading[picked] - heading[:, None]
        block = np.stack([
            valid, *np.moveaxis(np.clip(rel[rows, picked] / scale, -clip, clip), -1, 0),
            np.cos(turn), np.sin(turn), battery[picked], observing[picked],
        ], axis=-1) * valid[..., None]
        pad = np.zeros((m, layout.n_teammates - picked.shape[1], len(TEAMMATE_FIELDS)))
        parts.append(np.concatenate([block, pad], axis=1).reshape(m, -1))
    return np.concatenate(parts, axis=1).astype(np.float32)


def global_state(
    believed: FloatArray, velocity: FloatArray, battery: FloatArray, alive: np.ndarray,
    estimates: FloatArray, observer: np.ndarray, *, n_targets: int, time: float,
    scale: float, clip: float,
) -> np.ndarray:
    """The team's belief as one vector, for centralised critics (world frame, scaled).

    ``ROBOT_STATE_FIELDS`` for every robot, then ``TARGET_STATE_FIELDS`` for the
    first ``n_targets`` present targets in index order (zeros after), then the
    share of the episode elapsed. Arguments as in :func:`agent_observations`.

    Parameters
    ----------
    believed, velocity, battery, alive, estimates, observer
        As in :func:`agent_observations`.
    n_targets : int
        Target slots.
    time, scale, clip : float
        As in :func:`agent_observations`.

    Returns
    -------
    ndarray of float32, shape (10 M + 6 n_targets + 1,)

    Examples
    --------
    >>> global_state(np.array([[2.0, 0.0, 0.0]]), np.zeros((1, 3)), np.ones(1),
    ...              np.ones(1, bool), np.full((1, 3), np.nan), np.array([-1]),
    ...              n_targets=1, time=0.5, scale=2.0, clip=20.0).tolist()
    [1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5]
    """
    m = believed.shape[0]
    observing = np.bincount(observer[observer >= 0], minlength=m)[:m] > 0
    robots = np.column_stack([
        alive, np.clip(believed[:, :2] / scale, -clip, clip), np.cos(believed[:, 2]),
        np.sin(believed[:, 2]), np.clip(velocity, -clip, clip), np.clip(battery, 0.0, 1.0),
        observing,
    ])
    rows = np.zeros((n_targets, len(TARGET_STATE_FIELDS)))
    present = np.flatnonzero(~np.isnan(estimates[:, 0]))[:n_targets]
    if present.size:
        est = estimates[present]
        rows[: present.size] = np.column_stack([
            np.ones(present.size), np.clip(est[:, :2] / scale, -clip, clip),
            np.cos(est[:, 2]), np.sin(est[:, 2]), observer[present] >= 0,
        ])
    out: Any = np.concatenate([robots.ravel(), rows.ravel(), [min(max(time, 0.0), 1.0)]])
    return np.asarray(out, dtype=np.float32)
