"""The right-hand side of the rectifier-and-supercapacitor harvester without a coil inductance,
compiled with numba: RK45 calls it tens of thousands of times on a few small arrays, where
NumPy's cost per operation, not the arithmetic, is what the time goes to.

Nothing is restated: the mechanics are the loaded model's one matrix ``W`` from
``x = [q, q', u, u', F]`` to the accelerations and every element's relative coordinate and
rate (:attr:`regensus.model.loaded.LoadedMechanics._kernel`), and the circuit is the bridge law
of :func:`regensus.response.harvester.integrate_bridge`, term by term in the same order as its
NumPy form (which the tests hold it to).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def bridge_rhs(y, u, ud, W, G_m, k, c, damper, tire, H, k_e, k_f, R_m, R, esr, vd2, g_leak,
               vmax, capacitance, out):  # pragma: no cover - compiled
    """Fill ``out`` with ``dy/dt`` of the state ``y`` (rows: q, q', v_c, the motors' seven
    books, the vehicle's three; each row over the cases)."""
    nc = W.shape[0]
    nm = G_m.shape[1]
    n = G_m.shape[2]
    ni = u.shape[1]
    E = k.shape[1]
    ns = 2 * n + nm
    x = np.empty(2 * n + 2 * ni + nm)
    for j in range(nc):
        for a in range(n):
            x[a] = y[a * nc + j]
            x[n + a] = y[(n + a) * nc + j]
            out[a * nc + j] = x[n + a]
        for a in range(ni):
            x[2 * n + a] = u[j, a]
            x[2 * n + ni + a] = ud[j, a]
        for m in range(nm):
            v = 0.0
            for a in range(n):
                v += G_m[j, m, a] * x[n + a]
            vc = y[(2 * n + m) * nc + j]
            emf = k_e[j, m] * abs(v)
            i = max(0.0, emf - vd2 - vc) / R[j, m]
            F = k_f[j, m] * i * np.sign(v)
            x[2 * n + 2 * ni + m] = F
            net = i - g_leak * vc
            clamp = vc >= vmax and net > 0
            out[(2 * n + m) * nc + j] = 0.0 if clamp else net / capacitance
            books = (F * v, emf * i, i * i * R_m[j, m], i * i * esr, vd2 * i,
                     g_leak * vc * vc, vc * net if clamp else 0.0)
            for b in range(7):
                out[(ns + b * nm + m) * nc + j] = books[b]
        p_road = 0.0
        p_damp = 0.0
        p_tire = 0.0
        for row in range(n + 2 * E):
            s = 0.0
            for col in range(x.shape[0]):
                s += W[j, row, col] * x[col]
            if row < n:
                out[(n + row) * nc + j] = s
            elif row < n + E:
                x_e = row - n  # the element's relative coordinate: its spring's force later
                out_d = s
                W_r = 0.0
                for col in range(x.shape[0]):
                    W_r += W[j, row + E, col] * x[col]
                cr = c[j, x_e] * W_r
                road = 0.0
                for a in range(ni):
                    road += ud[j, a] * H[x_e, a]
                p_road -= (k[j, x_e] * out_d + cr) * road
                p_damp += cr * W_r * damper[x_e]
                p_tire += cr * W_r * tire[x_e]
            else:
                break
        out[(ns + 7 * nm) * nc + j] = p_road
        out[(ns + 7 * nm + 1) * nc + j] = p_damp
        out[(ns + 7 * nm + 2) * nc + j] = p_tire
