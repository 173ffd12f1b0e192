"""The electrical side: the motor as a circuit charging a supercapacitor through a rectifier.

The Appendix's motor: EMF ``e = k_e (dz_s - dz_t)``, coil resistance ``R_m``, force ``k_f i`` on
both masses. Here the coil feeds a full-bridge rectifier (two diodes conduct, each with a forward
drop ``V_d``; ``V_d = 0`` is ideal) charging a supercapacitor (capacitance ``C``, series
resistance ``ESR``, initial voltage ``V0``, optional parallel leakage and voltage limit).

The bridge conducts only while ``|e| > v_c + 2 V_d``; the current is then
``(|e| - 2 V_d - v_c) / (R_m + ESR)``. The system is nonlinear and is integrated by SciPy's
``solve_ivp``: without a coil inductance by explicit Runge-Kutta (RK45), which suits it as long as
neither the mechanics nor the circuit (time constant ``C (R_m + ESR)``) is stiff, a condition
checked before the run (:func:`estimate_steps`); with an inductance the current becomes a state,
the bridge gets a smooth law and the stiff system is integrated by LSODA (see ``_inductive``).
The right-hand side is continuous across diode switching (the current is a ``max(0, ...)``), so
the error control locates the switching; the energy books are kept as extra integrated states,
each power integrated with the same error control, so they balance to the solver tolerance:

``mechanical work on the motor = (k_f / k_e) x electrical energy`` and
``electrical energy = coil loss + ESR loss + diode loss + leakage + shunt + stored in C``.

Many cases (frequencies, amplitudes, dampers) are integrated together as one vectorised system.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .errors import RegensusInputError
from .labelled import Labelled
from .limits import (
    CAPACITANCE,
    DURATION,
    MAX_HARVEST_SAMPLES,
    MAX_ODE_STEPS,
    RESISTANCE,
    VOLTAGE,
    check_budget,
    check_range,
)
from .params import Params

__all__ = [
    "Supercap",
    "HarvestRun",
    "simulate_supercap",
    "simulate_supercap_road",
    "estimate_steps",
]



@dataclass(frozen=True)
class Supercap:
    """Supercapacitor load behind a full-bridge rectifier."""

    capacitance: float = 1.0  #: [F]
    esr: float = 0.05  #: equivalent series resistance [Ω]
    v0: float = 0.0  #: initial voltage [V]
    diode_drop: float = 0.3  #: forward drop per diode [V] (0: ideal)
    leakage: float | None = None  #: parallel leakage resistance [Ω] (None: none)
    v_max: float | None = None  #: voltage limit [V], held by a shunt (None: none)

    def __post_init__(self):
        checks = (("capacitance", "F", CAPACITANCE, False), ("esr", "Ω", RESISTANCE, True),
                  ("v0", "V", VOLTAGE, True), ("diode_drop", "V", VOLTAGE, True),
                  ("leakage", "Ω", RESISTANCE, False), ("v_max", "V", VOLTAGE, False))
        for name, unit, bounds, zero_ok in checks:
            v = getattr(self, name)
            if v is None and name in ("leakage", "v_max"):
                continue
            if v is None or isinstance(v, (bool, str)) or not isinstance(v, (int, float)):
                raise RegensusInputError(f"supercap {name} = {v!r} {unit}: must be a number")
            if not np.isfinite(v) or v < 0 or (v == 0 and not zero_ok):
                need = ">= 0" if zero_ok else "> 0"
                raise RegensusInputError(f"supercap {name} = {v} {unit}: must be {need}")
            check_range(v, f"supercap {name}", unit, bounds)
        if self.v_max is not None and self.v0 > self.v_max:
            raise RegensusInputError(
                f"supercap v0 = {self.v0:g} V is above its limit v_max = {self.v_max:g} V")

    @classmethod
    def parse(cls, text: str) -> Supercap:
        """``C,ESR,V0[,VD[,LEAK[,VMAX]]]`` in F, Ω, V, V, Ω, V (LEAK or VMAX 0: none)."""
        try:
            vals = [float(x) for x in text.split(",")]
        except ValueError:
            vals = []
        if not 3 <= len(vals) <= 6:
            raise RegensusInputError(
                f"supercap {text!r}: expected C,ESR,V0[,VD[,LEAK[,VMAX]]] in F, Ω, V, V, Ω, V "
                "(e.g. 1,0.05,0)")
        extra = [None if v == 0 else v for v in vals[4:]]
        return cls(*vals[:4], *extra)

    def to_dict(self):
        return asdict(self)


_N_MECH, _N_EN = 5, 10
_ENERGY_KEYS = ("w_motor", "e_electric", "e_coil", "e_esr", "e_diode", "e_leak", "e_shunt",
                "e_in", "e_cs", "e_ct")


@dataclass(repr=False)
class HarvestRun(Labelled):
    """Time histories (sampled) and energy books of a batch of cases."""

    t: np.ndarray  #: [s]
    frequency: np.ndarray  #: per case [Hz]
    amplitude: np.ndarray  #: per case [m]
    c_s: np.ndarray  #: per case [N·s/m]
    body_acc: np.ndarray  #: (cases, samples) [m/s^2]
    tire_load: np.ndarray  #: (cases, samples) [N]
    cap_voltage: np.ndarray  #: terminal voltage v_c + ESR i, (cases, samples) [V]
    v_c: np.ndarray  #: internal capacitor voltage (cases, samples) [V]
    current: np.ndarray  #: rectified current (cases, samples) [A]
    energies: dict  #: per case [J], keys of _ENERGY_KEYS plus stored_cap, stored_mech
    supercap: Supercap
    solver: dict
    stroke_velocity: np.ndarray = None  #: (cases, samples) [m/s]
    motor_force: np.ndarray = None  #: (cases, samples) [N]
    tire_velocity: np.ndarray = None  #: dz_t/dt - dz_g/dt, (cases, samples) [m/s]
    c_t: np.ndarray = None  #: per case [N·s/m]
    final_state: np.ndarray = None  #: (5, cases): z_s, z_t, v_s, v_t, v_c at the end

    ROWS = ("case", "time")
    #: the histories of :meth:`to_xarray`: name -> (unit, long name)
    SERIES = {"body_acc": ("m/s^2", "body acceleration"), "tire_load": ("N", "tire dynamic load"),
              "cap_voltage": ("V", "capacitor terminal voltage v_c + ESR i"),
              "v_c": ("V", "internal capacitor voltage"), "current": ("A", "rectified current"),
              "stroke_velocity": ("m/s", "suspension relative velocity"),
              "motor_force": ("N", "motor force"),
              "tire_velocity": ("m/s", "wheel velocity relative to the road")}

    def to_xarray(self):
        """The batch as an ``xarray.Dataset`` on ``(case, time)``; the cases' frequency,
        amplitude and damper as coordinates, the energy books per case [J].

        Returns
        -------
        xarray.Dataset
        """
        from .labelled import dataset, var

        d = ("case", "time")
        variables = {k: var(d, getattr(self, k), unit, long_name)
                     for k, (unit, long_name) in self.SERIES.items()
                     if getattr(self, k) is not None}
        for k, v in self.energies.items():
            variables[f"energy[{k}]"] = var(("case",), np.broadcast_to(v, self.c_s.shape), "J",
                                            f"energy book: {k}")
        coords = {"case": var(("case",), np.arange(self.c_s.size)),
                  "time": var(("time",), self.t, "s", "time"),
                  "frequency": var(("case",), self.frequency, "Hz", "excitation frequency"),
                  "amplitude": var(("case",), self.amplitude, "m", "road amplitude Z"),
                  "c_s": var(("case",), self.c_s, "N·s/m", "hydraulic damper coefficient")}
        return dataset(variables, coords, {"title": "regensus supercapacitor harvester",
                                           "supercap": self.supercap.to_dict(),
                                           "solver": self.solver})

    def headline(self) -> dict:
        return {"cases": (self.c_s.size, ""), "duration": (float(self.t[-1] - self.t[0]), "s"),
                "stored_cap": (np.asarray(self.energies["stored_cap"]), "J")}

    def balance(self) -> dict:
        """Relative residuals of the two energy books, per case [1]."""
        e = self.energies
        electric = (e["e_coil"] + e["e_esr"] + e["e_diode"] + e["e_leak"] + e["e_shunt"]
                    + e["stored_cap"] + e.get("stored_magnetic", 0.0))
        mech = e["w_motor"] * self.ratio
        return {"electrical": (e["e_electric"] - electric) / np.maximum(e["e_electric"], 1e-300),
                "conversion": (mech - e["e_electric"]) / np.maximum(e["e_electric"], 1e-300),
                "mechanical": (e["e_in"] - e["e_cs"] - e["e_ct"] - e["w_motor"]
                               - e["stored_mech"]) / np.maximum(e["e_in"], 1e-300)}

    ratio: float = 1.0  #: k_e / k_f

    def window_rms(self, y, fraction=0.5):
        """RMS of each case's ``y`` over the last ``fraction`` of the run."""
        return np.sqrt(self.window_mean(y ** 2, fraction))

    def window_mean(self, y, fraction=0.5):
        """Time mean of each case's ``y`` over the last ``fraction`` of the run."""
        k = int(np.floor((1 - fraction) * (self.t.size - 1)))
        return np.trapezoid(y[:, k:], self.t[k:], axis=1) / (self.t[-1] - self.t[k])

    def window_powers(self, fraction=0.5) -> dict:
        """Mean powers over the window [W] and ``eta`` (the paper's: all of the motor's)."""
        v1 = self.stroke_velocity
        out = {"p_cs": self.window_mean(self.c_s[:, None] * v1 ** 2, fraction),
               "p_out": self.window_mean(self.motor_force * v1, fraction),
               "p_ct": self.window_mean(self.c_t[:, None] * self.tire_velocity ** 2, fraction),
               "p_cap": self.window_mean(self.cap_voltage * self.current, fraction)}
        out["eta"] = out["p_out"] / (out["p_cs"] + out["p_ct"] + out["p_out"])
        return out


def simulate_supercap(params: Params, frequency, amplitude, c_s, duration: float,
                      supercap: Supercap = Supercap(), sample_rate: float = 400.0,
                      rtol: float = 1e-7, policy: str = "warn",
                      progress: bool = False, initial=None, t0: float = 0.0,
                      road=None, c_t=None, inductance: float = 0.0,
                      phase=0.0) -> HarvestRun:
    """Integrate sine-road cases with the rectifier-supercapacitor load, all at once.

    Parameters
    ----------
    params : Params
        Scalar set (``R_L`` is ignored: the load is the rectifier and capacitor).
    frequency, amplitude, c_s : array_like
        Per case: road frequency [Hz], amplitude [m], damper [N·s/m] (broadcast together).
    duration : float
        Simulated time per case [s], from rest and ``V0``.
    supercap : Supercap
        The load.
    sample_rate : float
        Output samples per second [Hz] (at least 20 per period of the highest frequency).
    rtol : float
        Relative tolerance of ``solve_ivp`` (RK45) [1].
    progress : bool
        Show a progress bar (simulated seconds) on stderr.
    initial : array, optional
        Starting state ``(z_s, z_t, v_s, v_t, v_c)`` per case, shape (5,) or (5, cases)
        (default: at rest, ``v_c = V0``): to continue a run on a new road segment.
    t0 : float
        Time of the start [s] (the road is ``Z sin(2 pi f (t - t0))``).
    road : SampledRoad, optional
        A sampled road instead of the sines (one case; ``frequency`` then only labels it),
        interpolated by a cubic spline (SciPy ``CubicSpline``) whose derivative is ``dz_g/dt``.
    c_t : float, optional
        Tire damping [N·s/m] for a sampled road (see ``timedomain.resolve_ct``).
    inductance : float
        Coil inductance ``L`` [H]. With ``L > 0`` the coil current is a state,
        ``L di/dt = e - R_m i - v_bridge(i)``, with a smooth bridge law (see ``_inductive``),
        integrated by LSODA case by case.
    phase : float or array
        Phase of each case's road at ``t0`` [rad]: ``Z sin(2 pi f (t - t0) + phase)``.

    Returns
    -------
    HarvestRun
        The sampled histories per case and the energy books [J] of the mechanics and the
        circuit.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench with the supercapacitor).
    .. [2] J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
       J. Comput. Appl. Math. 6 (1980) 19-26.
    .. [3] L. Petzold, "Automatic selection of methods for solving stiff and nonstiff systems
       of ordinary differential equations", SIAM J. Sci. Stat. Comput. 4 (1983) 136-148
       (LSODA, with an inductance).
    """
    from .tire import check_frequency

    p = params
    check_frequency(frequency)
    f, Z, cs, ph = (np.atleast_1d(a).astype(float) for a in np.broadcast_arrays(
        frequency, amplitude, c_s, phase))
    check_range(duration, "duration", "s", DURATION)
    if np.any(~np.isfinite(f) | (f <= 0)) or np.any(~np.isfinite(Z) | (Z <= 0)) or \
            np.any(~np.isfinite(cs) | (cs < 0)):
        raise RegensusInputError("cases need frequency > 0 Hz, amplitude > 0 m, c_s >= 0 N·s/m")
    n = f.size
    w = 2 * np.pi * f
    if road is None:
        sample_rate = max(sample_rate, 20 * f.max())
        ct = np.asarray(p.tire_damping(f, policy=policy)) * \
            np.ones(n)
        max_step = 0.25 / f.max()

        def road_at(t):  # z_g and dz_g/dt of every case at times t (relative to t0)
            arg = w[..., None] * t + ph[..., None]
            return Z[..., None] * np.sin(arg), Z[..., None] * w[..., None] * np.cos(arg)
    else:
        if n != 1:
            raise RegensusInputError("a sampled road is simulated as one case")
        if c_t is None or not (np.isfinite(c_t) and c_t >= 0):
            raise RegensusInputError("a sampled road needs its tire damping c_t >= 0 N·s/m")
        from scipy.interpolate import CubicSpline

        ct = np.array([float(c_t)])
        sample_rate = 1.0 / road.dt
        max_step = 2 * road.dt
        spline = CubicSpline(road.t, road.z_g)  # smooth z_g and dz_g/dt for the integrator
        velocity = spline.derivative()

        def road_at(t):
            tt = np.clip(np.asarray(t, dtype=float), road.t[0], road.t[-1])
            return spline(tt)[None, ...], velocity(tt)[None, ...]
    check_budget(float(n) * (duration * sample_rate + 1), MAX_HARVEST_SAMPLES,
                 "output samples (cases x duration x sample rate)",
                 "fewer cases or a shorter duration")
    steps = estimate_steps(p, float(np.max(cs)), float(np.max(ct)), supercap, duration,
                           max_step, inductance, frequency=float(f.max()) if road is None
                           else road.content_frequency(), rtol=rtol)
    check_budget(steps, MAX_ODE_STEPS, "integration steps (estimated from the fastest "
                 f"time constant, {1 / max(steps / duration, 1e-300):.2g} s, and the duration)",
                 "shorten the duration, or check the parameters: small masses, a steep tire law "
                 "or a small capacitance make the harvester's equations stiff")
    R = p.R_m + supercap.esr
    vd2 = 2 * supercap.diode_drop
    C = supercap.capacitance
    g_leak = 0.0 if supercap.leakage is None else 1.0 / supercap.leakage
    vmax = np.inf if supercap.v_max is None else supercap.v_max

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(duration, 3), unit="s", desc=f"supercap bench ({n} points)",
                   leave=False, disable=None,
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total} s")
    shown = [0.0]

    def rhs(t, y):
        if bar is not None and t - shown[0] > 0.01 * duration:
            bar.update(round(t - shown[0], 3))
            shown[0] = t
        y = y.reshape(_N_MECH + _N_EN, n)
        zs, zt, vs, vt, vc = y[:_N_MECH]
        zg, vg = (a[..., 0] for a in road_at(np.array([t - t0])))
        v1 = vs - vt
        emf = p.k_e * np.abs(v1)
        i = np.maximum(0.0, emf - vd2 - vc) / R
        F = p.k_f * i * np.sign(v1)  # opposes the relative motion
        susp = p.k_s * (zs - zt) + cs * v1 + F
        tire = p.k_t * (zt - zg) + ct * (vt - vg)
        net = i - g_leak * vc
        clamp = (vc >= vmax) & (net > 0)
        dvc = np.where(clamp, 0.0, net / C)
        dy = np.empty_like(y)
        dy[0], dy[1] = vs, vt
        dy[2] = -susp / p.m_s
        dy[3] = (susp - tire) / p.m_t
        dy[4] = dvc
        dy[5] = F * v1  # mechanical power into the motor
        dy[6] = emf * i  # electrical power generated
        dy[7] = i * i * p.R_m
        dy[8] = i * i * supercap.esr
        dy[9] = vd2 * i
        dy[10] = g_leak * vc * vc
        dy[11] = np.where(clamp, vc * net, 0.0)
        dy[12] = -tire * vg  # road power: the road pushes with -(tire force on the road)
        dy[13] = cs * v1 * v1
        dy[14] = ct * (vt - vg) ** 2
        return dy.ravel()

    y0 = np.zeros((_N_MECH + _N_EN, n))
    y0[4] = supercap.v0
    i0 = np.zeros(n)
    if initial is not None:
        init = np.asarray(initial, dtype=float)
        init = init.reshape(init.shape[0], -1)
        y0[:_N_MECH] = np.broadcast_to(init[:_N_MECH], (_N_MECH, n))
        if init.shape[0] > _N_MECH:
            i0 = np.broadcast_to(init[_N_MECH], (n,)).copy()
    shown[0] = t0
    t_eval = t0 + np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    if road is not None:
        t_eval = t0 + road.t[road.t <= duration + 1e-12]
    from .limits import check_inductance

    inductance = check_inductance(inductance)
    if inductance > 0:
        if bar is not None:
            bar.close()
        return _inductive(p, f, Z, cs, ct, road_at, supercap, inductance, y0, i0, t_eval, t0,
                          duration, max_step, rtol)
    scale = np.concatenate([np.full((4, n), 1e-3), np.full((1, n), 1e-2),
                            np.full((_N_EN, n), 1e-3)]).ravel()
    sol = solve_ivp(rhs, (t0, t0 + duration), y0.ravel(), method="RK45", t_eval=t_eval,
                    rtol=rtol, atol=rtol * scale, max_step=max_step)
    if bar is not None:
        bar.close()
    if not sol.success:  # pragma: no cover - solver failure is reported, not hidden
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    Y = sol.y.reshape(_N_MECH + _N_EN, n, -1)
    zs, zt, vs, vt, vc = Y[:_N_MECH]
    tt = sol.t
    zg, vg = road_at(tt - t0)
    v1 = vs - vt
    i = np.maximum(0.0, p.k_e * np.abs(v1) - vd2 - vc) / R
    F = p.k_f * i * np.sign(v1)
    acc = -(p.k_s * (zs - zt) + cs[:, None] * v1 + F) / p.m_s
    energies = {k: Y[_N_MECH + j, :, -1] for j, k in enumerate(_ENERGY_KEYS)}
    energies["stored_cap"] = 0.5 * C * (vc[:, -1] ** 2 - vc[:, 0] ** 2)

    def mech_energy(k):
        return (0.5 * p.m_s * vs[:, k] ** 2 + 0.5 * p.m_t * vt[:, k] ** 2
                + 0.5 * p.k_s * (zs[:, k] - zt[:, k]) ** 2
                + 0.5 * p.k_t * (zt[:, k] - zg[:, k]) ** 2)

    energies["stored_mech"] = mech_energy(-1) - mech_energy(0)
    return HarvestRun(t=tt, frequency=f, amplitude=Z, c_s=cs, body_acc=acc,
                      tire_load=p.k_t * (zt - zg), cap_voltage=vc + supercap.esr * i, v_c=vc,
                      current=i, energies=energies, supercap=supercap,
                      solver={"method": "solve_ivp RK45", "rtol": rtol, "nfev": int(sol.nfev),
                              "steps": int(sol.t.size)},
                      ratio=float(p.electric_share), stroke_velocity=v1,
                      motor_force=F, tire_velocity=vt - vg, c_t=ct,
                      final_state=Y[:_N_MECH, :, -1])


#: stability limit of RK45 on the negative real axis, abs(lambda) h (Hairer-Wanner)
RK45_STABILITY = 3.3


#: RK45's steps per period of the fastest excitation at a relative tolerance rtol:
#: ``8 rtol^(-1/5)`` (its error is fifth order); 200 at 1e-7, against ~160 measured on the bench
STEPS_PER_PERIOD = 8.0


def estimate_steps(params: Params, c_s: float, c_t: float, supercap: Supercap, duration: float,
                   max_step: float, inductance: float = 0.0, frequency: float = 0.0,
                   rtol: float = 1e-7) -> float:
    """Estimated integration steps of a harvester run: the larger of the accuracy steps
    (``duration`` times the larger of ``1 / max_step`` and ``8 rtol^(-1/5)`` steps per period
    of the highest ``frequency``) and, for the explicit RK45, the stability steps
    ``duration |lambda_max| / 3.3`` of the fastest mode of the mechanics (the motor conducting
    into the capacitor's ESR) or of the circuit (``1 / (C (R_m + ESR))``, leakage included).

    Parameters
    ----------
    params : Params
        Scalar set.
    c_s : float
        The largest damper of the run [N·s/m].
    c_t : float
        The largest tire damping of the run [N·s/m].
    supercap : Supercap
        The load.
    duration : float
        Simulated time [s].
    max_step : float
        The solver's largest step [s].
    inductance : float
        Coil inductance [H]; with one the stiff solver (LSODA) needs no stability steps.
    frequency : float
        The highest frequency of the road [Hz].
    rtol : float
        The solver's relative tolerance [1].

    Returns
    -------
    float
        The estimated number of steps [1].

    References
    ----------
    .. [1] E. Hairer and G. Wanner, Solving Ordinary Differential Equations II, 2nd ed.,
       Springer (1996), sec. IV.2 (stability regions of explicit Runge-Kutta methods).
    """
    from .timedomain import linear_model

    accuracy = duration * max(1.0 / max_step,
                              frequency * STEPS_PER_PERIOD * rtol ** -0.2)
    if inductance > 0:
        return accuracy
    q = params.replace(c_s=c_s, R_L=supercap.esr)
    lam_mech = float(np.max(np.abs(np.linalg.eigvals(linear_model(q, c_t).A))))
    R = params.R_m + supercap.esr
    g_leak = 0.0 if supercap.leakage is None else 1.0 / supercap.leakage
    lam_el = (1.0 / R + g_leak) / supercap.capacitance
    return max(accuracy, duration * max(lam_mech, lam_el) / RK45_STABILITY)


#: current scale of the smooth diode-bridge law used with a coil inductance [A]
BRIDGE_CURRENT_SCALE = 1e-3


def _inductive(p, f, Z, cs, ct, road_at, cap, L, y0, i0, t_eval, t0, duration, max_step, rtol):
    """The rectifier with a coil inductance, integrated case by case (see
    :func:`simulate_supercap`).

    With an inductance the bridge's switching is a jump in the coil's voltage. The bridge is
    therefore given a smooth law: its input voltage is ``(2 V_d + v_c) tanh(i / i_s) + ESR i``
    with ``i_s`` = :data:`BRIDGE_CURRENT_SCALE`, and the capacitor takes ``i tanh(i / i_s)``
    (``|i|`` once ``|i| >> i_s``). While blocking, the coil carries at most about ``i_s``. The
    law makes the system stiff, so LSODA integrates it; the energy books stay exact, because
    every power is integrated with the same law.
    """
    n = f.size
    vd2 = 2 * cap.diode_drop
    g_leak = 0.0 if cap.leakage is None else 1.0 / cap.leakage
    vmax = np.inf if cap.v_max is None else cap.v_max
    i_s = BRIDGE_CURRENT_SCALE
    out = []
    nfev = 0
    for j in range(n):

        def rhs(t, y, j=j):
            zs, zt, vs, vt, vc, i = y[:6]
            zg, vg = (a[min(j, a.shape[0] - 1), 0] for a in road_at(np.array([t - t0])))
            v1 = vs - vt
            e = p.k_e * v1
            th = np.tanh(i / i_s)
            i_cap = i * th  # the rectified current, >= 0
            di = (e - (vd2 + vc) * th - (p.R_m + cap.esr) * i) / L
            F = p.k_f * i
            susp = p.k_s * (zs - zt) + cs[j] * v1 + F
            tire = p.k_t * (zt - zg) + ct[j] * (vt - vg)
            net = i_cap - g_leak * vc
            clamp = vc >= vmax and net > 0
            return [vs, vt, -susp / p.m_s, (susp - tire) / p.m_t,
                    0.0 if clamp else net / cap.capacitance, di,
                    F * v1, e * i, i * i * p.R_m, i * i * cap.esr, vd2 * i_cap,
                    g_leak * vc * vc, vc * net if clamp else 0.0, -tire * vg, cs[j] * v1 * v1,
                    ct[j] * (vt - vg) ** 2]

        y = np.concatenate([y0[:_N_MECH, j], [i0[j]], y0[_N_MECH:, j]])
        scale = np.r_[np.full(4, 1e-3), 1e-2, 1e-3, np.full(_N_EN, 1e-3)]
        sol = solve_ivp(rhs, (t0, t0 + duration), y, method="LSODA", t_eval=t_eval, rtol=rtol,
                  atol=rtol * scale, max_step=max_step)
        if not sol.success:  # pragma: no cover - solver failure is reported, not hidden
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        nfev += sol.nfev
        out.append(sol.y)
    Y = np.moveaxis(np.array(out), 0, 1)  # (states, cases, samples)
    zs, zt, vs, vt, vc, cur = Y[:6]
    tt = t_eval
    zg, vg = road_at(tt - t0)
    v1 = vs - vt
    F = p.k_f * cur
    acc = -(p.k_s * (zs - zt) + cs[:, None] * v1 + F) / p.m_s
    i_cap = cur * np.tanh(cur / i_s)
    energies = {k: Y[6 + idx, :, -1] - Y[6 + idx, :, 0] for idx, k in enumerate(_ENERGY_KEYS)}
    energies["stored_cap"] = 0.5 * cap.capacitance * (vc[:, -1] ** 2 - vc[:, 0] ** 2)
    energies["stored_magnetic"] = 0.5 * L * (cur[:, -1] ** 2 - cur[:, 0] ** 2)
    energies["stored_mech"] = (
        0.5 * p.m_s * (vs[:, -1] ** 2 - vs[:, 0] ** 2)
        + 0.5 * p.m_t * (vt[:, -1] ** 2 - vt[:, 0] ** 2)
        + 0.5 * p.k_s * ((zs[:, -1] - zt[:, -1]) ** 2 - (zs[:, 0] - zt[:, 0]) ** 2)
        + 0.5 * p.k_t * ((zt[:, -1] - zg[:, -1]) ** 2 - (zt[:, 0] - zg[:, 0]) ** 2))
    final = np.vstack([Y[:_N_MECH, :, -1], cur[None, :, -1]])
    return HarvestRun(t=tt, frequency=f, amplitude=Z, c_s=cs, body_acc=acc,
                      tire_load=p.k_t * (zt - zg), cap_voltage=vc + cap.esr * i_cap, v_c=vc,
                      current=i_cap, energies=energies, supercap=cap,
                      solver={"method": "LSODA, smooth bridge law", "rtol": rtol,
                              "nfev": int(nfev), "steps": int(tt.size),
                              "bridge_current_scale": i_s},
                      ratio=float(p.electric_share), stroke_velocity=v1,
                      motor_force=F, tire_velocity=vt - vg, c_t=ct, final_state=final)


def simulate_supercap_road(params: Params, road, supercap: Supercap = Supercap(),
                           dt: float = 1e-3, ct_rule: str = "dominant", policy: str = "warn",
                           window: float = 0.5, progress: bool = False,
                           inductance: float = 0.0) -> dict:
    """One vehicle with the rectifier-supercapacitor load on a road: a list of sine segments
    (state and capacitor carried across them) or one sampled road.

    Returns per-segment summaries over the last ``window`` of each (RMS body acceleration, tire
    load and terminal voltage, mean powers, ``eta`` and the power into the capacitor), the
    summed energy books [J], the harvested energy and the recovery efficiency to the capacitor
    (energy stored / energy from the road), and the time series.

    Parameters
    ----------
    params : Params
        Scalar set (``R_L`` is ignored).
    road : list of SineSegment or SampledRoad
        The road.
    supercap : Supercap
        The load.
    dt : float
        Output sample step [s].
    ct_rule : str
        Tire damping of a sampled road (:func:`regensus.timedomain.resolve_ct`).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    window : float
        Share of each segment's end over which its summaries are taken [1].
    progress : bool
        Show a progress bar.
    inductance : float
        Coil inductance [H].

    Returns
    -------
    dict
        ``segments`` (summaries), ``energy`` [J], ``harvested_energy`` [J],
        ``recovery_efficiency`` [1] and the time series.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5.
    """
    import warnings

    from .limits import AMPLITUDE, FREQUENCY
    from .road import SampledRoad, segment_phases
    from .timedomain import resolve_ct

    p = params
    pieces = [road] if isinstance(road, SampledRoad) else list(road)
    if not pieces:
        raise RegensusInputError("no road segments to simulate")
    phases = [(0.0, 0.0)] if isinstance(road, SampledRoad) else segment_phases(pieces)
    state, t0, segs, runs = None, 0.0, [], []
    totals: dict = {}
    for k, (seg, (phase, jump)) in enumerate(zip(pieces, phases)):
        if isinstance(seg, SampledRoad):
            ct, how = resolve_ct(p, seg, ct_rule, policy)
            # the sampled road drives the run; its dominant frequency and peak only label it
            # (a flat road has neither: the labels are then the ends of the allowed ranges)
            f = min(max(seg.dominant_frequency(), FREQUENCY[0]), FREQUENCY[1])
            Z = min(max(float(np.max(np.abs(seg.z_g))), AMPLITUDE[0]), AMPLITUDE[1])
            T = float(seg.t[-1])
            run = simulate_supercap(p, f, Z, p.c_s, T, supercap,
                                    policy=policy, initial=state, t0=t0, road=seg, c_t=ct,
                                    progress=progress, inductance=inductance)
        else:
            if jump:
                warnings.warn(
                    f"the road jumps by {jump * 1000:.3g} mm at t = {t0:g} s: segment {k + 1}'s "
                    f"amplitude {seg.amplitude * 1000:g} mm does not reach the height the road "
                    "has there", UserWarning, stacklevel=2)
            f, Z, T, how = seg.frequency, seg.amplitude, seg.duration, "law at the segment"
            run = simulate_supercap(p, f, Z, p.c_s, T, supercap, sample_rate=1.0 / dt,
                                    policy=policy, initial=state, t0=t0, progress=progress,
                                    inductance=inductance, phase=phase)
        pw = run.window_powers(window)
        force = run.tire_load + run.c_t[:, None] * run.tire_velocity
        start = int(np.floor((1 - window) * (run.t.size - 1)))
        force_peak = float(np.max(np.abs(force[0, start:])))
        segs.append({"index": k, "tire_force_peak": force_peak,
                     "lift_off": bool(force_peak >= float(p.static_wheel_load)),
                     "frequency": float(f), "amplitude": float(Z), "duration": T,
                     "t_start": t0, "c_t": float(run.c_t[0]), "ct_rule": how,
                     "body_acc_rms": float(run.window_rms(run.body_acc, window)[0]),
                     "tire_load_rms": float(run.window_rms(run.tire_load, window)[0]),
                     "cap_voltage_rms": float(run.window_rms(run.cap_voltage, window)[0]),
                     "cap_voltage_end": float(run.v_c[0, -1]),
                     **{key: float(v[0]) for key, v in pw.items()}})
        for key, v in run.energies.items():
            totals[key] = totals.get(key, 0.0) + float(v[0])
        runs.append(run)
        state, t0 = run.final_state[:, 0], t0 + T
    first = [slice(None)] + [slice(1, None)] * (len(runs) - 1)  # drop repeated boundary samples
    series = {
        "t": np.concatenate([r.t[s] for r, s in zip(runs, first)]),
        "body_acc": np.concatenate([r.body_acc[0, s] for r, s in zip(runs, first)]),
        "tire_load": np.concatenate([r.tire_load[0, s] for r, s in zip(runs, first)]),
        "cap_voltage": np.concatenate([r.cap_voltage[0, s] for r, s in zip(runs, first)]),
        "current": np.concatenate([r.current[0, s] for r, s in zip(runs, first)]),
    }
    harvested = totals["stored_cap"]
    return {"method": runs[0].solver["method"] + ", rectifier + supercapacitor",
            "inductance": float(inductance), "c_s": float(p.c_s),
            "segments": segs, "energy_books": totals, "harvested_energy": harvested,
            "recovery_efficiency_to_capacitor": harvested / totals["e_in"]
            if totals["e_in"] > 0 else float("nan"),
            "supercap": supercap.to_dict(), "series": series}
