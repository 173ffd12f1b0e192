"""Frequency-dependent tire damping, Eq. (2.1): ``c_t = alpha * f**beta``.

The law is a regression over the test band (0.5-15 Hz in the paper) and diverges as ``f -> 0``,
so outside the fitted band it is only evaluated under an explicit policy:

- ``"error"``: refuse;
- ``"warn"`` (default): extrapolate the law and issue an :class:`ExtrapolationWarning`;
- ``"clamp"``: hold the value at the nearest band edge.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..io.errors import ExtrapolationWarning, RegensusInputError, short
from ..io.labelled import Labelled
from ..io.limits import FREQUENCY, as_float_array, check_range
from .fields import unit_table

__all__ = [
    "tire_damping",
    "fit_tire_damping",
    "load_tire_data",
    "check_frequency",
    "TireFit",
]


POLICIES = ("error", "warn", "clamp")


def check_frequency(frequency, name: str = "frequency"):
    """Return ``frequency`` [Hz] as a float array after checking it is finite and inside the
    documented range ``limits.FREQUENCY``.

    Parameters
    ----------
    frequency : array_like
        Frequencies [Hz].
    name : str
        How the error message names the value.

    Returns
    -------
    numpy.ndarray or float
        The frequencies [Hz] as floats (a float for a scalar).

    References
    ----------
    .. [1] The documented ranges: :mod:`regensus.io.limits` (``FREQUENCY``, 1 mHz to 10 kHz).
    """
    return check_range(frequency, name, "Hz", FREQUENCY)


def tire_damping(frequency, alpha=2283.0, beta=-0.9667, f_min=0.5, f_max=15.0,
                 policy: str = "warn"):
    """Tire damping coefficient ``c_t = alpha f^beta`` [N·s/m], Eq. (2.1).

    Parameters
    ----------
    frequency : numeric
        Excitation frequency [Hz], > 0.
    alpha : numeric
        Regression coefficient [N·s/m·Hz^-beta].
    beta : numeric
        Regression exponent [1].
    f_min, f_max : numeric
        Band in which the law was fitted [Hz].
    policy : {"error", "warn", "clamp"}
        What to do outside ``[f_min, f_max]`` (see module docstring).

    Returns
    -------
    numeric
        ``c_t`` [N·s/m], broadcast over all inputs; a float for scalar inputs.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.1) (see docs/model.md, reading 1).
    """
    if not isinstance(policy, str) or policy not in POLICIES:
        raise RegensusInputError(f"tire law policy {short(policy)} is not one of "
                                 f"{', '.join(POLICIES)}")
    f = check_frequency(frequency)
    lo = check_range(f_min, "f_min", "Hz", FREQUENCY)
    hi = check_range(f_max, "f_max", "Hz", FREQUENCY)
    if np.any(lo >= hi):
        raise RegensusInputError(f"tire law band f_min = {np.max(lo):g} Hz to f_max = "
                                 f"{np.min(hi):g} Hz is empty or inverted: need f_min < f_max")
    alpha = as_float_array(alpha, "alpha", "N·s/m·Hz^-beta", complex_ok=True)
    beta = as_float_array(beta, "beta", "1", complex_ok=True)
    # a tolerance of a few ulps so that a band given as 0.5:15 counts as inside
    outside = (f < lo * (1 - 1e-12)) | (f > hi * (1 + 1e-12))
    if np.any(outside):
        fo = f[outside] if f.ndim else f
        where = f"{np.min(fo):g}" if np.size(fo) == 1 else f"{np.min(fo):g}..{np.max(fo):g}"
        if policy == "error":
            raise RegensusInputError(
                f"frequency {where} Hz is outside the tire law's fitted band "
                f"{np.min(lo):g}-{np.max(hi):g} Hz (policy 'error'; use 'warn' or 'clamp')"
            )
        if policy == "warn":
            warnings.warn(
                f"tire damping law extrapolated to {where} Hz, outside its fitted band "
                f"{np.min(lo):g}-{np.max(hi):g} Hz",
                ExtrapolationWarning,
                stacklevel=3,
            )
        else:
            f = np.clip(f, lo, hi)
    c_t = alpha * f ** beta
    return c_t[()] if isinstance(c_t, np.ndarray) and c_t.ndim == 0 else c_t


@dataclass(frozen=True, repr=False)
class TireFit(Labelled):
    """Least-squares fit of ``c_t = alpha f^beta`` in log-log coordinates."""

    alpha: float  #: coefficient [N·s/m·Hz^-beta]
    beta: float  #: exponent [1]
    r_squared: float  #: coefficient of determination of the log-log fit [1]
    rms_log_error: float  #: RMS of the natural-log residuals [1] (≈ relative RMS error)
    max_rel_error: float  #: largest abs(c_fit / c_measured - 1) [1]
    alpha_stderr: float  #: standard error of alpha [same unit as alpha]
    beta_stderr: float  #: standard error of beta [1]
    n: int  #: number of points
    f_min: float  #: lowest fitted frequency [Hz]
    f_max: float  #: highest fitted frequency [Hz]
    frequency: tuple = ()  #: the data's frequencies [Hz]
    c_t: tuple = ()  #: the data's tire damping [N·s/m]

    ROWS = ()
    #: the unit of each figure and of the data
    UNITS = unit_table("alpha", "beta", "f_min", "f_max", "frequency", "c_t", r_squared="1",
                  rms_log_error="1", max_rel_error="1", alpha_stderr="N·s/m·Hz^-beta",
                  beta_stderr="1", n="1")

    def plot(self, ax=None):
        """The data and the fitted law on log axes (see
        :func:`regensus.output.plots.tire_fit_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import tire_fit_figure

        return tire_fit_figure(self, ax=ax)

    def to_xarray(self):
        """The fit as an ``xarray.Dataset`` of scalars.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, var

        return dataset({k: var((), getattr(self, k), u, k.replace("_", " "))
                        for k, u in self.UNITS.items() if k not in ("frequency", "c_t")}, {},
                       {"title": "regensus fit of the tire law c_t = alpha f^beta"})

    def headline(self) -> dict:
        return {"alpha": (self.alpha, "N·s/m·Hz^-beta"), "beta": (self.beta, "1"),
                "r_squared": (self.r_squared, "1"), "n": (self.n, "")}

    def to_dict(self) -> dict:
        return {**{k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()},
                "units": dict(self.UNITS)}


def fit_tire_damping(frequency, c_t) -> TireFit:
    """Fit ``alpha``, ``beta`` of Eq. (2.1) to measured ``(f, c_t)`` pairs.

    Parameters
    ----------
    frequency : array_like
        Frequencies [Hz], > 0, at least two distinct.
    c_t : array_like
        Measured tire damping [N·s/m], > 0.

    Returns
    -------
    TireFit
        ``alpha`` [N·s/m·Hz^-beta], ``beta`` [1], their standard errors, R² of the log-log fit,
        RMS log error, largest relative error, the number of points and the fitted band [Hz].

    Notes
    -----
    Ordinary least squares of ``ln c_t = ln alpha + beta ln f`` (SciPy ``linregress``);
    ``alpha_stderr`` follows from the intercept's standard error by the delta method.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.1): the law and its fit over 0.5-15 Hz.
    """
    from scipy import stats

    f = check_frequency(np.ravel(as_float_array(frequency, "frequency", "Hz")))
    c = as_float_array(c_t, "c_t", "N·s/m").ravel()
    if f.shape != c.shape:
        raise RegensusInputError(
            f"fit needs as many c_t values as frequencies ({c.size} vs {f.size})"
        )
    if np.any(~np.isfinite(c) | (c <= 0)):
        raise RegensusInputError("c_t values [N·s/m] to fit must be finite and > 0")
    from ..io.limits import DAMPING, check_range

    check_range(c, "c_t", "N·s/m", DAMPING)
    if np.unique(f).size < 2:
        raise RegensusInputError("fit needs at least two distinct frequencies [Hz]")
    res = stats.linregress(np.log(f), np.log(c))
    alpha = float(np.exp(res.intercept))
    from .fields import field_of

    for name, value in (("alpha", alpha), ("beta", float(res.slope))):
        lo, hi = field_of(name).bounds
        if not lo <= value <= hi:
            raise RegensusInputError(
                f"the fitted {name} = {value:.4g} is outside the tire law's range "
                f"[{lo:g}, {hi:g}] {field_of(name).unit}: these data do not follow "
                "c_t = alpha f^beta (check each point and the columns' units)")
    resid = np.log(c) - (res.intercept + res.slope * np.log(f))
    fit = alpha * f ** res.slope
    return TireFit(
        alpha=alpha,
        beta=float(res.slope),
        r_squared=float(res.rvalue ** 2),
        rms_log_error=float(np.sqrt(np.mean(resid ** 2))),
        max_rel_error=float(np.max(np.abs(fit / c - 1))),
        alpha_stderr=float(alpha * res.intercept_stderr),
        beta_stderr=float(res.stderr),
        n=int(f.size),
        f_min=float(f.min()),
        f_max=float(f.max()),
        frequency=tuple(float(x) for x in f),
        c_t=tuple(float(x) for x in c),
    )


def load_tire_data(path):
    """Read measured tire damping from CSV: columns ``frequency_hz`` (or ``frequency [Hz]``)
    and ``c_t`` (or ``c_t [N·s/m]``), a header row, ``#`` comment lines ignored.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    frequency : numpy.ndarray
        [Hz]
    c_t : numpy.ndarray
        [N·s/m]

    References
    ----------
    .. [1] The ``tire`` file format: ``regensus formats tire``.
    """
    from ..io.reading import read_numeric_columns

    cols = read_numeric_columns(path, "tire data file", ("frequency_hz", "c_t"),
                                aliases={"frequency_hz": ("frequency [Hz]",),
                                         "c_t": ("c_t [N·s/m]", "c_t_Ns_per_m")})
    return cols["frequency_hz"], cols["c_t"]
