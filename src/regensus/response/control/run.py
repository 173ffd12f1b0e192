"""A controlled run of any model on a road, exact between the control samples, with exact books.

The controller runs at the control rate and the converter holds each motor's current between
samples, as a digital converter does. Between two samples the plant is linear (the model's
mechanics with the motors as force sources ``k_f i``, :func:`regensus.model.statespace.
statespace_matrices` with ``inputs="road+motor"``), the currents are constant and the road under
each wheel is linear in time, so the augmented state ``y = [x, u, u', i]`` moves by one matrix
exponential per step: no integration error at all.

Every power of the run is a quadratic form of ``y`` over a step, so its energy is exact too
(Van Loan's block exponential, as the first-order hold's books):

``road = dampers + tires + coil + conversion + converter loss + storage + stored mechanical``,

with the motor's mechanical power ``k_f i v`` split into its coil's ``R_m i^2``, the conversion
``(k_f - k_e) i v`` (zero when ``k_e = k_f``) and the terminal power ``k_e v i - R_m i^2``, which
the converter passes to the storage (:class:`~regensus.response.control.converter.Converter`).
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
from scipy.linalg import expm

from ...io.errors import RegensusInputError
from ...io.limits import MAX_SAMPLES, check_budget, check_range
from ...io.threads import one_blas_thread
from ...model.statespace import statespace_matrices
from ..timedomain.hold import block_weight, kind_totals
from .converter import Converter
from .laws import Law, law_forms, output_form, parse_law, road_damping_share

__all__ = ["controlled", "ControlPlant", "CONTROL_RATE"]

#: the default control rate [Hz]
CONTROL_RATE = 1000.0


class ControlPlant:
    """A model's controlled plant at one control rate: the step's matrices, the law's forms and
    the quadratic forms of every book, built once and shared by every road it runs on."""

    def __init__(self, model, the_law: Law, rate: float, converter: Converter,
                 frequency: float, c_t=None, policy: str = "warn", controller=None,
                 unstable: str = "refuse"):
        self.model = m = model
        self.law = the_law
        self.rate = rate
        self.dt = dt = 1.0 / rate
        self.converter = converter
        check_rate(m, rate)
        self.ss = ss = statespace_matrices(m, frequency, policy, c_t=c_t, inputs="road+motor")
        self.MCu = road_damping_share(m, ss, policy)
        self.forms = law_forms(m, the_law, ss, self.MCu, policy)
        self.n, self.ni = len(m.dofs), len(m.inputs)
        ni = self.ni
        motors = m.motors()
        self.nm = nm = len(motors)
        d = ss.A.shape[0]
        self.d = d
        self.k_e, self.k_f, self.R_m = (m.motor_values(k) for k in ("k_e", "k_f", "R_m"))
        mdim = d + 2 * ni + nm
        Aa = np.zeros((mdim, mdim))
        Aa[:d, :d] = ss.A
        Aa[:d, d:d + ni] = ss.B[:, :ni]
        Aa[:d, d + 2 * ni:] = ss.B[:, ni:]
        Aa[d:d + ni, d + ni:d + 2 * ni] = np.eye(ni)
        self.Aa = Aa
        self.M = m.matrices(frequency, policy, c_t=c_t, without=("motor",))["M"]
        self.controller = _controller(controller, ss, m, dt, nm)
        self._check_loop(unstable)

    @cached_property
    def _step(self):
        """The step's transition ``Phi`` and its road and current inputs ``Gamma_u``,
        ``Gamma_i``: one matrix exponential of the augmented system."""
        d, ni = self.d, self.ni
        E = expm(self.Aa * self.dt)
        return (np.ascontiguousarray(E[:d, :d]), np.ascontiguousarray(E[:d, d:d + 2 * ni]),
                np.ascontiguousarray(E[:d, d + 2 * ni:]))

    @property
    def Phi(self):
        return self._step[0]

    @property
    def Gu(self):
        return self._step[1]

    @property
    def Gi(self):
        return self._step[2]

    # --- the closed loop's stability (the linear laws in active operation) ----------------
    def _check_loop(self, unstable: str) -> None:
        check = self.converter.mode == "active" and not self.forms.gated.any()
        if not check or unstable == "run":
            return
        d = self.d
        K1x = self.forms.K1[:, :d]
        c = self.controller
        nc = c["Ac"].shape[0]
        # x' = Phi x + Gi i, i = K1x x + Cc xi + Dc Cm_x x (the previous current's share is
        # left out: a controller measuring acceleration sees it one sample late)
        top = np.zeros((d + nc, d + nc))
        Kx = K1x + c["Dc"] @ c["Cm"][:, :d]
        top[:d, :d] = self.Phi + self.Gi @ Kx
        if nc:
            top[:d, d:] = self.Gi @ c["Cc"]
            top[d:, :d] = c["Bc"] @ c["Cm"][:, :d]
            top[d:, d:] = c["Ac"]
        lam = np.linalg.eigvals(top)
        worst = lam[np.argmax(np.abs(lam))]
        if abs(worst) > 1.0 + 1e-12:
            s = np.log(worst + 0j) * self.rate
            raise RegensusInputError(
                f"the closed loop is unstable: eigenvalue {s.real:.4g}{s.imag:+.4g}j 1/s "
                f"(|z| = {abs(worst):.6g} per step at {self.rate:g} Hz); pass "
                "unstable='run' (--unstable run) to run it anyway")

    # --- the books' quadratic forms ----------------------------------------------------------
    def _positions(self):
        d, ni = self.d, self.ni
        return slice(d, d + ni), slice(d + ni, d + 2 * ni), slice(d + 2 * ni, None)

    def rate_form(self, i: int) -> np.ndarray:
        """Element ``i``'s rate ``G q' - H u'`` as a form on ``y``."""
        G, H = self.model.stacked()
        n = self.n
        pu, ps, _ = self._positions()
        v = np.zeros(self.Aa.shape[0])
        v[n:2 * n] = G[i]
        v[pu] = G[i] @ self.MCu
        v[ps] = -H[i]
        return v

    def coordinate_form(self, i: int) -> np.ndarray:
        """Element ``i``'s relative coordinate ``G q - H u`` as a form on ``y``."""
        G, H = self.model.stacked()
        pu, _, _ = self._positions()
        v = np.zeros(self.Aa.shape[0])
        v[:self.n] = G[i]
        v[pu] = -H[i]
        return v

    def acceleration_forms(self) -> np.ndarray:
        """Every coordinate's acceleration ``q'' = p' + M^-1 C_u u'`` as forms (n, len(y))."""
        n = self.n
        _, ps, _ = self._positions()
        F = self.Aa[n:2 * n].copy()
        F[:, ps] += self.MCu
        return F

    def current_form(self, j: int) -> np.ndarray:
        _, _, pi = self._positions()
        v = np.zeros(self.Aa.shape[0])
        v[pi.start + j] = 1.0
        return v



def check_run_options(control_rate, unstable, converter, rtol=None):
    """Check a time-domain run's control options (and its tolerance) whether or not the run is
    under control, so that a bad one is refused rather than left unread: the one check of
    them for every run that takes them.

    Parameters
    ----------
    control_rate : float
        Samples per second of a controller [Hz].
    unstable : {"refuse", "run"}
        What an unstable closed loop gets.
    converter : Converter or None
        The converter's limits.
    rtol : float, optional
        The integrators' relative tolerance [1].

    Returns
    -------
    rate : float
        The control rate [Hz].
    converter : Converter
        The converter (the default, semi-active and lossless, for None).
    """
    from ...io.limits import RTOL, check_choice, check_scalar

    rate = check_scalar(control_rate, "control rate", "Hz", (1.0, 1e6))
    check_choice(unstable, "unstable", ("refuse", "run"))
    conv = Converter() if converter is None else converter
    if not isinstance(conv, Converter):
        raise RegensusInputError("converter: a regensus.response.control.Converter")
    if rtol is not None:
        check_scalar(rtol, "rtol", "1", RTOL)
    return rate, conv


def check_rate(model, rate: float) -> None:
    """A control rate at least twice the model's highest natural frequency [Hz]."""
    fn, _ = model.modes(policy="clamp")
    top = float(np.max(fn))
    if rate < 2 * top:
        raise RegensusInputError(
            f"control rate {rate:g} Hz: must be at least twice the highest mode, "
            f">= {2 * top:.4g} Hz on this {model.name} model")


def _controller(controller, ss, model, dt, nm) -> dict:
    """A user's controller from named measurements to the motors' currents, discretised at the
    control rate (zero-order hold), as the kernel's arrays; none: empty arrays."""
    nz = ss.A.shape[0] + len(model.inputs)
    empty = {"Ac": np.zeros((0, 0)), "Bc": np.zeros((0, 0)), "Cc": np.zeros((nm, 0)),
             "Dc": np.zeros((nm, 0)), "Cm": np.zeros((0, nz)), "Dm": np.zeros((0, nm)),
             "measurements": ()}
    if controller is None:
        return empty
    try:
        sys, names = controller
    except (TypeError, ValueError):
        raise RegensusInputError("controller: a pair (control.StateSpace or TransferFunction, "
                                 "measurement names)") from None
    from .laws import python_control

    control = python_control("a controller of your own")
    names = (names,) if isinstance(names, str) else tuple(names)
    ni = len(model.inputs)
    if not names:
        raise RegensusInputError("controller: name at least one measurement (an output of "
                                 "to_statespace(model, inputs='road+motor'))")
    for name in names:
        if name not in ss.outputs:
            from ...io.limits import unknown

            raise unknown("measurement", name, list(ss.outputs))
    rows, drows = zip(*(output_form(ss, name, ni) for name in names))
    try:
        sys = control.ss(sys)
    except Exception:
        raise RegensusInputError("controller: a python-control StateSpace or TransferFunction "
                                 "(or what control.ss accepts)") from None
    if sys.ninputs != len(names) or sys.noutputs != nm:
        raise RegensusInputError(
            f"controller: {sys.ninputs} inputs and {sys.noutputs} outputs, but the model has "
            f"{len(names)} measurements named and {nm} motors")
    sysd = sys if sys.isdtime(strict=True) else control.c2d(sys, dt, method="zoh")
    if sysd.isdtime(strict=True) and abs(float(sysd.dt) - dt) > 1e-12 * dt:
        raise RegensusInputError(f"controller: sampled at {float(sysd.dt):g} s, the control "
                                 f"step is {dt:g} s")
    A, B, C, D = (np.atleast_2d(np.asarray(x, float)) for x in
                  (sysd.A, sysd.B, sysd.C, sysd.D))
    nc = sysd.nstates
    return {"Ac": A.reshape(nc, nc), "Bc": B.reshape(nc, len(names)),
            "Cc": C.reshape(nm, nc), "Dc": D.reshape(nm, len(names)),
            "Cm": np.array(rows), "Dm": np.array(drows), "measurements": names}


def road_samples(model, road, rate, speed=None, duration=None):
    """Every wheel's road height on the control grid ``t = k / rate``.

    Returns
    -------
    t : numpy.ndarray
        (n_t,) [s]
    u : numpy.ndarray
        (n_t, n_in) [m]
    roads : WheelRoads or None
        The road as the time domain reads it (None for a road of sines).
    """
    from ...model.solve import wheel_delays
    from ...roads.iso8608 import Realisation
    from ..timedomain import _road
    from ..timedomain.roads import WheelRoads

    dt = 1.0 / rate
    road = _road(road, dt, speed, duration)
    sines = isinstance(road, Realisation)
    roads = None if sines else WheelRoads(model, road, speed, dt)
    if sines:
        T = (float(road.t.size * (road.t[1] - road.t[0])) if duration is None
             else float(duration))
        steps = int(round(T * rate))
    else:
        T = roads.duration
        steps = int(np.floor(T * rate + 1e-9))
    check_budget(steps + 1, MAX_SAMPLES, "control samples (duration x control rate)",
                 "shorten the road or lower the control rate")
    if steps < 1:
        raise RegensusInputError(f"the road lasts {T:g} s, less than one control step "
                                 f"({dt:g} s)")
    t = dt * np.arange(steps + 1)
    if sines:
        tau = wheel_delays(model, road.speed if speed is None else speed)
        return t, _sines(road, t, tau, rate), None
    return t, roads.at(t)[0], roads


def _sines(road, t, tau, rate) -> np.ndarray:
    """A road of sines at each wheel (its delay ``tau``) on the grid ``t = k / rate``: by one
    inverse FFT a wheel when the lines lie on the grid of the road's period and the period is a
    whole number of steps (a realisation's are), else line by line."""
    from scipy.fft import irfft

    f = np.atleast_1d(np.asarray(road.frequency, float))
    Z = np.broadcast_to(np.asarray(road.amplitude, float), f.shape)
    ph = np.broadcast_to(np.asarray(road.phase, float), f.shape)
    w = 2 * np.pi * f
    u = np.zeros((t.size, len(tau)))
    spacing = np.diff(np.unique(f))
    period = 1.0 / float(spacing.min()) if spacing.size else 1.0 / float(f[0])
    N = int(round(period * rate))
    bins = np.round(f * period)
    if (N >= 2 and abs(N - period * rate) < 1e-6 * N and np.all(np.abs(f * period - bins) < 1e-6)
            and np.all(bins < N / 2) and np.all(bins > 0)):
        check_budget(N, MAX_SAMPLES, "samples of the road's period at the control rate")
        b = bins.astype(int)
        reps = -(-t.size // N)
        for j, dj in enumerate(tau):
            C = np.zeros(N // 2 + 1, complex)
            np.add.at(C, b, N * Z * np.exp(1j * (ph - w * dj)) / 2j)
            u[:, j] = np.tile(irfft(C, N), reps)[:t.size]
        return u
    check_budget(float(t.size) * f.size * len(tau), 2e9, "samples x lines x wheels of a road "
                 "of sines off its grid")
    step = max(1, 2_000_000 // max(1, f.size))
    for j, dj in enumerate(tau):
        for s in range(0, t.size, step):
            u[s:s + step, j] = np.sin(np.outer(t[s:s + step] - dj, w) + ph) @ Z
    return u


@one_blas_thread
def controlled(model, road, control, *, speed=None, duration=None,
               control_rate: float = CONTROL_RATE, converter=None, ct_at="wheel-hop",
               controller=None, unstable: str = "refuse", policy: str = "warn"):
    """A model's run on a road under a control law of its motors, with exact energy books.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters).
    road : as :func:`regensus.simulate` takes
        A spec, segments, a sampled road, a CSV path or an ISO 8608 realisation.
    control : Law or str
        ``LAW[:GAIN=VALUE,...]`` (:data:`~regensus.response.control.laws.LAWS`), e.g.
        ``skyhook:c_sky=2500``; with ``controller``, the law whose currents the controller's
        are added to (``open`` for none).
    speed : float, optional
        Vehicle speed [m/s]: each wheel's delay.
    duration : float, optional
        How long a bump road, or a road of sines, is run [s].
    control_rate : float
        Samples per second of the controller [Hz]; the currents are held between them.
    converter : Converter, optional
        The converter's limits (default semi-active, no current or power limit, lossless).
    ct_at : str or float
        The tires' damping held (:func:`regensus.response.timedomain.roads.ct_rule`).
    controller : (control.StateSpace or TransferFunction, names), optional
        A controller of your own from the named measurements (outputs of
        ``regensus.to_statespace(model, inputs="road+motor")``, e.g. ``acc_z_s``,
        ``velocity_suspension``) to the motors' currents [A], added to the law's.
    unstable : {"refuse", "run"}
        An unstable linear closed loop (active operation) is refused unless ``run``.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Simulation
        The histories (``current`` the held currents), the books in ``energy`` and the run's
        figures in ``control``.

    References
    ----------
    .. [1] D. Karnopp, M. J. Crosby and R. A. Harwood, "Vibration control using semi-active
       force generators", J. Eng. Ind. 96 (1974) 619-626 (skyhook).
    .. [2] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    .. [3] G. F. Franklin, J. D. Powell and M. L. Workman, Digital Control of Dynamic Systems,
       3rd ed., Addison-Wesley (1998), ch. 6 (the zero-order hold).
    """
    from ...model.catalogue import as_model

    m = as_model(model)
    if any(np.ndim(v) for v in m.values.values()):
        raise RegensusInputError("a controlled run takes scalar parameters")
    the_law = parse_law(control)
    rate, conv = check_run_options(control_rate, unstable, converter)
    from ..timedomain.roads import check_ct_rule, ct_rule

    check_ct_rule(ct_at)
    check_rate(m, rate)
    if speed is not None:
        from ...io.limits import SPEED

        check_range(speed, "speed", "m/s", SPEED)
    t, u, roads = road_samples(m, road, rate, speed, duration)
    f, c_t, how = ct_rule(m, roads, ct_at, policy)
    plant = ControlPlant(m, the_law, rate, conv, f, c_t, policy, controller, unstable)
    return run(plant, t, u, speed=speed, ct_how=how)


def run(plant: ControlPlant, t, u, *, speed=None, ct_how: str = ""):
    """Step ``plant`` over the road samples ``u`` on the grid ``t`` and keep its books."""
    from ..timedomain.result import Simulation
    from .stepping import run_steps

    p, fo, conv = plant, plant.forms, plant.converter
    n, nm, d, dt = p.n, p.nm, p.d, p.dt
    s = np.diff(u, axis=0) / dt
    w = np.ascontiguousarray(np.hstack([u[:-1], s]) @ p.Gu.T)
    steps = s.shape[0]
    X = np.empty((steps + 1, d))
    current = np.empty((steps, nm))
    c = p.controller
    bound = p.k_e / (p.R_m + conv.R_L_min)
    run_steps(p.Phi, p.Gi, w, np.zeros(d), np.ascontiguousarray(u), fo.K1, fo.K2, fo.a, fo.b,
              fo.gated, fo.V, p.k_e, p.R_m, bound, conv.mode == "semi-active", conv.i_max,
              conv.power_max, c["Ac"], c["Bc"], c["Cc"], c["Dc"], c["Cm"], c["Dm"], X,
              current)
    if not np.all(np.isfinite(X)):
        raise RegensusInputError("the controlled run diverged (the closed loop is unstable): "
                                 "lower the gains or use semi-active operation")
    Y = np.hstack([X[:-1], u[:-1], s, current])
    S = Y.T @ Y
    energy, figures = _books(p, X, u, s, current, Y, S, t)
    to_storage = figures.pop("storage_steps") / dt  # each step's mean power [W]
    q = X[:, :n]
    q_dot = X[:, n:2 * n] + u @ p.MCu.T
    held = np.vstack([current, current[-1:]])
    sim = Simulation(model=p.model, t=t, q=q, q_dot=q_dot, u=u, u_dot=np.vstack([s[:1], s]),
                     c_t=np.full(t.size, p.ss.c_t), energy=energy,
                     method=f"controlled: {p.law.label()} at {p.rate:g} Hz, {conv.mode} "
                            f"(exact between samples: currents held, road linear), c_t {ct_how}",
                     current=held, motor_force=held * p.k_f, speed=speed,
                     storage_power=np.vstack([to_storage, to_storage[-1:]]))
    sim.control = {"law": p.law.name, "gains": dict(p.law.gains), "control_rate": p.rate,
                   "converter": conv.to_dict(),
                   "measurements": list(c["measurements"]), **figures}
    return sim


def electric_figures(current, pe0, pe1, step_e, energy, T) -> dict:
    """A controlled run's figures of its currents, terminal powers (``pe0``, ``pe1`` at each
    step's start and end, held current) and books: peaks, lows and the books' residual."""
    return {"peak_current": float(np.max(np.abs(current))),
            "peak_electric_power": float(max(np.max(np.abs(pe0)), np.max(np.abs(pe1)))),
            "min_electric_power": float(np.min(pe0)),
            "min_electric_power_step_end": float(np.min(pe1)),
            "min_step_energy": float(step_e.min()),
            "books_residual": energy["books_residual"],
            "books_relative": abs(energy["books_residual"]) / max(
                abs(energy["e_in"]) + abs(energy["e_storage"]), 1e-300),
            "duration": T}


def _books(p: ControlPlant, X, u, s, current, Y, S, t):
    """The run's exact books and figures."""
    from ...model.solve import static_wheel_load
    from ..iso2631 import weighted_acceleration

    m = p.model
    G, H = m.stacked()
    k, c = m.coefficients(p.ss.c_t_frequency, "clamp", c_t=p.ss.c_t, without=("motor",))
    k = np.broadcast_to(k, (len(m.elements),))
    c = np.broadcast_to(c, (len(m.elements),))
    T = float(t[-1] - t[0])
    # every book is sum_k int y_k^T e^{A^T t} Q e^{A t} y_k dt = a^T P b for Q = a b^T, with
    # P = int_0^dt e^{A t} S e^{A^T t} dt (S = sum_k y_k y_k^T): one Van Loan integral for all
    P = block_weight(p.Aa.T, p.dt, S)

    def total(a, b=None):
        return float(a @ P @ (a if b is None else b))

    energy, e_in = {}, 0.0
    pu, ps, pi = p._positions()
    e_coil = e_conversion = 0.0
    Qelec = []  # each motor's terminal power as a form
    j = 0
    for i, e in enumerate(m.elements):
        if e.kind == "spring":
            continue
        r = p.rate_form(i)
        if e.kind == "motor":
            cur = p.current_form(j)
            energy[e.name] = p.k_f[j] * total(cur, r)
            e_coil += p.R_m[j] * total(cur)
            e_conversion += (p.k_f[j] - p.k_e[j]) * total(cur, r)
            Qelec.append(p.k_e[j] * np.outer(cur, r) - p.R_m[j] * np.outer(cur, cur))
            j += 1
            continue
        energy[e.name] = c[i] * total(r)
        if e.kind == "tire":
            road_rate = np.zeros(Y.shape[1])
            road_rate[ps.start + int(np.argmax(H[i]))] = 1.0
            force = k[i] * p.coordinate_form(i) + c[i] * r
            e_in -= total(force, road_rate)
    kind_totals(energy, m)
    energy["e_in"] = e_in
    n = p.n
    ends = [0, -1]  # the stored energy at the run's ends: masses and springs
    delta = X[ends, :n] @ G.T - u[ends] @ H.T
    q_dot = X[ends, n:2 * n] + u[ends] @ p.MCu.T
    stored = 0.5 * np.sum((q_dot @ p.M) * q_dot, axis=1) + 0.5 * np.sum(k * delta ** 2, axis=1)
    energy["stored_change"] = float(stored[-1] - stored[0])
    # each motor's terminal energy in each step [J], through its own converter
    step_e = np.stack([np.sum((Y @ block_weight(p.Aa, p.dt, Q)) * Y, axis=1) for Q in Qelec],
                      axis=1)
    storage, loss = p.converter.storage(step_e, p.dt)
    energy.update(e_coil=e_coil, e_conversion=e_conversion, e_electric=float(step_e.sum()),
                  e_converter=float(loss.sum()), e_storage=float(storage.sum()),
                  magnetic_change=0.0)
    energy["balance_residual"] = (e_in - energy["e_cs"] - energy["e_ct"] - energy["e_out"]
                                  - energy["stored_change"])
    energy["electrical_residual"] = (energy["e_out"] - e_coil - e_conversion
                                     - energy["e_electric"])
    energy["books_residual"] = (e_in - energy["e_cs"] - energy["e_ct"] - e_coil - e_conversion
                                - energy["e_converter"] - energy["e_storage"]
                                - energy["stored_change"])
    # figures: exact mean squares from the same forms, peaks at the samples
    acc = p.acceleration_forms()
    ci = m.dofs.index(m.comfort_dof)
    body_rms = float(np.sqrt(total(acc[ci]) / T))
    acc_samples = Y @ acc[ci]
    wk = weighted_acceleration(acc_samples, p.rate)
    tires = [i for i, e in enumerate(m.elements) if e.kind == "tire"]
    tire_rms, lift, ratio = [], 0.0, []
    for i in tires:
        form = k[i] * p.coordinate_form(i)
        rms = float(np.sqrt(total(form) / T))
        tire_rms.append(rms)
        static = float(static_wheel_load(m, m.elements[i]))
        ratio.append(rms / static)
        force = Y @ (form + c[i] * p.rate_form(i))
        lift = max(lift, float(np.sum(force >= static)) * p.dt)
    strokes = [i for i, e in enumerate(m.elements) if e.kind == "spring"
               and e.suspension != "seat"]
    stroke_rms = max(float(np.sqrt(total(p.coordinate_form(i)) / T)) for i in strokes)
    stroke_peak = float(np.max(np.abs(X[:, :n] @ G[strokes].T - u @ H[strokes].T)))
    v0 = X[:-1] @ p.forms.V[:, :p.d].T + u[:-1] @ p.forms.V[:, p.d:].T
    v1 = X[1:] @ p.forms.V[:, :p.d].T + u[1:] @ p.forms.V[:, p.d:].T
    pe0 = p.k_e * v0 * current - p.R_m * current ** 2
    pe1 = p.k_e * v1 * current - p.R_m * current ** 2
    figures = {
        "e_storage": energy["e_storage"], "p_storage": energy["e_storage"] / T,
        "p_electric": energy["e_electric"] / T, "p_out": energy["e_out"] / T,
        "body_acc_rms": body_rms,
        "body_acc_wk_rms": float(np.sqrt(np.mean(wk ** 2))),
        "tire_load_rms": max(tire_rms), "tire_load_ratio": max(ratio),
        "lift_off_time": lift, "stroke_rms": stroke_rms, "stroke_peak": stroke_peak,
        **electric_figures(current, pe0, pe1, step_e, energy, T),
    }
    figures["storage_steps"] = storage  # each motor's energy to the storage per step [J]
    return energy, figures
