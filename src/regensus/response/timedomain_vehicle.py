"""Time histories of any vehicle model on a road made of sines: exact, by superposition.

A road ``z(t) = sum_i Z_i sin(2 pi f_i t + phi_i)`` seen by the front wheels reaches wheel
``j`` after its delay ``tau_j`` (its distance behind the front axle over the speed). The model is
linear, so every coordinate, every element's relative coordinate ``delta = G q - H u`` and every
power is the sum of the lines' steady responses, each line with its own tire damping
``c_t(f_i)`` (:func:`regensus.model.general.transfer`): exact at every sample, with no
discretisation. An ISO 8608 road realisation (:func:`regensus.roads.iso8608.realise`) is such
a road, so the time domain and the spectral solution can be compared on any model.

The instantaneous power of an element is ``c_i(f) d(delta)/dt`` times its force; for the
frequency-dependent tire damping the force is summed line by line (each with its ``c_t``), so
the time mean over the realisation's period is exactly the sum of the lines' mean powers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.limits import MAX_HARVEST_SAMPLES, check_budget
from ..model.general import transfer, wheel_delays
from ..model.vehicles import VehicleModel

__all__ = [
    "multisine_history",
    "VehicleHistory",
    "simulate_sampled",
    "simulate_inputs",
    "simulate_segments_vehicle",
    "VehicleSimulation",
    "harvest_sampled",
    "run_summary",
    "VehicleHarvest",
]



@dataclass(repr=False)
class VehicleHistory(Labelled):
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

    ROWS = ("time",)

    def to_xarray(self):
        """The histories as an ``xarray.Dataset`` on ``(time, dof)``, ``(time, wheel)`` and
        ``(time, element)``, with each element's mean power.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, stack, var

        m = self.model
        names, power = stack(self.power, self.t.shape)
        coords = {"time": var(("time",), self.t, "s", "time"),
                  "dof": var(("dof",), list(m.dofs)),
                  "dof_unit": var(("dof",), list(m.dof_units)),
                  "wheel": var(("wheel",), list(m.inputs)),
                  "element": var(("element",), names)}
        mean = self.mean_power()
        return dataset({
            "q": var(("time", "dof"), self.q, "m or rad (dof_unit)", "coordinates"),
            "acceleration": var(("time", "dof"), self.acceleration,
                                "m/s^2 or rad/s^2 (dof_unit)", "accelerations"),
            "road": var(("time", "wheel"), self.road, "m", "road height under the wheel"),
            "power": var(("time", "element"), power, "W", "instantaneous power of the element"),
            "road_power": var(("time",), self.road_power, "W", "power from the road"),
            "mean_power": var(("element",), [mean[k] for k in names], "W",
                              "time mean of the element's power"),
        }, coords, {"title": f"regensus multisine history of the {m.name} model",
                    "model": m.name})

    def headline(self) -> dict:
        return {**_vehicle_headline(self),
                "mean_road_power": (self.mean_road_power(), "W")}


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

    References
    ----------
    .. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
       applications", J. Sound Vib. 25 (1972) 111-128.
    .. [2] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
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
    tau = wheel_delays(model, speed)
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
    damping = np.zeros_like(vel)  # each element's damping force c delta', line by line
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
        damping[a:a + step] = (e @ (c * V)).real
    # the power each element dissipates: its damping force times its rate (a spring stores
    # energy and dissipates none; a tire's c_t differs line by line, hence the sum per line)
    power = {el.name: damping[:, i] * vel[:, i] for i, el in enumerate(model.elements)
             if el.kind != "spring"}
    # the road's power: each tire's force on the road times the road's velocity there
    p_road = np.zeros(n_t)
    for i, el in enumerate(model.elements):
        if el.kind == "tire":
            j = int(np.argmax(H[i]))
            p_road += -force[:, i] * road_vel[:, j]
    return VehicleHistory(model=model, t=t, q=q, acceleration=acc, road=road, power=power,
                          road_power=p_road)


def _wheel_roads(model: VehicleModel, t, z_front, speed):
    """The sampled road under each wheel: ``(road, u)`` with ``u`` (n_t, n_in) [m], each wheel
    seeing ``z_front`` at its delay (flat at ``z_front[0]`` before the start)."""
    from ..roads.signals import check_signal

    road = check_signal(t, z_front, "road")
    tau = wheel_delays(model, speed)
    u = np.stack([np.interp(road.t - d, road.t, road.z_g, left=road.z_g[0]) for d in tau],
                 axis=1)
    return road, u


@dataclass(repr=False)
class VehicleSimulation(Labelled):
    """A vehicle model on a sampled road: histories and energy books, exact for the hold."""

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

    ROWS = ("time",)

    def to_xarray(self):
        """The history as an ``xarray.Dataset`` on ``(time, dof)`` and ``(time, wheel)``, with
        the energy books as scalars [J].

        Returns
        -------
        xarray.Dataset
        """
        return _vehicle_dataset(self, {
            "q_dot": (("time", "dof"), self.q_dot, "m/s or rad/s (dof_unit)", "rates"),
            "road": (("time", "wheel"), self.road, "m", "road height under the wheel")},
            "regensus time-domain simulation")

    def headline(self) -> dict:
        return _vehicle_headline(self)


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
    (:func:`regensus.response.timedomain.linear_recursion`). The energy books are exact for the held
    road too: each power is a quadratic form of the augmented state, integrated over every step
    in closed form (Van Loan's block exponential), so road = dampers + tires + motors + change
    of kinetic and elastic energy to rounding.

    References
    ----------
    .. [1] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    .. [2] G. F. Franklin, J. D. Powell and M. L. Workman, Digital Control of Dynamic Systems,
       3rd ed., Addison-Wesley (1998), sec. 6.3.
    """
    road0, u = _wheel_roads(model, t, z_front, speed)
    return simulate_inputs(model, road0.t, u, c_t_frequency, policy)


def simulate_inputs(model: VehicleModel, t, u, c_t_frequency: float = 10.0,
                    policy: str = "warn", piecewise_linear: bool = False,
                    initial=None) -> VehicleSimulation:
    """Any vehicle model under given road heights at each wheel (first-order hold).

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    t : array_like
        Uniform sample times [s], starting at 0.
    u : array_like
        Road height under each wheel, shape (n_t, n_inputs) [m], in the order of
        ``model.inputs``.
    c_t_frequency : float
        Frequency at which the tires' damping law is held [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    piecewise_linear : bool
        The inputs are linear between the samples (a road profile sampled at its knots):
        the first-order hold is then exact whatever their spectral content, and the check
        that the samples resolve it is skipped.
    initial : (q, q_dot), optional
        The coordinates and their rates at ``t[0]`` (default: at rest), e.g. the end of a
        previous segment.

    Returns
    -------
    VehicleSimulation

    Notes
    -----
    The exact discretisation and energy books of :func:`simulate_sampled`, which delays one
    road to every wheel; here each wheel's road is given (a speed that varies, two tracks).

    References
    ----------
    .. [1] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    """
    from scipy.linalg import expm

    from ..model.statespace import statespace_matrices
    from ..roads.signals import check_signal
    from .timedomain import linear_recursion

    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float)
    n_in = len(model.inputs)
    if u.ndim != 2 or u.shape != (t.size, n_in):
        raise RegensusInputError(f"road inputs: need shape ({t.size}, {n_in}) for the "
                                 f"{model.name} model's {', '.join(model.inputs)}, got {u.shape}")
    if piecewise_linear:
        step = np.diff(t)
        if t.size < 3 or not (np.all(np.isfinite(t)) and np.all(np.isfinite(u))) or \
                np.any(step <= 0) or np.ptp(step) > 1e-6 * step.mean():
            raise RegensusInputError("road inputs: need >= 3 uniform, increasing, finite "
                                     "times [s] and finite heights [m]")
        t = t - t[0]
    else:
        for j in range(n_in):  # uniform, finite, resolved
            t = check_signal(t, u[:, j], f"road under {model.inputs[j]}").t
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
    mats = model.matrices(c_t_frequency, policy, c_t=None)
    n = len(model.dofs)
    MCu = np.linalg.solve(mats["M"], mats["C_u"])
    x0 = np.zeros(nx)
    if initial is not None:  # the state [q, q' - M^-1 C_u u] of the given q, q'
        q0, v0 = (np.asarray(a, float) for a in initial)
        x0 = np.concatenate([q0, v0 - MCu @ u[0]])
    x = linear_recursion(Phi, x0, np.hstack([u[:-1], s]) @ Gam.T)
    q = x[:, :n]
    q_dot = x[:, n:] + u @ MCu.T
    G, H = model.stacked()
    k, c = model.coefficients(c_t_frequency, policy)
    k, c = np.broadcast_to(k, (len(model.elements),)), np.broadcast_to(c, (len(model.elements),))
    delta = q @ G.T - u @ H.T  # (n_t, E)

    # the books, exact for the hold: within a step y = [x, u, s] obeys y' = A_a y, so every
    # quadratic form y^T Q y integrates over the step to y_k^T W y_k with
    # W = int_0^dt e^{A_a^T t} Q e^{A_a t} dt (Van Loan: one block matrix exponential)
    m = nx + 2 * n_in
    Y = np.hstack([x[:-1], u[:-1], s])  # (steps, m)
    # sum_k y_k^T W y_k = sum(W * S) with S = sum_k y_k y_k^T: one product over the steps,
    # shared by every element's book
    S = Y.T @ Y
    n_dof = n
    MCu_full = np.zeros((n_dof, m))
    MCu_full[:, nx:nx + n_in] = MCu

    def vector_rate(i):  # an element's rate G q' - H u' over y
        v = np.zeros(m)
        v[n_dof:nx] = G[i]  # G p
        v += G[i] @ MCu_full  # G M^-1 C_u u
        v[nx + n_in:] -= H[i]
        return v

    def vector_delta(i):
        v = np.zeros(m)
        v[:n_dof] = G[i]
        v[nx:nx + n_in] = -H[i]
        return v

    def step_integral(Q):
        Q = 0.5 * (Q + Q.T)
        block = np.zeros((2 * m, 2 * m))
        block[:m, :m] = -Aa.T
        block[:m, m:] = Q
        block[m:, m:] = Aa
        F = expm(block * dt)
        W = F[m:, m:].T @ F[:m, m:]
        return float(np.sum(W * S))

    energy, p_in = {}, 0.0
    for i, e in enumerate(model.elements):
        if e.kind == "spring":
            continue
        r = vector_rate(i)
        energy[e.name] = step_integral(c[i] * np.outer(r, r))
        if e.kind == "tire":
            j = int(np.argmax(H[i]))
            road_rate = np.zeros(m)
            road_rate[nx + n_in + j] = 1.0
            force = k[i] * vector_delta(i) + c[i] * r  # the tire's force on the wheel
            p_in += step_integral(-np.outer(force, road_rate))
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


@dataclass(repr=False)
class VehicleHarvest(Labelled):
    """A vehicle model with a rectifier and supercapacitor on every motor, on a sampled road."""

    model: VehicleModel
    t: np.ndarray  #: [s]
    q: np.ndarray  #: coordinates (n_t, n_dof)
    cap_voltage: np.ndarray  #: each motor's capacitor terminal voltage (n_t, n_motors) [V]
    energy: dict  #: books [J]: per motor (mechanical, electrical, stored), road, dampers, tires
    c_t: float  #: the tires' damping, held [N·s/m]
    q_dot: np.ndarray = None  #: rates of the coordinates (n_t, n_dof)
    road: np.ndarray = None  #: road height under each wheel (n_t, n_in) [m]
    v_c: np.ndarray = None  #: each motor's internal capacitor voltage (n_t, n_motors) [V]

    def acceleration(self, dof: str):
        """Acceleration of a coordinate [m/s^2 or rad/s^2] (finite differences of its rate)."""
        return np.gradient(self.q_dot[:, self.model.dofs.index(dof)], self.t)

    def harvested(self) -> dict:
        """Energy stored in each motor's capacitor [J]."""
        return {m.name: self.energy[f"{m.name}.stored"] for m in self.model.motors()}

    ROWS = ("time",)

    def to_xarray(self):
        """The history as an ``xarray.Dataset`` on ``(time, dof)`` and ``(time, motor)``, with
        the energy books as scalars [J].

        Returns
        -------
        xarray.Dataset
        """
        return _vehicle_dataset(self, {
            "cap_voltage": (("time", "motor"), self.cap_voltage, "V",
                            "capacitor voltage of the motor")},
            "regensus supercapacitor harvest")

    def headline(self) -> dict:
        return {**_vehicle_headline(self),
                "harvested": (float(sum(self.harvested().values())), "J")}


def simulate_segments_vehicle(model: VehicleModel, segments, speed=None, dt: float = 1e-3,
                              policy: str = "warn") -> VehicleSimulation:
    """Sine segments through any vehicle model, each with the tire law at its own frequency.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    segments : list of SineSegment
        The road under the front wheels (its height continuous at the joins, as
        :func:`regensus.roads.signals.segment_phases` makes it); each wheel sees it at its delay.
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    dt : float
        Sample step [s].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    VehicleSimulation
        The whole run; ``energy`` summed over the segments (each book exact for the held
        road), ``c_t`` the first segment's (the others in ``notes``).

    Notes
    -----
    While the front wheels are on a segment the tires' damping is the law at its frequency
    (as the quarter car's segments have it); the state is carried across the joins. The road
    is sampled at ``dt`` and held linear between the samples (first-order hold): against the
    exact sine the error is of order ``(2 pi f dt)^2 / 12``.

    References
    ----------
    .. [1] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    """
    from ..io.limits import MAX_SAMPLES, TIME_STEP, check_budget, check_range
    from ..roads.signals import segment_phases

    check_range(dt, "dt", "s", TIME_STEP)
    segments = list(segments)
    if not segments:
        raise RegensusInputError("no road segments")
    for s in segments:
        if s.frequency * dt > 1 / 20:
            raise RegensusInputError(f"dt = {dt:g} s is too coarse for {s.frequency:g} Hz "
                                     f"(at most {1 / (20 * s.frequency):.3g} s: 20 samples a "
                                     "period)")
    edges = np.concatenate([[0], np.cumsum([int(round(s.duration / dt)) for s in segments])])
    check_budget(int(edges[-1]) + 1, MAX_SAMPLES, "time samples")
    t = dt * np.arange(edges[-1] + 1)
    phases = [p for p, _ in segment_phases(segments)]
    starts = t[edges[:-1]]

    def front(times):
        z = np.zeros_like(times)
        which = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(segments) - 1)
        for i, s in enumerate(segments):
            sel = (which == i) & (times >= 0)
            z[sel] = s.amplitude * np.sin(2 * np.pi * s.frequency * (times[sel] - starts[i])
                                          + phases[i])
        return z

    tau = wheel_delays(model, speed)
    u = np.stack([front(t - d) for d in tau], axis=1)
    parts, initial, energy = [], None, {}
    for i, s in enumerate(segments):
        lo, hi = int(edges[i]), int(edges[i + 1])
        sim = simulate_inputs(model, t[lo:hi + 1] - t[lo], u[lo:hi + 1], s.frequency, policy,
                              initial=initial)
        initial = (sim.q[-1], sim.q_dot[-1])
        parts.append(sim)
        for k, v in sim.energy.items():
            energy[k] = energy.get(k, 0.0) + v
    q = np.concatenate([p.q[:-1] for p in parts[:-1]] + [parts[-1].q])
    q_dot = np.concatenate([p.q_dot[:-1] for p in parts[:-1]] + [parts[-1].q_dot])
    return VehicleSimulation(model=model, t=t, q=q, q_dot=q_dot, road=u, c_t=parts[0].c_t,
                             energy=energy)


def _vehicle_dataset(sim, extra: dict, title: str):
    """The dataset shared by the vehicle histories: ``q`` on ``(time, dof)``, ``extra``
    variables (name -> (dims, values, unit, long name)) and the energy books."""
    from ..io.labelled import dataset, var

    m = sim.model
    coords = {"time": var(("time",), sim.t, "s", "time"),
              "dof": var(("dof",), list(m.dofs)),
              "dof_unit": var(("dof",), list(m.dof_units)),
              "wheel": var(("wheel",), list(m.inputs)),
              "motor": var(("motor",), [e.name for e in m.motors()])}
    variables = {"q": var(("time", "dof"), sim.q, "m or rad (dof_unit)", "coordinates")}
    for k, (dims, values, unit, long_name) in extra.items():
        variables[k] = var(dims, values, unit, long_name)
    for k, v in sim.energy.items():
        if np.ndim(v) == 0:
            variables[f"energy[{k}]"] = var((), float(v), "J", f"energy book: {k}")
    used = {d for v in variables.values() for d in v[0]}
    coords = {k: v for k, v in coords.items() if set(v[0]) <= used}
    return dataset(variables, coords, {"title": f"{title} of the {m.name} model",
                                       "model": m.name, "c_t_N_s_per_m": float(sim.c_t)})


def _vehicle_headline(sim) -> dict:
    return {"model": (sim.model.name, ""),
            "duration": (float(sim.t[-1] - sim.t[0]), "s"), "samples": (sim.t.size, "")}


def harvest_sampled(model: VehicleModel, t, z_front, supercap=None, speed=None,
                    c_t_frequency: float = 10.0, rtol: float = 1e-7,
                    policy: str = "warn", inductance: float = 0.0) -> VehicleHarvest:
    """Any vehicle model with a full-bridge rectifier and supercapacitor on every motor.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters; each motor's ``R_L`` is ignored (its load is the bridge).
    t, z_front : array_like
        Uniform sample times [s] and the road under the front wheels [m]; each wheel sees it
        at its delay (flat at ``z_front[0]`` before the start), through a cubic spline.
    supercap : Supercap, optional
        Each motor's capacitor (default :class:`regensus.response.harvester.Supercap`).
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    c_t_frequency : float
        Frequency at which the tires' damping law is held [Hz].
    rtol : float
        Relative tolerance of ``solve_ivp`` (RK45) [1].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    inductance : float
        Every motor's coil inductance [H] (0: none); with one the coil currents are states and
        the bridge has the smooth law of :func:`regensus.response.harvester.integrate_bridge`.

    Returns
    -------
    VehicleHarvest

    Notes
    -----
    The mechanics are the model layer's (:mod:`regensus.model.loaded`, the model without its
    motors); each motor acts through its own relative coordinate with the bridge law of
    :func:`regensus.response.harvester.integrate_bridge` (current
    ``max(0, k_e |v| - 2 V_d - v_c) / (R_m + ESR)``, force ``k_f i`` against the motion). The
    energy books are integrated states: road = dampers + tires + motors + change of kinetic and
    elastic energy; per motor ``(k_e / k_f)`` x mechanical = coil + ESR + diodes + leakage +
    shunt + stored.

    References
    ----------
    .. [1] J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
       J. Comput. Appl. Math. 6 (1980) 19-26 (SciPy ``solve_ivp``, RK45).
    .. [2] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    """
    from scipy.interpolate import CubicSpline

    from ..io.limits import MAX_ODE_STEPS, check_inductance
    from ..model.loaded import loaded_mechanics
    from .harvester import MOTOR_BOOKS, Supercap, bridge_steps, integrate_bridge

    cap = supercap or Supercap()
    inductance = check_inductance(inductance)
    road0, u = _wheel_roads(model, t, z_front, speed)
    t = road0.t
    spline = CubicSpline(t, u, axis=0)
    velocity = spline.derivative()

    def road_at(times):  # (1 case, times, inputs)
        return spline(times)[None], velocity(times)[None]

    mech = loaded_mechanics(model, frequency=c_t_frequency, policy=policy)
    duration = float(t[-1])
    steps = bridge_steps(mech, cap, duration, 2 * road0.dt, inductance,
                         frequency=road0.content_frequency(), rtol=rtol)
    check_budget(steps, MAX_ODE_STEPS, "integration steps (estimated from the fastest time "
                 "constant and the duration)", "shorten the road, or check the parameters")
    sol = integrate_bridge(mech, road_at, cap, 0.0, duration, t, rtol=rtol,
                           max_step=2 * road0.dt, inductance=inductance)
    b, res = sol.books, sol.residuals
    energy = {}
    for j, e in enumerate(model.motors()):
        book = {name: float(b[name][0, j]) for name in MOTOR_BOOKS}
        book["stored"] = float(b["stored"][0, j])
        if "stored_magnetic" in b:
            book["stored_magnetic"] = float(b["stored_magnetic"][0, j])
        book["residual"] = float(res["electrical"][0, j])
        energy.update({f"{e.name}.{k}": v for k, v in book.items()})
    energy.update({"e_in": float(b["e_in"][0]), "e_dampers": float(b["e_dampers"][0]),
                   "e_tires": float(b["e_tires"][0]), "e_motors": float(np.sum(b["mechanical"][0])),
                   "stored_mechanical": float(b["stored_mechanical"][0]),
                   "residual": float(res["mechanical"][0])})
    return VehicleHarvest(model=model, t=t, q=sol.q[0],
                          cap_voltage=sol.v_c[0] + cap.esr * sol.current[0], energy=energy,
                          c_t=float(mech.c[0, mech.indices("tire")[0]]), q_dot=sol.qd[0],
                          road=sol.u[0], v_c=sol.v_c[0])


def run_summary(sim) -> dict:
    """A vehicle's run in the quarter car's time-domain figures: the RMS acceleration at the
    comfort coordinate [m/s^2] and the RMS dynamic load of the most loaded tire [N], over the
    whole run (a :class:`VehicleSimulation` or :class:`VehicleHarvest`).

    Parameters
    ----------
    sim : VehicleSimulation or VehicleHarvest

    Returns
    -------
    dict
        ``body_acc_rms`` [m/s^2] and ``tire_load_rms`` [N].

    References
    ----------
    .. [1] ISO 2631-1:1997, sec. 6.1 (the RMS of an acceleration over the run).
    """
    from ..model.loaded import loaded_mechanics

    def rms(y, t):  # over the run, by the trapezoidal rule
        return np.sqrt(np.trapezoid(y ** 2, t) / (t[-1] - t[0]))

    m = sim.model
    mech = loaded_mechanics(m, c_t=sim.c_t)
    loads = mech.tire_load(sim.q[None], sim.road[None])[0]  # (n_t, tires)
    return {"body_acc_rms": float(rms(sim.acceleration(m.comfort_dof), sim.t)),
            "tire_load_rms": float(max(rms(loads[:, j], sim.t) for j in range(loads.shape[1])))}
