"""The result of a simulation: every recorded quantity over time, saved as ``.npz``.

Robots (cameras) and targets are numbered from 0 in every array; plots, file
names and the paper number them from 1, so camera 1 is ``robots[:, 0]``.

In a world with targets that come and go (:mod:`frontview.sim.visitors`), K
counts every target that appears during the run; :attr:`Trace.active` says
which are present at each sample, and an absent target has NaN pose and
evaluation and no observer.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._io import atomic_path
from .._validate import FloatArray
from ..errors import ParameterError, ScenarioError
from ..evaluation import ViewSpec
from ..world.region import Region

__all__ = ["TRACE_ARRAYS", "Trace"]

#: the array fields of a :class:`Trace`, in file order
TRACE_ARRAYS = (
    "t",
    "robots",
    "targets",
    "goals",
    "observer",
    "camera_eval",
    "target_eval",
    "single_camera_best",
    "single_camera_goal",
    "energy",
    "distance",
    "available",
    "plan_times",
    "active",
    "robots_estimated",
    "targets_estimated",
    "gospa",
    "target_track",
    "tracks_confirmed",
)

#: arrays a trace may lack: older files, and the reference quantities before
#: :func:`frontview.metrics.with_reference` computes them; see :meth:`Trace.load`
OPTIONAL_ARRAYS = ("active", "robots_estimated", "targets_estimated", "single_camera_best",
                   "single_camera_goal", "gospa", "target_track", "tracks_confirmed")

#: meta_json keys that are typed fields of a :class:`Trace`
_TYPED_META = ("spec", "world", "threshold")


@dataclass(frozen=True, kw_only=True, repr=False)
class Trace:
    """What a simulation recorded, sample by sample (T samples, M robots, K targets).

    Attributes
    ----------
    t : ndarray, shape (T,)
        Sample times, s.
    robots : ndarray, shape (T, M, 4)
        ``x, y, heading, pan`` of each robot (m, rad; pan in the world frame).
    targets : ndarray, shape (T, K, 3)
        True target poses ``x, y, phi``; NaN while a target is absent.
    goals : ndarray, shape (T, M, 2)
        Each robot's current goal; NaN when it has none (released, or its
        battery is empty).
    observer : ndarray of int, shape (T, K)
        The robot observing target k, -1 when none.
    camera_eval : ndarray, shape (T, M)
        Eq. (5) at robot m's actual position for the targets it observes (0
        for a target outside the field of view at the actual pan, when the
        view spec has one); NaN when it observes none.
    target_eval : ndarray, shape (T, K)
        Eq. (3) of target k from its observer's actual pose; 0 when unobserved,
        NaN while absent. In a world, 0 where the line of sight is blocked.
    single_camera_best : ndarray, shape (T,), or None
        The best evaluation one camera could have of all targets at once
        (eq. 5 at the optimum of eq. 4): the top plots of Figs. 5 and 7. NaN
        where not computed (more targets than the limit). A reference
        quantity: :func:`frontview.metrics.with_reference` computes it (None
        before; :func:`frontview.scenario.simulate` returns traces with it).
    single_camera_goal : ndarray, shape (T, 2), or None
        Where that camera would stand (the small circles of Figs. 4 and 6).
    energy : ndarray, shape (T, M)
        Cumulative energy used, J.
    distance : ndarray, shape (T, M)
        Cumulative path length, m (integrated at every step, so exact even when
        samples are sparser than steps).
    available : ndarray of bool, shape (T, M)
        False once a robot's battery is empty.
    plan_times : ndarray, shape (P,)
        Times of the planning steps (every ``dT``).
    active : ndarray of bool, shape (T, K)
        Whether target k is present in S at each sample; default (and in runs
        without a world) all True where the pose is finite.
    robots_estimated : ndarray, shape (T, M, 3)
        The robots' own estimates of ``x, y, heading`` (the localizer's, made
        every step): what the planner and the controller used. Default (and
        with perfect localization) ``robots[..., :3]``.
    targets_estimated : ndarray, shape (T, K, 3)
        The estimate of each target from the latest planning step (held
        between planning steps: what the planner used); NaN while a target is
        absent. At a planning step it is compared with the truth by
        :func:`frontview.metrics.target_position_rmse`. Default (and with
        perfect perception at the planning steps) ``targets``.
    gospa : ndarray, shape (T,), or None
        With a tracker: GOSPA between the present true targets and the
        confirmed tracks at each sample (:mod:`frontview.perception.gospa`,
        cut-off and order in ``meta["tracking"]``). None without one.
    target_track : ndarray of int, shape (T, K), or None
        With a tracker: the identity of the confirmed track matched to target
        k at each sample (GOSPA's assignment), -1 for none: what identity
        switches, purity and the time to a first track are computed from.
    tracks_confirmed : ndarray of int, shape (T,), or None
        With a tracker: the number of confirmed tracks.
    spec : ViewSpec
        The evaluation model the run was scored with.
    world : Region or None
        The region S of the run; None: the open plane.
    threshold : float
        The evaluation that counts as a good view (the policy's threshold;
        default 0.5, the paper's).
    meta : dict
        JSON-able description of the rest: scenario name, ``dt``, ``plan_dt``,
        policy, controller, bodies, seed and so on; in a world also
        ``navigation`` (the robots' ``radius`` and the navigator's settings).
    """

    t: FloatArray
    robots: FloatArray
    targets: FloatArray
    goals: FloatArray
    observer: np.ndarray
    camera_eval: FloatArray
    target_eval: FloatArray
    energy: FloatArray
    distance: FloatArray
    available: np.ndarray
    plan_times: FloatArray
    active: np.ndarray | None = None
    robots_estimated: FloatArray | None = None
    targets_estimated: FloatArray | None = None
    single_camera_best: FloatArray | None = None
    single_camera_goal: FloatArray | None = None
    gospa: FloatArray | None = None
    target_track: np.ndarray | None = None
    tracks_confirmed: np.ndarray | None = None
    spec: ViewSpec
    world: Region | None = None
    threshold: float = 0.5
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n_t = len(self.t)
        if self.active is None:
            present = np.isfinite(np.asarray(self.targets)[..., 0])
            object.__setattr__(self, "active", present)
        # traces without perception (older files, perfect runs) believed the truth
        if self.robots_estimated is None:
            object.__setattr__(self, "robots_estimated", np.asarray(self.robots)[..., :3].copy())
        if self.targets_estimated is None:
            object.__setattr__(self, "targets_estimated", np.array(self.targets, copy=True))
        if not isinstance(self.spec, ViewSpec):
            raise ParameterError(f"Trace.spec must be a ViewSpec, got {self.spec!r}")
        if self.world is not None and not isinstance(self.world, Region):
            raise ParameterError(f"Trace.world must be a Region or None, got {self.world!r}")
        for name in TRACE_ARRAYS:
            if name == "plan_times":
                continue
            arr = getattr(self, name)
            if arr is None and name in OPTIONAL_ARRAYS:
                continue
            if not isinstance(arr, np.ndarray) or len(arr) != n_t:
                raise ParameterError(
                    f"Trace.{name} must be an array with {n_t} samples, got shape "
                    f"{np.shape(arr)}"
                )
        want = np.shape(self.targets)[:2]
        act = np.asarray(self.active)
        if act.shape != want or act.dtype != bool:
            raise ParameterError(
                f"Trace.active must be a bool array of shape {want}, got "
                f"{act.dtype} of shape {act.shape}"
            )
        for name, like in (("robots_estimated", (*np.shape(self.robots)[:2], 3)),
                           ("targets_estimated", np.shape(self.targets))):
            if np.shape(getattr(self, name)) != tuple(like):
                raise ParameterError(f"Trace.{name} must have shape {tuple(like)}, got "
                                 f"{np.shape(getattr(self, name))}")
        if self.target_track is not None and np.shape(self.target_track) != want:
            raise ParameterError(f"Trace.target_track must have shape {want}, got "
                                 f"{np.shape(self.target_track)}")

    @property
    def n_robots(self) -> int:
        """M, the number of robots."""
        return int(self.robots.shape[1])

    @property
    def n_targets(self) -> int:
        """K, the number of targets."""
        return int(self.targets.shape[1])

    @property
    def present(self) -> np.ndarray:
        """:attr:`active` as an array (never None), shape (T, K)."""
        return np.asarray(self.active, dtype=bool)

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        name = self.meta.get("name", "?")
        span = f"{self.t[0]:.3g}..{self.t[-1]:.3g} s" if len(self.t) else "empty"
        return (
            f"Trace(name={name!r}, samples={len(self)}, t={span}, robots={self.n_robots}, "
            f"targets={self.n_targets})"
        )

    def arrays(self) -> dict[str, np.ndarray]:
        """The array fields by name (those that are None left out)."""
        return {name: getattr(self, name) for name in TRACE_ARRAYS
                if getattr(self, name) is not None}

    def same_arrays(self, other: Trace) -> bool:
        """Whether every array of both is identical (NaN equal to NaN), bit for bit."""
        mine, theirs = self.arrays(), other.arrays()
        if mine.keys() != theirs.keys():
            return False
        return all(
            a.shape == b.shape and a.dtype == b.dtype
            and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
            for a, b in ((mine[n], theirs[n]) for n in mine)
        )

    def equals(self, other: Trace) -> bool:
        """Whether the arrays, spec, world, threshold and metadata are all identical."""
        return (self.meta == other.meta and self.spec == other.spec
                and self.threshold == other.threshold
                and _world_dict(self.world) == _world_dict(other.world)
                and self.same_arrays(other))

    def _meta_json(self) -> dict[str, Any]:
        spec = self.spec
        return {
            **self.meta,
            "spec": {"d_opt": spec.d_opt, "sigma": spec.sigma,
                     "facing_offset": spec.facing_offset, "fov": spec.fov,
                     "max_range": spec.max_range},
            "world": _world_dict(self.world),
            "threshold": self.threshold,
        }

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the trace to ``path`` as a compressed ``.npz``, atomically.

        The metadata goes in as a JSON string (``meta_json``), so loading needs
        no pickles.
        """
        payload: dict[str, Any] = dict(self.arrays())
        payload["meta_json"] = np.array(json.dumps(self._meta_json(), sort_keys=True))
        with atomic_path(path) as tmp, open(tmp, "wb") as fh:
            np.savez_compressed(fh, **payload)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Trace:
        """Read a trace written by :meth:`save`.

        Raises
        ------
        ValueError
            If the file lacks one of :data:`TRACE_ARRAYS`.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> from frontview.sim.trace import _example_trace
        >>> with tempfile.TemporaryDirectory() as d:
        ...     p = pathlib.Path(d) / "trace.npz"
        ...     _example_trace().save(p)
        ...     Trace.load(p)
        Trace(name='example', samples=2, t=0..0.1 s, robots=1, targets=1)
        """
        with np.load(path, allow_pickle=False) as data:
            missing = [n for n in (*TRACE_ARRAYS, "meta_json")
                       if n not in data.files and n not in OPTIONAL_ARRAYS]
            if missing:
                raise ScenarioError(
                    f"{os.fspath(path)} is not a frontview trace: missing {missing}")
            arrays = {name: data[name] for name in TRACE_ARRAYS if name in data.files}
            meta = json.loads(str(data["meta_json"]))
        typed = {key: meta.pop(key, None) for key in _TYPED_META}
        if not typed["spec"]:
            raise ScenarioError(f"{os.fspath(path)} is not a frontview trace: it has no view spec")
        spec = ViewSpec(**typed["spec"])
        world = (None if typed["world"] is None
                 else Region.from_mapping(typed["world"], where=f"{os.fspath(path)}: world"))
        threshold = 0.5 if typed["threshold"] is None else float(typed["threshold"])
        return cls(**arrays, spec=spec, world=world, threshold=threshold, meta=meta)


def _example_trace() -> Trace:
    """A two-sample trace of one still robot and target, for examples."""
    return Trace(
        t=np.array([0.0, 0.1]),
        robots=np.zeros((2, 1, 4)),
        targets=np.tile([[[0.0, 2.0, -np.pi / 2]]], (2, 1, 1)),
        goals=np.zeros((2, 1, 2)),
        observer=np.zeros((2, 1), dtype=np.int64),
        camera_eval=np.ones((2, 1)),
        target_eval=np.ones((2, 1)),
        single_camera_best=np.ones(2),
        single_camera_goal=np.zeros((2, 2)),
        energy=np.zeros((2, 1)),
        distance=np.zeros((2, 1)),
        available=np.ones((2, 1), dtype=bool),
        plan_times=np.array([0.0]),
        spec=ViewSpec(2.0, 0.4),
        meta={"name": "example"},
    )


def _world_dict(world: Region | None) -> Any:
    return None if world is None else world.to_mapping()
