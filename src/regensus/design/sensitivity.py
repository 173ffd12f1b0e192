"""Sensitivity of the energy efficiency (and comfort, road holding) to the parameters.

Three views, Sec. 3.2 and Fig. 3 of the paper and beyond:

- :func:`one_at_a_time`: ``eta(f)`` at several levels of one parameter, the others held (Fig. 3);
- :func:`local_elasticities`: exact ``S_p(f) = (p / y) dy/dp`` by the complex-step derivative of
  the closed form (no finite differences: exact to rounding);
- :func:`sobol_indices`: global first-order and total Sobol indices over parameter ranges, with
  SALib's Saltelli/Sobol sampling and bootstrap confidence intervals.

:func:`paper_claims` tests the paper's statements about Fig. 3 with these numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from ..io.fileio import read_toml
from ..io.labelled import Labelled
from ..io.limits import check_seed
from ..model import motor
from ..model.closed_form import KERNEL_KEYS, closed_form
from ..model.closed_form import SQRT2 as _SQRT2  # peak to RMS of a sine
from ..model.params import FIELD_BY_NAME, Params
from ..model.tire import check_frequency, tire_damping

__all__ = [
    "one_at_a_time",
    "OATResult",
    "local_elasticities",
    "LocalSensitivity",
    "sobol_indices",
    "sobol_indices_model",
    "one_at_a_time_model",
    "local_elasticities_model",
    "default_model_parameters",
    "SobolResult",
    "default_ranges",
    "default_model_ranges",
    "check_ranges",
    "check_model_ranges",
    "load_ranges",
    "sobol_sample",
    "sobol_analyze",
    "paper_claims",
]


#: the structural parameters of Fig. 3, panels (a)-(e)
FIG3_PARAMETERS = ("m_s", "m_t", "c_s", "k_s", "k_t")
#: the parameters whose elasticities are computed by default
LOCAL_PARAMETERS = ("m_s", "m_t", "k_s", "k_t", "c_s", "k_e", "k_f", "R_m", "alpha", "beta")
#: outputs analysed, with the kernel quantity each is proportional to
OUTPUTS = {"eta": "eta", "body_acc_rms": "body_acc_peak", "tire_load_rms": "tire_load_peak"}
#: units of the outputs analysed (those of a vehicle model's objective included)
OUTPUT_UNITS = {"eta": "1", "body_acc_rms": "m/s^2", "tire_load_rms": "N", "p_out": "W",
                "p_motor": "W", "comfort_rms": "m/s^2"}


def _field(name):
    """The glossary entry of a quarter-car or vehicle-model parameter."""
    from ..model.vehicles import field_of

    return field_of(name)


def _evaluate_values(values: dict, frequency, amplitude, policy="warn") -> dict:
    """The kernel on raw parameter values (may be complex: no validation, for complex step)."""
    c_t = tire_damping(frequency, values["alpha"], values["beta"], values["f_min"],
                       values["f_max"], policy=policy)
    c_eq = motor.c_eq(values["k_e"], values["k_f"], values["R_m"], values["R_L"])
    out = closed_form(values["m_s"], values["m_t"], values["k_s"], values["k_t"], values["c_s"],
                  c_eq, c_t, 2 * np.pi * np.asarray(frequency), amplitude)
    res = dict(zip(KERNEL_KEYS, out))
    return {name: (res[k] / _SQRT2 if name != "eta" else res[k]) for name, k in OUTPUTS.items()}


# --- one at a time (Fig. 3) ---------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class OATResult(Labelled):
    """``eta(f)`` for levels of each parameter, the others at the base set."""

    frequency: np.ndarray  #: [Hz]
    levels: dict[str, np.ndarray]  #: parameter -> its values [SI unit of the parameter]
    eta: dict[str, np.ndarray]  #: parameter -> eta [1], shape (levels, frequencies)
    base: Params  #: or the VehicleModel

    def to_dict(self) -> dict:
        return {"frequency": self.frequency.tolist(),
                "levels": {k: v.tolist() for k, v in self.levels.items()},
                "eta": {k: v.tolist() for k, v in self.eta.items()}}

    def to_xarray(self):
        """Fig. 3 as an ``xarray.Dataset``: per parameter ``p`` a variable ``eta_vs_p`` on the
        axes ``(p, frequency)``, the axis ``p`` holding its levels.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, var

        coords = {"frequency": var(("frequency",), self.frequency, "Hz", "excitation frequency")}
        variables = {}
        for k, lv in self.levels.items():
            coords[k] = var((k,), lv, _field(k).unit, _field(k).description)
            variables[f"eta_vs_{k}"] = var((k, "frequency"), self.eta[k], "1",
                                           f"energy efficiency at levels of {k}")
        return dataset(variables, coords, {"title": "regensus one-at-a-time sensitivity (Fig. 3)",
                                           "parameter_set": self.base.name})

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
                                       "unit": _field(k).unit, "frequency": F.ravel(),
                                       "eta": np.asarray(self.eta[k]).ravel()}))
        frame = pd.concat(parts, ignore_index=True)
        frame.attrs["units"] = {"level": "unit column", "frequency": "Hz", "eta": "1"}
        return frame

    def headline(self) -> dict:
        return {"parameters": (", ".join(self.levels), ""),
                "frequency": (np.asarray(self.frequency), "Hz")}

    def plot(self, ax=None):
        """Fig. 3 (see :func:`regensus.output.plots.oat_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import oat_figure

        return oat_figure(self, ax=ax)

    def columns(self) -> dict:
        cols: dict[str, Any] = {"frequency [Hz]": self.frequency}
        for k, lv in self.levels.items():
            unit = _field(k).unit
            for v, row in zip(lv, self.eta[k]):
                cols[f"eta [1] at {k}={v:g} {unit}"] = row
        return cols


def one_at_a_time(params: Params, frequency=None, parameters=FIG3_PARAMETERS,
                  factors=(0.6, 0.8, 1.0, 1.2, 1.4), values: dict | None = None,
                  amplitude=0.015, policy="warn") -> OATResult:
    """Fig. 3: ``eta(f)`` at several levels of each parameter in turn.

    Parameters
    ----------
    params : Params
        Base set (scalar).
    frequency : array_like, optional
        Frequencies [Hz]; default 1000 points over 0.5-15 Hz.
    parameters : sequence of str
        Parameters varied one at a time.
    factors : sequence of float
        Levels as multiples of the base value (default -40 % to +40 %).
    values : dict, optional
        Absolute levels per parameter [its SI unit], overriding ``factors`` for those given.
    amplitude : float
        Road amplitude [m] (``eta`` does not depend on it: the model is linear).

    Returns
    -------
    OATResult
        Per parameter, its levels [its SI unit] and ``eta`` [1] of shape (levels, frequencies).

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2 and Fig. 3.
    """
    f = check_frequency(np.linspace(0.5, 15, 1000) if frequency is None else frequency)
    factors = np.asarray(factors, dtype=float)
    if factors.size == 0 or np.any(~np.isfinite(factors) | (factors <= 0)):
        raise RegensusInputError("OAT factors must be finite and > 0 (multiples of the base value)")
    levels, eta = {}, {}
    from ..response.harmonic import harmonic_response

    for name in parameters:
        _check_name(name)
        lv = np.asarray(values[name], float) if values and name in values else \
            factors * float(getattr(params, name))
        if lv.ndim != 1 or lv.size == 0:
            raise RegensusInputError(f"OAT levels of {name}: need a non-empty list")
        r = harmonic_response(params.replace(**{name: lv[:, None]}), f[None, :], amplitude,
                              policy=policy)
        levels[name], eta[name] = lv, np.asarray(r.eta)
    return OATResult(frequency=f, levels=levels, eta=eta, base=params)


def _check_name(name):
    if name not in FIELD_BY_NAME or name in ("f_min", "f_max"):
        valid = ", ".join(n for n in FIELD_BY_NAME if n not in ("f_min", "f_max"))
        raise RegensusInputError(f"unknown parameter {name!r}; valid: {valid}")


# --- local, exact ------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class LocalSensitivity(Labelled):
    """Elasticities ``S_p(f) = (p / y) dy/dp`` [1] of each output ``y`` to each parameter ``p``."""

    frequency: np.ndarray  #: [Hz]
    parameters: tuple[str, ...]
    elasticity: dict[str, dict[str, np.ndarray]]  #: output -> parameter -> S_p(f) [1]
    derivative: dict[str, dict[str, np.ndarray]]  #: output -> parameter -> dy/dp [unit y/unit p]
    value: dict[str, np.ndarray]  #: output -> y(f)
    base: Params  #: or the VehicleModel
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
        from ..io.labelled import dataset, var

        params = list(self.parameters)
        coords = {"frequency": var(("frequency",), self.frequency, "Hz", "excitation frequency"),
                  "parameter": var(("parameter",), params),
                  "parameter_unit": var(("parameter",), [_field(p).unit for p in params])}
        variables = {}
        for out in self.elasticity:
            unit = OUTPUT_UNITS.get(out, "")
            variables[f"elasticity_{out}"] = var(
                ("parameter", "frequency"), [self.elasticity[out][p] for p in params], "1",
                f"elasticity (p / {out}) d{out}/dp")
            variables[f"derivative_{out}"] = var(
                ("parameter", "frequency"), [self.derivative[out][p] for p in params],
                f"{unit} per parameter_unit", f"derivative d{out}/dp")
            variables[out] = var(("frequency",), self.value[out], unit, out)
        return dataset(variables, coords, {"title": f"regensus local sensitivity ({self.method})",
                                           "parameter_set": self.base.name})

    def headline(self) -> dict:
        return {"parameters": (", ".join(self.parameters), ""),
                "frequency": (np.asarray(self.frequency), "Hz")}

    def plot(self, ax=None, output="eta"):
        """Heat map of the elasticities (see :func:`regensus.output.plots.elasticity_heatmap`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import elasticity_heatmap

        return elasticity_heatmap(self, output=output, ax=ax)

    def to_dict(self) -> dict:
        return {
            "frequency": self.frequency.tolist(),
            "elasticity": {p: v.tolist() for p, v in self.elasticity["eta"].items()},
            "elasticity_body_acc_rms": {p: v.tolist()
                                        for p, v in self.elasticity["body_acc_rms"].items()},
            "elasticity_tire_load_rms": {p: v.tolist()
                                         for p, v in self.elasticity["tire_load_rms"].items()},
            "eta": self.value["eta"].tolist(),
        }

    def columns(self) -> dict:
        cols: dict[str, Any] = {"frequency [Hz]": self.frequency}
        for out, per in self.elasticity.items():
            for p, v in per.items():
                cols[f"S_{p} of {out} [1]"] = v
        return cols


def local_elasticities(params: Params, frequency=None, parameters=LOCAL_PARAMETERS,
                       amplitude=0.015, policy="warn", step: float = 1e-30) -> LocalSensitivity:
    """Exact local elasticities of ``eta``, RMS body acceleration and RMS tire load.

    Parameters
    ----------
    params : Params
        Base set (scalar).
    frequency : array_like, optional
        Frequencies [Hz]; default 1000 points over 0.5-15 Hz.
    parameters : sequence of str
        Parameters to differentiate by.
    step : float
        Relative complex step ``h / |p|`` [1].

    Returns
    -------
    LocalSensitivity
        Per output and parameter, the elasticity [1] and the derivative over frequency.

    Notes
    -----
    Complex step: ``dy/dp = Im y(p + i h) / h``. The closed form is written in real arithmetic
    (:func:`regensus.model.closed_form.closed_form`), so this is exact to rounding with no
    subtractive cancellation, unlike finite differences. All parameters are stepped at once
    along a new leading axis, so one vectorised evaluation gives every derivative.

    References
    ----------
    .. [1] J. R. R. A. Martins, P. Sturdza and J. J. Alonso, "The complex-step derivative
       approximation", ACM Trans. Math. Softw. 29 (2003) 245-262.
    """
    f = check_frequency(np.linspace(0.5, 15, 1000) if frequency is None else frequency)
    for name in parameters:
        _check_name(name)
    base = params.values()
    n = len(parameters)
    values: dict[str, Any] = {}
    steps = np.empty(n)
    for k, v in base.items():
        values[k] = np.full((n, 1), v, dtype=complex)
    for i, name in enumerate(parameters):
        h = step * max(abs(base[name]), 1.0)
        steps[i] = h
        values[name][i, 0] += 1j * h
    res = _evaluate_values({k: (v if k not in ("f_min", "f_max") else base[k])
                            for k, v in values.items()}, f[None, :], amplitude, policy)
    elasticity, derivative, value = {}, {}, {}
    for out, y in res.items():
        y0 = y.real[0]
        d = y.imag / steps[:, None]
        value[out] = y0
        derivative[out] = {p: d[i] for i, p in enumerate(parameters)}
        with np.errstate(divide="ignore", invalid="ignore"):
            elasticity[out] = {p: base[p] * d[i] / y0 for i, p in enumerate(parameters)}
    return LocalSensitivity(frequency=f, parameters=tuple(parameters), elasticity=elasticity,
                            derivative=derivative, value=value, base=params)


# --- global (Sobol) ----------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class SobolResult(Labelled):
    """First-order and total Sobol indices per output and frequency, with confidence intervals."""

    frequency: np.ndarray  #: [Hz]; with a band average, the band's frequencies
    names: tuple[str, ...]
    bounds: dict[str, tuple[float, float]]  #: parameter ranges [SI units]
    S1: dict[str, np.ndarray]  #: output -> (frequencies (or 1 for a band), parameters)
    S1_conf: dict[str, np.ndarray]
    ST: dict[str, np.ndarray]
    ST_conf: dict[str, np.ndarray]
    samples: int  #: base samples N (the model ran N (D + 2) times per frequency)
    seed: int
    conf_level: float
    band_average: bool = False
    labels: list = field(default_factory=list)  #: frequency labels of the rows

    def to_xarray(self):
        """The indices as an ``xarray.Dataset`` on ``(frequency, parameter)`` (``band`` for a
        band average): per output ``y``, ``S1_y``, ``S1_conf_y``, ``ST_y``, ``ST_conf_y``.

        Returns
        -------
        xarray.Dataset
            The seed, the sample count and the confidence level in the dataset's ``attrs``.
        """
        from ..io.labelled import dataset, var

        row = "band" if self.band_average else "frequency"
        labels = [str(x) for x in self.labels] if self.band_average else \
            np.asarray(self.labels, float)
        coords = {row: var((row,), labels, "Hz", "excitation frequency (or band)"),
                  "parameter": var(("parameter",), list(self.names))}
        variables = {}
        for out in self.S1:
            for key, long_name in (("S1", "first-order Sobol index"),
                                   ("S1_conf", "confidence half-width of S1"),
                                   ("ST", "total Sobol index"),
                                   ("ST_conf", "confidence half-width of ST")):
                variables[f"{key}_{out}"] = var((row, "parameter"), getattr(self, key)[out], "1",
                                                f"{long_name} of {out}")
        return dataset(variables, coords, {
            "title": "regensus Sobol indices (SALib)", "seed": self.seed,
            "samples": self.samples, "conf_level": self.conf_level,
            "bounds": {k: list(v) for k, v in self.bounds.items()}})

    def headline(self) -> dict:
        return {"parameters": (", ".join(self.names), ""), "samples": (self.samples, ""),
                "seed": (self.seed, ""), "rows": (len(self.labels), "")}

    def plot(self, ax=None, output="eta"):
        """Bar charts of the indices (see :func:`regensus.output.plots.sobol_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import sobol_figure

        return sobol_figure(self, output=output, ax=ax)

    def to_dict(self) -> dict:
        def per(d):
            return {p: d["eta"][:, i].tolist() for i, p in enumerate(self.names)}

        out = {"frequency": self.labels, "names": list(self.names),
               "bounds": {k: list(v) for k, v in self.bounds.items()},
               "S1": per(self.S1), "S1_conf": per(self.S1_conf),
               "ST": per(self.ST), "ST_conf": per(self.ST_conf),
               "samples": self.samples, "seed": self.seed, "conf_level": self.conf_level,
               "band_average": self.band_average, "outputs": {}}
        for o in self.S1:
            out["outputs"][o] = {
                key: {p: getattr(self, key)[o][:, i].tolist() for i, p in enumerate(self.names)}
                for key in ("S1", "S1_conf", "ST", "ST_conf")
            }
        return out

    def columns(self) -> dict:
        rows = [(lab, o, p, i, j) for j, lab in enumerate(self.labels) for o in self.S1
                for i, p in enumerate(self.names)]
        return {
            "frequency [Hz]": [r[0] for r in rows],
            "output": [r[1] for r in rows],
            "parameter": [r[2] for r in rows],
            "S1 [1]": [self.S1[r[1]][r[4], r[3]] for r in rows],
            "S1_conf [1]": [self.S1_conf[r[1]][r[4], r[3]] for r in rows],
            "ST [1]": [self.ST[r[1]][r[4], r[3]] for r in rows],
            "ST_conf [1]": [self.ST_conf[r[1]][r[4], r[3]] for r in rows],
        }


def default_ranges(params: Params, names=FIG3_PARAMETERS, spread=0.2) -> dict:
    """``±spread`` around the base set, for each of ``names`` [SI units].

    Parameters
    ----------
    params : Params
        Base set.
    names : sequence of str
        Parameters to vary.
    spread : float
        Relative half-width [1].

    Returns
    -------
    dict
        Name -> ``(low, high)`` [SI units].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2 (the parameters of Fig. 3).
    """
    return {n: (float(getattr(params, n)) * (1 - spread), float(getattr(params, n)) * (1 + spread))
            for n in names}


def check_ranges(ranges: dict, where: str = "ranges") -> dict:
    """Validate ``{name: (low, high)}``: known names, low < high, physically allowed bounds.

    Parameters
    ----------
    ranges : dict
        Name -> ``[low, high]`` [SI units].
    where : str
        How error messages name the source.

    Returns
    -------
    dict
        Name -> ``(low, high)`` as floats.

    References
    ----------
    .. [1] The documented ranges of the parameters: :mod:`regensus.io.limits`.
    """
    from ..io.limits import toml_numbers

    if not isinstance(ranges, dict):
        raise RegensusInputError(f"{where}: ranges must be a table of name = [low, high], "
                                 f"got {ranges!r}")
    if not ranges:
        raise RegensusInputError(f"{where}: no parameter ranges given")
    out = {}
    for name, pair in ranges.items():
        _check_name(name)
        unit = FIELD_BY_NAME[name].unit
        pair = list(pair) if isinstance(pair, tuple) else pair
        if not isinstance(pair, list) or len(pair) != 2:
            raise RegensusInputError(f"{where}: {name} = {pair!r} must be [low, high] in {unit}")
        try:
            lo, hi = toml_numbers(pair, f"{where}: {name}", unit)
        except RegensusInputError as exc:
            raise RegensusInputError(f"{exc}; {name} must be [low, high] in {unit}") from None
        if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
            raise RegensusInputError(
                f"{where}: {name} range [{lo:g}, {hi:g}] {unit}: low must be below high")
        from ..model.params import _check

        try:
            _check(name, lo)
            _check(name, hi)
        except RegensusInputError as exc:
            raise RegensusInputError(f"{where}: range of {exc}") from None
        out[name] = (lo, hi)
    return out


def load_ranges(path) -> dict:
    """Read ``name = [low, high]`` pairs (top level or under ``[ranges]``) from a TOML file.

    Parameters
    ----------
    path : str or path-like
        A ranges file (``regensus formats ranges``).

    Returns
    -------
    dict
        Name -> ``(low, high)`` [SI units].

    References
    ----------
    .. [1] The ``ranges`` file format: ``regensus formats ranges``.
    """
    doc = read_toml(path, "ranges file")
    return check_ranges(doc.get("ranges", doc), where=str(path))


def sobol_sample(problem: dict, samples: int, seed: int) -> np.ndarray:
    """Saltelli's sample for first-order and total indices (SALib ``sample.sobol``).

    Parameters
    ----------
    problem : dict
        SALib's problem: ``num_vars``, ``names``, ``bounds``.
    samples : int
        Base samples ``N`` (a power of two).
    seed : int
        Seed of the scrambled Sobol sequence.

    Returns
    -------
    numpy.ndarray
        ``N (D + 2)`` rows of parameter values.

    References
    ----------
    .. [1] A. Saltelli, "Making best use of model evaluations to compute sensitivity indices",
       Comput. Phys. Commun. 145 (2002) 280-297.
    """
    from SALib.sample import sobol

    return sobol.sample(problem, int(samples), calc_second_order=False, seed=check_seed(seed))


def sobol_analyze(problem: dict, Y: np.ndarray, seed: int, conf_level: float = 0.95,
                  num_resamples: int = 100):
    """First-order and total indices of each column of ``Y`` (SALib ``analyze.sobol``).

    Returns ``(S1, S1_conf, ST, ST_conf)``, each of shape ``(columns, parameters)``.

    Parameters
    ----------
    problem : dict
        SALib's problem.
    Y : numpy.ndarray
        Model outputs, one column per output (or frequency).
    seed : int
        Seed of the bootstrap.
    conf_level : float
        Confidence level of the intervals [1].
    num_resamples : int
        Bootstrap resamples.

    Returns
    -------
    S1, S1_conf, ST, ST_conf : numpy.ndarray
        Each of shape ``(columns, parameters)``.

    References
    ----------
    .. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design
       and estimator for the total sensitivity index", Comput. Phys. Commun. 181 (2010)
       259-270.
    """
    from SALib.analyze import sobol
    from tqdm import tqdm

    Y = np.asarray(Y).reshape(len(Y), -1)
    columns = tqdm(range(Y.shape[1]), desc="Sobol analysis", unit="frequency", leave=False,
                   disable=None if Y.shape[1] > 50 else True)
    seed = check_seed(seed)
    # SALib seeds its bootstrap only ``if seed:``, so seed 0 would mean "unseeded" and the
    # intervals would change from run to run: a Generator of our own is passed instead (for
    # seed != 0 it draws the same stream as SALib's own default_rng(seed) would)
    rows = [sobol.analyze(problem, Y[:, j], calc_second_order=False, num_resamples=num_resamples,
                          conf_level=conf_level, seed=np.random.default_rng(seed))
            for j in columns]
    return tuple(np.array([r[k] for r in rows]) for k in ("S1", "S1_conf", "ST", "ST_conf"))


def sobol_indices(params: Params, ranges: dict | None = None, frequency=None,
                  samples: int = 1024, seed: int = 0, band_average: bool = False,
                  amplitude: float = 0.015, conf_level: float = 0.95, num_resamples: int = 100,
                  outputs=tuple(OUTPUTS), policy: str = "warn") -> SobolResult:
    """Sobol first-order and total indices of ``eta`` (and RMS body acceleration, tire load).

    Parameters
    ----------
    params : Params
        Base set: parameters without a range stay at their base value.
    ranges : dict, optional
        ``{name: (low, high)}`` in SI units; default ±20 % on m_s, m_t, k_s, k_t, c_s.
    frequency : array_like, optional
        Frequencies [Hz]; default 30 points over 0.5-15 Hz.
    samples : int
        Base sample count ``N`` (a power of two for Sobol' sequences).
    seed : int
        Seed of the scrambled Sobol' sequence and of the bootstrap.
    band_average : bool
        Analyse the mean of each output over ``frequency`` instead of each frequency.

    Returns
    -------
    SobolResult
        Per output, first-order and total indices with their confidence intervals, by
        frequency (or for the band), and the seed.

    Notes
    -----
    SALib ``sample.sobol`` (Saltelli's scheme, no second-order terms) and ``analyze.sobol``
    (Saltelli 2010 / Jansen estimators, bootstrap confidence intervals at ``conf_level``). The
    model runs once, vectorised over all ``N (D + 2)`` samples and all frequencies.

    References
    ----------
    .. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design
       and estimator for the total sensitivity index", Comput. Phys. Commun. 181 (2010)
       259-270.
    .. [2] J. Herman and W. Usher, "SALib: an open-source Python library for sensitivity
       analysis", J. Open Source Softw. 2 (2017) 97.
    """
    ranges = check_ranges(default_ranges(params) if ranges is None else ranges)
    if int(samples) != samples or samples < 8:
        raise RegensusInputError(f"samples = {samples}: the base sample count must be >= 8")
    f = check_frequency(np.linspace(0.5, 15, 30) if frequency is None else np.ravel(frequency))
    names = tuple(ranges)
    problem = {"num_vars": len(names), "names": list(names),
               "bounds": [list(ranges[n]) for n in names]}
    X = sobol_sample(problem, int(samples), seed)
    values = params.values()
    for i, n in enumerate(names):
        values[n] = X[:, i][:, None]
    Y = _evaluate_values(values, f[None, :], amplitude, policy)
    labels = [float(x) for x in f]
    if band_average:
        Y = {k: v.mean(axis=1, keepdims=True) for k, v in Y.items()}
        labels = [f"{f.min():g}-{f.max():g} (mean)"]
    S1, S1c, ST, STc = {}, {}, {}, {}
    for out in outputs:
        S1[out], S1c[out], ST[out], STc[out] = sobol_analyze(
            problem, Y[out], seed=seed, conf_level=conf_level, num_resamples=num_resamples)
    return SobolResult(frequency=f, names=names, bounds=ranges, S1=S1, S1_conf=S1c, ST=ST,
                       ST_conf=STc, samples=int(samples), seed=seed, conf_level=conf_level,
                       band_average=band_average, labels=labels)


#: outputs of the Sobol study of a vehicle model (see :func:`sobol_indices_model`)
MODEL_OUTPUTS = ("eta", "p_motor", "comfort_acc_rms", "tire_load_rms")


def check_model_ranges(model, ranges: dict, where: str = "ranges") -> dict:
    """Validate ``{name: (low, high)}`` against a vehicle model's parameters and their ranges.

    Parameters
    ----------
    model : VehicleModel
        The model whose parameters are named.
    ranges : dict
        Name -> ``[low, high]`` [SI units].
    where : str
        How error messages name the source.

    Returns
    -------
    dict
        Name -> ``(low, high)`` as floats.

    References
    ----------
    .. [1] The documented ranges of the parameters: :mod:`regensus.io.limits`.
    """
    from ..io.limits import toml_numbers
    from ..model.params import check_field
    from ..model.vehicles import field_of

    if not isinstance(ranges, dict) or not ranges:
        raise RegensusInputError(f"{where}: ranges must be a non-empty table of "
                                 "name = [low, high]")
    out = {}
    for name, pair in ranges.items():
        if name not in model.values:
            raise RegensusInputError(f"{where}: {name!r} is not a parameter of the model "
                                     f"{model.name!r}: {', '.join(model.values)}")
        unit = field_of(name).unit
        pair = list(pair) if isinstance(pair, tuple) else pair
        if not isinstance(pair, list) or len(pair) != 2:
            raise RegensusInputError(f"{where}: {name} = {pair!r} must be [low, high] in {unit}")
        lo, hi = toml_numbers(pair, f"{where}: {name}", unit)
        if not lo < hi:
            raise RegensusInputError(f"{where}: {name} range [{lo:g}, {hi:g}] {unit}: low must "
                                     "be below high")
        check_field(field_of(name), np.array([lo, hi]))
        out[name] = (lo, hi)
    return out


def default_model_ranges(model) -> dict:
    """±20 % on the sprung mass and on every suspension's spring and damper.

    Parameters
    ----------
    model : VehicleModel
        Base model.

    Returns
    -------
    dict
        Name -> ``(low, high)`` [SI units].

    References
    ----------
    .. [1] A. Saltelli et al., Global Sensitivity Analysis: The Primer, Wiley (2008), ch. 1
       (factor ranges).
    """
    keys = [k for k in model.values if k == "m_s" or k.startswith(("k_s", "c_s"))]
    return {k: (0.8 * float(model.values[k]), 1.2 * float(model.values[k])) for k in keys}


def sobol_indices_model(model, ranges: dict | None = None, frequency=None, samples: int = 256,
                        seed: int = 0, band_average: bool = False, amplitude: float = 0.015,
                        speed=None, conf_level: float = 0.95, num_resamples: int = 100,
                        policy: str = "warn") -> SobolResult:
    """Sobol indices of a vehicle model's outputs over any of its parameters.

    Parameters
    ----------
    model : VehicleModel
        Base vehicle: parameters without a range stay at their base value.
    ranges : dict, optional
        ``{name: (low, high)}`` [SI]; default :func:`default_model_ranges`.
    frequency : array_like, optional
        Frequencies [Hz]; default 30 points over 0.5-15 Hz.
    samples, seed, band_average, conf_level, num_resamples
        As for :func:`sobol_indices`.
    amplitude : float
        Road amplitude [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).

    Returns
    -------
    SobolResult
        Outputs :data:`MODEL_OUTPUTS`: the vehicle's ``eta``, its motors' power [W], the RMS
        acceleration at its comfort coordinate and the RMS load of its worst tire.

    Notes
    -----
    The same SALib sampling and analysis as :func:`sobol_indices`, with the general solver
    (:func:`regensus.model.harmonic_general`) as the model, vectorised over all samples and
    frequencies; on the quarter car it gives the same indices (tested).

    References
    ----------
    .. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design
       and estimator for the total sensitivity index", Comput. Phys. Commun. 181 (2010)
       259-270.
    .. [2] J. Herman and W. Usher, "SALib: an open-source Python library for sensitivity
       analysis", J. Open Source Softw. 2 (2017) 97.
    """
    from ..io.limits import MAX_SOBOL_EVALUATIONS, check_budget, check_count
    from ..model import harmonic_general

    ranges = check_model_ranges(model, default_model_ranges(model) if ranges is None
                                else ranges)
    samples = check_count(samples, "samples", 8, 2 ** 20)
    f = check_frequency(np.linspace(0.5, 15, 30) if frequency is None else np.ravel(frequency))
    names = tuple(ranges)
    check_budget(float(samples) * (len(names) + 2) * f.size * len(model.dofs) ** 2 / 4,
                 MAX_SOBOL_EVALUATIONS, "model evaluations (N (D + 2) x frequencies, weighted "
                 "by the model's size)", "lower the samples or the frequencies")
    problem = {"num_vars": len(names), "names": list(names),
               "bounds": [list(ranges[n]) for n in names]}
    X = sobol_sample(problem, samples, seed)
    m = model.replace(**{n: X[:, i][:, None] for i, n in enumerate(names)})
    r = harmonic_general(m, f[None, :], amplitude, speed=speed, policy=policy)
    loads = np.stack([r.tire_load(t.name) for t in m.tires()])
    Y = {"eta": np.broadcast_to(r.eta, loads.shape[1:]),
         "p_motor": np.broadcast_to(r.p_motor, loads.shape[1:]),
         "comfort_acc_rms": r.acceleration(m.comfort_dof) / _SQRT2,
         "tire_load_rms": loads.max(axis=0) / _SQRT2}
    labels = [float(x) for x in f]
    if band_average:
        Y = {k: v.mean(axis=1, keepdims=True) for k, v in Y.items()}
        labels = [f"{f.min():g}-{f.max():g} (mean)"]
    S1, S1c, ST, STc = {}, {}, {}, {}
    for out in MODEL_OUTPUTS:
        S1[out], S1c[out], ST[out], STc[out] = sobol_analyze(
            problem, Y[out], seed=seed, conf_level=conf_level, num_resamples=num_resamples)
    return SobolResult(frequency=f, names=names, bounds=ranges, S1=S1, S1_conf=S1c, ST=ST,
                       ST_conf=STc, samples=samples, seed=seed, conf_level=conf_level,
                       band_average=band_average, labels=labels)


# --- one at a time and local, on any vehicle model ----------------------------------------------
def default_model_parameters(model) -> tuple:
    """The parameters a vehicle model's one-at-a-time and local studies vary by default: the
    sprung mass and every suspension spring and damper (those of :func:`default_model_ranges`).

    Parameters
    ----------
    model : VehicleModel

    Returns
    -------
    tuple of str

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2 (the quarter car's choice, per suspension).
    """
    return tuple(default_model_ranges(model))


def _model_names(model, parameters):
    names = default_model_parameters(model) if parameters is None else tuple(parameters)
    for name in names:
        if name not in model.values or name in ("f_min", "f_max"):
            valid = ", ".join(k for k in model.values if k not in ("f_min", "f_max"))
            raise RegensusInputError(f"model {model.name!r}: unknown parameter {name!r}; its "
                                     f"parameters: {valid}")
    return names


def _model_outputs(r, m) -> dict:
    """The quarter car's three outputs on a vehicle: the vehicle's ``eta``, the RMS
    acceleration at its comfort coordinate and the RMS load of its most loaded tire."""
    loads = np.stack([r.tire_load(t.name) for t in m.tires()])
    shape = loads.shape[1:]
    return {"eta": np.broadcast_to(r.eta, shape),
            "body_acc_rms": np.broadcast_to(r.acceleration(m.comfort_dof), shape) / _SQRT2,
            "tire_load_rms": loads.max(axis=0) / _SQRT2}


def one_at_a_time_model(model, frequency=None, parameters=None,
                        factors=(0.6, 0.8, 1.0, 1.2, 1.4), values: dict | None = None,
                        amplitude=0.015, speed=None, policy="warn") -> OATResult:
    """Fig. 3 on any vehicle model: the vehicle's ``eta(f)`` (all its motors over all its
    dissipation) at several levels of each parameter in turn.

    Parameters
    ----------
    model : VehicleModel
        Base model (scalar parameters).
    frequency : array_like, optional
        Frequencies [Hz]; default 1000 points over 0.5-15 Hz.
    parameters : sequence of str, optional
        The model's parameters varied one at a time (default
        :func:`default_model_parameters`).
    factors : sequence of float
        Levels as multiples of the base value.
    values : dict, optional
        Absolute levels per parameter [its SI unit], overriding ``factors`` for those given.
    amplitude : float
        Road amplitude [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars: the wheels' delays).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    OATResult

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2 and Fig. 3, generalised by the model layer.
    """
    from ..model import harmonic_general

    f = check_frequency(np.linspace(0.5, 15, 1000) if frequency is None else frequency)
    factors = np.asarray(factors, dtype=float)
    if factors.size == 0 or np.any(~np.isfinite(factors) | (factors <= 0)):
        raise RegensusInputError("OAT factors must be finite and > 0 (multiples of the base value)")
    levels, eta = {}, {}
    for name in _model_names(model, parameters):
        lv = np.asarray(values[name], float) if values and name in values else \
            factors * float(model.values[name])
        if lv.ndim != 1 or lv.size == 0:
            raise RegensusInputError(f"OAT levels of {name}: need a non-empty list")
        r = harmonic_general(model.replace(**{name: lv[:, None]}), f[None, :], amplitude,
                             speed=speed, policy=policy)
        levels[name] = lv
        eta[name] = np.broadcast_to(r.eta, (lv.size, f.size)).copy()
    return OATResult(frequency=f, levels=levels, eta=eta, base=model)


#: relative step of the central differences of :func:`local_elasticities_model` [1]
CENTRAL_STEP = 1e-5


def local_elasticities_model(model, frequency=None, parameters=None, amplitude=0.015,
                             speed=None, policy="warn",
                             step: float = CENTRAL_STEP) -> LocalSensitivity:
    """Local elasticities of a vehicle model's ``eta``, comfort acceleration and worst tire
    load to each of its parameters, by central differences of the general solver.

    Parameters
    ----------
    model : VehicleModel
        Base model (scalar parameters).
    frequency : array_like, optional
        Frequencies [Hz]; default 1000 points over 0.5-15 Hz.
    parameters : sequence of str, optional
        The model's parameters (default :func:`default_model_parameters`).
    amplitude : float
        Road amplitude [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    step : float
        Relative step ``h / |p|`` [1] (``h / 1`` for a parameter at 0).

    Returns
    -------
    LocalSensitivity
        Outputs ``eta``, ``body_acc_rms`` (at the comfort coordinate) and ``tire_load_rms``
        (the most loaded tire, whose elasticity is that tire's where another one does not
        tie with it).

    Notes
    -----
    The general solver is complex arithmetic, so the complex step of
    :func:`local_elasticities` does not apply; ``(y(p + h) - y(p - h)) / 2 h`` has a
    truncation error of order ``h^2`` and a rounding error of order ``eps / h``: about 1e-10
    relative at the default step, checked against the complex step on the quarter car
    (tested). Every parameter is stepped at once along a leading axis: one solve.

    References
    ----------
    .. [1] J. R. R. A. Martins, P. Sturdza and J. J. Alonso, "The complex-step derivative
       approximation", ACM Trans. Math. Softw. 29 (2003) 245-262 (its comparison with
       central differences).
    """
    from ..model import harmonic_general

    f = check_frequency(np.linspace(0.5, 15, 1000) if frequency is None else frequency)
    names = _model_names(model, parameters)
    if not (np.isfinite(step) and 1e-8 <= step <= 1e-2):
        raise RegensusInputError(f"step = {step!r}: the relative step must be in [1e-8, 1e-2]")
    n = len(names)
    base = {k: float(model.values[k]) for k in names}
    h = np.array([step * max(abs(base[k]), 1.0) if base[k] == 0 else step * abs(base[k])
                  for k in names])
    changes = {}
    for i, k in enumerate(names):  # rows: base, then +h and -h of each parameter
        col = np.full(2 * n + 1, base[k])
        col[2 * i + 1] += h[i]
        col[2 * i + 2] -= h[i]
        changes[k] = col[:, None]
    r = harmonic_general(model.replace(**changes), f[None, :], amplitude, speed=speed,
                         policy=policy)
    elasticity, derivative, value = {}, {}, {}
    for out, y in _model_outputs(r, model).items():
        y0 = y[0]
        d = (y[1::2] - y[2::2]) / (2 * h[:, None])
        value[out] = np.array(y0)
        derivative[out] = {p: d[i] for i, p in enumerate(names)}
        with np.errstate(divide="ignore", invalid="ignore"):
            elasticity[out] = {p: base[p] * d[i] / y0 for i, p in enumerate(names)}
    return LocalSensitivity(frequency=f, parameters=names, elasticity=elasticity,
                            derivative=derivative, value=value, base=model,
                            method=f"central differences, relative step {step:g}")


# --- the paper's claims ---------------------------------------------------------------------
LOW_BAND = (0.5, 2.0)  #: "low frequency", around the 1 Hz body resonance [Hz]
MID_BAND = (3.0, 7.0)  #: "middle frequency" [Hz]
HIGH_BAND = (8.0, 12.0)  #: "high frequency", around the 10 Hz wheel resonance [Hz]
#: a change of eta below this over the ±40 % levels counts as "almost no effect" [1]
NEGLIGIBLE_ETA_CHANGE = 0.02


def _band(f, band):
    return (f >= band[0]) & (f <= band[1])


def paper_claims(oat: OATResult, local: LocalSensitivity) -> dict:
    """The paper's statements on Fig. 3, each computed true or false with the figure behind it.

    Bands: low 0.5-2 Hz, middle 3-7 Hz, high 8-12 Hz. "Almost no effect" / "barely matters":
    the largest change of ``eta`` across the ±40 % levels stays below 0.02 (2 points). Signs and
    steepness use the exact elasticities averaged over each band.

    Parameters
    ----------
    oat : OATResult
        Fig. 3's sweeps.
    local : LocalSensitivity
        The exact elasticities on the same frequencies.

    Returns
    -------
    dict
        ``claims`` (key -> claim, holds, evidence), the bands and the rankings.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 3.2.
    """
    fo, fl = oat.frequency, local.frequency
    S = local.elasticity["eta"]
    D = local.derivative["eta"]

    def spread(name, band):
        e = oat.eta[name][:, _band(fo, band)]
        return float(np.max(e.max(axis=0) - e.min(axis=0)))

    def mean_S(name, band):
        return float(np.mean(S[name][_band(fl, band)]))

    structural = [p for p in FIG3_PARAMETERS if p in S]

    def ranking(band):
        score = {p: float(np.mean(np.abs(S[p][_band(fl, band)]))) for p in S}
        return sorted(score.items(), key=lambda kv: -kv[1])

    low_rank, high_rank = ranking(LOW_BAND), ranking(HIGH_BAND)
    struct_low = [p for p, _ in low_rank if p in structural]
    struct_high = [p for p, _ in high_rank if p in structural]
    full = (0.5, 15.0)
    claims = {}

    def claim(key, text, value, evidence):
        claims[key] = {"claim": text, "holds": bool(value), "evidence": evidence}

    claim("m_s_negligible", "the sprung mass has almost no effect on eta",
          spread("m_s", full) < NEGLIGIBLE_ETA_CHANGE,
          {"max_eta_change_0.5_15Hz": spread("m_s", full), "threshold": NEGLIGIBLE_ETA_CHANGE})
    claim("m_t_lowers_high_not_low",
          "the unsprung mass lowers eta at high frequency and barely matters at low",
          mean_S("m_t", HIGH_BAND) < 0 and spread("m_t", LOW_BAND) < NEGLIGIBLE_ETA_CHANGE,
          {"mean_elasticity_high": mean_S("m_t", HIGH_BAND),
           "max_eta_change_low": spread("m_t", LOW_BAND), "threshold": NEGLIGIBLE_ETA_CHANGE})
    d_low = float(np.mean(np.abs(D["c_s"][_band(fl, LOW_BAND)])))
    d_high = float(np.mean(np.abs(D["c_s"][_band(fl, HIGH_BAND)])))
    claim("c_s_lowers_more_at_low", "eta falls with c_s, more steeply at low frequency",
          bool(np.all(D["c_s"] < 0)) and d_low > d_high,
          {"max_derivative_0.5_15Hz": float(np.max(D["c_s"])),
           "mean_abs_derivative_low_per_Ns_m": d_low, "mean_abs_derivative_high_per_Ns_m": d_high})
    mid_high = (MID_BAND[0], HIGH_BAND[1])
    claim("k_s_low_down_mid_high_up",
          "k_s lowers eta at low frequency and raises it slightly at middle/high frequency",
          mean_S("k_s", LOW_BAND) < 0 and mean_S("k_s", mid_high) > 0,
          {"mean_elasticity_low": mean_S("k_s", LOW_BAND),
           "mean_elasticity_mid_high": mean_S("k_s", mid_high)})
    claim("k_t_raises_high", "k_t raises eta at high frequency", mean_S("k_t", HIGH_BAND) > 0,
          {"mean_elasticity_high": mean_S("k_t", HIGH_BAND)})
    claim("c_s_most_sensitive", "the damper c_s is the most sensitive structural parameter",
          bool(struct_low and struct_high and struct_low[0] == "c_s" and struct_high[0] == "c_s"),
          {"structural_ranking_low": struct_low, "structural_ranking_high": struct_high})
    return {
        "bands_hz": {"low": LOW_BAND, "middle": MID_BAND, "high": HIGH_BAND},
        "ranking_low": [{"parameter": p, "mean_abs_elasticity": s} for p, s in low_rank],
        "ranking_high": [{"parameter": p, "mean_abs_elasticity": s} for p, s in high_rank],
        "claims": claims,
    }
