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
from collections.abc import Callable, Sequence

__all__ = ["climb_all", "climb_seed", "make_climb_seed"]

_LOG_FLOOR = 1e-150  # keeps log(E_facing) and 1/oc^2 finite directly behind a target (both paths)


def _objective(
    z: complex, tz: Sequence[complex], f: Sequence[complex], d_opt: float, inv_s: float
) -> tuple[float, complex, float, complex]:
    """``log prod E_k`` (less a constant), gradient, and Hessian as ``(t, w)`` at ``z``.

    ``tz`` and ``f`` are the targets' positions and desired viewing directions
    (lists here; arrays in the compiled twin, which compiles this very function).
    """
    val, g, t, w = 0.0, 0j, 0.0, 0j
    half_is2 = 0.5 * inv_s * inv_s
    for k in range(len(tz)):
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


def make_climb_seed(
    objective: Callable[..., tuple[float, complex, float, complex]],
) -> Callable[..., tuple[complex, float, float, bool, int, int]]:
    """The per-seed climb on ``objective``: :data:`climb_seed` here, compiled by numba in
    :mod:`frontview._newton_compiled` on the compiled objective (one iteration, one place)."""

    def climb_seed(
        z: complex, tz: Sequence[complex], f: Sequence[complex], d_opt: float, sigma: float,
        xtol: float, max_iter: int, fin_z: Sequence[complex], fin_v: Sequence[float],
        n_fin: int,
    ) -> tuple[complex, float, float, bool, int, int]:
        """Trust-region Newton ascent of one seed ``z`` (scalar code numba compiles as is).

        ``fin_z``, ``fin_v`` hold the first ``n_fin`` maxima found earlier in the
        group: a seed within ``sigma / 20`` of a higher one merges into it.

        Returns the end point, its value, the Hessian's largest eigenvalue there
        (inf when merged), whether it converged, the iterations and the evaluations.
        """
        inv_s = 1.0 / sigma
        floor_shift = 1e-6 * inv_s * inv_s
        merge_radius = sigma / 20.0
        val, g, t, w = objective(z, tz, f, d_opt, inv_s)
        n_eval = 1
        radius = sigma
        ok, eig = False, math.inf
        it = 0
        for it in range(1, max_iter + 1):  # noqa: B007 (reported after the loop)
            aw = abs(w)
            tt = t - max(t + aw + floor_shift, 0.0)
            den = tt * tt - aw * aw
            if den == 0.0:  # a singular system (a seed on a target): it stays
                ok, eig = True, t + aw
                break
            step = (w * g.conjugate() - tt * g) / den
            length = abs(step)
            gain = 0.5 * (g.real * step.real + g.imag * step.imag)
            if not math.isfinite(length) or length <= xtol or gain <= 1e-15 * (1.0 + abs(val)):
                ok, eig = True, t + aw
                break
            trial = z + min(1.0, radius / max(length, 1e-300)) * step
            tv, tg, tt_, tw = objective(trial, tz, f, d_opt, inv_s)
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
        return z, val, eig, ok, it, n_eval

    return climb_seed


climb_seed = make_climb_seed(_objective)
"""One seed's climb on Python scalars (see :func:`make_climb_seed`)."""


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
    tz = [p for p, _ in targets]
    f = [q for _, q in targets]
    points = list(seeds)
    lam = [0.0] * len(points)
    done = [True] * len(points)
    fin_z: list[complex] = []
    fin_v: list[float] = []
    most, n_eval = 0, 0
    for i, z in enumerate(points):
        if not climb[i]:
            continue
        z, val, eig, ok, it, n = climb_seed(z, tz, f, d_opt, sigma, xtol, max_iter, fin_z, fin_v,
                                            len(fin_z))
        points[i], lam[i], done[i] = z, eig, ok
        most, n_eval = max(most, it), n_eval + n
        if math.isfinite(eig):
            fin_z.append(z)
            fin_v.append(val)
    return points, lam, done, most, n_eval
