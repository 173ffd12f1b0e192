"""The quarter car's closed form, Eq. (3.2)-(3.6): the model layer's fast path.

For a road ``z_g = Z sin(2 pi f t)`` the complex amplitudes of ``z_s`` and ``z_t`` follow by
Cramer's rule (Eq. 3.3-3.4); from them the mean powers dissipated in the damper (``P_cs``),
in the tire (``P_ct``) and taken by the motor (``P_out``), Eq. (3.5), and the energy efficiency
``eta = P_out / (P_cs + P_ct + P_out)``, Eq. (3.6). It agrees with the general solver
(:mod:`regensus.model.solve`) to 1e-10 on any parameter set (tested).

The closed form is written in real arithmetic (real and imaginary parts separately), so that every
output is a real-analytic function of every parameter: the complex-step derivatives of the
sensitivity module go straight through it. Large grids go through the same function compiled by
Numba (:mod:`regensus.model.closed_form_compiled`); :mod:`regensus.model.quarter` evaluates it
over grids and is where the model layer chooses it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["closed_form", "complex_amplitudes", "KERNEL_KEYS", "SQRT2"]


#: the ratio of a sine's amplitude to its RMS [1]
SQRT2 = np.sqrt(2.0)


#: outputs of :func:`closed_form`, in order (the other metrics derive from them)
KERNEL_KEYS = (
    "eta", "p_cs", "p_ct", "p_out", "p_in",
    "body_acc_peak", "tire_load_peak", "tire_force_peak", "stroke_peak",
)


def closed_form(m_s, m_t, k_s, k_t, c_s, c_eq, c_t, omega, Z):
    """The quarter car's closed form, Eq. (3.3)-(3.6): powers and metrics as a tuple in the
    order of :data:`KERNEL_KEYS`.

    The fast path of the model layer's quarter car (checked against the general solver,
    :mod:`regensus.model.solve`, to 1e-10), for analyses that vary the parameters
    themselves: raw values [SI], no validation, complex values allowed (the complex-step
    derivatives of :mod:`regensus.design.sensitivity`). ``omega`` is the angular frequency [rad/s],
    ``Z`` the road amplitude [m]; the tire damping ``c_t`` [N·s/m] and the motor's ``c_eq``
    [N·s/m] come from :meth:`regensus.Params.tire_damping` and :mod:`regensus.model.motor`.

    Plain arithmetic on scalars or broadcasting arrays, in real form (real and imaginary parts
    apart), so that it is real-analytic in every argument (complex step goes through it) and
    compiles unchanged with Numba for large grids. ``c = c_s + c_eq`` is the total suspension
    damping, ``M = m_s + m_t``, and with ``D0 = R0 + j I0`` the determinant of Eq. (3.4):
    ``x1 = z_s - z_t = Z w^2 m_s (k_t + j w c_t) / D0`` (stroke),
    ``x2 = z_t - z_g = Z (A + j B) / D0``, ``A = w^2 (k_s M - w^2 m_s m_t)``, ``B = w^3 c M``
    (tire deflection), and ``z_s = Z (k_t + j w c_t)(k_s + j w c) / D0``.

    Parameters
    ----------
    m_s, m_t : numeric
        Sprung and unsprung masses [kg].
    k_s, k_t : numeric
        Suspension and tire stiffness [N/m].
    c_s, c_eq, c_t : numeric
        Hydraulic damper, motor and tire damping [N·s/m].
    omega : numeric
        Angular frequency [rad/s].
    Z : numeric
        Road amplitude [m].

    Returns
    -------
    tuple of numeric
        ``eta`` [1], ``p_cs``, ``p_ct``, ``p_out``, ``p_in`` [W], ``body_acc_peak`` [m/s^2],
        ``tire_load_peak``, ``tire_force_peak`` [N], ``stroke_peak`` [m] (:data:`KERNEL_KEYS`),
        broadcast over the inputs.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6) (see docs/model.md, reading 5).
    .. [2] J. R. R. A. Martins, P. Sturdza and J. J. Alonso, "The complex-step derivative
       approximation", ACM Trans. Math. Softw. 29 (2003) 245-262.
    """
    w = omega
    w2 = w * w
    c = c_s + c_eq
    M = m_s + m_t
    ct_w = c_t * w
    R0 = k_s * k_t - w2 * (m_t * k_s + m_s * k_s + m_s * k_t + c * c_t) + w2 * w2 * (m_s * m_t)
    I0 = w * (k_s * c_t + k_t * c - w2 * (M * c + m_s * c_t))
    inv = 1.0 / (R0 * R0 + I0 * I0)
    Z2 = Z * Z
    tire_mag2 = k_t * k_t + ct_w * ct_w  # |k_t + j w c_t|^2
    x1_sq = (Z2 * w2 * w2 * m_s * m_s) * tire_mag2 * inv  # |x1|^2
    v1_sq_half = 0.5 * w2 * x1_sq  # mean of (dz_s - dz_t)^2
    p_cs = c_s * v1_sq_half
    p_out = c_eq * v1_sq_half
    A = w2 * (k_s * M - w2 * (m_s * m_t))
    B = (w2 * w * M) * c
    x2_sq = Z2 * (A * A + B * B) * inv  # |x2|^2
    p_ct = (0.5 * c_t * w2) * x2_sq
    eta = p_out / (p_cs + p_ct + p_out)
    # power the road delivers: 1/2 Re{F conj(j w Z)} with F = -(k_t + j w c_t) x2
    x2_r = (A * R0 + B * I0) * inv
    x2_i = (B * R0 - A * I0) * inv
    p_in = (-0.5 * w * Z2) * (k_t * x2_i + ct_w * x2_r)
    # z_s numerator (k_t + j w c_t)(k_s + j w c) = Ns_r + j Ns_i
    Ns_r = k_s * k_t - w2 * c * c_t
    Ns_i = w * (k_s * c_t + k_t * c)
    body = (w2 * Z) * np.sqrt((Ns_r * Ns_r + Ns_i * Ns_i) * inv)
    x2 = np.sqrt(x2_sq)
    return (eta, p_cs, p_ct, p_out, p_in, body, k_t * x2, np.sqrt(tire_mag2) * x2,
            np.sqrt(x1_sq))


def complex_amplitudes(m_s, m_t, k_s, k_t, c_s, c_eq, c_t, omega, Z):
    """Complex amplitudes ``(z_s, z_t)`` [m] of the body and the wheel relative to the road
    ``z_g = Z e^{j w t}``, Eq. (3.3) by Cramer's rule, in complex arithmetic.

    Parameters
    ----------
    m_s, m_t, k_s, k_t, c_s, c_eq, c_t : numeric
        The quarter car's masses [kg], stiffnesses [N/m] and dampings [N·s/m] (``c_eq`` the
        motor's, ``c_t`` the tire's at this frequency), broadcasting.
    omega : numeric
        Angular frequency [rad/s].
    Z : numeric
        Road amplitude [m].

    Returns
    -------
    tuple of numpy.ndarray
        ``(z_s, z_t)`` [m], complex.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.4).
    """
    w = np.asarray(omega, dtype=float)
    c = c_s + c_eq
    jw = 1j * w
    tire = k_t + jw * c_t
    D0 = ((k_s + jw * c - w ** 2 * m_s) * (k_s + k_t + jw * (c + c_t) - w ** 2 * m_t)
          - (k_s + jw * c) ** 2)
    return Z * tire * (k_s + jw * c) / D0, Z * tire * (k_s + jw * c - w ** 2 * m_s) / D0
