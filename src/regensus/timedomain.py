"""Time-domain simulation of Eq. (2.2) (Fig. 5), for a fixed tire damping per piece of road.

The model is linear for a fixed ``c_t``, so it is integrated exactly rather than by a generic
ODE solver:

- a **sine segment** is solved in closed form: the steady harmonic (the frequency-domain
  amplitudes) plus the free response ``exp(A t)`` of the state's deviation from it, with the
  segment's own ``c_t(f)``; there is no discretisation error at any step, and the state carries
  across segment boundaries (the transients are real);
- a **sampled signal** (sweep, bump, user CSV) is discretised with a first-order hold: ``z_g``
  linear within each step, which the augmented matrix exponential integrates exactly; the error
  is that of the interpolation, O(dt^2) (tested). ``c_t`` is one value for the whole signal,
  chosen by a stated rule (``ct_rule``): the law at the signal's dominant frequency (default),
  at a given frequency, or a given value;
- a **multi-sine** is solved exactly by superposition, line by line, each with its own ``c_t``.

The recursion ``x[k+1] = Phi x[k] + G u[k]`` is run in modal coordinates, one first-order
complex filter per mode (``scipy.signal.lfilter``), so long signals cost C loops, not Python.
The motor is the paper's equivalent damper ``c_eq`` or, with a coil inductance, a current state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter

from .errors import RegensusInputError
from .params import Params
from .road import MIN_SAMPLES_PER_PERIOD, SampledRoad, SineSegment
from .tire import tire_damping


@dataclass(frozen=True)
class LinearModel:
    """State space ``dx/dt = A x + B [z_g, dz_g/dt]`` of Eq. (2.2) for one ``c_t``.

    State ``[z_s, z_t, v_s, v_t]`` (and the coil current ``i`` [A] with an inductance).
    """

    A: np.ndarray
    B: np.ndarray
    params: Params
    c_t: float  #: [N·s/m]
    inductance: float = 0.0  #: coil inductance [H]; 0: the motor is the damper c_eq


def linear_model(params: Params, c_t: float, inductance: float = 0.0) -> LinearModel:
    """Build the state space for a scalar parameter set and a tire damping ``c_t`` [N·s/m]."""
    p = params
    if not p.is_scalar():
        raise RegensusInputError("the time-domain simulation takes a scalar parameter set")
    if not (np.isfinite(inductance) and inductance >= 0):
        raise RegensusInputError(f"inductance = {inductance:g} H must be >= 0")
    ms, mt, ks, kt = p.m_s, p.m_t, p.k_s, p.k_t
    if inductance == 0:
        c = p.c_s + p.c_eq
        A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                      [-ks / ms, ks / ms, -c / ms, c / ms],
                      [ks / mt, -(ks + kt) / mt, c / mt, -(c + c_t) / mt]], dtype=float)
        B = np.array([[0, 0], [0, 0], [0, 0], [kt / mt, c_t / mt]], dtype=float)
    else:
        c, kf, ke, R, L = p.c_s, p.k_f, p.k_e, p.R_m + p.R_L, inductance
        A = np.array([[0, 0, 1, 0, 0], [0, 0, 0, 1, 0],
                      [-ks / ms, ks / ms, -c / ms, c / ms, -kf / ms],
                      [ks / mt, -(ks + kt) / mt, c / mt, -(c + c_t) / mt, kf / mt],
                      [0, 0, ke / L, -ke / L, -R / L]], dtype=float)
        B = np.array([[0, 0], [0, 0], [0, 0], [kt / mt, c_t / mt], [0, 0]], dtype=float)
    return LinearModel(A=A, B=B, params=p, c_t=float(c_t), inductance=float(inductance))


def slowest_decay(model: LinearModel) -> float:
    """Decay rate of the slowest mode, ``-max Re(lambda)`` [1/s]."""
    return float(-np.max(np.linalg.eigvals(model.A).real))


def _modal_recursion(Phi, x0, w):
    """``x[k+1] = Phi x[k] + w[k]`` for all k, returned as ``x[0..n]`` (shape (n+1, d))."""
    lam, V = np.linalg.eig(Phi)
    if np.linalg.cond(V) > 1e8:  # (nearly) defective: plain loop, still exact
        x = np.empty((w.shape[0] + 1, Phi.shape[0]))
        x[0] = x0
        for k in range(w.shape[0]):
            x[k + 1] = Phi @ x[k] + w[k]
        return x
    Vinv = np.linalg.inv(V)
    q0 = Vinv @ x0
    g = w @ Vinv.T  # modal inputs, (n, d)
    q = np.empty((w.shape[0] + 1, lam.size), dtype=complex)
    q[0] = q0
    for i, l in enumerate(lam):
        # q[k+1] = l q[k] + g[k]: y[n] = q[n+1], y[n] - l y[n-1] = g[n], y[-1] = q0
        q[1:, i] = lfilter([1.0], [1.0, -l], g[:, i], zi=[l * q0[i]])[0]
    return (q @ V.T).real


@dataclass
class Simulation:
    """A time history and its summaries.

    Arrays share the time axis ``t`` [s]. Powers are instantaneous [W]: ``p_cs`` damper,
    ``p_ct`` tire damping, ``p_out`` motor (mechanical), ``p_in`` from the road.
    """

    t: np.ndarray
    z_g: np.ndarray
    z_s: np.ndarray
    z_t: np.ndarray
    v_s: np.ndarray
    v_t: np.ndarray
    v_g: np.ndarray
    body_acc: np.ndarray
    c_t: np.ndarray  #: tire damping in force at each sample [N·s/m]
    params: Params
    current: np.ndarray | None = None  #: coil current [A] (with inductance)
    inductance: float = 0.0  #: coil inductance [H]
    segments: list = field(default_factory=list)
    method: str = ""
    #: with a first-order hold, dz_g/dt is constant within each step: its value per step [m/s]
    v_g_step: np.ndarray | None = None

    @property
    def stroke(self):
        """Suspension stroke ``z_s - z_t`` [m]."""
        return self.z_s - self.z_t

    @property
    def stroke_velocity(self):
        """``dz_s/dt - dz_t/dt`` [m/s]."""
        return self.v_s - self.v_t

    @property
    def tire_load(self):
        """Tire dynamic load ``k_t (z_t - z_g)`` [N]."""
        return self.params.k_t * (self.z_t - self.z_g)

    @property
    def p_cs(self):
        return self.params.c_s * self.stroke_velocity ** 2

    @property
    def p_out(self):
        if self.current is not None:
            return self.params.k_f * self.current * self.stroke_velocity
        return self.params.c_eq * self.stroke_velocity ** 2

    @property
    def p_ct(self):
        return self.c_t * (self.v_t - self.v_g) ** 2

    @property
    def p_in(self):
        p = self.params
        force = p.k_t * (self.z_g - self.z_t) + self.c_t * (self.v_g - self.v_t)
        return force * self.v_g

    @property
    def stored_energy(self):
        """Kinetic + elastic energy (+ magnetic with an inductance) [J]."""
        p = self.params
        e = (0.5 * p.m_s * self.v_s ** 2 + 0.5 * p.m_t * self.v_t ** 2
             + 0.5 * p.k_s * self.stroke ** 2 + 0.5 * p.k_t * (self.z_t - self.z_g) ** 2)
        if self.current is not None:
            e = e + 0.5 * self.inductance * self.current ** 2
        return e

    def energy_totals(self) -> dict:
        """Energies over the run [J] (trapezoidal rule) and the balance residual.

        With a first-order hold the road velocity is constant within each step, so the terms
        that contain it are integrated step by step with that value (second-order accurate).
        """
        def integral(y):
            return float(np.trapezoid(y, self.t))

        e = self.stored_energy
        if self.v_g_step is None:
            e_in, e_ct = integral(self.p_in), integral(self.p_ct)
        else:
            s = self.v_g_step
            dt = np.diff(self.t)
            p = self.params
            ct = self.c_t[:-1]

            def step_mean(f):  # trapezoid of f(k) and f(k+1), both evaluated with the step's s
                return 0.5 * (f(slice(None, -1)) + f(slice(1, None)))

            force = step_mean(lambda sl: p.k_t * (self.z_g[sl] - self.z_t[sl])
                              + ct * (s - self.v_t[sl]))
            e_in = float(np.sum(force * s * dt))
            e_ct = float(np.sum(ct * step_mean(lambda sl: (s - self.v_t[sl]) ** 2) * dt))
        out = {"e_in": e_in, "e_cs": integral(self.p_cs), "e_ct": e_ct,
               "e_out": integral(self.p_out), "stored_change": float(e[-1] - e[0])}
        out["balance_residual"] = out["e_in"] - out["e_cs"] - out["e_ct"] - out["e_out"] - \
            out["stored_change"]
        return out


def _rms_window(t, y, ta, tb):
    """RMS of ``y(t)`` over ``[ta, tb]`` by the trapezoidal rule, the window's ends interpolated."""
    inside = (t > ta) & (t < tb)
    tt = np.concatenate([[ta], t[inside], [tb]])
    yy = np.concatenate([[np.interp(ta, t, y)], y[inside], [np.interp(tb, t, y)]])
    return float(np.sqrt(np.trapezoid(yy ** 2, tt) / (tb - ta)))


SETTLE_DECAY = 12.0  #: transients are taken as gone after exp(-12) ~ 6e-6 of their size


def summarise_segment(sim: Simulation, t0, t1, frequency=None, model=None) -> dict:
    """Steady-state summaries of ``[t0, t1]``: RMS over whole periods after the transients."""
    settle = SETTLE_DECAY / slowest_decay(model) if model is not None else 0.0
    start = t0 + min(settle, 0.5 * (t1 - t0))
    if frequency:
        periods = np.floor((t1 - start) * frequency)
        if periods < 1:
            start, periods = t0, max(1.0, np.floor((t1 - t0) * frequency))
        ta, tb = t1 - periods / frequency, t1
    else:
        ta, tb = start, t1
    rms = {k: _rms_window(sim.t, getattr(sim, k), ta, tb)
           for k in ("body_acc", "tire_load", "stroke", "stroke_velocity")}
    mean = {}
    for k in ("p_cs", "p_ct", "p_out", "p_in"):
        inside = (sim.t >= ta) & (sim.t <= tb)
        tt, yy = sim.t[inside], getattr(sim, k)[inside]
        mean[k] = float(np.trapezoid(yy, tt) / (tt[-1] - tt[0])) if tt.size > 1 else float("nan")
    total = mean["p_cs"] + mean["p_ct"] + mean["p_out"]
    p = sim.params
    if sim.current is not None:  # the load's share of the coil current's Joule heat
        inside = (sim.t >= ta) & (sim.t <= tb)
        tt = sim.t[inside]
        mean["p_load"] = float(np.trapezoid(p.R_L * sim.current[inside] ** 2, tt)
                               / (tt[-1] - tt[0]))
    else:
        mean["p_load"] = mean["p_out"] * p.electric_share * p.load_share
    mean["load_recovery"] = mean["p_load"] / mean["p_in"] if mean["p_in"] > 0 else float("nan")
    return {"window_s": [float(ta), float(tb)], "settled": bool(ta - t0 >= settle),
            "body_acc_rms": rms["body_acc"], "tire_load_rms": rms["tire_load"],
            "stroke_rms": rms["stroke"], "stroke_velocity_rms": rms["stroke_velocity"],
            **mean, "eta": mean["p_out"] / total if total > 0 else float("nan")}


def simulate_segments(params: Params, segments: list[SineSegment], dt: float = 1e-3,
                      inductance: float = 0.0, policy: str = "warn",
                      x0=None) -> Simulation:
    """Exact response to a sequence of sine segments, each with its own ``c_t(f)``.

    Parameters
    ----------
    params : Params
        Scalar set.
    segments : list of SineSegment
        Consecutive segments; the road restarts at zero phase in each (continuous in height).
    dt : float
        Output sample step [s]; at least 20 samples per period of every segment.
    inductance : float
        Coil inductance [H] (0: the paper's motor as the damper ``c_eq``).
    x0 : array, optional
        Initial state (default: at rest).
    """
    if not segments:
        raise RegensusInputError("no road segments to simulate")
    fmax = max(s.frequency for s in segments)
    if not (np.isfinite(dt) and dt > 0) or dt > 1.0 / (MIN_SAMPLES_PER_PERIOD * fmax):
        raise RegensusInputError(
            f"dt = {dt:g} s: must be > 0 and <= {1.0 / (MIN_SAMPLES_PER_PERIOD * fmax):.3g} s "
            f"({MIN_SAMPLES_PER_PERIOD} samples per period at {fmax:g} Hz)")
    p = params
    n_state = 4 if inductance == 0 else 5
    x = np.zeros(n_state) if x0 is None else np.asarray(x0, dtype=float)
    pieces, summaries, t_start = [], [], 0.0
    from .harmonic import harmonic_response

    for k, seg in enumerate(segments):
        n = int(round(seg.duration / dt))
        if abs(n * dt - seg.duration) > 1e-9 * seg.duration:
            raise RegensusInputError(
                f"segment {k + 1}: duration {seg.duration:g} s is not a whole number of "
                f"steps dt = {dt:g} s")
        c_t = float(tire_damping(seg.frequency, p.alpha, p.beta, p.f_min, p.f_max,
                                 policy=policy))
        model = linear_model(p, c_t, inductance)
        tau = np.arange(n + 1) * dt
        w = 2 * np.pi * seg.frequency
        # the steady harmonic: state phasor X with x_p(t) = Im{X e^{j w t}} for z_g = Z sin(wt)
        M = model.A - 1j * w * np.eye(n_state)
        X = np.linalg.solve(-M, model.B @ np.array([seg.amplitude, 1j * w * seg.amplitude]))
        xp = (X[None, :] * np.exp(1j * w * tau)[:, None]).imag
        lam, V = np.linalg.eig(model.A)
        c = np.linalg.solve(V, x - xp[0])
        xh = ((np.exp(np.outer(tau, lam)) * c) @ V.T).real  # sum_k V[:, k] e^(lam_k t) c_k
        xs = xp + xh
        zg = seg.amplitude * np.sin(w * tau)
        vg = seg.amplitude * w * np.cos(w * tau)
        part = dict(t=t_start + tau, x=xs, z_g=zg, v_g=vg, c_t=np.full(n + 1, c_t))
        pieces.append(part if k == 0 else {key: v[1:] for key, v in part.items()})
        summaries.append(dict(index=k, frequency=seg.frequency, amplitude=seg.amplitude,
                              duration=seg.duration, t_start=t_start,
                              t_end=t_start + seg.duration, c_t=c_t, inductance=inductance,
                              model=model))
        x = xs[-1]
        t_start += seg.duration
    sim = _assemble(p, pieces, inductance, "exact (harmonic + free response per segment)")
    for s in summaries:
        model = s.pop("model")
        s.update(summarise_segment(sim, s["t_start"], s["t_end"], s["frequency"], model))
        harm = harmonic_response(p, s["frequency"], s["amplitude"], policy="clamp")
        s["harmonic_body_acc_rms"] = float(harm.body_acc_rms)
        s["harmonic_tire_load_rms"] = float(harm.tire_load_rms)
        s["harmonic_eta"] = float(harm.eta)
    sim.segments = summaries
    return sim


def _assemble(p, pieces, inductance, method) -> Simulation:
    t = np.concatenate([q["t"] for q in pieces])
    x = np.concatenate([q["x"] for q in pieces])
    zg = np.concatenate([q["z_g"] for q in pieces])
    vg = np.concatenate([q["v_g"] for q in pieces])
    ct = np.concatenate([q["c_t"] for q in pieces])
    zs, zt, vs, vt = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
    cur = x[:, 4] if inductance > 0 else None
    if inductance > 0:
        acc = (-p.k_s * (zs - zt) - p.c_s * (vs - vt) - p.k_f * cur) / p.m_s
    else:
        acc = (-p.k_s * (zs - zt) - (p.c_s + p.c_eq) * (vs - vt)) / p.m_s
    return Simulation(t=t, z_g=zg, z_s=zs, z_t=zt, v_s=vs, v_t=vt, v_g=vg, body_acc=acc,
                      c_t=ct, params=p, current=cur, inductance=float(inductance),
                      method=method)


def resolve_ct(params: Params, road: SampledRoad, rule: str = "dominant", policy="warn"):
    """``c_t`` [N·s/m] for a sampled road, by the rule: ``dominant`` (the law at the signal's
    dominant frequency), ``frequency:F`` (the law at F Hz) or ``value:C`` (C N·s/m)."""
    p = params
    if rule == "dominant":
        f = road.dominant_frequency()
        if f <= 0:
            raise RegensusInputError("ct rule 'dominant': the road has no oscillating content")
        return float(tire_damping(f, p.alpha, p.beta, p.f_min, p.f_max, policy=policy)), \
            f"law at the dominant frequency {f:.4g} Hz"
    kind, _, val = rule.partition(":")
    try:
        v = float(val)
    except ValueError:
        v = float("nan")
    if kind in ("frequency", "value") and np.isfinite(v) and v >= (0 if kind == "value" else 1e-12):
        if kind == "frequency":
            return float(tire_damping(v, p.alpha, p.beta, p.f_min, p.f_max, policy=policy)), \
                f"law at {v:g} Hz"
        return v, f"fixed {v:g} N·s/m"
    raise RegensusInputError(
        f"ct rule {rule!r}: use dominant, frequency:F (Hz, > 0) or value:C (N·s/m, >= 0)")


def simulate_signal(params: Params, road: SampledRoad, ct_rule: str = "dominant",
                    inductance: float = 0.0, policy: str = "warn", x0=None) -> Simulation:
    """Response to a sampled road by first-order-hold discretisation (see module docstring)."""
    p = params
    c_t, how = resolve_ct(p, road, ct_rule, policy)
    model = linear_model(p, c_t, inductance)
    n_state = model.A.shape[0]
    dt = road.dt
    # augmented state [x, z_g, s] with dz_g/dt = s constant over the step
    Aa = np.zeros((n_state + 2, n_state + 2))
    Aa[:n_state, :n_state] = model.A
    Aa[:n_state, n_state:] = model.B
    Aa[n_state, n_state + 1] = 1.0
    E = expm(Aa * dt)
    Phi, G = E[:n_state, :n_state], E[:n_state, n_state:]
    z = road.z_g
    s = np.diff(z) / dt
    w = np.column_stack([z[:-1], s]) @ G.T
    x_init = np.zeros(n_state) if x0 is None else np.asarray(x0, dtype=float)
    x = _modal_recursion(Phi, x_init, w)
    # dz_g/dt at the samples: the slope of the step that ends there (first: of the first step)
    vg = np.concatenate([[s[0]], s])
    sim = _assemble(p, [dict(t=road.t, x=x, z_g=z, v_g=vg, c_t=np.full(z.size, c_t))],
                    inductance, f"first-order hold, c_t {how}")
    sim.v_g_step = s
    seg = dict(index=0, frequency=road.dominant_frequency(), amplitude=float(np.max(np.abs(z))),
               duration=float(road.t[-1]), t_start=0.0, t_end=float(road.t[-1]), c_t=c_t,
               inductance=inductance, ct_rule=how)
    seg.update(summarise_segment(sim, 0.0, float(road.t[-1]), None, model))
    sim.segments = [seg]
    return sim


def multisine_response(params: Params, frequency, amplitude, phase, t, policy="warn",
                       chunk: int = 200000) -> dict:
    """Exact steady response to ``z_g = sum_i Z_i sin(2 pi f_i t + phi_i)``, line by line.

    Each line has its own ``c_t(f_i)`` (the reason the paper set random roads aside, READING.md
    item 7). Returns ``z_g, z_s, z_t, body_acc, tire_load, stroke, stroke_velocity`` [SI] and the
    instantaneous ``p_cs, p_ct, p_out, p_in`` [W] on the times ``t`` [s]; ``p_ct`` is the tire
    damping force (each line with its own ``c_t``) times the tire's velocity, whose time mean is
    the sum of the lines' dissipations.
    """
    from .harmonic import harmonic_response

    f = np.atleast_1d(np.asarray(frequency, dtype=float))
    Z = np.broadcast_to(np.asarray(amplitude, dtype=float), f.shape)
    ph = np.broadcast_to(np.asarray(phase, dtype=float), f.shape)
    t = np.asarray(t, dtype=float)
    r = harmonic_response(params, f, 1.0, policy=policy)
    zs_h, zt_h = r.complex_amplitudes()  # per metre of road, relative to e^{jwt}
    w = 2 * np.pi * f
    ct = np.broadcast_to(r.c_t, f.shape)
    # complex amplitude of each line relative to e^{j w t}: road Z e^{j phi} / j
    road = Z * np.exp(1j * ph) / 1j
    acc = np.zeros(t.size)
    series = {k: np.zeros(t.size) for k in ("z_g", "z_s", "z_t", "v_g", "v_s", "v_t")}
    per_line = {"z_g": road, "z_s": road * zs_h, "z_t": road * zt_h}
    per_line.update({"v_g": 1j * w * per_line["z_g"], "v_s": 1j * w * per_line["z_s"],
                     "v_t": 1j * w * per_line["z_t"]})
    step = max(1, chunk // max(1, f.size))
    for a in range(0, t.size, step):
        e = np.exp(1j * np.outer(t[a:a + step], w))
        for k, amp in per_line.items():
            series[k][a:a + step] = (e @ amp).real
        acc[a:a + step] = (e @ (-(w ** 2) * per_line["z_s"])).real
        # tire damping force differs per line: sum c_t,i (v_g,i - v_t,i)
    ct_force = np.zeros(t.size)
    rel = ct * (per_line["v_g"] - per_line["v_t"])
    for a in range(0, t.size, step):
        ct_force[a:a + step] = (np.exp(1j * np.outer(t[a:a + step], w)) @ rel).real
    p = params
    stroke_v = series["v_s"] - series["v_t"]
    tire_force = p.k_t * (series["z_g"] - series["z_t"]) + ct_force
    return {
        "t": t, "z_g": series["z_g"], "z_s": series["z_s"], "z_t": series["z_t"],
        "body_acc": acc, "tire_load": p.k_t * (series["z_t"] - series["z_g"]),
        "stroke": series["z_s"] - series["z_t"], "stroke_velocity": stroke_v,
        "p_cs": p.c_s * stroke_v ** 2, "p_out": p.c_eq * stroke_v ** 2,
        # the frequency-dependent tire damper's force times its velocity: exact in the mean
        "p_ct": ct_force * (series["v_g"] - series["v_t"]),
        "p_in": tire_force * series["v_g"],
        "tire_damping_force": ct_force,
    }
