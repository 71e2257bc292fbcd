"""The whole camera team as one Gymnasium agent: :func:`team_env`.

For centralised methods: one action moves every robot, one observation shows
the team, one reward scores it. Built on the same engine as
:func:`frontview.env.parallel_env`, with the same options.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..errors import ParameterError
from ..metrics import Metrics
from ..sim import Trace
from .core import FOLLOW, CameraTeam, PeriodResult
from .options import EnvOptions, make_options
from .spaces import state_space

__all__ = ["TEAM_OBSERVATIONS", "TeamEnv", "team_env"]

TEAM_OBSERVATIONS = ("agents", "state")
"""What the team agent observes: every robot's own observation stacked (``(M, d)``), or the
global state vector."""


class TeamEnv(gym.Env):
    """A Gymnasium ``Env`` where one agent commands the whole team; see :func:`team_env`."""

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 (gymnasium declares it so)

    def __init__(self, scenario: Any, options: EnvOptions, *, observation: str) -> None:
        if observation not in TEAM_OBSERVATIONS:
            raise ParameterError(f"team_env: observation must be one of "
                                 f"{', '.join(TEAM_OBSERVATIONS)}, got {observation!r}")
        self.team = team = CameraTeam(scenario, options)
        self.options, self.observation = options, observation
        self.render_mode = None
        m = team.n_robots
        if options.action == "choice":
            self.action_space = spaces.MultiDiscrete(np.full(m, 1 + options.n_choices))
        else:
            self.action_space = spaces.Box(low=-1.0, high=1.0, shape=(m, 2), dtype=np.float32)
        if observation == "agents":
            one = team.layout.space(options.obs_clip)
            self.observation_space = spaces.Box(
                low=np.tile(one.low, (m, 1)), high=np.tile(one.high, (m, 1)), dtype=np.float32)
        else:
            self.observation_space = state_space(m, team.state_targets, options.obs_clip)

    def __repr__(self) -> str:
        return (f"TeamEnv(scenario={self.team.scenario.name!r}, robots={self.team.n_robots}, "
                f"action={self.options.action!r}, observation={self.observation!r})")

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode; ``seed`` as in :meth:`CameraTeamEnv.reset` (``options`` unused)."""
        super().reset(seed=seed)
        episode_seed = int(seed) if seed is not None else int(self.np_random.integers(2**63 - 1))
        self.team.reset(seed=episode_seed)
        return self._observe(), self._info(None)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One planning period: ``action`` moves every live robot; :data:`FOLLOW` follows the
        proposal for the whole team.

        Returns
        -------
        observation, reward, terminated, truncated, info
            ``terminated`` once every battery is empty; ``truncated`` at the
            duration (or ``max_steps``).
        """
        team, m = self.team, self.team.n_robots
        if action is FOLLOW:
            follow = np.ones(m, dtype=bool)
            values: np.ndarray = np.zeros((m, 2))
        else:
            follow = np.zeros(m, dtype=bool)
            values = np.asarray(action)
            want = (m,) if self.options.action == "choice" else (m, 2)
            if values.shape != want:
                raise ParameterError(f"team_env: action must have shape {want} or be FOLLOW, "
                                     f"got shape {values.shape}")
            if self.options.action == "choice":
                if values.dtype.kind not in "iu" or values.min() < 0 \
                        or values.max() > self.options.n_choices:
                    raise ParameterError(f"team_env: action must hold ints in "
                                         f"[0, {self.options.n_choices}], got {values!r}")
            elif not np.all(np.isfinite(values.astype(np.float64))):
                raise ParameterError(f"team_env: action must be finite, got {values!r}")
        result = team.step(values, follow=follow)
        reward = float(team.rewards(result).mean())
        terminated = not bool(team.state.available.any())
        truncated = bool(result.done and not terminated)
        return self._observe(), reward, terminated, truncated, self._info(result)

    def trace(self) -> Trace:
        """The episode so far as a :class:`~frontview.sim.Trace`, with its reference quantities."""
        return self.team.trace()

    def metrics(self) -> Metrics:
        """The episode's :class:`~frontview.metrics.Metrics` so far."""
        return self.team.metrics()

    def _observe(self) -> np.ndarray:
        if self.observation == "agents":
            obs = self.team.observations()
            obs[~self.team.state.available] = 0.0
            return obs
        return self.team.global_state()

    def _info(self, result: PeriodResult | None) -> dict[str, Any]:
        team = self.team
        st = team.state
        stop = np.isnan(team.proposal[:, 0])
        info: dict[str, Any] = {
            "proposal_goals": np.where(stop[:, None], st.believed[:, :2], team.proposal),
            "proposal_stop": stop,
            "expert_action": team.expert_actions(),
            "available": st.available.copy(),
            "camera_eval": np.zeros(team.n_robots) if result is None else result.own,
            "team_eval": 0.0 if result is None else result.team,
            "energy_used": np.zeros(team.n_robots) if result is None else result.energy_used,
            "t": float(st.t),
        }
        if self.options.action == "choice":
            info["action_mask"] = np.column_stack(
                [np.ones(team.n_robots, dtype=bool), team.choice_valid]).astype(np.int8)
        return info


def team_env(scenario: Any, *, observation: str = "agents", options: EnvOptions | None = None,
             **kwargs: Any) -> TeamEnv:
    """A single-agent Gymnasium view of a scenario's camera team, for centralised methods.

    Parameters
    ----------
    scenario : Scenario or str
        As in :func:`parallel_env`.
    observation : {"agents", "state"}
        ``"agents"`` (default): every robot's observation of
        :func:`parallel_env`, stacked, ``(M, d)`` (zero rows for robots whose
        battery is empty); ``"state"``: the global state vector.
    options : EnvOptions, optional
        As in :func:`parallel_env`. Without ``options``, ``team_weight``
        defaults to 1 here (the paper's objective) unless given.
    **kwargs
        Fields of :class:`EnvOptions`.

    Returns
    -------
    TeamEnv
        Actions: ``Box(-1, 1, (M, 2))`` (``"offset"``, ``"residual"``) or
        ``MultiDiscrete([1 + n_choices] * M)`` (``"choice"``), one row per
        robot (rows of robots with an empty battery are ignored); the value
        :data:`FOLLOW` follows the proposal. The reward is the mean of the
        robots' rewards of :func:`parallel_env`: with the default
        ``team_weight`` 1, the mean evaluation of the period's present
        targets minus the energy penalty. ``info`` holds the proposal
        (``proposal_goals``, ``proposal_stop``, ``expert_action``) and the
        period's scores.

    Examples
    --------
    >>> env = team_env("paper-fig6", observation="state")
    >>> obs, info = env.reset(seed=0)
    >>> obs.shape, env.action_space.shape
    ((93,), (8, 2))
    >>> obs, reward, terminated, truncated, info = env.step(FOLLOW)
    >>> round(reward, 3), terminated, truncated
    (0.682, False, False)
    """
    if options is None and "team_weight" not in kwargs:
        kwargs = {**kwargs, "team_weight": 1.0}
    return TeamEnv(scenario, make_options(options, kwargs), observation=observation)
