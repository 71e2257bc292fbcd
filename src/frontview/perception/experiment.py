"""The fault-tolerance experiment: multipath and collisions against eq. (6), measured.

A team of robots drives random smooth paths in a square room with beacon robots
on a circle around its centre. Four :class:`~frontview.perception.localizer.RobotLocalizer`
pipelines run in lockstep on the *same* true paths and the *same* random
numbers (every draw has a fixed shape, so the streams stay aligned):

==================  =====================  ===================
pipeline            faults injected        estimator
==================  =====================  ===================
``clean``           none                   plain eq. (6)
``naive``           generator              plain eq. (6)
``tolerant``        generator              residual tests
``clean_tolerant``  none                   residual tests
==================  =====================  ===================

The headline numbers are ``rms(tolerant) / rms(clean)`` (the cost of the
faults once they are handled), the recall of injected multipath ranges and
collisions in ``tolerant``, and the false-alarm rates (``tolerant`` for
ranges and collisions that did not happen; ``clean_tolerant`` on fault-free
data). ``examples/fault_tolerance_experiment.py`` runs it at full size.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .._validate import FloatArray, positive
from ..errors import ParameterError
from ..rng import make_rng
from .dead_reckoning import OdometryModel, wrap_angle
from .faults import DetectionRates, FaultDetector, FaultGenerator
from .localizer import LocalizerParams, RobotLocalizer
from .ranging import RangingModel

__all__ = ["FaultToleranceReport", "TrialSetup", "beacon_ring", "fault_tolerance_trials"]

PIPELINES = ("clean", "naive", "tolerant", "clean_tolerant")


def _count(owner: str, name: str, value: Any, low: int) -> None:
    if not isinstance(value, int) or isinstance(value, bool) or value < low:
        raise ParameterError(f"{owner}.{name} must be an int >= {low}, got {value!r}")


@dataclass(frozen=True, kw_only=True)
class TrialSetup:
    """The seeded world of :func:`fault_tolerance_trials`.

    Parameters
    ----------
    n_robots : int
        Robots localizing at once (default 200).
    n_steps : int
        Fixes per robot (default 100).
    n_beacons : int
        Beacon robots on a ring of radius ``0.45 * room`` (default 4).
    room : float
        Side of the square room, metres (default 4).
    speed : float
        Robot speed, m/s (default 0.1).
    turn_sigma : float
        Random steering, rad per sqrt(s) (default 0.5).
    ranging, odometry : RangingModel, OdometryModel
    faults : FaultGenerator
        Default: 20 % multipath bursts and a 2 % collision chance per fix.
    detector : FaultDetector
        Residual tests of the ``tolerant`` pipelines.
    """

    n_robots: int = 200
    n_steps: int = 100
    n_beacons: int = 4
    room: float = 4.0
    speed: float = 0.1
    turn_sigma: float = 0.5
    ranging: RangingModel = field(default_factory=RangingModel)
    odometry: OdometryModel = field(default_factory=OdometryModel)
    faults: FaultGenerator = field(
        default_factory=lambda: FaultGenerator(multipath_prob=0.2, collision_prob=0.02)
    )
    detector: FaultDetector = field(default_factory=FaultDetector)

    def __post_init__(self) -> None:
        _count("TrialSetup", "n_robots", self.n_robots, 1)
        _count("TrialSetup", "n_steps", self.n_steps, 1)
        _count("TrialSetup", "n_beacons", self.n_beacons, 1)
        positive("TrialSetup", "room", self.room)
        positive("TrialSetup", "speed", self.speed)
        positive("TrialSetup", "turn_sigma", self.turn_sigma)


def beacon_ring(n_beacons: int, room: float) -> FloatArray:
    """``n_beacons`` positions evenly on a circle of radius ``0.45 room`` about the centre.

    Examples
    --------
    >>> beacon_ring(4, 4.0).round(3).tolist()
    [[3.8, 2.0], [2.0, 3.8], [0.2, 2.0], [2.0, 0.2]]
    """
    a = 2.0 * math.pi * np.arange(n_beacons) / n_beacons
    return room / 2.0 + 0.45 * room * np.stack([np.cos(a), np.sin(a)], axis=-1)


@dataclass(frozen=True, repr=False)
class FaultToleranceReport:
    """Measured outcome of :func:`fault_tolerance_trials`.

    Attributes
    ----------
    rms : dict of str to float
        RMS position error over all fixes, per pipeline, metres.
    ratio : float
        ``rms["tolerant"] / rms["clean"]``.
    rms_identifiable : dict of str to float
        The same RMS over the fixes whose injected faults leave at least three
        sound residuals (the others cannot be isolated by any test).
    ratio_identifiable : float
    n_unidentifiable : int
        Fixes left out of ``rms_identifiable``.
    range_rates : DetectionRates
        Multipath ranges flagged by ``tolerant``, over the ranges heard.
    dead_reckoning_rates : DetectionRates
        Collisions flagged by ``tolerant``, over robot-fixes.
    clean_range_rates, clean_dead_reckoning_rates : DetectionRates
        The same for ``clean_tolerant`` (no faults: only false alarms).
    heading_rms : dict of str to float
        RMS heading error at the last fix, radians.
    n_fixes : int
        Robot-fixes per pipeline.
    seconds_per_fix : dict of str to float
        Wall time per team fix (all robots), per pipeline.
    setup : TrialSetup
    seed : int or None
    """

    rms: dict[str, float]
    ratio: float
    rms_identifiable: dict[str, float]
    ratio_identifiable: float
    n_unidentifiable: int
    range_rates: DetectionRates
    dead_reckoning_rates: DetectionRates
    clean_range_rates: DetectionRates
    clean_dead_reckoning_rates: DetectionRates
    heading_rms: dict[str, float]
    n_fixes: int
    seconds_per_fix: dict[str, float]
    setup: TrialSetup
    seed: int | None

    def summary(self) -> dict[str, Any]:
        """The headline numbers as a flat, JSON-ready dict."""
        return {
            "n_fixes": self.n_fixes,
            "n_beacons": self.setup.n_beacons,
            "multipath_prob": self.setup.faults.multipath_prob,
            "collision_prob": self.setup.faults.collision_prob,
            **{f"rms_{k}_m": v for k, v in self.rms.items()},
            "rms_ratio_tolerant_over_clean": self.ratio,
            "rms_ratio_identifiable": self.ratio_identifiable,
            "n_unidentifiable": self.n_unidentifiable,
            "range_recall": self.range_rates.recall,
            "range_false_alarm_rate": self.range_rates.false_alarm_rate,
            "range_false_alarm_rate_clean": self.clean_range_rates.false_alarm_rate,
            "n_multipath": self.range_rates.true_positives + self.range_rates.false_negatives,
            "collision_recall": self.dead_reckoning_rates.recall,
            "collision_false_alarm_rate": self.dead_reckoning_rates.false_alarm_rate,
            "collision_false_alarm_rate_clean": self.clean_dead_reckoning_rates.false_alarm_rate,
            "n_collisions": self.dead_reckoning_rates.true_positives
            + self.dead_reckoning_rates.false_negatives,
            **{f"heading_rms_{k}_rad": v for k, v in self.heading_rms.items()},
            **{f"seconds_per_fix_{k}": v for k, v in self.seconds_per_fix.items()},
        }

    def __repr__(self) -> str:
        r, d = self.range_rates, self.dead_reckoning_rates
        return (
            f"FaultToleranceReport(fixes={self.n_fixes}, ratio={self.ratio:.3f}, "
            f"range_recall={r.recall:.4f}, range_fa={r.false_alarm_rate:.4f}, "
            f"collision_recall={d.recall:.4f}, collision_fa={d.false_alarm_rate:.4f})"
        )


def _paths(setup: TrialSetup, dt: float, rng: np.random.Generator) -> FloatArray:
    """True poses ``(T + 1, M, 3)``: constant speed, random steering, turned back at walls."""
    m, room = setup.n_robots, setup.room
    poses = np.empty((setup.n_steps + 1, m, 3))
    margin = 0.1 * room
    p = np.column_stack([
        rng.uniform(margin, room - margin, (m, 2)), rng.uniform(-math.pi, math.pi, m)
    ])
    poses[0] = p
    steer = rng.standard_normal((setup.n_steps, m)) * setup.turn_sigma * math.sqrt(dt)
    for step in range(setup.n_steps):  # time steps, vectorised over robots
        to_centre = np.arctan2(room / 2 - p[:, 1], room / 2 - p[:, 0])
        near_wall = np.any((p[:, :2] < margin) | (p[:, :2] > room - margin), axis=1)
        # near a wall, steer halfway back towards the centre
        turn = np.where(near_wall, 0.5 * wrap_angle(to_centre - p[:, 2]), steer[step])
        heading = p[:, 2] + 0.5 * turn
        p = np.column_stack([
            p[:, 0] + setup.speed * dt * np.cos(heading),
            p[:, 1] + setup.speed * dt * np.sin(heading),
            wrap_angle(p[:, 2] + turn),
        ])
        poses[step + 1] = p
    return poses


def _identifiable(loc: RobotLocalizer) -> np.ndarray:
    """Fixes whose injected faults leave three sound residuals: isolable in principle.

    Sound residuals: the ranges heard without multipath, plus two from the dead
    reckoning, or one (across the direction driven) after a collision. With
    fewer than three no test can tell the faults apart from the truth.
    """
    fix = loc.last_fix
    if fix is None:
        raise RuntimeError("the localizer has made no fix yet")
    clean = (fix.ranges.valid & ~fix.injected_multipath).sum(axis=1)
    return clean + np.where(fix.injected_collision, 1, 2) >= 3


def fault_tolerance_trials(
    setup: TrialSetup | None = None, *, seed: int | None = 0
) -> FaultToleranceReport:
    """Run the four pipelines over ``n_robots * (n_steps + 1)`` fixes and measure them.

    Parameters
    ----------
    setup : TrialSetup, optional
    seed : int or None
        Seeds the paths and, identically for every pipeline, the measurement noise.

    Returns
    -------
    FaultToleranceReport

    Examples
    --------
    >>> report = fault_tolerance_trials(TrialSetup(n_robots=10, n_steps=5), seed=1)
    >>> report.n_fixes, bool(report.rms["tolerant"] < report.rms["naive"])
    (60, True)
    """
    s = TrialSetup() if setup is None else setup
    beacons = beacon_ring(s.n_beacons, s.room)
    clean_faults = replace(s.faults, multipath_prob=0.0, collision_prob=0.0)
    base = LocalizerParams(ranging=s.ranging, odometry=s.odometry)
    params = {
        "clean": replace(base, faults=clean_faults, detector=None),
        "naive": replace(base, faults=s.faults, detector=None),
        "tolerant": replace(base, faults=s.faults, detector=s.detector),
        "clean_tolerant": replace(base, faults=clean_faults, detector=s.detector),
    }
    locs = {k: RobotLocalizer(beacons, v) for k, v in params.items()}
    dt = locs["clean"].fix_interval
    paths = _paths(s, dt, make_rng(seed))
    noise_seed = np.random.SeedSequence(seed).spawn(1)[0]
    rngs = {k: np.random.default_rng(noise_seed) for k in PIPELINES}
    sq = dict.fromkeys(PIPELINES, 0.0)
    sq_ok = dict.fromkeys(PIPELINES, 0.0)
    spent = dict.fromkeys(PIPELINES, 0.0)
    n_ok = 0
    est: dict[str, FloatArray] = {}
    for step in range(s.n_steps + 1):  # time steps, vectorised over robots
        for k in PIPELINES:
            start = time.perf_counter()
            est[k] = locs[k].update(step * dt, paths[step], rngs[k])
            spent[k] += time.perf_counter() - start
        ok = _identifiable(locs["tolerant"])
        n_ok += int(ok.sum())
        for k in PIPELINES:
            err2 = np.sum((est[k][:, :2] - paths[step, :, :2]) ** 2, axis=1)
            sq[k] += float(err2.sum())
            sq_ok[k] += float(err2[ok].sum())
    n_fix = s.n_robots * (s.n_steps + 1)
    rms = {k: math.sqrt(v / n_fix) for k, v in sq.items()}
    rms_ok = {k: math.sqrt(v / max(n_ok, 1)) for k, v in sq_ok.items()}
    heading = {
        k: float(np.sqrt(np.mean(wrap_angle(est[k][:, 2] - paths[-1, :, 2]) ** 2)))
        for k in PIPELINES
    }
    return FaultToleranceReport(
        rms=rms,
        ratio=rms["tolerant"] / rms["clean"],
        rms_identifiable=rms_ok,
        ratio_identifiable=rms_ok["tolerant"] / rms_ok["clean"],
        n_unidentifiable=n_fix - n_ok,
        range_rates=locs["tolerant"].range_rates,
        dead_reckoning_rates=locs["tolerant"].dead_reckoning_rates,
        clean_range_rates=locs["clean_tolerant"].range_rates,
        clean_dead_reckoning_rates=locs["clean_tolerant"].dead_reckoning_rates,
        heading_rms=heading,
        n_fixes=n_fix,
        seconds_per_fix={k: v / (s.n_steps + 1) for k, v in spent.items()},
        setup=s,
        seed=seed,
    )

