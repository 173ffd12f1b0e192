"""Numba-compiled harmonic solve of a vehicle model, point by point, for large grids.

The equations are not restated: the dynamic stiffness ``D = K - w^2 M + j w C(f)`` and the
right-hand side ``(K_u + j w C_u) U`` are assembled from the model's own connections ``G, H``
and coefficients (:meth:`regensus.model.VehicleModel.stacked` and
:meth:`~regensus.model.VehicleModel.coefficients`), sparsely: the elements that share a
connection (a suspension's spring, damper and motor) are summed first, and only the non-zero
entries of each ``G^T G`` are visited. Each point is then solved by Gaussian elimination with
partial pivoting, in registers: no per-matrix call overhead and no grid-sized temporaries.
Imported only for grids large enough to need it (see ``general.COMPILED_MIN_POINTS``).
"""

from __future__ import annotations

import numba
import numpy as np

#: points per block of the parallel loop (each block has its own work arrays): small enough
#: that one design's few thousand spectral lines are shared among the threads
BLOCK = 256


@numba.njit(cache=True, parallel=True)
def _solve_points(rows_i, rows_j, rows_v, row_start, tire_row, tire_in, tire_coef, group_of,
                  k, c, mass, w, U, X):  # pragma: no cover - compiled
    """Blocks of points in parallel (numba.prange), each solved by :func:`_solve_block`."""
    N = k.shape[0]
    n_blocks = (N + BLOCK - 1) // BLOCK
    for b in numba.prange(n_blocks):
        _solve_block(rows_i, rows_j, rows_v, row_start, tire_row, tire_in, tire_coef,
                     group_of, k, c, mass, w, U, X, b * BLOCK, min(N, (b + 1) * BLOCK))


@numba.njit(cache=True)
def _solve_block(rows_i, rows_j, rows_v, row_start, tire_row, tire_in, tire_coef, group_of,
                 k, c, mass, w, U, X, first, last):  # pragma: no cover - compiled
    """For each point p of the block: assemble D and the right-hand side, solve D X[p] = r."""
    n = mass.shape[1]
    R = U.shape[2]
    n_groups = row_start.shape[0] - 1
    D = np.empty((n, n), dtype=np.complex128)
    r = np.empty((n, R), dtype=np.complex128)
    z = np.empty(n_groups, dtype=np.complex128)
    for p in range(first, last):
        wp = w[p]
        for g in range(n_groups):
            z[g] = k[p, g] + 1j * wp * c[p, g]
        for i in range(n):
            for m in range(R):
                r[i, m] = 0.0
            for j in range(n):
                D[i, j] = 0.0
            D[i, i] = -wp * wp * mass[p, i]
        for g in range(n_groups):
            zg = z[g]
            for q in range(row_start[g], row_start[g + 1]):
                D[rows_i[q], rows_j[q]] += zg * rows_v[q]
            if tire_row[g] >= 0:  # the tire's road input enters the right-hand sides
                for m in range(R):
                    r[tire_row[g], m] += zg * tire_coef[g] * U[p, tire_in[g], m]
        # Gaussian elimination with partial pivoting (the pivot by |re| + |im|, which orders
        # the candidates as the modulus does to within a factor sqrt(2), without a sqrt)
        for col in range(n):
            piv = col
            best = abs(D[col, col].real) + abs(D[col, col].imag)
            for i in range(col + 1, n):
                a = abs(D[i, col].real) + abs(D[i, col].imag)
                if a > best:
                    best, piv = a, i
            if piv != col:
                for j in range(n):
                    D[col, j], D[piv, j] = D[piv, j], D[col, j]
                for m in range(R):
                    r[col, m], r[piv, m] = r[piv, m], r[col, m]
            inv = 1.0 / D[col, col]
            D[col, col] = inv  # kept for the back substitution
            for i in range(col + 1, n):
                f = D[i, col] * inv
                if f != 0:
                    for j in range(col + 1, n):  # column col below the pivot is not used again
                        D[i, j] -= f * D[col, j]
                    for m in range(R):
                        r[i, m] -= f * r[col, m]
        for m in range(R):
            for i in range(n - 1, -1, -1):
                s = r[i, m]
                for j in range(i + 1, n):
                    s -= D[i, j] * X[p, j, m]
                X[p, i, m] = s * D[i, i]


def solve_grid(G, H, k, c, mass, w, U):
    """DOF amplitudes ``X`` (N, n, R) of N points for R road-input vectors each: the compiled
    solve of the module docstring.

    Parameters
    ----------
    G, H : arrays
        The model's connections (E, n) and (E, n_in), scalar geometry.
    k, c : arrays
        Each point's element coefficients (N, E), or (E,) when the same at every point
        [N/m], [N·s/m].
    mass : array
        Each point's masses (N, n) [kg or kg·m^2].
    w : array
        Each point's angular frequency (N,) [rad/s].
    U : array
        Each point's complex road amplitudes (N, n_in, R) [m]: R right-hand sides.
    """
    rows = np.hstack([G, H])
    unique, group_of = np.unique(rows, axis=0, return_inverse=True)
    group_of = np.ravel(group_of).astype(np.int64)
    n = G.shape[1]
    ri, rj, rv, start, tire_row, tire_in, tire_coef = [], [], [], [0], [], [], []
    for row in unique:
        g, h = row[:n], row[n:]
        nz = np.flatnonzero(g)
        for i in nz:
            for j in nz:
                ri.append(i)
                rj.append(j)
                rv.append(g[i] * g[j])
        start.append(len(ri))
        if np.any(h):  # a tire: G on its wheel, H on its road input (K_u = k G^T H)
            if nz.size != 1 or np.count_nonzero(h) != 1:
                raise ValueError("the compiled solve takes tires on one wheel and one input")
            tire_row.append(int(nz[0]))
            tire_in.append(int(np.flatnonzero(h)[0]))
            tire_coef.append(float(g[nz[0]] * h[tire_in[-1]]))
        else:
            tire_row.append(-1)
            tire_in.append(0)
            tire_coef.append(0.0)
    # the elements of a connection act together: their coefficients summed (k, c per group)
    onehot = np.zeros((G.shape[0], unique.shape[0]))
    onehot[np.arange(G.shape[0]), group_of] = 1.0
    N = w.shape[0]
    k, c = (np.broadcast_to(np.asarray(x, float) @ onehot, (N, unique.shape[0]))
            for x in (k, c))
    X = np.empty(mass.shape + (U.shape[2],), dtype=np.complex128)
    _solve_points(np.array(ri, np.int64), np.array(rj, np.int64), np.array(rv, float),
                  np.array(start, np.int64), np.array(tire_row, np.int64),
                  np.array(tire_in, np.int64), np.array(tire_coef, float), group_of,
                  np.ascontiguousarray(k, float),
                  np.ascontiguousarray(c, float), np.ascontiguousarray(mass, float),
                  np.ascontiguousarray(w, float), np.ascontiguousarray(U, np.complex128), X)
    return X
