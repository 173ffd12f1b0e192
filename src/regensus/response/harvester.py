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
(:func:`integrate_bridge`): :func:`harvest` is any model on a road
(``regensus.simulate(..., load=Supercap(...))``), :func:`regensus.response.bench.bench` any
model on the bench's rig. The mechanical book is
``road = dampers + tires + motors + change of kinetic and elastic energy``.

Many cases (frequencies, amplitudes, dampers) are integrated together as one vectorised system.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..io.errors import RegensusInputError
from ..io.limits import (
    CAPACITANCE,
    MAX_HARVEST_SAMPLES,
    MAX_ODE_STEPS,
    RESISTANCE,
    VOLTAGE,
    check_budget,
    check_range,
)
from ..model.loaded import LoadedMechanics

__all__ = [
    "Supercap",
    "BridgeSolution",
    "integrate_bridge",
    "bridge_steps",
    "harvest",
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


def _compiled_rhs(mech: LoadedMechanics, road_at, cap: Supercap, tick):
    """The right-hand side without an inductance: the bridge law on the loaded mechanics,
    compiled (:func:`regensus.response.bridge_compiled.bridge_rhs`)."""
    from .bridge_compiled import bridge_rhs

    R, vd2, g_leak, vmax = _bridge_parts(mech, cap)
    nc, nm, E = mech.cases, mech.n_motor, mech.G.shape[1]
    W, damper, tire, _ = mech._kernel

    def per_case(a, shape):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(a, float), shape))

    args = (np.ascontiguousarray(W), per_case(mech.G_m, (nc, nm, mech.n_dof)),
            per_case(mech.k, (nc, E)), per_case(mech.c, (nc, E)), per_case(damper, (E,)),
            per_case(tire, (E,)), per_case(mech.H, mech.H.shape), per_case(mech.k_e, (nc, nm)),
            per_case(mech.k_f, (nc, nm)), per_case(mech.R_m, (nc, nm)), per_case(R, (nc, nm)),
            float(cap.esr), float(vd2), float(g_leak), float(vmax), float(cap.capacitance))

    def rhs(t, y):
        tick(t)
        u, ud = (np.ascontiguousarray(a[:, 0]) for a in road_at(np.array([t])))
        out = np.empty_like(y)
        bridge_rhs(y, u, ud, *args, out)
        return out

    return rhs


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
        rhs = _compiled_rhs(mech, road_at, cap, tick)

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


#: stability limit of RK45 on the negative real axis, abs(lambda) h (Hairer-Wanner)
RK45_STABILITY = 3.3


#: RK45's steps per period of the fastest excitation at a relative tolerance rtol:
#: ``8 rtol^(-1/5)`` (its error is fifth order); 200 at 1e-7, against ~160 measured on the bench
STEPS_PER_PERIOD = 8.0


def bridge_steps(mech: LoadedMechanics, supercap: Supercap, duration: float, max_step: float,
                 inductance: float = 0.0, frequency: float = 0.0, rtol: float = 1e-7,
                 fastest: float | None = None) -> float:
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
    fastest : float, optional
        The mechanics' fastest ``|lambda|`` [1/s] where it is not the linear mechanics' (a
        model with nonlinear elements: their stiffest segments).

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
    lam_mech = mech.fastest_rate(R) if fastest is None else fastest
    lam_el = float(np.max((1.0 / R + g_leak) / supercap.capacitance))
    return max(accuracy, duration * max(lam_mech, lam_el) / RK45_STABILITY)


def harvest(model, roads, cap: Supercap, *, inductance: float = 0.0, ct_at="dominant",
            window: float = 0.5, rtol: float = 1e-7, policy: str = "warn",
            progress: bool = False):
    """Any model with a rectifier and supercapacitor behind every motor, on a road
    (``regensus.simulate(model, road, load=Supercap(...))``).

    Each sine segment holds the tire law at its own frequency and is integrated from the state
    the previous one left (the capacitors' charge included); a sampled road holds the law by the
    rule ``ct_at`` and reaches the integrator through a cubic spline of each wheel's samples
    (SciPy ``CubicSpline``), whose derivative is the road's velocity.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters; each motor's ``R_L`` is ignored (its load is the bridge).
    roads : regensus.response.timedomain.roads.WheelRoads
        The road under every wheel.
    cap : Supercap
        Each motor's capacitor.
    inductance : float
        Every motor's coil inductance [H] (0: none); with one the coil currents are states and
        the bridge has the smooth law of :func:`integrate_bridge`.
    ct_at : str or float
        The tires' damping on a sampled road
        (:func:`regensus.response.timedomain.roads.check_ct_rule`).
    window : float
        Share of each segment's end its figures are taken over [1].
    rtol : float
        Relative tolerance of ``solve_ivp`` [1].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    progress : bool
        A progress bar (simulated seconds) on stderr.

    Returns
    -------
    regensus.response.timedomain.Simulation
        With the capacitors' voltages, the rectified currents and the motors' forces; the books
        (``energy``): the road's ``e_in``, the dampers' ``e_cs``, the tires' ``e_ct``, the
        motors' ``e_out`` (each motor's own under its name), ``stored_change`` (kinetic and
        elastic), and per circuit ``e_electric`` = ``e_coil`` + ``e_esr`` + ``e_diode`` +
        ``e_leak`` + ``e_shunt`` + ``stored_cap`` (+ ``stored_magnetic``), with the residuals.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench with the supercapacitor).
    .. [2] J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
       J. Comput. Appl. Math. 6 (1980) 19-26.
    """
    from ..model.loaded import loaded_mechanics
    from .timedomain.result import Simulation
    from .timedomain.roads import ct_rule
    from .timedomain.summary import segment_figures

    motors = model.motors()
    if not motors:
        raise RegensusInputError(f"model {model.name!r} has no motor to harvest with")
    check_budget(float(roads.t.size) * len(motors), MAX_HARVEST_SAMPLES,
                 "output samples (samples x motors)", "a shorter road or a larger dt")
    if roads.kind == "sampled":
        from scipy.interpolate import CubicSpline

        f, c_t, how = ct_rule(model, roads, ct_at, policy)
        spline = CubicSpline(roads.t, roads.u, axis=0)
        velocity = spline.derivative()

        def road_at(times):  # (1 case, times, inputs)
            return spline(times)[None], velocity(times)[None]

        spans = [(0, roads.t.size - 1, f, c_t, how, 2 * roads.dt, roads.content_frequency())]
    else:
        def road_at(times):
            u, ud = roads.at(times)
            return u[None], ud[None]

        spans = [(int(roads.edges[i]), int(roads.edges[i + 1]), s.frequency, None,
                  "law at the segment", 0.25 / s.frequency, s.frequency)
                 for i, s in enumerate(roads.segments)]
    mechs = [loaded_mechanics(model, frequency=f if c_t is None else None, c_t=c_t,
                              policy=policy) for _, _, f, c_t, *_ in spans]
    for mech, (lo, hi, _, _, _, max_step, content) in zip(mechs, spans):
        steps = bridge_steps(mech, cap, float(roads.t[hi] - roads.t[lo]), max_step,
                             inductance, frequency=content, rtol=rtol)
        check_budget(steps, MAX_ODE_STEPS, "integration steps (estimated from the fastest "
                     "time constant and the duration)",
                     "shorten the road, or check the parameters: small masses, a steep tire "
                     "law or a small capacitance make the harvester's equations stiff")
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(roads.duration, 3), unit="s", leave=False, disable=None,
                   desc=f"{model.name} with supercapacitors",
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total} s")
    sols, state = [], None
    try:
        for mech, (lo, hi, _, _, _, max_step, _) in zip(mechs, spans):
            t0, t1 = float(roads.t[lo]), float(roads.t[hi])
            sol = integrate_bridge(mech, road_at, cap, t0, t1 - t0, roads.t[lo:hi + 1],
                                   state, rtol, max_step, inductance, bar)
            sols.append(sol)
            state = sol.final_state[:, 0]
    finally:
        if bar is not None:
            bar.close()

    def joined(attr):
        parts = [getattr(s, attr)[0] for s in sols]
        return np.concatenate([a[:-1] for a in parts[:-1]] + [parts[-1]])

    energy = _harvest_books(model, sols)
    ct = np.concatenate([np.full(hi - lo + (1 if i == len(spans) - 1 else 0),
                                 float(mech.c[0, mech.indices("tire")[0]]))
                         for i, (mech, (lo, hi, *_)) in enumerate(zip(mechs, spans))])
    current, v_c = joined("current"), joined("v_c")
    sim = Simulation(model=model, t=roads.t, q=joined("q"), q_dot=joined("qd"), u=joined("u"),
                     u_dot=joined("ud"), c_t=ct, energy=energy,
                     method=sols[0].solver["method"] + ", rectifier + supercapacitor",
                     current=current, inductance=float(inductance),
                     motor_force=joined("force"), load=cap, v_c=v_c,
                     cap_voltage=v_c + cap.esr * current, speed=roads.speed,
                     solver={**sols[0].solver, "nfev": sum(s.solver["nfev"] for s in sols)})
    segs = []
    for i, (lo, hi, _, _, how, _, _) in enumerate(spans):
        t0, t1 = float(roads.t[lo]), float(roads.t[hi])
        s = {"index": i, "t_start": t0, "t_end": t1, "duration": t1 - t0,
             "c_t": float(ct[lo]), "ct_rule": how, "inductance": float(inductance)}
        if roads.kind == "segments":
            s.update(frequency=roads.segments[i].frequency,
                     amplitude=roads.segments[i].amplitude)
        else:
            s.update(frequency=roads.dominant_frequency(),
                     amplitude=float(np.max(np.abs(roads.u[:, 0]))))
        s.update(segment_figures(sim, t0, t1, fraction=window))
        segs.append(s)
    sim.segments = segs
    return sim


def _harvest_books(model, sols) -> dict:
    """The books of the runs of :func:`harvest`, summed over its segments."""
    def total(book, j=None):
        return float(sum(np.sum(s.books[book][0] if j is None else s.books[book][0, j])
                         for s in sols))

    def residual(book):
        return float(sum(np.sum(s.residuals[book][0]) for s in sols))

    energy = {e.name: total("mechanical", j) for j, e in enumerate(model.motors())}
    energy.update(e_in=total("e_in"), e_cs=total("e_dampers"), e_ct=total("e_tires"),
                  e_out=total("mechanical"), stored_change=total("stored_mechanical"),
                  e_electric=total("electrical"), e_coil=total("coil"), e_esr=total("esr"),
                  e_diode=total("diodes"), e_leak=total("leakage"), e_shunt=total("shunt"),
                  stored_cap=total("stored"))
    if "stored_magnetic" in sols[0].books:
        energy["stored_magnetic"] = total("stored_magnetic")
    energy["balance_residual"] = residual("mechanical")
    energy["electrical_residual"] = residual("electrical")
    energy["conversion_residual"] = residual("conversion")
    return energy
