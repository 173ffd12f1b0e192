"""Measured bench data: import, validation, and comparison with the simulation (Fig. 8).

Two file kinds, told apart by their header:

- a **results table**, one row per test point, columns ``frequency_hz, amplitude_m, c_s,
  body_acc_rms, tire_load_rms, cap_voltage_rms`` (SI: Hz, m, N·s/m, m/s², N, V). ``frequency_hz``
  and ``c_s`` are required; ``amplitude_m`` defaults to the protocol's; any of the three measured
  columns may be missing or empty;
- a **raw time series** of one test point, columns ``time_s`` and any of ``body_acc``,
  ``tire_load``, ``cap_voltage`` (SI), with the point given in comment lines
  ``# frequency_hz = 1``, ``# amplitude_m = 0.015``, ``# c_s = 400``; its RMS values are taken over
  the protocol's measurement window.

Lines starting with ``#`` are comments. Every error names the file and the line.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError, short
from ..io.labelled import Labelled
from ..io.limits import FREQUENCY, MAX_MEASURED_ROWS
from ..io.reading import read_csv_table, read_text
from ..io.threads import one_blas_thread
from ..model.fields import unit_table

__all__ = [
    "Measurements",
    "load_measured",
    "compare",
    "Comparison",
    "fit_statistics",
    "synthetic_measurements",
]


QUANTITIES = ("body_acc_rms", "tire_load_rms", "cap_voltage_rms")
UNITS = {"frequency_hz": "Hz", "amplitude_m": "m", **unit_table("c_s", *QUANTITIES)}
TABLE_COLUMNS = ("frequency_hz", "amplitude_m", "c_s") + QUANTITIES
#: an optional text column of a results table: where each row comes from (``synthetic ...``)
SOURCE_COLUMN = "source"
#: units of a comparison row (CSV headers carry them)
COMPARISON_UNITS = {**unit_table("frequency", "amplitude", "c_s"),
                    **{k: UNITS[q] for q in QUANTITIES for k in (q, q + "_sim")}}
SERIES_COLUMNS = {"body_acc": "body_acc_rms", "tire_load": "tire_load_rms",
                  "cap_voltage": "cap_voltage_rms"}
#: plausibility limits that catch values written in the wrong unit
LIMITS = {"frequency_hz": (FREQUENCY[0] * (1 - 1e-12), 100.0), "amplitude_m": (0.0, 0.2),
          "c_s": (0.0, 1e5), "body_acc_rms": (0.0, 200.0), "tire_load_rms": (0.0, 1e5),
          "cap_voltage_rms": (0.0, 1e3)}
HINT = {"amplitude_m": " (metres: was it written in mm?)", "frequency_hz": " (Hz)",
        "tire_load_rms": " (N: was it written in kN?)" , "c_s": " (N·s/m)",
        "body_acc_rms": " (m/s^2: in g it would be smaller)", "cap_voltage_rms": " (V)"}


@dataclass
class Measurements:
    """Measured test points; missing values are NaN."""

    rows: list  #: dicts with the TABLE_COLUMNS keys (frequency as ``frequency``)
    source: str
    kind: str  #: "table" or "time series"

    def columns(self):
        return {k: [r[k] for r in self.rows] for k in self.rows[0]} if self.rows else {}


def _number(text, col, where):
    text = text.strip()
    if text == "" or text.lower() in ("nan", "na"):
        return float("nan")
    try:
        v = float(text)
    except ValueError:
        raise RegensusInputError(f"{where}: {col} = {text!r} is not a number "
                                 f"[{UNITS.get(col, 'SI')}]") from None
    if not np.isfinite(v):
        raise RegensusInputError(f"{where}: {col} = {text} must be finite")
    if col in LIMITS:
        lo, hi = LIMITS[col]
        if not (lo < v <= hi) and not (col == "c_s" and v == 0):
            raise RegensusInputError(
                f"{where}: {col} = {v:g} {UNITS[col]} is outside {lo:g}-{hi:g} {UNITS[col]}"
                f"{HINT.get(col, '')}")
    return v


def load_measured(path, default_amplitude=None, window: float = 0.5) -> Measurements:
    """Read a results table or a raw time series (see module docstring).

    Parameters
    ----------
    path : str or path-like
        A measured file (``regensus formats measured``).
    default_amplitude : callable, optional
        Frequency [Hz] -> amplitude [m], for rows without ``amplitude_m`` (the protocol's).
    window : float
        Share of a time series' end over which RMS values are taken [1].

    Returns
    -------
    Measurements
        One row per point: frequency [Hz], amplitude [m], damper [N·s/m] and the measured RMS
        values (NaN where not measured).
    """
    path = Path(path)
    # read_csv_table refuses a column named twice and a row of another length
    header_no, header, body = read_csv_table(path, "measured file")
    if "time_s" in header:
        return _load_series(path, header_no, body, header, window)
    unknown = [h for h in header if h not in TABLE_COLUMNS + (SOURCE_COLUMN,)]
    if unknown:
        raise RegensusInputError(f"{path}:{header_no}: unknown column {unknown[0]!r}; columns: "
                                 f"{', '.join(TABLE_COLUMNS)} (or time_s for a time series)")
    for req in ("frequency_hz", "c_s"):
        if req not in header:
            raise RegensusInputError(f"{path}:{header_no}: the column {req} is required")
    if len(body) > MAX_MEASURED_ROWS:
        raise RegensusInputError(f"measured file {str(path)!r} has {len(body)} rows, more than "
                                 f"the limit of {MAX_MEASURED_ROWS}")
    rows, seen, sources = [], {}, set()
    for lineno, cells in body:
        where = f"{path}:{lineno}"
        vals = {h: _number(c, h, where) for h, c in zip(header, cells) if h != SOURCE_COLUMN}
        if SOURCE_COLUMN in header:
            sources.add(cells[header.index(SOURCE_COLUMN)].strip())
        if np.isnan(vals["frequency_hz"]) or np.isnan(vals["c_s"]):
            raise RegensusInputError(f"{where}: frequency_hz and c_s must be given")
        amp = vals.get("amplitude_m", float("nan"))
        if np.isnan(amp):
            if default_amplitude is None:
                raise RegensusInputError(f"{where}: amplitude_m is missing and no protocol "
                                         "gives one")
            amp = float(default_amplitude(vals["frequency_hz"]))
        key = (vals["frequency_hz"], amp, vals["c_s"])
        if key in seen:
            raise RegensusInputError(f"{where}: duplicates line {seen[key]} (frequency "
                                     f"{key[0]:g} Hz, amplitude {key[1]:g} m, c_s {key[2]:g})")
        seen[key] = lineno
        rows.append({"frequency": key[0], "amplitude": amp, "c_s": key[2],
                     **{q: vals.get(q, float("nan")) for q in QUANTITIES}})
    if not rows:
        raise RegensusInputError(f"measured file {str(path)!r} has a header but no rows")
    label = str(path) + (f" ({'; '.join(sorted(s for s in sources if s))})"
                         if any(sources) else "")
    return Measurements(rows=rows, source=label, kind="table")


def _load_series(path, header_no, body, header, window):
    meta = {}
    for i, line in enumerate(read_text(path, "measured file").splitlines()):
        s = line.strip()
        if s.startswith("#") and "=" in s:
            k, _, v = s[1:].partition("=")
            k = k.strip()
            if k in ("frequency_hz", "amplitude_m", "c_s"):
                meta[k] = _number(v, k, f"{path}:{i + 1}")
    for req in ("frequency_hz", "amplitude_m", "c_s"):
        if req not in meta:
            raise RegensusInputError(f"{path}: a time series needs a comment line "
                                     f"'# {req} = VALUE' [{UNITS[req]}]")
    cols = [h for h in header if h != "time_s"]
    unknown = [h for h in cols if h not in SERIES_COLUMNS]
    if unknown:
        raise RegensusInputError(f"{path}:{header_no}: unknown column {unknown[0]!r}; columns: "
                                 f"time_s, {', '.join(SERIES_COLUMNS)}")
    data = []
    for lineno, cells in body:
        try:
            data.append([float(c) for c in cells])
        except ValueError:
            raise RegensusInputError(f"{path}:{lineno}: not a number in {','.join(cells)!r}") \
                from None
    a = np.array(data)
    if a.shape[0] < 3 or not np.all(np.isfinite(a)):
        raise RegensusInputError(f"{path}: a time series needs at least 3 finite rows")
    t = a[:, header.index("time_s")]
    if np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0))
        raise RegensusInputError(f"{path}:{body[i + 1][0]}: time_s must increase strictly")
    k = int(np.floor((1 - window) * t.size))
    row = {"frequency": meta["frequency_hz"], "amplitude": meta["amplitude_m"], "c_s": meta["c_s"],
           **{q: float("nan") for q in QUANTITIES}}
    for col, q in SERIES_COLUMNS.items():
        if col in header:
            y = a[k:, header.index(col)]
            row[q] = float(np.sqrt(np.trapezoid(y ** 2, t[k:]) / (t[-1] - t[k])))
    return Measurements(rows=[row], source=str(path), kind="time series")


def fit_statistics(measured, simulated) -> dict:
    """RMSE, mean relative error and R² of ``simulated`` against ``measured`` (NaNs skipped).

    Parameters
    ----------
    measured, simulated : array_like
        The two series, point by point.

    Returns
    -------
    dict
        ``n``, ``rmse`` (in the quantity's unit), ``mean_rel_error`` [1] and ``r2`` [1].
    """
    m = np.asarray(measured, dtype=float)
    s = np.asarray(simulated, dtype=float)
    ok = np.isfinite(m) & np.isfinite(s)
    m, s = m[ok], s[ok]
    if m.size == 0:
        return {"n": 0, "rmse": None, "mean_relative_error": None, "r2": None}
    ss_res = float(np.sum((s - m) ** 2))
    ss_tot = float(np.sum((m - m.mean()) ** 2))
    return {"n": int(m.size), "rmse": float(np.sqrt(np.mean((s - m) ** 2))),
            "mean_relative_error": float(np.mean((s - m) / m)) if np.all(m != 0) else None,
            "r2": 1 - ss_res / ss_tot if ss_tot > 0 else None}


class Comparison(Labelled, dict):
    """Measured against simulated, per point and per quantity: ``rows``, ``statistics``,
    ``source``, ``kind``, ``protocol``. A dict, as the JSON output is, with the labelled views
    of every result."""

    ROWS = ("point",)
    UNITS = unit_table("frequency", "amplitude", "c_s", "R_L", "body_acc_rms", "tire_load_rms",
                  "cap_voltage_rms", "stroke_rms", "current_rms", "voltage_rms", "power_mean")

    def to_dict(self) -> dict:
        """The plain dict (JSON-ready)."""
        return dict(self)

    def plot(self, ax=None):
        """Fig. 8 of a bench comparison: each quantity measured (points) against the
        simulation (lines), per damper (see :func:`regensus.output.plots.fig8_figure`); of a
        resistive rig's table, each channel measured against the model
        (:func:`regensus.output.plots.rig_comparison_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        if "channels" in self:
            from ..output.plots import rig_comparison_figure

            return rig_comparison_figure(self, ax=ax)
        from ..output.plots import fig8_figure

        rows = [{**r, **{f"{q}_ref": r[f"{q}_sim"] for q in QUANTITIES}} for r in self["rows"]]
        return fig8_figure(rows, "simulation", "measured", voltage_reference=None, ax=ax)

    def _unit(self, key: str) -> str:
        for base, unit in self.UNITS.items():
            if key == base or key.startswith(base + "_"):
                return unit
        return ""

    def to_xarray(self):
        """The comparison as an ``xarray.Dataset`` along ``point``; frequency, amplitude and
        damper as coordinates, the fit statistics in the dataset's ``attrs``.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.glossary import long_name
        from ..io.labelled import dataset, var

        rows = self["rows"]
        d = ("point",)
        coords = {"point": var(d, np.arange(len(rows)))}
        for k in ("frequency", "amplitude", "c_s", "R_L"):
            if k in rows[0]:
                coords[k] = var(d, [r[k] for r in rows], self.UNITS[k])
        variables = {k: var(d, np.array([np.nan if r.get(k) is None else r[k] for r in rows],
                                        float), self._unit(k), long_name(k))
                     for k in rows[0] if k not in coords and not isinstance(rows[0][k], str)}
        return dataset(variables, coords, {
            "title": "regensus measured against simulated bench", "source": self["source"],
            "kind": self["kind"], "statistics": self["statistics"]})

    def headline(self) -> dict:
        return {"points": (len(self["rows"]), ""), "kind": (self["kind"], ""),
                "source": (str(self["source"]), "")}


@one_blas_thread
def compare(model, measured, *, protocol=None, speed=None, tire_contact: str = "linear",
            policy="warn") -> Comparison:
    """Simulate every measured point on the model's bench rig (supercapacitor load) and compare,
    per quantity.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle on the rig (a ``Params`` set: the paper's one-wheel bench); its figures are
        the comfort coordinate's acceleration, the worst tire and the mean over the motors
        (:func:`regensus.response.bench.point_figures`).
    measured : Measurements, BenchPoints or path
        From :func:`load_measured`, or its file: a supercapacitor bench's results or time
        series. Or a resistive rig's table (``R_L`` per row, or the channels ``stroke_rms``,
        ``current_rms``, ``voltage_rms``, ``power_mean``; :func:`regensus.response.rig.
        load_bench_points`, the data of :func:`regensus.identify`): then every channel is
        compared with the harmonic model's prediction at each row's ``c_s`` and ``R_L``, and
        the protocol, speed and tire contact do not apply.
    protocol : Protocol, str or path-like, optional
        The bench's duration, window and supercapacitor, or its file (default: the paper's).
    speed : float, optional
        The rig driven as a sine road at this speed [m/s] (a multi-wheel model's wheels
        otherwise move in phase).
    tire_contact : {"linear", "unilateral"}
        The tires' contact with the rig (see :func:`regensus.bench`).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Comparison
        Per point the measured, simulated and linear-model values; per quantity the fit
        statistics (:func:`fit_statistics`).

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 and Fig. 8 (test against simulation).
    """
    from ..model.catalogue import as_model
    from .bench import bench_points, point_figures
    from .protocol import as_protocol
    from .rig import is_rig_table

    m = as_model(model)
    protocol = as_protocol(protocol)
    if not isinstance(measured, (Measurements, str, os.PathLike)):
        raise RegensusInputError(f"measured = {short(measured)}: a measured file (regensus "
                                 "formats measured) or its Measurements")
    if not isinstance(measured, Measurements) and is_rig_table(measured):
        return _compare_rig(m, measured)
    if not isinstance(measured, Measurements):
        measured = load_measured(measured, protocol.amplitude)
    rows = measured.rows
    f = np.array([r["frequency"] for r in rows])
    Z = np.array([r["amplitude"] for r in rows])
    cs = np.array([r["c_s"] for r in rows])
    pts = bench_points(m, f, Z, cs, protocol, policy=policy, speed=speed,
                       tire_contact=tire_contact)
    figs = [point_figures(pts, i) for i in range(f.size)]
    out_rows = [{**r, **{f"{q}_sim": fig[q] for q in QUANTITIES},
                 "body_acc_rms_linear": fig["body_acc_rms_linear"],
                 "tire_load_rms_linear": fig["tire_load_rms_linear"]}
                for r, fig in zip(rows, figs)]
    stats = {q: fit_statistics([r[q] for r in rows], np.array([fig[q] for fig in figs]))
             for q in QUANTITIES}
    return Comparison({"rows": out_rows, "statistics": stats, "source": measured.source,
                       "kind": measured.kind, "protocol": protocol.to_dict(),
                       "model": m.name, "speed": speed})


def _compare_rig(m, measured) -> Comparison:
    """A resistive rig's table against the harmonic model: every measured channel at every
    point, with each row's ``c_s`` and ``R_L`` (:func:`regensus.response.rig.predict`)."""
    from .rig import CHANNELS, BenchPoints, check_channels, load_bench_points, predict, unit_of

    pts = measured if isinstance(measured, BenchPoints) else load_bench_points(measured)
    channels = pts.channels()
    check_channels(m, channels)
    sim = predict(m, pts, channels)
    rows = []
    for i in range(pts.size):
        row = {"frequency": float(pts.frequency[i]), "amplitude": float(pts.amplitude[i])}
        if pts.c_s is not None:
            row["c_s"] = float(pts.c_s[i])
        if pts.R_L is not None:
            row["R_L"] = float(pts.R_L[i])
        for c in channels:
            v = float(pts.values[c][i])
            row[c] = v if np.isfinite(v) else None
            row[f"{c}_sim"] = float(sim[c][i])
        rows.append(row)
    stats = {c: fit_statistics(pts.values[c], sim[c]) for c in channels}
    return Comparison({"rows": rows, "statistics": stats, "source": pts.source,
                       "kind": "resistive rig (harmonic)", "model": m.name,
                       "units": {c: unit_of(c) for c in channels},
                       "channels": [c for c in CHANNELS if c in channels]
                       + [c for c in channels if c not in CHANNELS]})


#: the log-normal noise of a synthetic table unless one is given [1]
SYNTHETIC_NOISE = 0.05
#: the seed of a synthetic table's noise when none is given
SYNTHETIC_SEED = 0


def synthetic_measurements(bench_result, seed: int = SYNTHETIC_SEED,
                           noise: float = SYNTHETIC_NOISE) -> list:
    """Rows of a *synthetic* results table: the simulated bench times ``exp(N(0, noise))``.

    For documentation and tests only; any file written from it says so in its name and header.

    Parameters
    ----------
    bench_result : BenchResult
        A simulated bench.
    seed : int
        Seed of the noise.
    noise : float
        Standard deviation of the log-normal factor [1].

    Returns
    -------
    list of dict
        Rows with the columns of the measured format and ``source`` (``SYNTHETIC ...``).
    """
    rng = np.random.default_rng(seed)
    out = []
    label = f"SYNTHETIC (simulated bench x exp(N(0, {noise:g})), seed {seed}; not a measurement)"
    for r in bench_result.rows:
        row = {"frequency_hz": r["frequency"], "amplitude_m": r["amplitude"], "c_s": r["c_s"]}
        for q in QUANTITIES:
            row[q] = float(r[q] * np.exp(rng.normal(0.0, noise)))
        row[SOURCE_COLUMN] = label
        out.append(row)
    return out
