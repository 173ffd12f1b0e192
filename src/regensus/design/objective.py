"""The design objective and its constraints, Sec. 4, Eq. (4.1)-(4.2), made explicit, on every
model and excitation.

Eq. (4.1) as printed, ``J = r1 eta^2 + r2 a^2 + r3 F^2`` to be minimised, would *lower* the
efficiency, and it adds terms of different units with weights of order 1e4 (reading 2 of
docs/model.md). The forms here therefore normalise every term by its value for the base design
(the model as given: the paper's base set has its "non-optimised" damper ``c_s = 1000 N·s/m``,
to which its constraints are related) under the same excitation, and reward a high efficiency:

``ratio`` (default)
    ``J = r1 (eta_ref / eta)^2 + r2 (a_rms / a_rms,ref)^2 + r3 (F_rms / F_rms,ref)^2``
``deficit``
    ``J = r1 ((1 - eta) / (1 - eta_ref))^2 + r2 (a_rms / a_rms,ref)^2 + r3 (F_rms / F_rms,ref)^2``
``printed``
    Eq. (4.1) literally, ``r1 eta^2 + r2 a_rms^2 + r3 F_rms^2`` in SI units, for comparison only:
    it is minimised by killing the efficiency.

The terms are the glossary's, the same on every model: the efficiency ``eta`` (or ``eta_load``,
the share reaching the motors' loads), ``body_acc_rms`` at the comfort coordinate and
``tire_load_rms`` of the worst tire. The excitation is a harmonic road (a frequency, or a band
whose terms are averaged), an ISO 8608 road at a speed, a measured profile at a speed (its
periodic steady state, line by line: :mod:`regensus.response.periodic`), or a route of such
roads, each segment weighted by its duration (the efficiency the ratio of the route's energies,
the RMS values time RMS values) (:mod:`regensus.design.excitation`). The constraints (Eq.
4.2) limit the peaks: of a harmonic, its amplitude; of a random road, sqrt(2) times the RMS
(the peak of a sine of the same RMS); of a measured profile, the largest value of the history
itself; of a route, the largest of its segments'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import check_choice, check_scalar
from ..model import quarter
from ..model.catalogue import as_model
from ..model.closed_form import SQRT2, closed_form
from ..model.fields import unit_of
from ..model.motor import c_eq, electric_share, load_share
from ..model.solve import static_wheel_load
from .excitation import excitation

__all__ = ["Objective", "Constraints", "WEIGHT_PRESETS", "weights_for", "check_weights",
           "check_bounds", "default_bounds", "FORMS"]


FORMS = ("ratio", "deficit", "printed")
#: Table 2 of the paper: (r1, r2, r3) at the body (1 Hz) and wheel (10 Hz) resonances
WEIGHT_PRESETS = {"1hz": (6.3e4, 3.4e4, 0.0), "10hz": (7.8e4, 0.0, 4.8e4)}
#: the terms of the objective, in the order of the weights
TERMS = ("eta", "body_acc_rms", "tire_load_rms")


def check_weights(weights) -> tuple[float, float, float]:
    """Three finite weights >= 0, not all zero, or a preset's (:data:`WEIGHT_PRESETS`).

    Parameters
    ----------
    weights : sequence of float or str
        ``(r1, r2, r3)``, or a preset's name (``"1hz"``, ``"10hz"``: Table 2).

    Returns
    -------
    tuple of float
    """
    if isinstance(weights, str):
        return weights_for(weights)
    try:
        count = len(weights)  # before reading a long one
    except TypeError:
        count = 3  # no length (a number, a 0-d array): refused below
    if count != 3:
        raise RegensusInputError(f"weights of {count} values: expected three numbers r1,r2,r3")
    try:
        w = tuple(float(x) for x in weights)
    except (TypeError, ValueError):
        raise RegensusInputError(f"weights {weights!r:.60}: expected three numbers r1,r2,r3"
                                 ) from None
    if len(w) != 3:
        raise RegensusInputError(f"weights {weights!r:.60}: expected three numbers r1,r2,r3")
    if not all(np.isfinite(w)) or min(w) < 0:
        raise RegensusInputError(f"weights {w}: each of r1, r2, r3 must be finite and >= 0")
    if max(w) == 0:
        raise RegensusInputError("weights (0, 0, 0): at least one of r1, r2, r3 must be > 0")
    return w


def weights_for(preset: str) -> tuple[float, float, float]:
    """The weights ``(r1, r2, r3)`` of a named preset (:data:`WEIGHT_PRESETS`).

    Parameters
    ----------
    preset : str
        ``"1hz"``, ``"10hz"`` or another key of :data:`WEIGHT_PRESETS`.

    Returns
    -------
    tuple of float
    """
    return WEIGHT_PRESETS[check_choice(preset, "weight preset", WEIGHT_PRESETS)]


@dataclass(frozen=True)
class Constraints:
    """Eq. (4.2): peak limits under the same excitation; ``None`` switches a limit off."""

    body_acc_peak: float | None = 4.0  #: comfort acceleration amplitude limit [m/s^2]
    tire_load_peak: float | None = 3000.0  #: worst tire's dynamic load amplitude limit [N]

    #: the allowed range of each limit [its unit]
    BOUNDS = {"body_acc_peak": (1e-6, 1e6), "tire_load_peak": (1e-6, 1e9)}

    def __post_init__(self):
        for name, unit in (("body_acc_peak", "m/s^2"), ("tire_load_peak", "N")):
            v = getattr(self, name)
            if v is not None:  # one limit: a design grid's limits are one too
                check_scalar(v, f"constraint {name}", unit, self.BOUNDS[name])

    def violation(self, metrics: dict):
        """Summed relative excess over the limits [1], shaped like the metrics; 0 where every
        limit holds."""
        v = np.zeros(np.shape(metrics["eta"]))
        if self.body_acc_peak is not None:
            v = v + np.maximum(0.0, metrics["body_acc_peak"] / self.body_acc_peak - 1.0)
        if self.tire_load_peak is not None:
            v = v + np.maximum(0.0, metrics["tire_load_peak"] / self.tire_load_peak - 1.0)
        return v

    def to_dict(self):
        return {"body_acc_peak": self.body_acc_peak, "tire_load_peak": self.tire_load_peak}


def check_bounds(bounds, name="c_s"):
    """``(low, high)`` with ``0 < low < high`` in the variable's unit (``0 <= low`` for a load
    resistance, where 0 is the shorted coil).

    Parameters
    ----------
    bounds : sequence of float
        ``(low, high)``.
    name : str
        The variable, for its unit and range.

    Returns
    -------
    low, high : float
    """
    unit = unit_of(name)
    try:
        lo, hi = (float(b) for b in bounds)
    except (TypeError, ValueError):
        raise RegensusInputError(f"bounds of {name} {bounds!r:.40}: expected LO:HI in {unit}"
                                 ) from None
    zero_ok = name.startswith("R_L")
    floor_ok = lo >= 0 if zero_ok else lo > 0
    if not (np.isfinite(lo) and np.isfinite(hi)) or not floor_ok or lo >= hi:
        need = "0 <= LO < HI" if zero_ok else "0 < LO < HI"
        raise RegensusInputError(f"bounds of {name} {lo:g}:{hi:g} {unit}: need {need}")
    return lo, hi


#: the quarter car's motor parameters: the load's share is recomputed where one varies
_MOTOR_KEYS = frozenset(("k_e", "k_f", "R_m", "R_L"))


def _band(a, shape, reduce):
    """``reduce`` (``np.mean`` or ``np.max``) of ``a`` over the band (axis 1 of ``shape``);
    a one-frequency band is its column, bit for bit, without the reduction's cost."""
    a = np.asarray(a)
    if a.shape != shape:
        a = np.broadcast_to(a, shape)
    return a[:, 0].copy() if shape[1] == 1 else reduce(a, axis=1)


def check_variables(variables) -> tuple:
    """The design variables as a tuple of names: a name, or a sequence of names.

    Parameters
    ----------
    variables : str or sequence of str
        The model's parameters (or shorthands), e.g. ``("c_s",)``.

    Returns
    -------
    tuple of str
    """
    if isinstance(variables, str):
        return (variables,)
    if not isinstance(variables, (tuple, list)) or not all(isinstance(v, str)
                                                            for v in variables):
        from ..io.errors import short

        raise RegensusInputError(f"design variables {short(variables, 40)}: names of the "
                                 "model's parameters, e.g. ('c_s',) or ('c_s', 'k_s')")
    return tuple(variables)


def _base_value(model, name) -> float:
    """A design variable's base value: its parameter's, or, for a shorthand that sets several
    (``c_s`` on a vehicle), the largest of theirs."""
    return float(max(model.values[k] for k in model.keys_of(name)))


def _kind(model, name) -> str:
    """The kind of parameter a design variable is: its base name (``c_s`` for ``c_s_fl``)."""
    key = model.keys_of(name)[0]
    for kind in ("c_seat", "k_seat", "c_s", "k_s", "R_L"):
        if key == kind or key.startswith(kind + "_"):
            return kind
    return key


def default_bounds(model, variables, bounds=None) -> dict:
    """Bounds of each design variable: the given ones, else one rule for every model, by the
    kind of parameter: a damper 0.05 to 3 times its base value (the paper's 50-3000 N·s/m
    about its 1000), a spring ±50 %, a load resistance 0-100 Ω, anything else 0.1 to 4 times
    its base value.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The base design.
    variables : sequence of str
        The design variables (the model's parameters or their shorthands, e.g. ``c_s``).
    bounds : dict or (low, high), optional
        Given bounds, name -> ``(low, high)``; or the one variable's ``(low, high)``.

    Returns
    -------
    dict
        Name -> ``(low, high)`` [SI units].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 4 (the damper's range).
    """
    m = as_model(model)
    variables = check_variables(variables)
    if bounds is not None and not isinstance(bounds, dict):
        if len(variables) != 1:
            raise RegensusInputError(
                f"bounds {bounds!r:.60}: with several design variables give a mapping, "
                f"variable -> (low, high), of {', '.join(variables)}")
        bounds = {variables[0]: bounds}  # (low, high) of the one variable
    given = dict(bounds or {})
    for k in given:
        if k not in variables:
            raise RegensusInputError(f"bounds of {k!r}: not a design variable "
                                     f"({', '.join(variables)})")
    out = {}
    for v in variables:
        if v in given:
            out[v] = check_bounds(given[v], v)
            continue
        b, kind = _base_value(m, v), _kind(m, v)
        if kind == "R_L":
            default = (0.0, 100.0)
        elif b <= 0:
            default = (1e-3, 1.0)
        elif kind in ("c_s", "c_seat"):
            default = (0.05 * b, 3.0 * b)
        elif kind in ("k_s", "k_seat"):
            default = (0.5 * b, 1.5 * b)
        else:
            default = (0.1 * b, 4.0 * b)
        out[v] = check_bounds(default, v)
    return out


class Objective:
    """``J`` and the constraint violation as functions of design variables, vectorised over
    design points, on any model and excitation.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The base design (scalar parameters); the terms are normalised by its own.
    excite : float, array, str, RoadProfile, list of RouteSegment, path or Excitation
        A frequency or band [Hz], an ISO 8608 class at ``speed``, a measured profile at
        ``speed``, or a route (see :func:`~regensus.design.excitation.excitation`).
    weights : (r1, r2, r3)
        Weights of efficiency, comfort (RMS acceleration at the comfort coordinate) and road
        holding (RMS dynamic load of the worst tire); default equal, as the design verbs'
        (Table 2's are in :data:`WEIGHT_PRESETS`).
    form : str
        One of :data:`FORMS`.
    amplitude : float or array
        Road amplitude of a harmonic road [m], broadcast with the frequencies.
    constraints : Constraints
        Peak limits (Eq. 4.2).
    variables : sequence of str
        Design variables: the model's parameters, or a shorthand for several (``c_s`` sets
        every suspension damper of a vehicle).
    efficiency : {"eta", "load"}
        ``eta`` (the paper's, all of ``p_out``) or the share of the dissipation reaching the
        loads ``p_load / (p_cs + p_ct + p_out)``; with ``load`` a base load ``R_L = 0``
        (nothing reaches it) is taken at the matched load ``R_m`` for the reference.
    speed : float, optional
        Vehicle speed [m/s] (half and full cars; an ISO road).
    solver : {"auto", "general"}
        The model's fast path (the quarter car's closed form) or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    """

    def __init__(self, model, excite, weights=(1.0, 1.0, 1.0), form="ratio",
                 amplitude=0.015, constraints: Constraints | None = None, variables=("c_s",),
                 efficiency="eta", speed=None, solver="auto", policy="warn"):
        self.model = as_model(model)
        if any(np.ndim(v) for v in self.model.values.values()):
            raise RegensusInputError("the base design of an objective has scalar parameters")
        check_choice(form, "objective form", FORMS)
        check_choice(efficiency, "efficiency", ("eta", "load"))
        variables = check_variables(variables)
        if not variables:
            raise RegensusInputError(f"no design variable given; the {self.model.name} "
                                     f"model's parameters: {', '.join(self.model.values)}")
        if len(set(variables)) != len(variables):
            raise RegensusInputError(f"design variables {', '.join(variables)}: one is given "
                                     "more than once")
        for v in variables:
            if v in ("f_min", "f_max"):
                raise RegensusInputError(f"{v} is the tire law's fitted band, not a design "
                                         "variable")
            self.model.keys_of(v)  # a parameter of the model (or a shorthand), or refused
        self.excitation = excitation(excite, amplitude=amplitude, speed=speed)
        self.frequency = self.excitation.frequency  # None on an ISO road
        self.amplitude = self.excitation.amplitude
        self.weights = check_weights(weights)
        self.form = form
        self.efficiency = efficiency
        self.constraints = constraints if constraints is not None else Constraints()
        if not isinstance(self.constraints, Constraints):
            raise RegensusInputError("constraints: a regensus.Constraints")
        self.variables = variables
        self.speed = self.excitation.speed
        self.solver = quarter.check_solver(solver)
        self.policy = policy
        self.evaluations = 0
        self._static = {t.name: static_wheel_load(self.model, t) for t in self.model.tires()}
        if efficiency == "load":
            shorted = [m for m in self.model.motors() if self.model.values[m.keys["R_L"]] == 0]
            if shorted and not any(v.startswith("R_L") for v in variables):
                raise RegensusInputError(
                    "efficiency 'load' with R_L = 0 Ω delivers nothing to a load: set R_L > 0 "
                    "or make R_L a design variable")
            self._reference_model = self.model.replace(
                **{m.keys["R_L"]: self.model.values[m.keys["R_m"]] for m in shorted})
        else:
            self._reference_model = self.model
        self._fast = (self.excitation.kind == "harmonic"
                      and quarter.fast(self.model, self.solver))
        #: True where an evaluation is the quarter car's closed form (cheap: dense scans)
        self.closed_form = self._fast
        if self._fast:  # the closed form with everything that does not vary computed once
            v = self.model.values
            self._args = quarter.kernel_args(v, self.frequency[None, :],
                                             self.amplitude[None, :], policy)
            self._to_load = (electric_share(v["k_e"], v["k_f"])
                             * load_share(v["R_m"], v["R_L"]))
        ref = self._evaluate(self._reference_model, {})
        self.reference = {k: float(np.asarray(v).ravel()[0]) for k, v in ref.items()}

    def metrics(self, x, count: bool = True) -> dict:
        """The terms and peaks for design points ``x`` of shape ``(n, len(variables))``, each
        of shape ``(n,)``: ``eta`` (or the load's share), ``p_load`` (the mean power to the
        motors' loads [W]), ``body_acc_rms``, ``tire_load_rms`` (band means on a harmonic
        road), ``body_acc_peak``, ``tire_load_peak``, ``tire_force_peak`` and
        ``lift_off_ratio`` (the worst tire's peak force over its static load)."""
        x = np.asarray(x, dtype=float).reshape(-1, len(self.variables))
        if count:
            self.evaluations += x.shape[0]
        return self._evaluate(self.model, {v: x[:, i:i + 1] for i, v in
                                           enumerate(self.variables)})

    def _evaluate(self, base, changes) -> dict:
        if self._fast:  # the quarter car's closed form (a harmonic road: no route to strip)
            return self._closed_form(base, changes)
        out = self._under(self.excitation, base, changes)
        return {k: v for k, v in out.items() if not k.startswith("_")}

    def _under(self, e, base, changes) -> dict:
        """The metrics under the excitation ``e`` (the objective's, or a route's segment);
        keys with a leading ``_`` are the powers a route adds up."""
        if e.kind == "route":
            return self._route(e, base, changes)
        if e.kind == "harmonic":
            return self._harmonic(base.replace(**changes))
        if e.kind == "profile":
            return self._profile(base.replace(**{k: np.reshape(v, (-1, 1))
                                                 for k, v in changes.items()}), e)
        return self._random(base.replace(**{k: np.ravel(v) for k, v in changes.items()}), e)

    def _route(self, e, base, changes) -> dict:
        """A route's metrics: its segments' weighted by their durations, the energies' ratio
        for the efficiency, time RMS values, the peaks' largest."""
        parts = [self._under(s, base, changes) for _, _, s in e.segments]
        w = np.array([d for _, d, _ in e.segments]) / sum(d for _, d, _ in e.segments)

        def mean(key, power=1.0):
            return sum(wi * p[key] ** power for wi, p in zip(w, parts))

        with np.errstate(divide="ignore", invalid="ignore"):
            eta = mean("_p_useful") / mean("_p_total")
        out = {"eta": eta, "p_load": mean("p_load"),
               "body_acc_rms": np.sqrt(mean("body_acc_rms", 2)),
               "tire_load_rms": np.sqrt(mean("tire_load_rms", 2))}
        for key in ("body_acc_peak", "tire_load_peak", "tire_force_peak", "lift_off_ratio"):
            out[key] = np.max([p[key] for p in parts], axis=0)
        return out

    def _closed_form(self, base, changes) -> dict:
        v = {**base.values, **changes}
        if any(k in ("alpha", "beta") for k in changes):
            args = quarter.kernel_args(v, self.frequency[None, :], self.amplitude[None, :],
                                       self.policy)
        else:  # the tire damping of the band, computed once
            args = (v["m_s"], v["m_t"], v["k_s"], v["k_t"], v["c_s"],
                    c_eq(v["k_e"], v["k_f"], v["R_m"], v["R_L"]), *self._args[6:])
        with np.errstate(divide="ignore", invalid="ignore"):
            eta, p_cs, p_ct, p_out, _, body, load, force, _ = closed_form(*args)
        if base is self.model and not any(k in _MOTOR_KEYS for k in changes):
            to_load = self._to_load  # the motor's shares of the base design, computed once
        else:
            to_load = electric_share(v["k_e"], v["k_f"]) * load_share(v["R_m"], v["R_L"])
        if self.efficiency == "load":
            eta = eta * to_load
        shape = np.broadcast_shapes(np.shape(eta), np.shape(body))
        force_peak = _band(force, shape, np.max)
        return {"eta": _band(eta, shape, np.mean),
                "p_load": _band(p_out * to_load, shape, np.mean),
                "body_acc_rms": _band(body / SQRT2, shape, np.mean),
                "tire_load_rms": _band(load / SQRT2, shape, np.mean),
                "body_acc_peak": _band(body, shape, np.max),
                "tire_load_peak": _band(load, shape, np.max),
                "tire_force_peak": force_peak,
                "lift_off_ratio": force_peak / self._static["tire"]}

    def _harmonic(self, m) -> dict:
        from ..response.harmonic import harmonic

        r = harmonic(m, self.frequency[None, :], amplitude=self.amplitude[None, :],
                     speed=self.speed, solver=self.solver, policy=self.policy)
        comfort = np.atleast_2d(r.body_acc_peak)
        shape = np.broadcast_shapes(comfort.shape, (1, self.frequency.size))
        comfort = np.broadcast_to(comfort, shape)
        tires = m.tires()
        loads = np.stack([np.broadcast_to(r.tire_load(t.name), shape) for t in tires])
        forces = np.stack([np.broadcast_to(r.tire_force(t.name), shape) for t in tires])
        ratio = np.stack([forces[i] / self._static[t.name] for i, t in enumerate(tires)])
        eta = r.eta if self.efficiency == "eta" else r.eta_load
        return {"eta": np.broadcast_to(eta, shape).mean(axis=1),
                "p_load": np.broadcast_to(r.p_load, shape).mean(axis=1),
                "body_acc_rms": (comfort / SQRT2).mean(axis=1),
                "tire_load_rms": (loads / SQRT2).mean(axis=2).max(axis=0),
                "body_acc_peak": comfort.max(axis=1),
                "tire_load_peak": loads.max(axis=(0, 2)),
                "tire_force_peak": forces.max(axis=(0, 2)),
                "lift_off_ratio": ratio.max(axis=(0, 2))}

    def _random(self, m, e) -> dict:
        from ..response.random_road import random_road

        r = random_road(m, None, speed=e.speed, gd0=e.gd0, waviness=e.waviness, lines=e.lines,
                        solver=self.solver, policy=self.policy)
        n = max(1, int(np.prod(np.shape(r.p_out))))
        tires = m.tires()

        def per(x):
            return np.broadcast_to(np.asarray(x, float).ravel(), (n,))

        force = np.max([per(r.tire_force_rms_of(t.name)) * SQRT2 / self._static[t.name]
                        for t in tires], axis=0)
        eta = r.eta if self.efficiency == "eta" else r.eta_load
        useful = r.p_out if self.efficiency == "eta" else r.p_load
        return {"eta": per(eta), "p_load": per(r.p_load), "body_acc_rms": per(r.body_acc_rms),
                "_p_useful": per(useful), "_p_total": per(r.p_cs + r.p_ct + r.p_out),
                "tire_load_rms": per(r.tire_load_rms),
                "body_acc_peak": per(r.body_acc_rms) * SQRT2,
                "tire_load_peak": per(r.tire_load_rms) * SQRT2,
                "tire_force_peak": per(r.tire_force_rms) * SQRT2, "lift_off_ratio": force}

    def _profile(self, m, e) -> dict:
        from ..response.books import PowerBooks
        from ..response.periodic import periodic_figures

        r = periodic_figures(m, e.profile, self.policy)
        books = PowerBooks(m, r["power"])
        n = max(1, max(np.size(x) for x in r["power"].values()))

        def per(x):
            return np.broadcast_to(np.asarray(x, float).ravel(), (n,))

        def worst(key, over=None):
            return np.max([per(x) / (1.0 if over is None else per(over[t]))
                           for t, x in r[key].items()], axis=0)

        useful = books.p_out if self.efficiency == "eta" else books.p_load
        return {"eta": per(books.eta if self.efficiency == "eta" else books.eta_load),
                "p_load": per(books.p_load), "_p_useful": per(useful),
                "_p_total": per(books.p_cs + books.p_ct + books.p_out),
                "body_acc_rms": per(r["body_acc_rms"]),
                "tire_load_rms": worst("tire_load_rms"),
                "body_acc_peak": per(r["body_acc_peak"]),
                "tire_load_peak": worst("tire_load_peak"),
                "tire_force_peak": worst("tire_force_peak"),
                "lift_off_ratio": worst("tire_force_peak", r["static_load"])}

    def value(self, m: dict):
        """``J`` of the metrics ``m`` (see the module docstring for the forms)."""
        r1, r2, r3 = self.weights
        ref = self.reference
        if self.form == "printed":
            return r1 * m["eta"] ** 2 + r2 * m["body_acc_rms"] ** 2 + r3 * m["tire_load_rms"] ** 2
        with np.errstate(divide="ignore"):
            if self.form == "ratio":
                e = (ref["eta"] / m["eta"]) ** 2
            else:
                e = ((1 - m["eta"]) / (1 - ref["eta"])) ** 2
        return (r1 * e + r2 * (m["body_acc_rms"] / ref["body_acc_rms"]) ** 2
                + r3 * (m["tire_load_rms"] / ref["tire_load_rms"]) ** 2)

    def __call__(self, x):
        """``(J, violation)`` at design points ``x`` (shape ``(n, len(variables))``)."""
        m = self.metrics(x)
        return self.value(m), self.constraints.violation(m)

    def lift_off_ratio(self, m: dict):
        """The worst tire's peak dynamic force over its own static wheel load [1]; 1 or more:
        the wheel leaves the road."""
        return m["lift_off_ratio"]

    def describe(self) -> str:
        r1, r2, r3 = self.weights
        eta = "eta" if self.efficiency == "eta" else "eta_load"
        on = f"{self.excitation.describe()}, the {self.model.name} model"
        if self.form == "printed":
            return (f"J = {r1:g} {eta}^2 + {r2:g} a_rms^2 + {r3:g} F_rms^2 (Eq. 4.1 as "
                    f"printed, SI units; minimising it lowers eta) on the {on}")
        e = f"({eta}_ref/{eta})^2" if self.form == "ratio" else f"((1-{eta})/(1-{eta}_ref))^2"
        return (f"J = {r1:g} {e} + {r2:g} (a_rms/a_rms,ref)^2 + {r3:g} (F_rms/F_rms,ref)^2 on "
                f"the {on} (a at {self.model.comfort_dof}, F the worst tire's), references at "
                "the base design")
