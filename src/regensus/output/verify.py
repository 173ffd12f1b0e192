"""Independent checks of the closed form: Eq. (2.2) integrated in time by a generic ODE solver.

This is deliberately slow and general (SciPy ``solve_ivp``); it shares no formula with
:mod:`regensus.response.harmonic` beyond the equations of motion, so agreement is a real check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..model.params import Params

__all__ = [
    "steady_state_ivp",
    "SteadyState",
]



@dataclass(frozen=True)
class SteadyState:
    """Steady-state amplitudes and mean powers measured from a time integration."""

    z_s: complex  #: complex amplitude of z_s relative to Z e^{j w t} [m]
    z_t: complex  #: complex amplitude of z_t [m]
    p_cs: float  #: mean damper power [W]
    p_ct: float  #: mean tire damping power [W]
    p_out: float  #: mean motor power [W]
    eta: float  #: energy efficiency [1]
    n_steps: int  #: solver steps taken


def steady_state_ivp(params: Params, frequency: float, amplitude: float = 0.015,
                     settle_periods: int | None = None, rtol: float = 1e-10,
                     atol: float = 1e-13, method: str = "DOP853",
                     policy: str = "warn") -> SteadyState:
    """Integrate Eq. (2.2) from rest under ``z_g = Z sin(w t)`` until transients have died out.

    Parameters
    ----------
    params : Params
        Scalar parameter set.
    frequency : float
        Excitation frequency [Hz].
    amplitude : float
        Road amplitude [m].
    settle_periods : int, optional
        Periods integrated before measuring; default: enough for the slowest mode to decay by
        ``e^-30``.
    rtol, atol : float
        Solver tolerances [1], [m or m/s].
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside its fitted band, as for :func:`regensus.harmonic_response`.

    Returns
    -------
    SteadyState
        Amplitudes [m] and mean powers [W] of the settled response.

    Notes
    -----
    The amplitudes are the Fourier projections over the last whole period; the powers are
    time means of ``c v^2`` over it, computed on a dense output with 2048 points per period.

    References
    ----------
    .. [1] J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
       J. Comput. Appl. Math. 6 (1980) 19-26 (DOP853 in SciPy ``solve_ivp``).
    """
    p = params
    c_t = float(p.tire_damping(frequency, policy=policy))
    c = p.c_s + p.c_eq
    w = 2 * np.pi * frequency
    Z = amplitude
    Mm = np.diag([p.m_s, p.m_t])
    C = np.array([[c, -c], [-c, c + c_t]])
    K = np.array([[p.k_s, -p.k_s], [-p.k_s, p.k_s + p.k_t]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(Mm, K), -np.linalg.solve(Mm, C)]])
    if settle_periods is None:
        decay = -np.max(np.linalg.eigvals(A).real)
        settle_periods = int(np.ceil(30.0 / decay * frequency)) + 1
    T = 1.0 / frequency

    def rhs(t, y):
        zg = Z * np.sin(w * t)
        vg = Z * w * np.cos(w * t)
        zs, zt, vs, vt = y
        f_susp = p.k_s * (zs - zt) + c * (vs - vt)
        f_tire = p.k_t * (zt - zg) + c_t * (vt - vg)
        return [vs, vt, -f_susp / p.m_s, (f_susp - f_tire) / p.m_t]

    t_end = (settle_periods + 1) * T
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0, 0.0, 0.0], method=method, rtol=rtol,
                    atol=atol, dense_output=True)
    t = np.linspace(settle_periods * T, t_end, 2049)[:-1]
    zs, zt, vs, vt = sol.sol(t)
    e = np.exp(-1j * w * t)
    # z = Re{X e^{jwt}} with the road Re{-jZ e^{jwt}}; express relative to Z e^{jwt}
    Xs = 2 * np.mean(zs * e) / (-1j)
    Xt = 2 * np.mean(zt * e) / (-1j)
    v1 = vs - vt
    vg = Z * w * np.cos(w * t)
    p_cs = float(np.mean(p.c_s * v1 ** 2))
    p_out = float(np.mean(p.c_eq * v1 ** 2))
    p_ct = float(np.mean(c_t * (vt - vg) ** 2))
    return SteadyState(z_s=complex(Xs), z_t=complex(Xt), p_cs=p_cs, p_ct=p_ct, p_out=p_out,
                       eta=p_out / (p_cs + p_ct + p_out), n_steps=int(sol.t.size))
