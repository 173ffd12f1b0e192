"""What a design is judged under: a harmonic road (a frequency, or a band whose terms are
averaged), an ISO 8608 road at a speed, a measured profile at a speed or along a speed trace (a
trip; its periodic steady state, line by line: :mod:`regensus.response.periodic`), or a route
of such roads, each segment weighted by its duration. :func:`excitation` reads it from a design
verb's second argument."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import (
    AMPLITUDE,
    GD0,
    MAX_OPTIMIZE_FREQUENCIES,
    check_budget,
    check_range,
    check_scalar,
)
from ..model.tire import check_frequency
from ..roads.profiles import RoadProfile

__all__ = ["Excitation", "excitation", "is_profile", "is_route"]


@dataclass(frozen=True)
class Excitation:
    """What a design is judged under: a harmonic road (``frequency``, a band's terms averaged),
    an ISO 8608 road (``road_class`` or ``gd0``) at a ``speed``, a measured ``profile``'s
    lines at a ``speed`` or along a speed trace (a trip: ``speed`` None), or a route's
    ``segments``, each one of those with its duration."""

    kind: str  #: "harmonic", "random road", "profile" or "route"
    frequency: np.ndarray | None = None  #: [Hz]
    amplitude: np.ndarray | None = None  #: [m]
    speed: float | None = None  #: [m/s]
    road_class: str | None = None
    gd0: float | None = None  #: [m^3]
    lines: int = 2000
    #: the measured road's or trip's lines (regensus.response.periodic)
    profile: object = None
    waviness: float = 2.0  #: ISO 8608 exponent of a random road [1]
    #: a route's segments: (name, duration [s], Excitation) each
    segments: tuple = ()

    def describe(self) -> str:
        if self.kind == "route":
            T = sum(d for _, d, _ in self.segments)
            return f"route of {len(self.segments)} segments ({T / 60:.4g} min)"
        if self.kind == "profile":
            return self.profile.describe()
        if self.kind == "harmonic":
            f = self.frequency
            band = f"{f[0]:g} Hz" if f.size == 1 else f"{f.min():g}-{f.max():g} Hz ({f.size})"
            return f"harmonic road at {band}" + (f", {self.speed:g} m/s" if self.speed else "")
        road = f"class {self.road_class}" if self.road_class else f"G_d(n0) {self.gd0:g} m^3"
        return f"ISO 8608 road, {road}, at {self.speed:g} m/s"

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "speed": self.speed}
        if self.kind == "route":
            out["segments"] = [{"name": n, "duration_s": d, **e.to_dict()}
                               for n, d, e in self.segments]
        elif self.kind == "profile":
            out.update(self.profile.to_dict())
        elif self.kind == "harmonic":
            out.update(frequency=self.frequency.tolist(), amplitude=self.amplitude.tolist())
        else:
            out.update(road_class=self.road_class, gd0=self.gd0, waviness=self.waviness,
                       lines=self.lines)
        return out


def is_profile(excite) -> bool:
    """True for a measured road: a ``RoadProfile``, or a path or file name other than a route's
    ``.toml`` (a string is a file when it ends ``.crg`` or ``.csv``, else an ISO 8608 class)."""
    if isinstance(excite, os.PathLike):
        return not str(excite).lower().endswith(".toml")
    return isinstance(excite, RoadProfile) or (
        isinstance(excite, str) and excite.lower().endswith((".crg", ".csv")))


def is_route(excite) -> bool:
    """True for a route: a list of ``RouteSegment``, or a file name ending ``.toml``."""
    from ..response.route import RouteSegment

    if isinstance(excite, (str, os.PathLike)):
        return str(excite).lower().endswith(".toml")
    return isinstance(excite, (list, tuple)) and bool(excite) and all(
        isinstance(s, RouteSegment) for s in excite)


def _route(excite, lines: int) -> Excitation:
    """A route's segments as excitations, each with its duration."""
    from ..response.route import load_route

    segments = load_route(excite) if isinstance(excite, (str, os.PathLike)) else list(excite)
    parts = []
    for s in segments:
        if s.c_s is not None:
            raise RegensusInputError(
                f"route segment {s.name!r} sets c_s = {s.c_s:g} N·s/m: a design is judged on "
                "every segment with its own dampers; take c_s out of the segment")
        e = (excitation(s.profile, speed=s.speed) if s.profile is not None else
             Excitation("random road", speed=s.speed, road_class=s.road_class, gd0=s.gd0,
                        lines=int(lines), waviness=s.waviness))
        parts.append((s.name, float(s.duration), e))
    return Excitation("route", segments=tuple(parts), lines=int(lines))


def excitation(excite, *, amplitude=0.015, speed=None, speed_trace=None, gd0=None,
               lines: int = 2000) -> Excitation:
    """The excitation of a design verb from its second argument: a frequency or band [Hz]
    (harmonic, at ``amplitude`` [m]), an ISO 8608 class ``"A"``-``"H"`` (or None with
    ``gd0`` [m^3]) at ``speed`` [m/s], a measured profile (a ``RoadProfile``, or its OpenCRG
    or CSV file) at ``speed``, a route (its segments, or its TOML file: each segment at its own
    speed, weighted by its duration), or an :class:`Excitation` as it is.

    Parameters
    ----------
    excite : float, array, str, None, RoadProfile, list of RouteSegment, path or Excitation
        The road: a string is an ISO class, or a file when it ends ``.crg``, ``.csv`` (a
        profile) or ``.toml`` (a route).
    amplitude : float or array
        Road amplitude of a harmonic road [m], broadcast with the frequencies.
    speed : float, optional
        Vehicle speed [m/s]: the wheels' delays on a harmonic road (half and full cars), the
        speed on an ISO road or a measured profile (one of it and ``speed_trace`` required
        there).
    speed_trace : str, path-like or (time, speed), optional
        A measured profile driven along this trace of times [s] and speeds [m/s], or its
        file (:func:`regensus.response.trip_road.load_speed_trace`), instead of at one speed:
        a trip, judged by its periodic steady state in time
        (:func:`regensus.response.periodic.trip_lines`).
    gd0 : float, optional
        ``G_d(n0)`` [m^3] of an ISO road instead of its class.
    lines : int
        Spectral lines of an ISO road.

    Returns
    -------
    Excitation
    """
    from ..io.limits import SPEED

    if isinstance(excite, Excitation):
        return excite
    from ..io.limits import MAX_LINES, check_count

    lines = check_count(lines, "lines", 10, MAX_LINES)
    check_budget(np.size(amplitude), MAX_OPTIMIZE_FREQUENCIES, "amplitudes of a design's band")
    Z = check_range(amplitude, "amplitude", "m", AMPLITUDE)  # checked whatever the road
    if gd0 is not None and excite is not None:
        raise RegensusInputError("gd0 [m^3] is an ISO road's level: give it with no "
                                 "excitation (None) instead of a road or frequency")
    if speed_trace is not None:
        if not is_profile(excite):
            raise RegensusInputError("a speed trace drives a measured profile (a RoadProfile, "
                                     "or its .crg or .csv file): give the profile")
        if speed is not None:
            raise RegensusInputError("give a speed [m/s] or a speed trace, not both")
        from ..response.periodic import trip_lines

        return Excitation("profile", profile=trip_lines(excite, speed_trace))
    if is_route(excite):
        if speed is not None:
            raise RegensusInputError("a route sets each segment's speed: give no speed")
        return _route(excite, lines)
    v = None if speed is None else check_scalar(speed, "speed", "m/s", SPEED)
    if is_profile(excite):
        from ..response.periodic import profile_lines

        if v is None:
            raise RegensusInputError("a design on a measured road needs the speed [m/s] "
                                     "(--speed) or a speed trace (--speed-trace)")
        return Excitation("profile", speed=v, profile=profile_lines(excite, v))
    if isinstance(excite, str) or (excite is None and gd0 is not None):
        from ..roads.iso8608 import class_gd0

        if v is None:
            raise RegensusInputError("a design on an ISO 8608 road needs the speed [m/s] "
                                     "(--speed)")
        g = class_gd0(excite) if gd0 is None else check_scalar(gd0, "gd0", "m^3", GD0)
        return Excitation("random road", speed=v, road_class=None if gd0 is not None
                          else str(excite).upper(), gd0=g, lines=int(lines))
    if excite is None:
        raise RegensusInputError("give the excitation: a frequency [Hz] or band, or an ISO "
                                 "8608 class (A-H) with a speed")
    f = np.atleast_1d(check_frequency(excite)).ravel()
    if f.size == 0:
        raise RegensusInputError("no frequency given [Hz]")
    check_budget(f.size, MAX_OPTIMIZE_FREQUENCIES, "frequencies of a design's band")
    try:
        Z = np.broadcast_to(Z, f.shape).astype(float)
    except ValueError:
        raise RegensusInputError(f"amplitude of shape {np.shape(Z)} does not match the "
                                 f"{f.size} frequencies") from None
    return Excitation("harmonic", frequency=f, amplitude=Z, speed=v)
