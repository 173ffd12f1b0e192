"""The road under every wheel of a model, from a road under the front wheels.

Each wheel meets the front wheels' road after its delay (its distance behind the front axle
over the speed; one-input models have none). Before the start the road is flat at its first
height. Sine segments are known exactly at any time; a sampled road is linear between its
samples (the first-order hold the time domain integrates exactly).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from ...io.errors import RegensusInputError, short
from ...io.limits import FREQUENCY, MAX_SAMPLES, TIME_STEP, check_budget, check_range
from ...model.solve import wheel_delays
from ...roads.signals import MIN_SAMPLES_PER_PERIOD, SampledRoad, SineSegment, segment_phases

__all__ = ["WheelRoads", "ct_rule", "check_ct_rule", "CT_RULES"]

#: the named rules of the tire damping held on a sampled road (besides ``frequency:F`` and
#: ``value:C``)
CT_RULES = ("dominant", "wheel-hop")


class WheelRoads:
    """The road under every wheel: ``at(times)`` gives the heights and velocities
    (len(times), n_in) [m, m/s]; ``t`` the output samples and ``u`` the heights there."""

    def __init__(self, model, road, speed=None, dt: float = 1e-3):
        from ...io.limits import SPEED, check_scalar

        self.model = model
        speed = None if speed is None else check_scalar(speed, "speed", "m/s", SPEED)
        self.delays = np.asarray(wheel_delays(model, speed), float)
        self.speed = speed
        if isinstance(road, SampledRoad):
            self.kind = "sampled"
            self.road = road
            self.t = road.t
            self.dt = road.dt
            self.segments = []
        else:
            segments = list(road)
            if not segments or not all(isinstance(s, SineSegment) for s in segments):
                raise RegensusInputError("road: a list of SineSegment (parse_road) or a "
                                         "SampledRoad")
            check_range(dt, "dt", "s", TIME_STEP)
            fmax = max(s.frequency for s in segments)
            if dt > 1.0 / (MIN_SAMPLES_PER_PERIOD * fmax):
                raise RegensusInputError(
                    f"dt = {dt:g} s is too coarse for {fmax:g} Hz: at most "
                    f"{1.0 / (MIN_SAMPLES_PER_PERIOD * fmax):.3g} s "
                    f"({MIN_SAMPLES_PER_PERIOD} samples a period)")
            steps = [int(round(s.duration / dt)) for s in segments]
            for k, (s, n) in enumerate(zip(segments, steps)):
                if n < 1 or abs(n * dt - s.duration) > 1e-9 * s.duration:
                    raise RegensusInputError(
                        f"segment {k + 1}: duration {s.duration:g} s is not a whole number of "
                        f"steps dt = {dt:g} s")
            check_budget(sum(steps) + 1, MAX_SAMPLES, "time samples (duration / dt)",
                         "shorten the road or take a larger --dt")
            self.kind = "segments"
            self.segments = segments
            self.dt = float(dt)
            self.edges = np.concatenate([[0], np.cumsum(steps)])
            self.t = self.dt * np.arange(self.edges[-1] + 1)
            self.phases = [p for p, _ in segment_phases(segments)]
            self.starts = self.t[self.edges[:-1]]
    @property
    def u(self):
        """Every wheel's road height at the output samples (n_t, n_in) [m], made on first use
        (the exact segments make their own)."""
        return self._samples()[0]

    @property
    def u_dot(self):
        """Every wheel's road velocity at the output samples (n_t, n_in) [m/s]."""
        return self._samples()[1]

    def _samples(self):
        cached = self.__dict__.get("_u")
        if cached is None:
            cached = self.__dict__["_u"] = self.at(self.t)
        return cached

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def front(self, times):
        """The front wheels' road height and velocity at ``times`` [m, m/s]."""
        times = np.asarray(times, float)
        if self.kind == "sampled":
            r = self.road
            z = np.interp(times, r.t, r.z_g, left=r.z_g[0], right=r.z_g[-1])
            slope = np.diff(r.z_g) / np.diff(r.t)
            i = np.clip(np.searchsorted(r.t, times, side="right") - 1, 0, slope.size - 1)
            zd = np.where((times < r.t[0]) | (times > r.t[-1]), 0.0, slope[i])
            return z, zd
        z, zd = np.zeros_like(times), np.zeros_like(times)
        which = np.clip(np.searchsorted(self.starts, times, side="right") - 1, 0,
                        len(self.segments) - 1)
        for i, s in enumerate(self.segments):
            sel = (which == i) & (times >= 0)
            w = 2 * np.pi * s.frequency
            arg = w * (times[sel] - self.starts[i]) + self.phases[i]
            z[sel] = s.amplitude * np.sin(arg)
            zd[sel] = s.amplitude * w * np.cos(arg)
        return z, zd

    def at(self, times):
        """Every wheel's road height and velocity at ``times``, (len(times), n_in)."""
        times = np.asarray(times, float)
        if times.size == 1 and self.kind == "segments":  # an integrator's step: no arrays
            return self._at_one(float(times.reshape(-1)[0]), times.shape)
        parts = [self.front(times - d) for d in self.delays]
        return (np.stack([p[0] for p in parts], axis=-1),
                np.stack([p[1] for p in parts], axis=-1))

    def _at_one(self, time: float, shape):
        """:meth:`at` for one time, in scalar arithmetic (the same expressions)."""
        n = len(self.delays)
        z, zd = np.zeros(shape + (n,)), np.zeros(shape + (n,))
        flat_z, flat_zd = z.reshape(n), zd.reshape(n)
        last = len(self.segments) - 1
        for j, d in enumerate(self.delays):
            t = time - float(d)
            if t < 0:
                continue
            i = min(max(bisect.bisect_right(self._starts, t) - 1, 0), last)
            s = self.segments[i]
            w = 2 * math.pi * s.frequency
            arg = w * (t - self._starts[i]) + self.phases[i]
            flat_z[j] = s.amplitude * math.sin(arg)
            flat_zd[j] = s.amplitude * w * math.cos(arg)
        return z, zd

    @property
    def _starts(self) -> list:
        cached = self.__dict__.get("_starts_list")
        if cached is None:
            cached = self.__dict__["_starts_list"] = [float(x) for x in self.starts]
        return cached

    @property
    def transient(self) -> bool:
        """An event (a bump): no dominant spectral line."""
        return self.kind == "sampled" and self.road.transient

    def dominant_frequency(self) -> float:
        """The front road's dominant frequency [Hz] (:meth:`SampledRoad.dominant_frequency`;
        of sine segments, the first one's)."""
        if self.kind == "sampled":
            return self.road.dominant_frequency()
        return float(self.segments[0].frequency)

    def content_frequency(self) -> float:
        """The frequency below which 99 % of the road velocity's power lies [Hz] (of sine
        segments, the highest)."""
        if self.kind == "sampled":
            return self.road.content_frequency()
        return float(max(s.frequency for s in self.segments))


def check_ct_rule(rule) -> str:
    """Check the form of a ``c_t`` rule before it is needed, so that a bad rule is refused even
    on a road that does not use it: ``dominant``, ``wheel-hop``, ``frequency:F`` [Hz] or
    ``value:C`` [N·s/m] (a number alone is a frequency).

    Parameters
    ----------
    rule : str or float

    Returns
    -------
    str
        The rule, checked (a number as ``frequency:F``).

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.1): ``c_t`` depends on the frequency.
    """
    from ...io.limits import DAMPING

    if isinstance(rule, (int, float)) and not isinstance(rule, bool):
        rule = f"frequency:{float(rule)!r}"
    if not isinstance(rule, str):
        raise RegensusInputError(f"ct rule {short(rule, 40)}: use dominant, wheel-hop, "
                                 "frequency:F [Hz] or value:C [N·s/m]")
    if rule in CT_RULES:
        return rule
    kind, _, val = str(rule).partition(":")
    try:
        v = float(val)
    except ValueError:
        v = float("nan")
    lo, hi = FREQUENCY if kind == "frequency" else DAMPING
    if kind in ("frequency", "value") and np.isfinite(v) and lo <= v <= hi:
        return rule
    raise RegensusInputError(
        f"ct rule {rule!r:.40}: use dominant, wheel-hop, frequency:F (Hz, {FREQUENCY[0]:g} to "
        f"{FREQUENCY[1]:g}) or value:C (N·s/m, {DAMPING[0]:g} to {DAMPING[1]:g})")


def ct_rule(model, roads: WheelRoads, rule, policy: str = "warn"):
    """The tires' damping held on a sampled road, by the rule (:func:`check_ct_rule`).

    Parameters
    ----------
    model : VehicleModel
        The vehicle (its wheel-hop mode for ``wheel-hop``).
    roads : WheelRoads or None
        The road under each wheel; None for a road without one dominant line (a road of
        sines, a spectrum). There, and on a bump, ``dominant`` means ``wheel-hop``: a bump's
        largest spectral line lies near one over the run's length, below the law's band.
    rule : str or float
        ``dominant``, ``wheel-hop``, ``frequency:F``, ``value:C`` or a frequency [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    frequency : float
        Where the law is held [Hz] (for ``value:C``, the wheel-hop frequency, unused).
    c_t : float or None
        The damping given by ``value:C`` [N·s/m], else None (the law at ``frequency``).
    how : str
        The rule in words.
    """
    rule = check_ct_rule(rule)
    if rule == "dominant" and (roads is None or roads.transient):
        rule = "wheel-hop"
    if rule == "dominant":
        f = roads.dominant_frequency()
        if f <= 0:
            raise RegensusInputError("ct rule 'dominant': the road has no oscillating content")
        return float(f), None, f"law at the dominant frequency {f:.4g} Hz"
    if rule == "wheel-hop":
        fn, _ = model.modes(policy="clamp")
        f = float(np.max(fn))
        return f, None, f"law at the wheel-hop frequency {f:.4g} Hz"
    kind, _, val = rule.partition(":")
    if kind == "frequency":
        return float(val), None, f"law at {float(val):g} Hz"
    fn, _ = model.modes(policy="clamp")
    return float(np.max(fn)), float(val), f"fixed {float(val):g} N·s/m"
