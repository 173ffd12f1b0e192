"""The bench test of Sec. 5 on any model's rig, simulated with the supercapacitor load
(Fig. 7), and the linear model beside it (Fig. 8).

Each point of the protocol (:mod:`regensus.response.protocol`) shakes the rig with a sine from
rest; its figures are the RMS comfort acceleration, the RMS dynamic load of the most loaded tire
and the RMS supercapacitor terminal voltage over the measurement window at its end, and the
energy each capacitor stored.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.fileio import rows_to_columns, with_units
from ..io.labelled import Labelled
from ..io.limits import (
    AMPLITUDE,
    MAX_HARVEST_SAMPLES,
    MAX_ODE_STEPS,
    RTOL,
    SPEED,
    check_budget,
    check_range,
    check_scalar,
)
from ..io.threads import one_blas_thread
from ..model.catalogue import as_model
from ..model.fields import unit_table
from .protocol import Protocol, as_protocol

__all__ = [
    "bench",
    "bench_points",
    "point_figures",
    "grid",
    "check_bench",
    "BenchResult",
]


@dataclass(repr=False)
class BenchResult(Labelled):
    """Fig. 7: per frequency and damper, the three RMS figures; and the linear model's."""

    rows: list  #: dicts with frequency, amplitude, c_s, body_acc_rms, tire_load_rms,
    #: cap_voltage_rms, and the linear model's body_acc_rms_linear, tire_load_rms_linear
    protocol: Protocol
    energy_balance: float  #: worst relative residual of the energy books over all points [1]
    solver: dict
    model: str = "quarter"  #: the vehicle model on the rig
    speed: float | None = None  #: with a vehicle model: the rig driven as a road at [m/s]

    def array(self, key):
        """``key`` as an array (frequencies, dampers)."""
        f = sorted({r["frequency"] for r in self.rows})
        d = sorted({r["c_s"] for r in self.rows})
        out = np.full((len(f), len(d)), np.nan)
        for r in self.rows:
            out[f.index(r["frequency"]), d.index(r["c_s"])] = r[key]
        return np.array(f), np.array(d), out

    #: units of the bench rows (CSV headers carry them)
    UNITS = unit_table("frequency", "amplitude", "c_s", "body_acc_rms", "tire_load_rms",
                  "cap_voltage_rms", "harvested_energy", "body_acc_rms_linear",
                  "tire_load_rms_linear", "emf_rms_linear", "tire_force_peak", "lift_off",
                  air_time="s", nonlinear_share="1")

    ROWS = ("frequency", "c_s")

    def to_xarray(self):
        """The bench as an ``xarray.Dataset`` on ``(frequency, c_s)``; the amplitude is a
        coordinate along ``frequency``.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.glossary import long_name
        from ..io.labelled import dataset, output, var

        d = ("frequency", "c_s")
        variables = {}
        for key, unit in self.units().items():
            if key in ("frequency", "amplitude", "c_s"):
                continue
            f, cs, values = self.array(key)
            flag = isinstance(self.rows[0][key], (bool, np.bool_))  # lift_off
            variables[key] = var(d, values.astype(bool) if flag else values, unit,
                                 long_name(key))
        return dataset(variables, {
            "frequency": output(("frequency",), f, "frequency"),
            "c_s": var(("c_s",), cs, "N·s/m", "hydraulic damper coefficient"),
            "amplitude": output(("frequency",), self.protocol.amplitude(f), "amplitude")},
            {"title": "regensus simulated bench (supercapacitor load)", "model": self.model,
             "protocol": self.protocol.to_dict(), "energy_balance": self.energy_balance,
             **({} if self.speed is None else {"speed": self.speed})})

    def headline(self) -> dict:
        f = self.findings()
        return {"points": (len(self.rows), ""), "balanced_damper": (f["balanced_damper"], "N·s/m"),
                "energy_balance": (self.energy_balance, "1")}

    def plot(self, ax=None):
        """Fig. 7 (see :func:`regensus.output.plots.fig7_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import fig7_figure

        return fig7_figure(self, ax=ax)

    def units(self) -> dict:
        """The unit of every key of the rows: :attr:`UNITS`, and for a vehicle's per-tire and
        per-motor keys (``tire_load_rms.tire_front``) that of the figure before the dot."""
        return {k: self.UNITS[k.split(".")[0]] for k in self.rows[0]}

    def columns(self):
        """The rows as CSV columns, each header with its unit."""
        return with_units(rows_to_columns(self.rows), self.units())

    def findings(self) -> dict:
        """The paper's bench findings, as computed (see module docstring for the score)."""
        f, d, cv = self.array("cap_voltage_rms")
        _, _, ba = self.array("body_acc_rms")
        _, _, tl = self.array("tire_load_rms")
        falls = np.all(np.diff(cv, axis=1) < 0, axis=1)
        # balance: each quantity against the best damper at that frequency, averaged; where a
        # damper leaves the capacitor at 0 V (a diode drop above the coil's EMF) the voltage's
        # ratio has no value, and that frequency's score is the other two's
        charged = np.all(cv > 0, axis=1, keepdims=True)
        volt = np.where(charged, cv.max(axis=1, keepdims=True) / np.where(cv > 0, cv, 1.0),
                        0.0)
        score = (ba / ba.min(axis=1, keepdims=True) + tl / tl.min(axis=1, keepdims=True)
                 + volt) / np.where(charged, 3.0, 2.0) - 1
        mean_score = score.mean(axis=0)
        best = int(np.argmin(mean_score))
        return {
            "cap_voltage_falls_with_damper": bool(np.all(falls)),
            "cap_voltage_falls_share": float(np.mean(falls)),
            "frequencies_where_it_does_not": [float(x) for x in f[~falls]],
            "balance_score": {f"{c:g}": float(s) for c, s in zip(d, mean_score)},
            "balanced_damper": float(d[best]),
            "score_definition": "mean over frequencies of the mean of a/a_best, F/F_best and "
                                "V_best/V, minus 1 (0: best in all three everywhere; at a "
                                "frequency where a damper leaves the capacitor at 0 V, of the "
                                "first two)",
            "uncharged_frequencies": [float(x) for x in f[~charged[:, 0]]],
        }

    def fig8_rows(self) -> list:
        """Rows for Fig. 8: the bench against the linear model; for the capacitor voltage the
        linear model's RMS coil EMF, the voltage the capacitor can at most reach."""
        return [{**r, "body_acc_rms_ref": r["body_acc_rms_linear"],
                 "tire_load_rms_ref": r["tire_load_rms_linear"],
                 "cap_voltage_rms_ref": r["emf_rms_linear"]} for r in self.rows]

    def to_dict(self):
        return {"model": self.model, "speed": self.speed, "rows": self.rows,
                "protocol": self.protocol.to_dict(),
                "energy_balance": self.energy_balance, "solver": self.solver,
                "findings": self.findings()}


def grid(protocol: Protocol):
    """The protocol's points: frequencies [Hz] repeated over the dampers [N·s/m].

    Parameters
    ----------
    protocol : Protocol

    Returns
    -------
    tuple of numpy.ndarray
        ``(frequency, c_s)``, one entry per point.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench protocol).
    """
    fr = np.asarray(protocol.frequencies, float)
    return (np.repeat(fr, len(protocol.dampers)),
            np.tile(np.asarray(protocol.dampers, float), fr.size))


def check_bench(model, frequency, c_s, protocol: Protocol, policy: str = "warn",
                tire_contact: str = "linear"):
    """Refuse, before any work, a vehicle bench run over the work budgets (output samples and
    integration steps, from the stiffest point).

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    frequency, c_s : array_like
        Each point's frequency [Hz] and suspension damper [N·s/m].
    protocol : Protocol
        The duration, window and supercapacitor.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    tire_contact : {"linear", "unilateral"}
        The tires' contact with the road (with the model's nonlinear elements, the stiffest
        segments bound the step).

    Returns
    -------
    LoadedMechanics
        The mechanics of every point, for :func:`bench_points`.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench protocol).
    """
    from ..model.loaded import loaded_mechanics
    from .harvester import bridge_steps
    from .nonlinear.run import is_nonlinear

    f, cs = (np.atleast_1d(np.asarray(x, float)) for x in np.broadcast_arrays(frequency, c_s))
    check_budget(f.size * max(len(model.motors()), 1)
                 * (protocol.duration * max(400.0, 20 * f.max()) + 1), MAX_HARVEST_SAMPLES,
                 "output samples (points x motors x duration x sample rate)",
                 "fewer points or a shorter duration")
    dampers = model.suspension_dampers()
    if not dampers:
        raise RegensusInputError(f"model {model.name!r} has no suspension damper to set")
    if not model.motors():
        raise RegensusInputError(f"model {model.name!r} has no motor to harvest with")
    points = model.replace(**{e.keys["c"]: cs for e in dampers})
    mech = loaded_mechanics(points, frequency=f, cases=f.size, policy=policy)
    fastest = None
    if is_nonlinear(model, tire_contact):
        from ..model.nonlinear import TABLE

        table = sorted(k for k in model.nonlinear if k.startswith(TABLE))
        if table:
            raise RegensusInputError(
                f"{table[0]}: the bench sets every suspension damper to each of the protocol's "
                "dampers [N·s/m], and a damper table fixes the damper; run the table with "
                "simulate or drive, or give the bench a damper curve (c_s_rebound, v_knee)")
        if protocol.coil_inductance > 0:
            raise RegensusInputError(
                f"protocol coil_inductance = {protocol.coil_inductance:g} H: the bench with "
                "nonlinear elements or a unilateral tire has no coil inductance yet; give 0")
        from .harvester import _bridge_parts
        from .nonlinear.bridge import bench_laws

        R = _bridge_parts(mech, protocol.supercap)[0]
        fastest = bench_laws(model, f, cs, mech, tire_contact).fastest_rate(
            mech.k_e * mech.k_f / R)
    steps = bridge_steps(mech, protocol.supercap, protocol.duration, 0.25 / f.max(),
                         protocol.coil_inductance, frequency=float(f.max()), fastest=fastest)
    check_budget(steps, MAX_ODE_STEPS, "integration steps (estimated from the stiffest point)",
                 "shorten the duration, or check the parameters")
    return mech


def bench_points(model, frequency, amplitude, c_s, protocol: Protocol | None = None,
                 policy: str = "warn", rtol: float = 1e-7, progress: bool = False,
                 speed=None, tire_contact: str = "linear") -> dict:
    """Bench points on any vehicle model: a rig that shakes every wheel, each motor charging
    its own supercapacitor through a rectifier; one batch.

    Each point sets every suspension damper (:func:`suspension_dampers`) to its ``c_s`` and
    drives every wheel with the sine ``Z sin(2 pi f t)``, in phase (a multi-poster rig) or,
    with ``speed``, each at its delay behind the front wheels (a sine road). The figures are
    taken over the protocol's window at the end of each run.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters; each motor's ``R_L`` is ignored by the rig (its load is the
        bridge) but used by the linear model.
    frequency, amplitude, c_s : array_like
        Each point's frequency [Hz], amplitude [m] and suspension damper [N·s/m].
    protocol : Protocol, optional
        The duration, window, supercapacitor and coil inductance (default: the paper's).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    rtol : float
        Relative tolerance of the integration [1].
    progress : bool
        Show a progress bar.
    speed : float, optional
        Drive the wheels as a sine road at this speed [m/s] (default: in phase).
    tire_contact : {"linear", "unilateral"}
        The tires' contact with the road. With ``unilateral``, or with the model's nonlinear
        elements (stops, dampers' curves), the mechanics are their piecewise-linear laws
        (:mod:`regensus.response.nonlinear.bridge`).

    Returns
    -------
    dict
        Per point: ``body_acc_rms`` at the comfort coordinate [m/s^2]; ``tire_load_rms`` [N]
        and ``tire_force_peak`` [N] per tire (points, tires); ``cap_voltage_rms`` [V] and
        ``harvested_energy`` [J] per motor (points, motors); ``lift_off`` per tire; the linear
        model's ``body_acc_rms_linear``, ``tire_load_rms_linear`` (per tire) and
        ``emf_rms_linear`` (per motor), with every motor on its ``R_L``; ``tires`` and
        ``motors`` (names); ``energy_balance``, the worst relative residual of the books [1];
        ``solver``. With nonlinear elements also ``air_time`` per tire [s] and
        ``nonlinear_share`` [1], both over the window and read from the output samples.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the one-wheel bench this generalises).
    .. [2] T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE (1992), ch. 5 (ride rigs
       and wheelbase filtering).
    """
    from ..model.closed_form import SQRT2
    from ..model.solve import static_wheel_load, wheel_delays
    from .harmonic import harmonic
    from .harvester import integrate_bridge, window_mean
    from .nonlinear.bridge import switched_points
    from .nonlinear.run import is_nonlinear

    protocol = as_protocol(protocol)
    rtol = check_scalar(rtol, "rtol", "1", RTOL)
    if speed is not None:
        speed = check_scalar(speed, "speed", "m/s", SPEED)
    f, Z, cs = (np.atleast_1d(np.asarray(x, float))
                for x in np.broadcast_arrays(frequency, amplitude, c_s))
    check_range(Z, "bench amplitude", "m", AMPLITUDE)
    switched = is_nonlinear(model, tire_contact)
    mech = check_bench(model, f, cs, protocol, policy, tire_contact)
    w = 2 * np.pi * f
    ni = len(model.inputs)
    delays = np.zeros(ni) if speed is None else np.asarray(wheel_delays(model, speed), float)

    def road_at(t):  # every wheel's height and velocity, (points, times, inputs)
        arg = w[:, None, None] * (np.asarray(t, float)[None, :, None] - delays)
        return Z[:, None, None] * np.sin(arg), (Z * w)[:, None, None] * np.cos(arg)

    T = protocol.duration
    t_eval = np.linspace(0.0, T, int(round(T * max(400.0, 20 * f.max()))) + 1)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(T, 3), unit="s", desc=f"{model.name} bench ({f.size} points)",
                   leave=False, disable=None,
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total} s")
    try:
        if switched:
            out = switched_points(model, f, cs, mech, (Z, w, delays), protocol, t_eval, rtol,
                                  tire_contact, bar)
        else:
            sol = integrate_bridge(mech, road_at, protocol.supercap, 0.0, T, t_eval, rtol=rtol,
                                   max_step=0.25 / f.max(),
                                   inductance=protocol.coil_inductance, bar=bar)
    finally:
        if bar is not None:
            bar.close()
    tires, motors = model.tires(), model.motors()
    if not switched:
        window = protocol.window
        start = int(np.floor((1 - window) * (sol.t.size - 1)))

        def rms(y):
            return np.sqrt(window_mean(sol.t, y ** 2, window))

        comfort = model.dofs.index(model.comfort_dof)
        acc = mech.acceleration(sol.q, sol.qd, sol.u, sol.ud, sol.force)[..., comfort]
        force_peak = np.max(np.abs(mech.tire_force(sol.q, sol.qd, sol.u, sol.ud)[:, start:]),
                            axis=1)
        static = np.array([static_wheel_load(model, e) for e in tires])
        b, res = sol.books, sol.residuals
        out = {"body_acc_rms": rms(acc), "tire_load_rms": rms(mech.tire_load(sol.q, sol.u)),
               "cap_voltage_rms": rms(sol.v_c + protocol.supercap.esr * sol.current),
               "harvested_energy": b["stored"], "tire_force_peak": force_peak,
               "lift_off": force_peak >= static, "books": b, "residuals": res,
               "solver": sol.solver}
    points = model.replace(**{e.keys["c"]: cs for e in model.suspension_dampers()})
    lin = harmonic(points.linearised(), f, amplitude=Z, delays=delays, policy=policy)
    ke = np.array([model.values[e.keys["k_e"]] for e in motors])
    b, res = out.pop("books"), out.pop("residuals")
    # the books relative to what they book: the road's energy, each motor's electrical
    el = np.maximum(b["electrical"], 1e-300)
    worst = max(np.max(np.abs(res["mechanical"] / np.maximum(b["e_in"], 1e-300))),
                np.max(np.abs(res["electrical"] / el)), np.max(np.abs(res["conversion"] / el)))
    return {
        "frequency": f, "amplitude": Z, "c_s": cs,
        "tires": [e.name for e in tires], "motors": [e.name for e in motors], **out,
        "body_acc_rms_linear": lin.body_acc_rms,
        "tire_load_rms_linear": np.stack([lin.tire_load(e.name) for e in tires], -1) / SQRT2,
        "emf_rms_linear": np.stack([ke[j] * lin.omega * np.abs(lin.delta(e.name))
                                    for j, e in enumerate(motors)], axis=-1) / SQRT2,
        "energy_balance": float(worst)}


def point_figures(points: dict, i: int) -> dict:
    """Point ``i`` of :func:`bench_points` as one row of the bench's figures:
    ``tire_load_rms``, ``tire_load_rms_linear`` and ``tire_force_peak`` of the most loaded tire,
    ``cap_voltage_rms`` and ``emf_rms_linear`` the mean over the motors, ``harvested_energy``
    the sum, ``lift_off`` if any tire lifts; with nonlinear elements the longest ``air_time``
    and the ``nonlinear_share``; then, where there are several, each tire's and motor's own, as
    ``tire_load_rms.<tire>``, ``cap_voltage_rms.<motor>``, ``harvested_energy.<motor>`` and
    ``air_time.<tire>``.

    Parameters
    ----------
    points : dict
        From :func:`bench_points`.
    i : int
        The point.

    Returns
    -------
    dict

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 (the bench protocol).
    """
    p = points
    row = {"frequency": float(p["frequency"][i]), "amplitude": float(p["amplitude"][i]),
           "c_s": float(p["c_s"][i]), "body_acc_rms": float(p["body_acc_rms"][i]),
           "tire_load_rms": float(p["tire_load_rms"][i].max()),
           "cap_voltage_rms": float(p["cap_voltage_rms"][i].mean()),
           "harvested_energy": float(p["harvested_energy"][i].sum()),
           "body_acc_rms_linear": float(p["body_acc_rms_linear"][i]),
           "tire_load_rms_linear": float(p["tire_load_rms_linear"][i].max()),
           "emf_rms_linear": float(p["emf_rms_linear"][i].mean()),
           "tire_force_peak": float(p["tire_force_peak"][i].max()),
           "lift_off": bool(np.any(p["lift_off"][i]))}
    keys = [("tire_load_rms", "tires"), ("cap_voltage_rms", "motors"),
            ("harvested_energy", "motors")]
    if "air_time" in p:  # the nonlinear bench
        row.update(air_time=float(p["air_time"][i].max()),
                   nonlinear_share=float(p["nonlinear_share"][i]))
        keys.append(("air_time", "tires"))
    for key, names in keys:
        if len(p[names]) > 1:
            row.update({f"{key}.{name}": float(p[key][i, j])
                        for j, name in enumerate(p[names])})
    return row


@one_blas_thread
def bench(model, protocol: Protocol | None = None, *, speed=None, tire_contact: str = "linear",
          rtol: float = 1e-7, policy: str = "warn", progress: bool = False) -> BenchResult:
    """The bench protocol on any model's rig: every point of the protocol, each motor charging
    its own supercapacitor through a rectifier, in one batch.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters; a ``Params`` set is the paper's one-wheel bench).
    protocol : Protocol, str or path-like, optional
        Frequencies, dampers, amplitudes, duration and the supercapacitor, or a protocol file
        (default: the paper's, :class:`~regensus.response.protocol.Protocol`).
    speed : float, optional
        Drive the wheels as a sine road at this speed [m/s] (default: in phase, a multi-poster
        rig).
    tire_contact : {"linear", "unilateral"}
        The tires' contact with the road: ``unilateral`` lets a wheel leave the rig's platen.
        With it, or with the model's nonlinear elements (stops, a damper's jounce-rebound
        curve), the mechanics are their piecewise-linear laws, and each row has the tires'
        time in the air and the share of time outside the linear regime.
    rtol : float
        Relative tolerance of the integration [1].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    progress : bool
        Show a progress bar.

    Returns
    -------
    BenchResult
        Per frequency and damper, the RMS comfort acceleration [m/s^2], the worst tire's load
        [N] and the capacitor voltage [V], the harvested energy [J] and the linear model's
        figures.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 5 and Fig. 7-8.
    """
    m = as_model(model)
    protocol = as_protocol(protocol)
    f, cs = grid(protocol)
    pts = bench_points(m, f, protocol.amplitude(f), cs, protocol, policy=policy, rtol=rtol,
                       progress=progress, speed=speed, tire_contact=tire_contact)
    return BenchResult(rows=[point_figures(pts, i) for i in range(f.size)],
                       protocol=protocol, energy_balance=pts["energy_balance"],
                       solver=pts["solver"], model=m.name,
                       speed=None if speed is None else float(speed))
