"""The general harmonic solver of any vehicle model.

For road inputs ``u_j = Re{U_j e^{j w t}}`` the steady state is the batched complex solve

``(K - w^2 M + j w C(f)) X = (K_u + j w C_u(f)) U``

over any broadcast grid of frequencies and parameters (NumPy's batched ``solve``, or the
compiled kernel of :mod:`regensus.model.compiled` for large grids). From ``X`` each element's
relative coordinate ``delta = G X - H U`` gives its mean power ``c w^2 |delta|^2 / 2`` [W]; the
road's power per wheel is computed independently from the tire force, and the balance
``sum P_in = sum of the dissipations`` holds to rounding (tested).

A harmonic road wave of amplitude ``Z`` reaches wheel ``j`` after the delay ``tau_j`` (its
distance behind the front axle over the speed): ``U_j = Z e^{-j w tau_j}``. The transfer
:func:`transfer` is what the random-road response of any model
(:mod:`regensus.response.random_road_vehicle`) integrates against the road's spectrum.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.limits import AMPLITUDE, SPEED, check_range
from .tire import check_frequency
from .vehicles import VehicleModel

__all__ = [
    "harmonic_general",
    "GeneralResponse",
    "transfer",
    "static_transfer",
    "wheel_delays",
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
        from ..io.labelled import broadcast_axes, dataset, stack, var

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
        :func:`regensus.output.plots.harmonic_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import harmonic_figure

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
    P = c * np.take(a2, group, axis=-1)
    delta, power, c_t, road = {}, {}, {}, {}
    for i, e in enumerate(model.elements):
        d = d_u[..., group[i]]
        delta[e.name] = d
        power[e.name] = P[..., i]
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
    from .params import G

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
