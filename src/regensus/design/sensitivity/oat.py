"""One at a time (Fig. 3): ``eta(f)`` at several levels of each parameter in turn, the others
held, on any model."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...io.errors import RegensusInputError, short
from ...io.labelled import Labelled
from ...io.limits import MAX_OAT_LEVELS, MAX_SENSITIVITY_FREQUENCIES, check_budget
from ...io.threads import one_blas_thread
from ...model.catalogue import as_model
from ...model.fields import field_of, unit_table
from ...model.tire import check_frequency
from ...model.vehicles import VehicleModel

__all__ = ["OATResult", "one_at_a_time", "default_parameters", "FIG3_PARAMETERS"]

#: the structural parameters of Fig. 3, panels (a)-(e); on a vehicle, each at every corner
FIG3_PARAMETERS = ("m_s", "m_t", "c_s", "k_s", "k_t")


def default_frequency(frequency, points: int = 1000):
    """The frequencies of a sensitivity study [Hz]: ``points`` over 0.5-15 Hz by default,
    checked and bounded."""
    f = check_frequency(np.linspace(0.5, 15, points) if frequency is None else frequency)
    f = np.atleast_1d(np.asarray(f, float)).ravel()
    if f.size == 0:
        raise RegensusInputError("no frequency given [Hz]")
    check_budget(f.size, MAX_SENSITIVITY_FREQUENCIES, "frequencies of a sensitivity study")
    return f


def default_parameters(model) -> tuple:
    """The parameters a one-at-a-time study and a Sobol study vary by default: those of
    Fig. 3 (``m_s``, ``m_t``, ``c_s``, ``k_s``, ``k_t``), each at every corner of a vehicle.

    Parameters
    ----------
    model : VehicleModel, str or Params

    Returns
    -------
    tuple of str

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2 and Fig. 3.
    """
    m = as_model(model)
    return tuple(k for base in FIG3_PARAMETERS for k in m.keys_of(base))


def check_parameters(model: VehicleModel, parameters) -> tuple:
    """The model's parameters named by ``parameters`` (shorthands expanded, e.g. ``c_s`` to
    every corner's), refusing the tire law's band and unknown names."""
    if isinstance(parameters, str):
        parameters = (parameters,)
    if isinstance(parameters, (bytes, dict)) or not hasattr(parameters, "__iter__") or \
            not all(isinstance(name, str) for name in parameters):
        raise RegensusInputError(f"parameters = {short(parameters)}: give parameter names, "
                                 "e.g. ['c_s', 'k_s'] (regensus model show lists them)")
    out = []
    for name in parameters:
        if name in ("f_min", "f_max"):
            raise RegensusInputError(f"{name} is the tire law's fitted band, not a parameter "
                                     "to study")
        for k in model.keys_of(name):
            if k not in out:
                out.append(k)
    if not out:
        raise RegensusInputError("no parameter given")
    return tuple(out)


@dataclass(frozen=True, repr=False)
class OATResult(Labelled):
    """``eta(f)`` for levels of each parameter, the others at the base model's values."""

    frequency: np.ndarray  #: [Hz]
    levels: dict  #: parameter -> its values [SI unit of the parameter]
    eta: dict  #: parameter -> eta [1], shape (levels, frequencies)
    base: VehicleModel  #: the base model

    def to_dict(self) -> dict:
        return {"model": self.base.name, "frequency": self.frequency.tolist(),
                "levels": {k: v.tolist() for k, v in self.levels.items()},
                "eta": {k: v.tolist() for k, v in self.eta.items()}}

    def to_xarray(self):
        """Fig. 3 as an ``xarray.Dataset``: per parameter ``p`` a variable ``eta_vs_p`` on the
        axes ``(p, frequency)``, the axis ``p`` holding its levels.

        Returns
        -------
        xarray.Dataset
        """
        from ...io.labelled import dataset, output, var

        coords = {"frequency": output(("frequency",), self.frequency, "frequency")}
        variables = {}
        for k, lv in self.levels.items():
            coords[k] = var((k,), lv, field_of(k).unit, field_of(k).description)
            variables[f"eta_vs_{k}"] = var((k, "frequency"), self.eta[k], "1",
                                           f"energy efficiency at levels of {k}")
        return dataset(variables, coords, {"title": "regensus one-at-a-time sensitivity (Fig. 3)",
                                           "model": self.base.name, "preset": self.base.preset})

    def to_dataframe(self):
        """A tidy frame: one row per (parameter, level, frequency).

        Returns
        -------
        pandas.DataFrame
            Columns ``parameter``, ``level``, ``unit``, ``frequency``, ``eta``; units in
            ``attrs["units"]``.
        """
        import pandas as pd

        parts = []
        for k, lv in self.levels.items():
            L, F = np.meshgrid(lv, self.frequency, indexing="ij")
            parts.append(pd.DataFrame({"parameter": k, "level": L.ravel(),
                                       "unit": field_of(k).unit, "frequency": F.ravel(),
                                       "eta": np.asarray(self.eta[k]).ravel()}))
        frame = pd.concat(parts, ignore_index=True)
        frame.attrs["units"] = unit_table("frequency", "eta", level="unit column")
        return frame

    def headline(self) -> dict:
        return {"model": (self.base.name, ""), "parameters": (", ".join(self.levels), ""),
                "frequency": (np.asarray(self.frequency), "Hz")}

    def plot(self, ax=None):
        """Fig. 3 (see :func:`regensus.output.plots.oat_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import oat_figure

        return oat_figure(self, ax=ax)

    def columns(self) -> dict:
        cols: dict[str, Any] = {"frequency [Hz]": self.frequency}
        for k, lv in self.levels.items():
            unit = field_of(k).unit
            for v, row in zip(lv, self.eta[k]):
                cols[f"eta [1] at {k}={v:g} {unit}"] = row
        return cols


@one_blas_thread
def one_at_a_time(model, frequency=None, *, parameters=None,
                  factors=(0.6, 0.8, 1.0, 1.2, 1.4), values: dict | None = None,
                  amplitude=0.015, speed=None, solver: str = "auto",
                  policy: str = "warn") -> OATResult:
    """Fig. 3 on any model: ``eta(f)`` (all the motors over all the dissipation) at several
    levels of each parameter in turn.

    Parameters
    ----------
    model : VehicleModel, str or Params
        Base model (scalar parameters).
    frequency : array_like, optional
        Frequencies [Hz]; default 1000 points over 0.5-15 Hz.
    parameters : sequence of str, optional
        Parameters varied one at a time (shorthands expand to every corner); default
        :func:`default_parameters` (Fig. 3's).
    factors : sequence of float
        Levels as multiples of the base value (default -40 % to +40 %).
    values : dict, optional
        Absolute levels per parameter [its SI unit], overriding ``factors`` for those given.
    amplitude : float
        Road amplitude [m] (``eta`` does not depend on it: the model is linear).
    speed : float, optional
        Vehicle speed [m/s] (half and full cars: the wheels' delays).
    solver : {"auto", "general"}
        The model's fast path, or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    OATResult
        Per parameter, its levels [its SI unit] and ``eta`` [1] of shape (levels, frequencies).

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2 and Fig. 3.
    """
    from ...response.harmonic import harmonic

    m = as_model(model)
    f = default_frequency(frequency)
    names = default_parameters(m) if parameters is None else check_parameters(m, parameters)
    from ...io.limits import as_float_array

    if np.size(factors) > MAX_OAT_LEVELS:
        raise RegensusInputError(f"OAT factors: need 1 to {MAX_OAT_LEVELS} values")
    factors = as_float_array(factors, "OAT factors", "1")
    if factors.ndim != 1 or factors.size == 0 or np.any(~np.isfinite(factors) | (factors <= 0)):
        raise RegensusInputError("OAT factors must be finite and > 0 (multiples of the base "
                                 "value)")
    if values is not None and not isinstance(values, dict):
        raise RegensusInputError(f"OAT values {values!r:.40}: a mapping, parameter -> its "
                                 "levels [its SI unit]")
    given = {} if values is None else dict(values)
    for k in given:
        if k not in names:
            raise RegensusInputError(f"OAT levels of {k!r}: not one of the parameters studied "
                                     f"({', '.join(names)})")
    levels, eta = {}, {}
    for name in names:
        if name in given and np.size(given[name]) > MAX_OAT_LEVELS:
            raise RegensusInputError(f"OAT levels of {name}: need 1 to {MAX_OAT_LEVELS} values")
        lv = as_float_array(given[name], f"OAT levels of {name}", field_of(name).unit) \
            if name in given else factors * float(m.values[name])
        if lv.ndim != 1 or lv.size == 0 or lv.size > MAX_OAT_LEVELS:
            raise RegensusInputError(f"OAT levels of {name}: need 1 to {MAX_OAT_LEVELS} values")
        r = harmonic(m.replace(**{name: lv[:, None]}), f[None, :], amplitude=amplitude,
                     speed=speed, solver=solver, policy=policy)
        levels[name] = lv
        eta[name] = np.array(np.broadcast_to(r.eta, (lv.size, f.size)))
    return OATResult(frequency=f, levels=levels, eta=eta, base=m)
