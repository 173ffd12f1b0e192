"""The control laws' benchmark case: every law on each vehicle, ISO class and speed of a case
file, and over a bump (``regensus control benchmark FILE``; ``examples/control_benchmark.toml``).

Each (vehicle, class, speed) is one :func:`~regensus.response.control.compare.control`
comparison; its row per law gives the law's best harvested power over its gain sweep and its
energy change against the passive damper at equal comfort. The bump runs each law at its
default gains over a bump at the case's speed, the event where a harvester sees its peak current
and power.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...io.errors import RegensusInputError
from ...io.labelled import Labelled
from ...io.limits import (
    DURATION,
    SPEED,
    check_count,
    check_keys,
    check_range,
    toml_number,
    toml_numbers,
    unknown,
)
from ...io.threads import one_blas_thread
from .compare import control
from .converter import CONVERTER_FIELDS, Converter
from .laws import LAWS

__all__ = ["ControlBenchmark", "load_case", "benchmark", "CASE_KEYS"]

#: the keys of a case file and of its tables
CASE_KEYS = ("name", "laws", "gains", "seeds", "duration", "control_rate", "converter",
             "vehicle", "roads", "bump")
_VEHICLE_KEYS = ("model", "preset", "set", "params")
_ROAD_KEYS = ("classes", "speeds")
_BUMP_KEYS = ("shape", "height", "length", "at", "speed", "duration")
#: at most this many comparisons (vehicles x classes x speeds) in one case
MAX_CASES = 200


def load_case(path) -> dict:
    """Read and check a benchmark case file (``regensus formats control``).

    Returns
    -------
    dict
        ``name``, ``laws``, ``gains``, ``seeds``, ``duration``, ``control_rate``, ``converter``
        (a :class:`Converter`), ``vehicles`` (models), ``classes``, ``speeds`` and ``bump``
        (a dict, or None).
    """
    from pathlib import Path

    from ...io.reading import read_toml
    from ...model.catalogue import load_model, model
    from ...roads.iso8608 import class_gd0
    from .run import check_rate

    doc = read_toml(path, "control benchmark case")
    where = str(path)
    check_keys(doc, CASE_KEYS, where)
    laws = doc.get("laws", ["passive", "skyhook", "groundhook", "lqr"])
    if not isinstance(laws, list) or not laws or not all(isinstance(x, str) for x in laws):
        raise RegensusInputError(f"{where}: laws = a list of law names (regensus control laws)")
    for name in laws:
        if name not in LAWS:
            raise unknown("control law", name, tuple(LAWS), where)
    number = {k: toml_number(doc[k], f"{where}: {k}", u) for k, u in
              (("gains", "1"), ("seeds", "1"), ("duration", "s"), ("control_rate", "Hz"))
              if k in doc}
    for k in ("gains", "seeds"):
        if k in number and number[k] != int(number[k]):
            raise RegensusInputError(f"{where}: {k} = {number[k]:g} must be a whole number")
        if k in number:
            check_count(int(number[k]), f"{where}: {k}", 1, 1000)
    if "duration" in number:
        check_range(number["duration"], f"{where}: duration", "s", DURATION)
    if "control_rate" in number:
        check_range(number["control_rate"], f"{where}: control_rate", "Hz", (1.0, 1e6))
    conv = doc.get("converter", {})
    check_keys(conv, CONVERTER_FIELDS, f"{where}: [converter]")
    converter = Converter(**conv)
    vehicles = doc.get("vehicle")
    if not isinstance(vehicles, list) or not vehicles:
        raise RegensusInputError(f"{where}: give the vehicles as [[vehicle]] tables with a "
                                 "model (and a preset)")
    models = []
    for i, v in enumerate(vehicles, 1):
        at = f"{where}: vehicle {i}"
        check_keys(v, _VEHICLE_KEYS, at)
        changes = v.get("set", {})
        if not isinstance(changes, dict):
            raise RegensusInputError(f"{at}: set = a table of parameter = value [SI]")
        values = {k: toml_number(x, f"{at}: set {k}", "SI") for k, x in changes.items()}
        if "params" in v:  # a vehicle file, relative to the case file
            if "model" in v or "preset" in v:
                raise RegensusInputError(f"{at}: give params (a vehicle file) or a model and "
                                         "preset, not both")
            m = load_model(Path(where).parent / str(v["params"]))
            m = m.replace(**values) if values else m
        else:
            m = model(str(v.get("model", "quarter")), preset=v.get("preset"), **values)
        check_rate(m, number.get("control_rate", 1000.0))
        models.append(m)
    roads = doc.get("roads", {})
    check_keys(roads, _ROAD_KEYS, f"{where}: [roads]")
    classes = roads.get("classes", ["C"])
    speeds = list(toml_numbers(roads.get("speeds", [20.0]), f"{where}: [roads] speeds", "m/s"))
    if not isinstance(classes, list) or not classes or not speeds:
        raise RegensusInputError(f"{where}: [roads] classes and speeds are non-empty lists")
    for c in classes:
        class_gd0(c)
    for v in speeds:
        check_range(v, f"{where}: [roads] speed", "m/s", SPEED)
    n = len(models) * len(classes) * len(speeds)
    if n > MAX_CASES:
        raise RegensusInputError(f"{where}: {n} comparisons (vehicles x classes x speeds), "
                                 f"more than the limit of {MAX_CASES}")
    bump = doc.get("bump")
    if bump is not None:
        check_keys(bump, _BUMP_KEYS, f"{where}: [bump]")
        units = {"height": "m", "length": "m", "at": "m", "speed": "m/s", "duration": "s"}
        bump = {k: (toml_number(x, f"{where}: [bump] {k}", units[k]) if k in units else str(x))
                for k, x in bump.items()}
        missing = [k for k in ("height", "length", "at", "speed") if k not in bump]
        if missing:
            raise RegensusInputError(f"{where}: [bump] needs {', '.join(missing)}")
    return {"name": str(doc.get("name", where)), "laws": laws,
            "gains": int(number.get("gains", 6)), "seeds": int(number.get("seeds", 2)),
            "duration": number.get("duration", 30.0),
            "control_rate": number.get("control_rate", 1000.0), "converter": converter,
            "vehicles": models, "classes": [str(c) for c in classes], "speeds": speeds,
            "bump": bump}


@dataclass(repr=False, eq=False)
class ControlBenchmark(Labelled):
    """The benchmark case's rows: one per (vehicle, class, speed, law) of the random roads, and
    one per (vehicle, law) of the bump."""

    case: dict
    rows: list  #: random roads
    bump: list = field(default_factory=list)  #: the bump
    comparisons: list = field(default_factory=list)  #: each ControlComparison

    ROWS = ("row",)

    def headline(self) -> dict:
        return {"case": (self.case["name"], ""), "rows": (len(self.rows), ""),
                "bump rows": (len(self.bump), "")}

    def to_dict(self) -> dict:
        case = {k: v for k, v in self.case.items() if k not in ("vehicles", "converter")}
        case["vehicles"] = [m.name for m in self.case["vehicles"]]
        case["converter"] = self.case["converter"].to_dict()
        return {"case": case, "roads": [dict(r) for r in self.rows],
                "bump": [dict(r) for r in self.bump],
                "units": {"speed": "m/s", "p_storage_best": "W", "body_acc_wk_rms": "m/s^2",
                          "energy_change": "1", "e_storage": "J", "peak_current": "A",
                          "peak_electric_power": "W", "body_acc_peak": "m/s^2",
                          "stroke_peak": "m", "lift_off_time": "s"}}

    def to_xarray(self):
        """The random-road rows as a dataset along ``row``.

        Returns
        -------
        xarray.Dataset
        """
        from ...io.labelled import dataset, var

        d = ("row",)
        cols = {"speed": ("m/s", "vehicle speed"),
                "p_storage_best": ("W", "the law's largest mean power to the storage over its "
                                        "gains"),
                "body_acc_wk_rms": ("m/s^2", "comfort at which the law meets the passive curve"),
                "energy_change": ("1", "harvested power against passive at equal comfort")}
        variables = {k: var(d, [np.nan if r[k] is None else r[k] for r in self.rows], u, w)
                     for k, (u, w) in cols.items()}
        coords = {"row": var(d, np.arange(len(self.rows))),
                  "model": var(d, [r["model"] for r in self.rows], "", "vehicle model"),
                  "road_class": var(d, [r["road_class"] for r in self.rows], "", "ISO class"),
                  "law": var(d, [r["law"] for r in self.rows], "", "control law")}
        return dataset(variables, coords, {"title": f"regensus control benchmark "
                                                    f"{self.case['name']}"})


@one_blas_thread
def benchmark(case, *, progress=None, policy: str = "warn") -> ControlBenchmark:
    """Run a benchmark case (a file name or what :func:`load_case` returns).

    Parameters
    ----------
    case : str, path or dict
    progress : callable, optional
        Called with a line of text as each comparison starts.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    ControlBenchmark
    """
    from ..timedomain import simulate

    c = case if isinstance(case, dict) else load_case(case)
    rows, comparisons = [], []
    for m in c["vehicles"]:
        for road_class in c["classes"]:
            for speed in c["speeds"]:
                if progress is not None:
                    progress(f"{m.name}, class {road_class}, {speed:g} m/s")
                cmp = control(m, road_class, speed=speed, laws=c["laws"], gains=c["gains"],
                              seeds=c["seeds"], duration=c["duration"],
                              control_rate=c["control_rate"], converter=c["converter"],
                              policy=policy)
                comparisons.append(cmp)
                table = {r["law"]: r for r in cmp.table}
                for name in cmp.laws:
                    front = cmp.front(name)
                    rows.append({"model": m.name, "road_class": road_class, "speed": speed,
                                 "law": name,
                                 "p_storage_best": float(np.max(front["p_storage"])),
                                 "body_acc_wk_rms": table[name]["body_acc_wk_rms"],
                                 "energy_change": table[name]["energy_change"]})
    bump = []
    b = c["bump"]
    if b is not None:
        spec = f"bump:{b.get('shape', 'round')}:{b['height']:g}:{b['length']:g}@{b['at']:g}"
        for m in c["vehicles"]:
            for name in dict.fromkeys(["passive"] + list(c["laws"])):
                sim = simulate(m, spec, speed=b["speed"], duration=b.get("duration"),
                               control=name, control_rate=c["control_rate"],
                               converter=c["converter"], ct_at="wheel-hop", policy=policy)
                k = sim.control
                bump.append({"model": m.name, "law": name, "e_storage": k["e_storage"],
                             "peak_current": k["peak_current"],
                             "peak_electric_power": k["peak_electric_power"],
                             "body_acc_peak": float(np.max(np.abs(sim.body_acc))),
                             "stroke_peak": k["stroke_peak"],
                             "lift_off_time": k["lift_off_time"],
                             "books_relative": k["books_relative"]})
    return ControlBenchmark(case=c, rows=rows, bump=bump, comparisons=comparisons)
