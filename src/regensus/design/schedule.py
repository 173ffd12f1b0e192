"""The optimum excitation by excitation: frequency by frequency over a band (the paper's
"damping values under different frequency bands"), speed by speed on an ISO road or a
measured profile, or class by class, each the exact one-variable optimum of
:mod:`regensus.design.optimize`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from ..io.errors import RegensusInputError
from ..io.glossary import unit as glossary_unit
from ..io.labelled import Labelled
from ..io.threads import one_blas_thread
from ..model.fields import unit_of
from ..roads.profiles import as_profile
from .excitation import excitation, is_profile, is_route
from .objective import (
    Constraints,
    Objective,
    check_weights,
    default_bounds,
)
from .optimize import _exact_1d

__all__ = ["schedule", "Schedule", "protocol_amplitude"]


@dataclass(repr=False)
class Schedule(Labelled):
    """The optimum of one design variable excitation by excitation: frequency by frequency on
    a harmonic road, or speed by speed, or class by class, on ISO roads."""

    frequency: np.ndarray  #: [Hz] (NaN on ISO roads)
    amplitude: np.ndarray  #: [m] (NaN on ISO roads)
    x_opt: np.ndarray  #: the optimal value of ``variable`` [its unit]
    eta: np.ndarray  #: [1]
    body_acc_rms: np.ndarray  #: [m/s^2]
    tire_load_rms: np.ndarray  #: [N]
    feasible: np.ndarray
    at_bound: np.ndarray  #: True where the optimum sits on a bound of the search
    objective: np.ndarray
    lift_off: np.ndarray  #: True where the optimum's peak tire force reaches the static load
    weights: tuple
    form: str
    bounds: tuple
    variable: str = "c_s"  #: the design variable of ``x_opt`` (a vehicle's, e.g. c_s_front)
    over: str = "frequency"  #: what varies along the schedule: frequency, speed or road_class
    values: list = field(default_factory=list)  #: its values (Hz, m/s or class letters)
    model: str = "quarter"

    def to_xarray(self):
        """The schedule as an ``xarray.Dataset`` along ``frequency``.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, output, var

        d = ("frequency",)
        unit = unit_of(self.variable)
        axis = {"frequency": output(d, self.frequency, "frequency"),
                "amplitude": output(d, self.amplitude, "amplitude")}
        if self.over != "frequency":
            d = (self.over,)
            axis = {self.over: output(d, self.values, "speed") if self.over == "speed"
                    else var(d, self.values, "", "ISO 8608 class")}
        return dataset({
            "x_opt": var(d, self.x_opt, unit, f"optimal {self.variable}"),
            **{k: output(d, getattr(self, k), k) for k in
               ("eta", "body_acc_rms", "tire_load_rms", "objective", "feasible", "at_bound",
                "lift_off")},
        }, axis, {"title": "regensus schedule", "variable": self.variable, "over": self.over,
                  "model": self.model, "weights": list(self.weights), "form": self.form,
                  "bounds": list(self.bounds)})

    def headline(self) -> dict:
        unit = glossary_unit(self.over)  # "" for a road class
        return {"variable": (self.variable, ""),
                "x_opt": (np.asarray(self.x_opt), unit_of(self.variable)),
                self.over: (np.asarray(self.values) if self.over != "road_class"
                            else "".join(self.values), unit),
                "feasible": (f"{int(np.sum(self.feasible))} of {self.feasible.size}", "")}

    def plot(self, ax=None):
        """The schedule (see :func:`regensus.output.plots.schedule_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import schedule_figure

        return schedule_figure(self, ax=ax)

    def to_dict(self) -> dict:
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                for k, v in asdict(self).items()}

    def columns(self) -> dict:
        head = ({"frequency [Hz]": self.frequency, "amplitude [m]": self.amplitude}
                if self.over == "frequency" else
                {f"{self.over} [{'m/s' if self.over == 'speed' else ''}]": self.values})
        return {**head, f"{self.variable}_opt [{unit_of(self.variable)}]": self.x_opt,
                "eta [1]": self.eta,
                "body_acc_rms [m/s^2]": self.body_acc_rms,
                "tire_load_rms [N]": self.tire_load_rms,
                "feasible": self.feasible.astype(int), "at_bound": self.at_bound.astype(int),
                "lift_off": self.lift_off.astype(int), "objective [1]": self.objective}


def protocol_amplitude(frequency):
    """The bench protocol's road amplitude (Sec. 5): 15 mm up to 7 Hz, 5 mm from 8 Hz [m].

    Between 7 and 8 Hz (not tested in the paper) the 5 mm of the upper band is used.

    Parameters
    ----------
    frequency : numeric
        Frequency [Hz].

    Returns
    -------
    numeric
        Amplitude [m].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (docs/model.md, reading 8).
    """
    f = np.asarray(frequency, dtype=float)
    return np.where(f <= 7.0, 0.015, 0.005)


@one_blas_thread
def schedule(model, excite, *, variable: str = "c_s", weights=(1.0, 1.0, 1.0), form="ratio",
             efficiency="eta", constraints: Constraints | None = None, bounds=None,
             amplitude=None, speed=None, lines: int = 2000, solver="auto",
             policy="warn") -> Schedule:
    """The exact optimum of one design variable excitation by excitation: the abstract's
    "damping values under different frequency bands", on any model.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The base design.
    excite : array_like, str, sequence of str, RoadProfile or Path
        Frequencies [Hz] (one optimum each); an ISO 8608 class with an array of speeds (one
        optimum per speed); several classes (one optimum each) at one speed; or a measured
        profile (or its file) with an array of speeds (one optimum per speed).
    variable : str
        The design variable (default ``c_s``: every suspension damper of a vehicle).
    weights, form, efficiency, constraints
        As for :func:`optimize` (default equal weights on the normalised terms).
    bounds : (low, high), optional
        The variable's range (default :func:`~regensus.design.objective.default_bounds`).
    amplitude : float or array, optional
        Road amplitude of a harmonic road [m]; default the bench protocol's
        (:func:`protocol_amplitude`).
    speed : float or array, optional
        Vehicle speed [m/s] (an array: the schedule over speeds on one ISO class).
    lines : int
        Spectral lines of an ISO road.
    solver : {"auto", "general"}
        The model's fast path, or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Schedule
        Per excitation, the optimal value, its ``eta``, RMS metrics, feasibility and bound and
        lift-off flags.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, abstract and Sec. 4 (damping by frequency band).
    """
    from ..io.limits import MAX_SCHEDULE_FREQUENCIES, check_budget
    from ..model.catalogue import as_model
    from ..roads.iso8608 import check_speed, class_gd0

    m = as_model(model)
    if not isinstance(variable, str):
        from ..io.errors import short

        raise RegensusInputError(f"variable {short(variable, 40)}: one design variable, a "
                                 "parameter's name (e.g. 'c_s')")
    weights = check_weights(weights)
    check_budget(np.size(speed), MAX_SCHEDULE_FREQUENCIES, "speeds of a schedule")
    from ..io.limits import MAX_LINES, check_count

    lines = check_count(lines, "lines", 10, MAX_LINES)  # whichever road reads it
    speeds = None if speed is None else np.atleast_1d(check_speed(speed)).ravel()
    if is_route(excite):
        raise RegensusInputError("a schedule runs over frequencies, speeds or classes; a route "
                                 "sets its own: give optimize the route instead")
    if is_profile(excite):
        if speeds is None:
            raise RegensusInputError("a schedule on a measured road needs the speeds [m/s]")
        profile = as_profile(excite)
        over, values = "speed", [float(v) for v in speeds]
        specs = [(profile, {"speed": v}) for v in values]
        f = amp = np.full(len(specs), np.nan)
    elif isinstance(excite, str) or (isinstance(excite, (list, tuple)) and excite
                                   and all(isinstance(c, str) for c in excite)):
        classes = [excite] if isinstance(excite, str) else list(excite)
        for c in classes:
            class_gd0(c)
        if speeds is None:
            raise RegensusInputError("a schedule on ISO 8608 roads needs the speed [m/s]")
        if len(classes) > 1 and speeds.size > 1:
            raise RegensusInputError("a schedule runs over classes at one speed, or over "
                                     "speeds on one class")
        over, values = (("road_class", [c.upper() for c in classes]) if len(classes) > 1
                        else ("speed", [float(v) for v in speeds]))
        specs = [(c, {"speed": v, "lines": lines}) for c in classes for v in speeds]
        f = amp = np.full(len(specs), np.nan)
    else:
        from ..model.tire import check_frequency

        f = np.atleast_1d(check_frequency(excite)).ravel()
        if f.size == 0:
            raise RegensusInputError("schedule: no frequencies given [Hz]")
        amp = protocol_amplitude(f) if amplitude is None else amplitude
        amp = excitation(f, amplitude=amp).amplitude
        one = None if speeds is None else float(speeds[0])
        specs = [(fi, {"amplitude": ai, "speed": one}) for fi, ai in zip(f, amp)]
        over, values = "frequency", [float(x) for x in f]
    # a point is an exact one-variable optimum (about 1 ms on the quarter car's closed form;
    # a general solve costs about ten times that, an ISO road a hundred)
    from ..model import quarter

    weight = 1 if (over == "frequency" and quarter.fast(m, solver)) else \
        10 if over == "frequency" else 100
    check_budget(len(specs) * weight, MAX_SCHEDULE_FREQUENCIES,
                 "schedule points (weighted by their cost)")
    cases = [excitation(x, **kw) for x, kw in specs]  # a measured road's lines: after the check
    lo, hi = default_bounds(m, (variable,), None if bounds is None else
                            {variable: bounds})[variable]
    rows = []
    for e in cases:
        obj = Objective(m, e, weights, form, 0.015, constraints, (variable,), efficiency,
                        e.speed, solver, policy)
        x = _exact_1d(obj, lo, hi, grid=401 if obj.closed_form else None)
        mm = obj.metrics(np.array([[x]]), count=False)
        rows.append((x, mm["eta"][0], mm["body_acc_rms"][0], mm["tire_load_rms"][0],
                     float(obj.constraints.violation(mm)[0]) == 0.0, obj.value(mm)[0],
                     float(np.ravel(obj.lift_off_ratio(mm))[0]) >= 1.0))
    a = np.array(rows, dtype=float)
    return Schedule(frequency=np.asarray(f, float), amplitude=np.asarray(amp, float),
                    x_opt=a[:, 0], eta=a[:, 1], body_acc_rms=a[:, 2], tire_load_rms=a[:, 3],
                    feasible=a[:, 4].astype(bool),
                    at_bound=np.isclose(a[:, 0], lo, rtol=1e-9)
                    | np.isclose(a[:, 0], hi, rtol=1e-9),
                    objective=a[:, 5], lift_off=a[:, 6].astype(bool), weights=tuple(weights),
                    form=form, bounds=(lo, hi), variable=variable, over=over, values=values,
                    model=m.name)
