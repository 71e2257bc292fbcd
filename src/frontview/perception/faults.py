"""Fault-tolerant localization: residual tests that detect and isolate faults (ref. [5]).

Two faults break the Millibots' eq. (6) (Appendix, ref. [5]):

* **multipath ranges**: the direct ultrasonic wavefront is cancelled and a
  reflection is heard, so a range is too long by tens of centimetres or more;
* **dead-reckoning faults**: after a collision with an unseen obstacle the
  wheels turn while the body does not move, so the odometer reports travel that
  did not happen.

Detection and isolation use the chi-square property of the fix: when every
measurement follows the model, the minimum ``J`` of eq. (6) is chi-square with
``dof = n_residuals - 2`` degrees of freedom.

* **Detection**: the no-fault fix fails its test at level ``alpha``.
* **Isolation**: :func:`fault_tolerant_position` forms every hypothesis "these
  ranges are faulty" (up to ``max_range_faults`` of them) combined with one of
  three statements about the dead reckoning: sound; *phantom travel* (an
  unknown extra distance along the direction driven, the collision signature:
  one prior residual dropped); or faulty (both dropped). It solves eq. (6)
  under all of them in one batched call and keeps the least penalised,
  ``J + penalty * residuals_dropped`` with ``penalty = chi2_1(1 - alpha)``
  (6.63 at ``alpha = 0.01``): a measurement is only given up when that lowers
  ``J`` by more than a one-degree test would tolerate.
* **Physical checks** (``one_sided``): multipath only lengthens a path, so an
  excluded range must read long at the hypothesis's position; phantom travel
  puts the dead reckoning ahead along the direction driven, by no more than the
  travel the odometer reported; declaring the dead reckoning faulty may move
  the fix by at most that travel plus ``dead_reckoning_gate`` (the odometer
  cannot have gone wrong by much more than it drove; a range-only fix far
  away fits its ranges by coincidence, multipath ones included). Hypotheses
  that break these checks are dropped.

A hypothesis needs a spare residual to be testable (``dof >= 1``), except the
fall-back "every range is faulty, trust the dead reckoning". Fault sizes the
test can see scale with ``sigma_b`` (about 5 mm after averaging five pings);
the generator's smallest multipath excess (:class:`FaultGenerator`) sets what
counts as a fault in the measured rates.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._stats import chi2_ppf
from .._validate import FloatArray, as_points, non_negative, positive
from ..errors import InputShapeError, ParameterError, ParameterTypeError
from .localization import LocalizationResult, Start, maximum_likelihood_position

__all__ = [
    "DetectionRates",
    "FaultDetector",
    "FaultGenerator",
    "FaultTolerantFix",
    "detection_rates",
    "fault_tolerant_position",
]


def _probability(owner: str, name: str, value: float) -> None:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not (0.0 <= value <= 1.0):
        raise ParameterError(f"{owner}.{name} must be in [0, 1], got {value!r}")


def _interval(owner: str, name: str, value: Any) -> None:
    ok = (
        isinstance(value, tuple) and len(value) == 2
        and all(isinstance(v, (int, float)) and math.isfinite(v) for v in value)
        and 0.0 <= value[0] <= value[1]
    )
    if not ok:
        raise ParameterError(f"{owner}.{name} must be a tuple (low, high) with 0 <= low <= high, "
                         f"got {value!r}")


@dataclass(frozen=True, kw_only=True)
class FaultGenerator:
    """Seeded source of multipath ranges and collision faults.

    Parameters
    ----------
    multipath_prob : float
        Probability that a listener-beacon burst is multipath (default 0).
    multipath_excess : tuple of float
        Uniform range of the excess path length of a multipath burst, metres
        (default (0.1, 1.0): a reflection off a wall or obstacle beside the path).
    collision_prob : float
        Probability per localizer update that a moving robot collides (default 0).
    collision_travel : tuple of float
        Uniform range of the phantom travel the odometer reports, metres
        (default (0.05, 0.25)).

    Every draw has a fixed shape whatever the probabilities, so a faulty and a
    fault-free run with the same seed share all their other noise.

    Examples
    --------
    >>> gen = FaultGenerator(multipath_prob=0.2)
    >>> excess = gen.multipath((1000, 4), np.random.default_rng(0))
    >>> round(float((excess > 0).mean()), 2), bool(excess[excess > 0].min() >= 0.1)
    (0.2, True)
    >>> FaultGenerator(multipath_prob=1.5)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: FaultGenerator.multipath_prob must be in [0, 1], got 1.5
    """

    multipath_prob: float = 0.0
    multipath_excess: tuple[float, float] = (0.1, 1.0)
    collision_prob: float = 0.0
    collision_travel: tuple[float, float] = (0.05, 0.25)

    def __post_init__(self) -> None:
        _probability("FaultGenerator", "multipath_prob", self.multipath_prob)
        _probability("FaultGenerator", "collision_prob", self.collision_prob)
        _interval("FaultGenerator", "multipath_excess", self.multipath_excess)
        _interval("FaultGenerator", "collision_travel", self.collision_travel)

    def multipath(self, shape: tuple[int, ...], rng: np.random.Generator) -> FloatArray:
        """Excess path per burst, shape ``shape``; 0 where the burst is clean."""
        hit = rng.random(shape) < self.multipath_prob
        size = rng.uniform(*self.multipath_excess, size=shape)
        return np.where(hit, size, 0.0)

    def collisions(self, n: int, rng: np.random.Generator) -> FloatArray:
        """Phantom odometer travel for ``n`` robots; 0 where no collision."""
        hit = rng.random(n) < self.collision_prob
        size = rng.uniform(*self.collision_travel, size=n)
        return np.where(hit, size, 0.0)


@dataclass(frozen=True, kw_only=True)
class FaultDetector:
    """Residual-test settings of :func:`fault_tolerant_position`.

    Parameters
    ----------
    alpha : float
        Size of each chi-square consistency test, in (0, 1) (default 0.01):
        the share of fault-free fixes whose no-fault hypothesis is rejected.
    max_range_faults : int or None
        Most ranges one fix may declare faulty (default None: any number that
        leaves the fix testable).
    dead_reckoning : bool
        Also test the dead-reckoning fault hypotheses (default True).
    start : {"multistart", "dead-reckoning"}
        Seeds of each hypothesis's eq. (6) solve.
    n_refine : int
        Seeds refined per hypothesis (default 2).
    penalty : float or None
        Cost per dropped residual when ranking hypotheses; None (default) is
        ``chi2.ppf(1 - alpha, 1)``.
    one_sided : bool
        Apply the physical checks of the module docstring (default True).
    dead_reckoning_gate : float
        Metres (default 0.1): the "faulty" hypothesis may move the fix from the
        dead reckoning by at most the ``travel`` reported plus this.

    Examples
    --------
    >>> FaultDetector(alpha=0.0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: FaultDetector.alpha must be in (0, 1), got 0.0
    """

    alpha: float = 0.01
    max_range_faults: int | None = None
    dead_reckoning: bool = True
    start: Start = "multistart"
    n_refine: int = 2
    penalty: float | None = None
    one_sided: bool = True
    dead_reckoning_gate: float = 0.1

    def __post_init__(self) -> None:
        if not isinstance(self.alpha, float) or not (0.0 < self.alpha < 1.0):
            raise ParameterError(f"FaultDetector.alpha must be in (0, 1), got {self.alpha!r}")
        mrf = self.max_range_faults
        if mrf is not None and (not isinstance(mrf, int) or isinstance(mrf, bool) or mrf < 0):
            raise ParameterError(f"FaultDetector.max_range_faults must be an int >= 0, got {mrf!r}")
        if not isinstance(self.dead_reckoning, bool):
            raise ParameterTypeError(
                f"FaultDetector.dead_reckoning must be a bool, got {self.dead_reckoning!r}"
            )
        if self.start not in ("multistart", "dead-reckoning"):
            raise ParameterError(
                f"FaultDetector.start must be 'multistart' or 'dead-reckoning', got {self.start!r}"
            )
        if not isinstance(self.n_refine, int) or self.n_refine < 1:
            raise ParameterError(
                f"FaultDetector.n_refine must be an int >= 1, got {self.n_refine!r}"
            )
        if self.penalty is not None:
            positive("FaultDetector", "penalty", self.penalty)
        non_negative("FaultDetector", "dead_reckoning_gate", self.dead_reckoning_gate)
        if not isinstance(self.one_sided, bool):
            raise ParameterTypeError(
                f"FaultDetector.one_sided must be a bool, got {self.one_sided!r}"
            )

    @property
    def exclusion_penalty(self) -> float:
        """Cost added per excluded residual when ranking hypotheses (see ``penalty``)."""
        return float(chi2_ppf(1.0 - self.alpha, 1)) if self.penalty is None else self.penalty

    def hypotheses(self, n_beacons: int) -> tuple[np.ndarray, np.ndarray]:
        """The hypothesis table; row 0 is "no fault".

        Returns
        -------
        excluded : ndarray of bool, shape (H, B)
            Ranges each hypothesis declares faulty.
        prior_mode : ndarray of int, shape (H,)
            What it says of the dead reckoning: 0 sound, 1 phantom travel along
            the direction driven (one residual dropped), 2 faulty (both dropped).
        """
        mrf = self.max_range_faults
        sets = [
            c for k in range(min(n_beacons if mrf is None else mrf, n_beacons) + 1)
            for c in itertools.combinations(range(n_beacons), k)
        ]
        modes = (0, 1, 2) if self.dead_reckoning else (0,)
        excluded = np.zeros((len(sets) * len(modes), n_beacons), dtype=bool)
        prior_mode = np.zeros(len(sets) * len(modes), dtype=int)
        for h, (mode, combo) in enumerate(itertools.product(modes, sets)):
            excluded[h, list(combo)] = True
            prior_mode[h] = mode
        return excluded, prior_mode


@dataclass(frozen=True, repr=False)
class FaultTolerantFix:
    """Result of :func:`fault_tolerant_position` for N robots and B beacons.

    Attributes
    ----------
    position : ndarray, shape (N, 2)
        Eq. (6) estimate under the chosen hypothesis.
    covariance : ndarray, shape (N, 2, 2)
    range_fault : ndarray of bool, shape (N, B)
        Ranges isolated as faulty (excluded by the chosen hypothesis).
    dead_reckoning_fault : ndarray of bool, shape (N,)
        Dead reckoning isolated as faulty.
    dead_reckoning_mode : ndarray of int, shape (N,)
        0 sound, 1 phantom travel along the direction driven, 2 faulty.
    phantom_travel : ndarray, shape (N,)
        Estimated phantom travel, metres, where the mode is 1; NaN elsewhere.
    detected : ndarray of bool, shape (N,)
        The no-fault hypothesis failed its test.
    resolved : ndarray of bool, shape (N,)
        The chosen hypothesis passes its test.
    p_value : ndarray, shape (N,)
        Of the chosen hypothesis.
    hypothesis : ndarray of int, shape (N,)
        Row of :meth:`FaultDetector.hypotheses` chosen.
    chosen : LocalizationResult
        The full eq. (6) result of the chosen hypothesis, batch (N,).
    n_hypotheses : int
        Hypothesis solves performed (admissible pairs of robot and hypothesis).
    """

    position: FloatArray
    covariance: FloatArray
    range_fault: np.ndarray
    dead_reckoning_fault: np.ndarray
    dead_reckoning_mode: np.ndarray
    phantom_travel: FloatArray
    detected: np.ndarray
    resolved: np.ndarray
    p_value: FloatArray
    hypothesis: np.ndarray
    chosen: LocalizationResult
    n_hypotheses: int

    def __repr__(self) -> str:
        return (
            f"FaultTolerantFix(n={len(self.detected)}, detected={int(self.detected.sum())}, "
            f"range_faults={int(self.range_fault.sum())}, "
            f"dead_reckoning_faults={int(self.dead_reckoning_fault.sum())}, "
            f"unresolved={int((~self.resolved).sum())})"
        )


def fault_tolerant_position(
    guess: Any,
    guess_sigma: Any,
    beacons: Any,
    ranges: Any,
    range_sigma: Any,
    *,
    valid: Any = None,
    travel: Any = None,
    detector: FaultDetector | None = None,
) -> FaultTolerantFix:
    """Eq. (6) with multipath ranges and dead-reckoning faults detected and excluded.

    Parameters
    ----------
    guess : array_like, shape (N, 2)
        Dead-reckoning positions.
    guess_sigma : array_like, shape (N, 2) or (2,)
        Their standard deviations, > 0.
    beacons : array_like, shape (B, 2) or (N, B, 2)
    ranges : array_like, shape (N, B)
        Burst-mean ranges; NaN where none was heard.
    range_sigma : float or array_like broadcastable to (N, B)
    valid : array_like of bool, shape (N, B), optional
    travel : array_like, shape (N, 2), optional
        Displacement the odometer reported since the position was last checked
        against the beacons, world frame (default zero). Enables the
        phantom-travel hypothesis (a collision: travel counted along this
        direction that did not happen) and bounds the "faulty" one.
    detector : FaultDetector, optional
        Test settings (default ``FaultDetector()``).

    Returns
    -------
    FaultTolerantFix

    Examples
    --------
    Four beacons, one range 40 cm too long (multipath):

    >>> beacons = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]])
    >>> ranges = np.hypot(*(np.array([1.0, 1.0]) - beacons).T)
    >>> ranges[2] += 0.4
    >>> fix = fault_tolerant_position([[1.0, 1.0]], [0.02, 0.02], beacons, ranges[None], 0.01)
    >>> fix.range_fault.tolist(), fix.position.round(6).tolist()
    ([[False, False, True, False]], [[1.0, 1.0]])
    """
    det = FaultDetector() if detector is None else detector
    mu = as_points(guess, "guess", 2)
    if mu.ndim != 2:
        raise InputShapeError(f"guess must have shape (N, 2), got shape {mu.shape}")
    n = mu.shape[0]
    rng_arr = np.asarray(ranges, dtype=float)
    if rng_arr.ndim != 2 or rng_arr.shape[0] != n:
        raise InputShapeError(f"ranges must have shape ({n}, B), got shape {rng_arr.shape}")
    nb = rng_arr.shape[1]
    ok = np.isfinite(rng_arr) if valid is None else np.asarray(valid, dtype=bool)
    if ok.shape != rng_arr.shape:
        raise InputShapeError(f"valid must have shape {rng_arr.shape}, got shape {ok.shape}")
    ok = ok & np.isfinite(rng_arr)
    sig = np.broadcast_to(as_points(guess_sigma, "guess_sigma", 2), (n, 2))
    if np.any(sig <= 0):
        raise ParameterError("guess_sigma must be > 0")
    bcn = as_points(beacons, "beacons", 2)
    if bcn.shape not in ((nb, 2), (n, nb, 2)):
        raise InputShapeError(f"beacons must have shape ({nb}, 2) or ({n}, {nb}, 2), "
                              f"got shape {bcn.shape}")
    bcn = np.broadcast_to(bcn, (n, nb, 2))
    sb = np.broadcast_to(np.asarray(range_sigma, dtype=float), (n, nb))

    if travel is None:
        trv = np.zeros((n, 2))
    else:
        trv = np.asarray(travel, dtype=float)
        if trv.shape != (n, 2) or not np.all(np.isfinite(trv)):
            raise InputShapeError(f"travel must be finite with shape ({n}, 2), got {trv.shape}")
    excl, mode = det.hypotheses(nb)
    lam = _information(sig, trv)  # (N, 2, 2, 2): sound prior, phantom-travel prior
    dropped = np.array([0, 1, 2])[mode]  # prior residuals each hypothesis removes
    use = ok[:, None, :] & ~excl[None]  # (N, H, B)
    dof = use.sum(-1) - dropped[None]  # ranges + prior residuals - 2 unknowns
    # a hypothesis must exclude measurements that exist and leave a residual to test
    # (or be dead reckoning alone: with every range faulty nothing is left to test)
    testable = (dof >= 1) | ((mode == 0)[None] & ~use.any(axis=-1))
    moved = np.hypot(trv[:, 0], trv[:, 1]) > 0
    admissible = ~np.any(excl[None] & ~ok[:, None, :], axis=-1) & testable
    admissible &= (mode != 1)[None] | moved[:, None]

    def solve(rows: np.ndarray, hyps: np.ndarray) -> LocalizationResult:
        return maximum_likelihood_position(
            mu[rows], None, bcn[rows], np.where(use[rows, hyps], rng_arr[rows], np.nan),
            sb[rows], valid=use[rows, hyps], use_prior=mode[hyps] != 2,
            prior_information=lam[rows, np.minimum(mode[hyps], 1)],
            start=det.start, n_refine=det.n_refine,
        )

    # detection first: only fixes that fail the no-fault test need the alternatives
    first = solve(np.arange(n), np.zeros(n, dtype=int))
    consistent = first.determined & (first.p_value >= det.alpha)
    admissible[:, 0] = False
    admissible[consistent] = False
    rows, hyps = np.nonzero(admissible)
    fix = _concat(first, solve(rows, hyps)) if rows.size else first
    rows = np.concatenate([np.arange(n), rows])
    hyps = np.concatenate([np.zeros(n, dtype=int), hyps])
    p_all = np.full(admissible.shape, -1.0)
    p_all[rows, hyps] = np.where(fix.determined, fix.p_value, -1.0)
    passes = p_all >= det.alpha
    penalty = det.exclusion_penalty
    n_dropped = excl.sum(axis=1) + dropped  # residuals each hypothesis removes
    cost = np.where(fix.determined, fix.cost + penalty * n_dropped[hyps], np.inf)
    phantom = np.full(rows.size, np.nan)
    if det.one_sided:
        cost = np.where(_implausible_ranges(fix, excl[hyps], ok[rows], bcn[rows], rng_arr[rows],
                                            sb[rows], penalty), np.inf, cost)
    along = mode[hyps] == 1
    if along.any():
        phantom, bad = _phantom_travel(fix, mu[rows], lam[rows, 0], trv[rows], along, penalty)
        if det.one_sided:
            cost = np.where(bad, np.inf, cost)
    # the odometer cannot have gone wrong by much more than it drove since the position
    # was last checked; a range-only fix farther away fits its ranges by coincidence
    jump = np.hypot(*(fix.position - mu[rows]).T)
    reach = np.hypot(trv[rows, 0], trv[rows, 1]) + det.dead_reckoning_gate
    cost = np.where((mode[hyps] == 2) & (jump > reach), np.inf, cost)
    score = np.full(admissible.shape, np.inf)
    score[rows, hyps] = cost
    score[:, 0] = np.inf
    isolated = np.argmin(score, axis=1)
    isolable = np.isfinite(score[np.arange(n), isolated])
    # detection: the no-fault hypothesis fails; isolation: the least penalised alternative
    detected = ~passes[:, 0]
    choice = np.where(detected & isolable, isolated, 0)
    resolved = passes[np.arange(n), choice]
    slot = np.full(admissible.shape, -1)
    slot[rows, hyps] = np.arange(rows.size)
    pick = slot[np.arange(n), choice]
    chosen = _select(fix, pick)
    return FaultTolerantFix(
        position=chosen.position,
        covariance=chosen.covariance,
        range_fault=excl[choice] & ok,
        dead_reckoning_fault=mode[choice] != 0,
        dead_reckoning_mode=mode[choice],
        phantom_travel=np.where(mode[choice] == 1, phantom[pick], np.nan),
        detected=detected,
        resolved=resolved,
        p_value=chosen.p_value,
        hypothesis=choice,
        chosen=chosen,
        n_hypotheses=int(rows.size),
    )


def _information(sig: FloatArray, travel: FloatArray) -> FloatArray:
    """Prior information ``(N, 2, 2, 2)``: sound dead reckoning, and phantom travel free.

    An unknown offset ``s u`` along the unit direction driven ``u``, minimised
    out of ``(e - s u)^T L (e - s u)``, leaves ``L - L u u^T L / (u^T L u)``.
    """
    n = sig.shape[0]
    lam = np.zeros((n, 2, 2, 2))
    lam[:, 0, 0, 0], lam[:, 0, 1, 1] = 1.0 / sig[:, 0] ** 2, 1.0 / sig[:, 1] ** 2
    length = np.hypot(travel[:, 0], travel[:, 1])
    u = travel / np.where(length > 0, length, 1.0)[:, None]
    lu = np.einsum("nij,nj->ni", lam[:, 0], u)
    ulu = np.maximum(np.einsum("ni,ni->n", u, lu), 1e-300)
    lam[:, 1] = lam[:, 0] - lu[:, :, None] * lu[:, None, :] / ulu[:, None, None]
    return lam


def _implausible_ranges(
    fix: LocalizationResult, excl: np.ndarray, ok: np.ndarray, bcn: FloatArray,
    ranges: FloatArray, sb: FloatArray, penalty: float,
) -> np.ndarray:
    """Hypotheses excluding a range that does not read long (multipath only lengthens).

    An excluded range must exceed the distance from the hypothesis's position by
    more than the noise could explain (``sqrt(penalty) * sigma_b``).
    """
    pos = fix.position[:, None, :]
    dist = np.hypot(pos[..., 0] - bcn[..., 0], pos[..., 1] - bcn[..., 1])
    long = (np.where(ok, ranges, 0.0) - dist) * np.where(ok, 1.0 / sb, 0.0)
    return np.any(excl & ok & ~(long >= math.sqrt(penalty)), axis=1)


def _phantom_travel(
    fix: LocalizationResult, mu: FloatArray, lam: FloatArray, travel: FloatArray,
    along: np.ndarray, penalty: float,
) -> tuple[FloatArray, np.ndarray]:
    """Phantom travel ``s`` of the along-track hypotheses and whether it is implausible.

    The odometer counted travel that did not happen, so the dead reckoning is
    *ahead* along the direction driven, by more than the noise could explain
    and by no more than the travel it reported.
    """
    length = np.hypot(travel[:, 0], travel[:, 1])
    u = travel / np.where(length > 0, length, 1.0)[:, None]
    s = np.einsum("ni,ni->n", mu - fix.position, u)
    ulu = np.einsum("ni,nij,nj->n", u, lam, u)
    cov = np.nan_to_num(fix.covariance)
    var = 1.0 / np.maximum(ulu, 1e-300) + np.einsum("ni,nij,nj->n", u, cov, u)
    sd = np.sqrt(var)
    bad = along & ((s < math.sqrt(penalty) * sd) | (s > length + 3.0 * sd))
    return np.where(along, s, np.nan), bad


def _concat(a: LocalizationResult, b: LocalizationResult) -> LocalizationResult:
    fields = ("position", "cost", "covariance", "dof", "p_value", "range_residuals",
              "prior_offset", "prior_cost", "determined", "converged")
    parts = {f: np.concatenate([getattr(a, f), getattr(b, f)]) for f in fields}
    return LocalizationResult(**parts, n_iterations=max(a.n_iterations, b.n_iterations))


def _select(fix: LocalizationResult, idx: np.ndarray) -> LocalizationResult:
    return LocalizationResult(
        position=fix.position[idx],
        cost=fix.cost[idx],
        covariance=fix.covariance[idx],
        dof=fix.dof[idx],
        p_value=fix.p_value[idx],
        range_residuals=fix.range_residuals[idx],
        prior_offset=fix.prior_offset[idx],
        prior_cost=fix.prior_cost[idx],
        determined=fix.determined[idx],
        converged=fix.converged[idx],
        n_iterations=fix.n_iterations,
    )


@dataclass(frozen=True)
class DetectionRates:
    """Confusion counts of a fault detector against the injected truth.

    Attributes
    ----------
    true_positives, false_negatives, false_positives, true_negatives : int
    recall : float
        ``tp / (tp + fn)``; NaN with no faults.
    false_alarm_rate : float
        ``fp / (fp + tn)``; NaN with no fault-free cases.
    """

    true_positives: int
    false_negatives: int
    false_positives: int
    true_negatives: int

    @property
    def recall(self) -> float:
        pos = self.true_positives + self.false_negatives
        return self.true_positives / pos if pos else math.nan

    @property
    def false_alarm_rate(self) -> float:
        neg = self.false_positives + self.true_negatives
        return self.false_positives / neg if neg else math.nan

    def __add__(self, other: DetectionRates) -> DetectionRates:
        return DetectionRates(
            self.true_positives + other.true_positives,
            self.false_negatives + other.false_negatives,
            self.false_positives + other.false_positives,
            self.true_negatives + other.true_negatives,
        )


def detection_rates(flagged: Any, faulty: Any, *, mask: Any = None) -> DetectionRates:
    """Count flagged against injected faults over the cases where ``mask`` is True.

    Examples
    --------
    >>> r = detection_rates([True, True, False, False], [True, False, True, False])
    >>> r.recall, r.false_alarm_rate
    (0.5, 0.5)
    """
    f = np.asarray(flagged, dtype=bool)
    t = np.asarray(faulty, dtype=bool)
    if f.shape != t.shape:
        raise InputShapeError(f"flagged and faulty must have the same shape, got {f.shape} "
                              f"and {t.shape}")
    m = np.ones(f.shape, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    return DetectionRates(
        int((f & t & m).sum()), int((~f & t & m).sum()),
        int((f & ~t & m).sum()), int((~f & ~t & m).sum()),
    )
