"""The bench test of Sec. 5 as data, simulated with the supercapacitor load (Fig. 7), and the
linear model beside it (Fig. 8).

The paper's Table 3 is lost; the protocol here follows its text: sine road at 0.5, 1, 2, ..., 15
Hz, 15 mm amplitude up to 7 Hz and 5 mm from 8 Hz, dampers 200, 400 and 1000 N·s/m, RMS body
acceleration, RMS tire dynamic load and RMS supercapacitor terminal voltage per point. Each point
starts from rest with the capacitor at ``V0`` and runs ``duration`` seconds; the RMS values are
taken over the last ``window`` fraction of it (the measurement window).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from .errors import RegensusInputError
from .fileio import read_toml, rows_to_columns, with_units
from .harmonic import harmonic_response
from .harvester import Supercap, simulate_supercap
from .labelled import Labelled
from .limits import (
    AMPLITUDE,
    DAMPING,
    DURATION,
    FREQUENCY,
    MAX_BENCH_POINTS,
    MAX_HARVEST_SAMPLES,
    MAX_ODE_STEPS,
    as_float_array,
    check_budget,
    check_inductance,
    check_range,
    toml_number,
    toml_numbers,
)
from .params import Params

__all__ = [
    "Protocol",
    "load_protocol",
    "run_bench",
    "BenchResult",
    "check_protocol_work",
]


PAPER_FREQUENCIES = (0.5,) + tuple(float(f) for f in range(1, 16))
PAPER_DAMPERS = (200.0, 400.0, 1000.0)


@dataclass(frozen=True)
class Protocol:
    """A sine bench-test protocol."""

    frequencies: tuple = PAPER_FREQUENCIES  #: [Hz]
    dampers: tuple = PAPER_DAMPERS  #: [N·s/m]
    low_amplitude_up_to: float = 7.0  #: highest frequency with the large amplitude [Hz]
    amplitude_low: float = 0.015  #: amplitude up to that frequency [m]
    amplitude_high: float = 0.005  #: amplitude above it [m]
    duration: float = 10.0  #: simulated time per point [s]
    window: float = 0.5  #: measured share at the end of each point [1]
    supercap: Supercap = field(default_factory=Supercap)
    coil_inductance: float = 0.0  #: motor coil inductance [H] (0: none)

    def __post_init__(self):
        f = as_float_array(self.frequencies, "protocol frequencies", "Hz")
        d = as_float_array(self.dampers, "protocol dampers", "N·s/m")
        if f.size == 0 or np.any(~np.isfinite(f) | (f <= 0)):
            raise RegensusInputError("protocol frequencies [Hz] must be a non-empty list, > 0")
        check_range(f, "protocol frequency", "Hz", FREQUENCY)
        if np.unique(f).size != f.size:
            raise RegensusInputError("protocol frequencies [Hz] must not repeat")
        if d.size == 0 or np.any(~np.isfinite(d) | (d < 0)):
            raise RegensusInputError("protocol dampers [N·s/m] must be a non-empty list, >= 0")
        check_range(d, "protocol damper", "N·s/m", DAMPING)
        if np.unique(d).size != d.size:
            raise RegensusInputError("protocol dampers [N·s/m] must not repeat")
        check_budget(f.size * d.size, MAX_BENCH_POINTS, "bench points (frequencies x dampers)")
        check_range(self.duration, "protocol duration", "s", DURATION)
        check_range(self.amplitude_low, "protocol amplitude_low", "m", AMPLITUDE)
        check_range(self.amplitude_high, "protocol amplitude_high", "m", AMPLITUDE)
        check_inductance(self.coil_inductance, "protocol coil_inductance")
        for name, unit in (("amplitude_low", "m"), ("amplitude_high", "m"),
                           ("duration", "s"), ("low_amplitude_up_to", "Hz")):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise RegensusInputError(f"protocol {name} = {v:g} {unit} must be > 0")
        if not (np.isfinite(self.coil_inductance) and self.coil_inductance >= 0):
            raise RegensusInputError(
                f"protocol coil_inductance = {self.coil_inductance:g} H must be >= 0")
        if not 0 < self.window <= 1:
            raise RegensusInputError(f"protocol window = {self.window:g} must be in (0, 1]")

    def amplitude(self, frequency):
        """Road amplitude at a frequency [m]."""
        f = np.asarray(frequency, dtype=float)
        return np.where(f <= self.low_amplitude_up_to, self.amplitude_low, self.amplitude_high)

    def with_dampers(self, dampers) -> Protocol:
        from dataclasses import replace

        return replace(self, dampers=tuple(float(d) for d in dampers))

    def to_dict(self):
        d = asdict(self)
        d["supercap"] = self.supercap.to_dict()
        return d


_PROTOCOL_KEYS = {"frequencies", "dampers", "low_amplitude_up_to", "amplitude_low",
                  "amplitude_high", "duration", "window", "supercap", "coil_inductance"}
_SUPERCAP_KEYS = {"capacitance", "esr", "v0", "diode_drop", "leakage", "v_max"}


def load_protocol(path) -> Protocol:
    """Read a protocol from TOML (keys of :class:`Protocol`; ``[supercap]`` table).

    Parameters
    ----------
    path : str or path-like
        A protocol file (``regensus formats protocol``).

    Returns
    -------
    Protocol
        The validated protocol.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench protocol; docs/model.md, reading 8).
    """
    doc = read_toml(path, "protocol file")
    unknown = set(doc) - _PROTOCOL_KEYS
    if unknown:
        raise RegensusInputError(f"{path}: unknown key {sorted(unknown)[0]!r}; valid keys: "
                                 f"{', '.join(sorted(_PROTOCOL_KEYS))}")
    sc = doc.pop("supercap", {})
    if not isinstance(sc, dict):
        raise RegensusInputError(f"{path}: supercap must be a table ([supercap]), got {sc!r}")
    bad = sorted(set(sc) - _SUPERCAP_KEYS)
    if bad:
        raise RegensusInputError(f"{path}: unknown supercap key {bad[0]!r}; valid: "
                                 f"{', '.join(sorted(_SUPERCAP_KEYS))}")
    units = {"frequencies": "Hz", "dampers": "N·s/m", "low_amplitude_up_to": "Hz",
             "amplitude_low": "m", "amplitude_high": "m", "duration": "s", "window": "1",
             "coil_inductance": "H", "capacitance": "F", "esr": "Ω", "v0": "V",
             "diode_drop": "V", "leakage": "Ω", "v_max": "V"}
    for k in list(doc):
        if k in ("frequencies", "dampers"):
            doc[k] = toml_numbers(doc[k], f"{path}: {k}", units[k])
        else:
            doc[k] = toml_number(doc[k], f"{path}: {k}", units[k])
    for k in list(sc):
        sc[k] = toml_number(sc[k], f"{path}: supercap.{k}", units[k])
    try:
        return Protocol(**doc, supercap=Supercap(**sc))
    except (TypeError, ValueError) as exc:  # includes RegensusInputError from the checks
        raise RegensusInputError(f"{path}: {exc}") from None


def check_protocol_work(params: Params, protocol: Protocol, policy: str = "warn") -> None:
    """Refuse, before any work, a protocol whose bench run would exceed the work budgets: the
    output samples and the integration steps estimated from the stiffest point.

    Parameters
    ----------
    params : Params
        Scalar set.
    protocol : Protocol
        The protocol.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    References
    ----------
    .. [1] The work budgets: :mod:`regensus.limits`.
    """
    from .harvester import estimate_steps

    f = np.asarray(protocol.frequencies, float)
    n = f.size * len(protocol.dampers)
    check_budget(n * (protocol.duration * max(400.0, 20 * f.max()) + 1), MAX_HARVEST_SAMPLES,
                 "output samples (points x duration x sample rate)",
                 "fewer points or a shorter duration")
    c_t = float(np.max(params.tire_damping(f, policy=policy)))
    steps = estimate_steps(params, max(protocol.dampers), c_t, protocol.supercap,
                           protocol.duration, 0.25 / f.max(), protocol.coil_inductance,
                           frequency=float(f.max()))
    check_budget(steps, MAX_ODE_STEPS, "integration steps (estimated from the stiffest point)",
                 "shorten the duration, or check the parameters: small masses, a steep tire law "
                 "or a small capacitance make the harvester's equations stiff")


@dataclass(repr=False)
class BenchResult(Labelled):
    """Fig. 7: per frequency and damper, the three RMS figures; and the linear model's."""

    rows: list  #: dicts with frequency, amplitude, c_s, body_acc_rms, tire_load_rms,
    #: cap_voltage_rms, and the linear model's body_acc_rms_linear, tire_load_rms_linear
    protocol: Protocol
    energy_balance: float  #: worst relative residual of the energy books over all points [1]
    solver: dict

    def array(self, key):
        """``key`` as an array (frequencies, dampers)."""
        f = sorted({r["frequency"] for r in self.rows})
        d = sorted({r["c_s"] for r in self.rows})
        out = np.full((len(f), len(d)), np.nan)
        for r in self.rows:
            out[f.index(r["frequency"]), d.index(r["c_s"])] = r[key]
        return np.array(f), np.array(d), out

    #: units of the bench rows (CSV headers carry them)
    UNITS = {"frequency": "Hz", "amplitude": "m", "c_s": "N·s/m", "body_acc_rms": "m/s^2",
             "tire_load_rms": "N", "cap_voltage_rms": "V", "harvested_energy": "J",
             "body_acc_rms_linear": "m/s^2", "tire_load_rms_linear": "N",
             "emf_rms_linear": "V", "tire_force_peak": "N", "lift_off": "bool"}

    ROWS = ("frequency", "c_s")

    def to_xarray(self):
        """The bench as an ``xarray.Dataset`` on ``(frequency, c_s)``; the amplitude is a
        coordinate along ``frequency``.

        Returns
        -------
        xarray.Dataset
        """
        from .labelled import dataset, var

        d = ("frequency", "c_s")
        variables = {}
        for key, unit in self.UNITS.items():
            if key in ("frequency", "amplitude", "c_s"):
                continue
            f, cs, values = self.array(key)
            variables[key] = var(d, values.astype(bool) if unit == "bool" else values,
                                 "1" if unit == "bool" else unit, key.replace("_", " "))
        return dataset(variables, {
            "frequency": var(("frequency",), f, "Hz", "excitation frequency"),
            "c_s": var(("c_s",), cs, "N·s/m", "hydraulic damper coefficient"),
            "amplitude": var(("frequency",), self.protocol.amplitude(f), "m",
                             "road amplitude Z")},
            {"title": "regensus simulated bench (supercapacitor load)",
             "protocol": self.protocol.to_dict(), "energy_balance": self.energy_balance})

    def headline(self) -> dict:
        f = self.findings()
        return {"points": (len(self.rows), ""), "balanced_damper": (f["balanced_damper"], "N·s/m"),
                "energy_balance": (self.energy_balance, "1")}

    def plot(self, ax=None):
        """Fig. 7 (see :func:`regensus.plots.fig7_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from .plots import fig7_figure

        return fig7_figure(self, ax=ax)

    def columns(self):
        """The rows as CSV columns, each header with its unit."""
        return with_units(rows_to_columns(self.rows), self.UNITS)

    def findings(self) -> dict:
        """The paper's bench findings, as computed (see module docstring for the score)."""
        f, d, cv = self.array("cap_voltage_rms")
        _, _, ba = self.array("body_acc_rms")
        _, _, tl = self.array("tire_load_rms")
        falls = np.all(np.diff(cv, axis=1) < 0, axis=1)
        # balance: each quantity against the best damper at that frequency, averaged
        score = (ba / ba.min(axis=1, keepdims=True) + tl / tl.min(axis=1, keepdims=True)
                 + cv.max(axis=1, keepdims=True) / cv) / 3 - 1
        mean_score = score.mean(axis=0)
        best = int(np.argmin(mean_score))
        return {
            "cap_voltage_falls_with_damper": bool(np.all(falls)),
            "cap_voltage_falls_share": float(np.mean(falls)),
            "frequencies_where_it_does_not": [float(x) for x in f[~falls]],
            "balance_score": {f"{c:g}": float(s) for c, s in zip(d, mean_score)},
            "balanced_damper": float(d[best]),
            "score_definition": "mean over frequencies of the mean of a/a_best, F/F_best and "
                                "V_best/V, minus 1 (0: best in all three everywhere)",
        }

    def fig8_rows(self) -> list:
        """Rows for Fig. 8: the bench against the linear model; for the capacitor voltage the
        linear model's RMS coil EMF, the voltage the capacitor can at most reach."""
        return [{**r, "body_acc_rms_ref": r["body_acc_rms_linear"],
                 "tire_load_rms_ref": r["tire_load_rms_linear"],
                 "cap_voltage_rms_ref": r["emf_rms_linear"]} for r in self.rows]

    def to_dict(self):
        return {"rows": self.rows, "protocol": self.protocol.to_dict(),
                "energy_balance": self.energy_balance, "solver": self.solver,
                "findings": self.findings()}


def run_bench(params: Params, protocol: Protocol = Protocol(), policy: str = "warn",
              rtol: float = 1e-7, progress: bool = False) -> BenchResult:
    """Simulate every point of the protocol with the supercapacitor load (one batch).

    Parameters
    ----------
    params : Params
        Scalar set.
    protocol : Protocol
        Frequencies, dampers, amplitudes, duration and the supercapacitor.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    rtol : float
        Relative tolerance of the integration [1].
    progress : bool
        Show a progress bar.

    Returns
    -------
    BenchResult
        Per frequency and damper, the RMS body acceleration [m/s^2], tire load [N] and
        capacitor voltage [V], the harvested energy [J] and the linear model's figures.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 and Fig. 7-8.
    """
    f = np.repeat(np.asarray(protocol.frequencies, float), len(protocol.dampers))
    cs = np.tile(np.asarray(protocol.dampers, float), len(protocol.frequencies))
    Z = protocol.amplitude(f)
    run = simulate_supercap(params, f, Z, cs, protocol.duration, protocol.supercap,
                            rtol=rtol, policy=policy, progress=progress,
                            inductance=protocol.coil_inductance)
    ba = run.window_rms(run.body_acc, protocol.window)
    tl = run.window_rms(run.tire_load, protocol.window)
    cv = run.window_rms(run.cap_voltage, protocol.window)
    lin = harmonic_response(params.replace(c_s=cs), f, Z, policy=policy)
    start = int(np.floor((1 - protocol.window) * (run.t.size - 1)))
    force = run.tire_load + run.c_t[:, None] * run.tire_velocity
    force_peak = np.max(np.abs(force[:, start:]), axis=1)
    static = float(params.static_wheel_load)
    rows = [dict(frequency=float(f[i]), amplitude=float(Z[i]), c_s=float(cs[i]),
                 body_acc_rms=float(ba[i]), tire_load_rms=float(tl[i]),
                 cap_voltage_rms=float(cv[i]),
                 harvested_energy=float(run.energies["stored_cap"][i]),
                 body_acc_rms_linear=float(lin.body_acc_rms[i]),
                 tire_load_rms_linear=float(lin.tire_load_rms[i]),
                 emf_rms_linear=float(params.k_e * lin.stroke_velocity_rms[i]),
                 tire_force_peak=float(force_peak[i]),
                 lift_off=bool(force_peak[i] >= static))
            for i in range(f.size)]
    bal = run.balance()
    worst = float(max(np.max(np.abs(v)) for v in bal.values()))
    return BenchResult(rows=rows, protocol=protocol, energy_balance=worst, solver=run.solver)
