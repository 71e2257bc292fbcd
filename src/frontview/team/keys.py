"""Key expressions of a team: ``frontview/<team>/{robot/<id>,leader,world}/<topic>``.

One team's traffic lives under ``frontview/<team>/``, so several teams (or
test runs) can share a Zenoh network without hearing each other:

======================================  =========================  ======================
key                                     message                    from -> to
======================================  =========================  ======================
``robot/<id>/truth``                    :class:`RobotTruth`        robot -> world (physics)
``robot/<id>/sense``                    :class:`Sense`             world -> robot (sensors)
``robot/<id>/pose``                     :class:`Pose`              robot -> leaders
``robot/<id>/battery``                  :class:`Battery`           robot -> leaders
``robot/<id>/heartbeat``                :class:`Heartbeat`         robot -> everyone
``leader/plan``                         :class:`PlanMessage`       leader -> robots, standbys
``leader/heartbeat``                    :class:`Heartbeat`         leader -> everyone
``world/targets``                       :class:`TargetEstimates`   world -> leaders
``world/clock``                         :class:`Clock`             world -> everyone (start, end)
``world/tick``                          :class:`Clock`             world -> leaders (every step)
======================================  =========================  ======================

(The message classes are in :mod:`frontview.team.messages`.)
"""

from __future__ import annotations

import functools
import re

from ..errors import ParameterError

__all__ = ["ROOT", "TeamKeys", "key_matches"]

ROOT = "frontview"
_CHUNK = re.compile(r"^[A-Za-z0-9_.-]+$")


class TeamKeys:
    """The key expressions of team ``team``.

    Examples
    --------
    >>> keys = TeamKeys("fig6")
    >>> keys.robot(3, "pose")
    'frontview/fig6/robot/3/pose'
    >>> keys.all_robots("pose")
    'frontview/fig6/robot/*/pose'
    >>> TeamKeys("a b")
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: team name must be letters, digits, '_', '.' or '-', got 'a b'
    """

    def __init__(self, team: str) -> None:
        if not isinstance(team, str) or not _CHUNK.match(team):
            raise ParameterError(
                f"team name must be letters, digits, '_', '.' or '-', got {team!r}")
        self.team = team
        self.prefix = f"{ROOT}/{team}"

    def __repr__(self) -> str:
        return f"TeamKeys({self.team!r})"

    def robot(self, robot: int, topic: str) -> str:
        """``frontview/<team>/robot/<robot>/<topic>``."""
        return f"{self.prefix}/robot/{int(robot)}/{topic}"

    def all_robots(self, topic: str) -> str:
        """The expression matching ``topic`` of every robot."""
        return f"{self.prefix}/robot/*/{topic}"

    def leader(self, topic: str) -> str:
        """``frontview/<team>/leader/<topic>``."""
        return f"{self.prefix}/leader/{topic}"

    def world(self, topic: str) -> str:
        """``frontview/<team>/world/<topic>``."""
        return f"{self.prefix}/world/{topic}"

    def everything(self) -> str:
        """The expression matching all of the team's keys."""
        return f"{self.prefix}/**"


@functools.lru_cache(maxsize=1024)
def _compiled(expr: str) -> re.Pattern[str]:
    parts = []
    for i, chunk in enumerate(expr.split("/")):
        sep = "/" if i else ""
        if chunk == "**":
            parts.append(f"(?:{sep}[^/]+(?:/[^/]+)*)?" if i else "(?:[^/]+(?:/[^/]+)*)?")
        elif chunk == "*":
            parts.append(sep + "[^/]+")
        else:
            parts.append(sep + re.escape(chunk))
    pattern = "".join(parts)
    if expr.startswith("**/"):  # "a" after an empty "**" has no leading "/"
        pattern = pattern.replace("(?:[^/]+(?:/[^/]+)*)?/", "(?:[^/]+(?:/[^/]+)*/)?", 1)
    return re.compile(pattern + r"\Z")


def key_matches(expr: str, key: str) -> bool:
    """Whether ``key`` matches the key expression ``expr`` (Zenoh's ``*`` and ``**``).

    ``*`` matches one chunk (the text between two ``/``), ``**`` any number of
    chunks, including none.

    Examples
    --------
    >>> key_matches("a/*/c", "a/b/c"), key_matches("a/**", "a/b/c"), key_matches("a/*", "a/b/c")
    (True, True, False)
    >>> key_matches("a/**/c", "a/c")
    True
    """
    return _compiled(expr).match(key) is not None
