"""Global sensitivity: first-order and total Sobol indices over parameter ranges, on any model,
with SALib's Saltelli sampling and bootstrap confidence intervals."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...io.errors import RegensusInputError
from ...io.labelled import Labelled
from ...io.limits import (
    MAX_SOBOL_EVALUATIONS,
    MAX_SOBOL_SAMPLES,
    check_budget,
    check_count,
    check_seed,
    toml_numbers,
)
from ...io.reading import read_toml
from ...io.threads import one_blas_thread
from ...model.catalogue import as_model
from ...model.fields import check_field, field_of
from .oat import check_parameters, default_frequency, default_parameters

__all__ = ["SobolResult", "sobol", "default_ranges", "check_ranges", "load_ranges",
           "sobol_sample", "sobol_analyze", "OUTPUTS"]

#: the outputs a Sobol study can analyse (the glossary's names); the first three by default
OUTPUTS = ("eta", "body_acc_rms", "tire_load_rms", "p_out", "p_load")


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
    model: str = "quarter"

    def to_xarray(self):
        """The indices as an ``xarray.Dataset`` on ``(frequency, parameter)`` (``band`` for a
        band average): per output ``y``, ``S1_y``, ``S1_conf_y``, ``ST_y``, ``ST_conf_y``.

        Returns
        -------
        xarray.Dataset
            The seed, the sample count and the confidence level in the dataset's ``attrs``.
        """
        from ...io.labelled import dataset, var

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
            "samples": self.samples, "conf_level": self.conf_level, "model": self.model,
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
        from ...output.plots import sobol_figure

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


def default_ranges(model, names=None, spread=0.2) -> dict:
    """``±spread`` around the base model, for each of ``names`` (default
    :func:`~regensus.design.sensitivity.oat.default_parameters`, Fig. 3's) [SI units].

    Parameters
    ----------
    model : VehicleModel, str or Params
        Base model.
    names : sequence of str, optional
        Parameters to vary (shorthands expand to every corner).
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
    m = as_model(model)
    names = default_parameters(m) if names is None else check_parameters(m, names)
    return {n: (float(m.values[n]) * (1 - spread), float(m.values[n]) * (1 + spread))
            for n in names}


def check_ranges(ranges: dict, model="quarter", where: str = "ranges") -> dict:
    """Validate ``{name: (low, high)}``: the model's parameters, low < high, inside each
    parameter's documented range.

    Parameters
    ----------
    ranges : dict
        Name -> ``[low, high]`` [SI units].
    model : VehicleModel, str or Params
        The model whose parameters are named.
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
    m = as_model(model)
    if not isinstance(ranges, dict):
        raise RegensusInputError(f"{where}: ranges must be a table of name = [low, high], "
                                 f"got {ranges!r:.60}")
    if not ranges:
        raise RegensusInputError(f"{where}: no parameter ranges given")
    out = {}
    for name, pair in ranges.items():
        try:
            keys = check_parameters(m, (name,))  # a parameter, or a shorthand for several
        except RegensusInputError as exc:
            raise RegensusInputError(f"{where}: {exc}") from None
        unit = field_of(keys[0]).unit
        pair = list(pair) if isinstance(pair, tuple) else pair
        if not isinstance(pair, list) or len(pair) != 2:
            raise RegensusInputError(f"{where}: {name} = {pair!r:.40} must be [low, high] in "
                                     f"{unit}")
        try:
            lo, hi = toml_numbers(pair, f"{where}: {name}", unit)
        except RegensusInputError as exc:
            raise RegensusInputError(f"{exc}; {name} must be [low, high] in {unit}") from None
        if not lo < hi:
            raise RegensusInputError(
                f"{where}: {name} range [{lo:g}, {hi:g}] {unit}: low must be below high")
        try:
            check_field(field_of(keys[0]), np.array([lo, hi]))
        except RegensusInputError as exc:
            raise RegensusInputError(f"{where}: range of {exc}") from None
        out[name] = (lo, hi)
    return out


def load_ranges(path, model="quarter") -> dict:
    """Read ``name = [low, high]`` pairs (top level or under ``[ranges]``) from a TOML file.

    Parameters
    ----------
    path : str or path-like
        A ranges file (``regensus formats ranges``).
    model : VehicleModel, str or Params
        The model whose parameters it names.

    Returns
    -------
    dict
        Name -> ``(low, high)`` [SI units].

    References
    ----------
    .. [1] The ``ranges`` file format: ``regensus formats ranges``.
    """
    doc = read_toml(path, "ranges file")
    return check_ranges(doc.get("ranges", doc), model, where=str(path))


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


@one_blas_thread
def sobol(model, frequency=None, *, ranges: dict | None = None, outputs=OUTPUTS[:3],
          band_average: bool = False, amplitude=0.015, speed=None, samples: int = 1024,
          seed: int = 0, conf_level: float = 0.95, num_resamples: int = 100,
          solver: str = "auto", policy: str = "warn") -> SobolResult:
    """Sobol first-order and total indices of ``eta`` (and the RMS comfort acceleration, the
    RMS load of the worst tire, the motors' power) on any model.

    Parameters
    ----------
    model : VehicleModel, str or Params
        Base model: parameters without a range stay at their base value.
    frequency : array_like, optional
        Frequencies [Hz]; default 30 points over 0.5-15 Hz.
    ranges : dict, optional
        ``{name: (low, high)}`` in SI units; default ±20 % on Fig. 3's parameters
        (:func:`default_ranges`).
    outputs : sequence of str
        Of :data:`OUTPUTS`.
    band_average : bool
        Analyse the mean of each output over ``frequency`` instead of each frequency.
    amplitude : float
        Road amplitude [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).
    samples : int
        Base sample count ``N``, a power of two (Sobol' sequences); the model runs
        ``N (D + 2)`` times per frequency.
    seed : int
        Seed of the scrambled Sobol' sequence and of the bootstrap.
    conf_level : float
        Confidence level of the bootstrap intervals [1].
    num_resamples : int
        Bootstrap resamples.
    solver : {"auto", "general"}
        The model's fast path, or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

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
    from ...response.harmonic import harmonic

    m = as_model(model)
    ranges = check_ranges(default_ranges(m) if ranges is None else ranges, m)
    samples = check_count(samples, "samples", 8, MAX_SOBOL_SAMPLES)
    if samples & (samples - 1):
        raise RegensusInputError(f"samples = {samples}: Sobol' sequences need a power of two "
                                 f"(e.g. {1 << (samples.bit_length() - 1)} or "
                                 f"{1 << samples.bit_length()})")
    seed = check_seed(seed)
    from ...io.limits import check_flag, check_scalar

    conf_level = check_scalar(conf_level, "conf_level", "1", (1e-6, 1 - 1e-6))
    num_resamples = check_count(num_resamples, "num_resamples", 2, 100_000)
    band_average = check_flag(band_average, "band_average")
    if isinstance(outputs, str):
        outputs = (outputs,)
    if not isinstance(outputs, (tuple, list)):
        raise RegensusInputError(f"sobol outputs {outputs!r:.40}: a sequence of output names "
                                 f"({', '.join(OUTPUTS)})")
    outputs = tuple(outputs)
    if not outputs:
        raise RegensusInputError("sobol: no output to analyse")
    from ...io.limits import check_choice

    for o in outputs:
        check_choice(o, "output", OUTPUTS, "sobol")
    f = default_frequency(frequency, 30)
    names = tuple(ranges)
    check_budget(float(samples) * (len(names) + 2) * f.size * (len(m.dofs) / 2) ** 2,
                 MAX_SOBOL_EVALUATIONS, "model evaluations (N (D + 2) x frequencies, weighted "
                 "by the model's size)", "lower the samples or the frequencies")
    problem = {"num_vars": len(names), "names": list(names),
               "bounds": [list(ranges[n]) for n in names]}
    X = sobol_sample(problem, samples, seed)
    r = harmonic(m.replace(**{n: X[:, i][:, None] for i, n in enumerate(names)}), f[None, :],
                 amplitude=amplitude, speed=speed, solver=solver, policy=policy)
    shape = (X.shape[0], f.size)
    Y = {o: np.broadcast_to(getattr(r, o), shape) for o in outputs}
    labels = [float(x) for x in f]
    if band_average:
        Y = {k: v.mean(axis=1, keepdims=True) for k, v in Y.items()}
        labels = [f"{f.min():g}-{f.max():g} (mean)"]
    S1, S1c, ST, STc = {}, {}, {}, {}
    for out in outputs:
        S1[out], S1c[out], ST[out], STc[out] = sobol_analyze(
            problem, Y[out], seed=seed, conf_level=conf_level, num_resamples=num_resamples)
    return SobolResult(frequency=f, names=names, bounds=ranges, S1=S1, S1_conf=S1c, ST=ST,
                       ST_conf=STc, samples=samples, seed=seed, conf_level=conf_level,
                       band_average=band_average, labels=labels, model=m.name)
