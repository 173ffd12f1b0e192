"""Numba-compiled form of the harmonic closed form, for large grids.

The formulas are not repeated here: :func:`regensus.model.closed_form.closed_form` is compiled
as it is. Imported only when a grid is large enough to need it (see
``closed_form.COMPILED_MIN_SIZE``).
"""

from __future__ import annotations

import numba

from .closed_form import KERNEL_KEYS, closed_form

# error_model="numpy": a division by zero gives inf/NaN as in NumPy (an undefined eta), not an
# exception, so that both paths behave the same
_point = numba.njit(inline="always", cache=True, error_model="numpy")(closed_form)
assert len(KERNEL_KEYS) == 9, "kernel_block writes nine outputs"


@numba.njit(cache=True, error_model="numpy")
def kernel_block(m_s, m_t, k_s, k_t, c_s, c_eq, c_t, omega, Z,
                 o0, o1, o2, o3, o4, o5, o6, o7, o8):  # pragma: no cover - compiled
    """Evaluate the closed form on contiguous 1-D inputs into the nine 1-D outputs."""
    for i in range(o0.shape[0]):
        r = _point(m_s[i], m_t[i], k_s[i], k_t[i], c_s[i], c_eq[i], c_t[i], omega[i], Z[i])
        o0[i] = r[0]
        o1[i] = r[1]
        o2[i] = r[2]
        o3[i] = r[3]
        o4[i] = r[4]
        o5[i] = r[5]
        o6[i] = r[6]
        o7[i] = r[7]
        o8[i] = r[8]
