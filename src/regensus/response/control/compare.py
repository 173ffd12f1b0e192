"""The yardstick of control laws: every law, over a sweep of its gain, on the same seeded road
realisations, with the same converter and the same exact books (``regensus control compare``).

Each law's sweep gives a curve of harvested energy against comfort; the passive damper's sweep
(its load resistance) is the reference curve. At equal comfort, each law's energy is compared
with the passive damper's: the comfort of the model's own passive design is the level, and each
curve is interpolated there between the two gains that bracket it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...io.errors import RegensusInputError
from ...io.glossary import OUTPUTS
from ...io.labelled import Labelled
from ...io.limits import (
    DURATION,
    MAX_SAMPLES,
    SPEED,
    check_budget,
    check_count,
    check_mapping,
    check_names,
    check_scalar,
    check_seeds,
    unknown,
)
from ...io.threads import one_blas_thread
from ..timedomain.roads import ct_rule
from .converter import Converter
from .laws import LAWS, law
from .run import CONTROL_RATE, ControlPlant, check_run_options, road_samples, run

__all__ = ["control", "ControlComparison", "GAIN_RANGES", "GAIN_COUNT", "FIGURES"]

#: each law's swept gain and its default range (geometric); a passive load resistance is given
#: in multiples of each motor's coil resistance R_m
GAIN_RANGES = {
    "passive": ("R_L", (0.05, 20.0)),
    "skyhook": ("c_sky", (50.0, 5000.0)),
    "skyhook-onoff": ("c_on", (50.0, 5000.0)),
    "groundhook": ("c_gnd", (50.0, 5000.0)),
    "groundhook-onoff": ("c_on", (50.0, 5000.0)),
    "hybrid": ("c_sky", (50.0, 5000.0)),
    "lqr": ("comfort", (1e-2, 1e2)),
    "load-matching": (None, None),
    "open": (None, None),
}
#: the values of each law's swept gain unless they are given
GAIN_COUNT = 10

#: the figures of each run, averaged over the seeds (units from the glossary)
FIGURES = ("e_storage", "p_storage", "body_acc_rms", "body_acc_wk_rms", "tire_load_rms",
           "tire_load_ratio", "lift_off_time", "stroke_rms", "stroke_peak", "peak_current",
           "peak_electric_power", "min_electric_power", "books_relative")

#: at most this many runs (laws x gains x seeds) in one comparison
MAX_RUNS = 10_000


@dataclass(repr=False, eq=False)
class ControlComparison(Labelled):
    """Every law's figures over its gain sweep, averaged over the seeds (``runs`` holds every
    run's), the energy-comfort fronts and the table at equal comfort."""

    model: object
    road: dict  #: the road: class, speed, duration, seeds
    converter: Converter
    control_rate: float
    runs: list  #: one dict per (law, gain, seed)
    points: list  #: one dict per (law, gain): the seeds' means and standard errors
    table: list = field(default_factory=list)  #: each law at the passive design's comfort

    ROWS = ("point",)

    def headline(self) -> dict:
        out = {"model": (self.model.name, ""), "laws": (", ".join(self.laws), ""),
               "runs": (len(self.runs), "")}
        for row in self.table:
            if row["energy_change"] is not None:
                out[f"{row['law']} vs passive"] = (100 * row["energy_change"], "%")
        return out

    @property
    def laws(self) -> list:
        return list(dict.fromkeys(p["law"] for p in self.points))

    def front(self, name: str) -> dict:
        """One law's curve: its gains, mean comfort (W_k RMS) and mean harvested power."""
        rows = [p for p in self.points if p["law"] == name]
        if not rows:
            raise unknown("law of the comparison", name, self.laws)
        return {"gain": rows[0]["gain"], "values": np.array([p["value"] for p in rows]),
                "body_acc_wk_rms": np.array([p["body_acc_wk_rms"] for p in rows]),
                "p_storage": np.array([p["p_storage"] for p in rows])}

    def to_dict(self) -> dict:
        units = {k: OUTPUTS[k][0] for k in FIGURES if k in OUTPUTS}
        return {"model": self.model.name, "road": dict(self.road),
                "converter": self.converter.to_dict(), "control_rate": self.control_rate,
                # a standard error of one seed is undefined: None, as in the JSON
                "points": [{k: None if isinstance(v, float) and v != v else v
                            for k, v in p.items()} for p in self.points],
                "table": [dict(r) for r in self.table],
                "runs": [dict(r) for r in self.runs], "units": units}

    def to_xarray(self):
        """The points (law x gain) as a dataset along ``point``: each figure's mean and its
        standard error over the seeds.

        Returns
        -------
        xarray.Dataset
        """
        from ...io.labelled import dataset, var

        d = ("point",)
        variables = {}
        for k in FIGURES:
            unit, what = OUTPUTS.get(k, ("", k))
            variables[k] = var(d, [p[k] for p in self.points], unit, what)
            variables[f"{k}_stderr"] = var(d, [p[f"{k}_stderr"] for p in self.points], unit,
                                           f"standard error over the seeds of: {what}")
        coords = {"point": var(d, np.arange(len(self.points)), "", "law and gain"),
                  "law": var(d, [p["law"] for p in self.points], "", "control law"),
                  "gain": var(d, [p["gain"] or "" for p in self.points], "", "swept gain"),
                  "value": var(d, [p["value"] for p in self.points], "",
                               "the swept gain's value (its unit in the law's table)")}
        return dataset(variables, coords, {
            "title": f"regensus control laws compared on the {self.model.name} model",
            "model": self.model.name, "road": dict(self.road),
            "converter": self.converter.to_dict(), "control_rate": self.control_rate})

    def plot(self, ax=None):
        """The energy-comfort fronts, one curve per law, the passive damper's as reference
        (:func:`regensus.output.plots.control_front_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import control_front_figure

        return control_front_figure(self, ax=ax)


def _sweep(name, gains, count, model):
    """The values of a law's swept gain: given, or ``count`` geometric across its range."""
    gain, span = GAIN_RANGES[name]
    if gain is None:
        return None, [None]
    given = (gains or {}).get(name)
    if given is not None:
        values = [float(v) for v in np.atleast_1d(np.asarray(given, float))]
        if not values or not np.all(np.isfinite(values)) or min(values) < 0:
            raise RegensusInputError(f"gains of {name}: finite values >= 0 "
                                     f"[{LAWS[name][gain][0]}]")
        return gain, values
    values = list(np.geomspace(span[0], span[1], count))
    if name == "passive":
        Rm = float(np.mean([model.values[e.keys["R_m"]] for e in model.motors()]))
        values = [v * Rm for v in values]
    return gain, values


@one_blas_thread
def control(model, road_class="C", *, speed=None,
            laws=("passive", "skyhook", "groundhook", "lqr"), gains=GAIN_COUNT, seeds=3,
            duration: float = 60.0,
            control_rate: float = CONTROL_RATE, converter=None, fixed=None,
            unstable: str = "refuse", policy: str = "warn") -> ControlComparison:
    """Control laws side by side on the same seeded road realisations (``regensus control
    compare``).

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle.
    road_class : str
        ISO 8608 class (A to H).
    speed : float
        Vehicle speed [m/s], required (the road is a spectrum over distance).
    laws : sequence of str
        The laws (:data:`~regensus.response.control.laws.LAWS`); the passive damper's sweep is
        added as the reference when it is not among them.
    gains : int or dict
        The swept gains, as ``--gains`` takes them: a count per law [1], geometric across each
        law's range (:data:`GAIN_RANGES`), or law -> the values of its swept gain (the laws not
        named: :data:`GAIN_COUNT` each).
    seeds : int or sequence of int
        The road realisations: a count (seeds 0, 1, ...) or the seeds themselves.
    duration : float
        Length of each realisation [s].
    control_rate : float
        Samples per second of the controller [Hz].
    converter : Converter, optional
        The converter of every law (default semi-active, lossless, no limits).
    fixed : dict, optional
        Law -> its other gains, held over the sweep (e.g. ``{"hybrid": {"c_gnd": 300}}``).
    unstable : {"refuse", "run"}
        A gain whose linear closed loop is unstable (an active converter's) is refused unless
        ``run``.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    ControlComparison

    References
    ----------
    .. [1] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    .. [2] D. Karnopp, M. J. Crosby and R. A. Harwood, "Vibration control using semi-active
       force generators", J. Eng. Ind. 96 (1974) 619-626.
    """
    from ...model.catalogue import as_model
    from ...roads.iso8608 import DEFAULT_BAND, need_speed, realise

    m = as_model(model)
    speed = check_scalar(need_speed(speed, "control"), "speed", "m/s", SPEED)
    duration = check_scalar(duration, "duration", "s", DURATION)
    rate, conv = check_run_options(control_rate, unstable, converter)
    if isinstance(gains, dict):
        count = GAIN_COUNT
    else:
        try:
            count, gains = check_count(gains, "gains", 1, 1000, "gains per law"), {}
        except RegensusInputError as exc:
            raise RegensusInputError(f"{exc}; or law -> values, e.g. "
                                     "{'skyhook': [1000, 3000]}") from None
    names = list(check_names(laws, "laws", "('passive', 'skyhook')"))
    fixed = check_mapping(fixed, "fixed", "{'hybrid': {'c_gnd': 300}}")
    for name in names:
        if name not in LAWS:
            raise unknown("control law", name, tuple(LAWS))
    if not names:
        raise RegensusInputError("laws: name at least one control law")
    if "passive" not in names:
        names = ["passive"] + names
    for name in gains:
        if name not in names:
            raise unknown("law of the gains", name, names)
    for name in fixed:
        if name not in names:
            raise unknown("law of the fixed gains", name, names)
    seed_list = check_seeds(seeds)
    sweeps = {name: _sweep(name, gains, count, m) for name in names}
    n_runs = sum(len(v) for _, v in sweeps.values()) * len(seed_list)
    check_budget(n_runs, MAX_RUNS, "runs (laws x gains x seeds)")
    check_budget(duration * rate, MAX_SAMPLES, "control samples (duration x control rate)")
    f_hold, _, _ = ct_rule(m, None, "wheel-hop", policy)  # the tires' law at the wheel hop
    roads = []
    for s in seed_list:  # each realisation's lines, sampled on the control grid
        r = realise(road_class, speed=speed, duration=duration, seed=s,
                    sample_rate=20 * DEFAULT_BAND[1])
        t, u, _ = road_samples(m, r, rate, speed)
        roads.append((s, t, u))
    runs, points = [], []
    for name in names:
        gain, values = sweeps[name]
        for value in values:
            gains_here = dict((fixed or {}).get(name, {}))
            if gain is not None:
                gains_here[gain] = value
            the_law = law(name, **gains_here)
            plant = ControlPlant(m, the_law, rate, conv, f_hold, None, policy,
                                 unstable=unstable)
            per_seed = []
            for s, t, u in roads:
                sim = run(plant, t, u, speed=speed)
                row = {"law": name, "gain": gain, "value": value, "seed": s,
                       **{k: sim.control[k] for k in FIGURES}}
                runs.append(row)
                per_seed.append(row)
            point = {"law": name, "gain": gain, "value": value, "label": the_law.label()}
            for k in FIGURES:
                x = np.array([r[k] for r in per_seed], float)
                point[k] = float(x.mean())
                point[f"{k}_stderr"] = float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 \
                    else float("nan")
            points.append(point)
    out = ControlComparison(model=m, road={"road_class": road_class, "speed": speed,
                                           "duration": duration, "seeds": seed_list},
                            converter=conv, control_rate=rate, runs=runs, points=points)
    out.table = _equal_comfort(out, m, conv, rate, f_hold, roads, speed, policy)
    return out


def _level(comfort, energy, level):
    """The largest energy where a curve (in gain order) crosses the comfort ``level``, by
    linear interpolation between the two gains that bracket it; None when it never does."""
    best = None
    for a in range(len(comfort) - 1):
        c0, c1 = comfort[a], comfort[a + 1]
        if (c0 - level) * (c1 - level) <= 0 and c0 != c1:
            x = (level - c0) / (c1 - c0)
            e = energy[a] + x * (energy[a + 1] - energy[a])
            best = e if best is None else max(best, e)
    return best


def _equal_comfort(out, m, conv, rate, f_hold, roads, speed, policy) -> list:
    """Each law's harvested power against the passive curve's at equal comfort: at the comfort
    of the model's own passive design, or, for a curve that does not reach it, at the comfort
    nearest to it that both curves reach."""
    plant = ControlPlant(m, law("passive"), rate, conv, f_hold, None, policy)
    base = [run(plant, t, u, speed=speed).control for _, t, u in roads]
    target = float(np.mean([b["body_acc_wk_rms"] for b in base]))
    passive = out.front("passive")
    pc = passive["body_acc_wk_rms"]
    rows = []
    for name in out.laws:
        f = out.front(name)
        c = f["body_acc_wk_rms"]
        lo, hi = max(c.min(), pc.min()), min(c.max(), pc.max())
        row = {"law": name, "body_acc_wk_rms": None, "p_storage": None,
               "p_storage_passive": None, "energy_change": None,
               "passive_design_body_acc_wk_rms": target}
        if c.size == 1 and lo <= hi:  # one design (load matching): its own comfort
            level = float(c[0])
            e = float(f["p_storage"][0])
        elif lo <= hi:
            level = float(np.clip(target, lo, hi))
            e = _level(c, f["p_storage"], level)
        else:
            rows.append(row)
            continue
        e_passive = _level(pc, passive["p_storage"], level)
        row.update(body_acc_wk_rms=level, p_storage=None if e is None else float(e),
                   p_storage_passive=None if e_passive is None else float(e_passive))
        if e is not None and e_passive:
            row["energy_change"] = float((e - e_passive) / abs(e_passive))
        rows.append(row)
    return rows
