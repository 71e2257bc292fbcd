"""Settings of a distributed team run: :class:`TeamOptions`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError

__all__ = ["TeamOptions"]


def _positive(owner: str, name: str, value: Any, *, allow_none: bool = False) -> None:
    if value is None and allow_none:
        return
    if (not isinstance(value, int | float) or isinstance(value, bool) or math.isnan(value)
            or value <= 0):
        raise ParameterError(f"{owner}.{name} must be > 0, got {value!r}")


@dataclass(frozen=True, kw_only=True)
class TeamOptions:
    """How the nodes of a team keep time, watch each other and take over.

    Parameters
    ----------
    team : str or None
        Key namespace (``frontview/<team>/...``); default the scenario's name.
    realtime : bool
        False (default): lock-step simulated time, the world node's clock; a
        distributed run then reproduces the in-process one. True: every node
        steps on its own wall clock from a common epoch, and late messages are late.
    step_timeout : float
        Wall seconds a lock-step node waits for a message it expects this step
        (a robot's state, a plan) before it takes the sender for silent; default 2.
    startup_timeout : float
        Wall seconds the world waits for every node to say hello; default 60.
    heartbeat_period : float
        Simulated seconds between a leader's heartbeats and a robot's poses
        (which are its heartbeats); default 0.05.
    robot_timeout : float
        In real time, simulated seconds without a word from a robot after
        which a leader drops it from the plan; default 0.3. (In lock-step a
        robot is dropped when a leader's wait for it times out, ``step_timeout``.)
    leader_timeout : float or None
        Simulated seconds without a word from the leader after which the first
        standby takes over (the next one waits one ``dT`` more, and so on);
        default ``1.5 dT``.
    standbys : tuple of int or None
        Robots that can lead, in order of succession; default the first two
        (any robot node can be one; each standby follows the whole team's news).
    leader : bool
        Whether a dedicated leader node runs (default True); without one the
        first standby leads from the start.
    seed : int or None
        Overrides the scenario's seed.

    Examples
    --------
    >>> TeamOptions(step_timeout=0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: TeamOptions.step_timeout must be > 0, got 0
    """

    team: str | None = None
    realtime: bool = False
    step_timeout: float = 2.0
    startup_timeout: float = 60.0
    heartbeat_period: float = 0.05
    robot_timeout: float = 0.3
    leader_timeout: float | None = None
    standbys: tuple[int, ...] | None = None
    leader: bool = True
    seed: int | None = None

    def __post_init__(self) -> None:
        for name in ("step_timeout", "startup_timeout", "heartbeat_period", "robot_timeout"):
            _positive("TeamOptions", name, getattr(self, name))
        _positive("TeamOptions", "leader_timeout", self.leader_timeout, allow_none=True)
        if self.standbys is not None:
            ids = tuple(self.standbys)
            if not all(isinstance(i, int) and not isinstance(i, bool) and i >= 0 for i in ids):
                raise ParameterError(f"TeamOptions.standbys must be robot ids >= 0, got {ids!r}")
            if len(set(ids)) != len(ids):
                raise ParameterError(f"TeamOptions.standbys must not repeat a robot, got {ids!r}")
            object.__setattr__(self, "standbys", ids)
        if not self.leader and self.standbys == ():
            raise ParameterError("TeamOptions: without a leader node at least one standby "
                                 "must be given")

    def leader_silence(self, plan_dt: float) -> float:
        """:attr:`leader_timeout` or its default ``1.5 plan_dt``."""
        return 1.5 * plan_dt if self.leader_timeout is None else float(self.leader_timeout)

    def succession(self, n_robots: int) -> tuple[int, ...]:
        """The standby robots in order, checked against the team size."""
        ids = tuple(range(min(2, n_robots))) if self.standbys is None else self.standbys
        bad = [i for i in ids if i >= n_robots]
        if bad:
            raise ParameterError(
                f"TeamOptions.standbys names robot {bad[0]}, but the team has {n_robots} robots")
        return ids

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (for the trace's meta and the node command lines)."""
        return {
            "team": self.team, "realtime": self.realtime, "step_timeout": self.step_timeout,
            "startup_timeout": self.startup_timeout, "heartbeat_period": self.heartbeat_period,
            "robot_timeout": self.robot_timeout, "leader_timeout": self.leader_timeout,
            "standbys": None if self.standbys is None else list(self.standbys),
            "leader": self.leader, "seed": self.seed,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TeamOptions:
        """The options of :meth:`to_dict` output."""
        d = dict(data)
        if d.get("standbys") is not None:
            d["standbys"] = tuple(d["standbys"])
        try:
            return cls(**d)
        except TypeError as exc:
            raise ParameterError(f"TeamOptions: {exc}") from None
