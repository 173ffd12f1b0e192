"""The bench's rectifier and supercapacitor on a model with piecewise-linear elements.

The bridge is itself a switch whose threshold (the capacitor's voltage) moves with the current,
so the run is not one of exact linear regimes: like the linear bench
(:func:`regensus.response.harvester.integrate_bridge`) it is integrated by RK45, here each point
on its own and compiled (one point's switches would otherwise shorten every point's steps).
The mechanics are the model layer's laws (:func:`regensus.model.nonlinear.piecewise_laws`): at
every evaluation each element's segment is the one holding its switching variable, and its
force ``psi`` is that segment's row over ``y = [q, q', u, u', 1]``; a motor's is the bridge's
``k_f i sign(v)``. Then ``M q'' = -sum G^T psi``.

The books are integrated states: the road's work ``-sum int psi H u' dt``, every law's work
``int psi delta' dt`` (a spring's and a stop's stored, a damper's and a tire's dissipated, a
flying tire's the weight's), and each motor's seven books of the linear bench. Their residual
``e_in - Delta KE - sum W`` is RK45's error, which the tolerance sets.
"""

from __future__ import annotations

import numba
import numpy as np

from ...model.nonlinear import piecewise_laws

__all__ = ["BridgeLaws", "integrate_bridge_laws", "bench_laws", "switched_points"]


class BridgeLaws:
    """Every case's laws packed for the compiled right-hand side: their variables, breaks and
    segment rows over ``y = [q, q', u, u', 1]`` (the motors' left to the bridge)."""

    def __init__(self, models, tire_contact: str, c_t):
        per_case = [piecewise_laws(m, tire_contact, float(c)) for m, c in zip(models, c_t)]
        laws = per_case[0]
        m0 = models[0]
        self.names = [law.name for law in laws]
        self.kinds = [law.kind for law in laws]
        self.n, self.ni = n, ni = len(m0.dofs), len(m0.inputs)
        self.m = m = 2 * n + 2 * ni + 1
        nc, L = len(per_case), len(laws)
        S = max(len(law.segments) for c in per_case for law in c)
        self.G = np.array([law.G for law in laws], float)  # (laws, n)
        self.H = np.array([law.H for law in laws], float)  # (laws, ni)
        delta = np.zeros((L, m))
        rate = np.zeros((L, m))
        delta[:, :n], delta[:, 2 * n:2 * n + ni] = self.G, -self.H
        rate[:, n:2 * n], rate[:, 2 * n + ni:2 * n + 2 * ni] = self.G, -self.H
        self.delta, self.rate = delta, rate
        self.variable = np.zeros((nc, L, m))
        self.breaks = np.full((nc, L, max(S - 1, 1)), np.inf)
        self.psi = np.zeros((nc, L, S, m))
        self.linear = np.ones((nc, L, S), bool)  # the linear model's own law on a segment
        motors = [i for i, k in enumerate(self.kinds) if k == "motor"]
        self.motor = -np.ones(L, np.int64)
        self.motor[motors] = np.arange(len(motors))
        for j, case in enumerate(per_case):
            for i, law in enumerate(case):
                if law.variable != "none":
                    self.variable[j, i] = law.variable_row(delta[i], rate[i])
                    self.breaks[j, i, :len(law.breaks)] = law.breaks
                for s, seg in enumerate(law.segments):
                    self.psi[j, i, s] = seg.k * delta[i] + seg.c * rate[i]
                    self.psi[j, i, s, -1] += seg.f0
                    self.linear[j, i, s] = seg.linear
        self.static = np.array([law.static for law in laws])
        self.unilateral = np.array([law.variable == "contact" for law in laws])
        self.k_max = np.array([[max(s.k for s in law.segments) for law in c] for c in per_case])
        self.c_max = np.array([[max(s.c for s in law.segments) for law in c] for c in per_case])
        self.minv = np.array([1.0 / m.mass_vector() for m in models])  # (cases, n)
        self.mass = np.array([m.mass_vector() for m in models])

    def fastest_rate(self, ceq) -> float:
        """The largest ``|lambda|`` [1/s] over the cases of the linear system in which every
        law takes its stiffest and most damped segment at once and every motor damps with
        ``ceq`` (cases, motors) [N·s/m]: the bound on an explicit integrator's step."""
        n = self.n
        worst = 0.0
        for j in range(self.minv.shape[0]):
            c = self.c_max[j].copy()
            c[self.motor >= 0] = np.asarray(ceq, float).reshape(self.minv.shape[0], -1)[j]
            K = self.G.T @ (self.k_max[j][:, None] * self.G)
            C = self.G.T @ (c[:, None] * self.G)
            A = np.zeros((2 * n, 2 * n))
            A[:n, n:] = np.eye(n)
            A[n:, :n] = -self.minv[j][:, None] * K
            A[n:, n:] = -self.minv[j][:, None] * C
            worst = max(worst, float(np.max(np.abs(np.linalg.eigvals(A)))))
        return worst

    def augmented(self, q, qd, u, ud):
        """``y = [q, q', u, u', 1]`` (cases, samples, m)."""
        one = np.ones(q.shape[:-1] + (1,))
        return np.concatenate((q, qd, u, ud, one), axis=-1)

    def segments(self, y):
        """Each law's segment at every sample (cases, samples, laws)."""
        w = np.einsum("clm,ctm->ctl", self.variable, y)
        return np.sum(w[..., None] >= self.breaks[:, None], axis=-1)

    def forces(self, y, seg):
        """Each law's ``psi`` on its segment (cases, samples, laws) [N]; the motors' 0."""
        out = np.zeros(seg.shape)
        for s in range(self.psi.shape[2]):
            out += np.where(seg == s, np.einsum("clm,ctm->ctl", self.psi[:, :, s], y), 0.0)
        out[..., self.motor >= 0] = 0.0
        return out


@numba.njit(cache=True)
def _rhs(t, y, j, Z, w, delays, G, H, V, B, P, motor, minv, k_e, k_f, R_m, R, esr, vd2,
         g_leak, vmax, capacitance, x, f, out):  # pragma: no cover - compiled
    """Fill ``out`` with ``dy/dt`` of point ``j``: rows q, q', v_c, the motors' seven books,
    the road's work and every law's work; the road is the point's sine at each wheel's
    delay."""
    L, n = G.shape
    ni = H.shape[1]
    nm = k_e.shape[1]
    ns = 2 * n + nm
    m = 2 * n + 2 * ni + 1
    for a in range(n):
        x[a] = y[a]
        x[n + a] = y[n + a]
        out[a] = y[n + a]
        f[a] = 0.0
    for a in range(ni):
        arg = w[j] * (t - delays[a])
        x[2 * n + a] = Z[j] * np.sin(arg)
        x[2 * n + ni + a] = Z[j] * w[j] * np.cos(arg)
    x[m - 1] = 1.0
    p_road = 0.0
    for e in range(L):
        v = 0.0
        hu = 0.0
        for a in range(n):
            v += G[e, a] * x[n + a]
        for a in range(ni):
            hu += H[e, a] * x[2 * n + ni + a]
        mo = motor[e]
        if mo >= 0:
            vc = y[2 * n + mo]
            emf = k_e[j, mo] * abs(v)
            i = max(0.0, emf - vd2 - vc) / R[j, mo]
            psi = k_f[j, mo] * i * np.sign(v)
            net = i - g_leak * vc
            clamp = vc >= vmax and net > 0
            out[2 * n + mo] = 0.0 if clamp else net / capacitance
            books = (psi * v, emf * i, i * i * R_m[j, mo], i * i * esr, vd2 * i,
                     g_leak * vc * vc, vc * net if clamp else 0.0)
            for b in range(7):
                out[ns + b * nm + mo] = books[b]
        else:
            sw = 0.0
            for c in range(m):
                sw += V[j, e, c] * x[c]
            s = 0
            while s < B.shape[2] and sw >= B[j, e, s]:
                s += 1
            psi = 0.0
            for c in range(m):
                psi += P[j, e, s, c] * x[c]
        for a in range(n):
            f[a] -= G[e, a] * psi
        p_road -= psi * hu
        out[ns + 7 * nm + 1 + e] = psi * (v - hu)
    for a in range(n):
        out[n + a] = f[a] * minv[j, a]
    out[ns + 7 * nm] = p_road


@numba.njit(cache=True)
def _norm(e):  # pragma: no cover - compiled
    s = 0.0
    for k in range(e.size):
        s += e[k] * e[k]
    return np.sqrt(s / e.size)


@numba.njit(cache=True)
def dopri5(j, T, t_eval, rtol, atol, max_step, y0, A, Bw, C, E, Pd, Z, w, delays, G, H, V, B,
           P, motor, minv, k_e, k_f, R_m, R, esr, vd2, g_leak, vmax, capacitance,
           Y):  # pragma: no cover - compiled
    """Point ``j`` from ``t = 0`` to ``T`` by scipy's RK45 (Dormand-Prince 5(4), its
    tableau ``A, Bw, C, E`` and quartic dense output ``Pd``, its initial step, error norm and
    step control, step by step as ``scipy.integrate.RK45``), into ``Y`` (states, len(t_eval)).
    Returns the evaluations, or -1 if the step fell below its floor."""
    ny = y0.size
    n = G.shape[1]
    x = np.empty(2 * n + 2 * H.shape[1] + 1)
    fb = np.empty(n)
    ns = C.size
    K = np.empty((ns + 1, ny))
    y = y0.copy()
    yt = np.empty(ny)
    f0 = np.empty(ny)
    _rhs(0.0, y, j, Z, w, delays, G, H, V, B, P, motor, minv, k_e, k_f, R_m, R, esr, vd2,
         g_leak, vmax, capacitance, x, fb, f0)
    nfev = 1
    # the initial step (scipy.integrate._ivp.common.select_initial_step, order 4)
    sc = np.empty(ny)
    tmp = np.empty(ny)
    for k in range(ny):
        sc[k] = atol[k] + abs(y[k]) * rtol
        tmp[k] = y[k] / sc[k]
    d0 = _norm(tmp)
    for k in range(ny):
        tmp[k] = f0[k] / sc[k]
    d1 = _norm(tmp)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, T)
    for k in range(ny):
        yt[k] = y[k] + h0 * f0[k]
    f1 = np.empty(ny)
    _rhs(h0, yt, j, Z, w, delays, G, H, V, B, P, motor, minv, k_e, k_f, R_m, R, esr, vd2,
         g_leak, vmax, capacitance, x, fb, f1)
    nfev += 1
    for k in range(ny):
        tmp[k] = (f1[k] - f0[k]) / sc[k]
    d2 = _norm(tmp) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
    h_abs = min(100 * h0, h1, T, max_step)
    t = 0.0
    fcur = f0
    ynew = np.empty(ny)
    fnew = np.empty(ny)
    err = np.empty(ny)
    ie = 0
    while t < T:
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if h_abs < min_step:
                return -1
            t_new = t + h_abs
            if t_new - T > 0:
                t_new = T
            h = t_new - t
            h_abs = abs(h)
            for k in range(ny):
                K[0, k] = fcur[k]
            for s in range(1, ns):
                for k in range(ny):
                    acc = 0.0
                    for r in range(s):
                        acc += K[r, k] * A[s, r]
                    yt[k] = y[k] + acc * h
                _rhs(t + C[s] * h, yt, j, Z, w, delays, G, H, V, B, P, motor, minv, k_e, k_f,
                     R_m, R, esr, vd2, g_leak, vmax, capacitance, x, fb, K[s])
            for k in range(ny):
                acc = 0.0
                for r in range(ns):
                    acc += K[r, k] * Bw[r]
                ynew[k] = y[k] + h * acc
            _rhs(t + h, ynew, j, Z, w, delays, G, H, V, B, P, motor, minv, k_e, k_f, R_m, R,
                 esr, vd2, g_leak, vmax, capacitance, x, fb, fnew)
            nfev += ns
            for k in range(ny):
                K[ns, k] = fnew[k]
                acc = 0.0
                for r in range(ns + 1):
                    acc += K[r, k] * E[r]
                err[k] = acc * h / (atol[k] + max(abs(y[k]), abs(ynew[k])) * rtol)
            en = _norm(err)
            if en < 1:
                factor = 10.0 if en == 0 else min(10.0, 0.9 * en ** -0.2)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(0.2, 0.9 * en ** -0.2)
            rejected = True
        # the output times in (t, t_new]: the quartic dense output over the step
        while ie < t_eval.size and t_eval[ie] <= t_new:
            xs = (t_eval[ie] - t) / h
            for k in range(ny):
                acc = 0.0
                pw = 1.0
                for c in range(Pd.shape[1]):
                    pw *= xs
                    q = 0.0
                    for r in range(ns + 1):
                        q += K[r, k] * Pd[r, c]
                    acc += q * pw
                Y[k, ie] = y[k] + h * acc
            ie += 1
        for k in range(ny):
            y[k] = ynew[k]
            fcur[k] = fnew[k]
        t = t_new
    return nfev


def point_system(laws: BridgeLaws, mech, road, cap, rtol: float):
    """The bench's initial state (at rest, every capacitor at ``V0``), the absolute tolerances
    and the arguments of :func:`_rhs` after the point's index."""
    from ..harvester import _bridge_parts

    n, nc, nm, ni = laws.n, mech.cases, mech.n_motor, laws.ni
    R, vd2, g_leak, vmax = _bridge_parts(mech, cap)
    ns = 2 * n + nm
    nb = 7 * nm + 1 + len(laws.names)
    y0 = np.zeros(ns + nb)
    y0[2 * n:ns] = cap.v0
    atol = rtol * np.concatenate([np.full(2 * n, 1e-3), np.full(nm, 1e-2), np.full(nb, 1e-3)])
    Z, w, delays = (np.ascontiguousarray(np.broadcast_to(np.asarray(a, float), shape))
                    for a, shape in zip(road, ((nc,), (nc,), (ni,))))

    def per_case(a):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(a, float), (nc, nm)))

    args = (Z, w, delays, laws.G, laws.H, np.ascontiguousarray(laws.variable),
            np.ascontiguousarray(laws.breaks), np.ascontiguousarray(laws.psi), laws.motor,
            np.ascontiguousarray(laws.minv), per_case(mech.k_e), per_case(mech.k_f),
            per_case(mech.R_m), per_case(R), float(cap.esr), float(vd2), float(g_leak),
            float(vmax), float(cap.capacitance))
    return y0, atol, args


def integrate_bridge_laws(laws: BridgeLaws, mech, road, cap, duration: float, t_eval,
                          rtol: float = 1e-7, max_step: float = np.inf, tick=None) -> dict:
    """Integrate the bench from rest with every motor on its bridge and capacitor.

    Each point is its own system, integrated by a compiled copy of scipy's RK45
    (:func:`dopri5`: its tableau, initial step, error norm, step control and dense output),
    so that one point's switches do not shorten every other point's steps.

    Parameters
    ----------
    laws : BridgeLaws
        Every point's laws.
    mech : LoadedMechanics
        The points' motors (``k_e``, ``k_f``, ``R_m`` per case).
    road : tuple
        ``(Z, w, delays)``: each point's sine amplitude [m] and angular frequency [rad/s],
        and each wheel's delay [s].
    cap : Supercap
        Every motor's load.
    duration : float
        The run [s], from ``t = 0``.
    t_eval : array_like
        Output times [s], ascending, in ``[0, duration]``.
    rtol : float
        The relative tolerance [1].
    max_step : float
        Largest step [s].
    tick : callable, optional
        Called with each point's share of the work done (a progress bar).

    Returns
    -------
    dict
        ``t``, ``q``, ``qd``, ``u``, ``ud`` (cases, samples, ...), ``v_c`` and ``current``
        (cases, samples, motors), ``psi`` (cases, samples, laws) with the motors' bridge
        forces, ``segment`` (cases, samples, laws), ``books`` and ``residuals`` as
        :func:`regensus.response.harvester.integrate_bridge` names them (``work`` per law),
        ``solver``.

    References
    ----------
    .. [1] J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
       J. Comput. Appl. Math. 6 (1980) 19-26.
    .. [2] L. F. Shampine, "Some practical Runge-Kutta formulas", Math. Comp. 46 (1986)
       135-150 (the dense output).
    """
    from scipy.integrate import RK45

    from ..harvester import MOTOR_BOOKS

    n, nc, nm = laws.n, mech.cases, mech.n_motor
    y0, atol, args = point_system(laws, mech, road, cap, rtol)
    R, vd2 = args[13], args[15]
    ns = 2 * n + nm
    nb = y0.size - ns
    Z, w, delays = args[:3]
    t = np.ascontiguousarray(t_eval, dtype=float)
    tableau = tuple(np.ascontiguousarray(a, dtype=float)
                    for a in (RK45.A, RK45.B, RK45.C, RK45.E, RK45.P))
    Y = np.empty((ns + nb, nc, t.size))
    nfev = 0
    for j in range(nc):
        out = np.empty((ns + nb, t.size))
        got = dopri5(j, float(duration), t, float(rtol), atol, float(max_step), y0,
                     *tableau, *args, out)
        if got < 0:  # pragma: no cover - solver failure is reported, not hidden
            raise RuntimeError(f"bench point {j}: the step fell below its floor")
        Y[:, j] = out
        nfev += got
        if tick is not None:
            tick((j + 1) / nc)
    q, qd = (np.moveaxis(Y[a:a + n], 0, -1) for a in (0, n))
    vc = np.moveaxis(Y[2 * n:ns], 0, -1)
    arg = w[:, None, None] * (t[None, :, None] - delays)
    u, ud = Z[:, None, None] * np.sin(arg), (Z * w)[:, None, None] * np.cos(arg)
    y = laws.augmented(q, qd, u, ud)
    seg = laws.segments(y)
    psi = laws.forces(y, seg)
    v = np.einsum("ln,ctn->ctl", laws.G, qd)
    mot = np.flatnonzero(laws.motor >= 0)
    current = np.maximum(0.0, mech.k_e[:, None] * np.abs(v[..., mot]) - vd2 - vc) / R[:, None]
    psi[..., mot] = mech.k_f[:, None] * current * np.sign(v[..., mot])
    end = Y[ns:, :, -1] - Y[ns:, :, 0]
    books = {k: end[j * nm:(j + 1) * nm].T for j, k in enumerate(MOTOR_BOOKS)}
    books["e_in"] = end[7 * nm]
    books["work"] = end[7 * nm + 1:].T  # (cases, laws)
    books["stored"] = 0.5 * cap.capacitance * (vc[:, -1] ** 2 - vc[:, 0] ** 2)
    kinetic = 0.5 * np.sum(laws.mass[:, None] * qd * qd, axis=-1)
    books["kinetic"] = kinetic[:, -1] - kinetic[:, 0]
    b = books
    residuals = {
        "mechanical": b["e_in"] - b["kinetic"] - b["work"].sum(axis=1),
        "electrical": b["electrical"] - sum(b[k] for k in MOTOR_BOOKS[2:]) - b["stored"],
        "conversion": b["mechanical"] * mech.k_e / mech.k_f - b["electrical"]}
    return {"t": t, "q": q, "qd": qd, "u": u, "ud": ud, "v_c": vc, "current": current,
            "psi": psi, "segment": seg, "books": books, "residuals": residuals,
            "solver": {"method": "RK45 (compiled, point by point), piecewise-linear laws",
                       "rtol": rtol, "nfev": int(nfev), "steps": int(t.size)}}


def switched_points(model, f, cs, mech, road, protocol, t_eval, rtol: float,
                     tire_contact: str, bar) -> dict:
    """The bench's figures on the model's piecewise-linear laws (:func:`integrate_bridge_laws`)
    for :func:`regensus.response.bench.bench_points`: as the linear bench's,
    a tire's load ``k_t delta`` in contact and its static load in the air; and each tire's time
    in the air and the share of time outside the linear regime, over the window."""
    from ..harvester import window_mean

    laws = bench_laws(model, f, cs, mech, tire_contact)
    shown = [0.0]

    def tick(share):  # the bar counts simulated seconds, as the linear bench's
        if bar is not None:
            done = round(share * protocol.duration, 3)
            bar.update(done - shown[0])
            shown[0] = done

    sol = integrate_bridge_laws(laws, mech, road, protocol.supercap, protocol.duration,
                                t_eval, rtol=rtol, max_step=0.25 / f.max(), tick=tick)
    t, psi, seg, window = sol["t"], sol["psi"], sol["segment"], protocol.window

    def mean(y):
        return window_mean(t, y, window)

    comfort = model.dofs.index(model.comfort_dof)
    acc = -np.einsum("l,ctl->ct", laws.G[:, comfort], psi) * laws.minv[:, None, comfort]
    tl = [i for i, k in enumerate(laws.kinds) if k == "tire"]
    y = laws.augmented(sol["q"], sol["qd"], sol["u"], sol["ud"])
    air = (seg[..., tl] == 0) & laws.unilateral[tl]
    k_t = np.array([float(model.values[e.keys["k"]]) for e in model.tires()])
    delta = np.einsum("lm,ctm->ctl", laws.delta[tl, :], y)
    load = np.where(air, laws.static[tl], k_t * delta)
    start = int(np.floor((1 - window) * (t.size - 1)))
    force_peak = np.max(np.abs(psi[:, start:, tl]), axis=1)
    outside = ~np.take_along_axis(laws.linear[:, None], seg[..., None], axis=-1)[..., 0]
    air_time = mean(air.astype(float)) * window * protocol.duration
    if tire_contact == "unilateral":
        lift = air_time > 0
    else:
        from ...model.solve import static_wheel_load

        lift = force_peak >= np.array([static_wheel_load(model, e) for e in model.tires()])
    return {"body_acc_rms": np.sqrt(mean(acc ** 2)), "tire_load_rms": np.sqrt(mean(load ** 2)),
            "cap_voltage_rms": np.sqrt(mean((sol["v_c"] + protocol.supercap.esr
                                             * sol["current"]) ** 2)),
            "harvested_energy": sol["books"]["stored"], "tire_force_peak": force_peak,
            "lift_off": lift, "air_time": air_time,
            "nonlinear_share": mean(np.any(outside, axis=-1).astype(float)),
            "books": sol["books"], "residuals": sol["residuals"], "solver": sol["solver"]}


def bench_laws(model, f, cs, mech, tire_contact: str):
    """Every bench point's piecewise-linear laws: the model with its dampers at the point's
    ``c_s`` and its tires damped as the linear bench holds them at the point's frequency."""
    tire = mech.indices("tire")[0]
    c_t = np.broadcast_to(mech.c, (f.size, mech.c.shape[-1]))[:, tire]
    keys = [e.keys["c"] for e in model.suspension_dampers()]
    points = [model.replace(**{k: float(c) for k in keys}) for c in cs]
    return BridgeLaws(points, tire_contact, c_t)
