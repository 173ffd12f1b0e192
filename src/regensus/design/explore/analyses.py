"""The analyses an exploration runs at each design point, and the outputs each gives.

Every analysis takes the base vehicle model and the design points of one chunk (parameter ->
values) and returns, per output, an array over the points (and, for the harmonic analysis,
over its frequencies). The physics is the model layer's and the analyses' own
(:mod:`regensus.model`, :mod:`regensus.response.random_road`, :mod:`regensus.response.harvester`,
:mod:`regensus.response.bench`, :mod:`regensus.response.trip`); nothing is restated here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...io.errors import RegensusInputError
from .spec import only_keys

__all__ = ["ANALYSES", "Analysis", "check_settings"]




def _one(model, values, i):
    """The model at point ``i`` of the chunk."""
    return model.replace(**{k: float(v[i]) for k, v in values.items()})


def _params(model):
    """A quarter-car model's parameter set."""
    from ...model.params import NAMES, Params

    return Params(**{k: model.values[k] for k in NAMES}, name="explore")


# --- harmonic ----------------------------------------------------------------------------------
def _harmonic(model, values, s):
    from ...model import harmonic_general
    from ...model.closed_form import SQRT2

    f = np.asarray(s["frequency"], float)
    m = model.replace(**{k: np.asarray(v, float)[:, None] for k, v in values.items()})
    r = harmonic_general(m, f[None, :], s["amplitude"], speed=s.get("speed"),
                         policy=s["policy"])
    shape = np.broadcast_shapes(np.shape(r.eta), (len(next(iter(values.values()))), f.size))
    p_load = sum(r.power[k] * np.asarray(sh) for k, sh in m.load_shares().items())
    from ...model.general import static_wheel_load

    tires = [t.name for t in model.tires()]
    load = np.max([np.broadcast_to(r.tire_load(t), shape) for t in tires], axis=0)
    off = np.zeros(shape, bool)
    for t in model.tires():
        off |= np.broadcast_to(r.tire_force(t.name), shape) >= np.asarray(
            static_wheel_load(m, t))
    acc = r.acceleration(model.comfort_dof)
    return {"eta": r.eta, "p_out": r.p_motor, "p_load": p_load,
            "body_acc_rms": acc / SQRT2, "tire_load_rms": load / SQRT2,
            "lift_off": off.astype(float)}


def _harmonic_settings(a, model, folder):
    from ...io.limits import AMPLITUDE, FREQUENCY, SPEED, check_range

    only_keys(a, ("frequency", "amplitude", "speed", "policy"), "spec [analysis] harmonic")
    f = a.get("frequency", [1.0, 10.0])
    f = [f] if isinstance(f, (int, float)) and not isinstance(f, bool) else f
    if not isinstance(f, list) or not f:
        raise RegensusInputError("spec [analysis] frequency: a list of frequencies [Hz]")
    f = [float(check_range(_num(x, "frequency", "Hz"), "frequency", "Hz", FREQUENCY))
         for x in f]
    out = {"frequency": f, "policy": _policy(a),
           "amplitude": float(check_range(_num(a.get("amplitude", 0.015), "amplitude", "m"),
                                          "amplitude", "m", AMPLITUDE))}
    if "speed" in a:
        out["speed"] = float(check_range(_num(a["speed"], "speed", "m/s"), "speed", "m/s",
                                         SPEED))
    elif model.input_position is not None and len(model.inputs) > 1:
        raise RegensusInputError(f"spec [analysis]: the {model.name} car's wheels meet the road "
                                 "at different times: give speed [m/s]")
    return out


# --- random road -------------------------------------------------------------------------------
def _random_road(model, values, s):
    from ...model import random_road_general

    n = len(next(iter(values.values())))
    out = {k: np.full(n, np.nan) for k in RANDOM_OUTPUTS}
    for i in range(n):
        m = _one(model, values, i)
        r = random_road_general(m, s.get("class"), s["speed"], lines=s["lines"],
                                gd0=s.get("gd0"), coherence=s["coherence"], policy=s["policy"])
        out["p_out"][i] = r.p_motor
        out["p_load"][i] = sum(r.power[k] * float(sh) for k, sh in m.load_shares().items())
        out["eta"][i] = r.eta
        out["comfort_wk_rms"][i] = r.comfort_wk_rms
        out["tire_load_rms"][i] = max(r.tire_load_rms.values())
        out["lift_off_probability"][i] = max(r.lift_off_probability.values())
    return out


RANDOM_OUTPUTS = ("p_out", "p_load", "eta", "comfort_wk_rms", "tire_load_rms",
                  "lift_off_probability")


def _random_settings(a, model, folder):
    from ...io.limits import GD0, MAX_LINES, SPEED, check_range
    from ...roads.iso8608 import class_gd0

    only_keys(a, ("class", "gd0", "speed", "lines", "coherence", "policy"),
              "spec [analysis] random_road")
    out = {"policy": _policy(a), "coherence": a.get("coherence", "isotropic")}
    if ("class" in a) == ("gd0" in a):
        raise RegensusInputError("spec [analysis] random_road: give one of class or gd0")
    if "class" in a:
        class_gd0(a["class"])
        out["class"] = a["class"]
    else:
        out["class"] = None
        out["gd0"] = float(check_range(_num(a["gd0"], "gd0", "m^3"), "gd0", "m^3", GD0))
    out["speed"] = float(check_range(_num(a.get("speed", 20.0), "speed", "m/s"), "speed", "m/s",
                                     SPEED))
    lines = a.get("lines", 4000)
    if isinstance(lines, bool) or not isinstance(lines, int) or not 10 <= lines <= MAX_LINES:
        raise RegensusInputError(f"spec [analysis] lines = {lines!r}: 10..{MAX_LINES}")
    out["lines"] = lines
    return out


# --- time domain (resistor or supercapacitor; any model) ------------------------------------------
def _time_road(s):
    from ...roads.signals import load_road_csv, parse_road

    return load_road_csv(s["road"]) if s["road"].lower().endswith(".csv") else \
        parse_road(s["road"])


def _timedomain(model, values, s):
    from ...response.harvester import Supercap, simulate_supercap_road
    from ...response.timedomain import simulate_segments

    if model.name != "quarter":
        return _timedomain_vehicle(model, values, s)
    n = len(next(iter(values.values())))
    out = {k: np.full(n, np.nan) for k in TIME_OUTPUTS[s["load"]]}
    road = _time_road(s)
    for i in range(n):
        p = _params(_one(model, values, i))
        if s["load"] == "supercap":
            r = simulate_supercap_road(p, road, Supercap(**s["supercap"]), dt=s["dt"],
                                       policy=s["policy"], inductance=s["inductance"])
            segs = r["segments"]
            out["harvested_energy"][i] = r["harvested_energy"]
            out["recovery_efficiency"][i] = r["recovery_efficiency_to_capacitor"]
            out["cap_voltage_end"][i] = segs[-1]["cap_voltage_end"]
        else:
            if isinstance(road, list):
                sim = simulate_segments(p, road, dt=s["dt"], inductance=s["inductance"],
                                        policy=s["policy"])
            else:
                from ...response.timedomain import simulate_signal

                sim = simulate_signal(p, road, inductance=s["inductance"], policy=s["policy"])
            e = sim.energy_totals()
            segs = sim.segments
            out["harvested_energy"][i] = e["e_load"]
            out["recovery_efficiency"][i] = e["e_load"] / e["e_in"] if e["e_in"] > 0 else np.nan
        w = np.array([g["duration"] for g in segs])
        out["body_acc_rms"][i] = np.sqrt(np.sum(w * np.array([g["body_acc_rms"] ** 2
                                                              for g in segs])) / w.sum())
        out["tire_load_rms"][i] = max(g["tire_load_rms"] for g in segs)
    return out


def _timedomain_vehicle(model, values, s):
    """The time domain of a vehicle model: every motor on its R_L (sine segments or a road
    file) or on its own rectifier and supercapacitor (a road file); the figures over the whole
    run (:func:`regensus.response.timedomain_vehicle.run_summary`)."""
    from ...response.harvester import Supercap
    from ...response.timedomain_vehicle import (
        harvest_sampled,
        run_summary,
        simulate_sampled,
        simulate_segments_vehicle,
    )

    n = len(next(iter(values.values())))
    out = {k: np.full(n, np.nan) for k in TIME_OUTPUTS[s["load"]]}
    road = _time_road(s)
    for i in range(n):
        m = _one(model, values, i)
        if s["load"] == "supercap":
            h = harvest_sampled(m, road.t, road.z_g, Supercap(**s["supercap"]),
                                speed=s.get("speed"), c_t_frequency=s["ct_frequency"],
                                policy=s["policy"], inductance=s["inductance"])
            harvested, e_in, run = sum(h.harvested().values()), h.energy["e_in"], h
            out["cap_voltage_end"][i] = float(np.mean(h.v_c[-1]))
        else:
            if isinstance(road, list):
                run = simulate_segments_vehicle(m, road, speed=s.get("speed"), dt=s["dt"],
                                                policy=s["policy"])
            else:
                run = simulate_sampled(m, road.t, road.z_g, speed=s.get("speed"),
                                       c_t_frequency=s["ct_frequency"], policy=s["policy"])
            shares = m.load_shares()
            harvested = sum(run.energy[k] * float(v) for k, v in shares.items())
            e_in = run.energy["e_in"]
        out["harvested_energy"][i] = harvested
        out["recovery_efficiency"][i] = harvested / e_in if e_in > 0 else np.nan
        summary = run_summary(run)
        out["body_acc_rms"][i] = summary["body_acc_rms"]
        out["tire_load_rms"][i] = summary["tire_load_rms"]
    return out


TIME_OUTPUTS = {
    "supercap": ("harvested_energy", "recovery_efficiency", "cap_voltage_end", "body_acc_rms",
                 "tire_load_rms"),
    "resistor": ("harvested_energy", "recovery_efficiency", "body_acc_rms", "tire_load_rms"),
}


def _time_settings(a, model, folder):
    from ...io.limits import TIME_STEP, check_inductance, check_range
    from ...response.harvester import Supercap
    from ...roads.signals import parse_road

    vehicle = model.name != "quarter"
    keys = ("load", "road", "supercap", "inductance", "dt", "policy")
    only_keys(a, keys + (("speed", "ct_frequency") if vehicle else ()),
              "spec [analysis] timedomain" + (f" (model {model.name})" if vehicle else ""))
    load = a.get("load", "supercap")
    if load not in TIME_OUTPUTS:
        raise RegensusInputError(f"spec [analysis] load = {load!r}: supercap or resistor")
    road = a.get("road", "sine:2:0.01:5")
    if not isinstance(road, str):
        raise RegensusInputError("spec [analysis] road: sine segments, e.g. "
                                 "\"sine:1:0.015:5,sine:10:0.005:3\", or a road file FILE.csv")
    sampled = None  # the road file, read once here
    if road.lower().endswith(".csv"):
        from ...roads.signals import load_road_csv

        road = str(_path(road, folder))
        sampled = load_road_csv(road)  # refused now if bad, not at every point
    elif not isinstance(parse_road(road), list):
        raise RegensusInputError("spec [analysis] road: sine segments (sine:F:Z:T,...) or a "
                                 "road file FILE.csv (time_s, z_g_m); a sweep or bump is a "
                                 "sampled road: write it as a CSV")
    cap = a.get("supercap", {})
    if not isinstance(cap, dict):
        raise RegensusInputError("spec [analysis] supercap: a table of capacitance, esr, v0, ...")
    try:
        Supercap(**cap)
    except TypeError as exc:
        raise RegensusInputError(f"spec [analysis] supercap: {exc}") from None
    inductance = check_inductance(_num(a.get("inductance", 0.0), "inductance", "H"),
                                  "spec [analysis] inductance")
    dt = float(check_range(_num(a.get("dt", 1e-3), "dt", "s"), "dt", "s", TIME_STEP))
    out = {"load": load, "road": road, "supercap": dict(cap), "inductance": float(inductance),
           "dt": dt, "policy": _policy(a)}
    if vehicle:
        out.update(_vehicle_time_settings(a, model, out, sampled))
    return out


def _vehicle_time_settings(a, model, settings, sampled) -> dict:
    """A vehicle's time domain: its speed (multi-wheel models), the frequency at which the
    tire law is held on the road file ``sampled`` (default the road's dominant one; None for
    sine segments), and the loads the vehicle paths take."""
    from ...io.limits import FREQUENCY, SPEED, check_range
    from ...model.general import wheel_delays

    out = {}
    if "speed" in a:
        out["speed"] = float(check_range(_num(a["speed"], "speed", "m/s"), "speed", "m/s",
                                         SPEED))
    wheel_delays(model, out.get("speed"))  # a multi-wheel model needs one
    if settings["load"] == "supercap" and sampled is None:
        raise RegensusInputError(f"spec [analysis] timedomain (model {model.name}): the "
                                 "supercapacitor runs on a road file (road = \"FILE.csv\"); "
                                 "sine segments take every motor on its R_L (load = "
                                 "\"resistor\")")
    if settings["inductance"] and settings["load"] != "supercap":
        raise RegensusInputError(f"spec [analysis] timedomain (model {model.name}): the coil "
                                 "inductance is for load = \"supercap\" (the linear vehicle "
                                 "paths take each motor as c_eq)")
    if "ct_frequency" in a:
        out["ct_frequency"] = float(check_range(_num(a["ct_frequency"], "ct_frequency", "Hz"),
                                                "ct_frequency", "Hz", FREQUENCY))
    elif sampled is not None:
        f = sampled.dominant_frequency()
        if not f > 0:
            raise RegensusInputError("spec [analysis] timedomain: the road has no oscillating "
                                     "content; give ct_frequency [Hz]")
        out["ct_frequency"] = float(min(max(f, FREQUENCY[0]), FREQUENCY[1]))
    else:
        out["ct_frequency"] = None
    return out


# --- bench (any model's rig) -------------------------------------------------------------------
def _bench(model, values, s):
    from ...response.bench import load_protocol, run_bench

    protocol = load_protocol(s["protocol"])
    n = len(next(iter(values.values())))
    out = {k: np.full(n, np.nan) for k in BENCH_OUTPUTS}
    for i in range(n):
        point = _one(model, values, i)
        if model.name == "quarter":  # the one-wheel bench of the paper, on its Params
            r = run_bench(_params(point), protocol, policy=s["policy"])
        else:
            r = run_bench(point, protocol, policy=s["policy"], speed=s.get("speed"))
        rows = r.rows
        for q in ("body_acc_rms", "tire_load_rms", "cap_voltage_rms"):
            out[f"{q}_mean"][i] = float(np.mean([row[q] for row in rows]))
        out["harvested_energy"][i] = float(sum(row["harvested_energy"] for row in rows))
    return out


BENCH_OUTPUTS = ("body_acc_rms_mean", "tire_load_rms_mean", "cap_voltage_rms_mean",
                 "harvested_energy")


def _bench_settings(a, model, folder):
    from ...response.bench import load_protocol

    only_keys(a, ("protocol", "policy", "speed"), "spec [analysis] bench")
    if "protocol" not in a or not isinstance(a["protocol"], str):
        raise RegensusInputError("spec [analysis] bench: protocol = \"FILE.toml\"")
    path = _path(a["protocol"], folder)
    load_protocol(path)
    out = {"protocol": str(path), "policy": _policy(a)}
    if "speed" in a:
        if model.name == "quarter":
            raise RegensusInputError("spec [analysis] bench: speed is for a vehicle model's "
                                     "rig (the quarter car's has one wheel)")
        from ...io.limits import SPEED, check_range
        from ...model.general import wheel_delays

        out["speed"] = float(check_range(_num(a["speed"], "speed", "m/s"), "speed", "m/s",
                                         SPEED))
        wheel_delays(model, out["speed"])
    return out


# --- trip --------------------------------------------------------------------------------------
def _trip(model, values, s):
    from ...response.trip import drive
    from ...roads.profiles import load_profile

    road = load_profile(s["profile"])
    n = len(next(iter(values.values())))
    out = {k: np.full(n, np.nan) for k in TRIP_OUTPUTS}
    for i in range(n):
        t = drive(_one(model, values, i), road, speed=s["speed"], policy=s["policy"])
        sm = t.summary()
        out["energy_load"][i] = sm["energy_load"]
        out["energy_motor"][i] = sm["energy_motor"]
        out["peak_motor_power"][i] = sm["peak_motor_power"]
        out["comfort_wk_rms"][i] = sm["comfort_wk_rms"]
        out["vdv"][i] = sm["vdv"]
        out["lift_off_time"][i] = max(x["lift_off_time"] for x in sm["tires"].values())
    return out


TRIP_OUTPUTS = ("energy_load", "energy_motor", "peak_motor_power", "comfort_wk_rms", "vdv",
                "lift_off_time")


def _trip_settings(a, model, folder):
    from ...io.limits import SPEED, check_range
    from ...roads.profiles import load_profile

    only_keys(a, ("profile", "speed", "policy"), "spec [analysis] trip")
    if "profile" not in a or not isinstance(a["profile"], str):
        raise RegensusInputError("spec [analysis] trip: profile = \"FILE.csv|FILE.crg\"")
    path = _path(a["profile"], folder)
    load_profile(path)
    speed = float(check_range(_num(a.get("speed", 15.0), "speed", "m/s"), "speed", "m/s",
                              SPEED))
    if speed <= 0:
        raise RegensusInputError("spec [analysis] speed: > 0 m/s")
    return {"profile": str(path), "speed": speed, "policy": _policy(a)}


# --- the registry ------------------------------------------------------------------------------
def _num(value, key, unit):
    from ...io.limits import toml_number

    return float(toml_number(value, f"spec [analysis] {key}", unit))


def _policy(a):
    p = a.get("policy", "clamp")
    if p not in ("warn", "error", "clamp"):
        raise RegensusInputError(f"spec [analysis] policy = {p!r}: warn, error or clamp")
    return p


def _path(text, folder):
    p = Path(text)
    return p if p.is_absolute() else Path(folder) / p


@dataclass(frozen=True)
class Analysis:
    """One analysis: how to check its settings, what it outputs, how to evaluate a chunk."""

    settings: Callable
    evaluate: Callable
    units: dict  #: output -> unit
    per_frequency: bool = False  #: outputs on a frequency axis

    def outputs(self, model, settings) -> dict:
        """Output -> unit, for this model and these settings."""
        if self.evaluate is _timedomain:
            return {k: self.units[k] for k in TIME_OUTPUTS[settings["load"]]}
        return dict(self.units)


ANALYSES = {
    "harmonic": Analysis(_harmonic_settings, _harmonic,
                         {"eta": "1", "p_out": "W", "p_load": "W", "body_acc_rms": "m/s^2",
                          "tire_load_rms": "N", "lift_off": "1"}, per_frequency=True),
    "random_road": Analysis(_random_settings, _random_road,
                            {"p_out": "W", "p_load": "W", "eta": "1", "comfort_wk_rms": "m/s^2",
                             "tire_load_rms": "N", "lift_off_probability": "1"}),
    "timedomain": Analysis(_time_settings, _timedomain,
                           {"harvested_energy": "J", "recovery_efficiency": "1",
                            "cap_voltage_end": "V", "body_acc_rms": "m/s^2",
                            "tire_load_rms": "N"}),
    "bench": Analysis(_bench_settings, _bench,
                      {"body_acc_rms_mean": "m/s^2", "tire_load_rms_mean": "N",
                       "cap_voltage_rms_mean": "V", "harvested_energy": "J"}),
    "trip": Analysis(_trip_settings, _trip,
                     {"energy_load": "J", "energy_motor": "J", "peak_motor_power": "W",
                      "comfort_wk_rms": "m/s^2", "vdv": "m/s^1.75", "lift_off_time": "s"}),
}


def check_settings(kind: str, settings: dict, model, folder) -> dict:
    """Validate an analysis's settings.

    Parameters
    ----------
    kind : str
        A key of :data:`ANALYSES`.
    settings : dict
        The spec's ``[analysis]`` table without ``kind``.
    model : VehicleModel
        The base model.
    folder : str
        Where relative paths point from.

    Returns
    -------
    dict
        The settings, checked and completed with their defaults.
    """
    return ANALYSES[kind].settings(settings, model, folder)
