"""The general harmonic solver of any vehicle model (the quarter car's fast path, its closed
form, is :mod:`regensus.model.quarter`'s, which chooses between the two).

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
(:mod:`regensus.response.multi_input`) integrates against the road's spectrum.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import SPEED, check_range
from .tire import check_frequency
from .vehicles import VehicleModel

__all__ = [
    "general_harmonic",
    "HarmonicSolution",
    "transfer",
    "static_transfer",
    "wheel_delays",
    "static_wheel_load",
]



@dataclass(eq=False)
class HarmonicSolution:
    """A harmonic solve of a vehicle model over a grid, before the response floor names its
    outputs (:class:`regensus.response.harmonic.HarmonicResponse`); every array broadcasts
    over the grid of frequencies and parameters.

    Amplitudes are peaks [SI]; powers are means [W]. What a path computes directly sits in
    ``known`` (the closed form's tire load, say); the rest follows on demand from the complex
    DOF amplitudes ``X``, themselves computed on demand by ``solve_dofs`` where the path did
    not need them.
    """

    model: VehicleModel
    frequency: np.ndarray  #: [Hz]
    amplitude: np.ndarray  #: road amplitude Z [m]
    U: np.ndarray  #: complex road amplitude at each input (..., n_in) [m]
    power: dict  #: dissipative element -> mean power [W]
    road_power: dict  #: input -> mean power the road delivers there [W]
    c_t: dict  #: tire -> tire damping [N·s/m]
    method: str  #: "closed form" or "general"
    solve_dofs: Callable = None  #: () -> X, the complex DOF amplitudes (..., n_dof)
    known: dict = field(default_factory=dict)  #: (quantity, label) -> amplitude
    eta: Any = None  #: the path's own eta [1], or None (computed from the powers)

    @property
    def omega(self):
        return 2 * np.pi * np.asarray(self.frequency)

    @cached_property
    def X(self):
        """Complex DOF amplitudes, last axis the DOFs [m or rad]."""
        return self.solve_dofs()

    def delta(self, name: str):
        """Complex relative coordinate of an element, ``G X - H U`` [m]."""
        cache = self.__dict__.setdefault("_delta", {})
        if name not in cache:
            i = _index(self.model, name)
            G, H = self.model.stacked()
            g = G[..., i, :]
            cache[name] = np.einsum("...n,...n->...", g, self.X) - self.U @ H[i]
        return cache[name]

    def _get(self, quantity, label, compute):
        key = (quantity, label)
        if key not in self.known:
            self.known[key] = compute()
        return self.known[key]

    def displacement(self, dof: str):
        """Amplitude of a coordinate [m or rad]."""
        return self._get("displacement", dof, lambda: np.abs(
            self.X[..., self.model.dofs.index(dof)]))

    def acceleration(self, dof: str):
        """Acceleration amplitude of a coordinate [m/s^2 or rad/s^2]."""
        return self._get("acceleration", dof, lambda: self.omega ** 2 * self.displacement(dof))

    def tire_load(self, tire: str):
        """Dynamic load amplitude of a tire's spring, ``k_t |delta|`` [N]."""
        e = self.model.elements[_index(self.model, tire)]
        return self._get("tire_load", tire, lambda: np.asarray(
            self.model.values[e.keys["k"]]) * np.abs(self.delta(tire)))

    def tire_force(self, tire: str):
        """Dynamic tire force amplitude ``|k_t + j w c_t| |delta|`` [N]."""
        e = self.model.elements[_index(self.model, tire)]
        return self._get("tire_force", tire, lambda: np.abs(
            np.asarray(self.model.values[e.keys["k"]]) + 1j * self.omega * self.c_t[tire])
            * np.abs(self.delta(tire)))

    def stroke(self, suspension: str = ""):
        """Suspension stroke amplitude [m] (``""``: the quarter car's)."""
        name = "spring" + (f"_{suspension}" if suspension else "")
        return self._get("stroke", suspension, lambda: np.abs(self.delta(name)))


def _index(model, name):
    for i, e in enumerate(model.elements):
        if e.name == name:
            return i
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
    from .nonlinear import warn_linearised

    warn_linearised(model)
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


def general_harmonic(model: VehicleModel, frequency, amplitude, delays,
                     policy: str = "warn") -> HarmonicSolution:
    """Steady response of any vehicle model to a harmonic road wave, by the general solve.

    Parameters
    ----------
    model : VehicleModel
        The vehicle (any parameter may be an array).
    frequency : numeric
        Excitation frequency [Hz], checked; an array broadcasts with the parameters.
    amplitude : numeric
        Road amplitude ``Z`` [m], checked.
    delays : array_like
        Each road input's delay [s] (:func:`wheel_delays`).
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside its fitted band.

    Returns
    -------
    HarmonicSolution
        Every element's mean power, the road power per wheel and the DOF amplitudes.

    Notes
    -----
    One batched complex solve per grid point (see the module docstring): ``U_j = Z e^{-j w
    tau_j}``, ``(K - w^2 M + j w C(f)) X = (K_u + j w C_u(f)) U``.

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 5 (ride).
    .. [2] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.5)-(3.6), generalised to every element.
    """
    f = np.asarray(frequency, dtype=float)
    Z = np.asarray(amplitude, dtype=float)
    w = 2 * np.pi * f
    U = Z[..., None] * np.exp(-1j * w[..., None] * np.asarray(delays, float))  # (..., n_in)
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


def _response(model, f, Z, w, U, X, k, c) -> HarmonicSolution:
    """Every dissipative element's power, and the road's power per wheel; the elements that
    share a connection (a suspension's spring, damper and motor) share one relative
    coordinate, computed once."""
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
        if e.kind != "spring":  # a spring stores energy and dissipates none
            power[e.name] = P[..., i]
        if e.kind == "tire":
            c_t[e.name] = c[..., i]
            j = int(np.argmax(H[i]))
            # the road pushes the tire with -(k_t + j w c_t) delta; its mean power at that
            # wheel, Re(force conj(j w U)) / 2 = -w (k_t Im s + w c_t Re s) / 2, s = delta U*
            s_ = d * np.conj(U[..., j])
            road[model.inputs[j]] = road.get(model.inputs[j], 0.0) - 0.5 * w * (
                k[..., i] * s_.imag + w * c[..., i] * s_.real)
    sol = HarmonicSolution(model=model, frequency=f, amplitude=Z, U=U, power=power,
                           road_power=road, c_t=c_t, method="general", solve_dofs=lambda: X)
    sol.__dict__["_delta"] = delta
    return sol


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


def static_wheel_load(model: VehicleModel, tire):
    """Static load of a wheel on the road [N]: the tire spring's force when the vehicle rests
    under its own weight, ``K q = -g M 1_translations`` solved for the rest position ``q``.

    For any model, from its own springs and connections: on the quarter car the total weight,
    on a half car the lever rule, on a full car with left and right alike half of it, with a
    seat its weight shared by where it sits.

    Parameters
    ----------
    model : VehicleModel
        The vehicle; parameters may be arrays (the result then has their broadcast shape).
    tire : Element or str
        The tire (or its name).

    Returns
    -------
    float or ndarray
        The wheel's static load [N].

    References
    ----------
    .. [1] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 2 (static
       loads on the axles).
    """
    from .fields import G

    if isinstance(tire, str):
        tire = next(e for e in model.tires() if e.name == tire)
    rest = model.__dict__.get("_rest")
    if rest is None:  # the rest position, solved once per model (its values never change)
        k, _ = model.coefficients(c_t=0.0, policy="clamp")  # only the springs matter at rest
        Gs, _ = model.stacked()
        K = np.einsum("...e,...ei,...ej->...ij", k, Gs, Gs)
        translation = np.array([u == "m" for u in model.dof_units], float)
        weight = -G * model.mass_vector() * translation  # (..., n_dof) [N]
        lead = np.broadcast_shapes(K.shape[:-2], weight.shape[:-1])
        rest = np.linalg.solve(np.broadcast_to(K, lead + K.shape[-2:]),
                               np.broadcast_to(weight, lead + weight.shape[-1:])[..., None])[..., 0]
        object.__setattr__(model, "_rest", rest)
    Gt, _ = model.connection(tire)
    k_t = np.asarray(model.values[tire.keys["k"]], float)
    load = -k_t * np.sum(Gt * rest, axis=-1)  # the road at rest: the tire's spring compressed
    return float(load) if np.ndim(load) == 0 else load
