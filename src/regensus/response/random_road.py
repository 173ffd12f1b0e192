"""Random roads (ISO 8608) solved exactly in the frequency domain, and energy over a route.

The paper (Sec. 3.1) sets random excitation aside because ``c_t`` depends on frequency. In the
frequency domain that is no obstacle (reading 7 of docs/model.md): each spectral line has its own
``c_t(f)``, and the mean response to a stationary random road is an integral over the road's
PSD of the harmonic response per unit amplitude.

Road: ISO 8608 displacement PSD ``G_d(n) = G_d(n0) (n / n0)^-w``, ``n0 = 0.1`` cycles/m,
``w = 2``; class A has ``G_d(n0) = 16e-6 m^3`` and each class up to H four times the one before
(the geometric mean of the class). At speed ``v`` the temporal one-sided PSD of ``z_g`` is
``G_z(f) = G_d(f / v) / v`` [m^2/Hz].

For a harmonic of amplitude ``Z``, mean powers scale with ``Z^2`` and RMS values with ``Z``; a
band ``df`` of the PSD carries ``Z^2 / 2 = G_z df``. Hence
``P = integral 2 G_z(f) P_1(f) df`` and ``RMS^2 = integral G_z(f) RMS_1(f)^2 2 df`` with
``P_1``, ``RMS_1`` the response to a unit-amplitude sine (trapezoidal rule on ``lines`` points,
geometric spacing). The default band is 0.5-15 Hz: where the tire law was fitted (outside it
``c_t`` is extrapolated, diverging as ``f -> 0``) and the band of the paper's study; a wider band
is the user's choice, under the tire-law policy.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from ..io.fileio import read_toml
from ..io.labelled import Labelled
from ..io.limits import (
    GD0,
    MAX_LINES,
    MAX_ROUTE_SEGMENTS,
    WAVINESS,
    check_count,
    check_range,
    toml_number,
)
from ..model.closed_form import closed_form
from ..model.params import Params

# the road's own definitions, also reachable here as in earlier releases
from ..roads.iso8608 import (  # noqa: F401
    CLASSES,
    DEFAULT_BAND,
    N0,
    Realisation,
    check_band,
    check_speed,
    class_gd0,
    realise,
    road_psd,
)
from .iso2631 import wk_weighting  # noqa: F401

__all__ = [
    "class_gd0",
    "road_psd",
    "wk_weighting",
    "spectral_grid",
    "unit_spectra",
    "random_road_response",
    "RandomRoadResponse",
    "speed_map",
    "damper_map",
    "map_columns",
    "zuo_zhang_power",
    "realise",
    "Realisation",
    "load_route",
    "RouteSegment",
    "route_energy",
    "route_energy_model",
    "Route",
    "ROUTE_UNITS",
]


@dataclass(repr=False)
class RandomRoadResponse(Labelled):
    """Stationary response to a random road; fields broadcast over speed, class and design."""

    p_cs: np.ndarray  #: mean damper power [W]
    p_ct: np.ndarray  #: mean tire damping power [W]
    p_out: np.ndarray  #: mean motor (mechanical) power [W]
    p_in: np.ndarray  #: mean power from the road [W]
    p_load: np.ndarray  #: mean power to the load R_L [W]
    eta: np.ndarray  #: P_out / (P_cs + P_ct + P_out) [1]
    body_acc_rms: np.ndarray  #: [m/s^2]
    body_acc_wk_rms: np.ndarray  #: W_k-weighted (ISO 2631-1) [m/s^2]
    tire_load_rms: np.ndarray  #: [N]
    tire_load_ratio: np.ndarray  #: RMS tire dynamic load / static wheel load (m_s + m_t) g [1]
    stroke_rms: np.ndarray  #: [m]
    tire_force_rms: np.ndarray  #: RMS dynamic tire force, spring and damping [N]
    #: probability that the dynamic tire force reaches the static wheel load, the wheel leaving
    #: the road: ``P(F <= -W) = erfc(W / (sqrt(2) F_rms)) / 2`` for the Gaussian force [1]
    lift_off_probability: np.ndarray
    speed: np.ndarray  #: [m/s]
    gd0: np.ndarray  #: [m^3]
    waviness: float
    band: tuple
    lines: int
    c_s: Any = None  #: the dampers evaluated at once, the leading axis [N·s/m]; None: the set's

    KEYS = ("p_cs", "p_ct", "p_out", "p_in", "p_load", "eta", "body_acc_rms",
            "body_acc_wk_rms", "tire_load_rms", "tire_load_ratio", "stroke_rms",
            "tire_force_rms", "lift_off_probability")
    UNITS = {"p_cs": "W", "p_ct": "W", "p_out": "W", "p_in": "W", "p_load": "W", "eta": "1",
             "body_acc_rms": "m/s^2", "body_acc_wk_rms": "m/s^2", "tire_load_rms": "N",
             "tire_load_ratio": "1", "stroke_rms": "m", "tire_force_rms": "N",
             "lift_off_probability": "1", "speed": "m/s", "gd0": "m^3", "band": "Hz"}

    LONG_NAMES = {
        "p_cs": "mean power of the hydraulic damper", "p_ct": "mean power of the tire damping",
        "p_out": "mean mechanical power of the motor", "p_in": "mean power from the road",
        "p_load": "mean power to the load R_L",
        "eta": "energy efficiency P_out / (P_cs + P_ct + P_out)",
        "body_acc_rms": "RMS body acceleration",
        "body_acc_wk_rms": "W_k-weighted RMS body acceleration (ISO 2631-1)",
        "tire_load_rms": "RMS tire dynamic load",
        "tire_load_ratio": "RMS tire dynamic load over the static wheel load",
        "stroke_rms": "RMS suspension stroke", "tire_force_rms": "RMS dynamic tire force",
        "lift_off_probability": "probability that the wheel leaves the road"}

    def to_xarray(self):
        """The response as an ``xarray.Dataset``, its axes named ``c_s`` (dampers evaluated at
        once), ``speed`` and ``gd0`` where they vary.

        Returns
        -------
        xarray.Dataset
            Units and long names in each variable's ``attrs``; waviness, band and spectral
            lines in the dataset's ``attrs``.
        """
        from ..io.labelled import broadcast_axes, dataset, var

        shape = np.broadcast_shapes(*(np.shape(getattr(self, k)) for k in self.KEYS))
        inputs = {}
        lead = len(shape) - np.broadcast(self.speed, self.gd0).ndim
        if self.c_s is not None and lead:
            cs = np.asarray(self.c_s)
            inputs["c_s"] = (cs.reshape(cs.shape + (1,) * (len(shape) - cs.ndim)), "N·s/m",
                             "hydraulic damper coefficient")
        inputs["speed"] = (self.speed, "m/s", "vehicle speed")
        inputs["gd0"] = (self.gd0, "m^3", "road roughness G_d(n0) (ISO 8608)")
        dims, coords = broadcast_axes(shape, inputs)
        variables = {k: var(dims, np.broadcast_to(getattr(self, k), shape), self.UNITS[k],
                            self.LONG_NAMES[k]) for k in self.KEYS}
        return dataset(variables, coords, {
            "title": "regensus random-road response of the quarter car (ISO 8608)",
            "waviness": self.waviness, "band_Hz": list(self.band), "lines": self.lines})

    def headline(self) -> dict:
        return {"speed": (np.asarray(self.speed), "m/s"), "gd0": (np.asarray(self.gd0), "m^3"),
                "p_out": (np.asarray(self.p_out), "W"), "eta": (np.asarray(self.eta), "1"),
                "body_acc_wk_rms": (np.asarray(self.body_acc_wk_rms), "m/s^2")}

    def to_dict(self) -> dict:
        out = {}
        for k in self.KEYS + ("speed", "gd0"):
            v = np.asarray(getattr(self, k))
            out[k] = v.item() if v.ndim == 0 else v.tolist()
        out.update(waviness=self.waviness, band=list(self.band), lines=self.lines)
        out["units"] = dict(self.UNITS)
        return out


#: Gauss-Legendre nodes per panel of the spectral grid
GL_NODES = 4
#: growth of the refined panels away from a mode, as a power of 2
REFINE_STEP = 0.5
#: a mode is refined when its half-power width ``2 zeta f_n`` is below this many base panels
REFINE_BELOW_PANELS = 64


def spectral_grid(band=DEFAULT_BAND, lines: int = 10000, mode_frequency=(), mode_damping=()):
    """Nodes [Hz] and weights [Hz] of the spectral integration over ``band``.

    Composite Gauss-Legendre (:data:`GL_NODES` nodes a panel) on ``lines / GL_NODES`` panels
    spaced geometrically, plus, around each lightly damped mode (natural frequency ``f_n``,
    damping ratio ``zeta``), panel edges at ``f_n +- zeta f_n 2^(k/2)`` from a sixteenth of the
    half-power half-width up to the base spacing: a resonance of any sharpness is resolved by the
    same number of panels, so the integral keeps its accuracy as ``zeta -> 0``.

    Parameters
    ----------
    band : (low, high)
        Temporal frequency band [Hz].
    lines : int
        Nodes of the base grid (rounded to whole panels).
    mode_frequency, mode_damping : array_like
        Natural frequencies [Hz] and damping ratios [1] of the modes to resolve.

    Returns
    -------
    (f, weights) : arrays
        ``integral g df ~ sum(weights * g(f))``.

    References
    ----------
    .. [1] P. J. Davis and P. Rabinowitz, Methods of Numerical Integration, 2nd ed., Academic
       Press (1984): composite Gauss-Legendre rules.
    """
    lo, hi = check_band(band)
    lines = check_count(lines, "lines", 10, MAX_LINES)
    panels = max(lines // GL_NODES, 2)
    edges = [np.geomspace(lo, hi, panels + 1)]
    ratio = (hi / lo) ** (1.0 / panels) - 1.0  # base panel width / frequency
    for fn, z in zip(np.ravel(mode_frequency), np.ravel(mode_damping)):
        if not (lo < fn < hi) or not np.isfinite(z) or 2 * z >= REFINE_BELOW_PANELS * ratio:
            continue
        half = max(z, 1e-15) * fn
        top = np.log2(max(ratio * fn / half, 1.0)) + 1.0
        d = half * 2.0 ** np.arange(-4.0, top + REFINE_STEP, REFINE_STEP)
        edges.append(np.concatenate([[fn], fn - d, fn + d]))
    e = np.unique(np.clip(np.concatenate(edges), lo, hi))
    e = e[np.concatenate([[True], np.diff(e) > 1e-14 * e[1:]])]
    x, w = np.polynomial.legendre.leggauss(GL_NODES)
    mid, half = 0.5 * (e[1:] + e[:-1]), 0.5 * np.diff(e)
    f = (mid[:, None] + half[:, None] * x).ravel()
    weights = (half[:, None] * w).ravel()
    return f, weights


def unit_spectra(params: Params, band=DEFAULT_BAND, lines: int = 10000, policy="warn",
                 c_s=None, frequency=None):
    """Per-unit-amplitude responses on the frequency grid: the integrands before the PSD.

    Returns ``(f, weights, spectra)``: quadrature weights [Hz] and a dict of arrays whose last
    axis is frequency (others broadcast from ``c_s``). Without ``frequency`` the grid is
    :func:`spectral_grid`, refined around the model's modes (``timedomain.modes``); with it,
    the given grid and trapezoid weights.

    Parameters
    ----------
    params : Params
        Scalar set.
    band : (low, high)
        Temporal band [Hz].
    lines : int
        Nodes of the spectral grid.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    c_s : array_like, optional
        Dampers [N·s/m] evaluated at once (a leading axis).
    frequency : array_like, optional
        A grid of one's own [Hz] instead of :func:`spectral_grid`.

    Returns
    -------
    f : numpy.ndarray
        Frequencies [Hz].
    weights : numpy.ndarray
        Quadrature weights [Hz].
    spectra : dict
        Per-unit-amplitude squared responses and powers, frequency on the last axis.

    References
    ----------
    .. [1] D. E. Newland, An Introduction to Random Vibrations, Spectral and Wavelet
       Analysis, 3rd ed., Longman (1993), ch. 7.
    """
    from .timedomain import modes

    p = params
    if frequency is None:
        fn, zeta = modes(p, c_s, policy="clamp")
        f, wts = spectral_grid(band, lines, fn, zeta)
    else:
        f = np.asarray(frequency, dtype=float)
        wts = np.zeros_like(f)
        d = np.diff(f)
        wts[:-1] += d / 2
        wts[1:] += d / 2
    cs = p.c_s if c_s is None else np.asarray(c_s, dtype=float)[..., None]
    ct = p.tire_damping(f, policy=policy)
    out = closed_form(p.m_s, p.m_t, p.k_s, p.k_t, cs, p.c_eq, ct, 2 * np.pi * f, 1.0)
    eta, p_cs, p_ct, p_out, p_in, body, tire, force, stroke = out
    wk = wk_weighting(f)
    spectra = {"p_cs": p_cs, "p_ct": p_ct, "p_out": p_out, "p_in": p_in,
               "body_acc_sq": body ** 2 / 2, "body_acc_wk_sq": (body * wk) ** 2 / 2,
               "tire_load_sq": tire ** 2 / 2, "tire_force_sq": force ** 2 / 2,
               "stroke_sq": stroke ** 2 / 2}
    return f, wts, spectra


def random_road_response(params: Params, road_class: str | None = "C", speed=20.0,
                         band=DEFAULT_BAND, lines: int = 10000, gd0=None, waviness=2.0,
                         policy="warn", c_s=None) -> RandomRoadResponse:
    """Mean powers, ``eta`` and RMS comfort / road-holding figures on an ISO 8608 road.

    Parameters
    ----------
    params : Params
        Scalar set.
    road_class : str or None
        ISO 8608 class A-H (ignored when ``gd0`` is given).
    speed : numeric
        Vehicle speed [m/s]; an array broadcasts.
    band : (low, high)
        Temporal frequency band of the integration [Hz].
    lines : int
        Spectral lines (geometric grid).
    gd0 : numeric, optional
        ``G_d(n0)`` [m^3], instead of a class; an array broadcasts.
    waviness : float
        ISO 8608 exponent ``w`` [1].
    c_s : array, optional
        Dampers [N·s/m] to evaluate at once (a new leading axis of the result).

    Returns
    -------
    RandomRoadResponse
        Mean powers [W], ``eta`` [1], RMS and ``W_k``-weighted body acceleration [m/s^2], RMS
        tire load [N] and its ratio to the static load, RMS stroke [m] and the lift-off
        probability, broadcast over ``c_s``, speed and ``G_d(n0)``.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    .. [2] ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to
       whole-body vibration - Part 1, Annex A (``W_k``).
    .. [3] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    """
    p = params
    waviness = float(check_range(waviness, "waviness w", "1", WAVINESS))
    g0 = (np.asarray(class_gd0(road_class)) if gd0 is None
          else check_range(gd0, "G_d(n0)", "m^3", GD0))
    v = check_speed(speed)
    if c_s is not None:
        from ..model.params import _check

        _check("c_s", c_s)
    f, wts, spec = unit_spectra(p, band, lines, policy, c_s)
    # G_z(f) = G_d0 n0^w v^(w-1) f^-w: separable into a road factor and a spectral shape
    shape = f ** (-waviness) * wts
    factor = g0 * N0 ** waviness * v ** (waviness - 1)
    integ = {k: np.sum(s * shape, axis=-1) for k, s in spec.items()}

    def scaled(key, power=1.0):
        return (2 * np.multiply.outer(integ[key], factor)) ** power

    p_cs, p_ct, p_out, p_in = (scaled(k) for k in ("p_cs", "p_ct", "p_out", "p_in"))
    tire_rms = scaled("tire_load_sq", 0.5)
    force_rms = scaled("tire_force_sq", 0.5)
    from scipy.special import erfc

    lift = 0.5 * erfc(p.static_wheel_load / (np.sqrt(2.0) * force_rms))
    return RandomRoadResponse(
        p_cs=p_cs, p_ct=p_ct, p_out=p_out, p_in=p_in,
        p_load=p_out * p.electric_share * p.load_share,
        eta=p_out / (p_cs + p_ct + p_out), body_acc_rms=scaled("body_acc_sq", 0.5),
        body_acc_wk_rms=scaled("body_acc_wk_sq", 0.5), tire_load_rms=tire_rms,
        tire_load_ratio=tire_rms / p.static_wheel_load, stroke_rms=scaled("stroke_sq", 0.5),
        tire_force_rms=force_rms, lift_off_probability=lift,
        speed=v, gd0=g0, waviness=float(waviness), band=tuple(check_band(band)),
        lines=int(lines), c_s=None if c_s is None else np.asarray(c_s, float))


def speed_map(params: Params, classes="ABCDE", speed=None, band=DEFAULT_BAND,
              policy="warn") -> dict:
    """Responses for each class (rows) at each speed (columns); default 10-130 km/h.

    Parameters
    ----------
    params : Params
        Scalar set.
    classes : str or sequence of str
        ISO 8608 classes, one row each.
    speed : array_like, optional
        Speeds [m/s]; default 10 to 130 km/h.
    band : (low, high)
        Temporal band [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    dict
        ``classes``, ``speed`` [m/s] and ``response`` (a :class:`RandomRoadResponse` of shape
        (classes, speeds)).

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    """
    v = np.linspace(10 / 3.6, 130 / 3.6, 40) if speed is None else check_speed(speed)
    gd0 = np.array([class_gd0(c) for c in classes])
    r = random_road_response(params, None, v[None, :], band, gd0=gd0[:, None], policy=policy)
    return {"classes": list(classes), "speed": v, "response": r}


def damper_map(params: Params, classes="ABCDE", speed=20.0, c_s=None, band=DEFAULT_BAND,
               policy="warn") -> dict:
    """Responses for each damper (rows) and class (columns) at one speed; default 100-3000.

    Parameters
    ----------
    params : Params
        Scalar set.
    classes : str or sequence of str
        ISO 8608 classes, one column each.
    speed : float
        Speed [m/s].
    c_s : array_like, optional
        Dampers [N·s/m]; default 100 to 3000.
    band : (low, high)
        Temporal band [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    dict
        ``classes``, ``c_s`` [N·s/m], ``speed`` [m/s] and ``response`` (a
        :class:`RandomRoadResponse` of shape (dampers, classes)).

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    """
    cs = np.linspace(100.0, 3000.0, 120) if c_s is None else np.asarray(c_s, dtype=float)
    gd0 = np.array([class_gd0(c) for c in classes])
    r = random_road_response(params, None, speed, band, gd0=gd0, policy=policy, c_s=cs)
    return {"classes": list(classes), "c_s": cs, "speed": float(speed), "response": r}


def map_columns(speed_result: dict, damper_result: dict) -> tuple[dict, dict]:
    """CSV columns of :func:`speed_map` and :func:`damper_map` results.

    Parameters
    ----------
    speed_result, damper_result : dict
        Results of :func:`speed_map` and :func:`damper_map`.

    Returns
    -------
    by_speed, by_cs : dict
        CSV columns, each header with its unit.

    References
    ----------
    .. [1] ISO 8608:2016 (the classes of the rows).
    """
    cl, v, m = speed_result["classes"], speed_result["speed"], speed_result["response"]
    by_speed = {"speed [km/h]": np.tile(3.6 * v, len(cl)), "class": np.repeat(cl, v.size),
                "p_out [W]": m.p_out.ravel(), "eta [1]": np.broadcast_to(m.eta, m.p_out.shape)
                .ravel(), "body_acc_wk_rms [m/s^2]": m.body_acc_wk_rms.ravel(),
                "tire_load_rms [N]": m.tire_load_rms.ravel()}
    cl, cs, c = damper_result["classes"], damper_result["c_s"], damper_result["response"]
    by_cs = {"c_s [N·s/m]": np.repeat(cs, len(cl)), "class": np.tile(cl, cs.size),
             "eta [1]": c.eta.ravel(), "p_out [W]": c.p_out.ravel(),
             "body_acc_wk_rms [m/s^2]": c.body_acc_wk_rms.ravel()}
    return by_speed, by_cs


def zuo_zhang_power(k_t, gd0, speed, n0=N0):
    """Total mean dissipated power without tire damping, ``pi^2 k_t G_d(n0) n0^2 v`` [W].

    Zuo & Zhang, J. Vib. Acoust. 135 (2013) 011002, for ``w = 2``: independent of ``c_s``,
    ``m_s``, ``k_s`` and ``m_t``.

    Parameters
    ----------
    k_t : numeric
        Tire stiffness [N/m].
    gd0 : numeric
        ``G_d(n0)`` [m^3].
    speed : numeric
        Vehicle speed [m/s].
    n0 : float
        Reference spatial frequency [cycles/m].

    Returns
    -------
    numeric
        Mean power the road delivers [W].

    References
    ----------
    .. [1] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002.
    """
    return np.pi ** 2 * k_t * gd0 * n0 ** 2 * speed


# --- routes ------------------------------------------------------------------------------------
_SEGMENT_KEYS = {"class", "gd0", "waviness", "speed", "speed_kmh", "duration_s", "duration_h",
                 "distance_m", "distance_km", "c_s", "name", "profile"}


@dataclass
class RouteSegment:
    name: str
    gd0: float  #: [m^3]
    road_class: str | None
    waviness: float
    speed: float  #: [m/s]
    duration: float  #: [s]
    c_s: float | None  #: [N·s/m], None: the parameter set's
    profile: str | None = None  #: a measured road (.crg or .csv) driven in the time domain


def load_route(path) -> list[RouteSegment]:
    """Read a route: ``[[segment]]`` tables with ``class`` (or ``gd0``), ``speed`` [m/s] or
    ``speed_kmh``, and ``duration_s``/``duration_h`` or ``distance_m``/``distance_km``.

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
    segs = doc.get("segment")
    if set(doc) - {"segment", "name"} or not isinstance(segs, list) or not segs:
        raise RegensusInputError(f"{path}: a route is a list of [[segment]] tables")
    if len(segs) > MAX_ROUTE_SEGMENTS:
        raise RegensusInputError(f"{path}: {len(segs)} segments, more than the limit of "
                                 f"{MAX_ROUTE_SEGMENTS}")
    out = []
    units = {"gd0": "m^3", "waviness": "1", "speed": "m/s", "speed_kmh": "km/h",
             "duration_s": "s", "duration_h": "h", "distance_m": "m", "distance_km": "km",
             "c_s": "N·s/m"}
    for i, s in enumerate(segs, 1):
        where = f"{path}: segment {i}"
        if not isinstance(s, dict):
            raise RegensusInputError(f"{where}: a segment is a [[segment]] table, got {s!r}")
        for k, unit in units.items():
            if k in s:
                toml_number(s[k], f"{where}: {k}", unit)
        for k in ("class", "name", "profile"):
            if k in s and not isinstance(s[k], str):
                raise RegensusInputError(f"{where}: {k} = {s[k]!r} must be text")
        if "profile" in s:
            out.append(_measured_segment(s, where, Path(path).parent, i))
            continue
        bad = sorted(set(s) - _SEGMENT_KEYS)
        if bad:
            raise RegensusInputError(f"{where}: unknown key {bad[0]!r}; valid: "
                                     f"{', '.join(sorted(_SEGMENT_KEYS))}")
        try:
            if ("class" in s) == ("gd0" in s):
                raise RegensusInputError("give one of class (A-H) or gd0 [m^3]")
            gd0 = class_gd0(s["class"]) if "class" in s else float(s["gd0"])
            v, cs = _speed_and_damper(s)
            given = [k for k in ("duration_s", "duration_h", "distance_m", "distance_km")
                     if k in s]
            if len(given) != 1:
                raise RegensusInputError(
                    "give one of duration_s, duration_h, distance_m, distance_km")
            k = given[0]
            x = float(s[k])
            if not (np.isfinite(x) and x > 0):
                raise RegensusInputError(f"{k} = {x:g} must be > 0")
            T = {"duration_s": x, "duration_h": 3600 * x, "distance_m": x / v,
                 "distance_km": 1000 * x / v}[k]
            check_range(gd0, "gd0", "m^3", GD0)
            wav = float(check_range(s.get("waviness", 2.0), "waviness", "1", WAVINESS))
            check_range(T, "duration", "s", (1e-6, 1e9))
        except (TypeError, ValueError) as exc:
            raise RegensusInputError(f"{where}: {exc}") from None
        out.append(RouteSegment(str(s.get("name", f"segment {i}")), gd0, s.get("class"),
                                wav, v, T, cs))
    return out


def _speed_and_damper(s):
    """A route segment's speed [m/s] (``speed`` or ``speed_kmh``) and its damper [N·s/m] or
    None, checked."""
    if ("speed" in s) == ("speed_kmh" in s):
        raise RegensusInputError("give one of speed [m/s] or speed_kmh [km/h]")
    v = float(s["speed"]) if "speed" in s else float(s["speed_kmh"]) / 3.6
    check_speed(v)
    cs = float(s["c_s"]) if "c_s" in s else None
    if cs is not None:
        from ..model.params import _check

        _check("c_s", cs)
    return v, cs


def _measured_segment(s, where, folder, i) -> RouteSegment:
    """A route segment on a measured road: ``profile`` (relative to the route file) and a
    speed; its length is the profile's."""
    from ..roads.profiles import load_profile

    extra = sorted(set(s) & {"class", "gd0", "waviness", "duration_s", "duration_h",
                             "distance_m", "distance_km"})
    if extra:
        raise RegensusInputError(f"{where}: {extra[0]} does not go with profile: a measured "
                                 "segment's road and length are its profile's")
    try:
        v, cs = _speed_and_damper(s)
    except (TypeError, ValueError) as exc:
        raise RegensusInputError(f"{where}: {exc}") from None
    file = Path(s["profile"])
    file = file if file.is_absolute() else folder / file
    prof = load_profile(file)  # read once here: a bad file is refused before any work
    return RouteSegment(str(s.get("name", f"segment {i}")), float("nan"), None, float("nan"),
                        v, prof.length / v, cs, str(file))


def _measured_row(model, s: RouteSegment, policy) -> dict:
    """A measured segment's row: the trip's energies as mean powers over its duration."""
    from ..roads.profiles import load_profile
    from .trip import drive

    trip = drive(model, load_profile(s.profile), speed=s.speed, policy=policy)
    sm = trip.summary()
    T = sm["duration"]
    e = trip.energy
    kinds = {el.name: el.kind for el in model.elements}

    def total(kind):
        return sum(v for k, v in e.items() if kinds.get(k) == kind)

    e_motor, e_damper, e_tire = total("motor"), total("damper"), total("tire")
    p_load = sum(e[k] * float(share) for k, share in model.load_shares().items()) / T
    tire_rms = max(float(np.sqrt(np.mean(x ** 2))) for x in trip.tire_load.values())
    off = max(t["lift_off_time"] for t in sm["tires"].values()) / T
    return {"p_cs": e_damper / T, "p_ct": e_tire / T, "p_out": e_motor / T,
            "p_in": e["e_in"] / T, "p_load": p_load,
            "eta": e_motor / (e_motor + e_damper + e_tire),
            "body_acc_rms": sm["comfort_rms"], "body_acc_wk_rms": sm["comfort_wk_rms"],
            "tire_load_rms": tire_rms,
            "tire_load_ratio": tire_rms / min(sm["tires"][t]["static_load"] for t in sm["tires"]),
            "stroke_rms": max(float(np.sqrt(np.mean(x ** 2))) for x in trip.stroke.values()),
            "tire_force_rms": max(float(np.sqrt(np.mean(x ** 2)))
                                  for x in trip.tire_force.values()),
            "lift_off_probability": off, "vdv": sm["vdv"]}


#: units of a route row (CSV headers carry them)
ROUTE_UNITS = {**RandomRoadResponse.UNITS, "name": "", "class": "", "speed_kmh": "km/h",
               "duration_s": "s", "distance_km": "km", "c_s": "N·s/m", "energy_motor_wh": "Wh",
               "energy_load_wh": "Wh"}


class Route(Labelled, dict):
    """A route's result: ``segments`` (one dict per segment), ``total``, ``band``, ``lines``
    (and ``model``, ``coherence`` for a vehicle model). A dict, as the JSON output is, with the
    labelled views of every result."""

    ROWS = ("segment",)

    def to_dict(self) -> dict:
        """The plain dict (JSON-ready)."""
        return dict(self)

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
            values = np.array([np.nan if r[k] is None else r[k] for r in rows], dtype=float)
            variables[k] = var(("segment",), values, ROUTE_UNITS.get(k, ""), k)
        return dataset(variables, coords, {
            "title": "regensus route energy (ISO 8608 segments)",
            "model": self.get("model", "quarter"), "band_Hz": self["band"],
            "lines": self["lines"], "total": self["total"]})

    def headline(self) -> dict:
        t = self["total"]
        return {"segments": (len(self["segments"]), ""),
                "duration": (float(t["duration_s"]), "s"),
                "energy_motor": (float(t["energy_motor_wh"]), "Wh"),
                "energy_load": (float(t["energy_load_wh"]), "Wh")}


def route_energy(params: Params, segments: list[RouteSegment], band=DEFAULT_BAND,
                 lines: int = 4000, policy="warn") -> Route:
    """Harvested energy, mean power and comfort / road holding per segment and in total.

    Parameters
    ----------
    params : Params
        Scalar set.
    segments : list of RouteSegment
        The route (:func:`load_route`).
    band : (low, high)
        Temporal band [Hz].
    lines : int
        Nodes of the spectral grid.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Route
        ``segments`` (one dict each: mean powers [W], energies [Wh], RMS figures), ``total``,
        ``band`` and ``lines``.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    """
    segments = list(segments)
    if not segments:
        raise RegensusInputError("route_energy: the route has no segments")
    if not all(isinstance(s, RouteSegment) for s in segments):
        raise RegensusInputError("route_energy: segments must be RouteSegment objects "
                                 "(see load_route)")
    rows = []
    for s in segments:
        p = params if s.c_s is None else params.replace(c_s=s.c_s)
        if s.profile is not None:
            from ..model import model as vehicle

            d = _measured_row(vehicle("quarter", params=p), s, policy)
        else:
            r = random_road_response(p, None, s.speed, band, lines, s.gd0, s.waviness, policy)
            d = r.to_dict()
        rows.append({"name": s.name, "class": s.road_class or "measured", "gd0": s.gd0,
                     "speed": s.speed,
                     "speed_kmh": s.speed * 3.6, "duration_s": s.duration,
                     "distance_km": s.speed * s.duration / 1000, "c_s": float(p.c_s),
                     **{k: d[k] for k in RandomRoadResponse.KEYS},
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
    return Route({"segments": rows, "total": total, "band": list(check_band(band)),
                  "lines": lines})



def route_energy_model(model, segments: list[RouteSegment], band=DEFAULT_BAND,
                       lines: int = 4000, coherence="isotropic", policy="warn") -> Route:
    """A route of ISO 8608 segments through any vehicle model (:mod:`regensus.model`).

    Per segment and in total: the motors' mean power and energy, the energy that reaches the
    motors' loads (each motor's mechanical power times its electric share ``k_e / k_f`` and its
    load share ``R_L / (R_m + R_L)``), ``eta``, the W_k-weighted comfort acceleration, the worst
    tire's RMS load and lift-off probability. A segment's ``c_s`` is the quarter car's: with
    another model it is refused (set the model's dampers instead).

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    segments : list of RouteSegment
        The route (:func:`load_route`); no segment may set ``c_s``.
    band : (low, high)
        Temporal band [Hz].
    lines : int
        Nodes of the spectral grid.
    coherence : "isotropic", float or "independent"
        Coherence of the left and right tracks.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    Route
        Per segment and in total, as :func:`route_energy`, plus ``model`` and ``coherence``.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    .. [2] K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface
       modelling", J. Sound Vib. 57 (1978) 89-100.
    """
    from ..model import random_road_general

    segments = list(segments)
    if not segments:
        raise RegensusInputError("route: the route has no segments")
    rows = []
    for s in segments:
        if s.c_s is not None:
            raise RegensusInputError(f"route segment {s.name!r}: c_s is the quarter car's "
                                     f"damper; the {model.name} model's are set by --set")
        if s.profile is not None:
            d = _measured_row(model, s, policy)
            rows.append({"name": s.name, "class": "measured", "gd0": s.gd0, "speed": s.speed,
                         "speed_kmh": s.speed * 3.6, "duration_s": s.duration,
                         "distance_km": s.speed * s.duration / 1000, "p_out": d["p_out"],
                         "p_load": d["p_load"], "eta": d["eta"],
                         "body_acc_wk_rms": d["body_acc_wk_rms"],
                         "tire_load_rms": d["tire_load_rms"],
                         "lift_off_probability": d["lift_off_probability"],
                         "energy_motor_wh": d["p_out"] * s.duration / 3600,
                         "energy_load_wh": d["p_load"] * s.duration / 3600})
            continue
        r = random_road_general(model, None, s.speed, band, lines, s.gd0, s.waviness,
                                coherence, policy)
        p_load = sum(r.power[k] * share for k, share in model.load_shares().items())
        rows.append({"name": s.name, "class": s.road_class, "gd0": s.gd0, "speed": s.speed,
                     "speed_kmh": s.speed * 3.6, "duration_s": s.duration,
                     "distance_km": s.speed * s.duration / 1000, "p_out": r.p_motor,
                     "p_load": float(p_load), "eta": r.eta,
                     "body_acc_wk_rms": r.comfort_wk_rms,
                     "tire_load_rms": max(r.tire_load_rms.values()),
                     "lift_off_probability": max(r.lift_off_probability.values()),
                     "energy_motor_wh": r.p_motor * s.duration / 3600,
                     "energy_load_wh": float(p_load) * s.duration / 3600})
    T = sum(r["duration_s"] for r in rows)
    total = {"duration_s": T, "distance_km": sum(r["distance_km"] for r in rows),
             "energy_motor_wh": sum(r["energy_motor_wh"] for r in rows),
             "energy_load_wh": sum(r["energy_load_wh"] for r in rows),
             "mean_p_out": sum(r["p_out"] * r["duration_s"] for r in rows) / T,
             "mean_p_load": sum(r["p_load"] * r["duration_s"] for r in rows) / T,
             "body_acc_wk_rms": float(np.sqrt(sum(r["body_acc_wk_rms"] ** 2 * r["duration_s"]
                                                  for r in rows) / T)),
             "tire_load_rms": float(np.sqrt(sum(r["tire_load_rms"] ** 2 * r["duration_s"]
                                                for r in rows) / T))}
    return Route({"model": model.name, "segments": rows, "total": total,
                  "band": list(check_band(band)), "lines": lines, "coherence": coherence})
