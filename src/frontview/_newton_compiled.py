"""The placement Newton ascent compiled (numba), for many small groups in one call.

:func:`climb_groups` runs :func:`frontview._newton_scalar.climb_all` on every
group of a batch: the same iteration, seed after seed, on machine numbers, so
a batch of pairs or triples costs microseconds instead of the vectorised
ascent's per-call overhead. It backs the open-plane optima of the
region-aware planner (:func:`frontview.placement._optimal_positions_compiled`);
the open-plane planner keeps the numpy ascent. Imported only after numba
(:func:`frontview.placement._compiled_climber`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np


def _plain(*args: Any, **kwargs: Any) -> Callable[[Any], Any]:
    return lambda fn: fn


try:
    import numba

    njit: Any = numba.njit
except ImportError:  # imported without numba (doctest collection): plain Python functions
    njit = _plain

_LOG_FLOOR = 1e-150  # as in _newton_scalar and placement


@njit(cache=True, error_model="numpy")
def _objective(z: complex, tz: np.ndarray, f: np.ndarray, d_opt: float,
               inv_s: float) -> tuple[float, complex, float, complex]:  # pragma: no cover
    val, g, t, w = 0.0, 0j, 0.0, 0j
    half_is2 = 0.5 * inv_s * inv_s
    for k in range(tz.shape[0]):
        fk = f[k]
        d = z - tz[k]
        ir = 1.0 / math.sqrt(max(d.real * d.real + d.imag * d.imag, 1e-24))
        u = d * ir
        c = u.real * fk.real + u.imag * fk.imag
        ioc = 1.0 / max(1.0 + c, _LOG_FLOOR)
        zz = (1.0 / ir - d_opt) * inv_s
        val += -math.log(ioc) - 0.5 * zz * zz
        gc = (fk - c * u) * ir
        g += gc * ioc - (zz * inv_s) * u
        dr = d_opt * ir
        ir2oc = ir * ir * ioc
        hoc2 = 0.5 * ioc * ioc
        t += (dr - 2.0) * half_is2 - 0.5 * c * ir2oc - (gc.real**2 + gc.imag**2) * hoc2
        w += (-dr * half_is2 + 1.5 * c * ir2oc) * (u * u) - ((fk * ir2oc) * u + gc * gc * hoc2)
    return val, g, t, w


@njit(cache=True, error_model="numpy")
def climb_groups(
    seeds: np.ndarray, climb: np.ndarray, tz: np.ndarray, f: np.ndarray, mask: np.ndarray,
    d_opt: float, sigma: float, xtol: float, max_iter: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int]:  # pragma: no cover
    """Climb the seeds (B, S) complex of each group (targets ``tz``, facings ``f`` (B, K)
    complex, real ones ``mask``); ``climb`` (B, S) marks the seeds to climb.

    Returns points (B, S) complex, the Hessian's largest eigenvalue (B, S) (inf
    for a seed merged into an earlier, higher maximum, 0 for seeds not climbed),
    converged flags (B, S), the most iterations a seed took and the evaluations.
    """
    b, s = seeds.shape
    inv_s = 1.0 / sigma
    floor_shift = 1e-6 * inv_s * inv_s
    merge_radius = sigma / 20.0
    points = seeds.copy()
    lam = np.zeros((b, s))
    done = np.ones((b, s), dtype=np.bool_)
    fin_z = np.empty(s, dtype=np.complex128)
    fin_v = np.empty(s)
    most, n_eval = 0, 0
    for row in range(b):
        n_real = 0
        for k in range(tz.shape[1]):
            if mask[row, k]:
                n_real += 1
        gz = np.empty(n_real, dtype=np.complex128)
        gf = np.empty(n_real, dtype=np.complex128)
        j = 0
        for k in range(tz.shape[1]):
            if mask[row, k]:
                gz[j], gf[j] = tz[row, k], f[row, k]
                j += 1
        n_fin = 0
        for i in range(s):
            if not climb[row, i]:
                continue
            z = seeds[row, i]
            val, g, t, w = _objective(z, gz, gf, d_opt, inv_s)
            n_eval += 1
            radius = sigma
            ok, eig = False, math.inf
            it = 0
            for it in range(1, max_iter + 1):  # noqa: B007 (reported after the loop)
                aw = abs(w)
                tt = t - max(t + aw + floor_shift, 0.0)
                den = tt * tt - aw * aw
                if den == 0.0:  # where climb_all meets ZeroDivisionError
                    ok, eig = True, t + aw
                    break
                step = (w * g.conjugate() - tt * g) / den
                length = abs(step)
                gain = 0.5 * (g.real * step.real + g.imag * step.imag)
                if not math.isfinite(length) or length <= xtol or gain <= 1e-15 * (1.0 + abs(val)):
                    ok, eig = True, t + aw
                    break
                trial = z + min(1.0, radius / max(length, 1e-300)) * step
                tv, tg, tt_, tw = _objective(trial, gz, gf, d_opt, inv_s)
                n_eval += 1
                if tv >= val and math.isfinite(tv):
                    z, val, g, t, w = trial, tv, tg, tt_, tw
                    radius = min(2.0 * radius, 4.0 * d_opt)
                else:
                    radius *= 0.25
                if radius <= xtol:
                    ok, eig = True, t + abs(w)
                    break
                # within sigma / 20 of an earlier, higher maximum: it would end there
                merged = False
                for q in range(n_fin):
                    if fin_v[q] > val and abs(fin_z[q] - z) < merge_radius:
                        merged = True
                        break
                if merged:
                    ok, eig = True, math.inf
                    break
            if not ok:
                eig = t + abs(w)
            points[row, i], lam[row, i], done[row, i] = z, eig, ok
            most = max(most, it)
            if math.isfinite(eig):
                fin_z[n_fin], fin_v[n_fin] = z, val
                n_fin += 1
    return points, lam, done, most, n_eval
