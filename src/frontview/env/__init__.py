"""Reinforcement-learning environments of the camera team (needs ``pip install frontview[env]``).

* :func:`parallel_env`: a PettingZoo ``ParallelEnv``, one agent per robot
  (``"camera_1"``, ...), one step per planning period ``dT``;
* :func:`team_env`: a Gymnasium ``Env`` where one agent commands the whole team;
* :class:`EnvOptions`: actions, observation sizes, rewards (both take its
  fields as keyword arguments);
* :data:`FOLLOW`: the action that follows the scenario policy's proposal exactly;
* :mod:`~frontview.env.baselines`: controllers to compare learned policies with.

Observations and decisions use only what the team believes (pose estimates,
target estimates, the plan); the truth scores the rewards. The core package
never imports this one, so ``import frontview`` loads neither PettingZoo nor
Gymnasium.

Examples
--------
>>> from frontview.env import FOLLOW, parallel_env
>>> env = parallel_env("paper-fig6")
>>> obs, infos = env.reset(seed=0)
>>> while env.agents:
...     obs, rewards, terms, truncs, infos = env.step({a: FOLLOW for a in env.agents})
>>> round(env.metrics().mean_evaluation, 4)
0.7652
"""

from __future__ import annotations

try:
    import gymnasium as _gymnasium  # noqa: F401
    import pettingzoo as _pettingzoo  # noqa: F401
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        "frontview.env needs PettingZoo and Gymnasium: pip install 'frontview[env]'"
    ) from exc

from . import baselines
from .core import FOLLOW, CameraTeam, PeriodResult
from .options import ACTIONS, EnvOptions
from .parallel import CameraTeamEnv, agent_name, parallel_env
from .spaces import ObservationLayout
from .team import TEAM_OBSERVATIONS, TeamEnv, team_env

__all__ = [
    "ACTIONS",
    "FOLLOW",
    "TEAM_OBSERVATIONS",
    "CameraTeam",
    "CameraTeamEnv",
    "EnvOptions",
    "ObservationLayout",
    "PeriodResult",
    "TeamEnv",
    "agent_name",
    "baselines",
    "parallel_env",
    "team_env",
]
