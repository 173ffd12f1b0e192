"""Parameter identification from bench measurements: the model's named parameters fitted to
harmonic bench points, with their uncertainty and what the data cannot separate.

Each bench point is a sine of frequency ``f`` and amplitude ``Z`` at the rig's input, with the
damper ``c_s`` and the motor's load ``R_L`` it was run at, and the harmonic steady-state RMS
values measured there (``regensus formats measured``; any of ``body_acc_rms`` [m/s^2],
``tire_load_rms`` [N], ``stroke_rms`` [m], ``current_rms`` [A], ``voltage_rms`` [V] across the
load and ``power_mean`` [W] to it). The model's prediction of each is the harmonic response's
(the quarter car's closed form); the motor's current is ``k_e`` times the stroke velocity over
``R_m + R_L``.

The fit minimises ``sum ((prediction - measurement) / sigma)^2`` over the fitted parameters
(in their logarithms, within the glossary's ranges) by SciPy's trust-region least squares from
several seeded starts, ``sigma`` each channel's noise, given or estimated from repeated points.
Its uncertainty is the linearised one, ``cov = (J^T J)^-1`` of the weighted residuals' Jacobian
``J`` (scaled by the reduced chi-square when the noise was estimated), with 95 % intervals; the
profile likelihood's intervals (every other parameter re-fitted along each) stand beside them.
Identifiability is the rank of ``J`` in the logarithms: a singular direction is a combination
of parameters the data cannot see, named where the physics names it (``k_e k_f / (R_m +
R_L)``), and the candidate measurements that would raise the rank are tried and listed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled

__all__ = ["BenchPoints", "load_bench_points", "identify", "Identification", "CHANNELS",
           "predict"]

#: the channels the harmonic model predicts, and their units
CHANNELS = {"body_acc_rms": "m/s^2", "tire_load_rms": "N", "stroke_rms": "m",
            "current_rms": "A", "voltage_rms": "V", "power_mean": "W"}
#: the channels that need the motor's circuit
ELECTRICAL = ("current_rms", "voltage_rms", "power_mean")
#: a row's settings
SETTINGS = {"frequency_hz": "Hz", "amplitude_m": "m", "c_s": "N·s/m", "R_L": "Ω"}
SQRT2 = math.sqrt(2.0)
#: relative singular value below which a direction of the parameters is not identified
RANK_TOLERANCE = 1e-6
#: the chi-square quantile of one degree of freedom at 95 %
CHI2_95 = 3.841458820694124


@dataclass
class BenchPoints(Labelled):
    """Harmonic bench points: each row's settings and measured channels (NaN: not measured)."""

    frequency: np.ndarray  #: [Hz]
    amplitude: np.ndarray  #: [m]
    c_s: np.ndarray | None  #: the damper at each point [N·s/m], or None (the model's)
    R_L: np.ndarray | None  #: the motor's load at each point [Ω], or None (the model's)
    values: dict  #: channel -> (n,) measured RMS values (NaN where not measured)
    source: str = ""

    @property
    def size(self) -> int:
        return int(self.frequency.size)

    def channels(self) -> list:
        return [c for c, v in self.values.items() if np.any(np.isfinite(v))]


def load_bench_points(path) -> BenchPoints:
    """Read harmonic bench points for :func:`identify` (``regensus formats measured``).

    Parameters
    ----------
    path : str or path-like
        A results table: ``frequency_hz``, ``amplitude_m`` and any of ``c_s``, ``R_L`` and the
        channels of :data:`CHANNELS`; repeated points are allowed (they estimate the noise).

    Returns
    -------
    BenchPoints
    """
    from ..io.limits import MAX_MEASURED_ROWS
    from ..io.reading import read_csv_table
    from ..response.measured import SOURCE_COLUMN, _number

    path = Path(path)
    header_no, header, body = read_csv_table(path, "measured file")
    known = tuple(SETTINGS) + tuple(CHANNELS) + (SOURCE_COLUMN,)
    for h in header:
        if _base(h) in CHANNELS and h not in known:  # a channel at one element (vehicles)
            continue
        if h == "cap_voltage_rms":
            raise RegensusInputError(f"{path}:{header_no}: cap_voltage_rms: the harmonic model "
                                     "cannot predict a capacitor's voltage; identify fits "
                                     f"{', '.join(CHANNELS)} (compare takes it)")
        if h not in known:
            raise RegensusInputError(f"{path}:{header_no}: unknown column {h!r}; columns: "
                                     f"{', '.join(known[:-1])}")
    for req in ("frequency_hz", "amplitude_m"):
        if req not in header:
            raise RegensusInputError(f"{path}:{header_no}: the column {req} is required")
    if not any(_base(c) in CHANNELS for c in header):
        raise RegensusInputError(f"{path}:{header_no}: no measured channel; give any of "
                                 f"{', '.join(CHANNELS)}")
    if len(body) > MAX_MEASURED_ROWS:
        raise RegensusInputError(f"measured file {str(path)!r} has {len(body)} rows, more than "
                                 f"the limit of {MAX_MEASURED_ROWS}")
    cols: dict = {h: [] for h in header if h != SOURCE_COLUMN}
    for lineno, cells in body:
        where = f"{path}:{lineno}"
        row = {}
        for h, c in zip(header, cells):
            if h == SOURCE_COLUMN:
                continue
            v = _number(c, h, where)
            if _base(h) in CHANNELS and np.isfinite(v) and (
                    v < 0 or (v == 0 and _base(h) != "power_mean")):
                raise RegensusInputError(f"{where}: {h} = {v:g} {CHANNELS[_base(h)]}: an RMS "
                                         "value is > 0")
            row[h] = v
        for req in ("frequency_hz", "amplitude_m") + tuple(k for k in ("c_s", "R_L")
                                                          if k in header):
            if not np.isfinite(row[req]) or row[req] < 0 or (row[req] == 0 and req in (
                    "frequency_hz", "amplitude_m")):
                raise RegensusInputError(f"{where}: {req} must be given, > 0 "
                                         f"[{SETTINGS[req]}]" if req != "R_L" else
                                         f"{where}: R_L must be given, >= 0 [Ω]")
        if not any(np.isfinite(v) for c, v in row.items() if _base(c) in CHANNELS):
            raise RegensusInputError(f"{where}: no channel measured on this row")
        for h in cols:
            cols[h].append(row[h])
    if not body:
        raise RegensusInputError(f"measured file {str(path)!r} has a header but no rows")
    arr = {h: np.array(v, float) for h, v in cols.items()}
    return BenchPoints(frequency=arr["frequency_hz"], amplitude=arr["amplitude_m"],
                       c_s=arr.get("c_s"), R_L=arr.get("R_L"),
                       values={c: a for c, a in arr.items() if _base(c) in CHANNELS},
                       source=path.name)


def _base(channel: str) -> str:
    """A channel's quantity: ``tire_load_rms`` of ``tire_load_rms.tire_front``."""
    return channel.split(".", 1)[0]


def unit_of(channel: str) -> str:
    return CHANNELS[_base(channel)]


def check_channels(model, channels) -> None:
    """Each channel names a quantity the model predicts, at one of its elements where it has
    several (``tire_load_rms.tire_front``, ``stroke_rms.front``, ``current_rms.motor_rear``)."""
    from ..io.limits import unknown

    places = {"tire_load_rms": [e.name for e in model.tires()],
              "stroke_rms": [e.suspension for e in model.suspension_dampers()],
              **{c: [e.name for e in model.motors()] for c in ELECTRICAL}}
    for c in channels:
        base, _, where = c.partition(".")
        if base == "body_acc_rms":
            if where:
                raise RegensusInputError(f"{c}: the body's acceleration is at the model's "
                                         f"comfort coordinate ({model.comfort_dof}); name the "
                                         "column body_acc_rms")
            continue
        choices = places[base]
        if not where and len(choices) > 1:
            raise RegensusInputError(f"{c}: the {model.name} model has several; name one as "
                                     f"{base}.NAME ({', '.join(choices)})")
        if where and where not in choices:
            raise unknown(f"{base} element", where, choices, c)


def predict(model, points: BenchPoints, channels, values: dict | None = None) -> dict:
    """Each channel's prediction at every point: the harmonic response of ``model`` with
    ``values`` changed (scalars, or arrays of shape (B, 1) for B parameter sets at once) and
    each row's ``c_s`` and ``R_L``.

    Returns
    -------
    dict
        channel -> array (n_points,) or (B, n_points).
    """
    from ..response.harmonic import harmonic

    changes = dict(values or {})
    if points.c_s is not None:
        changes["c_s"] = points.c_s
    if points.R_L is not None:
        changes["R_L"] = points.R_L
    m = model.replace(**changes) if changes else model
    one = len(m.inputs) == 1  # a rig drives every wheel in phase
    h = harmonic(m, points.frequency, amplitude=points.amplitude, policy="clamp",
                 delays=None if one else np.zeros(len(m.inputs)))
    s = h.solution
    shape = np.broadcast_shapes(np.shape(h.body_acc_rms), (points.size,))
    v = m.values
    out = {}
    for c in channels:
        base, _, where = c.partition(".")
        if base == "body_acc_rms":
            val = h.body_acc_rms
        elif base == "tire_load_rms":
            val = s.tire_load(where or m.tires()[0].name) / SQRT2
        elif base == "stroke_rms":
            val = s.stroke(where or m.suspension_dampers()[0].suspension) / SQRT2
        else:
            e = next(x for x in m.motors() if x.name == (where or m.motors()[0].name))
            k = e.keys
            i_rms = (np.asarray(v[k["k_e"]]) * h.omega * s.stroke(e.suspension) / SQRT2
                     / (np.asarray(v[k["R_m"]]) + np.asarray(v[k["R_L"]])))
            RL = np.asarray(v[k["R_L"]])
            val = {"current_rms": i_rms, "voltage_rms": RL * i_rms,
                   "power_mean": RL * i_rms ** 2}[base]
        out[c] = np.broadcast_to(np.asarray(val, float), shape)
    return out


@dataclass(repr=False)
class Identification(Labelled):
    """A fit of a model's parameters to bench points: the estimates with their uncertainty,
    the identifiability of the fitted set and the starts' agreement."""

    model: object  #: the identified VehicleModel (the estimates in its values)
    points: BenchPoints
    fitted: tuple  #: the fitted parameters' names
    estimates: dict  #: name -> {value, stderr, ci95, profile95, unit}
    covariance: np.ndarray  #: of the fitted parameters [their units squared]
    correlation: np.ndarray  #: [1]
    sigma: dict  #: channel -> the noise used [its unit], and how it was had
    noise_from: str  #: "given" or "repeats"
    chi2: float  #: the weighted residuals' sum of squares at the optimum [1]
    dof: int  #: points' channel values less fitted parameters
    residuals: dict  #: channel -> (prediction - measurement) at each point [its unit]
    identifiability: dict  #: rank, condition, the unseparated combinations, what would help
    starts: list  #: each start's chi2 and estimates
    agree: bool  #: whether the starts reached the same optimum
    notes: list = field(default_factory=list)
    sigma_values: dict = field(default_factory=dict)  #: channel -> the noise at each point

    ROWS = ("parameter",)

    def to_dict(self) -> dict:
        return {"fitted": list(self.fitted), "estimates": self.estimates,
                "correlation": self.correlation.tolist(), "chi2": self.chi2, "dof": self.dof,
                "reduced_chi2": self.chi2 / self.dof if self.dof > 0 else None,
                "noise": self.sigma, "noise_from": self.noise_from,
                "identifiability": self.identifiability,
                "starts": self.starts, "starts_agree": self.agree,
                "residual_rms": {c: float(np.sqrt(np.nanmean(r ** 2)))
                                 for c, r in self.residuals.items()},
                "points": self.points.size, "source": self.points.source,
                "notes": list(self.notes)}

    def headline(self) -> dict:
        return {k: (v["value"], v["unit"]) for k, v in self.estimates.items()}

    def plot(self, ax=None):
        """Measured against fitted and the residuals (see
        :func:`regensus.output.plots.identify.identification_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots.identify import identification_figure

        return identification_figure(self, ax=ax)

    def propagate(self, road_class: str = "C", *, speed: float = 20.0, output: str = "p_load",
                  samples: int = 200, seed: int = 0) -> dict:
        """The fitted uncertainty carried into a random-road prediction of the identified
        model: linearised (``g^T cov g``, ``g`` central differences of the prediction) and by
        sampling the fitted normal distribution (seeded) through the random road at once.

        Parameters
        ----------
        road_class : str
            ISO 8608 class.
        speed : float
            [m/s]
        output : str
            A random road's figure, e.g. ``p_load`` [W], ``body_acc_wk_rms`` [m/s^2].
        samples : int
            Draws of the parameters.
        seed : int

        Returns
        -------
        dict
            ``value``, ``unit``, ``linearised`` (stderr, ci95) and ``sampled`` (mean, ci95,
            samples, seed).
        """
        from ..io.glossary import OUTPUTS
        from ..io.limits import check_count, unknown
        from ..response.random_road import random_road

        free = [k for k, e in self.estimates.items() if not e["identified"]]
        if free:
            raise RegensusInputError(f"propagate: {', '.join(free)} not identified; fix them "
                                     "or give data that separate them first")
        if output not in OUTPUTS:
            raise unknown("output", output, sorted(OUTPUTS))
        samples = check_count(samples, "samples", 2, 100_000)
        names = list(self.fitted)
        est = np.array([self.estimates[k]["value"] for k in names])

        def at(values):  # values (B, p) -> the output (B,)
            m = self.model.replace(**{k: values[:, j] for j, k in enumerate(names)})
            return np.asarray(getattr(random_road(m, road_class, speed=speed), output), float)

        value = float(at(est[None])[0])
        h = 1e-6 * est
        X = np.repeat(est[None], 2 * len(names), axis=0)
        for j in range(len(names)):
            X[2 * j, j] += h[j]
            X[2 * j + 1, j] -= h[j]
        P = at(X)
        g = (P[0::2] - P[1::2]) / (2 * h)
        sd = float(np.sqrt(max(g @ self.covariance @ g, 0.0)))
        rng = np.random.default_rng(seed)
        draws = rng.multivariate_normal(est, self.covariance, size=samples)
        draws = np.maximum(draws, 1e-12 * est)  # the parameters stay > 0
        ys = at(draws)
        unit = OUTPUTS[output][0]
        z = 1.959963984540054
        return {"output": output, "unit": unit, "road_class": road_class, "speed": speed,
                "value": value,
                "linearised": {"stderr": sd, "ci95": [value - z * sd, value + z * sd]},
                "sampled": {"mean": float(ys.mean()), "stderr": float(ys.std(ddof=1)),
                            "ci95": [float(np.percentile(ys, 2.5)),
                                     float(np.percentile(ys, 97.5))],
                            "samples": samples, "seed": seed}}

    def to_xarray(self):
        """The estimates along ``parameter``, with their errors and intervals.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, var

        names = list(self.fitted)
        e = self.estimates
        d = ("parameter",)
        return dataset({
            "value": var(d, [e[k]["value"] for k in names], "SI", "estimate"),
            "stderr": var(d, [e[k]["stderr"] for k in names], "SI", "standard error"),
            "ci95_low": var(d, [e[k]["ci95"][0] for k in names], "SI", "95 % interval, low"),
            "ci95_high": var(d, [e[k]["ci95"][1] for k in names], "SI",
                             "95 % interval, high"),
            "correlation": var(d + ("parameter_2",), self.correlation, "1", "correlation")},
            {"parameter": var(d, names), "parameter_2": var(("parameter_2",), names)},
            {"title": "regensus identification", "source": self.points.source})

    def vehicle_file(self) -> str:
        """The identified model as a vehicle file (``--params``), each fitted value's source
        ``identified from FILE``."""
        import dataclasses

        from ..model.catalogue import vehicle_file_text

        src = f"identified from {self.points.source}"
        m = dataclasses.replace(self.model, sources={**self.model.sources,
                                                     **{k: src for k in self.fitted}})
        text = vehicle_file_text(m)
        lines = []
        for line in text.splitlines():
            key = line.split(" = ", 1)[0]
            if key in self.fitted:
                e = self.estimates[key]
                line = (f"{key} = {{ value = {e['value']!r}, source = \"{src} (stderr "
                        f"{e['stderr']:.3g} {e['unit']})\" }}")
            lines.append(line)
        return "\n".join(lines) + "\n"


def _noise(points: BenchPoints, noise) -> tuple:
    """Each channel's noise [its unit]: given (a number or ``"5%"`` of each value), or the
    pooled standard deviation of repeated points."""
    chans = points.channels()
    if noise is not None:
        if not isinstance(noise, dict):
            noise = {c: noise for c in chans}
        from ..io.limits import unknown

        sig = {}
        for c in chans:
            if c not in noise:
                raise RegensusInputError(f"noise: give {c}'s noise [{unit_of(c)}] too (a "
                                         "number, or a share such as 5%)")
            sig[c] = _one_noise(noise[c], c, points.values[c])
        for c in noise:
            if c not in chans:
                raise unknown("channel", c, chans, "noise")
        return sig, "given"
    keys = np.stack([points.frequency, points.amplitude,
                     points.c_s if points.c_s is not None else np.zeros(points.size),
                     points.R_L if points.R_L is not None else np.zeros(points.size)], axis=1)
    _, group = np.unique(keys, axis=0, return_inverse=True)
    sig = {}
    for c in chans:
        y = points.values[c]
        ss = dof = 0.0
        for g in np.unique(group):
            vals = y[(group == g) & np.isfinite(y)]
            if vals.size > 1:
                ss += float(np.sum((vals - vals.mean()) ** 2))
                dof += vals.size - 1
        if dof == 0 or ss == 0:
            raise RegensusInputError(f"noise: {c} has no repeated points to estimate its noise "
                                     "from; give the noise (--noise CHANNEL=SIGMA or a share "
                                     "such as 5%)")
        sig[c] = math.sqrt(ss / dof)
    return sig, "repeats"


def _one_noise(value, channel, y):
    text = str(value).strip()
    try:
        if text.endswith("%"):
            share = float(text[:-1]) / 100
            if not (math.isfinite(share) and share > 0):
                raise ValueError
            return share * np.abs(y)
        v = float(text)
        if not (math.isfinite(v) and v > 0):
            raise ValueError
        return v
    except ValueError:
        raise RegensusInputError(f"noise of {channel} = {text!r}: a positive number "
                                 f"[{unit_of(channel)}] or a share such as 5% (all-zero noise "
                                 "would weigh the point infinitely)") from None


def identify(model, measured, *, fit=("k_e", "k_f", "R_m", "c_s"), fix=None, noise=None,
             starts: int = 4, seed: int = 0, profile: bool = True) -> Identification:
    """Fit a model's named parameters to harmonic bench points.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The rig's model (quarter or quarter_seat) and the start of the fit.
    measured : BenchPoints or path
        The points (:func:`load_bench_points`).
    fit : sequence of str
        The parameters to fit (the model's, e.g. ``k_e``, ``k_f``, ``R_m``, ``c_s``, ``k_t``).
    fix : dict, optional
        Parameters held at given values [SI] during the fit.
    noise : float, str or dict, optional
        Each channel's noise: a number [the channel's unit], a share such as ``"5%"``, or a
        dict by channel; default estimated from repeated points.
    starts : int
        Starts of the fit, the model's values and ``starts - 1`` seeded log-normal draws
        about them (a factor of about 2).
    seed : int
        The draws' seed.
    profile : bool
        Also the profile likelihood's 95 % interval of each parameter.

    Returns
    -------
    Identification

    References
    ----------
    .. [1] M. A. Branch, T. F. Coleman and Y. Li, "A subspace, interior, and conjugate gradient
       method for large-scale bound-constrained minimization problems", SIAM J. Sci. Comput.
       21 (1999) 1-23 (SciPy's ``least_squares``, method ``trf``).
    .. [2] A. Raue et al., "Structural and practical identifiability analysis of partially
       observed dynamical models by exploiting the profile likelihood", Bioinformatics 25
       (2009) 1923-1929.
    """
    from scipy.optimize import least_squares

    from ..io.limits import check_count, unknown
    from ..model.catalogue import as_model
    from ..model.fields import field_of

    m = as_model(model)
    pts = measured if isinstance(measured, BenchPoints) else load_bench_points(measured)
    names = tuple(fit) if not isinstance(fit, str) else tuple(x for x in fit.split(",") if x)
    if not names:
        raise RegensusInputError("fit: name at least one parameter, e.g. k_e,k_f,R_m,c_s")
    for k in names:
        if k not in m.values:
            raise unknown("parameter", k, list(m.values), f"fit ({m.name} model)")
    if len(set(names)) != len(names):
        raise RegensusInputError("fit: a parameter is named twice")
    fix = dict(fix or {})
    both = [k for k in names if k in fix]
    if both:
        raise RegensusInputError(f"{both[0]}: fitted and fixed at once; give it to one of "
                                 "--fit and --fix")
    for k, col in (("c_s", pts.c_s), ("R_L", pts.R_L)):
        if k in names and col is not None:
            raise RegensusInputError(f"{k}: fitted, but the measured file sets it on every "
                                     "row; drop the column or do not fit it")
    starts = check_count(starts, "starts", 1, 50)
    m = m.replace(**fix) if fix else m
    chans = pts.channels()
    check_channels(m, chans)
    if pts.R_L is None and np.any(m.motor_values("R_L") == 0) and any(
            _base(c) in ("voltage_rms", "power_mean") for c in chans):
        raise RegensusInputError("voltage_rms and power_mean are across the load: with R_L = 0 "
                                 "there is none; give R_L per row or in the model")
    sigma, how = _noise(pts, noise)
    y = np.concatenate([pts.values[c] for c in chans])
    w = np.concatenate([np.broadcast_to(sigma[c], (pts.size,)) for c in chans])
    ok = np.isfinite(y)
    if ok.sum() < len(names):
        raise RegensusInputError(f"{int(ok.sum())} measured values for {len(names)} parameters: "
                                 "give at least as many values as parameters")
    fields = {k: field_of(k) for k in names}
    x0 = np.array([float(m.values[k]) for k in names])
    if np.any(x0 <= 0):
        k = names[int(np.argmax(x0 <= 0))]
        raise RegensusInputError(f"{k} = {m.values[k]:g} {fields[k].unit}: the fit starts from "
                                 "the model's value and fits the logarithm: give a start > 0 "
                                 f"(--set {k}=...)")
    lo = np.log([max(fields[k].bounds[0], 1e-12) for k in names])
    hi = np.log([fields[k].bounds[1] for k in names])

    def model_at(logx):  # logx (B, p) -> predictions (B, N)
        vals = {k: np.exp(logx[:, j:j + 1]) for j, k in enumerate(names)}
        pred = predict(m, pts, chans, vals)
        return np.concatenate([pred[c] for c in chans], axis=-1)

    def residual(logx):
        return ((model_at(logx[None])[0] - y) / w)[ok]

    def jac(logx):  # central differences in the logarithms, all in one batch
        h = 1e-6
        X = np.repeat(logx[None], 2 * len(names), axis=0)
        for j in range(len(names)):
            X[2 * j, j] += h
            X[2 * j + 1, j] -= h
        P = model_at(X)
        return ((P[0::2] - P[1::2]) / (2 * h) / w).T[ok]

    rng = np.random.default_rng(seed)
    inits = [np.log(x0)] + [np.clip(np.log(x0) + rng.normal(0, 0.7, len(names)), lo + 1e-9,
                                    hi - 1e-9) for _ in range(starts - 1)]
    runs = []
    for xs in inits:
        xs = np.clip(xs, lo + 1e-12, hi - 1e-12)
        sol = least_squares(residual, xs, jac=jac, bounds=(lo, hi), method="trf",
                            x_scale=1.0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400)
        runs.append(sol)
    best = min(runs, key=lambda r: r.cost)
    chi2 = 2 * float(best.cost)
    dof = int(ok.sum()) - len(names)
    J = jac(best.x)  # (N, p) in the logarithms
    s = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(s > RANK_TOLERANCE * s[0])) if s.size and s[0] > 0 else 0
    est = np.exp(best.x)
    scale = chi2 / dof if (how == "repeats" and dof > 0) else 1.0
    JtJ = J.T @ J
    cov_log = np.linalg.pinv(JtJ) * scale
    cov = cov_log * np.outer(est, est)  # to the parameters' own units
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    z = 1.959963984540054
    ident = _identifiability(m, pts, chans, names, J, s, rank, best.x, sigma, model_at)
    estimates = {}
    free = ident["free"]
    for j, k in enumerate(names):
        unit = fields[k].unit
        estimates[k] = {"value": float(est[j]), "unit": unit,
                        "stderr": None if k in free else float(sd[j]),
                        "ci95": None if k in free else [float(est[j] - z * sd[j]),
                                                        float(est[j] + z * sd[j])],
                        "identified": k not in free}
    spread = max((float(np.max(np.abs(r.x - best.x)[[j for j, k in enumerate(names)
                                                     if k not in free]], initial=0.0))
                  for r in runs if 2 * r.cost <= chi2 * (1 + 1e-6) + 1e-12), default=0.0)
    reached = sum(2 * r.cost <= chi2 * (1 + 1e-6) + 1e-12 for r in runs)
    agree = reached == len(runs) and spread < 1e-4
    notes = []
    if not agree:
        notes.append(f"{reached} of {len(runs)} starts reached the best optimum; the others "
                     "stopped at higher minima of the fit (see the starts)" if reached <
                     len(runs) else "the starts reached the best chi-square at different "
                     "values: the optimum is flat")
    result = Identification(
        model=m.replace(**{k: float(est[j]) for j, k in enumerate(names)}), points=pts,
        fitted=names, estimates=estimates, covariance=cov, correlation=corr, sigma={
            c: (float(v) if np.ndim(v) == 0 else "share of each value") for c, v in
            sigma.items()}, noise_from=how, chi2=chi2, dof=dof,
        residuals={c: r for c, r in zip(chans, np.split(model_at(best.x[None])[0] - y,
                                                        len(chans)))},
        identifiability=ident, starts=[{"chi2": 2 * float(r.cost),
                                        "estimates": dict(zip(names, np.exp(r.x).tolist()))}
                                       for r in runs], agree=agree, notes=notes,
        sigma_values={c: np.broadcast_to(sigma[c], (pts.size,)).astype(float) for c in chans})
    if profile and rank == len(names):
        _profiles(result, residual, best.x, lo, hi, chi2, scale, names, jac)
    return result


def _combinations(model, values: dict) -> list:
    """The physical combinations a bench sees at each motor, each ``(name, formula, gradient
    of its logarithm in the parameters' logarithms, value, unit)``."""
    out = []
    several = len(model.motors()) > 1
    dampers = {e.suspension: e for e in model.suspension_dampers()}
    for e in model.motors():
        k = e.keys
        ke, kf, Rm, RL = (float(values[k[x]]) for x in ("k_e", "k_f", "R_m", "R_L"))
        c_key = dampers[e.suspension].keys["c"] if e.suspension in dampers else None
        cs = float(values[c_key]) if c_key else 0.0
        ceq = ke * kf / (Rm + RL)
        share = Rm / (Rm + RL)
        total = cs + ceq
        at = f" ({e.name})" if several else ""

        def f(text, e=e, c_key=c_key):
            return text.replace("k_e", e.keys["k_e"]).replace("k_f", e.keys["k_f"]).replace(
                "R_m", e.keys["R_m"]).replace("R_L", e.keys["R_L"]).replace(
                "c_s", c_key or "c_s") if several else text

        out += [
            (f"c_eq{at}", f("k_e k_f / (R_m + R_L)"),
             {k["k_e"]: 1.0, k["k_f"]: 1.0, k["R_m"]: -share}, ceq, "N·s/m"),
            (f"the total damping{at}", f("c_s + k_e k_f / (R_m + R_L)"),
             {**({c_key: cs / total} if c_key else {}), k["k_e"]: ceq / total,
              k["k_f"]: ceq / total, k["R_m"]: -share * ceq / total}, total, "N·s/m"),
            (f"the current per stroke velocity{at}", f("k_e / (R_m + R_L)"),
             {k["k_e"]: 1.0, k["R_m"]: -share}, ke / (Rm + RL), "A·s/m"),
            (f"the motor's constants' product{at}", f("k_e k_f"), {k["k_e"]: 1.0, k["k_f"]: 1.0},
             ke * kf, "V·N·s/(m·A)"),
        ]
    return out


def _log_jacobian(m, pts, chans, names, logx, rel=0.01):
    """The predictions' Jacobian in the parameters' logarithms, each row over 1 % of its
    value (dimensionless: only its rank is used)."""
    h = 1e-6
    p = len(names)
    X = np.repeat(np.asarray(logx, float)[None], 2 * p, axis=0)
    for j in range(p):
        X[2 * j, j] += h
        X[2 * j + 1, j] -= h
    vals = {k: np.exp(X[:, j:j + 1]) for j, k in enumerate(names)}
    pred = predict(m, pts, chans, vals)
    P = np.concatenate([pred[c] for c in chans], axis=-1)
    base = np.abs(P[0::2] + P[1::2]) / 2
    return ((P[0::2] - P[1::2]) / (2 * h) / (rel * np.maximum(base, 1e-300))).T


def _identifiability(m, pts, chans, names, J, s, rank, logx, sigma, model_at) -> dict:
    """Rank and condition of the fit, the directions the data cannot see, the combinations
    that are determined, and which added measurement would raise the rank."""
    p = len(names)
    _, sv, Vt = np.linalg.svd(J, full_matrices=True)
    sv = np.concatenate([sv, np.zeros(p - sv.size)])
    null = Vt[sv <= RANK_TOLERANCE * max(sv[0], 1e-300)]
    free = sorted({names[j] for v in null for j in range(p) if abs(v[j]) > 1e-3})
    out = {"rank": rank, "parameters": p, "singular_values": [float(x) for x in sv],
           "condition": float(sv[0] / sv[-1]) if sv[-1] > 0 else None, "free": free,
           "unseparated": [], "determined": [], "would_separate": []}
    if not free:
        return out
    for v in null:
        out["unseparated"].append({names[j]: round(float(v[j]), 4) for j in range(p)
                                   if abs(v[j]) > 1e-3})
    values = dict(m.values)
    values.update({k: float(np.exp(logx[j])) for j, k in enumerate(names)})
    for label, formula, grad, value, unit in _combinations(m, values):
        involved = [k for k in grad if k in names]
        if not any(k in free for k in involved):
            continue
        if any(k not in names for k, w in grad.items() if w != 0):
            continue  # a combination of the fitted parameters only
        g = np.array([grad.get(k, 0.0) for k in names])
        if np.all(np.abs(null @ g) < 1e-6 * np.linalg.norm(g)):
            out["determined"].append({"combination": label, "formula": formula,
                                      "value": value, "unit": unit})
    # what would separate them: each channel not measured, and the points at another load
    extra = []
    places = {"tire_load_rms": [e.name for e in m.tires()],
              "stroke_rms": [e.suspension for e in m.suspension_dampers()],
              **{c: [e.name for e in m.motors()] for c in ELECTRICAL}, "body_acc_rms": [""]}
    no_load = pts.R_L is None and np.any(m.motor_values("R_L") == 0)
    for c in ("current_rms", "voltage_rms", "power_mean", "stroke_rms", "body_acc_rms",
              "tire_load_rms"):
        where = [c if len(places[c]) == 1 else f"{c}.{p}" for p in places[c]]
        if any(w in chans for w in where) or (c in ("voltage_rms", "power_mean") and no_load):
            continue
        extra.append((f"measure {c} [{CHANNELS[c]}]" + ("" if len(where) == 1 else
                                                         " at every element"), pts, where))
    RL = pts.R_L if pts.R_L is not None else np.full(pts.size, float(m.motor_values("R_L")[0]))
    other = np.where(RL > 0, 2 * RL, float(m.motor_values("R_m")[0]))
    import dataclasses

    extra.append(("repeat the points at a second load R_L (e.g. twice it)",
                  dataclasses.replace(pts, R_L=other), chans))
    Jlog = _log_jacobian(m, pts, chans, names, logx)
    for text, where, cs in extra:
        Jx = np.vstack([Jlog, _log_jacobian(m, where, cs, names, logx)])
        sx = np.linalg.svd(Jx, compute_uv=False)
        if int(np.sum(sx > RANK_TOLERANCE * sx[0])) > rank:
            out["would_separate"].append(text)
    return out


def _profiles(result, residual, x, lo, hi, chi2, scale, names, jac) -> None:
    """Each parameter's profile-likelihood 95 % interval: where the chi-square re-minimised
    over the others rises by the 95 % quantile of one degree of freedom (times the noise's
    scale when the noise was estimated)."""
    from scipy.optimize import brentq, least_squares

    p = len(names)
    target = chi2 + CHI2_95 * scale
    sd_log = np.sqrt(np.maximum(np.diag(np.linalg.pinv(jac(x).T @ jac(x))) * scale, 1e-24))
    for j, k in enumerate(names):
        other = [i for i in range(p) if i != j]
        state = {"z": x[other].copy()}

        def prof(t, j=j, other=other, state=state):
            if not other:
                full = x.copy()
                full[j] = t
                return float(np.sum(residual(full) ** 2))

            def res(z):
                full = x.copy()
                full[j] = t
                full[other] = z
                return residual(full)

            def jc(z):
                full = x.copy()
                full[j] = t
                full[other] = z
                return jac(full)[:, other]

            z0 = np.clip(state["z"], lo[other] + 1e-12, hi[other] - 1e-12)
            sol = least_squares(res, z0, jac=jc, bounds=(lo[other], hi[other]), method="trf",
                                xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=200)
            state["z"] = sol.x
            return 2 * float(sol.cost)

        ends = []
        for side in (-1.0, 1.0):
            state["z"] = x[other].copy()
            step, inside, t = 2 * sd_log[j], x[j], None
            for _ in range(14):
                trial = x[j] + side * step
                if trial <= lo[j] or trial >= hi[j]:
                    break
                if prof(trial) > target:
                    t = trial
                    break
                inside, step = trial, 2 * step
            if t is None:
                ends.append(None)  # the interval reaches the parameter's range
                continue
            state["z"] = x[other].copy()
            root = brentq(lambda tt: prof(tt) - target, min(inside, t), max(inside, t),
                          xtol=1e-10, rtol=1e-12)
            ends.append(float(np.exp(root)))
        e = result.estimates[k]
        e["profile95"] = ends
        ci = e["ci95"]
        if ci is not None and all(v is not None for v in ends):
            half = (ci[1] - ci[0]) / 2
            if max(abs(ends[0] - ci[0]), abs(ends[1] - ci[1])) > 0.2 * half:
                result.notes.append(f"{k}: the profile likelihood's 95 % interval "
                                    f"[{ends[0]:.4g}, {ends[1]:.4g}] differs from the "
                                    f"covariance's [{ci[0]:.4g}, {ci[1]:.4g}] by more than a "
                                    "fifth of its half-width: the model is nonlinear there; "
                                    "trust the profile's")
        elif any(v is None for v in ends):
            result.notes.append(f"{k}: the profile likelihood does not close within the "
                                "parameter's range on one side: the data bound it on one "
                                "side only")
