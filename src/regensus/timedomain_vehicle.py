"""Time histories of any vehicle model on a road made of sines: exact, by superposition.

A road ``z(t) = sum_i Z_i sin(2 pi f_i t + phi_i)`` seen by the front wheels reaches wheel
``j`` after its delay ``tau_j`` (its distance behind the front axle over the speed). The model is
linear, so every coordinate, every element's relative coordinate ``delta = G q - H u`` and every
power is the sum of the lines' steady responses, each line with its own tire damping
``c_t(f_i)`` (:func:`regensus.model.general.transfer`): exact at every sample, with no
discretisation. An ISO 8608 road realisation (:func:`regensus.random_road.realise`) is such a
road, so the time domain and the spectral solution can be compared on any model.

The instantaneous power of an element is ``c_i(f) d(delta)/dt`` times its force; for the
frequency-dependent tire damping the force is summed line by line (each with its ``c_t``), so
the time mean over the realisation's period is exactly the sum of the lines' mean powers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import RegensusInputError
from .limits import MAX_HARVEST_SAMPLES, SPEED, check_budget, check_range
from .model.general import transfer
from .model.vehicles import VehicleModel


@dataclass
class VehicleHistory:
    """Time histories of a vehicle model [SI]; arrays share the time axis ``t``."""

    model: VehicleModel
    t: np.ndarray  #: [s]
    q: np.ndarray  #: coordinates (n_t, n_dof) [m or rad]
    acceleration: np.ndarray  #: (n_t, n_dof) [m/s^2 or rad/s^2]
    road: np.ndarray  #: road height under each wheel (n_t, n_in) [m]
    power: dict  #: element -> instantaneous power (n_t,) [W]
    road_power: np.ndarray  #: power the road delivers, all wheels (n_t,) [W]

    def mean_power(self) -> dict:
        """Time mean of each element's power over the whole history [W] (trapezoidal rule)."""
        span = self.t[-1] - self.t[0]
        return {k: float(np.trapezoid(v, self.t) / span) for k, v in self.power.items()}

    def mean_road_power(self) -> float:
        """Time mean of the road's power [W]."""
        return float(np.trapezoid(self.road_power, self.t) / (self.t[-1] - self.t[0]))


def multisine_history(model: VehicleModel, frequency, amplitude, phase, t, speed=None,
                      policy: str = "warn", chunk: int = 100_000) -> VehicleHistory:
    """Exact steady response of a vehicle model to a road made of sines, wheel by wheel.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    frequency, amplitude, phase : array_like
        The road's lines at the front wheels: ``z = sum Z_i sin(2 pi f_i t + phi_i)``,
        [Hz], [m], [rad].
    t : array_like
        Sample times [s].
    speed : float, optional
        Vehicle speed [m/s]: the delay of each wheel (needed for half and full cars).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    chunk : int
        Samples x lines evaluated at once (memory).

    Returns
    -------
    VehicleHistory
    """
    f = np.atleast_1d(np.asarray(frequency, dtype=float))
    Z = np.broadcast_to(np.asarray(amplitude, dtype=float), f.shape)
    ph = np.broadcast_to(np.asarray(phase, dtype=float), f.shape)
    t = np.asarray(t, dtype=float)
    if f.ndim != 1 or t.ndim != 1 or t.size < 2:
        raise RegensusInputError("multisine_history: lines and times must be 1-D, >= 2 times")
    n_in = len(model.inputs)
    check_budget(float(t.size) * f.size, MAX_HARVEST_SAMPLES * 10,
                 "samples x lines of a multisine history")
    if n_in > 1:
        if speed is None:
            raise RegensusInputError(f"the {model.name} car's wheels meet the road at "
                                     "different times: give a speed [m/s]")
        tau = model.input_delays(float(check_range(speed, "speed", "m/s", SPEED)))
    else:
        tau = np.zeros(1)
    w = 2 * np.pi * f
    # each line's complex road amplitude at each wheel, relative to e^{j w t}
    U = (Z * np.exp(1j * ph) / 1j)[:, None] * np.exp(-1j * w[:, None] * tau[None, :])
    T = transfer(model, f, policy)  # (n_f, n_dof, n_in)
    Xq = np.einsum("fdi,fi->fd", T, U)  # (n_f, n_dof)
    G, H = model.stacked()
    k, c = model.coefficients(f, policy)
    k, c = (np.broadcast_to(x, f.shape + (len(model.elements),)) for x in (k, c))
    D = Xq @ G.T - U @ H.T  # each element's delta per line (n_f, E)
    V = 1j * w[:, None] * D  # its rate
    F = k * D + c * V  # its force, line by line with the line's c_t
    n_t = t.size
    q = np.zeros((n_t, len(model.dofs)))
    acc = np.zeros_like(q)
    road = np.zeros((n_t, n_in))
    vel = np.zeros((n_t, len(model.elements)))
    force = np.zeros_like(vel)
    road_vel = np.zeros((n_t, n_in))
    step = max(1, chunk // max(1, f.size))
    for a in range(0, n_t, step):
        e = np.exp(1j * np.outer(t[a:a + step], w))  # (n, n_f)
        q[a:a + step] = (e @ Xq).real
        acc[a:a + step] = (e @ (-(w ** 2)[:, None] * Xq)).real
        road[a:a + step] = (e @ U).real
        road_vel[a:a + step] = (e @ (1j * w[:, None] * U)).real
        vel[a:a + step] = (e @ V).real
        force[a:a + step] = (e @ F).real
    power = {}
    for i, el in enumerate(model.elements):
        if el.kind == "spring":  # stores energy: its force times its rate has zero mean
            continue
        if el.kind == "tire":  # the damping part only: c_t's force, line by line
            damping = (F[:, i] - k[:, i] * D[:, i])
            fd = np.zeros(n_t)
            for a in range(0, n_t, step):
                fd[a:a + step] = (np.exp(1j * np.outer(t[a:a + step], w)) @ damping).real
            power[el.name] = fd * vel[:, i]
        else:
            power[el.name] = force[:, i] * vel[:, i]
    # the road's power: each tire's force on the road times the road's velocity there
    p_road = np.zeros(n_t)
    for i, el in enumerate(model.elements):
        if el.kind == "tire":
            j = int(np.argmax(H[i]))
            p_road += -force[:, i] * road_vel[:, j]
    return VehicleHistory(model=model, t=t, q=q, acceleration=acc, road=road, power=power,
                          road_power=p_road)


@dataclass
class VehicleSimulation:
    """A vehicle model on a sampled road: histories and exact-to-second-order energy books."""

    model: VehicleModel
    t: np.ndarray  #: [s]
    q: np.ndarray  #: coordinates (n_t, n_dof)
    q_dot: np.ndarray  #: their rates (n_t, n_dof)
    road: np.ndarray  #: road height under each wheel (n_t, n_in) [m]
    c_t: float  #: the tires' damping, held [N·s/m]
    energy: dict  #: element -> energy dissipated [J]; e_in, stored_change, residual

    def acceleration(self, dof: str):
        """Acceleration of a coordinate [m/s^2 or rad/s^2] (finite differences of its rate)."""
        return np.gradient(self.q_dot[:, self.model.dofs.index(dof)], self.t)


def simulate_sampled(model: VehicleModel, t, z_front, speed=None, c_t_frequency: float = 10.0,
                     policy: str = "warn") -> VehicleSimulation:
    """Any vehicle model on a sampled road: each wheel sees ``z_front`` at its own delay.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    t : array_like
        Uniform sample times [s], starting at 0.
    z_front : array_like
        Road height under the front wheels at ``t`` [m]; before ``t = 0`` the road is flat at
        ``z_front[0]``.
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    c_t_frequency : float
        Frequency at which the tires' damping law is held [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    VehicleSimulation

    Notes
    -----
    The state space of :mod:`regensus.model.statespace` (state ``[q, q' - M^-1 C_u u]``) is
    discretised exactly for road heights linear within each step (first-order hold, the
    augmented matrix exponential), and run as one recursion per mode
    (:func:`regensus.timedomain.linear_recursion`). The energy books take each step's road
    velocity as constant, as the hold does: road = dampers + tires + motors + change of kinetic
    and elastic energy, second order in the step.
    """
    from scipy.linalg import expm

    from .model.statespace import statespace_matrices
    from .road import check_signal
    from .timedomain import linear_recursion

    road0 = check_signal(t, z_front, "road")
    t = road0.t
    z = road0.z_g
    n_in = len(model.inputs)
    if n_in > 1:
        if speed is None:
            raise RegensusInputError(f"the {model.name} car's wheels meet the road at "
                                     "different times: give a speed [m/s]")
        tau = model.input_delays(float(check_range(speed, "speed", "m/s", SPEED)))
    else:
        tau = np.zeros(1)
    u = np.stack([np.interp(t - d, t, z, left=z[0]) for d in tau], axis=1)  # (n_t, n_in)
    ss = statespace_matrices(model, c_t_frequency, policy)
    A, B = ss.A, ss.B
    nx = A.shape[0]
    dt = float(t[1] - t[0])
    Aa = np.zeros((nx + 2 * n_in, nx + 2 * n_in))
    Aa[:nx, :nx] = A
    Aa[:nx, nx:nx + n_in] = B
    Aa[nx:nx + n_in, nx + n_in:] = np.eye(n_in)
    E = expm(Aa * dt)
    Phi, Gam = E[:nx, :nx], E[:nx, nx:]
    s = np.diff(u, axis=0) / dt  # the road's velocity in each step (n_t - 1, n_in)
    x = linear_recursion(Phi, np.zeros(nx), np.hstack([u[:-1], s]) @ Gam.T)
    mats = model.matrices(c_t_frequency, policy, c_t=None)
    n = len(model.dofs)
    MCu = np.linalg.solve(mats["M"], mats["C_u"])
    q = x[:, :n]
    q_dot = x[:, n:] + u @ MCu.T
    G, H = model.stacked()
    k, c = model.coefficients(c_t_frequency, policy)
    k, c = np.broadcast_to(k, (len(model.elements),)), np.broadcast_to(c, (len(model.elements),))
    delta = q @ G.T - u @ H.T  # (n_t, E)
    rate_q = q_dot @ G.T  # the DOF part of each element's rate

    # each step's two ends, both with that step's road velocity (as the hold has it)
    energy, p_in = {}, 0.0
    for i, e in enumerate(model.elements):
        if e.kind == "spring":
            continue
        road_rate = s @ H[i]
        start, end = rate_q[:-1, i] - road_rate, rate_q[1:, i] - road_rate
        energy[e.name] = float(np.sum(0.5 * c[i] * (start ** 2 + end ** 2)) * dt)
        if e.kind == "tire":
            j = int(np.argmax(H[i]))
            f_start = k[i] * delta[:-1, i] + c[i] * start
            f_end = k[i] * delta[1:, i] + c[i] * end
            p_in += float(np.sum(-0.5 * (f_start + f_end) * s[:, j]) * dt)
    kinetic = 0.5 * np.einsum("ti,ij,tj->t", q_dot, mats["M"], q_dot)
    elastic = 0.5 * np.sum(k * delta ** 2, axis=1)
    stored = kinetic + elastic
    energy["e_in"] = p_in
    energy["stored_change"] = float(stored[-1] - stored[0])
    energy["residual"] = p_in - sum(v for key, v in energy.items()
                                    if key not in ("e_in", "stored_change")) - \
        energy["stored_change"]
    return VehicleSimulation(model=model, t=t, q=q, q_dot=q_dot, road=u,
                             c_t=float(c[[e.kind for e in model.elements].index("tire")]),
                             energy=energy)
