"""The damper optimisation's objective and constraints, Sec. 4, Eq. (4.1)-(4.2), made explicit.

Eq. (4.1) as printed, ``J = r1 eta^2 + r2 a^2 + r3 F^2`` to be minimised, would *lower* the
efficiency, and it adds terms of different units with weights of order 1e4 (reading 2 of
docs/model.md).
The forms here therefore normalise every term by its value at the reference damper
``c_s = 1000 N·s/m`` (the paper's "non-optimised damping value", to which its constraints are
related) under the same excitation, and reward high ``eta``:

``ratio`` (default)
    ``J = r1 (eta_ref / eta)^2 + r2 (a_rms / a_rms,ref)^2 + r3 (F_rms / F_rms,ref)^2``
``deficit``
    ``J = r1 ((1 - eta) / (1 - eta_ref))^2 + r2 (a_rms / a_rms,ref)^2 + r3 (F_rms / F_rms,ref)^2``
``printed``
    Eq. (4.1) literally, ``r1 eta^2 + r2 a_rms^2 + r3 F_rms^2`` in SI units, for comparison only:
    it is minimised by killing the efficiency.

Every term is the time average of a single harmonic, computed in closed form (reading 3 of
docs/model.md): the mean square of a harmonic is its amplitude squared over two. Because the
model is linear, the normalised forms do not depend on the road amplitude; the constraints
(peaks) do.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import AMPLITUDE, check_range
from ..model import motor
from ..model.closed_form import KERNEL_KEYS, closed_form
from ..model.closed_form import SQRT2 as _SQRT2  # peak to RMS of a sine
from ..model.params import Params
from ..model.tire import check_frequency

__all__ = [
    "Objective",
    "VehicleObjective",
    "Constraints",
    "WEIGHT_PRESETS",
    "weights_for",
    "check_weights",
    "check_bounds",
]


FORMS = ("ratio", "deficit", "printed")
#: Table 2 of the paper: (r1, r2, r3) at the body (1 Hz) and wheel (10 Hz) resonances
WEIGHT_PRESETS = {"1hz": (6.3e4, 3.4e4, 0.0), "10hz": (7.8e4, 0.0, 4.8e4)}
#: the paper's reference (non-optimised) damper [N·s/m]
C_S_REFERENCE = 1000.0
#: design variables the optimiser may change, with their role
DESIGN_VARIABLES = ("c_s", "k_s", "R_L", "c_eq")


def check_weights(weights) -> tuple[float, float, float]:
    """Three finite weights >= 0, not all zero.

    Parameters
    ----------
    weights : sequence of float
        ``(r1, r2, r3)``.

    Returns
    -------
    tuple of float
    """
    try:
        w = tuple(float(x) for x in weights)
    except (TypeError, ValueError):
        raise RegensusInputError(f"weights {weights!r}: expected three numbers r1,r2,r3") from None
    if len(w) != 3:
        raise RegensusInputError(f"weights {weights!r}: expected three numbers r1,r2,r3")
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
    try:
        return WEIGHT_PRESETS[preset]
    except KeyError:
        raise RegensusInputError(
            f"unknown weight preset {preset!r}; available: {', '.join(WEIGHT_PRESETS)}") from None


@dataclass(frozen=True)
class Constraints:
    """Eq. (4.2): peak limits under the same excitation; ``None`` switches a limit off."""

    body_acc_peak: float | None = 4.0  #: body acceleration amplitude limit [m/s^2]
    tire_load_peak: float | None = 3000.0  #: tire dynamic load amplitude limit [N]

    #: the allowed range of each limit [its unit]
    BOUNDS = {"body_acc_peak": (1e-6, 1e6), "tire_load_peak": (1e-6, 1e9)}

    def __post_init__(self):
        from ..io.limits import check_range

        for name, unit in (("body_acc_peak", "m/s^2"), ("tire_load_peak", "N")):
            v = getattr(self, name)
            if v is not None:
                check_range(v, f"constraint {name}", unit, self.BOUNDS[name])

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


class Objective:
    """``J`` and the constraint violation as functions of design variables, vectorised.

    Parameters
    ----------
    params : Params
        Base set (scalar).
    frequency : float or array
        Excitation frequency [Hz]; an array (shape ``(F,)``) averages each term over it.
    weights : (r1, r2, r3)
        Weights of efficiency, comfort (RMS body acceleration) and road holding (RMS tire load).
    form : str
        One of :data:`FORMS`.
    amplitude : float or array
        Road amplitude [m], broadcast with ``frequency``.
    constraints : Constraints
        Peak limits (on every frequency given).
    variables : sequence of str
        Design variables, from :data:`DESIGN_VARIABLES` (``c_eq`` replaces the motor's damping
        directly; ``R_L`` sets it through ``k_e k_f / (R_m + R_L)``).
    efficiency : {"eta", "load"}
        ``eta`` (the paper's, all of ``P_out``) or the share of the input reaching the load
        ``p_load / (P_cs + P_ct + P_out)``; with ``load`` and ``R_L`` as a variable, the
        reference design uses the base ``R_L``, or the matched load ``R_m`` when that is 0.
    """

    def __init__(self, params: Params, frequency, weights=WEIGHT_PRESETS["1hz"], form="ratio",
                 amplitude=0.015, constraints: Constraints | None = None,
                 variables=("c_s",), efficiency="eta", policy="warn"):
        if form not in FORMS:
            raise RegensusInputError(f"objective form {form!r}; available: {', '.join(FORMS)}")
        if efficiency not in ("eta", "load"):
            raise RegensusInputError(f"efficiency {efficiency!r}: use 'eta' or 'load'")
        if not variables:
            raise RegensusInputError(
                f"no design variable given; available: {', '.join(DESIGN_VARIABLES)}")
        for v in variables:
            if v not in DESIGN_VARIABLES:
                raise RegensusInputError(
                    f"design variable {v!r}; available: {', '.join(DESIGN_VARIABLES)}")
        if len(set(variables)) != len(variables):
            raise RegensusInputError(f"design variables {', '.join(variables)}: one is given "
                                     "more than once")
        if "R_L" in variables and "c_eq" in variables:
            raise RegensusInputError("design variables R_L and c_eq both set the motor damping")
        self.params = params
        self.frequency = np.atleast_1d(check_frequency(frequency))
        self.amplitude = np.broadcast_to(check_range(amplitude, "amplitude", "m", AMPLITUDE),
                                         self.frequency.shape)
        self.weights = check_weights(weights)
        self.form = form
        self.efficiency = efficiency
        self.constraints = constraints if constraints is not None else Constraints()
        self.variables = tuple(variables)
        self._c_t = params.tire_damping(self.frequency, policy=policy)
        self._omega = 2 * np.pi * self.frequency
        if efficiency == "load" and "R_L" not in self.variables and params.R_L == 0:
            raise RegensusInputError(
                "efficiency 'load' with R_L = 0 Ω delivers nothing to a load: set R_L > 0 or "
                "make R_L a design variable")
        self.evaluations = 0
        ref = self.metrics(np.array([[C_S_REFERENCE if v == "c_s" else self._base(v)
                                      for v in self.variables]]), count=False)
        self.reference = {k: float(np.asarray(v).ravel()[0]) for k, v in ref.items()}

    def _base(self, name):
        if name == "c_eq":
            return float(self.params.c_eq)
        if name == "R_L" and self.efficiency == "load" and self.params.R_L == 0:
            # a shorted coil delivers nothing to a load: the reference is the matched load
            return float(self.params.R_m)
        return float(getattr(self.params, name))

    def metrics(self, x, count: bool = True) -> dict:
        """Band-averaged metrics for design points ``x`` of shape ``(n, len(variables))``.

        Returns eta, body_acc_rms, tire_load_rms (means over the frequencies), and the largest
        body_acc_peak and tire_load_peak over them, each of shape ``(n,)``.
        """
        x = np.asarray(x, dtype=float).reshape(-1, len(self.variables))
        p = self.params
        vals = {"c_s": p.c_s, "k_s": p.k_s, "R_L": p.R_L}
        for i, name in enumerate(self.variables):
            vals[name] = x[:, i:i + 1]
        c_eq = vals["c_eq"] if "c_eq" in self.variables else \
            motor.c_eq(p.k_e, p.k_f, p.R_m, vals["R_L"])
        out = dict(zip(KERNEL_KEYS, closed_form(p.m_s, p.m_t, vals["k_s"], p.k_t, vals["c_s"],
                                            c_eq, self._c_t, self._omega, self.amplitude)))
        if count:
            self.evaluations += x.shape[0]
        eta = out["eta"]
        if self.efficiency == "load":
            if "c_eq" in self.variables:
                raise RegensusInputError("efficiency 'load' needs R_L, not c_eq, as the variable")
            eta = eta * p.electric_share * motor.load_share(p.R_m, vals["R_L"])
        eta = np.broadcast_to(eta, out["eta"].shape)
        return {
            "eta": eta.mean(axis=1),
            "body_acc_rms": (out["body_acc_peak"] / _SQRT2).mean(axis=1),
            "tire_load_rms": (out["tire_load_peak"] / _SQRT2).mean(axis=1),
            "body_acc_peak": out["body_acc_peak"].max(axis=1),
            "tire_load_peak": out["tire_load_peak"].max(axis=1),
            "tire_force_peak": out["tire_force_peak"].max(axis=1),
        }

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
        """Peak dynamic tire force over the static wheel load [1]; 1 or more: lift-off."""
        return m["tire_force_peak"] / float(np.max(self.params.static_wheel_load))

    def describe(self) -> str:
        r1, r2, r3 = self.weights
        eta = "eta" if self.efficiency == "eta" else "eta_load"
        if self.form == "printed":
            return (f"J = {r1:g} {eta}^2 + {r2:g} a_rms^2 + {r3:g} F_rms^2 "
                    "(Eq. 4.1 as printed, SI units; minimising it lowers eta)")
        e = f"({eta}_ref/{eta})^2" if self.form == "ratio" else f"((1-{eta})/(1-{eta}_ref))^2"
        return (f"J = {r1:g} {e} + {r2:g} (a_rms/a_rms,ref)^2 + {r3:g} (F_rms/F_rms,ref)^2, "
                f"references at c_s = {C_S_REFERENCE:g} N·s/m")


def check_bounds(bounds, name="c_s"):
    """``(low, high)`` with ``0 < low < high`` in the variable's unit.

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
    from ..model.vehicles import field_of

    try:
        unit = field_of(name).unit
    except KeyError:
        unit = "N·s/m"  # c_eq
    try:
        lo, hi = (float(b) for b in bounds)
    except (TypeError, ValueError):
        raise RegensusInputError(f"bounds of {name} {bounds!r}: expected LO:HI in {unit}") from None
    zero_ok = name.startswith("R_L")  # a load of 0 Ω is the shorted coil
    floor_ok = lo >= 0 if zero_ok else lo > 0
    if not (np.isfinite(lo) and np.isfinite(hi)) or not floor_ok or lo >= hi:
        need = "0 <= LO < HI" if zero_ok else "0 < LO < HI"
        raise RegensusInputError(f"bounds of {name} {lo:g}:{hi:g} {unit}: need {need}")
    return lo, hi


class VehicleObjective(Objective):
    """The objective of :class:`Objective` on any vehicle model of :mod:`regensus.model`.

    The terms are the vehicle's: ``eta`` of all its motors, the RMS acceleration at its
    comfort coordinate (the seat, or the body's centre of mass) and the RMS dynamic load of its
    worst tire; the constraints hold at every tire (each tire's peak dynamic load) and at the
    comfort coordinate. The references are the base model's own values of the design
    variables. Any model parameter may be a design variable (e.g. ``c_s_front``, ``c_s_rear``).

    Parameters
    ----------
    model : VehicleModel
        The base vehicle (scalar parameters).
    frequency : float or array
        Excitation frequency [Hz]; an array averages each term over it.
    weights, form, constraints
        As for :class:`Objective`.
    amplitude : float
        Road amplitude [m].
    variables : sequence of str
        Model parameters to optimise.
    speed : float, optional
        Vehicle speed [m/s], for the wheels' delays (half and full cars).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    """

    def __init__(self, model, frequency, weights=WEIGHT_PRESETS["1hz"], form="ratio",
                 amplitude=0.015, constraints: Constraints | None = None, variables=(),
                 speed=None, policy="warn"):
        if form not in FORMS:
            raise RegensusInputError(f"objective form {form!r}; available: {', '.join(FORMS)}")
        if not variables:
            raise RegensusInputError(f"no design variable given; the model's parameters: "
                                     f"{', '.join(model.values)}")
        for v in variables:
            if v not in model.values:
                raise RegensusInputError(f"design variable {v!r} is not a parameter of the "
                                         f"model {model.name!r}: {', '.join(model.values)}")
        if len(set(variables)) != len(variables):
            raise RegensusInputError(f"design variables {', '.join(variables)}: one is given "
                                     "more than once")
        self.model = model
        self.params = model
        self.frequency = np.atleast_1d(check_frequency(frequency))
        self.amplitude = np.broadcast_to(check_range(amplitude, "amplitude", "m", AMPLITUDE),
                                         self.frequency.shape)
        self.weights = check_weights(weights)
        self.form = form
        self.efficiency = "eta"
        self.constraints = constraints if constraints is not None else Constraints()
        self.variables = tuple(variables)
        self.speed = speed
        self.policy = policy
        self.evaluations = 0
        self._static = None
        base = np.array([[float(model.values[v]) for v in self.variables]])
        ref = self.metrics(base, count=False)
        self.reference = {k: float(np.asarray(v).ravel()[0]) for k, v in ref.items()}

    def metrics(self, x, count: bool = True) -> dict:
        """Band-averaged metrics for design points ``x`` of shape ``(n, len(variables))``."""
        from ..model import harmonic_general
        from ..model.general import static_wheel_load

        x = np.asarray(x, dtype=float).reshape(-1, len(self.variables))
        m = self.model.replace(**{v: x[:, i:i + 1] for i, v in enumerate(self.variables)})
        r = harmonic_general(m, self.frequency[None, :], self.amplitude[None, :],
                             speed=self.speed, policy=self.policy)
        if count:
            self.evaluations += x.shape[0]
        if self._static is None:
            self._static = {t.name: static_wheel_load(self.model, t) for t in m.tires()}
        comfort = r.acceleration(m.comfort_dof)
        loads = np.stack([r.tire_load(t.name) for t in m.tires()])  # (tires, n, F)
        ratio = np.stack([r.tire_force(t.name) / self._static[t.name] for t in m.tires()])
        forces = np.stack([r.tire_force(t.name) for t in m.tires()])
        return {
            "eta": np.broadcast_to(r.eta, comfort.shape).mean(axis=1),
            "body_acc_rms": (comfort / _SQRT2).mean(axis=1),
            "tire_load_rms": (loads / _SQRT2).mean(axis=2).max(axis=0),
            "body_acc_peak": comfort.max(axis=1),
            "tire_load_peak": loads.max(axis=(0, 2)),
            "tire_force_peak": forces.max(axis=(0, 2)),
            "lift_off_ratio": ratio.max(axis=(0, 2)),
        }

    def lift_off_ratio(self, m: dict):
        """The worst tire's peak dynamic force over its own static wheel load [1]."""
        return m["lift_off_ratio"]

    def describe(self) -> str:
        r1, r2, r3 = self.weights
        if self.form == "printed":
            return (f"J = {r1:g} eta^2 + {r2:g} a_rms^2 + {r3:g} F_rms^2 (Eq. 4.1 as printed, "
                    f"model {self.model.name})")
        e = "(eta_ref/eta)^2" if self.form == "ratio" else "((1-eta)/(1-eta_ref))^2"
        return (f"J = {r1:g} {e} + {r2:g} (a_rms/a_rms,ref)^2 + {r3:g} (F_rms/F_rms,ref)^2 on "
                f"the {self.model.name} car (a at {self.model.comfort_dof}, F the worst tire's), "
                f"references at the base model's {', '.join(self.variables)}")
