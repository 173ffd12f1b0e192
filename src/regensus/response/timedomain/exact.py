"""Sine segments through a model with one road input, solved exactly (Fig. 5).

The model is linear for a fixed tire damping, so each sine segment is solved in closed form:
the steady harmonic (the frequency-domain amplitudes) plus the free response ``exp(A t)`` of
the state's deviation from it, with the segment's own ``c_t(f)``. There is no discretisation
error at any step, and the state carries across the segments' joins (the transients are real).
The motors work into their loads as their ``c_eq`` or, with a coil inductance, through their
coil currents (:func:`regensus.model.statespace.velocity_form`).

Every power and every squared output is a quadratic form of the signal vector
``y = [x, z_g, z_g']``, itself a sum of exponentials within a segment, so the energy books and
the window means are exact integrals as well.
"""

from __future__ import annotations

import warnings

import numpy as np

from ...io.errors import RegensusInputError
from ...model.statespace import velocity_form
from ...model.vehicles import VehicleModel

__all__ = ["ExactSegment", "exact_segments", "free_response", "quadratic_forms"]


def _sym(a, b):
    return 0.5 * (np.outer(a, b) + np.outer(b, a))


def quadratic_forms(model: VehicleModel, A, B, c_t: float, inductance: float) -> dict:
    """Every power and squared output of a one-input model as a quadratic form of
    ``y = [x, z_g, z_g']``.

    Built from the model layer's elements: each acts on ``delta = G q - H u`` with rate
    ``G q' - H u'``; a damper, a tire or a motor (its ``c_eq``) dissipates ``c`` times the rate
    squared, and the road delivers ``-(k_t delta + c_t delta') u'`` at the tire. With a coil
    inductance a motor's mechanical power is ``k_f i`` times its rate, its electrical power
    ``k_e i`` times it, and its coil and load heat as ``(R_m + R_L) i^2``; without one its
    electrical share is ``k_e / k_f`` (:mod:`regensus.model.motor`).

    Parameters
    ----------
    model : VehicleModel
        A one-input model, scalar parameters.
    A, B : ndarray
        Its state space (:func:`regensus.model.statespace.statespace_matrices`).
    c_t : float
        The tires' damping held [N·s/m].
    inductance : float
        Every motor's coil inductance [H] (0: no current states).

    Returns
    -------
    dict
        ``p_in``, ``p_cs``, ``p_ct``, ``p_out``, ``p_electric``, ``p_joule``, ``p_load``,
        ``power:<element>``, ``electric:<motor>``, ``joule:<motor>`` and the squares
        ``body_acc_sq``, ``tire_load_sq:<tire>``, ``stroke_sq:<suspension>``,
        ``stroke_velocity_sq:<suspension>`` [SI].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.2) and (3.5) (the powers; see docs/model.md).
    """
    from ...model.motor import electric_share, load_share

    nx = A.shape[0]
    n = len(model.dofs)
    d = nx + 2
    G, H = model.stacked()
    k, c = model.coefficients(c_t=c_t, without=("motor",) if inductance > 0 else ())
    v = model.values

    def coordinate(i):
        out = np.zeros(d)
        out[:n] = G[i]
        out[nx] = -H[i, 0]
        return out

    def rate(i):
        out = np.zeros(d)
        out[n:2 * n] = G[i]
        out[nx + 1] = -H[i, 0]
        return out

    road_rate = np.zeros(d)
    road_rate[nx + 1] = 1.0
    forms = {"p_in": np.zeros((d, d)), "p_cs": np.zeros((d, d)), "p_ct": np.zeros((d, d)),
             "p_out": np.zeros((d, d)), "p_electric": np.zeros((d, d)),
             "p_joule": np.zeros((d, d)), "p_load": np.zeros((d, d))}
    im = 0
    for i, e in enumerate(model.elements):
        r = rate(i)
        if e.kind == "spring":
            if e.suspension != "seat":
                forms[f"stroke_sq:{e.suspension}"] = np.outer(coordinate(i), coordinate(i))
                forms[f"stroke_velocity_sq:{e.suspension}"] = np.outer(r, r)
            continue
        if e.kind == "motor":
            share = float(load_share(v[e.keys["R_m"]], v[e.keys["R_L"]]))
            if inductance > 0:
                cur = np.zeros(d)
                cur[2 * n + im] = 1.0
                im += 1
                own = v[e.keys["k_f"]] * _sym(cur, r)
                electric = v[e.keys["k_e"]] * _sym(cur, r)
                joule = (v[e.keys["R_m"]] + v[e.keys["R_L"]]) * np.outer(cur, cur)
            else:
                own = c[i] * np.outer(r, r)
                electric = joule = own * float(electric_share(v[e.keys["k_e"]],
                                                              v[e.keys["k_f"]]))
            forms["p_out"] += own
            forms["p_electric"] += electric
            forms["p_joule"] += joule
            forms["p_load"] += share * joule
            forms[f"electric:{e.name}"] = electric
            forms[f"joule:{e.name}"] = joule
        else:
            own = c[i] * np.outer(r, r)
            forms["p_cs" if e.kind == "damper" else "p_ct"] += own
        forms[f"power:{e.name}"] = own
        if e.kind == "tire":
            delta = coordinate(i)
            forms["p_in"] += _sym(-(k[i] * delta + c[i] * r), road_rate)
            forms[f"tire_load_sq:{e.name}"] = k[i] ** 2 * np.outer(delta, delta)
    j = model.dofs.index(model.comfort_dof)
    acc = np.concatenate([A[n + j], B[n + j]])  # q'' of the comfort coordinate over y
    forms["body_acc_sq"] = np.outer(acc, acc)
    return forms


class ExactSegment:
    """The exact solution of one sine segment as a sum of exponentials.

    The signal vector ``y = [state..., z_g, dz_g/dt]`` is ``sum_i C_i exp(s_i tau)`` on
    ``0 <= tau <= duration``, with ``s = (j w, -j w, lambda_1..lambda_n)``: the steady harmonic
    and the free response of each mode. Every power and every squared output is a quadratic form
    ``y^T Q y``, so its integral over any window is the closed form
    ``sum_ij C_i^T Q C_j (e^{(s_i+s_j) b} - e^{(s_i+s_j) a}) / (s_i + s_j)``: the energy books
    and window means carry no quadrature error.
    """

    def __init__(self, forms, X, road_phasor, omega, c, V, lam, t_start, duration,
                 jump_work=0.0):
        n = X.size
        d = n + 2
        row = np.zeros(d, dtype=complex)
        row[:n] = X / 2j
        row[n] = road_phasor / 2j
        row[n + 1] = 1j * omega * road_phasor / 2j
        modes = np.zeros((lam.size, d), dtype=complex)
        modes[:, :n] = (V * c).T
        self.C = np.vstack([row, np.conj(row), modes])  # (m, d)
        self.s = np.concatenate([[1j * omega, -1j * omega], lam])
        self.t_start = float(t_start)
        self.duration = float(duration)
        self.jump_work = float(jump_work)
        self.forms = forms

    def integral(self, key: str, a: float, b: float) -> float:
        """``integral_a^b`` of the quantity ``key`` (a power, or a squared output) over segment
        time ``tau`` in ``[a, b]`` [its unit times s]."""
        Q = self.forms[key]
        G = self.C @ Q @ self.C.T  # (m, m): C_i^T Q C_j
        z = self.s[:, None] + self.s[None, :]
        return float(np.real(np.sum(G * _exp_integral(z, a, b))))


def _exp_integral(z, a, b):
    """``integral_a^b exp(z tau) d tau`` for complex ``z`` (an array), exact near ``z = 0``."""
    h = b - a
    x = z * h
    # expm1 of a complex argument, accurate for small |x|
    em1 = np.expm1(x.real) * np.cos(x.imag) - 2 * np.sin(x.imag / 2) ** 2 \
        + 1j * np.exp(x.real) * np.sin(x.imag)
    small = np.abs(x) < 1e-12
    safe = np.where(small, 1.0, z)
    return np.exp(z * a) * np.where(small, h * (1 + x / 2), em1 / safe)


#: steps of a block of the free response (:func:`free_response`)
_BLOCK = 64


def free_response(lam, V, c, dt: float, steps: int):
    """The free response ``x_h(t) = Re sum_k V[:, k] c_k e^(lam_k t)`` at ``t = j dt``,
    ``j = 0, ..., steps``, of a real system's modes ``lam``, ``V``.

    A real system's complex modes come in conjugate pairs (``c`` too, for a real initial
    state), so each pair is taken once, for ``Im lam > 0``, twice its real part. Each
    exponential is the product of a block's and a step's, ``e^(lam (B b + i) dt) = e^(lam B b
    dt) e^(lam i dt)`` (``B`` = 64), both evaluated directly: a complex product for each sample
    instead of a complex exponential, each exponential correct to a few roundings (a running
    product ``e^(lam dt)^j`` would gather one rounding per step).

    Parameters
    ----------
    lam : numpy.ndarray
        Eigenvalues of the system matrix (modes,) [1/s].
    V : numpy.ndarray
        Its eigenvectors (d, modes).
    c : numpy.ndarray
        The modal coordinates of the initial state (modes,).
    dt : float
        Sample step [s].
    steps : int
        Number of steps.

    Returns
    -------
    numpy.ndarray
        The states, shape (steps + 1, d).

    References
    ----------
    .. [1] C. Moler and C. Van Loan, "Nineteen dubious ways to compute the exponential of a
       matrix, twenty-five years later", SIAM Review 45 (2003) 3-49, method 14 (the
       exponential from the eigenvectors).
    """
    keep = lam.imag >= 0
    weights = np.where(lam.imag > 0, 2.0, 1.0)[keep]
    lam, Vc = lam[keep], V[:, keep] * (c[keep] * weights)
    blocks = steps // _BLOCK + 1
    E = (np.exp(np.outer(np.arange(blocks) * (_BLOCK * dt), lam))[:, None, :]
         * np.exp(np.outer(np.arange(_BLOCK) * dt, lam))[None, :, :])
    return (E.reshape(blocks * _BLOCK, lam.size)[:steps + 1] @ Vc.T).real


def exact_segments(model: VehicleModel, segments, dt: float, inductance: float = 0.0,
                   policy: str = "warn", x0=None):
    """The exact response of a one-input model to consecutive sine segments.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters, one road input.
    segments : list of SineSegment
        The road; each segment's phase keeps the height continuous
        (:func:`regensus.roads.signals.segment_phases`).
    dt : float
        Output sample step [s], a whole number of steps in every segment.
    inductance : float
        Every motor's coil inductance [H].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    x0 : array, optional
        Initial state ``[q, q'(, i)]`` (default: at rest).

    Returns
    -------
    t, x, u, u_dot, c_t : numpy.ndarray
        Samples [s], states, the road's height and velocity (n_t, 1), each sample's tire
        damping.
    exact : list of ExactSegment
    info : list of dict
        Per segment: frequency, amplitude, duration, start and end, phase, height jump,
        ``c_t`` and the slowest decay rate of its modes [1/s].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.2) and Fig. 5 (see docs/model.md, reading 3).
    .. [2] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    """
    from ...model.loaded import loaded_mechanics
    from ...model.tire import tire_damping
    from ...roads.signals import segment_phases

    v = model.values
    A0, _ = velocity_form(model, 0.0, inductance)
    x = np.zeros(A0.shape[0]) if x0 is None else np.asarray(x0, dtype=float)
    pieces, exact, info, t_start = [], [], [], 0.0
    n = len(model.dofs)
    for k, (seg, (phase, jump)) in enumerate(zip(segments, segment_phases(segments))):
        steps = int(round(seg.duration / dt))
        if abs(steps * dt - seg.duration) > 1e-9 * seg.duration:
            raise RegensusInputError(
                f"segment {k + 1}: duration {seg.duration:g} s is not a whole number of "
                f"steps dt = {dt:g} s")
        if jump:
            warnings.warn(
                f"the road jumps by {jump * 1000:.3g} mm at t = {t_start:g} s: segment "
                f"{k + 1}'s amplitude {seg.amplitude * 1000:g} mm does not reach the height "
                "the road has there; the jump's work on the tire spring is booked in e_in",
                UserWarning, stacklevel=3)
        c_t = float(tire_damping(seg.frequency, v["alpha"], v["beta"], v["f_min"], v["f_max"],
                                 policy=policy))
        A, B = velocity_form(model, c_t, inductance)
        ns = A.shape[0]
        tau = np.arange(steps + 1) * dt
        w = 2 * np.pi * seg.frequency
        # the steady harmonic: state phasor X with x_p(t) = Im{X e^{j w t}} for the road
        # z_g = Z sin(w t + phase) = Im{Zc e^{j w t}}, Zc = Z e^{j phase}
        Zc = seg.amplitude * np.exp(1j * phase)
        X = np.linalg.solve(1j * w * np.eye(ns) - A, B @ np.array([Zc, 1j * w * Zc]))
        # x_p = Im{X e^{j w t}} = Im{Xr e^{j (w t + phase)}}, Xr = X e^{-j phase}: the road's
        # own sine and cosine give the steady state too
        sin, cos = np.sin(w * tau + phase), np.cos(w * tau + phase)
        Xr = X * np.exp(-1j * phase)
        xp = np.stack([sin, cos], axis=1) @ np.array([Xr.real, Xr.imag])
        lam, V = np.linalg.eig(A)
        c = np.linalg.solve(V, x - xp[0])
        xs = xp + free_response(lam, V, c, dt, steps)
        zg = seg.amplitude * sin
        vg = seg.amplitude * w * cos
        jump_work = 0.0
        if jump:  # the tire spring's energy changes at the jump, the wheel not yet moved
            mech = loaded_mechanics(model, c_t=c_t)
            q, qd = x[None, :n], x[None, n:2 * n]
            jump_work = float(mech.stored(q, qd, np.array([[zg[0]]]))[0]
                              - mech.stored(q, qd, np.array([[zg[0] - jump]]))[0])
        forms = quadratic_forms(model, A, B, c_t, inductance)
        exact.append(ExactSegment(forms, X, Zc, w, c, V, lam, t_start, seg.duration,
                                  jump_work))
        part = (t_start + tau, xs, zg, vg, np.full(steps + 1, c_t))
        pieces.append(part if k == 0 else tuple(p[1:] for p in part))
        info.append({"index": k, "frequency": seg.frequency, "amplitude": seg.amplitude,
                     "duration": seg.duration, "t_start": t_start,
                     "t_end": t_start + seg.duration, "phase": float(phase),
                     "height_jump": float(jump), "c_t": c_t,
                     "decay": float(-np.max(lam.real))})
        x = xs[-1]
        t_start += seg.duration
    t, xs, zg, vg, ct = (np.concatenate(p) for p in zip(*pieces))
    return t, xs, zg[:, None], vg[:, None], ct, exact, info
