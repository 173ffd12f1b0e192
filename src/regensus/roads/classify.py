"""ISO 8608 classification of a measured road profile.

The spatial PSD by the standard's procedure (linear detrend, Hann window, averaged overlapping
segments: Welch's method, SciPy's ``welch``), smoothed in octave or third-octave bands, and a
least-squares fit of ``G_d(n) = G_d(n0) (n / n0)^-w`` in log-log coordinates over
0.011-2.83 cycles/m (or a user band): ``G_d(n0)``, the waviness ``w``, their confidence
intervals, and the class letter A-H whose band holds ``G_d(n0)``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.limits import GD0, WAVINESS, check_choice, check_scalar
from .iso8608 import N0, class_limits

__all__ = [
    "ISO_BAND",
    "Classification",
    "classify",
    "spatial_psd",
    "band_average",
    "class_of",
]

#: the spatial band of ISO 8608's classification [cycles/m]
ISO_BAND = (0.011, 2.83)
#: bands per octave of each smoothing
SMOOTHING = {"octave": 1, "third-octave": 3, "none": 0}


def class_of(gd0: float) -> str:
    """The ISO 8608 class whose band holds ``gd0``.

    Parameters
    ----------
    gd0 : float
        ``G_d(n0)`` [m^3].

    Returns
    -------
    str
        ``"A"`` to ``"H"``.

    References
    ----------
    .. [1] ISO 8608:2016, Table 1.
    """
    from ..io.limits import as_float_array

    g = float(as_float_array(gd0, "G_d(n0)", "m^3"))
    if not (np.isfinite(g) and g > 0):
        raise RegensusInputError(f"G_d(n0) = {g:g} m^3: a class needs a positive, finite value")
    for c, (lo, hi) in class_limits().items():
        if lo <= g < hi:
            return c
    return "H"


def spatial_psd(z, spacing: float, segment_length: float | None = None,
                n_low: float = ISO_BAND[0]):
    """One-sided spatial PSD of a profile by Welch's method.

    Parameters
    ----------
    z : array_like
        Heights [m], uniformly spaced.
    spacing : float
        Sample spacing [m].
    segment_length : float, optional
        Length of the averaged segments [m]; default the shortest power of two of samples
        that resolves ``n_low / 4`` (at least 16 samples, at most half the profile, so that
        at least three half-overlapping segments are averaged).

    Returns
    -------
    n : numpy.ndarray
        Spatial frequencies [cycles/m].
    psd : numpy.ndarray
        ``G_d(n)`` [m^3].
    segment : int
        Samples per segment.

    References
    ----------
    .. [1] ISO 8608:2016, Annex C (detrending, windowing, averaging).
    .. [2] P. D. Welch, "The use of fast Fourier transform for the estimation of power
       spectra", IEEE Trans. Audio Electroacoust. 15 (1967) 70-73.
    """
    from scipy.signal import welch

    from ..io.limits import as_float_array, check_range
    from .profiles import SPACING

    z = as_float_array(z, "profile heights", "m")
    check_range(spacing, "profile spacing", "m", SPACING)
    if z.ndim != 1 or z.size < 32 or not np.all(np.isfinite(z)):
        raise RegensusInputError(f"profile heights: {z.size} values; a PSD needs at least 32 "
                                 "finite heights [m] in one track")
    if segment_length is None:
        want = 2 ** int(np.ceil(np.log2(max(4.0 / (n_low * spacing), 16))))
        seg = int(min(want, 2 ** int(np.floor(np.log2(max(z.size / 2, 16))))))
    else:
        segment_length = check_scalar(segment_length, "segment_length", "m", (0.0, np.inf))
        samples = segment_length / spacing  # compared before it is rounded (1e308 m: inf)
        seg = int(round(samples)) if samples <= z.size + 1 else z.size + 1
        if not 16 <= seg <= z.size:
            raise RegensusInputError(f"segment length {segment_length:g} m: between "
                                     f"{16 * spacing:g} m and the profile's "
                                     f"{z.size * spacing:g} m")
    n, psd = welch(z, fs=1.0 / spacing, window="hann", nperseg=seg, noverlap=seg // 2,
                   detrend="linear", scaling="density")
    return n, psd, seg


def band_average(n, psd, band, per_octave: int):
    """The PSD averaged in fractional-octave bands centred on ``n0 2^(k / per_octave)``.

    Parameters
    ----------
    n, psd : numpy.ndarray
        Spatial frequencies [cycles/m] and PSD [m^3].
    band : (low, high)
        The band [cycles/m] whose bands are kept.
    per_octave : int
        Bands per octave (1: octave, 3: third-octave; 0: no smoothing).

    Returns
    -------
    centre : numpy.ndarray
        Band centres [cycles/m] (the frequencies themselves without smoothing).
    mean : numpy.ndarray
        Mean PSD in each band [m^3].
    count : numpy.ndarray
        Spectral lines averaged in each band.

    References
    ----------
    .. [1] ISO 8608:2016, Annex C (smoothing in octave and third-octave bands).
    """
    lo, hi = band
    if per_octave == 0:
        keep = (n >= lo) & (n <= hi)
        return n[keep], psd[keep], np.ones(int(keep.sum()), int)
    k = np.arange(np.ceil(per_octave * np.log2(lo / N0)), np.floor(per_octave * np.log2(hi / N0))
                  + 1)
    centre = N0 * 2.0 ** (k / per_octave)
    half = 2.0 ** (0.5 / per_octave)
    mean, count, kept = [], [], []
    for c in centre:
        sel = (n >= c / half) & (n < c * half)
        if sel.any():
            kept.append(c)
            mean.append(float(np.mean(psd[sel])))
            count.append(int(sel.sum()))
    return np.array(kept), np.array(mean), np.array(count)


@dataclass(repr=False)
class Classification(Labelled):
    """The ISO 8608 classification of a profile."""

    n: np.ndarray  #: spatial frequencies of the PSD [cycles/m]
    psd: np.ndarray  #: spatial PSD [m^3]
    band_n: np.ndarray  #: band centres of the fit [cycles/m]
    band_psd: np.ndarray  #: band-averaged PSD [m^3]
    spatial_band: tuple  #: the fitted band of spatial frequency [cycles/m]
    gd0: float  #: fitted G_d(n0) [m^3]
    gd0_ci: tuple  #: its confidence interval [m^3]
    waviness: float  #: fitted w [1]
    waviness_ci: tuple  #: its confidence interval [1]
    gd0_w2: float  #: G_d(n0) of the fit with w fixed at 2 [m^3]
    road_class: str  #: the class letter of gd0
    smoothing: str
    conf_level: float
    segment: int  #: samples per Welch segment
    source: str = ""
    tracks: tuple = ()

    ROWS = ("n",)

    def line(self, n):
        """The fitted line ``G_d(n0) (n / n0)^-w`` [m^3] at ``n`` [cycles/m]."""
        return self.gd0 * (np.asarray(n, float) / N0) ** (-self.waviness)

    def to_dict(self) -> dict:
        """The classification as a JSON-ready dict."""
        return {"class": self.road_class, "gd0": self.gd0, "gd0_ci": list(self.gd0_ci),
                "waviness": self.waviness, "waviness_ci": list(self.waviness_ci),
                "gd0_w2": self.gd0_w2, "class_w2": class_of(self.gd0_w2),
                "spatial_band": list(self.spatial_band), "smoothing": self.smoothing,
                "conf_level": self.conf_level, "segment_samples": self.segment,
                "bands": int(self.band_n.size), "source": self.source,
                "tracks": list(self.tracks),
                "class_limits": {c: [lo, None if np.isinf(hi) else hi]
                                 for c, (lo, hi) in class_limits().items()},
                "units": {"gd0": "m^3", "gd0_ci": "m^3", "gd0_w2": "m^3", "waviness": "1",
                          "spatial_band": "cycles/m", "class_limits": "m^3"}}

    def to_xarray(self):
        """The PSD (on ``n``) and the band averages (on ``band_n``) as an ``xarray.Dataset``.

        Returns
        -------
        xarray.Dataset
            The fit and the class in the dataset's ``attrs``.
        """
        from ..io.labelled import dataset, var

        return dataset({
            "psd": var(("n",), self.psd, "m^3", "spatial PSD G_d(n)"),
            "band_psd": var(("band_n",), self.band_psd, "m^3", "band-averaged PSD"),
            "fit": var(("band_n",), self.line(self.band_n), "m^3", "fitted line"),
        }, {"n": var(("n",), self.n, "cycles/m", "spatial frequency"),
            "band_n": var(("band_n",), self.band_n, "cycles/m", "band centre")},
            {"title": "regensus ISO 8608 classification", "class": self.road_class,
             "gd0_m3": self.gd0, "waviness": self.waviness, "source": self.source})

    def headline(self) -> dict:
        return {"class": (self.road_class, ""), "gd0": (self.gd0, "m^3"),
                "waviness": (self.waviness, "1")}

    def plot(self, ax=None):
        """The PSD, the band averages, the fitted line and the class limits (see
        :func:`regensus.output.plots.classification_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import classification_figure

        return classification_figure(self, ax=ax)


def classify(profile, *, spatial_band=ISO_BAND, smoothing: str = "third-octave", track=None,
             conf_level: float = 0.95, segment_length: float | None = None) -> Classification:
    """Classify a road profile by ISO 8608.

    Parameters
    ----------
    profile : RoadProfile
        The measured (or synthetic) profile.
    spatial_band : (low, high)
        Band of spatial frequency of the fit [cycles/m]; ISO 8608's by default.
    smoothing : {"third-octave", "octave", "none"}
        Band averaging of the PSD before the fit.
    track : str, optional
        One track of the profile; by default the PSDs of all its tracks are averaged.
    conf_level : float
        Level of the confidence intervals [1].
    segment_length : float, optional
        Welch segment length [m] (:func:`spatial_psd`).

    Returns
    -------
    Classification

    Notes
    -----
    Least squares of ``log10 G = log10 G_d(n0) - w log10(n / n0)`` over the band points,
    each weighted by the spectral lines it averages; the intervals are Student-t intervals
    of the intercept and slope, ``G_d(n0)``'s multiplicative.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of
       measured data, sec. 5 and Annexes C and D.
    """
    from scipy.stats import t as student

    from ..io.limits import as_float_array
    from .profiles import as_profile

    profile = as_profile(profile)
    check_choice(smoothing, "smoothing", SMOOTHING)
    if np.shape(spatial_band) != (2,):  # counted before it is read
        from ..io.errors import short

        raise RegensusInputError(f"spatial_band = {short(spatial_band, 40)}: give (low, high) "
                                 "[cycles/m]")
    lo, hi = (float(x) for x in as_float_array(spatial_band, "spatial_band", "cycles/m"))
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise RegensusInputError(f"band {lo:g}:{hi:g} cycles/m: need 0 < low < high")
    conf_level = check_scalar(conf_level, "conf_level", "1", (0.5, 1.0))
    if conf_level == 1.0:
        raise RegensusInputError("conf_level = 1 [1]: an interval of every value; give a "
                                 "level in [0.5, 1)")
    nyquist = 0.5 / profile.spacing
    if hi > nyquist:
        raise RegensusInputError(f"band up to {hi:g} cycles/m: the profile's spacing "
                                 f"{profile.spacing:g} m resolves up to {nyquist:g} cycles/m; "
                                 "lower the band (--spatial-band)")
    if lo < 2.0 / profile.length:
        raise RegensusInputError(f"band from {lo:g} cycles/m: the {profile.length:g} m profile "
                                 f"resolves from {2.0 / profile.length:.3g} cycles/m; raise "
                                 "the band or give a longer profile")
    if track is not None and not isinstance(track, str):
        from ..io.errors import short

        raise RegensusInputError(f"track = {short(track, 40)}: one track's name (the profile "
                                 f"has {', '.join(profile.tracks)})")
    names = profile.tracks if track is None else (track,)
    psds = []
    for name in names:
        n, p, seg = spatial_psd(profile.track(name), profile.spacing, segment_length, lo)
        psds.append(p)
    psd = np.mean(psds, axis=0)
    bn, bp, count = band_average(n, psd, (lo, hi), SMOOTHING[smoothing])
    floor = GD0[0] * np.maximum((bn / N0) ** -WAVINESS[0], (bn / N0) ** -WAVINESS[1])
    if np.all(bp < floor):
        raise RegensusInputError(f"{profile.source}: the profile has no roughness in the band "
                                 f"{lo:g}:{hi:g} cycles/m (its PSD is below G_d(n0) = "
                                 f"{GD0[0]:g} m^3 throughout, thousands of times below class "
                                 "A): a level, constant or pure-grade road has no ISO 8608 class")
    good = bp > 0
    bn, bp, count = bn[good], bp[good], count[good]
    if bn.size < 3:
        raise RegensusInputError(f"band {lo:g}:{hi:g} cycles/m holds {bn.size} usable points "
                                 "of the PSD; widen it or give a longer profile")
    x, y = np.log10(bn / N0), np.log10(bp)
    # weighted least squares: a band's mean of m lines has about 1/m of a line's log variance
    X = np.stack([np.ones_like(x), x], axis=1)
    wts = count.astype(float)
    XtW = X.T * wts
    cov_unscaled = np.linalg.inv(XtW @ X)
    a, b = cov_unscaled @ (XtW @ y)
    resid = y - (a + b * x)
    s2 = float(np.sum(wts * resid ** 2) / (bn.size - 2))
    sa, sb = np.sqrt(np.diag(s2 * cov_unscaled))
    q = student.ppf(0.5 * (1 + conf_level), bn.size - 2)
    gd0 = 10.0 ** a
    if not WAVINESS[0] <= -b <= WAVINESS[1]:
        warnings.warn(f"{profile.source}: the fitted waviness w = {-b:.2f} is outside the range "
                      f"of road profiles ({WAVINESS[0]:g} to {WAVINESS[1]:g}; ISO 8608 takes 2): "
                      f"the band {lo:g}:{hi:g} cycles/m does not follow one ISO spectrum, and the "
                      "class with w fixed at 2 is the one to quote", UserWarning, stacklevel=2)
    wy = np.sum(wts * (y + 2 * x)) / np.sum(wts)
    return Classification(
        n=n, psd=psd, band_n=bn, band_psd=bp, spatial_band=(lo, hi), gd0=float(gd0),
        gd0_ci=(float(10.0 ** (a - q * sa)), float(10.0 ** (a + q * sa))),
        waviness=float(-b), waviness_ci=(float(-b - q * sb), float(-b + q * sb)),
        gd0_w2=float(10.0 ** wy), road_class=class_of(gd0),
        smoothing=smoothing, conf_level=conf_level, segment=seg, source=profile.source,
        tracks=tuple(names))
