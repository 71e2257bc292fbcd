"""Compiled (numba) kernels of the navigator's hot loops; imported only through :mod:`._kernels`.

Each kernel gives the answers of a numpy function of the world modules (the
fallback, which tests compare it with): :func:`velocities` those of
:func:`frontview.world.avoidance.safe_velocities`, :func:`steps_safe` of
:func:`~frontview.world.avoidance.step_is_safe`, :func:`segments_cross` of
:func:`frontview.world._geometry.segments_cross`. They loop over robots, and
each robot's velocity program is solved by the incremental 2-D linear
program of RVO2 (``linearProgram1/2``; van den Berg et al., ISRR 2009),
exact and O(C) expected per robot, instead of enumerating its O(C^2)
candidate optima; the rare infeasible step-safety program (a cornered robot)
takes the velocity of least worst violation within the speed limit, by the
candidates of :func:`~frontview.world.avoidance._least_violation`, as numpy does.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..dynamics._numba_unicycle import unicycle_steps  # noqa: F401  (the bodies' step)

_TINY = 1e-300


@njit(cache=True)
def _insert(keys: np.ndarray, idx: np.ndarray, n: int, cap: int, key: float, j: int) -> int:
    """Keep the ``cap`` smallest ``(key, j)`` in ascending order (stable: j arrives ascending)."""
    if n == cap and not key < keys[n - 1]:
        return n
    pos = n if n < cap else cap - 1
    while pos > 0 and key < keys[pos - 1]:
        if pos < cap:
            keys[pos] = keys[pos - 1]
            idx[pos] = idx[pos - 1]
        pos -= 1
    keys[pos] = key
    idx[pos] = j
    return n + 1 if n < cap else n


@njit(cache=True)
def _orca(px: float, py: float, vx: float, vy: float, rr: float, ox: float, oy: float,
          tau: float, dt: float, share: float) -> tuple[float, float, float]:
    """One ORCA half-plane ``a . v <= b`` (scalar :func:`avoidance._orca_lines`)."""
    dist2 = px * px + py * py
    r2 = rr * rr
    if dist2 > r2:
        wx, wy = vx - px / tau, vy - py / tau
        w2 = wx * wx + wy * wy
        dot1 = wx * px + wy * py
        if dot1 < 0.0 and dot1 * dot1 > r2 * w2:
            wlen = math.sqrt(max(w2, _TINY))
            ux, uy = wx / wlen, wy / wlen
            dx, dy = uy, -ux
            s = rr / tau - wlen
            gx, gy = s * ux, s * uy
        else:
            leg = math.sqrt(max(dist2 - r2, 0.0))
            safe2 = max(dist2, _TINY)
            if (px * wy - py * wx) > 0.0:
                dx, dy = (px * leg - py * rr) / safe2, (px * rr + py * leg) / safe2
            else:
                dx, dy = -(px * leg + py * rr) / safe2, -(-px * rr + py * leg) / safe2
            proj = vx * dx + vy * dy
            gx, gy = proj * dx - vx, proj * dy - vy
    else:
        cx, cy = vx - px / dt, vy - py / dt
        clen = math.sqrt(max(cx * cx + cy * cy, _TINY))
        ucx, ucy = cx / clen, cy / clen
        dx, dy = ucy, -ucx
        s = rr / dt - clen
        gx, gy = s * ucx, s * ucy
    ptx, pty = ox + share * gx, oy + share * gy
    ax, ay = dy, -dx
    return ax, ay, ax * ptx + ay * pty


@njit(cache=True)
def _on_line(a: np.ndarray, b: np.ndarray, i: int, vmax: float, vpx: float, vpy: float,
             tol: float) -> tuple[bool, float, float, int]:
    """RVO2's linearProgram1: the point of line i nearest vp inside the disc and lines < i.

    Also says what holds the point: -1 nothing else (the projection of vp), j >= 0
    line j, -2 / -3 the speed circle (ahead / behind along the line), -4 nothing exact
    (lines within tol of each other).
    """
    ax, ay = a[i, 0], a[i, 1]
    na = math.sqrt(ax * ax + ay * ay)
    fx, fy = b[i] * ax / (na * na), b[i] * ay / (na * na)
    ux, uy = -ay / na, ax / na
    off = abs(b[i]) / na
    if off > vmax + tol:
        return False, 0.0, 0.0, -4
    half = math.sqrt(max(vmax * vmax - off * off, 0.0))
    lo, hi = -half, half
    lo_by, hi_by = -3, -2
    for j in range(i):
        den = a[j, 0] * ux + a[j, 1] * uy
        num = b[j] - (a[j, 0] * fx + a[j, 1] * fy)
        if abs(den) <= 1e-12:
            if num < -tol:
                return False, 0.0, 0.0, -4
            continue
        t = num / den
        if den > 0.0:
            if t < hi:
                hi, hi_by = t, j
        elif t > lo:
            lo, lo_by = t, j
        if lo > hi + tol:
            return False, 0.0, 0.0, -4
    t = ux * (vpx - fx) + uy * (vpy - fy)
    by = -1
    if lo > hi:
        t, by = 0.5 * (lo + hi), -4
    elif t < lo:
        t, by = lo, lo_by
    elif t > hi:
        t, by = hi, hi_by
    return True, fx + t * ux, fy + t * uy, by


@njit(cache=True)
def _as_enumerated(a: np.ndarray, b: np.ndarray, i: int, by: int, vmax: float, vpx: float,
                   vpy: float) -> tuple[float, float]:
    """The optimum on line i held by ``by`` (see _on_line), by the enumeration's formula.

    The same point as the line program's, rounded as :func:`avoidance._closest_feasible`
    rounds it, so that both paths give the same bits where they pick the same optimum.
    """
    ax, ay, bi = a[i, 0], a[i, 1], b[i]
    if by == -1:
        g = ax * vpx + ay * vpy - bi
        return vpx - g * ax, vpy - g * ay
    if by == -2 or by == -3:
        hh = math.sqrt(max(vmax * vmax - bi * bi, 0.0))
        sign = 1.0 if by == -2 else -1.0
        return bi * ax + sign * (hh * -ay), bi * ay + sign * (hh * ax)
    lo, hi = min(i, by), max(i, by)
    det = a[lo, 0] * a[hi, 1] - a[lo, 1] * a[hi, 0]
    return ((b[lo] * a[hi, 1] - b[hi] * a[lo, 1]) / det,
            (a[lo, 0] * b[hi] - a[hi, 0] * b[lo]) / det)


@njit(cache=True)
def _worst(a: np.ndarray, b: np.ndarray, c: int, vmax: float, x: float, y: float) -> float:
    """The candidate test of the enumeration: the largest violation, speed circle included."""
    worst = -np.inf
    for i in range(c):
        worst = max(worst, x * a[i, 0] + y * a[i, 1] - b[i])
    return max(worst, math.hypot(x, y) - vmax)


@njit(cache=True)
def _program(a: np.ndarray, b: np.ndarray, c: int, vmax: float, vpx: float, vpy: float,
             tol: float) -> tuple[bool, float, float]:
    """RVO2's linearProgram2: nearest point to vp in the disc and the first c half-planes."""
    speed = math.hypot(vpx, vpy)
    clip = min(1.0, vmax / max(speed, _TINY))
    x, y = vpx * clip, vpy * clip
    last, held = -1, -1
    for i in range(c):
        ax, ay = a[i, 0], a[i, 1]
        if ax * x + ay * y - b[i] > 0.0:
            if ax * ax + ay * ay < 1e-24:  # a zero normal: 0 <= b or nothing
                if b[i] < -tol:
                    return False, x, y
                continue
            ok, nx, ny, by = _on_line(a, b, i, vmax, vpx, vpy, tol)
            if not ok:
                return False, x, y
            x, y, last, held = nx, ny, i, by
    if last >= 0 and held != -4 and abs(a[last, 0] ** 2 + a[last, 1] ** 2 - 1.0) < 1e-12:
        ex, ey = _as_enumerated(a, b, last, held, vmax, vpx, vpy)
        if _worst(a, b, c, vmax, ex, ey) <= tol:
            x, y = ex, ey
    return _worst(a, b, c, vmax, x, y) <= tol, x, y


@njit(cache=True)
def _worst_line(a: np.ndarray, b: np.ndarray, c: int, x: float, y: float) -> float:
    lines = -np.inf
    for i in range(c):
        lines = max(lines, x * a[i, 0] + y * a[i, 1] - b[i])
    return lines


@njit(cache=True)
def _least_violation(a: np.ndarray, b: np.ndarray, c: int, vmax: float, vpx: float,
                     vpy: float, tol: float) -> tuple[float, float]:
    """:func:`avoidance._least_violation` for one robot, its candidates in the same order."""
    cap = vmax + tol  # tol = VEL_RTOL * vmax, as numpy's speed test
    best, bx, by = _worst_line(a, b, c, 0.0, 0.0), 0.0, 0.0
    for i in range(c):
        norm = max(math.hypot(a[i, 0], a[i, 1]), 1e-300)
        x, y = -vmax / norm * a[i, 0], -vmax / norm * a[i, 1]
        if math.hypot(x, y) <= cap:
            w = _worst_line(a, b, c, x, y)
            if w < best:
                best, bx, by = w, x, y
    for sign in (1.0, -1.0):
        for i in range(c):
            for j in range(i + 1, c):
                dx, dy = a[i, 0] - a[j, 0], a[i, 1] - a[j, 1]
                e = b[i] - b[j]
                d2 = max(dx * dx + dy * dy, 1e-300)
                h2 = vmax * vmax - e * e / d2
                if h2 < 0.0 or d2 <= 1e-18:
                    continue
                h = math.sqrt(h2) / math.sqrt(d2)
                x, y = e / d2 * dx + sign * h * -dy, e / d2 * dy + sign * h * dx
                if math.hypot(x, y) <= cap:
                    w = _worst_line(a, b, c, x, y)
                    if w < best:
                        best, bx, by = w, x, y
    for i in range(c):
        for j in range(i + 1, c):
            for k in range(j + 1, c):
                d1x, d1y = a[i, 0] - a[j, 0], a[i, 1] - a[j, 1]
                d2x, d2y = a[i, 0] - a[k, 0], a[i, 1] - a[k, 1]
                e1, e2 = b[i] - b[j], b[i] - b[k]
                det = d1x * d2y - d1y * d2x
                if abs(det) <= 1e-12:
                    continue
                x = (e1 * d2y - e2 * d1y) / det
                y = (d1x * e2 - d2x * e1) / det
                if math.hypot(x, y) <= cap:
                    w = _worst_line(a, b, c, x, y)
                    if w < best:
                        best, bx, by = w, x, y
    return bx, by


@njit(cache=True)
def _closest_on_edge(px: float, py: float, edges: np.ndarray, e: int) -> tuple[float, float, float]:
    """Closest point of edge e to (px, py) and its distance (as closest_points_on_segments)."""
    ax, ay = edges[e, 0, 0], edges[e, 0, 1]
    ex, ey = edges[e, 1, 0] - ax, edges[e, 1, 1] - ay
    len2 = max(ex * ex + ey * ey, _TINY)
    t = min(max(((px - ax) * ex + (py - ay) * ey) / len2, 0.0), 1.0)
    cx, cy = ax + t * ex, ay + t * ey
    return cx, cy, math.hypot(cx - px, cy - py)


@njit(cache=True)
def _box_far(px: float, py: float, edges: np.ndarray, e: int, far: float) -> bool:
    """Whether edge e's bounding box is farther than ``far`` from (px, py) along x or y."""
    ax, bx = edges[e, 0, 0], edges[e, 1, 0]
    ay, by = edges[e, 0, 1], edges[e, 1, 1]
    return (px < min(ax, bx) - far or px > max(ax, bx) + far
            or py < min(ay, by) - far or py > max(ay, by) + far)


@njit(cache=True)
def velocities(p: np.ndarray, vp: np.ndarray, vc: np.ndarray, r: np.ndarray, vmax: np.ndarray,
               edges: np.ndarray, q: np.ndarray, u: np.ndarray, rk: np.ndarray, dt: float,
               tau: float, tau_obs: float, max_neighbors: int, max_edges: int,
               rtol: float) -> np.ndarray:
    """:func:`avoidance.safe_velocities` for validated arrays (see there)."""
    m, n_edges, n_mov = p.shape[0], edges.shape[0], q.shape[0]
    out = np.empty((m, 2))
    cap = 2 * (m + n_edges + n_mov) + 2
    a = np.empty((cap, 2))
    b = np.empty(cap)
    hard = np.empty(cap, dtype=np.bool_)
    ha = np.empty((cap, 2))
    hb = np.empty(cap)
    keys = np.empty(cap)
    idx = np.empty(cap, dtype=np.int64)
    n_orca = min(max_neighbors, m - 1)
    n_obs = min(max_edges, n_edges)
    n_morca = min(max_neighbors, n_mov)
    okeys = np.empty(max(n_orca, n_obs, n_morca, 1))
    oidx = np.empty(max(n_orca, n_obs, n_morca, 1), dtype=np.int64)
    ex_x = np.empty(n_edges)
    ex_y = np.empty(n_edges)
    ex_d = np.empty(n_edges)
    r_top = r.max()
    v_top = vmax.max()
    for i in range(m):
        pix, piy, ri, vi = p[i, 0], p[i, 1], r[i], vmax[i]
        tol = rtol * vi
        c = 0
        # robots: step safety for all within reach (in order of slack), ORCA for the nearest
        nk = 0
        no = 0
        # beyond both reaches a neighbour has no half-plane (nor a place among the ORCA
        # neighbours that are within reach): skip it on the squared distance
        far = (ri + r_top + (vi + v_top) * max(dt, tau)) * (1.0 + 1e-9)
        for j in range(m):
            if j == i:
                continue
            dx, dy = p[j, 0] - pix, p[j, 1] - piy
            if dx * dx + dy * dy > far * far:
                continue
            d = math.hypot(dx, dy)
            reach = ri + r[j] + (vi + vmax[j]) * dt
            if d < reach:
                nk = _insert(keys, idx, nk, cap, d - reach, j)
            if n_orca > 0:
                no = _insert(okeys, oidx, no, n_orca, d, j)
        for s in range(nk):
            j = idx[s]
            dx, dy = p[j, 0] - pix, p[j, 1] - piy
            d = math.hypot(dx, dy)
            dd = max(d, _TINY)
            a[c, 0], a[c, 1] = dx / dd, dy / dd
            b[c] = (d - (ri + r[j])) / (2.0 * dt) - tol
            hard[c] = True
            c += 1
        for s in range(no):
            j = oidx[s]
            if okeys[s] < ri + r[j] + (vi + vmax[j]) * tau:
                ax, ay, bb = _orca(p[j, 0] - pix, p[j, 1] - piy, vc[i, 0] - vc[j, 0],
                                   vc[i, 1] - vc[j, 1], ri + r[j], vc[i, 0], vc[i, 1],
                                   tau, dt, 0.5)
                a[c, 0], a[c, 1], b[c] = ax, ay, bb
                hard[c] = False
                c += 1
        # wall edges: step safety within reach (nearest first), ORCA for the nearest
        nk = 0
        no = 0
        reach = ri + vi * dt
        far = (ri + vi * max(dt, tau_obs)) * (1.0 + 1e-9)
        for e in range(n_edges):
            if _box_far(pix, piy, edges, e, far):
                continue
            cx, cy, d = _closest_on_edge(pix, piy, edges, e)
            ex_x[e], ex_y[e], ex_d[e] = cx, cy, d
            if d < reach:
                nk = _insert(keys, idx, nk, cap, d, e)
            if n_obs > 0:
                no = _insert(okeys, oidx, no, n_obs, d, e)
        for s in range(nk):
            e = idx[s]
            d = ex_d[e]
            dd = max(d, _TINY)
            a[c, 0], a[c, 1] = (ex_x[e] - pix) / dd, (ex_y[e] - piy) / dd
            b[c] = (d - ri) / dt - tol
            hard[c] = True
            c += 1
        reach_obs = ri + vi * tau_obs
        for s in range(no):
            e = oidx[s]
            d = ex_d[e]
            if d < reach_obs:
                dd = max(d, _TINY)
                a[c, 0], a[c, 1] = (ex_x[e] - pix) / dd, (ex_y[e] - piy) / dd
                b[c] = (d - ri) / tau_obs
                hard[c] = False
                c += 1
        # movers: they do not react, the robot takes all of the avoidance
        nk = 0
        no = 0
        for k in range(n_mov):
            dx, dy = q[k, 0] - pix, q[k, 1] - piy
            d = math.hypot(dx, dy)
            reach = ri + rk[k] + (vi + math.hypot(u[k, 0], u[k, 1])) * dt
            if d < reach:
                nk = _insert(keys, idx, nk, cap, d - reach, k)
            if n_morca > 0:
                no = _insert(okeys, oidx, no, n_morca, d, k)
        for s in range(nk):
            k = idx[s]
            dx, dy = q[k, 0] - pix, q[k, 1] - piy
            d = math.hypot(dx, dy)
            dd = max(d, _TINY)
            nx, ny = dx / dd, dy / dd
            a[c, 0], a[c, 1] = nx, ny
            b[c] = (nx * u[k, 0] + ny * u[k, 1]) + (d - (ri + rk[k])) / dt - tol
            hard[c] = True
            c += 1
        for s in range(no):
            k = oidx[s]
            reach = ri + rk[k] + (vi + math.hypot(u[k, 0], u[k, 1])) * tau_obs
            if okeys[s] < reach:
                ax, ay, bb = _orca(q[k, 0] - pix, q[k, 1] - piy, vc[i, 0] - u[k, 0],
                                   vc[i, 1] - u[k, 1], ri + rk[k], vc[i, 0], vc[i, 1],
                                   tau_obs, dt, 1.0)
                a[c, 0], a[c, 1], b[c] = ax, ay, bb
                hard[c] = False
                c += 1
        vpx, vpy = vp[i, 0], vp[i, 1]
        ok, x, y = _program(a, b, c, vi, vpx, vpy, tol)
        if not ok:  # ORCA over-constrains this robot: step safety alone decides
            h = 0
            for s in range(c):
                if hard[s]:
                    ha[h, 0], ha[h, 1], hb[h] = a[s, 0], a[s, 1], b[s]
                    h += 1
            ok, x, y = _program(ha, hb, h, vi, vpx, vpy, tol)
            if not ok:
                x, y = _least_violation(ha, hb, h, vi, vpx, vpy, tol)
        out[i, 0], out[i, 1] = x, y
    return out


@njit(cache=True)
def _strip(x: np.ndarray, order: np.ndarray, xi: float, far: float) -> tuple[int, int]:
    """The range of ``order`` (x ascending) whose x lie within ``far`` of ``xi``."""
    lo, hi = 0, x.shape[0]
    while lo < hi:  # first with x >= xi - far
        mid = (lo + hi) // 2
        if x[order[mid]] < xi - far:
            lo = mid + 1
        else:
            hi = mid
    end = lo
    while end < x.shape[0] and x[order[end]] <= xi + far:
        end += 1
    return lo, end


@njit(cache=True)
def steps_safe(p: np.ndarray, w: np.ndarray, r: np.ndarray, vmax: np.ndarray,
               edges: np.ndarray, q: np.ndarray, u: np.ndarray, rk: np.ndarray,
               dt: float) -> np.ndarray:
    """:func:`avoidance.step_is_safe` for validated arrays (see there).

    Neighbours and movers come from a sweep along x (sorted once): only those in a strip
    as wide as the farthest reach are tested, which gives the all-pairs answer since a
    step is safe when no half-plane within reach is violated, in any order.
    """
    m, n_pts, n_mov = p.shape[0], w.shape[1], q.shape[0]
    ok = np.ones(m, dtype=np.bool_)
    r_top, v_top = r.max(), vmax.max()
    px = p[:, 0].copy()
    order = np.argsort(px)
    qx = q[:, 0].copy()
    q_order = np.argsort(qx)
    speed = np.empty(n_mov)
    for k in range(n_mov):
        speed[k] = math.hypot(u[k, 0], u[k, 1])
    rk_top = rk.max() if n_mov else 0.0
    u_top = speed.max() if n_mov else 0.0
    for i in range(m):
        pix, piy, ri, vi = p[i, 0], p[i, 1], r[i], vmax[i]
        safe = True
        far = (ri + r_top + (vi + v_top) * dt) * (1.0 + 1e-9)
        lo, hi = _strip(px, order, pix, far)
        for t in range(lo, hi):
            j = order[t]
            if j == i or not safe:
                continue
            dx, dy = p[j, 0] - pix, p[j, 1] - piy
            if dx * dx + dy * dy > far * far:
                continue
            d = math.hypot(dx, dy)
            rr = ri + r[j]
            if d < rr + (vi + vmax[j]) * dt:
                dd = max(d, _TINY)
                nx, ny = dx / dd, dy / dd
                rhs = 0.5 * (d - rr) + 1e-12
                for k in range(n_pts):
                    if nx * (w[i, k, 0] - pix) + ny * (w[i, k, 1] - piy) > rhs:
                        safe = False
        reach = ri + vi * dt
        for e in range(edges.shape[0]):
            if not safe:
                break
            if _box_far(pix, piy, edges, e, reach * (1.0 + 1e-9)):
                continue
            cx, cy, d = _closest_on_edge(pix, piy, edges, e)
            if d < reach:
                dd = max(d, _TINY)
                nx, ny = (cx - pix) / dd, (cy - piy) / dd
                rhs = d - ri + 1e-12
                for k in range(n_pts):
                    if nx * (w[i, k, 0] - pix) + ny * (w[i, k, 1] - piy) > rhs:
                        safe = False
        if not safe or not n_mov:
            ok[i] = safe
            continue
        lo, hi = _strip(qx, q_order, pix, (ri + rk_top + (vi + u_top) * dt) * (1.0 + 1e-9))
        for t in range(lo, hi):
            k = q_order[t]
            if not safe:
                break
            dx, dy = q[k, 0] - pix, q[k, 1] - piy
            d = math.hypot(dx, dy)
            rr = ri + rk[k]
            if d < rr + (vi + speed[k]) * dt:
                dd = max(d, _TINY)
                nx, ny = dx / dd, dy / dd
                rhs = d - rr + 1e-12
                nu = dt * (nx * u[k, 0] + ny * u[k, 1])
                for s in range(n_pts):
                    if nx * (w[i, s, 0] - pix) + ny * (w[i, s, 1] - piy) - nu > rhs:
                        safe = False
        ok[i] = safe
    return ok


@njit(cache=True)
def edge_grid(edges: np.ndarray, x0: float, y0: float, cell: float, nx: int,
              ny: int) -> tuple[np.ndarray, np.ndarray]:
    """Edges bucketed by the grid cells their bounding boxes touch: CSR ``(start, items)``."""
    count = np.zeros(nx * ny + 1, dtype=np.int64)
    for pass_ in range(2):
        if pass_ == 1:
            for c in range(nx * ny):
                count[c + 1] += count[c]
            items = np.empty(count[nx * ny], dtype=np.int64)
            fill = count[:-1].copy()
        for e in range(edges.shape[0]):
            lox = min(edges[e, 0, 0], edges[e, 1, 0])
            hix = max(edges[e, 0, 0], edges[e, 1, 0])
            loy = min(edges[e, 0, 1], edges[e, 1, 1])
            hiy = max(edges[e, 0, 1], edges[e, 1, 1])
            i0 = min(max(math.floor((lox - x0) / cell), 0), nx - 1)
            i1 = min(max(math.floor((hix - x0) / cell), 0), nx - 1)
            j0 = min(max(math.floor((loy - y0) / cell), 0), ny - 1)
            j1 = min(max(math.floor((hiy - y0) / cell), 0), ny - 1)
            for gi in range(i0, i1 + 1):
                for gj in range(j0, j1 + 1):
                    if pass_ == 0:
                        count[gi * ny + gj + 1] += 1
                    else:
                        items[fill[gi * ny + gj]] = e
                        fill[gi * ny + gj] += 1
    return count, items


@njit(cache=True)
def _cross(px: float, py: float, qx: float, qy: float, edges: np.ndarray, e: int) -> bool:
    """The proper-crossing test of :func:`_geometry.segments_cross`, same arithmetic."""
    ax, ay = edges[e, 0, 0], edges[e, 0, 1]
    bx, by = edges[e, 1, 0], edges[e, 1, 1]
    ex, ey = bx - ax, by - ay
    o1 = (py - ay) * ex - (px - ax) * ey
    o2 = (qy - ay) * ex - (qx - ax) * ey
    if not o1 * o2 < 0.0:
        return False
    dx, dy = qx - px, qy - py
    o3 = (ay - py) * dx - (ax - px) * dy
    o4 = (by - py) * dx - (bx - px) * dy
    return o3 * o4 < 0.0


@njit(cache=True)
def _hits(px: float, py: float, qx: float, qy: float, edges: np.ndarray, start: np.ndarray,
          items: np.ndarray, x0: float, y0: float, cell: float, nx: int, ny: int) -> bool:
    """Whether segment p -> q properly crosses an edge of the cells it passes."""
    i0 = min(max(math.floor((min(px, qx) - x0) / cell), 0), nx - 1)
    i1 = min(max(math.floor((max(px, qx) - x0) / cell), 0), nx - 1)
    j0 = min(max(math.floor((min(py, qy) - y0) / cell), 0), ny - 1)
    j1 = min(max(math.floor((max(py, qy) - y0) / cell), 0), ny - 1)
    dx, dy = qx - px, qy - py
    length = math.hypot(dx, dy)
    half_diag = 0.5 * cell * math.sqrt(2.0) * (1.0 + 1e-9) + 1e-12
    for gi in range(i0, i1 + 1):
        for gj in range(j0, j1 + 1):
            if length > 0.0:  # skip cells the segment's line passes far from
                cx = x0 + (gi + 0.5) * cell
                cy = y0 + (gj + 0.5) * cell
                if abs((cx - px) * dy - (cy - py) * dx) > half_diag * length:
                    continue
            c = gi * ny + gj
            for t in range(start[c], start[c + 1]):
                if _cross(px, py, qx, qy, edges, items[t]):
                    return True
    return False


@njit(cache=True)
def segments_cross(p: np.ndarray, q: np.ndarray, edges: np.ndarray, start: np.ndarray,
                   items: np.ndarray, x0: float, y0: float, cell: float, nx: int,
                   ny: int) -> np.ndarray:
    """:func:`_geometry.segments_cross` over the edges of the grid cells each segment passes."""
    n = p.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for s in range(n):
        out[s] = _hits(p[s, 0], p[s, 1], q[s, 0], q[s, 1], edges, start, items, x0, y0, cell,
                       nx, ny)
    return out


@njit(cache=True)
def advance(p: np.ndarray, flat: np.ndarray, offsets: np.ndarray, last: np.ndarray,
            index: np.ndarray, tol: float, lookahead: int, edges: np.ndarray,
            start: np.ndarray, items: np.ndarray, x0: float, y0: float, cell: float, nx: int,
            ny: int) -> np.ndarray:
    """:meth:`Navigator._advance` (``index`` updated in place), then whether each robot's
    waypoint is out of sight (the navigator's replanning test)."""
    m = p.shape[0]
    hidden = np.zeros(m, dtype=np.bool_)
    for i in range(m):
        px, py = p[i, 0], p[i, 1]
        base = offsets[i]
        for _ in range(lookahead):  # past the waypoints reached
            w = base + index[i]
            if index[i] < last[i] and math.hypot(px - flat[w, 0], py - flat[w, 1]) <= tol:
                index[i] += 1
            else:
                break
        for ahead in range(1, lookahead + 1):  # on to the farthest in clear view
            nxt = min(index[i] + ahead, last[i])
            if nxt > index[i]:
                w = base + nxt
                if not _hits(px, py, flat[w, 0], flat[w, 1], edges, start, items, x0, y0,
                             cell, nx, ny):
                    index[i] = nxt
        w = base + index[i]
        hidden[i] = _hits(px, py, flat[w, 0], flat[w, 1], edges, start, items, x0, y0, cell,
                          nx, ny)
    return hidden


@njit(cache=True)
def _near_segment(vx: float, vy: float, px: float, py: float, qx: float, qy: float,
                  eps: float) -> bool:
    """Whether (vx, vy) is within eps of segment p -> q but is neither of its ends."""
    if (vx == px and vy == py) or (vx == qx and vy == qy):
        return False
    ex, ey = qx - px, qy - py
    len2 = ex * ex + ey * ey
    if abs((vx - px) * ey - (vy - py) * ex) > eps * math.sqrt(len2) * (1.0 + 1e-9):
        return False  # farther than eps from the segment's line
    t = 0.0 if len2 <= 0.0 else min(max(((vx - px) * ex + (vy - py) * ey) / len2, 0.0), 1.0)
    return math.hypot(px + t * ex - vx, py + t * ey - vy) <= eps


@njit(cache=True)
def surely_inside(p: np.ndarray, q: np.ndarray, edges: np.ndarray, start: np.ndarray,
                  items: np.ndarray, x0: float, y0: float, cell: float, nx: int, ny: int,
                  eps: float) -> np.ndarray:
    """Segments (ends in the closed region, no proper crossing) that surely lie in the region.

    Such a segment lies in it when no vertex is within eps of it (but at its ends) and its
    midpoint is more than eps from every edge and inside (even-odd rule over the rings):
    then its open part meets no edge, so it stays on the midpoint's side. The rest is
    left for an exact test (False here).
    """
    n = p.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    stamp = np.full(edges.shape[0], -1, dtype=np.int64)
    reach = 0.5 * cell * math.sqrt(2.0) * (1.0 + 1e-9) + eps + 1e-12
    for s in range(n):
        px, py, qx, qy = p[s, 0], p[s, 1], q[s, 0], q[s, 1]
        dx, dy = qx - px, qy - py
        length = math.hypot(dx, dy)
        i0 = min(max(math.floor((min(px, qx) - eps - x0) / cell), 0), nx - 1)
        i1 = min(max(math.floor((max(px, qx) + eps - x0) / cell), 0), nx - 1)
        j0 = min(max(math.floor((min(py, qy) - eps - y0) / cell), 0), ny - 1)
        j1 = min(max(math.floor((max(py, qy) + eps - y0) / cell), 0), ny - 1)
        clear = True
        for gi in range(i0, i1 + 1):
            if not clear:
                break
            for gj in range(j0, j1 + 1):
                if length > 0.0:
                    cx = x0 + (gi + 0.5) * cell
                    cy = y0 + (gj + 0.5) * cell
                    if abs((cx - px) * dy - (cy - py) * dx) > reach * length:
                        continue
                c = gi * ny + gj
                for t in range(start[c], start[c + 1]):
                    e = items[t]
                    if (_near_segment(edges[e, 0, 0], edges[e, 0, 1], px, py, qx, qy, eps)
                            or _near_segment(edges[e, 1, 0], edges[e, 1, 1], px, py, qx, qy,
                                             eps)):
                        clear = False
                        break
                if not clear:
                    break
        if not clear:
            continue
        mx, my = 0.5 * (px + qx), 0.5 * (py + qy)
        # no edge within eps of the midpoint (its cell and the neighbours)
        ci = min(max(math.floor((mx - x0) / cell), 0), nx - 1)
        cj = min(max(math.floor((my - y0) / cell), 0), ny - 1)
        for gi in range(max(ci - 1, 0), min(ci + 2, nx)):
            for gj in range(max(cj - 1, 0), min(cj + 2, ny)):
                c = gi * ny + gj
                for t in range(start[c], start[c + 1]):
                    if _closest_on_edge(mx, my, edges, items[t])[2] <= eps:
                        clear = False
        if not clear:
            continue
        # even-odd along the ray to +x: the edges of the cells right of the midpoint, once each
        inside = False
        for gi in range(ci, nx):
            c = gi * ny + cj
            for t in range(start[c], start[c + 1]):
                e = items[t]
                if stamp[e] == s:
                    continue
                stamp[e] = s
                ay, by = edges[e, 0, 1], edges[e, 1, 1]
                if (ay > my) != (by > my):
                    ax, bx = edges[e, 0, 0], edges[e, 1, 0]
                    if mx < ax + (my - ay) * (bx - ax) / (by - ay):
                        inside = not inside
        out[s] = inside
    return out



@njit(cache=True)
def sure_cells(edges: np.ndarray, x0: float, y0: float, h: float, nx: int, ny: int,
               eps: float) -> np.ndarray:
    """Raster ``(nx, ny)`` of the square cells of side h (from x0, y0) that lie inside the
    region the edges bound with no edge within eps of them.

    A cell is near an edge when its centre is within half its diagonal plus eps of it;
    a cell no edge is near lies wholly on its centre's side, told by the even-odd rule
    along its row (robust there, the centre being far from every edge).
    """
    near = np.zeros((nx, ny), dtype=np.bool_)
    reach = 0.5 * h * math.sqrt(2.0) * (1.0 + 1e-9) + eps
    for e in range(edges.shape[0]):
        ax, ay, bx, by = edges[e, 0, 0], edges[e, 0, 1], edges[e, 1, 0], edges[e, 1, 1]
        i0 = max(math.floor((min(ax, bx) - reach - x0) / h), 0)
        i1 = min(math.floor((max(ax, bx) + reach - x0) / h), nx - 1)
        j0 = max(math.floor((min(ay, by) - reach - y0) / h), 0)
        j1 = min(math.floor((max(ay, by) + reach - y0) / h), ny - 1)
        for gi in range(i0, i1 + 1):
            for gj in range(j0, j1 + 1):
                if not near[gi, gj]:
                    cx, cy = x0 + (gi + 0.5) * h, y0 + (gj + 0.5) * h
                    if _closest_on_edge(cx, cy, edges, e)[2] <= reach:
                        near[gi, gj] = True
    out = np.zeros((nx, ny), dtype=np.bool_)
    xs = np.empty(edges.shape[0])
    for gj in range(ny):
        cy = y0 + (gj + 0.5) * h
        n = 0
        for e in range(edges.shape[0]):
            ay, by = edges[e, 0, 1], edges[e, 1, 1]
            if (ay > cy) != (by > cy):
                ax, bx = edges[e, 0, 0], edges[e, 1, 0]
                xs[n] = ax + (cy - ay) * (bx - ax) / (by - ay)
                n += 1
        cuts = np.sort(xs[:n])
        k = 0
        for gi in range(nx):
            cx = x0 + (gi + 0.5) * h
            while k < n and cuts[k] <= cx:
                k += 1
            out[gi, gj] = (n - k) % 2 == 1 and not near[gi, gj]
    return out


@njit(cache=True)
def _sure_point(x: float, y: float, sure: np.ndarray, x0: float, y0: float,
                h: float) -> bool:
    gi = math.floor((x - x0) / h)
    gj = math.floor((y - y0) / h)
    if gi < 0 or gj < 0 or gi >= sure.shape[0] or gj >= sure.shape[1]:
        return False
    return sure[gi, gj]


@njit(cache=True)
def sure_points(p: np.ndarray, sure: np.ndarray, x0: float, y0: float,
                h: float) -> np.ndarray:
    """Whether each point lies in a cell of the :func:`sure_cells` raster."""
    out = np.zeros(p.shape[0], dtype=np.bool_)
    for s in range(p.shape[0]):
        out[s] = _sure_point(p[s, 0], p[s, 1], sure, x0, y0, h)
    return out


@njit(cache=True)
def plain_view(p: np.ndarray, q: np.ndarray, sure: np.ndarray, sx0: float, sy0: float,
               h: float, edges: np.ndarray, start: np.ndarray, items: np.ndarray, x0: float,
               y0: float, cell: float, nx: int, ny: int, eps: float) -> np.ndarray:
    """Pairs whose both ends lie in sure cells (:func:`sure_cells`) and whose segment
    crosses no edge and surely lies in the region (:func:`surely_inside`). False where
    only an exact test can tell.
    """
    out = np.zeros(p.shape[0], dtype=np.bool_)
    for s in range(p.shape[0]):
        out[s] = (_sure_point(p[s, 0], p[s, 1], sure, sx0, sy0, h)
                  and _sure_point(q[s, 0], q[s, 1], sure, sx0, sy0, h)
                  and not _hits(p[s, 0], p[s, 1], q[s, 0], q[s, 1], edges, start, items, x0,
                                y0, cell, nx, ny))
    which = np.flatnonzero(out)
    if which.shape[0]:
        ok = surely_inside(p[which], q[which], edges, start, items, x0, y0, cell, nx, ny, eps)
        for t in range(which.shape[0]):
            out[which[t]] = ok[t]
    return out


@njit(cache=True)
def best_pairs(leave: np.ndarray, between: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """For each row i, the flat index ``f * v + l`` of the least ``(leave[i, f] +
    between[f, l]) + reach[i, l]``, the first in C order among ties (numpy's argmin of
    the summed ``(n, v, v)`` array, without it)."""
    n, v = leave.shape
    out = np.zeros(n, dtype=np.int64)
    for i in range(n):
        best = (leave[i, 0] + between[0, 0]) + reach[i, 0]
        at = 0
        for f in range(v):
            lf = leave[i, f]
            for m in range(v):
                t = (lf + between[f, m]) + reach[i, m]
                if t < best:
                    best, at = t, f * v + m
        out[i] = at
    return out
