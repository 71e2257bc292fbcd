"""Glue between the simulator and :mod:`frontview.perception`: who observes, who believes what.

The simulator keeps the true robot states (the commands move them) and, from
a localizer, what the robots believe about themselves (the planner and the
controller use that). These small pure helpers build the views each side
needs, so the simulator's loop stays short:

* :func:`believed_state` is the controller's input: the true body state with
  the pose replaced by the estimate (speeds come from the wheel encoders, so
  they are taken as known);
* :func:`camera_poses` gives the observing cameras' true and believed poses,
  with the pan as the sensor direction: the pan servo's angle relative to the
  body is known exactly, so the believed camera direction is the believed
  heading plus that relative angle;
* :func:`pan_in_belief` turns the pan cameras towards their aim points as
  the robots believe they stand and look: the servo knows its angle relative
  to the body exactly, so the believed pan is the believed heading plus that
  angle, and the turn it commands moves the true pan by the same amount;
* :func:`pose_covariance` reads the localizer's pose covariance (zeros if it
  has none), which the tracker adds to each robot's detections;
* :func:`feed_observers` hands those poses to an estimator that has an
  ``observe_from`` hook (:class:`frontview.perception.TargetEstimator`); robots
  with an empty battery see nothing.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._validate import FloatArray

__all__ = [
    "Localizer", "WithFixedObservers", "believed_state", "camera_poses", "feed_observers",
    "pan_in_belief", "pose_covariance", "reset_state", "sight_lines",
]


@runtime_checkable
class Localizer(Protocol):
    """What the simulator needs from a robot localizer (:mod:`frontview.perception`)."""

    def update(self, t: float, true_poses: Any, rng: np.random.Generator) -> FloatArray:
        """Estimated poses ``(M, 3)`` of the robots at time ``t`` (s) from their true poses."""
        ...


def believed_state(state: FloatArray, believed: FloatArray) -> FloatArray:
    """The body state ``(M, W)`` with its pose columns replaced by ``believed`` ``(M, 3)``.

    Examples
    --------
    >>> believed_state(np.array([[0.0, 0.0, 0.0, 0.3, 0.1]]), np.array([[1.0, 2.0, 0.5]]))
    array([[1. , 2. , 0.5, 0.3, 0.1]])
    """
    out = np.array(state, dtype=np.float64, copy=True)
    out[:, :3] = believed
    return out


def camera_poses(
    state: FloatArray, pan: FloatArray, believed: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """True and believed ``(x, y, pan)`` of every camera, each ``(M, 3)``.

    The believed pan is the believed heading turned by the servo's angle
    relative to the body, ``pan - heading``.

    Examples
    --------
    A robot believed 0.1 m east and 0.2 rad left of its true pose, pan 0.5 rad
    off its body:

    >>> true, bel = camera_poses(np.array([[0.0, 0.0, 1.0]]), np.array([1.5]),
    ...                          np.array([[0.1, 0.0, 1.2]]))
    >>> true, bel
    (array([[0. , 0. , 1.5]]), array([[0.1, 0. , 1.7]]))
    """
    true = np.column_stack([state[:, :2], pan])
    bel = np.column_stack([believed[:, :2], believed[:, 2] + (pan - state[:, 2])])
    return true, bel


def feed_observers(
    estimator: Any, state: FloatArray, pan: FloatArray, believed: FloatArray,
    alive: np.ndarray, targets: FloatArray, world: Any = None,
) -> None:
    """Give ``estimator.observe_from`` the cameras (if it has the hook).

    Robots with an empty battery see nothing, and in a ``world``
    (:class:`frontview.world.Region`) a camera sees only the targets ``(K, 3)``
    in its line of sight.

    Examples
    --------
    >>> from frontview.perception import TargetEstimator
    >>> est = TargetEstimator()
    >>> feed_observers(est, np.zeros((2, 5)), np.zeros(2), np.zeros((2, 3)),
    ...                np.array([True, False]), np.ones((3, 3)))
    >>> est._visible
    array([[ True,  True,  True],
           [False, False, False]])
    """
    hook = getattr(estimator, "observe_from", None)
    if hook is None:
        return
    true, bel = camera_poses(state, pan, believed)
    visible = np.repeat(np.asarray(alive, dtype=bool)[:, None], targets.shape[0], axis=1)
    if world is not None and targets.shape[0]:
        visible &= sight_lines(state[:, :2], targets[:, :2], world)
    hook(true, believed=bel, visible=visible)


def sight_lines(cameras: FloatArray, targets: FloatArray, world: Any) -> np.ndarray:
    """Whether each camera ``(M, 2)`` sees each target ``(K, 2)``: shape ``(M, K)``.

    The answers of :func:`frontview.world.line_of_sight` for all pairs (both
    ends in the free space, no wall edge properly crossed), from the wall
    edges bucketed once per world (:class:`~frontview.world._geometry.EdgeIndex`,
    shared with the scoring): each segment meets only the edges of the cells
    it passes, where a viewshed per target would be rebuilt every step.

    Examples
    --------
    >>> from frontview.world import Region
    >>> room = Region(boundary=[[0, 0], [8, 0], [8, 4], [0, 4]],
    ...               obstacles=[[[3, 1.5], [5, 1.5], [5, 2.5], [3, 2.5]]])
    >>> sight_lines(np.array([[1.0, 2.0], [1.0, 1.5]]),
    ...             np.array([[7.0, 2.0], [7.0, 3.8], [7.0, 1.5], [4.0, 2.0]]), room)
    array([[False,  True, False, False],
           [False, False,  True, False]])
    """
    import shapely

    from .scoring import _sight_lines

    cams = np.asarray(cameras, dtype=np.float64)
    tgt = np.asarray(targets, dtype=np.float64)
    free = world.free_space
    ok = (shapely.intersects_xy(free, cams[:, 0], cams[:, 1])[:, None]
          & shapely.intersects_xy(free, tgt[:, 0], tgt[:, 1])[None, :])
    i, j = np.nonzero(ok)
    if i.size:
        ok[i, j] = ~_sight_lines(world).crosses(cams[i], tgt[j])
    return np.asarray(ok, dtype=bool)


def pan_in_belief(pan: FloatArray, state: FloatArray, believed: FloatArray, aims: FloatArray,
                  max_pan_rate: Any, dt: float) -> FloatArray:
    """New true pan angles after turning towards ``aims`` from the believed poses.

    Parameters
    ----------
    pan : ndarray, shape (M,)
        True pan angles (world frame).
    state : ndarray, shape (M, >=3)
        True body states: only ``pan - heading``, the servo's own angle, is used.
    believed : ndarray, shape (M, 3)
        Believed ``(x, y, heading)``.
    aims : ndarray, shape (M, 2)
        Believed aim points (NaN rows: keep the pan).
    max_pan_rate : float or ndarray
    dt : float

    Examples
    --------
    A robot that believes it faces 0.1 rad more to the left than it does aims
    0.1 rad too far right of a point straight ahead:

    >>> pan_in_belief(np.array([0.0]), np.zeros((1, 3)), np.array([[0.0, 0.0, 0.1]]),
    ...               np.array([[1.0, 0.0]]), np.inf, 0.1).round(6)
    array([-0.1])
    """
    from ..controllers.pan import pan_step

    offset = believed[:, 2] - state[:, 2]  # believed heading minus true: the pose error
    bel_pan = pan + offset
    turned = pan_step(bel_pan, believed, aims, max_pan_rate, dt)
    delta = np.remainder(turned - bel_pan + np.pi, 2.0 * np.pi) - np.pi
    out: FloatArray = np.remainder(pan + delta + np.pi, 2.0 * np.pi) - np.pi
    return out


def pose_covariance(localizer: Any, m: int) -> FloatArray:
    """The localizer's pose covariance ``(M, 3, 3)``; zeros if it reports none."""
    try:
        cov = np.asarray(localizer.covariance, dtype=np.float64)
    except (AttributeError, NotImplementedError, RuntimeError):
        return np.zeros((m, 3, 3))
    return cov if cov.shape == (m, 3, 3) else np.zeros((m, 3, 3))


def reset_state(*parts: Any) -> None:
    """Call ``reset()`` on every part that has one, so each run starts afresh."""
    for part in parts:
        reset = getattr(part, "reset", None)
        if callable(reset):
            reset()


class WithFixedObservers:
    """A target estimator watched by the team's cameras plus observers that stay put.

    The fixed observers (for example the rest of the team R_T, parked where
    they see the scene) know their poses exactly; the simulator's cameras come
    through :meth:`observe_from` as usual and are put first.

    Parameters
    ----------
    inner : object
        An estimator with ``observe_from``, ``estimate`` and ``reset``.
    fixed : array_like, shape (F, 3)
        ``(x, y, sensor_direction)`` of the fixed observers.

    Examples
    --------
    >>> from frontview.perception import TargetEstimator
    >>> est = WithFixedObservers(TargetEstimator(), [[0.0, 0.0, 0.0]])
    >>> est.observe_from(np.array([[1.0, 1.0, 0.5]]), visible=np.array([[False]]))
    >>> est.inner._robots.tolist(), est.inner._visible.tolist()
    ([[1.0, 1.0, 0.5], [0.0, 0.0, 0.0]], [[False], [True]])
    """

    def __init__(self, inner: Any, fixed: Any) -> None:
        from .._validate import as_matrix

        self.inner = inner
        self.fixed = as_matrix(fixed, "fixed", 3)
        self.inner.observe_from(self.fixed)

    def observe_from(
        self, robots: Any, *, believed: Any = None, visible: Any = None, pose_sigma: Any = None
    ) -> None:
        """The team's ``robots`` (see the perception base class), then the fixed observers."""
        rob = np.asarray(robots, dtype=np.float64)[:, :3]
        bel = rob if believed is None else np.asarray(believed, dtype=np.float64)[:, :3]
        n_f = self.fixed.shape[0]
        vis = None
        if visible is not None:
            v = np.asarray(visible, dtype=bool)
            vis = np.concatenate([v, np.ones((n_f, v.shape[1]), dtype=bool)])
        sig = None
        if pose_sigma is not None:
            s = np.broadcast_to(np.asarray(pose_sigma, dtype=np.float64), (rob.shape[0],))
            sig = np.concatenate([s, np.zeros(n_f)])
        self.inner.observe_from(
            np.concatenate([rob, self.fixed]), believed=np.concatenate([bel, self.fixed]),
            visible=vis, pose_sigma=sig,
        )

    def estimate(self, t: float, true_targets: Any, rng: np.random.Generator) -> FloatArray:
        """The inner estimator's estimate."""
        return np.asarray(self.inner.estimate(t, true_targets, rng), dtype=np.float64)

    def reset(self) -> None:
        """Reset the inner estimator (the fixed observers stay)."""
        self.inner.reset()
