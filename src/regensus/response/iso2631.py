"""ISO 2631-1 whole-body vibration: the ``W_k`` weighting, weighted RMS, VDV and crest factor.

The weighting is the product of the standard's four filters (band limiting, acceleration-
velocity transition, upward step), one complex frequency response stated once here: the
spectral analyses take its magnitude, the time-domain ones filter a signal by it.
"""

from __future__ import annotations

import numpy as np

from ..io.errors import RegensusInputError

__all__ = [
    "wk_response",
    "weighted_acceleration",
    "vdv",
    "crest_factor",
    "CREST_FACTOR_VDV",
]

#: above this crest factor ISO 2631-1 (sec. 6.3) asks for the VDV besides the weighted RMS
CREST_FACTOR_VDV = 9.0

#: the W_k filters' corner frequencies f1..f6 as angular frequencies [rad/s], and their quality
#: factors Q1 (band limiting, both corners), Q4, Q5, Q6 (ISO 2631-1:1997, Table A.2)
_OMEGAS = tuple(2 * np.pi * f for f in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
_QS = (1 / np.sqrt(2), 0.63, 0.91, 0.91)


def wk_response(frequency):
    """Complex frequency response of the ISO 2631-1 ``W_k`` weighting (vertical, seated).

    Parameters
    ----------
    frequency : numeric
        Frequency [Hz].

    Returns
    -------
    numeric
        ``W_k(j 2 pi f)`` [1], complex.

    Notes
    -----
    Band limiting (0.4 and 100 Hz, ``Q = 1/sqrt 2``), acceleration-velocity transition
    (``f3 = f4 = 12.5 Hz``, ``Q4 = 0.63``) and upward step (``f5 = 2.37 Hz``, ``Q5 = 0.91``,
    ``f6 = 3.35 Hz``, ``Q6 = 0.91``), as in ISO 2631-1:1997 Annex A and ISO 8041.

    References
    ----------
    .. [1] ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to
       whole-body vibration - Part 1: General requirements, Annex A.
    .. [2] ISO 8041:2005, Human response to vibration - Measuring instrumentation.
    """
    s = 2j * np.pi * np.asarray(frequency, dtype=float)
    w1, w2, w3, w4, w5, w6 = _OMEGAS
    q1, q4, q5, q6 = _QS
    s2 = s * s
    # the four factors' numerators over their denominators, in that order; one complex division,
    # written as num conj(den) / |den|^2 (NumPy's complex division is some 20x a product)
    num = s2 * w2 ** 2 * (1 + s / w3) * (s2 + w5 / q5 * s + w5 ** 2)
    den = ((s2 + w1 / q1 * s + w1 ** 2) * (s2 + w2 / q1 * s + w2 ** 2)
           * (1 + s / (q4 * w4) + s2 / w4 ** 2) * (s2 + w6 / q6 * s + w6 ** 2))
    return num * den.conj() / (den.real ** 2 + den.imag ** 2)


def weighted_acceleration(acceleration, sample_rate: float):
    """The ``W_k``-weighted acceleration of a sampled signal.

    Parameters
    ----------
    acceleration : array_like
        Acceleration [m/s^2], uniformly sampled.
    sample_rate : float
        Samples per second [Hz].

    Returns
    -------
    numpy.ndarray
        The weighted acceleration [m/s^2], the same length.

    Notes
    -----
    The analog filter applied in the frequency domain (its exact response on the FFT grid of
    the signal, zero-padded to at least twice its length so that the filter's response to the end
    does not wrap round onto the start): the weighting's gain and phase, with no bilinear
    warping.

    References
    ----------
    .. [1] ISO 2631-1:1997, Annex A.
    """
    a = np.asarray(acceleration, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise RegensusInputError("weighted acceleration: need a 1-D signal of >= 2 samples")
    if not (np.isfinite(sample_rate) and sample_rate > 0):
        raise RegensusInputError(f"sample rate {sample_rate!r} Hz must be > 0")
    from scipy.fft import irfft, next_fast_len, rfft, rfftfreq

    n = next_fast_len(2 * a.size, real=True)
    f = rfftfreq(n, 1.0 / sample_rate)
    return irfft(rfft(a, n) * wk_response(f), n)[:a.size]


def vdv(weighted, sample_rate: float) -> float:
    """Vibration dose value ``(integral a_w^4 dt)^(1/4)``.

    Parameters
    ----------
    weighted : array_like
        Weighted acceleration [m/s^2], uniformly sampled.
    sample_rate : float
        Samples per second [Hz].

    Returns
    -------
    float
        VDV [m/s^1.75].

    References
    ----------
    .. [1] ISO 2631-1:1997, sec. 6.3.2, Eq. (8).
    """
    a = np.asarray(weighted, dtype=float)
    return float(np.trapezoid(a ** 4, dx=1.0 / sample_rate) ** 0.25)


def crest_factor(weighted) -> float:
    """Peak of the weighted acceleration over its RMS.

    Parameters
    ----------
    weighted : array_like
        Weighted acceleration [m/s^2].

    Returns
    -------
    float
        The crest factor [1] (NaN for a signal that is zero throughout).

    References
    ----------
    .. [1] ISO 2631-1:1997, sec. 6.2.1: above 9 the basic method (weighted RMS) may
       underestimate the effect; report the VDV.
    """
    a = np.asarray(weighted, dtype=float)
    rms = float(np.sqrt(np.mean(a ** 2)))
    return float(np.max(np.abs(a)) / rms) if rms > 0 else float("nan")


def wk_weighting(frequency):
    """Magnitude of the ISO 2631-1 ``W_k`` frequency weighting (vertical, seated) [1].

    Band limiting (0.4 and 100 Hz, Q = 1/sqrt 2), acceleration-velocity transition
    (f3 = f4 = 12.5 Hz, Q4 = 0.63) and upward step (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz,
    Q6 = 0.91), as in ISO 2631-1:1997 Annex A / ISO 8041.

    Parameters
    ----------
    frequency : numeric
        Frequency [Hz].

    Returns
    -------
    numeric
        ``|W_k(j 2 pi f)|`` [1].

    References
    ----------
    .. [1] ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to
       whole-body vibration - Part 1: General requirements, Annex A.
    .. [2] ISO 8041:2005, Human response to vibration - Measuring instrumentation.
    """
    # the magnitude of each factor of wk_response in real arithmetic (the spectral analyses
    # take it on every line): |a + j b|^2 = a^2 + b^2 at s = j w
    w = 2 * np.pi * np.asarray(frequency, dtype=float)
    w2 = w * w
    w1, w2_, w3, w4, w5, w6 = _OMEGAS
    q1, q4, q5, q6 = _QS

    def quad(wn, q):  # |s^2 + (wn / q) s + wn^2|^2
        return (wn * wn - w2) ** 2 + (wn / q) ** 2 * w2

    num = w2 * w2 * w2_ ** 4 * (1 + w2 / w3 ** 2) * quad(w5, q5)
    den = quad(w1, q1) * quad(w2_, q1) * ((1 - w2 / w4 ** 2) ** 2 + w2 / (q4 * w4) ** 2) \
        * quad(w6, q6)
    return np.sqrt(num / den)
