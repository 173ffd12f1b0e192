"""Independent checks of the closed form: Eq. (2.2) integrated in time by a generic ODE solver.

This is deliberately slow and general (SciPy ``solve_ivp``). The equations of motion and the
element powers are the model layer's (:meth:`regensus.model.VehicleModel.matrices`, one
statement for every analysis); the method shares nothing with the closed form
(:mod:`regensus.model.closed_form`): a time integration to the steady state against Cramer's
rule in the frequency domain, so agreement is a real check.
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
        Tire-law policy outside its fitted band, as for :func:`regensus.harmonic`.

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
    from ..model import as_model

    p = params
    c_t = float(p.tire_damping(frequency, policy=policy))
    w = 2 * np.pi * frequency
    Z = amplitude
    quarter = as_model(p)
    mats = quarter.matrices(c_t=c_t)
    M, K, C = mats["M"], mats["K"], mats["C"]
    Ku, Cu = mats["K_u"][:, 0], mats["C_u"][:, 0]
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    if settle_periods is None:
        decay = -np.max(np.linalg.eigvals(A).real)
        settle_periods = int(np.ceil(30.0 / decay * frequency)) + 1
    T = 1.0 / frequency
    Minv = np.linalg.inv(M)

    def rhs(t, y):
        zg = Z * np.sin(w * t)
        vg = Z * w * np.cos(w * t)
        q, qd = y[:2], y[2:]
        return np.concatenate([qd, Minv @ (Ku * zg + Cu * vg - K @ q - C @ qd)])

    t_end = (settle_periods + 1) * T
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0, 0.0, 0.0], method=method, rtol=rtol,
                    atol=atol, dense_output=True)
    t = np.linspace(settle_periods * T, t_end, 2049)[:-1]
    zs, zt, vs, vt = sol.sol(t)
    e = np.exp(-1j * w * t)
    # z = Re{X e^{jwt}} with the road Re{-jZ e^{jwt}}; express relative to Z e^{jwt}
    Xs = 2 * np.mean(zs * e) / (-1j)
    Xt = 2 * np.mean(zt * e) / (-1j)
    vg = Z * w * np.cos(w * t)
    # each element's mean power c (G q' - H u')^2 over the period
    G, H = quarter.stacked()
    _, c = quarter.coefficients(c_t=c_t)
    rate = G @ np.vstack([vs, vt]) - H @ vg[None, :]
    power = {e.kind: float(np.mean(c[i] * rate[i] ** 2))
             for i, e in enumerate(quarter.elements) if e.kind != "spring"}
    p_cs, p_out, p_ct = power["damper"], power["motor"], power["tire"]
    return SteadyState(z_s=complex(Xs), z_t=complex(Xt), p_cs=p_cs, p_ct=p_ct, p_out=p_out,
                       eta=p_out / (p_cs + p_ct + p_out), n_steps=int(sol.t.size))
