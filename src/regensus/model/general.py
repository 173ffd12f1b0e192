"""The general harmonic solver and the multi-input random-road response of any vehicle model.

For road inputs ``u_j = Re{U_j e^{j w t}}`` the steady state is the batched complex solve

``(K - w^2 M + j w C(f)) X = (K_u + j w C_u(f)) U``

over any broadcast grid of frequencies and parameters (NumPy's batched ``solve``). From ``X``
each element's relative coordinate ``delta = G X - H U`` gives its mean power
``c w^2 |delta|^2 / 2`` [W]; the road's power per wheel is computed independently from the tire
force, and the balance ``sum P_in = sum of the dissipations`` holds to rounding (tested).

A harmonic road wave of amplitude ``Z`` reaches wheel ``j`` after the delay ``tau_j`` (its
distance behind the front axle over the speed): ``U_j = Z e^{-j w tau_j}``. A random road
(ISO 8608, :mod:`regensus.random_road`) is a cross-spectral matrix of the inputs,
``S_jk(f) = G_z(f) gamma_jk(f) e^{-j w (tau_j - tau_k)}``, with ``gamma`` the coherence of the
two wheel tracks (:func:`track_coherence`); every mean power and mean square is
``integral T S T^H df`` with ``T`` the transfer from the inputs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import RegensusInputError
from ..labelled import Labelled
from ..limits import AMPLITUDE, SPEED, check_range
from ..tire import check_frequency
from .vehicles import VehicleModel

__all__ = [
    "harmonic_general",
    "GeneralResponse",
    "transfer",
    "static_transfer",
    "wheel_delays",
    "track_coherence",
    "random_road_general",
    "GeneralRandomResponse",
    "static_wheel_load",
]



@dataclass(repr=False)
class GeneralResponse(Labelled):
    """Steady response of a vehicle model to a harmonic road; every array broadcasts over the
    frequency and parameter grid.

    Amplitudes are peaks; powers are means [W].
    """

    model: VehicleModel
    frequency: np.ndarray  #: [Hz]
    amplitude: np.ndarray  #: road amplitude Z [m]
    X: np.ndarray  #: complex DOF amplitudes, last axis the DOFs [m or rad]
    delta: dict  #: element name -> complex relative coordinate [m]
    power: dict  #: element name -> mean power [W]
    road_power: dict  #: input name -> mean power the road delivers there [W]
    c_t: dict = field(default_factory=dict)  #: tire name -> tire damping [N·s/m]

    @property
    def omega(self):
        return 2 * np.pi * np.asarray(self.frequency)

    def displacement(self, dof: str):
        """Amplitude of a coordinate [m or rad]."""
        return np.abs(self.X[..., self.model.dofs.index(dof)])

    def velocity(self, dof: str):
        """Velocity amplitude [m/s or rad/s]."""
        return self.omega * self.displacement(dof)

    def acceleration(self, dof: str):
        """Acceleration amplitude [m/s^2 or rad/s^2]."""
        return self.omega ** 2 * self.displacement(dof)

    def _kind(self, kind):
        return [e for e in self.model.elements if e.kind == kind]

    def total(self, kind: str):
        """Summed mean power of every element of a kind [W]."""
        parts = [self.power[e.name] for e in self._kind(kind)]
        return sum(parts) if parts else np.zeros(np.shape(self.frequency))

    @property
    def p_motor(self):
        """Mechanical power taken by all motors [W]."""
        return self.total("motor")

    @property
    def p_damper(self):
        """Power dissipated in all hydraulic dampers [W] (the seat's included)."""
        return self.total("damper")

    @property
    def p_tire(self):
        """Power dissipated in all tires' damping [W]."""
        return self.total("tire")

    @property
    def p_in(self):
        """Power the road delivers to the vehicle [W]."""
        return sum(self.road_power.values())

    @property
    def eta(self):
        """The vehicle's energy efficiency, motors over all dissipation [1] (Eq. 3.6)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.p_motor / (self.p_motor + self.p_damper + self.p_tire)

    def tire_load(self, tire: str):
        """Dynamic load amplitude of a tire's spring, ``k_t |delta|`` [N]."""
        e = _element(self.model, tire)
        k, _ = self.model.coefficient(e, self.frequency)
        return np.asarray(k) * np.abs(self.delta[tire])

    def tire_force(self, tire: str):
        """Total dynamic tire force amplitude ``|k_t + j w c_t| |delta|`` [N]."""
        e = _element(self.model, tire)
        k = np.asarray(self.model.coefficient(e, self.frequency)[0])
        return np.abs(k + 1j * self.omega * self.c_t[tire]) * np.abs(self.delta[tire])

    def stroke(self, suspension: str = ""):
        """Suspension stroke amplitude [m] (``""`` for the quarter car)."""
        name = "spring" + (f"_{suspension}" if suspension else "")
        return np.abs(self.delta[name])

    def quarter_metrics(self) -> dict:
        """For the quarter car, the closed form's outputs (``harmonic.KERNEL_KEYS``)."""
        if self.model.name != "quarter":
            raise RegensusInputError("quarter_metrics is for the quarter car")
        return {"eta": self.eta, "p_cs": self.power["damper"], "p_ct": self.power["tire"],
                "p_out": self.power["motor"], "p_in": self.p_in,
                "body_acc_peak": self.acceleration("z_s"),
                "tire_load_peak": self.tire_load("tire"),
                "tire_force_peak": self.tire_force("tire"), "stroke_peak": self.stroke()}

    ROWS = "eta"

    def to_xarray(self):
        """The response as an ``xarray.Dataset``.

        The grid's axes are named after the inputs that vary along them (``frequency``, a
        swept parameter such as ``c_s_front``); per-element, per-DOF, per-tire and
        per-suspension quantities add an ``element``, ``dof``, ``tire`` or ``suspension`` axis.

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``.
        """
        from ..labelled import broadcast_axes, dataset, stack, var

        m = self.model
        shape = tuple(np.shape(self.X)[:-1])
        shape = np.broadcast_shapes(shape, np.shape(self.frequency), np.shape(self.amplitude))
        fields = m.fields()
        inputs = {"frequency": (self.frequency, "Hz", "excitation frequency"),
                  "amplitude": (self.amplitude, "m", "road amplitude Z")}
        for k, v in m.values.items():
            if np.ndim(v):
                inputs[k] = (v, fields[k].unit, fields[k].description)
        dims, coords = broadcast_axes(shape, inputs)
        dofs = list(m.dofs)
        coords["dof"] = var(("dof",), dofs)
        coords["dof_unit"] = var(("dof",), list(m.dof_units))
        disp = np.broadcast_to(np.abs(self.X), shape + (len(dofs),))
        w = np.asarray(self.omega).reshape(np.shape(self.omega) + (1,))
        variables = {
            "displacement": var(dims + ("dof",), disp, "m or rad (dof_unit)",
                                "displacement amplitude"),
            "acceleration": var(dims + ("dof",), np.broadcast_to(w ** 2 * disp, disp.shape),
                                "m/s^2 or rad/s^2 (dof_unit)", "acceleration amplitude"),
        }
        groups = {
            "power": ("element", {e.name: self.power[e.name] for e in m.elements
                                  if e.kind != "spring"}, "W", "mean power of the element"),
            "road_power": ("wheel", self.road_power, "W", "mean power from the road"),
            "tire_load": ("tire", {t.name: self.tire_load(t.name) for t in m.tires()}, "N",
                          "tire dynamic load amplitude"),
            "tire_force": ("tire", {t.name: self.tire_force(t.name) for t in m.tires()}, "N",
                           "dynamic tire force amplitude (spring and damping)"),
            "stroke": ("suspension", {e.suspension or "quarter": self.stroke(e.suspension)
                                      for e in m.elements
                                      if e.kind == "spring" and e.suspension != "seat"},
                       "m", "suspension stroke amplitude"),
        }
        for name, (axis, per, unit, long_name) in groups.items():
            labels, values = stack(per, shape)
            coords.setdefault(axis, var((axis,), labels))
            variables[name] = var(dims + (axis,), values, unit, long_name)
        for name, unit, long_name in (
                ("p_motor", "W", "mean power of all motors"),
                ("p_damper", "W", "mean power of all hydraulic dampers"),
                ("p_tire", "W", "mean power of all tires' damping"),
                ("p_in", "W", "mean power from the road"),
                ("eta", "1", "energy efficiency: motors over all dissipation")):
            variables[name] = var(dims, np.broadcast_to(getattr(self, name), shape), unit,
                                  long_name)
        variables["comfort_acceleration"] = var(
            dims, np.broadcast_to(self.acceleration(m.comfort_dof), shape), "m/s^2",
            f"acceleration amplitude at the comfort DOF {m.comfort_dof}")
        return dataset(variables, coords, {
            "title": f"regensus harmonic response of the {m.name} model",
            "model": m.name, "preset": m.preset,
            "parameters": {k: v for k, v in m.values.items()}})

    def plot(self, ax=None):
        """``eta`` and the motors' power against frequency (see
        :func:`regensus.plots.harmonic_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plots import harmonic_figure

        return harmonic_figure(self, ax=ax)

    def headline(self) -> dict:
        return {"model": (self.model.name, ""),
                "frequency": (np.asarray(self.frequency), "Hz"),
                "eta": (np.asarray(self.eta), "1"), "p_motor": (np.asarray(self.p_motor), "W")}

    def to_dict(self) -> dict:
        """Named results: per element power, per DOF amplitudes, per tire loads, totals."""
        def plain(x):
            x = np.asarray(x)
            return x.item() if x.ndim == 0 else x.tolist()

        m = self.model
        out = {"model": m.name, "frequency": plain(self.frequency),
               "amplitude": plain(self.amplitude),
               "power": {k: plain(v) for k, v in self.power.items()},
               "road_power": {k: plain(v) for k, v in self.road_power.items()},
               "displacement": {d: plain(self.displacement(d)) for d in m.dofs},
               "acceleration": {d: plain(self.acceleration(d)) for d in m.dofs},
               "tire_load": {t.name: plain(self.tire_load(t.name)) for t in m.tires()},
               "tire_force": {t.name: plain(self.tire_force(t.name)) for t in m.tires()},
               "stroke": {e.suspension or "": plain(self.stroke(e.suspension))
                          for e in m.elements if e.kind == "spring" and e.suspension != "seat"},
               "p_motor": plain(self.p_motor), "p_damper": plain(self.p_damper),
               "p_tire": plain(self.p_tire), "p_in": plain(self.p_in), "eta": plain(self.eta),
               "comfort_acceleration": plain(self.acceleration(m.comfort_dof))}
        out["units"] = {"frequency": "Hz", "amplitude": "m", "power": "W", "road_power": "W",
                        "displacement": "m or rad", "acceleration": "m/s^2 or rad/s^2",
                        "tire_load": "N", "tire_force": "N", "stroke": "m", "p_motor": "W",
                        "p_damper": "W", "p_tire": "W", "p_in": "W", "eta": "1",
                        "comfort_acceleration": "m/s^2"}
        return out


def _element(model, name):
    for e in model.elements:
        if e.name == name:
            return e
    raise RegensusInputError(f"model {model.name!r} has no element {name!r}")


def _solve(model: VehicleModel, f, policy):
    """``(mats, D, B)``: the matrices, the dynamic stiffness and the input matrix at ``f``."""
    mats = model.matrices(f, policy)
    w = 2 * np.pi * f[..., None, None]

    def complex_sum(real, imag_over_w):  # real + j w imag, built in place (no temporaries)
        lead = np.broadcast_shapes(np.shape(real), np.shape(imag_over_w), w.shape[:-2] + (1, 1))
        out = np.empty(lead, dtype=complex)
        out.real[...] = real
        np.multiply(w, imag_over_w, out=out.imag)
        return out

    D = complex_sum(mats["K"] - w ** 2 * mats["M"], mats["C"])
    B = complex_sum(mats["K_u"], mats["C_u"])
    return mats, D, B


def transfer(model: VehicleModel, frequency, policy: str = "warn"):
    """DOF amplitudes per unit road input at each wheel: ``T`` with shape (..., n_dof, n_in)
    [m/m], and the tires' damping at ``frequency``.

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    frequency : numeric
        Frequencies [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    T : numpy.ndarray
        Complex DOF amplitudes per unit road height, shape (..., n_dof, n_in) [m/m or rad/m].
    c_t : dict
        Tire name -> its damping at ``frequency`` [N·s/m].

    References
    ----------
    .. [1] D. E. Newland, An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis, 3rd ed., Longman (1993), ch. 7 (multi-input systems).
    """
    f = np.asarray(check_frequency(frequency), dtype=float)
    ni = len(model.inputs)
    if f.size * ni >= COMPILED_MIN_POINTS / 4:  # one right-hand side per wheel's unit road
        k, c = model.coefficients(f, policy)
        X = _compiled_solve(model, k, c, 2 * np.pi * f, np.eye(ni, dtype=complex),
                            min_points=0)
        if X is not None:
            return X
    return _transfer_numpy(model, f, policy)


def _transfer_numpy(model, f, policy):
    _, D, B = _solve(model, f, policy)
    lead = np.broadcast_shapes(D.shape[:-2], B.shape[:-2])
    return np.linalg.solve(np.broadcast_to(D, lead + D.shape[-2:]),
                           np.broadcast_to(B, lead + B.shape[-2:]))


def static_transfer(model: VehicleModel):
    """Static DOF displacement per unit road height at each wheel, ``K^-1 K_u`` [m/m].

    A wheel follows its own road statically (``T_jj(0) = 1``) unless the body resists: a rigid
    body on four corners cannot warp, so lifting one wheel's road leaves part of it in that
    tire's compression. That share draws no mean power, and on independent wheel inputs the
    road's power is ``sum_j T_jj(0) pi^2 k_t G_d(n0) n0^2 v`` instead of Zuo and Zhang's
    ``pi^2 k_t G_d(n0) n0^2 v`` per wheel (tested).

    Parameters
    ----------
    model : VehicleModel
        The vehicle.

    Returns
    -------
    numpy.ndarray
        ``K^-1 K_u``, shape (n_dof, n_in) [m/m or rad/m].

    References
    ----------
    .. [1] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    """
    mats = model.matrices(1.0, "clamp")  # K and K_u do not depend on the frequency
    return np.linalg.solve(mats["K"], mats["K_u"])


def harmonic_general(model: VehicleModel, frequency, amplitude=0.015, speed=None,
                     policy: str = "warn", delays=None) -> GeneralResponse:
    """Steady response of any vehicle model to a harmonic road wave.

    Parameters
    ----------
    model : VehicleModel
        The vehicle (any parameter may be an array).
    frequency : numeric
        Excitation frequency [Hz], an array broadcasts with the parameters.
    amplitude : numeric
        Road amplitude ``Z`` [m].
    speed : numeric, optional
        Vehicle speed [m/s]; required when the wheels meet the road at different times (half
        and full cars): wheel ``j`` sees ``Z e^{-j w tau_j}``.
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside its fitted band.
    delays : array_like, optional
        Each road input's delay [s] in place of the speed's, e.g. zeros for a shaker rig that
        drives every wheel in phase.

    Returns
    -------
    GeneralResponse
        Every element's mean power, each DOF's amplitudes, each tire's load, the road power per
        wheel and the vehicle's totals.

    Notes
    -----
    One batched complex solve per grid point (see the module docstring). The quarter car's
    closed form (:func:`regensus.harmonic_response`) agrees to 1e-10 (tested).

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 5 (ride).
    .. [2] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.5)-(3.6), generalised to every element.
    """
    f = np.asarray(check_frequency(frequency), dtype=float)
    Z = np.asarray(check_range(amplitude, "amplitude", "m", AMPLITUDE), dtype=float)
    delays = wheel_delays(model, speed) if delays is None else np.asarray(delays, float)
    w = 2 * np.pi * f
    U = Z[..., None] * np.exp(-1j * w[..., None] * delays)  # (..., n_in)
    k, c = model.coefficients(f, policy)
    X = _compiled_solve(model, k, c, w, U[..., None])
    X = _numpy_solve(model, f, U, policy) if X is None else X[..., 0]
    return _response(model, f, Z, w, U, X, k, c)


#: grids of at least this many points are solved by the compiled kernel (model.compiled)
COMPILED_MIN_POINTS = 20_000


def _compiled_solve(model, k, c, w, U, min_points: int = None):
    """The compiled point-by-point solve (:mod:`regensus.model.compiled`) of a grid with
    scalar geometry and at least ``min_points`` points (default ``COMPILED_MIN_POINTS``), else
    None. ``k``, ``c``: the elements' coefficients (:meth:`VehicleModel.coefficients`); ``U``
    (..., n_in, R): R road-input vectors. Returns the DOF amplitudes (..., n_dof, R)."""
    G, H = model.stacked()
    if G.ndim != 2:
        return None
    mass = model.mass_vector()
    try:
        lead = np.broadcast_shapes(k.shape[:-1], c.shape[:-1], mass.shape[:-1], w.shape,
                                   U.shape[:-2])
    except ValueError:
        raise RegensusInputError("frequency, amplitude, speed and the parameter arrays do not "
                                 "broadcast together") from None
    N = int(np.prod(lead))
    if N < (COMPILED_MIN_POINTS if min_points is None else min_points):
        return None
    from .compiled import solve_grid

    def flat(x, tail):
        return np.broadcast_to(x, lead + tail).reshape((N,) + tail)

    E, n = G.shape

    def coefficients(x):  # per point, or once when the same at every point (solve_grid groups)
        return x if x.ndim == 1 else flat(x, (E,))

    X = solve_grid(G, H, coefficients(k), coefficients(c), flat(mass, (n,)), flat(w, ()),
                   flat(U, U.shape[-2:]))
    return X.reshape(lead + X.shape[1:])


def _numpy_solve(model, f, U, policy):
    mats, D, B = _solve(model, f, policy)
    rhs = np.einsum("...ij,...j->...i", B, U)
    try:
        shape = np.broadcast_shapes(D.shape[:-1], rhs.shape)
    except ValueError:
        raise RegensusInputError("frequency, amplitude, speed and the parameter arrays do not "
                                 "broadcast together") from None
    return np.linalg.solve(np.broadcast_to(D, shape + (shape[-1],)),
                           np.broadcast_to(rhs, shape)[..., None])[..., 0]


def _response(model, f, Z, w, U, X, k, c) -> GeneralResponse:
    """Every element's relative coordinate and power, and the road's power per wheel; the
    elements that share a connection (a suspension's spring, damper and motor) share one
    relative coordinate, computed once."""
    G, H = model.stacked()
    if G.ndim == 2:  # scalar geometry: one matrix product per distinct connection
        rows, group = np.unique(np.hstack([G, H]), axis=0, return_inverse=True)
        group = np.ravel(group)
        n = G.shape[1]  # one 2-D product (a batched one is slower), (..., groups)
        d_u = (X.reshape(-1, n) @ rows[:, :n].T).reshape(X.shape[:-1] + (rows.shape[0],)) \
            - U @ rows[:, n:].T
    else:
        group = np.arange(len(model.elements))
        d_u = np.einsum("...en,...n->...e", G, X) - U @ H.T
    a2 = d_u.real ** 2 + d_u.imag ** 2  # |delta|^2, without np.abs's square root
    a2 *= 0.5 * w[..., None] ** 2
    # every element's c w^2 |delta|^2 / 2 in one product (each element a view of it)
    P = c * np.take(a2, group, axis=-1) if c.shape[-1] == len(group) else None
    delta, power, c_t, road = {}, {}, {}, {}
    for i, e in enumerate(model.elements):
        d = d_u[..., group[i]]
        delta[e.name] = d
        power[e.name] = P[..., i] if P is not None else c[..., i] * a2[..., group[i]]
        if e.kind == "tire":
            c_t[e.name] = c[..., i]
            j = int(np.argmax(H[i]))
            # the road pushes the tire with -(k_t + j w c_t) delta; its mean power at that
            # wheel, Re(force conj(j w U)) / 2 = -w (k_t Im s + w c_t Re s) / 2, s = delta U*
            s_ = d * np.conj(U[..., j])
            road[model.inputs[j]] = road.get(model.inputs[j], 0.0) - 0.5 * w * (
                k[..., i] * s_.imag + w * c[..., i] * s_.real)
    return GeneralResponse(model=model, frequency=f, amplitude=Z, X=X, delta=delta,
                           power=power, road_power=road, c_t=c_t)


def wheel_delays(model, speed):
    """Each wheel's delay behind the front wheels [s] at ``speed`` [m/s]; zeros for a model with
    one road input; a multi-wheel model without a speed is an error.

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    speed : numeric or None
        Vehicle speed [m/s].

    Returns
    -------
    numpy.ndarray
        One delay per road input [s].

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 5 (wheelbase
       filtering).
    """
    n_in = len(model.inputs)
    if model.input_position is None or n_in == 1:
        return np.zeros(n_in)
    if speed is None:
        raise RegensusInputError(f"the {model.name} car's wheels meet the road at different "
                                 "times: give a speed [m/s] (--speed)")
    v = check_range(speed, "speed", "m/s", SPEED)
    return model.input_delays(v)


def track_coherence(frequency, speed, separation, waviness=2.0, coherence="isotropic"):
    """Coherence of the road heights of two parallel wheel tracks [1].

    Parameters
    ----------
    frequency : numeric
        Temporal frequency [Hz].
    speed : numeric
        Vehicle speed [m/s] (the spatial frequency is ``n = f / v``).
    separation : numeric
        Lateral distance between the tracks ``B`` [m].
    waviness : float
        ISO 8608 exponent ``w`` of the profile PSD ``G_d(n) ~ n^-w`` [1].
    coherence : "isotropic" or float
        ``"isotropic"``: the isotropic road surface of Kamash and Robson (1978), for which the
        cross-spectrum of two tracks follows from the profile PSD alone; a number in [0, 1]:
        that constant coherence (0: independent tracks, 1: identical).

    Returns
    -------
    numeric
        ``gamma(n) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x)`` with ``x = 2 pi n B`` and
        ``nu = w / 2`` (``x K_1(x)`` for ``w = 2``); 1 at ``B = 0``.

    References
    ----------
    K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface modelling",
    Journal of Sound and Vibration 57(1), 89-100, 1978.
    """
    from scipy.special import gamma, kv

    if not isinstance(coherence, str):
        c = float(coherence)
        if not 0.0 <= c <= 1.0:
            raise RegensusInputError(f"coherence = {c:g}: must be in [0, 1] or 'isotropic'")
        return np.full(np.broadcast_shapes(np.shape(frequency), np.shape(separation)), c)
    if coherence != "isotropic":
        raise RegensusInputError(f"coherence {coherence!r}: use 'isotropic' or a number in "
                                 "[0, 1]")
    nu = 0.5 * float(waviness)
    x = 2 * np.pi * np.asarray(frequency, float) / np.asarray(speed, float) * \
        np.asarray(separation, float)
    with np.errstate(invalid="ignore", over="ignore"):
        g = 2.0 ** (1 - nu) / gamma(nu) * x ** nu * kv(nu, x)
    return np.where(x > 0, np.nan_to_num(g, nan=0.0), 1.0)


@dataclass(repr=False)
class GeneralRandomResponse(Labelled):
    """Stationary response of a vehicle model to an ISO 8608 road; per element and in total."""

    model: VehicleModel
    power: dict  #: element -> mean power [W]
    p_in: float  #: mean power from the road [W]
    acceleration_rms: dict  #: DOF -> RMS acceleration [m/s^2 or rad/s^2]
    comfort_wk_rms: float  #: W_k-weighted RMS acceleration at the comfort DOF [m/s^2]
    tire_load_rms: dict  #: tire -> RMS dynamic load [N]
    tire_force_rms: dict  #: tire -> RMS dynamic force [N]
    lift_off_probability: dict  #: tire -> probability the force reaches the static load [1]
    stroke_rms: dict  #: suspension -> RMS stroke [m]
    speed: float
    gd0: float
    coherence: object
    band: tuple

    @property
    def p_motor(self):
        return sum(v for k, v in self.power.items() if k.startswith("motor"))

    @property
    def p_damper(self):
        return sum(v for k, v in self.power.items() if "damper" in k)

    @property
    def p_tire(self):
        return sum(v for k, v in self.power.items() if k.startswith("tire"))

    @property
    def eta(self):
        total = self.p_motor + self.p_damper + self.p_tire
        return self.p_motor / total if total > 0 else float("nan")

    ROWS = ()

    def to_xarray(self):
        """The response as an ``xarray.Dataset`` with ``element``, ``dof``, ``tire`` and
        ``suspension`` axes.

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``; speed, ``G_d(n0)``, band and
            coherence in the dataset's ``attrs``.
        """
        from ..labelled import dataset, stack, var

        coords, variables = {}, {}
        groups = {
            "power": ("element", self.power, "W", "mean power of the element"),
            "acceleration_rms": ("dof", self.acceleration_rms, "m/s^2 or rad/s^2",
                                 "RMS acceleration"),
            "tire_load_rms": ("tire", self.tire_load_rms, "N", "RMS tire dynamic load"),
            "tire_force_rms": ("tire", self.tire_force_rms, "N", "RMS dynamic tire force"),
            "lift_off_probability": ("tire", self.lift_off_probability, "1",
                                     "probability that the wheel leaves the road"),
            "stroke_rms": ("suspension", {k or "quarter": v for k, v in self.stroke_rms.items()},
                           "m", "RMS suspension stroke"),
        }
        for name, (axis, per, unit, long_name) in groups.items():
            labels, values = stack(per, ())
            coords.setdefault(axis, var((axis,), labels))
            variables[name] = var((axis,), values, unit, long_name)
        for name, unit, long_name in (
                ("p_motor", "W", "mean power of all motors"),
                ("p_damper", "W", "mean power of all hydraulic dampers"),
                ("p_tire", "W", "mean power of all tires' damping"),
                ("p_in", "W", "mean power from the road"),
                ("eta", "1", "energy efficiency: motors over all dissipation"),
                ("comfort_wk_rms", "m/s^2", "W_k-weighted RMS acceleration at the comfort DOF")):
            variables[name] = var((), getattr(self, name), unit, long_name)
        return dataset(variables, coords, {
            "title": f"regensus random-road response of the {self.model.name} model",
            "model": self.model.name, "speed_m_per_s": float(self.speed),
            "gd0_m3": float(self.gd0), "band_Hz": list(self.band),
            "coherence": str(self.coherence)})

    def headline(self) -> dict:
        return {"model": (self.model.name, ""), "speed": (float(self.speed), "m/s"),
                "p_motor": (float(self.p_motor), "W"), "eta": (float(self.eta), "1"),
                "comfort_wk_rms": (float(self.comfort_wk_rms), "m/s^2")}

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in ("power", "p_in", "acceleration_rms", "comfort_wk_rms",
                                           "tire_load_rms", "tire_force_rms",
                                           "lift_off_probability", "stroke_rms", "speed",
                                           "gd0")}
        d.update(model=self.model.name, band=list(self.band), p_motor=self.p_motor,
                 p_damper=self.p_damper, p_tire=self.p_tire, eta=self.eta,
                 coherence=self.coherence)
        d["units"] = {"power": "W", "p_in": "W", "acceleration_rms": "m/s^2 or rad/s^2",
                      "comfort_wk_rms": "m/s^2", "tire_load_rms": "N", "tire_force_rms": "N",
                      "lift_off_probability": "1", "stroke_rms": "m", "speed": "m/s",
                      "gd0": "m^3", "band": "Hz", "p_motor": "W", "p_damper": "W",
                      "p_tire": "W", "eta": "1"}
        return d


def random_road_general(model: VehicleModel, road_class: str | None = "C", speed=20.0,
                        band=(0.5, 15.0), lines: int = 10000, gd0=None, waviness=2.0,
                        coherence="isotropic", policy: str = "warn") -> GeneralRandomResponse:
    """Mean powers and RMS figures of any vehicle model on an ISO 8608 road, multi-input.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    road_class : str or None
        ISO 8608 class A-H (or ``gd0``).
    speed : float
        Vehicle speed [m/s].
    band : (low, high)
        Temporal band [Hz].
    lines : int
        Nodes of the spectral grid (refined around each mode, as for the quarter car).
    gd0 : float, optional
        ``G_d(n0)`` [m^3].
    waviness : float
        ISO 8608 exponent [1].
    coherence : "isotropic", float or "independent"
        Coherence of the left and right tracks (:func:`track_coherence`); the front and rear
        wheels of a track see the same road, delayed. ``"independent"`` makes every wheel's
        input independent of every other's, the front and rear too: not a road, but the case
        of Zuo and Zhang's result, which then holds for any vehicle (tested).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    GeneralRandomResponse

    Notes
    -----
    ``S_jk = G_z(f) gamma_jk e^{-j w (tau_j - tau_k)}``; the response of a linear functional
    ``y = t X - h U`` has spectral density ``(tT - h) S (tT - h)^H``. The mean power of an
    element is ``integral c w^2 S_delta df``; of the road, independently, from the tire forces.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    .. [2] K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface
       modelling", J. Sound Vib. 57 (1978) 89-100.
    .. [3] D. E. Newland, An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis, 3rd ed., Longman (1993), ch. 7.
    """
    from scipy.special import erfc

    from .. import random_road as rr

    v = float(check_range(speed, "speed", "m/s", SPEED))
    g0 = rr.class_gd0(road_class) if gd0 is None else float(check_range(gd0, "gd0", "m^3",
                                                                        rr.GD0))
    fn, zeta = model.modes(rtol=1e-6)  # only where to refine the grid: 1e-6 is plenty
    f, wts = rr.spectral_grid(band, lines, fn, zeta)
    w = 2 * np.pi * f
    n_in = len(model.inputs)
    tau = model.input_delays(v) if n_in > 1 else np.zeros(1)
    lat = (np.stack(np.broadcast_arrays(*[np.asarray(x, float) for x in
                                          model.input_lateral(model.values)]))
           if model.input_lateral is not None else np.zeros(n_in))
    Gz = rr.road_psd(f, v, g0, waviness)
    # cross-spectral matrix of the inputs (n_f, n_in, n_in)
    sep = np.abs(lat[:, None] - lat[None, :])
    track = 0.0 if coherence == "independent" else coherence
    coh = np.ones(f.shape + sep.shape)
    for s_ in np.unique(sep[sep > 0]):  # one coherence per distinct track spacing
        coh[:, sep == s_] = track_coherence(f, v, s_, waviness, track)[:, None]
    if isinstance(coherence, str) and coherence == "independent":
        coh = np.broadcast_to(np.eye(n_in), coh.shape)  # a check of theory, not a road
    phase = np.exp(-1j * w[:, None, None] * (tau[:, None] - tau[None, :]))
    S = Gz[:, None, None] * coh * phase  # (n_f, n_in, n_in)
    T = transfer(model, f, policy)  # (n_f, n_dof, n_in)
    G, H = model.stacked()
    k, c = model.coefficients(f, policy)
    k, c = (np.broadcast_to(x, f.shape + (len(model.elements),)) for x in (k, c))  # (n_f, E)
    # the spring, damper and motor of a suspension share one relative coordinate: its
    # spectrum is computed once per distinct (G, H) row
    rows, which = np.unique(np.hstack([G, H]), axis=0, return_inverse=True)
    which = np.ravel(which)
    nd = G.shape[1]  # rows T as one 2-D product (a broadcast batched one is slower)
    Tt = np.ascontiguousarray(np.swapaxes(T, 0, 1)).reshape(nd, -1)
    Au = np.swapaxes((rows[:, :nd] @ Tt).reshape(rows.shape[0], f.size, n_in), 0, 1) \
        - rows[:, nd:]  # (n_f, rows, n_in)
    ASu = Au @ S
    S_delta = np.einsum("fri,fri->fr", ASu, np.conj(Au)).real[:, which]  # (n_f, E)
    AS = ASu[:, which]
    S_q = np.einsum("fdi,fdi->fd", T @ S, np.conj(T)).real  # each DOF's density (n_f, n_dof)

    def integral(x):
        return float(np.sum(wts * x))

    power, tire_load, tire_force, lift, stroke = {}, {}, {}, {}, {}
    p_in = 0.0
    for i, e in enumerate(model.elements):
        Sd = S_delta[:, i]
        power[e.name] = integral(c[:, i] * w ** 2 * Sd)
        if e.kind == "tire":
            kf, cf = k[:, i], c[:, i]
            tire_load[e.name] = float(np.sqrt(integral(kf ** 2 * Sd)))
            force = float(np.sqrt(integral((kf ** 2 + (w * cf) ** 2) * Sd)))
            tire_force[e.name] = force
            static = static_wheel_load(model, e)
            lift[e.name] = float(0.5 * erfc(static / (np.sqrt(2) * force)))
            # road power at this wheel: E[F_road u'] with F_road = -(k + j w c) delta
            j = int(np.argmax(H[i]))
            p_in += integral(np.real(-(kf + 1j * w * cf) * AS[:, i, j] * np.conj(1j * w)))
        if e.kind == "spring" and e.suspension != "seat":
            stroke[e.suspension] = float(np.sqrt(integral(Sd)))
    acc, comfort_wk = {}, 0.0
    wk = rr.wk_weighting(f)
    for i, dof in enumerate(model.dofs):
        acc[dof] = float(np.sqrt(integral(w ** 4 * S_q[:, i])))
        if dof == model.comfort_dof:
            comfort_wk = float(np.sqrt(integral((wk * w ** 2) ** 2 * S_q[:, i])))
    return GeneralRandomResponse(model=model, power=power, p_in=p_in, acceleration_rms=acc,
                                 comfort_wk_rms=comfort_wk, tire_load_rms=tire_load,
                                 tire_force_rms=tire_force, lift_off_probability=lift,
                                 stroke_rms=stroke, speed=v, gd0=g0, coherence=coherence,
                                 band=tuple(rr.check_band(band)))


def _unit_row(n, i, shape):
    r = np.zeros(shape + (n,))
    r[..., i] = 1.0
    return r


def static_wheel_load(model: VehicleModel, tire) -> float:
    """Static load of a wheel [N]: its own weight and its share of the body's (lever rule).

    Parameters
    ----------
    model : VehicleModel
        The vehicle.
    tire : Element or str
        The tire (or its name).

    Returns
    -------
    float
        The wheel's static load [N].

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 2 (static
       loads on the axles).
    """
    from ..params import G

    v = model.values
    wheel_dof = int(np.argmax(np.abs(model.connection(tire)[0])))
    m_wheel = float(v[model.masses[wheel_dof]])
    body = float(v["m_s"])
    if model.name in ("quarter", "quarter_seat"):
        share = body + (float(v["m_seat"]) if model.name == "quarter_seat" else 0.0)
    else:
        a, b = float(v["a"]), float(v["b"])
        front = tire.suspension in ("front", "fl", "fr")
        axle = b / (a + b) if front else a / (a + b)
        share = body * axle * (0.5 if model.name == "full" else 1.0)
        if model.name == "half_seat":  # the seat's weight by the lever rule about its place
            x = float(v["x_seat"])
            share += float(v["m_seat"]) * ((b + x) if front else (a - x)) / (a + b)
    return (share + m_wheel) * G
