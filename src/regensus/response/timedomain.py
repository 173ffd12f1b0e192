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

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..model.params import Params
from ..roads.signals import MIN_SAMPLES_PER_PERIOD, SampledRoad, SineSegment

__all__ = [
    "simulate_segments",
    "simulate_signal",
    "multisine_response",
    "Simulation",
    "ExactSegment",
    "LinearModel",
    "linear_model",
    "modes",
    "slowest_decay",
    "linear_recursion",
    "summarise_segment",
    "check_ct_rule",
    "resolve_ct",
]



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
    """Build the state space for a scalar parameter set and a tire damping ``c_t`` [N·s/m].

    Parameters
    ----------
    params : Params
        Scalar set.
    c_t : float
        Tire damping, held [N·s/m].
    inductance : float
        Coil inductance [H]; with one the coil current is a third state.

    Returns
    -------
    LinearModel
        ``A``, ``B`` (road height and velocity) and the state's names.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.2).
    """
    p = params
    if not p.is_scalar():
        raise RegensusInputError("the time-domain simulation takes a scalar parameter set")
    from ..io.limits import check_inductance

    inductance = check_inductance(inductance)
    from ..model import model

    # the model layer's matrices with the tire damping held at c_t: state [q, q'], inputs
    # [z_g, dz_g/dt]; with an inductance the motor leaves C and its coil current is a state
    # (force k_f i on the suspension, EMF k_e times its velocity)
    quarter = model("quarter", params=p)
    mats = quarter.matrices(c_t=c_t, without=("motor",) if inductance > 0 else ())
    K, C, Ku, Cu = mats["K"], mats["C"], mats["K_u"][:, 0], mats["C_u"][:, 0]
    Minv = np.linalg.inv(mats["M"])
    n = 2
    size = 2 * n + (1 if inductance > 0 else 0)
    A = np.zeros((size, size))
    A[:n, n:2 * n] = np.eye(n)
    A[n:2 * n, :n] = -Minv @ K
    A[n:2 * n, n:2 * n] = -Minv @ C
    B = np.zeros((size, 2))
    B[n:2 * n, 0] = Minv @ Ku
    B[n:2 * n, 1] = Minv @ Cu
    if inductance > 0:
        motor = quarter.motors()[0]
        g = quarter.connection(motor)[0]  # the motor's relative coordinate, z_s - z_t
        A[n:2 * n, 2 * n] = -Minv @ g * p.k_f  # its force k_f i opposes the stroke
        A[2 * n, n:2 * n] = p.k_e * g / inductance  # L di/dt = k_e v - (R_m + R_L) i
        A[2 * n, 2 * n] = -(p.R_m + p.R_L) / inductance
    return LinearModel(A=A, B=B, params=p, c_t=float(c_t), inductance=float(inductance))


def modes(params: Params, c_s=None, policy: str = "warn"):
    """Natural frequencies [Hz] and damping ratios [1] of the quarter car's two modes, from the
    model layer (:meth:`regensus.model.VehicleModel.modes`); ``c_s`` [N·s/m] may be an array
    of dampers: the results then have its shape plus a last axis of the two modes.

    Parameters
    ----------
    params : Params
        Scalar set.
    c_s : array_like, optional
        Dampers [N·s/m] instead of the set's.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    frequency : numpy.ndarray
        Natural frequencies [Hz], last axis the two modes.
    damping : numpy.ndarray
        Damping ratios [1].

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 5.
    """
    from ..model import model

    cs = np.atleast_1d(np.asarray(params.c_s if c_s is None else c_s, dtype=float))
    return model("quarter", params=params.replace(c_s=cs)).modes(policy)


def slowest_decay(model: LinearModel) -> float:
    """Decay rate of the slowest mode, ``-max Re(lambda)`` [1/s].

    Parameters
    ----------
    model : LinearModel
        The state space.

    Returns
    -------
    float
        ``-max Re(lambda)`` [1/s].

    References
    ----------
    .. [1] G. F. Franklin, J. D. Powell and A. Emami-Naeini, Feedback Control of Dynamic
       Systems, Pearson: modes of a state space.
    """
    return float(-np.max(np.linalg.eigvals(model.A).real))


def linear_recursion(Phi, x0, w):
    """``x[k+1] = Phi x[k] + w[k]`` for all k, returned as ``x[0..n]`` (shape (n+1, d)).

    Parameters
    ----------
    Phi : numpy.ndarray
        Transition matrix, shape (d, d).
    x0 : numpy.ndarray
        Initial state, shape (d,).
    w : numpy.ndarray
        Inputs per step, shape (n, d).

    Returns
    -------
    numpy.ndarray
        The states, shape (n + 1, d).

    References
    ----------
    .. [1] G. F. Franklin, J. D. Powell and M. L. Workman, Digital Control of Dynamic Systems,
       3rd ed., Addison-Wesley (1998), ch. 6; run mode by mode (``scipy.signal.lfilter``).
    """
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


@dataclass(repr=False)
class Simulation(Labelled):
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
    #: the exact solution of each sine segment (empty for a sampled road)
    exact: list = field(default_factory=list)

    ROWS = ("time",)
    #: the time series of :meth:`to_xarray`: name -> (unit, long name)
    SERIES = {
        "z_g": ("m", "road height"), "z_s": ("m", "body displacement"),
        "z_t": ("m", "wheel displacement"), "v_s": ("m/s", "body velocity"),
        "v_t": ("m/s", "wheel velocity"), "v_g": ("m/s", "road velocity"),
        "body_acc": ("m/s^2", "body acceleration"), "c_t": ("N·s/m", "tire damping"),
        "stroke": ("m", "suspension stroke"), "tire_load": ("N", "tire dynamic load"),
        "p_cs": ("W", "power of the hydraulic damper"), "p_ct": ("W", "power of the tire damping"),
        "p_out": ("W", "mechanical power of the motor"), "p_in": ("W", "power from the road"),
    }

    def to_xarray(self):
        """The history as an ``xarray.Dataset`` along ``time``, with the energy books.

        Returns
        -------
        xarray.Dataset
            The time series of :attr:`SERIES` (and the coil current with an inductance), the
            energy totals of :meth:`energy_totals` as scalars [J].
        """
        from ..io.labelled import dataset, var

        d = ("time",)
        variables = {k: var(d, np.broadcast_to(getattr(self, k), self.t.shape), unit, long_name)
                     for k, (unit, long_name) in self.SERIES.items()}
        if self.current is not None:
            variables["current"] = var(d, self.current, "A", "coil current")
        for k, v in self.energy_totals().items():
            variables[k] = var((), v, "J", f"energy book: {k}")
        return dataset(variables, {"time": var(d, self.t, "s", "time")}, {
            "title": "regensus time-domain simulation of the quarter car",
            "method": self.method, "parameter_set": self.params.name,
            "inductance_H": float(self.inductance),
            "segments": [{k: v for k, v in s.items() if not isinstance(v, dict)}
                         for s in self.segments]})

    def headline(self) -> dict:
        e = self.energy_totals()
        return {"duration": (float(self.t[-1] - self.t[0]), "s"), "samples": (self.t.size, ""),
                "e_in": (e["e_in"], "J"), "e_out": (e["e_out"], "J"),
                "balance_residual": (e["balance_residual"], "J")}

    def plot(self, ax=None):
        """Fig. 5: road, body acceleration and tire load (see
        :func:`regensus.output.plots.fig5_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import fig5_figure

        return fig5_figure(self, ax=ax)

    @property
    def stroke(self):
        """Suspension stroke ``z_s - z_t`` [m]."""
        return self.z_s - self.z_t

    @property
    def stroke_velocity(self):
        """``dz_s/dt - dz_t/dt`` [m/s]."""
        return self.v_s - self.v_t

    def mechanics(self, c_t: float):
        """The model layer's quarter car with the tire damping held at ``c_t`` [N·s/m]
        (:func:`regensus.model.loaded.loaded_mechanics`): the energy terms below are its
        element powers. One per distinct ``c_t`` of the run (a segment's), kept."""
        cache = self.__dict__.setdefault("_mechanics", {})
        if c_t not in cache:
            from ..model import model
            from ..model.loaded import loaded_mechanics

            cache[c_t] = loaded_mechanics(model("quarter", params=self.params), c_t=c_t)
        return cache[c_t]

    def _state(self, sl=slice(None)):
        """``(q, q', u, u')`` of the samples ``sl``, each (samples, n)."""
        return (np.stack([self.z_s[sl], self.z_t[sl]], axis=-1),
                np.stack([self.v_s[sl], self.v_t[sl]], axis=-1),
                np.broadcast_to(self.z_g, self.t.shape)[sl, None],
                np.broadcast_to(self.v_g, self.t.shape)[sl, None])

    def by_tire_damping(self, fn, sl=slice(None), ct_sl=None, road_velocity=None, extra=()):
        """``fn(mechanics, q, q', u, u', *extra)`` over the samples ``sl``, each group of
        samples with one tire damping through its own mechanics (a batch of one case, the
        samples along it); the results put back in sample order. ``ct_sl`` picks the tire
        damping of each sample (default ``sl``); ``road_velocity`` replaces ``u'`` (a held
        road's step); ``extra`` are further per-sample arrays (samples, k)."""
        ct = np.broadcast_to(np.asarray(self.c_t, float), self.t.shape)[
            sl if ct_sl is None else ct_sl]
        q, qd, u, ud = self._state(sl)
        if road_velocity is not None:
            ud = road_velocity
        out = None
        for value in np.unique(ct):
            idx = np.flatnonzero(ct == value)
            res = fn(self.mechanics(float(value)), q[None, idx], qd[None, idx], u[None, idx],
                     ud[None, idx], *(x[None, idx] for x in extra))
            res = res if isinstance(res, tuple) else (res,)
            if out is None:
                out = [np.empty(ct.shape + np.shape(r)[2:]) for r in res]
            for o, r in zip(out, res):
                o[idx] = r[0]
        return tuple(out) if len(out) > 1 else out[0]

    @cached_property
    def _powers(self):
        return self.by_tire_damping(lambda m, q, qd, u, ud: m.powers(q, qd, u, ud))

    @cached_property
    def tire_load(self):
        """Tire dynamic load ``k_t (z_t - z_g)`` [N]."""
        return self.by_tire_damping(lambda m, q, qd, u, ud: m.tire_load(q, u))[:, 0]

    @cached_property
    def tire_force(self):
        """Tire dynamic force ``k_t delta + c_t delta'`` [N]."""
        return self.by_tire_damping(lambda m, q, qd, u, ud: m.tire_force(q, qd, u, ud))[:, 0]

    @property
    def p_cs(self):
        return self._powers[1]

    @property
    def motor_force(self):
        """The motor's force along the stroke [N]: ``k_f i`` with a coil inductance, the
        model's ``c_eq`` times the stroke velocity without."""
        if self.current is not None:
            return self.params.k_f * self.current
        from ..model import model

        quarter = model("quarter", params=self.params)
        return quarter.coefficient(quarter.motors()[0])[1] * self.stroke_velocity

    @property
    def p_out(self):
        return self.motor_force * self.stroke_velocity

    @property
    def p_ct(self):
        return self._powers[2]

    @property
    def p_in(self):
        return self._powers[0]

    @property
    def stored_energy(self):
        """Mechanical energy: kinetic and elastic [J] (the coil's magnetic energy is electrical:
        :attr:`magnetic_energy`)."""
        return self.by_tire_damping(lambda m, q, qd, u, ud: m.stored(q, qd, u))

    @property
    def magnetic_energy(self):
        """Energy in the coil's inductance, ``L i^2 / 2`` [J] (0 without one)."""
        if self.current is None:
            return np.zeros_like(self.t)
        return 0.5 * self.inductance * self.current ** 2

    def energy_totals(self) -> dict:
        """Energies over the run [J] and the residuals of the two books.

        - mechanical: ``e_in = e_cs + e_ct + e_out + stored_change`` (kinetic and elastic);
        - electrical: ``(k_e / k_f) e_out = e_joule + magnetic_change`` (coil and load
          resistance, the inductance's energy).

        Sine segments are integrated exactly (:class:`ExactSegment`); a road height jump between
        segments adds its work on the tire spring to ``e_in`` (``e_in_jumps``). A sampled road's
        powers are integrated from the samples (trapezoidal rule; with a first-order hold the
        road velocity is constant within each step and is used so, second-order accurate).
        """
        p = self.params
        if self.exact:
            keys = ("p_in", "p_cs", "p_ct", "p_out", "p_electric", "p_joule")
            tot = {k: sum(seg.integral(k, 0.0, seg.duration) for seg in self.exact)
                   for k in keys}
            jumps = sum(seg.jump_work for seg in self.exact)
            e_in, e_ct = tot["p_in"] + jumps, tot["p_ct"]
            e_cs, e_out = tot["p_cs"], tot["p_out"]
            e_el, e_joule = tot["p_electric"], tot["p_joule"]
        else:
            def integral(y):
                return float(np.trapezoid(y, self.t))

            jumps = 0.0
            if self.v_g_step is None:
                e_in, e_ct = integral(self.p_in), integral(self.p_ct)
            else:
                # the road velocity is the step's s at both ends of each step
                s = self.v_g_step[:, None]
                dt = np.diff(self.t)
                # both ends of a step with the step's tire damping (that of its start)
                ends = [self.by_tire_damping(lambda m, q, qd, u, ud: m.powers(q, qd, u, ud),
                                             sl, ct_sl=slice(None, -1), road_velocity=s)
                        for sl in (slice(None, -1), slice(1, None))]
                e_in = float(np.sum(0.5 * (ends[0][0] + ends[1][0]) * dt))
                e_ct = float(np.sum(0.5 * (ends[0][2] + ends[1][2]) * dt))
            e_cs, e_out = integral(self.p_cs), integral(self.p_out)
            if self.current is None:
                e_el = e_joule = e_out * float(p.electric_share)
            else:
                e_el = integral(p.k_e * self.current * self.stroke_velocity)
                e_joule = integral((p.R_m + p.R_L) * self.current ** 2)
        e = self.stored_energy
        mag = self.magnetic_energy
        out = {"e_in": e_in, "e_in_jumps": jumps, "e_cs": e_cs, "e_ct": e_ct, "e_out": e_out,
               "stored_change": float(e[-1] - e[0]), "e_electric": e_el, "e_joule": e_joule,
               "e_load": e_joule * float(p.load_share),
               "magnetic_change": float(mag[-1] - mag[0])}
        out["balance_residual"] = out["e_in"] - out["e_cs"] - out["e_ct"] - out["e_out"] - \
            out["stored_change"]
        out["electrical_residual"] = (out["e_out"] * float(p.electric_share) - out["e_joule"]
                                      - out["magnetic_change"])
        return out


def _window_integral(t, y, ta, tb):
    """Integral of the samples ``y(t)`` over ``[ta, tb]`` by the trapezoidal rule, the window's
    ends interpolated (so that a mean and an RMS over one window use the same points)."""
    inside = (t > ta) & (t < tb)
    tt = np.concatenate([[ta], t[inside], [tb]])
    yy = np.concatenate([[np.interp(ta, t, y)], y[inside], [np.interp(tb, t, y)]])
    return float(np.trapezoid(yy, tt))


SETTLE_DECAY = 12.0  #: transients are taken as gone after exp(-12) ~ 6e-6 of their size
#: the RMS figures of a segment summary; the mean powers are the keys of ExactSegment.POWERS
RMS_KEYS = ("body_acc", "tire_load", "stroke", "stroke_velocity")


def _window(t0, t1, frequency, settle):
    """The summary window ``[ta, tb]``: whole periods after the transients, ending at ``t1``."""
    start = t0 + min(settle, 0.5 * (t1 - t0))
    if frequency:
        periods = np.floor((t1 - start) * frequency)
        if periods < 1:
            periods = max(1.0, np.floor((t1 - t0) * frequency))
        return t1 - periods / frequency, t1
    return start, t1


def summarise_segment(sim: Simulation, t0, t1, frequency=None, model=None, exact=None) -> dict:
    """Steady-state summaries of ``[t0, t1]``: RMS values and mean powers over the same whole
    periods after the transients.

    With the segment's exact solution (``exact``) every figure is an exact integral over the
    window; otherwise both come from the samples, over the same interpolated window.

    Parameters
    ----------
    sim : Simulation
        The history.
    t0, t1 : float
        The segment [s].
    frequency : float, optional
        Its frequency [Hz]: the window is then whole periods.
    model : LinearModel, optional
        The state space: the transients' decay sets where the window starts.
    exact : ExactSegment, optional
        The segment's exact solution.

    Returns
    -------
    dict
        The window [s], whether it settled, RMS body acceleration [m/s^2], tire load [N],
        stroke [m] and stroke velocity [m/s], mean powers [W], the peak tire force [N], the
        lift-off flag, ``eta`` and the load's share of the road's power.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (4.1) (a time mean; docs/model.md, reading 3).
    """
    settle = SETTLE_DECAY / slowest_decay(model) if model is not None else 0.0
    ta, tb = _window(t0, t1, frequency, settle)
    p = sim.params
    span = tb - ta
    if exact is not None:
        a, b = ta - exact.t_start, tb - exact.t_start

        def mean(key):
            return exact.integral(key, a, b) / span
    else:
        samples = {"body_acc": sim.body_acc, "tire_load": sim.tire_load, "stroke": sim.stroke,
                   "stroke_velocity": sim.stroke_velocity, "p_cs": sim.p_cs, "p_ct": sim.p_ct,
                   "p_out": sim.p_out, "p_in": sim.p_in}
        if sim.current is not None:
            samples["p_joule"] = (p.R_m + p.R_L) * sim.current ** 2

        def mean(key):
            if key.endswith("_sq"):
                return _window_integral(sim.t, samples[key[:-3]] ** 2, ta, tb) / span
            if key == "p_joule" and sim.current is None:
                return mean("p_out") * float(p.electric_share)
            return _window_integral(sim.t, samples[key], ta, tb) / span
    rms = {k: float(np.sqrt(max(mean(k + "_sq"), 0.0))) for k in RMS_KEYS}
    inside = (sim.t >= ta) & (sim.t <= tb)
    force = sim.tire_force[inside]
    force_peak = float(np.max(np.abs(force))) if force.size else 0.0
    powers = {k: float(mean(k)) for k in ("p_cs", "p_ct", "p_out", "p_in")}
    powers["p_load"] = float(mean("p_joule")) * float(p.load_share)
    total = powers["p_cs"] + powers["p_ct"] + powers["p_out"]
    return {"window_s": [float(ta), float(tb)], "settled": bool(ta - t0 >= settle),
            **{f"{k}_rms": v for k, v in rms.items()}, **powers,
            "tire_force_peak": force_peak,
            "lift_off": bool(force_peak >= float(p.static_wheel_load)),
            "load_recovery": powers["p_load"] / powers["p_in"] if powers["p_in"] > 0 else None,
            "eta": powers["p_out"] / total if total > 0 else None}


def _sym(a, b):
    return 0.5 * (np.outer(a, b) + np.outer(b, a))


class ExactSegment:
    """The exact solution of one sine segment as a sum of exponentials.

    The signal vector ``y = [state..., z_g, dz_g/dt]`` is ``sum_i C_i exp(s_i tau)`` on
    ``0 <= tau <= duration``, with ``s = (j w, -j w, lambda_1..lambda_n)``: the steady harmonic
    and the free response of each mode. Every power and every squared output is a quadratic form
    ``y^T Q y``, so its integral over any window is the closed form
    ``sum_ij C_i^T Q C_j (e^{(s_i+s_j) b} - e^{(s_i+s_j) a}) / (s_i + s_j)``: the energy books
    and window means carry no quadrature error.
    """

    #: the quadratic forms: powers [W] and squared outputs
    POWERS = ("p_in", "p_cs", "p_ct", "p_out", "p_electric", "p_joule")

    def __init__(self, model: LinearModel, X, road_phasor, omega, c, V, lam, t_start,
                 duration, jump_work=0.0):
        n = model.A.shape[0]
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
        self.forms = _quadratic_forms(model)

    def integral(self, key: str, a: float, b: float) -> float:
        """``integral_a^b`` of the quantity ``key`` (a power, or an output name + ``_sq``)
        over segment time ``tau`` in ``[a, b]`` [its unit times s]."""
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


def _quadratic_forms(model: LinearModel) -> dict:
    """Every power and squared output of the model as a quadratic form of ``[x, z_g, v_g]``.

    Built from the model layer's elements (:mod:`regensus.model.vehicles`): each element acts
    on ``delta = G q - H u``, whose rate is ``G q' - H u'``; a damper or a motor dissipates
    ``c (G q' - H u')^2``, a tire ``c_t`` times the same, and the road delivers
    ``-(k_t delta + c_t delta') u'`` at the tire. With a coil inductance the motor's mechanical
    power is ``k_f i`` times its rate, its electrical power ``k_e i`` times it, and the coil and
    load heat as ``(R_m + R_L) i^2``; without one the motor is the damper ``c_eq`` and its
    electrical share is ``k_e / k_f`` (:mod:`regensus.model.motor`).
    """
    from ..model import model as vehicle

    p = model.params
    n = model.A.shape[0]  # the state [q, q'] (and the coil current)
    nq = 2
    d = n + 2
    quarter = vehicle("quarter", params=p)
    G, H = quarter.stacked()
    k, c = quarter.coefficients(c_t=model.c_t)
    names = [e.name for e in quarter.elements]

    def coordinate(i):  # delta of element i over [x, u, u']
        v = np.zeros(d)
        v[:nq] = G[i]
        v[n] = -H[i, 0]
        return v

    def rate(i):  # its rate
        v = np.zeros(d)
        v[nq:2 * nq] = G[i]
        v[n + 1] = -H[i, 0]
        return v

    road_rate = np.zeros(d)
    road_rate[n + 1] = 1.0
    i_tire, i_damper, i_motor, i_spring = (names.index(x) for x in
                                            ("tire", "damper", "motor", "spring"))
    tire_force = -(k[i_tire] * coordinate(i_tire) + c[i_tire] * rate(i_tire))  # from the road
    forms = {"p_cs": c[i_damper] * np.outer(rate(i_damper), rate(i_damper)),
             "p_ct": c[i_tire] * np.outer(rate(i_tire), rate(i_tire)),
             "p_in": _sym(tire_force, road_rate)}
    if model.inductance > 0:
        current = np.zeros(d)
        current[2 * nq] = 1.0
        forms["p_out"] = p.k_f * _sym(current, rate(i_motor))
        forms["p_electric"] = p.k_e * _sym(current, rate(i_motor))
        forms["p_joule"] = (p.R_m + p.R_L) * np.outer(current, current)
    else:
        forms["p_out"] = c[i_motor] * np.outer(rate(i_motor), rate(i_motor))
        forms["p_electric"] = forms["p_joule"] = forms["p_out"] * float(p.electric_share)
    acc = np.zeros(d)
    acc[:n] = model.A[2]
    outputs = {"body_acc": acc, "tire_load": k[i_tire] * coordinate(i_tire),
               "stroke": coordinate(i_spring), "stroke_velocity": rate(i_spring)}
    forms.update({f"{key}_sq": np.outer(v, v) for key, v in outputs.items()})
    return forms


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

    Returns
    -------
    Simulation
        The time history, the exact solution of each segment and its steady summary.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.2) and Fig. 5 (see docs/model.md, reading 3).
    .. [2] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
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
    from ..io.limits import MAX_SAMPLES, check_budget
    from ..roads.signals import segment_phases

    check_budget(sum(seg.duration for seg in segments) / dt + 1, MAX_SAMPLES,
                 "time samples (duration / dt)", "shorten the road or take a larger --dt")
    pieces, summaries, exact, t_start = [], [], [], 0.0
    from .harmonic import harmonic_response

    phases = segment_phases(segments)
    for k, (seg, (phase, jump)) in enumerate(zip(segments, phases)):
        n = int(round(seg.duration / dt))
        if abs(n * dt - seg.duration) > 1e-9 * seg.duration:
            raise RegensusInputError(
                f"segment {k + 1}: duration {seg.duration:g} s is not a whole number of "
                f"steps dt = {dt:g} s")
        if jump:
            warnings.warn(
                f"the road jumps by {jump * 1000:.3g} mm at t = {t_start:g} s: segment {k + 1}'s "
                f"amplitude {seg.amplitude * 1000:g} mm does not reach the height the road has "
                "there; the jump's work on the tire spring is booked in e_in", UserWarning,
                stacklevel=2)
        c_t = float(p.tire_damping(seg.frequency, policy=policy))
        model = linear_model(p, c_t, inductance)
        tau = np.arange(n + 1) * dt
        w = 2 * np.pi * seg.frequency
        # the steady harmonic: state phasor X with x_p(t) = Im{X e^{j w t}} for the road
        # z_g = Z sin(w t + phase) = Im{Zc e^{j w t}}, Zc = Z e^{j phase}
        Zc = seg.amplitude * np.exp(1j * phase)
        M = model.A - 1j * w * np.eye(n_state)
        X = np.linalg.solve(-M, model.B @ np.array([Zc, 1j * w * Zc]))
        xp = (X[None, :] * np.exp(1j * w * tau)[:, None]).imag
        lam, V = np.linalg.eig(model.A)
        c = np.linalg.solve(V, x - xp[0])
        xh = ((np.exp(np.outer(tau, lam)) * c) @ V.T).real  # sum_k V[:, k] e^(lam_k t) c_k
        xs = xp + xh
        zg = seg.amplitude * np.sin(w * tau + phase)
        vg = seg.amplitude * w * np.cos(w * tau + phase)
        jump_work = 0.0
        if jump:  # the tire spring's energy changes at the jump, the wheel not yet moved
            from ..model import model as vehicle
            from ..model.loaded import loaded_mechanics

            mech = loaded_mechanics(vehicle("quarter", params=p), c_t=c_t)
            q, qd = x[None, :2], x[None, 2:4]
            jump_work = float(mech.stored(q, qd, np.array([[zg[0]]]))[0]
                              - mech.stored(q, qd, np.array([[zg[0] - jump]]))[0])
        exact.append(ExactSegment(model, X, Zc, w, c, V, lam, t_start, seg.duration,
                                  jump_work))
        part = dict(t=t_start + tau, x=xs, z_g=zg, v_g=vg, c_t=np.full(n + 1, c_t))
        pieces.append(part if k == 0 else {key: v[1:] for key, v in part.items()})
        summaries.append(dict(index=k, frequency=seg.frequency, amplitude=seg.amplitude,
                              duration=seg.duration, t_start=t_start,
                              t_end=t_start + seg.duration, phase=float(phase),
                              height_jump=float(jump), c_t=c_t, inductance=inductance,
                              model=model))
        x = xs[-1]
        t_start += seg.duration
    sim = _assemble(p, pieces, inductance, "exact (harmonic + free response per segment)")
    sim.exact = exact
    for s, ex in zip(summaries, exact):
        model = s.pop("model")
        s.update(summarise_segment(sim, s["t_start"], s["t_end"], s["frequency"], model, ex))
        harm = harmonic_response(p, s["frequency"], s["amplitude"], policy=policy)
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
    sim = Simulation(t=t, z_g=zg, z_s=zs, z_t=zt, v_s=vs, v_t=vt, v_g=vg, body_acc=None,
                     c_t=ct, params=p, current=cur, inductance=float(inductance),
                     method=method)
    # the model layer's equations, the motor's force k_f i or c_eq v along the stroke
    sim.body_acc = sim.by_tire_damping(
        lambda m, q, qd, u, ud, F: m.acceleration(q, qd, u, ud, F),
        extra=(sim.motor_force[:, None],))[:, 0]
    return sim


def check_ct_rule(rule: str) -> str:
    """Check the form of a ``c_t`` rule (``dominant``, ``frequency:F``, ``value:C``) before it is
    needed, so that a bad rule is refused even on a road that does not use it.

    Parameters
    ----------
    rule : str
        ``dominant``, ``frequency:F`` [Hz] or ``value:C`` [N·s/m].

    Returns
    -------
    str
        The rule, checked.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.1): ``c_t`` depends on the frequency.
    """
    if rule == "dominant":
        return rule
    kind, _, val = str(rule).partition(":")
    try:
        v = float(val)
    except ValueError:
        v = float("nan")
    from ..io.limits import DAMPING, FREQUENCY

    lo, hi = FREQUENCY if kind == "frequency" else DAMPING
    if kind in ("frequency", "value") and np.isfinite(v) and lo <= v <= hi:
        return rule
    raise RegensusInputError(
        f"ct rule {rule!r}: use dominant, frequency:F (Hz, {FREQUENCY[0]:g} to "
        f"{FREQUENCY[1]:g}) or value:C (N·s/m, {DAMPING[0]:g} to {DAMPING[1]:g})")


def resolve_ct(params: Params, road: SampledRoad, rule: str = "dominant", policy="warn"):
    """``c_t`` [N·s/m] for a sampled road, by the rule: ``dominant`` (the law at the signal's
    dominant frequency), ``frequency:F`` (the law at F Hz) or ``value:C`` (C N·s/m).

    Parameters
    ----------
    params : Params
        Scalar set.
    road : SampledRoad
        The road.
    rule : str
        The rule (:func:`check_ct_rule`).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    float
        ``c_t`` [N·s/m].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.1).
    """
    p = params
    check_ct_rule(rule)
    if rule == "dominant":
        f = road.dominant_frequency()
        if f <= 0:
            raise RegensusInputError("ct rule 'dominant': the road has no oscillating content")
        return float(p.tire_damping(f, policy=policy)), \
            f"law at the dominant frequency {f:.4g} Hz"
    kind, _, val = rule.partition(":")
    try:
        v = float(val)
    except ValueError:
        v = float("nan")
    if kind in ("frequency", "value") and np.isfinite(v) and v >= (0 if kind == "value" else 1e-12):
        if kind == "frequency":
            return float(p.tire_damping(v, policy=policy)), \
                f"law at {v:g} Hz"
        return v, f"fixed {v:g} N·s/m"
    raise RegensusInputError(
        f"ct rule {rule!r}: use dominant, frequency:F (Hz, > 0) or value:C (N·s/m, >= 0)")


def simulate_signal(params: Params, road: SampledRoad, ct_rule: str = "dominant",
                    inductance: float = 0.0, policy: str = "warn", x0=None) -> Simulation:
    """Response to a sampled road by first-order-hold discretisation (see module docstring).

    Parameters
    ----------
    params : Params
        Scalar set.
    road : SampledRoad
        The road, uniformly sampled.
    ct_rule : str
        How the tire damping is chosen (:func:`resolve_ct`).
    inductance : float
        Coil inductance [H] (0: the motor as the damper ``c_eq``).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    x0 : array, optional
        Initial state (default: at rest).

    Returns
    -------
    Simulation

    References
    ----------
    .. [1] G. F. Franklin, J. D. Powell and M. L. Workman, Digital Control of Dynamic Systems,
       3rd ed., Addison-Wesley (1998), sec. 6.3 (the triangle-hold equivalent).
    .. [2] C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
       Autom. Control 23 (1978) 395-404.
    """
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
    x = linear_recursion(Phi, x_init, w)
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

    Each line has its own ``c_t(f_i)`` (the reason the paper set random roads aside, docs/model.md
    item 7). Returns ``z_g, z_s, z_t, body_acc, tire_load, stroke, stroke_velocity`` [SI] and the
    instantaneous ``p_cs, p_ct, p_out, p_in`` [W] on the times ``t`` [s]; ``p_ct`` is the tire
    damping force (each line with its own ``c_t``) times the tire's velocity, whose time mean is
    the sum of the lines' dissipations.

    Parameters
    ----------
    params : Params
        Scalar set.
    frequency, amplitude, phase : array_like
        The road's lines [Hz], [m], [rad].
    t : array_like
        Sample times [s].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    chunk : int
        Samples x lines evaluated at once (memory).

    Returns
    -------
    dict
        The histories named above, on ``t``.

    References
    ----------
    .. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
       applications", J. Sound Vib. 25 (1972) 111-128.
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
    from ..model import model as vehicle
    from ..model.loaded import loaded_mechanics

    # the model layer's elements on the superposed histories; the tire's damping force is the
    # sum over the lines (each its own c_t), so its power and the road's use that sum
    quarter = vehicle("quarter", params=params)
    mech = loaded_mechanics(quarter, c_t=0.0)
    q = np.stack([series["z_s"], series["z_t"]], axis=-1)[None]
    qd = np.stack([series["v_s"], series["v_t"]], axis=-1)[None]
    u, ud = series["z_g"][None, :, None], series["v_g"][None, :, None]
    stroke_v = mech.stroke_velocity(qd)[0, :, 0]
    _, p_cs, _ = mech.powers(q, qd, u, ud)
    tire_load = mech.tire_load(q, u)[0, :, 0]
    c_eq = quarter.coefficient(quarter.motors()[0])[1]
    return {
        "t": t, "z_g": series["z_g"], "z_s": series["z_s"], "z_t": series["z_t"],
        "body_acc": acc, "tire_load": tire_load,
        "stroke": mech.delta(q, u)[0, :, quarter.elements.index(
            next(e for e in quarter.elements if e.kind == "spring"))],
        "stroke_velocity": stroke_v, "p_cs": p_cs[0], "p_out": c_eq * stroke_v ** 2,
        # the frequency-dependent tire damper's force times its velocity: exact in the mean
        "p_ct": ct_force * (series["v_g"] - series["v_t"]),
        "p_in": (ct_force - tire_load) * series["v_g"],
        "tire_damping_force": ct_force,
    }
