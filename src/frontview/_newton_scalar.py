"""The placement Newton ascent on Python scalars, for one small group.

For one group of two or three targets the vectorised ascent in
:mod:`frontview.placement` spends nearly all its time in numpy's per-call
overhead (about 45 calls per objective on arrays of a dozen numbers). The same
iteration on Python ``complex`` and ``float`` scalars is several times faster
there. The formulas are those of ``placement._log_objective`` (see its
docstring for the complex form of gradient and Hessian); tests check both paths
give the same placements.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["climb_all"]

_LOG_FLOOR = 1e-150  # keeps log(E_facing) and 1/oc^2 finite directly behind a target (both paths)


def _objective(
    z: complex, targets: Sequence[tuple[complex, complex]], d_opt: float, inv_s: float
) -> tuple[float, complex, float, complex]:
    """``log prod E_k`` (less a constant), gradient, and Hessian as ``(t, w)`` at ``z``."""
    val, g, t, w = 0.0, 0j, 0.0, 0j
    half_is2 = 0.5 * inv_s * inv_s
    for tz, fk in targets:
        d = z - tz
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


def climb_all(
    seeds: Sequence[complex],
    climb: Sequence[bool],
    targets: Sequence[tuple[complex, complex]],
    *,
    d_opt: float,
    sigma: float,
    xtol: float,
    max_iter: int,
) -> tuple[list[complex], list[float], list[bool], int, int]:
    """Climb each seed in turn; the scalar twin of ``placement._newton_loop`` for one group.

    Parameters
    ----------
    seeds : sequence of complex
        Start points ``x + iy``.
    climb : sequence of bool
        Which seeds to climb (others stay, reported done with eigenvalue 0).
    targets : sequence of (complex, complex)
        Each target's position and desired viewing direction ``exp(i psi)``.
    d_opt, sigma : float
        The view spec.
    xtol : float
        Step length at which a seed is converged.
    max_iter : int
        Iteration limit per seed.

    Returns
    -------
    points, lam_max, done, iterations, evaluations
        ``lam_max`` is the Hessian's largest eigenvalue at each end point (inf for
        a seed merged into an earlier, higher maximum); ``iterations`` the most any
        seed needed.
    """
    inv_s = 1.0 / sigma
    floor_shift = 1e-6 * inv_s * inv_s
    merge_radius = sigma / 20.0
    points = list(seeds)
    lam = [0.0] * len(points)
    done = [True] * len(points)
    finished: list[tuple[complex, float]] = []
    most, n_eval = 0, 0
    for i, z in enumerate(points):
        if not climb[i]:
            continue
        val, g, t, w = _objective(z, targets, d_opt, inv_s)
        n_eval += 1
        radius = sigma
        ok, eig = False, math.inf
        it = 0
        for it in range(1, max_iter + 1):  # noqa: B007 (reported after the loop)
            aw = abs(w)
            tt = t - max(t + aw + floor_shift, 0.0)
            try:
                step = (w * g.conjugate() - tt * g) / (tt * tt - aw * aw)
            except (ZeroDivisionError, OverflowError):
                ok, eig = True, t + aw
                break
            length = abs(step)
            gain = 0.5 * (g.real * step.real + g.imag * step.imag)
            if not math.isfinite(length) or length <= xtol or gain <= 1e-15 * (1.0 + abs(val)):
                ok, eig = True, t + aw
                break
            trial = z + min(1.0, radius / max(length, 1e-300)) * step
            tv, tg, tt_, tw = _objective(trial, targets, d_opt, inv_s)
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
            if any(v > val and abs(p - z) < merge_radius for p, v in finished):
                ok, eig = True, math.inf
                break
        if not ok:
            eig = t + abs(w)
        points[i], lam[i], done[i] = z, eig, ok
        most = max(most, it)
        if math.isfinite(eig):
            finished.append((z, val))
    return points, lam, done, most, n_eval
