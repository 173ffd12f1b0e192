"""Measured and synthetic road profiles: one :class:`RoadProfile` for every analysis of a real
road (classification, bumps, trips).

A profile is the road height along the distance, on one track or on the left and right wheel
tracks, uniformly spaced. It is read from an OpenCRG file (all four data formats, through
``pycrg``, the binding of the official OpenCRG C library: the surface is sampled along each
wheel path, ``u`` along the road and ``v`` at the track's lateral offset, with the file's
modifiers applied as OpenCRG applies them) or from a CSV profile (``distance_m, z_m`` or
``distance_m, z_left_m, z_right_m``; uneven spacing is resampled, and said so). A seeded
ISO 8608 realisation is made by :func:`realise_profile`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError, short
from ..io.labelled import Labelled
from ..io.limits import check_choice, check_count, check_range

__all__ = [
    "RoadProfile",
    "read_road",
    "as_profile",
    "read_profile_csv",
    "write_profile_csv",
    "realise_profile",
    "SPACING",
    "MAX_PROFILE_SAMPLES",
]

#: allowed sample spacing of a profile [m]
SPACING = (1e-4, 10.0)
#: samples of one track of a profile
MAX_PROFILE_SAMPLES = 5_000_000
#: largest height of a profile about its reference [m]
MAX_HEIGHT = 1000.0
#: largest RMS of the heights about their linear trend [m] (ISO 8608 class H over its band
#: is about 0.5 m)
MAX_ROUGHNESS = 1.0
#: spacing of the resampled grid relative to the median step, above which a CSV's steps are
#: called uneven [1]
UNEVEN = 1e-6


@dataclass(repr=False)
class RoadProfile(Labelled):
    """The road height along the distance on one or more wheel tracks, uniformly spaced."""

    distance: np.ndarray  #: [m], uniform, from 0
    z: np.ndarray  #: heights, shape (samples, tracks) [m]
    tracks: tuple  #: track names: ("centre",) or ("left", "right")
    lateral: tuple  #: lateral offset of each track, positive to the left [m]
    source: str = ""  #: where it comes from (a file, or a realisation and its seed)
    notes: tuple = field(default_factory=tuple)  #: what was done to it (resampling, events)

    ROWS = ("distance",)

    @property
    def spacing(self) -> float:
        """Sample spacing [m]."""
        return float(self.distance[1] - self.distance[0])

    @property
    def length(self) -> float:
        """Length of the profile [m]."""
        return float(self.distance[-1] - self.distance[0])

    def track(self, name: str) -> np.ndarray:
        """The heights of one track [m]."""
        if name not in self.tracks:
            raise RegensusInputError(f"track {name!r}: the profile has {', '.join(self.tracks)}")
        return self.z[:, self.tracks.index(name)]

    def height(self, x, lateral: float = 0.0, *, beyond: str = "error") -> np.ndarray:
        """Heights at distances ``x`` [m] on the track nearest to ``lateral`` [m], linearly
        interpolated.

        Parameters
        ----------
        x : array_like
            Distances [m].
        lateral : float
            Lateral offset [m]; the nearest track is used.
        beyond : {"error", "flat"}
            A distance off the profile is an error (the default), or, with ``"flat"``, the
            road is flat at its first and last height before the start and after the end.

        Returns
        -------
        numpy.ndarray
            Heights [m].
        """
        from ..io.limits import as_float_array, check_scalar
        from .crg import MAX_LATERAL

        x = as_float_array(x, "distance", "m")
        lat = check_scalar(lateral, "lateral offset", "m", (-MAX_LATERAL, MAX_LATERAL))
        if not np.all(np.isfinite(x)):
            raise RegensusInputError("distance [m] must be finite")
        check_choice(beyond, "beyond", ("error", "flat"))
        if beyond == "error" and x.size and (x.min() < self.distance[0]
                                             or x.max() > self.distance[-1]):
            bad = float(x.min() if x.min() < self.distance[0] else x.max())
            raise RegensusInputError(f"distance {bad:g} m is off the profile (0 to "
                                     f"{self.length:g} m); beyond='flat' holds the end heights")
        j = int(np.argmin(np.abs(np.asarray(self.lateral, float) - lat)))
        return np.interp(x, self.distance, self.z[:, j])

    def with_heights(self, z, note: str) -> RoadProfile:
        """The same profile with new heights and one more note."""
        return RoadProfile(self.distance, np.asarray(z, float), self.tracks, self.lateral,
                           self.source, self.notes + (note,))

    def to_xarray(self):
        """The profile as an ``xarray.Dataset`` on ``(distance, track)``.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, var

        return dataset({"z": var(("distance", "track"), self.z, "m", "road height")},
                       {"distance": var(("distance",), self.distance, "m", "distance"),
                        "track": var(("track",), list(self.tracks)),
                        "lateral": var(("track",), list(self.lateral), "m",
                                       "lateral offset of the track (+ left)")},
                       {"title": "regensus road profile", "source": self.source,
                        "notes": list(self.notes)})

    def to_dict(self) -> dict:
        """The profile as a JSON-ready dict: where it comes from, its spacing, and each track's
        lateral offset and heights."""
        return {"source": self.source, "length": self.length, "spacing": self.spacing,
                "samples": int(self.distance.size), "notes": list(self.notes),
                "tracks": {name: {"lateral": float(y), "z": self.z[:, i].tolist()}
                           for i, (name, y) in enumerate(zip(self.tracks, self.lateral))},
                "units": {"length": "m", "spacing": "m", "lateral": "m", "z": "m"}}

    def headline(self) -> dict:
        return {"length": (self.length, "m"), "spacing": (self.spacing, "m"),
                "tracks": (", ".join(self.tracks), ""),
                "z_rms": (float(np.sqrt(np.mean((self.z - self.z.mean(0)) ** 2))), "m")}

    def plot(self, ax=None):
        """The heights along the distance (see :func:`regensus.output.plots.profile_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import profile_figure

        return profile_figure(self, ax=ax)


def _profile(distance, z, tracks, lateral, source, notes=()) -> RoadProfile:
    d = np.asarray(distance, float)
    z = np.asarray(z, float)
    if z.ndim == 1:
        z = z[:, None]
    if d.ndim != 1 or d.size < 3 or z.shape[0] != d.size:
        raise RegensusInputError(f"{source}: a profile needs at least 3 samples of distance [m] "
                                 "and height [m]")
    check_count(int(d.size), "profile samples", 3, MAX_PROFILE_SAMPLES)
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(z))):
        i = int(np.argmax(~(np.isfinite(d) & np.all(np.isfinite(z), axis=1))))
        raise RegensusInputError(f"{source}: sample {i + 1} is not finite (distance [m], z [m])")
    if np.max(np.abs(z)) > MAX_HEIGHT:
        raise RegensusInputError(f"{source}: heights up to {np.max(np.abs(z)):g} m; a road "
                                 f"profile is in metres, within ±{MAX_HEIGHT:g} m of its "
                                 "reference")
    trend = np.polyval(np.polyfit(d, z, 1), d[:, None]) if d.size > 2 else 0.0
    rough = float(np.sqrt(np.mean((z - trend) ** 2)))
    if rough > MAX_ROUGHNESS:
        raise RegensusInputError(f"{source}: the heights vary by {rough:g} m RMS about their "
                                 f"trend, more than {MAX_ROUGHNESS:g} m (worse than any ISO "
                                 "8608 class): are they in metres (not mm)?")
    check_range(d[1] - d[0], "profile spacing", "m", SPACING)
    return RoadProfile(d - d[0], z, tuple(tracks), tuple(float(v) for v in lateral), source,
                       tuple(notes))


# --- CSV ---------------------------------------------------------------------------------------
def read_profile_csv(path, track_width: float = 1.5) -> RoadProfile:
    """Read a CSV profile: ``distance_m, z_m`` (one track) or ``distance_m, z_left_m,
    z_right_m`` (two tracks).

    Parameters
    ----------
    path : str or path-like
        A profile file (``regensus formats profile``).
    track_width : float
        Distance between the two tracks [m] (their lateral offsets are ``±track_width/2``).

    Returns
    -------
    RoadProfile
        Uniformly spaced: distances that are increasing but unevenly spaced are resampled
        linearly onto the median spacing, with a warning and a note.
    """
    from ..io.reading import check_columns, read_csv_table

    path = Path(path)
    header_no, header, rows = read_csv_table(path, "road profile")
    two = {"distance_m", "z_left_m", "z_right_m"} <= set(header)
    one = {"distance_m", "z_m"} <= set(header)
    if not (one or two):
        raise RegensusInputError(f"{path}:{header_no}: a profile has the columns distance_m, "
                                 "z_m or distance_m, z_left_m, z_right_m [m]")
    if one and two:
        raise RegensusInputError(f"{path}:{header_no}: the header names both z_m and z_left_m, "
                                 "z_right_m; a profile has one track (z_m) or two (z_left_m, "
                                 "z_right_m)")
    names = ["distance_m"] + (["z_left_m", "z_right_m"] if two else ["z_m"])
    check_columns(path, header_no, header, set(names),
                  "two-track profile" if two else "one-track profile")
    check_count(len(rows), "profile rows", 3, MAX_PROFILE_SAMPLES)
    idx = [header.index(n) for n in names]
    data = np.empty((len(rows), len(names)))
    for r, (lineno, cells) in enumerate(rows):
        for c, i in enumerate(idx):
            try:
                data[r, c] = float(cells[i])
            except ValueError:
                raise RegensusInputError(f"{path}:{lineno}: {names[c]} = {cells[i]!r} is not "
                                         "a number [m]") from None
            if not np.isfinite(data[r, c]):
                raise RegensusInputError(f"{path}:{lineno}: {names[c]} = {cells[i].strip()} "
                                         "is not finite [m]")
    d, z = data[:, 0], data[:, 1:]
    step = np.diff(d)
    if np.any(step <= 0):
        i = int(np.argmax(step <= 0))
        raise RegensusInputError(f"{path}: distance_m must increase strictly; row {i + 2} "
                                 f"({d[i + 1]:g} m) does not follow {d[i]:g} m")
    notes = []
    h = float(np.median(step))
    check_range(h, f"{path}: the median step of distance_m", "m", SPACING)
    if np.max(np.abs(step - h)) > UNEVEN * h + 1e-12:
        n = int(np.floor(min((d[-1] - d[0]) / h, 2.0 * MAX_PROFILE_SAMPLES) + 1e-9)) + 1
        check_count(n, f"{path}: resampled profile samples", 3, MAX_PROFILE_SAMPLES)
        grid = d[0] + h * np.arange(n)
        z = np.stack([np.interp(grid, d, z[:, j]) for j in range(z.shape[1])], axis=1)
        note = (f"resampled: steps from {step.min():g} to {step.max():g} m, linearly "
                f"interpolated onto {h:g} m")
        warnings.warn(f"road profile {path.name}: {note}", UserWarning, stacklevel=2)
        notes.append(note)
        d = grid
    tracks, lateral = (("left", "right"), (track_width / 2, -track_width / 2)) if two else \
        (("centre",), (0.0,))
    return _profile(d, z, tracks, lateral, str(path), notes)


def write_profile_csv(profile: RoadProfile, path, notes=()) -> Path:
    """Write ``profile`` as a CSV profile (with its JSON sidecar), atomically.

    Parameters
    ----------
    profile : RoadProfile
    path : str or path-like
    notes : sequence of str
        Notes for the sidecar (e.g. "SYNTHETIC").

    Returns
    -------
    pathlib.Path
    """
    from ..io.fileio import write_csv

    cols = {"distance_m": profile.distance}
    if profile.tracks == ("left", "right"):
        cols.update(z_left_m=profile.z[:, 0], z_right_m=profile.z[:, 1])
    else:
        cols["z_m"] = profile.z[:, 0]
    return write_csv(path, cols, list(notes) + list(profile.notes),
                     meta={"source": profile.source, "spacing_m": profile.spacing})


def as_profile(road) -> RoadProfile:
    """``road`` as a :class:`RoadProfile`.

    Parameters
    ----------
    road : RoadProfile or str or path-like
        A profile (returned as it is) or the path of a ``.crg`` or ``.csv`` file
        (:func:`read_road`).

    Returns
    -------
    RoadProfile
    """
    import os

    if isinstance(road, RoadProfile):
        return road
    if isinstance(road, (str, os.PathLike)):
        return read_road(road)
    raise RegensusInputError(f"road {short(road)}: give a RoadProfile (read_road, realise_profile) "
                             "or the path of an OpenCRG .crg or CSV profile")


def read_road(path, *, lateral=None, track_width: float = 1.5) -> RoadProfile:
    """A road profile from a ``.crg`` (OpenCRG, through pycrg) or ``.csv`` file.

    Parameters
    ----------
    path : str or path-like
        The file (``regensus formats profile``).
    lateral : sequence of float, optional
        Wheel-path offsets for a CRG file [m] (default: ``±track_width/2``).
    track_width : float
        Track width [m]: the CRG paths' spacing by default, and the CSV tracks' spacing.

    Returns
    -------
    RoadProfile

    References
    ----------
    .. [1] ASAM OpenCRG 1.2: Curved Regular Grid road surface description.
    """
    from ..io.limits import check_scalar
    from ..io.reading import check_input_file
    from .crg import MAX_LATERAL

    track_width = check_scalar(track_width, "track width", "m", (1e-3, 2 * MAX_LATERAL))
    suffix = check_input_file(path, "road file").suffix.lower()
    if lateral is not None and suffix != ".crg":
        raise RegensusInputError("lateral: the wheel paths across an OpenCRG surface; a CSV "
                                 "profile's tracks are at ±track_width/2")
    if suffix == ".crg":
        from .crg import read_crg

        return read_crg(path, (track_width / 2, -track_width / 2) if lateral is None else lateral)
    if suffix == ".csv":
        return read_profile_csv(path, track_width)
    raise RegensusInputError(f"road file {str(path)!r}: use an OpenCRG .crg or a CSV profile")


# --- realisation -------------------------------------------------------------------------------
def realise_profile(road_class: str | None = "C", length: float = 500.0, spacing: float = 0.05,
                    seed: int = 0, gd0=None, waviness: float = 2.0, tracks: int = 1,
                    track_width: float = 1.5, coherence="isotropic",
                    n_min: float = 0.011) -> RoadProfile:
    """A seeded ISO 8608 road profile: random phases, the class's spectral amplitudes.

    Parameters
    ----------
    road_class : str or None
        ISO 8608 class A-H (or ``gd0``).
    length : float
        Length [m].
    spacing : float
        Sample spacing [m].
    seed : int
        Seed of the phases.
    gd0 : float, optional
        ``G_d(n0)`` [m^3] instead of a class.
    waviness : float
        ISO 8608 exponent ``w`` [1].
    tracks : {1, 2}
        One track, or a left and a right one.
    track_width : float
        Distance between the two tracks [m].
    coherence : "isotropic" or float
        Coherence of the two tracks: the isotropic surface's (Kamash and Robson), or a
        constant in [0, 1].
    n_min : float
        Lowest spatial frequency [cycles/m] (ISO 8608's band starts at 0.011): longer
        waves, hills rather than roughness, are left out.

    Returns
    -------
    RoadProfile
        Every line ``n = k / length`` of the grid from ``n_min`` up to the Nyquist
        spatial frequency, amplitude ``sqrt(2 G_d(n) dn)`` and a uniform random phase (by
        an inverse FFT); the second track's lines share ``gamma(n)`` of the first's.

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of
       measured data, Annex F (profile generation by random phases).
    .. [2] K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface
       modelling", J. Sound Vib. 57 (1978) 89-100.
    """
    from ..io.limits import GD0, WAVINESS, check_seed
    from .iso8608 import class_gd0, road_psd, track_coherence

    check_range(spacing, "profile spacing", "m", SPACING)
    check_range(length, "profile length", "m", (10 * spacing, SPACING[1] * MAX_PROFILE_SAMPLES))
    n = int(round(length / spacing))
    check_count(int(n), "profile samples", 3, MAX_PROFILE_SAMPLES)
    seed = check_seed(seed)
    if tracks not in (1, 2):
        raise RegensusInputError(f"tracks = {tracks!r}: a profile has 1 or 2 tracks")
    g0 = class_gd0(road_class) if gd0 is None else float(check_range(gd0, "G_d(n0)", "m^3", GD0))
    w = float(check_range(waviness, "waviness w", "1", WAVINESS))
    L = n * spacing
    k = np.arange(1, n // 2 + 1)
    nu = k / L  # spatial frequencies [cycles/m]
    amp = np.sqrt(2.0 * road_psd(nu, 1.0, g0, w) / L)  # at 1 m/s the temporal PSD is spatial
    amp[nu < n_min] = 0.0
    rng = np.random.default_rng(seed)

    def synth(phase):
        coef = np.zeros(n // 2 + 1, complex)
        coef[1:] = amp * np.exp(1j * phase) * n / 2  # irfft of n/2 A e^{j phi} is A cos(...)
        return np.fft.irfft(coef, n)

    phi = rng.uniform(0, 2 * np.pi, k.size)
    z = [synth(phi)]
    lateral = (0.0,)
    if tracks == 2:
        gamma = track_coherence(nu, 1.0, track_width, w, coherence)
        psi = rng.uniform(0, 2 * np.pi, k.size)
        # gamma A cos(phi) + sqrt(1 - gamma^2) A cos(psi): the same PSD, coherence gamma
        coef_shared = gamma * np.exp(1j * phi) + np.sqrt(1 - gamma ** 2) * np.exp(1j * psi)
        z.append(np.fft.irfft(np.concatenate([[0], amp * coef_shared * n / 2]), n))
        lateral = (track_width / 2, -track_width / 2)
    name = road_class if gd0 is None else f"G_d(n0) = {g0:g} m^3"
    return _profile(np.arange(n) * spacing, np.stack(z, axis=1),
                    ("centre",) if tracks == 1 else ("left", "right"), lateral,
                    f"SYNTHETIC ISO 8608 {name} realisation, seed {seed}",
                    (f"SYNTHETIC: random phases, w = {w:g}, {L:g} m at {spacing:g} m",))
