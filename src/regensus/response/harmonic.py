"""The steady response of any model to a harmonic road, Eq. (3.2)-(3.6) and beyond.

For a road ``z_g = Z sin(2 pi f t)`` (reaching wheel ``j`` after its delay ``tau_j``) every
element's mean power follows from the complex amplitudes: the hydraulic dampers' ``p_cs``, the
tires' ``p_ct``, the motors' ``p_out`` (Eq. 3.5) and the efficiency ``eta = p_out / (p_cs + p_ct
+ p_out)`` (Eq. 3.6). The quarter car takes its closed form, every other model the general
solve: the model layer chooses (:mod:`regensus.model.quarter`), and both give the same
:class:`HarmonicResponse`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from ..io.glossary import OUTPUTS
from ..io.labelled import Labelled
from ..io.limits import (
    AMPLITUDE,
    MAX_HARMONIC_POINTS,
    SPEED,
    as_float_array,
    check_budget,
    check_range,
    check_scalar,
)
from ..io.threads import one_blas_thread
from ..model.catalogue import as_model
from ..model.closed_form import SQRT2
from ..model.solve import HarmonicSolution, static_wheel_load, wheel_delays
from ..model.tire import check_frequency
from ..model.vehicles import VehicleModel
from .books import PowerBooks
from .books import scalar as _scalar

__all__ = ["harmonic", "sweep", "HarmonicResponse", "ETA_UNDEFINED"]

#: why eta has no value where nothing dissipates
ETA_UNDEFINED = ("eta undefined: no element dissipates power (c_s = 0, c_eq = 0 and c_t = 0), "
                 "so p_out / (p_cs + p_ct + p_out) is 0/0")

#: the totals and worst-case figures of a harmonic response, in the order they are reported
KEYS = ("eta", "p_cs", "p_ct", "p_out", "p_electric", "p_load", "p_coil", "p_conversion",
        "p_in", "c_t", "body_acc_peak", "body_acc_rms", "tire_load_peak", "tire_load_rms",
        "tire_force_peak", "tire_force_rms", "stroke_peak", "stroke_rms",
        "stroke_velocity_rms")


def _worst(arrays):
    arrays = list(arrays)
    out = arrays[0]
    for a in arrays[1:]:
        out = np.maximum(out, a)
    return _scalar(out)


class HarmonicResponse(PowerBooks, Labelled):
    """Steady response to a harmonic road; every array broadcasts over the frequency and the
    parameter grid. Peaks are amplitudes; RMS values are peak / sqrt(2) (reading 3 of
    docs/model.md); powers are means [W].

    The names are the glossary's (:mod:`regensus.io.glossary`): totals under the paper's
    symbols, ``power[element]`` per element, ``body_acc_*`` at the comfort coordinate and the
    ``tire_*`` figures of the worst tire; :meth:`tire_load`, :meth:`stroke` and
    :meth:`acceleration` give each tire's, suspension's and coordinate's own.
    """

    ROWS = "eta"
    KEYS = KEYS

    def __init__(self, solution: HarmonicSolution, speed=None, delays=None):
        self.solution = solution
        self.model: VehicleModel = solution.model
        self.speed = None if speed is None else float(speed)
        self.delays = None if delays is None else np.asarray(delays, float)

    # --- the excitation --------------------------------------------------------------------
    @property
    def frequency(self):
        """Excitation frequency [Hz]."""
        return _scalar(self.solution.frequency)

    @property
    def amplitude(self):
        """Road amplitude ``Z`` [m]."""
        return _scalar(self.solution.amplitude)

    @property
    def omega(self):
        """Angular frequency [rad/s]."""
        return 2 * np.pi * np.asarray(self.solution.frequency)

    @property
    def method(self) -> str:
        """How it was solved: ``"closed form"`` or ``"general"``."""
        return self.solution.method

    # --- per element ------------------------------------------------------------------------
    @property
    def power(self) -> dict:
        """Dissipative element -> mean power [W]."""
        return self.solution.power

    @property
    def road_power(self) -> dict:
        """Road input -> mean power the road delivers there [W]."""
        return self.solution.road_power

    @property
    def c_t(self):
        """The tires' damping at the frequency, ``alpha f^beta`` [N·s/m] (one law for every
        tire)."""
        return _scalar(next(iter(self.solution.c_t.values())))

    @property
    def c_eq(self) -> dict:
        """Motor -> its equivalent damping ``k_e k_f / (R_m + R_L)`` [N·s/m]."""
        return {m.name: _scalar(self.model.coefficient(m)[1]) for m in self.model.motors()}

    @property
    def X(self):
        """Complex DOF amplitudes relative to ``Z e^{j w t}``, last axis the DOFs."""
        return self.solution.X

    def delta(self, element: str):
        """Complex relative coordinate of an element [m]."""
        return self.solution.delta(element)

    def displacement(self, dof: str):
        """Amplitude of a coordinate [m or rad]."""
        return _scalar(self.solution.displacement(dof))

    def acceleration(self, dof: str):
        """Acceleration amplitude of a coordinate [m/s^2 or rad/s^2]."""
        return _scalar(self.solution.acceleration(dof))

    def tire_load(self, tire: str):
        """Dynamic load amplitude of a tire's spring, ``k_t |z_t - z_g|`` [N]."""
        return _scalar(self.solution.tire_load(tire))

    def tire_force(self, tire: str):
        """Dynamic force amplitude of a tire, spring and damping [N]."""
        return _scalar(self.solution.tire_force(tire))

    def stroke(self, suspension: str = ""):
        """Stroke amplitude of a suspension [m] (``""``: the quarter car's)."""
        return _scalar(self.solution.stroke(suspension))

    def _suspensions(self):
        return [e.suspension for e in self.model.elements
                if e.kind == "spring" and e.suspension != "seat"]

    # --- totals: PowerBooks's, with the closed form's own eta where it gave one -------------
    @property
    def p_in(self):
        """Mean power the road delivers [W] (computed from the tire forces, independently of
        the dissipations it equals)."""
        return _scalar(sum(self.road_power.values()))

    @property
    def eta(self):
        """Energy efficiency ``p_out / (p_cs + p_ct + p_out)`` [1], Eq. (3.6); NaN where
        nothing dissipates (:data:`ETA_UNDEFINED`)."""
        if self.solution.eta is not None:
            return _scalar(self.solution.eta)
        return PowerBooks.eta.fget(self)

    # --- comfort, road holding, stroke ------------------------------------------------------
    @property
    def body_acc_peak(self):
        """Acceleration amplitude at the comfort coordinate [m/s^2]."""
        return self.acceleration(self.model.comfort_dof)

    @property
    def body_acc_rms(self):
        """RMS acceleration at the comfort coordinate [m/s^2]."""
        return _scalar(self.body_acc_peak / SQRT2)

    @property
    def tire_load_peak(self):
        """Dynamic load amplitude of the worst tire [N]."""
        return _worst(self.solution.tire_load(t.name) for t in self.model.tires())

    @property
    def tire_load_rms(self):
        """RMS dynamic load of the worst tire [N]."""
        return _scalar(self.tire_load_peak / SQRT2)

    @property
    def tire_force_peak(self):
        """Dynamic force amplitude of the worst tire, spring and damping [N]."""
        return _worst(self.solution.tire_force(t.name) for t in self.model.tires())

    @property
    def tire_force_rms(self):
        """RMS dynamic force of the worst tire [N]."""
        return _scalar(self.tire_force_peak / SQRT2)

    @property
    def stroke_peak(self):
        """The largest suspension stroke amplitude [m]."""
        return _worst(self.solution.stroke(s) for s in self._suspensions())

    @property
    def stroke_rms(self):
        """The largest RMS suspension stroke [m]."""
        return _scalar(self.stroke_peak / SQRT2)

    @property
    def stroke_velocity_rms(self):
        """The largest RMS suspension stroke velocity [m/s]."""
        return _scalar(self.omega * self.stroke_peak / SQRT2)

    @property
    def static_wheel_load(self) -> dict:
        """Tire -> the static load of its wheel on the road [N]."""
        return {t.name: static_wheel_load(self.model, t) for t in self.model.tires()}

    @property
    def lift_off(self):
        """True where a wheel leaves the road: a tire's dynamic force amplitude reaches its
        static load [bool]."""
        static = self.static_wheel_load
        out = None
        for t in self.model.tires():
            hit = np.asarray(self.solution.tire_force(t.name)) >= static[t.name]
            out = hit if out is None else out | hit
        return _scalar(out)

    @property
    def eta_defined(self):
        """False where ``eta`` is undefined: no element dissipates."""
        return _scalar(np.isfinite(np.asarray(self.eta)))

    # --- views --------------------------------------------------------------------------------
    def headline(self) -> dict:
        return {"model": (self.model.name, ""),
                "frequency": (np.asarray(self.frequency), "Hz"),
                "eta": (np.asarray(self.eta), "1"), "p_out": (np.asarray(self.p_out), "W"),
                "body_acc_rms": (np.asarray(self.body_acc_rms), "m/s^2"),
                "tire_load_rms": (np.asarray(self.tire_load_rms), "N")}

    def plot(self, ax=None):
        """``eta`` and the motors' power against frequency (see
        :func:`regensus.output.plots.harmonic_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import harmonic_figure

        return harmonic_figure(self, ax=ax)

    def _shape(self):
        return np.broadcast_shapes(*(np.shape(getattr(self, k)) for k in ("eta", "p_in",
                                                                        "body_acc_peak")),
                                   np.shape(self.frequency), np.shape(self.amplitude))

    def to_dict(self) -> dict[str, Any]:
        """Named results (floats in the scalar case, nested lists otherwise): the totals and
        worst-case figures of :data:`KEYS`, each element's power, each coordinate's, tire's and
        suspension's amplitudes, the static wheel loads and the lift-off flag; an undefined
        ``eta`` (NaN) is given with its reason."""
        def plain(x):
            x = np.asarray(x)
            return x.item() if x.ndim == 0 else x.tolist()

        m = self.model
        out: dict[str, Any] = {"model": m.name, "preset": m.preset, "method": self.method,
                               "frequency": plain(self.frequency),
                               "amplitude": plain(self.amplitude), "speed": self.speed}
        out.update({k: plain(getattr(self, k)) for k in KEYS})
        out["c_eq"] = {k: plain(v) for k, v in self.c_eq.items()}
        out["power"] = {k: plain(v) for k, v in self.power.items()}
        out["road_power"] = {k: plain(v) for k, v in self.road_power.items()}
        out["acceleration"] = {d: plain(self.acceleration(d)) for d in m.dofs}
        out["displacement"] = {d: plain(self.displacement(d)) for d in m.dofs}
        out["tire_load"] = {t.name: plain(self.tire_load(t.name)) for t in m.tires()}
        out["tire_force"] = {t.name: plain(self.tire_force(t.name)) for t in m.tires()}
        out["stroke"] = {s: plain(self.stroke(s)) for s in self._suspensions()}
        out["static_wheel_load"] = self.static_wheel_load
        out["lift_off"] = plain(self.lift_off)
        if not np.all(self.eta_defined):
            out["null_reasons"] = {"eta": ETA_UNDEFINED}
        out["units"] = {k: OUTPUTS[k][0] for k in out if k in OUTPUTS}
        return out

    def to_xarray(self):
        """The response as an ``xarray.Dataset``.

        The grid's axes are named after the inputs that vary along them (``frequency``,
        ``amplitude``, a swept parameter such as ``c_s``); per-element, per-coordinate,
        per-tire and per-suspension quantities add an ``element``, ``dof``, ``tire`` or
        ``suspension`` axis.

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``; the model, its preset and
            parameters in the dataset's ``attrs``.
        """
        from ..io.labelled import broadcast_axes, dataset, output, spread, stack, var

        m = self.model
        shape = self._shape()
        fields = m.fields()
        inputs = {"frequency": (self.frequency, "Hz", OUTPUTS["frequency"][1]),
                  "amplitude": (self.amplitude, "m", OUTPUTS["amplitude"][1])}
        for k, v in m.values.items():
            if np.ndim(v):
                inputs[k] = (v, fields[k].unit, fields[k].description)
        dims, coords = broadcast_axes(shape, inputs)
        variables = {k: output(dims, spread(getattr(self, k), shape), k)
                     for k in KEYS}
        variables["lift_off"] = var(dims, spread(self.lift_off, shape),
                                    *OUTPUTS["lift_off"])
        groups = {
            "power": ("element", self.power),
            "road_power": ("wheel", self.road_power),
            "displacement": ("dof", {d: self.displacement(d) for d in m.dofs}),
            "acceleration": ("dof", {d: self.acceleration(d) for d in m.dofs}),
            "tire_load": ("tire", {t.name: self.tire_load(t.name) for t in m.tires()}),
            "tire_force": ("tire", {t.name: self.tire_force(t.name) for t in m.tires()}),
            "stroke": ("suspension", {s or "quarter": self.stroke(s)
                                      for s in self._suspensions()}),
        }
        for name, (axis, per) in groups.items():
            labels, values = stack(per, shape)
            coords.setdefault(axis, var((axis,), labels))
            unit, long_name = OUTPUTS[name]
            variables[name] = var(dims + (axis,), values, unit, long_name)
        coords["dof_unit"] = var(("dof",), list(m.dof_units))
        return dataset(variables, coords, {
            "title": f"regensus harmonic response of the {m.name} model",
            "model": m.name, "preset": m.preset, "method": self.method, "speed": self.speed,
            "parameters": {k: v for k, v in m.values.items()}})


def _delays(model, speed, delays):
    if delays is None:
        return wheel_delays(model, speed)
    d = np.asarray(check_range(delays, "delays", "s", (0.0, 1e3)), float)
    if d.shape != (len(model.inputs),):
        raise RegensusInputError(f"delays: one per road input of the {model.name} model "
                                 f"({', '.join(model.inputs)}), got shape {d.shape}")
    return d


@one_blas_thread
def harmonic(model, frequency, *, amplitude=0.015, speed=None, delays=None,
             solver: str = "auto", policy: str = "warn") -> HarmonicResponse:
    """Steady response of a model to a harmonic road.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (a ``Params`` set is the quarter car); any parameter may be an array, which
        broadcasts with ``frequency``.
    frequency : numeric
        Excitation frequency ``f`` [Hz], > 0.
    amplitude : numeric
        Road amplitude ``Z`` [m] (the paper uses 0.015).
    speed : float, optional
        Vehicle speed [m/s]: wheel ``j`` meets the road wave ``Z e^{-j w tau_j}`` after its
        delay; needed where the wheels meet the road at different times (half and full cars).
    delays : array_like, optional
        Each road input's delay [s] in place of the speed's, e.g. zeros for a shaker rig that
        drives every wheel in phase.
    solver : {"auto", "general"}
        The model's fast path where it has one (the quarter car's closed form), or the general
        solve, which it equals to 1e-10.
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside ``[f_min, f_max]``.

    Returns
    -------
    HarmonicResponse
        Energy flows, ``eta`` and the comfort and road-holding figures, broadcast over the
        inputs.

    Notes
    -----
    Eq. (3.2)-(3.6) of the paper, on any model. ``p_in = p_cs + p_ct + p_out`` holds to
    rounding (tested). Of ``p_out`` the motors turn the share ``k_e / k_f`` into electrical
    power; of that, ``R_L / (R_m + R_L)`` reaches the load and the rest heats the coil.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.1)-(3.6) (see docs/model.md, readings 3 and 5).
    .. [2] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 5 (ride).

    Examples
    --------
    >>> import regensus
    >>> r = regensus.harmonic(regensus.preset().replace(c_s=400.0), 1.0)
    >>> round(float(r.eta), 3)
    0.528
    """
    from ..model import quarter

    m = as_model(model)
    f = check_frequency(frequency)
    Z = check_range(amplitude, "amplitude", "m", AMPLITUDE)
    if speed is not None:
        check_scalar(speed, "speed", "m/s", SPEED)
    d = _delays(m, speed, delays)
    quarter.check_solver(solver)
    _check_size(m, f, Z, quarter.fast(m, solver))
    sol = quarter.harmonic(m, f, Z, d, policy, solver)
    return HarmonicResponse(sol, speed=speed, delays=d)


def _check_size(m, f, Z, fast):
    try:
        shape = np.broadcast_shapes(np.shape(f), np.shape(Z),
                                    *(np.shape(v) for v in m.values.values()))
    except ValueError:
        raise RegensusInputError(
            "frequency, amplitude and the parameter arrays do not broadcast together: "
            + ", ".join(f"{k} {np.shape(v)}" for k, v in
                        {"frequency": f, "amplitude": Z, **m.values}.items() if np.ndim(v))
        ) from None
    points = float(np.prod(shape)) if shape else 1.0
    weight = 1.0 if fast else (len(m.dofs) / 2.0) ** 2
    check_budget(points * weight, MAX_HARMONIC_POINTS, "harmonic points (frequencies x "
                 "parameter values, weighted by the model's size)",
                 "split the grid (regensus sweep writes large grids in chunks)")


@one_blas_thread
def sweep(model, frequency, *, amplitude=0.015, speed=None, solver: str = "auto",
          policy: str = "warn", **values) -> HarmonicResponse:
    """The response over the full grid of ``frequency`` and each of ``values``.

    Parameters
    ----------
    model : VehicleModel, str or Params
        Base vehicle (scalar parameters).
    frequency : array_like
        Frequencies [Hz], the first axis of the grid.
    amplitude : float
        Road amplitude ``Z`` [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    solver : {"auto", "general"}
        As for :func:`harmonic`.
    policy : {"warn", "error", "clamp"}
        Tire-law policy outside ``[f_min, f_max]``.
    **values : array_like
        Parameter name -> its values [its SI unit]; each is a further axis, in the order given.

    Returns
    -------
    HarmonicResponse
        On the open grid: ``to_xarray()`` names the axes ``frequency`` and the parameters.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (3.2)-(3.6).

    Examples
    --------
    >>> import numpy as np, regensus
    >>> r = regensus.sweep("quarter", np.linspace(1, 10, 4), c_s=[500.0, 1000.0])
    >>> r.to_xarray()["eta"].dims
    ('frequency', 'c_s')
    """
    m = as_model(model)
    axes = [np.atleast_1d(np.asarray(check_frequency(frequency), float))]
    for k, v in values.items():
        a = np.atleast_1d(as_float_array(v, f"sweep {k}", "SI unit"))
        if a.ndim != 1 or a.size == 0:
            raise RegensusInputError(f"sweep {k}: give a non-empty list of values")
        axes.append(a)
    n = len(axes)
    grid = [a.reshape((-1,) + (1,) * (n - 1 - i)) for i, a in enumerate(axes)]
    m = m.replace(**dict(zip(values, grid[1:])))
    return harmonic(m, grid[0], amplitude=amplitude, speed=speed, solver=solver, policy=policy)
