"""Ultrasonic time-of-flight ranging between Millibots and beacon robots (Appendix).

A beacon emits an RF pulse and an ultrasonic pulse at the same instant. The RF
pulse arrives at once (light crosses a few metres in nanoseconds), so it starts
the listener's clock; the ultrasonic pulse arrives after the time of flight
``tof = path / c``. The listener converts ``tof`` back to a distance with the
speed of sound it assumes, ``c(T) = 331.3 * sqrt(1 + T / 273.15)`` m/s
(343.2 m/s at 20 C). The pulse is repeated ``n_pings`` times and the sample mean
is the range ``r_b`` of eq. (6).

Two physical errors are modelled besides timing jitter:

* a wrong air temperature: ranges scale by ``c_assumed / c_true`` (a 10 C error
  is a 1.7 % range error), common to all beacons;
* multipath: when the direct wavefront is cancelled by destructive interference
  with a reflected one, the first pulse heard has travelled a longer path. The
  reflecting geometry does not change during one burst of pings, so every ping
  of the burst carries the same excess path, and averaging does not remove it.
  The excess comes from :class:`frontview.perception.faults.FaultGenerator`.

The team leader orders the bursts (:func:`ping_schedule`): one beacon at a time,
each ping followed by a listening window long enough for its sound to reach
``max_range`` and its reverberation to decay, so pulses of different beacons
never overlap (:class:`PingSchedule` checks this on construction).

Temperatures are degrees Celsius, as the Appendix states them; everything else
is SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import FloatArray, as_matrix, finite, non_negative, positive
from ..errors import InputShapeError, ParameterError

__all__ = [
    "PingSchedule",
    "RangeMeasurements",
    "RangingModel",
    "measure_ranges",
    "ping_schedule",
    "speed_of_sound",
]

_ABSOLUTE_ZERO_C = -273.15


def speed_of_sound(temperature: Any) -> float | FloatArray:
    """Speed of sound in dry air, ``331.3 * sqrt(1 + T / 273.15)`` m/s, ``T`` in Celsius.

    Examples
    --------
    >>> round(speed_of_sound(20.0), 2)  # the Appendix's 343 m/s at 20 C
    343.21
    >>> round(speed_of_sound(0.0), 1)
    331.3
    """
    temp = np.asarray(temperature, dtype=float)
    if not np.all(np.isfinite(temp)) or np.any(temp <= _ABSOLUTE_ZERO_C):
        raise ParameterError(f"temperature must be finite and above -273.15 C, got {temperature!r}")
    out = 331.3 * np.sqrt(1.0 + temp / 273.15)
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True, kw_only=True)
class RangingModel:
    """The beacon ranging system: sound speed, timing jitter, repeats and reach.

    Parameters
    ----------
    temperature : float
        True air temperature, Celsius (default 20).
    assumed_temperature : float or None
        Temperature the robots use to convert time of flight to distance;
        None (default) means they know the true one.
    tof_sigma : float
        Standard deviation of one ping's arrival-time error, seconds, including
        the RF synchronisation jitter (default 30 us, about 1 cm).
    n_pings : int
        Pings per burst whose sample mean is the range (default 5).
    max_range : float
        Farthest distance a pulse is heard, metres (default 5); a path longer
        than this gives no range.
    guard_time : float
        Silence after each listening window for reverberation to decay, seconds
        (default 5 ms).

    Examples
    --------
    >>> model = RangingModel()
    >>> round(model.ping_sigma, 4), round(model.sigma, 4)  # per ping and for the mean of 5
    (0.0103, 0.0046)
    >>> RangingModel(n_pings=0)
    Traceback (most recent call last):
    ...
    frontview.errors.ParameterError: RangingModel.n_pings must be an int >= 1, got 0
    """

    temperature: float = 20.0
    assumed_temperature: float | None = None
    tof_sigma: float = 3e-5
    n_pings: int = 5
    max_range: float = 5.0
    guard_time: float = 0.005

    def __post_init__(self) -> None:
        for name in ("temperature", "assumed_temperature"):
            value = getattr(self, name)
            if value is None:
                continue
            finite("RangingModel", name, value)
            if value <= _ABSOLUTE_ZERO_C:
                raise ParameterError(f"RangingModel.{name} must be above -273.15 C, got {value!r}")
        positive("RangingModel", "tof_sigma", self.tof_sigma)
        if not isinstance(self.n_pings, int) or isinstance(self.n_pings, bool) or self.n_pings < 1:
            raise ParameterError(f"RangingModel.n_pings must be an int >= 1, got {self.n_pings!r}")
        positive("RangingModel", "max_range", self.max_range)
        non_negative("RangingModel", "guard_time", self.guard_time)

    @property
    def speed(self) -> float:
        """True speed of sound, m/s."""
        return float(speed_of_sound(self.temperature))

    @property
    def assumed_speed(self) -> float:
        """Speed of sound the robots convert with, m/s."""
        temp = self.temperature if self.assumed_temperature is None else self.assumed_temperature
        return float(speed_of_sound(temp))

    @property
    def ping_sigma(self) -> float:
        """Range standard deviation of one ping, metres."""
        return self.tof_sigma * self.assumed_speed

    @property
    def sigma(self) -> float:
        """Standard deviation of the burst mean, ``sigma_b`` of eq. (6), metres."""
        return self.ping_sigma / math.sqrt(self.n_pings)

    @property
    def listen_time(self) -> float:
        """Listening window after each ping: sound reaching ``max_range``, plus the guard."""
        return self.max_range / self.speed + self.guard_time


@dataclass(frozen=True, repr=False)
class RangeMeasurements:
    """Result of :func:`measure_ranges` for M listeners and B beacons.

    Attributes
    ----------
    mean : ndarray, shape (M, B)
        Sample mean of the burst, metres (``r_b`` of eq. 6); NaN where not valid.
    std : ndarray, shape (M, B)
        Sample standard deviation of the burst (0 with one ping); NaN where not valid.
    valid : ndarray of bool, shape (M, B)
        A pulse was heard: the path is at most ``max_range`` and the listener is
        not the beacon itself.
    sigma : float
        The model's ``sigma_b`` for the mean.
    excess : ndarray, shape (M, B)
        Injected multipath excess path, metres (ground truth for evaluation; the
        localizer must not read it).
    """

    mean: FloatArray
    std: FloatArray
    valid: np.ndarray
    sigma: float
    excess: FloatArray

    def __repr__(self) -> str:
        m, b = self.mean.shape
        return f"RangeMeasurements(M={m}, B={b}, valid={int(self.valid.sum())}/{m * b})"


def measure_ranges(
    listeners: Any,
    beacons: Any,
    model: RangingModel,
    rng: np.random.Generator,
    *,
    excess: Any = None,
) -> RangeMeasurements:
    """Simulate one ranging cycle: every listener hears a burst from every beacon.

    Parameters
    ----------
    listeners : array_like, shape (M, >=2)
        True listener positions (extra columns such as heading are ignored).
    beacons : array_like, shape (B, >=2)
        True beacon positions.
    model : RangingModel
    rng : numpy.random.Generator
        Source of the timing jitter. The same number of draws is made whatever
        ``excess`` is, so runs with and without faults share their noise.
    excess : array_like, shape (M, B), optional
        Multipath excess path length per pair, metres, >= 0 (default none).

    Returns
    -------
    RangeMeasurements

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> out = measure_ranges([[0.0, 0.0]], [[3.0, 4.0], [9.0, 0.0]], RangingModel(), rng)
    >>> out.valid.tolist(), bool(abs(out.mean[0, 0] - 5.0) < 0.05)
    ([[True, False]], True)
    """
    lis = as_matrix(listeners, "listeners", 2, min_width=True)[:, :2]
    bcn = as_matrix(beacons, "beacons", 2, min_width=True)[:, :2]
    m, b = lis.shape[0], bcn.shape[0]
    if excess is None:
        ex = np.zeros((m, b))
    else:
        ex = np.asarray(excess, dtype=float)
        if ex.shape != (m, b):
            raise InputShapeError(f"excess must have shape ({m}, {b}), got shape {ex.shape}")
        if not np.all(np.isfinite(ex)) or np.any(ex < 0):
            raise ParameterError("excess must be finite and >= 0")
    diff = lis[:, None, :] - bcn[None, :, :]
    dist = np.hypot(diff[..., 0], diff[..., 1])
    path = dist + ex
    jitter = rng.normal(0.0, model.tof_sigma, size=(m, b, model.n_pings))
    tof = path[..., None] / model.speed + jitter
    pings = tof * model.assumed_speed
    valid = (path <= model.max_range) & (dist > 0.0)
    mean = np.where(valid, pings.mean(axis=-1), np.nan)
    std = pings.std(axis=-1, ddof=1) if model.n_pings > 1 else np.zeros((m, b))
    std = np.where(valid, std, np.nan)
    return RangeMeasurements(mean=mean, std=std, valid=valid, sigma=model.sigma, excess=ex)


@dataclass(frozen=True, repr=False)
class PingSchedule:
    """A team leader's pinging sequence for one localization cycle.

    Parameters
    ----------
    beacon : array_like of int, shape (S,)
        Which beacon emits ping s.
    start : array_like, shape (S,)
        Emission time of ping s from the start of the cycle, seconds, increasing.
    listen : float
        Length of the window after each emission during which its sound may
        still arrive (see :attr:`RangingModel.listen_time`).
    cycle : float
        Length of the whole cycle, seconds; at least the last window's end.

    Raises
    ------
    ValueError
        If a ping starts inside the previous ping's window (the two beacons'
        pulses could interfere), or the cycle ends before the last window.
    """

    beacon: np.ndarray
    start: FloatArray
    listen: float
    cycle: float

    def __post_init__(self) -> None:
        beacon = np.asarray(self.beacon)
        start = np.asarray(self.start, dtype=float)
        if beacon.ndim != 1 or start.shape != beacon.shape or beacon.size == 0:
            raise InputShapeError(
                f"PingSchedule.beacon and .start must be equal-length 1-d arrays, "
                f"got shapes {beacon.shape} and {start.shape}"
            )
        positive("PingSchedule", "listen", self.listen)
        positive("PingSchedule", "cycle", self.cycle)
        gaps = np.diff(start)
        short = np.flatnonzero(gaps < self.listen - 1e-12)
        if short.size:
            s = int(short[0])
            raise ParameterError(
                f"PingSchedule: ping {s + 1} (beacon {int(beacon[s + 1])}) starts "
                f"{gaps[s]:.6g} s after ping {s} (beacon {int(beacon[s])}), inside its "
                f"{self.listen:.6g} s listening window: the pulses would interfere"
            )
        if start[-1] + self.listen > self.cycle + 1e-12:
            raise ParameterError(
                f"PingSchedule.cycle must cover the last listening window "
                f"({start[-1] + self.listen:.6g} s), got {self.cycle!r}"
            )
        object.__setattr__(self, "beacon", beacon.astype(int))
        object.__setattr__(self, "start", start)

    def burst_end(self, n_beacons: int) -> FloatArray:
        """Time each beacon's last window closes (NaN for a beacon that never pings)."""
        ends = np.full(n_beacons, -np.inf)
        np.maximum.at(ends, self.beacon, self.start + self.listen)
        return np.where(np.isfinite(ends), ends, np.nan)

    def __repr__(self) -> str:
        n = len(np.unique(self.beacon))
        return f"PingSchedule(beacons={n}, pings={self.start.size}, cycle={self.cycle:.4g} s)"


def ping_schedule(n_beacons: int, model: RangingModel) -> PingSchedule:
    """The leader's schedule: beacons in turn, each firing its ``n_pings`` back to back.

    A beacon's pings are kept together so that a moving listener changes little
    between the repeats that are averaged.

    Examples
    --------
    >>> sched = ping_schedule(3, RangingModel())
    >>> sched.beacon.tolist()
    [0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2]
    >>> round(sched.cycle, 4)  # 15 windows of 5 m / 343.2 m/s + 5 ms
    0.2935
    """
    if not isinstance(n_beacons, int) or isinstance(n_beacons, bool) or n_beacons < 1:
        raise ParameterError(f"n_beacons must be an int >= 1, got {n_beacons!r}")
    beacon = np.repeat(np.arange(n_beacons), model.n_pings)
    start = np.arange(beacon.size, dtype=np.float64) * model.listen_time
    return PingSchedule(
        beacon=beacon, start=start, listen=model.listen_time, cycle=beacon.size * model.listen_time
    )
