"""A route: segments of ISO 8608 road (or measured profiles) driven one after the other, and the
energy harvested over it.

Each spectral segment is a stationary random road (:func:`regensus.response.random_road`) at
its speed for its duration; each measured segment a trip over its profile
(:func:`regensus.response.trip.drive`), whose energies become mean powers over its duration.
Every segment's row has the glossary's names, the same on every model; the route's totals are
time means and time RMS values over the segments.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError
from ..io.glossary import OUTPUTS
from ..io.labelled import Labelled
from ..io.limits import (
    GD0,
    MAX_ROUTE_SEGMENTS,
    WAVINESS,
    check_keys,
    check_range,
    toml_number,
)
from ..io.reading import read_toml
from ..io.threads import one_blas_thread
from ..model.catalogue import as_model
from ..model.fields import unit_table
from ..roads.iso8608 import DEFAULT_BAND, check_band, check_speed, class_gd0
from .random_road import KEYS as ROAD_KEYS
from .random_road import random_road

__all__ = ["RouteSegment", "load_route", "route", "Route", "ROUTE_UNITS"]


@dataclass(frozen=True)
class RouteSegment:
    """One segment of a route."""

    name: str
    gd0: float  #: [m^3] (NaN for a measured segment)
    road_class: str | None
    waviness: float
    speed: float  #: [m/s]
    duration: float  #: [s]
    c_s: float | None  #: every suspension damper [N·s/m]; None: the model's own
    #: a measured road driven in the time domain: its RoadProfile (as :func:`load_route` reads
    #: it, once) or its .crg or .csv file
    profile: object = None


_SEGMENT_KEYS = ("class", "gd0", "waviness", "speed", "speed_kmh", "duration_s", "duration_h",
                 "distance_m", "distance_km", "c_s", "name", "profile")
_UNITS = unit_table("gd0", "waviness", "speed", "c_s", speed_kmh="km/h", duration_s="s",
              duration_h="h", distance_m="m", distance_km="km")


def load_route(path) -> list[RouteSegment]:
    """Read a route: ``[[segment]]`` tables with ``class`` (or ``gd0``), ``speed`` [m/s] or
    ``speed_kmh``, and ``duration_s``/``duration_h`` or ``distance_m``/``distance_km``; or a
    measured ``profile`` (relative to the route file) and a speed.

    Parameters
    ----------
    path : str or path-like
        A route file (``regensus formats route``).

    Returns
    -------
    list of RouteSegment
        The validated segments.

    References
    ----------
    .. [1] ISO 8608:2016 (the road classes of the segments).
    """
    doc = read_toml(path, "route file")
    check_keys(doc, ("segment", "name"), str(path))
    segs = doc.get("segment")
    if not isinstance(segs, list) or not segs:
        raise RegensusInputError(f"{path}: a route is a list of [[segment]] tables")
    if len(segs) > MAX_ROUTE_SEGMENTS:
        raise RegensusInputError(f"{path}: {len(segs)} segments, more than the limit of "
                                 f"{MAX_ROUTE_SEGMENTS}")
    return [_segment(s, f"{path}: segment {i}", Path(path).parent, i)
            for i, s in enumerate(segs, 1)]


def _segment(s, where, folder, i) -> RouteSegment:
    check_keys(s, _SEGMENT_KEYS, where)
    for k, unit in _UNITS.items():
        if k in s:
            toml_number(s[k], f"{where}: {k}", unit)
    for k in ("class", "name", "profile"):
        if k in s and not isinstance(s[k], str):
            raise RegensusInputError(f"{where}: {k} = {s[k]!r:.40} must be text")
    name = str(s.get("name", f"segment {i}"))
    if ("speed" in s) == ("speed_kmh" in s):
        raise RegensusInputError(f"{where}: give one of speed [m/s] or speed_kmh [km/h]")
    v = float(s["speed"]) if "speed" in s else float(s["speed_kmh"]) / 3.6
    v = float(check_speed(v))
    cs = None
    if "c_s" in s:
        cs = float(check_range(s["c_s"], f"{where}: c_s", "N·s/m", (0.0, 1e7)))
    if "profile" in s:
        from ..roads.profiles import read_road

        extra = sorted(set(s) & {"class", "gd0", "waviness", "duration_s", "duration_h",
                                 "distance_m", "distance_km"})
        if extra:
            raise RegensusInputError(f"{where}: {extra[0]} does not go with profile: a "
                                     "measured segment's road and length are its profile's")
        file = Path(s["profile"])
        file = file if file.is_absolute() else folder / file
        prof = read_road(file)  # read once here: a bad file is refused before any work
        return RouteSegment(name, float("nan"), None, float("nan"), v, prof.length / v, cs,
                            prof)
    if ("class" in s) == ("gd0" in s):
        raise RegensusInputError(f"{where}: give one of class (A-H) or gd0 [m^3]")
    gd0 = class_gd0(s["class"]) if "class" in s else \
        float(check_range(s["gd0"], f"{where}: gd0", "m^3", GD0))
    given = [k for k in ("duration_s", "duration_h", "distance_m", "distance_km") if k in s]
    if len(given) != 1:
        raise RegensusInputError(f"{where}: give one of duration_s, duration_h, distance_m, "
                                 "distance_km")
    k = given[0]
    x = float(check_range(s[k], f"{where}: {k}", _UNITS[k], (1e-9, 1e9), low_open=True))
    T = {"duration_s": x, "duration_h": 3600 * x, "distance_m": x / v,
         "distance_km": 1000 * x / v}[k]
    check_range(T, f"{where}: duration", "s", (1e-6, 1e9))
    wav = float(check_range(s.get("waviness", 2.0), f"{where}: waviness", "1", WAVINESS))
    return RouteSegment(name, gd0, s.get("class"), wav, v, T, cs)


#: units of a route's rows and totals (CSV headers carry them)
ROUTE_UNITS = {**unit_table(*ROAD_KEYS, "gd0", "speed", "c_s", "vdv"), "name": "", "class": "",
               "speed_kmh": "km/h", "duration_s": "s", "distance_km": "km",
               "energy_motor_wh": "Wh", "energy_load_wh": "Wh", "mean_p_out": "W",
               "mean_p_load": "W"}


class Route(Labelled, dict):
    """A route's result: ``segments`` (one row per segment, the glossary's names), ``total``,
    ``model``, ``band``, ``lines`` and ``coherence``. A dict, as the JSON output is, with the
    labelled views of every result."""

    ROWS = ("segment",)

    def to_dict(self) -> dict:
        """The plain dict (JSON-ready)."""
        return dict(self)

    def plot(self, ax=None):
        """Segment by segment: the energy to the motors and the loads, the comfort and the
        road holding (see :func:`regensus.output.plots.route_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import route_figure

        return route_figure(self, ax=ax)

    def to_xarray(self):
        """The route as an ``xarray.Dataset`` along a ``segment`` axis.

        Returns
        -------
        xarray.Dataset
            One variable per numeric column of the segments, units in ``attrs``; the totals
            in the dataset's ``attrs``.
        """
        from ..io.labelled import dataset, var

        rows = self["segments"]
        coords = {"segment": var(("segment",), [r["name"] for r in rows]),
                  "class": var(("segment",), [str(r["class"]) for r in rows])}
        variables = {}
        for k in rows[0]:
            if k in ("name", "class"):
                continue
            values = np.array([np.nan if r.get(k) is None else r[k] for r in rows], dtype=float)
            variables[k] = var(("segment",), values, ROUTE_UNITS.get(k, ""),
                               OUTPUTS.get(k, ("", k))[1])
        return dataset(variables, coords, {
            "title": "regensus route energy", "model": self["model"], "band_Hz": self["band"],
            "lines": self["lines"], "total": self["total"]})

    def headline(self) -> dict:
        t = self["total"]
        return {"model": (self["model"], ""), "segments": (len(self["segments"]), ""),
                "duration": (float(t["duration_s"]), "s"),
                "energy_motor": (float(t["energy_motor_wh"]), "Wh"),
                "energy_load": (float(t["energy_load_wh"]), "Wh")}


@one_blas_thread
def route(model, segments, *, band=DEFAULT_BAND, lines: int = 4000, coherence="isotropic",
          solver: str = "auto", policy: str = "warn") -> Route:
    """Harvested energy, mean power and comfort and road holding per segment and in total.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters).
    segments : list of RouteSegment, or a path
        The route (:func:`load_route`, or its file). A segment's ``c_s`` sets every
        suspension damper of the model (a seat's keeps its own).
    band : (low, high)
        Temporal band of the spectral segments [Hz].
    lines : int
        Nodes of the spectral grid.
    coherence : "isotropic", float or "independent"
        Coherence of the left and right tracks.
    solver : {"auto", "general"}
        The model's fast path, or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Route
        ``segments`` (one row each: mean powers [W], energies [Wh], RMS figures), ``total``,
        ``model``, ``band``, ``lines`` and ``coherence``.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    """
    m = as_model(model)
    if isinstance(segments, (str, Path)):
        segments = load_route(segments)
    segments = list(segments) if isinstance(segments, (list, tuple)) else segments
    if not isinstance(segments, list) or not segments:
        raise RegensusInputError("route: the route has no segments (see load_route)")
    if not all(isinstance(s, RouteSegment) for s in segments):
        raise RegensusInputError("route: segments must be RouteSegment objects (see "
                                 "load_route)")
    band = check_band(band)
    rows = []
    for s in segments:
        seg = m if s.c_s is None else m.replace(**{e.keys["c"]: s.c_s
                                                   for e in m.suspension_dampers()})
        if s.profile is not None:
            d = _measured(seg, s, policy)
        else:
            r = random_road(seg, None, speed=s.speed, gd0=s.gd0, waviness=s.waviness,
                            band=band, lines=lines, coherence=coherence, solver=solver,
                            policy=policy)
            d = {k: float(getattr(r, k)) for k in ROAD_KEYS}
            d["vdv"] = None
        rows.append({"name": s.name, "class": s.road_class or "measured", "gd0": s.gd0,
                     "speed": s.speed, "speed_kmh": s.speed * 3.6, "duration_s": s.duration,
                     "distance_km": s.speed * s.duration / 1000, "c_s": s.c_s, **d,
                     "energy_motor_wh": d["p_out"] * s.duration / 3600,
                     "energy_load_wh": d["p_load"] * s.duration / 3600})
    T = sum(r["duration_s"] for r in rows)

    def tmean(k):
        return sum(r[k] * r["duration_s"] for r in rows) / T

    def trms(k):
        return float(np.sqrt(sum(r[k] ** 2 * r["duration_s"] for r in rows) / T))

    total = {"duration_s": T, "distance_km": sum(r["distance_km"] for r in rows),
             "energy_motor_wh": sum(r["energy_motor_wh"] for r in rows),
             "energy_load_wh": sum(r["energy_load_wh"] for r in rows),
             "mean_p_out": tmean("p_out"), "mean_p_load": tmean("p_load"),
             "body_acc_rms": trms("body_acc_rms"), "body_acc_wk_rms": trms("body_acc_wk_rms"),
             "tire_load_rms": trms("tire_load_rms")}
    return Route({"model": m.name, "segments": rows, "total": total, "band": list(band),
                  "lines": lines, "coherence": coherence})


def _measured(model, s: RouteSegment, policy) -> dict:
    """A measured segment's row: the trip's energies as mean powers over its duration."""
    from .trip import drive

    means = drive(model, s.profile, speed=s.speed, policy=policy).means()
    return {k: means[k] for k in ROAD_KEYS + ("vdv",)}
