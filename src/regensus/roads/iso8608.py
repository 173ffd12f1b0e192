"""ISO 8608 road roughness: the classes, the displacement spectrum, the left-right coherence of
an isotropic surface, and seeded realisations.

Road: ISO 8608 displacement PSD ``G_d(n) = G_d(n0) (n / n0)^-w``, ``n0 = 0.1`` cycles/m,
``w = 2``; class A has ``G_d(n0) = 16e-6 m^3`` and each class up to H four times the one before
(the geometric mean of the class). At speed ``v`` the temporal one-sided PSD of ``z_g`` is
``G_z(f) = G_d(f / v) / v`` [m^2/Hz].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import FREQUENCY, SPEED, check_range, check_scalar

__all__ = [
    "N0",
    "CLASSES",
    "class_limits",
    "DEFAULT_BAND",
    "class_gd0",
    "check_speed",
    "check_band",
    "road_psd",
    "track_coherence",
    "Realisation",
    "realise",
]


N0 = 0.1  #: ISO 8608 reference spatial frequency [cycles/m]
CLASSES = {c: 16e-6 * 4 ** i for i, c in enumerate("ABCDEFGH")}  #: G_d(n0) [m^3]
DEFAULT_BAND = (0.5, 15.0)  #: [Hz]


def class_gd0(road_class: str) -> float:
    """``G_d(n0)`` [m^3] of an ISO 8608 class A-H (the class's geometric mean).

    Parameters
    ----------
    road_class : str
        ISO 8608 class, ``"A"`` to ``"H"``.

    Returns
    -------
    float
        ``G_d(n0)`` at ``n0 = 0.1`` cycles/m [m^3]: ``16e-6 * 4^k`` for the k-th class.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data, Table 1.
    """
    try:
        return CLASSES[str(road_class).strip().upper()]
    except KeyError:
        raise RegensusInputError(
            f"road class {road_class!r} is not an ISO 8608 class; use one of A-H") from None


def class_limits() -> dict:
    """The ``G_d(n0)`` band of each ISO 8608 class [m^3].

    Returns
    -------
    dict
        Class letter -> ``(lower, upper)``: each class spans a factor of 4 around its
        geometric mean (A from 0, H without an upper limit).

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of
       measured data, Table 1.
    """
    out = {}
    for c in CLASSES:
        g = class_gd0(c)
        out[c] = (0.0 if c == "A" else g / 2, np.inf if c == "H" else g * 2)
    return out


def need_speed(speed, who: str):
    """``speed`` itself; ``None`` is refused in one line naming ``who`` needs it: an ISO road
    has no temporal spectrum without a speed, and none is assumed anywhere.

    Parameters
    ----------
    speed : numeric or None
        Vehicle speed [m/s].
    who : str
        What needs it, for the message (a verb's name).

    Returns
    -------
    numeric
        ``speed``, unchecked otherwise.
    """
    if speed is None:
        raise RegensusInputError(f"{who} needs the speed [m/s] (speed=V, --speed): an ISO 8608 "
                                 "road is a spectrum over distance")
    return speed


def check_speed(speed, who: str = "an ISO 8608 road") -> np.ndarray:
    """Vehicle speed [m/s] as an array, finite and inside ``limits.SPEED``; none given is
    refused by :func:`need_speed`.

    Parameters
    ----------
    speed : numeric or None
        Vehicle speed [m/s].
    who : str
        What needs it, for the message (a verb's name).

    Returns
    -------
    numpy.ndarray
        The speed [m/s]; a value outside the range is refused in one line.

    References
    ----------
    .. [1] ISO 8608:2016, sec. 5: the temporal spectrum of a road needs the speed at which it
       is driven.
    """
    return check_range(need_speed(speed, who), "speed", "m/s", SPEED)


def check_band(band) -> tuple[float, float]:
    """A temporal frequency band ``(low, high)`` [Hz] with ``low < high``, inside the
    documented frequency range.

    Parameters
    ----------
    band : sequence of two numbers
        ``(low, high)`` [Hz].

    Returns
    -------
    tuple of float
        ``(low, high)`` [Hz].

    References
    ----------
    .. [1] ISO 8608:2016: the spectrum is given, and integrated, over a stated band.
    """
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError, OverflowError):
        raise RegensusInputError(f"band {band!r}: expected LO:HI in Hz") from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo <= 0 or lo >= hi:
        raise RegensusInputError(f"band {lo:g}:{hi:g} Hz is empty or inverted: need 0 < LO < HI")
    check_range(np.array([lo, hi]), "band edge", "Hz", FREQUENCY)
    return lo, hi


def road_psd(frequency, speed, gd0, waviness=2.0, n0=N0):
    """Temporal one-sided PSD ``G_z(f) = G_d(f / v) / v`` [m^2/Hz] of an ISO 8608 road.

    Parameters
    ----------
    frequency : numeric
        Temporal frequency [Hz].
    speed : numeric
        Vehicle speed [m/s].
    gd0 : numeric
        ``G_d(n0)`` [m^3].
    waviness : float
        Exponent ``w`` [1] (ISO 8608: 2).

    Returns
    -------
    numeric
        ``G_z(f)`` [m^2/Hz], broadcast over the inputs.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data: ``G_d(n) = G_d(n0) (n / n0)^-w``.
    """
    v = check_speed(speed)
    n = np.asarray(frequency, dtype=float) / v
    return gd0 * (n / n0) ** (-waviness) / v


def track_coherence(frequency, speed, separation, waviness=2.0, coherence="isotropic"):
    """Coherence of the road heights of two parallel wheel tracks [1].

    Parameters
    ----------
    frequency : numeric
        Temporal frequency [Hz].
    speed : numeric
        Vehicle speed [m/s] (the spatial frequency is ``n = f / v``).
    separation : numeric
        Lateral distance between the tracks ``B`` [m].
    waviness : float
        ISO 8608 exponent ``w`` of the profile PSD ``G_d(n) ~ n^-w`` [1].
    coherence : "isotropic" or float
        ``"isotropic"``: the isotropic road surface of Kamash and Robson (1978), for which the
        cross-spectrum of two tracks follows from the profile PSD alone; a number in [0, 1]:
        that constant coherence (0: independent tracks, 1: identical).

    Returns
    -------
    numeric
        ``gamma(n) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x)`` with ``x = 2 pi n B`` and
        ``nu = w / 2`` (``x K_1(x)`` for ``w = 2``); 1 at ``B = 0``.

    References
    ----------
    K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface modelling",
    Journal of Sound and Vibration 57(1), 89-100, 1978.
    """
    from scipy.special import gamma, kv

    if not isinstance(coherence, str):
        c = float(coherence)
        if not 0.0 <= c <= 1.0:
            raise RegensusInputError(f"coherence = {c:g}: must be in [0, 1] or 'isotropic'")
        return np.full(np.broadcast_shapes(np.shape(frequency), np.shape(separation)), c)
    if coherence != "isotropic":
        raise RegensusInputError(f"coherence {coherence!r}: use 'isotropic' or a number in "
                                 "[0, 1]")
    nu = 0.5 * float(waviness)
    x = 2 * np.pi * np.asarray(frequency, float) / np.asarray(speed, float) * \
        np.asarray(separation, float)
    with np.errstate(invalid="ignore", over="ignore"):
        g = 2.0 ** (1 - nu) / gamma(nu) * x ** nu * kv(nu, x)
    return np.where(x > 0, np.nan_to_num(g, nan=0.0), 1.0)


@dataclass
class Realisation:
    """A random road as a sum of sines: lines, amplitudes and phases, and its time axis."""

    frequency: np.ndarray  #: [Hz]
    amplitude: np.ndarray  #: [m]
    phase: np.ndarray  #: [rad]
    t: np.ndarray  #: [s]
    seed: int
    random_amplitudes: bool
    speed: float | None = None  #: the speed it was realised at [m/s]


def realise(road_class="C", speed=None, duration=20.0, sample_rate=400.0, band=DEFAULT_BAND,
            seed=0, gd0=None, waviness=2.0, random_amplitudes=False) -> Realisation:
    """A seeded road realisation by harmonic superposition.

    Lines on a uniform grid ``df = 1 / duration`` across the band (so the realisation is
    periodic over ``duration``); amplitudes ``sqrt(2 G_z(f) df)`` (or Rayleigh-distributed with
    that mean square when ``random_amplitudes``); phases uniform on [0, 2 pi).

    Parameters
    ----------
    road_class : str
        ISO 8608 class (ignored when ``gd0`` is given).
    speed : float
        Vehicle speed [m/s], required.
    duration : float
        Length of the realisation [s].
    sample_rate : float
        Samples per second [Hz], at least 20 per period of the band's top.
    band : (low, high)
        Temporal band of the lines [Hz].
    seed : int
        Seed of the phases (and amplitudes).
    gd0 : float, optional
        ``G_d(n0)`` [m^3].
    waviness : float
        ISO 8608 exponent [1].
    random_amplitudes : bool
        Rayleigh-distributed amplitudes instead of deterministic ones.

    Returns
    -------
    Realisation
        Lines [Hz], amplitudes [m], phases [rad], the time axis [s] and the seed.

    References
    ----------
    .. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
       applications", J. Sound Vib. 25 (1972) 111-128.
    .. [2] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    """
    speed = check_scalar(need_speed(speed, "realise"), "speed", "m/s", SPEED)
    lo, hi = check_band(band)
    if not (np.isfinite(duration) and duration > 0):
        raise RegensusInputError(f"duration = {duration:g} s must be > 0")
    if not (np.isfinite(sample_rate) and sample_rate >= 20 * hi):
        raise RegensusInputError(f"sample rate {sample_rate:g} Hz: need >= {20 * hi:g} Hz "
                                 f"(20 samples per period at {hi:g} Hz)")
    g0 = class_gd0(road_class) if gd0 is None else float(gd0)
    df = 1.0 / duration
    f = np.arange(np.ceil(lo / df), np.floor(hi / df) + 1) * df
    if f.size == 0:
        raise RegensusInputError(f"duration {duration:g} s is too short for the band {lo}-{hi} Hz")
    rng = np.random.default_rng(seed)
    Z = np.sqrt(2 * road_psd(f, speed, g0, waviness) * df)
    if random_amplitudes:
        Z = Z * np.sqrt(-np.log(1 - rng.random(f.size)))  # Rayleigh, E[Z^2] unchanged
    phase = rng.uniform(0, 2 * np.pi, f.size)
    t = np.arange(int(round(duration * sample_rate))) / sample_rate
    return Realisation(f, Z, phase, t, seed, random_amplitudes, float(speed))
