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

import numpy as np

from . import _newton_scalar
from ._jit import njit

# the scalar module's own objective and per-seed climb, compiled (one iteration, one place)
_objective = njit(cache=True, error_model="numpy")(_newton_scalar._objective)
_climb_seed = njit(cache=True, error_model="numpy")(_newton_scalar.make_climb_seed(_objective))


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
            z, val, eig, ok, it, n = _climb_seed(seeds[row, i], gz, gf, d_opt, sigma, xtol,
                                                 max_iter, fin_z, fin_v, n_fin)
            points[row, i], lam[row, i], done[row, i] = z, eig, ok
            most, n_eval = max(most, it), n_eval + n
            if math.isfinite(eig):
                fin_z[n_fin], fin_v[n_fin] = z, val
                n_fin += 1
    return points, lam, done, most, n_eval
