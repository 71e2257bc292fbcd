"""The camera team as a PettingZoo ``ParallelEnv``: :func:`parallel_env`.

One agent per robot, ``"camera_1"`` (robot 0) to ``"camera_M"``; one
:meth:`~CameraTeamEnv.step` is one planning period ``dT``. The options
(:class:`~frontview.env.EnvOptions`) choose the actions (a goal offset in the
robot's frame, an offset from the policy's proposal, or a choice among the
proposal's goals), the observation sizes and the reward mix.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from ..errors import ParameterError, SimulationError
from ..metrics import Metrics
from ..sim import Trace
from .core import FOLLOW, CameraTeam, PeriodResult
from .options import EnvOptions, make_options
from .spaces import state_space

__all__ = ["CameraTeamEnv", "agent_name", "parallel_env"]


def agent_name(robot: int) -> str:
    """The agent of robot ``robot`` (from 0): ``"camera_<robot + 1>"``, as in the plots.

    Examples
    --------
    >>> agent_name(0)
    'camera_1'
    """
    return f"camera_{int(robot) + 1}"


def _action_space_of(team: CameraTeam) -> spaces.Space[Any]:
    """One agent's action space under the team's options."""
    if team.options.action == "choice":
        return spaces.Discrete(1 + team.options.n_choices)
    return spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)


def _box_action(value: Any, name: str) -> np.ndarray:
    """A Box action as a finite float64 pair, or ParameterError naming the agent."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterError(f"actions[{name!r}] must be 2 numbers or FOLLOW, got {value!r}") \
            from None
    if arr.size != 2 or not np.all(np.isfinite(arr)):
        raise ParameterError(f"actions[{name!r}] must be 2 finite numbers or FOLLOW, "
                             f"got {value!r}")
    return arr.reshape(2)


def _choice_action(value: Any, name: str, n: int) -> int:
    """A Discrete action as an int in [0, n], or ParameterError naming the agent."""
    arr = np.asarray(value)
    if arr.size != 1 or arr.dtype.kind not in "iu" or not 0 <= int(arr.reshape(())) <= n:
        raise ParameterError(f"actions[{name!r}] must be an int in [0, {n}] or FOLLOW, "
                             f"got {value!r}")
    return int(arr.reshape(()))


class CameraTeamEnv(ParallelEnv):
    """A PettingZoo ``ParallelEnv`` over a scenario's camera team; see :func:`parallel_env`.

    Attributes
    ----------
    possible_agents : list of str
        ``"camera_1"`` ... ``"camera_M"``.
    agents : list of str
        The agents still acting: an agent leaves when its battery empties
        (terminated) or the episode ends (truncated).
    team : CameraTeam
        The engine (its ``sim`` is the :class:`frontview.sim.Simulation`).
    state_space : gymnasium.spaces.Box
        The space of :meth:`state`.
    """

    metadata: ClassVar[dict[str, Any]] = {"name": "frontview_camera_team_v0",
                                          "render_modes": [], "is_parallelizable": True}

    def __init__(self, scenario: Any, options: EnvOptions) -> None:
        self.team = team = CameraTeam(scenario, options)
        self.options = options
        self.render_mode = None
        self.possible_agents = [agent_name(i) for i in range(team.n_robots)]
        self.agents: list[str] = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        # one space object per agent: PettingZoo seeds each agent's space apart
        self.observation_spaces = {a: team.layout.space(options.obs_clip)
                                   for a in self.possible_agents}
        self.action_spaces = {a: _action_space_of(team) for a in self.possible_agents}
        self.state_space = state_space(team.n_robots, team.state_targets, options.obs_clip)
        self._seed_rng: np.random.Generator | None = None

    def __repr__(self) -> str:
        return (f"CameraTeamEnv(scenario={self.team.scenario.name!r}, "
                f"agents={len(self.possible_agents)}, action={self.options.action!r})")

    def robot(self, agent: str) -> int:
        """The robot index (from 0) of ``agent``."""
        if agent not in self._index:
            raise ParameterError(f"unknown agent {agent!r}; agents are "
                                 f"{self.possible_agents[0]}..{self.possible_agents[-1]}")
        return self._index[agent]

    def observation_space(self, agent: str) -> spaces.Space[Any]:
        """The observation ``Box`` of ``agent`` (layout: ``env.team.layout``)."""
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space[Any]:
        """The action space of ``agent`` (see :class:`EnvOptions`)."""
        return self.action_spaces[agent]

    # ------------------------------------------------------------------ episode

    def reset(self, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
        """Start an episode; returns ``(observations, infos)``.

        Parameters
        ----------
        seed : int, optional
            The simulation's seed: the same seed gives the same episode as
            ``frontview.scenario.simulate(scenario, seed=seed)`` under
            :data:`FOLLOW`. Without one, the next seed is drawn from a generator
            seeded by the last seed given (fresh entropy if none was).
        options : dict, optional
            Unused (PettingZoo's signature).
        """
        if seed is not None:
            self._seed_rng = np.random.default_rng(seed)
            episode_seed = int(seed)
        else:
            if self._seed_rng is None:
                self._seed_rng = np.random.default_rng()
            episode_seed = int(self._seed_rng.integers(2**63 - 1))
        self.team.reset(seed=episode_seed)
        self.agents = list(self.possible_agents)
        return self._observations(self.agents), self._infos(self.agents, None)

    def step(self, actions: dict[str, Any]) -> tuple[
            dict[str, Any], dict[str, float], dict[str, bool], dict[str, bool], dict[str, Any]]:
        """One planning period for every live agent's action.

        Parameters
        ----------
        actions : dict
            An action per live agent (:data:`FOLLOW` follows the proposal);
            actions of agents that have left are ignored.

        Returns
        -------
        observations, rewards, terminations, truncations, infos : dict
            Keyed by the agents live before the step.
        """
        if not self.agents:
            raise SimulationError("no agents are left; call reset(seed=...) to start again")
        team = self.team
        m = team.n_robots
        follow = np.ones(m, dtype=bool)
        box = team.options.action != "choice"
        values = np.zeros((m, 2)) if box else np.zeros(m, dtype=np.int64)
        for name in actions:
            if name not in self._index:
                raise ParameterError(f"actions: unknown agent {name!r}; agents are "
                                     f"{self.possible_agents[0]}..{self.possible_agents[-1]}")
        for name in self.agents:
            if name not in actions:
                raise ParameterError(f"actions: no action for live agent {name!r} "
                                     "(give FOLLOW to follow the proposal)")
            value, i = actions[name], self._index[name]
            if value is FOLLOW:
                continue
            follow[i] = False
            if box:
                values[i] = _box_action(value, name)
            else:
                values[i] = _choice_action(value, name, team.options.n_choices)
        result = team.step(values, follow=follow)
        live = list(self.agents)
        rewards = team.rewards(result)
        died = result.died
        observations = self._observations(live)
        infos = self._infos(live, result)
        terminations = {a: bool(died[self._index[a]]) for a in live}
        truncations = {a: bool(result.done and not terminations[a]) for a in live}
        self.agents = [a for a in live if not (terminations[a] or truncations[a])]
        return (observations, {a: float(rewards[self._index[a]]) for a in live},
                terminations, truncations, infos)

    def state(self) -> np.ndarray:
        """The team's belief as one vector, for centralised critics (``state_space``)."""
        return self.team.global_state()

    def render(self) -> None:
        """Not supported: write the episode's :meth:`trace` and use ``frontview view``."""
        raise NotImplementedError("render: use env.trace() and frontview's plots or replay")

    def close(self) -> None:
        """Nothing to release."""

    # ------------------------------------------------------------------ results

    def trace(self) -> Trace:
        """The episode so far as a :class:`~frontview.sim.Trace`, with its reference quantities."""
        return self.team.trace()

    def metrics(self) -> Metrics:
        """The episode's :class:`~frontview.metrics.Metrics` so far."""
        return self.team.metrics()

    # ------------------------------------------------------------------ parts

    def _observations(self, agents: list[str]) -> dict[str, np.ndarray]:
        obs = self.team.observations()
        return {a: obs[self._index[a]] for a in agents}

    def _infos(self, agents: list[str], result: PeriodResult | None) -> dict[str, Any]:
        team = self.team
        st = team.state
        proposal = team.proposal
        stop = np.isnan(proposal[:, 0])
        goal = np.where(stop[:, None], st.believed[:, :2], proposal)
        expert = team.expert_actions()
        observer = st.observer
        mask = None
        if team.options.action == "choice":
            mask = np.column_stack([np.ones(team.n_robots, dtype=bool), team.choice_valid])
        out: dict[str, Any] = {}
        for a in agents:
            i = self._index[a]
            info: dict[str, Any] = {
                "proposal_goal": goal[i].copy(),
                "proposal_stop": bool(stop[i]),
                "expert_action": expert[i].copy() if expert.ndim > 1 else int(expert[i]),
                "observes": np.flatnonzero(observer == i),
                "camera_eval": 0.0 if result is None else float(result.own[i]),
                "team_eval": 0.0 if result is None else float(result.team),
                "energy_used": 0.0 if result is None else float(result.energy_used[i]),
                "battery": float(st.battery[i]),
                "t": float(st.t),
            }
            if mask is not None:
                info["action_mask"] = mask[i].astype(np.int8)
            out[a] = info
        return out


def parallel_env(scenario: Any, *, options: EnvOptions | None = None,
                 **kwargs: Any) -> CameraTeamEnv:
    """A PettingZoo ``ParallelEnv`` of a scenario's camera team.

    Parameters
    ----------
    scenario : Scenario or str
        A :class:`~frontview.scenario.Scenario`, a built-in name
        (``"paper-fig6"``) or a scenario file.
    options : EnvOptions, optional
        The options; keyword arguments (the fields of :class:`EnvOptions`)
        override them.
    **kwargs
        Fields of :class:`EnvOptions`: ``action``, ``max_offset``, ``n_targets``,
        ``n_teammates``, ``n_choices``, ``length_scale``, ``obs_clip``,
        ``team_weight``, ``energy_penalty``, ``max_steps``, ``state_targets``.

    Returns
    -------
    CameraTeamEnv
        Agents ``"camera_1"`` ... ``"camera_M"``. Observations are float32
        vectors laid out by ``env.team.layout``
        (:class:`~frontview.env.spaces.ObservationLayout`), from beliefs only;
        ``state()`` is the team's belief for centralised critics. Rewards are
        each camera's evaluation over the period (see :class:`EnvOptions`);
        an agent is terminated when its battery empties, all are truncated at
        the scenario's duration (or ``max_steps``). ``infos[agent]`` holds the
        policy's proposal: ``proposal_goal`` (world frame; the robot's own
        position when ``proposal_stop``), ``expert_action`` (the action of
        this space nearest to it, for imitation), ``observes`` (the targets
        the plan gives it), the period's ``camera_eval``, ``team_eval`` and
        ``energy_used``, the ``battery`` left, ``t``, and with ``action="choice"``
        an ``action_mask``.

    Raises
    ------
    ParameterError
        For an unknown option or a value out of its domain.

    Examples
    --------
    >>> env = parallel_env("paper-fig4", n_targets=2, n_teammates=1)
    >>> obs, infos = env.reset(seed=0)
    >>> env.agents, obs["camera_1"].shape
    (['camera_1', 'camera_2'], (34,))
    >>> obs, rewards, term, trunc, infos = env.step({a: FOLLOW for a in env.agents})
    >>> sorted(rewards), infos["camera_1"]["observes"].tolist()
    (['camera_1', 'camera_2'], [1])
    >>> parallel_env("paper-fig4", action="choise")
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: EnvOptions.action must be one of ... did you mean 'choice'?
    """
    return CameraTeamEnv(scenario, make_options(options, kwargs))
