"""Any model under road heights sampled at each wheel, exactly for a first-order hold.

Between samples each wheel's road is linear in time (a first-order hold), so the state space of
:mod:`regensus.model.statespace` (state ``[q, q' - M^-1 C_u u]``, and each motor's coil current
with an inductance) is integrated exactly by the augmented matrix exponential, and run as one
recursion per mode. The energy books are exact for the held road too: every power is a quadratic
form of the augmented state ``y = [x, u, u']``, integrated over every step in closed form (Van
Loan's block exponential), so road = dampers + tires + motors + change of kinetic and elastic
energy to rounding, and the motors' electrical book likewise.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from ...io.errors import RegensusInputError
from ...model.motor import electric_share, load_share
from ...model.statespace import statespace_matrices
from ...model.vehicles import VehicleModel

__all__ = ["HoldRun", "hold", "linear_recursion", "finish_books", "block_weight",
           "kind_totals"]


def linear_recursion(Phi, x0, w):
    """``x[k+1] = Phi x[k] + w[k]`` for all k, returned as ``x[0..n]`` (shape (n+1, d)).

    Parameters
    ----------
    Phi : numpy.ndarray
        Transition matrix, shape (d, d).
    x0 : numpy.ndarray
        Initial state, shape (d,).
    w : numpy.ndarray
        Inputs per step, shape (n, d).

    Returns
    -------
    numpy.ndarray
        The states, shape (n + 1, d).

    References
    ----------
    .. [1] G. F. Franklin, J. D. Powell and M. L. Workman, Digital Control of Dynamic Systems,
       3rd ed., Addison-Wesley (1998), ch. 6; run mode by mode (``scipy.signal.lfilter``).
    """
    # imported here: scipy.signal takes seconds to import (its docstrings are parsed), and
    # the exact paths that import this module for its books do not need it
    from scipy.signal import lfilter

    lam, V = np.linalg.eig(Phi)
    if np.linalg.cond(V) > 1e8:  # (nearly) defective: plain loop, still exact
        x = np.empty((w.shape[0] + 1, Phi.shape[0]))
        x[0] = x0
        for k in range(w.shape[0]):
            x[k + 1] = Phi @ x[k] + w[k]
        return x
    Vinv = np.linalg.inv(V)
    # Phi is real: its complex modes come in conjugate pairs (eigenvectors and modal inputs
    # conjugate too), so each pair is run once, for lambda with Im > 0, and counted twice in
    # x = Re(sum V q); the real modes once
    keep = lam.imag >= 0
    lam, V, Vinv = lam[keep], V[:, keep] * np.where(lam.imag > 0, 2.0, 1.0)[keep], Vinv[keep]
    q0 = Vinv @ x0
    g = w @ Vinv.T  # modal inputs, (n, modes)
    q = np.empty((w.shape[0] + 1, lam.size), dtype=complex)
    q[0] = q0
    for i, lam_i in enumerate(lam):
        # q[k+1] = l q[k] + g[k]: y[n] = q[n+1], y[n] - l y[n-1] = g[n], y[-1] = q0
        q[1:, i] = lfilter([1.0], [1.0, -lam_i], g[:, i], zi=[lam_i * q0[i]])[0]
    return (q @ V.T).real


@dataclass
class HoldRun:
    """A first-order-hold run: the histories and the exact books of the held road."""

    model: VehicleModel
    t: np.ndarray  #: [s]
    q: np.ndarray  #: coordinates (n_t, n_dof)
    q_dot: np.ndarray  #: their rates (n_t, n_dof)
    u: np.ndarray  #: road height under each wheel (n_t, n_in) [m]
    u_dot: np.ndarray  #: the road's velocity, the hold's slope of the step ending there [m/s]
    current: np.ndarray | None  #: each motor's coil current (n_t, n_motor) [A], or None
    c_t: float  #: the tires' damping, held [N·s/m]
    energy: dict  #: element -> energy [J] and the books (see :func:`hold`)
    slope: np.ndarray = field(default=None, repr=False)  #: each step's road velocity


def block_weight(Aa, dt, Q):
    """``W = int_0^dt e^{A^T t} Q e^{A t} dt``: a quadratic form ``y^T Q y`` of the augmented
    state integrated over one step from ``y``, as ``y^T W y``.

    From Van Loan's block exponential over a step ``h = dt / 2^s`` short enough that every mode
    has ``|lambda| h <= 1`` (over a whole step a stiff mode, a coil's ``R / L`` say, would make
    the block's ``e^{-A^T dt}`` grow as ``e^{|lambda| dt}`` and cancel the integral away), then
    doubled ``s`` times: ``W_2h = W_h + Phi_h^T W_h Phi_h``, ``Phi_2h = Phi_h^2``.

    Parameters
    ----------
    Aa : numpy.ndarray
        The augmented system matrix (m, m).
    dt : float
        The step [s].
    Q : numpy.ndarray
        The form (m, m) (symmetrised here).

    Returns
    -------
    numpy.ndarray
        ``W`` (m, m).

    References
    ----------
    .. [1] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    """
    m = Aa.shape[0]
    Q = 0.5 * (Q + Q.T)
    fastest = float(np.max(np.abs(np.linalg.eigvals(Aa)))) * dt
    doublings = max(0, int(np.ceil(np.log2(max(fastest, 1.0)))))
    h = dt / 2 ** doublings
    block = np.zeros((2 * m, 2 * m))
    block[:m, :m] = -Aa.T
    block[:m, m:] = Q
    block[m:, m:] = Aa
    F = expm(block * h)
    Phi = F[m:, m:]
    W = Phi.T @ F[:m, m:]
    for _ in range(doublings):
        W = W + Phi.T @ W @ Phi
        Phi = Phi @ Phi
    return W


def _block_integral(Aa, dt, Q, S):
    """``sum_k int_0^dt y_k^T e^{A^T t} Q e^{A t} y_k dt`` as ``sum(W * S)`` with ``S = sum_k
    y_k y_k^T`` and ``W`` from :func:`block_weight`."""
    return float(np.sum(block_weight(Aa, dt, Q) * S))


def hold(model: VehicleModel, t, u, *, ct_frequency: float = 10.0, c_t=None,
         inductance: float = 0.0, initial=None, policy: str = "warn") -> HoldRun:
    """Any model under given road heights at each wheel, exact for a first-order hold.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    t : array_like
        Uniform, increasing sample times [s].
    u : array_like
        Road height under each wheel, (n_t, n_inputs) [m], in the order of ``model.inputs``.
    ct_frequency : float
        Frequency at which the tires' damping law is held [Hz].
    c_t : float, optional
        The tires' damping [N·s/m] instead of the law at ``ct_frequency``.
    inductance : float
        Every motor's coil inductance [H]; with one its current is a state.
    initial : (q, q_dot[, current]), optional
        The state at ``t[0]`` (default: at rest), e.g. the end of a previous segment.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    HoldRun
        ``energy`` holds every dissipative element's energy [J] and the books: ``e_in`` (the
        road's), ``e_cs``, ``e_ct``, ``e_out`` (the kinds' sums), ``stored_change``,
        ``e_electric``, ``e_joule``, ``magnetic_change`` and the two residuals.

    References
    ----------
    .. [1] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    .. [2] G. F. Franklin, J. D. Powell and M. L. Workman, Digital Control of Dynamic Systems,
       3rd ed., Addison-Wesley (1998), sec. 6.3.
    """
    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float)
    n_in = len(model.inputs)
    if u.ndim != 2 or u.shape != (t.size, n_in) or t.size < 2:
        raise RegensusInputError(f"road inputs: need shape ({t.size}, {n_in}) for the "
                                 f"{model.name} model's {', '.join(model.inputs)}, got {u.shape}")
    ss = statespace_matrices(model, ct_frequency, policy, c_t=c_t, inductance=inductance)
    L = ss.inductance
    A, B = ss.A, ss.B
    nx = A.shape[0]
    n = len(model.dofs)
    motors = model.motors()
    nm = len(motors) if L > 0 else 0
    dt = float(t[1] - t[0])
    Aa = np.zeros((nx + 2 * n_in, nx + 2 * n_in))
    Aa[:nx, :nx] = A
    Aa[:nx, nx:nx + n_in] = B
    Aa[nx:nx + n_in, nx + n_in:] = np.eye(n_in)
    E = expm(Aa * dt)
    Phi, Gam = E[:nx, :nx], E[:nx, nx:]
    s = np.diff(u, axis=0) / dt  # the road's velocity in each step (n_t - 1, n_in)
    mats = model.matrices(ct_frequency, policy, c_t=c_t, without=("motor",) if L > 0 else ())
    MCu = np.linalg.solve(mats["M"], mats["C_u"])
    x0 = np.zeros(nx)
    if initial is not None:  # the state [q, q' - M^-1 C_u u, i] of the given q, q', i
        q0, v0 = (np.asarray(a, float) for a in initial[:2])
        x0[:2 * n] = np.concatenate([q0, v0 - MCu @ u[0]])
        if nm and len(initial) > 2 and initial[2] is not None:
            x0[2 * n:] = np.asarray(initial[2], float)
    x = linear_recursion(Phi, x0, np.hstack([u[:-1], s]) @ Gam.T)
    q = x[:, :n]
    q_dot = x[:, n:2 * n] + u @ MCu.T
    current = x[:, 2 * n:] if nm else None
    G, H = model.stacked()
    k, c = model.coefficients(ct_frequency, policy, c_t=c_t,
                              without=("motor",) if L > 0 else ())
    k = np.broadcast_to(k, (len(model.elements),))
    c = np.broadcast_to(c, (len(model.elements),))
    energy, coils = _books(model, Aa, dt, x, u, s, G, H, k, c, MCu, nx, n, n_in, nm, motors)
    ends = [0, -1]  # the stored energy is wanted at the first and the last sample only
    delta = q[ends] @ G.T - u[ends] @ H.T  # (2, E)
    kinetic = 0.5 * np.sum((q_dot[ends] @ mats["M"]) * q_dot[ends], axis=1)
    stored = kinetic + 0.5 * np.sum(k * delta ** 2, axis=1)
    energy["stored_change"] = float(stored[-1] - stored[0])
    magnetic = 0.0
    if nm:
        magnetic = 0.5 * L * float(np.sum(current[-1] ** 2) - np.sum(current[0] ** 2))
    else:  # the motors as their c_eq: (k_e / k_f) of their work is electrical, all Joule heat
        v = model.values
        for e in motors:
            el = energy[e.name] * float(electric_share(v[e.keys["k_e"]], v[e.keys["k_f"]]))
            coils[e.name] = (el, el)
    energy["magnetic_change"] = magnetic
    finish_books(energy, model, coils)
    u_dot = np.vstack([s[:1], s])  # at a sample, the slope of the step that ends there
    tires = [i for i, e in enumerate(model.elements) if e.kind == "tire"]
    return HoldRun(model=model, t=t, q=q, q_dot=q_dot, u=u, u_dot=u_dot, current=current,
                   c_t=float(c[tires[0]]) if tires else float("nan"), energy=energy, slope=s)


def _books(model, Aa, dt, x, u, s, G, H, k, c, MCu, nx, n, n_in, nm, motors):
    """Every element's energy over the run, and the road's, each an exact step integral; and
    with coil currents, each motor's ``(electrical, Joule)`` energy."""
    m = nx + 2 * n_in
    Y = np.hstack([x[:-1], u[:-1], s])  # (steps, m)
    S = Y.T @ Y  # sum_k y_k y_k^T: one product over the steps, shared by every book
    MCu_full = np.zeros((n, m))
    MCu_full[:, nx:nx + n_in] = MCu

    def rate(i):  # an element's rate G q' - H u' over y (q' = p + M^-1 C_u u)
        v = np.zeros(m)
        v[n:2 * n] = G[i]
        v += G[i] @ MCu_full
        v[nx + n_in:] -= H[i]
        return v

    def coordinate(i):
        v = np.zeros(m)
        v[:n] = G[i]
        v[nx:nx + n_in] = -H[i]
        return v

    energy, coils, e_in = {}, {}, 0.0
    im = 0
    v = model.values
    for i, e in enumerate(model.elements):
        if e.kind == "spring":
            continue
        r = rate(i)
        if e.kind == "motor" and nm:  # k_f i along the stroke; the coil: k_e i v, R i^2
            cur = np.zeros(m)
            cur[2 * n + im] = 1.0
            im += 1
            energy[e.name] = _block_integral(Aa, dt, v[e.keys["k_f"]] * np.outer(cur, r), S)
            coils[e.name] = (
                _block_integral(Aa, dt, v[e.keys["k_e"]] * np.outer(cur, r), S),
                _block_integral(Aa, dt, (v[e.keys["R_m"]] + v[e.keys["R_L"]])
                                * np.outer(cur, cur), S))
            continue
        energy[e.name] = _block_integral(Aa, dt, c[i] * np.outer(r, r), S)
        if e.kind == "tire":
            j = int(np.argmax(H[i]))
            road_rate = np.zeros(m)
            road_rate[nx + n_in + j] = 1.0
            force = k[i] * coordinate(i) + c[i] * r  # the tire's force on the wheel
            e_in += _block_integral(Aa, dt, -np.outer(force, road_rate), S)
    energy["e_in"] = e_in
    return energy, coils


def kind_totals(energy: dict, model: VehicleModel) -> None:
    """Add the kinds' totals to a run's books, in place: ``e_cs`` (the hydraulic dampers),
    ``e_ct`` (the tires) and ``e_out`` (the motors), from every element's energy.

    Parameters
    ----------
    energy : dict
        Element -> energy [J], completed in place.
    model : VehicleModel
        The vehicle (its elements' kinds).

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.5)-(3.6) (the books; docs/model.md).
    """
    kinds = {e.name: e.kind for e in model.elements}
    for key, kind in (("e_cs", "damper"), ("e_ct", "tire"), ("e_out", "motor")):
        energy[key] = sum(v for name, v in energy.items() if kinds.get(name) == kind)


def finish_books(energy: dict, model: VehicleModel, coils: dict) -> None:
    """Complete a run's books from every element's energy, ``e_in``, ``stored_change`` and
    ``magnetic_change`` and each motor's ``(electrical, Joule)`` energy (``coils``): the kinds'
    totals ``e_cs``, ``e_ct``, ``e_out``, the electrical ``e_electric``, ``e_joule`` and
    ``e_load`` (each motor's Joule heat times its load share ``R_L / (R_m + R_L)``), and the
    residuals ``balance_residual`` (road - dampers - tires - motors - stored) and
    ``electrical_residual`` ((k_e / k_f) motors - Joule - magnetic).

    Parameters
    ----------
    energy : dict
        The run's books [J], completed in place.
    model : VehicleModel
        The vehicle.
    coils : dict
        Motor -> (electrical, Joule) energy [J].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.5)-(3.6) (the motor's books; docs/model.md).
    """
    kind_totals(energy, model)
    v = model.values
    motors = model.motors()
    energy["e_electric"] = sum(coils[e.name][0] for e in motors)
    energy["e_joule"] = sum(coils[e.name][1] for e in motors)
    energy["e_load"] = sum(coils[e.name][1] * float(load_share(v[e.keys["R_m"]],
                                                               v[e.keys["R_L"]]))
                           for e in motors)
    energy["balance_residual"] = (energy["e_in"] - energy["e_cs"] - energy["e_ct"]
                                  - energy["e_out"] - energy["stored_change"])
    converted = sum(energy[e.name] * float(electric_share(v[e.keys["k_e"]], v[e.keys["k_f"]]))
                    for e in motors)
    energy["electrical_residual"] = converted - energy["e_joule"] - energy["magnetic_change"]
