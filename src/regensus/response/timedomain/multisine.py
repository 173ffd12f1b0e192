"""A road made of sines through any model: exact, by superposition.

A road ``z(t) = sum_i Z_i sin(2 pi f_i t + phi_i)`` seen by the front wheels reaches wheel
``j`` after its delay ``tau_j``. The model is linear, so every coordinate, every element's
relative coordinate and every power is the sum of the lines' steady responses, each line with
its own tire damping ``c_t(f_i)`` (:func:`regensus.model.solve.transfer`): exact at every
sample, with no discretisation. An ISO 8608 realisation (:func:`regensus.roads.iso8608.realise`)
is such a road, so the time domain and the spectral solution can be compared on any model.

The instantaneous power of an element is its damping force times its rate; the tire's damping
force is summed line by line (each with its ``c_t``). Over the realisation's period (its
duration, on whose grid the lines lie) the cross terms of two lines integrate to zero, so the
energy books are the lines' mean powers times the period: exact.
"""

from __future__ import annotations

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import MAX_HARVEST_SAMPLES, check_budget
from ...model.solve import transfer, wheel_delays
from .hold import finish_books
from .result import Simulation

__all__ = ["multisine"]


def multisine(model, realisation, speed=None, policy: str = "warn",
              chunk: int = 100_000) -> Simulation:
    """The exact steady response of any model to a road made of sines, wheel by wheel.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    realisation : regensus.roads.iso8608.Realisation
        The road's lines at the front wheels, ``z = sum Z_i sin(2 pi f_i t + phi_i)`` [Hz, m,
        rad], and its times [s].
    speed : float, optional
        Vehicle speed [m/s] (default the realisation's): the delay of each wheel.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    chunk : int
        Samples x lines evaluated at once (memory).

    Returns
    -------
    Simulation

    References
    ----------
    .. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
       applications", J. Sound Vib. 25 (1972) 111-128.
    .. [2] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    """
    r = realisation
    f = np.atleast_1d(np.asarray(r.frequency, dtype=float))
    Z = np.broadcast_to(np.asarray(r.amplitude, dtype=float), f.shape)
    ph = np.broadcast_to(np.asarray(r.phase, dtype=float), f.shape)
    t = np.asarray(r.t, dtype=float)
    if f.ndim != 1 or t.ndim != 1 or t.size < 2:
        raise RegensusInputError("a road of sines: lines and times must be 1-D, >= 2 times")
    check_budget(float(t.size) * f.size, MAX_HARVEST_SAMPLES * 10,
                 "samples x lines of a road of sines")
    speed = r.speed if speed is None else speed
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
    series = {"q": Xq, "q_dot": 1j * w[:, None] * Xq, "acc": -(w ** 2)[:, None] * Xq,
              "u": U, "u_dot": 1j * w[:, None] * U, "rate": V, "delta": D, "damping": c * V,
              "force": k * D + c * V}
    out = {key: np.zeros((t.size, a.shape[1])) for key, a in series.items()}
    step = max(1, chunk // max(1, f.size))
    for a in range(0, t.size, step):
        e = np.exp(1j * np.outer(t[a:a + step], w))  # (n, n_f)
        for key, amp in series.items():
            out[key][a:a + step] = (e @ amp).real
    tires = [i for i, el in enumerate(model.elements) if el.kind == "tire"]
    # the power each element dissipates: its damping force times its rate; the road's: each
    # tire's force on the road times the road's velocity there
    power = {el.name: out["damping"][:, i] * out["rate"][:, i]
             for i, el in enumerate(model.elements) if el.kind != "spring"}
    p_road = np.zeros(t.size)
    for i in tires:
        p_road -= out["force"][:, i] * out["u_dot"][:, int(np.argmax(H[i]))]
    # the books over the period: the lines' mean powers c w^2 |delta|^2 / 2, times it
    period = 1.0 / float(np.min(np.diff(np.unique(f)))) if f.size > 1 else 1.0 / float(f[0])
    mean = 0.5 * np.sum(c * np.abs(V) ** 2, axis=0)
    energy = {el.name: period * float(mean[i]) for i, el in enumerate(model.elements)
              if el.kind != "spring"}
    p_in = 0.0
    for i in tires:
        j = int(np.argmax(H[i]))
        p_in += float(np.sum(-0.5 * np.real((k[:, i] * D[:, i] + c[:, i] * V[:, i])
                                            * np.conj(1j * w * U[:, j]))))
    energy.update(e_in=period * p_in, stored_change=0.0, magnetic_change=0.0)
    from ...model.motor import electric_share

    v = model.values
    coils = {}
    for el in model.motors():
        share = float(electric_share(v[el.keys["k_e"]], v[el.keys["k_f"]]))
        coils[el.name] = (energy[el.name] * share, energy[el.name] * share)
    finish_books(energy, model, coils)
    ct = c[:, tires[0]] if tires else np.zeros(f.size)
    sim = Simulation(model=model, t=t, q=out["q"], q_dot=out["q_dot"], u=out["u"],
                     u_dot=out["u_dot"], c_t=np.full(t.size, np.nan), energy=energy,
                     method=f"superposition of {f.size} lines, each with its own c_t "
                            f"({float(ct.min()):.4g} to {float(ct.max()):.4g} N·s/m)",
                     speed=None if speed is None else float(speed),
                     solver={"period": period, "lines": int(f.size), "seed": r.seed,
                             "random_amplitudes": bool(r.random_amplitudes)})
    # what the lines give exactly, in place of a mechanics held at one c_t
    sim.__dict__.update(_acc=out["acc"], tire_load=(k[0, tires] * out["delta"][:, tires]),
                        tire_force=out["force"][:, tires], _delta=out["delta"],
                        _rate=out["rate"], power=power, p_in=p_road)
    return sim
