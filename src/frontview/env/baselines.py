"""Controllers to compare learned policies with, each a function ``(env, observations) -> actions``.

* :func:`random_actions`: each agent samples its action space;
* :func:`proposal_actions`: every agent follows the scenario policy's proposal
  (the paper's planner in the built-in scenarios), exactly;
* :func:`nearest_target_actions`: each agent drives to the optimal viewpoint
  (``d_opt`` in front, eq. 4 for one target) of the nearest target it
  observes, reading only its own observation: no coordination.

They work on :class:`~frontview.env.CameraTeamEnv` (PettingZoo); for the
team view pass its ``env.team`` observations through :func:`nearest_target_offsets`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ParameterError
from .core import FOLLOW, CameraTeam
from .spaces import ObservationLayout

__all__ = ["nearest_target_actions", "nearest_target_offsets", "proposal_actions",
           "random_actions"]


def random_actions(env: Any, observations: dict[str, Any]) -> dict[str, Any]:
    """A sample of each live agent's action space (seed them with ``env.action_space(a).seed``).

    Parameters
    ----------
    env : CameraTeamEnv
    observations : dict
        Unused (the signature of every controller here).

    Examples
    --------
    >>> from frontview.env import parallel_env
    >>> env = parallel_env("paper-fig4")
    >>> obs, _ = env.reset(seed=0)
    >>> actions = random_actions(env, obs)
    >>> sorted(actions), bool(np.all(np.abs(actions["camera_1"]) <= 1))
    (['camera_1', 'camera_2'], True)
    """
    return {a: env.action_space(a).sample() for a in env.agents}


def proposal_actions(env: Any, observations: dict[str, Any]) -> dict[str, Any]:
    """:data:`FOLLOW` for every live agent: the scenario policy's run, unchanged.

    Parameters
    ----------
    env : CameraTeamEnv
    observations : dict
        Unused.

    Examples
    --------
    >>> from frontview.env import parallel_env
    >>> env = parallel_env("paper-fig4")
    >>> proposal_actions(env, env.reset(seed=0)[0])
    {'camera_1': FOLLOW, 'camera_2': FOLLOW}
    """
    return dict.fromkeys(env.agents, FOLLOW)


def nearest_target_offsets(obs: np.ndarray, team: CameraTeam) -> np.ndarray:
    """Box actions that drive each robot to the front of its nearest observed target.

    Parameters
    ----------
    obs : ndarray, shape (N, d)
        Observations of N robots (rows of ``team.layout``).
    team : CameraTeam
        Gives the layout, the length scale, ``d_opt`` and each robot's
        ``max_offset`` (rows of ``obs`` are robots ``0..N-1``).

    Returns
    -------
    ndarray of float32, shape (N, 2)
        ``"offset"`` actions, or ``"residual"`` ones (relative to the
        proposal the observation shows); zeros (stay) with no target in view.

    Examples
    --------
    In ``paper-fig4`` camera 1 (at (-0.6, 0.4), facing +x) is nearest Object 2,
    whose front point is (-0.214, 0.147): (0.386, -0.253) in its frame; camera 2
    (at (0.9, 0), facing +y) is nearest Object 1, front point (0.460, 0.386):
    (0.386, 0.440) in its frame; offsets in units of 10 m:

    >>> from frontview.env import EnvOptions
    >>> team = CameraTeam("paper-fig4", EnvOptions(max_offset=10.0))
    >>> team.reset(seed=0)
    >>> nearest_target_offsets(team.observations(), team).astype(float).round(3).tolist()
    [[0.039, -0.025], [0.039, 0.044]]
    """
    layout: ObservationLayout = team.layout
    kind = team.options.action
    if kind == "choice":
        raise ParameterError("nearest_target_offsets needs a Box action (offset or residual), "
                             "got action='choice'")
    if layout.n_targets == 0:
        raise ParameterError("nearest_target_offsets needs n_targets >= 1, got 0")
    obs = np.asarray(obs, dtype=np.float64)
    n = obs.shape[0]
    at = {f: layout.index("target", 0, f) for f in ("mask", "forward", "left", "cos_facing",
                                                      "sin_facing")}
    seen = obs[:, at["mask"]] > 0.5
    d_opt = team.scenario.view.d_opt
    goal = (obs[:, [at["forward"], at["left"]]] * team.scale
            + d_opt * obs[:, [at["cos_facing"], at["sin_facing"]]])
    if kind == "residual":
        p = [layout.index("proposal", 0, f) for f in ("goal_forward", "goal_left")]
        goal = goal - obs[:, p] * team.scale
    out = np.where(seen[:, None], goal / team.reach[:n, None], 0.0)
    return np.clip(out, -1.0, 1.0).astype(np.float32)


def nearest_target_actions(env: Any, observations: dict[str, Any]) -> dict[str, Any]:
    """Each live agent to the optimal viewpoint of its nearest observed target.

    Parameters
    ----------
    env : CameraTeamEnv
        With ``action="offset"`` or ``"residual"``.
    observations : dict
        The last observations, keyed by agent.

    Examples
    --------
    >>> from frontview.env import parallel_env
    >>> env = parallel_env("paper-fig4", max_offset=10.0)
    >>> obs, _ = env.reset(seed=0)
    >>> nearest_target_actions(env, obs)["camera_2"].astype(float).round(3).tolist()
    [0.039, 0.044]
    """
    team: CameraTeam = env.team
    agents = list(env.agents)
    if not agents:
        return {}
    full = np.zeros((team.n_robots, team.layout.size))
    for a in agents:
        full[env.robot(a)] = observations[a]
    actions = nearest_target_offsets(full, team)
    return {a: actions[env.robot(a)] for a in agents}
