"""Road events: speed bumps and potholes, placed on a profile at a distance.

Three documented shapes, each of height ``h`` (negative for a pothole) and length ``L`` along
the road, starting at the distance ``x0``:

- ``round``: a circular arc (a round-top hump) through the two ends and the crest,
  ``z = sqrt(R^2 - (x - x_c)^2) - (R - h)`` with ``R = (L^2 / 4 + h^2) / (2 h)``;
- ``flat``: a flat-top hump (a trapezoid): straight ramps up and down, each
  ``(L - plateau) / 2`` long, and a plateau ``plateau`` long at height ``h``;
- ``sine``: a sinusoidal hump, ``z = h (1 - cos(2 pi (x - x0) / L)) / 2``.

The event spans the road's width: every track gets it. It is laid on the road's uniform grid,
starting on a node, and a trip integrates that grid's linear interpolation exactly; the grid is
made fine enough (:func:`event_spacing`) that the event's slope energy ``integral of z'(x)^2
dx``, which the road's work on the tires follows, is within :data:`EVENT_TOLERANCE` of the
exact shape's. A spec ``SHAPE:H:L[:P]@X`` (height,
length and plateau [m], at distance [m]) is what ``regensus drive --bump`` takes, e.g.
``round:0.08:0.5@120``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError

__all__ = ["Bump", "SHAPES", "parse_event", "place_events", "event_spacing", "EVENT_TOLERANCE"]

SHAPES = ("round", "flat", "sine")
#: allowed height magnitude [m] and length [m] of an event
HEIGHT = (1e-4, 0.5)
LENGTH = (0.01, 100.0)
#: the largest relative error of an event's slope energy on the grid it is laid on [1]
EVENT_TOLERANCE = 1e-4


@dataclass(frozen=True)
class Bump:
    """A speed bump or pothole on the road."""

    shape: str  #: "round", "flat" or "sine"
    height: float  #: [m], negative for a pothole
    length: float  #: along the road [m]
    at: float  #: distance of its start [m]
    plateau: float = 0.0  #: flat top of a "flat" bump [m]

    def __post_init__(self):
        from ..io.limits import check_range

        if not isinstance(self.shape, str) or self.shape not in SHAPES:
            raise RegensusInputError(f"bump shape {self.shape!r}: use {', '.join(SHAPES)}")
        for name in ("height", "length", "at", "plateau"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise RegensusInputError(f"bump {name} = {value!r}: a number [m]")
        if not np.isfinite(self.height) or self.height == 0:
            raise RegensusInputError(f"bump height {self.height!r} m: non-zero (negative for "
                                     "a pothole)")
        check_range(abs(self.height), "bump height", "m", HEIGHT)
        check_range(self.length, "bump length", "m", LENGTH)
        if not np.isfinite(self.at) or self.at < 0:
            raise RegensusInputError(f"bump position {self.at!r} m: a distance >= 0 m")
        if self.shape == "flat":
            if not 0 <= self.plateau < self.length:
                raise RegensusInputError(f"flat bump: plateau {self.plateau:g} m must be >= 0 "
                                         f"and shorter than its length {self.length:g} m")
        elif self.plateau:
            raise RegensusInputError(f"a {self.shape} bump has no plateau (only flat)")
        if self.shape == "round" and abs(self.height) > self.length / 2:
            raise RegensusInputError(f"round bump: height {abs(self.height):g} m is more than "
                                     f"half its length {self.length:g} m (no circular arc)")

    def height_at(self, x):
        """The event's height [m] at distances ``x`` [m] (zero off the event).

        Parameters
        ----------
        x : array_like
            Distances [m].

        Returns
        -------
        numpy.ndarray
            Heights [m].
        """
        x = np.asarray(x, dtype=float)
        xi = x - self.at
        inside = (xi >= 0) & (xi <= self.length)
        h, L = abs(self.height), self.length
        if self.shape == "round":
            R = (L ** 2 / 4 + h ** 2) / (2 * h)
            z = np.sqrt(np.maximum(R ** 2 - (xi - L / 2) ** 2, 0.0)) - (R - h)
        elif self.shape == "sine":
            z = 0.5 * h * (1 - np.cos(2 * np.pi * xi / L))
        else:
            ramp = 0.5 * (L - self.plateau)
            z = h * np.clip(np.minimum(xi, L - xi) / ramp, 0.0, 1.0) if ramp > 0 else \
                np.full_like(xi, h)
        return np.where(inside, np.sign(self.height) * np.maximum(z, 0.0), 0.0)

    def describe(self) -> str:
        """One line: shape, height, length (plateau) and position."""
        kind = "pothole" if self.height < 0 else "bump"
        extra = f", plateau {self.plateau:g} m" if self.shape == "flat" else ""
        return (f"{self.shape} {kind} {abs(self.height):g} m x {self.length:g} m{extra} "
                f"at {self.at:g} m")


def parse_event(spec: str) -> Bump:
    """A bump from ``SHAPE:H:L[:P]@X``: height, length and plateau [m] at distance X [m].

    Parameters
    ----------
    spec : str
        E.g. ``round:0.08:0.5@120``, ``flat:0.1:4:2@50``, ``sine:-0.05:0.6@30`` (a pothole).

    Returns
    -------
    Bump
    """
    if not isinstance(spec, str):
        raise RegensusInputError(f"bump {spec!r}: expected a text SHAPE:HEIGHT:LENGTH[:PLATEAU]@X "
                                 "(m), e.g. round:0.08:0.5@120")
    body, sep, at = spec.partition("@")
    parts = body.split(":")
    if not sep or len(parts) not in (3, 4):
        raise RegensusInputError(f"--bump {spec!r}: expected SHAPE:HEIGHT:LENGTH[:PLATEAU]@X "
                                 "(m), e.g. round:0.08:0.5@120")
    try:
        values = [float(v) for v in parts[1:]] + [float(at)]
    except ValueError:
        raise RegensusInputError(f"--bump {spec!r}: height, length, plateau and position are "
                                 "numbers [m]") from None
    plateau = values[2] if len(parts) == 4 else 0.0
    return Bump(parts[0], values[0], values[1], values[-1], plateau)


def place_events(profile, events):
    """The profile with the events added to every track.

    Parameters
    ----------
    profile : RoadProfile
    events : sequence of Bump

    Returns
    -------
    RoadProfile
        With a note per event. Each event starts on the nearest node of the profile's grid
        (it moves by at most half a step).
    """
    out = profile
    for e in events:
        e = _on_grid(e, profile.spacing)
        if e.at + e.length > profile.length:
            raise RegensusInputError(f"{e.describe()}: past the end of the "
                                     f"{profile.length:g} m road")
        if e.length < 4 * profile.spacing:
            raise RegensusInputError(f"{e.describe()}: shorter than 4 samples of the road's "
                                     f"{profile.spacing:g} m spacing; resample the road finer")
        out = out.with_heights(out.z + e.height_at(out.distance)[:, None], e.describe())
    return out


def _slope_energy(event) -> float:
    """``integral of z'(x)^2 dx`` over the event, exact [m]."""
    from scipy.integrate import quad

    h, L = abs(event.height), event.length
    if event.shape == "flat":
        ramp = 0.5 * (L - event.plateau)
        return 2.0 * h ** 2 / ramp
    if event.shape == "sine":
        return (np.pi * h) ** 2 / (2.0 * L)
    R = (L ** 2 / 4 + h ** 2) / (2 * h)
    half = L / 2
    if R <= half * (1 + 1e-12):  # a half circle: vertical at its ends
        return float("inf")
    # z'^2 = s^2 / (R^2 - s^2) about the crest: its integral over [-L/2, L/2] in closed form
    return float(2 * (R * np.arctanh(half / R) - half)) if np.isfinite(R) else \
        quad(lambda s: s ** 2 / (R ** 2 - s ** 2), -half, half)[0]


def _slope_energy_on_grid(event, step: float) -> float:
    """The same integral of the event laid on nodes ``k step``, linearly interpolated."""
    k0 = int(np.floor(event.at / step)) - 1
    k1 = int(np.ceil((event.at + event.length) / step)) + 1
    x = np.arange(k0, k1 + 1) * step
    dz = np.diff(event.height_at(x))
    return float(np.sum(dz ** 2) / step)


def event_spacing(events, spacing: float, samples_left: float) -> tuple[float, float]:
    """The grid step for laying ``events`` on a road of step ``spacing``, and its error.

    Each event starts on a node of the grid (:func:`place_events` moves it there, by at most
    half a step). Starting from the road's step (at most a twentieth of the shortest event),
    the step is halved until every event's slope energy on the grid is within
    :data:`EVENT_TOLERANCE` of its exact value, or until the grid would be more than
    ``samples_left`` times finer than the road's. The error is second order in the step where
    the event's ends fall on nodes (the front wheels' road at a steady speed); a wheel behind
    meets the event between the nodes, where the error of its own corner is first order but
    its share of the trip's books small (the tests measure both against a 0.5 mm grid).

    Parameters
    ----------
    events : sequence of Bump
    spacing : float
        The road's step [m].
    samples_left : float
        How many times finer the grid may become.

    Returns
    -------
    step : float
        [m]
    error : float
        The largest relative error of an event's slope energy on that grid [1].
    """
    step = min(spacing, min(e.length for e in events) / 20)
    exact = [_slope_energy(e) for e in events]

    def error(h):
        return max(abs(_slope_energy_on_grid(_on_grid(e, h), h) / x - 1) if np.isfinite(x)
                   else 1.0 for e, x in zip(events, exact))

    while error(step) > EVENT_TOLERANCE and spacing / (step / 2) <= samples_left:
        step /= 2
    return step, error(step)


def _on_grid(event, step: float):
    """The event moved to start on the nearest node ``k step``."""
    from dataclasses import replace

    return replace(event, at=float(np.round(event.at / step) * step))
