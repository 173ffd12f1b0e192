"""Local elasticities ``S_p(f) = (p / y) dy/dp`` of ``eta``, the RMS comfort acceleration and
the RMS load of the worst tire, on any model.

The quarter car's closed form is written in real arithmetic (:mod:`regensus.model.closed_form`),
so its derivatives are the complex step's, exact to rounding; every other model's (and the
quarter car's with ``solver="general"``) are central differences of the general solve, whose
complex arithmetic the complex step cannot pass through.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...io.errors import RegensusInputError, short
from ...io.labelled import Labelled
from ...io.threads import one_blas_thread
from ...model import quarter
from ...model.catalogue import as_model
from ...model.closed_form import SQRT2
from ...model.fields import field_of, unit_table
from ...model.vehicles import VehicleModel
from .oat import check_parameters, default_frequency

__all__ = ["LocalSensitivity", "elasticities", "default_local_parameters", "OUTPUTS",
           "CENTRAL_STEP"]

#: the outputs of a local study (the glossary's names)
OUTPUTS = ("eta", "body_acc_rms", "tire_load_rms")
#: their units
OUTPUT_UNITS = unit_table("eta", "body_acc_rms", "tire_load_rms", "p_out", "p_load")
#: relative step of the central differences [1]: truncation ~ h^2, rounding ~ eps / h, both
#: about 1e-10 of the derivative here
CENTRAL_STEP = 1e-5
#: relative complex step [1] (no cancellation: any small step is exact to rounding)
COMPLEX_STEP = 1e-30


def default_local_parameters(model) -> tuple:
    """Every parameter of a model but the tire law's band (``f_min``, ``f_max``) and the
    motors' loads ``R_L`` (whose base is often 0, where an elasticity is 0): on the quarter car
    the ten of the paper's study.

    Parameters
    ----------
    model : VehicleModel, str or Params

    Returns
    -------
    tuple of str

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3 (the ten parameters of the local study; see
       docs/model.md).
    """
    m = as_model(model)
    return tuple(k for k in m.values if k not in ("f_min", "f_max")
                 and not (k == "R_L" or k.startswith("R_L_")))


@dataclass(frozen=True, repr=False)
class LocalSensitivity(Labelled):
    """Elasticities ``S_p(f) = (p / y) dy/dp`` [1] of each output ``y`` to each parameter ``p``."""

    frequency: np.ndarray  #: [Hz]
    parameters: tuple
    elasticity: dict  #: output -> parameter -> S_p(f) [1]
    derivative: dict  #: output -> parameter -> dy/dp [unit y / unit p]
    value: dict  #: output -> y(f)
    base: VehicleModel  #: the base model
    method: str = "complex step"  #: how the derivatives were computed

    ROWS = ("frequency",)

    def to_xarray(self):
        """The elasticities as an ``xarray.Dataset`` on ``(parameter, frequency)``: per output
        ``y``, ``elasticity_y`` [1], ``derivative_y`` and the value ``y``.

        Returns
        -------
        xarray.Dataset
            The unit of ``derivative_y`` is that of ``y`` over the parameter's
            (``parameter_unit``).
        """
        from ...io.labelled import dataset, output, var

        params = list(self.parameters)
        coords = {"frequency": output(("frequency",), self.frequency, "frequency"),
                  "parameter": var(("parameter",), params),
                  "parameter_unit": var(("parameter",), [field_of(p).unit for p in params])}
        variables = {}
        for out in self.elasticity:
            unit = OUTPUT_UNITS.get(out, "")
            variables[f"elasticity_{out}"] = var(
                ("parameter", "frequency"), [self.elasticity[out][p] for p in params], "1",
                f"elasticity (p / {out}) d{out}/dp")
            variables[f"derivative_{out}"] = var(
                ("parameter", "frequency"), [self.derivative[out][p] for p in params],
                f"{unit} per parameter_unit", f"derivative d{out}/dp")
            variables[out] = output(("frequency",), self.value[out], out)
        return dataset(variables, coords, {"title": f"regensus local sensitivity ({self.method})",
                                           "model": self.base.name, "preset": self.base.preset})

    def headline(self) -> dict:
        return {"model": (self.base.name, ""), "parameters": (", ".join(self.parameters), ""),
                "frequency": (np.asarray(self.frequency), "Hz"), "method": (self.method, "")}

    def plot(self, ax=None, output="eta"):
        """Heat map of the elasticities (see :func:`regensus.output.plots.elasticity_heatmap`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import elasticity_heatmap

        return elasticity_heatmap(self, output=output, ax=ax)

    def to_dict(self) -> dict:
        out: dict[str, Any] = {"model": self.base.name, "method": self.method,
                               "frequency": self.frequency.tolist()}
        for o in self.elasticity:
            key = "elasticity" if o == "eta" else f"elasticity_{o}"
            out[key] = {p: v.tolist() for p, v in self.elasticity[o].items()}
        out["eta"] = self.value["eta"].tolist()
        return out

    def columns(self) -> dict:
        cols: dict[str, Any] = {"frequency [Hz]": self.frequency}
        for out, per in self.elasticity.items():
            for p, v in per.items():
                cols[f"S_{p} of {out} [1]"] = v
        return cols


@one_blas_thread
def elasticities(model, frequency=None, *, parameters=None, amplitude=0.015, speed=None,
                 step: float | None = None, solver: str = "auto",
                 policy: str = "warn") -> LocalSensitivity:
    """Local elasticities of ``eta``, the RMS comfort acceleration and the RMS load of the
    worst tire to each parameter of any model.

    Parameters
    ----------
    model : VehicleModel, str or Params
        Base model (scalar parameters).
    frequency : array_like, optional
        Frequencies [Hz]; default 1000 points over 0.5-15 Hz.
    parameters : sequence of str, optional
        Parameters to differentiate by (shorthands expand); default
        :func:`default_local_parameters`.
    amplitude : float
        Road amplitude [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    step : float, optional
        Relative step ``h / |p|`` [1]: of the complex step (default 1e-30) or of the central
        differences (default :data:`CENTRAL_STEP`, in [1e-8, 1e-2]).
    solver : {"auto", "general"}
        The model's fast path (the complex step through the quarter car's closed form), or the
        general solve's central differences.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    LocalSensitivity
        Per output and parameter, the elasticity [1] and the derivative over frequency.

    Notes
    -----
    Complex step: ``dy/dp = Im y(p + i h) / h``, exact to rounding with no subtractive
    cancellation. Central differences: ``(y(p + h) - y(p - h)) / 2 h``, truncation of order
    ``h^2`` and rounding of order ``eps / h``: about 1e-10 relative at the default step
    (checked against the complex step on the quarter car, tested). Every parameter is stepped
    at once along a leading axis: one evaluation.

    References
    ----------
    .. [1] J. R. R. A. Martins, P. Sturdza and J. J. Alonso, "The complex-step derivative
       approximation", ACM Trans. Math. Softw. 29 (2003) 245-262.
    """
    m = as_model(model)
    if any(np.ndim(v) for v in m.values.values()):
        raise RegensusInputError("a local study's base model has scalar parameters")
    f = default_frequency(frequency)
    names = default_local_parameters(m) if parameters is None else \
        check_parameters(m, parameters)
    from ...io.limits import AMPLITUDE, as_float_array, check_scalar

    amplitude = check_scalar(amplitude, "amplitude", "m", AMPLITUDE)
    if speed is not None:
        from ...io.limits import SPEED

        speed = check_scalar(speed, "speed", "m/s", SPEED)
    if step is not None:
        if np.ndim(step) != 0:
            raise RegensusInputError(f"step {short(step, 40)}: one relative step [1]")
        step = float(as_float_array(step, "step", "1"))
    if quarter.fast(m, solver):
        return _complex_step(m, f, names, amplitude, policy,
                             COMPLEX_STEP if step is None else step)
    return _central(m, f, names, amplitude, speed, solver, policy,
                    CENTRAL_STEP if step is None else step)


def _result(m, f, names, ys, d, base, method) -> LocalSensitivity:
    elasticity, derivative, value = {}, {}, {}
    for out, y0 in ys.items():
        value[out] = np.array(y0)
        derivative[out] = {p: d[out][i] for i, p in enumerate(names)}
        with np.errstate(divide="ignore", invalid="ignore"):
            elasticity[out] = {p: base[p] * d[out][i] / y0 for i, p in enumerate(names)}
    return LocalSensitivity(frequency=f, parameters=tuple(names), elasticity=elasticity,
                            derivative=derivative, value=value, base=m, method=method)


def _complex_step(m, f, names, amplitude, policy, step) -> LocalSensitivity:
    """The complex step through the quarter car's closed form."""
    if not (np.isfinite(step) and 0 < step <= 1e-10):
        raise RegensusInputError(f"step = {step!r}: the relative complex step must be in "
                                 "(0, 1e-10]")
    base = {k: float(v) for k, v in m.values.items()}
    n = len(names)
    values = {k: (np.full((n, 1), v, dtype=complex) if k not in ("f_min", "f_max") else v)
              for k, v in base.items()}
    steps = np.empty(n)
    for i, name in enumerate(names):
        h = step * max(abs(base[name]), 1.0)
        steps[i] = h
        values[name][i, 0] += 1j * h
    res = quarter.kernel(values, f[None, :], amplitude, policy)
    y = {"eta": res["eta"], "body_acc_rms": res["body_acc_peak"] / SQRT2,
         "tire_load_rms": res["tire_load_peak"] / SQRT2}
    ys = {k: v.real[0] for k, v in y.items()}
    d = {k: v.imag / steps[:, None] for k, v in y.items()}
    return _result(m, f, names, ys, d, base, "complex step")


def _central(m, f, names, amplitude, speed, solver, policy, step) -> LocalSensitivity:
    """Central differences of the general solve, every parameter stepped at once."""
    from ...response.harmonic import harmonic

    if not (np.isfinite(step) and 1e-8 <= step <= 1e-2):
        raise RegensusInputError(f"step = {step!r}: the relative step must be in [1e-8, 1e-2]")
    n = len(names)
    base = {k: float(v) for k, v in m.values.items()}
    h = np.array([step * (abs(base[k]) if base[k] != 0 else 1.0) for k in names])
    changes = {}
    for i, k in enumerate(names):  # rows: base, then +h and -h of each parameter
        col = np.full(2 * n + 1, base[k])
        col[2 * i + 1] += h[i]
        col[2 * i + 2] -= h[i]
        changes[k] = col[:, None]
    r = harmonic(m.replace(**changes), f[None, :], amplitude=amplitude, speed=speed,
                 solver="general", policy=policy)
    shape = (2 * n + 1, f.size)
    y = {"eta": np.broadcast_to(r.eta, shape),
         "body_acc_rms": np.broadcast_to(r.body_acc_rms, shape),
         "tire_load_rms": np.broadcast_to(r.tire_load_rms, shape)}
    ys = {k: v[0] for k, v in y.items()}
    d = {k: (v[1::2] - v[2::2]) / (2 * h[:, None]) for k, v in y.items()}
    return _result(m, f, names, ys, d, base,
                   f"central differences, relative step {step:g}")
