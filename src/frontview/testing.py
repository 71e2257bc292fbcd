"""Conformance checkers for the strategies a user writes: run them on yours.

In the manner of Gymnasium's ``check_env``: each checker exercises one
interface with small, fixed inputs and raises :class:`ConformanceError`
naming what failed; the test suite runs them over every registered
implementation.

* :func:`check_policy`: a team policy (``plan(...) -> Plan``);
* :func:`check_body`: a robot body (:class:`frontview.bodies.RobotBody`);
* :func:`check_controller`: a tracking law (:class:`frontview.controllers.Controller`);
* :func:`check_tracker`: a multi-target tracker (``update(scan, views) -> TrackSet``);
* :func:`check_estimator`: an old-style target estimator (``estimate(t, targets, rng)``);
* :func:`check_localizer`: a robot localizer (``update(t, poses, rng)``).

>>> from frontview.bodies import DiscBody
>>> check_body(DiscBody)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .dynamics.unicycle import UnicycleLimits, initial_state
from .errors import FrontviewError
from .evaluation import ViewSpec

__all__ = ["ConformanceError", "check_body", "check_controller", "check_estimator",
           "check_localizer", "check_policy", "check_tracker"]

_SPEC = ViewSpec(0.6, 0.12)


class ConformanceError(FrontviewError, AssertionError):
    """An implementation breaks its interface; the message says how."""


def _require(ok: Any, message: str) -> None:
    if not bool(ok):
        raise ConformanceError(message)


def check_policy(make: Callable[[], Any], *, spec: ViewSpec = _SPEC) -> None:
    """Check a team policy; ``make()`` returns a fresh one (twice: determinism).

    Checks: ``plan`` returns a plan whose ``robot_goals()`` is ``(M, 2)`` and
    ``observer()`` is ``(K,)`` with robots in range; robots marked unavailable
    observe nothing; K = 0 works; the previous plan is accepted back; the same
    inputs give the same plan; the inputs are not modified.
    """
    robots = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 1.0], [0.0, 2.0, -1.0], [2.0, 2.0, 3.0]])
    targets = np.array([[1.0, 1.0, 0.3], [1.2, 0.9, 0.5], [3.0, -1.0, 2.0]])
    before = (robots.copy(), targets.copy())
    avail = np.array([True, False, True, True])
    policy = make()
    plan = policy.plan(robots, targets, available=avail, energy_used=np.zeros(4), previous=None)
    goals = np.asarray(plan.robot_goals(), dtype=float)
    obs = np.asarray(plan.observer())
    _require(goals.shape == (4, 2), f"robot_goals() must be (M, 2) = (4, 2), got {goals.shape}")
    _require(obs.shape == (3,) and obs.dtype.kind in "iu",
             f"observer() must be (K,) = (3,) integers, got {obs.shape} {obs.dtype}")
    _require(np.all((obs >= -1) & (obs < 4)), f"observer() must be in [-1, M), got {obs}")
    _require(not np.any(obs == 1), "an unavailable robot (available=False) observes a target")
    _require(np.all(np.isfinite(goals[obs[obs >= 0]])), "an observing robot has no goal")
    _require(np.array_equal(robots, before[0]) and np.array_equal(targets, before[1]),
             "plan() modified its inputs")
    again = policy.plan(robots, targets, available=avail, energy_used=np.zeros(4),
                        previous=plan)
    _require(np.asarray(again.robot_goals()).shape == (4, 2), "a plan fed back as previous fails")
    twin = make().plan(robots, targets, available=avail, energy_used=np.zeros(4), previous=None)
    _require(np.array_equal(np.asarray(twin.robot_goals()), goals, equal_nan=True)
             and np.array_equal(np.asarray(twin.observer()), obs),
             "the same inputs gave different plans")
    empty = make().plan(robots, np.zeros((0, 3)), available=avail, energy_used=np.zeros(4))
    _require(np.asarray(empty.observer()).shape == (0,), "K = 0 must give an empty observer()")
    _require(np.asarray(empty.robot_goals()).shape == (4, 2), "K = 0 must still give (M, 2) goals")


def check_body(cls: Any, *, limits: UnicycleLimits | None = None, dt: float = 0.05) -> None:
    """Check a robot-body class (:class:`frontview.bodies.RobotBody`).

    Checks: rows of width 5 at rest from ``initial_state``; a zero command
    leaves a body at rest where it is; ``halt`` rows stay put with zero
    speeds; distance and turn are finite and >= 0 and the distance bounds the
    displacement; ``max_speed`` is respected; ``to_goals`` brings a body to a
    still goal; ``take`` keeps the rows' limits; ``exact_velocity`` bodies move
    by ``v dt`` under ``to_velocity``.
    """
    from .bodies.base import RobotBody
    from .controllers.tracking import TrackingController

    _require(isinstance(cls, type) and issubclass(cls, RobotBody),
             f"{cls!r} must be a RobotBody subclass")
    _require(isinstance(cls.name, str) and cls.name, f"{cls.__name__}.name must be set")
    lim = UnicycleLimits() if limits is None else limits
    body = cls(lim)
    poses = np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 2.0], [-1.0, 0.5, -2.5]])
    state = body.initial_state(poses)
    _require(state.shape == (3, 5) and np.allclose(state[:, 3:], 0.0),
             f"initial_state must give rows (x, y, heading, 0, 0), got {state}")
    still = body.step(state, np.zeros((3, 2)), dt)
    _require(np.allclose(still.state[:, :2], poses[:, :2]), "a zero command moved a body at rest")
    cmd = body.to_velocity(state, np.array([[0.2, 0.0], [0.0, 0.2], [-0.2, 0.1]]), dt)
    _require(np.shape(cmd) == (3, 2) and np.all(np.isfinite(cmd)),
             "to_velocity must give finite (n, 2) commands")
    moved = state
    for _ in range(5):
        stepped = body.step(moved, cmd, dt, halt=np.array([False, True, False]))
        _require(np.array_equal(stepped.state[1, :2], moved[1, :2])
                 and np.all(stepped.state[1, 3:] == 0.0), "a halted robot moved")
        disp = np.hypot(*(stepped.state[:, :2] - moved[:, :2]).T)
        _require(np.all(np.isfinite(stepped.distance)) and np.all(stepped.distance >= 0)
                 and np.all(stepped.turned >= 0), "distance and turned must be finite, >= 0")
        _require(np.all(disp <= stepped.distance + 1e-12), "distance < displacement in a step")
        vmax = np.broadcast_to(np.asarray(lim.max_speed, dtype=float), (3,))
        _require(np.all(disp <= vmax * dt * (1 + 1e-9)), "a body exceeded max_speed")
        moved = stepped.state
    if cls.exact_velocity:
        v = np.array([[0.1, 0.05], [0.0, 0.0], [-0.05, 0.0]])
        out = body.step(state, body.to_velocity(state, v, dt), dt).state
        _require(np.allclose(out[:, :2], state[:, :2] + v * dt),
                 "exact_velocity is True but to_velocity does not move by v dt")
    goal = np.array([[0.5, 0.5], [0.5, 0.5], [0.5, 0.5]])
    run = state
    ctrl = TrackingController()
    for _ in range(round(40.0 / dt)):
        run = body.step(run, body.to_goals(run, goal, np.zeros((3, 2)), ctrl, dt), dt).state
    _require(np.hypot(*(run[:, :2] - goal).T).max() < 0.02,
             f"to_goals did not bring the bodies to a still goal: {run[:, :2]}")
    part = body.take(np.array([2]))
    _require(isinstance(part, cls), "take() must return the same kind of body")


def check_controller(controller: Any) -> None:
    """Check a tracking controller: shapes, idle rows, a robot on its still goal, convergence."""
    from .controllers.base import Controller
    from .dynamics.unicycle import unicycle_step

    _require(isinstance(controller, Controller), f"{controller!r} must be a Controller")
    lim = UnicycleLimits()
    state = initial_state([[0, 0, 0], [1, 1, 1], [2, 0, -2]])
    goals = np.array([[1.0, 0.0], [np.nan, np.nan], [0.0, 0.0]])
    out = controller.command(state, goals, np.zeros((3, 2)), lim)
    _require(np.shape(out) == (3, 2) and np.all(np.isfinite(out)), "commands must be finite (M, 2)")
    _require(np.all(np.asarray(out)[1] == 0.0), "a robot without a goal must get (0, 0)")
    on = controller.command(initial_state([[0.3, -0.2, 1.0]]), np.array([[0.3, -0.2]]),
                            np.zeros((1, 2)), lim)
    _require(np.all(np.asarray(on) == 0.0), "a robot on its still goal must get (0, 0)")
    xs = np.linspace(-1.0, 1.0, 5)
    x, y, h = np.meshgrid(xs, xs, np.linspace(-math.pi, math.pi, 4, endpoint=False))
    s = initial_state(np.column_stack([x.ravel(), y.ravel(), h.ravel()]))
    zero = np.zeros((len(s), 2))
    for _ in range(1000):
        s = unicycle_step(s, controller.command(s, zero, zero, lim), lim, 0.02).state
    _require(np.hypot(s[:, 0], s[:, 1]).max() < 0.02, "a still goal was not reached in 20 s")


def check_estimator(make: Callable[[], Any]) -> None:
    """Check a target estimator; ``make()`` returns a fresh one.

    Checks: ``estimate`` returns finite ``(K, 3)``; K = 0 works; the same seed
    gives the same estimates; ``reset`` (if any) restores the first answer.
    """
    truth = np.array([[0.0, 0.0, 0.5], [2.0, 1.0, -1.0]])
    est = make()
    first = [np.asarray(est.estimate(0.5 * i, truth + 0.1 * i, np.random.default_rng(i)))
             for i in range(3)]
    for out in first:
        _require(out.shape == (2, 3), f"estimate must be (K, 3) = (2, 3), got {out.shape}")
    again = make()
    second = [np.asarray(again.estimate(0.5 * i, truth + 0.1 * i, np.random.default_rng(i)))
              for i in range(3)]
    _require(all(np.array_equal(a, b, equal_nan=True) for a, b in zip(first, second,
                                                                       strict=True)),
             "the same inputs and seeds gave different estimates")
    if callable(getattr(est, "reset", None)):
        est.reset()
        redo = np.asarray(est.estimate(0.0, truth, np.random.default_rng(0)))
        _require(np.array_equal(redo, first[0], equal_nan=True), "reset() did not start afresh")
    none = np.asarray(make().estimate(0.0, np.zeros((0, 3)), np.random.default_rng(0)))
    _require(none.shape == (0, 3), f"K = 0 must give (0, 3), got {none.shape}")


def check_tracker(make: Callable[[], Any]) -> None:
    """Check a multi-target tracker; ``make()`` returns a fresh one.

    Feeds one camera at the origin (looking along +x, all-round, 10 m reach)
    two still targets, then silence. Checks: ``update`` returns a track set
    with ``ids``, ``confirmed`` and ``positions()``; both targets get
    confirmed tracks within 10 scans, within 0.1 m of the truth, with
    distinct identities that stay the same while the targets are seen; with
    the targets gone (and in view) every track dies within 5 s; the same
    scans give the same tracks; ``reset`` starts afresh.
    """
    from .sensors import CameraScan, Viewpoints

    views = Viewpoints(np.zeros((1, 3)), np.zeros((1, 3, 3)), np.array([True]))
    truth = np.array([[2.0, 0.5], [3.0, -1.0]])

    def scan(t: float, pts: np.ndarray) -> Any:
        n = len(pts)
        return CameraScan(t, pts, np.full(n, np.nan), np.full(n, 0.02), 0.1,
                          np.zeros(n, dtype=np.int64), 1, fov=None, max_range=10.0)

    def run(trk: Any) -> list[Any]:
        rng = np.random.default_rng(0)
        out = []
        for i in range(60):
            pts = truth + rng.normal(0.0, 0.02, truth.shape) if i < 10 else np.zeros((0, 2))
            out.append(trk.update(scan(0.1 * i, pts), views))
        return out

    trk = make()
    first = run(trk)
    for name in ("ids", "confirmed"):
        _require(hasattr(first[0], name), f"update() must return a track set with .{name}")
    seen = first[9]
    conf = np.asarray(seen.confirmed, dtype=bool)
    _require(conf.sum() == 2, f"two seen targets must give two confirmed tracks, got {conf.sum()}")
    pos = np.asarray(seen.positions())[conf]
    err = np.hypot(*(pos[:, None, :] - truth[None]).transpose(2, 0, 1)).min(axis=0)
    _require(np.all(err < 0.1), f"tracks must lie within 0.1 m of the targets, got {err}")
    ids = np.asarray(seen.ids)[conf]
    _require(len(set(ids.tolist())) == 2, "two targets must have distinct identities")
    early = first[5]
    early_ids = set(np.asarray(early.ids)[np.asarray(early.confirmed, dtype=bool)].tolist())
    _require(early_ids <= set(ids.tolist()), "identities changed while the targets were seen")
    _require(len(first[-1].ids) == 0, "tracks of targets gone (in view) must die within 5 s")
    again = run(make())
    _require(all(np.array_equal(np.asarray(a.ids), np.asarray(b.ids))
                 for a, b in zip(first, again, strict=True)), "the same scans gave other tracks")
    if callable(getattr(trk, "reset", None)):
        trk.reset()
        redo = run(trk)
        _require(np.array_equal(np.asarray(redo[9].ids), np.asarray(seen.ids)),
                 "reset() did not start afresh")


def check_localizer(make: Callable[[], Any]) -> None:
    """Check a robot localizer: finite ``(M, 3)`` poses, determinism for a seed."""
    poses = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, 1.0], [0.2, 1.5, -2.0]])

    def run() -> list[np.ndarray]:
        loc, rng = make(), np.random.default_rng(3)
        return [np.asarray(loc.update(0.1 * i, poses + 0.01 * i, rng)) for i in range(5)]

    first, second = run(), run()
    for out in first:
        _require(out.shape == (3, 3) and np.all(np.isfinite(out)),
                 f"update must give finite (M, 3) poses, got {out.shape}")
    _require(all(np.array_equal(a, b) for a, b in zip(first, second, strict=True)),
             "the same seed gave different poses")
