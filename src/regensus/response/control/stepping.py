"""The controlled run's sample loop, compiled: the law, the converter's clip and the exact step.

Between two control samples the currents are held and the road is linear in time, so the state
moves exactly by ``x[k+1] = Phi x[k] + w[k] + Gamma_i i[k]`` (``w[k]`` the held road's share,
computed beforehand for every step). At each sample the law gives the desired currents from
``z = [x, u]`` (and a controller's own state, for a dynamic controller), and the converter clips
them (:mod:`regensus.response.control.converter`). The loop is the only part that cannot be
vectorised: each current depends on the state the previous one made.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["run_steps", "clip_current"]


@numba.njit(cache=True)
def clip_current(cur, v, bound, semi, i_max, p_max, ke, Rm):  # pragma: no cover - compiled
    """The converter's clip of one motor's desired current ``cur`` [A] at its stroke velocity
    ``v``: in semi-active operation between 0 and ``bound v``; ``|i| <= i_max``; and the
    terminal power ``|k_e v i - R_m i^2| <= p_max``, the current scaled down to the root."""
    if semi:
        lim = bound * v
        cur = min(max(cur, min(0.0, lim)), max(0.0, lim))
    cur = min(max(cur, -i_max), i_max)
    aa = ke * v * cur
    bb = Rm * cur * cur
    p = aa - bb
    if p > p_max:  # generating too much: the smaller root of bb s^2 - aa s + P = 0
        disc = aa * aa - 4.0 * bb * p_max
        if bb > 0.0 and disc >= 0.0:
            cur *= (aa - np.sqrt(disc)) / (2.0 * bb)
        else:
            cur *= p_max / aa
    elif p < -p_max:  # driving too hard: the root of bb s^2 - aa s - P = 0 in (0, 1)
        if bb > 0.0:
            cur *= (aa + np.sqrt(aa * aa + 4.0 * bb * p_max)) / (2.0 * bb)
        else:
            cur *= -p_max / aa
    return cur


@numba.njit(cache=True)
def run_steps(Phi, Gi, w, x0, U, K1, K2, a, b, gated, V, ke, Rm, bound, semi, i_max,
              p_max, Ac, Bc, Cc, Dc, Cm, Dm, X, I):  # pragma: no cover - compiled
    """Step the controlled plant over every sample.

    ``X`` (steps + 1, d) receives the states and ``I`` (steps, n_motor) the held currents.
    The desired current of motor ``j`` is ``K1[j] z`` (or ``K2[j] z`` when the motor is gated
    and ``(a[j] z)(b[j] z) <= 0``), plus a dynamic controller's ``Cc xi + Dc y`` with
    ``y = Cm z + Dm i_previous`` (the measurements, taken with the current held before the
    sample) and ``xi[k+1] = Ac xi + Bc y``. Then: in semi-active operation (``semi``) the current
    is clipped to between 0 and ``bound[j] v``; ``|i| <= i_max``; and ``|k_e v i - R_m i^2| <=
    p_max`` by scaling the current down.
    """
    d = Phi.shape[0]
    nm = Gi.shape[1]
    ni = U.shape[1]
    nz = d + ni
    nc = Ac.shape[0]
    ny = Cm.shape[0]
    steps = w.shape[0]
    z = np.empty(nz)
    xi = np.zeros(nc)
    xi_next = np.zeros(nc)
    x_next = np.empty(d)
    y = np.zeros(ny)
    i_prev = np.zeros(nm)
    x = x0.copy()
    X[0] = x
    for k in range(steps):
        for r in range(d):
            z[r] = x[r]
        for r in range(ni):
            z[d + r] = U[k, r]
        for r in range(ny):
            s = 0.0
            for c in range(nz):
                s += Cm[r, c] * z[c]
            for c in range(nm):
                s += Dm[r, c] * i_prev[c]
            y[r] = s
        for j in range(nm):
            use1 = True
            if gated[j]:
                sa = 0.0
                sb = 0.0
                for c in range(nz):
                    sa += a[j, c] * z[c]
                    sb += b[j, c] * z[c]
                use1 = sa * sb > 0.0
            cur = 0.0
            v = 0.0
            for c in range(nz):
                cur += (K1[j, c] if use1 else K2[j, c]) * z[c]
                v += V[j, c] * z[c]
            for c in range(nc):
                cur += Cc[j, c] * xi[c]
            for c in range(ny):
                cur += Dc[j, c] * y[c]
            cur = clip_current(cur, v, bound[j], semi, i_max, p_max, ke[j], Rm[j])
            I[k, j] = cur
            i_prev[j] = cur
        for r in range(nc):
            s = 0.0
            for c in range(nc):
                s += Ac[r, c] * xi[c]
            for c in range(ny):
                s += Bc[r, c] * y[c]
            xi_next[r] = s
        for r in range(nc):
            xi[r] = xi_next[r]
        for r in range(d):
            s = w[k, r]
            for c in range(d):
                s += Phi[r, c] * x[c]
            for c in range(nm):
                s += Gi[r, c] * I[k, c]
            x_next[r] = s
        for r in range(d):
            x[r] = x_next[r]
            X[k + 1, r] = x_next[r]
