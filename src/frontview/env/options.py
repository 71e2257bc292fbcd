"""The options of the camera-team environments: :class:`EnvOptions`.

One frozen dataclass holds every option of :func:`frontview.env.parallel_env`
and :func:`frontview.env.team_env`; the keyword arguments of those functions
are its fields. Lengths are metres, in the scenario's units.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, fields
from typing import Any

from ..errors import ParameterError

__all__ = ["ACTIONS", "EnvOptions", "make_options"]

ACTIONS = ("offset", "residual", "choice")
"""The action kinds (see :class:`EnvOptions`)."""


def _shown(value: Any) -> str:
    text = repr(value).replace("\n", " ")
    return text if len(text) <= 60 else text[:57] + "..."


def _number(name: str, value: Any, *, low: float, strict: bool, none: bool = False) -> None:
    if value is None and none:
        return
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if ok:
        number = float(value)
        ok = math.isfinite(number) and (number > low if strict else number >= low)
    if not ok:
        want = f"a finite number {'>' if strict else '>='} {low:g}" + (" or None" if none else "")
        raise ParameterError(f"EnvOptions.{name} must be {want}, got {_shown(value)}")


def _count(name: str, value: Any, *, low: int, none: bool = False) -> None:
    if value is None and none:
        return
    if not isinstance(value, int) or isinstance(value, bool) or value < low:
        want = f"an int >= {low}" + (" or None" if none else "")
        raise ParameterError(f"EnvOptions.{name} must be {want}, got {_shown(value)}")


@dataclass(frozen=True, kw_only=True)
class EnvOptions:
    """How the environment acts, observes and rewards (all keyword-only).

    Parameters
    ----------
    action : {"offset", "residual", "choice"}
        What an agent's action is, every planning period ``dT``:

        * ``"offset"`` (default): ``Box(-1, 1, (2,))``, a goal offset in the
          robot's own frame (forward, left) in units of ``max_offset``, from
          where the robot believes it is;
        * ``"residual"``: the same box, an offset from the goal the scenario's
          policy proposes for the robot (from the robot itself when the
          proposal releases it);
        * ``"choice"``: ``Discrete(1 + n_choices)``: 0 stops the robot for the
          period; ``j >= 1`` drives it to the ``j``-th nearest goal of the
          policy's proposal (its groups' optimal positions, eq. 4); the
          ``action_mask`` in ``infos`` marks the choices that exist, and an
          absent one stops the robot.

        In every kind the value :data:`frontview.env.FOLLOW` follows the
        proposal exactly (no override). Goals are held still for the period
        and, in a world, moved to the nearest free point.
    max_offset : float or None
        Length of a unit offset, m (> 0); default None: each robot's reach in
        one period (its ``max_speed`` times ``dT``).
    n_targets : int
        Nearest estimated targets in each observation (>= 0); default 4.
    n_teammates : int
        Nearest live teammates in each observation (>= 0); default 4.
    n_choices : int
        Goals of the proposal an agent can choose from (``action="choice"``,
        >= 1); default 4.
    length_scale : float or None
        Lengths in observations are divided by it, m (> 0); default None: the
        scenario's ``d_opt``.
    obs_clip : float
        Scaled lengths and velocities are clipped to ``[-obs_clip, obs_clip]``
        (> 0), which bounds the observation space; default 20.
    team_weight : float
        Reward mix in [0, 1]: ``(1 - w) * own + w * team``, where ``own`` is the
        robot's camera evaluation (eq. 5) of the targets it observes, 0 when it
        observes none, and ``team`` the mean evaluation of the present targets
        (eq. 3, the paper's objective), both averaged over the period's
        samples; default 0 (own).
    energy_penalty : float
        Subtracted per share of the battery used in the period (>= 0); default 0.
    max_steps : int or None
        Truncate episodes after this many steps (>= 1); default None: at the
        scenario's duration.
    state_targets : int or None
        Target slots of the global state (>= 0); default None: the scenario's
        targets, or 16 when targets come and go (traffic).

    Examples
    --------
    >>> EnvOptions(action="choice", n_choices=3).n_choices
    3
    >>> EnvOptions(team_weight=2.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: EnvOptions.team_weight must be in [0, 1], got 2.0
    """

    action: str = "offset"
    max_offset: float | None = None
    n_targets: int = 4
    n_teammates: int = 4
    n_choices: int = 4
    length_scale: float | None = None
    obs_clip: float = 20.0
    team_weight: float = 0.0
    energy_penalty: float = 0.0
    max_steps: int | None = None
    state_targets: int | None = None

    def __post_init__(self) -> None:
        if self.action not in ACTIONS:
            close = difflib.get_close_matches(str(self.action), ACTIONS, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ParameterError(
                f"EnvOptions.action must be one of {', '.join(ACTIONS)}, "
                f"got {_shown(self.action)}{hint}")
        _number("max_offset", self.max_offset, low=0.0, strict=True, none=True)
        _number("length_scale", self.length_scale, low=0.0, strict=True, none=True)
        _number("obs_clip", self.obs_clip, low=0.0, strict=True)
        _number("energy_penalty", self.energy_penalty, low=0.0, strict=False)
        _number("team_weight", self.team_weight, low=0.0, strict=False)
        if self.team_weight > 1.0:
            raise ParameterError(
                f"EnvOptions.team_weight must be in [0, 1], got {self.team_weight!r}")
        _count("n_targets", self.n_targets, low=0)
        _count("n_teammates", self.n_teammates, low=0)
        _count("n_choices", self.n_choices, low=1)
        _count("max_steps", self.max_steps, low=1, none=True)
        _count("state_targets", self.state_targets, low=0, none=True)


def make_options(options: EnvOptions | None, kwargs: dict[str, Any]) -> EnvOptions:
    """``options`` updated with keyword arguments; an unknown keyword gets a suggestion.

    Examples
    --------
    >>> make_options(None, {"n_targets": 2}).n_targets
    2
    >>> make_options(None, {"n_target": 2})
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: unknown environment option 'n_target'; did you mean ...?
    """
    if options is not None and not isinstance(options, EnvOptions):
        raise ParameterError(f"options must be an EnvOptions or None, got {_shown(options)}")
    names = [f.name for f in fields(EnvOptions)]
    for key in kwargs:
        if key not in names:
            close = difflib.get_close_matches(key, names, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; choose from {', '.join(names)}"
            raise ParameterError(f"unknown environment option {key!r}{hint}")
    base = {f.name: getattr(options, f.name) for f in fields(EnvOptions)} if options else {}
    return EnvOptions(**{**base, **kwargs})
