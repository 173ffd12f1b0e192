"""The analyses an exploration runs at each design point, and the outputs each gives.

Every analysis takes the base vehicle model and the design points of one chunk (parameter ->
values) and returns, per output, an array over the points (and, for the harmonic analysis,
over its frequencies). Each is the library's verb on every model (:func:`regensus.harmonic`,
:func:`regensus.random_road`, :func:`regensus.simulate`, :func:`regensus.bench`,
:func:`regensus.drive`); the outputs are the glossary's names (:mod:`regensus.io.glossary`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import check_keys

__all__ = ["ANALYSES", "Analysis", "check_settings"]


def _one(model, values, i):
    """The model at point ``i`` of the chunk."""
    return model.replace(**{k: float(v[i]) for k, v in values.items()})


def _count(values):
    return len(next(iter(values.values())))


# --- harmonic ----------------------------------------------------------------------------------
def _harmonic(model, values, s):
    from ...response.harmonic import harmonic

    f = np.asarray(s["frequency"], float)
    m = model.replace(**{k: np.asarray(v, float)[:, None] for k, v in values.items()})
    r = harmonic(m, f[None, :], amplitude=s["amplitude"], speed=s.get("speed"),
                 policy=s["policy"])
    shape = (_count(values), f.size)
    return {k: np.broadcast_to(np.asarray(getattr(r, k), float), shape)
            for k in HARMONIC_OUTPUTS}


HARMONIC_OUTPUTS = ("eta", "p_out", "p_load", "body_acc_rms", "tire_load_rms", "lift_off")


def _speed(a, model, required: bool):
    from ...model.solve import wheel_delays

    if "speed" in a:
        v = _speed_value(a)
        wheel_delays(model, v)
        return {"speed": v}
    if required:
        wheel_delays(model, None)  # a multi-wheel model needs one: refused in one line
    return {}


def _harmonic_settings(a, model, folder):
    from ...io.limits import AMPLITUDE, FREQUENCY, check_range
    from ...response.harmonic import harmonic

    if "frequency" not in a:
        raise RegensusInputError("spec [analysis] harmonic: frequency = [F, ...] [Hz] is "
                                 "required")
    f = a["frequency"]
    f = [f] if isinstance(f, (int, float)) and not isinstance(f, bool) else f
    if not isinstance(f, list) or not f:
        raise RegensusInputError("spec [analysis] frequency: a list of frequencies [Hz]")
    f = [float(check_range(_num(x, "frequency", "Hz"), "frequency", "Hz", FREQUENCY))
         for x in f]
    out = {"frequency": f, "policy": _policy(a),
           "amplitude": float(check_range(_num(a.get("amplitude", _default(harmonic,
                                                                          "amplitude")),
                                               "amplitude", "m"), "amplitude", "m", AMPLITUDE))}
    out.update(_speed(a, model, required=True))
    return out


# --- random road -------------------------------------------------------------------------------
def _random_road(model, values, s):
    from ...response.random_road import random_road

    n = _count(values)
    out = {k: np.full(n, np.nan) for k in RANDOM_OUTPUTS}
    for i in range(n):  # point by point: each one's spectral grid refined at its own modes
        r = random_road(_one(model, values, i), s.get("road_class"), speed=s["speed"],
                        gd0=s.get("gd0"), lines=s["lines"], coherence=s["coherence"],
                        policy=s["policy"])
        for k in RANDOM_OUTPUTS:
            out[k][i] = float(getattr(r, k))
    return out


RANDOM_OUTPUTS = ("p_out", "p_load", "eta", "body_acc_wk_rms", "tire_load_rms",
                  "lift_off_probability")


def _random_settings(a, model, folder):
    from ...io.limits import GD0, MAX_LINES, check_range
    from ...response.random_road import random_road
    from ...roads.iso8608 import class_gd0

    out = {"policy": _policy(a),
           "coherence": a.get("coherence", _default(random_road, "coherence"))}
    if ("road_class" in a) == ("gd0" in a):
        raise RegensusInputError("spec [analysis] random_road: give one of road_class or gd0")
    if "road_class" in a:
        class_gd0(a["road_class"])
        out["road_class"] = a["road_class"]
    else:
        out["road_class"] = None
        out["gd0"] = float(check_range(_num(a["gd0"], "gd0", "m^3"), "gd0", "m^3", GD0))
    out["speed"] = _road_speed(a, "random_road")
    lines = a.get("lines", _default(random_road, "lines"))
    if isinstance(lines, bool) or not isinstance(lines, int) or not 10 <= lines <= MAX_LINES:
        raise RegensusInputError(f"spec [analysis] lines = {lines!r}: 10..{MAX_LINES}")
    out["lines"] = lines
    return out


# --- time domain (resistor or supercapacitor; any model) ---------------------------------------
def _time_road(s):
    from ...roads.signals import load_road_csv, parse_road

    return load_road_csv(s["road"]) if s["road"].lower().endswith(".csv") else \
        parse_road(s["road"], s["dt"])


def _timedomain(model, values, s):
    """Every motor on its R_L or on its own rectifier and supercapacitor, on sine segments or
    a road file; the figures over the whole run."""
    from ...response.harvester import Supercap
    from ...response.timedomain import simulate

    n = _count(values)
    out = {k: np.full(n, np.nan) for k in TIME_OUTPUTS[s["load"]]}
    road = _time_road(s)
    load = Supercap(**s["supercap"]) if s["load"] == "supercap" else None
    for i in range(n):
        sim = simulate(_one(model, values, i), road, load=load, inductance=s["inductance"],
                       speed=s.get("speed"), dt=s["dt"], ct_at=s["ct_at"], policy=s["policy"])
        e = sim.energy
        harvested = e["stored_cap"] if load is not None else e["e_load"]
        out["harvested_energy"][i] = harvested
        out["load_recovery"][i] = harvested / e["e_in"] if e["e_in"] > 0 else np.nan
        if load is not None:
            out["cap_voltage_end"][i] = float(np.mean(sim.v_c[-1]))
        run = sim.summary()
        out["body_acc_rms"][i] = run["body_acc_rms"]
        out["tire_load_rms"][i] = run["tire_load_rms"]
    return out


TIME_OUTPUTS = {
    "supercap": ("harvested_energy", "load_recovery", "cap_voltage_end", "body_acc_rms",
                 "tire_load_rms"),
    "resistor": ("harvested_energy", "load_recovery", "body_acc_rms", "tire_load_rms"),
}


def _time_settings(a, model, folder):
    from ...io.limits import TIME_STEP, check_inductance, check_range
    from ...response.harvester import Supercap
    from ...response.timedomain import simulate
    from ...response.timedomain.roads import check_ct_rule
    from ...roads.signals import parse_road

    load = a.get("load", "resistor")  # simulate's own default: each motor on its R_L
    if load not in TIME_OUTPUTS:
        raise RegensusInputError(f"spec [analysis] load = {load!r:.40}: supercap or resistor")
    if "road" not in a:
        raise RegensusInputError("spec [analysis] timedomain: road = \"sine:F:Z:T,...\" or "
                                 "\"FILE.csv\" is required")
    road = a["road"]
    if not isinstance(road, str):
        raise RegensusInputError("spec [analysis] road: sine segments, e.g. "
                                 "\"sine:1:0.015:5,sine:10:0.005:3\", or a road file FILE.csv")
    dt = float(check_range(_num(a.get("dt", _default(simulate, "dt")), "dt", "s"), "dt", "s",
                           TIME_STEP))
    if road.lower().endswith(".csv"):
        from ...roads.signals import load_road_csv

        road = str(_path(road, folder))
        load_road_csv(road)  # refused now if bad, not at every point
    elif not isinstance(parse_road(road, dt), list):
        raise RegensusInputError("spec [analysis] road: sine segments (sine:F:Z:T,...) or a "
                                 "road file FILE.csv (time_s, z_g_m); a sweep or bump is a "
                                 "sampled road: write it as a CSV")
    cap = a.get("supercap", {})
    if not isinstance(cap, dict):
        raise RegensusInputError("spec [analysis] supercap: a table of capacitance, esr, v0, ...")
    check_keys(cap, ("capacitance", "esr", "v0", "diode_drop", "leakage", "v_max"),
               "spec [analysis] supercap")
    Supercap(**cap)
    inductance = check_inductance(_num(a.get("inductance", _default(simulate, "inductance")),
                                       "inductance", "H"), "spec [analysis] inductance")
    ct = a.get("ct_at", _default(simulate, "ct_at"))
    ct = check_ct_rule(_num(ct, "ct_at", "Hz") if not isinstance(ct, str) else ct)
    out = {"load": load, "road": road, "supercap": dict(cap), "inductance": float(inductance),
           "dt": dt, "ct_at": ct, "policy": _policy(a)}
    out.update(_speed(a, model, required=True))
    return out


# --- bench (any model's rig) -------------------------------------------------------------------
def _bench(model, values, s):
    from ...response.bench import bench
    from ...response.protocol import load_protocol

    protocol = load_protocol(s["protocol"])
    n = _count(values)
    out = {k: np.full(n, np.nan) for k in BENCH_OUTPUTS}
    for i in range(n):
        rows = bench(_one(model, values, i), protocol, speed=s.get("speed"),
                     policy=s["policy"]).rows
        for q in ("body_acc_rms", "tire_load_rms", "cap_voltage_rms"):
            out[f"{q}_mean"][i] = float(np.mean([row[q] for row in rows]))
        out["harvested_energy"][i] = float(sum(row["harvested_energy"] for row in rows))
    return out


BENCH_OUTPUTS = ("body_acc_rms_mean", "tire_load_rms_mean", "cap_voltage_rms_mean",
                 "harvested_energy")


def _bench_settings(a, model, folder):
    from ...response.protocol import load_protocol

    if "protocol" not in a or not isinstance(a["protocol"], str):
        raise RegensusInputError("spec [analysis] bench: protocol = \"FILE.toml\"")
    path = _path(a["protocol"], folder)
    load_protocol(path)
    return {"protocol": str(path), "policy": _policy(a), **_speed(a, model, required=False)}


# --- trip --------------------------------------------------------------------------------------
def _trip(model, values, s):
    from ...response.trip import drive
    from ...roads.profiles import read_road

    road = read_road(s["profile"])
    n = _count(values)
    out = {k: np.full(n, np.nan) for k in TRIP_OUTPUTS}
    for i in range(n):
        t = drive(_one(model, values, i), road, speed=s["speed"], policy=s["policy"])
        sm = t.summary()
        out["energy_load"][i] = sm["energy_load"]
        out["energy_motor"][i] = sm["energy_motor"]
        out["peak_motor_power"][i] = sm["peak_motor_power"]
        out["body_acc_wk_rms"][i] = sm["body_acc_wk_rms"]
        out["vdv"][i] = sm["vdv"]
        out["lift_off_time"][i] = max(x["lift_off_time"] for x in sm["tires"].values())
    return out


TRIP_OUTPUTS = ("energy_load", "energy_motor", "peak_motor_power", "body_acc_wk_rms", "vdv",
                "lift_off_time")


def _trip_settings(a, model, folder):
    from ...roads.profiles import read_road

    if "profile" not in a or not isinstance(a["profile"], str):
        raise RegensusInputError("spec [analysis] trip: profile = \"FILE.csv|FILE.crg\"")
    path = _path(a["profile"], folder)
    read_road(path)
    return {"profile": str(path), "speed": _road_speed(a, "trip"), "policy": _policy(a)}


# --- control (any model; the law's gains may be design variables) -----------------------------
def _control(model, values, s):
    """Each point's model and law gains under control on the seeded realisations: the seeds'
    means of the controlled run's figures (:func:`regensus.response.control.controlled`)."""
    from ...response.control import Converter, controlled, law
    from ...roads.iso8608 import DEFAULT_BAND, realise

    gains = {k: v for k, v in values.items() if k in s["gains"]}
    params = {k: v for k, v in values.items() if k not in gains}
    n = _count(values)
    out = {k: np.full(n, np.nan) for k in CONTROL_OUTPUTS}
    conv = Converter(**s["converter"])
    roads = [realise(s["road_class"], speed=s["speed"], duration=s["duration"], seed=seed,
                     sample_rate=20 * DEFAULT_BAND[1]) for seed in s["seeds"]]
    for i in range(n):
        the_law = law(s["law"], **{**s["fixed"], **{k: float(v[i]) for k, v in gains.items()}})
        runs = [controlled(_one(model, params, i), r, the_law, speed=s["speed"],
                           control_rate=s["control_rate"], converter=conv,
                           policy=s["policy"]).control for r in roads]
        for k in CONTROL_OUTPUTS:
            out[k][i] = float(np.mean([c[k] for c in runs]))
    return out


CONTROL_OUTPUTS = ("p_storage", "body_acc_rms", "body_acc_wk_rms", "tire_load_rms",
                   "tire_load_ratio", "stroke_rms", "peak_current", "min_electric_power",
                   "lift_off_time")


def _control_settings(a, model, folder):
    from ...io.limits import (
        DURATION,
        MAX_SAMPLES,
        check_budget,
        check_choice,
        check_range,
        check_seeds,
    )
    from ...response.control import LAWS, Converter, law
    from ...response.control.compare import control
    from ...response.control.converter import CONVERTER_FIELDS
    from ...response.control.run import check_rate
    from ...roads.iso8608 import class_gd0

    name = a.get("law", "skyhook")
    check_choice(name, "control law", tuple(LAWS), "spec [analysis] control")
    fixed = a.get("fixed", {})
    if not isinstance(fixed, dict):
        raise RegensusInputError("spec [analysis] fixed: a table of the law's held gains")
    fixed = law(name, **fixed).gains  # checked, with the law's defaults
    road_class = a.get("road_class", _default(control, "road_class"))
    class_gd0(road_class)
    try:
        seeds = check_seeds(a.get("seeds", _default(control, "seeds")))
    except RegensusInputError as exc:
        raise RegensusInputError(f"spec [analysis] {exc}") from None
    conv = a.get("converter", {})
    if not isinstance(conv, dict):
        raise RegensusInputError("spec [analysis] converter: a table of "
                                 + ", ".join(CONVERTER_FIELDS))
    check_keys(conv, CONVERTER_FIELDS, "spec [analysis] converter")
    Converter(**conv)
    rate = float(check_range(_num(a.get("control_rate", _default(control, "control_rate")),
                                  "control_rate", "Hz"), "control rate", "Hz", (1.0, 1e6)))
    check_rate(model, rate)
    duration = float(check_range(_num(a.get("duration", _default(control, "duration")),
                                      "duration", "s"), "duration", "s", DURATION))
    check_budget(duration * rate, MAX_SAMPLES, "control samples (duration x control rate)")
    return {"law": name, "fixed": fixed, "gains": tuple(LAWS[name]), "road_class": road_class,
            "speed": _road_speed(a, "control"), "duration": duration, "seeds": seeds,
            "control_rate": rate, "converter": dict(conv), "policy": _policy(a)}


def _control_variables(settings) -> dict:
    """The law's gains, design variables of the control analysis: name -> (unit, meaning,
    allowed range)."""
    from ...response.control import LAWS

    return {k: (unit, what, bounds) for k, (unit, _, bounds, what) in
            LAWS[settings["law"]].items()}


# --- the registry ------------------------------------------------------------------------------
def _num(value, key, unit):
    from ...io.limits import toml_number

    return float(toml_number(value, f"spec [analysis] {key}", unit))


def _policy(a):
    p = a.get("policy", "clamp")
    if p not in ("warn", "error", "clamp"):
        raise RegensusInputError(f"spec [analysis] policy = {p!r:.40}: warn, error or clamp")
    return p


def _default(verb, key):
    """The verb's own default of its option ``key``: a spec's default is the library's."""
    import inspect

    return inspect.signature(verb).parameters[key].default


def _speed_value(a):
    """The spec's ``speed`` [m/s], inside ``io.limits.SPEED``."""
    from ...io.limits import SPEED, check_range

    return float(check_range(_num(a["speed"], "speed", "m/s"), "speed", "m/s", SPEED))


def _road_speed(a, kind):
    """The speed [m/s] an ISO or measured road needs, as the verb needs it: no default."""
    if "speed" not in a:
        raise RegensusInputError(f"spec [analysis] {kind} needs the speed [m/s] (speed = V): "
                                 "the road is a profile over distance")
    return _speed_value(a)


def _path(text, folder):
    p = Path(text)
    return p if p.is_absolute() else Path(folder) / p


def _units(names) -> dict:
    from ...model.fields import unit_table

    return unit_table(*names)


@dataclass(frozen=True)
class Analysis:
    """One analysis: how to check its settings, what it outputs, how to evaluate a chunk."""

    settings: Callable
    evaluate: Callable
    names: tuple  #: its outputs (the glossary's names)
    verb: str  #: the library's verb it runs at each point, ``module:name``
    keys: tuple  #: its settings: the verb's option names, and a few of its own
    per_frequency: bool = False  #: outputs on a frequency axis
    #: settings -> its design variables beside the model's parameters: name -> (unit,
    #: meaning, allowed range)
    variables: Callable = lambda settings: {}

    @property
    def units(self) -> dict:
        """Output -> unit."""
        return _units(self.names if self.evaluate is not _timedomain
                      else TIME_OUTPUTS["supercap"])

    def outputs(self, model, settings) -> dict:
        """Output -> unit, for this model and these settings."""
        if self.evaluate is _timedomain:
            return _units(TIME_OUTPUTS[settings["load"]])
        return dict(self.units)


ANALYSES = {
    "harmonic": Analysis(_harmonic_settings, _harmonic, HARMONIC_OUTPUTS,
                         "regensus.response.harmonic:harmonic",
                         ("frequency", "amplitude", "speed", "policy"), per_frequency=True),
    "random_road": Analysis(_random_settings, _random_road, RANDOM_OUTPUTS,
                            "regensus.response.random_road:random_road",
                            ("road_class", "gd0", "speed", "lines", "coherence", "policy")),
    "timedomain": Analysis(_time_settings, _timedomain, TIME_OUTPUTS["supercap"],
                           "regensus.response.timedomain:simulate",
                           ("load", "road", "supercap", "inductance", "dt", "speed", "ct_at",
                            "policy")),
    "bench": Analysis(_bench_settings, _bench, BENCH_OUTPUTS, "regensus.response.bench:bench",
                      ("protocol", "speed", "policy")),
    "trip": Analysis(_trip_settings, _trip, TRIP_OUTPUTS, "regensus.response.trip:drive",
                     ("profile", "speed", "policy")),
    "control": Analysis(_control_settings, _control, CONTROL_OUTPUTS,
                        "regensus.response.control.compare:control",
                        ("law", "fixed", "road_class", "speed", "duration", "seeds",
                         "control_rate", "converter", "policy"), variables=_control_variables),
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
    analysis = ANALYSES[kind]
    check_keys(settings, analysis.keys, f"spec [analysis] {kind}")
    return analysis.settings(settings, model, folder)
