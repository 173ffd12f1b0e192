"""The switched run's step loop, compiled: exact steps in one regime until a switching variable
leaves its interval, the instant bracketed on the step's binary lattice.

A piece of ``2^p`` lattice units (the step is ``2^LEVELS``) moves the state by the regime's
``Phi[LEVELS - p]``. The loop takes the largest piece that fits the rest of the step (and the
bracket, while one is being narrowed); a piece that would leave the regime is halved, down to
one unit, which is taken: the switch is then at most one unit late, and the loop returns so
that the caller changes the regime. Each piece adds ``y y^T`` of its start to its level's
accumulator (the books, :meth:`regensus.response.nonlinear.plant.Regime.P`).
"""

from __future__ import annotations

import numba
import numpy as np

from ..control.stepping import clip_current

__all__ = ["advance", "variables"]


@numba.njit(cache=True)
def _inside(V, lo, hi, y):  # pragma: no cover - compiled
    for e in range(V.shape[0]):
        w = 0.0
        for j in range(y.size):
            w += V[e, j] * y[j]
        if w < lo[e] or w >= hi[e]:
            return False
    return True


@numba.njit(cache=True)
def _currents(y, K1, K2, a, b, gated, Vr, ke, Rm, bound, semi, i_max, p_max, ci, I, k):
    """The law's currents at a node, clipped by the converter
    (:func:`regensus.response.control.stepping.clip_current`), into ``y`` and ``I[k]``."""
    m = y.size
    for j in range(K1.shape[0]):
        use1 = True
        if gated[j]:
            sa = 0.0
            sb = 0.0
            for c in range(m):
                sa += a[j, c] * y[c]
                sb += b[j, c] * y[c]
            use1 = sa * sb > 0.0
        cur = 0.0
        v = 0.0
        for c in range(m):
            cur += (K1[j, c] if use1 else K2[j, c]) * y[c]
            v += Vr[j, c] * y[c]
        I[k, j] = clip_current(cur, v, bound[j], semi, i_max, p_max, ke[j], Rm[j])
    for j in range(K1.shape[0]):  # every current from the same sampled state
        y[ci + j] = I[k, j]


@numba.njit(cache=True)
def advance(Phi, V, lo, hi, U, Sl, y, S, X, k, units, levels, base, control, K1, K2, a, b,
            gated, Vr, ke, Rm, bound, semi, i_max, p_max, ci, I):  # pragma: no cover - compiled
    """Step from step ``k`` (``units`` of it done) in one regime.

    ``Phi`` (levels + 1, m, m): the regime's transitions; ``V`` (n_var, m): the switching
    variables' rows, which must stay in ``[lo, hi)``; ``U`` (n_t, n_in), ``Sl`` (n_t - 1, n_in):
    the road's heights and each step's slope, set into ``y`` from ``base``; ``y`` (m,): the
    state, updated in place; ``S`` (levels + 1, m, m): the regime's accumulators; ``X`` (n_t,
    m): the samples, written at each step's end. Under ``control`` each node sets the motors'
    currents (from ``ci`` in ``y``, and ``I[k]``) by the law's rows over ``y`` (``K1``, ``K2``,
    the gate's ``a``, ``b``, the stroke velocities ``Vr``) and the converter's clip.

    Returns ``(status, k, units)``: status 0 at the end of the road, 1 at a switch within a
    step (``y`` is the state one lattice unit after the crossing at most), 2 at a switch at a
    node (the road's slope changed there).
    """
    full = 1 << levels
    m = y.size
    ni = U.shape[1]
    n_t = U.shape[0]
    z = np.empty(m)
    limit = full
    node = units == 0  # at a node: the road's slope of the new step, checked once
    while k < n_t - 1:
        if node:
            for j in range(ni):
                y[base + j] = U[k, j]
                y[base + ni + j] = Sl[k, j]
            if control:
                _currents(y, K1, K2, a, b, gated, Vr, ke, Rm, bound, semi, i_max, p_max, ci,
                          I, k)
            if not _inside(V, lo, hi, y):
                return 2, k, units
            limit = full
            node = False
        rest = full - units
        size = rest if rest < limit else limit
        p = 0
        while (1 << (p + 1)) <= size:
            p += 1
        size = 1 << p
        lev = levels - p
        P = Phi[lev]
        for i in range(m):
            acc = 0.0
            for j in range(m):
                acc += P[i, j] * y[j]
            z[i] = acc
        ok = _inside(V, lo, hi, z)
        if ok or size == 1:
            Sv = S[lev]
            for i in range(m):
                yi = y[i]
                if yi != 0.0:
                    for j in range(m):
                        Sv[i, j] += yi * y[j]
            for i in range(m):
                y[i] = z[i]
            units += size
            if units == full:
                for i in range(m):
                    X[k + 1, i] = y[i]
                k += 1
                units = 0
                node = True
            if not ok:
                return 1, k, units
            continue
        limit = size >> 1
    return 0, k, units


@numba.njit(cache=True)
def variables(V, y, w):  # pragma: no cover - compiled
    """The switching variables ``V y`` into ``w``, summed as :func:`advance` sums them (so a
    value on a break falls on the same side in both)."""
    for e in range(V.shape[0]):
        acc = 0.0
        for j in range(y.size):
            acc += V[e, j] * y[j]
        w[e] = acc
