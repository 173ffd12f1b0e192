"""The electrical side: the motor as a circuit charging a supercapacitor through a rectifier.

The Appendix's motor: EMF ``e = k_e v`` of its stroke velocity ``v`` (``dz_s - dz_t`` in the
quarter car), coil resistance ``R_m``, force ``k_f i`` on both ends. Here every motor's coil
feeds a full-bridge rectifier (two diodes conduct, each with a forward drop ``V_d``; ``V_d = 0``
is ideal) charging a supercapacitor (capacitance ``C``, series resistance ``ESR``, initial
voltage ``V0``, optional parallel leakage and voltage limit).

The bridge conducts only while ``|e| > v_c + 2 V_d``; the current is then
``(|e| - 2 V_d - v_c) / (R_m + ESR)``. The system is nonlinear and is integrated by SciPy's
``solve_ivp``: without a coil inductance by explicit Runge-Kutta (RK45), which suits it as long as
neither the mechanics nor the circuit (time constant ``C (R_m + ESR)``) is stiff, a condition
checked before the run (:func:`bridge_steps`); with an inductance the current becomes a state,
the bridge gets a smooth law and the stiff system is integrated by LSODA (see ``_inductive``).
The right-hand side is continuous across diode switching (the current is a ``max(0, ...)``), so
the error control locates the switching; the energy books are kept as extra integrated states,
each power integrated with the same error control, so they balance to the solver tolerance:

``mechanical work on the motor = (k_f / k_e) x electrical energy`` and
``electrical energy = coil loss + ESR loss + diode loss + leakage + shunt + stored in C``.

The mechanics are not stated here: they are the model layer's equations with the motors as force
sources (:mod:`regensus.model.loaded`), so the same circuit runs on every vehicle model
(:func:`integrate_bridge`); :func:`simulate_supercap` is the quarter car's batch of sine or
sampled-road cases, :func:`regensus.response.timedomain_vehicle.harvest_sampled` any model on
a road. The mechanical book is
``road = dampers + tires + motors + change of kinetic and elastic energy``.

Many cases (frequencies, amplitudes, dampers) are integrated together as one vectorised system.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.limits import (
    CAPACITANCE,
    DURATION,
    MAX_HARVEST_SAMPLES,
    MAX_ODE_STEPS,
    RESISTANCE,
    VOLTAGE,
    check_budget,
    check_range,
)
from ..model.loaded import LoadedMechanics
from ..model.params import Params

__all__ = [
    "Supercap",
    "HarvestRun",
    "BridgeSolution",
    "integrate_bridge",
    "bridge_steps",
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
    tire_force: np.ndarray = None  #: k_t delta + c_t delta', (cases, samples) [N]
    p_damper: np.ndarray = None  #: power into the hydraulic damper (cases, samples) [W]
    p_tire: np.ndarray = None  #: power into the tire's damping (cases, samples) [W]
    c_t: np.ndarray = None  #: per case [N·s/m]
    final_state: np.ndarray = None  #: (5, cases): z_s, z_t, v_s, v_t, v_c at the end

    ROWS = ("case", "time")
    #: the histories of :meth:`to_xarray`: name -> (unit, long name)
    SERIES = {"body_acc": ("m/s^2", "body acceleration"), "tire_load": ("N", "tire dynamic load"),
              "cap_voltage": ("V", "capacitor terminal voltage v_c + ESR i"),
              "v_c": ("V", "internal capacitor voltage"), "current": ("A", "rectified current"),
              "stroke_velocity": ("m/s", "suspension relative velocity"),
              "motor_force": ("N", "motor force"),
              "tire_velocity": ("m/s", "wheel velocity relative to the road"),
              "tire_force": ("N", "tire dynamic force"),
              "p_damper": ("W", "power into the hydraulic damper"),
              "p_tire": ("W", "power into the tire's damping")}

    def to_xarray(self):
        """The batch as an ``xarray.Dataset`` on ``(case, time)``; the cases' frequency,
        amplitude and damper as coordinates, the energy books per case [J].

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, var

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
        return window_mean(self.t, y, fraction)

    def window_powers(self, fraction=0.5) -> dict:
        """Mean powers over the window [W] and ``eta`` (the paper's: all of the motor's)."""
        out = {"p_cs": self.window_mean(self.p_damper, fraction),
               "p_out": self.window_mean(self.motor_force * self.stroke_velocity, fraction),
               "p_ct": self.window_mean(self.p_tire, fraction),
               "p_cap": self.window_mean(self.cap_voltage * self.current, fraction)}
        out["eta"] = out["p_out"] / (out["p_cs"] + out["p_ct"] + out["p_out"])
        return out


def window_mean(t, y, fraction=0.5):
    """Time mean (trapezoidal) of each case's ``y`` (cases, samples, ...) over the last
    ``fraction`` of the samples ``t`` [s]: the bench's measurement window."""
    k = int(np.floor((1 - fraction) * (t.size - 1)))
    return np.trapezoid(y[:, k:], t[k:], axis=1) / (t[-1] - t[k])


#: each motor's circuit books, in the order they are integrated (per motor)
MOTOR_BOOKS = ("mechanical", "electrical", "coil", "esr", "diodes", "leakage", "shunt")
#: the vehicle's mechanical books: from the road, into the hydraulic dampers, into the tires
VEHICLE_BOOKS = ("e_in", "e_dampers", "e_tires")


@dataclass
class BridgeSolution:
    """The integrated histories of :func:`integrate_bridge`, batched over cases."""

    t: np.ndarray  #: sample times [s]
    q: np.ndarray  #: coordinates (cases, samples, n_dof) [m, rad]
    qd: np.ndarray  #: their rates (cases, samples, n_dof) [m/s, rad/s]
    u: np.ndarray  #: road heights under the wheels (cases, samples, n_in) [m]
    ud: np.ndarray  #: their rates (cases, samples, n_in) [m/s]
    v_c: np.ndarray  #: each motor's internal capacitor voltage (cases, samples, n_motor) [V]
    current: np.ndarray  #: each motor's rectified current (cases, samples, n_motor) [A]
    force: np.ndarray  #: each motor's force along its stroke (cases, samples, n_motor) [N]
    books: dict  #: MOTOR_BOOKS (cases, n_motor) and VEHICLE_BOOKS (cases,) [J]
    #: what each book leaves over [J]: ``mechanical`` (cases,), road - dampers - tires -
    #: motors - stored; per motor ``electrical`` (cases, n_motor), electrical - losses -
    #: stored, and ``conversion``, (k_e / k_f) mechanical - electrical
    residuals: dict
    final_state: np.ndarray  #: q, q', v_c (and coil currents) at the end, (states, cases)
    solver: dict


def _bridge_parts(mech: LoadedMechanics, cap: Supercap):
    R = mech.R_m + cap.esr
    g_leak = 0.0 if cap.leakage is None else 1.0 / cap.leakage
    vmax = np.inf if cap.v_max is None else cap.v_max
    return R, 2 * cap.diode_drop, g_leak, vmax


def integrate_bridge(mech: LoadedMechanics, road_at, cap: Supercap, t0: float,
                     duration: float, t_eval, initial=None, rtol: float = 1e-7,
                     max_step: float = np.inf, inductance: float = 0.0,
                     bar=None) -> BridgeSolution:
    """Integrate a model whose every motor feeds a full-bridge rectifier and supercapacitor.

    The mechanics are the model layer's (:mod:`regensus.model.loaded`); here only the circuit
    is stated. Without an inductance each motor's current is
    ``max(0, k_e |v| - 2 V_d - v_c) / (R_m + ESR)`` and its force ``k_f i`` opposes the stroke
    velocity ``v``; all cases are one system for RK45. With one the coil current is a state
    with the smooth bridge law of :data:`BRIDGE_CURRENT_SCALE`, integrated case by case by
    LSODA. The books are integrated states (see the module docstring).

    Parameters
    ----------
    mech : LoadedMechanics
        The model's equations with the motors as force sources, batched over cases.
    road_at : callable
        ``road_at(t)`` for an array of times [s]: the road heights and velocities under the
        wheels, each (cases, len(t), n_in) [m, m/s].
    cap : Supercap
        Every motor's load.
    t0, duration : float
        Start [s] and length [s] of the run.
    t_eval : array_like
        Output sample times [s].
    initial : array, optional
        Starting ``(q, q', v_c[, i])`` per case, shape (states,) or (states, cases) (default: at
        rest, ``v_c = V0``, no current).
    rtol : float
        Relative tolerance of ``solve_ivp`` [1].
    max_step : float
        Largest step [s].
    inductance : float
        Coil inductance ``L`` [H] of every motor (0: none).
    bar : tqdm, optional
        Progress bar in simulated seconds.

    Returns
    -------
    BridgeSolution

    References
    ----------
    .. [1] J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
       J. Comput. Appl. Math. 6 (1980) 19-26.
    .. [2] L. Petzold, "Automatic selection of methods for solving stiff and nonstiff systems
       of ordinary differential equations", SIAM J. Sci. Stat. Comput. 4 (1983) 136-148.
    """
    n, nm, nc = mech.n_dof, mech.n_motor, mech.cases
    R, vd2, g_leak, vmax = _bridge_parts(mech, cap)
    nb = len(MOTOR_BOOKS) * nm + len(VEHICLE_BOOKS)
    ns = 2 * n + nm  # q, q', v_c
    y0 = np.zeros((ns + nb, nc))
    y0[2 * n:ns] = cap.v0
    i0 = np.zeros((nm, nc))
    if initial is not None:
        init = np.asarray(initial, dtype=float)
        init = init.reshape(init.shape[0], -1)
        y0[:ns] = np.broadcast_to(init[:ns], (ns, nc))
        if init.shape[0] > ns:
            i0 = np.broadcast_to(init[ns:ns + nm], (nm, nc)).copy()
    t_eval = np.asarray(t_eval, dtype=float)
    shown = [t0]

    def tick(t):
        if bar is not None and t - shown[0] > 0.01 * duration:
            bar.update(round(t - shown[0], 3))
            shown[0] = t

    if inductance > 0:
        Y, nfev = _inductive(mech, road_at, cap, inductance, y0, i0, t0, duration, t_eval,
                             max_step, rtol, tick)
        method = {"method": "LSODA, smooth bridge law", "bridge_current_scale":
                  BRIDGE_CURRENT_SCALE}
        cur_raw = Y[ns:ns + nm]  # (nm, cases, samples)
        books_at = ns + nm
    else:
        def rhs(t, y):
            tick(t)
            Yt = y.reshape(ns + nb, nc)
            q, qd, vc = Yt[:n].T, Yt[n:2 * n].T, Yt[2 * n:ns].T
            u, ud = (a[:, 0] for a in road_at(np.array([t])))
            v = mech.stroke_velocity(qd)
            emf = mech.k_e * np.abs(v)
            i = np.maximum(0.0, emf - vd2 - vc) / R
            F = mech.k_f * i * np.sign(v)
            net = i - g_leak * vc
            clamp = (vc >= vmax) & (net > 0)
            acc, p_road, p_damp, p_tire = mech.dynamics(q, qd, u, ud, F)
            return np.concatenate([
                qd.T, acc.T,
                np.where(clamp, 0.0, net / cap.capacitance).T,
                (F * v).T, (emf * i).T, (i * i * mech.R_m).T, (i * i * cap.esr).T,
                (vd2 * i).T, (g_leak * vc * vc).T, np.where(clamp, vc * net, 0.0).T,
                p_road[None], p_damp[None], p_tire[None]]).ravel()

        scale = np.concatenate([np.full((2 * n, nc), 1e-3), np.full((nm, nc), 1e-2),
                                np.full((nb, nc), 1e-3)]).ravel()
        sol = solve_ivp(rhs, (t0, t0 + duration), y0.ravel(), method="RK45", t_eval=t_eval,
                        rtol=rtol, atol=rtol * scale, max_step=max_step)
        if not sol.success:  # pragma: no cover - solver failure is reported, not hidden
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        Y, nfev = sol.y.reshape(ns + nb, nc, -1), int(sol.nfev)
        method = {"method": "solve_ivp RK45"}
        cur_raw, books_at = None, ns
    tt = t_eval
    q, qd = (np.moveaxis(Y[a:a + n], 0, -1) for a in (0, n))  # (cases, samples, n)
    vc = np.moveaxis(Y[2 * n:ns], 0, -1)
    u, ud = road_at(tt)
    v = mech.stroke_velocity(qd)
    if cur_raw is None:
        current = np.maximum(0.0, mech.k_e[:, None] * np.abs(v) - vd2 - vc) / R[:, None]
        force = mech.k_f[:, None] * current * np.sign(v)
    else:
        cur = np.moveaxis(cur_raw, 0, -1)
        current = cur * np.tanh(cur / BRIDGE_CURRENT_SCALE)
        force = mech.k_f[:, None] * cur
    end = Y[books_at:, :, -1] - Y[books_at:, :, 0]
    books = {k: end[j * nm:(j + 1) * nm].T for j, k in enumerate(MOTOR_BOOKS)}
    books.update({k: end[len(MOTOR_BOOKS) * nm + j] for j, k in enumerate(VEHICLE_BOOKS)})
    books["stored"] = 0.5 * cap.capacitance * (vc[:, -1] ** 2 - vc[:, 0] ** 2)
    if cur_raw is not None:
        books["stored_magnetic"] = 0.5 * inductance * (cur[:, -1] ** 2 - cur[:, 0] ** 2)
    books["stored_mechanical"] = mech.stored(q[:, -1], qd[:, -1], u[:, -1]) - \
        mech.stored(q[:, 0], qd[:, 0], u[:, 0])
    b = books
    residuals = {
        "mechanical": b["e_in"] - b["e_dampers"] - b["e_tires"] - b["mechanical"].sum(axis=1)
        - b["stored_mechanical"],
        "electrical": b["electrical"] - sum(b[k] for k in MOTOR_BOOKS[2:]) - b["stored"]
        - b.get("stored_magnetic", 0.0),
        "conversion": b["mechanical"] * mech.k_e / mech.k_f - b["electrical"]}
    final = Y[:books_at, :, -1]
    return BridgeSolution(t=tt, q=q, qd=qd, u=u, ud=ud, v_c=vc, current=current, force=force,
                          books=books, residuals=residuals, final_state=final,
                          solver={**method, "rtol": rtol, "nfev": nfev, "steps": int(tt.size)})


#: current scale of the smooth diode-bridge law used with a coil inductance [A]
BRIDGE_CURRENT_SCALE = 1e-3


def _inductive(mech, road_at, cap, L, y0, i0, t0, duration, t_eval, max_step, rtol, tick):
    """The bridge with a coil inductance, integrated case by case (see
    :func:`integrate_bridge`).

    With an inductance the bridge's switching is a jump in the coil's voltage. The bridge is
    therefore given a smooth law: its input voltage is ``(2 V_d + v_c) tanh(i / i_s) + ESR i``
    with ``i_s`` = :data:`BRIDGE_CURRENT_SCALE`, and the capacitor takes ``i tanh(i / i_s)``
    (``|i|`` once ``|i| >> i_s``). While blocking, the coil carries at most about ``i_s``. The
    law makes the system stiff, so LSODA integrates it; the energy books stay exact, because
    every power is integrated with the same law.
    """
    n, nm, nc = mech.n_dof, mech.n_motor, mech.cases
    _, vd2, g_leak, vmax = _bridge_parts(mech, cap)
    ns = 2 * n + nm
    nb = y0.shape[0] - ns
    i_s = BRIDGE_CURRENT_SCALE
    out, nfev = [], 0
    for j in range(nc):
        mj = mech.case(j)

        def road_j(t, j=j):
            u, ud = road_at(t)
            return u[min(j, u.shape[0] - 1):][:1], ud[min(j, ud.shape[0] - 1):][:1]

        def rhs(t, y, mj=mj, road_j=road_j):
            tick(t)
            q, qd, vc, i = y[None, :n], y[None, n:2 * n], y[None, 2 * n:ns], y[None, ns:ns + nm]
            u, ud = (a[:, 0] for a in road_j(np.array([t])))
            v = mj.stroke_velocity(qd)
            e = mj.k_e * v
            th = np.tanh(i / i_s)
            i_cap = i * th  # the rectified current, >= 0
            F = mj.k_f * i
            net = i_cap - g_leak * vc
            clamp = (vc >= vmax) & (net > 0)
            acc, p_road, p_damp, p_tire = mj.dynamics(q, qd, u, ud, F)
            return np.concatenate([
                qd[0], acc[0],
                np.where(clamp, 0.0, net / cap.capacitance)[0],
                ((e - (vd2 + vc) * th - (mj.R_m + cap.esr) * i) / L)[0],
                (F * v)[0], (e * i)[0], (i * i * mj.R_m)[0], (i * i * cap.esr)[0],
                (vd2 * i_cap)[0], (g_leak * vc * vc)[0], np.where(clamp, vc * net, 0.0)[0],
                p_road, p_damp, p_tire])

        y = np.concatenate([y0[:ns, j], i0[:, j], y0[ns:, j]])
        scale = np.r_[np.full(2 * n, 1e-3), np.full(nm, 1e-2), np.full(nm, 1e-3),
                      np.full(nb, 1e-3)]
        sol = solve_ivp(rhs, (t0, t0 + duration), y, method="LSODA", t_eval=t_eval, rtol=rtol,
                        atol=rtol * scale, max_step=max_step)
        if not sol.success:  # pragma: no cover - solver failure is reported, not hidden
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        nfev += sol.nfev
        out.append(sol.y)
    return np.moveaxis(np.array(out), 0, 1), int(nfev)  # (states, cases, samples)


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
    from ..model import model
    from ..model.loaded import loaded_mechanics
    from ..model.tire import check_frequency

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
        ct = np.asarray(p.tire_damping(f, policy=policy)) * np.ones(n)
        max_step = 0.25 / f.max()

        def road_at(t):  # z_g and dz_g/dt of every case at times t, (cases, times, 1)
            arg = w[:, None] * (t - t0) + ph[:, None]
            return (Z[:, None] * np.sin(arg))[..., None], \
                (Z[:, None] * w[:, None] * np.cos(arg))[..., None]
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
            tt = np.clip(np.asarray(t, dtype=float) - t0, road.t[0], road.t[-1])
            return spline(tt)[None, :, None], velocity(tt)[None, :, None]
    check_budget(float(n) * (duration * sample_rate + 1), MAX_HARVEST_SAMPLES,
                 "output samples (cases x duration x sample rate)",
                 "fewer cases or a shorter duration")
    from ..io.limits import check_inductance

    inductance = check_inductance(inductance)
    # the quarter car of the model layer, one case per (frequency, amplitude, damper)
    mech = loaded_mechanics(model("quarter", params=p.replace(c_s=cs)), c_t=ct, cases=n,
                            policy=policy)
    steps = bridge_steps(mech, supercap, duration, max_step, inductance,
                         frequency=float(f.max()) if road is None
                         else road.content_frequency(), rtol=rtol)
    check_budget(steps, MAX_ODE_STEPS, "integration steps (estimated from the fastest "
                 f"time constant, {1 / max(steps / duration, 1e-300):.2g} s, and the duration)",
                 "shorten the duration, or check the parameters: small masses, a steep tire law "
                 "or a small capacitance make the harvester's equations stiff")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(duration, 3), unit="s", desc=f"supercap bench ({n} points)",
                   leave=False, disable=None,
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total} s")
    t_eval = t0 + np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    if road is not None:
        t_eval = t0 + road.t[road.t <= duration + 1e-12]
    try:
        sol = integrate_bridge(mech, road_at, supercap, t0, duration, t_eval, initial, rtol,
                               max_step, inductance, bar)
    finally:
        if bar is not None:
            bar.close()
    b = sol.books
    energies = {"w_motor": b["mechanical"][:, 0], "e_electric": b["electrical"][:, 0],
                "e_coil": b["coil"][:, 0], "e_esr": b["esr"][:, 0],
                "e_diode": b["diodes"][:, 0], "e_leak": b["leakage"][:, 0],
                "e_shunt": b["shunt"][:, 0], "e_in": b["e_in"], "e_cs": b["e_dampers"],
                "e_ct": b["e_tires"], "stored_cap": b["stored"][:, 0],
                "stored_mech": b["stored_mechanical"]}
    if "stored_magnetic" in b:
        energies["stored_magnetic"] = b["stored_magnetic"][:, 0]
    body = mech.model.dofs.index(mech.model.comfort_dof)  # z_s
    acc = mech.acceleration(sol.q, sol.qd, sol.u, sol.ud, sol.force)[..., body]
    tire_velocity = mech.rate(sol.qd, sol.ud)[..., mech.indices("tire")[0]]
    _, p_damper, p_tire = mech.powers(sol.q, sol.qd, sol.u, sol.ud)
    return HarvestRun(t=sol.t, frequency=f, amplitude=Z, c_s=cs, body_acc=acc,
                      tire_load=mech.tire_load(sol.q, sol.u)[..., 0],
                      cap_voltage=sol.v_c[..., 0] + supercap.esr * sol.current[..., 0],
                      v_c=sol.v_c[..., 0], current=sol.current[..., 0], energies=energies,
                      supercap=supercap, solver=sol.solver, ratio=float(p.electric_share),
                      stroke_velocity=mech.stroke_velocity(sol.qd)[..., 0],
                      motor_force=sol.force[..., 0], tire_velocity=tire_velocity, c_t=ct,
                      tire_force=mech.tire_force(sol.q, sol.qd, sol.u, sol.ud)[..., 0],
                      p_damper=p_damper, p_tire=p_tire,
                      final_state=sol.final_state)


#: stability limit of RK45 on the negative real axis, abs(lambda) h (Hairer-Wanner)
RK45_STABILITY = 3.3


#: RK45's steps per period of the fastest excitation at a relative tolerance rtol:
#: ``8 rtol^(-1/5)`` (its error is fifth order); 200 at 1e-7, against ~160 measured on the bench
STEPS_PER_PERIOD = 8.0


def bridge_steps(mech: LoadedMechanics, supercap: Supercap, duration: float, max_step: float,
                 inductance: float = 0.0, frequency: float = 0.0, rtol: float = 1e-7) -> float:
    """Estimated integration steps of :func:`integrate_bridge`: the larger of the accuracy
    steps (``duration`` times the larger of ``1 / max_step`` and ``8 rtol^(-1/5)`` steps per
    period of the highest ``frequency``) and, for the explicit RK45, the stability steps
    ``duration |lambda_max| / 3.3`` of the fastest mode of the mechanics (every motor
    conducting into its capacitor's ESR) or of a circuit (``1 / (C (R_m + ESR))``, leakage
    included).

    Parameters
    ----------
    mech : LoadedMechanics
        The model's mechanics, batched over the run's cases.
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
    accuracy = duration * max(1.0 / max_step,
                              frequency * STEPS_PER_PERIOD * rtol ** -0.2)
    if inductance > 0:
        return accuracy
    R, _, g_leak, _ = _bridge_parts(mech, supercap)
    lam_mech = mech.fastest_rate(R)
    lam_el = float(np.max((1.0 / R + g_leak) / supercap.capacitance))
    return max(accuracy, duration * max(lam_mech, lam_el) / RK45_STABILITY)


def estimate_steps(params: Params, c_s: float, c_t: float, supercap: Supercap, duration: float,
                   max_step: float, inductance: float = 0.0, frequency: float = 0.0,
                   rtol: float = 1e-7) -> float:
    """Estimated integration steps of a quarter-car harvester run (:func:`bridge_steps` of the
    quarter car with damper ``c_s`` and tire damping ``c_t``).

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
        Coil inductance [H].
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
       Springer (1996), sec. IV.2.
    """
    from ..model import model
    from ..model.loaded import loaded_mechanics

    mech = loaded_mechanics(model("quarter", params=params.replace(c_s=c_s)), c_t=c_t)
    return bridge_steps(mech, supercap, duration, max_step, inductance, frequency, rtol)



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
        Tire damping of a sampled road (:func:`regensus.response.timedomain.resolve_ct`).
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

    from ..io.limits import AMPLITUDE, FREQUENCY
    from ..roads.signals import SampledRoad, segment_phases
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
        force = run.tire_force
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
