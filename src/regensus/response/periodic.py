"""A measured road profile driven at a constant speed, through any model, line by line: the
periodic steady state, exact.

Over its ``N`` samples ``dx`` apart, each track of the profile is a Fourier series of period
``L = N dx`` (its last sample followed by its first), lines at the spatial frequencies ``k / L``
that the vehicle meets at ``f_k = k v / L`` [Hz]. Each wheel follows the
track nearest its lateral position (as in :func:`regensus.response.trip.drive`), after its delay
behind the front wheels. The model is linear, so every coordinate, element rate and force is
the sum of the lines' steady responses, each line with the tire damping of its own frequency
(:func:`regensus.model.solve.transfer`), and every mean power and mean square is the sum of the
lines' (Parseval): exact for the profile driven over and over, with no time step. The peaks are
the maxima of that periodic history, synthesised by an inverse FFT at no fewer than
``PEAK_SAMPLES`` samples per period of its top line, which reads a peak low by at most
``1 - cos(pi / PEAK_SAMPLES)`` (0.3 %).

Before the series is taken, each track's grade, the line through its first and last heights, is
taken off, so that the profile repeats without a step (a grade, one wave the length of the
profile, does not move a suspension). Only the lines within the band are kept (by default the
random road's, 0.5-15 Hz, where the tire law was fitted).

A trip, the profile driven along a speed trace (:func:`trip_lines`), is a Fourier series in
time the same way: each wheel's road as it meets it, ``u_i(t) = z(x(t) - b_i)``, over the trip's
duration, the trip driven over and over.

This is how the design verbs judge a design on a measured road or trip
(:mod:`regensus.design.objective`):
a fraction of a millisecond per design, where a trip (:func:`regensus.response.trip.drive`)
integrates the time domain, with its start-up transient and one tire damping held throughout.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import MAX_LINES, MAX_SAMPLES, check_budget
from ..model.solve import static_wheel_load, transfer, wheel_delays
from ..roads.iso8608 import DEFAULT_BAND, check_band
from ..roads.profiles import as_profile
from .iso2631 import wk_weighting
from .trip_road import as_trace, timeline, wheel_geometry, wheel_roads

__all__ = ["ProfileLines", "TripLines", "profile_lines", "trip_lines", "periodic_figures",
           "PEAK_SAMPLES"]

#: samples of the periodic history per period of its top line, for the peaks
PEAK_SAMPLES = 40
#: designs x lines solved at once (memory: a complex transfer of n_dof x n_in each)
BLOCK = 100_000
#: samples x designs of the periodic histories synthesised at once, for the peaks
PEAK_BLOCK = 4_000_000


def _named(source: str) -> str:
    """A road's source as a reader names it: a file's name, or the source as it is."""
    import os

    return os.path.basename(source) if os.path.exists(source) else source


@dataclass(frozen=True)
class ProfileLines:
    """A profile's Fourier lines at a speed: each track ``z = Re sum_k A_k e^{j 2 pi f_k t}``."""

    frequency: np.ndarray  #: the lines in the band [Hz]
    index: np.ndarray  #: each line's order k in the series
    amplitude: np.ndarray  #: complex amplitudes, shape (lines, tracks) [m]
    lateral: tuple  #: each track's lateral offset, left + [m]
    speed: float  #: [m/s]
    period: float  #: the series' period over the speed [s]
    samples: int  #: samples of one period of the synthesised histories
    band: tuple  #: [Hz]
    source: str
    length: float  #: [m]

    def describe(self) -> str:
        return (f"measured road {_named(self.source) or 'profile'} ({self.length:.4g} m) at "
                f"{self.speed:g} m/s")

    def to_dict(self) -> dict:
        return {"source": self.source, "length_m": self.length, "speed": self.speed,
                "band": list(self.band), "lines": int(self.frequency.size),
                "period_s": self.period}

    def inputs(self, model) -> np.ndarray:
        """Each of the model's wheels' complex road amplitude per line, shape (lines, n_in):
        its track's, delayed by its distance behind the front wheels at the speed."""
        _, lateral = wheel_geometry(model)
        track = [int(np.argmin(np.abs(np.asarray(self.lateral) - s))) for s in lateral]
        tau = np.ravel(wheel_delays(model, self.speed))
        w = 2 * np.pi * self.frequency
        return self.amplitude[:, track] * np.exp(-1j * np.outer(w, tau))


def profile_lines(profile, speed: float, band=DEFAULT_BAND) -> ProfileLines:
    """The Fourier lines of a profile's tracks met at ``speed``, within ``band``.

    Parameters
    ----------
    profile : RoadProfile or path
        The road (or its OpenCRG or CSV file).
    speed : float
        Constant vehicle speed [m/s].
    band : (low, high)
        Temporal band of the lines kept [Hz].

    Returns
    -------
    ProfileLines
    """
    from ..io.limits import SPEED, check_scalar

    p = as_profile(profile)
    v = check_scalar(speed, "speed", "m/s", SPEED)
    if v <= 0:
        raise RegensusInputError("speed 0 m/s: the vehicle must move over the profile")
    lo, hi = check_band(band)
    z = np.asarray(p.z, float)
    period = z.shape[0] * p.spacing / v  # n spacings, the last sample followed by the first
    k, samples = _orders(z.shape[0], period, (lo, hi),
                         f"profile of {p.length:g} m at {v:g} m/s", "drive faster or give a "
                         "longer profile")
    return ProfileLines(frequency=k * (1.0 / period), index=k, amplitude=_series(z, k),
                        lateral=tuple(float(s) for s in p.lateral), speed=float(v),
                        period=float(period), samples=samples, band=(lo, hi), source=p.source,
                        length=p.length)


def _orders(n: int, period: float, band, what: str, hint: str):
    """The orders ``k`` of a series of ``n`` samples over ``period`` [s] whose lines
    ``k / period`` lie in ``band`` (below the series' Nyquist order), and the samples of one
    period of its synthesised history (``PEAK_SAMPLES`` a period of the top line)."""
    from scipy.fft import next_fast_len

    lo, hi = band
    df = 1.0 / period
    k = np.arange(int(np.ceil(lo / df - 1e-9)), int(np.floor(hi / df + 1e-9)) + 1)
    k = k[(k >= 1) & (2 * k < n)]
    if k.size == 0:
        raise RegensusInputError(
            f"{what}: no wave of it falls in {lo:g}-{hi:g} Hz (lines every {df:.3g} Hz up to "
            f"{(n - 1) // 2 * df:.3g} Hz); {hint}")
    check_budget(k.size, MAX_LINES, "lines of the road in the band",
                 "a narrower band or a shorter road")
    samples = PEAK_SAMPLES * int(k.max())
    check_budget(samples, MAX_SAMPLES, "samples of the periodic history (for its peaks)",
                 "a shorter road, a higher speed or a lower band top")
    return k, int(next_fast_len(samples, real=True))


def _series(z, k) -> np.ndarray:
    """The complex amplitudes of orders ``k`` of the series of samples ``z`` (n, columns),
    after each column's grade (the line through its first and last values) is taken off."""
    n = z.shape[0]
    z = z - z[:1] - np.outer(np.arange(n) / (n - 1), z[-1] - z[0])
    return (2.0 / n) * np.fft.rfft(z, axis=0)[k]


@dataclass(frozen=True)
class TripLines:
    """A trip's lines: a profile driven along a speed trace, each wheel's road met in time
    ``u_i(t) = z(x(t) - b_i)``, as a Fourier series of the trip's duration (the trip driven
    over and over). The lines are the trip's own; each wheel's amplitudes are taken when a
    model asks for them (:meth:`inputs`), from its wheels' positions."""

    frequency: np.ndarray  #: the lines in the band [Hz]
    index: np.ndarray  #: each line's order k in the series
    profile: object  #: the RoadProfile
    position: np.ndarray  #: the front wheels' distance at each time sample [m]
    speed_mean: float  #: [m/s]
    speed_max: float  #: [m/s]
    period: float  #: the trip's duration, the series' period [s]
    samples: int  #: samples of one period of the synthesised histories
    band: tuple  #: [Hz]
    source: str
    length: float  #: the distance driven [m]
    #: each wheel geometry's amplitudes, computed once: (behind, lateral) -> (lines, n_in)
    _amplitudes: dict = field(default_factory=dict, compare=False, repr=False)

    def describe(self) -> str:
        return (f"trip on {_named(self.source) or 'a profile'} ({self.length:.4g} m in "
                f"{self.period:.4g} s, {self.speed_mean:.3g} m/s mean)")

    def to_dict(self) -> dict:
        return {"source": self.source, "length_m": self.length, "duration_s": self.period,
                "speed_mean": self.speed_mean, "speed_max": self.speed_max,
                "band": list(self.band), "lines": int(self.frequency.size),
                "period_s": self.period}

    def inputs(self, model) -> np.ndarray:
        """Each of the model's wheels' complex road amplitude per line, shape (lines, n_in):
        the series of the road it meets in time, behind the front wheels on its own track
        (the road flat at its first height before the start)."""
        key = tuple(tuple(g) for g in wheel_geometry(model))
        if key not in self._amplitudes:
            self._amplitudes[key] = _series(wheel_roads(model, self.profile, self.position),
                                            self.index)
        return self._amplitudes[key]


def trip_lines(profile, speed_trace, band=DEFAULT_BAND) -> TripLines:
    """The lines of a trip: ``profile`` driven along ``speed_trace``, within ``band``.

    The road under each wheel is sampled in time at one sample per profile spacing at the
    trip's top speed, as :func:`regensus.response.trip.drive` samples it: a wave of the
    profile is then never shorter than two samples, so no wave of it folds into the band.

    Parameters
    ----------
    profile : RoadProfile or path
        The road (or its OpenCRG or CSV file).
    speed_trace : str, path-like or (time, speed)
        Times [s] and speeds [m/s], or their file
        (:func:`regensus.response.trip_road.load_speed_trace`); the trip ends when the trace
        ends or the front wheels reach the end of the road.
    band : (low, high)
        Temporal band of the lines kept [Hz].

    Returns
    -------
    TripLines
    """
    p = as_profile(profile)
    lo, hi = check_band(band)
    trace_t, trace_v = as_trace(speed_trace)
    v_max = float(np.max(trace_v))
    dt = p.spacing / v_max
    t, v_t, x = timeline(p, trace_t, trace_v, dt)
    period = t.size * dt  # the last sample followed by the first
    k, samples = _orders(t.size, period, (lo, hi), f"trip of {x[-1]:g} m in {period:g} s",
                         "drive a longer trip")
    return TripLines(frequency=k * (1.0 / period), index=k, profile=p, position=x,
                     speed_mean=float(x[-1] / t[-1]) if t[-1] > 0 else v_max,
                     speed_max=v_max, period=float(period), samples=samples, band=(lo, hi),
                     source=p.source, length=float(x[-1]))


def _peaks(lines, Y) -> np.ndarray:
    """The largest magnitude of the periodic histories whose lines are ``Y`` (..., lines)."""
    lead = Y.shape[:-1]
    Y = Y.reshape(-1, Y.shape[-1])
    n = lines.samples
    out = np.empty(Y.shape[0])
    step = max(1, PEAK_BLOCK // n)
    for a in range(0, Y.shape[0], step):
        C = np.zeros((min(step, Y.shape[0] - a), n // 2 + 1), complex)
        C[:, lines.index] = Y[a:a + step] * (n / 2)  # irfft of n/2 Y_k is Re sum Y_k e^{...}
        out[a:a + step] = np.abs(np.fft.irfft(C, n, axis=-1)).max(axis=-1)
    return out.reshape(lead)


def periodic_figures(model, lines, policy: str = "warn") -> dict:
    """Mean powers, RMS values and peaks of the periodic steady response to a profile.

    Parameters
    ----------
    model : VehicleModel
        The vehicle; parameters of shape ``(designs, 1)`` give every figure the designs' axis.
    lines : ProfileLines or TripLines
        The road (:func:`profile_lines`) or the trip (:func:`trip_lines`).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    dict
        ``power`` (element -> mean power [W]), ``p_in`` [W] (the road's, computed from the
        tires' forces: it balances the dissipation), ``acc_rms`` (coordinate -> RMS
        acceleration [SI]), ``body_acc_rms``, ``body_acc_wk_rms``, ``body_acc_peak`` [m/s^2]
        at the comfort coordinate, and per tire (name -> value) ``tire_load_rms``,
        ``tire_load_peak`` (its spring's dynamic load), ``tire_force_peak`` (spring and
        damping) [N] and ``static_load`` [N].
    """
    f, w = lines.frequency, 2 * np.pi * lines.frequency
    designs = int(np.prod(np.broadcast_shapes(*(np.shape(x) for x in model.values.values()))))
    if designs * f.size > BLOCK and designs > 1:  # a block of designs at a time
        return _blocks(model, lines, policy, designs)
    U = lines.inputs(model)  # (lines, n_in)
    T = transfer(model, f, policy)  # (..., lines, n_dof, n_in)
    X = np.einsum("...fdi,fi->...fd", T, U)
    G, H = model.stacked()
    k, c = model.coefficients(f, policy)
    k, c = (np.broadcast_to(x, X.shape[:-1] + (len(model.elements),)) for x in (k, c))
    D = X @ G.T - U @ H.T  # each element's relative coordinate per line (..., lines, E)
    V = 1j * w[:, None] * D

    def mean(x):  # the mean of a periodic history whose lines' squares are x
        return 0.5 * np.sum(x, axis=-1)

    out = {"power": {}, "p_in": 0.0, "acc_rms": {}, "tire_load_rms": {}, "tire_load_peak": {},
           "tire_force_peak": {}, "static_load": {}}
    for i, el in enumerate(model.elements):
        if el.kind != "spring":
            out["power"][el.name] = mean(c[..., i] * np.abs(V[..., i]) ** 2)
        if el.kind == "tire":
            load = k[..., i] * D[..., i]
            force = load + c[..., i] * V[..., i]
            j = int(np.argmax(H[i]))
            out["p_in"] = out["p_in"] + mean(np.real(-force * np.conj(1j * w * U[:, j])))
            out["tire_load_rms"][el.name] = np.sqrt(mean(np.abs(load) ** 2))
            out["tire_load_peak"][el.name] = _peaks(lines, load)
            out["tire_force_peak"][el.name] = _peaks(lines, force)
            out["static_load"][el.name] = static_wheel_load(model, el)
    acc = -(w ** 2)[:, None] * X
    for i, dof in enumerate(model.dofs):
        out["acc_rms"][dof] = np.sqrt(mean(np.abs(acc[..., i]) ** 2))
    comfort = acc[..., model.dofs.index(model.comfort_dof)]
    out["body_acc_rms"] = out["acc_rms"][model.comfort_dof]
    out["body_acc_wk_rms"] = np.sqrt(mean(np.abs(wk_weighting(f) * comfort) ** 2))
    out["body_acc_peak"] = _peaks(lines, comfort)
    return out


def _blocks(model, lines, policy, designs) -> dict:
    """:func:`periodic_figures` of many designs, a block at a time, joined on their axis."""
    grid = np.broadcast_shapes(*(np.shape(x) for x in model.values.values()))
    flat = {key: np.broadcast_to(x, grid).reshape(designs, 1) for key, x in
            model.values.items() if np.ndim(x)}
    step = max(1, BLOCK // lines.frequency.size)
    starts = range(0, designs, step)
    parts = [periodic_figures(model.replace(**{key: x[a:a + step] for key, x in flat.items()}),
                              lines, policy) for a in starts]
    sizes = [min(step, designs - a) for a in starts]

    def join(values):  # each block's figures, per design (a figure no design changes: spread)
        return np.concatenate([np.broadcast_to(np.ravel(v), (n,)) for v, n in
                               zip(values, sizes)])

    out = {}
    for key, first in parts[0].items():
        if isinstance(first, dict):
            out[key] = {name: join([p[key][name] for p in parts]) for name in first}
        else:
            out[key] = join([p[key] for p in parts])
    return out
