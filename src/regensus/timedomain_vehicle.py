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
