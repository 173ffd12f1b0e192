"""Harmonic rig points, read and predicted: each row a sine on every wheel with the motors on a
resistance `R_L`, its steady-state RMS channels. The data of an identification, and of
`compare` on a resistive rig."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..model.fields import unit_table

__all__ = ["BenchPoints", "load_bench_points", "is_rig_table", "predict", "check_channels",
           "unit_of",
           "CHANNELS", "ELECTRICAL", "SETTINGS"]

#: the channels the harmonic model predicts, and their units
CHANNELS = unit_table("body_acc_rms", "tire_load_rms", "stroke_rms", "current_rms", "voltage_rms",
                 "power_mean")
#: the channels that need the motor's circuit
ELECTRICAL = ("current_rms", "voltage_rms", "power_mean")
#: a row's settings
SETTINGS = {"frequency_hz": "Hz", "amplitude_m": "m", **unit_table("c_s", "R_L")}
SQRT2 = math.sqrt(2.0)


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


#: a time series' columns and the channel each gives (its RMS; ``power``: its mean)
SERIES = {"body_acc": "body_acc_rms", "tire_load": "tire_load_rms", "stroke": "stroke_rms",
          "current": "current_rms", "voltage": "voltage_rms", "power": "power_mean"}
#: the share of a time series' end its values are taken over
SERIES_WINDOW = 0.5


#: the columns that only a resistive rig's table has (a supercapacitor bench's has none)
RIG_ONLY = ("R_L", "stroke_rms", "current_rms", "voltage_rms", "power_mean")


def is_rig_table(path) -> bool:
    """Whether a measured results table is a resistive rig's (:func:`load_bench_points`): it
    has ``R_L`` or a channel only the rig measures (``stroke_rms``, ``current_rms``,
    ``voltage_rms``, ``power_mean``, or a channel at one element of a vehicle) and no
    capacitor voltage."""
    if isinstance(path, BenchPoints):
        return True
    if isinstance(path, (list, tuple)):
        return bool(path) and all(is_rig_table(p) for p in path)
    from ..io.reading import read_csv_table

    _, header, _ = read_csv_table(Path(path), "measured file")
    if "time_s" in header or "cap_voltage_rms" in header:
        return False
    return any(h in RIG_ONLY or "." in h and _base(h) in CHANNELS for h in header)


def load_bench_points(path) -> BenchPoints:
    """Read harmonic bench points for :func:`identify` (``regensus formats measured``).

    Parameters
    ----------
    path : str, path-like or a sequence of them
        A results table: ``frequency_hz``, ``amplitude_m`` and any of ``c_s``, ``R_L`` and the
        channels of :data:`CHANNELS`; repeated points are allowed (they estimate the noise).
        Or a raw time series of one point: ``time_s`` and any of ``body_acc``, ``tire_load``,
        ``stroke``, ``current``, ``voltage``, ``power`` (a vehicle's at an element:
        ``tire_load.tire_front``), the point in comment lines ``# frequency_hz = F``,
        ``# amplitude_m = Z`` (and ``# c_s = C``, ``# R_L = R``); its RMS values (the power's
        mean) are taken over the last half. Several files are one set of points.

    Returns
    -------
    BenchPoints
    """
    if isinstance(path, (list, tuple)):
        if not path:
            raise RegensusInputError("measured: give at least one file")
        return _joined([load_bench_points(p) for p in path])
    from ..io.limits import MAX_MEASURED_ROWS
    from ..io.reading import read_csv_table
    from .measured import SOURCE_COLUMN, _number

    path = Path(path)
    header_no, header, body = read_csv_table(path, "measured file")
    if "time_s" in header:
        return _series_point(path, header_no, header, body)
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


def _series_point(path, header_no, header, body) -> BenchPoints:
    """One bench point from its raw time series (see :func:`load_bench_points`)."""
    from ..io.reading import read_text
    from .measured import _number

    meta = {}
    for i, line in enumerate(read_text(path, "measured file").splitlines()):
        s = line.strip()
        if s.startswith("#") and "=" in s:
            k, _, v = s[1:].partition("=")
            if k.strip() in SETTINGS:
                meta[k.strip()] = _number(v, k.strip(), f"{path}:{i + 1}")
    for req in ("frequency_hz", "amplitude_m"):
        if not np.isfinite(meta.get(req, np.nan)) or meta[req] <= 0:
            raise RegensusInputError(f"{path}: a time series needs a comment line "
                                     f"'# {req} = VALUE' [{SETTINGS[req]}] (> 0)")
    cols = [h for h in header if h != "time_s"]
    for h in cols:
        if h.split(".", 1)[0] not in SERIES:
            raise RegensusInputError(f"{path}:{header_no}: unknown column {h!r}; a time series "
                                     f"has time_s and any of {', '.join(SERIES)} [SI]")
    if not cols:
        raise RegensusInputError(f"{path}:{header_no}: no measured column beside time_s")
    data = []
    for lineno, cells in body:
        try:
            data.append([float(c) for c in cells])
        except ValueError:
            raise RegensusInputError(f"{path}:{lineno}: not a number in "
                                     f"{','.join(cells)!r}") from None
    a = np.array(data)
    if a.shape[0] < 3 or not np.all(np.isfinite(a)):
        raise RegensusInputError(f"{path}: a time series needs at least 3 rows, every value "
                                 "finite")
    t = a[:, header.index("time_s")]
    if np.any(np.diff(t) <= 0):
        raise RegensusInputError(f"{path}: time_s must increase strictly")
    k = int(np.floor((1 - SERIES_WINDOW) * t.size))
    tw, span = t[k:], t[-1] - t[k]
    values = {}
    for h in cols:
        base, _, where = h.partition(".")
        y = a[k:, header.index(h)]
        mean = float(np.trapezoid(y, tw) / span)
        name = SERIES[base] + (f".{where}" if where else "")
        values[name] = np.array([mean if base == "power" else
                                 float(np.sqrt(np.trapezoid((y - mean) ** 2, tw) / span))])
    one = {k: np.array([meta[k]]) for k in ("c_s", "R_L") if k in meta}
    return BenchPoints(np.array([meta["frequency_hz"]]), np.array([meta["amplitude_m"]]),
                       one.get("c_s"), one.get("R_L"), values, source=path.name)


def _joined(parts) -> BenchPoints:
    """Several files' points as one set (a channel a file lacks is not measured there)."""
    for key in ("c_s", "R_L"):
        given = [getattr(p, key) is not None for p in parts]
        if any(given) and not all(given):
            raise RegensusInputError(f"measured: {key} is given for some points and not for "
                                     "others; give it for every point or none")
    chans = list(dict.fromkeys(c for p in parts for c in p.values))  # as the files give them
    n = [p.size for p in parts]

    def cat(key):
        return None if getattr(parts[0], key) is None else np.concatenate(
            [getattr(p, key) for p in parts])

    return BenchPoints(np.concatenate([p.frequency for p in parts]),
                       np.concatenate([p.amplitude for p in parts]), cat("c_s"), cat("R_L"),
                       {c: np.concatenate([p.values.get(c, np.full(k, np.nan))
                                           for p, k in zip(parts, n)]) for c in chans},
                       source=", ".join(p.source for p in parts[:3])
                       + (f" and {len(parts) - 3} more" if len(parts) > 3 else ""))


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
    from .harmonic import harmonic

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
