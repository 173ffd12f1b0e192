"""Road signals ``z_g(t)`` for the time-domain simulation.

A road is either a sequence of sine segments (each with its own frequency, so each gets its own
tire damping ``c_t(f)`` and is solved exactly), or a sampled signal (a swept sine, a bump, a
user's CSV) solved by a first-order-hold discretisation with ``c_t`` chosen by a stated rule.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError
from ..io.limits import (
    AMPLITUDE,
    DURATION,
    FREQUENCY,
    MAX_SAMPLES,
    SPEED,
    TIME_STEP,
    check_budget,
    check_range,
)
from ..io.reading import read_numeric_columns

__all__ = [
    "SineSegment",
    "SampledRoad",
    "parse_road",
    "swept_sine",
    "load_road_csv",
    "check_signal",
    "segment_phases",
]


#: a segment that ends within this many periods of its crest (or trough) ends on it [1]:
#: far above the rounding of ``f T`` (1e-16 relative), far below any duration one means
CREST = 1e-9
#: fewest samples per period of the highest frequency in a signal
MIN_SAMPLES_PER_PERIOD = 20
#: fewest samples across a bump of a road spec
BUMP_SAMPLES = 200


@dataclass(frozen=True)
class SineSegment:
    """``z_g = amplitude sin(2 pi frequency (t - t_start) + phase)`` for ``duration`` seconds.

    In a sequence of segments each one's phase is chosen so that the road's height is
    continuous (see :func:`segment_phases`).
    """

    frequency: float  #: [Hz]
    amplitude: float  #: [m]
    duration: float  #: [s]

    def __post_init__(self):
        for name, unit, bounds in (("frequency", "Hz", FREQUENCY), ("amplitude", "m", AMPLITUDE),
                                   ("duration", "s", DURATION)):
            v = getattr(self, name)
            check_range(v, f"sine segment {name}", unit, bounds)


def segment_phases(segments) -> list[tuple[float, float]]:
    """The start phase [rad] of each sine segment that keeps the road's height continuous, and
    the height jump [m] where that is impossible.

    The first segment starts at phase 0 (at zero height, rising). Each next one starts at the
    height where the previous one ended, going the same way (up or down), when its amplitude
    reaches that height; otherwise it starts at its own crest or trough nearest to that height,
    and the road jumps by the returned amount (its work on the tire spring is booked). A
    segment that ends on its crest (within :data:`CREST` periods) is followed by a falling road
    and one that ends in its trough by a rising one, as a sine goes on past them, whatever the
    rounding of the cosine there.

    Parameters
    ----------
    segments : list of SineSegment
        The road.

    Returns
    -------
    list of (float, float)
        Per segment, its start phase [rad] and the height jump at its start [m].
    """
    out = [(0.0, 0.0)]
    for prev, seg in zip(segments[:-1], segments[1:]):
        phase0 = out[-1][0]
        # where the previous segment ends, in periods: on a crest (a quarter) or in a trough
        # (three quarters) to within CREST periods, the road after it falls or rises, as a
        # sine does past its crest or trough, whatever the rounding of the cosine there says
        turns = (prev.frequency * prev.duration + phase0 / (2 * np.pi)) % 1.0
        arg = 2 * np.pi * prev.frequency * prev.duration + phase0
        z_end = prev.amplitude * np.sin(arg)
        rising = np.cos(arg) >= 0
        if abs(turns - 0.25) <= CREST:
            z_end, rising = prev.amplitude, False
        elif abs(turns - 0.75) <= CREST:
            z_end, rising = -prev.amplitude, True
        ratio = z_end / seg.amplitude
        if abs(ratio) <= 1.0:
            a = float(np.arcsin(ratio))
            out.append((a if rising else np.pi - a, 0.0))
        else:
            phase = float(np.sign(ratio) * np.pi / 2)
            out.append((phase, float(seg.amplitude * np.sin(phase) - z_end)))
    return out


@dataclass(frozen=True)
class SampledRoad:
    """A sampled road: times [s] (uniform) and heights [m]; ``transient`` for an event (a
    bump), which has no dominant spectral line."""

    t: np.ndarray
    z_g: np.ndarray
    label: str = "signal"
    transient: bool = False

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    def dominant_frequency(self) -> float:
        """Frequency of the largest spectral line of ``z_g`` (mean removed) [Hz]."""
        z = self.z_g - self.z_g.mean()
        spec = np.abs(np.fft.rfft(z * np.hanning(z.size)))
        f = np.fft.rfftfreq(z.size, self.dt)
        spec[0] = 0.0
        return float(f[int(np.argmax(spec))]) if spec.size > 1 else 0.0

    def content_frequency(self, share: float = 0.99) -> float:
        """Frequency below which ``share`` of the power of ``dz_g/dt`` lies [Hz]."""
        v = np.diff(self.z_g) / self.dt
        spec = np.abs(np.fft.rfft(v - v.mean())) ** 2
        f = np.fft.rfftfreq(v.size, self.dt)
        c = np.cumsum(spec)
        if c[-1] == 0:
            return 0.0
        return float(f[int(np.searchsorted(c, share * c[-1]))])


def check_signal(t, z_g, label="road signal") -> SampledRoad:
    """Validate a sampled road: finite, strictly increasing, uniform time, adequate rate.

    Parameters
    ----------
    t : array_like
        Sample times [s].
    z_g : array_like
        Road heights [m].
    label : str
        How error messages name the signal.

    Returns
    -------
    SampledRoad
        Time shifted to start at 0.
    """
    t = np.asarray(t, dtype=float)
    z = np.asarray(z_g, dtype=float)
    if t.ndim != 1 or t.shape != z.shape or t.size < 3:
        raise RegensusInputError(f"{label}: needs at least 3 samples of (time [s], z_g [m])")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(z))):
        i = int(np.argmax(~(np.isfinite(t) & np.isfinite(z))))
        raise RegensusInputError(f"{label}: sample {i + 1} is not finite (t [s], z_g [m])")
    d = np.diff(t)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0))
        raise RegensusInputError(
            f"{label}: time must increase strictly; sample {i + 2} (t = {t[i + 1]:g} s) "
            f"does not follow {t[i]:g} s")
    if np.max(np.abs(d - d.mean())) > 1e-6 * d.mean() + 1e-12:
        raise RegensusInputError(
            f"{label}: time steps must be uniform (found {d.min():g} to {d.max():g} s)")
    road = SampledRoad(t - t[0], z, label)
    fc = road.content_frequency()
    if fc > 0 and road.dt > 1.0 / (MIN_SAMPLES_PER_PERIOD * fc):
        raise RegensusInputError(
            f"{label}: sample step {road.dt:g} s is too coarse for content up to {fc:.3g} Hz "
            f"(needs <= {1.0 / (MIN_SAMPLES_PER_PERIOD * fc):.3g} s, "
            f"{MIN_SAMPLES_PER_PERIOD} samples per period)")
    return road


def _check_samples(duration, dt, what):
    check_range(duration, f"{what} duration", "s", DURATION)
    check_range(dt, "dt", "s", TIME_STEP)
    check_budget(duration / dt + 1, MAX_SAMPLES, "time samples (duration / dt)",
                 "shorten the road or take a larger --dt")


def parse_road(spec: str, dt: float = 1e-3, speed=None, duration=None):
    """Parse a road spec: a list of sine segments, or one sweep or bump.

    - ``sine:F:Z:T[,sine:F:Z:T...]``: frequency [Hz], amplitude [m], duration [s];
    - ``sweep:F0:F1:Z:T``: a linear swept sine from F0 to F1 [Hz] of amplitude Z [m] over T [s];
    - ``bump:SHAPE:H:L[:P]@X``: a bump (or, with H < 0, a pothole) of the shape ``round``,
      ``flat`` or ``sine``, height H, length L and plateau P [m], X [m] down the road: the
      syntax of ``regensus drive --bump`` (:func:`regensus.roads.events.parse_event`), driven
      over at ``speed`` for ``duration`` (default: until 3 s after it).

    Returns a list of :class:`SineSegment` or one :class:`SampledRoad`.

    Parameters
    ----------
    spec : str
        The road, as above.
    dt : float
        Sample step of a sweep or bump [s].
    speed : float, optional
        The speed a bump is driven over at [m/s] (required for a bump).
    duration : float, optional
        How long a bump road lasts [s].

    Returns
    -------
    list of SineSegment or SampledRoad
    """
    if not isinstance(spec, str):
        raise RegensusInputError(f"road spec {spec!r}: expected text such as sine:1:0.015:10")
    parts = [p.strip() for p in spec.split(",")]
    if not spec.strip():
        raise RegensusInputError("road spec is empty; e.g. sine:1:0.015:10")
    if any(not p for p in parts):
        raise RegensusInputError(f"road spec {spec!r}: a segment of the list is empty")
    kinds = {p.split(":")[0] for p in parts}
    if kinds == {"sine"}:
        segs = []
        for p in parts:
            vals = _numbers(p, 3, "sine:F:Z:T (Hz, m, s)")
            segs.append(SineSegment(*vals))
        return segs
    if len(parts) != 1:
        raise RegensusInputError(f"road spec {spec!r}: sweeps and bumps stand alone "
                                 "(only sine segments can be chained)")
    kind = parts[0].split(":")[0]
    if kind == "sweep":
        f0, f1, Z, T = _numbers(parts[0], 4, "sweep:F0:F1:Z:T (Hz, Hz, m, s)")
        return swept_sine(f0, f1, Z, T, dt)
    if kind == "bump":
        from .events import parse_event

        if speed is None:
            raise RegensusInputError(f"road {spec!r}: a bump is driven over at a speed: give "
                                     "it (--speed V [m/s])")
        event = parse_event(parts[0].partition(":")[2])
        v = float(check_range(speed, "speed", "m/s", SPEED))
        T = (event.at + event.length) / v + 3.0 if duration is None else duration
        # at least BUMP_SAMPLES samples across the bump: the hold's linear interpolation of
        # its shape then errs by about (pi / BUMP_SAMPLES)^2 / 8 of its height, 3e-5 (its
        # ends' kinks, of a round or flat bump, are met exactly: they fall between samples)
        step = min(dt, event.length / (BUMP_SAMPLES * v))
        _check_samples(T, step, "bump")
        t = np.arange(0.0, T + 0.5 * step, step)
        return SampledRoad(t, event.height_at(v * t), f"{event.describe()} at {v:g} m/s",
                           transient=True)
    raise RegensusInputError(f"road kind {kind[:40]!r}: use sine, sweep or bump, or a CSV file "
                             "(--road-file)")


def _numbers(text, n, form):
    fields = text.split(":")[1:]
    try:
        vals = [float(x) for x in fields]
    except ValueError:
        raise RegensusInputError(f"road {text!r}: expected {form}") from None
    if len(vals) != n or not all(np.isfinite(vals)) or min(vals) <= 0:
        raise RegensusInputError(f"road {text!r}: expected {form}, all > 0")
    return vals


def _check_sampled(frequency=(), amplitude=None):
    for f in frequency:
        check_range(f, "sweep frequency", "Hz", FREQUENCY)
    if amplitude is not None:
        check_range(amplitude, "sweep amplitude", "m", AMPLITUDE)


def swept_sine(f0, f1, amplitude, duration, dt=1e-3) -> SampledRoad:
    """A linear chirp from ``f0`` to ``f1`` [Hz], amplitude [m], over ``duration`` [s].

    Parameters
    ----------
    f0, f1 : float
        Start and end frequency [Hz].
    amplitude : float
        Amplitude [m].
    duration : float
        Length [s].
    dt : float
        Sample step [s].

    Returns
    -------
    SampledRoad
    """
    _check_sampled(frequency=(f0, f1), amplitude=amplitude)
    _check_samples(duration, dt, "sweep")
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    phase = 2 * np.pi * (f0 * t + 0.5 * (f1 - f0) / duration * t ** 2)
    return check_signal(t, amplitude * np.sin(phase), f"sweep {f0:g}-{f1:g} Hz")


def load_road_csv(path) -> SampledRoad:
    """Read a road from CSV with columns ``time_s`` and ``z_g_m`` (a header line; ``#`` comments).

    Parameters
    ----------
    path : str or path-like
        A road file (``regensus formats road``).

    Returns
    -------
    SampledRoad
    """
    path = Path(path)
    cols = read_numeric_columns(path, "road file", ("time_s", "z_g_m"))
    t, z = cols["time_s"], cols["z_g_m"]
    if z.size == 0:
        raise RegensusInputError(f"road file {str(path)!r} has a header but no rows")
    if np.max(np.abs(z)) > 0.5:
        raise RegensusInputError(
            f"road file {str(path)!r}: |z_g| up to {np.max(np.abs(z)):g} m; the column z_g_m "
            "is in metres (was it written in mm?)")
    return check_signal(t, z, f"road file {path.name}")
