"""The engine both environments share: :class:`CameraTeam`, a scenario's simulation seen as agents.

One :meth:`CameraTeam.step` is one planning period ``dT`` of
:class:`frontview.sim.Simulation`. Before each period the scenario's policy
proposes its plan (:meth:`Simulation.propose`); the agents' actions then
override the goals (or stop) the robots they move, and robots whose action
is :data:`FOLLOW` are left to the proposal, untouched. Who observes which
targets is the plan's (the policy assigns from where the robots believe they
are); the pan follows the assigned targets.

Rewards read the evaluations the simulation recorded for the period's
samples (scores from the truth); observations read only beliefs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray
from ..errors import ParameterError
from ..metrics import Metrics, compute_metrics, with_reference
from ..scenario import Scenario, build_simulation, load_scenario
from ..scenario.build import placement_clearance
from ..sim import SimState, Trace
from ..sim.scoring import score_sample
from .options import EnvOptions
from .spaces import ObservationLayout, agent_observations, global_state, to_frame

__all__ = ["FOLLOW", "CameraTeam", "PeriodResult", "as_scenario"]


class _Follow:
    """The action that follows the policy's proposal exactly (no override)."""

    _instance: _Follow | None = None

    def __new__(cls) -> _Follow:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "FOLLOW"

    def __reduce__(self) -> str:
        return "FOLLOW"


FOLLOW = _Follow()
"""An agent's action (or the team's, in :func:`frontview.env.team_env`) that leaves its robot
to the scenario policy's proposal for the period, exactly as :func:`frontview.scenario.simulate`
would run it."""


def as_scenario(scenario: Any) -> Scenario:
    """A :class:`Scenario`, or a built-in name or file path loaded with :func:`load_scenario`.

    Examples
    --------
    >>> as_scenario("paper-fig4")
    Scenario(name='paper-fig4', robots=2, targets=2, duration=12 s)
    """
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, str) or hasattr(scenario, "__fspath__"):
        return load_scenario(scenario)
    raise ParameterError(
        f"scenario must be a Scenario, a built-in name or a path, got {scenario!r}")


@dataclass(frozen=True, kw_only=True, repr=False)
class PeriodResult:
    """What one period did.

    Attributes
    ----------
    own : ndarray, shape (M,)
        Each robot's camera evaluation (eq. 5) over the period's samples, 0
        while it observes nothing.
    team : float
        Mean evaluation (eq. 3) of the present target-samples of the period
        (0 if none): the paper's objective, restricted to the period.
    energy_used : ndarray, shape (M,)
        J used in the period.
    battery_used : ndarray, shape (M,)
        Share of each battery used in the period.
    died : ndarray of bool, shape (M,)
        Robots whose battery emptied in the period.
    done : bool
        The episode is over (the scenario's duration, ``max_steps``, or every
        battery empty).
    """

    own: FloatArray
    team: float
    energy_used: FloatArray
    battery_used: FloatArray
    died: np.ndarray
    done: bool

    def __repr__(self) -> str:
        return (f"PeriodResult(team={self.team:.4g}, died={int(self.died.sum())}, "
                f"done={self.done})")


class CameraTeam:
    """A scenario's simulation stepped one planning period at a time, seen as M agents.

    Parameters
    ----------
    scenario : Scenario or str
        A scenario, a built-in name or a file.
    options : EnvOptions

    Examples
    --------
    >>> team = CameraTeam("paper-fig4", EnvOptions())
    >>> team.reset(seed=0)
    >>> team.observations().shape, team.layout.size
    ((2, 69), 69)
    >>> result = team.step(np.zeros((2, 2)), follow=np.array([True, False]))
    >>> result.own.shape, result.done, team.steps
    ((2,), False, 1)
    """

    def __init__(self, scenario: Any, options: EnvOptions) -> None:
        self.scenario = sc = as_scenario(scenario)
        if not isinstance(options, EnvOptions):
            raise ParameterError(f"options must be an EnvOptions, got {options!r}")
        self.options = opt = options
        self.sim = build_simulation(sc)
        self.n_robots = m = len(sc.robots)
        self.layout = ObservationLayout(n_targets=opt.n_targets, n_teammates=opt.n_teammates)
        self.scale = float(opt.length_scale if opt.length_scale is not None else sc.view.d_opt)
        limits = [rb.limits for rb in sc.robots]
        self.max_speed = np.array([float(lim.max_speed) for lim in limits])
        self.max_turn_rate = np.array([float(lim.max_turn_rate) for lim in limits])
        self.capacity = np.array([float(rb.battery.capacity) for rb in sc.robots])
        cfg = sc.sim
        self.reach = (np.full(m, float(opt.max_offset)) if opt.max_offset is not None
                      else self.max_speed * cfg.plan_dt)
        self.clearance = placement_clearance(sc) if sc.world is not None else 0.0
        periods = math.ceil(cfg.n_steps / cfg.steps_per_plan)
        self.horizon = periods if opt.max_steps is None else min(periods, opt.max_steps)
        self.state_targets = (opt.state_targets if opt.state_targets is not None
                              else len(sc.targets) if sc.traffic is None else 16)
        self._started = False

    # ------------------------------------------------------------------ episode

    def reset(self, *, seed: int | None) -> None:
        """Start an episode: ``seed`` as in :meth:`Simulation.reset` (None: fresh entropy)."""
        self.sim.reset(seed)
        self.steps = 0
        self._record_mark = 0
        self._started = True
        self._velocity = np.zeros((self.n_robots, 3))
        self._snapshot = self.sim.state
        self._refresh()
        self._prev = self._snapshot

    @property
    def done(self) -> bool:
        """Whether the episode is over: duration reached, ``max_steps`` taken or every battery
        empty."""
        return bool(self.sim.done or self.steps >= self.horizon
                    or not self._snapshot.available.any())

    @property
    def time_share(self) -> float:
        """Share of the episode elapsed, in [0, 1]."""
        return self.steps / self.horizon

    def _refresh(self) -> None:
        """Read the proposal for the coming period and the beliefs the agents act on."""
        sim = self.sim
        if not self.sim.done and not self.done:
            # Simulation.propose applies the previous period's goal override again
            # (a stale one); an all-NaN override for the new period clears it and
            # changes nothing else.
            sim.override(goals=np.full((self.n_robots, 2), np.nan))
            sim.propose()
        self._snapshot = st = sim.state
        self.proposal = np.array(st.goals, copy=True)  # (M, 2), NaN: released (stop)
        self.proposal[~st.available] = np.nan
        plan = st.plan
        goals = np.asarray(getattr(plan, "goals", np.zeros((0, 2))), dtype=np.float64)
        goals = goals.reshape(-1, 2) if goals.size else np.zeros((0, 2))
        goals = goals[np.isfinite(goals).all(axis=1)]
        believed = st.believed
        n = self.options.n_choices
        dist = np.hypot(*(goals[None, :, :] - believed[:, None, :2]).transpose(2, 0, 1)) \
            if goals.size else np.zeros((self.n_robots, 0))
        order = np.argsort(dist, axis=1, kind="stable")[:, :n]
        self.choices = np.zeros((self.n_robots, n, 2))
        self.choice_valid = np.zeros((self.n_robots, n), dtype=bool)
        if order.shape[1]:
            self.choices[:, : order.shape[1]] = goals[order]
            self.choice_valid[:, : order.shape[1]] = True
        self.choice_valid &= st.available[:, None]

    @property
    def state(self) -> SimState:
        """The simulation's state at the start of the coming period."""
        self._need_reset()
        return self._snapshot

    def _need_reset(self) -> None:
        if not self._started:
            from ..errors import SimulationError

            raise SimulationError("call reset(seed=...) before stepping or observing")

    # ------------------------------------------------------------------ observing

    def observations(self) -> np.ndarray:
        """Every robot's observation vector, ``(M, layout.size)`` float32 (from beliefs)."""
        self._need_reset()
        st = self._snapshot
        return agent_observations(
            st.believed, self._velocity, st.battery, st.available, self.proposal,
            st.estimates, st.observer, layout=self.layout, time=self.time_share,
            scale=self.scale, clip=self.options.obs_clip)

    def global_state(self) -> np.ndarray:
        """The team's belief as one float32 vector (:func:`frontview.env.spaces.global_state`)."""
        self._need_reset()
        st = self._snapshot
        return global_state(st.believed, self._velocity, st.battery, st.available,
                            st.estimates, st.observer, n_targets=self.state_targets,
                            time=self.time_share, scale=self.scale, clip=self.options.obs_clip)

    def expert_actions(self) -> np.ndarray:
        """The actions that come closest to the proposal: ``(M, 2)`` float32 or ``(M,)`` int.

        ``"offset"``: the proposed goal in the robot's frame over ``max_offset``,
        clipped to the box (zeros when released); ``"residual"``: zeros;
        ``"choice"``: the choice nearest the proposed goal (0, stop, when released).
        """
        self._need_reset()
        has = ~np.isnan(self.proposal[:, 0])
        kind = self.options.action
        if kind == "choice":
            d = np.hypot(*(self.choices - np.nan_to_num(self.proposal)[:, None, :]).transpose(
                2, 0, 1))
            d = np.where(self.choice_valid, d, np.inf)
            best = np.argmin(d, axis=1) + 1
            ok = has & self.choice_valid.any(axis=1)
            return np.where(ok, best, 0).astype(np.int64)
        if kind == "residual":
            return np.zeros((self.n_robots, 2), dtype=np.float32)
        st = self._snapshot
        goal = np.where(has[:, None], self.proposal, st.believed[:, :2])
        rel = to_frame(st.believed, goal[:, None, :])[:, 0] / self.reach[:, None]
        return np.clip(rel, -1.0, 1.0).astype(np.float32)

    # ------------------------------------------------------------------ acting

    def goals_for(self, actions: np.ndarray, follow: np.ndarray) -> tuple[FloatArray, FloatArray]:
        """Goal and command overrides (``(M, 2)``, NaN rows: none) for the team's actions.

        Parameters
        ----------
        actions : ndarray, shape (M, 2) or (M,)
            Box actions (clipped to [-1, 1]) or choice indices; rows of
            ``follow`` robots are ignored.
        follow : ndarray of bool, shape (M,)
            Robots left to the proposal.
        """
        st, m = self._snapshot, self.n_robots
        move = ~follow & st.available
        goals = np.full((m, 2), np.nan)
        commands = np.full((m, 2), np.nan)
        if self.options.action == "choice":
            idx = np.asarray(actions, dtype=np.int64).reshape(m)
            pick = np.clip(idx - 1, 0, self.options.n_choices - 1)
            valid = (idx >= 1) & self.choice_valid[np.arange(m), pick]
            chosen = self.choices[np.arange(m), pick]
            goals[move & valid] = chosen[move & valid]
            commands[move & ~valid] = 0.0  # stop (or a choice that does not exist)
            return goals, commands
        a = np.clip(np.asarray(actions, dtype=np.float64).reshape(m, 2), -1.0, 1.0)
        local = a * self.reach[:, None]
        heading = st.believed[:, 2]
        c, s = np.cos(heading), np.sin(heading)
        world = np.column_stack([c * local[:, 0] - s * local[:, 1],
                                 s * local[:, 0] + c * local[:, 1]])
        base = st.believed[:, :2]
        if self.options.action == "residual":
            has = ~np.isnan(self.proposal[:, 0])
            base = np.where(has[:, None], self.proposal, base)
        goals[move] = (base + world)[move]
        return goals, commands

    def step(self, actions: np.ndarray, *, follow: np.ndarray) -> PeriodResult:
        """Run one period with the team's actions; ``follow`` robots keep the proposal.

        Parameters
        ----------
        actions : ndarray, shape (M, 2) or (M,)
            As in :meth:`goals_for`.
        follow : ndarray of bool, shape (M,)
        """
        self._need_reset()
        if self.done:
            from ..errors import SimulationError

            raise SimulationError("the episode is over; call reset(seed=...) to start another")
        sim, before = self.sim, self._snapshot
        follow = np.asarray(follow, dtype=bool).reshape(self.n_robots)
        goals: FloatArray | None = None
        commands: FloatArray | None = None
        if not follow.all():
            goals, commands = self.goals_for(actions, follow)
            rows = ~np.isnan(goals[:, 0])
            if self.scenario.world is not None and rows.any():
                goals[rows] = self.scenario.world.nearest_free(goals[rows],
                                                               clearance=self.clearance)
            if not rows.any():
                goals = None
            if np.isnan(commands[:, 0]).all():
                commands = None
        start = len(sim.recorder)
        sim.step(goals=goals, commands=commands)
        self.steps += 1
        self._refresh()
        after = self._snapshot
        elapsed = max(after.t - before.t, 1e-12)
        d = to_frame(before.believed, after.believed[:, None, :2])[:, 0] / elapsed
        turn = np.angle(np.exp(1j * (after.believed[:, 2] - before.believed[:, 2]))) / elapsed
        self._velocity = np.column_stack([d / self.max_speed[:, None],
                                          turn / self.max_turn_rate])
        own, team = self._period_scores(start, len(sim.recorder), after)
        energy = after.energy - before.energy
        return PeriodResult(own=own, team=team, energy_used=energy,
                            battery_used=energy / self.capacity,
                            died=before.available & ~after.available, done=self.done)

    def _period_scores(self, start: int, stop: int, st: SimState) -> tuple[FloatArray, float]:
        if stop <= start:  # nothing recorded this period (record_every > steps per plan)
            seen = np.where(st.observer >= 0, st.available[np.maximum(st.observer, 0)], False)
            obs = np.where(seen & st.present, st.observer, -1)
            cam, each = score_sample(st.robots, st.pan, obs, st.targets, st.present,
                                     self.scenario.view, self.scenario.world)
            cam, each, active = cam[None], each[None], st.present[None]
        else:
            cam = _recorded(self.sim, "camera_eval", start, stop)
            each = _recorded(self.sim, "target_eval", start, stop)
            active = _recorded(self.sim, "active", start, stop)
        own = np.nan_to_num(cam, nan=0.0).mean(axis=0)
        n = int(active.sum())
        team = float(each[active].sum() / n) if n else 0.0
        return own, team

    def rewards(self, result: PeriodResult) -> FloatArray:
        """Each robot's reward for the period (see :class:`EnvOptions`)."""
        w = self.options.team_weight
        return ((1.0 - w) * result.own + w * result.team
                - self.options.energy_penalty * result.battery_used)

    # ------------------------------------------------------------------ results

    def trace(self) -> Trace:
        """The episode so far as a :class:`~frontview.sim.Trace`, with its reference quantities."""
        self._need_reset()
        return with_reference(self.sim.trace())

    def metrics(self) -> Metrics:
        """:func:`frontview.metrics.compute_metrics` of :meth:`trace`."""
        return compute_metrics(self.trace())


def _recorded(sim: Any, name: str, start: int, stop: int) -> np.ndarray:
    """Samples ``start:stop`` of a recorded field, without copying the whole record.

    ``Recorder.arrays`` copies every sample from the first; an episode that
    read its rewards that way would cost O(T^2). The recorder keeps its
    arrays in ``_arrays``; read the slice there when it exists.
    """
    arrays = getattr(sim.recorder, "_arrays", None)
    if isinstance(arrays, dict) and name in arrays:
        return np.asarray(arrays[name][start:stop])
    return np.asarray(sim.recorder.arrays(stop)[name][start:stop])
