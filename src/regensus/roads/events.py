"""Road events: speed bumps and potholes, placed on a profile at a distance.

Three documented shapes, each of height ``h`` (negative for a pothole) and length ``L`` along
the road, starting at the distance ``x0``:

- ``round``: a circular arc (a round-top hump) through the two ends and the crest,
  ``z = sqrt(R^2 - (x - x_c)^2) - (R - h)`` with ``R = (L^2 / 4 + h^2) / (2 h)``;
- ``flat``: a flat-top hump (a trapezoid): straight ramps up and down, each
  ``(L - plateau) / 2`` long, and a plateau ``plateau`` long at height ``h``;
- ``sine``: a sinusoidal hump, ``z = h (1 - cos(2 pi (x - x0) / L)) / 2``.

The event spans the road's width: every track gets it. A spec ``SHAPE:H:L[:P]@X`` (height,
length and plateau [m], at distance [m]) is what ``regensus drive --bump`` takes, e.g.
``round:0.08:0.5@120``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError

__all__ = ["Bump", "SHAPES", "parse_event", "place_events"]

SHAPES = ("round", "flat", "sine")
#: allowed height magnitude [m] and length [m] of an event
HEIGHT = (1e-4, 0.5)
LENGTH = (0.01, 100.0)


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

        if self.shape not in SHAPES:
            raise RegensusInputError(f"bump shape {self.shape!r}: use {', '.join(SHAPES)}")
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
        With a note per event.
    """
    out = profile
    for e in events:
        if e.at + e.length > profile.length:
            raise RegensusInputError(f"{e.describe()}: past the end of the "
                                     f"{profile.length:g} m road")
        if e.length < 4 * profile.spacing:
            raise RegensusInputError(f"{e.describe()}: shorter than 4 samples of the road's "
                                     f"{profile.spacing:g} m spacing; resample the road finer")
        out = out.with_heights(out.z + e.height_at(out.distance)[:, None], e.describe())
    return out
